"""The full reference: every scattering order, ozone and a Lambertian ground, with error bars.

Method (a hybrid of Bruneton 2017's precomputed orders and the exact single scattering of the
brute-force reference):
- order 1 along each view ray is `reference.single_scattering` unchanged (exact optical depths,
  the planet's shadow on quadrature boundaries; agreeing with an independent integrator to 1e-7),
  plus, where the ray meets the ground, the sunlight the ground reflects straight at the camera:
  T_view·(α/π)·E·T_sun·max(μ_s, 0), α the ground's albedo there (the texture's, if any);
- orders ≥ 2 come from the multiple-scattering field of physics/multiple.py (scattering orders
  iterated on an (r, μ_s) grid of spherical-harmonic moments in the delta-M scaled medium, and its
  high-degree gather pass): the field's scattering density J_{≥2} is integrated along the view ray,
  and a ground point adds T̃_view·(α/π)·E_sky plus (α/π)·E·μ_s·T_sun·(T̃_view − T_view) (the
  reflected sunlight Mie's forward peak scatters along the view, which delta-M counts in the beam).
  E_sky is the cosine-weighted hemisphere integral of this module's own sky radiance at the ground
  (`ground_skylight`, physics/skylight.py: the exact single scattering with its whole forward peak
  and the field's orders ≥ 2), so the ground reflects the sky the view rays see, in twilight too. The ground's own albedo (texture) enters this last bounce exactly; in the transport
  between air and ground (the field) the ground is its mean albedo — a model choice (a textured
  ground breaks the spherical symmetry the grid relies on), not a numerical error;
- the TMS term (Nakajima & Tanaka 1988): light forward-scattered by Mie's peak before or after its
  one wide-angle scattering is real second-order light that the scaled medium counts as order 1;
  it is the single-scattering integral with the true phase but the scaled transmittances, minus the
  exact single scattering. Delta-M assumes the peak sees the same radiance as its direction; near
  the horizon part of it sees the ground instead, so the view leg's scaling is weighted by the share
  of the peak on the view's side of the horizon (Medium.same_side_fraction; without it a horizontal
  view towards a low sun is 2-5 % too bright against the Monte Carlo).

Error bars. `uncertainty` adds
- the difference between the multiple scattering (and TMS term) computed on two grids (Resolution
  and its coarse() twin, every size a step smaller): the coarse grid's error estimates the fine
  one's from above for a method converging with the grid (checked against the Monte Carlo of
  physics/montecarlo.py, the plane-parallel limit and energy conservation: tests, bench/truth_check.py);
- for orders=None, the orders not computed: the last order's contribution times q/(1 − q), q the
  largest ratio of successive orders on the grid (a geometric series);
- 1e-6 of the single scattering and of the direct ground term (their quadrature, measured 2e-7);
- on the ground, (α/π)·T̃_view times the sky irradiance's error: the sky's own error bar integrated
  over the hemisphere, the hemisphere rule's error and the interpolation over the sun's elevation.
Not in them: the model's own approximations (the mean-albedo ground in the transport, the forward
peak's share near the horizon, a point sun). Space (rays that miss the atmosphere) is black; the
sun is a point (no disc is drawn).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from . import forward, multiple, rays, reference, skylight

SKY, GROUND, SPACE = 2, 1, 0
SINGLE_RELATIVE_ERROR = 1e-6
_CHUNK_RAYS = 2048


@dataclass
class Radiance:
    """The reference for N rays: everything float64, per channel."""

    radiance: np.ndarray  # (N, 3) total
    uncertainty: np.ndarray  # (N, 3) error bound (see the module docstring)
    single: np.ndarray  # (N, 3) order 1: single scattering + the directly lit ground
    multiple: np.ndarray  # (N, 3) orders ≥ 2
    kind: np.ndarray  # (N,) int8: 0 space, 1 ground, 2 sky
    orders: int  # the highest order included
    converged: bool  # orders=None reached its tolerance
    by_order: np.ndarray | None = None  # (N, orders, 3) each order's part, when asked for


@dataclass
class Precomputed:
    """The two multiple-scattering fields a reference needs (picklable: pass it to workers)."""

    fine: multiple.Field
    coarse: multiple.Field | None
    orders: int | None
    skylight: skylight.Skylight | None = None  # the ground's sky irradiance (ground_skylight fills it)


def precompute(atmosphere, orders=None, resolution=None, error_estimate=True, tolerance=1e-3,
               progress=None) -> Precomputed:
    """Solve the multiple-scattering field once (and its coarse twin for the error estimate)."""
    res = resolution or multiple.Resolution()
    if orders is not None and orders < 1:
        raise ValueError(f"orders must be ≥ 1 or None (converged); got {orders}")
    fine = multiple.solve(atmosphere, res, orders=orders, tolerance=tolerance, progress=progress)
    coarse = None
    if error_estimate and fine.orders:
        # the coarse twin computes the same orders as the fine one (the order truncation is not its job)
        coarse = multiple.solve(atmosphere, res.coarse(), orders=fine.orders + 1)
    return Precomputed(fine, coarse, orders)


def ground_skylight(atmosphere, precomputed: Precomputed, rule: int = skylight.RULE,
                    coarse_rule: int = skylight.COARSE_RULE, samples=64, sun_samples=32) -> skylight.Skylight:
    """The sky's irradiance on the ground by sun elevation (physics/skylight.py), integrated from
    this module's own sky radiance over the hemisphere, so that the ground reflects the sky the view
    rays see. Computed once per Precomputed (stored on it). With orders = N the ground reflects the
    sky's orders 1..N−1 (the ground pixel then has orders up to N)."""
    if precomputed.skylight is not None:
        return precomputed.skylight
    a = atmosphere
    origin = np.array([0.0, 0.0, a.planet_radius + 1e-6 * a.thickness])
    limited = precomputed.orders is not None
    elevations = np.radians(skylight.ELEVATIONS_DEG)
    rows = []
    for el in elevations:
        sun = np.array([math.cos(el), 0.0, math.sin(el)])
        (dirs, w), (dirs_c, w_c) = (skylight.hemisphere_rule(float(el), float(a.g), n) for n in (rule, coarse_rule))
        sky = radiance(a, origin, np.concatenate([dirs, dirs_c]), sun, orders=precomputed.orders,
                       precomputed=precomputed, by_order=limited, samples=samples, sun_samples=sun_samples)
        multiple_part = sky.multiple - (sky.by_order[:, -1] if limited else 0.0)
        sums = [[ww @ part[sl] for part in (sky.single, multiple_part, sky.uncertainty)]
                for ww, sl in ((w, slice(0, len(w))), (w_c, slice(len(w), None)))]
        (e1, em, eu), (c1, cm, _) = sums
        rows.append((e1, em, eu, np.abs(e1 + em - c1 - cm)))
    single, multiple_part, unc, rule_error = (np.array(x) for x in zip(*rows))
    precomputed.skylight = skylight.Skylight(elevations, single, multiple_part, unc, rule_error)
    return precomputed.skylight


def _ground_info(atmosphere, origin, dirs, t1):
    """Which rays end on the ground, and where."""
    a = atmosphere
    b = dirs @ origin
    oo = float(origin @ origin)
    c = oo - a.planet_radius**2
    if c < 0:
        return np.ones(len(dirs), bool), origin + 0 * dirs
    hits = (b < 0) & (b * b - c >= 0)
    return hits, origin + t1[:, None] * dirs


def _multiple_along(field, atmosphere, origin, dirs, sun, t0, t1, moment_sets):
    """∫ T̃·J̃ along the rays' segments [t0, t1] for each Moments in moment_sets (a list of (N, K_i,
    3) arrays), with the transmittance of the gather medium; and the transmittances to the far end
    in the gather medium and in the transport medium ((N, 3) each)."""
    a = atmosphere
    res = field.resolution
    med = field.medium(a, gather=True)
    f_t = field.medium(a).f
    n = len(dirs)
    outs = [np.zeros((n, m.table.shape[1], 3)) for m in moment_sets]
    t_gather, t_transport = np.ones((n, 3)), np.ones((n, 3))
    idx = np.nonzero(t1 > t0)[0]
    if not len(idx):
        return outs, t_gather, t_transport
    p0 = origin + t0[idx, None] * dirs[idx]
    r0 = np.linalg.norm(p0, axis=1)
    mu0 = np.einsum("ij,ij->i", p0, dirs[idx]) / r0
    q = rays.RayNodes(a, r0, mu0, t1[idx] - t0[idx], res.view_intervals, res.view_nodes)
    steps = q.t.shape[1] * q.t.shape[2]
    pos = p0[:, None, :] + q.t.reshape(len(idx), -1)[..., None] * dirs[idx][:, None, :]
    rr = q.r.reshape(-1)
    up = pos.reshape(-1, 3) / rr[:, None]
    d_rep = np.repeat(dirs[idx], steps, axis=0)
    vx, vy, vz, mu_s = multiple.local_frame(up, np.broadcast_to(sun, up.shape), d_rep)
    rho_r, rho_m = a.density_rayleigh(rr), a.density_mie(rr)
    corners = field.corners(a, rr, mu_s)
    col_r, col_m = q.integrate_cumulative(a.density_rayleigh(q.r)), q.integrate_cumulative(a.density_mie(q.r))
    # the scaled medium's transmittance, lowered only by the part of the forward peak on the view's
    # side of the horizon (see Medium.same_side_fraction)
    side = med.same_side_fraction(med.horizon_offset(q.r, np.einsum("ij,ij->i", up, d_rep).reshape(q.r.shape)))
    rho_side = a.density_mie(q.r) * side
    col_side = q.integrate_cumulative(rho_side)
    tau_true = (col_r[..., None] * a.beta_rayleigh + col_m[..., None] * a.beta_mie_extinction
                + (q.ozone() if a.has_ozone else np.zeros(q.t.shape))[..., None] * a.ozone_absorption)
    tau = tau_true - med.f * col_side[..., None] * a.beta_mie_scattering
    wt = (np.exp(-tau) * q.weight[..., None]).reshape(len(idx), steps, 1, 3)
    for m, out in zip(moment_sets, outs):
        src = field.source(a, m, rr, mu_s, vx, vy, vz, rho_r, rho_m, corners=corners)
        out[idx] = (src.reshape(len(idx), steps, -1, 3) * wt).sum(axis=1)
    tot_side = q.total(rho_side)
    tau_end = (q.total(a.density_rayleigh(q.r))[:, None] * a.beta_rayleigh
               + q.total(a.density_mie(q.r))[:, None] * a.beta_mie_extinction
               + (q.ozone_total() if a.has_ozone else np.zeros(len(idx)))[:, None] * a.ozone_absorption)
    t_gather[idx] = np.exp(-tau_end + med.f * tot_side[:, None] * a.beta_mie_scattering)
    t_transport[idx] = np.exp(-tau_end + f_t * tot_side[:, None] * a.beta_mie_scattering)
    return outs, t_gather, t_transport


def deltas(atmosphere, resolution=None) -> tuple:
    """The TMS terms the single-scattering pass computes (known before any field is solved): the
    gather medium's (with the same-side share and the phase convolved once with the forward peak),
    its coarse twin's, the gather medium's without the same-side share (the bound of that
    approximation) and with the phase convolved twice (the bound of light the peak scattered more
    than once)."""
    res = resolution or multiple.Resolution()
    fine = multiple.medium_of(atmosphere, res.gather_l)
    return tms_deltas(fine, multiple.medium_of(atmosphere, res.coarse().gather_l))


def tms_deltas(fine, coarse) -> tuple:
    """deltas() of a gather medium and its coarse twin (None: no error estimate)."""
    side = _delta(fine)
    return (side, _delta(coarse) if coarse is not None else 0.0, (fine.f, None, side[2]),
            (fine.f, side[1], lambda nu: tuple(x + forward.spread(fine, nu) for x in forward.phases(fine, nu))))


def _delta(medium):
    """The TMS weight of a gather medium, its same-side share of the forward peak and the phases of
    the light the peak scattered (physics/forward.py)."""
    return (medium.f, lambda r, mu: medium.same_side_fraction(medium.horizon_offset(r, mu)),
            lambda nu: forward.phases(medium, nu))


def single_parts(atmosphere, origin, directions, sun_direction, resolution=None, samples=128, sun_samples=64):
    """The single-scattering pass of `radiance` on its own ([L, L_TMS fine, L_TMS coarse]), so that
    it can run while the fields are being solved; pass the result to radiance(single=...)."""
    origin, dirs = reference.as_rays(origin, directions)
    return reference.single_scattering_terms(atmosphere, origin, dirs, sun_direction, samples=samples,
                                        sun_samples=sun_samples, deltas=deltas(atmosphere, resolution))


def radiance(atmosphere, origin, directions, sun_direction, *, orders=None, resolution=None, samples=128,
             sun_samples=64, precomputed: Precomputed | None = None, by_order=False, error_estimate=True,
             tolerance=1e-3, progress=None, single=None) -> Radiance:
    """The reference radiance of N rays (see the module docstring). orders=1: single scattering and
    the directly lit ground; orders=N: orders 1..N; orders=None: converged (the next orders change
    the result by less than the uncertainty). `precomputed` reuses the fields of `precompute`
    (their orders must match). samples / sun_samples are single_scattering's. progress(done, total)
    is called as chunks of rays are finished."""
    a = atmosphere
    origin, dirs = reference.as_rays(origin, directions)
    sun = np.asarray(sun_direction, dtype=float).reshape(3)
    sun = sun / np.linalg.norm(sun)
    if precomputed is None:
        precomputed = precompute(a, orders, resolution, error_estimate, tolerance)
    elif precomputed.orders != orders:
        raise ValueError(f"precomputed fields are for orders={precomputed.orders}, not {orders}")
    fine, coarse = precomputed.fine, precomputed.coarse
    n = len(dirs)
    n_field = fine.orders  # field orders 1..n_field → sky orders 2..n_field + 1
    deltas = ()
    if n_field:
        g_fine = fine.medium(a, gather=True)
        deltas = tms_deltas(g_fine, coarse.medium(a, gather=True) if coarse is not None else None)
    if single is not None:  # from single_parts, for the fields' resolution
        single, *tms = single
    else:
        single, *tms = reference.single_scattering_terms(a, origin, dirs, sun, samples=samples, sun_samples=sun_samples,
                                                    deltas=deltas)
    t0, t1 = reference.segment(a, origin, dirs)
    hits, points = _ground_info(a, origin, dirs, t1)
    kind = np.where(hits, GROUND, np.where(t1 > t0, SKY, SPACE)).astype(np.int8)
    inside = float(origin @ origin) < a.planet_radius**2
    top = 1 + n_field
    uncertainty = SINGLE_RELATIVE_ERROR * single
    multiple_part = np.zeros((n, 3))
    by = np.zeros((n, top, 3)) if by_order else None
    order1 = single.copy()
    g = np.nonzero(hits & (t1 > t0))[0] if not inside else np.zeros(0, int)
    ground = {"albedo": np.zeros((n, 3)), "mu": np.zeros(n), "t_view": np.zeros((n, 3)), "t_sun": np.zeros((n, 3)),
              "rows": g}
    if len(g):
        direct = _lit_ground(a, origin, dirs, points, sun, ground)
        order1[g] += direct
        uncertainty[g] += SINGLE_RELATIVE_ERROR * direct
    if by_order:
        by[:, 0] = order1
    if n_field and len(g):
        # the sky's irradiance on the ground, from the sky the view rays see (ground_skylight)
        sky = ground_skylight(a, precomputed)
        ground["sky_single"], ground["sky_multiple"] = np.zeros((n, 3)), np.zeros((n, 3))
        ground["sky_single"][g], ground["sky_multiple"][g], sky_unc, _ = sky.at(ground["mu"][g])
        uncertainty[g] += ground["albedo"][g] / math.pi * sky_unc
    if n_field:
        multiple_part = _scattered(precomputed, orders, a, origin, dirs, sun, t0, t1, ground, tms, single, by,
                                   progress, uncertainty)
    total = order1 + multiple_part
    return Radiance(radiance=total, uncertainty=uncertainty, single=order1, multiple=multiple_part, kind=kind,
                    orders=top, converged=fine.converged, by_order=by)


def _scattered(precomputed, orders, a, origin, dirs, sun, t0, t1, ground, tms, single, by, progress,
               uncertainty):
    """Orders 2 and up of N rays from the fields (and the forward peak's TMS light); adds their
    uncertainty to `uncertainty` and fills `by` (orders 2..) when it is given."""
    fine, coarse = precomputed.fine, precomputed.coarse
    n_field = fine.orders
    by_order = by is not None
    parts = _field_parts(fine, a, origin, dirs, sun, t0, t1, ground, by_order, progress)
    # light forward-scattered by Mie before or after its one wide-angle scattering: the scaled
    # medium counts it in order 1 (its transmittance), so it is second-order light (TMS)
    forward = tms[0] - single
    # the forward peak's light is taken to be what its direction sees, on the peak's share on the
    # view's side of the horizon; where the horizon cuts the peak that share is a model, bounded
    # by the difference to the whole peak (zero away from the horizon)
    uncertainty += np.abs(tms[2] - tms[0])
    # light the peak scattered more than once takes a wider phase still: bounded by the TMS light
    # with the envelope of the phase's change when convolved twice (physics/forward.py)
    uncertainty += np.abs(tms[3] - tms[0])
    multiple_part = parts["second"] + parts["rest"] + forward
    if by_order:
        by[:, 1] = parts["second"] + forward
        if n_field >= 2:
            each = parts["each"][:, 1:]  # orders 3.. from the transport field, scaled to the gather's sum
            total_each = each.sum(axis=1)
            with np.errstate(divide="ignore", invalid="ignore"):
                scale = np.where(np.abs(total_each) > 0, parts["rest"] / total_each, 1.0)
            by[:, 2:] = each * scale[:, None, :]
    if coarse is not None:
        c_parts = _field_parts(coarse, a, origin, dirs, sun, t0, t1, ground, False, None)
        uncertainty += np.abs(multiple_part - (c_parts["second"] + c_parts["rest"] + tms[1] - single))
    if orders is None:
        q = np.minimum(fine.tail_ratio if fine.tail_ratio is not None else np.full(3, 0.5), 0.95)
        uncertainty += np.abs(parts["last"]) * q / (1.0 - q)
    return multiple_part


def _lit_ground(a, origin, dirs, points, sun, ground) -> np.ndarray:
    """The directly lit ground where the rows `ground["rows"]` meet it: fills their albedo, the sun's
    cosine and both transmittances into `ground`; returns the sunlight it reflects into the view."""
    g = ground["rows"]
    ground["albedo"][g] = a.albedo_at(points[g])
    mu_g = ground["mu"]
    mu_g[g] = np.clip(points[g] @ sun / a.planet_radius, -1.0, 1.0)
    ground["t_view"][g] = reference.transmittance(a, origin, dirs[g])
    lit = g[mu_g[g] > 0]
    if len(lit):
        ground["t_sun"][lit] = np.exp(-reference.optical_depth(a, a.planet_radius, mu_g[lit]))
    return (ground["t_view"][g] * ground["albedo"][g] / math.pi * a.sun_irradiance * ground["t_sun"][g]
            * np.maximum(mu_g[g], 0.0)[:, None])


def _field_parts(field, a, origin, dirs, sun, t0, t1, ground, by_order, progress):
    """Orders ≥ 2 along every ray (air and ground): 'second' (order 2), 'rest' (orders ≥ 3), 'last'
    (the highest order computed) and, with by_order, 'each' (N, orders, 3) from the transport field."""
    n = len(dirs)
    n_f = field.orders
    gather = field.gather_moments(a)
    groups = [[n_f]] + ([[k] for k in range(1, n_f + 1)] if by_order else [])
    transport = field.transport_moments(a, groups)
    out = {"second": np.zeros((n, 3)), "rest": np.zeros((n, 3)), "last": np.zeros((n, 3))}
    if by_order:
        out["each"] = np.zeros((n, n_f, 3))
    rows = ground["rows"]
    for i in range(0, n, _CHUNK_RAYS):
        sl = slice(i, min(n, i + _CHUNK_RAYS))
        (air_g, air_t), t_gather, t_transport = _multiple_along(field, a, origin, dirs[sl], sun, t0[sl], t1[sl],
                                                                [gather, transport])
        out["second"][sl] = air_g[:, 0]
        if air_g.shape[1] > 1:
            out["rest"][sl] = air_g[:, 1]
        out["last"][sl] = air_t[:, 0]
        if by_order:
            out["each"][sl] = air_t[:, 1:]
        sel = rows[(rows >= sl.start) & (rows < sl.stop)]
        if len(sel):
            loc = sel - sl.start
            mu = ground["mu"][sel]
            alb = ground["albedo"][sel] / math.pi
            t_s = ground["t_sun"][sel]
            tv = t_transport[loc]
            # the sky's irradiance (orders 1 and ≥ 2 of the sky) reflected; the delta-M transmittance
            # of the view leg keeps the reflected light Mie's forward peak scatters along the ray,
            # the direct sun's included (second-order light)
            forward_view = alb * a.sun_irradiance * np.maximum(mu, 0)[:, None] * t_s * (tv - ground["t_view"][sel])
            out["second"][sel] += alb * tv * ground["sky_single"][sel] + forward_view
            out["rest"][sel] += alb * tv * ground["sky_multiple"][sel]
            if n_f == 1:
                out["last"][sel] += alb * tv * ground["sky_single"][sel] + forward_view
            if by_order:
                each_e = field.ground_at(field.ground_stack([[k] for k in range(1, n_f + 1)]), mu)
                out["each"][sel] += alb[:, None] * tv[:, None] * each_e
                out["each"][sel, 0] += forward_view
        if progress:
            progress(min(n, i + _CHUNK_RAYS), n)
    return out
