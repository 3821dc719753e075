"""CPU-side mesh data: named vertex attribute arrays plus optional indices, no GL involved."""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

Color4 = tuple[float, float, float, float]


@dataclass
class Mesh:
    """One drawable piece of geometry with a single material.

    Attribute names are Nau3D's vertex attribute names so the renderer can bind them to
    shader inputs directly: 'position' (N,4) with w=1, 'normal' (N,3), 'texCoord0' (N,2),
    optionally 'tangent' (N,4, w = handedness) and 'color' (N,4).
    """

    name: str
    material: str
    primitive: str  # "TRIANGLES" or "LINES"
    attributes: dict[str, np.ndarray] = field(default_factory=dict)
    indices: np.ndarray | None = None
    poses: object | None = None  # an Ogre pose animation (ogreposes.MeshPoses), run on ANIMATE

    @property
    def vertex_count(self) -> int:
        pos = self.attributes.get("position")
        return 0 if pos is None else int(pos.shape[0])

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """Axis-aligned (min xyz, max xyz) of the positions; zeros for an empty mesh."""
        pos = self.attributes.get("position")
        if pos is None or pos.shape[0] == 0:
            return np.zeros(3, np.float32), np.zeros(3, np.float32)
        xyz = pos[:, :3]
        return xyz.min(axis=0).astype(np.float32), xyz.max(axis=0).astype(np.float32)

    def transformed(self, matrix) -> "Mesh":
        """A copy with the 4x4 `matrix` (column-vector convention, p' = M p) baked in."""
        m = np.asarray(matrix, dtype=np.float64).reshape(4, 4)
        m3 = m[:3, :3]
        attrs = {k: v.copy() for k, v in self.attributes.items()}

        if "position" in attrs:
            p = attrs["position"].astype(np.float64)
            p4 = np.empty((p.shape[0], 4))
            p4[:, :3] = p[:, :3]
            p4[:, 3] = 1.0
            out = p4 @ m.T
            w = out[:, 3:4]
            # Projective matrices are legal in a scene file; divide so w stays 1.
            safe = np.where(np.abs(w) > 1e-30, w, 1.0)
            out[:, :3] /= safe
            out[:, 3] = 1.0
            attrs["position"] = out.astype(np.float32)

        det = float(np.linalg.det(m3))
        if "normal" in attrs:
            # Inverse-transpose keeps normals perpendicular under non-uniform scale; pinv
            # avoids an exception for a degenerate (zero-scale) matrix.
            nm = (np.linalg.inv(m3) if abs(det) > 1e-300 else np.linalg.pinv(m3)).T
            attrs["normal"] = normalize(attrs["normal"].astype(np.float64) @ nm.T).astype(np.float32)

        if "tangent" in attrs:
            t = attrs["tangent"].astype(np.float64)
            t[:, :3] = normalize(t[:, :3] @ m3.T)
            if det < 0:
                t[:, 3] = -t[:, 3]  # a mirror flips the bitangent's handedness
            attrs["tangent"] = t.astype(np.float32)

        indices = None if self.indices is None else self.indices.copy()
        if det < 0 and self.primitive == "TRIANGLES":
            # A mirror reverses winding; swap two corners so front faces stay CCW.
            if indices is not None:
                tri = indices[: len(indices) // 3 * 3].reshape(-1, 3)
                indices = tri[:, [0, 2, 1]].reshape(-1).astype(np.uint32)
            else:
                n = self.vertex_count // 3 * 3
                order = np.arange(n).reshape(-1, 3)[:, [0, 2, 1]].reshape(-1)
                for k, v in attrs.items():
                    attrs[k] = v[order]
        return Mesh(self.name, self.material, self.primitive, attrs, indices)


def normalize(v: np.ndarray) -> np.ndarray:
    """Row-wise unit vectors; zero rows stay zero instead of becoming NaN."""
    length = np.linalg.norm(v, axis=1, keepdims=True)
    return np.divide(v, length, out=np.zeros_like(v), where=length > 1e-30)


@dataclass
class MtlMaterial:
    """One `newmtl` block of a Wavefront MTL file, with Wavefront/Nau3D defaults."""

    name: str
    ambient: Color4 = (0.2, 0.2, 0.2, 1.0)
    diffuse: Color4 = (0.8, 0.8, 0.8, 1.0)  # diffuse[3] carries the 'd' opacity
    specular: Color4 = (0.0, 0.0, 0.0, 1.0)
    emission: Color4 = (0.0, 0.0, 0.0, 1.0)
    shininess: float = 0.0
    diffuse_texture: str | None = None  # absolute path, forward slashes; texture unit 0
    # further textures by unit (Assimp's height map in unit 1, normal map in unit 2, as Nau3D binds them)
    extra_textures: dict[int, str] = field(default_factory=dict)
    source: str | None = None  # the file that defines this material (the MTL, the model), for messages


def smooth_normals(positions: np.ndarray, triangles: np.ndarray) -> np.ndarray:
    """Area-weighted vertex normals of an indexed triangle list: each triangle's unnormalised cross
    product (twice its area along its normal) summed into its three corners, then normalised; a
    vertex only degenerate triangles touch gets +z."""
    p = np.asarray(positions, np.float64)[:, :3]
    tri = np.asarray(triangles, np.int64).reshape(-1, 3)
    cross = np.cross(p[tri[:, 1]] - p[tri[:, 0]], p[tri[:, 2]] - p[tri[:, 0]])
    acc = np.zeros((len(p), 3))
    for c in range(3):
        for k in range(3):
            acc[:, c] += np.bincount(tri[:, k], weights=cross[:, c], minlength=len(p))
    out = normalize(acc)
    out[~out.any(axis=1)] = (0.0, 0.0, 1.0)
    return out.astype(np.float32)


def tangents(pos: np.ndarray, normal: np.ndarray, uv: np.ndarray, indices: np.ndarray) -> np.ndarray:
    """Per-vertex tangents (xyz) with bitangent handedness in w, from texture coordinates."""
    tri = indices.reshape(-1, 3).astype(np.int64)
    p0, p1, p2 = pos[tri[:, 0]], pos[tri[:, 1]], pos[tri[:, 2]]
    w0, w1, w2 = uv[tri[:, 0]], uv[tri[:, 1]], uv[tri[:, 2]]
    e1, e2 = p1 - p0, p2 - p0
    d1, d2 = w1 - w0, w2 - w0
    det = d1[:, 0] * d2[:, 1] - d2[:, 0] * d1[:, 1]
    inv = np.divide(1.0, det, out=np.zeros_like(det), where=np.abs(det) > 1e-20)
    t = (e1 * d2[:, 1:2] - e2 * d1[:, 1:2]) * inv[:, None]
    b = (e2 * d1[:, 0:1] - e1 * d2[:, 0:1]) * inv[:, None]
    n_vert = len(pos)
    tacc = np.zeros((n_vert, 3))
    bacc = np.zeros((n_vert, 3))
    for k in range(3):
        for c in range(3):
            tacc[:, c] += np.bincount(tri[:, k], weights=t[:, c], minlength=n_vert)
            bacc[:, c] += np.bincount(tri[:, k], weights=b[:, c], minlength=n_vert)
    # Gram-Schmidt against the normal so the TBN basis is orthonormal.
    tang = tacc - normal * np.sum(normal * tacc, axis=1, keepdims=True)
    tang = normalize(tang)
    lost = ~tang.any(axis=1)
    if lost.any():
        # No usable uv gradient: any direction perpendicular to the normal will do.
        nrm = normal[lost]
        helper = np.where(np.abs(nrm[:, :1]) < 0.9, [[1.0, 0.0, 0.0]], [[0.0, 1.0, 0.0]])
        tang[lost] = normalize(np.cross(helper, nrm))
        tang[lost & ~tang.any(axis=1)] = (1.0, 0.0, 0.0)
    hand = np.where(np.sum(np.cross(normal, tang) * bacc, axis=1) < 0.0, -1.0, 1.0)
    return np.hstack([tang, hand[:, None]]).astype(np.float32)
