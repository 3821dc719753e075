"""No silent acceptance: every attribute of the registry that a project can set is either honoured by
nauscat or reported, located, when a project sets it; and the runtime honours what it claims to
(the blend constants, sample shading, depth clamping, draw order by distance, CONTENT textures, RUN_ALL
pipelines), each shown by a real render."""
from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

import nauscat
from nauscat.errors import LoadError
from nauscat.project.registry import DATA_TYPES, VALUEOF_TYPES_SUPPORTED, new_registry
from conftest import QUAD_VS

PKG = Path(nauscat.__file__).resolve().parent

# where each settable object type is set in a file ({TAG} is the attribute's child tag) ...
TEMPLATES = {
    "PASS": ("pass", None), "CAMERA": ("camera", None), "LIGHT": ("light", None), "VIEWPORT": ("viewport", None),
    "SCENE": ("scene", None), "SCENE_OBJECT": ("geometry", None),
    "RENDER_TARGET": ("mlib", '<renderTargets><renderTarget name="rt"><SIZE width="4" height="4"/>{TAG}'
                              '<colors><color name="c" internalFormat="RGBA"/></colors></renderTarget></renderTargets>'),
    "TEXTURE": ("mlib", '<textures><texture name="t"><WIDTH value="4"/><HEIGHT value="4"/>{TAG}</texture></textures>'),
    "ARRAY_OF_TEXTURES": ("mlib", '<arraysOfTextures><arrayOfTextures name="a"><WIDTH value="4"/><HEIGHT value="4"/>{TAG}'
                                  '</arrayOfTextures></arraysOfTextures>'),
    "STATE": ("mlib", '<states><state name="s">{TAG}</state></states>'),
    "COLOR": ("mlib", '<materials><material name="m"><color>{TAG}</color></material></materials>'),
    "TEXTURE_SAMPLER": ("mlib", '<textures><texture name="t"><WIDTH value="4"/><HEIGHT value="4"/></texture></textures>'
                                '<materials><material name="m"><textures><texture name="t" UNIT="0">{TAG}</texture>'
                                '</textures></material></materials>'),
    "IMAGE_TEXTURE": ("mlib", '<textures><texture name="t"><WIDTH value="4"/><HEIGHT value="4"/></texture></textures>'
                              '<materials><material name="m"><imageTextures><imageTexture UNIT="0" texture="t">{TAG}'
                              '</imageTexture></imageTextures></material></materials>'),
    "BUFFER": ("mlib", '<buffers><buffer name="b"><SIZE value="16"/>{TAG}<structure><field value="FLOAT"/></structure>'
                       '</buffer></buffers>'),
    "BUFFER_BINDING": ("mlib", '<buffers><buffer name="b"><SIZE value="16"/></buffer></buffers><materials>'
                               '<material name="m"><buffers><buffer name="b"><BINDING_POINT value="1"/>{TAG}</buffer>'
                               '</buffers></material></materials>'),
    # pass-nested tables: the tag goes inside this wrapper in the pass, the library defines t and b
    **{t: ("pass", f'<{when}><{kind} name="{kind[0]}" fromLibrary="L">{{TAG}}</{kind}></{when}>')
       for t, when, kind in (("PASS_PRE_PROCESS_TEXTURE", "preProcess", "texture"),
                             ("PASS_POST_PROCESS_TEXTURE", "postProcess", "texture"),
                             ("PASS_PRE_PROCESS_BUFFER", "preProcess", "buffer"),
                             ("PASS_POST_PROCESS_BUFFER", "postProcess", "buffer"))},
}
PASS_NESTED_LIB = ('<textures><texture name="t"><WIDTH value="4"/><HEIGHT value="4"/></texture></textures>'
                   '<buffers><buffer name="b"><SIZE value="16"/></buffer></buffers>')
# ... and the modules that act on the attributes of each type: an honoured attribute is named there
CONSUMERS = {
    "PASS": ["render/execution/runtime.py", "render/execution/passctx.py", "render/execution/draw.py", "passes",
             "project/loader/pipelines.py"],
    "CAMERA": ["geometry/transforms.py", "project/loader/assets.py", "render/gl/window.py"],
    "VIEWPORT": ["render/execution/views.py", "render/execution/passctx.py", "project/loader/assets.py"],
    "SCENE": ["geometry/transforms.py"], "SCENE_OBJECT": ["geometry/transforms.py"],
    "RENDER_TARGET": ["render/execution/passctx.py", "render/resources/store.py", "project/loader/libraries.py", "project/library.py"],
    "TEXTURE": ["render/resources/store.py", "render/resources/textures.py", "project/loader/libraries.py"],
    "ARRAY_OF_TEXTURES": ["project/loader/libraries.py", "project/loader/materials.py"],
    "STATE": ["render/gl/glstate.py", "render/execution/draw.py"],
    "TEXTURE_SAMPLER": ["render/resources/store.py"],
    "IMAGE_TEXTURE": ["render/resources/buffers.py", "render/resources/getters.py", "project/loader/materials.py"],
    "BUFFER": ["render/resources/buffers.py", "project/loader/libraries.py"],
    "BUFFER_BINDING": ["project/library.py", "render/resources/buffers.py", "render/resources/getters.py",
                       "project/loader/materials.py"],
    **{t: ["render/resources/buffers.py"] for t in ("PASS_PRE_PROCESS_TEXTURE", "PASS_POST_PROCESS_TEXTURE",
                                          "PASS_PRE_PROCESS_BUFFER", "PASS_POST_PROCESS_BUFFER")},
}
# object types whose every attribute is a value for shaders, read through <valueof> (no other effect)
SHADER_VALUES = {"LIGHT": "a light's values feed the shaders", "COLOR": "a material's colours feed the shaders"}
# the tags that carry these tables are refused until nauscat runs them
NOT_LOADED: set[str] = set()
# not child tags in a file (an array binding's FIRST_UNIT is its firstUnit= attribute; BUFFER_MATERIAL is
# BUFFER's table, read through a material's binding)
NOT_SETTABLE = {"RENDERER", "TEXTURE_BINDING", "SPHERE", "GRID", "TEXTURE_MATERIAL", "ARRAY_OF_TEXTURES_BINDING",
                "BUFFER_MATERIAL", "ARRAY_OF_IMAGE_TEXTURES"}


def value_tag(name: str, adef) -> str:
    """The attribute as a child tag with a valid value that is not its default where one exists."""
    dtype = adef.dtype
    if dtype == "STRING":
        return f'<{name} name="VP"/>'
    if dtype == "ENUM":
        options = [o for o in adef.options if o != adef.default] or list(adef.options)
        return f'<{name} value="{options[0]}"/>'
    if dtype == "BOOL":
        return f'<{name} value="{"false" if adef.default else "true"}"/>'
    if DATA_TYPES[dtype] == 1:
        value = adef.default if adef.default is not None else 1
        if adef.min is not None:
            value = max(value, adef.min)
        if adef.max is not None:
            value = min(value, adef.max)
        return f'<{name} value="{value}"/>'
    if dtype == "UIVEC2":
        return f'<{name} width="4" height="4"/>'
    axes = ("x", "y", "z", "w")[:DATA_TYPES[dtype]]
    one = "true" if dtype.startswith("B") else "0.5"
    if name == "LOOK_AT_POINT":
        return f'<{name} x="0" y="0" z="-5"/>'
    return f"<{name} " + " ".join(f'{a}="{one}"' for a in axes) + "/>"


def project_setting(type_name: str, tag: str) -> tuple[str, str]:
    where, mlib = TEMPLATES[type_name]
    if where != "mlib" and mlib:  # a table nested in a pass tag
        tag, mlib = mlib.replace("{TAG}", tag), PASS_NESTED_LIB
    body = {w: (tag if w == where else "") for w in ("pass", "camera", "light", "viewport", "scene", "geometry")}
    lib = (mlib or "").replace("{TAG}", tag)
    geometry = f'<geometry name="box" type="BOX">{body["geometry"]}</geometry>'
    project = f"""<?xml version="1.0"?>
<project name="T">
 <assets>
  <scenes><scene name="S">{body["scene"]}{geometry}</scene></scenes>
  <viewports><viewport name="VP">{body["viewport"]}</viewport></viewports>
  <cameras><camera name="Cam"><viewport name="VP"/>{body["camera"]}</camera></cameras>
  <lights><light name="Sun"><DIRECTION x="0" y="-1" z="0"/>{body["light"]}</light></lights>
  <materialLibs><materialLib filename="lib.mlib"/></materialLibs>
 </assets>
 <pipelines><pipeline name="main"><pass class="default" name="p1">
  <scenes><scene name="S"/></scenes><camera name="Cam"/><lights><light name="Sun"/></lights>{body["pass"]}
 </pass></pipeline></pipelines>
</project>
"""
    return project, f'<?xml version="1.0"?>\n<materialLib name="L">{lib}</materialLib>\n'


def settable():
    registry = new_registry()
    for type_name, attrset in registry.items():
        if type_name in NOT_SETTABLE | NOT_LOADED:
            continue
        for name, adef in attrset.defs.items():
            if not adef.readonly:
                yield type_name, name, adef


def consumer_text(type_name: str) -> str:
    parts = []
    for rel in CONSUMERS[type_name]:
        path = PKG / rel
        files = sorted(path.rglob("*.py")) if path.is_dir() else [path]
        parts += [f.read_text() for f in files]
    return "\n".join(parts)


def test_every_object_type_is_covered():
    covered = set(TEMPLATES) | NOT_SETTABLE | NOT_LOADED
    assert set(new_registry()) <= covered, set(new_registry()) - covered
    assert set(TEMPLATES) == set(CONSUMERS) | set(SHADER_VALUES)


@pytest.mark.parametrize("type_name,name,adef", list(settable()), ids=lambda x: x if isinstance(x, str) else "")
def test_each_attribute_is_honoured_or_warned(tmp_path, type_name, name, adef):
    tag = value_tag(name, adef)
    project, lib = project_setting(type_name, tag)
    (tmp_path / "p.xml").write_text(project)
    (tmp_path / "lib.mlib").write_text(lib)
    try:
        loaded = nauscat.load(str(tmp_path / "p.xml"), lenient=True)
    except LoadError as exc:  # refused: it must be this tag's doing, and located at it
        errors = [d for d in exc.diagnostics if d.severity == "error"]
        assert errors and all(d.location is not None and d.location.line_col[0] > 0 for d in errors), exc
        return
    mentions = [d for d in loaded.diagnostics if name in d.message or f"<{name}>" in d.message]
    if adef.ignored:
        assert mentions, f"{type_name}.{name} is parsed but not honoured, yet loading it says nothing"
        (d,) = mentions
        assert d.severity == "warning" and adef.ignored in d.message
        line = d.location.line_col[0]
        text = (tmp_path / ("lib.mlib" if TEMPLATES[type_name][0] == "mlib" else "p.xml")).read_text()
        assert f"<{name}" in text.splitlines()[line - 1]  # located at the tag that sets it
    elif type_name in SHADER_VALUES:
        assert type_name in VALUEOF_TYPES_SUPPORTED  # every attribute reaches shaders through <valueof>
    else:
        assert f'"{name}"' in consumer_text(type_name), f"{type_name}.{name}: no module of {CONSUMERS[type_name]} " \
                                                       "acts on it"


def test_the_valueof_types_the_loader_accepts_are_the_ones_the_runtime_feeds():
    from nauscat.render.resources.uniforms import GETTERS

    assert set(VALUEOF_TYPES_SUPPORTED) == set(GETTERS)


def test_both_spellings_of_not_equal_are_accepted_everywhere(tmp_path):
    for type_name, tag in (("PASS", '<DEPTH_FUNC value="NOTEQUAL"/>'), ("STATE", '<DEPTH_FUNC value="NOTEQUAL"/>'),
                           ("TEXTURE_SAMPLER", '<COMPARE_FUNC value="NOT_EQUAL"/>')):
        project, lib = project_setting(type_name, tag)
        (tmp_path / "p.xml").write_text(project)
        (tmp_path / "lib.mlib").write_text(lib)
        loaded = nauscat.load(str(tmp_path / "p.xml"))
        if type_name == "PASS":
            assert loaded.pipeline.passes[0].values["DEPTH_FUNC"] == "NOT_EQUAL"
        elif type_name == "STATE":
            assert loaded.libraries["L"].states["s"].values["DEPTH_FUNC"] == "NOT_EQUAL"
        else:
            assert loaded.libraries["L"].materials["m"].textures[0].sampler["COMPARE_FUNC"] == "NOTEQUAL"


# ------------------------------------------------------------------------------- honoured, shown
QUAD_FS = """
#version 330
uniform vec4 colour;
out vec4 outColour;
void main() { outColour = colour; }
"""


def blend_project(write_files, state: str, size: int = 8):
    """Two quads into one RGBA32F target: the first writes (0.2, 0.4, 0.6, 0.5), the second draws
    (1, 1, 1, 1) with `state`."""
    return write_files({
        "p.xml": f"""<?xml version="1.0"?>
<project name="B" width="{size}" height="{size}">
 <assets><materialLibs><materialLib filename="lib.mlib"/></materialLibs></assets>
 <pipelines><pipeline name="main">
  <pass class="quad" name="first"><renderTarget name="rt" fromLibrary="L"/><material name="base" fromLibrary="L"/></pass>
  <pass class="quad" name="second"><COLOR_CLEAR value="false"/><renderTarget name="rt" fromLibrary="L"/>
   <material name="over" fromLibrary="L"/></pass>
 </pipeline></pipelines>
</project>""",
        "lib.mlib": f"""<?xml version="1.0"?>
<materialLib name="L">
 <renderTargets><renderTarget name="rt"><SIZE width="{size}" height="{size}"/>
  <colors><color name="out" internalFormat="RGBA32F"/></colors></renderTarget></renderTargets>
 <states><state name="st">{state}</state></states>
 <shaders><shader name="flat" vs="quad.vert" ps="flat.frag"/></shaders>
 <materials>
  <material name="base"><color><DIFFUSE r="0.2" g="0.4" b="0.6" a="0.5"/></color>
   <shader name="flat"><values><valueof uniform="colour" type="COLOR" context="CURRENT" component="DIFFUSE"/></values></shader>
  </material>
  <material name="over"><color><DIFFUSE r="1" g="1" b="1" a="1"/></color><state name="st"/>
   <shader name="flat"><values><valueof uniform="colour" type="COLOR" context="CURRENT" component="DIFFUSE"/></values></shader>
  </material>
 </materials>
</materialLib>""",
        "quad.vert": QUAD_VS, "flat.frag": QUAD_FS})


@pytest.mark.parametrize("src,dst,expected", [
    # result = src_factor * (1,1,1,1) + dst_factor * (0.2, 0.4, 0.6, 0.5), with BLEND_COLOR (0.25, 0.5, 0.75, 0.1)
    ("CONSTANT_COLOR", "ZERO", (0.25, 0.5, 0.75, 0.1)),
    ("ONE_MINUS_CONSTANT_COLOR", "ZERO", (0.75, 0.5, 0.25, 0.9)),
    ("CONSTANT_ALPHA", "ONE", (0.3, 0.5, 0.7, 0.6)),
    ("ZERO", "ONE_MINUS_CONSTANT_ALPHA", (0.18, 0.36, 0.54, 0.45)),
])
def test_constant_blend_factors_use_the_blend_colour(write_files, runtime_factory, src, dst, expected):
    state = (f'<BLEND value="true"/><BLEND_SRC value="{src}"/><BLEND_DST value="{dst}"/>'
             '<BLEND_COLOR r="0.25" g="0.5" b="0.75" a="0.1"/>')
    rt = runtime_factory(nauscat.load(str(blend_project(write_files, state) / "p.xml")), keep=("L::out",))
    out = rt.render().read("out")
    np.testing.assert_allclose(out[4, 4], expected, atol=1e-6)


def test_sample_shading_and_depth_clamping_render_and_leave_the_context_clean(write_files, runtime_factory, gl_ctx):
    state = '<SAMPLE_SHADING value="true"/><MIN_SAMPLE_SHADING value="0.5"/>'
    base = blend_project(write_files, state)
    text = (base / "p.xml").read_text().replace('<COLOR_CLEAR value="false"/>',
                                                '<COLOR_CLEAR value="false"/><DEPTH_CLAMPING value="true"/>')
    (base / "p.xml").write_text(text)
    rt = runtime_factory(nauscat.load(str(base / "p.xml")), keep=("L::out",))
    np.testing.assert_allclose(rt.render().read("out")[4, 4], (1, 1, 1, 1))  # no blending: overwritten
    assert not any("SAMPLE_SHADING" in d.message or "DEPTH_CLAMPING" in d.message for d in rt.diagnostics)
    assert gl_ctx.error == "GL_NO_ERROR"


def order_project(write_files, order_type: str | None):
    """Three squares facing the camera at depths −3, −1 and −5 (scene order q0, q1, q2), red, green
    and blue, drawn without depth test: the last draw shows in the middle pixel."""
    state = '<DEPTH_TEST value="false"/><CULL_FACE value="false"/>' + (
        f'<ORDER_TYPE value="{order_type}"/>' if order_type else "")
    geometry = "".join(
        f'<geometry name="q{i}" type="SQUARE" material="q{i}"><TRANSLATE x="0" y="0" z="{z}"/>'
        f'<ROTATE x="1" y="0" z="0" w="90"/></geometry>' for i, z in ((0, -3), (1, -1), (2, -5)))
    maps = "".join(f'<map fromMaterial="q{i}" toMaterial="m{i}" toLibrary="L"/>' for i in range(3))
    materials = "".join(
        f'<material name="m{i}"><color><DIFFUSE r="{r}" g="{g}" b="{b}" a="1"/></color><state name="st"/>'
        '<shader name="flat"><values>'
        '<valueof uniform="PVM" type="RENDERER" context="CURRENT" component="PROJECTION_VIEW_MODEL"/>'
        '<valueof uniform="colour" type="COLOR" context="CURRENT" component="DIFFUSE"/></values></shader></material>'
        for i, (r, g, b) in enumerate(((1, 0, 0), (0, 1, 0), (0, 0, 1))))
    return write_files({
        "p.xml": f"""<?xml version="1.0"?>
<project name="O" width="8" height="8">
 <assets>
  <scenes><scene name="S">{geometry}</scene></scenes>
  <cameras><camera name="Cam"><POSITION x="0" y="0" z="0"/><VIEW x="0" y="0" z="-1"/><FOV value="60"/>
   <NEAR value="0.1"/><FAR value="100"/></camera></cameras>
  <materialLibs><materialLib filename="lib.mlib"/></materialLibs>
 </assets>
 <pipelines><pipeline name="main"><pass class="default" name="p"><scenes><scene name="S"/></scenes>
  <camera name="Cam"/><materialMaps>{maps}</materialMaps></pass></pipeline></pipelines>
</project>""",
        "lib.mlib": f"""<?xml version="1.0"?>
<materialLib name="L">
 <states><state name="st">{state}</state></states>
 <shaders><shader name="flat" vs="world.vert" ps="flat.frag"/></shaders>
 <materials>{materials}</materials>
</materialLib>""",
        "world.vert": "#version 330\nuniform mat4 PVM;\nin vec4 position;\nvoid main() { gl_Position = PVM * position; }\n",
        "flat.frag": QUAD_FS})


@pytest.mark.parametrize("order_type,last", [(None, 2), ("FRONT_TO_BACK", 2), ("BACK_TO_FRONT", 1)])
def test_order_type_sorts_draws_by_distance_within_an_order(write_files, runtime_factory, order_type, last):
    """Scene order is q0 (z −3), q1 (−1), q2 (−5). Front to back draws q1, q0, q2: the farthest
    (blue) last; back to front draws q2, q0, q1: the nearest (green) last; without ORDER_TYPE the
    scene order stands: blue last."""
    rt = runtime_factory(nauscat.load(str(order_project(write_files, order_type) / "p.xml")))
    pixel = rt.render().read()[4, 4, :3].astype(int)
    assert tuple(pixel) == ((255, 0, 0), (0, 255, 0), (0, 0, 255))[last]


def test_random_content_textures_are_filled_reproducibly(write_files, runtime_factory):
    def lib(content: str) -> str:
        return f"""<?xml version="1.0"?>
<materialLib name="L">
 <renderTargets><renderTarget name="rt"><SIZE width="64" height="64"/>
  <colors><color name="out" internalFormat="RGBA32F"/></colors></renderTarget></renderTargets>
 <textures><texture name="noise"><WIDTH value="64"/><HEIGHT value="64"/><INTERNAL_FORMAT value="RGBA32F"/>
  <CONTENT value="{content}"/></texture></textures>
</materialLib>"""
    results = {}
    for content in ("RANDOM_UNIFORM", "RANDOM_NORMAL"):
        base = write_files({
            "p.xml": """<?xml version="1.0"?>
<project name="R" width="64" height="64">
 <assets><materialLibs><materialLib filename="lib.mlib"/></materialLibs></assets>
 <pipelines><pipeline name="main"><pass class="quad" name="show"><renderTarget name="rt" fromLibrary="L"/>
  <texture name="noise" fromLibrary="L"/></pass></pipeline></pipelines>
</project>""", "lib.mlib": lib(content)})
        project = nauscat.load(str(base / "p.xml"))
        assert not project.warnings
        rt = runtime_factory(project, keep=("L::out",))
        results[content] = rt.render().read("out").astype(np.float64)
    u, n = results["RANDOM_UNIFORM"], results["RANDOM_NORMAL"]
    # 64x64x4 = 16384 samples: the mean of U[0,1) is 0.5 ± 0.0023 (1σ), its variance 1/12; N(0,1): 0 ± 0.008
    assert u.min() >= 0.0 and u.max() < 1.0 and abs(u.mean() - 0.5) < 0.012 and abs(u.var() - 1 / 12) < 0.005
    assert abs(n.mean()) < 0.04 and abs(n.std() - 1.0) < 0.03 and n.min() < -3.0 and n.max() > 3.0
    # the quad passes the texture through unchanged, and the same seed gives the same texture
    from nauscat.render.resources.textures import random_content

    expected = np.frombuffer(random_content("RANDOM_UNIFORM", (64, 64, 4), "f4", 0), np.float32).reshape(64, 64, 4)
    np.testing.assert_array_equal(u[::-1], expected)  # read() is top row first, texture data bottom first


def test_run_all_runs_each_pipeline_for_its_frame_count(write_files, runtime_factory):
    """RUN_ALL: 'red' for 2 frames, then 'green' for 3, then nothing more (Nau3D exits)."""
    def pipeline(name, frames, r, g):
        return (f'<pipeline name="{name}" frameCount="{frames}"><pass class="quad" name="{name}q">'
                f'<material name="{name}" fromLibrary="L"/></pass></pipeline>')
    base = write_files({
        "p.xml": f"""<?xml version="1.0"?>
<project name="A" width="4" height="4">
 <assets><materialLibs><materialLib filename="lib.mlib"/></materialLibs></assets>
 <pipelines mode="RUN_ALL">{pipeline("red", 2, 1, 0)}{pipeline("green", 3, 0, 1)}</pipelines>
</project>""",
        "lib.mlib": """<?xml version="1.0"?>
<materialLib name="L">
 <shaders><shader name="flat" vs="quad.vert" ps="flat.frag"/></shaders>
 <materials>
  <material name="red"><color><DIFFUSE r="1" g="0" b="0" a="1"/></color><shader name="flat"><values>
   <valueof uniform="colour" type="COLOR" context="CURRENT" component="DIFFUSE"/></values></shader></material>
  <material name="green"><color><DIFFUSE r="0" g="1" b="0" a="1"/></color><shader name="flat"><values>
   <valueof uniform="colour" type="COLOR" context="CURRENT" component="DIFFUSE"/></values></shader></material>
 </materials>
</materialLib>""", "quad.vert": QUAD_VS, "flat.frag": QUAD_FS})
    project = nauscat.load(str(base / "p.xml"))
    assert not project.warnings
    rt = runtime_factory(project)
    seen = []
    for _ in range(6):
        rt.render()
        seen.append((rt.plan.pipeline.name, tuple(rt.read()[0, 0, :3])))
    assert seen[:2] == [("red", (255, 0, 0))] * 2
    assert seen[2:5] == [("green", (0, 255, 0))] * 3
    assert rt.finished and seen[5] == ("green", (0, 255, 0))  # the last image stays
    # naming a pipeline runs that one only, for as long as asked
    only = runtime_factory(project, pipeline="red").render(4)
    assert not only.finished and tuple(only.read()[0, 0, :3]) == (255, 0, 0)


def test_frame_count_without_run_all_is_reported(write_files):
    base = write_files({"p.xml": """<?xml version="1.0"?>
<project name="F"><pipelines><pipeline name="main" frameCount="10"><pass class="quad" name="q">
 <texture name="__nau_material_lib::x"/></pass></pipeline></pipelines></project>"""})
    with pytest.raises(LoadError) as info:
        nauscat.load(str(base / "p.xml"))
    warnings = [d for d in info.value.diagnostics if d.severity == "warning"]
    assert any("frameCount has an effect only with" in d.message and d.location.line_col[0] == 2 for d in warnings)
