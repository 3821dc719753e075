"""Models through Assimp (the `assimp-py` package, whose wheel carries the library), read as Nau3D's
own AssimpLoader reads them (nau/src/nau/loader/assimpLoader.cpp):

- Assimp's `TargetRealtime_Quality` post-processing: triangulated, identical vertices joined, smooth
  normals generated where the file has none, invalid data removed, meshes sorted by primitive type
  (tangents are computed as the OBJ reader does, from the texture coordinates; see `_flags`);
- only triangle meshes are drawn (a mesh of points or lines is reported, not drawn);
- a mesh's material is named as Assimp names it (`Default` when the name is empty), with its
  diffuse, ambient, specular and emissive colours and shininess where the file gives them, its
  diffuse texture in unit 0, height map in unit 1 and normal map in unit 2;
- `SWAP_YZ` maps (x, y, z) to (x, -z, y) on the mesh's own vertices and normals, before the node
  transforms, exactly where Nau3D applies it;
- every node's mesh is placed by the node's transform accumulated from the root (here baked into the
  vertices, so a mesh two nodes name is drawn twice).

Assimp runs in a process of its own on a private folder holding only the model and the files it names
that nauscat has read through the project's access rule (geometry/assimp_process.py): it never opens
a file the rule has not passed, cannot block on a FIFO, and a model that crashes it is a located
error, not the caller's death."""
from __future__ import annotations

import os
from typing import Callable

import numpy as np

from ..errors import Diagnostic, LoadError, Location
from .mesh import Mesh, MtlMaterial, tangents

DEFAULT_ASSIMP_MATERIAL = "Default"  # Nau3D's name when Assimp gives a material no name
# Assimp's texture types and the units Nau3D binds them to
TEXTURE_UNITS = {"DIFFUSE": 0, "HEIGHT": 1, "NORMALS": 2}


def _flags(ai) -> int:
    """aiProcessPreset_TargetRealtime_Quality, Nau3D's choice, without CalcTangentSpace (see above) and
    without FindDegenerates: the Assimp in assimp-py refuses Nau3D's own Teapot.3ds with it ("Mesh
    processing assumes triangulated faces"), and a degenerate triangle draws nothing anyway."""
    names = ("Triangulate", "GenSmoothNormals", "JoinIdenticalVertices", "ImproveCacheLocality",
             "LimitBoneWeights", "RemoveRedundantMaterials", "SplitLargeMeshes", "GenUVCoords", "SortByPType",
             "FindInvalidData")
    flags = 0
    for n in names:
        flags |= getattr(ai, f"Process_{n}")
    return flags


def swap_yz(v: np.ndarray) -> np.ndarray:
    """Nau3D's SWAP_YZ on an (N, 3) array: (x, y, z) -> (x, -z, y)."""
    return np.stack([v[:, 0], -v[:, 2], v[:, 1]], axis=1)


def import_bytes(path: str, data: bytes, quotable: bool = True, read: Callable[[str, str], bytes] | None = None):
    """Assimp's scene for the model `path` whose bytes are `data` (see the module docstring); `read`
    reads the files the model names (a glTF's buffers) through the project's access rule."""
    try:
        import assimp_py as ai
    except ImportError:  # pragma: no cover - assimp-py is a core dependency
        raise LoadError(f"cannot read model {path}: the assimp-py package (Assimp) is not installed; "
                        "pip install assimp-py", Location(path_override=path)) from None
    from .assimp_process import read_scene

    return read_scene(path, data, _flags(ai), read, quotable)


KIND = "an Assimp model"  # what this reader reads (models.py's messages)
SWAPS_YZ = True  # whether SWAP_YZ applies (Nau3D: its Assimp loader only)


def read_model(path, read, swap_yz, warnings, quotable, room):
    """The entry models.py calls (formats.READERS): `read(path, what)` gives a file's bytes (the
    model's, and those of the files it names)."""
    return load_assimp(path, read(path, "model"), swap_yz, warnings, quotable, room, read)


def load_assimp(path: str, data: bytes, swap: bool = False, warnings: list[str] | None = None,
                quotable: bool = True, room: Callable[[int, str], None] | None = None,
                read: Callable[[str, str], bytes] | None = None) -> tuple[list[Mesh], dict[str, MtlMaterial]]:
    """Meshes (one per drawn node mesh, transforms baked in) and their materials by name.
    `room(nbytes, what)` is asked before the vertex arrays are built (it raises when they do not
    fit the memory that is left)."""
    scene = import_bytes(path, data, quotable, read)
    where = Location(path_override=path)
    def warn(msg: str) -> None:
        if warnings is not None:
            warnings.append(str(Diagnostic("warning", msg, where)))
    if not scene.meshes:
        raise LoadError(f"model {path} has no meshes (Assimp read it, but found nothing to draw)", where)
    materials: dict[str, MtlMaterial] = {}
    material_names = [_material(path, mat, materials, warn) for mat in scene.materials]
    placements = _placements(scene.root_node)
    drawn: dict[int, list[np.ndarray]] = {}
    for index, matrix in placements:
        drawn.setdefault(index, []).append(matrix)
    total = 0
    for index, mats in drawn.items():
        mesh = scene.meshes[index]
        total += mesh.num_vertices * (4 + 3 + 2 + 4) * 4 * len(mats) + mesh.num_indices * 4 * len(mats)
    if room is not None:
        room(total, f"the vertex arrays of model {path}")
    meshes: list[Mesh] = []
    skipped = 0
    for index, mats in drawn.items():
        src = scene.meshes[index]
        if src.num_faces == 0 or src.num_indices != 3 * src.num_faces:
            skipped += 1  # points or lines: Nau3D draws triangle meshes only
            continue
        base = _mesh(src, material_names, index, swap)
        for k, matrix in enumerate(mats):
            placed = base if np.allclose(matrix, np.eye(4)) else base.transformed(matrix)
            if len(mats) > 1:
                placed = Mesh(f"{base.name}#{k}", placed.material, placed.primitive, placed.attributes,
                              placed.indices)
            meshes.append(placed)
    if skipped:
        warn(f"{skipped} mesh(es) of points or lines are not drawn (Nau3D draws the triangle meshes of a model)")
    unplaced = len(scene.meshes) - len(drawn)
    if unplaced:
        warn(f"{unplaced} mesh(es) are not placed by any node of the model's scene, so they are not drawn")
    if not meshes:
        raise LoadError(f"model {path} has no triangle meshes to draw", where)
    return meshes, materials


def _placements(root) -> list[tuple[int, np.ndarray]]:
    """(mesh index, node-to-model matrix) for every mesh every node names, depth first."""
    out = []
    stack = [(root, np.eye(4))]
    while stack:
        node, parent = stack.pop()
        matrix = parent @ np.asarray(node.transformation, dtype=np.float64).reshape(4, 4)
        for index in node.mesh_indices:
            out.append((int(index), matrix))
        for child in reversed(node.children):
            stack.append((child, matrix))
    return out


def _mesh(src, material_names: list[str], index: int, swap: bool) -> Mesh:
    n = src.num_vertices
    pos3 = src.vertices.astype(np.float64)
    normal = src.normals.astype(np.float64) if src.normals is not None else np.zeros((n, 3))
    if swap:
        pos3, normal = swap_yz(pos3), swap_yz(normal)
    pos = np.ones((n, 4), np.float32)
    pos[:, :3] = pos3
    attrs = {"position": pos, "normal": normal.astype(np.float32)}
    if src.texcoords is not None and src.texcoords.shape[1] >= 1:
        uv = src.texcoords[:, :2]
        if src.uv_components < 2 or uv.shape[1] < 2:
            uv = np.hstack([uv[:, :1], np.zeros((n, 1), np.float32)])
        attrs["texCoord0"] = np.ascontiguousarray(uv, dtype=np.float32)
    else:
        attrs["texCoord0"] = np.zeros((n, 2), np.float32)
    if src.colors is not None:
        attrs["color"] = np.array(src.colors, dtype=np.float32)
    indices = np.array(src.indices, dtype=np.uint32).reshape(-1)
    if src.texcoords is not None and len(indices):
        attrs["tangent"] = tangents(pos3, attrs["normal"].astype(np.float64),
                                     attrs["texCoord0"].astype(np.float64), indices)
    material = material_names[src.material_index] if 0 <= src.material_index < len(material_names) \
        else DEFAULT_ASSIMP_MATERIAL
    return Mesh(src.name or f"mesh{index}", material, "TRIANGLES", attrs, indices)


def _colour(values, default):
    if not values:
        return default
    v = [float(x) for x in values]
    return (v[0], v[1], v[2], v[3] if len(v) > 3 else 1.0)


def _material(path: str, mat: dict, materials: dict[str, MtlMaterial], warn) -> str:
    name = str(mat.get("NAME") or "") or DEFAULT_ASSIMP_MATERIAL
    if name in materials:
        return name
    out = MtlMaterial(name, source=path)
    out.diffuse = _colour(mat.get("COLOR_DIFFUSE"), out.diffuse)
    out.ambient = _colour(mat.get("COLOR_AMBIENT"), out.ambient)
    out.specular = _colour(mat.get("COLOR_SPECULAR"), out.specular)
    out.emission = _colour(mat.get("COLOR_EMISSIVE"), out.emission)
    if mat.get("SHININESS") is not None:
        out.shininess = float(mat["SHININESS"])
    folder = os.path.dirname(path)
    for kind, unit in TEXTURE_UNITS.items():
        files = (mat.get("TEXTURES") or {}).get(kind)
        if not files:
            continue
        file = str(files[0])
        if file.startswith("*"):
            warn(f"material '{name}' has an embedded {kind.lower()} texture ('{file}'), which nauscat does not "
                 "read; it is drawn without it")
            continue
        full = os.path.abspath(os.path.join(folder, file.replace("\\", "/")))
        if unit == 0:
            out.diffuse_texture = full
        else:
            out.extra_textures[unit] = full
    materials[name] = out
    return name
