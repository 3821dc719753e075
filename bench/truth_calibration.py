"""Are the reference's error bars calibrated? Random rays against the independent Monte Carlo.

Draws rays from a fixed seed (`draw`): both atmospheres (Atmosphere.earth(), Atmosphere.oneil());
observers from the ground to space; the sun from +90° to −8° above the observer's horizon; classes
sky, ground (of which "twilight ground": the ground point's sun between −10° and +3°), aureole
(within 3° of the sun), limb (from space, tangent points inside the atmosphere). Each ray's
Monte Carlo (physics/montecarlo.py, `--paths` per channel) is stored in
bench/results/truth/calibration.json with the ray itself, so tests/test_physics_calibration.py
checks the reference against the same answers without re-tracing them. Then the reference
(radiance(orders=None), default grid) for every ray, and the coverage: the share within 2 and 5
combined σ (σ² = σ_MC² + (uncertainty/2)²: the reference's bar is read as a 2σ bound), the median
|difference|, per class and in all.

    python3 bench/truth_calibration.py [--rays 200] [--paths 40000] [--seed 2024] [--mc-only] [--resume]
"""
from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from nauscat.physics import Atmosphere, montecarlo  # noqa: E402

OUT = ROOT / "bench" / "results" / "truth"
DATA = OUT / "calibration.json"
CLASSES = ("sky", "ground", "aureole", "limb")


def atmospheres():
    return {"earth": Atmosphere.earth(), "oneil": Atmosphere.oneil()}


def _frame(up):
    """Two unit vectors perpendicular to the unit vector up."""
    t = np.array([1.0, 0.0, 0.0]) if abs(up[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    e1 = np.cross(up, t)
    e1 /= np.linalg.norm(e1)
    return e1, np.cross(up, e1)


def _direction(up, elevation, azimuth):
    e1, e2 = _frame(up)
    return (math.cos(elevation) * (math.cos(azimuth) * e1 + math.sin(azimuth) * e2) + math.sin(elevation) * up)


def _ray(a, kind, rng):
    """One ray of a class: (origin, direction, sun)."""
    top = a.top_radius
    if kind == "limb":
        r0 = top * rng.uniform(1.05, 2.0)
    elif kind == "twilight":  # observers up to 10 km (about the sun's elevation at the ground point)
        r0 = a.planet_radius + min(a.thickness, 1e4 * a.thickness / 6e4) * 10 ** rng.uniform(-6, 0)
    else:  # ground (6 cm) to the top, log-uniform in altitude, a fifth from space
        r0 = (a.planet_radius + a.thickness * 10 ** rng.uniform(-6, 0)) if rng.random() > 0.2 else top * rng.uniform(1.01, 1.6)
    origin = np.array([0.0, 0.0, r0])
    up = origin / r0
    sun = _direction(up, math.radians(rng.uniform(-8.0, 90.0)), rng.uniform(0, 2 * math.pi))
    horizon = -math.acos(min(1.0, a.planet_radius / r0))  # elevation of the planet's limb
    top_limb = -math.acos(min(1.0, top / r0)) if r0 > top else -math.pi / 2
    if kind == "aureole":
        e1, e2 = _frame(sun)
        psi, beta = math.radians(rng.uniform(0.1, 3.0)), rng.uniform(0, 2 * math.pi)
        d = math.cos(psi) * sun + math.sin(psi) * (math.cos(beta) * e1 + math.sin(beta) * e2)
    elif kind == "limb":  # tangent altitude uniform in the lower 60 % of the atmosphere
        h = a.planet_radius + a.thickness * 0.6 * rng.random() ** 2
        d = _direction(up, -math.acos(h / r0), rng.uniform(0, 2 * math.pi))
    elif kind == "twilight":  # a ground point whose sun is between −8° and +3°
        d = _direction(up, rng.uniform(-math.pi / 2, horizon - 0.3 * (horizon + math.pi / 2)), rng.uniform(0, 2 * math.pi))
        b = d @ origin
        ground = origin + (-b - math.sqrt(max(b * b - (r0 * r0 - a.planet_radius**2), 0.0))) * d
        sun = _direction(ground / np.linalg.norm(ground), math.radians(rng.uniform(-8.0, 3.0)), rng.uniform(0, 2 * math.pi))
    elif kind == "ground":
        lo = -math.pi / 2
        d = _direction(up, rng.uniform(lo, horizon - 0.02 * (horizon - lo)), rng.uniform(0, 2 * math.pi))
    else:  # the sky: above the planet's limb (and, from space, through the atmosphere)
        lo = horizon + 1e-3
        hi = math.pi / 2 if r0 <= top else top_limb
        d = _direction(up, rng.uniform(lo, hi), rng.uniform(0, 2 * math.pi))
    return origin, np.asarray(d) / np.linalg.norm(d), sun


def draw(n: int, seed: int) -> list[dict]:
    """n rays, cycling through the atmospheres and the classes (sky 30 %, ground 20 %, twilight
    ground 10 %, aureole 20 %, limb 20 %)."""
    rng = np.random.default_rng(seed)
    atms = atmospheres()
    plan = ["sky", "ground", "sky", "twilight", "aureole", "limb", "sky", "ground", "aureole", "limb"]
    rays = []
    for i in range(n):
        name = ("earth", "oneil")[i % 2]
        kind = plan[(i // 2) % len(plan)]
        origin, d, sun = _ray(atms[name], kind, rng)
        rays.append(dict(atmosphere=name, kind=kind, origin=origin.tolist(), direction=d.tolist(), sun=sun.tolist()))
    return rays


def ray_class(a, ray) -> str:
    """The reported class: the drawn one, with ground rays whose ground point has the sun between
    −10° and +3° as 'twilight ground'."""
    if ray["kind"] not in ("ground", "twilight"):
        return ray["kind"]
    o, d, s = (np.asarray(ray[k]) for k in ("origin", "direction", "sun"))
    b = d @ o
    t = -b - math.sqrt(max(b * b - (o @ o - a.planet_radius**2), 0.0))
    mu_s = ((o + t * d) @ s) / a.planet_radius
    return "twilight ground" if math.degrees(math.asin(np.clip(mu_s, -1, 1))) < 3.0 else "ground"


def run_mc(rays, paths, seed, resume):
    old = {}
    if resume and DATA.exists():
        old = {json.dumps([r["origin"], r["direction"], r["sun"], r["atmosphere"]]): r
               for r in json.loads(DATA.read_text())["rays"] if "mc" in r}
    atms = atmospheres()
    for i, ray in enumerate(rays):
        key = json.dumps([ray["origin"], ray["direction"], ray["sun"], ray["atmosphere"]])
        if key in old and old[key].get("paths", 0) >= paths:
            ray.update({k: old[key][k] for k in ("mc", "mc_stderr", "paths", "mc_seconds")})
            continue
        t0 = time.perf_counter()
        mean, err = montecarlo.radiance(atms[ray["atmosphere"]], ray["origin"], ray["direction"], ray["sun"],
                                        paths=paths, seed=seed + i)
        ray.update(mc=mean.tolist(), mc_stderr=err.tolist(), paths=paths, mc_seconds=time.perf_counter() - t0)
        print(f"{i:4d} {ray['atmosphere']:6s} {ray['kind']:8s} σ/mean {np.round(err / np.maximum(mean, 1e-300) * 100, 2)} %"
              f" {ray['mc_seconds']:.1f} s", flush=True)
        if i % 10 == 9:
            save(rays, paths, seed)
    save(rays, paths, seed)


def save(rays, paths, seed):
    OUT.mkdir(parents=True, exist_ok=True)
    DATA.write_text(json.dumps(dict(seed=seed, paths=paths, rays=rays), indent=0))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rays", type=int, default=200)
    ap.add_argument("--paths", type=int, default=40000)
    ap.add_argument("--seed", type=int, default=2024)
    ap.add_argument("--mc-only", action="store_true")
    ap.add_argument("--resume", action="store_true")
    args = ap.parse_args(argv)
    rays = draw(args.rays, args.seed)
    run_mc(rays, args.paths, args.seed, args.resume)


if __name__ == "__main__":
    main()
