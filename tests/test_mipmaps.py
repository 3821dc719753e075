"""The CPU mip chain (nauscat/render/resources/mipmaps.py) holds what GL's glGenerateMipmap makes, level
by level and byte for byte (llvmpipe, the real driver: both chains read back from textures), for even
and odd sizes; and a minified draw through either chain is the same picture."""
from __future__ import annotations

import numpy as np
import pytest

from nauscat.render.resources import mipmaps


@pytest.fixture
def ctx(gl_ctx):
    """The suite's shared context (a context of its own, made and released here, left the shared one
    not current: GL_INVALID_OPERATION in the next test that drew)."""
    yield gl_ctx
    assert gl_ctx.error == "GL_NO_ERROR"


def _levels(ctx, tex, n):
    """Every level of `tex` read back with glGetTexImage (moderngl's read knows only the levels it made)."""
    import ctypes

    from nauscat.render.gl.glext import proc_address

    get = ctypes.CFUNCTYPE(None, ctypes.c_uint, ctypes.c_int, ctypes.c_uint, ctypes.c_uint, ctypes.c_void_p)(
        proc_address(ctx, "glGetTexImage"))
    tex.use(0)
    out = []
    for k in range(n):
        level = np.zeros((max(1, tex.height >> k), max(1, tex.width >> k), 4), np.uint8)
        get(0x0DE1, k, 0x1908, 0x1401, level.ctypes.data)  # GL_TEXTURE_2D, RGBA, UNSIGNED_BYTE
        out.append(level)
    return out


@pytest.mark.parametrize("size", [(256, 128), (16, 16), (13, 6), (5, 1)])
def test_the_cpu_chain_is_gls_byte_for_byte(ctx, size):
    w, h = size
    rng = np.random.default_rng(w * 131 + h)
    image = rng.integers(0, 256, (h, w, 4), dtype=np.uint8)
    image[: h // 2, : w // 2] = (10, 200, 30, 255)  # a flat block and a noisy rest: both kinds of content
    gl = ctx.texture((w, h), 4, image.tobytes())
    gl.build_mipmaps()
    cpu = ctx.texture((w, h), 4, image.tobytes())
    assert mipmaps.upload(ctx, cpu, image)
    n = 1 + int(np.floor(np.log2(max(w, h))))
    assert len(mipmaps.chain(image)) == n - 1
    for k, (a, b) in enumerate(zip(_levels(ctx, gl, n), _levels(ctx, cpu, n))):
        assert a.shape == b.shape and np.array_equal(a, b), (k, np.abs(a.astype(int) - b.astype(int)).max())
    gl.release()
    cpu.release()


def test_a_sampled_texture_draws_the_same_with_either_chain(ctx):
    """Minified through LINEAR_MIPMAP_LINEAR (a quad of 17x9 pixels over a 256x128 texture), both chains
    give the same picture."""
    rng = np.random.default_rng(3)
    image = rng.integers(0, 256, (128, 256, 4), dtype=np.uint8)
    prog = ctx.program(vertex_shader="#version 330\nin vec2 p; out vec2 uv; void main() { uv = p * 0.5 + 0.5; "
                                     "gl_Position = vec4(p, 0.0, 1.0); }",
                       fragment_shader="#version 330\nuniform sampler2D t; in vec2 uv; out vec4 c; "
                                       "void main() { c = texture(t, uv); }")
    vbo = ctx.buffer(np.array([-1, -1, 1, -1, -1, 1, 1, 1], "f4").tobytes())
    vao = ctx.vertex_array(prog, [(vbo, "2f", "p")])
    out = []
    # one framebuffer, kept (releasing the bound framebuffer of a standalone context, which has no
    # screen to bind instead, leaves moderngl re-binding a deleted name: GL_INVALID_OPERATION later)
    fbo = ctx.simple_framebuffer((17, 9))
    for use_cpu in (False, True):
        tex = ctx.texture((256, 128), 4, image.tobytes())
        if use_cpu:
            assert mipmaps.upload(ctx, tex, image)
        else:
            tex.build_mipmaps()
        tex.filter = (0x2703, 0x2601)  # LINEAR_MIPMAP_LINEAR, LINEAR
        fbo.use()
        tex.use(0)
        vao.render(mode=5)  # TRIANGLE_STRIP
        out.append(np.frombuffer(fbo.read(components=4), np.uint8).astype(int))
        tex.release()
    assert np.array_equal(out[0], out[1])
