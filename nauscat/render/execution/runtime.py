"""Runs a project's active pipeline, frame by frame, on a moderngl context.

The frame loop lives here; the rest of a frame is other modules' job: the order of pipelines and
passes with their scripts is sequence.py; each live pass (see project.plan) is executed by its class
(nauscat.passes) through a PassContext (passctx.py), which binds the pass's render target or the
output, sets the viewport (views.py), clears, then draws the items draw.py builds (materials from
materials.py, uniforms from uniforms.py, GL objects from render/resources/, state from
render/gl/glstate.py). Reading back is readback.py, the window's controls
render/gl/window.py, the memory budget budget.py.

The loaded project is never written: cameras, lights, the RENDERER attributes, every pass's
attributes and the runtime's own materials are copies that scripts and the window change."""
from __future__ import annotations

import os
import time

import numpy as np

from ...project import classes
from ...errors import Diagnostic, GLError, LoadError, Location
from ...limits import MAX_SIDE, memory_limit, side_in_range
from ...project import model as m
from ...project.plan import OUTPUT, Plan, make_plan
from . import readback
from .budget import check_budget
from ..gl.glstate import StateCache
from ..resources import textures
from .materials import Materials
from ..resources.store import Resources
from .passctx import PassContext
from .sequence import PassRun, PipelineRun, Sequencer, runs_this_frame
from ..resources.uniforms import DrawContext
from .views import Views, viewport_target_sizes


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
                 allow_scripts: bool = False, glsl_compat: bool = False):
        self.project = project
        self.glsl_compat = glsl_compat  # --glsl-compat (resources/glslcompat.py)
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
        self.resources.glsl_compat = self.glsl_compat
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
        self.views = Views(self.size, self.viewports, self.cameras, self.renderer_values)
        self.resources.resized = viewport_target_sizes(project, self.views)  # as Nau3D's Pass::prepare
        self.passes = PassContext(self)  # what pass classes execute with
        self.sequencer = Sequencer(self, self._execute)
        self._script_host = None
        self.frame_time: float | None = None  # seconds per frame for TIMER and animation; None: the wall clock
        self.animator = None
        if project.animation is not None:
            from ..scripting.animation import Animator

            self.animator = Animator(self, project.animation)
        if m.project_scripts(project):  # every script file runs its top level now, before the first frame
            self.scripts()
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
                run.cls.prepare(self.passes, run)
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
        sequencer = self.sequencer
        pr = sequencer.now()
        if pr is not None:
            for run in pr.runs:
                if not runs_this_frame(run.pass_, pr.frame):
                    continue
                if observer is None:
                    sequencer.run_pass(run)
                    continue
                ctx.finish()
                start = time.perf_counter()
                sequencer.run_pass(run)
                ctx.finish()
                observer(run.pass_, time.perf_counter() - start)
            err = ctx.error
            if err != "GL_NO_ERROR":
                raise GLError(f"OpenGL reported {err} during frame {self.frame}")
            pr.frame += 1
            if self.run_all and pr.pipeline.frame_count and pr.frame >= pr.pipeline.frame_count:
                sequencer.end(pr)
        self.frame += 1
        self.renderer_values["FRAME_COUNT"] = self.frame_count

    @property
    def frame_count(self) -> int:
        """RENDERER FRAME_COUNT: the frames of the pipeline running now (Nau3D sets it back to 0 when
        RUN_ALL moves on), so run modes, preScripts and shaders count from the pipeline's first frame."""
        return self.sequence[min(self.current, len(self.sequence) - 1)].frame

    def _execute(self, run: PassRun) -> None:
        """The pass itself, between its preProcess and postProcess (and the memory barrier its image
        and buffer writes need), as Nau3D runs it."""
        self.gpu.before_pass(run.pass_)
        run.cls.execute(self.passes, run)
        self.gpu.after_pass(run.pass_)

    def scripts(self):
        """The project's scripts, loaded on first use (their files' top level runs then)."""
        if self._script_host is None:
            from ..scripting.scripts import Scripts

            self._script_host = Scripts(self)
        return self._script_host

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
