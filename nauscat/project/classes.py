"""The table of pass classes the loader and the plan consult. The classes themselves live in
`nauscat.passes` (one module each), which registers them here: the project layer asks the table, it
never imports a class. The provider package is imported on the table's first lookup (not when nauscat
is imported, so that `nauscat --help` loads no numpy)."""
from __future__ import annotations

import difflib
import importlib

CLASSES: dict[str, object] = {}  # class name -> pass class (nauscat.passes.base.PassClass)

# classes Nau3D knows that nauscat refuses, and why
REFUSED = {
    "mesh": "mesh-shader passes need GL_NV_mesh_shader, which llvmpipe and nauscat do not provide",
    "profiler": "profiler passes draw Nau3D's GUI profiler, which nauscat has no equivalent for",
    "rt": "rt passes need NVIDIA OptiX 7",
    "optix": "optix passes need NVIDIA OptiX (legacy)",
    "optixPrime": "optixPrime passes need NVIDIA OptiX Prime",
    "embree": "embree passes need an Embree plugin that Nau3D itself does not register",
    "geometryPI": "geometryPI is a Nau3D plugin pass (C++ DLL)",
}


PROVIDER = "nauscat.passes"  # the package whose import registers the classes


def register(name: str, cls) -> None:
    """Add a pass class (nauscat.passes registers its own; a program may add more)."""
    CLASSES[name] = cls
    REFUSED.pop(name, None)


def unregister(name: str) -> None:
    CLASSES.pop(name, None)


def table() -> dict[str, object]:
    """The registered classes, importing their provider on the first call (also when a program
    registered a class of its own before)."""
    importlib.import_module(PROVIDER)
    return CLASSES


def get(name: str):
    return table().get(name)


def refusal(pass_name: str, class_name: str) -> str:
    """Why a pass of this class cannot be loaded, naming the classes nauscat runs."""
    runs = ", ".join(table())
    if class_name in REFUSED:
        return f"pass '{pass_name}' of class '{class_name}' cannot run: {REFUSED[class_name]}; nauscat runs classes: {runs}"
    close = difflib.get_close_matches(class_name, list(CLASSES), n=1, cutoff=0.6)
    hint = f" (did you mean '{close[0]}'?)" if close else ""
    return (f"pass class '{class_name}' is unknown{hint}; valid: {runs} (recognised but unsupported: "
            f"{', '.join(REFUSED)})")
