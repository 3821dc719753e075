<?xml version="1.0" ?>
<!-- The GPU reference for earth-from-space: O'Neil's demo constants (ESun 20) read as physics, brute-force single scattering per pixel (128 view x 64 sun samples), exposure 2. Pipelines 'globe' and 'close' as the ports'. -->
<project name="Earth from space (GPU reference)" width="512" height="512">
	<assets>
		<constants>
			<constant name="INNER" value="10.0" />
			<constant name="OUTER" value="10.25" />
			<constant name="SCALE_DEPTH" value="0.25" />
			<constant name="KR" value="0.0025" />
			<constant name="KM" value="0.0010" sweep="0.0010 0" sweepGroup="mie" />
			<constant name="SAMPLES" value="128" sweep="1 2 3 5 10 20" />  <!-- view-ray samples -->
			<constant name="SUN_SAMPLES" value="64" />  <!-- samples of each ray towards the sun -->
		</constants>
		<attributes>
			<attribute type="RENDERER" name="fInnerRadius" data="FLOAT" value="INNER" />
			<attribute type="RENDERER" name="fOuterRadius" data="FLOAT" value="OUTER" />
			<attribute type="RENDERER" name="fScaleDepth" data="FLOAT" value="SCALE_DEPTH" />
			<attribute type="RENDERER" name="fKr" data="FLOAT" value="KR" />
			<attribute type="RENDERER" name="fKm" data="FLOAT" value="KM" />
			<attribute type="RENDERER" name="fESun" data="FLOAT" value="20.0" />
			<attribute type="RENDERER" name="g" data="FLOAT" value="-0.990" />
			<attribute type="RENDERER" name="v3Wavelength" data="VEC3" x="0.650" y="0.570" z="0.475" />
			<attribute type="RENDERER" name="nSamples" data="INT" value="SAMPLES" />
			<attribute type="RENDERER" name="fExposure" data="FLOAT" value="2.0" />
			<attribute type="RENDERER" name="nSunSamples" data="INT" value="SUN_SAMPLES" />
			<attribute type="RENDERER" name="bSkyToneMapped" data="BOOL" value="false" />  <!-- for the studies: the sky pass holds linear radiance -->
			<attribute type="PASS" name="bBenchView" data="BOOL" value="false" />  <!-- for nauscat bench: true in a pass of the view it measures -->
			<attribute type="RENDERER" name="scatteringOrders" data="INT" value="1" />  <!-- for the studies: single scattering; no ground pass (the sky pass's ground pixels hold the air in front of a black ground) -->
		</attributes>
		<scenes>
		</scenes>
		<viewports>
			<viewport name="Main">
				<CLEAR_COLOR r="0" g="0" b="0" a="1" />
			</viewport>
		</viewports>
		<cameras>
			<!-- Figure 6: the whole globe with its lit limb -->
			<camera name="Globe">
				<viewport name="Main" />
				<TYPE value="PERSPECTIVE" />
				<FOV value="45" />
				<NEAR value="0.1" />
				<FAR value="200" />
				<POSITION x="0" y="4" z="30" />
				<LOOK_AT_POINT x="0" y="0" z="0" />
			</camera>
			<!-- Figure 7: closer, the surface fills much of the frame -->
			<camera name="Close">
				<viewport name="Main" />
				<TYPE value="PERSPECTIVE" />
				<FOV value="60" />
				<NEAR value="0.1" />
				<FAR value="200" />
				<POSITION x="0" y="1.5" z="13.2" />
				<LOOK_AT_POINT x="9" y="1" z="0" />
			</camera>
			<!-- just outside the atmosphere, looking along the lit limb: the sky fills the frame (the view the speed/accuracy bench measures) -->
			<camera name="Limb">
				<viewport name="Main" />
				<TYPE value="PERSPECTIVE" />
				<FOV value="20" />
				<NEAR value="0.1" />
				<FAR value="200" />
				<POSITION x="0" y="0" z="10.5" />
				<VIEW x="0" y="0.965" z="-0.2622" />
			</camera>
		</cameras>
		<lights>
			<!-- the way sunlight travels: from the right, in front of the planet -->
			<light name="Sun">
				<DIRECTION x="-0.8" y="-0.2" z="-0.55" />
			</light>
		</lights>
		<materialLibs>
			<materialLib filename="reference.mlib" />
		</materialLibs>
	</assets>
	<pipelines default="globe">
		<pipeline name="globe">
			<pass class="quad" name="sky">
				<camera name="Globe" />
				<lights><light name="Sun" /></lights>
				<renderTarget name="skyRT" fromLibrary="Reference" />
				<material name="reference" fromLibrary="Reference" />
			</pass>
			<pass class="quad" name="tonemap">
				<viewport name="Main" />
				<material name="tonemap" fromLibrary="Reference" />
			</pass>
		</pipeline>
		<pipeline name="close">
			<pass class="quad" name="sky">
				<camera name="Close" />
				<lights><light name="Sun" /></lights>
				<renderTarget name="skyRT" fromLibrary="Reference" />
				<material name="reference" fromLibrary="Reference" />
			</pass>
			<pass class="quad" name="tonemap">
				<viewport name="Main" />
				<material name="tonemap" fromLibrary="Reference" />
			</pass>
		</pipeline>
		<pipeline name="limb">
			<pass class="quad" name="sky">
				<bBenchView value="true" />  <!-- the bench's view: the sky fills much of the frame -->
				<camera name="Limb" />
				<lights><light name="Sun" /></lights>
				<renderTarget name="skyRT" fromLibrary="Reference" />
				<material name="reference" fromLibrary="Reference" />
			</pass>
			<pass class="quad" name="tonemap">
				<viewport name="Main" />
				<material name="tonemap" fromLibrary="Reference" />
			</pass>
		</pipeline>
	</pipelines>
</project>
