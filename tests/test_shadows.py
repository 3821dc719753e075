"""Shadow-map passes (class depthmap, and Nau3D's plugin name depthmap2): the light camera, the
depth map, and a shadow that falls on the side away from the light."""
from __future__ import annotations

import pytest

import nauscat

SHADOW_VS = """
#version 330
uniform mat4 PVM;
uniform mat4 M;
uniform mat4 lightSpaceMat;
in vec4 position;
out vec4 shadowCoord;
void main() {
    shadowCoord = lightSpaceMat * (M * position);
    gl_Position = PVM * position;
}
"""
SHADOW_FS = """
#version 330
uniform sampler2DShadow shadowMap;
uniform vec4 diffuse;
in vec4 shadowCoord;
out vec4 colour;
void main() {
    vec3 p = shadowCoord.xyz / shadowCoord.w;
    float lit = texture(shadowMap, vec3(p.xy, p.z - 0.005));
    colour = vec4(diffuse.rgb * (0.3 + 0.7 * lit), 1.0);
}
"""
DEPTH_VS = "#version 330\nuniform mat4 PVM;\nin vec4 position;\nvoid main() { gl_Position = PVM * position; }\n"
DEPTH_FS = "#version 330\nout vec4 c;\nvoid main() { c = vec4(1.0); }\n"
MLIB = """
<?xml version="1.0" ?>
<materialLib name="S">
  <renderTargets>
    <renderTarget name="depth"><SIZE width=256 height=256 /><depth name="shadowMap" internalFormat="DEPTH_COMPONENT24" /></renderTarget>
  </renderTargets>
  <shaders>
    <shader name="shadowed" vs="shadow.vert" ps="shadow.frag" />
    <shader name="depthOnly" vs="depth.vert" ps="depth.frag" />
  </shaders>
  <materials>
    <material name="depthOnly">
      <shader name="depthOnly"><values>
        <valueof uniform="PVM" type="RENDERER" component="PROJECTION_VIEW_MODEL" />
      </values></shader>
    </material>
    <material name="shadowed">
      <color><DIFFUSE r=1 g=1 b=1 a=1 /></color>
      <textures>
        <texture name="shadowMap" UNIT=1>
          <COMPARE_MODE value="COMPARE_REF_TO_TEXTURE" /><COMPARE_FUNC value="LEQUAL" />
        </texture>
      </textures>
      <shader name="shadowed"><values>
        <valueof uniform="PVM" type="RENDERER" component="PROJECTION_VIEW_MODEL" />
        <valueof uniform="M" type="RENDERER" component="MODEL" />
        <valueof uniform="lightSpaceMat" type="CAMERA" context="shadow#getShadowMap-LightCam" component="TS05_PVM_MATRIX" />
        <valueof uniform="shadowMap" type="TEXTURE_BINDING" id=1 component="UNIT" />
        <valueof uniform="diffuse" type="COLOR" component="DIFFUSE" />
      </values></shader>
    </material>
  </materials>
</materialLib>
"""
PROJECT = """
<?xml version="1.0" ?>
<project name="shadows" width=64 height=64>
  <assets>
    <scenes>
      <scene name="World">
        <geometry name="ground" type="SQUARE" material="ground"><SCALE x=4 y=1 z=4 /></geometry>
        <geometry name="block" type="BOX" material="block"><TRANSLATE x=0 y=1.2 z=0 /><SCALE x=0.5 y=0.5 z=0.5 /></geometry>
      </scene>
    </scenes>
    <viewports><viewport name="V"><CLEAR_COLOR r=0 g=0 b=0 a=1 /></viewport></viewports>
    <cameras>
      <camera name="Top">
        <viewport name="V" />
        <projection TYPE="ORTHO" LEFT=-4 RIGHT=4 BOTTOM=-4 TOP=4 NEAR=0.1 FAR=20 />
        <POSITION x=0 y=10 z=0 />
        <VIEW x=0 y=-1 z=0 />
        <UP x=0 y=0 z=-1 />
      </camera>
    </cameras>
    <lights><light name="Sun"><DIRECTION x=1 y=-1 z=0 /></light></lights>
    <materialLibs><materialLib filename="s.mlib" /></materialLibs>
  </assets>
  <pipelines>
    <pipeline name="shadow">
      <pass class="CLASS" name="getShadowMap">
        <scenes><scene name="World" /></scenes>
        <lights><light name="Sun" /></lights>
        <renderTarget name="depth" fromLibrary="S" />
        <materialMaps><map fromMaterial="*" toLibrary="S" toMaterial="depthOnly" /></materialMaps>
      </pass>
      <pass class="default" name="draw">
        <scenes><scene name="World" /></scenes>
        <camera name="Top" />
        <lights><light name="Sun" /></lights>
        <materialMaps><map fromMaterial="*" toLibrary="S" toMaterial="shadowed" /></materialMaps>
      </pass>
    </pipeline>
  </pipelines>
</project>
"""


@pytest.mark.parametrize("cls", ["depthmap", "depthmap2"])
def test_shadow_falls_away_from_the_light(write_files, runtime_factory, cls):
    root = write_files({"p.xml": PROJECT.replace("CLASS", cls), "s.mlib": MLIB, "shadow.vert": SHADOW_VS,
                        "shadow.frag": SHADOW_FS, "depth.vert": DEPTH_VS, "depth.frag": DEPTH_FS})
    project = nauscat.load(str(root / "p.xml"))
    assert "shadow#getShadowMap-LightCam" in project.cameras
    rt = runtime_factory(project).render()
    depth = rt.read("shadowMap")[..., 0]
    assert depth.min() < depth.max() <= 1.0  # the light camera saw the scene
    img = rt.read()[..., 0].astype(float)
    # top view, 8 units over 64 px (8 px per unit): the block covers x, z in [-0.5, 0.5] at height
    # 0.7..1.7; light travelling along +x and down at 45 degrees: its shadow lies at x in [0.7, 2.2]
    row = 32  # z = 0
    x = lambda wx: int(32 + wx * 8)  # noqa: E731 - world x to pixel column
    shadow_side = img[row, x(1.2):x(1.8)].mean()
    lit_side = img[row, x(-2.0):x(-1.2)].mean()
    assert lit_side == pytest.approx(255, abs=3)
    assert shadow_side == pytest.approx(0.3 * 255, abs=8)  # ambient only, as the shader says
    assert img[row + 16, x(1.5)] > 250  # off to the side (z = 2): not in the shadow
