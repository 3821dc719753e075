"""What the studies share: where the scattering scenes are, the sky pixels of a view, mask erosion,
and the process-pool worker set-up."""
from __future__ import annotations

import os
from pathlib import Path

import numpy as np


def projects_folder(given: str | None = None, check: bool = False) -> Path:
    """The scattering scenes: `given` (--projects), $NAUSCAT_PROJECTS, the checkout nauscat runs from,
    the copy an installed wheel carries (nauscat/scenes/), or ./projects. With `check`, a folder without the scenes is a clear error saying where it looked."""
    candidates = [Path(given)] if given else []
    if os.environ.get("NAUSCAT_PROJECTS"):
        candidates.append(Path(os.environ["NAUSCAT_PROJECTS"]))
    candidates += [Path(__file__).resolve().parents[2] / "projects",  # the checkout nauscat runs from
                   Path(__file__).resolve().parents[1] / "scenes" / "projects",  # the scenes a wheel ships
                   Path.cwd() / "projects"]
    if given or os.environ.get("NAUSCAT_PROJECTS"):
        candidates = candidates[:1]
    for folder in candidates:
        if (folder / "earth-from-space").is_dir() and (folder / "sunrise").is_dir():
            return folder
    if check:
        from ..errors import NauscatError

        raise NauscatError("the scattering scenes (earth-from-space/, sunrise/) are not in "
                           f"{' nor '.join(str(c) for c in candidates)}: pass --projects FOLDER or set "
                           "NAUSCAT_PROJECTS to the projects/ folder of a nauscat checkout")
    return candidates[0]


def sky_mask(origin, rays: np.ndarray, inner: float, outer: float) -> np.ndarray:
    """(N,) True for the rays from `origin` through the atmosphere (radius `outer`) that miss the
    planet (radius `inner`): the pixels a port's sky pass defines. A camera below the ground sees
    no sky."""
    origin = np.asarray(origin, float)
    b = rays @ origin
    oo = float(origin @ origin)
    c_in, c_out = oo - inner ** 2, oo - outer ** 2
    if c_in < 0:
        return np.zeros(len(rays), bool)
    misses = ~((b * b - c_in >= 0) & (-b + np.sqrt(np.maximum(b * b - c_in, 0)) > 0))
    air = (b * b - c_out > 0) & (-b + np.sqrt(np.maximum(b * b - c_out, 0)) > 0)
    return misses & air


def erode(mask: np.ndarray, pixels: int) -> np.ndarray:
    """`mask` shrunk by `pixels` (4-neighbourhood), so edge pixels a rasteriser may cover or not
    are left out."""
    from ..captures import erode as _erode

    return _erode(mask, pixels)


def worker_init(threads: int, parent: int | None = None) -> None:
    """Process-pool workers share the cores: give llvmpipe's rasteriser its share (and every
    result records it); they end with the process `parent` that made the pool, however it ends."""
    from ..lifetime import end_with_parent

    if parent is not None:
        end_with_parent(parent)
    os.environ["LP_NUM_THREADS"] = str(threads)


_CONTEXT = None


def worker_context():
    """The GL context of this process, made on first use and shared by every runtime the process
    builds (a study's worker renders many configurations: one context, not one each)."""
    global _CONTEXT
    if _CONTEXT is None:
        from ..render.gl.context import create_standalone

        _CONTEXT = create_standalone()
    return _CONTEXT


def stable(obj):
    """A value's content as nested tuples of plain values, for hashing (source locations left out)."""
    import dataclasses
    from types import MappingProxyType

    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        return (type(obj).__name__,) + tuple((f.name, stable(getattr(obj, f.name)))
                                             for f in dataclasses.fields(obj) if f.name not in ("loc", "explicit"))
    if isinstance(obj, (dict, MappingProxyType)):
        return tuple(sorted((str(k), stable(v)) for k, v in obj.items()))
    if isinstance(obj, (list, tuple, set, frozenset)):
        items = [stable(v) for v in obj]
        return tuple(sorted(items, key=repr)) if isinstance(obj, (set, frozenset)) else tuple(items)
    if obj is None or isinstance(obj, (bool, int, float, str)):
        return obj
    return type(obj).__name__
