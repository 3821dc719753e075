"""Nau3D's own example projects, rendered with their real shaders and models: read in place (Nau3D's
models/ beside the projects, allowed with allow_outside), or, where the project names a model the
corpus lacks, from a temporary copy that gets a stand-in for it; then we check what can be checked:
the model is on screen and lit from the named light's side, and the shadow falls away from the light."""
from __future__ import annotations

import os
import shutil
from pathlib import Path

import numpy as np
import pytest

import nauscat
from nauscat.project.xmlread import read_file

CORPUS = Path(os.environ.get("NAUSCAT_CORPUS", Path(__file__).resolve().parents[1].parent / "shared" / "nau3d-projects"))
MODELS = CORPUS.parent / "models"  # Nau3D's models/, where the projects' ../../models/... lead
pytestmark = [pytest.mark.corpus, pytest.mark.skipif(not (CORPUS.is_dir() and MODELS.is_dir()),
                                reason=f"the Nau3D corpus is not at {CORPUS} (with its models at {MODELS})")]


def load_in_place(rel: str):
    """The corpus project as it is: its own shaders and models (no file of it is missing)."""
    project = nauscat.load(str(CORPUS / rel), lenient=True, allow_outside=[str(MODELS)])
    missing = [str(w) for w in project.warnings if "not found" in w.message or "outside" in w.message]
    assert not missing, missing
    return project


def xfail_if_blocks_unsupported(project) -> None:
    """The lighting library's per-pixel point and spot lights bind their uniforms in uniform blocks
    (block=); until nauscat feeds blocks, a lenient load drops those bindings and the shader reads
    zeros, so these two cannot show their light yet."""
    p = project.pipeline.passes[0]
    used = {inj.shader_from for inj in p.injection_maps if inj.shader_from}
    dropped = [w for w in project.warnings if "uniform blocks (block=) are not supported" in w.message]
    for qname in used:
        mat = project.material(qname)
        root = read_file(mat.loc.path)
        for node in root.findall("materials"):
            for m in node.findall("material"):
                if m.get("name") != qname.partition("::")[2]:
                    continue
                blocks = [vo for sh in m.findall("shader") for vs in sh.findall("values")
                          for vo in vs.findall("valueof") if vo.get("block")]
                if blocks and dropped:
                    pytest.xfail(f"material '{qname}' binds {len(blocks)} uniforms through uniform blocks, which "
                                 "this build does not feed yet")


def write_bench(path: Path) -> None:
    """For the shadow testbench, whose model (models/ntg-bench/bench.obj) the corpus lacks: a 60 x 60
    floor and a 6-unit block on it, so a shadow has room. Like the real bench's ground (material
    pasted__TerraRelvaSG, map_Kd terra_relva.jpg) it is textured: the testbench's shader takes the
    material's diffuse colour only when the material has a texture besides the shadow map (its
    `texCount != 2` test), so an untextured stand-in would be drawn black by the project's own shader."""
    def box(x0, x1, y0, y1, z0, z1):
        v = [(x, y, z) for x in (x0, x1) for y in (y0, y1) for z in (z0, z1)]
        faces = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
        return v, faces
    lines, base = ["mtllib bench.mtl", "vt 0 0", "usemtl ground"], 0
    for v, faces in (box(-30, 30, -1, 0, -30, 30), box(-3, 3, 0, 6, -3, 3)):
        lines += [f"v {x} {y} {z}" for x, y, z in v]
        lines += [f"f {a + 1 + base}/1 {b + 1 + base}/1 {c + 1 + base}/1 {d + 1 + base}/1" for a, b, c, d in faces]
        base += len(v)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("\n".join(lines) + "\n")
    (path.parent / "bench.mtl").write_text("newmtl ground\nKa 0.4 0.4 0.4\nKd 0.8 0.8 0.8\nmap_Kd ground.png\n")
    from PIL import Image

    Image.new("RGBA", (2, 2), (255, 255, 255, 255)).save(path.parent / "ground.png")


def lit_side_check(rt, project) -> None:
    """The model covers the middle of the frame, and it is brighter with its light than with the
    light turned round whenever the light shines from the camera's side (and darker otherwise)."""
    p = next(p for p in project.pipeline.passes if p.camera and p.lights)
    cam, light = rt.cameras[p.camera].values, rt.lights[p.lights[0]].values
    first = rt.render().read()[..., :3].astype(float)
    background = rt.views.viewport_values(cam.get("viewport"))["CLEAR_COLOR"]
    bg = np.array(background[:3]) * 255
    model = np.abs(first - bg).max(axis=2) > 8
    assert model.mean() > 0.02, "the model is not on screen"
    h, w = model.shape
    assert model[h // 4: 3 * h // 4, w // 4: 3 * w // 4].any()
    d = np.array(light["DIRECTION"][:3], float)
    toward_camera = -np.array(cam["VIEW"][:3], float)
    light["DIRECTION"] = (*(-d), 0.0)
    light["NORMALIZED_DIRECTION"] = (*(-d / np.linalg.norm(d)), 0.0)
    flipped = rt.render().read()[..., :3].astype(float)
    facing = float(np.dot(-d, toward_camera))
    if abs(facing) > 0.2:
        bright, dim = (first, flipped) if facing > 0 else (flipped, first)
        assert bright[model].mean() > dim[model].mean() + 5


CASES = ["simple/simple.xml"] + [f"lighting/{n}" for n in ("diffusePerVertex.xml", "diffuseAmbientPerPixel.xml",
                                                          "diffuseAmbientPerVertex.xml", "pointLight.xml",
                                                          "spotLight.xml", "shaderModels.xml")]


@pytest.mark.parametrize("rel", CASES)
def test_corpus_project_renders_lit_from_its_light(runtime_factory, rel):
    project = load_in_place(rel)
    xfail_if_blocks_unsupported(project)
    rt = runtime_factory(project, size=(64, 64))
    lit_side_check(rt, project)


def project_point(rt, camera: str, point, size) -> tuple[int, int]:
    """The (row, column) where a world point lands in a target of `size` seen by `camera`."""
    mats = rt.views.camera_matrices(camera, {"ABSOLUTE_RATIO": size[0] / size[1]})
    clip = mats.projection_view @ np.array([*point, 1.0])
    x, y = clip[:2] / clip[3]
    return int((1 - y) / 2 * size[1]), int((x + 1) / 2 * size[0])


def test_shadow_testbench_casts_the_shadow_away_from_the_light(tmp_path, runtime_factory):
    """The testbench with its own shaders and library, from a copy whose ../../models/ntg-bench/bench.obj
    is the stand-in of write_bench (the corpus lacks that model)."""
    dst = tmp_path / "corpus" / "shadows"
    shutil.copytree(CORPUS / "shadows", dst)
    write_bench(tmp_path / "models" / "ntg-bench" / "bench.obj")
    path = dst / "testebench-shadows.xml"
    project = nauscat.load(str(path), allow_outside=[str(tmp_path / "models")])
    rt = runtime_factory(project, size=(80, 60))
    rt.render(2)
    depth = rt.read("shadowMap")[..., 0]
    assert depth.min() < 1.0  # the depthmap2 pass drew the scene from its light camera
    assert "shadow#getShadowMap-LightCam" in rt.cameras
    image = rt.read("offscreenrender")[..., :3].astype(float)  # computeShadowsToRT, from testCamera
    size = (image.shape[1], image.shape[0])
    d = np.array(rt.lights["Sun"].values["DIRECTION"][:3])
    d /= np.linalg.norm(d)
    # the 6-unit block (half-width 3) throws its shadow onto the floor (y = 0) along the light's path,
    # out to 6 / -d.y along it: a floor point 9 units downlight is in shadow, 9 units uplight is lit
    horizontal = np.array([d[0], 0.0, d[2]]) / np.hypot(d[0], d[2])
    assert 6.0 / -d[1] * np.hypot(d[0], d[2]) > 9.0 + 1.0  # the shadow reaches past the sample point
    shadow_point, lit_point = 9.0 * horizontal, -9.0 * horizontal
    (r1, c1), (r2, c2) = project_point(rt, "testCamera", shadow_point, size), \
        project_point(rt, "testCamera", lit_point, size)
    assert 0 <= r1 < size[1] and 0 <= c1 < size[0] and 0 <= r2 < size[1] and 0 <= c2 < size[0]
    assert image[r1, c1].sum() < 0.5 * image[r2, c2].sum(), (image[r1, c1], image[r2, c2])
