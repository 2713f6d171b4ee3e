"""mk/repro.py's --until: a job starts only if what is left of it ends in time, counting the settled bed
and the rotation checkpoints it already has on this machine (a job paused for a benchmark resumes)."""

import json
import time

import pytest

from mk import cost, joblist, repro, repro_jobs, spec


@pytest.fixture
def job_dir(tmp_path):
    job = repro_jobs.drum_job(1.5, 30, 2e7, 1)
    folder = tmp_path / job.name
    folder.mkdir()
    return job, folder


def test_a_new_job_has_its_whole_estimate_left(job_dir):
    job, folder = job_dir
    assert repro.remaining_cpu_s(job, folder) == pytest.approx(cost.estimated_cpu_s(job))
    assert repro.remaining_cpu_s(job, folder.parent / "never_started") == pytest.approx(cost.estimated_cpu_s(job))


def test_a_settled_bed_and_a_checkpoint_leave_only_the_rest_of_the_rotation(job_dir):
    job, folder = job_dir
    whole, total_s = cost.estimated_cpu_s(job), spec.simulated_seconds(job)
    rotation = spec.rotation_s(spec.job_values(job))
    bed = joblist.bed_dir(job, folder)
    bed.mkdir()
    (bed / "settled.restart").write_bytes(b"")
    assert repro.remaining_cpu_s(job, folder) == pytest.approx(whole * rotation / total_s)
    dt = spec.time_step(spec.job_values(job))
    (folder / "run_info.json").write_text(json.dumps({"schema": 1, "dt": dt}))
    step = round(1.5 / dt)  # a checkpoint 1.5 s into the rotation
    (folder / f"rotating.{step}.restart").write_bytes(b"")
    assert repro.remaining_cpu_s(job, folder) == pytest.approx(whole * (rotation - step * dt) / total_s)


def test_until_admits_a_resumed_job_whose_whole_estimate_would_not_fit(job_dir):
    job, folder = job_dir
    wall = cost.estimated_cpu_s(job) / (2 * repro.PARALLEL_EFFICIENCY)
    until = time.time() + 0.5 * wall
    assert not repro.fits(job, folder, 2, until)
    bed = joblist.bed_dir(job, folder)
    bed.mkdir()
    (bed / "settled.restart").write_bytes(b"")
    dt = spec.time_step(spec.job_values(job))
    (folder / "run_info.json").write_text(json.dumps({"schema": 1, "dt": dt}))
    (folder / f"rotating.{round(8.0 / dt)}.restart").write_bytes(b"")  # 8 of its 10 s rotated
    assert repro.fits(job, folder, 2, until)
    assert repro.fits(job, folder, 2, float("inf"))


def test_until_as_a_clock_time_is_the_next_time_the_clock_shows_it():
    now = time.time()
    for minutes_ahead in (1, 60 * 23):
        clock = time.strftime("%H:%M", time.localtime(now + minutes_ahead * 60))
        until = repro.deadline(clock)
        assert now < until <= now + 24 * 3600
        assert until == pytest.approx(now + minutes_ahead * 60, abs=61)


def test_until_as_an_iso_time_is_taken_as_given_and_nonsense_is_refused():
    assert repro.deadline("2026-12-24T02:20") == pytest.approx(time.mktime((2026, 12, 24, 2, 20, 0, 0, 0, -1)))
    assert repro.deadline(None) == float("inf")
    with pytest.raises(SystemExit, match="neither an ISO time nor HH:MM"):
        repro.deadline("tomorrow")
