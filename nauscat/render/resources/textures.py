"""Textures as Nau3D makes them: from image files (Pillow; a neutral 1x1 white texture where Nau3D
uses its default texture for a missing file), empty ones in 2D, 3D (DEPTH > 1) or as arrays
(LAYERS > 1), zero or filled as CONTENT says, cube maps from six files, and the layered attachments
of render targets with LAYERS > 1.

moderngl makes every kind but one: a layered *depth* attachment (a depth texture array), which it has
no call for. `DepthArray` makes one through the context's own GL entry points (glcontext's loader, as
render/glext.py does) and attaches it with glFramebufferTexture, so a geometry shader's gl_Layer
selects the layer of colour and depth alike. Nothing else goes around moderngl, and the bindings it
touches (the framebuffer, the active unit's texture array) are restored before it returns."""
from __future__ import annotations

import ctypes
import io
import os
import warnings as pywarnings

import numpy as np

from ...errors import GLError, LoadError, Location
from ...project import model as m
from . import mipmaps
from .formats import NUMPY_DTYPES, colour_format
from ..gl.glext import proc_address

NEUTRAL_RGBA = (255, 255, 255, 255)  # Nau3D draws a texture it cannot load with its default: white
CUBE_FACES = ("filePosX", "fileNegX", "filePosY", "fileNegY", "filePosZ", "fileNegZ")


def neutral_texture(ctx):
    """The neutral texture: one white texel, so `texture(...) * colour` keeps the colour."""
    return ctx.texture((1, 1), 4, bytes(NEUTRAL_RGBA))


# ----------------------------------------------------------------------------------- images
def decode_image(res, path: str, what: str, loc: Location | None, flip: bool = True) -> np.ndarray:
    """An image file as (H, W, 4) uint8, bottom row first when `flip` (GL's convention for 2D
    textures, and Nau3D's for cube-map faces too), top row first otherwise. Its header is read first, so a too-large
    image (or a decompression bomb) is refused before a pixel is decoded; the decoded pixels are
    counted against the memory limit."""
    from PIL import Image, UnidentifiedImageError

    raw = res.project.access.read(path, what, loc, limit=res.memory_limit)
    res.files_read.append(path)
    bomb_limit = Image.MAX_IMAGE_PIXELS
    try:
        # nauscat's own budget decides (below, from the header); Pillow's pixel cap would refuse
        # large legitimate images and let through what the budget cannot hold
        Image.MAX_IMAGE_PIXELS = None
        with pywarnings.catch_warnings(record=True) as caught:  # re-issued as diagnostics, located
            pywarnings.simplefilter("always")
            with Image.open(io.BytesIO(raw)) as img:
                w, h = img.size
                res.check_size(w, h, loc)
                # decoding holds the RGBA pixels twice (decoded, flipped); a mip chain adds a third
                res.spend(w * h * 4 * 2, f"{what} {path} ({w}x{h}, {len(raw)} bytes on disk)", loc)
                data = np.asarray(img.convert("RGBA"))
                data = data[::-1].copy() if flip else data.copy()
    except (UnidentifiedImageError, OSError, ValueError, SyntaxError, Image.DecompressionBombError) as exc:
        raise LoadError(f"cannot read {what} {path}: {exc}", loc) from None
    finally:
        Image.MAX_IMAGE_PIXELS = bomb_limit
    for w in caught:
        res.warn(f"{what} {path}: {w.message}", loc)
    return data


def _fallback_reason(path: str) -> str | None:
    """Why a texture that may fall back (a model's map, or a declared one in --lenient) does: the file
    is missing, not a regular file, or (for a model's map) unreadable; None when it is readable."""
    if not os.path.exists(path):
        return "is missing"
    if not os.path.isfile(path):
        return "is not a regular file"
    return None


def image_texture(res, tdef: m.TextureDef):
    """A 2D texture from `tdef.filename`; a model's texture (map_Kd, Assimp's maps) that is missing or
    unreadable, or a declared one that is missing under --lenient, is a warning and the neutral
    texture, as in Nau3D."""
    path = tdef.filename
    if tdef.fallback:
        reason = _fallback_reason(path)
        if reason is None and tdef.fallback == "model":
            # a model's texture follows the project-folder rule like the model: outside is an error
            res.project.access.check(path, "texture image", tdef.loc)
            try:
                data = decode_image(res, path, "texture image", tdef.loc)
            except LoadError as exc:
                reason = f"cannot be read ({exc.diagnostics[0].message})"
            else:
                return _upload_2d(res, data, tdef.mipmap)
        if reason is not None:
            by = f", named by {tdef.named_by}," if tdef.named_by else ""
            res.warn(f"texture image {path}{by} {reason}: drawn with a neutral 1x1 white texture instead, as Nau3D "
                     "does", tdef.loc)
            tex = neutral_texture(res.ctx)
            if tdef.fallback == "model":  # Nau3D's Material::createTexture leaves the unit empty: not counted
                res.absent_textures.add(id(tex))
            return tex
    data = decode_image(res, path, "texture image", tdef.loc)
    return _upload_2d(res, data, tdef.mipmap)


def _upload_2d(res, data: np.ndarray, mipmap: bool):
    tex = res.ctx.texture((data.shape[1], data.shape[0]), 4, data.tobytes())
    if mipmap:
        # the chain built on the CPU (mipmaps.py: llvmpipe's first glGenerateMipmap per context is slow)
        if not (data.dtype == np.uint8 and mipmaps.upload(res.ctx, tex, data)):
            tex.build_mipmaps()
        res.mipmapped.add(id(tex))
    return tex


def cube_texture(res, tdef: m.TextureDef):
    """A cube map from six square images of one size, +X -X +Y -Y +Z -Z. Each face is uploaded bottom
    row first, as Nau3D does (ITextureCubeMap::Create loads every face through DevIL with
    IL_ORIGIN_LOWER_LEFT, like its 2D textures): so a face's t = 0 edge is its image's bottom row,
    not the top row GL's cube-map convention would show upright."""
    faces = [decode_image(res, path, "cube-map face", tdef.loc, flip=True) for path in tdef.faces]
    sizes = {f.shape[:2] for f in faces}
    if len(sizes) != 1 or faces[0].shape[0] != faces[0].shape[1]:
        shown = ", ".join(f"{a}={f.shape[1]}x{f.shape[0]}" for a, f in zip(CUBE_FACES, faces))
        raise LoadError(f"cube map '{tdef.name}' needs six square images of one size; they are {shown}", tdef.loc)
    side = faces[0].shape[0]
    tex = res.ctx.texture_cube((side, side), 4, b"".join(f.tobytes() for f in faces))
    if tdef.mipmap:
        tex.build_mipmaps()
        res.mipmapped.add(id(tex))
    return tex


# ----------------------------------------------------------------------------------- empty textures
def empty_texture(res, tdef: m.TextureDef):
    """WIDTH x HEIGHT in its INTERNAL_FORMAT: 2D, 3D when DEPTH > 1, an array when LAYERS > 1; zero or
    filled as CONTENT says over every texel (slices and layers included)."""
    v = tdef.values
    comps, dtype = colour_format(v["INTERNAL_FORMAT"])
    w, h, depth, layers = v["WIDTH"], v["HEIGHT"], v["DEPTH"], v["LAYERS"]
    res.check_size(w, h, tdef.loc)
    if depth > 1 and layers > 1:
        raise LoadError(f"texture '{tdef.name}' has DEPTH {depth} and LAYERS {layers}: a texture is 3D or an array, "
                        "not both", tdef.loc)
    if depth > res.max_3d or layers > res.max_layers:
        raise LoadError(f"texture '{tdef.name}' DEPTH {depth} / LAYERS {layers} is beyond what this OpenGL allows "
                        f"(DEPTH up to {res.max_3d}, LAYERS up to {res.max_layers})", tdef.loc)
    slices = depth * layers
    shape = (w, h) if slices == 1 else (w, h, depth) if depth > 1 else (w, h, layers)
    kind = "" if slices == 1 else f"x{depth} 3D" if depth > 1 else f"x{layers} array"
    res.spend(w * h * slices * comps * np.dtype(NUMPY_DTYPES[dtype]).itemsize * (2 if tdef.mipmap else 1),
              f"texture '{tdef.name}' ({w}x{h}{kind} {v['INTERNAL_FORMAT']})", tdef.loc)
    data = random_content(v["CONTENT"], (slices * h, w, comps), dtype, v["SEED"])
    if depth > 1:
        tex = res.ctx.texture3d(shape, comps, data, dtype=dtype)
    elif layers > 1:
        tex = res.ctx.texture_array(shape, comps, data, dtype=dtype)
    else:
        tex = res.ctx.texture(shape, comps, data, dtype=dtype)
    if tdef.mipmap:
        tex.build_mipmaps()
        res.mipmapped.add(id(tex))
    return tex


# ----------------------------------------------------------------------------------- facts and reads
def info(tex, mipmapped: bool = False) -> dict:
    """What valueof TEXTURE reports: the texture as made (DEPTH of a 3D texture, LAYERS of an array,
    LEVELS of its mip chain)."""
    import moderngl

    w, h = tex.size[:2]
    depth = tex.depth if isinstance(tex, moderngl.Texture3D) else 1
    layers = getattr(tex, "layers", 1)  # a TextureArray's, or a layered depth attachment's
    levels = 1 + int(np.floor(np.log2(max(w, h, depth)))) if mipmapped else 1
    return {"WIDTH": w, "HEIGHT": h, "DEPTH": depth, "LAYERS": layers, "COMPONENT_COUNT": tex.components,
            "LEVELS": levels, "SAMPLES": getattr(tex, "samples", 0), "MIPMAP": bool(mipmapped)}


def read_layers(tex, comps: int, dtype: str, size: tuple[int, int]) -> np.ndarray:
    """(H, W, C), or (LAYERS, H, W, C) for a layered attachment, top row first."""
    w, h = size
    arr = np.frombuffer(tex.read(), dtype=NUMPY_DTYPES[dtype])
    layers = getattr(tex, "layers", 1)
    if layers > 1:
        return arr.reshape(layers, h, w, comps)[:, ::-1].copy()
    return arr.reshape(h, w, comps)[::-1].copy()


# ----------------------------------------------------------------------------------- sampler kinds
# GLSL sampler types (GL enums) by the kind of texture they sample
SAMPLER_KINDS = {
    **dict.fromkeys((0x8B5E, 0x8B62, 0x8DCA, 0x8DD2), "2D"), **dict.fromkeys((0x8B5F, 0x8DCB, 0x8DD3), "3D"),
    **dict.fromkeys((0x8B60, 0x8DC5, 0x8DCC, 0x8DD4), "cube map"),
    **dict.fromkeys((0x8DC1, 0x8DC4, 0x8DCF, 0x8DD7), "2D array"),
}


def texture_kind(tex) -> str:
    import moderngl

    if isinstance(tex, moderngl.Texture3D):
        return "3D"
    if isinstance(tex, moderngl.TextureCube):
        return "cube map"
    if isinstance(tex, (moderngl.TextureArray, DepthArray)):
        return "2D array"
    return "2D"


def check_samplers(rt, material: m.MaterialDef, bindings, textures) -> None:
    """A sampler uniform fed a unit (valueof TEXTURE_BINDING) whose texture is of another kind (a
    sampler2D given a 3D texture, an array, a cube map) samples nothing GL defines: reported once."""
    by_unit = {unit: tex for unit, tex, _smp in textures}
    names = {b.unit: b.texture for b in material.textures}
    for b in bindings:
        kind = SAMPLER_KINDS.get(getattr(b.uniform, "gl_type", None))
        if kind is None or b.pass_key[0] != "TEXTURE_BINDING":
            continue
        unit = b.pass_key[3] or 0
        tex = by_unit.get(unit)
        if tex is not None and texture_kind(tex) != kind:
            rt.warn_once(f"uniform '{b.uniform.name}' of shader '{material.shader}' samples a {kind} texture, but "
                         f"unit {unit} of material '{material.name}' holds '{names.get(unit)}', a "
                         f"{texture_kind(tex)} texture: GL leaves what it reads undefined", material.loc)


# ----------------------------------------------------------------------------------- layered depth
GL_TEXTURE_2D_ARRAY = 0x8C1A
GL_TEXTURE_BINDING_2D_ARRAY = 0x8C1D
GL_ACTIVE_TEXTURE = 0x84E0
GL_TEXTURE0 = 0x84C0
GL_FRAMEBUFFER = 0x8D40
GL_DRAW_FRAMEBUFFER_BINDING = 0x8CA6
GL_DEPTH_ATTACHMENT = 0x8D00
GL_FRAMEBUFFER_COMPLETE = 0x8CD5
GL_DEPTH_COMPONENT = 0x1902
GL_FLOAT = 0x1406
GL_TEXTURE_MIN_FILTER, GL_TEXTURE_MAG_FILTER, GL_NEAREST = 0x2801, 0x2800, 0x2600
DEPTH_FORMATS = {"DEPTH_COMPONENT16": 0x81A5, "DEPTH_COMPONENT24": 0x81A6, "DEPTH_COMPONENT32F": 0x8CAC,
                 "DEPTH32F_STENCIL8": 0x81A6}

_U = ctypes.c_uint
_I = ctypes.c_int


class _GL:
    """The few entry points a depth array needs, from this context's loader."""

    def __init__(self, ctx):
        def fn(restype, name, *args):
            address = proc_address(ctx, name)
            if not address:
                raise GLError(f"this OpenGL has no {name}, which layered depth attachments need")
            return ctypes.CFUNCTYPE(restype, *args)(address)

        self.gen_textures = fn(None, "glGenTextures", _I, ctypes.POINTER(_U))
        self.delete_textures = fn(None, "glDeleteTextures", _I, ctypes.POINTER(_U))
        self.bind_texture = fn(None, "glBindTexture", _U, _U)
        self.active_texture = fn(None, "glActiveTexture", _U)
        self.tex_image_3d = fn(None, "glTexImage3D", _U, _I, _I, _I, _I, _I, _I, _U, _U, ctypes.c_void_p)
        self.tex_parameteri = fn(None, "glTexParameteri", _U, _U, _I)
        self.get_integerv = fn(None, "glGetIntegerv", _U, ctypes.POINTER(_I))
        self.get_tex_image = fn(None, "glGetTexImage", _U, _I, _U, _U, ctypes.c_void_p)
        self.bind_framebuffer = fn(None, "glBindFramebuffer", _U, _U)
        self.framebuffer_texture = fn(None, "glFramebufferTexture", _U, _U, _U, _I)
        self.check_framebuffer_status = fn(_U, "glCheckFramebufferStatus", _U)

    def integer(self, name: int) -> int:
        out = _I(0)
        self.get_integerv(name, ctypes.byref(out))
        return out.value


class DepthArray:
    """A depth texture array (LAYERS layers of W x H) for a layered render target."""

    def __init__(self, ctx, size: tuple[int, int], layers: int, internal_format: str):
        self.gl = _GL(ctx)
        self.width, self.height = size
        self.layers = layers
        self.components = 1
        self.samples = 0
        self.size = size
        name = _U(0)
        gl = self.gl
        unit, bound = gl.integer(GL_ACTIVE_TEXTURE), None
        gl.gen_textures(1, ctypes.byref(name))
        self.glo = name.value
        try:
            bound = gl.integer(GL_TEXTURE_BINDING_2D_ARRAY)
            gl.bind_texture(GL_TEXTURE_2D_ARRAY, self.glo)
            gl.tex_image_3d(GL_TEXTURE_2D_ARRAY, 0, DEPTH_FORMATS[internal_format], self.width, self.height, layers, 0,
                            GL_DEPTH_COMPONENT, GL_FLOAT, None)
            gl.tex_parameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MIN_FILTER, GL_NEAREST)
            gl.tex_parameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MAG_FILTER, GL_NEAREST)
        finally:
            gl.bind_texture(GL_TEXTURE_2D_ARRAY, bound or 0)
            gl.active_texture(unit)

    def attach(self, fbo) -> int:
        """Attach to moderngl framebuffer `fbo` as its layered depth; returns the status."""
        gl = self.gl
        previous = gl.integer(GL_DRAW_FRAMEBUFFER_BINDING)
        try:
            gl.bind_framebuffer(GL_FRAMEBUFFER, fbo.glo)
            gl.framebuffer_texture(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, self.glo, 0)
            return gl.check_framebuffer_status(GL_FRAMEBUFFER)
        finally:
            gl.bind_framebuffer(GL_FRAMEBUFFER, previous)

    def use(self, location: int = 0) -> None:
        gl = self.gl
        gl.active_texture(GL_TEXTURE0 + location)
        gl.bind_texture(GL_TEXTURE_2D_ARRAY, self.glo)

    def read(self) -> bytes:
        gl = self.gl
        out = (ctypes.c_float * (self.width * self.height * self.layers))()
        unit = gl.integer(GL_ACTIVE_TEXTURE)
        bound = gl.integer(GL_TEXTURE_BINDING_2D_ARRAY)
        try:
            gl.bind_texture(GL_TEXTURE_2D_ARRAY, self.glo)
            gl.get_tex_image(GL_TEXTURE_2D_ARRAY, 0, GL_DEPTH_COMPONENT, GL_FLOAT, ctypes.cast(out, ctypes.c_void_p))
        finally:
            gl.bind_texture(GL_TEXTURE_2D_ARRAY, bound)
            gl.active_texture(unit)
        return bytes(out)

    def release(self) -> None:
        if self.glo:
            name = _U(self.glo)
            self.gl.delete_textures(1, ctypes.byref(name))
            self.glo = 0


def layered_target(res, rt: m.RenderTargetDef, w: int, h: int):
    """(colours, depth, framebuffer) of a render target with LAYERS > 1: texture arrays of LAYERS
    layers attached layered, so a geometry shader's gl_Layer picks the layer."""
    layers = int(rt.values["LAYERS"])
    if layers > res.max_layers:
        raise LoadError(f"render target '{rt.name}' has LAYERS {layers}, beyond this OpenGL's {res.max_layers}",
                        rt.loc)
    colours = []
    for att in rt.colors:
        comps, dtype = colour_format(att.internal_format)
        tex = res.ctx.texture_array((w, h, layers), comps, dtype=dtype)
        res.textures[att.name] = tex
        colours.append((att.name, tex, comps, dtype))
    depth = None
    if rt.depth is not None:
        if rt.depth.internal_format == "DEPTH32F_STENCIL8":
            res.warn("DEPTH32F_STENCIL8 is made as a 24-bit depth texture without stencil", rt.depth.loc)
        dtex = DepthArray(res.ctx, (w, h), layers, rt.depth.internal_format)
        res.textures[rt.depth.name] = dtex
        depth = (rt.depth.name, dtex)
    if not colours:
        fbo = res.ctx.empty_framebuffer((w, h), layers=layers)
    else:
        fbo = res.ctx.framebuffer(color_attachments=[c[1] for c in colours])
    if depth is not None:
        status = depth[1].attach(fbo)
        if status != GL_FRAMEBUFFER_COMPLETE:
            raise GLError(f"layered render target '{rt.name}' is incomplete (status 0x{status:04X})", rt.loc)
    return colours, depth, fbo


def random_content(content: str, shape: tuple[int, int, int], dtype: str, seed: int) -> bytes | None:
    """A texture's CONTENT: None (zeros) for NONE; RANDOM_UNIFORM fills every component uniformly
    over [0, 1) for float and normalised formats and over the whole range for integer ones;
    RANDOM_NORMAL draws from the standard normal (normalised formats: clamped into [0, 1]). Numpy's
    PCG64 seeded with the texture's SEED (0): the same project gives the same texture everywhere."""
    if content == "NONE":
        return None
    rng = np.random.default_rng(seed)
    np_dtype = NUMPY_DTYPES[dtype]
    if content == "RANDOM_NORMAL":
        values = rng.standard_normal(shape)
    else:
        values = rng.random(shape)
    if dtype in ("f2", "f4"):
        return values.astype(np_dtype).tobytes()
    info = np.iinfo(np_dtype)
    if dtype in ("f1", "nu2"):  # normalised: [0, 1] onto the integer range
        return (np.clip(values, 0.0, 1.0) * info.max + 0.5).astype(np_dtype).tobytes()
    if content == "RANDOM_NORMAL":
        return np.clip(np.rint(values), info.min, info.max).astype(np_dtype).tobytes()
    return rng.integers(info.min, info.max, size=shape, endpoint=True, dtype=np_dtype).tobytes()
