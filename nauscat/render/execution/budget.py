"""The memory budget: before anything is allocated, the output and every render target the live
passes use are checked against the GL implementation's limits and against NAUSCAT_MAX_MEMORY."""
from __future__ import annotations

from ...errors import LoadError
from ...limits import MAX_SIDE, memory_limit
from ...project import model as m
from ...project.plan import Plan
from ..resources.formats import colour_format

BYTES = {"f1": 1, "u1": 1, "i1": 1, "f2": 2, "nu2": 2, "u2": 2, "i2": 2, "f4": 4, "u4": 4, "i4": 4}


def gl_limits(info: dict) -> tuple[int, tuple[int, int]]:
    """(largest texture/renderbuffer side, largest viewport) of this context."""
    side = min(int(info.get("GL_MAX_TEXTURE_SIZE", MAX_SIDE)), int(info.get("GL_MAX_RENDERBUFFER_SIZE", MAX_SIDE)))
    viewport = info.get("GL_MAX_VIEWPORT_DIMS", (side, side))
    return side, (int(viewport[0]), int(viewport[1]))


def check_budget(project: m.Project, plan: Plan, size: tuple[int, int], info: dict,
                 max_memory: int | None = None) -> int:
    """Refuse an output or render target larger than this GL allows or than the memory limit (for
    all targets together); returns the bytes they need."""
    side, viewport = gl_limits(info)
    limit = memory_limit(max_memory)
    w, h = size
    if w > min(side, viewport[0]) or h > min(side, viewport[1]):
        raise LoadError(f"output size {w}x{h} is beyond what this OpenGL allows: {min(side, viewport[0])}x"
                        f"{min(side, viewport[1])} at most ({info.get('GL_RENDERER')})")
    total = w * h * 8  # the output: RGBA8 colour + 32-bit depth
    seen = set()
    for pp in plan.live:
        rt_name = pp.pass_.render_target
        rt = project.render_target(rt_name) if rt_name else None
        if rt is None or rt_name in seen:
            continue
        seen.add(rt_name)
        tw, th = (w, h) if rt.follows_output else rt.size
        if tw > side or th > side:
            raise LoadError(f"render target '{rt_name}' is {tw}x{th}, beyond this OpenGL's {side} per side", rt.loc)
        per_pixel = sum(comps * BYTES[dtype] for comps, dtype in (colour_format(a.internal_format) for a in rt.colors))
        total += tw * th * (per_pixel + (4 if rt.depth else 0)) * max(1, int(rt.values["LAYERS"]))
    if total > limit:
        raise LoadError(f"the output and render targets would need {total / 1024 ** 2:.0f} MiB, over the "
                        f"{limit / 1024 ** 2:.0f} MiB limit (set NAUSCAT_MAX_MEMORY, in bytes, to allow more); "
                        "nothing was allocated")
    return total
