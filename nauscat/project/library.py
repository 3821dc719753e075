"""The model of material libraries: shaders, materials and their bindings (textures, images,
buffers, the values shaders read), states, textures, buffers and render targets; and the lookups of
`Lib::item` names. Pure data, read-only once loaded (base.py)."""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from ..errors import Location
from .base import Attributed, Model


@dataclass
class ValueOf(Model):
    uniform: str
    type: str
    context: str  # "CURRENT" or an object name
    component: str
    id: int | None
    block: str | None
    dtype: str  # the component's data type, from the registry
    loc: Location


@dataclass
class ShaderDef(Model):
    name: str  # qualified Lib::name
    stages: dict[str, list[str]]  # 'vs' | 'gs' | 'ps' | ... -> source files, in concatenation order
    loc: Location


@dataclass
class TextureBinding(Model):
    unit: int
    texture: str  # qualified texture name
    sampler: dict[str, Any]
    loc: Location


@dataclass
class ImageBinding(Model):
    """A texture bound to an image unit (`<imageTextures><imageTexture UNIT= texture=>`): the
    IMAGE_TEXTURE attributes ACCESS, LEVEL, INTERNAL_FORMAT (None: the texture's own), CLEAR."""

    unit: int
    texture: str  # qualified texture name
    values: dict[str, Any]
    loc: Location


@dataclass
class BufferBinding(Model):
    """A buffer bound to an indexed binding point (`<buffers><buffer name=>` in a material or an
    injection map): the BUFFER_BINDING attributes TYPE (SHADER_STORAGE, ATOMIC_COUNTER, UNIFORM)
    and BINDING_POINT."""

    buffer: str  # qualified buffer name
    values: dict[str, Any]
    loc: Location

    @property
    def point(self) -> int:
        return int(self.values["BINDING_POINT"])

    @property
    def kind(self) -> str:
        return self.values["TYPE"]


@dataclass
class MaterialDef(Model):
    name: str  # qualified
    color: dict[str, Any]
    shader: str | None  # qualified shader name
    values: list[ValueOf]
    textures: list[TextureBinding]
    state: str | None  # qualified state name
    loc: Location | None
    library: str = ""
    # <arraysOfTextures>: (first unit, texture count) of each array the material binds, in order (the
    # id of an ARRAY_OF_TEXTURES_BINDING valueof); the textures themselves are in `textures`
    arrays: list[tuple[int, int]] = field(default_factory=list)
    images: list[ImageBinding] = field(default_factory=list)
    buffers: list[BufferBinding] = field(default_factory=list)
    # <arraysOfImageTexture>: (first image unit, count) of each array, in order (the id of an
    # ARRAY_OF_IMAGE_TEXTURES valueof); the image bindings themselves are in `images`
    image_arrays: list[tuple[int, int]] = field(default_factory=list)

    def clone(self, name: str) -> "MaterialDef":
        """A copy under another name, its colours writable (a runtime's or loader's own material)."""
        return MaterialDef(name, dict(self.color), self.shader, list(self.values),
                           list(self.textures), self.state, self.loc, self.library, list(self.arrays),
                           list(self.images), list(self.buffers), list(self.image_arrays))


@dataclass
class StateDef(Attributed):
    pass


@dataclass
class TextureDef(Attributed):
    filename: str | None = None
    mipmap: bool = False
    faces: tuple[str, ...] = ()  # a <cubeMap>: its six files, +X -X +Y -Y +Z -Z
    # the file is missing and the project says what then: "lenient" (a declared texture, --lenient) or
    # "model" (named by a model's material, as map_Kd): a warning and a neutral 1x1 white texture
    fallback: str | None = None
    named_by: str | None = None  # the file that names it (a model's MTL), for messages


@dataclass
class ArrayOfTextures(Model):
    """`<arrayOfTextures name=T>` in a library: TEXTURE_COUNT empty textures `Lib::T_0`, `Lib::T_1`, ..."""

    name: str  # qualified
    textures: list[str]  # qualified names of its textures
    loc: Location


@dataclass
class BufferDef(Attributed):
    """A material library's `<buffer>`: BUFFER attributes (SIZE in bytes, DIM, CLEAR), the field
    types of its `<structure>` (registry data-type names), the file of its initial content."""

    fields: list[str] = field(default_factory=list)
    filename: str | None = None

    @property
    def size(self) -> int:
        return int(self.values["SIZE"])


@dataclass
class Attachment(Model):
    name: str  # qualified texture name the attachment becomes
    internal_format: str
    loc: Location


@dataclass
class RenderTargetDef(Attributed):
    colors: list[Attachment] = field(default_factory=list)
    depth: Attachment | None = None
    follows_output: bool = False  # nauscat extension size="output": as large as the output

    @property
    def size(self) -> tuple[int, int]:
        w, h = self.values["SIZE"]
        return int(w), int(h)


@dataclass
class MaterialLib(Model):
    name: str
    path: str
    render_targets: dict[str, RenderTargetDef] = field(default_factory=dict)
    textures: dict[str, TextureDef] = field(default_factory=dict)
    states: dict[str, StateDef] = field(default_factory=dict)
    shaders: dict[str, ShaderDef] = field(default_factory=dict)
    materials: dict[str, MaterialDef] = field(default_factory=dict)
    arrays_of_textures: dict[str, ArrayOfTextures] = field(default_factory=dict)
    buffers: dict[str, BufferDef] = field(default_factory=dict)




def library_item(libraries: dict[str, MaterialLib], qname: str, kind: str):
    """The item `Lib::name` of `kind` ("materials", "shaders", ...) in `libraries`, or None."""
    lib, _, item = qname.partition("::")
    library = libraries.get(lib)
    return getattr(library, kind).get(item) if library else None


def attachment_owner(libraries: dict[str, MaterialLib], texture_qname: str):
    """(render target, attachment) whose attachment is the texture `Lib::name`, or None."""
    lib = libraries.get(texture_qname.partition("::")[0])
    if lib is None:
        return None
    for rt in lib.render_targets.values():
        for att in [*rt.colors, *([rt.depth] if rt.depth else [])]:
            if att.name == texture_qname:
                return rt, att
    return None
