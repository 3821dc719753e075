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
