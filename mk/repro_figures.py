"""The repro figures (docs/repro/*.png), like the paper's Figs. 6c, 7, 8, 9, 10 and 11 and the stiffness
check, from the kept runs' metrics alone (mk/repro_analysis.py). Each point is the mean over the
insertion seeds with its Student-t 95 % interval (the scatter between seeds), labelled with its number
of seeds; each panel states the paper's trend beside ours. A figure with nothing to draw is not written.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.ticker import FixedLocator, FormatStrFormatter, NullLocator

from mk.repro_claims import ENERGY, MIXING
from postprocess.replicates import mean_interval

LABELS = {
    "mixing_rate_per_s": "R_m over [0, t90] (1/s)",
    "tau_rate_per_s": "R_tau = 0.535 / tau90 (1/s)",
    "inverse_t90_per_s": "1 / t90 (1/s)",
    "inverse_t80_per_s": "1 / t80 (1/s)",
    "initial_packing_fraction": "C0, settled bed",
    "angle_of_repose_deg": "dynamic angle of repose (deg)",
    "mean_translational_energy_J": "mean E_t from 1.5 rev (J)",
    "mean_rotational_energy_J": "mean E_r from 1.5 rev (J)",
    "static_layer_share": "static-layer share of the bed",
    "sliding_layer_share": "sliding-layer share",
    "flowing_layer_share": "flowing-layer share",
    "paper_rpm": "drum speed, the paper's rpm (Froude-matched)",
    "fill_level": "fill level",
    "sigma": "aspect ratio σ",
    "E": "Young's modulus E (Pa)",
}


GROUP_NAMES = {"sigma": "σ", "paper_rpm": "rpm"}


def pooled(table: pd.DataFrame, x: str, metric: str, group: str) -> pd.DataFrame:
    """Per (group, x): seeds, mean and 95 % interval of metric."""
    rows = []
    if metric not in table:
        return pd.DataFrame(rows)
    for (key, at), sub in table.groupby([group, x]):
        values = pd.to_numeric(sub[metric], errors="coerce").dropna()
        if len(values):
            interval = mean_interval(values)
            rows.append(
                dict(group=key, x=at, n=len(values), mean=interval.estimate, low=interval.low, high=interval.high)
            )
    return pd.DataFrame(rows)


def draw(ax, table: pd.DataFrame, x: str, metric: str, group: str, paper: str, logx: bool = False) -> bool:
    data = pooled(table, x, metric, group)
    if data.empty:
        return False
    for key, rows in data.groupby("group"):
        rows = rows.sort_values("x")
        below = (rows["mean"] - rows["low"]).fillna(0.0)
        above = (rows["high"] - rows["mean"]).fillna(0.0)
        seeds = "/".join(str(n) for n in rows["n"])
        ax.errorbar(
            rows["x"],
            rows["mean"],
            yerr=np.vstack([below, above]),
            marker="o",
            capsize=3,
            label=f"{GROUP_NAMES.get(group, group)} {key:g} (seeds {seeds})",
        )
    if logx:  # sigma on a log scale (0.5 and 2 equally far from the sphere), ticked at the values run
        ax.set_xscale("log")
        ax.xaxis.set_major_locator(FixedLocator(sorted(data["x"].unique())))
        ax.xaxis.set_major_formatter(FormatStrFormatter("%g"))
        ax.xaxis.set_minor_locator(NullLocator())
    ax.set_xlabel(LABELS.get(x, x))
    ax.set_ylabel(LABELS.get(metric, metric))
    ax.set_title(f"paper: {paper}", fontsize=8)
    ax.legend(fontsize=7)
    return True


def figure(path: Path, panels: list[tuple], table: pd.DataFrame) -> Path | None:
    """panels: (x, metric, group, the paper's trend[, logx]) each; written if any panel has data."""
    fig = Figure(figsize=(4.6 * len(panels), 3.8), layout="constrained")
    FigureCanvasAgg(fig)
    axes = fig.subplots(1, len(panels), squeeze=False)[0]
    drawn = [draw(ax, table, *panel) for ax, panel in zip(axes, panels, strict=True)]
    if not any(drawn):
        return None
    fig.savefig(path, dpi=110, metadata={"Software": None})
    return path


def at_stiffness(table: pd.DataFrame, E: float | None) -> pd.DataFrame:
    """The runs at E in our base drum (none while E is not decided)."""
    if E is None or table.empty:
        return table.iloc[0:0]
    return table[np.isclose(table["E"], E)]


def write_figures(folder: Path, table: pd.DataFrame, rate: str, E: dict) -> list[Path]:
    """The stiffness figure over every E, and the claims' figures at the adopted E of each (the energy
    figures at the energy claims' E); a claim's figure waits for its E."""
    written = []
    stiffness = table[np.isclose(table["paper_rpm"], 30) & np.isclose(table["D"], 0.1)] if len(table) else table
    written.append(
        figure(
            folder / "stiffness.png",
            [
                ("E", rate, "sigma", "runs at E = 1 GPa", True),
                ("E", "initial_packing_fraction", "sigma", "runs at E = 1 GPa", True),
                ("E", "angle_of_repose_deg", "sigma", "runs at E = 1 GPa", True),
            ],
            stiffness,
        )
    )
    at_e = at_stiffness(table, E[MIXING])
    base = at_e[np.isclose(at_e["D"], 0.1)] if len(at_e) else at_e
    at_30 = base[np.isclose(base["paper_rpm"], 30)] if len(base) else base
    energies = at_stiffness(table, E[ENERGY])
    energies = energies[np.isclose(energies["D"], 0.1)] if len(energies) else energies
    specs = [
        (
            "fig6c_rate_vs_rpm.png",
            [
                ("paper_rpm", rate, "sigma", "R_m rises with rpm"),
                ("paper_rpm", rate.replace("_per_s", "_per_rev"), "sigma", "(per revolution)"),
            ],
            base,
        ),
        (
            "fig7_rate_vs_fill.png",
            [("fill_level", rate, "sigma", "R_m falls as the fill rises")],
            at_e[np.isclose(at_e["paper_rpm"], 30)] if len(at_e) else at_e,
        ),
        (
            "fig8_rate_and_C0_vs_sigma.png",
            [
                ("sigma", rate, "paper_rpm", "peaks at 0.75 and 1.5", True),
                ("sigma", "initial_packing_fraction", "paper_rpm", "C0 peaks at 0.75 and 1.5, spheres lowest", True),
            ],
            at_30,
        ),
        (
            "fig9_layers_vs_sigma.png",
            [
                ("sigma", "static_layer_share", "paper_rpm", "smaller for spheroids", True),
                ("sigma", "sliding_layer_share", "paper_rpm", "larger for spheroids", True),
                ("sigma", "angle_of_repose_deg", "paper_rpm", "spheroids lifted higher", True),
            ],
            base,
        ),
        (
            "fig10_energy_vs_rpm.png",
            [
                ("paper_rpm", "mean_translational_energy_J", "sigma", "E_t rises with rpm"),
                ("paper_rpm", "mean_rotational_energy_J", "sigma", "E_r rises with rpm"),
            ],
            energies,
        ),
        (
            "fig11_energy_vs_sigma.png",
            [
                ("sigma", "mean_translational_energy_J", "paper_rpm", "E_t higher for spheroids", True),
                ("sigma", "mean_rotational_energy_J", "paper_rpm", "E_r lower for spheroids", True),
            ],
            energies,
        ),
    ]
    for name, panels, data in specs:
        written.append(figure(folder / name, panels, data))
    return [path for path in written if path is not None]
