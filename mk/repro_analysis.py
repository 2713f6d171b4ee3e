"""The metrics of the repro jobs, from the small outputs each finished job keeps (docs/repro/runs/<job>/)
and nothing else, so that a fresh clone re-derives every table without running LIGGGHTS.

Mixing (lacey.csv): t80 and t90, the first times the Lacey index M reaches 0.8 and 0.9; R_m of eq. 11
in the paper's convention (I0 = 0, If = 1) fitted over the job's own window [0, t90]; the integral time
tau90 = int_0^t90 (1 - M) dt and the rate it implies, R_tau = TAU_ERF / tau90 (for an exact erf curve
R_tau = R_m: int_0^(x90/R) (1 - erf(R t)) dt = TAU_ERF / R, x90 = erfinv(0.9)); each rate also per
revolution of the drum. Energies (energy.csv): E_t and E_r averaged over the steady window
(repro_jobs.steady_window_s). The bed (summary.json): C0, and the dynamic angle of repose and the
wall-slip ratio over the window the run was analysed with (steady_start_s, steady_end_s). Layers
(velocity_field.csv, the same window): the paper's three (Fig. 9).
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pandas as pd
from scipy.integrate import trapezoid
from scipy.special import erf, erfinv

from mk import repro_jobs
from postprocess.mixing_rate import MixingRateFit, time_to_level
from postprocess.run_info import read_run_info
from postprocess.velocity import classify_layers, layer_shares

X90 = float(erfinv(0.9))
TAU_ERF = float(X90 * (1 - erf(X90)) + (1 - math.exp(-(X90**2))) / math.sqrt(math.pi))  # 0.5346
RATE_STATISTICS = ("mixing_rate_per_s", "tau_rate_per_s", "inverse_t90_per_s", "inverse_t80_per_s")


def mixing_metrics(lacey: pd.DataFrame, rpm: float) -> dict:
    """The mixing statistics of one Lacey curve (time in s of rotation from 0, lacey); rates NaN where
    the curve never reaches 0.9 (no window [0, t90])."""
    time, index = lacey["time"].to_numpy(float), lacey["lacey"].to_numpy(float)
    t80, t90 = time_to_level(time, index, 0.8), time_to_level(time, index, 0.9)
    metrics = dict(t80_s=t80, t90_s=t90, final_lacey=float(index[-1]), rotation_s=float(time[-1]))
    metrics.update(mixing_rate_per_s=math.nan, tau90_s=math.nan, tau_rate_per_s=math.nan)
    if math.isfinite(t90):
        inside = time <= t90
        grid = np.append(time[inside], t90)
        deficit = 1 - np.append(index[inside], 0.9)
        metrics["tau90_s"] = float(trapezoid(deficit, grid))
        metrics["tau_rate_per_s"] = TAU_ERF / metrics["tau90_s"]
        metrics["mixing_rate_per_s"] = MixingRateFit.paper(time, index, window=t90).run().results.rate
    metrics["inverse_t90_per_s"] = 1 / t90 if math.isfinite(t90) else math.nan
    metrics["inverse_t80_per_s"] = 1 / t80 if math.isfinite(t80) else math.nan
    revolutions_per_s = rpm / 60
    for name in RATE_STATISTICS:
        metrics[name.replace("_per_s", "_per_rev")] = metrics[name] / revolutions_per_s
    return metrics


def energy_means(energy: pd.DataFrame, window: tuple[float, float]) -> dict:
    tolerance = 1e-9 * max(window[1], 1.0)  # step * dt is not exact in binary
    inside = energy[(energy["time"] >= window[0] - tolerance) & (energy["time"] <= window[1] + tolerance)]
    if inside.empty or energy["time"].max() < window[1] - tolerance:  # a run short of the window's end
        return dict(mean_translational_energy_J=math.nan, mean_rotational_energy_J=math.nan)
    return dict(
        mean_translational_energy_J=float(inside["translational"].mean()),
        mean_rotational_energy_J=float(inside["rotational"].mean()),
    )


def paper_layer_shares(cells: pd.DataFrame, rpm: float, radius: float) -> dict:
    """The bed's shares of the paper's three layers, parted by direction alone (static: slower than 0.1
    of the wall speed; sliding: against the rotation; flowing: with it), from a kept velocity field.
    The repro beds slip on the analytic wall (wall-slip ratio about 0.7), so a tolerance on the wall's
    own velocity would find no flowing layer."""
    omega = 2 * math.pi * rpm / 60
    layers = classify_layers(cells["p"], cells["q"], cells["u_p"], cells["u_q"], omega, radius, math.inf, 0.1)
    return layer_shares(cells, layers)


def job_metrics(folder: Path) -> dict:
    """One kept job: its record (result.json) and the metrics above."""
    result = json.loads((folder / "result.json").read_text())
    if result.get("schema_version") != repro_jobs.SCHEMA_VERSION:
        raise ValueError(
            f"{folder}: result.json has schema_version {result.get('schema_version')}, "
            f"this code reads {repro_jobs.SCHEMA_VERSION}"
        )
    v = result["variables"]
    summary = json.loads((folder / "summary.json").read_text())
    row = dict(
        name=result["name"],
        point=result["point"],
        replicate=result["replicate"],
        bed=result["bed"],
        sigma=float(v["sigma"]),
        E=float(v["E"]),
        D=float(v["D"]),
        rpm=float(v["rpm"]),
        paper_rpm=float(result["paper_rpm"]),
        froude=float(result["froude"]),
        fill_level=float(result["fill_level"]),
        model=v["model"],
        build=result["build"],
        cpu_time_s=float(result["cpu_time_s"]),
        settle_time_s=(result.get("settle") or {}).get("settle_time_s", math.nan),
        at_rest=(result.get("settle") or {}).get("at_rest", math.nan),
        initial_packing_fraction=summary.get("initial_packing_fraction"),
        angle_of_repose_deg=summary.get("sliding_layer_angle_deg"),
        wall_slip_ratio=summary.get("wall_slip_ratio"),
        steady_start_s=summary["energy_window_s"][0],
        steady_end_s=summary["energy_window_s"][1],
    )
    row.update(mixing_metrics(pd.read_csv(folder / "lacey.csv"), row["rpm"]))
    window = repro_jobs.steady_window_s(row["rpm"], row["rotation_s"])
    row.update(energy_means(pd.read_csv(folder / "energy.csv"), window))
    field = folder / "velocity_field.csv"
    if field.exists():
        shares = paper_layer_shares(pd.read_csv(field), row["rpm"], 0.5 * row["D"])
        row.update({f"{layer}_layer_share": share for layer, share in shares.items()})
    info = read_run_info(folder)
    # the fill and the settling count only for the job that made its bed (the others started from it)
    bed_steps = 0.0 if result.get("resumed_at_rotate") else (v["fill_time"] + row["settle_time_s"]) / info["dt"]
    steps = row["rotation_s"] / info["dt"] + bed_steps
    row["cpu_per_particle_step_s"] = row["cpu_time_s"] / (steps * int(v["N"]))
    return row


def results_table(kept: Path) -> pd.DataFrame:
    """Every kept job under `kept`, one row each, in name order."""
    folders = sorted(path.parent for path in kept.glob("*/result.json"))
    return pd.DataFrame([job_metrics(folder) for folder in folders])


def pooled_log_sd(groups: list[np.ndarray]) -> float:
    """The pooled within-group standard deviation of groups of log values (NaN without two in a group)."""
    dof = sum(len(g) - 1 for g in groups)
    return math.sqrt(sum(((g - g.mean()) ** 2).sum() for g in groups) / dof) if dof else math.nan


def stiffness_check_runs(table: pd.DataFrame) -> pd.DataFrame:
    """The kept runs of the stiffness check: its shapes at its rpm in our base drum, every E, its own
    seeds only (a claim's later seeds of the same points must not move the check's choices)."""
    if table.empty:
        return table
    shapes = table["sigma"].isin(repro_jobs.STIFFNESS_SIGMAS) & (table["replicate"] <= repro_jobs.STIFFNESS_SEEDS)
    return table[
        shapes & np.isclose(table["paper_rpm"], repro_jobs.STIFFNESS_RPM) & np.isclose(table["D"], repro_jobs.D)
    ]


def headline_statistic(table: pd.DataFrame) -> tuple[str, pd.DataFrame]:
    """The rate statistic with the least scatter between seeds, from the stiffness check's runs alone (so
    that the choice is made once, before any claim's runs, and does not move with them): per statistic,
    the pooled standard deviation of its logarithm within points (points with at least two seeds).
    Returns the choice and the table it was chosen from (statistic, points, seeds, pooled log SD)."""
    table = stiffness_check_runs(table)
    rows = []
    for name in RATE_STATISTICS:
        values = table[["point", name]].replace([np.inf, -np.inf], np.nan).dropna() if len(table) else table
        values = values[values[name] > 0] if len(values) else values
        groups = [np.log(g[name].to_numpy()) for _, g in values.groupby("point") if len(g) >= 2] if len(values) else []
        pooled = pooled_log_sd(groups)
        rows.append(dict(statistic=name, points=len(groups), seeds=sum(len(g) for g in groups), pooled_log_sd=pooled))
    scatter = pd.DataFrame(rows)
    finite = scatter.dropna(subset=["pooled_log_sd"])
    choice = str(finite.loc[finite["pooled_log_sd"].idxmin(), "statistic"]) if len(finite) else "mixing_rate_per_s"
    return choice, scatter
