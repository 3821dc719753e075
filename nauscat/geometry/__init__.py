"""Geometry on the CPU: meshes, Nau3D's built-in primitives and the OBJ/MTL loader (numpy only)."""
from .mesh import Mesh, MtlMaterial
from .obj import DEFAULT_OBJ_MATERIAL, load_mtl, load_obj, unitize_meshes
from .primitives import DEFAULT_MATERIAL, axis, box, grid, sphere, square

__all__ = [
    "Mesh", "MtlMaterial",
    "DEFAULT_OBJ_MATERIAL", "load_mtl", "load_obj", "unitize_meshes",
    "DEFAULT_MATERIAL", "axis", "box", "grid", "sphere", "square",
]
