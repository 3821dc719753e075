"""Where the methods fail: the faithful ports keep their faults, the fixed variant does not."""
from __future__ import annotations

import math

import numpy as np
import pytest

from nauscat.studies import stability
from nauscat.studies.stability import Point, run_point

SIZE = (24, 24)


def point(port, **kw):
    params = dict(stability.DEFAULT, **kw)
    return Point(port, params["thickness"], params["scale_depth"], params["altitude"], params["sun"],
                 params["radius"], int(params["samples"]), SIZE)


def test_fixed_variant_has_no_nan_or_inf_in_the_quick_sweep():
    pts = [p for _, p in stability.points(quick=True, ports=("fixed",))]
    results = stability.run(quick=True, workers=2, progress=False, ports=("fixed",))
    assert len(results) == len(pts) >= 20
    assert sum(r["nan_inf"] for r in results) == 0
    # inside the fit's range (2.5 %, 0.25, R 10, camera in the atmosphere, sun up, 5+ samples):
    # within 2 % of the reference (the scale() fit itself is good to 2.5 %)
    summary = stability.summary(results)["fixed"]
    assert summary["in_fit_worst"] < 0.02, summary
    assert summary["worst_rel_rmse"] < 0.1  # and nowhere in the sweep off by more than 10 %


def test_faithful_port_below_the_surface_gives_non_finite_values():
    r = run_point(point("unity", altitude=-0.1))
    assert r["nan_inf"] > 0, "a camera below the ground must show the port's NaN/Inf, not hide them"
    fixed = run_point(point("fixed", altitude=-0.1))
    assert fixed["nan_inf"] == 0


def test_switch_is_continuous_in_the_fixed_variant_only():
    fixed = run_point(point("fixed", altitude=1.0))
    assert fixed["switch_jump_8bit"] <= 1  # one function on both sides: at most a rounding step
    unity = run_point(point("unity-perpixel", altitude=1.0))
    assert unity["switch_jump_8bit"] > 20  # the original's two shader sets disagree on the boundary


def test_ground_shader_failures_are_reported():
    rows = {(r["radius"], r["shader"]): r for r in stability.ground_failures()}
    small = rows[(1.0, "GroundFromSpace")]
    assert small["exceeds_one"] and small["T_written_blue"] == pytest.approx(1.027, abs=2e-3)  # §3.2e
    assert rows[(10.0, "GroundFromSpace")]["T_written_blue"] == pytest.approx(0.944, abs=2e-3)
    assert rows[(10.0, "GroundFromSpace")]["T_consistent_blue"] == pytest.approx(0.893, abs=2e-3)
    forty = rows[(40.0, "GroundFromAtmosphere")]
    assert forty["T_written_blue"] == pytest.approx(forty["T_consistent_blue"], rel=1e-12)  # right only at 40
    big = rows[(1e4, "GroundFromAtmosphere")]
    assert big["T_written_blue"] < big["T_consistent_blue"] - 0.05  # too dark at Unity's radius


def test_unity_port_off_the_fit_is_worse_than_fixed():
    off = dict(thickness=0.1, scale_depth=0.1)
    unity = run_point(point("unity", **off))
    fixed = run_point(point("fixed", **off))
    assert unity["rel_rmse"] is not None and fixed["rel_rmse"] is not None
    assert fixed["rel_rmse"] < 0.1 < unity["rel_rmse"]


def test_maps_and_summary_are_written(tmp_path):
    results = [run_point(point(port, thickness=t)) | {"map": "thickness x scale depth"}
               for port in ("unity", "fixed") for t in (0.01, 0.025)]
    out = stability.write(results, str(tmp_path))
    assert len(out["maps"]) == 1 and out["summary"]["fixed"]["points"] == 2
    from PIL import Image

    assert Image.open(out["maps"][0]).size[0] > 300
    assert math.isfinite(out["summary"]["fixed"]["worst_rel_rmse"])
    np.testing.assert_equal(out["ground"][0]["radius"], 1.0)


# ------------------------------------------------------------------------------ the LUT ports
@pytest.mark.parametrize("port", ["bruneton", "hillaire"])
@pytest.mark.parametrize("sun", [60.0, 90.0])
def test_lut_ports_are_continuous_across_the_top_boundary(port, sun):
    """Just inside against just outside the top of the atmosphere, the sun high and on the horizon:
    no jump but rounding. (Hillaire's port jumped 103 steps: the ground past its aerial-perspective
    volume was clamped to the last slice; and its sky-view LUT was 4.8 % off just below the top.)"""
    r = run_point(point(port, altitude=1.0, sun=sun))
    assert r["nan_inf"] == 0 and r["switch_jump_8bit"] <= 3, r
    assert r["rel_rmse"] < 0.01  # on the boundary, single scattering against the reference


@pytest.mark.parametrize("port", ["bruneton", "hillaire"])
@pytest.mark.parametrize("case", [dict(altitude=-0.1), dict(altitude=0.0), dict(altitude=1.02), dict(sun=135.0),
                                  dict(radius=1.0), dict(radius=6.36e6), dict(thickness=0.01, scale_depth=0.1),
                                  dict(thickness=0.1, scale_depth=0.5), dict(samples=1)])
def test_lut_ports_are_finite_at_their_parametrisations_edges(port, case):
    r = run_point(point(port, **case))
    assert r["nan_inf"] == 0, r["nan_inf_by_target"]
    if r["rel_rmse"] is None:  # only where there is nothing to measure, and it says which
        assert r["unmeasured"] in ("no sky pixels in view",
                                   "the reference is dark (the sun below the horizon: no single scattering)")
    elif case.get("samples") != 1:
        # Measured: Bruneton 0.3-3.3 %, Hillaire 0.4-2.2 % over these cases (24 x 24)
        assert r["rel_rmse"] < 0.05, r["rel_rmse"]


def test_hillaire_ground_past_the_volume_is_marched():
    """The ground farther than the aerial-perspective volume reaches (the horizon is 2x farther
    than AP_RANGE here) gets the rest of its path marched: it matches the ground marched per
    pixel all the way (before the fix, up to 6x too dark)."""
    from nauscat.project.loader import load
    from nauscat.render.execution.runtime import Runtime

    p = point("hillaire", altitude=0.2, sun=60.0)
    camera = stability.camera_for(p)

    def ground(**extra):
        project = load(str(stability.projects_folder() / "earth-from-space" / "hillaire.xml"),
                       defines=stability.defines_for(p) | extra)
        rt = Runtime(project, size=p.size, pipeline="limb")
        try:
            rt.cameras["Limb"].values.update(camera)
            rt.lights["Sun"].values.update(DIRECTION=stability.sun_for(p), NORMALIZED_DIRECTION=stability.sun_for(p))
            rt.render()
            return rt.read("ground")
        finally:
            rt.release()

    volume = ground()
    marched = ground(SKYVIEW_MAX_ALTITUDE=0.1, SPACE_SAMPLES=64)  # every pixel marched, 64 samples
    drawn = (volume[..., 3] > 0) & (marched[..., 3] > 0)
    assert drawn.sum() > 50
    rel = np.abs(volume[drawn, :3] / np.maximum(marched[drawn, :3], 1e-6) - 1.0)
    # measured: median 3.3 %, at worst 15 % next to the horizon, where the 16 x 16 froxels are
    # coarser than the pixels (AP_RANGE 0.1: 1.5 % and 3.8 %; marching everything: 0.01 %);
    # clamped to the last slice, the far ground was off by a factor up to 6
    assert np.median(rel) < 0.05 and rel.max() < 0.2, (np.median(rel), rel.max())
