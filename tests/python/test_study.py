"""mk/study.py's job lists of the demo and paper scales (no LIGGGHTS run)."""

import pytest

from mk import ablation, joblist, study


def test_the_demo_and_paper_lists_keep_their_jobs():
    for scale in ("demo", "paper"):
        jobs = study.jobs_for(scale)
        assert len(jobs) == len({job.name for job in jobs}) == 33
        assert jobs[0].name == (
            "drum_periodic_sigma1_rpm20_D0.1" if scale == "demo" else "drum_periodic_sigma1_rpm20_D0.2"
        )
        assert {job.variables["model"] for job in jobs} == {"sphere", "stock"}


@pytest.mark.parametrize("scale", ["demo", "paper"])
def test_every_variable_a_study_job_passes_is_declared_by_its_deck(scale, tmp_path):
    for job in study.jobs_for(scale):
        joblist.deck_command(job, tmp_path / job.name, 1)  # raises on an undeclared variable


def test_every_variable_an_ablation_job_passes_is_declared_by_its_deck(tmp_path):
    for job in ablation.jobs():
        joblist.deck_command(job, tmp_path / job.name, 1)


@pytest.mark.parametrize("scale", sorted(study.SCALES))
def test_every_drum_job_of_a_scale_is_fitted_over_the_same_seconds(scale):
    windows = {study.fit_window_s(job) for job in study.jobs_for(scale) if "revolutions" in job.variables}
    assert len(windows) == 1
    assert next(iter(windows)) > 0


def test_the_paper_slurm_array_names_each_job(tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(study, "RESULTS", tmp_path / "results")
    script = tmp_path / "paper.sbatch"
    study.main(["slurm", "--scale", "paper", "-o", str(script)])
    text = script.read_text()
    jobs = study.jobs_for("paper")
    assert f"#SBATCH --array=0-{len(jobs) - 1}" in text and "#SBATCH --ntasks=32" in text
    assert f"  {jobs[0].name}\n" in text and f"  {jobs[-1].name}\n" in text
    run = '.venv/bin/python mk/study.py run --scale paper --no-aggregate --only "${jobs[$SLURM_ARRAY_TASK_ID]}"'
    assert run in text
    assert (tmp_path / "results" / "paper").is_dir(), "Slurm writes no output into a missing folder"
    assert f"({len(jobs)} array tasks)" in capsys.readouterr().out


def test_a_slurm_array_of_named_jobs_holds_only_those(tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(study, "RESULTS", tmp_path / "results")
    names = [job.name for job in study.jobs_for("smoke")][:3]
    script = tmp_path / "smoke.sbatch"
    study.main(["slurm", "--scale", "smoke", "--ntasks", "2", "--only", *names, "-o", str(script)])
    text = script.read_text()
    assert "#SBATCH --array=0-2" in text and "#SBATCH --ntasks=2" in text
    assert all(f"  {name}\n" in text for name in names)
    assert "(3 array tasks)" in capsys.readouterr().out
    with pytest.raises(SystemExit):
        study.main(["slurm", "--scale", "smoke", "--only", "no_such_job", "-o", str(script)])
