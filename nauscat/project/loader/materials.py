"""The build stage for a library's `<materials>`: each material (a copy of `__nauDefault`) and what it
binds: colours, textures and arrays of them, image textures, buffers, its state and its shader with
the `<valueof>`s it feeds (nau3d-format.md §4.4)."""
from __future__ import annotations

from .. import model as m
from ..registry import COLOUR_FORMATS, VALUEOF_NEEDS_ID, VALUEOF_TYPES_SUPPORTED
from ..xmlread import Node
from .context import Context, suggest, valid

def load_material(ctx: Context, c: Node, lib: m.MaterialLib) -> m.MaterialDef:
    ctx.check_attrs(c, required=("name",))
    qname = f"{lib.name}::{c.get('name')}"
    default_lib = ctx.libraries.get(m.DEFAULT_LIB)
    base_mat = default_lib.materials.get("__nauDefault") if default_lib else None
    if base_mat is not None:
        mat = base_mat.clone(qname)
    else:
        mat = m.MaterialDef(qname, ctx.registry["COLOR"].defaults(), None, [], [], None, c.loc)
    mat.loc, mat.library = c.loc, lib.name

    handlers = {tag: (lambda node, part=part: part(ctx, node, lib, mat)) for tag, part in MATERIAL_PARTS.items()}
    ctx.dispatch(c, handlers)
    return mat


def _units_fit(ctx: Context, arr, first: int, units: str, loc) -> bool:
    """Whether an array's textures, bound from unit `first` on, fit the 32 units; located error if not."""
    if 0 <= first and first + len(arr.textures) <= 32:
        return True
    prefix = "in units" if units == "texture units" else f"in {units}"
    ctx.err(f"array of textures '{arr.name}' {prefix} {first}..{first + len(arr.textures) - 1} is out of the "
            f"{units} [0, 31]", loc)
    return False


def load_array_binding(ctx: Context, t: Node, lib: m.MaterialLib, mat: m.MaterialDef) -> None:
    """<arrayOfTextures name=T firstUnit=u> [sampler tags]: the array's textures in units u, u+1, ..."""
    ctx.check_attrs(t, required=("name", "firstUnit"), allowed=("fromLibrary",))
    first = ctx.number(t, "firstUnit", "int")
    if first is None or not t.get("name"):
        return
    arr = _find_array(ctx, t, "name", lib)
    if arr is None:
        return
    if not _units_fit(ctx, arr, first, "texture units", t.attr_loc("firstUnit")):
        return
    sampler = m.Attributed("", "TEXTURE_SAMPLER", ctx.registry["TEXTURE_SAMPLER"].defaults(), t.loc)
    ctx.read_props(t, ctx.registry["TEXTURE_SAMPLER"], sampler)
    settings = {k: sampler.values[k] for k in sampler.explicit}
    units = {b.unit for b in mat.textures}
    for k, qname in enumerate(arr.textures):
        if first + k in units:
            ctx.err(f"array of textures '{arr.name}' takes unit {first + k}, which the material's <textures> "
                    "already uses", t.attr_loc("firstUnit"))
            return
    mat.textures = mat.textures + [m.TextureBinding(first + k, qname, settings, t.loc)
                                   for k, qname in enumerate(arr.textures)]
    mat.arrays = mat.arrays + [(first, len(arr.textures))]


def _find_array(ctx: Context, t: Node, attr: str, lib: m.MaterialLib) -> m.ArrayOfTextures | None:
    name = t.get(attr)
    lib_name = t.get("fromLibrary") or (name.partition("::")[0] if "::" in name else lib.name)
    short = name.partition("::")[2] if "::" in name else name
    arr = ctx.libraries.get(lib_name).arrays_of_textures.get(short) if ctx.libraries.get(lib_name) else None
    if arr is None:
        known = sorted(ctx.libraries[lib_name].arrays_of_textures) if lib_name in ctx.libraries else []
        ctx.err(f"array of textures '{lib_name}::{short}' is not defined{suggest(short, known)}; {valid(known)}",
                t.attr_loc(attr))
    return arr


def load_image_array_binding(ctx: Context, t: Node, lib: m.MaterialLib, mat: m.MaterialDef) -> None:
    """<arrayOfImageTexture textureArray=T FIRST_UNIT=u [fromLibrary=]> with IMAGE_TEXTURE child tags
    (ACCESS, LEVEL, INTERNAL_FORMAT, CLEAR): the array's textures bound to image units u, u+1, ... as
    <arrayOfTextures firstUnit=> binds texture units (an ARRAY_OF_IMAGE_TEXTURES valueof gives them)."""
    ctx.check_attrs(t, required=("textureArray", "FIRST_UNIT"), allowed=("fromLibrary",))
    first = ctx.number(t, "FIRST_UNIT", "int")
    holder = m.Attributed("", "IMAGE_TEXTURE", ctx.registry["IMAGE_TEXTURE"].defaults(), t.loc)
    ctx.read_props(t, ctx.registry["IMAGE_TEXTURE"], holder)
    if first is None or not t.get("textureArray"):
        return
    arr = _find_array(ctx, t, "textureArray", lib)
    if arr is None:
        return
    if not _units_fit(ctx, arr, first, "image units", t.attr_loc("FIRST_UNIT")):
        return
    values = {k: holder.values[k] for k in ("ACCESS", "LEVEL", "CLEAR")}
    values["INTERNAL_FORMAT"] = holder.values["INTERNAL_FORMAT"] if "INTERNAL_FORMAT" in holder.explicit else None
    if values["INTERNAL_FORMAT"] is not None and values["INTERNAL_FORMAT"] not in COLOUR_FORMATS:
        ctx.err(f"image format '{values['INTERNAL_FORMAT']}' is not allowed: images are colour formats; "
                f"{valid(COLOUR_FORMATS)}", t.find("INTERNAL_FORMAT").loc)
        return
    mat.images = mat.images + [m.ImageBinding(first + k, qname, {**values, "UNIT": first + k}, t.loc)
                               for k, qname in enumerate(arr.textures)]
    mat.image_arrays = mat.image_arrays + [(first, len(arr.textures))]


def load_texture_binding(ctx: Context, t: Node, lib_name: str, unit_attr: str) -> m.TextureBinding | None:
    ctx.check_attrs(t, required=("name", unit_attr), allowed=("fromLibrary",))
    unit = ctx.number(t, unit_attr, "int")
    if unit is None or not t.get("name"):
        return None
    if not 0 <= unit < 32:
        ctx.err(f"texture unit {unit} is out of range [0, 31]", t.attr_loc(unit_attr))
        return None
    sampler = m.Attributed("", "TEXTURE_SAMPLER", ctx.registry["TEXTURE_SAMPLER"].defaults(), t.loc)
    ctx.read_props(t, ctx.registry["TEXTURE_SAMPLER"], sampler)
    qname = ctx.refer("texture", ctx.qualify(t.get("name"), t.get("fromLibrary"), lib_name), t.loc)
    return m.TextureBinding(unit, qname, {k: sampler.values[k] for k in sampler.explicit}, t.loc)


def _color(ctx: Context, node: Node, lib: m.MaterialLib, mat: m.MaterialDef) -> None:
    ctx.check_attrs(node)
    ctx.read_props(node, ctx.registry["COLOR"], m.Attributed("", "COLOR", mat.color, node.loc))


def _textures(ctx: Context, node: Node, lib: m.MaterialLib, mat: m.MaterialDef) -> None:
    ctx.check_attrs(node)
    # a material lists its own textures (beside those of its <arraysOfTextures>)
    mat.textures = [b for b in mat.textures if any(f <= b.unit < f + n for f, n in mat.arrays)]
    for t in ctx.items(node, "texture", check=False):
        binding = load_texture_binding(ctx, t, lib.name, "UNIT")
        if binding:
            mat.textures.append(binding)


def _state(ctx: Context, node: Node, lib: m.MaterialLib, mat: m.MaterialDef) -> None:
    ctx.check_attrs(node, required=("name",), allowed=("fromLibrary",))
    if node.get("name"):
        mat.state = ctx.refer("state", ctx.qualify(node.get("name"), node.get("fromLibrary"), lib.name), node.loc)


def _shader(ctx: Context, node: Node, lib: m.MaterialLib, mat: m.MaterialDef) -> None:
    ctx.check_attrs(node, required=("name",), allowed=("fromLibrary",))
    if node.get("name"):
        mat.shader = ctx.refer("shader", ctx.qualify(node.get("name"), node.get("fromLibrary"), lib.name),
                               node.loc)
    mat.values = []
    for v in ctx.items(node, "values", check=False):
        for vo in ctx.items(v, "valueof", check=False):
            value = load_valueof(ctx, vo)
            if value:
                mat.values.append(value)


def _arrays(ctx: Context, node: Node, lib: m.MaterialLib, mat: m.MaterialDef) -> None:
    ctx.check_attrs(node)
    for t in ctx.items(node, "arrayOfTextures", check=False):
        load_array_binding(ctx, t, lib, mat)


def _images(ctx: Context, node: Node, lib: m.MaterialLib, mat: m.MaterialDef) -> None:
    ctx.check_attrs(node)
    mat.images = [b for t in ctx.items(node, "imageTexture", check=False)
                  if (b := load_image_binding(ctx, t, lib.name, "UNIT")) is not None]
    check_unique_units(ctx, mat.images)


def _buffers(ctx: Context, node: Node, lib: m.MaterialLib, mat: m.MaterialDef) -> None:
    ctx.check_attrs(node)
    mat.buffers = [b for t in ctx.items(node, "buffer", check=False)
                   if (b := load_buffer_binding(ctx, t, lib.name)) is not None]


def _image_arrays(ctx: Context, node: Node, lib: m.MaterialLib, mat: m.MaterialDef) -> None:
    ctx.check_attrs(node)
    for t in ctx.items(node, "arrayOfImageTexture", check=False):
        load_image_array_binding(ctx, t, lib, mat)
    check_unique_units(ctx, mat.images)


# a material's child tags and what reads each
MATERIAL_PARTS = {"color": _color, "textures": _textures, "state": _state, "shader": _shader, "arraysOfTextures": _arrays,
                  "imageTextures": _images, "buffers": _buffers, "arraysOfImageTexture": _image_arrays}


def load_image_binding(ctx: Context, t: Node, lib_name: str, unit_attr: str) -> m.ImageBinding | None:
    """`<imageTexture UNIT= texture= [fromLibrary=]>` with IMAGE_TEXTURE child tags (ACCESS, LEVEL,
    INTERNAL_FORMAT, CLEAR); an injection map's spells the unit `toUnit=`."""
    ctx.check_attrs(t, required=(unit_attr, "texture"), allowed=("fromLibrary",))
    unit = ctx.number(t, unit_attr, "int")
    holder = m.Attributed("", "IMAGE_TEXTURE", ctx.registry["IMAGE_TEXTURE"].defaults(), t.loc)
    ctx.read_props(t, ctx.registry["IMAGE_TEXTURE"], holder)
    if unit is None or not t.get("texture"):
        return None
    if not 0 <= unit < 32:
        ctx.err(f"image unit {unit} is out of range [0, 31]", t.attr_loc(unit_attr))
        return None
    values = {k: holder.values[k] for k in ("ACCESS", "LEVEL", "CLEAR")}
    # the texture's own format unless the file names one (Nau3D binds with the texture's)
    values["INTERNAL_FORMAT"] = holder.values["INTERNAL_FORMAT"] if "INTERNAL_FORMAT" in holder.explicit else None
    if values["INTERNAL_FORMAT"] is not None and values["INTERNAL_FORMAT"] not in COLOUR_FORMATS:
        ctx.err(f"image format '{values['INTERNAL_FORMAT']}' is not allowed: images are colour formats; "
                f"{valid(COLOUR_FORMATS)}", t.find("INTERNAL_FORMAT").loc)
        return None
    values["UNIT"] = unit
    qname = ctx.qualify(t.get("texture"), t.get("fromLibrary"), lib_name)
    ctx.refer("texture", qname, t.attr_loc("texture"))
    return m.ImageBinding(unit, qname, values, t.loc)


def check_unique_units(ctx: Context, images: list[m.ImageBinding]) -> None:
    seen: dict[int, m.ImageBinding] = {}
    for b in images:
        if b.unit in seen:
            ctx.err(f"image unit {b.unit} is bound twice (textures '{seen[b.unit].texture}' and '{b.texture}')", b.loc)
        seen[b.unit] = b


def load_buffer_binding(ctx: Context, b: Node, lib_name: str) -> m.BufferBinding | None:
    """`<buffer name= [fromLibrary=]>` with BUFFER_BINDING child tags TYPE and BINDING_POINT."""
    ctx.check_attrs(b, required=("name",), allowed=("fromLibrary",))
    holder = m.Attributed("", "BUFFER_BINDING", ctx.registry["BUFFER_BINDING"].defaults(), b.loc)
    ctx.read_props(b, ctx.registry["BUFFER_BINDING"], holder)
    if not b.get("name"):
        return None
    if "BINDING_POINT" not in holder.explicit:
        ctx.err(f"buffer binding '{b.get('name')}' needs a <BINDING_POINT value=N/> (the binding= of the shader's "
                "block or atomic counters)", b.loc)
        return None
    if not 0 <= holder.values["BINDING_POINT"] < 1024:
        ctx.err(f"BINDING_POINT {holder.values['BINDING_POINT']} is out of range [0, 1023]", b.find("BINDING_POINT").loc)
        return None
    qname = ctx.qualify(b.get("name"), b.get("fromLibrary"), lib_name)
    ctx.refer("buffer", qname, b.loc)
    return m.BufferBinding(qname, dict(holder.values), b.loc)


def load_valueof(ctx: Context, vo: Node) -> m.ValueOf | None:
    ctx.check_attrs(vo, required=("uniform", "type", "component"), allowed=("context", "id", "block"))
    type_name, component = vo.get("type"), vo.get("component")
    if not type_name or not component or not vo.get("uniform"):
        return None
    if type_name not in ctx.registry:
        ctx.err(f"valueof type '{type_name}' is not an object type{suggest(type_name, ctx.registry)}; "
                f"{valid(VALUEOF_TYPES_SUPPORTED)}", vo.attr_loc("type"))
        return None
    attrset = ctx.registry[type_name]
    if component not in attrset:
        ctx.err(f"valueof component '{component}' is not an attribute of {type_name}"
                f"{suggest(component, attrset.defs)}; {valid(attrset.defs)}", vo.attr_loc("component"))
        return None
    if type_name not in VALUEOF_TYPES_SUPPORTED:
        ctx.err(f"valueof type '{type_name}' is not supported by nauscat; supported: "
                f"{', '.join(VALUEOF_TYPES_SUPPORTED)}", vo.attr_loc("type"), demotable=True)
        return None
    context = vo.get("context", "CURRENT")
    vid = ctx.number(vo, "id", "int") if "id" in vo.attrs else None
    if context == "CURRENT" and type_name in VALUEOF_NEEDS_ID and vid is None:
        ctx.err(f"valueof '{vo.get('uniform')}' of type {type_name} with context CURRENT needs an id= "
                "(the pass light number or texture unit)", vo.loc)
        return None
    if type_name == "LIGHT" and context != "CURRENT":
        ctx.refer("light", context, vo.attr_loc("context"), label="valueof context")
    if type_name == "BUFFER":
        if context == "CURRENT":
            ctx.err(f"valueof '{vo.get('uniform')}' of type BUFFER needs context=\"Lib::buffer\" (a buffer has no "
                    "CURRENT; BUFFER_MATERIAL id= names the current material's)", vo.loc)
            return None
        ctx.refer("buffer", context, vo.attr_loc("context"))
    if "block" in vo.attrs and not vo.get("block"):
        ctx.err("block= names a uniform block: it cannot be empty", vo.attr_loc("block"))
        return None
    return m.ValueOf(vo.get("uniform"), type_name, context, component, vid, vo.get("block"),
                     attrset[component].dtype, vo.loc)
