"""Make the procedural textures the scattering scenes use (deterministic; run from anywhere):

    python projects/common/make_textures.py

earth.png: an equirectangular 256x128 planet (oceans, land, ice caps) — any albedo map will do,
the scattering is what the scenes are about. stars.png: a sparse star field for the space shaders.
"""
from pathlib import Path

import numpy as np
from PIL import Image

HERE = Path(__file__).resolve().parent


def earth(width: int = 256, height: int = 128, seed: int = 7) -> np.ndarray:
    rng = np.random.default_rng(seed)
    lon = (np.arange(width) + 0.5) / width * 2 * np.pi
    lat = (0.5 - (np.arange(height) + 0.5) / height) * np.pi  # row 0 is the north pole
    lon, lat = np.meshgrid(lon, lat)
    x, y, z = np.cos(lat) * np.cos(lon), np.sin(lat), np.cos(lat) * np.sin(lon)
    field = np.zeros_like(x)
    for octave in range(1, 6):  # smooth noise on the sphere: random plane waves, octave by octave
        for _ in range(6):
            k = rng.normal(size=3)
            k *= (1.5 + octave * 1.5) / np.linalg.norm(k)
            field += np.sin(k[0] * x + k[1] * y + k[2] * z + rng.uniform(0, 2 * np.pi)) / octave
    land = field > 0.6
    ocean = np.array([0.04, 0.10, 0.26])
    green = np.array([0.16, 0.27, 0.08])
    desert = np.array([0.45, 0.38, 0.22])
    dryness = np.clip((np.abs(np.degrees(lat)) - 10) / 25, 0, 1) * np.clip((40 - np.abs(np.degrees(lat))) / 15, 0, 1)
    land_colour = green * (1 - dryness[..., None]) + desert * dryness[..., None]
    rgb = np.where(land[..., None], land_colour, ocean)
    ice = np.abs(np.degrees(lat)) > 78 - 3 * np.sin(3 * lon)
    rgb = np.where(ice[..., None], np.array([0.85, 0.88, 0.90]), rgb)
    return (np.clip(rgb, 0, 1) * 255 + 0.5).astype(np.uint8)


def stars(width: int = 512, height: int = 256, seed: int = 11, count: int = 700) -> np.ndarray:
    rng = np.random.default_rng(seed)
    img = np.zeros((height, width, 3), np.float64)
    # uniform on the sphere: latitude from arcsin of a uniform variable
    rows = ((0.5 - np.arcsin(rng.uniform(-1, 1, count)) / np.pi) * height).astype(int).clip(0, height - 1)
    cols = rng.integers(0, width, count)
    brightness = rng.uniform(0.2, 1.0, count) ** 3
    tint = np.stack([np.ones(count), rng.uniform(0.85, 1.0, count), rng.uniform(0.75, 1.0, count)], axis=1)
    img[rows, cols] = brightness[:, None] * tint
    return (np.clip(img, 0, 1) * 255 + 0.5).astype(np.uint8)


if __name__ == "__main__":
    Image.fromarray(earth()).save(HERE / "earth.png", optimize=True)
    Image.fromarray(stars()).save(HERE / "stars.png", optimize=True)
    print("wrote", HERE / "earth.png", "and", HERE / "stars.png")
