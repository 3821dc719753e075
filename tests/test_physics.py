"""nauscat.physics: Rayleigh/Mie theory, atmosphere presets, O'Neil's scale() and the brute-force
single-scattering reference. Values and tolerances come from the seed report and from
/work/shared/reference/oneil-scattering.md (§2–§5); each tolerance says why it is what it is."""
from __future__ import annotations

import ast
import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest

from nauscat.physics import Atmosphere, mie, oneil, rayleigh, reference

PHYSICS_DIR = Path(__file__).resolve().parents[1] / "nauscat" / "physics"
LAMBDA_RGB = np.array([680e-9, 550e-9, 440e-9])


def sphere_integral(phase, n=4001):
    """(∫p dΩ, ∫μ p dΩ) = 2π∫(1, μ)·p dμ over [−1, 1], trapezoid on grids in log(1 − μ) and log(1 + μ):
    peaked phases (|g| → 1) vary within 1e-4 of μ = ±1, where these grids are dense."""
    u = np.geomspace(1e-12, 1.0, n)  # distance from the pole, dμ = u·d(ln u)
    total = np.zeros(2)
    for pole in (1.0, -1.0):
        mu = pole * (1.0 - u)
        f = phase(mu) * u
        total += [np.trapezoid(f, np.log(u)), np.trapezoid(f * mu, np.log(u))]
    return tuple(2 * np.pi * total)


def zenith(deg, azimuth=0.0):
    t, p = math.radians(deg), math.radians(azimuth)
    return np.array([math.sin(t) * math.cos(p), math.sin(t) * math.sin(p), math.cos(t)])


# --- package hygiene -----------------------------------------------------------------------------
def test_physics_imports_only_numpy_and_itself():
    # the checks must run where there is no GL: top-level imports are numpy, stdlib or .physics
    allowed = {"numpy", "math", "dataclasses", "__future__"}
    for path in PHYSICS_DIR.glob("*.py"):
        for node in ast.parse(path.read_text()).body:
            if isinstance(node, ast.Import):
                assert {a.name.split(".")[0] for a in node.names} <= allowed, path
            elif isinstance(node, ast.ImportFrom):
                assert node.level == 1 or node.module.split(".")[0] in allowed, (path, node.module)


# --- Rayleigh -----------------------------------------------------------------------------------
def test_rayleigh_coefficient_matches_bruneton_hillaire():
    beta = rayleigh.scattering_coefficient(LAMBDA_RGB)
    # the brief allows 0.5 %; the formula with these constants gives 5.8045/13.563/33.113e-6 (0.04 %)
    np.testing.assert_allclose(beta, [5.802e-6, 13.558e-6, 33.100e-6], rtol=5e-3)


def test_n2_cross_section_at_532nm():
    # N₂: n − 1 = 2.8385e-4 at 532 nm for N = 2.5469e25 m⁻³ (15 °C); King factor F = 1.0351 (Bates),
    # i.e. ρ_n = 0.0206. Seed: 5.1e-31 m² (a rounded literature value); the reference computes 5.31e-31.
    rho = rayleigh.depolarization_from_king(1.0351)
    assert rayleigh.king_factor(rho) == pytest.approx(1.0351, rel=1e-12)
    sigma = rayleigh.molecular_cross_section(532e-9, 1 + 2.8385e-4, 2.5469e25, rho)
    assert sigma == pytest.approx(5.1e-31, rel=0.05)
    assert sigma == pytest.approx(5.31e-31, rel=5e-3)  # the reference's own evaluation, 3 digits
    # σ = β/N is a per-molecule property: doubling N with n − 1 ∝ N leaves it unchanged (to O(n−1))
    n2 = 1 + 2 * 2.8385e-4
    assert rayleigh.molecular_cross_section(532e-9, n2, 2 * 2.5469e25, rho) == pytest.approx(sigma, rel=2e-3)


def test_rayleigh_phase_integrates_to_one():
    x, w = np.polynomial.legendre.leggauss(8)  # p is a quadratic in μ: 8 nodes are exact
    assert 2 * np.pi * np.sum(w * rayleigh.phase(x)) == pytest.approx(1.0, rel=1e-14)
    assert rayleigh.phase(np.array([0.0, 1.0])) == pytest.approx([3 / (16 * np.pi), 6 / (16 * np.pi)])


def test_particle_cross_section_hand_value():
    # d = 100 nm, λ = 500 nm, n = 1.5: (2π⁵/3)·1e-42/6.25e-26·(1.25/4.25)² = 2.82371e-16 m²
    assert rayleigh.particle_cross_section(100e-9, 500e-9, 1.5) == pytest.approx(2.82371e-16, rel=1e-5)


def test_particle_cross_section_equals_gas_coefficient_per_particle():
    # A dilute gas of N small spheres (diameter d, index m) has, by Clausius–Mossotti,
    # (n²−1)/(n²+2) = N·(π/6)d³·(m²−1)/(m²+2). Its β/N with ρ = 0 must be the seed's σ: the two
    # formulas are the same physics (agreement to O(n−1) because β uses n²+2 ≈ 3).
    d, m, lam = 0.35e-9, 1.6, 532e-9
    for number_density in (2.5e25, 5.0e25):
        lorenz = number_density * np.pi / 6 * d**3 * (m * m - 1) / (m * m + 2)
        n_gas = math.sqrt((1 + 2 * lorenz) / (1 - lorenz))
        assert 1e-5 < n_gas - 1 < 1e-3
        sigma_gas = rayleigh.molecular_cross_section(lam, n_gas, number_density, 0.0)
        assert sigma_gas == pytest.approx(rayleigh.particle_cross_section(d, lam, m), rel=3 * (n_gas - 1))


def test_rayleigh_functions_broadcast():
    beta = rayleigh.scattering_coefficient(np.linspace(380e-9, 780e-9, 5)[:, None], n=np.array([1.0003, 1.00029]))
    assert beta.shape == (5, 2)
    assert np.all(np.diff(beta[:, 0]) < 0)  # λ⁻⁴: blue scatters more


# --- Mie ----------------------------------------------------------------------------------------
def test_size_parameter_and_regimes():
    assert mie.size_parameter(1e-6, 0.5e-6) == pytest.approx(4 * np.pi)
    assert (mie.RAYLEIGH_LIMIT, mie.GEOMETRIC_LIMIT) == (0.1, 50.0)
    assert mie.regime(0.0999) == "rayleigh" and isinstance(mie.regime(0.0999), str)
    assert mie.regime(0.1) == "mie" and mie.regime(49.99) == "mie" and mie.regime(50.0) == "geometric"
    got = mie.regime(np.array([[1e-3, 0.1], [10.0, 300.0]]))
    assert got.shape == (2, 2) and got.tolist() == [["rayleigh", "mie"], ["mie", "geometric"]]
    # an N₂ molecule (r ≈ 0.18 nm) in green light is deep in the Rayleigh regime, a 10 µm droplet is not
    assert mie.regime(mie.size_parameter(0.18e-9, 532e-9)) == "rayleigh"
    assert mie.regime(mie.size_parameter(10e-6, 532e-9)) == "geometric"


def test_ada_small_p_series_is_continuous_and_exact():
    p = np.array([1e-6, 1e-3, 0.0999999, 0.1000001, 0.5])
    q = mie.ada_efficiency(p / 0.1, 1.05)  # x = p/(2·0.05)
    assert q[0] == pytest.approx(p[0] ** 2 / 2, rel=1e-9)  # leading term p²/2 (closed form loses it)
    assert q[2] == pytest.approx(q[3], rel=1e-5)  # series and closed form meet at |p| = 0.1
    ref = 2 - 4 / p[4] * np.sin(p[4]) + 4 / p[4] ** 2 * (1 - np.cos(p[4]))
    assert q[4] == pytest.approx(ref, rel=1e-14)
    # first maximum 3.17 at p ≈ 4.09 (reference §5.2)
    x = np.linspace(30, 50, 2001)
    qa = mie.ada_efficiency(x, 1.05)
    assert qa.max() == pytest.approx(3.17, abs=0.01) and 2 * x[qa.argmax()] * 0.05 == pytest.approx(4.09, abs=0.02)


def test_exact_mie_documented_example_and_large_x():
    assert mie.exact_efficiency(1.0, 1.5 - 1.0j) == pytest.approx(2.336, abs=5e-4)  # miepython's docs
    # extinction paradox: Q → 2 (edge diffraction makes Mie approach from above, ~x^(−2/3))
    assert mie.exact_efficiency(2000.0, 1.33) == pytest.approx(2.0, abs=0.02)
    assert mie.ada_efficiency(2000.0, 1.33) == pytest.approx(2.0, abs=0.005)
    q = mie.exact_efficiency(np.array([0.5, 5.0, 50.0]), 1.33)
    assert q.shape == (3,) and np.all(q > 0)


@pytest.mark.parametrize("m", [1.05, 1.33, 1.5])
def test_ada_fails_for_small_particles(m):
    # ADA ∝ x² while the true small-particle limit ∝ x⁴: 7.5–8.5× too large at x = 0.5 (§5.2)
    ratio = mie.ada_efficiency(0.5, m) / mie.exact_efficiency(0.5, m)
    assert ratio > 5


def test_ada_good_for_large_soft_particles():
    # |m − 1| small and x large: ADA's domain; §5.2 table: −4.3 % at x = 50, m = 1.05
    ratio = mie.ada_efficiency(50.0, 1.05) / mie.exact_efficiency(50.0, 1.05)
    assert abs(ratio - 1) < 0.05


@pytest.mark.parametrize("g", [-0.5, 0.0, 0.5, 0.8, 0.99])
def test_phase_functions_are_normalised(g):
    # log-spaced trapezoid: 1e-4 relative is well above its error (~1e-6) even for g = 0.99
    total, mean_cos = sphere_integral(lambda mu: mie.henyey_greenstein_phase(mu, g))
    assert total == pytest.approx(1.0, rel=1e-4)
    assert mean_cos == pytest.approx(g, abs=1e-4)  # HG's defining property
    total, _ = sphere_integral(lambda mu: mie.cornette_shanks_phase(mu, g))
    assert total == pytest.approx(1.0, rel=1e-4)


def test_cornette_shanks_is_oneils_mie_phase():
    # O'Neil: 4π-normalised, cosine from the sample to the camera, g < 0 forward (§2.4)
    mu = np.linspace(-1, 1, 11)
    np.testing.assert_allclose(4 * np.pi * mie.cornette_shanks_phase(mu, 0.99), oneil.mie_phase(-mu, -0.99), rtol=1e-12)
    assert oneil.mie_phase(-1.0, -0.99) == pytest.approx(2.0e4, rel=0.01)  # §2.4 quotes 2.0e4 at fCos = −1
    np.testing.assert_allclose(4 * np.pi * rayleigh.phase(mu), oneil.rayleigh_phase(mu), rtol=1e-14)


# --- O'Neil's scale() ---------------------------------------------------------------------------
def test_ground_optical_depth_matches_reference_table():
    cos = np.array([1.0, 0.6, 0.2, 0.05, 0.0, -0.1, -0.2])
    exact = oneil.ground_optical_depth(cos)
    # §3.2a "exact" column, 4 significant digits
    np.testing.assert_allclose(exact, [0.2454, 0.4050, 1.101, 2.542, 3.954, 15.83, 198.2], rtol=6e-4)
    # vertical: H·(1 − e^(−T/H)) / T = 0.25·(1 − e⁻⁴), analytic
    assert exact[0] == pytest.approx(0.25 * (1 - math.exp(-4)), rel=1e-12)
    # converged: 4× the nodes changes nothing visible, even through the planet at cos = −0.3
    c = np.array([0.0, -0.3])
    np.testing.assert_allclose(oneil.ground_optical_depth(c), oneil.ground_optical_depth(c, samples=2048), rtol=1e-9)


def test_ground_optical_depth_is_the_preset_optical_depth():
    atm = Atmosphere.oneil(km=0.0)
    cos = np.linspace(-0.3, 1, 27)
    tau = reference.optical_depth(atm, atm.planet_radius, cos)[:, 2]
    np.testing.assert_allclose(tau / atm.beta_rayleigh[2] / atm.thickness, oneil.ground_optical_depth(cos), rtol=1e-12)


def test_scale_fits_within_its_range():
    cos = np.linspace(0, 1, 401)
    ratio = oneil.scale(cos) / oneil.ground_optical_depth(cos)
    # the ±2.5 % quoted for the fit (§3.2a); measured: −2.45 % at cos 0, +2.31 % near cos 0.087
    assert np.all(np.abs(ratio - 1) < 0.025)
    assert oneil.scale(1.0) == pytest.approx(0.2493, abs=1e-4) and oneil.scale(0.0) == pytest.approx(3.857, abs=1e-3)


def test_scale_fails_below_the_horizon():
    # shown, not hidden: the fit is extrapolated for cos < 0 (§3.2a: ratios 0.686, 0.228, 0.025)
    ratio = lambda c: float(oneil.scale(c) / oneil.ground_optical_depth(c))
    assert ratio(-0.1) < 0.8 and ratio(-0.1) == pytest.approx(0.686, abs=0.002)
    assert ratio(-0.2) < 0.3 and ratio(-0.2) == pytest.approx(0.228, abs=0.002)
    assert ratio(-0.3) == pytest.approx(0.025, abs=0.001)
    assert oneil.scale(-1.0) == pytest.approx(2.0e19, rel=0.05)


# --- Atmosphere ---------------------------------------------------------------------------------
def test_earth_preset():
    a = Atmosphere.earth()
    assert (a.planet_radius, a.top_radius) == (6_360_000.0, 6_420_000.0)
    assert (a.rayleigh_scale_height, a.mie_scale_height, a.g) == (8000.0, 1200.0, 0.8)
    np.testing.assert_allclose(a.beta_rayleigh, [5.802e-6, 13.558e-6, 33.100e-6], rtol=2e-4)
    np.testing.assert_allclose(a.beta_mie_extinction, 4.44e-6)
    np.testing.assert_allclose(a.beta_mie_scattering, 3.996e-6)
    np.testing.assert_allclose(a.sun_irradiance, [1.474, 1.8504, 1.91198])
    np.testing.assert_allclose(a.wavelengths, LAMBDA_RGB)
    assert a.length_unit == "m" and a.name == "earth"
    # the preset agrees with the formula-based Rayleigh coefficient to its 4 digits
    np.testing.assert_allclose(a.beta_rayleigh, rayleigh.scattering_coefficient(a.wavelengths), rtol=1e-3)


def test_atmosphere_is_frozen_and_comparable():
    a = Atmosphere.earth()
    with pytest.raises(dataclasses.FrozenInstanceError):
        a.g = 0.7
    with pytest.raises(ValueError):
        a.beta_rayleigh[0] = 1.0  # the arrays are read-only too
    assert a == Atmosphere.earth() and a != a.replace(g=0.7)
    assert a.replace(beta_mie_scattering=0.0).beta_mie_scattering.shape == (3,)


def test_oneil_preset_derivation():
    a = Atmosphere.oneil()
    inv_l4 = np.array([5.6020, 9.4733, 19.6438])  # v3InvWavelength (§2.2)
    np.testing.assert_allclose(1 / (a.wavelengths * 1e6) ** 4, inv_l4, rtol=1e-4)
    assert a.beta_rayleigh[2] == pytest.approx(4 * np.pi * 0.0025 * 19.6438 / 0.25, rel=1e-5)
    np.testing.assert_allclose(a.beta_mie_scattering, 4 * np.pi * 0.0010 / 0.25)
    np.testing.assert_array_equal(a.beta_mie_scattering, a.beta_mie_extinction)
    assert a.rayleigh_scale_height == a.mie_scale_height == pytest.approx(0.0625)
    assert (a.planet_radius, a.top_radius, a.g) == (10.0, 10.25, 0.99)
    np.testing.assert_allclose(a.sun_irradiance, 20.0)
    # vertical Rayleigh optical depth: 4πKr/λ⁴·0.2454 = 0.043/0.073/0.151 (§3.2f, 2–3 digits → 1 %)
    tau_r = reference.optical_depth(a.replace(beta_mie_extinction=0.0, beta_mie_scattering=0.0), a.planet_radius, 1.0)
    np.testing.assert_allclose(tau_r, 4 * np.pi * 0.0025 * inv_l4 * 0.2454, rtol=1e-3)
    np.testing.assert_allclose(tau_r, [0.043, 0.073, 0.151], rtol=0.01)
    # and the Mie vertical optical depth 0.0031 (§3.2f)
    assert float(a.beta_mie_extinction[0] * a.thickness * 0.2454) == pytest.approx(0.0031, rel=0.01)


def test_density_and_extinction():
    a = Atmosphere.earth()
    r = a.planet_radius + np.array([0.0, 8000.0, 1200.0])
    np.testing.assert_allclose(a.density_rayleigh(r)[:2], [1.0, math.exp(-1)])
    assert a.density_mie(r)[2] == pytest.approx(math.exp(-1))
    ext = a.extinction(r)
    assert ext.shape == (3, 3)
    np.testing.assert_allclose(ext[0], a.beta_rayleigh + a.beta_mie_extinction)


# --- reference: single scattering -----------------------------------------------------------------
def _ground_rays():
    # zenith, 80°, 89°, 90.5° (just below the horizon) and 95° zenith angles, towards, across and away
    return np.array([zenith(z, az) for z in (0.0, 80.0, 89.0, 90.5, 95.0) for az in (0.0, 90.0, 180.0)])


def _space_rays(a, distance=3.0):
    # camera at distance·R on −y: limb rays (tangent heights −1 %…101 % of the thickness) + disc rays
    R, T = a.planet_radius, a.thickness
    origin = np.array([0.0, -distance * R, 0.0])
    rays = []
    for frac in np.linspace(-0.01, 1.01, 12):
        s = (R + frac * T) / (distance * R)
        rays += [[0.0, math.sqrt(1 - s * s), s], [s, math.sqrt(1 - s * s), 0.0], [-s, math.sqrt(1 - s * s), 0.0]]
    for s in (0.0, 0.1, 0.25):  # through the disc, down to the ground
        rays.append([0.0, math.sqrt(1 - s * s), s])
    return origin, np.array(rays)


@pytest.mark.parametrize("preset", ["earth", "oneil"])
def test_single_scattering_converges(preset):
    a = getattr(Atmosphere, preset)()
    T = a.thickness
    cases = []
    for height in (1e-4 * T, 1000.0 / 60000.0 * T):  # O'Neil's §3.2d camera, and a 1 km-equivalent one
        cases += [(np.array([0.0, 0.0, a.planet_radius + height]), _ground_rays(), zenith(sz))
                  for sz in (0.0, 60.0, 89.0, 93.0)]
    origin, rays = _space_rays(a)
    cases += [(origin, rays, sun) for sun in (zenith(0.0), zenith(90.0), zenith(95.0, -90.0), zenith(120.0, -45.0))]
    worst = 0.0
    for origin, rays, sun in cases:
        base = reference.single_scattering(a, origin, rays, sun)
        fine = reference.single_scattering(a, origin, rays, sun, samples=256, sun_samples=128)
        assert base.shape == (len(rays), 3) and base.dtype == np.float64
        assert np.all(np.isfinite(base)) and np.all(base >= 0)
        keep = fine > 1e-3 * fine.max()
        if keep.any():
            worst = max(worst, float(np.max(np.abs(base[keep] / fine[keep] - 1))))
    # the brief's criterion is 0.1 %; measured worst ~1e-7 (the quadrature is spectrally accurate)
    assert worst < 1e-3


@pytest.mark.parametrize("preset", ["earth", "oneil"])
@pytest.mark.parametrize("one_species", [True, False])
def test_zenith_with_sun_overhead_is_closed_form(preset, one_species):
    # Camera on the ground looking up, sun at the zenith: a point at height z has τ_view = τ(0→z) and
    # τ_sun = τ(z→top), so τ_view + τ_sun = τ(0→top) for every point and every species, and
    #   L = E·exp(−τ_total)·Σ_species β_sca·p(μ=1)·H(1 − exp(−(top − R)/H))   exactly.
    a = getattr(Atmosphere, preset)()
    if one_species:
        a = a.replace(beta_mie_scattering=0.0, beta_mie_extinction=0.0)
    T = a.thickness
    col_r = a.rayleigh_scale_height * (1 - math.exp(-T / a.rayleigh_scale_height))
    col_m = a.mie_scale_height * (1 - math.exp(-T / a.mie_scale_height))
    # ozone only absorbs; its tent lies inside the atmosphere, so its vertical column is half its width
    tau_total = a.beta_rayleigh * col_r + a.beta_mie_extinction * col_m + a.ozone_absorption * a.ozone_width / 2
    p_r = 3 / (16 * np.pi) * 2
    p_m = 3 / (8 * np.pi) * (1 - a.g**2) / (2 + a.g**2) * 2 / (1 - a.g) ** 3
    expected = a.sun_irradiance * np.exp(-tau_total) * (a.beta_rayleigh * p_r * col_r + a.beta_mie_scattering * p_m * col_m)
    got = reference.single_scattering(a, [0.0, 0.0, a.planet_radius], [[0.0, 0.0, 1.0]], [0.0, 0.0, 1.0])[0]
    np.testing.assert_allclose(got, expected, rtol=1e-3)  # the brief's 0.1 %; measured ~1e-13


def _trapezoid_single_scattering(a, origin, direction, sun, n_view=4001, n_sun=1001):
    """Independent brute force for one ray: uniform trapezoid along the view and along every sun ray,
    cumulative trapezoid for τ_view, geometry solved from scratch. O(h²) (O(h) at a shadow edge)."""
    o, d, s = (np.asarray(v, float) for v in (origin, direction, sun))
    b, c = o @ d, o @ o - a.top_radius**2
    t_far = -b + math.sqrt(b * b - c)
    t_near = max(0.0, -b - math.sqrt(b * b - c))
    cg = o @ o - a.planet_radius**2
    if b < 0 and b * b - cg > 0:
        t_far = min(t_far, -b - math.sqrt(b * b - cg))
    t = np.linspace(t_near, t_far, n_view)
    p = o + t[:, None] * d
    r = np.linalg.norm(p, axis=1)

    def ozone(radius):  # the tent, written out again
        h = radius - a.planet_radius
        return np.clip(1 - np.abs(h - a.ozone_center) / (a.ozone_width / 2), 0, 1) if a.ozone_width else 0 * h

    def ext(radius):
        return (np.exp(-(radius - a.planet_radius) / a.rayleigh_scale_height)[..., None] * a.beta_rayleigh
                + np.exp(-(radius - a.planet_radius) / a.mie_scale_height)[..., None] * a.beta_mie_extinction
                + ozone(radius)[..., None] * a.ozone_absorption)

    e = ext(r)
    tau_view = np.concatenate([np.zeros((1, 3)), np.cumsum(0.5 * (e[1:] + e[:-1]) * np.diff(t)[:, None], axis=0)])
    ps = p @ s
    lit = ~((ps < 0) & (r * r - ps * ps < a.planet_radius**2))
    length = -ps + np.sqrt(ps * ps - r * r + a.top_radius**2)
    u = np.linspace(0, 1, n_sun)[None, :] * length[:, None]
    hs = np.sqrt(r[:, None] ** 2 + 2 * ps[:, None] * u + u * u) - a.planet_radius
    tau_sun = (np.trapezoid(np.exp(-hs / a.rayleigh_scale_height), u, axis=1)[:, None] * a.beta_rayleigh
               + np.trapezoid(np.exp(-hs / a.mie_scale_height), u, axis=1)[:, None] * a.beta_mie_extinction
               + np.trapezoid(ozone(hs + a.planet_radius), u, axis=1)[:, None] * a.ozone_absorption)
    mu = d @ s
    pr = 3 / (16 * np.pi) * (1 + mu * mu)
    pm = 3 / (8 * np.pi) * (1 - a.g**2) / (2 + a.g**2) * (1 + mu * mu) / (1 + a.g**2 - 2 * a.g * mu) ** 1.5
    f = ((np.exp(-(r - a.planet_radius) / a.rayleigh_scale_height)[:, None] * a.beta_rayleigh * pr
          + np.exp(-(r - a.planet_radius) / a.mie_scale_height)[:, None] * a.beta_mie_scattering * pm)
         * np.exp(-tau_view - tau_sun) * lit[:, None])
    return a.sun_irradiance * np.trapezoid(f, t, axis=0)


@pytest.mark.parametrize("preset,origin_fn,direction,sun,rtol", [
    # slanted view from the ground towards a low sun: smooth integrand, trapezoid error ~1e-6
    ("earth", lambda a: [0, 0, a.planet_radius + 10.0], zenith(60.0), zenith(70.0, 20.0), 2e-4),
    ("oneil", lambda a: [0, 0, a.planet_radius + 1e-4], zenith(89.0, 180.0), zenith(80.0), 2e-4),
    # from space, a limb ray (tangent 10 % of the thickness up) that enters and leaves the planet's
    # shadow: the trapezoid is only O(h) at the shadow edges (measured 5e-5 and 6e-4 with 4001 nodes)
    ("oneil", lambda a: [0, -25.0, 0], [0.0, math.sqrt(1 - 0.401**2), 0.401], zenith(95.0), 5e-4),
    ("oneil", lambda a: [0, -25.0, 0], [0.0, math.sqrt(1 - 0.401**2), 0.401], zenith(100.0), 2e-3),
])
def test_single_scattering_matches_independent_trapezoid(preset, origin_fn, direction, sun, rtol):
    a = getattr(Atmosphere, preset)()
    origin = np.array(origin_fn(a), float)
    direction = np.asarray(direction, float) / np.linalg.norm(direction)
    got = reference.single_scattering(a, origin, direction[None], sun)[0]
    expected = _trapezoid_single_scattering(a, origin, direction, sun)
    assert np.all(expected > 0)
    if rtol > 2e-4:  # the shadow cases really cross the shadow edge inside the atmosphere
        t0, t1 = reference.segment(a, origin, direction[None])
        lo, hi = reference._shadow_interval(a, origin, direction[None], sun)
        assert t0[0] < lo[0] < t1[0] and t0[0] < hi[0] < t1[0]
    np.testing.assert_allclose(got, expected, rtol=rtol)


def test_rays_missing_the_atmosphere_and_the_planet_shadow():
    a = Atmosphere.oneil()
    origin = np.array([0.0, -25.0, 0.0])
    away = reference.single_scattering(a, origin, [[0, -1, 0], [1, 0, 0], [0, 0.8, 0.6]], [1.0, 0.0, 0.0])
    np.testing.assert_array_equal(away, 0.0)  # pointing away, sideways, past the atmosphere
    np.testing.assert_array_equal(reference.transmittance(a, origin, [[0, -1, 0]]), 1.0)
    # limb rays 10 % of the thickness above the ground, sun along +x: the −x limb lies in the shadow
    s = (a.planet_radius + 0.1 * a.thickness) / 25.0
    day, night = reference.single_scattering(a, origin, [[s, math.sqrt(1 - s * s), 0], [-s, math.sqrt(1 - s * s), 0]],
                                             [1.0, 0.0, 0.0])
    assert np.all(day > 0.05) and np.all(night < 1e-3 * day)
    # a camera below the ground sees nothing
    np.testing.assert_array_equal(reference.single_scattering(a, [0, 0, 9.9], [[0, 0, 1]], [0, 0, 1]), 0.0)


@pytest.mark.parametrize("preset", ["earth", "oneil"])
def test_vertical_transmittance_is_analytic(preset):
    a = getattr(Atmosphere, preset)()
    T = a.thickness
    tau = (a.beta_rayleigh * a.rayleigh_scale_height * (1 - math.exp(-T / a.rayleigh_scale_height))
           + a.beta_mie_extinction * a.mie_scale_height * (1 - math.exp(-T / a.mie_scale_height))
           + a.ozone_absorption * a.ozone_width / 2)  # Earth's ozone tent lies wholly inside: half its width
    up = reference.transmittance(a, [0, 0, a.planet_radius], [[0, 0, 1]])[0]
    np.testing.assert_allclose(up, np.exp(-tau), rtol=1e-6)
    # from space, straight down to the ground: the same column (c1 of GroundFromSpace at nadir)
    down = reference.transmittance(a, [0, 0, 3 * a.planet_radius], [[0, 0, -1]])[0]
    np.testing.assert_allclose(down, np.exp(-tau), rtol=1e-6)
    np.testing.assert_allclose(reference.optical_depth(a, a.planet_radius, 1.0), tau, rtol=1e-9)
    if preset == "oneil":
        assert up[2] == pytest.approx(0.857, abs=1e-3)  # §3.2e "T ref" blue for the demo constants


def test_camera_rays_follow_gluperspective():
    pos, view, up = [0, 0, 25.0], [0, 0, -1.0], [0, 1, 0]
    fov, w, h = 40.0, 9, 5
    rays = reference.camera_rays(pos, view, up, fov, w, h)
    assert rays.shape == (w * h, 3)
    np.testing.assert_allclose(np.linalg.norm(rays, axis=1), 1.0)
    grid = rays.reshape(h, w, 3)
    np.testing.assert_allclose(grid[h // 2, w // 2], [0, 0, -1], atol=1e-15)  # centre pixel = VIEW
    # corner pixel centre: tan offsets (1 − 1/W)·tan(fov/2)·aspect and (1 − 1/H)·tan(fov/2)
    ty = math.tan(math.radians(fov / 2))
    tx, tyc = ty * w / h * (1 - 1 / w), ty * (1 - 1 / h)
    expected_angle = math.atan(math.hypot(tx, tyc))
    assert math.acos(-grid[0, 0, 2]) == pytest.approx(expected_angle, rel=1e-12)
    assert grid[0, 0, 0] < 0 and grid[0, 0, 1] > 0  # top-left: left (−x = −right) and up
    # row 0 is the top of the image: it looks more along UP than the last row
    assert grid[0, :, 1].min() > grid[-1, :, 1].max()
    # the vertical field of view: the top and bottom edge midpoints are fov apart (even W,H, edges)
    e = reference.camera_rays(pos, view, up, fov, 2, 2000).reshape(2000, 2, 3)
    top, bottom = e[0].mean(0), e[-1].mean(0)
    angle = math.degrees(math.acos(top @ bottom / np.linalg.norm(top) / np.linalg.norm(bottom)))
    assert angle == pytest.approx(fov * (1 - 1 / 2000), rel=1e-3)
