"""The analysis of mk/study.py's jobs (scales demo and paper): one job's result, and a scale's pooled
table and figures.

Drum jobs get postprocess's drum report in their folder (lacey.csv, energy.csv, sliding_layer.csv,
snapshots and summary), whose keys go into result.json flattened: R_m in the paper's convention with its
moving-block bootstrap interval (ci95_low, ci95_high), the times to M = 0.8 and 0.9, the mean E_t and E_r
over 3-10 s, the wall-slip ratio, the sliding layer at mid-chord, the dynamic angle of repose and C0.
"""

from __future__ import annotations

import json
from pathlib import Path

import pandas as pd

from mk import joblist, spec, study_figures
from mk.joblist import run_dt
from mk.spec import Job, fill_level
from postprocess.packing import PackingFraction
from postprocess.readers import read_frames
from postprocess.replicates import pool
from postprocess.report import RunDescription, write_demo_report
from postprocess.run_info import read_run_info

SCHEMA_VERSION = 1  # result.json's layout for the study and ablation lists: the job's -var values and flat metrics
POOLED = [
    "mixing_rate_per_s",
    "final_lacey",
    "time_to_M80_s",
    "time_to_M90_s",
    "mean_translational_energy_J",
    "mean_rotational_energy_J",
    "initial_packing_fraction",
    "packing",
    "wall_slip_ratio",
    "surface_speed_m_per_s",
    "zero_velocity_depth_m",
    "sliding_layer_depth_m_0.05",
    "sliding_layer_depth_m_0.1",
    "sliding_layer_depth_m_0.2",
    "sliding_layer_angle_deg",
    "rotation_s",
    "cpu_time_s",
]


def flat_summary(summary: dict) -> dict:
    """The drum report's summary as flat result.json keys (intervals as _low/_high pairs)."""
    flat = dict(summary)
    for key, name in [
        ("mixing_rate_ci95", "ci95"),
        ("mixing_rate_ci95_iid", "ci95_iid"),
        ("mixing_rate_free_ci95_iid", "free_ci95_iid"),
    ]:
        low, high = flat.pop(key, None) or (None, None)
        flat[f"{name}_low"], flat[f"{name}_high"] = low, high
    flat["fit_window_s"] = flat.pop("fit_window_s")[1]
    flat["energy_window_start_s"], flat["energy_window_end_s"] = flat.pop("energy_window_s")
    for threshold, depth in (flat.pop("sliding_layer_depth_m", None) or {}).items():
        flat[f"sliding_layer_depth_m_{threshold}"] = depth
    flat["notes"] = "; ".join(flat.get("notes", []))
    return flat


def analyse(job: Job, job_dir: Path, wall_time: float, fit_window: float | None) -> dict:
    """A finished job's result.json: its variables, and the packing fraction of its bed or the drum
    report of its rotation (R_m fitted over fit_window seconds)."""
    result = dict(job.variables, schema_version=SCHEMA_VERSION, study=job.study, name=job.name, wall_time_s=wall_time)
    v = spec.job_values(job)
    if job.deck == "in.packing":
        frame = read_frames([job_dir / "bed.txt"])[0]
        info = read_run_info(job_dir)
        # control volume: full periodic width, from 2 particle sizes above the floor to 2 below the bed top
        margin, width = 4 * info["r_eq"], info["W"]
        top = float(frame.atoms["z"].quantile(0.9))
        packing = PackingFraction([frame], (0, width, 0, width, margin, top - margin), periodic="xy").run().results
        return dict(result, packing=float(packing["packing"].iloc[0]))
    frames = read_frames(sorted(job_dir.glob("dump.*.txt")))
    # dump steps count from the start of rotation: t0 = 0, and the first frame is the settled bed (C0)
    run = RunDescription(
        model=str(v["model"]),
        rpm=float(v["rpm"]),
        sigma=float(v["sigma"]),
        wall_time=wall_time,
        dt=run_dt(job_dir),
        t0=0.0,
        drum_radius=0.5 * float(v["D"]),
    )
    summary = flat_summary(write_demo_report(frames, job_dir, run, fit_window=fit_window))
    curve = pd.read_csv(job_dir / "lacey.csv")
    result.update(summary)  # its revolutions: those of the last frame
    result.update(
        rotation_s=float(curve["time"].max()),
        fill_level=fill_level(int(v["N"]), float(v["D"]), float(v["L"])),
    )
    return result


def results_table(folder: Path) -> pd.DataFrame:
    """Every finished job of a scale folder, one row each (a reopened job's earlier result while it runs
    on), with its point (the name without _seed<k>)."""
    rows = []
    for job_dir in sorted(path for path in folder.glob("*") if path.is_dir()):
        for name in ("result.json", joblist.PREVIOUS_RESULT):
            if (job_dir / name).exists():
                try:
                    rows.append(json.loads((job_dir / name).read_text()))
                except (OSError, json.JSONDecodeError) as err:
                    print(f"study: {job_dir / name} is unreadable ({err}); left out", flush=True)
                break
    table = pd.DataFrame(rows)
    if len(table):
        table["point"] = table["name"].str.replace(r"_seed\d+$", "", regex=True)
        if {"N", "D", "L"} <= set(table):  # also for results written before fill_level was a key
            recomputed = fill_level(table["N"], table["D"], table["L"])
            table["fill_level"] = recomputed.fillna(table["fill_level"]) if "fill_level" in table else recomputed
    return table


def aggregate(folder: Path, base_d: float) -> None:
    """results.csv (every job), points.csv (replicates pooled: n, mean, 95 % interval per metric) and the
    figures, in folder."""
    table = results_table(folder)
    if table.empty:
        print(f"study: no finished jobs in {folder}")
        return
    table.to_csv(folder / "results.csv", index=False)
    keys = [k for k in ("point", "study", "model", "sigma", "rpm", "D", "mu_r", "fill_level") if k in table]
    points = table[keys].drop_duplicates("point").merge(pool(table, "point", POOLED), on="point")
    points.to_csv(folder / "points.csv", index=False, float_format="%.6g")
    written = study_figures.write_figures(folder, table, points, base_d)
    print(f"study: {len(table)} finished jobs aggregated into {folder} ({len(written)} figures)")
