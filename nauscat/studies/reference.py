"""The double-precision reference image of a project: its camera, its sun and its atmosphere (the
O'Neil parameters as RENDERER attributes) read as physics, then brute-force single scattering."""
from __future__ import annotations

import math

import numpy as np

from ..errors import NauscatError
from ..project import model as m
from ..physics import Atmosphere
from ..physics.reference import camera_rays, single_scattering

PARAMETERS = ("fInnerRadius", "fOuterRadius", "fScaleDepth", "fKr", "fKm", "fESun", "g", "v3Wavelength")


def atmosphere_of(project: m.Project) -> Atmosphere:
    """Atmosphere.oneil() with the project's parameters; O'Neil's g (forward < 0) becomes g > 0."""
    values = project.user_values.get("RENDERER", {})
    missing = [n for n in PARAMETERS if n not in values]
    if missing:
        raise NauscatError(f"{project.path}: the reference needs the RENDERER attributes {', '.join(PARAMETERS)}; "
                           f"missing: {', '.join(missing)}")
    return Atmosphere.oneil(inner=values["fInnerRadius"], outer=values["fOuterRadius"],
                            scale_depth=values["fScaleDepth"], kr=values["fKr"], km=values["fKm"],
                            esun=values["fESun"], g=-values["g"], wavelengths_um=tuple(values["v3Wavelength"]))


def view_of(project: m.Project, pipeline: str | None) -> tuple[m.Camera, m.Light]:
    """The camera and sun of the pipeline's first pass that has both."""
    pl = project.get_pipeline(pipeline)
    for p in pl.passes:
        if p.camera and p.lights:
            return project.cameras[p.camera], project.lights[p.lights[0]]
    raise NauscatError(f"pipeline '{pl.name}' has no pass with a camera and a light to make a reference for")


def reference_image(project: m.Project, pipeline: str | None = None, size: tuple[int, int] | None = None,
                    samples: int = 128, sun_samples: int = 64) -> np.ndarray:
    """(H, W, 3) float64 linear radiance, top row first, in the units of O'Neil's sky shader
    before tone mapping (the GPU Gems demo's linear output)."""
    camera, light = view_of(project, pipeline)
    if camera.values["TYPE"] != "PERSPECTIVE":
        raise NauscatError(f"camera '{camera.name}': the reference supports perspective cameras only")
    w, h = size or (project.width, project.height)
    rays = camera_rays(camera.values["POSITION"][:3], camera.values["VIEW"][:3], camera.values["UP"][:3],
                       camera.values["FOV"], w, h)
    direction = np.asarray(light.values["DIRECTION"][:3], dtype=float)
    to_sun = -direction / np.linalg.norm(direction)
    radiance = single_scattering(atmosphere_of(project), np.asarray(camera.values["POSITION"][:3], float), rays,
                                 to_sun, samples=samples, sun_samples=sun_samples)
    return radiance.reshape(h, w, 3)


def exposure_of(project: m.Project, default: float = 2.0) -> float:
    value = project.user_values.get("RENDERER", {}).get("fExposure", default)
    return float(value) if math.isfinite(value) else default
