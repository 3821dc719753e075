#!/usr/bin/env python
"""Long runs: does anything grow when nauscat renders for a long time, or loads and releases projects
over and over?

  frames  1000 frames of each scene in one Runtime (its own EGL context), at --size (128x128):
          projects/earth-from-space/unity.xml, projects/earth-from-space/gpugems.xml and
          projects/sunrise/unity.xml. RSS and the runtime's GL object counts every 50 frames.
  cycles  200 cycles in one process of: nauscat.load, Runtime(project, size) with its own EGL
          context (no shared context, so context creation and teardown are included), render one
          frame, release(). RSS, open file descriptors and the GL object counts every 50 cycles.
          The same cycles again on one shared context. Then the same number of cycles of a bare
          moderngl EGL context (create, clear and read a framebuffer, release) as a baseline:
          growth there belongs to the driver, not to nauscat.

moderngl has no global object counter, so the GL objects counted are those the runtime holds:
len() of rt.resources.programs, .textures, .vaos, .vbos, .samplers and .targets. RSS is
/proc/self/statm's resident pages x the page size, after gc.collect(). Growth is measured after a
warm-up (the first 50 frames or cycles: shader compilation, driver caches, malloc arenas) and given
in MiB in all and per 100 frames or cycles.

    python bench/longrun.py                      # ~80 s here
    python bench/longrun.py --frames 200 --cycles 50   # a quicker look
    python bench/longrun.py -o /tmp/longrun.json

Results go to bench/results/longrun.json (or -o PATH).
"""
from __future__ import annotations

import argparse
import datetime as _dt
import gc
import json
import os
import platform
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
DEFAULT_JSON = os.path.join(HERE, "results", "longrun.json")
SCENES = ["projects/earth-from-space/unity.xml", "projects/earth-from-space/gpugems.xml",
          "projects/sunrise/unity.xml"]
CYCLE_PROJECT = "projects/earth-from-space/unity.xml"
EVERY = 50
MiB = 1024 * 1024

if ROOT not in sys.path:  # run from a checkout without installing
    sys.path.insert(0, ROOT)

import nauscat  # noqa: E402
from nauscat.render.execution.runtime import Runtime  # noqa: E402

PAGE = os.sysconf("SC_PAGE_SIZE")


def rss() -> int:
    gc.collect()
    with open("/proc/self/statm") as fh:
        return int(fh.read().split()[1]) * PAGE


def open_fds() -> int:
    return len(os.listdir("/proc/self/fd"))


def gl_objects(rt) -> dict[str, int]:
    return rt.resources.counts()


def growth(samples: list[dict], key: str, warmup: int) -> dict:
    """RSS growth from the sample at `warmup` to the last, in MiB and per 100."""
    start = next(s for s in samples if s[key] >= warmup)
    end = samples[-1]
    span = end[key] - start[key]
    mib = (end["rss"] - start["rss"]) / MiB
    return {"from": start[key], "to": end[key], "mib": round(mib, 3),
            "mib_per_100": round(mib * 100 / span, 4) if span else None,
            "total_mib_from_start": round((end["rss"] - samples[0]["rss"]) / MiB, 3)}


def run_frames(path: str, frames: int, size: tuple[int, int]) -> dict:
    project = nauscat.load(os.path.join(ROOT, path))
    rt = Runtime(project, size=size)
    try:
        samples = [{"frame": 0, "rss": rss(), "objects": gl_objects(rt)}]
        t0 = time.perf_counter()
        rt.render(1)
        first = gl_objects(rt)
        samples.append({"frame": 1, "rss": rss(), "objects": first})
        while rt.frame < frames:
            rt.render(min(EVERY - rt.frame % EVERY, frames - rt.frame))
            if rt.frame % EVERY == 0 or rt.frame == frames:
                samples.append({"frame": rt.frame, "rss": rss(), "objects": gl_objects(rt)})
        rt.ctx.finish()
        seconds = time.perf_counter() - t0
        error = rt.ctx.error
        renderer = rt.ctx.info["GL_RENDERER"]
    finally:
        rt.release()
    constant = all(s["objects"] == first for s in samples[1:])
    return {"project": path, "frames": frames, "size": list(size), "seconds": round(seconds, 2),
            "ms_per_frame": round(seconds * 1000 / frames, 3), "gl_error_after": error, "renderer": renderer,
            "objects_after_first_frame": first, "objects_constant": constant,
            "growth": growth(samples, "frame", EVERY), "samples": samples}


def run_cycles(path: str, cycles: int, size: tuple[int, int], shared: bool = False) -> dict:
    full = os.path.join(ROOT, path)
    ctx = None
    if shared:
        from nauscat.render.gl.context import create_standalone

        ctx = create_standalone()
    samples = [{"cycle": 0, "rss": rss(), "fds": open_fds(), "objects": None}]
    held_counts, leftover, errors = [], [], set()
    t0 = time.perf_counter()
    for cycle in range(1, cycles + 1):
        rt = Runtime(nauscat.load(full), size=size, ctx=ctx)  # its own EGL context unless shared
        try:
            rt.render(1)
            held = gl_objects(rt)
            errors.add(rt.ctx.error)
        finally:
            rt.release()
        held_counts.append(held)
        leftover.append(sum(gl_objects(rt).values()))
        if cycle % EVERY == 0 or cycle in (1, 10) or cycle == cycles:
            samples.append({"cycle": cycle, "rss": rss(), "fds": open_fds(), "objects": held})
    seconds = time.perf_counter() - t0
    if ctx is not None:
        ctx.release()
    return {"project": path, "context": "one shared" if shared else "one per Runtime", "cycles": cycles,
            "size": list(size), "seconds": round(seconds, 2),
            "ms_per_cycle": round(seconds * 1000 / cycles, 2), "gl_errors_seen": sorted(errors),
            "objects_per_cycle": held_counts[0], "objects_constant": all(h == held_counts[0] for h in held_counts),
            "objects_left_after_release": max(leftover), "fds_growth_after_warmup":
                samples[-1]["fds"] - next(s for s in samples if s["cycle"] >= EVERY)["fds"],
            "growth": growth(samples, "cycle", EVERY), "samples": samples}


def run_context_baseline(cycles: int, size: tuple[int, int]) -> dict:
    """The same cycles with nothing of nauscat: a bare moderngl EGL context, one framebuffer of the
    same size cleared and read back, released. What grows here is the driver's, not nauscat's."""
    import moderngl

    samples = [{"cycle": 0, "rss": rss(), "fds": open_fds()}]
    t0 = time.perf_counter()
    for cycle in range(1, cycles + 1):
        ctx = moderngl.create_standalone_context(backend="egl")
        fbo = ctx.simple_framebuffer(size)
        fbo.use()
        ctx.clear(0.0, 0.0, 0.0, 1.0)
        fbo.read()
        fbo.release()
        ctx.release()
        if cycle % EVERY == 0 or cycle in (1, 10) or cycle == cycles:
            samples.append({"cycle": cycle, "rss": rss(), "fds": open_fds()})
    seconds = time.perf_counter() - t0
    return {"what": "moderngl.create_standalone_context(backend='egl') + framebuffer clear/read + release",
            "cycles": cycles, "size": list(size), "seconds": round(seconds, 2),
            "ms_per_cycle": round(seconds * 1000 / cycles, 2), "growth": growth(samples, "cycle", EVERY),
            "samples": samples}


def environment() -> dict:
    import moderngl
    import numpy

    try:
        rev = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, capture_output=True,
                             text=True).stdout.strip() or None
    except OSError:
        rev = None
    ctx = moderngl.create_standalone_context(backend="egl")
    info = {"GL_RENDERER": ctx.info["GL_RENDERER"], "GL_VERSION": ctx.info["GL_VERSION"]}
    ctx.release()
    return {**info, "LP_NUM_THREADS": os.environ.get("LP_NUM_THREADS"), "cpu_count": os.cpu_count(),
            "python": platform.python_version(), "moderngl": moderngl.__version__, "numpy": numpy.__version__,
            "nauscat": nauscat.__version__, "git": rev, "date": _dt.datetime.now().isoformat(timespec="seconds"),
            "page_size": PAGE}


def _part(part: str, args, size) -> dict:
    if part.startswith("frames:"):
        return run_frames(part[len("frames:"):], args.frames, size)
    if part == "cycles":
        return run_cycles(CYCLE_PROJECT, args.cycles, size)
    if part == "cycles-shared":
        return run_cycles(CYCLE_PROJECT, args.cycles, size, shared=True)
    if part == "baseline":
        return run_context_baseline(args.cycles, size)
    raise SystemExit(f"unknown part {part!r}")


def _in_subprocess(part: str, args) -> dict:
    """Each part in a fresh process, so that one part's heap does not hide or add to another's growth."""
    cmd = [sys.executable, os.path.abspath(__file__), "--part", part, "--frames", str(args.frames), "--cycles",
           str(args.cycles), "--size", args.size]
    proc = subprocess.run(cmd, capture_output=True, text=True, cwd=ROOT)
    if proc.returncode != 0:
        raise SystemExit(f"{part} failed (exit {proc.returncode}):\n{proc.stderr}")
    return json.loads(proc.stdout.strip().splitlines()[-1])


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--frames", type=int, default=1000, help="frames per scene (default 1000)")
    ap.add_argument("--cycles", type=int, default=200, help="load/render/release cycles (default 200)")
    ap.add_argument("--size", default="128x128", help="render size WxH (default 128x128)")
    ap.add_argument("-o", "--output", default=DEFAULT_JSON, help="JSON file to write")
    ap.add_argument("--part", help=argparse.SUPPRESS)  # internal: run one part, print its JSON
    args = ap.parse_args(argv)
    if args.frames <= EVERY or args.cycles <= EVERY:
        ap.error(f"--frames and --cycles must exceed the {EVERY}-step warm-up growth is measured after")
    size = tuple(int(v) for v in args.size.lower().split("x"))
    if args.part:
        print(json.dumps(_part(args.part, args, size)))
        return 0
    out = {"environment": environment(), "every": EVERY, "note": "each part ran in its own fresh process",
           "frames": [], "cycles": None, "cycles_shared_context": None, "context_baseline": None}
    print(f"{out['environment']['GL_RENDERER']}; {args.frames} frames per scene and {args.cycles} cycles at "
          f"{size[0]}x{size[1]}, each part in a fresh process; RSS every {EVERY}; growth after a "
          f"{EVERY}-frame/cycle warm-up")
    for path in SCENES:
        r = _in_subprocess("frames:" + path, args)
        out["frames"].append(r)
        g = r["growth"]
        print(f"frames  {path:40s} {r['ms_per_frame']:7.2f} ms/frame  RSS {g['mib']:+7.3f} MiB over frames "
              f"{g['from']}-{g['to']} ({g['mib_per_100']:+.4f} MiB/100 frames; {g['total_mib_from_start']:+.2f} "
              f"from frame 0)  objects {'constant' if r['objects_constant'] else 'CHANGED'} "
              f"{r['objects_after_first_frame']}  {r['gl_error_after']}")
    r = _in_subprocess("cycles", args)
    out["cycles"] = r
    g = r["growth"]
    print(f"cycles  {CYCLE_PROJECT:40s} {r['ms_per_cycle']:7.1f} ms/cycle  RSS {g['mib']:+7.3f} MiB over cycles "
          f"{g['from']}-{g['to']} ({g['mib_per_100']:+.4f} MiB/100 cycles; {g['total_mib_from_start']:+.2f} from "
          f"cycle 0)  fds {r['fds_growth_after_warmup']:+d}  objects "
          f"{'constant' if r['objects_constant'] else 'CHANGED'} {r['objects_per_cycle']}, "
          f"{r['objects_left_after_release']} left after release  {r['gl_errors_seen']}")
    r2 = _in_subprocess("cycles-shared", args)
    out["cycles_shared_context"] = r2
    g2 = r2["growth"]
    print(f"cycles  {'the same, one shared context':40s} {r2['ms_per_cycle']:7.1f} ms/cycle  RSS {g2['mib']:+7.3f} MiB "
          f"over cycles {g2['from']}-{g2['to']} ({g2['mib_per_100']:+.4f} MiB/100 cycles; "
          f"{g2['total_mib_from_start']:+.2f} from cycle 0)  fds {r2['fds_growth_after_warmup']:+d}  objects "
          f"{'constant' if r2['objects_constant'] else 'CHANGED'}, {r2['objects_left_after_release']} left after "
          f"release  {r2['gl_errors_seen']}")
    b = _in_subprocess("baseline", args)
    out["context_baseline"] = b
    gb = b["growth"]
    print(f"cycles  {'bare moderngl EGL context (baseline)':40s} {b['ms_per_cycle']:7.1f} ms/cycle  RSS "
          f"{gb['mib']:+7.3f} MiB over cycles {gb['from']}-{gb['to']} ({gb['mib_per_100']:+.4f} MiB/100 cycles; "
          f"{gb['total_mib_from_start']:+.2f} from cycle 0)")
    own = g["mib_per_100"] - gb["mib_per_100"]
    out["cycles_minus_baseline_mib_per_100"] = round(own, 4)
    print(f"cycle growth beyond the bare-context baseline: {own:+.4f} MiB/100 cycles")
    os.makedirs(os.path.dirname(os.path.abspath(args.output)), exist_ok=True)
    with open(args.output, "w") as fh:
        json.dump(out, fh, indent=1)
        fh.write("\n")
    print(f"wrote {os.path.relpath(args.output)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
