"""Models and textures as Nau3D reads them, on real renders: 3D textures, texture arrays, cube maps and
layered render targets; arrays of textures; a model's missing texture drawn neutral white, a declared
one an error; <folder> entries through the regular-file check; Nau3D's Teapot.3ds drawn unitized; and
the corpus projects these features make render, read in place (or, where the corpus lacks a model,
from a temporary copy). The model readers themselves are tested in test_models.py."""
from __future__ import annotations

import os
import re
import shutil
from pathlib import Path

import numpy as np
import pytest

import nauscat
from nauscat.errors import LoadError
from nauscat.render.resources.textures import random_content
from conftest import QUAD_VS
from test_models import STL

CORPUS = Path(os.environ.get("NAUSCAT_CORPUS", Path(__file__).resolve().parents[1].parent / "shared" /
                             "nau3d-projects"))
MODELS = CORPUS.parent / "models"
SHARED = CORPUS.parent
needs_corpus = pytest.mark.corpus  # skipped, with the reason, without ../shared (conftest)


def quad_project(write_files, mlib_body: str, size: tuple[int, int], files: dict | None = None, passes: str = ""):
    """A project whose one quad pass draws material L::show to the output."""
    return write_files({
        "p.xml": f"""<?xml version="1.0"?>
<project name="T" width="{size[0]}" height="{size[1]}">
 <assets><materialLibs><materialLib filename="lib.mlib"/></materialLibs></assets>
 <pipelines><pipeline name="main">{passes}
  <pass class="quad" name="show"><material name="show" fromLibrary="L"/></pass>
 </pipeline></pipelines>
</project>""",
        "lib.mlib": f"""<?xml version="1.0"?>\n<materialLib name="L">{mlib_body}</materialLib>""",
        "quad.vert": QUAD_VS, **(files or {})})


NEAREST = '<MIN_FILTER value="NEAREST"/><MAG_FILTER value="NEAREST"/>'


def show_material(frag: str, texture: str, values: str) -> str:
    return f"""
 <shaders><shader name="show" vs="quad.vert" ps="{frag}"/></shaders>
 <materials><material name="show">
  <shader name="show"><values>
   <valueof uniform="tex" type="TEXTURE_BINDING" context="CURRENT" component="UNIT" id="0"/>{values}
  </values></shader>
  <textures><texture name="{texture}" UNIT="0">{NEAREST}</texture></textures>
 </material></materials>"""


# ------------------------------------------------------------------------------------ 3D and arrays
SLICES_FS = """
#version 330
uniform {sampler} tex;
uniform int count;   // the texture's DEPTH (3D) or LAYERS (array), from valueof TEXTURE
in vec2 uv;
out vec4 c;
void main() {{
    // the output is `count` copies of the texture side by side: copy k shows slice (layer) k
    ivec2 size = textureSize(tex, 0).xy;
    int k = int(gl_FragCoord.x) / size.x;
    vec2 st = (vec2(int(gl_FragCoord.x) % size.x, int(gl_FragCoord.y)) + 0.5) / vec2(size);
    c = texture(tex, {coord});
}}
"""


@pytest.mark.parametrize("kind", ["DEPTH", "LAYERS"])
def test_3d_texture_and_texture_array_show_each_slice(write_files, runtime_factory, kind):
    """A 4x3 RGBA texture of 5 slices (DEPTH: a 3D texture, LAYERS: an array), each slice its own
    CONTENT: a quad pass sampling slice k at texel centres (NEAREST) shows exactly slice k's texels.
    The shader learns the slice count from valueof TEXTURE DEPTH / LAYERS, so that count is checked too."""
    w, h, n = 4, 3, 5
    sampler, coord = (("sampler3D", "vec3(st, (float(k) + 0.5) / float(count))") if kind == "DEPTH" else
                      ("sampler2DArray", "vec3(st, float(k))"))
    mlib = f"""
 <textures><texture name="vol"><WIDTH value="{w}"/><HEIGHT value="{h}"/><{kind} value="{n}"/>
  <INTERNAL_FORMAT value="RGBA"/><CONTENT value="RANDOM_UNIFORM"/></texture></textures>""" + show_material(
        "slices.frag", "vol", f'<valueof uniform="count" type="TEXTURE" context="CURRENT" component="{kind}" id="0"/>')
    root = quad_project(write_files, mlib, (w * n, h),
                        {"slices.frag": SLICES_FS.format(sampler=sampler, coord=coord)})
    project = nauscat.load(str(root / "p.xml"))
    assert not project.warnings, project.warnings  # DEPTH and LAYERS are honoured, not "read but ignored"
    rt = runtime_factory(project)
    out = rt.render().read()[::-1]  # bottom row first, as texture data is
    # the texel data: slices one after another, each bottom row first (RGBA8: bytes in [0, 255])
    data = np.frombuffer(random_content("RANDOM_UNIFORM", (n * h, w, 4), "f1", 0), np.uint8).reshape(n, h, w, 4)
    assert len({data[k].tobytes() for k in range(n)}) == n  # five different slices
    for k in range(n):
        np.testing.assert_array_equal(out[:, k * w:(k + 1) * w], data[k], err_msg=f"slice {k}")
    info = rt.texture_info(None, None, "L::vol")
    assert (info["WIDTH"], info["HEIGHT"], info["DEPTH"], info["LAYERS"]) == \
        ((w, h, n, 1) if kind == "DEPTH" else (w, h, 1, n))


def test_a_texture_is_3d_or_an_array_not_both(write_files):
    mlib = """
 <textures><texture name="vol"><WIDTH value="4"/><HEIGHT value="4"/><DEPTH value="2"/><LAYERS value="2"/>
 </texture></textures>"""
    root = quad_project(write_files, mlib + show_material("s.frag", "vol", ""), (4, 4), {"s.frag": ""})
    with pytest.raises(LoadError) as info:
        nauscat.load(str(root / "p.xml"))
    (d,) = [d for d in info.value.errors if "3D" in d.message]
    assert "DEPTH 2 and LAYERS 2" in d.message and d.location.line_col[0] == 3


# ------------------------------------------------------------------------------------ cube maps
CUBE_FS = """
#version 330
uniform samplerCube tex;
out vec4 c;
const vec3 dirs[6] = vec3[6](vec3(1, 0, 0), vec3(-1, 0, 0), vec3(0, 1, 0), vec3(0, -1, 0), vec3(0, 0, 1),
                             vec3(0, 0, -1));
void main() { c = texture(tex, dirs[int(gl_FragCoord.x)]); }
"""
FACE_COLOURS = [(255, 0, 0), (0, 255, 255), (0, 255, 0), (255, 0, 255), (0, 0, 255), (255, 255, 0)]


def test_cube_map_sampled_along_each_axis_shows_its_file(write_files, runtime_factory):
    """<cubeMap> with six 4x4 files of six colours: sampling along +x, -x, +y, -y, +z, -z (the centre
    of each face) gives the colour of filePosX, fileNegX, filePosY, fileNegY, filePosZ, fileNegZ."""
    from PIL import Image

    faces = ("filePosX", "fileNegX", "filePosY", "fileNegY", "filePosZ", "fileNegZ")
    mlib = ('<textures><cubeMap name="sky" ' + " ".join(f'{a}="faces/{a}.png"' for a in faces) + '/></textures>'
            + show_material("cube.frag", "sky", ""))
    root = quad_project(write_files, mlib, (6, 1), {"cube.frag": CUBE_FS})
    (root / "faces").mkdir()
    for a, colour in zip(faces, FACE_COLOURS):
        Image.new("RGBA", (4, 4), (*colour, 255)).save(root / "faces" / f"{a}.png")
    rt = runtime_factory(nauscat.load(str(root / "p.xml")))
    out = rt.render().read()[0, :, :3]
    np.testing.assert_array_equal(out, np.array(FACE_COLOURS, np.uint8))
    info = rt.texture_info(None, None, "L::sky")
    assert (info["WIDTH"], info["HEIGHT"], info["DEPTH"], info["LAYERS"]) == (4, 4, 1, 1)


def test_cube_map_faces_must_be_square_and_alike(write_files, runtime_factory):
    from PIL import Image

    faces = ("filePosX", "fileNegX", "filePosY", "fileNegY", "filePosZ", "fileNegZ")
    mlib = ('<textures><cubeMap name="sky" ' + " ".join(f'{a}="{a}.png"' for a in faces) + '/></textures>'
            + show_material("cube.frag", "sky", ""))
    root = quad_project(write_files, mlib, (6, 1), {"cube.frag": CUBE_FS})
    for a in faces:
        Image.new("RGBA", (4, 2 if a == "fileNegZ" else 4)).save(root / f"{a}.png")
    rt = runtime_factory(nauscat.load(str(root / "p.xml")))
    with pytest.raises(LoadError) as info:
        rt.render()
    assert "six square images of one size" in str(info.value) and "fileNegZ=4x2" in str(info.value)
    assert "lib.mlib:2:" in str(info.value)


# ------------------------------------------------------------------------------------ layered targets
LAYER_GS = """
#version 330
layout(triangles) in;
layout(triangle_strip, max_vertices = 12) out;
in vec2 uv[];
flat out vec4 colour;
// each layer gets two triangles of the quad: in layer 0 a near red one over the left half, then a far
// green one over everything; layer 1 the same with blue and yellow. With a working layered depth
// attachment the far one drawn second stays behind the near one in both layers.
void emit(int layer, float z, float x_max, vec4 c) {
    for (int i = 0; i < 3; ++i) {
        gl_Layer = layer;
        colour = c;
        vec4 p = gl_in[i].gl_Position;
        gl_Position = vec4(min(p.x, x_max), p.y, z, 1.0);
        EmitVertex();
    }
    EndPrimitive();
}
void main() {
    emit(0, -0.5, 0.0, vec4(1, 0, 0, 1));
    emit(0, 0.5, 1.0, vec4(0, 1, 0, 1));
    emit(1, -0.5, 0.0, vec4(0, 0, 1, 1));
    emit(1, 0.5, 1.0, vec4(1, 1, 0, 1));
}
"""
LAYER_FS = """
#version 330
flat in vec4 colour;
out vec4 c;
void main() { c = colour; }
"""
SHOW_LAYERS_FS = """
#version 330
uniform sampler2DArray tex;
uniform int layers;
in vec2 uv;
out vec4 c;
void main() {   // left half of the output: layer 0, right half: layer 1
    int k = int(gl_FragCoord.x) / 8;
    c = texture(tex, vec3(fract(uv.x * float(layers)), uv.y, float(k)));
}
"""


def test_layered_render_target_each_layer_its_own_image(write_files, runtime_factory):
    """LAYERS 2 on a render target: its colour and depth attachments are layered, so a geometry
    shader's gl_Layer picks the layer, depth-tested per layer; read back, each layer shows its own
    image, and a quad pass sampling the attachment as a sampler2DArray shows both."""
    mlib = """
 <renderTargets><renderTarget name="rt"><SIZE width="8" height="4"/><LAYERS value="2"/>
  <colors><color name="layers" internalFormat="RGBA"/></colors>
  <depth name="depth" internalFormat="DEPTH_COMPONENT32F"/></renderTarget></renderTargets>
 <shaders><shader name="fill" vs="quad.vert" gs="layer.geom" ps="layer.frag"/>
  <shader name="show" vs="quad.vert" ps="show.frag"/></shaders>
 <materials>
  <material name="fill"><shader name="fill"/></material>
  <material name="show"><shader name="show"><values>
   <valueof uniform="tex" type="TEXTURE_BINDING" context="CURRENT" component="UNIT" id="0"/>
   <valueof uniform="layers" type="TEXTURE" context="CURRENT" component="LAYERS" id="0"/></values></shader>
   <textures><texture name="layers" UNIT="0">""" + NEAREST + """</texture></textures></material>
 </materials>"""
    fill = '<pass class="quad" name="fill"><renderTarget name="rt" fromLibrary="L"/>' \
           '<material name="fill" fromLibrary="L"/></pass>'
    root = quad_project(write_files, mlib, (16, 4), {"layer.geom": LAYER_GS, "layer.frag": LAYER_FS,
                                                     "show.frag": SHOW_LAYERS_FS}, passes=fill)
    rt = runtime_factory(nauscat.load(str(root / "p.xml")))
    out = rt.render().read()
    layers = rt.read("layers")
    assert layers.shape == (2, 4, 8, 4)
    red, green, blue, yellow = (255, 0, 0), (0, 255, 0), (0, 0, 255), (255, 255, 0)
    for k, (near, far) in enumerate(((red, green), (blue, yellow))):
        np.testing.assert_array_equal(layers[k, :, :4, :3], np.broadcast_to(near, (4, 4, 3)), err_msg=f"layer {k}")
        np.testing.assert_array_equal(layers[k, :, 4:, :3], np.broadcast_to(far, (4, 4, 3)), err_msg=f"layer {k}")
    depth = rt.read("depth")
    assert depth.shape == (2, 4, 8, 1)
    # z = -0.5 and 0.5 in NDC are depths 0.25 and 0.75 (glDepthRange 0..1), in both layers
    np.testing.assert_allclose(depth[:, :, :4, 0], 0.25, atol=1e-6)
    np.testing.assert_allclose(depth[:, :, 4:, 0], 0.75, atol=1e-6)
    np.testing.assert_array_equal(out[:, :8, :3], layers[0, :, :, :3])
    np.testing.assert_array_equal(out[:, 8:, :3], layers[1, :, :, :3])


# ------------------------------------------------------------------------------------ missing textures
TWO_TRIANGLES = """
mtllib two.mtl
v -2 -1 0
v 0 -1 0
v -1 1 0
v 0 -1 0
v 2 -1 0
v 1 1 0
vt 0 0
vt 1 0
vt 0 1
usemtl left
f 1/1 2/2 3/3
usemtl right
f 4/1 5/2 6/3
"""


def two_triangles(write_files, mtl: str, lenient=False, **project_kw):
    root = write_files({"p.xml": """<?xml version="1.0"?>
<project name="M" width="32" height="32">
 <assets>
  <scenes><scene name="S"><file name="two.obj"/></scene></scenes>
  <viewports><viewport name="V"><CLEAR_COLOR r="0" g="0" b="0" a="1"/></viewport></viewports>
  <cameras><camera name="C"><viewport name="V"/>
   <projection TYPE="ORTHO" LEFT="-2" RIGHT="2" BOTTOM="-2" TOP="2" NEAR="0.1" FAR="10"/>
   <POSITION x="0" y="0" z="5"/><LOOK_AT_POINT x="0" y="0" z="0"/></camera></cameras>
  <lights><light name="Sun"><DIRECTION x="0" y="0" z="-1"/><COLOR r="0.5" g="0.5" b="0.5"/></light></lights>
 </assets>
 <pipelines><pipeline name="p"><pass class="default" name="draw">
  <scenes><scene name="S"/></scenes><camera name="C"/><lights><light name="Sun"/></lights>
 </pass></pipeline></pipelines>
</project>""", "two.obj": TWO_TRIANGLES, "two.mtl": mtl})
    return nauscat.load(str(root / "p.xml"), lenient=lenient, **project_kw), root


LEFT_PX, RIGHT_PX = (20, 8), (20, 24)  # (row, column) inside each triangle


@pytest.mark.parametrize("strict", [False, True])
def test_a_models_missing_texture_is_a_warning_and_neutral_white(write_files, runtime_factory, strict):
    """al.mtl names textures Nau3D's repository lacks (fabric1.rgb): the object is drawn with a neutral
    white texture, so it looks exactly as it would without the map — lit, not black — and the run says
    which file is missing and who names it. So also with --strict (a missing texture is not bad XML)."""
    project, root = two_triangles(write_files, "newmtl left\nKd 1 0 0\nmap_Kd textures/fabric1.rgb\n"
                                               "newmtl right\nKd 0 1 0\n", strict=strict)
    rt = runtime_factory(project)
    img = rt.render().read()
    left, right = img[LEFT_PX][:3].astype(int), img[RIGHT_PX][:3].astype(int)
    # as untextured (Nau3D leaves the unit empty): Kd (1,0,0) times light 0.5 at N.L = 1, plus Nau3D's
    # default material's fixed 0.3 Kd: 0.8 of full red
    assert left[0] == pytest.approx(0.8 * 255, abs=1) and left[1] == left[2] == 0
    assert right[1] == pytest.approx(0.8 * 255, abs=1)
    (w,) = [d for d in rt.diagnostics if "fabric1.rgb" in d.message]
    assert w.severity == "warning" and "is missing" in w.message and "neutral 1x1 white" in w.message
    assert str(root / "two.mtl") in w.message and "map_Kd of material 'left'" in w.message
    # the same scene without the map draws the same pixels: the neutral texture changes nothing
    plain, _ = two_triangles(write_files, "newmtl left\nKd 1 0 0\nnewmtl right\nKd 0 1 0\n")
    np.testing.assert_array_equal(runtime_factory(plain).render().read(), img)


def test_a_models_texture_is_drawn_when_present(write_files, runtime_factory):
    from PIL import Image

    project, root = two_triangles(write_files, "newmtl left\nKd 1 1 1\nmap_Kd blue.png\nnewmtl right\nKd 0 1 0\n")
    Image.new("RGBA", (2, 2), (0, 0, 255, 255)).save(root / "blue.png")
    img = runtime_factory(project).render().read()
    # (white Kd x light 0.5 x N.L 1 + 0.3) times the blue texel: 0.8 of blue
    assert tuple(img[LEFT_PX][:3]) == (0, 0, pytest.approx(204, abs=1))


DECLARED = """<?xml version="1.0"?>
<project name="D" width="4" height="4">
 <assets><materialLibs><materialLib filename="lib.mlib"/></materialLibs></assets>
 <pipelines><pipeline name="p"><pass class="quad" name="q"><texture name="crate" fromLibrary="L"/></pass>
 </pipeline></pipelines>
</project>"""


def test_a_declared_texture_missing_is_an_error_and_neutral_white_with_lenient(write_files, runtime_factory):
    root = write_files({"p.xml": DECLARED, "lib.mlib": """<?xml version="1.0"?>
<materialLib name="L">
 <textures><texture name="crate" filename="Texturas/crate.jpg" mipmap="true"/></textures>
</materialLib>"""})
    with pytest.raises(LoadError) as info:
        nauscat.load(str(root / "p.xml"))
    (d,) = info.value.errors
    at = (3, (root / "lib.mlib").read_text().splitlines()[2].index("filename=") + 1)
    assert "texture image not found: 'Texturas/crate.jpg'" in d.message and d.location.line_col == at
    project = nauscat.load(str(root / "p.xml"), lenient=True)
    (w,) = [w for w in project.warnings if "crate.jpg" in w.message]
    assert w.location.line_col == at
    rt = runtime_factory(project)
    out = rt.render().read()
    np.testing.assert_array_equal(out, 255)  # the quad shows the neutral white texture
    assert any("crate.jpg" in d.message and "neutral" in d.message for d in rt.diagnostics)


# ------------------------------------------------------------------------------------ <folder>
FOLDER_PROJECT = """<?xml version="1.0"?>
<project name="F" width="8" height="8">
 <assets><scenes><scene name="S"><folder name="models"/></scene></scenes>
  <cameras><camera name="C"><POSITION x="0" y="0" z="5"/></camera></cameras>
 </assets>
 <pipelines><pipeline name="p"><pass class="default" name="d"><scenes><scene name="S"/></scenes>
  <camera name="C"/></pass></pipeline></pipelines>
</project>"""


def test_folder_entries_go_through_the_regular_file_check(write_files):
    """<folder>: every model in it, in name order; a FIFO named like a model is refused without being
    opened (a read would block), located at the <folder> tag; a file that is not a model is reported."""
    root = write_files({"p.xml": FOLDER_PROJECT, "models/b.obj": "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
                        "models/a.stl": STL, "models/notes.txt": "not a model"})
    project = nauscat.load(str(root / "p.xml"))
    assert [os.path.basename(f.path) for f in project.scenes["S"].files] == ["a.stl", "b.obj"]
    (w,) = [w for w in project.warnings if "not models" in w.message]
    at = (3, FOLDER_PROJECT.splitlines()[2].index('name="models"') + 1)
    assert "'notes.txt'" in w.message and w.location.line_col == at
    os.mkfifo(root / "models" / "c.obj")
    with pytest.raises(LoadError) as info:
        nauscat.load(str(root / "p.xml"))
    (d,) = info.value.errors
    assert "'c.obj' is not a regular file" in d.message and "refused without reading it" in d.message
    assert d.location.line_col == at


# ------------------------------------------------------------------------------------ arrays of textures
ARRAYS_FS = """
#version 330
uniform sampler2D tex[2];
uniform int first;
out vec4 c;
void main() {  // each texture of the array reports its width (0 where nothing is bound), and the first unit
    c = vec4(float(textureSize(tex[0], 0).x) / 255.0, float(textureSize(tex[1], 0).x) / 255.0,
             float(first) / 255.0, 1.0);
}
"""


def test_arrays_of_textures_bind_consecutive_units(write_files, runtime_factory):
    """<arraysOfTextures> in a library makes TEXTURE_COUNT textures T_0, T_1, ... (Nau3D's names); a
    material's <arrayOfTextures firstUnit=3> binds them to units 3 and 4, which valueof
    ARRAY_OF_TEXTURES_BINDING SAMPLER_ARRAY feeds a sampler array with (its first element named
    "tex[0]", as Nau3D names it), FIRST_UNIT the first unit."""
    mlib = """
 <arraysOfTextures><arrayOfTextures name="T"><TEXTURE_COUNT value="2"/><WIDTH value="8"/><HEIGHT value="4"/>
  <INTERNAL_FORMAT value="RGBA"/></arrayOfTextures></arraysOfTextures>
 <shaders><shader name="show" vs="quad.vert" ps="arrays.frag"/></shaders>
 <materials><material name="show">
  <shader name="show"><values>
   <valueof uniform="tex[0]" type="ARRAY_OF_TEXTURES_BINDING" context="CURRENT" component="SAMPLER_ARRAY" id="0"/>
   <valueof uniform="first" type="ARRAY_OF_TEXTURES_BINDING" context="CURRENT" component="FIRST_UNIT" id="0"/>
  </values></shader>
  <arraysOfTextures><arrayOfTextures name="T" firstUnit="3"/></arraysOfTextures>
 </material></materials>"""
    root = quad_project(write_files, mlib, (2, 2), {"arrays.frag": ARRAYS_FS})
    project = nauscat.load(str(root / "p.xml"))
    lib = project.libraries["L"]
    assert sorted(lib.textures) == ["T_0", "T_1"] and lib.arrays_of_textures["T"].textures == ("L::T_0", "L::T_1")
    mat = lib.materials["show"]
    assert [(t.unit, t.texture) for t in mat.textures] == [(3, "L::T_0"), (4, "L::T_1")] and mat.arrays == ((3, 2),)
    rt = runtime_factory(project)
    out = rt.render().read()
    np.testing.assert_array_equal(out[0, 0], (8, 8, 3, 255))
    assert not [d for d in rt.diagnostics if "feeds no active uniform" in d.message or "fed by no" in d.message]


def test_an_undefined_array_of_textures_is_a_located_error(write_files):
    mlib = """
 <materials><material name="show">
  <arraysOfTextures><arrayOfTextures name="nope" firstUnit="0"/></arraysOfTextures>
 </material></materials>"""
    root = quad_project(write_files, mlib, (2, 2))
    with pytest.raises(LoadError) as info:
        nauscat.load(str(root / "p.xml"))
    (d,) = info.value.errors
    assert "array of textures 'L::nope' is not defined" in d.message and d.location.line_col[0] == 4


# ------------------------------------------------------------------------------------ corpus projects
def copy_project(tmp_path: Path, rel_folder: str) -> Path:
    dst = tmp_path / "corpus" / rel_folder
    shutil.copytree(CORPUS / rel_folder, dst)
    for p in [dst, *dst.rglob("*")]:
        p.chmod(p.stat().st_mode | 0o200)
    return dst


@needs_corpus
def test_simple_renders_al_with_neutral_textures_where_its_files_are_missing(tmp_path, runtime_factory):
    """simple/simple.xml: Nau3D's al.obj, whose al.mtl names textures missing from Nau3D's repository
    (fabric1.rgb, fantasy.rgb, brass.rgb). It loads without --lenient (its model allowed from ../models),
    says once per material which file is missing, and draws exactly what the same model draws with those
    map_Kd lines removed: the neutral white texture leaves every colour as the MTL gives it."""
    project = nauscat.load(str(CORPUS / "simple" / "simple.xml"), allow_outside=[str(MODELS)])
    rt = runtime_factory(project, size=(64, 64))
    img = rt.render().read()
    missing = [d for d in rt.diagnostics if "neutral 1x1 white" in d.message]
    textured = [block.split()[0] for block in (MODELS / "al.mtl").read_text().split("newmtl")[1:] if "map_Kd" in block]
    assert sorted(re.search(r"material '(\w+)'", d.message).group(1) for d in missing) == sorted(textured), \
        [d.message for d in missing]
    assert len(textured) == 8
    assert {os.path.basename(d.message.split()[2].rstrip(",")) for d in missing} == \
        {"fabric1.rgb", "fantasy.rgb", "brass.rgb"}
    # the same project and model, the map_Kd lines taken out of a copy of al.mtl
    copy = copy_project(tmp_path, "simple")
    (tmp_path / "models").mkdir()
    shutil.copy(MODELS / "al.obj", tmp_path / "models")
    mtl = "\n".join(line for line in (MODELS / "al.mtl").read_text().splitlines() if not line.startswith("map_Kd"))
    (tmp_path / "models" / "al.mtl").write_text(mtl)
    plain = nauscat.load(str(copy / "simple.xml"), allow_outside=[str(tmp_path / "models")])
    np.testing.assert_array_equal(runtime_factory(plain, size=(64, 64)).render().read(), img)
    background = np.array(project.viewports["MainViewport"]["CLEAR_COLOR"][:3]) * 255
    assert (np.abs(img[..., :3] - background).max(axis=2) > 8).mean() > 0.1  # al is on screen


@needs_corpus
def test_geometry_terrain_renders_the_height_map_lit_from_its_light(runtime_factory):
    """geometryTerrain: Santa Monica's 512 x 512 height map as a terrain (SCALE 0.1, 2.5, 0.1). Its library
    declares a texture missing from the corpus (Texturas/crate.jpg, which no material uses), so it loads
    with --lenient. One vertex per pixel; heights up to 2.5 x the brightest pixel; drawn white-ish on the
    white background where the terrain is (the whole lower third of the frame), the sky above it; lit by
    the sun from above, so turning the light round leaves only the ambient term (much darker)."""
    path = CORPUS / "geometryTerrain" / "geometry.xml"
    with pytest.raises(LoadError) as info:
        nauscat.load(str(path), allow_outside=[str(MODELS)])
    assert [d.message for d in info.value.errors if "crate.jpg" in d.message]
    project = nauscat.load(str(path), lenient=True, allow_outside=[str(MODELS)])
    rt = runtime_factory(project, size=(64, 64))
    img = rt.render().read()[..., :3].astype(float)
    (item,) = rt.resources.scene("Terrain")
    assert item.mesh.vertex_count == 512 * 512 and len(item.mesh.indices) == 6 * 511 * 511
    from PIL import Image

    grey = np.asarray(Image.open(CORPUS / "geometryTerrain" / "SantaMonicaMountains-512.jpg").convert("L"))
    lo, hi = item.mesh.bounds()
    assert lo[1] == pytest.approx(grey.min() / 255, abs=1e-6) and hi[1] == pytest.approx(grey.max() / 255, abs=1e-6)
    np.testing.assert_allclose(item.model[:3, :3], np.diag((0.1, 2.5, 0.1)))
    light = rt.lights["Sun"].values
    d = np.array(light["DIRECTION"][:3])
    light["DIRECTION"] = (*(-d), 0.0)
    light["NORMALIZED_DIRECTION"] = (*(-d / np.linalg.norm(d)), 0.0)
    flipped = rt.render().read()[..., :3].astype(float)
    # lit from above, slopes facing the sun reach white (0.8 x (0.9 N.L + 0.3) > 1), as in Nau3D's own
    # screenshot; lit from below, the terrain keeps only the ambient 0.8 x 0.3 of white: where it is,
    # the turned-round render is dark against the white sky
    terrain = np.abs(flipped - 255).max(axis=2) > 8
    assert terrain[-21:].all(), "the lower third of the frame is terrain"
    assert not terrain[:3].any(), "the top rows are sky"
    assert flipped[terrain].mean() == pytest.approx(0.8 * 0.3 * 255, abs=8)
    # a level patch (N.L = 2.5 / |(1, -2.5, -2)| = 0.75) gives 0.8 x (0.9 x 0.75 + 0.3) = 0.78 of white: most of the terrain is brighter
    assert img[terrain].mean() > 180 and np.median(img[terrain]) > 200


@needs_corpus
def test_texture_arrays_project_renders_a_stereo_pair_into_a_layered_target(tmp_path, runtime_factory):
    """texture arrays/: a geometry shader draws the bench twice into a 2-layer target (gl_Layer 0: the
    eye moved 0.05 along the camera's right, 1: 0.05 to the left); a quad pass composes layer 1's red
    with layer 0's green and blue. The corpus lacks its model (models/ntg-bench/bench.obj): a copy gets
    Nau3D's other bench, models/bench.obj. As written, its shaders do not link on Mesa — lightDirection
    is a vec4 in the fragment shader and a vec3 in the geometry shader — which is a located error; with
    that one declaration made to agree, the rest renders as the project means it to."""
    copy = copy_project(tmp_path, "texture arrays")
    (tmp_path / "models" / "ntg-bench").mkdir(parents=True)
    for name in ("bench.obj", "bench.mtl"):
        shutil.copy(MODELS / name, tmp_path / "models" / "ntg-bench")
    project = nauscat.load(str(copy / "texture arrays.xml"), allow_outside=[str(tmp_path / "models")])
    with pytest.raises(nauscat.ShaderError) as info:
        runtime_factory(project, size=(64, 64)).render()
    d = info.value.errors[0]  # located at the declarations that disagree (tests/test_corpus_gaps.py has more)
    assert "lightDirection" in d.message and "vec4" in d.message and "vec3" in d.message
    assert d.location.path == str(copy / "shaders" / "fillArrays.geom") and d.location.line_col[0] == 9
    frag = copy / "shaders" / "dirlightdiffambpix.frag"
    frag.write_text(frag.read_text().replace("uniform vec4 lightDirection, lightColor;",
                                             "uniform vec3 lightDirection;\nuniform vec4 lightColor;"))
    project = nauscat.load(str(copy / "texture arrays.xml"), allow_outside=[str(tmp_path / "models")])
    rt = runtime_factory(project, size=(64, 64))
    out = rt.render().read()
    layers = rt.read("offscreenrender").astype(float)  # (2, 1024, 1024, 4)
    depth = rt.read("depth")[..., 0]
    assert layers.shape == (2, 1024, 1024, 4)
    drawn = [layers[k, ..., :3].max(axis=2) > 0 for k in range(2)]
    assert 0.01 < drawn[0].mean() < 0.5 and abs(drawn[0].mean() - drawn[1].mean()) < 0.1 * drawn[0].mean()
    assert not np.array_equal(layers[0], layers[1])  # each layer its own image
    assert ((depth < 1.0) == drawn[0][None]).mean() > 0.99 and (depth[1][drawn[1]] < 1).all()
    # the parallax: the eye 0.1 further right sees the bench shifted left by 0.1 f / z pixels, f the
    # focal length in pixels (FOV 60 over 1024 rows) and z the bench's distance along the view axis,
    # from the depth buffer (NEAR 1, FAR 100)
    f = 512 / np.tan(np.radians(30))
    ndc = 2 * depth[0][drawn[0]].astype(float) - 1
    z = 2 * 1.0 * 100.0 / (100.0 + 1.0 - ndc * (100.0 - 1.0))
    shift = np.nonzero(drawn[1])[1].mean() - np.nonzero(drawn[0])[1].mean()
    assert shift == pytest.approx(0.1 * f / np.median(z), rel=0.25) and shift > 0
    # the output: red from layer 1, green and blue from layer 0, each sampled (LINEAR) at the output's
    # pixel centres; near the bench's edges the two layers differ, so the channels come from each
    def sample(layer, channel):
        x = (np.arange(64) + 0.5) / 64 * 1024 - 0.5
        x0 = np.floor(x).astype(int)
        t = x - x0
        img = layer[::-1, :, channel]  # bottom row first, as texture coordinates run
        rows = img[x0] * (1 - t)[:, None] + img[x0 + 1] * t[:, None]
        return (rows[:, x0] * (1 - t)[None] + rows[:, x0 + 1] * t[None])[::-1]
    np.testing.assert_allclose(out[..., 0], sample(layers[1], 0), atol=2)
    np.testing.assert_allclose(out[..., 1], sample(layers[0], 1), atol=2)
    np.testing.assert_allclose(out[..., 2], sample(layers[0], 2), atol=2)


TEAPOT_PROJECT = """<?xml version="1.0"?>
<project name="Teapot" width="64" height="64">
 <assets>
  <scenes><scene name="T" param="UNITIZE SWAP_YZ"><file name="{teapot}"/></scene></scenes>
  <viewports><viewport name="V"><CLEAR_COLOR r="0" g="0" b="0" a="1"/></viewport></viewports>
  <cameras><camera name="C"><viewport name="V"/>
   <projection TYPE="ORTHO" LEFT="-1" RIGHT="1" BOTTOM="-1" TOP="1" NEAR="0.1" FAR="10"/>
   <POSITION x="0" y="0" z="5"/><LOOK_AT_POINT x="0" y="0" z="0"/></camera></cameras>
  <lights><light name="Sun"><DIRECTION x="0" y="0" z="-1"/></light></lights>
 </assets>
 <pipelines><pipeline name="p"><pass class="default" name="draw">
  <scenes><scene name="T"/></scenes><camera name="C"/><lights><light name="Sun"/></lights>
 </pass></pipeline></pipelines>
</project>"""


@needs_corpus
def test_teapot_drawn_unitized_covers_the_frame_it_should(write_files, runtime_factory):
    """Teapot.3ds in a scene with UNITIZE SWAP_YZ, seen along -z through an orthographic [-1, 1]² camera:
    the whole scene is scaled into [-1, 1] on its longest side (spout to handle, x), so the teapot spans
    the frame's width and 78.75 / 160.85 of its height, centred; lit head-on by __nauDefault (Kd 0.698
    times light 1 + ambient 0.698: clipped white where it faces the light). The model's vertex arrays are
    checked against the memory limit before they are built."""
    root = write_files({"p.xml": TEAPOT_PROJECT.format(teapot=MODELS / "Teapot.3ds")})
    project = nauscat.load(str(root / "p.xml"), allow_outside=[str(MODELS)])
    img = runtime_factory(project).render().read()
    drawn = img[..., :3].max(axis=2) > 0
    rows, cols = np.nonzero(drawn)
    assert cols.min() <= 1 and cols.max() >= 62  # the full width (pixel centres within half a pixel)
    height = (rows.max() - rows.min() + 1) / 64
    assert height == pytest.approx(78.75 / 160.85, abs=2 / 64)
    assert abs((rows.max() + rows.min()) / 2 - 31.5) <= 1.5  # centred
    assert img[32, 32, :3].min() > 200  # the body faces the light
    # a budget that holds the file (1 MB) but not its 20706 vertices' arrays: refused before building them
    with pytest.raises(LoadError) as info:
        runtime_factory(project, max_memory=int(1.5 * 2 ** 20)).render()
    assert "the vertex arrays of model" in str(info.value) and "nothing was built" in str(info.value)


def test_a_layered_target_is_captured_and_compared_layer_by_layer(write_files, gl_ctx, tmp_path):
    """nauscat capture / diff on a layered target: its outputs are (LAYERS, H, W, C) arrays, pictured
    with the layers side by side; a project against itself is equal in every output."""
    from PIL import Image

    from nauscat.captures import save
    from nauscat.comparison.diff import compare_captures
    from nauscat.render.execution.capture import capture

    mlib = """
 <renderTargets><renderTarget name="rt"><SIZE width="8" height="4"/><LAYERS value="2"/>
  <colors><color name="layers" internalFormat="RGBA"/></colors>
  <depth name="depth" internalFormat="DEPTH_COMPONENT32F"/></renderTarget></renderTargets>
 <shaders><shader name="fill" vs="quad.vert" gs="layer.geom" ps="layer.frag"/></shaders>
 <materials><material name="fill"><shader name="fill"/></material>
  <material name="show"><textures><texture name="layers" UNIT="0"/></textures></material></materials>"""
    fill = '<pass class="quad" name="fill"><renderTarget name="rt" fromLibrary="L"/>' \
           '<material name="fill" fromLibrary="L"/></pass>'
    root = quad_project(write_files, mlib, (8, 4), {"layer.geom": LAYER_GS, "layer.frag": LAYER_FS}, passes=fill)
    project = nauscat.load(str(root / "p.xml"))
    cap = capture(project, ctx=gl_ctx)
    layers = cap.pass_named("fill").outputs["layers"]
    assert layers.shape == (2, 4, 8, 4)
    save(cap, str(tmp_path / "cap"))
    picture = np.asarray(Image.open(tmp_path / "cap" / "00-fill" / "layers.png"))
    assert picture.shape[:2] == (4, 16)
    np.testing.assert_array_equal(picture[:, :8], layers[0, ..., :3])
    np.testing.assert_array_equal(picture[:, 8:], layers[1, ..., :3])
    result = compare_captures(cap, capture(project, ctx=gl_ctx))
    assert result.exit_code == 0


def test_a_sampler_of_another_kind_than_its_texture_is_reported(write_files, runtime_factory):
    """A quad pass's built-in __Quad shader samples a sampler2D: given a 3D texture it would read what GL
    leaves undefined. That is said, once, naming the uniform, the unit and the texture."""
    root = write_files({"p.xml": DECLARED, "lib.mlib": """<?xml version="1.0"?>
<materialLib name="L">
 <textures><texture name="crate"><WIDTH value="4"/><HEIGHT value="4"/><DEPTH value="3"/></texture></textures>
</materialLib>"""})
    rt = runtime_factory(nauscat.load(str(root / "p.xml")))
    rt.render()
    (w,) = [d for d in rt.diagnostics if "samples a 2D texture" in d.message]
    assert "unit 0" in w.message and "'L::crate', a 3D texture" in w.message
