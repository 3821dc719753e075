"""Are the reference's error bars calibrated? Random rays against the independent Monte Carlo.

Draws rays from a fixed seed (`draw`): both atmospheres (`atmospheres`);
observers from the ground to space; the sun from +90° to −8° above the observer's horizon; classes
sky, ground (of which "twilight ground": the ground point's sun between −10° and +3°), aureole
(within 3° of the sun), limb (from space, tangent points inside the atmosphere). Each ray's
Monte Carlo (physics/montecarlo.py, `--paths` per channel) is stored in
bench/results/truth/calibration.json with the ray itself, so tests/test_physics_calibration.py
checks the reference against the same answers without re-tracing them. Then the reference
(radiance(orders=None), default grid) for every ray, and the coverage: the share within 2 and 5
combined σ (σ² = σ_MC² + (uncertainty/2)²: the reference's bar is read as a 2σ bound), the median
|difference|, per class and in all.

    python3 bench/truth_calibration.py [--rays 200] [--paths 8000] [--seed 2024] [--mc-only] [--resume]
        [--shard i/n]   (shards trace in parallel; a final --resume run merges them and scores)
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
    """Bruneton's Earth (ground albedo 0.1) and O'Neil's preset with a grey ground of albedo 0.3 (its
    default ground is black, which would leave the ground rays untested there)."""
    return {"earth": Atmosphere.earth(), "oneil": Atmosphere.oneil(ground_albedo=0.3)}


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


def _key(ray):
    return json.dumps([ray["origin"], ray["direction"], ray["sun"], ray["atmosphere"]])


def known(paths=0, files=()) -> dict:
    """Monte Carlo answers already traced (calibration.json and shard files), by ray."""
    old = {}
    for path in [DATA, *files]:
        if Path(path).exists():
            for r in json.loads(Path(path).read_text())["rays"]:
                if "mc" in r and r.get("paths", 0) >= paths:
                    old[_key(r)] = r
    return old


def run_mc(rays, paths, seed, resume, shard=(0, 1)):
    old = known(paths, sorted(OUT.glob("calibration-shard*.json"))) if resume else {}
    atms = atmospheres()
    out = DATA if shard == (0, 1) else OUT / f"calibration-shard{shard[0]}.json"
    for i, ray in enumerate(rays):
        if _key(ray) in old:
            ray.update({k: old[_key(ray)][k] for k in ("mc", "mc_stderr", "paths", "mc_seconds")})
            continue
        if i % shard[1] != shard[0]:
            continue
        t0 = time.perf_counter()
        mean, err = montecarlo.radiance(atms[ray["atmosphere"]], ray["origin"], ray["direction"], ray["sun"],
                                        paths=paths, seed=seed + i)
        ray.update(mc=mean.tolist(), mc_stderr=err.tolist(), paths=paths, mc_seconds=time.perf_counter() - t0)
        print(f"{i:4d} {ray['atmosphere']:6s} {ray['kind']:8s} σ/mean {np.round(err / np.maximum(mean, 1e-300) * 100, 2)} %"
              f" {ray['mc_seconds']:.1f} s", flush=True)
        save(rays, paths, seed, out)
    save(rays, paths, seed, out)


def save(rays, paths, seed, path=DATA):
    OUT.mkdir(parents=True, exist_ok=True)
    Path(path).write_text(json.dumps(dict(seed=seed, paths=paths, rays=rays), indent=0))


def reference_pass(rays):
    """The reference (orders=None, default grid, the fields cached) for every ray: adds
    'reference' and 'uncertainty'; returns the seconds (fields, rays)."""
    from nauscat.physics import truth
    from nauscat.studies.reference import cached_fields

    atms = atmospheres()
    t0 = time.perf_counter()
    pres = {name: cached_fields(atm) for name, atm in atms.items()}
    t1 = time.perf_counter()
    for ray in rays:
        out = truth.radiance(atms[ray["atmosphere"]], ray["origin"], [ray["direction"]], ray["sun"],
                             precomputed=pres[ray["atmosphere"]])
        ray.update(reference=out.radiance[0].tolist(), uncertainty=out.uncertainty[0].tolist())
    return t1 - t0, time.perf_counter() - t1


UNRESOLVED = 0.2  # a Monte Carlo channel with σ above this share of its mean (or zero) resolves nothing


def scores(rays, dark=1e-4):
    """Per ray and channel: z, the difference in combined σ (σ² = σ_MC² + (uncertainty/2)²); the
    relative difference; `bright`, channels above `dark` of the brightest ray's Monte Carlo; and
    `resolved`, channels the Monte Carlo resolves (σ_MC > 0 and below UNRESOLVED of its mean: in
    deep twilight a few paths carry all the light, the sample's σ is then no estimate of the error,
    and a channel whose every path gave 0 has σ = 0)."""
    ref = np.array([r["reference"] for r in rays])
    unc = np.array([r["uncertainty"] for r in rays])
    mc = np.array([r["mc"] for r in rays])
    err = np.array([r["mc_stderr"] for r in rays])
    sigma = np.sqrt(err**2 + (unc / 2) ** 2)
    with np.errstate(divide="ignore", invalid="ignore"):
        z = np.where(sigma > 0, np.abs(ref - mc) / sigma, np.where(np.abs(ref - mc) > 0, np.inf, 0.0))
        rel = np.abs(ref - mc) / mc
    bright = mc > dark * mc.max(axis=0)
    resolved = (mc > 0) & (err > 0) & (err < UNRESOLVED * mc)
    return z, rel, bright, resolved


def summary(rays, classes):
    """Coverage per class over the channels the Monte Carlo resolves: {class: dict(n, channels,
    unresolved, within2, beyond5, median_rel, max_rel, max_rel_outside_bar)}."""
    z, rel, bright, resolved = scores(rays)
    ref = np.array([r["reference"] for r in rays])
    unc = np.array([r["uncertainty"] for r in rays])
    mc = np.array([r["mc"] for r in rays])
    rows = {}
    for name in ["all"] + sorted(set(classes)):
        sel = np.array([name == "all" or c == name for c in classes])
        ok = resolved[sel]
        zz, rr, bb = z[sel][ok], rel[sel][ok], bright[sel][ok]
        out_of_bar = (np.abs(ref - mc) > unc)[sel][ok] & bb
        rows[name] = dict(n=int(sel.sum()), channels=int(ok.sum()), unresolved=int((~ok).sum()),
                          within2=float((zz <= 2).mean()), beyond5=int((zz > 5).sum()),
                          median_rel=float(np.median(rr[bb])) if bb.any() else 0.0,
                          max_rel=float(rr[bb].max()) if bb.any() else 0.0,
                          max_rel_outside_bar=float(rr[out_of_bar].max()) if out_of_bar.any() else 0.0,
                          median_mc_rel=float(np.median((np.array([r["mc_stderr"] for r in rays]) / np.maximum(mc, 1e-300))[sel][ok])))
    return rows


def write_summary(rays, seconds, path=OUT / "calibration.md"):
    atms = atmospheres()
    classes = [ray_class(atms[r["atmosphere"]], r) for r in rays]
    rows = summary(rays, classes)
    paths = sorted({r["paths"] for r in rays})
    lines = ["# Calibration of the reference's error bars against the Monte Carlo", "",
             f"Written by `bench/truth_calibration.py`: {len(rays)} rays drawn from seed {json.loads(DATA.read_text())['seed']}"
             f" (rays and answers in calibration.json), Monte Carlo {paths[0]}–{paths[-1]} paths per channel, "
             "the reference radiance(orders=None) on the default grid. z = |reference − MC| / σ with "
             "σ² = σ_MC² + (uncertainty/2)² (the bar read as 2σ); relative numbers over channels brighter than "
             f"1e-4 of the brightest ray. Fields {seconds[0]:.0f} s, rays {seconds[1]:.0f} s on the shared 2-core machine.", "",
             f"Channels the Monte Carlo does not resolve (σ_MC = 0 or > {100 * UNRESOLVED:.0f} % of its mean: deep "
             "twilight, where a few paths carry the light) are counted apart and left out of the statistics.", "",
             "| class | rays | channels scored | unresolved | ≤ 2σ | > 5σ | median rel. diff. | median MC σ | largest | "
             "largest outside its bar |", "|---|---|---|---|---|---|---|---|---|---|"]
    for name, r in rows.items():
        lines.append(f"| {name} | {r['n']} | {r['channels']} | {r['unresolved']} | {100 * r['within2']:.1f} % | "
                     f"{r['beyond5']} | {100 * r['median_rel']:.2f} % | {100 * r['median_mc_rel']:.2f} % | "
                     f"{100 * r['max_rel']:.2f} % | {100 * r['max_rel_outside_bar']:.2f} % |")
    path.write_text("\n".join(lines) + "\n")
    print("\n".join(lines))
    return rows


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rays", type=int, default=200)
    ap.add_argument("--paths", type=int, default=8000)
    ap.add_argument("--seed", type=int, default=2024)
    ap.add_argument("--mc-only", action="store_true")
    ap.add_argument("--resume", action="store_true", help="reuse the answers already traced (and the shards')")
    ap.add_argument("--shard", default="0/1", help="i/n: trace only the rays i mod n (into a shard file)")
    args = ap.parse_args(argv)
    rays = draw(args.rays, args.seed)
    shard = tuple(int(x) for x in args.shard.split("/"))
    run_mc(rays, args.paths, args.seed, args.resume, shard)
    if args.mc_only or shard != (0, 1):
        return
    seconds = reference_pass(rays)
    save(rays, args.paths, args.seed)
    write_summary(rays, seconds)


if __name__ == "__main__":
    main()
