"""The job arrays of mk/study.py run by a real Slurm (Debian's slurmctld and slurmd on this machine, started
and stopped by mk/slurm_local.sh): an array of three jobs of the smoke scale, two MPI ranks per task,
then `aggregate`; and a task cancelled by scancel that resumes from its checkpoint when resubmitted.
Needs root and a few minutes: `make test-slurm` (not part of `make test`)."""

import json
import os
import re
import shutil
import subprocess
import time
from pathlib import Path

import pandas as pd
import pytest

REPO = Path(__file__).resolve().parents[2]
RESULTS = REPO / "results" / "study" / "smoke"
PYTHON = str(REPO / ".venv" / "bin" / "python")

pytestmark = pytest.mark.skipif(
    os.environ.get("SQDRUM_SLURM_TEST") != "1", reason="a real Slurm cluster: run `make test-slurm`"
)


@pytest.fixture(scope="module")
def cluster(tmp_path_factory):
    folder = tmp_path_factory.mktemp("slurm")
    subprocess.run(["sh", str(REPO / "mk" / "slurm_local.sh"), "start", str(folder)], check=True)
    try:
        yield dict(os.environ, SLURM_CONF=str(folder / "slurm.conf"))
    finally:
        subprocess.run(["sh", str(REPO / "mk" / "slurm_local.sh"), "stop", str(folder)], check=False)


def smoke_jobs() -> list[str]:
    listed = subprocess.run(
        [PYTHON, "mk/study.py", "list", "--scale", "smoke"], cwd=REPO, capture_output=True, text=True
    )
    return [line.split()[1] for line in listed.stdout.splitlines()]


def submit(env, names: list[str], script: Path) -> str:
    subprocess.run(
        [PYTHON, "mk/study.py", "slurm", "--scale", "smoke", "--ntasks", "2", "--time", "00:10:00", "--only", *names]
        + ["-o", str(script)],
        cwd=REPO,
        check=True,
    )
    submitted = subprocess.run(
        ["sbatch", "--parsable", str(script)], env=env, capture_output=True, text=True, check=True
    )
    return submitted.stdout.strip().split(";")[0]


def queued(env, job_id: str) -> bool:
    return bool(subprocess.run(["squeue", "-h", "-j", job_id], env=env, capture_output=True, text=True).stdout.strip())


def wait_for(condition, timeout: float, what: str) -> None:
    deadline = time.monotonic() + timeout
    while not condition():
        if time.monotonic() > deadline:
            pytest.fail(f"timed out after {timeout:.0f} s waiting for {what}")
        time.sleep(0.2)


def test_an_array_of_three_jobs_runs_two_ranks_per_task_and_aggregates(cluster, tmp_path):
    shutil.rmtree(RESULTS, ignore_errors=True)
    names = smoke_jobs()[1:4]
    job_id = submit(cluster, names, tmp_path / "array.sbatch")
    wait_for(lambda: not queued(cluster, job_id), 600, f"array {job_id}")
    for task, name in enumerate(names):
        output = (RESULTS / f"slurm-{job_id}_{task}.out").read_text()
        assert f"study: {name}: running (rpm, np 2)" in output and f"study: {name}: finished" in output, output
        assert (RESULTS / name / "result.json").exists()
        log = (RESULTS / name / "log.liggghts").read_text()
        grid = re.search(r"(1 by 1 by 2|2 by 1 by 1) MPI processor grid", log)
        assert grid, "the task's mpirun started SLURM_NTASKS = 2 ranks"
    subprocess.run([PYTHON, "mk/study.py", "aggregate", "--scale", "smoke"], cwd=REPO, check=True)
    assert sorted(pd.read_csv(RESULTS / "results.csv")["name"]) == sorted(names)


def test_a_task_cancelled_by_scancel_resumes_from_its_checkpoint(cluster, tmp_path):
    name = smoke_jobs()[0]  # the slowest drum of the list (20 rpm), so that it is still running
    shutil.rmtree(RESULTS / name, ignore_errors=True)
    job_id = submit(cluster, [name], tmp_path / "one.sbatch")
    wait_for(lambda: any((RESULTS / name).glob("rotating.*.restart")), 300, "the first checkpoint")
    subprocess.run(["scancel", job_id], env=cluster, check=True)
    wait_for(lambda: not queued(cluster, job_id), 120, f"job {job_id} to go")
    assert not (RESULTS / name / "result.json").exists(), "cancelled before the end"
    checkpoints = sorted((RESULTS / name).glob("rotating.*.restart"))
    assert checkpoints
    second = submit(cluster, [name], tmp_path / "again.sbatch")
    wait_for(lambda: not queued(cluster, second), 600, f"job {second}")
    result = json.loads((RESULTS / name / "result.json").read_text())
    assert result["resumed_at_rotate"] is True
    log = (RESULTS / name / "log.liggghts").read_text()
    assert "jump SELF start_continue" in log and "rotating." in log.split("jump SELF start_continue", 1)[1][:2000]
