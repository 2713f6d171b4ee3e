"""mk/verdicts.py and mk/study_analysis.py on synthetic replicate results whose answer is known."""

import json
import math
from dataclasses import replace
from pathlib import Path

import pandas as pd
import pytest

REPO = Path(__file__).resolve().parents[2]
from mk import repro_claims as repro, study_analysis, verdicts

SPHERES, PROLATE = repro.drum_point(1.0, 30), repro.drum_point(3.0, 30)
RATE = "mixing_rate_per_s"


def results(values: dict) -> pd.DataFrame:
    """One row per replicate: {point: [metric values]} -> the table aggregate builds (point, rpm, metric)."""
    rows = [
        dict(point=point.name, name=f"{point.name}_seed{k}", rpm=point.variables["rpm"], **{RATE: value})
        for point, replicate_values in values.items()
        for k, value in enumerate(replicate_values, 1)
    ]
    return pd.DataFrame(rows)


def claim(*tests, points=(SPHERES, PROLATE)):
    return repro.Claim("c", "rpm", "", points, tests)


def test_a_clear_difference_in_the_claimed_direction_agrees_and_the_opposite_disagrees():
    table = results({PROLATE: [0.30, 0.31, 0.29], SPHERES: [0.20, 0.21, 0.19]})
    faster = repro.Difference(RATE, PROLATE, SPHERES)
    row = verdicts.evaluate_claim(claim(faster), table)
    assert row["verdict"] == "agrees" and row["runs_done"] == 6 == row["runs_needed"]
    assert row["tests"][0]["estimate"] == pytest.approx(0.10)
    assert verdicts.evaluate_claim(claim(replace(faster, sign=-1)), table)["verdict"] == "disagrees"


def test_overlapping_replicates_are_inconclusive_and_a_single_replicate_gives_no_verdict_yet():
    overlapping = results({PROLATE: [0.25, 0.18, 0.30], SPHERES: [0.20, 0.26, 0.19]})
    faster = repro.Difference(RATE, PROLATE, SPHERES)
    assert verdicts.evaluate_claim(claim(faster), overlapping)["verdict"] == "inconclusive"
    single = results({PROLATE: [0.30], SPHERES: [0.20, 0.21, 0.19]})
    assert verdicts.evaluate_claim(claim(faster), single)["verdict"] == "none yet: 4 of 6 runs finished"


def test_a_trend_is_the_slope_over_every_replicate():
    points = tuple(repro.drum_point(1.0, rpm) for rpm in (20, 30, 40, 50))
    table = results({point: [0.005 * point.variables["rpm"] + e for e in (-0.01, 0.0, 0.01)] for point in points})
    rises = repro.Trend(RATE, "rpm", points)
    row = verdicts.evaluate_claim(claim(rises, points=points), table)
    assert row["verdict"] == "agrees" and row["tests"][0]["estimate"] == pytest.approx(0.005)
    assert verdicts.evaluate_claim(claim(replace(rises, sign=-1), points=points), table)["verdict"] == "disagrees"


def test_a_claim_without_data_to_compare_says_why():
    no_data = repro.Claim("validation", "validation", "", (SPHERES,), no_verdict="no experiment here")
    assert verdicts.evaluate_claim(no_data, results({}))["verdict"] == "no verdict: no experiment here"
    table = verdicts.claims_table([claim(repro.Difference(RATE, PROLATE, SPHERES))], results({}))
    assert table.loc[0, "verdict"] == "none yet: 0 of 6 runs finished" and "not run" in table.loc[0, "measured"]


def curve(times, values):
    return pd.DataFrame(dict(time=times, lacey=values))


@pytest.mark.parametrize(
    "times, values, expected",
    [
        ([], [], "own"),  # nothing rotated yet: its own 10 s
        ([0, 5, 9.5], [0.1, 0.6, 0.95], "own"),  # interrupted before its 10 s
        ([0, 8, 9, 10], [0.1, 0.92, 0.95, 0.93], None),  # held >= 0.9 over the last 2 s: done
        ([0, 8, 9, 10], [0.1, 0.85, 0.95, 0.93], 12.5),  # dipped below 0.9 within the last 2 s: 2.5 s more
        ([0, 20, 29, 30], [0.1, 0.5, 0.8, 0.85], None),  # at the 30 s limit: done, unmixed
        ([0, 28, 29.0], [0.1, 0.5, 0.8], 30.0),  # the last step stops at the limit
    ],
)
def test_drum_jobs_run_on_until_the_lacey_index_stays_mixed(monkeypatch, tmp_path, times, values, expected):
    monkeypatch.setattr(study_analysis, "lacey_curve", lambda job_dir: curve(times, values))
    job = repro.drum_point(1.0, 20)
    longer = study_analysis.run_until_mixed(job, tmp_path)
    if expected is None:
        assert longer is None
    elif expected == "own":
        assert longer is job
    else:
        assert study_analysis.rotation_s(longer.variables) == pytest.approx(expected)


def test_a_packing_job_runs_once(tmp_path):
    job = repro.packing_point(1.5)
    assert study_analysis.run_until_mixed(job, tmp_path) is job
    (tmp_path / "bed.txt").write_text("")
    assert study_analysis.run_until_mixed(job, tmp_path) is None


def test_aggregate_pools_the_seeds_of_each_point_and_writes_the_verdicts(tmp_path):
    values = {SPHERES: [0.20, 0.22, 0.21], PROLATE: [0.30, 0.33, 0.31]}
    for point, rates in values.items():
        for k, rate in enumerate(rates, 1):
            folder = tmp_path / f"{point.name}_seed{k}"
            folder.mkdir()
            result = dict(point.variables, name=folder.name, study="rpm", **{RATE: rate, "cpu_time_s": 3600.0})
            (folder / "result.json").write_text(json.dumps(result))
    pd.DataFrame(dict(time=[0.0, 5.0, 10.0], lacey=[0.0, 0.7, 0.95])).to_csv(
        tmp_path / f"{PROLATE.name}_seed1" / "lacey.csv", index=False
    )
    study_analysis.aggregate(tmp_path, 0.1, [claim(repro.Difference(RATE, PROLATE, SPHERES))])
    assert (tmp_path / "fig6_mixing_vs_rpm.png").stat().st_size > 0  # M(t) of sigma 3 and R_m against rpm
    assert not (tmp_path / "fig3_validation_lacey.png").exists(), "no validation run, no figure"
    points = pd.read_csv(tmp_path / "points.csv").set_index("point")
    assert points.loc[PROLATE.name, f"{RATE}_mean"] == pytest.approx(0.31333, rel=1e-4)
    assert points.loc[SPHERES.name, f"{RATE}_n"] == 3
    assert points.loc[SPHERES.name, "fill_level"] == pytest.approx(0.21333, rel=1e-4)
    assert math.isfinite(points.loc[SPHERES.name, f"{RATE}_ci95_low"])
    assert pd.read_csv(tmp_path / "claims.csv").loc[0, "verdict"] == "agrees"
    assert "| c " in (tmp_path / "claims.md").read_text()


def test_the_drum_report_becomes_flat_result_keys():
    summary = dict(
        mixing_rate_per_s=0.3,
        mixing_rate_ci95=[0.25, 0.35],
        mixing_rate_ci95_iid=[0.28, 0.32],
        mixing_rate_free_ci95_iid=None,
        fit_window_s=[0.0, 10.0],
        energy_window_s=[3.0, 10.0],
        sliding_layer_depth_m={"0.05": 0.01, "0.1": None},
        notes=["a", "b"],
    )
    flat = study_analysis.flat_summary(summary)
    assert (flat["ci95_low"], flat["ci95_high"], flat["ci95_iid_low"]) == (0.25, 0.35, 0.28)
    assert flat["free_ci95_iid_low"] is None and flat["fit_window_s"] == 10.0
    assert (flat["energy_window_start_s"], flat["energy_window_end_s"]) == (3.0, 10.0)
    assert flat["sliding_layer_depth_m_0.05"] == 0.01 and flat["sliding_layer_depth_m_0.1"] is None
    assert flat["notes"] == "a; b" and "mixing_rate_ci95" not in flat
