"""Runs a project's active pipeline, frame by frame, on a moderngl context.

The frame loop and the run modes live here; the rest of a frame is other modules' job: each live
pass (see project.plan) is executed by its class (nauscat.passes), which draws through `draw_pass`:
bind the pass's render target or the output, set the viewport, clear, then draw the items
render/draw.py builds (materials from render/materials.py, uniforms from render/uniforms.py, GL
objects from render/resources.py, state from render/glstate.py). Reading back is render/readback.py,
the window's controls render/window.py, the memory budget render/budget.py.

The loaded project is never written: cameras, lights, the RENDERER attributes, every pass's
attributes and the runtime's own materials are copies that scripts and the window change."""
from __future__ import annotations

import math
import os
import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ...passes import PassClass
from ...project import classes
from ...errors import Diagnostic, GLError, LoadError, Location, NauscatError
from ...limits import MAX_SIDE, memory_limit, side_in_range
from ...project import model as m
from ...project.plan import OUTPUT, Plan, make_plan
from . import draw as drawing
from ..gl import readback
from .budget import check_budget
from ..gl.glstate import StateCache, colour_mask, depth_clamp
from ..resources import textures
from .materials import Materials
from ..resources.store import Resources, Target
from .transforms import IDENTITY_MATRICES, CameraMatrices
from .uniforms import DrawContext


@dataclass
class PipelineRun:
    """One pipeline as the runtime runs it: its plan, its live passes, its own frame counter (run
    modes and preScripts count from the pipeline's first frame) and whether it has ended."""

    pipeline: m.Pipeline
    plan: Plan
    runs: list["PassRun"] = field(default_factory=list)
    frame: int = 0
    ended: bool = False
    started: bool = False  # its preScript has run


@dataclass
class PassRun:
    """A live pass ready to draw: its class, its attributes (the runtime's copy), its target, and
    draw items built on first use — one list per state of the pass's camera conditions (the
    space/atmosphere switch)."""

    pass_: m.Pass
    cls: PassClass
    values: dict[str, Any]
    target: Target | None
    items: dict[tuple, list] = field(default_factory=dict)
    by_distance: dict[tuple, bool] = field(default_factory=dict)  # whether ORDER_TYPE sorts the list
    conditional: bool = False


def check_consent(project: m.Project, allow_scripts: bool) -> None:
    """A project's scripts are code: they run only when the user says so."""
    scripts = m.project_scripts(project)
    if scripts and not allow_scripts:
        names = ", ".join(dict.fromkeys(f"{os.path.basename(s.path)}:{s.function}" for s in scripts))
        raise LoadError(f"this project runs scripts ({names}): they are code, and run only with --allow-scripts "
                        "(Runtime(..., allow_scripts=True) in Python)", scripts[0].loc)


class Runtime:
    """`Runtime(project, size=(w, h))` then `.render(frames)` and `.read(name)`.

    `keep` names extra render-target attachments to compute even if the output does not need them
    (so they can be read); `backend` is "egl" (headless) or "window" (glfw). A project with
    `<pipelines mode="RUN_ALL">` runs its pipelines in turn, from the active one on, each for its
    frameCount frames (or until its testScript says false), as Nau3D does; naming `pipeline` runs that
    one only. After the last pipeline ends, `finished` is true and frames draw nothing more."""

    def __init__(self, project: m.Project, size: tuple[int, int] | None = None, backend: str = "egl",
                 pipeline: str | None = None, keep: tuple[str, ...] = (), ctx=None, max_memory: int | None = None,
                 allow_scripts: bool = False):
        self.project = project
        check_consent(project, allow_scripts)
        self.size = tuple(size) if size else (project.width, project.height)
        if not side_in_range(*self.size):
            raise LoadError(f"output size {self.size[0]}x{self.size[1]} is out of range: each side must be in "
                            f"[1, {MAX_SIDE}]")
        self.window = None
        self.ctx = None
        self.resources = None
        self.owns_context = ctx is None
        names = [pipeline or project.active_pipeline]
        # RUN_ALL (Nau3D's renderManager): from the active pipeline on, each for its frameCount frames or
        # until its testScript says no; naming a pipeline runs that one as RUN_DEFAULT does
        self.run_all = pipeline is None and project.pipeline_mode == "RUN_ALL"
        if self.run_all:
            order = [pl.name for pl in project.pipelines]
            names = order[order.index(names[0]):]
        self.sequence = [PipelineRun(project.get_pipeline(n), make_plan(project, n, keep)) for n in names]
        self.current = 0
        self.finished = False
        self.diagnostics: list[Diagnostic] = [d for pr in self.sequence for d in pr.plan.diagnostics]
        self._seen: set[str] = {d.message for d in self.diagnostics}
        self.ctx = ctx if ctx is not None else self._make_context(backend)
        try:
            self._budget = (max(check_budget(project, pr.plan, self.size, self.ctx.info, max_memory)
                                for pr in self.sequence), memory_limit(max_memory))
            self._setup()
        except BaseException:
            self.release()
            raise

    def _make_context(self, backend: str):
        if backend == "egl":
            from ..gl.context import create_standalone

            return create_standalone()
        if backend == "window":
            from ..gl.context import Window

            self.window = Window(self.size[0], self.size[1], f"nauscat - {self.project.name}")
            return self.window.ctx
        raise GLError(f"unknown backend '{backend}'; valid: egl, window")

    def _setup(self) -> None:
        project = self.project
        self.materials = Materials(project)
        spent, limit = self._budget
        self.resources = Resources(self.ctx, project, self.materials, self.warn_once, self.size, limit, spent)
        from ..resources.buffers import GPUData

        self.gpu = GPUData(self)  # buffers, image textures, uniform blocks, compute, barriers
        self.resources.gpu_buffer = self.gpu.buffer  # what a scene's <buffers> geometry draws from
        self.states = StateCache(self.ctx)
        self.frame = 0
        self.start_time = time.perf_counter()
        # the runtime's copies: scripts and the window's orbit change these, never the model
        self.cameras = {n: m.Camera(c.name, c.type_name, dict(c.values), c.loc, list(c.explicit))
                        for n, c in project.cameras.items()}
        self.lights = {n: m.Light(l.name, l.type_name, dict(l.values), l.loc, list(l.explicit))
                       for n, l in project.lights.items()}
        self.renderer_values = dict(project.registry["RENDERER"].defaults())
        self.renderer_values.update(project.user_values.get("RENDERER", {}))
        self.pass_values = {p.full_name: dict(p.values) for pl in project.pipelines for p in pl.passes}
        self.viewports = {n: dict(vp.values) for n, vp in project.viewports.items()}
        self.dc = DrawContext()
        self.dc.runtime = self
        self.output = self._make_output()
        self.uniform_bytes: dict[int, bytes] = {}
        self.sampled: set[int] = set()  # ids of textures sampled since the last memory barrier
        self._matrix_cache: dict[str, tuple] = {}
        self._script_host = None
        self._notes = 0
        self._last_pass: m.Pass | None = None
        self.frame_time: float | None = None  # seconds per frame for TIMER and animation; None: the wall clock
        self.animator = None
        if project.animation is not None:
            from ..scripting.animation import Animator

            self.animator = Animator(self, project.animation)
        if m.project_scripts(project):  # every script file runs its top level now, before the first frame
            self._scripts()
        for pr in self.sequence:
            for pp in pr.plan.live:
                p = pp.pass_
                target = self.resources.target(p.render_target) if p.render_target else None
                pr.runs.append(PassRun(p, classes.get(p.pass_class), self.pass_values[p.full_name], target,
                                       conditional=any(mp.condition for mp in p.material_maps)))

    @property
    def plan(self) -> Plan:
        """The plan of the pipeline running now (the last one, once all have ended)."""
        return self.sequence[min(self.current, len(self.sequence) - 1)].plan

    @property
    def runs(self) -> list[PassRun]:
        """The live passes of the pipeline running now."""
        return self.sequence[min(self.current, len(self.sequence) - 1)].runs

    def warn_once(self, message: str, loc: Location | None) -> None:
        if message not in self._seen:
            self._seen.add(message)
            self.diagnostics.append(Diagnostic("warning", message, loc))

    # ------------------------------------------------------------------ output
    def _make_output(self):
        if self.window is not None:
            return self.ctx.detect_framebuffer()
        colour = self.ctx.texture(self.size, 4)
        depth = self.ctx.depth_texture(self.size)
        self._output_textures = (colour, depth)
        return self.ctx.framebuffer(color_attachments=[colour], depth_attachment=depth)

    # ------------------------------------------------------------------ frames
    def prepare(self) -> "Runtime":
        """Build every live pass's draw items now (compiling its programs), so that the first
        frame's timings measure drawing, not shader compilation."""
        for pr in self.sequence:
            for run in pr.runs:
                run.cls.prepare(self, run)
        return self

    def render(self, frames: int = 1, observer=None) -> "Runtime":
        """Render `frames` frames. `observer(pass_, seconds)` is called after every pass that runs
        in the last frame; each such pass is then timed alone (ctx.finish() around it)."""
        for i in range(frames):
            self.render_frame(observer if i == frames - 1 else None)
        return self

    def render_frame(self, observer=None) -> None:
        ctx = self.ctx
        self.gpu.begin_frame()
        if self.animator is not None:
            self.animator.step(self.elapsed_seconds())  # Nau3D's FRAME_BEGIN: sensors, interpolators, routes
        pr = self._pipeline_now()
        if pr is not None:
            for run in pr.runs:
                if not self._runs_this_frame(run.pass_, pr.frame):
                    continue
                if observer is None:
                    self._run_pass(run)
                    continue
                ctx.finish()
                start = time.perf_counter()
                self._run_pass(run)
                ctx.finish()
                observer(run.pass_, time.perf_counter() - start)
            err = ctx.error
            if err != "GL_NO_ERROR":
                raise GLError(f"OpenGL reported {err} during frame {self.frame}")
            pr.frame += 1
            if self.run_all and pr.pipeline.frame_count and pr.frame >= pr.pipeline.frame_count:
                self._end_pipeline(pr)
        self.frame += 1
        self.renderer_values["FRAME_COUNT"] = self.frame_count

    @property
    def frame_count(self) -> int:
        """RENDERER FRAME_COUNT: the frames of the pipeline running now (Nau3D sets it back to 0 when
        RUN_ALL moves on), so run modes, preScripts and shaders count from the pipeline's first frame."""
        return self.sequence[min(self.current, len(self.sequence) - 1)].frame

    def _pipeline_now(self) -> PipelineRun | None:
        """The pipeline this frame draws: its preScript on its first frame, its testScript every frame;
        a pipeline that has ended (its frames done, or its test said false, which runs its postScript)
        hands the frame to the next one (RUN_ALL), so every frame draws while a pipeline is left."""
        while self.current < len(self.sequence):
            pr = self.sequence[self.current]
            if not pr.ended and (not pr.pipeline.scripts or self._pipeline_scripts(pr)):
                self.renderer_values["FRAME_COUNT"] = pr.frame
                return pr
            self.current += 1
        self.finished = True  # Nau3D exits here; nauscat keeps the last image
        return None

    def _end_pipeline(self, pr: PipelineRun) -> None:
        pr.ended = True
        if "post" in pr.pipeline.scripts:
            self._scripts().call(pr.pipeline.scripts["post"], None)

    def _pipeline_scripts(self, pr: PipelineRun) -> bool:
        """Pipeline scripts: preScript on the pipeline's first frame, testScript every frame (False
        ends the pipeline, and its postScript runs once). Whether the pipeline draws this frame."""
        scripts = self._scripts()
        self.renderer_values["FRAME_COUNT"] = pr.frame
        if pr.frame == 0 and "pre" in pr.pipeline.scripts and not pr.started:
            pr.started = True
            scripts.call(pr.pipeline.scripts["pre"], None)
        if "test" in pr.pipeline.scripts and not scripts.call(pr.pipeline.scripts["test"], None):
            self._end_pipeline(pr)
            return False
        return True

    def _run_pass(self, run: PassRun) -> None:
        """A pass with its scripts: preScript, then (RUN_IF) once if the test says so, or (RUN_WHILE)
        again and again while it does, then postScript."""
        p = run.pass_
        self._last_pass = p
        if not p.scripts:
            self._execute(run)
            return
        from ..scripting.scripts import MAX_WHILE, ScriptError

        scripts = self._scripts()
        if "pre" in p.scripts:
            scripts.call(p.scripts["pre"], p)
        test = p.scripts.get("test")
        if test is None:
            self._execute(run)
        elif test.test_mode == "RUN_IF":
            if scripts.call(test, p):
                self._execute(run)
        else:
            for _ in range(MAX_WHILE):
                if not scripts.call(test, p):
                    break
                self._execute(run)
            else:
                raise ScriptError(f"testScript '{test.function}' (RUN_WHILE) was still true after {MAX_WHILE} runs",
                                  test.loc)
        if "post" in p.scripts:
            scripts.call(p.scripts["post"], p)

    def _execute(self, run: PassRun) -> None:
        """The pass itself, between its preProcess and postProcess (and the memory barrier its image
        and buffer writes need), as Nau3D runs it."""
        self.gpu.before_pass(run.pass_)
        run.cls.execute(self, run)
        self.gpu.after_pass(run.pass_)

    def _scripts(self):
        if self._script_host is None:
            from ..scripting.scripts import Scripts

            self._script_host = Scripts(self)
        return self._script_host

    def current_pass(self) -> m.Pass | None:
        """PASS CURRENT outside a pass (pipeline scripts): the pass that ran last, else the first."""
        pr = self.sequence[min(self.current, len(self.sequence) - 1)]
        return self._last_pass or (pr.pipeline.passes[0] if pr.pipeline.passes else None)

    def current_camera(self) -> str | None:
        """CAMERA CURRENT outside a pass (pipeline scripts): the pipeline's default camera, else its last
        pass's camera (Nau3D's Pipeline::getDefaultCameraName)."""
        pl = self.sequence[min(self.current, len(self.sequence) - 1)].pipeline
        return pl.default_camera or next((p.camera for p in reversed(pl.passes) if p.camera), None)

    MAX_NOTES = 200

    def script_note(self, text: str, loc: Location | None) -> None:
        """What a script prints: a note of the run, the first MAX_NOTES of them, then a count."""
        self._notes += 1
        if self._notes <= self.MAX_NOTES:
            self.diagnostics.append(Diagnostic("note", f"script output: {text}", loc))
        elif self._notes == self.MAX_NOTES + 1:
            self.diagnostics.append(Diagnostic("note", f"scripts printed more than {self.MAX_NOTES} lines; the rest "
                                               "is not shown", loc))

    @staticmethod
    def _runs_this_frame(p: m.Pass, f: int) -> bool:
        mode = p.mode
        return (mode == "RUN_ALWAYS" or (mode == "RUN_ONCE" and f == 0) or (mode == "SKIP_FIRST_FRAME" and f > 0)
                or (mode == "RUN_EVEN" and f % 2 == 0) or (mode == "RUN_ODD" and f % 2 == 1))

    # ------------------------------------------------------------------ a drawing pass
    def draw_pass(self, run: PassRun, cls: PassClass) -> None:
        """Bind, clear, and draw the pass's items: the service drawing pass classes execute with."""
        fbo, vp_values = self._begin(run)
        dc = self.dc
        p = run.pass_
        if p.camera:
            dc.camera = self.cameras[p.camera]
            dc.matrices = self._matrices(dc.camera, vp_values["ABSOLUTE_RATIO"])
        else:
            dc.camera = None
            dc.matrices = IDENTITY_MATRICES
        items, by_distance = self._items_and_order(run)
        if by_distance and dc.camera is not None:
            items = drawing.depth_sorted(items, dc.matrices.position[:3])
        depth_clamp(self.ctx, bool(run.values["DEPTH_CLAMPING"]))
        # <scenes instances=N> or the pass attribute INSTANCE_COUNT (which a script may change)
        drawing.draw(self, fbo, items, run.values, max(1, run.values["INSTANCE_COUNT"] or p.instances))
        if run.values["DEPTH_CLAMPING"]:
            depth_clamp(self.ctx, False)
        if self.states.viewports:
            self.states.viewports = None
            fbo.viewport = fbo.viewport  # one viewport again (glViewport sets them all)
        fbo.depth_mask = True
        colour_mask(fbo, (True,) * 4)

    def items_for(self, run: PassRun) -> list:
        return self._items_and_order(run)[0]

    def _items_and_order(self, run: PassRun) -> tuple[list, bool]:
        """The pass's draw items for the camera conditions that hold now (built on first use), and
        whether some of them are drawn in order of distance (ORDER_TYPE)."""
        switch = self._conditions(run.pass_) if run.conditional else ()
        items = run.items.get(switch)
        if items is None:
            maps = [mp for mp, on in zip(run.pass_.material_maps, switch or (True,) * len(run.pass_.material_maps))
                    if on]
            items = run.items[switch] = drawing.build_items(self, run.cls.sources(self, run, maps))
            run.by_distance[switch] = drawing.needs_sorting(items)
        return items, run.by_distance[switch]

    def _begin(self, run: PassRun):
        """Bind the pass's target (or the output), set its viewport, clear what it clears, and set
        the draw context's pass, viewport, lights and target. Returns (framebuffer, viewport)."""
        ctx, values = self.ctx, run.values
        if run.target is not None:
            fbo = run.target.fbo
            w, h = run.target.size
            clear_colour = run.target.definition.values["CLEAR_VALUES"]
            vp_values = {"ORIGIN": (0.0, 0.0), "SIZE": (float(w), float(h)), "ABSOLUTE_ORIGIN": (0.0, 0.0),
                         "ABSOLUTE_SIZE": (float(w), float(h)), "RATIO": 0.0, "ABSOLUTE_RATIO": w / h,
                         "FULL": True, "CLEAR_COLOR": clear_colour}
        else:
            fbo = self.output
            vp_values = self.viewport_values(m.pass_viewport(run.pass_, self.cameras))
            clear_colour = vp_values["CLEAR_COLOR"]
        ox, oy = vp_values["ABSOLUTE_ORIGIN"]
        vw, vh = vp_values["ABSOLUTE_SIZE"]
        viewport = (int(ox), int(oy), int(vw), int(vh))
        if run.target is not None and self.sampled & run.target.textures:
            # this pass renders into a texture sampled since the last barrier (ping-pong, feedback
            # across frames): order the two, or llvmpipe can lose blended writes (seen on Mesa 22.3)
            ctx.memory_barrier()
            self.sampled.clear()
        fbo.use()
        fbo.viewport = viewport
        rects = self._viewport_rects(run) if run.pass_.viewports else [viewport]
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
        self.states.viewports = rects if len(rects) > 1 else None
        if self.states.viewports and not self.states.extras.viewports(rects):
            raise GLError("this OpenGL has no glViewportIndexedf: a pass with several viewports cannot draw",
                          run.pass_.loc)
        dc = self.dc
        dc.pass_ = run.pass_
        dc.pass_values = values
        dc.viewport = vp_values
        dc.lights = [self.lights[n] for n in run.pass_.lights]
        dc.render_target = run.target.definition if run.target else None
        return fbo, vp_values

    def _viewport_rects(self, run: PassRun) -> list[tuple[int, int, int, int]]:
        """The pixel rectangles of a pass's several viewports (gl_ViewportIndex 0, 1, ...): relative
        sizes are fractions of the output, or of the pass's render target."""
        p = run.pass_
        limit = int(self.ctx.info.get("GL_MAX_VIEWPORTS", 16) or 16)
        if len(p.viewports) > limit:
            raise GLError(f"pass '{p.full_name}' has {len(p.viewports)} viewports; this OpenGL allows {limit}", p.loc)
        size = run.target.size if run.target is not None else self.size
        rects = []
        for name in p.viewports:
            vp = self.viewport_values(name, size)
            (ox, oy), (w, h) = vp["ABSOLUTE_ORIGIN"], vp["ABSOLUTE_SIZE"]
            rects.append((int(ox), int(oy), int(w), int(h)))
        return rects

    def _matrices(self, camera: m.Camera, aspect: float) -> CameraMatrices:
        key = CameraMatrices.key(camera.values, aspect)
        cached = self._matrix_cache.get(camera.name)
        if cached is None or cached[0] != key:
            try:
                cached = (key, CameraMatrices(camera.values, aspect))
            except (np.linalg.LinAlgError, ZeroDivisionError, ValueError) as exc:
                raise NauscatError(f"camera '{camera.name}' has a degenerate projection or view ({exc}): check "
                                   "NEAR/FAR, LEFT/RIGHT/BOTTOM/TOP and that VIEW is not zero", camera.loc) from None
            self._matrix_cache[camera.name] = cached
        return cached[1]

    def _conditions(self, p: m.Pass) -> tuple:
        """Which conditional maps hold now (the camera's distance from the planet centre)."""
        cam = self.cameras.get(p.camera) if p.camera else None
        distance = math.sqrt(sum(x * x for x in cam.values["POSITION"][:3])) if cam else 0.0
        return tuple(mp.condition.holds(distance, self.renderer_values) if mp.condition else True
                     for mp in p.material_maps)

    # ------------------------------------------------------------------ lookups used by uniforms
    def viewport_values(self, name: str | None, size: tuple[int, int] | None = None) -> dict[str, Any]:
        W, H = size or self.size
        if name is None:
            return {"ORIGIN": (0.0, 0.0), "SIZE": (1.0, 1.0), "ABSOLUTE_ORIGIN": (0.0, 0.0),
                    "ABSOLUTE_SIZE": (float(W), float(H)), "RATIO": 0.0, "ABSOLUTE_RATIO": W / H, "FULL": True,
                    "CLEAR_COLOR": (0.0, 0.0, 0.0, 0.0)}
        values = self.viewports[name]  # the runtime's copy: scripts set it (VIEWPORT)
        out = dict(values)
        ox, oy = values["ORIGIN"]
        sw, sh = values["SIZE"]
        if values["FULL"]:
            ox, oy, sw, sh = 0.0, 0.0, 1.0, 1.0
        ax = ox * W if ox < 1 else ox  # Nau3D: origin below 1 is a fraction of the window
        ay = oy * H if oy < 1 else oy
        aw = sw * W if sw <= 1 else sw  # size up to 1 is a fraction
        ah = sh * H if sh <= 1 else sh
        if values["RATIO"] > 0:
            ah = aw / values["RATIO"]
        aw, ah = max(1.0, round(aw)), max(1.0, round(ah))
        out.update({"ABSOLUTE_ORIGIN": (float(round(ax)), float(round(ay))), "ABSOLUTE_SIZE": (aw, ah),
                    "ABSOLUTE_RATIO": aw / ah})
        return out

    def camera_matrices(self, name: str, viewport: dict) -> CameraMatrices:
        cam = self.cameras[name]
        vp = self.viewport_values(cam.values.get("viewport")) if cam.values.get("viewport") else viewport
        return self._matrices(cam, vp["ABSOLUTE_RATIO"])

    def no_light_value(self, comp: str, p: m.Pass, vid: int | None):
        self.warn_once(f"pass '{p.full_name}' has {len(p.lights)} light(s) but a shader asks for LIGHT id {vid}",
                       p.loc)
        return self.project.registry["LIGHT"][comp].default

    def texture_info(self, material: m.MaterialDef, unit: int | None, name: str | None) -> dict:
        qname = name
        if qname is None and material is not None:
            qname = next((t.texture for t in material.textures if t.unit == unit), None)
        if qname is None:
            return {}
        tex = self.resources.texture(qname, None)
        return textures.info(tex, id(tex) in self.resources.mipmapped)

    def elapsed_seconds(self) -> float:
        """RENDERER TIMER and the animation clock: the wall clock since the runtime started, or, with
        `frame_time` set (seconds per frame), frames × frame_time, so a run can be repeated exactly."""
        if self.frame_time is not None:
            return self.frame * self.frame_time
        return time.perf_counter() - self.start_time

    # ------------------------------------------------------------------ results, window, lifetime
    def pass_targets(self, p: m.Pass) -> list[str]:
        return readback.pass_targets(self, p)

    def targets(self) -> list[str]:
        return readback.targets(self)

    def read(self, name: str = OUTPUT) -> np.ndarray:
        """An (H, W, C) array, top row first, at the target's native dtype (float targets stay float)."""
        return readback.read(self, name)

    def run_window(self, max_frames: int | None = None) -> None:
        """Render to the window until it is closed (or `max_frames` frames); dragging orbits the
        first pass camera, Up/Down move the sun."""
        from ..gl.window import run_window

        run_window(self, max_frames)

    def release(self) -> None:
        if self.ctx is None:
            return
        if self.window is None and not self.owns_context:
            # a shared context must not keep a deleted framebuffer bound: moderngl rebinds it later
            self.ctx.detect_framebuffer(0).use()
        if getattr(self, "gpu", None) is not None:
            self.gpu.release()
        if self.resources is not None:
            self.resources.release()
        if getattr(self, "_output_textures", None):
            self.output.release()
            for t in self._output_textures:
                t.release()
            self._output_textures = None
        if self.window is not None:
            self.window.close()
            self.window = None
        elif self.owns_context:
            self.ctx.release()
        self.ctx = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.release()
