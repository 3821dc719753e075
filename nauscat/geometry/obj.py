"""Wavefront OBJ/MTL loading into Meshes, one Mesh per material (Nau3D's grouping).

Text is parsed line by line in Python (the format is line oriented and cheap to split);
everything after that — triangulation, normals, de-duplication — is done with numpy so
large models stay fast.
"""
from __future__ import annotations

import os

from typing import Callable

import numpy as np

from ..errors import LoadError, Location
from .mesh import Mesh, MtlMaterial, normalize, tangents
from .mtl import Warn, column, fix_path, parse_mtl, read_text, rest_of, strip_comment

DEFAULT_OBJ_MATERIAL = "DefaultOBJMaterial"  # Nau3D's name for faces before any usemtl

# Directives that are valid OBJ but carry nothing we draw; skipped without a warning.
_IGNORED_OBJ = {"g", "group", "o", "s", "vp", "cstype", "deg", "bmat", "step", "curv", "curv2",
                "surf", "parm", "trim", "hole", "scrv", "sp", "end", "con", "mg", "bevel",
                "c_interp", "d_interp", "lod", "shadow_obj", "trace_obj", "ctech", "stech",
                "call", "csh", "maplib", "usemap"}

# --------------------------------------------------------------------------- OBJ

KIND = "an OBJ model"  # what this reader reads (models.py's messages)
SWAPS_YZ = False  # whether SWAP_YZ applies (Nau3D: its Assimp loader only)


def read_model(path, read, swap_yz, warnings, quotable, room):
    """The entry models.py calls (formats.READERS): `read(path, what)` gives a file's bytes."""
    return load_obj(path, warnings=warnings, reader=read)


def load_obj(path: str, unitize: bool = False, warnings: list[str] | None = None,
             reader: Callable[[str, str], bytes] | None = None) -> tuple[list[Mesh], dict[str, MtlMaterial]]:
    """Load an OBJ file (and its MTL libraries).

    Returns one Mesh per material in order of first use, and the materials by name.
    Every mesh's material is a key of the dict: names used but defined nowhere (and
    DefaultOBJMaterial) get an MtlMaterial with Wavefront defaults. Non-fatal problems
    (missing MTL files, undefined materials, skipped directives) go to `warnings`. `reader(path,
    what)` reads the OBJ and its MTL files (what is "OBJ" or "MTL").
    """
    path = fix_path(path)
    parser = _ObjParser(path, read_text(path, "OBJ", reader), Warn(warnings))
    parser.reader = reader
    parser.parse()
    meshes = parser.build()
    if unitize:
        meshes = unitize_meshes(meshes)
    return meshes, parser.materials


class _ObjParser:
    def __init__(self, path: str, text: str, warn: Warn):
        self.path = path
        self.folder = os.path.dirname(path)
        self.lines = text.split("\n")
        self.warn = warn
        self.materials: dict[str, MtlMaterial] = {}
        self.loaded_mtl: set[str] = set()
        self.reader: Callable[[str, str], bytes] | None = None
        self.v: list[float] = []
        self.vt: list[float] = []
        self.vn: list[float] = []
        # Face corners, flat: resolved 0-based indices, -1 where a part is absent.
        self.cv: list[int] = []
        self.ct: list[int] = []
        self.cn: list[int] = []
        self.f_start: list[int] = []
        self.f_count: list[int] = []
        self.f_mat: list[int] = []
        self.f_line: list[int] = []
        self.mat_names: list[str] = []  # material ids in order of first use by a face

    def error(self, message: str, lineno: int, token_index: int = 0) -> LoadError:
        line = self.lines[lineno - 1] if 0 < lineno <= len(self.lines) else ""
        return LoadError(message, Location.at(self.path, lineno, column(line, token_index)))

    # ---- pass 1: text to flat lists

    def parse(self) -> None:
        v, vt, vn = self.v, self.vt, self.vn
        mat_ids: dict[str, int] = {}
        current = DEFAULT_OBJ_MATERIAL
        current_id = -1
        unknown: dict[str, int] = {}
        skipped_short = 0
        skipped_elements = 0
        for lineno, line, tokens in self._statements():
            key = tokens[0]
            try:
                if key == "v":
                    if len(tokens) < 4:
                        raise self.error("vertex needs 3 coordinates", lineno)
                    v.append(float(tokens[1]))
                    v.append(float(tokens[2]))
                    v.append(float(tokens[3]))
                elif key == "f":
                    if current_id < 0:
                        current_id = mat_ids.setdefault(current, len(mat_ids))
                        if current_id == len(self.mat_names):
                            self.mat_names.append(current)
                    if not self._face(tokens, lineno, current_id):
                        skipped_short += 1
                elif key == "vt":
                    if len(tokens) < 2:
                        raise self.error("texture coordinate needs at least 1 value", lineno)
                    vt.append(float(tokens[1]))
                    vt.append(float(tokens[2]) if len(tokens) > 2 else 0.0)
                elif key == "vn":
                    if len(tokens) < 4:
                        raise self.error("normal needs 3 components", lineno)
                    vn.append(float(tokens[1]))
                    vn.append(float(tokens[2]))
                    vn.append(float(tokens[3]))
                elif key == "usemtl":
                    current = rest_of(line, key) or DEFAULT_OBJ_MATERIAL
                    current_id = -1  # resolved on the first face, so unused names make no mesh
                elif key == "mtllib":
                    self._mtllib(rest_of(line, key), lineno)
                elif key in _IGNORED_OBJ:
                    pass
                elif key in ("l", "p"):
                    skipped_elements += 1  # meshes here are triangles only
                else:
                    unknown.setdefault(key, lineno)
            except ValueError:
                # Only float()/int() raise this: find the offending token for the column.
                raise self._bad_number(tokens, lineno) from None
        self._report(skipped_short, skipped_elements, unknown)

    def _statements(self):
        """(line number, line, tokens) of each statement, comments stripped; a trailing backslash
        continues a statement on the next line."""
        lines = self.lines
        i, total = 0, len(lines)
        while i < total:
            lineno = i + 1
            line = lines[i]
            i += 1
            while "\\" in line and line.rstrip().endswith("\\") and i < total:
                line = line.rstrip()[:-1] + " " + lines[i]
                i += 1
            if "#" in line:
                line = strip_comment(line)
            tokens = line.split()
            if tokens:
                yield lineno, line, tokens

    def _report(self, skipped_short: int, skipped_elements: int, unknown: dict[str, int]) -> None:
        if skipped_short:
            self.warn(f"skipped {skipped_short} face(s) with fewer than 3 vertices",
                      Location(path_override=self.path))
        if skipped_elements:
            self.warn(f"skipped {skipped_elements} line/point element(s) (l, p): only faces are loaded",
                      Location(path_override=self.path))
        if unknown:
            first = min(unknown, key=unknown.get)
            shown = first if first.isprintable() and len(first) <= 20 else first[:20].encode(
                "ascii", "backslashreplace").decode()
            self.warn(f"ignored {len(unknown)} unknown directive kind(s), first '{shown}'",
                      Location.at(self.path, unknown[first]))

    def _bad_number(self, tokens: list[str], lineno: int) -> LoadError:
        for k, tok in enumerate(tokens[1:], 1):
            try:
                float(tok) if tokens[0] != "f" else [int(p) for p in tok.split("/") if p]
            except ValueError:
                what = "index" if tokens[0] == "f" else "number"
                return self.error(f"bad {what} '{tok}' in '{tokens[0]}'", lineno, k)
        return self.error(f"malformed '{tokens[0]}' statement", lineno)

    def _face(self, tokens: list[str], lineno: int, mat_id: int) -> bool:
        nv, nt, nn = len(self.v) // 3, len(self.vt) // 2, len(self.vn) // 3
        cv: list[int] = []
        ct: list[int] = []
        cn: list[int] = []
        for k in range(1, len(tokens)):
            tok = tokens[k]
            if "/" not in tok:
                parts = (tok,)
            else:
                parts = tok.split("/")
                if len(parts) == 4 and not parts[3]:
                    parts.pop()  # 'f 1/1/1/': a trailing slash (Maya's exporter, Nau3D's plane.obj) ends the vertex
                if len(parts) > 3:
                    raise self.error(f"bad face vertex '{tok}'", lineno, k)
            cv.append(self._index(parts[0], nv, "vertex", lineno, k))
            ct.append(self._index(parts[1], nt, "texture coordinate", lineno, k) if len(parts) > 1 and parts[1] else -1)
            cn.append(self._index(parts[2], nn, "normal", lineno, k) if len(parts) > 2 and parts[2] else -1)
        if len(cv) < 3:
            return False
        self.f_start.append(len(self.cv))
        self.f_count.append(len(cv))
        self.f_mat.append(mat_id)
        self.f_line.append(lineno)
        self.cv.extend(cv)
        self.ct.extend(ct)
        self.cn.extend(cn)
        return True

    def _index(self, text: str, count: int, what: str, lineno: int, k: int) -> int:
        if not text:
            raise self.error(f"face vertex has no {what} index", lineno, k)
        n = int(text)
        if n > 1 << 40:  # would not fit the int64 index arrays; no real file is this big
            raise self.error(f"{what} index {n} is out of range", lineno, k)
        if n > 0:
            return n - 1  # range checked after the whole file is read (forward references)
        if n < 0:
            if n + count < 0:
                raise self.error(f"relative {what} index {n} points before the first {what} "
                                 f"({count} defined so far)", lineno, k)
            return n + count
        raise self.error(f"{what} index 0 is invalid (OBJ indices start at 1)", lineno, k)

    def _mtllib(self, rest: str, lineno: int) -> None:
        if not rest:
            return
        whole = os.path.join(self.folder, rest.replace("\\", "/"))
        # One name with spaces, or several names separated by spaces.
        names = [rest] if os.path.isfile(whole) else rest.split()
        for name in names:
            full = os.path.abspath(os.path.join(self.folder, name.replace("\\", "/")))
            if full in self.loaded_mtl:
                continue
            self.loaded_mtl.add(full)
            try:
                text = read_text(full, "MTL", self.reader)
            except LoadError:
                self.warn(f"material library not found or unreadable: {full}",
                          Location.at(self.path, lineno, column(self.lines[lineno - 1], 1)))
                continue
            parse_mtl(full, text, self.materials, self.warn)

    # ---- pass 2: flat lists to meshes

    def build(self) -> list[Mesh]:
        if not self.f_start:
            raise LoadError("OBJ file has no faces to draw", Location(path_override=self.path))
        P = np.asarray(self.v, np.float64).reshape(-1, 3)
        TC = np.asarray(self.vt, np.float64).reshape(-1, 2)
        N = np.asarray(self.vn, np.float64).reshape(-1, 3)
        for arr, key, label in ((P, "v", "vertex coordinate"), (TC, "vt", "texture coordinate"),
                                (N, "vn", "normal")):
            bad = np.flatnonzero(~np.isfinite(arr).all(axis=1))
            if bad.size:
                raise self.error(f"{label} is not a finite number", self._nth_line(key, int(bad[0])))

        cv = np.asarray(self.cv, np.int64)
        ct = np.asarray(self.ct, np.int64)
        cn = np.asarray(self.cn, np.int64)
        starts = np.asarray(self.f_start, np.int64)
        counts = np.asarray(self.f_count, np.int64)
        for arr, size, label in ((cv, len(P), "vertex"), (ct, len(TC), "texture coordinate"),
                                 (cn, len(N), "normal")):
            bad = np.flatnonzero(arr >= size)
            if bad.size:
                corner = int(bad[0])
                face = int(np.searchsorted(starts, corner, side="right")) - 1
                raise self.error(f"face refers to {label} {int(arr[corner]) + 1} but only {size} "
                                 f"{label}(s) are defined", self.f_line[face], corner - int(starts[face]) + 1)

        # Fan-triangulate every face: corners (0, k, k+1) for k = 1 .. count-2.
        ntri = counts - 2
        tri_face = np.repeat(np.arange(len(starts)), ntri)
        first_tri = np.cumsum(ntri) - ntri
        local = np.arange(int(ntri.sum())) - np.repeat(first_tri, ntri) + 1
        base = starts[tri_face]
        tri = np.stack([base, base + local, base + local + 1], axis=1)  # corner ids

        smooth = self._smooth_normals(P, cv, cv[tri], tri_face, counts) if (cn < 0).any() else None
        N = normalize(N)
        N_pad = np.vstack([N, np.zeros((1, 3))])  # index -1 picks the zero row
        TC_pad = np.vstack([TC, np.zeros((1, 2))])

        tri_mat = np.asarray(self.f_mat, np.int64)[tri_face]
        order = np.argsort(tri_mat, kind="stable")  # keeps file order within a material
        bounds = np.searchsorted(tri_mat[order], np.arange(len(self.mat_names) + 1))
        meshes = []
        for mid, name in enumerate(self.mat_names):
            tris = tri[order[bounds[mid]:bounds[mid + 1]]]
            if not len(tris):
                continue
            meshes.append(self._mesh(name, tris.reshape(-1), cv, ct, cn, P, TC_pad, N_pad, smooth))
            if name not in self.materials:
                if name != DEFAULT_OBJ_MATERIAL:
                    self.warn(f"material '{name}' is used but not defined in any MTL file; "
                              f"using default colours", Location(path_override=self.path))
                self.materials[name] = MtlMaterial(name, source=self.path)
        return meshes

    def _nth_line(self, key: str, n: int) -> int:
        """Line number of the n-th (0-based) statement `key`; only used on error paths."""
        seen = 0
        for lineno, line in enumerate(self.lines, 1):
            tokens = line.split(None, 1)
            if tokens and tokens[0] == key:
                if seen == n:
                    return lineno
                seen += 1
        return 0

    @staticmethod
    def _smooth_normals(P, cv, tri_v, tri_face, counts) -> np.ndarray:
        # The unnormalised cross product is twice the triangle's area along its normal;
        # summed over a face's fan it is the face's area vector. Adding that to every
        # corner of the face gives area-weighted normals per position index, and n-gons
        # weigh all their corners alike, not only those their fan triangles touch.
        p0, p1, p2 = P[tri_v[:, 0]], P[tri_v[:, 1]], P[tri_v[:, 2]]
        cross = np.cross(p1 - p0, p2 - p0)
        n_faces = len(counts)
        corner_face = np.repeat(np.arange(n_faces), counts)
        acc = np.zeros((len(P), 3))
        for c in range(3):
            face_vec = np.bincount(tri_face, weights=cross[:, c], minlength=n_faces)
            acc[:, c] = np.bincount(cv, weights=face_vec[corner_face], minlength=len(P))
        out = normalize(acc)
        out[~out.any(axis=1)] = (0.0, 0.0, 1.0)  # only degenerate faces: any unit vector
        return out

    @staticmethod
    def _mesh(name, corners, cv, ct, cn, P, TC_pad, N_pad, smooth) -> Mesh:
        v, t, n = cv[corners], ct[corners], cn[corners]
        nt, nn = len(TC_pad), len(N_pad)  # the padded sizes leave room for the -1 code
        if len(P) * nt * nn < 2 ** 62:
            key = (v * nt + (t + 1)) * nn + (n + 1)
            _, first, inverse = np.unique(key, return_index=True, return_inverse=True)
        else:  # huge index spaces would overflow the packed key
            _, first, inverse = np.unique(np.stack([v, t, n], 1), axis=0, return_index=True,
                                          return_inverse=True)
        inverse = inverse.reshape(-1)
        # Number vertices by first use rather than by key, for locality in the GPU cache.
        by_use = np.argsort(first)
        rank = np.empty_like(by_use)
        rank[by_use] = np.arange(len(by_use))
        indices = rank[inverse].astype(np.uint32)
        src = first[by_use]
        vv, tt, nn_ = v[src], t[src], n[src]

        pos = np.ones((len(src), 4), np.float32)
        pos[:, :3] = P[vv]
        normal = N_pad[nn_]
        if smooth is not None:
            missing = nn_ < 0
            normal[missing] = smooth[vv[missing]]
        attrs = {"position": pos, "normal": normal.astype(np.float32),
                 "texCoord0": TC_pad[tt].astype(np.float32)}
        if (tt >= 0).any():
            attrs["tangent"] = tangents(P[vv], normal, TC_pad[tt], indices)
        return Mesh(name, name, "TRIANGLES", attrs, indices)


# --------------------------------------------------------------------------- unitize

def unitize_meshes(meshes: list[Mesh]) -> list[Mesh]:
    """Nau3D's UNITIZE: move and uniformly scale all meshes together so their joint
    bounding box is centred at the origin and its largest side spans [-1, 1]."""
    filled = [m for m in meshes if m.vertex_count]
    if not filled:
        return list(meshes)
    lows, highs = zip(*(m.bounds() for m in filled))
    lo = np.min(np.asarray(lows, np.float64), axis=0)
    hi = np.max(np.asarray(highs, np.float64), axis=0)
    centre = (lo + hi) / 2.0
    extent = float((hi - lo).max())
    scale = 2.0 / extent if extent > 0.0 else 1.0
    out = []
    for m in meshes:
        attrs = {k: v.copy() for k, v in m.attributes.items()}
        if "position" in attrs and len(attrs["position"]):
            p = attrs["position"].astype(np.float64)
            # Clip guards against rounding leaving the box by one ulp; normals are
            # unchanged by a positive uniform scale plus translation.
            p[:, :3] = np.clip((p[:, :3] - centre) * scale, -1.0, 1.0)
            attrs["position"] = p.astype(np.float32)
        out.append(Mesh(m.name, m.material, m.primitive, attrs,
                        None if m.indices is None else m.indices.copy()))
    return out
