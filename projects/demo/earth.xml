<?xml version="1.0" ?>
<!-- The Earth seen from space through its atmosphere: per-pixel single scattering (Rayleigh + Mie)
     into a float render target, then exposure tone mapping to the output. O'Neil's demo constants. -->
<project name="Earth from space (per-pixel demo)" width="512" height="512">
	<assets>
		<constants>
			<constant name="RT_WIDTH" value="512" />
			<constant name="RT_HEIGHT" value="512" />
		</constants>
		<attributes>
			<attribute type="RENDERER" name="fInnerRadius" data="FLOAT" value="10.0" />
			<attribute type="RENDERER" name="fOuterRadius" data="FLOAT" value="10.25" />
			<attribute type="RENDERER" name="fScaleDepth" data="FLOAT" value="0.25" />
			<attribute type="RENDERER" name="fKr" data="FLOAT" value="0.0025" />
			<attribute type="RENDERER" name="fKm" data="FLOAT" value="0.0010" />
			<attribute type="RENDERER" name="fESun" data="FLOAT" value="20.0" />
			<attribute type="RENDERER" name="g" data="FLOAT" value="0.99" />
			<attribute type="RENDERER" name="v3Wavelength" data="VEC3" x="0.650" y="0.570" z="0.475" />
			<attribute type="RENDERER" name="nSamples" data="INT" value="16" />
			<attribute type="RENDERER" name="groundAlbedo" data="VEC3" x="0.06" y="0.09" z="0.05" />
			<attribute type="RENDERER" name="fExposure" data="FLOAT" value="2.0" />
		</attributes>
		<viewports>
			<viewport name="Main">
				<CLEAR_COLOR r="0" g="0" b="0" a="1" />
			</viewport>
		</viewports>
		<cameras>
			<camera name="Eye">
				<viewport name="Main" />
				<TYPE value="PERSPECTIVE" />
				<FOV value="45" />
				<NEAR value="0.1" />
				<FAR value="100" />
				<POSITION x="0" y="3" z="36" />
				<LOOK_AT_POINT x="0" y="0" z="0" />
			</camera>
		</cameras>
		<lights>
			<light name="Sun">
				<DIRECTION x="-1" y="-0.3" z="-0.35" />
			</light>
		</lights>
		<materialLibs>
			<materialLib filename="earth.mlib" />
		</materialLibs>
	</assets>
	<pipelines>
		<pipeline name="perpixel">
			<pass class="quad" name="scatter">
				<renderTarget name="hdr" fromLibrary="Demo" />
				<material name="scatter" fromLibrary="Demo" />
			</pass>
			<pass class="quad" name="tonemap">
				<viewport name="Main" />
				<material name="tonemap" fromLibrary="Demo" />
			</pass>
		</pipeline>
	</pipelines>
</project>
