"""GPU data and compute: uniform blocks fed by valueof (the program's std140 layout), compute passes,
buffers (SSBOs, atomic counters, group counts read from a buffer), image load/store, pre/postProcess,
the script buffer API and the memory limit on buffer sizes. Real renders on llvmpipe, small sizes,
answers known in advance."""
from __future__ import annotations

import struct

import numpy as np
import pytest

import nauscat
from nauscat.errors import LoadError, ShaderError
from nauscat.render.scripting.scripts import ScriptAPI

VS = """#version 430
in vec4 position;
uniform float shrink;
void main() { gl_Position = vec4(position.xy * (shrink == 0.0 ? 1.0 : shrink), 0.0, 1.0); }
"""


def project(write_files, passes: str, lib: str, files: dict[str, str], attributes: str = "", size: int = 16,
            assets: str = ""):
    """A project of `passes` over library L (`lib` is the library's body), shaders in `files`."""
    return write_files({
        "p.xml": f"""<?xml version="1.0"?>
<project name="C" width="{size}" height="{size}">
 <assets>
  <attributes>{attributes}</attributes>{assets}
  <materialLibs><materialLib filename="lib.mlib"/></materialLibs>
 </assets>
 <pipelines><pipeline name="main">{passes}</pipeline></pipelines>
</project>""",
        "lib.mlib": f'<?xml version="1.0"?>\n<materialLib name="L">{lib}</materialLib>',
        "q.vert": VS, **files}) / "p.xml"


# ----------------------------------------------------------------------------------- uniform blocks
PROBE_BLOCK = """layout(std140) uniform Probe {
    float f;        // std140: 0
    mat3 n;         // 16: three columns, each padded to 16 bytes
    vec3 v;         // 64
    float after_v;  // 76: packed into v's padding
    vec2 w;         // 80
    int k;          // 88
    vec4 c;         // 96
    float unfed;    // 112: no valueof feeds it
};"""
PROBE_FS = f"""#version 430
{PROBE_BLOCK}
layout(std430, binding = 0) buffer Out {{ float o[]; }};
uniform int slot;
out vec4 colour;
void main() {{
    if (gl_FragCoord.x < 1.0 && gl_FragCoord.y < 1.0) {{
        int b = slot * 32;
        o[b] = f;
        for (int c = 0; c < 3; ++c) for (int r = 0; r < 3; ++r) o[b + 1 + 3 * c + r] = n[c][r];
        o[b + 10] = v.x; o[b + 11] = v.y; o[b + 12] = v.z; o[b + 13] = after_v;
        o[b + 14] = w.x; o[b + 15] = w.y; o[b + 16] = float(k);
        o[b + 17] = c.x; o[b + 18] = c.y; o[b + 19] = c.z; o[b + 20] = c.w; o[b + 21] = unfed;
    }}
    colour = vec4(f);
}}
"""
# the same block read in a second program, from its vertex stage too
PROBE_VS = f"""#version 430
{PROBE_BLOCK}
in vec4 position;
out float from_vs;
void main() {{ from_vs = f; gl_Position = vec4(position.xy, 0.0, 1.0); }}
"""
PROBE_FS2 = PROBE_FS.replace("out vec4 colour;", "in float from_vs;\nout vec4 colour;").replace(
    "o[b] = f;", "o[b] = from_vs;")


def probe_material(name: str, shader: str, colour: tuple, slot: int) -> str:
    r, g, b, a = colour
    values = "".join(f'<valueof uniform="{u}" block="Probe" type="RENDERER" component="{c}"/>'
                     for u, c in (("f", "pf"), ("v", "pv"), ("after_v", "pafter"), ("w", "pw"), ("k", "pk")))
    values += ('<valueof uniform="n" block="Probe" type="RENDERER" component="NORMAL"/>'
               '<valueof uniform="c" block="Probe" type="COLOR" component="DIFFUSE"/>'
               f'<valueof uniform="slot" type="RENDERER" component="slot{slot}"/>')
    return (f'<material name="{name}"><color><DIFFUSE r="{r}" g="{g}" b="{b}" a="{a}"/></color>'
            f'<shader name="{shader}"><values>{values}</values></shader>'
            '<buffers><buffer name="out"><TYPE value="SHADER_STORAGE"/><BINDING_POINT value="0"/></buffer></buffers>'
            '</material>')


def test_a_std140_block_with_a_mat3_and_padding_gets_what_valueof_feeds(write_files, runtime_factory):
    """Every member of a block written back by the shader equals what its valueof fed: the mat3's
    columns at the program's matrix stride, a float packed behind a vec3, an int; the member no
    valueof feeds reads zero and is reported once; a second program (block in both stages) sharing
    the block name gets the same binding point and its own material's values."""
    attributes = ('<attribute type="RENDERER" name="pf" data="FLOAT" value="0.25"/>'
                  '<attribute type="RENDERER" name="pv" data="VEC3" x="1" y="2" z="3"/>'
                  '<attribute type="RENDERER" name="pafter" data="FLOAT" value="7.5"/>'
                  '<attribute type="RENDERER" name="pw" data="VEC2" x="-1" y="0.5"/>'
                  '<attribute type="RENDERER" name="pk" data="INT" value="42"/>'
                  '<attribute type="RENDERER" name="slot0" data="INT" value="0"/>'
                  '<attribute type="RENDERER" name="slot1" data="INT" value="1"/>')
    # the camera looks along -x: its view rotation has rows right (0,0,-1), up (0,1,0), back (1,0,0);
    # NORMAL is the inverse transpose of that rotation: the rotation itself, not symmetric
    assets = ('<cameras><camera name="side"><POSITION x="0" y="0" z="0"/><VIEW x="-1" y="0" z="0"/>'
              '<UP x="0" y="1" z="0"/></camera></cameras>')
    passes = ('<pass class="quad" name="one"><camera name="side"/><material name="m1" fromLibrary="L"/></pass>'
              '<pass class="quad" name="two"><camera name="side"/><COLOR_CLEAR value="false"/>'
              '<material name="m2" fromLibrary="L"/></pass>')
    lib = ('<buffers><buffer name="out"><SIZE value="256"/></buffer></buffers>'
           '<shaders><shader name="probe" vs="q.vert" ps="probe.frag"/>'
           '<shader name="probe2" vs="probe2.vert" ps="probe2.frag"/></shaders>'
           f'<materials>{probe_material("m1", "probe", (0.1, 0.2, 0.3, 0.4), 0)}'
           f'{probe_material("m2", "probe2", (0.5, 0.6, 0.7, 0.8), 1)}</materials>')
    path = project(write_files, passes, lib, {"probe.frag": PROBE_FS, "probe2.vert": PROBE_VS,
                                              "probe2.frag": PROBE_FS2}, attributes, assets=assets)
    rt = runtime_factory(nauscat.load(str(path)))
    rt.render(3)
    out = np.array(rt.gpu.get("L::out", 0, "FLOAT", 64))
    normal = np.array([[0, 0, -1], [0, 1, 0], [1, 0, 0]], float)  # NORMAL[row][col]
    for slot, colour in ((0, (0.1, 0.2, 0.3, 0.4)), (1, (0.5, 0.6, 0.7, 0.8))):
        o = out[slot * 32:slot * 32 + 22]
        assert o[0] == 0.25
        # GLSL n[c][r] is column c, row r: written column by column
        np.testing.assert_allclose(o[1:10], normal.T.ravel(), atol=1e-6)
        np.testing.assert_array_equal(o[10:14], [1, 2, 3, 7.5])
        np.testing.assert_array_equal(o[14:17], [-1, 0.5, 42])
        np.testing.assert_allclose(o[17:21], colour, atol=1e-7)  # float32 of the decimal colours
        assert o[21] == 0.0
    unfed = [d for d in rt.diagnostics if "member 'unfed'" in d.message]
    assert len(unfed) == 2 and all("keeps zeros" in d.message for d in unfed)  # once per shader, not per frame
    assert all(d.location.path.endswith("lib.mlib") for d in unfed)  # at the valueofs that feed the block
    progs = [rt.resources.programs["L::probe"], rt.resources.programs["L::probe2"]]
    assert progs[0]["Probe"].binding == progs[1]["Probe"].binding  # one binding point per block name
    assert progs[0]["Probe"].size == 128  # std140: 112 + 4, rounded to 16


def test_a_block_member_of_the_wrong_type_is_a_located_error(write_files, runtime_factory):
    lib = ('<buffers><buffer name="out"><SIZE value="256"/></buffer></buffers>'
           '<shaders><shader name="probe" vs="q.vert" ps="probe.frag"/></shaders>'
           '<materials><material name="m"><shader name="probe"><values>'
           '<valueof uniform="n" block="Probe" type="RENDERER" component="VIEW"/>'
           '</values></shader><buffers><buffer name="out"><TYPE value="SHADER_STORAGE"/><BINDING_POINT value="0"/>'
           '</buffer></buffers></material></materials>')
    path = project(write_files, '<pass class="quad" name="q"><material name="m" fromLibrary="L"/></pass>', lib,
                   {"probe.frag": PROBE_FS})
    rt = runtime_factory(nauscat.load(str(path)))
    with pytest.raises(ShaderError) as info:
        rt.render()
    (d,) = info.value.diagnostics
    assert "member 'n' of uniform block 'Probe' is declared mat3" in d.message and "MAT4" in d.message
    assert d.location.path.endswith("lib.mlib") and d.location.line_col[0] == 2


# ----------------------------------------------------------------------------------- compute + images
GRADIENT_CS = """#version 430
layout(local_size_x = 4, local_size_y = 4) in;
uniform writeonly image2D img;
void main() {
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    imageStore(img, p, vec4(float(p.x) / 15.0, float(p.y) / 15.0, 0.5, 1.0));
}
"""
IMAGE_LIB = """
 <textures><texture name="tex"><WIDTH value="16"/><HEIGHT value="16"/><INTERNAL_FORMAT value="RGBA8"/></texture>
 </textures>
 <shaders><shader name="gradient" cs="gradient.comp"/></shaders>
 <materials><material name="gradient">
  <shader name="gradient"><values><valueof uniform="img" type="IMAGE_TEXTURE" id="3" component="UNIT"/></values>
  </shader>
  <imageTextures><imageTexture UNIT="3" texture="tex"><ACCESS value="WRITE_ONLY"/></imageTexture></imageTextures>
 </material></materials>"""


def test_a_compute_pass_writes_an_image_that_a_quad_shows(write_files, runtime_factory):
    passes = ('<pass class="compute" name="fill"><material name="gradient" fromLibrary="L" dimX="4" dimY="4"/></pass>'
              '<pass class="quad" name="show"><texture name="tex" fromLibrary="L"/></pass>')
    project_ = nauscat.load(str(project(write_files, passes, IMAGE_LIB, {"gradient.comp": GRADIENT_CS})))
    assert not project_.warnings
    plan = nauscat.make_plan(project_)
    assert [pp.live for pp in plan.passes] == [True, True] and plan.passes[0].writes == ["L::tex"]
    rt = runtime_factory(project_, size=(16, 16))
    image = rt.render().read()[::-1].astype(int)  # bottom row first: texel (x, y) at image[y, x]
    x, y = np.meshgrid(np.arange(16), np.arange(16))
    # RGBA8 stores round(255 * value); the quad samples texel centres exactly (16x16 onto 16x16)
    assert np.abs(image[..., 0] - np.round(255 * x / 15)).max() <= 1
    assert np.abs(image[..., 1] - np.round(255 * y / 15)).max() <= 1
    assert np.abs(image[..., 2] - 128).max() <= 1 and (image[..., 3] == 255).all()
    assert not rt.diagnostics


def test_a_compute_pass_needs_a_compute_shader_and_a_quad_cannot_run_one(write_files, runtime_factory):
    lib = IMAGE_LIB.replace('<shaders>', '<shaders><shader name="flat" vs="q.vert" ps="flat.frag"/>').replace(
        '</materials>', '<material name="flat"><shader name="flat"/></material></materials>')
    files = {"gradient.comp": GRADIENT_CS, "flat.frag": "#version 430\nout vec4 c;\nvoid main() { c = vec4(1); }\n"}
    bad = '<pass class="compute" name="c"><material name="flat" fromLibrary="L" dimX="1"/></pass>'
    with pytest.raises(LoadError) as info:
        nauscat.load(str(project(write_files, bad, lib, files)))
    (d,) = info.value.errors
    assert "needs a material whose shader is a compute shader" in d.message and d.location.path.endswith("p.xml")
    quad = '<pass class="quad" name="q"><material name="gradient" fromLibrary="L"/></pass>'
    rt = runtime_factory(nauscat.load(str(project(write_files, quad, lib, files))))
    with pytest.raises(ShaderError, match="is a compute shader"):
        rt.render()
    missing = '<pass class="compute" name="c"><material name="gradient" fromLibrary="L"/></pass>'
    with pytest.raises(LoadError, match="needs dimX="):
        nauscat.load(str(project(write_files, missing, lib, files)))


# ----------------------------------------------------------------------------------- buffers
SQUARES_CS = """#version 430
layout(local_size_x = 8) in;
layout(std430, binding = 2) buffer Data { uint v[]; };
uniform uint scale;
void main() { uint i = gl_GlobalInvocationID.x; v[i] = i * i * scale; }
"""
SQUARES_SCRIPT = """
def before():
    setBuffer("L::data", 124, "UINT", 999)       # the last element: overwritten by the pass
    setAttr("RENDERER", "CURRENT", "scale", 0, getBuffer("L::factor", 4, "UINT"))

def after():
    setAttr("RENDERER", "CURRENT", "seen", 0, getBuffer("L::data", 5 * 4, "UINT"))
"""


def test_a_buffer_filled_by_a_compute_pass_reads_back(write_files, runtime_factory):
    """v[i] = i² · scale over 32 elements (4 groups of 8); scale comes from another buffer's initial
    content (a text file following its structure), read by a preScript with getBuffer."""
    attributes = ('<attribute type="RENDERER" name="scale" data="UINT" value="0"/>'
                  '<attribute type="RENDERER" name="seen" data="UINT" value="0"/>')
    passes = ('<pass class="compute" name="squares"><preScript file="s.py" script="before"/>'
              '<postScript file="s.py" script="after"/>'
              '<material name="squares" fromLibrary="L" dimX="4"/></pass>')
    lib = ('<buffers><buffer name="data"><DIM x="32" y="1" z="1"/><structure><field value="UINT"/></structure>'
           '</buffer><buffer name="factor"><SIZE value="8"/><structure><field value="UINT"/></structure>'
           '<file name="factor.txt"/></buffer></buffers>'
           '<shaders><shader name="squares" cs="squares.comp"/></shaders>'
           '<materials><material name="squares"><shader name="squares"><values>'
           '<valueof uniform="scale" type="RENDERER" component="scale"/></values></shader>'
           '<buffers><buffer name="data"><TYPE value="SHADER_STORAGE"/><BINDING_POINT value="2"/></buffer></buffers>'
           '</material></materials>')
    path = project(write_files, passes, lib, {"squares.comp": SQUARES_CS, "s.py": SQUARES_SCRIPT,
                                              "factor.txt": "7 3\n"}, attributes)
    loaded = nauscat.load(str(path))
    assert loaded.libraries["L"].buffers["data"].size == 128  # DIM 32 x one UINT
    rt = runtime_factory(loaded, allow_scripts=True, keep=("L::data",))
    rt.render()
    expected = [3 * i * i for i in range(32)]
    assert rt.renderer_values["seen"] == 3 * 25
    assert ScriptAPI(rt).getBuffer("L::data", 0, "UINT", 32) == expected
    raw = np.frombuffer(rt.gpu.read_bytes("L::data"), np.uint32)  # the SSBO itself
    np.testing.assert_array_equal(raw, expected)
    assert ScriptAPI(rt).getBuffer("L::factor", 0, "UIVEC2") == [7, 3]


ATOMIC_FS = """#version 430
layout(binding = 1, offset = 0) uniform atomic_uint all_fragments;
layout(binding = 1, offset = 4) uniform atomic_uint left_half;
out vec4 colour;
void main() {
    atomicCounterIncrement(all_fragments);
    if (gl_FragCoord.x < 16.0) atomicCounterIncrement(left_half);
    colour = vec4(1.0);
}
"""


@pytest.mark.parametrize("clear,frames", [("BY_FRAME", 3), ("NEVER", 3)])
def test_an_atomic_counter_counts_the_fragments_of_a_known_quad(write_files, runtime_factory, clear, frames):
    """The quad scaled by 0.5 covers NDC [-0.5, 0.5]², pixels 8..23 of a 32x32 viewport: 16 x 16 = 256
    fragment centres, 128 of them with x < 16. CLEAR BY_FRAME zeroes the counters every frame."""
    attributes = '<attribute type="RENDERER" name="half" data="FLOAT" value="0.5"/>'
    passes = '<pass class="quad" name="count"><material name="count" fromLibrary="L"/></pass>'
    lib = (f'<buffers><buffer name="counters"><SIZE value="16"/><CLEAR value="{clear}"/></buffer></buffers>'
           '<shaders><shader name="count" vs="q.vert" ps="count.frag"/></shaders>'
           '<materials><material name="count"><shader name="count"><values>'
           '<valueof uniform="shrink" type="RENDERER" component="half"/></values></shader>'
           '<buffers><buffer name="counters"><TYPE value="ATOMIC_COUNTER"/><BINDING_POINT value="1"/></buffer>'
           '</buffers></material></materials>')
    rt = runtime_factory(nauscat.load(str(project(write_files, passes, lib, {"count.frag": ATOMIC_FS},
                                                  attributes, size=32))))
    rt.render(frames)
    per_frame = 1 if clear == "BY_FRAME" else frames
    assert rt.gpu.get("L::counters", 0, "UINT", 2) == [256 * per_frame, 128 * per_frame]
    assert int((rt.read()[..., 0] == 255).sum()) == 256  # and the quad is where the count says
    assert not rt.diagnostics


GROUPS_CS = """#version 430
layout(local_size_x = 1) in;
layout(std430, binding = 0) buffer Groups { uint g[]; };
void main() { g[2] = 3u; g[3] = 2u; }
"""
COUNT_CS = """#version 430
layout(local_size_x = 2, local_size_y = 1) in;
layout(binding = 0, offset = 0) uniform atomic_uint invocations;
layout(std430, binding = 1) buffer Seen { uint seen[]; };
void main() {
    atomicCounterIncrement(invocations);
    seen[gl_GlobalInvocationID.y * 6u + gl_GlobalInvocationID.x] = 1u;
}
"""


def test_group_counts_are_read_from_a_buffer(write_files, runtime_factory):
    """The first pass writes 3 and 2 at byte offsets 8 and 12; the second dispatches 3 x 2 x 1 groups of
    2 invocations read from there: 12 invocations, each of the 6 x 2 ids once; DIM_X/DIM_Y are the
    pass attributes scripts and valueofs see."""
    passes = ('<pass class="compute" name="plan"><material name="plan" fromLibrary="L" dimX="1"/></pass>'
              '<pass class="compute" name="work"><material name="work" fromLibrary="L" bufferX="L::groups" '
              'offsetX="8" bufferY="L::groups" offsetY="12" dimZ="1"/></pass>')
    lib = ('<buffers><buffer name="groups"><SIZE value="16"/></buffer><buffer name="count"><SIZE value="4"/>'
           '</buffer><buffer name="seen"><SIZE value="64"/></buffer></buffers>'
           '<shaders><shader name="plan" cs="plan.comp"/><shader name="work" cs="work.comp"/></shaders>'
           '<materials><material name="plan"><shader name="plan"/><buffers><buffer name="groups">'
           '<TYPE value="SHADER_STORAGE"/><BINDING_POINT value="0"/></buffer></buffers></material>'
           '<material name="work"><shader name="work"/><buffers>'
           '<buffer name="count"><TYPE value="ATOMIC_COUNTER"/><BINDING_POINT value="0"/></buffer>'
           '<buffer name="seen"><TYPE value="SHADER_STORAGE"/><BINDING_POINT value="1"/></buffer></buffers>'
           '</material></materials>')
    loaded = nauscat.load(str(project(write_files, passes, lib, {"plan.comp": GROUPS_CS, "work.comp": COUNT_CS})))
    rt = runtime_factory(loaded, keep=("L::count", "L::seen"))
    rt.render()
    assert rt.gpu.get("L::count", 0, "UINT") == 12
    assert rt.gpu.get("L::seen", 0, "UINT", 16) == [1] * 12 + [0] * 4
    values = rt.pass_values["main#work"]
    assert (values["DIM_X"], values["DIM_Y"], values["DIM_Z"]) == (3, 2, 1)
    assert loaded.pipeline.passes[1].values["DIM_X"] == 1  # the model keeps its default; the runtime's copy moved


# ----------------------------------------------------------------------------------- pre/postProcess
ONES_CS = """#version 430
layout(local_size_x = 4, local_size_y = 4) in;
uniform writeonly image2D img;
layout(std430, binding = 0) buffer Acc { uint acc[]; };
void main() {
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    imageStore(img, p, vec4((p.x + p.y) % 2 == 0 ? 1.0 : 0.0));  // a checkerboard
    acc[p.y * 8 + p.x] += 1u;
}
"""


def test_pre_and_post_process_clear_and_mipmap_around_a_pass(write_files, runtime_factory):
    """fill: its preProcess clears buffer acc, so acc is 1 after any number of frames (3 without);
    the checkerboard it stores is mipmapped after it (level 1: every texel half on, 127/128 in 8 bits);
    show: displays the image, then its postProcess clears level 0 only."""
    def passes(pre_buffer: bool) -> str:
        pre = '<preProcess><buffer name="acc" fromLibrary="L" CLEAR="true"/></preProcess>' if pre_buffer else ""
        return (f'<pass class="compute" name="fill">{pre}<postProcess><texture name="tex" fromLibrary="L" '
                'MIPMAP="true"/></postProcess><material name="fill" fromLibrary="L" dimX="2" dimY="2"/></pass>'
                '<pass class="quad" name="show"><postProcess><texture name="tex" fromLibrary="L" CLEAR_LEVEL="0"/>'
                '</postProcess><texture name="tex" fromLibrary="L"/></pass>')
    lib = ('<textures><texture name="tex"><WIDTH value="8"/><HEIGHT value="8"/><INTERNAL_FORMAT value="RGBA8"/>'
           '<MIPMAP value="true"/></texture></textures>'
           '<buffers><buffer name="acc"><SIZE value="256"/></buffer></buffers>'
           '<shaders><shader name="fill" cs="fill.comp"/></shaders>'
           '<materials><material name="fill"><shader name="fill"><values>'
           '<valueof uniform="img" type="IMAGE_TEXTURE" id="0" component="UNIT"/></values></shader>'
           '<imageTextures><imageTexture UNIT="0" texture="tex"><ACCESS value="WRITE_ONLY"/></imageTexture>'
           '</imageTextures><buffers><buffer name="acc"><TYPE value="SHADER_STORAGE"/><BINDING_POINT value="0"/>'
           '</buffer></buffers></material></materials>')
    for pre_buffer, expected_acc in ((True, 1), (False, 3)):
        path = project(write_files, passes(pre_buffer), lib, {"fill.comp": ONES_CS}, size=8)
        rt = runtime_factory(nauscat.load(str(path)), keep=("L::acc",))
        rt.render(3)
        assert rt.gpu.get("L::acc", 0, "UINT", 64) == [expected_acc] * 64
        shown = rt.read()[::-1, :, 0].astype(int)  # the checkerboard, shown before the clear
        x, y = np.meshgrid(np.arange(8), np.arange(8))
        np.testing.assert_array_equal(shown, np.where((x + y) % 2 == 0, 255, 0))
        tex = rt.resources.texture("L::tex", None)
        assert not np.frombuffer(tex.read(level=0), np.uint8).any()  # level 0 cleared after show
        level1 = np.frombuffer(tex.read(level=1), np.uint8).reshape(4, 4, 4)
        assert np.isin(level1, (127, 128)).all()  # mipmapped after fill, untouched by CLEAR_LEVEL 0


# ----------------------------------------------------------------------------------- limits and errors
def test_a_huge_buffer_size_is_refused_before_allocation_and_located(write_files, runtime_factory):
    passes = '<pass class="compute" name="c"><material name="squares" fromLibrary="L" dimX="1"/></pass>'
    lib = ('<buffers>\n<buffer name="data"><SIZE value="1099511627776"/></buffer></buffers>'
           '<shaders><shader name="squares" cs="squares.comp"/></shaders>'
           '<materials><material name="squares"><shader name="squares"/><buffers><buffer name="data">'
           '<TYPE value="SHADER_STORAGE"/><BINDING_POINT value="2"/></buffer></buffers></material></materials>')
    path = project(write_files, passes, lib, {"squares.comp": SQUARES_CS})
    rt = runtime_factory(nauscat.load(str(path)), max_memory=64 * 2 ** 20)
    with pytest.raises(LoadError) as info:
        rt.render()
    (d,) = info.value.diagnostics
    assert "buffer 'L::data' (SIZE 1099511627776 bytes)" in d.message and "nothing was allocated" in d.message
    assert d.location.path.endswith("lib.mlib") and d.location.line_col[0] == 3  # at <buffer name="data">
    assert rt.gpu.buffers == {}


def test_buffer_declarations_are_checked_where_they_are_written(write_files):
    lib = ('<buffers><buffer name="a"><DIM x="4" y="1" z="1"/></buffer>'
           '<buffer name="b"><structure><field value="FLAOT"/></structure></buffer>'
           '<buffer name="c"><SIZE value="4"/></buffer></buffers>'
           '<materials><material name="m"><buffers><buffer name="c"><TYPE value="SHADER_STORAGE"/></buffer>'
           '<buffer name="nope"><BINDING_POINT value="1"/></buffer></buffers></material></materials>')
    with pytest.raises(LoadError) as info:
        nauscat.load(str(project(write_files, '<pass class="quad" name="q"><texture name="x" fromLibrary="L"/>'
                                                '</pass>', lib, {})))
    messages = [d.message for d in info.value.errors]
    assert any("gives <DIM> but no <structure>" in t for t in messages)
    assert any("buffer field type 'FLAOT' is not allowed (did you mean 'FLOAT'?)" in t for t in messages)
    assert any("needs a <BINDING_POINT value=N/>" in t for t in messages)
    assert any("buffer 'L::nope' is not defined" in t for t in messages)
    assert all(d.location.line_col[0] >= 1 for d in info.value.errors)


def test_a_storage_block_without_a_buffer_is_reported(write_files, runtime_factory):
    passes = '<pass class="compute" name="c"><material name="squares" fromLibrary="L" dimX="1"/></pass>'
    lib = ('<buffers><buffer name="other"><SIZE value="16"/></buffer></buffers>'
           '<shaders><shader name="squares" cs="squares.comp"/></shaders>'
           '<materials><material name="squares"><shader name="squares"/><buffers><buffer name="other">'
           '<TYPE value="SHADER_STORAGE"/><BINDING_POINT value="5"/></buffer></buffers></material></materials>')
    rt = runtime_factory(nauscat.load(str(project(write_files, passes, lib, {"squares.comp": SQUARES_CS}))),
                         keep=("L::other",))
    rt.render()
    text = "\n".join(d.message for d in rt.diagnostics)
    assert "storage block 'Data' (binding 2) of shader 'L::squares' has no buffer" in text
    assert "binds buffer 'L::other' as SHADER_STORAGE at binding 5, which shader 'L::squares' does not use" in text
    assert "uniform 'scale' of shader 'L::squares' is fed by no <valueof>" in text


def test_save_texture_and_buffer_write_into_the_project_folder(write_files, runtime_factory, tmp_path):
    passes = ('<pass class="compute" name="fill"><postScript file="s.py" script="save"/>'
              '<material name="gradient" fromLibrary="L" dimX="4" dimY="4"/></pass>')
    script = ("def save():\n    global saved\n    saved = (saveTexture('L::tex'), saveBuffer('L::b'))\n"
              "    setBuffer('L::b', 0, 'VEC2', [1.5, -2, 3, 4])\n")
    lib = IMAGE_LIB.replace("<shaders>", '<buffers><buffer name="b"><SIZE value="16"/><structure>'
                                         '<field value="FLOAT"/><field value="FLOAT"/></structure></buffer>'
                                         '</buffers><shaders>')
    path = project(write_files, passes, lib, {"gradient.comp": GRADIENT_CS, "s.py": script})
    rt = runtime_factory(nauscat.load(str(path)), allow_scripts=True, keep=("L::tex",))
    rt.render()
    from PIL import Image

    png = np.asarray(Image.open(tmp_path / "L_tex.0.png"))
    assert png.shape == (16, 16, 4) and png[-1, 15, 0] == 255 and png[0, 0, 1] == 255  # top row first: y = 15
    assert (tmp_path / "L_b.0.txt").read_text() == "0 0\n0 0\n"  # saved before setBuffer wrote it
    assert rt.gpu.get("L::b", 0, "VEC2", 2) == [[1.5, -2.0], [3.0, 4.0]]
    with pytest.raises(Exception, match="takes 2 value"):
        ScriptAPI(rt).setBuffer("L::b", 0, "VEC2", [1.0, 2.0, 3.0])
    assert struct.calcsize("<4f") == rt.gpu.buffers["L::b"].size
    # a folder the user names (Runtime.save_folder) instead of the project's; names never make paths
    (tmp_path / "saved").mkdir()
    rt.save_folder = str(tmp_path / "saved")
    assert ScriptAPI(rt).saveBuffer("L::b") == str(tmp_path / "saved" / "L_b.1.txt")
    assert (tmp_path / "saved" / "L_b.1.txt").read_text() == "1.5 -2\n3 4\n"
    with pytest.raises(Exception, match="no texture '../p.xml'"):
        ScriptAPI(rt).saveTexture("../p.xml")


def test_hostile_group_counts_are_located_errors(write_files, runtime_factory):
    """More work groups than GL allows, and a group count read past its buffer's end, are errors at
    the pass, before anything is dispatched."""
    lib = ('<buffers><buffer name="data"><SIZE value="128"/></buffer><buffer name="small"><SIZE value="4"/>'
           '</buffer></buffers><shaders><shader name="squares" cs="squares.comp"/></shaders>'
           '<materials><material name="squares"><shader name="squares"/><buffers><buffer name="data">'
           '<TYPE value="SHADER_STORAGE"/><BINDING_POINT value="2"/></buffer></buffers></material></materials>')
    for material, message in (('dimX="70000"', "DIM_X = 70000 work groups, more than this OpenGL allows (65535)"),
                              ('bufferX="L::small" offsetX="4"', "DIM_X from buffer 'L::small' is 4 bytes")):
        passes = f'<pass class="compute" name="c"><material name="squares" fromLibrary="L" {material}/></pass>'
        path = project(write_files, passes, lib, {"squares.comp": SQUARES_CS})
        rt = runtime_factory(nauscat.load(str(path)), keep=("L::data",))
        with pytest.raises(LoadError) as info:
            rt.render()
        (d,) = info.value.diagnostics
        assert message in d.message and d.location.path.endswith("p.xml"), d.message


def test_a_text_data_file_fills_a_buffer_field_by_field(write_files, runtime_factory):
    """A <structure> of (FLOAT, INT) read from text: numbers alternate between the two; what is not
    in the file stays zero; numbers beyond SIZE are reported."""
    lib = ('<buffers><buffer name="b"><DIM x="3" y="1" z="1"/><structure><field value="FLOAT"/>'
           '<field value="INT"/></structure><file name="b.txt"/></buffer></buffers>')
    for text, expected, warned in (("0.5 7\n-2 9\n", [0.5, 7, -2.0, 9, 0.0, 0], False),
                                   ("1 2 3 4 5 6 7 8", [1.0, 2, 3.0, 4, 5.0, 6], True)):
        path = project(write_files, '<pass class="quad" name="q"><texture name="t" fromLibrary="L"/></pass>',
                       lib.replace("</buffers>", "</buffers><textures><texture name=\"t\"><WIDTH value=\"1\"/>"
                                                 "<HEIGHT value=\"1\"/></texture></textures>"), {"b.txt": text})
        rt = runtime_factory(nauscat.load(str(path)))
        data = rt.gpu.read_bytes("L::b")
        assert list(struct.unpack("<fififi", data)) == expected  # 3 elements of 8 bytes
        assert any("holds more numbers" in d.message for d in rt.diagnostics) == warned


UNIFORM_BUFFER_CS = """#version 430
layout(local_size_x = 1) in;
layout(std140, binding = 3) uniform Given { vec4 g; };
layout(std430, binding = 0) buffer Out { float o[]; };
uniform uint size_of_out;
uniform int point;
void main() { o[0] = g.x + g.y + g.z + g.w; o[1] = float(size_of_out); o[2] = float(point); }
"""


def test_a_uniform_buffer_bound_by_a_material_and_buffer_valueofs(write_files, runtime_factory):
    """A buffer bound as TYPE UNIFORM feeds a block the program declares at binding 3 (no valueof
    feeds it, so it is not reported); BUFFER SIZE and BUFFER_BINDING BINDING_POINT valueofs give the
    buffer's size and the binding point of the material's buffer at id 0."""
    passes = '<pass class="compute" name="c"><material name="m" fromLibrary="L" dimX="1"/></pass>'
    lib = ('<buffers><buffer name="given"><SIZE value="16"/><structure><field value="VEC4"/></structure>'
           '<file name="given.txt"/></buffer><buffer name="out"><SIZE value="64"/></buffer></buffers>'
           '<shaders><shader name="s" cs="u.comp"/></shaders>'
           '<materials><material name="m"><shader name="s"><values>'
           '<valueof uniform="size_of_out" type="BUFFER" context="L::out" component="SIZE"/>'
           '<valueof uniform="point" type="BUFFER_BINDING" id="0" component="BINDING_POINT"/>'
           '</values></shader><buffers>'
           '<buffer name="given"><TYPE value="UNIFORM"/><BINDING_POINT value="3"/></buffer>'
           '<buffer name="out"><TYPE value="SHADER_STORAGE"/><BINDING_POINT value="0"/></buffer>'
           '</buffers></material></materials>')
    path = project(write_files, passes, lib, {"u.comp": UNIFORM_BUFFER_CS, "given.txt": "1 2 3 4.5"})
    rt = runtime_factory(nauscat.load(str(path)), keep=("L::out",))
    rt.render()
    assert rt.gpu.get("L::out", 0, "FLOAT", 3) == [10.5, 64.0, 0.0]
    ScriptAPI(rt).setBuffer("L::given", 0, "VEC4", [0.25, 0, 0, 0])  # a script changes the block's buffer
    rt.render()
    assert rt.gpu.get("L::out", 0, "FLOAT") == 0.25
    assert not rt.diagnostics
