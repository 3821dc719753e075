"""The bench's tables and charts: the Pareto fronts against the truth and against single
scattering (time: a frame plus the precomputation spread over AMORTISE_FRAMES frames, the
precomputation also its own column), and the error split into its numerical and model parts."""
from __future__ import annotations

import os

from .rows import AMORTISE_FRAMES, REGIONS, groups, is_baseline, pareto_front

PALETTE = ["#d62728", "#ff7f0e", "#1f77b4", "#9467bd", "#2ca02c", "#8c564b", "#e377c2", "#17becf", "#bcbd22",
           "#7f7f7f"]


def _pct(v) -> str:
    return "–" if v is None else (f"{100 * v:.3g} %" if v < 10 else f"{v:.3g}×")


def _num(v, fmt="{:.2f}") -> str:
    return "–" if v is None else fmt.format(v)


def front_table(results: list[dict]) -> str:
    """Per view: the front against the truth and against single scattering (sky rel. RMSE), each
    row with both errors of both regions split into numerical and model parts."""
    lines = []
    for (scene, pipeline, size), rows in groups(results).items():
        base = next((r for r in rows if is_baseline(r)), None)
        for against, title in (("truth", "against the truth (every order, the project's ground and ozone)"),
                               ("single", "against single scattering (orders=1, ground off)")):
            lines += [f"**{scene}** (view `{pipeline}`, {size[0]}×{size[1]}): the Pareto front {title}; time = a "
                      f"frame + precompute / {AMORTISE_FRAMES}"
                      + (f"; baseline {base['label']} {base['ms_median']:.2f} ms" if base else ""), "",
                      "| configuration | model | ms/frame | precompute ms | amortised ms | × baseline | sky: total "
                      "| numerical | model | vs single | ground: total | numerical | model | max 8-bit step |",
                      "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
            for r in pareto_front(rows, f"sky_{against}_rel_rmse"):
                cells = [r["label"], r["model"], _num(r["ms_median"]), _num(r["precompute_ms"], "{:.0f}"),
                         _num(r["amortised_ms"]), _num(r.get("x_baseline_amortised"))]
                for region in REGIONS:
                    cells += [_pct(r.get(f"{region}_truth_rel_rmse")), _pct(r.get(f"{region}_numerical_rel_rmse")),
                              _pct(r.get(f"{region}_model_rel_rmse"))]
                    if region == "sky":
                        cells.append(_pct(r.get("sky_single_rel_rmse")))
                cells.append(_num(r.get("max_8bit_step"), "{:.0f}"))
                lines.append("| " + " | ".join(cells) + " |")
            lines.append("")
    return "\n".join(lines)


def _colours(results):
    names = list(dict.fromkeys(r["method"] for r in results))
    return {n: PALETTE[i % len(PALETTE)] for i, n in enumerate(names)}


def _number_front(ax, front: list[dict], error: str) -> None:
    """Number the front's points on the chart and list the numbers' labels in a corner (labels
    written at the points overlap where the front is dense, as at Bruneton's)."""
    if not front:
        return
    offsets = ((3, 3), (3, -10), (-10, 3), (-10, -10))  # neighbours' numbers on different sides
    for i, r in enumerate(front, 1):
        ax.annotate(str(i), (r["amortised_ms"], max(r[error], 1e-5)), fontsize=7, xytext=offsets[i % 4],
                    textcoords="offset points", color="#000", weight="bold")
    key = "\n".join(f"{i}: {r['label']}" for i, r in enumerate(front, 1))
    ax.text(1.02, 0.0, "Pareto front:\n" + key, transform=ax.transAxes, fontsize=6, va="bottom", ha="left",
            color="#333", bbox={"facecolor": "white", "alpha": 0.9, "edgecolor": "#ccc"})  # beside the chart


def charts(results: list[dict], folder: str) -> dict[str, str]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out = {}
    colours = _colours(results)
    keys = list(groups(results))
    # error against time, one row per view, a column per reference
    fig, axes = plt.subplots(len(keys), 2, figsize=(19.0, 5.4 * len(keys)), squeeze=False)
    for row, key in zip(axes, keys):
        rows = groups(results)[key]
        for ax, against in zip(row, ("truth", "single")):
            _time_panel(ax, key, rows, against, colours)
    fig.tight_layout()
    out["chart_time"] = os.path.join(folder, "error_vs_time.png")
    fig.savefig(out["chart_time"], dpi=80)
    plt.close(fig)

    # the split: numerical error (the port against its own model) and model error (that model
    # against the truth), the sky and the ground side by side
    fig, axes = plt.subplots(len(keys), 2, figsize=(13.0, 5.2 * len(keys)), squeeze=False)
    for row, key in zip(axes, keys):
        rows = groups(results)[key]
        for ax, region in zip(row, REGIONS):
            _split_panel(ax, key, rows, region, colours)
    fig.tight_layout()
    out["chart_split"] = os.path.join(folder, "error_split.png")
    fig.savefig(out["chart_split"], dpi=80)
    plt.close(fig)
    return out


def _time_panel(ax, key: tuple, rows: list[dict], against: str, colours: dict) -> None:
    """Error against time for one view, against the truth or single scattering, with its Pareto front."""
    error = f"sky_{against}_rel_rmse"
    pts = [r for r in rows if r.get(error) is not None]
    for method, colour in colours.items():
        mine = [r for r in pts if r["method"] == method]
        if not mine:
            continue
        ys = [max(r[error], 1e-5) for r in mine]
        ax.scatter([r["amortised_ms"] for r in mine], ys, c=colour, label=method, s=26, zorder=3)
        for r, y in zip(mine, ys):  # the precomputation: from the bare frame to the amortised cost
            if r["precompute_ms"] > 0:
                ax.plot([r["ms_median"], r["amortised_ms"]], [y, y], color=colour, lw=0.8, alpha=0.6)
    front = pareto_front(pts, error)
    _number_front(ax, front, error)
    ax.step([r["amortised_ms"] for r in front], [max(r[error], 1e-5) for r in front], where="post",
            color="k", lw=1.2, label="Pareto front", zorder=2)
    base = next((r for r in rows if is_baseline(r)), None)
    if base is not None:
        ax.axvline(base["ms_median"], color="#d62728", ls="--", lw=0.8, label=f"baseline ({base['label']})")
    ax.axhline(0.01, color="#888", ls=":", lw=1)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(f"ms per frame + precompute / {AMORTISE_FRAMES} (median; bars: the precompute's share)")
    ax.set_ylabel(f"sky relative RMSE against {'the truth' if against == 'truth' else 'single scattering'}")
    ax.set_title(f"{key[0]} ({key[1]}), {key[2][0]}×{key[2][1]}: against {against}")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7)


def _split_panel(ax, key: tuple, rows: list[dict], region: str, colours: dict) -> None:
    """Numerical against model error for one view and region."""
    unsplit = sorted({r["method"] for r in rows if r.get("model_reference") == "truth"
                      and r.get(f"{region}_numerical_rel_rmse") is not None})
    for method, colour in colours.items():
        # a method whose model the reference takes as the truth's (every order: Hillaire's
        # approximation) has no model error of its own to show: left out, named below
        mine = [r for r in rows if r["method"] == method and r.get(f"{region}_numerical_rel_rmse") is not None
                and r.get(f"{region}_model_rel_rmse") is not None and r.get("model_reference") != "truth"]
        if mine:
            ax.scatter([max(r[f"{region}_numerical_rel_rmse"], 1e-5) for r in mine],
                       [max(r[f"{region}_model_rel_rmse"], 1e-5) for r in mine], c=colour, label=method, s=24)
    ax.plot([1e-5, 10], [1e-5, 10], color="#aaa", lw=0.8, ls="--")
    ax.axvline(0.01, color="#888", ls=":", lw=1)
    ax.axhline(0.01, color="#888", ls=":", lw=1)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(f"numerical error: the port against the model it computes ({region}, rel. RMSE)")
    ax.set_ylabel("model error: that model against the truth")
    ax.set_title(f"{key[0]} ({key[1]}), {key[2][0]}×{key[2][1]}: the {region}")
    ax.grid(True, which="both", alpha=0.3)
    if unsplit:
        ax.text(0.02, 0.98, f"not split: {', '.join(unsplit)} as written\n(every order: the reference's model is "
                "the truth,\nso its whole error is the port's; see error_vs_time.png)",
                transform=ax.transAxes, ha="left", va="top", fontsize=6.5, color="#555")
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=7, loc="lower right")
    else:
        ax.text(0.5, 0.5, f"no {region} measured", transform=ax.transAxes, ha="center", color="#999")
