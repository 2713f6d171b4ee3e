"""A drum killed in the middle of a rotation chunk resumes with `-var start continue` from its last complete
checkpoint, and a checkpoint cut short is skipped with a note (inputs/lib/drum.in, lib/checkpoint.sh) or,
where nothing records it, refused by name by read_restart (LIGGGHTS patch 0007)."""

import os
import re
import shutil
import signal
import subprocess
import time

import pytest

from conftest import LIGGGHTS, REPO, mpi_env
from postprocess.progress import read_progress

DECK = REPO / "inputs" / "in.drum_periodic"
# 40 spheroids, dt 1.0255e-5 s: checkpoints every ceil(0.04 s / dt) = 3901 steps; 0.08 revolutions at 40 rpm
# are 0.12 s, rounded up to whole frames of ceil(0.01 s / dt) = 976 steps: 11712 steps. Chunks end at 3901,
# 7802, 11703 and 11712, each with its checkpoint. A chunk takes about a second on one core: time to see the
# second one start and kill it.
DRUM = dict(
    model="stock",
    N=40,
    D=0.1,
    L=0.02,
    mesh=REPO / "meshes" / "drum_D100_L20_shell.stl",
    E=1e7,
    fill_time=0.02,
    settle_time=0.005,
    settle_max_time=0.005,  # the settle stage as given: a tiny bed is not at rest yet
    rpm=40,
    revolutions=0.08,
    checkpoint_every_s=0.04,
    dump_every_s=0.01,
    thermo_every=250,
)
FIRST, SECOND, THIRD, FINAL = 3901, 7802, 11703, 11712


def command(out, **variables):
    cmd = ["mpirun", "-np", "1", str(LIGGGHTS), "-in", str(DECK), "-log", str(out.parent / "log.liggghts")]
    for name, value in dict(DRUM, root=REPO, out=out, **variables).items():
        cmd += ["-var", name, str(value)]
    return cmd


def run(out, **variables):
    return subprocess.run(
        command(out, **variables), cwd=out.parent, env=mpi_env(), capture_output=True, text=True, timeout=300
    )


def thermo_steps(text):
    """Steps of the rotation's progress lines (inputs/lib/progress.in)."""
    table = read_progress(text)
    return table.loc[table["stage"] == "rotate", "step"].tolist()


def signal_job(leader, kill_signal):
    """Signals every process of the job, as a batch system does: Open MPI starts each rank in a process group
    of its own, so a signal to mpirun's group alone leaves the ranks running."""
    # every process whose setsid id is the job's leader (ps -s)
    listing = subprocess.run(["ps", "-o", "pid=", "-s", str(leader)], capture_output=True, text=True).stdout
    for pid in map(int, listing.split()):
        try:
            os.kill(pid, kill_signal)
        except ProcessLookupError:  # exited meanwhile
            pass


def checkpoint_steps(out):
    return sorted(int(p.name.split(".")[1]) for p in out.glob("rotating.*.restart"))


def assert_continued_to_the_end(proc, out, step):
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-2000:]
    assert f"continue: from {out}/rotating.{step}.restart" in proc.stdout
    assert f"rotate: from step {step}" in proc.stdout and "fill:" not in proc.stdout
    steps = thermo_steps(proc.stdout)
    assert steps[0] == step and steps[-1] == FINAL, "the continued run goes from the checkpoint to the last step"


@pytest.mark.parametrize("kill_signal", [signal.SIGKILL, signal.SIGTERM])
def test_drum_killed_mid_chunk_continues_from_its_last_checkpoint(tmp_path, kill_signal):
    out = tmp_path / "out"
    screen = tmp_path / "screen.txt"
    with open(screen, "w") as stdout:
        # setsid: the job's processes all carry the leader's id, which ps -s selects
        job = subprocess.Popen(
            command(out), cwd=tmp_path, env=mpi_env(), stdout=stdout, stderr=subprocess.STDOUT, preexec_fn=os.setsid
        )
        try:
            deadline = time.monotonic() + 120
            # the first checkpoint is complete and the second chunk is under way (the screen is line-buffered)
            while not any(FIRST < s < SECOND for s in thermo_steps(screen.read_text())):
                assert job.poll() is None, screen.read_text()[-3000:]
                assert time.monotonic() < deadline, "the rotation did not reach its second chunk"
                time.sleep(0.02)
            signal_job(job.pid, kill_signal)
            status = job.wait(timeout=60)
        finally:
            if job.poll() is None:
                signal_job(job.pid, signal.SIGKILL)
                job.wait()
    assert status != 0, "a killed run is not a finished one"
    killed_at = max(thermo_steps(screen.read_text()))
    assert FIRST < killed_at < SECOND
    assert checkpoint_steps(out) == [FIRST], "the chunk in progress left no checkpoint"

    continued = run(out, start="continue")
    assert_continued_to_the_end(continued, out, FIRST)
    assert checkpoint_steps(out) == [FIRST, SECOND, THIRD, FINAL]


@pytest.fixture(scope="module")
def finished_drum(tmp_path_factory):
    """A rotation stopped after its second checkpoint: a whole one without the later checkpoints and their
    records."""
    out = tmp_path_factory.mktemp("finished") / "out"
    proc = run(out)
    assert proc.returncode == 0, proc.stdout[-3000:]
    assert checkpoint_steps(out) == [FIRST, SECOND, THIRD, FINAL]
    for step in (THIRD, FINAL):
        (out / f"rotating.{step}.restart").unlink()
    records = out / "checkpoints.txt"
    kept = [line for line in records.read_text().splitlines(True) if int(line.split()[0]) <= SECOND]
    records.write_text("".join(kept))
    return out


@pytest.fixture
def drum(finished_drum, tmp_path):
    out = tmp_path / "out"
    shutil.copytree(finished_drum, out)
    return out


def cut_to_half(path):
    os.truncate(path, path.stat().st_size // 2)


def test_continue_skips_a_checkpoint_cut_short(drum):
    cut_to_half(drum / f"rotating.{SECOND}.restart")
    proc = run(drum, start="continue")
    assert (
        f"continue: {drum}/rotating.{SECOND}.restart is truncated or corrupt (its size and CRC differ from "
        f"{drum}/checkpoints.txt); skipped"
    ) in proc.stdout
    assert_continued_to_the_end(proc, drum, FIRST)


def test_continue_without_a_complete_checkpoint_is_an_error(drum):
    for step in (FIRST, SECOND):
        cut_to_half(drum / f"rotating.{step}.restart")
    proc = run(drum, start="continue")
    assert proc.returncode != 0
    assert proc.stdout.count("is truncated or corrupt (its size and CRC differ") == 2
    assert f"ERROR: continue: no complete checkpoint {drum}/rotating.<step>.restart to continue from" in proc.stdout


def test_continue_never_picks_a_checkpoint_still_being_written(drum):
    """A run killed inside write_restart leaves rotating.<step>.restart.part, never the final name."""
    (drum / "rotating.11000.restart.part").write_bytes(b"\0" * 1000)
    assert_continued_to_the_end(run(drum, start="continue"), drum, SECOND)


def test_unrecorded_checkpoint_cut_short_is_refused_by_name(drum):
    """A checkpoint copied without checkpoints.txt is taken as it is; read_restart then refuses a truncated
    one by name instead of reading on into garbage."""
    (drum / "checkpoints.txt").unlink()
    cut_to_half(drum / f"rotating.{SECOND}.restart")
    proc = run(drum, start="continue")
    assert proc.returncode != 0
    assert re.search(
        rf"ERROR: Restart file {re.escape(str(drum))}/rotating\.{SECOND}\.restart is truncated or "
        r"corrupt \(reading its [a-z ]+ section\)",
        proc.stdout,
    ), proc.stdout[-2000:]
