"""Assimp in a process of its own, reading only files nauscat has checked.

A model is untrusted input, and Assimp is C++: a malformed file can crash it (a PLY face indexing past
its vertices segfaults it) or make it open files the model names. So:

- the files a model names itself go through the caller's `read(path, what)` (the project's access
  rule: the folder rule, links, bounds) before Assimp runs: a glTF's buffers (.gltf and .glb) are read
  that way and their URIs rewritten to private names. Images are never opened by Assimp: their names
  come back as texture paths, which nauscat reads through the same rule;
- Assimp runs in a child process (geometry/assimp_child.py) on a private folder holding only the model
  and those files, confined to it where the kernel allows (a user namespace and chroot), and ending
  with its parent;
- what comes back is checked (array sizes, indices within the vertices) before it is used;
- the child may take at most the memory limit (NAUSCAT_MAX_MEMORY) beyond what its libraries hold
  (RLIMIT_AS): a header claiming 10^8 vertices makes Assimp's allocation fail, not the machine;
- a crash, a time-out (MODEL_SECONDS) or a refusal is a located model error, never the caller's death.

Where the child cannot confine itself, the formats whose references nauscat does not rewrite (Ogre's
binary .mesh with its .material and .skeleton, MD3/MD5, Irrlicht scenes, LightWave scenes, X3D,
.blend) are refused instead of read."""
from __future__ import annotations

import json
import os
import shutil
import signal
import struct
import subprocess
import sys
import tempfile
import urllib.parse
from types import SimpleNamespace
from typing import Callable

import numpy as np

from ..errors import LoadError, Location
from ..limits import memory_limit

MODEL_SECONDS = 60  # wall-clock seconds Assimp may take for one model
UNCONFINED_REFUSED = (".mesh", ".md3", ".md5mesh", ".irr", ".lws", ".x3d", ".blend")
# the child's file is run by path: importing the nauscat package would start numpy's threads, and a
# process with threads cannot make a user namespace
_BOOT = ("import runpy, sys; runpy.run_path(sys.argv[1])['main'](sys.argv[2], sys.argv[3], int(sys.argv[4]), "
         "int(sys.argv[5]))")
_DTYPES = {"<f4": np.float32, "<u4": np.uint32}


def read_scene(path: str, data: bytes, flags: int, read: Callable[[str, str], bytes] | None,
               quotable: bool) -> SimpleNamespace:
    """Assimp's scene of the model `path` (bytes `data`), as plain arrays and dicts."""
    where = Location(path_override=path)
    ext = os.path.splitext(path)[1].lower()
    name = "model" + ext
    files = {name: data}
    if ext in (".gltf", ".glb"):
        files[name] = _gltf_with_checked_buffers(path, data, ext, read, files)
    folder = tempfile.mkdtemp(prefix="nauscat-model-")
    try:
        for fname, content in files.items():
            with open(os.path.join(folder, fname), "wb") as fh:
                fh.write(content)
        out, code = _run_child(folder, name, flags, path)
    finally:
        shutil.rmtree(folder, ignore_errors=True)
    if code < 0:
        sig = -code
        sname = signal.Signals(sig).name if sig in signal.Signals._value2member_map_ else str(sig)
        raise LoadError(f"model {path}: Assimp crashed reading it (signal {sig}, {sname}): the file is malformed, "
                        "or needs more memory than the limit (NAUSCAT_MAX_MEMORY) allows; nothing of it was used",
                        where)
    header, blob = _split(out, path)
    if "error" in header:
        reason = str(header["error"]) if quotable else (
            "its reason is not shown for a file outside the project's folder (pass --allow-outside FOLDER to see it)")
        raise LoadError(f"cannot read model {path}: Assimp: {reason}", where)
    if not header.get("confined") and ext in UNCONFINED_REFUSED:
        raise LoadError(f"model {path}: a {ext} model may name other files, which Assimp would open itself, and "
                        "this system does not let nauscat confine Assimp to the checked files (no unprivileged "
                        "user namespaces): refused", where)
    return _scene(header, blob, path)


def _run_child(folder: str, name: str, flags: int, path: str) -> tuple[bytes, int]:
    child = os.path.join(os.path.dirname(os.path.abspath(__file__)), "assimp_child.py")
    env = {k: v for k, v in os.environ.items() if k in ("PATH", "LANG", "LC_ALL", "HOME")}
    env["OPENBLAS_NUM_THREADS"] = "1"
    try:
        proc = subprocess.run([sys.executable, "-I", "-c", _BOOT, child, folder, name, str(flags), str(memory_limit())],
                              stdin=subprocess.DEVNULL, capture_output=True, timeout=MODEL_SECONDS, env=env,
                              cwd=folder)
    except subprocess.TimeoutExpired:
        raise LoadError(f"model {path}: Assimp took longer than {MODEL_SECONDS} s reading it; stopped",
                        Location(path_override=path)) from None
    return proc.stdout, proc.returncode


def _split(out: bytes, path: str) -> tuple[dict, bytes]:
    head, sep, blob = out.partition(b"\n")
    try:
        header = json.loads(head.decode("utf-8")) if sep else None
    except (UnicodeDecodeError, ValueError):
        header = None
    if not isinstance(header, dict):
        raise LoadError(f"model {path}: Assimp's reader ended without a result", Location(path_override=path))
    return header, blob


def _array(spec, blob: bytes, path: str) -> np.ndarray:
    try:
        offset, nbytes, dtype, shape = spec
        dtype = _DTYPES[dtype]
        shape = tuple(int(n) for n in shape)
        count = int(np.prod(shape, dtype=object)) if shape else 1
        if offset < 0 or offset + nbytes > len(blob) or count * np.dtype(dtype).itemsize != nbytes:
            raise ValueError
        return np.frombuffer(blob, dtype=dtype, count=count, offset=offset).reshape(shape)
    except (ValueError, TypeError, KeyError):
        raise LoadError(f"model {path}: Assimp's reader sent malformed arrays", Location(path_override=path)) from None


def _scene(header: dict, blob: bytes, path: str) -> SimpleNamespace:
    where = Location(path_override=path)
    meshes = []
    for k, spec in enumerate(header.get("meshes") or []):
        arrays = {key: _array(value, blob, path) for key, value in spec["arrays"].items()}
        n = int(spec["num_vertices"])
        idx = arrays["indices"]
        if len(idx) and int(idx.max()) >= n:  # Assimp would have handed out an index past the vertices
            raise LoadError(f"model {path}: mesh {k} ('{spec.get('name', '')}') has a face index {int(idx.max())} "
                            f"past its {n} vertices", where)
        meshes.append(SimpleNamespace(name=spec.get("name", ""), num_vertices=n, num_faces=int(spec["num_faces"]),
                                      num_indices=int(spec["num_indices"]), material_index=int(spec["material_index"]),
                                      uv_components=int(spec.get("uv_components", 2)),
                                      vertices=arrays["vertices"], normals=arrays.get("normals"),
                                      texcoords=arrays.get("texcoords"), colors=arrays.get("colors"), indices=idx))
    return SimpleNamespace(meshes=meshes, materials=list(header.get("materials") or []),
                           root_node=_node(header.get("root") or {}))


def _node(spec: dict) -> SimpleNamespace:
    return SimpleNamespace(transformation=[float(x) for x in spec.get("transformation", np.eye(4).ravel())],
                           mesh_indices=[int(i) for i in spec.get("mesh_indices", [])],
                           children=[_node(c) for c in spec.get("children", [])])


# ------------------------------------------------------------------------------- glTF references
def _gltf_with_checked_buffers(path: str, data: bytes, ext: str, read, files: dict) -> bytes:
    """The glTF with each external buffer read through `read` (the access rule) into `files` under a
    private name, and its URI rewritten to that name. Unparsable JSON goes to Assimp as it is (it
    says what is wrong; there is nothing to rewrite in it)."""
    if ext == ".glb":
        return _glb(path, data, read, files)
    try:
        doc = json.loads(data.decode("utf-8-sig"))
    except (UnicodeDecodeError, ValueError):
        return data
    if not _rewrite(doc, path, read, files):
        return data
    return json.dumps(doc).encode("utf-8")


def _rewrite(doc, path: str, read, files: dict) -> bool:
    buffers = doc.get("buffers") if isinstance(doc, dict) else None
    changed = False
    for i, buf in enumerate(buffers if isinstance(buffers, list) else []):
        uri = buf.get("uri") if isinstance(buf, dict) else None
        if not isinstance(uri, str) or uri.startswith("data:"):
            continue
        target = os.path.join(os.path.dirname(path), urllib.parse.unquote(uri).replace("\\", "/"))
        if read is None:
            raise LoadError(f"model {path}: its buffer '{uri}' cannot be checked here", Location(path_override=path))
        files[f"buffer{i}.bin"] = read(os.path.normpath(target), "glTF buffer")
        buf["uri"] = f"buffer{i}.bin"
        changed = True
    return changed


def _glb(path: str, data: bytes, read, files: dict) -> bytes:
    if len(data) < 20 or data[:4] != b"glTF":
        return data
    length, kind = struct.unpack_from("<II", data, 12)
    if kind != 0x4E4F534A or 20 + length > len(data):  # 'JSON'
        return data
    try:
        doc = json.loads(data[20:20 + length].decode("utf-8"))
    except (UnicodeDecodeError, ValueError):
        return data
    if not _rewrite(doc, path, read, files):
        return data
    text = json.dumps(doc).encode("utf-8")
    text += b" " * (-len(text) % 4)
    rest = data[20 + length:]
    total = 12 + 8 + len(text) + len(rest)
    return data[:4] + struct.pack("<II", struct.unpack_from("<I", data, 4)[0], total) + \
        struct.pack("<II", len(text), 0x4E4F534A) + text + rest
