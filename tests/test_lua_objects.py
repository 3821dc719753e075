"""getAttr/setAttr beyond RENDERER, CAMERA, LIGHT and PASS (render/scripting/objects.py): image
textures, material colours, viewports set by a Lua script and honoured by the next draw; textures,
render targets, buffers and scenes read; the types nauscat does not reach refused with the list.
Real renders (llvmpipe), 4x4 float targets as in test_lua.py."""
from __future__ import annotations

import numpy as np
import pytest

import nauscat
from nauscat.render.scripting.scripts import ScriptError
from tests.accumulate import CONST_FS, QUAD_VS

pytest.importorskip("lupa")

MLIB = """
<?xml version="1.0" ?>
<materialLib name="M">
  <renderTargets>
    <renderTarget name="acc"><SIZE width=4 height=4 /><colors><color name="sum" internalFormat="R32F" /></colors>
    </renderTarget>
  </renderTargets>
  <textures><texture name="mip"><WIDTH value="8"/><HEIGHT value="8"/><INTERNAL_FORMAT value="RGBA8"/>
    <MIPMAP value="true"/></texture></textures>
  <buffers><buffer name="b"><SIZE value="64"/></buffer></buffers>
  <shaders><shader name="const" vs="q.vert" ps="const.frag" /><shader name="level" vs="q.vert" ps="level.frag" />
  </shaders>
  <materials>
    <material name="lvl">
      <shader name="level"><values>
        <valueof uniform="k" type="IMAGE_TEXTURE" context="CURRENT" id="1" component="LEVEL" />
      </values></shader>
      <imageTextures><imageTexture UNIT="1" texture="mip"><ACCESS value="READ_ONLY"/></imageTexture></imageTextures>
    </material>
    <material name="shiny">
      <color><SHININESS value="0.5"/></color>
      <shader name="const"><values><valueof uniform="k" type="COLOR" context="CURRENT" component="SHININESS" />
      </values></shader>
    </material>
  </materials>
</materialLib>
"""
PROJECT = """<?xml version="1.0" ?>
<project name="objects" width=4 height=4>
  <assets>
    <scenes><scene name="S"><geometry name="box" type="BOX"/><SCALE x=2 y=2 z=2 /></scene></scenes>
    <viewports><viewport name="half"><CLEAR_COLOR r=0 g=0 b=0 /></viewport></viewports>
    <materialLibs><materialLib filename="m.mlib"/></materialLibs>
  </assets>
  <pipelines><pipeline name="p">
    <pass class="quad" name="q">
      <preScript file="s.lua" script="before" />
      TARGET
      <material name="MATERIAL" fromLibrary="M" />
    </pass>
  </pipeline></pipelines>
</project>"""
LEVEL_FS = "#version 330\nuniform uint k;\nout vec4 v;\nvoid main() { v = vec4(float(k)); }\n"
TO_ACC = '<renderTarget name="acc" fromLibrary="M" />'


def make(write_files, runtime_factory, lua: str, material: str = "lvl", target: str = TO_ACC, size=(4, 4)):
    root = write_files({"p.xml": PROJECT.replace("MATERIAL", material).replace("TARGET", target), "m.mlib": MLIB,
                        "q.vert": QUAD_VS, "const.frag": CONST_FS, "level.frag": LEVEL_FS, "s.lua": lua})
    project = nauscat.load(str(root / "p.xml"))
    return project, runtime_factory(project, keep=("M::sum",), allow_scripts=True, size=size)


def test_set_image_texture_level_is_what_the_next_draw_binds(write_files, runtime_factory):
    """The voxels project's mipmap walk: setAttr IMAGE_TEXTURE Lib::material LEVEL at the image unit.
    The shader reads the binding's LEVEL back (valueof IMAGE_TEXTURE CURRENT LEVEL), so the image
    shows the level the draw bound: 2 after the script, 0 in the loaded project."""
    lua = """
before = function()
  local f = {}
  getAttr("IMAGE_TEXTURE", "M::lvl", "LEVEL", 1, f)
  f[1] = f[1] + 2
  setAttr("IMAGE_TEXTURE", "M::lvl", "LEVEL", 1, f)
end
"""
    project, rt = make(write_files, runtime_factory, lua)
    rt.render(1)
    np.testing.assert_array_equal(rt.read("sum"), 2.0)
    assert project.material("M::lvl").images[0].values["LEVEL"] == 0  # the loaded project is untouched
    rt.render(1)  # the script runs again: 2 + 2, and the binding is rebuilt again
    np.testing.assert_array_equal(rt.read("sum"), 4.0)


def test_a_level_beyond_the_texture_is_refused_at_the_draw(write_files, runtime_factory):
    lua = '\nbefore = function()\n  setAttr("IMAGE_TEXTURE", "M::lvl", "LEVEL", 1, {9})\nend\n'
    _, rt = make(write_files, runtime_factory, lua)
    with pytest.raises(nauscat.NauscatError, match="LEVEL 9, but texture 'M::mip' has 4 level"):
        rt.render(1)


def test_set_color_of_a_material(write_files, runtime_factory):
    lua = """
before = function()
  local s = {}
  getAttr("COLOR", "M::shiny", "SHININESS", 0, s)
  setAttr("COLOR", "M::shiny", "SHININESS", 0, {s[1] * 3})
end
"""
    project, rt = make(write_files, runtime_factory, lua, material="shiny")
    rt.render(1)
    np.testing.assert_array_equal(rt.read("sum"), 1.5)
    assert project.material("M::shiny").color["SHININESS"] == 0.5


def test_set_viewport_size_halves_what_is_drawn(write_files, runtime_factory):
    """A quad into viewport 'half' (the output, 8x8): the script sets SIZE to (0.5, 1) and reads the
    ABSOLUTE_SIZE computed from it (4, 8); the left half is drawn, the right half keeps the clear."""
    lua = """
before = function()
  setAttr("VIEWPORT", "half", "SIZE", 0, {0.5, 1})
  setAttr("VIEWPORT", "half", "FULL", 0, {0})
  local a = {}
  getAttr("VIEWPORT", "half", "ABSOLUTE_SIZE", 0, a)
  setAttr("COLOR", "M::shiny", "SHININESS", 0, {a[1] / 8})
end
"""
    _, rt = make(write_files, runtime_factory, lua, material="shiny", target='<viewport name="half" />', size=(8, 8))
    img = rt.render(1).read()[..., 0].astype(int)
    assert (img[:, :4] == 128).all() and (img[:, 4:] == 0).all()  # k = 4 / 8, in RGBA8: 128


def test_textures_render_targets_buffers_and_scenes_are_read(write_files, runtime_factory):
    lua = """
before = function()
  local w, s, b, sc, lv = {}, {}, {}, {}, {}
  getAttr("TEXTURE", "M::mip", "WIDTH", 0, w)
  getAttr("TEXTURE", "M::mip", "LEVELS", 0, lv)
  getAttr("RENDER_TARGET", "M::acc", "SIZE", 0, s)
  getAttr("BUFFER", "M::b", "SIZE", 0, b)
  getAttr("SCENE", "S", "SCALE", 0, sc)
  setAttr("IMAGE_TEXTURE", "M::lvl", "LEVEL", 1, {w[1] + lv[1] * 10 + s[1] * 100 + b[1] * 1000 + sc[1] * 100000})
end
"""
    _, rt = make(write_files, runtime_factory, lua)
    with pytest.raises(nauscat.NauscatError, match="LEVEL 264448, but"):  # 8 + 4·10 + 4·100 + 64·1000 + 2·100000
        rt.render(1)


@pytest.mark.parametrize("call, message", [
    ('setAttr("TEXTURE", "M::mip", "WIDTH", 0, {4})', "texture 'M::mip' is made once, before the first frame; a "
                                                       "script cannot change WIDTH"),
    ('setAttr("BUFFER", "M::b", "SIZE", 0, {4})', "buffer 'M::b' is made once"),
    ('setAttr("SCENE", "S", "SCALE", 0, {1, 1, 1, 1})', "scene 'S' is placed once"),
    ('getAttr("STATE", "M::add", "BLEND", 0, t)', "type 'STATE' is not scriptable (a Nau3D type nauscat's scripts "
                                                  "do not reach); valid: RENDERER, CAMERA, LIGHT, PASS, VIEWPORT, "
                                                  "COLOR, IMAGE_TEXTURE, TEXTURE, RENDER_TARGET, BUFFER, SCENE"),
    ('getAttr("IMAGE_TEXTURE", "M::lvl", "LEVEL", 0, t)', "material 'M::lvl' binds no image texture at unit 0; "
                                                          "its image units: 1"),
    ('getAttr("IMAGE_TEXTURE", "CURRENT", "LEVEL", 1, t)', "IMAGE_TEXTURE needs the material's name"),
    ('getAttr("COLOR", "M::none", "DIFFUSE", 0, t)', "no material 'M::none' (give its qualified name, "
                                                   "Lib::material); materials of 'M': M::lvl, M::shiny"),
    ('getAttr("VIEWPORT", "wide", "SIZE", 0, t)', "no viewport 'wide'; viewports: half"),
    ('setAttr("VIEWPORT", "half", "ABSOLUTE_SIZE", 0, {1, 1})', "VIEWPORT.ABSOLUTE_SIZE is read-only"),
])
def test_errors_are_located_at_the_calling_line(write_files, runtime_factory, call, message):
    lua = f"\nbefore = function()\n  local t = {{}}\n  {call}\nend\n"
    _, rt = make(write_files, runtime_factory, lua)
    with pytest.raises(ScriptError) as info:
        rt.render(1)
    d = info.value.diagnostics[0]
    assert d.location.path.endswith("s.lua") and d.location.line_col[0] == 3 and message in d.message
