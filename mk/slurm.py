"""Slurm arrays of a job list: one array task per job, named in the script, so that a task runs the
same job however the list's order changes later (finished jobs are skipped on resubmission, and an
interrupted job continues from its latest checkpoint)."""

from __future__ import annotations

import shlex

from mk.spec import REPO


def array_script(
    command: str, names: list[str], ntasks: int, wall: str, results: str, job_name: str, run_options: str = ""
) -> str:
    """An sbatch script whose task k runs `<command> run <run_options> --only <names[k]> --np $SLURM_NTASKS`
    in the repository, with its output under results/. command: e.g. ``-m mk.repro`` or ``mk/study.py``
    (run by the repository's venv); run_options: what the list needs to hold the jobs (``--scale paper``)."""
    if not names:
        raise ValueError("a Slurm array needs at least one job")
    listed = "\n".join(f"  {shlex.quote(name)}" for name in names)
    options = f"{run_options} " if run_options else ""
    return f"""#!/bin/bash
# One Slurm array task per job of `.venv/bin/python {command}`; finished jobs are skipped on
# resubmission, and an interrupted job continues from its latest checkpoint.
#SBATCH --job-name={job_name}
#SBATCH --array=0-{len(names) - 1}
#SBATCH --ntasks={ntasks}
#SBATCH --time={wall}
#SBATCH --chdir={REPO}
#SBATCH --output={results}/slurm-%A_%a.out
jobs=(
{listed}
)
cd {REPO}
.venv/bin/python {command} run {options}--only "${{jobs[$SLURM_ARRAY_TASK_ID]}}" --np "$SLURM_NTASKS"
"""
