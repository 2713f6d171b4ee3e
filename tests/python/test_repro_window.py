"""mk/repro_window.py: the steady window's check sets the paper's 3-10 s beside the shortest repro window
(1.5-3.5 revolutions) on kept runs that rotated 10 s, with the scatter between seeds in each."""

import json
import math

import numpy as np
import pandas as pd
import pytest

from mk import repro_jobs, repro_window

RPM = repro_jobs.matched_rpm(30, repro_jobs.PAPER_D, repro_jobs.D)  # 42.4: the repro window is 2.12-4.95 s


def kept_run(kept, name, scale, rotation_s=10.0):
    """energy.csv every 0.05 s: E_t = scale, and 1.1 scale from 6 s on (after the repro window's end); E_r = scale."""
    time = np.round(np.arange(0, rotation_s + 1e-9, 0.05), 10)
    translational = scale * np.where(time >= 6.0 - 1e-9, 1.1, 1.0)
    (kept / name).mkdir(parents=True)
    energy = pd.DataFrame(dict(time=time, translational=translational, rotational=scale))
    energy.to_csv(kept / name / "energy.csv", index=False)
    return dict(name=name, sigma=1.5, E=2e7, rpm=RPM, rotation_s=rotation_s, mean_rotational_energy_J=scale)


def test_the_energies_change_by_what_the_window_leaves_out_and_the_seed_scatter_is_that_of_the_runs(tmp_path):
    scales = (1.0, 1.2, 0.9)
    table = pd.DataFrame([kept_run(tmp_path, f"run{k}", scale) for k, scale in enumerate(scales)])
    table = pd.concat([table, pd.DataFrame([kept_run(tmp_path, "short", 5.0, rotation_s=5.0)])])
    row = repro_window.energies(table, tmp_path).iloc[0]
    assert row["runs"] == 3, "a run short of 10 s has no paper window"
    after_6 = 81 / 141  # frames 6.00 ... 10.00 of 3.00 ... 10.00
    assert row["E_t log change, mean"] == pytest.approx(-math.log(1 + 0.1 * after_6), rel=1e-9)
    assert row["E_r log change, mean"] == pytest.approx(0.0, abs=1e-12)
    spread = np.std(np.log(scales), ddof=1)
    for name in ("E_t seed SD, paper", "E_t seed SD, repro", "E_r seed SD, paper", "E_r seed SD, repro"):
        assert row[name] == pytest.approx(spread, rel=1e-9)


def test_runs_whose_dumps_stop_before_10_s_are_left_out_of_the_dump_check(tmp_path):
    job_dir = tmp_path / "drum_short"
    job_dir.mkdir()
    dt = 1e-5
    (job_dir / "run_info.json").write_text(json.dumps(dict(rpm=RPM, dt=dt, D=0.1, r_eq=0.002, sigma=1.5, E=2e7)))
    (job_dir / f"dump.{round(9.0 / dt):010d}.txt").write_text("")
    assert repro_window.from_dumps([job_dir]).empty
