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
    assert a.shape == b.shape == (64, 64, 4)
    assert np.abs(a - b).max() <= 1  # same driver, same shaders: the window shows the same image
