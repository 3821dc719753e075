"""Per-frame cost of every method of the scattering scenes against O'Neil's per-vertex original, by image size.

    python bench/frame_cost.py [--sizes 128,512,1024] [--views limb,rising] [--frames 9] [--rounds 3]
                               [--skip reference] [-o bench/results/frame_cost]

For each view (`limb`: earth-from-space, `rising`: sunrise) and size, every method the studies find in
the scene's folder (nauscat.studies.methods.discover; the GPU reference skipped unless asked) is loaded
with its own settings into one shared EGL context. The baseline is the method declaring bBaseline
(earth-from-space/unity.xml; sunrise/unity-r10.xml, the same shaders on the radius-10 scene), run as
O'Neil's original: 2 samples, spheres of 96 x 64 (ORIGINAL, where it has those constants; unity-r10's own
default is 256 x 128), as bench/lut_ports.py and issue 27 measure it; every other method with its own
settings. After the
first frames (the precomputation, compiled shaders) and --warmup frames, --rounds rounds of --frames
frames are timed, the methods in turn frame by frame (so the load of a shared machine falls on all of
them alike), each frame between two ctx.finish() calls with a wall clock (time.perf_counter) and with
the process CPU time (llvmpipe's threads included: less sensitive to the other programs on the
machine). Per round, each method's median; reported: each method's median over the rounds, and the
median over the rounds of its ratio to the baseline in that round (wall clock and CPU time). The JSON
keeps every round; the Markdown table is what README/docs quote.

Errors against the truth are not measured here: `nauscat bench` and `--error-budget` do, for the
same tunables."""
from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

VIEWS = {"limb": "earth-from-space", "rising": "sunrise"}
ORIGINAL = dict(SAMPLES=2, EARTH_SLICES=96, EARTH_STACKS=64, SKY_SLICES=96, SKY_STACKS=64)


def methods_of(view: str, skip: set[str]) -> tuple[str, dict[str, str]]:
    """(the baseline's name, {method: project path}) for a view."""
    import nauscat
    from nauscat.studies import methods as M

    found, _ = M.discover(ROOT / "projects" / VIEWS[view], view)
    paths = {m.name: m.path for m in found if m.name not in skip}
    baseline = [n for n, p in paths.items()
                if nauscat.load(p).user_values.get("RENDERER", {}).get("bBaseline")]
    if len(baseline) != 1:
        raise SystemExit(f"{view}: expected one method declaring bBaseline, found {baseline}")
    return baseline[0], paths


def time_view(ctx, view: str, size: int, frames: int, warmup: int, rounds: int, skip: set[str]) -> dict:
    import nauscat

    baseline, paths = methods_of(view, skip)
    runtimes = {}
    try:
        for name, path in paths.items():
            project = nauscat.load(path)
            if name == baseline:
                project = nauscat.load(path, defines={k: v for k, v in ORIGINAL.items() if k in project.constants})
            runtimes[name] = nauscat.Runtime(project, size=(size, size), pipeline=view, ctx=ctx)
            runtimes[name].prepare()
        for rt in runtimes.values():
            rt.render(1 + warmup)  # the precomputation (RUN_ONCE) and the warm-up
        ctx.finish()
        per_round = []
        for _ in range(rounds):
            wall = {n: [] for n in runtimes}
            cpu = {n: [] for n in runtimes}
            for _ in range(frames):
                for name, rt in runtimes.items():
                    ctx.finish()
                    t0, c0 = time.perf_counter(), time.process_time()
                    rt.render(1)
                    ctx.finish()
                    wall[name].append(time.perf_counter() - t0)
                    cpu[name].append(time.process_time() - c0)
            per_round.append({n: {"wall_ms": 1000 * statistics.median(wall[n]),
                                  "cpu_ms": 1000 * statistics.median(cpu[n])} for n in runtimes})
    finally:
        for rt in runtimes.values():
            rt.release()
    out = {"view": view, "scene": VIEWS[view], "size": [size, size], "baseline": baseline,
           "baseline_project": os.path.relpath(paths[baseline], ROOT), "baseline_defines": ORIGINAL,
           "rounds": per_round, "methods": {}}
    for name in runtimes:
        ratios = [r[name]["wall_ms"] / r[baseline]["wall_ms"] for r in per_round]
        cpu_ratios = [r[name]["cpu_ms"] / r[baseline]["cpu_ms"] for r in per_round]
        out["methods"][name] = {
            "project": os.path.relpath(paths[name], ROOT),
            "wall_ms": statistics.median(r[name]["wall_ms"] for r in per_round),
            "cpu_ms": statistics.median(r[name]["cpu_ms"] for r in per_round),
            "ratio": statistics.median(ratios), "cpu_ratio": statistics.median(cpu_ratios),
            "ratio_per_round": ratios}
    return out


def table(results: list[dict]) -> str:
    sizes = sorted({r["size"][0] for r in results})
    lines = []
    for view in dict.fromkeys(r["view"] for r in results):
        rows = {r["size"][0]: r for r in results if r["view"] == view}
        any_row = next(iter(rows.values()))
        base = any_row["baseline"]
        lines.append(f"**{view}** ({any_row['scene']}; baseline `{any_row['baseline_project']}` as O'Neil's original: 2 "
                     "samples, 96 x 64 spheres): wall-clock ratio to the baseline, CPU-time ratio in brackets")
        lines.append("")
        lines.append("| method | " + " | ".join(f"{s}²" for s in sizes) + " |")
        lines.append("|---|" + "---|" * len(sizes))
        cells = [f"{rows[s]['methods'][base]['wall_ms']:.2f} ms ({rows[s]['methods'][base]['cpu_ms']:.2f} ms CPU)"
                 if s in rows else "–" for s in sizes]
        lines.append(f"| {base} (baseline) | " + " | ".join(cells) + " |")
        for name in any_row["methods"]:
            if name == base:
                continue
            cells = [f"{rows[s]['methods'][name]['ratio']:.2f}× ({rows[s]['methods'][name]['cpu_ratio']:.2f}×)"
                     if s in rows else "–" for s in sizes]
            lines.append(f"| {name} | " + " | ".join(cells) + " |")
        lines.append("")
    return "\n".join(lines)


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--sizes", default="128,512,1024")
    ap.add_argument("--views", default="limb,rising")
    ap.add_argument("--frames", type=int, default=9, help="timed frames per method and round")
    ap.add_argument("--warmup", type=int, default=2)
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--skip", default="reference", help="methods left out (comma-separated; '' for none)")
    ap.add_argument("-o", "--output", default=str(ROOT / "bench" / "results" / "frame_cost"))
    args = ap.parse_args(argv)
    from nauscat.render.gl.context import create_standalone

    ctx = create_standalone()
    skip = {s for s in args.skip.split(",") if s}
    results = []
    for view in args.views.split(","):
        for size in (int(s) for s in args.sizes.split(",")):
            print(f"[frame_cost] {view} {size}x{size} ...", file=sys.stderr, flush=True)
            results.append(time_view(ctx, view, size, args.frames, args.warmup, args.rounds, skip))
    load = os.getloadavg()
    meta = {"renderer": ctx.info["GL_RENDERER"], "gl_version": ctx.info["GL_VERSION"],
            "lp_num_threads": os.environ.get("LP_NUM_THREADS"), "cpu_count": os.cpu_count(),
            "python": platform.python_version(), "date": time.strftime("%Y-%m-%dT%H:%M:%S%z"),
            "load_average_after": load, "frames": args.frames, "rounds": args.rounds, "warmup": args.warmup,
            "git": subprocess.run(["git", "-C", str(ROOT), "rev-parse", "--short", "HEAD"], capture_output=True,
                                  text=True).stdout.strip()}
    ctx.release()
    folder = Path(args.output)
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "frame_cost.json").write_text(json.dumps({"meta": meta, "method": __doc__, "results": results}, indent=2))
    text = table(results)
    note = (f"{meta['renderer']}, {meta['cpu_count']} CPUs, LP_NUM_THREADS {meta['lp_num_threads'] or 'unset'}, "
            f"git {meta['git']}, {meta['date']}; {args.rounds} rounds of {args.frames} frames, methods in turn frame "
            f"by frame; load average after the run {load[0]:.1f} (a shared machine: the ratios, taken within "
            "each round, are what to read)\n\n")
    (folder / "frame_cost.md").write_text("# Per-frame cost by size (bench/frame_cost.py)\n\n" + note + text)
    print(text)


if __name__ == "__main__":
    main()
