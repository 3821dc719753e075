"""The ports against their originals (docs/fidelity.md): each deviation from Scrawk's Unity project or
O'Neil's GPU Gems 2 demo that changes pixels, shown by a render.

- the Unity port's sunrise at Scrawk's scale (radius 10000, camera 1 up) against the radius-10
  variant: the ground shaders' unscaled camera-density term makes the ground depend on the radius;
- float32 at radius 10000: absolute against camera-relative positions;
- the GPU Gems demo's sky replaces what is behind it (no blending), its background is one
  moon-glow quad (the star field is the gpugems-stars.xml extension), and its ground texture is
  mapped with the sphere's texture coordinates (not the Cg path's texRECT mapping).
Real renders on the session's EGL context, small images."""
from __future__ import annotations

import math
import shutil

import numpy as np
import pytest
from PIL import Image

from nauscat.geometry.transforms import CameraMatrices
from tests.conftest import REPO
from tests.test_scattering_scenes import pixel_rays, render, sphere_hit

SPACE = REPO / "projects" / "earth-from-space"
SUNRISE = REPO / "projects" / "sunrise"
SIZE = (64, 48)
SCRAWK_GROUND = np.array([20.0, 60.0, 8.0])  # Scrawk's "from the ground" screenshot, read by eye
WAVELENGTH = np.array([0.650, 0.570, 0.475])


def copy_tree(tmp_path, *projects):
    """The named project folders, projects/common and shaders/ copied to tmp_path (so a test can swap a
    texture or a shader without touching the repository); returns tmp_path/projects."""
    for name in (*projects, "common"):
        shutil.copytree(REPO / "projects" / name, tmp_path / "projects" / name)
    shutil.copytree(REPO / "shaders", tmp_path / "shaders")
    shutil.copy(REPO / ".nauscat-root", tmp_path)  # the tree's scenes share shaders/, as in the repository
    return tmp_path / "projects"


def swap_shaders(mlib_path, replacements: dict[str, str]):
    """Rewrite a copied material library: shader file paths replaced."""
    text = mlib_path.read_text()
    for old, new in replacements.items():
        assert text.count(old) >= 1, old
        text = text.replace(old, new)
    mlib_path.write_text(text)


# ------------------------------------------------------------------ the Unity port's sunrise scale

def oneil_ground_from_atmosphere(cam, pos, inner, outer, sun, samples=2, esun=20.0, kr=0.0025, km=0.0010,
                                 consistent=False):
    """O'Neil's GroundFromAtmosphere (as Scrawk's shader has it, scale() with 0.25) in float64 for
    one ground point, then Scrawk's fragment c0 + (0.1, 0.4, 0.1) c1. `consistent` replaces the
    camera-density term exp((Ri - h)/fScaleDepth), written in unscaled units, by the scaled
    exp((Ri - h)/(fScaleDepth (Ro - Ri))) every other density uses."""
    def scale(c):
        x = 1.0 - c
        return 0.25 * math.exp(-0.00287 + x * (0.459 + x * (3.83 + x * (-6.80 + x * 5.25))))

    inv = 1.0 / WAVELENGTH ** 4
    ext = inv * kr * 4 * math.pi + km * 4 * math.pi
    f_scale = 1.0 / (outer - inner)
    ray = pos - cam
    far = np.linalg.norm(ray)
    ray = ray / far
    height = np.linalg.norm(cam)
    depth0 = math.exp((inner - height) * (f_scale / 0.25 if consistent else 1.0 / 0.25))
    normal = pos / np.linalg.norm(pos)
    camera_scale, light_scale = scale(-ray @ normal), scale(sun @ normal)
    step = far / samples
    front = np.zeros(3)
    attenuate = np.ones(3)
    for i in range(samples):
        point = cam + ray * step * (i + 0.5)
        depth = math.exp(f_scale / 0.25 * (inner - np.linalg.norm(point)))
        attenuate = np.exp(-(depth * (light_scale + camera_scale) - depth0 * camera_scale) * ext)
        front += attenuate * depth * step * f_scale
    c0 = front * (inv * kr * esun + km * esun)
    return c0 + np.array([0.1, 0.4, 0.1]) * attenuate


def depth_points(rt, depth_name, size):
    """World positions of the pixel centres from a depth attachment (what was rasterised)."""
    w, h = size
    cam = next(c for c in rt.cameras.values() if c.name == "Ground").values
    mats = CameraMatrices(cam, w / h)
    depth = rt.read(depth_name)[..., 0].astype(np.float64)
    x = (np.arange(w) + 0.5) / w * 2 - 1
    y = 1 - (np.arange(h) + 0.5) / h * 2
    X, Y = np.meshgrid(x, y)
    clip = np.stack([X, Y, 2 * depth - 1, np.ones_like(X)], axis=-1)
    world = clip @ np.linalg.inv(mats.projection_view).T
    return world[..., :3] / world[..., 3:]


def test_the_ground_depends_on_the_radius_as_the_unscaled_term_says(runtime_factory):
    """Scrawk's scale gives his dark green ground, the radius-10 variant a bright one: the same
    shaders, only the radius and the camera height differ. The cause is the term exp((Ri - h) /
    fScaleDepth) in unscaled units: exp(-4) = 0.018 from 1 unit up, exp(-0.04) = 0.96 from 0.01 up."""
    means = {}
    for port in ("unity", "unity-r10"):
        rt = render(runtime_factory, SUNRISE / f"{port}.xml", "high", size=SIZE)
        out = rt.read()[..., :3].astype(float)
        ground = rt.read("ground")[..., 3] > 0
        first = int(np.argmax(ground[:, SIZE[0] // 2]))
        lower = np.zeros_like(ground)
        lower[first + 2:, SIZE[0] // 4: 3 * SIZE[0] // 4] = True  # the middle half, below the horizon rows
        assert (ground & lower).sum() >= 200
        means[port] = out[ground & lower].mean(axis=0)
    faithful, r10 = means["unity"], means["unity-r10"]
    # the screenshot is a JPEG read by eye, and the ground runs from 48 to 72 in green between the
    # horizon and the bottom row: the mean within 10 levels per channel of it
    assert np.abs(faithful - SCRAWK_GROUND).max() <= 10, faithful
    assert faithful[1] > 2.5 * faithful[0] and faithful[1] > 4 * faithful[2]  # dark green
    assert r10[1] > 130 and r10[2] > 100 and r10[2] > 8 * faithful[2], r10  # bright blue-green
    assert math.exp((10000.0 - 10001.0) / 0.25) == pytest.approx(0.0183, abs=1e-4)
    assert math.exp((10.0 - 10.01) / 0.25) == pytest.approx(0.961, abs=1e-3)


@pytest.mark.parametrize("port, inner, outer", [("unity", 10000.0, 10250.0), ("unity-r10", 10.0, 10.25)])
def test_per_pixel_ground_is_the_formula_with_the_unscaled_term(runtime_factory, tmp_path, port, inner, outer):
    """The same scene with Scrawk's ground math evaluated per pixel (the unity-perpixel shaders) is
    O'Neil's formula as written, in float64, at every ground pixel to within float32 rounding; the
    scaled (consistent) term would give another ground (up to 2.6 times brighter at radius 10000,
    where the unscaled term is exp(-4)). And the
    faithful per-vertex port, with rings 7.7 units apart around the camera, is within one 8-bit level
    of the per-pixel evaluation on average."""
    projects = copy_tree(tmp_path, "sunrise")
    mlib = projects / "sunrise" / "unity.mlib"
    pp = projects / "sunrise" / "pp.mlib"
    pp.write_text(mlib.read_text())
    shaders = "../../shaders/"
    swap_shaders(pp, {f'vs="{shaders}unity/GroundFromAtmosphere.vert" ps="{shaders}unity/GroundFromAtmosphere.frag"':
                      f'vs="{shaders}common/world.vert" ps="{shaders}unity-perpixel/GroundFromAtmosphere.frag"'})
    xml = projects / "sunrise" / f"{port}-pp.xml"
    xml.write_text((projects / "sunrise" / f"{port}.xml").read_text().replace('filename="unity.mlib"',
                                                                               'filename="pp.mlib"'))
    per_pixel = render(runtime_factory, xml, "high", size=SIZE)
    per_vertex = render(runtime_factory, SUNRISE / f"{port}.xml", "high", size=SIZE)
    cam = np.asarray(per_pixel.cameras["Ground"].values["POSITION"][:3], float)
    sun = -np.asarray(per_pixel.lights["SunHigh"].values["DIRECTION"][:3], float)
    sun /= np.linalg.norm(sun)
    points = depth_points(per_pixel, "groundDepth", SIZE)  # the rasterised facets, not the sphere
    gpu = per_pixel.read("ground")[..., :3].astype(np.float64)
    drawn = per_pixel.read("ground")[..., 3] > 0
    horizon = math.sqrt(cam @ cam - inner * inner)
    checked = 0
    ratios = []
    for row in range(0, SIZE[1], 3):
        for col in range(0, SIZE[0], 7):
            if not drawn[row, col] or np.linalg.norm(points[row, col] - cam) > 0.5 * horizon:
                continue  # the near half of the ground: 24-bit depth places the far half too coarsely
            expected = oneil_ground_from_atmosphere(cam, points[row, col], inner, outer, sun)
            # float32 world positions at radius 1e4 are 1e-3 apart, the camera 1 unit up: of 60 pixels the
            # median is 2e-4 off, the worst 2.0e-3 on Nau3D's sphere mesh (1.6e-3 on the one before)
            np.testing.assert_allclose(gpu[row, col], expected, rtol=3e-3, atol=2e-4)
            consistent = oneil_ground_from_atmosphere(cam, points[row, col], inner, outer, sun, consistent=True)
            ratios.append(consistent[1] / expected[1])
            checked += 1
    assert checked >= 20
    if port == "unity":  # the scaled term would light this ground 1.2 to 2.6 times brighter in green
        assert min(ratios) > 1.2 and max(ratios) > 2.0, (min(ratios), max(ratios))
    else:  # at radius 10 the unscaled term under-attenuates: the scaled one would be darker
        assert max(ratios) < 1.0, max(ratios)
    if port == "unity":  # the faithful port's tessellation (4096 rings) is fine enough for its ground
        a = per_vertex.read()[..., :3].astype(int)
        b = per_pixel.read()[..., :3].astype(int)
        ground = drawn & (per_vertex.read("ground")[..., 3] > 0)
        assert np.abs(a - b)[ground].mean() <= 1.0


def test_float32_at_radius_10000_loses_no_visible_precision(runtime_factory, tmp_path):
    """The faithful port computes the ray as (planet-centred vertex) - (camera) in float32 like the
    original; at radius 10000 both are about 1e4, 1e-3 apart at best. The same view with the vertex
    taken relative to the camera in double precision (shaders/unity/camera-relative/): at most 1e-3
    relative difference in the float targets, one 8-bit level in the output, on a few pixels."""
    projects = copy_tree(tmp_path, "sunrise")
    mlib = projects / "sunrise" / "unity.mlib"
    swap_shaders(mlib, {'vs="../../shaders/unity/GroundFromAtmosphere.vert"':
                        'vs="../../shaders/unity/camera-relative/GroundFromAtmosphere.vert"',
                        'vs="../../shaders/unity/SkyFromAtmosphere.vert"':
                        'vs="../../shaders/unity/camera-relative/SkyFromAtmosphere.vert"'})
    for stage in ("rising", "high"):
        absolute = render(runtime_factory, SUNRISE / "unity.xml", stage, size=SIZE)
        relative = render(runtime_factory, projects / "sunrise" / "unity.xml", stage, size=SIZE)
        for target in ("ground", "sky"):
            a = absolute.read(target)[..., :3].astype(np.float64)
            r = relative.read(target)[..., :3].astype(np.float64)
            assert np.abs(r).max() > 0.05
            assert (np.abs(a - r) / np.maximum(np.abs(r), 1e-2)).max() < 1e-3, (stage, target)
        out_a = absolute.read()[..., :3].astype(int)
        out_r = relative.read()[..., :3].astype(int)
        assert np.abs(out_a - out_r).max() <= 1
        assert (np.abs(out_a - out_r).max(axis=2) > 0).mean() < 0.01


# ------------------------------------------------------------------------------- the GPU Gems demo

def tone(x, exposure=2.0):
    return 255.0 * (1.0 - np.exp(-exposure * x))


def layered(rt):
    """What the demo's single buffer holds: the sky where it was drawn, else the ground, else space."""
    sky, ground, space = (rt.read(n).astype(np.float64) for n in ("sky", "ground", "space"))
    return np.where(sky[..., 3:] > 0, sky[..., :3], np.where(ground[..., 3:] > 0, ground[..., :3], space[..., :3]))


def moon_behind_the_limb(rt):
    """A camera from which the moon-glow quad (z = -50) sits just outside the planet's limb, behind
    the atmosphere's ring: 16.55 units off the axis at z = 30, looking at the moon, FOV 4 degrees."""
    cam = rt.cameras["Globe"].values
    pos = np.array([16.55, 0.0, 30.0])
    view = np.array([0.0, 0.0, -50.0]) - pos
    cam.update(POSITION=(*pos, 1.0), VIEW=(*(view / np.linalg.norm(view)), 0.0), UP=(0.0, 1.0, 0.0, 0.0),
               FOV=4.0)


def test_the_demo_sky_replaces_the_moon_behind_it(runtime_factory):
    """O'Neil's demo draws the sky with blending off: behind the atmosphere's ring the moon glow is
    gone, beside it the moon shows. The output is exactly the layered passes, tone-mapped; adding the
    sky (what nauscat did before, gpugems-stars.xml still does) would brighten the ring."""
    rt = render(runtime_factory, SPACE / "gpugems.xml", "globe", size=(64, 64), tweak=moon_behind_the_limb)
    out = rt.read()[..., :3].astype(float)
    np.testing.assert_allclose(out, tone(layered(rt)), atol=1.0)
    space = rt.read("space")[..., :3].max(axis=2)
    sky = rt.read("sky")[..., 3] > 0
    ground = rt.read("ground")[..., 3] > 0
    behind_sky = (space > 0.05) & sky
    beside = (space > 0.05) & ~sky & ~ground
    assert behind_sky.sum() >= 10 and beside.sum() >= 10 and ((space > 0.05) & ground).sum() >= 10
    added = tone(rt.read("sky")[..., :3] + rt.read("space")[..., :3])
    assert (added - out)[behind_sky].max() >= 40  # the blend the demo leaves off would show the moon
    assert np.abs(out - tone(rt.read("space")[..., :3]))[beside].max() <= 1.0  # the moon itself, beside


def test_no_stars_in_daylight_in_the_demo_only_in_the_extension(runtime_factory):
    """From the ground the demo's sky covers everything above the horizon (no stars at +25 degrees);
    the star-field extension adds the sky over the stars, which then show in full daylight."""
    demo = render(runtime_factory, SUNRISE / "gpugems.xml", "high", size=SIZE)
    stars = render(runtime_factory, SUNRISE / "gpugems-stars.xml", "high", size=SIZE)
    out = demo.read()[..., :3].astype(float)
    sky = demo.read("sky")[..., 3] > 0
    assert sky.mean() > 0.3
    np.testing.assert_allclose(out, tone(layered(demo)), atol=1.0)
    assert demo.read("space")[..., :3].max() == 0  # the moon is below the ground from here
    starry = stars.read("space")[..., :3].max(axis=2) > 0.2
    assert (starry & sky).sum() >= 5
    brighter = stars.read()[..., :3].astype(float) - out
    assert brighter[starry & sky].max() >= 20
    np.testing.assert_array_equal(stars.read("sky")[..., :3], demo.read("sky")[..., :3])  # the same sky


def glow_texture() -> np.ndarray:
    """CPixelBuffer::MakeGlow2D(40, 0.1) on 256 x 256: round(192 exp(-40 max(0, r - 0.1))) / 255."""
    n = 256
    x = ((n - 1) * 0.5 - np.arange(n)) / (n - 1)
    r = np.hypot(x[None, :], x[:, None])
    return np.floor(np.exp(-40.0 * np.maximum(0.0, r - 0.1)) * 192.0 + 0.5) / 255.0


def bilinear(texture, s, t):
    n = texture.shape[0]
    u, v = s * n - 0.5, t * n - 0.5
    i, j = np.floor(u).astype(int), np.floor(v).astype(int)
    fu, fv = u - i, v - j
    def at(a, b):
        return texture[np.clip(b, 0, n - 1), np.clip(a, 0, n - 1)]
    bottom = (1 - fu) * at(i, j) + fu * at(i + 1, j)
    top = (1 - fu) * at(i, j + 1) + fu * at(i + 1, j + 1)
    return (1 - fv) * bottom + fv * top


def test_moon_glow_quad_is_the_demo_texture_at_z_minus_50(runtime_factory):
    """The space pass of the demo holds one 8 x 8 quad at z = -50 with the MakeGlow2D texture; from
    space SpaceFromSpace's attenuation is 1 here (it evaluates the density at the camera's height,
    e^-324), so every pixel is the texture, bilinear as GL_LINEAR reads it; nothing else is drawn
    (no star field)."""
    def aim(rt):
        cam = rt.cameras["Globe"].values
        pos = np.asarray(cam["POSITION"][:3], float)
        view = np.array([0.0, 0.0, -50.0]) - pos
        cam.update(VIEW=(*(view / np.linalg.norm(view)), 0.0), UP=(0.0, 1.0, 0.0, 0.0), FOV=2.0)

    size = (64, 64)
    rt = render(runtime_factory, SPACE / "gpugems.xml", "globe", size=size, tweak=aim)
    space = rt.read("space")[..., :3].astype(np.float64)
    cam = rt.cameras["Globe"].values
    rays = pixel_rays(cam, size)
    origin = np.asarray(cam["POSITION"][:3], float)
    t = (-50.0 - origin[2]) / rays[..., 2]
    hit = origin + t[..., None] * rays
    on_quad = (np.abs(hit[..., 0]) < 4) & (np.abs(hit[..., 1]) < 4)
    expected = np.where(on_quad, bilinear(glow_texture(), (hit[..., 0] / 4 + 1) / 2, (hit[..., 1] / 4 + 1) / 2), 0.0)
    assert expected.max() == pytest.approx(192 / 255) and (expected > 0.5).sum() >= 100
    np.testing.assert_allclose(space, np.repeat(expected[..., None], 3, axis=2), atol=2e-3)


def test_ground_texture_follows_the_sphere_coordinates_not_the_cg_rect_mapping(runtime_factory, tmp_path):
    """A deliberate deviation: the ground texture is read at the sphere's texture coordinates (u the
    longitude, as the demo's GLSL path reads gluSphere's), not at the Cg path's texRECT coordinate
    500 (x/p + 0.5). With eight red/green bands of longitude the ground's colour follows the
    longitude of each pixel's ground point; a planar x mapping would pick another band for many."""
    projects = copy_tree(tmp_path, "earth-from-space")
    bands = np.zeros((4, 64, 3), np.uint8)
    for k in range(8):
        bands[:, 8 * k: 8 * k + 8] = (255, 0, 0) if k % 2 == 0 else (0, 255, 0)
    Image.fromarray(bands).save(projects / "common" / "earth.png")
    size = (80, 80)
    rt = render(runtime_factory, projects / "earth-from-space" / "gpugems.xml", "globe", size=size)
    ground = rt.read("ground")[..., :3].astype(np.float64)
    cam = rt.cameras["Globe"].values
    rays = pixel_rays(cam, size)
    t = sphere_hit(cam["POSITION"], rays, 10.0)
    hit = np.asarray(cam["POSITION"][:3]) + np.nan_to_num(t)[..., None] * rays
    u = (np.arctan2(hit[..., 0], hit[..., 2]) / (2 * np.pi)) % 1.0  # the sphere: u = 0 at +z, growing to +x
    band = np.floor(u * 8).astype(int)
    away_from_edges = np.abs(u * 8 - np.round(u * 8)) > 0.15
    lit = ~np.isnan(t) & away_from_edges & (ground.max(axis=2) > 0.3)
    assert lit.sum() >= 100
    red = ground[..., 0] > ground[..., 1]
    assert (red[lit] == (band[lit] % 2 == 0)).mean() > 0.98
    s = np.clip(hit[..., 0] / 10.0 + 0.5, 0.0, 1.0)  # O'Neil's texRECT s, normalised and clamped
    assert ((np.floor(s * 8).astype(int) % 2) != (band % 2))[lit].mean() > 0.25
