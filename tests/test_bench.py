"""The speed/accuracy study and the error budget: methods found by folder, their axes, metrics
against the references, the Pareto front, a small real sweep (O'Neil's original against Bruneton
on the sunrise), the budget's choice re-rendered within budget, and the same sweep on Dask."""
from __future__ import annotations

import json
import re
import shutil
from pathlib import Path

import numpy as np
import pytest

import nauscat
from nauscat.studies import bench, budget
from nauscat.studies import methods as M

REPO = Path(__file__).resolve().parents[1]
SUNRISE = REPO / "projects" / "sunrise"


@pytest.fixture(autouse=True)
def private_cache(tmp_path, monkeypatch):
    monkeypatch.setenv("NAUSCAT_CACHE", str(tmp_path / "cache"))


def test_pareto_front_keeps_only_unbeaten_points():
    rows = [{"amortised_ms": t, "rel_rmse": e, "label": n} for t, e, n in
            [(1, 0.5, "a"), (2, 0.6, "b"), (3, 0.1, "c"), (4, 0.1, "d"), (5, 0.01, "e"), (6, None, "f")]]
    assert [r["label"] for r in bench.pareto_front(rows)] == ["a", "c", "e"]


def test_error_metrics_on_known_images():
    ref = np.full((4, 4, 3), 0.5)
    mask = np.ones((4, 4), bool)
    port = ref * 1.01  # 1 % too bright everywhere
    m = bench.error_metrics(port, ref, mask, exposure=2.0)
    assert m["rel_rmse"] == pytest.approx(0.01) and m["max_rel"] == pytest.approx(0.01)
    np.testing.assert_allclose(m["bias_rgb"], 0.01)
    # 1 - exp(-2 * 0.505) vs 1 - exp(-2 * 0.5): 255 * 0.0037 = less than one 8-bit step
    assert m["max_8bit_step"] <= 1
    assert bench.error_metrics(ref, ref, mask, 2.0)["rel_rmse"] == 0


def test_unity_tone_map_is_inverted_exactly():
    linear = np.array([[[0.0, 0.3, 2.0, 1.0]]], np.float32)
    shown = 1 - np.exp(-0.8 * linear)
    np.testing.assert_allclose(bench.linear_sky(True, shown, 0.8)[0, 0], linear[0, 0, :3], rtol=1e-5,
                               atol=1e-6)
    np.testing.assert_array_equal(bench.linear_sky(False, linear, 0.8), linear[..., :3])


# ------------------------------------------------------------------------ methods, by folder
def test_methods_are_found_by_folder_and_the_others_say_why():
    found, skipped = M.discover(SUNRISE, "rising")
    assert {m.name for m in found} == {"bruneton", "hillaire", "fixed", "reference", "unity-perpixel", "unity-r10"}
    why = {Path(s.path).name: s.reason for s in skipped}
    assert "declares no RENDERER bSkyToneMapped" in why["gpugems.xml"]
    assert "draws another scene (radii 10000 / 10250" in why["unity.xml"]  # Scrawk's scale, not the folder's
    orders = {m.name: m.orders for m in found}
    assert orders["unity-r10"] == 1 and orders["bruneton"] > 1  # O'Neil is single scattering


def scene_tree(tmp_path, keep: dict[str, set[str]]) -> Path:
    """A project tree of its own (shaders, textures, .nauscat-root) whose sunrise folder holds only
    the ports named in `keep`, each with only the named constants' sweeps left: a user's folder."""
    root = tmp_path / "tree"
    shutil.copytree(REPO / "shaders", root / "shaders")
    shutil.copytree(REPO / "projects" / "common", root / "projects" / "common")
    shutil.copy(REPO / ".nauscat-root", root / ".nauscat-root")
    folder = root / "projects" / "sunrise"
    folder.mkdir()
    for port, sweeps in keep.items():
        for ext in ("xml", "mlib"):
            src = SUNRISE / f"{port}.{ext}"
            if not src.exists():
                continue
            text = src.read_text()
            if ext == "xml":
                def strip(match):
                    name = re.search(r'name="([^"]+)"', match.group(0)).group(1)
                    tag = match.group(0)
                    return tag if name in sweeps else re.sub(r'\s(sweep|sweepGroup)="[^"]*"', "", tag)
                text = re.sub(r"<constant\b[^>]*/>", strip, text)
            (folder / src.name).write_text(text)
    return folder


def test_a_port_dropped_into_a_folder_is_a_method(tmp_path):
    folder = scene_tree(tmp_path, {"unity-perpixel": {"SAMPLES"}})
    shutil.copy(folder / "unity-perpixel.xml", folder / "my-port.xml")  # reads unity-perpixel.mlib
    (folder / "notes.xml").write_text("<project name='x'><pipelines/></project>")
    found, skipped = M.discover(folder, "rising")
    assert [m.name for m in found] == ["my-port", "unity-perpixel"]
    assert [Path(s.path).name for s in skipped] == ["notes.xml"] and skipped[0].reason


def test_axes_come_from_the_projects_sweeps():
    unity = nauscat.load(str(SUNRISE / "unity-r10.xml"))
    axes = M.axes(unity)
    samples = [s["SAMPLES"] for s in axes["SAMPLES"]]
    assert samples == sorted(samples) and 2.0 in samples and len(samples) >= 4
    quick = M.axes(unity, quick=True)["SAMPLES"]
    assert len(quick) <= 4 and {"SAMPLES": float(unity.constants["SAMPLES"])} in quick  # its own value kept
    for setting in M.settings(unity):  # a group's members vary together
        axis, defines = setting
        groups = M.groups(unity)
        for members in groups.values():
            idx = {tuple(t.values).index(defines[t.name]) for t in members if defines[t.name] in t.values}
            assert len(idx) <= 1 or len(members) == 1
    demo = nauscat.load(str(REPO / "projects" / "demo" / "earth.xml"))
    assert "declares no RENDERER" in M.qualify(demo, None)


def test_config_defines_reach_the_project():
    cfg = bench.Config(str(SUNRISE / "unity-r10.xml"), "rising", "unity-r10", (8, 8), (("SAMPLES", 5.0),))
    assert cfg.defines() == {"SAMPLES": 5.0} and cfg.value("SAMPLES") == 5.0 and cfg.label == "unity-r10"
    loaded = nauscat.load(cfg.project, defines=cfg.defines())
    assert float(loaded.constants["SAMPLES"]) == 5.0


# ------------------------------------------------------------------------------ a real sweep
@pytest.fixture(scope="module")
def sweep_rows():
    # the session's cache (conftest): the truths' fields are shared with the other tests
    configs = []
    for name in ("unity-r10", "bruneton"):
        project = nauscat.load(str(SUNRISE / f"{name}.xml"))
        found = bench.configurations(project, "rising", (24, 24), quick=True)
        base = [c for c in found if c.baseline and all(c.value(k) == v for k, v in bench.BASELINE.items())]
        configs.append((base or found)[0])  # O'Neil's original (2 samples, 96 slices); Bruneton as written
    rows = bench.run_sweep(configs, frames=2, warmup=1, workers=2, progress=False, quick=True)
    return {r["method"]: r for r in rows}


def test_oneil_is_single_scattering_and_bruneton_is_the_truth(sweep_rows):
    oneil, bruneton = sweep_rows["unity-r10"], sweep_rows["bruneton"]
    # the sunrise sky has much multiple scattering: O'Neil's original is far from the truth and
    # closer to single scattering, its model; Bruneton's every order is within 1 % of the truth
    assert oneil["rel_rmse"] > 0.08 and oneil["sky_single_rel_rmse"] < oneil["rel_rmse"]
    assert bruneton["rel_rmse"] < 0.01 and bruneton["sky_single_rel_rmse"] > 0.1
    assert bruneton["ground_measured"] and bruneton["ground_truth_rel_rmse"] < 0.02
    assert not oneil["ground_measured"]  # its ground is a texture coloured by the atmosphere
    # the precomputation is timed apart and spread over 60 frames
    assert oneil["precompute_ms"] == 0 and bruneton["precompute_ms"] > 0
    assert bruneton["amortised_ms"] == pytest.approx(bruneton["ms_median"] + bruneton["precompute_ms"] / 60)
    assert oneil["baseline"] and not bruneton["baseline"]
    for r in sweep_rows.values():
        assert r["ms_median"] > 0 and r["renderer"] and r["nan_inf"] == 0
        assert r["threads"] == "1"  # two workers on two cores: one rasteriser thread each


def test_sweep_writes_results_and_charts(sweep_rows, tmp_path):
    results = bench.with_baseline_ratios(list(sweep_rows.values()))
    assert next(r for r in results if r["baseline"])["x_baseline"] == pytest.approx(1.0)
    paths = bench.write_results(results, str(tmp_path / "out"), {"machine": "test"})
    data = json.loads(open(paths["json"]).read())
    assert len(data["results"]) == 2 and data["pareto_fronts"]
    assert open(paths["csv"]).read().count("\n") == 3
    from PIL import Image

    charts = [k for k in paths if k.startswith("chart")]
    assert charts and all(Image.open(paths[k]).size[0] > 400 for k in charts)


def test_error_budget_sentence_and_choice(sweep_rows):
    rows = list(sweep_rows.values())
    pick, why = budget.pick(rows, steps=2.0, needs_ground=False)  # the sky alone
    assert pick["method"] == "bruneton"
    assert "single scattering is at best" in why and "needs multiple scattering" in why
    pick, why = budget.pick(rows, steps=2.0, needs_ground=True)
    assert pick["method"] == "bruneton"
    assert "left out: unity-r10" in why  # its ground is not measured and the view shows ground
    pick, why = budget.pick(rows, steps=30.0, needs_ground=False)  # the sky alone, a loose budget
    assert pick["amortised_ms"] == min(r["amortised_ms"] for r in rows if budget.within(r, 30.0, None, False))
    pick, why = budget.pick(rows, steps=0.0, relative=1e-9)
    assert pick is None and "no configuration is within" in why
    skyless = [dict(r, rel_rmse=None, sky_truth_rel_rmse=None) for r in rows]  # a view with no sky pixels
    pick, why = budget.pick(skyless, steps=0.0, needs_ground=False)
    assert pick is None and "its sky not measured" in why


def test_error_budget_choice_rerendered_is_within_budget(tmp_path, capsys):
    """`render --error-budget` on a user's folder of two methods (Hillaire is 13-14 steps off at this sunrise, O'Neil 36-50 and without a measured ground): measured once and cached, the choice
    is the cheapest within budget, and rendered again it stays within it."""
    from nauscat.cli import main

    folder = scene_tree(tmp_path, {"hillaire": {"MS_SIZE", "SKYVIEW_SAMPLES"}, "unity-perpixel": {"SAMPLES"}})
    project = nauscat.load(str(folder / "hillaire.xml"))
    rows, skipped, needs_ground = budget.search(project, "rising", (24, 24), steps=16.0, quick=True, workers=2,
                                                progress=False)
    assert needs_ground and not skipped
    pick, why = budget.pick(rows, steps=16.0, needs_ground=True)
    assert pick is not None and pick["method"] == "hillaire" and pick["max_8bit_step"] <= 16
    ok = [r for r in rows if budget.within(r, 16.0, None, True)]
    assert pick["amortised_ms"] == min(r["amortised_ms"] for r in ok)
    again = budget.search(project, "rising", (24, 24), steps=16.0, quick=True)[0]
    assert again == rows  # from the cache, nothing measured again
    check = bench.run_sweep([budget.config_of(pick)], frames=1, warmup=0, workers=1, progress=False, quick=True)[0]
    assert check["max_8bit_step"] <= 16
    out = tmp_path / "chosen.png"
    assert main(["render", str(folder / "hillaire.xml"), "--pipeline", "rising", "--size", "24x24",
                 "--error-budget", "16", "--budget-sweep", "quick", "-o", str(out)]) == 0
    err = capsys.readouterr().err
    assert "error budget: chose" in err and "left out: unity-perpixel" in err and out.exists()


def test_sweep_on_a_local_dask_cluster():
    distributed = pytest.importorskip("distributed")
    project = nauscat.load(str(SUNRISE / "unity-r10.xml"))
    configs = bench.configurations(project, "rising", (16, 16), quick=True)[:1]
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster:
        results = bench.run_sweep(configs, frames=2, warmup=1, dask_address=cluster.scheduler_address,
                                  progress=False, quick=True)
    assert [r["method"] for r in results] == ["unity-r10"] and np.isfinite(results[0]["rel_rmse"])


def test_precompute_is_keyed_by_what_it_depends_on():
    """Bruneton's precomputation is timed once for the configurations that share it: a tessellation
    leaves it unchanged, a LUT size does not; O'Neil's port has none."""
    path = str(SUNRISE / "bruneton.xml")
    key = {n: bench.precompute_key(nauscat.load(path, defines=d), "rising", (64, 64))
           for n, d in (("own", {}), ("mesh", {"EARTH_SLICES": 48.0, "EARTH_STACKS": 32.0}),
                        ("lut", {"TRANSMITTANCE_WIDTH": 64.0, "TRANSMITTANCE_HEIGHT": 16.0}))}
    assert key["own"] == key["mesh"] != key["lut"] and key["own"] is not None
    assert bench.precompute_key(nauscat.load(str(SUNRISE / "unity-r10.xml")), "rising", (64, 64)) is None
