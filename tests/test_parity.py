"""What nauscat does where it must do what Nau3D does (bench/parity.py measures the rest against Nau3D
itself, docs/parity.md): cube-map faces uploaded as Nau3D uploads them, a mip-mapped texture's default
minifying filter, the clear colour's alpha, and names Nau3D would not find (case, missing files) refused
unless --lenient, each leniency a located warning that says what Nau3D does."""
from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest

import nauscat
from nauscat.comparison import screen
from nauscat.errors import LoadError
from test_assets import quad_project, show_material

FACES = ("filePosX", "fileNegX", "filePosY", "fileNegY", "filePosZ", "fileNegZ")
# per face: its image's top half and bottom half, all twelve colours distinct
TOP = [(200, 0, 0), (0, 200, 0), (0, 0, 200), (200, 200, 0), (0, 200, 200), (200, 0, 200)]
BOTTOM = [(100, 0, 0), (0, 100, 0), (0, 0, 100), (100, 100, 0), (0, 100, 100), (100, 0, 100)]
# directions off each face's centre, and the half of the face image Nau3D samples there. By the GL
# spec's cube-map table the face coordinate t is (tc / |ma| + 1) / 2 with tc = -ry on the side faces,
# +rz on +Y, -rz on -Y; Nau3D uploads each face bottom row first (DevIL, IL_ORIGIN_LOWER_LEFT), so
# t < 0.5 is the image's bottom half: looking up on a side face (-ry < 0) samples its bottom half.
PROBES = [((1, 0.5, 0), BOTTOM[0]), ((1, -0.5, 0), TOP[0]), ((-1, 0.5, 0), BOTTOM[1]),
          ((0, 1, 0.5), TOP[2]), ((0, 1, -0.5), BOTTOM[2]), ((0, -1, 0.5), BOTTOM[3]),
          ((0, 0.5, 1), BOTTOM[4]), ((0, -0.5, -1), TOP[5])]
PROBE_FS = """
#version 330
uniform samplerCube tex;
out vec4 c;
const vec3 dirs[8] = vec3[8](%s);
void main() { c = texture(tex, dirs[int(gl_FragCoord.x)]); }
""" % ", ".join(f"vec3({x}, {y}, {z})" for (x, y, z), _ in PROBES)


def test_cube_map_faces_are_sampled_as_nau3d_uploads_them(write_files, runtime_factory):
    """Six 4x4 face images, each with a top and a bottom half of its own colour: eight directions
    sample the half that Nau3D's upload puts there (its cubemap3dsteapot shows the floor below)."""
    from PIL import Image

    mlib = ('<textures><cubeMap name="sky" ' + " ".join(f'{a}="{a}.png"' for a in FACES) + '/></textures>'
            + show_material("probe.frag", "sky", ""))
    root = quad_project(write_files, mlib, (len(PROBES), 1), {"probe.frag": PROBE_FS})
    for a, top, bottom in zip(FACES, TOP, BOTTOM):
        img = np.zeros((4, 4, 4), np.uint8)
        img[:2, :, :3], img[2:, :, :3], img[..., 3] = top, bottom, 255  # row 0 is the image's top
        Image.fromarray(img).save(root / f"{a}.png")
    out = runtime_factory(nauscat.load(str(root / "p.xml"))).render().read()[0, :, :3]
    np.testing.assert_array_equal(out, np.array([colour for _, colour in PROBES], np.uint8))


SHOW_FS = """
#version 330
uniform sampler2D tex;
in vec2 uv;
out vec4 c;
void main() { c = texture(tex, uv); }
"""


@pytest.mark.parametrize("binding, expected", [("", 16), ('<MIN_FILTER value="LINEAR"/>', 255)])
def test_a_mipmapped_texture_minifies_through_its_mip_chain(write_files, runtime_factory, binding, expected):
    """As Nau3D's GLTextureSampler, a texture made with mipmap="true" is minified LINEAR_MIPMAP_LINEAR
    unless its binding sets MIN_FILTER. A 64x64 texture, white on the 2x2 texels 3..4 of every 8x8
    block, shown on 8x8 pixels (level 3 exactly): through the mip chain each pixel is the block's
    mean, 4/64 of 255 = 16; with LINEAR each pixel centre falls between texels 3 and 4: white."""
    from PIL import Image

    mlib = f"""
 <textures><texture name="dots" filename="dots.png" mipmap="true"/></textures>
 <shaders><shader name="show" vs="quad.vert" ps="show.frag"/></shaders>
 <materials><material name="show">
  <shader name="show"><values>
   <valueof uniform="tex" type="TEXTURE_BINDING" context="CURRENT" component="UNIT" id="0"/>
  </values></shader>
  <textures><texture name="dots" UNIT="0">{binding}</texture></textures>
 </material></materials>"""
    root = quad_project(write_files, mlib, (8, 8), {"show.frag": SHOW_FS})
    on = (np.arange(64) % 8 >= 3) & (np.arange(64) % 8 <= 4)
    img = np.where(on[:, None] & on[None, :], 255, 0).astype(np.uint8)
    Image.fromarray(img, "L").convert("RGBA").save(root / "dots.png")
    out = runtime_factory(nauscat.load(str(root / "p.xml"))).render().read()[..., :3].astype(int)
    assert np.abs(out - expected).max() <= 1, out[..., 0]


def test_a_name_found_only_ignoring_case_is_what_nau3d_would_not_open(write_files):
    """'Show.frag' where the file is show.frag: Nau3D (names as written, a case-sensitive file
    system) stops loading; nauscat refuses it, located at the attribute, and with --lenient opens
    show.frag with a warning that says what Nau3D does."""
    root = quad_project(write_files, show_material("Show.frag", "none", "").replace(
        '<textures><texture name="none" UNIT="0">', "<!--").replace("</texture></textures>", "-->"),
        (4, 4), {"show.frag": SHOW_FS})
    with pytest.raises(LoadError) as info:
        nauscat.load(str(root / "p.xml"))
    (d,) = [d for d in info.value.errors if "ignoring case" in d.message]
    assert "'Show.frag' is found only as show.frag" in d.message and "Nau3D stops loading" in d.message
    assert d.location.path.endswith("lib.mlib") and d.location.line_col[0] == 3  # the ps= of <shader>
    project = nauscat.load(str(root / "p.xml"), lenient=True)
    (w,) = [w for w in project.warnings if "ignoring case" in w.message]
    assert w.severity == "warning" and w.location.line_col == d.location.line_col


def test_a_missing_shader_file_says_what_nau3d_does(write_files):
    root = quad_project(write_files, show_material("gone.frag", "none", "").replace(
        '<textures><texture name="none" UNIT="0">', "<!--").replace("</texture></textures>", "-->"), (4, 4))
    with pytest.raises(LoadError) as info:
        nauscat.load(str(root / "p.xml"))
    (d,) = [d for d in info.value.errors if "not found" in d.message]
    assert "'gone.frag'" in d.message and "Nau3D stops loading the project here and exits" in d.message
    (w,) = [w for w in nauscat.load(str(root / "p.xml"), lenient=True).warnings if "not found" in w.message]
    assert "Nau3D stops loading" in w.message and w.location.line_col == d.location.line_col


def test_screen_comparison_drops_alpha_and_counts_pixels_off():
    """The parity measure: RGB only (alpha is not on screen); mean |difference| in levels over the
    channels; the fraction of pixels whose largest channel is off by more than 24 levels."""
    a = np.zeros((10, 10, 4), np.uint8)
    b = a.copy()
    b[..., 3] = 255  # alpha differs everywhere: invisible
    b[0, :5, 0] = 30  # 5 of 100 pixels off by 30 in one channel
    b[1, :5, 1] = 24  # 5 more off by exactly 24: not over the limit
    d = screen.compare(a, b, with_flip=False)
    assert d.mean_levels == pytest.approx((5 * 30 + 5 * 24) / 300) and d.off_fraction == pytest.approx(0.05)
    assert not d.matches and screen.compare(a, a[..., :3], with_flip=False).matches


def test_the_first_differing_pass_is_the_one_that_owns_the_pixels():
    """Three passes: the first clears all, the second draws the left half, the third the top-left
    quarter. A difference in the bottom-left quarter belongs to the second pass."""
    clear = np.zeros((4, 4, 3), np.uint8)
    left = clear.copy()
    left[:, :2] = 100
    top_left = left.copy()
    top_left[:2, :2] = 200
    reference = top_left.copy()
    reference[2:, :2] = 50  # Nau3D's left half below the quarter is another colour
    states = [clear, left, top_left]
    assert screen.first_differing_pass(reference, ["clear", "left", "quarter"], states) == "left"
    assert screen.first_differing_pass(top_left, ["clear", "left", "quarter"], states) is None


CORPUS = Path(os.environ.get("NAUSCAT_CORPUS", Path(__file__).resolve().parents[1].parent / "shared" /
                             "nau3d-projects"))


@pytest.mark.corpus
@pytest.mark.skipif(not CORPUS.is_dir(), reason=f"needs Nau3D's projects in {CORPUS}")
def test_a_sampler_array_shrunk_to_one_element_is_set_and_nau3d_differs_located(runtime_factory):
    """testArrayOfTextures - 2 samples tex1[0] (T1_0, red) and tex2[1] (T2_1, green); the compiler
    keeps one element of tex1. nauscat binds tex1 = unit 4 (red, as the library says); Nau3D leaves
    it unset (black in its window: bench/results/parity), which nauscat says, located at the valueof."""
    project = nauscat.load(str(CORPUS / "testArrayOfTextures - 2" / "testArrayOfTextures.xml"))
    rt = runtime_factory(project, size=(64, 32))
    out = rt.render().read()[..., :3]
    assert (out[:, 56:] == (255, 0, 0)).all() and (out[:, 36:44] == (0, 255, 0)).all()
    (w,) = [d for d in rt.diagnostics if "one active element" in d.message]
    assert "'tex1[0]'" in w.message and "Nau3D does not" in w.message and w.location.line_col[0] == 52


def test_random_uniform_content_has_the_uniform_distributions_statistics(write_files, runtime_factory):
    """Nau3D fills CONTENT RANDOM_UNIFORM with rand() / RAND_MAX per component (GLTexture, seeded by
    SEED) and nauscat with numpy's PCG64: not the same texels, the same distribution. Drawn 1:1 through
    a quad (NEAREST), each channel of 128x128 texels has the uniform's mean 127.5 and standard deviation
    255 / sqrt(12) = 73.6 levels, each within 4 standard errors (2.6 and, generously, 1.8 levels); the parity table
    compares textureWrap's random picture by these statistics."""
    mlib = """
 <textures><texture name="noise"><WIDTH value="128"/><HEIGHT value="128"/><INTERNAL_FORMAT value="RGBA"/>
  <CONTENT value="RANDOM_UNIFORM"/></texture></textures>""" + show_material("show.frag", "noise", "")
    root = quad_project(write_files, mlib, (128, 128), {"show.frag": SHOW_FS})
    rgb = runtime_factory(nauscat.load(str(root / "p.xml"))).render().read()[..., :3].reshape(-1, 3).astype(float)
    n, sigma = rgb.shape[0], 255.0 / np.sqrt(12.0)
    np.testing.assert_allclose(rgb.mean(axis=0), 127.5, atol=4 * sigma / np.sqrt(n))
    np.testing.assert_allclose(rgb.std(axis=0), sigma, atol=4 * sigma / np.sqrt(2 * n) * 1.1)


RT_VIEWPORT = """<?xml version="1.0"?>
<project name="T" width="8" height="8">
 <assets>
  <viewports><viewport name="half"><SIZE width="0.5" height="1.0"/></viewport></viewports>
  <materialLibs><materialLib filename="lib.mlib"/></materialLibs>
 </assets>
 <pipelines><pipeline name="main">
  <pass class="quad" name="fill">
   <viewport name="half"/>
   <renderTarget name="rt" fromLibrary="L"/>
   <material name="show" fromLibrary="L"/>
  </pass>
  <pass class="quad" name="show"><texture name="colour" fromLibrary="L"/></pass>
 </pipeline></pipelines>
</project>"""


def test_a_render_target_drawn_through_a_viewport_takes_the_viewports_size(write_files, runtime_factory):
    """A pass with a 16x16 render target drawn through a viewport half the 8x8 window wide: as Nau3D's
    Pass::prepare resizes the target to the viewport's absolute size, the target is 4x8 and all red;
    the unused SIZE is a located warning at the <viewport> tag."""
    mlib = """
 <renderTargets><renderTarget name="rt"><SIZE width="16" height="16"/><CLEAR_VALUES r="0" g="0" b="1" a="1"/>
  <colors><color name="colour" internalFormat="RGBA"/></colors></renderTarget></renderTargets>""" + \
        show_material("red.frag", "none", "").replace('<textures><texture name="none" UNIT="0">', "<!--").replace(
            "</texture></textures>", "-->")
    root = quad_project(write_files, mlib, (8, 8), {"red.frag": "#version 330\nout vec4 c;\n"
                                                                "void main() { c = vec4(1, 0, 0, 1); }\n"})
    (root / "p.xml").write_text(RT_VIEWPORT)
    project = nauscat.load(str(root / "p.xml"))
    (w,) = [d for d in project.warnings if "takes the viewport's size" in d.message]
    assert "viewport 'half'" in w.message and "Pass::prepare" in w.message and w.location.line_col == (9, 5)
    rt = runtime_factory(project)
    colour = rt.render().read("L::colour")[..., :3]
    assert colour.shape == (8, 4, 3) and (colour == (255, 0, 0)).all()


DEPTH_PROJECT = """<?xml version="1.0"?>
<project name="T" width="4" height="4">
 <assets><materialLibs><materialLib filename="lib.mlib"/></materialLibs></assets>
 <pipelines><pipeline name="main">
  <pass class="quad" name="fill"><renderTarget name="rt" fromLibrary="L"/><material name="show" fromLibrary="L"/></pass>
  <pass class="quad" name="show"><texture name="depth" fromLibrary="L"/></pass>
 </pipeline></pipelines>
</project>"""


def test_a_depth_texture_samples_as_luminance_as_in_nau3d(write_files, runtime_factory):
    """Nau3D's context is a compatibility profile, where a depth texture samples as (d, d, d, 1)
    (DEPTH_TEXTURE_MODE LUMINANCE); its depthbuffer project shows its depth grey that way. A quad at
    z = 0 (NDC) writes depth 0.5: shown, every channel is 128, not (128, 0, 0)."""
    mlib = """
 <renderTargets><renderTarget name="rt"><SIZE width="4" height="4"/>
  <colors><color name="colour" internalFormat="RGBA"/></colors><depth name="depth" internalFormat="DEPTH_COMPONENT24"/>
 </renderTarget></renderTargets>""" + show_material("red.frag", "none", "").replace(
        '<textures><texture name="none" UNIT="0">', "<!--").replace("</texture></textures>", "-->")
    root = quad_project(write_files, mlib, (4, 4), {"red.frag": "#version 330\nout vec4 c;\n"
                                                                "void main() { c = vec4(1, 0, 0, 1); }\n"})
    (root / "p.xml").write_text(DEPTH_PROJECT)
    out = runtime_factory(nauscat.load(str(root / "p.xml"))).render().read()[..., :3].astype(int)
    assert np.abs(out - 128).max() <= 1, out[..., 0]
