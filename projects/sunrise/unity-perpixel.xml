<?xml version="1.0" ?>
<!-- A sunrise seen from the ground (the seed's Figure 8): the camera on the ground looking at the horizon towards the sun; pipelines 'below', 'rising' and 'high' put the sun at -4, +2 and +25 degrees (PROJECT.xml#NAME). Per-pixel evaluation of the Unity port's math. -->
<project name="Sunrise (Unity port, per pixel)" width="512" height="512">
	<assets>
		<constants>
			<constant name="INNER" value="10.0" />  <!-- the planet's radius -->
			<constant name="OUTER" value="10.25" />  <!-- the top of the atmosphere -->
			<constant name="SCALE_DEPTH" value="0.25" />
			<constant name="KR" value="0.0025" />
			<constant name="KM" value="0.0010" sweep="0.0010 0" sweepGroup="mie" />
			<constant name="SAMPLES" value="2" sweep="1 2 3 5 10 20" />  <!-- samples per ray; -D SAMPLES=10 for more -->
			<constant name="EARTH_SLICES" value="256" />  <!-- fine enough that the camera stays above the facets -->
			<constant name="EARTH_STACKS" value="128" />
			<constant name="SKY_SLICES" value="128" />
			<constant name="SKY_STACKS" value="96" />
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
			<attribute type="RENDERER" name="fExposure" data="FLOAT" value="0.8" />
			<attribute type="RENDERER" name="bSkyToneMapped" data="BOOL" value="true" />  <!-- for the studies: the sky pass holds 1 - exp(-fExposure L), not L -->
			<attribute type="PASS" name="bBenchView" data="BOOL" value="false" />  <!-- for nauscat bench: true in a pass of the view it measures -->
			<attribute type="RENDERER" name="scatteringOrders" data="INT" value="1" />  <!-- for the studies: O'Neil's model is single scattering; no bGroundToneMapped: the ground is a texture coloured by the atmosphere, not a radiance the reference computes -->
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
			<!-- on the ground at the equator (0.04 of the thickness up), looking at the horizon towards the sun; the zenith is +z -->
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
			<!-- just below the horizon (-4 degrees; from 0.01 up the horizon dips 2.6) -->
			<light name="SunBelow">
				<DIRECTION x="-0.99756" y="0.0" z="0.06976" />
			</light>
			<!-- just above it (+2 degrees) -->
			<light name="SunRising">
				<DIRECTION x="-0.99939" y="0.0" z="-0.03490" />
			</light>
			<!-- higher (+25 degrees) -->
			<light name="SunHigh">
				<DIRECTION x="-0.90631" y="0.0" z="-0.42262" />
			</light>
		</lights>
		<materialLibs>
			<materialLib filename="unity-perpixel.mlib" />
		</materialLibs>
	</assets>
	<pipelines default="rising">
		<pipeline name="below">
			<pass class="default" name="ground">
				<scenes><scene name="Earth" /></scenes>
				<camera name="Ground" />
				<lights><light name="SunBelow" /></lights>
				<renderTarget name="groundRT" fromLibrary="UnityPerPixel" />
				<materialMaps>
					<map fromMaterial="earth" toLibrary="UnityPerPixel" toMaterial="GroundFromSpace" cameraOutside="fOuterRadius" />
					<map fromMaterial="earth" toLibrary="UnityPerPixel" toMaterial="GroundFromAtmosphere" cameraInside="fOuterRadius" />
				</materialMaps>
			</pass>
			<pass class="default" name="sky">
				<scenes><scene name="Earth" /><scene name="Atmosphere" /></scenes>
				<camera name="Ground" />
				<lights><light name="SunBelow" /></lights>
				<renderTarget name="skyRT" fromLibrary="UnityPerPixel" />
				<materialMaps>
					<map fromMaterial="earth" toLibrary="UnityPerPixel" toMaterial="depthOnly" />
					<map fromMaterial="atmosphere" toLibrary="UnityPerPixel" toMaterial="SkyFromSpace" cameraOutside="fOuterRadius" />
					<map fromMaterial="atmosphere" toLibrary="UnityPerPixel" toMaterial="SkyFromAtmosphere" cameraInside="fOuterRadius" />
				</materialMaps>
			</pass>
			<pass class="quad" name="tonemap">
				<viewport name="Main" />
				<material name="compose" fromLibrary="UnityPerPixel" />
			</pass>
		</pipeline>
		<pipeline name="rising">
			<pass class="default" name="ground">
				<bBenchView value="true" />  <!-- the bench's view: the sky fills much of the frame -->
				<scenes><scene name="Earth" /></scenes>
				<camera name="Ground" />
				<lights><light name="SunRising" /></lights>
				<renderTarget name="groundRT" fromLibrary="UnityPerPixel" />
				<materialMaps>
					<map fromMaterial="earth" toLibrary="UnityPerPixel" toMaterial="GroundFromSpace" cameraOutside="fOuterRadius" />
					<map fromMaterial="earth" toLibrary="UnityPerPixel" toMaterial="GroundFromAtmosphere" cameraInside="fOuterRadius" />
				</materialMaps>
			</pass>
			<pass class="default" name="sky">
				<scenes><scene name="Earth" /><scene name="Atmosphere" /></scenes>
				<camera name="Ground" />
				<lights><light name="SunRising" /></lights>
				<renderTarget name="skyRT" fromLibrary="UnityPerPixel" />
				<materialMaps>
					<map fromMaterial="earth" toLibrary="UnityPerPixel" toMaterial="depthOnly" />
					<map fromMaterial="atmosphere" toLibrary="UnityPerPixel" toMaterial="SkyFromSpace" cameraOutside="fOuterRadius" />
					<map fromMaterial="atmosphere" toLibrary="UnityPerPixel" toMaterial="SkyFromAtmosphere" cameraInside="fOuterRadius" />
				</materialMaps>
			</pass>
			<pass class="quad" name="tonemap">
				<viewport name="Main" />
				<material name="compose" fromLibrary="UnityPerPixel" />
			</pass>
		</pipeline>
		<pipeline name="high">
			<pass class="default" name="ground">
				<scenes><scene name="Earth" /></scenes>
				<camera name="Ground" />
				<lights><light name="SunHigh" /></lights>
				<renderTarget name="groundRT" fromLibrary="UnityPerPixel" />
				<materialMaps>
					<map fromMaterial="earth" toLibrary="UnityPerPixel" toMaterial="GroundFromSpace" cameraOutside="fOuterRadius" />
					<map fromMaterial="earth" toLibrary="UnityPerPixel" toMaterial="GroundFromAtmosphere" cameraInside="fOuterRadius" />
				</materialMaps>
			</pass>
			<pass class="default" name="sky">
				<scenes><scene name="Earth" /><scene name="Atmosphere" /></scenes>
				<camera name="Ground" />
				<lights><light name="SunHigh" /></lights>
				<renderTarget name="skyRT" fromLibrary="UnityPerPixel" />
				<materialMaps>
					<map fromMaterial="earth" toLibrary="UnityPerPixel" toMaterial="depthOnly" />
					<map fromMaterial="atmosphere" toLibrary="UnityPerPixel" toMaterial="SkyFromSpace" cameraOutside="fOuterRadius" />
					<map fromMaterial="atmosphere" toLibrary="UnityPerPixel" toMaterial="SkyFromAtmosphere" cameraInside="fOuterRadius" />
				</materialMaps>
			</pass>
			<pass class="quad" name="tonemap">
				<viewport name="Main" />
				<material name="compose" fromLibrary="UnityPerPixel" />
			</pass>
		</pipeline>
	</pipelines>
</project>
