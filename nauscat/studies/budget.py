"""`render --error-budget`: the cheapest way to draw a project's view within an error budget against
the physics — the project's declared atmosphere, every scattering order, its ground and ozone (the
truth) — chosen among the methods of its scene folder (found by folder, studies/methods.py) and
their model levels and tunables: single or multiple scattering, Mie on or off, ozone on or off, the
ground, LUT sizes, sample counts, tessellation, whatever each method declares with sweep=.

Cost is a frame plus the precomputation spread over bench.AMORTISE_FRAMES frames. The budget is the
largest 8-bit step after tone mapping over the sky and the ground (and, optionally, a relative
RMSE of each); a view that shows ground pixels needs a method whose ground is measured.

The search: every method's own setting and each axis varied alone around it (the bench's set),
then, from the cheapest configuration within budget of each method, one axis at a time again
(each axis's other values), until no neighbour is cheaper within budget. Every configuration is
rendered and timed in its own process (the bench's machinery) and measured against the truth; the
rows are cached (the scene folder's files' hashes, the view, the size), so a second run, or another
budget, measures only what it has not seen."""
from __future__ import annotations

import hashlib
import json
from pathlib import Path

from typing import NamedTuple

from ..errors import NauscatError
from ..progress import bar_of
from ..project import model as m
from ..project.options import LoadOptions, Target
from . import bench, cache, truths
from . import methods as M

ROUNDS = 4  # refinement rounds after the first set


def candidates(project: m.Project, pipeline: str, options: LoadOptions = LoadOptions()
               ) -> tuple[list, list[M.Skipped]]:
    """The methods of the project's folder that see the same view, loaded with the user's options
    (the project first)."""
    found, skipped = M.discover(Path(project.path).parent, pipeline, options)
    own = str(Path(project.path).resolve())
    if not any(meth.path == own for meth in found):
        why = next((s.reason for s in skipped if str(Path(s.path).resolve()) == own), "is not a method")
        raise NauscatError(f"--error-budget: {project.path} {why}; the budget chooses among the methods of its folder "
                           f"({', '.join(meth.name for meth in found) or 'none'}) and measures them against this "
                           "project's physics, so it must be one")
    out = []
    for meth in sorted(found, key=lambda x: x.path != own):
        loaded = options.load(meth.path, only_defined=True)
        if truths.same_view(loaded, project, pipeline):
            out.append((meth, loaded))
        else:
            skipped.append(M.Skipped(meth.path, f"its pipeline '{pipeline}' has another camera or sun"))
    return out, skipped


def cache_key(project: m.Project, pipeline: str, size, quick: bool, options: LoadOptions = LoadOptions()) -> str:
    from ..captures import file_hash

    folder = Path(project.path).parent
    files = sorted(str(p) for p in folder.glob("*.xml")) + sorted(str(p) for p in folder.glob("*.mlib"))
    hashes = [file_hash(f) for f in files] + [file_hash(f) for f in project.files]
    return hashlib.sha256(json.dumps([str(Path(project.path).resolve()), hashes, pipeline, list(size), quick,
                                      list(options.defines), list(options.allow_outside),
                                      repr(truths.resolution(quick)),
                                      cache.code_version("studies/*.py", "physics/*.py")]).encode()).hexdigest()[:20]


def _config(meth, loaded, pipeline, size, defines) -> bench.Config:
    base = bool(loaded.user_values.get("RENDERER", {}).get("bBaseline", False))
    return bench.Config(meth.path, pipeline, meth.name, tuple(size), tuple(sorted(defines.items())),
                        M.label(meth.name, defines, loaded), "", base)


def _measure(configs, project, pipeline, size, quick, workers, bar, options: LoadOptions) -> list[dict]:
    if not configs:
        return []
    refs, keys = [], []
    bar.add(len(configs))
    bar.stage("references")
    for cfg in configs:
        configured = options.load(cfg.project, cfg.defines(), only_defined=True)
        refs.append(truths.references(options.load(cfg.project, only_defined=True), configured, pipeline, size,
                                      model_reference=not quick, quick=quick, truth=project))
        keys.append(bench.precompute_key(configured, pipeline, size))
        bar.step(cfg.label)
    plan = bench.QUICK if quick else bench.FULL
    return bench.run_sweep(configs, plan["frames"], plan["warmup"], workers=workers, progress=bar,
                           quick=quick, refs=refs, options=options, keys=keys)


def within(row: dict, steps: float | None, relative: float | None, needs_ground: bool) -> bool:
    """Whether a measured row meets the budget (steps: the largest 8-bit step over the sky and the
    ground; relative: the relative RMSE of each)."""
    if needs_ground and not row.get("ground_measured"):
        return False
    # the regions the view shows: the sky where it has sky pixels (a distant globe at a small size
    # may have none), the ground where it needs it
    regions = [r for r in ("sky", "ground") if row.get(f"{r}_pixels") and (r == "sky" or needs_ground)]
    if not regions or row.get("nan_inf"):
        return False
    for region in regions:
        s, r = row.get(f"{region}_truth_max_8bit_step"), row.get(f"{region}_truth_rel_rmse")
        if s is None or r is None or row.get("nan_inf"):
            return False
        if steps is not None and s > steps:
            return False
        if relative is not None and r > relative:
            return False
    return True


def search(project: m.Project, pipeline: str, size, steps: float | None = 1.0, relative: float | None = None,
           quick: bool = False, workers=None, progress=True, options: LoadOptions = LoadOptions()
           ) -> tuple[list[dict], list[M.Skipped], bool]:
    """The rows measured for this view (from the cache, and what the search adds), the methods left
    out, and whether the view shows ground pixels. `progress`: True, False or the caller's Progress."""
    with bar_of(progress, 0, "error budget") as bar:
        return _search(project, pipeline, size, steps, relative, quick, workers, bar, options)


def _search(project, pipeline, size, steps, relative, quick, workers, bar, options):
    found, skipped = candidates(project, pipeline, options)
    path = cache.cache_dir() / f"budget-{cache_key(project, pipeline, size, quick, options)}.json"
    rows = json.loads(path.read_text()) if path.exists() else []
    seen = {(r["project"], tuple(map(tuple, r["tuned"]))) for r in rows}

    def run(configs):
        new = [c for c in configs if (c.project, c.tuned) not in seen]
        new = list({(c.project, c.tuned): c for c in new}.values())
        measured = _measure(new, project, pipeline, size, quick, workers, bar, options)
        for r in measured:
            seen.add((r["project"], tuple(map(tuple, r["tuned"]))))
        rows.extend(json.loads(json.dumps(measured, default=str)))  # the cached form
        cache_text = json.dumps(rows, default=str)
        tmp = path.with_suffix(".tmp")
        tmp.write_text(cache_text)
        tmp.replace(path)
        return measured

    first = []
    for meth, loaded in found:
        first += [_config(meth, loaded, pipeline, size, d) for _, d in M.settings(loaded, quick, limit=1)]
    run(first)
    truth_kind = truths.load(truths.references(project, project, pipeline, size, False, quick).truth)["kind"]
    needs_ground = bool(truths.masks(truth_kind)["ground"].any())
    axes = {meth.path: (meth, loaded, M.axes(loaded, quick)) for meth, loaded in found}
    for round_ in range(ROUNDS):
        bar.stage(f"refinement {round_ + 1}")
        todo = []
        for meth_path, (meth, loaded, ax) in axes.items():
            mine = [r for r in rows if r["project"] == meth_path and within(r, steps, relative, needs_ground)]
            if not mine:
                continue
            best = dict(map(tuple, min(mine, key=lambda r: r["amortised_ms"])["tuned"]))
            for key, settings in ax.items():
                for s in settings:
                    if any(best.get(k) != v for k, v in s.items()):
                        todo.append(_config(meth, loaded, pipeline, size, {**best, **s}))
        if not run(todo):
            break
    return rows, skipped, needs_ground


def _best(rows, key="max_8bit_step"):
    rows = [r for r in rows if r.get(key) is not None]
    return min(rows, key=lambda r: r[key]) if rows else None


def pick(rows: list[dict], steps: float | None = 1.0, relative: float | None = None, needs_ground: bool = True,
           own: dict | None = None, skipped=(), view: str = "") -> tuple[dict | None, str]:
    """The cheapest row within budget, and a sentence saying why: which model the view needs (single
    or multiple scattering, Mie, ozone), what the project as written gives, what was left out."""
    budget = " and ".join(x for x in (f"{steps:g} 8-bit step(s)" if steps is not None else "",
                                      f"{100 * relative:g} % relative RMSE" if relative is not None else "") if x)
    ok = [r for r in rows if within(r, steps, relative, needs_ground)]
    notes = []
    unmeasured = sorted({r["method"] for r in rows if needs_ground and not r.get("ground_measured")})
    if unmeasured:
        notes.append(f"left out: {', '.join(unmeasured)} (the view shows ground, and their ground is not a radiance "
                     "the reference computes: no bGroundToneMapped)")
    notes += [f"not a candidate: {Path(s.path).name} ({s.reason})" for s in skipped]
    where = f"{view}: " if view else ""
    if not ok:
        best = _best([r for r in rows if not needs_ground or r.get("ground_measured")]) or _best(rows)
        sky = (f"{100 * best['rel_rmse']:.3g} % off on the sky" if best and best.get("rel_rmse") is not None
               else "its sky not measured (no sky pixels in view)")
        close = (f"; the most accurate, {best['label']} ({best['model']}), is {best['max_8bit_step']:.0f} step(s) "
                 f"off, {sky}" if best else "")
        return None, f"{where}no configuration is within {budget} of the physics{close}" + \
            "".join(f"; {n}" for n in notes)
    pick = min(ok, key=lambda r: r["amortised_ms"])
    why = [f"{where}{pick['label']} ({pick['model']}): {pick['ms_median']:.2f} ms/frame"
           + (f" + {pick['precompute_ms']:.0f} ms precompute ({pick['amortised_ms']:.2f} ms a frame over "
              f"{bench.AMORTISE_FRAMES} frames)" if pick["precompute_ms"] else "")
           + f", max {pick['max_8bit_step']:.0f} step(s), "
           + (f"{100 * pick['rel_rmse']:.3g} % RMSE on the sky " if pick.get("rel_rmse") is not None else
              f"{100 * (pick.get('ground_truth_rel_rmse') or 0):.3g} % RMSE on the ground (no sky pixels) ")
           + f"(budget {budget}); the cheapest of {len(ok)} within budget out of {len(rows)} measured"]
    eligible = [r for r in rows if not needs_ground or r.get("ground_measured")]
    single = [r for r in eligible if r["orders"] == 1]
    if pick["orders"] == 1:
        why.append("single scattering is within budget")
    elif single:
        b = _best(single)
        why.append(f"single scattering is at best {b['max_8bit_step']:.0f} step(s) off ({b['label']}; its model "
                   f"alone is {_model_steps(b)} off): the view needs multiple scattering")
    for flag, name in (("mie", "Mie"), ("ozone", "ozone"), ("ground", "the ground's light")):
        without = [r for r in eligible if not r[flag]]
        if not pick[flag] and any(r[flag] for r in rows):
            why.append(f"{name} left out: without it the image stays within budget")
        elif pick[flag] and without:
            b = _best(without)
            why.append(f"without {name} at best {b['max_8bit_step']:.0f} step(s) ({b['label']})")
    if own is not None:
        written = next((r for r in rows if r["project"] == own["project"] and
                        dict(map(tuple, r["tuned"])) == own["tuned"]), None)
        if written is not None and written is not pick:
            why.append(f"the project as written ({written['label']}): {written['max_8bit_step']:.0f} step(s), "
                       f"{written['amortised_ms']:.2f} ms")
    return pick, "; ".join(why + notes)


def _model_steps(row) -> str:
    s = max((row.get(f"{r}_model_max_8bit_step") or 0) for r in ("sky", "ground"))
    return f"{s:.0f} step(s)" if row.get("sky_model_max_8bit_step") is not None else "not measured"


def decide(project: m.Project, pipeline: str, size, steps: float | None = 1.0, relative: float | None = None,
           quick: bool = False, workers=None, progress=True, options: LoadOptions = LoadOptions()
           ) -> tuple[dict | None, str, list[dict]]:
    """Measure (or read from the cache) and choose: (the row, the sentence, every row measured)."""
    rows, skipped, needs_ground = search(project, pipeline, size, steps, relative, quick, workers, progress, options)
    own = {"project": str(Path(project.path).resolve()), "tuned": M.own_setting(project)}
    row, why = pick(rows, steps, relative, needs_ground, own, skipped, view=f"{pipeline} {size[0]}x{size[1]}")
    return row, why, rows


class Choice(NamedTuple):
    project: m.Project  # the chosen method, loaded with the user's options and the choice's defines
    defines: dict[str, float]  # the choice's settings of its tunables
    reason: str  # why, in words
    pipeline: str  # the view measured (the target's pipeline, or the project's active one)


def choose(target: Target, options: LoadOptions = LoadOptions(), size=None, steps: float | None = 1.0,
           relative: float | None = None, quick: bool = False, workers=None, progress=True) -> Choice:
    """The study's entry (`render --error-budget`): the cheapest configuration of the methods of the
    target's folder within the budget of the target's physics, loaded once, ready to render."""
    project = target.load(options)
    pipeline = target.pipeline or project.active_pipeline
    size = tuple(size or (project.width, project.height))
    row, why, _ = decide(project, pipeline, size, steps, relative, quick, workers, progress, options)
    if row is None:
        raise NauscatError(f"--error-budget {steps:g}: {why}")
    config = config_of(row)
    chosen = options.load(config.project, config.defines(), only_defined=True)
    return Choice(chosen, config.defines(), why, pipeline)


def config_of(row: dict) -> bench.Config:
    """The configuration a table row measured (to render it again)."""
    fields = bench.Config.__dataclass_fields__
    values = {k: v for k, v in row.items() if k in fields}
    values["size"] = tuple(values["size"])
    values["tuned"] = tuple(tuple(p) for p in values.get("tuned", ()))
    return bench.Config(**values)
