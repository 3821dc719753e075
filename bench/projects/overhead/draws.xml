<?xml version="1.0" ?>
<!-- bench/runtime_overhead.py, config "draws": 100 small spheres (16x16) in a 10x10 grid, one default pass,
     rendered at 64x64 so per-draw CPU cost dominates. -->
<project name="overhead_draws" width="64" height="64">
	<assets>
		<scenes>
			<scene name="objects">
				<geometry name="ball00" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="-1.8" y="-1.8" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball01" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="-1.4" y="-1.8" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball02" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="-1.0" y="-1.8" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball03" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="-0.6" y="-1.8" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball04" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="-0.2" y="-1.8" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball05" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="0.2" y="-1.8" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball06" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="0.6" y="-1.8" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball07" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="1.0" y="-1.8" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball08" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="1.4" y="-1.8" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball09" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="1.8" y="-1.8" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball10" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="-1.8" y="-1.4" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball11" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="-1.4" y="-1.4" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball12" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="-1.0" y="-1.4" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball13" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="-0.6" y="-1.4" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball14" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="-0.2" y="-1.4" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball15" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="0.2" y="-1.4" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball16" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="0.6" y="-1.4" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball17" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="1.0" y="-1.4" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball18" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="1.4" y="-1.4" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball19" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="1.8" y="-1.4" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball20" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="-1.8" y="-1.0" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball21" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="-1.4" y="-1.0" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball22" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="-1.0" y="-1.0" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball23" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="-0.6" y="-1.0" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball24" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="-0.2" y="-1.0" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball25" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="0.2" y="-1.0" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball26" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="0.6" y="-1.0" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball27" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="1.0" y="-1.0" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball28" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="1.4" y="-1.0" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball29" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="1.8" y="-1.0" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball30" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="-1.8" y="-0.6" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball31" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="-1.4" y="-0.6" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball32" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="-1.0" y="-0.6" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball33" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="-0.6" y="-0.6" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball34" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="-0.2" y="-0.6" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball35" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="0.2" y="-0.6" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball36" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="0.6" y="-0.6" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball37" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="1.0" y="-0.6" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball38" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="1.4" y="-0.6" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball39" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="1.8" y="-0.6" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball40" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="-1.8" y="-0.2" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball41" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="-1.4" y="-0.2" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball42" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="-1.0" y="-0.2" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball43" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="-0.6" y="-0.2" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball44" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="-0.2" y="-0.2" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball45" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="0.2" y="-0.2" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball46" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="0.6" y="-0.2" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball47" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="1.0" y="-0.2" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball48" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="1.4" y="-0.2" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball49" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="1.8" y="-0.2" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball50" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="-1.8" y="0.2" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball51" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="-1.4" y="0.2" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball52" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="-1.0" y="0.2" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball53" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="-0.6" y="0.2" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball54" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="-0.2" y="0.2" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball55" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="0.2" y="0.2" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball56" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="0.6" y="0.2" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball57" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="1.0" y="0.2" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball58" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="1.4" y="0.2" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball59" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="1.8" y="0.2" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball60" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="-1.8" y="0.6" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball61" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="-1.4" y="0.6" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball62" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="-1.0" y="0.6" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball63" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="-0.6" y="0.6" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball64" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="-0.2" y="0.6" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball65" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="0.2" y="0.6" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball66" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="0.6" y="0.6" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball67" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="1.0" y="0.6" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball68" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="1.4" y="0.6" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball69" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="1.8" y="0.6" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball70" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="-1.8" y="1.0" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball71" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="-1.4" y="1.0" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball72" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="-1.0" y="1.0" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball73" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="-0.6" y="1.0" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball74" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="-0.2" y="1.0" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball75" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="0.2" y="1.0" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball76" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="0.6" y="1.0" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball77" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="1.0" y="1.0" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball78" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="1.4" y="1.0" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball79" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="1.8" y="1.0" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball80" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="-1.8" y="1.4" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball81" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="-1.4" y="1.4" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball82" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="-1.0" y="1.4" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball83" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="-0.6" y="1.4" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball84" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="-0.2" y="1.4" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball85" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="0.2" y="1.4" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball86" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="0.6" y="1.4" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball87" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="1.0" y="1.4" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball88" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="1.4" y="1.4" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball89" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="1.8" y="1.4" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball90" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="-1.8" y="1.8" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball91" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="-1.4" y="1.8" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball92" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="-1.0" y="1.8" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball93" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="-0.6" y="1.8" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball94" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="-0.2" y="1.8" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball95" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="0.2" y="1.8" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball96" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="0.6" y="1.8" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball97" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="1.0" y="1.8" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball98" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="1.4" y="1.8" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
				</geometry>
				<geometry name="ball99" type="SPHERE" SLICES="16" STACKS="16">
					<TRANSLATE x="1.8" y="1.8" z="0.0" />
					<SCALE x="0.17" y="0.17" z="0.17" />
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
				<POSITION x="0.0" y="0.0" z="6.0" />
				<VIEW x="0.0" y="0.0" z="-1.0" />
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
