"""`python -m mk.repro cost-probe`: each shape's CPU cost per particle-step, measured on one short
rotation, for the plan's shapes that no kept run has measured yet (docs/repro/cost_probe.csv).

The probe rotates seed 1's settled bed of the shape for PROBE_S at the paper's 30 rpm (Froude-matched)
and 5 MPa, in a scratch folder; the bed is the job list's own (results/repro/bed_*), so it is made
once. Its cost is the rotation's loop time (LIGGGHTS' "Loop time of ...") times the ranks, over the
particle-steps; the fill, the settling and the start-up do not count.
"""

from __future__ import annotations

import math
import shutil
from dataclasses import replace
from pathlib import Path

import pandas as pd

from mk import joblist, repro_claims, repro_jobs, spec

PROBE_S = 0.5
PROBE_E = 5e6
COLUMNS = ["model", "sigma", "E", "np", "steps", "loop_s", "cpu_per_particle_step_s"]


def probe(sigma: float, results: Path, np_ranks: int, binary: Path) -> dict:
    job = repro_jobs.drum_job(sigma, 30, PROBE_E, 1)
    scratch = results / f"cost_probe_sigma{sigma:g}"
    shutil.rmtree(scratch, ignore_errors=True)
    scratch.mkdir(parents=True)
    revolutions = spec.revolutions_in(PROBE_S, job.variables["rpm"])
    short = replace(job, variables=dict(job.variables, revolutions=revolutions, checkpoint_every_s=PROBE_S))
    # the scratch folder sits beside the job list's beds, so the probe shares seed 1's bed with the jobs
    joblist.run_deck(short, scratch, np_ranks, binary=binary)
    runs = joblist.rotate_runs(scratch / "log.liggghts")
    steps, loop = sum(n for _, n in runs), sum(s for s, _ in runs)
    return dict(
        model=job.variables["model"],
        sigma=sigma,
        E=PROBE_E,
        np=np_ranks,
        steps=steps,
        loop_s=loop,
        cpu_per_particle_step_s=loop * np_ranks / (steps * repro_jobs.N) if steps else math.nan,
    )


def unmeasured_shapes(measured: pd.DataFrame) -> list[float]:
    """The minimal set's shapes without a kept run or a probe."""
    known = set(measured["sigma"]) if len(measured) else set()
    shapes = []
    for point in repro_claims.minimal_points():
        if point.sigma not in known and point.sigma not in shapes:
            shapes.append(point.sigma)
    return shapes


def run(results: Path, table_path: Path, kept: pd.DataFrame, np_ranks: int, binary: Path) -> pd.DataFrame:
    """Probes every unmeasured shape, adding a row per shape to table_path as each finishes."""
    table = pd.read_csv(table_path) if table_path.exists() else pd.DataFrame(columns=COLUMNS)
    measured = pd.concat([kept[["sigma"]] if len(kept) else kept, table[["sigma"]]], ignore_index=True)
    for sigma in unmeasured_shapes(measured):
        print(f"repro: cost probe, sigma {sigma:g}: {PROBE_S} s of rotation at {PROBE_E / 1e6:g} MPa", flush=True)
        row = probe(sigma, results, np_ranks, binary)
        table = pd.concat([table, pd.DataFrame([row])], ignore_index=True)
        table.to_csv(table_path, index=False, float_format="%.6g")
        print(f"repro: cost probe, sigma {sigma:g}: {row['cpu_per_particle_step_s']:.3g} CPU s per particle-step")
    return table
