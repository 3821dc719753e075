"""Where a pass looks from and into: a viewport's pixel rectangle (Nau3D's fractions and absolute
sizes), a camera's matrices (cached while its values do not change) and which of a pass's
conditional material maps hold for the camera's position."""
from __future__ import annotations

import math
from typing import Any

import numpy as np

from ...errors import NauscatError
from ...project import model as m
from ...geometry.transforms import CameraMatrices


class Views:
    def __init__(self, size: tuple[int, int], viewports: dict[str, dict], cameras: dict[str, m.Camera],
                 renderer_values: dict[str, Any]):
        self.size = size
        self.viewports = viewports  # the runtime's copies (scripts set them)
        self.cameras = cameras
        self.renderer_values = renderer_values
        self._matrix_cache: dict[str, tuple] = {}

    def viewport_values(self, name: str | None, size: tuple[int, int] | None = None) -> dict[str, Any]:
        """A viewport's attributes with ABSOLUTE_ORIGIN, ABSOLUTE_SIZE and ABSOLUTE_RATIO in pixels of
        `size` (the output's by default); None: the whole of it."""
        W, H = size or self.size
        if name is None:
            return {"ORIGIN": (0.0, 0.0), "SIZE": (1.0, 1.0), "ABSOLUTE_ORIGIN": (0.0, 0.0),
                    "ABSOLUTE_SIZE": (float(W), float(H)), "RATIO": 0.0, "ABSOLUTE_RATIO": W / H, "FULL": True,
                    "CLEAR_COLOR": (0.0, 0.0, 0.0, 0.0)}
        values = self.viewports[name]
        out = dict(values)
        ox, oy = values["ORIGIN"]
        sw, sh = values["SIZE"]
        if values["FULL"]:
            ox, oy, sw, sh = 0.0, 0.0, 1.0, 1.0
        ax = ox * W if ox < 1 else ox  # Nau3D: origin below 1 is a fraction of the window
        ay = oy * H if oy < 1 else oy
        aw = sw * W if sw <= 1 else sw  # size up to 1 is a fraction
        ah = sh * H if sh <= 1 else sh
        if values["RATIO"] > 0:
            ah = aw / values["RATIO"]
        aw, ah = max(1.0, round(aw)), max(1.0, round(ah))
        out.update({"ABSOLUTE_ORIGIN": (float(round(ax)), float(round(ay))), "ABSOLUTE_SIZE": (aw, ah),
                    "ABSOLUTE_RATIO": aw / ah})
        return out

    def camera_matrices(self, name: str, viewport: dict) -> CameraMatrices:
        """The matrices of camera `name` (the runtime's copy), at its own viewport's aspect if it has
        one, else at `viewport`'s."""
        cam = self.cameras[name]
        vp = self.viewport_values(cam.values.get("viewport")) if cam.values.get("viewport") else viewport
        return self.matrices(cam, vp["ABSOLUTE_RATIO"])

    def matrices(self, camera: m.Camera, aspect: float) -> CameraMatrices:
        key = CameraMatrices.key(camera.values, aspect)
        cached = self._matrix_cache.get(camera.name)
        if cached is None or cached[0] != key:
            try:
                cached = (key, CameraMatrices(camera.values, aspect))
            except (np.linalg.LinAlgError, ZeroDivisionError, ValueError) as exc:
                raise NauscatError(f"camera '{camera.name}' has a degenerate projection or view ({exc}): check "
                                   "NEAR/FAR, LEFT/RIGHT/BOTTOM/TOP and that VIEW is not zero", camera.loc) from None
            self._matrix_cache[camera.name] = cached
        return cached[1]

    def conditions(self, p: m.Pass) -> tuple:
        """Which conditional maps hold now (the camera's distance from the planet centre)."""
        cam = self.cameras.get(p.camera) if p.camera else None
        distance = math.sqrt(sum(x * x for x in cam.values["POSITION"][:3])) if cam else 0.0
        return tuple(mp.condition.holds(distance, self.renderer_values) if mp.condition else True
                     for mp in p.material_maps)


def viewport_target_sizes(project, views: "Views") -> dict[str, tuple[int, int]]:
    """Render targets that a pass draws through an explicit viewport, and their size: the viewport's
    size in the output, as Nau3D's Pass::prepare sets the target's SIZE to it (the first such pass of
    the project decides)."""
    sizes: dict[str, tuple[int, int]] = {}
    for pipeline in project.pipelines:
        for p in pipeline.passes:
            if p.render_target and p.viewport and p.viewport in views.viewports and p.render_target not in sizes:
                w, h = views.viewport_values(p.viewport)["ABSOLUTE_SIZE"]
                sizes[p.render_target] = (max(1, int(w)), max(1, int(h)))
    return sizes
