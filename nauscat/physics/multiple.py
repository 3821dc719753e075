"""Multiple scattering: scattering orders iterated on a grid of the radiance field, in double precision.

The idea is Bruneton & Neyret's (2008; Bruneton 2017): in a spherically symmetric atmosphere lit by a
distant sun, the radiance at a point depends on the point only through its radius r and the sun's
zenith cosine μ_s there, so the light field of each scattering order can be tabulated on an (r, μ_s)
grid and the next order computed from it, order by order (the scattering density J_n from the
radiance L_{n−1}, then L_n by integrating J_n along rays; lut-methods.md §3.9–3.12). What is stored
per grid point differs from Bruneton's 4D texture: not the radiance per direction but its moments
on real spherical harmonics up to degree L (physics/sh.py), because scattering acts on those
moments diagonally (Funk–Hecke): J(v) = Σ_lm [σ_R λ_l^R + σ_M λ_l^M]·L_lm·Y_lm(v). Rayleigh's phase has
moments only up to l = 2, so its J is exact from the field's first nine moments; Mie's phase is
truncated at L by delta-M (sh.delta_m), which moves its forward peak into the transmittance. The
multiple-scattering computation runs in that scaled medium (σ_M,s → (1 − f)σ_M,s, σ_e → σ_e − fσ_M,s),
and physics/truth.py puts order 1 back exactly (Nakajima & Tanaka's TMS correction).

One order, per grid point (r_i, μ_s,j):
1. rays leave the point in directions v = (μ, φ): Gauss–Legendre in μ on the three ranges
   [−1, μ_hor] (the ground), [μ_hor, 0] and [0, 1] (the horizon's discontinuity on a boundary), the
   outer two in u with μ − μ_hor ∝ u² and μ = u² so that nodes crowd at the horizon, where the
   path through the air changes fastest; midpoints in the azimuth φ ∈ [0, π] from the sun (the
   field is mirror-symmetric);
2. along each ray, to the top or the ground, Gauss–Legendre nodes on sub-intervals holding equal
   amounts of air (physics/rays.py), with the planet's shadow edges on boundaries; at every node
   J_n(y, v) is evaluated from the previous order's moments, interpolated in √altitude and μ_s
   (linearly in μ_s: the light on a surface goes as μ_s) with the isotropic moment's magnitude
   interpolated geometrically (the light falls about exponentially past the terminator; linear
   interpolation there overestimates twilight by tens of %, which the Monte Carlo showed), and
   rotated into the node's own frame (its zenith and sun);
   L_n(x, v) = Σ T(x, y)·J_n(y, v)·w + T(x, ground)·(ᾱ/π)·E_{n−1}(ground) where the ray meets the
   ground (ᾱ the ground's mean albedo; E_0 the direct sun, E_k the sky irradiance of order k);
3. the moments L_n,lm = Σ_v w_v L_n(v) Y_lm(v), and at the ground points the sky irradiance
   E_n = Σ_{μ>0} w_v L_n(v) μ.
Order 1's J is the sun's: E·T_sun·V·(σ_R p_R(ν) + σ_M p̃_M(ν)) with the exact planet shadow V and
T_sun from a table over Bruneton's transmittance coordinates (lut-methods.md §3.3).
The iteration stops after the requested orders, or (orders=None) when the newest order adds less
than `tolerance` of the accumulated field at every grid point carrying light; the ratio of the
last two orders bounds the rest as a geometric series (Field.tail_ratio).

The gather pass. The last scattering, into the view, needs the field's fine angular detail where
Mie's forward peak meets it (towards the sun near the horizon: a degree-5 truncation is 5 % off
there against the Monte Carlo). So once the orders have converged the field is recomputed once, on
finer directions and to degree gather_l (13: f = 0.05 for g = 0.8): order 1 from the sun in the
medium scaled at gather_l, orders ≥ 2 transported from the converged field (Field.gather_first,
gather_rest).

`Field.source(...)` evaluates J of any moments at any points and directions; physics/truth.py
integrates it along the view rays. Numerical error comes from the grid (interpolation, direction
and ray quadratures) and from the truncations; the reference estimates it as the difference
between two resolutions (Resolution.coarse).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from . import mie, rays, rayleigh, reference, sh
from .medium import Medium, medium_of, sun_zenith_nodes  # noqa: F401  (truth takes them from here)

_CHUNK = 1 << 16  # points per chunk when evaluating sources


@dataclass(frozen=True)
class Resolution:
    """Grid sizes.
    radii: altitude nodes (uniform in √altitude); sun: sun-zenith nodes on [0, π] (denser around
    the terminator); zenith: Gauss nodes in each of the three μ ranges; azimuth: nodes on [0, π];
    intervals × nodes: quadrature along the grid's rays; l_max: spherical-harmonic degree of the
    transport (≥ 2). The gather pass (the last scattering, into the view): gather_l its degree,
    gather_zenith × gather_azimuth its directions. view_intervals × view_nodes along view rays."""

    radii: int = 14
    sun: int = 28
    zenith: int = 7
    azimuth: int = 3
    intervals: int = 5
    nodes: int = 4
    l_max: int = 5
    gather_l: int = 13
    gather_zenith: int = 8
    gather_azimuth: int = 9
    view_intervals: int = 4
    view_nodes: int = 4

    def __post_init__(self):
        if (self.l_max < 2 or self.gather_l < self.l_max or self.radii < 3 or self.sun < 4
                or min(self.zenith, self.azimuth, self.nodes, self.gather_zenith, self.gather_azimuth,
                       self.view_nodes, self.view_intervals) < 1 or self.intervals < 3):
            raise ValueError(f"resolution too small or inconsistent: {self}")

    def coarse(self) -> "Resolution":
        """The error estimate's second grid: every size a step smaller (about 3/4; degrees −1 in the
        transport and −3 in the gather)."""
        def k(n, least):
            return max(least, int(round(n * 0.75)))
        l_max = max(2, self.l_max - 1)
        return Resolution(radii=k(self.radii, 3), sun=k(self.sun, 4), zenith=k(self.zenith, 2),
                          azimuth=k(self.azimuth, 3), intervals=k(self.intervals, 3), nodes=k(self.nodes, 2),
                          l_max=l_max, gather_l=max(l_max, self.gather_l - 3), gather_zenith=k(self.gather_zenith, 2),
                          gather_azimuth=k(self.gather_azimuth, 3), view_intervals=k(self.view_intervals, 2),
                          view_nodes=k(self.view_nodes, 2))


def _direction_rule(r, planet_radius, n_mu, n_phi):
    """Directions from radius r: μ (D,), φ (D,), weights (D,) (solid angle, summing to 4π).

    μ: Gauss–Legendre on [−1, μ_hor] (towards the ground), [μ_hor, 0] and [0, 1] (the sky), the
    outer two in u with μ = μ_hor − (1 + μ_hor)u² and μ = u², crowding the nodes at the horizon,
    where the path through the air (and so the radiance) changes fastest: near-horizontal sky
    radiance grows like 1/μ until the path saturates, which u² turns into a smooth integrand."""
    x, w = np.polynomial.legendre.leggauss(n_mu)
    u, wu = 0.5 * (x + 1.0), 0.5 * w  # on [0, 1]
    mu_h = float(rays.horizon_mu(r, planet_radius))
    ground = mu_h - (1.0 + mu_h) * u**2
    w_ground = 2.0 * u * (1.0 + mu_h) * wu
    middle = mu_h * (1.0 - u)
    w_middle = -mu_h * wu
    sky = u**2
    w_sky = 2.0 * u * wu
    mu = np.concatenate([ground, middle, sky])
    wmu = np.concatenate([w_ground, w_middle, w_sky])
    phi = (np.arange(n_phi) + 0.5) * math.pi / n_phi
    mu_g, phi_g = np.meshgrid(mu, phi, indexing="ij")
    weight = (wmu[:, None] * np.full(n_phi, 2.0 * math.pi / n_phi)).ravel()
    return mu_g.ravel(), phi_g.ravel(), weight


def local_frame(up, sun, v):
    """Components of unit directions v in the frame of points with unit zenith `up` and the sun
    `sun` (all (P, 3)): (v·x', |v·y'|, v·up) with x' the sun's horizontal direction, and μ_s."""
    mu = np.einsum("ij,ij->i", v, up)
    mu_s = np.einsum("ij,ij->i", sun, up)
    xs = sun - mu_s[:, None] * up
    n = np.linalg.norm(xs, axis=1)
    alt = v - mu[:, None] * up  # sun at the zenith/nadir: any horizontal axis serves (m > 0 vanish)
    use = n < 1e-9
    xs = np.where(use[:, None], alt, xs)
    n = np.where(use, np.linalg.norm(alt, axis=1), n)
    xs = xs / np.where(n > 0, n, 1.0)[:, None]
    vx = np.einsum("ij,ij->i", v, xs)
    vy = np.sqrt(np.maximum(1.0 - mu * mu - vx * vx, 0.0))
    return vx, vy, mu, mu_s


@dataclass
class Moments:
    """SH moments of one or more radiance fields on the grid, and how scattering acts on them:
    table (radii·sun, K, coefficients, 3); coef_r, coef_m the Rayleigh and (truncated) Mie λ_l per
    coefficient; beta_ms the scaled Mie scattering coefficient."""

    table: np.ndarray
    l_max: int
    coef_r: np.ndarray
    coef_m: np.ndarray
    beta_ms: np.ndarray
    table32: np.ndarray | None = None  # the table in float32 for the gathers (J is a sum of ~20
    # terms of one sign-varying series: float32's 6e-8 relative rounding stays below 1e-6 of J)

    sun_x: np.ndarray | None = None  # −cos θ_s of the sun nodes (increasing), for the magnitude's spline
    log_iso: np.ndarray | None = None  # log of the isotropic moment (nodes, K, 3)
    log_slope: np.ndarray | None = None  # its monotone (Fritsch–Carlson) slope along sun_x

    def __post_init__(self):
        if self.table32 is None:
            self.table32 = self.table.reshape(self.table.shape[0], -1).astype(np.float32)
        if self.log_iso is None and self.sun_x is not None:
            iso = self.table[:, :, 0, :]
            # floor 1e-30 of the brightest: the night side's exact zeros stay finite and far below
            self.log_iso = np.log(np.maximum(iso, 1e-300 + 1e-30 * np.abs(iso).max()))
            n_s = len(self.sun_x)
            y = self.log_iso.reshape(-1, n_s, *self.log_iso.shape[1:])
            self.log_slope = _monotone_slopes(self.sun_x, y).reshape(self.log_iso.shape)

    @classmethod
    def of(cls, tables, medium, sun_x=None) -> "Moments":
        st = np.stack(tables, axis=0)  # (K, radii, sun, C, 3)
        k, n_r, n_s, c, _ = st.shape
        flat = np.ascontiguousarray(st.transpose(1, 2, 0, 3, 4).reshape(n_r * n_s, k, c, 3))
        return cls(flat, medium.l_max, medium.coef_r, medium.coef_m, medium.beta_ms, sun_x=sun_x)


def _monotone_slopes(x, y):
    """Fritsch–Carlson slopes of y (rows, n, ...) over the increasing nodes x (n,): the monotone
    cubic Hermite spline through them overshoots nowhere (no ringing at the terminator's cliff)."""
    h = np.diff(x).reshape(1, -1, *([1] * (y.ndim - 2)))
    d = np.diff(y, axis=1) / h
    m = np.empty_like(y)
    m[:, 0], m[:, -1] = d[:, 0], d[:, -1]
    d0, d1, h0, h1 = d[:, :-1], d[:, 1:], h[:, :-1], h[:, 1:]
    w1, w2 = 2 * h1 + h0, h1 + 2 * h0
    with np.errstate(divide="ignore", invalid="ignore"):
        inner = (w1 + w2) / (w1 / d0 + w2 / d1)
    m[:, 1:-1] = np.where(d0 * d1 > 0, inner, 0.0)
    return m


@dataclass
class Field:
    """The multiply scattered light field.

    moments[n−1]: SH moments (radii, sun, coefficients, 3) of the radiance of order n in the
    transport medium (degree l_max); ground_irradiance[n−1]: (sun, 3) the sky irradiance of order n
    on the ground; gather: moments of degree gather_l of the order-1 field and of the rest (orders
    ≥ 2), recomputed once with finer directions for the last scattering into the view."""

    resolution: Resolution
    x_nodes: np.ndarray  # √(altitude/thickness) of the altitude nodes
    theta_nodes: np.ndarray  # sun zenith angles
    moments: list = field(default_factory=list)
    ground_irradiance: list = field(default_factory=list)
    gather_first: np.ndarray | None = None
    gather_rest: np.ndarray | None = None
    converged: bool = False
    tail_ratio: np.ndarray | None = None  # (3,) largest ratio of the last two orders' fields

    @property
    def orders(self) -> int:
        """Orders of the radiance field computed (1..orders); the sky then has orders up to orders + 1."""
        return len(self.moments)

    def medium(self, atmosphere, gather=False) -> Medium:
        return medium_of(atmosphere, self.resolution.gather_l if gather else self.resolution.l_max)

    def transport_moments(self, atmosphere, groups) -> Moments:
        """Moments of sums of transport orders (groups of 1-based orders)."""
        return Moments.of([sum(self.moments[n - 1] for n in g) for g in groups], self.medium(atmosphere),
                          -np.cos(self.theta_nodes))

    def gather_moments(self, atmosphere) -> Moments:
        """[order-1 field, orders ≥ 2] at the gather degree."""
        parts = [self.gather_first] + ([self.gather_rest] if self.gather_rest is not None else [])
        return Moments.of(parts, self.medium(atmosphere, gather=True), -np.cos(self.theta_nodes))

    def ground_stack(self, groups) -> np.ndarray:
        """Sky irradiance on the ground of sums of orders: (sun, K, 3)."""
        return np.stack([sum(self.ground_irradiance[n - 1] for n in g) for g in groups], axis=1)

    # --- interpolation -----------------------------------------------------------------------
    def corners(self, atmosphere, r, mu_s):
        """Bilinear corners (P, 4) and weights (P, 4) in (√altitude, sun zenith angle)."""
        a = atmosphere
        x = np.sqrt(np.clip((r - a.planet_radius) / a.thickness, 0.0, 1.0))
        n_r, n_s = len(self.x_nodes), len(self.theta_nodes)
        u = x * (n_r - 1)
        i_r = np.minimum(np.floor(u), n_r - 2).astype(int)
        f_r = u - i_r
        i_s, f_s = self._sun_cell(mu_s)
        flat = i_r * n_s + i_s
        idx = np.stack([flat, flat + 1, flat + n_s, flat + n_s + 1], axis=1)
        wts = np.stack([(1 - f_r) * (1 - f_s), (1 - f_r) * f_s, f_r * (1 - f_s), f_r * f_s], axis=1)
        return idx, wts

    def _sun_cell(self, mu_s):
        """The sun-angle cell of each μ_s, and the weight of its upper node, linear in μ_s: the light
        the sun puts on a surface goes as μ_s, which linear interpolation in μ_s keeps exactly (in
        the angle it would undershoot everywhere, by ~Δθ²/8, and lose energy)."""
        mu_s = np.clip(mu_s, -1.0, 1.0)
        th = np.arccos(mu_s)
        n_s = len(self.theta_nodes)
        i_s = np.clip(np.searchsorted(self.theta_nodes, th) - 1, 0, n_s - 2)
        c0, c1 = np.cos(self.theta_nodes[i_s]), np.cos(self.theta_nodes[i_s + 1])
        return i_s, np.clip((c0 - mu_s) / (c0 - c1), 0.0, 1.0)

    def source(self, atmosphere, moments: Moments, r, mu_s, vx, vy, vz, rho_r, rho_m, basis=None, corners=None):
        """J of each field in `moments` (P, K, 3) at points of radius r and sun cosine mu_s, in the
        directions (vx, vy, vz) of their local frames, with densities rho_r, rho_m there."""
        a = atmosphere
        idx, wts = corners if corners is not None else self.corners(a, r, mu_s)
        n, k, c, _ = moments.table.shape
        flat = moments.table32
        w32 = wts.astype(np.float32)
        g = np.take(flat, idx[:, 0], axis=0)
        g *= w32[:, 0, None]
        for q in range(1, 4):
            part = np.take(flat, idx[:, q], axis=0)
            part *= w32[:, q, None]
            g += part
        g = g.reshape(len(r), k, c, 3)
        if moments.log_iso is not None:
            # the magnitude by a monotone cubic in log along μ_s (the light falls about exponentially
            # past the terminator and curves gently in daylight: linear interpolation overestimates
            # the first, geometric the second), linearly in log across radii; the shape (moments over
            # the isotropic one) linearly
            iso_lin = g[:, :, 0, :].astype(float)
            f_s = (wts[:, 1] + wts[:, 3])[:, None, None]
            f_r = (wts[:, 2] + wts[:, 3])[:, None, None]
            i_s = idx[:, 0] % len(moments.sun_x)
            h = (moments.sun_x[i_s + 1] - moments.sun_x[i_s])[:, None, None]
            h00, h10 = 2 * f_s**3 - 3 * f_s**2 + 1, f_s**3 - 2 * f_s**2 + f_s
            h01, h11 = -2 * f_s**3 + 3 * f_s**2, f_s**3 - f_s**2
            ly, ls = moments.log_iso, moments.log_slope
            row = [h00 * ly[idx[:, 2 * q]] + h10 * h * ls[idx[:, 2 * q]] + h01 * ly[idx[:, 2 * q + 1]]
                   + h11 * h * ls[idx[:, 2 * q + 1]] for q in (0, 1)]
            iso_log = np.exp((1 - f_r) * row[0] + f_r * row[1])
            with np.errstate(divide="ignore", invalid="ignore"):
                scale = np.where(iso_lin > 0, iso_log / np.where(iso_lin > 0, iso_lin, 1.0), 0.0)
            g = g * scale[:, :, None, :].astype(np.float32)
        y = (sh.basis(vx, vy, vz, moments.l_max) if basis is None else basis).astype(np.float32)  # (P, C)
        nz = np.nonzero(moments.coef_r)[0]  # Rayleigh: l = 0 and l = 2 only
        a_r = (y[:, nz] * moments.coef_r[nz].astype(np.float32))[:, None, None, :]
        a_m = (y * moments.coef_m.astype(np.float32))[:, None, None, :]
        j_r = np.matmul(a_r, g[:, :, nz, :])[:, :, 0, :].astype(float)
        j_m = np.matmul(a_m, g)[:, :, 0, :].astype(float)
        return rho_r[:, None, None] * a.beta_rayleigh * j_r + rho_m[:, None, None] * moments.beta_ms * j_m

    def ground_at(self, stacked_ground, mu_s):
        """Interpolated sky irradiance of a ground stack (P, K, 3) at ground points of sun cosine mu_s."""
        i_s, f = self._sun_cell(mu_s)
        f = f[:, None, None]
        return stacked_ground[i_s] * (1 - f) + stacked_ground[i_s + 1] * f


class _GridRays:
    """Rays from grid points (the radius rows `rows`, every sun angle) in the directions of a
    (zenith × azimuth) rule, with their order-independent quadrature: geometry, scaled
    transmittance, the SH basis of degree l_steps at the nodes, the sun (order 1)."""

    def __init__(self, atmosphere, medium, res: Resolution, x_nodes, theta_nodes, rows, zenith, azimuth,
                 l_steps, l_dirs):
        a = atmosphere
        self.n_s = len(theta_nodes)
        self.rows = np.asarray(rows)
        radii = a.planet_radius + a.thickness * x_nodes[self.rows] ** 2
        per_r = [_direction_rule(r, a.planet_radius, zenith, azimuth) for r in radii]
        self.n_dir = len(per_r[0][0])
        ir, js, kd = np.meshgrid(np.arange(len(radii)), np.arange(self.n_s), np.arange(self.n_dir), indexing="ij")
        ir, js, kd = ir.ravel(), js.ravel(), kd.ravel()
        mu = np.stack([p[0] for p in per_r])[ir, kd]
        phi = np.stack([p[1] for p in per_r])[ir, kd]
        self.dir_weight = np.stack([p[2] for p in per_r])  # (rows, n_dir)
        self.dir_mu = np.stack([p[0] for p in per_r])
        self.dir_basis = np.stack([sh.basis(np.sqrt(1 - p[0] ** 2) * np.cos(p[1]),
                                            np.sqrt(1 - p[0] ** 2) * np.sin(p[1]), p[0], l_dirs) for p in per_r])
        r0 = radii[ir]
        th = theta_nodes[js]
        sin_t = np.sqrt(np.maximum(1 - mu * mu, 0.0))
        v = np.stack([sin_t * np.cos(phi), sin_t * np.sin(phi), mu], axis=1)
        sun = np.stack([np.sin(th), np.zeros_like(th), np.cos(th)], axis=1)
        origin = np.stack([np.zeros_like(r0), np.zeros_like(r0), r0], axis=1)
        hits, d_ground = rays.ground_hit(r0, mu, a.planet_radius)
        length = np.where(hits, d_ground, rays.path_to_top(r0, mu, a.top_radius))
        shadow = rays.shadow_interval(origin, v, sun, a.planet_radius)
        q = rays.RayNodes(a, r0, mu, length, res.intervals, res.nodes, shadow=shadow)
        shape = q.t.shape
        t = q.t.reshape(len(r0), -1)
        pos = origin[:, None, :] + t[..., None] * v[:, None, :]
        rr = q.r.reshape(len(r0), -1)
        up = pos / np.where(rr > 0, rr, 1.0)[..., None]
        flat = lambda arr: np.broadcast_to(arr[:, None, :], pos.shape).reshape(-1, 3)
        vx, vy, vz, mu_s = local_frame(up.reshape(-1, 3), flat(sun), flat(v))
        self.r, self.mu_s = rr.ravel(), mu_s
        self.vx, self.vy, self.vz = vx, vy, vz
        self.basis = sh.basis(vx, vy, vz, l_steps).astype(np.float32)  # order-independent: computed once
        self.rho_r = a.density_rayleigh(self.r)
        self.rho_m = a.density_mie(self.r)
        # (the ozone tent by the same quadrature: its kinks cost ~1e-4 of the ozone's optical depth,
        # which reaches only the multiple scattering)
        rho_o = a.density_ozone(q.r) if a.has_ozone else np.zeros(shape)
        tau = medium.optical_depth(q.integrate_cumulative(a.density_rayleigh(q.r)),
                                   q.integrate_cumulative(a.density_mie(q.r)), q.integrate_cumulative(rho_o))
        self.wt = (np.exp(-tau) * q.weight[..., None]).reshape(-1, 3)  # transmittance × weight
        self.steps = int(np.prod(shape[1:]))
        self._ground_and_sun(a, medium, q, rho_o, hits, length, r0, th, v, sun)

    def _ground_and_sun(self, a, medium, q, rho_o, hits, length, r0, th, v, sun) -> None:
        """Where each ray ends on the ground (its transmittance, the sun's height there, the direct sun
        on it) and the order-1 source at every node."""
        # the ground: where each ray ends on it, its transmittance and the sun's height there
        tau_d = medium.optical_depth(q.total(a.density_rayleigh(q.r)), q.total(a.density_mie(q.r)), q.total(rho_o))
        nu = np.einsum("ij,ij->i", v, sun)
        self.hits = hits
        self.ground_t = np.where(hits[:, None], np.exp(-tau_d), 0.0)
        self.ground_mu_s = np.where(hits, np.clip((r0 * np.cos(th) + np.where(hits, length, 0) * nu)
                                                  / a.planet_radius, -1, 1), 0.0)
        # order 1: the sun seen from every node (scaled transmittance, exact shadow)
        vis = rays.sun_visible(self.r, self.mu_s, a.planet_radius)
        t_sun = np.zeros((len(self.r), 3))
        t_sun[vis] = medium.sun_table_transmittance(self.r[vis], self.mu_s[vis])
        nu_p = np.repeat(nu, self.steps)
        self.j1 = a.sun_irradiance * t_sun * (self.rho_r[:, None] * a.beta_rayleigh * rayleigh.phase(nu_p)[:, None]
                                              + self.rho_m[:, None] * medium.beta_ms * medium.phase_m(nu_p)[:, None])
        lit = hits & (self.ground_mu_s > 0)
        self.direct = np.zeros((len(r0), 3))  # direct sun on the ground where each ray lands
        self.direct[lit] = (a.sun_irradiance * medium.sun_table_transmittance(np.full(lit.sum(), a.planet_radius),
                                                                              self.ground_mu_s[lit])
                            * self.ground_mu_s[lit][:, None])

    def transport(self, fld: Field, atmosphere, moments: Moments | None, ground_light):
        """Radiance (rows, sun, dirs, 3) along every ray: J of `moments` (None: the sun) integrated,
        plus the ground's (mean albedo) reflection of ground_light (rays, 3)."""
        if moments is None:
            src = self.j1
        else:
            src = np.empty((len(self.r), 3))
            for i in range(0, len(self.r), _CHUNK):
                sl = slice(i, i + _CHUNK)
                src[sl] = fld.source(atmosphere, moments, self.r[sl], self.mu_s[sl], self.vx[sl], self.vy[sl],
                                     self.vz[sl], self.rho_r[sl], self.rho_m[sl], basis=self.basis[sl])[:, 0]
        radiance = (src * self.wt).reshape(-1, self.steps, 3).sum(axis=1)
        radiance += self.ground_t * atmosphere.mean_albedo / math.pi * ground_light
        return radiance.reshape(len(self.rows), self.n_s, self.n_dir, 3)

    def project(self, radiance):
        """SH moments (rows, sun, C, 3) of radiance (rows, sun, dirs, 3)."""
        return np.einsum("rd,rdc,rsdh->rsch", self.dir_weight, self.dir_basis, radiance)

    def ground_row_irradiance(self, radiance):
        """Sky irradiance (sun, 3) at the ground points, from the radiance of the ground row (row 0)."""
        up = self.dir_mu[0] > 0
        return np.einsum("d,sdh->sh", (self.dir_weight[0] * self.dir_mu[0])[up], radiance[0][:, up])


def solve(atmosphere, resolution: Resolution | None = None, orders: int | None = None, tolerance: float = 1e-3,
          max_orders: int = 60, progress=None, gather: bool = True) -> Field:
    """Iterate scattering orders on the grid. orders = N computes the field of orders 1..N−1 (all the
    sky needs for orders ≤ N); orders=None iterates until the newest order adds less than
    `tolerance` of the accumulated field everywhere there is light (at most max_orders). Then the
    gather pass (gather=True) recomputes the field at degree gather_l with finer directions.
    progress(done, total) is called after each order (total is max_orders for orders=None)."""
    a = atmosphere
    res = resolution or Resolution()
    med = Medium(a, res.l_max)
    x_nodes = np.linspace(0.0, 1.0, res.radii)
    theta_nodes = sun_zenith_nodes(res.sun)
    out = Field(res, x_nodes, theta_nodes)
    needed = (max_orders if orders is None else orders) - 1
    if needed <= 0 or not np.any(a.beta_rayleigh + a.beta_mie_scattering > 0):
        out.converged = True
        return out
    g = _GridRays(a, med, res, x_nodes, theta_nodes, np.arange(res.radii), res.zenith, res.azimuth,
                  res.l_max, res.l_max)
    ground_light = g.direct  # irradiance reaching each ray's ground point, order n − 1
    total = None
    for n in range(1, needed + 1):
        radiance = g.transport(out, a, None if n == 1 else out.transport_moments(a, [[n - 1]]), ground_light)
        moments = g.project(radiance)
        e_sky = g.ground_row_irradiance(radiance)
        out.moments.append(moments)
        out.ground_irradiance.append(e_sky)
        ground_light = out.ground_at(e_sky[:, None, :], g.ground_mu_s)[:, 0]
        total = moments if total is None else total + moments
        if n >= 2:
            out.tail_ratio = _step_ratio(out.moments[-1], out.moments[-2], total)
        if progress:
            progress(n, needed)
        if orders is None and n >= 2 and np.all(_order_ratio(moments, total) < tolerance):
            out.converged = True
            break
    if orders is not None:
        out.converged = True
    del g
    if gather:
        _gather(out, a)
    return out


def _gather(out: Field, atmosphere):
    """The last scattering's field at degree gather_l: the order-1 field from the sun in the medium
    scaled at gather_l, and orders ≥ 2 transported from the converged transport field, both on the
    finer gather directions; one radius row at a time (bounded memory)."""
    a = atmosphere
    res = out.resolution
    med = out.medium(a, gather=True)
    n_f = out.orders
    rest = out.transport_moments(a, [list(range(1, n_f))]) if n_f >= 2 else None
    first_rows, rest_rows = [], []
    ground_rest = out.ground_stack([list(range(1, n_f))]) if n_f >= 2 else None
    for row in range(res.radii):
        g = _GridRays(a, med, res, out.x_nodes, out.theta_nodes, [row], res.gather_zenith, res.gather_azimuth,
                      res.l_max, res.gather_l)
        first_rows.append(g.project(g.transport(out, a, None, g.direct))[0])
        if rest is not None:
            light = out.ground_at(ground_rest, g.ground_mu_s)[:, 0]
            rest_rows.append(g.project(g.transport(out, a, rest, light))[0])
    out.gather_first = np.stack(first_rows)
    out.gather_rest = np.stack(rest_rows) if rest_rows else None


def _order_ratio(newest, total):
    """Largest share of the newest order in the accumulated field (isotropic moment), per channel,
    over the grid points whose light is above 1e-9 of the brightest."""
    iso_new, iso_tot = newest[..., 0, :], total[..., 0, :]
    keep = iso_tot > 1e-9 * iso_tot.max(axis=(0, 1))
    with np.errstate(divide="ignore", invalid="ignore"):
        r = np.where(keep, np.abs(iso_new) / np.where(keep, iso_tot, 1.0), 0.0)
    return r.max(axis=(0, 1))


def _step_ratio(last, before, total):
    """Largest ratio of the last order to the one before (isotropic moment) where there is light."""
    iso_l, iso_b, iso_t = last[..., 0, :], before[..., 0, :], total[..., 0, :]
    keep = (iso_t > 1e-6 * iso_t.max(axis=(0, 1))) & (iso_b > 0)
    with np.errstate(divide="ignore", invalid="ignore"):
        r = np.where(keep, iso_l / np.where(keep, iso_b, 1.0), 0.0)
    return r.max(axis=(0, 1))
