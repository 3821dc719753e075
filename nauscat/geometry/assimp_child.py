"""The Assimp reader's own process (the child side of geometry/assimp_process.py).

Run by path (runpy) as `main(folder, name, flags)` in a fresh interpreter, importing nothing of nauscat. It ends with its parent
(the kernel's parent-death signal), and, where the kernel lets an unprivileged process make a user
namespace, it confines itself to `folder` before Assimp runs (chroot there): the folder holds only the
model and the files nauscat has checked, so whatever a model names, Assimp can open nothing else.
Then it reads the model and writes the scene to stdout as one JSON line followed by the raw arrays.
A model that crashes Assimp kills only this process; the parent reports it, located at the model."""
from __future__ import annotations

import ctypes
import ctypes.util
import json
import os
import sys

CLONE_NEWUSER = 0x10000000
PR_SET_PDEATHSIG = 1
SIGKILL = 9
TEXTURE_KINDS = ("DIFFUSE", "HEIGHT", "NORMALS")


def _confine(folder: str) -> bool:
    """A user namespace of our own (before any thread exists), then chroot into `folder` once the
    libraries are loaded (see main). False when the kernel does not allow it."""
    libc = ctypes.CDLL(ctypes.util.find_library("c") or "libc.so.6", use_errno=True)
    libc.prctl(PR_SET_PDEATHSIG, ctypes.c_ulong(SIGKILL), 0, 0, 0)
    uid, gid = os.getuid(), os.getgid()
    if libc.unshare(CLONE_NEWUSER) != 0:
        return False
    try:
        for name, text in (("setgroups", "deny"), ("uid_map", f"{uid} {uid} 1"), ("gid_map", f"{gid} {gid} 1")):
            with open(f"/proc/self/{name}", "w") as fh:
                fh.write(text)
    except OSError:
        return False
    return True


def _array(blob: list, offset: list, values, dtype, shape) -> list:
    import numpy as np

    arr = np.ascontiguousarray(np.asarray(values, dtype=dtype).reshape(shape))
    data = arr.tobytes()
    blob.append(data)
    offset[0] += len(data)
    return [offset[0] - len(data), len(data), arr.dtype.str, list(arr.shape)]


def _mesh(src, blob, offset) -> dict:
    n = int(src.num_vertices)
    out = {"name": str(src.name or ""), "num_vertices": n, "num_faces": int(src.num_faces),
           "num_indices": int(src.num_indices), "material_index": int(src.material_index), "arrays": {}}
    arrays = out["arrays"]
    arrays["vertices"] = _array(blob, offset, src.vertices, "<f4", (n, 3))
    if src.normals is not None:
        arrays["normals"] = _array(blob, offset, src.normals, "<f4", (n, 3))
    texcoords = src.texcoords or []
    if texcoords and texcoords[0] is not None:
        arrays["texcoords"] = _array(blob, offset, texcoords[0], "<f4", (n, -1))
        out["uv_components"] = int((src.num_uv_components or [2])[0]) or 2
    colours = src.colors or []
    if colours and colours[0] is not None:
        arrays["colors"] = _array(blob, offset, colours[0], "<f4", (n, 4))
    indices = _array(blob, offset, src.indices, "<u4", (-1,))
    arrays["indices"] = indices
    return out


def _material(mat: dict, ai) -> dict:
    out = {k: [float(x) for x in mat[k]] for k in ("COLOR_DIFFUSE", "COLOR_AMBIENT", "COLOR_SPECULAR",
                                                   "COLOR_EMISSIVE") if mat.get(k)}
    out["NAME"] = str(mat.get("NAME") or "")
    if mat.get("SHININESS") is not None:
        out["SHININESS"] = float(mat["SHININESS"])
    textures = mat.get("TEXTURES") or {}
    out["TEXTURES"] = {kind: [str(f) for f in textures.get(getattr(ai, f"TextureType_{kind}")) or []]
                       for kind in TEXTURE_KINDS}
    return out


def _node(node) -> dict:
    import numpy as np

    return {"transformation": np.asarray(node.transformation, dtype=float).reshape(-1).tolist(),
            "mesh_indices": [int(i) for i in node.mesh_indices], "children": [_node(c) for c in node.children]}


def _bound_memory(budget: int) -> None:
    """At most `budget` bytes more address space than the process holds now (its libraries loaded):
    a model whose header claims 10^8 vertices makes Assimp's allocation fail, not the machine's."""
    import resource

    with open("/proc/self/status") as fh:
        size = next((int(line.split()[1]) * 1024 for line in fh if line.startswith("VmSize:")), 0)
    if size and budget > 0:
        resource.setrlimit(resource.RLIMIT_AS, (size + budget, resource.getrlimit(resource.RLIMIT_AS)[1]))


def main(folder: str, name: str, flags: int, budget: int = 0) -> None:
    confined = _confine(folder)
    os.environ["OPENBLAS_NUM_THREADS"] = "1"
    import assimp_py as ai
    import numpy  # noqa: F401 - loaded before the chroot

    json.dumps({})  # the encoder's modules, too
    _bound_memory(budget)
    path = os.path.join(folder, name)
    if confined:
        try:
            os.chroot(folder)
            os.chdir("/")
            path = "/" + name
        except OSError:
            confined = False
    header = {"confined": confined}
    blob: list = []
    try:
        scene = ai.import_file(path, flags)
    except MemoryError:
        header["error"] = "it needs more memory than the limit (NAUSCAT_MAX_MEMORY) allows"
    except Exception as exc:  # the binding raises RuntimeError with Assimp's reason
        header["error"] = str(exc).replace(path, name)
    else:
        offset = [0]
        header["meshes"] = [_mesh(m, blob, offset) for m in scene.meshes]
        header["materials"] = [_material(m, ai) for m in scene.materials]
        header["root"] = _node(scene.root_node)
    out = sys.stdout.buffer
    out.write(json.dumps(header).encode("utf-8") + b"\n")
    for data in blob:
        out.write(data)
    out.flush()
