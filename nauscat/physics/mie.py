"""Mie-regime tools: size parameter and regimes, the anomalous diffraction approximation (ADA),
exact Lorenz–Mie extinction (through miepython, imported lazily) and two aerosol phase functions.
"""
from __future__ import annotations

import numpy as np

# Regime boundaries in the size parameter x = 2πr/λ (the seed's Figure 5 and the usual limits):
# Rayleigh theory needs x ≪ 1; "≪" is taken as one order of magnitude (the seed: a radius about ten
# times smaller than the wavelength scale, so the whole particle re-radiates in phase), x < 0.1.
RAYLEIGH_LIMIT = 0.1
# Above x ≈ 50 a sphere scatters by geometric optics (projected area, Q → 2); between the two limits
# the full Lorenz–Mie series is needed.
GEOMETRIC_LIMIT = 50.0


def size_parameter(radius, wavelength):
    """x = 2πr/λ (radius and wavelength in the same unit)."""
    return 2.0 * np.pi * np.asarray(radius, dtype=float) / np.asarray(wavelength, dtype=float)


def regime(x):
    """"rayleigh" (x < RAYLEIGH_LIMIT), "mie" (up to GEOMETRIC_LIMIT) or "geometric" (x ≥ GEOMETRIC_LIMIT).
    A scalar gives a str, an array gives an array of str of the same shape."""
    xa = np.asarray(x, dtype=float)
    out = np.where(xa < RAYLEIGH_LIMIT, "rayleigh", np.where(xa < GEOMETRIC_LIMIT, "mie", "geometric"))
    return str(out) if out.ndim == 0 else out


# Taylor coefficients of the ADA formula: Q = Σ_{k≥1} 4(−1)^(k+1)(2k+1)/(2k+2)!·p^(2k) = p²/2 − p⁴/36 + …
_SERIES = [4.0 * (-1) ** (k + 1) * (2 * k + 1) / float(np.prod(np.arange(1, 2 * k + 3))) for k in range(1, 7)]
_SERIES_BELOW = 0.1  # |p| below which the closed form loses digits to cancellation (2 − 4 + 2 …)


def ada_efficiency(x, m):
    """Anomalous-diffraction extinction efficiency of a non-absorbing sphere (van de Hulst):
    Q = 2 − (4/p)·sin p + (4/p²)·(1 − cos p),  p = 2x(m − 1), m real (relative index).
    For |p| < 0.1 the Taylor series is used (the closed form cancels to ~eps/p²)."""
    x = np.asarray(x, dtype=float)
    m = np.asarray(m)
    if np.iscomplexobj(m):
        raise ValueError("ada_efficiency is the non-absorbing ADA: pass a real refractive index")
    p = 2.0 * x * (m.astype(float) - 1.0)
    small = np.abs(p) < _SERIES_BELOW
    ps = np.where(small, 1.0, p)  # keep the closed form away from 0/0
    closed = 2.0 - 4.0 / ps * np.sin(ps) + 4.0 / ps**2 * (1.0 - np.cos(ps))
    p2 = p * p
    series = np.zeros_like(p2)
    for c in reversed(_SERIES):  # Horner in p²
        series = (series + c) * p2
    out = np.where(small, series, closed)
    return out[()] if out.ndim == 0 else out


def exact_efficiency(x, m):
    """Lorenz–Mie extinction efficiency Q_ext via miepython.efficiencies_mx(m, x).
    miepython's convention: absorbing spheres have a NEGATIVE imaginary part (m = n − ik)."""
    import miepython  # lazy: the package stays numpy-only at import time

    xa = np.asarray(x, dtype=float)
    ma = np.asarray(m)
    shape = np.broadcast(xa, ma).shape
    xb = np.broadcast_to(xa, shape).ravel()
    mb = np.broadcast_to(ma, shape).ravel()
    if mb.size and np.all(mb == mb[0]):  # one index: miepython vectorises over x
        qext = np.asarray(miepython.efficiencies_mx(mb[0], xb)[0], dtype=float)
    else:  # several indices: one call each
        qext = np.array([float(miepython.efficiencies_mx(mi, xi)[0]) for mi, xi in zip(mb, xb)], dtype=float)
    qext = qext.reshape(shape)
    return qext[()] if qext.ndim == 0 else qext


def henyey_greenstein_phase(cos_theta, g):
    """Henyey–Greenstein phase, sr⁻¹, ∫ p dΩ = 1, mean cosine g (g > 0: forward)."""
    mu = np.asarray(cos_theta, dtype=float)
    g = np.asarray(g, dtype=float)
    return (1.0 - g * g) / (4.0 * np.pi * (1.0 + g * g - 2.0 * g * mu) ** 1.5)


def cornette_shanks_phase(cos_theta, g):
    """Cornette–Shanks phase, sr⁻¹, ∫ p dΩ = 1 (g > 0: forward):
    p = 3/(8π)·(1−g²)/(2+g²)·(1+μ²)/(1+g²−2gμ)^1.5. O'Neil's getMiePhase is 4π times this,
    with g and μ both negated (his cosine points back to the camera)."""
    mu = np.asarray(cos_theta, dtype=float)
    g = np.asarray(g, dtype=float)
    return (3.0 / (8.0 * np.pi) * (1.0 - g * g) / (2.0 + g * g)
            * (1.0 + mu * mu) / (1.0 + g * g - 2.0 * g * mu) ** 1.5)
