"""Lua scripts as Nau3D runs them (render/lua.py): Nau3D's table convention over the shared ScriptAPI,
its call order, the sandbox and its bounds, consent, located errors — and the corpus projects that
run Lua. Every render is real (llvmpipe), 4×4 float targets: the additive blend of a known step makes
the number of draws a measured value."""
from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest

import nauscat
from nauscat.render.scripting.scripts import ScriptError
from tests.accumulate import CONST_FS, MLIB, QUAD_VS

pytest.importorskip("lupa")

PASS = """
      <pass class="quad" name="NAME">
        <COLOR_CLEAR value=false />
        SCRIPTS
        <renderTarget name="acc" fromLibrary="M" />
        <material name="add" fromLibrary="M" />
      </pass>"""
PROJECT = """
<?xml version="1.0" ?>
<project name="lua" width=4 height=4>
  <assets>
    <attributes>
      <attribute type="RENDERER" name="step" data="FLOAT" value="0" />
      <attribute type="RENDERER" name="log" data="DOUBLE" value="0" />
      <attribute type="RENDERER" name="flag" data="BOOL" value="true" />
      <attribute type="RENDERER" name="count" data="INT" value="7" />
      <attribute type="PASS" name="runs" data="INT" value="0" />
    </attributes>
    <cameras><camera name="cam"><POSITION x=1 y=2 z=3 /></camera></cameras>
    <lights><light name="sun"><DIRECTION x=0 y=-1 z=0 /></light></lights>
    <materialLibs><materialLib filename="m.mlib"/></materialLibs>
  </assets>
  <pipelines MODE>
    PIPELINES
  </pipelines>
</project>
"""


def pipeline(name="p", scripts="", passes=None, attrs=""):
    passes = passes if passes is not None else [("acc", "")]
    body = "".join(PASS.replace("NAME", n).replace("SCRIPTS", s) for n, s in passes)
    return f'<pipeline name="{name}" {attrs}>{scripts}{body}\n    </pipeline>'


def make(write_files, runtime_factory, lua, pipelines=None, mode="", extra=None, allow=True, **load):
    files = {"p.xml": PROJECT.replace("MODE", mode).replace("PIPELINES", "\n".join(pipelines or [pipeline()])),
             "m.mlib": MLIB, "q.vert": QUAD_VS, "const.frag": CONST_FS, "s.lua": lua, **(extra or {})}
    root = write_files(files)
    project = nauscat.load(str(root / "p.xml"), **load)
    return project, runtime_factory(project, keep=("M::sum",), allow_scripts=allow)


def pre(function: str) -> list[str]:
    """One pass whose preScript is s.lua's `function`."""
    return [pipeline(passes=[("acc", f'<preScript file="s.lua" script="{function}" />')])]


def digits(value: float) -> list[int]:
    return [int(c) for c in str(int(value))]


# ----------------------------------------------------------------------------- call order
COUNTING = """
setup = function()
  setAttr("RENDERER", "CURRENT", "step", 0, {0.125})
end

again = function()
  local r = {}
  getAttr("PASS", "CURRENT", "runs", 0, r)
  setAttr("PASS", "CURRENT", "runs", 0, {r[1] + 1})
  return r[1] < 5
end
"""


def test_run_while_repeats_the_pass_while_the_lua_test_says_true(write_files, runtime_factory):
    _, rt = make(write_files, runtime_factory, COUNTING, [pipeline(passes=[("acc", """
        <preScript file="s.lua" script="setup" />
        <testScript file="s.lua" script="again" TEST_MODE="RUN_WHILE" />""")])])
    rt.render(1)
    # asked six times (runs 0..5), true five times: five additive draws of 0.125, exactly representable
    np.testing.assert_array_equal(rt.read("sum"), np.full((4, 4, 1), 5 * 0.125, np.float32))
    assert rt.pass_values["p#acc"]["runs"] == 6
    assert rt._script_host.lua.version == "Lua 5.3"


LOG = """
local function log(code)
  local t = {}
  getAttr("RENDERER", "CURRENT", "log", 0, t)
  setAttr("RENDERER", "CURRENT", "log", 0, {t[1] * 10 + code})
end
pipePre = function() log(1) setAttr("RENDERER", "CURRENT", "step", 0, {1}) end
pipeTest = function()
  log(2)
  local f = {}
  getAttr("RENDERER", "CURRENT", "FRAME_COUNT", 0, f)
  return f[1] < 2
end
passPre = function() log(3) end
passTest = function() log(4) local r = {} getAttr("PASS", "CURRENT", "runs", 0, r)
  setAttr("PASS", "CURRENT", "runs", 0, {r[1] + 1}) return r[1] % 2 == 0 end
passPost = function() log(5) end
pipePost = function() log(6) end
"""


def test_pipeline_and_pass_scripts_run_in_nau3d_order(write_files, runtime_factory):
    """Each script appends its digit to a DOUBLE user attribute (exact below 2^53): the log is the
    call order. preScript once at frame 0, testScript every frame (false ends the pipeline, then its
    postScript), a pass's preScript/postScript once around its RUN_WHILE loop, asked before each run."""
    _, rt = make(write_files, runtime_factory, LOG, [pipeline(scripts="""
      <preScript file="s.lua" script="pipePre" />
      <testScript file="s.lua" script="pipeTest" />
      <postScript file="s.lua" script="pipePost" />""", passes=[("acc", """
        <preScript file="s.lua" script="passPre" />
        <testScript file="s.lua" script="passTest" TEST_MODE="RUN_WHILE" />
        <postScript file="s.lua" script="passPost" />""")])])
    rt.render(4)
    frame = [2, 3, 4, 4, 5]  # test; pass pre; asked: yes (draw), no; pass post
    assert digits(rt.renderer_values["log"]) == [1] + frame + frame + [2, 6]
    np.testing.assert_array_equal(rt.read("sum"), 2.0)  # one draw of 1.0 in each of frames 0 and 1
    assert rt.finished and rt._script_host.calls[(rt._script_host.lua.files[0], "pipePost")] == 1


RUN_ALL = """
local function log(code)
  local t = {}
  getAttr("RENDERER", "CURRENT", "log", 0, t)
  setAttr("RENDERER", "CURRENT", "log", 0, {t[1] * 10 + code})
end
startA = function() log(1) setAttr("RENDERER", "CURRENT", "step", 0, {1}) end
endA = function() log(2) end
testB = function()
  log(3)
  setAttr("RENDERER", "CURRENT", "step", 0, {10})
  local f = {}
  getAttr("RENDERER", "CURRENT", "FRAME_COUNT", 0, f)   -- the pipeline's own frames, from 0
  return f[1] < 1
end
endB = function() log(4) end
"""


def test_run_all_runs_each_pipeline_for_its_frame_count_or_until_its_test_says_false(write_files, runtime_factory):
    project, rt = make(write_files, runtime_factory, RUN_ALL, [
        pipeline("A", '<preScript file="s.lua" script="startA" /><postScript file="s.lua" script="endA" />',
                 attrs='frameCount=2'),
        pipeline("B", '<testScript file="s.lua" script="testB" /><postScript file="s.lua" script="endB" />')],
        mode='mode="RUN_ALL"')
    rt.render(6)
    # A draws 1.0 twice and ends (postScript); B draws 10.0 on its frame 0, its test says false on its
    # frame 1 (FRAME_COUNT counts from B's start), it ends; frames 4 and 5 draw nothing
    np.testing.assert_array_equal(rt.read("sum"), 12.0)
    assert digits(rt.renderer_values["log"]) == [1, 2, 3, 3, 4]
    assert rt.finished
    # naming a pipeline runs that one alone, as RUN_DEFAULT does: frameCount does not end it
    only = runtime_factory(project, keep=("M::sum",), allow_scripts=True, pipeline="A").render(4)
    np.testing.assert_array_equal(only.read("sum"), 4.0)
    assert digits(only.renderer_values["log"]) == [1]


# ----------------------------------------------------------------------------- values in tables
VALUES = """
check = function()
  local pos, flag, count, n = {}, {}, {}, {}
  getAttr("CAMERA", "cam", "POSITION", 0, pos)
  getAttr("RENDERER", "CURRENT", "flag", 0, flag)
  getAttr("RENDERER", "CURRENT", "count", 0, count)
  setAttr("LIGHT", "sun", "DIRECTION", 0, {pos[1], pos[2], pos[3] * 2, 0})
  setAttr("RENDERER", "CURRENT", "count", 0, {count[1] + #pos})
  setAttr("RENDERER", "CURRENT", "flag", 0, {0})
  setAttr("RENDERER", "CURRENT", "step", 0, {math.type(count[1]) == "float" and flag[1] == 1 and 0.5 or -1})
end
"""


def test_values_travel_in_tables_as_nau3d_pushes_them(write_files, runtime_factory):
    _, rt = make(write_files, runtime_factory, VALUES, pre("check"))
    rt.render(1)
    assert rt.lights["sun"].values["DIRECTION"] == (1.0, 2.0, 6.0, 0.0)
    assert rt.renderer_values["count"] == 7 + 4 and isinstance(rt.renderer_values["count"], int)
    assert rt.renderer_values["flag"] is False
    # ints come back as Lua floats and BOOL as 1 (Nau3D's lua_pushnumber): the script saw both
    np.testing.assert_array_equal(rt.read("sum"), 0.5)


@pytest.mark.parametrize("call, message", [
    ('setAttr("LIGHT", "sun", "DIRECTION", 0, {1, 2, 3})', "takes 4 values, got 3"),
    ('getAttr("CAMERA", "cam", "POSITION", 0)', "the last argument is the table that receives the values"),
    ('setAttr("CAMERA", "nope", "FOV", 0, {30})', "no camera 'nope'"),
    ('setAttr("CAMERA", "cam", "FOVY", 0, {30})', "CAMERA has no attribute 'FOVY'"),
    ('getAttr("CAMERA", "cam", "VIEW_MATRIX", 0, t)', "CAMERA.VIEW_MATRIX is computed when a pass draws"),
    ('setAttr("RENDERER", "CURRENT", "FRAME_COUNT", 0, {3})', "RENDERER.FRAME_COUNT is read-only"),
])
def test_api_errors_are_located_at_the_calling_line(write_files, runtime_factory, call, message):
    lua = f"\nbad = function()\n  local t = {{}}\n  {call}\nend\n"
    _, rt = make(write_files, runtime_factory, lua, pre("bad"))
    with pytest.raises(ScriptError) as info:
        rt.render(1)
    d = info.value.diagnostics[0]
    assert d.location.path.endswith("s.lua") and d.location.line_col[0] == 3 and message in d.message


# ----------------------------------------------------------------------------- sandbox, bounds, consent
@pytest.mark.parametrize("body, name", [
    ('os.execute("touch MARKER")', "os"),
    ('require("os")', "require"),
    ('load("x = 1")()', "load"),
    ('dofile("MARKER")', "dofile"),
    ('debug.sethook()', "debug"),
])
def test_the_sandbox_gives_the_api_not_the_machine(write_files, runtime_factory, tmp_path, body, name):
    lua = f"\nescape = function()\n  {body}\nend\n"
    _, rt = make(write_files, runtime_factory, lua, pre("escape"))
    with pytest.raises(ScriptError) as info:
        rt.render(1)
    d = info.value.diagnostics[0]
    assert d.location.path.endswith("s.lua") and d.location.line_col[0] == 2
    assert f"{name} is not available to scripts" in d.message and "sandbox" in d.message
    assert not (tmp_path / "MARKER").exists()  # nothing ran
    np.testing.assert_array_equal(rt.read("sum"), 0.0)  # and the pass did not draw


def test_python_objects_never_reach_lua(write_files, runtime_factory):
    """The API functions are Lua functions (closures over the bridge, no Python object to index);
    lupa's `python` module, string.dump and the rest are not in the scripts' globals."""
    lua = """
    probe = function()
      local ok = type(getAttr) == "function" and rawget(_G, "python") == nil and string.dump == nil
                 and rawget(_G, "collectgarbage") == nil and getmetatable("") == "string"
                 and not pcall(function() return getAttr.__self__ end)
      setAttr("RENDERER", "CURRENT", "step", 0, {ok and 1 or -1})
    end
    """
    _, rt = make(write_files, runtime_factory, lua, pre("probe"))
    rt.render(1)
    np.testing.assert_array_equal(rt.read("sum"), 1.0)
    with pytest.raises(ScriptError, match="python is not available"):
        make(write_files, runtime_factory, lua.replace('rawget(_G, "python")', "python.eval"),
             pre("probe"))[1].render(1)


def test_time_and_memory_are_bounded(write_files, runtime_factory, monkeypatch):
    from nauscat.render.scripting import lua as lua_bridge

    monkeypatch.setattr(lua_bridge, "MAX_SECONDS", 0.2)
    spin = "\nspin = function()\n  local n = 0\n  while true do n = n + 1 end\nend\n"
    _, rt = make(write_files, runtime_factory, spin, pre("spin"))
    with pytest.raises(ScriptError, match=r"ran longer than 0.2 s of CPU") as info:
        rt.render(1)
    assert info.value.diagnostics[0].location.line_col[0] == 3
    # a script that catches the time-out with pcall is still stopped
    sly = "\nspin = function()\n  while true do pcall(function() while true do end end) end\nend\n"
    _, rt = make(write_files, runtime_factory, sly, pre("spin"))
    with pytest.raises(ScriptError, match=r"ran longer than"):
        rt.render(1)
    monkeypatch.setattr(lua_bridge, "MAX_MEMORY", 8 << 20)
    hog = '\nhog = function()\n  local s = string.rep("x", 64 * 1024 * 1024)\nend\n'
    _, rt = make(write_files, runtime_factory, hog, pre("hog"))
    with pytest.raises(ScriptError, match=r"more than 8 MiB|not enough memory"):
        rt.render(1)


def test_lua_projects_run_only_with_consent(write_files, runtime_factory):
    with pytest.raises(nauscat.LoadError) as info:
        make(write_files, runtime_factory, COUNTING, [pipeline(passes=[("acc", """
            <preScript file="s.lua" script="setup" />
            <testScript file="s.lua" script="again" TEST_MODE="RUN_WHILE" />""")])], allow=False)
    d = info.value.diagnostics[0]
    assert "--allow-scripts" in d.message and "s.lua:setup" in d.message
    lines = open(d.location.path).read().splitlines()
    first = next(i for i, text in enumerate(lines, 1) if '<preScript file="s.lua" script="setup"' in text)
    assert d.location.path.endswith("p.xml") and d.location.line_col[0] == first  # the first script's tag


def test_lua_errors_are_located_at_the_script_line(write_files, runtime_factory):
    lua = "\nbroken = function()\n  local t = nil\n  return t.field\nend\n"
    _, rt = make(write_files, runtime_factory, lua, pre("broken"))
    with pytest.raises(ScriptError) as info:
        rt.render(1)
    d = info.value.diagnostics[0]
    assert d.location.line_col[0] == 3 and "attempt to index a nil value" in d.message
    # a syntax error stops the runtime before the first frame, at its line
    with pytest.raises(ScriptError) as info:
        make(write_files, runtime_factory, "\nok = function() end\nbad = function(\n",
             pre("ok"))
    assert info.value.diagnostics[0].location.line_col[0] == 3
    # a function no Lua file defines, before anything runs
    with pytest.raises(ScriptError, match="no Lua file of this project defines a function 'missing'"):
        make(write_files, runtime_factory, "\nok = function() end\n",
             pre("missing"))


def test_one_lua_state_with_names_unique_across_files(write_files, runtime_factory):
    """Nau3D runs every Lua file into one state: a file sees the globals another defines; a script
    name may come from one file only."""
    helper = "\nSTEP = 0.25\n"
    use = ('\nsetup = function() setAttr("RENDERER", "CURRENT", "step", 0, {STEP}) end\n'
           'say = function() print("hi", 1) end\n')
    tags = '<preScript file="s.lua" script="setup" /><postScript file="s.lua" script="say" />'
    _, rt = make(write_files, runtime_factory, use, [pipeline(scripts='<preScript file="h.lua" script="nothing" />',
                                                              passes=[("acc", tags)])],
                 extra={"h.lua": helper + "nothing = function() end\n"})
    rt.render(1)
    np.testing.assert_array_equal(rt.read("sum"), 0.25)
    notes = [d for d in rt.diagnostics if d.severity == "note"]
    assert notes[0].message == "script output: hi\t1" and notes[0].location.line_col[0] == 2
    with pytest.raises(nauscat.LoadError, match="script name 'setup' is already a function of s.lua"):
        make(write_files, runtime_factory, use, [pipeline(passes=[
            ("acc", '<preScript file="s.lua" script="setup" />'),
            ("acc2", '<preScript file="h.lua" script="setup" />')])], extra={"h.lua": helper})


# ----------------------------------------------------------------------------- Nau3D's own projects
CORPUS = Path(__file__).resolve().parents[2] / "shared" / "nau3d-projects"
MODELS = CORPUS.parent / "models"
needs_corpus = pytest.mark.corpus  # skipped, with the reason, without ../shared (conftest)


def corpus_copy(tmp_path: Path, folder: str, edits: dict[str, list[tuple[str, str]]] | None = None) -> Path:
    """A project folder copied beside a `models` folder, as in Nau3D's tree, with `edits` (file ->
    [(old, new)]) applied. al.mtl comes without its map_Kd lines: the textures it names are missing
    from Nau3D's repository itself."""
    dst = tmp_path / "projects" / folder
    shutil.copytree(CORPUS / folder, dst)
    models = tmp_path / "models"
    models.mkdir()
    for f in MODELS.iterdir():
        if f.is_file():
            text = f.read_bytes()
            if f.name == "al.mtl":
                text = b"\n".join(line for line in text.splitlines() if not line.startswith(b"map_Kd"))
            (models / f.name).write_bytes(text)
    for name, changes in (edits or {}).items():
        path = dst / name
        text = path.read_text()
        for old, new in changes:
            assert old in text, (name, old)
            text = text.replace(old, new)
        path.write_text(text)
    return dst


def notes(rt) -> list[str]:
    return [d.message.removeprefix("script output: ") for d in rt.diagnostics if d.severity == "note"]


# the corpus scripts log with io.open (tests/test_corpus_gaps.py runs them in place); here, in a copy, their
# log lines print
IO_TO_PRINT = [(f'local file{s}=' + f'{s}io.open("{log}", "a")', "local file = {write = function(_, s) print(s) end, "
                "close = function() end}") for log in ("flow", "test") for s in ("", " ")]


def io_edits(path: Path) -> list[tuple[str, str]]:
    text = path.read_text()
    return [(old, new) for old, new in IO_TO_PRINT if old in text]


@needs_corpus
def test_corpus_script_test_syncs_the_slave_camera(runtime_factory):
    """`script test`, in place, strict: the slave pass's preScript copies the master camera's
    POSITION and VIEW into the slave camera (Lua tables), so both halves draw the same teapot."""
    path = CORPUS / "script test" / "script test.xml"
    with pytest.raises(nauscat.LoadError, match="--allow-scripts"):
        runtime_factory(nauscat.load(str(path), allow_outside=[str(MODELS)]), size=(128, 64))
    project = nauscat.load(str(path), allow_outside=[str(MODELS)])
    rt = runtime_factory(project, size=(128, 64), allow_scripts=True).render(1)
    assert project.cameras["Slave"].values["POSITION"][1] == 0.0  # the file's slave is lower ...
    assert rt.cameras["Slave"].values["POSITION"] == rt.cameras["Master"].values["POSITION"] == (0.0, 0.5, 2.5, 1.0)
    img = rt.read()[..., :3].astype(int)
    left, right = img[:, :64], img[:, 64:]
    mask_l = np.abs(left - left[0, 0]).sum(-1) > 0  # not the viewport's clear colour
    mask_r = np.abs(right - right[0, 0]).sum(-1) > 0
    assert tuple(left[0, 0]) == (51, 51, 102) and tuple(right[0, 0]) == (102, 51, 51)  # Left, Right CLEAR_COLOR
    assert mask_l.sum() > 200 and (mask_l == mask_r).all()  # ... and after the script draws what the master does
    assert notes(rt) == ["teste"]  # the file's top level ran once


@needs_corpus
def test_corpus_screenshot_with_lua_runs_its_prescript_every_frame(tmp_path, runtime_factory):
    dst = corpus_copy(tmp_path, "screenshot_with_lua")
    project = nauscat.load(str(dst / "simple.xml"), allow_outside=[str(tmp_path / "models")])
    rt = runtime_factory(project, size=(64, 64), allow_scripts=True).render(3)
    assert rt._script_host.calls[(str(dst / "screenshot.lua"), "screenshot_test")] == 3
    img = rt.read()[..., :3]
    assert (img[0, 0] == 255).all() and (img != 255).any(axis=-1).sum() > 100  # white clear, al drawn
    # with the flag set the script asks for screenshot(), which nauscat does not offer: said, located
    dst = corpus_copy(tmp_path / "flag", "screenshot_with_lua", {"simple.xml": [('data="INT" value="0"',
                                                                               'data="INT" value="1"')]})
    project = nauscat.load(str(dst / "simple.xml"), allow_outside=[str(tmp_path / "flag" / "models")])
    with pytest.raises(ScriptError, match=r"screenshot\(\) is part of Nau3D's Lua API that nauscat does not") as e:
        runtime_factory(project, size=(64, 64), allow_scripts=True).render(1)
    assert str(e.value.diagnostics[0].location).endswith("screenshot.lua:10:1")


@needs_corpus
def test_corpus_pipeline_mode_runs_pip_i_then_pip_ii(tmp_path, runtime_factory):
    """`test pipeline mode` (RUN_ALL, frameCount 1000 and 100000; its scripts log the TIMER with
    io.open; tests/test_corpus_gaps.py runs it in place, writing its log). In a copy that prints instead
    (frame counts 3 and 2), Pip I draws al three frames, ends (postScript), Pip II draws the bench
    from the next frame, and the run ends after its two."""
    lua = CORPUS / "test pipeline mode" / "test.lua"
    dst = corpus_copy(tmp_path, "test pipeline mode", {"test.lua": io_edits(lua), "simple.xml": [
        ("frameCount=100000", "frameCount=2"), ("frameCount=1000", "frameCount=3")]})
    project = nauscat.load(str(dst / "simple.xml"), allow_outside=[str(tmp_path / "models")])
    rt = runtime_factory(project, size=(48, 48), allow_scripts=True)
    rt.frame_time = 0.5
    images = [rt.render(1).read().copy() for _ in range(6)]
    assert notes(rt) == ["Start time for Pip I: 0.000000\n", "End time: 1.000000\n",
                         "Start time for Pip II: 1.500000\n", "End time: 2.000000\n"]
    assert rt.finished
    assert (images[0] == images[2]).all() and not (images[2] == images[3]).all()  # al, then the bench
    assert (images[4] == images[5]).all()  # nothing is drawn once the last pipeline has ended


@needs_corpus
def test_corpus_script_flow_test_calls_in_nau3d_order(tmp_path, runtime_factory):
    """`script flow test` (RUN_ALL; its scripts log with io.open; its passes have no <scenes>, which
    Nau3D's loader refuses too — so strict refuses it, lenient loads it). In a lenient copy whose log
    lines print: Pip I for its 5 frames (pre once, both passes' preScripts each frame, post once),
    then 'no script' while its test counts testVarPip2 down from 3 (two frames, then false: post),
    then Pip III, whose test ends it on its second frame."""
    with pytest.raises(nauscat.LoadError, match="draws no scenes"):
        nauscat.load(str(CORPUS / "script flow test" / "script test.xml"), allow_outside=[str(MODELS)])
    lua = CORPUS / "script flow test" / "test.lua"
    dst = corpus_copy(tmp_path, "script flow test", {"test.lua": io_edits(lua)})
    project = nauscat.load(str(dst / "script test.xml"), lenient=True, allow_outside=[str(tmp_path / "models")])
    rt = runtime_factory(project, size=(32, 32), allow_scripts=True).render(12)
    log = [n.rstrip("\n") for n in notes(rt)]
    expected = (["teste", "Enter pipeline I"] + ["Enter Pass I", "Enter Pass II"] * 5 + ["End pipeline I"]
                + ["Test pipeline II succeeded", "Enter Pass I", "Done with Pass I"] * 2
                + ["Test pipeline II failed", "End pipeline II", "Test pipeline III succeeded",
                   "Test pipeline III failed", "End pipeline III"])
    assert log == expected and rt.finished
    assert rt.renderer_values["testVarPip2"] == 0.0 and rt.renderer_values["testVarPip3"] == 0.0


def test_a_lua_test_is_true_as_lua_reads_it(write_files, runtime_factory):
    """Nau3D reads a test's result with lua_toboolean: 0 and "" are true, only nil and false are false."""
    lua = ("\nzero = function() return 0 end\nnothing = function() end\n"
           "setup = function() setAttr('RENDERER', 'CURRENT', 'step', 0, {1}) end\n")
    _, rt = make(write_files, runtime_factory, lua, [pipeline(passes=[
        ("acc", '<preScript file="s.lua" script="setup" /><testScript file="s.lua" script="zero" />'),
        ("acc2", '<testScript file="s.lua" script="nothing" />')])])
    rt.render(1)
    np.testing.assert_array_equal(rt.read("sum"), 1.0)  # the first pass drew, the second did not
