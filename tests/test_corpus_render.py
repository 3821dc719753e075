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


def write_bench(path: Path) -> None:
    """For the shadow testbench: a 60 x 60 floor and a 6-unit block on it, so a shadow has room."""
    def box(x0, x1, y0, y1, z0, z1):
        v = [(x, y, z) for x in (x0, x1) for y in (y0, y1) for z in (z0, z1)]
        faces = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
        return v, faces
    lines, base = [], 0
    for v, faces in (box(-30, 30, -1, 0, -30, 30), box(-3, 3, 0, 6, -3, 3)):
        lines += [f"v {x} {y} {z}" for x, y, z in v]
        lines += [f"f {a + 1 + base} {b + 1 + base} {c + 1 + base} {d + 1 + base}" for a, b, c, d in faces]
        base += len(v)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("\n".join(lines) + "\n")


def shader_pair(values) -> tuple[str, str]:
    """A vertex and fragment shader declaring every uniform the material binds and drawing a
    Lambert-lit diffuse colour with whichever matrices and light direction it has — shadowed, when
    the material binds a light-space matrix and a shadow map."""
    decl, by = [], {}
    for v in values:
        glsl = "sampler2D" if v.type == "TEXTURE_BINDING" else GLSL.get(v.dtype, "vec4")
        if v.type == "TEXTURE_BINDING" and "shadow" in v.uniform.lower():
            glsl = "sampler2DShadow"
            by["shadow_map"] = v.uniform
        if v.dtype == "VEC4" and v.type == "LIGHT":
            glsl = "vec4"
        decl.append(f"uniform {glsl} {v.uniform};")
        by[(v.type, v.component)] = v.uniform
    pvm = by.get(("RENDERER", "PROJECTION_VIEW_MODEL"))
    normal_m = by.get(("RENDERER", "NORMAL"))
    view = by.get(("RENDERER", "VIEW"))
    light = by.get(("LIGHT", "DIRECTION")) or by.get(("LIGHT", "NORMALIZED_DIRECTION"))
    diffuse = by.get(("COLOR", "DIFFUSE"))
    light_space = by.get(("CAMERA", "TS05_PVM_MATRIX"))
    model = by.get(("RENDERER", "MODEL"))
    shadowed = bool(light_space and model and by.get("shadow_map"))
    head = "#version 330\n" + "\n".join(dict.fromkeys(decl)) + "\n"
    vs = head + "in vec4 position;\nin vec3 normal;\nout vec3 n;\nout vec3 l;\nout vec4 sc;\nvoid main() {\n"
    vs += f"    sc = {f'{light_space} * ({model} * position)' if shadowed else 'vec4(0.0)'};\n"
    vs += f"    n = {f'{normal_m} * normal' if normal_m else 'normal'};\n"
    vs += f"    l = {f'-({view} * vec4({light}.xyz, 0.0)).xyz' if light and view else 'vec3(0.0, 0.0, 1.0)'};\n"
    vs += f"    gl_Position = {f'{pvm} * position' if pvm else 'position'};\n}}\n"
    fs = head + "in vec3 n;\nin vec3 l;\nin vec4 sc;\nout vec4 colour;\nvoid main() {\n"
    fs += f"    vec4 base = {diffuse if diffuse else 'vec4(0.8)'};\n"
    fs += "    float lit = 1.0;\n"
    if shadowed:
        fs += f"    lit = texture({by['shadow_map']}, vec3(sc.xy / sc.w, sc.z / sc.w - 0.002));\n"
    fs += ("    colour = vec4(base.rgb * (0.1 + 0.9 * lit * max(dot(normalize(n), normalize(l)), 0.0)), 1.0);\n"
           "}\n")
    return vs, fs


def prepared_copy(tmp: Path, rel: str) -> Path:
    """Copy the corpus project's folder; give it shaders and models where they are missing."""
    src = CORPUS / rel
    dst = tmp / "corpus" / Path(rel).parent
    shutil.copytree(src.parent, dst)
    project = nauscat.load(str(dst / src.name), lenient=True)
    for w in project.warnings:
        if "model file not found" in w.message and ".obj" in w.message:
            missing = Path(w.message.split("(looked for ")[1].rstrip(")"))
            (write_bench if "bench" in missing.name else write_obj)(missing)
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


def project_point(rt, camera: str, point, size) -> tuple[int, int]:
    """The (row, column) where a world point lands in a target of `size` seen by `camera`."""
    mats = rt.camera_matrices(camera, {"ABSOLUTE_RATIO": size[0] / size[1]})
    clip = mats.projection_view @ np.array([*point, 1.0])
    x, y = clip[:2] / clip[3]
    return int((1 - y) / 2 * size[1]), int((x + 1) / 2 * size[0])


def test_shadow_testbench_casts_the_shadow_away_from_the_light(tmp_path, runtime_factory):
    path = prepared_copy(tmp_path, "shadows/testebench-shadows.xml")
    project = nauscat.load(str(path), lenient=True)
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
