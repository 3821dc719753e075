"""Speed against accuracy: every method of each scattering scene (found by folder, see
studies/methods.py) across its declared tunables; per configuration the time per frame, the
precomputation (the RUN_ONCE passes) measured apart, and the error of the sky and of the ground
against the physical reference (the truth), against single scattering, and split into the
numerical error (the port against the model it computes) and the model error (that model against
the truth); the Pareto fronts.

Each configuration runs in its own process with its own GL context (a process pool, or a Dask
cluster); the references are computed once, in the parent, and cached on disk (studies/truths.py)."""
from __future__ import annotations

import os
import statistics
import time
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from ..errors import NauscatError
from ..progress import bar_of
from ..project.options import LoadOptions
from . import methods as M
from . import truths
from .common import projects_folder, worker_init
from .rows import AMORTISE_FRAMES, BASELINE, REGIONS, groups, is_baseline, pareto_front

REPO_PROJECTS = projects_folder()
FULL = {"sizes": ((128, 128),), "frames": 20, "warmup": 3, "quick": False}
QUICK = {"sizes": ((64, 64),), "frames": 5, "warmup": 1, "quick": True}
PRECOMPUTE_REPEATS = 1  # the RUN_ONCE passes are timed once per distinct precomputation (precompute_key)
AGAINST = ("truth", "single", "numerical", "model")


@dataclass(frozen=True)
class Config:
    project: str  # path of the project file
    pipeline: str
    method: str
    size: tuple[int, int]
    tuned: tuple[tuple[str, float], ...] = ()  # the defines of this configuration
    name: str = ""  # its label
    axis: str = ""  # the axis varied from the project's own setting ('' for it, or a combination)
    baseline: bool = False  # the method declares bBaseline

    @property
    def label(self) -> str:
        return self.name or self.method

    def defines(self) -> dict[str, float]:
        return dict(self.tuned)

    def value(self, name: str, default=None):
        return dict(self.tuned).get(name, default)


def configurations(project, pipeline: str, size, quick: bool = False) -> list[Config]:
    """The bench's configurations of one method (see methods.settings)."""
    from ..project import model as m  # noqa: F401  (the type of `project`)

    path = str(Path(project.path).resolve())
    method = Path(project.path).stem
    base = bool(project.user_values.get("RENDERER", {}).get("bBaseline", False))
    settings = M.settings(project, quick, limit=8 if quick else M.PRODUCT_LIMIT)
    if base:  # the baseline every time is given against is measured in every sweep, the quick one too
        baseline = baseline_setting(project)
        if all(d != baseline for _, d in settings):
            settings.append(("baseline", baseline))
    return [Config(path, pipeline, method, tuple(size), tuple(sorted(defines.items())),
                   M.label(method, defines, project), axis, base)
            for axis, defines in settings]


def baseline_setting(project) -> dict[str, float]:
    """The method's own setting with BASELINE's values, each axis at the setting of its sweep that has
    them (a group's other members follow: 96 slices come with their stacks)."""
    out = M.own_setting(project)
    for settings in M.axes(project).values():
        for setting in settings:
            named = [k for k in setting if k in BASELINE]
            if named and all(setting[k] == BASELINE[k] for k in named):
                out.update(setting)
                break
    return out


def scenes(projects: str | None = None) -> dict[str, str]:
    """The scene folders the bench measures and the view of each (methods.scene_views: declared by
    the methods, bBenchView)."""
    return M.scene_views(projects_folder(projects, check=True))


def plan(scenes=None, quick: bool = False, sizes=None, projects: str | None = None,
         only: tuple[str, ...] | None = None, options: LoadOptions = LoadOptions()
         ) -> tuple[list[Config], list[M.Skipped]]:
    """Every configuration of every method of the scenes, and the project files that are not methods.
    The user's `options` (-D defines, folders, lenient/strict) apply to every method; a define to the
    methods that define the constant."""
    settings = QUICK if quick else FULL
    folder = projects_folder(projects, check=True)
    configs, skipped = [], []
    views = M.scene_views(folder)
    for scene in (views if scenes is None else scenes):
        if scene not in views:
            raise NauscatError(f"--scene {scene}: not a scene of {folder} (a folder whose methods declare a bench "
                               f"view, bBenchView); scenes: {', '.join(views) or 'none'}")
        found, left = M.discover(folder / scene, views[scene], options)
        skipped += left
        for method in found:
            if only and method.name not in only:
                continue
            project = options.load(method.path, only_defined=True)
            for size in sizes or settings["sizes"]:
                configs += configurations(project, views[scene], size, quick)
    return configs, skipped


def sweep(scenes=None, quick: bool = False, sizes=None, projects: str | None = None,
          only: tuple[str, ...] | None = None, options: LoadOptions = LoadOptions()) -> list[Config]:
    return plan(scenes, quick, sizes, projects, only, options)[0]


def cache_dir() -> Path:
    from .cache import cache_dir as cd

    return cd()


# ------------------------------------------------------------------------------- one configuration

def error_metrics(port: np.ndarray, ref: np.ndarray, mask: np.ndarray, exposure: float,
                  linear_mask: np.ndarray | None = None, flip: bool = True) -> dict:
    """Errors of linear radiance `port` against `ref` (H, W, 3) over `mask`: relative RMSE, max
    relative error, signed bias per channel (over `linear_mask`, the pixels whose linear value the
    port's output can represent), and after the tone map 1 - exp(-exposure x): the max 8-bit step
    and FLIP (over `mask`)."""
    lin = mask if linear_mask is None else linear_mask
    p, r = port[lin], ref[lin]
    if not len(r):
        return {"rel_rmse": None, "max_rel": None, "bias_rgb": None, "max_8bit_step": None,
                "mean_8bit_step": None, "flip": None, "pixels": int(mask.sum()), "linear_pixels": 0}
    scale = max(float(r.max()), 1e-12)
    rel_rmse = float(np.sqrt(np.mean((p - r) ** 2)) / max(np.sqrt(np.mean(r ** 2)), 1e-12))
    max_rel = float((np.abs(p - r) / np.maximum(r, 1e-2 * scale)).max())
    bias = ((p - r).sum(axis=0) / np.maximum(r.sum(axis=0), 1e-12)).tolist()
    tm_p = 1.0 - np.exp(-exposure * np.clip(port, 0, None))
    tm_r = 1.0 - np.exp(-exposure * np.clip(ref, 0, None))
    steps = np.abs(np.round(255 * tm_p) - np.round(255 * tm_r))[mask]
    value = None
    if flip:
        try:
            from ..comparison.metrics import flip_mean

            shown_p = np.where(mask[..., None], tm_p, tm_r)  # only the measured pixels may differ
            value = flip_mean(np.ascontiguousarray(tm_r, np.float32), np.ascontiguousarray(shown_p, np.float32))
        except Exception:  # FLIP is a bonus; never let it sink a sweep
            value = None
    return {"rel_rmse": rel_rmse, "max_rel": max_rel, "bias_rgb": bias, "max_8bit_step": float(steps.max()),
            "mean_8bit_step": float(steps.mean()), "flip": value, "pixels": int(mask.sum()),
            "linear_pixels": int(lin.sum())}


def linear_sky(tone_mapped: bool, sky: np.ndarray, exposure: float) -> np.ndarray:
    """A pass's output as linear radiance: ports that tone-map inside their shaders (they declare the
    RENDERER attribute bSkyToneMapped / bGroundToneMapped) hold 1 - exp(-exposure L), so invert it."""
    rgb = sky[..., :3].astype(np.float64)
    if not tone_mapped:
        return rgb
    return -np.log(1.0 - np.clip(rgb, 0.0, 1.0 - 1e-7)) / exposure


def sky_tone_mapped(project) -> bool:
    return bool(project.user_values.get("RENDERER", {}).get("bSkyToneMapped", False))


def ground_encoding(project) -> bool | None:
    """True/False: the ground pass is tone-mapped/linear; None: it is not a radiance (not measured)."""
    value = project.user_values.get("RENDERER", {}).get("bGroundToneMapped")
    return None if value is None else bool(value)


def rerun_once(rt) -> None:
    """Make the RUN_ONCE passes run again on the next frame (each pipeline counts its own frames)."""
    for pr in rt.sequence:
        pr.frame = 0


def precompute_time(rt, repeats: int = PRECOMPUTE_REPEATS) -> tuple[float, dict[str, float]]:
    """The RUN_ONCE passes run again on a runtime whose shaders are compiled, each pass timed alone
    (ctx.finish() around it): the median total of `repeats` runs and the median of each pass."""
    once = {p.name for pr in rt.sequence for p in pr.pipeline.passes if p.mode == "RUN_ONCE"}
    if not once or repeats < 1:
        return 0.0, {}
    totals, per_pass = [], {}
    for _ in range(repeats):
        seconds = {}
        rerun_once(rt)
        rt.render(1, observer=lambda p, s: seconds.__setitem__(p.name, s))
        totals.append(sum(s for n, s in seconds.items() if n in once))
        for n, s in seconds.items():
            if n in once:
                per_pass.setdefault(n, []).append(s)
    return statistics.median(totals), {n: statistics.median(v) for n, v in per_pass.items()}


def precompute_key(project, pipeline: str, size) -> str | None:
    """What a configuration's precomputation depends on (None: it has none): its pipeline's RUN_ONCE
    passes, the project's libraries (targets, textures, materials, shaders) and RENDERER values, as
    loaded with its defines. Configurations with the same key precompute the same work, so the bench
    times it once for them (a tessellation or a per-frame sample count leaves it unchanged)."""
    import hashlib

    from .common import stable

    once = [p for p in project.get_pipeline(pipeline).passes if p.mode == "RUN_ONCE"]
    if not once:
        return None
    parts = (stable(once), stable(project.libraries), stable(project.user_values), list(size))
    return hashlib.sha256(repr(parts).encode()).hexdigest()[:20]


def _region_errors(port, region, refs: dict, mask, exposure, representable) -> dict:
    out = {}
    for against in ("truth", "single", "numerical"):
        ref = refs.get(against)
        if ref is None:
            continue
        e = error_metrics(port, ref, mask, exposure, representable, flip=against == "truth" and region == "sky")
        keep = ("rel_rmse", "max_rel", "max_8bit_step", "mean_8bit_step", "bias_rgb", "flip") \
            if against == "truth" else ("rel_rmse", "max_8bit_step")
        out.update({f"{region}_{against}_{k}": e[k] for k in keep})
        out[f"{region}_pixels"] = e["pixels"]
    if refs.get("numerical") is not None:
        e = error_metrics(refs["numerical"], refs["truth"], mask, exposure, flip=False)
        out.update({f"{region}_model_{k}": e[k] for k in ("rel_rmse", "max_8bit_step")})
    return out


def run_config(config: Config, refs: truths.Refs, frames: int, warmup: int,
               options: LoadOptions = LoadOptions(), time_precompute: str = "rerun") -> dict:
    """Render and time one configuration in this process (on the process's GL context), measure its
    errors. `time_precompute`: "rerun" times the RUN_ONCE passes re-run on the warm runtime; "first"
    takes their times in the first frame (the quick sweep: an upper bound, with the shaders' first
    use); "none" leaves them (another configuration with the same precomputation times them:
    run_sweep copies its figures)."""
    from ..render.execution.runtime import Runtime
    from .common import worker_context
    from .reference import exposure_of

    project = options.load(config.project, config.defines(), only_defined=True)
    own_exposure = exposure_of(project)  # what its tone-mapped passes hold; the steps use the truth's
    sky_tm, ground_tm = sky_tone_mapped(project), ground_encoding(project)
    model = truths.model_of(project)
    truth_model = truths.model_of(options.load(config.project, only_defined=True))
    rt = Runtime(project, size=config.size, pipeline=config.pipeline, allow_scripts=options.allow_scripts,
                 ctx=worker_context())
    try:
        timing, out = _time_frames(rt, frames, warmup, time_precompute, ground_tm is not None)
    finally:
        rt.release()
    times, precompute, per_pass, first, renderer = timing
    nonfinite = {k: int((~np.isfinite(v)).sum()) for k, v in out.items() if v.dtype.kind == "f"}
    truth = truths.load(refs.truth)
    arrays = {"truth": truth["radiance"], "single": truths.load(refs.single)["radiance"],
              "numerical": None if refs.model is None else truths.load(refs.model)["radiance"]}
    masks = truths.masks(truth["kind"])
    errors = {}
    for region, tone_mapped in (("sky", sky_tm), ("ground", ground_tm)):
        if region not in out:
            continue
        image = out[region]
        representable = masks[region] & (image[..., :3].max(axis=2) < 0.995) if tone_mapped else masks[region]
        errors.update(_region_errors(linear_sky(tone_mapped, image, own_exposure), region, arrays, masks[region],
                                     refs.exposure, representable))
    steps = [errors.get(f"{r}_truth_max_8bit_step") for r in REGIONS]
    q = statistics.quantiles(times, n=4) if len(times) >= 2 else [times[0]] * 3
    ms = 1000 * statistics.median(times)
    return {**asdict(config), "label": config.label, "scene": Path(config.project).parent.name,
            "model": model.describe(truth_model), "orders": model.orders, "mie": model.mie, "ozone": model.ozone,
            "ground": model.ground, "model_reference": refs.model_is, "ground_measured": "ground" in out,
            "ms_median": ms, "ms_iqr": 1000 * (q[2] - q[0]), "ms_min": 1000 * min(times),
            "precompute_ms": 1000 * precompute, "precompute_passes_ms": {n: 1000 * s for n, s in per_pass.items()},
            "first_frame_ms": 1000 * first, "amortised_ms": ms + 1000 * precompute / AMORTISE_FRAMES,
            "frames": frames, "renderer": renderer, "threads": os.environ.get("LP_NUM_THREADS", "unset"),
            "nan_inf": sum(nonfinite.values()), **errors,
            # the headline numbers: the sky against the truth, and the worst 8-bit step of what was measured
            "rel_rmse": errors.get("sky_truth_rel_rmse"),
            "max_8bit_step": max((s for s in steps if s is not None), default=None)}


def _time_frames(rt, frames: int, warmup: int, time_precompute: str, ground: bool):
    """The first frame, `frames` timed frames after `warmup`, the precomputation (timed again when
    asked), and the sky and ground targets read after one more frame."""
    if "fGroundTexture" in rt.renderer_values:
        rt.renderer_values["fGroundTexture"] = 0.0  # a uniform albedo, as the reference's ground
    ctx = rt.ctx
    rt.prepare()
    ctx.finish()
    first_passes: dict[str, float] = {}
    t0 = time.perf_counter()
    rt.render(1, observer=(lambda p, s: first_passes.__setitem__(p.name, s)) if time_precompute == "first" else None)
    ctx.finish()
    first = time.perf_counter() - t0
    rt.render(warmup)
    times = []
    for _ in range(frames):
        ctx.finish()
        t0 = time.perf_counter()
        rt.render(1)
        ctx.finish()
        times.append(time.perf_counter() - t0)
    if time_precompute == "first":
        once = {p.name for pr in rt.sequence for p in pr.pipeline.passes if p.mode == "RUN_ONCE"}
        per_pass = {n: s for n, s in first_passes.items() if n in once}
        precompute = sum(per_pass.values())
    else:
        precompute, per_pass = precompute_time(rt, PRECOMPUTE_REPEATS if time_precompute == "rerun" else 0)
    rt.render(1)
    out = {"sky": rt.read("sky")}
    targets = {t.split("::")[-1] for t in rt.targets()}
    if ground and "ground" in targets:
        out["ground"] = rt.read("ground")
    return (times, precompute, per_pass, first, ctx.info["GL_RENDERER"]), out


# ----------------------------------------------------------------------------------- the sweep

def references_for(configs: list[Config], quick: bool = False, progress=True,
                   options: LoadOptions = LoadOptions()) -> tuple[list[truths.Refs], list[str | None]]:
    """The references of each configuration (computed once per view and model, in this process) and
    the key of its precomputation (precompute_key)."""
    declared, refs, keys, seen = {}, [], [], {}
    bar = bar_of(progress, len(configs), "bench")
    bar.stage("references")
    truths.warm_views(dict.fromkeys((c.project, c.pipeline, c.size) for c in configs), quick, options, bar)
    for cfg in configs:
        if cfg.project not in declared:
            declared[cfg.project] = options.load(cfg.project, only_defined=True)
        configured = options.load(cfg.project, cfg.defines(), only_defined=True)
        key = (cfg.project, cfg.pipeline, cfg.size, repr(truths.model_of(configured)),
               repr(sorted(configured.user_values.get("RENDERER", {}).items())))
        if key not in seen:
            seen[key] = truths.references(declared[cfg.project], configured, cfg.pipeline, cfg.size,
                                          model_reference=not quick, quick=quick)
        refs.append(seen[key])
        keys.append(precompute_key(configured, cfg.pipeline, cfg.size))
        bar.step(cfg.label)
    bar.close()
    return refs, keys


def run_sweep(configs: list[Config], frames: int, warmup: int, workers: int | None = None,
              dask_address: str | None = None, progress=True, quick: bool = False,
              refs: list[truths.Refs] | None = None, options: LoadOptions = LoadOptions(),
              keys: list[str | None] | None = None) -> list[dict]:
    """Measure every configuration (its references: `refs`, or each method's own physics). `progress`:
    True (a bar), False, or the caller's Progress to move along."""
    bar = bar_of(progress, 0, "bench")
    try:
        if refs is None:
            refs, keys = references_for(configs, quick, bar, options)
        keys = keys if keys is not None else [None] * len(configs)
        first = {}
        timed = [keys[i] is None or first.setdefault(keys[i], i) == i for i in range(len(configs))]
        how = "first" if quick else "rerun"
        jobs = [(c, r, frames, warmup, options, how if t else "none") for c, r, t in zip(configs, refs, timed)]
        bar.stage("render")
        bar.add(len(jobs))
        results = _measure_all(jobs, workers, dask_address, bar)
    finally:
        bar.close()
    for i, key in enumerate(keys):  # the precomputation timed once for its configurations
        if not timed[i]:
            twin = results[first[key]]
            results[i].update(precompute_ms=twin["precompute_ms"], precompute_passes_ms=twin["precompute_passes_ms"],
                              amortised_ms=results[i]["ms_median"] + twin["precompute_ms"] / AMORTISE_FRAMES)
    return with_baseline_ratios(results)


def _measure_all(jobs: list[tuple], workers, dask_address, bar) -> list[dict]:
    results: list[dict | None] = [None] * len(jobs)
    if dask_address:
        try:
            from distributed import Client, as_completed
        except ImportError:
            raise NauscatError("--dask needs the 'distributed' package: pip install 'dask[distributed]'") from None
        with Client(dask_address) as client:
            futures = client.map(run_config, *zip(*jobs), pure=False)
            index = {f.key: i for i, f in enumerate(futures)}
            for fut in as_completed(futures):
                results[index[fut.key]] = fut.result()
                bar.step(results[index[fut.key]]["label"])
        return results
    import concurrent.futures as cf
    import multiprocessing as mp

    workers = workers or max(1, min(len(jobs), os.cpu_count() or 1))
    threads = max(1, (os.cpu_count() or 1) // workers)
    with cf.ProcessPoolExecutor(max_workers=workers, mp_context=mp.get_context("spawn"),
                                initializer=worker_init, initargs=(threads, os.getpid())) as pool:
        futures = {pool.submit(run_config, *job): i for i, job in enumerate(jobs)}
        for fut in cf.as_completed(futures):
            results[futures[fut]] = fut.result()
            bar.step(results[futures[fut]]["label"])
    return results


def with_baseline_ratios(results: list[dict]) -> list[dict]:
    """Each row's time against the baseline of its view and size measured in the same run."""
    for rows in groups(results).values():
        base = next((r for r in rows if is_baseline(r)), None)
        for r in rows:
            r["x_baseline"] = None if base is None else r["ms_median"] / base["ms_median"]
            r["x_baseline_amortised"] = None if base is None else r["amortised_ms"] / base["ms_median"]
    return results


# ------------------------------------------------------------------------------------- outputs

COLUMNS = (["scene", "pipeline", "size", "method", "label", "axis", "model", "model_reference", "ms_median", "ms_iqr",
            "ms_min", "precompute_ms", "amortised_ms", "first_frame_ms", "x_baseline", "x_baseline_amortised"]
           + [f"{reg}_{a}_{k}" for reg in REGIONS for a in AGAINST for k in ("rel_rmse", "max_8bit_step")]
           + ["sky_truth_max_rel", "sky_truth_flip", "sky_truth_bias_rgb", "ground_truth_bias_rgb", "sky_pixels",
              "ground_pixels", "ground_measured", "nan_inf", "tuned", "frames", "threads", "renderer"])


def write_results(results: list[dict], folder: str, meta: dict) -> dict[str, str]:
    """results.csv, results.json, front.md and the charts (PNG) in `folder`, all or nothing: the
    folder replaces the previous results only when every file is written."""
    from ..files import atomic_folder

    with atomic_folder(folder) as tmp:
        paths = _write_results(results, tmp, meta)
    return {k: os.path.join(folder, os.path.relpath(v, tmp)) for k, v in paths.items()}


def _write_results(results: list[dict], folder: str, meta: dict) -> dict[str, str]:
    import csv
    import io
    import json

    from ..files import write_text
    from . import charts

    buf = io.StringIO()
    writer = csv.DictWriter(buf, fieldnames=COLUMNS, extrasaction="ignore")
    writer.writeheader()
    for r in results:
        writer.writerow({k: (json.dumps(v) if isinstance(v, (list, tuple, dict)) else v) for k, v in r.items()})
    paths = {"csv": os.path.join(folder, "results.csv"), "json": os.path.join(folder, "results.json"),
             "front": os.path.join(folder, "front.md")}
    write_text(paths["csv"], buf.getvalue())
    fronts = {f"{k[0]}:{k[1]}:{k[2][0]}x{k[2][1]}": {
        against: {region: [r["label"] for r in pareto_front(v, f"{region}_{against}_rel_rmse")] for region in REGIONS}
        for against in ("truth", "single")} for k, v in groups(results).items()}
    write_text(paths["json"], json.dumps({"meta": meta, "results": results, "pareto_fronts": fronts}, indent=1,
                                         default=str))
    write_text(paths["front"], charts.front_table(results))
    paths.update(charts.charts(results, folder))
    return paths


def front_table(results: list[dict]) -> str:
    from . import charts

    return charts.front_table(results)


def machine() -> dict:
    import platform

    info = {"cpu_count": os.cpu_count(), "python": platform.python_version(), "machine": platform.machine(),
            "date": time.strftime("%Y-%m-%dT%H:%M:%S%z"), "lp_num_threads_parent": os.environ.get("LP_NUM_THREADS"),
            "load_average": list(os.getloadavg()) if hasattr(os, "getloadavg") else None}
    try:
        from ..render.gl.context import create_standalone

        ctx = create_standalone()
        info["gl_renderer"], info["gl_version"] = ctx.info["GL_RENDERER"], ctx.info["GL_VERSION"]
        ctx.release()
    except Exception as exc:  # the sweep itself will report the real failure
        info["gl_renderer"] = f"unavailable: {exc}"
    return info


def skipped_note(skipped: list[M.Skipped]) -> list[dict]:
    return [{"path": s.path, "reason": s.reason} for s in skipped]
