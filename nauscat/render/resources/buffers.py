"""GPU data: a project's buffers, the image textures and buffer bindings of its materials, the
uniform blocks valueofs feed (render/blocks.py), compute dispatches, pre/postProcess, and the
memory barriers between passes.

- Buffers (`<buffers>` in a material library) are made on first use, their SIZE counted against
  the memory limit before anything is allocated (a project's SIZE is untrusted), zero-filled or
  filled from their `<file>` (`.nbb` raw bytes; otherwise whitespace-separated numbers following the
  `<structure>`); CLEAR BY_FRAME zeroes them at the start of every frame.
- A material's `<imageTextures>` bind its textures to image units (ACCESS, LEVEL, the texture's
  format or INTERNAL_FORMAT; CLEAR zeroes the level once per pass before it is bound); its `<buffers>`
  bind buffers to indexed binding points as SHADER_STORAGE, ATOMIC_COUNTER or UNIFORM buffers. What
  a program declares and no material binds, and what a material binds that the program does not
  use, is reported once.
- After a pass whose shaders may have written through images, storage buffers or atomic counters,
  every barrier bit is issued (ctx.memory_barrier()), so the next pass — sampling, drawing,
  reading group counts or reading back — sees the writes (Nau3D relies on the driver for this)."""
from __future__ import annotations

import math
import os
import re
import struct

import numpy as np

from ...errors import LoadError, Location, NauscatError, ShaderError
from ...project import model as m
from ...project.registry import ELEMENT_SIZES
from .blocks import Blocks
from .formats import FORMAT_GL, NUMPY_DTYPES
from ..gl.glquery import GL_MAX_ATOMIC_COUNTER_BUFFER_BINDINGS, GL_MAX_IMAGE_UNITS, GLQuery

_BASE_CODES = (("UIVEC", "I"), ("IVEC", "i"), ("BVEC", "i"), ("DVEC", "d"), ("VEC", "f"), ("MAT", "f"),
               ("UINT", "I"), ("INT", "i"), ("BOOL", "i"), ("DOUBLE", "d"), ("FLOAT", "f"))


def codec(dtype: str) -> tuple[str, int]:
    """(struct code, count) of one element of a registry data type: VEC3 is ('f', 3)."""
    if dtype not in ELEMENT_SIZES:
        raise NauscatError(f"data type '{dtype}' is not a buffer element type; valid: {', '.join(ELEMENT_SIZES)}")
    for prefix, code in _BASE_CODES:
        if dtype.startswith(prefix):
            return code, ELEMENT_SIZES[dtype] // struct.calcsize(code)
    raise AssertionError(dtype)


def texel_bytes(fmt: str) -> int:
    from .formats import colour_format

    comps, dtype = colour_format(fmt)
    return comps * np.dtype(NUMPY_DTYPES[dtype]).itemsize


class ItemGPU:
    """What one draw item (or dispatch) binds besides its textures and plain uniforms."""

    __slots__ = ("gpu", "images", "storage", "uniform_buffers", "atomics", "blocks", "writes")

    def __init__(self, gpu, images, storage, uniform_buffers, atomics, blocks, writes):
        self.gpu = gpu
        self.images = images  # (texture, unit, read, write, level, GL format, clear)
        self.storage = storage  # (buffer, binding point)
        self.uniform_buffers = uniform_buffers
        self.atomics = atomics  # (buffer GL name, binding point)
        self.blocks = blocks  # BlockFeed
        self.writes = writes

    def bind(self, dc) -> None:
        gpu = self.gpu
        for tex, unit, read, write, level, fmt, clear in self.images:
            if clear and gpu.cleared.get(id(tex)) != gpu.serial:
                gpu.clear_level(tex, level)
                gpu.cleared[id(tex)] = gpu.serial
            tex.bind_to_image(unit, read=read, write=write, level=level, format=fmt)
        for buf, point in self.storage:
            buf.bind_to_storage_buffer(point)
        bound = gpu.blocks.bound
        for buf, point in self.uniform_buffers:
            buf.bind_to_uniform_block(point)
            bound[point] = buf
        for glo, point in self.atomics:
            gpu.query.bind_atomic_buffer(point, glo)
        for feed in self.blocks:
            feed.update(dc)
        if self.writes:
            gpu.dirty = True


class GPUData:
    def __init__(self, rt):
        self.rt = rt
        self.ctx = rt.ctx
        self.query = GLQuery(rt.ctx)
        self.blocks = Blocks(rt, self.query)
        self.buffers: dict[str, object] = {}
        self.items: dict[tuple, ItemGPU | None] = {}
        self.cleared: dict[int, int] = {}
        self.mipmapped: set[int] = set()
        self.serial = 0  # counts pass executions: image CLEARs happen once per pass
        self.dirty = False  # a shader may have written through images or buffers since the last barrier
        self.max_images = self.query.integer(GL_MAX_IMAGE_UNITS, 8)
        self.max_atomic = self.query.integer(GL_MAX_ATOMIC_COUNTER_BUFFER_BINDINGS, 1)
        self.max_storage = int(rt.ctx.info.get("GL_MAX_SHADER_STORAGE_BUFFER_BINDINGS", 8))
        self.max_groups = tuple(rt.ctx.info.get("GL_MAX_COMPUTE_WORK_GROUP_COUNT", (65535,) * 3))

    # ------------------------------------------------------------------ buffers
    def buffer(self, qname: str, origin: Location | None = None):
        buf = self.buffers.get(qname)
        if buf is not None:
            return buf
        bdef = self.rt.project.buffer(qname)
        if bdef is None:
            raise LoadError(f"buffer '{qname}' is not defined", origin)
        size = bdef.size
        self.rt.resources.spend(size, f"buffer '{qname}' (SIZE {size} bytes)", bdef.loc)
        content = self.content(bdef) if bdef.filename else None
        buf = self.ctx.buffer(reserve=size)
        buf.clear()
        if content:
            buf.write(content)
        self.buffers[qname] = buf
        return buf

    def content(self, bdef: m.BufferDef) -> bytes:
        """A buffer's initial bytes from its file: `.nbb` raw, otherwise numbers in the text, one per
        structure field in turn, read token by token until SIZE bytes are filled (the file itself
        bounded by the memory that is left)."""
        path, size, rt = bdef.filename, bdef.size, self.rt
        resources = rt.resources
        left = None if resources.memory_limit is None else max(0, resources.memory_limit - resources.spent)
        raw_nbb = path.lower().endswith(".nbb")
        limit = size if raw_nbb else 32 * size + 4096  # a number takes at most ~32 characters
        raw = rt.project.access.read(path, "buffer data file", bdef.loc, limit=limit if left is None else
                                     min(limit, left))
        if raw_nbb:
            data = raw
        else:
            if not bdef.fields:
                raise LoadError(f"buffer '{bdef.name}': a text data file ({os.path.basename(path)}) needs a "
                                "<structure> to say what its numbers are", bdef.loc)
            codes = [(c, n, float if c in "fd" else int) for c, n in (codec(f) for f in bdef.fields)]
            out = bytearray()
            tokens = re.finditer(rb"\S+", raw)
            count = 0
            try:
                while len(out) < size:
                    for code, n, cast in codes:
                        values = [next(tokens).group() for _ in range(n)]
                        count += n
                        out += struct.pack(f"<{n}{code}", *(cast(float(v)) for v in values))
            except StopIteration:
                pass  # the file ends: the rest of the buffer stays zero
            except (ValueError, OverflowError, struct.error):
                # which number, and at most 24 characters of it (the file is the project's own: the
                # access rule refused any other before it was read)
                bad = next((v for v in values if not _is_number(v, cast)), values[-1] if values else b"")
                shown = bad[:24].decode("ascii", errors="replace") + ("..." if len(bad) > 24 else "")
                raise LoadError(f"buffer '{bdef.name}': data file {os.path.basename(path)}, number {count}: "
                                f"'{shown}' is not a {'number' if cast is float else 'integer'} that fits its "
                                f"field ({code})", bdef.loc) from None
            data = bytes(out)
            if len(data) > size or next(tokens, None) is not None:
                rt.warn_once(f"buffer '{bdef.name}': its data file holds more numbers than its SIZE of {size} bytes "
                             "takes; the rest is not used", bdef.loc)
        return data[:size]

    def read_bytes(self, qname: str, offset: int = 0, size: int | None = None, origin: Location | None = None):
        buf = self.buffer(qname, origin)
        if size is None:
            size = buf.size - offset
        if offset < 0 or size < 0 or offset + size > buf.size:
            raise NauscatError(f"buffer '{qname}' is {buf.size} bytes: bytes {offset}..{offset + size} are outside it")
        self.barrier()
        return buf.read(size, offset)

    def get(self, qname: str, offset: int, dtype: str, count: int = 1):
        """Typed values from a buffer: a number for scalar types, a list for vectors and matrices;
        `count` > 1 gives a list of those."""
        code, n = codec(dtype)
        data = self.read_bytes(qname, int(offset), n * struct.calcsize(code) * count)
        values = list(struct.unpack(f"<{n * count}{code}", data))
        items = [values[i:i + n] if n > 1 else values[i] for i in range(0, len(values), n)]
        return items[0] if count == 1 else items

    def set(self, qname: str, offset: int, dtype: str, values) -> None:
        code, n = codec(dtype)
        flat = list(np.ravel(values)) if not isinstance(values, (int, float)) else [values]
        if not flat or len(flat) % n:
            raise NauscatError(f"setBuffer: {dtype} takes {n} value(s) per element, got {len(flat)}")
        cast = float if code in "fd" else int
        data = struct.pack(f"<{len(flat)}{code}", *(cast(v) for v in flat))
        buf = self.buffer(qname)
        if offset < 0 or offset + len(data) > buf.size:
            raise NauscatError(f"buffer '{qname}' is {buf.size} bytes: writing {len(data)} bytes at {offset} is "
                               "outside it")
        self.barrier()
        buf.write(data, offset=int(offset))

    def begin_frame(self) -> None:
        """CLEAR BY_FRAME: such buffers start every frame at zero."""
        for qname, buf in self.buffers.items():
            if self.rt.project.buffer(qname).values["CLEAR"] == "BY_FRAME":
                buf.clear()

    # ------------------------------------------------------------------ textures
    def clear_level(self, tex, level: int) -> None:
        if not self.query.clear_texture(tex, level):
            w, h = max(1, tex.width >> level), max(1, tex.height >> level)
            tex.write(bytes(w * h * tex.components * np.dtype(NUMPY_DTYPES.get(tex.dtype, np.uint8)).itemsize),
                      level=level)

    def levels(self, qname: str, tex) -> int:
        tdef = self.rt.materials.texture(qname)
        chained = id(tex) in self.mipmapped or (tdef is not None and tdef.mipmap)
        return int(math.log2(max(tex.width, tex.height))) + 1 if chained else 1

    def read_texture(self, qname: str) -> np.ndarray:
        """A texture (or attachment) as an (H, W, C) array, top row first, at its native dtype."""
        tex = self.rt.resources.texture(qname, None)
        self.barrier()
        dtype = np.float32 if tex.depth else NUMPY_DTYPES[tex.dtype]
        comps = 1 if tex.depth else tex.components
        arr = np.frombuffer(tex.read(), dtype=dtype).reshape(tex.height, tex.width, comps)
        return arr[::-1].copy()

    # ------------------------------------------------------------------ around passes
    def before_pass(self, p: m.Pass) -> None:
        self.serial += 1
        if p.pre_process:
            self.process(p.pre_process)

    def after_pass(self, p: m.Pass) -> None:
        self.barrier()
        if p.post_process:
            self.process(p.post_process)

    def barrier(self) -> None:
        if self.dirty:
            self.ctx.memory_barrier()
            self.dirty = False

    def process(self, items: list[m.ProcessItem]) -> None:
        """Nau3D's PassProcessTexture / PassProcessBuffer: CLEAR (every level), CLEAR_LEVEL (one),
        MIPMAP; a buffer's CLEAR."""
        for it in items:
            if it.kind == "buffer":
                if it.values["CLEAR"]:
                    self.buffer(it.name, it.loc).clear()
                continue
            tex = self.rt.resources.texture(it.name, it.loc)
            levels = self.levels(it.name, tex)
            if it.values["CLEAR"]:
                for level in range(levels):
                    self.clear_level(tex, level)
            level = it.values["CLEAR_LEVEL"]
            if level >= 0:
                if level >= levels:
                    raise LoadError(f"CLEAR_LEVEL {level}: texture '{it.name}' has {levels} level(s)", it.loc)
                self.clear_level(tex, level)
            if it.values["MIPMAP"]:
                tex.build_mipmaps()
                self.mipmapped.add(id(tex))

    # ------------------------------------------------------------------ what an item binds
    def item(self, prog, material: m.MaterialDef) -> ItemGPU | None:
        """The image, buffer and block bindings of `material` drawn (or dispatched) with `prog`;
        None when it has none (the draw loop's fast path)."""
        key = (id(prog), material.name)
        if key in self.items:
            return self.items[key]
        images = [self._image(b, material) for b in material.images]
        storage, uniform_buffers, atomics = [], [], []
        for b in material.buffers:
            buf = self.buffer(b.buffer, b.loc)
            limit = {"SHADER_STORAGE": self.max_storage, "ATOMIC_COUNTER": self.max_atomic,
                     "UNIFORM": self.blocks.max_bindings}[b.kind]
            if b.point >= limit:
                raise ShaderError(f"buffer '{b.buffer}': BINDING_POINT {b.point} is beyond this OpenGL's {limit} "
                                  f"{b.kind} binding points", b.loc)
            if b.kind == "SHADER_STORAGE":
                storage.append((buf, b.point))
            elif b.kind == "UNIFORM":
                uniform_buffers.append((buf, b.point))
            else:
                atomics.append((buf.glo, b.point))
        self._check_buffers(prog, material)
        blocks = self.blocks.feeds(prog, material, {b.point for b in material.buffers if b.kind == "UNIFORM"})
        writes = bool(storage or atomics or any(i[3] for i in images))
        out = ItemGPU(self, images, storage, uniform_buffers, atomics, blocks, writes) \
            if (images or storage or uniform_buffers or atomics or blocks) else None
        self.items[key] = out
        return out

    def _image(self, b: m.ImageBinding, material: m.MaterialDef) -> tuple:
        resources = self.rt.resources
        tex = resources.texture(b.texture, b.loc)
        if tex.depth:
            raise ShaderError(f"material '{material.name}': '{b.texture}' is a depth texture, which cannot be bound "
                              "as an image", b.loc)
        if b.unit >= self.max_images:
            raise ShaderError(f"material '{material.name}': image unit {b.unit} is beyond this OpenGL's "
                              f"{self.max_images} image units", b.loc)
        own = resources.texture_format(b.texture)
        fmt = b.values["INTERNAL_FORMAT"] or own
        if own in FORMAT_GL and fmt != own and texel_bytes(fmt) != texel_bytes(own):
            self.rt.warn_once(f"image unit {b.unit}: format {fmt} has {texel_bytes(fmt)}-byte texels, texture "
                              f"'{b.texture}' ({own}) {texel_bytes(own)}: the shader's loads and stores are undefined",
                              b.loc)
        level = int(b.values["LEVEL"])
        if level >= self.levels(b.texture, tex):
            raise ShaderError(f"image unit {b.unit}: LEVEL {level}, but texture '{b.texture}' has "
                              f"{self.levels(b.texture, tex)} level(s)", b.loc)
        access = b.values["ACCESS"]
        return (tex, b.unit, access != "WRITE_ONLY", access != "READ_ONLY", level, FORMAT_GL[fmt],
                bool(b.values["CLEAR"]))

    def _check_buffers(self, prog, material: m.MaterialDef) -> None:
        """What the program declares against what the material binds, each mismatch reported once."""
        rt, shader = self.rt, material.shader
        storage = self.query.storage_blocks(prog.glo)
        atomics = self.query.atomic_bindings(prog.glo)
        bound = {(b.kind, b.point): b for b in material.buffers}
        for name, (point, need) in storage.items():
            b = bound.get(("SHADER_STORAGE", point))
            if b is None:
                rt.warn_once(f"storage block '{name}' (binding {point}) of shader '{shader}' has no buffer in material "
                             f"'{material.name}': add <buffers><buffer name=..><TYPE value=\"SHADER_STORAGE\"/>"
                             f"<BINDING_POINT value=\"{point}\"/></buffer></buffers>", material.loc)
            elif self.buffers[b.buffer].size < need:
                rt.warn_once(f"buffer '{b.buffer}' is {self.buffers[b.buffer].size} bytes, smaller than the {need} "
                             f"bytes storage block '{name}' of shader '{shader}' needs", b.loc)
        for point, need in atomics.items():
            b = bound.get(("ATOMIC_COUNTER", point))
            if b is None:
                rt.warn_once(f"the atomic counters at binding {point} of shader '{shader}' have no buffer in material "
                             f"'{material.name}': add a <buffer> with <TYPE value=\"ATOMIC_COUNTER\"/> and "
                             f"<BINDING_POINT value=\"{point}\"/>", material.loc)
            elif self.buffers[b.buffer].size < need:
                rt.warn_once(f"buffer '{b.buffer}' is {self.buffers[b.buffer].size} bytes, smaller than the {need} "
                             f"bytes the atomic counters at binding {point} of shader '{shader}' need", b.loc)
        used = {("SHADER_STORAGE", p) for p, _ in storage.values()} | {("ATOMIC_COUNTER", p) for p in atomics}
        for (kind, point), b in bound.items():
            if kind != "UNIFORM" and (kind, point) not in used:
                rt.warn_once(f"material '{material.name}' binds buffer '{b.buffer}' as {kind} at binding {point}, "
                             f"which shader '{shader}' does not use", b.loc)

    def release(self) -> None:
        for buf in self.buffers.values():
            buf.release()
        self.buffers.clear()
        self.blocks.release()
        self.items.clear()


def safe_name(qname: str) -> str:
    """A file name from an object's qualified name: 'Lib::tex' -> 'Lib_tex' (never a path)."""
    return re.sub(r"[^A-Za-z0-9._-]+", "_", qname).strip("._") or "unnamed"


def save_texture(gpu, qname: str, folder: str) -> str:
    """A texture as a PNG in `folder` (scripts' saveTexture), named after it and the frame."""
    from ...files import write_png

    arr = gpu.read_texture(qname)
    if arr.dtype != np.uint8:
        scale = 255.0 if arr.dtype.kind == "f" else 255.0 / max(1, np.iinfo(arr.dtype).max)
        arr = (np.clip(np.nan_to_num(arr.astype(np.float64) * scale), 0, 255) + 0.5).astype(np.uint8)
    if arr.shape[2] == 2:
        arr = np.concatenate([arr, np.zeros_like(arr[..., :1])], axis=2)
    path = os.path.join(folder, f"{safe_name(qname)}.{gpu.rt.frame}.png")
    write_png(path, arr[..., 0] if arr.shape[2] == 1 else arr)
    return path

def save_buffer(gpu, qname: str, folder: str) -> str:
    """The buffer as text, one element of its structure per line; raw bytes (.nbb) without one."""
    from ...files import atomic_write, write_text

    data = gpu.read_bytes(qname)
    bdef = gpu.rt.project.buffer(qname)
    base = os.path.join(folder, f"{safe_name(qname)}.{gpu.rt.frame}")
    if not bdef.fields:
        atomic_write(base + ".nbb", lambda fh: fh.write(data))
        return base + ".nbb"
    codes = [codec(f) for f in bdef.fields]
    stride = sum(ELEMENT_SIZES[f] for f in bdef.fields)
    lines = []
    for start in range(0, len(data) - stride + 1, stride):
        values = struct.unpack(f"<{''.join(f'{n}{c}' for c, n in codes)}", data[start:start + stride])
        lines.append(" ".join(f"{x:.9g}" if isinstance(x, float) else str(x) for x in values))
    write_text(base + ".txt", "\n".join(lines) + "\n")
    return base + ".txt"


def _is_number(token: bytes, cast) -> bool:
    try:
        cast(float(token))
    except (ValueError, OverflowError):
        return False
    return True
