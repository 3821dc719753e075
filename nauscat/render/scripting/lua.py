"""Lua scripts as Nau3D runs them, through lupa (Lua 5.3, the Lua Nau3D links).

Nau3D has ONE Lua state for a project: every Lua file its scripts name is executed into it (its
functions are globals), and a script is a global function called by name — which is why script
names must be unique across Lua files (the loader checks it, as Nau3D's `luaCheckScriptName`). Here
too: one state per runtime, each file run once, in the order the project first names it, before the
first frame. What a script gets is Nau3D's API over render/scripts.py's ScriptAPI, the one Python
scripts get, with Nau3D's calling convention: values travel in tables,

    getAttr("CAMERA", "Master", "POSITION", 0, t)   -- fills t[1..4]; a scalar lands in t[1]
    setAttr("CAMERA", "Slave", "POSITION", 0, t)    -- reads t[1..n]; one value is a scalar

Every public function of ScriptAPI is bridged the same way: `get*` fill the table given last,
`set*` read the table given last, the others pass their arguments and return their result. Numbers
come back as Lua floats and booleans as 1/0, as Nau3D pushes them (lua_pushnumber of its ints).

The state is a sandbox: a consented script is still an untrusted project's code. It gets the base
functions that touch nothing outside Lua (no load, dofile, loadfile, require, collectgarbage),
string (without dump), table, math, utf8 and coroutine, print (which becomes a note of the run) and
the API; `os`, `debug`, `package`, `require`, `load`, `dofile` and `loadfile` are absent, and
naming one is a located error saying so. `io` is confined (render/luaio.py): `io.open`, `io.lines`,
`io.close`, `io.type` and the file methods, reading files of the project's folder and writing
(w, a) files of the save folder, within a byte budget per run; no popen, no standard streams. Files are compiled as text only (no bytecode), read through
the project's access rule. Each call runs under a time bound (MAX_SECONDS of the thread's CPU
time, checked every HOOK_EVERY Lua instructions, in every coroutine; once it is up, at every
instruction, and a script's own xpcall handler is no longer called), and the whole state under a
memory bound (MAX_MEMORY bytes). What the hook cannot reach is refused instead: metatables with
__gc (finalizers run outside any call), and patterns whose worst case in Lua's C matcher passes
luabounds.MAX_STEPS. print is bounded in bytes (MAX_PRINT in all, MAX_PRINT_LINE shown a line). Python objects never reach Lua: the bridge passes numbers,
strings and booleans, and builds tables from them."""
from __future__ import annotations

import importlib
import re
import time
from typing import Callable

from ...errors import Location, NauscatError, ScriptError, display_path
from ...project import model as m
from .luabounds import MAX_STEPS, PATTERN_GUARD
from .luaio import IO_LUA

MAX_MEMORY = 64 << 20  # bytes for the whole Lua state: Nau3D's scripts use kilobytes
MAX_SECONDS = 10.0  # CPU seconds per call of a script (or per file's top level)
MAX_PRINT = 1 << 20  # bytes the scripts of a run may print in all
MAX_PRINT_LINE = 4096  # bytes of one print shown (the rest is counted)
HOOK_EVERY = 1000  # Lua instructions between two looks at the clock
LUA_MODULES = ("lua53", "lua54", "lua52", "lua51")  # Nau3D links Lua 5.3; the others only if lupa lacks it
ABSENT = ("os", "io", "debug", "package", "require", "load", "dofile", "loadfile", "collectgarbage",
          "loadstring", "module", "python")
NAU3D_API = ("getAttr", "setAttr", "getBuffer", "setBuffer", "saveTexture", "saveBuffer", "saveProfiler",
             "screenshot")


class LuaUnavailable(NauscatError):
    """lupa is not installed."""


def lua_module():
    """lupa's Lua 5.3 module (or the nearest version lupa offers), and its version string."""
    try:
        importlib.import_module("lupa")
    except ImportError:
        raise LuaUnavailable("this project's scripts are Lua: running them needs lupa "
                             "(python3 -m pip install lupa)") from None
    for name in LUA_MODULES:
        try:
            return importlib.import_module(f"lupa.{name}")
        except ImportError:
            continue
    raise LuaUnavailable(f"lupa offers none of the Lua versions nauscat runs ({', '.join(LUA_MODULES)})")


# The privileged side, run once with the real globals: it builds the sandbox and returns the three
# functions Python uses. Script code only ever sees `env`.
_SETUP = r"""
local invoke, note, api_names, nau3d_api, absent, max_seconds, hook_every, clock, max_print, max_line, max_steps,
      fopen, fwrite, fclose = ...
local load, type, select, error, pairs, ipairs, tostring, xpcall, pcall, setmetatable, rawget =
      load, type, select, error, pairs, ipairs, tostring, xpcall, pcall, setmetatable, rawget
local concat, pack, unpack = table.concat, table.pack, table.unpack
local getinfo, sethook = debug.getinfo, debug.sethook
local rawfind, rawmatch, rawgmatch, rawgsub, sub = string.find, string.match, string.gmatch, string.gsub, string.sub
local cocreate, coresume, corunning = coroutine.create, coroutine.resume, coroutine.running
local main_thread = corunning()

local function copy(t) local c = {} for k, v in pairs(t) do c[k] = v end return c end
%%PATTERNS%%
string.dump = nil  -- also gone from the strings' own metatable
getmetatable("").__metatable = "string"

local env = {}
for _, k in ipairs({"assert", "error", "ipairs", "next", "pairs", "pcall", "select", "tonumber", "tostring",
                    "type", "xpcall", "rawequal", "rawget", "rawset", "rawlen", "setmetatable", "getmetatable",
                    "_VERSION"}) do env[k] = _G[k] end
env.string, env.table, env.math, env.utf8, env.coroutine = copy(string), copy(table), copy(math), copy(utf8),
                                                          copy(coroutine)
env._G = env

local function where(level)
  local info = getinfo(level + 1, "Sl")
  return info and info.source or "", info and info.currentline or 0
end

-- print: bounded in bytes (in all, and each line shown), not only in lines (the runtime's notes)
local printed = 0
env.print = function(...)
  local n, parts = select("#", ...), {}
  for i = 1, n do
    parts[i] = tostring((select(i, ...)))
    printed = printed + #parts[i] + 1
    if printed > max_print then
      error("print: the scripts printed more than " .. (max_print // 1024) .. " KiB in all (nauscat's bound on " ..
            "what scripts print)", 2)
    end
  end
  local text = concat(parts, "\t")
  if #text > max_line then text = sub(text, 1, max_line) .. " ... (" .. (#text - max_line) .. " more bytes)" end
  note(text, where(2))
end

-- finalizers would run outside any script call (at a collection, at the state's close) and so outside
-- the time bound: a metatable with __gc is refused (Lua 5.3 marks an object for finalization only
-- when its metatable has __gc as it is set, so checking here is enough)
env.setmetatable = function(t, mt)
  if type(mt) == "table" and rawget(mt, "__gc") ~= nil then
    error("setmetatable: a metatable with __gc (a finalizer) is not offered to scripts: finalizers run outside " ..
          "the script's time bound", 2)
  end
  return setmetatable(t, mt)
end

local function bridge(name)
  local kind = name:sub(1, 3)
  if kind == "get" or kind == "set" then
    return function(...)
      local n = select("#", ...)
      local last = n > 0 and select(n, ...) or nil
      if type(last) ~= "table" then
        error(name .. ": the last argument is the table that " .. (kind == "get" and "receives" or "holds") ..
              " the values, as in Nau3D: " .. name .. "(..., {" .. (kind == "get" and "" or "values") .. "})", 2)
      end
      local ok, result = invoke(name, pack(...), kind == "get" and n - 1 or n)
      if not ok then error(result, 2) end
      if kind == "get" then for i = 1, #result do last[i] = result[i] end end
    end
  end
  return function(...)
    local ok, result = invoke(name, pack(...), select("#", ...))
    if not ok then error(result, 2) end
    return result
  end
end


%%IO%%
local missing = {}
if fopen then env.io = make_io(fopen, fwrite, fclose) end
for _, name in ipairs(absent) do
  missing[name] = name .. " is not available to scripts: nauscat runs a project's Lua in a sandbox that " ..
                  "gives Nau3D's API, not the machine (no os, debug, package, require, load, dofile, loadfile; " ..
                  "io opens only files of the project's folder, and writes only in the save folder)"
end
for _, name in ipairs(nau3d_api) do
  missing[name] = name .. "() is part of Nau3D's Lua API that nauscat does not offer"
end
for _, name in ipairs(api_names) do env[name] = bridge(name); missing[name] = nil end
setmetatable(env, {__metatable = "sandbox", __index = function(_, k)
  local why = missing[k]
  if why then error(why, 2) end
  return nil
end})

-- the time bound: a count hook on the state (coroutines inherit it). Once the time is up it fires at
-- every instruction, so a script that catches the error with pcall meets it again at its next one
-- Every coroutine a script makes is known (weakly), so that once the time is up the hook fires at
-- every instruction of every thread: a loop in a coroutine resumed under pcall meets it too
local deadline, expired = nil, false
local threads = setmetatable({}, {__mode = "k"})
local hook
local function hook_all(count)
  sethook(main_thread, hook, "", count)
  for co in pairs(threads) do sethook(co, hook, "", count) end
end
hook = function()
  if deadline and clock() > deadline then
    local info = getinfo(2, "S")  -- only a script's own code is stopped, never this side's
    if info and sub(info.source, 1, 5) == "=lua#" then
      if not expired then expired = true hook_all(1) sethook(hook, "", 1) end
      error("time", 0)
    end
  end
end
hook_all(hook_every)
env.coroutine.create = function(fn)
  local co = cocreate(fn)
  threads[co] = true
  sethook(co, hook, "", expired and 1 or hook_every)
  return co
end
-- the time-out is raised inside the hook, where Lua runs a message handler with hooks off: once the
-- time is up a script's own handler is not called (the error goes on as it is)
env.xpcall = function(fn, handler, ...)
  if type(handler) ~= "function" then
    error("bad argument #2 to 'xpcall' (function expected, got " .. type(handler) .. ")", 2)
  end
  return xpcall(fn, function(e) if expired then return e end return handler(e) end, ...)
end
env.coroutine.wrap = function(fn)
  local co = env.coroutine.create(fn)
  return function(...)
    local result = pack(coresume(co, ...))
    if not result[1] then error(result[2], 0) end
    return unpack(result, 2, result.n)
  end
end

local function handler(err)
  local level, source, line = 2, nil, 0
  while true do
    local info = getinfo(level, "Sl")
    if not info then break end
    if info.source:sub(1, 5) == "=lua#" then source, line = info.source, info.currentline break end
    level = level + 1
  end
  local ok, text = pcall(tostring, err)
  return {text = ok and text or "(an error value that is not a string)", source = source, line = line}
end

local function guarded(fn, ...)
  deadline, expired = clock() + max_seconds, false
  local result = pack(xpcall(fn, handler, ...))
  deadline = nil
  if expired then hook_all(hook_every) sethook(hook, "", hook_every) end
  if not result[1] then
    local e = result[2]
    local text = expired and ("the script ran longer than " .. max_seconds .. " s of CPU (nauscat's bound on a " ..
                              "script call)") or (type(e) == "table" and e.text)
    if type(e) == "table" then return false, text, e.source, e.line end
    if expired then return false, text, nil, 0 end
    return false, tostring(e), nil, 0  -- memory errors skip the handler
  end
  return true, result[2]
end

local function run_file(source, chunkname)
  local chunk, err = load(source, chunkname, "t", env)
  if not chunk then return false, err, nil, 0 end
  return guarded(chunk)
end

local function call(name)
  local fn = rawget(env, name)
  if type(fn) ~= "function" then return false, nil, nil, 0 end
  return guarded(fn)
end

local function exists(name) return type(rawget(env, name)) == "function" end

return run_file, call, exists
"""

_SETUP = _SETUP.replace("%%PATTERNS%%", PATTERN_GUARD).replace("%%IO%%", IO_LUA)
_POSITION = re.compile(r"lua#(\d+):(\d+):\s*")


class LuaScripts:
    """The project's Lua state: its files run in order, then script functions called by name."""

    def __init__(self, api_functions: dict[str, Callable], read: Callable[[str, m.Script], str], note, files=None):
        self.lua = lua_module()
        self.version = None
        self.functions = api_functions
        self.note = note  # note(text, Location): where print() output goes
        self.files: list[str] = []  # chunk n is files[n]
        try:
            self.runtime = self.lua.LuaRuntime(register_eval=False, register_builtins=False,
                                               unpack_returned_tuples=True, max_memory=MAX_MEMORY,
                                               attribute_filter=_no_attributes)
        except TypeError:  # a lupa without max_memory: say so instead of running unbounded
            raise LuaUnavailable("the installed lupa cannot bound a Lua state's memory (max_memory, lupa >= 2.0); "
                                 "upgrade lupa to run Lua scripts") from None
        self.version = self.runtime.eval("_VERSION")
        # the clock is this thread's CPU time: llvmpipe's threads, still drawing, do not count
        setup = self.runtime.execute(_SETUP, self._invoke, self._print, self._strings(api_functions),
                                     self._strings(NAU3D_API), self._strings(ABSENT), float(MAX_SECONDS),
                                     HOOK_EVERY, time.thread_time, MAX_PRINT, MAX_PRINT_LINE, MAX_STEPS,
                                     *((files.open, files.write, files.close) if files is not None else ()))
        self.files_io = files  # render/luaio.ScriptFiles: what io.open may open (None: no io)
        self._run_file, self._call, self._exists = setup
        self._read = read

    def _strings(self, names):
        return self.runtime.table_from(list(names))

    # ------------------------------------------------------------------ files and calls
    def load(self, script: m.Script) -> None:
        """Run a Lua file's top level into the shared state (once per file)."""
        if script.path in self.files:
            return
        source = self._read(script.path, script)
        self.files.append(script.path)
        ok, *rest = self._guard(lambda: self._run_file(source, f"=lua#{len(self.files) - 1}"))
        if not ok:
            raise self._error(rest, script, f"loading {display_path(script.path)}")

    def has(self, name: str) -> bool:
        """Whether the state defines a global function `name` (checked before the first frame)."""
        return bool(self._exists(name))

    def call(self, script: m.Script) -> bool:
        """Run a script; its result as Lua reads it (lua_toboolean: only nil and false are false, 0 is
        true), which is what Nau3D's test scripts return."""
        ok, *rest = self._guard(lambda: self._call(script.function))
        if not ok:
            if rest[0] is None:
                raise _script_error(f"no Lua file of this project defines a function '{script.function}' (Nau3D's "
                                    "scripts are global functions of the Lua files the project names)", script.loc)
            raise self._error(rest, script, f"script '{script.function}'")
        result = rest[0] if rest else None
        return result is not None and result is not False

    def _guard(self, run):
        try:
            return tuple(run())
        except self.lua.LuaMemoryError:
            return False, f"the scripts used more than {MAX_MEMORY >> 20} MiB of memory", None, 0
        except self.lua.LuaError as exc:  # raised outside the guarded call: its first line says what
            return False, str(exc).splitlines()[0] if str(exc) else "error", None, 0

    def _error(self, rest, script: m.Script, what: str):
        text, source, line = (list(rest) + [None, None, 0])[:3]
        text = text or "error"
        found = _POSITION.search(text)
        if source is None and found:  # compile errors carry their position only in the message
            source, line = f"=lua#{found.group(1)}", int(found.group(2))
        loc = script.loc
        if source and source.startswith("=lua#"):
            index = int(source[5:])
            if 0 <= index < len(self.files):
                loc = Location.at(self.files[index], int(line or 0) or 1)
        return _script_error(f"Lua error in {what}: {self._paths(text)}", loc)

    def _paths(self, text: str) -> str:
        """'lua#2:14: msg' → 'msg' for the located position; other positions named by file."""
        text = _POSITION.sub("", text, count=1) if _POSITION.match(text) else text

        def name(mt):
            i = int(mt.group(1))
            path = display_path(self.files[i]) if i < len(self.files) else "?"
            return f"{path}:{mt.group(2)}: "

        return _POSITION.sub(name, text)

    # ------------------------------------------------------------------ the bridge (called from Lua)
    def _invoke(self, name, packed, count):
        fn = self.functions.get(name)
        try:
            args = [_from_lua(self.lua, packed[i]) for i in range(1, int(count) + 1)]
            if name.startswith("set") and args and isinstance(args[-1], list) and len(args[-1]) == 1:
                args[-1] = args[-1][0]  # Nau3D: a one-value table is a scalar
            result = fn(*args)
        except NauscatError as exc:
            return False, name + ": " + "; ".join(d.message for d in exc.diagnostics)
        except (TypeError, ValueError) as exc:
            return False, f"{name}: {exc}"
        except Exception as exc:  # a bug of nauscat's, met by a script: located at the script's line
            return False, f"{name}: internal error {type(exc).__name__}: {exc} (please report it)"
        if name.startswith("get"):
            return True, self.runtime.table_from(_get_values(result))
        return True, _to_lua(self.runtime, result)

    def _print(self, text, source, line):
        loc = None
        if isinstance(source, str) and source.startswith("=lua#"):
            index = int(source[5:])
            if index < len(self.files):
                loc = Location.at(self.files[index], int(line or 1))
        self.note(str(text), loc)


def _no_attributes(obj, name, is_setting):
    raise AttributeError("Lua scripts cannot reach Python objects")


def _script_error(message: str, loc):
    return ScriptError(message, loc)


def _from_lua(lua, value):
    """A Lua value as a plain Python value: tables become lists of their 1..#t entries."""
    if lua.lua_type(value) == "table":
        out = [value[i] for i in range(1, len(value) + 1)]
        if any(lua.lua_type(v) is not None for v in out):
            raise ValueError("a table of values holds only numbers, strings and booleans")
        if not out and any(True for _ in value.keys()):
            raise ValueError("values travel in a list-like table {a, b, c}, not one with named fields")
        return out
    if lua.lua_type(value) is not None:
        raise ValueError(f"a {lua.lua_type(value)} cannot be passed to nauscat")
    return value


def _get_values(result) -> list:
    """What a get* call puts in the caller's table: numbers as floats, booleans as 1/0 (Nau3D's ints)."""
    if result is None:
        return []
    if hasattr(result, "tolist"):
        result = result.tolist()
    values = list(result) if isinstance(result, (list, tuple)) else [result]
    flat = []
    for v in values:
        if isinstance(v, (list, tuple)):
            flat += list(v)
        else:
            flat.append(v)
    return [float(v) if isinstance(v, (bool, int, float)) else str(v) for v in flat]


def _to_lua(runtime, result):
    if hasattr(result, "tolist"):
        result = result.tolist()
    if isinstance(result, (list, tuple)):
        return runtime.table_from([_to_lua(runtime, v) for v in result])
    if result is None or isinstance(result, (bool, int, float, str)):
        return result
    return str(result)
