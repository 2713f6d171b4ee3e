"""Shared helpers for tests that drive build/liggghts."""

import os
import subprocess
from pathlib import Path

import pytest

from mk.joblist import mpi_env

REPO = Path(__file__).resolve().parents[1]
# LIGGGHTS_BIN lets a second build (e.g. make liggghts BUILD=build-addon) run the same tests
LIGGGHTS = Path(os.environ.get("LIGGGHTS_BIN", REPO / "build" / "liggghts")).resolve()
DECKS = REPO / "tests" / "decks"


def run_liggghts(deck, cwd, np=1, variables=None, timeout=600):
    """Run a deck with `mpirun -np N build/liggghts`; return the CompletedProcess."""
    if not LIGGGHTS.exists():
        pytest.fail(f"{LIGGGHTS} is missing: run `make liggghts` first")
    cmd = ["mpirun", "-np", str(np), str(LIGGGHTS), "-in", str(deck), "-log", "log.liggghts"]
    for name, value in (variables or {}).items():
        cmd += ["-var", name, str(value)]
    return subprocess.run(
        cmd, cwd=cwd, env=mpi_env(), capture_output=True, text=True, errors="replace", timeout=timeout
    )


@pytest.fixture
def liggghts(tmp_path):
    """Run a deck in the test's temporary directory; fail the test on a non-zero exit."""

    def run(deck, np=1, check=True, **variables):
        proc = run_liggghts(deck, tmp_path, np=np, variables=variables)
        if check and proc.returncode != 0:
            pytest.fail(
                f"{Path(deck).name} (np {np}) exited {proc.returncode}:\n{proc.stdout[-3000:]}\n{proc.stderr[-2000:]}"
            )
        return proc

    return run
