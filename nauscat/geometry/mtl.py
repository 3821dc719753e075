"""Wavefront MTL material libraries (the materials OBJ files name), and the text helpers the OBJ
reader shares: reading a model's text through the project's access rule, comments, columns for
located messages, warnings into a list."""
from __future__ import annotations

import math
import os
import re
from typing import Callable

from ..errors import Diagnostic, LoadError, Location
from .mesh import MtlMaterial

TOKEN = re.compile(r"\S+")


def column(line: str, token_index: int) -> int:
    """1-based column of the token_index-th whitespace-separated token of `line`."""
    for k, m in enumerate(TOKEN.finditer(line)):
        if k == token_index:
            return m.start() + 1
    return 1


def fix_path(path: str) -> str:
    """Absolute path, accepting Windows separators unless the literal name exists."""
    if "\\" in path and not os.path.exists(path):
        path = path.replace("\\", "/")
    return os.path.abspath(path)


def read_text(path: str, what: str, reader: Callable[[str, str], bytes] | None = None) -> str:
    """A model's text, read through `reader(path, what)` (nauscat.files: a regular file, bounded,
    the project-folder rule) or, without one, as a regular file with the default bound."""
    if reader is None:
        from ..files import read_regular

        def reader(p, w):
            return read_regular(p, f"{w} file")
    try:
        return reader(path, what).decode("utf-8", errors="replace")
    except LoadError:
        raise
    except (OSError, ValueError) as e:
        reason = getattr(e, "strerror", None) or str(e)
        raise LoadError(f"cannot read {what} file {path}: {reason}", Location(path_override=path)) from None


def strip_comment(line: str) -> str:
    h = line.find("#")
    return line if h < 0 else line[:h]


def rest_of(line: str, key: str) -> str:
    """The text after the directive keyword, for names and paths that may hold spaces."""
    stripped = line.strip()
    return stripped[len(key):].strip()


class Warn:
    def __init__(self, sink: list[str] | None):
        self.sink = sink

    def __call__(self, message: str, location: Location | None = None) -> None:
        if self.sink is not None:
            self.sink.append(str(Diagnostic("warning", message, location)))


def load_mtl(path: str, warnings: list[str] | None = None) -> dict[str, MtlMaterial]:
    """Parse one MTL file; raises LoadError if it is missing or has malformed numbers."""
    path = fix_path(path)
    materials: dict[str, MtlMaterial] = {}
    parse_mtl(path, read_text(path, "MTL"), materials, Warn(warnings))
    return materials


def parse_mtl(path: str, text: str, materials: dict[str, MtlMaterial], warn: Warn) -> None:
    folder = os.path.dirname(path)
    current: MtlMaterial | None = None

    def number(raw: str, tokens: list[str], k: int, lineno: int) -> float:
        try:
            value = float(tokens[k])
        except ValueError:
            value = math.nan
        if not math.isfinite(value):
            raise LoadError(f"bad number '{tokens[k]}' in '{tokens[0]}'",
                            Location.at(path, lineno, column(raw, k)))
        return value

    for lineno, raw in enumerate(text.split("\n"), 1):
        tokens = strip_comment(raw).split()
        if not tokens:
            continue
        key = tokens[0].lower()  # exporters disagree on case (Kd vs kd)
        if key == "newmtl":
            name = rest_of(strip_comment(raw), tokens[0]) or "unnamed"
            current = MtlMaterial(name, source=path)
            materials[name] = current
            continue
        if current is None:
            continue  # properties before any newmtl belong to nothing
        if key in ("ka", "kd", "ks", "ke"):
            first = 1
            if len(tokens) > 1 and tokens[1].lower() == "spectral":
                continue  # spectral curves need a .rfl file; keep the default colour
            if len(tokens) > 1 and tokens[1].lower() == "xyz":
                first = 2  # CIE XYZ: close enough to treat as RGB for a viewer
            values = [number(raw, tokens, k, lineno) for k in range(first, min(len(tokens), first + 3))]
            if len(values) == 1:
                values *= 3  # a single value means grey
            if len(values) != 3:
                raise LoadError(f"'{tokens[0]}' needs 1 or 3 colour values",
                                Location.at(path, lineno, column(raw, 0)))
            attr = {"ka": "ambient", "kd": "diffuse", "ks": "specular", "ke": "emission"}[key]
            alpha = getattr(current, attr)[3]  # keep 'd' opacity already stored in diffuse
            setattr(current, attr, (values[0], values[1], values[2], alpha))
        elif key in ("ns", "d", "tr"):
            if len(tokens) < 2:
                raise LoadError(f"'{tokens[0]}' needs a value", Location.at(path, lineno, column(raw, 0)))
            value = number(raw, tokens, len(tokens) - 1, lineno)  # 'd -halo 0.5': value is last
            if key == "ns":
                current.shininess = value
            else:
                alpha = value if key == "d" else 1.0 - value
                current.diffuse = (*current.diffuse[:3], alpha)
        elif key == "map_kd":
            body = rest_of(strip_comment(raw), tokens[0])
            if not body:
                continue
            # Options (-o, -s, -bm ...) come first and the file name last; without
            # options keep the whole remainder so names with spaces survive.
            name = tokens[-1] if body.startswith("-") else body
            name = name.replace("\\", "/")
            current.diffuse_texture = os.path.abspath(os.path.join(folder, name))
        # every other directive (illum, Ni, map_Ks, bump, ...) is not used by Nau3D materials
