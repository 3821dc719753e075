"""GL objects made from the model, created lazily (only what live passes use) and cached."""
from __future__ import annotations

import os
from dataclasses import dataclass

import numpy as np

from ..errors import Diagnostic, GLError, LoadError, Location, ShaderError
from ..geometry import Mesh, box, grid, load_obj, sphere, square, axis, unitize_meshes
from ..project import model as m
from . import shaders as glsl
from .formats import colour_format
from .transforms import model_matrix

STAGE_KEYWORDS = {"vs": "vertex_shader", "ps": "fragment_shader", "gs": "geometry_shader",
                  "tc": "tess_control_shader", "te": "tess_evaluation_shader"}
ATTRIBUTE_FORMATS = {"position": "4f", "normal": "3f", "texCoord0": "2f", "texCoord1": "2f", "tangent": "4f",
                     "bitangent": "4f", "color": "4f"}
WRAP = {"REPEAT": True, "CLAMP_TO_EDGE": False, "CLAMP_TO_BORDER": False, "MIRRORED_REPEAT": True}
COMPARE = {"LEQUAL": "<=", "GEQUAL": ">=", "LESS": "<", "GREATER": ">", "EQUAL": "==", "NOTEQUAL": "!=",
           "ALWAYS": "1", "NEVER": "0"}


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
    def __init__(self, ctx, project: m.Project, diagnostics: list[Diagnostic], output_size: tuple[int, int]):
        self.ctx = ctx
        self.output_size = output_size
        self.project = project
        self.diag = diagnostics
        self.programs: dict[str, object] = {}
        self.textures: dict[str, object] = {}
        self.targets: dict[str, Target] = {}
        self.scene_items: dict[str, list[SceneItem]] = {}
        self.vbos: dict[int, tuple[dict, object | None]] = {}
        self.vaos: dict[tuple[int, int], object] = {}
        self.samplers: dict[tuple, object] = {}
        self.obj_materials: dict[str, object] = {}  # MTL materials of loaded models, by name
        self.max_texture = ctx.info.get("GL_MAX_TEXTURE_SIZE", 16384)

    def warn(self, message: str, loc: Location | None = None) -> None:
        if not any(d.message == message for d in self.diag):
            self.diag.append(Diagnostic("warning", message, loc))

    # ---------------------------------------------------------------- programs
    def program(self, shader_name: str, origin: Location | None):
        prog = self.programs.get(shader_name)
        if prog is not None:
            return prog
        sdef = self.project.shader(shader_name)
        if sdef is None:
            raise ShaderError(f"shader '{shader_name}' is not defined", origin)
        for stage in ("cs", "ts", "ms"):
            if stage in sdef.stages:
                raise ShaderError(f"shader '{shader_name}' has a {stage} stage, which nauscat cannot run", sdef.loc)
        sources = {stage: glsl.expand(paths, sdef.loc) for stage, paths in sdef.stages.items()}
        kwargs = {STAGE_KEYWORDS[s]: src.text for s, src in sources.items()}
        try:
            prog = self.ctx.program(**kwargs)
        except Exception as exc:  # moderngl.Error carries the driver's log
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
        tdef = self.project.texture(qname)
        if tdef is None:
            raise LoadError(f"texture '{qname}' is not defined", origin)
        if tdef.filename:
            tex = self.image_texture(tdef.filename, tdef.mipmap, tdef.loc)
        else:
            comps, dtype = colour_format(tdef.values["INTERNAL_FORMAT"])
            w, h = tdef.values["WIDTH"], tdef.values["HEIGHT"]
            self.check_size(w, h, tdef.loc)
            tex = self.ctx.texture((w, h), comps, dtype=dtype)
        self.textures[qname] = tex
        return tex

    def image_texture(self, path: str, mipmap: bool, loc: Location | None):
        from PIL import Image, UnidentifiedImageError

        if not os.path.exists(path):
            raise LoadError(f"texture image not found: {path}", loc)
        try:
            with Image.open(path) as img:
                img = img.convert("RGBA")
                self.check_size(img.width, img.height, loc)
                data = np.asarray(img)[::-1].copy()  # GL's first row is the bottom one
        except (UnidentifiedImageError, OSError, ValueError) as exc:
            raise LoadError(f"cannot read texture image {path}: {exc}", loc) from None
        tex = self.ctx.texture((data.shape[1], data.shape[0]), 4, data.tobytes())
        if mipmap:
            tex.build_mipmaps()
        return tex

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
        w, h = self.output_size if rt.follows_output else rt.size
        self.check_size(w, h, rt.loc)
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
            self.textures[rt.depth.name] = dtex
            depth = (rt.depth.name, dtex)
        try:
            fbo = self.ctx.framebuffer(color_attachments=[c[1] for c in colours],
                                       depth_attachment=depth[1] if depth else None)
        except Exception as exc:
            raise GLError(f"render target '{rt_qname}' is incomplete: {exc}", rt.loc) from None
        tgt = Target(fbo, (w, h), colours, depth, rt)
        self.targets[rt_qname] = tgt
        return tgt

    def sampler(self, settings: dict):
        key = tuple(sorted(settings.items()))
        smp = self.samplers.get(key)
        if smp is not None:
            return smp
        import moderngl

        filters = {"NEAREST": moderngl.NEAREST, "LINEAR": moderngl.LINEAR,
                   "LINEAR_MIPMAP_LINEAR": moderngl.LINEAR_MIPMAP_LINEAR,
                   "LINEAR_MIPMAP_NEAREST": moderngl.LINEAR_MIPMAP_NEAREST,
                   "NEAREST_MIPMAP_LINEAR": moderngl.NEAREST_MIPMAP_LINEAR,
                   "NEAREST_MIPMAP_NEAREST": moderngl.NEAREST_MIPMAP_NEAREST}
        smp = self.ctx.sampler(
            repeat_x=WRAP[settings.get("WRAP_S", "REPEAT")], repeat_y=WRAP[settings.get("WRAP_T", "REPEAT")],
            repeat_z=WRAP[settings.get("WRAP_R", "REPEAT")],
            filter=(filters[settings.get("MIN_FILTER", "LINEAR")], filters[settings.get("MAG_FILTER", "LINEAR")]))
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
        meshes: list[Mesh] = []
        for f in scene.files:
            warnings: list[str] = []
            file_meshes, materials = load_obj(f.path, unitize=False, warnings=warnings)
            for w in warnings:
                self.warn(w)
            self.obj_materials.update(materials)
            meshes += file_meshes
        if meshes and "UNITIZE" in scene.params:
            meshes = unitize_meshes(meshes)  # the whole scene together, as Nau3D's project loader does
        items += [SceneItem(mesh, scene_matrix, mesh.material) for mesh in meshes]
        self.scene_items[name] = items
        return items

    def frustum(self, camera: m.Camera) -> Mesh:
        """Every Nau3D camera is also a scene: its view frustum as lines (square aspect)."""
        from .transforms import CameraMatrices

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
        if buffers is None:
            buffers = {name: self.ctx.buffer(np.ascontiguousarray(arr, dtype="f4").tobytes())
                       for name, arr in mesh.attributes.items()}
            ibo = (self.ctx.buffer(np.ascontiguousarray(mesh.indices, dtype="u4").tobytes())
                   if mesh.indices is not None else None)
            self.vbos[id(mesh)] = (buffers, ibo)
        content = []
        for name in program:
            member = program[name]
            if type(member).__name__ != "Attribute":
                continue
            if name not in buffers:
                self.warn(f"the shader reads vertex attribute '{name}', which mesh '{mesh.name}' does not have; "
                          f"available: {', '.join(mesh.attributes)}")
                continue
            fmt = f"{mesh.attributes[name].shape[1]}f"
            content.append((buffers[name], fmt, name))
        if not content:
            raise ShaderError(f"the shader reads none of the mesh's vertex attributes ({', '.join(mesh.attributes)})")
        vao = self.ctx.vertex_array(program, content, index_buffer=ibo, index_element_size=4)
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
