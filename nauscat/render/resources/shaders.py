"""GLSL sources: `#include` expansion with `#line` markers, and compiler messages mapped back to
the file and line the user wrote."""
from __future__ import annotations

import os
import re
from dataclasses import dataclass, field

from ...errors import Diagnostic, LoadError, Location, ShaderError
from ...files import Access

_INCLUDE = re.compile(r'^\s*#\s*include\s+[<"]([^">]+)[">]')
_VERSION = re.compile(r"^\s*#\s*version\b")
_LINE = re.compile(r"^#line (\d+) (\d+)$")
_USER_LINE = re.compile(r"^\s*#\s*line\b")
# Mesa: "0:12(5): error: ..."; other drivers: "ERROR: 0:12: ..." and "0(12) : error ..."
_MESSAGE = [
    re.compile(r"^(?P<src>\d+):(?P<line>\d+)\((?P<col>\d+)\):\s*(?P<kind>error|warning)\s*:?\s*(?P<msg>.*)$"),
    re.compile(r"^(?P<kind>ERROR|WARNING):\s*(?P<src>\d+):(?P<line>\d+):\s*(?P<msg>.*)$"),
    re.compile(r"^(?P<src>\d+)\((?P<line>\d+)\)\s*:\s*(?P<kind>error|warning)\s*\S*:?\s*(?P<msg>.*)$"),
]
STAGE_NAMES = {"vertex_shader": "vs", "fragment_shader": "ps", "geometry_shader": "gs",
               "tess_control_shader": "tc", "tess_evaluation_shader": "te", "compute_shader": "cs"}
MAX_INCLUDE_DEPTH = 32
# a stage's text after #include expansion: real shaders are tens of kilobytes (the scattering ports
# under 100 KiB); a diamond of unguarded includes doubles at each level, so the total is bounded too
MAX_EXPANDED_BYTES = 4 * 2 ** 20


@dataclass
class Source:
    """One stage's expanded text; `files[i]` is the file of GLSL source-string number i, `lines[i]`
    its lines, or None for a file outside the project, whose lines are never quoted."""

    text: str
    files: list[str] = field(default_factory=list)
    lines: list[list[str] | None] = field(default_factory=list)
    table: list[tuple[int, int]] = field(default_factory=list)  # (file index, line) of each expanded line
    notes: list[Diagnostic] = field(default_factory=list)  # warnings met while expanding

    def file_line(self, path: str, line: int) -> str | None:
        if path not in self.files:
            return None
        lines = self.lines[self.files.index(path)]
        if lines is None:
            return None
        return lines[line - 1] if 0 < line <= len(lines) else ""

    def quotable(self, path: str) -> bool:
        return path in self.files and self.lines[self.files.index(path)] is not None

    def origin_of(self, number: int) -> tuple[str, int]:
        """(file, line) of line `number` (1-based) of the expanded text, through nauscat's own line
        table (the project's own `#line` directives are removed, so they cannot redirect it)."""
        if not self.table:
            return (self.files[0] if self.files else "<generated>"), number
        idx, line = self.table[max(0, min(number, len(self.table)) - 1)]
        return self.files[idx], line


def expand(paths: list[str], origin: Location | None = None, access: Access | None = None) -> Source:
    """Concatenate a stage's files, expanding includes; the first `#version` is hoisted to the top.
    Every file is read through `access`: an #include outside the project's folder is an error."""
    ex = _Expansion(paths[0], access or Access())
    for p in paths:
        ex.emit(p, (p,), origin, included=False)
    if not ex.version:
        raise ShaderError(f"{paths[0]} has no #version line; nauscat needs '#version 330' or later "
                          "(it adds no header, like Nau3D)", Location.at(paths[0], 1))
    out = ex.out
    out.table.insert(0, out.table[0] if out.table else (0, 1))  # the hoisted #version is line 1
    out.text = "\n".join(ex.version + ex.body) + "\n"
    return out


class _Expansion:
    """One stage's #include expansion: its text, its line table, and the bound on its size."""

    def __init__(self, first: str, access: Access):
        self.first, self.access = first, access
        self.out = Source("")
        self.body: list[str] = []
        self.version: list[str] = []
        self.size = 0
        self.read: dict[str, list[str]] = {}

    def add(self, text: str, idx: int, line: int) -> None:
        self.body.append(text)
        self.out.table.append((idx, line))
        self.size += len(text) + 1
        if self.size > MAX_EXPANDED_BYTES:
            raise ShaderError(f"the #include expansion of {self.first} passes {MAX_EXPANDED_BYTES // 2 ** 20} MiB (a "
                              "file included again and again?): nauscat refuses it before the GL driver sees it",
                              Location.at(self.out.files[idx], line))

    def lines_of(self, path: str, where: Location | None, included: bool) -> int:
        lines = self.read.get(path)
        if lines is None:  # each file is read once per stage, however often it is included
            what = "#include file" if included else "shader file"
            try:
                raw = self.access.read(path, what, where, must_be_inside=included)
            except LoadError as exc:
                raise ShaderError(exc.diagnostics) from None
            lines = self.read[path] = raw.decode("utf-8", errors="replace").splitlines()
        if path not in self.out.files:
            self.out.files.append(path)
            self.out.lines.append(lines if self.access.quotable(path) else None)
        return self.out.files.index(path)

    def emit(self, path: str, stack: tuple[str, ...], where: Location | None, included: bool) -> None:
        if len(stack) > MAX_INCLUDE_DEPTH:
            raise ShaderError(f"#include nesting deeper than {MAX_INCLUDE_DEPTH}: {' -> '.join(stack)}", where)
        idx = self.lines_of(path, where, included)
        self.add(f"#line 1 {idx}", idx, 1)
        for number, line in enumerate(self.read[path], start=1):
            if _VERSION.match(line):
                if not self.version:
                    self.version.append(line)
                self.add("", idx, number)  # keep numbering
            elif _USER_LINE.match(line):  # it would make the compiler's positions point elsewhere
                self.out.notes.append(Diagnostic("warning", "#line is not passed to the compiler: nauscat locates "
                                                 "messages in the files as written", Location.at(path, number)))
                self.add("", idx, number)
            elif _INCLUDE.match(line):
                self.include(path, line, number, stack, idx)
            else:
                self.add(line, idx, number)

    def include(self, path: str, line: str, number: int, stack: tuple[str, ...], idx: int) -> None:
        name = _INCLUDE.match(line).group(1)
        target = os.path.normpath(os.path.join(os.path.dirname(path), name))
        here = Location.at(path, number, line.index("#") + 1)
        if target in stack:
            raise ShaderError(f"#include cycle: {' -> '.join(stack + (target,))}", here)
        if target not in self.read and not os.path.exists(target):  # (read already: it exists)
            raise ShaderError(f"#include file not found: '{name}' (looked for {target})", here)
        self.emit(target, stack + (target,), here, included=True)
        self.add(f"#line {number + 1} {idx}", idx, number)


def compile_error(message: str, sources: dict[str, Source], program_loc: Location | None) -> ShaderError:
    """Turn moderngl's compiler/linker message into diagnostics located in the user's files."""
    stage = None
    diagnostics: list[Diagnostic] = []
    header = "GLSL linker" if "Linker failed" in message else "GLSL compiler"
    # a driver line with no location may quote any file: only when every file may be quoted
    all_quotable = all(src.quotable(f) for src in sources.values() for f in src.files)
    hidden = "(not shown: a source file is outside the project's folder; pass --allow-outside FOLDER to see it)"
    for raw in message.splitlines():
        line = raw.strip()
        if line in STAGE_NAMES:
            stage = STAGE_NAMES[line]
            continue
        if not line or set(line) <= {"="} or line.startswith("GLSL ") or line == "Program":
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
            text = mt.group("msg") if src.quotable(path) else \
                "(not shown: the file is outside the project's folder; pass --allow-outside FOLDER to see it)"
            diagnostics.append(Diagnostic(severity, f"{header} ({_stage_word(stage)}): {text}",
                                          Location.at(path, number, col), src.file_line(path, number)))
        else:
            located = link_mismatch(line, sources) if header == "GLSL linker" else []
            diagnostics += located or [Diagnostic("error", f"{header}: {line if all_quotable else hidden}",
                                                  program_loc)]
    if not any(d.severity == "error" for d in diagnostics):
        text = message.strip() if all_quotable else hidden
        diagnostics.append(Diagnostic("error", f"{header} failed: {text}", program_loc))
    return ShaderError(diagnostics)


def _stage_word(stage: str | None) -> str:
    return {"vs": "vertex shader", "ps": "fragment shader", "gs": "geometry shader",
            "tc": "tessellation control shader", "te": "tessellation evaluation shader",
            "cs": "compute shader"}.get(stage or "", "shader")


# ------------------------------------------------------------------ link errors between stages
# Mesa's linker names a mismatched declaration but not where it is: "uniform `x' declared as type
# `vec4' and type `vec3'", "vertex shader output `a' declared as type `vec3', but fragment shader input
# declared as type `vec4'", "definitions of uniform block `B' do not match". Each declaration of the
# name is found in the stages' expanded text and located in the file the user wrote.
_NAMED = re.compile(r"`([A-Za-z_][A-Za-z0-9_]*)'")
_VARYING = re.compile(r"^(?:error:\s*)?(\w+) shader output `(\w+)'.*?\b(\w+) shader input\b")
_STORAGE = ("uniform", "in", "out", "buffer", "varying", "attribute")
_QUALIFIER = re.compile(r"^(?:layout\s*\([^)]*\)|flat|smooth|noperspective|centroid|sample|patch|invariant|precise|"
                        r"highp|mediump|lowp|const|coherent|volatile|restrict|readonly|writeonly|shared)\s*")
_COMMENT = re.compile(r"//[^\n]*|/\*.*?(?:\*/|$)", re.S)
_STAGE_OF_WORD = {"vertex": "vs", "fragment": "ps", "geometry": "gs", "tessellation control": "tc",
                  "tessellation evaluation": "te", "compute": "cs"}


@dataclass
class Declaration:
    stage: str
    storage: str  # uniform, in, out, buffer, ...
    type: str  # as written, with an array suffix; "block" for an interface block
    path: str
    line: int
    col: int
    text: str | None  # the source line, None when the file may not be quoted
    used: bool = True  # the stage names it outside its declarations


def _blank_comments(text: str) -> str:
    """`text` with comments replaced by spaces (newlines kept), so offsets and lines stay put."""
    return _COMMENT.sub(lambda mt: re.sub(r"[^\n]", " ", mt.group(0)), text)


def declarations(src: Source, stage: str, name: str) -> list[Declaration]:
    """Every global declaration of `name` in one stage (a variable, or an interface block of that
    name), located in the user's file through the #line markers."""
    text = _blank_comments(src.text)
    found: list[Declaration] = []
    depth, start = 0, 0  # brace depth; where the current top-level statement starts
    for mt in re.finditer(r"[{};]|\b" + re.escape(name) + r"\b", text):
        tok = mt.group(0)
        if tok == "{":
            if depth == 0:
                head = text[start:mt.start()]
                decl = _parse_head(head, name, block=True)
                if decl:
                    found.append(_locate(src, stage, decl[0], "block", text, mt.start() - len(head) +
                                         head.rfind(name)))
            depth += 1
        elif tok == "}":
            depth = max(0, depth - 1)
            start = mt.end()
        elif tok == ";":
            if depth == 0:
                start = mt.end()
        elif depth == 0:
            head = text[start:mt.start()]
            decl = _parse_head(head, name)
            if decl:
                storage, type_ = decl
                suffix = re.match(r"\s*(\[[^\]]*\])", text[mt.end():])
                found.append(_locate(src, stage, storage, type_ + (suffix.group(1) if suffix else ""), text,
                                     mt.start()))
    uses = len(re.findall(r"\b" + re.escape(name) + r"\b", text))
    for d in found:
        d.used = d.type == "block" or uses > len(found)  # a block is used through its instance
    return found


def _parse_head(head: str, name: str, block: bool = False) -> tuple[str, str] | None:
    """(storage, type) when `head` (a statement up to an occurrence of the name) declares it:
    `[layout(..)] [qualifiers] storage type [other, names,]` (or `storage Name` before a block's brace)."""
    rest = " ".join(line for line in head.split("\n") if not line.lstrip().startswith("#")).strip()
    storage = None
    while rest:
        mq = _QUALIFIER.match(rest)
        if mq:
            rest = rest[mq.end():]
            continue
        word = re.match(r"(\w+)\s*", rest)
        if word and word.group(1) in _STORAGE and storage is None:
            storage = word.group(1)
            rest = rest[word.end():]
            continue
        break
    if storage is None:
        return None
    if block:
        return (storage, "block") if rest == name else None
    mt = re.fullmatch(r"(\w+)\s*(\[[^\]]*\])?\s*((?:\w+\s*(?:\[[^\]]*\])?\s*(?:=[^,]*)?,\s*)*)", rest)
    return (storage, mt.group(1)) if mt else None


def _locate(src: Source, stage: str, storage: str, type_: str, text: str, offset: int) -> Declaration:
    number = text.count("\n", 0, offset) + 1
    col = offset - (text.rfind("\n", 0, offset) + 1) + 1
    path, line = src.origin_of(number)
    return Declaration(stage, storage, type_, path, line, col, src.file_line(path, line))


def link_mismatch(message: str, sources: dict[str, Source]) -> list[Diagnostic]:
    """A linker message about one name that stages declare differently, as located diagnostics: an
    error at the first declaration naming every other, and a note at each other one. [] when the
    message names no declaration found in the sources."""
    names = _NAMED.findall(message)
    if not names:
        return []
    name = names[0]
    varying = _VARYING.match(message)
    wanted: dict[str, set[str]] | None = None
    if varying:  # an output of one stage against the input of the next
        out_stage = _STAGE_OF_WORD.get(varying.group(1))
        in_stage = _STAGE_OF_WORD.get(varying.group(3))
        wanted = {s: {k} for s, k in ((out_stage, "out"), (in_stage, "in")) if s}
    elif message.split("`")[0].strip().removeprefix("error:").strip() in ("uniform", "definitions of uniform block"):
        wanted = {stage: {"uniform"} for stage in sources}
    decls = []
    for stage in ORDER:
        if stage not in sources:
            continue
        for d in declarations(sources[stage], stage, name):
            if wanted is None or d.storage in wanted.get(stage, ()):
                decls.append(d)
    if len(decls) < 2:
        return []
    text = message.removeprefix("error:").strip()
    quotable = all(d.text is not None for d in decls)

    def shown(d: Declaration) -> str:
        if d.text is None:
            return "a declaration (not shown: the file is outside the project's folder)"
        return f"`{d.storage} {name}` block" if d.type == "block" else f"`{d.storage} {d.type} {name}`"

    first, others = decls[0], decls[1:]
    head = text if quotable else f"the stages declare `{name}` differently"
    rest = " and ".join(f"{shown(d)} in the {_stage_word(d.stage)} ({Location.at(d.path, d.line, d.col)})"
                        for d in others)
    unused = [_stage_word(d.stage) for d in decls if not d.used]
    why = "GLSL requires the stages of a program to agree"
    if unused and quotable:
        why += (f"; the {' and the '.join(unused)} never {'uses' if len(unused) == 1 else 'use'} it: a driver that "
                "drops unused declarations before checking links this program, Mesa checks every declaration")
    out = [Diagnostic("error", f"GLSL linker: {head}: {shown(first)} in the {_stage_word(first.stage)} (here) "
                      f"disagrees with {rest}; {why}", Location.at(first.path, first.line, first.col), first.text)]
    for d in others:
        out.append(Diagnostic("note", f"GLSL linker: the {_stage_word(d.stage)}'s declaration of `{name}`"
                              + (f" ({d.type})" if d.text is not None and d.type != "block" else ""),
                              Location.at(d.path, d.line, d.col), d.text))
    return out


ORDER = ("vs", "tc", "te", "gs", "ps", "cs")
