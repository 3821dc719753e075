"""What a pass class executes with (nauscat.passes): its draw items, drawing them into the pass's
target, dispatching a compute program, the runtime's materials and its copies of cameras and
lights, the buffers' bytes. Nothing else of the runtime: `PassContext` is the whole of the contract.

The drawing itself is here too: bind the pass's render target or the output, set the viewport(s),
clear what the pass clears, then draw the items render/execution/draw.py builds."""
from __future__ import annotations

from typing import Any

import numpy as np

from ...errors import GLError, Location
from ...geometry import Mesh
from ...project import model as m
from ..gl.glstate import colour_mask, depth_clamp
from ..resources.store import SceneItem
from . import draw as drawing
from ...geometry.transforms import IDENTITY_MATRICES
from ..resources.uniforms import bind_program


class PassContext:
    """The services of one runtime, as pass classes see them (`execute(ctx, run)`)."""

    def __init__(self, rt):
        self._rt = rt
        self._items: dict[int, SceneItem] = {}  # identity-placed items of pass-made meshes, by mesh
        self._jobs: dict[int, tuple] = {}  # compute passes' programs and bindings, by run

    @property
    def project(self) -> m.Project:
        """The loaded project (read-only)."""
        return self._rt.project

    # ---------------------------------------------------------------- what a pass draws
    def scene_items(self, scene: str) -> list[SceneItem]:
        """The placed meshes of a scene (built on first use)."""
        return self._rt.resources.scene(scene)

    def item(self, mesh: Mesh, material: str) -> SceneItem:
        """A mesh the pass makes itself (the quad), drawn in place; one item per mesh, so one VAO per
        program."""
        item = self._items.get(id(mesh))
        if item is None:
            item = self._items[id(mesh)] = SceneItem(mesh, np.eye(4), material)
        return item

    def material(self, qname: str) -> m.MaterialDef | None:
        """A material as passes draw it: the project's or the runtime's own."""
        return self._rt.materials.get(qname)

    def object_material(self, p: m.Pass, name: str, maps: list[m.MaterialMap]) -> m.MaterialDef:
        """What an object of material `name` is drawn with in pass `p` (its maps and injections)."""
        return self._rt.materials.for_object(p, name, maps)

    def own_material(self, qname: str, make) -> m.MaterialDef:
        """The runtime's own material `qname`, made once by `make()` (never in the loaded project)."""
        own = self._rt.materials.own
        mat = own.get(qname)
        if mat is None:
            mat = own[qname] = make()
        return mat

    def camera_values(self, name: str) -> dict[str, Any]:
        """The runtime's copy of a camera's attributes (a pass may move its own camera)."""
        return self._rt.cameras[name].values

    def light_values(self, name: str) -> dict[str, Any]:
        return self._rt.lights[name].values

    def warn_once(self, message: str, loc: Location | None) -> None:
        self._rt.warn_once(message, loc)

    # ---------------------------------------------------------------- drawing
    def build_items(self, run) -> list:
        """The pass's draw items for the camera conditions that hold now (compiling their programs)."""
        return self._items_and_order(run)[0]

    def draw(self, run) -> None:
        """Bind the pass's target, clear, and draw its items."""
        rt = self._rt
        fbo, vp_values = self._begin(run)
        dc = rt.dc
        p = run.pass_
        if p.camera:
            dc.camera = rt.cameras[p.camera]
            dc.matrices = rt.views.matrices(dc.camera, vp_values["ABSOLUTE_RATIO"])
        else:
            dc.camera = None
            dc.matrices = IDENTITY_MATRICES
        items, by_distance = self._items_and_order(run)
        if by_distance and dc.camera is not None:
            items = drawing.depth_sorted(items, dc.matrices.position[:3])
        depth_clamp(rt.ctx, bool(run.values["DEPTH_CLAMPING"]))
        # <scenes instances=N> or the pass attribute INSTANCE_COUNT (which a script may change)
        drawing.draw(rt, fbo, items, run.values, max(1, run.values["INSTANCE_COUNT"] or p.instances))
        if run.values["DEPTH_CLAMPING"]:
            depth_clamp(rt.ctx, False)
        if rt.states.viewports:
            rt.states.viewports = None
            fbo.viewport = fbo.viewport  # one viewport again (glViewport sets them all)
        fbo.depth_mask = True
        colour_mask(fbo, (True,) * 4)

    def _items_and_order(self, run) -> tuple[list, bool]:
        """The draw items (built on first use) and whether some are drawn in order of distance."""
        switch = self._rt.views.conditions(run.pass_) if run.conditional else ()
        items = run.items.get(switch)
        if items is None:
            maps = [mp for mp, on in zip(run.pass_.material_maps, switch or (True,) * len(run.pass_.material_maps))
                    if on]
            items = run.items[switch] = drawing.build_items(self._rt, run.cls.sources(self, run, maps))
            run.by_distance[switch] = drawing.needs_sorting(items)
        return items, run.by_distance[switch]

    def _begin(self, run):
        """Bind the pass's target (or the output), set its viewport, clear what it clears, and set
        the draw context's pass, viewport, lights and target. Returns (framebuffer, viewport)."""
        rt = self._rt
        ctx, values = rt.ctx, run.values
        if run.target is not None:
            fbo = run.target.fbo
            w, h = run.target.size
            clear_colour = run.target.definition.values["CLEAR_VALUES"]
            vp_values = {"ORIGIN": (0.0, 0.0), "SIZE": (float(w), float(h)), "ABSOLUTE_ORIGIN": (0.0, 0.0),
                         "ABSOLUTE_SIZE": (float(w), float(h)), "RATIO": 0.0, "ABSOLUTE_RATIO": w / h,
                         "FULL": True, "CLEAR_COLOR": clear_colour}
        else:
            fbo = rt.output
            vp_values = rt.views.viewport_values(m.pass_viewport(run.pass_, rt.cameras))
            clear_colour = vp_values["CLEAR_COLOR"]
        ox, oy = vp_values["ABSOLUTE_ORIGIN"]
        vw, vh = vp_values["ABSOLUTE_SIZE"]
        viewport = (int(ox), int(oy), int(vw), int(vh))
        if run.target is not None and rt.sampled & run.target.textures:
            # this pass renders into a texture sampled since the last barrier (ping-pong, feedback
            # across frames): order the two, or llvmpipe can lose blended writes (seen on Mesa 22.3)
            ctx.memory_barrier()
            rt.sampled.clear()
        fbo.use()
        fbo.viewport = viewport
        rects = self._viewport_rects(run) if run.pass_.viewports else [viewport]
        self._clear(run, fbo, rects, clear_colour)
        rt.states.viewports = rects if len(rects) > 1 else None
        if rt.states.viewports and not rt.states.extras.viewports(rects):
            raise GLError("this OpenGL has no glViewportIndexedf: a pass with several viewports cannot draw",
                          run.pass_.loc)
        dc = rt.dc
        dc.pass_ = run.pass_
        dc.pass_values = values
        dc.viewport = vp_values
        dc.lights = [rt.lights[n] for n in run.pass_.lights]
        dc.render_target = run.target.definition if run.target else None
        return fbo, vp_values

    @staticmethod
    def _clear(run, fbo, rects, clear_colour) -> None:
        values = run.values
        colour_clear, depth_clear = values["COLOR_CLEAR"], values["DEPTH_CLEAR"]
        if run.target is not None and run.target.depth is None:
            depth_clear = False  # nothing to clear
        if colour_clear or depth_clear:
            # glClear honours the write masks: mask out what this pass does not clear
            colour_mask(fbo, (bool(colour_clear),) * 4)
            fbo.depth_mask = bool(depth_clear)
            fbo.use()  # moderngl applies write masks when the framebuffer is bound
            for rect in rects:  # several viewports: each is cleared, with the first one's colour
                fbo.clear(*clear_colour, depth=values["DEPTH_CLEAR_VALUE"], viewport=rect)

    def _viewport_rects(self, run) -> list[tuple[int, int, int, int]]:
        """The pixel rectangles of a pass's several viewports (gl_ViewportIndex 0, 1, ...): relative
        sizes are fractions of the output, or of the pass's render target."""
        rt = self._rt
        p = run.pass_
        limit = int(rt.ctx.info.get("GL_MAX_VIEWPORTS", 16) or 16)
        if len(p.viewports) > limit:
            raise GLError(f"pass '{p.full_name}' has {len(p.viewports)} viewports; this OpenGL allows {limit}", p.loc)
        size = run.target.size if run.target is not None else rt.size
        rects = []
        for name in p.viewports:
            vp = rt.views.viewport_values(name, size)
            (ox, oy), (w, h) = vp["ABSOLUTE_ORIGIN"], vp["ABSOLUTE_SIZE"]
            rects.append((int(ox), int(oy), int(w), int(h)))
        return rects

    # ---------------------------------------------------------------- compute
    @property
    def max_work_groups(self) -> tuple[int, int, int]:
        """This OpenGL's GL_MAX_COMPUTE_WORK_GROUP_COUNT per axis."""
        return self._rt.gpu.max_groups

    def read_buffer(self, qname: str, offset: int, size: int, origin: Location | None) -> bytes:
        """`size` bytes of a buffer from `offset` (after the writes before them are made visible)."""
        return self._rt.gpu.read_bytes(qname, offset, size, origin)

    def compute_job(self, run, material: str) -> tuple:
        """(material, compute program, uniform bindings, textures, image/buffer/block bindings) of a
        compute pass running `material`, built once (compiling its shader)."""
        job = self._jobs.get(id(run))
        if job is None:
            rt = self._rt
            mat = rt.materials.get(material)
            prog = rt.resources.program(mat.shader, mat.loc, compute=True)
            textures = []
            for tb in mat.textures:
                tex = rt.resources.texture(tb.texture, tb.loc)
                textures.append((tb.unit, tex, rt.resources.sampler(tb.sampler, id(tex) in rt.resources.mipmapped)))
            job = self._jobs[id(run)] = (mat, prog, bind_program(prog, mat, rt), textures, rt.gpu.item(prog, mat))
        return job

    def dispatch(self, run, material: str, counts: tuple[int, int, int]) -> None:
        """Bind `material` (program, uniforms, textures, images, buffers, blocks) and run its compute
        shader over `counts` work groups (none when a count is 0)."""
        rt = self._rt
        p = run.pass_
        mat, prog, bindings, textures, extra = self.compute_job(run, material)
        dc = rt.dc
        dc.pass_, dc.pass_values, dc.material = p, run.values, mat
        dc.viewport = rt.views.viewport_values(None)
        dc.camera = rt.cameras[p.camera] if p.camera else None
        dc.matrices = rt.views.camera_matrices(p.camera, dc.viewport) if p.camera else IDENTITY_MATRICES
        dc.lights = [rt.lights[n] for n in p.lights]
        dc.render_target = None
        dc.model, dc.model_normal = np.eye(4), np.eye(3)
        written = rt.uniform_bytes
        for b in bindings:
            data = b.bytes_for(dc)
            if written.get(b.uniform_key) != data:
                b.uniform.write(data)
                written[b.uniform_key] = data
        for unit, tex, smp in textures:
            tex.use(location=unit)
            smp.use(location=unit)
        rt.sampled.update(id(t) for _u, t, _s in textures)
        if extra is not None:
            extra.bind(dc)
        if all(counts):
            prog.run(*counts)
        rt.gpu.dirty = True
        for unit, _tex, smp in textures:
            smp.clear(location=unit)
