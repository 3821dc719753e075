"""The value of an attribute child tag, read by the attribute's data type (nau3d-format.md §3.1):
a name, an enum value, a number or a vector, range-checked; errors through the loader's context."""
from __future__ import annotations

from ..registry import DATA_TYPES, AttrDef
from ..xmlread import Node
from .messages import suggest, valid

_SCALAR_KINDS = {"FLOAT": "float", "DOUBLE": "float", "INT": "int", "UINT": "uint", "BOOL": "bool"}


def read_value(ctx, node: Node, adef: AttrDef, extra: tuple[str, ...] = ()):
    """Read the value of an attribute child tag, by the attribute's data type (§3.1)."""
    dtype = adef.dtype
    if dtype == "STRING":
        ctx.check_attrs(node, required=("name",), allowed=("fromLibrary",) + extra)
        return node.get("name")
    if dtype == "ENUM":
        return _read_enum(ctx, node, adef, extra)
    n = DATA_TYPES.get(dtype, 1)
    if n == 1:
        ctx.check_attrs(node, required=("value",), allowed=extra)
        value = ctx.number(node, "value", _SCALAR_KINDS[dtype])
    else:
        kind = "int" if dtype.startswith("I") else "uint" if dtype.startswith("UI") else \
            "bool" if dtype.startswith("B") else "float"
        value = _read_vector(ctx, node, dtype, n, kind, extra)
    if value is not None:
        range_check(ctx, node, adef, value)
    return value


def _read_enum(ctx, node: Node, adef: AttrDef, extra: tuple[str, ...]):
    ctx.check_attrs(node, required=("value",), allowed=extra, ignored=("mipmap",))
    raw = node.get("value")
    if raw is None:
        return None
    raw = dict(adef.aliases).get(raw, raw)
    if raw not in adef.options:
        ctx.err(f"<{node.tag}> value '{raw}' is not allowed{suggest(raw, adef.options)}; {valid(adef.options)}",
                 node.attr_loc("value"))
        return None
    return raw


def _read_vector(ctx, node: Node, dtype: str, n: int, kind: str, extra: tuple[str, ...] = ()):
    if n == 2:
        names = ("width", "height") if "width" in node.attrs or "height" in node.attrs else ("x", "y")
        ctx.check_attrs(node, required=names, allowed=extra)
        parts = [ctx.number(node, a, kind) for a in names]
    elif dtype == "VEC4":
        # x|r, y|g, z|b required; w|a optional and 0 when omitted (Nau3D's rule)
        groups = (("x", "r"), ("y", "g"), ("z", "b"), ("w", "a"))
        ctx.check_attrs(node, allowed=[a for g in groups for a in g] + list(extra))
        parts = []
        for idx, group in enumerate(groups):
            present = [a for a in group if a in node.attrs]
            if not present:
                if idx == 3:
                    parts.append(0.0)
                    continue
                ctx.err(f"<{node.tag}> needs the attribute '{group[0]}' (or '{group[1]}')", node.loc)
                return None
            parts.append(ctx.number(node, present[0], kind))
    else:
        names = ("x", "y", "z", "w")[:n]
        ctx.check_attrs(node, required=names, allowed=extra)
        parts = [ctx.number(node, a, kind) for a in names]
    if any(p is None for p in parts):
        return None
    return tuple(parts)


def range_check(ctx, node: Node, adef: AttrDef, value) -> bool:
    for v in value if isinstance(value, tuple) else (value,):
        if isinstance(v, bool):
            continue
        if (adef.min is not None and v < adef.min) or (adef.max is not None and v > adef.max):
            lo = adef.min if adef.min is not None else "-inf"
            hi = adef.max if adef.max is not None else "inf"
            ctx.err(f"<{node.tag}> value {v:g} is out of range [{lo}, {hi}]", node.loc)
            return False
    return True
