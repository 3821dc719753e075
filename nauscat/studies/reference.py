"""The double-precision reference image of a project: its camera, its sun and its atmosphere read as
physics, then either brute-force single scattering (the pre-truth form the bench, the stability
study and `nauscat reference` use) or the full reference (physics/truth.py): every scattering
order, ozone and a Lambertian ground, with error bars.

Atmosphere (RENDERER attributes, in the scene's length unit):
- O'Neil's set fInnerRadius, fOuterRadius, fScaleDepth, fKr, fKm, fESun, g (forward < 0),
  v3Wavelength (µm) → Atmosphere.oneil(); such a project may add groundAlbedo (VEC3) and an ozone
  layer (ozoneAbsorption VEC3, ozoneCenter FLOAT, ozoneWidth FLOAT, all three);
- or the physical set bottomRadius, topRadius, rayleighScattering (VEC3), rayleighScaleHeight,
  mieScattering (VEC3), mieExtinction (VEC3), mieScaleHeight, mieG (forward > 0), sunIrradiance
  (VEC3), optionally ozoneAbsorption/ozoneCenter/ozoneWidth and groundAlbedo → the Atmosphere
  directly (wavelengths 680/550/440 nm, Bruneton's; they only label the channels).
A texture for the ground albedo is passed explicitly (`texture=`: a path or an (H, W, 3) array).

The full image: ground pixels see the ground's reflected light through the air plus the air's own
light in front of it (aerial perspective), sky pixels the sky, space is black; see
physics/truth.py for the method and the error bars. Work is split into tiles of rays over a process
pool (`workers`) or a Dask cluster (`dask_address`); the multiple-scattering fields are solved once
(the fine and the coarse one side by side) and shared by every tile, and both the fields and the
images are cached on disk, keyed by every input and the code's digest (studies/cache.py).
"""
from __future__ import annotations

import concurrent.futures as cf
import math
import multiprocessing as mp
import os
import time
from dataclasses import dataclass, field, replace

import numpy as np

from ..errors import NauscatError
from ..physics import Atmosphere, multiple, truth
from ..physics.reference import camera_rays, single_scattering
from ..project import model as m
from . import cache

PARAMETERS = ("fInnerRadius", "fOuterRadius", "fScaleDepth", "fKr", "fKm", "fESun", "g", "v3Wavelength")
PHYSICAL = ("bottomRadius", "topRadius", "rayleighScattering", "rayleighScaleHeight", "mieScattering",
            "mieExtinction", "mieScaleHeight", "mieG", "sunIrradiance")
OZONE = ("ozoneAbsorption", "ozoneCenter", "ozoneWidth")
GROUND = ("groundAlbedo",)
PHYSICAL_WAVELENGTHS_UM = (0.680, 0.550, 0.440)
_CODE = ("physics/*.py", "studies/reference.py")


class _Legacy:
    def __repr__(self):
        return "<not given>"


NOT_GIVEN = _Legacy()


def _where(project: m.Project) -> str:
    return f"{project.path}"


def atmosphere_of(project: m.Project, texture=None) -> Atmosphere:
    """The project's atmosphere (see the module docstring). O'Neil's g (forward < 0) becomes g > 0.
    texture: a ground albedo texture (path or (H, W, 3) array in [0, 1]) for the ground, times the
    project's groundAlbedo where it declares one (as the ports draw it)."""
    values = project.user_values.get("RENDERER", {})
    has_physical = [n for n in PHYSICAL if n in values]
    has_oneil = [n for n in PARAMETERS if n in values]
    try:
        if has_physical and has_oneil:
            raise NauscatError(f"{_where(project)}: RENDERER declares both O'Neil's attributes ({', '.join(has_oneil)}) "
                               f"and the physical set ({', '.join(has_physical)}); the reference reads one set")
        if has_physical:
            missing = [n for n in PHYSICAL if n not in values]
            if missing:
                raise NauscatError(f"{_where(project)}: the physical atmosphere needs the RENDERER attributes "
                                   f"{', '.join(PHYSICAL)}; missing: {', '.join(missing)}")
            atm = Atmosphere(planet_radius=values["bottomRadius"], top_radius=values["topRadius"],
                             rayleigh_scale_height=values["rayleighScaleHeight"],
                             mie_scale_height=values["mieScaleHeight"],
                             beta_rayleigh=values["rayleighScattering"], beta_mie_scattering=values["mieScattering"],
                             beta_mie_extinction=values["mieExtinction"], g=values["mieG"],
                             sun_irradiance=values["sunIrradiance"],
                             wavelengths=np.array(PHYSICAL_WAVELENGTHS_UM) * 1e-6, length_unit="scene unit",
                             name="physical")
        else:
            missing = [n for n in PARAMETERS if n not in values]
            if missing:
                raise NauscatError(f"{_where(project)}: the reference needs the RENDERER attributes "
                                   f"{', '.join(PARAMETERS)} (O'Neil's) or {', '.join(PHYSICAL)} (physical); "
                                   f"missing: {', '.join(missing)}")
            atm = Atmosphere.oneil(inner=values["fInnerRadius"], outer=values["fOuterRadius"],
                                   scale_depth=values["fScaleDepth"], kr=values["fKr"], km=values["fKm"],
                                   esun=values["fESun"], g=-values["g"], wavelengths_um=tuple(values["v3Wavelength"]))
        extras = {}
        ozone = [n for n in OZONE if n in values]
        if ozone and len(ozone) < len(OZONE):
            raise NauscatError(f"{_where(project)}: an ozone layer needs all of {', '.join(OZONE)}; "
                               f"missing: {', '.join(n for n in OZONE if n not in values)}")
        if ozone:
            extras.update(ozone_absorption=values["ozoneAbsorption"], ozone_center=values["ozoneCenter"],
                          ozone_width=values["ozoneWidth"])
        if "groundAlbedo" in values:
            extras["ground_albedo"] = values["groundAlbedo"]
        if texture is not None:
            tex = load_texture(texture) if isinstance(texture, (str, os.PathLike)) else np.asarray(texture, float)
            if "ground_albedo" in extras:  # the ports' ground: groundAlbedo times the texture
                tex = tex * np.broadcast_to(np.asarray(extras["ground_albedo"], float), (3,))
            extras["ground_texture"] = tex
            extras["ground_albedo"] = 0.0
        return atm.replace(**extras) if extras else atm
    except ValueError as exc:
        raise NauscatError(f"{_where(project)}: the RENDERER attributes do not describe a possible atmosphere: "
                           f"{exc}") from None


def load_texture(path) -> np.ndarray:
    """An image file as an (H, W, 3) albedo array in [0, 1] (row 0 the image's top row)."""
    from PIL import Image

    try:
        with Image.open(path) as im:
            arr = np.asarray(im.convert("RGB"), dtype=float) / 255.0
    except (OSError, ValueError) as exc:
        raise NauscatError(f"{path}: cannot read the ground texture: {exc}") from None
    return arr


def view_of(project: m.Project, pipeline: str | None) -> tuple[m.Camera, m.Light]:
    """The camera and sun of the pipeline's first pass that has both."""
    pl = project.get_pipeline(pipeline)
    for p in pl.passes:
        if p.camera and p.lights:
            return project.cameras[p.camera], project.lights[p.lights[0]]
    raise NauscatError(f"pipeline '{pl.name}' has no pass with a camera and a light to make a reference for")


def _view(project, pipeline, size):
    camera, light = view_of(project, pipeline)
    if camera.values["TYPE"] != "PERSPECTIVE":
        raise NauscatError(f"camera '{camera.name}': the reference supports perspective cameras only")
    w, h = size or (project.width, project.height)
    cam = {k: camera.values[k] for k in ("POSITION", "VIEW", "UP", "FOV")}
    rays = camera_rays(cam["POSITION"][:3], cam["VIEW"][:3], cam["UP"][:3], cam["FOV"], w, h)
    direction = np.asarray(light.values["DIRECTION"][:3], dtype=float)
    to_sun = -direction / np.linalg.norm(direction)
    return np.asarray(cam["POSITION"][:3], float), rays, to_sun, (w, h), cam


@dataclass
class ReferenceImage:
    """The full reference of a view: (H, W, 3) float64 arrays, the kind of each pixel (H, W) int8
    (0 space, 1 ground, 2 sky), the orders included and the time taken."""

    radiance: np.ndarray
    uncertainty: np.ndarray
    kind: np.ndarray
    single: np.ndarray
    multiple: np.ndarray
    orders: int
    converged: bool
    seconds: float
    timings: dict = field(default_factory=dict)
    from_cache: bool = False

    def arrays(self) -> dict:
        """The arrays by name (for np.savez)."""
        return {"radiance": self.radiance, "uncertainty": self.uncertainty, "kind": self.kind,
                "single": self.single, "multiple": self.multiple}


def reference_image(project: m.Project, pipeline: str | None = None, size: tuple[int, int] | None = None,
                    samples: int | None = None, sun_samples: int | None = None, *, orders=NOT_GIVEN,
                    ozone=NOT_GIVEN, ground=NOT_GIVEN, progress=None, workers: int | None = None,
                    dask_address: str | None = None, atmosphere: Atmosphere | None = None, texture=None,
                    resolution: multiple.Resolution | None = None, tolerance: float = 1e-3,
                    use_cache: bool = True, tile_rays: int = 4096, sun_radius: float = 0.0):
    """The reference image of a project's view (top row first).

    Given none of orders/ozone/ground (the pre-truth form `reference_image(project, pipeline, size
    [, samples, sun_samples])` the bench and `nauscat reference` call), this is the single-scattering
    image, (H, W, 3) float64, in the units of O'Neil's sky shader before tone mapping — unchanged.

    Given any of them, the full reference, a ReferenceImage: orders=None converged (default), N the
    orders 1..N (orders=1: single scattering and the directly lit ground); ozone=False drops the
    atmosphere's ozone, ground=False makes the ground black (both default True: the atmosphere as
    declared). `atmosphere` replaces the project's (the camera and sun stay the project's),
    `texture` gives the ground's albedo texture, `resolution` the multiple-scattering grid.
    progress(stage, done, total) reports 'fields' (orders solved) and 'tiles'. workers: processes
    (default: the CPU count; 1 runs in this process); dask_address: a Dask scheduler instead.
    sun_radius (radians, full reference only): a sun disc of that angular radius instead of a point
    (Bruneton's demo: 0.00935/2), the average over the disc by Radon's 7-point rule (exact for
    cubics in the offset; the fields are shared, the rays are traced 7 times)."""
    if orders is NOT_GIVEN and ozone is NOT_GIVEN and ground is NOT_GIVEN:
        origin, rays, to_sun, (w, h), _ = _view(project, pipeline, size)
        atm = atmosphere if atmosphere is not None else atmosphere_of(project)
        return single_scattering(atm, origin, rays, to_sun, samples=samples or 128,
                                 sun_samples=sun_samples or 64).reshape(h, w, 3)
    orders = None if orders is NOT_GIVEN else orders
    ozone = True if ozone is NOT_GIVEN else bool(ozone)
    ground = True if ground is NOT_GIVEN else bool(ground)
    if orders is not None and (not isinstance(orders, (int, np.integer)) or orders < 1):
        raise NauscatError(f"orders must be a positive integer or None (converged); got {orders!r}")
    atm = atmosphere if atmosphere is not None else atmosphere_of(project, texture)
    if texture is not None and atmosphere is not None:
        tex = load_texture(texture) if isinstance(texture, (str, os.PathLike)) else texture
        atm = atm.replace(ground_albedo=0.0, ground_texture=tex)
    if not ozone:
        atm = atm.without_ozone()
    if not ground:
        atm = atm.without_ground()
    origin, rays, to_sun, (w, h), cam = _view(project, pipeline, size)
    kw = dict(orders=orders, samples=samples or 128, sun_samples=sun_samples or 64, progress=progress,
              workers=workers, dask_address=dask_address, resolution=resolution, tolerance=tolerance,
              use_cache=use_cache, tile_rays=tile_rays)
    if not sun_radius:
        return full_reference(atm, origin, rays, to_sun, (w, h), **kw)
    if not 0 < sun_radius < 0.1:
        raise NauscatError(f"the sun disc's angular radius (--sun-disc, sun_radius=) must lie in (0, 0.1) radians "
                           f"(Bruneton's demo: 0.004675); got {sun_radius!r}")
    parts = [(wt, full_reference(atm, origin, rays, d, (w, h), **kw)) for wt, d in sun_disc(to_sun, sun_radius)]
    mean = lambda name: sum(wt * getattr(p, name) for wt, p in parts)
    first = parts[0][1]
    return replace(first, radiance=mean("radiance"), uncertainty=mean("uncertainty"), single=mean("single"),
                   multiple=mean("multiple"), seconds=sum(p.seconds for _, p in parts), from_cache=False)


def sun_disc(to_sun, radius: float) -> list:
    """(weight, unit direction) of Radon's 7-point rule over a uniform disc of angular radius `radius`
    around to_sun: the centre (1/4) and six points at √(2/3) of the radius (1/8 each)."""
    s = np.asarray(to_sun, dtype=float)
    s = s / np.linalg.norm(s)
    e1 = np.cross(s, [1.0, 0.0, 0.0] if abs(s[0]) < 0.9 else [0.0, 1.0, 0.0])
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(s, e1)
    out = [(0.25, s)]
    rho = math.tan(radius) * math.sqrt(2.0 / 3.0)
    for k in range(6):
        d = s + rho * (math.cos(k * math.pi / 3) * e1 + math.sin(k * math.pi / 3) * e2)
        out.append((0.125, d / np.linalg.norm(d)))
    return out


def atmosphere_key(atm: Atmosphere) -> list:
    import dataclasses
    return [[f.name, getattr(atm, f.name)] for f in dataclasses.fields(atm)]


def full_reference(atm: Atmosphere, origin, rays, to_sun, size, *, orders=None, samples=128, sun_samples=64,
                   progress=None, workers=None, dask_address=None, resolution=None, tolerance=1e-3,
                   use_cache=True, tile_rays=4096) -> ReferenceImage:
    """The full reference of explicit rays (H·W, 3) from `origin` (what reference_image calls)."""
    start = time.perf_counter()
    w, h = size
    res = resolution or multiple.Resolution()
    version = cache.code_version(*_CODE)
    image_key = "truth-" + cache.key(atmosphere_key(atm), origin, rays, to_sun, size, orders, samples, sun_samples,
                                     repr(res), tolerance, version) + ".pkl"
    if use_cache:
        hit = cache.load(image_key)
        if isinstance(hit, ReferenceImage):
            return replace(hit, from_cache=True, seconds=time.perf_counter() - start)
    timings = {}
    runner = _Runner(workers, dask_address)
    chunks = [(i, min(len(rays), i + tile_rays)) for i in range(0, len(rays), tile_rays)]
    try:
        t0 = time.perf_counter()
        # the single-scattering passes go to the workers first: they need no field, so they run
        # while the fields are solved
        singles = runner.submit_singles(atm, origin, rays, to_sun, chunks, res, samples, sun_samples)
        pre = _fields(atm, orders, res, tolerance, runner, progress, use_cache, version)
        timings["fields"] = time.perf_counter() - t0
        parts = runner.map_tiles(atm, origin, rays, to_sun, chunks, orders, pre, samples, sun_samples, singles,
                                 progress)
        timings["total"] = time.perf_counter() - t0
    finally:
        runner.close()
    cat = lambda name: np.concatenate([getattr(p, name) for p in parts]).reshape(h, w, *getattr(parts[0], name).shape[1:])
    out = ReferenceImage(radiance=cat("radiance"), uncertainty=cat("uncertainty"), kind=cat("kind"),
                         single=cat("single"), multiple=cat("multiple"), orders=parts[0].orders,
                         converged=parts[0].converged, seconds=time.perf_counter() - start, timings=timings)
    if use_cache:
        cache.store(image_key, out)
    return out


def _fields(atm, orders, res, tolerance, runner, progress, use_cache, version) -> truth.Precomputed:
    """The fine and coarse multiple-scattering fields, solved side by side, cached."""
    key = "fields-" + cache.key(atmosphere_key(atm), orders, repr(res), tolerance, version) + ".pkl"
    if use_cache:
        hit = cache.load(key)
        if isinstance(hit, truth.Precomputed):
            return hit
    fine, coarse = runner.solve_pair(atm, res, orders, tolerance, progress)
    pre = truth.Precomputed(fine, coarse, orders)
    if fine.orders:  # the ground's sky irradiance, once here rather than in every worker
        truth.ground_skylight(atm, pre)
    if use_cache:
        cache.store(key, pre)
    return pre


def cached_fields(atm: Atmosphere, orders=None, resolution: multiple.Resolution | None = None,
                  tolerance: float = 1e-3, use_cache: bool = True) -> truth.Precomputed:
    """The precomputed fields (and the ground's sky irradiance) of an atmosphere for
    truth.radiance(precomputed=...), solved in this process and cached on disk keyed by the
    atmosphere, the grid and the code, as the reference images' are."""
    res = resolution or multiple.Resolution()
    runner = _Runner(1, None)
    try:
        return _fields(atm, orders, res, tolerance, runner, None, use_cache, cache.code_version(*_CODE))
    finally:
        runner.close()


def _solve(atm, res, orders, tolerance):
    return multiple.solve(atm, res, orders=orders, tolerance=tolerance)


def _single(atm, origin, rays, to_sun, res, samples, sun_samples):
    return truth.single_parts(atm, origin, rays, to_sun, res, samples, sun_samples)


def _tile(atm, origin, rays, to_sun, orders, pre, samples, sun_samples, single):
    if hasattr(single, "result"):  # a future of this process's pool
        single = single.result()
    out = truth.radiance(atm, origin, rays, to_sun, orders=orders, precomputed=pre, samples=samples,
                         sun_samples=sun_samples, single=single)
    out.by_order = None
    return out


class _Runner:
    """Where the work runs: this process, a process pool, or a Dask cluster."""

    def __init__(self, workers, dask_address):
        self.client = None
        self.pool = None
        if dask_address:
            try:
                from distributed import Client
            except ImportError:
                raise NauscatError("dask_address needs the 'distributed' package: pip install 'dask[distributed]'") \
                    from None
            self.client = Client(dask_address)
        else:
            n = workers if workers is not None else (os.cpu_count() or 1)
            if n > 1:
                from ..lifetime import pool_worker_init

                self.pool = cf.ProcessPoolExecutor(max_workers=n, mp_context=mp.get_context("spawn"),
                                                   initializer=pool_worker_init, initargs=(os.getpid(),))

    def close(self):
        if self.pool is not None:
            self.pool.shutdown()
        if self.client is not None:
            self.client.close()

    def solve_pair(self, atm, res, orders, tolerance, progress):
        if self.client is None and self.pool is None:
            fine = multiple.solve(atm, res, orders=orders, tolerance=tolerance,
                                  progress=(lambda d, t: progress("fields", d, t)) if progress else None)
            coarse = multiple.solve(atm, res.coarse(), orders=fine.orders + 1) if fine.orders else None
            return fine, coarse
        # the coarse twin must compute the fine field's orders; for orders=None both iterate to the
        # same tolerance, then the coarse one is re-solved if it stopped at another order
        submit = self.client.submit if self.client is not None else self.pool.submit
        f_fine = submit(_solve, atm, res, orders, tolerance)
        f_coarse = submit(_solve, atm, res.coarse(), orders, tolerance)
        fine = f_fine.result()
        if progress:
            progress("fields", 1, 2)
        coarse = f_coarse.result()
        if fine.orders and coarse.orders != fine.orders:
            coarse = submit(_solve, atm, res.coarse(), fine.orders + 1, tolerance).result()
        if progress:
            progress("fields", 2, 2)
        return fine, (coarse if fine.orders else None)

    def submit_singles(self, atm, origin, rays, to_sun, chunks, res, samples, sun_samples):
        """Futures (or, in this process, None: computed with the tile) of each chunk's single scattering."""
        if self.client is None and self.pool is None:
            return [None] * len(chunks)
        submit = self.client.submit if self.client is not None else self.pool.submit
        return [submit(_single, atm, origin, rays[a:b], to_sun, res, samples, sun_samples) for a, b in chunks]

    def map_tiles(self, atm, origin, rays, to_sun, chunks, orders, pre, samples, sun_samples, singles, progress):
        results = [None] * len(chunks)
        if self.client is None and self.pool is None:
            for k, (a, b) in enumerate(chunks):
                results[k] = _tile(atm, origin, rays[a:b], to_sun, orders, pre, samples, sun_samples, None)
                if progress:
                    progress("tiles", k + 1, len(chunks))
            return results
        if self.client is not None:
            pre_f, atm_f = self.client.scatter([pre, atm], broadcast=True)
            futures = {self.client.submit(_tile, atm_f, origin, rays[a:b], to_sun, orders, pre_f, samples,
                                          sun_samples, singles[k], pure=False): k for k, (a, b) in enumerate(chunks)}
            from distributed import as_completed
            done_iter = as_completed(futures)
        else:
            futures = {}
            for k, (a, b) in enumerate(chunks):  # a pool's futures do not travel: wait for each single here
                futures[self.pool.submit(_tile, atm, origin, rays[a:b], to_sun, orders, pre, samples, sun_samples,
                                         singles[k].result())] = k
            done_iter = cf.as_completed(futures)
        for done, fut in enumerate(done_iter, 1):
            results[futures[fut]] = fut.result()
            if progress:
                progress("tiles", done, len(chunks))
        return results


# ------------------------------------------------------------------ the layout `nauscat reference` writes
KINDS = {0: "space", 1: "ground", 2: "sky"}  # ReferenceImage.kind
LAYOUT_FORMAT = "nauscat-layout/1"


def layout_paths(output: str) -> dict[str, str]:
    """OUT.npy and the files beside it."""
    stem = output[:-4] if output.endswith(".npy") else output
    return {"radiance": output, "uncertainty": f"{stem}.uncertainty.npy", "kind": f"{stem}.kind.npy",
            "display": f"{stem}.display.npy", "sidecar": f"{stem}.json"}


def display_of(radiance: np.ndarray, exposure: float) -> np.ndarray:
    """What the ports' tonemap pass shows: 1 - exp(-exposure L), 8 bits."""
    return np.clip(np.rint(255.0 * (1.0 - np.exp(-exposure * radiance))), 0, 255).astype(np.uint8)


def layout_sidecar(project: m.Project, pipeline: str | None, ref: ReferenceImage, exposure: float, output: str,
                   *, ozone: bool, ground: bool, seconds: float) -> dict:
    """OUT.json: what was computed, and the passes a comparison sees (generic: arrays, masks where
    the kind array equals a value; the comparison harness knows nothing of scattering)."""
    names = {k: os.path.basename(v) for k, v in layout_paths(output).items()}
    model = ("single scattering" if ref.orders == 1 else f"orders 1-{ref.orders}") + \
        ("" if ozone else ", no ozone") + ("" if ground else ", black ground")
    return {
        "format": LAYOUT_FORMAT,
        "what": "the physical reference of a view (nauscat reference)",
        "project": project.path, "pipeline": pipeline, "size": [int(ref.radiance.shape[1]), int(ref.radiance.shape[0])],
        "model": model, "orders": ref.orders, "converged": bool(ref.converged), "ozone": ozone, "ground": ground,
        "exposure": exposure, "seconds": round(seconds, 3), "rows": "top row first",
        "files": {k: names[k] for k in ("radiance", "uncertainty", "kind", "display")},
        "kinds": {str(k): v for k, v in KINDS.items()},
        "passes": {
            # each pass's pixels, one pixel in from the edges a rasterised planet may draw either way
            "sky": {"sky": {"array": names["radiance"], "mask": {"array": names["kind"], "equals": 2, "erode": 1}}},
            "ground": {"ground": {"array": names["radiance"],
                                  "mask": {"array": names["kind"], "equals": 1, "erode": 1}}},
            "tonemap": {"output": {"array": names["display"],
                                   "mask": {"array": names["kind"], "equals": [0, 1, 2], "erode": 1}}},
        },
    }


def worst_uncertainty(ref: ReferenceImage) -> float:
    """The largest uncertainty relative to the radiance over the sky and ground pixels (pixels darker
    than 1e-3 of the brightest are left out: their bound is absolute)."""
    lit = (ref.kind > 0)[..., None] & (ref.radiance > 1e-3 * max(float(ref.radiance.max()), 1e-300))
    if not lit.any():
        return 0.0
    return float((ref.uncertainty[lit] / ref.radiance[lit]).max())


def exposure_of(project: m.Project, default: float = 2.0) -> float:
    value = project.user_values.get("RENDERER", {}).get("fExposure", default)
    return float(value) if math.isfinite(value) else default
