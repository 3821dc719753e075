"""What every stage of the loader shares: the diagnostics, the project's constants and attribute
registry, and the generic readers — XML attributes checked against what a tag allows, values read by
their registry data type, attribute child tags applied in document order, child tags dispatched
through a table, file references resolved, references to named objects recorded for the resolve
stage. No OpenGL here."""
from __future__ import annotations

import os
from dataclasses import dataclass
from typing import Any, Callable

from ...errors import Diagnostics, LoadError, Location
from ...files import Access
from .. import model as m
from ..registry import AttrSet, new_registry
from ..values import ValueProblem, parse_bool, parse_float, parse_int, trailing
from ..xmlread import Node, read_file
from .attrvalues import read_value
from .messages import suggest, valid  # noqa: F401  (the loader's modules take them from here)
from .paths import NAU3D_STOPS, exact_path_exists, resolve_path


@dataclass
class Ref:
    """A name one object gives another, checked in the resolve stage: `kind` (see refs.KINDS),
    `name`, where it is written, and who names it ("pass 'p#x' uses"), for the message."""

    kind: str
    name: str
    loc: Location
    owner: str | None = None
    label: str | None = None  # the message calls the name this ("valueof context") instead of its kind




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
            value = read_value(self, child, adef)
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
