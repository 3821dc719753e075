"""The last in-scope gaps of Nau3D's corpus (issue 14): link errors between stages located in both
files, the confined `io` of consented Lua scripts (the corpus logs with io.open), geometry from
buffers in scenes, arrays of textures and of image textures, and the stand-ins bench/corpus.py uses
for files missing from Nau3D's own repository. Real renders on llvmpipe, small images."""
from __future__ import annotations

import os
import shutil
from pathlib import Path

import numpy as np
import pytest

import nauscat
from nauscat.errors import ShaderError
from nauscat.render.scripting.scripts import ScriptError

CORPUS = Path(os.environ.get("NAUSCAT_CORPUS", Path(__file__).resolve().parents[2] / "shared" / "nau3d-projects"))
MODELS = CORPUS.parent / "models"
needs_corpus = pytest.mark.corpus  # skipped, with the reason, without ../shared (conftest)


# ----------------------------------------------------------------------------- 1, 6: link errors located
@needs_corpus
def test_matrices_link_error_names_both_declarations_of_light_dir(runtime_factory):
    """matrices.xml: imageSpace.vert declares `uniform vec3 lightDir` (line 8) and imageSpace.frag
    `uniform vec4 lightDir` (line 5, never used there). GLSL requires one type per uniform name across
    a program's stages; Mesa checks every declaration. The error is the project's, located in both."""
    project = nauscat.load(str(CORPUS / "matrices" / "matrices.xml"), allow_outside=[str(MODELS)])
    with pytest.raises(ShaderError) as info:
        runtime_factory(project, size=(48, 16)).render(1)
    diags = info.value.diagnostics
    errors = [d for d in diags if d.severity == "error"]
    assert len(errors) == 1  # no stray "Program" line from the driver's log
    err, note = errors[0], next(d for d in diags if d.severity == "note")
    folder = CORPUS / "matrices" / "shaders"
    assert (err.location.path, err.location.line_col) == (str(folder / "imageSpace.vert"), (8, 14))
    assert (note.location.path, note.location.line_col) == (str(folder / "imageSpace.frag"), (5, 14))
    assert "`uniform vec3 lightDir` in the vertex shader" in err.message
    assert "`uniform vec4 lightDir` in the fragment shader" in err.message and "imageSpace.frag:5:14" in err.message
    assert "the fragment shader never uses it" in err.message  # why Nau3D's driver linked it
    assert err.context_line.strip() == "uniform vec3 lightDir;" and note.context_line.strip() == "uniform vec4 lightDir;"


def stand_in_copy(tmp_path: Path, folder: str) -> Path:
    """A corpus project copied beside a models folder in which Nau3D's other bench
    (models/bench.obj) stands in for models/ntg-bench/bench.obj, missing from Nau3D's repository."""
    dst = tmp_path / "projects" / folder
    shutil.copytree(CORPUS / folder, dst)
    bench = tmp_path / "models" / "ntg-bench"
    bench.mkdir(parents=True)
    for name in ("bench.obj", "bench.mtl"):
        shutil.copy(MODELS / name, bench / name)
    return dst


@needs_corpus
def test_texture_arrays_link_error_names_the_geometry_and_fragment_declarations(tmp_path, runtime_factory):
    """texture arrays: fillArrays.geom:9 `uniform vec3 lightDirection`, dirlightdiffambpix.frag:3
    `uniform vec4 lightDirection, lightColor` (a list: the name is the first of two)."""
    dst = stand_in_copy(tmp_path, "texture arrays")
    project = nauscat.load(str(dst / "texture arrays.xml"), allow_outside=[str(tmp_path / "models")])
    with pytest.raises(ShaderError) as info:
        runtime_factory(project, size=(32, 32)).render(1)
    err, note = info.value.diagnostics[0], info.value.diagnostics[1]
    assert (err.severity, note.severity) == ("error", "note")
    assert (Path(err.location.path).name, err.location.line_col) == ("fillArrays.geom", (9, 14))
    assert (Path(note.location.path).name, note.location.line_col) == ("dirlightdiffambpix.frag", (3, 14))
    assert "`uniform vec3 lightDirection` in the geometry shader" in err.message
    assert "`uniform vec4 lightDirection` in the fragment shader" in err.message


def test_link_error_locates_varyings_through_includes_and_comments(write_files, runtime_factory):
    """An output of the vertex shader read with another type by the fragment shader: both located,
    the fragment's declaration in the file it #includes (after a comment that names it too)."""
    root = write_files({
        "p.xml": """
            <?xml version="1.0" ?>
            <project name="v" width=4 height=4>
              <assets><materialLibs><materialLib filename="m.mlib"/></materialLibs></assets>
              <pipelines><pipeline name="p"><pass class="quad" name="q"><material name="m" fromLibrary="M" />
              </pass></pipeline></pipelines>
            </project>""",
        "m.mlib": """
            <?xml version="1.0" ?>
            <materialLib name="M"><shaders><shader name="s" vs="a.vert" ps="a.frag" /></shaders>
              <materials><material name="m"><shader name="s" /></material></materials></materialLib>""",
        "a.vert": "#version 330\nin vec4 position;\nout vec3 tint;\n"
                  "void main() { tint = vec3(1.0); gl_Position = position; }\n",
        "a.frag": '#version 330\n#include "decl.glsl"\nout vec4 c;\nvoid main() { c = tint; }\n',
        "decl.glsl": "// tint comes from the vertex shader\n/* in vec3 tint; */ in vec4 tint;\n",
    })
    project = nauscat.load(str(root / "p.xml"))
    with pytest.raises(ShaderError) as info:
        runtime_factory(project, size=(4, 4)).render(1)
    err, note = info.value.diagnostics[:2]
    assert (Path(err.location.path).name, err.location.line_col) == ("a.vert", (3, 10))
    assert (Path(note.location.path).name, note.location.line_col) == ("decl.glsl", (2, 29))  # after the 19-character comment and "in vec4 "
    assert "`out vec3 tint` in the vertex shader" in err.message and "`in vec4 tint` in the fragment" in err.message


# ----------------------------------------------------------------------------- 2: io for consented Lua
IO_PROJECT = """
<?xml version="1.0" ?>
<project name="io" width=4 height=4>
  <assets>
    <attributes>
      <attribute type="RENDERER" name="a" data="FLOAT" value="0" />
      <attribute type="RENDERER" name="b" data="FLOAT" value="0" />
    </attributes>
    <materialLibs><materialLib filename="m.mlib"/></materialLibs>
  </assets>
  <pipelines><pipeline name="p">
    <pass class="quad" name="q"><preScript file="s.lua" script="run" /><material name="m" fromLibrary="M" /></pass>
  </pipeline></pipelines>
</project>
"""
IO_MLIB = """
<?xml version="1.0" ?>
<materialLib name="M"><shaders><shader name="s" vs="q.vert" ps="q.frag" /></shaders>
  <materials><material name="m"><shader name="s" /></material></materials></materialLib>
"""
Q_VERT = "#version 330\nin vec4 position;\nvoid main() { gl_Position = position; }\n"
Q_FRAG = "#version 330\nout vec4 c;\nvoid main() { c = vec4(1.0); }\n"


def io_runtime(write_files, runtime_factory, lua: str, save: Path | None = None, extra=None):
    root = write_files({"proj/p.xml": IO_PROJECT, "proj/m.mlib": IO_MLIB, "proj/q.vert": Q_VERT,
                        "proj/q.frag": Q_FRAG, "proj/s.lua": lua, **(extra or {})})
    rt = runtime_factory(nauscat.load(str(root / "proj" / "p.xml")), size=(4, 4), allow_scripts=True)
    if save is not None:
        rt.save_folder = str(save)
    return root, rt


def test_io_reads_project_files_as_lua_does(write_files, runtime_factory):
    """Lines, numbers, the rest, io.lines; a missing file is nil plus a message, as Lua's io.open."""
    lua = """
run = function()
  local f = io.open("data/v.txt")
  local first, n, m = f:read("l", "n", "n")
  local rest = f:read("a")
  f:close()
  local count = 0
  for line in io.lines("data/v.txt") do count = count + 1 end
  local missing, message = io.open("nope.txt", "r")
  local ok = first == "header" and rest == "\\ntail\\n" and missing == nil and message:find("nope.txt") ~= nil
             and io.type(f) == "closed file"
  setAttr("RENDERER", "CURRENT", "a", 0, {ok and (n + m) or -1})
  setAttr("RENDERER", "CURRENT", "b", 0, {count})
end
"""
    _, rt = io_runtime(write_files, runtime_factory, lua, extra={"proj/data/v.txt": "header\n2.5 -1e1\ntail\n"})
    rt.render(1)
    assert rt.renderer_values["a"] == 2.5 - 10.0 and rt.renderer_values["b"] == 3.0


def test_io_writes_and_appends_only_in_the_save_folder(write_files, runtime_factory, tmp_path):
    lua = """
run = function()
  local f = io.open("log.txt", "w")
  f:write("one ", 2, " ", 0.5, "\\n"):write("x\\n")
  f:close()
  f = io.open("log.txt", "a")
  f:write("three\\n")
  f:close()
end
"""
    save = tmp_path / "saved"
    save.mkdir()
    root, rt = io_runtime(write_files, runtime_factory, lua, save)
    rt.render(2)  # twice: "w" truncates, so the file holds one run's lines
    assert (save / "log.txt").read_text() == "one 2 0.5\nx\nthree\n"  # integers as %d, floats as %.14g
    assert not (root / "proj" / "log.txt").exists()  # the project's folder is not written
    assert rt._script_host.lua.files_io.written == 2 * len("one 2 0.5\nx\nthree\n")


@pytest.mark.parametrize("body, message", [
    ('io.open("../escape.txt", "w")', "leads outside the save folder"),
    ('io.open("/tmp/escape-nauscat.txt", "a")', "leads outside the save folder"),
    ('io.open("../../x.txt")', "leads outside the project's folder"),
    ('io.open("/etc/hostname")', "leads outside the project's folder"),
    ('io.popen("touch MARKER")', "io.popen runs programs"),
    ('io.write("x")', "io.write is standard output"),
    ('io.open("log.txt", "r+")', "mode 'r+'"),
    ('os.remove("s.lua")', "os is not available to scripts"),
])
def test_io_refuses_what_leaves_its_folders_located(write_files, runtime_factory, tmp_path, body, message):
    lua = f"\nrun = function()\n  {body}\nend\n"
    save = tmp_path / "saved"
    save.mkdir()
    _, rt = io_runtime(write_files, runtime_factory, lua, save)
    with pytest.raises(ScriptError) as info:
        rt.render(1)
    d = info.value.diagnostics[0]
    assert Path(d.location.path).name == "s.lua" and d.location.line_col[0] == 2  # (write_files strips the first newline)
    assert message in d.message
    assert not (tmp_path / "escape.txt").exists() and not Path("/tmp/escape-nauscat.txt").exists()
    assert list(save.iterdir()) == []


def test_io_refuses_links_and_fifos_in_the_save_folder(write_files, runtime_factory, tmp_path):
    """A link in the save folder pointing outside it, and a FIFO (which would block a plain open)."""
    save = tmp_path / "saved"
    save.mkdir()
    outside = tmp_path / "outside.txt"
    outside.write_text("keep")
    os.symlink(outside, save / "link.txt")
    os.mkfifo(save / "pipe")
    for name, message in (("link.txt", "leads outside the save folder"), ("pipe", "not a regular file")):
        lua = f'\nrun = function()\n  io.open("{name}", "w")\nend\n'
        _, rt = io_runtime(write_files, runtime_factory, lua, save)
        with pytest.raises(ScriptError, match=message):
            rt.render(1)
    assert outside.read_text() == "keep"


def test_io_writes_are_bounded_per_run(write_files, runtime_factory, tmp_path, monkeypatch):
    from nauscat.render.scripting import luaio

    monkeypatch.setattr(luaio, "MAX_WRITE_BYTES", 1000)
    lua = '\nrun = function()\n  local f = io.open("big.txt", "w")\n  for i = 1, 100 do f:write(string.rep("x", 30)) end\nend\n'
    save = tmp_path / "saved"
    save.mkdir()
    _, rt = io_runtime(write_files, runtime_factory, lua, save)
    with pytest.raises(ScriptError, match="wrote more than") as info:
        rt.render(1)
    assert info.value.diagnostics[0].location.line_col[0] == 3  # the write's line
    assert (save / "big.txt").stat().st_size == 990  # 33 whole writes of 30 bytes fit in 1000


def test_io_writes_bytes_that_are_not_utf8(write_files, runtime_factory, tmp_path):
    lua = '\nrun = function()\n  local f = io.open("b.bin", "w")\n  f:write("\\255\\0\\128A")\n  f:close()\nend\n'
    save = tmp_path / "saved"
    save.mkdir()
    _, rt = io_runtime(write_files, runtime_factory, lua, save)
    rt.render(1)
    assert (save / "b.bin").read_bytes() == b"\xff\x00\x80A"


@needs_corpus
def test_corpus_script_flow_test_writes_its_log_in_nau3d_order(tmp_path, runtime_factory):
    """`script flow test` in place (lenient: its passes have no <scenes>, which Nau3D's own loader
    refuses too), its log `flow` written by io.open into the save folder. The order of §4.9: a
    pipeline's preScript on its first frame, each pass's preScript before it every frame, the
    pipeline's postScript when it ends (frameCount 5, or its testScript saying false: testVarPip2
    3 -> 0, testVarPip3 2 -> 0). 23 lines in the file plus the file's top-level print: 24."""
    project = nauscat.load(str(CORPUS / "script flow test" / "script test.xml"), lenient=True,
                           allow_outside=[str(MODELS)])
    rt = runtime_factory(project, size=(32, 16), allow_scripts=True)
    rt.save_folder = str(tmp_path)
    rt.render(12)
    log = (tmp_path / "flow").read_text().splitlines()
    expected = (["Enter pipeline I"] + ["Enter Pass I", "Enter Pass II"] * 5 + ["End pipeline I"]
                + ["Test pipeline II succeeded", "Enter Pass I", "Done with Pass I"] * 2
                + ["Test pipeline II failed", "End pipeline II", "Test pipeline III succeeded",
                   "Test pipeline III failed", "End pipeline III"])
    printed = [d.message for d in rt.diagnostics if d.severity == "note"]
    assert log == expected and printed == ["script output: teste"] and len(log) + len(printed) == 24
    assert rt.finished


@needs_corpus
def test_corpus_pipeline_mode_logs_its_timer_in_place(tmp_path, runtime_factory):
    """`test pipeline mode` in place, without --lenient: Pip I (frameCount 1000) logs its start at
    TIMER 0, ends after its 1000th frame (postScript: TIMER = 999 frames x 10 ms), then Pip II starts
    on frame 1000 (10 s). 8x8 pixels: 1001 frames of al.obj."""
    project = nauscat.load(str(CORPUS / "test pipeline mode" / "simple.xml"), allow_outside=[str(MODELS)])
    rt = runtime_factory(project, size=(8, 8), allow_scripts=True)
    rt.save_folder = str(tmp_path)
    rt.frame_time = 0.01
    rt.render(1001)
    assert (tmp_path / "test").read_text().splitlines() == [
        "Start time for Pip I: 0.000000", "End time: 9.990000", "Start time for Pip II: 10.000000"]
    assert not rt.finished  # Pip II has 99999 frames to go


# ----------------------------------------------------------------------------- 3: geometry from buffers
BUF_VS = "#version 430\nin vec4 position;\nin vec4 custom0;\nout vec4 tint;\n" \
         "void main() { tint = custom0; gl_Position = position; gl_PointSize = 1.0; }\n"
BUF_FS = "#version 430\nin vec4 tint;\nout vec4 c;\nvoid main() { c = tint; }\n"
# the left half of NDC as four corners, written by a compute pass (so the drawing pass reads what
# the GPU made, and the plan keeps the compute pass alive for it)
CORNERS_CS = """#version 430
layout(local_size_x = 4) in;
layout(std430, binding = 0) buffer P { vec4 p[]; };
void main() { uint i = gl_LocalInvocationID.x; p[i] = vec4((i & 1u) == 0u ? -1.0 : 0.0, i < 2u ? -1.0 : 1.0, 0.0, 1.0); }
"""


def buffers_project(write_files, scene: str, lib_buffers: str, files: dict[str, str] | None = None,
                    compute: bool = True) -> Path:
    fill = '<pass class="compute" name="fill"><material name="corners" fromLibrary="B" dimX="1"/></pass>' \
        if compute else ""
    return write_files({
        "p.xml": f"""
            <?xml version="1.0" ?>
            <project name="b" width=8 height=4>
              <assets>
                <scenes><scene name="S">{scene}</scene></scenes>
                <cameras><camera name="c" /></cameras>
                <materialLibs><materialLib filename="b.mlib"/></materialLibs>
              </assets>
              <pipelines><pipeline name="p">{fill}
                <pass class="default" name="draw"><scenes><scene name="S" /></scenes><camera name="c" />
                  <materialMaps><map fromMaterial="*" toLibrary="B" toMaterial="flat" /></materialMaps>
                </pass>
              </pipeline></pipelines>
            </project>""",
        "b.mlib": f"""
            <?xml version="1.0" ?>
            <materialLib name="B">
              <buffers>{lib_buffers}</buffers>
              <shaders><shader name="flat" vs="b.vert" ps="b.frag" /><shader name="corners" cs="c.comp" /></shaders>
              <materials>
                <material name="flat"><shader name="flat" /></material>
                <material name="corners"><shader name="corners" />
                  <buffers><buffer name="pos"><TYPE value="SHADER_STORAGE" /><BINDING_POINT value="0" /></buffer></buffers>
                </material>
              </materials>
            </materialLib>""",
        "b.vert": BUF_VS, "b.frag": BUF_FS, "c.comp": CORNERS_CS, **(files or {})}) / "p.xml"


TINT = '<buffer name="tint"><SIZE value="64" /><structure><field value="VEC4" /></structure><file name="tint.txt" /></buffer>'
TINTS = {"tint.txt": "1 0.5 0.25 1\n" * 4}


def test_scene_buffers_draw_indexed_triangles_from_library_buffers(write_files, runtime_factory):
    """Positions from a buffer a compute pass fills (4 vec4 corners of the left half), a colour
    attribute (custom0) from a buffer's text file, 6 uint32 indices from another: two triangles
    cover exactly the left 4 columns of the 8x4 output, in the buffer's colour (0.5 -> 128 of 255,
    0.25 -> 64: 127.5 and 63.75 rounded), the right half keeps the clear colour."""
    scene = ('<buffers name="quad" primitive="TRIANGLES" material="m">'
             '<position name="pos" fromLibrary="B" /><custom0 name="B::tint" /><index name="idx" fromLibrary="B" />'
             '</buffers>')
    lib = ('<buffer name="pos"><SIZE value="64" /></buffer>' + TINT +
           '<buffer name="idx"><SIZE value="24" /><structure><field value="UINT" /></structure>'
           '<file name="idx.txt" /></buffer>')
    path = buffers_project(write_files, scene, lib, {**TINTS, "idx.txt": "0 1 2 2 1 3\n"})
    project = nauscat.load(str(path))
    b = project.scenes["S"].buffers[0]
    assert (b.primitive, b.attributes, b.index) == ("TRIANGLES", {"position": "B::pos", "custom0": "B::tint"}, "B::idx")
    rt = runtime_factory(project, size=(8, 4))
    assert [pp.pass_.name for pp in rt.plan.live] == ["fill", "draw"]  # the compute pass feeds the drawing one
    img = rt.render(1).read()
    np.testing.assert_array_equal(img[:, :4], np.broadcast_to([255, 128, 64, 255], (4, 4, 4)))
    assert not img[:, 4:, :3].any()
    assert not [d for d in rt.diagnostics if d.severity == "warning"]


def test_scene_buffers_draw_points_without_indices(write_files, runtime_factory):
    """POINTS from a position buffer given in a text file: three pixel centres of the 8x4 output lit,
    nothing else (the vertex count is the buffer's SIZE / 16 bytes)."""
    scene = '<buffers name="dots" primitive="POINTS"><position name="B::pos" /><custom0 name="B::tint" /></buffers>'
    # pixel centres (x + 0.5, y + 0.5) of (0, 0), (3, 2), (7, 3) in NDC: x / 4 - 1 + 1/8, y / 2 - 1 + 1/4
    points = "-0.875 -0.75 0 1\n-0.125 0.25 0 1\n0.875 0.75 0 1\n"
    lib = ('<buffer name="pos"><SIZE value="48" /><structure><field value="VEC4" /></structure>'
           '<file name="pos.txt" /></buffer>' + TINT)
    rt = runtime_factory(nauscat.load(str(buffers_project(write_files, scene, lib, {**TINTS, "pos.txt": points},
                                                             compute=False))), size=(8, 4))
    lit = rt.render(1).read()[::-1, :, 0] > 0  # bottom row first, as GL counts y
    assert sorted(zip(*np.nonzero(lit))) == [(0, 0), (2, 3), (3, 7)]


@pytest.mark.parametrize("scene, message", [
    ('<buffers name="x" primitive="TRIANGLES"><position name="B::nope" /></buffers>', "buffer 'B::nope' is not defined"),
    ('<buffers name="x" primitive="TRIANGLES"><texcoord0 name="B::tint" /><position name="B::tint" /></buffers>',
     "did you mean 'texCoord0'"),
    ('<buffers name="x" primitive="TRIANGLES"><normal name="B::tint" /></buffers>', "has no <position"),
    ('<buffers name="x" primitive="QUADS"><position name="B::tint" /></buffers>', "primitive 'QUADS' is not allowed"),
    ('<buffers name="x" primitive="PATCHES"><position name="B::tint" /></buffers>', "PATCHES"),
])
def test_scene_buffers_errors_are_located(write_files, scene, message):
    path = buffers_project(write_files, scene, TINT, TINTS, compute=False)
    with pytest.raises(nauscat.LoadError) as info:
        nauscat.load(str(path))
    d = next(d for d in info.value.diagnostics if message in d.message)
    assert d.location.path.endswith("p.xml") and d.location.line_col[0] == 4  # the <scene>'s line


@needs_corpus
def test_image_proc_vert_stores_the_laplacian_from_the_vertex_shader(runtime_factory):
    """imageProcVert.xml in place: one point from a 16-byte buffer, drawn 262144 times; each instance's
    vertex shader stores the 8-neighbour Laplacian of CuboEstrada.tif at texel (id / 512, id % 512).
    The image equals a numpy Laplacian of the texture on every inner texel; the quad shows it."""
    from PIL import Image

    project = nauscat.load(str(CORPUS / "imageProcessing" / "imageProcVert.xml"))
    rt = runtime_factory(project, size=(128, 128))
    rt.render(1)
    with Image.open(CORPUS / "imageProcessing" / "textures" / "CuboEstrada.tif") as im:
        t = np.asarray(im.convert("RGBA"))[::-1].astype(np.float64) / 255.0  # row 0 at the bottom, as GL
    lap = 8 * t - sum(np.roll(np.roll(t, -dy, 0), -dx, 1) for dx in (-1, 0, 1) for dy in (-1, 0, 1) if dx or dy)
    lap = np.round(np.clip(lap, 0, 1) * 255)  # what an RGBA8 image stores
    image = rt.read("ImageProcessing::tex")[::-1].astype(np.float64)
    np.testing.assert_array_equal(image[1:-1, 1:-1], lap[1:-1, 1:-1])
    edges = lap[..., :3].max(axis=2) > 128
    assert 0.01 < edges.mean() < 0.5  # a contour, not a blank or a full image
    # the quad samples the 512² image at 128²: bilinear between texels 4i+1 and 4i+2 (exact to 1 level)
    shown = (image[1::4, 1::4] + image[2::4, 1::4] + image[1::4, 2::4] + image[2::4, 2::4]) / 4
    assert np.abs(rt.read()[::-1].astype(np.float64) - shown).max() <= 1.0
    assert not [d for d in rt.diagnostics if d.severity == "warning"]


# ----------------------------------------------------------------------------- 4: arrays of textures
@needs_corpus
def test_array_of_image_textures_binds_consecutive_image_units(runtime_factory):
    """testArrayOfTextures - 3 in place: fillTextures binds arrays T1, T2 (2 textures each) to image
    units 2-3 and 4-5 and stores red into tex1[0] (= T1_0), blue into tex2[1] (= T2_1) at all 128²
    texels; showTextures binds T1 to units 6-7, T2 to 0-1 and loads tex1[0] left of the quad's middle,
    tex2[1] right of it. The left viewport shows T2_1 through __Quad."""
    path = CORPUS / "testArrayOfTextures - 3" / "testArrayOfTextures.xml"
    project = nauscat.load(str(path))
    show = project.libraries["Test"].materials["showTextures"]
    assert list(show.image_arrays) == [(6, 2), (0, 2)]  # a frozen model holds tuples
    assert [(b.unit, b.texture) for b in show.images] == [(6, "Test::T1_0"), (7, "Test::T1_1"), (0, "Test::T2_0"),
                                                          (1, "Test::T2_1")]
    rt = runtime_factory(project, size=(64, 32))
    rt.render(1)
    red, blue, zero = (255, 0, 0, 0), (0, 0, 255, 0), (0, 0, 0, 0)
    for name, colour in (("T1_0", red), ("T1_1", zero), ("T2_0", zero), ("T2_1", blue)):
        np.testing.assert_array_equal(rt.read(f"Test::{name}"), np.broadcast_to(colour, (128, 128, 4)))
    img = rt.read()
    np.testing.assert_array_equal(img[:, :32], np.broadcast_to(blue, (32, 32, 4)))  # left viewport: T2_1
    np.testing.assert_array_equal(img[:, 32:48], np.broadcast_to(red, (32, 16, 4)))  # tex1[0] = unit 6
    np.testing.assert_array_equal(img[:, 48:], np.broadcast_to(blue, (32, 16, 4)))  # tex2[1] = unit 1
    warnings = [d.message for d in rt.diagnostics if d.severity == "warning"]
    assert all("GL_ARB_bindless_texture' unsupported" in w for w in warnings)  # the shader's #extension enable


@needs_corpus
def test_create_buffer_refused_naming_the_bindless_extension(gl_ctx):
    """testArrayOfTextures: CREATE_BUFFER asks for bindless handles (GL_ARB_bindless_texture), which
    llvmpipe does not offer: one error, at the CREATE_BUFFER tag (the material naming buffer 'Test::T'
    is not a second error: the buffer is defined, without handles)."""
    if "llvmpipe" in gl_ctx.info["GL_RENDERER"]:
        assert "GL_ARB_bindless_texture" not in gl_ctx.extensions  # what the message says of llvmpipe
    path = CORPUS / "testArrayOfTextures" / "testArrayOfTextures.xml"
    with pytest.raises(nauscat.LoadError) as info:
        nauscat.load(str(path))
    (err,) = info.value.errors
    assert (Path(err.location.path).name, err.location.line_col[0]) == ("testArrayOfTextures.mlib", 16)
    assert "GL_ARB_bindless_texture" in err.message and "<arraysOfTextures>" in err.message
    project = nauscat.load(str(path), lenient=True)
    assert project.libraries["Test"].buffers["T"].size == 16  # two 64-bit handles' room


@pytest.mark.parametrize("binding, message", [
    ('<arrayOfImageTexture textureArray="nope" FIRST_UNIT="0" />', "array of textures 'L::nope' is not defined"),
    ('<arrayOfImageTexture textureArray="A" FIRST_UNIT="31" />', "out of the image units [0, 31]"),
    ('<arrayOfImageTexture textureArray="A" FIRST_UNIT="0" /><arrayOfImageTexture textureArray="A" FIRST_UNIT="1" />',
     "image unit 1 is bound twice"),
])
def test_array_of_image_textures_errors_are_located(write_files, binding, message):
    root = write_files({
        "p.xml": '<?xml version="1.0" ?>\n<project name="a"><assets><materialLibs><materialLib filename="l.mlib"/>'
                 '</materialLibs></assets><pipelines><pipeline name="p"><pass class="quad" name="q">'
                 '<material name="m" fromLibrary="L" /></pass></pipeline></pipelines></project>\n',
        "l.mlib": '<?xml version="1.0" ?>\n<materialLib name="L">\n<arraysOfTextures><arrayOfTextures name="A">'
                  '<TEXTURE_COUNT value="2" /><WIDTH value="4" /><HEIGHT value="4" /></arrayOfTextures>'
                  '</arraysOfTextures>\n<materials><material name="m">\n'
                  f'<arraysOfImageTexture>{binding}</arraysOfImageTexture>\n</material></materials></materialLib>\n'})
    with pytest.raises(nauscat.LoadError) as info:
        nauscat.load(str(root / "p.xml"))
    d = next(d for d in info.value.errors if message in d.message)
    assert d.location.path.endswith("l.mlib") and d.location.line_col[0] == 5


# ----------------------------------------------------------------------------- 5: stand-ins for missing upstream files
def standins():
    import importlib.util

    spec = importlib.util.spec_from_file_location("corpus_standins", Path(__file__).resolve().parents[1] / "bench" /
                                                  "corpus_standins.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@needs_corpus
def test_stand_in_bench_renders_the_atomics_project_from_a_copy(tmp_path, runtime_factory):
    """atomics2.xml names models/ntg-bench/bench.obj, which Nau3D's repository lacks: in the copy,
    Nau3D's other bench (models/bench.obj) stands there, and the project renders leniently. Its four
    atomic counters (one per dominant channel, and one for all, BY_FRAME) count the 64 x 64 pixels."""
    cs = standins()
    copied = cs.stand_in_copy(CORPUS, "atomics/atomics2.xml", tmp_path)
    assert (tmp_path / "models" / "ntg-bench" / "bench.obj").read_bytes() == (MODELS / "bench.obj").read_bytes()
    assert copied.is_relative_to(tmp_path) and not (MODELS / "ntg-bench").exists()
    project = nauscat.load(str(copied), lenient=True, allow_outside=[str(tmp_path / "models")])
    rt = runtime_factory(project, size=(64, 64))
    rt.render(1)
    red, green, blue, total = rt.gpu.get("atomics::test", 0, "UINT", 4)
    assert total == 64 * 64 and red + green + blue == total  # every pixel counted once, in one class
    assert len(np.unique(rt.read()[..., :3].reshape(-1, 3), axis=0)) > 10


@needs_corpus
@pytest.mark.parametrize("project", ["ogreTests/ogreskeletontest.xml", "geometry with adjacency/geomAdj.xml"])
def test_stand_ins_are_placed_in_the_camera_view(tmp_path, runtime_factory, project):
    """An Ogre XML mesh (fish.mesh.xml) and a Nau3D binary model (sponza.nbo) are written from corpus
    models, centred on the camera's view axis with a radius of 0.6 d tan(FOV/2):
    the stand-in covers the image's centre and stays clear of its border."""
    cs = standins()
    copied = cs.stand_in_copy(CORPUS, project, tmp_path)
    loaded = nauscat.load(str(copied), lenient=True, allow_outside=[str(tmp_path / "models")])
    img = runtime_factory(loaded, size=(48, 48)).render(1).read()[..., :3].astype(int)
    background = img[0, 0]
    drawn = np.abs(img - background).sum(axis=-1) > 0
    assert drawn[12:36, 12:36].any() and not drawn[0].any() and not drawn[-1].any()
    if project.startswith("geometry with adjacency"):
        assert "sponza.nbo" in copied.read_text()  # the project is left as it is: the .nbo is read
        assert (tmp_path / "models" / "sponza" / "crytek-sponza" / "sponza.nbo").is_file()
        assert set(map(tuple, img[drawn])) == {(255, 0, 0)}  # lineAdj.geom's contours, in its red


def test_io_bounds_the_number_of_files_written(write_files, runtime_factory, tmp_path, monkeypatch):
    from nauscat.render.scripting import luaio

    monkeypatch.setattr(luaio, "MAX_FILES", 3)
    lua = '\nrun = function()\n  for i = 1, 5 do io.open("f" .. i, "w"):close() end\nend\n'
    save = tmp_path / "saved"
    save.mkdir()
    _, rt = io_runtime(write_files, runtime_factory, lua, save)
    with pytest.raises(ScriptError, match="wrote 3 files"):
        rt.render(1)
    assert sorted(p.name for p in save.iterdir()) == ["f1", "f2", "f3"]
