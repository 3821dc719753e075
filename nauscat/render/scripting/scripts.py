"""Scripts: a function in a .lua file (as Nau3D runs them, render/lua.py) or a .py file, called before a
pass or pipeline (preScript), to decide whether it runs (testScript), and after it (postScript).

Both languages get the same API, ScriptAPI: every public method of it is a script function (Python
modules get them as globals; Lua gets them with Nau3D's table convention, render/lua.py), so a
function added here reaches both. `getAttr`/`setAttr` work over the same (type, context, component,
id) triples as `<valueof>`. When scripts run, and in which order, is render/runtime.py's: one
implementation for both languages."""
from __future__ import annotations

import os
import types
import traceback
from typing import Any

from ...errors import Diagnostic, Location, NauscatError, ScriptError
from ...project import model as m
from ..resources import buffers
from . import objects

SCRIPTABLE = ("RENDERER", "CAMERA", "LIGHT", "PASS") + objects.TYPES
MAX_WHILE = 10000  # a RUN_WHILE test that never says False is a bug, not a long render
MAX_NOTES = 200  # lines of script output kept as notes of a run


class ScriptAPI:
    """What scripts may call, over the runtime's state (its copies of cameras, lights, pass attributes
    and the RENDERER attributes, never the loaded project), checked against the attribute registry.

    Every public method is a script function, in Python and in Lua: helpers start with `_`. Values
    are plain Python values (numbers, strings, booleans, tuples or lists of them)."""

    def __init__(self, runtime):
        self.rt = runtime
        self.current_pass: m.Pass | None = None

    def _target(self, type_name: str, context: str, component: str, index: int):
        rt = self.rt
        registry = rt.project.registry
        if type_name not in SCRIPTABLE:
            why = " (a Nau3D type nauscat's scripts do not reach)" if type_name in objects.NOT_SCRIPTABLE else ""
            raise NauscatError(f"getAttr/setAttr: type '{type_name}' is not scriptable{why}; valid: "
                               f"{', '.join(SCRIPTABLE)}")
        if component not in registry[type_name]:
            raise NauscatError(f"getAttr/setAttr: {type_name} has no attribute '{component}'; valid: "
                               f"{', '.join(registry[type_name].defs)}")
        p = self.current_pass
        if type_name in objects.TYPES:
            return objects.target(rt, type_name, context, component, index, p)
        if type_name == "RENDERER":
            return rt.renderer_values, registry[type_name][component]
        if type_name == "CAMERA":
            name = (p.camera if p is not None else rt.sequencer.current_camera()) if context == "CURRENT" else context
            if name not in rt.cameras:
                raise NauscatError(f"getAttr/setAttr: no camera '{name}'; cameras: {', '.join(rt.cameras)}")
            return rt.cameras[name].values, registry[type_name][component]
        if type_name == "LIGHT":
            if context == "CURRENT":
                name = p.lights[index] if p is not None and index < len(p.lights) else None
            else:
                name = context
            if name not in rt.lights:
                raise NauscatError(f"getAttr/setAttr: no light '{context}' (id {index}); lights: {', '.join(rt.lights)}")
            return rt.lights[name].values, registry[type_name][component]
        if context == "CURRENT" and p is None:  # a pipeline script: the pass that ran last, else the first
            p = rt.sequencer.current_pass()
        name = (p.full_name if p is not None else None) if context == "CURRENT" else context
        if name not in rt.pass_values:
            raise NauscatError(f"getAttr/setAttr: no pass '{context}'; passes: {', '.join(rt.pass_values)}")
        return rt.pass_values[name], registry[type_name][component]

    def getAttr(self, type_name: str, context: str, component: str, index: int = 0) -> Any:
        values, adef = self._target(type_name, context, component, int(index))
        if type_name == "RENDERER" and component in ("FRAME_COUNT", "TIMER"):
            return self.rt.frame_count if component == "FRAME_COUNT" else self.rt.elapsed_seconds()
        value = values.get(component)
        if value is None and adef.readonly:
            raise NauscatError(f"getAttr: {type_name}.{component} is computed when a pass draws (for shaders, "
                               "through <valueof>); scripts read the attributes it is computed from")
        return value

    def setAttr(self, type_name: str, context: str, component: str, index: int, value: Any) -> None:
        values, adef = self._target(type_name, context, component, int(index))
        if adef.readonly:
            raise NauscatError(f"setAttr: {type_name}.{component} is read-only")
        old = values.get(component)
        if isinstance(value, (list, tuple)) and len(value) == 1 and not isinstance(old, tuple):
            value = value[0]  # a one-value table (Lua) is a scalar
        if isinstance(old, tuple):
            value = tuple(float(v) for v in value)
            if len(value) != len(old):
                raise NauscatError(f"setAttr: {type_name}.{component} takes {len(old)} values, got {len(value)}")
        elif isinstance(value, (list, tuple)):
            raise NauscatError(f"setAttr: {type_name}.{component} takes one value, got {len(value)}")
        elif isinstance(old, bool):
            value = bool(value)
        elif isinstance(old, int):
            value = int(value)
        elif isinstance(old, float):
            value = float(value)
        values[component] = value


    # ------------------------------------------------------------------ buffers and saving
    def _buffer_name(self, name: str) -> str:
        project = self.rt.project
        if project.buffer(str(name)) is None:
            known = [b.name for lib in project.libraries.values() for b in lib.buffers.values()]
            raise NauscatError(f"no buffer '{name}' (give its qualified name, Lib::buffer); buffers: "
                               f"{', '.join(known) or '(none)'}")
        return str(name)

    def getBuffer(self, name: str, offset: int, data_type: str, count: int = 1):
        """Values of `data_type` (FLOAT, UINT, VEC4, ...) at byte `offset` of buffer `name`: a number for
        a scalar type, a list for a vector or matrix; a list of `count` of those when count > 1."""
        if int(count) < 1:
            raise NauscatError(f"getBuffer: count must be at least 1, got {count}")
        return self.rt.gpu.get(self._buffer_name(name), int(offset), str(data_type), int(count))

    def setBuffer(self, name: str, offset: int, data_type: str, values) -> None:
        """Write `values` (a number, or a list of whole elements of `data_type`) at byte `offset`."""
        self.rt.gpu.set(self._buffer_name(name), int(offset), str(data_type), values)

    def _save_folder(self) -> str:
        """The folder saves go to: the one the user named (Runtime.save_folder), else the project's."""
        folder = getattr(self.rt, "save_folder", None) or os.path.dirname(os.path.abspath(self.rt.project.path))
        if not os.path.isdir(folder):
            raise NauscatError(f"cannot save into {folder}: it is not a folder")
        return folder

    def saveTexture(self, name: str) -> str:
        """Write texture `name` (Lib::texture or an attachment) to <name>.<frame>.png; returns the path."""
        name = str(name)
        if self.rt.project.texture(name) is None and self.rt.project.attachment_owner(name) is None:
            raise NauscatError(f"saveTexture: no texture '{name}' (give its qualified name, Lib::texture)")
        return buffers.save_texture(self.rt.gpu, name, self._save_folder())

    def saveBuffer(self, name: str) -> str:
        """Write buffer `name` to <name>.<frame>.txt (one element of its structure a line), or raw bytes
        to .nbb when it has no structure; returns the path."""
        return buffers.save_buffer(self.rt.gpu, self._buffer_name(name), self._save_folder())


def api_functions(api: ScriptAPI) -> dict[str, Any]:
    """The script functions: every public method of the API object."""
    return {name: getattr(api, name) for name in dir(type(api))
            if not name.startswith("_") and callable(getattr(type(api), name))}


class Scripts:
    """The project's scripts, loaded before the first frame: every Lua file into one Lua state (as
    Nau3D), every Python file into its own module; then `call(script, pass)` runs one."""

    def __init__(self, runtime):
        self.api = ScriptAPI(runtime)
        self.functions = api_functions(self.api)
        self.modules: dict[str, Any] = {}
        self.lua = None
        self.calls: dict[tuple[str, str], int] = {}  # (path, function) -> times called
        self.notes = 0  # lines the scripts printed
        scripts = m.project_scripts(runtime.project)
        for script in scripts:
            if script.path.lower().endswith(".lua"):
                self._lua(script).load(script)
            else:
                self._module(script)
        for script in scripts:  # every function the project names exists, before anything runs
            self._check(script)

    def _lua(self, script: m.Script):
        if self.lua is None:
            from .lua import LuaScripts, LuaUnavailable

            from .luaio import ScriptFiles

            rt = self.api.rt
            files = ScriptFiles(os.path.dirname(os.path.abspath(rt.project.path)), rt.project.access,
                                self.api._save_folder)  # io.open: reads in the project, writes in the save folder
            try:
                self.lua = LuaScripts(self.functions, lambda path, s: rt.project.access.read(path, "script file", s.loc),
                                      self.note, files)
            except LuaUnavailable as exc:
                raise ScriptError(exc.diagnostics[0].message, script.loc) from None
        return self.lua

    def _module(self, script: m.Script):
        module = self.modules.get(script.path)
        if module is None:
            source = self.api.rt.project.access.read(script.path, "script file", script.loc)
            module = types.ModuleType(f"nauscat_script_{len(self.modules)}")
            module.__file__ = script.path
            module.__dict__.update(self.functions)  # Nau3D's globals
            try:
                exec(compile(source, script.path, "exec"), module.__dict__)  # noqa: S102 - consented
            except (Exception, SystemExit, KeyboardInterrupt) as exc:
                raise self._located(exc, script) from None
            self.modules[script.path] = module
        return module

    def _check(self, script: m.Script) -> None:
        if script.path.lower().endswith(".lua"):
            if not self.lua.has(script.function):
                self.lua.call(script)  # says so, located at the script's tag
        elif not callable(getattr(self.modules[script.path], script.function, None)):
            raise ScriptError(f"script file {script.path} has no function '{script.function}'", script.loc)

    def note(self, text: str, loc: Location | None) -> None:
        """What a script prints: a note of the run, the first MAX_NOTES of them, then a count."""
        self.notes += 1
        diagnostics = self.api.rt.diagnostics
        if self.notes <= MAX_NOTES:
            diagnostics.append(Diagnostic("note", f"script output: {text}", loc))
        elif self.notes == MAX_NOTES + 1:
            diagnostics.append(Diagnostic("note", f"scripts printed more than {MAX_NOTES} lines; the rest is not shown",
                                          loc))

    def call(self, script: m.Script, current: m.Pass | None):
        self.api.current_pass = current
        key = (script.path, script.function)
        self.calls[key] = self.calls.get(key, 0) + 1
        if script.path.lower().endswith(".lua"):
            return self.lua.call(script)
        fn = getattr(self.modules[script.path], script.function)
        try:
            return fn()
        except NauscatError as exc:
            raise ScriptError(f"{script.function}() in {script.path}: {exc.format()}", script.loc) from None
        except (Exception, SystemExit, KeyboardInterrupt) as exc:  # a script cannot end nauscat
            raise self._located(exc, script) from None

    @staticmethod
    def _located(exc: BaseException, script: m.Script) -> ScriptError:
        frames = [f for f in traceback.extract_tb(exc.__traceback__) if f.filename == script.path]
        where = Location.at(script.path, frames[-1].lineno) if frames else script.loc
        return ScriptError(f"{type(exc).__name__} in script '{script.function}': {exc}", where)
