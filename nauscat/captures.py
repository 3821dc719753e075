"""Per-pass captures as data: after each pass of the captured frame, every target it wrote, at native
precision, plus the timings and the GL implementation — a `Capture` in memory, or a folder on disk
(`manifest.json`, one `.npy` per output and a PNG to look at). GL-free: comparing two capture
folders needs no OpenGL (render/capture.py makes captures)."""
from __future__ import annotations

import hashlib
import json
import os
import re
from dataclasses import dataclass, field

import numpy as np

from .errors import LoadError, NauscatError
from .project import model as m
from .project.plan import OUTPUT

MANIFEST = "manifest.json"
FORMAT = "nauscat-capture-1"


@dataclass
class PassCapture:
    name: str
    pass_class: str
    seconds: float | None  # wall time of the pass alone, None when it did not run in the frame
    outputs: dict[str, np.ndarray] = field(default_factory=dict)  # short name -> (H, W, C) array
    status: str = "ran"  # "ran", "skipped" (not needed for the output) or "idle" (mode: not this frame)
    reason: str = ""
    masks: dict[str, np.ndarray] = field(default_factory=dict)  # output -> (H, W) bool: the pixels it defines


@dataclass
class Capture:
    passes: list[PassCapture]
    info: dict

    def pass_named(self, name: str) -> PassCapture | None:
        return next((p for p in self.passes if p.name == name), None)

    @property
    def final(self) -> np.ndarray | None:
        """The displayable result: the last snapshot of the output."""
        for p in reversed(self.passes):
            if OUTPUT in p.outputs:
                return p.outputs[OUTPUT]
        return None


def short_name(target: str) -> str:
    return target.partition("::")[2] or target


def file_hash(path: str) -> str:
    digest = hashlib.sha256()
    with open(path, "rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


TOLERANCE_ATTRIBUTES = {"diffTolerance": "fail", "diffWarnTolerance": "warn", "diffFailPercent": "fail_percent"}


def pass_tolerances(pipeline: m.Pipeline) -> dict[str, dict[str, float]]:
    """Per-pass diff tolerances a project sets with PASS user attributes (diffTolerance,
    diffWarnTolerance, diffFailPercent) — only those the pass sets itself."""
    out = {}
    for p in pipeline.passes:
        chosen = {key: float(p.values[attr]) for attr, key in TOLERANCE_ATTRIBUTES.items() if attr in p.explicit}
        if chosen:
            out[p.name] = chosen
    return out


# --------------------------------------------------------------------------------------- on disk

def _safe(name: str) -> str:
    return re.sub(r"[^A-Za-z0-9._-]+", "_", name).strip("_") or "x"


def save(cap: Capture, folder: str) -> str:
    """Write a capture folder, all or nothing: it is filled under a temporary name and replaces
    `folder` only once complete (an interrupted or failed capture leaves the previous one)."""
    from .files import atomic_folder, atomic_write, write_png, write_text
    from .images import to_display

    with atomic_folder(folder) as tmp:
        entries = []
        for index, p in enumerate(cap.passes):
            entry = {"index": index, "name": p.name, "class": p.pass_class, "status": p.status, "reason": p.reason,
                     "seconds": p.seconds, "outputs": []}
            if p.outputs:
                sub = f"{index:02d}-{_safe(p.name)}"
                os.makedirs(os.path.join(tmp, sub), exist_ok=True)
                for out_name, arr in p.outputs.items():
                    base = os.path.join(sub, _safe(out_name))
                    atomic_write(os.path.join(tmp, base + ".npy"), lambda fh, a=arr: np.save(fh, a))
                    write_png(os.path.join(tmp, base + ".png"), to_display(arr, depth=out_name.endswith("Depth")))
                    entry["outputs"].append({"name": out_name, "npy": base + ".npy", "png": base + ".png",
                                             "shape": list(arr.shape), "dtype": str(arr.dtype), **_summary(arr)})
            entries.append(entry)
        manifest = dict(cap.info, passes=entries)
        write_text(os.path.join(tmp, MANIFEST), json.dumps(manifest, indent=2))
    return os.path.join(folder, MANIFEST)


def _summary(arr: np.ndarray) -> dict:
    floating = arr.dtype.kind == "f"
    finite = np.isfinite(arr) if floating else np.ones(arr.shape, bool)
    return {"nan": int(np.isnan(arr).sum()) if floating else 0, "inf": int(np.isinf(arr).sum()) if floating else 0,
            "min": float(arr[finite].min()) if finite.any() else None,
            "max": float(arr[finite].max()) if finite.any() else None}


def load_capture(folder: str, budget: list[int] | None = None) -> Capture:
    """A capture folder, read as untrusted input: the manifest and every array it names must be
    regular files inside the folder, arrays are checked from their header before they are read, and
    the tolerances it carries must be finite."""
    from .files import read_regular

    path = os.path.join(folder, MANIFEST)
    if not os.path.exists(path):
        raise LoadError(f"{folder} is not a capture folder: no {MANIFEST} in it")
    try:
        manifest = json.loads(read_regular(path, "capture manifest").decode("utf-8", errors="replace"))
    except json.JSONDecodeError as exc:
        raise LoadError(f"{path}:{exc.lineno}:{exc.colno}: not valid JSON: {exc.msg}") from None
    if not isinstance(manifest, dict) or manifest.get("format") != FORMAT:
        found = manifest.get("format") if isinstance(manifest, dict) else type(manifest).__name__
        raise LoadError(f"{path}: unknown capture format {found!r}; expected {FORMAT}")
    _check_tolerances(path, manifest.get("tolerances", {}))
    passes = []
    try:
        for entry in manifest.get("passes", []):
            outputs = {}
            for out in entry.get("outputs", []):
                npy = os.path.join(folder, str(out["npy"]))
                outputs[str(out["name"])] = read_image_array(npy, "captured array", root=folder, budget=budget)
            passes.append(PassCapture(str(entry["name"]), str(entry.get("class", "default")), entry.get("seconds"),
                                      outputs, str(entry.get("status", "ran")), str(entry.get("reason", ""))))
    except (KeyError, TypeError, AttributeError) as exc:
        raise LoadError(f"{path}: a pass or output entry lacks or misuses the field {exc}") from None
    info = {k: v for k, v in manifest.items() if k != "passes"}
    return Capture(passes, info)


def _check_tolerances(path: str, tolerances) -> None:
    import math

    if not isinstance(tolerances, dict):
        raise LoadError(f"{path}: 'tolerances' must map pass names to tolerances")
    for name, values in tolerances.items():
        if not isinstance(values, dict):
            raise LoadError(f"{path}: tolerances of pass '{name}' must be an object")
        for key, value in values.items():
            if key not in ("fail", "warn", "fail_percent") or not isinstance(value, (int, float)) \
                    or not math.isfinite(value) or value < 0:
                raise LoadError(f"{path}: tolerance {key}={value!r} of pass '{name}' is not a finite number >= 0 "
                                "(valid keys: fail, warn, fail_percent)")


# ------------------------------------------------------------------------------ reading arrays safely
IMAGE_KINDS = "biuf"  # booleans, integers and real floats: an image; never complex, strings, records, dates


def read_image_array(path: str, what: str, *, root: str | None = None, budget: list[int] | None = None) -> np.ndarray:
    """An image array from a .npy file, refused with a clear message before it is loaded when it is not
    a regular file, lies outside `root` (a capture's folder), is not (H, W) or (H, W, C) of a real
    numeric dtype, or would take more than what is left of `budget` ([bytes left], shared by the
    arrays of one comparison; the memory limit by default)."""
    import math

    from .limits import memory_limit

    if root is not None:
        real, top = os.path.realpath(path), os.path.realpath(root)
        if os.path.commonpath([real, top]) != top:
            raise LoadError(f"{what} {path} leads outside the capture folder {top}: refused")
    budget = budget if budget is not None else [memory_limit()]
    with open_npy_header(path, what) as (shape, fortran, dtype, fh):
        if dtype.hasobject or dtype.kind not in IMAGE_KINDS or dtype.fields is not None or dtype.subdtype:
            raise LoadError(f"{what} {path} holds {dtype} values; an image array holds real numbers "
                            "(bool, integers or floats)")
        if len(shape) not in (2, 3) or any(n <= 0 for n in shape):
            raise LoadError(f"{what} {path}: an image array is (H, W) or (H, W, C) with no empty axis; this one is "
                            f"{shape}")
        if len(shape) == 3 and shape[2] > 4:
            raise LoadError(f"{what} {path}: an image has 1 to 4 channels; this one has {shape[2]}")
        elements = math.prod(shape)  # Python integers: a shape's count cannot wrap around
        nbytes = elements * dtype.itemsize
        on_disk = os.fstat(fh.fileno()).st_size - fh.tell()
        if nbytes > on_disk:
            raise LoadError(f"{what} {path} is truncated: its header says {'x'.join(map(str, shape))} {dtype} "
                            f"({nbytes} bytes of data), the file holds {on_disk}; nothing was read")
        needed = nbytes + elements * 8  # and the float64 working copy the metrics make
        if needed > budget[0]:
            raise LoadError(f"{what} {path} is {'x'.join(map(str, shape))} {dtype}: comparing it needs "
                            f"{needed / 2 ** 20:.0f} MiB, over the {budget[0] / 2 ** 20:.0f} MiB left of the memory limit "
                            "(NAUSCAT_MAX_MEMORY); nothing was read")
        budget[0] -= needed
        data = fh.read(nbytes + 1)
    if len(data) != nbytes:
        raise LoadError(f"{what} {path} is truncated: {len(data)} bytes of data for a {shape} {dtype} array")
    arr = np.frombuffer(data, dtype=dtype).reshape(shape, order="F" if fortran else "C")
    arr = np.ascontiguousarray(arr)
    return arr if arr.ndim == 3 else arr[..., None]


class open_npy_header:
    """Read a .npy file's header (no data) from a regular file: (shape, fortran order, dtype, file)."""

    def __init__(self, path: str, what: str):
        self.path, self.what = path, what

    def __enter__(self):
        import stat as _stat

        try:
            fd = os.open(self.path, os.O_RDONLY | os.O_NONBLOCK)
        except OSError as exc:
            raise LoadError(f"cannot read {self.what} {self.path}: {exc.strerror}") from None
        st = os.fstat(fd)
        if not _stat.S_ISREG(st.st_mode):
            os.close(fd)
            raise LoadError(f"{self.what} {self.path} is not a regular file: refused")
        os.set_blocking(fd, True)
        self.fh = os.fdopen(fd, "rb")
        try:
            version = np.lib.format.read_magic(self.fh)
            reader = {(1, 0): np.lib.format.read_array_header_1_0, (2, 0): np.lib.format.read_array_header_2_0}
            if version not in reader:
                raise ValueError(f"unknown .npy version {version}")
            shape, fortran, dtype = reader[version](self.fh, max_header_size=10000)
        except (ValueError, OSError, SyntaxError, TypeError) as exc:
            self.fh.close()
            raise LoadError(f"{self.what} {self.path} is not a readable .npy array: {exc}") from None
        return tuple(int(n) for n in shape), fortran, np.dtype(dtype), self.fh

    def __exit__(self, *exc):
        self.fh.close()


def erode(mask: np.ndarray, pixels: int) -> np.ndarray:
    """`mask` shrunk by `pixels` (4-neighbourhood): the pixels at least that far inside it."""
    out = mask.copy()
    for _ in range(pixels):
        shrunk = out.copy()
        shrunk[1:, :] &= out[:-1, :]
        shrunk[:-1, :] &= out[1:, :]
        shrunk[:, 1:] &= out[:, :-1]
        shrunk[:, :-1] &= out[:, 1:]
        out = shrunk
    return out
