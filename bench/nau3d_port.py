#!/usr/bin/env python
"""The seed's scattering ports in Nau3D itself: each is exported with `nauscat export --nau3d`, the
export rendered by Nau3D (../shared/nau3d-engine/shot.sh, its GLUT demo under Xvfb on llvmpipe), and
compared with nauscat's render of the original project at the same size, as a screen shows them (RGB,
8 bits): the mean absolute difference in levels and the share of pixels with a channel more than 24
levels off. nauscat's render of the export is compared with that of the original too (the export
changes nothing nauscat draws). Nau3D is not installed in CI: this is a benchmark, not a test.

    python bench/nau3d_port.py            # writes bench/results/parity/nau3d-port.md and .json
"""
from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from PIL import Image

ROOT = Path(__file__).resolve().parents[1]
SHOT = Path(os.environ.get("NAU3D_SHOT", ROOT.parent / "shared" / "nau3d-engine" / "shot.sh"))
OUT = ROOT / "bench" / "results" / "parity"
SECONDS = 8  # Nau3D runs before the shot (the ports draw the same every frame)
# the GPU reference marches 128 x 64 samples per pixel: a frame takes seconds on llvmpipe, and under load
# the shot at 8 s could still show a frame drawn before the window had its size (the image squashed into
# the lower 360 rows, as measured once for sunrise/reference.xml#rising); it gets longer
SLOW = {"earth-from-space/reference.xml": 20, "sunrise/reference.xml": 20}
# (project, pipelines): the 2016 Nau3D port, and the Unity and GPU Gems ports, in both scenes
PORTS = [("earth-from-space/nau.xml", ("globe", "close", "limb")),
         ("earth-from-space/unity.xml", ("globe", "close", "limb")),
         ("earth-from-space/gpugems.xml", ("globe", "close", "limb")),
         ("sunrise/unity.xml", ("below", "rising", "high")),
         ("sunrise/gpugems.xml", ("below", "rising", "high")),
         # the other shipped projects, their default view
         ("earth-from-space/fixed.xml", ("globe",)), ("earth-from-space/unity-perpixel.xml", ("globe",)),
         ("sunrise/unity-perpixel.xml", ("rising",)), ("demo/earth.xml", ("perpixel",)),
         # the LUT ports and the GPU reference, in the three views of the scene
         ("earth-from-space/hillaire.xml", ("globe", "close", "limb")),
         ("earth-from-space/bruneton.xml", ("globe", "close", "limb")),
         ("earth-from-space/reference.xml", ("globe", "close", "limb")),
         # and at sunrise, inside the atmosphere (the LUT ports' per-frame quad passes read the camera there)
         ("sunrise/hillaire.xml", ("rising",)), ("sunrise/bruneton.xml", ("rising",)),
         ("sunrise/reference.xml", ("rising",))]
# Nau3D's stdout is a pipe: line-buffer it (stdbuf) so that its log is whole when shot.sh ends it
STDBUF = ["stdbuf", "-oL", "-eL"] if shutil.which("stdbuf") else []
# Nau3D's own harmless error: GLRenderTarget::addDepthTarget detaches the default depth before binding its
# framebuffer, so the call goes to the window's (once per render target with a <depth>)
KNOWN = "glFramebufferTexture(window-system framebuffer)"
LEVELS_OFF = 24


def nauscat(*args: str) -> subprocess.CompletedProcess:
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    return subprocess.run([sys.executable, "-m", "nauscat", *args], capture_output=True, text=True, env=env,
                          timeout=300)


def rgb(path: Path) -> np.ndarray:
    return np.asarray(Image.open(path).convert("RGB"), dtype=np.float64)


def compare(a: np.ndarray, b: np.ndarray) -> dict:
    if a.shape != b.shape:
        return {"error": f"sizes differ: {a.shape[1]}x{a.shape[0]} and {b.shape[1]}x{b.shape[0]}"}
    d = np.abs(a - b)
    return {"mean_levels": round(float(d.mean()), 3), "share_over_24": round(float((d.max(-1) > LEVELS_OFF).mean()), 5),
            "max_levels": int(d.max())}


def log_errors(log: Path) -> list[str]:
    text = log.read_text(errors="replace") if log.exists() else ""
    lines = text.splitlines()
    bad = [lines[i + 1] for i, line in enumerate(lines[:-1]) if "Type: Error" in line and KNOWN not in lines[i + 1]]
    return bad + [line for line in lines if ("error" in line.lower() and "OpenGL Debug" not in line
                                             and "Type: Error" not in line) or "exited before the shot" in line]


def one(project: str, pipeline: str, work: Path) -> dict:
    src = ROOT / "projects" / project
    row: dict = {"project": project, "pipeline": pipeline}
    folder = work / f"{project.replace('/', '_')}_{pipeline}"
    ex = nauscat("export", "--nau3d", f"{src}#{pipeline}", "-o", str(folder))
    if ex.returncode:
        return {**row, "outcome": "export refused", "why": ex.stderr.strip().splitlines()[-1]}
    exported = folder / src.name
    ours, ours_export, theirs = work / f"{folder.name}.nauscat.png", work / f"{folder.name}.export.png", \
        work / f"{folder.name}.nau3d.png"
    for target, what in ((ours, str(src)), (ours_export, str(exported))):
        r = nauscat("render", f"{what}#{pipeline}", "-o", str(target))
        if r.returncode:
            return {**row, "outcome": "nauscat refuses", "why": r.stderr.strip().splitlines()[-1]}
    t0 = time.perf_counter()
    seconds = SLOW.get(project, SECONDS)
    shot = subprocess.run([*STDBUF, "bash", str(SHOT), str(exported), str(theirs), str(seconds)], capture_output=True,
                          text=True, timeout=seconds + 60)
    row["nau3d_run_seconds"] = seconds
    row["nau3d_seconds"] = round(time.perf_counter() - t0, 1)
    errors = log_errors(Path(f"{theirs}.log"))
    row["nau3d_log_errors"] = errors[:5]
    if shot.returncode or not theirs.exists():
        return {**row, "outcome": "Nau3D fails", "why": (errors or ["(no error line in its log)"])[0]}
    a, b, c = rgb(ours), rgb(theirs), rgb(ours_export)
    row["nau3d_vs_nauscat"] = compare(b, a)
    row["export_vs_original_in_nauscat"] = compare(c, a)
    row["mean_rgb"] = {"nauscat": [round(float(x), 2) for x in a.reshape(-1, 3).mean(0)],
                       "nau3d": [round(float(x), 2) for x in b.reshape(-1, 3).mean(0)]}
    m = row["nau3d_vs_nauscat"]
    row["outcome"] = "matches" if m.get("mean_levels", 99) <= 3 and m.get("share_over_24", 1) <= 0.01 else "differs"
    return row


def table(rows: list[dict]) -> str:
    out = ["| project | pipeline | outcome | Nau3D vs nauscat: mean levels | share > 24 levels | max | "
           "export vs original (nauscat): mean | mean RGB nauscat | mean RGB Nau3D |", "|" + "---|" * 9]
    for r in rows:
        m, e = r.get("nau3d_vs_nauscat", {}), r.get("export_vs_original_in_nauscat", {})
        rgbs = r.get("mean_rgb", {})
        out.append(f"| `{r['project']}` | {r['pipeline']} | {r['outcome']}{': ' + r['why'] if 'why' in r else ''} | "
                   f"{m.get('mean_levels', '—')} | {_pct(m.get('share_over_24'))} | {m.get('max_levels', '—')} | "
                   f"{e.get('mean_levels', '—')} | {rgbs.get('nauscat', '—')} | {rgbs.get('nau3d', '—')} |")
    return "\n".join(out)


def _pct(x) -> str:
    return "—" if x is None else f"{100 * x:.2f} %"


def main() -> int:
    if not SHOT.exists():
        print(f"Nau3D's shot.sh is not at {SHOT} (set NAU3D_SHOT): nothing measured", file=sys.stderr)
        return 2
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for project, pipelines in PORTS:
            for pipeline in pipelines:
                rows.append(one(project, pipeline, Path(tmp)))
                print(json.dumps(rows[-1]), flush=True)
    OUT.mkdir(parents=True, exist_ok=True)
    (OUT / "nau3d-port.json").write_text(json.dumps(rows, indent=1) + "\n")
    matches = sum(r["outcome"] == "matches" for r in rows)
    (OUT / "nau3d-port.md").write_text(
        "# The scattering ports in Nau3D itself\n\n"
        f"`python bench/nau3d_port.py` ({time.strftime('%Y-%m-%d')}): each port exported with `nauscat export --nau3d "
        "PROJECT#PIPELINE`, rendered by Nau3D (its GLUT demo, `../shared/nau3d-engine/shot.sh`, under Xvfb on "
        f"llvmpipe, {SECONDS} s; {max(SLOW.values())} s for the GPU reference, whose frames take seconds) and by "
        "nauscat (the original project), both at the project's 512x512, compared as RGB 8-bit images. *matches*: "
        "mean ≤ 3 levels and ≤ 1 % of pixels more than 24 levels off. The export carries what Nau3D "
        "does differently (docs/nau3d-export.md): among others, it feeds RENDER_TARGET SIZE uniforms from attributes "
        "(Nau3D reads them as (0, 0)), sets a quad pass's camera with a default pass before it and names its light "
        "(Nau3D's quad pass sets neither).\n\n"
        f"**{matches} of {len(rows)}** views match.\n\n" + table(rows) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
