"""The scattering scenes rendered headless at small sizes: physical properties of the images, no
NaN/Inf anywhere, and small golden images.

Each pass writes its own float target (`ground`, `sky`, and `space` in the GPU Gems demo): display
values for the ports that tone-map in their shaders, linear radiance for the demo. Whole-image colours
are read from the 8-bit output."""
from __future__ import annotations

import math
import os
import shutil
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

import nauscat
from nauscat.geometry.transforms import CameraMatrices
from tests.conftest import REPO

SPACE = REPO / "projects" / "earth-from-space"
SUNRISE = REPO / "projects" / "sunrise"
GOLDEN = Path(__file__).parent / "golden"
SPACE_PORTS = ["unity", "unity-perpixel", "nau", "gpugems"]
SUNRISE_PORTS = ["unity", "unity-r10", "unity-perpixel", "gpugems"]
N = 64  # test image size


def render(runtime_factory, path, pipeline, size=(N, N), keep=(), tweak=None):
    project = nauscat.load(str(path))
    rt = runtime_factory(project, size=size, pipeline=pipeline,
                         keep=tuple(project.find_attachment(k) for k in keep))
    if tweak:
        tweak(rt)
    return rt.render()


def pixel_rays(camera_values: dict, size: tuple[int, int]) -> np.ndarray:
    """World-space unit rays through pixel centres, (H, W, 3), top row first."""
    w, h = size
    mats = CameraMatrices(camera_values, w / h)
    x = (np.arange(w) + 0.5) / w * 2 - 1
    y = 1 - (np.arange(h) + 0.5) / h * 2
    X, Y = np.meshgrid(x, y)
    clip = np.stack([X, Y, np.ones_like(X), np.ones_like(X)], axis=-1)
    world = clip @ np.linalg.inv(mats.projection_view).T
    points = world[..., :3] / world[..., 3:]
    rays = points - np.asarray(camera_values["POSITION"][:3])
    return rays / np.linalg.norm(rays, axis=-1, keepdims=True)


def sphere_hit(origin, rays, radius):
    """Distance to the near intersection with a centred sphere, NaN where the ray misses."""
    o = np.asarray(origin[:3], float)
    b = rays @ o
    c = o @ o - radius * radius
    disc = b * b - c
    with np.errstate(invalid="ignore"):
        return np.where(disc >= 0, -b - np.sqrt(disc), np.nan)


# ------------------------------------------------------------------------------------ from space

@pytest.mark.parametrize("port", ["unity", "nau"])
def test_planet_disc_matches_the_camera_projection(runtime_factory, port):
    rt = render(runtime_factory, SPACE / f"{port}.xml", "globe")
    depth = rt.read("groundDepth")[..., 0]
    cam = rt.cameras["Globe"].values
    d = math.dist(cam["POSITION"][:3], (0, 0, 0))
    # a sphere of radius 10 seen from distance d spans asin(10/d); perspective maps it to tan()
    expected = math.tan(math.asin(10.0 / d)) / math.tan(math.radians(cam["FOV"] / 2)) * N / 2
    measured = math.sqrt((depth < 1.0).sum() / math.pi)
    assert abs(measured - expected) <= 1.0, (measured, expected)


@pytest.mark.parametrize("port", SPACE_PORTS)
def test_lit_limb_is_a_blue_rim_and_the_night_side_is_dark(runtime_factory, port):
    size = (96, 96)
    rt = render(runtime_factory, SPACE / f"{port}.xml", "globe", size=size)
    out = rt.read()[..., :3].astype(float)
    cam = rt.cameras["Globe"].values
    rays = pixel_rays(cam, size)
    to_sun = -np.asarray(rt.lights["Sun"].values["DIRECTION"][:3])
    to_sun /= np.linalg.norm(to_sun)
    ground = sphere_hit(cam["POSITION"], rays, 10.0)
    sky = sphere_hit(cam["POSITION"], rays, 10.25)
    # closest approach of each ray to the centre: the rim is where it passes through the atmosphere
    pos = np.asarray(cam["POSITION"][:3])
    closest = pos - (rays @ pos)[..., None] * rays
    rim = np.isnan(ground) & ~np.isnan(sky) & (np.linalg.norm(closest, axis=-1) > 10.05)
    lit_rim = rim & ((closest / np.linalg.norm(closest, axis=-1, keepdims=True)) @ to_sun > 0.5)
    assert lit_rim.sum() >= 5
    rim_colour = out[lit_rim].mean(axis=0)
    assert rim_colour[2] > rim_colour[0] and rim_colour[2] > 30, rim_colour  # blue, and well above black
    # the night side: ground points facing away from the sun
    hit = pos + np.nan_to_num(ground)[..., None] * rays
    normal = hit / 10.0
    night = ~np.isnan(ground) & (normal @ to_sun < -0.4)
    day = ~np.isnan(ground) & (normal @ to_sun > 0.7)
    assert night.sum() >= 20 and day.sum() >= 20
    assert out[night].mean() < 0.25 * out[day].mean()  # the plain lit port: ambient 0.2 against 0.9+
    space = np.isnan(sky)
    # black space around the planet: the demo's only background, the moon-glow quad, is behind the
    # planet in this view (the star field is gpugems-stars.xml, an extension)
    assert out[space].max() <= 2


def test_nau_ground_is_plain_lambert_without_atmospheric_tint(runtime_factory, tmp_path):
    """With a white albedo the 2016 port's ground is exactly lambert + ambient and grey; the
    Unity port's ground through the atmosphere is tinted."""
    for name in ("earth-from-space", "common", "../shaders"):
        src = (REPO / "projects" / name).resolve()
        shutil.copytree(src, tmp_path / ("shaders" if name == "../shaders" else f"projects/{name}"))
    shutil.copy(REPO / ".nauscat-root", tmp_path)  # the tree's scenes share shaders/, as in the repository
    Image.new("RGB", (8, 4), (255, 255, 255)).save(tmp_path / "projects" / "common" / "earth.png")
    size = (80, 80)
    results = {}
    for port in ("nau", "unity"):
        rt = render(runtime_factory, tmp_path / "projects" / "earth-from-space" / f"{port}.xml", "globe", size=size)
        results[port] = (rt.read("ground")[..., :3].astype(np.float64), rt)
    radiance, rt = results["nau"]
    cam = rt.cameras["Globe"].values
    rays = pixel_rays(cam, size)
    t = sphere_hit(cam["POSITION"], rays, 10.0)
    inside = ~np.isnan(t) & (t < np.nanmin(t) + 4.0)  # away from the silhouette
    normal = (np.asarray(cam["POSITION"][:3]) + np.nan_to_num(t)[..., None] * rays) / 10.0
    to_sun = -np.asarray(rt.lights["Sun"].values["DIRECTION"][:3])
    to_sun /= np.linalg.norm(to_sun)
    expected = np.clip(normal @ to_sun, 0, None) + 0.2  # white light, LIGHT AMBIENT 0.2
    got = radiance[inside]
    assert np.abs(got - expected[inside][:, None]).max() < 0.03  # tessellation of 96x64 facets
    assert np.abs(got[:, 0] - got[:, 2]).max() < 1e-6  # grey: no tint at all
    unity = results["unity"][0][inside]
    assert (unity[:, 2] - unity[:, 0]).mean() > 0.05  # the Unity port's ground is tinted blue


def test_space_atmosphere_switch_follows_the_camera(runtime_factory):
    """The same project, camera moved inside the atmosphere: the FromAtmosphere maps take over."""
    def inside(rt):
        rt.cameras["Globe"].values.update(POSITION=(0.0, 10.1, 0.0, 1.0), VIEW=(0.0, 0.0, 1.0, 0.0))
    rt = render(runtime_factory, SPACE / "unity.xml", "globe", tweak=inside)
    run = next(r for r in rt.runs if r.pass_.name == "sky")
    (switch, items), = run.items.items()
    # maps: the planet's depth (always), SkyFromSpace (outside), SkyFromAtmosphere (inside)
    assert switch == (True, False, True)
    assert [i.material.name for i in items] == ["Unity::depthOnly", "Unity::SkyFromAtmosphere"]
    sky = rt.read()[: N // 3, :, :3].astype(float).mean(axis=(0, 1))
    assert sky[2] > sky[0]  # a blue sky seen from inside
    rt.cameras["Globe"].values.update(POSITION=(0.0, 4.0, 30.0, 1.0), VIEW=(0.0, -0.13, -0.99, 0.0))
    rt.render()
    assert set(run.items) == {(True, False, True), (True, True, False)}


# ------------------------------------------------------------------------------------- sunrise

HORIZON_SIZE = (96, 72)


def sky_samples(rt, size=HORIZON_SIZE):
    """Output pixels with their elevation above the true horizontal and their angle to the sun."""
    cam = rt.cameras["Ground"].values
    rays = pixel_rays(cam, size)
    zenith = np.asarray(cam["POSITION"][:3]) / np.linalg.norm(cam["POSITION"][:3])
    elevation = np.degrees(np.arcsin(rays @ zenith))
    return rays, elevation


def local_frame(rt, light="SunHigh"):
    """The camera's zenith and the horizontal unit vector towards the sun (the scenes differ in
    which world axis is up: +z at radius 10, +y at Scrawk's radius 10000)."""
    zenith = np.asarray(rt.cameras["Ground"].values["POSITION"][:3], float)
    zenith /= np.linalg.norm(zenith)
    sun = -np.asarray(rt.lights[light].values["DIRECTION"][:3], float)
    towards = sun - (sun @ zenith) * zenith
    return zenith, towards / np.linalg.norm(towards)


def look(elevation_deg, towards_sun=True, zenith_view=False):
    """A tweak turning the ground camera: at `elevation_deg` above the horizontal, towards the sun's
    azimuth or away from it; or straight up."""
    def tweak(rt):
        zenith, ahead = local_frame(rt)
        if zenith_view:
            view, up = zenith, ahead
        else:
            e = math.radians(elevation_deg)
            view, up = math.cos(e) * (ahead if towards_sun else -ahead) + math.sin(e) * zenith, zenith
        rt.cameras["Ground"].values.update(VIEW=(*view, 0.0), UP=(*up, 0.0))
    return tweak


@pytest.mark.parametrize("port", SUNRISE_PORTS)
def test_zenith_is_blue_and_the_sky_brighter_towards_the_sun(runtime_factory, port):
    up = render(runtime_factory, SUNRISE / f"{port}.xml", "high", tweak=look(90, zenith_view=True))
    zenith = up.read()[N // 2 - 2:N // 2 + 2, N // 2 - 2:N // 2 + 2, :3].astype(float).mean(axis=(0, 1))
    assert zenith[2] > zenith[1] > zenith[0], zenith
    towards = render(runtime_factory, SUNRISE / f"{port}.xml", "high", tweak=look(20))
    away = render(runtime_factory, SUNRISE / f"{port}.xml", "high", tweak=look(20, towards_sun=False))
    centre = slice(N // 2 - 4, N // 2 + 4)
    bright_towards = towards.read()[centre, centre, :3].astype(float).sum()
    bright_away = away.read()[centre, centre, :3].astype(float).sum()
    assert bright_towards > 1.2 * bright_away


@pytest.mark.parametrize("port", SUNRISE_PORTS)
def test_sunrise_horizon_is_redder_and_the_sky_darker_before_it(runtime_factory, port):
    stages = {}
    for stage in ("below", "rising", "high"):
        rt = render(runtime_factory, SUNRISE / f"{port}.xml", stage, size=HORIZON_SIZE)
        stages[stage] = rt
    rays, elevation = sky_samples(stages["rising"])
    columns = np.abs(np.arange(HORIZON_SIZE[0]) - HORIZON_SIZE[0] / 2) < HORIZON_SIZE[0] / 8  # towards the sun
    # the sky is where the planet was not drawn: from 0.01 above radius 10 the horizon dips 2.56
    # degrees, so everything above -1.5 is sky; from 1 above radius 10000 it dips only 0.81
    open_sky = stages["rising"].read("ground")[..., 3] == 0
    near_horizon = (elevation > -1.5) & (elevation < 3.0) & columns[None, :] & open_sky
    sky = (elevation > -1.5) & open_sky

    def ratio(rt):
        c = rt.read()[..., :3].astype(np.float64)[near_horizon].mean(axis=0)
        return c[0] / max(c[2], 1e-9)

    assert near_horizon.sum() >= 10
    assert ratio(stages["rising"]) > 1.15 * ratio(stages["high"])
    brightness = {s: stages[s].read()[..., :3].astype(float)[sky].mean() for s in stages}
    assert brightness["below"] < 0.8 * brightness["rising"], brightness


@pytest.mark.parametrize("port, radius, height", [("unity", 10000.0, 1.0), ("unity-r10", 10.0, 0.01)])
def test_the_visible_horizon_dips_as_the_scale_says(runtime_factory, port, radius, height):
    """Where the ground starts in the centre column: the horizon dip acos(R / (R + h)), 0.81 degrees
    at Scrawk's scale and 2.56 at radius 10, lies between the last sky row and the first ground row
    (to within half a pixel: 0.83 and 1.08 degrees here)."""
    rt = render(runtime_factory, SUNRISE / f"{port}.xml", "high", size=HORIZON_SIZE)
    rays, elevation = sky_samples(rt)
    column = HORIZON_SIZE[0] // 2
    first_ground = int(np.argmax(rt.read("ground")[:, column, 3] > 0))
    expected = -math.degrees(math.acos(radius / (radius + height)))
    pixel = elevation[first_ground - 1, column] - elevation[first_ground, column]
    ground_row, sky_row = elevation[first_ground, column], elevation[first_ground - 1, column]
    assert ground_row <= expected + 0.5 * pixel, (ground_row, expected)
    assert sky_row >= expected - 0.5 * pixel, (sky_row, expected)


# ------------------------------------------------------------------------------ every scene, all

ALL_SCENES = [(SPACE / f"{p}.xml", pl) for p in SPACE_PORTS + ["gpugems-stars"] for pl in ("globe", "close")] + \
             [(SUNRISE / f"{p}.xml", pl) for p in SUNRISE_PORTS + ["gpugems-stars"]
              for pl in ("below", "rising", "high")]


@pytest.mark.parametrize("path, pipeline", ALL_SCENES, ids=[f"{p.parent.name}/{p.stem}:{pl}" for p, pl in ALL_SCENES])
def test_no_nan_or_inf_in_any_float_target(runtime_factory, path, pipeline):
    rt = render(runtime_factory, path, pipeline, size=(48, 48))
    floats = [name for name in rt.targets() if name != "output" and rt.read(name).dtype == np.float32
              and not name.endswith("Depth")]
    assert {n.partition("::")[2] for n in floats} >= {"ground", "sky"}
    for name in floats:
        values = rt.read(name)
        assert np.isfinite(values).all(), f"{name}: {(~np.isfinite(values)).sum()} non-finite values"
    assert max(rt.read(n)[..., :3].max() for n in floats) > 0.05  # and something was drawn


GOLDEN_SCENES = [(SPACE, "unity", "globe"), (SPACE, "nau", "globe"), (SPACE, "gpugems", "close"),
                 (SPACE, "gpugems-stars", "close"), (SPACE, "unity-perpixel", "close"),
                 (SUNRISE, "unity", "rising"), (SUNRISE, "unity", "high"), (SUNRISE, "unity-r10", "rising"),
                 (SUNRISE, "gpugems", "below"), (SUNRISE, "gpugems-stars", "below")]


@pytest.mark.parametrize("folder, port, pipeline", GOLDEN_SCENES,
                         ids=[f"{f.name}-{p}-{pl}" for f, p, pl in GOLDEN_SCENES])
def test_golden_images(runtime_factory, folder, port, pipeline):
    """64x64 outputs against committed PNGs. On this renderer the match is exact; the tolerance
    (at most 6 levels of 255, on at most 1 % of the pixels more than 2 levels) leaves room for
    another driver's float rounding, not for a change in the method."""
    out = render(runtime_factory, folder / f"{port}.xml", pipeline).read()[..., :3]
    golden = GOLDEN / f"{folder.name}-{port}-{pipeline}.png"
    if os.environ.get("NAUSCAT_UPDATE_GOLDEN") or not golden.exists():
        Image.fromarray(out).save(golden)
        if not os.environ.get("NAUSCAT_UPDATE_GOLDEN"):
            pytest.fail(f"golden image {golden.name} was missing: written now, check and commit it")
    ref = np.asarray(Image.open(golden).convert("RGB")).astype(int)
    diff = np.abs(out.astype(int) - ref)
    assert diff.max() <= 6, f"max difference {diff.max()} levels"
    assert (diff.max(axis=2) > 2).mean() <= 0.01
