"""How long the quick studies take: `nauscat bench --quick` with an empty cache (cold: every
reference computed) and `nauscat stability --quick`, each as a user runs it (the installed command in
a fresh process). Records the wall time, the CPU time of the command and all its processes (user +
system, from the kernel's accounting of the finished children), and the load average before and after,
since a shared machine's other work stretches the wall time but not the CPU time.

    python bench/quick_timing.py [-o bench/results/quick_timing.json] [--only bench|stability]
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import resource
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
GOALS = {"bench": 60.0, "stability": 30.0}  # seconds on two cores (issues 26 and 27)


def timed(cmd: list[str], env: dict) -> dict:
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    load0 = os.getloadavg()
    t0 = time.perf_counter()
    proc = subprocess.run(cmd, env=env, cwd=ROOT, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    if proc.returncode != 0:
        sys.stderr.write(proc.stdout[-2000:] + proc.stderr[-4000:])
        raise SystemExit(f"{' '.join(cmd)}: exit {proc.returncode}")
    return {"command": " ".join(cmd[1:]), "wall_s": round(wall, 1), "cpu_s": round(cpu, 1),
            "load_average_before": [round(x, 2) for x in load0],
            "load_average_after": [round(x, 2) for x in os.getloadavg()],
            "last_line": proc.stdout.strip().splitlines()[-1] if proc.stdout.strip() else ""}


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("-o", "--output", default=str(ROOT / "bench" / "results" / "quick_timing.json"))
    ap.add_argument("--only", choices=["bench", "stability"])
    args = ap.parse_args(argv)
    nauscat = [sys.executable, "-m", "nauscat"]
    out = {"machine": {"cpu_count": os.cpu_count(), "python": platform.python_version(),
                       "date": time.strftime("%Y-%m-%dT%H:%M:%S%z"),
                       "note": "a machine shared with other work: compare cpu_s as well as wall_s"},
           "goals_s": GOALS, "runs": {}}
    with tempfile.TemporaryDirectory(prefix="nauscat-quick-") as tmp:
        env = dict(os.environ, NAUSCAT_CACHE=os.path.join(tmp, "cache"), PYTHONPATH=str(ROOT))
        for name in ("bench", "stability"):
            if args.only and name != args.only:
                continue
            shutil.rmtree(env["NAUSCAT_CACHE"], ignore_errors=True)  # cold: nothing cached
            run = timed(nauscat + [name, "--quick", "-o", os.path.join(tmp, name)], env)
            run["goal_met"] = run["wall_s"] <= GOALS[name]
            out["runs"][name] = run
            print(f"{name} --quick: {run['wall_s']} s wall, {run['cpu_s']} s CPU (goal {GOALS[name]:g} s); "
                  f"load {run['load_average_before'][0]} -> {run['load_average_after'][0]}", file=sys.stderr)
    previous = json.loads(Path(args.output).read_text()) if args.only and os.path.exists(args.output) else {}
    if previous:  # one command measured again: the other's run and the earlier records stay
        previous.get("runs", {}).update(out["runs"])
        out = {**previous, "machine": out["machine"], "runs": previous["runs"]}
    Path(args.output).write_text(json.dumps(out, indent=1) + "\n")
    print(args.output)


if __name__ == "__main__":
    main()
