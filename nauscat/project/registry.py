"""Attribute tables, one per object class, as Nau3D's AttribSet: they drive parsing, validation,
error messages and uniform lookup. User `<attribute>`s extend a project's copy of the registry."""
from __future__ import annotations

import copy
import math
from dataclasses import dataclass, field
from typing import Any

from . import classes

# data type -> number of components (scalars are 1); used for parsing and the GLSL type check
DATA_TYPES = {
    "INT": 1, "UINT": 1, "BOOL": 1, "FLOAT": 1, "DOUBLE": 1, "ENUM": 1, "STRING": 1,
    "VEC2": 2, "VEC3": 3, "VEC4": 4, "IVEC2": 2, "IVEC3": 3, "IVEC4": 4,
    "UIVEC2": 2, "UIVEC3": 3, "UIVEC4": 4, "BVEC2": 2, "BVEC3": 3, "BVEC4": 4,
    "DVEC2": 2, "DVEC3": 3, "DVEC4": 4, "MAT2": 4, "MAT3": 9, "MAT4": 16, "INTARRAY": 0,
}
# what a user <attribute data=..> may be (matrices and arrays cannot be written in XML)
USER_DATA_TYPES = [t for t in DATA_TYPES if not t.startswith("MAT") and t not in ("INTARRAY", "ENUM", "STRING")]

# GLSL uniform types a value of each data type may feed. vec4 positions/colours may feed vec3
# uniforms (the w is dropped): real Nau shaders declare `uniform vec3 lightDir` for a VEC4 DIRECTION.
GLSL_TYPES = {
    "FLOAT": {"float"}, "DOUBLE": {"float", "double"}, "INT": {"int"}, "UINT": {"uint", "int"},
    "BOOL": {"bool", "int"}, "ENUM": {"int"},
    "VEC2": {"vec2"}, "VEC3": {"vec3"}, "VEC4": {"vec4", "vec3"},
    "IVEC2": {"ivec2"}, "IVEC3": {"ivec3"}, "IVEC4": {"ivec4"},
    "UIVEC2": {"uvec2", "ivec2"}, "UIVEC3": {"uvec3"}, "UIVEC4": {"uvec4"},
    "BVEC2": {"bvec2"}, "BVEC3": {"bvec3"}, "BVEC4": {"bvec4"},
    "DVEC3": {"dvec3", "vec3"}, "DVEC4": {"dvec4", "vec4"},
    "MAT3": {"mat3"}, "MAT4": {"mat4"}, "MAT2": {"mat2"},
}


@dataclass
class AttrDef:
    name: str
    dtype: str
    default: Any = None
    options: tuple[str, ...] = ()
    readonly: bool = False
    min: float | None = None
    max: float | None = None
    user: bool = False
    # why nauscat parses this attribute but does not honour it; setting it gives a located warning
    ignored: str | None = None
    aliases: tuple[tuple[str, str], ...] = ()  # other spellings of enum values -> the canonical one

    def describe(self) -> str:
        text = f"{self.name} ({self.dtype}"
        if self.options:
            text += ": " + "|".join(self.options)
        if self.min is not None or self.max is not None:
            text += f" in [{self.min if self.min is not None else '-inf'}, {self.max if self.max is not None else 'inf'}]"
        return text + (", read-only)" if self.readonly else ")")


@dataclass
class AttrSet:
    """The attributes of one object class."""

    type_name: str
    defs: dict[str, AttrDef] = field(default_factory=dict)

    def add(self, name: str, dtype: str, default: Any = None, options=(), readonly=False, min=None, max=None,
            user=False, ignored: str | None = None, aliases: dict[str, str] | None = None) -> AttrDef:
        d = AttrDef(name, dtype, default, tuple(options), readonly, min, max, user, ignored,
                    tuple((aliases or {}).items()))
        self.defs[name] = d
        return d

    def __contains__(self, name: str) -> bool:
        return name in self.defs

    def __getitem__(self, name: str) -> AttrDef:
        return self.defs[name]

    def writable_names(self) -> list[str]:
        return [n for n, d in self.defs.items() if not d.readonly]

    def defaults(self) -> dict[str, Any]:
        return {n: copy.deepcopy(d.default) for n, d in self.defs.items()}


def _v4(x, y, z, w):
    return (float(x), float(y), float(z), float(w))


COMPARE = ("LESS", "NEVER", "ALWAYS", "LEQUAL", "EQUAL", "GEQUAL", "GREATER", "NOT_EQUAL")
# Nau3D spells "not equal" NOT_EQUAL on passes and states and NOTEQUAL on samplers; each accepts the
# other spelling as an alias, so a project may write either anywhere
NOT_EQUAL_ALIAS = {"NOTEQUAL": "NOT_EQUAL"}
SAMPLER_COMPARE = ("LEQUAL", "GEQUAL", "LESS", "GREATER", "EQUAL", "NOTEQUAL", "ALWAYS", "NEVER")
NOTEQUAL_ALIAS = {"NOT_EQUAL": "NOTEQUAL"}
# why the stencil attributes are parsed but not applied
NO_STENCIL = ("nauscat's framebuffers have no stencil attachment (moderngl makes depth-only attachments), so "
              "stencil state is not applied")
NOT_RAY_TRACING = "ray-tracing passes (rt, optix*) are refused, so this has no effect"
NOT_MULTISAMPLED = "multisampled textures are not made; the texture is single-sampled"
ONE_LEVEL = "empty textures get one level, or a full mip chain with MIPMAP"
STENCIL_OPS = ("KEEP", "ZERO", "REPLACE", "INCR", "INCR_WRAP", "DECR", "DECR_WRAP", "INVERT")
BLEND_FACTORS = ("ZERO", "ONE", "SRC_COLOR", "ONE_MINUS_SRC_COLOR", "DST_COLOR", "ONE_MINUS_DST_COLOR",
                 "SRC_ALPHA", "ONE_MINUS_SRC_ALPHA", "DST_ALPHA", "ONE_MINUS_DST_ALPHA", "SRC_ALPHA_SATURATE",
                 "CONSTANT_COLOR", "ONE_MINUS_CONSTANT_COLOR", "CONSTANT_ALPHA", "ONE_MINUS_CONSTANT_ALPHA")
INTERNAL_FORMATS = ("R8", "R16", "R16F", "R32F", "R8I", "R16I", "R32I", "R8UI", "R16UI", "R32UI",
                    "RG8", "RG16", "RG16F", "RG32F", "RG8I", "RG16I", "RG32I", "RG8UI", "RG16UI", "RG32UI",
                    "RGBA", "RGBA8", "RGBA16", "RGBA16F", "RGBA32F", "RGBA8I", "RGBA16I", "RGBA32I",
                    "RGBA8UI", "RGBA16UI", "RGBA32UI",
                    "DEPTH_COMPONENT16", "DEPTH_COMPONENT24", "DEPTH_COMPONENT32F", "DEPTH32F_STENCIL8")
COLOUR_FORMATS = tuple(f for f in INTERNAL_FORMATS if not f.startswith("DEPTH"))
DEPTH_FORMATS = tuple(f for f in INTERNAL_FORMATS if f.startswith("DEPTH"))
TRANSFORM_ORDERS = ("T_R_S", "T_S_R", "R_T_S", "R_S_T", "S_R_T", "S_T_R")
RUN_MODES = ("DONT_RUN", "RUN_ALWAYS", "SKIP_FIRST_FRAME", "RUN_ONCE", "RUN_EVEN", "RUN_ODD")


def _views(s) -> None:
    """The attribute tables of cameras, lights and viewports."""
    cam = s("CAMERA")
    cam.add("POSITION", "VEC4", _v4(0, 0, 0, 1))
    cam.add("VIEW", "VEC4", _v4(0, 0, -1, 0))
    cam.add("UP", "VEC4", _v4(0, 1, 0, 0))
    cam.add("LOOK_AT_POINT", "VEC4", _v4(0, 0, -1, 1))
    for n in ("NORMALIZED_VIEW", "NORMALIZED_UP", "NORMALIZED_RIGHT"):
        cam.add(n, "VEC4", None, readonly=True)
    for n in ("VIEW_MATRIX", "PROJECTION_MATRIX", "VIEW_INVERSE_MATRIX", "PROJECTION_INVERSE_MATRIX",
              "PROJECTION_VIEW_MATRIX", "TS05_PVM_MATRIX"):
        cam.add(n, "MAT4", None, readonly=True)
    cam.add("FOV", "FLOAT", 60.0, min=0.1, max=179.0)
    cam.add("NEAR", "FLOAT", 1.0)  # no range: ortho cameras legitimately use negative planes
    cam.add("FAR", "FLOAT", 10000.0)
    cam.add("LEFT", "FLOAT", -1.0)
    cam.add("RIGHT", "FLOAT", 1.0)
    cam.add("TOP", "FLOAT", 1.0)
    cam.add("BOTTOM", "FLOAT", -1.0)
    cam.add("ZX_ANGLE", "FLOAT", math.pi)
    cam.add("ELEVATION_ANGLE", "FLOAT", 0.0)
    cam.add("TYPE", "ENUM", "PERSPECTIVE", options=("PERSPECTIVE", "ORTHO"))
    cam.add("viewport", "STRING", None)
    cam.add("DYNAMIC", "BOOL", False, ignored="DYNAMIC cameras follow Nau3D's physics plugins, which nauscat "
                                               "does not have")

    light = s("LIGHT")
    light.add("POSITION", "VEC4", _v4(0, 0, 0, 1))
    light.add("DIRECTION", "VEC4", _v4(0, 0, -1, 0))
    light.add("SPOT_DIRECTION", "VEC4", _v4(0, 0, -1, 0))
    light.add("NORMALIZED_DIRECTION", "VEC4", _v4(0, 0, -1, 0), readonly=True)
    light.add("COLOR", "VEC4", _v4(1, 1, 1, 1), min=0.0, max=1.0)
    light.add("AMBIENT", "VEC4", _v4(0.2, 0.2, 0.2, 1), min=0.0, max=1.0)
    light.add("SPOT_EXPONENT", "FLOAT", 0.0)
    light.add("SPOT_CUTOFF", "FLOAT", 180.0)
    light.add("CONSTANT_ATT", "FLOAT", 1.0)
    light.add("LINEAR_ATT", "FLOAT", 0.0)
    light.add("QUADRATIC_ATT", "FLOAT", 0.0)
    light.add("ENABLED", "BOOL", True)
    light.add("ID", "INT", -1, readonly=True)

    vp = s("VIEWPORT")
    vp.add("ORIGIN", "VEC2", (0.0, 0.0))
    vp.add("SIZE", "VEC2", (1.0, 1.0))
    vp.add("ABSOLUTE_ORIGIN", "VEC2", None, readonly=True)
    vp.add("ABSOLUTE_SIZE", "VEC2", None, readonly=True)
    vp.add("CLEAR_COLOR", "VEC4", _v4(0, 0, 0, 0), min=0.0, max=1.0)
    vp.add("FULL", "BOOL", True)
    vp.add("RATIO", "FLOAT", 0.0, min=0.0)
    vp.add("ABSOLUTE_RATIO", "FLOAT", None, readonly=True)


def _passes(s) -> None:
    """The attribute tables of passes and the renderer."""
    p = s("PASS")
    for n in ("COLOR_CLEAR", "COLOR_ENABLE", "DEPTH_CLEAR", "DEPTH_ENABLE", "DEPTH_MASK"):
        p.add(n, "BOOL", True)
    p.add("STENCIL_CLEAR", "BOOL", True, ignored=NO_STENCIL)
    p.add("DEPTH_CLAMPING", "BOOL", False)
    p.add("STENCIL_ENABLE", "BOOL", False, ignored=NO_STENCIL)
    p.add("DEPTH_FUNC", "ENUM", "LESS", options=COMPARE, aliases=NOT_EQUAL_ALIAS)
    p.add("STENCIL_FUNC", "ENUM", "ALWAYS", options=COMPARE, aliases=NOT_EQUAL_ALIAS, ignored=NO_STENCIL)
    for n in ("STENCIL_FAIL", "STENCIL_DEPTH_FAIL", "STENCIL_DEPTH_PASS"):
        p.add(n, "ENUM", "KEEP", options=STENCIL_OPS, ignored=NO_STENCIL)
    p.add("COLOR_CLEAR_VALUE", "VEC4", _v4(0, 0, 0, 0),
          ignored="Nau3D's renderer does not use it either: the clear colour is the viewport's CLEAR_COLOR, or the "
                  "render target's CLEAR_VALUES")
    p.add("DEPTH_CLEAR_VALUE", "FLOAT", 1.0, min=0.0, max=1.0)
    p.add("STENCIL_OP_REF", "INT", 0, ignored=NO_STENCIL)
    p.add("STENCIL_CLEAR_VALUE", "INT", 0, ignored=NO_STENCIL)
    p.add("STENCIL_OP_MASK", "UINT", 255, ignored=NO_STENCIL)
    p.add("INSTANCE_COUNT", "UINT", 0)
    p.add("BUFFER_DRAW_INDIRECT", "UINT", 0, readonly=True)
    p.add("RAY_COUNT", "INT", -1, ignored=NOT_RAY_TRACING)
    p.add("RAYS_PER_PIXEL", "INT", 1, ignored=NOT_RAY_TRACING)
    p.add("MAX_DEPTH", "INT", 1, ignored=NOT_RAY_TRACING)
    p.add("RUN_MODE", "ENUM", "RUN_ALWAYS", options=RUN_MODES, readonly=True)
    p.add("TEST_MODE", "ENUM", "RUN_IF", options=("RUN_IF", "RUN_WHILE"), readonly=True)
    p.add("camera", "STRING", None)

    ren = s("RENDERER")
    for n in ("PROJECTION", "MODEL", "VIEW", "TEXTURE", "VIEW_MODEL", "PROJECTION_VIEW_MODEL", "PROJECTION_VIEW",
              "TS05_PVM"):
        ren.add(n, "MAT4", None, readonly=True)
    ren.add("NORMAL", "MAT3", None, readonly=True)
    ren.add("TEXTURE_COUNT", "INT", 0, readonly=True)
    ren.add("LIGHT_COUNT", "INT", 0, readonly=True)
    for n in ("MOUSE_LEFT_CLICK", "MOUSE_MIDDLE_CLICK", "MOUSE_RIGHT_CLICK", "MOUSE_POS"):
        ren.add(n, "IVEC2", (0, 0))
    ren.add("INSTANCE_COUNT", "UINT", 0)
    ren.add("BUFFER_DRAW_INDIRECT", "UINT", 0)
    ren.add("FRAME_COUNT", "UINT", 0, readonly=True)
    ren.add("DEBUG_DRAW_CALL", "BOOL", False, readonly=True)
    ren.add("PRIMITVE_COUNTER_MODE", "BOOL", True)
    for n in ("MOUSE_LEFT_PRESSED", "MOUSE_RIGHT_PRESSED", "MOUSE_MIDDLE_PRESSED"):
        ren.add(n, "BOOL", False)
    ren.add("TIMER", "FLOAT", 0.0, readonly=True)


def _targets_and_textures(s) -> None:
    """The attribute tables of render targets, textures and samplers."""
    rt = s("RENDER_TARGET")
    rt.add("SAMPLES", "UINT", 0)
    rt.add("LAYERS", "UINT", 1)
    rt.add("LEVELS", "UINT", 0, ignored="render-target attachments are made with one mip level")
    rt.add("SIZE", "UIVEC2", (0, 0))
    rt.add("CLEAR_VALUES", "VEC4", _v4(0, 0, 0, 0))

    tex = s("TEXTURE")
    tex.add("ID", "INT", 0, readonly=True)
    for n in ("WIDTH", "HEIGHT"):
        tex.add(n, "INT", 1, min=1)
    tex.add("DEPTH", "INT", 1, min=1)  # > 1: a 3D texture
    tex.add("SAMPLES", "INT", 0, ignored=NOT_MULTISAMPLED)
    tex.add("LEVELS", "INT", 1, ignored=ONE_LEVEL)
    tex.add("LAYERS", "INT", 1, min=1)  # > 1: a texture array
    for n in ("COMPONENT_COUNT", "ELEMENT_SIZE", "SEED"):
        tex.add(n, "INT", 0, readonly=True)
    tex.add("MIPMAP", "BOOL", False)
    tex.add("DIMENSION", "ENUM", "TEXTURE_2D", options=("TEXTURE_2D", "TEXTURE_3D", "TEXTURE_2D_MULTISAMPLE_ARRAY",
                                                        "TEXTURE_2D_ARRAY", "TEXTURE_2D_MULTISAMPLE",
                                                        "TEXTURE_CUBE_MAP"), readonly=True)
    tex.add("INTERNAL_FORMAT", "ENUM", "RGBA", options=INTERNAL_FORMATS)
    tex.add("CONTENT", "ENUM", "NONE", options=("NONE", "RANDOM_UNIFORM", "RANDOM_NORMAL"))

    # <arrayOfTextures>: TEXTURE_COUNT textures of one shape (material/iArrayOfTextures.cpp)
    arr = s("ARRAY_OF_TEXTURES")
    for n in ("WIDTH", "HEIGHT", "DEPTH", "LAYERS"):
        arr.add(n, "INT", 1, min=1)
    arr.add("SAMPLES", "INT", 0, ignored=NOT_MULTISAMPLED)
    arr.add("LEVELS", "INT", 1, ignored=ONE_LEVEL)
    arr.add("TEXTURE_COUNT", "UINT", 1, min=1, max=32)
    arr.add("MIPMAP", "BOOL", False)
    arr.add("CREATE_BUFFER", "BOOL", False)
    arr.add("INTERNAL_FORMAT", "ENUM", "RGBA", options=INTERNAL_FORMATS)
    for n in ("COMPONENT_COUNT", "ELEMENT_SIZE", "BUFFER_ID"):
        arr.add(n, "INT", 0, readonly=True)
    arr.add("TEXTURE_ID_ARRAY", "INTARRAY", None, readonly=True)
    arb = s("ARRAY_OF_TEXTURES_BINDING")  # a material's <arrayOfTextures firstUnit=>
    arb.add("FIRST_UNIT", "INT", -1)
    arb.add("SAMPLER_ARRAY", "INTARRAY", None, readonly=True)
    aib = s("ARRAY_OF_IMAGE_TEXTURES")  # a material's <arrayOfImageTexture textureArray= FIRST_UNIT=>
    aib.add("FIRST_UNIT", "INT", -1)
    aib.add("SAMPLER_ARRAY", "INTARRAY", None, readonly=True)

    smp = s("TEXTURE_SAMPLER")
    for n in ("WRAP_S", "WRAP_T", "WRAP_R"):
        smp.add(n, "ENUM", "REPEAT", options=("REPEAT", "CLAMP_TO_EDGE", "CLAMP_TO_BORDER", "MIRRORED_REPEAT"))
    smp.add("MIN_FILTER", "ENUM", "LINEAR", options=("NEAREST", "LINEAR", "LINEAR_MIPMAP_LINEAR",
                                                     "LINEAR_MIPMAP_NEAREST", "NEAREST_MIPMAP_LINEAR",
                                                     "NEAREST_MIPMAP_NEAREST"))
    smp.add("MAG_FILTER", "ENUM", "LINEAR", options=("NEAREST", "LINEAR"))
    smp.add("COMPARE_FUNC", "ENUM", "LEQUAL", options=SAMPLER_COMPARE, aliases=NOTEQUAL_ALIAS)
    smp.add("COMPARE_MODE", "ENUM", "NONE", options=("NONE", "COMPARE_REF_TO_TEXTURE"))
    smp.add("BORDER_COLOR", "VEC4", _v4(0, 0, 0, 0))
    smp.add("ID", "INT", 0, readonly=True)
    smp.add("MIPMAP", "BOOL", False, readonly=True)

    s("TEXTURE_BINDING").add("UNIT", "INT", 0)


def _materials(s) -> None:
    """The attribute tables of states and colours."""
    st = s("STATE")
    st.add("BLEND", "BOOL", False)
    st.add("BLEND_SRC", "ENUM", "ONE", options=BLEND_FACTORS)
    st.add("BLEND_DST", "ENUM", "ZERO", options=BLEND_FACTORS)
    st.add("BLEND_EQUATION", "ENUM", "ADD", options=("ADD", "SUBTRACT", "REVERSE_SUBTRACT", "MIN", "MAX"))
    st.add("BLEND_COLOR", "VEC4", _v4(0, 0, 0, 0))
    st.add("DEPTH_TEST", "BOOL", True)
    st.add("DEPTH_MASK", "BOOL", True)
    st.add("DEPTH_FUNC", "ENUM", "LESS", options=COMPARE, aliases=NOT_EQUAL_ALIAS)
    st.add("CULL_FACE", "BOOL", True)
    st.add("CULL_TYPE", "ENUM", "BACK", options=("FRONT", "BACK", "FRONT_AND_BACK"))
    st.add("ORDER", "INT", 0)
    st.add("ORDER_TYPE", "ENUM", "FRONT_TO_BACK", options=("FRONT_TO_BACK", "BACK_TO_FRONT"))
    st.add("COLOR_MASK_B4", "BVEC4", (True, True, True, True))
    st.add("SAMPLE_SHADING", "BOOL", False)
    st.add("MIN_SAMPLE_SHADING", "FLOAT", 1.0)

    col = s("COLOR")
    col.add("AMBIENT", "VEC4", _v4(0.2, 0.2, 0.2, 1))
    col.add("DIFFUSE", "VEC4", _v4(0.8, 0.8, 0.8, 1))
    col.add("SPECULAR", "VEC4", _v4(0, 0, 0, 1))
    col.add("EMISSION", "VEC4", _v4(0, 0, 0, 1))
    col.add("SHININESS", "FLOAT", 0.0)


def _scenes(s) -> None:
    """The attribute tables of scenes, their objects and the primitives' parameters."""
    sc = s("SCENE")
    sc.add("TRANSFORM", "MAT4", None, readonly=True)
    sc.add("SCALE", "VEC4", _v4(1, 1, 1, 1))
    sc.add("TRANSLATE", "VEC4", _v4(0, 0, 0, 0))
    sc.add("ROTATE", "VEC4", _v4(0, 1, 0, 0))
    for n in ("BB_MAX", "BB_MIN", "BB_CENTER"):
        sc.add(n, "VEC3", None, readonly=True)
    sc.add("TRANSFORM_ORDER", "ENUM", "T_R_S", options=TRANSFORM_ORDERS)
    sc.add("TRIANGLE_COUNT", "UINT", 0, readonly=True)

    so = s("SCENE_OBJECT")
    so.add("SCALE", "VEC4", _v4(1, 1, 1, 1))
    so.add("TRANSLATE", "VEC4", _v4(0, 0, 0, 0))
    so.add("ROTATE", "VEC4", _v4(0, 0, 1, 0))
    so.add("TRANSFORM_ORDER", "ENUM", "T_R_S", options=TRANSFORM_ORDERS)
    sph = s("SPHERE")
    sph.add("STACKS", "UINT", 10, min=2, max=4096)  # 4096² vertices is already 16 M: more is a typo
    sph.add("SLICES", "UINT", 10, min=3, max=4096)
    grid = s("GRID")
    grid.add("DIVISIONS", "UINT", 10, min=1, max=4096)
    grid.add("LENGTH", "FLOAT", 1.0, min=0.0)


def _processing(s) -> None:
    """The attribute tables of texture/buffer processing, image textures and buffers."""
    for n in ("PASS_PRE_PROCESS_TEXTURE", "PASS_POST_PROCESS_TEXTURE"):
        t = s(n)
        t.add("CLEAR", "BOOL", False)
        t.add("MIPMAP", "BOOL", False)
        t.add("CLEAR_LEVEL", "INT", -1)
    for n in ("PASS_PRE_PROCESS_BUFFER", "PASS_POST_PROCESS_BUFFER"):
        s(n).add("CLEAR", "BOOL", False)

    img = s("IMAGE_TEXTURE")
    img.add("TEX_ID", "UINT", 0, ignored="the GL name of the image's texture is nauscat's own: the texture is the "
                                         "one texture= names")
    img.add("LEVEL", "UINT", 0)
    img.add("ACCESS", "ENUM", "READ_WRITE", options=("READ_ONLY", "WRITE_ONLY", "READ_WRITE"))
    img.add("INTERNAL_FORMAT", "ENUM", "RGBA", options=INTERNAL_FORMATS)
    img.add("CLEAR", "BOOL", False)
    img.add("UNIT", "INT", 0, readonly=True)

    buf = s("BUFFER")
    buf.add("SIZE", "UINT", 0)
    buf.add("STRUCT_SIZE", "UINT", 0, readonly=True)
    buf.add("ID", "INT", 0, readonly=True)
    buf.add("CLEAR", "ENUM", "NEVER", options=("NEVER", "BY_FRAME"))
    buf.add("DIM", "UIVEC3", (1, 1, 1))
    bb = s("BUFFER_BINDING")
    bb.add("BINDING_POINT", "INT", -1)
    bb.add("TYPE", "ENUM", "SHADER_STORAGE", options=("ATOMIC_COUNTER", "SHADER_STORAGE", "UNIFORM"))


def _base_registry() -> dict[str, AttrSet]:
    r: dict[str, AttrSet] = {}

    def s(name):
        r[name] = AttrSet(name)
        return r[name]

    for part in (_views, _passes, _targets_and_textures, _materials, _scenes, _processing):
        part(s)
    r["TEXTURE_MATERIAL"] = r["TEXTURE"]
    r["BUFFER_MATERIAL"] = r["BUFFER"]
    return r


_BASE = _base_registry()

# valueof types nauscat can feed at draw time, and the contexts that need an id
VALUEOF_TYPES_SUPPORTED = ("RENDERER", "CAMERA", "LIGHT", "COLOR", "TEXTURE_BINDING", "TEXTURE", "VIEWPORT",
                           "PASS", "RENDER_TARGET", "SCENE", "ARRAY_OF_TEXTURES_BINDING", "IMAGE_TEXTURE", "BUFFER",
                           "BUFFER_BINDING", "BUFFER_MATERIAL", "ARRAY_OF_IMAGE_TEXTURES")
# with context CURRENT these need an id: the pass light, the texture or image unit, the binding point
VALUEOF_NEEDS_ID = ("LIGHT", "TEXTURE_BINDING", "IMAGE_TEXTURE", "TEXTURE", "ARRAY_OF_TEXTURES_BINDING", "BUFFER_BINDING",
                    "BUFFER_MATERIAL", "ARRAY_OF_IMAGE_TEXTURES")
# the byte size of one element of each data type in a buffer <structure> (and for getBuffer/setBuffer)
ELEMENT_SIZES = {"INT": 4, "UINT": 4, "BOOL": 4, "FLOAT": 4, "DOUBLE": 8, "IVEC2": 8, "IVEC3": 12, "IVEC4": 16,
                 "UIVEC2": 8, "UIVEC3": 12, "UIVEC4": 16, "BVEC2": 8, "BVEC3": 12, "BVEC4": 16, "VEC2": 8,
                 "VEC3": 12, "VEC4": 16, "DVEC2": 16, "DVEC3": 24, "DVEC4": 32, "MAT2": 16, "MAT3": 36, "MAT4": 64}


def new_registry() -> dict[str, AttrSet]:
    """A fresh copy for one project (user attributes must not leak between projects), with the PASS
    attributes the pass classes declare (passes/compute.py's DIM_X, DIM_Y, DIM_Z)."""
    registry = copy.deepcopy(_BASE)
    for cls in classes.table().values():
        cls.declare(registry["PASS"])
    return registry
