<?xml version="1.0" ?>
<!-- bench/runtime_overhead.py, config "scene": 3 spheres (64x64) and a box, one default pass. -->
<project name="overhead" width="512" height="512">
	<assets>
		<scenes>
			<scene name="objects">
				<geometry name="ballA" type="SPHERE" SLICES="64" STACKS="64">
					<TRANSLATE x="-1.6" y="0.0" z="0.0" />
					<SCALE x="0.9" y="0.9" z="0.9" />
				</geometry>
				<geometry name="ballB" type="SPHERE" SLICES="64" STACKS="64">
					<TRANSLATE x="0.6" y="0.7" z="-1.0" />
					<SCALE x="1.1" y="1.1" z="1.1" />
				</geometry>
				<geometry name="ballC" type="SPHERE" SLICES="64" STACKS="64">
					<TRANSLATE x="1.2" y="-0.9" z="0.8" />
					<SCALE x="0.6" y="0.6" z="0.6" />
				</geometry>
				<geometry name="crate" type="BOX">
					<TRANSLATE x="0.0" y="-1.6" z="-0.5" />
					<SCALE x="2.5" y="0.3" z="1.5" />
				</geometry>
			</scene>
		</scenes>
		<viewports>
			<viewport name="main">
				<CLEAR_COLOR r="0.1" g="0.12" b="0.15" a="1.0" />
			</viewport>
		</viewports>
		<cameras>
			<camera name="eye">
				<viewport name="main" />
				<TYPE value="PERSPECTIVE" />
				<FOV value="50" />
				<NEAR value="0.5" />
				<FAR value="50" />
				<POSITION x="1.0" y="1.5" z="7.0" />
				<VIEW x="-0.14" y="-0.2" z="-1.0" />
				<UP x="0" y="1" z="0" />
			</camera>
		</cameras>
		<lights>
			<light name="sun">
				<DIRECTION x="-0.4" y="-0.7" z="-0.6" />
			</light>
		</lights>
		<materialLibs>
			<materialLib filename="overhead.mlib" />
		</materialLibs>
	</assets>
	<pipelines>
		<pipeline name="main">
			<pass class="default" name="shade">
				<scenes>
					<scene name="objects" />
				</scenes>
				<camera name="eye" />
				<lights>
					<light name="sun" />
				</lights>
				<materialMaps>
					<map fromMaterial="*" toLibrary="overhead" toMaterial="lambert" />
				</materialMaps>
			</pass>
		</pipeline>
	</pipelines>
</project>
