"""Rayleigh scattering by particles and by air molecules (SI units: metres, m², m⁻¹).

All functions accept scalars or numpy arrays and broadcast.
"""
from __future__ import annotations

import numpy as np

# Defaults that reproduce the classic 5.802/13.558/33.100e-6 m⁻¹ (Bruneton, Hillaire) at 680/550/440 nm:
# they come from Preetham-style constants (n = 1.0003, N = 2.545e25 m⁻³, depolarisation 0.035).
DEFAULT_N = 1.0003
DEFAULT_NUMBER_DENSITY = 2.545e25  # m⁻³
DEFAULT_DEPOLARIZATION = 0.035


def king_factor(depolarization):
    """F = (6 + 3ρ)/(6 − 7ρ): the anisotropy correction for unpolarised light (ρ = ρ_n)."""
    rho = np.asarray(depolarization, dtype=float)
    return (6.0 + 3.0 * rho) / (6.0 - 7.0 * rho)


def depolarization_from_king(factor):
    """Inverse of `king_factor`: ρ = 6(F − 1)/(3 + 7F) (data are often quoted as F, not ρ)."""
    f = np.asarray(factor, dtype=float)
    return 6.0 * (f - 1.0) / (3.0 + 7.0 * f)


def particle_cross_section(diameter, wavelength, n):
    """Scattering cross-section (m²) of a small sphere, d ≪ λ, relative refractive index n:
    σ = (2π⁵/3)·d⁶/λ⁴·((n²−1)/(n²+2))² — the angular average of the seed's intensity formula."""
    d = np.asarray(diameter, dtype=float)
    lam = np.asarray(wavelength, dtype=float)
    n2 = np.asarray(n, dtype=float) ** 2
    return (2.0 * np.pi**5 / 3.0) * d**6 / lam**4 * ((n2 - 1.0) / (n2 + 2.0)) ** 2


def scattering_coefficient(wavelength, n=DEFAULT_N, number_density=DEFAULT_NUMBER_DENSITY,
                           depolarization=DEFAULT_DEPOLARIZATION):
    """Rayleigh scattering (= extinction) coefficient of a gas, m⁻¹:
    β = 8π³(n²−1)²/(3Nλ⁴)·(6+3ρ)/(6−7ρ)   (Naus & Ubachs 2000, Eq. 1, with n²+2 ≈ 3).

    n is the refractive index of the gas at that number density N (m⁻³); (n−1) ∝ N, so n and N
    must describe the same state. The defaults give 5.802e-6, 13.558e-6, 33.100e-6 m⁻¹ at
    680, 550, 440 nm to within 0.05 %."""
    lam = np.asarray(wavelength, dtype=float)
    n2m1 = np.asarray(n, dtype=float) ** 2 - 1.0
    return 8.0 * np.pi**3 * n2m1**2 / (3.0 * np.asarray(number_density, float) * lam**4) * king_factor(depolarization)


def molecular_cross_section(wavelength, n=DEFAULT_N, number_density=DEFAULT_NUMBER_DENSITY,
                            depolarization=DEFAULT_DEPOLARIZATION):
    """Per-molecule cross-section σ = β/N, m². Independent of N for a fixed (n−1)/N, as it must be."""
    return scattering_coefficient(wavelength, n, number_density, depolarization) / np.asarray(number_density, float)


def phase(cos_theta):
    """Rayleigh phase function normalised over the sphere: p = 3/(16π)·(1 + cos²θ), sr⁻¹."""
    mu = np.asarray(cos_theta, dtype=float)
    return 3.0 / (16.0 * np.pi) * (1.0 + mu * mu)
