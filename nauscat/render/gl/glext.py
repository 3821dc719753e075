"""The OpenGL calls moderngl does not wrap, called through the context's own function loader
(glcontext's `load` for a standalone context, moderngl's DefaultLoader for a window's: the entry
points moderngl itself uses): the blend colour, sample shading and
indexed viewports (several viewports in one pass, for gl_ViewportIndex). Nothing else goes around
moderngl."""
from __future__ import annotations

import ctypes

GL_SAMPLE_SHADING = 0x8C36

_FLOAT4 = ctypes.CFUNCTYPE(None, ctypes.c_float, ctypes.c_float, ctypes.c_float, ctypes.c_float)
_FLOAT1 = ctypes.CFUNCTYPE(None, ctypes.c_float)
_ENUM = ctypes.CFUNCTYPE(None, ctypes.c_uint)
_INDEXED_RECT = ctypes.CFUNCTYPE(None, ctypes.c_uint, ctypes.c_float, ctypes.c_float, ctypes.c_float, ctypes.c_float)


def proc_address(ctx, name: str) -> int:
    """The address of GL function `name` in this context (0 if it has none). A standalone context
    carries a glcontext backend (`load`); one made current by glfw carries moderngl's DefaultLoader
    (`load_opengl_function`)."""
    loader = ctx.mglo._context
    load = getattr(loader, "load", None) or getattr(loader, "load_opengl_function", None)
    if load is None:
        return 0
    return int(load(name) or 0)


def gl_function(ctx, proto, name: str):
    """A ctypes function for `name` with prototype `proto`, or None where this GL lacks it."""
    address = proc_address(ctx, name)
    return proto(address) if address else None


class GLExtras:
    """glBlendColor, and GL_SAMPLE_SHADING with glMinSampleShading. Called only when a state
    changes, never per draw."""

    def __init__(self, ctx):
        self._blend_color = gl_function(ctx, _FLOAT4, "glBlendColor")
        self._min_sample_shading = gl_function(ctx, _FLOAT1, "glMinSampleShading")
        self._enable = gl_function(ctx, _ENUM, "glEnable")
        self._disable = gl_function(ctx, _ENUM, "glDisable")
        self._viewport_indexed = gl_function(ctx, _INDEXED_RECT, "glViewportIndexedf")

    def blend_color(self, rgba) -> None:
        if self._blend_color:
            self._blend_color(*(float(x) for x in rgba))

    def sample_shading(self, on: bool, minimum: float) -> None:
        if self._enable is None:
            return
        if on:
            self._enable(GL_SAMPLE_SHADING)
            if self._min_sample_shading:
                self._min_sample_shading(float(minimum))
        else:
            self._disable(GL_SAMPLE_SHADING)

    def viewports(self, rects) -> bool:
        """Viewport i of the bound framebuffer is rects[i] = (x, y, w, h) (glViewportIndexedf; the next
        glViewport, which moderngl issues when a framebuffer is used, sets them all back to one).
        False where the driver lacks the call."""
        if self._viewport_indexed is None:
            return False
        for i, (x, y, w, h) in enumerate(rects):
            self._viewport_indexed(i, float(x), float(y), float(w), float(h))
        return True
