"""The GPU reference shader against the double-precision numpy reference, and `nauscat reference`."""
from __future__ import annotations

import numpy as np
import pytest

import nauscat
from nauscat.studies.reference import atmosphere_of, reference_image
from tests.conftest import REPO

VIEWS = [("earth-from-space", "globe"), ("earth-from-space", "close"), ("sunrise", "rising"),
         ("sunrise", "below")]
SIZE = (32, 32)


@pytest.mark.parametrize("scene, pipeline", VIEWS, ids=[f"{s}:{p}" for s, p in VIEWS])
def test_gpu_reference_matches_numpy_within_half_a_percent(runtime_factory, scene, pipeline):
    project = nauscat.load(str(REPO / "projects" / scene / "reference.xml"))
    gpu = runtime_factory(project, size=SIZE, pipeline=pipeline).render().read("sky")[..., :3].astype(np.float64)
    cpu = reference_image(project, pipeline, SIZE)
    assert np.isfinite(gpu).all() and cpu.max() > 0
    # relative error where there is light to speak of (above 1e-3 of the image's maximum)
    lit = cpu.max(axis=2) > 1e-3 * cpu.max()
    rel = np.abs(gpu - cpu)[lit] / cpu[lit]
    assert lit.sum() > 100
    assert rel.max() < 0.005, f"max relative difference {rel.max():.4%}"
    dark = ~lit
    if dark.any():  # and next to nothing where there should be next to nothing
        assert np.abs(gpu[dark]).max() <= 2e-3 * cpu.max()


def test_project_parameters_become_the_reference_atmosphere():
    unity = nauscat.load(str(REPO / "projects" / "earth-from-space" / "unity.xml"))
    atm = atmosphere_of(unity)
    assert (atm.planet_radius, atm.top_radius) == (10.0, 10.25)
    assert atm.g == pytest.approx(0.99)  # the project's O'Neil g = -0.99, forward in the usual convention
    np.testing.assert_allclose(atm.sun_irradiance, 15.0)  # the Unity prefab's ESun


def test_reference_command_writes_an_npy_that_diff_reads(tmp_path, capsys):
    from nauscat.cli import main

    ref = tmp_path / "ref.npy"
    project = str(REPO / "projects" / "earth-from-space" / "gpugems.xml")
    assert main(["reference", project + "#close", "-o", str(ref), "--size", "24x16", "--png",
                 str(tmp_path / "ref.png")]) == 0
    image = np.load(ref)
    assert image.shape == (16, 24, 3) and image.dtype == np.float64 and image.max() > 0.1
    assert (tmp_path / "ref.png").exists()
    mapping = tmp_path / "map.json"
    mapping.write_text('{"passes": {"reference": "sky"}, "outputs": {"reference.radiance": "sky"}}')
    code = main(["diff", str(ref), project + "#close", "--map", str(mapping), "--tolerance", "1e9", "--no-flip"])
    out = capsys.readouterr().out
    assert code == 1 and "reference ~ sky" in out  # aligned; the other passes are one-sided (warnings)
    assert main(["reference", project, "-o", str(tmp_path / "x.png")]) == 2
