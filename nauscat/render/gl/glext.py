"""The OpenGL calls moderngl does not wrap, called through the context's own function loader
(glcontext's `load` for a standalone context, moderngl's DefaultLoader for a window's: the entry
points moderngl itself uses): the blend colour, sample shading, a depth texture's swizzle and
indexed viewports (several viewports in one pass, for gl_ViewportIndex). Nothing else goes around
moderngl."""
from __future__ import annotations

import ctypes

GL_SAMPLE_SHADING = 0x8C36

_FLOAT4 = ctypes.CFUNCTYPE(None, ctypes.c_float, ctypes.c_float, ctypes.c_float, ctypes.c_float)
_FLOAT1 = ctypes.CFUNCTYPE(None, ctypes.c_float)
_ENUM = ctypes.CFUNCTYPE(None, ctypes.c_uint)
_INDEXED_RECT = ctypes.CFUNCTYPE(None, ctypes.c_uint, ctypes.c_float, ctypes.c_float, ctypes.c_float, ctypes.c_float)


_TEX_PARAM = ctypes.CFUNCTYPE(None, ctypes.c_uint, ctypes.c_uint, ctypes.c_int)
GL_TEXTURE_SWIZZLE_G, GL_TEXTURE_SWIZZLE_B, GL_TEXTURE_SWIZZLE_A = 0x8E43, 0x8E44, 0x8E45
GL_RED, GL_ONE = 0x1903, 1


def depth_as_luminance(ctx, texture) -> bool:
    """Make a depth texture sample as (d, d, d, 1), as a compatibility-profile context does by default
    (DEPTH_TEXTURE_MODE LUMINANCE; Nau3D runs one), through glTextureParameteri's swizzle (moderngl
    refuses a depth texture's swizzle). False where the driver lacks the call."""
    call = gl_function(ctx, _TEX_PARAM, "glTextureParameteri")
    if call is None:
        return False
    for channel, source in ((GL_TEXTURE_SWIZZLE_G, GL_RED), (GL_TEXTURE_SWIZZLE_B, GL_RED), (GL_TEXTURE_SWIZZLE_A, GL_ONE)):
        call(texture.glo, channel, source)
    return True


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
