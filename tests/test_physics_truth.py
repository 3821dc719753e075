"""The physical truth: multiple scattering, ozone and the ground, with error bars.

Every check compares with something computed independently: the existing single-scattering
reference, a plane-parallel solver written here, closed forms, the Monte Carlo path tracer, energy
conservation. Small grids keep the file fast; each tolerance says where it comes from."""
from __future__ import annotations

import math

import numpy as np
import pytest

from nauscat.geometry import primitives
from nauscat.physics import Atmosphere, mie, montecarlo, multiple, ozone, rayleigh, reference, truth

# a small grid for the tests (about a fifth of the default's work); its error bars are wider
TEST = multiple.Resolution(radii=9, sun=16, zenith=5, azimuth=3, intervals=4, nodes=3, l_max=4, gather_l=9,
                           gather_zenith=6, gather_azimuth=7, view_intervals=3, view_nodes=3)


def zenith(deg, azimuth=0.0):
    t, p = math.radians(deg), math.radians(azimuth)
    return np.array([math.sin(t) * math.cos(p), math.sin(t) * math.sin(p), math.cos(t)])


def on_ground(a):
    return np.array([0.0, 0.0, a.planet_radius + 1e-6 * a.thickness])  # 6 cm above Earth's ground


_FIELDS = {}


def fields(a, orders=None):
    """The precomputed fields of an atmosphere (solved once per atmosphere and orders: the field
    holds every sun angle, so one serves all the views of a test module)."""
    key = (repr(a), orders)
    if key not in _FIELDS:
        _FIELDS[key] = truth.precompute(a, orders, TEST, tolerance=1e-3)
    return _FIELDS[key]


# --- the atmosphere -----------------------------------------------------------------------------
@pytest.mark.parametrize("change, words", [
    (dict(top_radius=6_360_000.0), "top_radius"),
    (dict(rayleigh_scale_height=0.0), "scale heights"),
    (dict(mie_scale_height=-1.0), "scale heights"),
    (dict(beta_rayleigh=[-1e-6, 1e-6, 1e-6]), "beta_rayleigh must not be negative"),
    (dict(ozone_absorption=-1e-7), "ozone_absorption must not be negative"),
    (dict(beta_mie_extinction=1e-6), "must be at least beta_mie_scattering"),
    (dict(g=float("nan")), "finite"),
    (dict(planet_radius=float("inf")), "finite"),
    (dict(g=1.0), "(-1, 1)"),
    (dict(ground_albedo=1.5), "[0, 1]"),
    (dict(ozone_width=0.0), "positive ozone_width"),
    (dict(ground_texture=np.zeros((4, 8, 3))), "not both"),
    (dict(ground_albedo=0.0, ground_texture=np.zeros((4, 8))), "(H, W, 3)"),
    (dict(ground_albedo=0.0, ground_texture=np.full((4, 8, 3), 2.0)), "[0, 1]"),
])
def test_impossible_atmospheres_are_refused_with_the_reason(change, words):
    with pytest.raises(ValueError, match=None) as info:
        Atmosphere.earth().replace(**change)
    assert words in str(info.value)


def test_earth_preset_has_bruneton_ozone_and_ground():
    a = Atmosphere.earth()
    np.testing.assert_allclose(a.ozone_absorption, [6.5e-7, 1.881e-6, 8.5e-8])
    assert (a.ozone_center, a.ozone_width) == (25_000.0, 30_000.0)
    np.testing.assert_array_equal(a.ground_albedo, 0.1)
    # the tent is 0 at 10 and 40 km, 1 at 25 km; vertically its column is exactly 15 km
    h = np.array([9e3, 10e3, 17.5e3, 25e3, 40e3])
    np.testing.assert_allclose(a.density_ozone(a.planet_radius + h), [0, 0, 0.5, 1, 0], atol=1e-15)
    assert ozone.column(a, a.planet_radius, 1.0, a.thickness) == pytest.approx(15_000.0, rel=1e-12)
    # O'Neil's stays O'Neil's: no ozone, black ground
    o = Atmosphere.oneil()
    assert not o.has_ozone and np.all(o.ground_albedo == 0) and o.ground_texture is None


def test_ozone_column_in_closed_form_matches_a_fine_trapezoid():
    a = Atmosphere.earth()
    r_b = a.planet_radius
    # slanted up, through the layer's peak from above, grazing it, and a tangent point inside it
    for r0, mu, s in [(r_b + 1e3, 0.1, 8e5), (r_b + 30e3, -0.3, 1e5), (r_b + 5e3, -0.02, 2e6), (r_b + 50e3, -0.5, 3e5)]:
        t = np.linspace(0.0, s, 400_001)
        numeric = np.trapezoid(a.density_ozone(np.sqrt(r0 * r0 + 2 * r0 * mu * t + t * t)), t)
        # trapezoid error with 400k steps and three kinks: ~1e-9 relative
        assert ozone.column(a, r0, mu, s) == pytest.approx(numeric, rel=1e-8)


def test_texture_is_laid_on_the_planet_as_the_sphere_primitive_lays_texcoord0():
    h, w = 16, 32
    # a texture whose texel centres hold their own (u, t): bilinear filtering reproduces (u, t) exactly
    u = (np.arange(w) + 0.5) / w
    t = 1.0 - (np.arange(h) + 0.5) / h  # row 0 is the north pole, t = 1
    tex = np.zeros((h, w, 3))
    tex[..., 0] = u[None, :]
    tex[..., 1] = t[:, None]
    a = Atmosphere.oneil(ground_texture=tex)
    mesh = primitives.sphere(slices=13, stacks=9)
    pos = mesh.attributes["position"][:, :3].astype(float)
    uv = mesh.attributes["texCoord0"].astype(float)
    got = a.albedo_at(pos * a.planet_radius)
    # away from the seam and the poles, where GL wraps and clamps between texels
    inner = (uv[:, 0] > 0.5 / w) & (uv[:, 0] < 1 - 0.5 / w) & (uv[:, 1] > 0.5 / h) & (uv[:, 1] < 1 - 0.5 / h)
    assert inner.sum() > 40
    np.testing.assert_allclose(got[inner, :2], uv[inner], atol=2e-7)  # the mesh is float32


def test_mean_albedo_weights_the_rows_by_area():
    h = 64
    tex = np.zeros((h, 8, 3))
    tex[: h // 4] = 1.0  # the top quarter of the rows: t from 0.75 to 1, the cap above y = cos(π/4)
    a = Atmosphere.oneil(ground_texture=tex)
    np.testing.assert_allclose(a.mean_albedo, (1 - math.cos(math.pi / 4)) / 2, rtol=1e-12)
    assert Atmosphere.oneil(ground_albedo=0.3).mean_albedo == pytest.approx([0.3] * 3)


# --- order 1 is the existing reference ---------------------------------------------------------------
@pytest.mark.parametrize("preset", ["earth", "oneil"])
def test_order_one_is_the_single_scattering_reference(preset):
    a = getattr(Atmosphere, preset)()
    rays = np.array([zenith(z, az) for z in (0, 60, 89.5, 95) for az in (0, 120)])
    sun = zenith(70, 30)
    # from the ground, and from space: through the disc (ground), across the limb (sky), past it (space)
    space = np.array([0.0, -3 * a.planet_radius, 0.0])
    limb = (a.planet_radius + 0.3 * a.thickness) / (3 * a.planet_radius)
    space_rays = np.array([[0.0, 1.0, 0.1], [0.0, math.sqrt(1 - limb**2), limb], [0.0, 1.0, 0.5]])
    for origin, d in ((on_ground(a), rays), (space, space_rays)):
        d = d / np.linalg.norm(d, axis=1, keepdims=True)
        out = truth.radiance(a, origin, d, sun, orders=1)
        single = reference.single_scattering(a, origin, d, sun)
        sky = out.kind == truth.SKY
        assert sky.any()
        if origin is space:
            np.testing.assert_array_equal(out.kind, [truth.GROUND, truth.SKY, truth.SPACE])
            assert np.all(out.radiance[2] == 0)
        # the same integrator: identical to rounding (the brief's criterion is 1e-6 relative)
        np.testing.assert_allclose(out.radiance[sky], single[sky], rtol=1e-6, atol=0)
        assert np.all(out.multiple == 0) and out.orders == 1
        ground = out.kind == truth.GROUND
        if ground.any():  # plus the sunlit ground seen through the air, in closed form
            p = origin + reference.segment(a, origin, d)[1][:, None] * d
            mu_s = p[ground] @ sun / a.planet_radius
            t_sun = np.exp(-reference.optical_depth(a, a.planet_radius, mu_s))
            direct = (reference.transmittance(a, origin, d[ground]) * a.albedo_at(p[ground]) / math.pi
                      * a.sun_irradiance * t_sun * np.maximum(mu_s, 0)[:, None])
            np.testing.assert_allclose(out.radiance[ground], single[ground] + direct, rtol=1e-12)


# --- convergence of the orders --------------------------------------------------------------------
def test_orders_fall_geometrically_and_the_converged_result_is_stable():
    a = Atmosphere.earth()
    rays = np.array([zenith(0), zenith(75, 180), zenith(89, 90)])
    pre = fields(a)
    out = truth.radiance(a, on_ground(a), rays, zenith(50), precomputed=pre, by_order=True)
    parts = out.by_order  # (rays, orders, 3)
    np.testing.assert_allclose(parts.sum(axis=1), out.radiance, rtol=1e-9)
    ratio = parts[:, 2:, :] / parts[:, 1:-1, :]  # order n+1 over order n, from order 2
    # each order is a fraction of the one before (scattering albedo × the share that stays in the air),
    # and that fraction settles (a geometric series): below 0.6 everywhere, varying little at the end
    assert np.all(ratio > 0) and np.all(ratio < 0.6)
    assert np.all(np.abs(np.diff(ratio[:, -4:], axis=1)) < 0.05)
    # converged means: one more order changes the result by less than the stated uncertainty
    more = truth.radiance(a, on_ground(a), rays, zenith(50), orders=out.orders + 1, resolution=TEST)
    assert np.all(np.abs(more.radiance - out.radiance) < out.uncertainty)
    assert out.converged


# --- energy ---------------------------------------------------------------------------------------
def _energy_balance(a, res):
    """(power leaving the top of the atmosphere) / (power entering), for a converged field: the
    diffuse flux −∫L·μ dΩ at the top of every sun angle, from the field's l = 1 moment, integrated
    over the sphere, plus the direct beam that crosses the limb without meeting the planet."""
    f = multiple.solve(a, res, tolerance=1e-5, gather=False)
    top = sum(f.moments)[-1, :, 1, :]  # (sun angles, 3): Y_10 = √(3/4π) μ
    flux_out = -math.sqrt(4 * math.pi / 3) * top
    mu = np.cos(f.theta_nodes)[::-1]
    diffuse = 2 * math.pi * a.top_radius**2 * np.trapezoid(flux_out[::-1], mu, axis=0)
    med = multiple.Medium(a, res.l_max)
    x, w = np.polynomial.legendre.leggauss(24)
    edges = a.planet_radius + a.thickness * np.concatenate([[0.0], np.geomspace(1e-6, 1.0, 30)])
    beam = np.zeros(3)
    for lo, hi in zip(edges[:-1], edges[1:]):  # impact parameters between the ground and the top
        b = 0.5 * (hi - lo) * x + 0.5 * (hi + lo)
        chord = med.sun_transmittance(b, np.zeros_like(b), samples=128) ** 2
        beam += (0.5 * (hi - lo) * w[:, None] * a.sun_irradiance * chord * 2 * math.pi * b[:, None]).sum(axis=0)
    return (diffuse + beam) / (a.sun_irradiance * math.pi * a.top_radius**2)


def test_energy_is_conserved_with_a_white_ground_and_no_absorption():
    a = Atmosphere.earth()
    a = a.replace(ozone_absorption=0.0, beta_mie_extinction=a.beta_mie_scattering, ground_albedo=1.0)
    fine = _energy_balance(a, TEST)
    coarse = _energy_balance(a, TEST.coarse())
    # nothing is absorbed, so what enters leaves; the grid's quadratures are not exactly conservative,
    # and their error is what the coarse twin estimates: the balance must be within that estimate (and
    # within 0.5 %; measured 1.0010/1.0001/0.9981 here, 1.0003/1.0000/0.9993 with the default grid)
    assert np.all(np.abs(fine - 1) <= np.abs(fine - coarse) + 1e-4)
    assert np.all(np.abs(fine - 1) < 5e-3)


# --- the plane-parallel limit ----------------------------------------------------------------------
def plane_parallel_zenith(a, mu_s, albedo, n_z=300, n_mu=24, n_phi=96):
    """Zenith radiance at the ground of a flat atmosphere of the same profiles (independent solver):
    orders of scattering on an altitude grid (crowded at the ground) and double Gauss directions,
    azimuthally averaged phase functions (the zenith sees only the m = 0 Fourier term, and in a flat
    atmosphere the Fourier terms do not mix), each order transported with a source linear in optical
    depth per layer (exact exponential integrals), a Lambertian ground. Converged to 1e-4 (n_z 600,
    n_mu 32 change it by 9e-5)."""
    z = a.thickness * (np.exp(5 * np.linspace(0, 1, n_z)) - 1) / (np.exp(5) - 1)
    r = a.planet_radius + z
    s_r = a.density_rayleigh(r)[:, None] * a.beta_rayleigh
    s_m = a.density_mie(r)[:, None] * a.beta_mie_scattering
    ext = a.extinction(r)
    t = np.concatenate([np.zeros((1, 3)), np.cumsum(0.5 * (ext[1:] + ext[:-1]) * np.diff(z)[:, None], axis=0)])
    x, w = np.polynomial.legendre.leggauss(n_mu)
    up = 0.5 * (x + 1)
    mus = np.concatenate([up, -up, [1.0]])
    wts = np.concatenate([0.5 * w, 0.5 * w, [0.0]]) * 2 * math.pi
    phi = (np.arange(n_phi) + 0.5) * 2 * math.pi / n_phi

    def averaged(phase, m1, m2):
        s1, s2 = np.sqrt(np.maximum(1 - m1**2, 0)), np.sqrt(np.maximum(1 - m2**2, 0))
        return phase(m1[:, None, None] * m2[None, :, None] + s1[:, None, None] * s2[None, :, None] * np.cos(phi)).mean(2)

    p_m = lambda c: mie.cornette_shanks_phase(c, a.g)
    pr, pm = averaged(rayleigh.phase, mus, mus), averaged(p_m, mus, mus)
    prs, pms = averaged(rayleigh.phase, mus, np.array([mu_s]))[:, 0], averaged(p_m, mus, np.array([mu_s]))[:, 0]
    t_sun = np.exp(-(t[-1] - t) / mu_s)
    source = a.sun_irradiance * t_sun[:, None, :] * (s_r[:, None, :] * prs[None, :, None] + s_m[:, None, :] * pms[None, :, None])
    e_ground = a.sun_irradiance * mu_s * t_sun[0]
    total = np.zeros(3)
    for _ in range(80):
        s = source / ext[:, None, :]
        rad = np.zeros_like(source)
        for k, m in enumerate(mus):
            mm = abs(m)
            steps = range(n_z - 2, -1, -1) if m > 0 else range(1, n_z)
            if m < 0:
                rad[0, k] = albedo / math.pi * e_ground
            for i in steps:
                j = i + 1 if m > 0 else i - 1  # the layer's other end, where the light comes from
                d = np.abs(t[j] - t[i])
                e = np.exp(-d / mm)
                b = (s[j, k] - s[i, k]) / np.where(d > 0, d, 1)
                rad[i, k] = rad[j, k] * e + s[i, k] * (1 - e) + b * (mm * (1 - e) - d * e)
        total += rad[0, -1]
        e_ground = (rad[0][mus > 0] * (mus[mus > 0] * wts[mus > 0])[:, None]).sum(0)
        source = (s_r[:, None, :] * np.einsum("kj,ijc->ikc", pr * wts, rad)
                  + s_m[:, None, :] * np.einsum("kj,ijc->ikc", pm * wts, rad))
        if np.all(np.abs(rad[0, -1]) < 1e-7 * total):
            break
    return total


def test_a_huge_planet_is_a_flat_atmosphere():
    a = Atmosphere.earth()
    flat = a.replace(planet_radius=1000 * a.planet_radius, top_radius=1000 * a.planet_radius + a.thickness,
                     ground_albedo=0.3)
    mu_s = math.cos(math.radians(40))
    expected = plane_parallel_zenith(flat, mu_s, 0.3)
    out = truth.radiance(flat, on_ground(flat), [[0.0, 0.0, 1.0]], zenith(40), resolution=TEST, tolerance=1e-3)
    got = out.radiance[0]
    assert out.multiple[0].min() > 0.1 * got.min()  # a real test of the orders: they are 10-40 % of it
    # within the reference's own error bar plus the flat solver's 1e-4 (measured: −0.4/−0.6/−0.9 % with
    # this grid, −0.15/−0.2/−0.3 % with the default one)
    assert np.all(np.abs(got - expected) <= out.uncertainty[0] + 2e-4 * expected)


# --- twilight, ozone, the ground -------------------------------------------------------------------
def test_twilight_sky_is_multiply_scattered_light():
    a = Atmosphere.earth()
    pre = fields(a)
    rays = np.array([zenith(0), zenith(80, 180)])  # the zenith, and low in the sky away from the sun
    three = truth.radiance(a, on_ground(a), rays, zenith(93), precomputed=pre)
    six = truth.radiance(a, on_ground(a), rays, zenith(96), precomputed=pre)
    share = lambda out: out.multiple / out.radiance
    # sun 3° down: the sky away from the sun is mostly multiply scattered in blue (0.80; the Monte
    # Carlo at 10⁵ paths: 0.83 ± 0.03); at the zenith the air above the 8.7 km shadow is still sunlit
    # through a long grazing path, so single scattering keeps most of it (orders ≥ 2: 0.11/0.20/0.33,
    # the Monte Carlo 0.12/0.21/0.36): orders ≥ 2 rule first where the sunlit air is farthest
    assert share(three)[1, 2] > 0.7 and np.all(share(three)[1] > share(three)[0])
    # sun 6° down: the low anti-solar sky lies wholly in the planet's shadow — all of it is multiple
    # scattering — and at the zenith orders ≥ 2 have grown to most of the blue (0.70; MC 0.68)
    assert np.all(six.single[1] == 0) and np.all(six.multiple[1] > 0)
    assert np.all(share(six)[0] > share(three)[0]) and share(six)[0, 2] > 0.6


def test_the_zenith_stays_blue_at_sunset_only_with_ozone():
    a = Atmosphere.earth()
    without = a.without_ozone()
    for sun in (90.0, 93.0):  # the sun on the horizon and 3° below it
        colour = {}
        for atm in (a, without):
            out = truth.radiance(atm, on_ground(atm), [[0.0, 0.0, 1.0]], zenith(sun), precomputed=fields(atm))
            colour[atm.has_ozone] = out.radiance[0] / atm.sun_irradiance  # relative to the sun's colour
        # Chappuis absorption takes green and red out of the long grazing sun path (Hulburt 1953):
        # with ozone blue leads green by half or more (1.65, 2.05), without it they are level (1.06, 1.02)
        assert colour[True][2] > 1.4 * colour[True][1] and colour[True][2] > 1.3 * colour[True][0]
        assert colour[False][2] < 1.1 * colour[False][1]


@pytest.mark.parametrize("radius_factor", [1, 1000])
def test_white_ground_under_a_zenith_sun_in_thin_air_is_analytic(radius_factor):
    a = Atmosphere.earth()
    r_b = radius_factor * a.planet_radius
    thin = a.replace(planet_radius=r_b, top_radius=r_b + a.thickness, beta_rayleigh=1e-3 * a.beta_rayleigh,
                     beta_mie_scattering=1e-3 * a.beta_mie_scattering,
                     beta_mie_extinction=1e-3 * a.beta_mie_scattering, ozone_absorption=0.0, ground_albedo=1.0)
    origin = np.array([0.0, 0.0, r_b + 3 * a.planet_radius])  # looking straight down at the sub-solar point
    out = truth.radiance(thin, origin, [[0.0, 0.0, -1.0]], [0.0, 0.0, 1.0], resolution=TEST)
    assert out.kind[0] == truth.GROUND
    col = lambda h: h * (1 - math.exp(-thin.thickness / h))
    tau_r, tau_m = thin.beta_rayleigh * col(thin.rayleigh_scale_height), thin.beta_mie_scattering * col(thin.mie_scale_height)
    t = np.exp(-(tau_r + tau_m))
    e = thin.sun_irradiance
    # leading order: the sun through the air and back, E·T_sun·T_view/π, plus the aerial perspective
    # (backscattered sunlight, E·τ·p(−1) to first order)
    back = tau_r * rayleigh.phase(-1.0) + tau_m * mie.cornette_shanks_phase(-1.0, thin.g)
    np.testing.assert_allclose(out.single[0], e * t * t / math.pi + e * back, rtol=1e-7)  # O(τ²) ~ 1e-8
    # the first-order diffuse light, in a flat atmosphere: sunlight scattered down onto the ground
    # (E·τ·F), the ground's light scattered on up to the camera (E/π·τ·F), and the ground's light
    # scattered back down onto it (E/π·τ·G/π): F the phase's share ahead of the light (Rayleigh 1/2),
    # G/π the share of an isotropic upward radiance scattered downward (Rayleigh 1)
    x, w = np.polynomial.legendre.leggauss(64)
    u, wu = 0.5 * (x + 1), 0.5 * w
    f_m = 2 * math.pi * np.sum(wu * mie.cornette_shanks_phase(u, thin.g))
    phi = (np.arange(128) + 0.5) * 2 * math.pi / 128
    s = np.sqrt(1 - u**2)
    cos = -u[:, None, None] * u[None, :, None] + s[:, None, None] * s[None, :, None] * np.cos(phi)
    g_m = 4 * math.pi * np.einsum("i,j,ij->", wu, wu, mie.cornette_shanks_phase(cos, thin.g).mean(2))
    first_order = e / math.pi * (2 * (0.5 * tau_r + f_m * tau_m) + tau_r + g_m * tau_m)
    if radius_factor == 1000:  # flat: the closed form holds to O(τ²), within the grid's error bar
        assert np.all(np.abs(out.multiple[0] - first_order) <= out.uncertainty[0] + 1e-3 * first_order)
    else:  # a real planet: from a scattering point at altitude z the ground fills the sky below
        # μ_hor = −√(2z/R) only, so sphericity takes ~√(2H/R)·Γ(3/2) ≈ 4.4 % (Rayleigh) off the diffuse
        # light, to first order: measured 6-7 % with this grid
        ratio = out.multiple[0] / first_order
        assert np.all(ratio > 0.9) and np.all(ratio < 0.98)


# --- the independent Monte Carlo -------------------------------------------------------------------
@pytest.mark.parametrize("preset", ["earth", "oneil"])
def test_monte_carlo_agrees_within_three_sigma_and_one_percent(preset):
    a = getattr(Atmosphere, preset)()
    pre = fields(a)
    cases = [(zenith(0), zenith(30)), (zenith(90), zenith(85)), (zenith(90, 90), zenith(85))]
    for view, sun in cases:
        got = truth.radiance(a, on_ground(a), view[None], sun, precomputed=pre)
        mean, err = montecarlo.radiance(a, on_ground(a), view, sun, paths=1500, seed=11)
        assert np.all(err > 0) and np.all(err < 0.1 * mean)
        # the brief's criterion; here 1500 paths per channel give 1-4 % standard errors (the bench runs
        # 10⁵ per channel), and the reference's own error bar is added for this small grid
        assert np.all(np.abs(got.radiance[0] - mean) <= 3 * err + 0.01 * mean + got.uncertainty[0]), (view, sun)


def test_monte_carlo_single_scattering_in_an_optically_thin_air():
    # the path tracer on its own: in thin air almost all light is singly scattered, so its estimate
    # must be the single-scattering reference's, to its statistics
    a = Atmosphere.oneil(kr=0.0025e-2, km=0.0010e-2)
    view, sun = zenith(60, 180), zenith(45)
    mean, err = montecarlo.radiance(a, on_ground(a), view, sun, paths=3000, seed=2)
    single = reference.single_scattering(a, on_ground(a), view[None], sun)[0]
    assert np.all(np.abs(mean - single) < 4 * err + 1e-3 * single)


# --- the project's atmosphere and the whole image -------------------------------------------------------
PHYSICAL_PROJECT = """<?xml version="1.0"?>
<project name="physical" width="8" height="6">
 <assets>
  <attributes>
   <attribute type="RENDERER" name="bottomRadius" data="FLOAT" value="6360" />
   <attribute type="RENDERER" name="topRadius" data="FLOAT" value="6420" />
   <attribute type="RENDERER" name="rayleighScattering" data="VEC3" x="0.005802" y="0.013558" z="0.0331" />
   <attribute type="RENDERER" name="rayleighScaleHeight" data="FLOAT" value="8" />
   <attribute type="RENDERER" name="mieScattering" data="VEC3" x="0.003996" y="0.003996" z="0.003996" />
   <attribute type="RENDERER" name="mieExtinction" data="VEC3" x="0.00444" y="0.00444" z="0.00444" />
   <attribute type="RENDERER" name="mieScaleHeight" data="FLOAT" value="1.2" />
   <attribute type="RENDERER" name="mieG" data="FLOAT" value="0.8" />
   <attribute type="RENDERER" name="sunIrradiance" data="VEC3" x="1.474" y="1.8504" z="1.91198" />
   {extra}
  </attributes>
  <scenes><scene name="S"><geometry name="box" type="BOX"/></scene></scenes>
  <viewports><viewport name="VP"><CLEAR_COLOR r="0" g="0" b="0"/></viewport></viewports>
  <cameras>
   <camera name="Cam"><viewport name="VP"/><TYPE value="PERSPECTIVE"/><FOV value="60"/>
    <POSITION x="0" y="6360.5" z="0"/><VIEW x="1" y="0.05" z="0"/><UP x="0" y="1" z="0"/></camera>
  </cameras>
  <lights><light name="Sun"><DIRECTION x="-0.8" y="-0.6" z="0"/></light></lights>
 </assets>
 <pipelines>
  <pipeline name="main">
   <pass class="default" name="p1"><scenes><scene name="S"/></scenes><camera name="Cam"/><lights><light name="Sun"/></lights></pass>
  </pipeline>
 </pipelines>
</project>
"""
OZONE_ATTRS = """<attribute type="RENDERER" name="ozoneAbsorption" data="VEC3" x="0.00065" y="0.001881" z="0.000085" />
   <attribute type="RENDERER" name="ozoneCenter" data="FLOAT" value="25" />
   <attribute type="RENDERER" name="ozoneWidth" data="FLOAT" value="30" />
   <attribute type="RENDERER" name="groundAlbedo" data="VEC3" x="0.1" y="0.1" z="0.1" />"""


def _physical(write_files, extra=OZONE_ATTRS):
    import nauscat

    root = write_files({"p.xml": PHYSICAL_PROJECT.replace("{extra}", extra)})
    return _editable(nauscat.load(str(root / "p.xml")))


def _editable(project):
    """A loaded project is read-only; these tests vary its RENDERER attributes on a writable copy."""
    import dataclasses

    user_values = {**project.user_values, "RENDERER": dict(project.user_values["RENDERER"])}
    return dataclasses.replace(project, user_values=user_values)


def test_physical_attributes_build_the_atmosphere(write_files):
    from nauscat.studies.reference import atmosphere_of

    atm = atmosphere_of(_physical(write_files))
    earth = Atmosphere.earth()  # the same numbers in km
    assert (atm.planet_radius, atm.top_radius, atm.g) == (6360.0, 6420.0, pytest.approx(0.8))
    np.testing.assert_allclose(atm.beta_rayleigh, earth.beta_rayleigh * 1000, rtol=2e-4)
    np.testing.assert_allclose(atm.ozone_absorption, earth.ozone_absorption * 1000, rtol=1e-6)
    assert (atm.ozone_center, atm.ozone_width) == (25.0, 30.0)
    np.testing.assert_allclose(atm.ground_albedo, 0.1)
    # the same physics as Atmosphere.earth() in metres: the single scattering of one ray matches
    sun = zenith(60)
    km = reference.single_scattering(atm, [0, 0, 6360.5], [zenith(80)], sun)
    m = reference.single_scattering(earth, [0, 0, 6_360_500.0], [zenith(80)], sun)
    np.testing.assert_allclose(km, m, rtol=2e-4)  # the project's 4-digit Rayleigh coefficients


def test_oneil_projects_may_add_ozone_and_ground_and_bad_sets_are_located(write_files, tmp_path):
    import nauscat
    from nauscat.errors import NauscatError
    from nauscat.studies.reference import atmosphere_of
    from tests.conftest import REPO

    unity = _editable(nauscat.load(str(REPO / "projects" / "sunrise" / "unity.xml")))
    base = atmosphere_of(unity)
    unity.user_values["RENDERER"].update(groundAlbedo=(0.2, 0.3, 0.4), ozoneAbsorption=(1.0, 2.0, 0.1),
                                         ozoneCenter=0.04, ozoneWidth=0.05)
    more = atmosphere_of(unity)
    assert more.replace(ozone_absorption=0.0, ozone_center=0.0, ozone_width=0.0, ground_albedo=0.0) == base
    np.testing.assert_allclose(more.ground_albedo, [0.2, 0.3, 0.4])
    with pytest.raises(NauscatError, match="ozoneWidth"):
        del unity.user_values["RENDERER"]["ozoneWidth"]
        atmosphere_of(unity)
    with pytest.raises(NauscatError, match="missing: mieG"):
        atmosphere_of(_drop(_physical(write_files, extra=""), "mieG"))
    bad = _physical(write_files, extra="")
    bad.user_values["RENDERER"]["mieExtinction"] = (0.001, 0.001, 0.001)
    with pytest.raises(NauscatError, match="p.xml.*extinction.*scattering"):
        atmosphere_of(bad)
    # a texture for the ground is the albedo; with a groundAlbedo it is scaled by it, as the ports draw it
    tex = tmp_path / "t.png"
    from PIL import Image
    Image.fromarray(np.full((4, 8, 3), 255, np.uint8)).save(tex)
    scaled = atmosphere_of(_physical(write_files), texture=tex)
    albedo = np.broadcast_to(np.asarray(_physical(write_files).user_values["RENDERER"]["groundAlbedo"], float), (3,))
    np.testing.assert_allclose(scaled.ground_texture.reshape(-1, 3).mean(axis=0), albedo)
    np.testing.assert_allclose(scaled.ground_albedo, 0.0)
    textured = atmosphere_of(_physical(write_files, extra=""), texture=tex)
    np.testing.assert_allclose(textured.mean_albedo, 1.0)


def _drop(project, name):
    del project.user_values["RENDERER"][name]
    return project


def test_reference_image_keeps_the_single_scattering_form():
    import nauscat
    from nauscat.studies.reference import atmosphere_of, reference_image, view_of
    from tests.conftest import REPO

    project = nauscat.load(str(REPO / "projects" / "earth-from-space" / "unity.xml"))
    image = reference_image(project, "close", (12, 8))  # what the bench and `nauscat reference` call
    camera, light = view_of(project, "close")
    rays = reference.camera_rays(camera.values["POSITION"][:3], camera.values["VIEW"][:3], camera.values["UP"][:3],
                                 camera.values["FOV"], 12, 8)
    sun = -np.asarray(light.values["DIRECTION"][:3]) / np.linalg.norm(light.values["DIRECTION"][:3])
    expected = reference.single_scattering(atmosphere_of(project), camera.values["POSITION"][:3], rays, sun)
    assert isinstance(image, np.ndarray) and image.shape == (8, 12, 3)
    np.testing.assert_array_equal(image, expected.reshape(8, 12, 3))


def test_full_reference_image_tiles_pool_dask_and_cache(write_files, tmp_path, monkeypatch):
    distributed = pytest.importorskip("distributed")
    from nauscat.studies.reference import reference_image

    monkeypatch.setenv("NAUSCAT_CACHE", str(tmp_path / "cache"))
    project = _physical(write_files)
    stages = []
    kw = dict(resolution=TEST, tolerance=1e-3, tile_rays=16)
    here = reference_image(project, size=(8, 6), orders=3, workers=1, use_cache=False,
                           progress=lambda s, d, t: stages.append((s, d, t)), **kw)
    assert here.radiance.shape == (6, 8, 3) and here.kind.shape == (6, 8)
    assert {s for s, _, _ in stages} == {"fields", "tiles"} and stages[-1] == ("tiles", 3, 3)
    # the camera stands 500 m up looking just above the horizon: ground below, sky above
    assert set(np.unique(here.kind)) == {1, 2} and np.all(here.kind[0] == 2) and np.all(here.kind[-1] == 1)
    assert np.all(here.multiple > 0) and np.all(here.uncertainty > 0)
    np.testing.assert_allclose(here.single + here.multiple, here.radiance, rtol=1e-12)
    # the same image from two processes, and on a Dask cluster: the tiles are independent
    pool = reference_image(project, size=(8, 6), orders=3, workers=2, use_cache=False, **kw)
    np.testing.assert_allclose(pool.radiance, here.radiance, rtol=1e-12)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as c:
        dask = reference_image(project, size=(8, 6), orders=3, dask_address=c.scheduler_address, **kw)
    np.testing.assert_allclose(dask.radiance, here.radiance, rtol=1e-12)
    assert not dask.from_cache
    again = reference_image(project, size=(8, 6), orders=3, workers=1, **kw)
    assert again.from_cache and np.array_equal(again.radiance, dask.radiance)
    # every input is in the key: other orders or flags are another entry
    other = reference_image(project, size=(8, 6), orders=2, ground=False, workers=1, **kw)
    assert not other.from_cache and other.orders == 2
    assert np.all(other.radiance[here.kind == 1] < here.radiance[here.kind == 1])  # a black ground is darker
