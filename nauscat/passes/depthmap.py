"""Class `depthmap` (and Nau3D's plugin `depthmap2`): a shadow map. The pass draws its scenes from
its own light camera, `pipeline#pass-LightCam`, which follows the pass's first light and is fitted
each frame to the bounding sphere of the pass's scenes — orthographic for a directional light
(SPOT_CUTOFF 180), a 60° perspective from the light's POSITION otherwise (Nau3D's choice) — so
`TS05_PVM_MATRIX` of that camera shadows the next pass."""
from __future__ import annotations

import numpy as np

from ..project import model as m
from .base import ScenePass


class DepthMapPass(ScenePass):
    name = "depthmap"

    def finish(self, ctx, node, p: m.Pass, pipeline: m.Pipeline) -> None:
        super().finish(ctx, node, p, pipeline)
        p.camera = f"{pipeline.name}#{p.name}-LightCam"  # the pass draws from its light's camera
        if not p.lights:
            ctx.err(f"shadow-map pass '{p.full_name}' needs a <lights><light name=../></lights>: its light camera "
                    "looks from the first light", p.loc)
        values = ctx.registry["CAMERA"].defaults()
        values["TYPE"] = "ORTHO"
        ctx.cameras[p.camera] = m.Camera(p.camera, "CAMERA", values, p.loc, [])

    def execute(self, ctx, run) -> None:
        fit_light_camera(ctx, run.pass_)
        ctx.draw(run)


def fit_light_camera(ctx, p: m.Pass) -> None:
    """Point the pass's light camera (the runtime's copy) along its first light and fit it to the
    bounding sphere of the pass's scenes."""
    light = ctx.light_values(p.lights[0])
    lo, hi = np.full(3, np.inf), np.full(3, -np.inf)
    for name in p.scenes:
        for item in ctx.scene_items(name):
            a, b = item.mesh.bounds()
            corners = np.array([[x, y, z, 1.0] for x in (a[0], b[0]) for y in (a[1], b[1]) for z in (a[2], b[2])])
            world = corners @ item.model.T
            lo, hi = np.minimum(lo, world[:, :3].min(axis=0)), np.maximum(hi, world[:, :3].max(axis=0))
    if not np.isfinite(lo).all():
        lo, hi = -np.ones(3), np.ones(3)
    centre = (lo + hi) / 2
    radius = max(float(np.linalg.norm(hi - lo)) / 2, 1e-6)
    d = np.asarray(light["DIRECTION"][:3], float)
    d = d / np.linalg.norm(d) if np.linalg.norm(d) > 0 else np.array([0.0, -1.0, 0.0])
    up = (0.0, 1.0, 0.0, 0.0) if abs(d[1]) < 0.99 else (1.0, 0.0, 0.0, 0.0)
    cam = ctx.camera_values(p.camera)
    if light["SPOT_CUTOFF"] >= 180:
        cam.update(TYPE="ORTHO", POSITION=(*(centre - d * 2 * radius), 1.0), VIEW=(*d, 0.0), UP=up,
                   LEFT=-radius, RIGHT=radius, BOTTOM=-radius, TOP=radius, NEAR=radius * 0.5, FAR=radius * 3.5)
    else:
        pos = np.asarray(light["POSITION"][:3], float)
        view = centre - pos
        dist = float(np.linalg.norm(view))
        cam.update(TYPE="PERSPECTIVE", FOV=60.0, POSITION=(*pos, 1.0), VIEW=(*(view / max(dist, 1e-9)), 0.0),
                   UP=up, NEAR=max(dist - radius, dist * 1e-3), FAR=dist + radius)
