"""Small versions of the long runs (bench/longrun.py has the long ones): many frames in one Runtime,
many load/render/release cycles in one process, and repeatability, in-process and across processes.

Leaks are measured, not guessed: moderngl has no global object counter, so the GL objects counted
are the ones the runtime holds (`rt.resources.programs`, `.textures`, `.vaos`, `.vbos`, `.samplers`,
`.targets`), and memory is the process RSS from /proc/self/statm (resident pages x page size) after a
gc.collect(), compared after a warm-up so that one-time costs (shader compilation, the driver's
caches, numpy/Pillow imports, first-touch of malloc arenas) are not counted as growth."""
from __future__ import annotations

import gc
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import nauscat

REPO = Path(__file__).resolve().parents[1]
EARTH = REPO / "projects" / "earth-from-space"
SUNRISE = REPO / "projects" / "sunrise"
PAGE = os.sysconf("SC_PAGE_SIZE")
MiB = 1024 * 1024


def rss() -> int:
    gc.collect()
    with open("/proc/self/statm") as fh:
        return int(fh.read().split()[1]) * PAGE


def open_fds() -> int:
    return len(os.listdir("/proc/self/fd"))


def gl_objects(rt) -> dict[str, int]:
    return rt.resources.counts()


# ------------------------------------------------------------------------------- many frames

# 90 frames after a 10-frame warm-up must add < 4 MiB of RSS. Steady state allocates nothing that
# lives: per frame the runtime makes small numpy temporaries and uniform byte strings, freed at once,
# and llvmpipe recycles its command buffers; measured here: 0.00-0.06 MiB (0.23 MiB after 900 more).
# A leak of the smallest resource a frame could make — one 64x64 RGBA32F + depth target
# (64 KiB + 16 KiB) — would be 90 x 80 KiB = 7 MiB, and a leaked sphere VBO set (96x64 vertices, ~300 KiB)
# 26 MiB: both fail this bound.
FRAME_RSS_BOUND = 4 * MiB


@pytest.mark.parametrize("project", [EARTH / "unity.xml", SUNRISE / "unity.xml"], ids=["earth-unity", "sunrise-unity"])
def test_100_frames_in_one_runtime_hold_a_constant_set_of_objects(project, runtime_factory, gl_ctx):
    rt = runtime_factory(nauscat.load(str(project)), size=(64, 64))
    rt.render(1)
    after_first = gl_objects(rt)
    rt.render(9)
    base_rss, base_fds = rss(), open_fds()
    rt.render(90)
    image = rt.read()
    grown = rss() - base_rss
    assert rt.frame == 100
    assert gl_ctx.error == "GL_NO_ERROR"
    assert gl_objects(rt) == after_first, "the runtime made GL objects after the first frame"
    assert after_first["programs"] and after_first["targets"], after_first
    assert grown < FRAME_RSS_BOUND, f"RSS grew by {grown / MiB:.2f} MiB over 90 frames"
    assert open_fds() == base_fds
    assert image.shape == (64, 64, 4) and image[..., :3].max() > 0  # it did draw something


# ------------------------------------------------------------------------- load/release cycles

# 25 cycles after a 5-cycle warm-up must add < 8 MiB. A cycle that leaked what it made — the project
# model, two 64x64 float targets with depth (160 KiB), the sphere meshes and their VBOs (~1 MiB), the
# 256x128 earth texture with mipmaps (~170 KiB), four programs — would leak > 1 MiB per cycle, > 25 MiB
# in all. Measured here: 2.6 MiB over cycles 5-30, flattening (3.0 MiB at cycle 60: malloc arenas and
# Mesa's caches filling once, not a per-cycle leak; bench/longrun.py runs 200 cycles).
CYCLE_RSS_BOUND = 8 * MiB


def test_30_load_render_release_cycles_do_not_grow(gl_ctx):
    from nauscat.render.execution.runtime import Runtime

    path = str(EARTH / "unity.xml")
    samples = []
    for cycle in range(30):
        rt = Runtime(nauscat.load(path), size=(64, 64), ctx=gl_ctx)
        try:
            rt.render(1)
            held = gl_objects(rt)
        finally:
            rt.release()
        assert gl_objects(rt) == dict.fromkeys(rt.resources.KINDS, 0), "release() left objects behind"
        assert held["programs"] and held["targets"]
        if cycle == 4:
            base_rss, base_fds = rss(), open_fds()
        samples.append(held)
    grown = rss() - base_rss
    assert gl_ctx.error == "GL_NO_ERROR"
    assert all(s == samples[0] for s in samples), "cycles made different numbers of objects"
    assert grown < CYCLE_RSS_BOUND, f"RSS grew by {grown / MiB:.2f} MiB over 25 cycles"
    assert open_fds() == base_fds


# ------------------------------------------------------------------------------- repeatability

REPEAT_SIZE = (48, 48)
REPEAT_PROJECTS = [EARTH / "unity.xml", EARTH / "nau.xml", EARTH / "gpugems.xml", SUNRISE / "unity.xml"]
REPEAT_IDS = ["earth-unity", "earth-nau", "earth-gpugems", "sunrise-unity"]


def _render_in_process(path: Path, runtime_factory) -> np.ndarray:
    rt = runtime_factory(nauscat.load(str(path)), size=REPEAT_SIZE)
    try:
        return rt.render(1).read()
    finally:
        rt.release()


@pytest.mark.parametrize("project", REPEAT_PROJECTS, ids=REPEAT_IDS)
def test_two_fresh_runtimes_give_bit_identical_output(project, runtime_factory, gl_ctx):
    a = _render_in_process(project, runtime_factory)
    b = _render_in_process(project, runtime_factory)
    assert a.shape == (REPEAT_SIZE[1], REPEAT_SIZE[0], 4) and a[..., :3].max() > 0
    assert a.tobytes() == b.tobytes(), f"{int((a != b).any(axis=2).sum())} pixels differ"
    assert gl_ctx.error == "GL_NO_ERROR"


def test_fresh_processes_give_bit_identical_pngs(tmp_path, runtime_factory):
    """`python -m nauscat render` twice per project, all eight processes at once (2 cores): the PNG
    files are byte-identical, and their pixels are what the in-process runtime reads back."""
    from PIL import Image

    env = dict(os.environ)
    env.pop("NAUSCAT_DEBUG", None)
    procs = []
    for project, name in zip(REPEAT_PROJECTS, REPEAT_IDS):
        for run in "ab":
            out = tmp_path / f"{name}-{run}.png"
            cmd = [sys.executable, "-m", "nauscat", "render", str(project), "-o", str(out),
                   "--size", f"{REPEAT_SIZE[0]}x{REPEAT_SIZE[1]}"]
            procs.append((project, out, subprocess.Popen(cmd, cwd=REPO, env=env, stdout=subprocess.PIPE,
                                                         stderr=subprocess.PIPE, text=True)))
    for _project, out, proc in procs:
        stdout, stderr = proc.communicate(timeout=120)
        assert proc.returncode == 0, f"{out.name}: exit {proc.returncode}\n{stderr}"
    for project, name in zip(REPEAT_PROJECTS, REPEAT_IDS):
        a, b = (tmp_path / f"{name}-{run}.png" for run in "ab")
        assert a.read_bytes() == b.read_bytes(), f"{name}: the two processes wrote different PNGs"
        pixels = np.asarray(Image.open(a))
        here = _render_in_process(project, runtime_factory)
        # the PNG is what a window shows: the framebuffer's RGB, opaque (render -o without --alpha)
        assert pixels.shape == here.shape[:2] + (3,)
        assert pixels.tobytes() == np.ascontiguousarray(here[..., :3]).tobytes(), \
            f"{name}: the PNG differs from the in-process render"
