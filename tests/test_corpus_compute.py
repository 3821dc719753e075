"""Nau3D's own projects that compute passes, image load/store, buffers, atomic counters and uniform
blocks unlock, rendered with their real shaders (read in place from the corpus) and checked by what
they must draw: the contour (Laplacian) of the project's own texture computed again in numpy, the
buffer's colour stripes, counters that agree with the image, a spot light's cone. Renders are at
most 128 x 128; the projects load without --lenient unless a file they name is missing from the
corpus (image load store: one unused texture)."""
from __future__ import annotations

import os
import re
import shutil
from pathlib import Path

import numpy as np
import pytest

import nauscat

CORPUS = Path(os.environ.get("NAUSCAT_CORPUS", Path(__file__).resolve().parents[1].parent / "shared" / "nau3d-projects"))
MODELS = CORPUS.parent / "models"
pytestmark = [pytest.mark.corpus, pytest.mark.skipif(not CORPUS.is_dir(), reason=f"the Nau3D corpus is not at {CORPUS}")]


def source_texels() -> np.ndarray:
    """CuboEstrada.tif as the GPU holds it: texel [y, x], row 0 at the bottom, in [0, 1]."""
    from PIL import Image

    with Image.open(CORPUS / "computeShader" / "textures" / "CuboEstrada.tif") as img:
        return np.asarray(img.convert("RGBA"))[::-1].astype(np.float64) / 255.0


def shifted(t: np.ndarray, dx: int, dy: int) -> np.ndarray:
    """t[y + dy, x + dx] (wrapping at the edges, which the checks below never reach)."""
    return np.roll(np.roll(t, -dy, axis=0), -dx, axis=1)


NEIGHBOURS = [(dx, dy) for dx in (-1, 0, 1) for dy in (-1, 0, 1) if dx or dy]


def laplacian(t: np.ndarray, taps=NEIGHBOURS) -> np.ndarray:
    return 8.0 * t - sum(shifted(t, dx, dy) for dx, dy in taps)


def unorm8(x: np.ndarray) -> np.ndarray:
    """What an RGBA8 image stores for a float: clamped to [0, 1], rounded to 1/255."""
    return np.round(np.clip(x, 0.0, 1.0) * 255.0)


def shown_at_128(stored: np.ndarray) -> np.ndarray:
    """A 512² texture drawn by a quad onto 128²: pixel centre (i + 0.5)/128 is texel coordinate
    4i + 1.5, halfway between texels 4i+1 and 4i+2 on each axis, so bilinear filtering averages 4."""
    return (stored[1::4, 1::4] + stored[2::4, 1::4] + stored[1::4, 2::4] + stored[2::4, 2::4]) / 4.0


def bottom_up(rt, name: str = "output") -> np.ndarray:
    return rt.read(name)[::-1].astype(np.float64)


# ------------------------------------------------------------------------------------ computeShader
# contour.comp (local size 1) stores at gid + (1, 1) and, as written, subtracts the texel below twice
# and never the one above; contour2..16 (local sizes 2..16, shared memory and barrier()) compute the
# 8-neighbour Laplacian at gid
CONTOUR_1_TAPS = [(-1, -1), (-1, 0), (-1, 1), (0, -1), (0, -1), (1, -1), (1, 0), (1, 1)]


@pytest.mark.parametrize("pipeline", ["LS = 1", "LS = 2", "LS = 4", "LS = 8", "LS = 16"])
def test_compute_contour_is_the_laplacian_of_the_image(runtime_factory, pipeline):
    project = nauscat.load(str(CORPUS / "computeShader" / "computeShaderBufferTest.xml"))
    assert [w.message for w in project.warnings] == ["<interface> (Nau3D's GUI windows and widgets) is ignored: "
                                                     "nauscat has no GUI"]
    rt = runtime_factory(project, size=(128, 128), pipeline=pipeline)
    rt.render()
    src = source_texels()
    if pipeline == "LS = 1":
        expected = np.zeros_like(src)
        expected[1:, 1:] = unorm8(laplacian(src, CONTOUR_1_TAPS))[1:, 1:]
    else:
        expected = unorm8(laplacian(src))
    image = bottom_up(rt, "Compute::tex")
    # every texel the compute shader stored, exactly (the outer ring reads outside the texture)
    np.testing.assert_array_equal(image[1:-1, 1:-1], expected[1:-1, 1:-1])
    # edges where the image has them: the contour is bright on a small part of the image only
    edges = expected[..., :3].max(axis=2) > 128
    assert 0.01 < edges.mean() < 0.5
    # the quad shows it: bilinear filtering of 8-bit texels is exact to one level
    assert np.abs(bottom_up(rt) - shown_at_128(expected)).max() <= 1.0
    assert not rt.diagnostics


# ------------------------------------------------------------------------------------ imageProcessing
def test_image_processing_three_ways_agree_with_the_laplacian(runtime_factory):
    """Immediate: the fragment shader fetches texel ivec2(uv * 512) = 4i + 2 at 128²; Render Target:
    the same at 512² into a target, shown at 128²; Image Texture: the fragment shader stores into an
    image, only at the texels it fetched, and a quad shows the image."""
    path = str(CORPUS / "imageProcessing" / "imageProcStandard.xml")
    lap = unorm8(laplacian(source_texels()))
    out = {}
    for pipeline in ("Immediate", "Render Target", "Image Texture"):
        rt = runtime_factory(nauscat.load(path), size=(128, 128), pipeline=pipeline)
        rt.render()
        out[pipeline] = bottom_up(rt)
        if pipeline == "Image Texture":
            image = bottom_up(rt, "ImageProcessing::tex")
        assert not rt.diagnostics
    np.testing.assert_array_equal(out["Immediate"], lap[2::4, 2::4])
    assert np.abs(out["Render Target"] - shown_at_128(lap)).max() <= 1.0
    stored = np.zeros(image.shape[:2], bool)
    stored[2::4, 2::4] = True
    np.testing.assert_array_equal(image[2::4, 2::4], out["Immediate"])  # the image holds what was drawn...
    assert not image[~stored].any()  # ... and nothing else: the image starts at zero
    assert np.abs(out["Image Texture"] - image[2::4, 2::4] / 4.0).max() <= 1.0  # one texel of four shown


# ------------------------------------------------------------------------------------ testBuffer
def test_a_buffer_written_by_one_pass_is_shown_by_the_next(runtime_factory):
    """fillBuffer writes color[x * 512 + y] = red, green or blue by y % 3 from every fragment of a
    512² target (and discards); showBuffer reads color[4i+2 .. ] for output pixel (i, j)."""
    rt = runtime_factory(nauscat.load(str(CORPUS / "testBuffer" / "testBuffer.xml")), size=(128, 128))
    rt.render()
    buffer = np.frombuffer(rt.gpu.read_bytes("Buffer::test"), np.float32).reshape(512, 512, 4)  # [x][y]
    stripes = np.eye(4)[np.arange(512) % 3]  # by y
    np.testing.assert_array_equal(buffer, np.broadcast_to(stripes, (512, 512, 4)))
    j = np.arange(128)[:, None].repeat(128, axis=1)
    expected = np.eye(4)[(4 * j + 2) % 3] * 255
    np.testing.assert_array_equal(bottom_up(rt), expected)
    assert not rt.diagnostics


# ------------------------------------------------------------------------------------ with models
def copy_with_models(tmp: Path, folder: str, models: dict[str, str]) -> Path:
    """The corpus project's folder beside a models folder holding `models` (name there -> file in
    the shared models), as its ../../models/... paths expect; textures a model's MTL names but the
    shared models lack are made as small flat SGI images."""
    from PIL import Image

    dst = tmp / "projects" / folder
    shutil.copytree(CORPUS / folder, dst)
    for there, here in models.items():
        (tmp / "models" / there).parent.mkdir(parents=True, exist_ok=True)
        shutil.copy(MODELS / here, tmp / "models" / there)
        mtl = MODELS / here.replace(".obj", ".mtl")
        if mtl.exists():
            shutil.copy(mtl, tmp / "models" / there.replace(".obj", ".mtl"))
            for i, name in enumerate(sorted(set(re.findall(r"map_Kd\s+(\S+)", mtl.read_text())))):
                target = (tmp / "models" / there).parent / name
                target.parent.mkdir(parents=True, exist_ok=True)
                Image.new("RGB", (4, 4), (200, 60 * i, 40)).save(target, format="SGI")
    return dst


def test_atomic_counters_count_the_pixels_by_their_dominant_colour(tmp_path, runtime_factory):
    """atomics2: a quad counts, per pixel of the drawn bench, which channel is largest (counters
    0-2) and every pixel (counter 3), cleared BY_FRAME: the counts are the image's own."""
    folder = copy_with_models(tmp_path, "atomics", {"ntg-bench/bench.obj": "bench.obj"})
    project = nauscat.load(str(folder / "atomics2.xml"), allow_outside=[str(tmp_path / "models")])
    rt = runtime_factory(project, size=(128, 128))
    rt.render(3)
    red, green, blue, total = rt.gpu.get("atomics::test", 0, "UINT", 4)
    rgb = rt.read()[..., :3].astype(int)
    top = rgb.max(axis=2)
    is_red = top == rgb[..., 0]
    is_green = ~is_red & (top == rgb[..., 1])
    assert total == 128 * 128 and red + green + blue == total  # one frame's worth: BY_FRAME cleared them
    # the shader classifies the filtered float colour, the image holds it rounded to 8 bits: a tie
    # broken differently by the rounding moves a pixel between classes, rarely
    assert abs(red - int(is_red.sum())) <= 0.002 * total and abs(green - int(is_green.sum())) <= 0.002 * total
    assert green > 0  # the bench's legs


def test_injected_atomic_counters_count_the_benchs_fragments(tmp_path, runtime_factory):
    """atomics: an injection map gives every material of the bench the counting shader and the
    counter buffer: every fragment drawn (hidden ones too: the counting shader runs before the depth
    test) is counted once in counter 3 and once by its dominant colour."""
    folder = copy_with_models(tmp_path, "atomics", {"ntg-bench/bench.obj": "bench.obj"})
    project = nauscat.load(str(folder / "atomics.xml"), allow_outside=[str(tmp_path / "models")])
    rt = runtime_factory(project, size=(128, 128))
    rt.render(2)
    red, green, blue, total = rt.gpu.get("atomics::test", 0, "UINT", 4)
    rgb = rt.read()[..., :3].astype(float)
    covered = np.abs(rgb - np.array([0.2, 0.2, 0.4]) * 255).max(axis=2) > 2
    assert red + green + blue == total and total >= covered.sum() > 100
    assert red > green and red > blue  # the bench's seat is red-brown (Kd 0.5 0.08 0.04)


def test_image_load_store_mirrors_what_the_quad_draws(tmp_path, runtime_factory):
    """The left half samples the model's render and stores every fragment into an image as it draws
    it (the image CLEARed first); the right half shows that image. At 128 x 64 the left viewport is
    64², so the image holds the left half exactly in its first 64² texels; the right viewport shows
    the 512² image at 1/8 scale: its first 8² pixels average 2 x 2 texels of the copy."""
    folder = copy_with_models(tmp_path, "image load store test", {"al.obj": "al.obj"})
    project = nauscat.load(str(folder / "image load store.xml"), lenient=True, allow_outside=[str(tmp_path / "models")])
    missing = [w for w in project.warnings if "not found" in w.message]
    assert len(missing) == 1 and "AL01_Grade1.tif" in missing[0].message  # a texture no material uses
    rt = runtime_factory(project, size=(128, 64))
    rt.render(2)
    out, image = bottom_up(rt), bottom_up(rt, "Image Load Store::tex")
    left, right = out[:, :64], out[:, 64:]
    assert (left[..., :3].sum(axis=2) > 0).mean() > 0.1  # the model is there
    np.testing.assert_array_equal(image[:64, :64], left)
    assert not image[64:].any() and not image[:, 64:].any()
    # texel coordinate of right-half pixel i: (i + 0.5) * 8 - 0.5 = 8i + 3.5: texels 8i+3 and 8i+4
    expected = (image[3:64:8, 3:64:8] + image[4:64:8, 3:64:8] + image[3:64:8, 4:64:8] + image[4:64:8, 4:64:8]) / 4
    assert np.abs(right[:8, :8] - expected).max() <= 1.0
    assert not right[8:].any() and not right[:, 8:].any()


# ------------------------------------------------------------------------------------ uniform blocks
def test_the_spot_lights_cone_comes_through_its_uniform_blocks(runtime_factory):
    """spotLight: matrices, material and light reach the shaders only through the blocks Matrices,
    Material and LightSpot. Outside the cone every surface is exactly a quarter of its own diffuse
    colour (the grey floor: 0.25 x 0.75 = 48/255), inside it is lit, with nothing in between (the
    cone's edge is a step); a narrower cone (SPOT_CUTOFF, a cosine, raised) lights fewer pixels."""
    # lenient: the library names shaders/pointLight.vert and others whose files are pointlight.vert...,
    # found only ignoring case; Nau3D stops there (tests/test_parity.py)
    project = nauscat.load(str(CORPUS / "lighting" / "spotLight.xml"), lenient=True, allow_outside=[str(MODELS)])
    rt = runtime_factory(project, size=(128, 128))
    rgb = rt.render().read()[..., :3].astype(int)
    grey = (rgb[..., 0] == rgb[..., 1]) & (rgb[..., 1] == rgb[..., 2]) & (rgb[..., 0] < 250)  # floor, not sky
    floor = rgb[grey][:, 0]
    outside, inside = (floor == 48).sum(), (floor > 48).sum()
    assert outside > 0.2 * grey.sum() and inside > 0.1 * grey.sum()
    assert floor.min() == 48 and floor[floor > 48].min() > 80  # no value between unlit and lit
    red = np.round(np.array([0.6712, 0.15837, 0.0]) * 0.25 * 255)  # the ball's own Kd, a quarter of it
    assert np.all(rgb == red, axis=2).sum() > 100  # each object's Material block is its own
    rt.lights["Sun"].values["SPOT_CUTOFF"] = 0.9
    narrower = rt.render().read()[..., :3].astype(int)[grey][:, 0]
    assert 0 < (narrower > 48).sum() < inside
    quarter_colour = [d for d in rt.diagnostics if "keeps zeros" in d.message]
    assert sorted(d.message.split("'")[1] for d in quarter_colour) == ["ambient", "emissive", "texCount"]


def test_the_point_light_follows_its_light_block(runtime_factory):
    """pointLight: the floor is lit by the light at LIGHT Sun POSITION (block Lights); moving the light
    (the runtime's copy, as a script would) moves the brightest part of the floor the same way on
    screen, and the image changes only because the block was uploaded again."""
    # lenient: the library names shaders/pointLight.vert and others whose files are pointlight.vert...,
    # found only ignoring case; Nau3D stops there (tests/test_parity.py)
    project = nauscat.load(str(CORPUS / "lighting" / "pointLight.xml"), lenient=True, allow_outside=[str(MODELS)])
    rt = runtime_factory(project, size=(128, 128))

    def brightest_floor_column():
        rgb = rt.render().read()[..., :3].astype(int)
        grey = (rgb[..., 0] == rgb[..., 1]) & (rgb[..., 1] == rgb[..., 2]) & (rgb[..., 0] < 250)
        level = np.where(grey, rgb[..., 0], 0)
        ys, xs = np.nonzero(level >= np.percentile(level[grey], 95))
        return xs.mean(), level[grey].min()
    x0, lowest = brightest_floor_column()
    assert lowest > 48  # everywhere on the floor lit more than the 0.25 x diffuse floor value
    cam = rt.cameras["MainCamera"].values
    view, up = np.array(cam["VIEW"][:3]), np.array([0.0, 1.0, 0.0])
    right = np.cross(view, up) / np.linalg.norm(np.cross(view, up))  # screen right, in world space
    rt.lights["Sun"].values["POSITION"] = (*(np.array([0.0, 0.5, 0.0]) + 0.6 * right), 1.0)
    x1, _ = brightest_floor_column()
    assert x1 > x0 + 5
