"""mk/ablation.py's cost probe on a real, tiny drum job (40 particles, 0.045 s of rotation with a
checkpoint every 0.01 s): it times exactly the steps asked for, continued from the checkpoint nearest the
middle of the rotation, and leaves the job's folder as it was."""

import math
from dataclasses import replace

import pytest

from mk import ablation
from mk.ablation import checkpoint_step


def test_cost_probe_times_the_steps_asked_for_from_the_middle_checkpoint(tmp_path):
    tiny = dict(
        ablation.BASE,
        N=40,
        E=1e7,
        fill_time=0.02,
        settle_time=0.005,
        settle_max_time=0.005,
        revolutions=0.03,
        checkpoint_every_s=0.01,
        dump_every_s=0.005,
    )
    job = replace(ablation.jobs()[0], variables=tiny)
    job_dir = tmp_path / job.name
    job_dir.mkdir()
    ablation.joblist.run_deck(job, job_dir, 1)
    before = sorted(path.name for path in job_dir.iterdir())
    dt = ablation.joblist.run_dt(job_dir)
    checkpoint = ablation.probe_checkpoint(job, job_dir)
    middle = 0.5 * 0.03 * 60 / 40 / dt
    assert len(list(job_dir.glob("rotating.*.restart"))) == 5  # every 0.01 s of the 0.045 s, and the end
    assert abs(int(checkpoint.name.split(".")[1]) - middle) < 0.01 / dt / 2

    scratch = tmp_path / "scratch"
    cost = ablation.probe_cost(job, job_dir, scratch, steps=200)
    log = (scratch / "log.liggghts").read_text()
    assert f"rotate: from step {checkpoint.name.split('.')[1]}" in log and "fill:" not in log
    runs = ablation.joblist.rotate_runs(scratch / "log.liggghts")
    ran = sum(steps for _, steps in runs)
    frame = math.ceil(tiny["dump_every_s"] / dt)
    assert 200 <= ran < 200 + frame, "the steps asked for, rounded up to the next dumped step"
    assert cost == pytest.approx(sum(seconds for seconds, _ in runs) / (ran * dt))  # loop s per simulated s
    end = checkpoint_step(checkpoint) + ran
    assert sorted(path.name for path in scratch.glob("rotating.*.restart")) == sorted(
        [checkpoint.name, f"rotating.{end}.restart"]
    ), "its own checkpoint only at its end"
    assert sorted(path.name for path in job_dir.iterdir()) == before
