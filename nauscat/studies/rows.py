"""The rows of a sweep: the baseline every time is given against, grouping by view and size, and
the Pareto front of time against error (used by the bench and its charts)."""
from __future__ import annotations

import math

# O'Neil's original, the baseline every time is also given against: the method that declares the
# RENDERER attribute bBaseline, at 2 samples per ray and 96 slices (GPU Gems 2, chapter 16)
BASELINE = {"SAMPLES": 2.0, "EARTH_SLICES": 96.0}
AMORTISE_FRAMES = 60  # the precomputation is shown as its own column and spread over this many frames
REGIONS = ("sky", "ground")


def is_baseline(row: dict) -> bool:
    tuned = dict(map(tuple, row.get("tuned", ())))
    return bool(row.get("baseline")) and all(tuned.get(k) == v for k, v in BASELINE.items())


def pareto_front(results: list[dict], error_key: str = "rel_rmse", time_key: str = "amortised_ms") -> list[dict]:
    """The configurations no other one beats on both time and error (rows without the error are left out)."""
    front, best = [], math.inf
    rows = [r for r in results if r.get(error_key) is not None and r.get(time_key) is not None]
    for r in sorted(rows, key=lambda r: (r[time_key], r[error_key])):
        if r[error_key] < best:
            front.append(r)
            best = r[error_key]
    return front


def groups(results: list[dict]) -> dict[tuple, list[dict]]:
    out: dict[tuple, list[dict]] = {}
    for r in results:
        out.setdefault((r["scene"], r["pipeline"], tuple(r["size"])), []).append(r)
    return out
