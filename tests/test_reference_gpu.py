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
    assert main(["reference", project + "#close", "-o", str(ref), "--size", "24x16", "--orders", "1", "--png",
                 str(tmp_path / "ref.png")]) == 0
    image = np.load(ref)
    assert image.shape == (16, 24, 3) and image.dtype == np.float64 and image.max() > 0.1
    assert (tmp_path / "ref.png").exists()
    (tmp_path / "ref.json").unlink()  # the image alone: one pass 'reference', mapped by hand
    mapping = tmp_path / "map.json"
    mapping.write_text('{"passes": {"reference": "sky"}, "outputs": {"reference.radiance": "sky"}}')
    code = main(["diff", str(ref), project + "#close", "--map", str(mapping), "--tolerance", "1e9", "--no-flip"])
    out = capsys.readouterr().out
    assert code == 1 and "reference ~ sky" in out  # aligned; the other passes are one-sided (warnings)
    assert main(["reference", project, "-o", str(tmp_path / "x.png")]) == 2
    assert main(["reference", project, "-o", str(tmp_path / "x.npy"), "--orders", "0"]) == 2
    assert not (tmp_path / "x.npy").exists()


def test_reference_layout_scores_a_ports_sky_ground_and_output(tmp_path, capsys, monkeypatch):
    """`nauscat reference` writes the radiance, its uncertainty, the kind of each pixel and a
    sidecar; `diff` reads them as passes sky, ground and tonemap (each compared where the pixel is
    what the pass draws) and lines them up with a port's passes of those names, no map needed."""
    import json

    from nauscat.cli import main

    ref = tmp_path / "truth.npy"
    project = str(REPO / "projects" / "sunrise" / "bruneton.xml")
    assert main(["reference", project + "#rising", "-o", str(ref), "--size", "16x12", "--workers", "1"]) == 0
    err = capsys.readouterr()
    assert "uncertainty at most" in err.out
    radiance, sigma = np.load(ref), np.load(tmp_path / "truth.uncertainty.npy")
    kind = np.load(tmp_path / "truth.kind.npy")
    side = json.loads((tmp_path / "truth.json").read_text())
    assert side["format"] == "nauscat-layout/1" and side["converged"] and side["orders"] > 4
    assert radiance.shape == sigma.shape == (12, 16, 3) and kind.shape == (12, 16) and kind.dtype == np.uint8
    assert set(np.unique(kind)) == {1, 2}  # the rising view: ground below, sky above, no space
    assert (kind[0] == 2).all() and (kind[-1] == 1).all()  # top row first: the sky on top
    lit = radiance > 1e-3 * radiance.max()
    # the bars carry the forward peak's bound since issue 24 (they were smaller than the real error
    # near the sun): at 64x48 on this view measured 2.9 % at worst (sky next to the sun), 0.6 % at the
    # 95th percentile, 0.01-0.3 % typical (bench/results/truth/uncertainty-64.json); issue 24's goal of
    # 0.5 % everywhere is not met there
    rel = sigma[lit] / radiance[lit]
    assert rel.max() <= 0.03 and np.percentile(rel, 95) <= 0.01 and np.median(rel) < 0.005
    # Bruneton's port against the truth: its sky, its ground (a uniform albedo, as the reference's)
    # and its output within 0.02 (linear radiance; 8-bit output as a fraction): measured at most
    # 0.0065, 0.0019 and 1/255 over the pixels one in from the horizon
    code = main(["diff", str(ref), project + "#rising", "-D", "GROUND_TEXTURE=0", "--tolerance", "0.02",
                 "--no-flip", "-o", str(tmp_path / "report")])  # the report too: RGB reference, RGBA port
    out = capsys.readouterr().out
    import re

    assert "None" not in out and re.search(r"^sky\s+~ skyDepth\s+idle", out, re.M)  # the port's depth: not in the layout
    assert (tmp_path / "report" / "report.html").exists() and (tmp_path / "report" / "images" / "sky-sky-diff.png").exists()
    rows = {r[0]: r for r in (line.split() for line in out.splitlines()) if r[:1] in (["sky"], ["ground"], ["tonemap"])
            and r[1] != "~"}
    assert [rows[p][1:3] for p in ("sky", "ground", "tonemap")] == [["sky", "pass"], ["ground", "pass"],
                                                                    ["output", "pass"]], out
    assert code == 1  # the port's LUT passes are one-sided: warnings, no failure
    # the port's textured ground, as drawn, is not the reference's uniform one: the ground fails
    assert main(["diff", str(ref), project + "#rising", "--tolerance", "0.02", "--no-flip"]) == 2
