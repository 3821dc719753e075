"""The glfw window backend (under Xvfb when it is installed) and the mouse orbit."""
from __future__ import annotations

import math
import shutil
import subprocess
import sys

import numpy as np
import pytest
from PIL import Image

from nauscat.render.gl.window import orbit, raise_sun
from tests.conftest import REPO

DEMO = str(REPO / "projects" / "demo" / "earth.xml")
SMALL = ["-D", "RT_WIDTH=64", "-D", "RT_HEIGHT=64", "--size", "64x64"]


def test_orbit_keeps_distance_and_looks_at_the_centre():
    values = {"POSITION": (0.0, 0.0, 10.0, 1.0), "LOOK_AT_POINT": (1.0, 0.0, 0.0, 1.0), "VIEW": (0, 0, -1, 0)}
    orbit(values, math.pi / 2, 0.3)
    pos = np.array(values["POSITION"][:3])
    centre = np.array([1.0, 0.0, 0.0])
    assert np.linalg.norm(pos - centre) == pytest.approx(math.hypot(10, 1))
    view = np.array(values["VIEW"][:3])
    np.testing.assert_allclose(view, (centre - pos) / np.linalg.norm(centre - pos), atol=1e-12)
    assert math.asin((pos - centre)[1] / np.linalg.norm(pos - centre)) == pytest.approx(0.3)
    orbit(values, 0.0, 10.0)  # elevation is clamped short of the pole, so UP never degenerates
    assert values["POSITION"][1] < np.linalg.norm(pos - centre)


def test_raise_sun_about_the_cameras_zenith_keeps_the_azimuth():
    e = math.radians(2)
    values = {"DIRECTION": (-math.cos(e), 0.0, -math.sin(e), 0.0)}  # sun towards +x, zenith +z
    raise_sun(values, math.radians(10), zenith=(0.0, 0.0, 10.01))
    to_sun = -np.array(values["DIRECTION"][:3])
    assert math.degrees(math.asin(to_sun[2])) == pytest.approx(12.0)
    assert to_sun[1] == pytest.approx(0.0, abs=1e-12) and to_sun[0] > 0
    raise_sun(values, math.radians(200), zenith=(0.0, 0.0, 1.0))  # clamped at the zenith
    np.testing.assert_allclose(-np.array(values["DIRECTION"][:3]), [0, 0, 1], atol=1e-12)


@pytest.mark.skipif(shutil.which("xvfb-run") is None, reason="xvfb-run is not installed (apt-get install xvfb)")
def test_window_render_under_xvfb_matches_headless(tmp_path):
    win, head = tmp_path / "win.png", tmp_path / "head.png"
    cmd = [sys.executable, "-m", "nauscat", "render", DEMO, *SMALL, "--frames", "2"]
    r = subprocess.run(["xvfb-run", "-a", "-s", "-screen 0 320x240x24", *cmd, "--window", "-o", str(win)],
                       capture_output=True, text=True, timeout=120, cwd=REPO)
    assert r.returncode == 0, r.stderr
    r = subprocess.run([*cmd, "-o", str(head)], capture_output=True, text=True, timeout=120, cwd=REPO)
    assert r.returncode == 0, r.stderr
    a = np.asarray(Image.open(win)).astype(int)
    b = np.asarray(Image.open(head)).astype(int)
    assert a.shape == b.shape == (64, 64, 3)  # render -o writes what a window shows: opaque RGB (e13ad22)
    assert np.abs(a - b).max() <= 1  # same driver, same shaders: the window shows the same image


def _sunrise_camera():
    import nauscat

    project = nauscat.load(str(REPO / "projects" / "sunrise" / "bruneton.xml"))
    return project.cameras["Ground"]


def test_a_horizontal_drag_in_the_sunrise_keeps_the_horizon():
    """Issue 26.6: the sunrise camera (a VIEW, no LOOK_AT_POINT) looks around from where it stands: a
    horizontal drag of any length keeps its position, UP and elevation above the horizon, so the
    image's centre stays in the sky; the old orbit about the default LOOK_AT_POINT swung it into the
    ground."""
    from nauscat.project import model as m
    from nauscat.render.gl.window import drag

    cam = _sunrise_camera()
    assert "LOOK_AT_POINT" not in cam.explicit
    up = np.array(cam.values["UP"][:3]) / np.linalg.norm(cam.values["UP"][:3])
    view0 = np.array(cam.values["VIEW"][:3]) / np.linalg.norm(cam.values["VIEW"][:3])
    for dx in (0.3, 1.7, -2.9, math.pi):
        c = m.Camera(cam.name, cam.type_name, dict(cam.values), cam.loc, list(cam.explicit))
        drag(c, dx, 0.0)
        view = np.array(c.values["VIEW"][:3])
        assert c.values["POSITION"] == cam.values["POSITION"] and c.values["UP"] == cam.values["UP"]
        assert np.linalg.norm(view) == pytest.approx(1.0)
        assert view @ up == pytest.approx(view0 @ up, abs=1e-12)  # the same elevation: the horizon stays put
        # the turn is about UP by dx: the horizontal parts are dx apart
        h0, h = view0 - (view0 @ up) * up, view - (view @ up) * up
        assert math.acos(np.clip(h0 @ h / np.linalg.norm(h0) / np.linalg.norm(h), -1, 1)) == pytest.approx(
            abs(math.remainder(dx, 2 * math.pi)), abs=1e-9)
        # the centre ray, from the camera at r = 10.01 over the ground of radius 10, misses the ground
        pos = np.array(c.values["POSITION"][:3])
        b = pos @ view
        assert b * b - (pos @ pos - 100.0) < 0 or b > 0


def test_a_vertical_drag_tilts_towards_up_and_stops_short_of_the_zenith():
    from nauscat.render.gl.window import look_around

    values = {"POSITION": (0.0, 0.0, 10.01, 1.0), "VIEW": (1.0, 0.0, 0.0, 0.0), "UP": (0.0, 0.0, 1.0, 0.0)}
    look_around(values, 0.0, 0.25)
    assert math.asin(values["VIEW"][2]) == pytest.approx(0.25)
    assert values["VIEW"][1] == pytest.approx(0.0, abs=1e-12) and values["VIEW"][0] > 0
    look_around(values, 0.0, 10.0)
    assert math.asin(values["VIEW"][2]) == pytest.approx(1.5)


def test_a_camera_with_a_look_at_point_still_orbits_it():
    from nauscat.project import model as m
    from nauscat.render.gl.window import drag

    values = {"POSITION": (0.0, 4.0, 30.0, 1.0), "LOOK_AT_POINT": (0.0, 0.0, 0.0, 1.0), "VIEW": (0, 0, -1, 0),
              "UP": (0, 1, 0, 0)}
    cam = m.Camera("Globe", "CAMERA", values, None, ["POSITION", "LOOK_AT_POINT"])
    drag(cam, 0.5, 0.0)
    pos = np.array(cam.values["POSITION"][:3])
    assert np.linalg.norm(pos) == pytest.approx(math.hypot(4, 30))
    assert not np.allclose(pos, (0, 4, 30))
    np.testing.assert_allclose(cam.values["VIEW"][:3], -pos / np.linalg.norm(pos), atol=1e-12)
