"""The methods of a scene, found by folder: every project file in a scene folder that declares what
the studies need is a method, so a new port is benchmarked (and budgeted) by dropping its project
into the folder. What a method declares (RENDERER attributes and constants, nauscat extensions the
studies read; the generic loader knows none of their meanings):

- `bSkyToneMapped` (BOOL): its `sky` pass holds 1 - exp(-fExposure L) rather than L;
- `bGroundToneMapped` (BOOL, optional): the same for its `ground` pass; a port whose ground is not a
  radiance the reference computes (O'Neil's textures coloured by the atmosphere) declares none, and
  its ground is not measured;
- `fGroundTexture` (FLOAT, optional): 1 draws the ground's albedo texture, 0 a uniform groundAlbedo
  (what the reference computes): the studies set it to 0 where they measure the ground;
- `scatteringOrders` (INT): the scattering orders it computes (1: single scattering; 0: all the
  method computes);
- its tunables: constants with `sweep="v1 v2 ..."`, those of one `sweepGroup` varying together (an
  atlas size follows its logical sizes).
- `bBenchView` (a PASS attribute, BOOL): true in a pass of the view the bench measures in its scene
  (the pipeline where the sky fills much of the frame); the folder's methods agree on it.

A method must also draw the scene the folder's other methods draw (the same planet and atmosphere
radii; the majority decides), and have the view's pipeline. Files that do not qualify are listed
with the reason, never dropped silently."""
from __future__ import annotations

import itertools
from collections import Counter
from dataclasses import dataclass
from pathlib import Path

from ..errors import NauscatError
from ..project import model as m

REQUIRED = ("bSkyToneMapped", "scatteringOrders")
DERIVED = ("_WIDTH", "_HEIGHT", "_STACKS")
PRODUCT_LIMIT = 36  # a method whose axes multiply to at most this many is swept in full, else one axis at a time


@dataclass(frozen=True)
class Method:
    name: str  # the file's stem
    path: str
    scene: str  # the folder's name
    sky_tone_mapped: bool
    ground_tone_mapped: bool | None  # None: the ground is not measured
    ground_texture: bool  # declares fGroundTexture
    orders: int  # as declared, with the project's own constants


@dataclass(frozen=True)
class Skipped:
    path: str
    reason: str


def _radii(project: m.Project) -> tuple[float, float] | None:
    v = project.user_values.get("RENDERER", {})
    for inner, outer in (("bottomRadius", "topRadius"), ("fInnerRadius", "fOuterRadius")):
        if inner in v and outer in v:
            return round(float(v[inner]), 9), round(float(v[outer]), 9)
    return None


def qualify(project: m.Project, pipeline: str | None) -> str | None:
    """Why a loaded project is not a method (None: it is one)."""
    values = project.user_values.get("RENDERER", {})
    missing = [n for n in REQUIRED if n not in values]
    if missing:
        return f"declares no RENDERER {' nor '.join(missing)} (what the studies read: see nauscat.studies.methods)"
    if not project.tunables:
        return "declares no tunable constants (sweep=\"v1 v2 ...\")"
    if pipeline is not None and pipeline not in {p.name for p in project.pipelines}:
        return f"has no pipeline '{pipeline}' (the view measured)"
    if _radii(project) is None:
        return "declares no atmosphere (bottomRadius/topRadius or fInnerRadius/fOuterRadius)"
    return None


def method_of(project: m.Project) -> Method:
    values = project.user_values.get("RENDERER", {})
    ground = values.get("bGroundToneMapped")
    return Method(Path(project.path).stem, str(Path(project.path).resolve()), Path(project.path).parent.name,
                  bool(values["bSkyToneMapped"]), None if ground is None else bool(ground),
                  "fGroundTexture" in values, int(values["scatteringOrders"]))


def discover(folder, pipeline: str | None = None, options=None) -> tuple[list[Method], list[Skipped]]:
    """The methods of a scene folder (sorted by name) and the project files that are not, with why;
    each loaded with the user's `options` (a LoadOptions; a define where the project has the constant)."""
    from ..errors import LoadError
    from ..project.options import LoadOptions

    options = options or LoadOptions()

    folder = Path(folder)
    if not folder.is_dir():
        raise NauscatError(f"{folder}: not a scene folder")
    loaded, skipped = [], []
    for path in sorted(folder.glob("*.xml")):
        try:
            project = options.load(str(path), only_defined=True)
        except LoadError as exc:
            first = exc.diagnostics[0].message if getattr(exc, "diagnostics", None) else str(exc)
            skipped.append(Skipped(str(path), f"does not load: {first}"))
            continue
        why = qualify(project, pipeline)
        if why:
            skipped.append(Skipped(str(path), why))
        else:
            loaded.append(project)
    if not loaded:
        return [], skipped
    scene, _ = Counter(_radii(p) for p in loaded).most_common(1)[0]
    methods = []
    for project in loaded:
        radii = _radii(project)
        if radii != scene:
            skipped.append(Skipped(project.path, f"draws another scene (radii {radii[0]:g} / {radii[1]:g}; the "
                                                 f"folder's methods draw {scene[0]:g} / {scene[1]:g})"))
        else:
            methods.append(method_of(project))
    return methods, skipped


def bench_view(project: m.Project) -> str | None:
    """The pipeline a method declares as its scene's bench view (a pass with bBenchView true)."""
    for pipeline in project.pipelines:
        if any(p.values.get("bBenchView") for p in pipeline.passes):
            return pipeline.name
    return None


def scene_views(projects) -> dict[str, str]:
    """The scene folders under `projects` whose methods declare a bench view, and that view (the one
    most of the folder's project files declare)."""
    from ..errors import LoadError
    from ..project.loader import load

    out = {}
    for folder in sorted(p for p in Path(projects).iterdir() if p.is_dir()):
        views = []
        for path in sorted(folder.glob("*.xml")):
            try:
                view = bench_view(load(str(path)))
            except LoadError:
                continue
            if view:
                views.append(view)
        if views:
            out[folder.name] = Counter(views).most_common(1)[0][0]
    return out


# ------------------------------------------------------------------------------------- the axes

def groups(project: m.Project) -> dict[str, list[m.Tunable]]:
    """The project's axes: one per sweepGroup (or ungrouped constant), in declaration order."""
    out: dict[str, list[m.Tunable]] = {}
    for t in project.tunables:
        out.setdefault(t.group or t.name, []).append(t)
    return out


def own_setting(project: m.Project) -> dict[str, float]:
    """The project's own value of every tunable constant."""
    return {t.name: float(project.constants[t.name]) for t in project.tunables}


def axes(project: m.Project, quick: bool = False) -> dict[str, list[dict[str, float]]]:
    """The settings of each axis (its constants' values, together). `quick` keeps the first of each
    sweep (its cheap end, as the sweeps are written: fewer samples, smaller tables, single scattering,
    a coarser mesh) and the project's own setting: whether something cheaper than the method as
    written is still good enough."""
    out = {}
    for key, members in groups(project).items():
        n = len(members[0].values)
        indices = list(range(n)) if not quick else [0]
        settings = [{t.name: t.values[i] for t in members} for i in indices]
        own = {t.name: float(project.constants[t.name]) for t in members}
        if quick and own not in settings:
            settings.append(own)
        out[key] = settings
    return out


def settings(project: m.Project, quick: bool = False, limit: int = PRODUCT_LIMIT) -> list[tuple[str, dict]]:
    """The settings the bench measures: every combination of the axes when there are at most `limit`,
    else the project's own setting and each axis varied alone around it. Returns (axis, defines):
    the axis varied ('' for the own setting or a combination)."""
    ax = axes(project, quick)
    own = own_setting(project)
    total = 1
    for values in ax.values():
        total *= len(values)
    if total <= limit:
        return [("", {k: v for s in combo for k, v in s.items()}) for combo in itertools.product(*ax.values())]
    out = [("", dict(own))]
    for key, values in ax.items():
        for s in values:
            if any(own[k] != v for k, v in s.items()):
                out.append((key, {**own, **s}))
    return out


def label(method: str, defines: dict[str, float], project: m.Project) -> str:
    """`method` and the axes whose setting differs from the project's own ('method' alone: as written);
    a group shows its members but the derived ones (names ending in _WIDTH, _HEIGHT or _STACKS: atlas
    sizes and sphere stacks follow the others)."""
    own = own_setting(project)
    parts = []
    for key, members in groups(project).items():
        if any(defines.get(t.name, own[t.name]) != own[t.name] for t in members):
            shown = [t for t in members if not t.name.endswith(DERIVED)] or members[:1]
            values = list(dict.fromkeys(f"{defines[t.name]:g}" for t in shown))  # equal values once
            parts.append(f"{key} {'x'.join(values)}")
    return f"{method} {', '.join(parts)}" if parts else method
