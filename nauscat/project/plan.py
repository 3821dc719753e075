"""Which passes run, in what order, what each reads and writes — and which are skipped and why.

A pass contributes when it draws to the output, or writes a texture that a contributing pass (or the
caller, through `keep`) reads. Everything else is skipped: model no more than the output needs.
No OpenGL here: `nauscat plan` prints this without a context."""
from __future__ import annotations

from dataclasses import dataclass, field

from . import model as m

OUTPUT = "output"


@dataclass
class PassPlan:
    pass_: m.Pass
    reads: list[str] = field(default_factory=list)  # qualified texture names
    writes: list[str] = field(default_factory=list)  # attachment texture names, or "output"
    live: bool = False
    reason: str = ""

    @property
    def name(self) -> str:
        return self.pass_.name


@dataclass
class Plan:
    pipeline: m.Pipeline
    passes: list[PassPlan]
    final_target: str  # "output", or the attachment shown when no pass draws to the output

    @property
    def live(self) -> list[PassPlan]:
        return [p for p in self.passes if p.live]

    def format(self) -> str:
        lines = [f"pipeline '{self.pipeline.name}': {len(self.live)} of {len(self.passes)} passes run; "
                 f"final image: {self.final_target}"]
        for i, pp in enumerate(self.passes, 1):
            p = pp.pass_
            status = "run " if pp.live else "skip"
            lines.append(f"  {i}. [{status}] {p.name} (class {p.pass_class}, mode {p.mode})")
            if p.scenes:
                lines.append(f"       scenes: {', '.join(p.scenes)}; camera: {p.camera or '-'}")
            lines.append(f"       reads:  {', '.join(pp.reads) or '-'}")
            lines.append(f"       writes: {', '.join(pp.writes) or '-'}")
            lines.append(f"       {'why:' if pp.live else 'skipped:'} {pp.reason}")
        return "\n".join(lines)


def material_textures(project: m.Project, qname: str | None) -> list[str]:
    mat = project.material(qname) if qname else None
    return [t.texture for t in mat.textures] if mat else []


def pass_reads(project: m.Project, p: m.Pass) -> list[str]:
    """Every texture the pass may sample (an over-approximation is safe: it only keeps passes alive)."""
    reads: list[str] = []
    if p.pass_class == "quad":
        if p.quad_texture:
            reads.append(p.quad_texture)
        reads += material_textures(project, p.quad_material)
    for scene_name in p.scenes:
        scene = project.scenes.get(scene_name)
        for g in scene.geometries if scene else []:
            reads += material_textures(project, f"{m.DEFAULT_LIB}::{g.material}")
    for mp in p.material_maps:
        reads += material_textures(project, mp.to_material)
    for inj in p.injection_maps:
        reads += [t.texture for t in inj.textures]
        reads += material_textures(project, inj.shader_from)
    return list(dict.fromkeys(reads))


def pass_writes(project: m.Project, p: m.Pass) -> list[str]:
    if not p.render_target:
        return [OUTPUT]
    rt = project.render_target(p.render_target)
    if rt is None:
        return []
    return [a.name for a in rt.colors] + ([rt.depth.name] if rt.depth else [])


def make_plan(project: m.Project, pipeline: str | None = None, keep: tuple[str, ...] = ()) -> Plan:
    pl = project.get_pipeline(pipeline)
    plans = [PassPlan(p, pass_reads(project, p), pass_writes(project, p)) for p in pl.passes]
    runnable = [pp for pp in plans if pp.pass_.mode != "DONT_RUN"]
    for pp in plans:
        if pp.pass_.mode == "DONT_RUN":
            pp.reason = "mode DONT_RUN"
    keep_set = set(keep)
    final = OUTPUT
    output_writers = [pp for pp in runnable if OUTPUT in pp.writes]
    if not output_writers and runnable:
        # nothing draws to the window: show the last pass's first attachment, as a user would expect
        last = runnable[-1]
        final = last.writes[0] if last.writes else OUTPUT
        keep_set.add(final)
    for pp in output_writers:
        hidden_by = _overdrawn_by(project, pp, runnable)
        if hidden_by is not None:
            pp.reason = (f"its output is cleared and redrawn by pass '{hidden_by.name}' every frame before anyone "
                         "sees it")
            continue
        pp.live = True
        pp.reason = "draws to the output"
    # propagate: a pass is needed when it writes what a needed pass (or the caller) reads
    changed = True
    while changed:
        changed = False
        needed = set(keep_set)
        for pp in runnable:
            if pp.live:
                needed.update(pp.reads)
        for pp in runnable:
            if pp.live:
                continue
            wanted = [w for w in pp.writes if w in needed]
            if wanted:
                pp.live = True
                readers = [q.name for q in runnable if q.live and set(q.reads) & set(wanted)]
                pp.reason = f"writes {', '.join(wanted)}" + (f", read by {', '.join(readers)}" if readers
                                                              else ", requested")
                changed = True
    for pp in runnable:
        if not pp.live and not pp.reason:
            pp.reason = (f"nobody reads what it writes ({', '.join(pp.writes) or 'nothing'}) and it does not draw "
                         "to the output")
    return Plan(pl, plans, final)


def _overdrawn_by(project: m.Project, pp: PassPlan, runnable: list[PassPlan]) -> PassPlan | None:
    """A later always-running output pass that clears colour over the same viewport hides this one."""
    later = runnable[runnable.index(pp) + 1:]
    for q in later:
        if OUTPUT not in q.writes:
            continue
        p, qp = pp.pass_, q.pass_
        if (qp.mode == "RUN_ALWAYS" and qp.values["COLOR_CLEAR"] and qp.values["DEPTH_CLEAR"]
                and project.effective_viewport(qp) == project.effective_viewport(p) and p.mode in ("RUN_ALWAYS", "RUN_ONCE", "SKIP_FIRST_FRAME",
                                                             "RUN_EVEN", "RUN_ODD")):
            return q
        return None
    return None
