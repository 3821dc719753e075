"""The ground reflects the sky the view rays see, at every sun elevation down to −10°.

The check is internal: a ground pixel seen from 6 cm above Lambertian ground is T_view·(α/π)·(E_direct +
E_sky), and E_sky is the cosine-weighted integral of the reference's own sky radiance over the upper
hemisphere, computed here with a rule of this test's own (not physics/skylight.py's). Before the
ground took its sky irradiance from the sky (physics/skylight.py) it came from the multiple-scattering
grid's coarse sun nodes, linearly in μ_s, and this check failed by 4 % at +2°, 30 % at 0° and −2°
and 4.5× at −5° (measured on this grid)."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from nauscat.physics import Atmosphere, multiple, reference, skylight, truth

TEST = multiple.Resolution(radii=9, sun=16, zenith=5, azimuth=3, intervals=4, nodes=3, l_max=4, gather_l=9,
                           gather_zenith=6, gather_azimuth=7, view_intervals=3, view_nodes=3)


@pytest.fixture(scope="module")
def earth():
    a = Atmosphere.earth()
    pre = truth.precompute(a, None, TEST)
    truth.ground_skylight(a, pre)
    return a, pre


def _hemisphere(a, pre, origin, sun, n_u, n_phi):
    """Σ w·L·μ over the upper hemisphere: μ = u² × the azimuth from the sun φ = πv², mirrored."""
    x, w = np.polynomial.legendre.leggauss(n_u)
    u, wu = (x + 1) / 2, w / 2
    xv, wv = np.polynomial.legendre.leggauss(n_phi)
    v, wv = (xv + 1) / 2, wv / 2
    mu, phi = np.meshgrid(u**2, math.pi * v**2, indexing="ij")
    weight = (np.outer(2 * u * wu, 2 * math.pi * v * wv) * 2 * mu).ravel()
    s = np.sqrt(1 - mu**2)
    dirs = np.stack([s * np.cos(phi), s * np.sin(phi), mu], axis=-1).reshape(-1, 3)
    return weight @ truth.radiance(a, origin, dirs, sun, precomputed=pre).radiance


@pytest.mark.slow
@pytest.mark.parametrize("elevation", [10, 2, 0, -2, -5, -8])
def test_the_ground_pixel_is_the_hemisphere_integral_of_the_references_own_sky(earth, elevation):
    a, pre = earth
    origin = np.array([0.0, 0.0, a.planet_radius + 1e-6 * a.thickness])
    el = math.radians(elevation)
    sun = np.array([math.cos(el), 0.0, math.sin(el)])
    down = np.array([[0.3, 0.0, -1.0]])  # lands 2 cm away: the same sun elevation
    pixel = truth.radiance(a, origin, down, sun, precomputed=pre).radiance[0]
    e_sky = _hemisphere(a, pre, origin, sun, 20, 24)
    e_sky_fine = _hemisphere(a, pre, origin, sun, 40, 48)
    t_sun = np.exp(-reference.optical_depth(a, a.planet_radius, math.sin(el))) if el > 0 else 0.0
    direct = a.sun_irradiance * t_sun * max(math.sin(el), 0.0)
    t_view = reference.transmittance(a, origin, down)[0]
    expected = t_view * a.ground_albedo / math.pi * (e_sky_fine + direct)
    # tolerance: this test's quadrature (its two rules' difference) and the reference's own stated
    # numerical error of its sky irradiance (physics/skylight.py: its rule against a coarser one and
    # its interpolation over the sun's elevation), nothing else
    *_, numerical = pre.skylight.at(np.array([math.sin(el)]))
    tol = t_view * a.ground_albedo / math.pi * (np.abs(e_sky - e_sky_fine) + numerical[0])
    assert np.all(np.abs(pixel - expected) <= tol), (pixel / expected - 1, tol / expected)
    assert np.all(tol <= 0.03 * expected)  # the check has teeth: the old ground was 4 % to 4.5× off


def test_the_hemisphere_rule_integrates_the_cosine_and_the_forward_peak():
    # ∫ μ dω = π; and the Cornette–Shanks peak (g = 0.99, its 0.6° core) to 0.2 % at the sun's
    # elevations the twilight needs, against a rule of 64 nodes
    for g in (0.8, 0.99):
        for elevation in (10.0, 2.0, -2.0):
            el = math.radians(elevation)
            sun = np.array([math.cos(el), 0.0, math.sin(el)])
            vals = []
            for n in (skylight.RULE, 64):
                d, w = skylight.hemisphere_rule(el, g, n)
                assert w.sum() == pytest.approx(math.pi, rel=5e-4)
                vals.append(w @ ((1 - g * g) / (1 + g * g - 2 * g * (d @ sun)) ** 1.5 / (4 * math.pi)))
            assert vals[0] == pytest.approx(vals[1], rel=2e-3), (g, elevation)


def test_the_tms_lights_phase_is_the_mie_phase_convolved_with_the_forward_peak():
    # sh.convolve against closed forms: p ⊛ (isotropic) = 1/4π at every angle, and a convolution keeps
    # the integral (∫ p ⊛ p dω = 1); then the forward-peak phases of O'Neil's g = 0.99 medium: below p
    # within the peak's width (q ⊛ p at 0.35° is 0.39 p), p itself far from it, and the
    # twice-scattered bound positive
    from nauscat.physics import forward, mie, sh

    g = 0.99
    p = lambda t: mie.cornette_shanks_phase(t, g)
    theta = np.array([1e-4, 0.006, 0.05, 1.0])
    iso = sh.convolve(p, lambda t: np.full_like(t, 1 / (4 * math.pi)), theta)
    assert np.allclose(iso * 4 * math.pi, 1.0, rtol=1e-5)
    tt = np.concatenate([np.geomspace(1e-5, 0.1, 200), np.linspace(0.1, math.pi, 300)[1:]])
    assert np.trapezoid(sh.convolve(p, p, tt) * 2 * math.pi * np.sin(tt), tt) == pytest.approx(1.0, abs=2e-3)
    medium = multiple.Medium(Atmosphere.oneil(), 13)
    nu = np.cos(np.radians([0.35, 40.0]))
    p_sun, p_view = forward.phases(medium, nu)
    ratio = p_sun / p(nu)
    assert ratio[0] == pytest.approx(0.39, abs=0.02) and ratio[1] == pytest.approx(1.0, abs=0.02)
    assert np.all(p_view <= p_sun) and np.all(forward.spread(medium, nu) > 0)


def test_the_sun_disc_rule_is_radons_seven_points():
    # `nauscat reference --sun-disc` (Bruneton's 0.00935/2 rad): the average over a uniform disc
    # by Radon's rule. Its weights sum to 1, its centroid is the sun, and it integrates the
    # quadratics in the offset exactly: the mean of x² over a disc of radius ρ is ρ²/4
    from nauscat.studies.reference import sun_disc

    sun = zenith_of(80.0)
    radius = 0.00935 / 2
    rule = sun_disc(sun, radius)
    weights = np.array([w for w, _ in rule])
    dirs = np.array([d for _, d in rule])
    assert weights.sum() == pytest.approx(1.0) and len(rule) == 7
    assert np.allclose(np.linalg.norm(dirs, axis=1), 1.0)
    offsets = dirs / (dirs @ sun)[:, None] - sun  # on the tangent plane, ρ = tan(radius)
    assert np.allclose(weights @ offsets, 0.0, atol=1e-15)
    e1 = np.cross(sun, [0.0, 0.0, 1.0])
    e1 /= np.linalg.norm(e1)
    assert weights @ (offsets @ e1) ** 2 == pytest.approx(math.tan(radius) ** 2 / 4, rel=1e-9)
    assert weights @ (offsets @ e1) ** 3 == pytest.approx(0.0, abs=1e-18)


def zenith_of(deg):
    t = math.radians(deg)
    return np.array([math.sin(t), 0.0, math.cos(t)])


def test_a_sun_disc_radius_out_of_range_is_refused_with_the_valid_range():
    import nauscat
    from nauscat.errors import NauscatError
    from nauscat.studies.reference import reference_image

    project = nauscat.load(str(Path(__file__).resolve().parents[1] / "projects" / "sunrise" / "unity.xml"))
    with pytest.raises(NauscatError, match=r"must lie in \(0, 0\.1\) radians.*got 3"):
        reference_image(project, "rising", (4, 3), orders=1, sun_radius=3.0)
