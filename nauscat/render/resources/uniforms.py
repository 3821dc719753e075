"""`<valueof>` bindings: each becomes a small function of the draw context returning uniform bytes.

The registry says what data type a component has; the program says what GLSL type the uniform is;
the two are checked against each other once, when a draw item is built."""
from __future__ import annotations

import struct
from typing import Any, Callable

import moderngl
import numpy as np

from ...errors import Diagnostic, ShaderError
from ...project import model as m
from ...project.registry import GLSL_TYPES
from . import getters
from ...geometry.transforms import CameraMatrices

GL_TYPE_NAMES = {
    0x1406: "float", 0x8B50: "vec2", 0x8B51: "vec3", 0x8B52: "vec4", 0x1404: "int", 0x8B53: "ivec2",
    0x8B54: "ivec3", 0x8B55: "ivec4", 0x1405: "uint", 0x8DC6: "uvec2", 0x8DC7: "uvec3", 0x8DC8: "uvec4",
    0x8B56: "bool", 0x8B57: "bvec2", 0x8B58: "bvec3", 0x8B59: "bvec4", 0x8B5A: "mat2", 0x8B5B: "mat3",
    0x8B5C: "mat4", 0x140A: "double", 0x8FFC: "dvec2", 0x8FFD: "dvec3", 0x8FFE: "dvec4",
}
SAMPLER_TYPES = {0x8B5D, 0x8B5E, 0x8B5F, 0x8B60, 0x8B61, 0x8B62, 0x8B63, 0x8B64, 0x8DC0, 0x8DC1, 0x8DC4,
                 0x8DC5, 0x8DC9, 0x8DCA, 0x8DCB, 0x8DCC, 0x8DCF, 0x8DD1, 0x8DD2, 0x8DD3, 0x8DD4, 0x8DD7,
                 0x9108, 0x9109, 0x910A, 0x910B, 0x910C, 0x910D}


IMAGE_TYPES = range(0x904C, 0x906D)  # GL_IMAGE_1D .. GL_UNSIGNED_INT_IMAGE_2D_MULTISAMPLE_ARRAY


def glsl_type_name(gl_type: int) -> str:
    if gl_type in SAMPLER_TYPES:
        return "sampler"
    if gl_type in IMAGE_TYPES:
        return "image"
    return GL_TYPE_NAMES.get(gl_type, f"GL type 0x{gl_type:04X}")


class DrawContext:
    """What CURRENT means while one object is drawn."""

    __slots__ = ("runtime", "pass_", "pass_values", "camera", "matrices", "model", "model_normal", "material",
                 "viewport", "lights", "render_target")

    def __init__(self):
        self.runtime = None
        self.pass_: m.Pass | None = None
        self.pass_values: dict[str, Any] = {}  # the runtime's copy of the pass's attributes
        self.camera: m.Camera | None = None
        self.matrices: CameraMatrices | None = None
        self.model = np.eye(4)
        self.model_normal = np.eye(3)
        self.material: m.MaterialDef | None = None
        self.viewport: dict[str, Any] = {}
        self.lights: list[m.Light] = []
        self.render_target: m.RenderTargetDef | None = None

    def renderer_matrix(self, name: str) -> np.ndarray:
        mats = self.matrices
        if name == "MODEL":
            return self.model
        if name == "VIEW":
            return mats.view
        if name == "PROJECTION":
            return mats.projection
        if name == "PROJECTION_VIEW":
            return mats.projection_view
        if name == "VIEW_MODEL":
            return mats.view @ self.model
        if name == "PROJECTION_VIEW_MODEL":
            return mats.projection_view @ self.model
        if name == "TS05_PVM":
            return mats.ts05_pvm @ self.model
        if name == "NORMAL":
            return mats.view_normal @ self.model_normal
        return np.eye(4)  # TEXTURE


def nau3d_short_array(v: m.ValueOf, material: m.MaterialDef) -> str:
    """What Nau3D does with an array value (SAMPLER_ARRAY) fed to a sampler (or int) uniform array that
    the GLSL compiler shrank to one element (only element 0 is used): its GLUniform::setValues copies a
    one-element value from the address of the value object instead of its data, so the uniform gets
    no unit the project asked for, and Nau3D samples no texture there (testArrayOfTextures - 2). Image
    units are not affected (testArrayOfTextures - 3 matches Nau3D with a shrunk image array)."""
    return (f"valueof '{v.uniform}' feeds an array of ints to '{v.uniform.removesuffix('[0]')}' of shader "
            f"'{material.shader}', which has one active element: nauscat sets it to the value's first "
            "element; Nau3D does not (GLUniform::setValues reads a one-element array from the wrong "
            "address), so in Nau3D this sampler samples no texture the project names")


def bind_program(prog, material: m.MaterialDef, rt) -> list["Binding"]:
    """The bindings of `material`'s `<valueof>`s to the active uniforms of its program, each GLSL type
    checked against its component's type; a uniform nothing feeds, or a valueof that feeds nothing,
    is reported once."""
    uniforms = {name: prog[name] for name in prog if isinstance(prog[name], moderngl.Uniform)}
    fed = set()
    bindings = []
    errors = []
    for v in material.values:
        if v.block:
            continue  # a uniform block member: render/blocks.py feeds it
        found = v.uniform if v.uniform in uniforms else v.uniform[:-3] if v.uniform.endswith("[0]") else v.uniform
        uniform = uniforms.get(found)  # an array is named by its first element in Nau3D ("tex[0]")
        if uniform is None:
            rt.warn_once(f"valueof '{v.uniform}' feeds no active uniform of shader '{material.shader}' (not "
                         "declared, or unused and optimised out)", v.loc)
            continue
        glsl = glsl_type_name(uniform.gl_type)  # arrays are fed element 0 onwards from the value's data
        if not accepts(v.dtype, glsl):
            errors.append(Diagnostic("error", f"uniform '{v.uniform}' is declared {glsl} in shader "
                                              f"'{material.shader}', but valueof {v.type}.{v.component} is "
                                              f"{v.dtype}", v.loc))
            continue
        fed.add(found)
        if v.dtype == "INTARRAY" and int(getattr(uniform, "array_length", 1) or 1) == 1 and \
                (glsl.startswith("sampler") or glsl in ("int", "uint", "bool")):  # not image units
            rt.warn_once(nau3d_short_array(v, material), v.loc)
        bindings.append(Binding(uniform, make_getter(v, rt), v, glsl))
    if errors:
        raise ShaderError(errors)
    for name in uniforms:
        if name not in fed and not name.startswith("gl_"):
            rt.warn_once(f"uniform '{name}' of shader '{material.shader}' is fed by no <valueof> in material "
                         f"'{material.name}'; it keeps its default (zero)", material.loc)
    return bindings


def _pack(value: Any, dtype: str, glsl: str) -> bytes:
    """Uniform bytes for `value` of registry type `dtype` into a GLSL `glsl` uniform."""
    if isinstance(value, np.ndarray) and value.ndim == 2:
        return np.ascontiguousarray(value.T, dtype="f4").tobytes()
    arr = np.atleast_1d(np.asarray(value, dtype=float))
    width = {"vec3": 3, "ivec3": 3, "uvec3": 3, "bvec3": 3, "dvec3": 3}.get(glsl)
    if width is not None and arr.size > width:
        arr = arr[:width]
    if glsl.startswith(("int", "ivec", "bool", "bvec", "sampler")):
        return arr.astype("i4").tobytes()
    if glsl.startswith(("uint", "uvec")):
        return arr.astype("u4").tobytes()
    if glsl.startswith(("double", "dvec")):
        return arr.astype("f8").tobytes()
    return arr.astype("f4").tobytes()


def accepts(dtype: str, glsl: str) -> bool:
    if glsl in ("sampler", "image"):  # a texture or image unit
        return dtype in ("INT", "INTARRAY")
    return glsl in GLSL_TYPES.get(dtype, set())


Getter = Callable[[DrawContext], Any]


MATRICES = ("PROJECTION", "MODEL", "VIEW", "TEXTURE", "VIEW_MODEL", "PROJECTION_VIEW_MODEL", "PROJECTION_VIEW",
            "TS05_PVM", "NORMAL")
CAMERA_DERIVED = {"VIEW_MATRIX": "view", "PROJECTION_MATRIX": "projection", "VIEW_INVERSE_MATRIX": "view_inverse",
                  "PROJECTION_INVERSE_MATRIX": "projection_inverse", "PROJECTION_VIEW_MATRIX": "projection_view",
                  "TS05_PVM_MATRIX": "ts05_pvm", "NORMALIZED_VIEW": "view_dir", "NORMALIZED_UP": "up",
                  "NORMALIZED_RIGHT": "right"}


def _renderer(v: m.ValueOf, rt) -> Getter:
    comp = v.component
    if comp in MATRICES:
        return lambda dc: dc.renderer_matrix(comp)
    def texture_count(dc) -> int:
        """The material's textures; a model's texture whose file is missing is not one (as in Nau3D,
        whose material then has no texture on that unit, though nauscat binds the neutral one)."""
        if dc.material is None:
            return 0
        res = dc.runtime.resources
        return sum(id(res.texture(tb.texture, tb.loc)) not in res.absent_textures for tb in dc.material.textures)

    special = {"TEXTURE_COUNT": texture_count,
               "LIGHT_COUNT": lambda dc: len(dc.lights), "FRAME_COUNT": lambda dc: dc.runtime.frame_count,
               "TIMER": lambda dc: dc.runtime.elapsed_seconds()}
    if comp in special:
        return special[comp]
    values = rt.renderer_values
    return lambda dc: values[comp]


def _camera(v: m.ValueOf, rt) -> Getter:
    comp, name = v.component, v.context
    if comp in CAMERA_DERIVED:
        attr = CAMERA_DERIVED[comp]
        if name == "CURRENT":
            return lambda dc: getattr(dc.matrices, attr)
        return lambda dc: getattr(rt.views.camera_matrices(name, dc.viewport), attr)
    if name == "CURRENT":
        return lambda dc: dc.camera.values[comp]
    return lambda dc: rt.cameras[name].values[comp]


def _light(v: m.ValueOf, rt) -> Getter:
    comp, vid = v.component, v.id
    if v.context != "CURRENT":
        return lambda dc: rt.lights[v.context].values[comp]

    def light_value(dc):
        if vid is None or vid >= len(dc.lights):
            return no_light_value(rt, comp, dc.pass_, vid)
        return dc.lights[vid].values[comp] if comp != "ID" else vid
    return light_value


def no_light_value(rt, comp: str, p: m.Pass, vid: int | None):
    """A LIGHT valueof whose id the pass has no light for: a warning, and the default."""
    rt.warn_once(f"pass '{p.full_name}' has {len(p.lights)} light(s) but a shader asks for LIGHT id {vid}", p.loc)
    return rt.project.registry["LIGHT"][comp].default


def _texture(v: m.ValueOf, rt) -> Getter:
    current = v.context == "CURRENT"

    def texture_value(dc):
        info = rt.texture_info(dc.material, v.id if current else None, None if current else v.context)
        return info.get(v.component, 0)
    return texture_value


def _texture_arrays(v: m.ValueOf, rt) -> Getter:
    """The current material's k-th <arrayOfTextures> (k = id): its units (SAMPLER_ARRAY) or first unit;
    for ARRAY_OF_IMAGE_TEXTURES its k-th <arrayOfImageTexture>'s image units."""
    k = v.id or 0
    images = v.type == "ARRAY_OF_IMAGE_TEXTURES"

    def array_value(dc):
        arrays = (dc.material.image_arrays if images else dc.material.arrays) if dc.material is not None else []
        if k >= len(arrays):
            rt.warn_once(f"valueof '{v.uniform}' asks for array of {'image ' if images else ''}textures {k} of "
                         f"material '{dc.material.name if dc.material else '?'}', which binds {len(arrays)}", v.loc)
            return [0] if v.component == "SAMPLER_ARRAY" else -1
        first, count = arrays[k]
        return list(range(first, first + count)) if v.component == "SAMPLER_ARRAY" else first
    return array_value


def _render_target(v: m.ValueOf, rt) -> Getter:
    comp = v.component
    if v.context != "CURRENT":
        return lambda dc: rt.project.render_target(v.context).values[comp]
    if comp == "SIZE":  # the real size, also for targets that follow the output
        return lambda dc: dc.viewport["ABSOLUTE_SIZE"] if dc.render_target else (0, 0)
    return lambda dc: dc.render_target.values[comp] if dc.render_target else (0, 0)


def _color(v: m.ValueOf, rt) -> Getter:
    comp, name = v.component, v.context
    if name == "CURRENT":
        return lambda dc: dc.material.color[comp]
    return lambda dc: rt.materials.get(name).color[comp]


def _viewport(v: m.ValueOf, rt) -> Getter:
    comp, name = v.component, v.context
    if name == "CURRENT":
        return lambda dc: dc.viewport[comp]
    return lambda dc: rt.views.viewport_values(name)[comp]


def _pass(v: m.ValueOf, rt) -> Getter:
    comp, name = v.component, v.context
    if name == "CURRENT":
        return lambda dc: dc.pass_values[comp]
    return lambda dc: rt.pass_values[name][comp]


# valueof type -> factory of getters: a new type is one entry here
GETTERS: dict[str, Callable[[m.ValueOf, Any], Getter]] = {
    "RENDERER": _renderer, "CAMERA": _camera, "LIGHT": _light, "TEXTURE": _texture, "RENDER_TARGET": _render_target,
    "COLOR": _color, "VIEWPORT": _viewport, "PASS": _pass,
    "TEXTURE_BINDING": lambda v, rt: (lambda dc: v.id if v.id is not None else 0),
    "SCENE": lambda v, rt: (lambda dc: rt.project.scenes[v.context].values[v.component]),
    "ARRAY_OF_TEXTURES_BINDING": _texture_arrays,
    "ARRAY_OF_IMAGE_TEXTURES": _texture_arrays,
    # images and buffers: render/buffers.py knows their values (GL enums for ENUM components)
    "IMAGE_TEXTURE": lambda v, rt: getters.image_getter(rt.gpu, v),
    "BUFFER": lambda v, rt: getters.buffer_getter(rt.gpu, v),
    "BUFFER_BINDING": lambda v, rt: getters.binding_getter(rt.gpu, v),
    "BUFFER_MATERIAL": lambda v, rt: getters.binding_getter(rt.gpu, v),
}


def make_getter(v: m.ValueOf, rt) -> Getter:
    """A function of the draw context giving the value this binding names."""
    factory = GETTERS.get(v.type)
    if factory is None:
        raise ShaderError(Diagnostic("error", f"valueof type {v.type} is not supported", v.loc))
    return factory(v, rt)


# what changes from one draw to the next; every other binding is constant during a pass
PER_DRAW = {("RENDERER", c) for c in ("MODEL", "VIEW_MODEL", "PROJECTION_VIEW_MODEL", "NORMAL", "TS05_PVM",
                                      "TEXTURE_COUNT")}


def is_per_draw(v: m.ValueOf) -> bool:
    return (v.type, v.component) in PER_DRAW or (v.context == "CURRENT" and v.type in (
        "COLOR", "TEXTURE", "ARRAY_OF_TEXTURES_BINDING", "IMAGE_TEXTURE", "BUFFER_BINDING", "BUFFER_MATERIAL",
        "ARRAY_OF_IMAGE_TEXTURES"))


def make_packer(dtype: str, glsl: str) -> Callable[[Any], bytes]:
    """The fastest correct way to turn this binding's values into uniform bytes, chosen once."""
    if glsl in ("mat4", "mat3", "mat2"):
        return lambda v: np.ascontiguousarray(np.asarray(v, dtype="f4").T).tobytes()
    if glsl == "float":
        return lambda v: struct.pack("f", v)
    if glsl in ("int", "sampler", "image", "bool"):
        return lambda v: struct.pack("i", int(v))
    if glsl == "uint":
        return lambda v: struct.pack("I", int(v))
    if glsl in ("vec2", "vec3", "vec4"):
        fmt, n = f"{glsl[-1]}f", int(glsl[-1])
        return lambda v: struct.pack(fmt, *tuple(v)[:n])
    return lambda v: _pack(v, dtype, glsl)


class Binding:
    """One uniform fed by one valueof. `per_draw` bindings are re-evaluated for every object; the
    others once per pass (`pass_key` shares them between materials)."""

    __slots__ = ("uniform", "getter", "pack", "per_draw", "pass_key", "uniform_key")

    def __init__(self, uniform, getter: Getter, v: m.ValueOf, glsl: str):
        self.uniform = uniform
        self.getter = getter
        self.pack = make_packer(v.dtype, glsl)
        if v.dtype == "INTARRAY":  # as many ints as the uniform array has elements
            n = max(1, int(getattr(uniform, "array_length", 1) or 1))
            self.pack = lambda vals, n=n: np.asarray((list(vals) + [0] * n)[:n], dtype="i4").tobytes()
        self.per_draw = is_per_draw(v)
        self.pass_key = (v.type, v.context, v.component, v.id, glsl)
        self.uniform_key = id(uniform)

    def bytes_for(self, dc: DrawContext) -> bytes:
        return self.pack(self.getter(dc))
