"""Pass-by-pass comparison of two captures: align passes and outputs by name (or a mapping),
measure each aligned pair, find the first divergent pass. Arrays in, results out."""
from __future__ import annotations

import json
import math
from dataclasses import dataclass, field

import numpy as np

from ..errors import NauscatError
from ..captures import Capture, PassCapture
from .metrics import Metrics, flip_mean, measure

PASS, WARN, FAIL, SHAPE, ONLY_A, ONLY_B, IDLE = "pass", "warn", "fail", "shape", "only-a", "only-b", "idle"
EXIT_CODES = {PASS: 0, WARN: 1, ONLY_A: 1, ONLY_B: 1, IDLE: 0, FAIL: 2, SHAPE: 3}


@dataclass(frozen=True)
class Tolerance:
    """A pixel fails when a channel differs by more than `fail` (warns above `warn`); an output
    fails when more than `fail_percent` % of its pixels fail. Units: 8-bit outputs as [0, 1]."""

    fail: float = 1e-6
    warn: float = 1e-6
    fail_percent: float = 0.0

    def __post_init__(self):
        for name in ("fail", "warn", "fail_percent"):
            value = getattr(self, name)
            if not isinstance(value, (int, float)) or not math.isfinite(value) or value < 0:
                raise NauscatError(f"tolerance {name}={value!r} is not a finite number >= 0 (NaN or infinity would "
                                   "turn every failure into a pass)")

    def describe(self) -> str:
        return f"fail > {self.fail:g}, warn > {self.warn:g}, allowed {self.fail_percent:g} %"


@dataclass
class OutputResult:
    name_a: str
    name_b: str | None
    status: str
    tolerance: Tolerance
    metrics: Metrics | None = None
    shape_a: tuple | None = None
    shape_b: tuple | None = None
    dtype_a: str = ""
    dtype_b: str = ""
    note: str = ""


@dataclass
class PassResult:
    name_a: str | None
    name_b: str | None
    status: str
    outputs: list[OutputResult] = field(default_factory=list)
    note: str = ""

    @property
    def name(self) -> str:
        if self.name_a and self.name_b and self.name_a != self.name_b:
            return f"{self.name_a} ~ {self.name_b}"
        return self.name_a or self.name_b or "?"


@dataclass
class Comparison:
    a: Capture
    b: Capture
    passes: list[PassResult]
    first_divergent: str | None
    label_a: str = "A"
    label_b: str = "B"

    @property
    def exit_code(self) -> int:
        codes = [EXIT_CODES[p.status] for p in self.passes] + [EXIT_CODES[o.status] for p in self.passes
                                                                for o in p.outputs]
        if 3 in codes:
            return 3
        return max(codes, default=0)

    @property
    def ok(self) -> bool:
        return self.exit_code == 0

    def result(self, pass_name: str, output: str | None = None):
        for p in self.passes:
            if pass_name in (p.name_a, p.name_b, p.name):
                if output is None:
                    return p
                for o in p.outputs:
                    if output in (o.name_a, o.name_b):
                        return o
        raise KeyError(f"{pass_name}.{output}" if output else pass_name)

    def table(self) -> str:
        """A plain-text table of the aligned outputs."""
        rows = [("pass", "output", "status", "max |A-B|", "mean |A-B|", "RMSE", "PSNR dB", "% over", "FLIP")]
        for p in self.passes:
            if not p.outputs:
                rows.append((p.name, "-", p.status, "", "", "", "", "", ""))
            for o in p.outputs:
                mt = o.metrics
                if mt is None:  # an output one side has: named by that side (B's only: "~ NAME")
                    rows.append((p.name, o.name_a if o.name_a is not None else f"~ {o.name_b}", o.status,
                                 "", "", "", "", "", ""))
                    continue
                rows.append((p.name, o.name_a if o.name_a == o.name_b else f"{o.name_a} ~ {o.name_b}", o.status,
                             f"{mt.max_abs:.4g}", f"{mt.mean_abs:.4g}", f"{mt.rmse:.4g}",
                             "inf" if math.isinf(mt.psnr) else f"{mt.psnr:.1f}", f"{100 * mt.over_fail:.2f}",
                             "" if mt.flip is None else f"{mt.flip:.4f}"))
        widths = [max(len(str(r[i])) for r in rows) for i in range(len(rows[0]))]
        lines = ["  ".join(str(c).ljust(w) for c, w in zip(r, widths)).rstrip() for r in rows]
        lines.insert(1, "  ".join("-" * w for w in widths))
        if self.first_divergent:
            lines.append(f"first divergent pass: {self.first_divergent}")
        return "\n".join(lines)


@dataclass
class Mapping:
    """Which pass (and output) of B plays the part of each pass (and output) of A."""

    passes: dict[str, str] = field(default_factory=dict)
    outputs: dict[str, str] = field(default_factory=dict)  # "pass.output" or "output" -> B's output name

    @staticmethod
    def load(path: str) -> "Mapping":
        """JSON: {"passes": {"a": "b"}, "outputs": {"a_pass.out": "b_out"}}."""
        from ..files import read_regular

        try:
            data = json.loads(read_regular(path, "mapping file").decode("utf-8", errors="replace"))
        except json.JSONDecodeError as exc:
            raise NauscatError(f"{path}:{exc.lineno}:{exc.colno}: not valid JSON: {exc.msg}") from None
        if not isinstance(data, dict) or set(data) - {"passes", "outputs"}:
            raise NauscatError(f"{path}: a mapping is an object with 'passes' and/or 'outputs'; found "
                               f"{sorted(data) if isinstance(data, dict) else type(data).__name__}")
        for key in ("passes", "outputs"):
            value = data.get(key, {})
            if not isinstance(value, dict) or not all(isinstance(k, str) and isinstance(v, str)
                                                      for k, v in value.items()):
                raise NauscatError(f"{path}: '{key}' must map names to names (strings)")
        return Mapping(dict(data.get("passes", {})), dict(data.get("outputs", {})))


def _tolerance_for(name: str, output: str, overrides: dict[str, Tolerance], a: Capture,
                   default: Tolerance) -> Tolerance:
    for key in (f"{name}.{output}", name):
        if key in overrides:
            return overrides[key]
    from_project = a.info.get("tolerances", {}).get(name)
    if from_project:
        return Tolerance(**{**default.__dict__, **from_project})
    return default


def compare_captures(a: Capture, b: Capture, mapping: Mapping | None = None, tolerance: Tolerance = Tolerance(),
                     per_pass: dict[str, Tolerance] | None = None, flip: bool = True,
                     label_a: str = "A", label_b: str = "B") -> Comparison:
    mapping = mapping or Mapping()
    per_pass = per_pass or {}
    results: list[PassResult] = []
    used_b: set[str] = set()
    for pa in a.passes:
        b_name = mapping.passes.get(pa.name, pa.name)
        pb = b.pass_named(b_name)
        if pb is None:
            results.append(PassResult(pa.name, None, ONLY_A if pa.status == "ran" else IDLE,
                                      note=f"no pass '{b_name}' in {label_b}"))
            continue
        used_b.add(pb.name)
        results.append(_compare_pass(pa, pb, mapping, per_pass, a, tolerance, flip, label_a, label_b))
    for pb in b.passes:
        if pb.name not in used_b:
            results.append(PassResult(None, pb.name, ONLY_B if pb.status == "ran" else IDLE,
                                      note=f"no pass of {label_a} maps to it"))
    first = next((r.name for r in results if r.status in (FAIL, SHAPE)), None)
    return Comparison(a, b, results, first, label_a, label_b)


def _compare_pass(pa: PassCapture, pb: PassCapture, mapping: Mapping, per_pass, a: Capture, default: Tolerance,
                  flip: bool, label_a: str, label_b: str) -> PassResult:
    result = PassResult(pa.name, pb.name, PASS)
    if pa.status != "ran" or pb.status != "ran":
        if pa.status == pb.status:
            result.status, result.note = IDLE, f"{pa.status} on both sides: {pa.reason}"
        else:
            ran, idle = (label_a, label_b) if pa.status == "ran" else (label_b, label_a)
            result.status = ONLY_A if pa.status == "ran" else ONLY_B
            result.note = f"ran in {ran} only; in {idle}: {(pb if pa.status == 'ran' else pa).reason}"
        return result
    taken = set()
    for out_a, arr_a in pa.outputs.items():
        out_b = mapping.outputs.get(f"{pa.name}.{out_a}", mapping.outputs.get(out_a, out_a))
        tol = _tolerance_for(pa.name, out_a, per_pass, a, default)
        arr_b = pb.outputs.get(out_b)
        if arr_b is None:
            result.outputs.append(OutputResult(out_a, None, ONLY_A, tol, shape_a=arr_a.shape,
                                               note=f"{label_b}'s pass has no output '{out_b}'"))
            continue
        taken.add(out_b)
        arr_a, arr_b, mask = masked_outputs(pa, pb, out_a, out_b)
        out = _compare_output(out_a, out_b, arr_a, arr_b, tol, flip)
        if mask is not None:
            out.note = "; ".join(x for x in (out.note, f"compared on the {int(mask.sum())} pixels its mask defines")
                                 if x)
        result.outputs.append(out)
    for out_b, arr_b in pb.outputs.items():
        if out_b not in taken:
            # a layout (a reference image) lists what it defines: B's other outputs (depths) are not compared
            layout = pa.pass_class == "layout"
            result.outputs.append(OutputResult(None, out_b, IDLE if layout else ONLY_B, default, shape_b=arr_b.shape,
                                               note=f"not in {label_a}'s layout: not compared" if layout else
                                               f"{label_a}'s pass has no output that maps to it"))
    statuses = [o.status for o in result.outputs]
    for s in (SHAPE, FAIL, WARN, ONLY_A, ONLY_B):
        if s in statuses:
            result.status = s
            break
    return result


def masked_outputs(pa, pb, out_a: str, out_b: str):
    """The two outputs as compared, and the mask (None: every pixel): only where a side defines its
    output (e.g. a reference's sky pixels), both sides' other pixels counting as equal."""
    arr_a, arr_b = pa.outputs[out_a], pb.outputs[out_b]
    mask = _mask(pa.masks.get(out_a), pb.masks.get(out_b))
    if mask is not None and mask.shape == arr_a.shape[:2] == arr_b.shape[:2]:
        arr_a, arr_b = np.where(mask[..., None], arr_a, 0), np.where(mask[..., None], arr_b, 0)
    return arr_a, arr_b, mask


def common_channels(arr_a: np.ndarray, arr_b: np.ndarray):
    """RGBA against RGB (a port's target against a reference image): the channels both have."""
    if arr_a.ndim == arr_b.ndim == 3 and arr_a.shape[:2] == arr_b.shape[:2] and arr_a.shape[2] != arr_b.shape[2]:
        channels = min(arr_a.shape[2], arr_b.shape[2])
        return arr_a[..., :channels], arr_b[..., :channels]
    return arr_a, arr_b


def _mask(a, b):
    """The pixels both sides define (None: every pixel)."""
    if a is None:
        return b
    if b is None or a.shape != b.shape:
        return a
    return a & b


def _compare_output(name_a: str, name_b: str, arr_a: np.ndarray, arr_b: np.ndarray, tol: Tolerance,
                    flip: bool) -> OutputResult:
    res = OutputResult(name_a, name_b, PASS, tol, shape_a=tuple(arr_a.shape), shape_b=tuple(arr_b.shape),
                       dtype_a=str(arr_a.dtype), dtype_b=str(arr_b.dtype))
    arr_a, arr_b = common_channels(arr_a, arr_b)
    if arr_a.shape != res.shape_a or arr_b.shape != res.shape_b:
        res.note = f"compared the first {arr_a.shape[2]} channels ({res.shape_a[2]} against {res.shape_b[2]})"
    if arr_a.shape != arr_b.shape:
        res.status, res.note = SHAPE, f"shapes differ: {arr_a.shape} and {arr_b.shape}"
        return res
    mt = measure(arr_a, arr_b, tol.fail, tol.warn)
    if flip and name_a == "output":
        mt.flip = flip_mean(arr_a, arr_b)
    res.metrics = mt
    nonfinite_differs = (mt.nan_a, mt.inf_a) != (mt.nan_b, mt.inf_b)
    if mt.over_fail * 100.0 > tol.fail_percent or nonfinite_differs:
        res.status = FAIL
        if nonfinite_differs:
            res.note = f"non-finite values: A {mt.nan_a} NaN {mt.inf_a} Inf, B {mt.nan_b} NaN {mt.inf_b} Inf"
    elif mt.over_warn > 0 or mt.over_fail > 0:
        res.status = WARN
    return res
