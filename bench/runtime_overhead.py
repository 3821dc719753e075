#!/usr/bin/env python
"""How much does nauscat's runtime cost over hand-written moderngl doing the same draws?

Two configurations, each a project under bench/projects/overhead/:

  scene  overhead.xml: 3 spheres (64x64 slices/stacks) and a box, one default pass, Lambert shader,
         rendered at --size (default 512x512). GPU (llvmpipe) work dominates.
  draws  draws.xml: 100 small spheres (16x16) at --draws-size (default 64x64). Per-draw CPU (Python)
         cost dominates.

For each, in the same process: nauscat (load once, Runtime, warm-up frames dropped, then N frames
timed between two ctx.finish() calls) and a raw moderngl baseline on its own EGL context that issues
the same GL work: the same meshes (nauscat.geometry arrays), one VAO per object, the same shader
source, the same five uniforms written per draw (PVM and the normal matrix computed per draw in
numpy, the camera matrices per frame), the same RGBA8 + depth-texture framebuffer, clear, depth test
and back-face culling. The two images are compared first (max abs difference <= 1 per channel), so
the comparison is between renderers that draw the same thing. Repeats are interleaved (ABAB...).

Then cold start: `python -m nauscat render overhead.xml -o tmp.png` as a subprocess against a
subprocess doing a bare `import moderngl`, EGL context, one draw, finish.

    python bench/runtime_overhead.py                 # defaults: 200 frames, 512x512, 5 repeats
    python bench/runtime_overhead.py --quick         # a smoke run, a few seconds
    python bench/runtime_overhead.py --profile       # also cProfile the nauscat render loop

Results go to bench/results/runtime_overhead.json (or -o PATH).
"""
from __future__ import annotations

import argparse
import cProfile
import datetime as _dt
import io
import json
import math
import os
import platform
import pstats
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
PROJECT_DIR = os.path.join(HERE, "projects", "overhead")
SHADER_DIR = os.path.join(PROJECT_DIR, "shaders")
DEFAULT_JSON = os.path.join(HERE, "results", "runtime_overhead.json")
TARGET_RATIO = 1.03

if ROOT not in sys.path:  # run from a checkout without installing
    sys.path.insert(0, ROOT)

import moderngl  # noqa: E402

import nauscat  # noqa: E402
from nauscat.geometry import box, sphere  # noqa: E402


# ----------------------------------------------------------------------------------------------
# The scenes, as the raw baseline knows them. They mirror the .xml files by hand (the image check
# below fails if they drift apart).

CLEAR = (0.1, 0.12, 0.15, 1.0)
DIFFUSE = (0.9, 0.6, 0.3, 1.0)
LIGHT_DIRECTION = (-0.4, -0.7, -0.6, 0.0)
FOV, NEAR, FAR = 50.0, 0.5, 50.0
UP = (0.0, 1.0, 0.0)


def scene_config():
    objects = [
        ("sphere", 64, (-1.6, 0.0, 0.0), (0.9, 0.9, 0.9)),
        ("sphere", 64, (0.6, 0.7, -1.0), (1.1, 1.1, 1.1)),
        ("sphere", 64, (1.2, -0.9, 0.8), (0.6, 0.6, 0.6)),
        ("box", 0, (0.0, -1.6, -0.5), (2.5, 0.3, 1.5)),
    ]
    return {"xml": os.path.join(PROJECT_DIR, "overhead.xml"), "objects": objects,
            "eye": (1.0, 1.5, 7.0), "view": (-0.14, -0.2, -1.0)}


def draws_config():
    objects = []
    for j in range(10):
        for i in range(10):
            x, y = round((i - 4.5) * 0.4, 2), round((j - 4.5) * 0.4, 2)
            objects.append(("sphere", 16, (x, y, 0.0), (0.17, 0.17, 0.17)))
    return {"xml": os.path.join(PROJECT_DIR, "draws.xml"), "objects": objects,
            "eye": (0.0, 0.0, 6.0), "view": (0.0, 0.0, -1.0)}


# ----------------------------------------------------------------------------------------------
# Hand-written matrix maths for the raw baseline (column vectors, M @ v; gluLookAt/gluPerspective)

def look_at(eye, direction, up):
    f = np.asarray(direction, float)
    f = f / np.linalg.norm(f)
    s = np.cross(f, np.asarray(up, float))
    s = s / np.linalg.norm(s)
    u = np.cross(s, f)
    v = np.eye(4)
    v[0, :3], v[1, :3], v[2, :3] = s, u, -f
    v[:3, 3] = -v[:3, :3] @ np.asarray(eye, float)
    return v


def perspective(fov_y, aspect, near, far):
    f = 1.0 / math.tan(math.radians(fov_y) / 2.0)
    p = np.zeros((4, 4))
    p[0, 0], p[1, 1] = f / aspect, f
    p[2, 2] = (far + near) / (near - far)
    p[2, 3] = 2.0 * far * near / (near - far)
    p[3, 2] = -1.0
    return p


def model_matrix(translate, scale):
    m = np.diag([scale[0], scale[1], scale[2], 1.0])
    m[:3, 3] = translate
    return m


def mat_bytes(m):
    return np.ascontiguousarray(m.T, dtype="f4").tobytes()  # GL wants column-major


class RawRenderer:
    """The same frame as nauscat draws, written directly against moderngl on its own context."""

    def __init__(self, config, size):
        self.size = size
        self.ctx = moderngl.create_standalone_context(backend="egl")
        with self.ctx:
            ctx = self.ctx
            with open(os.path.join(SHADER_DIR, "lambert.vert")) as fh:
                vs = fh.read()
            with open(os.path.join(SHADER_DIR, "lambert.frag")) as fh:
                fs = fh.read()
            self.prog = ctx.program(vertex_shader=vs, fragment_shader=fs)
            self.u_pvm, self.u_normal = self.prog["PVM"], self.prog["NormalMatrix"]
            self.u_view, self.u_light, self.u_diffuse = self.prog["V"], self.prog["lightDirection"], self.prog["diffuse"]
            self.colour = ctx.texture(size, 4)
            self.depth = ctx.depth_texture(size)
            self.fbo = ctx.framebuffer(color_attachments=[self.colour], depth_attachment=self.depth)
            self.buffers = []
            self.draws = []  # (vao, model matrix)
            for kind, n, translate, scale in config["objects"]:
                mesh = sphere(n, n) if kind == "sphere" else box()
                pos = ctx.buffer(np.ascontiguousarray(mesh.attributes["position"], dtype="f4").tobytes())
                nor = ctx.buffer(np.ascontiguousarray(mesh.attributes["normal"], dtype="f4").tobytes())
                ibo = ctx.buffer(np.ascontiguousarray(mesh.indices, dtype="u4").tobytes())
                vao = ctx.vertex_array(self.prog, [(pos, "4f", "position"), (nor, "3f", "normal")],
                                       index_buffer=ibo, index_element_size=4)
                self.buffers += [pos, nor, ibo]
                self.draws.append((vao, model_matrix(translate, scale)))
        self.eye, self.view_dir = config["eye"], config["view"]
        self.light = np.asarray(LIGHT_DIRECTION, dtype="f4").tobytes()
        self.diffuse = np.asarray(DIFFUSE, dtype="f4").tobytes()

    def render(self, frames):
        ctx, fbo = self.ctx, self.fbo
        w, h = self.size
        for _ in range(frames):
            # per frame: camera matrices (a camera could move), target, clear, state
            view = look_at(self.eye, self.view_dir, UP)
            proj_view = perspective(FOV, w / h, NEAR, FAR) @ view
            view_bytes = mat_bytes(view)
            fbo.use()
            fbo.viewport = (0, 0, w, h)
            fbo.clear(*CLEAR, depth=1.0)
            ctx.enable(moderngl.DEPTH_TEST | moderngl.CULL_FACE)
            ctx.cull_face = "back"
            # per frame: what every object shares (one material), as a careful hand-written loop does
            self.u_view.write(view_bytes)
            self.u_light.write(self.light)
            self.u_diffuse.write(self.diffuse)
            # per draw: the object's matrices, computed in numpy
            for vao, model in self.draws:
                view_model = view @ model
                self.u_pvm.write(mat_bytes(proj_view @ model))
                self.u_normal.write(mat_bytes(np.linalg.inv(view_model[:3, :3]).T))
                vao.render(moderngl.TRIANGLES)

    def read(self):
        data = self.fbo.read(components=4, dtype="f1")
        w, h = self.size
        return np.frombuffer(data, dtype=np.uint8).reshape(h, w, 4)[::-1].copy()

    def release(self):
        with self.ctx:
            for vao, _ in self.draws:
                vao.release()
            for b in self.buffers:
                b.release()
            for obj in (self.fbo, self.colour, self.depth, self.prog):
                obj.release()
        self.ctx.release()


# ----------------------------------------------------------------------------------------------

def progress(text):
    """One overwritten status line on a terminal; plain lines otherwise (logs, pipes)."""
    if sys.stderr.isatty():
        sys.stderr.write("\r" + text.ljust(78)[:100] + ("" if text else "\r"))
    elif text:
        sys.stderr.write(text + "\n")
    sys.stderr.flush()


def timed(ctx, render, frames):
    """Per-frame milliseconds of `render(frames)`, GL work included (finish before and after):
    (wall clock, process CPU time). CPU time sums all threads (llvmpipe's rasteriser threads too), so
    it is less sensitive than the wall clock to other programs taking the cores."""
    with ctx:
        ctx.finish()
        c0, t0 = time.process_time(), time.perf_counter()
        render(frames)
        ctx.finish()
        t1, c1 = time.perf_counter(), time.process_time()
    return (t1 - t0) * 1000.0 / frames, (c1 - c0) * 1000.0 / frames


def summary(samples):
    q1, med, q3 = np.percentile(samples, [25, 50, 75])
    return {"median_ms": float(med), "iqr_ms": float(q3 - q1), "min_ms": float(min(samples)),
            "samples_ms": [float(s) for s in samples]}


def run_config(name, config, size, frames, repeats, warmup, profile_frames):
    project = nauscat.load(config["xml"])
    rt = nauscat.Runtime(project, size=size)
    raw = RawRenderer(config, size)
    try:
        with rt.ctx:
            rt.render(frames=warmup)
            rt.ctx.finish()
            nau_img = rt.read()
            renderer_info = {k: rt.ctx.info[k] for k in ("GL_RENDERER", "GL_VERSION", "GL_VENDOR")}
        with raw.ctx:
            raw.render(warmup)
            raw.ctx.finish()
            raw_img = raw.read()
        diff = int(np.abs(nau_img.astype(np.int16) - raw_img.astype(np.int16)).max())
        lit = int((np.abs(nau_img[..., :3].astype(int) - np.array(CLEAR[:3]) * 255).max(axis=2) > 2).sum())
        diagnostics = [str(d) for d in (*project.diagnostics, *rt.diagnostics)]
        sys.stderr.write(f"[{name}] {len(config['objects'])} objects at {size[0]}x{size[1]}: max abs image "
                         f"difference nauscat vs raw = {diff} (covered pixels: {lit})\n")
        if diagnostics:
            sys.stderr.write("".join(f"[{name}] nauscat: {d}\n" for d in diagnostics))
        if diff > 1 or lit == 0:
            raise SystemExit(f"[{name}] the raw baseline does not draw what nauscat draws (max diff {diff}, "
                             f"{lit} covered pixels): the comparison would be meaningless")
        nau, rawt, nau_cpu, raw_cpu = [], [], [], []
        for r in range(repeats):  # ABAB...: drift (thermal, other load) hits both alike
            progress(f"[{name}] repeat {r + 1}/{repeats}: nauscat")
            wall, cpu = timed(rt.ctx, lambda n: rt.render(frames=n), frames)
            nau.append(wall)
            nau_cpu.append(cpu)
            progress(f"[{name}] repeat {r + 1}/{repeats}: raw moderngl")
            wall, cpu = timed(raw.ctx, raw.render, frames)
            rawt.append(wall)
            raw_cpu.append(cpu)
        progress("")
        profile_text = None
        if profile_frames:
            prof = cProfile.Profile()
            with rt.ctx:
                prof.enable()
                rt.render(frames=profile_frames)
                rt.ctx.finish()
                prof.disable()
            out = io.StringIO()
            pstats.Stats(prof, stream=out).sort_stats("cumulative").print_stats(25)
            profile_text = out.getvalue()
    finally:
        rt.ctx.__enter__()  # make it current; release() destroys it, so no `with` to exit
        rt.release()
        raw.release()
    a, b = summary(nau), summary(rawt)
    paired = [x / y for x, y in zip(nau, rawt)]
    ratio = a["median_ms"] / b["median_ms"]
    draws = len(config["objects"])
    return {
        "project": os.path.relpath(config["xml"], ROOT), "objects": draws, "size": list(size),
        "frames": frames, "repeats": repeats, "warmup_frames": warmup, "image_max_abs_diff": diff,
        "nauscat": a, "raw_moderngl": b, "ratio_nauscat_over_raw": ratio,
        "paired_ratio_median": float(statistics.median(paired)),
        "cpu": {"nauscat": summary(nau_cpu), "raw_moderngl": summary(raw_cpu),
                "ratio_nauscat_over_raw": statistics.median(nau_cpu) / statistics.median(raw_cpu)},
        "overhead_ms_per_frame": a["median_ms"] - b["median_ms"],
        "overhead_us_per_draw": (a["median_ms"] - b["median_ms"]) * 1000.0 / draws,
        "meets_target": ratio <= TARGET_RATIO, "renderer": renderer_info, "profile": profile_text,
    }


BARE = """
import moderngl
ctx = moderngl.create_standalone_context(backend="egl")
prog = ctx.program(vertex_shader="#version 330\\nin vec2 p; void main() { gl_Position = vec4(p, 0.0, 1.0); }",
                   fragment_shader="#version 330\\nout vec4 c; void main() { c = vec4(1.0); }")
vbo = ctx.buffer(b"\\x00\\x00\\x80\\xbf\\x00\\x00\\x80\\xbf\\x00\\x00\\x80\\x3f\\x00\\x00\\x80\\xbf\\x00\\x00\\x00\\x00\\x00\\x00\\x80\\x3f")
vao = ctx.vertex_array(prog, [(vbo, "2f", "p")])
fbo = ctx.framebuffer(color_attachments=[ctx.texture((%d, %d), 4)], depth_attachment=ctx.depth_texture((%d, %d)))
fbo.use()
fbo.clear(0.0, 0.0, 0.0, 1.0)
vao.render()
ctx.finish()
"""


def cold_start(size, runs):
    env = dict(os.environ)
    env["PYTHONPATH"] = ROOT + (os.pathsep + env["PYTHONPATH"] if env.get("PYTHONPATH") else "")
    xml = os.path.relpath(os.path.join(PROJECT_DIR, "overhead.xml"), ROOT)
    nau, bare = [], []
    with tempfile.TemporaryDirectory() as tmp:
        png = os.path.join(tmp, "tmp.png")
        nau_cmd = [sys.executable, "-m", "nauscat", "render", xml, "-o", png, "--size", f"{size[0]}x{size[1]}"]
        bare_cmd = [sys.executable, "-c", BARE % (size[0], size[1], size[0], size[1])]
        for r in range(runs):
            for label, cmd, into in (("nauscat render", nau_cmd, nau), ("bare moderngl", bare_cmd, bare)):
                progress(f"[cold start] run {r + 1}/{runs}: {label}")
                t0 = time.perf_counter()
                proc = subprocess.run(cmd, cwd=ROOT, env=env, capture_output=True, text=True)
                dt = time.perf_counter() - t0
                if proc.returncode != 0:
                    raise SystemExit(f"[cold start] {' '.join(cmd)} failed ({proc.returncode}):\n{proc.stderr}")
                into.append(dt * 1000.0)
    progress("")
    return {"command": " ".join(["python"] + nau_cmd[1:5] + ["tmp.png", "--size", f"{size[0]}x{size[1]}"]),
            "runs": runs, "nauscat_ms": summary(nau), "bare_moderngl_ms": summary(bare),
            "ratio": statistics.median(nau) / statistics.median(bare)}


def git_revision():
    try:
        rev = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, capture_output=True, text=True,
                             timeout=10).stdout.strip()
        dirty = subprocess.run(["git", "status", "--porcelain", "--", "nauscat"], cwd=ROOT, capture_output=True,
                               text=True, timeout=10).stdout.strip()
        return rev + ("+dirty(nauscat/)" if dirty else "") if rev else "unknown"
    except Exception:
        return "unknown"


def parse_size(text):
    try:
        w, h = (int(v) for v in text.lower().split("x"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"'{text}' is not WIDTHxHEIGHT") from None
    if w < 1 or h < 1:
        raise argparse.ArgumentTypeError(f"'{text}': sides must be >= 1")
    return w, h


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--frames", type=int, default=200, help="timed frames per repeat (default 200)")
    ap.add_argument("--size", type=parse_size, default=(512, 512), help="scene config output size (512x512)")
    ap.add_argument("--draws-size", type=parse_size, default=(64, 64), help="draws config output size (64x64)")
    ap.add_argument("--repeats", type=int, default=5, help="interleaved repeats per side (default 5)")
    ap.add_argument("--warmup", type=int, default=20, help="dropped frames before timing (default 20)")
    ap.add_argument("--cold-runs", type=int, default=3, help="cold-start subprocess runs per side (default 3)")
    ap.add_argument("--configs", default="scene,draws", help="comma list of: scene, draws (default both)")
    ap.add_argument("--no-cold", action="store_true", help="skip the cold-start measurement")
    ap.add_argument("--profile", action="store_true", help="cProfile the nauscat render loop, print the top 25")
    ap.add_argument("--quick", action="store_true", help="smoke run: 20 frames, 2 repeats, 1 cold run")
    ap.add_argument("-o", "--output", default=DEFAULT_JSON, help=f"JSON results (default {os.path.relpath(DEFAULT_JSON)})")
    args = ap.parse_args(argv)
    if args.quick:
        args.frames, args.repeats, args.warmup, args.cold_runs = 20, 2, 3, 1
    if args.frames < 1 or args.repeats < 1 or args.warmup < 1 or args.cold_runs < 1:
        ap.error("--frames, --repeats, --warmup and --cold-runs must be >= 1")
    configs = [c.strip() for c in args.configs.split(",") if c.strip()]
    builders = {"scene": (scene_config, args.size), "draws": (draws_config, args.draws_size)}
    for c in configs:
        if c not in builders:
            ap.error(f"unknown config '{c}'; valid: scene, draws")

    started = time.perf_counter()
    results = {}
    for name in configs:
        build, size = builders[name]
        results[name] = run_config(name, build(), size, args.frames, args.repeats, args.warmup,
                                   max(50, args.frames) if args.profile else 0)
    cold = None if args.no_cold else cold_start(args.size, args.cold_runs)

    renderer = next(iter(results.values()))["renderer"] if results else {}
    env = {
        "GL_RENDERER": renderer.get("GL_RENDERER"), "GL_VERSION": renderer.get("GL_VERSION"),
        "LP_NUM_THREADS": os.environ.get("LP_NUM_THREADS") or "unset", "cpu_count": os.cpu_count(),
        "python": platform.python_version(), "moderngl": moderngl.__version__, "numpy": np.__version__,
        "nauscat": nauscat.__version__, "git": git_revision(), "platform": platform.platform(),
        "date": _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"),
    }

    print(f"renderer     {env['GL_RENDERER']} | GL {env['GL_VERSION']}")
    print(f"threads      LP_NUM_THREADS={env['LP_NUM_THREADS']}, os.cpu_count()={env['cpu_count']}")
    print(f"versions     python {env['python']}, moderngl {env['moderngl']}, numpy {env['numpy']}, "
          f"nauscat {env['nauscat']} ({env['git']})")
    print(f"date         {env['date']}")
    for name, r in results.items():
        a, b = r["nauscat"], r["raw_moderngl"]
        verdict = "meets" if r["meets_target"] else "MISSES"
        print(f"\n[{name}] {r['objects']} draws, {r['size'][0]}x{r['size'][1]}, {r['frames']} frames x "
              f"{r['repeats']} repeats (interleaved), image max abs diff {r['image_max_abs_diff']}")
        print(f"  nauscat       {a['median_ms']:8.3f} ms/frame (IQR {a['iqr_ms']:.3f})")
        print(f"  raw moderngl  {b['median_ms']:8.3f} ms/frame (IQR {b['iqr_ms']:.3f})")
        print(f"  ratio         {r['ratio_nauscat_over_raw']:.3f}x (paired median {r['paired_ratio_median']:.3f}x; "
              f"{verdict} the <= {TARGET_RATIO} target); overhead {r['overhead_ms_per_frame']:.3f} ms/frame = "
              f"{r['overhead_us_per_draw']:.1f} us/draw")
        c = r["cpu"]
        print(f"  CPU time      nauscat {c['nauscat']['median_ms']:.3f} vs raw {c['raw_moderngl']['median_ms']:.3f} "
              f"ms/frame (all threads): ratio {c['ratio_nauscat_over_raw']:.3f}x")
        if r["profile"]:
            print(f"\n  cProfile of nauscat rt.render({max(50, args.frames)}), top 25 by cumulative time:")
            print(r["profile"])
    if cold:
        a, b = cold["nauscat_ms"], cold["bare_moderngl_ms"]
        print(f"\n[cold start] median of {cold['runs']}: `{cold['command']}` {a['median_ms']:.0f} ms vs bare "
              f"moderngl (import, EGL context, one draw, finish) {b['median_ms']:.0f} ms: ratio {cold['ratio']:.2f}x")

    out = {"benchmark": "runtime_overhead", "target_ratio": TARGET_RATIO, "environment": env,
           "settings": {"frames": args.frames, "repeats": args.repeats, "warmup": args.warmup,
                        "size": list(args.size), "draws_size": list(args.draws_size), "quick": args.quick,
                        "cold_runs": args.cold_runs},
           "configs": results, "cold_start": cold, "wall_seconds": time.perf_counter() - started}
    os.makedirs(os.path.dirname(os.path.abspath(args.output)), exist_ok=True)
    with open(args.output, "w") as fh:
        json.dump(out, fh, indent=2)
        fh.write("\n")
    print(f"\nwrote {args.output} ({out['wall_seconds']:.0f} s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
