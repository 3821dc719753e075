<?xml version="1.0" ?>
<!-- A sunrise seen from the ground (the seed's Figure 8, which is Scrawk's Unity project seen from the ground): Scrawk's ground scene (FromAtmoshpere.unity with the EarthFromAtmosphere prefab) at its own scale: planet radius 10000, atmosphere 10250, the camera 1 unit above the ground at (0, 10001, 0). Pipelines 'below', 'rising' and 'high' put the sun at -4, +2 and +25 degrees above the camera's true horizontal (the visible horizon dips 0.81 degrees from 1 unit up: -3.19, +2.81, +25.81 above it); PROJECT.xml#NAME. Unity port: GroundFromAtmosphere and SkyFromAtmosphere, per vertex, 2 samples, ESun 20, exposure 0.8. At this radius the ground shaders' unscaled camera-density term exp((Ri - h)/fScaleDepth) is exp(-4) = 0.018, so the ground is a dark green (unity-r10.xml is the same port at radius 10: exp(-0.04), a bright ground). -->
<project name="Sunrise (Unity port, Scrawk's scale)" width="512" height="512">
	<assets>
		<constants>
			<constant name="INNER" value="10000.0" />  <!-- the planet's radius: the prefab's scale 10000 -->
			<constant name="OUTER" value="10250.0" />  <!-- 1.025 x the radius (Atmosphere.cs) -->
			<constant name="SCALE_DEPTH" value="0.25" />
			<constant name="KR" value="0.0025" />
			<constant name="KM" value="0.0010" sweep="0.0010 0" sweepGroup="mie" />
			<constant name="SAMPLES" value="2" sweep="1 2 3 5 10 20" />  <!-- samples per ray; -D SAMPLES=10 for more -->
			<!-- the camera stands over the sphere's pole (+y), so the stacks are rings around it, 0.044 degrees
			     (7.7 units) apart: fine enough that the per-vertex ground is within 1 8-bit level on average of
			     the per-pixel evaluation (128 stacks put the whole visible ground, out to the horizon 141 units
			     away, inside the first ring). Scrawk's sphere.obj could not be read: its resolution is unknown. -->
			<constant name="EARTH_SLICES" value="64" sweep="32 64 128" sweepGroup="tessellation" />
			<constant name="EARTH_STACKS" value="4096" sweep="1024 2048 4096" sweepGroup="tessellation" />
			<constant name="SKY_SLICES" value="128" sweep="32 96 256" sweepGroup="tessellation" />
			<constant name="SKY_STACKS" value="96" sweep="21 64 171" sweepGroup="tessellation" />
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
			<!-- Scrawk's camera: 1 unit above the ground (0.004 of the thickness), over the pole, the zenith +y; looking
			     at the horizon towards the sun, 6.8 degrees up. FOV 60 is Unity's default vertical field of view and
			     NEAR 0.3 its default near plane (the scene file could not be read to confirm them); FAR 11000 is
			     the scene's far clip ("a tad over ten thousand", Scrawk's README) -->
			<camera name="Ground">
				<viewport name="Main" />
				<TYPE value="PERSPECTIVE" />
				<FOV value="60" />
				<NEAR value="0.3" />
				<FAR value="11000" />
				<POSITION x="0" y="10001" z="0" />
				<VIEW x="1" y="0.12" z="0" />
				<UP x="0" y="1" z="0" />
			</camera>
		</cameras>
		<lights>
			<!-- Scrawk's sun has no scripted path: RotateLight.cs turns the light with the mouse (a vertical drag
			     about its local x axis: its elevation). The stages are three points on that path, in the view's
			     vertical plane. Elevations are above the camera's true horizontal; from 1 unit up the visible
			     horizon dips acos(10000/10001) = 0.81 degrees. -->
			<!-- below the horizon (-4 degrees: 3.19 below the visible horizon) -->
			<light name="SunBelow">
				<DIRECTION x="-0.99756" y="0.06976" z="0.0" />
			</light>
			<!-- just above it (+2 degrees: 2.81 above the visible horizon) -->
			<light name="SunRising">
				<DIRECTION x="-0.99939" y="-0.03490" z="0.0" />
			</light>
			<!-- higher (+25 degrees) -->
			<light name="SunHigh">
				<DIRECTION x="-0.90631" y="-0.42262" z="0.0" />
			</light>
		</lights>
		<materialLibs>
			<materialLib filename="unity.mlib" />
		</materialLibs>
	</assets>
	<pipelines default="rising">
		<pipeline name="below">
			<pass class="default" name="ground">
				<scenes><scene name="Earth" /></scenes>
				<camera name="Ground" />
				<lights><light name="SunBelow" /></lights>
				<renderTarget name="groundRT" fromLibrary="Unity" />
				<materialMaps>
					<map fromMaterial="earth" toLibrary="Unity" toMaterial="GroundFromSpace" cameraOutside="fOuterRadius" />
					<map fromMaterial="earth" toLibrary="Unity" toMaterial="GroundFromAtmosphere" cameraInside="fOuterRadius" />
				</materialMaps>
			</pass>
			<pass class="default" name="sky">
				<scenes><scene name="Earth" /><scene name="Atmosphere" /></scenes>
				<camera name="Ground" />
				<lights><light name="SunBelow" /></lights>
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
		<pipeline name="rising">
			<pass class="default" name="ground">
				<scenes><scene name="Earth" /></scenes>
				<camera name="Ground" />
				<lights><light name="SunRising" /></lights>
				<renderTarget name="groundRT" fromLibrary="Unity" />
				<materialMaps>
					<map fromMaterial="earth" toLibrary="Unity" toMaterial="GroundFromSpace" cameraOutside="fOuterRadius" />
					<map fromMaterial="earth" toLibrary="Unity" toMaterial="GroundFromAtmosphere" cameraInside="fOuterRadius" />
				</materialMaps>
			</pass>
			<pass class="default" name="sky">
				<scenes><scene name="Earth" /><scene name="Atmosphere" /></scenes>
				<camera name="Ground" />
				<lights><light name="SunRising" /></lights>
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
		<pipeline name="high">
			<pass class="default" name="ground">
				<scenes><scene name="Earth" /></scenes>
				<camera name="Ground" />
				<lights><light name="SunHigh" /></lights>
				<renderTarget name="groundRT" fromLibrary="Unity" />
				<materialMaps>
					<map fromMaterial="earth" toLibrary="Unity" toMaterial="GroundFromSpace" cameraOutside="fOuterRadius" />
					<map fromMaterial="earth" toLibrary="Unity" toMaterial="GroundFromAtmosphere" cameraInside="fOuterRadius" />
				</materialMaps>
			</pass>
			<pass class="default" name="sky">
				<scenes><scene name="Earth" /><scene name="Atmosphere" /></scenes>
				<camera name="Ground" />
				<lights><light name="SunHigh" /></lights>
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
