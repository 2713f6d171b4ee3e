"""The figures of a study scale (demo, paper) that correspond to the paper's Figs. 6-11, from its finished
jobs (``python mk/study.py aggregate --scale demo`` writes them next to points.csv). Pooled points show the
mean over the replicates with its Student-t 95 % interval; curves show every replicate. A figure whose
runs have not finished is not drawn."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

LABELS = {
    "mixing_rate_per_s": "mixing rate R_m (1/s)",
    "packing": "packing fraction (periodic box)",
    "initial_packing_fraction": "C0, settled drum bed",
    "mean_translational_energy_J": "mean E_t over 3-10 s (J)",
    "mean_rotational_energy_J": "mean E_r over 3-10 s (J)",
    "fill_level": "fill level (particle volume / drum volume)",
}


def _figure(panels: int):
    fig = Figure(figsize=(5.0 * panels, 3.8), layout="constrained")
    FigureCanvasAgg(fig)
    return fig, fig.subplots(1, panels, squeeze=False)[0]


def _pooled(ax, points: pd.DataFrame, x: str, metric: str, group: str | None, label: str = "") -> bool:
    """Mean and 95 % interval of metric against x, one line per group value; False if nothing to draw."""
    mean = f"{metric}_mean"
    if mean not in points or points[mean].notna().sum() == 0:
        return False
    for key, rows in points.dropna(subset=[mean]).groupby(group) if group else [(None, points.dropna(subset=[mean]))]:
        rows = rows.sort_values(x)
        low = (rows[mean] - rows[f"{metric}_ci95_low"]).fillna(0.0)
        high = (rows[f"{metric}_ci95_high"] - rows[mean]).fillna(0.0)
        name = label or ("" if key is None else f"{group} {key:g}")
        n = "/".join(str(int(k)) for k in rows[f"{metric}_n"])
        ax.errorbar(rows[x], rows[mean], yerr=np.vstack([low, high]), marker="o", capsize=3, label=f"{name} (n {n})")
    ax.set_xlabel(LABELS.get(x, x))
    ax.set_ylabel(LABELS.get(metric, metric))
    ax.legend(fontsize=7)
    return True


def _curves(ax, folder: Path, runs: pd.DataFrame, csv: str, x: str, y: str, colour: str) -> bool:
    """Every run's y(x) from its folder's csv, one colour per value of `colour`."""
    drawn = False
    for k, (key, rows) in enumerate(sorted(runs.groupby(colour), key=lambda item: item[0])):
        for n, name in enumerate(rows["name"]):
            path = folder / name / csv
            if path.exists():
                data = pd.read_csv(path)
                ax.plot(data[x], data[y], color=f"C{k}", lw=0.8, label=f"{colour} {key:g}" if n == 0 else None)
                drawn = True
    if drawn:
        ax.legend(fontsize=7)
    return drawn


def _save(fig, drawn: bool, path: Path, written: list) -> None:
    if drawn:
        fig.savefig(path, dpi=120)
        written.append(path)


def write_figures(folder: Path, table: pd.DataFrame, points: pd.DataFrame, base_d: float) -> list[Path]:
    written: list[Path] = []
    # a scale whose finished jobs are all of one kind (packing beds only, say) lacks the others' columns
    table = table.reindex(columns=table.columns.union(["D", "rpm", "sigma", "mu_r", "study"], sort=False))
    points = points.reindex(columns=points.columns.union(["D", "rpm", "sigma", "study"], sort=False))
    drums = table[table["study"].isin(["rpm", "fill", "sigma", "energy", "velocity", "rolling"])]
    base = drums[(drums["D"] == base_d) & (drums.get("mu_r", pd.Series(0.01, index=drums.index)).fillna(0.01) == 0.01)]
    pooled_base = points[points["point"].isin(base["point"])]

    fig, axes = _figure(3)  # Fig. 6: M(t) for sigma 0.5 and 3, and R_m against rpm
    drawn = False
    for ax, sigma in zip(axes[:2], (0.5, 3.0), strict=True):
        drawn |= _curves(ax, folder, base[base["sigma"] == sigma], "lacey.csv", "time", "lacey", "rpm")
        ax.set(title=f"σ = {sigma:g}", xlabel="t (s)", ylabel="Lacey index M")
    drawn |= _pooled(
        axes[2], pooled_base[pooled_base["sigma"].isin([0.5, 1.0, 3.0])], "rpm", "mixing_rate_per_s", "sigma"
    )
    _save(fig, drawn, folder / "fig6_mixing_vs_rpm.png", written)

    fig, axes = _figure(1)  # Fig. 7: R_m against the fill level at 30 rpm
    fill = points[points["point"].isin(drums[(drums["rpm"] == 30) & (drums["sigma"].isin([1.0, 1.5]))]["point"])]
    fill = fill[~fill["point"].str.contains("mu_r")]
    _save(
        fig,
        fill["point"].nunique() > 1 and _pooled(axes[0], fill, "fill_level", "mixing_rate_per_s", "sigma"),
        folder / "fig7_rate_vs_fill.png",
        written,
    )

    fig, axes = _figure(3)  # Fig. 8: R_m, packing fraction and C0 against sigma
    drawn = _pooled(axes[0], pooled_base[pooled_base["rpm"].isin([30, 50])], "sigma", "mixing_rate_per_s", "rpm")
    drawn |= _pooled(axes[1], points[points["study"] == "packing"], "sigma", "packing", None, "periodic box")
    drawn |= _pooled(
        axes[2], pooled_base[pooled_base["rpm"] == 30], "sigma", "initial_packing_fraction", None, "drum, 30 rpm jobs"
    )
    _save(fig, drawn, folder / "fig8_rate_and_packing_vs_sigma.png", written)

    fig, axes = _figure(3)  # Fig. 9: the mid-chord velocity profile
    drawn = False
    for ax, sigma in zip(axes, (0.5, 1.0, 3.0), strict=True):
        runs = base[(base["sigma"] == sigma) & base["rpm"].isin([30, 50])]
        drawn |= _curves(ax, folder, runs, "sliding_layer.csv", "up_slope_speed", "depth", "rpm")
        ax.set(title=f"σ = {sigma:g}, mid-chord", xlabel="up-slope speed (m/s)", ylabel="depth below surface (m)")
        ax.invert_yaxis()
    _save(fig, drawn, folder / "fig9_velocity_profiles.png", written)

    fig = Figure(figsize=(15.0, 7.0), layout="constrained")  # Fig. 10: E_t (top) and E_r against time
    FigureCanvasAgg(fig)
    drawn = False
    grid = fig.subplots(2, 3)
    for row, (energy, symbol) in zip(grid, [("translational", "E_t"), ("rotational", "E_r")], strict=True):
        for ax, sigma in zip(row, (0.5, 1.0, 3.0), strict=True):
            runs = base[(base["sigma"] == sigma) & base["rpm"].isin([30, 50])]
            drawn |= _curves(ax, folder, runs, "energy.csv", "time", energy, "rpm")
            ax.set(title=f"σ = {sigma:g}: {symbol}", xlabel="t (s)", ylabel=f"{symbol} (J)")
    _save(fig, drawn, folder / "fig10_energy_curves.png", written)

    fig, axes = _figure(2)  # Fig. 11: mean E_t and E_r against sigma at 30 and 50 rpm
    energies = pooled_base[pooled_base["rpm"].isin([30, 50])]
    drawn = _pooled(axes[0], energies, "sigma", "mean_translational_energy_J", "rpm")
    drawn |= _pooled(axes[1], energies, "sigma", "mean_rotational_energy_J", "rpm")
    _save(fig, drawn and energies["sigma"].nunique() > 1, folder / "fig11_energy_vs_sigma.png", written)
    return written
