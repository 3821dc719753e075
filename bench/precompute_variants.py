"""Bruneton's warm precomputation under two settings of its tunables, interleaved in one process.

    python bench/precompute_variants.py [--rounds 4] [--view limb] [--before DENSITY_AZIMUTHS_HIGH=8]
                                        [--after DENSITY_AZIMUTHS_HIGH=4] [-o bench/results/precompute_variants.json]

Both Runtimes share one EGL context; after their first frames (shaders compiled), each round reruns
every RUN_ONCE pass of one, then of the other (studies.bench.precompute_time: each pass between
ctx.finish() calls, wall clock), so the load of a shared machine falls on both alike. Reported: each
setting's median total over the rounds, the ratio of the medians, each round's ratio, and the median
of each pass. The errors of the two settings against the truth are `nauscat bench`'s (the tunables
are swept there)."""
from __future__ import annotations

import argparse
import json
import os
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

PROJECTS = {"limb": "earth-from-space", "rising": "sunrise"}


def _defines(text: str) -> dict[str, float]:
    return {k: float(v) for k, v in (item.split("=") for item in text.split(",") if item)}


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--view", default="limb", choices=sorted(PROJECTS))
    ap.add_argument("--before", default="DENSITY_AZIMUTHS_HIGH=8")
    ap.add_argument("--after", default="DENSITY_AZIMUTHS_HIGH=4")
    ap.add_argument("--rounds", type=int, default=4)
    ap.add_argument("-o", "--output", default=str(ROOT / "bench" / "results" / "precompute_variants.json"))
    args = ap.parse_args(argv)
    import nauscat
    from nauscat.render.gl.context import create_standalone
    from nauscat.studies import bench as B

    ctx = create_standalone()
    path = str(ROOT / "projects" / PROJECTS[args.view] / "bruneton.xml")
    settings = {"before": _defines(args.before), "after": _defines(args.after)}
    runtimes = {k: nauscat.Runtime(nauscat.load(path, defines=d), size=(64, 64), pipeline=args.view, ctx=ctx)
                for k, d in settings.items()}
    for rt in runtimes.values():
        rt.render(2)
    totals = {k: [] for k in runtimes}
    passes = {k: {} for k in runtimes}
    for _ in range(args.rounds):
        for k, rt in runtimes.items():
            total, per_pass = B.precompute_time(rt, repeats=1)
            totals[k].append(total)
            for name, seconds in per_pass.items():
                passes[k].setdefault(name, []).append(seconds)
    for rt in runtimes.values():
        rt.release()
    medians = {k: statistics.median(v) for k, v in totals.items()}
    result = {"view": args.view, "project": os.path.relpath(path, ROOT), "settings": settings,
              "median_ms": {k: 1000 * v for k, v in medians.items()},
              "ratio_after_before": medians["after"] / medians["before"],
              "ratio_per_round": [a / b for a, b in zip(totals["after"], totals["before"])],
              "totals_ms": {k: [1000 * t for t in v] for k, v in totals.items()},
              "passes_median_ms": {k: {n: 1000 * statistics.median(v) for n, v in p.items()} for k, p in passes.items()},
              "renderer": ctx.info["GL_RENDERER"], "cpu_count": os.cpu_count(), "load_average_after": os.getloadavg(),
              "date": time.strftime("%Y-%m-%dT%H:%M:%S%z"), "method": __doc__}
    ctx.release()
    Path(args.output).parent.mkdir(parents=True, exist_ok=True)
    Path(args.output).write_text(json.dumps(result, indent=2))
    print(f"before {medians['before'] * 1000:.0f} ms, after {medians['after'] * 1000:.0f} ms: "
          f"{result['ratio_after_before']:.2f}x (rounds {', '.join(f'{r:.2f}' for r in result['ratio_per_round'])})")


if __name__ == "__main__":
    main()
