"""The comparison harness: metrics against analytic values, alignment and statuses on synthetic
captures, and real captures of the scattering ports."""
from __future__ import annotations

import json
import math
import shutil
import subprocess
import xml.etree.ElementTree as ET

import numpy as np
import pytest

import nauscat
from nauscat.comparison import Mapping, Tolerance, compare
from nauscat.comparison.diff import compare_captures
from nauscat.comparison.metrics import flip_mean, measure
from nauscat.errors import NauscatError
from nauscat.captures import Capture, PassCapture, load_capture, save
from tests.conftest import REPO

SPACE = REPO / "projects" / "earth-from-space"


# ---------------------------------------------------------------------------------------- metrics

def test_metrics_of_one_changed_pixel():
    a = np.zeros((4, 5, 3), np.float32)
    b = a.copy()
    b[2, 3, 1] = 0.5
    mt = measure(a, b, fail=0.1, warn=0.01, data_range=1.0)
    assert mt.max_abs == 0.5 and mt.max_at == (2, 3, 1)
    assert mt.mean_abs == pytest.approx(0.5 / 60)
    assert mt.rmse == pytest.approx(math.sqrt(0.25 / 60))
    assert mt.psnr == pytest.approx(10 * math.log10(1 / (0.25 / 60)))
    assert mt.rel_mse == pytest.approx(0.25 / 1e-3 / 60)  # (a-b)^2 / (a^2 + 1e-3) with a = 0
    assert mt.over_fail == pytest.approx(1 / 20) and mt.over_warn == pytest.approx(1 / 20)
    same = measure(a, a, 0.1, 0.1)
    assert same.max_abs == 0 and math.isinf(same.psnr) and same.max_at is None


def test_metrics_normalise_8bit_and_count_non_finite():
    a = np.full((2, 2, 4), 255, np.uint8)
    b = a.copy()
    b[0, 0, 0] = 254
    mt = measure(a, b, fail=0.5 / 255, warn=0.5 / 255)
    assert mt.max_abs == pytest.approx(1 / 255) and mt.data_range == 1.0  # 8-bit in [0, 1] units
    f = np.ones((3, 3, 1), np.float32)
    g = f.copy()
    g[1, 1, 0] = np.nan
    g[0, 0, 0] = np.inf
    mt = measure(f, g, 1e-6, 1e-6)
    assert (mt.nan_a, mt.inf_a, mt.nan_b, mt.inf_b) == (0, 0, 1, 1)
    assert mt.max_abs == 0  # measured where both are finite
    assert mt.over_fail == pytest.approx(2 / 9)  # non-finite pixels count as over


def test_flip_is_zero_for_equal_images_and_never_exits():
    rng = np.random.default_rng(1)
    a = (rng.random((32, 32, 4)) * 255).astype(np.uint8)
    assert flip_mean(a, a) == 0.0
    b = a.copy()
    b[8:24, 8:24] = 0
    assert flip_mean(a, b) > 0.05
    assert flip_mean(a[..., :1], a[..., :1]) is None or flip_mean(a[..., :1], a[..., :1]) == 0.0
    assert flip_mean(np.full((4, 4, 3), np.nan, np.float32), a[:4, :4, :3]) is None


# ------------------------------------------------------------------------------ synthetic captures

def cap(*passes, tolerances=None):
    info = {"size": [4, 4], "tolerances": tolerances or {}}
    return Capture([PassCapture(name, "default", 0.001, outs) for name, outs in passes], info)


def img(value, shape=(4, 4, 4)):
    return np.full(shape, value, np.float32)


def test_alignment_statuses_and_first_divergent():
    a = cap(("p1", {"x": img(0.0)}), ("p2", {"y": img(0.0)}), ("p3", {"z": img(0.0)}), ("only_a", {"w": img(0)}))
    b = cap(("p1", {"x": img(0.0)}), ("p2", {"y": img(0.5)}), ("p3", {"z": img(1.0)}), ("only_b", {"v": img(0)}))
    c = compare_captures(a, b)
    status = {p.name: p.status for p in c.passes}
    assert status == {"p1": "pass", "p2": "fail", "p3": "fail", "only_a": "only-a", "only_b": "only-b"}
    assert c.first_divergent == "p2" and c.exit_code == 2
    assert c.result("p2", "y").metrics.max_abs == pytest.approx(0.5)


def test_warnings_only_give_exit_1_and_shapes_exit_3():
    a = cap(("p", {"x": img(0.0)}))
    b = cap(("p", {"x": img(0.01)}))
    assert compare_captures(a, b, tolerance=Tolerance(fail=0.1, warn=0.001)).exit_code == 1
    assert compare_captures(a, b, tolerance=Tolerance(fail=0.1, warn=0.1)).exit_code == 0
    assert compare_captures(a, b, tolerance=Tolerance(fail=0.001, warn=0.001, fail_percent=100)).exit_code == 1
    c = compare_captures(a, cap(("p", {"x": img(0.0, (8, 4, 4))})))
    assert c.exit_code == 3 and c.passes[0].outputs[0].status == "shape"


def test_mapping_aligns_differently_named_passes_and_outputs(tmp_path):
    a = cap(("ground", {"ground": img(0.25)}))
    b = cap(("terrain", {"albedo": img(0.25)}))
    unmapped = compare_captures(a, b)
    assert {p.status for p in unmapped.passes} == {"only-a", "only-b"}
    path = tmp_path / "map.json"
    path.write_text(json.dumps({"passes": {"ground": "terrain"}, "outputs": {"ground.ground": "albedo"}}))
    mapped = compare_captures(a, b, Mapping.load(str(path)))
    assert [p.status for p in mapped.passes] == ["pass"] and mapped.passes[0].name == "ground ~ terrain"
    path.write_text('{"passes": {"ground": "terrain",}}')
    with pytest.raises(NauscatError, match=r"map\.json:1:\d+: not valid JSON"):
        Mapping.load(str(path))


def test_per_pass_tolerances_from_the_project_and_the_command_line():
    a = cap(("p1", {"x": img(0.0)}), ("p2", {"x": img(0.0)}), tolerances={"p1": {"fail": 0.2, "warn": 0.2}})
    b = cap(("p1", {"x": img(0.1)}), ("p2", {"x": img(0.1)}))
    c = compare_captures(a, b)
    assert [p.status for p in c.passes] == ["pass", "fail"]  # p1's own tolerance from its project
    c = compare_captures(a, b, per_pass={"p2": Tolerance(0.5, 0.5)})
    assert [p.status for p in c.passes] == ["pass", "pass"]


# --------------------------------------------------------------------------------- real captures

def test_unity_against_nau_reproduces_the_seed(gl_ctx):
    """The seed saw the two ports agree on the sky and differ on the Earth: measured here."""
    c = compare(str(SPACE / "unity.xml"), str(SPACE / "nau.xml"), size=(48, 48), ctx=gl_ctx)
    assert c.result("sky", "sky").metrics.max_abs == 0.0  # the same SkyFromSpace shader
    ground = c.result("ground", "ground")
    assert ground.status == "fail" and ground.metrics.mean_abs > 0.03 and ground.metrics.psnr < 25
    assert c.first_divergent == "ground" and c.exit_code == 2
    assert c.result("tonemap", "output").metrics.flip > 0.1


def test_a_project_against_itself_is_exact(gl_ctx):
    c = compare(str(SPACE / "gpugems.xml") + "#close", str(SPACE / "gpugems.xml") + "#close", size=(40, 40),
                ctx=gl_ctx)
    assert c.exit_code == 0 and c.first_divergent is None
    assert all(o.metrics.max_abs == 0 for p in c.passes for o in p.outputs)
    assert [p.name for p in c.passes] == ["space", "ground", "sky", "tonemap"]


def test_capture_folder_round_trip(gl_ctx, tmp_path):
    from nauscat.render.execution.capture import capture

    project = nauscat.load(str(SPACE / "unity.xml"))
    original = capture(project, size=(24, 20), pipeline="close", ctx=gl_ctx)
    save(original, str(tmp_path / "cap"))
    manifest = json.loads((tmp_path / "cap" / "manifest.json").read_text())
    assert manifest["gl_renderer"] and manifest["size"] == [24, 20] and len(manifest["project_sha256"]) == 64
    assert [p["name"] for p in manifest["passes"]] == ["ground", "sky", "tonemap"]
    ground = manifest["passes"][0]["outputs"][0]
    assert ground["dtype"] == "float32" and ground["shape"] == [20, 24, 4]
    assert (tmp_path / "cap" / ground["png"]).exists()
    assert not list((tmp_path / "cap").rglob(".nauscat-*")), "no temporary files left"
    back = load_capture(str(tmp_path / "cap"))
    for p, q in zip(original.passes, back.passes):
        assert p.outputs.keys() == q.outputs.keys()
        for k in p.outputs:
            assert p.outputs[k].dtype == q.outputs[k].dtype
            assert p.outputs[k].tobytes() == q.outputs[k].tobytes()  # native precision, bit for bit
    assert compare_captures(original, back).exit_code == 0


def test_cli_diff_exit_codes_and_reports(tmp_path, capsys):
    from nauscat.cli import main

    unity, nau = str(SPACE / "unity.xml"), str(SPACE / "nau.xml")
    assert main(["diff", unity, unity, "--size", "32x32", "--no-flip"]) == 0
    assert main(["diff", unity, nau, "--size", "32x32", "-o", str(tmp_path / "r")]) == 2
    out = capsys.readouterr().out
    assert "first divergent pass: ground" in out
    suite = ET.parse(tmp_path / "r" / "junit.xml").getroot()
    assert suite.get("failures") == "2" and int(suite.get("tests")) == 5  # ground and the output fail
    data = json.loads((tmp_path / "r" / "report.json").read_text())
    assert data["exit_code"] == 2 and data["first_divergent"] == "ground"
    # a generous tolerance for the ground and the output: passes
    assert main(["diff", unity, nau, "--size", "32x32", "--tolerance", "ground=1", "--tolerance",
                 "tonemap=1", "--no-flip"]) == 0
    assert main(["capture", unity, "-o", str(tmp_path / "c"), "--size", "32x32"]) == 0
    assert main(["diff", str(tmp_path / "c"), unity, "--size", "16x16", "--no-flip"]) == 3
    assert main(["diff", str(tmp_path / "missing"), unity]) == 4
    assert main(["diff", unity + "#nope", unity]) == 4
    err = capsys.readouterr().err
    assert "diff source not found" in err and "pipeline 'nope' is not defined" in err and "Traceback" not in err


@pytest.mark.skipif(shutil.which("chromium") is None, reason="Debian's chromium is not installed (.ci/run installs it)")
def test_report_opens_in_headless_chromium_with_every_image(gl_ctx, tmp_path):
    from nauscat.comparison import report

    c = compare(str(SPACE / "unity.xml"), str(SPACE / "nau.xml"), size=(32, 32), ctx=gl_ctx)
    paths = report.write(c, str(tmp_path / "report"))
    url = (tmp_path / "report" / "report.html").as_uri()
    flags = ["--headless", "--no-sandbox", "--disable-gpu", "--allow-file-access-from-files"]
    dom = subprocess.run(["chromium", *flags, "--dump-dom", url], capture_output=True, text=True, timeout=120)
    assert dom.returncode == 0, dom.stderr[-2000:]
    loaded = dom.stdout.split('data-images="')[1].split('"')[0]
    ok, total = map(int, loaded.split("/"))
    assert total >= 12 and ok == total, loaded  # A, B and a heat map per output, all decoded
    assert "https://" not in open(paths["html"]).read()  # nothing fetched from a network
    shot = tmp_path / "shot.png"
    subprocess.run(["chromium", *flags, "--window-size=1000,1400", f"--screenshot={shot}", url],
                   capture_output=True, timeout=120)
    from PIL import Image

    pixels = np.asarray(Image.open(shot).convert("RGB"))
    assert pixels.shape[0] >= 1000 and pixels.std() > 10  # a page, not a blank screen
