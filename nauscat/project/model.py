"""The typed project model. Pure data: no OpenGL, no file reading.

Objects with Nau3D attributes keep them in `values` (name -> parsed value), keyed exactly as the
registry names them, plus `explicit`: the attributes the file set, in document order."""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from ..errors import Diagnostic, Location

DEFAULT_LIB = "__nau_material_lib"


@dataclass
class Attributed:
    name: str
    type_name: str
    values: dict[str, Any]
    loc: Location | None = None
    explicit: list[str] = field(default_factory=list)

    def __getitem__(self, key: str) -> Any:
        return self.values[key]

    def get(self, key: str, default: Any = None) -> Any:
        return self.values.get(key, default)


class Camera(Attributed):
    pass


class Light(Attributed):
    pass


class Viewport(Attributed):
    pass


@dataclass
class GeometryDef:
    """A built-in primitive in a scene: BOX, SQUARE, SPHERE, GRID or AXIS."""

    name: str
    kind: str
    material: str
    values: dict[str, Any]  # SCENE_OBJECT transform + SPHERE/GRID parameters
    loc: Location


@dataclass
class ModelFile:
    path: str
    loc: Location


@dataclass
class Scene(Attributed):
    geometries: list[GeometryDef] = field(default_factory=list)
    files: list[ModelFile] = field(default_factory=list)
    params: tuple[str, ...] = ()


@dataclass
class ValueOf:
    uniform: str
    type: str
    context: str  # "CURRENT" or an object name
    component: str
    id: int | None
    block: str | None
    dtype: str  # the component's data type, from the registry
    loc: Location


@dataclass
class ShaderDef:
    name: str  # qualified Lib::name
    stages: dict[str, list[str]]  # 'vs' | 'gs' | 'ps' | ... -> source files, in concatenation order
    loc: Location


@dataclass
class TextureBinding:
    unit: int
    texture: str  # qualified texture name
    sampler: dict[str, Any]
    loc: Location


@dataclass
class MaterialDef:
    name: str  # qualified
    color: dict[str, Any]
    shader: str | None  # qualified shader name
    values: list[ValueOf]
    textures: list[TextureBinding]
    state: str | None  # qualified state name
    loc: Location | None
    library: str = ""

    def clone(self, name: str) -> "MaterialDef":
        return MaterialDef(name, dict(self.color), self.shader, list(self.values),
                           list(self.textures), self.state, self.loc, self.library)


@dataclass
class StateDef(Attributed):
    pass


@dataclass
class TextureDef(Attributed):
    filename: str | None = None
    mipmap: bool = False


@dataclass
class Attachment:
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
class MaterialLib:
    name: str
    path: str
    render_targets: dict[str, RenderTargetDef] = field(default_factory=dict)
    textures: dict[str, TextureDef] = field(default_factory=dict)
    states: dict[str, StateDef] = field(default_factory=dict)
    shaders: dict[str, ShaderDef] = field(default_factory=dict)
    materials: dict[str, MaterialDef] = field(default_factory=dict)


@dataclass
class CameraCondition:
    """nauscat extension: a map applies only while the pass camera is outside (distance from the
    origin >= radius) or inside the sphere of `radius` — O'Neil's space/atmosphere shader switch."""

    side: str  # "outside" | "inside"
    radius: float | None  # a number, or
    radius_attribute: str | None  # the name of a RENDERER attribute holding it (e.g. fOuterRadius)

    def holds(self, distance: float, renderer_values: dict) -> bool:
        radius = self.radius if self.radius is not None else float(renderer_values[self.radius_attribute])
        return distance >= radius if self.side == "outside" else distance < radius


@dataclass
class MaterialMap:
    from_material: str  # name, prefix* or *
    to_material: str  # qualified
    loc: Location
    condition: CameraCondition | None = None

    def matches(self, name: str) -> bool:
        return name_matches(self.from_material, name)


@dataclass
class InjectionMap:
    to_material: str  # pattern of object materials to change
    state: str | None
    shader_from: str | None  # qualified material whose program + values are copied
    textures: list[TextureBinding]
    color_from: str | None
    color_parts: tuple[str, ...]
    loc: Location

    def matches(self, name: str) -> bool:
        return name_matches(self.to_material, name)


def name_matches(pattern: str, name: str) -> bool:
    """Nau3D's material-name patterns: exact, '*' for all, or a prefix ending with '*'."""
    if pattern == "*":
        return True
    if pattern.endswith("*"):
        return name.startswith(pattern[:-1])
    return pattern == name


@dataclass
class Pass(Attributed):
    pipeline: str = ""
    pass_class: str = "default"
    mode: str = "RUN_ALWAYS"
    scenes: list[str] = field(default_factory=list)
    camera: str | None = None
    viewport: str | None = None
    lights: list[str] = field(default_factory=list)
    render_target: str | None = None  # qualified
    material_maps: list[MaterialMap] = field(default_factory=list)
    injection_maps: list[InjectionMap] = field(default_factory=list)
    quad_texture: str | None = None
    quad_material: str | None = None
    instances: int = 0
    scripts: dict[str, Script] = field(default_factory=dict)

    @property
    def full_name(self) -> str:
        return f"{self.pipeline}#{self.name}"


@dataclass
class Pipeline:
    name: str
    passes: list[Pass]
    default_camera: str | None
    frame_count: int
    loc: Location
    scripts: dict[str, "Script"] = field(default_factory=dict)  # "pre" | "test" | "post"


@dataclass
class Script:
    """A Python function where Nau3D called Lua: `<preScript file="x.py" script="fn"/>`."""

    kind: str  # "pre" | "test" | "post"
    path: str
    function: str
    test_mode: str  # RUN_IF | RUN_WHILE (test scripts)
    loc: Location


@dataclass
class Project:
    name: str
    path: str
    width: int
    height: int
    constants: dict[str, float]
    registry: dict  # type name -> AttrSet (with this project's user attributes)
    user_values: dict[str, dict[str, Any]]  # type name -> user attribute -> value (RENDERER, PASS defaults...)
    scenes: dict[str, Scene]
    viewports: dict[str, Viewport]
    cameras: dict[str, Camera]
    lights: dict[str, Light]
    libraries: dict[str, MaterialLib]
    pipelines: list[Pipeline]
    active_pipeline: str
    diagnostics: list[Diagnostic] = field(default_factory=list)
    files: list[str] = field(default_factory=list)  # every file read, for hashing and change detection

    @property
    def pipeline(self) -> Pipeline:
        for p in self.pipelines:
            if p.name == self.active_pipeline:
                return p
        raise KeyError(self.active_pipeline)

    def get_pipeline(self, name: str | None) -> Pipeline:
        if name is None:
            return self.pipeline
        for p in self.pipelines:
            if p.name == name:
                return p
        raise KeyError(name)

    @property
    def warnings(self) -> list[Diagnostic]:
        return [d for d in self.diagnostics if d.severity == "warning"]

    # ---- library lookups (qualified names: "Lib::item")
    def _lib_item(self, qname: str, kind: str):
        lib, _, item = qname.partition("::")
        library = self.libraries.get(lib)
        return getattr(library, kind).get(item) if library else None

    def material(self, qname: str) -> MaterialDef | None:
        return self._lib_item(qname, "materials")

    def shader(self, qname: str) -> ShaderDef | None:
        return self._lib_item(qname, "shaders")

    def state(self, qname: str) -> StateDef | None:
        return self._lib_item(qname, "states")

    def texture(self, qname: str) -> TextureDef | None:
        return self._lib_item(qname, "textures")

    def render_target(self, qname: str) -> RenderTargetDef | None:
        return self._lib_item(qname, "render_targets")

    def attachments(self) -> list[str]:
        """Qualified names of every render-target attachment in every library."""
        return [a.name for lib in self.libraries.values() for rt in lib.render_targets.values()
                for a in rt.colors + ([rt.depth] if rt.depth else [])]

    def find_attachment(self, name: str) -> str | None:
        """The qualified attachment for a short or qualified name; None when there is none.
        Raises KeyError listing the candidates when a short name is ambiguous."""
        names = self.attachments()
        if "::" in name:
            return name if name in names else None
        matches = [n for n in names if n.partition("::")[2] == name]
        if len(matches) > 1:
            raise KeyError(f"'{name}' is ambiguous: {', '.join(matches)}; give the qualified name")
        return matches[0] if matches else None

    def effective_viewport(self, p: "Pass") -> str | None:
        """The viewport a pass draws into when it has no render target: its own, else its camera's."""
        if p.viewport:
            return p.viewport
        cam = self.cameras.get(p.camera) if p.camera else None
        return cam.values.get("viewport") if cam else None

    def attachment_owner(self, texture_qname: str) -> tuple[RenderTargetDef, Attachment] | None:
        """The render target whose attachment is this texture, if any."""
        lib = self.libraries.get(texture_qname.partition("::")[0])
        if lib is None:
            return None
        for rt in lib.render_targets.values():
            for att in rt.colors + ([rt.depth] if rt.depth else []):
                if att.name == texture_qname:
                    return rt, att
        return None
