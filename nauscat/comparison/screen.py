"""Two pictures compared as a screen shows them (numpy only): the parity measure between Nau3D's
window and nauscat's render of the same project.

A screen shows 8-bit RGB; alpha is not shown, so it is dropped. The measures are the mean absolute
difference in 8-bit levels over every channel of every pixel, the fraction of pixels whose largest
channel difference exceeds `OFF_LEVELS` (24), and mean FLIP where flip-evaluator is installed. Two
pictures match when the mean is within `MATCH_MEAN` (3 levels) and at most `MATCH_OFF` (1 %) of the
pixels are off.

`first_differing_pass` names the first pass whose pixels differ: each pass that draws to the screen
owns the pixels it changed that no later pass changes again; the first pass whose owned pixels do not
match is the one to look at."""
from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

from .metrics import flip_mean

OFF_LEVELS = 24
MATCH_MEAN = 3.0
MATCH_OFF = 0.01


@dataclass
class ScreenDiff:
    mean_levels: float  # mean |a - b| over RGB, in 8-bit levels
    off_fraction: float  # pixels whose largest channel difference is > OFF_LEVELS
    flip: float | None  # mean FLIP (None without flip-evaluator)
    size: tuple[int, int]  # width, height

    @property
    def matches(self) -> bool:
        return self.mean_levels <= MATCH_MEAN and self.off_fraction <= MATCH_OFF

    def as_dict(self) -> dict:
        return {**asdict(self), "matches": self.matches}


def as_screen(image: np.ndarray) -> np.ndarray:
    """An image as the screen shows it: (H, W, 3) uint8. Grey images are repeated, alpha dropped;
    floats in [0, 1] are quantised as the window would (round to nearest)."""
    a = np.asarray(image)
    if a.ndim == 2:
        a = a[..., None]
    if a.dtype != np.uint8:
        a = (np.clip(np.nan_to_num(a.astype(np.float64)), 0.0, 1.0) * 255.0 + 0.5).astype(np.uint8)
    if a.shape[2] == 1:
        a = np.repeat(a, 3, axis=2)
    elif a.shape[2] == 2:
        a = np.concatenate([a, np.zeros_like(a[..., :1])], axis=2)
    return np.ascontiguousarray(a[..., :3])


def levels(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """|a - b| per channel in 8-bit levels, (H, W, 3) int."""
    return np.abs(as_screen(a).astype(np.int16) - as_screen(b).astype(np.int16))


def compare(reference: np.ndarray, test: np.ndarray, with_flip: bool = True) -> ScreenDiff:
    """The screen difference of `test` against `reference` (same width and height)."""
    ra, tb = as_screen(reference), as_screen(test)
    if ra.shape != tb.shape:
        raise ValueError(f"sizes differ: {ra.shape[1]}x{ra.shape[0]} against {tb.shape[1]}x{tb.shape[0]}")
    d = levels(ra, tb)
    off = float(np.count_nonzero(d.max(axis=2) > OFF_LEVELS)) / (d.shape[0] * d.shape[1])
    flip = flip_mean(ra, tb) if with_flip else None
    return ScreenDiff(float(d.mean()), off, flip, (ra.shape[1], ra.shape[0]))


def heat(reference: np.ndarray, test: np.ndarray, vmax: float = 64.0) -> np.ndarray:
    """The largest channel difference per pixel on nauscat's heat ramp (0 black, `vmax` levels red)."""
    from ..images import heat_map

    return heat_map(levels(reference, test).max(axis=2).astype(np.float64), vmax)


def owned_pixels(states: list[np.ndarray]) -> list[np.ndarray]:
    """For the screen after each pass (in order), the mask of pixels that pass changed and no later
    pass changed again. The first state's pass owns every pixel that no later pass changes."""
    screens = [as_screen(s).astype(np.int16) for s in states]
    changed = [np.ones(screens[0].shape[:2], bool)] + \
        [np.any(screens[k] != screens[k - 1], axis=2) for k in range(1, len(screens))]
    owned, later = [], np.zeros_like(changed[0])
    for mask in reversed(changed):
        owned.append(mask & ~later)
        later |= mask
    return owned[::-1]


def first_differing_pass(reference: np.ndarray, names: list[str], states: list[np.ndarray]) -> str | None:
    """The first of the screen passes `names` (with the screen after each, `states`) whose owned
    pixels do not match `reference`; None when every pass's pixels match."""
    if not states:
        return None
    d = levels(reference, states[-1])
    for name, mask in zip(names, owned_pixels(states)):
        n = int(mask.sum())
        if not n:
            continue
        part = d[mask]
        mean = float(part.mean())
        off = float(np.count_nonzero(part.max(axis=1) > OFF_LEVELS)) / n
        if mean > MATCH_MEAN or off > MATCH_OFF:  # the match criteria, on the pass's own pixels
            return name
    return None
