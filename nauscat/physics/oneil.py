"""Numpy versions of pieces of O'Neil's shader math (GPU Gems 2 ch. 16), for checks."""
from __future__ import annotations

import numpy as np

from .reference import column_density


def scale(cos, scale_depth=0.25):
    """O'Neil's fitted scale(): scale_depth·exp(−0.00287 + x(0.459 + x(3.83 + x(−6.80 + x·5.25)))),
    x = 1 − cos. Fitted to the ground-level optical depth for cos ∈ [0, 1] only; below the horizon
    it is an extrapolation (it grows to 2e19 at cos = −1)."""
    x = 1.0 - np.asarray(cos, dtype=float)
    return scale_depth * np.exp(-0.00287 + x * (0.459 + x * (3.83 + x * (-6.80 + x * 5.25))))


def ground_optical_depth(cos, inner=10.0, outer=10.25, scale_depth=0.25, samples=512):
    """What scale() fits: the optical depth from the ground (r = inner) along zenith-cosine `cos`
    to the top, in units of the thickness T = outer − inner, density exp(−(r − inner)/(scale_depth·T))
    (1 at the ground). Numerically integrated (composite Gauss–Legendre).

    For cos < 0 the ray goes into the planet. As in O'Neil's CPU table (and the reference's §3.2a),
    the exponential is then CONTINUED below the ground (density > 1 there) and the ray is followed
    through the planet to the far top of the atmosphere. This is the quantity the shaders'
    extrapolated scale() stands in for; it is not a physical path."""
    thickness = outer - inner
    cos = np.asarray(cos, dtype=float)
    return column_density(inner, outer, inner, cos, scale_depth * thickness, samples=samples) / thickness


def rayleigh_phase(cos):
    """getRayleighPhase: 0.75·(1 + cos²) (= 4π × the normalised Rayleigh phase)."""
    c = np.asarray(cos, dtype=float)
    return 0.75 + 0.75 * c * c


def mie_phase(cos, g=-0.99):
    """getMiePhase with O'Neil's conventions (cos from the sample back to the camera, g < 0 forward):
    1.5·((1−g²)/(2+g²))·(1+cos²)/(1+g²−2g·cos)^1.5 (normalised to 4π)."""
    c = np.asarray(cos, dtype=float)
    return 1.5 * ((1.0 - g * g) / (2.0 + g * g)) * (1.0 + c * c) / (1.0 + g * g - 2.0 * g * c) ** 1.5
