"""Real renders on llvmpipe through EGL: analytic images, float targets, pass modes, shader errors."""
from __future__ import annotations

import math

import numpy as np
import pytest

import nauscat
from tests.conftest import QUAD_VS
from nauscat.errors import NauscatError, ShaderError

SIZE = 64
HALF_WIDTH = 2.0  # ortho LEFT/RIGHT/BOTTOM/TOP = ±2 world units over SIZE pixels

LAMBERT_VS = """
    #version 330
    uniform mat4 PVM;
    uniform mat3 NormalMatrix;
    uniform mat4 V;
    uniform vec4 lightDirection;
    in vec4 position;
    in vec3 normal;
    out vec3 n;
    out vec3 toLight;
    void main() {
        n = NormalMatrix * normal;
        toLight = -(V * vec4(lightDirection.xyz, 0.0)).xyz;
        gl_Position = PVM * position;
    }
"""
LAMBERT_FS = """
    #version 330
    uniform vec4 diffuse;
    in vec3 n;
    in vec3 toLight;
    out vec4 colour;
    void main() {
        float lambert = max(dot(normalize(n), normalize(toLight)), 0.0);
        colour = vec4(diffuse.rgb * lambert, 1.0);
    }
"""
LAMBERT_MLIB = """
    <?xml version="1.0" ?>
    <materialLib name="Test">
      <shaders>
        <shader name="lambert" vs="lambert.vert" ps="lambert.frag" />
      </shaders>
      <materials>
        <material name="lambert">
          <color><DIFFUSE r=0.8 g=0.6 b=0.4 a=1 /></color>
          <shader name="lambert">
            <values>
              <valueof uniform="PVM" type="RENDERER" context="CURRENT" component="PROJECTION_VIEW_MODEL" />
              <valueof uniform="NormalMatrix" type="RENDERER" context="CURRENT" component="NORMAL" />
              <valueof uniform="V" type="RENDERER" context="CURRENT" component="VIEW" />
              <valueof uniform="lightDirection" type="LIGHT" context="CURRENT" id=0 component="DIRECTION" />
              <valueof uniform="diffuse" type="COLOR" context="CURRENT" component="DIFFUSE" />
            </values>
          </shader>
        </material>
      </materials>
    </materialLib>
"""


def sphere_project(light=(0.0, 0.0, -1.0), slices=96):
    lx, ly, lz = light
    return f"""
    <?xml version="1.0" ?>
    <project name="ortho sphere" width={SIZE} height={SIZE}>
      <assets>
        <scenes>
          <scene name="S">
            <geometry name="ball" type="SPHERE" SLICES={slices} STACKS={slices} />
          </scene>
        </scenes>
        <viewports><viewport name="V"><CLEAR_COLOR r=0 g=0 b=0 a=1 /></viewport></viewports>
        <cameras>
          <camera name="C">
            <viewport name="V"/>
            <projection TYPE="ORTHO" LEFT=-{HALF_WIDTH} RIGHT={HALF_WIDTH} BOTTOM=-{HALF_WIDTH} TOP={HALF_WIDTH}
                        NEAR=0.1 FAR=10 />
            <POSITION x=0 y=0 z=5/>
            <VIEW x=0 y=0 z=-1/>
          </camera>
        </cameras>
        <lights><light name="Sun"><DIRECTION x={lx} y={ly} z={lz} /></light></lights>
        <materialLibs><materialLib filename="test.mlib"/></materialLibs>
      </assets>
      <pipelines>
        <pipeline name="p">
          <pass class="default" name="draw">
            <scenes><scene name="S"/></scenes>
            <camera name="C"/>
            <lights><light name="Sun"/></lights>
            <materialMaps><map fromMaterial="*" toLibrary="Test" toMaterial="lambert"/></materialMaps>
          </pass>
        </pipeline>
      </pipelines>
    </project>
    """


def load_sphere(write_files, **kw):
    root = write_files({"p.xml": sphere_project(**kw), "test.mlib": LAMBERT_MLIB,
                        "lambert.vert": LAMBERT_VS, "lambert.frag": LAMBERT_FS})
    return nauscat.load(str(root / "p.xml"))


def test_lit_sphere_matches_lambert_and_projection(write_files, runtime_factory):
    light = np.array([-1.0, -1.0, -1.0])  # the direction light travels
    project = load_sphere(write_files, light=tuple(light))
    image = runtime_factory(project).render().read()
    assert image.shape == (SIZE, SIZE, 4) and image.dtype == np.uint8
    diffuse = np.array([0.8, 0.6, 0.4])
    to_light = -light / np.linalg.norm(light)

    # pixel centres -> world (x, y); the sphere's normal there is (x, y, sqrt(1 - x² - y²))
    px = (np.arange(SIZE) + 0.5) / SIZE * 2 * HALF_WIDTH - HALF_WIDTH
    x, y = np.meshgrid(px, -px)  # image rows run top to bottom, world y runs up
    r2 = x * x + y * y
    inside = r2 < 0.9 ** 2  # away from the silhouette, where tessellation matters least
    normal = np.stack([x, y, np.sqrt(np.clip(1 - r2, 0, 1))], axis=-1)
    expected = np.clip(normal @ to_light, 0, None)[..., None] * diffuse * 255
    err = np.abs(image[..., :3].astype(float) - expected)[inside]
    # 96 slices: interpolated normals are within ~0.1 % of the true ones; one 8-bit step of rounding
    assert err.max() <= 2.0, f"max error {err.max():.2f} of 255"

    # centre pixel: N = +z exactly, so the colour is diffuse * (N·L)
    centre_expected = diffuse * to_light[2] * 255
    centre = image[SIZE // 2 - 1:SIZE // 2 + 1, SIZE // 2 - 1:SIZE // 2 + 1, :3].mean(axis=(0, 1))
    np.testing.assert_allclose(centre, centre_expected, atol=1.5)


def test_silhouette_radius_matches_ortho_projection(write_files, runtime_factory):
    project = load_sphere(write_files, light=(0.0, 0.0, -1.0))
    image = runtime_factory(project).render().read()
    covered = image[..., :3].max(axis=2) > 0
    # unit sphere, ortho ±2 over 64 px: 16 px radius; area = pi r²
    radius_from_area = math.sqrt(covered.sum() / math.pi)
    assert abs(radius_from_area - SIZE / (2 * HALF_WIDTH)) <= 1.0
    row = covered[SIZE // 2]
    width = row.sum()
    assert abs(width / 2 - 16) <= 1.0
    # centred: as many covered pixels left of the middle as right of it
    assert abs(row[: SIZE // 2].sum() - row[SIZE // 2:].sum()) <= 1


FLOAT_PROJECT = """
<?xml version="1.0" ?>
<project name="float chain" width=32 height=16>
  <assets>
    <materialLibs><materialLib filename="f.mlib"/></materialLibs>
  </assets>
  <pipelines>
    <pipeline name="p">
      <pass class="quad" name="produce">
        <renderTarget name="hdr" fromLibrary="F" />
        <material name="produce" fromLibrary="F" />
      </pass>
      <pass class="quad" name="show">
        <texture name="values" fromLibrary="F" />
      </pass>
    </pipeline>
  </pipelines>
</project>
"""
FLOAT_MLIB = """
<?xml version="1.0" ?>
<materialLib name="F">
  <renderTargets>
    <renderTarget name="hdr">
      <SIZE width=32 height=16 />
      <colors><color name="values" internalFormat="RGBA32F" /></colors>
    </renderTarget>
  </renderTargets>
  <shaders><shader name="produce" vs="q.vert" ps="produce.frag" /></shaders>
  <materials>
    <material name="produce">
      <shader name="produce"><values>
        <valueof uniform="scale" type="RENDERER" component="scale" />
      </values></shader>
    </material>
  </materials>
</materialLib>
"""
PRODUCE_FS = """
#version 330
uniform float scale;
in vec2 uv;
out vec4 v;
void main() { v = vec4(uv.x * scale, 1e5, -2.5, uv.y); }
"""


def test_float_target_then_quad_pass_keeps_values_above_one(write_files, runtime_factory):
    root = write_files({"p.xml": FLOAT_PROJECT.replace("<assets>", """<assets>
    <attributes><attribute type="RENDERER" name="scale" data="FLOAT" value="3.0"/></attributes>"""),
                        "f.mlib": FLOAT_MLIB, "q.vert": QUAD_VS, "produce.frag": PRODUCE_FS})
    project = nauscat.load(str(root / "p.xml"))
    rt = runtime_factory(project).render()
    values = rt.read("values")
    assert values.dtype == np.float32 and values.shape == (16, 32, 4)
    # uv.x at pixel centres is (i + 0.5) / 32; times the user attribute scale = 3
    expected_x = (np.arange(32) + 0.5) / 32 * 3.0
    np.testing.assert_allclose(values[0, :, 0], expected_x, rtol=1e-6)
    assert values.max() == pytest.approx(1e5) and values[..., 2].min() == pytest.approx(-2.5)
    # top row first: uv.y is largest in row 0
    assert values[0, 0, 3] == pytest.approx(15.5 / 16) and values[-1, 0, 3] == pytest.approx(0.5 / 16)
    assert rt.read("F::values").tobytes() == values.tobytes()
    # the output is the quad pass showing the texture: 8-bit, so clamped to [0, 1]
    out = rt.read()
    assert out.dtype == np.uint8
    assert out[0, -1, 0] == 255 and out[0, 0, 0] == round(0.5 / 32 * 3 * 255)
    assert out[..., 2].max() == 0  # -2.5 clamps to 0


MODES_PROJECT = """
<?xml version="1.0" ?>
<project name="modes" width=8 height=8>
  <assets><materialLibs><materialLib filename="m.mlib"/></materialLibs></assets>
  <pipelines>
    <pipeline name="p">
      <pass class="quad" name="init">
        <mode value="RUN_ONCE" />
        <renderTarget name="acc" fromLibrary="M" />
        <material name="quarter" fromLibrary="M" />
      </pass>
      <pass class="quad" name="add">
        <mode value="{mode}" />
        <COLOR_CLEAR value=false />
        <renderTarget name="acc" fromLibrary="M" />
        <material name="eighth" fromLibrary="M" />
      </pass>
      <pass class="quad" name="show">
        <texture name="sum" fromLibrary="M" />
      </pass>
    </pipeline>
  </pipelines>
</project>
"""
MODES_MLIB = """
<?xml version="1.0" ?>
<materialLib name="M">
  <renderTargets>
    <renderTarget name="acc"><SIZE width=8 height=8 /><colors><color name="sum" internalFormat="R32F" /></colors>
    </renderTarget>
  </renderTargets>
  <states>
    <state name="add"><BLEND value=true /><BLEND_SRC value="ONE" /><BLEND_DST value="ONE" /></state>
  </states>
  <shaders><shader name="const" vs="q.vert" ps="const.frag" /></shaders>
  <materials>
    <material name="quarter">
      <shader name="const"><values><valueof uniform="k" type="PASS" component="k" /></values></shader>
    </material>
    <material name="eighth">
      <state name="add" />
      <shader name="const"><values><valueof uniform="k" type="PASS" component="k" /></values></shader>
    </material>
  </materials>
</materialLib>
"""
CONST_FS = """
#version 330
uniform float k;
out vec4 v;
void main() { v = vec4(k); }
"""


@pytest.mark.parametrize("mode, frames, expected", [
    ("RUN_ALWAYS", 3, 0.25 + 3 * 0.125),
    ("SKIP_FIRST_FRAME", 3, 0.25 + 2 * 0.125),
    ("RUN_EVEN", 4, 0.25 + 2 * 0.125),
    ("RUN_ODD", 4, 0.25 + 2 * 0.125),
    ("RUN_ONCE", 3, 0.25 + 0.125),
])
def test_run_modes_across_frames(write_files, runtime_factory, mode, frames, expected):
    """init runs once (0.25); 'add' blends +0.125 on the frames its mode allows, never clearing."""
    xml = MODES_PROJECT.replace("{mode}", mode).replace("<assets>", """<assets>
      <attributes><attribute type="PASS" name="k" data="FLOAT" value="0"/></attributes>""")
    xml = xml.replace('<mode value="RUN_ONCE" />\n', '<mode value="RUN_ONCE" />\n        <k value=0.25 />\n', 1)
    xml = xml.replace(f'<mode value="{mode}" />\n', f'<mode value="{mode}" />\n        <k value=0.125 />\n', 1) \
        if mode != "RUN_ONCE" else xml.replace('<COLOR_CLEAR value=false />', '<COLOR_CLEAR value=false />\n'
                                                                             '        <k value=0.125 />')
    root = write_files({"p.xml": xml, "m.mlib": MODES_MLIB, "q.vert": QUAD_VS, "const.frag": CONST_FS})
    rt = runtime_factory(nauscat.load(str(root / "p.xml")))
    rt.render(frames)
    total = rt.read("sum")
    assert total.shape == (8, 8, 1)
    np.testing.assert_allclose(total, expected, rtol=1e-6)


def test_dont_run_and_unread_targets_are_skipped(write_files, runtime_factory):
    xml = FLOAT_PROJECT.replace('<pass class="quad" name="show">', """<pass class="quad" name="unused">
        <renderTarget name="other" fromLibrary="F" />
        <material name="produce" fromLibrary="F" />
      </pass>
      <pass class="quad" name="off">
        <mode value="DONT_RUN" />
        <material name="produce" fromLibrary="F" />
      </pass>
      <pass class="quad" name="show">""").replace("<assets>", """<assets>
    <attributes><attribute type="RENDERER" name="scale" data="FLOAT" value="1.0"/></attributes>""")
    mlib = FLOAT_MLIB.replace("</renderTargets>", """<renderTarget name="other"><SIZE width=4 height=4 />
      <colors><color name="ignored" internalFormat="RGBA8" /></colors></renderTarget></renderTargets>""")
    root = write_files({"p.xml": xml, "f.mlib": mlib, "q.vert": QUAD_VS, "produce.frag": PRODUCE_FS})
    project = nauscat.load(str(root / "p.xml"))
    plan = nauscat.make_plan(project)
    live = {pp.name: pp.live for pp in plan.passes}
    assert live == {"produce": True, "unused": False, "off": False, "show": True}
    reasons = {pp.name: pp.reason for pp in plan.passes}
    assert "nobody reads" in reasons["unused"] and "DONT_RUN" in reasons["off"]
    rt = runtime_factory(project).render()
    with pytest.raises(NauscatError, match=r"keep=\('F::ignored',\)"):
        rt.read("ignored")
    # asked for by name, the skipped pass runs
    rt2 = runtime_factory(project, keep=("F::ignored",)).render()
    assert rt2.read("ignored").shape == (4, 4, 4)


def test_plan_checks_that_every_input_is_produced(write_files, runtime_factory, capsys):
    """Falcor's graph check: 'show' reads F::values, which only a DONT_RUN pass writes; the plan says
    so, located at the reading pass, and so do `plan` and `render`."""
    xml = FLOAT_PROJECT.replace('<material name="produce" fromLibrary="F" />',
                                '<mode value="DONT_RUN" />\n        <material name="produce" fromLibrary="F" />')
    xml = xml.replace("<assets>", """<assets>
    <attributes><attribute type="RENDERER" name="scale" data="FLOAT" value="1.0"/></attributes>""")
    root = write_files({"p.xml": xml, "f.mlib": FLOAT_MLIB, "q.vert": QUAD_VS, "produce.frag": PRODUCE_FS})
    project = nauscat.load(str(root / "p.xml"))
    (d,) = nauscat.make_plan(project).diagnostics
    assert d.severity == "warning" and d.message.startswith("pass 'show' reads 'F::values', which no live pass writes")
    assert "pass produce would, but does not run" in d.message
    line = xml.lstrip("\n").splitlines().index('      <pass class="quad" name="show">') + 1
    assert d.location.line_col == (line, 8)  # at the tag name of the reading pass
    rt = runtime_factory(project)
    assert d.message in [w.message for w in rt.diagnostics]
    from nauscat.cli import main

    assert main(["plan", str(root / "p.xml")]) == 0
    assert "which no live pass writes" in capsys.readouterr().err
    # the same passes with the producer running: nothing to report
    (root / "p.xml").write_text(xml.replace('<mode value="DONT_RUN" />', ""))
    assert nauscat.make_plan(nauscat.load(str(root / "p.xml"))).diagnostics == []


def test_compile_error_names_included_file_and_line(write_files, runtime_factory):
    root = write_files({"p.xml": FLOAT_PROJECT.replace("<assets>", """<assets>
    <attributes><attribute type="RENDERER" name="scale" data="FLOAT" value="1.0"/></attributes>"""),
                        "f.mlib": FLOAT_MLIB, "q.vert": QUAD_VS,
                        "produce.frag": PRODUCE_FS.replace("uniform float scale;",
                                                           'uniform float scale;\n#include "lib/helpers.glsl"'),
                        "lib/helpers.glsl": "// helpers\nfloat twice(float x) {\n    return 2.0 * x +;\n}\n"})
    project = nauscat.load(str(root / "p.xml"))
    rt = runtime_factory(project)  # programs are built lazily, on the first frame
    with pytest.raises(ShaderError) as info:
        rt.render()
    text = str(info.value)
    assert f"{root / 'lib' / 'helpers.glsl'}:3:" in text or "lib/helpers.glsl:3:" in text
    assert "return 2.0 * x +;" in text  # the offending source line is shown


def test_compile_error_on_first_render(write_files, runtime_factory):
    root = write_files({"p.xml": FLOAT_PROJECT.replace("<assets>", """<assets>
    <attributes><attribute type="RENDERER" name="scale" data="FLOAT" value="1.0"/></attributes>"""),
                        "f.mlib": FLOAT_MLIB, "q.vert": QUAD_VS,
                        "produce.frag": PRODUCE_FS.replace("out vec4 v;", "out vec4 v;\nfloat broken = ;")})
    rt = runtime_factory(nauscat.load(str(root / "p.xml")))
    with pytest.raises(ShaderError) as info:
        rt.render()
    diag = info.value.errors[0]
    assert diag.location.path.endswith("produce.frag") and diag.location.line_col[0] == 5
    assert "float broken = ;" in str(info.value)


def test_uniform_type_mismatch_names_both(write_files, runtime_factory):
    root = write_files({"p.xml": FLOAT_PROJECT.replace("<assets>", """<assets>
    <attributes><attribute type="RENDERER" name="scale" data="VEC4" x=1 y=1 z=1 w=1/></attributes>"""),
                        "f.mlib": FLOAT_MLIB, "q.vert": QUAD_VS, "produce.frag": PRODUCE_FS})
    rt = runtime_factory(nauscat.load(str(root / "p.xml")))
    with pytest.raises(ShaderError) as info:
        rt.render()
    message = str(info.value)
    assert "uniform 'scale' is declared float" in message and "VEC4" in message
    assert "f.mlib:" in message  # located at the valueof


def test_unfed_uniform_is_reported_once(write_files, runtime_factory):
    fs = PRODUCE_FS.replace("uniform float scale;", "uniform float scale;\nuniform float forgotten;").replace(
        "uv.y)", "uv.y + forgotten)")
    root = write_files({"p.xml": FLOAT_PROJECT.replace("<assets>", """<assets>
    <attributes><attribute type="RENDERER" name="scale" data="FLOAT" value="1.0"/></attributes>"""),
                        "f.mlib": FLOAT_MLIB, "q.vert": QUAD_VS, "produce.frag": fs})
    rt = runtime_factory(nauscat.load(str(root / "p.xml")))
    rt.render(3)
    notes = [d.message for d in rt.diagnostics if "forgotten" in d.message]
    assert len(notes) == 1 and "fed by no <valueof>" in notes[0]


def test_output_png_is_top_row_first(write_files, tmp_path):
    from PIL import Image

    from nauscat.cli import main

    fs = "#version 330\nin vec2 uv;\nout vec4 c;\nvoid main() { c = uv.y > 0.5 ? vec4(1,0,0,1) : vec4(0,0,1,1); }\n"
    xml = FLOAT_PROJECT.replace("""      <pass class="quad" name="show">
        <texture name="values" fromLibrary="F" />
      </pass>
""", "").replace('<renderTarget name="hdr" fromLibrary="F" />\n', "")
    root = write_files({"p.xml": xml, "f.mlib": FLOAT_MLIB.replace(
        '<valueof uniform="scale" type="RENDERER" component="scale" />', ""), "q.vert": QUAD_VS,
        "produce.frag": fs})
    out = tmp_path / "out.png"
    assert main(["render", str(root / "p.xml"), "-o", str(out), "--size", "20x10"]) == 0
    img = np.asarray(Image.open(out))
    assert img.shape == (10, 20, 3)  # what a window shows: opaque RGB
    assert tuple(img[0, 0]) == (255, 0, 0) and tuple(img[-1, 0]) == (0, 0, 255)
    assert not list(tmp_path.glob(".nauscat-*")), "no temporary file left behind"


def test_output_png_is_opaque_unless_alpha_is_asked_for(write_files, tmp_path):
    """A framebuffer whose alpha is 0 (a clear colour with alpha 0, a shader writing a = 0) shows its
    RGB in a window: the default PNG is that RGB, opaque; --alpha keeps the 0; a float RGBA target
    written with --target keeps its alpha (here uv.y, row 0 = 15.5/16)."""
    from PIL import Image

    from nauscat.cli import main

    fs = "#version 330\nin vec2 uv;\nout vec4 c;\nvoid main() { c = vec4(0.0, 1.0, 0.0, 0.0); }\n"
    xml = FLOAT_PROJECT.replace("""      <pass class="quad" name="show">
        <texture name="values" fromLibrary="F" />
      </pass>
""", "").replace('<renderTarget name="hdr" fromLibrary="F" />\n', "")
    root = write_files({"p.xml": xml, "f.mlib": FLOAT_MLIB.replace(
        '<valueof uniform="scale" type="RENDERER" component="scale" />', ""), "q.vert": QUAD_VS,
        "produce.frag": fs, "t.frag": PRODUCE_FS.replace("uv.x * scale", "0.5")})
    (root / "t.mlib").write_text(FLOAT_MLIB.replace('<valueof uniform="scale" type="RENDERER" component="scale" />',
                                                    "").replace("produce.frag", "t.frag"))
    (root / "t.xml").write_text(FLOAT_PROJECT.replace("f.mlib", "t.mlib"))
    plain, kept, target = tmp_path / "a.png", tmp_path / "b.png", tmp_path / "c.png"
    assert main(["render", str(root / "p.xml"), "-o", str(plain), "--size", "8x4"]) == 0
    assert main(["render", str(root / "p.xml"), "-o", str(kept), "--size", "8x4", "--alpha"]) == 0
    assert main(["render", str(root / "t.xml"), "-o", str(target), "--target", "values"]) == 0
    a, b, c = (np.asarray(Image.open(p)) for p in (plain, kept, target))
    assert a.shape == (4, 8, 3) and (a == (0, 255, 0)).all()
    assert b.shape == (4, 8, 4) and (b == (0, 255, 0, 0)).all()
    assert c.shape == (16, 32, 4) and c[0, 0, 3] == round(15.5 / 16 * 255) and c[-1, 0, 3] == round(0.5 / 16 * 255)


def test_window_without_display_is_a_gl_error(write_files, monkeypatch, capsys):
    from nauscat.cli import main

    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    project = load_sphere(write_files)
    rc = main(["render", project.path, "--window"])
    err = capsys.readouterr().err
    assert rc == 3 and "needs a display" in err and "Traceback" not in err


def test_demo_project_renders_an_atmosphere(runtime_factory):
    """The README's demo: lit limb brighter and bluer than the dark side, space black."""
    from tests.conftest import REPO

    project = nauscat.load(str(REPO / "projects" / "demo" / "earth.xml"))
    project.constants  # noqa: B018 - the RT size comes from constants
    rt = runtime_factory(project, size=(96, 96)).render()
    hdr = rt.read("radiance")
    assert hdr.dtype == np.float32 and np.isfinite(hdr).all()
    out = rt.read()
    assert out.shape == (96, 96, 4)
    corner = out[2, 2, :3]
    assert corner.max() == 0  # space
    centre_row = out[48, :, :3].astype(int)
    lit = centre_row[60:80].mean(axis=0)  # the sun is to the right (+x)
    dark = centre_row[20:30].mean(axis=0)
    assert lit.sum() > 3 * max(dark.sum(), 1)
    assert lit[2] > lit[0]  # Rayleigh scattering: the lit atmosphere is bluer than red
