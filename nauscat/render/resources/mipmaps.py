"""A 2D RGBA8 texture's mip chain built on the CPU (issue 27 part 4): llvmpipe compiles its blit
shaders the first time a GL context calls glGenerateMipmap, 60-165 ms per new context, which every
study worker, test and cold render paid for a 256x128 image. Each level is what GL's own chain holds
(Mesa's generate-mipmap blit samples the level above bilinearly at each new texel's centre, which for
an even side is the 2x2 box average, in llvmpipe's 8-bit fixed point: tests/test_mipmaps.py finds every
byte equal), and is uploaded with glTexImage2D through the context's own
entry points (as render/gl/glext.py does); the 2D binding of the active unit is restored. Where the
entry points are missing, the caller falls back to glGenerateMipmap."""
from __future__ import annotations

import ctypes

import numpy as np

from ..gl.glext import proc_address

GL_TEXTURE_2D = 0x0DE1
GL_TEXTURE_BINDING_2D = 0x8069
GL_UNPACK_ALIGNMENT = 0x0CF5
GL_RGBA, GL_RGBA8, GL_UNSIGNED_BYTE = 0x1908, 0x8058, 0x1401
GL_TEXTURE_MAX_LEVEL = 0x813D


def _resample_axis(a: np.ndarray, n: int, axis: int) -> np.ndarray:
    """`a` (int) resampled to n texels along `axis` as llvmpipe's unorm8 linear filter does: sampled at
    the new texels' centres, clamped, the weight in 1/256 steps (rounded) and each lerp rounded."""
    size = a.shape[axis]
    x = (np.arange(n) + 0.5) * (size / n) - 0.5
    base = np.floor(x)
    w = np.rint((x - base) * 256.0).astype(np.int32)
    i0 = np.clip(base.astype(int), 0, size - 1)
    i1 = np.clip(base.astype(int) + 1, 0, size - 1)
    shape = [1] * a.ndim
    shape[axis] = n
    w = w.reshape(shape)
    return (np.take(a, i0, axis=axis) * (256 - w) + np.take(a, i1, axis=axis) * w + 128) >> 8


def chain(level0: np.ndarray) -> list[np.ndarray]:
    """The levels below `level0` (H, W, 4 uint8), each half the one above (rounded down, at least 1),
    down to 1x1: GL's sizes; each made from the one above, across then up (the blit's order)."""
    levels, current = [], level0.astype(np.int32)
    h, w = level0.shape[:2]
    while w > 1 or h > 1:
        w, h = max(1, w // 2), max(1, h // 2)
        current = _resample_axis(_resample_axis(current, w, 1), h, 0)
        levels.append(current.astype(np.uint8))
    return levels


def upload(ctx, tex, level0: np.ndarray) -> bool:
    """Give `tex` (a moderngl 2D RGBA8 texture holding level0) its mip chain; False where this GL lacks
    the entry points (then call tex.build_mipmaps())."""
    names = ("glBindTexture", "glGetIntegerv", "glTexImage2D", "glPixelStorei", "glTexParameteri")
    addresses = [proc_address(ctx, n) for n in names]
    if not all(addresses):
        return False
    u, i, p = ctypes.c_uint, ctypes.c_int, ctypes.c_void_p
    bind = ctypes.CFUNCTYPE(None, u, u)(addresses[0])
    get = ctypes.CFUNCTYPE(None, u, ctypes.POINTER(i))(addresses[1])
    image = ctypes.CFUNCTYPE(None, u, i, i, i, i, i, u, u, p)(addresses[2])
    store = ctypes.CFUNCTYPE(None, u, i)(addresses[3])
    parameter = ctypes.CFUNCTYPE(None, u, u, i)(addresses[4])
    bound, alignment = i(0), i(0)
    get(GL_TEXTURE_BINDING_2D, ctypes.byref(bound))
    get(GL_UNPACK_ALIGNMENT, ctypes.byref(alignment))
    levels = chain(level0)
    try:
        bind(GL_TEXTURE_2D, tex.glo)
        store(GL_UNPACK_ALIGNMENT, 1)
        for n, data in enumerate(levels, start=1):
            data = np.ascontiguousarray(data)
            image(GL_TEXTURE_2D, n, GL_RGBA8, data.shape[1], data.shape[0], 0, GL_RGBA, GL_UNSIGNED_BYTE,
                  data.ctypes.data)
        parameter(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, len(levels))
    finally:
        store(GL_UNPACK_ALIGNMENT, alignment.value)
        bind(GL_TEXTURE_2D, bound.value)
    return True
