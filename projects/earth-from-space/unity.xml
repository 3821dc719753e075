<?xml version="1.0" ?>
<!-- The Earth (radius 10) inside its atmosphere (10.25) seen from space; pipelines 'globe' (the seed's Figure 6), 'close' (Figure 7) and 'limb' (the lit limb up close). Passes: ground and sky each into a float target, then tonemap composes them to the output. Unity port: per vertex, 2 samples, tone mapping in the shaders (exposure 0.8), ESun 15 as in its EarthFromSpace prefab. Ground and sky switch between FromSpace and FromAtmosphere at the outer radius. -->
<project name="Earth from space (Unity port)" width="512" height="512">
	<assets>
		<constants>
			<constant name="INNER" value="10.0" />  <!-- the planet's radius (planet units) -->
			<constant name="OUTER" value="10.25" />  <!-- the top of the atmosphere: 2.5 % thicker, as O'Neil's fit needs -->
			<constant name="SCALE_DEPTH" value="0.25" />  <!-- Rayleigh scale depth, a fraction of the thickness -->
			<constant name="KR" value="0.0025" />  <!-- Rayleigh constant -->
			<constant name="KM" value="0.0010" sweep="0.0010 0" sweepGroup="mie" />  <!-- Mie constant (-D KM=0: no Mie) -->
			<constant name="SAMPLES" value="2" sweep="1 2 3 5 10 20" />  <!-- samples per ray, as the original; -D SAMPLES=10 for more -->
			<constant name="EARTH_SLICES" value="96" sweep="32 96 256" sweepGroup="tessellation" />  <!-- tessellation: per-vertex scattering depends on it -->
			<constant name="EARTH_STACKS" value="64" sweep="21 64 171" sweepGroup="tessellation" />
			<constant name="SKY_SLICES" value="96" sweep="32 96 256" sweepGroup="tessellation" />
			<constant name="SKY_STACKS" value="64" sweep="21 64 171" sweepGroup="tessellation" />
		</constants>
		<attributes>
			<attribute type="RENDERER" name="fInnerRadius" data="FLOAT" value="INNER" />
			<attribute type="RENDERER" name="fOuterRadius" data="FLOAT" value="OUTER" />
			<attribute type="RENDERER" name="fScaleDepth" data="FLOAT" value="SCALE_DEPTH" />
			<attribute type="RENDERER" name="fKr" data="FLOAT" value="KR" />
			<attribute type="RENDERER" name="fKm" data="FLOAT" value="KM" />
			<attribute type="RENDERER" name="fESun" data="FLOAT" value="15.0" />
			<attribute type="RENDERER" name="g" data="FLOAT" value="-0.990" />
			<attribute type="RENDERER" name="v3Wavelength" data="VEC3" x="0.650" y="0.570" z="0.475" />
			<attribute type="RENDERER" name="nSamples" data="INT" value="SAMPLES" />
			<attribute type="RENDERER" name="fExposure" data="FLOAT" value="0.8" />
			<attribute type="RENDERER" name="bSkyToneMapped" data="BOOL" value="true" />  <!-- for the studies: the sky pass holds 1 - exp(-fExposure L), not L -->
			<attribute type="PASS" name="bBenchView" data="BOOL" value="false" />  <!-- for nauscat bench: true in a pass of the view it measures -->
			<attribute type="RENDERER" name="bStabilityPort" data="BOOL" value="true" />  <!-- for nauscat stability: a port its sweep measures -->
			<attribute type="RENDERER" name="scatteringOrders" data="INT" value="1" />  <!-- for the studies: O'Neil's model is single scattering; no bGroundToneMapped: the ground is a texture coloured by the atmosphere, not a radiance the reference computes -->
			<attribute type="RENDERER" name="bBaseline" data="BOOL" value="true" />  <!-- for the bench: O'Neil's original (at 2 samples, 96 slices), every time is also given against it -->
		</attributes>
		<scenes>
			<scene name="Earth">
				<geometry name="earth" type="SPHERE" material="earth" SLICES="EARTH_SLICES" STACKS="EARTH_STACKS">
					<SCALE x="INNER" y="INNER" z="INNER" />
				</geometry>
			</scene>
			<scene name="Atmosphere">
				<geometry name="atmosphere" type="SPHERE" material="atmosphere" SLICES="SKY_SLICES" STACKS="SKY_STACKS">
					<SCALE x="OUTER" y="OUTER" z="OUTER" />
				</geometry>
			</scene>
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
			<materialLib filename="unity.mlib" />
		</materialLibs>
	</assets>
	<pipelines default="globe">
		<!-- Figure 6 -->
		<pipeline name="globe">
			<pass class="default" name="ground">
				<scenes><scene name="Earth" /></scenes>
				<camera name="Globe" />
				<lights><light name="Sun" /></lights>
				<renderTarget name="groundRT" fromLibrary="Unity" />
				<materialMaps>
					<map fromMaterial="earth" toLibrary="Unity" toMaterial="GroundFromSpace" cameraOutside="fOuterRadius" />
					<map fromMaterial="earth" toLibrary="Unity" toMaterial="GroundFromAtmosphere" cameraInside="fOuterRadius" />
				</materialMaps>
			</pass>
			<pass class="default" name="sky">
				<scenes><scene name="Earth" /><scene name="Atmosphere" /></scenes>
				<camera name="Globe" />
				<lights><light name="Sun" /></lights>
				<renderTarget name="skyRT" fromLibrary="Unity" />
				<materialMaps>
					<map fromMaterial="earth" toLibrary="Unity" toMaterial="depthOnly" />
					<map fromMaterial="atmosphere" toLibrary="Unity" toMaterial="SkyFromSpace" cameraOutside="fOuterRadius" />
					<map fromMaterial="atmosphere" toLibrary="Unity" toMaterial="SkyFromAtmosphere" cameraInside="fOuterRadius" />
				</materialMaps>
			</pass>
			<pass class="quad" name="tonemap">
				<viewport name="Main" />
				<material name="compose" fromLibrary="Unity" />
			</pass>
		</pipeline>
		<!-- Figure 7 -->
		<pipeline name="close">
			<pass class="default" name="ground">
				<scenes><scene name="Earth" /></scenes>
				<camera name="Close" />
				<lights><light name="Sun" /></lights>
				<renderTarget name="groundRT" fromLibrary="Unity" />
				<materialMaps>
					<map fromMaterial="earth" toLibrary="Unity" toMaterial="GroundFromSpace" cameraOutside="fOuterRadius" />
					<map fromMaterial="earth" toLibrary="Unity" toMaterial="GroundFromAtmosphere" cameraInside="fOuterRadius" />
				</materialMaps>
			</pass>
			<pass class="default" name="sky">
				<scenes><scene name="Earth" /><scene name="Atmosphere" /></scenes>
				<camera name="Close" />
				<lights><light name="Sun" /></lights>
				<renderTarget name="skyRT" fromLibrary="Unity" />
				<materialMaps>
					<map fromMaterial="earth" toLibrary="Unity" toMaterial="depthOnly" />
					<map fromMaterial="atmosphere" toLibrary="Unity" toMaterial="SkyFromSpace" cameraOutside="fOuterRadius" />
					<map fromMaterial="atmosphere" toLibrary="Unity" toMaterial="SkyFromAtmosphere" cameraInside="fOuterRadius" />
				</materialMaps>
			</pass>
			<pass class="quad" name="tonemap">
				<viewport name="Main" />
				<material name="compose" fromLibrary="Unity" />
			</pass>
		</pipeline>
		<!-- the limb up close -->
		<pipeline name="limb">
			<pass class="default" name="ground">
				<bBenchView value="true" />  <!-- the bench's view: the sky fills much of the frame -->
				<scenes><scene name="Earth" /></scenes>
				<camera name="Limb" />
				<lights><light name="Sun" /></lights>
				<renderTarget name="groundRT" fromLibrary="Unity" />
				<materialMaps>
					<map fromMaterial="earth" toLibrary="Unity" toMaterial="GroundFromSpace" cameraOutside="fOuterRadius" />
					<map fromMaterial="earth" toLibrary="Unity" toMaterial="GroundFromAtmosphere" cameraInside="fOuterRadius" />
				</materialMaps>
			</pass>
			<pass class="default" name="sky">
				<scenes><scene name="Earth" /><scene name="Atmosphere" /></scenes>
				<camera name="Limb" />
				<lights><light name="Sun" /></lights>
				<renderTarget name="skyRT" fromLibrary="Unity" />
				<materialMaps>
					<map fromMaterial="earth" toLibrary="Unity" toMaterial="depthOnly" />
					<map fromMaterial="atmosphere" toLibrary="Unity" toMaterial="SkyFromSpace" cameraOutside="fOuterRadius" />
					<map fromMaterial="atmosphere" toLibrary="Unity" toMaterial="SkyFromAtmosphere" cameraInside="fOuterRadius" />
				</materialMaps>
			</pass>
			<pass class="quad" name="tonemap">
				<viewport name="Main" />
				<material name="compose" fromLibrary="Unity" />
			</pass>
		</pipeline>
	</pipelines>
</project>
