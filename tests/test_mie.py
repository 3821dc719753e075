"""nauscat.physics.mie: the numpy Lorenz–Mie series (efficiencies, exact_efficiency, coefficients).

Two kinds of checks. Analytic ones need nothing but numpy: the small-particle expansions (Bohren &
Huffman §5.2; Wiscombe 1979, NCAR/TN-140, whose expansion of a_1, b_1, a_2 gives the next orders used
here), geometric optics at large x, energy conservation, published tabulated values, and the
internal pieces (continued fraction, chunking) against brute force. The comparisons with miepython
(the optional `mie` extra: pip install .[mie]) import it in those tests only and are skipped, with that
reason, without it.

Accuracy measured while writing these tests (bench/mie_speed.py keeps the numbers): against a 40-digit
mpmath evaluation of the same series, this module's Q_ext, Q_sca and g are within ~1e-13 (6e-13 at
x ≈ 7800) from x = 1e-3 to 1e4; miepython 3.3's within ~1e-10 (its error grows with x and near narrow
resonances) plus, where |m|x < 0.1, the error of the small-sphere expansion it switches to there
(up to 0.023·x⁴ relative). The test against 40 digits needs mpmath and is skipped without it."""
from __future__ import annotations

import math

import numpy as np
import pytest

from nauscat.physics import mie

REAL_M = [1.05, 1.33, 1.5, 2.0]
ABSORBING_M = [1.5 - 1j, 1.33 - 0.01j, 1.5 - 0.1j, 2.0 - 0.5j]


def lorentz_lorenz(m):
    m2 = complex(m) ** 2
    return (m2 - 1) / (m2 + 2)


# --- small particles ------------------------------------------------------------------------------
@pytest.mark.parametrize("m", REAL_M + ABSORBING_M)
def test_rayleigh_limit_scattering(m):
    k = lorentz_lorenz(m)
    m2 = complex(m) ** 2
    for x in (1e-3, 1e-2):
        q_sca = mie.efficiencies(x, m)[1]
        rayleigh = 8 / 3 * x**4 * abs(k) ** 2
        # leading order: Q_sca = 8/3 x⁴|K|², relative corrections O(x²) with coefficients < 1 here
        assert q_sca == pytest.approx(rayleigh, rel=x * x)
        # next order, from Wiscombe's expansion of a_1: the bracket [1 + 6/5·x²·Re((m²−2)/(m²+2))];
        # what is left is O(x³) for absorbing spheres (the radiation-reaction term of a_1; measured
        # ≤ 0.62x³) and O(x⁴) for real m (measured ≤ 0.11x⁴)
        second = rayleigh * (1 + 1.2 * x * x * ((m2 - 2) / (m2 + 2)).real)
        bound = 2 * x**3 if complex(m).imag else x**4
        assert abs(q_sca / second - 1) < bound


@pytest.mark.parametrize("m", ABSORBING_M)
def test_rayleigh_limit_extinction_of_absorbing_spheres(m):
    k = lorentz_lorenz(m)
    m2 = complex(m) ** 2
    for x in (1e-3, 1e-2):
        q_ext, q_sca, _ = mie.efficiencies(x, m)
        # leading order: Q_abs = 4x|Im K| (Im K < 0 for m = n − ik)
        assert q_ext - q_sca == pytest.approx(-4 * x * k.imag, rel=2 * x * x)
        # Bohren & Huffman §5.2: Q_ext = 4x Im{K[1 + x²/15·K(m⁴+27m²+38)/(2m²+3)]} + 8/3 x⁴ Re K², in
        # their convention (Im m > 0); conjugated for ours. Complete to O(x³): the rest is O(x⁴)
        # (measured ≤ 0.27x⁴)
        bh = (-4 * x * (k * (1 + x * x / 15 * k * (m2 * m2 + 27 * m2 + 38) / (2 * m2 + 3))).imag
              + 8 / 3 * x**4 * (k * k).real)
        assert abs(q_ext / bh - 1) < x**4


@pytest.mark.parametrize("m", REAL_M + ABSORBING_M)
def test_small_particle_asymmetry(m):
    # g = Re(â₁·conj(â₂ + b̂₁))/|â₁|² from the leading terms â₁ = (2i/3)K, â₂ = i x²(m²−1)/(15(2m²+3)),
    # b̂₁ = i x²(m²−1)/45: g = 3/2·x²·Re(K·conj P)/|K|², P = (m²−1)(1/(15(2m²+3)) + 1/45); relative
    # rest O(x²) (measured ≤ 0.26x²). For real m this is x²(m²+2)(m²+3)/(15(2m²+3)).
    k, m2 = lorentz_lorenz(m), complex(m) ** 2
    p = (m2 - 1) * (1 / (15 * (2 * m2 + 3)) + 1 / 45)
    for x in (1e-3, 1e-2):
        g = mie.efficiencies(x, m)[2]
        assert g == pytest.approx(1.5 * x * x * (k * np.conj(p)).real / abs(k) ** 2, rel=0.5 * x * x)


def test_leading_mie_coefficient():
    # a_1 → (2i/3)x³K in this module's e^(+iωt) convention (B&H: −(2i/3)x³K with their m = n + ik,
    # i.e. the complex conjugate), b_1 and a_2 are O(x⁵): relative corrections O(x²) (here 1e-4)
    for m in (1.5, 1.5 - 1j):
        a, b = mie.coefficients(0.01, m)
        assert a.shape == b.shape == (mie._wiscombe_terms(np.array([0.01]))[0],)
        np.testing.assert_allclose(a[0], 2j / 3 * 1e-6 * lorentz_lorenz(m), rtol=1e-3)
        assert abs(b[0]) < 1e-9 and abs(a[1]) < 1e-9


def test_tiny_and_zero_size_parameters():
    # below RAYLEIGH_EXACT_BELOW the leading terms are exact in double precision: the series just
    # above the switch and the formulas just below must agree to rounding once scaled by x⁴ and x
    lo, hi = mie.RAYLEIGH_EXACT_BELOW * (1 - 1e-9), mie.RAYLEIGH_EXACT_BELOW * (1 + 1e-9)
    for m in (1.5, 1.5 - 1j):
        below, above = mie.efficiencies(lo, m), mie.efficiencies(hi, m)
        assert above[1] / hi**4 == pytest.approx(below[1] / lo**4, rel=1e-13)
        assert above[0] / hi == pytest.approx(below[0] / lo, rel=1e-13)
        assert abs(above[2]) < 1e-15 and below[2] == 0.0
    assert mie.efficiencies(1e-30, 1.5 - 1j)[0] == pytest.approx(-4e-30 * lorentz_lorenz(1.5 - 1j).imag, rel=1e-15)
    assert mie.efficiencies(0.0, 1.5 - 1j) == (0.0, 0.0, 0.0)
    assert mie.efficiencies(3.0, 1.0) == (0.0, 0.0, 0.0)  # a sphere that matches its medium


# --- large particles: geometric optics ------------------------------------------------------------
def _disc_reflectance(m, n=20000):
    """Fresnel reflectance (unpolarised) averaged over the sphere's projected disc: a ray at impact
    parameter b meets the surface at sin θ = b, with area weight 2b·db (midpoint rule, error ~1e-9)."""
    b = (np.arange(n) + 0.5) / n
    cos_i = np.sqrt(1 - b * b)
    cos_t = np.sqrt(1 - (b / m) ** 2 + 0j)
    rs = (cos_i - m * cos_t) / (cos_i + m * cos_t)
    rp = (m * cos_i - cos_t) / (m * cos_i + cos_t)
    return float(np.sum(0.5 * (abs(rs) ** 2 + abs(rp) ** 2) * 2 * b) / n)


@pytest.mark.parametrize("m", [1.5 - 1j, 1.33 - 0.01j])
def test_large_absorbing_sphere_is_diffraction_plus_reflection(m):
    # x = 10⁴: a ray crossing the sphere is attenuated by exp(−4kx) (≤ e^(−400)), so nothing comes out
    # of it. Geometric optics then gives Q_abs = 1 − R̄ (the light entering the disc) and
    # Q_sca = 1 + R̄ (diffraction, the extinction paradox, plus the reflected light), Q_ext = 2; the
    # edge corrections fall like x^(−2/3)…x^(−1): measured 0.007 at x = 1000, 0.0008 at x = 10⁴
    r = _disc_reflectance(m)
    q_ext, q_sca, _ = mie.efficiencies(np.array([1e3, 1e4]), m)
    err = np.abs(q_ext - q_sca - (1 - r))
    assert err[1] < 0.002 and err[1] < err[0] / 4
    assert abs(q_sca[1] - 1 - r) < 0.005
    assert abs(q_ext[1] - 2) < 0.005


@pytest.mark.parametrize("m", [1.05, 1.33, 1.5])
def test_extinction_tends_to_two(m):
    # the ripple averages out over a window of x; the mean excess falls with x (edge diffraction)
    lo = mie.exact_efficiency(np.linspace(1000, 1010, 21), m).mean() - 2
    hi = mie.exact_efficiency(np.linspace(10000, 10010, 5), m).mean() - 2
    assert 0 < hi < 0.01 and hi < lo / 2


# --- conservation and conventions -----------------------------------------------------------------
X_GRID = np.geomspace(1e-3, 3e3, 61)


@pytest.mark.parametrize("m", ABSORBING_M)
def test_absorption_is_positive(m):
    q_ext, q_sca, g = mie.efficiencies(X_GRID, m)
    assert np.all(q_ext - q_sca > 0) and np.all(q_sca > 0)
    assert np.all((g > -1) & (g < 1))


@pytest.mark.parametrize("m", REAL_M)
def test_nothing_is_absorbed_by_a_real_index(m):
    # for real m, Re(a_n) = |a_n|² term by term: the two sums differ only by rounding
    q_ext, q_sca, g = mie.efficiencies(X_GRID, m)
    np.testing.assert_allclose(q_sca, q_ext, rtol=1e-13)
    assert np.all((g > -1) & (g < 1))


def test_both_signs_of_the_imaginary_part_name_the_same_sphere():
    x = np.array([0.05, 1.0, 30.0])
    for a, b in zip(mie.efficiencies(x, 1.5 - 1j), mie.efficiencies(x, 1.5 + 1j)):
        np.testing.assert_array_equal(a, b)


def test_absorption_grows_with_the_imaginary_part():
    k = np.array([1e-4, 1e-3, 1e-2, 0.1])
    q_ext, q_sca, _ = mie.efficiencies(2.0, 1.5 - 1j * k)
    assert np.all(np.diff(q_ext - q_sca) > 0)


# --- tabulated values -----------------------------------------------------------------------------
def test_tabulated_values():
    # miepython's documented example (the value tests/test_physics.py also uses)
    assert mie.exact_efficiency(1.0, 1.5 - 1j) == pytest.approx(2.336, abs=5e-4)
    # Wiscombe's MIEV0 self-test (NCAR/TN-140 test case), x = 10, m = 1.5 − 0.1i, 7 digits
    q_ext, q_sca, g = mie.efficiencies(10.0, 1.5 - 0.1j)
    assert q_ext == pytest.approx(2.459791, abs=6e-7)
    assert q_sca == pytest.approx(1.235144, abs=6e-7)
    assert g * q_sca == pytest.approx(1.139235, abs=6e-7)
    # Bohren & Huffman's BHMIE sample: radius 0.525 µm, λ = 0.6328 µm, m = 1.55: Q_ext = Q_sca = 3.1054
    q_ext, q_sca, _ = mie.efficiencies(2 * math.pi * 0.525 / 0.6328, 1.55)
    assert q_ext == pytest.approx(3.1054, abs=6e-5) and q_sca == pytest.approx(3.1054, abs=6e-5)


# --- where ψ_n(x) vanishes ------------------------------------------------------------------------
@pytest.mark.parametrize("x0", [math.pi, 2 * math.pi, 10 * math.pi, 100 * math.pi, 4.493409457909064])
def test_smooth_through_zeros_of_psi(x0):
    # ψ_0(x) = sin x vanishes at kπ, ψ_1 at tan x = x (4.4934…). Q(x) is smooth there: its value must
    # match the 4-point interpolation from x0 ± h, x0 ± 2h, whose error is h⁴·Q''''/6: 4e-13 with
    # h = 1e-5 at 10π, next to a narrow resonance of m = 1.5 (4e-9 with h = 1e-4, scaling as h⁴).
    # A ψ_n formed from ratios ψ_{n−1}/ψ_n fails this by up to 30 % at x = kπ.
    h = 1e-5
    for m in (1.5, 1.5 - 1j):
        q = mie.efficiencies(np.array([x0 - 2 * h, x0 - h, x0, x0 + h, x0 + 2 * h]), m)
        for v in q:
            interp = (-v[0] + 4 * v[1] + 4 * v[3] - v[4]) / 6
            assert v[2] == pytest.approx(interp, rel=1e-11, abs=1e-13)


# --- internals: the continued fraction and the chunked evaluation ---------------------------------
def _log_derivative_brute(z, n):
    """D_n(z) by the downward recurrence from far above (start value 0, error damped below 1e-16)."""
    start = n + int(abs(z)) + 100 + int(20 * abs(z) ** (1 / 3))
    d = 0.0
    for k in range(start, n, -1):
        d = k / z - 1 / (d + k / z)
    return d


def test_continued_fraction_start():
    z = np.array([0.1, 5.0, 1.5 - 1j, 399 - 3j, 1.5e-3 - 1e-3j, 4000 - 1000j, 1.05e4, 3.0], dtype=complex)
    n = np.array([3, 2, 7, 330, 2, 2100, 10088, 100])
    got = mie._log_derivative_cf(z, n)
    want = np.array([_log_derivative_brute(zi, int(ni)) for zi, ni in zip(z, n)])
    # rounding of either evaluation: ~1e-15, up to ~2e-13 where |z| ≫ n (thousands of steps)
    np.testing.assert_allclose(got, want, rtol=1e-12)
    real = mie._log_derivative_cf(z[:2].real, n[:2])
    assert real.dtype == np.float64
    np.testing.assert_allclose(real, want[:2].real, rtol=1e-14)


def test_chunks_and_slices_do_not_change_the_sums(monkeypatch):
    # many spheres of many sizes and indices, evaluated with tiny chunks and slices (cross terms of g
    # across slice boundaries, spheres entering mid-chunk) against one pass
    rng = np.random.default_rng(1)
    x = np.concatenate([np.geomspace(1e-3, 300, 40), rng.uniform(0.1, 60, 40)])
    m = rng.uniform(1.01, 2.0, x.size) - 1j * rng.choice([0.0, 1e-3, 0.3], x.size)
    whole = mie.efficiencies(x, m)
    monkeypatch.setattr(mie, "_CHUNK_PAIRS", 700)
    monkeypatch.setattr(mie, "_SLICE", 97)
    pieces = mie.efficiencies(x, m)
    for a, b in zip(whole, pieces):
        np.testing.assert_allclose(b, a, rtol=1e-13, atol=1e-16)  # summation order only


def test_broadcasting_and_scalars():
    x = np.array([0.5, 5.0, 50.0])
    m = np.array([1.33, 1.5 - 0.01j])
    q_ext, q_sca, g = mie.efficiencies(x[:, None], m[None, :])
    assert q_ext.shape == q_sca.shape == g.shape == (3, 2)
    for i in range(3):
        for j in range(2):
            one = mie.efficiencies(float(x[i]), complex(m[j]))
            assert np.ndim(one[0]) == 0
            assert (q_ext[i, j], q_sca[i, j], g[i, j]) == pytest.approx(one, rel=1e-14)
    np.testing.assert_array_equal(mie.exact_efficiency(x[:, None], m[None, :]), q_ext)
    assert mie.exact_efficiency(np.zeros((0,)), 1.5).shape == (0,)


@pytest.mark.parametrize("x,m,words", [
    (-1.0, 1.5, "size parameter x must be finite"),
    (float("nan"), 1.5, "size parameter x must be finite"),
    (2e6, 1.5, "[0, 1e+06]"),
    (1.0 + 0j, 1.5, "must be real"),
    (1.0, -1.5, "positive real part"),
    (1.0, 0.0, "positive real part"),
    (1.0, complex("nan"), "positive real part"),
    (np.ones(3), np.ones(2) * 1.5, "do not broadcast"),
    ([1.0, -2.0], 1.5, "at index (1,)"),
])
def test_bad_input_is_a_clear_error(x, m, words):
    with pytest.raises(ValueError) as info:
        mie.efficiencies(x, m)
    assert words in str(info.value)


# --- against 40 digits ------------------------------------------------------------------------------
def _series_40_digits(mp, x, m):
    """The same series in 40-digit arithmetic, written independently of the module's recurrences:
    D_n(mx) and ψ_n(x) downward from N + |mx| + 300 (start values 0 and 1), χ_n upward."""
    x = mp.mpf(x)
    m = mp.mpc(complex(m).real, -abs(complex(m).imag))
    terms = int(float(x) + 4.05 * float(x) ** (1 / 3) + 2)
    z, top = m * x, terms + int(abs(m * x)) + 300
    d, p = [mp.mpc(0)] * (top + 1), [mp.mpf(0)] * (top + 2)
    p[top] = mp.mpf(1)
    for n in range(top, 0, -1):
        d[n - 1] = n / z - 1 / (d[n] + n / z)
        p[n - 1] = (2 * n + 1) / x * p[n] - p[n + 1]
    s0, s1 = mp.sin(x), mp.sin(x) / x - mp.cos(x)
    psi = [v * (s0 / p[0] if abs(s0) > abs(s1) else s1 / p[1]) for v in p[:terms + 1]]
    chi = [mp.cos(x), mp.cos(x) / x + mp.sin(x)]
    for n in range(2, terms + 1):
        chi.append((2 * n - 1) / x * chi[-1] - chi[-2])
    a, b = [], []
    for n in range(1, terms + 1):
        xi, xi_p = mp.mpc(psi[n], chi[n]), mp.mpc(psi[n - 1], chi[n - 1])
        pa, pb = d[n] / m + n / x, d[n] * m + n / x
        a.append((pa * psi[n] - psi[n - 1]) / (pa * xi - xi_p))
        b.append((pb * psi[n] - psi[n - 1]) / (pb * xi - xi_p))
    ext = sum((2 * n + 1) * mp.re(an + bn) for n, an, bn in zip(range(1, terms + 1), a, b))
    sca = sum((2 * n + 1) * (abs(an) ** 2 + abs(bn) ** 2) for n, an, bn in zip(range(1, terms + 1), a, b))
    asym = sum(mp.mpf(2 * n + 1) / (n * (n + 1)) * mp.re(an * mp.conj(bn)) for n, an, bn in zip(range(1, terms + 1), a, b))
    asym += sum(mp.mpf((n - 1) * (n + 1)) / n * mp.re(a[n - 2] * mp.conj(a[n - 1]) + b[n - 2] * mp.conj(b[n - 1]))
                for n in range(2, terms + 1))
    q = (float(2 * ext / x**2), float(2 * sca / x**2), float(2 * asym / sca))
    return q, np.array([complex(v) for v in a]), np.array([complex(v) for v in b])


def test_matches_40_digit_reference():
    mpmath = pytest.importorskip("mpmath")
    mpmath.mp.dps = 40
    # miepython's small-sphere zone, x = π (ψ_0 = 0), a narrow resonance (x = 79.4, where miepython is
    # 2.9e-11 off) and x = 400 (the continued fraction runs ~170 steps through the oscillating range)
    for x, m in [(0.0458, 1.5 - 1j), (0.0602, 1.5), (math.pi, 1.5), (10.0, 1.5 - 0.1j),
                 (79.40855085508551, 1.33), (400.0, 1.5)]:
        q_ref, a_ref, b_ref = _series_40_digits(mpmath, x, m)
        q = mie.efficiencies(x, m)
        # measured ≤ 2.4e-13 relative (x = 79.4)
        assert q[0] == pytest.approx(q_ref[0], rel=1e-12) and q[1] == pytest.approx(q_ref[1], rel=1e-12)
        assert q[2] == pytest.approx(q_ref[2], abs=1e-12)
        # the coefficients: 1e-12, or what moving x by 1e-15 relative does to them (near the resonance
        # a_90 moves by 2.3e-10: no double-precision evaluation can do better than that times ~eps)
        a, b = mie.coefficients(x, m)
        a2, b2 = mie.coefficients(x * (1 + 1e-15), m)
        assert np.all(np.abs(a - a_ref) < np.maximum(1e-12, np.abs(a2 - a)))
        assert np.all(np.abs(b - b_ref) < np.maximum(1e-12, np.abs(b2 - b)))


# --- against miepython ----------------------------------------------------------------------------
def _miepython_tolerance(x, m):
    """Relative tolerance against miepython 3.3, set by miepython's own error (this module is within
    ~1e-13 of a 40-digit evaluation everywhere checked, see test_matches_40_digit_reference).
    Over 10⁴ log-spaced x, the two differ by up to 1.4e-12 below x = 100 and 4.3e-11 / 1.1e-10 up to
    x = 10³ / 10⁴ (m = 1.33), near narrow resonances, where miepython is off by that much from
    40 digits (x = 79.4: 2.9e-11, x = 550: 4.2e-11, x = 5239: 1.1e-10; this module: ≤ 5e-13):
    1e-10 + 3e-14·x leaves a margin of 2.4 or more. Where |m|x < 0.1 miepython sums a small-sphere
    expansion instead of the series, whose error (measured ≤ 0.023·x⁴) is given 0.1·x⁴."""
    return np.where(abs(m) * x < 0.1, 1e-12 + 0.1 * x**4, 1e-10 + 3e-14 * x)


@pytest.mark.parametrize("m", [1.05, 1.33, 1.5, 1.5 - 1j, 1.33 - 0.01j, 1.5 - 0.1j, 2.0 - 0.5j])
def test_matches_miepython(m):
    miepython = pytest.importorskip("miepython", reason="miepython is an optional cross-check (pip install nauscat[mie]); mpmath and the published values check the series without it")
    x = np.concatenate([np.geomspace(1e-3, 1e4, 36), [math.pi, 10 * math.pi, 4.493409457909064]])
    q_ext, q_sca, g = mie.efficiencies(x, m)
    ref = np.array([miepython.efficiencies_mx(m, float(xi)) for xi in x], dtype=float)  # qext qsca qback g
    tol = _miepython_tolerance(x, m)
    assert np.all(np.abs(q_ext / ref[:, 0] - 1) <= tol)
    assert np.all(np.abs(q_sca / ref[:, 1] - 1) <= tol)
    assert np.all(np.abs(g - ref[:, 3]) <= tol)  # g is bounded by 1: absolute


def test_coefficients_match_miepython():
    miepython = pytest.importorskip("miepython", reason="miepython is an optional cross-check (pip install nauscat[mie]); mpmath and the published values check the series without it")
    for x, m in [(0.5, 1.33), (3.0, 1.5 - 1j), (50.0, 1.33 - 0.01j), (400.0, 1.5)]:
        a, b = mie.coefficients(x, m)
        ref_a, ref_b = miepython.coefficients(m, x)
        assert a.shape == ref_a.shape
        # miepython returns Bohren & Huffman's form, the complex conjugates of this module's (see
        # mie.coefficients). |a_n|, |b_n| ≤ 1: absolute tolerance. Against a 40-digit evaluation,
        # miepython's a_n are off by up to 1.3e-11 at x = 400 (5.7e-9 at x = 2000), this module's by
        # 1.8e-13 (6e-12 at x = 2000): 1e-12 + 1e-13·x covers miepython's with a margin of 3
        tol = 1e-12 + 1e-13 * x
        np.testing.assert_allclose(a, np.conj(ref_a), rtol=0, atol=tol)
        np.testing.assert_allclose(b, np.conj(ref_b), rtol=0, atol=tol)


def test_matches_miepython_for_an_array_of_indices():
    miepython = pytest.importorskip("miepython", reason="miepython is an optional cross-check (pip install nauscat[mie]); mpmath and the published values check the series without it")
    # a water-like index that changes with wavelength, one sphere size: m and x both vary
    m = np.array([1.331 - 1e-8j, 1.335 - 2e-9j, 1.343 - 1e-9j, 1.36 - 3e-8j])
    x = 2 * np.pi * 0.4 / np.array([0.7, 0.55, 0.44, 0.3])
    got = mie.exact_efficiency(x, m)
    ref = np.array([miepython.efficiencies_mx(mi, xi)[0] for mi, xi in zip(m, x)])
    np.testing.assert_allclose(got, ref, rtol=1e-12)
