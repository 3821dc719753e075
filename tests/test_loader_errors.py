"""The loader: one test per class of error (message + exact file:line:col), lenient mode, user attributes,
constants, camera/light semantics, path resolution and library name resolution (nau3d-format.md §3-§5)."""
from __future__ import annotations

import math
from pathlib import Path

import pytest

import nauscat
from nauscat.errors import LoadError
from nauscat.project.model import DEFAULT_LIB
from tests.conftest import write_tree

# ------------------------------------------------------------------------------------------ helpers

VS = "#version 330\nin vec4 position;\nvoid main() { gl_Position = position; }\n"
FS = "#version 330\nout vec4 colour;\nvoid main() { colour = vec4(1.0); }\n"
OBJ = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//1\n"
LIBS = '  <materialLibs>\n   <materialLib filename="lib.mlib"/>\n  </materialLibs>'


def project_xml(*, assets: str = "", camera: str = "", light: str = "", scene: str | None = None,
                pass_body: str = "", more_passes: str = "", libs: str = "", pipelines: str | None = None,
                root: str = 'name="T"', pipelines_attrs: str = "") -> str:
    """A small valid project; every argument is text spliced in at a fixed place."""
    if scene is None:
        scene = '<geometry name="box" type="BOX"/>'
    if pipelines is None:
        pipelines = (
            f' <pipelines{pipelines_attrs}>\n'
            '  <pipeline name="main">\n'
            '   <pass class="default" name="p1">\n'
            '    <scenes><scene name="S"/></scenes>\n'
            '    <camera name="Cam"/>\n'
            '    <lights><light name="Sun"/></lights>\n'
            f'{pass_body}\n'
            '   </pass>\n'
            f'{more_passes}\n'
            '  </pipeline>\n'
            ' </pipelines>')
    return (
        '<?xml version="1.0"?>\n'
        f'<project {root}>\n'
        ' <assets>\n'
        f'{assets}\n'
        '  <scenes>\n'
        '   <scene name="S">\n'
        f'    {scene}\n'
        '   </scene>\n'
        '  </scenes>\n'
        '  <viewports>\n'
        '   <viewport name="VP"><CLEAR_COLOR r="0" g="0" b="0"/></viewport>\n'
        '  </viewports>\n'
        '  <cameras>\n'
        '   <camera name="Cam">\n'
        '    <viewport name="VP"/>\n'
        f'{camera}\n'
        '   </camera>\n'
        '  </cameras>\n'
        '  <lights>\n'
        '   <light name="Sun">\n'
        '    <DIRECTION x="0" y="-1" z="0"/>\n'
        f'{light}\n'
        '   </light>\n'
        '  </lights>\n'
        f'{libs}\n'
        ' </assets>\n'
        f'{pipelines}\n'
        '</project>\n')


def mlib_xml(body: str, name: str = "L") -> str:
    return f'<?xml version="1.0"?>\n<materialLib name="{name}">\n{body}\n</materialLib>\n'


write = write_tree


def make(tmp_path: Path, text: str, files: dict[str, str] | None = None, name: str = "p.xml") -> Path:
    write(tmp_path, dict(files or {}, **{name: text}))
    return tmp_path / name


def load_ok(tmp_path: Path, text: str, files=None, **kw):
    return nauscat.load(str(make(tmp_path, text, files)), **kw)


def load_fail(tmp_path: Path, text: str, files=None, **kw) -> LoadError:
    path = make(tmp_path, text, files)
    with pytest.raises(LoadError) as info:
        nauscat.load(str(path), **kw)
    return info.value


def pos(text: str, needle: str, delta: int = 0, start: str | None = None) -> tuple[int, int]:
    """1-based (line, column) of `needle` (first occurrence, after `start` if given), shifted by `delta`."""
    i = text.index(needle, text.index(start) if start else 0) + delta
    return text.count("\n", 0, i) + 1, i - (text.rfind("\n", 0, i) + 1) + 1


def tag(text: str, name: str, start: str | None = None) -> tuple[int, int]:
    """Location of an element: its tag name, just after '<'."""
    return pos(text, "<" + name, 1, start)


def the_error(exc: LoadError, *fragments: str):
    """The one error diagnostic whose message contains every fragment."""
    found = [d for d in exc.errors if all(f in d.message for f in fragments)]
    assert len(found) == 1, f"expected one error with {fragments!r}, got:\n{exc.format()}"
    return found[0]


def assert_at(d, path: Path, line_col: tuple[int, int]) -> None:
    assert d.location is not None, d
    assert d.location.path == str(path)
    assert d.location.line_col == line_col
    line, col = line_col
    assert f":{line}:{col}: error: " in str(d)


def lib_files(body: str, **extra: str) -> dict[str, str]:
    return {"lib.mlib": mlib_xml(body), **extra}


QUAD_SHADER = '<shader name="quadShader" fromLibrary="__nau_material_lib">'


def valueof_lib(valueof: str) -> str:
    return mlib_xml('<materials>\n <material name="m">\n  ' + QUAD_SHADER + '\n   <values>\n    ' + valueof
                    + '\n   </values>\n  </shader>\n </material>\n</materials>')


def test_the_base_project_is_valid(tmp_path):
    project = load_ok(tmp_path, project_xml())
    assert project.warnings == []
    assert list(project.cameras) == ["Cam"] and list(project.lights) == ["Sun"]
    assert [p.name for p in project.pipeline.passes] == ["p1"]


# --------------------------------------------------------------------------- one test per error

def test_unknown_child_tag_in_camera_lists_valid_tags(tmp_path):
    text = project_xml(camera='    <FOVY value="60"/>')
    exc = load_fail(tmp_path, text)
    d = the_error(exc, "unknown tag <FOVY> in <camera>")
    assert "did you mean 'FOV'" in d.message
    valid = d.message.split("valid: ", 1)[1].split(", ")
    assert {"FOV", "NEAR", "FAR", "POSITION", "LOOK_AT_POINT", "projection"} <= set(valid)
    assert "VIEW_MATRIX" not in valid  # read-only attributes are not offered
    assert_at(d, tmp_path / "p.xml", tag(text, "FOVY"))
    assert len(exc.errors) == 1


def test_unknown_xml_attribute_on_camera(tmp_path):
    text = project_xml().replace('<camera name="Cam">', '<camera name="Cam" colour="red">')
    exc = load_fail(tmp_path, text)
    d = the_error(exc, "unknown attribute 'colour' on <camera>")
    assert "valid: name" in d.message
    assert_at(d, tmp_path / "p.xml", pos(text, 'colour="red"'))


def test_read_only_tag_in_camera(tmp_path):
    text = project_xml(camera='    <VIEW_MATRIX x="1" y="0" z="0" w="0"/>')
    d = the_error(load_fail(tmp_path, text), "<VIEW_MATRIX> is read-only")
    assert "camera" in d.message and "valueof" in d.message
    assert_at(d, tmp_path / "p.xml", tag(text, "VIEW_MATRIX"))


@pytest.mark.parametrize("where,tag_name,bad,valid", [
    ("camera", "TYPE", "PERSP", ["PERSPECTIVE", "ORTHO"]),
    ("pass", "DEPTH_FUNC", "LESSER", ["LESS", "NEVER", "ALWAYS", "LEQUAL", "EQUAL", "GEQUAL", "GREATER",
                                      "NOT_EQUAL"]),
    ("state", "CULL_TYPE", "SIDEWAYS", ["FRONT", "BACK", "FRONT_AND_BACK"]),
])
def test_bad_enum_value_lists_valid_values(tmp_path, where, tag_name, bad, valid):
    child = f'    <{tag_name} value="{bad}"/>'
    files = None
    if where == "camera":
        text = project_xml(camera=child)
        src, src_text = tmp_path / "p.xml", text
    elif where == "pass":
        text = project_xml(pass_body=child)
        src, src_text = tmp_path / "p.xml", text
    else:
        text = project_xml(libs=LIBS)
        src_text = mlib_xml(f'<states>\n <state name="st">\n{child}\n </state>\n</states>')
        files = {"lib.mlib": src_text}
        src = tmp_path / "lib.mlib"
    d = the_error(load_fail(tmp_path, text, files), f"<{tag_name}> value '{bad}' is not allowed")
    assert d.message.endswith("valid: " + ", ".join(valid))
    assert_at(d, src, pos(src_text, f'value="{bad}"'))


def test_bad_number(tmp_path):
    text = project_xml(camera='    <FOV value="wide"/>')
    d = the_error(load_fail(tmp_path, text), "attribute 'value' of <FOV>")
    assert "'wide' is not a number nor a defined constant" in d.message
    assert_at(d, tmp_path / "p.xml", pos(text, 'value="wide"'))


def test_undefined_constant_lists_defined_ones(tmp_path):
    text = project_xml(libs=LIBS, assets='  <constants><constant name="OTHER" value="3"/></constants>')
    lib = mlib_xml('<renderTargets>\n <renderTarget name="rt">\n  <SIZE width=SM height=64/>\n'
                   '  <colors><color name="c" internalFormat="RGBA"/></colors>\n </renderTarget>\n</renderTargets>')
    d = the_error(load_fail(tmp_path, text, {"lib.mlib": lib}), "attribute 'width' of <SIZE>")
    assert "'SM' is not an integer nor a defined constant; defined constants: OTHER" in d.message
    assert_at(d, tmp_path / "lib.mlib", pos(lib, "width=SM"))


def test_value_out_of_range_fov(tmp_path):
    text = project_xml(camera='    <FOV value="200"/>')
    d = the_error(load_fail(tmp_path, text), "<FOV> value 200 is out of range")
    assert "[0.1, 179.0]" in d.message
    assert_at(d, tmp_path / "p.xml", tag(text, "FOV"))


def test_value_out_of_range_light_colour(tmp_path):
    text = project_xml(light='    <COLOR r="2" g="0.5" b="0.5"/>')
    d = the_error(load_fail(tmp_path, text), "<COLOR> value 2 is out of range")
    assert "[0.0, 1.0]" in d.message
    assert_at(d, tmp_path / "p.xml", tag(text, "COLOR"))


def test_vec4_missing_z(tmp_path):
    text = project_xml(camera='    <POSITION x="1" y="2"/>')
    d = the_error(load_fail(tmp_path, text), "<POSITION> needs the attribute 'z' (or 'b')")
    assert_at(d, tmp_path / "p.xml", tag(text, "POSITION"))


def test_missing_required_attribute_name_on_scene(tmp_path):
    text = project_xml().replace('<scene name="S">', "<scene>", 1)
    exc = load_fail(tmp_path, text)
    d = the_error(exc, "<scene> needs the attribute 'name'")
    assert_at(d, tmp_path / "p.xml", tag(text, "scene>"))


def test_missing_model_file_gives_absolute_path(tmp_path):
    text = project_xml(scene='<file name="models/none.obj"/>')
    d = the_error(load_fail(tmp_path, text), "model file not found: 'models/none.obj'")
    assert f"(looked for {tmp_path / 'models' / 'none.obj'})" in d.message
    assert_at(d, tmp_path / "p.xml", pos(text, 'name="models/none.obj"'))


def test_missing_material_library(tmp_path):
    text = project_xml(libs='  <materialLibs><materialLib filename="libs/nothere.mlib"/></materialLibs>')
    d = the_error(load_fail(tmp_path, text), "material library not found: 'libs/nothere.mlib'")
    assert str(tmp_path / "libs" / "nothere.mlib") in d.message
    assert_at(d, tmp_path / "p.xml", pos(text, 'filename="libs/nothere.mlib"'))


def test_missing_shader_file(tmp_path):
    lib = mlib_xml('<shaders>\n <shader name="s" vs="s.vert"\n         ps="glsl/missing.frag"/>\n</shaders>')
    exc = load_fail(tmp_path, project_xml(libs=LIBS), {"lib.mlib": lib, "s.vert": VS})
    d = the_error(exc, "shader file not found: 'glsl/missing.frag'")
    assert str(tmp_path / "glsl" / "missing.frag") in d.message
    assert_at(d, tmp_path / "lib.mlib", pos(lib, 'ps="glsl'))
    assert len(exc.errors) == 1  # the vertex shader exists


def test_missing_texture_image(tmp_path):
    lib = mlib_xml('<textures>\n <texture name="t" filename="img/none.png"/>\n</textures>')
    d = the_error(load_fail(tmp_path, project_xml(libs=LIBS), {"lib.mlib": lib}), "texture image not found")
    assert "'img/none.png'" in d.message and str(tmp_path / "img" / "none.png") in d.message
    assert_at(d, tmp_path / "lib.mlib", pos(lib, 'filename="img'))


@pytest.mark.parametrize("kind", ["camera", "scene", "viewport"])
def test_undefined_pass_reference_is_located_at_the_pass(tmp_path, kind):
    text = project_xml()
    if kind == "camera":
        text = text.replace('<camera name="Cam"/>', '<camera name="Nope"/>')
        fragments = ("uses camera 'Nope', which is not defined", "defined cameras: Cam")
    elif kind == "scene":
        text = text.replace('<scene name="S"/>', '<scene name="Nope"/>')
        fragments = ("draws scene 'Nope', which is not defined", "defined scenes: S")
    else:
        text = project_xml(pass_body='    <viewport name="Nope"/>')
        fragments = ("uses viewport 'Nope', which is not defined", "defined viewports: VP")
    d = the_error(load_fail(tmp_path, text), *fragments)
    assert "pass 'main#p1'" in d.message
    assert_at(d, tmp_path / "p.xml", tag(text, "pass "))


def test_undefined_pass_light(tmp_path):
    text = project_xml().replace('<light name="Sun"/>', '<light name="Moon"/>')
    d = the_error(load_fail(tmp_path, text), "light 'Moon' is not defined")
    assert "defined lights: Sun" in d.message
    assert_at(d, tmp_path / "p.xml", pos(text, 'name="Moon"'))


def test_undefined_camera_viewport(tmp_path):
    text = project_xml().replace('<viewport name="VP"/>', '<viewport name="Elsewhere"/>')
    d = the_error(load_fail(tmp_path, text), "camera 'Cam' names viewport 'Elsewhere', which is not defined")
    assert "defined viewports: VP" in d.message
    assert_at(d, tmp_path / "p.xml", tag(text, 'camera name="Cam"'))


def test_render_target_without_size(tmp_path):
    lib = mlib_xml('<renderTargets>\n <renderTarget name="rt">\n'
                   '  <colors><color name="c" internalFormat="RGBA"/></colors>\n </renderTarget>\n</renderTargets>')
    exc = load_fail(tmp_path, project_xml(libs=LIBS), {"lib.mlib": lib})
    d = the_error(exc, "render target 'rt' needs a <SIZE width= height=/>")
    assert_at(d, tmp_path / "lib.mlib", tag(lib, "renderTarget "))
    assert len(exc.errors) == 1


def test_bad_colour_internal_format(tmp_path):
    lib = mlib_xml('<renderTargets>\n <renderTarget name="rt">\n  <SIZE width="64" height="64"/>\n'
                   '  <colors><color name="c" internalFormat="RGB8"/></colors>\n'
                   '  <depth name="d" internalFormat="DEPTH_COMPONENT24"/>\n </renderTarget>\n</renderTargets>')
    d = the_error(load_fail(tmp_path, project_xml(libs=LIBS), {"lib.mlib": lib}),
                  "colour internalFormat 'RGB8' is not allowed")
    assert "did you mean 'RGBA8'" in d.message
    valid = d.message.split("valid: ", 1)[1].split(", ")
    assert {"RGBA", "RGBA8", "RGBA16F", "RGBA32F", "R32F"} <= set(valid)
    assert not any(v.startswith("DEPTH") for v in valid)
    assert_at(d, tmp_path / "lib.mlib", pos(lib, 'internalFormat="RGB8"'))


def test_bad_depth_internal_format(tmp_path):
    lib = mlib_xml('<renderTargets>\n <renderTarget name="rt">\n  <SIZE width="64" height="64"/>\n'
                   '  <colors><color name="c" internalFormat="RGBA"/></colors>\n'
                   '  <depth name="d" internalFormat="DEPTH8"/>\n </renderTarget>\n</renderTargets>')
    d = the_error(load_fail(tmp_path, project_xml(libs=LIBS), {"lib.mlib": lib}),
                  "depth internalFormat 'DEPTH8' is not allowed")
    assert d.message.endswith("valid: DEPTH_COMPONENT16, DEPTH_COMPONENT24, DEPTH_COMPONENT32F, DEPTH32F_STENCIL8")
    assert_at(d, tmp_path / "lib.mlib", pos(lib, 'internalFormat="DEPTH8"'))


def test_pass_class_rt_names_optix(tmp_path):
    text = project_xml(more_passes='   <pass class="rt" name="trace">\n   </pass>')
    exc = load_fail(tmp_path, text)
    d = the_error(exc, "pass 'trace' of class 'rt' cannot run")
    assert "OptiX" in d.message and "nauscat runs classes: default, quad" in d.message
    assert_at(d, tmp_path / "p.xml", pos(text, 'class="rt"'))
    assert len(exc.errors) == 1  # the default pass still makes the pipeline usable


def test_unknown_pass_class_lists_valid_classes(tmp_path):
    text = project_xml(more_passes='   <pass class="bogus" name="b">\n   </pass>')
    d = the_error(load_fail(tmp_path, text), "pass class 'bogus' is unknown")
    assert "valid: default, quad" in d.message
    assert "recognised but unsupported: " in d.message and "depthmap" in d.message and "compute" in d.message
    assert_at(d, tmp_path / "p.xml", pos(text, 'class="bogus"'))


def test_pipeline_with_only_unsupported_passes(tmp_path):
    pipelines = (' <pipelines>\n  <pipeline name="only">\n   <pass class="mesh" name="c">\n   </pass>\n'
                 '  </pipeline>\n </pipelines>')
    text = project_xml(pipelines=pipelines)
    exc = load_fail(tmp_path, text)
    d = the_error(exc, "of class 'mesh' cannot run")
    assert "GL_NV_mesh_shader" in d.message
    assert_at(d, tmp_path / "p.xml", pos(text, 'class="mesh"'))
    d2 = the_error(exc, "pipeline 'only' has no usable <pass>")
    assert_at(d2, tmp_path / "p.xml", tag(text, "pipeline "))


def test_legacy_color_clear_pass_child(tmp_path):
    text = project_xml(pass_body="    <color clear=false/>")
    d = the_error(load_fail(tmp_path, text), "<color clear=..> is the old pass syntax")
    assert "<COLOR_CLEAR value=false/>" in d.message
    assert_at(d, tmp_path / "p.xml", tag(text, "color clear"))


def test_lower_case_slices_on_sphere(tmp_path):
    text = project_xml(scene='<geometry name="ball" type="SPHERE" slices="10" STACKS="8"/>')
    exc = load_fail(tmp_path, text)
    d = the_error(exc, "attribute 'slices' on <geometry> must be upper case: 'SLICES'")
    assert_at(d, tmp_path / "p.xml", pos(text, 'slices="10"'))
    assert len(exc.errors) == 1


def test_valueof_with_unknown_type(tmp_path):
    lib = valueof_lib('<valueof uniform="u" type="WIDGET" context="CURRENT" component="X"/>')
    d = the_error(load_fail(tmp_path, project_xml(libs=LIBS), {"lib.mlib": lib}),
                  "valueof type 'WIDGET' is not an object type")
    valid = d.message.split("valid: ", 1)[1].split(", ")
    assert {"RENDERER", "CAMERA", "LIGHT", "COLOR", "TEXTURE_BINDING"} <= set(valid)
    assert_at(d, tmp_path / "lib.mlib", pos(lib, 'type="WIDGET"'))


def test_valueof_with_unknown_component_lists_components(tmp_path):
    lib = valueof_lib('<valueof uniform="u" type="CAMERA" context="Cam" component="FOVY"/>')
    d = the_error(load_fail(tmp_path, project_xml(libs=LIBS), {"lib.mlib": lib}),
                  "valueof component 'FOVY' is not an attribute of CAMERA")
    assert "did you mean 'FOV'" in d.message
    valid = d.message.split("valid: ", 1)[1].split(", ")
    assert {"FOV", "VIEW_MATRIX", "PROJECTION_MATRIX", "POSITION"} <= set(valid)  # read-only ones too
    assert_at(d, tmp_path / "lib.mlib", pos(lib, 'component="FOVY"'))


def test_valueof_light_current_needs_id(tmp_path):
    lib = valueof_lib('<valueof uniform="lightColour" type="LIGHT" context="CURRENT" component="COLOR"/>')
    d = the_error(load_fail(tmp_path, project_xml(libs=LIBS), {"lib.mlib": lib}),
                  "valueof 'lightColour' of type LIGHT with context CURRENT needs an id=")
    assert_at(d, tmp_path / "lib.mlib", tag(lib, "valueof"))


def test_valueof_light_context_naming_no_light(tmp_path):
    lib = valueof_lib('<valueof uniform="u" type="LIGHT" context="Moon" component="COLOR"/>')
    d = the_error(load_fail(tmp_path, project_xml(libs=LIBS), {"lib.mlib": lib}),
                  "valueof context 'Moon' is not a light")
    assert "defined lights: Sun" in d.message
    assert_at(d, tmp_path / "lib.mlib", pos(lib, 'context="Moon"'))


def test_material_map_to_undefined_material(tmp_path):
    text = project_xml(libs=LIBS, pass_body='    <materialMaps>\n     <map fromMaterial="*" toLibrary="L" '
                                            'toMaterial="nomat"/>\n    </materialMaps>')
    lib = mlib_xml('<materials>\n <material name="real"/>\n</materials>')
    d = the_error(load_fail(tmp_path, text, {"lib.mlib": lib}), "material 'L::nomat' is not defined")
    assert "defined in 'L': real" in d.message
    assert_at(d, tmp_path / "p.xml", tag(text, "map "))


def test_quad_pass_texture_naming_undefined_texture(tmp_path):
    text = project_xml(libs=LIBS, more_passes='   <pass class="quad" name="q">\n'
                                              '    <texture name="notex" fromLibrary="L"/>\n   </pass>')
    lib = mlib_xml('<textures>\n <texture name="made"><WIDTH value="4"/><HEIGHT value="4"/></texture>\n</textures>')
    d = the_error(load_fail(tmp_path, text, {"lib.mlib": lib}),
                  "texture 'L::notex' is neither a texture nor a render-target attachment")
    assert "defined in 'L': made" in d.message
    assert_at(d, tmp_path / "p.xml", tag(text, 'texture name="notex"'))


@pytest.mark.parametrize("rel,phrase", [
    ("models/bezier.patch", "is a format nauscat does not read ('.patch'): Nau3D's Bezier patch format"),
    ("models/bench.cbo", "is a format nauscat does not read ('.cbo')"),
    ("models/bench.xyz", "is an unknown format ('.xyz')"),
])
def test_unsupported_model_format_names_the_format(tmp_path, rel, phrase):
    text = project_xml(scene=f'<file name="{rel}"/>')
    exc = load_fail(tmp_path, text, {rel: "binary"})
    d = the_error(exc, f"model '{rel}' {phrase}")
    assert "nauscat reads: .obj" in d.message
    assert_at(d, tmp_path / "p.xml", pos(text, f'name="{rel}"'))


def test_default_pipeline_not_defined(tmp_path):
    text = project_xml(pipelines_attrs=' default="other"')
    d = the_error(load_fail(tmp_path, text), "default pipeline 'other' is not defined")
    assert d.message.endswith("pipelines: main")
    assert_at(d, tmp_path / "p.xml", pos(text, 'default="other"'))


@pytest.mark.parametrize("attrs", [' default="main"', ' mode="RUN_ALL"', ' default="b" mode="RUN_DEFAULT"'])
def test_pipelines_default_and_mode_attributes_are_accepted(tmp_path, attrs):
    more = '  </pipeline>\n  <pipeline name="b">\n   <pass class="quad" name="q">\n   </pass>'
    text = project_xml(pipelines_attrs=attrs, more_passes=more)
    assert [p.name for p in load_ok(tmp_path, text, lenient=True).pipelines] == ["main", "b"]
    project = load_ok(tmp_path, text)
    assert project.diagnostics == ()
    assert project.active_pipeline == ("b" if 'default="b"' in attrs else "main")


def test_root_is_not_project(tmp_path):
    text = '<?xml version="1.0"?>\n\n<scene name="x"/>\n'
    d = the_error(load_fail(tmp_path, text), "the root element must be <project>, found <scene>")
    assert_at(d, tmp_path / "p.xml", (3, 2))


def test_root_is_a_material_library(tmp_path):
    text = '<?xml version="1.0"?>\n<materialLib name="x"/>\n'
    d = the_error(load_fail(tmp_path, text), "this is a material library (.mlib), not a project")
    assert_at(d, tmp_path / "p.xml", (2, 2))


def test_xml_syntax_error_in_a_library_is_located_there(tmp_path):
    lib = '<materialLib name="L">\n <shaders>\n  <shader name="s" vs="a.vert\n</materialLib>\n'
    d = the_error(load_fail(tmp_path, project_xml(libs=LIBS), {"lib.mlib": lib}), "never closed")
    assert_at(d, tmp_path / "lib.mlib", pos(lib, '"a.vert'))


# ------------------------------------------------------------------------ every error, not only the first

def test_every_error_is_reported_in_document_order(tmp_path):
    text = project_xml(camera='    <TYPE value="FISHEYE"/>\n    <FOV value="0"/>', libs=LIBS,
                       pass_body='    <DEPTH_FUNKY value="LESS"/>', light='    <COLOR r="0.5" g="7" b="0.5"/>')
    lib = mlib_xml('<shaders>\n <shader name="s" vs="gone.vert" ps="gone.frag"/>\n</shaders>')
    exc = load_fail(tmp_path, text, {"lib.mlib": lib})
    p, m = tmp_path / "p.xml", tmp_path / "lib.mlib"
    light = the_error(exc, "<COLOR> value 7 is out of range")
    enum = the_error(exc, "<TYPE> value 'FISHEYE' is not allowed")
    fov = the_error(exc, "<FOV> value 0 is out of range")
    vs = the_error(exc, "shader file not found: 'gone.vert'")
    fs = the_error(exc, "shader file not found: 'gone.frag'")
    unknown = the_error(exc, "unknown tag <DEPTH_FUNKY> in <pass>")
    assert_at(light, p, tag(text, "COLOR"))
    assert_at(enum, p, pos(text, 'value="FISHEYE"'))
    assert_at(fov, p, tag(text, "FOV"))
    assert_at(vs, m, pos(lib, 'vs="gone.vert"'))
    assert_at(fs, m, pos(lib, 'ps="gone.frag"'))
    assert_at(unknown, p, tag(text, "DEPTH_FUNKY"))
    assert "DEPTH_FUNC" in unknown.message  # suggestion / valid list
    assert len(exc.errors) == 6
    # within a section, and from section to section, errors come in document order; the sections
    # themselves follow Nau3D's load order (lights before cameras, libraries last of the assets)
    order = [exc.diagnostics.index(d) for d in (enum, fov, vs, fs, unknown)]
    assert order == sorted(order)
    assert exc.diagnostics.index(light) < exc.diagnostics.index(enum)
    # and str(exc) carries them all, one per line
    assert len(str(exc).splitlines()) == len(exc.diagnostics)


# ----------------------------------------------------------------------------------- lenient mode

def test_lenient_demotes_unknown_tags_and_missing_files(tmp_path):
    libs = LIBS.replace("</materialLibs>", ' <materialLib filename="gone.mlib"/>\n  </materialLibs>')
    text = project_xml(camera='    <FOVY value="60"/>', scene='<file name="models/none.obj"/>', libs=libs,
                       pass_body='    <EXTRA value="1"/>').replace('<camera name="Cam">', '<camera name="Cam" x="1">')
    lib = mlib_xml('<shaders>\n <shader name="s" vs="gone.vert"/>\n</shaders>\n<textures>\n'
                   ' <texture name="t" filename="none.png"/>\n</textures>')
    files = {"lib.mlib": lib}
    strict_exc = load_fail(tmp_path, text, files)
    assert len(strict_exc.errors) == 8  # the seven, and the scene left with nothing to draw
    project = load_ok(tmp_path, text, files, lenient=True)
    msgs = [d.message for d in project.warnings]
    assert any(s.startswith("unknown tag <FOVY> in <camera>") for s in msgs)
    assert any(s.startswith("unknown tag <EXTRA> in <pass>") for s in msgs)
    assert any(s.startswith("unknown attribute 'x' on <camera>") for s in msgs)
    assert any(s.startswith("model file not found: 'models/none.obj'") for s in msgs)
    assert any(s.startswith("shader file not found: 'gone.vert'") for s in msgs)
    assert any(s.startswith("texture image not found: 'none.png'") for s in msgs)
    assert any(s.startswith("material library not found: 'gone.mlib'") for s in msgs)
    assert any(s.startswith("scene 'S' has nothing to draw") for s in msgs)
    assert len(msgs) == 8 and all(d.severity == "warning" for d in project.diagnostics)
    # the same places as the errors
    by_msg = {d.message: d.location.line_col for d in project.warnings}
    for e in strict_exc.errors:
        assert by_msg[e.message] == e.location.line_col
    # what could be read was read
    assert "L" in project.libraries and project.shader("L::s") is not None
    assert project.scenes["S"].files == ()


def test_lenient_still_refuses_unsupported_pass_classes(tmp_path):
    text = project_xml(more_passes='   <pass class="mesh" name="shadow">\n   </pass>',
                       camera='    <FOVY value="60"/>')
    exc = load_fail(tmp_path, text, lenient=True)
    d = the_error(exc, "pass 'shadow' of class 'mesh' cannot run")
    assert_at(d, tmp_path / "p.xml", pos(text, 'class="mesh"'))
    assert [w.severity for w in exc.diagnostics if "FOVY" in w.message] == ["warning"]


def test_lenient_still_refuses_bad_values(tmp_path):
    text = project_xml(camera='    <FOV value="500"/>')
    d = the_error(load_fail(tmp_path, text, lenient=True), "<FOV> value 500 is out of range")
    assert_at(d, tmp_path / "p.xml", tag(text, "FOV"))


# -------------------------------------------------------------------------------- user attributes

def test_user_attributes_usable_in_valueof_and_as_child_tags(tmp_path):
    assets = ('  <attributes>\n'
              '   <attribute type="RENDERER" name="fInner" data="FLOAT" value="10"/>\n'
              '   <attribute type="CAMERA" name="DIST" data="FLOAT" value="1.5"/>\n'
              '   <attribute type="LIGHT" name="TINT" data="VEC3" x="1" y="2" z="3"/>\n'
              '  </attributes>')
    cams = '    <DIST value="5"/>\n   </camera>\n   <camera name="Other">\n    <viewport name="VP"/>'
    lib = valueof_lib('<valueof uniform="inner" type="RENDERER" context="CURRENT" component="fInner"/>\n'
                      '    <valueof uniform="dist" type="CAMERA" context="Cam" component="DIST"/>')
    project = load_ok(tmp_path, project_xml(assets=assets, camera=cams, libs=LIBS), {"lib.mlib": lib})
    assert project.diagnostics == ()
    values = {v.uniform: v for v in project.material("L::m").values}
    assert values["inner"].dtype == "FLOAT" and values["inner"].type == "RENDERER"
    assert values["inner"].component == "fInner" and values["inner"].context == "CURRENT"
    assert values["dist"].dtype == "FLOAT" and values["dist"].context == "Cam"
    assert project.user_values["RENDERER"]["fInner"] == 10.0
    assert project.cameras["Cam"]["DIST"] == 5.0
    assert project.cameras["Other"]["DIST"] == 1.5  # the default applies to every camera
    assert project.lights["Sun"]["TINT"] == (1.0, 2.0, 3.0)
    assert project.registry["CAMERA"]["DIST"].user


def test_user_attribute_bad_data_type_lists_valid_types(tmp_path):
    text = project_xml(assets='  <attributes>\n   <attribute type="RENDERER" name="x" data="FLAOT"/>\n  </attributes>')
    d = the_error(load_fail(tmp_path, text), "attribute data type 'FLAOT' is not supported")
    assert "did you mean 'FLOAT'" in d.message
    valid = d.message.split("valid: ", 1)[1].split(", ")
    assert {"INT", "UINT", "BOOL", "FLOAT", "VEC2", "VEC3", "VEC4", "IVEC4", "DVEC4"} <= set(valid)
    assert "MAT4" not in valid
    assert_at(d, tmp_path / "p.xml", pos(text, 'data="FLAOT"'))


def test_user_attribute_bad_object_type(tmp_path):
    text = project_xml(assets='  <attributes>\n   <attribute type="WIDGET" name="x" data="FLOAT"/>\n  </attributes>')
    d = the_error(load_fail(tmp_path, text), "attribute type 'WIDGET' is not an object type")
    assert "CAMERA" in d.message.split("valid: ", 1)[1]
    assert_at(d, tmp_path / "p.xml", pos(text, 'type="WIDGET"'))


def test_user_attribute_cannot_shadow_a_builtin(tmp_path):
    text = project_xml(assets='  <attributes>\n   <attribute type="CAMERA" name="FOV" data="INT"/>\n  </attributes>')
    d = the_error(load_fail(tmp_path, text), "attribute 'FOV' already exists in CAMERA")
    assert_at(d, tmp_path / "p.xml", pos(text, 'name="FOV"'))


def test_legacy_user_attribute_form_works_with_a_warning(tmp_path):
    assets = '  <attributes>\n   <attribute name="GridSize" context="PASS" type="INT" value="4"/>\n  </attributes>'
    text = project_xml(assets=assets, pass_body='    <GridSize value="9"/>')
    project = load_ok(tmp_path, text)
    (w,) = project.warnings
    assert "legacy <attribute context= type=> form" in w.message
    assert w.location.line_col == tag(text, "attribute ")
    assert project.registry["PASS"]["GridSize"].dtype == "INT"
    assert project.pipeline.passes[0]["GridSize"] == 9


# -------------------------------------------------------------------------------------- constants

@pytest.mark.parametrize("section", [
    '  <constants><constant name="SM" value=512/></constants>',
    '  <aliases><alias name="SM" value="512"/></aliases>',
])
def test_constants_are_usable_in_material_libraries(tmp_path, section):
    lib = mlib_xml('<renderTargets>\n <renderTarget name="shadow">\n  <SIZE width=SM height=SM/>\n'
                   '  <depth name="depth" internalFormat="DEPTH_COMPONENT32F"/>\n </renderTarget>\n</renderTargets>')
    project = load_ok(tmp_path, project_xml(assets=section, libs=LIBS, camera='    <FAR value="SM"/>'),
                      {"lib.mlib": lib})
    assert project.constants == {"SM": 512.0}
    rt = project.render_target("L::shadow")
    assert rt.size == (512, 512)
    assert rt.depth.name == "L::depth" and rt.depth.internal_format == "DEPTH_COMPONENT32F"
    assert project.cameras["Cam"]["FAR"] == 512.0


# --------------------------------------------------------------------------- camera/light semantics

def test_position_then_look_at_sets_normalised_view(tmp_path):
    cam = '    <POSITION x="1" y="2" z="3" w="7"/>\n    <LOOK_AT_POINT x="4" y="6" z="3"/>'
    c = load_ok(tmp_path, project_xml(camera=cam)).cameras["Cam"]
    assert c["POSITION"] == (1.0, 2.0, 3.0, 1.0)  # w forced to 1
    assert c["VIEW"] == pytest.approx((0.6, 0.8, 0.0, 0.0))
    assert c["LOOK_AT_POINT"] == (4.0, 6.0, 3.0, 1.0)


def test_look_at_before_position_uses_the_position_known_then(tmp_path):
    cam = '    <LOOK_AT_POINT x="0" y="3" z="4"/>\n    <POSITION x="1" y="2" z="3"/>'
    c = load_ok(tmp_path, project_xml(camera=cam)).cameras["Cam"]
    assert c["VIEW"] == pytest.approx((0.0, 0.6, 0.8, 0.0))  # from the default origin, in document order
    assert c["POSITION"] == (1.0, 2.0, 3.0, 1.0)


def test_look_at_equal_to_position_is_an_error(tmp_path):
    cam = '    <POSITION x="1" y="2" z="3"/>\n    <LOOK_AT_POINT x="1" y="2" z="3"/>'
    text = project_xml(camera=cam)
    d = the_error(load_fail(tmp_path, text), "LOOK_AT_POINT equals its POSITION")
    assert_at(d, tmp_path / "p.xml", tag(text, 'camera name="Cam"'))


def test_spherical_angles_set_view(tmp_path):
    zx, el = 0.5, 0.25
    cam = f'    <ZX_ANGLE value="{zx}"/>\n    <ELEVATION_ANGLE value="{el}"/>'
    c = load_ok(tmp_path, project_xml(camera=cam)).cameras["Cam"]
    expected = (math.cos(el) * math.sin(zx), math.sin(el), math.cos(el) * math.cos(zx), 0.0)
    assert c["VIEW"] == pytest.approx(expected)
    assert c["ZX_ANGLE"] == zx and c["ELEVATION_ANGLE"] == el


def test_view_sets_angles_and_is_normalised(tmp_path):
    c = load_ok(tmp_path, project_xml(camera='    <VIEW x="0" y="0" z="-2"/>')).cameras["Cam"]
    assert c["VIEW"] == pytest.approx((0.0, 0.0, -1.0, 0.0))
    assert c["ZX_ANGLE"] == pytest.approx(math.pi)
    assert c["ELEVATION_ANGLE"] == pytest.approx(0.0)


def test_projection_element_ortho(tmp_path):
    cam = '    <projection TYPE="ORTHO" LEFT="-2" RIGHT="2" BOTTOM="-1.5" TOP="1.5" NEAR="0.5" FAR="50"/>'
    c = load_ok(tmp_path, project_xml(camera=cam)).cameras["Cam"]
    assert c["TYPE"] == "ORTHO"
    assert (c["LEFT"], c["RIGHT"], c["BOTTOM"], c["TOP"], c["NEAR"], c["FAR"]) == (-2.0, 2.0, -1.5, 1.5, 0.5, 50.0)
    assert c["FOV"] == 60.0  # untouched default


def test_projection_element_bad_type_and_unknown_attribute(tmp_path):
    text = project_xml(camera='    <projection TYPE="FISHEYE" FOV="60" SQUINT="1"/>')
    exc = load_fail(tmp_path, text)
    d = the_error(exc, "projection TYPE 'FISHEYE' is not allowed")
    assert "valid: PERSPECTIVE, ORTHO" in d.message
    assert_at(d, tmp_path / "p.xml", pos(text, 'TYPE="FISHEYE"'))
    u = the_error(exc, "unknown attribute 'SQUINT' on <projection>")
    assert_at(u, tmp_path / "p.xml", pos(text, 'SQUINT="1"'))


def test_light_direction_gets_w0_and_normalised_direction(tmp_path):
    text = project_xml(light='    <POSITION x="1" y="2" z="3" w="0"/>').replace(
        '<DIRECTION x="0" y="-1" z="0"/>', '<DIRECTION x="3" y="0" z="4" w="1"/>')
    light = load_ok(tmp_path, text).lights["Sun"]
    assert light["DIRECTION"] == (3.0, 0.0, 4.0, 0.0)
    assert light["NORMALIZED_DIRECTION"] == pytest.approx((0.6, 0.0, 0.8, 0.0))
    assert light["POSITION"] == (1.0, 2.0, 3.0, 1.0)


def test_vec4_alpha_defaults_to_zero(tmp_path):
    project = load_ok(tmp_path, project_xml(light='    <COLOR r="0.9" g="0.8" b="0.7"/>'))
    assert project.lights["Sun"]["COLOR"] == (0.9, 0.8, 0.7, 0.0)
    assert project.viewports["VP"]["CLEAR_COLOR"] == (0.0, 0.0, 0.0, 0.0)


# ----------------------------------------------------------------------------------------- paths

def test_windows_backslashes_resolve(tmp_path):
    libs = '  <materialLibs><materialLib filename="libs\\sub\\lib.mlib"/></materialLibs>'
    lib = mlib_xml('<shaders>\n <shader name="s" vs="..\\glsl\\a.vert" ps="..\\glsl\\a.frag"/>\n</shaders>')
    files = {"libs/sub/lib.mlib": lib, "libs/glsl/a.vert": VS, "libs/glsl/a.frag": FS, "models/tri.obj": OBJ}
    project = load_ok(tmp_path, project_xml(libs=libs, scene='<file name="models\\tri.obj"/>'), files)
    assert project.diagnostics == ()
    assert project.libraries["L"].path == str(tmp_path / "libs" / "sub" / "lib.mlib")
    assert project.shader("L::s").stages == {"vs": (str(tmp_path / "libs" / "glsl" / "a.vert"),),
                                             "ps": (str(tmp_path / "libs" / "glsl" / "a.frag"),)}
    assert [f.path for f in project.scenes["S"].files] == [str(tmp_path / "models" / "tri.obj")]


def test_case_insensitive_file_name_fallback(tmp_path):
    libs = '  <materialLibs><materialLib filename="libs/lib.mlib"/></materialLibs>'
    lib = mlib_xml('<shaders>\n <shader name="s" vs="Shaders/A.VERT"/>\n</shaders>')
    files = {"Libs/Lib.MLIB": lib, "Libs/shaders/a.vert": VS}
    # Nau3D reads names as written: on a case-sensitive file system it finds neither file and stops,
    # so nauscat refuses them, each located; --lenient opens them, each a located warning
    exc = load_fail(tmp_path, project_xml(libs=libs), files)
    found_as = ["material library 'libs/lib.mlib' is found only as Libs/Lib.MLIB",
                "shader file 'Shaders/A.VERT' is found only as shaders/a.vert"]
    assert [d.message.split(" (names")[0] for d in exc.errors] == found_as
    project = load_ok(tmp_path, project_xml(libs=libs), files, lenient=True)
    assert [d.message.split(" (names")[0] for d in project.diagnostics] == found_as
    assert all("Nau3D stops loading" in d.message and d.severity == "warning" for d in project.diagnostics)
    assert project.libraries["L"].path == str(tmp_path / "Libs" / "Lib.MLIB")
    assert project.shader("L::s").stages["vs"] == (str(tmp_path / "Libs" / "shaders" / "a.vert"),)


def test_paths_in_a_library_are_relative_to_the_library(tmp_path):
    libs = '  <materialLibs><materialLib filename="deep/lib.mlib"/></materialLibs>'
    lib = mlib_xml('<shaders>\n <shader name="s" vs="a.vert"/>\n</shaders>')
    exc = load_fail(tmp_path, project_xml(libs=libs), {"deep/lib.mlib": lib, "a.vert": VS})
    d = the_error(exc, "shader file not found: 'a.vert'")
    assert str(tmp_path / "deep" / "a.vert") in d.message
    assert_at(d, tmp_path / "deep" / "lib.mlib", pos(lib, 'vs="a.vert"'))


# ------------------------------------------------------------------------------- name resolution

def _two_library_project(tmp_path):
    libs = ('  <materialLibs>\n   <materialLib filename="lib.mlib"/>\n'
            '   <materialLib filename="other.mlib"/>\n  </materialLibs>')
    maps = ('    <materialMaps>\n     <map fromMaterial="a" toLibrary="L" toMaterial="plain"/>\n'
            '     <map fromMaterial="b" toMaterial="L::own"/>\n    </materialMaps>')
    lib = mlib_xml(
        '<states>\n <state name="st"><CULL_TYPE value="FRONT"/></state>\n</states>\n'
        '<materials>\n'
        ' <material name="plain"><color><DIFFUSE r="1" g="0" b="0" a="1"/></color></material>\n'
        ' <material name="own"><state name="st"/>\n'
        '  <shader name="s2" fromLibrary="O"><values>\n'
        '   <valueof uniform="fov" type="CAMERA" context="Cam" component="FOV"/>\n'
        '  </values></shader>\n </material>\n'
        ' <material name="qualified"><shader name="O::s2"/></material>\n'
        '</materials>')
    other = mlib_xml('<shaders>\n <shader name="s2" vs="a.vert"/>\n</shaders>', name="O")
    return load_ok(tmp_path, project_xml(libs=libs, pass_body=maps),
                   {"lib.mlib": lib, "other.mlib": other, "a.vert": VS})


def test_from_library_and_prequalified_names(tmp_path):
    project = _two_library_project(tmp_path)
    assert project.diagnostics == ()
    assert project.material("L::own").shader == "O::s2"
    assert project.material("L::own").state == "L::st"  # a bare name is the material's own library
    assert project.material("L::qualified").shader == "O::s2"
    maps = [(mm.from_material, mm.to_material) for mm in project.pipeline.passes[0].material_maps]
    assert maps == [("a", "L::plain"), ("b", "L::own")]
    assert set(project.libraries) == {DEFAULT_LIB, "L", "O"}


def test_materials_start_as_copies_of_nau_default(tmp_path):
    project = _two_library_project(tmp_path)
    base = project.material(f"{DEFAULT_LIB}::__nauDefault")
    assert base.shader == f"{DEFAULT_LIB}::dirLightDifAmbPix"
    plain = project.material("L::plain")
    assert plain.shader == base.shader
    assert [v.uniform for v in plain.values] == [v.uniform for v in base.values]
    assert {"PVM", "lightDirection", "diffuse"} <= {v.uniform for v in plain.values}
    assert plain.color["DIFFUSE"] == (1.0, 0.0, 0.0, 1.0)
    assert plain.color["AMBIENT"] == base.color["AMBIENT"] == (0.2, 0.2, 0.2, 1.0)
    assert base.color["DIFFUSE"] == (0.8, 0.8, 0.8, 1.0)  # the copy did not write through
    assert plain.library == "L" and plain.name == "L::plain"
    # naming its own shader replaces the inherited program and its values
    own = project.material("L::own")
    assert [(v.uniform, v.type, v.component, v.dtype) for v in own.values] == [("fov", "CAMERA", "FOV", "FLOAT")]
    assert project.material("L::qualified").values == ()


def test_undefined_shader_in_other_library(tmp_path):
    libs = '  <materialLibs>\n   <materialLib filename="lib.mlib"/>\n  </materialLibs>'
    lib = mlib_xml('<materials>\n <material name="m"><shader name="nope" fromLibrary="Ghost"/></material>\n'
                   '</materials>')
    d = the_error(load_fail(tmp_path, project_xml(libs=libs), {"lib.mlib": lib}), "shader 'Ghost::nope' is not defined")
    assert "library 'Ghost' is not loaded" in d.message
    assert_at(d, tmp_path / "lib.mlib", tag(lib, 'shader name="nope"'))
