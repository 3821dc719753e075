"""The LUT ports (Bruneton 2017, Hillaire 2020) against O'Neil's 2-sample per-vertex original, in
one run: time per frame, the precomputation, and the error of the sky.

    python3 bench/lut_ports.py [--size 128x128] [--frames 30] [--paths 200000] [-o bench/results/lut_ports.json]

Timing: every runtime shares one EGL context; frames of the original and of the ports are rendered
in turn (so that the load of a shared machine falls on all of them alike), each between two
ctx.finish() calls, timed with a wall clock; the median of --frames frames after --warmup frames, in
--rounds rounds: the ratios reported are the medians of the rounds' ratios (each round's is kept).
Also recorded: the process CPU time of each frame (all of llvmpipe's threads; less sensitive to the
other processes on the machine, more to llvmpipe's threads waiting on each other).
The precomputation (the RUN_ONCE passes): (a) cold, the first frame minus a steady frame (it includes
llvmpipe compiling each shader on its first draw, as any first frame does); (b) warm, the RUN_ONCE
passes run again with their shaders compiled, each timed alone between ctx.finish() calls (the
runtime's pass observer, as nauscat capture times passes), the median of three, and the process
CPU time of that frame minus a steady frame's. Amortised: (warm precomputation + 60 frames) / 60.

Error of the sky pass (linear radiance, relative RMSE over the bench's pixels: rays through the
atmosphere that miss the planet, 2 px from any edge):
- against the double-precision single-scattering reference (nauscat.studies.reference), with the
  ports' multiple scattering switched off (SCATTERING_ORDERS=1, MS_FACTOR=0);
- against a full multiple-scattering reference: until the physical reference has multiple
  scattering, the Monte Carlo path tracer below, on 48 pixels of each view (the 16 brightest and 32
  others), all orders, the ground a Lambertian reflector of albedo groundAlbedo, point sun, hard
  planet shadow. Its own noise is reported and removed in quadrature.

The baselines: earth-from-space/unity.xml `limb`, and for the sunrise `rising` the Unity per-vertex
shaders on unity-perpixel.xml's scene (the radius-10 geometry; a temporary copy of that project
naming the Unity library), both with 2 samples and 96 x 64 spheres (the bench's "original").
"""
from __future__ import annotations

import argparse
import hashlib
import json
import os
import platform
import statistics
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from nauscat.physics import mie, rayleigh  # noqa: E402
from nauscat.physics.reference import camera_rays, optical_depth  # noqa: E402

PROJECTS = ROOT / "projects"
VIEWS = {"limb": "earth-from-space", "rising": "sunrise"}
ORIGINAL = dict(SAMPLES=2, EARTH_SLICES=96, EARTH_STACKS=64, SKY_SLICES=96, SKY_STACKS=64)
SINGLE_ONLY = {"bruneton": dict(SCATTERING_ORDERS=1), "hillaire": dict(MS_FACTOR=0.0)}


# ----------------------------------------------------------------------------- Monte Carlo
def _sphere_roots(x, d, radius):
    b = np.einsum("ij,ij->i", x, d)
    disc = b * b - (np.einsum("ij,ij->i", x, x) - radius * radius)
    sq = np.sqrt(np.maximum(disc, 0.0))
    return np.where(disc >= 0, -b - sq, np.inf), np.where(disc >= 0, -b + sq, -np.inf)


def _turn(d, cos_t, phi):
    """Unit vectors at angle acos(cos_t) and azimuth phi about the unit vectors d."""
    sin_t = np.sqrt(np.maximum(0.0, 1.0 - cos_t * cos_t))
    helper = np.where(np.abs(d[:, :1]) < 0.9, np.array([[1.0, 0.0, 0.0]]), np.array([[0.0, 1.0, 0.0]]))
    t1 = np.cross(d, helper)
    t1 /= np.linalg.norm(t1, axis=1, keepdims=True)
    t2 = np.cross(d, t1)
    out = cos_t[:, None] * d + (sin_t * np.cos(phi))[:, None] * t1 + (sin_t * np.sin(phi))[:, None] * t2
    return out / np.linalg.norm(out, axis=1, keepdims=True)


def monte_carlo(atm, origin, dirs, to_sun, albedo, paths, seed=0, max_events=64):
    """Radiance (N, 3) arriving at `origin` along each of `dirs`, and its standard error: `paths`
    backward paths per ray and channel. Delta tracking (majorant: the extinction at the ground),
    next-event estimation towards the sun at every scattering event and ground hit (optical depth by
    nauscat.physics.reference.optical_depth, hard planet shadow), Rayleigh phase sampled exactly,
    Cornette-Shanks through Henyey-Greenstein and its ratio, Lambertian ground of `albedo` with
    cosine-weighted bounces, Russian roulette after three events."""
    rng = np.random.default_rng(seed)
    to_sun = np.asarray(to_sun, float) / np.linalg.norm(to_sun)
    rb, rt = atm.planet_radius, atm.top_radius
    mean, err = np.zeros((len(dirs), 3)), np.zeros((len(dirs), 3))
    g = atm.g

    def densities(p):
        h = np.linalg.norm(p, axis=1) - rb
        return (np.minimum(np.exp(-h / atm.rayleigh_scale_height), 1.0),
                np.minimum(np.exp(-h / atm.mie_scale_height), 1.0))

    for ch in range(3):
        b_r, b_ms, b_me = atm.beta_rayleigh[ch], atm.beta_mie_scattering[ch], atm.beta_mie_extinction[ch]
        sun = atm.sun_irradiance[ch]
        majorant = b_r + b_me
        ray = np.repeat(np.arange(len(dirs)), paths)
        x = np.tile(np.asarray(origin, float), (len(ray), 1))
        d = np.asarray(dirs, float)[ray].copy()
        w, acc, alive = np.ones(len(ray)), np.zeros(len(ray)), np.ones(len(ray), bool)
        for event in range(max_events):
            live = np.nonzero(alive)[0]
            if not len(live):
                break
            xa, da = x[live], d[live]
            near, far = _sphere_roots(xa, da, rt)
            outside = np.linalg.norm(xa, axis=1) > rt
            miss = outside & ~(np.isfinite(near) & (near > 0))
            xa = np.where((outside & ~miss)[:, None], xa + da * np.maximum(near, 0.0)[:, None], xa)
            near, far = _sphere_roots(xa, da, rt)
            t_end = np.where(miss, 0.0, np.maximum(far, 0.0))
            g_near, _ = _sphere_roots(xa, da, rb)
            ground = np.isfinite(g_near) & (g_near > 1e-9) & (g_near < t_end) & ~miss
            t_end = np.where(ground, g_near, t_end)
            t = np.zeros(len(live))
            state = np.where(miss, 2, 0)  # 0 flying, 1 scattered, 2 escaped, 3 on the ground
            while (state == 0).any():
                k = np.nonzero(state == 0)[0]
                t[k] -= np.log(rng.random(len(k))) / majorant
                past = t[k] >= t_end[k]
                state[k[past]] = np.where(ground[k[past]], 3, 2)
                k = k[~past]
                rho_r, rho_m = densities(xa[k] + da[k] * t[k, None])
                state[k[rng.random(len(k)) < (b_r * rho_r + b_me * rho_m) / majorant]] = 1
            pos = xa + da * np.minimum(t, t_end)[:, None]
            alive[live[state == 2]] = False
            hit = np.nonzero(state == 1)[0]
            if len(hit):
                p, i = pos[hit], live[hit]
                rho_r, rho_m = densities(p)
                s_r, s_m = b_r * rho_r, b_ms * rho_m
                wk = w[i] * (s_r + s_m) / (b_r * rho_r + b_me * rho_m)
                rp = np.linalg.norm(p, axis=1)
                mu_s = p @ to_sun / rp
                lit = ~((mu_s < 0) & (rp * rp * (1 - mu_s * mu_s) < rb * rb))
                tau = optical_depth(atm, rp, mu_s, samples=32)[:, ch]
                nu = da[hit] @ to_sun
                phase = (s_r * rayleigh.phase(nu) + s_m * mie.cornette_shanks_phase(nu, g)) / (s_r + s_m)
                acc[i] += wk * sun * np.where(lit, np.exp(-tau), 0.0) * phase
                pick_r = rng.random(len(hit)) < s_r / (s_r + s_m)
                u = rng.random(len(hit))
                q = 2.0 - 4.0 * u  # Rayleigh: the root of mu^3 + 3 mu = 4 (2 u - 1)
                a = np.cbrt(-q + np.sqrt(q * q + 1.0))
                s_hg = (1.0 - g * g) / (1.0 - g + 2.0 * g * u)
                cos_t = np.where(pick_r, a - 1.0 / a, (1.0 + g * g - s_hg * s_hg) / (2.0 * g))
                hg = (1.0 - g * g) / (4.0 * np.pi * (1.0 + g * g - 2.0 * g * cos_t) ** 1.5)
                ratio = np.where(pick_r, 1.0, mie.cornette_shanks_phase(cos_t, g) / hg)
                x[i], d[i], w[i] = p, _turn(da[hit], cos_t, 2 * np.pi * rng.random(len(hit))), wk * ratio
            down = np.nonzero(state == 3)[0]
            if len(down):
                i = live[down]
                n = pos[down] / np.linalg.norm(pos[down], axis=1, keepdims=True)
                mu_s = n @ to_sun
                tau = optical_depth(atm, np.full(len(down), rb * (1 + 1e-9)), np.maximum(mu_s, 0.0), samples=32)[:, ch]
                acc[i] += w[i] * sun * np.where(mu_s > 0, np.exp(-tau) * mu_s, 0.0) * albedo[ch] / np.pi
                x[i] = n * rb * (1 + 1e-9)
                d[i] = _turn(n, np.sqrt(rng.random(len(down))), 2 * np.pi * rng.random(len(down)))
                w[i] *= albedo[ch]
                if albedo[ch] == 0:
                    alive[i] = False
            if event >= 3:
                live = np.nonzero(alive)[0]
                keep = np.clip(w[live], 0.05, 1.0)
                survive = rng.random(len(live)) < keep
                alive[live[~survive]] = False
                w[live[survive]] /= keep[survive]
        per = acc.reshape(len(dirs), paths)
        mean[:, ch], err[:, ch] = per.mean(axis=1), per.std(axis=1) / np.sqrt(paths)
    return mean, err


def mc_pixels(mask, ref, count=48, bright=16, seed=1):
    """The flat indices the Monte Carlo reference is computed at: the `bright` brightest of the
    bench's pixels (where a relative RMSE is decided) and `count - bright` others at random."""
    pixels = np.nonzero(mask.reshape(-1))[0]
    flat = ref.reshape(-1, 3)
    top = pixels[np.argsort(flat[pixels].sum(axis=1))[-bright:]]
    rest = np.setdiff1d(pixels, top)
    rng = np.random.default_rng(seed)
    return np.sort(np.concatenate([top, rng.choice(rest, min(count - bright, len(rest)), replace=False)]))


def mc_reference(atm, camera, light, size, pixels, albedo, paths, cache: Path):
    key = json.dumps([repr(atm), camera.values["POSITION"], camera.values["VIEW"], camera.values["UP"],
                      camera.values["FOV"], light.values["DIRECTION"], list(size), pixels.tolist(), list(albedo),
                      paths, 3], default=str)
    path = cache / f"lut-mc-{hashlib.sha256(key.encode()).hexdigest()[:20]}.npz"
    if path.exists():
        z = np.load(path)
        return z["radiance"], z["stderr"], True
    rays = camera_rays(camera.values["POSITION"][:3], camera.values["VIEW"][:3], camera.values["UP"][:3],
                       camera.values["FOV"], size[0], size[1])[pixels]
    to_sun = -np.asarray(light.values["DIRECTION"][:3], float)
    parts = [monte_carlo(atm, np.asarray(camera.values["POSITION"][:3], float), rays[i:i + 8], to_sun,
                         np.asarray(albedo, float), paths, seed=i) for i in range(0, len(rays), 8)]
    radiance, stderr = np.concatenate([p[0] for p in parts]), np.concatenate([p[1] for p in parts])
    np.savez(path, radiance=radiance, stderr=stderr)
    return radiance, stderr, False


def against_mc(sky, pixels, radiance, stderr):
    port = sky[..., :3].reshape(-1, 3)[pixels].astype(np.float64)
    norm = np.sqrt(np.mean(radiance ** 2))
    rms, noise = np.sqrt(np.mean((port - radiance) ** 2)), np.sqrt(np.mean(stderr ** 2))
    return {"rel_rmse": rms / norm, "mc_noise": noise / norm,
            "rel_rmse_noise_removed": float(np.sqrt(max(rms ** 2 - noise ** 2, 0.0)) / norm),
            "bias_rgb": ((port - radiance).sum(axis=0) / radiance.sum(axis=0)).tolist(), "pixels": int(len(pixels))}


# ----------------------------------------------------------------------------- the runs
def sunrise_original() -> str:
    """unity-perpixel.xml's sunrise scene with the Unity per-vertex shaders (a temporary file next to
    it, so that its relative paths hold); removed by the caller."""
    folder = PROJECTS / "sunrise"
    text = (folder / "unity-perpixel.xml").read_text()
    text = text.replace('filename="unity-perpixel.mlib"', 'filename="unity.mlib"').replace('"UnityPerPixel"', '"Unity"')
    fd, path = tempfile.mkstemp(prefix=".lut-ports-original-", suffix=".xml", dir=folder)
    with os.fdopen(fd, "w") as fh:
        fh.write(text)
    return path


def timed_frames(ctx, runtimes, frames, warmup, repeats):
    """The first frame of each runtime, then `repeats` rounds of `frames` frames, the runtimes in turn
    frame by frame; per round the median of each. Returns (first frames, the rounds)."""
    for rt in runtimes.values():
        rt.prepare()
    cold = {}
    for name, rt in runtimes.items():  # the first frame: every RUN_ONCE pass, shaders compiled on first draw
        ctx.finish()
        t0 = time.perf_counter()
        rt.render(1)
        ctx.finish()
        cold[name] = time.perf_counter() - t0
    for rt in runtimes.values():
        rt.render(warmup)
    rounds, cpu = [], {name: [] for name in runtimes}
    for _ in range(repeats):
        times = {name: [] for name in runtimes}
        for _ in range(frames):
            for name, rt in runtimes.items():
                ctx.finish()
                t0, c0 = time.perf_counter(), time.process_time()
                rt.render(1)
                ctx.finish()
                times[name].append(time.perf_counter() - t0)
                cpu[name].append(time.process_time() - c0)
        rounds.append({n: statistics.median(t) for n, t in times.items()})
    return cold, rounds, {n: statistics.median(c) for n, c in cpu.items()}


def warm_precompute(rt, steady_cpu, repeats=3):
    """The RUN_ONCE passes run again on a runtime whose shaders are compiled, each timed alone (wall
    clock); also the process CPU time of that frame minus a steady frame's."""
    from nauscat.studies.bench import rerun_once

    once = {p.name for p in rt.plan.pipeline.passes if p.mode == "RUN_ONCE"}
    totals, cpu, per_pass = [], [], {}
    for _ in range(repeats):
        seconds = {}
        rerun_once(rt)  # RUN_ONCE passes follow their pipeline's own frame counter, not rt.frame
        c0 = time.process_time()
        rt.render(1, observer=lambda p, s: seconds.__setitem__(p.name, s))
        cpu.append(time.process_time() - c0 - steady_cpu)
        totals.append(sum(s for n, s in seconds.items() if n in once))
        for n, s in seconds.items():
            if n in once:
                per_pass.setdefault(n, []).append(s)
    return statistics.median(totals), statistics.median(cpu), {n: statistics.median(v) for n, v in per_pass.items()}


def sky_of(path, pipeline, size, defines, ctx):
    import nauscat

    rt = nauscat.Runtime(nauscat.load(path, defines=defines), size=size, pipeline=pipeline, ctx=ctx)
    try:
        rt.render(2)
        return rt.read("sky")
    finally:
        rt.release()


def run_view(view, size, frames, warmup, paths, ctx, cache, repeats=3):
    import nauscat
    from nauscat.studies import bench as B
    from nauscat.studies.reference import atmosphere_of, view_of

    scene = VIEWS[view]
    folder = PROJECTS / scene
    original = str(folder / "unity.xml") if scene == "earth-from-space" else sunrise_original()
    try:
        runtimes = {"original": nauscat.Runtime(nauscat.load(original, defines=ORIGINAL), size=size, pipeline=view, ctx=ctx)}
        for port in ("bruneton", "hillaire"):
            runtimes[port] = nauscat.Runtime(nauscat.load(str(folder / f"{port}.xml")), size=size, pipeline=view, ctx=ctx)
        cold, rounds, cpu = timed_frames(ctx, runtimes, frames, warmup, repeats)
        # per runtime the median over the rounds; each ratio the median of the rounds' ratios
        median = {n: statistics.median(r[n] for r in rounds) for n in runtimes}
        result = {"scene": scene, "view": view, "size": list(size), "frames": frames, "warmup": warmup,
                  "rounds": repeats,
                  "original": {"project": os.path.relpath(original, ROOT) if scene == "earth-from-space"
                               else "projects/sunrise/unity-perpixel.xml with projects/sunrise/unity.mlib",
                               "defines": ORIGINAL, "ms_per_frame": 1000 * median["original"],
                               "cpu_ms_per_frame": 1000 * cpu["original"],
                               "first_frame_ms": 1000 * cold["original"]}}
        reference = B.reference_for(B.Config(str(folder / "unity-perpixel.xml"), view, "per-pixel", 2, 96, tuple(size)))
        ref, mask = np.load(reference.path), np.load(reference.mask_path)
        upp = nauscat.load(str(folder / "unity-perpixel.xml"))
        atm = atmosphere_of(upp)
        camera, light = view_of(upp, view)
        pixels = mc_pixels(mask, ref)
        albedo = nauscat.load(str(folder / "bruneton.xml")).user_values["RENDERER"]["groundAlbedo"]
        t0 = time.perf_counter()
        mc, mc_err, cached = mc_reference(atm, camera, light, size, pixels, albedo, paths, cache)
        result["monte_carlo"] = {"paths_per_pixel_and_channel": paths, "pixels": int(len(pixels)), "albedo": list(albedo),
                                 "seconds": None if cached else time.perf_counter() - t0, "cached": cached}
        for port in ("bruneton", "hillaire"):
            rt = runtimes[port]
            frame = median[port]
            precompute, precompute_cpu, per_pass = warm_precompute(rt, cpu[port])
            sky = rt.read("sky")
            single = sky_of(str(folder / f"{port}.xml"), view, size, SINGLE_ONLY[port], ctx)
            e_single = B.error_metrics(single[..., :3].astype(np.float64), ref, mask, reference.exposure)
            base = median["original"]
            ratios = [r[port] / r["original"] for r in rounds]
            result[port] = {
                "ms_per_frame": 1000 * frame, "ratio_to_original": statistics.median(ratios),
                "ratio_to_original_per_round": ratios,
                "cpu_ms_per_frame": 1000 * cpu[port], "cpu_ratio_to_original": cpu[port] / cpu["original"],
                "first_frame_ms": 1000 * cold[port],
                "precompute_cold_ms": 1000 * (cold[port] - frame),
                "precompute_warm_ms": 1000 * precompute,
                "precompute_warm_cpu_ms": 1000 * precompute_cpu,
                "precompute_passes_ms": {n: 1000 * s for n, s in per_pass.items()},
                "amortised_60_ratio": (precompute + 60 * frame) / 60 / base,
                "single_scattering_vs_reference": {k: e_single[k] for k in ("rel_rmse", "max_rel", "bias_rgb", "max_8bit_step")},
                "full_vs_monte_carlo": against_mc(sky, pixels, mc, mc_err),
                "nonfinite": int((~np.isfinite(sky)).sum()),
            }
        result["renderer"] = ctx.info["GL_RENDERER"]
        return result
    finally:
        for rt in locals().get("runtimes", {}).values():
            rt.release()
        if scene != "earth-from-space":
            os.unlink(original)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--size", default="128x128")
    ap.add_argument("--frames", type=int, default=30)
    ap.add_argument("--warmup", type=int, default=5)
    ap.add_argument("--rounds", type=int, default=3, help="rounds of --frames frames (the ratios: their median)")
    ap.add_argument("--paths", type=int, default=200000, help="Monte Carlo paths per pixel and channel")
    ap.add_argument("--views", default="limb,rising")
    ap.add_argument("-o", "--output", default=str(ROOT / "bench" / "results" / "lut_ports.json"))
    args = ap.parse_args(argv)
    if args.frames < 20:
        ap.error("--frames: at least 20 (the medians are of 20 frames or more)")
    size = tuple(int(v) for v in args.size.lower().split("x"))
    from nauscat.render.gl.context import create_standalone
    from nauscat.studies.bench import cache_dir

    ctx = create_standalone()
    results = {"machine": {"cpu_count": os.cpu_count(), "python": platform.python_version(),
                           "renderer": ctx.info["GL_RENDERER"], "gl_version": ctx.info["GL_VERSION"],
                           "lp_num_threads": os.environ.get("LP_NUM_THREADS"),
                           "date": time.strftime("%Y-%m-%dT%H:%M:%S%z")},
               "method": __doc__, "views": {}}
    for view in args.views.split(","):
        print(f"[lut_ports] {view} ...", file=sys.stderr, flush=True)
        results["views"][view] = run_view(view, size, args.frames, args.warmup, args.paths, ctx, cache_dir(), args.rounds)
        r = results["views"][view]
        for port in ("bruneton", "hillaire"):
            p = r[port]
            print(f"  {port:9s} {p['ms_per_frame']:.2f} ms/frame, {p['ratio_to_original']:.2f}x the original "
                  f"(rounds: {', '.join(f'{x:.2f}' for x in p['ratio_to_original_per_round'])}) "
                  f"({r['original']['ms_per_frame']:.2f} ms); precompute {p['precompute_warm_ms']:.0f} ms warm, "
                  f"{p['precompute_cold_ms']:.0f} ms cold; amortised over 60 frames {p['amortised_60_ratio']:.2f}x; "
                  f"single scattering {100 * p['single_scattering_vs_reference']['rel_rmse']:.2f} %, "
                  f"full vs Monte Carlo {100 * p['full_vs_monte_carlo']['rel_rmse_noise_removed']:.2f} %",
                  file=sys.stderr)
    ctx.release()
    os.makedirs(os.path.dirname(args.output), exist_ok=True)
    with open(args.output, "w") as fh:
        json.dump(results, fh, indent=2)
    print(args.output)


if __name__ == "__main__":
    main()
