"""Files in and out.

In: the one way to read a file a project names (`Access.read`). It requires a regular file — a FIFO,
a device or a folder is refused without being opened for a blocking read — reads at most a bound, and
applies the project-folder rule: a file outside the project's folder (the project file's folder, or
the nearest parent holding a `.nauscat-root`) and outside every `--allow-outside` folder is reported,
and its contents never appear in a message.

Out: atomic writes, a temporary file in the same folder renamed into place, so an interrupted run
never leaves a half-written PNG, .npy or report behind; whole folders the same way (`atomic_folder`)."""
from __future__ import annotations

import contextlib
import os
import shutil
import stat
import tempfile
from dataclasses import dataclass
from typing import BinaryIO, Callable, Iterator

from .errors import LoadError, Location, NauscatError

MiB = 1024 * 1024
# how much of each kind of file nauscat reads at most; a larger one is refused before it is read
LIMITS = {"project file": 64 * MiB, "material library": 64 * MiB, "shader file": 16 * MiB,
          "#include file": 16 * MiB, "script file": 16 * MiB, "model file": 512 * MiB, "MTL file": 64 * MiB,
          "texture image": 512 * MiB, "capture manifest": 64 * MiB, "mapping file": 16 * MiB,
          "array": 4096 * MiB}


def _kind_of(mode: int) -> str:
    if stat.S_ISDIR(mode):
        return "a directory"
    if stat.S_ISFIFO(mode):
        return "a FIFO (named pipe)"
    if stat.S_ISCHR(mode) or stat.S_ISBLK(mode):
        return "a device"
    if stat.S_ISSOCK(mode):
        return "a socket"
    return "not a regular file"


def read_regular(path: str, what: str, loc: Location | None = None, limit: int | None = None,
                 opened: Callable | None = None) -> bytes:
    """The bytes of the regular file `path`, at most `limit` (default: the limit for `what`). Never
    blocks on a FIFO or a device: it is opened non-blocking and refused after fstat. `opened(fd, st,
    path, what, location)` checks the opened file before its size is looked at (Access's rule)."""
    limit = LIMITS.get(what, 64 * MiB) if limit is None else limit
    where = loc or Location(path_override=path)
    try:
        fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK | getattr(os, "O_NOCTTY", 0) | getattr(os, "O_CLOEXEC", 0))
    except FileNotFoundError:
        raise LoadError(f"{what} not found: {path}", where) from None
    except IsADirectoryError:
        raise LoadError(f"{what} {path} is a directory, not a file", where) from None
    except OSError as exc:
        raise LoadError(f"cannot read {what} {path}: {exc.strerror}", where) from None
    try:
        st = os.fstat(fd)
        if not stat.S_ISREG(st.st_mode):
            raise LoadError(f"{what} {path} is {_kind_of(st.st_mode)}, not a regular file: refused", where)
        if opened is not None:
            opened(fd, st, path, what, where)
        if st.st_size > limit:
            raise LoadError(f"{what} {path} is {st.st_size} bytes, over the {limit}-byte limit for a {what}", where)
        os.set_blocking(fd, True)
        chunks, total = [], 0
        while total <= limit:  # bounded even if the file grows while it is read
            chunk = os.read(fd, min(1 << 20, limit + 1 - total))
            if not chunk:
                break
            chunks.append(chunk)
            total += len(chunk)
        if total > limit:
            raise LoadError(f"{what} {path} grew past the {limit}-byte limit while it was read", where)
        return b"".join(chunks)
    except OSError as exc:
        raise LoadError(f"cannot read {what} {path}: {exc.strerror}", where) from None
    finally:
        os.close(fd)


def is_regular(path: str) -> bool:
    try:
        return stat.S_ISREG(os.stat(path).st_mode)
    except OSError:
        return False


def owned_by_user(folder: str) -> bool:
    """Whether the folder belongs to the user running nauscat (the hard-link rule)."""
    try:
        return os.stat(folder).st_uid == os.geteuid()
    except OSError:
        return False


@dataclass(frozen=True)
class Access:
    """Where a project's files may come from: its folder `root`, plus the `allowed` folders the user
    named with --allow-outside. A file outside them is an error for every kind of file, in every mode
    (--lenient too), and is refused before it is opened, so no message tells its size or its contents.
    Links are followed and the resolved file is checked: a symbolic link leading out is outside. A
    file with several hard links is refused when the project's folder is not the user's own (a
    hard link made by someone else can point at any file the user may read). `strict` is kept for the
    callers that pass it; it no longer changes this rule."""

    root: str | None = None
    allowed: tuple[str, ...] = ()
    strict: bool = False

    def with_allowed(self, folders) -> "Access":
        return Access(self.root, tuple(os.path.realpath(f) for f in folders), self.strict)

    def inside(self, path: str) -> bool:
        """Inside the project's folder or an allowed one (links followed)."""
        if self.root is None:
            return True
        return self._within(os.path.realpath(path))

    def _within(self, real: str) -> bool:
        return any(os.path.commonpath([folder, real]) == folder for folder in (self.root, *self.allowed))

    def outside_message(self, what: str, rel: str, path: str) -> str:
        from .project.loader.paths import ROOT_MARKER

        return (f"{what} '{escape_name(rel)}' leads outside the project's folder {escape_name(self.root)}; it is not "
                f"read: pass --allow-outside FOLDER (Runtime/load: allow_outside=) or put a '{ROOT_MARKER}' file in a "
                "common parent folder to allow it")

    def check(self, path: str, what: str, loc: Location | None = None, rel: str | None = None) -> None:
        """Refuse a path outside the project's folder (and the allowed ones), before it is opened."""
        if not self.inside(path):
            raise LoadError(self.outside_message(what, rel or path, path), loc)

    def read(self, path: str, what: str, loc: Location | None = None, *, rel: str | None = None,
             must_be_inside: bool = False, limit: int | None = None) -> bytes:
        """Read a file the project names: refused when outside the project's folder (checked on the
        resolved path before opening, and on the opened file itself after)."""
        self.check(path, what, loc, rel)
        return read_regular(path, what, loc, limit, opened=self._opened if self.root is not None else None)

    def _opened(self, fd: int, st: os.stat_result, path: str, what: str, where: Location) -> None:
        """The checks on the opened file: where it really is (a link swapped in after the check is
        caught here), and the hard-link rule."""
        real = _fd_path(fd)
        if real is not None and not self._within(real):
            raise LoadError(self.outside_message(what, path, path), where)
        if st.st_nlink > 1 and not owned_by_user(self.root):
            raise LoadError(f"{what} {escape_name(path)} has {st.st_nlink} hard links and the project's folder "
                            f"{escape_name(self.root)} is not yours: a hard link may lead to a file outside the folder, "
                            "so it is not read (copy the file, or pass --allow-outside for the folder)", where)

    def quotable(self, path: str) -> bool:
        """Whether a message may quote this file's lines (only files the project may read)."""
        return self.inside(path)


def _fd_path(fd: int) -> str | None:
    try:
        real = os.readlink(f"/proc/self/fd/{fd}")
    except OSError:
        return None
    return real if real.startswith("/") else None


def escape_name(name) -> str:
    """A file name as a message shows it: a newline escaped (the other control characters are escaped
    in every message, nauscat.errors.printable)."""
    return str(name).replace("\n", "\\n")


# ------------------------------------------------------------------------------------------- out

def atomic_write(path: str, write: Callable[[BinaryIO], object]) -> None:
    folder = os.path.dirname(os.path.abspath(path)) or "."
    if not os.path.isdir(folder):
        raise NauscatError(f"cannot write {path}: folder {folder} does not exist")
    if os.path.isdir(path):
        raise NauscatError(f"cannot write {path}: it is a directory")
    try:
        fd, tmp = tempfile.mkstemp(prefix=_temp_prefix(), dir=folder)
    except OSError as exc:
        raise NauscatError(f"cannot write {path}: {exc.strerror}") from None
    try:
        with os.fdopen(fd, "wb") as fh:
            write(fh)
        os.chmod(tmp, 0o666 & ~_umask())  # mkstemp makes 0600; a PNG should be as readable as any file
        os.replace(tmp, path)
    except OSError as exc:
        _remove(tmp)
        raise NauscatError(f"cannot write {path}: {exc.strerror or exc}") from None
    except BaseException:
        _remove(tmp)
        raise


def _temp_prefix() -> str:
    """Temporary names carry the writer's pid, so a watcher can remove what a killed child left."""
    return f".nauscat-{os.getpid()}-"


def remove_temporaries(folder: str, pid: int) -> None:
    """Remove the temporary files and folders process `pid` left in `folder`."""
    import glob

    for pattern in (f".nauscat-{pid}-*", f".*.nauscat-{pid}-*"):
        for path in glob.glob(os.path.join(glob.escape(folder), pattern)):
            _remove(path)


def _remove(path: str) -> None:
    with contextlib.suppress(OSError):
        if os.path.isdir(path) and not os.path.islink(path):
            shutil.rmtree(path)
        else:
            os.unlink(path)


@contextlib.contextmanager
def atomic_folder(path: str) -> Iterator[str]:
    """Write a whole folder (a capture, a report, results) all or nothing: the body fills a temporary
    folder beside `path`, which replaces `path` only when the body completes. An interrupted or failed
    run leaves the previous folder untouched and no partial one."""
    path = os.path.abspath(path)
    parent = os.path.dirname(path)
    if os.path.exists(path) and not os.path.isdir(path):
        raise NauscatError(f"cannot write the folder {path}: a file of that name exists")
    try:
        os.makedirs(parent, exist_ok=True)
        tmp = tempfile.mkdtemp(prefix=f".{os.path.basename(path)}{_temp_prefix()}", dir=parent)
    except OSError as exc:
        raise NauscatError(f"cannot write the folder {path}: {exc.strerror}") from None
    try:
        yield tmp
        os.chmod(tmp, 0o777 & ~_umask())
        old = None
        if os.path.exists(path):
            old = tempfile.mkdtemp(prefix=f".{os.path.basename(path)}.old-", dir=parent)
            os.rmdir(old)
            os.rename(path, old)
        os.rename(tmp, path)
        if old:
            _remove(old)
    except OSError as exc:
        _remove(tmp)
        raise NauscatError(f"cannot write the folder {path}: {exc.strerror or exc}") from None
    except BaseException:
        _remove(tmp)
        raise


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def write_png(path: str, image) -> None:
    from PIL import Image

    atomic_write(path, lambda fh: Image.fromarray(image).save(fh, format="PNG"))


def write_text(path: str, text: str) -> None:
    atomic_write(path, lambda fh: fh.write(text.encode("utf-8")))
