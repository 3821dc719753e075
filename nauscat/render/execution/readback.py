"""Reading results back: the output or any render-target attachment as an (H, W, C) numpy array,
top row first, at the target's native dtype (float targets stay float, and are checked for NaN/Inf
as they are read)."""
from __future__ import annotations

import numpy as np

from ...errors import NauscatError
from ...project.plan import OUTPUT
from ..resources.formats import NUMPY_DTYPES
from ..resources.textures import read_layers


def pass_targets(rt, p) -> list[str]:
    """What pass `p` writes, as names `read` accepts: its attachments, or "output" (drawing passes
    without a target), and the textures it writes as images."""
    writes = next((pp.writes for pp in rt.plan.passes if pp.pass_ is p), [])
    images = [w for w in writes if _library_texture(rt, w) == w]  # image stores (buffers are not images)
    for run in rt.runs:
        if run.pass_ is p:
            if run.target is None:
                return ([OUTPUT] if OUTPUT in writes else []) + images
            tgt = run.target
            return [c[0] for c in tgt.colours] + ([tgt.depth[0]] if tgt.depth else []) + images
    return []


def targets(rt) -> list[str]:
    """Names `read` accepts: "output" and every attachment of the render targets in use."""
    names = [OUTPUT]
    for tgt in rt.resources.targets.values():
        names += [c[0] for c in tgt.colours] + ([tgt.depth[0]] if tgt.depth else [])
    return names


def read(rt, name: str = OUTPUT) -> np.ndarray:
    if name == OUTPUT:
        if rt.plan.final_target != OUTPUT:
            return read(rt, rt.plan.final_target)
        data = rt.output.read(components=4, dtype="f1")
        arr = np.frombuffer(data, dtype=np.uint8).reshape(rt.size[1], rt.size[0], 4)
        return arr[::-1].copy()
    try:
        qname = rt.project.find_attachment(name)
    except KeyError as exc:
        raise NauscatError(str(exc.args[0])) from None
    for tgt in rt.resources.targets.values():
        # a layered target's attachments read as (LAYERS, H, W, C)
        for cname, tex, comps, dtype in tgt.colours:
            if cname == qname:
                return _checked(rt, cname, read_layers(tex, comps, dtype, tgt.size))
        if tgt.depth and tgt.depth[0] == qname:
            return read_layers(tgt.depth[1], 1, "f4", tgt.size)
    owner = rt.project.attachment_owner(qname) if qname else None
    if owner is not None:
        skipped = [pp for pp in rt.plan.passes if qname in pp.writes]
        why = "; ".join(f"pass '{pp.name}' is skipped: {pp.reason}" for pp in skipped)
        raise NauscatError(f"'{name}' is not computed in this run ({why}); create the Runtime with "
                           f"keep=('{qname}',) to compute it")
    texture = _library_texture(rt, name)
    if texture is not None:  # a texture that is not an attachment: images write these
        return _checked(rt, texture, rt.gpu.read_texture(texture))
    raise NauscatError(f"no render target attachment named '{name}'; available: {', '.join(targets(rt))}")


def _library_texture(rt, name: str) -> str | None:
    """The qualified name of a library texture (not an attachment) named `name` or `Lib::name`."""
    if "::" in name:
        return name if rt.project.texture(name) is not None else None
    found = [f"{lib.name}::{name}" for lib in rt.project.libraries.values() if name in lib.textures]
    return found[0] if len(found) == 1 else None


def _checked(rt, name: str, arr: np.ndarray) -> np.ndarray:
    """Float targets are checked for NaN/Inf as they are read: a render that has them says so."""
    if arr.dtype.kind == "f":
        nan, inf = int(np.isnan(arr).sum()), int(np.isinf(arr).sum())
        if nan or inf:
            rt.warn_once(f"render target '{name}' has {nan} NaN and {inf} Inf values (frame {rt.frame})", None)
    return arr
