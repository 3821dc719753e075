"""The sky's irradiance on the ground, as a table over the sun's elevation, and the hemisphere rule
that integrates it from the reference's own sky radiance (physics/truth.py builds the table).

Why a table of its own. The ground pixel reflects E_sky = ∫ L_sky(v)·μ dω, the cosine-weighted
integral of the sky radiance over the upper hemisphere at the ground point. The multiple-scattering
grid (physics/multiple.py) carries such an irradiance too, but on its coarse sun-angle nodes, in the
delta-M medium, interpolated linearly in μ_s: in twilight, where E_sky falls by a factor ~2 per
degree, that made the ground 20–30 % too bright at a sun 2–3° below the horizon and ~5× at −5°
against the sky the view rays see. Here E_sky is the integral of exactly that sky (truth.radiance of
upward rays: the exact single scattering with its whole forward peak, and the field's orders ≥ 2),
on sun-elevation nodes 1° apart through the twilight, interpolated by a monotone cubic in log E.

The hemisphere rule (in the ground point's frame: z up, the sun in the x–z plane):
- the sky: μ = u² (Gauss–Legendre in u, nodes crowding at the horizon, where the path through the
  air changes fastest) × the azimuth from the sun φ = π·v² (crowding towards the sun's side),
  mirrored (the sky is symmetric about the sun's vertical plane);
- a cap of angular radius C around the sun for the Mie forward peak (C ≈ 25(1 − g) rad, 14° for
  g = 0.99, 40° for g ≤ 0.97): polar angle ψ = C·s² from the sun, azimuth around it by midpoints;
- a smooth partition of unity w(ψ) (1 inside C/2, a cos² taper to 0 at C) hands the cap's share to
  the cap rule and the rest to the sky rule, so neither integrand has a cut.
Directions below the horizon (μ ≤ 0: those rays see the ground, not the sky) weigh nothing.
Its error is estimated as the difference to a coarser rule (about 2/3 of the nodes in each
dimension) and carried in the table's uncertainty, with the interpolation's (the monotone cubic
against the linear interpolation in log E).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

# sun elevations (degrees) of the table: 1° apart from +3.5° to −12.5° (half-degree offsets, so that
# the whole degrees the stability sweeps use fall between nodes), sparser in daylight and night
ELEVATIONS_DEG = np.array([-30.0, -25.0, -21.0, -18.0, -16.0, -14.0] + [x - 0.5 for x in range(-12, 5)]
                          + [6.0, 9.0, 13.0, 18.0, 24.0, 32.0, 42.0, 55.0, 70.0, 90.0])
RULE = 16  # the sky rule's zenith nodes (azimuth: 4/3 of them; the cap: 3/4 and 5/8)
COARSE_RULE = 11


def cap_radius(g: float) -> float:
    """Angular radius (radians) of the cap around the sun that takes the Mie forward peak; 0 for none."""
    if g <= 0.0:
        return 0.0
    return float(np.clip(25.0 * (1.0 - g), 0.12, 0.7))


def _taper(psi, cap):
    """The cap's share of each direction: 1 inside cap/2, cos² down to 0 at cap (C¹)."""
    if cap <= 0:
        return np.zeros_like(psi)
    x = np.clip((psi - 0.5 * cap) / (0.5 * cap), 0.0, 1.0)
    return np.cos(0.5 * math.pi * x) ** 2


def hemisphere_rule(elevation: float, g: float, n: int = RULE):
    """Directions (D, 3) and cosine weights (D,) (μ·dω, summing to π over the hemisphere) of the
    rule for a sun at `elevation` radians in the x–z plane (see the module docstring). Σ w·L(d) is
    the irradiance of the sky radiance L on a horizontal surface."""
    sun = np.array([math.cos(elevation), 0.0, math.sin(elevation)])
    cap = cap_radius(g)
    # the sky: μ = u², φ = π v² (from the sun's azimuth), mirrored in y
    x, w = np.polynomial.legendre.leggauss(n)
    u, wu = 0.5 * (x + 1.0), 0.5 * w
    xv, wv = np.polynomial.legendre.leggauss(max(2, (4 * n) // 3))
    v, wv = 0.5 * (xv + 1.0), 0.5 * wv
    mu, phi = np.meshgrid(u**2, math.pi * v**2, indexing="ij")
    w_sky = np.outer(2.0 * u * wu, 2.0 * math.pi * v * wv) * 2.0  # dμ dφ, both halves
    s = np.sqrt(1.0 - mu**2)
    d_sky = np.stack([s * np.cos(phi), s * np.sin(phi), mu], axis=-1).reshape(-1, 3)
    w_sky = (w_sky * mu).ravel() * (1.0 - _taper(np.arccos(np.clip(d_sky @ sun, -1, 1)), cap))
    dirs, weights = [d_sky], [w_sky]
    if cap > 0:
        xs, ws = np.polynomial.legendre.leggauss(max(2, (3 * n) // 4))
        sv, wsv = 0.5 * (xs + 1.0), 0.5 * ws
        n_b = max(2, (5 * n) // 8)
        beta = (np.arange(n_b) + 0.5) * math.pi / n_b
        psi, bb = np.meshgrid(cap * sv**2, beta, indexing="ij")
        w_cap = np.outer(2.0 * cap * sv * wsv, np.full(n_b, math.pi / n_b)) * 2.0 * np.sin(psi)
        e1 = np.array([-math.sin(elevation), 0.0, math.cos(elevation)])  # towards the zenith, ⟂ sun
        d_cap = (np.cos(psi)[..., None] * sun + np.sin(psi)[..., None]
                 * (np.cos(bb)[..., None] * e1 + np.sin(bb)[..., None] * np.array([0.0, 1.0, 0.0])))
        d_cap = d_cap.reshape(-1, 3)
        w_cap = (w_cap.ravel() * np.maximum(d_cap[:, 2], 0.0) * _taper(psi.ravel(), cap))
        dirs.append(d_cap)
        weights.append(w_cap)
    d, wt = np.concatenate(dirs), np.concatenate(weights)
    keep = (d[:, 2] > 0) & (wt > 0)
    return d[keep], wt[keep]


@dataclass
class Skylight:
    """E_sky on the ground by sun elevation: `single` from the sky's order 1, `multiple` from its
    orders ≥ 2 (both (S, 3), units of the sun's irradiance × sr⁰), `uncertainty` (S, 3) the sky's own
    error bar integrated plus the rule's error; `elevation` (S,) radians, increasing."""

    elevation: np.ndarray
    single: np.ndarray
    multiple: np.ndarray
    uncertainty: np.ndarray  # the sky's own error bar, integrated
    rule_error: np.ndarray  # |E − E_coarse rule|

    def at(self, mu_s):
        """(single, multiple, uncertainty, numerical), each (P, 3), at ground points of sun cosine
        mu_s (P,): a monotone cubic in log E over the elevation. `numerical` is this table's own
        error (the rule's, interpolated, plus the cubic's distance to the linear interpolation in
        log E); `uncertainty` adds to it the sky's error bar. Below the lowest node: 0 ± the lowest
        node's value."""
        el = np.arcsin(np.clip(np.asarray(mu_s, float), -1.0, 1.0))
        out = []
        spread = np.zeros((len(el), 3))
        for k, table in enumerate((self.single, self.multiple, self.uncertainty, self.rule_error)):
            cubic, linear = _log_interp(self.elevation, table, el)
            out.append(cubic)
            if k < 2:
                spread += np.abs(cubic - linear)
        numerical = out[3] + spread
        below = el < self.elevation[0]
        numerical[below] = (self.single[0] + self.multiple[0] + self.uncertainty[0])[None, :]
        return out[0], out[1], out[2] + numerical, numerical


def _log_interp(x, table, xi):
    """Monotone (Fritsch–Carlson) cubic and linear interpolation of log(table) (S, 3) over the
    increasing nodes x at xi; 0 below the lowest node."""
    y = np.log(np.maximum(table, 1e-300))
    h = np.diff(x)[:, None]
    d = np.diff(y, axis=0) / h
    m = np.empty_like(y)
    m[0], m[-1] = d[0], d[-1]
    w1, w2 = 2 * h[1:] + h[:-1], h[1:] + 2 * h[:-1]
    with np.errstate(divide="ignore", invalid="ignore"):
        inner = (w1 + w2) / (w1 / d[:-1] + w2 / d[1:])
    m[1:-1] = np.where(d[:-1] * d[1:] > 0, inner, 0.0)
    xc = np.clip(xi, x[0], x[-1])
    i = np.clip(np.searchsorted(x, xc) - 1, 0, len(x) - 2)
    hh = (x[i + 1] - x[i])[:, None]
    t = ((xc - x[i]) / (x[i + 1] - x[i]))[:, None]
    h00, h10, h01, h11 = 2 * t**3 - 3 * t**2 + 1, t**3 - 2 * t**2 + t, -2 * t**3 + 3 * t**2, t**3 - t**2
    cubic = h00 * y[i] + h10 * hh * m[i] + h01 * y[i + 1] + h11 * hh * m[i + 1]
    linear = (1 - t) * y[i] + t * y[i + 1]
    below = (xi < x[0])[:, None]
    zero = (table[i] <= 0) | (table[i + 1] <= 0)  # a node at zero: linear in E (no log)
    lin_e = (1 - t) * table[i] + t * table[i + 1]
    cubic = np.where(zero, lin_e, np.exp(cubic))
    linear = np.where(zero, lin_e, np.exp(linear))
    return np.where(below, 0.0, cubic), np.where(below, 0.0, linear)
