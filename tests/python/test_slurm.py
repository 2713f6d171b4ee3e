"""mk/slurm.py: one array task per job, each named in the script, resubmission-safe."""

import pytest

from mk import repro, slurm
from mk.spec import REPO


def test_each_array_task_runs_the_job_named_at_its_index():
    text = slurm.array_script("-m mk.repro", ["a_seed1", "b_seed2"], 1, "12:00:00", "/data/out", "drum-repro", "--grid")
    lines = text.splitlines()
    assert lines[0] == "#!/bin/bash"
    for line in (
        "#SBATCH --job-name=drum-repro",
        "#SBATCH --array=0-1",
        "#SBATCH --ntasks=1",
        "#SBATCH --time=12:00:00",
        f"#SBATCH --chdir={REPO}",
        "#SBATCH --output=/data/out/slurm-%A_%a.out",
        "  a_seed1",
        "  b_seed2",
        '.venv/bin/python -m mk.repro run --grid --only "${jobs[$SLURM_ARRAY_TASK_ID]}" --np "$SLURM_NTASKS"',
    ):
        assert line in lines, line
    with pytest.raises(ValueError, match="at least one job"):
        slurm.array_script("-m mk.repro", [], 1, "1:00:00", "/x", "y")


def test_the_repro_array_lists_the_whole_grid(tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(repro, "RESULTS", tmp_path / "results")
    script = tmp_path / "repro.sbatch"
    repro.main(["slurm", "--grid", "--grid-E", "5e6", "-o", str(script)])
    text = script.read_text()
    assert "drum_sigma0.25_rpm20_D100mm_E5MPa_seed5" in text and "drum_sigma1.5_rpm30_D120mm_E5MPa_seed1" in text
    assert "run --grid --grid-E 5e+06 --only" in text
    tasks = int(capsys.readouterr().out.split("(")[1].split()[0])
    assert f"#SBATCH --array=0-{tasks - 1}" in text
    assert (tmp_path / "results").is_dir(), "Slurm writes no output into a missing folder"
