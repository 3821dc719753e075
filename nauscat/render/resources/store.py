"""GL objects made from the model, created lazily (only what live passes use) and cached."""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Callable

import moderngl
import numpy as np

from ...errors import GLError, LoadError, Location, ShaderError
from ...geometry import (Mesh, axis, box, grid, load_model, luminance, sphere, square, terrain_bytes, terrain_mesh,
                        unitize_meshes)
from ...geometry.adjacency import with_adjacency
from ...project import model as m
from . import glslcompat, shaders as glsl
from .glslpp import check_expansion
from .formats import colour_format
from . import textures
from ..gl.glext import depth_as_luminance
from ..gl.glstate import COMPARE
from ...geometry.transforms import model_matrix

if TYPE_CHECKING:  # the runtime's materials (render/execution/materials.py) are handed in
    from ..execution.materials import Materials

STAGE_KEYWORDS = {"vs": "vertex_shader", "ps": "fragment_shader", "gs": "geometry_shader",
                  "tc": "tess_control_shader", "te": "tess_evaluation_shader"}
WRAP = {"REPEAT": True, "CLAMP_TO_EDGE": False, "CLAMP_TO_BORDER": False, "MIRRORED_REPEAT": True}
FILTERS = {"NEAREST": moderngl.NEAREST, "LINEAR": moderngl.LINEAR, "LINEAR_MIPMAP_LINEAR": moderngl.LINEAR_MIPMAP_LINEAR,
           "LINEAR_MIPMAP_NEAREST": moderngl.LINEAR_MIPMAP_NEAREST,
           "NEAREST_MIPMAP_LINEAR": moderngl.NEAREST_MIPMAP_LINEAR,
           "NEAREST_MIPMAP_NEAREST": moderngl.NEAREST_MIPMAP_NEAREST}


@dataclass
class BufferMesh(Mesh):
    """A scene's <buffers> geometry: its vertex attributes are library buffers (vec4 floats per
    vertex) and its indices one (uint32), read where the GPU holds them (render/buffers.GPUData), so a
    compute pass or a script may fill them. Nothing of it is on the CPU."""

    buffers: dict[str, str] = field(default_factory=dict)  # attribute -> Lib::buffer
    index_buffer: str | None = None
    loc: Location | None = None


@dataclass
class SceneItem:
    mesh: Mesh
    model: np.ndarray  # scene transform · object transform
    material: str  # default-library material name


@dataclass
class Target:
    """A render target's framebuffer and its attachments by qualified texture name."""

    fbo: object
    size: tuple[int, int]
    colours: list[tuple[str, object, int, str]]  # (name, texture, components, dtype)
    depth: tuple[str, object] | None
    definition: m.RenderTargetDef | None

    @property
    def textures(self) -> set[int]:
        """ids of the GL textures this target writes (for hazard checks)."""
        return {id(c[1]) for c in self.colours} | ({id(self.depth[1])} if self.depth else set())


class Resources:
    def __init__(self, ctx, project: m.Project, materials: Materials, warn: Callable[[str, Location | None], None],
                 output_size: tuple[int, int], memory_limit: int | None = None, spent: int = 0):
        self.ctx = ctx
        # the memory budget: the output and render targets (checked up front) plus every texture,
        # image and vertex buffer, each checked before it is made
        self.memory_limit = memory_limit
        self.spent = spent
        self.output_size = output_size
        self.project = project
        self.materials = materials
        self.warn = warn  # reports once, however often it is called
        self.programs: dict[str, object] = {}
        self.textures: dict[str, object] = {}
        self.targets: dict[str, Target] = {}
        self.scene_items: dict[str, list[SceneItem]] = {}
        self.vbos: dict[int, tuple[dict, object | None]] = {}
        self.vaos: dict[tuple[int, int], object] = {}
        self.samplers: dict[tuple, object] = {}
        self.max_texture = int(ctx.info["GL_MAX_TEXTURE_SIZE"])
        self.files_read: list[str] = []  # shaders and their includes, images, models: for capture hashes
        self.max_3d = int(ctx.info.get("GL_MAX_3D_TEXTURE_SIZE", 256))
        self.max_layers = int(ctx.info.get("GL_MAX_ARRAY_TEXTURE_LAYERS", 256))
        # targets a pass draws through an explicit viewport: the viewport's size (Runtime sets it)
        self.resized: dict[str, tuple[int, int]] = {}
        self.absent_textures: set[int] = set()  # a model's missing texture: bound neutral, not in TEXTURE_COUNT
        self.mipmapped: set[int] = set()  # ids of the textures made with a mip chain (valueof TEXTURE LEVELS)
        self._quad: SceneItem | None = None
        self.gpu_buffer: Callable | None = None  # GPUData.buffer: the library buffers <buffers> geometry reads
        self.glsl_compat = False  # --glsl-compat: glslcompat's rewrites before compiling

    # ---------------------------------------------------------------- programs
    def program(self, shader_name: str, origin: Location | None, compute: bool = False):
        """The linked program of a shader: a draw program, or with `compute` a compute shader (a
        shader with cs= runs only in compute passes, and a compute pass runs only such a shader)."""
        sdef = self.project.shader(shader_name)
        if sdef is None:
            raise ShaderError(f"shader '{shader_name}' is not defined", origin)
        if ("cs" in sdef.stages) != compute:
            raise ShaderError(f"shader '{shader_name}' is a compute shader (cs=): it runs in compute passes "
                              "(class=\"compute\"), not in drawing passes" if not compute else
                              f"shader '{shader_name}' has no cs= stage: a compute pass needs a compute shader", origin)
        prog = self.programs.get(shader_name)
        if prog is not None:
            return prog
        for stage in ("ts", "ms"):
            if stage in sdef.stages:
                raise ShaderError(f"shader '{shader_name}' has a {stage} stage, which nauscat cannot run", sdef.loc)
        sources = {stage: glsl.expand(paths, sdef.loc, self.project.access) for stage, paths in sdef.stages.items()}
        if self.glsl_compat:  # opt-in rewrites for NVIDIA-permissive shaders, each a located warning
            for note in glslcompat.apply(sources, glslcompat.driver_glsl(self.ctx.info)):
                self.warn(f"shader '{shader_name}': {note.message}", note.location)
        for stage, src in sources.items():
            for note in src.notes:
                self.warn(note.message, note.location)
            check_expansion(src.text, f"shader '{shader_name}' ({stage})", src.origin_of)
            self.files_read += [f for f in src.files if f not in self.files_read]
        try:
            if compute:
                prog = self.ctx.compute_shader(sources["cs"].text)
            else:
                prog = self.ctx.program(**{STAGE_KEYWORDS[s]: src.text for s, src in sources.items()})
        except moderngl.Error as exc:  # it carries the driver's log
            raise glsl.compile_error(str(exc), sources, sdef.loc) from None
        self.programs[shader_name] = prog
        return prog

    # ---------------------------------------------------------------- textures and targets
    def texture(self, qname: str, origin: Location | None):
        tex = self.textures.get(qname)
        if tex is not None:
            return tex
        owner = self.project.attachment_owner(qname)
        if owner is not None:
            self.target(f"{qname.partition('::')[0]}::{owner[0].name}")
            return self.textures[qname]
        tdef = self.materials.texture(qname)
        if tdef is None:
            raise LoadError(f"texture '{qname}' is not defined", origin)
        if tdef.faces:
            tex = textures.cube_texture(self, tdef)
        elif tdef.filename:
            tex = textures.image_texture(self, tdef)
        else:
            tex = textures.empty_texture(self, tdef)
        self.textures[qname] = tex
        return tex

    def texture_format(self, qname: str) -> str:
        """The Nau3D internal format of a texture or attachment (a texture read from an image file is
        RGBA, 8 bits a channel)."""
        owner = self.project.attachment_owner(qname)
        if owner is not None:
            return owner[1].internal_format
        tdef = self.materials.texture(qname)
        if tdef is None or tdef.filename:
            return "RGBA"
        return tdef.values["INTERNAL_FORMAT"]

    def read_model(self, path: str, what: str, loc: Location | None) -> bytes:
        """A model file or an MTL it names: through the project's access rule, bounded by the
        memory that is left (its text becomes arrays about as large)."""
        access = self.project.access
        left = None if self.memory_limit is None else max(0, self.memory_limit - self.spent)
        data = access.read(path, f"{what} file", loc, limit=left)
        self.files_read.append(path)
        return data

    def spend(self, nbytes: int, what: str, loc: Location | None) -> None:
        """Count an allocation against the memory limit before it is made."""
        if self.memory_limit is not None and self.spent + nbytes > self.memory_limit:
            raise LoadError(f"{what} needs {nbytes / 2 ** 20:.1f} MiB, which with the {self.spent / 2 ** 20:.1f} MiB "
                            f"already allocated is over the {self.memory_limit / 2 ** 20:.0f} MiB limit (set "
                            "NAUSCAT_MAX_MEMORY, in bytes, to allow more); nothing was allocated", loc)
        self.spent += nbytes

    def room(self, nbytes: int, what: str, loc: Location | None) -> None:
        """Refuse CPU-side arrays (a model's or a terrain's vertices, built before their buffers are
        counted by `spend`) that would not fit the memory that is left."""
        if self.memory_limit is not None and self.spent + nbytes > self.memory_limit:
            raise LoadError(f"{what} need {nbytes / 2 ** 20:.1f} MiB, which with the {self.spent / 2 ** 20:.1f} MiB "
                            f"already allocated is over the {self.memory_limit / 2 ** 20:.0f} MiB limit (set "
                            "NAUSCAT_MAX_MEMORY, in bytes, to allow more); nothing was built", loc)

    def check_size(self, w: int, h: int, loc: Location | None) -> None:
        if w > self.max_texture or h > self.max_texture or w <= 0 or h <= 0:
            raise LoadError(f"size {w}x{h} is beyond what this OpenGL allows (1..{self.max_texture} per side)", loc)

    def target(self, rt_qname: str) -> Target:
        tgt = self.targets.get(rt_qname)
        if tgt is not None:
            return tgt
        rt = self.project.render_target(rt_qname)
        if rt is None:
            raise LoadError(f"render target '{rt_qname}' is not defined")
        w, h = self.resized.get(rt_qname) or (self.output_size if rt.follows_output else rt.size)
        self.check_size(w, h, rt.loc)
        if rt.values["LAYERS"] > 1:
            colours, depth, fbo = textures.layered_target(self, rt, w, h)
            tgt = self.targets[rt_qname] = Target(fbo, (w, h), colours, depth, rt)
            return tgt
        colours = []
        for att in rt.colors:
            comps, dtype = colour_format(att.internal_format)
            tex = self.ctx.texture((w, h), comps, dtype=dtype)
            self.textures[att.name] = tex
            colours.append((att.name, tex, comps, dtype))
        depth = None
        if rt.depth is not None:
            if rt.depth.internal_format == "DEPTH32F_STENCIL8":
                self.warn("DEPTH32F_STENCIL8 is made as a 24-bit depth texture without stencil", rt.depth.loc)
            dtex = self.ctx.depth_texture((w, h))
            depth_as_luminance(self.ctx, dtex)  # (d, d, d, 1) as in Nau3D's compatibility profile
            self.textures[rt.depth.name] = dtex
            depth = (rt.depth.name, dtex)
        try:
            fbo = self.ctx.framebuffer(color_attachments=[c[1] for c in colours],
                                       depth_attachment=depth[1] if depth else None)
        except moderngl.Error as exc:
            raise GLError(f"render target '{rt_qname}' is incomplete: {exc}", rt.loc) from None
        tgt = Target(fbo, (w, h), colours, depth, rt)
        self.targets[rt_qname] = tgt
        return tgt

    def sampler(self, settings: dict, mipmapped: bool = False):
        """A sampler for a material's texture binding. As Nau3D's GLTextureSampler, the MIN_FILTER a
        binding does not set is LINEAR_MIPMAP_LINEAR for a texture with a mip chain, LINEAR otherwise."""
        if mipmapped and "MIN_FILTER" not in settings:
            settings = {**settings, "MIN_FILTER": "LINEAR_MIPMAP_LINEAR"}
        key = tuple(sorted(settings.items()))
        smp = self.samplers.get(key)
        if smp is not None:
            return smp
        smp = self.ctx.sampler(
            repeat_x=WRAP[settings.get("WRAP_S", "REPEAT")], repeat_y=WRAP[settings.get("WRAP_T", "REPEAT")],
            repeat_z=WRAP[settings.get("WRAP_R", "REPEAT")],
            filter=(FILTERS[settings.get("MIN_FILTER", "LINEAR")], FILTERS[settings.get("MAG_FILTER", "LINEAR")]))
        if settings.get("COMPARE_MODE") == "COMPARE_REF_TO_TEXTURE":
            smp.compare_func = COMPARE[settings.get("COMPARE_FUNC", "LEQUAL")]
        if "BORDER_COLOR" in settings or "CLAMP_TO_BORDER" in (settings.get("WRAP_S"), settings.get("WRAP_T")):
            smp.border_color = tuple(settings.get("BORDER_COLOR", (0.0, 0.0, 0.0, 0.0)))
        self.samplers[key] = smp
        return smp

    # ---------------------------------------------------------------- geometry
    def scene(self, name: str) -> list[SceneItem]:
        items = self.scene_items.get(name)
        if items is not None:
            return items
        scene = self.project.scenes.get(name)
        if scene is None and name in self.project.cameras:
            items = [SceneItem(self.frustum(self.project.cameras[name]), np.eye(4), "__Light Grey")]
            self.scene_items[name] = items
            return items
        if scene is None:
            raise LoadError(f"scene '{name}' is not defined")
        scene_matrix = model_matrix(scene.values)
        items = []
        for g in scene.geometries:
            try:
                if g.kind == "SPHERE":
                    mesh = sphere(g.values["SLICES"], g.values["STACKS"], material=g.material)
                elif g.kind == "GRID":
                    mesh = grid(g.values["DIVISIONS"], g.values["LENGTH"], material=g.material)
                elif g.kind == "BOX":
                    mesh = box(material=g.material)
                elif g.kind == "SQUARE":
                    mesh = square(material=g.material)
                else:
                    mesh = axis()
                    mesh.material = g.material
            except ValueError as exc:
                raise LoadError(str(exc), g.loc) from None
            items.append(SceneItem(mesh, scene_matrix @ model_matrix(g.values), g.material))
        for t in scene.terrains:
            items.append(SceneItem(self.terrain(t), scene_matrix @ model_matrix(t.values), t.material))
        for b in scene.buffers:
            items.append(SceneItem(BufferMesh(b.name, b.material, b.primitive, buffers=b.attributes,
                                              index_buffer=b.index, loc=b.loc), scene_matrix, b.material))
        meshes: list[Mesh] = []
        swap = "SWAP_YZ" in scene.params
        for f in scene.files:
            warnings: list[str] = []
            file_meshes, materials = load_model(
                f.path, lambda path, what, loc=f.loc: self.read_model(path, what, loc), swap_yz=swap,
                warnings=warnings, quotable=self.project.access.quotable,
                room=lambda nbytes, what, loc=f.loc: self.room(nbytes, what, loc))
            for w in warnings:
                self.warn(w, None)
            self.materials.mtl.update(materials)
            meshes += file_meshes
        if meshes and "UNITIZE" in scene.params:
            meshes = unitize_meshes(meshes)  # the whole scene together, as Nau3D's project loader does
        items += [SceneItem(mesh, scene_matrix, mesh.material) for mesh in meshes]
        if "USE_ADJACENCY" in scene.params:  # triangles with their neighbours, for adjacency geometry shaders
            items = [it if isinstance(it.mesh, BufferMesh) else SceneItem(with_adjacency(it.mesh), it.model, it.material)
                     for it in items]  # buffers hold what they hold (TRIANGLES_ADJACENCY indices, if so)
        self.scene_items[name] = items
        return items

    def terrain(self, t: m.TerrainDef) -> Mesh:
        """A <terrain>'s grid, from its height map's luminance (bottom image row first, as Nau3D reads
        it); its arrays are checked against the memory left before they are built."""
        data = textures.decode_image(self, t.height_map, "terrain height map", t.loc)
        h, w = data.shape[:2]
        self.room(terrain_bytes(w, h), f"the vertex arrays of terrain '{t.name}' ({w}x{h} vertices)", t.loc)
        try:
            return terrain_mesh(luminance(data), t.material, t.name)
        except ValueError as exc:
            raise LoadError(f"terrain '{t.name}': {exc}", t.loc) from None

    def frustum(self, camera: m.Camera) -> Mesh:
        """Every Nau3D camera is also a scene: its view frustum as lines (square aspect)."""
        from ...geometry.transforms import CameraMatrices

        mats = CameraMatrices(camera.values, 1.0)
        inv = np.linalg.inv(mats.projection_view)
        corners = np.array([[x, y, z, 1.0] for z in (-1, 1) for y in (-1, 1) for x in (-1, 1)]) @ inv.T
        corners = (corners / corners[:, 3:]).astype("f4")
        edges = [0, 1, 1, 3, 3, 2, 2, 0, 4, 5, 5, 7, 7, 6, 6, 4, 0, 4, 1, 5, 2, 6, 3, 7]
        normal = np.tile(np.array([0, 0, 1], "f4"), (8, 1))
        return Mesh(f"{camera.name} frustum", "__Light Grey", "LINES", {"position": corners, "normal": normal},
                    np.array(edges, dtype="u4"))

    def vao(self, mesh: Mesh, program):
        key = (id(mesh), id(program))
        vao = self.vaos.get(key)
        if vao is not None:
            return vao
        buffers, ibo = self.vbos.get(id(mesh), (None, None))
        if isinstance(mesh, BufferMesh):  # GPUData's buffers: it owns (and releases) them
            buffers = {name: self.gpu_buffer(q, mesh.loc) for name, q in mesh.buffers.items()}
            ibo = self.gpu_buffer(mesh.index_buffer, mesh.loc) if mesh.index_buffer else None
        elif buffers is None:
            nbytes = sum(arr.shape[0] * arr.shape[1] * 4 for arr in mesh.attributes.values())
            nbytes += 0 if mesh.indices is None else len(mesh.indices) * 4
            self.spend(nbytes, f"the vertex buffers of mesh '{mesh.name}'", None)
            buffers = {name: self.ctx.buffer(np.ascontiguousarray(arr, dtype="f4").tobytes())
                       for name, arr in mesh.attributes.items()}
            ibo = (self.ctx.buffer(np.ascontiguousarray(mesh.indices, dtype="u4").tobytes())
                   if mesh.indices is not None else None)
            self.vbos[id(mesh)] = (buffers, ibo)
        content = []
        for name in program:
            if not isinstance(program[name], moderngl.Attribute) or name.startswith("gl_"):
                continue  # (moderngl lists the built-ins gl_VertexID, gl_InstanceID among the inputs)
            if name not in buffers:
                self.warn(f"the shader reads vertex attribute '{name}', which mesh '{mesh.name}' does not have; "
                          f"available: {', '.join(buffers)}", None)
                continue
            fmt = "4f" if isinstance(mesh, BufferMesh) else f"{mesh.attributes[name].shape[1]}f"
            content.append((buffers[name], fmt, name))
        if not content and not isinstance(mesh, BufferMesh):
            raise ShaderError(f"the shader reads none of the mesh's vertex attributes ({', '.join(mesh.attributes)})")
        vao = self.ctx.vertex_array(program, content, index_buffer=ibo, index_element_size=4)
        if isinstance(mesh, BufferMesh):  # as many vertices as the position buffer holds (or indices)
            vao.vertices = ibo.size // 4 if ibo is not None else buffers["position"].size // 16
        self.vaos[key] = vao
        return vao

    KINDS = ("programs", "textures", "vaos", "vbos", "samplers", "targets")

    def counts(self) -> dict[str, int]:
        """How many GL objects of each kind are held (moderngl has no global counter: leak checks
        count what the runtime holds)."""
        return {kind: len(getattr(self, kind)) for kind in self.KINDS}

    def release(self) -> None:
        for group in (self.vaos.values(), self.programs.values(), self.samplers.values()):
            for obj in group:
                obj.release()
        for buffers, ibo in self.vbos.values():
            for b in buffers.values():
                b.release()
            if ibo is not None:
                ibo.release()
        for tgt in self.targets.values():
            tgt.fbo.release()
        for tex in self.textures.values():
            tex.release()
        self.vaos.clear(); self.programs.clear(); self.samplers.clear(); self.vbos.clear()
        self.targets.clear(); self.textures.clear(); self.scene_items.clear()
