"""Making a capture: render a project and snapshot, after each pass of the last frame, every
target the pass wrote (the data model and the folder format are nauscat/captures.py)."""
from __future__ import annotations

import os
import time

from ...captures import FORMAT, Capture, PassCapture, file_hash, pass_tolerances, short_name
from ...project import model as m
from ...project.plan import OUTPUT


def capture(project: m.Project, size=None, frames: int = 1, pipeline: str | None = None, ctx=None,
            camera_overrides: dict[str, dict] | None = None, allow_scripts: bool = False,
            glsl_compat: bool = False) -> Capture:
    """Render `frames` frames and snapshot every pass of the last one."""
    from .runtime import Runtime

    rt = Runtime(project, size=size, pipeline=pipeline, ctx=ctx, allow_scripts=allow_scripts, glsl_compat=glsl_compat)
    try:
        for name, values in (camera_overrides or {}).items():
            if name in rt.cameras:
                rt.cameras[name].values.update(values)
        snapshots: dict[int, PassCapture] = {}

        def observe(p: m.Pass, seconds: float) -> None:
            outputs = {short_name(t) if t != OUTPUT else OUTPUT: rt.read(t) for t in rt.pass_targets(p)}
            snapshots[id(p)] = PassCapture(p.name, p.pass_class, seconds, outputs)

        rt.prepare()  # compile first: pass timings measure drawing
        t0 = time.perf_counter()
        rt.render(frames, observer=observe)
        total = time.perf_counter() - t0
        passes = []
        for pp in rt.plan.passes:
            snap = snapshots.get(id(pp.pass_))
            if snap is None:
                status = "skipped" if not pp.live else "idle"
                reason = pp.reason if not pp.live else f"mode {pp.pass_.mode}: not run in the captured frame"
                snap = PassCapture(pp.name, pp.pass_.pass_class, None, {}, status, reason)
            passes.append(snap)
        info = {
            "format": FORMAT, "project": project.path, "project_name": project.name,
            "project_sha256": file_hash(project.path),
            # every file the render read: the project, its libraries, shaders and includes, images, models
            "files_sha256": {os.path.relpath(f, os.path.dirname(project.path)): file_hash(f)
                             for f in dict.fromkeys([*project.files, *rt.resources.files_read]) if os.path.isfile(f)},
            "pipeline": rt.plan.pipeline.name, "size": list(rt.size), "frames": frames,
            "gl_renderer": rt.ctx.info["GL_RENDERER"], "gl_version": rt.ctx.info["GL_VERSION"],
            "lp_num_threads": os.environ.get("LP_NUM_THREADS"), "seconds_total": total,
            "diagnostics": [str(d) for d in [*project.diagnostics, *rt.diagnostics]],
            "tolerances": pass_tolerances(rt.plan.pipeline),
        }
        return Capture(passes, info)
    finally:
        rt.release()


