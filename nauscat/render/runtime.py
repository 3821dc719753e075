"""Runs a project's active pipeline, frame by frame, on a moderngl context.

Per frame, each live pass (see project.plan): bind its render target or the output, set the
viewport, clear, set the pass's depth state, then draw its scenes, each object with the material the
pass's materialMaps/injectionMaps give it; a quad pass draws one full-screen quad."""
from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..errors import Diagnostic, GLError, LoadError, Location, NauscatError, ShaderError
from ..geometry import Mesh
from ..project import model as m
from ..project.plan import OUTPUT, Plan, make_plan
from .formats import NUMPY_DTYPES
from .resources import Resources, SceneItem, Target
from .transforms import CameraMatrices, normal_matrix
from .uniforms import Binding, DrawContext, accepts, glsl_type_name, make_getter

DEPTH_FUNCS = {"LESS": "<", "NEVER": "0", "ALWAYS": "1", "LEQUAL": "<=", "EQUAL": "==", "GEQUAL": ">=",
               "GREATER": ">", "NOT_EQUAL": "!="}
STATE_KEYS = ("DEPTH_TEST", "DEPTH_FUNC", "DEPTH_MASK", "CULL_FACE", "CULL_TYPE", "BLEND", "BLEND_SRC",
              "BLEND_DST", "BLEND_EQUATION", "COLOR_MASK_B4")


def _quad_mesh() -> Mesh:
    pos = np.array([[-1, -1, -1, 1], [1, -1, -1, 1], [1, 1, -1, 1], [-1, 1, -1, 1]], dtype="f4")
    uv = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], dtype="f4")
    normal = np.tile(np.array([0, 0, 1], dtype="f4"), (4, 1))
    return Mesh("__Quad", "__Quad", "TRIANGLES", {"position": pos, "texCoord0": uv, "normal": normal},
                np.array([0, 1, 2, 0, 2, 3], dtype="u4"))


@dataclass
class DrawItem:
    vao: Any
    bindings: list[Binding]
    textures: list[tuple[int, Any, Any]]  # (unit, texture, sampler)
    state: tuple
    order: int
    model: np.ndarray
    model_normal: np.ndarray  # inverse-transpose of the model's 3×3, computed once
    material: m.MaterialDef
    mode: int


@dataclass
class PassRun:
    """A live pass ready to draw: its target, and draw items built on first use — one list per
    state of the pass's camera conditions (the space/atmosphere switch)."""

    pass_: m.Pass
    target: Target | None
    items: dict[tuple, list[DrawItem]] = field(default_factory=dict)
    conditional: bool = False


class Runtime:
    """`Runtime(project, size=(w, h))` then `.render(frames)` and `.read(name)`.

    `keep` names extra render-target attachments to compute even if the output does not need them
    (so they can be read); `backend` is "egl" (headless) or "window" (glfw)."""

    def __init__(self, project: m.Project, size: tuple[int, int] | None = None, backend: str = "egl",
                 pipeline: str | None = None, keep: tuple[str, ...] = (), ctx=None, max_memory: int | None = None):
        self.project = project
        self.size = tuple(size) if size else (project.width, project.height)
        if self.size[0] <= 0 or self.size[1] <= 0 or max(self.size) > 16384:
            raise LoadError(f"output size {self.size[0]}x{self.size[1]} is out of range: each side must be in "
                            "[1, 16384]")
        self.window = None
        self.owns_context = ctx is None
        if ctx is not None:
            self.ctx = ctx
        elif backend == "egl":
            from .context import create_standalone
            self.ctx = create_standalone()
        elif backend == "window":
            from .context import Window
            self.window = Window(self.size[0], self.size[1], f"nauscat - {project.name}")
            self.ctx = self.window.ctx
        else:
            raise GLError(f"unknown backend '{backend}'; valid: egl, window")
        self.diagnostics: list[Diagnostic] = []
        self.plan: Plan = make_plan(project, pipeline, keep)
        try:
            self._check_budget(max_memory)
        except Exception:
            if self.owns_context and self.window is None:
                self.ctx.release()
            raise
        self.resources = Resources(self.ctx, project, self.diagnostics, self.size)
        self.frame = 0
        self.start_time = time.perf_counter()
        # mutable copies: scripts and the window's orbit change these, never the model
        self.cameras = {n: m.Camera(c.name, c.type_name, dict(c.values), c.loc, c.explicit)
                        for n, c in project.cameras.items()}
        self.lights = {n: m.Light(l.name, l.type_name, dict(l.values), l.loc, l.explicit)
                       for n, l in project.lights.items()}
        self.renderer_values = dict(project.registry["RENDERER"].defaults())
        self.renderer_values.update(project.user_values.get("RENDERER", {}))
        self._passes = {p.full_name: p for pl in project.pipelines for p in pl.passes}
        self._quad = _quad_mesh()
        self._dc = DrawContext()
        self._dc.runtime = self
        self._output = self._make_output()
        self._written: dict[int, bytes] = {}
        self._matrix_cache: dict[str, tuple] = {}
        self._states: dict[tuple, tuple] = {}
        self._sampled: set[int] = set()  # ids of textures sampled since the last memory barrier
        self._script_host = None
        self._pipeline_ended = False
        self._runs: list[PassRun] = []
        try:
            for pp in self.plan.live:
                p = pp.pass_
                target = self.resources.target(p.render_target) if p.render_target else None
                self._runs.append(PassRun(p, target, conditional=any(mp.condition for mp in p.material_maps)))
        except Exception:
            self.release()
            raise

    def _check_budget(self, max_memory: int | None) -> None:
        """Refuse, before anything is allocated, an output or render target larger than this GL
        allows or than the memory limit (NAUSCAT_MAX_MEMORY bytes, default 2 GiB, for all targets)."""
        import os as _os

        from .formats import colour_format

        info = self.ctx.info
        limit_side = min(int(info.get("GL_MAX_TEXTURE_SIZE", 16384)), int(info.get("GL_MAX_RENDERBUFFER_SIZE", 16384)))
        viewport = info.get("GL_MAX_VIEWPORT_DIMS", (limit_side, limit_side))
        limit = max_memory if max_memory is not None else int(float(_os.environ.get("NAUSCAT_MAX_MEMORY",
                                                                                     2 * 1024 ** 3)))
        w, h = self.size
        if w > min(limit_side, viewport[0]) or h > min(limit_side, viewport[1]):
            raise LoadError(f"output size {w}x{h} is beyond what this OpenGL allows: {min(limit_side, viewport[0])}x"
                            f"{min(limit_side, viewport[1])} at most ({info.get('GL_RENDERER')})")
        total = w * h * 8  # the output: RGBA8 colour + 32-bit depth
        seen = set()
        for pp in self.plan.live:
            rt_name = pp.pass_.render_target
            rt = self.project.render_target(rt_name) if rt_name else None
            if rt is None or rt_name in seen:
                continue
            seen.add(rt_name)
            tw, th = (w, h) if rt.follows_output else rt.size
            if tw > limit_side or th > limit_side:
                raise LoadError(f"render target '{rt_name}' is {tw}x{th}, beyond this OpenGL's {limit_side} per side",
                                rt.loc)
            per_pixel = 0
            for att in rt.colors:
                comps, dtype = colour_format(att.internal_format)
                per_pixel += comps * {"f1": 1, "u1": 1, "i1": 1, "f2": 2, "nu2": 2, "u2": 2, "i2": 2}.get(dtype, 4)
            per_pixel += 4 if rt.depth else 0
            total += tw * th * per_pixel
        if total > limit:
            raise LoadError(f"the output and render targets would need {total / 1024 ** 2:.0f} MiB, over the "
                            f"{limit / 1024 ** 2:.0f} MiB limit (set NAUSCAT_MAX_MEMORY, in bytes, to allow more); "
                            "nothing was allocated")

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
        for run in self._runs:
            switch = self._conditions(run.pass_) if run.conditional else ()
            if switch not in run.items:
                run.items[switch] = self._build_items(run.pass_, switch)
        return self

    def render(self, frames: int = 1, observer=None) -> "Runtime":
        """Render `frames` frames. `observer(pass_, seconds)` is called after every pass that runs
        in the last frame; each such pass is then timed alone (ctx.finish() around it)."""
        for i in range(frames):
            self.render_frame(observer if i == frames - 1 else None)
        return self

    def render_frame(self, observer=None) -> None:
        ctx = self.ctx
        pipeline = self.plan.pipeline
        if pipeline.scripts and not self._pipeline_frame(pipeline):
            self.frame += 1
            self.renderer_values["FRAME_COUNT"] = self.frame
            return
        for run in self._runs:
            if not self._runs_this_frame(run.pass_):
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
        self.frame += 1
        self.renderer_values["FRAME_COUNT"] = self.frame

    def _pipeline_frame(self, pipeline: m.Pipeline) -> bool:
        """Pipeline scripts: preScript on frame 0, testScript every frame (False ends the pipeline,
        and its postScript runs once)."""
        scripts = self._scripts()
        if self._pipeline_ended:
            return False
        if self.frame == 0 and "pre" in pipeline.scripts:
            scripts.call(pipeline.scripts["pre"], None)
        if "test" in pipeline.scripts and not scripts.call(pipeline.scripts["test"], None):
            self._pipeline_ended = True
            if "post" in pipeline.scripts:
                scripts.call(pipeline.scripts["post"], None)
            return False
        return True

    def _run_pass(self, run: PassRun) -> None:
        """A pass with its scripts: preScript, then (RUN_IF) once if the test says so, or (RUN_WHILE)
        again and again while it does, then postScript."""
        p = run.pass_
        if not p.scripts:
            self._execute(run)
            return
        from .scripts import MAX_WHILE, ScriptError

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

    def _scripts(self):
        if self._script_host is None:
            from .scripts import Scripts

            self._script_host = Scripts(self)
        return self._script_host

    def _runs_this_frame(self, p: m.Pass) -> bool:
        f, mode = self.frame, p.mode
        return (mode == "RUN_ALWAYS" or (mode == "RUN_ONCE" and f == 0) or (mode == "SKIP_FIRST_FRAME" and f > 0)
                or (mode == "RUN_EVEN" and f % 2 == 0) or (mode == "RUN_ODD" and f % 2 == 1))

    def _execute(self, run: PassRun) -> None:
        ctx, p = self.ctx, run.pass_
        values = p.values
        if run.target is not None:
            fbo = run.target.fbo
            w, h = run.target.size
            vp_values = {"ORIGIN": (0.0, 0.0), "SIZE": (float(w), float(h)), "ABSOLUTE_ORIGIN": (0.0, 0.0),
                         "ABSOLUTE_SIZE": (float(w), float(h)), "RATIO": 0.0, "ABSOLUTE_RATIO": w / h,
                         "FULL": True, "CLEAR_COLOR": run.target.definition.values["CLEAR_VALUES"]}
            clear_colour = run.target.definition.values["CLEAR_VALUES"]
        else:
            fbo = self._output
            vp_values = self.viewport_values(self._pass_viewport(p))
            clear_colour = vp_values["CLEAR_COLOR"]
        ox, oy = vp_values["ABSOLUTE_ORIGIN"]
        vw, vh = vp_values["ABSOLUTE_SIZE"]
        viewport = (int(ox), int(oy), int(vw), int(vh))
        if run.target is not None and self._sampled & run.target.textures:
            # this pass renders into a texture sampled since the last barrier (ping-pong, feedback
            # across frames): order the two, or llvmpipe can lose blended writes (seen on Mesa 22.3)
            ctx.memory_barrier()
            self._sampled.clear()
        fbo.use()
        fbo.viewport = viewport
        colour_clear, depth_clear = values["COLOR_CLEAR"], values["DEPTH_CLEAR"]
        if run.target is not None and run.target.depth is None:
            depth_clear = False  # nothing to clear
        if colour_clear or depth_clear:
            # glClear honours the write masks: mask out what this pass does not clear
            _colour_mask(fbo, (bool(colour_clear),) * 4)
            fbo.depth_mask = bool(depth_clear)
            fbo.use()  # moderngl applies write masks when the framebuffer is bound
            fbo.clear(*clear_colour, depth=values["DEPTH_CLEAR_VALUE"], viewport=viewport)
        dc = self._dc
        dc.pass_ = p
        dc.viewport = vp_values
        dc.lights = [self.lights[n] for n in p.lights]
        dc.render_target = run.target.definition if run.target else None
        if p.pass_class in ("depthmap", "depthmap2"):
            self._fit_light_camera(p)
        if p.camera:
            dc.camera = self.cameras[p.camera]
            dc.matrices = self._matrices(dc.camera, vp_values["ABSOLUTE_RATIO"])
        else:
            dc.camera = None
            dc.matrices = _IDENTITY_MATRICES
        switch = self._conditions(p) if run.conditional else ()
        items = run.items.get(switch)
        if items is None:
            items = run.items[switch] = self._build_items(p, switch)
        base = (bool(values["DEPTH_ENABLE"]), values["DEPTH_FUNC"], bool(values["DEPTH_MASK"]))
        applied = None
        instances = max(1, p.instances)
        written = self._written  # last bytes sent to each uniform: GL keeps them per program
        pass_values: dict[tuple, bytes] = {}
        for item in items:
            state = item.state
            if state is not applied:
                self._apply_state(fbo, state, base, bool(values["COLOR_ENABLE"]))
                applied = state
            for unit, tex, smp in item.textures:
                tex.use(location=unit)
                smp.use(location=unit)
            if item.textures:
                self._sampled.update(id(t) for _u, t, _s in item.textures)
            dc.model = item.model
            dc.model_normal = item.model_normal
            dc.material = item.material
            for b in item.bindings:
                if b.per_draw:
                    data = b.bytes_for(dc)
                else:
                    data = pass_values.get(b.pass_key)
                    if data is None:
                        data = pass_values[b.pass_key] = b.bytes_for(dc)
                if written.get(b.uniform_key) != data:
                    b.uniform.write(data)
                    written[b.uniform_key] = data
            item.vao.render(item.mode, instances=instances)
            for unit, _tex, smp in item.textures:
                smp.clear(location=unit)
        fbo.depth_mask = True
        _colour_mask(fbo, (True,) * 4)

    def _fit_light_camera(self, p: m.Pass) -> None:
        """Point the shadow pass's light camera along its first light and fit it to the bounding
        sphere of the pass's scenes: orthographic for a directional light (SPOT_CUTOFF 180), a 60°
        perspective from the light's POSITION otherwise (Nau3D's choice)."""
        light = self.lights[p.lights[0]]
        lo, hi = np.full(3, np.inf), np.full(3, -np.inf)
        for name in p.scenes:
            for item in self.resources.scene(name):
                a, b = item.mesh.bounds()
                corners = np.array([[x, y, z, 1.0] for x in (a[0], b[0]) for y in (a[1], b[1]) for z in (a[2], b[2])])
                world = corners @ item.model.T
                lo, hi = np.minimum(lo, world[:, :3].min(axis=0)), np.maximum(hi, world[:, :3].max(axis=0))
        if not np.isfinite(lo).all():
            lo, hi = -np.ones(3), np.ones(3)
        centre = (lo + hi) / 2
        radius = max(float(np.linalg.norm(hi - lo)) / 2, 1e-6)
        d = np.asarray(light.values["DIRECTION"][:3], float)
        d = d / np.linalg.norm(d) if np.linalg.norm(d) > 0 else np.array([0.0, -1.0, 0.0])
        up = (0.0, 1.0, 0.0, 0.0) if abs(d[1]) < 0.99 else (1.0, 0.0, 0.0, 0.0)
        cam = self.cameras[p.camera].values
        if light.values["SPOT_CUTOFF"] >= 180:
            cam.update(TYPE="ORTHO", POSITION=(*(centre - d * 2 * radius), 1.0), VIEW=(*d, 0.0), UP=up,
                       LEFT=-radius, RIGHT=radius, BOTTOM=-radius, TOP=radius, NEAR=radius * 0.5,
                       FAR=radius * 3.5)
        else:
            pos = np.asarray(light.values["POSITION"][:3], float)
            view = centre - pos
            dist = float(np.linalg.norm(view))
            cam.update(TYPE="PERSPECTIVE", FOV=60.0, POSITION=(*pos, 1.0), VIEW=(*(view / max(dist, 1e-9)), 0.0),
                       UP=up, NEAR=max(dist - radius, dist * 1e-3), FAR=dist + radius)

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

    def _apply_state(self, fbo, state: tuple, base: tuple, colour_enable: bool) -> None:
        import moderngl

        ctx = self.ctx
        s = dict(zip(STATE_KEYS, state))
        depth_test = base[0] and s["DEPTH_TEST"]
        (ctx.enable if depth_test else ctx.disable)(moderngl.DEPTH_TEST)
        ctx.depth_func = DEPTH_FUNCS[s["DEPTH_FUNC"] or base[1]]
        fbo.depth_mask = base[2] and s["DEPTH_MASK"]
        (ctx.enable if s["CULL_FACE"] else ctx.disable)(moderngl.CULL_FACE)
        ctx.cull_face = s["CULL_TYPE"].lower()
        if s["BLEND"]:
            ctx.enable(moderngl.BLEND)
            factors = {n: getattr(moderngl, n) for n in ("ZERO", "ONE", "SRC_COLOR", "ONE_MINUS_SRC_COLOR",
                                                          "DST_COLOR", "ONE_MINUS_DST_COLOR", "SRC_ALPHA",
                                                          "ONE_MINUS_SRC_ALPHA", "DST_ALPHA", "ONE_MINUS_DST_ALPHA")}
            ctx.blend_func = factors.get(s["BLEND_SRC"], moderngl.ONE), factors.get(s["BLEND_DST"], moderngl.ZERO)
            ctx.blend_equation = {"ADD": moderngl.FUNC_ADD, "SUBTRACT": moderngl.FUNC_SUBTRACT,
                                  "REVERSE_SUBTRACT": moderngl.FUNC_REVERSE_SUBTRACT, "MIN": moderngl.MIN,
                                  "MAX": moderngl.MAX}[s["BLEND_EQUATION"]]
        else:
            ctx.disable(moderngl.BLEND)
        mask = tuple(bool(x) for x in s["COLOR_MASK_B4"])
        _colour_mask(fbo, mask if colour_enable else (False,) * 4)
        fbo.use()  # moderngl applies write masks when the framebuffer is bound

    # ------------------------------------------------------------------ draw items
    def _conditions(self, p: m.Pass) -> tuple:
        """Which conditional maps hold now (the camera's distance from the planet centre)."""
        cam = self.cameras.get(p.camera) if p.camera else None
        distance = math.sqrt(sum(x * x for x in cam.values["POSITION"][:3])) if cam else 0.0
        return tuple(mp.condition.holds(distance, self.renderer_values) if mp.condition else True
                     for mp in p.material_maps)

    def _build_items(self, p: m.Pass, switch: tuple = ()) -> list[DrawItem]:
        import moderngl

        maps = [mp for mp, on in zip(p.material_maps, switch or (True,) * len(p.material_maps)) if on]
        items: list[DrawItem] = []
        if p.pass_class == "quad":
            material = self._quad_material(p, maps)
            sources = [SceneItem(self._quad, np.eye(4), "__Quad")]
            resolved = [(sources[0], material)]
        else:
            resolved = []
            for scene_name in p.scenes:
                for si in self.resources.scene(scene_name):
                    resolved.append((si, self._pass_material(p, si.material, maps)))
        for si, material in resolved:
            state_def = self.project.state(material.state) if material.state else None
            order = state_def.values["ORDER"] if state_def else 0
            if order < 0:
                continue  # Nau3D: a negative ORDER is not drawn
            if material.shader is None:
                raise ShaderError(f"material '{material.name}' has no shader", material.loc)
            prog = self.resources.program(material.shader, material.loc)
            bindings = self._bindings(prog, material)
            textures = []
            for tb in material.textures:
                tex = self.resources.texture(tb.texture, tb.loc)
                textures.append((tb.unit, tex, self.resources.sampler(tb.sampler)))
            vao = self.resources.vao(si.mesh, prog)
            mode = moderngl.LINES if si.mesh.primitive == "LINES" else moderngl.TRIANGLES
            items.append(DrawItem(vao, bindings, textures, self._state_tuple(state_def), order, si.model,
                                  normal_matrix(si.model), material, mode))
        items.sort(key=lambda it: it.order)  # stable: equal orders keep scene order
        return items

    def _state_tuple(self, sdef: m.StateDef | None) -> tuple:
        defaults = {"DEPTH_TEST": True, "DEPTH_FUNC": None, "DEPTH_MASK": True, "CULL_FACE": True,
                    "CULL_TYPE": "BACK", "BLEND": False, "BLEND_SRC": "ONE", "BLEND_DST": "ZERO",
                    "BLEND_EQUATION": "ADD", "COLOR_MASK_B4": (True, True, True, True)}
        if sdef is not None:
            for key in sdef.explicit:
                if key in defaults:
                    defaults[key] = sdef.values[key]
        state = tuple(defaults[k] for k in STATE_KEYS)
        return self._states.setdefault(state, state)  # equal states share one object: cheap `is` tests

    def _bindings(self, prog, material: m.MaterialDef) -> list[Binding]:
        members = {name: prog[name] for name in prog}
        uniforms = {n: u for n, u in members.items() if type(u).__name__ == "Uniform"}
        fed = set()
        bindings = []
        errors = []
        for v in material.values:
            uniform = uniforms.get(v.uniform)
            if uniform is None:
                self._warn(f"valueof '{v.uniform}' feeds no active uniform of shader '{material.shader}' (not "
                           "declared, or unused and optimised out)", v.loc)
                continue
            glsl = glsl_type_name(uniform.gl_type)
            if uniform.array_length > 1:
                glsl = glsl  # arrays are fed element 0 onwards from the value's flat data
            if not accepts(v.dtype, glsl):
                errors.append(Diagnostic("error", f"uniform '{v.uniform}' is declared {glsl} in shader "
                                                  f"'{material.shader}', but valueof {v.type}.{v.component} is "
                                                  f"{v.dtype}", v.loc))
                continue
            fed.add(v.uniform)
            bindings.append(Binding(uniform, make_getter(v, self.project, self), v, glsl))
        if errors:
            raise ShaderError(errors)
        for name in uniforms:
            if name not in fed and not name.startswith("gl_"):
                self._warn(f"uniform '{name}' of shader '{material.shader}' is fed by no <valueof> in material "
                           f"'{material.name}'; it keeps its default (zero)", material.loc)
        return bindings

    def _warn(self, message: str, loc: Location | None) -> None:
        if not any(d.message == message for d in self.diagnostics):
            self.diagnostics.append(Diagnostic("warning", message, loc))

    # ------------------------------------------------------------------ materials per pass
    def _own_material(self, name: str) -> m.MaterialDef:
        """A default-library material: defined, or made from a model's MTL as a copy of __nauDefault."""
        qname = f"{m.DEFAULT_LIB}::{name}"
        mat = self.project.material(qname)
        if mat is not None:
            return mat
        lib = self.project.libraries[m.DEFAULT_LIB]
        mat = lib.materials["__nauDefault"].clone(qname)
        mtl = self.resources.obj_materials.get(name)
        if mtl is not None:
            mat.color.update({"AMBIENT": tuple(mtl.ambient), "DIFFUSE": tuple(mtl.diffuse),
                              "SPECULAR": tuple(mtl.specular), "EMISSION": tuple(mtl.emission),
                              "SHININESS": float(mtl.shininess)})
            if mtl.diffuse_texture:
                tex_name = f"{name}::map_Kd"
                lib.textures[tex_name] = m.TextureDef(tex_name, "TEXTURE", {}, None, [],
                                                      filename=mtl.diffuse_texture, mipmap=True)
                mat.textures = [m.TextureBinding(0, f"{m.DEFAULT_LIB}::{tex_name}",
                                                 {"MIN_FILTER": "LINEAR_MIPMAP_LINEAR"}, None)]
        lib.materials[name] = mat
        return mat

    def _pass_material(self, p: m.Pass, name: str, maps: list[m.MaterialMap]) -> m.MaterialDef:
        mapped = None
        for mp in maps:
            if mp.matches(name):
                mapped = mp.to_material
        if mapped is not None:
            return self.project.material(mapped)
        own = self._own_material(name)
        injection = None
        for inj in p.injection_maps:
            if inj.matches(name):
                injection = inj
        if injection is None:
            return own
        mat = own.clone(f"{p.full_name}::{name}")
        if injection.shader_from:
            src = self.project.material(injection.shader_from)
            mat.shader, mat.values = src.shader, list(src.values)
        if injection.state:
            mat.state = injection.state
        if injection.color_from:
            src = self.project.material(injection.color_from)
            for part in injection.color_parts:
                mat.color[part] = src.color[part]
        if injection.textures:
            units = {t.unit for t in injection.textures}
            mat.textures = [t for t in mat.textures if t.unit not in units] + list(injection.textures)
        return mat

    def _quad_material(self, p: m.Pass, maps: list[m.MaterialMap]) -> m.MaterialDef:
        for mp in reversed(maps):
            if mp.matches("__Quad"):
                return self.project.material(mp.to_material)
        if p.quad_material:
            return self.project.material(p.quad_material)
        quad = self.project.material(f"{m.DEFAULT_LIB}::__Quad")
        if p.quad_texture:
            quad = quad.clone(f"{p.full_name}::__Quad")
            quad.textures = [m.TextureBinding(0, p.quad_texture, {}, p.loc)]
        else:
            raise LoadError(f"quad pass '{p.full_name}' has no <texture>, <material> or materialMap from "
                            "'__Quad': it has nothing to draw", p.loc)
        return quad

    # ------------------------------------------------------------------ lookups used by uniforms
    def _pass_viewport(self, p: m.Pass) -> str | None:
        if p.viewport:
            return p.viewport
        if p.camera:
            return self.cameras[p.camera].values.get("viewport")
        return None

    def viewport_values(self, name: str | None) -> dict[str, Any]:
        W, H = self.size
        if name is None:
            return {"ORIGIN": (0.0, 0.0), "SIZE": (1.0, 1.0), "ABSOLUTE_ORIGIN": (0.0, 0.0),
                    "ABSOLUTE_SIZE": (float(W), float(H)), "RATIO": 0.0, "ABSOLUTE_RATIO": W / H, "FULL": True,
                    "CLEAR_COLOR": (0.0, 0.0, 0.0, 0.0)}
        vp = self.project.viewports[name]
        out = dict(vp.values)
        ox, oy = vp.values["ORIGIN"]
        sw, sh = vp.values["SIZE"]
        if vp.values["FULL"]:
            ox, oy, sw, sh = 0.0, 0.0, 1.0, 1.0
        ax = ox * W if ox < 1 else ox  # Nau3D: origin below 1 is a fraction of the window
        ay = oy * H if oy < 1 else oy
        aw = sw * W if sw <= 1 else sw  # size up to 1 is a fraction
        ah = sh * H if sh <= 1 else sh
        if vp.values["RATIO"] > 0:
            ah = aw / vp.values["RATIO"]
        aw, ah = max(1.0, round(aw)), max(1.0, round(ah))
        out.update({"ABSOLUTE_ORIGIN": (float(round(ax)), float(round(ay))), "ABSOLUTE_SIZE": (aw, ah),
                    "ABSOLUTE_RATIO": aw / ah})
        return out

    def camera_matrices(self, name: str, viewport: dict) -> CameraMatrices:
        cam = self.cameras[name]
        vp = self.viewport_values(cam.values.get("viewport")) if cam.values.get("viewport") else viewport
        return self._matrices(cam, vp["ABSOLUTE_RATIO"])

    def no_light_value(self, comp: str, p: m.Pass, vid: int | None):
        self._warn(f"pass '{p.full_name}' has {len(p.lights)} light(s) but a shader asks for LIGHT id {vid}",
                   p.loc)
        return self.project.registry["LIGHT"][comp].default

    def texture_info(self, material: m.MaterialDef, unit: int | None, name: str | None) -> dict:
        qname = name
        if qname is None and material is not None:
            qname = next((t.texture for t in material.textures if t.unit == unit), None)
        if qname is None:
            return {}
        tex = self.resources.texture(qname, None)
        return {"WIDTH": tex.width, "HEIGHT": tex.height, "DEPTH": 1, "COMPONENT_COUNT": tex.components,
                "LEVELS": 1, "LAYERS": 1, "SAMPLES": tex.samples}

    def pass_by_full_name(self, name: str) -> m.Pass:
        return self._passes[name]

    def elapsed_seconds(self) -> float:
        return time.perf_counter() - self.start_time

    # ------------------------------------------------------------------ reading results
    def pass_targets(self, p: m.Pass) -> list[str]:
        """What pass `p` writes, as names `read` accepts: its attachments, or "output"."""
        for run in self._runs:
            if run.pass_ is p:
                if run.target is None:
                    return [OUTPUT]
                tgt = run.target
                return [c[0] for c in tgt.colours] + ([tgt.depth[0]] if tgt.depth else [])
        return []

    def targets(self) -> list[str]:
        """Names `read` accepts: "output" and every attachment of the render targets in use."""
        names = [OUTPUT]
        for tgt in self.resources.targets.values():
            names += [c[0] for c in tgt.colours] + ([tgt.depth[0]] if tgt.depth else [])
        return names

    def read(self, name: str = OUTPUT) -> np.ndarray:
        """An (H, W, C) array, top row first, at the target's native dtype (float targets stay float)."""
        if name == OUTPUT:
            if self.plan.final_target != OUTPUT:
                return self.read(self.plan.final_target)
            data = self._output.read(components=4, dtype="f1")
            arr = np.frombuffer(data, dtype=np.uint8).reshape(self.size[1], self.size[0], 4)
            return arr[::-1].copy()
        try:
            qname = self.project.find_attachment(name)
        except KeyError as exc:
            raise NauscatError(str(exc.args[0])) from None
        for tgt in self.resources.targets.values():
            for cname, tex, comps, dtype in tgt.colours:
                if cname == qname:
                    raw = tex.read()
                    arr = np.frombuffer(raw, dtype=NUMPY_DTYPES[dtype]).reshape(tgt.size[1], tgt.size[0], comps)
                    return self._checked(cname, arr[::-1].copy())
            if tgt.depth and tgt.depth[0] == qname:
                raw = tgt.depth[1].read()
                arr = np.frombuffer(raw, dtype=np.float32).reshape(tgt.size[1], tgt.size[0], 1)
                return arr[::-1].copy()
        owner = self.project.attachment_owner(qname) if qname else None
        if owner is not None:
            skipped = [pp for pp in self.plan.passes if qname in pp.writes]
            why = "; ".join(f"pass '{pp.name}' is skipped: {pp.reason}" for pp in skipped)
            raise NauscatError(f"'{name}' is not computed in this run ({why}); create the Runtime with "
                               f"keep=('{qname}',) to compute it")
        raise NauscatError(f"no render target attachment named '{name}'; available: {', '.join(self.targets())}")

    def _checked(self, name: str, arr: np.ndarray) -> np.ndarray:
        """Float targets are checked for NaN/Inf as they are read: a render that has them says so."""
        if arr.dtype.kind == "f":
            nan, inf = int(np.isnan(arr).sum()), int(np.isinf(arr).sum())
            if nan or inf:
                self._warn(f"render target '{name}' has {nan} NaN and {inf} Inf values (frame {self.frame})", None)
        return arr

    # ------------------------------------------------------------------ window and lifetime
    def run_window(self, max_frames: int | None = None) -> None:
        """Render to the window until it is closed (or `max_frames` frames); dragging orbits the
        first pass camera."""
        cams = [run.pass_.camera for run in self._runs if run.pass_.camera]
        suns = [run.pass_.lights[0] for run in self._runs if run.pass_.lights]
        start = self.frame
        while self.window is not None and not self.window.should_close():
            if max_frames is not None and self.frame - start >= max_frames:
                break
            dx, dy = self.window.take_orbit()
            if cams and (dx or dy):
                orbit(self.cameras[cams[0]].values, dx, dy)
            degrees = self.window.take_sun()
            if suns and degrees:
                # the zenith of a planet-centred scene is where the camera stands; else +y
                pos = np.array(self.cameras[cams[0]].values["POSITION"][:3]) if cams else np.zeros(3)
                zenith = pos if np.linalg.norm(pos) > 0 else np.array([0.0, 1.0, 0.0])
                raise_sun(self.lights[suns[0]].values, math.radians(degrees), zenith)
            self.render_frame()
            if max_frames is not None and self.frame - start >= max_frames:
                break  # keep the back buffer readable for the caller
            self.window.swap()

    def release(self) -> None:
        if self.ctx is None:
            return
        if self.window is None and not self.owns_context:
            # a shared context must not keep a deleted framebuffer bound: moderngl rebinds it later
            self.ctx.detect_framebuffer(0).use()
        self.resources.release()
        if getattr(self, "_output_textures", None):
            self._output.release()
            for t in self._output_textures:
                t.release()
            self._output_textures = None
        if self.window is not None:
            self.window.close()
            self.window = None
        elif self.owns_context and self.ctx is not None:
            self.ctx.release()
        self.ctx = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.release()


def raise_sun(values: dict, radians: float, zenith=(0.0, 1.0, 0.0)) -> None:
    """Turn a directional light's DIRECTION (the way light travels) so the sun climbs by `radians`
    towards `zenith`, keeping its azimuth."""
    up = np.asarray(zenith, dtype=float)
    up = up / np.linalg.norm(up)
    to_sun = -np.array(values["DIRECTION"][:3], dtype=float)
    to_sun /= np.linalg.norm(to_sun)
    elevation = math.asin(max(-1.0, min(1.0, float(to_sun @ up))))
    horizontal = to_sun - (to_sun @ up) * up
    norm = np.linalg.norm(horizontal)
    if norm < 1e-9:  # the sun at the zenith or nadir: any azimuth will do
        horizontal = np.cross(up, [1.0, 0.0, 0.0] if abs(up[0]) < 0.9 else [0.0, 0.0, 1.0])
        norm = np.linalg.norm(horizontal)
    horizontal = horizontal / norm
    elevation = max(-math.pi / 2, min(math.pi / 2, elevation + radians))
    to_sun = horizontal * math.cos(elevation) + up * math.sin(elevation)
    values["DIRECTION"] = (*(-to_sun), 0.0)
    values["NORMALIZED_DIRECTION"] = values["DIRECTION"]


def _colour_mask(fbo, mask: tuple) -> None:
    """moderngl wants one 4-tuple per colour attachment when there are several; a depth-only
    target has no colour mask at all (a window's detected framebuffer lists no attachments)."""
    n = len(fbo.color_attachments or ())
    if n > 1:
        fbo.color_mask = (mask,) * n
    elif n == 1 or fbo.depth_attachment is None:
        fbo.color_mask = mask


def orbit(values: dict, d_azimuth: float, d_elevation: float) -> None:
    """Turn a camera about its LOOK_AT_POINT (or the origin), keeping its distance."""
    centre = np.array(values.get("LOOK_AT_POINT", (0, 0, 0, 1))[:3])
    pos = np.array(values["POSITION"][:3]) - centre
    r = np.linalg.norm(pos)
    if r == 0:
        return
    az = math.atan2(pos[0], pos[2]) - d_azimuth
    el = max(-1.5, min(1.5, math.asin(pos[1] / r) + d_elevation))
    new = centre + r * np.array([math.cos(el) * math.sin(az), math.sin(el), math.cos(el) * math.cos(az)])
    values["POSITION"] = (*new, 1.0)
    view = centre - new
    values["VIEW"] = (*(view / np.linalg.norm(view)), 0.0)


class _Identity:
    view = projection = projection_view = view_inverse = projection_inverse = np.eye(4)
    ts05_pvm = np.eye(4)
    position = np.array([0.0, 0.0, 0.0, 1.0])
    view_dir = np.array([0.0, 0.0, -1.0, 0.0])
    up = np.array([0.0, 1.0, 0.0, 0.0])
    right = np.array([1.0, 0.0, 0.0, 0.0])


_IDENTITY_MATRICES = _Identity()
