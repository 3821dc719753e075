"""Ogre XML meshes (`.mesh.xml`, OgreXMLConverter's output), read as Nau3D's own OgreMeshLoader reads
them (nau/src/nau/loader/ogreMeshLoader.cpp). Assimp reads these files too, but names every submesh's
material after the `.material` script it looks for beside the mesh (`DefaultMaterial` when there is
none), while Nau3D names it by the submesh's `material=` attribute — the name a project's material maps
match. So nauscat reads them itself:

    <mesh>
      [<sharedgeometry vertexcount=N> <vertexbuffer ...>...</vertexbuffer>* </sharedgeometry>]
      <submeshes>
        <submesh material=NAME usesharedvertices=true|false operationtype=triangle_list|_strip|_fan>
          <faces count=F> <face v1= v2= v3=/>* </faces>
          [<geometry vertexcount=N> <vertexbuffer positions= normals= texture_coords= tangents=
                colours_diffuse=> <vertex> <position x y z/> <normal x y z/> <texcoord u v/>
                <tangent x y z [w]/> <colour_diffuse value="r g b a"/> </vertex>* </vertexbuffer>*
          </geometry>]
        </submesh>*
      </submeshes>
      [<submeshnames> <submeshname name= index=/>* </submeshnames>]
      [<skeletonlink/> <boneassignments/> <poses/> <animations/>]
    </mesh>

One Mesh per submesh, its material the submesh's `material=` (`Default Ogre Material` when absent, as
in Nau3D). Strips and fans become triangle lists (the first face gives three vertices, every later
one a single vertex, as the format defines them). Normals are generated (area-weighted) when the
vertices have none. Pose animations are read (ogreposes.py) and run when a route sends the scene
ANIMATE; skeletons are not run: such a mesh is drawn in its bind pose, and the reader says so. Errors are located at the line of the element at fault."""
from __future__ import annotations

import numpy as np

from ..errors import Diagnostic, LoadError, Location
from .mesh import Mesh, MtlMaterial, smooth_normals, tangents
from .ogreposes import MeshPoses, read_animations, read_poses

DEFAULT_OGRE_MATERIAL = "Default Ogre Material"
OPERATIONS = ("triangle_list", "triangle_strip", "triangle_fan")
ANIMATION_TAGS = ("skeletonlink", "boneassignments", "poses", "animations", "skeleton")
POSE_TAGS = ("poses", "animations")  # run (ogreposes.py); skeletons are not


def is_ogre_xml(path: str) -> bool:
    return path.lower().endswith(".mesh.xml")


class _Reader:
    def __init__(self, path: str, data: bytes):
        self.path = path
        from lxml import etree

        if b"<!DOCTYPE" in data[:4096].upper() or b"<!ENTITY" in data.upper():
            raise LoadError("an Ogre XML mesh with a DTD or entity declarations is refused",
                            Location(path_override=path))
        parser = etree.XMLParser(resolve_entities=False, no_network=True, load_dtd=False, huge_tree=False,
                                 remove_comments=True, remove_pis=True)
        try:
            self.root = etree.fromstring(data, parser)
        except etree.XMLSyntaxError as exc:
            line, col = exc.position if exc.position else (1, 1)
            raise LoadError(f"not a well-formed Ogre XML mesh: {exc.msg}", Location.at(path, line, max(1, col))) \
                from None
        if self.root.tag != "mesh":
            self.fail(f"an Ogre XML mesh's root element is <mesh>, found <{self.root.tag}>", self.root)

    def fail(self, message: str, el) -> LoadError:
        raise LoadError(message, Location.at(self.path, el.sourceline or 1, 1))

    def number(self, el, attr: str, kind=float):
        raw = el.get(attr)
        if raw is None:
            self.fail(f"<{el.tag}> needs the attribute '{attr}'", el)
        try:
            value = kind(raw)
        except ValueError:
            self.fail(f"<{el.tag}> {attr}='{raw[:40]}' is not a{'n integer' if kind is int else ' number'}", el)
        if kind is float and not np.isfinite(value):
            self.fail(f"<{el.tag}> {attr}='{raw[:40]}' is not a finite number", el)
        return value

    def vector(self, el, names=("x", "y", "z")) -> list[float]:
        return [self.number(el, a) for a in names]

    # ------------------------------------------------------------------ geometry
    def vertices(self, geometry) -> dict[str, np.ndarray]:
        """The vertex attributes of a <geometry> or <sharedgeometry>, from all its vertex buffers."""
        count = self.number(geometry, "vertexcount", int) if geometry.get("vertexcount") is not None else None
        attrs: dict[str, list] = {}
        for buf in geometry.iterfind("vertexbuffer"):
            rows = buf.findall("vertex")
            if count is not None and len(rows) != count:
                self.fail(f"<vertexbuffer> has {len(rows)} <vertex> elements, but the geometry's vertexcount is "
                          f"{count}", buf)
            for v in rows:
                uv_set = 0  # the k-th <texcoord> of a vertex is its texCoord<k>
                for child in v:
                    tag = child.tag
                    if tag == "position":
                        attrs.setdefault("position", []).append(self.vector(child))
                    elif tag == "normal":
                        attrs.setdefault("normal", []).append(self.vector(child))
                    elif tag == "texcoord":
                        attrs.setdefault(f"texCoord{uv_set}", []).append([self.number(child, "u"),
                                                                          self.number(child, "v")])
                        uv_set += 1
                    elif tag == "tangent":
                        t = self.vector(child)
                        attrs.setdefault("tangent", []).append(t + [self.number(child, "w") if child.get("w") else 1.0])
                    elif tag == "colour_diffuse":
                        parts = (child.get("value") or "").split()
                        try:
                            rgba = [float(p) for p in parts] + [1.0] * (4 - len(parts))
                        except ValueError:
                            self.fail(f"<colour_diffuse> value='{child.get('value', '')[:40]}' is not 3 or 4 numbers",
                                      child)
                        attrs.setdefault("color", []).append(rgba[:4])
        n = len(attrs.get("position", []))
        if n == 0:
            self.fail("the geometry has no vertex positions", geometry)
        out = {}
        for key, rows in attrs.items():
            if len(rows) != n:
                self.fail(f"the geometry has {n} positions but {len(rows)} values for '{key}'", geometry)
            out[key] = np.asarray(rows, np.float64)
        return out

    def faces(self, submesh, operation: str, vertex_count: int) -> np.ndarray:
        faces = submesh.find("faces")
        if faces is None:
            self.fail("<submesh> has no <faces>", submesh)
        rows = faces.findall("face")
        if faces.get("count") is not None and self.number(faces, "count", int) != len(rows):
            self.fail(f"<faces count={faces.get('count')}> holds {len(rows)} <face> elements", faces)
        if operation == "triangle_list":
            idx = [[self.number(f, a, int) for a in ("v1", "v2", "v3")] for f in rows]
            tri = np.asarray(idx, np.int64).reshape(-1, 3)
        else:
            if not rows:
                return np.zeros((0, 3), np.int64)
            seq = [self.number(rows[0], a, int) for a in ("v1", "v2", "v3")]
            seq += [self.number(f, "v1", int) for f in rows[1:]]
            k = np.arange(len(seq) - 2)
            s = np.asarray(seq, np.int64)
            if operation == "triangle_strip":
                # every other triangle of a strip is wound the other way round: swap two corners
                a, b, c = s[k], s[k + 1], s[k + 2]
                odd = (k % 2) == 1
                tri = np.stack([np.where(odd, b, a), np.where(odd, a, b), c], axis=1)
            else:
                tri = np.stack([np.full(len(k), s[0]), s[k + 1], s[k + 2]], axis=1)
        bad = np.flatnonzero((tri < 0) | (tri >= vertex_count))
        if bad.size:
            face = rows[min(int(bad[0]) // 3, len(rows) - 1)] if operation == "triangle_list" else faces
            self.fail(f"a face refers to vertex {int(tri.reshape(-1)[bad[0]])}, but the geometry has "
                      f"{vertex_count} vertices", face)
        return tri

    def read(self, warn) -> tuple[list[Mesh], dict[str, MtlMaterial]]:
        shared_el = self.root.find("sharedgeometry")
        shared = self.vertices(shared_el) if shared_el is not None else None
        submeshes = self.root.find("submeshes")
        if submeshes is None or not len(submeshes.findall("submesh")):
            self.fail("the mesh has no <submeshes>", self.root)
        names = {}
        names_el = self.root.find("submeshnames")
        if names_el is not None:
            for sn in names_el.iterfind("submeshname"):
                names[self.number(sn, "index", int)] = sn.get("name") or ""
        meshes, materials, drawn = [], {}, {}  # drawn: submesh index -> (its mesh, geometry size, vertex order)
        for index, sub in enumerate(submeshes.iterfind("submesh")):
            material = sub.get("material") or DEFAULT_OGRE_MATERIAL
            operation = sub.get("operationtype") or "triangle_list"
            if operation not in OPERATIONS:
                self.fail(f"<submesh operationtype='{operation[:40]}'> is not allowed; valid: {', '.join(OPERATIONS)}",
                          sub)
            uses_shared = (sub.get("usesharedvertices") or "true").lower() == "true"
            if uses_shared:
                if shared is None:
                    self.fail("<submesh usesharedvertices='true'> but the mesh has no <sharedgeometry>", sub)
                attrs = shared
            else:
                geometry = sub.find("geometry")
                if geometry is None:
                    self.fail("<submesh usesharedvertices='false'> has no <geometry>", sub)
                attrs = self.vertices(geometry)
            tri = self.faces(sub, operation, len(attrs["position"]))
            if not len(tri):
                continue
            meshes.append(self.mesh(names.get(index) or f"submesh{index}", material, attrs, tri))
            drawn[index] = (meshes[-1], len(attrs["position"]), first_use(tri))
            materials.setdefault(material, MtlMaterial(material, source=self.path))
        self.attach_poses(drawn)
        animated = [t for t in ANIMATION_TAGS if t not in POSE_TAGS and (self.root.find(t) is not None or
                    any(s.find(t) is not None for s in submeshes.iterfind("submesh")))]
        if animated:
            warn(f"the mesh's {', '.join('<' + t + '>' for t in animated)} are not run (Ogre skeletal "
                 "animation): it is drawn in its bind pose")
        if not meshes:
            self.fail("the mesh has no faces to draw", submeshes)
        return meshes, materials

    def attach_poses(self, drawn: dict) -> None:
        """Each drawn submesh's poses and the file's pose animations (ogreposes.py), run on ANIMATE."""
        if self.root.find("poses") is None:
            return
        offsets = read_poses(self, self.root, {i: (count, order) for i, (_, count, order) in drawn.items()})
        animations = read_animations(self, self.root)
        for index, (mesh, _, _) in drawn.items():
            if offsets.get(index):
                mesh.poses = MeshPoses(index, mesh.attributes["position"][:, :3].copy(), offsets[index], animations)

    @staticmethod
    def mesh(name: str, material: str, attrs: dict[str, np.ndarray], tri: np.ndarray) -> Mesh:
        # only the vertices the faces use, numbered by first use (a shared geometry serves several submeshes)
        order = first_use(tri)
        remap = np.full(len(attrs["position"]), -1, np.int64)
        remap[order] = np.arange(len(order))
        indices = remap[tri.reshape(-1)].astype(np.uint32)
        p = attrs["position"][order]
        pos = np.ones((len(order), 4), np.float32)
        pos[:, :3] = p
        out = {"position": pos}
        if "normal" in attrs:
            n = attrs["normal"][order]
            length = np.linalg.norm(n, axis=1, keepdims=True)
            out["normal"] = np.divide(n, length, out=np.zeros_like(n), where=length > 1e-30).astype(np.float32)
        else:
            out["normal"] = smooth_normals(pos, indices)
        uv = attrs.get("texCoord0")
        out["texCoord0"] = (uv[order] if uv is not None else np.zeros((len(order), 2))).astype(np.float32)
        if "tangent" in attrs:
            out["tangent"] = attrs["tangent"][order].astype(np.float32)
        elif uv is not None:
            out["tangent"] = tangents(p, out["normal"].astype(np.float64), out["texCoord0"].astype(np.float64),
                                       indices)
        if "color" in attrs:
            out["color"] = attrs["color"][order].astype(np.float32)
        for key in sorted(k for k in attrs if k.startswith("texCoord") and k != "texCoord0"):
            out[key] = attrs[key][order].astype(np.float32)
        return Mesh(name, material, "TRIANGLES", out, indices)


def first_use(tri: np.ndarray) -> np.ndarray:
    """The geometry's vertices the faces use, in the order they are first used (the mesh's vertex order)."""
    used, first = np.unique(tri.reshape(-1), return_index=True)
    return used[np.argsort(first)]


KIND = "an Ogre mesh"  # what this reader reads (models.py's messages)
SWAPS_YZ = False  # whether SWAP_YZ applies (Nau3D: its Assimp loader only)


def read_model(path, read, swap_yz, warnings, quotable, room):
    """The entry models.py calls (formats.READERS): `read(path, what)` gives a file's bytes."""
    return load_ogre_xml(path, read(path, "model"), warnings)


def load_ogre_xml(path: str, data: bytes, warnings: list[str] | None = None
                  ) -> tuple[list[Mesh], dict[str, MtlMaterial]]:
    """Meshes (one per submesh) and materials (by the submeshes' names, default colours) of an Ogre
    XML mesh whose bytes are `data` (read through the project's access rule)."""
    def warn(msg):
        if warnings is not None:
            warnings.append(str(Diagnostic("warning", msg, Location(path_override=path))))

    return _Reader(path, data).read(warn)
