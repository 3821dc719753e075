"""Shared fixtures: one real EGL context for the render tests, and a writer for small projects."""
from __future__ import annotations

import os
import textwrap
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]

# the vertex shader of the tests' quad passes: the quad as it is, its texture coordinates passed on
QUAD_VS = """
#version 330
in vec4 position;
in vec2 texCoord0;
out vec2 uv;
void main() { uv = texCoord0; gl_Position = vec4(position.xy, 0.0, 1.0); }
"""


@pytest.fixture(scope="session")
def gl_ctx():
    """A real llvmpipe (or GPU) context through EGL. Render tests are never mocked."""
    from nauscat.render.gl.context import create_standalone

    ctx = create_standalone()
    yield ctx
    ctx.release()


def write_tree(base: Path, files: dict[str, str], dedent: bool = False) -> Path:
    """Writes {"p.xml": "...", "shaders/a.frag": "..."} under base (folders made); returns base."""
    for name, text in files.items():
        path = base / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(textwrap.dedent(text).lstrip("\n") if dedent else text, encoding="utf-8")
    return base


def render_project(make_runtime, path, *, frames: int = 1, defines=None, **runtime_options):
    """Loads a project file and renders it on a runtime from `make_runtime` (the runtime_factory
    fixture); returns (project, runtime)."""
    import nauscat

    project = nauscat.load(str(path), defines=defines)
    rt = make_runtime(project, **runtime_options)
    rt.render(frames)
    return project, rt


@pytest.fixture
def write_files(tmp_path):
    """write_files({"p.xml": "...", "shaders/a.frag": "..."}) -> tmp_path (texts are dedented)."""
    return lambda files: write_tree(tmp_path, files, dedent=True)


@pytest.fixture
def runtime_factory(gl_ctx):
    """Runtimes sharing the session context; each is released (and ctx.error checked) at teardown."""
    from nauscat.render.execution.runtime import Runtime

    made = []

    def make(project, **kw):
        rt = Runtime(project, ctx=gl_ctx, **kw)
        made.append(rt)
        return rt

    yield make
    for rt in made:
        rt.release()
    assert gl_ctx.error == "GL_NO_ERROR"


# --- layers of the suite -------------------------------------------------------------------------
# `gl`: the test makes an OpenGL context in this process (added here to every test that asks for the
# shared context); `corpus`: it reads ../shared (Nau3D's projects and models), skipped with the reason
# when that folder is absent; `slow`: among the slowest (measured; `pytest -m "not slow"` is the fast
# layer). The README's test command runs them all.
SHARED = REPO.parent / "shared"
CORPUS = SHARED / "nau3d-projects"
MODELS = SHARED / "models"
NO_SHARED = f"needs ../shared (Nau3D's example projects and models, beside the clone): {SHARED} is not there"

# node ids (or their prefixes) of the slowest tests, from `pytest --durations=60` on two cores
SLOW = (
    "tests/test_bench.py", "tests/test_stability.py", "tests/test_fuzz.py", "tests/test_longrun.py",
    # whole files whose many tests each start processes or solve the physics: 66 s of the fast layer's 110
    "tests/test_untrusted.py", "tests/test_confine.py", "tests/test_physics_truth.py", "tests/test_lut_ports.py",
    "tests/test_structure.py",
    "tests/test_readme.py::test_shell_command_runs_as_typed", "tests/test_readme.py::test_python_block_runs_as_typed",
    "tests/test_reference_gpu.py::test_reference_layout_scores_a_ports_sky_ground_and_output",
    "tests/test_reference_gpu.py::test_reference_command_writes_an_npy_that_diff_reads",
    "tests/test_physics_truth.py::test_full_reference_image_tiles_pool_dask_and_cache",
    "tests/test_physics_truth.py::test_a_huge_planet_is_a_flat_atmosphere",
    "tests/test_physics_truth.py::test_orders_fall_geometrically_and_the_converged_result_is_stable",
    "tests/test_physics_truth.py::test_monte_carlo_agrees_within_three_sigma_and_one_percent",
    "tests/test_physics_truth.py::test_energy_is_conserved_with_a_white_ground_and_no_absorption",
    "tests/test_compare.py::test_report_opens_in_headless_chromium_with_every_image",
    "tests/test_corpus_gaps.py::test_corpus_pipeline_mode_logs_its_timer_in_place",
    "tests/test_untrusted.py::test_fifos_and_devices_never_hang",
    "tests/test_lut_ports.py::test_the_output_is_the_tone_mapped_composite",
    "tests/test_confine.py::test_a_studys_pool_workers_end_with_their_parent",
)


def pytest_configure(config):
    # one cache of the studies' expensive results (the reference's multiple-scattering fields above
    # all) for the whole session, unless the caller names one: tests share it, ~/.cache is untouched
    if "NAUSCAT_CACHE" not in os.environ:
        import tempfile

        os.environ["NAUSCAT_CACHE"] = tempfile.mkdtemp(prefix="nauscat-test-cache-")
    config.addinivalue_line("markers", "gl: makes an OpenGL context in the test process")
    config.addinivalue_line("markers", "corpus: reads ../shared (Nau3D's example projects); skipped without it")
    config.addinivalue_line("markers", "slow: among the slowest tests; `-m 'not slow'` is the fast layer")


def pytest_collection_modifyitems(config, items):
    skip_corpus = pytest.mark.skip(reason=NO_SHARED)
    for item in items:
        if {"gl_ctx", "runtime_factory"} & set(getattr(item, "fixturenames", ())):
            item.add_marker(pytest.mark.gl)
        if item.get_closest_marker("corpus") and not (CORPUS.is_dir() and MODELS.is_dir()):
            item.add_marker(skip_corpus)
        if any(item.nodeid == s or item.nodeid.startswith(s + "[") or item.nodeid.startswith(s + "::")
               for s in SLOW):
            item.add_marker(pytest.mark.slow)
