"""The build stage for a project's `<assets>`: constants, user attributes, scenes, viewports, lights,
cameras and the material libraries they name (nau3d-format.md §4). Sections are read in Nau3D's
fixed order whatever the file's order: constants first, so every later number may name one."""
from __future__ import annotations

import math
import os

from ...files import is_regular
from ...geometry.formats import REFUSED_FORMATS, SUPPORTED_FORMATS, model_extension, reader_of
from .. import model as m
from ..registry import DATA_TYPES, USER_DATA_TYPES, AttrDef
from ..xmlread import Node
from .attrvalues import range_check, read_value
from .context import Context, suggest, valid
from .events import load_animation
from .libraries import load_mlib
from .paths import resolve_path

ASSET_TAGS = ("constants", "aliases", "stringAliases", "attributes", "scenes", "viewports", "cameras", "lights",
              "events", "atomics", "materialLibs", "physicsLibs", "sensors", "routes", "interpolators")
MODEL_FORMATS_SUPPORTED = SUPPORTED_FORMATS
GEOMETRY_KINDS = {"BOX": (), "SQUARE": (), "SPHERE": ("SLICES", "STACKS"), "GRID": ("LENGTH", "DIVISIONS"),
                  "AXIS": ()}


def load_assets(ctx: Context, assets: Node):
    """(scenes, viewports, cameras); lights and libraries go into the context's tables."""
    ctx.check_attrs(assets)
    for child in assets.children:
        if child.tag not in ASSET_TAGS:
            ctx.unknown_child(child, assets, ASSET_TAGS)
    sections = {tag: assets.findall(tag) for tag in ASSET_TAGS}
    for section in sections["constants"] + sections["aliases"]:
        load_constants(ctx, section)
    apply_defines(ctx, assets)
    check_sweep_groups(ctx)
    for section in sections["stringAliases"]:
        ctx.warn("<stringAliases> has no effect (Nau3D never loads it either)", section.loc)
    for section in sections["attributes"]:
        for c in ctx.items(section, "attribute", check=False):
            load_user_attribute(ctx, c)
    for section in sections["physicsLibs"]:
        ctx.err("physics libraries need Nau3D's Bullet or PhysX plugins, which nauscat does not have", section.loc)
    scenes: dict[str, m.Scene] = {}
    for section in sections["scenes"]:
        ctx.check_attrs(section)
        for c in ctx.items(section, "scene", check=False):
            scene = load_scene(ctx, c)
            if scene:
                ctx.define(scenes, scene.name, scene, c, "scene")
    viewports: dict[str, m.Viewport] = {}
    for section in sections["viewports"]:
        for c in ctx.items(section, "viewport", check=False):
            vp = load_viewport(ctx, c)
            ctx.define(viewports, vp.name, vp, c, "viewport")
    for section in sections["lights"]:
        for c in ctx.items(section, "light", check=False):
            light = load_light(ctx, c)
            ctx.define(ctx.lights, light.name, light, c, "light")
    cameras: dict[str, m.Camera] = {}
    for section in sections["cameras"]:
        for c in ctx.items(section, "camera", check=False):
            cam = load_camera(ctx, c)
            ctx.define(cameras, cam.name, cam, c, "camera")
    load_animation(ctx, sections, scenes, cameras)
    for section in sections["atomics"]:
        ctx.warn("<atomics> (GUI atomic-counter labels) is ignored", section.loc)
    for section in sections["materialLibs"]:
        ctx.check_attrs(section)
        for c in section.children:
            ctx.check_attrs(c, required=("filename",))
            if not c.get("filename"):
                continue
            path = ctx.find_file(ctx.project_dir, c.get("filename"), c, "filename", "material library")
            if path:
                load_mlib(ctx, path)
    return scenes, viewports, cameras


def load_constants(ctx: Context, section: Node) -> None:
    for c in section.children:
        if c.tag not in ("constant", "alias"):
            ctx.unknown_child(c, section, ["constant", "alias"])
            continue
        ctx.check_attrs(c, required=("name", "value"), allowed=("sweep", "sweepGroup"), ignored=("type",))
        value = ctx.number(c, "value", "float")
        if value is not None and c.get("name"):
            ctx.constants[c.get("name")] = value
        if "sweep" in c.attrs and c.get("name"):
            load_sweep(ctx, c)


def load_sweep(ctx: Context, c: Node) -> None:
    """nauscat extension: sweep="v1 v2 ..." lists the values --error-budget may try for a constant."""
    raw = c.get("sweep", "").replace(",", " ").split()
    try:
        values = tuple(float(v) for v in raw)
    except ValueError:
        ctx.err(f"sweep='{c.get('sweep')}' must list numbers, e.g. sweep=\"1 2 5 10\"", c.attr_loc("sweep"))
        return
    if not values or not all(math.isfinite(v) for v in values):
        ctx.err(f"sweep='{c.get('sweep')}' must list at least one finite number", c.attr_loc("sweep"))
        return
    ctx.tunables.append(m.Tunable(c.get("name"), values, c.get("sweepGroup"), c.attr_loc("sweep")))


def apply_defines(ctx: Context, where: Node) -> None:
    """-D NAME=VALUE overrides a constant the project defines; naming any other is an error."""
    for name, value in ctx.defines.items():
        if name not in ctx.constants:
            ctx.err(f"-D {name}: the project defines no constant '{name}'; constants: "
                    f"{', '.join(sorted(ctx.constants)) or '(none)'}", where.loc)
        else:
            ctx.constants[name] = float(value)


def check_sweep_groups(ctx: Context) -> None:
    """Constants of one sweepGroup vary together, value by value: their lists are as long."""
    groups: dict[str, list[m.Tunable]] = {}
    for t in ctx.tunables:
        if t.group:
            groups.setdefault(t.group, []).append(t)
    for name, members in groups.items():
        lengths = {len(t.values) for t in members}
        if len(lengths) > 1:
            ctx.err(f"the constants of sweepGroup '{name}' ({', '.join(t.name for t in members)}) vary together, "
                    f"so their sweep lists need the same length; they have {sorted(lengths)}", members[-1].loc)


def load_user_attribute(ctx: Context, c: Node) -> None:
    if "data" not in c.attrs and "context" in c.attrs:
        # legacy form: context = object type, type = data type (nau3d-format.md §4.1)
        obj_type, dtype = c.get("context"), c.get("type")
        ctx.check_attrs(c, required=("name", "context", "type"), allowed=("value", "x", "y", "z", "w"))
        ctx.warn("legacy <attribute context= type=> form: write type=OBJECT data=DATATYPE", c.loc)
    else:
        ctx.check_attrs(c, required=("name", "type", "data"), allowed=("value", "x", "y", "z", "w"))
        obj_type, dtype = c.get("type"), c.get("data")
    name = c.get("name")
    if not name or not obj_type or not dtype:
        return
    if obj_type not in ctx.registry:
        ctx.err(f"attribute type '{obj_type}' is not an object type{suggest(obj_type, ctx.registry)}; "
                f"{valid(sorted(ctx.registry))}", c.attr_loc("type"))
        return
    if dtype not in USER_DATA_TYPES:
        ctx.err(f"attribute data type '{dtype}' is not supported{suggest(dtype, USER_DATA_TYPES)}; "
                f"{valid(USER_DATA_TYPES)}", c.attr_loc("data" if "data" in c.attrs else "type"))
        return
    attrset = ctx.registry[obj_type]
    if name in attrset and not attrset[name].user:
        ctx.err(f"attribute '{name}' already exists in {obj_type} as a built-in attribute", c.attr_loc("name"))
        return
    adef = AttrDef(name, dtype, user=True)
    has_value = any(a in c.attrs for a in ("value", "x", "y", "z", "w"))
    default = read_value(ctx, c, adef, extra=("type", "name", "data", "context")) if has_value else None
    if default is None:
        zero = False if dtype.startswith("B") else 0 if dtype[0] in "IU" else 0.0
        default = zero if DATA_TYPES[dtype] == 1 else tuple([zero] * DATA_TYPES[dtype])
    previous = attrset.defs.get(name)
    if previous is not None and (previous.dtype != dtype or previous.default != default):
        ctx.warn(f"user attribute {obj_type}.{name} is redefined", c.loc)
    attrset.add(name, dtype, default, user=True)
    ctx.user_values.setdefault(obj_type, {})[name] = default
    ctx.user_locations[(obj_type, name)] = c.loc


def load_viewport(ctx: Context, c: Node) -> m.Viewport:
    ctx.check_attrs(c, required=("name",), ignored=("fixed",))
    vp = ctx.new_object(m.Viewport, "VIEWPORT", c)

    def setter(name, value):
        if name in ("ORIGIN", "SIZE"):
            vp.values["FULL"] = False

    ctx.read_props(c, ctx.registry["VIEWPORT"], vp, setter=setter)
    return vp


def load_light(ctx: Context, c: Node) -> m.Light:
    ctx.check_attrs(c, required=("name",), ignored=("type",))
    light = ctx.new_object(m.Light, "LIGHT", c)

    def setter(name, value):
        if name == "POSITION":
            light.values["POSITION"] = value[:3] + (1.0,)
        elif name == "DIRECTION":
            d = value[:3] + (0.0,)
            light.values["DIRECTION"] = d
            length = math.sqrt(sum(x * x for x in d[:3]))
            light.values["NORMALIZED_DIRECTION"] = tuple(x / length for x in d[:3]) + (0.0,) if length > 0 else d

    ctx.read_props(c, ctx.registry["LIGHT"], light, setter=setter)
    return light


PROJECTION_ATTRS = ("TYPE", "FOV", "NEAR", "FAR", "LEFT", "RIGHT", "BOTTOM", "TOP")


def load_camera(ctx: Context, c: Node) -> m.Camera:
    ctx.check_attrs(c, required=("name",), ignored=("type",))
    cam = ctx.new_object(m.Camera, "CAMERA", c)
    v = cam.values

    def set_view(d) -> None:
        length = math.sqrt(sum(x * x for x in d[:3]))
        if length == 0:
            ctx.err("camera VIEW direction has zero length", c.loc)
            return
        d = tuple(x / length for x in d[:3])
        v["VIEW"] = d + (0.0,)
        v["ZX_ANGLE"] = math.atan2(d[0], d[2])
        v["ELEVATION_ANGLE"] = math.asin(max(-1.0, min(1.0, d[1])))

    def setter(name, value):
        if name == "POSITION":
            v["POSITION"] = value[:3] + (1.0,)
        elif name == "VIEW":
            set_view(value)
        elif name == "LOOK_AT_POINT":
            v["LOOK_AT_POINT"] = value[:3] + (1.0,)
            d = tuple(value[i] - v["POSITION"][i] for i in range(3))
            if all(abs(x) < 1e-12 for x in d):
                ctx.err("camera LOOK_AT_POINT equals its POSITION: no view direction", c.loc)
                return
            set_view(d)
        elif name in ("ZX_ANGLE", "ELEVATION_ANGLE"):
            zx, el = v["ZX_ANGLE"], v["ELEVATION_ANGLE"]
            v["VIEW"] = (math.cos(el) * math.sin(zx), math.sin(el), math.cos(el) * math.cos(zx), 0.0)
        elif name == "UP":
            v["UP"] = value[:3] + (0.0,)

    for child in c.findall("projection"):
        load_projection(ctx, child, cam)
    ctx.read_props(c, ctx.registry["CAMERA"], cam, structural=("projection",), setter=setter)
    check_projection(ctx, cam, c)
    return cam


def load_projection(ctx: Context, child: Node, cam: m.Camera) -> None:
    """<projection TYPE= FOV= NEAR= .../>: the camera's projection as XML attributes."""
    ctx.check_attrs(child, allowed=PROJECTION_ATTRS)
    for a in PROJECTION_ATTRS:
        if a not in child.attrs:
            continue
        if a == "TYPE":
            if child.get(a) not in ("PERSPECTIVE", "ORTHO"):
                ctx.err(f"projection TYPE '{child.get(a)}' is not allowed; valid: PERSPECTIVE, ORTHO", child.attr_loc(a))
                continue
            cam.values[a] = child.get(a)
        else:
            value = ctx.number(child, a, "float")
            if value is None:
                continue
            range_check(ctx, child, ctx.registry["CAMERA"][a], value)
            cam.values[a] = value
        cam.explicit.append(a)


def check_projection(ctx: Context, cam: m.Camera, node: Node) -> None:
    """A projection that cannot be inverted is refused here, at the camera, not at render time."""
    v = cam.values
    if v["TYPE"] == "PERSPECTIVE":
        if not (v["NEAR"] > 0 and v["FAR"] > v["NEAR"]):
            ctx.err(f"camera '{cam.name}': a perspective camera needs 0 < NEAR < FAR; it has NEAR {v['NEAR']:g}, "
                    f"FAR {v['FAR']:g}", node.loc)
    elif v["LEFT"] == v["RIGHT"] or v["BOTTOM"] == v["TOP"] or v["NEAR"] == v["FAR"]:
        ctx.err(f"camera '{cam.name}': an orthographic camera needs LEFT != RIGHT, BOTTOM != TOP and NEAR != FAR",
                node.loc)


# ---------------------------------------------------------------------------------------- scenes
SCENE_PARAMS = ("UNITIZE", "SWAP_YZ", "USE_ADJACENCY")


def load_scene(ctx: Context, c: Node) -> m.Scene | None:
    ctx.check_attrs(c, required=("name",), allowed=("type", "filename", "param", "physicsMaterial"),
                    ignored=("class",))
    scene = ctx.new_object(m.Scene, "SCENE", c)
    scene.params = tuple(p for p in c.get("param", "").replace(",", " ").split() if p)
    for p in scene.params:
        if p not in SCENE_PARAMS:
            ctx.warn(f"scene param '{p}' is unknown; valid: {', '.join(SCENE_PARAMS)}", c.loc)
    if c.get("filename"):
        if c.children:
            ctx.warn("with filename= the scene's child tags are ignored, as in Nau3D", c.loc)
        add_model_file(ctx, scene, c.get("filename"), c, "filename")
        return scene
    handlers = {"geometry": lambda n: _add_geometry(ctx, scene, n),
                "file": lambda n: _scene_file(ctx, scene, n),
                "folder": lambda n: _scene_folder(ctx, scene, n),
                "terrain": lambda n: _scene_terrain(ctx, scene, n),
                "buffers": lambda n: _scene_buffers(ctx, scene, n)}
    ctx.read_props(c, ctx.registry["SCENE"], scene, structural=tuple(handlers))
    for child in c.children:
        if child.tag in handlers:
            handlers[child.tag](child)
    check_not_emptied(ctx, scene, c)
    return scene


def check_not_emptied(ctx: Context, scene: m.Scene, node: Node) -> None:
    """A scene whose every model was skipped (missing, a format not read, a folder of none) would draw
    nothing: an error (--lenient: a warning), at the scene; a pass drawing only such scenes is refused
    when it runs (passes/base.py), --lenient too, so no run ends in an empty image that says success."""
    if scene.missing and not (scene.files or scene.geometries or scene.terrains or scene.buffers):
        names = ", ".join(f"'{rel}'" for rel, _ in scene.missing)
        ctx.err(f"scene '{scene.name}' has nothing to draw: every model it names was skipped ({names})",
                node.loc, demotable=True)


def _add_geometry(ctx: Context, scene: m.Scene, node: Node) -> None:
    g = load_geometry(ctx, node)
    if g:
        scene.geometries.append(g)


def _scene_file(ctx: Context, scene: m.Scene, node: Node) -> None:
    ctx.check_attrs(node, required=("name",), allowed=("material",))
    if node.get("name"):
        add_model_file(ctx, scene, node.get("name"), node, "name")


def _scene_folder(ctx: Context, scene: m.Scene, node: Node) -> None:
    """<folder name=dir/>: every model file in the folder, in name order. Each entry goes through the
    regular-file check before anything opens it (a FIFO or a device named like a model is refused,
    never read), and through the project-folder rule; entries that are not models are reported."""
    ctx.check_attrs(node, required=("name",))
    folder, exists = resolve_path(ctx.project_dir, node.get("name", ""))
    if exists and not os.path.isdir(folder):
        ctx.err(f"<folder name='{node.get('name')}'> is not a folder ({folder})", node.attr_loc("name"))
        return
    if not exists:
        ctx.err(f"model folder not found: '{node.get('name')}' (looked for {folder})", node.attr_loc("name"),
                demotable=True)
        return
    try:
        entries = sorted(os.listdir(folder))
    except OSError as exc:
        ctx.err(f"cannot list the model folder {folder}: {exc.strerror}", node.attr_loc("name"))
        return
    skipped, read = [], 0
    for entry in entries:
        path = os.path.join(folder, entry)
        if reader_of(path) is None:
            if not os.path.isdir(path):
                skipped.append(entry)
            continue
        if not is_regular(path):
            ctx.err(f"model folder entry '{entry}' is not a regular file ({path}): refused without reading it",
                    node.attr_loc("name"))
            continue
        ctx.check_inside(path, os.path.join(node.get("name", ""), entry), node, "name", "model file")
        scene.files.append(m.ModelFile(path, node.attr_loc("name")))
        read += 1
    if skipped and not read:
        ctx.err(f"model folder {folder} holds no model nauscat reads: its {len(skipped)} file(s) (e.g. "
                f"'{skipped[0]}') are skipped; nauscat reads: {', '.join(SUPPORTED_FORMATS)}", node.attr_loc("name"),
                demotable=True)
        scene.missing.append((node.get("name", ""), node.attr_loc("name")))
    elif skipped:
        ctx.warn(f"model folder {folder}: {len(skipped)} file(s) that are not models are skipped (e.g. "
                 f"'{skipped[0]}'); nauscat reads: {', '.join(SUPPORTED_FORMATS)}", node.attr_loc("name"))


def add_model_file(ctx: Context, scene: m.Scene, rel: str, node: Node, attr: str) -> None:
    name = rel.replace("\\", "/")
    ext = model_extension(name)
    if reader_of(name) is None:
        known = (f"a format nauscat does not read ('{ext}'): {REFUSED_FORMATS[ext]}" if ext in REFUSED_FORMATS
                 else f"an unknown format ('{ext or 'no extension'}')")
        ctx.err(f"model '{rel}' is {known}; nauscat reads: {', '.join(MODEL_FORMATS_SUPPORTED)}"
                + (" (lenient: it will not be drawn)" if ctx.diag.lenient else ""), node.attr_loc(attr),
                demotable=True)
        scene.missing.append((rel, node.attr_loc(attr)))
        return
    path = ctx.find_file(ctx.project_dir, rel, node, attr, "model file")
    if path:
        scene.files.append(m.ModelFile(path, node.attr_loc(attr)))
    else:
        scene.missing.append((rel, node.attr_loc(attr)))


def _scene_terrain(ctx: Context, scene: m.Scene, node: Node) -> None:
    """<terrain name= heightMap=image [material=]> with SCENE_OBJECT child tags (SCALE, ...)."""
    ctx.check_attrs(node, required=("name", "heightMap"), allowed=("material",))
    obj = m.Attributed(node.get("name", ""), "SCENE_OBJECT", ctx.registry["SCENE_OBJECT"].defaults(), node.loc)
    ctx.read_props(node, ctx.registry["SCENE_OBJECT"], obj)
    if not node.get("heightMap"):
        return
    path = ctx.find_file(ctx.project_dir, node.get("heightMap"), node, "heightMap", "terrain height map")
    if path:
        scene.terrains.append(m.TerrainDef(obj.name, path, node.get("material") or "__Light Grey", obj.values,
                                           node.loc))


# Nau3D's vertex attribute names (VertexData::Syntax), the tags of a scene's <buffers>, and the
# primitives such geometry is drawn as (IRenderer::PrimitiveTypes)
VERTEX_ATTRIBUTES = ("position", "normal", "color", "texCoord0", "texCoord1", "texCoord2", "texCoord3", "tangent",
                     "bitangent", "triangleID", "custom0", "custom1", "custom2", "custom3", "custom4", "custom5")
BUFFER_PRIMITIVES = ("TRIANGLES", "TRIANGLE_STRIP", "TRIANGLE_FAN", "LINES", "LINE_LOOP", "POINTS",
                     "TRIANGLES_ADJACENCY")


def _scene_buffers(ctx: Context, scene: m.Scene, node: Node) -> None:
    """<buffers name= primitive= [material=]> with one <attribute name= [fromLibrary=]/> per vertex
    attribute (a library buffer of vec4 floats) and an optional <index/> (uint32 indices); Nau3D's
    default material when none is named: dirLightDifAmbPix (a copy of __nauDefault here)."""
    ctx.check_attrs(node, required=("name", "primitive"), allowed=("material",))
    prim = node.get("primitive")
    if prim == "PATCHES":
        ctx.err("<buffers primitive=\"PATCHES\"> is not drawn by nauscat: a patch's size (GL_PATCH_VERTICES) would "
                f"come from a tessellation shader; {valid(BUFFER_PRIMITIVES)}", node.attr_loc("primitive"))
        return
    if prim and prim not in BUFFER_PRIMITIVES:
        ctx.err(f"<buffers> primitive '{prim}' is not allowed{suggest(prim, BUFFER_PRIMITIVES)}; "
                f"{valid(BUFFER_PRIMITIVES)}", node.attr_loc("primitive"))
        return
    attributes: dict[str, str] = {}
    index = None
    for child in node.children:
        tag = child.tag
        if tag not in VERTEX_ATTRIBUTES and tag != "index":
            ctx.err(f"<{tag}> in <buffers> is not a vertex attribute{suggest(tag, VERTEX_ATTRIBUTES)}; "
                    f"{valid(VERTEX_ATTRIBUTES + ('index',))}", child.loc)
            continue
        ctx.check_attrs(child, required=("name",), allowed=("fromLibrary",))
        if not child.get("name"):
            continue
        if tag in attributes or (tag == "index" and index):
            ctx.err(f"<buffers name='{node.get('name')}'> gives <{tag}> twice", child.loc)
            continue
        qname = ctx.refer("buffer", ctx.qualify(child.get("name"), child.get("fromLibrary"), None),
                          child.attr_loc("name"))
        if tag == "index":
            index = qname
        else:
            attributes[tag] = qname
    if "position" not in attributes:
        ctx.err(f"<buffers name='{node.get('name')}'> has no <position name= fromLibrary=/> buffer: the vertex "
                "count comes from it", node.loc)
        return
    if node.get("name") and prim:
        scene.buffers.append(m.SceneBuffers(node.get("name"), prim, node.get("material") or "dirLightDifAmbPix",
                                            attributes, index, node.loc))


_LOWER_PARAMS = {p.lower(): p for p in ("SLICES", "STACKS", "LENGTH", "DIVISIONS")}


def load_geometry(ctx: Context, c: Node) -> m.GeometryDef | None:
    kind = c.get("type")
    params = GEOMETRY_KINDS.get(kind or "", ())
    for name in c.attrs:
        if name in _LOWER_PARAMS:
            ctx.err(f"attribute '{name}' on <geometry> must be upper case: '{_LOWER_PARAMS[name]}' "
                    "(Nau3D rejects it too)", c.attr_loc(name))
    ctx.check_attrs(c, required=("name", "type"), allowed=("material",) + params + tuple(_LOWER_PARAMS))
    if kind not in GEOMETRY_KINDS:
        if kind:
            ctx.err(f"geometry type '{kind}' is not allowed{suggest(kind, GEOMETRY_KINDS)}; {valid(GEOMETRY_KINDS)}",
                    c.attr_loc("type"))
        return None
    obj = m.Attributed(c.get("name", ""), "SCENE_OBJECT", ctx.registry["SCENE_OBJECT"].defaults(), c.loc)
    ctx.read_props(c, ctx.registry["SCENE_OBJECT"], obj)
    values = obj.values
    if kind in ("SPHERE", "GRID"):
        table = ctx.registry[kind]
        values.update(table.defaults())
        for p in params:
            if p not in c.attrs:
                continue
            adef = table[p]
            value = ctx.number(c, p, "uint" if adef.dtype == "UINT" else "float")
            if value is None:
                continue
            if adef.min is not None and value < adef.min:
                ctx.err(f"{kind} {p}={value} is too small; the minimum is {adef.min:g}", c.attr_loc(p))
            elif adef.max is not None and value > adef.max:
                ctx.err(f"{kind} {p}={value} is too large; the maximum is {adef.max:g}", c.attr_loc(p))
            else:
                values[p] = value
    return m.GeometryDef(obj.name, kind, c.get("material") or "__Light Grey", values, c.loc)
