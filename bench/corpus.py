#!/usr/bin/env python
"""Nau3D's own example projects, each loaded and rendered with its real files: the corpus table.

For each project of ../shared/nau3d-projects (or $NAUSCAT_CORPUS): load it without --lenient (the
models folder ../shared/models allowed, scripts allowed, what scripts write going to a temporary
save folder), else with --lenient; render it small in a child process (a bound of 60 s, 2 frames);
and check that the image shows something (not one colour). A project that names a file missing from
Nau3D's own repository (bench/corpus_standins.py: Nau3D cannot render it from its repository either)
gets a third try: a temporary copy of its folder in which a stand-in made from another model of the
corpus replaces the missing file, rendered with --lenient. Outcomes:
  renders                   loads and renders without --lenient, and draws
  renders-lenient           loads only with --lenient (what was missing is listed), renders and draws
  renders-lenient-stand-in  renders with --lenient in the copy with a stand-in for the missing upstream file
  draws-nothing             renders but the image is one colour (a defect unless the project draws nothing)
  refused                   refused at load or at render, with the located reason
  crash / hang              (goal: none)
Each project is also in scope or not: OptiX/rt/optixPrime/embree passes, physics plugins, NVIDIA mesh
shaders, the geometryPI and profiler plugin passes are out of nauscat's scope and stay refused.

    python bench/corpus.py                      # writes bench/results/corpus.json and corpus.md
"""
from __future__ import annotations

import json
import os
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from corpus_standins import MISSING_UPSTREAM, describe, stand_in_copy  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
CORPUS = Path(os.environ.get("NAUSCAT_CORPUS", ROOT.parent / "shared" / "nau3d-projects"))
MODELS = CORPUS.parent / "models"
SIZE = 96
TIMEOUT = 60

CHILD = r"""
import json, os, pathlib, sys, tempfile, numpy as np, nauscat
from nauscat.errors import NauscatError
MAX_FRAMES = 30
path, lenient, size, models = sys.argv[1], sys.argv[2] == "1", int(sys.argv[3]), sys.argv[4]
compat = os.environ.get("NAUSCAT_GLSL_COMPAT") == "1"  # bench/glsl_compat.py: the --glsl-compat rewrites
try:
    project = nauscat.load(path, lenient=lenient, allow_outside=[models])
    with nauscat.Runtime(project, size=(size, size), allow_scripts=True, glsl_compat=compat) as rt, \
            tempfile.TemporaryDirectory() as saved:
        rt.save_folder = saved  # what scripts write (io.open, saveTexture) never lands in the corpus
        rt.render(2)
        frames = 2
        while rt.run_all and not rt.finished and frames < MAX_FRAMES:  # RUN_ALL: on to its end, if near
            rt.render(1)
            frames += 1
        img = rt.read()
        if img.ndim == 4:
            img = img[0]
        img = np.asarray(img, dtype=np.float64)[..., :3]
        distinct = int(len(np.unique(img.reshape(-1, 3), axis=0)))
        written = {p.name: p.read_bytes().count(b"\n") for p in sorted(pathlib.Path(saved).iterdir())}
        # a project whose every pass is a scene pass naming no scene asks for no drawing at all
        nothing_asked = all(p.pass_class in ("default", "depthmap", "depthmap2") and not p.scenes
                            for pl in project.pipelines for p in pl.passes)
        print(json.dumps({"ok": True, "distinct": distinct, "renderer": rt.ctx.info["GL_RENDERER"],
                          "frames": frames, "finished": rt.finished, "written": written,
                          "nothing_asked": nothing_asked,
                          "warnings": [str(d) for d in project.warnings + rt.diagnostics
                                       if d.severity == "warning"][:8]}))
except NauscatError as exc:
    errors = [str(d) for d in exc.errors]
    scope = next((e for e in errors if "cannot run" in e or "physics libraries" in e), None)
    print(json.dumps({"ok": False, "errors": errors[:3], "scope_error": scope}))
"""

# pass classes and libraries outside nauscat's scope (their projects stay refused, located)
OUT_OF_SCOPE = [("OptiX / rt passes", r'class\s*=\s*"?(rt|optix|optixPrime)\b'),
                ("embree passes", r'class\s*=\s*"?embree\b'),
                ("physics plugins", r"<physicsLib|\.plib\b"),
                ("NVIDIA mesh shaders", r'class\s*=\s*"?mesh\b'),
                ("geometryPI plugin pass", r'class\s*=\s*"?geometryPI\b'),
                ("profiler plugin pass", r'class\s*=\s*"?profiler\b')]


def scope_of(project: Path) -> str | None:
    """Why the project is out of scope (its first such feature), or None when it is in scope."""
    text = re.sub(r"<!--.*?-->", "", project.read_text(errors="replace"), flags=re.S)
    for label, pattern in OUT_OF_SCOPE:
        if re.search(pattern, text):
            return label
    return None


def run_child(path: Path, lenient: bool, models: Path) -> dict:
    t0 = time.monotonic()
    try:
        r = subprocess.run([sys.executable, "-c", CHILD, str(path), "1" if lenient else "0", str(SIZE), str(models)],
                           capture_output=True, text=True, timeout=TIMEOUT, cwd=ROOT)
    except subprocess.TimeoutExpired:
        return {"outcome": "hang", "seconds": float(TIMEOUT)}
    seconds = round(time.monotonic() - t0, 2)
    if r.returncode != 0 or not r.stdout.strip():
        return {"outcome": "crash", "seconds": seconds,
                "detail": (r.stderr.strip().splitlines() or ["(nothing)"])[-1]}
    out = json.loads(r.stdout.strip().splitlines()[-1])
    out["seconds"] = seconds
    return out


def classify(project: Path) -> dict:
    rel = str(project.relative_to(CORPUS))
    row = {"project": rel, "out_of_scope": scope_of(project)}
    for lenient in (False, True):
        out = run_child(project, lenient, MODELS)
        row["seconds"] = row.get("seconds", 0.0) + out["seconds"]
        if out.get("outcome") in ("hang", "crash"):
            row.update(outcome=out["outcome"], detail=out.get("detail", ""))
            return row
        if out["ok"]:
            # one colour is a defect, unless no pass asks to draw anything (script tests: their product
            # is what their scripts write, reported)
            drew = out["distinct"] > 1 or out["nothing_asked"]
            row.update(outcome=("renders" if not lenient else "renders-lenient") if drew else "draws-nothing",
                       distinct_colours=out["distinct"], warnings=out["warnings"], renderer=out["renderer"],
                       frames=out["frames"], finished=out["finished"], scripts_wrote=out["written"],
                       nothing_asked=out["nothing_asked"])
            return row
        row["errors" if not lenient else "lenient_errors"] = out["errors"]
        if out.get("scope_error"):  # the located refusal of the out-of-scope feature itself
            row["scope_error"] = out["scope_error"]
    row["outcome"] = "refused"
    if rel in MISSING_UPSTREAM:  # Nau3D's repository lacks a file it names: a stand-in, in a copy
        row["missing_upstream"] = describe(rel)
        with tempfile.TemporaryDirectory() as tmp:
            copied = stand_in_copy(CORPUS, rel, Path(tmp))
            out = run_child(copied, True, Path(tmp) / "models")
        row["seconds"] += out["seconds"]
        if out.get("outcome") in ("hang", "crash"):
            row.update(outcome=out["outcome"], detail=out.get("detail", ""))
        elif out["ok"]:
            row.update(outcome="renders-lenient-stand-in" if out["distinct"] > 1 else "draws-nothing",
                       distinct_colours=out["distinct"], warnings=out["warnings"], renderer=out["renderer"])
        else:
            row["stand_in_errors"] = [e.replace(tmp, "<copy>") for e in out["errors"]]
    return row


def short(message: str) -> str:
    """A message without the corpus path prefix, one line, for the table."""
    text = message.replace(str(CORPUS) + "/", "").replace(os.path.relpath(CORPUS, ROOT) + "/", "")
    return text.splitlines()[0].replace("|", "\\|")


def why(r: dict) -> str:
    text = ""
    if r.get("nothing_asked"):
        text = ("no pass names a scene: the image is the clear colour; its scripts wrote "
                + (", ".join(f"'{k}' ({n} lines)" for k, n in r["scripts_wrote"].items()) or "nothing")
                + f" in {r['frames']} frames{' (the run finished)' if r['finished'] else ''}. ")
    if r["outcome"] == "renders":
        return text
    if r["outcome"] == "renders-lenient":
        return text + "missing or unsupported without --lenient: " + \
            "; ".join(short(e)[:200] for e in r.get("errors", [])[:2])
    if r["outcome"] == "renders-lenient-stand-in":
        return f"stand-in for missing upstream {r['missing_upstream']}"
    if r["outcome"] == "refused":
        text = short(r.get("scope_error") or (r.get("errors") or r.get("lenient_errors") or ["?"])[0])[:240]
        if r.get("stand_in_errors"):
            text += f"; with a stand-in for missing upstream {r['missing_upstream']}: " \
                    f"{short(r['stand_in_errors'][0])[:240]}"
        return text
    return r.get("detail", "")


def main() -> int:
    projects = sorted(p for p in CORPUS.rglob("*.xml") if p.read_bytes()[:2000].find(b"<project") >= 0)
    rows = []
    start = time.monotonic()
    for i, project in enumerate(projects, 1):
        rows.append(classify(project))
        print(f"[corpus] {i}/{len(projects)} {rows[-1]['outcome']:<24} {rows[-1]['project']}", file=sys.stderr)
    counts: dict[str, int] = {}
    in_scope: dict[str, int] = {}
    for r in rows:
        counts[r["outcome"]] = counts.get(r["outcome"], 0) + 1
        if not r["out_of_scope"]:
            in_scope[r["outcome"]] = in_scope.get(r["outcome"], 0) + 1
    renderer = next((r["renderer"] for r in rows if r.get("renderer")), "?")
    out = ROOT / "bench" / "results"
    out.mkdir(parents=True, exist_ok=True)
    summary = {"counts": counts, "in_scope_counts": in_scope, "projects": len(rows),
               "in_scope": sum(in_scope.values()), "size": SIZE, "renderer": renderer,
               "seconds": round(time.monotonic() - start, 1), "rows": rows}
    (out / "corpus.json").write_text(json.dumps(summary, indent=2) + "\n")
    lines = [f"Renderer: {renderer}; {len(rows)} projects, {SIZE}x{SIZE}, 2 frames each.", "",
             "| project | scope | outcome | why / what was missing |", "|---|---|---|---|"]
    for r in rows:
        scope = f"out ({r['out_of_scope']})" if r["out_of_scope"] else "in"
        lines.append(f"| {r['project']} | {scope} | {r['outcome']} | {why(r)} |")
    lines += ["", f"counts: {json.dumps(counts)}", f"in scope: {json.dumps(in_scope)}"]
    (out / "corpus.md").write_text("\n".join(lines) + "\n")
    print(json.dumps({"counts": counts, "in_scope": in_scope}))
    return 0 if not (counts.get("crash") or counts.get("hang") or counts.get("draws-nothing")) else 1


if __name__ == "__main__":
    sys.exit(main())
