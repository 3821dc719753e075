"""GL state: a material's STATE as an immutable tuple (equal states share one object, so the draw
loop changes state with an `is` test), applied over the pass's depth settings; every STATE attribute
of the registry is honoured here (BLEND with all of Nau3D's factors including the CONSTANT ones and
BLEND_COLOR, DEPTH_*, CULL_*, COLOR_MASK_B4, SAMPLE_SHADING/MIN_SAMPLE_SHADING) or in the draw order
(ORDER, ORDER_TYPE: render/draw.py)."""
from __future__ import annotations

import moderngl

from ...project import model as m
from .glext import GLExtras

# one table for every comparison in nauscat: Nau3D's pass/state spelling and its sampler spelling
COMPARE = {"LESS": "<", "NEVER": "0", "ALWAYS": "1", "LEQUAL": "<=", "EQUAL": "==", "GEQUAL": ">=",
           "GREATER": ">", "NOT_EQUAL": "!=", "NOTEQUAL": "!="}
BLEND_FACTORS = {
    "ZERO": moderngl.ZERO, "ONE": moderngl.ONE, "SRC_COLOR": moderngl.SRC_COLOR,
    "ONE_MINUS_SRC_COLOR": moderngl.ONE_MINUS_SRC_COLOR, "DST_COLOR": moderngl.DST_COLOR,
    "ONE_MINUS_DST_COLOR": moderngl.ONE_MINUS_DST_COLOR, "SRC_ALPHA": moderngl.SRC_ALPHA,
    "ONE_MINUS_SRC_ALPHA": moderngl.ONE_MINUS_SRC_ALPHA, "DST_ALPHA": moderngl.DST_ALPHA,
    "ONE_MINUS_DST_ALPHA": moderngl.ONE_MINUS_DST_ALPHA,
    # moderngl names no constants for these; its blend_func passes GL enums through
    "SRC_ALPHA_SATURATE": 0x0308, "CONSTANT_COLOR": 0x8001, "ONE_MINUS_CONSTANT_COLOR": 0x8002,
    "CONSTANT_ALPHA": 0x8003, "ONE_MINUS_CONSTANT_ALPHA": 0x8004,
}
BLEND_EQUATIONS = {"ADD": moderngl.FUNC_ADD, "SUBTRACT": moderngl.FUNC_SUBTRACT,
                   "REVERSE_SUBTRACT": moderngl.FUNC_REVERSE_SUBTRACT, "MIN": moderngl.MIN, "MAX": moderngl.MAX}
# the state a material without one draws with (Nau3D's defaults); DEPTH_FUNC None: the pass's
DEFAULTS = {"DEPTH_TEST": True, "DEPTH_FUNC": None, "DEPTH_MASK": True, "CULL_FACE": True, "CULL_TYPE": "BACK",
            "BLEND": False, "BLEND_SRC": "ONE", "BLEND_DST": "ZERO", "BLEND_EQUATION": "ADD",
            "BLEND_COLOR": (0.0, 0.0, 0.0, 0.0), "COLOR_MASK_B4": (True, True, True, True), "SAMPLE_SHADING": False,
            "MIN_SAMPLE_SHADING": 1.0}
STATE_KEYS = tuple(DEFAULTS)
_INDEX = {k: i for i, k in enumerate(STATE_KEYS)}


class StateCache:
    """Interns state tuples and applies them."""

    def __init__(self, ctx):
        self.ctx = ctx
        self.extras = GLExtras(ctx)
        self._states: dict[tuple, tuple] = {}
        self._shading_on = False
        self.viewports = None  # a pass's several viewports: set again after each use() (its glViewport resets them)

    def state_of(self, sdef: m.StateDef | None) -> tuple:
        values = dict(DEFAULTS)
        if sdef is not None:
            for key in sdef.explicit:
                if key in values:
                    values[key] = sdef.values[key]
        state = tuple(values[k] if not isinstance(values[k], list) else tuple(values[k]) for k in STATE_KEYS)
        return self._states.setdefault(state, state)

    def apply(self, fbo, state: tuple, pass_depth: tuple, colour_enable: bool) -> None:
        """`pass_depth` = (DEPTH_ENABLE, DEPTH_FUNC, DEPTH_MASK) of the pass: a material can only
        narrow them (its DEPTH_TEST and DEPTH_MASK are and-ed; its DEPTH_FUNC, when set, wins)."""
        ctx = self.ctx
        s = dict(zip(STATE_KEYS, state))
        (ctx.enable if pass_depth[0] and s["DEPTH_TEST"] else ctx.disable)(moderngl.DEPTH_TEST)
        ctx.depth_func = COMPARE[s["DEPTH_FUNC"] or pass_depth[1]]
        fbo.depth_mask = pass_depth[2] and s["DEPTH_MASK"]
        (ctx.enable if s["CULL_FACE"] else ctx.disable)(moderngl.CULL_FACE)
        ctx.cull_face = s["CULL_TYPE"].lower()
        if s["BLEND"]:
            ctx.enable(moderngl.BLEND)
            ctx.blend_func = BLEND_FACTORS[s["BLEND_SRC"]], BLEND_FACTORS[s["BLEND_DST"]]
            ctx.blend_equation = BLEND_EQUATIONS[s["BLEND_EQUATION"]]
            if "CONSTANT" in s["BLEND_SRC"] or "CONSTANT" in s["BLEND_DST"]:
                self.extras.blend_color(s["BLEND_COLOR"])
        else:
            ctx.disable(moderngl.BLEND)
        shading = bool(s["SAMPLE_SHADING"])
        if shading or self._shading_on:
            self.extras.sample_shading(shading, s["MIN_SAMPLE_SHADING"])
            self._shading_on = shading
        mask = tuple(bool(x) for x in s["COLOR_MASK_B4"])
        colour_mask(fbo, mask if colour_enable else (False,) * 4)
        fbo.use()  # moderngl applies write masks when the framebuffer is bound
        if self.viewports:
            self.extras.viewports(self.viewports)

    def reset(self) -> None:
        """After a pass: sample shading off again (moderngl does not know it is on)."""
        if self._shading_on:
            self.extras.sample_shading(False, 1.0)
            self._shading_on = False


def colour_mask(fbo, mask: tuple) -> None:
    """moderngl wants one 4-tuple per colour attachment when there are several; a depth-only
    target has no colour mask at all (a window's detected framebuffer lists no attachments)."""
    n = len(fbo.color_attachments or ())
    if n > 1:
        fbo.color_mask = (mask,) * n
    elif n == 1 or fbo.depth_attachment is None:
        fbo.color_mask = mask


def depth_clamp(ctx, on: bool) -> None:
    """Pass DEPTH_CLAMPING: moderngl enables GL_DEPTH_CLAMP when given a depth range."""
    ctx.depth_clamp_range = (0.0, 1.0) if on else None
