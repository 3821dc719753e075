"""Geometry on the CPU: meshes, Nau3D's built-in primitives, terrains and the model readers (OBJ/MTL and
Ogre XML of our own, everything else through Assimp); numpy only, no GL."""
from .formats import ASSIMP_FORMATS, SUPPORTED_FORMATS, model_extension, reader_of
from .mesh import Mesh, MtlMaterial, smooth_normals
from .models import load_model
from .mtl import load_mtl
from .obj import DEFAULT_OBJ_MATERIAL, load_obj, unitize_meshes
from .primitives import DEFAULT_MATERIAL, axis, box, grid, sphere, square
from .terrain import luminance, terrain_bytes, terrain_mesh

__all__ = [
    "Mesh", "MtlMaterial", "smooth_normals",
    "ASSIMP_FORMATS", "SUPPORTED_FORMATS", "model_extension", "reader_of", "load_model",
    "DEFAULT_OBJ_MATERIAL", "load_mtl", "load_obj", "unitize_meshes",
    "DEFAULT_MATERIAL", "axis", "box", "grid", "sphere", "square",
    "luminance", "terrain_bytes", "terrain_mesh",
]
