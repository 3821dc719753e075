"""The build stage for `<pipelines>`: pipelines, their scripts and their passes (nau3d-format.md §4.9).

A pass's class decides its schema: which child tags it takes (the common ones handled here, its own
by the class), whether it needs scenes or a camera, and what it adds once loaded. The pass classes
live in `nauscat.passes`, one module each, and are looked up in `project.classes`: this module knows
none of them by name."""
from __future__ import annotations

import os

from .. import classes
from .. import model as m
from ..registry import RUN_MODES
from ..values import ValueProblem, parse_float
from ..xmlread import Node
from .context import Context, suggest, valid
from .materials import check_unique_units, load_buffer_binding, load_image_binding, load_texture_binding

SCRIPT_TAGS = ("preScript", "testScript", "postScript")


def load_pipelines(ctx: Context, node: Node) -> tuple[list[m.Pipeline], str, str]:
    """(pipelines, the active one's name, the mode: RUN_DEFAULT or RUN_ALL)."""
    mode = node.get("mode", "RUN_DEFAULT")
    if mode not in ("RUN_DEFAULT", "RUN_ALL"):
        ctx.err(f"pipelines mode '{mode}' is not allowed; valid: RUN_DEFAULT, RUN_ALL", node.attr_loc("mode"))
    pipelines = []
    for c in ctx.items(node, "pipeline", allowed=("default", "mode")):
        ctx.check_attrs(c, required=("name",), allowed=("defaultCamera", "frameCount"), ignored=("default",))
        pipeline = m.Pipeline(c.get("name", ""), [], c.get("defaultCamera"),
                              ctx.number(c, "frameCount", "uint", 0) or 0, c.loc)
        if "frameCount" in c.attrs and mode != "RUN_ALL":
            ctx.warn("frameCount has an effect only with <pipelines mode=\"RUN_ALL\"> (as in Nau3D): this project "
                     "stays on its active pipeline", c.attr_loc("frameCount"))
        handlers = {"pass": lambda n, pl=pipeline: _add_pass(ctx, n, pl),
                    **{t: lambda n, pl=pipeline: load_script(ctx, n, pl) for t in SCRIPT_TAGS}}
        ctx.dispatch(c, handlers)
        if not pipeline.passes:
            ctx.err(f"pipeline '{c.get('name')}' has no usable <pass>", c.loc)
        pipelines.append(pipeline)
    names = [p.name for p in pipelines]
    active = node.get("default") or (names[0] if names else "")
    if node.get("default") and node.get("default") not in names:
        ctx.err(f"default pipeline '{node.get('default')}' is not defined; pipelines: {', '.join(names)}",
                node.attr_loc("default"))
    return pipelines, active, mode


def _add_pass(ctx: Context, node: Node, pipeline: m.Pipeline) -> None:
    p = load_pass(ctx, node, pipeline)
    if p:
        pipeline.passes.append(p)


def load_pass(ctx: Context, c: Node, pipeline: m.Pipeline) -> m.Pass | None:
    ctx.check_attrs(c, required=("name",), allowed=("class",), ignored=("axis",))
    name = c.get("class", "default")
    cls = classes.get(name)
    if cls is None:
        ctx.err(classes.refusal(c.get("name", ""), name), c.attr_loc("class"))
        return None
    p = ctx.new_object(m.Pass, "PASS", c, pipeline=pipeline.name, pass_class=name)
    p.data = cls.new_data()
    legacy = {"color": "<color clear=..> is the old pass syntax Nau3D no longer reads; write "
                       "<COLOR_CLEAR value=false/>"}
    tags = {tag: TAGS[tag] for tag in cls.tags}
    tags.update({tag: getattr(cls, method) for tag, method in cls.own_tags.items()})
    structural = tuple(tags) + tuple(t for t in ALL_TAGS if t not in tags)
    ctx.read_props(c, ctx.registry["PASS"], p, structural=structural, legacy=legacy)
    p.camera = p.values.get("camera")
    for child in c.children:
        if child.tag in tags:
            tags[child.tag](ctx, child, p)
        elif child.tag in ALL_TAGS:
            ctx.err(f"<{child.tag}> is not a tag of {name} passes; {valid(tags)}", child.loc)
    warn_viewport_resizes_target(ctx, c, p)
    cls.finish(ctx, c, p, pipeline)
    return p


def warn_viewport_resizes_target(ctx: Context, c: Node, p: m.Pass) -> None:
    """A pass with a render target and an explicit viewport: Nau3D's Pass::prepare sets the render
    target's SIZE to the viewport's absolute size (a relative viewport: a fraction of the window),
    and so does nauscat (the first such pass decides): the target's own SIZE is not used."""
    tags = {child.tag: child for child in c.children}
    view = tags.get("viewport") or tags.get("viewports")
    if "renderTarget" in tags and view is not None and p.viewport:
        ctx.warn(f"pass '{p.full_name}' draws into a render target through viewport '{p.viewport}': as Nau3D "
                 "does (Pass::prepare), the render target takes the viewport's size in the window, not its SIZE",
                 view.loc)


# ------------------------------------------------------------------------------ common pass tags
def tag_mode(ctx: Context, node: Node, p: m.Pass) -> None:
    ctx.check_attrs(node, required=("value",))
    mode = node.get("value")
    if mode not in RUN_MODES:
        ctx.err(f"pass mode '{mode}' is not allowed{suggest(mode or '', RUN_MODES)}; {valid(RUN_MODES)}",
                node.attr_loc("value"))
    else:
        p.mode = mode
        p.values["RUN_MODE"] = mode


PROCESS_TYPES = {("preProcess", "texture"): "PASS_PRE_PROCESS_TEXTURE", ("preProcess", "buffer"): "PASS_PRE_PROCESS_BUFFER",
                 ("postProcess", "texture"): "PASS_POST_PROCESS_TEXTURE",
                 ("postProcess", "buffer"): "PASS_POST_PROCESS_BUFFER"}


def tag_process(ctx: Context, node: Node, p: m.Pass) -> None:
    """`<preProcess>`/`<postProcess>`: textures to clear (CLEAR: every level; CLEAR_LEVEL >= 0: that
    level) and to mipmap (MIPMAP), buffers to clear (CLEAR), right before / right after the pass
    draws (Nau3D's PassProcessItem). The settings are XML attributes, as Nau3D writes them, or child
    tags."""
    ctx.check_attrs(node)
    items = p.pre_process if node.tag == "preProcess" else p.post_process
    for c in node.children:
        type_name = PROCESS_TYPES.get((node.tag, c.tag))
        if type_name is None:
            ctx.unknown_child(c, node, ["texture", "buffer"])
            continue
        attrset = ctx.registry[type_name]
        ctx.check_attrs(c, required=("name",), allowed=("fromLibrary",) + tuple(attrset.defs))
        holder = m.Attributed("", type_name, attrset.defaults(), c.loc)
        for attr, adef in attrset.defs.items():
            if attr in c.attrs:
                kind = "bool" if adef.dtype == "BOOL" else "int"
                value = ctx.number(c, attr, kind)
                if value is not None:
                    holder.values[attr] = value
        ctx.read_props(c, attrset, holder)
        if not c.get("name"):
            continue
        kind = "texture" if c.tag == "texture" else "buffer"
        qname = ctx.refer(kind, ctx.qualify(c.get("name"), c.get("fromLibrary"), None), c.attr_loc("name"))
        values = dict(holder.values)
        if kind == "texture" and values["CLEAR_LEVEL"] < -1:
            ctx.err(f"CLEAR_LEVEL {values['CLEAR_LEVEL']} is out of range: a mip level, or -1 for all", c.loc)
            continue
        if not (values["CLEAR"] or values.get("MIPMAP") or values.get("CLEAR_LEVEL", -1) >= 0):
            ctx.warn(f"<{c.tag} name='{c.get('name')}'> in <{node.tag}> does nothing: set CLEAR"
                     + (", CLEAR_LEVEL or MIPMAP" if kind == "texture" else ""), c.loc)
        items.append(m.ProcessItem(kind, qname, values, c.loc))


def tag_scenes(ctx: Context, node: Node, p: m.Pass) -> None:
    ctx.check_attrs(node, allowed=("instances",))
    if "drawIndirectBuffer" in node.attrs:
        ctx.err("drawIndirectBuffer is not supported", node.attr_loc("drawIndirectBuffer"))
    p.instances = ctx.number(node, "instances", "uint", 0) or 0
    for s in ctx.items(node, "scene", check=False):
        ctx.check_attrs(s, required=("name",))
        if s.get("name"):
            p.scenes.append(ctx.refer("scene", s.get("name"), p.loc, owner=f"pass '{p.full_name}' draws"))


def tag_viewport(ctx: Context, node: Node, p: m.Pass) -> None:
    ctx.check_attrs(node, required=("name",))
    p.viewport = ctx.refer("viewport", node.get("name"), p.loc, owner=f"pass '{p.full_name}' uses")


def tag_viewports(ctx: Context, node: Node, p: m.Pass) -> None:
    """`<viewports>`: the pass draws into each (a geometry shader picks one with gl_ViewportIndex, in
    this order); the first is the pass's viewport for everything else (clear colour, VIEWPORT values)."""
    ctx.check_attrs(node)
    names = []
    for v in ctx.items(node, "viewport", check=False):
        ctx.check_attrs(v, required=("name",))
        if v.get("name"):
            names.append(ctx.refer("viewport", v.get("name"), v.attr_loc("name"), owner=f"pass '{p.full_name}' uses"))
    if not names:
        ctx.err("<viewports> names no <viewport name=../>", node.loc)
        return
    p.viewport = names[0]
    p.viewports = names if len(names) > 1 else []


def tag_render_target(ctx: Context, node: Node, p: m.Pass) -> None:
    ctx.check_attrs(node, allowed=("name", "fromLibrary", "sameas"))
    if node.get("sameas"):
        other_name = f"{p.pipeline}#{node.get('sameas')}"

        def fixup(project: m.Project) -> None:
            other = next((q for pl in project.pipelines for q in pl.passes if q.full_name == other_name), None)
            if other is None:
                ctx.err(f"renderTarget sameas='{node.get('sameas')}' names no pass of pipeline '{p.pipeline}'",
                        node.loc)
            else:
                p.render_target = other.render_target

        ctx.fixups.append(fixup)
    elif node.get("name"):
        p.render_target = ctx.refer("render target", ctx.qualify(node.get("name"), node.get("fromLibrary"), None),
                                    node.loc)
    else:
        ctx.err("<renderTarget> needs name= (with fromLibrary=) or sameas=", node.loc)


def tag_lights(ctx: Context, node: Node, p: m.Pass) -> None:
    ctx.check_attrs(node)
    for light in ctx.items(node, "light", check=False):
        ctx.check_attrs(light, required=("name",))
        if light.get("name"):
            p.lights.append(ctx.refer("light", light.get("name"), light.attr_loc("name")))


def tag_material_maps(ctx: Context, node: Node, p: m.Pass) -> None:
    ctx.check_attrs(node)
    for mp in ctx.items(node, "map", check=False):
        ctx.check_attrs(mp, required=("toMaterial",), allowed=("fromMaterial", "toLibrary", "cameraOutside",
                                                               "cameraInside"))
        if not mp.get("toMaterial"):
            continue
        target = ctx.refer("material", ctx.qualify(mp.get("toMaterial"), mp.get("toLibrary"), None), mp.loc)
        p.material_maps.append(m.MaterialMap(mp.get("fromMaterial", "*"), target, mp.loc, camera_condition(ctx, mp)))


def camera_condition(ctx: Context, mp: Node) -> m.CameraCondition | None:
    """cameraOutside= / cameraInside= on a map: a radius, a constant, or a RENDERER attribute."""
    sides = [a for a in ("cameraOutside", "cameraInside") if a in mp.attrs]
    if not sides:
        return None
    if len(sides) > 1:
        ctx.err("a map takes cameraOutside= or cameraInside=, not both", mp.loc)
        return None
    attr = sides[0]
    raw = mp.get(attr, "").strip()
    side = "outside" if attr == "cameraOutside" else "inside"
    renderer = ctx.registry["RENDERER"]
    if raw in renderer and renderer[raw].user:
        if renderer[raw].dtype not in ("FLOAT", "DOUBLE", "INT", "UINT"):
            ctx.err(f"{attr}='{raw}': RENDERER attribute '{raw}' is {renderer[raw].dtype}, not a number",
                    mp.attr_loc(attr))
            return None
        return m.CameraCondition(side, None, raw)
    try:
        return m.CameraCondition(side, parse_float(raw, ctx.constants), None)
    except ValueProblem as exc:
        users = [n for n, d in renderer.defs.items() if d.user]
        ctx.err(f"{attr}: {exc}; it may also name a RENDERER user attribute ({', '.join(users) or 'none defined'})",
                mp.attr_loc(attr))
        return None


INJECTION_PARTS = ("ambient", "diffuse", "specular", "emission", "shininess")


def tag_injection_maps(ctx: Context, node: Node, p: m.Pass) -> None:
    ctx.check_attrs(node)
    for mp in ctx.items(node, "map", check=False):
        p.injection_maps.append(load_injection(ctx, mp))


def load_injection(ctx: Context, mp: Node) -> m.InjectionMap:
    ctx.check_attrs(mp, required=("toMaterial",))
    inj = m.InjectionMap(mp.get("toMaterial", "*"), None, None, [], None, (), mp.loc)

    def state(part: Node) -> None:
        ctx.check_attrs(part, required=("name",), allowed=("fromLibrary",))
        inj.state = ctx.refer("state", ctx.qualify(part.get("name", ""), part.get("fromLibrary"), None), part.loc)

    def shader(part: Node) -> None:
        ctx.check_attrs(part, required=("fromMaterial",), allowed=("fromLibrary",))
        inj.shader_from = ctx.refer("material", ctx.qualify(part.get("fromMaterial", ""), part.get("fromLibrary"),
                                                            None), part.loc)

    def color(part: Node) -> None:
        ctx.check_attrs(part, required=("fromMaterial",), allowed=("fromLibrary",) + INJECTION_PARTS)
        inj.color_from = ctx.refer("material", ctx.qualify(part.get("fromMaterial", ""), part.get("fromLibrary"),
                                                           None), part.loc)
        chosen = tuple(x.upper() for x in INJECTION_PARTS if ctx.number(part, x, "bool", False))
        inj.color_parts = chosen or tuple(x.upper() for x in INJECTION_PARTS)

    def textures(part: Node) -> None:
        for t in ctx.items(part, "texture", check=False):
            binding = load_texture_binding(ctx, t, m.DEFAULT_LIB, "toUnit")
            if binding:
                inj.textures.append(binding)

    def images(part: Node) -> None:
        ctx.check_attrs(part)
        inj.images += [b for t in ctx.items(part, "imageTexture", check=False)
                       if (b := load_image_binding(ctx, t, m.DEFAULT_LIB, "toUnit")) is not None]
        check_unique_units(ctx, inj.images)

    def buffers(part: Node) -> None:
        ctx.check_attrs(part)
        inj.buffers += [b for t in ctx.items(part, "buffer", check=False)
                        if (b := load_buffer_binding(ctx, t, m.DEFAULT_LIB)) is not None]

    def unsupported(part: Node) -> None:
        ctx.err(f"injection of <{part.tag}> is not supported", part.loc, demotable=True)

    parts = {"state": state, "shader": shader, "color": color, "textures": textures, "imageTextures": images,
             "buffers": buffers}
    for part in mp.children:
        handler = parts.get(part.tag)
        if handler is not None:
            handler(part)
        elif part.tag == "arraysOfImageTexture":
            unsupported(part)
        else:
            ctx.unknown_child(part, mp, list(parts))
    return inj


def tag_materials(ctx: Context, node: Node, p: m.Pass) -> None:
    ctx.err("<materials> in a pass is for mesh passes, which nauscat does not run", node.loc)


def load_script(ctx: Context, node: Node, owner) -> None:
    """A script: a function in a Lua file (run as Nau3D runs them) or a Python file. Nau3D keeps one
    Lua state, where a script is a global function called by name: a name may come from one Lua
    file only (Nau3D's luaCheckScriptName)."""
    allowed = ("file", "script") + (("TEST_MODE",) if node.tag == "testScript" else ())
    ctx.check_attrs(node, required=("file", "script"), allowed=allowed)
    rel = node.get("file", "")
    language = os.path.splitext(rel.lower())[1]
    if language not in (".lua", ".py"):
        ctx.err(f"<{node.tag} file='{rel}'>: scripts are Lua (.lua, as in Nau3D) or Python (.py) files",
                node.attr_loc("file"))
        return
    mode = node.get("TEST_MODE", "RUN_IF")
    if mode not in ("RUN_IF", "RUN_WHILE"):
        ctx.err(f"TEST_MODE '{mode}' is not allowed; valid: RUN_IF, RUN_WHILE", node.attr_loc("TEST_MODE"))
        return
    kind = node.tag[:-len("Script")]
    if kind in owner.scripts:
        ctx.err(f"a second <{node.tag}>: one of each per pipeline or pass", node.loc)
        return
    path = ctx.find_file(ctx.project_dir, rel, node, "file", "script file")
    if not path:
        return
    name = node.get("script", "")
    if language == ".lua":
        files = _lua_names(ctx)
        other = files.setdefault(name, path)
        if os.path.normcase(os.path.abspath(other)) != os.path.normcase(os.path.abspath(path)):
            ctx.err(f"script name '{name}' is already a function of {os.path.basename(other)}: script names must "
                    "be unique across all Lua files (Nau3D runs them in one Lua state, by name)",
                    node.attr_loc("script"))
            return
    owner.scripts[kind] = m.Script(kind, path, name, mode, node.loc)


def _lua_names(ctx: Context) -> dict[str, str]:
    """Lua script name -> the file it comes from, for this load."""
    names = getattr(ctx, "_lua_script_files", None)
    if names is None:
        names = {}
        setattr(ctx, "_lua_script_files", names)
    return names


def tag_script(ctx: Context, node: Node, p: m.Pass) -> None:
    load_script(ctx, node, p)


# every pass child tag the loader knows, by name; a pass class lists those its schema takes
TAGS = {"mode": tag_mode, "preScript": tag_script, "testScript": tag_script, "postScript": tag_script,
        "preProcess": tag_process, "postProcess": tag_process, "scenes": tag_scenes, "viewport": tag_viewport,
        "viewports": tag_viewports, "renderTarget": tag_render_target, "lights": tag_lights,
        "materialMaps": tag_material_maps, "injectionMaps": tag_injection_maps, "materials": tag_materials}
ALL_TAGS = tuple(TAGS) + ("texture", "material")
