"""The build stage for material libraries (`.mlib`, nau3d-format.md §5): render targets, textures,
states, shaders and materials with their `<valueof>` bindings. Sections are read in Nau3D's fixed
order whatever the file's order, so a material may name a texture defined below it."""
from __future__ import annotations

import os

from .. import model as m
from ..registry import COLOUR_FORMATS, DEPTH_FORMATS, ELEMENT_SIZES
from ...limits import MAX_SIDE
from ..xmlread import Node
from .context import Context, suggest, valid
from .materials import load_material
from .paths import resolve_path

MLIB_SECTIONS = ("renderTargets", "textures", "states", "shaders", "buffers", "arraysOfTextures", "materials")
STAGES = ("vs", "tc", "te", "gs", "ps", "cs", "ts", "ms")


def load_mlib(ctx: Context, path: str, builtin: bool = False) -> m.MaterialLib | None:
    root = ctx.read_root(path, "built-in library" if builtin else "material library")
    if root is None:
        return None
    if root.tag.lower() == "physicslib":
        ctx.err("physics libraries (.plib) need Nau3D's Bullet or PhysX plugins, which nauscat does not have",
                root.loc)
        return None
    if root.tag.lower() != "materiallib":
        ctx.err(f"a material library's root element is <materialLib>, found <{root.tag}>", root.loc)
        return None
    ctx.check_attrs(root, required=("name",))
    name = m.DEFAULT_LIB if builtin else root.get("name", "")
    lib = ctx.libraries.get(name)
    if lib is None:
        lib = ctx.libraries[name] = m.MaterialLib(name, path)
    read_sections(ctx, root, lib, os.path.dirname(path))
    return lib


def read_sections(ctx: Context, root: Node, lib: m.MaterialLib, base: str) -> None:
    """A library's sections, in Nau3D's order: render targets, textures, states, shaders, buffers,
    arrays of textures, then materials (which name the others)."""
    for child in root.children:
        if child.tag not in MLIB_SECTIONS:
            ctx.unknown_child(child, root, MLIB_SECTIONS)
    for section in root.findall("renderTargets"):
        for c in ctx.items(section, "renderTarget"):
            rt = load_render_target(ctx, c, lib)
            if rt:
                lib.render_targets[rt.name] = rt
    for section in root.findall("textures"):
        for c in section.children:
            if c.tag == "texture":
                tex = load_texture(ctx, c, base)
                if tex:
                    lib.textures[tex.name] = tex
            elif c.tag == "cubeMap":
                tex = load_cube_map(ctx, c, base)
                if tex:
                    lib.textures[tex.name] = tex
            else:
                ctx.unknown_child(c, section, ["texture", "cubeMap"])
    for section in root.findall("states"):
        for c in ctx.items(section, "state"):
            ctx.check_attrs(c, required=("name",))
            st = ctx.new_object(m.StateDef, "STATE", c)
            ctx.read_props(c, ctx.registry["STATE"], st)
            lib.states[st.name] = st
    for section in root.findall("shaders"):
        for c in ctx.items(section, "shader"):
            sh = load_shader(ctx, c, base, lib)
            if sh:
                lib.shaders[sh.name.partition("::")[2]] = sh
    for section in root.findall("buffers"):
        for c in ctx.items(section, "buffer"):
            buf = load_buffer(ctx, c, base, lib)
            if buf:
                lib.buffers[buf.name.partition("::")[2]] = buf
    for section in root.findall("arraysOfTextures"):
        for c in ctx.items(section, "arrayOfTextures"):
            load_array_of_textures(ctx, c, lib)
    for section in root.findall("materials"):
        for c in ctx.items(section, "material"):
            mat = load_material(ctx, c, lib)
            lib.materials[mat.name.partition("::")[2]] = mat


def load_render_target(ctx: Context, c: Node, lib: m.MaterialLib) -> m.RenderTargetDef | None:
    ctx.check_attrs(c, required=("name",), allowed=("size",))
    rt = ctx.new_object(m.RenderTargetDef, "RENDER_TARGET", c)
    ctx.read_props(c, ctx.registry["RENDER_TARGET"], rt, structural=("colors", "depth", "depthStencil"))
    if "size" in c.attrs:
        # nauscat extension: a target that follows the output size (--size), e.g. an HDR buffer
        if c.get("size") != "output":
            ctx.err(f"renderTarget size='{c.get('size')}' is not allowed; valid: output", c.attr_loc("size"))
        elif c.find("SIZE") is not None:
            ctx.err("give either size=\"output\" or a <SIZE/>, not both", c.attr_loc("size"))
        rt.follows_output = True
    elif c.find("SIZE") is None:
        ctx.err(f"render target '{rt.name}' needs a <SIZE width= height=/>", c.loc)
    elif "SIZE" in rt.explicit:
        w, h = rt.values["SIZE"]
        if w <= 0 or h <= 0 or w > MAX_SIDE or h > MAX_SIDE:
            ctx.err(f"render target '{rt.name}' SIZE {w}x{h} is out of range: each side must be in [1, {MAX_SIDE}]",
                    c.loc)
    if not all(-1e30 < v < 1e30 for v in rt.values["CLEAR_VALUES"]):
        ctx.err("CLEAR_VALUES must be finite", c.loc)
    if rt.values["SAMPLES"] > 1:
        ctx.err("multisampled render targets (SAMPLES > 1) are not supported", c.loc, demotable=True)
    for child in c.children:
        if child.tag == "colors":
            _colour_attachments(ctx, child, rt, lib)
        elif child.tag in ("depth", "depthStencil"):
            _depth_attachment(ctx, child, rt, lib)
    if not rt.colors and rt.depth is None:
        ctx.err(f"render target '{rt.name}' has neither <colors> nor <depth>", c.loc)
    return rt


def _colour_attachments(ctx: Context, node: Node, rt: m.RenderTargetDef, lib: m.MaterialLib) -> None:
    for att in node.children:
        if att.tag == "cubemap":
            ctx.err("cube-map render targets are not supported", att.loc, demotable=True)
            continue
        if att.tag != "color":
            ctx.unknown_child(att, node, ["color", "cubemap"])
            continue
        ctx.check_attrs(att, required=("name", "internalFormat"), ignored=("format", "type"))
        fmt = att.get("internalFormat")
        if fmt and fmt not in COLOUR_FORMATS:
            ctx.err(f"colour internalFormat '{fmt}' is not allowed{suggest(fmt, COLOUR_FORMATS)}; "
                    f"{valid(COLOUR_FORMATS)}", att.attr_loc("internalFormat"))
            continue
        if att.get("name") and fmt:
            rt.colors.append(m.Attachment(f"{lib.name}::{att.get('name')}", fmt, att.loc))


def _depth_attachment(ctx: Context, node: Node, rt: m.RenderTargetDef, lib: m.MaterialLib) -> None:
    if rt.depth is not None:
        ctx.err("a render target has at most one depth attachment", node.loc)
        return
    ctx.check_attrs(node, required=("name",), allowed=("internalFormat",), ignored=("noreadandwrite",))
    fmt = node.get("internalFormat", "DEPTH32F_STENCIL8" if node.tag == "depthStencil" else "DEPTH_COMPONENT24")
    if fmt not in DEPTH_FORMATS:
        ctx.err(f"depth internalFormat '{fmt}' is not allowed; {valid(DEPTH_FORMATS)}", node.attr_loc("internalFormat"))
        return
    if node.get("name"):
        rt.depth = m.Attachment(f"{lib.name}::{node.get('name')}", fmt, node.loc)


def load_texture(ctx: Context, c: Node, base: str) -> m.TextureDef | None:
    if c.get("filename"):
        ctx.check_attrs(c, required=("name", "filename"), allowed=("mipmap",))
        tex = ctx.new_object(m.TextureDef, "TEXTURE", c)
        tex.mipmap = bool(ctx.number(c, "mipmap", "bool", False))
        if c.children:
            ctx.warn("a texture read from a file takes no child tags (Nau3D ignores them too)", c.children[0].loc)
        tex.filename = ctx.find_file(base, c.get("filename"), c, "filename", "texture image")
        if tex.filename is None:
            tex.filename, exists = resolve_path(base, c.get("filename"))
            if not exists and ctx.diag.lenient:
                tex.fallback = "lenient"  # the loader has warned; the runtime draws it neutral white
        return tex
    ctx.check_attrs(c, required=("name",))
    tex = ctx.new_object(m.TextureDef, "TEXTURE", c)
    ctx.read_props(c, ctx.registry["TEXTURE"], tex)
    tex.mipmap = bool(tex.values.get("MIPMAP"))
    check_texture_shape(ctx, tex.name, tex.values, c)
    return tex


def check_texture_shape(ctx: Context, name: str, values, c: Node) -> None:
    """An empty texture is 2D, 3D (DEPTH > 1) or an array (LAYERS > 1), each side within bounds."""
    if values["WIDTH"] > MAX_SIDE or values["HEIGHT"] > MAX_SIDE:
        ctx.err(f"texture '{name}' is larger than {MAX_SIDE} on a side", c.loc)
    if values["DEPTH"] > MAX_SIDE or values["LAYERS"] > MAX_SIDE:
        ctx.err(f"texture '{name}' DEPTH / LAYERS is larger than {MAX_SIDE}", c.loc)
    if values["DEPTH"] > 1 and values["LAYERS"] > 1:
        ctx.err(f"texture '{name}' has DEPTH {values['DEPTH']} and LAYERS {values['LAYERS']}: a texture is 3D "
                "(DEPTH) or an array (LAYERS), not both", c.loc)


CUBE_FACES = ("filePosX", "fileNegX", "filePosY", "fileNegY", "filePosZ", "fileNegZ")


def load_cube_map(ctx: Context, c: Node, base: str) -> m.TextureDef | None:
    """<cubeMap name= filePosX= fileNegX= filePosY= fileNegY= filePosZ= fileNegZ= [mipmap=]/>."""
    ctx.check_attrs(c, required=("name",) + CUBE_FACES, allowed=("mipmap",))
    tex = ctx.new_object(m.TextureDef, "TEXTURE", c)
    tex.mipmap = bool(ctx.number(c, "mipmap", "bool", False))
    if c.children:
        ctx.warn("a <cubeMap> takes no child tags (Nau3D ignores them too)", c.children[0].loc)
    faces = []
    for attr in CUBE_FACES:
        if not c.get(attr):
            return None
        path = ctx.find_file(base, c.get(attr), c, attr, "cube-map face image")
        faces.append(path or resolve_path(base, c.get(attr))[0])
    tex.faces = tuple(faces)
    return tex


def load_array_of_textures(ctx: Context, c: Node, lib: m.MaterialLib) -> None:
    """<arrayOfTextures name=T> + TEXTURE_COUNT, WIDTH, HEIGHT, ... child tags: TEXTURE_COUNT empty
    textures Lib::T_0, Lib::T_1, ... (Nau3D's GLArrayOfTextures::build names them so)."""
    ctx.check_attrs(c, required=("name",))
    arr = ctx.new_object(m.Attributed, "ARRAY_OF_TEXTURES", c)
    ctx.read_props(c, ctx.registry["ARRAY_OF_TEXTURES"], arr)
    if not arr.name:
        return
    if arr.values["CREATE_BUFFER"]:
        # Nau3D makes buffer Lib::T of TEXTURE_COUNT 64-bit handles (glGetTextureHandleARB, made resident):
        # the buffer is defined here, so what names it is not also an error, but the handles are not made
        where = c.find("CREATE_BUFFER").loc if c.find("CREATE_BUFFER") is not None else c.loc
        ctx.err(f"array of textures '{arr.name}': CREATE_BUFFER makes a buffer of bindless texture handles, which "
                "needs GL_ARB_bindless_texture: Mesa's llvmpipe, nauscat's reference driver, does not offer that "
                "extension, and nauscat does not make such handles; bind the textures to consecutive units with a "
                "material's <arraysOfTextures><arrayOfTextures name= firstUnit=/> instead"
                + (" (lenient: the buffer holds zeros, not handles)" if ctx.diag.lenient else ""), where,
                demotable=True)
        handles = m.BufferDef(f"{lib.name}::{arr.name}", "BUFFER", ctx.registry["BUFFER"].defaults(), c.loc, [])
        handles.values["SIZE"] = 8 * int(arr.values["TEXTURE_COUNT"])
        lib.buffers.setdefault(arr.name, handles)
    check_texture_shape(ctx, arr.name, arr.values, c)
    names = []
    for k in range(int(arr.values["TEXTURE_COUNT"])):
        values = ctx.registry["TEXTURE"].defaults()
        values.update({a: arr.values[a] for a in ("WIDTH", "HEIGHT", "DEPTH", "LAYERS", "LEVELS", "SAMPLES",
                                                  "INTERNAL_FORMAT", "MIPMAP")})
        tex = m.TextureDef(f"{arr.name}_{k}", "TEXTURE", values, c.loc, list(arr.explicit),
                           mipmap=bool(arr.values["MIPMAP"]))
        lib.textures[tex.name] = tex
        names.append(f"{lib.name}::{tex.name}")
    lib.arrays_of_textures[arr.name] = m.ArrayOfTextures(f"{lib.name}::{arr.name}", names, c.loc)


def load_shader(ctx: Context, c: Node, base: str, lib: m.MaterialLib) -> m.ShaderDef | None:
    ctx.check_attrs(c, required=("name",), allowed=STAGES)
    stages: dict[str, list[str]] = {}
    for stage in STAGES:
        if c.get(stage):
            path = ctx.find_file(base, c.get(stage), c, stage, "shader file")
            stages[stage] = [path or resolve_path(base, c.get(stage))[0]]
    for child in c.children:
        if child.tag not in STAGES:
            ctx.unknown_child(child, c, STAGES)
            continue
        for f in ctx.items(child, "file", check=False):
            ctx.check_attrs(f, required=("name",))
            if f.get("name"):
                path = ctx.find_file(base, f.get("name"), f, "name", "shader file")
                stages.setdefault(child.tag, []).append(path or resolve_path(base, f.get("name"))[0])
    if not any(s in stages for s in ("vs", "cs", "ms")):
        ctx.err(f"shader '{c.get('name')}' needs a vertex shader (vs=), or cs= / ms=", c.loc)
    if "cs" in stages and len(stages) > 1:
        ctx.err("a compute shader (cs=) cannot be mixed with other stages", c.loc)
    for stage in ("ts", "ms"):
        if stage in stages:
            ctx.warn(f"shader '{c.get('name')}': {stage} stages are not supported; a pass that uses this shader will "
                     "be refused", c.attr_loc(stage))
    return m.ShaderDef(f"{lib.name}::{c.get('name')}", stages, c.loc)


def load_buffer(ctx: Context, c: Node, base: str, lib: m.MaterialLib) -> m.BufferDef | None:
    """`<buffer name=>`: SIZE in bytes, or DIM elements of its `<structure>` (the last of the two in
    the file decides, as Nau3D applies them in order), CLEAR, and a `<file>` of initial content."""
    ctx.check_attrs(c, required=("name",))
    if not c.get("name"):
        return None
    buf = ctx.new_object(m.BufferDef, "BUFFER", c)
    buf.name = f"{lib.name}::{c.get('name')}"
    ctx.read_props(c, ctx.registry["BUFFER"], buf, structural=("structure", "file"))
    for child in c.children:
        if child.tag == "structure":
            ctx.check_attrs(child)
            for f in ctx.items(child, "field", check=False):
                ctx.check_attrs(f, required=("value",))
                dtype = f.get("value")
                if dtype in ELEMENT_SIZES:
                    buf.fields.append(dtype)
                elif dtype is not None:
                    ctx.err(f"buffer field type '{dtype}' is not allowed{suggest(dtype, ELEMENT_SIZES)}; "
                            f"{valid(ELEMENT_SIZES)}", f.attr_loc("value"))
        elif child.tag == "file":
            ctx.check_attrs(child, required=("name",))
            if child.get("name"):
                buf.filename = ctx.find_file(base, child.get("name"), child, "name", "buffer data file")
    struct_size = sum(ELEMENT_SIZES[f] for f in buf.fields)
    buf.values["STRUCT_SIZE"] = struct_size
    sized = [t for t in buf.explicit if t in ("SIZE", "DIM")]
    if sized and sized[-1] == "DIM":
        if not buf.fields:
            ctx.err(f"buffer '{buf.name}' gives <DIM> but no <structure> of fields: its size is DIM x*y*z times the "
                    "structure's size", c.find("DIM").loc)
            return None
        x, y, z = buf.values["DIM"]
        buf.values["SIZE"] = x * y * z * struct_size
        if "SIZE" in sized:
            ctx.warn(f"buffer '{buf.name}' gives both SIZE and DIM: the later one, DIM, sets its size "
                     f"({buf.values['SIZE']} bytes)", c.find("SIZE").loc)
    elif "DIM" in sized:
        ctx.warn(f"buffer '{buf.name}' gives both DIM and SIZE: the later one, SIZE, sets its size "
                 f"({buf.values['SIZE']} bytes)", c.find("DIM").loc)
    if buf.values["SIZE"] <= 0:
        ctx.err(f"buffer '{buf.name}' has no size: give <SIZE value=BYTES/>, or <DIM x= y= z=/> with a <structure>",
                c.loc)
        return None
    return buf
