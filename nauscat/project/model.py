"""The typed project model. Pure data: no OpenGL, no file reading.

Objects with Nau3D attributes keep them in `values` (name -> parsed value), keyed exactly as the
registry names them, plus `explicit`: the attributes the file set, in document order.

A loaded project is immutable in use: the loader's last step freezes it all the way down (`freeze`:
tuples, read-only maps, no field assignable; project/base.py), and the runtime works on its own
copies (cameras, lights, pass attributes, materials). The material libraries' classes are in
library.py."""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from ..errors import Diagnostic, Location
from ..files import Access
from . import base
from .base import Attributed, Model  # noqa: F401
from .library import (Attachment, ArrayOfTextures, BufferBinding, BufferDef, ImageBinding,  # noqa: F401
                      MaterialDef, MaterialLib, RenderTargetDef, ShaderDef, StateDef, TextureBinding, TextureDef,
                      ValueOf, attachment_owner, library_item)

DEFAULT_LIB = "__nau_material_lib"


class Camera(Attributed):
    pass


class Light(Attributed):
    pass


class Viewport(Attributed):
    pass


@dataclass
class GeometryDef(Model):
    """A built-in primitive in a scene: BOX, SQUARE, SPHERE, GRID or AXIS."""

    name: str
    kind: str
    material: str
    values: dict[str, Any]  # SCENE_OBJECT transform + SPHERE/GRID parameters
    loc: Location


@dataclass
class ModelFile(Model):
    path: str
    loc: Location


@dataclass
class TerrainDef(Model):
    """`<terrain heightMap=>` in a scene: a grid of one vertex per height-map pixel, displaced by the
    image's luminance (nau/src/nau/geometry/terrain.cpp)."""

    name: str
    height_map: str  # resolved path of the image
    material: str
    values: dict[str, Any]  # SCENE_OBJECT transform
    loc: Location


@dataclass
class SceneBuffers(Model):
    """`<buffers name= primitive= [material=]>` in a scene: geometry drawn from library buffers
    (nau3d-format.md §4.2). Each vertex attribute is a buffer of vec4 floats, one per vertex (Nau3D's
    VertexData layout); `index`, if given, a buffer of uint32 indices."""

    name: str
    primitive: str  # TRIANGLES, POINTS, LINES, ... (nauscat's draw.MODES)
    material: str
    attributes: dict[str, str]  # vertex attribute name -> Lib::buffer
    index: str | None
    loc: Location


@dataclass
class Scene(Attributed):
    geometries: list[GeometryDef] = field(default_factory=list)
    files: list[ModelFile] = field(default_factory=list)
    params: tuple[str, ...] = ()
    terrains: list[TerrainDef] = field(default_factory=list)
    buffers: list[SceneBuffers] = field(default_factory=list)  # geometry from library buffers
    # model files --lenient let through though they cannot be drawn (missing, or a format not read)
    missing: list[tuple[str, Location]] = field(default_factory=list)


@dataclass
class CameraCondition(Model):
    """nauscat extension: a map applies only while the pass camera is outside (distance from the
    origin >= radius) or inside the sphere of `radius` — O'Neil's space/atmosphere shader switch."""

    side: str  # "outside" | "inside"
    radius: float | None  # a number, or
    radius_attribute: str | None  # the name of a RENDERER attribute holding it (e.g. fOuterRadius)

    def holds(self, distance: float, renderer_values: dict) -> bool:
        radius = self.radius if self.radius is not None else float(renderer_values[self.radius_attribute])
        return distance >= radius if self.side == "outside" else distance < radius


@dataclass
class MaterialMap(Model):
    from_material: str  # name, prefix* or *
    to_material: str  # qualified
    loc: Location
    condition: CameraCondition | None = None

    def matches(self, name: str) -> bool:
        return name_matches(self.from_material, name)


@dataclass
class InjectionMap(Model):
    to_material: str  # pattern of object materials to change
    state: str | None
    shader_from: str | None  # qualified material whose program + values are copied
    textures: list[TextureBinding]
    color_from: str | None
    color_parts: tuple[str, ...]
    loc: Location
    images: list[ImageBinding] = field(default_factory=list)
    buffers: list[BufferBinding] = field(default_factory=list)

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
    viewports: list[str] = field(default_factory=list)  # <viewports> with several: gl_ViewportIndex 0, 1, ...
    lights: list[str] = field(default_factory=list)
    render_target: str | None = None  # qualified
    material_maps: list[MaterialMap] = field(default_factory=list)
    injection_maps: list[InjectionMap] = field(default_factory=list)
    instances: int = 0
    scripts: dict[str, Script] = field(default_factory=dict)
    pre_process: list["ProcessItem"] = field(default_factory=list)  # run right before the pass draws
    post_process: list["ProcessItem"] = field(default_factory=list)  # and right after
    data: Any = None  # the pass class's own parsed fields (nauscat.passes: QuadData, ComputeData), or None

    @property
    def full_name(self) -> str:
        return f"{self.pipeline}#{self.name}"


@dataclass
class ProcessItem(Model):
    """One entry of a pass's `<preProcess>`/`<postProcess>`: a texture (CLEAR, CLEAR_LEVEL, MIPMAP)
    or a buffer (CLEAR), by qualified name."""

    kind: str  # "texture" | "buffer"
    name: str
    values: dict[str, Any]
    loc: Location


@dataclass
class Pipeline(Model):
    name: str
    passes: list[Pass]
    default_camera: str | None
    frame_count: int
    loc: Location
    scripts: dict[str, "Script"] = field(default_factory=dict)  # "pre" | "test" | "post"


@dataclass
class Script(Model):
    """A Python function where Nau3D called Lua: `<preScript file="x.py" script="fn"/>`."""

    kind: str  # "pre" | "test" | "post"
    path: str
    function: str
    test_mode: str  # RUN_IF | RUN_WHILE (test scripts)
    loc: Location


@dataclass(frozen=True)
class TimeSensor:
    """`<sensor class="TimeSensor">`: a fraction of its cycle, every frame once started (§4.7)."""

    name: str
    enabled: bool
    loop: bool
    seconds_to_start: float
    cycle_interval: float
    loc: Location


@dataclass(frozen=True)
class ProximitySensor:
    """`<sensor class="ProximitySensor">`: ENTER_TIME when a position it is sent (PROXIMITY) comes
    within the box `size` centred on `center`, EXIT_TIME when it leaves (§4.7)."""

    name: str
    enabled: bool
    center: tuple[float, float, float]
    size: tuple[float, float, float]
    loc: Location


@dataclass(frozen=True)
class Interpolator:
    """`<interpolator class="PositionInterpolator">`: vec4 key frames, linear between keys."""

    name: str
    keys: tuple[tuple[float, tuple[float, float, float, float]], ...]  # sorted by key
    loc: Location


@dataclass(frozen=True)
class Route:
    """`<route sender= receiver= eventOut= eventIn=/>`: one event forwarded as another."""

    name: str
    sender: str
    receiver: str
    event_out: str
    event_in: str
    loc: Location


@dataclass(frozen=True)
class Animation:
    """A project's sensors, interpolators and routes (Nau3D's events), the parts nauscat runs."""

    sensors: tuple[TimeSensor | ProximitySensor, ...] = ()
    interpolators: tuple[Interpolator, ...] = ()
    routes: tuple[Route, ...] = ()


@dataclass
class Tunable(Model):
    """nauscat extension: a constant that declares the values worth trying (`sweep="1 2 5 10"`), for
    `--error-budget` and studies; constants with the same `sweepGroup` vary together, value by value."""

    name: str
    values: tuple[float, ...]
    group: str | None
    loc: Location


@dataclass
class Project(Model):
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
    pipeline_mode: str = "RUN_DEFAULT"  # <pipelines mode=>: RUN_DEFAULT or RUN_ALL
    tunables: list[Tunable] = field(default_factory=list)  # constants that declare a sweep=
    access: Access = field(default_factory=Access)  # where its files may come from (the folder rule)
    # where each user attribute was declared: (object type, name) -> location (for lints' messages)
    attribute_locations: dict[tuple[str, str], Location] = field(default_factory=dict)
    animation: Animation | None = None  # <sensors>, <interpolators>, <routes>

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
    def material(self, qname: str) -> MaterialDef | None:
        return library_item(self.libraries, qname, "materials")

    def shader(self, qname: str) -> ShaderDef | None:
        return library_item(self.libraries, qname, "shaders")

    def state(self, qname: str) -> StateDef | None:
        return library_item(self.libraries, qname, "states")

    def texture(self, qname: str) -> TextureDef | None:
        return library_item(self.libraries, qname, "textures")

    def render_target(self, qname: str) -> RenderTargetDef | None:
        return library_item(self.libraries, qname, "render_targets")

    def buffer(self, qname: str) -> BufferDef | None:
        return library_item(self.libraries, qname, "buffers")

    def attachments(self) -> list[str]:
        """Qualified names of every render-target attachment in every library."""
        return [a.name for lib in self.libraries.values() for rt in lib.render_targets.values()
                for a in [*rt.colors, *([rt.depth] if rt.depth else [])]]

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

    def attachment_owner(self, texture_qname: str) -> tuple[RenderTargetDef, Attachment] | None:
        """The render target whose attachment is this texture, if any."""
        return attachment_owner(self.libraries, texture_qname)


def project_scripts(project: "Project") -> list[Script]:
    """Every script a project would run: its pipelines' and their passes', in document order."""
    out = []
    for pl in project.pipelines:
        out += list(pl.scripts.values())
        for p in pl.passes:
            out += list(p.scripts.values())
    return sorted(out, key=lambda s: (s.loc.path, s.loc.offset) if s.loc else ("", 0))


def pass_viewport(p: Pass, cameras: dict[str, Camera]) -> str | None:
    """The viewport a pass draws into when it has no render target: its own, else its camera's.
    `cameras` is the project's table, or a runtime's copies of it."""
    if p.viewport:
        return p.viewport
    cam = cameras.get(p.camera) if p.camera else None
    return cam.values.get("viewport") if cam else None


def freeze(project: Project) -> None:
    """Make a loaded project read-only, all the way down (project/frozen.py): rendering, scripts and
    the window change only the runtime's copies (a write into the model raises an error)."""
    base.freeze(project)
