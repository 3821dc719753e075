"""The reference's error bars are calibrated: random rays against nauscat's own Monte Carlo.

bench/truth_calibration.py draws the rays from a fixed seed (both atmospheres, observers from the
ground to space, the sun from +90° to −8°, sky, ground, twilight ground, aureole and limb rays) and
traces each with physics/montecarlo.py; the rays and the Monte Carlo's answers are committed in
bench/results/truth/calibration.json, so this test re-traces none of them (200 rays at 3000–16000 paths
per channel take about an hour on two cores). It recomputes the reference for every ray and
scores the channels the Monte Carlo resolves (σ_MC > 0 and below 20 % of its mean) in combined σ
(σ² = σ_MC² + (uncertainty/2)², the reference's bar read as 2σ). Issue 24 asks for at least 95 %
within 2σ, none beyond 5σ and a median relative difference of at most 0.3 %. That is asserted as
a strict xfail, because it does not hold yet. What does hold is asserted as a guard. Two further checks keep the stored answers honest: the rays are the seed's, and the
Monte Carlo re-traced for the two cheapest rays gives the stored numbers exactly (same seed, same
paths)."""
from __future__ import annotations

import importlib.util
import json
from pathlib import Path

import numpy as np
import pytest

from nauscat.physics import montecarlo

REPO = Path(__file__).resolve().parents[1]
DATA = REPO / "bench" / "results" / "truth" / "calibration.json"


@pytest.fixture(scope="module")
def bench():
    spec = importlib.util.spec_from_file_location("truth_calibration", REPO / "bench" / "truth_calibration.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="module")
def stored():
    data = json.loads(DATA.read_text())
    return data["seed"], [r for r in data["rays"] if "mc" in r]


def test_the_stored_rays_are_the_seeds_and_cover_every_class(bench, stored):
    seed, rays = stored
    assert len(rays) >= 200
    fresh = bench.draw(len(rays), seed)
    for got, want in zip(rays, fresh):
        for k in ("origin", "direction", "sun"):
            assert np.allclose(got[k], want[k], rtol=0, atol=1e-9)
    atms = bench.atmospheres()
    classes = [bench.ray_class(atms[r["atmosphere"]], r) for r in rays]
    for name in ("sky", "ground", "twilight ground", "aureole", "limb"):
        assert classes.count(name) >= 20, name
    assert {r["atmosphere"] for r in rays} == {"earth", "oneil"}


def test_the_stored_monte_carlo_is_nauscats_own(bench, stored):
    seed, rays = stored
    atms = bench.atmospheres()
    order = sorted(range(len(rays)), key=lambda i: rays[i]["mc_seconds"])
    for i in [j for j in order if max(rays[j]["mc"]) > 0][:2]:
        r = rays[i]
        index = next(k for k, f in enumerate(bench.draw(len(rays), seed)) if np.allclose(f["direction"], r["direction"]))
        mean, err = montecarlo.radiance(atms[r["atmosphere"]], r["origin"], r["direction"], r["sun"],
                                        paths=r["paths"], seed=seed + index)
        assert np.allclose(mean, r["mc"], rtol=1e-12, atol=0) and np.allclose(err, r["mc_stderr"], rtol=1e-12, atol=0)


@pytest.fixture(scope="module")
def scored(bench, stored):
    _, rays = stored
    rays = [dict(r) for r in rays]
    bench.reference_pass(rays)  # the fields come from the cache (keyed by the atmosphere and the code)
    return bench.scores(rays)


@pytest.mark.slow
def test_the_error_bars_hold_where_the_monte_carlo_resolves_the_light(scored):
    # what holds today (bench/results/truth/calibration.md), a guard against regressions: none of
    # the channels the Monte Carlo resolves is beyond 5 combined σ, at least 90 % are within 2σ, and
    # the median difference is at most 0.5 % (the Monte Carlo's own median σ there is ~0.5 %)
    z, rel, bright, resolved = scored
    assert resolved.mean() >= 0.9
    assert not np.any(z[resolved] > 5), np.sort(z[resolved])[-5:]
    assert (z[resolved] <= 2).mean() >= 0.90, (z[resolved] <= 2).mean()
    assert np.median(rel[resolved & bright]) <= 0.005


@pytest.mark.slow
@pytest.mark.xfail(strict=True, reason="issue 24's targets are not met yet: ~92 % of the resolved channels within "
                   "2σ (the grid-difference bar misses part of the multiple scattering's error on ground and "
                   "daylight rays) and a median |difference| of ~0.4 %, of which the Monte Carlo's noise at "
                   "3000–16000 paths is most")
def test_the_error_bars_are_calibrated_as_issue_24_asks(scored):
    z, rel, bright, resolved = scored
    assert (z[resolved] <= 2).mean() >= 0.95
    assert not np.any(z[resolved] > 5)
    assert np.median(rel[resolved & bright]) <= 0.003
