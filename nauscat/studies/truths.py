"""What a configuration is measured against: the physical reference of its project's view
(studies/reference.py's `reference_image`), in three forms, each computed once and cached as .npz
files that the bench's worker processes read:

- the truth: every scattering order, the project's ozone and ground as declared (orders=None);
- single scattering: orders=1 with the ground off (O'Neil's model of the same atmosphere);
- the configuration's own model: the orders it computes (its RENDERER scatteringOrders) in the
  atmosphere its constants declare (Mie or ozone switched off by a model-level tunable), so that
  its error splits into the numerical error (the port against its own model) and the model error
  (that model against the truth).

Each holds the radiance (H, W, 3) and the reference's pixel kinds; the masks of the sky (kind 2)
and the ground (kind 1) are eroded by 2 pixels, so edge pixels a rasteriser may cover or not are
left out."""
from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass

import numpy as np

from . import cache
from .common import erode

EDGE = 2  # pixels left out at every edge between kinds
RESOLUTION = None  # the multiple-scattering grid (None: the reference's default; tests set a coarser one)
SMALL_IN_PROCESS = 64 * 64  # pixels up to which a reference is computed in this process (a pool costs more)


@dataclass(frozen=True)
class Model:
    """The physics a configuration computes."""

    orders: int  # 1: single scattering; 0: all orders; n: orders 1..n
    mie: bool
    ozone: bool
    ground: bool

    def describe(self, truth: "Model | None" = None) -> str:
        """In words; what it leaves out of `truth` (Mie, ozone, the ground) is named."""
        orders = {1: "single scattering", 0: "multiple scattering"}.get(self.orders, f"orders 1-{self.orders}")
        left = [n for n, on, there in (("Mie", self.mie, truth.mie if truth else True),
                                       ("ozone", self.ozone, truth.ozone if truth else False),
                                       ("ground", self.ground, truth.ground if truth else False)) if there and not on]
        return ", ".join([orders] + [f"no {n}" for n in left])


def model_of(project) -> Model:
    from .reference import atmosphere_of

    atm = atmosphere_of(project)
    orders = int(project.user_values.get("RENDERER", {}).get("scatteringOrders", 1))
    return Model(max(orders, 0), bool(np.any(atm.beta_mie_scattering > 0)), bool(atm.has_ozone),
                 bool(np.any(atm.ground_albedo > 0) or atm.ground_texture is not None))


@dataclass(frozen=True)
class Refs:
    """Paths of the cached references of one configuration (worker processes load them)."""

    truth: str
    single: str
    model: str | None  # None: not computed (the quick sweep computes only the two above)
    exposure: float
    model_is: str  # "truth", "single" or "own"


def _digest(*parts) -> str:
    return hashlib.sha256(json.dumps(parts, default=str, sort_keys=True).encode()).hexdigest()[:24]


def resolution(quick: bool = False):
    """The multiple-scattering grid: RESOLUTION if set, else the reference's default, or for a quick
    study its coarse twin (a few seconds per field instead of most of a minute)."""
    from ..physics import multiple

    if RESOLUTION is not None:
        return RESOLUTION
    return multiple.Resolution().coarse() if quick else None


def array_path(project, pipeline: str, size, orders, ground: bool | None, grid=None):
    """Where the .npz of one reference is cached (the view, the atmosphere, the model, the code)."""
    from .reference import atmosphere_key, atmosphere_of, view_of

    camera, light = view_of(project, pipeline)
    key = _digest(atmosphere_key(atmosphere_of(project)), [camera.values[k] for k in ("POSITION", "VIEW", "UP", "FOV")],
                  light.values["DIRECTION"], list(size), orders, ground, repr(grid),
                  cache.code_version("physics/*.py", "studies/reference.py"))
    return cache.cache_dir() / f"truth-{key}.npz"


def _array(project, pipeline: str, size, orders, ground: bool | None, grid=None) -> str:
    """The .npz of one reference (computed on first use)."""
    from .reference import reference_image

    path = array_path(project, pipeline, size, orders, ground, grid)
    if not path.exists():
        kw = {"orders": orders, "resolution": grid}
        if ground is not None:
            kw["ground"] = ground
        if size[0] * size[1] <= SMALL_IN_PROCESS:
            kw["workers"] = 1  # a small image: in this process, not a pool started for it
        image = reference_image(project, pipeline, tuple(size), **kw)
        tmp = path.with_suffix(".tmp.npz")
        np.savez(tmp, radiance=image.radiance, kind=image.kind, uncertainty=image.uncertainty)
        tmp.replace(path)
    return str(path)


def _warm_one(job) -> str:
    path, defines, options, pipeline, size, orders, ground, grid = job
    return _array(options.load(path, dict(defines), only_defined=True), pipeline, size, orders, ground, grid)


def warm(jobs: list[tuple], workers: int | None = None, bar=None) -> None:
    """Compute the missing small references of `jobs` ((project path, defines, LoadOptions, pipeline,
    size, orders, ground, grid), each computed in one process) side by side in a pool, one reference
    per worker at a time: a quick study's references together instead of one after the other."""
    import concurrent.futures as cf
    import multiprocessing as mp
    import os

    from .common import worker_init

    if not jobs:
        return
    workers = workers or min(len(jobs), os.cpu_count() or 1)
    with cf.ProcessPoolExecutor(max_workers=workers, mp_context=mp.get_context("spawn"),
                                initializer=worker_init, initargs=(1, os.getpid())) as pool:
        for fut in cf.as_completed([pool.submit(_warm_one, job) for job in jobs]):
            fut.result()
            if bar is not None:
                bar.step("reference")


def warm_views(views, quick: bool, options, bar) -> None:
    """The truth and single-scattering references of each (project path, pipeline, size) as written
    (with the user's options), computed side by side when they are small (warm); larger ones are left
    to references(), one by one with their own pools."""
    grid = resolution(quick)
    jobs, paths = [], set()
    for project, pipeline, size in views:
        if size[0] * size[1] > SMALL_IN_PROCESS:
            continue
        declared = options.load(project, only_defined=True)
        for orders, ground in ((None, None), (1, False)):
            path = array_path(declared, pipeline, size, orders, ground, grid)
            if not path.exists() and path not in paths:
                paths.add(path)
                jobs.append((project, (), options, pipeline, size, orders, ground, grid))
    bar.add(len(jobs))
    warm(jobs, bar=bar)


def references(declared, configured, pipeline: str, size, model_reference: bool = True, quick: bool = False,
               truth=None) -> Refs:
    """The references of a configuration: `configured` is its project loaded with the configuration's
    defines (its model), `declared` the same project as written, and `truth` the project whose
    declared physics is the truth (default `declared`: the bench measures each method against its
    own physics; the error budget measures every candidate against the project it was asked for)."""
    from .reference import atmosphere_of, exposure_of

    truth = declared if truth is None else truth
    grid = resolution(quick)
    truth_path = _array(truth, pipeline, size, None, None, grid)
    single = _array(truth, pipeline, size, 1, False, grid)
    model = model_of(configured)
    same_atmosphere = atmosphere_of(configured) == atmosphere_of(truth)
    exposure = exposure_of(truth)
    if model.orders == 0 and same_atmosphere:
        return Refs(truth_path, single, truth_path, exposure, "truth")
    if model.orders == 1 and same_atmosphere and not model.ground:
        return Refs(truth_path, single, single, exposure, "single")
    own = _array(configured, pipeline, size, None if model.orders == 0 else model.orders, None, grid) \
        if model_reference else None
    return Refs(truth_path, single, own, exposure, "own")


def same_view(a, b, pipeline: str) -> bool:
    """Whether two projects' pipelines `pipeline` see the same camera and sun (the ports of a scene do)."""
    from .reference import view_of

    (ca, la), (cb, lb) = view_of(a, pipeline), view_of(b, pipeline)
    keys = ("POSITION", "VIEW", "UP", "FOV")
    return all(np.allclose(ca.values[k], cb.values[k]) for k in keys) and \
        np.allclose(la.values["DIRECTION"], lb.values["DIRECTION"])


def load(path: str) -> dict:
    with np.load(path) as z:
        return {k: z[k] for k in z.files}


def masks(kind: np.ndarray) -> dict[str, np.ndarray]:
    """The pixels measured: the sky and the ground, each eroded by EDGE pixels."""
    return {"sky": erode(kind == 2, EDGE), "ground": erode(kind == 1, EDGE)}
