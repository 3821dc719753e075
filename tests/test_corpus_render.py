"""Nau3D's own example projects, rendered: a temporary copy of the corpus project gets our own
minimal shaders (generated from each material's <valueof> list, so every uniform it binds exists)
and a model where the project names one; then we check what can be checked: the model is on screen
and lit from the named light's side."""
from __future__ import annotations

import os
import shutil
from pathlib import Path

import numpy as np
import pytest

import nauscat
from nauscat.geometry import sphere

CORPUS = Path(os.environ.get("NAUSCAT_CORPUS", Path(__file__).resolve().parents[1].parent / "shared" / "nau3d-projects"))
pytestmark = pytest.mark.skipif(not CORPUS.is_dir(), reason=f"the Nau3D corpus is not at {CORPUS}")

GLSL = {"MAT4": "mat4", "MAT3": "mat3", "VEC4": "vec4", "VEC3": "vec3", "VEC2": "vec2", "FLOAT": "float",
        "INT": "int", "UINT": "uint", "BOOL": "bool", "IVEC2": "ivec2"}


def write_obj(path: Path) -> None:
    """A unit sphere as OBJ, one material (Nau3D calls it DefaultOBJMaterial when there is none)."""
    mesh = sphere(32, 24)
    p, n, idx = mesh.attributes["position"], mesh.attributes["normal"], mesh.indices.reshape(-1, 3)
    lines = [f"v {x:.6f} {y:.6f} {z:.6f}" for x, y, z, _ in p] + [f"vn {x:.6f} {y:.6f} {z:.6f}" for x, y, z in n]
    lines += [f"f {a + 1}//{a + 1} {b + 1}//{b + 1} {c + 1}//{c + 1}" for a, b, c in idx if len({a, b, c}) == 3]
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("\n".join(lines) + "\n")


def shader_pair(values) -> tuple[str, str]:
    """A vertex and fragment shader declaring every uniform the material binds and drawing a
    Lambert-lit diffuse colour with whichever matrices and light direction it has."""
    decl, by = [], {}
    for v in values:
        glsl = "sampler2D" if v.type == "TEXTURE_BINDING" else GLSL.get(v.dtype, "vec4")
        if v.dtype == "VEC4" and v.type == "LIGHT":
            glsl = "vec4"
        decl.append(f"uniform {glsl} {v.uniform};")
        by[(v.type, v.component)] = v.uniform
    pvm = by.get(("RENDERER", "PROJECTION_VIEW_MODEL"))
    normal_m = by.get(("RENDERER", "NORMAL"))
    view = by.get(("RENDERER", "VIEW"))
    light = by.get(("LIGHT", "DIRECTION")) or by.get(("LIGHT", "NORMALIZED_DIRECTION"))
    diffuse = by.get(("COLOR", "DIFFUSE"))
    head = "#version 330\n" + "\n".join(dict.fromkeys(decl)) + "\n"
    vs = head + "in vec4 position;\nin vec3 normal;\nout vec3 n;\nout vec3 l;\nvoid main() {\n"
    vs += f"    n = {f'{normal_m} * normal' if normal_m else 'normal'};\n"
    vs += f"    l = {f'-({view} * vec4({light}.xyz, 0.0)).xyz' if light and view else 'vec3(0.0, 0.0, 1.0)'};\n"
    vs += f"    gl_Position = {f'{pvm} * position' if pvm else 'position'};\n}}\n"
    fs = head + "in vec3 n;\nin vec3 l;\nout vec4 colour;\nvoid main() {\n"
    fs += f"    vec4 base = {diffuse if diffuse else 'vec4(0.8)'};\n"
    fs += "    colour = vec4(base.rgb * (0.1 + 0.9 * max(dot(normalize(n), normalize(l)), 0.0)), 1.0);\n}\n"
    return vs, fs


def prepared_copy(tmp: Path, rel: str) -> Path:
    """Copy the corpus project's folder; give it shaders and models where they are missing."""
    src = CORPUS / rel
    dst = tmp / "corpus" / Path(rel).parent
    shutil.copytree(src.parent, dst)
    project = nauscat.load(str(dst / src.name), lenient=True)
    for w in project.warnings:
        if "model file not found" in w.message and ".obj" in w.message:
            write_obj(Path(w.message.split("(looked for ")[1].rstrip(")")))
    for lib in project.libraries.values():
        for shader in lib.shaders.values():
            users = [mat for mat in lib.materials.values() if mat.shader == shader.name]
            values = [v for mat in users for v in mat.values]
            vs, fs = shader_pair(values)
            for stage, paths in shader.stages.items():
                for path in paths:
                    if not os.path.exists(path):
                        Path(path).parent.mkdir(parents=True, exist_ok=True)
                        Path(path).write_text(vs if stage == "vs" else fs)
    return dst / src.name


def lit_side_check(rt, project) -> None:
    """The model covers the middle of the frame, and it is brighter with its light than with the
    light turned round whenever the light shines from the camera's side (and darker otherwise)."""
    p = next(p for p in project.pipeline.passes if p.camera and p.lights)
    cam, light = rt.cameras[p.camera].values, rt.lights[p.lights[0]].values
    first = rt.render().read()[..., :3].astype(float)
    background = rt.viewport_values(cam.get("viewport"))["CLEAR_COLOR"]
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
def test_corpus_project_renders_lit_from_its_light(tmp_path, runtime_factory, rel):
    path = prepared_copy(tmp_path, rel)
    project = nauscat.load(str(path), lenient=True)
    rt = runtime_factory(project, size=(64, 64))
    lit_side_check(rt, project)


def test_shadow_testbench_renders_its_shadow_pipeline(tmp_path, runtime_factory):
    path = prepared_copy(tmp_path, "shadows/testebench-shadows.xml")
    project = nauscat.load(str(path), lenient=True)
    rt = runtime_factory(project, size=(80, 60))
    rt.render(2)
    depth = rt.read("shadowMap")[..., 0]
    assert depth.min() < 1.0  # the depthmap2 pass drew the model from its light camera
    assert "shadow#getShadowMap-LightCam" in rt.cameras
    assert rt.read().shape == (60, 80, 4)
