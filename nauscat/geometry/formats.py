"""Which reader reads which model file, by name (constants only: the loader checks a project's model
files against this table without reading them)."""
from __future__ import annotations

import os

# Assimp (assimp-py): the formats Nau3D's File::getType sends to Assimp, and the others Assimp reads
ASSIMP_FORMATS = (".3ds", ".dae", ".fbx", ".blend", ".ply", ".lwo", ".lws", ".lxo", ".stl", ".cob", ".scn", ".x",
                  ".ase", ".ms3d", ".md2", ".md3", ".md5mesh", ".mdl", ".off", ".ac", ".ac3d", ".irr", ".irrmesh",
                  ".nff", ".xgl", ".zgl", ".gltf", ".glb", ".3mf", ".x3d", ".b3d", ".csm", ".ogex", ".iqm", ".q3o",
                  ".q3s", ".smd", ".ter", ".hmp", ".dxf", ".mesh")
# extension -> the reader: a module of nauscat.geometry with KIND (what it reads, for messages),
# SWAPS_YZ (whether it honours SWAP_YZ) and read_model(path, read, swap_yz, warnings, quotable, room).
# nauscat's own readers: OBJ (better located errors), Ogre XML meshes (Nau3D's material names) and
# Nau3D's own binary models (nbo.py); everything else through Assimp. A new format is a module and a line here.
READERS = {".obj": "obj", ".mesh.xml": "ogre", ".xml": "ogre", ".nbo": "nbo", **dict.fromkeys(ASSIMP_FORMATS, "assimp")}
OWN_FORMATS = tuple(ext for ext, reader in READERS.items() if reader != "assimp")
# named, and refused with the reason
REFUSED_FORMATS = {
    ".cbo": "Nau3D's older binary model format, which nauscat does not read",
    ".patch": "Nau3D's Bezier patch format (for tessellation passes), which nauscat does not read",
}
SUPPORTED_FORMATS = tuple(READERS)


def model_extension(path: str) -> str:
    """'.mesh.xml' for an Ogre XML mesh, else the lower-case last extension ('' when there is none)."""
    low = os.path.basename(path).lower()
    if low.endswith(".mesh.xml"):
        return ".mesh.xml"
    return os.path.splitext(low)[1]


def reader_of(path: str) -> str | None:
    """The reader (a module name: 'obj', 'ogre', 'nbo', 'assimp') of a model file nauscat reads; None otherwise."""
    return READERS.get(model_extension(path))
