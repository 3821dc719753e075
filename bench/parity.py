#!/usr/bin/env python
"""Parity with Nau3D itself: each project rendered by Nau3D (../shared/nau3d-engine/shot.sh, its GLUT
demo under Xvfb on llvmpipe) and by nauscat at the same size, compared as a screen shows them.

For each project of the corpus folders given (default ../shared/nau3d-projects), in nauscat's scope
(bench/corpus.py's list of out-of-scope features):
  1. Nau3D: shot.sh PROJECT.xml SHOT.png 8 (cached under --cache, default /tmp/parity/nau3d: a rerun
     only compares); a window of one colour (Nau3D still loading on a busy machine) or one not yet
     reshaped to the project's size is shot again after 30 s, then 60 s. Its window is the project's size (640x360 when it sets none). Exit 3 is "Nau3D
     itself fails", with the last line of its log before the exit.
  2. nauscat, in a child process at the shot's size (or the project's, when Nau3D failed): loaded
     without --lenient (the models folder allowed, scripts allowed, writing to a temporary folder), or,
     when refused, with --lenient (what Nau3D would do instead is then in its warnings); 3 frames; the
     screen after each pass of the last frame is kept.
  3. compared (nauscat.comparison.screen): RGB, mean |difference| in levels, pixels off by > 24,
     FLIP. Matches: mean <= 3 levels and <= 1 % of pixels off. Otherwise the first pass whose own
     pixels differ is named; a difference explained (EXPLAINED: why, and the test on nauscat's side
     that pins nauscat's behaviour) is "differs-explained".
Writes bench/results/parity/<name>.json and .md and a contact sheet <name>.png (Nau3D | nauscat |
heat map, 0 black .. 64 levels red), rows of the projects both draw.

    python bench/parity.py                                     # the shared corpus -> parity/shared.*
    python bench/parity.py --name nau --corpus /tmp/naugit/projects --models /tmp/naugit/models
"""
from __future__ import annotations

import argparse
import json
import os
import re
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(Path(__file__).resolve().parent))
from corpus import scope_of  # noqa: E402

from nauscat.comparison import screen  # noqa: E402

CORPUS = Path(os.environ.get("NAUSCAT_CORPUS", ROOT.parent / "shared" / "nau3d-projects"))
SHARED = CORPUS.parent
SHOT = SHARED / "nau3d-engine" / "shot.sh"
FRAMES = 3
SHOT_WAITS = (8, 30, 60)  # seconds of running before Nau3D's window is shot (retried while uniform)
TIMEOUT = 180

CHILD = r"""
import json, sys, tempfile, numpy as np, nauscat
from nauscat.errors import NauscatError
from nauscat.project.plan import OUTPUT
path, lenient, w, h, models, out, frames = sys.argv[1], sys.argv[2] == "1", int(sys.argv[3]), \
    int(sys.argv[4]), sys.argv[5], sys.argv[6], int(sys.argv[7])
try:
    project = nauscat.load(path, lenient=lenient, allow_outside=[models])
    names, states = [], []
    with nauscat.Runtime(project, size=(w, h) if w else None, allow_scripts=True) as rt, \
            tempfile.TemporaryDirectory() as saved:
        rt.save_folder = saved
        def observe(p, seconds):
            if OUTPUT in rt.pass_targets(p):
                names.append(p.name); states.append(rt.read(OUTPUT))
        rt.render(frames, observer=observe)
        final = rt.read(OUTPUT)
        np.save(out + "/final.npy", final)
        np.savez(out + "/states.npz", *states)
        warnings = [str(d) for d in project.warnings + rt.diagnostics if d.severity == "warning"]
    print(json.dumps({"ok": True, "names": names, "warnings": warnings}))
except NauscatError as exc:
    print(json.dumps({"ok": False, "errors": [str(d) for d in exc.errors][:3]}))
"""

# project (relative to its corpus) -> (why nauscat's render differs from Nau3D's, the test that pins it)
SHRUNK = ("Nau3D leaves the sampler array tex1, which the compiler shrank to one element, unset "
          "(GLUniform::setValues copies a one-element array from the value object's address, not its data), "
          "so its right quarter is black where nauscat samples T1_0 (red), as the library says; nauscat warns, "
          "located",
          "tests/test_parity.py::test_a_sampler_array_shrunk_to_one_element_is_set_and_nau3d_differs_located")
ANIMATED = ("animated by a looping TimeSensor: the picture is the animation at the time since the project was "
            "loaded, which a window shot does not fix (Nau3D's clock starts seconds before the shot, a loaded "
            "machine's seconds)")
EXPLAINED: dict[str, tuple[str, str]] = {
    "testArrayOfTextures - 2/testArrayOfTextures.xml": SHRUNK,
    "testInterpolator/testInterpolator.xml": (
        ANIMATED, "tests/test_scripts.py::test_a_time_sensor_moves_a_scene_through_an_interpolator"),
    "ogreTests/ogreposetest2.xml": (ANIMATED, "tests/test_events.py::test_animate_plays_an_ogre_pose_animation"),
}


# projects whose picture is random content (a RANDOM_* texture drawn as it is): compared by statistics,
# per channel mean and standard deviation within STAT_LEVELS, not pixel by pixel
RANDOM = {"textureWrap/textureWrap.xml":
          "tests/test_parity.py::test_random_uniform_content_has_the_uniform_distributions_statistics"}
STAT_LEVELS = 3.0


def statistics(image: np.ndarray) -> tuple[list[float], list[float]]:
    rgb = screen.as_screen(image).reshape(-1, 3).astype(np.float64)
    return [round(float(x), 2) for x in rgb.mean(axis=0)], [round(float(x), 2) for x in rgb.std(axis=0)]


def discover(corpus: Path) -> list[Path]:
    return sorted(p for p in corpus.rglob("*.xml") if b"<project" in p.read_bytes()[:3000])


def slug(name: str, rel: str) -> str:
    return f"{name}__" + rel.replace("/", "__").replace(" ", "_")


def unsettled(png: Path) -> bool:
    """Whether the shot shows Nau3D before its first frame (one colour), or before its window took the
    project's size: GLUT opens 640x360 and reshapes after the project is read, and until then only a
    640x360 corner is drawn (all black beyond it)."""
    if not png.exists():
        return False
    a = _png(str(png))
    if len(np.unique(a.reshape(-1, 3), axis=0)) == 1:
        return True
    return (a.shape[0] > 360 and not a[360:].any()) or (a.shape[1] > 640 and not a[:, 640:].any())


TIMED_OUT = 124


def run_shot(project: Path, png: Path, seconds: int) -> int:
    """shot.sh in its own process group; past its bound (a busy machine: the screenshot can hang) the
    whole group (Xvfb, Nau3D, import) is ended and TIMED_OUT returned."""
    p = subprocess.Popen(["nice", "-n", "10", str(SHOT), str(project), str(png), str(seconds)],
                         stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    try:
        return p.wait(timeout=seconds + 60)
    except subprocess.TimeoutExpired:
        os.killpg(p.pid, signal.SIGKILL)
        p.wait()
        with open(str(png) + ".log", "a") as log:
            log.write(f"shot.sh took over {seconds + 60} s (the screenshot did not come back)\n")
        return TIMED_OUT


def nau3d_shot(project: Path, png: Path, waits: tuple[int, ...] = SHOT_WAITS) -> dict:
    """Nau3D's window for the project (cached): {"ok", "png", "seconds"} or {"ok": False, "line"}.
    On a loaded machine Nau3D may not have drawn its first frame when the shot is taken (a window of
    one colour); such a shot is taken again after a longer wait, up to the last of `waits`."""
    rc_file = Path(str(png) + ".rc")
    cached = rc_file.read_text().split() if rc_file.exists() else []
    if not cached or (cached[0] == "0" and unsettled(png) and int(cached[-1]) < waits[-1]):
        png.parent.mkdir(parents=True, exist_ok=True)
        for seconds in [w for w in waits if not cached or w > int(cached[-1])]:
            code = run_shot(project, png, seconds)
            cached = [str(code), str(seconds)]
            rc_file.write_text(" ".join(cached))
            if code not in (0, TIMED_OUT) or (code == 0 and not unsettled(png)):
                break
    log = Path(str(png) + ".log")
    lines = [ln.strip() for ln in (log.read_text(errors="replace").splitlines() if log.exists() else [])
             if ln.strip()]
    if cached[0] == "0" and png.exists():
        return {"ok": True, "png": str(png), "seconds": int(cached[-1])}
    ending = [ln for ln in lines if not ln.startswith("nau3d exited") and ln != "no Nau3D window"]
    return {"ok": False, "line": (ending[-1] if ending else "(empty log)")[:240],
            "exit": next((ln for ln in lines if ln.startswith("nau3d exited")), "no window")}


def nauscat_render(project: Path, size: tuple[int, int] | None, models: Path) -> dict:
    """nauscat's render in a child: without --lenient, else with it. Arrays under "final"/"states"."""
    result: dict = {}
    for lenient in (False, True):
        with tempfile.TemporaryDirectory() as out:
            w, h = size or (0, 0)
            try:
                r = subprocess.run([sys.executable, "-c", CHILD, str(project), "1" if lenient else "0", str(w),
                                    str(h), str(models), out, str(FRAMES)], capture_output=True, text=True,
                                   timeout=TIMEOUT, cwd=ROOT)
            except subprocess.TimeoutExpired:
                return {"ok": False, "errors": [f"nauscat took over {TIMEOUT} s"], "crash": True}
            if r.returncode != 0 or not r.stdout.strip():
                tail = (r.stderr.strip().splitlines() or ["(nothing)"])[-1]
                return {"ok": False, "errors": [f"nauscat crashed: {tail}"], "crash": True}
            out_json = json.loads(r.stdout.strip().splitlines()[-1])
            if out_json["ok"]:
                states = np.load(out + "/states.npz")
                out_json.update(final=np.load(out + "/final.npy"), lenient=lenient,
                                states=[states[f"arr_{k}"] for k in range(len(states.files))],
                                strict_errors=result.get("errors", []))
                return out_json
            result = result or out_json
            result.setdefault("lenient_errors", out_json["errors"])
    return result


def short(message: str, corpus: Path) -> str:
    return message.replace(str(corpus) + "/", "").splitlines()[0].replace("|", "\\|")[:240]


def judge(rel: str, nau: dict, ours: dict, corpus: Path) -> dict:
    """The row of one project: its outcome, measures and reasons."""
    row: dict = {"project": rel}
    if ours.get("ok"):
        row["nauscat"] = "renders-lenient" if ours["lenient"] else "renders"
        if ours["lenient"]:
            row["leniencies"] = [short(e, corpus) for e in ours["strict_errors"][:3]]
    else:
        row["nauscat"] = "refuses"
        row["nauscat_reason"] = short(ours["errors"][0], corpus)
    if not nau["ok"]:
        row.update(outcome="nau3d-fails", nau3d_line=short(nau["line"], corpus))
        return row
    if not ours.get("ok"):
        row["outcome"] = "nauscat-refuses"
        return row
    ref = np.asarray(_png(nau["png"]))
    d = screen.compare(ref, ours["final"])
    row.update(d.as_dict())
    if d.matches:
        row["outcome"] = "matches"
        return row
    if rel in RANDOM:
        (ma, sa), (mb, sb) = statistics(ref), statistics(ours["final"])
        row["statistics"] = {"nau3d_mean": ma, "nau3d_std": sa, "nauscat_mean": mb, "nauscat_std": sb}
        if max(abs(x - y) for x, y in zip(ma + sa, mb + sb)) <= STAT_LEVELS:
            row.update(outcome="matches-statistics", test=RANDOM[rel])
            return row
    if len(np.unique(ref.reshape(-1, 3), axis=0)) == 1:
        row.update(outcome="nau3d-no-picture", nau3d_line=f"its window stayed one colour for {nau['seconds']} s")
        return row
    row["first_pass"] = screen.first_differing_pass(ref, ours["names"], ours["states"]) or \
        "(the clear: pixels no pass draws)"
    if rel in EXPLAINED:
        row.update(outcome="differs-explained", why=EXPLAINED[rel][0], test=EXPLAINED[rel][1])
    else:
        row["outcome"] = "differs"
    return row


def _png(path: str) -> np.ndarray:
    from PIL import Image

    return np.asarray(Image.open(path).convert("RGB"))


def contact_sheet(rows: list[dict], pictures: dict[str, tuple], path: Path, width: int = 200) -> None:
    """Nau3D | nauscat | heat map, one row per compared project, its name and numbers above."""
    from PIL import Image, ImageDraw

    tiles = []
    for row in rows:
        if row["project"] not in pictures:
            continue
        ref, ours = pictures[row["project"]]
        h = max(1, round(ref.shape[0] * width / ref.shape[1]))
        parts = [Image.fromarray(screen.as_screen(x)).resize((width, h), Image.BILINEAR)
                 for x in (ref, ours, screen.heat(ref, ours))]
        tile = Image.new("RGB", (3 * width + 8, h + 16), (40, 40, 40))
        for k, part in enumerate(parts):
            tile.paste(part, (k * (width + 4), 16))
        label = f"{row['project']}  {row['outcome']}  mean {row['mean_levels']:.1f}, " \
                f"off {100 * row['off_fraction']:.1f} %"
        ImageDraw.Draw(tile).text((2, 2), label, fill=(255, 255, 255))
        tiles.append(tile)
    if not tiles:
        return
    head = 16
    sheet = Image.new("RGB", (tiles[0].width, head + sum(t.height + 4 for t in tiles)), (20, 20, 20))
    ImageDraw.Draw(sheet).text((2, 2), "Nau3D  |  nauscat  |  |difference| (black 0 .. red 64 levels)",
                               fill=(255, 255, 0))
    y = head
    for t in tiles:
        sheet.paste(t, (0, y))
        y += t.height + 4
    sheet.save(path)


OUTCOMES = ("matches", "matches-statistics", "differs-explained", "differs", "nau3d-fails", "nau3d-no-picture",
            "nauscat-refuses")


def why(row: dict) -> str:
    o = row["outcome"]
    if o == "nau3d-no-picture":
        return f"Nau3D drew nothing it could be compared with: {row['nau3d_line']} (nauscat draws it)"
    if o == "nau3d-fails":
        ours = {"renders": "nauscat renders it", "renders-lenient": "nauscat renders it only with --lenient: "
                + "; ".join(row.get("leniencies", [])[:1]), "refuses": "nauscat refuses it too: "
                + row.get("nauscat_reason", "")}[row["nauscat"]]
        return f"Nau3D: `{row['nau3d_line']}`; {ours}"
    if o == "nauscat-refuses":
        return row["nauscat_reason"]
    if o == "matches-statistics":
        st = row["statistics"]
        return (f"random content: per-channel mean {st['nau3d_mean']} / {st['nauscat_mean']}, standard deviation "
                f"{st['nau3d_std']} / {st['nauscat_std']} (Nau3D / nauscat, within {STAT_LEVELS:g} levels; test: "
                f"{row['test']})")
    text = f"first differing pass: {row['first_pass']}" if o != "matches" else ""
    if o == "differs-explained":
        text += f"; {row['why']} (test: {row['test']})"
    if row.get("nauscat") == "renders-lenient":
        text += ("; " if text else "") + "nauscat needs --lenient: " + "; ".join(row.get("leniencies", [])[:1])
    return text


def table(rows: list[dict], name: str, seconds: float) -> str:
    counts = {o: sum(r["outcome"] == o for r in rows) for o in OUTCOMES}
    both = counts["matches"] + counts["matches-statistics"] + counts["differs-explained"] + counts["differs"]
    lines = [f"# Parity with Nau3D: {name}", "",
             f"{len(rows)} projects in nauscat's scope; both engines draw {both}: {counts['matches']} match "
             f"(mean <= {screen.MATCH_MEAN:g} levels, <= {100 * screen.MATCH_OFF:g} % of pixels off by > "
             f"{screen.OFF_LEVELS}), {counts['matches-statistics']} match in their statistics (random content), "
             f"{counts['differs-explained']} differ with the reason explained and tested, "
             f"{counts['differs']} differ unexplained. Nau3D itself fails on {counts['nau3d-fails']} and shows no picture "
             f"within its wait on {counts['nau3d-no-picture']}; nauscat "
             f"refuses {counts['nauscat-refuses']} that Nau3D draws. ({seconds:.0f} s)", "",
             "| project | outcome | mean (levels) | off > 24 | FLIP | notes |", "|---|---|---|---|---|---|"]
    for r in rows:
        nums = (f"{r['mean_levels']:.2f} | {100 * r['off_fraction']:.2f} % | "
                + (f"{r['flip']:.3f}" if r.get("flip") is not None else "-")) if "mean_levels" in r else "- | - | -"
        lines.append(f"| {r['project']} | {r['outcome']} | {nums} | {why(r)} |")
    return "\n".join(lines) + "\n"


def retable(stem: Path, cache: Path, label: str) -> int:
    """The table again from `stem`.json: the differing rows judged against the current EXPLAINED, and
    against Nau3D's cached shot (one colour: no picture)."""
    data = json.loads(stem.with_suffix(".json").read_text())
    for row in data["rows"]:
        shot = cache / (slug(label, row["project"]) + ".png")
        if row["outcome"] in ("differs", "differs-explained") and shot.exists() and \
                len(np.unique(_png(str(shot)).reshape(-1, 3), axis=0)) == 1:
            seconds = (Path(str(shot) + ".rc").read_text().split() or ["?"])[-1]
            row.update(outcome="nau3d-no-picture", nau3d_line=f"its window stayed one colour for {seconds} s")
            continue
        if row["outcome"] in ("differs", "differs-explained"):
            for key in ("why", "test"):
                row.pop(key, None)
            row["outcome"] = "differs"
            if row["project"] in EXPLAINED:
                row.update(outcome="differs-explained", why=EXPLAINED[row["project"]][0],
                           test=EXPLAINED[row["project"]][1])
    stem.with_suffix(".json").write_text(json.dumps(data, indent=2) + "\n")
    stem.with_suffix(".md").write_text(table(data["rows"], data["name"], data["seconds"]))
    print(stem.with_suffix(".md").read_text().splitlines()[2])
    return 0


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--corpus", type=Path, default=CORPUS)
    ap.add_argument("--models", type=Path, default=SHARED / "models")
    ap.add_argument("--name", default="shared")
    ap.add_argument("--cache", type=Path, default=Path("/tmp/parity/nau3d"))
    ap.add_argument("--label", help="the cache's prefix for this corpus (default: --name)")
    ap.add_argument("--only", help="a regular expression: only projects whose path matches")
    ap.add_argument("--retable", action="store_true",
                    help="only rewrite the table from the JSON of an earlier run, with the current EXPLAINED")
    args = ap.parse_args()
    if args.retable:
        return retable(ROOT / "bench" / "results" / "parity" / args.name, args.cache, args.label or args.name)
    start = time.monotonic()
    rows, pictures = [], {}
    for project in discover(args.corpus):
        rel = str(project.relative_to(args.corpus))
        if scope_of(project) or (args.only and not re.search(args.only, rel)):
            continue
        nau = nau3d_shot(project, args.cache / (slug(args.label or args.name, rel) + ".png"))
        size = tuple(_png(nau["png"]).shape[1::-1]) if nau["ok"] else None
        ours = nauscat_render(project, size, args.models)
        if nau["ok"] and ours.get("ok") and ours["final"].shape[:2] != _png(nau["png"]).shape[:2]:
            ours = {**ours, "ok": False, "errors": [f"nauscat's output is {ours['final'].shape[1]}x"
                                                    f"{ours['final'].shape[0]}, Nau3D's window {size}"]}
        rows.append(judge(rel, nau, ours, args.corpus))
        if "mean_levels" in rows[-1]:
            pictures[rel] = (_png(nau["png"]), ours["final"])
            from PIL import Image  # nauscat's picture beside Nau3D's shot, to look at
            Image.fromarray(screen.as_screen(ours["final"])).save(str(args.cache / slug(args.label or args.name, rel))
                                                                + ".nauscat.png")
        print(f"[parity] {rows[-1]['outcome']:<18} {rel}", file=sys.stderr)
    out = ROOT / "bench" / "results" / "parity"
    out.mkdir(parents=True, exist_ok=True)
    seconds = time.monotonic() - start
    (out / f"{args.name}.json").write_text(json.dumps({"name": args.name, "rows": rows, "frames": FRAMES,
                                                       "seconds": round(seconds, 1)}, indent=2) + "\n")
    (out / f"{args.name}.md").write_text(table(rows, args.name, seconds))
    contact_sheet(rows, pictures, out / f"{args.name}.png")
    print((out / f"{args.name}.md").read_text().splitlines()[2])
    return 0


if __name__ == "__main__":
    sys.exit(main())
