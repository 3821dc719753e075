"""Stand-ins for the files Nau3D's own repository lacks (bench/corpus.py's third try).

Some corpus projects name a model that is missing from Nau3D's repository itself, so Nau3D cannot
render them from it either. For exactly those, `stand_in_copy` builds a temporary copy of the project's
folder beside a copy of the models folder, in which the missing file is replaced by a stand-in made
from another model of the corpus (/work/shared/models), and returns the copied project file. Nothing
is ever written into the repository or into the corpus.

- `copy`: the missing file is another file of the corpus under the missing name (Nau3D's other bench,
  models/bench.obj, for models/ntg-bench/bench.obj);
- `ogre`: an Ogre XML mesh (.mesh.xml) written from a corpus OBJ;
- `obj`: an OBJ written from a corpus OBJ, for a model in a format nauscat does not read: the copy's
  project file names the .obj instead;
- `nbo`: a Nau3D binary model (.nbo) written from a corpus OBJ by the layout of Nau3D's
  CBOLoader::writeScene (one object, one material group per OBJ material, no textures).

An `ogre`, `obj` or `nbo` stand-in is placed where the project's camera looks (its bounding sphere centred
on the view axis at distance d, its radius 0.6·d·tan(FOV/2)), baked into its vertices: the scene and
the camera of the project are left as they are."""
from __future__ import annotations

import math
import shutil
from pathlib import Path

import numpy as np

# project -> [(missing file, relative to the corpus's parent folder, (kind, corpus model))]
BENCH = ("models/ntg-bench/bench.obj", ("copy", "bench.obj"))
MISSING_UPSTREAM: dict[str, list[tuple[str, tuple[str, str]]]] = {
    "atomics/atomics.xml": [BENCH],
    "atomics/atomics2.xml": [BENCH],
    "shadows/testebench-shadows.xml": [BENCH],
    "shadows - PCF/testebench-shadows.xml": [BENCH],
    "texture arrays/texture arrays.xml": [BENCH],
    "ogreTests/ogreposetest.xml": [("models/ogremodels/facial.mesh.xml", ("ogre", "teapot.obj"))],
    "ogreTests/ogreposetest2.xml": [("models/ogremodels/Box01.mesh.xml", ("ogre", "cube.obj"))],
    "ogreTests/ogreskeletontest.xml": [("models/ogremodels/fish.mesh.xml", ("ogre", "teapot.obj"))],
    "ogreTests/ogreskeletontest2.xml": [("models/ogremodels/ninja.mesh.xml", ("ogre", "al.obj"))],
    "geometry with adjacency/geomAdj.xml": [("models/sponza/crytek-sponza/sponza.nbo", ("nbo", "al.obj"))],
    "voxels/voxelsLightInjection.xml": [("models/sponza/crytek-sponza/sponza.nbo", ("nbo", "al.obj"))],
}


def describe(project: str) -> str:
    """'models/ntg-bench/bench.obj (stand-in: models/bench.obj)' for the table."""
    parts = []
    for missing, (kind, source) in MISSING_UPSTREAM[project]:
        how = {"copy": f"models/{source}", "ogre": f"models/{source} as an Ogre XML mesh, in the camera's view",
               "obj": f"models/{source}, in the camera's view, named {Path(missing).with_suffix('.obj').name}",
               "nbo": f"models/{source} written as an .nbo, in the camera's view"}[kind]
        parts.append(f"{missing} (stand-in: {how})")
    return "; ".join(parts)


def stand_in_copy(corpus: Path, project: str, tmp: Path) -> Path:
    """The project's folder copied to tmp/<corpus name>/..., the models folder to tmp/models, the
    missing files made there; returns the copied project file."""
    src = corpus / project
    folder = Path(project).parts[0]
    dst_root = tmp / corpus.name
    shutil.copytree(corpus / folder, dst_root / folder, copy_function=shutil.copyfile)
    shutil.copytree(corpus.parent / "models", tmp / "models", copy_function=shutil.copyfile)
    for path in [tmp, *tmp.rglob("*")]:  # the corpus is read-only: its copy must not be
        path.chmod(path.stat().st_mode | 0o200)
    copied = dst_root / project
    for missing, (kind, source) in MISSING_UPSTREAM[project]:
        target = tmp / missing
        target.parent.mkdir(parents=True, exist_ok=True)
        if kind == "copy":
            for f in (corpus.parent / "models").glob(Path(source).stem + ".*"):  # the .obj and its .mtl
                shutil.copy(f, target.parent / (target.stem + f.suffix))
            continue
        meshes = placed_meshes(corpus.parent / "models" / source, camera_of(src, corpus.parent / "models"))
        if kind == "ogre":
            target.write_text(ogre_xml(meshes))
        elif kind == "nbo":
            target.write_bytes(nbo_bytes(meshes))
        else:
            target.with_suffix(".obj").write_text(obj_text(meshes))
            text = copied.read_text(errors="replace")
            name = Path(missing).name
            assert name in text, (project, name)
            copied.write_text(text.replace(name, Path(name).with_suffix(".obj").name))
    return copied


def camera_of(project_file: Path, models: Path) -> tuple[np.ndarray, np.ndarray, float, float, float]:
    """(position, view, FOV degrees, NEAR, FAR) of the first pass camera of the project's pipeline (the
    project loaded as the corpus bench loads it: the models folder allowed)."""
    import nauscat

    project = nauscat.load(str(project_file), lenient=True, allow_outside=[str(models)])
    name = next((p.camera for p in project.pipeline.passes if p.camera), None) or next(iter(project.cameras))
    v = project.cameras[name].values
    view = np.asarray(v["VIEW"][:3], float)
    return (np.asarray(v["POSITION"][:3], float), view / np.linalg.norm(view), float(v["FOV"]), float(v["NEAR"]),
            float(v["FAR"]))


def placed_meshes(obj: Path, camera) -> list:
    """The OBJ's meshes moved and scaled (uniformly) into the camera's view."""
    from nauscat.geometry import load_model

    meshes, _ = load_model(str(obj), lambda path, what: Path(path).read_bytes(), warnings=[])
    pos = np.concatenate([m.attributes["position"][:, :3] for m in meshes])
    lo, hi = pos.min(axis=0), pos.max(axis=0)
    centre, radius = (lo + hi) / 2, max(float(np.linalg.norm(hi - lo)) / 2, 1e-6)
    eye, view, fov, near, far = camera
    d = min(0.5 * far, max(10.0 * near, 1.0))
    scale = 0.6 * d * math.tan(math.radians(fov) / 2) / radius
    target = eye + d * view
    for m in meshes:
        p = m.attributes["position"].astype(np.float64)
        p[:, :3] = target + (p[:, :3] - centre) * scale
        m.attributes["position"] = p
    return meshes


def obj_text(meshes) -> str:
    lines, base = ["# a stand-in written by nauscat's bench/corpus.py from a model of the corpus"], 0
    for m in meshes:
        a = m.attributes
        lines += [f"v {x:.6g} {y:.6g} {z:.6g}" for x, y, z in a["position"][:, :3]]
        lines += [f"vn {x:.6g} {y:.6g} {z:.6g}" for x, y, z in a["normal"][:, :3]]
        uv = a.get("texCoord0")
        uv = uv if uv is not None else np.zeros((len(a["position"]), 2))
        lines += [f"vt {u:.6g} {v:.6g}" for u, v in uv[:, :2]]
        lines.append(f"usemtl {m.material}")
        for tri in np.asarray(m.indices).reshape(-1, 3):
            lines.append("f " + " ".join(f"{base + i + 1}/{base + i + 1}/{base + i + 1}" for i in tri))
        base += len(a["position"])
    return "\n".join(lines) + "\n"


def nbo_bytes(meshes) -> bytes:
    """The meshes as one Nau3D binary model: a SimpleObject whose renderable has every mesh's vertices
    and one material group per mesh (nau/src/nau/loader/cboLoader.cpp, writeScene's layout)."""
    import struct

    def string(text: str) -> bytes:
        return struct.pack("<I", len(text.encode())) + text.encode() + b"\0"

    materials = sorted({m.material for m in meshes})
    out = struct.pack("<I", len(materials))
    for name in materials:  # ambient, specular, diffuse, emission, shininess; eight texture slots
        out += string(name) + struct.pack("<17f", 0.2, 0.2, 0.2, 1, 0, 0, 0, 1, 0.8, 0.8, 0.8, 1, 0, 0, 0, 1, 0)
        out += string("<no texture>") * 8
    pos = np.concatenate([m.attributes["position"][:, :3] for m in meshes])
    out += string("OctreeUnified") + struct.pack("<I", 1) + string("SimpleObject") + string("standin")
    out += string("BoundingBox") + struct.pack("<I", 3) + np.array([pos.min(0), pos.max(0), (pos.min(0) + pos.max(0)) / 2],
                                                                  "<f4").tobytes()
    out += np.eye(4, dtype="<f4").tobytes() + string("standin#mesh") + string("Mesh")
    arrays = {"position": np.c_[pos, np.ones(len(pos))],
              "normal": np.c_[np.concatenate([m.attributes["normal"][:, :3] for m in meshes]), np.zeros(len(pos))]}
    out += struct.pack("<I", len(arrays))
    for name, values in arrays.items():
        out += string(name) + struct.pack("<I", len(values)) + np.asarray(values, "<f4").tobytes()
    out += struct.pack("<II", 0, len(meshes))
    base = 0
    for m in meshes:
        idx = np.asarray(m.indices, np.int64) + base
        out += string(m.material) + struct.pack("<II", 0, len(idx)) + idx.astype("<u4").tobytes()
        base += len(m.attributes["position"])
    return out


def ogre_xml(meshes) -> str:
    out = ["<mesh>", "  <submeshes>"]
    for m in meshes:
        a = m.attributes
        tris = np.asarray(m.indices).reshape(-1, 3)
        out.append(f'    <submesh material="{m.material}" usesharedvertices="false" operationtype="triangle_list">')
        out.append(f'      <faces count="{len(tris)}">')
        out += [f'        <face v1="{i}" v2="{j}" v3="{k}"/>' for i, j, k in tris]
        out.append("      </faces>")
        out.append(f'      <geometry vertexcount="{len(a["position"])}">')
        out.append('        <vertexbuffer positions="true" normals="true">')
        for p, n in zip(a["position"][:, :3], a["normal"][:, :3]):
            out.append(f'          <vertex><position x="{p[0]:.6g}" y="{p[1]:.6g}" z="{p[2]:.6g}"/>'
                       f'<normal x="{n[0]:.6g}" y="{n[1]:.6g}" z="{n[2]:.6g}"/></vertex>')
        out += ["        </vertexbuffer>", "      </geometry>", "    </submesh>"]
    out += ["  </submeshes>", "</mesh>"]
    return "\n".join(out) + "\n"
