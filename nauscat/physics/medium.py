"""The delta-M scaled medium the multiple-scattering field is solved in (physics/multiple.py): the
Mie phase truncated at degree l_max (its forward peak split off), the share of that peak on either
side of the horizon, optical depths and the sun's transmittance (tabulated), and the sun-zenith
nodes of the field's grid. Numpy only."""
from __future__ import annotations

import math

import numpy as np

from . import mie, rays, reference, sh


class Medium:
    """The delta-M scaled medium of an atmosphere at truncation degree l_max."""

    def __init__(self, atmosphere, l_max: int):
        a = atmosphere
        self.atmosphere = a
        self.l_max = l_max
        lam_m = sh.legendre_moments(lambda t: mie.cornette_shanks_phase(t, a.g), l_max + 1)
        self.f, self.mie_moments = sh.delta_m(lam_m)
        lam_r = np.zeros(l_max + 1)
        lam_r[0], lam_r[2] = 1.0, 0.1  # 2π∫p_R P_l: 1, 0, 1/10, then 0
        deg = sh.degrees(l_max)
        self.coef_r = lam_r[deg]
        self.coef_m = self.mie_moments[deg]
        self.beta_r = a.beta_rayleigh
        self.beta_ms = (1.0 - self.f) * a.beta_mie_scattering
        self.beta_me = a.beta_mie_extinction - self.f * a.beta_mie_scattering
        self.beta_o = a.ozone_absorption

    def phase_m(self, nu):
        """The truncated Mie phase p̃_M(ν) (sr⁻¹)."""
        return sh.legendre_series(self.mie_moments, nu)

    def same_side_fraction(self, delta):
        """The share of the phase's forward peak (the part delta-M moves into the transmittance,
        p − (1 − f)p̃, its positive part normalised) that stays on the same side of the horizon as a
        direction |delta| radians from it: delta-M treats that light as if it came along the
        direction itself, which holds only for the part of the peak that sees the same thing (sky or
        ground). Flat approximation of the cut: a circle of radius Θ at distance x from a line has
        acos(x/Θ)/π of itself beyond it."""
        if not hasattr(self, "_side_table"):
            theta = np.concatenate([np.geomspace(1e-6, 0.5, 1500), np.linspace(0.5, math.pi, 600)[1:]])
            a = self.atmosphere
            peak = np.maximum(mie.cornette_shanks_phase(np.cos(theta), a.g) - (1 - self.f) * self.phase_m(np.cos(theta)),
                              0.0) * 2 * math.pi * np.sin(theta)
            norm = np.trapezoid(peak, theta)
            xs = np.concatenate([[0.0], np.geomspace(1e-5, 1.0, 200)])
            beyond = [np.trapezoid(np.where(theta > x, peak * np.arccos(np.minimum(1.0, x / theta)) / math.pi, 0.0),
                                   theta) / norm if norm > 0 else 0.0 for x in xs]
            self._side_table = (xs, 1.0 - np.array(beyond))
        xs, frac = self._side_table
        return np.interp(np.abs(delta), xs, frac)

    def horizon_offset(self, r, mu_view):
        """Angle (radians) of view directions of zenith cosine mu_view above the horizon at radius r
        (negative below it)."""
        a = self.atmosphere
        mu_h = rays.horizon_mu(np.maximum(r, a.planet_radius), a.planet_radius)
        return np.arccos(np.clip(mu_h, -1.0, 1.0)) - np.arccos(np.clip(mu_view, -1.0, 1.0))

    def optical_depth(self, col_r, col_m, col_o):
        """(…, 3) scaled optical depth from the three columns."""
        return (np.asarray(col_r)[..., None] * self.beta_r + np.asarray(col_m)[..., None] * self.beta_me
                + np.asarray(col_o)[..., None] * self.beta_o)

    SUN_TABLE = (128, 256)  # (altitude, direction) nodes of the sun's optical-depth table

    def _sun_coords(self, r, mu):
        """Bruneton's transmittance-table coordinates (lut-methods.md §3.3): x_r = ρ/H and
        x_μ = (d − d_min)/(d_max − d_min), d the distance to the top along μ."""
        a = self.atmosphere
        big_h = math.sqrt(a.top_radius**2 - a.planet_radius**2)
        rho = np.sqrt(np.maximum(r * r - a.planet_radius**2, 0.0))
        d = rays.path_to_top(r, mu, a.top_radius)
        d_min, d_max = a.top_radius - r, rho + big_h
        return rho / big_h, np.clip((d - d_min) / np.maximum(d_max - d_min, 1e-300), 0.0, 1.0)

    def sun_table_transmittance(self, r, mu_s):
        """Scaled transmittance towards the sun, bilinear in a table of the optical depth over
        Bruneton's coordinates, for points that see the sun (μ_s ≥ μ_hor). Its error only reaches
        the multiple scattering (order 1 of the field)."""
        a = self.atmosphere
        n_x, n_u = self.SUN_TABLE
        if not hasattr(self, "_sun_tau"):
            big_h = math.sqrt(a.top_radius**2 - a.planet_radius**2)
            xr = np.linspace(0.0, 1.0, n_x)
            xm = np.linspace(0.0, 1.0, n_u)
            rho = big_h * xr[:, None]
            rr = np.sqrt(rho**2 + a.planet_radius**2)
            d_min, d_max = a.top_radius - rr, rho + big_h
            d = d_min + xm[None, :] * (d_max - d_min)
            with np.errstate(divide="ignore", invalid="ignore"):
                mu = np.where(d > 0, (big_h**2 - rho**2 - d * d) / (2 * rr * d), 1.0)
            mu = np.clip(mu, -1.0, 1.0)
            t = self.sun_transmittance(np.broadcast_to(rr, mu.shape).ravel(), mu.ravel(), samples=64)
            self._sun_tau = -np.log(np.maximum(t, 1e-300)).reshape(n_x, n_u, 3)
        cx, cu = self._sun_coords(r, mu_s)
        xr, ur = cx * (n_x - 1), cu * (n_u - 1)
        i = np.minimum(xr.astype(int), n_x - 2)
        j = np.minimum(ur.astype(int), n_u - 2)
        fx, fu = (xr - i)[:, None], (ur - j)[:, None]
        tab = self._sun_tau
        tau = ((tab[i, j] * (1 - fu) + tab[i, j + 1] * fu) * (1 - fx)
               + (tab[i + 1, j] * (1 - fu) + tab[i + 1, j + 1] * fu) * fx)
        return np.exp(-tau)

    def sun_transmittance(self, r, mu_s, samples=32):
        """Scaled transmittance to the top towards the sun (ignoring the planet; multiply by the
        visibility), r and mu_s flat."""
        a = self.atmosphere
        nodes, weights = reference.unit_nodes(samples)
        col_r, col_m = reference.columns(r, mu_s, a.planet_radius, a.top_radius,
                                          [a.rayleigh_scale_height, a.mie_scale_height], nodes, weights)
        col_o = rays.ozone.column(a, r, mu_s, rays.path_to_top(r, mu_s, a.top_radius)) if a.has_ozone else 0 * r
        return np.exp(-self.optical_depth(col_r, col_m, col_o))


_MEDIA: dict = {}


def medium_of(atmosphere, l_max: int) -> Medium:
    """Medium(atmosphere, l_max), kept for the atmosphere object's lifetime (its phase moments and
    forward-peak tables are built once, not on every ray chunk)."""
    key = (id(atmosphere), l_max)
    hit = _MEDIA.get(key)
    if hit is None or hit.atmosphere is not atmosphere:
        if len(_MEDIA) > 32:
            _MEDIA.clear()
        hit = _MEDIA[key] = Medium(atmosphere, l_max)
    return hit


def sun_zenith_nodes(n: int) -> np.ndarray:
    """n sun-zenith angles on [0, π], about 4× denser in the 25° around the terminator (96°) where
    the light changes fastest with the sun's height."""
    theta = np.linspace(0.0, math.pi, 4001)
    density = 1.0 + 3.0 * np.exp(-((theta - math.radians(96.0)) / math.radians(13.0)) ** 2)
    cdf = np.concatenate([[0.0], np.cumsum(0.5 * (density[1:] + density[:-1]))])
    return np.interp(np.linspace(0.0, cdf[-1], n), cdf, theta)
