"""Arrays to pictures: display versions of outputs and heat maps of differences (numpy only; used by
the CLI, captures and reports alike)."""
from __future__ import annotations

import numpy as np

NAN_COLOUR = (255, 0, 255)  # magenta: impossible to miss
INF_COLOUR = (0, 255, 255)
# heat ramp stops (value in [0, 1] -> RGB), dark blue through teal, green and yellow to red
HEAT_STOPS = [(0.0, (0, 0, 0)), (0.15, (20, 30, 140)), (0.35, (0, 150, 170)), (0.55, (60, 190, 60)),
              (0.75, (240, 220, 40)), (1.0, (230, 30, 20))]


def normalised(arr: np.ndarray) -> np.ndarray:
    """Values as float64 in their natural units: 8- and 16-bit normalised formats in [0, 1]."""
    if arr.dtype == np.uint8:
        return arr.astype(np.float64) / 255.0
    if arr.dtype == np.uint16:
        return arr.astype(np.float64) / 65535.0
    return arr.astype(np.float64)


def _rgb(arr: np.ndarray) -> np.ndarray:
    c = arr.shape[2]
    if c == 1:
        return np.repeat(arr, 3, axis=2)
    if c == 2:
        return np.concatenate([arr, np.zeros_like(arr[..., :1])], axis=2)
    return arr[..., :3]


def to_display(arr: np.ndarray, depth: bool = False, keep_alpha: bool = False) -> np.ndarray:
    """An 8-bit picture of any output: RGB, or RGBA for an RGBA output with `keep_alpha` (a float
    alpha clipped to [0, 1]; colours above 1 are mapped, alpha never is).
    Floats within [0, 1] are shown as they are, larger ones through x / (1 + x); NaN is magenta and
    Inf cyan; depth is stretched to its range. A layered attachment (LAYERS, H, W, C) shows its layers
    side by side, layer 0 on the left."""
    if arr.ndim == 4:
        return np.concatenate([to_display(layer, depth, keep_alpha) for layer in arr], axis=1)
    if arr.dtype == np.uint8:
        return np.ascontiguousarray(arr if keep_alpha and arr.shape[2] == 4 else _rgb(arr))
    values = normalised(arr)
    finite = np.isfinite(values)
    safe = np.where(finite, values, 0.0)
    if depth:
        lo, hi = (safe[finite].min(), safe[finite].max()) if finite.any() else (0.0, 1.0)
        safe = (safe - lo) / (hi - lo) if hi > lo else np.zeros_like(safe)
    elif finite.any() and safe.max() > 1.0:
        safe = np.clip(safe, 0.0, None)
        safe = safe / (1.0 + safe)
    out = (np.clip(_rgb(safe), 0.0, 1.0) * 255.0 + 0.5).astype(np.uint8)
    bad_nan = np.isnan(values).any(axis=2)
    bad_inf = np.isinf(values).any(axis=2)
    out[bad_inf] = INF_COLOUR
    out[bad_nan] = NAN_COLOUR
    if keep_alpha and arr.shape[2] == 4 and not depth:  # alpha as stored, clipped to [0, 1]
        alpha = (np.clip(np.nan_to_num(values[..., 3]), 0.0, 1.0) * 255.0 + 0.5).astype(np.uint8)
        out = np.concatenate([out, alpha[..., None]], axis=2)
    return out


def heat_ramp(t: np.ndarray) -> np.ndarray:
    t = np.clip(t, 0.0, 1.0)
    xs = [s[0] for s in HEAT_STOPS]
    return np.stack([np.interp(t, xs, [s[1][k] for s in HEAT_STOPS]) for k in range(3)], axis=-1).astype(np.uint8)


def heat_map(error: np.ndarray, vmax: float) -> np.ndarray:
    """Per-pixel error (H, W) on the ramp, 0 -> black, `vmax` -> red; non-finite pixels magenta. A
    layered output's (LAYERS, H, W) shows its layers side by side."""
    if error.ndim == 3:
        return np.concatenate([heat_map(layer, vmax) for layer in error], axis=1)
    finite = np.isfinite(error)
    t = np.where(finite, error, 0.0) / vmax if vmax > 0 else np.zeros(error.shape)
    out = heat_ramp(t)
    out[~finite] = NAN_COLOUR
    return out


def css_gradient() -> str:
    """The same ramp as a CSS gradient, for the report's colour scale."""
    return ", ".join(f"rgb{rgb} {int(pos * 100)}%" for pos, rgb in HEAT_STOPS)
