"""The LUT ports (Bruneton 2017, Hillaire 2020; docs/lut-ports.md): their physical parameters are the
reference's, their passes line up with the other ports', their LUTs agree with the numpy reference
where it applies, their skies with single scattering only agree with the reference image, and no
target holds a NaN or an Inf in the cases where these methods are known to break. Real renders on
llvmpipe, small images and small tables where the check allows."""
from __future__ import annotations

import functools
import math

import numpy as np
import pytest

import nauscat
from nauscat.physics import Atmosphere, mie, rayleigh
from nauscat.physics.reference import optical_depth, single_scattering
from nauscat.studies.reference import atmosphere_of, reference_image
from tests.conftest import REPO, render_project

SCENES = {"earth-from-space": ("globe", "close", "limb"), "sunrise": ("below", "rising", "high")}
PORTS = ("bruneton", "hillaire")
# everything small: for the checks that only need finite values and the right passes
SMALL = {
    "bruneton": dict(TRANSMITTANCE_WIDTH=32, TRANSMITTANCE_HEIGHT=8, TRANSMITTANCE_STEPS=16, IRRADIANCE_WIDTH=8,
                     IRRADIANCE_HEIGHT=4, SCAT_R=4, SCAT_MU=16, SCAT_MU_S=4, SCAT_NU=4, SCAT_WIDTH=16, SCAT_HEIGHT=64,
                     SINGLE_STEPS=8, MS_R=4, MS_MU=8, MS_MU_S=4, MS_NU=2, MS_WIDTH=8, MS_HEIGHT=32, MS_STEPS=4,
                     J_R=4, J_MU=8, J_MU_S=4, J_NU=2, J_WIDTH=8, J_HEIGHT=32, DENSITY_DIRECTIONS=4,
                     IRRADIANCE_DIRECTIONS=2, SCATTERING_ORDERS=3, EARTH_SLICES=24, EARTH_STACKS=16,
                     SKY_SLICES=24, SKY_STACKS=16),
    "hillaire": dict(TRANSMITTANCE_WIDTH=32, TRANSMITTANCE_HEIGHT=8, TRANSMITTANCE_STEPS=16, MS_SIZE=8,
                     MS_DIRECTIONS=4, MS_SAMPLES=4, SKYVIEW_WIDTH=16, SKYVIEW_HEIGHT=8, SKYVIEW_SAMPLES=4,
                     AP_WIDTH=4, AP_HEIGHT=4, AP_SLICES=4, AP_ATLAS_WIDTH=16, AP_SAMPLES=4, SPACE_SAMPLES=4,
                     EARTH_SLICES=24, EARTH_STACKS=16, SKY_SLICES=24, SKY_STACKS=16),
}
SINGLE_ONLY = {"bruneton": dict(SCATTERING_ORDERS=1), "hillaire": dict(MS_FACTOR=0.0)}


def project_path(scene: str, port: str) -> str:
    return str(REPO / "projects" / scene / f"{port}.xml")


def attributes_atmosphere(project) -> Atmosphere:
    """The Atmosphere a port's physical RENDERER attributes describe (built here from the attribute
    names the physical reference will read)."""
    v = project.user_values["RENDERER"]
    return Atmosphere(planet_radius=v["bottomRadius"], top_radius=v["topRadius"],
                      rayleigh_scale_height=v["rayleighScaleHeight"], mie_scale_height=v["mieScaleHeight"],
                      beta_rayleigh=v["rayleighScattering"], beta_mie_scattering=v["mieScattering"],
                      beta_mie_extinction=v["mieExtinction"], g=v["mieG"], sun_irradiance=v["sunIrradiance"],
                      wavelengths=np.array([0.680, 0.550, 0.440]) * 1e-6, length_unit="planet unit", name="oneil")


# ------------------------------------------------------------------------------ the parameters
@pytest.mark.parametrize("port", PORTS)
@pytest.mark.parametrize("scene", SCENES)
def test_physical_attributes_are_the_reference_atmosphere(scene, port):
    project = nauscat.load(project_path(scene, port))
    oneil = atmosphere_of(nauscat.load(str(REPO / "projects" / scene / "unity-perpixel.xml")))
    assert attributes_atmosphere(project) == oneil.replace(wavelengths=np.array([0.680, 0.550, 0.440]) * 1e-6)
    # and as the reference reads them (the physical set: its wavelengths only label the channels)
    as_read = atmosphere_of(project)
    assert as_read.replace(ground_albedo=0.0, wavelengths=oneil.wavelengths, name=oneil.name, ozone_center=0.0,
                           ozone_width=0.0, length_unit=oneil.length_unit) == oneil  # every field exactly: full precision in the XML
    v = project.user_values["RENDERER"]
    assert v["ozoneAbsorption"] == (0.0, 0.0, 0.0) and v["groundAlbedo"] == (1.0, 1.0, 1.0)
    assert v["sunIrradiance"] == ((15.0,) * 3 if scene == "earth-from-space" else (20.0,) * 3)


# ------------------------------------------------------------------------------ the passes
@pytest.mark.parametrize("port", PORTS)
@pytest.mark.parametrize("scene", SCENES)
def test_pipelines_end_with_the_other_ports_passes(scene, port):
    project = nauscat.load(project_path(scene, port))
    assert [p.name for p in project.pipelines] == list(SCENES[scene])
    for pl in project.pipelines:
        plan = nauscat.make_plan(project, pl.name)
        assert all(pp.live for pp in plan.passes), plan.format()  # every LUT is used
        names = [p.name for p in pl.passes]
        assert names[-3:] == ["ground", "sky", "tonemap"]
        modes = {p.name: p.mode for p in pl.passes}
        if port == "bruneton":  # the whole precomputation once; the tables' slice at the camera every frame
            assert all(m == "RUN_ONCE" for n, m in modes.items() if n not in ("skySlice", "ground", "sky", "tonemap"))
            assert modes["skySlice"] == "RUN_ALWAYS"
        else:  # Hillaire: two LUTs once, the sky-view LUT and the volume every frame
            assert modes["transmittance"] == modes["multipleScattering"] == "RUN_ONCE"
            assert modes["skyView"] == modes["aerialPerspective"] == "RUN_ALWAYS"


@pytest.mark.parametrize("port", PORTS)
def test_diff_lines_the_passes_up_with_the_fixed_port(port):
    result = nauscat.compare(str(REPO / "projects" / "earth-from-space" / "fixed.xml"),
                             project_path("earth-from-space", port), size=(24, 24), tolerance=1e9, flip=False)
    aligned = {(r.name_a, r.name_b) for r in result.passes}
    assert {("ground", "ground"), ("sky", "sky"), ("tonemap", "tonemap")} <= aligned
    for name, output in (("ground", "ground"), ("ground", "groundDepth"), ("sky", "sky"), ("sky", "skyDepth"),
                         ("tonemap", "output")):
        assert result.result(name, output).metrics is not None
    # the same sphere and camera: the ground's depth is the fixed port's
    assert result.result("ground", "groundDepth").metrics.max_abs < 1e-6


# ------------------------------------------------------------------------------ the LUTs
def tau(x, n):
    return 0.5 / n + x * (1.0 - 1.0 / n)


def tau_inv(u, n):
    return (u - 0.5 / n) / (1.0 - 1.0 / n)


def transmittance_r_mu(i, j, w, h, atm):
    """(r, mu) of transmittance texel (i, j) (lut-methods 3.3; both ports use this mapping)."""
    H = math.sqrt(atm.top_radius ** 2 - atm.planet_radius ** 2)
    x_mu, x_r = tau_inv((i + 0.5) / w, w), tau_inv((j + 0.5) / h, h)
    rho = H * x_r
    r = math.sqrt(rho * rho + atm.planet_radius ** 2)
    d_min, d_max = atm.top_radius - r, rho + H
    d = d_min + x_mu * (d_max - d_min)
    return r, 1.0 if d == 0 else max(-1.0, min(1.0, (H * H - rho * rho - d * d) / (2 * r * d)))


def render(runtime_factory, scene, port, pipeline, size=(16, 16), frames=1, **defines):
    return render_project(runtime_factory, project_path(scene, port), frames=frames, defines=defines,
                          size=size, pipeline=pipeline)


@pytest.mark.parametrize("port", PORTS)
def test_transmittance_lut_against_the_numpy_optical_depth(runtime_factory, port):
    project, rt = render(runtime_factory, "earth-from-space", port, "limb")
    atm = attributes_atmosphere(project)
    lut = rt.read("transmittance")[::-1]  # read() gives the top row first; texel row j is row j here
    h, w = lut.shape[:2]
    for i, j in [(0, 0), (w // 2, 0), (w - 1, 0), (3, h // 2), (w - 2, h // 3), (w // 4, h - 1), (w - 1, h - 1)]:
        r, mu = transmittance_r_mu(i, j, w, h, atm)
        exact = np.exp(-optical_depth(atm, r, mu, samples=512))
        # Bruneton: 64-interval trapezoid; Hillaire: 40 midpoint samples. Measured against 512 Gauss
        # nodes on these texels: at most 7e-5 and 9e-5; 3e-4 leaves room for float32 and drivers
        np.testing.assert_allclose(lut[j, i, :3], exact, atol=3e-4, err_msg=f"texel {i},{j}: r={r}, mu={mu}")


def bruneton_ray(i, j, k, l, size, atm, mu_s_min):
    """(r, mu, mu_s, nu, ground) of texel (i_r, j_mu, k_mu_s, l_nu) of a 4D table (lut-methods 3.6)."""
    R, M, MS, NU = size
    Rb, Rt = atm.planet_radius, atm.top_radius
    H = math.sqrt(Rt * Rt - Rb * Rb)
    rho = H * tau_inv((i + 0.5) / R, R)
    r = math.sqrt(rho * rho + Rb * Rb)
    u_mu = (j + 0.5) / M
    if u_mu < 0.5:
        d_min, d_max = r - Rb, rho
        d = d_min + (d_max - d_min) * tau_inv(1 - 2 * u_mu, M / 2)
        mu, ground = (-1.0 if d == 0 else -(rho * rho + d * d) / (2 * r * d)), True
    else:
        d_min, d_max = Rt - r, rho + H
        d = d_min + (d_max - d_min) * tau_inv(2 * u_mu - 1, M / 2)
        mu, ground = (1.0 if d == 0 else (H * H - rho * rho - d * d) / (2 * r * d)), False
    mu = max(-1.0, min(1.0, mu))
    d_top = lambda rr, m: -rr * m + math.sqrt(max(rr * rr * (m * m - 1) + Rt * Rt, 0))
    a_big = (d_top(Rb, mu_s_min) - (Rt - Rb)) / (H - (Rt - Rb))
    x = tau_inv((k + 0.5) / MS, MS)
    a = a_big * (1 - x) / (1 + x * a_big)
    d_s = (Rt - Rb) + min(a, a_big) * (H - (Rt - Rb))
    mu_s = max(-1.0, min(1.0, (H * H - d_s * d_s) / (2 * Rb * d_s)))
    nu = -1.0 + 2.0 * l / (NU - 1)
    spread = math.sqrt(max((1 - mu * mu) * (1 - mu_s * mu_s), 0))
    return r, mu, mu_s, min(max(nu, mu * mu_s - spread), mu * mu_s + spread), ground


def ray_vectors(r, mu, mu_s, nu):
    view = np.array([math.sqrt(max(1 - mu * mu, 0)), 0.0, mu])
    sx = (nu - mu * mu_s) / view[0] if view[0] > 1e-6 else 0.0
    sun = np.array([sx, math.sqrt(max(1 - sx * sx - mu_s * mu_s, 0)), mu_s])
    return np.array([0.0, 0.0, r]), view, sun / np.linalg.norm(sun)


def test_bruneton_single_scattering_table_against_single_scattering(runtime_factory):
    project, rt = render(runtime_factory, "sunrise", "bruneton", "rising", SCATTERING_ORDERS=1)
    atm = attributes_atmosphere(project)
    v = project.user_values["RENDERER"]
    size = tuple(int(s) for s in v["singleScatteringSize"])
    table = rt.read("singleRayleigh")[::-1]
    R, M, MS, NU = size
    checked = 0
    for i, j, k, l in [(0, M - 5, MS - 1, NU - 1), (2, M // 2 + 3, MS - 3, 2), (R // 2, 3 * M // 4, MS - 2, NU // 2),
                       (R - 1, M - 2, MS - 1, NU - 2), (1, M // 4, MS - 2, NU - 1), (R // 2, M // 8, MS - 4, 1),
                       (R - 2, M // 2 + 1, MS - 1, 3)]:
        r, mu, mu_s, nu, ground = bruneton_ray(i, j, k, l, size, atm, v["muSMin"])
        texel = table[i * M + j, l * MS + k]
        s_r, mie_red = texel[:3], texel[3]
        s_m = s_r * (mie_red / s_r[0]) * (atm.beta_rayleigh[0] / atm.beta_mie_scattering[0]) * (
            atm.beta_mie_scattering / atm.beta_rayleigh)
        lut = s_r * rayleigh.phase(nu) + s_m * mie.cornette_shanks_phase(nu, atm.g)
        origin, view, sun = ray_vectors(r, mu, mu_s, nu)
        exact = single_scattering(atm, origin, view[None], sun)[0]
        # 24 midpoint segments along the ray (the shadow edge exact) against a converged quadrature:
        # measured 0 - 0.28 %; the exactly tangent row is avoided (numerically, the reference may stop
        # that ray at the tangent point)
        np.testing.assert_allclose(lut, exact, rtol=0.005, err_msg=f"texel {(i, j, k, l)}: {(r, mu, mu_s, nu, ground)}")
        checked += 1
    assert checked == 7


def test_hillaire_sky_view_lut_against_single_scattering(runtime_factory):
    project, rt = render(runtime_factory, "sunrise", "hillaire", "high", MS_FACTOR=0.0)
    atm = attributes_atmosphere(project)
    cam = rt.cameras["Ground"].values
    sun_dir = -np.asarray(rt.lights["SunHigh"].values["DIRECTION"][:3])
    sun_dir /= np.linalg.norm(sun_dir)
    position = np.asarray(cam["POSITION"][:3])
    r = np.linalg.norm(position)
    mu_s = float(sun_dir @ position / r)
    ray_l, ray_m = rt.read("skyViewRayleigh")[::-1], rt.read("skyViewMie")[::-1]
    h, w = ray_l.shape[:2]
    beta = math.acos(math.sqrt(r * r - atm.planet_radius ** 2) / r)
    theta_h = math.pi - beta
    for i, j in [(0, 2), (3, h // 4), (w // 2, h // 2 - 2), (w - 1, 1), (w // 3, h // 2 - 1), (5, h - 3), (w - 2, h - 1)]:
        x, y = (min(max(tau_inv((k + 0.5) / n, n), 0.0), 1.0) for k, n in ((i, w), (j, h)))  # as the shader
        theta = theta_h * (1 - (1 - 2 * y) ** 2) if y < 0.5 else theta_h + beta * (2 * y - 1) ** 2
        phi = math.acos(1 - 2 * x * x)
        view = np.array([math.sin(theta) * math.cos(phi), math.sin(theta) * math.sin(phi), math.cos(theta)])
        sun = np.array([math.sqrt(1 - mu_s * mu_s), 0.0, mu_s])
        nu = float(view @ sun)
        lut = atm.sun_irradiance * (rayleigh.phase(nu) * ray_l[j, i, :3] + mie.cornette_shanks_phase(nu, atm.g) * ray_m[j, i, :3])
        exact = single_scattering(atm, np.array([0.0, 0.0, r]), view[None], sun)[0]
        # the default 10 samples growing quadratically from the camera, each at its segment's middle
        # with the energy-conserving step: measured within 0.54 % of the converged quadrature on these
        # rays (0.21 % with 16 samples)
        np.testing.assert_allclose(lut, exact, rtol=0.01, err_msg=f"texel {i},{j}: theta {math.degrees(theta):.2f}")


# ------------------------------------------------------------------------------ the skies
def sky_mask(project, pipeline, size, atm):
    from nauscat.physics.reference import camera_rays
    from nauscat.studies.reference import view_of

    cam, _ = view_of(project, pipeline)
    w, h = size
    rays = camera_rays(cam.values["POSITION"][:3], cam.values["VIEW"][:3], cam.values["UP"][:3], cam.values["FOV"], w, h)
    o = np.asarray(cam.values["POSITION"][:3], float)
    b = rays @ o
    c_in, c_out = o @ o - atm.planet_radius ** 2, o @ o - atm.top_radius ** 2
    misses = ~((b * b - c_in >= 0) & (-b + np.sqrt(np.maximum(b * b - c_in, 0)) > 0))
    through = (b * b - c_out > 0) & (-b + np.sqrt(np.maximum(b * b - c_out, 0)) > 0)
    mask = (misses & through).reshape(h, w)
    for _ in range(2):  # as the bench: 2 pixels from any edge (tessellated silhouettes)
        m = mask.copy()
        m[1:] &= mask[:-1]; m[:-1] &= mask[1:]; m[:, 1:] &= mask[:, :-1]; m[:, :-1] &= mask[:, 1:]
        mask = m
    return mask


# the bench's two seed views, the sun high, and the sun below the horizon (the globe's atmosphere is
# thinner than the bench's 2-pixel margin at these sizes: no pixel would be measured)
@functools.lru_cache(maxsize=None)
def reference_of(scene, pipeline, size):
    """The numpy single-scattering reference of a view (computed once for both ports)."""
    return reference_image(nauscat.load(str(REPO / "projects" / scene / "unity-perpixel.xml")), pipeline, size)


VIEWS = [("earth-from-space", "limb"), ("sunrise", "rising"), ("sunrise", "high"), ("sunrise", "below")]


@pytest.mark.parametrize("port", PORTS)
@pytest.mark.parametrize("scene, pipeline", VIEWS, ids=[f"{s}:{p}" for s, p in VIEWS])
def test_sky_with_single_scattering_only_matches_the_reference(runtime_factory, port, scene, pipeline):
    size = (64, 64)  # the limb's atmosphere must keep pixels past the 2-pixel margin
    project, rt = render(runtime_factory, scene, port, pipeline, size=size, **SINGLE_ONLY[port])
    sky = rt.read("sky")[..., :3].astype(np.float64)
    ref = reference_of(scene, pipeline, size)
    mask = sky_mask(project, pipeline, size, attributes_atmosphere(project))
    assert mask.sum() > 50
    rel_rmse = np.sqrt(np.mean((sky[mask] - ref[mask]) ** 2)) / np.sqrt(np.mean(ref[mask] ** 2))
    # issue 16's bar is 1 % (relative RMSE of the sky, linear radiance); measured at 128x128 with the
    # default tables: 0.03-0.4 % (0.4-0.8 % with the sun below the horizon, where only the sky above the
    # planet's shadow is lit and the tables' mu_s resolution near mu_s,min shows); 64x64 samples the same
    # functions at fewer pixels
    assert rel_rmse < 0.01, f"relative RMSE {rel_rmse:.4%}"


@pytest.mark.parametrize("port", PORTS)
def test_multiple_scattering_adds_light_order_by_order(runtime_factory, port):
    def sky(**d):
        _, rt = render(runtime_factory, "sunrise", port, "high", size=(24, 24), **{**SMALL[port], **d})
        return rt.read("sky")[..., :3].astype(np.float64).sum()

    if port == "bruneton":
        s1, s2, s3, s4 = (sky(SCATTERING_ORDERS=n) for n in (1, 2, 3, 4))
        # each order adds light, and less than the order before it (a white ground: slowly)
        assert s1 < s2 < s3 < s4
        assert 0 < s4 - s3 < s3 - s2 < s2 - s1
    else:
        single, full = sky(MS_FACTOR=0.0), sky()
        assert single * 1.01 < full < single * 2.0


# ------------------------------------------------------------------------------ NaN and Inf
def finite_everywhere(rt):
    for name in rt.targets():
        a = rt.read(name)
        if a.dtype.kind == "f":
            assert np.isfinite(a).all(), f"{name}: {np.count_nonzero(~np.isfinite(a))} NaN/Inf"


def edge_cases():
    """(id, defines, camera position (in units of the top radius along +z), view, sun towards)."""
    earth = dict(BOTTOM_RADIUS=6360.0, TOP_RADIUS=6420.0, RAYLEIGH_R=5.802e-3, RAYLEIGH_G=13.558e-3,
                 RAYLEIGH_B=33.1e-3, RAYLEIGH_SCALE_HEIGHT=8.0, MIE_SCATTERING=3.996e-3, MIE_EXTINCTION=4.44e-3,
                 MIE_SCALE_HEIGHT=1.2, MIE_G=0.8, SUN_IRRADIANCE=1.5)
    return [
        ("top boundary, horizontal", {}, 1.0, (1, 0, 0), (0.3, 0.2, 0.9)),
        ("top boundary, down", {}, 1.0, (0.3, 0, -1), (0.3, 0.2, 0.9)),
        ("just outside the top", {}, 1.0 + 1e-5, (1, 0, -0.05), (0.3, 0.2, 0.9)),
        ("below the horizon", {}, 1.0002 * 10 / 10.25 + 0.0, (1, 0, -0.3), (0.5, 0.0, 0.8)),
        ("sun below the horizon", {}, 10.01 / 10.25, (1, 0, 0.1), (0.9, 0.0, -0.45)),
        ("sun at the zenith, view at the zenith", {}, 10.01 / 10.25, (0, 0, 1), (0, 0, 1)),
        ("planet radius 1", dict(BOTTOM_RADIUS=1.0, TOP_RADIUS=1.025, RAYLEIGH_SCALE_HEIGHT=0.00625,
                                  MIE_SCALE_HEIGHT=0.00625), 1.001 / 1.025, (1, 0, 0.05), (0.9, 0, 0.3)),
        ("Earth, 6360 km, from the ground", earth, 6360.5 / 6420.0, (1, 0, 0.02), (0.9, 0, 0.1)),
        ("Earth, 6360 km, from space", earth, 1.2, (0, 0.3, -1), (0.9, 0, 0.4)),
        ("thin atmosphere", dict(TOP_RADIUS=10.01, RAYLEIGH_SCALE_HEIGHT=0.0025, MIE_SCALE_HEIGHT=0.0025),
         10.005 / 10.01, (1, 0, 0.0), (0.9, 0, 0.1)),
        ("thick atmosphere", dict(TOP_RADIUS=20.0, RAYLEIGH_SCALE_HEIGHT=2.5, MIE_SCALE_HEIGHT=2.5),
         10.5 / 20.0, (1, 0, 0.0), (0.9, 0, -0.2)),
        ("vacuum", dict(RAYLEIGH_R=0.0, RAYLEIGH_G=0.0, RAYLEIGH_B=0.0, MIE_SCATTERING=0.0, MIE_EXTINCTION=0.0),
         10.01 / 10.25, (1, 0, 0.1), (0.9, 0, 0.4)),
    ]


CASES = edge_cases()


@pytest.mark.parametrize("port", PORTS)
@pytest.mark.parametrize("case", CASES, ids=[c[0] for c in CASES])
def test_no_nan_or_inf_in_any_target(runtime_factory, port, case):
    _, defines, height, view, sun = case
    project = nauscat.load(project_path("sunrise", port), defines={**SMALL[port], **defines})
    top = project.user_values["RENDERER"]["topRadius"]
    rt = runtime_factory(project, size=(24, 24), pipeline="rising")
    cam = rt.cameras["Ground"].values
    cam["POSITION"] = (0.0, 0.0, height * top, 1.0)
    cam["VIEW"] = (*view, 0.0)
    cam["UP"] = (0.0, 1.0, 0.0, 0.0) if abs(view[2]) > 0.9 else (0.0, 0.0, 1.0, 0.0)
    cam["NEAR"], cam["FAR"] = 1e-4 * top, 10.0 * top
    s = np.asarray(sun, float)
    rt.lights["SunRising"].values["DIRECTION"] = (*(-s / np.linalg.norm(s)), 0.0)
    rt.render(2)  # the LUTs once, then a frame that reads them
    finite_everywhere(rt)
    if case[0] == "vacuum":  # no air: no light scattered, everything transmitted
        assert np.abs(rt.read("sky")[..., :3]).max() == 0.0
        assert np.allclose(rt.read("transmittance")[..., :3], 1.0)


@pytest.mark.parametrize("port, defines, words", [
    ("bruneton", dict(SCAT_WIDTH=100), "SCAT_WIDTH = SCAT_NU x SCAT_MU_S = 128"),
    ("bruneton", dict(J_MU=31, J_HEIGHT=248), "an even J_MU >= 4"),
    ("hillaire", dict(AP_SLICES=8), "AP_ATLAS_WIDTH must be AP_WIDTH x AP_SLICES = 128"),
])
def test_inconsistent_table_sizes_are_refused_with_the_constants_to_change(port, defines, words):
    """A study lint (validate and render run it): located at the project's atlas attribute."""
    from nauscat.studies import lints

    with pytest.raises(nauscat.LoadError) as err:
        nauscat.load(project_path("sunrise", port), defines=defines, lints=lints.ALL)
    assert words in str(err.value) and f"{port}.xml:" in str(err.value)


@pytest.mark.parametrize("port", PORTS)
@pytest.mark.parametrize("height", [0.01, 0.1, 0.2])
def test_no_seam_above_the_horizon(runtime_factory, port, height):
    """A column of 96 pixels 0.125 degrees apart across the horizon, with single scattering only:
    every ray that misses the planet matches the reference, up to the last one above the horizon
    (the 4D tables never blend their ground and sky halves; the sky-view lookups stay on the sky
    side), so the only jump is the horizon's own."""
    from nauscat.physics.reference import camera_rays

    project = nauscat.load(project_path("sunrise", port), defines=SINGLE_ONLY[port])
    atm = attributes_atmosphere(project)
    rt = runtime_factory(project, size=(4, 96), pipeline="high")
    r = atm.planet_radius + height
    dip = math.acos(atm.planet_radius / r)
    cam = rt.cameras["Ground"].values
    cam["POSITION"], cam["FOV"] = (0.0, 0.0, r, 1.0), 12.0
    cam["VIEW"] = (math.cos(dip), 0.0, -math.sin(dip), 0.0)
    rt.render(2)
    sky = rt.read("sky")[:, 1].astype(np.float64)
    rays = camera_rays(cam["POSITION"][:3], cam["VIEW"][:3], cam["UP"][:3], cam["FOV"], 4, 96).reshape(96, 4, 3)[:, 1]
    sun = -np.asarray(rt.lights["SunHigh"].values["DIRECTION"][:3])
    ref = single_scattering(atm, np.array([0.0, 0.0, r]), rays, sun / np.linalg.norm(sun))
    b = rays @ np.array([0.0, 0.0, r])
    misses = ~((b < 0) & (b * b - r * r + atm.planet_radius ** 2 >= 0))
    assert misses.sum() > 30 and (~misses).sum() > 30  # the horizon is in the column
    lit = misses & (sky[:, 3] > 0)
    assert lit[misses].all()  # every sky ray was drawn
    rel = np.abs(sky[lit, :3] / ref[lit] - 1.0).max(axis=1)
    # a blend with the rays that meet the ground would put the rows next to the horizon 70-120 % off.
    # Measured: Bruneton within 0.4 % everywhere; Hillaire 1.2-2.4 % on the last three rows and 1.2,
    # 3.7, 8.2 % at worst at heights 0.01, 0.1, 0.2: the 48 x 32 sky-view LUT's resolution away from
    # the seed view (2.7 % at 0.2 with 96 x 64)
    near, anywhere = (0.01, 0.01) if port == "bruneton" else (0.03, 0.10)
    assert rel[-3:].max() < near, f"next to the horizon: {rel[-3:].max():.3%}"
    assert rel.max() < anywhere, f"row {np.nonzero(lit)[0][rel.argmax()]}: {rel.max():.3%}"


@pytest.mark.parametrize("port", PORTS)
@pytest.mark.parametrize("scene, pipeline", [("earth-from-space", "limb"), ("sunrise", "rising")])
def test_renders_without_warnings(runtime_factory, scene, port, pipeline):
    """Every material binds exactly what its shader reads (a valueof feeding nothing, or a uniform
    fed by nothing, is a warning), from space and from inside the atmosphere."""
    project = nauscat.load(project_path(scene, port), defines=SMALL[port])
    rt = runtime_factory(project, size=(8, 8), pipeline=pipeline)
    rt.render(2)
    assert not project.diagnostics and not rt.diagnostics, [str(d) for d in (*project.diagnostics, *rt.diagnostics)]


@pytest.mark.parametrize("port", PORTS)
@pytest.mark.parametrize("scene, pipeline", [(s, p) for s, ps in SCENES.items() for p in ps])
def test_the_output_is_the_tone_mapped_composite(runtime_factory, scene, port, pipeline):
    """What the user sees: the ground where the ground pass drew it, the sky elsewhere, tone mapped
    with the project's exposure (a tonemap pass that keeps an uncleared depth buffer draws nothing:
    the output stayed black while every other target was right)."""
    project, rt = render(runtime_factory, scene, port, pipeline, size=(24, 16), frames=2)
    out = rt.read().astype(np.float64)[..., :3]
    ground, sky = rt.read("ground").astype(np.float64), rt.read("sky").astype(np.float64)
    L = np.where(ground[..., 3:] > 0, ground[..., :3], sky[..., :3] * sky[..., 3:])
    exposure = float(project.user_values["RENDERER"]["fExposure"])
    expected = 255.0 * (1.0 - np.exp(-exposure * L))
    assert np.abs(out - expected).max() <= 1.0
    assert out.max() > 20  # something is drawn
