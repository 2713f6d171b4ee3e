"""Smoke test of the contact benchmark (tests/bench, not run by CI itself): build it, run
contact_pareto.py --quick (20 pairs), and check the CSV columns and the add-on's accuracy against the
independent reference."""

import shutil
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest

REPO = Path(__file__).resolve().parents[2]
STOCK_SRC = REPO / "build" / "LIGGGHTS-PUBLIC-3.8.0" / "src"
RESULT_COLUMNS = [
    "pair_id",
    "sigma",
    "n",
    "overlap_target",
    "rotation_jump",
    "method",
    "start",
    "setting",
    "default_setting",
    "tolerance",
    "iteration_cap",
    "stagnation",
    "iterations",
    "ns_per_call",
    "status",
    "fail_flag",
    "fallback",
    "nan",
    "overlap",
    "nx",
    "ny",
    "nz",
    "cpx",
    "cpy",
    "cpz",
]
ERROR_COLUMNS = ["overlap_error", "normal_error", "contact_point_error"]


@pytest.fixture(scope="module")
def quick_run(tmp_path_factory):
    if not (STOCK_SRC / "math_extra_liggghts_superquadric.cpp").exists():
        pytest.skip(f"stock LIGGGHTS sources are absent ({STOCK_SRC}): run `make liggghts` first")
    if shutil.which("mpicxx") is None:
        pytest.skip("mpicxx is not installed: run `make deps` first")
    build = subprocess.run(
        [
            "make",
            "--no-print-directory",
            "-f",
            "tests/bench/bench.mk",
            f"SRC_DIR={STOCK_SRC}",
            f"OUT_DIR={REPO / 'build' / 'bench'}",
        ],
        cwd=REPO,
        capture_output=True,
        text=True,
    )
    assert build.returncode == 0, build.stdout[-2000:] + build.stderr[-3000:]
    out = tmp_path_factory.mktemp("bench")
    run = subprocess.run(
        [
            sys.executable,
            str(REPO / "tests" / "bench" / "contact_pareto.py"),
            "--quick",
            "--out",
            str(out),
            "--workdir",
            str(out),
        ],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert run.returncode == 0, run.stdout[-2000:] + run.stderr[-3000:]
    return out


def test_benchmark_writes_the_expected_tables(quick_run):
    results = pd.read_csv(quick_run / "results.csv")
    assert list(results.columns) == RESULT_COLUMNS
    assert set(results["method"]) == {"addon", "stock"} and set(results["start"]) == {"cold", "warm"}
    assert results["pair_id"].nunique() == 20
    summary = pd.read_csv(quick_run / "contact_pareto.csv")
    for column in ["subset", "method", "start", "setting", "ns_mean", "iterations_mean"] + [
        f"{c}_{s}" for c in ERROR_COLUMNS for s in ("median", "p99", "max")
    ]:
        assert column in summary.columns, column
    assert (quick_run / "contact_pareto.png").stat().st_size > 0
    ratios = pd.read_csv(quick_run / "contact_pareto_cost_ratios.csv")
    assert list(ratios.columns) == ["run", "cold", "warm", "cold_ellipsoids", "warm_ellipsoids"]
    assert (ratios[["cold", "warm"]] > 0).all().all()


def test_addon_matches_the_reference_to_1e_8(quick_run):
    errors = pd.read_csv(quick_run / "errors.csv")
    addon = errors[(errors["method"] == "addon") & (errors["default_setting"] == 1)]
    assert len(addon) == 2 * 20  # cold and warm on every pair: no pair lost to an untrusted reference
    assert not addon["missing"].any(), addon[addon["missing"]]
    for column in ERROR_COLUMNS:
        assert addon[column].max() < 1e-8, f"add-on {column} up to {addon[column].max():.2e}"


def test_scene_bench_reads_the_solve_counts_from_the_solver_summary():
    # a summary line of a kept repro run (build a8f3a491e768), 1e9 particle-steps assumed
    import scene_bench

    line = (
        "surface superquadric/midway, pairs (sum over 2 ranks): 0 closed-form sphere solves, 491713001 pre-screen "
        "rejections, 119541 cold solves (mean 2.49 Newton iterations), 1945225877 warm solves (mean 1.01), 449 "
        "line-searched and 0 bisection fallbacks, 0 failures (0 of touching pairs, history kept), "
        "6040858065 culled pairs"
    )
    counts = scene_bench.solve_counts(f"Loop time ...\n{line}\n", 1e9)
    assert counts["exact_solves_per_particle_step"] == pytest.approx((119541 + 1945225877) / 1e9)
    assert counts["prescreened_per_particle_step"] == pytest.approx(0.491713001)
    assert counts["culled_per_particle_step"] == pytest.approx(6.040858065)
    assert all(v != v for v in scene_bench.solve_counts("stock model, no summary", 1e9).values())  # NaN
