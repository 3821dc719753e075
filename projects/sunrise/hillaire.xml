<?xml version="1.0" ?>
<!-- A sunrise seen from the ground (the seed's Figure 8): the camera on the ground looking at the horizon towards the sun; pipelines 'below', 'rising' and 'high' put the sun at -4, +2 and +25 degrees. Hillaire 2020 ("A Scalable and Production Ready Sky and Atmosphere Rendering Technique", the method in Unreal Engine), ported from the method's description: small transmittance and multiple-scattering LUTs once, the sky-view LUT and the aerial-perspective volume every frame, a per-pixel march from space. Passes ground / sky / tonemap as the scene's other ports; docs/lut-ports.md. -->
<project name="sunrise (Hillaire 2020)" width="512" height="512">
	<assets>
		<constants>
			<!-- the atmosphere: O'Neil's (Kr 0.0025, Km 0.0010, scale depth 0.25, radii 10 / 10.25, ESun 20, g -0.99, wavelengths 0.650 / 0.570 / 0.475 um) read as physics, as nauscat.physics.Atmosphere.oneil does: beta_R = 4 pi Kr / lambda^4 / T, beta_M = 4 pi Km / T (scattering = extinction), scale heights 0.25 T, T = 0.25 -->
			<constant name="BOTTOM_RADIUS" value="10.0" />
			<constant name="TOP_RADIUS" value="10.25" />
			<constant name="RAYLEIGH_R" value="0.7039737048063679" />
			<constant name="RAYLEIGH_G" value="1.1904480318218214" />
			<constant name="RAYLEIGH_B" value="2.468513038785728" />
			<constant name="RAYLEIGH_SCALE_HEIGHT" value="0.0625" />
			<constant name="MIE_SCATTERING" value="0.05026548245743669" sweep="0.05026548245743669 0" sweepGroup="mie" />
			<constant name="MIE_EXTINCTION" value="0.05026548245743669" sweep="0.05026548245743669 0" sweepGroup="mie" />
			<constant name="MIE_SCALE_HEIGHT" value="0.0625" />
			<constant name="MIE_G" value="0.99" />
			<constant name="OZONE" value="0.0" />  <!-- O'Neil's atmosphere has no ozone -->
			<constant name="SUN_IRRADIANCE" value="20.0" />
			<constant name="GROUND_ALBEDO" value="1.0" sweep="1 0" sweepGroup="ground" />  <!-- times the Earth texture (0: a black ground, the model level without the ground's light) -->
			<constant name="GROUND_TEXTURE" value="1.0" />  <!-- 1: the Earth texture times GROUND_ALBEDO; 0: GROUND_ALBEDO alone -->
			<!-- the LUTs (docs/lut-ports.md): sizes and sample counts; -D NAME=VALUE changes them -->
			<constant name="TRANSMITTANCE_WIDTH" value="128" sweep="64 128 256" sweepGroup="transmittance" />  <!-- mu -->
			<constant name="TRANSMITTANCE_HEIGHT" value="32" sweep="16 32 64" sweepGroup="transmittance" />  <!-- r -->
			<constant name="TRANSMITTANCE_STEPS" value="40" sweep="10 20 40" />  <!-- the method's 40 samples, at segment middles -->
			<constant name="MS_SIZE" value="32" sweep="16 32 64" />  <!-- the multiple-scattering LUT: mu_s x altitude -->
			<constant name="MS_DIRECTIONS" value="8" sweep="4 8 16" />  <!-- 8 x 8 = 64 directions over the sphere -->
			<constant name="MS_SAMPLES" value="20" sweep="10 20 40" />  <!-- samples per direction -->
			<constant name="SCATTERING_ORDERS" value="0" sweep="1 0" sweepGroup="orders" />  <!-- 1: single scattering only (no multiple-scattering LUT, no sky light on the ground); 0: every order, as the method approximates them -->
			<constant name="MS_FACTOR" value="1.0" />  <!-- the method's MultipleScatteringFactor: 0 leaves orders >= 2 out -->
			<constant name="SKYVIEW_WIDTH" value="48" sweep="24 48 96" sweepGroup="skyview" />  <!-- the sky-view LUT, every frame: azimuth from the sun -->
			<constant name="SKYVIEW_HEIGHT" value="32" sweep="16 32 64" sweepGroup="skyview" />  <!-- zenith angle -->
			<constant name="SKYVIEW_SAMPLES" value="10" sweep="5 10 20" />
			<constant name="AP_WIDTH" value="16" sweep="8 16 32" sweepGroup="volume" />  <!-- the aerial-perspective volume, every frame: screen x -->
			<constant name="AP_HEIGHT" value="16" sweep="8 16 32" sweepGroup="volume" />  <!-- screen y -->
			<constant name="AP_SLICES" value="16" sweep="8 16 32" sweepGroup="volume" />  <!-- depth slices -->
			<constant name="AP_ATLAS_WIDTH" value="256" sweep="64 256 1024" sweepGroup="volume" />  <!-- AP_WIDTH x AP_SLICES: the slices side by side -->
			<constant name="AP_RANGE" value="0.5" />  <!-- the farthest slice (planet units): past the horizon seen from the sunrise camera (0.45) -->
			<constant name="AP_SAMPLES" value="4" sweep="2 4 8" />  <!-- samples of the farthest slice; slice s: ceil(AP_SAMPLES (s + 1) / AP_SLICES) -->
			<constant name="SKYVIEW_MAX_ALTITUDE" value="0.3" />  <!-- above this fraction of the atmosphere's thickness (stability: the LUT 0.9 % off at 0.3, 2.1 % at 0.49; marched 0.4 %) the sky and the ground are marched per pixel (the sky-view LUT does not resolve the thin band of sky seen from high up) -->
			<constant name="SPACE_SAMPLES" value="8" sweep="4 8 16" />  <!-- per-pixel samples when the camera is outside the atmosphere -->
			<!-- the spheres only say which pixels are ground and which sky (the light is computed on exact spheres) -->
			<constant name="EARTH_SLICES" value="96" sweep="48 96 192" sweepGroup="tessellation" />
			<constant name="EARTH_STACKS" value="64" sweep="32 64 128" sweepGroup="tessellation" />
			<constant name="SKY_SLICES" value="48" />
			<constant name="SKY_STACKS" value="32" />
			<constant name="SKY_MARGIN" value="1.01" />  <!-- at least 1 / (cos(pi / SKY_SLICES) cos(pi / (2 (SKY_STACKS - 1)))) -->
		</constants>
		<attributes>
			<!-- the physical parameters (names shared with the reference: nauscat.physics.Atmosphere) -->
			<attribute type="RENDERER" name="bottomRadius" data="FLOAT" value="BOTTOM_RADIUS" />
			<attribute type="RENDERER" name="topRadius" data="FLOAT" value="TOP_RADIUS" />
			<attribute type="RENDERER" name="rayleighScattering" data="VEC3" x="RAYLEIGH_R" y="RAYLEIGH_G" z="RAYLEIGH_B" />
			<attribute type="RENDERER" name="rayleighScaleHeight" data="FLOAT" value="RAYLEIGH_SCALE_HEIGHT" />
			<attribute type="RENDERER" name="mieScattering" data="VEC3" x="MIE_SCATTERING" y="MIE_SCATTERING" z="MIE_SCATTERING" />
			<attribute type="RENDERER" name="mieExtinction" data="VEC3" x="MIE_EXTINCTION" y="MIE_EXTINCTION" z="MIE_EXTINCTION" />
			<attribute type="RENDERER" name="mieScaleHeight" data="FLOAT" value="MIE_SCALE_HEIGHT" />
			<attribute type="RENDERER" name="mieG" data="FLOAT" value="MIE_G" />
			<attribute type="RENDERER" name="ozoneAbsorption" data="VEC3" x="OZONE" y="OZONE" z="OZONE" />
			<attribute type="RENDERER" name="ozoneCenter" data="FLOAT" value="0.1" />  <!-- Earth's 25 km of 60, scaled; unused while OZONE is 0 -->
			<attribute type="RENDERER" name="ozoneWidth" data="FLOAT" value="0.125" />  <!-- full width of the tent profile -->
			<attribute type="RENDERER" name="groundAlbedo" data="VEC3" x="GROUND_ALBEDO" y="GROUND_ALBEDO" z="GROUND_ALBEDO" />
			<attribute type="RENDERER" name="sunIrradiance" data="VEC3" x="SUN_IRRADIANCE" y="SUN_IRRADIANCE" z="SUN_IRRADIANCE" />
			<attribute type="RENDERER" name="fExposure" data="FLOAT" value="0.8" />  <!-- the tone map's, as the scene's other ports -->
			<!-- the LUTs -->
			<attribute type="RENDERER" name="transmittanceSteps" data="INT" value="TRANSMITTANCE_STEPS" />
			<attribute type="RENDERER" name="msDirections" data="INT" value="MS_DIRECTIONS" />
			<attribute type="RENDERER" name="msSamples" data="INT" value="MS_SAMPLES" />
			<attribute type="RENDERER" name="msFactor" data="FLOAT" value="MS_FACTOR" />
			<attribute type="RENDERER" name="skyViewSamples" data="INT" value="SKYVIEW_SAMPLES" />
			<attribute type="RENDERER" name="apSize" data="VEC3" x="AP_WIDTH" y="AP_HEIGHT" z="AP_SLICES" />
			<attribute type="RENDERER" name="apAtlasWidth" data="INT" value="AP_ATLAS_WIDTH" />
			<attribute type="RENDERER" name="apRange" data="FLOAT" value="AP_RANGE" />
			<attribute type="RENDERER" name="apSamples" data="INT" value="AP_SAMPLES" />
			<attribute type="RENDERER" name="spaceSamples" data="INT" value="SPACE_SAMPLES" />
			<attribute type="RENDERER" name="skyViewMaxAltitude" data="FLOAT" value="SKYVIEW_MAX_ALTITUDE" />
			<attribute type="RENDERER" name="bSkyToneMapped" data="BOOL" value="false" />  <!-- for the studies: the sky pass holds linear radiance -->
			<attribute type="PASS" name="bBenchView" data="BOOL" value="false" />  <!-- for nauscat bench: true in a pass of the view it measures -->
			<attribute type="RENDERER" name="bGroundToneMapped" data="BOOL" value="false" />  <!-- for the studies: so does the ground pass -->
			<attribute type="RENDERER" name="fGroundTexture" data="FLOAT" value="GROUND_TEXTURE" />  <!-- 1: the Earth texture times groundAlbedo; 0: groundAlbedo alone (the uniform albedo the reference computes; the studies set it) -->
			<attribute type="RENDERER" name="scatteringOrders" data="INT" value="SCATTERING_ORDERS" />
		</attributes>
		<scenes>
			<scene name="Earth">
				<geometry name="earth" type="SPHERE" material="earth" SLICES="EARTH_SLICES" STACKS="EARTH_STACKS">
					<SCALE x="BOTTOM_RADIUS" y="BOTTOM_RADIUS" z="BOTTOM_RADIUS" />
				</geometry>
			</scene>
			<!-- a little larger than the atmosphere, so that its facets contain the sphere topRadius (the
			     sky shader finds the exact rays; pixels past the atmosphere get nothing) -->
			<scene name="Atmosphere">
				<SCALE x="SKY_MARGIN" y="SKY_MARGIN" z="SKY_MARGIN" />
				<geometry name="atmosphere" type="SPHERE" material="atmosphere" SLICES="SKY_SLICES" STACKS="SKY_STACKS">
					<SCALE x="TOP_RADIUS" y="TOP_RADIUS" z="TOP_RADIUS" />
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
			<materialLib filename="hillaire.mlib" />
		</materialLibs>
	</assets>
	<pipelines default="rising">
		<!-- the sun 4 degrees below the horizon -->
		<pipeline name="below">
			<!-- the volume's atlas size against its logical size, before anything runs -->
			<!-- once (RUN_ONCE): the transmittance and multiple-scattering LUTs -->
			<pass class="quad" name="transmittance">
				<mode value="RUN_ONCE" />
				<renderTarget name="transmittanceRT" fromLibrary="Hillaire" />
				<material name="transmittance" fromLibrary="Hillaire" />
			</pass>
			<pass class="quad" name="multipleScattering">
				<mode value="RUN_ONCE" />
				<renderTarget name="multipleScatteringRT" fromLibrary="Hillaire" />
				<material name="multipleScattering" fromLibrary="Hillaire" />
			</pass>
			<!-- every frame: the sky-view LUT and the aerial-perspective volume (camera inside the atmosphere; from space they draw nothing) -->
			<pass class="quad" name="skyView">
				<camera name="Ground" />
				<lights><light name="SunBelow" /></lights>
				<renderTarget name="skyViewRT" fromLibrary="Hillaire" />
				<material name="nothing" fromLibrary="Hillaire" />
				<materialMaps>
					<map fromMaterial="__Quad" toLibrary="Hillaire" toMaterial="skyView" cameraInside="topRadius" />
				</materialMaps>
			</pass>
			<pass class="quad" name="aerialPerspective">
				<camera name="Ground" />
				<lights><light name="SunBelow" /></lights>
				<renderTarget name="aerialPerspectiveRT" fromLibrary="Hillaire" />
				<material name="nothing" fromLibrary="Hillaire" />
				<materialMaps>
					<map fromMaterial="__Quad" toLibrary="Hillaire" toMaterial="aerialPerspective" cameraInside="topRadius" />
				</materialMaps>
			</pass>
			<!-- every frame: inside the atmosphere the LUTs, outside a per-pixel march -->
			<pass class="default" name="ground">
				<scenes><scene name="Earth" /></scenes>
				<camera name="Ground" />
				<lights><light name="SunBelow" /></lights>
				<renderTarget name="groundRT" fromLibrary="Hillaire" />
				<materialMaps>
					<map fromMaterial="earth" toLibrary="Hillaire" toMaterial="groundFromAtmosphere" cameraInside="topRadius" />
					<map fromMaterial="earth" toLibrary="Hillaire" toMaterial="groundFromSpace" cameraOutside="topRadius" />
				</materialMaps>
			</pass>
			<pass class="default" name="sky">
				<scenes><scene name="Earth" /><scene name="Atmosphere" /></scenes>
				<camera name="Ground" />
				<lights><light name="SunBelow" /></lights>
				<renderTarget name="skyRT" fromLibrary="Hillaire" />
				<materialMaps>
					<map fromMaterial="earth" toLibrary="Hillaire" toMaterial="depthOnly" />
					<map fromMaterial="atmosphere" toLibrary="Hillaire" toMaterial="skyFromAtmosphere" cameraInside="topRadius" />
					<map fromMaterial="atmosphere" toLibrary="Hillaire" toMaterial="skyFromSpace" cameraOutside="topRadius" />
				</materialMaps>
			</pass>
			<pass class="quad" name="tonemap">
				<viewport name="Main" />
				<material name="tonemap" fromLibrary="Hillaire" />
			</pass>
		</pipeline>
		<!-- 2 degrees above it -->
		<pipeline name="rising">
			<!-- the volume's atlas size against its logical size, before anything runs -->
			<!-- once (RUN_ONCE): the transmittance and multiple-scattering LUTs -->
			<pass class="quad" name="transmittance">
				<bBenchView value="true" />  <!-- the bench's view: the sky fills much of the frame -->
				<mode value="RUN_ONCE" />
				<renderTarget name="transmittanceRT" fromLibrary="Hillaire" />
				<material name="transmittance" fromLibrary="Hillaire" />
			</pass>
			<pass class="quad" name="multipleScattering">
				<mode value="RUN_ONCE" />
				<renderTarget name="multipleScatteringRT" fromLibrary="Hillaire" />
				<material name="multipleScattering" fromLibrary="Hillaire" />
			</pass>
			<!-- every frame: the sky-view LUT and the aerial-perspective volume (camera inside the atmosphere; from space they draw nothing) -->
			<pass class="quad" name="skyView">
				<camera name="Ground" />
				<lights><light name="SunRising" /></lights>
				<renderTarget name="skyViewRT" fromLibrary="Hillaire" />
				<material name="nothing" fromLibrary="Hillaire" />
				<materialMaps>
					<map fromMaterial="__Quad" toLibrary="Hillaire" toMaterial="skyView" cameraInside="topRadius" />
				</materialMaps>
			</pass>
			<pass class="quad" name="aerialPerspective">
				<camera name="Ground" />
				<lights><light name="SunRising" /></lights>
				<renderTarget name="aerialPerspectiveRT" fromLibrary="Hillaire" />
				<material name="nothing" fromLibrary="Hillaire" />
				<materialMaps>
					<map fromMaterial="__Quad" toLibrary="Hillaire" toMaterial="aerialPerspective" cameraInside="topRadius" />
				</materialMaps>
			</pass>
			<!-- every frame: inside the atmosphere the LUTs, outside a per-pixel march -->
			<pass class="default" name="ground">
				<scenes><scene name="Earth" /></scenes>
				<camera name="Ground" />
				<lights><light name="SunRising" /></lights>
				<renderTarget name="groundRT" fromLibrary="Hillaire" />
				<materialMaps>
					<map fromMaterial="earth" toLibrary="Hillaire" toMaterial="groundFromAtmosphere" cameraInside="topRadius" />
					<map fromMaterial="earth" toLibrary="Hillaire" toMaterial="groundFromSpace" cameraOutside="topRadius" />
				</materialMaps>
			</pass>
			<pass class="default" name="sky">
				<scenes><scene name="Earth" /><scene name="Atmosphere" /></scenes>
				<camera name="Ground" />
				<lights><light name="SunRising" /></lights>
				<renderTarget name="skyRT" fromLibrary="Hillaire" />
				<materialMaps>
					<map fromMaterial="earth" toLibrary="Hillaire" toMaterial="depthOnly" />
					<map fromMaterial="atmosphere" toLibrary="Hillaire" toMaterial="skyFromAtmosphere" cameraInside="topRadius" />
					<map fromMaterial="atmosphere" toLibrary="Hillaire" toMaterial="skyFromSpace" cameraOutside="topRadius" />
				</materialMaps>
			</pass>
			<pass class="quad" name="tonemap">
				<viewport name="Main" />
				<material name="tonemap" fromLibrary="Hillaire" />
			</pass>
		</pipeline>
		<!-- 25 degrees above it -->
		<pipeline name="high">
			<!-- the volume's atlas size against its logical size, before anything runs -->
			<!-- once (RUN_ONCE): the transmittance and multiple-scattering LUTs -->
			<pass class="quad" name="transmittance">
				<mode value="RUN_ONCE" />
				<renderTarget name="transmittanceRT" fromLibrary="Hillaire" />
				<material name="transmittance" fromLibrary="Hillaire" />
			</pass>
			<pass class="quad" name="multipleScattering">
				<mode value="RUN_ONCE" />
				<renderTarget name="multipleScatteringRT" fromLibrary="Hillaire" />
				<material name="multipleScattering" fromLibrary="Hillaire" />
			</pass>
			<!-- every frame: the sky-view LUT and the aerial-perspective volume (camera inside the atmosphere; from space they draw nothing) -->
			<pass class="quad" name="skyView">
				<camera name="Ground" />
				<lights><light name="SunHigh" /></lights>
				<renderTarget name="skyViewRT" fromLibrary="Hillaire" />
				<material name="nothing" fromLibrary="Hillaire" />
				<materialMaps>
					<map fromMaterial="__Quad" toLibrary="Hillaire" toMaterial="skyView" cameraInside="topRadius" />
				</materialMaps>
			</pass>
			<pass class="quad" name="aerialPerspective">
				<camera name="Ground" />
				<lights><light name="SunHigh" /></lights>
				<renderTarget name="aerialPerspectiveRT" fromLibrary="Hillaire" />
				<material name="nothing" fromLibrary="Hillaire" />
				<materialMaps>
					<map fromMaterial="__Quad" toLibrary="Hillaire" toMaterial="aerialPerspective" cameraInside="topRadius" />
				</materialMaps>
			</pass>
			<!-- every frame: inside the atmosphere the LUTs, outside a per-pixel march -->
			<pass class="default" name="ground">
				<scenes><scene name="Earth" /></scenes>
				<camera name="Ground" />
				<lights><light name="SunHigh" /></lights>
				<renderTarget name="groundRT" fromLibrary="Hillaire" />
				<materialMaps>
					<map fromMaterial="earth" toLibrary="Hillaire" toMaterial="groundFromAtmosphere" cameraInside="topRadius" />
					<map fromMaterial="earth" toLibrary="Hillaire" toMaterial="groundFromSpace" cameraOutside="topRadius" />
				</materialMaps>
			</pass>
			<pass class="default" name="sky">
				<scenes><scene name="Earth" /><scene name="Atmosphere" /></scenes>
				<camera name="Ground" />
				<lights><light name="SunHigh" /></lights>
				<renderTarget name="skyRT" fromLibrary="Hillaire" />
				<materialMaps>
					<map fromMaterial="earth" toLibrary="Hillaire" toMaterial="depthOnly" />
					<map fromMaterial="atmosphere" toLibrary="Hillaire" toMaterial="skyFromAtmosphere" cameraInside="topRadius" />
					<map fromMaterial="atmosphere" toLibrary="Hillaire" toMaterial="skyFromSpace" cameraOutside="topRadius" />
				</materialMaps>
			</pass>
			<pass class="quad" name="tonemap">
				<viewport name="Main" />
				<material name="tonemap" fromLibrary="Hillaire" />
			</pass>
		</pipeline>
	</pipelines>
</project>
