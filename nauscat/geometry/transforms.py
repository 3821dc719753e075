"""Matrices as Nau3D computes them (numpy only). Mathematical convention: column vectors, `M @ v`
(uniforms.py transposes them into the column-major bytes a GL uniform expects)."""
from __future__ import annotations

import math

import numpy as np


def translate(x: float, y: float, z: float) -> np.ndarray:
    m = np.eye(4)
    m[:3, 3] = (x, y, z)
    return m


def scale(x: float, y: float, z: float) -> np.ndarray:
    return np.diag([x, y, z, 1.0])


def rotate(axis, degrees: float) -> np.ndarray:
    """Rotation by `degrees` about `axis`, right-handed (counter-clockwise looking down the axis)."""
    axis = np.asarray(axis[:3], dtype=float)
    if degrees == 0 or not np.any(axis):
        return np.eye(4)
    x, y, z = axis / np.linalg.norm(axis)
    a = math.radians(degrees)
    c, s, t = math.cos(a), math.sin(a), 1.0 - math.cos(a)
    m = np.eye(4)
    # Rodrigues' formula: c·I + s·[axis]× + t·axis·axisᵀ
    m[:3, :3] = [[c + t * x * x, t * x * y - s * z, t * x * z + s * y],
                 [t * x * y + s * z, c + t * y * y, t * y * z - s * x],
                 [t * x * z - s * y, t * y * z + s * x, c + t * z * z]]
    return m


def model_matrix(values: dict) -> np.ndarray:
    """TRANSLATE/SCALE/ROTATE composed in TRANSFORM_ORDER (T_R_S = T·R·S: scale first)."""
    t = translate(*values["TRANSLATE"][:3])
    s = scale(*values["SCALE"][:3])
    rx, ry, rz, angle = values["ROTATE"]
    r = rotate((rx, ry, rz), angle)
    parts = {"T": t, "R": r, "S": s}
    order = values.get("TRANSFORM_ORDER", "T_R_S").split("_")
    out = np.eye(4)
    for key in order:
        out = out @ parts[key]
    return out


def look_at(eye, direction, up) -> np.ndarray:
    f = np.asarray(direction[:3], float)
    f = f / np.linalg.norm(f)
    u = np.asarray(up[:3], float)
    s = np.cross(f, u)
    if np.linalg.norm(s) < 1e-12:  # view parallel to up: pick any perpendicular, as a camera must
        s = np.cross(f, [1.0, 0.0, 0.0] if abs(f[0]) < 0.9 else [0.0, 0.0, 1.0])
    s = s / np.linalg.norm(s)
    u = np.cross(s, f)
    m = np.eye(4)
    m[0, :3], m[1, :3], m[2, :3] = s, u, -f
    m[:3, 3] = -m[:3, :3] @ np.asarray(eye[:3], float)
    return m


def perspective(fov_y_degrees: float, aspect: float, near: float, far: float) -> np.ndarray:
    f = 1.0 / math.tan(math.radians(fov_y_degrees) / 2.0)
    m = np.zeros((4, 4))
    m[0, 0] = f / aspect
    m[1, 1] = f
    m[2, 2] = (far + near) / (near - far)
    m[2, 3] = 2.0 * far * near / (near - far)
    m[3, 2] = -1.0
    return m


def ortho(left: float, right: float, bottom: float, top: float, near: float, far: float) -> np.ndarray:
    m = np.eye(4)
    m[0, 0] = 2.0 / (right - left)
    m[1, 1] = 2.0 / (top - bottom)
    m[2, 2] = -2.0 / (far - near)
    m[0, 3] = -(right + left) / (right - left)
    m[1, 3] = -(top + bottom) / (top - bottom)
    m[2, 3] = -(far + near) / (far - near)
    return m


BIAS = np.array([[0.5, 0, 0, 0.5], [0, 0.5, 0, 0.5], [0, 0, 0.5, 0.5], [0, 0, 0, 1.0]])


def normal_matrix(matrix: np.ndarray) -> np.ndarray:
    """Inverse-transpose of the upper 3×3. inv(V·M)ᵀ = inv(V)ᵀ·inv(M)ᵀ, so the renderer keeps one
    factor per camera and one per object and multiplies them per draw instead of inverting."""
    upper = matrix[:3, :3]
    try:
        return np.linalg.inv(upper).T
    except np.linalg.LinAlgError:
        return np.linalg.pinv(upper).T  # a zero scale: keep going, as GL would draw it flat


class CameraMatrices:
    """A camera's derived matrices for one aspect ratio."""

    __slots__ = ("view", "projection", "projection_view", "view_inverse", "projection_inverse", "ts05_pvm",
                 "position", "view_dir", "up", "right", "view_normal")

    def __init__(self, values: dict, aspect: float):
        pos = values["POSITION"]
        view_dir = np.asarray(values["VIEW"][:3], float)
        self.view = look_at(pos, view_dir, values["UP"])
        if values["TYPE"] == "ORTHO":
            self.projection = ortho(values["LEFT"], values["RIGHT"], values["BOTTOM"], values["TOP"],
                                    values["NEAR"], values["FAR"])
        else:
            self.projection = perspective(values["FOV"], aspect, values["NEAR"], values["FAR"])
        self.projection_view = self.projection @ self.view
        self.view_inverse = np.linalg.inv(self.view)
        self.projection_inverse = np.linalg.inv(self.projection)
        self.ts05_pvm = BIAS @ self.projection_view
        self.position = np.array([pos[0], pos[1], pos[2], 1.0])
        self.view_dir = np.append(view_dir / np.linalg.norm(view_dir), 0.0)
        self.right = np.append(self.view[0, :3], 0.0)
        self.up = np.append(self.view[1, :3], 0.0)
        self.view_normal = normal_matrix(self.view)

    @staticmethod
    def key(values: dict, aspect: float) -> tuple:
        """What the matrices depend on: equal keys give equal matrices (cache key)."""
        return (aspect, values["TYPE"], values["POSITION"], values["VIEW"], values["UP"], values["FOV"],
                values["NEAR"], values["FAR"], values["LEFT"], values["RIGHT"], values["BOTTOM"], values["TOP"])


class Identity:
    """The matrices of a pass without a camera: every one the identity."""

    view = projection = projection_view = view_inverse = projection_inverse = np.eye(4)
    ts05_pvm = np.eye(4)
    position = np.array([0.0, 0.0, 0.0, 1.0])
    view_dir = np.array([0.0, 0.0, -1.0, 0.0])
    up = np.array([0.0, 1.0, 0.0, 0.0])
    right = np.array([1.0, 0.0, 0.0, 0.0])
    view_normal = np.eye(3)


IDENTITY_MATRICES = Identity()
