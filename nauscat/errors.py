"""Diagnostics with source locations: the one error type every floor of nauscat raises.

A location is a file plus a character offset; line and column are computed only when a
message is formatted (Mitsuba's approach), so carrying locations around costs nothing.
"""
from __future__ import annotations

import bisect
import os
from dataclasses import dataclass


class SourceText:
    """The text of one file, able to turn an offset into a 1-based (line, column)."""

    def __init__(self, path: str, text: str):
        self.path = path
        self.text = text
        self._line_starts: list[int] | None = None

    def line_col(self, offset: int) -> tuple[int, int]:
        if self._line_starts is None:
            starts = [0]
            find = self.text.find
            pos = find("\n")
            while pos >= 0:
                starts.append(pos + 1)
                pos = find("\n", pos + 1)
            self._line_starts = starts
        offset = max(0, min(offset, len(self.text)))
        line = bisect.bisect_right(self._line_starts, offset)
        return line, offset - self._line_starts[line - 1] + 1


@dataclass(frozen=True)
class Location:
    """A place in a source file. `offset` is a character offset, or `line` is given directly."""

    source: SourceText | None = None
    offset: int = 0
    path_override: str | None = None
    line_override: int | None = None
    col_override: int | None = None

    @property
    def path(self) -> str:
        if self.path_override is not None:
            return self.path_override
        return self.source.path if self.source else "<unknown>"

    @property
    def line_col(self) -> tuple[int, int]:
        if self.line_override is not None:
            return self.line_override, self.col_override or 1
        if self.source is None:
            return 0, 0
        return self.source.line_col(self.offset)

    def __str__(self) -> str:
        line, col = self.line_col
        path = display_path(self.path).replace("\n", "\\n")
        return f"{path}:{line}:{col}" if line else path

    @staticmethod
    def at(path: str, line: int, col: int = 1) -> "Location":
        return Location(path_override=path, line_override=line, col_override=col)


def display_path(path: str) -> str:
    """Paths relative to the working directory when that is shorter, as compilers print them."""
    try:
        rel = os.path.relpath(path)
    except ValueError:
        return path
    return rel if len(rel) < len(path) else path


# terminal controls (C0 but newline and tab, DEL, C1) and the bidirectional overrides that can make a
# message read other than it is: every message escapes them
_UNSAFE = {c for c in range(0x20) if c not in (0x09, 0x0A)} | {0x7F} | set(range(0x80, 0xA0)) | \
    set(range(0x202A, 0x202F)) | set(range(0x2066, 0x206A)) | {0x200E, 0x200F, 0x061C}
_ESCAPES = {c: (f"\\x{c:02x}" if c < 0x100 else f"\\u{c:04x}") for c in _UNSAFE}


def printable(text: str) -> str:
    """`text` with terminal control characters and bidi overrides escaped (\\x1b, \\u202e)."""
    return text.translate(_ESCAPES)


@dataclass
class Diagnostic:
    severity: str  # "error" | "warning"
    message: str
    location: Location | None = None
    context_line: str | None = None  # the offending source line, shown under the message

    def __str__(self) -> str:
        where = f"{self.location}: " if self.location else ""
        # a diagnostic is one line (a newline in a file name a message quotes cannot forge another)
        text = f"{where}{self.severity}: {self.message.replace(chr(10), chr(92) + 'n')}"
        if self.context_line is not None:
            text += "\n    " + self.context_line.rstrip()
        return printable(text)


class NauscatError(Exception):
    """Raised with one or more diagnostics. Every expected failure is one of these."""

    exit_code = 2  # bad input

    def __init__(self, diagnostics: list[Diagnostic] | Diagnostic | str, location: Location | None = None):
        if isinstance(diagnostics, str):
            diagnostics = [Diagnostic("error", diagnostics, location)]
        elif isinstance(diagnostics, Diagnostic):
            diagnostics = [diagnostics]
        self.diagnostics = list(diagnostics)
        super().__init__(self.format())

    @property
    def errors(self) -> list[Diagnostic]:
        return [d for d in self.diagnostics if d.severity == "error"]

    def format(self) -> str:
        return "\n".join(str(d) for d in self.diagnostics)


class LoadError(NauscatError):
    """The project or one of its libraries could not be read."""


class GLError(NauscatError):
    """OpenGL could not be set up or failed while running (exit code 3)."""

    exit_code = 3


class ScriptError(NauscatError):
    """A user script failed; located at the script's line."""


class ShaderError(NauscatError):
    """A shader failed to compile or link; located in the user's shader file (bad input)."""


class Diagnostics:
    """Collects every problem in a load, like a compiler, instead of stopping at the first."""

    def __init__(self, lenient: bool = False):
        self.lenient = lenient
        self.items: list[Diagnostic] = []
        self._seen: set[str] = set()

    def error(self, message: str, location: Location | None = None, *, demotable: bool = False) -> None:
        """Record an error. A `demotable` error becomes a warning in lenient mode."""
        severity = "warning" if (demotable and self.lenient) else "error"
        self.items.append(Diagnostic(severity, message, location))

    def warning(self, message: str, location: Location | None = None) -> None:
        self.items.append(Diagnostic("warning", message, location))

    def warn_once(self, message: str, location: Location | None = None) -> None:
        """A warning reported once however often it happens (a uniform nothing feeds, per draw)."""
        if message in self._seen:
            return
        self._seen.add(message)
        self.items.append(Diagnostic("warning", message, location))

    @property
    def errors(self) -> list[Diagnostic]:
        return [d for d in self.items if d.severity == "error"]

    @property
    def warnings(self) -> list[Diagnostic]:
        return [d for d in self.items if d.severity == "warning"]

    def raise_if_errors(self, cls: type[NauscatError] = LoadError) -> None:
        if self.errors:
            raise cls(self.items)
