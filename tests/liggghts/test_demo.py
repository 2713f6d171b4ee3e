"""End to end: a shortened main job (mk/demo.sh) and the study job list."""

import json
import math
import subprocess
import sys

import pytest

from conftest import REPO, mpi_env
from mk import spec
from mk.study import analyse

SUMMARY_KEYS = [
    "model",
    "particles",
    "revolutions",
    "rpm",
    "sigma",
    "mixing_rate_per_s",
    "mixing_rate_ci95",
    "final_lacey",
    "wall_time_s",
]


def test_short_demo_writes_finite_summary(tmp_path):
    out = tmp_path / "demo"
    proc = subprocess.run(
        [
            "sh",
            "mk/demo.sh",
            str(out),
            "-var",
            "N",
            "80",
            "-var",
            "revolutions",
            "1",
            "-var",
            "fill_time",
            "0.15",
            "-var",
            "settle_time",
            "0.05",
            "-var",
            "settle_max_time",
            "0.05",
            "-var",
            "dump_every_s",
            "0.02",
        ],
        cwd=REPO,
        env=dict(mpi_env(), PYTHON=sys.executable),
        capture_output=True,
        text=True,
        errors="replace",
        timeout=900,
    )
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    assert "rotate: 1 revolutions at 40 rpm" in proc.stdout, "progress lines reach the terminal"
    for name in ["lacey.csv", "lacey.png", "snapshots.png", "energy.png", "summary.json"]:
        assert (out / name).stat().st_size > 0, name
    summary = json.loads((out / "summary.json").read_text())
    assert set(SUMMARY_KEYS) <= set(summary)
    assert summary["model"] == "addon" and summary["particles"] == 80
    assert summary["rpm"] == 40 and summary["sigma"] == 1.5
    numbers = [summary[key] for key in SUMMARY_KEYS[2:] if key != "mixing_rate_ci95"] + summary["mixing_rate_ci95"]
    assert all(math.isfinite(value) for value in numbers), summary
    assert summary["revolutions"] == pytest.approx(1.0, abs=0.02)
    low, high = summary["mixing_rate_ci95"]
    assert low <= summary["mixing_rate_per_s"] <= high


def study(*args):
    return subprocess.run([sys.executable, "mk/study.py", *args], cwd=REPO, capture_output=True, text=True, timeout=120)


def test_study_lists_each_run_once():
    proc = study("list", "--scale", "demo")
    assert proc.returncode == 0, proc.stderr
    names = [line.split()[1] for line in proc.stdout.splitlines()]
    assert len(names) == len(set(names)) == 33, "12 rpm + 8 fill + 5 more sigma runs + 8 packing runs"
    assert "drum_periodic_sigma1_rpm30_D0.1" in names  # shared by the rpm, fill and sigma studies


def test_study_writes_slurm_array(tmp_path):
    script = tmp_path / "study.sbatch"
    proc = study("slurm", "--scale", "paper", "--ntasks", "64", "-o", str(script))
    assert proc.returncode == 0, proc.stderr
    text = script.read_text()
    assert "#SBATCH --array=0-32" in text and "#SBATCH --ntasks=64" in text
    run = 'mk/study.py run --scale paper --no-aggregate --only "${jobs[$SLURM_ARRAY_TASK_ID]}" --np "$SLURM_NTASKS"'
    assert run in text


def test_study_rejects_unknown_job():
    proc = study("run", "--only", "no_such_job")
    assert proc.returncode == 2
    assert "unknown job(s): no_such_job" in proc.stderr


def test_study_packing_job_measures_a_dense_bed(liggghts, tmp_path):
    """A small packing job end to end: in.packing pours the bed, study.analyse measures it."""
    variables = dict(N=150, W=0.02, H=0.2, E=5e6, sigma=1.5, model="stock", fill_time=0.1, settle_time=0.1)
    liggghts(REPO / "inputs" / "in.packing", root=REPO, out=tmp_path, **variables)
    job = spec.Job("packing", "in.packing", variables)
    packing = analyse(job, tmp_path, wall_time=1.0)["packing"]
    assert 0.45 < packing < 0.72, (
        "a poured bed of spheroids packs between loose random and the densest ellipsoid packings"
    )
