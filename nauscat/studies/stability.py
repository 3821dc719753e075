"""Stability where methods fail: sweep the atmosphere, the camera, the sun, the planet's size and
the sample count for each port; count NaN/Inf, measure the error against the reference and the
jump across the space/atmosphere switch; draw the maps.

A point is the earth-from-space project of a port with its constants overridden and its `limb`
camera and sun moved: the camera at `altitude` atmosphere thicknesses above the ground, looking a
little below its horizon (sky above, ground below); the sun `sun` degrees from its zenith (past 90:
below the horizon). O'Neil's ports get INNER, OUTER, SCALE_DEPTH and SAMPLES; the LUT ports
(Bruneton, Hillaire) the same atmosphere as the physical parameters they read (radii, scale
heights, the Rayleigh and Mie coefficients O'Neil's constants stand for, Atmosphere.oneil) and the
sample count as their per-ray steps, so that the same sweep reaches the edges of their
parametrisations: a camera on the top boundary and just outside it, below the ground, the sun below
the horizon, planets of radius 1 to 6.36e6, thin and thick atmospheres.

Each point is rendered with the port's full model and every target is checked for NaN/Inf; the
sky's error is measured against the numpy single-scattering reference, so the LUT ports are
rendered a second time with single scattering only (their parametrisation's error, not the
multiple scattering O'Neil lacks). The jump at the boundary: O'Neil's inside and outside shaders
from the very same point; the LUT ports' one shader from just inside and just outside."""
from __future__ import annotations

import json
import math
import os
from dataclasses import asdict, dataclass

import numpy as np

from .bench import error_metrics, linear_sky, sky_tone_mapped
from . import methods as M
from .common import erode, projects_folder, sky_mask, worker_context, worker_init

SCENE, VIEW = "earth-from-space", "limb"  # the scene folder whose ports are swept, and the view moved
# what a port declares (its constants; nauscat.studies.methods for the RENDERER attributes): O'Neil's
# parametrisation, or the physical one (nauscat.physics.Atmosphere's names); the per-ray step counts the
# sample axis sets; the defines that leave single scattering only (the first the port defines)
ONEIL = ("INNER", "OUTER", "SCALE_DEPTH", "SAMPLES")
PHYSICAL = ("BOTTOM_RADIUS", "TOP_RADIUS", "RAYLEIGH_SCALE_HEIGHT", "MIE_SCALE_HEIGHT", "MIE_SCATTERING",
            "MIE_EXTINCTION", "RAYLEIGH_R", "RAYLEIGH_G", "RAYLEIGH_B")
STEPS = ("SINGLE_STEPS", "SKYVIEW_SAMPLES", "SPACE_SAMPLES")
SINGLE_ONLY = ({"MS_FACTOR": 0.0}, {"SCATTERING_ORDERS": 1.0})
BOUNDARY_EPS = 1e-3  # thicknesses either side of the top boundary for the LUT ports' jump
DEFAULT = {"thickness": 0.025, "scale_depth": 0.25, "altitude": 0.5, "sun": 60.0, "radius": 10.0, "samples": 5}
ALTITUDES = {"below": -0.1, "ground": 0.0, "inside": 0.5, "outer": 1.0, "outside": 1.02, "far": 20.0}
MAPS_FULL = {
    "thickness x scale depth": ("thickness", [0.01, 0.025, 0.05, 0.1], "scale_depth", [0.1, 0.25, 0.5]),
    "camera altitude x sun angle": ("altitude", list(ALTITUDES.values()), "sun", [0.0, 45.0, 90.0, 100.0, 135.0, 180.0]),
    "planet radius x samples": ("radius", [1.0, 10.0, 40.0, 1e4, 6.36e6], "samples", [1, 2, 5, 10, 20]),
}
MAPS_QUICK = {
    "thickness x scale depth": ("thickness", [0.01, 0.025, 0.1], "scale_depth", [0.1, 0.25, 0.5]),
    "camera altitude x sun angle": ("altitude", [-0.1, 0.5, 1.0, 20.0], "sun", [0.0, 90.0, 180.0]),
    "planet radius x samples": ("radius", [1.0, 10.0, 1e4, 6.36e6], "samples", [2, 10]),
}
SIZE_FULL, SIZE_QUICK = (40, 40), (24, 24)


def find_ports(projects: str | None = None, options=None) -> dict[str, str]:
    """The ports the sweep measures: the methods of the scene folder (studies/methods.py) that declare
    the RENDERER attribute bStabilityPort, by name, and their project files."""
    from ..project.options import LoadOptions

    options = options or LoadOptions()
    found, _ = M.discover(projects_folder(projects, check=True) / SCENE, VIEW, options)
    out = {}
    for meth in found:
        if options.load(meth.path, only_defined=True).user_values.get("RENDERER", {}).get("bStabilityPort"):
            out[meth.name] = meth.path
    return out


def kind_of(constants) -> str:
    """'oneil' or 'physical': which constants a port's atmosphere is set by."""
    if all(n in constants for n in ONEIL):
        return "oneil"
    if all(n in constants for n in PHYSICAL):
        return "physical"
    from ..errors import NauscatError

    raise NauscatError(f"a stability port defines the constants {', '.join(ONEIL)} (O'Neil's) or "
                       f"{', '.join(PHYSICAL)} (the physical ones)")


@dataclass(frozen=True)
class Point:
    port: str
    thickness: float
    scale_depth: float
    altitude: float  # in atmosphere thicknesses above the ground
    sun: float  # degrees from the camera's zenith
    radius: float
    samples: int
    size: tuple[int, int]
    projects: str = ""  # the scenes' folder (--projects); empty: projects_folder()

    @property
    def outer(self) -> float:
        return self.radius * (1.0 + self.thickness)


def camera_for(p: Point, altitude: float | None = None) -> dict:
    """The camera at `altitude` thicknesses up, looking at its horizon (or along the surface)."""
    T = p.outer - p.radius
    r = p.radius + (p.altitude if altitude is None else altitude) * T
    dip = math.acos(min(1.0, p.radius / r)) if r > p.radius else 0.0
    look = -(dip * 0.5 + math.radians(2.0))  # a little below the horizon: sky above, ground below
    view = (0.0, math.cos(look), math.sin(look))
    near = max(1e-6 * p.radius, 1e-4 * T)
    return {"POSITION": (0.0, 0.0, r, 1.0), "VIEW": (*view, 0.0), "UP": (0.0, 0.0, 1.0, 0.0), "FOV": 40.0,
            "NEAR": near, "FAR": 4.0 * r + 10.0 * T, "TYPE": "PERSPECTIVE"}


def sun_for(p: Point) -> tuple:
    a = math.radians(p.sun)
    to_sun = (0.0, math.sin(a), math.cos(a))  # in the camera's vertical plane, towards where it looks
    return (-to_sun[0], -to_sun[1], -to_sun[2], 0.0)


def atmosphere_of(p: Point):
    from ..physics import Atmosphere

    return Atmosphere.oneil(inner=p.radius, outer=p.outer, scale_depth=p.scale_depth,
                            esun=15.0)  # the earth-from-space ports' ESun


def port_path(p: Point) -> str:
    return str(projects_folder(p.projects or None) / SCENE / f"{p.port}.xml")


def constants_of(path: str) -> dict:
    from ..project.loader import load

    return dict(load(path).constants)


def defines_for(p: Point, single: bool = False, constants: dict | None = None) -> dict:
    """The constants that set a point's atmosphere and sample count in its port (the port's own
    constants, `constants`, say which it has)."""
    constants = constants_of(port_path(p)) if constants is None else constants
    if kind_of(constants) == "oneil":
        return {"INNER": p.radius, "OUTER": p.outer, "SCALE_DEPTH": p.scale_depth, "SAMPLES": p.samples}
    atm = atmosphere_of(p)
    out = {"BOTTOM_RADIUS": atm.planet_radius, "TOP_RADIUS": atm.top_radius,
           "RAYLEIGH_SCALE_HEIGHT": atm.rayleigh_scale_height, "MIE_SCALE_HEIGHT": atm.mie_scale_height,
           "MIE_SCATTERING": float(atm.beta_mie_scattering[0]), "MIE_EXTINCTION": float(atm.beta_mie_extinction[0]),
           **{f"RAYLEIGH_{c}": float(b) for c, b in zip("RGB", atm.beta_rayleigh)}}
    out.update({name: p.samples for name in STEPS if name in constants})
    if "AP_RANGE" in constants:
        out["AP_RANGE"] = 0.05 * p.radius  # the volume's depth, in proportion to the planet (0.5 at radius 10)
    if single:
        out.update(next((d for d in SINGLE_ONLY if all(k in constants for k in d)), {}))
    return out


def one_side(project, pipeline: str, side: str):
    """A copy of the (read-only) project whose `pipeline` draws with `side`'s maps ("inside" or
    "outside") whatever the camera: the maps of the other side dropped, the conditions of the rest."""
    import dataclasses

    def unconditional(pass_):
        maps = tuple(dataclasses.replace(mp, condition=None) for mp in pass_.material_maps
                     if mp.condition is None or mp.condition.side == side)
        return dataclasses.replace(pass_, material_maps=maps)

    pipelines = tuple(dataclasses.replace(pl, passes=tuple(unconditional(ps) for ps in pl.passes))
                      if pl.name == pipeline else pl for pl in project.pipelines)
    return dataclasses.replace(project, pipelines=pipelines)


class Renderer:
    """A worker's runtimes, one per port and defines, on the worker's GL context: the points of one
    atmosphere share one runtime (its LUTs are computed once; they run again only when the sun moves,
    which the precomputation may depend on), instead of a new context and runtime per point."""

    def __init__(self, options=None, keep: int = 4):
        from ..project.options import LoadOptions

        self.options = options or LoadOptions()
        self.keep = keep
        self.runtimes: dict = {}  # key -> [runtime, project, sun of its last precomputation]
        self.constants: dict[str, dict] = {}

    def kind(self, p: Point) -> str:
        return kind_of(self._constants(p))

    def _constants(self, p: Point) -> dict:
        path = port_path(p)
        if path not in self.constants:
            self.constants[path] = dict(self.options.load(path, only_defined=True).constants)
        return self.constants[path]

    def _runtime(self, p: Point, single: bool, force: str | None):
        from ..render.execution.runtime import Runtime
        from .bench import rerun_once

        defines = defines_for(p, single, self._constants(p))
        key = (p.port, p.projects, tuple(sorted(defines.items())), force, p.size)
        entry = self.runtimes.pop(key, None)
        if entry is None:
            project = self.options.load(port_path(p), defines, only_defined=True)
            if force:
                project = one_side(project, VIEW, force)
            rt = Runtime(project, size=p.size, pipeline=VIEW, ctx=worker_context(),
                         allow_scripts=self.options.allow_scripts)
            lit = any(q.camera or q.lights for q in project.get_pipeline(VIEW).passes if q.mode == "RUN_ONCE")
            entry = [rt, project, sun_for(p) if lit else None]
        elif entry[2] is not None and entry[2] != sun_for(p):
            rerun_once(entry[0])
            entry[2] = sun_for(p)
        self.runtimes[key] = entry  # the most recent last
        while len(self.runtimes) > self.keep:
            old = next(iter(self.runtimes))
            self.runtimes.pop(old)[0].release()
        return entry

    def render(self, p: Point, camera: dict, force: str | None = None, single: bool = False):
        """Render a point; `force` = "inside" or "outside" picks that side's shaders whatever the camera
        (O'Neil's ports); `single`: a LUT port with single scattering only."""
        rt, project, _ = self._runtime(p, single, force)
        rt.cameras["Limb"].values.update(camera)
        rt.lights["Sun"].values.update(DIRECTION=sun_for(p), NORMALIZED_DIRECTION=sun_for(p))
        rt.render()
        out = {"sky": rt.read("sky"), "ground": rt.read("ground"), "output": rt.read()}
        exposure = float(project.user_values["RENDERER"]["fExposure"])
        return out, exposure, sky_tone_mapped(project)

    def release(self) -> None:
        for entry in self.runtimes.values():
            entry[0].release()
        self.runtimes.clear()


def reference_and_mask(p: Point, camera: dict):
    from ..physics.reference import camera_rays, single_scattering

    atm = atmosphere_of(p)
    w, h = p.size
    rays = camera_rays(camera["POSITION"][:3], camera["VIEW"][:3], camera["UP"][:3], camera["FOV"], w, h)
    origin = np.asarray(camera["POSITION"][:3], float)
    to_sun = -np.asarray(sun_for(p)[:3])
    ref = single_scattering(atm, origin, rays, to_sun, samples=64, sun_samples=32).reshape(h, w, 3)
    return ref, erode(sky_mask(origin, rays, p.radius, p.outer).reshape(h, w), 1)


def away_from_edges(p: Point, camera: dict) -> np.ndarray:
    """The pixels more than one pixel from the planet's horizon and the atmosphere's edge."""
    from ..physics.reference import camera_rays

    w, h = p.size
    rays = camera_rays(camera["POSITION"][:3], camera["VIEW"][:3], camera["UP"][:3], camera["FOV"], w, h)
    origin = np.asarray(camera["POSITION"][:3], float)
    sky = sky_mask(origin, rays, p.radius, p.outer).reshape(h, w)
    b, oo = rays @ origin, float(origin @ origin)
    disc = b * b - oo + p.radius ** 2
    planet = ((disc >= 0) & (-b - np.sqrt(np.maximum(disc, 0)) > 0)).reshape(h, w)
    space = ~(sky | planet)
    return erode(sky, 1) | erode(planet, 1) | erode(space, 1)


def run_point(p: Point, renderer: Renderer | None = None) -> dict:
    """Render one point; count non-finite values; error of the sky against the reference; for a
    camera on the outer radius, the jump between just inside and just outside."""
    own = renderer is None
    renderer = renderer or Renderer()
    try:
        return _run_point(p, renderer)
    finally:
        if own:
            renderer.release()


def _run_point(p: Point, renderer: Renderer) -> dict:
    _render = renderer.render
    lut = renderer.kind(p) == "physical"
    camera = camera_for(p)
    out, exposure, tone_mapped = _render(p, camera)
    nonfinite = {k: int((~np.isfinite(v)).sum()) for k, v in out.items() if v.dtype.kind == "f"}
    result = {**asdict(p), "nan_inf": sum(nonfinite.values()), "nan_inf_by_target": nonfinite}
    ref, mask = reference_and_mask(p, camera)
    if lut:  # its parametrisation's error: single scattering against single scattering
        single = _render(p, camera, single=True)[0]
        result["nan_inf"] += sum(int((~np.isfinite(v)).sum()) for v in single.values() if v.dtype.kind == "f")
        sky = single["sky"]
    else:
        sky = out["sky"]
    if mask.sum() >= 4 and np.isfinite(sky[mask]).all() and np.isfinite(ref[mask]).all() and ref[mask].max() > 0:
        representable = mask & (sky[..., :3].max(axis=2) < 0.995) if tone_mapped else mask
        errors = error_metrics(linear_sky(tone_mapped, sky, exposure), ref, mask, exposure, representable)
        result.update(rel_rmse=errors["rel_rmse"], max_8bit_step=errors["max_8bit_step"])
    else:
        result.update(rel_rmse=None, max_8bit_step=None)
    result["sky_pixels"] = int(mask.sum())
    if result["rel_rmse"] is None:
        result["unmeasured"] = ("no sky pixels in view" if mask.sum() < 4 else
                                "non-finite pixels" if not np.isfinite(sky[mask]).all() else
                                "the reference is dark (the sun below the horizon: no single scattering)")
    if p.altitude == 1.0 and lut:
        # the LUT ports have one shader for both sides: just inside the top boundary against just
        # outside, away from the planet's horizon and the atmosphere's edge (a ray that grazes
        # either changes sides with the camera: that is the horizon, not a jump at the boundary)
        below = _render(p, camera_for(p, 1.0 - BOUNDARY_EPS))[0]
        above = _render(p, camera_for(p, 1.0 + BOUNDARY_EPS))[0]
        keep = away_from_edges(p, camera)
        jump = np.abs(below["output"][..., :3].astype(int) - above["output"][..., :3].astype(int))[keep]
        result["switch_jump_8bit"] = int(jump.max())
        result["switch_jump_mean"] = float(jump.mean())
    elif p.altitude == 1.0:
        # the switch, with the camera on the outer radius: the FromAtmosphere shaders against the
        # FromSpace ones from the very same point (moving the camera would measure the sphere's facets)
        inside = _render(p, camera, force="inside")[0]
        outside = _render(p, camera, force="outside")[0]
        jump = np.abs(inside["output"][..., :3].astype(int) - outside["output"][..., :3].astype(int))
        result["switch_jump_8bit"] = int(jump.max())
        result["switch_jump_mean"] = float(jump.mean())
    return result


def points(quick: bool = False, ports=None, projects: str | None = None, options=None) -> list[tuple[str, Point]]:
    """The sweep's points (map name, point) of `ports` (default: every port found, see find_ports())."""
    folder = str(projects_folder(projects, check=True))
    ports = tuple(ports) if ports else tuple(find_ports(projects, options))
    maps = MAPS_QUICK if quick else MAPS_FULL
    size = SIZE_QUICK if quick else SIZE_FULL
    out = []
    for port in ports:
        for name, (kx, xs, ky, ys) in maps.items():
            for x in xs:
                for y in ys:
                    params = dict(DEFAULT, **{kx: x, ky: y})
                    out.append((name, Point(port, params["thickness"], params["scale_depth"], params["altitude"],
                                            params["sun"], params["radius"], int(params["samples"]), size,
                                            folder)))
    return out


def run_batch(batch: list[Point], options=None) -> list[dict]:
    """Points in this process, on one GL context and runtimes shared where the defines agree."""
    renderer = Renderer(options)
    try:
        return [run_point(p, renderer) for p in batch]
    finally:
        renderer.release()


def batches(todo: list[tuple[str, Point]], workers: int) -> list[list[int]]:
    """The points' indices in batches: those of one port and map together (they share runtimes),
    ordered by atmosphere, split so that every worker has work."""
    groups: dict = {}
    for i, (name, p) in enumerate(todo):
        groups.setdefault((p.port, name), []).append(i)
    out = []
    for idx in groups.values():
        idx.sort(key=lambda i: (todo[i][1].thickness, todo[i][1].scale_depth, todo[i][1].radius,
                                todo[i][1].samples, todo[i][1].sun))
        out.append(idx)
    while len(out) < 2 * workers and max(map(len, out), default=0) > 1:  # split the largest in halves
        big = max(out, key=len)
        out.remove(big)
        out += [big[:len(big) // 2], big[len(big) // 2:]]
    return sorted(out, key=len, reverse=True)


def run(quick: bool = False, workers: int | None = None, progress=True, ports=None,
        projects: str | None = None, options=None) -> list[dict]:
    import concurrent.futures as cf
    import multiprocessing as mp

    from ..progress import bar_of

    bar = bar_of(progress, 0, "stability")
    try:
        bar.stage("planning")
        todo = points(quick, ports, projects, options)
        bar.add(len(todo))
        bar.stage("points")
        workers = workers or max(1, min(len(todo), os.cpu_count() or 1))
        threads = max(1, (os.cpu_count() or 1) // workers)
        results: list[dict | None] = [None] * len(todo)
        with cf.ProcessPoolExecutor(max_workers=workers, mp_context=mp.get_context("spawn"),
                                    initializer=worker_init, initargs=(threads, os.getpid())) as pool:
            futures = {pool.submit(run_batch, [todo[i][1] for i in idx], options): idx
                       for idx in batches(todo, workers)}
            for fut in cf.as_completed(futures):
                idx = futures[fut]
                for i, r in zip(idx, fut.result()):
                    results[i] = {**r, "map": todo[i][0]}
                bar.step(f"{todo[idx[0]][1].port} {todo[idx[0]][0]}", n=len(idx))
    finally:
        bar.close()
    return results


# ------------------------------------------------------------------------------ ground shader math

def ground_transmittance(radius: float, camera_height: float, scale_depth: float = 0.25,
                         thickness: float = 0.025, consistent: bool = False, from_space: bool = True,
                         cos_camera: float = 1.0, cos_light: float = 1.0, samples: int = 2) -> np.ndarray:
    """O'Neil's ground-shader transmittance c1 (blue channel first... all three), in numpy, as written
    (the camera/entry density in unscaled units) or consistent (scaled): the §3.2e failure."""
    from ..physics.oneil import scale

    inner, outer = radius, radius * (1.0 + thickness)
    T = outer - inner
    inv_wl4 = 1.0 / np.array([0.650, 0.570, 0.475]) ** 4
    ext = 4 * math.pi * (0.0025 * inv_wl4 + 0.0010)
    s_over_sd = (1.0 / T) / scale_depth
    start_h = outer if from_space else camera_height
    depth0 = math.exp((inner - start_h) * s_over_sd) if consistent else math.exp((inner - start_h) / scale_depth)
    # a vertical ray from the start height down to the ground, camera and light angles at the ground
    fc, fl = scale(cos_camera, scale_depth), scale(cos_light, scale_depth)
    far = start_h - inner
    step = far / samples
    att = np.ones(3)
    for i in range(samples):
        h = start_h - (i + 0.5) * step
        depth = math.exp(s_over_sd * (inner - h))
        scatter = depth * (fl + fc) - depth0 * fc
        att = np.exp(-scatter * ext)
    return att


def ground_failures() -> list[dict]:
    """The ground shaders' camera-depth term: as written against consistent, for radii 1, 10, 40, 10000."""
    rows = []
    for radius in (1.0, 10.0, 40.0, 1e4):
        T = 0.025 * radius
        for from_space, h in ((True, 0.0), (False, radius + 0.04 * T)):
            written = ground_transmittance(radius, h, from_space=from_space)
            fixed = ground_transmittance(radius, h, from_space=from_space, consistent=True)
            rows.append({"radius": radius, "shader": "GroundFromSpace" if from_space else "GroundFromAtmosphere",
                         "T_written_blue": float(written[2]), "T_consistent_blue": float(fixed[2]),
                         "exceeds_one": bool((written > 1.0 + 1e-9).any())})
    return rows


def summary(results: list[dict]) -> dict:
    by_port: dict[str, dict] = {}
    for r in results:
        s = by_port.setdefault(r["port"], {"points": 0, "nan_inf_points": 0, "worst_rel_rmse": 0.0,
                                           "worst_at": None, "switch_jump_8bit": 0, "in_fit_worst": 0.0})
        s["points"] += 1
        if r["nan_inf"]:
            s["nan_inf_points"] += 1
        if r["rel_rmse"] is not None and r["rel_rmse"] > s["worst_rel_rmse"]:
            s["worst_rel_rmse"] = r["rel_rmse"]
            s["worst_at"] = {k: r[k] for k in ("thickness", "scale_depth", "altitude", "sun", "radius", "samples")}
        in_fit = (r["thickness"] == 0.025 and r["scale_depth"] == 0.25 and r["radius"] == 10.0
                  and 0.0 <= r["altitude"] < 1.0 and r["sun"] <= 90 and r["samples"] >= 5)
        if in_fit and r["rel_rmse"] is not None:
            s["in_fit_worst"] = max(s["in_fit_worst"], r["rel_rmse"])
        s["switch_jump_8bit"] = max(s["switch_jump_8bit"], r.get("switch_jump_8bit", 0) or 0)
    return by_port


def write(results: list[dict], folder: str) -> dict:
    """stability.json and the maps in `folder`, all or nothing (the previous results stay until the
    new ones are complete)."""
    from ..files import atomic_folder, write_text

    with atomic_folder(folder) as tmp:
        from .stability_maps import draw_maps

        maps = draw_maps(results, tmp, {**MAPS_FULL, **{k: v for k, v in MAPS_QUICK.items() if k not in MAPS_FULL}})
        data = {"summary": summary(results), "ground_shaders": ground_failures(), "results": results}
        write_text(os.path.join(tmp, "stability.json"), json.dumps(data, indent=2))
    return {"json": os.path.join(folder, "stability.json"),
            "maps": [os.path.join(folder, os.path.relpath(p, tmp)) for p in maps], "summary": data["summary"],
            "ground": data["ground_shaders"]}
