"""The order of a frame: which pipeline draws (RUN_ALL hands on from one to the next, each for its
frameCount frames or until its testScript says false, as Nau3D's renderManager does), and each pass
with its scripts and run mode (preScript, RUN_IF once or RUN_WHILE again and again, postScript)."""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from ...passes import PassClass
from ...project import model as m
from ...project.plan import Plan
from ..resources.store import Target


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


def runs_this_frame(p: m.Pass, f: int) -> bool:
    """Whether pass `p`'s run mode draws it on its pipeline's frame `f`."""
    mode = p.mode
    return (mode == "RUN_ALWAYS" or (mode == "RUN_ONCE" and f == 0) or (mode == "SKIP_FIRST_FRAME" and f > 0)
            or (mode == "RUN_EVEN" and f % 2 == 0) or (mode == "RUN_ODD" and f % 2 == 1))


class Sequencer:
    """Steps a runtime's pipelines (`rt.sequence`, `rt.current`, `rt.finished`) and runs its passes
    with their scripts; `execute(run)` runs one pass itself."""

    def __init__(self, rt, execute):
        self.rt = rt
        self.execute = execute
        self.last_pass: m.Pass | None = None

    def now(self) -> PipelineRun | None:
        """The pipeline this frame draws: its preScript on its first frame, its testScript every frame;
        a pipeline that has ended (its frames done, or its test said false, which runs its postScript)
        hands the frame to the next one (RUN_ALL), so every frame draws while a pipeline is left."""
        rt = self.rt
        while rt.current < len(rt.sequence):
            pr = rt.sequence[rt.current]
            if not pr.ended and (not pr.pipeline.scripts or self._pipeline_scripts(pr)):
                rt.renderer_values["FRAME_COUNT"] = pr.frame
                return pr
            rt.current += 1
        rt.finished = True  # Nau3D exits here; nauscat keeps the last image
        return None

    def end(self, pr: PipelineRun) -> None:
        pr.ended = True
        if "post" in pr.pipeline.scripts:
            self.rt.scripts().call(pr.pipeline.scripts["post"], None)

    def _pipeline_scripts(self, pr: PipelineRun) -> bool:
        """Pipeline scripts: preScript on the pipeline's first frame, testScript every frame (False
        ends the pipeline, and its postScript runs once). Whether the pipeline draws this frame."""
        scripts = self.rt.scripts()
        self.rt.renderer_values["FRAME_COUNT"] = pr.frame
        if pr.frame == 0 and "pre" in pr.pipeline.scripts and not pr.started:
            pr.started = True
            scripts.call(pr.pipeline.scripts["pre"], None)
        if "test" in pr.pipeline.scripts and not scripts.call(pr.pipeline.scripts["test"], None):
            self.end(pr)
            return False
        return True

    def run_pass(self, run: PassRun) -> None:
        """A pass with its scripts: preScript, then (RUN_IF) once if the test says so, or (RUN_WHILE)
        again and again while it does, then postScript."""
        p = run.pass_
        self.last_pass = p
        if not p.scripts:
            self.execute(run)
            return
        from ..scripting.scripts import MAX_WHILE, ScriptError

        scripts = self.rt.scripts()
        if "pre" in p.scripts:
            scripts.call(p.scripts["pre"], p)
        test = p.scripts.get("test")
        if test is None:
            self.execute(run)
        elif test.test_mode == "RUN_IF":
            if scripts.call(test, p):
                self.execute(run)
        else:
            for _ in range(MAX_WHILE):
                if not scripts.call(test, p):
                    break
                self.execute(run)
            else:
                raise ScriptError(f"testScript '{test.function}' (RUN_WHILE) was still true after {MAX_WHILE} runs",
                                  test.loc)
        if "post" in p.scripts:
            scripts.call(p.scripts["post"], p)

    def current_pass(self) -> m.Pass | None:
        """PASS CURRENT outside a pass (pipeline scripts): the pass that ran last, else the first."""
        rt = self.rt
        pr = rt.sequence[min(rt.current, len(rt.sequence) - 1)]
        return self.last_pass or (pr.pipeline.passes[0] if pr.pipeline.passes else None)

    def current_camera(self) -> str | None:
        """CAMERA CURRENT outside a pass (pipeline scripts): the pipeline's default camera, else its last
        pass's camera (Nau3D's Pipeline::getDefaultCameraName)."""
        rt = self.rt
        pl = rt.sequence[min(rt.current, len(rt.sequence) - 1)].pipeline
        return pl.default_camera or next((p.camera for p in reversed(pl.passes) if p.camera), None)
