"""Scripts in Python (the same API and call order as Lua, tests/test_lua.py): pre/test/post scripts on
passes and pipelines, getAttr/setAttr; and the pipeline features of Nau3D's example projects: several
viewports in one pass, triangles with adjacency, sensors/interpolators/routes."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

import nauscat
from nauscat.errors import ShaderError
from nauscat.render.scripting.scripts import ScriptError
from tests.accumulate import CONST_FS, MLIB, QUAD_VS

CORPUS = Path(__file__).resolve().parents[2] / "shared" / "nau3d-projects"

PROJECT = """
<?xml version="1.0" ?>
<project name="scripts" width=4 height=4>
  <assets>
    <attributes>
      <attribute type="RENDERER" name="step" data="FLOAT" value="0" />
      <attribute type="PASS" name="runs" data="INT" value="0" />
    </attributes>
    <materialLibs><materialLib filename="m.mlib"/></materialLibs>
  </assets>
  <pipelines>
    <pipeline name="p">
      PIPELINE_SCRIPTS
      <pass class="quad" name="accumulate">
        <COLOR_CLEAR value=false />
        PASS_SCRIPTS
        <renderTarget name="acc" fromLibrary="M" />
        <material name="add" fromLibrary="M" />
      </pass>
    </pipeline>
  </pipelines>
</project>
"""
SCRIPT = """
state = {"posts": 0}

def setup():
    setAttr("RENDERER", "CURRENT", "step", 0, 0.125)

def again():
    runs = getAttr("PASS", "CURRENT", "runs")
    setAttr("PASS", "CURRENT", "runs", 0, runs + 1)
    return runs < 3

def frames():
    return getAttr("RENDERER", "CURRENT", "FRAME_COUNT") < 2

def done():
    state["posts"] += 1

def broken():
    value = 1
    return value / 0
"""


def make(write_files, runtime_factory, pipeline_scripts="", pass_scripts="", script=SCRIPT, lenient=False):
    root = write_files({"p.xml": PROJECT.replace("PIPELINE_SCRIPTS", pipeline_scripts)
                        .replace("PASS_SCRIPTS", pass_scripts), "m.mlib": MLIB, "q.vert": QUAD_VS,
                        "const.frag": CONST_FS, "s.py": script})
    project = nauscat.load(str(root / "p.xml"), lenient=lenient)
    return project, runtime_factory(project, keep=("M::sum",), allow_scripts=True)


def test_pre_and_while_scripts_drive_a_pass(write_files, runtime_factory):
    project, rt = make(write_files, runtime_factory, pass_scripts="""
        <preScript file="s.py" script="setup" />
        <testScript file="s.py" script="again" TEST_MODE="RUN_WHILE" />""")
    rt.render(1)
    # the test said yes three times: three additive draws of the step the pre script set
    np.testing.assert_allclose(rt.read("sum"), 3 * 0.125)
    assert rt.renderer_values["step"] == 0.125


def test_pipeline_test_script_ends_the_pipeline_and_runs_post_once(write_files, runtime_factory):
    project, rt = make(write_files, runtime_factory, pipeline_scripts="""
      <preScript file="s.py" script="setup" />
      <testScript file="s.py" script="frames" />
      <postScript file="s.py" script="done" />""")
    rt.render(5)
    np.testing.assert_allclose(rt.read("sum"), 2 * 0.125)  # frames 0 and 1 only
    module = next(iter(rt._script_host.modules.values()))
    assert module.state["posts"] == 1


def test_script_errors_name_the_script_line(write_files, runtime_factory):
    project, rt = make(write_files, runtime_factory, pass_scripts='<preScript file="s.py" script="broken" />')
    with pytest.raises(ScriptError) as info:
        rt.render()
    text = str(info.value)
    line = SCRIPT.lstrip("\n").splitlines().index("    return value / 0") + 1
    assert f"s.py:{line}:" in text and "ZeroDivisionError" in text
    # a function the file lacks is found before the first frame
    with pytest.raises(ScriptError, match="has no function 'nothing'"):
        make(write_files, runtime_factory, pass_scripts='<preScript file="s.py" script="nothing" />')


def test_scripts_are_lua_or_python_files(write_files, runtime_factory):
    with pytest.raises(nauscat.LoadError, match=r"scripts are Lua \(.lua, as in Nau3D\) or Python \(.py\) files"):
        make(write_files, runtime_factory, pass_scripts='<preScript file="fft.js" script="reset" />')


def test_python_scripts_get_the_same_api_functions_as_lua(write_files, runtime_factory):
    """Every public ScriptAPI method is a global of a Python script module, as it is of Lua."""
    from nauscat.render.scripting.scripts import ScriptAPI, api_functions

    project, rt = make(write_files, runtime_factory, pass_scripts='<preScript file="s.py" script="setup" />')
    module = next(iter(rt._script_host.modules.values()))
    names = set(api_functions(ScriptAPI(rt)))
    assert {"getAttr", "setAttr"} <= names and all(callable(getattr(module, n)) for n in names)


def test_set_attr_checks_names_and_types(write_files, runtime_factory):
    bad = SCRIPT + "\ndef wrong():\n    setAttr('CAMERA', 'Nope', 'FOV', 0, 1.0)\n"
    project, rt = make(write_files, runtime_factory, pass_scripts='<preScript file="s.py" script="wrong" />',
                       script=bad)
    with pytest.raises(ScriptError, match="no camera 'Nope'"):
        rt.render()


def test_scripts_change_the_runtime_not_the_loaded_project(write_files, runtime_factory):
    """The RUN_WHILE test counts its runs in a PASS attribute: a second runtime made from the same
    loaded project must start from the project's value, not from where the first left it."""
    project, first = make(write_files, runtime_factory, pass_scripts="""
        <preScript file="s.py" script="setup" />
        <testScript file="s.py" script="again" TEST_MODE="RUN_WHILE" />""")
    first.render(1)
    second = runtime_factory(project, keep=("M::sum",), allow_scripts=True).render(1)
    np.testing.assert_array_equal(first.read("sum"), second.read("sum"))
    np.testing.assert_allclose(second.read("sum"), 3 * 0.125)
    assert project.pipeline.passes[0].values["runs"] == 0 and first.pass_values["p#accumulate"]["runs"] == 4
    assert project.user_values["RENDERER"]["step"] == 0.0 and first.renderer_values["step"] == 0.125
    with pytest.raises(TypeError):  # the loaded model is read-only: a write into it is a bug, loudly
        project.pipeline.passes[0].values["runs"] = 1


# ----------------------------------------------------------------------------- several viewports in one pass
VIEWPORTS_XML = """
<?xml version="1.0" ?>
<project name="viewports" width=32 height=32>
  <assets>
    <viewports>
      <viewport name="Full"><CLEAR_COLOR r=0 g=0 b=1 a=1 /></viewport>
      <viewport name="BL"><ORIGIN x=0 y=0 /><SIZE width=0.5 height=0.5 /><CLEAR_COLOR r=0 g=1 b=0 a=1 /></viewport>
      <viewport name="BR"><ORIGIN x=0.5 y=0 /><SIZE width=0.5 height=0.5 /><CLEAR_COLOR r=1 g=1 b=1 a=1 /></viewport>
      <viewport name="TL"><ORIGIN x=0 y=0.5 /><SIZE width=0.5 height=0.5 /><CLEAR_COLOR r=1 g=1 b=1 a=1 /></viewport>
      <viewport name="TR"><ORIGIN x=0.5 y=0.5 /><SIZE width=0.25 height=0.25 /></viewport>
      <viewport name="Corner"><ORIGIN x=0 y=0 /><SIZE width=0.125 height=0.125 /></viewport>
    </viewports>
    <materialLibs><materialLib filename="v.mlib"/></materialLibs>
  </assets>
  <pipelines>
    <pipeline name="p">
      <pass class="quad" name="background"><viewport name="Full" /><material name="none" fromLibrary="V" /></pass>
      <pass class="quad" name="four">
        <viewports><viewport name="BL" /><viewport name="BR" /><viewport name="TL" /><viewport name="TR" /></viewports>
        <material name="byIndex" fromLibrary="V" />
      </pass>
      <pass class="quad" name="after">
        <COLOR_CLEAR value=false />
        <viewport name="Corner" />
        <material name="byIndexGreen" fromLibrary="V" />
      </pass>
    </pipeline>
  </pipelines>
</project>
"""
VIEWPORTS_MLIB = """
<?xml version="1.0" ?>
<materialLib name="V">
  <states><state name="hidden"><COLOR_MASK_B4 x=false y=false z=false w=false /></state></states>
  <shaders><shader name="index" vs="q.vert" gs="index.geom" ps="index.frag" />
    <shader name="green" vs="q.vert" gs="index.geom" ps="green.frag" /></shaders>
  <materials>
    <material name="byIndex"><shader name="index" /></material>
    <material name="byIndexGreen"><shader name="green" /></material>
    <material name="none"><state name="hidden" /><shader name="index" /></material>
  </materials>
</materialLib>
"""
INDEX_GS = """
#version 410
layout(triangles) in;
layout(triangle_strip, max_vertices = 12) out;
flat out int index;
void main() {
    for (int i = 0; i < 4; ++i) {
        for (int k = 0; k < 3; ++k) {
            gl_ViewportIndex = i;
            index = i;
            gl_Position = gl_in[k].gl_Position;
            EmitVertex();
        }
        EndPrimitive();
    }
}
"""
INDEX_FS = ("#version 410\nflat in int index;\nout vec4 c;\n"
            "void main() { c = vec4(float(index + 1) / 4.0, 0.0, 0.0, 1.0); }\n")
GREEN_FS = INDEX_FS.replace("vec4(float(index + 1) / 4.0, 0.0,", "vec4(0.0, float(index + 1) / 4.0,")


def test_several_viewports_draw_into_their_rectangles(write_files, runtime_factory):
    """A geometry shader sends the full-screen quad to viewports 0..3 (gl_ViewportIndex), each in the
    colour of its index: every viewport's rectangle holds its colour, the pass clears only those
    rectangles (with the first viewport's colour, as Nau3D's screenshot of the corpus project shows),
    and the next pass draws with one viewport again. All quads are at one depth: with LESS, the
    first draw into a pixel after its clear wins."""
    root = write_files({"p.xml": VIEWPORTS_XML, "v.mlib": VIEWPORTS_MLIB, "q.vert": QUAD_VS, "index.geom": INDEX_GS,
                        "index.frag": INDEX_FS, "green.frag": GREEN_FS})
    rt = runtime_factory(nauscat.load(str(root / "p.xml"))).render(1)
    img = rt.read()[::-1, :, :3].astype(int)  # bottom row first: GL's origin
    red = {i: round(255 * (i + 1) / 4) for i in range(4)}
    assert (img[4:16, :16] == (red[0], 0, 0)).all()  # BL: viewport 0 (its corner 0..4 redrawn by 'after')
    assert (img[:16, 16:] == (red[1], 0, 0)).all()  # BR: 1
    assert (img[16:, :16] == (red[2], 0, 0)).all()  # TL: 2
    assert (img[16:24, 16:24] == (red[3], 0, 0)).all()  # TR is a quarter of the quadrant: 3
    # outside every viewport the pass neither cleared nor drew: the background pass's blue stays
    assert (img[24:, 16:] == (0, 0, 255)).all() and (img[16:24, 24:] == (0, 0, 255)).all()
    # 'after' (green by index) has one viewport: every index lands in it — the first wins the depth
    # test — and nothing elsewhere, as it would if viewports 1..3 had been left from 'four'
    assert (img[:4, :4] == (0, red[0], 0)).all() and (img[:4, 4:16] == (red[0], 0, 0)).all()


# ----------------------------------------------------------------------------- triangles with adjacency
def test_adjacency_indices_of_a_cube():
    """The BOX (24 vertices: each face its own four, so neighbours are found by position): every
    triangle has three neighbours, none missing; across the face's diagonal the neighbour's vertex is
    coplanar (the other half of the square), across the two outer edges it lies on the adjacent face,
    one side length (2) behind the triangle's plane; and neighbourhood is mutual."""
    from nauscat.geometry import box
    from nauscat.geometry.adjacency import adjacency_indices, with_adjacency

    cube = box()
    pos = cube.attributes["position"][:, :3].astype(float)
    adj = adjacency_indices(cube.attributes["position"], cube.indices).reshape(-1, 6)
    tri = cube.indices.reshape(-1, 3)
    assert adj.shape == (12, 6) and (adj[:, 0::2] == tri).all()
    key = lambda *vs: frozenset(tuple(pos[v]) for v in vs)  # noqa: E731 - an edge by its corner positions
    for t, row in zip(tri, adj):
        a, b, c = pos[t]
        normal = np.cross(b - a, c - a)
        normal /= np.linalg.norm(normal)
        heights = sorted(round(float((pos[v] - a) @ normal), 6) for v in row[1::2])
        assert heights == [-2.0, -2.0, 0.0]
        for k in range(3):
            edge, opposite = key(t[k], t[(k + 1) % 3]), row[2 * k + 1]
            assert tuple(pos[opposite]) not in {tuple(p) for p in pos[t]}
            # the triangle holding that edge and that opposite vertex sees this one across the same edge
            other = next(i for i, u in enumerate(tri) if key(*u) >= edge | key(opposite))
            back = [adj[other][2 * j + 1] for j in range(3)
                    if key(tri[other][j], tri[other][(j + 1) % 3]) == edge]
            assert back and tuple(pos[back[0]]) == tuple(pos[t[(k + 2) % 3]])
    # an open mesh: a border edge has no neighbour and gets its own first vertex (Nau3D's convention)
    square = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], float)
    quad = adjacency_indices(square, np.array([0, 1, 2, 0, 2, 3])).reshape(-1, 6)
    assert quad.tolist() == [[0, 0, 1, 1, 2, 3], [0, 1, 2, 2, 3, 3]]
    assert with_adjacency(cube).primitive == "TRIANGLES_ADJACENCY"


ADJACENCY_XML = """
<?xml version="1.0" ?>
<project name="adj" width=64 height=64>
  <assets>
    <scenes><scene name="S" PARAM>
      <geometry name="ball" type="SPHERE" SLICES=48 STACKS=24 material="m" />
    </scene></scenes>
    <viewports><viewport name="V"><CLEAR_COLOR r=0 g=0 b=0 /></viewport></viewports>
    <cameras><camera name="C"><viewport name="V" /><projection TYPE="PERSPECTIVE" FOV=60 NEAR=0.1 FAR=100 />
      <POSITION x=0 y=0 z=3 /><VIEW x=0 y=0 z=-1 /><UP x=0 y=1 z=0 /></camera></cameras>
    <materialLibs><materialLib filename="CORPUS/geometry with adjacency/geomAdj.mlib"/></materialLibs>
  </assets>
  <pipelines><pipeline name="p"><pass class="default" name="pass1">
    <scenes><scene name="S" /></scenes><camera name="C" />
    <materialMaps><map fromMaterial="*" toLibrary="Geometry With Adjacency" toMaterial="showContours" /></materialMaps>
  </pass></pipeline></pipelines>
</project>
"""


@pytest.mark.corpus
def test_the_corpus_contour_shader_draws_a_spheres_silhouette(write_files, runtime_factory):
    """Nau3D's `geometry with adjacency` material (its own lineAdj.geom, read in place; the project
    itself draws sponza.nbo, which the corpus lacks) on a sphere with USE_ADJACENCY: a red line where
    front faces meet back faces. From 3 radii away, the silhouette is the circle seen at asin(1/3)
    off axis: tan(asin(1/3)) / tan(30°) = 0.6124 of the half-image, 19.6 px at 64²; the 48-gon sits
    within cos(pi/48) of it, and a line is one pixel wide."""
    xml = ADJACENCY_XML.replace("CORPUS", str(CORPUS))
    root = write_files({"p.xml": xml.replace("PARAM", 'param="USE_ADJACENCY"')})
    project = nauscat.load(str(root / "p.xml"), allow_outside=[str(CORPUS)])
    img = runtime_factory(project).render(1).read()
    ys, xs = np.nonzero(img[..., 0] > 128)
    radius = np.hypot(xs + 0.5 - 32, ys + 0.5 - 32)
    expected = 32 * math.tan(math.asin(1 / 3)) / math.tan(math.radians(30))
    assert len(xs) > 2 * math.pi * expected * 0.8  # a closed ring, not a few specks
    assert abs(np.median(radius) - expected) < 1.0 and radius.max() < expected + 1.5
    # all but a few pixels on the circle: the sphere's pole triangles are degenerate, and the shader
    # draws their edges, as it would in Nau3D
    near = (radius > expected * math.cos(math.pi / 48) - 1.5) & (radius < expected + 1.5)
    assert near.mean() > 0.95
    # without the param the mesh has no adjacency: the shader cannot take it, and says why
    root = write_files({"p.xml": xml.replace("PARAM", "")})
    project = nauscat.load(str(root / "p.xml"), allow_outside=[str(CORPUS)])
    with pytest.raises(ShaderError, match=r"takes triangles_adjacency.*USE_ADJACENCY"):
        runtime_factory(project).render(1)


# ----------------------------------------------------------------------------- sensors, interpolators, routes
ANIMATION_XML = """
<?xml version="1.0" ?>
<project name="anim" width=32 height=32>
  <assets>
    <scenes>
      <scene name="Mover">
        <geometry name="b" type="BOX" material="__Emission White"><SCALE x=0.25 y=0.25 z=0.25 /></geometry>
      </scene>
    </scenes>
    <viewports><viewport name="V"><CLEAR_COLOR r=0 g=0 b=0 a=1 /></viewport></viewports>
    <cameras><camera name="C"><viewport name="V" />
      <projection TYPE="ORTHO" LEFT=-2 RIGHT=2 BOTTOM=-2 TOP=2 NEAR=0.1 FAR=10 />
      <POSITION x=0 y=0 z=5 /><LOOK_AT_POINT x=0 y=0 z=0 /></camera></cameras>
    <sensors><sensor name="clock" class="TimeSensor"><enabled value=1 /><loop value=LOOP /><secondsToStart value=1 />
      <cycleInterval value=4 /></sensor></sensors>
    <interpolators><interpolator name="path" class="PositionInterpolator"><keyFrames>
      <keyFrame key=0 x=-1 /><keyFrame key=0.5 x=1 y=1 /><keyFrame key=1 x=1 y=-1 />
    </keyFrames></interpolator></interpolators>
    <routes>
      <route name="r1" sender="clock" receiver="path" eventOut="TIMESENSOR_FRACTION_CHANGED"
             eventIn="SET_INTERPOLATOR_FRACTION" />
      <route name="r2" sender="path" receiver="Mover" eventOut="INTERPOLATOR_POSITION" eventIn="SET_POSITION" />
    </routes>
  </assets>
  <pipelines><pipeline name="p"><pass class="default" name="draw"><scenes><scene name="Mover" /></scenes>
    <camera name="C" /></pass></pipeline></pipelines>
</project>
"""


def test_a_time_sensor_moves_a_scene_through_an_interpolator(write_files, runtime_factory):
    """One second per frame: until secondsToStart (frames 0, 1) the box stays at the origin; then the
    fraction (t - 1) / 4 runs along the keys, (-1, 0) -> (1, 1) -> (1, -1): at t = 2, 3, 4, 5 the
    fractions 0.25, 0.5, 0.75, 1; at t = 6, past the cycle, a looping sensor has started again
    (fraction 0.25), one that does not loop sends nothing and the box keeps its last position.
    The box's centre in pixels: (p + 2) / 4 · 32 (ortho ±2), to half a pixel."""
    start = [(0, 0), (0, 0), (0, 0.5), (1, 1), (1, 0), (1, -1)]
    for loop, expected in (("1", start + [(0, 0.5)]), ("0", start + [(1, -1)])):
        root = write_files({"p.xml": ANIMATION_XML.replace("LOOP", loop)})
        rt = runtime_factory(nauscat.load(str(root / "p.xml")))
        rt.frame_time = 1.0
        for frame, (x, y) in enumerate(expected):
            rt.render(1)
            ys, xs = np.nonzero(rt.read()[::-1, :, 0] > 128)
            assert abs(xs.mean() + 0.5 - (x + 2) * 8) <= 0.5 and abs(ys.mean() + 0.5 - (y + 2) * 8) <= 0.5, frame
        assert rt.project.scenes["Mover"].values["TRANSLATE"] == (0.0, 0.0, 0.0, 0.0)  # the model is untouched


@pytest.mark.parametrize("edit, message", [
    (('class="TimeSensor"', 'class="VisibilitySensor"'), "class 'VisibilitySensor' is not supported"),
    (('eventIn="SET_POSITION"', 'eventIn="ANIMATE"'), "INTERPOLATOR_POSITION -> ANIMATE is not supported"),
    (('receiver="Mover"', 'receiver="Nowhere"'), "receiver 'Nowhere' is no scene"),
])  # a misspelled field and a cycle of 0, which Nau3D accepts, are warnings (tests/test_events.py)
def test_animation_nauscat_does_not_run_is_refused_located(write_files, edit, message):
    root = write_files({"p.xml": ANIMATION_XML.replace("LOOP", "1").replace(*edit)})
    with pytest.raises(nauscat.LoadError) as info:
        nauscat.load(str(root / "p.xml"))
    d = next(d for d in info.value.diagnostics if message in d.message)
    assert d.severity == "error" and d.location.path.endswith("p.xml") and d.location.line_col[0] > 1


# ----------------------------------------------------------------------------- Nau3D's own projects
MODELS = CORPUS.parent / "models"
needs_corpus = pytest.mark.corpus  # skipped, with the reason, without ../shared (conftest)


def corpus_copy(tmp_path: Path, folder: str, edits: dict[str, list[tuple[str, str]]] | None = None) -> Path:
    """A project folder copied beside a `models` folder, as in Nau3D's tree, with `edits` applied;
    al.mtl without its map_Kd lines (the textures it names are missing from Nau3D's repository)."""
    import shutil

    dst = tmp_path / "projects" / folder
    shutil.copytree(CORPUS / folder, dst)
    (tmp_path / "models").mkdir()
    for f in MODELS.iterdir():
        if f.is_file():
            text = f.read_bytes()
            if f.name == "al.mtl":
                text = b"\n".join(line for line in text.splitlines() if not line.startswith(b"map_Kd"))
            (tmp_path / "models" / f.name).write_bytes(text)
    for name, changes in (edits or {}).items():
        text = (dst / name).read_text()
        for old, new in changes:
            assert old in text, (name, old)
            text = text.replace(old, new)
        (dst / name).write_text(text)
    return dst


@needs_corpus
def test_corpus_geometry_shader_multiple_viewports(tmp_path, runtime_factory, gl_ctx):
    """`geometry shader multiple viewports`: one pass, four viewports, its geometry shader sends
    each triangle to all four with gl_ViewportIndex and each camera's PV matrix. Its shaders say
    `#version 460`, which Mesa's GL 4.5 refuses (said, located); with 450 (they use nothing of 4.60)
    each quadrant shows al from its camera on the first viewport's white, none spilling over."""
    path = CORPUS / "geometry shader multiple viewports" / "geomviewports.xml"
    if "4.6" not in gl_ctx.info["GL_VERSION"][:3]:
        project = nauscat.load(str(path), allow_outside=[str(MODELS)])
        with pytest.raises(ShaderError, match="GLSL 4.60 is not supported"):
            runtime_factory(project, size=(32, 32)).prepare()
    down = [("#version 460", "#version 450")]
    dst = corpus_copy(tmp_path, "geometry shader multiple viewports", {
        f"shaders/{n}": down for n in ("dirlightdiffambpix.vert", "dirlightdiffambpix.frag", "geomViewports.geom")})
    project = nauscat.load(str(dst / "geomviewports.xml"), allow_outside=[str(tmp_path / "models")])
    img = runtime_factory(project, size=(128, 128)).render(1).read()[..., :3]
    drawn = (img != 255).any(axis=-1)
    quadrants = {"TopLeft": drawn[:64, :64], "TopRight": drawn[:64, 64:], "BottomLeft": drawn[64:, :64],
                 "BottomRight": drawn[64:, 64:]}
    for name, q in quadrants.items():
        assert q.sum() > 150, name  # al is there ...
        assert not q[0].any() and not q[-1].any() and not q[:, 0].any() and not q[:, -1].any(), name  # ... inside
    masks = list(quadrants.values())
    assert all((a != b).sum() > 100 for i, a in enumerate(masks) for b in masks[i + 1:])  # four different views


@needs_corpus
def test_corpus_geometry_with_adjacency_is_refused_for_its_missing_model():
    """Its model is Nau3D's binary sponza.nbo, which nauscat reads (test_nbo.py) but which Nau3D's
    repository lacks; its shader draws contours in tests/test_scripts.py::test_the_corpus_contour_shader_..."""
    with pytest.raises(nauscat.LoadError, match=r"model file not found: '.*sponza\.nbo'"):
        nauscat.load(str(CORPUS / "geometry with adjacency" / "geomAdj.xml"), allow_outside=[str(MODELS)])


@needs_corpus
def test_corpus_interpolator_moves_the_sphere_and_turns_the_box(tmp_path, runtime_factory):
    """`testInterpolator`: a 10 s looping TimeSensor drives spherePos (y 0 -> 2 -> 0) into the
    Sphere scene's position and Rotation (0 -> 360° about x) into the Box's. Its texture crate.jpg
    is missing from the corpus (it is made here). At t = 0, 2.5, 5 s (fractions 0, 0.25, 0.5: no event
    yet, then y = 1 and 2, 90° and 180°) the sphere's centre rises y / (10 tan 30°) of the half
    image: 11.1 and 22.2 px at 128²; the box stays centred, its outline turned at 90° and (its
    rotated cube being symmetric) back at 180°."""
    from PIL import Image

    dst = corpus_copy(tmp_path, "testInterpolator")
    (tmp_path / "models" / "Texturas").mkdir()
    Image.fromarray(np.full((8, 8, 3), (150, 100, 50), np.uint8)).save(tmp_path / "models" / "Texturas" / "crate.jpg")
    project = nauscat.load(str(dst / "testInterpolator.xml"), allow_outside=[str(tmp_path / "models")])
    rt = runtime_factory(project, size=(128, 128))
    rt.frame_time = 2.5
    shots = [(rt.render(1).read()[::-1, :, :3] != 255).any(axis=-1) for _ in range(3)]  # bottom row first
    sphere = [np.nonzero(s[:, :56])[0].mean() for s in shots]  # its rows: the left of the image is the sphere's
    rise = 64 / (10 * math.tan(math.radians(30)))
    assert abs(sphere[1] - sphere[0] - rise) < 1.0 and abs(sphere[2] - sphere[0] - 2 * rise) < 1.0
    box = [s[:, 88:] for s in shots]  # the box (and a piece of the x axis, the same in every frame)
    centres = [np.argwhere(b).mean(axis=0) for b in box]
    assert all(np.abs(c - centres[0]).max() < 1.0 for c in centres)
    assert (box[0] != box[1]).sum() > 50 and (box[0] != box[2]).sum() < 0.1 * box[0].sum()
