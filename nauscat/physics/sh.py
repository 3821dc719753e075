"""Real spherical harmonics with a mirror plane, and the Legendre moments of phase functions.

The sky's radiance at a point is symmetric under reflection in the plane of the local zenith and
the sun, so in a local frame (z up, the sun in the x–z plane) only the cosine harmonics survive:
    Y_lm(v) = N_lm · P̄_l^m(v_z) · Re((v_x + i v_y)^m),   0 ≤ m ≤ l ≤ L,
P̄_l^m = P_l^m/(1 − μ²)^{m/2} (a polynomial; no division by sin θ), normalised so that
∫ Y_lm Y_l'm' dΩ = δ. A phase function p(v·v') acts on them by the Funk–Hecke theorem,
∫ p(v·v') Y_lm(v') dΩ' = λ_l Y_lm(v),  λ_l = 2π∫ p(t) P_l(t) dt (λ_0 = 1 for a normalised p):
scattering is a diagonal operator on the coefficients. The Rayleigh phase has λ = (1, 0, 1/10) and
nothing beyond l = 2, so its in-scattering is exact with L ≥ 2.

Delta-M (Wiscombe 1977): a phase with moments beyond L is split into a forward delta of weight
f = λ_{L+1} and a remainder with moments λ̃_l = (λ_l − f)/(1 − f), l ≤ L. Scattering into the delta
changes nothing (the light goes on as if unscattered), so the medium is equivalent to one with
scattering (1 − f)·β_s, extinction β_e − f·β_s and the truncated phase — exact for the delta part,
an approximation only for the light scattered within the forward peak of the true phase.
"""
from __future__ import annotations

import math

import numpy as np


def index(l_max: int) -> list[tuple[int, int]]:
    """The (l, m) of each coefficient, in storage order: l = 0..L, m = 0..l."""
    return [(l, m) for l in range(l_max + 1) for m in range(l + 1)]


def count(l_max: int) -> int:
    return (l_max + 1) * (l_max + 2) // 2


def degrees(l_max: int) -> np.ndarray:
    """l of each coefficient (count(l_max),)."""
    return np.array([l for l, _ in index(l_max)])


def basis(vx, vy, vz, l_max: int) -> np.ndarray:
    """Y_lm at unit vectors (components broadcast), shape (..., count(l_max)), float64."""
    vx, vy, vz = np.broadcast_arrays(*(np.asarray(c, dtype=float) for c in (vx, vy, vz)))
    out = np.empty(vx.shape + (count(l_max),))
    # Re/Im of (vx + i vy)^m by the complex recurrence
    re = [np.ones_like(vx)]
    im = [np.zeros_like(vx)]
    for _ in range(l_max):
        r_prev, i_prev = re[-1], im[-1]
        re.append(vx * r_prev - vy * i_prev)
        im.append(vx * i_prev + vy * r_prev)
    col = {lm: k for k, lm in enumerate(index(l_max))}
    for m in range(l_max + 1):
        # P̄_l^m by the upward recurrence in l (no Condon–Shortley phase)
        pmm = np.full_like(vz, float(np.prod(np.arange(1, 2 * m, 2))) if m else 1.0)
        prev, cur = None, pmm
        for l in range(m, l_max + 1):
            if l == m + 1:
                prev, cur = cur, vz * (2 * m + 1) * cur
            elif l > m + 1:
                prev, cur = cur, ((2 * l - 1) * vz * cur - (l + m - 1) * prev) / (l - m)
            norm = math.sqrt((2 * l + 1) / (4 * math.pi) * math.factorial(l - m) / math.factorial(l + m))
            if m:
                norm *= math.sqrt(2.0)
            out[..., col[(l, m)]] = norm * cur * re[m]
    return out


def _peaked_rule(n_per: int = 24):
    """Gauss–Legendre nodes/weights on t ∈ [−1, 1] on sub-intervals that shrink geometrically towards
    t = 1, for phase functions peaked in the forward direction (g up to 0.999)."""
    x, w = np.polynomial.legendre.leggauss(n_per)
    gaps = np.concatenate([[2.0], np.geomspace(1.0, 1e-10, 41), [0.0]])  # 1 − t at the boundaries
    nodes, weights = [], []
    for a, b in zip(gaps[:-1], gaps[1:]):
        lo, hi = 1.0 - a, 1.0 - b
        nodes.append(0.5 * (hi - lo) * x + 0.5 * (hi + lo))
        weights.append(0.5 * (hi - lo) * w)
    return np.concatenate(nodes), np.concatenate(weights)


def legendre_moments(phase, l_max: int) -> np.ndarray:
    """λ_l = 2π∫ p(t) P_l(t) dt, l = 0..l_max, for a phase function p(t) (a callable)."""
    t, w = _peaked_rule()
    values = phase(t) * w * 2.0 * math.pi
    out = np.empty(l_max + 1)
    p_prev, p_cur = np.ones_like(t), t
    out[0] = values.sum()
    if l_max >= 1:
        out[1] = (values * t).sum()
    for l in range(2, l_max + 1):
        p_prev, p_cur = p_cur, ((2 * l - 1) * t * p_cur - (l - 1) * p_prev) / l
        out[l] = (values * p_cur).sum()
    return out


def legendre_series(moments, t) -> np.ndarray:
    """p(t) = Σ_l (2l + 1)/(4π)·λ_l·P_l(t): the phase function with these moments."""
    t = np.asarray(t, dtype=float)
    out = np.zeros_like(t) + moments[0] / (4 * math.pi)
    p_prev, p_cur = np.ones_like(t), t
    for l in range(1, len(moments)):
        if l >= 2:
            p_prev, p_cur = p_cur, ((2 * l - 1) * t * p_cur - (l - 1) * p_prev) / l
        out = out + (2 * l + 1) / (4 * math.pi) * moments[l] * p_cur
    return out


def delta_m(moments_to_l_plus_1: np.ndarray) -> tuple[float, np.ndarray]:
    """(f, λ̃) for moments λ_0..λ_{L+1}: the delta weight f = λ_{L+1} and the truncated moments
    λ̃_l = (λ_l − f)/(1 − f) for l ≤ L."""
    lam = np.asarray(moments_to_l_plus_1, dtype=float)
    f = float(max(lam[-1], 0.0))
    return f, (lam[:-1] - f) / (1.0 - f)


def convolve(phase, peak, theta) -> np.ndarray:
    """(p ⊛ q)(θ) = ∫ p(s·v) q(s·sun) dω_s at the angles θ (radians) between v and the sun, for two
    axially symmetric functions of the cosine (callables): the phase light takes when it is first
    forward-scattered by the peak q and then scattered by p. Quadrature: around the sun, polar
    angles ψ on sub-intervals shrinking geometrically towards 0 (q's core) with the target angle θ
    as a boundary (p's core, at ψ = θ), Gauss–Legendre inside; the azimuth β about the sun by
    Gauss–Legendre in β = π·u² (crowding at β = 0, where s meets v)."""
    theta = np.atleast_1d(np.asarray(theta, dtype=float))
    x, w = np.polynomial.legendre.leggauss(12)
    xb, wb = np.polynomial.legendre.leggauss(96)
    ub, wub = 0.5 * (xb + 1.0), 0.5 * wb
    beta, w_beta = math.pi * ub**2, 2.0 * math.pi * ub * wub * 2.0  # both halves of the azimuth
    cos_b = np.cos(beta)
    out = np.empty_like(theta)
    for i, th in enumerate(theta):
        cuts = np.unique(np.concatenate([[0.0, math.pi], np.geomspace(1e-6, math.pi, 60),
                                         th * np.array([0.5, 0.8, 0.95, 1.0, 1.05, 1.25, 2.0])]))
        cuts = cuts[(cuts >= 0) & (cuts <= math.pi)]
        lo, hi = cuts[:-1], cuts[1:]
        psi = (0.5 * (hi - lo)[:, None] * x + 0.5 * (hi + lo)[:, None]).ravel()
        w_psi = (0.5 * (hi - lo)[:, None] * w).ravel() * np.sin(psi)
        cos_g = math.cos(th) * np.cos(psi)[:, None] + math.sin(th) * np.sin(psi)[:, None] * cos_b
        out[i] = (w_psi * peak(np.cos(psi))) @ (phase(np.clip(cos_g, -1.0, 1.0)) @ w_beta)
    return out
