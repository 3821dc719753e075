<?xml version="1.0" ?>
<!-- The GPU reference for the sunrise: brute-force single scattering per pixel with O'Neil's demo constants. Pipelines 'below', 'rising', 'high'. -->
<project name="Sunrise (GPU reference)" width="512" height="512">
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
			<!-- as the ports': on the ground at the equator, looking at the horizon towards the sun -->
			<camera name="Ground">
				<viewport name="Main" />
				<TYPE value="PERSPECTIVE" />
				<FOV value="70" />
				<NEAR value="0.001" />
				<FAR value="200" />
				<POSITION x="0" y="0" z="10.01" />
				<VIEW x="1" y="0" z="0.12" />
				<UP x="0" y="0" z="1" />
			</camera>
		</cameras>
		<lights>
			<!-- -4 degrees -->
			<light name="SunBelow">
				<DIRECTION x="-0.99756" y="0.0" z="0.06976" />
			</light>
			<!-- +2 degrees -->
			<light name="SunRising">
				<DIRECTION x="-0.99939" y="0.0" z="-0.03490" />
			</light>
			<!-- +25 degrees -->
			<light name="SunHigh">
				<DIRECTION x="-0.90631" y="0.0" z="-0.42262" />
			</light>
		</lights>
		<materialLibs>
			<materialLib filename="reference.mlib" />
		</materialLibs>
	</assets>
	<pipelines default="rising">
		<pipeline name="below">
			<pass class="quad" name="sky">
				<camera name="Ground" />
				<lights><light name="SunBelow" /></lights>
				<renderTarget name="skyRT" fromLibrary="Reference" />
				<material name="reference" fromLibrary="Reference" />
			</pass>
			<pass class="quad" name="tonemap">
				<viewport name="Main" />
				<material name="tonemap" fromLibrary="Reference" />
			</pass>
		</pipeline>
		<pipeline name="rising">
			<pass class="quad" name="sky">
				<bBenchView value="true" />  <!-- the bench's view: the sky fills much of the frame -->
				<camera name="Ground" />
				<lights><light name="SunRising" /></lights>
				<renderTarget name="skyRT" fromLibrary="Reference" />
				<material name="reference" fromLibrary="Reference" />
			</pass>
			<pass class="quad" name="tonemap">
				<viewport name="Main" />
				<material name="tonemap" fromLibrary="Reference" />
			</pass>
		</pipeline>
		<pipeline name="high">
			<pass class="quad" name="sky">
				<camera name="Ground" />
				<lights><light name="SunHigh" /></lights>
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
