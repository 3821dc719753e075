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
