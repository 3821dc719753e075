"""GLSL sources: `#include` expansion with `#line` markers, and compiler messages mapped back to
the file and line the user wrote."""
from __future__ import annotations

import os
import re
from dataclasses import dataclass, field

from ..errors import Diagnostic, Location, ShaderError

_INCLUDE = re.compile(r'^\s*#\s*include\s+[<"]([^">]+)[">]')
_VERSION = re.compile(r"^\s*#\s*version\b")
# Mesa: "0:12(5): error: ..."; other drivers: "ERROR: 0:12: ..." and "0(12) : error ..."
_MESSAGE = [
    re.compile(r"^(?P<src>\d+):(?P<line>\d+)\((?P<col>\d+)\):\s*(?P<kind>error|warning)\s*:?\s*(?P<msg>.*)$"),
    re.compile(r"^(?P<kind>ERROR|WARNING):\s*(?P<src>\d+):(?P<line>\d+):\s*(?P<msg>.*)$"),
    re.compile(r"^(?P<src>\d+)\((?P<line>\d+)\)\s*:\s*(?P<kind>error|warning)\s*\S*:?\s*(?P<msg>.*)$"),
]
STAGE_NAMES = {"vertex_shader": "vs", "fragment_shader": "ps", "geometry_shader": "gs",
               "tess_control_shader": "tc", "tess_evaluation_shader": "te"}
MAX_INCLUDE_DEPTH = 32


@dataclass
class Source:
    """One stage's expanded text; `files[i]` is the file of GLSL source-string number i."""

    text: str
    files: list[str] = field(default_factory=list)

    def file_line(self, path: str, line: int) -> str:
        try:
            with open(path, encoding="utf-8", errors="replace") as fh:
                lines = fh.read().splitlines()
            return lines[line - 1] if 0 < line <= len(lines) else ""
        except OSError:
            return ""


def expand(paths: list[str], origin: Location | None = None) -> Source:
    """Concatenate a stage's files, expanding includes; the first `#version` is hoisted to the top."""
    out = Source("")
    body: list[str] = []
    version: list[str] = []

    def file_index(path: str) -> int:
        if path not in out.files:
            out.files.append(path)
        return out.files.index(path)

    def emit(path: str, stack: tuple[str, ...], where: Location | None) -> None:
        if len(stack) > MAX_INCLUDE_DEPTH:
            raise ShaderError(f"#include nesting deeper than {MAX_INCLUDE_DEPTH}: {' -> '.join(stack)}", where)
        try:
            with open(path, encoding="utf-8", errors="replace") as fh:
                lines = fh.read().splitlines()
        except OSError:
            raise ShaderError(f"shader file not found: {path}", where) from None
        idx = file_index(path)
        body.append(f"#line 1 {idx}")
        for number, line in enumerate(lines, start=1):
            if _VERSION.match(line):
                if not version:
                    version.append(line)
                body.append("")  # keep numbering
                continue
            inc = _INCLUDE.match(line)
            if inc:
                target = os.path.normpath(os.path.join(os.path.dirname(path), inc.group(1)))
                here = Location.at(path, number, line.index("#") + 1)
                if target in stack:
                    raise ShaderError(f"#include cycle: {' -> '.join(stack + (target,))}", here)
                if not os.path.exists(target):
                    raise ShaderError(f"#include file not found: '{inc.group(1)}' (looked for {target})", here)
                emit(target, stack + (target,), here)
                body.append(f"#line {number + 1} {idx}")
                continue
            body.append(line)

    for p in paths:
        emit(p, (p,), origin)
    if not version:
        raise ShaderError(f"{paths[0]} has no #version line; nauscat needs '#version 330' or later "
                          "(it adds no header, like Nau3D)", Location.at(paths[0], 1))
    out.text = "\n".join(version + body) + "\n"
    return out


def compile_error(message: str, sources: dict[str, Source], program_loc: Location | None) -> ShaderError:
    """Turn moderngl's compiler/linker message into diagnostics located in the user's files."""
    stage = None
    diagnostics: list[Diagnostic] = []
    header = "GLSL linker" if "Linker failed" in message else "GLSL compiler"
    for raw in message.splitlines():
        line = raw.strip()
        if line in STAGE_NAMES:
            stage = STAGE_NAMES[line]
            continue
        if not line or set(line) <= {"="} or line.startswith("GLSL "):
            continue
        for pattern in _MESSAGE:
            mt = pattern.match(line)
            if mt:
                break
        src = sources.get(stage) if stage else None
        if mt and src is not None:
            idx, number = int(mt.group("src")), int(mt.group("line"))
            col = int(mt.groupdict().get("col") or 1)
            path = src.files[idx] if idx < len(src.files) else "<generated>"
            severity = "warning" if mt.group("kind").lower() == "warning" else "error"
            diagnostics.append(Diagnostic(severity, f"{header} ({_stage_word(stage)}): {mt.group('msg')}",
                                          Location.at(path, number, col), src.file_line(path, number)))
        else:
            diagnostics.append(Diagnostic("error", f"{header}: {line}", program_loc))
    if not any(d.severity == "error" for d in diagnostics):
        diagnostics.append(Diagnostic("error", f"{header} failed: {message.strip()}", program_loc))
    return ShaderError(diagnostics)


def _stage_word(stage: str | None) -> str:
    return {"vs": "vertex shader", "ps": "fragment shader", "gs": "geometry shader",
            "tc": "tessellation control shader", "te": "tessellation evaluation shader"}.get(stage or "", "shader")
