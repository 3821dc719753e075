"""Nau3D's built-in scene primitives, generated as Meshes (counter-clockwise front faces)."""
from __future__ import annotations

import math

import numpy as np

from .mesh import Mesh

DEFAULT_MATERIAL = "__Light Grey"


def _mesh(name: str, material: str, pos, normal, uv, tangent, indices) -> Mesh:
    pos = np.asarray(pos, np.float32).reshape(-1, 3)
    attrs = {
        "position": np.hstack([pos, np.ones((len(pos), 1), np.float32)]),
        "normal": np.asarray(normal, np.float32).reshape(-1, 3),
        "texCoord0": np.asarray(uv, np.float32).reshape(-1, 2),
        "tangent": np.asarray(tangent, np.float32).reshape(-1, 4),
    }
    return Mesh(name, material, "TRIANGLES", attrs, np.asarray(indices, np.uint32).reshape(-1))


def _plane_grid(normal, u_axis, cells: int, half: float):
    """Vertices and triangles of a (cells x cells) square facing `normal`.

    v_axis = normal x u_axis, so u x v = normal: walking corners in (u, v) order
    (0,0) (1,0) (1,1) (0,1) is counter-clockwise seen from the side the normal points to.
    """
    n = np.asarray(normal, np.float64)
    u = np.asarray(u_axis, np.float64)
    v = np.cross(n, u)
    s = np.linspace(0.0, 1.0, cells + 1)
    ss, tt = np.meshgrid(s, s)  # rows follow v, columns follow u
    ss, tt = ss.reshape(-1), tt.reshape(-1)
    pos = ((2 * ss - 1)[:, None] * u + (2 * tt - 1)[:, None] * v) * half
    uv = np.stack([ss, tt], axis=1)
    count = len(ss)
    normals = np.tile(n, (count, 1))
    tangents = np.tile(np.append(u, 1.0), (count, 1))
    row = cells + 1
    i, j = np.meshgrid(np.arange(cells), np.arange(cells), indexing="ij")
    a = (i * row + j).reshape(-1)
    b, c, d = a + 1, a + row + 1, a + row
    tris = np.stack([a, b, c, a, c, d], axis=1).reshape(-1)
    return pos, normals, uv, tangents, tris


def _count(value, what: str, minimum: int) -> int:
    """An integer parameter >= minimum; integral floats are accepted since XML gives text."""
    try:
        number = int(value)
        ok = number == value and not isinstance(value, bool)
    except (TypeError, ValueError, OverflowError):
        ok = False
    if not ok or number < minimum:
        raise ValueError(f"{what} must be an integer >= {minimum}, got {value!r}")
    return number


def box(material: str = DEFAULT_MATERIAL) -> Mesh:
    """Cube spanning [-1,1]^3: 4 vertices per face so normals stay flat, 36 indices."""
    faces = [  # (outward normal, direction texCoord s grows along)
        ((1, 0, 0), (0, 0, -1)),
        ((-1, 0, 0), (0, 0, 1)),
        ((0, 1, 0), (1, 0, 0)),
        ((0, -1, 0), (1, 0, 0)),
        ((0, 0, 1), (1, 0, 0)),
        ((0, 0, -1), (-1, 0, 0)),
    ]
    parts = []
    for k, (n, u) in enumerate(faces):
        pos, nor, uv, tan, tris = _plane_grid(n, u, 1, 1.0)
        pos = pos + np.asarray(n, np.float64)  # push the face out to its side of the cube
        parts.append((pos, nor, uv, tan, tris + 4 * k))
    cols = list(zip(*parts))
    return _mesh("box", material, *(np.concatenate(c) for c in cols))


def square(material: str = DEFAULT_MATERIAL) -> Mesh:
    """Unit-half-size quad in the XZ plane (y=0), facing +Y."""
    return _mesh("square", material, *_plane_grid((0, 1, 0), (1, 0, 0), 1, 1.0))


def grid(divisions: int = 10, length: float = 1.0, material: str = DEFAULT_MATERIAL) -> Mesh:
    """Square of side `length` in the XZ plane centred at the origin, facing +Y."""
    divisions = _count(divisions, "grid divisions", 1)
    try:
        length = float(length)
    except (TypeError, ValueError):
        raise ValueError(f"grid length must be a number > 0, got {length!r}") from None
    if not (length > 0.0 and math.isfinite(length)):
        raise ValueError(f"grid length must be a number > 0, got {length!r}")
    return _mesh("grid", material, *_plane_grid((0, 1, 0), (1, 0, 0), divisions, length / 2.0))


def sphere(slices: int = 10, stacks: int = 10, material: str = DEFAULT_MATERIAL) -> Mesh:
    """Unit sphere of `slices` x `stacks` quads on a (stacks + 1) x (slices + 1) vertex grid, as Nau3D's
    sphere.cpp builds it (the same vertices and the same diagonal in each quad, so that what a shader
    computes per vertex interpolates to the same pixels: bench/results/parity/nau3d-port.md).

    The seam column is duplicated (first and last slice coincide) so texCoord0 can run
    0..1 in both directions; row 0 is the south pole (y=-1), so t grows upwards.
    Pole rows collapse to one point: their triangles are degenerate but harmless.
    """
    slices = _count(slices, "sphere slices", 3) + 1  # Nau3D's sphere.cpp: SLICES segments, SLICES + 1 columns
    stacks = _count(stacks, "sphere stacks", 2) + 1
    s = np.arange(slices) / (slices - 1)
    t = np.arange(stacks) / (stacks - 1)
    ss, tt = np.meshgrid(s, t)  # rows = stacks, columns = slices
    phi = 2.0 * np.pi * ss
    theta = np.pi * tt
    r = np.sin(theta)
    # At phi=0 the point is +Z and increasing phi moves towards +X: seen from outside
    # with +Y up, s grows to the right, so the texture is not mirrored.
    pos = np.stack([r * np.sin(phi), -np.cos(theta), r * np.cos(phi)], axis=-1).reshape(-1, 3)
    # Snap the analytic poles/seam so every vertex is exactly on the unit sphere.
    pos /= np.linalg.norm(pos, axis=1, keepdims=True)
    tangent = np.stack([np.cos(phi), np.zeros_like(phi), -np.sin(phi), np.ones_like(phi)], axis=-1)
    uv = np.stack([ss, tt], axis=-1).reshape(-1, 2)
    i, j = np.meshgrid(np.arange(stacks - 1), np.arange(slices - 1), indexing="ij")
    a = (i * slices + j).reshape(-1)
    b, c, d = a + 1, a + slices + 1, a + slices
    # each quad cut along its (i, j+1)-(i+1, j) diagonal, as Nau3D's: per-vertex colours interpolate alike
    tris = np.stack([a, b, d, b, c, d], axis=1).reshape(-1)
    return _mesh("sphere", material, pos, pos, uv, tangent.reshape(-1, 4), tris)


def axis(material: str = "__Emission White") -> Mesh:
    """Three unit lines from the origin along +X (red), +Y (green), +Z (blue)."""
    ends = np.eye(3, dtype=np.float32)
    pos = np.zeros((6, 4), np.float32)
    pos[1::2, :3] = ends
    pos[:, 3] = 1.0
    color = np.ones((6, 4), np.float32)
    color[:, :3] = np.repeat(ends, 2, axis=0)
    attrs = {
        "position": pos,
        "normal": np.tile(np.array([0.0, 1.0, 0.0], np.float32), (6, 1)),
        "texCoord0": np.zeros((6, 2), np.float32),
        "color": color,
    }
    return Mesh("axis", material, "LINES", attrs, np.arange(6, dtype=np.uint32))
