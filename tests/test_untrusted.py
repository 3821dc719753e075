"""A project is untrusted input (issue 13): each attack a hostile project or capture can make, tried as
a hostile user would, through the command line in its own process (as a user runs it) and through
the API. Nothing may disclose a file outside the project or the environment, run code without
consent, hang, exhaust memory, or end in an internal error."""
from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

import nauscat
from nauscat.cli import main
from tests.conftest import QUAD_VS, REPO

SECRET = "nauscat-test-secret-6f1c2a"
FS = "#version 330\nout vec4 c;\nvoid main() { c = vec4(0.5); }\n"


def quad_project(write_files, frag=FS, extra_lib="", pass_extra="", assets="", name="p", files=None):
    """A one-quad project under proj/ whose material draws `frag`."""
    texts = {
        f"proj/{name}.xml": f"""<?xml version="1.0"?>
<project name="q" width="8" height="8">
 <assets>{assets}<materialLibs><materialLib filename="lib.mlib"/></materialLibs></assets>
 <pipelines><pipeline name="main"><pass class="quad" name="show">{pass_extra}
  <material name="m" fromLibrary="L"/></pass></pipeline></pipelines>
</project>""",
        "proj/lib.mlib": f"""<?xml version="1.0"?>
<materialLib name="L">{extra_lib}
 <shaders><shader name="s" vs="q.vert" ps="f.frag"/></shaders>
 <materials><material name="m"><shader name="s"/></material></materials>
</materialLib>""",
        "proj/q.vert": QUAD_VS, "proj/f.frag": frag}
    texts.update(files or {})
    root = write_files(texts)
    return root / "proj" / f"{name}.xml"


def cli(*args, timeout=60, env=None, cwd=None):
    """nauscat as a user runs it: its own process, the watcher included."""
    full_env = dict(os.environ, **(env or {}))
    return subprocess.run([sys.executable, "-m", "nauscat", *map(str, args)], capture_output=True, text=True,
                          timeout=timeout, cwd=cwd or REPO, env=full_env)


def assert_clean_refusal(r, code=2):
    assert r.returncode == code, (r.returncode, r.stdout, r.stderr)
    assert "Traceback" not in r.stderr and "internal error" not in r.stderr


# ------------------------------------------------------------------------------- 1. disclosure
@pytest.mark.parametrize("target", ["/proc/self/environ", "../../../../../../../../etc/passwd"])
def test_includes_outside_the_project_are_errors_that_disclose_nothing(write_files, tmp_path, target):
    frag = f'#version 330\n#include "{target}"\nout vec4 c;\nvoid main() {{ c = vec4(1); }}\n'
    project = quad_project(write_files, frag)
    out = tmp_path / "o.png"
    for args in (["render", project, "-o", out], ["render", project, "-o", out, "--strict"],
                 ["capture", project, "-o", tmp_path / "cap"], ["diff", project, project]):
        r = cli(*args, env={"NAUSCAT_SECRET_TOKEN": SECRET})
        assert_clean_refusal(r, 4 if args[0] == "diff" else 2)
        assert SECRET not in r.stdout + r.stderr and "root:" not in r.stderr  # neither the env nor passwd
        assert "leads outside the project's folder" in r.stderr and "f.frag:2:1" in r.stderr
        assert "--allow-outside" in r.stderr
    assert not out.exists() and not (tmp_path / "cap").exists()


def test_a_shader_outside_the_project_is_never_read(write_files, tmp_path):
    """An outside shader is an error before it is opened: neither its text nor its size is shown;
    allowed by the user (--allow-outside), it is read and its compile error quoted like any."""
    outside = tmp_path / "elsewhere"
    outside.mkdir()
    (outside / "bad.frag").write_text(f"#version 330\nout vec4 c;\nvoid main() {{ c = {SECRET}; }}\n")
    project = quad_project(write_files, FS)
    lib = project.parent / "lib.mlib"
    lib.write_text(lib.read_text().replace('ps="f.frag"', f'ps="{outside / "bad.frag"}"'))
    for mode in ([], ["--lenient"], ["--strict"]):
        r = cli("render", project, "-o", tmp_path / "o.png", *mode)
        assert_clean_refusal(r)
        assert "lib.mlib:3:" in r.stderr and "leads outside the project's folder" in r.stderr
        assert SECRET not in r.stderr and "bytes" not in r.stderr and "bad.frag:3" not in r.stderr
    r = cli("render", project, "-o", tmp_path / "o.png", "--allow-outside", outside)
    assert "bad.frag:3" in r.stderr and SECRET in r.stderr  # the user allowed that folder: read like any


# ------------------------------------------------------------------------------- 2. consent
SCRIPT_PASS = '<preScript file="s.py" script="go"/>'


def test_scripts_run_only_with_consent(write_files, tmp_path):
    marker = tmp_path / "ran"
    script = f"def go():\n    open({str(marker)!r}, 'w').write('x')\n"
    project = quad_project(write_files, pass_extra=SCRIPT_PASS, files={"proj/s.py": script})
    for args in (["render", project, "-o", tmp_path / "o.png"], ["capture", project, "-o", tmp_path / "c"],
                 ["diff", project, project]):
        r = cli(*args)
        assert_clean_refusal(r, 4 if args[0] == "diff" else 2)
        assert "--allow-scripts" in r.stderr and "p.xml:4:67" in r.stderr  # located at the first script element
        assert not marker.exists()
    for command in ("validate", "plan"):
        r = cli(command, project)
        assert r.returncode == 0 and "this project runs scripts: s.py:go (pre)" in r.stdout
    assert cli("render", project, "-o", tmp_path / "o.png", "--allow-scripts").returncode == 0 and marker.exists()
    with pytest.raises(nauscat.LoadError, match="allow_scripts=True"):
        nauscat.Runtime(nauscat.load(str(project)), size=(4, 4))


@pytest.mark.parametrize("body", ["raise SystemExit(0)", "raise KeyboardInterrupt", "import sys; sys.exit(0)"])
def test_a_script_cannot_end_nauscat_silently(write_files, tmp_path, body):
    project = quad_project(write_files, pass_extra=SCRIPT_PASS, files={"proj/s.py": f"def go():\n    {body}\n"})
    out = tmp_path / "o.png"
    r = cli("render", project, "-o", out, "--allow-scripts")
    assert_clean_refusal(r)
    assert "s.py:2:" in r.stderr and "in script 'go'" in r.stderr and not out.exists()


# ------------------------------------------------------------------------------- 3, 4. paths and FIFOs
def fifo(path: Path) -> Path:
    os.mkfifo(path)
    return path


def obj_project(write_files, obj_text: str, folder: bool = False):
    scene = '<folder name="models"/>' if folder else '<file name="m.obj"/>'
    return write_files({
        "proj/p.xml": f"""<?xml version="1.0"?>
<project name="o" width="8" height="8"><assets>
 <scenes><scene name="S">{scene}</scene></scenes>
 <cameras><camera name="C"><POSITION x="0" y="0" z="3"/><VIEW x="0" y="0" z="-1"/></camera></cameras>
 <lights><light name="L"><DIRECTION x="0" y="0" z="-1"/></light></lights></assets>
 <pipelines><pipeline name="main"><pass class="default" name="draw"><scenes><scene name="S"/></scenes>
  <camera name="C"/><lights><light name="L"/></lights></pass></pipeline></pipelines></project>""",
        ("proj/models/m.obj" if folder else "proj/m.obj"): obj_text}) / "proj" / "p.xml"


def test_fifos_and_devices_never_hang(write_files, tmp_path):
    """A FIFO where a project names a file is refused at once (each run is bounded by a timeout)."""
    tri = "v 0 0 0\nv 1 0 0\nv 0 1 0\n"
    cases = []
    # mtllib and map_Kd naming FIFOs
    p1 = obj_project(write_files, f"mtllib pipe.mtl\n{tri}usemtl a\nf 1 2 3\n")
    fifo(p1.parent / "pipe.mtl")
    cases.append(["render", p1, "-o", tmp_path / "a.png"])
    # an #include naming a FIFO
    p2 = quad_project(write_files, '#version 330\n#include "pipe.glsl"\nout vec4 c;\nvoid main() { c = vec4(1); }\n',
                      name="inc")
    fifo(p2.parent / "pipe.glsl")
    cases.append(["render", p2, "-o", tmp_path / "b.png"])
    # a <folder> holding a FIFO named like a model
    p3 = obj_project(write_files, f"{tri}f 1 2 3\n", folder=True)
    fifo(p3.parent / "models" / "z.obj")
    cases.append(["render", p3, "-o", tmp_path / "c.png"])
    # a project file that is a device, a --map that is a FIFO, a capture whose array is a FIFO
    cases.append(["validate", "/dev/zero"])
    cap = tmp_path / "cap"
    assert cli("capture", REPO / "projects" / "demo" / "earth.xml", "-o", cap, "--size", "8x8",
               "-D", "RT_WIDTH=8", "-D", "RT_HEIGHT=8").returncode == 0
    manifest = json.loads((cap / "manifest.json").read_text())
    npy = cap / manifest["passes"][0]["outputs"][0]["npy"]
    npy.unlink()
    fifo(npy)
    cases.append(["diff", cap, cap])
    cases.append(["diff", cap, cap, "--map", fifo(tmp_path / "map.json")])
    for args in cases:
        t0 = time.monotonic()
        r = cli(*args, timeout=30)
        assert time.monotonic() - t0 < 20, args
        assert r.returncode in (0, 2, 4) and "Traceback" not in r.stderr and "internal error" not in r.stderr, \
            (args, r.stderr)
        if args[0] in ("validate", "diff"):
            assert r.returncode != 0 and ("FIFO" in r.stderr or "not a regular file" in r.stderr
                                          or "device" in r.stderr), (args, r.stderr)


def test_a_manifest_cannot_lead_outside_its_folder(tmp_path):
    cap = tmp_path / "cap"
    assert main(["capture", str(REPO / "projects" / "demo" / "earth.xml"), "-o", str(cap), "--size", "8x8",
                 "-D", "RT_WIDTH=8", "-D", "RT_HEIGHT=8"]) == 0
    outside = tmp_path / "outside.npy"
    np.save(outside, np.full((8, 8, 4), 7.0, np.float32))
    manifest = json.loads((cap / "manifest.json").read_text())
    manifest["passes"][0]["outputs"][0]["npy"] = "../outside.npy"
    (cap / "manifest.json").write_text(json.dumps(manifest))
    r = cli("diff", cap, cap, "-o", tmp_path / "report")
    assert_clean_refusal(r, 4)
    assert "leads outside the capture folder" in r.stderr and not (tmp_path / "report").exists()
    manifest["passes"][0]["outputs"][0]["npy"] = "../../../../../../etc/hostname"
    (cap / "manifest.json").write_text(json.dumps(manifest))
    r = cli("diff", cap, cap)
    assert_clean_refusal(r, 4)
    assert "leads outside the capture folder" in r.stderr


def test_nan_tolerances_are_bad_input(tmp_path):
    demo = REPO / "projects" / "demo" / "earth.xml"
    for bad in ("nan", "inf", "sky=nan", "-1"):
        r = cli("diff", demo, demo, "--tolerance", bad)
        assert r.returncode == 2 and "finite number" in r.stderr
    cap = tmp_path / "cap"
    assert main(["capture", str(demo), "-o", str(cap), "--size", "8x8", "-D", "RT_WIDTH=8", "-D", "RT_HEIGHT=8"]) == 0
    manifest = json.loads((cap / "manifest.json").read_text())
    manifest["tolerances"] = {"scatter": {"fail": float("nan")}}
    (cap / "manifest.json").write_text(json.dumps(manifest))  # json writes NaN; Python reads it back
    r = cli("diff", cap, cap)
    assert r.returncode == 4 and "not a finite number" in r.stderr


# ------------------------------------------------------------------------------- 5. memory
def png_bomb(path: Path, side: int) -> Path:
    """A PNG of side x side black pixels, a few hundred KB on disk."""
    from PIL import Image

    Image.new("L", (side, side)).save(path, optimize=True)
    return path


def test_image_textures_count_against_the_memory_limit_from_their_header(write_files, tmp_path):
    project = quad_project(write_files, extra_lib='<textures><texture name="big" filename="big.png"/></textures>')
    lib = project.parent / "lib.mlib"
    lib.write_text(lib.read_text().replace('<material name="m">', '<material name="m"><textures>'
                                           '<texture name="big" UNIT="0"/></textures>'))
    png_bomb(project.parent / "big.png", 12000)
    assert (project.parent / "big.png").stat().st_size < 2_000_000
    t0 = time.monotonic()
    r = cli("render", project, "-o", tmp_path / "o.png", env={"NAUSCAT_MAX_MEMORY": str(100 * 2 ** 20)})
    assert_clean_refusal(r)
    assert "12000x12000" in r.stderr and "over the 100 MiB limit" in r.stderr and "lib.mlib:" in r.stderr
    assert time.monotonic() - t0 < 15  # refused from the header, not decoded


def test_empty_textures_count_against_the_memory_limit(write_files, tmp_path):
    textures = "".join(f'<texture name="t{i}"><WIDTH value="4096"/><HEIGHT value="4096"/>'
                       '<INTERNAL_FORMAT value="RGBA32F"/></texture>' for i in range(2))
    project = quad_project(write_files, extra_lib=f"<textures>{textures}</textures>")
    lib = project.parent / "lib.mlib"
    lib.write_text(lib.read_text().replace('<material name="m">', '<material name="m"><textures>'
                                           '<texture name="t0" UNIT="0"/><texture name="t1" UNIT="1"/></textures>'))
    r = cli("render", project, "-o", tmp_path / "o.png", env={"NAUSCAT_MAX_MEMORY": str(100 * 2 ** 20)})
    assert_clean_refusal(r)
    assert "texture 't" in r.stderr and "over the 100 MiB limit" in r.stderr


def test_diff_inputs_are_checked_from_their_header(tmp_path):
    """Two sparse 6000x6000x4 float32 arrays (tiny on disk) would take gigabytes to compare."""
    for name in ("a", "b"):
        arr = np.lib.format.open_memmap(tmp_path / f"{name}.npy", mode="w+", dtype=np.float32, shape=(6000, 6000, 4))
        del arr
    r = cli("diff", tmp_path / "a.npy", tmp_path / "b.npy", env={"NAUSCAT_MAX_MEMORY": str(256 * 2 ** 20)})
    assert_clean_refusal(r, 4)
    assert "nothing was read" in r.stderr and "6000x6000x4" in r.stderr


@pytest.mark.parametrize("dtype,shape", [("complex64", (4, 4, 3)), ("U3", (4, 4, 3)), ("datetime64[s]", (4, 4, 3)),
                                         ([("a", "f4"), ("b", "i4")], (4, 4)), ("f4", (4,)), ("f4", (2, 2, 2, 2))])
def test_diff_inputs_that_are_not_images_are_refused(tmp_path, dtype, shape):
    np.save(tmp_path / "x.npy", np.zeros(shape, dtype=dtype))
    r = cli("diff", tmp_path / "x.npy", tmp_path / "x.npy")
    assert_clean_refusal(r, 4)
    assert "image array" in r.stderr and "Warning" not in r.stderr


def test_a_macro_bomb_is_refused_before_the_driver_sees_it(write_files, tmp_path):
    defines = "".join(f"#define A{i} A{i - 1} A{i - 1}\n" for i in range(1, 40))
    frag = f"#version 330\n#define A0 1.0\n{defines}out vec4 c;\nvoid main() {{ float x = A39; c = vec4(x); }}\n"
    assert len(frag) < 1200
    project = quad_project(write_files, frag)
    r = cli("render", project, "-o", tmp_path / "o.png", timeout=60)
    assert_clean_refusal(r)
    assert "macro bomb" in r.stderr and "f.frag:43:" in r.stderr


# ------------------------------------------------------------------------------- 6. time
def heavy_project(write_files):
    frag = ("#version 330\nout vec4 c;\nvoid main() { float x = gl_FragCoord.x;\n"
            "  for (int i = 0; i < 60000; i++) { x = sin(x) * 1.0001 + cos(x * 0.5); }\n  c = vec4(x); }\n")
    project = quad_project(write_files, frag)
    project.write_text(project.read_text().replace('width="8" height="8"', 'width="512" height="512"'))
    return project


def test_ctrl_c_ends_a_long_draw_within_a_second(write_files, tmp_path):
    project = heavy_project(write_files)
    out = tmp_path / "o.png"
    proc = subprocess.Popen([sys.executable, "-m", "nauscat", "render", str(project), "-o", str(out)], cwd=REPO,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),  # as a terminal
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    time.sleep(3.0)  # well into the draw (which takes a minute on llvmpipe)
    t0 = time.monotonic()
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=30)
    assert time.monotonic() - t0 < 1.0 and proc.returncode == 130 and "interrupted" in err
    assert not out.exists() and not [p for p in tmp_path.iterdir() if "nauscat" in p.name]


def test_timeout_ends_a_run_with_a_message(write_files, tmp_path):
    project = heavy_project(write_files)
    t0 = time.monotonic()
    r = cli("render", project, "-o", tmp_path / "o.png", "--timeout", "2")
    assert r.returncode == 124 and "timed out after 2 s" in r.stderr and time.monotonic() - t0 < 10
    assert not (tmp_path / "o.png").exists()


# ------------------------------------------------------------------------------- 7, 8. results that lie
def test_a_failed_capture_leaves_the_previous_one(tmp_path, monkeypatch):
    demo = str(REPO / "projects" / "demo" / "earth.xml")
    small = ["--size", "8x8", "-D", "RT_WIDTH=8", "-D", "RT_HEIGHT=8"]
    cap = tmp_path / "cap"
    assert main(["capture", demo, "-o", str(cap), *small]) == 0
    before = sorted(p.name for p in cap.rglob("*"))
    import errno

    def full(*_a, **_k):
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(np, "save", full)
    assert main(["capture", demo, "-o", str(cap), *small]) == 2  # a located message, not an internal error
    assert sorted(p.name for p in cap.rglob("*")) == before
    assert [p.name for p in tmp_path.iterdir()] == ["cap"]  # no partial folder beside it


def test_an_output_path_that_is_a_folder_is_bad_input(tmp_path, capsys):
    folder = tmp_path / "x.png"
    folder.mkdir()
    demo = str(REPO / "projects" / "demo" / "earth.xml")
    assert main(["render", demo, "-o", str(folder), "--size", "8x8", "-D", "RT_WIDTH=8", "-D", "RT_HEIGHT=8"]) == 2
    assert "is a directory" in capsys.readouterr().err


# ------------------------------------------------------------------------------- 9. smaller
def test_control_characters_are_escaped_in_messages(write_files, tmp_path):
    evil = "\x1b[2J\x07\u202e"
    project = quad_project(write_files)
    project.write_text(project.read_text().replace('<material name="m"', f'<material name="m{evil}"'))
    r = cli("validate", project)
    assert r.returncode == 2 and "material 'L::m" in r.stderr
    out = r.stderr + r.stdout
    assert "\x1b" not in out and "\x07" not in out and "\u202e" not in out
    assert "m\\x1b[2J\\x07\\u202e" in out  # shown, escaped


def test_the_plan_is_linear_in_the_number_of_passes(tmp_path):
    """Not a timing test: the plan's work (function calls) for 2000 passes is about twice that for
    1000, where the old plan's quadratic propagation made it four times."""
    import cProfile
    import pstats

    calls = []
    for n in (1000, 2000):
        passes = "".join(f'<pass class="quad" name="p{i}"><renderTarget name="rt{i % 2}" fromLibrary="L"/>'
                         f'<texture name="c{(i + 1) % 2}" fromLibrary="L"/></pass>' for i in range(n))
        (tmp_path / "m.mlib").write_text('<?xml version="1.0"?><materialLib name="L"><renderTargets>' + "".join(
            f'<renderTarget name="rt{k}"><SIZE width="4" height="4"/><colors><color name="c{k}" '
            'internalFormat="RGBA"/></colors></renderTarget>' for k in range(2)) + "</renderTargets></materialLib>")
        (tmp_path / "m.xml").write_text(
            '<?xml version="1.0"?><project name="m"><assets><materialLibs><materialLib filename="m.mlib"/>'
            f'</materialLibs></assets><pipelines><pipeline name="p">{passes}<pass class="quad" name="out">'
            '<texture name="c0" fromLibrary="L"/></pass></pipeline></pipelines></project>')
        project = nauscat.load(str(tmp_path / "m.xml"))
        prof = cProfile.Profile()
        prof.enable()
        plan = nauscat.make_plan(project)
        prof.disable()
        assert len(plan.live) == n + 1
        calls.append(pstats.Stats(prof).total_calls)
    assert calls[1] / calls[0] < 2.2, calls
