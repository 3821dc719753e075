"""Nau3D's own binary model format, `.nbo`, read as Nau3D's CBOLoader::loadScene reads it
(nau/src/nau/loader/cboLoader.cpp); every number little-endian, 32-bit:

    file      := u32 nMaterials, material * nMaterials, string sceneType, scene
    string    := u32 n, n bytes, one NUL            (Nau3D reads it into a 1024-byte buffer)
    material  := string name, f32[4] ambient, specular, diffuse, emission, f32 shininess,
                 string texture * 8                 ("<no texture>", or a path relative to the file)
    scene     := u32 nObjects, object * nObjects    (any sceneType but "OctreeByMatScene")
    object    := string objectType, string name, specific, string boundingVolumeType ("BoundingBox"),
                 u32 nPoints, f32[3] * nPoints, f32[16] transform (column-major),
                 string renderableName, [renderable: only the first time a name appears, and not for
                 "NULLOBJECT"]
    specific  := nothing for "SimpleObject" and "Geometry"; i32 childCount, nodeId, depth for "OctreeNode"
    renderable:= string renderableType, vertexData, u32 nGroups, (string material, indexData) * nGroups
    vertexData:= u32 nArrays, (string attribute, u32 n, f32[4] * n) * nArrays, u32 (unused, 0)
    indexData := u32 (unused), u32 n, u32 * n
    octree    := f32[6] bounds, string name, node   (sceneType "OctreeByMatScene")
    node      := f32[12] bounds, u32 nMeshes, (string key, string name, f32[6] bounds, f32[16] transform,
                 string renderableName, vertexData, string material, indexData) * nMeshes,
                 i32 childCount, i32 nodeId, i32 depth, node * childCount

The file is untrusted: every count, size and index is checked against the bytes that are left (or the
vertices there are) before anything is built, so a truncated or hostile file is a located error (the
byte offset where it stops making sense), never a crash, a hang or a large allocation. Arrays are
views of the file's own bytes, copied once into their final dtype."""
from __future__ import annotations

import os
import struct
from typing import Callable

import numpy as np

from ..errors import Diagnostic, LoadError, Location
from .mesh import Mesh, MtlMaterial

# VertexData::Syntax, Nau3D's vertex attribute names
ATTRIBUTES = ("position", "normal", "color", "texCoord0", "texCoord1", "texCoord2", "texCoord3", "tangent",
              "bitangent", "triangleID", "custom0", "custom1", "custom2", "custom3", "custom4", "custom5", "index")
# how many of an attribute's four floats nauscat's meshes keep (the rest keep all four)
WIDTH = {"normal": 3, "texCoord0": 2, "texCoord1": 2, "texCoord2": 2, "texCoord3": 2}
OBJECT_TYPES = ("SimpleObject", "Geometry", "OctreeNode")  # SceneObjectFactory::Create
NO_TEXTURE = "<no texture>"
TEXTURE_SLOTS = 8
MAX_STRING = 1023  # Nau3D's buffer is 1024 bytes with the NUL
MAX_DEPTH = 32  # an octree deeper than this is refused (Nau3D's octrees stop far earlier)


class Reader:
    """Bounds-checked little-endian reads over the file's bytes."""

    def __init__(self, path: str, data: bytes):
        self.path, self.data, self.pos = path, memoryview(data), 0

    def fail(self, message: str, at: int | None = None):
        raise LoadError(f"model {self.path}: .nbo: {message} (at byte {self.pos if at is None else at} of "
                        f"{len(self.data)})", Location(path_override=self.path))

    def take(self, n: int, what: str) -> memoryview:
        if n < 0 or self.pos + n > len(self.data):
            self.fail(f"the file ends inside {what}: {n} byte(s) needed, {len(self.data) - self.pos} left")
        out = self.data[self.pos:self.pos + n]
        self.pos += n
        return out

    def u32(self, what: str) -> int:
        return struct.unpack("<I", self.take(4, what))[0]

    def i32(self, what: str) -> int:
        return struct.unpack("<i", self.take(4, what))[0]

    def floats(self, n: int, what: str) -> np.ndarray:
        return np.frombuffer(self.take(4 * n, what), dtype="<f4")

    def count(self, what: str, each: int) -> int:
        """A u32 count of items at least `each` bytes long: refused when the rest of the file cannot hold it."""
        at = self.pos
        n = self.u32(f"the count of {what}")
        if n * each > len(self.data) - self.pos:
            self.fail(f"{n} {what} cannot fit in the {len(self.data) - self.pos} byte(s) left", at)
        return n

    def string(self, what: str) -> str:
        at = self.pos
        n = self.u32(f"the length of {what}")
        if n > MAX_STRING:
            self.fail(f"{what} is {n} bytes long; Nau3D's limit is {MAX_STRING}", at)
        raw = bytes(self.take(n + 1, what))
        if raw[-1] != 0:
            self.fail(f"{what} does not end with a NUL byte", self.pos - 1)
        text = raw[:-1].split(b"\0", 1)[0]
        return text.decode("utf-8", errors="replace")


KIND = "an .nbo model"  # what this reader reads (models.py's messages)
SWAPS_YZ = False  # whether SWAP_YZ applies (Nau3D: its Assimp loader only)


def read_model(path, read, swap_yz, warnings, quotable, room):
    """The entry models.py calls (formats.READERS): `read(path, what)` gives a file's bytes."""
    return load_nbo(path, read(path, "model"), warnings, room)


def load_nbo(path: str, data: bytes, warnings: list[str] | None = None,
             room: Callable[[int, str], None] | None = None) -> tuple[list[Mesh], dict[str, MtlMaterial]]:
    """(meshes, materials by name) of the `.nbo` file `path` whose bytes are `data` (read through the
    project's access rule). A texture a material names is a path beside the file; it is only named
    here, and read later through the same rule as every texture."""
    if room is not None:
        room(2 * len(data), f"the vertex arrays of model {path}")  # views, then one copy into final dtypes
    r = Reader(path, data)
    materials: dict[str, MtlMaterial] = {}
    for _ in range(r.count("materials", 4 + 1 + 17 * 4 + TEXTURE_SLOTS * 5)):
        mat = read_material(r, os.path.dirname(os.path.abspath(path)))
        materials[mat.name] = mat
    scene_type = r.string("the scene type")
    meshes: list[Mesh] = []
    if scene_type == "OctreeByMatScene":
        r.floats(6, "the scene's bounding box")
        r.string("the octree's name")
        read_octree_node(r, meshes, 0)
    else:
        read_objects(r, meshes)
    if r.pos != len(r.data) and warnings is not None:
        warnings.append(str(Diagnostic("warning", f".nbo: {len(r.data) - r.pos} byte(s) after the scene's end "
                                       f"(at byte {r.pos}) are not read (Nau3D does not read them either)",
                                       Location(path_override=path))))
    return meshes, materials


def read_material(r: Reader, folder: str) -> MtlMaterial:
    name = r.string("a material's name")
    c = r.floats(17, f"material '{name}''s colours").astype(float)
    mat = MtlMaterial(name, ambient=tuple(c[0:4]), specular=tuple(c[4:8]), diffuse=tuple(c[8:12]),
                      emission=tuple(c[12:16]), shininess=float(c[16]), source=r.path)
    for unit in range(TEXTURE_SLOTS):
        tex = r.string(f"material '{name}''s texture {unit}")
        if tex == NO_TEXTURE or not tex:
            continue
        full = os.path.abspath(os.path.join(folder, tex.replace("\\", "/")))  # File::GetFullPath(path, name)
        if unit == 0:
            mat.diffuse_texture = full
        else:
            mat.extra_textures[unit] = full
    return mat


def read_objects(r: Reader, meshes: list[Mesh]) -> None:
    """The scene objects of a plain (not octree-by-material) scene; a renderable named twice is shared."""
    shared: dict[str, list[Mesh]] = {}
    for _ in range(r.count("scene objects", 4 * 5 + 4 + 64)):
        at = r.pos
        kind = r.string("an object's type")
        if kind not in OBJECT_TYPES:
            r.fail(f"object type '{kind}' is not one Nau3D makes; valid: {', '.join(OBJECT_TYPES)}", at)
        name = r.string("an object's name")
        if kind == "OctreeNode":
            r.take(12, f"octree node '{name}''s child count, id and depth")
        at = r.pos
        volume = r.string(f"object '{name}''s bounding volume type")
        if volume != "BoundingBox":
            r.fail(f"bounding volume '{volume}' of object '{name}' is not one Nau3D makes; valid: BoundingBox", at)
        at = r.pos
        points = r.count(f"object '{name}''s bounding box points", 12)
        if points > 3:  # Nau3D's BoundingBox holds three points; it would write past them
            r.fail(f"object '{name}''s bounding box has {points} points; a BoundingBox has at most 3", at)
        r.floats(3 * points, f"object '{name}''s bounding box")
        matrix = r.floats(16, f"object '{name}''s transform").astype(np.float64).reshape(4, 4).T
        renderable = r.string(f"object '{name}''s renderable name")
        if renderable == "NULLOBJECT":
            continue
        if renderable not in shared:
            r.string(f"renderable '{renderable}''s type")
            attributes = read_vertex_data(r, renderable)
            groups = []
            for _ in range(r.count(f"renderable '{renderable}''s material groups", 5 + 8)):
                material = r.string(f"a material group's name in renderable '{renderable}'")
                groups.append((material, read_index_data(r, renderable, material, attributes)))
            shared[renderable] = [Mesh(f"{renderable}:{mat}", mat, "TRIANGLES", attributes, idx)
                                  for mat, idx in groups if len(idx)]
        for mesh in shared[renderable]:
            placed = mesh if np.array_equal(matrix, np.eye(4)) else mesh.transformed(matrix)
            meshes.append(Mesh(f"{name}:{mesh.name}", mesh.material, mesh.primitive, placed.attributes,
                               placed.indices))


def read_octree_node(r: Reader, meshes: list[Mesh], depth: int) -> None:
    if depth > MAX_DEPTH:
        r.fail(f"the octree is deeper than {MAX_DEPTH} levels")
    r.floats(12, "an octree node's bounding boxes")
    for _ in range(r.count("an octree node's meshes", 2 * 5 + 88 + 5 + 4 + 5 + 8)):
        r.string("an octree mesh's key")
        name = r.string("an octree mesh's name")
        r.floats(6, f"octree mesh '{name}''s bounding box")
        matrix = r.floats(16, f"octree mesh '{name}''s transform").astype(np.float64).reshape(4, 4).T
        renderable = r.string(f"octree mesh '{name}''s renderable name")
        attributes = read_vertex_data(r, renderable)
        material = r.string(f"octree mesh '{name}''s material")
        indices = read_index_data(r, renderable, material, attributes)
        if len(indices):
            mesh = Mesh(f"{name}:{material}", material, "TRIANGLES", attributes, indices)
            meshes.append(mesh if np.array_equal(matrix, np.eye(4)) else mesh.transformed(matrix))
    at = r.pos
    children = r.i32("an octree node's child count")
    r.i32("an octree node's id")
    r.i32("an octree node's depth")
    if not 0 <= children <= 8:
        r.fail(f"an octree node has {children} children; valid: 0 to 8", at)
    for _ in range(children):
        read_octree_node(r, meshes, depth + 1)


def read_vertex_data(r: Reader, renderable: str) -> dict[str, np.ndarray]:
    attributes: dict[str, np.ndarray] = {}
    vertices = None
    for _ in range(r.count(f"renderable '{renderable}''s vertex arrays", 5 + 4)):
        at = r.pos
        attr = r.string(f"a vertex attribute's name in renderable '{renderable}'")
        if attr not in ATTRIBUTES:
            r.fail(f"vertex attribute '{attr}' of renderable '{renderable}' is not one of Nau3D's; valid: "
                   f"{', '.join(ATTRIBUTES)}", at)
        if attr in attributes:
            r.fail(f"vertex attribute '{attr}' of renderable '{renderable}' is given twice", at)
        at = r.pos
        n = r.count(f"'{attr}' vertices of renderable '{renderable}'", 16)
        if vertices is not None and n != vertices:
            r.fail(f"renderable '{renderable}' has {vertices} vertices but {n} '{attr}' values", at)
        vertices = n
        values = r.floats(4 * n, f"the '{attr}' array of renderable '{renderable}'").reshape(n, 4)
        attributes[attr] = np.ascontiguousarray(values[:, :WIDTH.get(attr, 4)], dtype=np.float32)
    r.u32(f"renderable '{renderable}''s (unused) index count")
    if "position" not in attributes:
        r.fail(f"renderable '{renderable}' has no 'position' array")
    attributes.pop("index", None)  # Nau3D's writer never fills it; its loader keeps it as an unused array
    return attributes


def read_index_data(r: Reader, renderable: str, material: str, attributes: dict[str, np.ndarray]) -> np.ndarray:
    r.u32(f"material group '{material}''s (unused) array count")
    at = r.pos
    n = r.count(f"indices of material group '{material}' in renderable '{renderable}'", 4)
    indices = r.floats(n, "indices").view("<u4")
    vertices = attributes["position"].shape[0]
    if n % 3:
        r.fail(f"material group '{material}' of renderable '{renderable}' has {n} indices, not a whole number "
               "of triangles", at)
    if n and int(indices.max()) >= vertices:
        r.fail(f"material group '{material}' of renderable '{renderable}' names vertex {int(indices.max())}; "
               f"it has {vertices}", at)
    return indices.astype(np.uint32)
