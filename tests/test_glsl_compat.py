"""--glsl-compat: shaders only NVIDIA's permissive compiler accepts are refused by default, located, and
with the option build after the smallest rewrite, each a located warning; the pixels are what the
shader means (real renders on llvmpipe, whose GLSL stops at 4.50)."""
from __future__ import annotations

import numpy as np
import pytest

import nauscat
from nauscat.errors import ShaderError
from nauscat.render.resources import glslcompat
from nauscat.render.resources.shaders import expand

PROJECT = """
<?xml version="1.0" ?>
<project name="compat" width=8 height=8>
  <assets>
    <attributes><attribute type="RENDERER" name="tint" data="VEC4" x="0.25" y="0.5" z="0.75" w="0.5" /></attributes>
    <materialLibs><materialLib filename="m.mlib"/></materialLibs>
  </assets>
  <pipelines><pipeline name="p"><pass class="quad" name="q"><material name="m" fromLibrary="M" /></pass></pipeline></pipelines>
</project>
"""
MLIB = """
<?xml version="1.0" ?>
<materialLib name="M">
  <shaders><shader name="s" vs="q.vert" ps="q.frag" /></shaders>
  <materials><material name="m"><shader name="s"><values>
    <valueof uniform="tint" type="RENDERER" component="tint" />
  </values></shader></material></materials>
</materialLib>
"""
VS = """#version 330
in vec4 position;
void main() { gl_Position = vec4(position.xy, 0.0, 1.0); }
"""
VS_VEC3 = """#version 330
in vec4 position;
uniform vec3 tint;
out vec3 fromVertex;
void main() { fromVertex = tint * 2.0; gl_Position = vec4(position.xy, 0.0, 1.0); }
"""
FS_VEC4 = """#version 330
uniform vec4 tint;
in vec3 fromVertex;
out vec4 colour;
void main() { colour = vec4(fromVertex.x, tint.y, fromVertex.z * 0.5, tint.w); }
"""
FS_PACK = """#version 330
uniform vec4 tint;
const float weights[2] = {0.25, 0.75};
out vec4 colour;
void main() { colour = vec4(weights[0], weights[1], tint.z, 1.0); }
"""
FS_460 = """#version 460
uniform vec4 tint;
out vec4 colour;
void main() { colour = vec4(tint.xyz, 1.0); }
"""


def _project(write_files, vs: str, fs: str):
    root = write_files({"p.xml": PROJECT, "m.mlib": MLIB, "q.vert": vs, "q.frag": fs})
    return root, nauscat.load(str(root / "p.xml"))


def _pixel(runtime_factory, project, compat: bool):
    rt = runtime_factory(project, glsl_compat=compat)
    rt.render()
    warnings = [d for d in rt.diagnostics if "--glsl-compat" in d.message]
    return rt.read()[4, 4, :4].astype(int), warnings


def test_c_style_initialiser_refused_by_default_built_with_420pack(write_files, runtime_factory):
    root, project = _project(write_files, VS, FS_PACK)
    with pytest.raises(ShaderError) as refused:
        _pixel(runtime_factory, project, compat=False)
    assert any("420pack" in d.message and d.location.line_col[0] == 3 for d in refused.value.diagnostics)
    colour, warnings = _pixel(runtime_factory, project, compat=True)
    assert colour[:3].tolist() == [round(0.25 * 255), round(0.75 * 255), round(0.75 * 255)]
    assert len(warnings) == 1
    assert str(warnings[0].location).endswith("q.frag:3:24")  # at the `= {`
    assert "GL_ARB_shading_language_420pack" in warnings[0].message


def test_a_uniform_vec3_in_one_stage_and_vec4_in_another(write_files, runtime_factory):
    root, project = _project(write_files, VS_VEC3, FS_VEC4)
    with pytest.raises(ShaderError) as refused:
        _pixel(runtime_factory, project, compat=False)
    assert "declared as type" in refused.value.diagnostics[0].message
    colour, warnings = _pixel(runtime_factory, project, compat=True)
    # the vertex stage reads tint.xyz of the VEC4 (0.25, 0.5, 0.75, 0.5): fromVertex = (0.5, 1.0, 1.5)
    assert colour.tolist() == [round(0.5 * 255), round(0.5 * 255), round(0.75 * 255), round(0.5 * 255)]
    assert len(warnings) == 1 and str(warnings[0].location).endswith("q.vert:3:9")
    assert "fragment shader" in warnings[0].message and "q.frag:2:9" in warnings[0].message


def test_version_460_lowered_only_when_no_460_feature_is_used(write_files, runtime_factory):
    root, project = _project(write_files, VS, FS_460)
    with pytest.raises(ShaderError) as refused:
        _pixel(runtime_factory, project, compat=False)
    assert "4.60 is not supported" in refused.value.diagnostics[0].message
    colour, warnings = _pixel(runtime_factory, project, compat=True)
    assert colour[:3].tolist() == [round(0.25 * 255), round(0.5 * 255), round(0.75 * 255)]
    assert len(warnings) == 1 and str(warnings[0].location).endswith("q.frag:1:10")
    assert "lowered to 450" in warnings[0].message
    # gl_DrawID is GLSL 4.60's: the shader keeps its version and is refused as before
    root, project = _project(write_files, VS, FS_460.replace("tint.xyz", "tint.xyz * float(gl_DrawID + 1)"))
    with pytest.raises(ShaderError):
        _pixel(runtime_factory, project, compat=True)


def test_rewrites_keep_every_line_where_it_was(tmp_path):
    (tmp_path / "x.frag").write_text("#version 330\nuniform vec3 a;\nconst float w[1] = {1.0};\n"
                                     "void main() { vec3 b = a; }\n")
    (tmp_path / "y.frag").write_text("#version 330\nuniform vec4 a;\n")
    src, other = expand([str(tmp_path / "x.frag")]), expand([str(tmp_path / "y.frag")])
    notes = glslcompat.apply({"vs": src, "ps": other}, highest=450)
    assert [str(n.location).rsplit("/", 1)[-1] for n in notes] == ["x.frag:3:18", "x.frag:2:9"]
    assert "vec3 b = a.xyz;" in src.text and "uniform vec4 a;" in src.text
    lines = src.text.split("\n")
    assert lines[1] == glslcompat.PACK
    assert src.origin_of(lines.index("void main() { vec3 b = a.xyz; }") + 1)[1] == 4


def test_driver_glsl_version():
    assert glslcompat.driver_glsl({"GL_MAJOR_VERSION": 4, "GL_MINOR_VERSION": 5}) == 450
    assert glslcompat.driver_glsl({}) == 330
