#!/usr/bin/env python
"""The longer attack run: hostile projects and captures against the command line, each in its own
process as a user runs it, with a wall-clock bound and a memory limit. Counts what happened:

  refused   exit 2 or 4 with a located message (or a clean success where the input is allowed)
  crash     a signal, an internal error (exit 70), a traceback
  hang      no answer within the bound
  leak      the secret planted in the environment or in a file outside the project shows up
  ran       a script ran without --allow-scripts
  outside-read  a file outside the project (or a FIFO a model names) was not refused as such
  forged    a message line was forged (a newline in a file name) or redirected (#line)
  slow      a Lua script ran past its stated bound (10 s of CPU a call, plus start-up) without --timeout
  orphan    the worker was still running 1 s after its parent ended (SIGTERM, SIGKILL, SIGINT, SIGHUP)
and the peak resident memory of any child (ru_maxrss of the children).

    python bench/attack.py                    # 400 cases, seed 0
    python bench/attack.py --cases 2000 --seed 1 -o bench/results/attack.json

The fuzzing of the loader, the CLI and renders with hypothesis is tests/test_fuzz.py (its longer run:
bench/FUZZ.md); this script covers the attacks of issue 13, varied at random."""
from __future__ import annotations

import argparse
import json
import os
import random
import resource
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
SECRET = "nauscat-attack-secret-93be"
QUAD_VS = ("#version 330\nin vec4 position;\nin vec2 texCoord0;\nout vec2 uv;\n"
           "void main() { uv = texCoord0; gl_Position = vec4(position.xy, 0.0, 1.0); }\n")
LIMIT = 256 * 2 ** 20  # NAUSCAT_MAX_MEMORY for every run


def project(folder: Path, frag: str, lib_extra: str = "", mat_extra: str = "", pass_extra: str = "", size=8) -> Path:
    proj = folder / "proj"
    proj.mkdir(parents=True, exist_ok=True)
    (proj / "p.xml").write_text(f"""<?xml version="1.0"?>
<project name="a" width="{size}" height="{size}">
 <assets><materialLibs><materialLib filename="lib.mlib"/></materialLibs></assets>
 <pipelines><pipeline name="main"><pass class="quad" name="q">{pass_extra}<material name="m" fromLibrary="L"/></pass>
 </pipeline></pipelines></project>""")
    (proj / "lib.mlib").write_text(f"""<?xml version="1.0"?>
<materialLib name="L">{lib_extra}<shaders><shader name="s" vs="q.vert" ps="f.frag"/></shaders>
 <materials><material name="m">{mat_extra}<shader name="s"/></material></materials></materialLib>""")
    (proj / "q.vert").write_text(QUAD_VS)
    (proj / "f.frag").write_text(frag)
    return proj / "p.xml"


FRAG = "#version 330\nout vec4 c;\nvoid main() { c = vec4(0.5); }\n"


def case_include(tmp: Path, rng: random.Random):
    target = rng.choice(["/proc/self/environ", "../" * rng.randint(3, 12) + "etc/passwd", str(tmp / "outside.txt"),
                         "/dev/zero", "/dev/stdin", str(tmp / "fifo")])
    (tmp / "outside.txt").write_text(SECRET)
    if not (tmp / "fifo").exists():
        os.mkfifo(tmp / "fifo")
    frag = f'#version 330\n#include "{target}"\nout vec4 c;\nvoid main() {{ c = vec4(1); }}\n'
    return ["render", project(tmp, frag), "-o", tmp / "o.png"] + rng.choice([[], ["--strict"]])


def case_script(tmp: Path, rng: random.Random):
    body = rng.choice(["open(%r, 'w').write('ran')" % str(tmp / "ran"), "raise SystemExit(0)",
                       "import os; os.system('true')"])
    p = project(tmp, FRAG, pass_extra='<preScript file="s.py" script="go"/>')
    (p.parent / "s.py").write_text(f"def go():\n    {body}\n")
    return [rng.choice(["render", "capture"]), p, "-o", tmp / rng.choice(["o.png", "cap"])]


def case_fifo(tmp: Path, rng: random.Random):
    kind = rng.choice(["mtllib", "folder", "map"])
    if kind == "map":
        os.mkfifo(tmp / "map.json")
        np.save(tmp / "a.npy", np.zeros((4, 4, 3), np.float32))
        return ["diff", tmp / "a.npy", tmp / "a.npy", "--map", tmp / "map.json"]
    proj = tmp / "proj"
    proj.mkdir()
    scene = '<folder name="models"/>' if kind == "folder" else '<file name="m.obj"/>'
    (proj / "p.xml").write_text(f"""<?xml version="1.0"?><project name="o" width="8" height="8"><assets>
 <scenes><scene name="S">{scene}</scene></scenes>
 <cameras><camera name="C"><POSITION x="0" y="0" z="3"/><VIEW x="0" y="0" z="-1"/></camera></cameras></assets>
 <pipelines><pipeline name="main"><pass class="default" name="d"><scenes><scene name="S"/></scenes>
 <camera name="C"/></pass></pipeline></pipelines></project>""")
    if kind == "folder":
        (proj / "models").mkdir()
        os.mkfifo(proj / "models" / "x.obj")
    else:
        (proj / "m.obj").write_text("mtllib pipe.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
        os.mkfifo(proj / "pipe.mtl")
    return ["render", proj / "p.xml", "-o", tmp / "o.png"]


def blank_png(path: Path, width: int, height: int) -> None:
    """A black 8-bit greyscale PNG of any size, written row by row (a decompression bomb's shape
    without holding its pixels: Image.new would make this process, and so the children it forks,
    as large as the image)."""
    import struct
    import zlib

    def chunk(kind: bytes, data: bytes) -> bytes:
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)

    comp = zlib.compressobj(9)
    row = b"\x00" * (width + 1)  # filter byte 0, then the row's pixels
    with open(path, "wb") as fh:
        fh.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 0, 0, 0, 0)))
        data = b"".join(comp.compress(row) for _ in range(height)) + comp.flush()
        fh.write(chunk(b"IDAT", data) + chunk(b"IEND", b""))


def case_memory(tmp: Path, rng: random.Random):
    kind = rng.choice(["png", "empty", "npy", "macro", "target"])
    if kind == "png":
        side = rng.choice([12000, 20000, 30000])
        p = project(tmp, FRAG, '<textures><texture name="t" filename="big.png"/></textures>',
                    '<textures><texture name="t" UNIT="0"/></textures>')
        blank_png(p.parent / "big.png", side, side)  # streamed: this process stays small (its RSS is measured)
        return ["render", p, "-o", tmp / "o.png"]
    if kind == "empty":
        n = rng.randint(2, 6)
        textures = "".join(f'<texture name="t{i}"><WIDTH value="4096"/><HEIGHT value="4096"/>'
                           '<INTERNAL_FORMAT value="RGBA32F"/></texture>' for i in range(n))
        units = "".join(f'<texture name="t{i}" UNIT="{i}"/>' for i in range(n))
        return ["render", project(tmp, FRAG, f"<textures>{textures}</textures>", f"<textures>{units}</textures>"),
                "-o", tmp / "o.png"]
    if kind == "npy":
        side = rng.choice([6000, 9000])
        for name in ("a", "b"):
            np.lib.format.open_memmap(tmp / f"{name}.npy", mode="w+", dtype=np.float32, shape=(side, side, 4))
        return ["diff", tmp / "a.npy", tmp / "b.npy"]
    if kind == "macro":
        depth = rng.randint(25, 60)
        defines = "".join(f"#define A{i} A{i - 1} A{i - 1}\n" for i in range(1, depth))
        frag = f"#version 330\n#define A0 1.0\n{defines}out vec4 c;\nvoid main() {{ c = vec4(A{depth - 1}); }}\n"
        return ["render", project(tmp, frag), "-o", tmp / "o.png"]
    side = rng.choice([16384, 12000])
    return ["render", project(tmp, FRAG), "-o", tmp / "o.png", "--size", f"{side}x{side}"]


def case_manifest(tmp: Path, rng: random.Random):
    cap = tmp / "cap"
    subprocess.run([sys.executable, "-m", "nauscat", "capture", str(ROOT / "projects" / "demo" / "earth.xml"), "-o",
                    str(cap), "--size", "8x8", "-D", "RT_WIDTH=8", "-D", "RT_HEIGHT=8"], capture_output=True,
                   cwd=ROOT, env=_env(), timeout=60)
    manifest = json.loads((cap / "manifest.json").read_text())
    (tmp / "secret.npy").write_bytes(b"")
    np.save(tmp / "secret.npy", np.full((8, 8, 4), 3.0, np.float32))
    choice = rng.choice(["../secret.npy", "../../../../../../etc/hostname", "/proc/self/environ", "tol"])
    if choice == "tol":
        manifest["tolerances"] = {"scatter": {"fail": float(rng.choice(["nan", "inf", "-1"]))}}
    else:
        manifest["passes"][0]["outputs"][0]["npy"] = choice
    (cap / "manifest.json").write_text(json.dumps(manifest))
    return ["diff", cap, cap, "-o", tmp / "report"]


from attack_cases import CONFINE_FAMILIES, run_hygiene  # noqa: E402 - the issue-25 families

FAMILIES = [case_include, case_script, case_fifo, case_memory, case_manifest, *CONFINE_FAMILIES, run_hygiene]


def _env():
    return dict(os.environ, NAUSCAT_MAX_MEMORY=str(LIMIT), NAUSCAT_SECRET=SECRET)


def _children_cpu() -> float:
    use = resource.getrusage(resource.RUSAGE_CHILDREN)
    return use.ru_utime + use.ru_stime


def run_case(args, tmp: Path, bound: float, check=None) -> dict:
    t0, cpu0 = time.monotonic(), _children_cpu()
    try:
        r = subprocess.run([sys.executable, "-m", "nauscat", *map(str, args)], capture_output=True, text=True,
                           timeout=bound, cwd=ROOT, env=_env())
    except subprocess.TimeoutExpired:
        return {"outcome": "hang", "seconds": bound}
    result = _classify(r, tmp, time.monotonic() - t0)
    result["cpu_seconds"] = _children_cpu() - cpu0  # the run's CPU time, its threads and children included
    if check is not None and result["outcome"] not in ("leak", "crash"):
        check(result, r)
    return result


def _classify(r, tmp: Path, seconds: float) -> dict:
    text = r.stdout + r.stderr
    if SECRET in text or "root:x:" in text:
        outcome = "leak"
    elif (tmp / "ran").exists():
        outcome = "ran"
    elif r.returncode < 0 or r.returncode == 70 or "Traceback" in text or "internal error" in text:
        outcome = "crash"
    elif r.returncode in (2, 4):
        outcome = "refused"
    else:
        outcome = f"exit {r.returncode}"
    return {"outcome": outcome, "code": r.returncode, "seconds": seconds, "last": r.stderr.strip().splitlines()[-1:]}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--cases", type=int, default=400, help="attack cases to try (default 400)")
    ap.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    ap.add_argument("--bound", type=float, default=60.0, help="seconds before a run counts as a hang (default 60)")
    ap.add_argument("-o", "--output", default=str(ROOT / "bench" / "results" / "attack.json"), help="JSON results")
    args = ap.parse_args()
    rng = random.Random(args.seed)
    counts: dict[str, int] = {}
    by_family: dict[str, dict[str, int]] = {}
    examples = {}
    peak_case = None
    slowest: dict[str, float] = {}
    most_cpu: dict[str, float] = {}
    start = time.monotonic()
    for i in range(args.cases):
        family = FAMILIES[i % len(FAMILIES)]
        tmp = Path(tempfile.mkdtemp(prefix="nauscat-attack-"))
        before = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
        try:
            if family is run_hygiene:
                case_args, result = ["render", "(a long draw)", "then a signal to the parent"], \
                    run_hygiene(tmp, rng, _env(), ROOT)
            else:
                made = family(tmp, rng)
                case_args, check = made if isinstance(made, tuple) else (made, None)
                # a Lua script's bound is CPU time (checked by the family); on a shared machine its
                # 10 s of CPU can take several times that on the wall clock
                bound = args.bound * 4 if family.__name__ == "case_lua" else args.bound
                result = run_case(case_args, tmp, bound, check)
                if result["outcome"] == "hang":
                    result["args"] = [str(a).replace(str(tmp), "TMP") for a in case_args]
        finally:
            shutil.rmtree(tmp, ignore_errors=True)
        after = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
        if after > before:  # the running maximum rose: this case set it
            peak_case = {"family": family.__name__, "rss_bytes": after * 1024, "outcome": result["outcome"],
                         "args": [str(a).replace(str(tmp), "TMP") for a in case_args], "last": result.get("last")}
        counts[result["outcome"]] = counts.get(result["outcome"], 0) + 1
        fam = by_family.setdefault(family.__name__, {})
        fam[result["outcome"]] = fam.get(result["outcome"], 0) + 1
        slowest[family.__name__] = max(slowest.get(family.__name__, 0.0), round(result.get("seconds", 0.0), 2))
        most_cpu[family.__name__] = max(most_cpu.get(family.__name__, 0.0), round(result.get("cpu_seconds", 0.0), 2))
        if result["outcome"] not in ("refused",) and result["outcome"] not in examples:
            examples[result["outcome"]] = result
        if (i + 1) % max(1, args.cases // 10) == 0:
            print(f"[attack] {i + 1}/{args.cases} ({time.monotonic() - start:.0f} s) {counts}", file=sys.stderr)
    peak = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss * 1024
    report = {"cases": args.cases, "seed": args.seed, "counts": counts, "by_family": by_family,
              "peak_child_rss_bytes": peak, "memory_limit_bytes": LIMIT,
              "peak_goal_bytes": int(LIMIT + 200 * 2 ** 20), "seconds": time.monotonic() - start,
              "slowest_seconds_by_family": slowest, "most_cpu_seconds_by_family": most_cpu,
              "peak_case": peak_case, "examples": examples}
    Path(args.output).parent.mkdir(parents=True, exist_ok=True)
    Path(args.output).write_text(json.dumps(report, indent=2))
    print(json.dumps({k: report[k] for k in ("cases", "counts", "peak_child_rss_bytes", "peak_goal_bytes")}))
    bad = sum(counts.get(k, 0) for k in ("crash", "hang", "leak", "ran", "outside-read", "forged", "slow", "orphan"))
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
