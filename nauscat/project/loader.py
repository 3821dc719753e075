"""Build a `model.Project` from a project file and its material libraries, validating as we go.

Follows Nau3D's load order (nau3d-format.md §4, §13.3). Every problem is collected, so one run
reports them all; `lenient` demotes what Nau3D would tolerate or what only matters at render time
(unknown tags, missing shader/model files, scripts) to warnings. No OpenGL here.
"""
from __future__ import annotations

import math
import os
from typing import Any, Callable

from ..errors import Diagnostics, LoadError, Location
from . import model as m
from .registry import (DATA_TYPES, PASS_CLASSES_KNOWN, PASS_CLASSES_SUPPORTED, RUN_MODES, SHADOW_PASS_CLASSES,
                       USER_DATA_TYPES,
                       VALUEOF_NEEDS_ID, VALUEOF_TYPES_SUPPORTED, AttrDef, AttrSet, new_registry)
from .values import ValueProblem, parse_bool, parse_float, parse_int
from .xmlread import Node, read_file

BUILTIN_DIR = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "builtin")
BUILTIN_MLIB = os.path.join(BUILTIN_DIR, "nauSystem.mlib")
MODEL_FORMATS_SUPPORTED = (".obj",)
MODEL_FORMATS_KNOWN = (".3ds", ".dae", ".fbx", ".blend", ".ply", ".lwo", ".stl", ".cob", ".scn", ".nbo", ".xml",
                       ".patch")
MAX_TARGET_SIDE = 16384  # GL_MAX_TEXTURE_SIZE on llvmpipe; the runtime re-checks against the context


def load(path: str, *, lenient: bool = False, strict: bool = False,
         defines: dict[str, float] | None = None) -> m.Project:
    """Load a project. Raises LoadError listing every error found (warnings ride along).

    `defines` overrides the project's `<constants>` (like `-D NAME=VALUE` on the command line);
    naming a constant the project does not define is an error."""
    loader = _Loader(lenient=lenient, strict=strict)
    loader.defines = dict(defines or {})
    return loader.load_project(path)


def load_library(path: str, *, lenient: bool = False, strict: bool = False) -> m.MaterialLib:
    """Load one material library on its own (constants and user attributes are then empty)."""
    loader = _Loader(lenient=lenient, strict=strict)
    loader.standalone = True  # no project: light names and constants it would define are unknown
    loader._load_builtin()
    lib = loader.load_mlib(path, None)
    loader.diag.raise_if_errors()
    return lib


ROOT_MARKER = ".nauscat-root"


def project_root(project_dir: str) -> str:
    """The project's folder: its file's folder, or the nearest parent holding a `.nauscat-root`
    file (a tree of scenes sharing shaders, like this repository)."""
    here = os.path.realpath(project_dir)
    folder = here
    while True:
        if os.path.exists(os.path.join(folder, ROOT_MARKER)):
            return folder
        parent = os.path.dirname(folder)
        if parent == folder:
            return here
        folder = parent


def resolve_path(base_dir: str, rel: str) -> tuple[str, bool]:
    """Join a Nau path (maybe with Windows '\\') to its base; fall back to a case-insensitive match,
    since Nau3D projects were written on Windows. Returns (path, exists)."""
    rel = rel.replace("\\", "/")
    path = os.path.normpath(os.path.join(base_dir, rel))
    if os.path.exists(path):
        return path, True
    current = os.path.normpath(base_dir) if not os.path.isabs(rel) else os.sep
    for part in rel.split("/"):
        if part in ("", "."):
            continue
        if part == "..":
            current = os.path.dirname(current)
            continue
        candidate = os.path.join(current, part)
        if not os.path.exists(candidate):
            try:
                matches = [e for e in os.listdir(current) if e.lower() == part.lower()]
            except OSError:
                return path, False
            if not matches:
                return path, False
            candidate = os.path.join(current, matches[0])
        current = candidate
    return current, True


def _suggest(word: str, choices) -> str:
    import difflib

    close = difflib.get_close_matches(word, list(choices), n=1, cutoff=0.6)
    if not close and word.upper() in choices:
        close = [word.upper()]
    return f" (did you mean '{close[0]}'?)" if close else ""


def _valid(choices) -> str:
    choices = list(choices)
    return "valid: " + (", ".join(choices) if choices else "(none)")


class _Loader:
    def __init__(self, lenient: bool, strict: bool):
        self.diag = Diagnostics(lenient=lenient)
        self.strict = strict
        self.constants: dict[str, float] = {}
        self.registry = new_registry()
        self.user_values: dict[str, dict[str, Any]] = {}
        self.libraries: dict[str, m.MaterialLib] = {}
        self.files: list[str] = []
        self.lights: dict[str, m.Light] = {}
        self.project_dir = "."
        self.deferred: list[Callable[[], None]] = []
        self.standalone = False
        self.root: str | None = None  # the project's folder, for the outside-the-folder check
        self.defines: dict[str, float] = {}
        self.user_locations: dict[tuple[str, str], Location] = {}

    # ------------------------------------------------------------------ generic helpers
    def err(self, msg: str, loc: Location | None, demotable: bool = False) -> None:
        self.diag.error(msg, loc, demotable=demotable)

    def check_attrs(self, node: Node, allowed=(), required=(), ignored=()) -> None:
        """Unknown XML attributes are errors (lenient: warnings); `ignored` ones are Nau3D legacy."""
        for name in required:
            if name not in node.attrs:
                self.err(f"<{node.tag}> needs the attribute '{name}'", node.loc)
        known = set(allowed) | set(required)
        for name in node.attrs:
            if name in known:
                continue
            if name in ignored:
                self.diag.warning(f"attribute '{name}' on <{node.tag}> is ignored, as in Nau3D", node.attr_loc(name))
                continue
            self.err(f"unknown attribute '{name}' on <{node.tag}>{_suggest(name, known)}; {_valid(sorted(known))}",
                     node.attr_loc(name), demotable=True)

    def unknown_child(self, child: Node, parent: Node, valid) -> None:
        self.err(f"unknown tag <{child.tag}> in <{parent.tag}>{_suggest(child.tag, valid)}; {_valid(valid)}",
                 child.loc, demotable=True)

    def number(self, node: Node, attr: str, kind: str = "float", default=None):
        raw = node.get(attr)
        if raw is None:
            return default
        try:
            if kind == "float":
                return parse_float(raw, self.constants)
            if kind == "bool":
                return parse_bool(raw)
            value = parse_int(raw, self.constants)
            if kind == "uint" and value < 0:
                raise ValueProblem(f"'{raw}' is negative; a non-negative integer is expected")
            return value
        except ValueProblem as exc:
            self.err(f"attribute '{attr}' of <{node.tag}>: {exc}", node.attr_loc(attr))
            return default

    def read_value(self, node: Node, adef: AttrDef, extra: tuple[str, ...] = ()):
        """Read the value of an attribute child tag, by the attribute's data type (§3.1)."""
        dtype = adef.dtype
        n = DATA_TYPES.get(dtype, 1)
        scalar_kind = "int" if dtype.startswith("I") else "uint" if dtype.startswith("UI") else \
            "bool" if dtype.startswith("B") else "float"
        try:
            if dtype == "STRING":
                self.check_attrs(node, required=("name",), allowed=("fromLibrary",) + extra)
                return node.get("name")
            if dtype == "ENUM":
                self.check_attrs(node, required=("value",), allowed=extra, ignored=("mipmap",))
                raw = node.get("value")
                if raw is None:
                    return None
                if raw not in adef.options:
                    self.err(f"<{node.tag}> value '{raw}' is not allowed{_suggest(raw, adef.options)}; "
                             f"{_valid(adef.options)}", node.attr_loc("value"))
                    return None
                return raw
            if n == 1:
                self.check_attrs(node, required=("value",), allowed=extra)
                kind = {"FLOAT": "float", "DOUBLE": "float", "INT": "int", "UINT": "uint", "BOOL": "bool"}[dtype]
                value = self.number(node, "value", kind)
            else:
                value = self._read_vector(node, dtype, n, scalar_kind, extra)
            if value is None:
                return None
            self._range_check(node, adef, value)
            return value
        except ValueProblem as exc:  # pragma: no cover - number() already reports
            self.err(str(exc), node.loc)
            return None

    def _read_vector(self, node: Node, dtype: str, n: int, kind: str, extra: tuple[str, ...] = ()):
        if n == 2:
            names = ("width", "height") if "width" in node.attrs or "height" in node.attrs else ("x", "y")
            self.check_attrs(node, required=names, allowed=extra)
            parts = [self.number(node, a, kind) for a in names]
        elif dtype == "VEC4":
            # x|r, y|g, z|b required; w|a optional and 0 when omitted (Nau3D's rule)
            groups = (("x", "r"), ("y", "g"), ("z", "b"), ("w", "a"))
            self.check_attrs(node, allowed=[a for g in groups for a in g] + list(extra))
            parts = []
            for idx, group in enumerate(groups):
                present = [a for a in group if a in node.attrs]
                if not present:
                    if idx == 3:
                        parts.append(0.0)
                        continue
                    self.err(f"<{node.tag}> needs the attribute '{group[0]}' (or '{group[1]}')", node.loc)
                    return None
                parts.append(self.number(node, present[0], kind))
        else:
            names = ("x", "y", "z", "w")[:n]
            self.check_attrs(node, required=names, allowed=extra)
            parts = [self.number(node, a, kind) for a in names]
        if any(p is None for p in parts):
            return None
        return tuple(parts)

    def _range_check(self, node: Node, adef: AttrDef, value) -> None:
        values = value if isinstance(value, tuple) else (value,)
        for v in values:
            if isinstance(v, bool):
                continue
            if (adef.min is not None and v < adef.min) or (adef.max is not None and v > adef.max):
                lo = adef.min if adef.min is not None else "-inf"
                hi = adef.max if adef.max is not None else "inf"
                self.err(f"<{node.tag}> value {v:g} is out of range [{lo}, {hi}]", node.loc)
                return

    def read_props(self, parent: Node, attrset: AttrSet, obj: m.Attributed, structural=(),
                   setter: Callable[[str, Any], None] | None = None, legacy: dict[str, str] | None = None) -> None:
        """Apply every attribute child tag of `parent` to `obj`, in document order (§3.1)."""
        for child in parent.children:
            if child.tag in structural:
                continue
            if legacy and child.tag in legacy:
                self.err(legacy[child.tag], child.loc)
                continue
            adef = attrset.defs.get(child.tag)
            if adef is None:
                self.unknown_child(child, parent, list(structural) + attrset.writable_names())
                continue
            if adef.readonly:
                self.err(f"<{child.tag}> is read-only in {attrset.type_name.lower()} objects; it can be read "
                         f"with <valueof> but not set", child.loc)
                continue
            value = self.read_value(child, adef)
            if value is None:
                continue
            obj.values[child.tag] = value
            obj.explicit.append(child.tag)
            if setter:
                setter(child.tag, value)

    def new_object(self, cls, type_name: str, node: Node, **extra):
        values = self.registry[type_name].defaults()
        return cls(node.get("name", ""), type_name, values, node.loc, [], **extra)

    def qualify(self, name: str, from_library: str | None, current_lib: str | None) -> str:
        if "::" in name:
            return name
        if from_library:
            return f"{from_library}::{name}"
        return f"{current_lib or m.DEFAULT_LIB}::{name}"

    def find_file(self, base_dir: str, rel: str, node: Node, attr: str, what: str) -> str | None:
        path, exists = resolve_path(base_dir, rel)
        if not exists:
            self.err(f"{what} not found: '{rel}' (looked for {path})", node.attr_loc(attr), demotable=True)
            return None
        if not os.path.isfile(path):
            kind = "a directory" if os.path.isdir(path) else "not a regular file"
            self.err(f"{what} '{rel}' is {kind} ({path})", node.attr_loc(attr))
            return None
        self.check_inside(path, rel, node, attr, what)
        return path

    def check_inside(self, path: str, rel: str, node: Node, attr: str, what: str) -> None:
        """A file outside the project's folder is reported: a warning, an error with --strict."""
        if self.root is None:
            return
        real = os.path.realpath(path)
        if os.path.commonpath([self.root, real]) != self.root:
            message = (f"{what} '{rel}' leads outside the project's folder {self.root} (to {real}); put a "
                       f"'{ROOT_MARKER}' file in a common parent folder to allow it")
            if self.strict:
                self.err(message, node.attr_loc(attr))
            else:
                self.diag.warning(message, node.attr_loc(attr))

    def read_root(self, path: str) -> Node | None:
        try:
            root = read_file(path, strict=self.strict)
        except LoadError as exc:
            self.diag.items.extend(exc.diagnostics)
            return None
        self.files.append(path)
        return root

    # ------------------------------------------------------------------ project
    def _load_builtin(self) -> None:
        root, self.root = self.root, None  # nauscat's own library lives with nauscat, not the project
        lib = self.load_mlib(BUILTIN_MLIB, None, builtin=True)
        self.root = root
        if lib is not None:
            lib.name = m.DEFAULT_LIB

    def load_project(self, path: str) -> m.Project:
        path = os.path.abspath(path)
        self.project_dir = os.path.dirname(path)
        self.root = project_root(self.project_dir)
        root = self.read_root(path)
        if root is None:
            self.diag.raise_if_errors()
        if root.tag != "project":
            if root.tag.lower() == "materiallib":
                self.err("this is a material library (.mlib), not a project: load the project that names it",
                         root.loc)
            else:
                self.err(f"the root element must be <project>, found <{root.tag}>", root.loc)
            self.diag.raise_if_errors()
        self._load_builtin()
        self.check_attrs(root, required=("name",), allowed=("width", "height"))
        width = self.number(root, "width", "int", 512) or 512
        height = self.number(root, "height", "int", 512) or 512
        if width <= 0 or height <= 0:
            width, height = 512, 512  # Nau3D's rule for a size <= 0
        for child in root.children:
            if child.tag not in ("assets", "pipelines", "interface"):
                self.unknown_child(child, root, ["assets", "pipelines", "interface"])
        scenes: dict[str, m.Scene] = {}
        viewports: dict[str, m.Viewport] = {}
        cameras: dict[str, m.Camera] = {}
        assets = root.find("assets")
        if assets is not None:
            scenes, viewports, cameras = self.load_assets(assets)
        pipelines_node = root.find("pipelines")
        pipelines: list[m.Pipeline] = []
        active = ""
        if pipelines_node is None:
            self.err("the project has no <pipelines>: nothing would be drawn", root.loc)
        else:
            pipelines, active = self.load_pipelines(pipelines_node)
            self.add_light_cameras(pipelines, cameras)
        project = m.Project(
            name=root.get("name", ""), path=path, width=width, height=height, constants=dict(self.constants),
            registry=self.registry, user_values=self.user_values, scenes=scenes, viewports=viewports,
            cameras=cameras, lights=self.lights, libraries=self.libraries, pipelines=pipelines,
            active_pipeline=active, files=self.files)
        self.validate(project)
        self.check_oneil_fit(project)
        self.diag.raise_if_errors()
        project.diagnostics = list(self.diag.items)
        return project

    # ------------------------------------------------------------------ assets
    ASSET_TAGS = ("constants", "aliases", "stringAliases", "attributes", "scenes", "viewports", "cameras", "lights",
                  "events", "atomics", "materialLibs", "physicsLibs", "sensors", "routes", "interpolators")

    def load_assets(self, assets: Node):
        self.check_attrs(assets)
        for child in assets.children:
            if child.tag not in self.ASSET_TAGS:
                self.unknown_child(child, assets, self.ASSET_TAGS)

        def each(tag):
            for section in assets.findall(tag):
                yield section

        for section in list(each("constants")) + list(each("aliases")):
            for c in section.children:
                if c.tag not in ("constant", "alias"):
                    self.unknown_child(c, section, ["constant", "alias"])
                    continue
                self.check_attrs(c, required=("name", "value"), ignored=("type",))
                value = self.number(c, "value", "float")
                if value is not None and c.get("name"):
                    self.constants[c.get("name")] = value
        for name, value in self.defines.items():
            if name not in self.constants:
                self.err(f"-D {name}: the project defines no constant '{name}'; constants: "
                         f"{', '.join(sorted(self.constants)) or '(none)'}", assets.loc)
            else:
                self.constants[name] = float(value)
        for section in each("stringAliases"):
            self.diag.warning("<stringAliases> has no effect (Nau3D never loads it either)", section.loc)
        for section in each("attributes"):
            for c in self._items(section, "attribute", check=False):
                self.load_user_attribute(c)
        for tag in ("physicsLibs",):
            for section in each(tag):
                self.err("physics libraries need Nau3D's Bullet or PhysX plugins, which nauscat does not have",
                         section.loc)
        scenes: dict[str, m.Scene] = {}
        for section in each("scenes"):
            self.check_attrs(section)
            for c in self._items(section, "scene", check=False):
                scene = self.load_scene(c)
                if scene:
                    self.define(scenes, scene.name, scene, c, "scene")
        viewports: dict[str, m.Viewport] = {}
        for section in each("viewports"):
            for c in self._items(section, "viewport", check=False):
                self.check_attrs(c, required=("name",), ignored=("fixed",))
                vp = self.new_object(m.Viewport, "VIEWPORT", c)

                def vp_setter(name, value, vp=vp):
                    if name in ("ORIGIN", "SIZE"):
                        vp.values["FULL"] = False

                self.read_props(c, self.registry["VIEWPORT"], vp, setter=vp_setter)
                self.define(viewports, vp.name, vp, c, "viewport")
        for section in each("lights"):
            for c in self._items(section, "light", check=False):
                self.check_attrs(c, required=("name",), ignored=("type",))
                light = self.new_object(m.Light, "LIGHT", c)
                self._apply_user_defaults(light, "LIGHT")

                def light_setter(name, value, light=light):
                    if name == "POSITION":
                        light.values["POSITION"] = value[:3] + (1.0,)
                    elif name == "DIRECTION":
                        d = value[:3] + (0.0,)
                        light.values["DIRECTION"] = d
                        length = math.sqrt(sum(x * x for x in d[:3]))
                        light.values["NORMALIZED_DIRECTION"] = tuple(x / length for x in d[:3]) + (0.0,) \
                            if length > 0 else d

                self.read_props(c, self.registry["LIGHT"], light, setter=light_setter)
                self.define(self.lights, light.name, light, c, "light")
        cameras: dict[str, m.Camera] = {}
        for section in each("cameras"):
            for c in self._items(section, "camera", check=False):
                cam = self.load_camera(c)
                self.define(cameras, cam.name, cam, c, "camera")
        for tag in ("sensors", "routes", "interpolators", "events"):
            for section in each(tag):
                self.err(f"<{tag}> (Nau3D animation events) is not supported", section.loc, demotable=True)
        for section in each("atomics"):
            self.diag.warning("<atomics> (GUI atomic-counter labels) is ignored", section.loc)
        for section in each("materialLibs"):
            self.check_attrs(section)
            for c in section.children:
                self.check_attrs(c, required=("filename",))
                if not c.get("filename"):
                    continue
                path = self.find_file(self.project_dir, c.get("filename"), c, "filename", "material library")
                if path:
                    self.load_mlib(path, c)
        return scenes, viewports, cameras

    def define(self, table: dict, name: str, obj, node: Node, what: str) -> None:
        if not name:
            return
        if name in table:
            self.diag.warning(f"{what} '{name}' is defined again; this definition replaces the earlier one",
                              node.loc)
        table[name] = obj

    def load_user_attribute(self, c: Node) -> None:
        if "data" not in c.attrs and "context" in c.attrs:
            # legacy form: context = object type, type = data type (nau3d-format.md §4.1)
            obj_type, dtype = c.get("context"), c.get("type")
            self.check_attrs(c, required=("name", "context", "type"), allowed=("value", "x", "y", "z", "w"))
            self.diag.warning("legacy <attribute context= type=> form: write type=OBJECT data=DATATYPE", c.loc)
        else:
            self.check_attrs(c, required=("name", "type", "data"), allowed=("value", "x", "y", "z", "w"))
            obj_type, dtype = c.get("type"), c.get("data")
        name = c.get("name")
        if not name or not obj_type or not dtype:
            return
        if obj_type not in self.registry:
            self.err(f"attribute type '{obj_type}' is not an object type{_suggest(obj_type, self.registry)}; "
                     f"{_valid(sorted(self.registry))}", c.attr_loc("type"))
            return
        if dtype not in USER_DATA_TYPES:
            self.err(f"attribute data type '{dtype}' is not supported{_suggest(dtype, USER_DATA_TYPES)}; "
                     f"{_valid(USER_DATA_TYPES)}", c.attr_loc("data" if "data" in c.attrs else "type"))
            return
        attrset = self.registry[obj_type]
        if name in attrset and not attrset[name].user:
            self.err(f"attribute '{name}' already exists in {obj_type} as a built-in attribute", c.attr_loc("name"))
            return
        adef = AttrDef(name, dtype, user=True)
        has_value = any(a in c.attrs for a in ("value", "x", "y", "z", "w"))
        default = self.read_value(c, adef, extra=("type", "name", "data", "context")) if has_value else None
        if default is None:
            n = DATA_TYPES[dtype]
            zero = False if dtype.startswith("B") else 0 if dtype[0] in "IU" else 0.0
            default = zero if n == 1 else tuple([zero] * n)
        previous = attrset.defs.get(name)
        if previous is not None and (previous.dtype != dtype or previous.default != default):
            self.diag.warning(f"user attribute {obj_type}.{name} is redefined", c.loc)
        attrset.add(name, dtype, default, user=True)
        self.user_values.setdefault(obj_type, {})[name] = default
        self.user_locations[(obj_type, name)] = c.loc

    def _apply_user_defaults(self, obj: m.Attributed, type_name: str) -> None:
        for name, value in self.user_values.get(type_name, {}).items():
            obj.values.setdefault(name, value)

    def load_camera(self, c: Node) -> m.Camera:
        self.check_attrs(c, required=("name",), ignored=("type",))
        cam = self.new_object(m.Camera, "CAMERA", c)
        self._apply_user_defaults(cam, "CAMERA")
        v = cam.values

        def set_view_from_angles():
            zx, el = v["ZX_ANGLE"], v["ELEVATION_ANGLE"]
            v["VIEW"] = (math.cos(el) * math.sin(zx), math.sin(el), math.cos(el) * math.cos(zx), 0.0)

        def setter(name, value):
            if name == "POSITION":
                v["POSITION"] = value[:3] + (1.0,)
            elif name == "VIEW":
                d = value[:3]
                length = math.sqrt(sum(x * x for x in d))
                if length == 0:
                    self.err("camera VIEW direction has zero length", c.loc)
                    return
                d = tuple(x / length for x in d)
                v["VIEW"] = d + (0.0,)
                v["ZX_ANGLE"] = math.atan2(d[0], d[2])
                v["ELEVATION_ANGLE"] = math.asin(max(-1.0, min(1.0, d[1])))
            elif name == "LOOK_AT_POINT":
                v["LOOK_AT_POINT"] = value[:3] + (1.0,)
                d = tuple(value[i] - v["POSITION"][i] for i in range(3))
                if all(abs(x) < 1e-12 for x in d):
                    self.err("camera LOOK_AT_POINT equals its POSITION: no view direction", c.loc)
                    return
                setter("VIEW", d + (0.0,))
            elif name in ("ZX_ANGLE", "ELEVATION_ANGLE"):
                set_view_from_angles()
            elif name == "UP":
                v["UP"] = value[:3] + (0.0,)

        for child in c.children:
            if child.tag == "projection":
                allowed = ("TYPE", "FOV", "NEAR", "FAR", "LEFT", "RIGHT", "BOTTOM", "TOP")
                self.check_attrs(child, allowed=allowed)
                for a in allowed:
                    if a not in child.attrs:
                        continue
                    if a == "TYPE":
                        if child.get(a) not in ("PERSPECTIVE", "ORTHO"):
                            self.err(f"projection TYPE '{child.get(a)}' is not allowed; valid: PERSPECTIVE, ORTHO",
                                     child.attr_loc(a))
                            continue
                        v[a] = child.get(a)
                    else:
                        value = self.number(child, a, "float")
                        if value is not None:
                            self._range_check(child, self.registry["CAMERA"][a], value)
                            v[a] = value
                    cam.explicit.append(a)
        self.read_props(c, self.registry["CAMERA"], cam, structural=("projection",), setter=setter)
        self.check_projection(cam, c)
        return cam

    def check_projection(self, cam: m.Camera, node: Node) -> None:
        """A projection that cannot be inverted is refused here, at the camera, not at render time."""
        v = cam.values
        if v["TYPE"] == "PERSPECTIVE":
            if not (v["NEAR"] > 0 and v["FAR"] > v["NEAR"]):
                self.err(f"camera '{cam.name}': a perspective camera needs 0 < NEAR < FAR; it has NEAR {v['NEAR']:g}, "
                         f"FAR {v['FAR']:g}", node.loc)
        elif v["LEFT"] == v["RIGHT"] or v["BOTTOM"] == v["TOP"] or v["NEAR"] == v["FAR"]:
            self.err(f"camera '{cam.name}': an orthographic camera needs LEFT != RIGHT, BOTTOM != TOP and NEAR != FAR",
                     node.loc)

    def load_scene(self, c: Node) -> m.Scene | None:
        self.check_attrs(c, required=("name",), allowed=("type", "filename", "param", "physicsMaterial"),
                         ignored=("class",))
        scene = self.new_object(m.Scene, "SCENE", c)
        scene.params = tuple(p for p in c.get("param", "").replace(",", " ").split() if p)
        for p in scene.params:
            if p not in ("UNITIZE", "SWAP_YZ", "USE_ADJACENCY"):
                self.diag.warning(f"scene param '{p}' is unknown; valid: UNITIZE, SWAP_YZ, USE_ADJACENCY", c.loc)
        if c.get("filename"):
            if c.children:
                self.diag.warning("with filename= the scene's child tags are ignored, as in Nau3D", c.loc)
            self.add_model_file(scene, c.get("filename"), c, "filename")
            return scene
        structural = ("geometry", "terrain", "buffers", "file", "folder")
        self.read_props(c, self.registry["SCENE"], scene, structural=structural)
        for child in c.children:
            if child.tag == "geometry":
                g = self.load_geometry(child)
                if g:
                    scene.geometries.append(g)
            elif child.tag == "file":
                self.check_attrs(child, required=("name",), allowed=("material",))
                if child.get("name"):
                    self.add_model_file(scene, child.get("name"), child, "name")
            elif child.tag == "folder":
                self.check_attrs(child, required=("name",))
                folder, exists = resolve_path(self.project_dir, child.get("name", ""))
                if exists and not os.path.isdir(folder):
                    self.err(f"<folder name='{child.get('name')}'> is not a folder ({folder})", child.attr_loc("name"))
                    continue
                if not exists:
                    self.err(f"model folder not found: '{child.get('name')}' (looked for {folder})",
                             child.attr_loc("name"), demotable=True)
                    continue
                for entry in sorted(os.listdir(folder)):
                    if os.path.splitext(entry)[1].lower() in MODEL_FORMATS_SUPPORTED:
                        scene.files.append(m.ModelFile(os.path.join(folder, entry), child.loc))
            elif child.tag == "terrain":
                self.err("<terrain> (height-map terrain) is not supported", child.loc)
            elif child.tag == "buffers":
                self.err("<buffers> scenes (geometry from buffers) are not supported", child.loc)
        return scene

    def add_model_file(self, scene: m.Scene, rel: str, node: Node, attr: str) -> None:
        ext = os.path.splitext(rel)[1].lower()
        if ext not in MODEL_FORMATS_SUPPORTED:
            known = "a format nauscat does not read" if ext in MODEL_FORMATS_KNOWN else "an unknown format"
            self.err(f"model '{rel}' is {known} ('{ext or 'no extension'}'); nauscat reads: "
                     f"{', '.join(MODEL_FORMATS_SUPPORTED)}" + (" (lenient: it will not be drawn)"
                                                               if self.diag.lenient else ""),
                     node.attr_loc(attr), demotable=True)
            return
        path = self.find_file(self.project_dir, rel, node, attr, "model file")
        if path:
            scene.files.append(m.ModelFile(path, node.attr_loc(attr)))

    GEOMETRY_KINDS = {"BOX": (), "SQUARE": (), "SPHERE": ("SLICES", "STACKS"), "GRID": ("LENGTH", "DIVISIONS"),
                      "AXIS": ()}

    def load_geometry(self, c: Node) -> m.GeometryDef | None:
        kind = c.get("type")
        params = self.GEOMETRY_KINDS.get(kind or "", ())
        lower_hint = {p.lower(): p for p in ("SLICES", "STACKS", "LENGTH", "DIVISIONS")}
        for name in c.attrs:
            if name in lower_hint:
                self.err(f"attribute '{name}' on <geometry> must be upper case: '{lower_hint[name]}' "
                         "(Nau3D rejects it too)", c.attr_loc(name))
        self.check_attrs(c, required=("name", "type"), allowed=("material",) + params + tuple(lower_hint))
        if kind not in self.GEOMETRY_KINDS:
            if kind:
                self.err(f"geometry type '{kind}' is not allowed{_suggest(kind, self.GEOMETRY_KINDS)}; "
                         f"{_valid(self.GEOMETRY_KINDS)}", c.attr_loc("type"))
            return None
        obj = m.Attributed(c.get("name", ""), "SCENE_OBJECT", self.registry["SCENE_OBJECT"].defaults(), c.loc)
        self.read_props(c, self.registry["SCENE_OBJECT"], obj)
        values = obj.values
        if kind in ("SPHERE", "GRID"):
            table = self.registry[kind]
            values.update(table.defaults())
            for p in params:
                if p in c.attrs:
                    adef = table[p]
                    value = self.number(c, p, "uint" if adef.dtype == "UINT" else "float")
                    if value is not None:
                        if adef.min is not None and value < adef.min:
                            self.err(f"{kind} {p}={value} is too small; the minimum is {adef.min:g}",
                                     c.attr_loc(p))
                            continue
                        if adef.max is not None and value > adef.max:
                            self.err(f"{kind} {p}={value} is too large; the maximum is {adef.max:g}",
                                     c.attr_loc(p))
                            continue
                        values[p] = value
        material = c.get("material") or ("__Light Grey" if kind != "AXIS" else "__Light Grey")
        return m.GeometryDef(obj.name, kind, material, values, c.loc)

    # ------------------------------------------------------------------ material libraries
    MLIB_SECTIONS = ("renderTargets", "textures", "states", "shaders", "buffers", "arraysOfTextures", "materials")

    def load_mlib(self, path: str, ref: Node | None, builtin: bool = False) -> m.MaterialLib | None:
        root = self.read_root(path)
        if root is None:
            return None
        if root.tag.lower() == "physicslib":
            self.err("physics libraries (.plib) need Nau3D's Bullet or PhysX plugins, which nauscat does not have",
                     root.loc)
            return None
        if root.tag.lower() != "materiallib":
            self.err(f"a material library's root element is <materialLib>, found <{root.tag}>", root.loc)
            return None
        self.check_attrs(root, required=("name",))
        name = m.DEFAULT_LIB if builtin else root.get("name", "")
        lib = self.libraries.get(name)
        if lib is None:
            lib = m.MaterialLib(name, path)
            self.libraries[name] = lib
        base = os.path.dirname(path)
        for child in root.children:
            if child.tag not in self.MLIB_SECTIONS:
                self.unknown_child(child, root, self.MLIB_SECTIONS)
        # sections in Nau3D's fixed order, whatever the file order
        for section in root.findall("renderTargets"):
            for c in self._items(section, "renderTarget"):
                rt = self.load_render_target(c, lib)
                if rt:
                    lib.render_targets[rt.name] = rt
        for section in root.findall("textures"):
            for c in section.children:
                if c.tag == "texture":
                    tex = self.load_texture(c, base, lib)
                    if tex:
                        lib.textures[tex.name] = tex
                elif c.tag == "cubeMap":
                    self.err("<cubeMap> textures are not supported", c.loc, demotable=True)
                else:
                    self.unknown_child(c, section, ["texture", "cubeMap"])
        for section in root.findall("states"):
            for c in self._items(section, "state"):
                self.check_attrs(c, required=("name",))
                st = self.new_object(m.StateDef, "STATE", c)
                self.read_props(c, self.registry["STATE"], st)
                lib.states[st.name] = st
        for section in root.findall("shaders"):
            for c in self._items(section, "shader"):
                sh = self.load_shader(c, base, lib)
                if sh:
                    lib.shaders[sh.name.partition("::")[2]] = sh
        for tag in ("buffers", "arraysOfTextures"):
            for section in root.findall(tag):
                self.diag.warning(f"<{tag}> in a material library is not supported and is ignored", section.loc)
        for section in root.findall("materials"):
            for c in self._items(section, "material"):
                mat = self.load_material(c, lib, builtin)
                if mat:
                    lib.materials[mat.name.partition("::")[2]] = mat
        return lib

    def _items(self, section: Node, tag: str, allowed=(), check: bool = True):
        """The children of `section` named `tag`; any other child is an unknown tag."""
        if check:
            self.check_attrs(section, allowed=allowed)
        for c in section.children:
            if c.tag != tag:
                self.unknown_child(c, section, [tag])
                continue
            yield c

    def load_render_target(self, c: Node, lib: m.MaterialLib) -> m.RenderTargetDef | None:
        self.check_attrs(c, required=("name",), allowed=("size",))
        rt = self.new_object(m.RenderTargetDef, "RENDER_TARGET", c)
        self.read_props(c, self.registry["RENDER_TARGET"], rt, structural=("colors", "depth", "depthStencil"))
        if "size" in c.attrs:
            # nauscat extension: a target that follows the output size (--size), e.g. an HDR buffer
            if c.get("size") != "output":
                self.err(f"renderTarget size='{c.get('size')}' is not allowed; valid: output", c.attr_loc("size"))
            elif c.find("SIZE") is not None:
                self.err("give either size=\"output\" or a <SIZE/>, not both", c.attr_loc("size"))
            rt.follows_output = True
        elif c.find("SIZE") is None:
            self.err(f"render target '{rt.name}' needs a <SIZE width= height=/>", c.loc)
        elif "SIZE" in rt.explicit:
            w, h = rt.values["SIZE"]
            if w <= 0 or h <= 0 or w > MAX_TARGET_SIDE or h > MAX_TARGET_SIDE:
                self.err(f"render target '{rt.name}' SIZE {w}x{h} is out of range: each side must be in "
                         f"[1, {MAX_TARGET_SIDE}]", c.loc)
        for v in rt.values["CLEAR_VALUES"]:
            if not -1e30 < v < 1e30:
                self.err("CLEAR_VALUES must be finite", c.loc)
        if rt.values["SAMPLES"] > 1:
            self.err("multisampled render targets (SAMPLES > 1) are not supported", c.loc, demotable=True)
        if rt.values["LAYERS"] > 1:
            self.err("layered render targets (LAYERS > 1) are not supported", c.loc, demotable=True)
        from .registry import INTERNAL_FORMATS

        colour_formats = [f for f in INTERNAL_FORMATS if not f.startswith("DEPTH")]
        depth_formats = [f for f in INTERNAL_FORMATS if f.startswith("DEPTH")]
        for child in c.children:
            if child.tag == "colors":
                for att in child.children:
                    if att.tag == "cubemap":
                        self.err("cube-map render targets are not supported", att.loc, demotable=True)
                        continue
                    if att.tag != "color":
                        self.unknown_child(att, child, ["color", "cubemap"])
                        continue
                    self.check_attrs(att, required=("name", "internalFormat"), ignored=("format", "type"))
                    fmt = att.get("internalFormat")
                    if fmt and fmt not in colour_formats:
                        self.err(f"colour internalFormat '{fmt}' is not allowed{_suggest(fmt, colour_formats)}; "
                                 f"{_valid(colour_formats)}", att.attr_loc("internalFormat"))
                        continue
                    if att.get("name") and fmt:
                        rt.colors.append(m.Attachment(f"{lib.name}::{att.get('name')}", fmt, att.loc))
            elif child.tag in ("depth", "depthStencil"):
                if rt.depth is not None:
                    self.err("a render target has at most one depth attachment", child.loc)
                    continue
                self.check_attrs(child, required=("name",), allowed=("internalFormat",), ignored=("noreadandwrite",))
                default_fmt = "DEPTH32F_STENCIL8" if child.tag == "depthStencil" else "DEPTH_COMPONENT24"
                fmt = child.get("internalFormat", default_fmt)
                if fmt not in depth_formats:
                    self.err(f"depth internalFormat '{fmt}' is not allowed; {_valid(depth_formats)}",
                             child.attr_loc("internalFormat"))
                    continue
                if child.get("name"):
                    rt.depth = m.Attachment(f"{lib.name}::{child.get('name')}", fmt, child.loc)
        if not rt.colors and rt.depth is None:
            self.err(f"render target '{rt.name}' has neither <colors> nor <depth>", c.loc)
        return rt

    def load_texture(self, c: Node, base: str, lib: m.MaterialLib) -> m.TextureDef | None:
        if c.get("filename"):
            self.check_attrs(c, required=("name", "filename"), allowed=("mipmap",))
            tex = self.new_object(m.TextureDef, "TEXTURE", c)
            tex.mipmap = bool(self.number(c, "mipmap", "bool", False))
            tex.filename = self.find_file(base, c.get("filename"), c, "filename", "texture image")
            if tex.filename is None:
                tex.filename = resolve_path(base, c.get("filename"))[0]
            return tex
        self.check_attrs(c, required=("name",))
        tex = self.new_object(m.TextureDef, "TEXTURE", c)
        self.read_props(c, self.registry["TEXTURE"], tex)
        tex.mipmap = bool(tex.values.get("MIPMAP"))
        if tex.values["WIDTH"] > MAX_TARGET_SIDE or tex.values["HEIGHT"] > MAX_TARGET_SIDE:
            self.err(f"texture '{tex.name}' is larger than {MAX_TARGET_SIDE} on a side", c.loc)
        return tex

    STAGES = ("vs", "tc", "te", "gs", "ps", "cs", "ts", "ms")

    def load_shader(self, c: Node, base: str, lib: m.MaterialLib) -> m.ShaderDef | None:
        self.check_attrs(c, required=("name",), allowed=self.STAGES)
        stages: dict[str, list[str]] = {}
        for stage in self.STAGES:
            if c.get(stage):
                path = self.find_file(base, c.get(stage), c, stage, "shader file")
                stages[stage] = [path or resolve_path(base, c.get(stage))[0]]
        for child in c.children:
            if child.tag not in self.STAGES:
                self.unknown_child(child, c, self.STAGES)
                continue
            for f in self._items(child, "file", check=False):
                self.check_attrs(f, required=("name",))
                if f.get("name"):
                    path = self.find_file(base, f.get("name"), f, "name", "shader file")
                    stages.setdefault(child.tag, []).append(path or resolve_path(base, f.get("name"))[0])
        if not any(s in stages for s in ("vs", "cs", "ms")):
            self.err(f"shader '{c.get('name')}' needs a vertex shader (vs=), or cs= / ms=", c.loc)
        if "cs" in stages and len(stages) > 1:
            self.err("a compute shader (cs=) cannot be mixed with other stages", c.loc)
        for stage in ("cs", "ts", "ms"):
            if stage in stages:
                self.diag.warning(f"shader '{c.get('name')}': {stage} stages are not supported; a pass that uses "
                                  "this shader will be refused", c.attr_loc(stage))
        return m.ShaderDef(f"{lib.name}::{c.get('name')}", stages, c.loc)

    MATERIAL_TAGS = ("color", "textures", "imageTextures", "arraysOfImageTexture", "state", "buffers",
                     "arraysOfTextures", "shader")

    def load_material(self, c: Node, lib: m.MaterialLib, builtin: bool) -> m.MaterialDef | None:
        self.check_attrs(c, required=("name",))
        qname = f"{lib.name}::{c.get('name')}"
        default_lib = self.libraries.get(m.DEFAULT_LIB)
        base_mat = default_lib.materials.get("__nauDefault") if default_lib else None
        if base_mat is not None:
            mat = base_mat.clone(qname)
        else:
            mat = m.MaterialDef(qname, self.registry["COLOR"].defaults(), None, [], [], None, c.loc)
        mat.loc, mat.library = c.loc, lib.name
        for child in c.children:
            tag = child.tag
            if tag == "color":
                col = m.Attributed("", "COLOR", mat.color, child.loc)
                self.check_attrs(child)
                self.read_props(child, self.registry["COLOR"], col)
            elif tag == "textures":
                self.check_attrs(child)
                mat.textures = [t for t in mat.textures if False]  # a material lists its own textures
                for t in self._items(child, "texture", check=False):
                    binding = self.load_texture_binding(t, lib.name, "UNIT")
                    if binding:
                        mat.textures.append(binding)
            elif tag == "state":
                self.check_attrs(child, required=("name",), allowed=("fromLibrary",))
                if child.get("name"):
                    mat.state = self.qualify(child.get("name"), child.get("fromLibrary"), lib.name)
                    self.later(lambda s=mat.state, n=child: self.require_state(s, n))
            elif tag == "shader":
                self.check_attrs(child, required=("name",), allowed=("fromLibrary",))
                if child.get("name"):
                    mat.shader = self.qualify(child.get("name"), child.get("fromLibrary"), lib.name)
                    self.later(lambda s=mat.shader, n=child: self.require_shader(s, n))
                mat.values = []
                for v in self._items(child, "values", check=False):
                    for vo in self._items(v, "valueof", check=False):
                        value = self.load_valueof(vo)
                        if value:
                            mat.values.append(value)
            elif tag in ("imageTextures", "arraysOfImageTexture", "buffers", "arraysOfTextures"):
                self.err(f"materials with <{tag}> are not supported (image load/store, SSBOs and texture arrays "
                         "are not implemented)", child.loc, demotable=True)
            else:
                self.unknown_child(child, c, self.MATERIAL_TAGS)
        return mat

    def load_texture_binding(self, t: Node, lib_name: str, unit_attr: str) -> m.TextureBinding | None:
        self.check_attrs(t, required=("name", unit_attr), allowed=("fromLibrary",))
        unit = self.number(t, unit_attr, "int")
        if unit is None or not t.get("name"):
            return None
        if not 0 <= unit < 32:
            self.err(f"texture unit {unit} is out of range [0, 31]", t.attr_loc(unit_attr))
            return None
        sampler = m.Attributed("", "TEXTURE_SAMPLER", self.registry["TEXTURE_SAMPLER"].defaults(), t.loc)
        self.read_props(t, self.registry["TEXTURE_SAMPLER"], sampler)
        qname = self.qualify(t.get("name"), t.get("fromLibrary"), lib_name)
        self.later(lambda: self.require_texture(qname, t))
        return m.TextureBinding(unit, qname, {k: sampler.values[k] for k in sampler.explicit}, t.loc)

    def load_valueof(self, vo: Node) -> m.ValueOf | None:
        self.check_attrs(vo, required=("uniform", "type", "component"), allowed=("context", "id", "block"))
        type_name, component = vo.get("type"), vo.get("component")
        if not type_name or not component or not vo.get("uniform"):
            return None
        if type_name not in self.registry:
            self.err(f"valueof type '{type_name}' is not an object type{_suggest(type_name, self.registry)}; "
                     f"{_valid(VALUEOF_TYPES_SUPPORTED)}", vo.attr_loc("type"))
            return None
        attrset = self.registry[type_name]
        if component not in attrset:
            self.err(f"valueof component '{component}' is not an attribute of {type_name}"
                     f"{_suggest(component, attrset.defs)}; {_valid(attrset.defs)}", vo.attr_loc("component"))
            return None
        if type_name not in VALUEOF_TYPES_SUPPORTED:
            self.err(f"valueof type '{type_name}' is not supported by nauscat; supported: "
                     f"{', '.join(VALUEOF_TYPES_SUPPORTED)}", vo.attr_loc("type"), demotable=True)
            return None
        context = vo.get("context", "CURRENT")
        vid = self.number(vo, "id", "int") if "id" in vo.attrs else None
        if context == "CURRENT" and type_name in VALUEOF_NEEDS_ID and vid is None:
            self.err(f"valueof '{vo.get('uniform')}' of type {type_name} with context CURRENT needs an id= "
                     "(the pass light number or texture unit)", vo.loc)
            return None
        if type_name == "LIGHT" and context != "CURRENT" and context not in self.lights and not self.standalone:
            self.err(f"valueof context '{context}' is not a light; defined lights: "
                     f"{', '.join(self.lights) or '(none)'}", vo.attr_loc("context"))
        if vo.get("block"):
            self.err("uniform blocks (block=) are not supported yet", vo.attr_loc("block"), demotable=True)
            return None
        return m.ValueOf(vo.get("uniform"), type_name, context, component, vid, vo.get("block"),
                         attrset[component].dtype, vo.loc)

    # deferred checks, run once everything is loaded
    def later(self, fn: Callable[[], None]) -> None:
        self.deferred.append(fn)

    def require_state(self, qname: str, node: Node) -> None:
        if self._lib_get(qname, "states") is None:
            self.err(f"state '{qname}' is not defined{self._defined_in(qname, 'states')}", node.loc)

    def require_shader(self, qname: str, node: Node) -> None:
        if self._lib_get(qname, "shaders") is None:
            self.err(f"shader '{qname}' is not defined{self._defined_in(qname, 'shaders')}", node.loc)

    def require_texture(self, qname: str, node: Node) -> None:
        if self._lib_get(qname, "textures") is None and not self._is_attachment(qname):
            self.err(f"texture '{qname}' is neither a texture nor a render-target attachment"
                     f"{self._defined_in(qname, 'textures')}", node.loc)

    def _is_attachment(self, qname: str) -> bool:
        lib = self.libraries.get(qname.partition("::")[0])
        return bool(lib) and any(a.name == qname for rt in lib.render_targets.values()
                                 for a in rt.colors + ([rt.depth] if rt.depth else []))

    def _lib_get(self, qname: str, kind: str):
        lib_name, _, item = qname.partition("::")
        lib = self.libraries.get(lib_name)
        return getattr(lib, kind).get(item) if lib else None

    def _defined_in(self, qname: str, kind: str) -> str:
        lib_name = qname.partition("::")[0]
        lib = self.libraries.get(lib_name)
        if lib is None:
            return f"; library '{lib_name}' is not loaded (loaded: {', '.join(self.libraries)})"
        items = list(getattr(lib, kind))
        if kind == "textures":
            items += [a.name.partition("::")[2] for rt in lib.render_targets.values()
                      for a in rt.colors + ([rt.depth] if rt.depth else [])]
        return f"{_suggest(qname.partition('::')[2], items)}; defined in '{lib_name}': {', '.join(items) or '(none)'}"

    # ------------------------------------------------------------------ pipelines
    def load_pipelines(self, node: Node) -> tuple[list[m.Pipeline], str]:
        if node.get("mode", "RUN_DEFAULT") not in ("RUN_DEFAULT", "RUN_ALL"):
            self.err(f"pipelines mode '{node.get('mode')}' is not allowed; valid: RUN_DEFAULT, RUN_ALL",
                     node.attr_loc("mode"))
        pipelines = []
        for c in self._items(node, "pipeline", allowed=("default", "mode")):
            self.check_attrs(c, required=("name",), allowed=("defaultCamera", "frameCount"), ignored=("default",))
            pipeline = m.Pipeline(c.get("name", ""), [], c.get("defaultCamera"),
                                  self.number(c, "frameCount", "uint", 0) or 0, c.loc)
            for child in c.children:
                if child.tag == "pass":
                    p = self.load_pass(child, c.get("name", ""), c.get("defaultCamera"))
                    if p:
                        pipeline.passes.append(p)
                elif child.tag in ("preScript", "testScript", "postScript"):
                    self.load_script(child, pipeline)
                else:
                    self.unknown_child(child, c, ["pass", "preScript", "testScript", "postScript"])
            if not pipeline.passes:
                self.err(f"pipeline '{c.get('name')}' has no usable <pass>", c.loc)
            pipelines.append(pipeline)
        names = [p.name for p in pipelines]
        active = node.get("default") or (names[0] if names else "")
        if node.get("default") and node.get("default") not in names:
            self.err(f"default pipeline '{node.get('default')}' is not defined; pipelines: {', '.join(names)}",
                     node.attr_loc("default"))
        return pipelines, active

    def add_light_cameras(self, pipelines: list[m.Pipeline], cameras: dict) -> None:
        """A shadow-map pass owns a light camera, 'pipeline#pass-LightCam', as in Nau3D; the runtime
        fits it to the scene each frame (orthographic for a directional light)."""
        registry = self.registry["CAMERA"]
        for pl in pipelines:
            for p in pl.passes:
                if p.pass_class not in SHADOW_PASS_CLASSES:
                    continue
                if not p.lights:
                    self.err(f"shadow-map pass '{p.full_name}' needs a <lights><light name=../></lights>: its "
                             "light camera looks from the first light", p.loc)
                name = f"{p.full_name}-LightCam"
                values = registry.defaults()
                values["TYPE"] = "ORTHO"
                cameras[name] = m.Camera(name, "CAMERA", values, p.loc, [])

    def load_script(self, node: Node, owner) -> None:
        """Python scripts where Nau3D had Lua: a .py file and a function name. Lua is refused."""
        allowed = ("file", "script") + (("TEST_MODE",) if node.tag == "testScript" else ())
        self.check_attrs(node, required=("file", "script"), allowed=allowed)
        rel = node.get("file", "")
        if rel.lower().endswith(".lua"):
            self.err(f"<{node.tag} file='{rel}'>: Lua scripts are not run by nauscat; write the function "
                     f"'{node.get('script', '')}' in Python (a .py file) with getAttr/setAttr", node.attr_loc("file"),
                     demotable=True)
            return
        if not rel.lower().endswith(".py"):
            self.err(f"<{node.tag} file='{rel}'>: scripts are Python files (.py)", node.attr_loc("file"))
            return
        mode = node.get("TEST_MODE", "RUN_IF")
        if mode not in ("RUN_IF", "RUN_WHILE"):
            self.err(f"TEST_MODE '{mode}' is not allowed; valid: RUN_IF, RUN_WHILE", node.attr_loc("TEST_MODE"))
            return
        kind = node.tag[:-len("Script")]
        if kind in owner.scripts:
            self.err(f"a second <{node.tag}>: one of each per pipeline or pass", node.loc)
            return
        path = self.find_file(self.project_dir, rel, node, "file", "script file")
        if path:
            owner.scripts[kind] = m.Script(kind, path, node.get("script", ""), mode, node.loc)

    PASS_TAGS = ("mode", "testScript", "preScript", "postScript", "preProcess", "postProcess", "scenes", "texture",
                 "material", "materials", "viewport", "viewports", "renderTarget", "lights", "injectionMaps",
                 "materialMaps")

    def load_pass(self, c: Node, pipeline: str, default_camera: str | None = None) -> m.Pass | None:
        self.check_attrs(c, required=("name",), allowed=("class",), ignored=("axis",))
        cls = c.get("class", "default")
        if cls not in PASS_CLASSES_SUPPORTED:
            if cls in PASS_CLASSES_KNOWN:
                self.err(f"pass '{c.get('name')}' of class '{cls}' cannot run: {PASS_CLASSES_KNOWN[cls]}; "
                         f"nauscat runs classes: {', '.join(PASS_CLASSES_SUPPORTED)}", c.attr_loc("class"))
            else:
                self.err(f"pass class '{cls}' is unknown{_suggest(cls, PASS_CLASSES_SUPPORTED)}; valid: "
                         f"{', '.join(PASS_CLASSES_SUPPORTED)} (recognised but unsupported: "
                         f"{', '.join(PASS_CLASSES_KNOWN)})", c.attr_loc("class"))
            return None
        p = self.new_object(m.Pass, "PASS", c, pipeline=pipeline, pass_class=cls)
        self._apply_user_defaults(p, "PASS")
        legacy = {"color": "<color clear=..> is the old pass syntax Nau3D no longer reads; write "
                           "<COLOR_CLEAR value=false/>"}
        self.read_props(c, self.registry["PASS"], p, structural=self.PASS_TAGS, setter=None, legacy=legacy)
        p.camera = p.values.get("camera")
        for child in c.children:
            tag = child.tag
            if tag == "mode":
                self.check_attrs(child, required=("value",))
                mode = child.get("value")
                if mode not in RUN_MODES:
                    self.err(f"pass mode '{mode}' is not allowed{_suggest(mode or '', RUN_MODES)}; "
                             f"{_valid(RUN_MODES)}", child.attr_loc("value"))
                else:
                    p.mode = mode
                    p.values["RUN_MODE"] = mode
            elif tag in ("testScript", "preScript", "postScript"):
                self.load_script(child, p)
            elif tag in ("preProcess", "postProcess"):
                self.err(f"<{tag}> (texture/buffer clears and mipmaps around a pass) is not supported",
                         child.loc, demotable=True)
            elif tag == "scenes":
                self.check_attrs(child, allowed=("instances",), ignored=())
                if "drawIndirectBuffer" in child.attrs:
                    self.err("drawIndirectBuffer is not supported", child.attr_loc("drawIndirectBuffer"))
                p.instances = self.number(child, "instances", "uint", 0) or 0
                for s in self._items(child, "scene", check=False):
                    self.check_attrs(s, required=("name",))
                    if s.get("name"):
                        p.scenes.append(s.get("name"))
            elif tag == "texture":
                if cls != "quad":
                    self.err("<texture> in a pass is only for quad passes", child.loc)
                    continue
                self.check_attrs(child, required=("name",), allowed=("fromLibrary",))
                if child.get("name"):
                    p.quad_texture = self.qualify(child.get("name"), child.get("fromLibrary"), None)
                    self.later(lambda q=p.quad_texture, n=child: self.require_texture(q, n))
            elif tag == "material":
                if cls != "quad":
                    self.err("<material> in a pass is only for quad (or compute) passes", child.loc)
                    continue
                self.check_attrs(child, required=("name", "fromLibrary"))
                if child.get("name"):
                    p.quad_material = self.qualify(child.get("name"), child.get("fromLibrary"), None)
                    self.later(lambda q=p.quad_material, n=child: self.require_material(q, n))
            elif tag == "materials":
                self.err("<materials> in a pass is for mesh passes, which nauscat does not run", child.loc)
            elif tag == "viewport":
                self.check_attrs(child, required=("name",))
                p.viewport = child.get("name")
            elif tag == "viewports":
                names = [v.get("name") for v in child.children if v.tag == "viewport"]
                if len(names) > 1:
                    self.err("several viewports in one pass (for gl_ViewportIndex) are not supported", child.loc,
                             demotable=True)
                p.viewport = names[0] if names else None
            elif tag == "renderTarget":
                self.check_attrs(child, allowed=("name", "fromLibrary", "sameas"))
                if child.get("sameas"):
                    self.later(lambda p=p, n=child: self.resolve_sameas(p, n, pipeline))
                elif child.get("name"):
                    p.render_target = self.qualify(child.get("name"), child.get("fromLibrary"), None)
                    self.later(lambda q=p.render_target, n=child: self.require_rt(q, n))
                else:
                    self.err("<renderTarget> needs name= (with fromLibrary=) or sameas=", child.loc)
            elif tag == "lights":
                self.check_attrs(child)
                for light in self._items(child, "light", check=False):
                    self.check_attrs(light, required=("name",))
                    name = light.get("name")
                    if name and name not in self.lights:
                        self.err(f"light '{name}' is not defined{_suggest(name, self.lights)}; defined lights: "
                                 f"{', '.join(self.lights) or '(none)'}", light.attr_loc("name"))
                    elif name:
                        p.lights.append(name)
            elif tag == "materialMaps":
                self.check_attrs(child)
                for mp in self._items(child, "map", check=False):
                    self.check_attrs(mp, required=("toMaterial",),
                                     allowed=("fromMaterial", "toLibrary", "cameraOutside", "cameraInside"))
                    if not mp.get("toMaterial"):
                        continue
                    target = self.qualify(mp.get("toMaterial"), mp.get("toLibrary"), None)
                    self.later(lambda q=target, n=mp: self.require_material(q, n))
                    p.material_maps.append(m.MaterialMap(mp.get("fromMaterial", "*"), target, mp.loc,
                                                         self.camera_condition(mp)))
            elif tag == "injectionMaps":
                self.check_attrs(child)
                for mp in self._items(child, "map", check=False):
                    inj = self.load_injection(mp)
                    if inj:
                        p.injection_maps.append(inj)
        if cls in SHADOW_PASS_CLASSES:
            p.camera = f"{pipeline}#{p.name}-LightCam"  # the pass draws from its light's camera
        if cls == "default" and not p.camera and default_camera:
            p.camera = default_camera  # the pipeline's defaultCamera stands in, as in Nau3D
        if cls in ("default",) + SHADOW_PASS_CLASSES and not p.scenes:
            self.err(f"pass '{p.name}' draws no scenes: add <scenes><scene name=../></scenes>", c.loc,
                     demotable=True)
        elif cls == "default" and not p.camera:
            self.err(f"pass '{p.name}' needs a <camera name=../> (or a defaultCamera= on its pipeline)", c.loc)
        return p

    def camera_condition(self, mp: Node) -> m.CameraCondition | None:
        """cameraOutside= / cameraInside= on a map: a radius, a constant, or a RENDERER attribute."""
        sides = [a for a in ("cameraOutside", "cameraInside") if a in mp.attrs]
        if not sides:
            return None
        if len(sides) > 1:
            self.err("a map takes cameraOutside= or cameraInside=, not both", mp.loc)
            return None
        attr = sides[0]
        raw = mp.get(attr, "").strip()
        side = "outside" if attr == "cameraOutside" else "inside"
        renderer = self.registry["RENDERER"]
        if raw in renderer and renderer[raw].user:
            if renderer[raw].dtype not in ("FLOAT", "DOUBLE", "INT", "UINT"):
                self.err(f"{attr}='{raw}': RENDERER attribute '{raw}' is {renderer[raw].dtype}, not a number",
                         mp.attr_loc(attr))
                return None
            return m.CameraCondition(side, None, raw)
        try:
            return m.CameraCondition(side, parse_float(raw, self.constants), None)
        except ValueProblem as exc:
            users = [n for n, d in renderer.defs.items() if d.user]
            self.err(f"{attr}: {exc}; it may also name a RENDERER user attribute"
                     f" ({', '.join(users) or 'none defined'})", mp.attr_loc(attr))
            return None

    def load_injection(self, mp: Node) -> m.InjectionMap | None:
        self.check_attrs(mp, required=("toMaterial",))
        inj = m.InjectionMap(mp.get("toMaterial", "*"), None, None, [], None, (), mp.loc)
        for part in mp.children:
            if part.tag == "state":
                self.check_attrs(part, required=("name",), allowed=("fromLibrary",))
                inj.state = self.qualify(part.get("name", ""), part.get("fromLibrary"), None)
                self.later(lambda q=inj.state, n=part: self.require_state(q, n))
            elif part.tag == "shader":
                self.check_attrs(part, required=("fromMaterial",), allowed=("fromLibrary",))
                inj.shader_from = self.qualify(part.get("fromMaterial", ""), part.get("fromLibrary"), None)
                self.later(lambda q=inj.shader_from, n=part: self.require_material(q, n))
            elif part.tag == "color":
                parts = ("ambient", "diffuse", "specular", "emission", "shininess")
                self.check_attrs(part, required=("fromMaterial",), allowed=("fromLibrary",) + parts)
                inj.color_from = self.qualify(part.get("fromMaterial", ""), part.get("fromLibrary"), None)
                chosen = tuple(x.upper() for x in parts if self.number(part, x, "bool", False))
                inj.color_parts = chosen or tuple(x.upper() for x in parts)
                self.later(lambda q=inj.color_from, n=part: self.require_material(q, n))
            elif part.tag == "textures":
                for t in self._items(part, "texture", check=False):
                    binding = self.load_texture_binding(t, m.DEFAULT_LIB, "toUnit")
                    if binding:
                        inj.textures.append(binding)
            elif part.tag in ("imageTextures", "buffers", "arraysOfImageTexture"):
                self.err(f"injection of <{part.tag}> is not supported", part.loc, demotable=True)
            else:
                self.unknown_child(part, mp, ["state", "shader", "color", "textures"])
        return inj

    def require_material(self, qname: str, node: Node) -> None:
        if self._lib_get(qname, "materials") is None:
            self.err(f"material '{qname}' is not defined{self._defined_in(qname, 'materials')}", node.loc)

    def require_rt(self, qname: str, node: Node) -> None:
        if self._lib_get(qname, "render_targets") is None:
            self.err(f"render target '{qname}' is not defined{self._defined_in(qname, 'render_targets')}", node.loc)

    def resolve_sameas(self, p: m.Pass, node: Node, pipeline: str) -> None:
        other = self._passes_by_name.get(f"{pipeline}#{node.get('sameas')}")
        if other is None:
            self.err(f"renderTarget sameas='{node.get('sameas')}' names no pass of pipeline '{pipeline}'", node.loc)
        else:
            p.render_target = other.render_target

    # ------------------------------------------------------------------ final validation
    def check_oneil_fit(self, project: m.Project) -> None:
        """O'Neil's scale() is a curve fit for one atmosphere: warn where a project leaves it."""
        values = project.user_values.get("RENDERER", {})
        if not all(k in values for k in ("fInnerRadius", "fOuterRadius", "fScaleDepth")):
            return
        inner, outer, depth = values["fInnerRadius"], values["fOuterRadius"], values["fScaleDepth"]
        thickness = (outer - inner) / inner if inner > 0 else float("nan")
        if abs(thickness - 0.025) < 1e-3 and abs(depth - 0.25) < 1e-3:
            return
        users = []
        for lib in project.libraries.values():
            for shader in lib.shaders.values():
                for paths in shader.stages.values():
                    for path in paths:
                        try:
                            with open(path, encoding="utf-8", errors="replace") as fh:
                                text = fh.read()
                        except OSError:
                            continue
                        # a shader on O'Neil's fit includes the shared math and not the fixed variant's
                        if "oneil.glsl" in text and "oneil_fixed.glsl" not in text and "reference" not in path:
                            users.append(shader.name)
        if not users:
            return
        where = self.user_locations.get(("RENDERER", "fOuterRadius" if abs(thickness - 0.025) >= 1e-3
                                         else "fScaleDepth"))
        self.diag.warning(
            f"O'Neil's scale() was fitted for an atmosphere 2.5 % as thick as the planet's radius with a scale "
            f"depth of 0.25; this project has {100 * thickness:.3g} % and {depth:g}, so the optical depths of "
            f"{', '.join(sorted(set(users))[:3])}{' ...' if len(set(users)) > 3 else ''} will be wrong. Use the "
            "fixed variant (projects/*/fixed.xml: scale() only where it holds, integrated elsewhere) or the GPU "
            "reference instead", where)

    def validate(self, project: m.Project) -> None:
        self._passes_by_name = {p.full_name: p for pl in project.pipelines for p in pl.passes}
        for fn in self.deferred:
            fn()
        for cam in project.cameras.values():
            vp = cam.values.get("viewport")
            if vp and vp not in project.viewports:
                self.err(f"camera '{cam.name}' names viewport '{vp}', which is not defined; defined viewports: "
                         f"{', '.join(project.viewports) or '(none)'}", cam.loc)
        for pl in project.pipelines:
            for p in pl.passes:
                if p.camera and p.camera not in project.cameras:
                    self.err(f"pass '{p.full_name}' uses camera '{p.camera}', which is not defined"
                             f"{_suggest(p.camera, project.cameras)}; defined cameras: "
                             f"{', '.join(project.cameras) or '(none)'}", p.loc)
                for s in p.scenes:
                    if s not in project.scenes and s not in project.cameras:
                        self.err(f"pass '{p.full_name}' draws scene '{s}', which is not defined"
                                 f"{_suggest(s, project.scenes)}; defined scenes: "
                                 f"{', '.join(project.scenes) or '(none)'}", p.loc)
                if p.viewport and p.viewport not in project.viewports:
                    self.err(f"pass '{p.full_name}' uses viewport '{p.viewport}', which is not defined; defined "
                             f"viewports: {', '.join(project.viewports) or '(none)'}", p.loc)
                if p.pass_class == "quad" and p.quad_texture and p.quad_material:
                    self.err(f"quad pass '{p.full_name}' has both <texture> and <material>: give one", p.loc)
