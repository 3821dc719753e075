"""Uniform blocks fed by `<valueof ... block="Name"/>`.

The layout is the linked program's, never guessed from the GLSL: each member's offset, array
stride, matrix stride and row/column-major order come from GL's program-interface queries
(render/glquery.py), and the block's size is checked against the one moderngl reports. Every block
name gets one binding point for the whole runtime, so a block shared between stages and programs
binds consistently; blocks with the same name and layout share one uniform buffer. A member that
no valueof feeds keeps zeros (reported once).

Per draw, a fed block writes its members' values into a byte image of the block (numpy views with
precomputed element indices: one assignment per member) and uploads it only when the bytes
changed since the buffer's last upload."""
from __future__ import annotations

from typing import Callable

import moderngl
import numpy as np

from ...errors import Diagnostic, ShaderError
from ...project import model as m
from ..gl.glquery import BlockLayout, Member
from .uniforms import accepts, glsl_type_name, make_getter

_COMPONENTS = {"float": 1, "int": 1, "uint": 1, "bool": 1, "vec2": 2, "vec3": 3, "vec4": 4, "ivec2": 2, "ivec3": 3,
               "ivec4": 4, "uvec2": 2, "uvec3": 3, "uvec4": 4, "bvec2": 2, "bvec3": 3, "bvec4": 4}
_MATRICES = {"mat2": 2, "mat3": 3, "mat4": 4}


class UniformBuffer:
    """The buffer behind one (block name, layout): shared by every program that declares it so."""

    __slots__ = ("buffer", "point", "last")

    def __init__(self, buffer, point: int):
        self.buffer = buffer
        self.point = point
        self.last = b""


class BlockFeed:
    """One uniform block of one program, as one material feeds it."""

    __slots__ = ("name", "ubo", "image", "writers", "bound")

    def __init__(self, name: str, ubo: UniformBuffer, size: int, writers: list, bound: dict):
        self.name = name
        self.ubo = ubo
        self.image = bytearray(size)  # zeros: what no valueof feeds stays zero
        views = {"f4": np.frombuffer(self.image, np.float32), "i4": np.frombuffer(self.image, np.int32),
                 "u4": np.frombuffer(self.image, np.uint32)}
        # (getter, the view of the block's bytes it writes, element indices, value -> elements)
        self.writers = [(getter, views[kind], index, convert) for getter, kind, index, convert in writers]
        self.bound = bound  # binding point -> buffer bound there now (shared by every feed)

    def update(self, dc) -> None:
        for getter, view, index, convert in self.writers:
            view[index] = convert(getter(dc))
        data = bytes(self.image)
        ubo = self.ubo
        if data != ubo.last:
            ubo.buffer.write(data)
            ubo.last = data
        if self.bound.get(ubo.point) is not ubo.buffer:
            ubo.buffer.bind_to_uniform_block(ubo.point)
            self.bound[ubo.point] = ubo.buffer


def _writer_for(member: Member, glsl: str) -> tuple[str, np.ndarray, Callable]:
    """(view dtype, element indices into the block, value -> elements) for element 0 of a member."""
    base = member.offset // 4
    if glsl in _MATRICES:
        n = _MATRICES[glsl]
        stride = member.matrix_stride // 4
        # row-major: row r holds M[r, 0..n-1]; column-major (GL's default): column c holds M[0..n-1, c]
        index = np.array([base + i * stride + j for i in range(n) for j in range(n)])
        if member.row_major:
            return "f4", index, lambda v: np.asarray(v, np.float32).reshape(n, n).ravel()
        return "f4", index, lambda v: np.asarray(v, np.float32).reshape(n, n).T.ravel()
    n = _COMPONENTS[glsl]
    index = np.arange(base, base + n)
    kind = "u4" if glsl.startswith(("uint", "uvec")) else "i4" if glsl.startswith(("int", "ivec", "bool",
                                                                                      "bvec")) else "f4"
    dtype = {"f4": np.float32, "i4": np.int32, "u4": np.uint32}[kind]

    def convert(v):
        arr = np.atleast_1d(np.asarray(v, dtype=np.float64)).ravel()[:n]  # a vec4 feeding a vec3 drops w
        return arr.astype(dtype)
    return kind, index, convert


class Blocks:
    """Binding points per block name, the uniform buffers, and the feeds of each (program, material)."""

    def __init__(self, rt, query):
        self.rt = rt
        self.query = query
        self.points: dict[str, int] = {}
        self.buffers: dict[tuple, UniformBuffer] = {}
        self.bound: dict[int, object] = {}
        self.layouts: dict[int, dict[str, BlockLayout]] = {}
        self.max_bindings = int(rt.ctx.info.get("GL_MAX_UNIFORM_BUFFER_BINDINGS", 36))

    def layouts_of(self, prog) -> dict[str, BlockLayout]:
        key = id(prog)
        layouts = self.layouts.get(key)
        if layouts is None:
            layouts = self.layouts[key] = self.query.uniform_blocks(prog.glo)
            for name, layout in layouts.items():
                reported = prog[name].size if isinstance(prog.get(name, None), moderngl.UniformBlock) else None
                if reported is not None and reported != layout.size:
                    raise ShaderError(f"uniform block '{name}': GL's program interface says {layout.size} bytes, "
                                      f"moderngl {reported}: the layout cannot be trusted")
        return layouts

    def point(self, name: str, loc) -> int:
        point = self.points.get(name)
        if point is None:
            # from the top of the range down: shaders that fix binding= themselves use the low points
            point = self.max_bindings - 1 - len(self.points)
            if point < 0:
                raise ShaderError(f"uniform block '{name}': more than {self.max_bindings} block names are fed by "
                                  "valueof, which is all the binding points this OpenGL has", loc)
            self.points[name] = point
        return point

    def feeds(self, prog, material: m.MaterialDef, user_points: set[int]) -> list[BlockFeed]:
        """The feeds of the blocks `material`'s valueofs name (block=); every block it does not feed is
        reported unless a material buffer (TYPE UNIFORM) is bound at its binding."""
        rt = self.rt
        layouts = self.layouts_of(prog)
        by_block: dict[str, list[m.ValueOf]] = {}
        for v in material.values:
            if v.block:
                by_block.setdefault(v.block, []).append(v)
        out, errors = [], []
        for name, values in by_block.items():
            layout = layouts.get(name)
            if layout is None:
                rt.warn_once(f"valueof '{values[0].uniform}' names uniform block '{name}', which shader "
                             f"'{material.shader}' does not have (active blocks: {', '.join(layouts) or 'none'})",
                             values[0].loc)
                continue
            writers, fed = [], set()
            for v in values:
                member = layout.members.get(v.uniform)
                if member is None:
                    rt.warn_once(f"valueof '{v.uniform}' feeds no active member of uniform block '{name}' in shader "
                                 f"'{material.shader}' (members: {', '.join(layout.members)})", v.loc)
                    continue
                glsl = glsl_type_name(member.gl_type)
                if not accepts(v.dtype, glsl) or (glsl not in _COMPONENTS and glsl not in _MATRICES):
                    errors.append(Diagnostic("error", f"member '{v.uniform}' of uniform block '{name}' is declared "
                                                      f"{glsl} in shader '{material.shader}', but valueof "
                                                      f"{v.type}.{v.component} is {v.dtype}", v.loc))
                    continue
                fed.add(member.short)
                writers.append((make_getter(v, rt), *_writer_for(member, glsl)))
            for short in layout.members:
                if short not in fed:  # once per shader and member, at the valueofs that feed the block
                    rt.warn_once(f"member '{short}' of uniform block '{name}' (shader '{material.shader}') is fed by "
                                 f"no <valueof block=\"{name}\">: it keeps zeros", values[0].loc)
            point = self.point(name, values[0].loc)
            prog[name].binding = point
            out.append(BlockFeed(name, self.buffer(layout, point), layout.size, writers, self.bound))
        if errors:
            raise ShaderError(errors)
        for name, layout in layouts.items():
            if name not in by_block and layout.binding not in user_points:
                rt.warn_once(f"uniform block '{name}' of shader '{material.shader}' is fed by no <valueof block=> "
                             f"and no buffer is bound at its binding {layout.binding}: it reads zeros",
                             material.loc)
        return out

    def buffer(self, layout: BlockLayout, point: int) -> UniformBuffer:
        key = (layout.name,) + layout.key()
        ubo = self.buffers.get(key)
        if ubo is None:
            self.rt.resources.spend(layout.size, f"uniform block '{layout.name}'", None)
            ubo = self.buffers[key] = UniformBuffer(self.rt.ctx.buffer(reserve=layout.size), point)
            ubo.buffer.write(bytes(layout.size))
        return ubo

    def release(self) -> None:
        for ubo in self.buffers.values():
            ubo.buffer.release()
        self.buffers.clear()
        self.bound.clear()
        self.layouts.clear()
