"""The phase of the light Mie's forward peak scatters: the TMS correction near the sun.

Delta-M (physics/multiple.py, Medium) splits the Mie phase as p = f·q + (1 − f)·p̃: a forward peak q
(normalised to 1; here p − (1 − f)p̃ out to its first zero) that it treats as unscattered light, and
the truncated p̃ the grid carries. The TMS term (physics/truth.py) gives back the light the peak
scattered on the sun's leg or the view's leg of a single-scattering path. Nakajima and Tanaka's
form Mie-scatters that light with p itself, which is right only where p varies slowly over the
peak's width. Within a few peak widths of the sun it is wrong: for g = 0.99 (about 0.6° wide),
q ⊛ p is 0.29 p at 0.1° and 0.39 p at 0.35°. Against the Monte Carlo the TMS term made the
aureole 2–3 % too bright at 0.35° (issue 24). Here:
- light the peak scattered on the sun's leg is Mie-scattered with q ⊛ p;
- light it scattered on the view's leg with q ⊛ p − f·q ⊛ q. Near the sun the two legs line up, and
  a path the peak scattered on both would otherwise be counted twice: f²·q ⊛ q appears once in
  p ⊛ p = f²q⊛q + 2f(1 − f)q⊛p̃ + (1 − f)²p̃⊛p̃ and twice in the legs' sum;
- light the peak scattered more than once is wider still. Its bound is the envelope (within a factor
  2 in angle) of |q ⊛ q ⊛ p − q ⊛ p|, which the reference adds to its error bar.
Measured against the Monte Carlo (O'Neil's g = 0.99, sun 1° up, the ground): 0.35° from the sun
+0.2 %, +0.1 %, +0.7 % (was +3.0 %, +2.9 %, +3.6 %); 0.84°: +0.4 %, 0.0 %, −0.1 % (was +2.3 %, +1.9 %,
+1.8 %); 2°: +1.6 %, 0.0 %, +0.3 % (was +1.8 %, +0.3 %, +0.6 %), with error bars of 0.85 %, 0.86 % and 2.2 %.
The convolutions are sh.convolve's, tabulated as ratios to p on 60 angles geometric from 1e-4 to
0.5 rad and 20 beyond, once per medium.
"""
from __future__ import annotations

import math

import numpy as np

from . import mie, sh

THETA = np.concatenate([np.geomspace(1e-4, 0.5, 60), np.linspace(0.5, math.pi, 21)[1:]])
_TABLES: dict = {}


def _peak(medium):
    """The forward peak q of a delta-M medium (a callable of the cosine)."""
    g, f = medium.atmosphere.g, medium.f
    p = lambda t: mie.cornette_shanks_phase(t, g)
    if f <= 0:
        return p
    grid = np.geomspace(1e-5, math.pi, 4000)
    resid = p(np.cos(grid)) - (1.0 - f) * medium.phase_m(np.cos(grid))
    neg = np.nonzero(resid <= 0)[0]
    cut = math.cos(grid[neg[0]]) if len(neg) else -1.0
    peak = lambda t: np.where(t > cut, np.maximum(p(t) - (1.0 - f) * medium.phase_m(t), 0.0), 0.0)
    norm = float(sh.convolve(lambda t: np.ones_like(t), peak, [0.0])[0])
    return lambda t: peak(t) / norm


def _tables(medium):
    """Ratios to p of q ⊛ p, q ⊛ q ⊛ p and q ⊛ q on THETA, and the envelope of the first two's
    difference; once per medium object."""
    key = id(medium)
    hit = _TABLES.get(key)
    if hit is not None and hit[0] is medium:
        return hit[1]
    g = medium.atmosphere.g
    p = lambda t: mie.cornette_shanks_phase(t, g)
    q = _peak(medium)
    as_fn = lambda tab: (lambda t: np.interp(np.arccos(np.clip(t, -1, 1)), THETA, tab))
    p_theta = p(np.cos(THETA))
    once = sh.convolve(p, q, THETA)
    twice = sh.convolve(as_fn(once), q, THETA)
    self_q = sh.convolve(q, q, THETA)
    diff = np.abs(twice - once) / p_theta
    envelope = np.array([diff[(THETA >= 0.5 * t) & (THETA <= 2.0 * t)].max() for t in THETA])
    tables = {"once": once / p_theta, "self": self_q / p_theta, "spread": envelope}
    if len(_TABLES) > 16:
        _TABLES.clear()
    _TABLES[key] = (medium, tables)
    return tables


def _scaled(medium, name, nu):
    nu = np.asarray(nu, dtype=float)
    ratio = np.interp(np.arccos(np.clip(nu, -1, 1)), THETA, _tables(medium)[name])
    return mie.cornette_shanks_phase(nu, medium.atmosphere.g) * ratio


def phases(medium, nu):
    """(sun's leg, view's leg) Mie phases of the light the peak scattered, at cosines nu."""
    p_sun = _scaled(medium, "once", nu)
    return p_sun, p_sun - medium.f * _scaled(medium, "self", nu)


def spread(medium, nu):
    """The bound on those phases' error from light the peak scattered more than once."""
    return _scaled(medium, "spread", nu)
