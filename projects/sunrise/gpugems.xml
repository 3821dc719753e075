<?xml version="1.0" ?>
<!-- A sunrise seen from the ground (the seed's Figure 8): the camera on the ground looking at the horizon towards the sun; pipelines 'below', 'rising' and 'high' put the sun at -4, +2 and +25 degrees (PROJECT.xml#NAME). O'Neil's demo shaders at the demo's own scale (radius 10 / 10.25), the moon-glow quad at z = -50 through SpaceFromAtmosphere (below the ground from here), the sky replacing what is behind it (the demo leaves blending off: no stars, no moon through the sky), HDR pass. gpugems-stars.xml is nauscat's extension with a star field seen through an added sky. -->
<project name="Sunrise (GPU Gems 2 demo)" width="512" height="512">
	<assets>
		<constants>
			<constant name="INNER" value="10.0" />  <!-- the planet's radius -->
			<constant name="OUTER" value="10.25" />  <!-- the top of the atmosphere -->
			<constant name="SCALE_DEPTH" value="0.25" />
			<constant name="KR" value="0.0025" />
			<constant name="KM" value="0.0010" sweep="0.0010 0" />
			<constant name="SAMPLES" value="2" sweep="1 2 3 5 10 20" />  <!-- samples per ray; -D SAMPLES=10 for more -->
			<constant name="EARTH_SLICES" value="256" sweep="32 96 256" sweepGroup="tessellation" />  <!-- fine enough that the camera stays above the facets -->
			<constant name="EARTH_STACKS" value="128" sweep="21 64 171" sweepGroup="tessellation" />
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
			<attribute type="RENDERER" name="fExposure" data="FLOAT" value="2.0" />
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
			<!-- the demo's moon: one 8 x 8 quad at z = -50 facing +z (GameEngine.cpp), with its glow texture (moonglow.frag) -->
			<scene name="Moon">
				<geometry name="moon" type="SQUARE" material="moon">
					<SCALE x="4" y="4" z="4" />
					<ROTATE x="1" y="0" z="0" w="90" />
					<TRANSLATE x="0" y="0" z="-50" />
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
			<materialLib filename="gpugems.mlib" />
		</materialLibs>
	</assets>
	<pipelines default="rising">
		<pipeline name="below">
			<pass class="default" name="space">
				<scenes><scene name="Moon" /></scenes>
				<camera name="Ground" />
				<lights><light name="SunBelow" /></lights>
				<renderTarget name="spaceRT" fromLibrary="GPUGems" />
				<materialMaps>
					<map fromMaterial="moon" toLibrary="GPUGems" toMaterial="SpaceFromSpace" cameraOutside="fOuterRadius" />
					<map fromMaterial="moon" toLibrary="GPUGems" toMaterial="SpaceFromAtmosphere" cameraInside="fOuterRadius" />
				</materialMaps>
			</pass>
			<pass class="default" name="ground">
				<scenes><scene name="Earth" /></scenes>
				<camera name="Ground" />
				<lights><light name="SunBelow" /></lights>
				<renderTarget name="groundRT" fromLibrary="GPUGems" />
				<materialMaps>
					<map fromMaterial="earth" toLibrary="GPUGems" toMaterial="GroundFromSpace" cameraOutside="fOuterRadius" />
					<map fromMaterial="earth" toLibrary="GPUGems" toMaterial="GroundFromAtmosphere" cameraInside="fOuterRadius" />
				</materialMaps>
			</pass>
			<pass class="default" name="sky">
				<scenes><scene name="Earth" /><scene name="Atmosphere" /></scenes>
				<camera name="Ground" />
				<lights><light name="SunBelow" /></lights>
				<renderTarget name="skyRT" fromLibrary="GPUGems" />
				<materialMaps>
					<map fromMaterial="earth" toLibrary="GPUGems" toMaterial="depthOnly" />
					<map fromMaterial="atmosphere" toLibrary="GPUGems" toMaterial="SkyFromSpace" cameraOutside="fOuterRadius" />
					<map fromMaterial="atmosphere" toLibrary="GPUGems" toMaterial="SkyFromAtmosphere" cameraInside="fOuterRadius" />
				</materialMaps>
			</pass>
			<pass class="quad" name="tonemap">
				<viewport name="Main" />
				<material name="compose" fromLibrary="GPUGems" />
			</pass>
		</pipeline>
		<pipeline name="rising">
			<pass class="default" name="space">
				<scenes><scene name="Moon" /></scenes>
				<camera name="Ground" />
				<lights><light name="SunRising" /></lights>
				<renderTarget name="spaceRT" fromLibrary="GPUGems" />
				<materialMaps>
					<map fromMaterial="moon" toLibrary="GPUGems" toMaterial="SpaceFromSpace" cameraOutside="fOuterRadius" />
					<map fromMaterial="moon" toLibrary="GPUGems" toMaterial="SpaceFromAtmosphere" cameraInside="fOuterRadius" />
				</materialMaps>
			</pass>
			<pass class="default" name="ground">
				<scenes><scene name="Earth" /></scenes>
				<camera name="Ground" />
				<lights><light name="SunRising" /></lights>
				<renderTarget name="groundRT" fromLibrary="GPUGems" />
				<materialMaps>
					<map fromMaterial="earth" toLibrary="GPUGems" toMaterial="GroundFromSpace" cameraOutside="fOuterRadius" />
					<map fromMaterial="earth" toLibrary="GPUGems" toMaterial="GroundFromAtmosphere" cameraInside="fOuterRadius" />
				</materialMaps>
			</pass>
			<pass class="default" name="sky">
				<scenes><scene name="Earth" /><scene name="Atmosphere" /></scenes>
				<camera name="Ground" />
				<lights><light name="SunRising" /></lights>
				<renderTarget name="skyRT" fromLibrary="GPUGems" />
				<materialMaps>
					<map fromMaterial="earth" toLibrary="GPUGems" toMaterial="depthOnly" />
					<map fromMaterial="atmosphere" toLibrary="GPUGems" toMaterial="SkyFromSpace" cameraOutside="fOuterRadius" />
					<map fromMaterial="atmosphere" toLibrary="GPUGems" toMaterial="SkyFromAtmosphere" cameraInside="fOuterRadius" />
				</materialMaps>
			</pass>
			<pass class="quad" name="tonemap">
				<viewport name="Main" />
				<material name="compose" fromLibrary="GPUGems" />
			</pass>
		</pipeline>
		<pipeline name="high">
			<pass class="default" name="space">
				<scenes><scene name="Moon" /></scenes>
				<camera name="Ground" />
				<lights><light name="SunHigh" /></lights>
				<renderTarget name="spaceRT" fromLibrary="GPUGems" />
				<materialMaps>
					<map fromMaterial="moon" toLibrary="GPUGems" toMaterial="SpaceFromSpace" cameraOutside="fOuterRadius" />
					<map fromMaterial="moon" toLibrary="GPUGems" toMaterial="SpaceFromAtmosphere" cameraInside="fOuterRadius" />
				</materialMaps>
			</pass>
			<pass class="default" name="ground">
				<scenes><scene name="Earth" /></scenes>
				<camera name="Ground" />
				<lights><light name="SunHigh" /></lights>
				<renderTarget name="groundRT" fromLibrary="GPUGems" />
				<materialMaps>
					<map fromMaterial="earth" toLibrary="GPUGems" toMaterial="GroundFromSpace" cameraOutside="fOuterRadius" />
					<map fromMaterial="earth" toLibrary="GPUGems" toMaterial="GroundFromAtmosphere" cameraInside="fOuterRadius" />
				</materialMaps>
			</pass>
			<pass class="default" name="sky">
				<scenes><scene name="Earth" /><scene name="Atmosphere" /></scenes>
				<camera name="Ground" />
				<lights><light name="SunHigh" /></lights>
				<renderTarget name="skyRT" fromLibrary="GPUGems" />
				<materialMaps>
					<map fromMaterial="earth" toLibrary="GPUGems" toMaterial="depthOnly" />
					<map fromMaterial="atmosphere" toLibrary="GPUGems" toMaterial="SkyFromSpace" cameraOutside="fOuterRadius" />
					<map fromMaterial="atmosphere" toLibrary="GPUGems" toMaterial="SkyFromAtmosphere" cameraInside="fOuterRadius" />
				</materialMaps>
			</pass>
			<pass class="quad" name="tonemap">
				<viewport name="Main" />
				<material name="compose" fromLibrary="GPUGems" />
			</pass>
		</pipeline>
	</pipelines>
</project>
