"""nauscat: a Nau3D-style XML scene runtime on moderngl, built to port and check atmospheric
scattering shaders.

    project = nauscat.load("projects/demo/demo.xml")
    with nauscat.Runtime(project, size=(256, 256)) as rt:
        image = rt.render().read()          # (H, W, 4) uint8, top row first
    result = nauscat.compare("a.xml", "b.xml")   # pass-by-pass comparison of two ports
"""
from __future__ import annotations

__version__ = "0.1.0"

ERRORS = ("NauscatError", "LoadError", "ShaderError", "GLError", "Diagnostic", "Location")


def __getattr__(name):
    # imported on first use: `nauscat --help` loads neither numpy nor the project layer, and loading and
    # validating never touch OpenGL (the pass classes register with the project layer on its first lookup)
    if name in ERRORS:
        from . import errors

        return getattr(errors, name)
    if name in ("load", "load_library"):
        from .project import loader

        return getattr(loader, name)
    if name == "make_plan":
        from .project.plan import make_plan

        return make_plan
    if name == "Runtime":
        from .render.execution.runtime import Runtime

        return Runtime
    if name in ("compare", "Comparison", "Tolerance", "Mapping"):
        from . import comparison

        return getattr(comparison, name)
    raise AttributeError(name)


__all__ = ["load", "load_library", "make_plan", "Runtime", "compare", "Comparison", "Tolerance", "Mapping",
           "NauscatError", "LoadError", "ShaderError", "GLError", "Diagnostic", "Location", "__version__"]
