"""The window's controls: drag to turn the first pass camera, Up/Down (W/S) to move the sun. A camera
whose file sets a LOOK_AT_POINT orbits it; one that sets only a VIEW (a camera standing in a scene,
as the sunrise's on the ground) looks around from where it stands, its UP kept, so the horizon stays
level and a horizontal drag never swings it into the ground. They change the runtime's copies of the
camera and the light, never the loaded project."""
from __future__ import annotations

import math

import numpy as np


def run_window(rt, max_frames: int | None = None) -> None:
    """Render to the window until it is closed (or `max_frames` frames)."""
    cams = [run.pass_.camera for run in rt.runs if run.pass_.camera]
    suns = [run.pass_.lights[0] for run in rt.runs if run.pass_.lights]
    start = rt.frame
    window = rt.window
    while window is not None and not window.should_close():
        if max_frames is not None and rt.frame - start >= max_frames:
            break
        dx, dy = window.take_orbit()
        if cams and (dx or dy):
            drag(rt.cameras[cams[0]], dx, dy)
        degrees = window.take_sun()
        if suns and degrees:
            # the zenith of a planet-centred scene is where the camera stands; else +y
            pos = np.array(rt.cameras[cams[0]].values["POSITION"][:3]) if cams else np.zeros(3)
            zenith = pos if np.linalg.norm(pos) > 0 else np.array([0.0, 1.0, 0.0])
            raise_sun(rt.lights[suns[0]].values, math.radians(degrees), zenith)
        rt.render_frame()
        if max_frames is not None and rt.frame - start >= max_frames:
            break  # keep the back buffer readable for the caller
        window.swap()


def raise_sun(values: dict, radians: float, zenith=(0.0, 1.0, 0.0)) -> None:
    """Turn a directional light's DIRECTION (the way light travels) so the sun climbs by `radians`
    towards `zenith`, keeping its azimuth."""
    up = np.asarray(zenith, dtype=float)
    up = up / np.linalg.norm(up)
    to_sun = -np.array(values["DIRECTION"][:3], dtype=float)
    to_sun /= np.linalg.norm(to_sun)
    elevation = math.asin(max(-1.0, min(1.0, float(to_sun @ up))))
    horizontal = to_sun - (to_sun @ up) * up
    norm = np.linalg.norm(horizontal)
    if norm < 1e-9:  # the sun at the zenith or nadir: any azimuth will do
        horizontal = np.cross(up, [1.0, 0.0, 0.0] if abs(up[0]) < 0.9 else [0.0, 0.0, 1.0])
        norm = np.linalg.norm(horizontal)
    horizontal = horizontal / norm
    elevation = max(-math.pi / 2, min(math.pi / 2, elevation + radians))
    to_sun = horizontal * math.cos(elevation) + up * math.sin(elevation)
    values["DIRECTION"] = (*(-to_sun), 0.0)
    values["NORMALIZED_DIRECTION"] = values["DIRECTION"]


def drag(camera, d_azimuth: float, d_elevation: float) -> None:
    """A mouse drag: orbit the camera's LOOK_AT_POINT when its file sets one, else look around."""
    if "LOOK_AT_POINT" in camera.explicit:
        orbit(camera.values, d_azimuth, d_elevation)
    else:
        look_around(camera.values, d_azimuth, d_elevation)


def look_around(values: dict, d_azimuth: float, d_elevation: float) -> None:
    """Turn a camera's VIEW about its own POSITION: `d_azimuth` about its UP (the horizon's normal),
    `d_elevation` towards UP, the elevation clamped short of the zenith and nadir. POSITION and UP do
    not change, so the horizon stays where it was in the image's rows."""
    up = np.array(values.get("UP", (0, 1, 0, 0))[:3], dtype=float)
    up /= np.linalg.norm(up)
    view = np.array(values["VIEW"][:3], dtype=float)
    view /= np.linalg.norm(view)
    elevation = math.asin(max(-1.0, min(1.0, float(view @ up))))
    horizontal = view - (view @ up) * up
    if np.linalg.norm(horizontal) < 1e-9:  # looking along UP: any azimuth will do
        horizontal = np.cross(up, [1.0, 0.0, 0.0] if abs(up[0]) < 0.9 else [0.0, 0.0, 1.0])
    horizontal /= np.linalg.norm(horizontal)
    side = np.cross(horizontal, up)  # to the right of the view
    a = d_azimuth  # the scene follows the mouse: a drag to the right turns the view left, down tilts it up
    horizontal = horizontal * math.cos(a) - side * math.sin(a)
    elevation = max(-1.5, min(1.5, elevation + d_elevation))
    new = horizontal * math.cos(elevation) + up * math.sin(elevation)
    values["VIEW"] = (*new, 0.0)


def orbit(values: dict, d_azimuth: float, d_elevation: float) -> None:
    """Turn a camera about its LOOK_AT_POINT (or the origin), keeping its distance."""
    centre = np.array(values.get("LOOK_AT_POINT", (0, 0, 0, 1))[:3])
    pos = np.array(values["POSITION"][:3]) - centre
    r = np.linalg.norm(pos)
    if r == 0:
        return
    az = math.atan2(pos[0], pos[2]) - d_azimuth
    el = max(-1.5, min(1.5, math.asin(pos[1] / r) + d_elevation))
    new = centre + r * np.array([math.cos(el) * math.sin(az), math.sin(el), math.cos(el) * math.cos(az)])
    values["POSITION"] = (*new, 1.0)
    view = centre - new
    values["VIEW"] = (*(view / np.linalg.norm(view)), 0.0)
