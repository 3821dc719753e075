"""The comparison harness (nauscat.compare): capture two ports of a pipeline and diff them pass by pass.

    result = nauscat.compare("projects/earth-from-space/unity.xml", "projects/earth-from-space/nau.xml")
    result.exit_code, result.first_divergent, result.result("ground", "ground").metrics.max_abs

A source is a project file, `project.xml#pipeline`, a capture folder, an image `.npy` (one pass
'reference' with output 'radiance'; or, with a layout sidecar OUT.json beside it, the passes the
sidecar lists, each output an array and optionally a mask), a loaded Project, or a Capture."""
from __future__ import annotations

import os

from ..errors import NauscatError
from ..project.options import Target
from . import report
from .diff import Comparison, Mapping, Tolerance, compare_captures

__all__ = ["compare", "Comparison", "Mapping", "Tolerance", "resolve", "report"]


def npy_capture(path: str, budget: list[int] | None = None):
    """A lone image (e.g. `nauscat reference` output) as a capture. With a layout sidecar (OUT.json,
    format nauscat-layout/1) beside OUT.npy: the passes it lists, each output read from its array and
    compared only where its mask holds (a mask: an array's pixels equal to a value). Without one: a
    one-pass capture, pass 'reference', output 'radiance'; map a port's pass onto it with --map.
    Every array is checked from its header before it is read."""
    from ..captures import Capture, PassCapture, read_image_array

    sidecar = path[:-4] + ".json"
    if os.path.isfile(sidecar):
        layout = _read_layout(sidecar)
        if layout is not None:
            return _layout_capture(path, sidecar, layout, budget)
    arr = read_image_array(path, "image array", budget=budget)
    return Capture([PassCapture("reference", "reference", None, {"radiance": arr})],
                   {"size": [arr.shape[1], arr.shape[0]], "project": path})


LAYOUT_FORMAT = "nauscat-layout/1"


def _read_layout(sidecar: str) -> dict | None:
    import json

    from ..files import read_regular

    try:
        data = json.loads(read_regular(sidecar, "layout sidecar", limit=1 << 20).decode("utf-8"))
    except (ValueError, UnicodeDecodeError) as exc:
        raise NauscatError(f"{sidecar}: not a layout sidecar (JSON): {exc}") from None
    if not isinstance(data, dict) or data.get("format") != LAYOUT_FORMAT:
        return None  # some other JSON beside the image: the image alone
    passes = data.get("passes")
    if not isinstance(passes, dict) or not passes:
        raise NauscatError(f"{sidecar}: a {LAYOUT_FORMAT} sidecar needs 'passes': {{pass: {{output: {{'array': FILE, "
                           "'mask': {'array': FILE, 'equals': N}}}}}")
    return data


def _mask_of(values, spec: dict, where: str):
    """The pixels whose value is one of spec['equals'] (a number or a list), each value's region
    shrunk by spec.get('erode', 0) pixels, so that pixels on a region's edge (which a rasteriser
    may draw either way) are left out."""
    import numpy as np

    from ..captures import erode

    equals = spec["equals"] if isinstance(spec["equals"], list) else [spec["equals"]]
    n = spec.get("erode", 0)
    if not all(isinstance(v, (int, float)) for v in equals) or not isinstance(n, int) or not 0 <= n <= 16:
        raise NauscatError(f"{where}: a mask's 'equals' is a number or a list of numbers and 'erode' an integer "
                           "0-16")
    out = np.zeros(values.shape, bool)
    for v in equals:
        out |= erode(values == v, n)
    return out


def _layout_capture(path: str, sidecar: str, layout: dict, budget):
    import numpy as np

    from ..captures import Capture, PassCapture, read_image_array

    folder = os.path.dirname(os.path.abspath(path))
    arrays: dict[str, np.ndarray] = {}

    def array(name) -> np.ndarray:
        if not isinstance(name, str) or os.path.basename(name) != name or not name.endswith(".npy"):
            raise NauscatError(f"{sidecar}: array '{name}' must be a .npy file beside the sidecar (a name, no folder)")
        if name not in arrays:
            full = os.path.join(folder, name)
            if not os.path.isfile(full):
                raise NauscatError(f"{sidecar}: array '{name}' is missing (expected {full})")
            arrays[name] = read_image_array(full, "layout array", budget=budget)
        return arrays[name]

    passes, size = [], None
    for pass_name, outputs in layout["passes"].items():
        if not isinstance(outputs, dict):
            raise NauscatError(f"{sidecar}: pass '{pass_name}' must map output names to {{'array': FILE}}")
        capture = PassCapture(str(pass_name), "layout", None)
        for out_name, spec in outputs.items():
            if not isinstance(spec, dict) or "array" not in spec:
                raise NauscatError(f"{sidecar}: {pass_name}.{out_name} needs 'array': FILE")
            arr = array(spec["array"])
            size = size or [int(arr.shape[1]), int(arr.shape[0])]
            capture.outputs[str(out_name)] = arr
            mask = spec.get("mask")
            if mask is not None:
                if not isinstance(mask, dict) or "array" not in mask or "equals" not in mask:
                    raise NauscatError(f"{sidecar}: {pass_name}.{out_name} mask needs 'array' and 'equals'")
                m = array(mask["array"])
                m = m[..., 0] if m.ndim == 3 else m
                if m.shape != arr.shape[:2]:
                    raise NauscatError(f"{sidecar}: {pass_name}.{out_name}: mask {m.shape} and array "
                                       f"{arr.shape[:2]} differ in size")
                capture.masks[str(out_name)] = _mask_of(m, mask, f"{sidecar}: {pass_name}.{out_name}")
        passes.append(capture)
    info = {"size": size, "project": path, "layout": {k: layout[k] for k in layout if k != "passes"}}
    return Capture(passes, info)


def resolve(source, size=None, frames: int = 1, ctx=None, camera_overrides=None, allow_scripts: bool = False,
            budget: list[int] | None = None):
    """Turn a source into (Capture, label, Project or None). A source is also (Project, pipeline)."""
    from ..captures import Capture, load_capture
    from ..project.loader import load
    from ..project.model import Project

    if isinstance(source, Capture):
        return source, source.info.get("project", "capture"), None
    pipeline = None
    if isinstance(source, tuple) and len(source) == 2 and isinstance(source[0], Project):
        source, pipeline = source
    if isinstance(source, Project):
        project, label = source, source.path + (f"#{pipeline}" if pipeline else "")
    else:
        target = Target.parse(str(source))
        path, pipeline = target.path, target.pipeline
        if os.path.isdir(path):
            return load_capture(path, budget), path, None
        if path.endswith(".npy") and os.path.isfile(path):
            return npy_capture(path, budget), path, None
        if not os.path.exists(path):
            raise NauscatError(f"diff source not found: {path} (a project .xml, PROJECT.xml#PIPELINE or a capture "
                               "folder)")
        project, label = load(path), str(source)
    if pipeline is not None and pipeline not in [p.name for p in project.pipelines]:
        raise NauscatError(f"{label}: no pipeline '{pipeline}'; pipelines: "
                           f"{', '.join(p.name for p in project.pipelines)}")
    from ..render.execution.capture import capture  # GL only when a project must be rendered

    return capture(project, size=size, frames=frames, pipeline=pipeline, ctx=ctx,
                   camera_overrides=camera_overrides, allow_scripts=allow_scripts), label, project


def compare(a, b, *, size=None, frames: int = 1, mapping: Mapping | str | None = None,
            tolerance: Tolerance | float = Tolerance(), per_pass: dict | None = None, flip: bool = True,
            same_camera: bool = True, ctx=None, allow_scripts: bool = False) -> Comparison:
    """Capture A and B at the same size (A's, unless `size`) and compare them pass by pass.
    With `same_camera`, B's cameras take A's values where both projects name the same camera."""
    if isinstance(tolerance, (int, float)):
        tolerance = Tolerance(fail=float(tolerance), warn=float(tolerance))
    if isinstance(mapping, str):
        mapping = Mapping.load(mapping)
    from ..limits import memory_limit

    budget = [memory_limit()]  # both sides' arrays together
    cap_a, label_a, project_a = resolve(a, size=size, frames=frames, ctx=ctx, allow_scripts=allow_scripts,
                                        budget=budget)
    size = size or tuple(cap_a.info.get("size", ())) or None
    overrides = None
    if same_camera and project_a is not None:
        keys = ("POSITION", "VIEW", "UP", "FOV", "NEAR", "FAR", "TYPE", "LEFT", "RIGHT", "TOP", "BOTTOM")
        overrides = {n: {k: c.values[k] for k in keys} for n, c in project_a.cameras.items()}
    cap_b, label_b, _ = resolve(b, size=size, frames=frames, ctx=ctx, camera_overrides=overrides,
                                allow_scripts=allow_scripts, budget=budget)
    return compare_captures(cap_a, cap_b, mapping, tolerance, per_pass, flip, label_a, label_b)
