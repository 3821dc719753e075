<?xml version="1.0" ?>
<!-- A sunrise seen from the ground (the seed's Figure 8): the camera on the ground looking at the horizon towards the sun; pipelines 'below', 'rising' and 'high' put the sun at -4, +2 and +25 degrees. Bruneton 2017 ("Precomputed Atmospheric Scattering: a New Implementation"), ported from the method's description: transmittance, irradiance and 4D scattering tables with every order of scattering computed once (RUN_ONCE passes), then a constant-time lookup per pixel. Passes ground / sky / tonemap as the scene's other ports; docs/lut-ports.md. -->
<project name="sunrise (Bruneton 2017)" width="512" height="512">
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
			<!-- the tables (docs/lut-ports.md): sizes, sample and direction counts; -D NAME=VALUE changes them -->
			<constant name="TRANSMITTANCE_WIDTH" value="128" sweep="64 128 256" sweepGroup="transmittance" />  <!-- mu -->
			<constant name="TRANSMITTANCE_HEIGHT" value="32" sweep="16 32 64" sweepGroup="transmittance" />  <!-- r -->
			<constant name="TRANSMITTANCE_STEPS" value="64" sweep="16 32 64" />  <!-- trapezoid intervals -->
			<constant name="IRRADIANCE_WIDTH" value="32" sweep="16 32 64" sweepGroup="irradiance" />  <!-- mu_s -->
			<constant name="IRRADIANCE_HEIGHT" value="8" sweep="4 8 16" sweepGroup="irradiance" />  <!-- r -->
			<constant name="SCAT_R" value="16" sweep="8 16 32" sweepGroup="single" />  <!-- the single-scattering table: r, mu, mu_s, nu texels -->
			<constant name="SCAT_MU" value="64" sweep="32 64 128" sweepGroup="single" />
			<constant name="SCAT_MU_S" value="16" sweep="8 16 32" sweepGroup="single" />
			<constant name="SCAT_NU" value="8" sweep="4 8 8" sweepGroup="single" />
			<constant name="SCAT_WIDTH" value="128" sweep="32 128 256" sweepGroup="single" />  <!-- its atlas: SCAT_NU x SCAT_MU_S -->
			<constant name="SCAT_HEIGHT" value="1024" sweep="256 1024 4096" sweepGroup="single" />  <!-- SCAT_R x SCAT_MU -->
			<constant name="SINGLE_STEPS" value="24" sweep="12 24 48" />  <!-- midpoint segments along each ray -->
			<constant name="MS_R" value="8" sweep="4 8 16" sweepGroup="multiple" />  <!-- the multiple-scattering tables (orders >= 2): r, mu, mu_s, nu -->
			<constant name="MS_MU" value="64" sweep="32 64 64" sweepGroup="multiple" />
			<constant name="MS_MU_S" value="16" sweep="8 16 32" sweepGroup="multiple" />
			<constant name="MS_NU" value="8" sweep="4 8 8" sweepGroup="multiple" />
			<constant name="MS_WIDTH" value="128" sweep="32 128 256" sweepGroup="multiple" />  <!-- MS_NU x MS_MU_S -->
			<constant name="MS_HEIGHT" value="512" sweep="128 512 1024" sweepGroup="multiple" />  <!-- MS_R x MS_MU -->
			<constant name="MS_STEPS" value="8" sweep="4 8 16" />  <!-- trapezoid intervals along each ray -->
			<constant name="J_R" value="8" sweep="4 8 16" sweepGroup="density" />  <!-- the scattering density table of each order: r, mu, mu_s, nu -->
			<constant name="J_MU" value="32" sweep="16 32 64" sweepGroup="density" />
			<constant name="J_MU_S" value="16" sweep="8 16 16" sweepGroup="density" />
			<constant name="J_NU" value="4" sweep="4 4 8" sweepGroup="density" />
			<constant name="J_WIDTH" value="64" sweep="32 64 128" sweepGroup="density" />  <!-- J_NU x J_MU_S -->
			<constant name="J_HEIGHT" value="256" sweep="64 256 1024" sweepGroup="density" />  <!-- J_R x J_MU -->
			<constant name="DENSITY_DIRECTIONS" value="16" sweep="8 16 32" sweepGroup="density directions" />  <!-- theta rows of the scattering density's sphere (half above the horizon) -->
			<constant name="DENSITY_AZIMUTHS" value="8" sweep="4 8 16" sweepGroup="density directions" />  <!-- its phi columns -->
			<constant name="DENSITY_DIRECTIONS_HIGH" value="16" sweep="8 16" sweepGroup="density directions high" />  <!-- the same for the densities of orders 3 and up (from the smoother light of orders 2 and up) -->
			<constant name="DENSITY_AZIMUTHS_HIGH" value="4" sweep="4 8" sweepGroup="density directions high" />
			<constant name="IRRADIANCE_DIRECTIONS" value="8" sweep="4 8 16" />  <!-- theta rows of the irradiance's hemisphere (x 4 in phi) -->
			<constant name="SCATTERING_ORDERS" value="6" sweep="1 2 4 6" sweepGroup="orders" />  <!-- 1: single scattering only; at most 8 (the passes there are) -->
			<constant name="SLICE_NU" value="32" sweep="16 32 64" />  <!-- the sky-view slice, every frame inside the atmosphere: nu columns (slice.glsl) -->
			<constant name="SLICE_MU" value="64" sweep="32 64 128" />  <!-- its mu rows (half above the horizon) -->
			<constant name="GROUND_LIGHT_SIZE" value="256" sweep="64 256 1024" />  <!-- texels of the ground's 1D tables -->
			<constant name="MU_S_MIN" value="-0.25" />  <!-- the lowest sun cosine in the tables (O'Neil's top sees the sun down to -0.2195) -->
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
			<!-- the tables -->
			<attribute type="RENDERER" name="transmittanceSteps" data="INT" value="TRANSMITTANCE_STEPS" />
			<attribute type="RENDERER" name="singleScatteringSize" data="VEC4" x="SCAT_R" y="SCAT_MU" z="SCAT_MU_S" w="SCAT_NU" />
			<attribute type="RENDERER" name="singleScatteringSteps" data="INT" value="SINGLE_STEPS" />
			<attribute type="RENDERER" name="multipleScatteringSize" data="VEC4" x="MS_R" y="MS_MU" z="MS_MU_S" w="MS_NU" />
			<attribute type="RENDERER" name="multipleScatteringSteps" data="INT" value="MS_STEPS" />
			<attribute type="RENDERER" name="densitySize" data="VEC4" x="J_R" y="J_MU" z="J_MU_S" w="J_NU" />
			<attribute type="RENDERER" name="densityDirections" data="INT" value="DENSITY_DIRECTIONS" />
			<attribute type="RENDERER" name="densityAzimuths" data="INT" value="DENSITY_AZIMUTHS" />
			<attribute type="RENDERER" name="densityDirectionsHigh" data="INT" value="DENSITY_DIRECTIONS_HIGH" />
			<attribute type="RENDERER" name="densityAzimuthsHigh" data="INT" value="DENSITY_AZIMUTHS_HIGH" />
			<attribute type="RENDERER" name="irradianceDirections" data="INT" value="IRRADIANCE_DIRECTIONS" />
			<attribute type="RENDERER" name="scatteringOrders" data="INT" value="SCATTERING_ORDERS" />
			<attribute type="RENDERER" name="sliceSize" data="VEC2" x="SLICE_NU" y="SLICE_MU" />
			<attribute type="RENDERER" name="muSMin" data="FLOAT" value="MU_S_MIN" />
			<attribute type="RENDERER" name="scatteringAtlas" data="VEC4" x="SCAT_WIDTH" y="SCAT_HEIGHT" z="MS_WIDTH" w="MS_HEIGHT" />
			<attribute type="RENDERER" name="densityAtlas" data="VEC2" x="J_WIDTH" y="J_HEIGHT" />
			<!-- which scattering order a pass works on -->
			<attribute type="PASS" name="scatteringOrder" data="INT" value="0" />
			<attribute type="RENDERER" name="bSkyToneMapped" data="BOOL" value="false" />  <!-- for the studies: the sky pass holds linear radiance -->
			<attribute type="PASS" name="bBenchView" data="BOOL" value="false" />  <!-- for nauscat bench: true in a pass of the view it measures -->
			<attribute type="RENDERER" name="bGroundToneMapped" data="BOOL" value="false" />  <!-- for the studies: so does the ground pass -->
			<attribute type="RENDERER" name="fGroundTexture" data="FLOAT" value="GROUND_TEXTURE" />  <!-- 1: the Earth texture times groundAlbedo; 0: groundAlbedo alone (the uniform albedo the reference computes; the studies set it) -->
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
			<materialLib filename="bruneton.mlib" />
		</materialLibs>
	</assets>
	<pipelines default="rising">
		<!-- the sun 4 degrees below the horizon -->
		<pipeline name="below">
			<!-- the tables' atlas sizes against their logical sizes, before anything runs -->
			<!-- the precomputation, once (RUN_ONCE): transmittance, direct irradiance, single scattering, then orders 2..8 (density, the irradiance of the order before, scattering); orders beyond SCATTERING_ORDERS pass the sums on -->
			<pass class="quad" name="transmittance">
				<mode value="RUN_ONCE" />
				<renderTarget name="transmittanceRT" fromLibrary="Bruneton" />
				<material name="transmittance" fromLibrary="Bruneton" />
			</pass>
			<pass class="quad" name="directIrradiance">
				<mode value="RUN_ONCE" />
				<renderTarget name="directIrradianceRT" fromLibrary="Bruneton" />
				<material name="directIrradiance" fromLibrary="Bruneton" />
			</pass>
			<pass class="quad" name="singleScattering">
				<mode value="RUN_ONCE" />
				<renderTarget name="singleScatteringRT" fromLibrary="Bruneton" />
				<material name="singleScattering" fromLibrary="Bruneton" />
			</pass>
			<pass class="quad" name="density2">
				<mode value="RUN_ONCE" />
				<scatteringOrder value="2" />
				<renderTarget name="densityRT" fromLibrary="Bruneton" />
				<material name="density2" fromLibrary="Bruneton" />
			</pass>
			<pass class="quad" name="irradiance1">
				<mode value="RUN_ONCE" />
				<scatteringOrder value="2" />
				<renderTarget name="irradianceART" fromLibrary="Bruneton" />
				<material name="irradiance1" fromLibrary="Bruneton" />
			</pass>
			<pass class="quad" name="multiple2">
				<mode value="RUN_ONCE" />
				<scatteringOrder value="2" />
				<renderTarget name="scatteringART" fromLibrary="Bruneton" />
				<material name="multiple2" fromLibrary="Bruneton" />
			</pass>
			<pass class="quad" name="density3">
				<mode value="RUN_ONCE" />
				<scatteringOrder value="3" />
				<renderTarget name="densityRT" fromLibrary="Bruneton" />
				<material name="density3" fromLibrary="Bruneton" />
			</pass>
			<pass class="quad" name="irradiance2">
				<mode value="RUN_ONCE" />
				<scatteringOrder value="3" />
				<renderTarget name="irradianceBRT" fromLibrary="Bruneton" />
				<material name="irradiance2" fromLibrary="Bruneton" />
			</pass>
			<pass class="quad" name="multiple3">
				<mode value="RUN_ONCE" />
				<scatteringOrder value="3" />
				<renderTarget name="scatteringBRT" fromLibrary="Bruneton" />
				<material name="multiple3" fromLibrary="Bruneton" />
			</pass>
			<pass class="quad" name="density4">
				<mode value="RUN_ONCE" />
				<scatteringOrder value="4" />
				<renderTarget name="densityRT" fromLibrary="Bruneton" />
				<material name="density4" fromLibrary="Bruneton" />
			</pass>
			<pass class="quad" name="irradiance3">
				<mode value="RUN_ONCE" />
				<scatteringOrder value="4" />
				<renderTarget name="irradianceART" fromLibrary="Bruneton" />
				<material name="irradiance3" fromLibrary="Bruneton" />
			</pass>
			<pass class="quad" name="multiple4">
				<mode value="RUN_ONCE" />
				<scatteringOrder value="4" />
				<renderTarget name="scatteringART" fromLibrary="Bruneton" />
				<material name="multiple4" fromLibrary="Bruneton" />
			</pass>
			<pass class="quad" name="density5">
				<mode value="RUN_ONCE" />
				<scatteringOrder value="5" />
				<renderTarget name="densityRT" fromLibrary="Bruneton" />
				<material name="density5" fromLibrary="Bruneton" />
			</pass>
			<pass class="quad" name="irradiance4">
				<mode value="RUN_ONCE" />
				<scatteringOrder value="5" />
				<renderTarget name="irradianceBRT" fromLibrary="Bruneton" />
				<material name="irradiance4" fromLibrary="Bruneton" />
			</pass>
			<pass class="quad" name="multiple5">
				<mode value="RUN_ONCE" />
				<scatteringOrder value="5" />
				<renderTarget name="scatteringBRT" fromLibrary="Bruneton" />
				<material name="multiple5" fromLibrary="Bruneton" />
			</pass>
			<pass class="quad" name="density6">
				<mode value="RUN_ONCE" />
				<scatteringOrder value="6" />
				<renderTarget name="densityRT" fromLibrary="Bruneton" />
				<material name="density6" fromLibrary="Bruneton" />
			</pass>
			<pass class="quad" name="irradiance5">
				<mode value="RUN_ONCE" />
				<scatteringOrder value="6" />
				<renderTarget name="irradianceART" fromLibrary="Bruneton" />
				<material name="irradiance5" fromLibrary="Bruneton" />
			</pass>
			<pass class="quad" name="multiple6">
				<mode value="RUN_ONCE" />
				<scatteringOrder value="6" />
				<renderTarget name="scatteringART" fromLibrary="Bruneton" />
				<material name="multiple6" fromLibrary="Bruneton" />
			</pass>
			<pass class="quad" name="density7">
				<mode value="RUN_ONCE" />
				<scatteringOrder value="7" />
				<renderTarget name="densityRT" fromLibrary="Bruneton" />
				<material name="density7" fromLibrary="Bruneton" />
			</pass>
			<pass class="quad" name="irradiance6">
				<mode value="RUN_ONCE" />
				<scatteringOrder value="7" />
				<renderTarget name="irradianceBRT" fromLibrary="Bruneton" />
				<material name="irradiance6" fromLibrary="Bruneton" />
			</pass>
			<pass class="quad" name="multiple7">
				<mode value="RUN_ONCE" />
				<scatteringOrder value="7" />
				<renderTarget name="scatteringBRT" fromLibrary="Bruneton" />
				<material name="multiple7" fromLibrary="Bruneton" />
			</pass>
			<pass class="quad" name="density8">
				<mode value="RUN_ONCE" />
				<scatteringOrder value="8" />
				<renderTarget name="densityRT" fromLibrary="Bruneton" />
				<material name="density8" fromLibrary="Bruneton" />
			</pass>
			<pass class="quad" name="irradiance7">
				<mode value="RUN_ONCE" />
				<scatteringOrder value="8" />
				<renderTarget name="irradianceART" fromLibrary="Bruneton" />
				<material name="irradiance7" fromLibrary="Bruneton" />
			</pass>
			<pass class="quad" name="multiple8">
				<mode value="RUN_ONCE" />
				<scatteringOrder value="8" />
				<renderTarget name="scatteringART" fromLibrary="Bruneton" />
				<material name="multiple8" fromLibrary="Bruneton" />
			</pass>
			<pass class="quad" name="groundLight">
				<mode value="RUN_ONCE" />
				<renderTarget name="groundLightRT" fromLibrary="Bruneton" />
				<material name="groundLight" fromLibrary="Bruneton" />
			</pass>
			<!-- every frame -->
			<!-- every frame inside the atmosphere: the sky-view slice at the camera (from space it draws nothing) -->
			<pass class="quad" name="skySlice">
				<camera name="Ground" />
				<lights><light name="SunBelow" /></lights>
				<renderTarget name="sliceRT" fromLibrary="Bruneton" />
				<COLOR_CLEAR value="false" />  <!-- every texel is written (or, from space, none read) -->
				<material name="nothing" fromLibrary="Bruneton" />
				<materialMaps>
					<map fromMaterial="__Quad" toLibrary="Bruneton" toMaterial="skySlice" cameraInside="topRadius" />
				</materialMaps>
			</pass>
			<pass class="default" name="ground">
				<scenes><scene name="Earth" /></scenes>
				<camera name="Ground" />
				<lights><light name="SunBelow" /></lights>
				<renderTarget name="groundRT" fromLibrary="Bruneton" />
				<materialMaps>
					<map fromMaterial="earth" toLibrary="Bruneton" toMaterial="ground" cameraInside="topRadius" />
					<map fromMaterial="earth" toLibrary="Bruneton" toMaterial="groundFromSpace" cameraOutside="topRadius" />
				</materialMaps>
			</pass>
			<pass class="default" name="sky">
				<scenes><scene name="Earth" /><scene name="Atmosphere" /></scenes>
				<camera name="Ground" />
				<lights><light name="SunBelow" /></lights>
				<renderTarget name="skyRT" fromLibrary="Bruneton" />
				<materialMaps>
					<map fromMaterial="earth" toLibrary="Bruneton" toMaterial="depthOnly" />
					<map fromMaterial="atmosphere" toLibrary="Bruneton" toMaterial="sky" cameraInside="topRadius" />
					<map fromMaterial="atmosphere" toLibrary="Bruneton" toMaterial="skyFromSpace" cameraOutside="topRadius" />
				</materialMaps>
			</pass>
			<pass class="quad" name="tonemap">
				<viewport name="Main" />
				<COLOR_CLEAR value="false" />  <!-- every pixel is written (the depth is cleared: a quad is depth-tested) -->
				<material name="tonemap" fromLibrary="Bruneton" />
			</pass>
		</pipeline>
		<!-- 2 degrees above it -->
		<pipeline name="rising">
			<!-- the tables' atlas sizes against their logical sizes, before anything runs -->
			<!-- the precomputation, once (RUN_ONCE): transmittance, direct irradiance, single scattering, then orders 2..8 (density, the irradiance of the order before, scattering); orders beyond SCATTERING_ORDERS pass the sums on -->
			<pass class="quad" name="transmittance">
				<bBenchView value="true" />  <!-- the bench's view: the sky fills much of the frame -->
				<mode value="RUN_ONCE" />
				<renderTarget name="transmittanceRT" fromLibrary="Bruneton" />
				<material name="transmittance" fromLibrary="Bruneton" />
			</pass>
			<pass class="quad" name="directIrradiance">
				<mode value="RUN_ONCE" />
				<renderTarget name="directIrradianceRT" fromLibrary="Bruneton" />
				<material name="directIrradiance" fromLibrary="Bruneton" />
			</pass>
			<pass class="quad" name="singleScattering">
				<mode value="RUN_ONCE" />
				<renderTarget name="singleScatteringRT" fromLibrary="Bruneton" />
				<material name="singleScattering" fromLibrary="Bruneton" />
			</pass>
			<pass class="quad" name="density2">
				<mode value="RUN_ONCE" />
				<scatteringOrder value="2" />
				<renderTarget name="densityRT" fromLibrary="Bruneton" />
				<material name="density2" fromLibrary="Bruneton" />
			</pass>
			<pass class="quad" name="irradiance1">
				<mode value="RUN_ONCE" />
				<scatteringOrder value="2" />
				<renderTarget name="irradianceART" fromLibrary="Bruneton" />
				<material name="irradiance1" fromLibrary="Bruneton" />
			</pass>
			<pass class="quad" name="multiple2">
				<mode value="RUN_ONCE" />
				<scatteringOrder value="2" />
				<renderTarget name="scatteringART" fromLibrary="Bruneton" />
				<material name="multiple2" fromLibrary="Bruneton" />
			</pass>
			<pass class="quad" name="density3">
				<mode value="RUN_ONCE" />
				<scatteringOrder value="3" />
				<renderTarget name="densityRT" fromLibrary="Bruneton" />
				<material name="density3" fromLibrary="Bruneton" />
			</pass>
			<pass class="quad" name="irradiance2">
				<mode value="RUN_ONCE" />
				<scatteringOrder value="3" />
				<renderTarget name="irradianceBRT" fromLibrary="Bruneton" />
				<material name="irradiance2" fromLibrary="Bruneton" />
			</pass>
			<pass class="quad" name="multiple3">
				<mode value="RUN_ONCE" />
				<scatteringOrder value="3" />
				<renderTarget name="scatteringBRT" fromLibrary="Bruneton" />
				<material name="multiple3" fromLibrary="Bruneton" />
			</pass>
			<pass class="quad" name="density4">
				<mode value="RUN_ONCE" />
				<scatteringOrder value="4" />
				<renderTarget name="densityRT" fromLibrary="Bruneton" />
				<material name="density4" fromLibrary="Bruneton" />
			</pass>
			<pass class="quad" name="irradiance3">
				<mode value="RUN_ONCE" />
				<scatteringOrder value="4" />
				<renderTarget name="irradianceART" fromLibrary="Bruneton" />
				<material name="irradiance3" fromLibrary="Bruneton" />
			</pass>
			<pass class="quad" name="multiple4">
				<mode value="RUN_ONCE" />
				<scatteringOrder value="4" />
				<renderTarget name="scatteringART" fromLibrary="Bruneton" />
				<material name="multiple4" fromLibrary="Bruneton" />
			</pass>
			<pass class="quad" name="density5">
				<mode value="RUN_ONCE" />
				<scatteringOrder value="5" />
				<renderTarget name="densityRT" fromLibrary="Bruneton" />
				<material name="density5" fromLibrary="Bruneton" />
			</pass>
			<pass class="quad" name="irradiance4">
				<mode value="RUN_ONCE" />
				<scatteringOrder value="5" />
				<renderTarget name="irradianceBRT" fromLibrary="Bruneton" />
				<material name="irradiance4" fromLibrary="Bruneton" />
			</pass>
			<pass class="quad" name="multiple5">
				<mode value="RUN_ONCE" />
				<scatteringOrder value="5" />
				<renderTarget name="scatteringBRT" fromLibrary="Bruneton" />
				<material name="multiple5" fromLibrary="Bruneton" />
			</pass>
			<pass class="quad" name="density6">
				<mode value="RUN_ONCE" />
				<scatteringOrder value="6" />
				<renderTarget name="densityRT" fromLibrary="Bruneton" />
				<material name="density6" fromLibrary="Bruneton" />
			</pass>
			<pass class="quad" name="irradiance5">
				<mode value="RUN_ONCE" />
				<scatteringOrder value="6" />
				<renderTarget name="irradianceART" fromLibrary="Bruneton" />
				<material name="irradiance5" fromLibrary="Bruneton" />
			</pass>
			<pass class="quad" name="multiple6">
				<mode value="RUN_ONCE" />
				<scatteringOrder value="6" />
				<renderTarget name="scatteringART" fromLibrary="Bruneton" />
				<material name="multiple6" fromLibrary="Bruneton" />
			</pass>
			<pass class="quad" name="density7">
				<mode value="RUN_ONCE" />
				<scatteringOrder value="7" />
				<renderTarget name="densityRT" fromLibrary="Bruneton" />
				<material name="density7" fromLibrary="Bruneton" />
			</pass>
			<pass class="quad" name="irradiance6">
				<mode value="RUN_ONCE" />
				<scatteringOrder value="7" />
				<renderTarget name="irradianceBRT" fromLibrary="Bruneton" />
				<material name="irradiance6" fromLibrary="Bruneton" />
			</pass>
			<pass class="quad" name="multiple7">
				<mode value="RUN_ONCE" />
				<scatteringOrder value="7" />
				<renderTarget name="scatteringBRT" fromLibrary="Bruneton" />
				<material name="multiple7" fromLibrary="Bruneton" />
			</pass>
			<pass class="quad" name="density8">
				<mode value="RUN_ONCE" />
				<scatteringOrder value="8" />
				<renderTarget name="densityRT" fromLibrary="Bruneton" />
				<material name="density8" fromLibrary="Bruneton" />
			</pass>
			<pass class="quad" name="irradiance7">
				<mode value="RUN_ONCE" />
				<scatteringOrder value="8" />
				<renderTarget name="irradianceART" fromLibrary="Bruneton" />
				<material name="irradiance7" fromLibrary="Bruneton" />
			</pass>
			<pass class="quad" name="multiple8">
				<mode value="RUN_ONCE" />
				<scatteringOrder value="8" />
				<renderTarget name="scatteringART" fromLibrary="Bruneton" />
				<material name="multiple8" fromLibrary="Bruneton" />
			</pass>
			<pass class="quad" name="groundLight">
				<mode value="RUN_ONCE" />
				<renderTarget name="groundLightRT" fromLibrary="Bruneton" />
				<material name="groundLight" fromLibrary="Bruneton" />
			</pass>
			<!-- every frame -->
			<!-- every frame inside the atmosphere: the sky-view slice at the camera (from space it draws nothing) -->
			<pass class="quad" name="skySlice">
				<camera name="Ground" />
				<lights><light name="SunRising" /></lights>
				<renderTarget name="sliceRT" fromLibrary="Bruneton" />
				<COLOR_CLEAR value="false" />  <!-- every texel is written (or, from space, none read) -->
				<material name="nothing" fromLibrary="Bruneton" />
				<materialMaps>
					<map fromMaterial="__Quad" toLibrary="Bruneton" toMaterial="skySlice" cameraInside="topRadius" />
				</materialMaps>
			</pass>
			<pass class="default" name="ground">
				<scenes><scene name="Earth" /></scenes>
				<camera name="Ground" />
				<lights><light name="SunRising" /></lights>
				<renderTarget name="groundRT" fromLibrary="Bruneton" />
				<materialMaps>
					<map fromMaterial="earth" toLibrary="Bruneton" toMaterial="ground" cameraInside="topRadius" />
					<map fromMaterial="earth" toLibrary="Bruneton" toMaterial="groundFromSpace" cameraOutside="topRadius" />
				</materialMaps>
			</pass>
			<pass class="default" name="sky">
				<scenes><scene name="Earth" /><scene name="Atmosphere" /></scenes>
				<camera name="Ground" />
				<lights><light name="SunRising" /></lights>
				<renderTarget name="skyRT" fromLibrary="Bruneton" />
				<materialMaps>
					<map fromMaterial="earth" toLibrary="Bruneton" toMaterial="depthOnly" />
					<map fromMaterial="atmosphere" toLibrary="Bruneton" toMaterial="sky" cameraInside="topRadius" />
					<map fromMaterial="atmosphere" toLibrary="Bruneton" toMaterial="skyFromSpace" cameraOutside="topRadius" />
				</materialMaps>
			</pass>
			<pass class="quad" name="tonemap">
				<viewport name="Main" />
				<COLOR_CLEAR value="false" />  <!-- every pixel is written (the depth is cleared: a quad is depth-tested) -->
				<material name="tonemap" fromLibrary="Bruneton" />
			</pass>
		</pipeline>
		<!-- 25 degrees above it -->
		<pipeline name="high">
			<!-- the tables' atlas sizes against their logical sizes, before anything runs -->
			<!-- the precomputation, once (RUN_ONCE): transmittance, direct irradiance, single scattering, then orders 2..8 (density, the irradiance of the order before, scattering); orders beyond SCATTERING_ORDERS pass the sums on -->
			<pass class="quad" name="transmittance">
				<mode value="RUN_ONCE" />
				<renderTarget name="transmittanceRT" fromLibrary="Bruneton" />
				<material name="transmittance" fromLibrary="Bruneton" />
			</pass>
			<pass class="quad" name="directIrradiance">
				<mode value="RUN_ONCE" />
				<renderTarget name="directIrradianceRT" fromLibrary="Bruneton" />
				<material name="directIrradiance" fromLibrary="Bruneton" />
			</pass>
			<pass class="quad" name="singleScattering">
				<mode value="RUN_ONCE" />
				<renderTarget name="singleScatteringRT" fromLibrary="Bruneton" />
				<material name="singleScattering" fromLibrary="Bruneton" />
			</pass>
			<pass class="quad" name="density2">
				<mode value="RUN_ONCE" />
				<scatteringOrder value="2" />
				<renderTarget name="densityRT" fromLibrary="Bruneton" />
				<material name="density2" fromLibrary="Bruneton" />
			</pass>
			<pass class="quad" name="irradiance1">
				<mode value="RUN_ONCE" />
				<scatteringOrder value="2" />
				<renderTarget name="irradianceART" fromLibrary="Bruneton" />
				<material name="irradiance1" fromLibrary="Bruneton" />
			</pass>
			<pass class="quad" name="multiple2">
				<mode value="RUN_ONCE" />
				<scatteringOrder value="2" />
				<renderTarget name="scatteringART" fromLibrary="Bruneton" />
				<material name="multiple2" fromLibrary="Bruneton" />
			</pass>
			<pass class="quad" name="density3">
				<mode value="RUN_ONCE" />
				<scatteringOrder value="3" />
				<renderTarget name="densityRT" fromLibrary="Bruneton" />
				<material name="density3" fromLibrary="Bruneton" />
			</pass>
			<pass class="quad" name="irradiance2">
				<mode value="RUN_ONCE" />
				<scatteringOrder value="3" />
				<renderTarget name="irradianceBRT" fromLibrary="Bruneton" />
				<material name="irradiance2" fromLibrary="Bruneton" />
			</pass>
			<pass class="quad" name="multiple3">
				<mode value="RUN_ONCE" />
				<scatteringOrder value="3" />
				<renderTarget name="scatteringBRT" fromLibrary="Bruneton" />
				<material name="multiple3" fromLibrary="Bruneton" />
			</pass>
			<pass class="quad" name="density4">
				<mode value="RUN_ONCE" />
				<scatteringOrder value="4" />
				<renderTarget name="densityRT" fromLibrary="Bruneton" />
				<material name="density4" fromLibrary="Bruneton" />
			</pass>
			<pass class="quad" name="irradiance3">
				<mode value="RUN_ONCE" />
				<scatteringOrder value="4" />
				<renderTarget name="irradianceART" fromLibrary="Bruneton" />
				<material name="irradiance3" fromLibrary="Bruneton" />
			</pass>
			<pass class="quad" name="multiple4">
				<mode value="RUN_ONCE" />
				<scatteringOrder value="4" />
				<renderTarget name="scatteringART" fromLibrary="Bruneton" />
				<material name="multiple4" fromLibrary="Bruneton" />
			</pass>
			<pass class="quad" name="density5">
				<mode value="RUN_ONCE" />
				<scatteringOrder value="5" />
				<renderTarget name="densityRT" fromLibrary="Bruneton" />
				<material name="density5" fromLibrary="Bruneton" />
			</pass>
			<pass class="quad" name="irradiance4">
				<mode value="RUN_ONCE" />
				<scatteringOrder value="5" />
				<renderTarget name="irradianceBRT" fromLibrary="Bruneton" />
				<material name="irradiance4" fromLibrary="Bruneton" />
			</pass>
			<pass class="quad" name="multiple5">
				<mode value="RUN_ONCE" />
				<scatteringOrder value="5" />
				<renderTarget name="scatteringBRT" fromLibrary="Bruneton" />
				<material name="multiple5" fromLibrary="Bruneton" />
			</pass>
			<pass class="quad" name="density6">
				<mode value="RUN_ONCE" />
				<scatteringOrder value="6" />
				<renderTarget name="densityRT" fromLibrary="Bruneton" />
				<material name="density6" fromLibrary="Bruneton" />
			</pass>
			<pass class="quad" name="irradiance5">
				<mode value="RUN_ONCE" />
				<scatteringOrder value="6" />
				<renderTarget name="irradianceART" fromLibrary="Bruneton" />
				<material name="irradiance5" fromLibrary="Bruneton" />
			</pass>
			<pass class="quad" name="multiple6">
				<mode value="RUN_ONCE" />
				<scatteringOrder value="6" />
				<renderTarget name="scatteringART" fromLibrary="Bruneton" />
				<material name="multiple6" fromLibrary="Bruneton" />
			</pass>
			<pass class="quad" name="density7">
				<mode value="RUN_ONCE" />
				<scatteringOrder value="7" />
				<renderTarget name="densityRT" fromLibrary="Bruneton" />
				<material name="density7" fromLibrary="Bruneton" />
			</pass>
			<pass class="quad" name="irradiance6">
				<mode value="RUN_ONCE" />
				<scatteringOrder value="7" />
				<renderTarget name="irradianceBRT" fromLibrary="Bruneton" />
				<material name="irradiance6" fromLibrary="Bruneton" />
			</pass>
			<pass class="quad" name="multiple7">
				<mode value="RUN_ONCE" />
				<scatteringOrder value="7" />
				<renderTarget name="scatteringBRT" fromLibrary="Bruneton" />
				<material name="multiple7" fromLibrary="Bruneton" />
			</pass>
			<pass class="quad" name="density8">
				<mode value="RUN_ONCE" />
				<scatteringOrder value="8" />
				<renderTarget name="densityRT" fromLibrary="Bruneton" />
				<material name="density8" fromLibrary="Bruneton" />
			</pass>
			<pass class="quad" name="irradiance7">
				<mode value="RUN_ONCE" />
				<scatteringOrder value="8" />
				<renderTarget name="irradianceART" fromLibrary="Bruneton" />
				<material name="irradiance7" fromLibrary="Bruneton" />
			</pass>
			<pass class="quad" name="multiple8">
				<mode value="RUN_ONCE" />
				<scatteringOrder value="8" />
				<renderTarget name="scatteringART" fromLibrary="Bruneton" />
				<material name="multiple8" fromLibrary="Bruneton" />
			</pass>
			<pass class="quad" name="groundLight">
				<mode value="RUN_ONCE" />
				<renderTarget name="groundLightRT" fromLibrary="Bruneton" />
				<material name="groundLight" fromLibrary="Bruneton" />
			</pass>
			<!-- every frame -->
			<!-- every frame inside the atmosphere: the sky-view slice at the camera (from space it draws nothing) -->
			<pass class="quad" name="skySlice">
				<camera name="Ground" />
				<lights><light name="SunHigh" /></lights>
				<renderTarget name="sliceRT" fromLibrary="Bruneton" />
				<COLOR_CLEAR value="false" />  <!-- every texel is written (or, from space, none read) -->
				<material name="nothing" fromLibrary="Bruneton" />
				<materialMaps>
					<map fromMaterial="__Quad" toLibrary="Bruneton" toMaterial="skySlice" cameraInside="topRadius" />
				</materialMaps>
			</pass>
			<pass class="default" name="ground">
				<scenes><scene name="Earth" /></scenes>
				<camera name="Ground" />
				<lights><light name="SunHigh" /></lights>
				<renderTarget name="groundRT" fromLibrary="Bruneton" />
				<materialMaps>
					<map fromMaterial="earth" toLibrary="Bruneton" toMaterial="ground" cameraInside="topRadius" />
					<map fromMaterial="earth" toLibrary="Bruneton" toMaterial="groundFromSpace" cameraOutside="topRadius" />
				</materialMaps>
			</pass>
			<pass class="default" name="sky">
				<scenes><scene name="Earth" /><scene name="Atmosphere" /></scenes>
				<camera name="Ground" />
				<lights><light name="SunHigh" /></lights>
				<renderTarget name="skyRT" fromLibrary="Bruneton" />
				<materialMaps>
					<map fromMaterial="earth" toLibrary="Bruneton" toMaterial="depthOnly" />
					<map fromMaterial="atmosphere" toLibrary="Bruneton" toMaterial="sky" cameraInside="topRadius" />
					<map fromMaterial="atmosphere" toLibrary="Bruneton" toMaterial="skyFromSpace" cameraOutside="topRadius" />
				</materialMaps>
			</pass>
			<pass class="quad" name="tonemap">
				<viewport name="Main" />
				<COLOR_CLEAR value="false" />  <!-- every pixel is written (the depth is cleared: a quad is depth-tested) -->
				<material name="tonemap" fromLibrary="Bruneton" />
			</pass>
		</pipeline>
	</pipelines>
</project>
