"""A fatal error reaches the user when the output is redirected, as in a batch job (LIGGGHTS patch 0006:
error->one and error->all write to the screen, or stderr with the rank, and the log file, flushed before
MPI_Abort/exit), and a restart file cut short is refused by name (patch 0007)."""

import re
import subprocess

import pytest

from conftest import LIGGGHTS, mpi_env

# Two atoms, one per rank with 2 ranks (x < 0 on rank 0, x > 0 on rank 1). `bad_atom` gets the blockiness
# `n`, which `set` refuses below 2 with error->one on the rank that owns the atom; `then` runs after it.
TWO_ATOMS = """
variable n index 2
variable bad_atom index 2
variable then index "print done"
atom_style superquadric
atom_modify map array
boundary f f f
newton off
communicate single vel yes
units si
processors * 1 1
region box block -0.05 0.05 -0.05 0.05 -0.05 0.05 units box
create_box 1 box
create_atoms 1 single -0.01 0 0
create_atoms 1 single 0.01 0 0
set atom * shape 0.002 0.002 0.004 blockiness 2 2 density 2500
set atom ${bad_atom} shape 0.002 0.002 0.004 blockiness ${n} 2 density 2500
${then}
"""
REFUSED = "Invalid blockiness (<2) in set command"


def run_to_file(tmp_path, deck_text, np=1, extra=(), **variables):
    """Run a deck with stdout and stderr redirected to one file, as a batch job does; returns (exit status,
    that file's text, the log file's text)."""
    deck = tmp_path / "in.deck"
    deck.write_text(deck_text)
    cmd = ["mpirun", "-np", str(np), str(LIGGGHTS), "-in", str(deck), "-log", "log.liggghts", *extra]
    for name, value in variables.items():
        cmd += ["-var", name, str(value)]
    with open(tmp_path / "out.txt", "w") as out:
        status = subprocess.run(
            cmd, cwd=tmp_path, env=mpi_env(), stdout=out, stderr=subprocess.STDOUT, timeout=120
        ).returncode
    log = tmp_path / "log.liggghts"
    return status, (tmp_path / "out.txt").read_text(errors="replace"), log.read_text() if log.exists() else ""


def test_error_one_on_rank_0_reaches_the_redirected_output_and_the_log(tmp_path):
    status, out, log = run_to_file(tmp_path, TWO_ATOMS, np=1, n=1.5)
    assert status != 0
    assert f"ERROR on proc 0: {REFUSED}" in out
    assert f"ERROR on proc 0: {REFUSED}" in log, "the log holds the error, not only what was buffered"


def test_error_one_on_rank_1_reaches_the_redirected_output(tmp_path):
    """Rank 1 has no log file: its message goes to its screen, flushed; rank 0's log holds everything up
    to the command that failed (line-buffered)."""
    status, out, log = run_to_file(tmp_path, TWO_ATOMS, np=2, n=1.5)
    assert status != 0
    assert f"ERROR on proc 1: {REFUSED}" in out
    assert "set atom 2 shape 0.002 0.002 0.004 blockiness 1.5 2 density 2500" in log
    assert "done" not in out


def test_error_one_without_a_screen_goes_to_stderr_with_the_rank(tmp_path):
    status, out, _ = run_to_file(tmp_path, TWO_ATOMS, np=2, extra=("-screen", "none"), n=1.5)
    assert status != 0
    assert f"[rank 1] ERROR on proc 1: {REFUSED}" in out


@pytest.mark.parametrize("np_ranks", [1, 2])
def test_error_all_reaches_the_redirected_output_and_the_log(tmp_path, np_ranks):
    status, out, log = run_to_file(tmp_path, TWO_ATOMS.replace("${then}", "no_such_command 1"), np=np_ranks)
    assert status != 0
    for text in (out, log):
        assert text.count("ERROR: Unknown command: no_such_command 1") == 1


WRITE_RESTART = TWO_ATOMS.replace("${then}", "write_restart two_atoms.restart")
READ_RESTART = 'read_restart ${file}\nprint "read ${file}"\n'


@pytest.mark.parametrize("np_ranks, fraction", [(1, 0.0), (1, 0.25), (1, 0.5), (1, 0.75), (1, 1.0), (2, 0.5)])
def test_truncated_restart_file_is_refused_by_name(tmp_path, np_ranks, fraction):
    status, out, _ = run_to_file(tmp_path, WRITE_RESTART)
    assert status == 0, out
    restart = tmp_path / "two_atoms.restart"
    complete = restart.read_bytes()
    restart.write_bytes(complete[: min(int(fraction * len(complete)), len(complete) - 1)])  # 1.0: one byte short
    status, out, log = run_to_file(tmp_path, READ_RESTART, np=np_ranks, file=restart)
    assert status != 0
    pattern = rf"ERROR: Restart file {re.escape(str(restart))} is truncated or corrupt \(reading its [a-z ]+ section\)"
    assert re.search(pattern, out) and re.search(pattern, log), out[-2000:]
    assert f"read {restart}" not in out


def test_complete_restart_file_reads_as_before(tmp_path):
    status, out, _ = run_to_file(tmp_path, WRITE_RESTART)
    assert status == 0
    status, out, _ = run_to_file(tmp_path, READ_RESTART, np=2, file=tmp_path / "two_atoms.restart")
    assert status == 0, out
    assert "2 atoms" in out and f"read {tmp_path / 'two_atoms.restart'}" in out
