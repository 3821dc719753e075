"""`nauscat validate` and `nauscat plan`: exit codes, compiler-style diagnostics, no tracebacks (no OpenGL)."""
from __future__ import annotations

import re
from pathlib import Path


import nauscat
from nauscat.cli import main
from tests.conftest import write_tree

REPO = Path(__file__).resolve().parents[1]

GOOD = """<?xml version="1.0"?>
<project name="Tiny" width="320" height="240">
 <assets>
  <scenes>
   <scene name="S"><geometry name="box" type="BOX"/></scene>
  </scenes>
  <viewports><viewport name="VP"><CLEAR_COLOR r="0.1" g="0.2" b="0.3"/></viewport></viewports>
  <cameras>
   <camera name="Cam">
    <viewport name="VP"/>
    <POSITION x="0" y="0" z="5"/>
    <LOOK_AT_POINT x="0" y="0" z="0"/>
   </camera>
  </cameras>
  <lights><light name="Sun"><DIRECTION x="0" y="-1" z="-1"/></light></lights>
 </assets>
 <pipelines>
  <pipeline name="main">
   <pass class="default" name="draw">
    <scenes><scene name="S"/></scenes>
    <camera name="Cam"/>
    <lights><light name="Sun"/></lights>
   </pass>
  </pipeline>
 </pipelines>
</project>
"""

BAD_LINES = GOOD.replace('<viewport name="VP"/>', '<viewport name="VP"/>\n    <FOV value="500"/>\n    <TYPE value="FISH"/>')

RTS = """<?xml version="1.0"?>
<materialLib name="L">
 <renderTargets>
  <renderTarget name="rtA">
   <SIZE width="64" height="64"/>
   <colors><color name="colA" internalFormat="RGBA"/></colors>
  </renderTarget>
  <renderTarget name="rtB">
   <SIZE width="32" height="32"/>
   <colors><color name="colB" internalFormat="RGBA16F"/></colors>
   <depth name="depthB"/>
  </renderTarget>
 </renderTargets>
</materialLib>
"""

THREE_PASSES = GOOD.replace(" </assets>", '  <materialLibs><materialLib filename="rts.mlib"/></materialLibs>\n </assets>').replace(
    """   <pass class="default" name="draw">
    <scenes><scene name="S"/></scenes>
    <camera name="Cam"/>
    <lights><light name="Sun"/></lights>
   </pass>""",
    """   <pass class="default" name="intoA">
    <scenes><scene name="S"/></scenes>
    <camera name="Cam"/>
    <lights><light name="Sun"/></lights>
    <renderTarget name="rtA" fromLibrary="L"/>
   </pass>
   <pass class="default" name="intoB">
    <scenes><scene name="S"/></scenes>
    <camera name="Cam"/>
    <lights><light name="Sun"/></lights>
    <renderTarget name="rtB" fromLibrary="L"/>
   </pass>
   <pass class="quad" name="show">
    <texture name="colA" fromLibrary="L"/>
   </pass>""")


def write(tmp_path: Path, text: str, name: str = "p.xml", **extra: str) -> Path:
    """The project as `name`, and each keyword as a file (`lib__mlib` is lib.mlib)."""
    write_tree(tmp_path, {**{rel.replace("__", "."): body for rel, body in extra.items()}, name: text})
    return tmp_path / name


def pos(text: str, needle: str, delta: int = 0) -> tuple[int, int]:
    i = text.index(needle) + delta
    return text.count("\n", 0, i) + 1, i - text.rfind("\n", 0, i)


def test_validate_good_project(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    write(tmp_path, GOOD)
    rc = main(["validate", "p.xml"])
    out, err = capsys.readouterr()
    assert rc == 0
    assert "ok" in out
    assert out.startswith("p.xml: ok")
    assert "project 'Tiny'" in out and "1 pipeline(s) (main (active)), 1 pass(es)" in out and "0 warning(s)" in out
    assert err == ""


def test_validate_bad_project_prints_located_errors(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    write(tmp_path, BAD_LINES)
    rc = main(["validate", "p.xml"])
    out, err = capsys.readouterr()
    assert rc == 2
    assert out == ""
    assert "Traceback" not in err
    lines = err.splitlines()
    located = [l for l in lines if re.match(r"^p\.xml:\d+:\d+: error: ", l)]
    assert len(located) == 2, err
    fov_line, _ = pos(BAD_LINES, "<FOV")
    assert located[0] == f"p.xml:{fov_line}:6: error: <FOV> value 500 is out of range [0.1, 179.0]"
    line, col = pos(BAD_LINES, 'value="FISH"')
    assert located[1].startswith(f"p.xml:{line}:{col}: error: <TYPE> value 'FISH' is not allowed")
    assert lines[-1] == "2 errors"


def test_validate_absolute_path_and_xml_syntax_error(tmp_path, capsys):
    text = GOOD.replace("</cameras>", "</camerass>")
    path = write(tmp_path, text)
    rc = main(["validate", str(path)])
    out, err = capsys.readouterr()
    assert rc == 2 and out == ""
    line, col = pos(text, "</camerass>")
    assert re.search(rf"p\.xml:{line}:{col}: error: closing tag </camerass> does not match any open element", err)
    assert "Traceback" not in err


def test_validate_lenient_prints_warnings_and_ok(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    text = GOOD.replace('<POSITION x="0" y="0" z="5"/>', '<POSITION x="0" y="0" z="5"/>\n    <ZOOM value="2"/>')
    write(tmp_path, text)
    assert main(["validate", "p.xml"]) == 2
    capsys.readouterr()
    rc = main(["validate", "--lenient", "p.xml"])
    out, err = capsys.readouterr()
    assert rc == 0
    line, col = pos(text, "<ZOOM", 1)
    assert err.startswith(f"p.xml:{line}:{col}: warning: unknown tag <ZOOM> in <camera>")
    assert "ok" in out and "1 warning(s)" in out


def test_validate_strict_refuses_unquoted_values(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    text = GOOD.replace('<POSITION x="0" y="0" z="5"/>', '<POSITION x=0 y=0 z=5/>')
    write(tmp_path, text)
    assert main(["validate", "p.xml"]) == 0
    capsys.readouterr()
    rc = main(["validate", "--strict", "p.xml"])
    _, err = capsys.readouterr()
    assert rc == 2
    line, _ = pos(text, "<POSITION x=0")
    assert re.match(rf"^p\.xml:{line}:\d+: error: not well-formed XML", err), err


def test_validate_missing_project_file(tmp_path, capsys):
    missing = tmp_path / "nowhere" / "project.xml"
    rc = main(["validate", str(missing)])
    out, err = capsys.readouterr()
    assert rc == 2 and out == ""
    assert str(missing) in err
    assert "not found" in err and "Traceback" not in err


def test_validate_directory_instead_of_file(tmp_path, capsys):
    rc = main(["validate", str(tmp_path)])
    _, err = capsys.readouterr()
    assert rc == 2
    assert str(tmp_path) in err and "directory" in err


def test_plan_reports_live_and_skipped_render_target_passes(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    write(tmp_path, THREE_PASSES, rts__mlib=RTS)
    rc = main(["plan", "p.xml"])
    out, err = capsys.readouterr()
    assert rc == 0, err
    assert err == ""
    lines = out.splitlines()
    assert lines[0] == "pipeline 'main': 2 of 3 passes run; final image: output"

    def block(name: str) -> list[str]:
        start = next(i for i, l in enumerate(lines) if re.match(rf"^\s+\d+\. \[(run |skip)\] {name} ", l))
        end = next((i for i in range(start + 1, len(lines)) if re.match(r"^\s+\d+\. \[", lines[i])), len(lines))
        return lines[start:end]

    into_a, into_b, show = block("intoA"), block("intoB"), block("show")
    assert into_a[0].strip() == "1. [run ] intoA (class default, mode RUN_ALWAYS)"
    assert any(l.strip() == "writes: L::colA" for l in into_a)
    assert any(l.strip() == "why: writes L::colA, read by show" for l in into_a)

    assert into_b[0].strip() == "2. [skip] intoB (class default, mode RUN_ALWAYS)"
    assert any(l.strip() == "writes: L::colB, L::depthB" for l in into_b)
    skipped = [l.strip() for l in into_b if l.strip().startswith("skipped:")]
    assert skipped and "nobody reads what it writes (L::colB, L::depthB)" in skipped[0]

    assert show[0].strip() == "3. [run ] show (class quad, mode RUN_ALWAYS)"
    assert any(l.strip() == "reads:  L::colA" for l in show)
    assert any(l.strip() == "why: draws to the output" for l in show)


def test_plan_unknown_pipeline(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    write(tmp_path, GOOD)
    rc = main(["plan", "p.xml", "--pipeline", "nope"])
    _, err = capsys.readouterr()
    assert rc == 2
    assert "pipeline 'nope' is not defined; pipelines: main" in err and "Traceback" not in err


def test_plan_bad_project(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    write(tmp_path, BAD_LINES)
    rc = main(["plan", "p.xml"])
    out, err = capsys.readouterr()
    assert rc == 2 and out == ""
    assert re.search(r"^p\.xml:\d+:\d+: error: <FOV> value 500", err, re.M) and "Traceback" not in err


def test_no_command_is_bad_input(capsys):
    assert main([]) == 2
    out, _ = capsys.readouterr()
    assert "validate" in out


def test_version(capsys):
    assert main(["--version"]) == 0
    assert capsys.readouterr().out.startswith("nauscat ")


def test_the_oneil_fit_check_is_a_study_lint_the_loader_does_not_know(capsys):
    """validate and render run the studies' lints; nauscat.load() alone does not."""
    from nauscat.studies import lints

    project = str(REPO / "projects" / "earth-from-space" / "unity.xml")
    assert main(["validate", project, "-D", "OUTER=11"]) == 0
    err = capsys.readouterr().err
    assert "O'Neil's scale() was fitted" in err and "10 %" in err
    assert err.split(": warning:")[0].endswith("unity.xml:19:5")  # at the fOuterRadius attribute declaration
    plain = nauscat.load(project, defines={"OUTER": 11.0})
    assert not any("scale()" in w.message for w in plain.warnings)
    linted = nauscat.load(project, defines={"OUTER": 11.0}, lints=lints.ALL)
    assert sum("scale()" in w.message for w in linted.warnings) == 1
    fixed = nauscat.load(str(REPO / "projects" / "earth-from-space" / "fixed.xml"), defines={"OUTER": 11.0},
                         lints=lints.ALL)
    assert not any("scale()" in w.message for w in fixed.warnings)  # the fixed variant does not use the fit


def test_comparing_capture_folders_needs_no_opengl(tmp_path):
    """The capture model and the diff are GL-free: comparing two capture folders imports no moderngl."""
    import subprocess
    import sys

    import numpy as np

    from nauscat.captures import Capture, PassCapture, save

    for name, value in (("a", 0.5), ("b", 0.5 + 1e-3)):
        save(Capture([PassCapture("sky", "quad", 0.001, {"sky": np.full((4, 4, 4), value, np.float32)})],
                     {"size": [4, 4], "format": "nauscat-capture-1"}), str(tmp_path / name))
    code = (f"import sys, nauscat\nr = nauscat.compare({str(tmp_path / 'a')!r}, {str(tmp_path / 'b')!r}, "
            "tolerance=1e-2)\nprint(r.exit_code, 'moderngl' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=REPO, timeout=60)
    assert out.stdout.split() == ["0", "False"], out.stderr


def test_a_typo_in_an_option_shows_that_commands_usage(capsys):
    assert main(["validate", "p.xml", "--strcit"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("usage: nauscat validate") and "unrecognized arguments: --strcit" in err


def test_output_into_a_missing_folder_is_made_by_every_command(tmp_path, monkeypatch):
    """One rule for -o: render (like capture, diff, reference) makes the folders it names."""
    monkeypatch.chdir(tmp_path)
    write(tmp_path, GOOD)
    assert main(["render", "p.xml", "-o", "new/deeper/o.png", "--size", "4x4"]) == 0
    assert (tmp_path / "new" / "deeper" / "o.png").is_file()
    assert main(["capture", "p.xml", "-o", "other/cap", "--size", "4x4"]) == 0
    assert (tmp_path / "other" / "cap" / "manifest.json").is_file()


def test_debug_prints_the_traceback_of_an_internal_error_in_the_watched_child(capfd, monkeypatch):
    """NAUSCAT_DEBUG=1 prints the traceback, as the help says, also from the child process that runs
    the command (its exit drops what is raised); without it, one line."""
    from nauscat.cli import commands

    def broken(args, options):
        return 1 // 0

    monkeypatch.setitem(commands.COMMANDS, "validate", broken)
    monkeypatch.setenv("NAUSCAT_DEBUG", "1")
    assert main(["validate", "p.xml"], isolate=True) == 70
    err = capfd.readouterr().err
    assert "Traceback (most recent call last)" in err and "ZeroDivisionError" in err
    monkeypatch.delenv("NAUSCAT_DEBUG")
    assert main(["validate", "p.xml"], isolate=True) == 70
    err = capfd.readouterr().err
    assert "internal error: ZeroDivisionError" in err and "Traceback" not in err
