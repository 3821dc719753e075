"""Confinement that holds (issue 25): no file outside the project is read or quoted, no script outruns
its bound, and a nauscat that ends, however it ends, leaves nothing running."""
from __future__ import annotations

import os
import signal
import subprocess
import sys
import time

import pytest

from nauscat.lifetime import alive, children
from tests.conftest import REPO
from tests.test_untrusted import assert_clean_refusal, cli, heavy_project, quad_project

SECRET = "nauscat-confine-secret-2b7d"


# ------------------------------------------------------------------------------- 6. process hygiene
@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGKILL])
def test_the_worker_ends_within_a_second_of_its_parent(write_files, tmp_path, sig):
    project = heavy_project(write_files)
    out = tmp_path / "o.png"
    proc = subprocess.Popen([sys.executable, "-m", "nauscat", "render", str(project), "-o", str(out)], cwd=REPO,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 20
    while not children(proc.pid) and time.monotonic() < deadline:
        time.sleep(0.05)
    (worker,) = children(proc.pid)
    time.sleep(1.5)  # into the draw
    t0 = time.monotonic()
    proc.send_signal(sig)
    _, err = proc.communicate(timeout=30)
    while alive(worker) and time.monotonic() - t0 < 5:
        time.sleep(0.02)
    assert not alive(worker) and time.monotonic() - t0 < 1.0
    assert proc.returncode == (143 if sig == signal.SIGTERM else -9)
    if sig == signal.SIGTERM:
        assert "terminated by signal 15" in err
    assert not out.exists() and not [p for p in tmp_path.iterdir() if "nauscat" in p.name]


def test_validate_and_plan_take_a_timeout(write_files):
    project = quad_project(write_files)
    for command in ("validate", "plan"):
        r = cli(command, project, "--timeout", "30")
        assert r.returncode == 0, r.stderr
    r = cli("validate", project, "--timeout", "-1")
    assert_clean_refusal(r)


POOL_SCRIPT = """
import concurrent.futures as cf, multiprocessing as mp, os, sys, time
from nauscat.studies.common import worker_init
if __name__ == "__main__":
    with cf.ProcessPoolExecutor(max_workers=2, mp_context=mp.get_context("spawn"), initializer=worker_init,
                                initargs=(1, os.getpid())) as pool:
        futures = [pool.submit(time.sleep, 600) for _ in range(2)]
        print("ready", flush=True)
        cf.wait(futures)
"""


REFERENCE_POOL = POOL_SCRIPT.replace("from nauscat.studies.common import worker_init",
                                    "from nauscat.lifetime import pool_worker_init as worker_init").replace(
    "initargs=(1, os.getpid())", "initargs=(os.getpid(),)")


@pytest.mark.parametrize("sig,script", [(signal.SIGTERM, POOL_SCRIPT), (signal.SIGKILL, POOL_SCRIPT),
                                        (signal.SIGINT, POOL_SCRIPT), (signal.SIGKILL, REFERENCE_POOL)],
                         ids=["bench-SIGTERM", "bench-SIGKILL", "bench-SIGINT", "reference-SIGKILL"])
def test_a_studys_pool_workers_end_with_their_parent(tmp_path, sig, script):
    """The studies' pools (bench, stability, --error-budget, reference) start their workers with
    worker_init: killed, terminated or interrupted, the parent leaves no worker and no resource
    tracker running (issue 26, part 5)."""
    path = tmp_path / "pool.py"
    path.write_text(script)
    proc = subprocess.Popen([sys.executable, str(path)], cwd=REPO, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True, env=dict(os.environ, PYTHONPATH=str(REPO)))
    assert proc.stdout.readline().strip() == "ready"
    deadline = time.monotonic() + 30
    while len(children(proc.pid)) < 3 and time.monotonic() < deadline:  # two workers and the tracker
        time.sleep(0.05)
    time.sleep(1.0)  # the workers are in their task
    spawned = children(proc.pid)
    assert len(spawned) >= 2
    t0 = time.monotonic()
    proc.send_signal(sig)
    try:
        proc.wait(timeout=5)
    except subprocess.TimeoutExpired:  # SIGINT: the pool waits for its tasks; the parent is then killed
        proc.kill()
        proc.wait()
        t0 = time.monotonic()
    while any(alive(p) for p in spawned) and time.monotonic() - t0 < 5:
        time.sleep(0.02)
    left = [p for p in spawned if alive(p)]
    assert not left and time.monotonic() - t0 < 1.0, left


# ------------------------------------------------------------------------------- 8. npy headers
def npy_with_header(path, shape, data_bytes=64, descr="<f4"):
    """A .npy file whose header claims `shape`, followed by `data_bytes` bytes."""
    import numpy as np

    with open(path, "wb") as fh:
        np.lib.format.write_array_header_1_0(fh, {"descr": descr, "fortran_order": False, "shape": shape})
        fh.write(b"\0" * data_bytes)


@pytest.mark.parametrize("shape", [(2, 2 ** 63 - 1), (2 ** 62, 4), (2 ** 40, 2 ** 40, 4), (3, -2), (7, 9, 3)])
def test_npy_shapes_that_overflow_are_refused_before_reading(tmp_path, shape):
    """(2, 2**63-1) once wrapped to a small count and read 1.5 GB under a 256 MiB limit; others were
    internal errors (issue 25, part 8). Every size is a Python integer now, checked against the file."""
    a = tmp_path / "a.npy"
    npy_with_header(a, shape)
    r = cli("diff", a, a, env={"NAUSCAT_MAX_MEMORY": str(256 << 20)})
    assert_clean_refusal(r, code=4)  # diff's input error
    assert "a.npy" in r.stderr
    assert ("truncated" in r.stderr or "over the" in r.stderr or "no empty axis" in r.stderr), r.stderr


# ------------------------------------------------------------------------------- 7, 10. preprocessing
def test_an_include_diamond_is_bounded_in_its_expanded_size(write_files, tmp_path):
    """26 levels of a file including the next one twice, unguarded: 2**26 copies. It once ran past
    100 s while memory grew; the expansion is bounded (MAX_EXPANDED_BYTES) and refused, located."""
    files = {f"proj/i{k}.glsl": f'#include "i{k + 1}.glsl"\n#include "i{k + 1}.glsl"\n' for k in range(26)}
    files["proj/i26.glsl"] = "float f26() { return 1.0; }\n"
    frag = '#version 330\n#include "i0.glsl"\nout vec4 c;\nvoid main() { c = vec4(0.5); }\n'
    project = quad_project(write_files, frag, files=files)
    t0 = time.monotonic()
    r = cli("render", project, "-o", tmp_path / "o.png")
    assert_clean_refusal(r)
    assert time.monotonic() - t0 < 20
    assert "#include expansion" in r.stderr and "passes 4 MiB" in r.stderr and ".glsl:" in r.stderr


def test_a_line_directive_cannot_redirect_an_error(write_files, tmp_path):
    frag = "#version 330\n#line 900 7\nout vec4 c;\nvoid main() { c = nonsense; }\n"
    r = cli("render", quad_project(write_files, frag), "-o", tmp_path / "o.png")
    assert_clean_refusal(r)
    assert "f.frag:4:19: error" in r.stderr and ":900:" not in r.stderr
    good = quad_project(write_files, "#version 330\n#line 900 7\nout vec4 c;\nvoid main() { c = vec4(0.5); }\n",
                        name="good")
    r = cli("render", good, "-o", tmp_path / "o.png")
    assert r.returncode == 0 and "f.frag:2:1: warning: #line is not passed to the compiler" in r.stderr


def test_a_newline_in_a_file_name_cannot_forge_a_diagnostic(write_files, tmp_path):
    forged = "x.frag\nproj/p.xml:1:1: error: forged"
    project = quad_project(write_files)
    lib = project.parent / "lib.mlib"
    lib.write_text(lib.read_text().replace('ps="f.frag"', 'ps="x.frag&#10;proj/p.xml:1:1: error: forged"'))
    r = cli("render", project, "-o", tmp_path / "o.png")
    assert_clean_refusal(r)
    assert forged not in r.stderr and "x.frag\\nproj" in r.stderr
    assert not [line for line in r.stderr.splitlines() if line.startswith("proj/p.xml:1:1")]


# ------------------------------------------------------------------------------- 5. Lua bounds
def lua_run(write_files, runtime_factory, body: str):
    """Render one frame of a project whose preScript `go` (in s.lua) is `body`; the ScriptError and
    the seconds it took."""
    from nauscat.render.scripting.scripts import ScriptError
    from tests.test_lua import make, pre

    _, rt = make(write_files, runtime_factory, f"\ngo = function()\n{body}\nend\n", pre("go"))
    t0 = time.monotonic()
    with pytest.raises(ScriptError) as info:
        rt.render(1)
    return info.value, time.monotonic() - t0, rt


@pytest.fixture
def short_bound(monkeypatch):
    from nauscat.render.scripting import lua as lua_bridge

    monkeypatch.setattr(lua_bridge, "MAX_SECONDS", 0.3)


SLY_LOOPS = {
    "coroutine under pcall": "  while true do pcall(coroutine.resume, coroutine.create(function() while true do end end)) end",
    "wrap under pcall": "  local f = coroutine.wrap(function() while true do end end)\n  while true do pcall(f) end",
    "nested pcall": "  while true do pcall(pcall, function() while true do end end) end",
    "xpcall with a looping handler": "  while true do xpcall(function() while true do end end, "
                                     "function() while true do end end) end",
}


@pytest.mark.parametrize("body", SLY_LOOPS.values(), ids=SLY_LOOPS.keys())
def test_script_loops_cannot_escape_the_time_bound(write_files, runtime_factory, short_bound, body):
    """Issue 25 part 5: a loop in a coroutine resumed under pcall ran for minutes."""
    error, seconds, _ = lua_run(write_files, runtime_factory, body)
    assert "ran longer than 0.3 s of CPU" in str(error) and seconds < 3
    where = error.diagnostics[0].location
    assert where.path.endswith("s.lua") and where.line_col[0] in (2, 3)  # the body (write_files drops line 1)


def test_finalizers_are_refused(write_files, runtime_factory):
    """__gc ran outside the guarded call: at a collection, and at release() + gc.collect() through
    the API, where it hung and ignored Ctrl-C. A metatable with __gc is refused, located."""
    import gc

    error, seconds, rt = lua_run(write_files, runtime_factory,
                                 "  setmetatable({}, {__gc = function() while true do end end})")
    assert "__gc (a finalizer) is not offered to scripts" in str(error)
    assert error.diagnostics[0].location.line_col[0] == 2  # (write_files drops the leading newline)
    t0 = time.monotonic()
    rt.release()
    gc.collect()
    assert time.monotonic() - t0 < 2


def test_pathological_patterns_are_refused_before_they_run(write_files, runtime_factory):
    error, seconds, _ = lua_run(write_files, runtime_factory,
                                '  local s = string.rep("a", 20000)\n  local at = s:find(".-.-.-.-x")')
    assert "string.find: the pattern '.-.-.-.-x' may take more than 1e+08 steps" in str(error) and seconds < 3
    assert error.diagnostics[0].location.line_col[0] == 3


def test_patterns_of_real_scripts_still_match(write_files, runtime_factory):
    """The bound counts the runs a class can match: a key = value line of 10 kB is cheap (unless the
    value is one 10 kB word, which %w+ could backtrack over)."""
    from tests.test_lua import make, pre

    body = ('  local line = "  speed = " .. string.rep("9,", 5000) .. "  "\n'
            '  local k, v = line:match("^%s*(%w+)%s*=%s*(.-)%s*$")\n'
            '  local n = 0\n  for w in string.gmatch("a b c", "%a+") do n = n + 1 end\n'
            '  local t = string.gsub("x.y", "%.", "/")\n'
            '  setAttr("RENDERER", "CURRENT", "step", 0, {#v + n + (k == "speed" and 0.5 or 0) + #t})')
    _, rt = make(write_files, runtime_factory, f"\ngo = function()\n{body}\nend\n", pre("go"))
    rt.render(1)
    assert rt._script_host.api.getAttr("RENDERER", "CURRENT", "step", 0) == pytest.approx(10000 + 3 + 0.5 + 3)


def test_print_is_bounded_in_bytes(write_files, runtime_factory):
    """5 MB x 200 prints once reached 1.5 GB of memory and 1 GB on stderr."""
    error, seconds, rt = lua_run(write_files, runtime_factory,
                                 '  local s = string.rep("x", 5 * 1024 * 1024)\n  for i = 1, 200 do print(s) end')
    assert "print: the scripts printed more than 1024 KiB in all" in str(error) and seconds < 3
    assert error.diagnostics[0].location.line_col[0] == 3


# ------------------------------------------------------------------------------- 2, 9. models
TRI_GLTF = {"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
            "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
            "buffers": [{"uri": "tri.bin", "byteLength": 36}],
            "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36}],
            "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
                           "max": [1, 1, 0], "min": [0, 0, 0]}]}
TRI_BIN = bytes().join(__import__("struct").pack("<3f", *v) for v in ((0, 0, 0), (1, 0, 0), (0, 1, 0)))


def model_reader(root):
    """A project's model reader: nauscat's one file-opening path with the project-folder rule."""
    from nauscat.files import Access

    access = Access(str(root))
    return lambda path, what: access.read(path, f"{what} file")


def gltf(folder, uri):
    import json

    doc = json.loads(json.dumps(TRI_GLTF))
    doc["buffers"][0]["uri"] = uri
    (folder / "tri.gltf").write_text(json.dumps(doc))
    return folder / "tri.gltf"


def test_a_gltf_reads_its_buffer_beside_it(tmp_path):
    from nauscat.geometry.models import load_model

    (tmp_path / "tri.bin").write_bytes(TRI_BIN)
    meshes, _ = load_model(str(gltf(tmp_path, "tri.bin")), model_reader(tmp_path))
    assert len(meshes) == 1 and meshes[0].attributes["position"][:, :3].max() == 1.0


@pytest.mark.parametrize("where", ["outside", "fifo", "link"])
def test_a_gltf_buffer_goes_through_the_access_rule(tmp_path, where):
    """Its URI once made Assimp read any file with no warning, or block on a FIFO."""
    from nauscat.errors import LoadError
    from nauscat.geometry.models import load_model

    project = tmp_path / "proj"
    project.mkdir()
    secret = tmp_path / "x.bin"
    secret.write_bytes(TRI_BIN)
    uri = {"outside": "../../../../../../../.." + str(secret), "fifo": "pipe.bin", "link": "link.bin"}[where]
    os.mkfifo(project / "pipe.bin")
    os.symlink(secret, project / "link.bin")
    t0 = time.monotonic()
    with pytest.raises(LoadError) as info:
        load_model(str(gltf(project, uri)), model_reader(project))
    assert time.monotonic() - t0 < 10
    text = str(info.value)
    assert ("leads outside the project's folder" in text) if where != "fifo" else ("FIFO" in text), text


PLY_BAD_INDEX = ("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                 "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n"
                 "3 0 1 99999999\n")


def test_a_model_that_crashes_assimp_is_a_located_error(tmp_path):
    """A PLY face index past the vertices segfaulted Assimp, and with it the caller's process."""
    from nauscat.errors import LoadError
    from nauscat.geometry.models import load_model

    (tmp_path / "bad.ply").write_text(PLY_BAD_INDEX)
    with pytest.raises(LoadError) as info:
        load_model(str(tmp_path / "bad.ply"), model_reader(tmp_path))
    (error,) = info.value.errors
    assert error.location.path.endswith("bad.ply")
    assert "Assimp crashed" in error.message or "past its 3 vertices" in error.message or "Assimp:" in error.message


# ------------------------------------------------------------------------------- 3. messages
def test_a_buffer_data_file_that_fails_to_parse_is_not_quoted_at_length(write_files, tmp_path):
    """Its raw bytes were quoted whole (pointed at /proc/self/environ: the environment). Outside the
    folder it is not read at all; inside, the message names the number and shows 24 characters."""
    lib = ('<buffers><buffer name="b"><SIZE value="16"/><structure><field value="FLOAT"/></structure>'
           '<file name="data.txt"/></buffer></buffers>')
    mat = '<buffers><buffer name="b"><TYPE value="SHADER_STORAGE"/><BINDING_POINT value="1"/></buffer></buffers>'
    project = quad_project(write_files, extra_lib=lib, files={"proj/data.txt": "1 2 " + SECRET * 100 + " 4\n"})
    lib_file = project.parent / "lib.mlib"
    lib_file.write_text(lib_file.read_text().replace('<shader name="s"/></material>', f'<shader name="s"/>{mat}</material>'))
    r = cli("render", project, "-o", tmp_path / "o.png")
    assert_clean_refusal(r)
    assert "number 3" in r.stderr and SECRET * 2 not in r.stderr and SECRET[:24] in r.stderr
    lib_file.write_text(lib_file.read_text().replace('"data.txt"', '"/proc/self/environ"'))
    r = cli("render", project, "-o", tmp_path / "o.png", env={"NAUSCAT_SECRET": SECRET})
    assert_clean_refusal(r)
    assert "leads outside the project's folder" in r.stderr and SECRET not in r.stderr and "bytes" not in r.stderr


# ------------------------------------------------------------------------------- 1, 4. files
@pytest.mark.parametrize("mode", [[], ["--lenient"], ["--strict"]])
def test_a_link_inside_the_folder_to_an_outside_file_is_refused(write_files, tmp_path, mode):
    """A symbolic link is resolved and checked like the path itself, in every mode."""
    secret = tmp_path / "secret.frag"
    secret.write_text(f"#version 330\nout vec4 c;\nvoid main() {{ c = vec4(1); }} // {SECRET}\n")
    project = quad_project(write_files)
    os.symlink(secret, project.parent / "link.frag")
    lib = project.parent / "lib.mlib"
    lib.write_text(lib.read_text().replace('ps="f.frag"', 'ps="link.frag"'))
    r = cli("render", project, "-o", tmp_path / "o.png", *mode)
    assert_clean_refusal(r)
    assert "leads outside the project's folder" in r.stderr and SECRET not in r.stderr
    assert not (tmp_path / "o.png").exists()


@pytest.mark.skipif(os.geteuid() != 0, reason="making a folder someone else's needs root (chown)")
def test_hard_links_are_refused_in_a_folder_that_is_not_the_users(write_files, tmp_path):
    """The threat model's rule: a file with several hard links is refused when the project's folder
    belongs to someone else; in the user's own folder it is read."""
    import nauscat

    secret = tmp_path / "secret.frag"
    secret.write_text("#version 330\nout vec4 c;\nvoid main() { c = vec4(1); }\n")
    project = quad_project(write_files)
    os.link(secret, project.parent / "hard.frag")
    lib = project.parent / "lib.mlib"
    lib.write_text(lib.read_text().replace('ps="f.frag"', 'ps="hard.frag"'))
    from nauscat.files import Access

    access = Access(str(project.parent))
    assert access.read(str(project.parent / "hard.frag"), "shader file").startswith(b"#version")  # the user's own
    os.chown(project.parent, 54321, -1)
    try:
        with pytest.raises(nauscat.LoadError, match="has 2 hard links and the project's folder .* is not yours"):
            access.read(str(project.parent / "hard.frag"), "shader file")
        assert access.read(str(project.parent / "f.frag"), "shader file")  # one link: read
    finally:
        os.chown(project.parent, os.geteuid(), -1)


def test_validate_reads_the_models_a_render_would(tmp_path):
    """A PLY that crashes Assimp: `validate` said ok, `render` blamed the GL driver. Both now say
    where: the model, located, exit 2."""
    proj = tmp_path / "proj"
    proj.mkdir()
    (proj / "m.ply").write_text(PLY_BAD_INDEX)
    (proj / "p.xml").write_text("""<?xml version="1.0"?><project name="o" width="8" height="8"><assets>
 <scenes><scene name="S"><file name="m.ply"/></scene></scenes>
 <cameras><camera name="C"><POSITION x="0" y="0" z="3"/><VIEW x="0" y="0" z="-1"/></camera></cameras></assets>
 <pipelines><pipeline name="main"><pass class="default" name="d"><scenes><scene name="S"/></scenes>
 <camera name="C"/></pass></pipeline></pipelines></project>""")
    for command in (["validate"], ["render", "-o", str(tmp_path / "o.png")]):
        r = cli(command[0], proj / "p.xml", *command[1:])
        assert_clean_refusal(r)
        assert "m.ply" in r.stderr and "Assimp crashed" in r.stderr and "OpenGL driver" not in r.stderr


BOMB_CHECK = """
import resource, sys
from nauscat.errors import LoadError
from nauscat.files import Access
from nauscat.geometry.models import load_model
access = Access(sys.argv[1])
try:
    load_model(sys.argv[1] + "/bomb.ply", lambda p, w: access.read(p, w + " file"))
except LoadError as exc:
    print(exc.errors[0].message)
print(resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss * 1024)
"""


def test_a_model_header_cannot_make_assimp_exhaust_memory(tmp_path):
    """A 200-byte PLY claiming 2*10^8 vertices made Assimp take 2.3 GB; its child is bounded by the
    memory limit now (measured in a fresh process: its children's peak), and the model is an error."""
    header = ("ply\nformat binary_little_endian 1.0\nelement vertex 200000000\nproperty float x\nproperty float y\n"
              "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n")
    (tmp_path / "bomb.ply").write_bytes(header.encode() + bytes(36))
    r = subprocess.run([sys.executable, "-c", BOMB_CHECK, str(tmp_path)], capture_output=True, text=True, timeout=60,
                       cwd=REPO, env=dict(os.environ, NAUSCAT_MAX_MEMORY=str(256 << 20), PYTHONPATH=str(REPO)))
    message, peak = r.stdout.strip().splitlines()
    assert "bomb.ply" in message and int(peak) < (256 + 200) << 20, (message, int(peak) >> 20)
