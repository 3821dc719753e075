"""The OpenGL calls behind uniform blocks, buffers and images that moderngl does not wrap, called
through the context's own function loader (glcontext's `load`, the entry points moderngl itself
uses, as render/glext.py does): the program-interface queries (the offsets, strides and matrix
layout of a block's members, the binding points of atomic-counter buffers), glBindBufferBase for
atomic-counter buffers, glClearTexImage, glGetIntegerv. None of them is called per draw."""
from __future__ import annotations

import ctypes
from dataclasses import dataclass, field

from ...errors import GLError
from .glext import gl_function

GL_UNIFORM = 0x92E1
GL_UNIFORM_BLOCK = 0x92E2
GL_ATOMIC_COUNTER_BUFFER = 0x92C0  # the binding target and the program interface share the enum
GL_SHADER_STORAGE_BLOCK = 0x92E6
GL_ACTIVE_RESOURCES = 0x92F5
GL_NAME_LENGTH = 0x92F9
GL_TYPE = 0x92FA
GL_ARRAY_SIZE = 0x92FB
GL_OFFSET = 0x92FC
GL_BLOCK_INDEX = 0x92FD
GL_ARRAY_STRIDE = 0x92FE
GL_MATRIX_STRIDE = 0x92FF
GL_IS_ROW_MAJOR = 0x9300
GL_BUFFER_BINDING = 0x9302
GL_BUFFER_DATA_SIZE = 0x9303
GL_NUM_ACTIVE_VARIABLES = 0x9304
GL_ACTIVE_VARIABLES = 0x9305
GL_MAX_IMAGE_UNITS = 0x8F38
GL_MAX_ATOMIC_COUNTER_BUFFER_BINDINGS = 0x92DC

_UINT, _INT, _SIZEI = ctypes.c_uint, ctypes.c_int, ctypes.c_int
_P_INT = ctypes.POINTER(ctypes.c_int)
_INTERFACE_IV = ctypes.CFUNCTYPE(None, _UINT, _UINT, _UINT, _P_INT)
_RESOURCE_IV = ctypes.CFUNCTYPE(None, _UINT, _UINT, _UINT, _SIZEI, ctypes.POINTER(_UINT), _SIZEI, _P_INT, _P_INT)
_RESOURCE_NAME = ctypes.CFUNCTYPE(None, _UINT, _UINT, _UINT, _SIZEI, _P_INT, ctypes.c_char_p)
_BIND_BASE = ctypes.CFUNCTYPE(None, _UINT, _UINT, _UINT)
_CLEAR_TEX = ctypes.CFUNCTYPE(None, _UINT, _INT, _UINT, _UINT, ctypes.c_void_p)
_GET_INTEGER = ctypes.CFUNCTYPE(None, _UINT, _P_INT)

# GL formats and types to clear a texture to zero with, by moderngl dtype (integer textures need
# the *_INTEGER formats)
_BASE = {1: 0x1903, 2: 0x8227, 3: 0x1907, 4: 0x1908}
_BASE_INTEGER = {1: 0x8D94, 2: 0x8228, 3: 0x8D98, 4: 0x8D99}
_CLEAR_TYPE = {"f1": 0x1401, "nu2": 0x1403, "f2": 0x1406, "f4": 0x1406, "i1": 0x1404, "i2": 0x1404, "i4": 0x1404,
               "u1": 0x1405, "u2": 0x1405, "u4": 0x1405}
GL_DEPTH_COMPONENT, GL_FLOAT = 0x1902, 0x1406


@dataclass
class Member:
    """One active member of a uniform block, as the linked program lays it out."""

    name: str  # as GL names it: "m_pvm", or "Block.m_pvm" for a block with an instance name
    gl_type: int
    offset: int
    array_size: int
    array_stride: int
    matrix_stride: int
    row_major: bool
    short: str = ""  # the name a valueof gives it: without "Block." and without the "[0]" of an array


@dataclass
class BlockLayout:
    name: str
    size: int  # GL_BUFFER_DATA_SIZE
    binding: int
    members: dict[str, Member] = field(default_factory=dict)  # by short name

    def key(self) -> tuple:
        """Equal keys: the same bytes mean the same values (buffers may be shared)."""
        return (self.size,) + tuple(sorted((m.short, m.gl_type, m.offset, m.array_size, m.array_stride,
                                            m.matrix_stride, m.row_major) for m in self.members.values()))


class GLQuery:
    def __init__(self, ctx):
        self._interface_iv = gl_function(ctx, _INTERFACE_IV, "glGetProgramInterfaceiv")
        self._resource_iv = gl_function(ctx, _RESOURCE_IV, "glGetProgramResourceiv")
        self._resource_name = gl_function(ctx, _RESOURCE_NAME, "glGetProgramResourceName")
        self._bind_base = gl_function(ctx, _BIND_BASE, "glBindBufferBase")
        self._clear_tex = gl_function(ctx, _CLEAR_TEX, "glClearTexImage")
        self._get_integer = gl_function(ctx, _GET_INTEGER, "glGetIntegerv")

    def _require(self, what: str, *fns) -> None:
        if not all(fns):
            raise GLError(f"this OpenGL lacks {what} (OpenGL 4.3 or later is needed for uniform blocks, buffers and "
                          "images)")

    # ------------------------------------------------------------------ program interface
    def _count(self, prog: int, interface: int) -> int:
        out = ctypes.c_int(0)
        self._interface_iv(prog, interface, GL_ACTIVE_RESOURCES, ctypes.byref(out))
        return out.value

    def _props(self, prog: int, interface: int, index: int, props: tuple[int, ...], count: int | None = None):
        n = count if count is not None else len(props)
        wanted = (_UINT * len(props))(*props)
        out = (ctypes.c_int * n)()
        length = ctypes.c_int(0)
        self._resource_iv(prog, interface, index, len(props), wanted, n, ctypes.byref(length), out)
        return list(out[:length.value])

    def _name(self, prog: int, interface: int, index: int) -> str:
        (length,) = self._props(prog, interface, index, (GL_NAME_LENGTH,))
        buf = ctypes.create_string_buffer(max(1, length))
        self._resource_name(prog, interface, index, len(buf), None, buf)
        return buf.value.decode("utf-8", "replace")

    def uniform_blocks(self, prog: int) -> dict[str, BlockLayout]:
        """Every active uniform block of a linked program with its members' layout."""
        self._require("glGetProgramResourceiv", self._interface_iv, self._resource_iv, self._resource_name)
        blocks = {}
        for b in range(self._count(prog, GL_UNIFORM_BLOCK)):
            size, binding, nvars = self._props(prog, GL_UNIFORM_BLOCK, b, (GL_BUFFER_DATA_SIZE, GL_BUFFER_BINDING,
                                                                             GL_NUM_ACTIVE_VARIABLES))
            layout = BlockLayout(self._name(prog, GL_UNIFORM_BLOCK, b), size, binding)
            indices = self._props(prog, GL_UNIFORM_BLOCK, b, (GL_ACTIVE_VARIABLES,), count=nvars) if nvars else []
            for u in indices:
                gl_type, array_size, offset, array_stride, matrix_stride, row_major = self._props(
                    prog, GL_UNIFORM, u, (GL_TYPE, GL_ARRAY_SIZE, GL_OFFSET, GL_ARRAY_STRIDE, GL_MATRIX_STRIDE,
                                          GL_IS_ROW_MAJOR))
                name = self._name(prog, GL_UNIFORM, u)
                short = name[len(layout.name) + 1:] if name.startswith(layout.name + ".") else name
                member = Member(name, gl_type, offset, array_size, array_stride, matrix_stride, bool(row_major),
                                short.removesuffix("[0]"))
                layout.members[member.short] = member
            blocks[layout.name] = layout
        return blocks

    def atomic_bindings(self, prog: int) -> dict[int, int]:
        """binding point -> minimum byte size of every atomic-counter buffer the program uses."""
        self._require("glGetProgramResourceiv", self._interface_iv, self._resource_iv)
        out = {}
        for i in range(self._count(prog, GL_ATOMIC_COUNTER_BUFFER)):
            binding, size = self._props(prog, GL_ATOMIC_COUNTER_BUFFER, i, (GL_BUFFER_BINDING, GL_BUFFER_DATA_SIZE))
            out[binding] = size
        return out

    def storage_blocks(self, prog: int) -> dict[str, tuple[int, int]]:
        """name -> (binding point, minimum byte size) of every shader storage block."""
        self._require("glGetProgramResourceiv", self._interface_iv, self._resource_iv, self._resource_name)
        out = {}
        for i in range(self._count(prog, GL_SHADER_STORAGE_BLOCK)):
            binding, size = self._props(prog, GL_SHADER_STORAGE_BLOCK, i, (GL_BUFFER_BINDING, GL_BUFFER_DATA_SIZE))
            out[self._name(prog, GL_SHADER_STORAGE_BLOCK, i)] = (binding, size)
        return out

    # ------------------------------------------------------------------ state
    def bind_atomic_buffer(self, point: int, buffer_glo: int) -> None:
        self._require("glBindBufferBase", self._bind_base)
        self._bind_base(GL_ATOMIC_COUNTER_BUFFER, point, buffer_glo)

    def clear_texture(self, tex, level: int) -> bool:
        """Zero one level of a texture (glClearTexImage); False when this GL lacks the call."""
        if self._clear_tex is None:
            return False
        if tex.depth:
            fmt, typ = GL_DEPTH_COMPONENT, GL_FLOAT
        else:
            integer = tex.dtype[0] in "iu"
            fmt = (_BASE_INTEGER if integer else _BASE)[tex.components]
            typ = _CLEAR_TYPE[tex.dtype]
        self._clear_tex(tex.glo, level, fmt, typ, None)
        return True

    def integer(self, pname: int, default: int) -> int:
        if self._get_integer is None:
            return default
        out = ctypes.c_int(default)
        self._get_integer(pname, ctypes.byref(out))
        return out.value
