"""Atmosphere descriptions: one length unit per preset, exponential density profiles."""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np


def _vec3(value) -> np.ndarray:
    arr = np.array(np.broadcast_to(np.asarray(value, dtype=float), (3,)))
    arr.setflags(write=False)  # the dataclass is frozen: its arrays must be too
    return arr


@dataclass(frozen=True, eq=False)
class Atmosphere:
    """A spherical planet with an exponential Rayleigh and an exponential Mie species.

    Lengths (radii, scale heights) are in `length_unit`; coefficients are per `length_unit`.
    Rayleigh scattering = extinction (no absorption). `g` is the Mie asymmetry in the usual
    convention (g > 0 scatters forward) for the Cornette–Shanks phase. `sun_irradiance` is the
    irradiance E at the top of the atmosphere, so radiance = E·∫β·ρ·p·T ds. `wavelengths` are in
    metres. Densities are normalised to 1 at `planet_radius` and continue (above 1) below it.
    Arrays are read-only; equality compares values.
    """

    planet_radius: float
    top_radius: float
    rayleigh_scale_height: float
    mie_scale_height: float
    beta_rayleigh: np.ndarray
    beta_mie_scattering: np.ndarray
    beta_mie_extinction: np.ndarray
    g: float
    sun_irradiance: np.ndarray
    wavelengths: np.ndarray
    length_unit: str = "m"
    name: str = ""

    def __post_init__(self):
        for f in ("beta_rayleigh", "beta_mie_scattering", "beta_mie_extinction", "sun_irradiance", "wavelengths"):
            object.__setattr__(self, f, _vec3(getattr(self, f)))
        for f in ("planet_radius", "top_radius", "rayleigh_scale_height", "mie_scale_height", "g"):
            object.__setattr__(self, f, float(getattr(self, f)))
        if not 0 < self.planet_radius < self.top_radius:
            raise ValueError("need 0 < planet_radius < top_radius")
        if self.rayleigh_scale_height <= 0 or self.mie_scale_height <= 0:
            raise ValueError("scale heights must be positive")

    def __eq__(self, other):
        if type(other) is not type(self):
            return NotImplemented
        return all(np.array_equal(getattr(self, f.name), getattr(other, f.name)) for f in dataclasses.fields(self))

    __hash__ = None  # mutable-looking numpy fields: equality by value, so no hash

    def replace(self, **changes) -> "Atmosphere":
        """A copy with some fields changed (dataclasses.replace)."""
        return dataclasses.replace(self, **changes)

    @property
    def thickness(self) -> float:
        return self.top_radius - self.planet_radius

    # --- profiles -------------------------------------------------------------------------------
    def density_rayleigh(self, r):
        """exp(−(r − planet_radius)/H_R): 1 at the ground."""
        return np.exp(-(np.asarray(r, dtype=float) - self.planet_radius) / self.rayleigh_scale_height)

    def density_mie(self, r):
        """exp(−(r − planet_radius)/H_M): 1 at the ground."""
        return np.exp(-(np.asarray(r, dtype=float) - self.planet_radius) / self.mie_scale_height)

    def extinction(self, r):
        """Extinction coefficient, shape r.shape + (3,), per length unit: β_R·ρ_R + β_M,ext·ρ_M."""
        r = np.asarray(r, dtype=float)
        return (self.density_rayleigh(r)[..., None] * self.beta_rayleigh
                + self.density_mie(r)[..., None] * self.beta_mie_extinction)

    # --- presets ------------------------------------------------------------------------------
    @classmethod
    def oneil(cls, inner=10.0, outer=10.25, scale_depth=0.25, kr=0.0025, km=0.0010, esun=20.0, g=0.99,
              wavelengths_um=(0.650, 0.570, 0.475)) -> "Atmosphere":
        """O'Neil's GPU Gems 2 demo, in planet units (inner radius 10).

        O'Neil's shaders compute, per channel,
            ESun·(Kr/λ⁴·F_R(θ) + Km·F_M(θ)) · Σ_i ρ_i·exp(−τ_i)·Δs/T,
            τ = 4π(Kr/λ⁴ + Km)·∫ρ ds/T,   ρ(r) = exp(−(r − inner)/(scale_depth·T)),
        with T = outer − inner, λ in µm, F_R = 0.75(1 + cos²θ) and F_M the Cornette–Shanks phase
        normalised to 4π. Writing F = 4π·p with p normalised to 1 over the sphere, this is exactly
        the physical single-scattering integral
            E·∫(β_R ρ p_R + β_M,sca ρ p_M)·T_view·T_sun ds
        with β_R = 4π·Kr/λ⁴/T, β_M,sca = β_M,ext = 4π·Km/T (per planet unit) and E = ESun. Both
        species share the scale height scale_depth·T: the shaders use the Rayleigh scale depth for
        Mie too (the application's Mie scale depth 0.1 feeds only the CPU table).
        g is in the usual convention: O'Neil's uniform is −0.99 with his reversed cosine (it
        points from the sample back to the camera), which is the same function as +0.99 here.
        """
        thickness = outer - inner
        lam_um = np.asarray(wavelengths_um, dtype=float)
        beta_r = 4.0 * np.pi * kr / lam_um**4 / thickness
        beta_m = np.full(3, 4.0 * np.pi * km / thickness)
        h = scale_depth * thickness
        return cls(planet_radius=inner, top_radius=outer, rayleigh_scale_height=h, mie_scale_height=h,
                   beta_rayleigh=beta_r, beta_mie_scattering=beta_m, beta_mie_extinction=beta_m, g=g,
                   sun_irradiance=np.full(3, float(esun)), wavelengths=lam_um * 1e-6, length_unit="planet unit",
                   name="oneil")

    @classmethod
    def earth(cls) -> "Atmosphere":
        """Bruneton 2017 (precomputed_atmospheric_scattering demo) Earth, in metres, without ozone:
        radii 6 360 / 6 420 km; β_R = 1.24062e-6·λ[µm]⁻⁴ m⁻¹ at 680/550/440 nm, H_R 8 km;
        Mie H 1.2 km, extinction 4.44e-6 m⁻¹, scattering 3.996e-6 m⁻¹ (albedo 0.9), g 0.8;
        ASTM G-173 sun irradiance at those wavelengths, W m⁻² nm⁻¹ (radiance in W m⁻² sr⁻¹ nm⁻¹)."""
        lam = np.array([680e-9, 550e-9, 440e-9])
        return cls(planet_radius=6_360_000.0, top_radius=6_420_000.0, rayleigh_scale_height=8000.0,
                   mie_scale_height=1200.0, beta_rayleigh=1.24062e-6 * (lam * 1e6) ** -4.0,
                   beta_mie_scattering=np.full(3, 3.996e-6), beta_mie_extinction=np.full(3, 4.44e-6), g=0.8,
                   sun_irradiance=np.array([1.474, 1.8504, 1.91198]), wavelengths=lam, length_unit="m",
                   name="earth")
