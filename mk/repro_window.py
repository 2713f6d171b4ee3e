"""The steady window's check: the repro's runs average their steady quantities from 1.5 revolutions to the
end of their rotation, at least 3.5 revolutions (repro_jobs.steady_window_s), where the paper averages
over 3-10 s. On runs that rotated at least 10 s, each quantity is taken over the paper's window and over
the shortest of ours, 1.5-3.5 revolutions, and the change is set beside the scatter between seeds.

    energies(table, kept)   E_t and E_r over both windows, from each kept run's energy.csv (aggregate)
    from_dumps(job_dirs)    also the angle of repose, the wall slip and the paper's layers, from the dumps
                            a job list left in results/repro (`python -m mk.repro window-check`)
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pandas as pd

from mk import repro_analysis, repro_jobs, spec
from postprocess.energy import PAPER_WINDOW_S, KineticEnergy, steady_frames
from postprocess.readers import read_frames
from postprocess.velocity import VelocityField, sliding_layer, wall_slip

WINDOW_CHECK = repro_jobs.REPO / "docs" / "repro" / "window_check.csv"
ENERGIES = ("mean_translational_energy_J", "mean_rotational_energy_J")
WINDOWS = {
    "paper": lambda rpm: PAPER_WINDOW_S,
    "repro": lambda rpm: repro_jobs.steady_window_s(rpm, spec.seconds_of(repro_jobs.MIN_REVOLUTIONS, rpm)),
}


def long_enough(rotation_s: float, rpm: float) -> bool:
    return rotation_s >= max(PAPER_WINDOW_S[1], WINDOWS["repro"](rpm)[1]) - 1e-6


def energies(table: pd.DataFrame, kept: Path) -> pd.DataFrame:
    """Per shape and E, over the kept runs that reach both windows' ends: the mean and the largest change
    of log E_t and log E_r from the paper's window to ours, and the between-seed SD of each in both."""
    rows = []
    for (sigma, E), group in table.groupby(["sigma", "E"]):
        logs = {(key, name): [] for key in WINDOWS for name in ENERGIES}
        for _, run in group.iterrows():
            if not long_enough(run["rotation_s"], run["rpm"]):
                continue
            energy = pd.read_csv(kept / run["name"] / "energy.csv")
            for key, window in WINDOWS.items():
                means = repro_analysis.energy_means(energy, window(run["rpm"]))
                for name in ENERGIES:
                    logs[key, name].append(math.log(means[name]))
        runs = len(logs["repro", ENERGIES[0]])
        if not runs:
            continue
        row = {"sigma": sigma, "E": E, "runs": runs}
        for name in ENERGIES:
            short = "E_t" if "translational" in name else "E_r"
            change = np.subtract(logs["repro", name], logs["paper", name])
            row[f"{short} log change, mean"] = float(change.mean())
            row[f"{short} log change, largest"] = float(change[np.argmax(np.abs(change))])
            for key in WINDOWS:
                row[f"{short} seed SD, {key}"] = float(np.std(logs[key, name], ddof=1)) if runs >= 2 else math.nan
        rows.append(row)
    return pd.DataFrame(rows)


def steady_quantities(frames, dt: float, rpm: float, radius: float, cell: float, window) -> dict:
    """The quantities a repro run averages over its steady frames, over `window` (s of rotation)."""
    steady = steady_frames(frames, dt, 0.0, window)
    energy = KineticEnergy(steady, dt=dt).run().results
    field = VelocityField(steady, rpm, radius, cell=cell).run().results
    return dict(
        frames=len(steady),
        mean_translational_energy_J=float(energy["translational"].mean()),
        mean_rotational_energy_J=float(energy["rotational"].mean()),
        angle_of_repose_deg=sliding_layer(steady, rpm, radius, "z").angle_deg,
        wall_slip_ratio=wall_slip(steady, rpm, radius, "z")["wall_slip_ratio"],
        **{
            f"{layer}_layer_share": share
            for layer, share in repro_analysis.paper_layer_shares(field.cells, rpm, radius).items()
        },
    )


def from_dumps(job_dirs: list[Path]) -> pd.DataFrame:
    """One row per run and window (`paper`, `repro`) for each job folder whose dumps reach both windows'
    ends; folders that do not are left out."""
    rows = []
    for job_dir in job_dirs:
        info = json.loads((job_dir / "run_info.json").read_text())
        paths = sorted(job_dir.glob("dump.*.txt"))
        rpm, dt = float(info["rpm"]), float(info["dt"])
        if not paths or not long_enough(int(paths[-1].name.split(".")[1]) * dt, rpm):
            continue
        frames = read_frames(paths)
        for key, window in WINDOWS.items():
            start, end = window(rpm)
            quantities = steady_quantities(frames, dt, rpm, 0.5 * info["D"], 2 * info["r_eq"], (start, end))
            rows.append(
                dict(run=job_dir.name, sigma=info["sigma"], E=info["E"], window=key, start_s=start, end_s=end)
                | quantities
            )
    return pd.DataFrame(rows)
