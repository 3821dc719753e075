"""The command line's Nau3D side: `validate --nau3d` (what Nau3D does not read) and `export --nau3d`."""
from __future__ import annotations

import os

from .messages import EXIT_OK, print_diagnostics, say


def nau3d_listing(project) -> int:
    """Print one located warning per construct Nau3D does not read; return how many."""
    from ..nau3d.constructs import find_constructs

    found = find_constructs(project)
    print_diagnostics([c.diagnostic() for c in found])
    kinds: dict[str, int] = {}
    for c in found:
        kinds[c.kind] = kinds.get(c.kind, 0) + 1
    summary = ", ".join(f"{n} {k}" for k, n in kinds.items()) or "none: a plain Nau3D project"
    say(f"{project.path and os.path.relpath(project.path)}: Nau3D does not read {len(found)} construct(s): {summary}")
    return len(found)


def export(project, args, pipeline: str | None) -> int:
    """`export --nau3d`: `project` as the command line loaded it."""
    from ..nau3d.export import export_nau3d

    print_diagnostics(project.diagnostics)
    target, notes = export_nau3d(project, args.output, size=args.size, defines=dict(args.define),
                                 pipeline=pipeline)
    print_diagnostics(notes)
    say(f"wrote {target}: a plain Nau3D project (pipeline '{pipeline or project.active_pipeline}', "
        f"{(args.size or (project.width, project.height))[0]}x{(args.size or (project.width, project.height))[1]})")
    return EXIT_OK
