"""Brute-force single scattering: the numerical reference the O'Neil ports are checked against.

Model. Radiance along a view ray (planet centred at the origin of coordinates, sun at infinity):

    L = E · ∫ [β_R ρ_R(r) p_R(μ) + β_M,sca ρ_M(r) p_M(μ)] · exp(−τ_view(s) − τ_sun(s)) · V(s) ds

over the part of the ray inside the atmosphere (from the camera, or from the entry point when the
camera is outside), stopping at the ground (no ground reflection). μ = view·sun is constant along
the ray; p_R is the Rayleigh phase and p_M the Cornette–Shanks phase, both normalised to 1 over the
sphere; τ are optical depths with extinction β_R ρ_R + β_M,ext ρ_M + β_O ρ_O (the ozone tent's column
is integrated in closed form, physics/ozone.py, so its kinks cost no accuracy); V = 0 where the sun ray
hits the planet (hard planet shadow). Rays that miss the atmosphere give 0. Multiple scattering and
the ground are in `truth.radiance` (physics/truth.py).

Integration scheme. Every line integral uses composite Gauss–Legendre quadrature with 8 nodes per
sub-interval (`NODES_PER_INTERVAL`); `samples` is rounded up to a multiple of 8.
- Sun rays (and `optical_depth`, `transmittance`): the path from the point to the top of the
  atmosphere is cut into equal sub-intervals. The density is analytic along any path that stays
  above the ground (exp of a smooth function, no kinks, even through the tangent point of a
  descending ray), so Gauss–Legendre converges spectrally; 8 sub-intervals keep each one below
  ~6 e-folds even for Earth's 1.2 km Mie layer seen vertically.
- View rays: the segment is cut into equal sub-intervals, then the two sub-interval boundaries
  nearest to where the ray enters and leaves the planet's shadow cylinder are moved exactly onto
  those points, so the only discontinuity of the integrand (the shadow edge) always falls on a
  sub-interval boundary and the quadrature keeps its high order.
- τ_view at each node is accumulated with the SAME nodes: sub-interval totals are the
  Gauss–Legendre sums, and the partial integral from a sub-interval's start to each node inside it
  is the exact integral of the degree-7 polynomial interpolating the 8 node values (a fixed 8×8
  "spectral integration" matrix). So τ_view(end) equals the quadrature of the whole segment, and
  τ_view is consistent with the in-scattering quadrature.
Measured (tests/test_physics.py and a denser sweep): with the defaults (128 view, 64 sun samples)
doubling both changes no value above 1e-3 of the maximum by more than ~2e-7 relative, including
horizon rays from the ground, limb rays from space and rays crossing the shadow edge. Without the
boundaries moved onto the shadow edges the same doubling changes values by up to 1.5 %.
"""
from __future__ import annotations

import math

import numpy as np

from . import mie, ozone, rayleigh
from .rays import path_to_top, shadow_interval

NODES_PER_INTERVAL = 8
_X, _W = np.polynomial.legendre.leggauss(NODES_PER_INTERVAL)  # on [-1, 1]


def _spectral_integration_matrix(x: np.ndarray) -> np.ndarray:
    """S[i, j] = ∫_{-1}^{x_i} ℓ_j(t) dt, ℓ_j the Lagrange polynomials on the nodes x: S @ f integrates
    the interpolant of f from −1 to each node. The row for x = 1 would be the Gauss weights."""
    leg = np.polynomial.legendre
    n = len(x)
    coeffs = np.linalg.inv(leg.legvander(x, n - 1))  # column j: Legendre coefficients of ℓ_j
    integrated = leg.legint(coeffs, lbnd=-1.0, axis=0)  # antiderivative, zero at −1
    return leg.legvander(x, n) @ integrated


_S = _spectral_integration_matrix(_X)
# work arrays of about this many float64 elements per chunk (~16 MB each) bound the memory
_CHUNK_ELEMENTS = 1 << 21


def _n_intervals(samples: int, minimum: int = 1) -> int:
    return max(minimum, math.ceil(int(samples) / NODES_PER_INTERVAL))


def unit_nodes(samples: int):
    """Composite Gauss–Legendre on [0, 1] with equal sub-intervals: nodes (Q,), weights (Q,), Σw = 1."""
    k = _n_intervals(samples)
    starts = np.arange(k) / k
    nodes = (starts[:, None] + (_X + 1.0) / (2.0 * k)).ravel()
    weights = np.tile(_W / (2.0 * k), k)
    return nodes, weights


# distance from radius r along zenith-cosine mu to the sphere top_radius (r ≤ top: the far root),
# written without the cancellation of −rμ + √(…) when μ > 0
_path_to_top = path_to_top


def columns(r, mu, planet_radius, top_radius, scale_heights, nodes, weights):
    """∫ exp(−(r(s) − planet_radius)/H) ds to the top for each H, r and mu flat (P,). Ignores the
    planet (the exponential continues below the ground). Returns a list of (P,) arrays."""
    length = _path_to_top(r, mu, top_radius)
    out = [np.empty_like(r) for _ in scale_heights]
    step = max(1, _CHUNK_ELEMENTS // len(nodes))
    for i in range(0, len(r), step):
        sl = slice(i, i + step)
        rr, mm, ll = r[sl, None], mu[sl, None], length[sl, None]
        s = ll * nodes
        height = np.sqrt(rr * rr + 2.0 * rr * mm * s + s * s) - planet_radius
        cache = {}
        for j, h in enumerate(scale_heights):
            if h not in cache:  # O'Neil's preset: one scale height for both species
                with np.errstate(over="ignore"):
                    cache[h] = (np.exp(-height / h) @ weights) * length[sl]
            out[j][sl] = cache[h]
    return out


def column_density(planet_radius, top_radius, r, mu, scale_height, samples=256):
    """∫ exp(−(r(s) − planet_radius)/scale_height) ds from radius r along zenith-cosine mu to
    top_radius (vectorised over r and mu, which broadcast). The planet is ignored: for rays that go
    below the ground the exponential is continued there (density > 1). Composite Gauss–Legendre."""
    r, mu = np.broadcast_arrays(np.asarray(r, float), np.asarray(mu, float))
    nodes, weights = unit_nodes(samples)
    (col,) = columns(r.ravel(), mu.ravel(), float(planet_radius), float(top_radius), [float(scale_height)],
                      nodes, weights)
    return col.reshape(r.shape)[()]


def optical_depth(atmosphere, r, mu, samples=256):
    """Optical depth, shape broadcast(r, mu) + (3,), from radius r along zenith-cosine mu to the top
    of the atmosphere (β_R·∫ρ_R + β_M,ext·∫ρ_M + β_O·∫ρ_O, the ozone column in closed form). Like
    `column_density` it ignores the planet."""
    a = atmosphere
    r, mu = np.broadcast_arrays(np.asarray(r, float), np.asarray(mu, float))
    nodes, weights = unit_nodes(samples)
    col_r, col_m = columns(r.ravel(), mu.ravel(), a.planet_radius, a.top_radius,
                            [a.rayleigh_scale_height, a.mie_scale_height], nodes, weights)
    tau = col_r[:, None] * a.beta_rayleigh + col_m[:, None] * a.beta_mie_extinction
    if a.has_ozone:
        rr, mm = r.ravel(), mu.ravel()
        tau += ozone.column(a, rr, mm, _path_to_top(rr, mm, a.top_radius))[:, None] * a.ozone_absorption
    return tau.reshape(r.shape + (3,))


# --- view rays -------------------------------------------------------------------------------------
def _roots(b, c):
    """Both roots of t² + 2bt + c = 0 (t_lo ≤ t_hi) without cancellation; NaN where there are none."""
    disc = b * b - c
    sq = np.sqrt(np.where(disc >= 0, disc, np.nan))
    q = -(b + np.copysign(sq, b))  # |q| = |b| + √disc, never a difference of near-equal numbers
    with np.errstate(divide="ignore", invalid="ignore"):
        other = np.where(q != 0, c / q, 0.0)
    return np.minimum(q, other), np.maximum(q, other)


def segment(atmosphere, origin, dirs):
    """[t0, t1] of each ray inside the atmosphere, cut at the ground; t1 = t0 = 0 for misses and for
    a camera below the ground."""
    b = dirs @ origin
    oo = float(origin @ origin)
    lo, hi = _roots(b, oo - atmosphere.top_radius**2)
    hit = np.isfinite(hi) & (hi > 0)
    t0 = np.where(hit, np.maximum(lo, 0.0), 0.0)
    t1 = np.where(hit, hi, 0.0)
    c_ground = oo - atmosphere.planet_radius**2
    if c_ground < 0:  # camera inside the planet: it sees nothing
        return np.zeros_like(b), np.zeros_like(b)
    g_lo, _ = _roots(b, c_ground)
    ground = (b < 0) & np.isfinite(g_lo)  # looking down at a sphere we are outside of
    t1 = np.where(ground, np.minimum(t1, np.maximum(g_lo, 0.0)), t1)
    return t0, np.maximum(t1, t0)


def _shadow_interval(atmosphere, origin, dirs, sun):
    """[lo, hi] of each ray from `origin` inside the planet's shadow (rays.shadow_interval).
    Empty intervals have lo ≥ hi."""
    return shadow_interval(np.broadcast_to(np.asarray(origin, float), dirs.shape), dirs, sun,
                           atmosphere.planet_radius)


def _view_boundaries(t0, t1, lo, hi, k):
    """(N, k+1) sub-interval boundaries on [t0, t1]: uniform, with the nearest interior boundaries
    moved onto the shadow edges lo and hi when they fall inside (t0, t1)."""
    length = t1 - t0
    edges = t0[:, None] + length[:, None] * (np.arange(k + 1) / k)
    with np.errstate(divide="ignore", invalid="ignore"):
        has_lo = (lo > t0) & (lo < t1) & (length > 0)
        has_hi = (hi > t0) & (hi < t1) & (length > 0)
        i_lo = np.clip(np.rint(np.where(has_lo, (lo - t0) / length * k, 1)), 1, k - 1).astype(int)
        i_hi = np.clip(np.rint(np.where(has_hi, (hi - t0) / length * k, 1)), 1, k - 1).astype(int)
    clash = has_lo & has_hi & (i_lo == i_hi)
    bump = clash & (i_hi < k - 1)
    i_hi = np.where(bump, i_hi + 1, i_hi)
    i_lo = np.where(clash & ~bump, i_lo - 1, i_lo)
    rows = np.arange(len(t0))
    edges[rows[has_lo], i_lo[has_lo]] = lo[has_lo]
    edges[rows[has_hi], i_hi[has_hi]] = hi[has_hi]
    return np.sort(edges, axis=1)  # the moved boundaries stay boundaries; sorting keeps them ordered


def _view_ozone(atmosphere, origin, dirs, t0, t):
    """Ozone column from t0 (n,) to t (n, ...) along the rays origin + t·dirs, in closed form."""
    r0 = math.sqrt(float(origin @ origin))
    if r0 == 0:
        return np.zeros(np.shape(t))
    mu0 = (dirs @ origin) / r0
    extra = (1,) * (np.ndim(t) - 1)
    start = ozone.column(atmosphere, r0, mu0, t0).reshape(-1, *extra)
    return ozone.column(atmosphere, r0, mu0.reshape(-1, *extra), t) - start


def as_rays(origin, directions):
    origin = np.asarray(origin, dtype=float).reshape(3)
    dirs = np.asarray(directions, dtype=float).reshape(-1, 3)
    dirs = dirs / np.linalg.norm(dirs, axis=1, keepdims=True)
    return origin, dirs


def _chunks(n, per_ray):
    step = max(1, _CHUNK_ELEMENTS // max(1, per_ray))
    for i in range(0, n, step):
        yield slice(i, min(n, i + step))


def single_scattering(atmosphere, origin, directions, sun_direction, samples=128, sun_samples=64):
    """Single-scattered radiance, float64 (N, 3), linear, in sun_irradiance units per steradian.

    origin (3,): camera position (planet centre at 0); directions (N, 3): view rays (normalised
    here); sun_direction (3,): unit vector TOWARDS the sun. See the module docstring for the model
    and the quadrature; `samples` view and `sun_samples` sun-ray nodes, rounded up to multiples of 8
    (at least 24 view nodes, so that both shadow edges get their own boundary)."""
    return single_scattering_terms(atmosphere, origin, directions, sun_direction, samples, sun_samples)[0]


def _view_column(half, rho):
    """The column of a density along the view at the nodes: the exclusive sum of the whole sub-intervals
    before each node's plus the interpolant's integral inside its own."""
    totals = half * (rho @ _W)
    start = np.cumsum(totals, axis=1) - totals
    return start[:, :, None] + half[:, :, None] * (rho @ _S.T)


def single_scattering_terms(atmosphere, origin, directions, sun_direction, samples=128, sun_samples=64, deltas=()):
    """single_scattering, and for each delta-M weight f in `deltas` the same integral with the Mie
    extinction lowered by f·β_M,sca in both transmittances (the single-scattering term of Nakajima
    and Tanaka's TMS correction: the true phase and scattering, the scaled medium's transmittance).
    A delta may be (f, same_side(r, μ_view)): the view leg's lowering is then weighted by the share
    of the forward peak on the view's side of the horizon at each point; and (f, same_side,
    forward_phase(ν) → (p_sun, p_view)): the extra light (what the lowering adds) is then
    Mie-scattered with p_sun where the peak scattered it on the sun's leg and p_view where on the
    view's, instead of the Mie phase (the phase convolved with the forward peak: light the peak
    scattered is spread by it, which matters within a few peak widths of the sun). Returns
    [L, L_f1, ...]."""
    a = atmosphere
    origin, dirs = as_rays(origin, directions)
    sun = np.asarray(sun_direction, dtype=float).reshape(3)
    sun = sun / np.linalg.norm(sun)
    k = _n_intervals(samples, minimum=3)
    sun_nodes, sun_weights = unit_nodes(sun_samples)
    out = np.zeros((len(dirs), 3))
    scaled = [np.zeros((len(dirs), 3)) for _ in deltas]
    heights = [a.rayleigh_scale_height, a.mie_scale_height]
    oo = float(origin @ origin)
    for sl in _chunks(len(dirs), k * NODES_PER_INTERVAL * len(sun_nodes)):
        d = dirs[sl]
        t0, t1 = segment(a, origin, d)
        lo, hi = _shadow_interval(a, origin, d, sun)
        edges = _view_boundaries(t0, t1, lo, hi, k)
        half = 0.5 * np.diff(edges, axis=1)  # (n, k)
        t = edges[:, :-1, None] + half[:, :, None] * (_X + 1.0)  # (n, k, 8)
        b = (d @ origin)[:, None, None]
        r = np.sqrt(np.maximum(oo + 2.0 * t * b + t * t, 0.0))
        rho_r = a.density_rayleigh(r)
        rho_m = a.density_mie(r)
        cols = [_view_column(half, rho) for rho in (rho_r, rho_m)]
        tau = cols[0][..., None] * a.beta_rayleigh + cols[1][..., None] * a.beta_mie_extinction
        if a.has_ozone:
            tau += _view_ozone(a, origin, d, t0, t)[..., None] * a.ozone_absorption
        # sun: visibility, then optical depth to the top for the lit nodes only
        mu_s = ((origin @ sun) + t * (d @ sun)[:, None, None]) / np.where(r > 0, r, 1.0)
        lit = ~((mu_s < 0) & (r * r * (1.0 - mu_s * mu_s) < a.planet_radius**2)) & (half[:, :, None] > 0)
        sun_r, sun_m = columns(r[lit], mu_s[lit], a.planet_radius, a.top_radius, heights, sun_nodes,
                                sun_weights)
        tau[lit] += sun_r[:, None] * a.beta_rayleigh + sun_m[:, None] * a.beta_mie_extinction
        if a.has_ozone:
            r_lit, mu_lit = r[lit], mu_s[lit]
            tau[lit] += (ozone.column(a, r_lit, mu_lit, _path_to_top(r_lit, mu_lit, a.top_radius))[:, None]
                         * a.ozone_absorption)
        mu = d @ sun
        scat_r = a.beta_rayleigh * rayleigh.phase(mu)[:, None]  # (n, 3)
        scat_m = a.beta_mie_scattering * mie.cornette_shanks_phase(mu, a.g)[:, None]
        weight = np.where(lit, half[:, :, None] * _W, 0.0)  # (n, k, 8)
        att = np.exp(-tau) * weight[..., None]  # (n, k, 8, 3)
        s_r = np.einsum("nkq,nkqc->nc", rho_r, att)
        s_m = np.einsum("nkq,nkqc->nc", rho_m, att)
        out[sl] = a.sun_irradiance * (scat_r * s_r + scat_m * s_m)
        for delta, dest in zip(deltas, scaled):
            nodes = dict(rho_r=rho_r, rho_m=rho_m, half=half, r=r, t=t, b=b, lit=lit, sun_m=sun_m, att=att)
            dest[sl] = _tms_light(a, delta, nodes, cols[1], mu, scat_r, scat_m, out[sl])
    return [out] + scaled


def _tms_light(a, delta, nodes, mie_view_col, mu, scat_r, scat_m, plain):
    """One delta of single_scattering_terms for a chunk of rays: the single scattering with the
    Mie extinction lowered by f·β_M,sca (see there). plain: the chunk's unlowered result."""
    f, same_side, forward_phase = (tuple(delta) + (None, None))[:3] if isinstance(delta, tuple) else (delta, None, None)
    rho_r, rho_m, half, lit, att = nodes["rho_r"], nodes["rho_m"], nodes["half"], nodes["lit"], nodes["att"]
    if same_side is None:
        mie_col = mie_view_col.copy()
    else:  # only the part of the forward peak on the view's side of the horizon
        r = nodes["r"]
        weighted = rho_m * same_side(r, (nodes["b"] + nodes["t"]) / np.where(r > 0, r, 1.0))
        totals = half * (weighted @ _W)
        mie_col = (np.cumsum(totals, axis=1) - totals)[:, :, None] + half[:, :, None] * (weighted @ _S.T)
    mie_col[lit] += nodes["sun_m"]
    att_f = att * np.exp(f * mie_col[..., None] * a.beta_mie_scattering)
    if forward_phase is None:
        return a.sun_irradiance * (scat_r * np.einsum("nkq,nkqc->nc", rho_r, att_f)
                                   + scat_m * np.einsum("nkq,nkqc->nc", rho_m, att_f))
    # the light the peak forward-scattered is Mie-scattered with the convolved phases (physics/forward.py)
    sun_f = np.zeros_like(mie_col)
    sun_f[lit] = nodes["sun_m"]
    on_sun = att * (np.exp(f * sun_f[..., None] * a.beta_mie_scattering) - 1.0)  # the peak on the sun's leg
    extra = att_f - att  # ... and on the view's leg (the rest)
    p_sun, p_view = forward_phase(mu)
    return plain + a.sun_irradiance * (
        scat_r * np.einsum("nkq,nkqc->nc", rho_r, extra)
        + a.beta_mie_scattering * (p_sun[:, None] * np.einsum("nkq,nkqc->nc", rho_m, on_sun)
                                   + p_view[:, None] * np.einsum("nkq,nkqc->nc", rho_m, extra - on_sun)))


def transmittance(atmosphere, origin, directions, samples=256):
    """exp(−τ), (N, 3), along each view ray from the camera to where it leaves the atmosphere or
    meets the ground (what the ground shaders' c1 stands for). Rays that miss the atmosphere: 1;
    a camera below the ground: 0."""
    a = atmosphere
    origin, dirs = as_rays(origin, directions)
    if float(origin @ origin) < a.planet_radius**2:
        return np.zeros((len(dirs), 3))
    nodes, weights = unit_nodes(samples)
    out = np.ones((len(dirs), 3))
    oo = float(origin @ origin)
    for sl in _chunks(len(dirs), len(nodes)):
        d = dirs[sl]
        t0, t1 = segment(a, origin, d)
        length = (t1 - t0)[:, None]
        t = t0[:, None] + length * nodes
        r = np.sqrt(np.maximum(oo + 2.0 * t * (d @ origin)[:, None] + t * t, 0.0))
        col_r = (a.density_rayleigh(r) @ weights) * length[:, 0]
        col_m = (a.density_mie(r) @ weights) * length[:, 0]
        tau = col_r[:, None] * a.beta_rayleigh + col_m[:, None] * a.beta_mie_extinction
        if a.has_ozone:
            tau += (_view_ozone(a, origin, d, t0, t1[:, None])[:, 0, None] * a.ozone_absorption)
        out[sl] = np.exp(-tau)
    return out


def camera_rays(position, view, up, fov_degrees, width, height):
    """Unit view rays (H·W, 3) of a gluPerspective camera looking along `view` (a direction, as
    Nau3D's VIEW) with `up`: vertical field of view fov_degrees, aspect width/height, one ray per
    pixel centre, row-major with row 0 the TOP row — the order of an OpenGL render read back top row
    first. `position` is the rays' common origin (checked, not needed for the directions)."""
    np.asarray(position, dtype=float).reshape(3)
    f = np.asarray(view, dtype=float)[:3]
    f = f / np.linalg.norm(f)
    s = np.cross(f, np.asarray(up, dtype=float)[:3])
    if np.linalg.norm(s) < 1e-12:  # view parallel to up: the same fallback as render.transforms.look_at
        s = np.cross(f, [1.0, 0.0, 0.0] if abs(f[0]) < 0.9 else [0.0, 0.0, 1.0])
    s = s / np.linalg.norm(s)
    u = np.cross(s, f)
    tan_y = math.tan(math.radians(fov_degrees) / 2.0)
    tan_x = tan_y * width / height
    x_ndc = (np.arange(width) + 0.5) / width * 2.0 - 1.0
    y_ndc = 1.0 - (np.arange(height) + 0.5) / height * 2.0  # row 0 at the top
    dirs = (f[None, None, :] + (x_ndc * tan_x)[None, :, None] * s + (y_ndc * tan_y)[:, None, None] * u)
    dirs = dirs.reshape(-1, 3)
    return dirs / np.linalg.norm(dirs, axis=1, keepdims=True)
