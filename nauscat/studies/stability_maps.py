"""The stability study's maps (studies/stability.py): the error of each port over two of the sweep's
axes, with the points that gave NaN/Inf marked."""
from __future__ import annotations

import math
import os

import numpy as np

NONFINITE_COLOUR = "#ff00ff"


def draw_maps(results: list[dict], folder: str, spec: dict) -> list[str]:
    """One PNG per map: for each port, the relative RMSE of the sky over the map's two axes (`spec`:
    map name -> (x key, x values, y key, y values)), NaN/Inf in magenta."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.colors import LogNorm

    maps = {}
    for r in results:
        maps.setdefault(r["map"], []).append(r)
    paths = []
    for name, rows in maps.items():
        kx, _, ky, _ = spec[name]
        ports = list(dict.fromkeys(r["port"] for r in rows))
        xs = sorted({r[kx] for r in rows})
        ys = sorted({r[ky] for r in rows})
        fig, axes = plt.subplots(1, len(ports), figsize=(4.6 * len(ports), 4.4), squeeze=False)
        fig.subplots_adjust(top=0.80, bottom=0.16, left=0.05, right=0.88, wspace=0.3)
        norm = LogNorm(vmin=1e-3, vmax=10.0)
        for ax, port in zip(axes[0], ports):
            grid = np.full((len(ys), len(xs)), np.nan)
            bad = np.zeros((len(ys), len(xs)), bool)
            for r in rows:
                if r["port"] != port:
                    continue
                i, j = ys.index(r[ky]), xs.index(r[kx])
                if r["nan_inf"]:
                    bad[i, j] = True
                elif r["rel_rmse"] is not None:
                    grid[i, j] = max(r["rel_rmse"], 1e-3)
            im = ax.imshow(grid, origin="lower", cmap="viridis", norm=norm, aspect="auto")
            for i in range(len(ys)):
                for j in range(len(xs)):
                    if bad[i, j]:
                        ax.add_patch(plt.Rectangle((j - 0.5, i - 0.5), 1, 1, color=NONFINITE_COLOUR))
                        ax.text(j, i, "NaN/Inf", ha="center", va="center", fontsize=7, color="white")
                    elif not math.isnan(grid[i, j]):
                        ax.text(j, i, f"{grid[i, j]:.2g}", ha="center", va="center", fontsize=7,
                                color="white" if grid[i, j] < 0.3 else "black")
                    else:
                        ax.text(j, i, "–", ha="center", va="center", fontsize=8, color="#999")
            ax.set_xticks(range(len(xs)), [f"{x:g}" for x in xs], fontsize=7, rotation=30)
            ax.set_yticks(range(len(ys)), [f"{y:g}" for y in ys], fontsize=7)
            ax.set_xlabel(kx.replace("_", " "))
            ax.set_ylabel(ky.replace("_", " "))
            ax.set_title(port, fontsize=10)
        fig.colorbar(im, ax=axes[0].tolist(), label="relative RMSE of the sky (magenta: NaN/Inf)", shrink=0.85)
        fig.suptitle(f"stability: {name}\n–: not measured (no sky in view, e.g. the camera below the ground or far "
                     "away; or the sun below the horizon, where single scattering is dark); NaN/Inf counted everywhere",
                     fontsize=9)
        path = os.path.join(folder, "map-" + name.replace(" ", "-") + ".png")
        fig.savefig(path, dpi=85)
        plt.close(fig)
        paths.append(path)
    return paths


