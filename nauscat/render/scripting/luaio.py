"""The files a consented Lua script may open with `io.open` (render/lua.py builds `io` on this).

Nau3D's scripts log with `io.open("flow", "a")` and `file:write(...)`. The sandbox gives them a
confined `io` instead of the machine's:

- reading (`"r"`): files inside the project's folder, relative names resolved against the project
  file's folder, read whole through the project's access rule (`project.access.read`: regular files
  only, bounded, the folder rule) when the file is opened;
- writing (`"w"`, `"a"`): files inside the save folder (`Runtime.save_folder`, `render
  --save-folder`; the project's folder by default), relative names resolved against it; every byte
  written counts against one budget per run (MAX_WRITE_BYTES); a write goes to the file at once
  (opened for appending, never following a link, never a FIFO or a device, closed again), so no
  descriptor stays open and an interrupted run leaves what was written;
- a name leading outside its folder (`..`, an absolute path, a link) is refused: the Lua side raises
  it as an error located at the script's line. A file that does not exist is what Lua's io.open
  says: nil and a message.

Nothing here raises: every function returns a status tuple for the Lua side to act on."""
from __future__ import annotations

import os
import stat
from typing import Callable

from ...errors import NauscatError
from ...files import Access

MAX_WRITE_BYTES = 64 << 20  # bytes all scripts of a run may write (Nau3D's logs are kilobytes)
MAX_READ_BYTES = 16 << 20  # the largest file a script may open for reading
MAX_OPEN = 256  # files open for writing at once (each a name and a position: no descriptor)
MAX_FILES = 1024  # distinct files the scripts of a run may write
_FLAGS = os.O_WRONLY | os.O_NONBLOCK | getattr(os, "O_NOFOLLOW", 0) | getattr(os, "O_CLOEXEC", 0) | \
    getattr(os, "O_NOCTTY", 0)


class ScriptFiles:
    """`open(mode, name)`, `write(handle, data)`, `close(handle)` for the Lua side's `io`."""

    def __init__(self, project_folder: str, access: Access, save_folder: Callable[[], str],
                 budget: int | None = None):
        self.project_folder = os.path.abspath(project_folder)
        self.access = access
        self.save_folder = save_folder
        self.budget = MAX_WRITE_BYTES if budget is None else budget
        self.written = 0
        self.handles: dict[int, str] = {}  # open for writing: handle -> path
        self.paths: set[str] = set()  # every file opened for writing this run
        self._next = 1

    # ------------------------------------------------------------------ helpers
    @staticmethod
    def _resolve(folder: str, name: str, what: str) -> tuple[str | None, str]:
        """(path, "") inside `folder`, or (None, why not)."""
        if not isinstance(name, str) or not name or "\0" in name:
            return None, f"io.open: '{name}' is not a file name"
        name = name.replace("\\", "/")
        path = os.path.normpath(os.path.join(folder, name))
        real_folder = os.path.realpath(folder)
        real = os.path.realpath(path)
        if os.path.commonpath([real_folder, real]) != real_folder or real == real_folder:
            return None, (f"io.open: '{name}' leads outside {what} {folder} (to {real}): scripts "
                          + ("read only files inside the project's folder" if what == "the project's folder" else
                             "write only inside the save folder (render --save-folder FOLDER, Runtime.save_folder)"))
        return path, ""

    # ------------------------------------------------------------------ the Lua side's calls
    def open(self, mode: str, name: str) -> tuple:
        """("data", bytes) for reading, ("handle", n) for writing, ("missing", message) for a file that
        cannot be opened (Lua returns nil, message), ("refused", message) for a name or a mode the
        sandbox refuses (Lua raises it)."""
        if mode == "r":
            path, why = self._resolve(self.project_folder, name, "the project's folder")
            if path is None:
                return "refused", why
            if not os.path.lexists(path):
                return "missing", f"{name}: No such file or directory"
            try:
                return "data", self.access.read(path, "script data file", None, must_be_inside=True,
                                                limit=MAX_READ_BYTES)
            except NauscatError as exc:
                return "refused", "io.open: " + "; ".join(d.message for d in exc.diagnostics)
        if mode not in ("w", "a"):
            return "refused", f"io.open: mode '{mode}' is not offered to scripts; valid: r, w, a (and rb, wb, ab)"
        try:
            folder = self.save_folder()
        except NauscatError as exc:
            return "refused", "io.open: " + exc.diagnostics[0].message
        path, why = self._resolve(folder, name, "the save folder")
        if path is None:
            return "refused", why
        if len(self.handles) >= MAX_OPEN:
            return "refused", f"io.open: more than {MAX_OPEN} files open for writing at once (close them)"
        if path not in self.paths and len(self.paths) >= MAX_FILES:
            return "refused", f"io.open: the scripts of this run wrote {MAX_FILES} files; nauscat's bound is {MAX_FILES}"
        status, message = self._append(path, b"", truncate=mode == "w")
        if status != "ok":
            return status, message
        self.paths.add(path)
        handle, self._next = self._next, self._next + 1
        self.handles[handle] = path
        return "handle", handle

    def write(self, handle: int, data) -> tuple:
        """("ok", n) or ("refused", message): `data` appended to the handle's file, counted."""
        path = self.handles.get(int(handle))
        if path is None:
            return "refused", "attempt to use a closed file"
        if isinstance(data, str):
            data = data.encode("utf-8")
        elif not isinstance(data, bytes):  # a list of byte values: what Lua sends for non-UTF-8 strings
            data = bytes(int(v) & 0xFF for v in data.values())
        if self.written + len(data) > self.budget:
            return "refused", (f"file:write: the scripts of this run wrote more than {self.budget >> 20} MiB "
                               "(nauscat's bound on what scripts write)")
        status, message = self._append(path, data)
        if status != "ok":
            return status, message
        self.written += len(data)
        return "ok", len(data)

    def close(self, handle: int) -> tuple:
        return ("ok", 0) if self.handles.pop(int(handle), None) else ("refused", "attempt to use a closed file")

    def _append(self, path: str, data: bytes, truncate: bool = False) -> tuple:
        """Write `data` at the end of the regular file `path` (created if missing); a link, a FIFO, a
        device or a folder is refused without blocking."""
        try:
            st = os.lstat(path)
        except FileNotFoundError:
            st = None
        except OSError as exc:
            return "missing", f"{os.path.basename(path)}: {exc.strerror}"
        if st is not None and not stat.S_ISREG(st.st_mode):
            kind = "a link" if stat.S_ISLNK(st.st_mode) else "not a regular file"
            return "refused", f"io.open: {path} is {kind}: scripts write only regular files"
        try:
            fd = os.open(path, _FLAGS | os.O_CREAT | os.O_APPEND | (os.O_TRUNC if truncate else 0), 0o666)
        except OSError as exc:
            return "missing", f"{os.path.basename(path)}: {exc.strerror}"
        try:
            if not stat.S_ISREG(os.fstat(fd).st_mode):
                return "refused", f"io.open: {path} is not a regular file: scripts write only regular files"
            view = memoryview(data)
            while view:
                view = view[os.write(fd, view):]
        except OSError as exc:
            return "missing", f"{os.path.basename(path)}: {exc.strerror}"
        finally:
            os.close(fd)
        return "ok", ""


# The Lua side of io, run inside the sandbox's setup (render/scripting/lua.py) with its locals:
# `make_io(fopen, fwrite, fclose)` builds the table scripts get as `io`
IO_LUA = r"""
-- io for consented scripts (render/luaio.py decides what a name may open): a file open for reading
-- holds its whole text, read when it was opened; a write goes to Python at once; a handle is a table
-- only this side knows, so a forged one is refused. Errors carry no position: the handler locates
-- them at the script's line.
local function make_io(fopen, fwrite, fclose)
  local state = setmetatable({}, {__mode = "k"})
  local methods = {}
  local meta = {__index = methods, __metatable = "file", __name = "FILE*"}
  meta.__tostring = function(f) return state[f] and state[f].closed and "file (closed)" or "file" end

  local function check(f, name)
    local s = state[f]
    if not s then error("bad argument #1 to '" .. name .. "' (FILE* expected, got " .. type(f) .. ")", 0) end
    if s.closed then error("attempt to use a closed file", 0) end
    return s
  end

  local number_patterns = {"^%s*[%+%-]?0[xX][%x%.]+[pP][%+%-]?%d+", "^%s*[%+%-]?0[xX][%x%.]+",
                           "^%s*[%+%-]?%d*%.?%d*[eE][%+%-]?%d+", "^%s*[%+%-]?%d*%.?%d*"}
  local function read1(s, fmt, i)
    local data, pos = s.data, s.pos
    if math.type(fmt) then
      if fmt < 0 then error("bad argument #" .. i .. " to 'read' (invalid format)", 0) end
      if pos > #data then return nil end  -- read(0) is "" before the end, nil at it
      s.pos = pos + math.floor(fmt)
      return data:sub(pos, s.pos - 1)
    end
    local c = type(fmt) == "string" and sub(rawgsub(fmt, "^%*", ""), 1, 1) or ""
    if c == "a" then s.pos = #data + 1 return data:sub(pos) end
    if c == "l" or c == "L" then
      if pos > #data then return nil end
      local e = rawfind(data, "\n", pos, true)
      if not e then s.pos = #data + 1 return data:sub(pos) end
      s.pos = e + 1
      return data:sub(pos, c == "l" and e - 1 or e)
    end
    if c == "n" then
      for _, pattern in ipairs(number_patterns) do
        local a, b = rawfind(sub(data, pos, pos + 200), pattern)  -- Lua's io reads at most 200 characters
        local v = a and tonumber(sub(data, pos + a - 1, pos + b - 1))
        if v then s.pos = pos + b return v end
      end
      return nil
    end
    error("bad argument #" .. i .. " to 'read' (invalid format)", 0)
  end

  function methods.read(f, ...)
    local s = check(f, "read")
    if not s.data then return nil, "Bad file descriptor", 9 end
    local n = select("#", ...)
    if n == 0 then return read1(s, "l", 1) end
    local out = {}
    for i = 1, n do
      out[i] = read1(s, (select(i, ...)), i)
      if out[i] == nil then return unpack(out, 1, i) end
    end
    return unpack(out, 1, n)
  end

  function methods.lines(f, ...)
    local s = check(f, "lines")
    local formats = pack(...)
    return function()
      if s.closed then error("file is already closed", 0) end
      if formats.n == 0 then return read1(s, "l", 1) end
      return methods.read(f, unpack(formats, 1, formats.n))
    end
  end

  function methods.write(f, ...)
    local s = check(f, "write")
    if not s.id then return nil, "Bad file descriptor", 9 end
    local parts = {}
    for i = 1, select("#", ...) do
      local v = select(i, ...)
      if type(v) == "string" then parts[i] = v
      elseif math.type(v) == "integer" then parts[i] = string.format("%d", v)
      elseif type(v) == "number" then parts[i] = string.format("%.14g", v)
      else error("bad argument #" .. i .. " to 'write' (string expected, got " .. type(v) .. ")", 0) end
    end
    local data = concat(parts)
    if utf8.len(data) == nil then  -- Python takes UTF-8 text from Lua: other bytes travel as numbers
      local bytes = {}
      for i = 1, #data do bytes[i] = data:byte(i) end
      data = bytes
    end
    local status, value = fwrite(s.id, data)
    if status == "refused" then error(value, 0) end
    if status ~= "ok" then return nil, value end
    return f
  end

  function methods.close(f)
    local s = check(f, "close")
    s.closed, s.data = true, nil
    if s.id then fclose(s.id) end
    return true
  end

  function methods.flush(f) check(f, "flush") return f end
  function methods.setvbuf(f) check(f, "setvbuf") return true end

  function methods.seek(f, whence, offset)
    local s = check(f, "seek")
    whence, offset = whence or "cur", offset or 0
    if not s.data then error("file:seek: a file open for writing only appends in nauscat's sandbox", 0) end
    local base = (whence == "set" and 0) or (whence == "cur" and s.pos - 1) or (whence == "end" and #s.data)
    if not base or not math.type(offset) then error("bad argument to 'seek' (invalid option)", 0) end
    if base + offset < 0 then return nil, "Invalid argument", 22 end
    s.pos = base + offset + 1
    return base + offset
  end

  local function open(name, mode)
    if type(name) ~= "string" then error("bad argument #1 to 'open' (string expected, got " .. type(name) .. ")", 0) end
    mode = mode == nil and "r" or mode
    if type(mode) ~= "string" then error("bad argument #2 to 'open' (string expected, got " .. type(mode) .. ")", 0) end
    local base, plus = rawmatch(mode, "^([rwa])(%+?)b?$")
    if not base then error("bad argument #2 to 'open' (invalid mode '" .. mode .. "')", 0) end
    if plus ~= "" then
      error("io.open: mode '" .. mode .. "' (reading and writing one file) is not offered to scripts; valid: r, w, a", 0)
    end
    local status, value = fopen(base, name)
    if status == "refused" then error(value, 0) end
    if status == "missing" then return nil, value, 2 end
    local f = setmetatable({}, meta)
    state[f] = status == "data" and {data = value, pos = 1} or {id = value}
    return f
  end

  local io = {open = open}
  function io.lines(name, ...)
    if name == nil then error("io.lines() reads standard input, which scripts do not have: give a file name", 0) end
    local f, message = open(name, "r")
    if not f then error(message, 0) end
    local s, formats = state[f], pack(...)
    return function()
      if s.closed then return nil end
      local v = formats.n == 0 and read1(s, "l", 1) or (methods.read(f, unpack(formats, 1, formats.n)))
      if v == nil then methods.close(f) end
      return v
    end
  end
  function io.close(f)
    if f == nil then error("io.close() closes standard output, which scripts do not have: close a file", 0) end
    return methods.close(f)
  end
  function io.type(f)
    local s = rawget(state, f)
    return s and (s.closed and "closed file" or "file") or nil
  end
  local why = {popen = "io.popen runs programs: it is not offered to scripts",
               tmpfile = "io.tmpfile is not offered to scripts: open a file of the save folder with io.open(name, \"w\")"}
  for _, k in ipairs({"read", "input", "stdin"}) do why[k] = "io." .. k .. " is standard input, which scripts do not have" end
  for _, k in ipairs({"write", "output", "stdout", "stderr"}) do
    why[k] = "io." .. k .. " is standard output, which scripts do not have: use print(...), or io.open(name, \"a\")"
  end
  return setmetatable(io, {__metatable = "io", __index = function(_, k)
    if why[k] then error(why[k], 0) end
    return nil
  end})
end
"""
