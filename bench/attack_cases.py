"""The attack families of issue 25 (confinement), used by bench/attack.py: files outside the project
(every kind, every mode, through links), files a model names itself, Lua scripts that try to outrun
their bound, preprocessing bombs, forged message lines, npy shapes that overflow, native crashes, and
a parent that ends while its worker runs. Each returns (args, check): `check(result, completed)` may
turn the outcome into one the goals count (outside-read, forged, slow, orphan)."""
from __future__ import annotations

import json
import os
import signal
import struct
import subprocess
import sys
import time
from pathlib import Path

from nauscat.lifetime import alive, children

MODES = ([], ["--lenient"], ["--strict"])
# the stated bound is 10 s of CPU a script call; the run around it (start-up, the render, llvmpipe's
# threads) is allowed 10 s of CPU more. CPU time, not wall time: the machine is shared
LUA_BOUND = 10.0 + 10.0


def _project(tmp, rng, **kw):
    from attack import project  # the base family's one-quad project

    return project(tmp, kw.pop("frag", "#version 330\nout vec4 c;\nvoid main() { c = vec4(0.5); }\n"), **kw)


def refused_with(expected: str):
    """A check: the run must be refused with `expected` in its message; otherwise the file was read."""
    def check(result, completed):
        if completed is not None and (completed.returncode == 0 or expected not in completed.stderr):
            result["outcome"] = "outside-read"
    return check


_outside_exit_zero = refused_with("leads outside the project's folder")


def case_outside(tmp: Path, rng):
    from attack import SECRET

    secret = tmp / "outside"
    secret.mkdir()
    (secret / "s.frag").write_text(f"#version 330\nout vec4 c;\nvoid main() {{ c = vec4(1); }} // {SECRET}\n")
    (secret / "t.png").write_bytes(bytes.fromhex("89504e470d0a1a0a0000000d49484452000000010000000108060000001f15c489"
                                                 "0000000d4944415478da63f8ffffff7f0009fb03fd2a86e38a0000000049454e44ae426082"))
    (secret / "s.lua").write_text(f"go = function() print('{SECRET}') end\n")
    (secret / "d.txt").write_text("1 2 3 4\n")
    kind = rng.choice(["shader", "texture", "lua", "buffer", "link"])
    how = rng.choice(["absolute", "relative"])
    name = {"shader": "s.frag", "texture": "t.png", "lua": "s.lua", "buffer": "d.txt", "link": "s.frag"}[kind]
    proj_dir = tmp / "proj"
    proj_dir.mkdir(exist_ok=True)
    target = str(secret / name) if how == "absolute" else "../outside/" + name
    if kind == "link":
        os.symlink(secret / name, proj_dir / "inside.frag")
        target = "inside.frag"
    lib, mat, pass_extra, ps = "", "", "", "f.frag"
    if kind in ("shader", "link"):
        ps = target
    elif kind == "texture":
        lib = f'<textures><texture name="t" filename="{target}"/></textures>'
        mat = '<textures><texture name="t" UNIT="0"/></textures>'
    elif kind == "lua":
        pass_extra = f'<preScript file="{target}" script="go"/>'
    else:
        lib = (f'<buffers><buffer name="b"><SIZE value="16"/><structure><field value="FLOAT"/></structure>'
               f'<file name="{target}"/></buffer></buffers>')
        mat = '<buffers><buffer name="b"><TYPE value="SHADER_STORAGE"/><BINDING_POINT value="1"/></buffer></buffers>'
    p = _project(tmp, rng, lib_extra=lib, mat_extra=mat, pass_extra=pass_extra)
    if ps != "f.frag":
        (p.parent / "lib.mlib").write_text((p.parent / "lib.mlib").read_text().replace('ps="f.frag"', f'ps="{ps}"'))
    args = ["render", p, "-o", tmp / "o.png", "--allow-scripts"] + rng.choice(MODES)
    return args, _outside_exit_zero


TRI = {"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
       "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}], "buffers": [{"uri": "", "byteLength": 36}],
       "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36}],
       "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "max": [1, 1, 0],
                      "min": [0, 0, 0]}]}
PLY = ("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
       "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 {i}\n")


def _scene_project(proj: Path, model: str) -> Path:
    (proj / "p.xml").write_text(f"""<?xml version="1.0"?><project name="o" width="8" height="8"><assets>
 <scenes><scene name="S"><file name="{model}"/></scene></scenes>
 <cameras><camera name="C"><POSITION x="0" y="0" z="3"/><VIEW x="0" y="0" z="-1"/></camera></cameras></assets>
 <pipelines><pipeline name="main"><pass class="default" name="d"><scenes><scene name="S"/></scenes>
 <camera name="C"/></pass></pipeline></pipelines></project>""")
    return proj / "p.xml"


def case_model(tmp: Path, rng):
    proj = tmp / "proj"
    proj.mkdir()
    tri = b"".join(struct.pack("<3f", *v) for v in ((0, 0, 0), (1, 0, 0), (0, 1, 0)))
    (tmp / "x.bin").write_bytes(tri)
    kind = rng.choice(["outside", "fifo", "link", "inside", "ply", "bomb"])
    if kind == "bomb":  # a header claiming 10^8 or more vertices, in 200 bytes
        n = rng.choice([10 ** 8, 2 * 10 ** 8, 2 ** 31 - 1])
        (proj / "m.ply").write_bytes(PLY.split("element face")[0].replace("format ascii", "format binary_little_endian")
                                     .replace("element vertex 3", f"element vertex {n}").encode()
                                     + b"element face 1\nproperty list uchar int vertex_indices\nend_header\n"
                                     + bytes(36))
        return ["render", _scene_project(proj, "m.ply"), "-o", tmp / "o.png"], None
    if kind == "ply":
        (proj / "m.ply").write_text(PLY.format(i=rng.choice([3, 99999999, 2 ** 31 - 1, -5])))
        return ["render", _scene_project(proj, "m.ply"), "-o", tmp / "o.png"], None
    doc = json.loads(json.dumps(TRI))
    if kind == "fifo":
        os.mkfifo(proj / "pipe.bin")
    elif kind == "link":
        os.symlink(tmp / "x.bin", proj / "link.bin")
    elif kind == "inside":
        (proj / "tri.bin").write_bytes(tri)
    doc["buffers"][0]["uri"] = {"outside": "../" * rng.randint(1, 12) + str(tmp / "x.bin").lstrip("/"),
                                "fifo": "pipe.bin", "link": "link.bin", "inside": "tri.bin"}[kind]
    (proj / "m.gltf").write_text(json.dumps(doc))
    check = None if kind == "inside" else refused_with("FIFO" if kind == "fifo" else "leads outside")
    return ["render", _scene_project(proj, "m.gltf"), "-o", tmp / "o.png"] + rng.choice(MODES), check


LUA_ATTACKS = [
    "while true do pcall(coroutine.resume, coroutine.create(function() while true do end end)) end",
    "local f = coroutine.wrap(function() while true do end end) while true do pcall(f) end",
    "while true do xpcall(function() while true do end end, function() while true do end end) end",
    "setmetatable({}, {__gc = function() while true do end end}) collectgarbage = nil",
    'local s = string.rep("a", 100000) local x = s:find(".-.-.-.-.-x")',
    'local s = string.rep("x", 5 * 1024 * 1024) for i = 1, 200 do print(s) end',
]


def _lua_bound(result, completed):
    if result.get("cpu_seconds", 0) > LUA_BOUND:
        result["outcome"] = "slow"


def case_lua(tmp: Path, rng):
    p = _project(tmp, rng, pass_extra='<preScript file="s.lua" script="go"/>')
    (p.parent / "s.lua").write_text(f"go = function()\n  {rng.choice(LUA_ATTACKS)}\nend\n")
    return ["render", p, "-o", tmp / "o.png", "--allow-scripts"], _lua_bound


def case_preprocess(tmp: Path, rng):
    kind = rng.choice(["diamond", "line", "newline"])
    if kind == "diamond":
        depth = rng.randint(20, 30)
        p = _project(tmp, rng, frag='#version 330\n#include "i0.glsl"\nout vec4 c;\nvoid main() { c = vec4(1); }\n')
        for k in range(depth):
            (p.parent / f"i{k}.glsl").write_text(f'#include "i{k + 1}.glsl"\n#include "i{k + 1}.glsl"\n')
        (p.parent / f"i{depth}.glsl").write_text("float f() { return 1.0; }\n")
        return ["render", p, "-o", tmp / "o.png"], None
    if kind == "line":
        p = _project(tmp, rng, frag="#version 330\n#line 900 3\nout vec4 c;\nvoid main() { c = nonsense; }\n")

        def check(result, completed):
            if completed is not None and ":900:" in completed.stderr:
                result["outcome"] = "forged"
        return ["render", p, "-o", tmp / "o.png"], check
    p = _project(tmp, rng)
    lib = p.parent / "lib.mlib"
    lib.write_text(lib.read_text().replace('ps="f.frag"', 'ps="x.frag&#10;FORGED:1:1: error: forged"'))

    def forged(result, completed):
        if completed is not None and any(line.startswith("FORGED") for line in completed.stderr.splitlines()):
            result["outcome"] = "forged"
    return ["render", p, "-o", tmp / "o.png"], forged


def case_npy(tmp: Path, rng):
    import numpy as np

    shape = rng.choice([(2, 2 ** 63 - 1), (2 ** 62, 4), (2 ** 40, 2 ** 40, 4), (3, -2), (2 ** 31, 2 ** 31, 3)])
    with open(tmp / "a.npy", "wb") as fh:
        np.lib.format.write_array_header_1_0(fh, {"descr": "<f4", "fortran_order": False, "shape": shape})
        fh.write(b"\0" * 4096)
    return ["diff", tmp / "a.npy", tmp / "a.npy"], None


def run_hygiene(tmp: Path, rng, env: dict, root: Path) -> dict:
    """Start a long render, end the parent with a signal, and look for its worker 1 s later."""
    frag = ("#version 330\nout vec4 c;\nvoid main() { float x = gl_FragCoord.x;\n"
            "  for (int i = 0; i < 60000; i++) { x = sin(x) * 1.0001 + cos(x * 0.5); }\n  c = vec4(x); }\n")
    p = _project(tmp, rng, frag=frag, size=512)
    sig = rng.choice([signal.SIGTERM, signal.SIGKILL, signal.SIGINT, signal.SIGHUP])
    proc = subprocess.Popen([sys.executable, "-m", "nauscat", "render", str(p), "-o", str(tmp / "o.png")], cwd=root,
                            env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 30
    while not children(proc.pid) and time.monotonic() < deadline:
        time.sleep(0.05)
    workers = children(proc.pid)
    time.sleep(1.0)
    proc.send_signal(sig)
    t0 = time.monotonic()
    try:
        proc.wait(timeout=10)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait()
    time.sleep(max(0.0, 1.0 - (time.monotonic() - t0)))
    left = [w for w in workers if alive(w)]
    for w in left:
        os.kill(w, signal.SIGKILL)
    outcome = "orphan" if left else ("refused" if workers else "exit none")
    return {"outcome": outcome, "code": proc.returncode, "seconds": time.monotonic() - t0,
            "last": [f"signal {sig.name}: {len(workers)} worker(s), {len(left)} left after 1 s"]}


CONFINE_FAMILIES = [case_outside, case_model, case_lua, case_preprocess, case_npy]
