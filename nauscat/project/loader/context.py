"""What every stage of the loader shares: the diagnostics, the project's constants and attribute
registry, and the generic readers — XML attributes checked against what a tag allows, values read by
their registry data type, attribute child tags applied in document order, child tags dispatched
through a table, file references resolved, references to named objects recorded for the resolve
stage. No OpenGL here."""
from __future__ import annotations

import difflib
import os
from dataclasses import dataclass
from typing import Any, Callable

from ...errors import Diagnostics, LoadError, Location
from ...files import Access
from .. import model as m
from ..registry import DATA_TYPES, AttrDef, AttrSet, new_registry
from ..values import ValueProblem, parse_bool, parse_float, parse_int, trailing
from ..xmlread import Node, read_file
from .paths import NAU3D_STOPS, exact_path_exists, resolve_path


def suggest(word: str, choices) -> str:
    close = difflib.get_close_matches(word, list(choices), n=1, cutoff=0.6)
    if not close and word.upper() in choices:
        close = [word.upper()]
    return f" (did you mean '{close[0]}'?)" if close else ""


def valid(choices) -> str:
    choices = list(choices)
    return "valid: " + (", ".join(choices) if choices else "(none)")


@dataclass
class Ref:
    """A name one object gives another, checked in the resolve stage: `kind` (see refs.KINDS),
    `name`, where it is written, and who names it ("pass 'p#x' uses"), for the message."""

    kind: str
    name: str
    loc: Location
    owner: str | None = None
    label: str | None = None  # the message calls the name this ("valueof context") instead of its kind


_SCALAR_KINDS = {"FLOAT": "float", "DOUBLE": "float", "INT": "int", "UINT": "uint", "BOOL": "bool"}


class Context:
    def __init__(self, lenient: bool = False, strict: bool = False, defines: dict[str, float] | None = None):
        self.diag = Diagnostics(lenient=lenient)
        self.strict = strict
        self.defines: dict[str, float] = dict(defines or {})
        self.constants: dict[str, float] = {}
        self.registry = new_registry()
        self.user_values: dict[str, dict[str, Any]] = {}
        self.user_locations: dict[tuple[str, str], Location] = {}
        self.libraries: dict[str, m.MaterialLib] = {}
        self.lights: dict[str, m.Light] = {}
        self.cameras: dict[str, m.Camera] = {}  # the project's, once its assets are read
        self.files: list[str] = []
        self.project_dir = "."
        self.access = Access(strict=strict)  # the project's folder and the --allow-outside ones
        self.standalone = False  # a library loaded on its own: no project, so no lights or constants
        self.tunables: list[m.Tunable] = []
        self.refs: list[Ref] = []
        self.fixups: list[Callable[[m.Project], None]] = []  # resolved once every pass is known

    # ------------------------------------------------------------------ diagnostics
    def err(self, msg: str, loc: Location | None, demotable: bool = False) -> None:
        self.diag.error(msg, loc, demotable=demotable)

    def warn(self, msg: str, loc: Location | None) -> None:
        self.diag.warning(msg, loc)

    # ------------------------------------------------------------------ tags and attributes
    def check_attrs(self, node: Node, allowed=(), required=(), ignored=()) -> None:
        """Unknown XML attributes are errors (lenient: warnings); `ignored` ones are Nau3D legacy."""
        for name in required:
            if name not in node.attrs:
                self.err(f"<{node.tag}> needs the attribute '{name}'", node.loc)
        known = set(allowed) | set(required)
        for name in node.attrs:
            if name in known:
                continue
            if name in ignored:
                self.warn(f"attribute '{name}' on <{node.tag}> is ignored, as in Nau3D", node.attr_loc(name))
                continue
            self.err(f"unknown attribute '{name}' on <{node.tag}>{suggest(name, known)}; {valid(sorted(known))}",
                     node.attr_loc(name), demotable=True)

    def unknown_child(self, child: Node, parent: Node, valid_tags) -> None:
        self.err(f"unknown tag <{child.tag}> in <{parent.tag}>{suggest(child.tag, valid_tags)}; {valid(valid_tags)}",
                 child.loc, demotable=True)

    def dispatch(self, parent: Node, handlers: dict[str, Callable], *args, skip=()) -> None:
        """Call `handlers[child.tag](child, *args)` for every child of `parent`, in document order;
        a tag in neither `handlers` nor `skip` is an unknown tag, reported with the valid ones."""
        for child in parent.children:
            handler = handlers.get(child.tag)
            if handler is not None:
                handler(child, *args)
            elif child.tag not in skip:
                self.unknown_child(child, parent, list(handlers) + [t for t in skip if t not in handlers])

    def items(self, section: Node, tag: str, allowed=(), check: bool = True):
        """The children of `section` named `tag`; any other child is an unknown tag."""
        if check:
            self.check_attrs(section, allowed=allowed)
        for c in section.children:
            if c.tag != tag:
                self.unknown_child(c, section, [tag])
                continue
            yield c

    # ------------------------------------------------------------------ values
    def number(self, node: Node, attr: str, kind: str = "float", default=None):
        raw = node.get(attr)
        if raw is None:
            return default
        try:
            if kind == "bool":
                return parse_bool(raw)
            value = parse_float(raw, self.constants) if kind == "float" else parse_int(raw, self.constants)
            if kind == "uint" and value < 0:
                raise ValueProblem(f"'{raw}' is negative; a non-negative integer is expected")
        except ValueProblem as exc:
            self.err(f"attribute '{attr}' of <{node.tag}>: {exc}", node.attr_loc(attr))
            return default
        junk = trailing(raw, kind)
        if junk:
            message = (f"attribute '{attr}' of <{node.tag}>: '{raw}' reads as {value:g}, ignoring '{junk}' after "
                       "the number (as Nau3D's sscanf does)")
            if self.strict:
                self.err(message, node.attr_loc(attr))
            else:
                self.warn(message, node.attr_loc(attr))
        return value

    def read_value(self, node: Node, adef: AttrDef, extra: tuple[str, ...] = ()):
        """Read the value of an attribute child tag, by the attribute's data type (§3.1)."""
        dtype = adef.dtype
        if dtype == "STRING":
            self.check_attrs(node, required=("name",), allowed=("fromLibrary",) + extra)
            return node.get("name")
        if dtype == "ENUM":
            return self._read_enum(node, adef, extra)
        n = DATA_TYPES.get(dtype, 1)
        if n == 1:
            self.check_attrs(node, required=("value",), allowed=extra)
            value = self.number(node, "value", _SCALAR_KINDS[dtype])
        else:
            kind = "int" if dtype.startswith("I") else "uint" if dtype.startswith("UI") else \
                "bool" if dtype.startswith("B") else "float"
            value = self._read_vector(node, dtype, n, kind, extra)
        if value is not None:
            self.range_check(node, adef, value)
        return value

    def _read_enum(self, node: Node, adef: AttrDef, extra: tuple[str, ...]):
        self.check_attrs(node, required=("value",), allowed=extra, ignored=("mipmap",))
        raw = node.get("value")
        if raw is None:
            return None
        raw = dict(adef.aliases).get(raw, raw)
        if raw not in adef.options:
            self.err(f"<{node.tag}> value '{raw}' is not allowed{suggest(raw, adef.options)}; {valid(adef.options)}",
                     node.attr_loc("value"))
            return None
        return raw

    def _read_vector(self, node: Node, dtype: str, n: int, kind: str, extra: tuple[str, ...] = ()):
        if n == 2:
            names = ("width", "height") if "width" in node.attrs or "height" in node.attrs else ("x", "y")
            self.check_attrs(node, required=names, allowed=extra)
            parts = [self.number(node, a, kind) for a in names]
        elif dtype == "VEC4":
            # x|r, y|g, z|b required; w|a optional and 0 when omitted (Nau3D's rule)
            groups = (("x", "r"), ("y", "g"), ("z", "b"), ("w", "a"))
            self.check_attrs(node, allowed=[a for g in groups for a in g] + list(extra))
            parts = []
            for idx, group in enumerate(groups):
                present = [a for a in group if a in node.attrs]
                if not present:
                    if idx == 3:
                        parts.append(0.0)
                        continue
                    self.err(f"<{node.tag}> needs the attribute '{group[0]}' (or '{group[1]}')", node.loc)
                    return None
                parts.append(self.number(node, present[0], kind))
        else:
            names = ("x", "y", "z", "w")[:n]
            self.check_attrs(node, required=names, allowed=extra)
            parts = [self.number(node, a, kind) for a in names]
        if any(p is None for p in parts):
            return None
        return tuple(parts)

    def range_check(self, node: Node, adef: AttrDef, value) -> bool:
        for v in value if isinstance(value, tuple) else (value,):
            if isinstance(v, bool):
                continue
            if (adef.min is not None and v < adef.min) or (adef.max is not None and v > adef.max):
                lo = adef.min if adef.min is not None else "-inf"
                hi = adef.max if adef.max is not None else "inf"
                self.err(f"<{node.tag}> value {v:g} is out of range [{lo}, {hi}]", node.loc)
                return False
        return True

    def read_props(self, parent: Node, attrset: AttrSet, obj: m.Attributed, structural=(),
                   setter: Callable[[str, Any], None] | None = None, legacy: dict[str, str] | None = None) -> None:
        """Apply every attribute child tag of `parent` to `obj`, in document order (§3.1). An
        attribute nauscat parses but does not honour gives a located warning saying why."""
        for child in parent.children:
            if child.tag in structural:
                continue
            if legacy and child.tag in legacy:
                self.err(legacy[child.tag], child.loc)
                continue
            adef = attrset.defs.get(child.tag)
            if adef is None:
                self.unknown_child(child, parent, list(structural) + attrset.writable_names())
                continue
            if adef.readonly:
                self.err(f"<{child.tag}> is read-only in {attrset.type_name.lower()} objects; it can be read "
                         f"with <valueof> but not set", child.loc)
                continue
            value = self.read_value(child, adef)
            if value is None:
                continue
            if adef.ignored:
                self.warn(f"<{child.tag}> is read but has no effect: {adef.ignored}", child.loc)
            obj.values[child.tag] = value
            obj.explicit.append(child.tag)
            if setter:
                setter(child.tag, value)

    def new_object(self, cls, type_name: str, node: Node, **extra):
        values = self.registry[type_name].defaults()
        obj = cls(node.get("name", ""), type_name, values, node.loc, [], **extra)
        for name, value in self.user_values.get(type_name, {}).items():
            obj.values.setdefault(name, value)
        return obj

    @staticmethod
    def qualify(name: str, from_library: str | None, current_lib: str | None) -> str:
        if "::" in name:
            return name
        if from_library:
            return f"{from_library}::{name}"
        return f"{current_lib or m.DEFAULT_LIB}::{name}"

    def define(self, table: dict, name: str, obj, node: Node, what: str) -> None:
        if not name:
            return
        if name in table:
            self.warn(f"{what} '{name}' is defined again; this definition replaces the earlier one", node.loc)
        table[name] = obj

    # ------------------------------------------------------------------ references
    def refer(self, kind: str, name: str | None, loc: Location, owner: str | None = None,
              label: str | None = None) -> str | None:
        """Record that the file names the `kind` object `name` at `loc`; checked once everything is
        loaded (refs.resolve). Returns `name`."""
        if name:
            self.refs.append(Ref(kind, name, loc, owner, label))
        return name

    # ------------------------------------------------------------------ files
    def find_file(self, base_dir: str, rel: str, node: Node, attr: str, what: str) -> str | None:
        path, exists = resolve_path(base_dir, rel)
        if not exists:
            self.err(f"{what} not found: '{rel}' (looked for {path}); {NAU3D_STOPS}", node.attr_loc(attr),
                     demotable=True)
            return None
        if not exact_path_exists(base_dir, rel):
            # found only with the case ignored (or through Windows separators): Nau3D reads the name
            # as written and, on a case-sensitive file system, does not find it
            self.err(f"{what} '{rel}' is found only as {os.path.relpath(path, base_dir)} (names compared "
                     f"ignoring case); {NAU3D_STOPS}", node.attr_loc(attr), demotable=True)
        if not os.path.isfile(path):
            kind = "a directory" if os.path.isdir(path) else "not a regular file"
            self.err(f"{what} '{rel}' is {kind} ({path})", node.attr_loc(attr))
            return None
        self.check_inside(path, rel, node, attr, what)
        return path

    def check_inside(self, path: str, rel: str, node: Node, attr: str, what: str) -> None:
        """A file outside the project's folder (and the --allow-outside ones) is an error in every mode,
        --lenient too (never demoted); it is not opened, so neither its size nor its contents appear."""
        if not self.access.inside(path):
            self.err(self.access.outside_message(what, rel, path), node.attr_loc(attr))

    def read_root(self, path: str, what: str = "project file") -> Node | None:
        from ..xmlread import MAX_FILE_BYTES

        try:
            raw = self.access.read(path, what, limit=MAX_FILE_BYTES) if what != "built-in library" else None
            root = read_file(path, strict=self.strict, raw=raw)
        except LoadError as exc:
            if self.access.quotable(path):
                self.diag.items.extend(exc.diagnostics)
            else:  # outside the project: where, but not what (its text stays out of messages)
                first = exc.diagnostics[0]
                self.err(f"{what} {path} (outside the project's folder) cannot be read; its contents are not "
                         "shown: pass --allow-outside FOLDER to see why", first.location)
            return None
        self.files.append(path)
        return root
