"""Runtime features on real renders: OBJ + MTL scenes, injection and material maps, viewports,
states, uniform semantics, the built-in default material."""
from __future__ import annotations

import numpy as np
import pytest

import nauscat
from tests.conftest import QUAD_VS

FLAT_VS = """
#version 330
uniform mat4 PVM;
in vec4 position;
void main() { gl_Position = PVM * position; }
"""
FLAT_FS = """
#version 330
uniform vec4 diffuse;
out vec4 c;
void main() { c = diffuse; }
"""
# two unit triangles side by side in the XY plane, materials "left" and "right"
OBJ = """
mtllib two.mtl
v -2 -1 0
v 0 -1 0
v -1 1 0
v 0 -1 0
v 2 -1 0
v 1 1 0
usemtl left
f 1 2 3
usemtl right
f 4 5 6
"""
MTL = """
newmtl left
Kd 1 0 0
newmtl right
Kd 0 1 0
"""


def project_xml(pass_body: str, extra_assets: str = "", size: int = 32) -> str:
    return f"""
    <?xml version="1.0" ?>
    <project name="features" width={size} height={size}>
      <assets>
        {extra_assets}
        <scenes><scene name="Tris"><file name="two.obj"/></scene></scenes>
        <viewports><viewport name="V"><CLEAR_COLOR r=0 g=0 b=0 a=1 /></viewport></viewports>
        <cameras>
          <camera name="C">
            <viewport name="V"/>
            <projection TYPE="ORTHO" LEFT=-2 RIGHT=2 BOTTOM=-2 TOP=2 NEAR=0.1 FAR=10 />
            <POSITION x=0 y=0 z=5/>
            <LOOK_AT_POINT x=0 y=0 z=0/>
          </camera>
        </cameras>
        <lights><light name="Sun"><DIRECTION x=0 y=0 z=-1 /><COLOR r=0.5 g=0.5 b=0.5 /></light></lights>
        <materialLibs><materialLib filename="lib.mlib"/></materialLibs>
      </assets>
      <pipelines>
        <pipeline name="p">
          <pass class="default" name="draw">
            <scenes><scene name="Tris"/></scenes>
            <camera name="C"/>
            <lights><light name="Sun"/></lights>
            {pass_body}
          </pass>
        </pipeline>
      </pipelines>
    </project>
    """


LIB = """
<?xml version="1.0" ?>
<materialLib name="L">
  <states><state name="noCull"><CULL_FACE value=false /></state></states>
  <shaders><shader name="flat" vs="flat.vert" ps="flat.frag" /></shaders>
  <materials>
    <material name="blue">
      <color><DIFFUSE r=0 g=0 b=1 a=1 /></color>
      <shader name="flat"><values>
        <valueof uniform="PVM" type="RENDERER" component="PROJECTION_VIEW_MODEL" />
        <valueof uniform="diffuse" type="COLOR" component="DIFFUSE" />
      </values></shader>
    </material>
    <material name="flatShader">
      <color><DIFFUSE r=1 g=1 b=1 a=1 /></color>
      <shader name="flat"><values>
        <valueof uniform="PVM" type="RENDERER" component="PROJECTION_VIEW_MODEL" />
        <valueof uniform="diffuse" type="COLOR" component="DIFFUSE" />
      </values></shader>
    </material>
  </materials>
</materialLib>
"""


def render(write_files, runtime_factory, pass_body="", extra_assets="", files=None, **kw):
    all_files = {"p.xml": project_xml(pass_body, extra_assets), "lib.mlib": LIB, "two.obj": OBJ, "two.mtl": MTL,
                 "flat.vert": FLAT_VS, "flat.frag": FLAT_FS, "q.vert": QUAD_VS}
    all_files.update(files or {})
    root = write_files(all_files)
    project = nauscat.load(str(root / "p.xml"))
    rt = runtime_factory(project, **kw)
    return rt, rt.render().read()


# pixel centres of the two triangles: world (-1, -0.5) and (1, -0.5) with ortho ±2 over 32 px
LEFT_PX = (20, 8)   # (row, col)
RIGHT_PX = (20, 24)


def test_obj_with_mtl_drawn_by_default_material(write_files, runtime_factory):
    """No maps: each MTL material is a copy of __nauDefault with its Kd: Kd·light·N·L + 0.3·Kd (Nau3D's
    default material's fixed ambient)."""
    rt, img = render(write_files, runtime_factory)
    left, right = img[LEFT_PX][:3].astype(int), img[RIGHT_PX][:3].astype(int)
    # Kd (1,0,0), light colour 0.5, N·L = 1, plus 0.3 Kd -> 0.8
    assert left[0] == pytest.approx(0.8 * 255, abs=1) and left[1] == 0 and left[2] == 0
    assert right[1] == pytest.approx(0.8 * 255, abs=1) and right[0] == 0
    assert img[2, 2, :3].max() == 0  # background: the viewport's CLEAR_COLOR


def test_material_map_prefix_and_wildcard(write_files, runtime_factory):
    body = '<materialMaps><map fromMaterial="ri*" toLibrary="L" toMaterial="blue" /></materialMaps>'
    _, img = render(write_files, runtime_factory, body)
    assert tuple(img[RIGHT_PX][:3]) == (0, 0, 255)  # "right" matched the prefix
    assert img[LEFT_PX][0] > 150  # "left" keeps its own material
    body = '<materialMaps><map fromMaterial="*" toLibrary="L" toMaterial="blue" /></materialMaps>'
    _, img = render(write_files, runtime_factory, body)
    assert tuple(img[LEFT_PX][:3]) == (0, 0, 255) and tuple(img[RIGHT_PX][:3]) == (0, 0, 255)


def test_injection_keeps_model_colours_with_injected_shader(write_files, runtime_factory):
    body = """<injectionMaps><map toMaterial="*">
                <shader fromMaterial="flatShader" fromLibrary="L" />
              </map></injectionMaps>"""
    _, img = render(write_files, runtime_factory, body)
    # the flat shader outputs the model's own diffuse unlit: exactly Kd
    assert tuple(img[LEFT_PX][:3]) == (255, 0, 0) and tuple(img[RIGHT_PX][:3]) == (0, 255, 0)


def test_injected_colour_replaces_only_named_parts(write_files, runtime_factory):
    body = """<injectionMaps><map toMaterial="left">
                <shader fromMaterial="flatShader" fromLibrary="L" />
                <color fromMaterial="blue" fromLibrary="L" diffuse=true />
              </map></injectionMaps>"""
    _, img = render(write_files, runtime_factory, body)
    assert tuple(img[LEFT_PX][:3]) == (0, 0, 255)
    assert img[RIGHT_PX][1] == pytest.approx(0.8 * 255, abs=1)  # not matched: default material


def test_back_faces_culled_unless_state_says_otherwise(write_files, runtime_factory):
    # seen from behind (camera at -z), the triangles are back-facing and culled by default
    behind = {"p.xml": project_xml("").replace("<POSITION x=0 y=0 z=5/>", "<POSITION x=0 y=0 z=-5/>")}
    _, img = render(write_files, runtime_factory, files=behind)
    assert img[..., :3].max() == 0
    body = """<injectionMaps><map toMaterial="*">
                <shader fromMaterial="flatShader" fromLibrary="L" />
                <state name="noCull" fromLibrary="L" />
              </map></injectionMaps>"""
    behind = {"p.xml": project_xml(body).replace("<POSITION x=0 y=0 z=5/>", "<POSITION x=0 y=0 z=-5/>")}
    _, img = render(write_files, runtime_factory, files=behind)
    # mirrored: the red triangle is now on the right
    assert tuple(img[RIGHT_PX][:3]) == (255, 0, 0)


def test_relative_and_absolute_viewports(write_files, runtime_factory):
    """A viewport covering the right half (ORIGIN x=0.5 relative, SIZE 16x32 absolute)."""
    xml = project_xml('<viewport name="Half"/>').replace(
        "<viewports>", '<viewports><viewport name="Half"><ORIGIN x=0.5 y=0 /><SIZE width=16 height=32 />'
                       '<CLEAR_COLOR r=1 g=1 b=1 a=1 /></viewport>')
    rt, img = render(write_files, runtime_factory, files={"p.xml": xml})
    vp = rt.views.viewport_values("Half")
    assert vp["ABSOLUTE_ORIGIN"] == (16.0, 0.0) and vp["ABSOLUTE_SIZE"] == (16.0, 32.0)
    assert vp["ABSOLUTE_RATIO"] == 0.5
    assert img[:, :16, :3].max() == 0, "nothing drawn or cleared outside the viewport"
    assert img[0, 31, :3].min() == 255, "the viewport is cleared with its own CLEAR_COLOR"
    # ortho camera, aspect ignored: the whole scene squeezed into the right half
    assert img[20, 20][0] > 150  # the left (red) triangle lands at x = 16 + 16 * 0.25


def test_uniform_semantics_camera_light_viewport_pass(write_files, runtime_factory, gl_ctx):
    """Every listed valueof semantic reaches the shader with the right value (read back as floats)."""
    fs = """
    #version 330
    uniform vec4 camPos;
    uniform vec4 lightDir;
    uniform vec4 lightNormDir;
    uniform vec4 lightColour;
    uniform float camNear;
    uniform float camFar;
    uniform vec2 vpSize;
    uniform float vpRatio;
    uniform int lightCount;
    uniform float passValue;
    uniform vec3 userVec;
    layout(location = 0) out vec4 o0;
    layout(location = 1) out vec4 o1;
    layout(location = 2) out vec4 o2;
    layout(location = 3) out vec4 o3;
    void main() {
        o0 = camPos;
        o1 = vec4(lightNormDir.xyz, lightColour.r);
        o2 = vec4(camNear, camFar, vpSize.x, vpRatio);
        o3 = vec4(float(lightCount), passValue, userVec.yz) + 0.0 * lightDir;
    }
    """
    mlib = """
    <?xml version="1.0" ?>
    <materialLib name="U">
      <renderTargets>
        <renderTarget name="rt"><SIZE width=4 height=2 />
          <colors>
            <color name="o0" internalFormat="RGBA32F" /><color name="o1" internalFormat="RGBA32F" />
            <color name="o2" internalFormat="RGBA32F" /><color name="o3" internalFormat="RGBA32F" />
          </colors>
        </renderTarget>
      </renderTargets>
      <shaders><shader name="probe" vs="q.vert" ps="probe.frag" /></shaders>
      <materials>
        <material name="probe">
          <shader name="probe"><values>
            <valueof uniform="camPos" type="CAMERA" context="C" component="POSITION" />
            <valueof uniform="lightDir" type="LIGHT" context="Sun" component="DIRECTION" />
            <valueof uniform="lightNormDir" type="LIGHT" context="Sun" component="NORMALIZED_DIRECTION" />
            <valueof uniform="lightColour" type="LIGHT" context="Sun" component="COLOR" />
            <valueof uniform="camNear" type="CAMERA" context="C" component="NEAR" />
            <valueof uniform="camFar" type="CAMERA" context="C" component="FAR" />
            <valueof uniform="vpSize" type="VIEWPORT" component="ABSOLUTE_SIZE" />
            <valueof uniform="vpRatio" type="VIEWPORT" component="ABSOLUTE_RATIO" />
            <valueof uniform="lightCount" type="RENDERER" component="LIGHT_COUNT" />
            <valueof uniform="passValue" type="PASS" component="weight" />
            <valueof uniform="userVec" type="RENDERER" component="v3Wavelength" />
          </values></shader>
        </material>
      </materials>
    </materialLib>
    """
    xml = """
    <?xml version="1.0" ?>
    <project name="semantics" width=8 height=8>
      <assets>
        <attributes>
          <attribute type="PASS" name="weight" data="FLOAT" value="0" />
          <attribute type="RENDERER" name="v3Wavelength" data="VEC3" x="0.65" y="0.57" z="0.475" />
        </attributes>
        <cameras><camera name="C"><POSITION x=1 y=2 z=3 /><NEAR value=0.5 /><FAR value=250 /></camera></cameras>
        <lights><light name="Sun"><DIRECTION x=0 y=-3 z=4 /><COLOR r=0.25 g=1 b=1 /></light>
                <light name="Moon" /></lights>
        <materialLibs><materialLib filename="u.mlib"/></materialLibs>
      </assets>
      <pipelines><pipeline name="p">
        <pass class="quad" name="probe">
          <weight value=0.75 />
          <lights><light name="Sun"/><light name="Moon"/></lights>
          <renderTarget name="rt" fromLibrary="U" />
          <material name="probe" fromLibrary="U" />
        </pass>
      </pipeline></pipelines>
    </project>
    """
    root = write_files({"p.xml": xml, "u.mlib": mlib, "q.vert": QUAD_VS, "probe.frag": fs})
    rt = runtime_factory(nauscat.load(str(root / "p.xml")), keep=("U::o0",)).render()
    px = [rt.read(f"o{i}")[0, 0] for i in range(4)]
    np.testing.assert_allclose(px[0], [1, 2, 3, 1])  # POSITION gets w = 1
    np.testing.assert_allclose(px[1], [0, -0.6, 0.8, 0.25], rtol=1e-6)  # normalised (0,-3,4)/5
    np.testing.assert_allclose(px[2], [0.5, 250, 4, 2.0])  # RT pass: the viewport is the target (4x2)
    np.testing.assert_allclose(px[3], [2, 0.75, 0.57, 0.475], rtol=1e-6)


def test_gl_error_state_clean_after_many_runtimes(write_files, runtime_factory, gl_ctx):
    for _ in range(3):
        rt, img = render(write_files, runtime_factory)
        assert img.shape == (32, 32, 4)
        rt.release()
        assert gl_ctx.error == "GL_NO_ERROR"


def test_info_command_names_renderer(capsys):
    from nauscat.cli import main

    assert main(["info"]) == 0
    out = capsys.readouterr().out
    assert "renderer:" in out and "version:" in out and "EGL device 0" in out


IMAGE_PROJECT = """
<?xml version="1.0" ?>
<project name="image" width=8 height=4>
  <assets><materialLibs><materialLib filename="i.mlib"/></materialLibs></assets>
  <pipelines><pipeline name="p">
    <pass class="quad" name="show"><texture name="picture" fromLibrary="I" /></pass>
  </pipeline></pipelines>
</project>
"""
IMAGE_MLIB = """
<?xml version="1.0" ?>
<materialLib name="I">
  <textures><texture name="picture" filename="images\\\\pic.png" /></textures>
</materialLib>
"""


def test_image_texture_keeps_top_row_on_top(write_files, runtime_factory):
    """A PNG drawn by a quad pass comes back as it was written (no flip on the way in or out);
    the path uses a Windows backslash."""
    from PIL import Image

    root = write_files({"p.xml": IMAGE_PROJECT, "i.mlib": IMAGE_MLIB})
    picture = np.zeros((4, 8, 4), np.uint8)
    picture[..., 3] = 255
    picture[0, :, 0] = 255          # top row red
    picture[-1, :, 2] = 255         # bottom row blue
    picture[:, 0, 1] = 255          # left column green
    (root / "images").mkdir()
    Image.fromarray(picture).save(root / "images" / "pic.png")
    # at 1:1 size, the default LINEAR filter samples texel centres exactly
    out = runtime_factory(nauscat.load(str(root / "p.xml"))).render().read()
    np.testing.assert_array_equal(out, picture)


def test_missing_image_is_an_error_naming_the_path(write_files, runtime_factory):
    root = write_files({"p.xml": IMAGE_PROJECT, "i.mlib": IMAGE_MLIB})
    with pytest.raises(nauscat.LoadError) as info:
        nauscat.load(str(root / "p.xml"))
    assert str(root / "images" / "pic.png") in str(info.value) and "i.mlib:3:" in str(info.value)


GS = """
#version 330
layout(triangles) in;
layout(triangle_strip, max_vertices = 3) out;
out vec4 tint;
void main() {
    for (int i = 0; i < 3; ++i) {
        gl_Position = gl_in[i].gl_Position;
        tint = vec4(1.0, 0.5, 0.25, 1.0);
        EmitVertex();
    }
    EndPrimitive();
}
"""
GS_FS = """
#version 330
in vec4 tint;
out vec4 c;
void main() { c = tint; }
"""


def test_geometry_shader_stage(write_files, runtime_factory):
    lib = LIB.replace('<shaders><shader name="flat" vs="flat.vert" ps="flat.frag" /></shaders>',
                      '<shaders><shader name="flat" vs="flat.vert" gs="tint.geom" ps="tint.frag" /></shaders>')
    body = '<materialMaps><map fromMaterial="*" toLibrary="L" toMaterial="flatShader" /></materialMaps>'
    rt, img = render(write_files, runtime_factory, body, files={"lib.mlib": lib, "tint.geom": GS,
                                                                "tint.frag": GS_FS})
    assert tuple(img[LEFT_PX]) == (255, 128, 64, 255)
    # the material binds 'diffuse', which the geometry-shader program does not use: reported, not fatal
    assert any("diffuse" in d.message and "no active uniform" in d.message for d in rt.diagnostics)


def test_builtin_emission_materials_draw_their_colour(write_files, runtime_factory):
    xml = project_xml("").replace('<scenes><scene name="Tris"><file name="two.obj"/></scene></scenes>', """
        <scenes><scene name="Tris">
          <geometry name="b" type="BOX" material="__Emission Purple"><SCALE x=0.5 y=0.5 z=0.5 /></geometry>
        </scene></scenes>""")
    _, img = render(write_files, runtime_factory, files={"p.xml": xml})
    assert tuple(img[16, 16][:3]) == (255, 0, 255)  # emission only: no light, no ambient
    from nauscat.project.loader import BUILTIN_MLIB

    lib = nauscat.load_library(BUILTIN_MLIB)
    assert {"__Emission White", "__Emission Yellow", "__Black", "__Light Grey", "__Quad"} <= set(lib.materials)
