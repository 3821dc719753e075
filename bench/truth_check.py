"""The physical truth, checked and measured (writes bench/results/truth/).

1. Monte Carlo: the independent path tracer (physics/montecarlo.py) at high path counts against
   radiance(orders=None) for Atmosphere.earth() and Atmosphere.oneil(): the zenith with the sun at
   30°, the horizon with the sun at 5° (towards the sun, across, away), the zenith in twilight (sun
   3° and 6° below the horizon). Criterion: within the Monte Carlo's 3σ plus 1 %.
2. The seed views (earth-from-space globe/close/limb, sunrise below/rising/high; unity.xml's cameras,
   suns and atmosphere): the full reference at SIZE² (fresh, not cached) with its wall time next to
   the single-scattering image's in the same run; the error bars (relative, per channel, on sky and
   ground pixels; pixels darker than 1e-3 of the daylight zenith get an absolute bound); what
   multiple scattering, ozone (Earth's 300 DU scaled to the planet) and the ground bounce (the
   projects' earth.png as albedo) add; how far the Unity port's sky pass is from the truth.

    python3 bench/truth_check.py [--quick] [--paths N] [--size N] [--no-render]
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

from nauscat.physics import Atmosphere, montecarlo, multiple, truth  # noqa: E402

OUT = ROOT / "bench" / "results" / "truth"
VIEWS = [("earth-from-space", "globe"), ("earth-from-space", "close"), ("earth-from-space", "limb"),
         ("sunrise", "below"), ("sunrise", "rising"), ("sunrise", "high")]
EARTH_TEXTURE = ROOT / "projects" / "common" / "earth.png"


def zenith(deg, azimuth=0.0):
    t, p = math.radians(deg), math.radians(azimuth)
    return np.array([math.sin(t) * math.cos(p), math.sin(t) * math.sin(p), math.cos(t)])


def monte_carlo(paths: int) -> list[dict]:
    cases = [("zenith, sun 30°", zenith(0), zenith(30)),
             ("horizon towards the sun, sun 5°", zenith(90), zenith(85)),
             ("horizon across, sun 5°", zenith(90, 90), zenith(85)),
             ("horizon away, sun 5°", zenith(90, 180), zenith(85)),
             ("zenith, sun −3°", zenith(0), zenith(93)),
             ("zenith, sun −6°", zenith(0), zenith(96))]
    rows = []
    for atm in (Atmosphere.earth(), Atmosphere.oneil()):
        origin = np.array([0.0, 0.0, atm.planet_radius + 1e-6 * atm.thickness])
        t0 = time.perf_counter()
        pre = truth.precompute(atm, None)
        t_pre = time.perf_counter() - t0
        for name, view, sun in cases:
            ref = truth.radiance(atm, origin, view[None], sun, precomputed=pre)
            t0 = time.perf_counter()
            mean, err = montecarlo.radiance(atm, origin, view, sun, paths=paths, seed=2024)
            t_mc = time.perf_counter() - t0
            dev = ref.radiance[0] - mean
            ok = np.abs(dev) <= 3 * err + 0.01 * mean
            rows.append(dict(atmosphere=atm.name, case=name, reference=ref.radiance[0].tolist(),
                             reference_uncertainty=ref.uncertainty[0].tolist(), multiple=ref.multiple[0].tolist(),
                             mc=mean.tolist(), mc_stderr=err.tolist(), relative_deviation=(dev / mean).tolist(),
                             sigmas=(dev / err).tolist(), within=bool(ok.all()), mc_seconds=t_mc,
                             fields_seconds=t_pre, paths=paths))
            print(f"{atm.name:6s} {name:34s} dev {np.round(dev / mean * 100, 2)} % "
                  f"({np.round(dev / err, 1)} σ, σ {np.round(err / mean * 100, 2)} %) {'ok' if ok.all() else 'OUT'}",
                  flush=True)
    return rows


def _daylight_zenith(atm):
    """The zenith with the sun overhead (single scattering: the scale of the dark-pixel threshold)."""
    from nauscat.physics import reference
    return reference.single_scattering(atm, [0, 0, atm.planet_radius + 1e-6 * atm.thickness], [[0, 0, 1.0]],
                                       [0, 0, 1.0])[0]


def _stats(img, day):
    out = {}
    for k, name in ((2, "sky"), (1, "ground")):
        sel = img.kind == k
        if not sel.any():
            continue
        rad, unc = img.radiance[sel], img.uncertainty[sel]
        dark = rad < 1e-3 * day
        bright = ~dark
        rel = np.where(bright, unc / np.maximum(rad, 1e-300), 0.0)
        out[name] = dict(pixels=int(sel.sum()), dark_pixels=int(dark.any(axis=1).sum()),
                         rel_p50=np.percentile(rel, 50, axis=0).tolist(), rel_p95=np.percentile(rel, 95, axis=0).tolist(),
                         rel_max=rel.max(axis=0).tolist(),
                         dark_abs_max_over_day=(np.where(dark, unc, 0).max(axis=0) / day).tolist(),
                         meets_half_percent=bool((rel <= 5e-3).all() and (np.where(dark, unc, 0) <= 5e-6 * day).all()))
    return out


def _mean_increase(a, b, sel):
    """How much the mean radiance over the selected pixels grows with an effect: mean(b)/mean(a) − 1
    per channel, % (b with the effect, a without; a ratio of means, so that the dark pixels of the
    night side do not weigh like the bright ones)."""
    if not sel.any() or np.any(a[sel].mean(axis=0) <= 0):
        return None
    return (100 * (b[sel].mean(axis=0) / a[sel].mean(axis=0) - 1.0)).round(2).tolist()


def views(size: int, render: bool, quick: bool) -> list[dict]:
    import nauscat
    from nauscat.studies.reference import atmosphere_of, load_texture, reference_image

    tex = load_texture(EARTH_TEXTURE)
    rows = []
    for scene, pipeline in VIEWS[:2] if quick else VIEWS:
        project = nauscat.load(str(ROOT / "projects" / scene / "unity.xml"))
        base = atmosphere_of(project)  # O'Neil's: no ozone, black ground
        with_ozone = base.replace(**base.earth_ozone_scaled())
        full = with_ozone.replace(ground_texture=tex)
        t0 = time.perf_counter()
        single_only = reference_image(project, pipeline, (size, size))  # the baseline, one process
        t_single = time.perf_counter() - t0
        t0 = time.perf_counter()
        truth_img = reference_image(project, pipeline, (size, size), orders=None, atmosphere=base, use_cache=False)
        t_truth = time.perf_counter() - t0
        # the effects, one at a time (fields cached between the views of a scene)
        one = reference_image(project, pipeline, (size, size), orders=1, atmosphere=base)
        oz = reference_image(project, pipeline, (size, size), orders=None, atmosphere=with_ozone)
        gr = reference_image(project, pipeline, (size, size), orders=None, atmosphere=full)
        day = _daylight_zenith(base)
        sky, ground = truth_img.kind == 2, truth_img.kind == 1
        row = dict(scene=scene, pipeline=pipeline, size=size, seconds_full=t_truth, seconds_single=t_single,
                   timings=truth_img.timings, orders=truth_img.orders,
                   error_bars=_stats(truth_img, day),
                   error_bars_with_ozone_and_ground=_stats(gr, day),
                   multiple_adds_sky=_mean_increase(one.radiance, truth_img.radiance, sky),
                   multiple_adds_ground=_mean_increase(one.radiance, truth_img.radiance, ground),
                   ozone_changes_sky=_mean_increase(truth_img.radiance, oz.radiance, sky),
                   ozone_changes_ground=_mean_increase(truth_img.radiance, oz.radiance, ground),
                   ground_adds_sky=_mean_increase(oz.radiance, gr.radiance, sky),
                   ground_adds_ground=_mean_increase(oz.radiance, gr.radiance, ground))
        assert np.allclose(one.radiance[sky], single_only[sky], rtol=1e-6)
        if render:
            row.update(_port_distance(project, pipeline, size, truth_img, gr, sky))
        rows.append(row)
        _pictures(scene, pipeline, truth_img, gr)
        print(f"{scene}/{pipeline}: {t_truth:.1f} s (single scattering alone {t_single:.1f} s), "
              f"orders {truth_img.orders}, sky unc max {row['error_bars'].get('sky', {}).get('rel_max')}", flush=True)
    return rows


def _port_distance(project, pipeline, size, truth_img, full_img, sky):
    """Relative distance of the Unity port's sky pass (tone map undone) from the truth, on sky pixels
    the port can represent (not saturated, 2 px from the limb)."""
    from nauscat.render.execution.runtime import Runtime
    from nauscat.captures import erode
    from nauscat.studies.bench import linear_sky
    from nauscat.studies.reference import exposure_of

    rt = Runtime(project, size=(size, size), pipeline=pipeline)
    try:
        rt.render()
        raw = rt.read("sky")
    finally:
        rt.release()
    renderer = "llvmpipe"
    exposure = exposure_of(project)
    lin = linear_sky("per-vertex", raw, exposure)
    keep = erode(sky, 2) & (raw[..., :3].max(axis=2) < 0.995)
    out = {}
    for name, img in (("truth", truth_img), ("truth_with_ozone_and_ground", full_img)):
        ref = img.radiance[keep]
        diff = lin[keep] - ref
        rel = np.abs(diff) / np.maximum(ref, 1e-300)
        out[f"port_vs_{name}"] = dict(
            # Σ|port − truth| / Σ truth: the relative L1 distance, weighted by the light (the night
            # side's faint limb does not dominate it), and the signed bias Σ(port − truth)/Σ truth
            l1_rel=(100 * np.abs(diff).sum(axis=0) / ref.sum(axis=0)).round(2).tolist(),
            bias=(100 * diff.sum(axis=0) / ref.sum(axis=0)).round(2).tolist(),
            median_rel=(100 * np.median(rel, axis=0)).round(2).tolist(), pixels=int(keep.sum()))
    out["renderer"] = renderer
    return out


def _pictures(scene, pipeline, img, full):
    from PIL import Image

    OUT.mkdir(parents=True, exist_ok=True)
    for name, im in (("truth", img), ("truth-ozone-ground", full)):
        x = im.radiance / max(np.percentile(im.radiance, 99.5), 1e-300)
        rgb = (255 * np.clip(1 - np.exp(-2 * x), 0, 1) ** (1 / 2.2)).astype(np.uint8)
        Image.fromarray(rgb).save(OUT / f"{scene}-{pipeline}-{name}.png")
    rel = np.where(img.kind[..., None] > 0, img.uncertainty / np.maximum(img.radiance, 1e-300), 0).max(axis=2)
    grey = (255 * np.clip(rel / 5e-3, 0, 1)).astype(np.uint8)  # white = 0.5 %
    Image.fromarray(grey).save(OUT / f"{scene}-{pipeline}-uncertainty.png")


def summary(mc, vs) -> str:
    lines = ["# The physical truth: checks and measurements", "",
             "Written by `bench/truth_check.py` (numbers in mc.json, views.json).", "",
             "## Monte Carlo against radiance(orders=None)", "",
             "| atmosphere | case | reference | MC ± σ | deviation | within 3σ + 1 % |", "|---|---|---|---|---|---|"]
    for r in mc:
        ref = ", ".join(f"{v:.4g}" for v in r["reference"])
        mcs = ", ".join(f"{v:.4g} ± {e / v * 100:.2f} %" for v, e in zip(r["mc"], r["mc_stderr"]))
        dev = ", ".join(f"{d * 100:+.2f} %" for d in r["relative_deviation"])
        lines.append(f"| {r['atmosphere']} | {r['case']} | {ref} | {mcs} | {dev} | {'yes' if r['within'] else 'no'} |")
    lines += ["", f"{mc[0]['paths'] if mc else 0} paths per channel.", "", "## Seed views", ""]
    lines += ["| view | full reference (s) | single scattering (s) | orders | sky: max rel. unc. (R, G, B) | "
              "ground: max rel. unc. | ≤ 0.5 % |", "|---|---|---|---|---|---|---|"]
    for r in vs:
        eb = r["error_bars"]
        fmt = lambda d: ", ".join(f"{v * 100:.2f} %" for v in d["rel_max"]) if d else "—"
        ok = all(v.get("meets_half_percent", True) for v in eb.values())
        lines.append(f"| {r['scene']}/{r['pipeline']} | {r['seconds_full']:.1f} | {r['seconds_single']:.1f} | "
                     f"{r['orders']} | {fmt(eb.get('sky'))} | {fmt(eb.get('ground'))} | {'yes' if ok else 'no'} |")
    lines += ["", "What each effect adds (mean radiance over the sky or ground pixels with the effect over "
              "the mean without, − 1, %, R, G, B; the Unity port: Σ|port − truth|/Σ truth over the sky pixels it "
              "represents, %, and the signed bias):", "",
              "| view | multiple scattering: sky | ground px | ozone: sky | ground px | ground bounce: sky | ground px |"
              + (" Unity port vs truth (sky) | vs truth + ozone + ground |" if vs and "port_vs_truth" in vs[0] else ""),
              "|---|---|---|---|---|---|---|" + ("---|---|" if vs and "port_vs_truth" in vs[0] else "")]
    for r in vs:
        f = lambda v: "— (order 1 is 0)" if v is None else ", ".join(f"{x:+.1f}" for x in v)
        line = (f"| {r['scene']}/{r['pipeline']} | {f(r['multiple_adds_sky'])} | {f(r['multiple_adds_ground'])} | "
                f"{f(r['ozone_changes_sky'])} | {f(r['ozone_changes_ground'])} | {f(r['ground_adds_sky'])} | "
                f"{f(r['ground_adds_ground'])} |")
        if "port_vs_truth" in r:
            line += (f" {', '.join(f'{x:.1f}' for x in r['port_vs_truth']['l1_rel'])} "
                     f"(bias {', '.join(f'{x:+.1f}' for x in r['port_vs_truth']['bias'])}) | "
                     f"{', '.join(f'{x:.1f}' for x in r['port_vs_truth_with_ozone_and_ground']['l1_rel'])} "
                     f"(bias {', '.join(f'{x:+.1f}' for x in r['port_vs_truth_with_ozone_and_ground']['bias'])}) |")
        lines.append(line)
    return "\n".join(lines) + "\n"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--paths", type=int, default=300_000, help="Monte Carlo paths per channel")
    ap.add_argument("--size", type=int, default=256)
    ap.add_argument("--quick", action="store_true", help="two views, 20 000 paths")
    ap.add_argument("--no-render", action="store_true", help="skip rendering the Unity port")
    ap.add_argument("--skip-mc", action="store_true")
    args = ap.parse_args(argv)
    OUT.mkdir(parents=True, exist_ok=True)
    mc = [] if args.skip_mc else monte_carlo(20_000 if args.quick else args.paths)
    if mc:
        (OUT / "mc.json").write_text(json.dumps(mc, indent=1))
    vs = views(args.size, not args.no_render, args.quick)
    (OUT / "views.json").write_text(json.dumps(vs, indent=1))
    if not mc and (OUT / "mc.json").exists():
        mc = json.loads((OUT / "mc.json").read_text())
    (OUT / "summary.md").write_text(summary(mc, vs))
    print((OUT / "summary.md").read_text())
    return 0


if __name__ == "__main__":
    sys.exit(main())
