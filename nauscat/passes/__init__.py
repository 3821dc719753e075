"""Pass classes, one module each (Falcor's pass contract, Nau3D's class names).

A pass class declares its XML schema (the child tags its passes take, what they need, its own parsed
fields in `Pass.data` and its own PASS attributes), says what a pass reads and writes (for the plan),
and executes a frame through a PassContext (render/execution/passctx.py: draw items, drawing into the
pass's target, dispatch, materials, the runtime's cameras and lights). A new pass class is one module
plus one line in `CLASSES` (or one `nauscat.project.classes.register` call from elsewhere); importing
this package registers them in the project layer's table, which the loader and the plan consult. This
package imports no OpenGL: everything GL is behind the PassContext."""
from __future__ import annotations

from ..project import classes as _table
from .base import PassClass
from .compute import ComputePass
from .default import DefaultPass
from .depthmap import DepthMapPass
from .quad import QuadPass

CLASSES: dict[str, PassClass] = {
    "default": DefaultPass(),
    "quad": QuadPass(),
    "depthmap": DepthMapPass(),
    "depthmap2": DepthMapPass("depthmap2"),  # Nau3D's plugin of the same pass
    "compute": ComputePass(),
}

for _name, _cls in CLASSES.items():
    _table.register(_name, _cls)


def get(name: str) -> PassClass | None:
    return CLASSES.get(name)
