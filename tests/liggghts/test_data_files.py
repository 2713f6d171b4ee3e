"""Superquadric beds through LIGGGHTS data files (patch 0009): a bed of mixed shapes built in Python
(postprocess.datafile) is read by read_data, written by write_data and read back with every per-atom quantity
identical, for stock's atom style and the add-on's; write_data corrupts no memory (valgrind); and a run
continued from the data file follows the one continued from a restart file, digit for digit, while no
contact needs history (a data file holds none)."""

import shutil
import subprocess

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from conftest import DECKS, LIGGGHTS, mpi_env
from postprocess.datafile import Bed, read_bed, write_bed

DECK = DECKS / "in.data_file"
STYLES = ["superquadric", "superquadric/midway"]


def mixed_bed(seed: int = 5) -> Bed:
    """Eight particles far apart (no contact in free flight): spheres, spheroids and blocky shapes, two
    types, random orientations, velocities, spins and angular momenta (world frame)."""
    rng = np.random.default_rng(seed)
    n = 8
    grid = np.array([[x, y, z] for x in (-0.02, 0.02) for y in (-0.02, 0.02) for z in (0.0, 0.03)])
    shapes = np.array([[2, 2, 2], [1.5, 1.5, 3], [2, 1, 1.5], [1, 2.5, 2]] * 2) * 1e-3
    blockiness = np.array([[2, 2], [2, 2], [4, 4], [8, 3]] * 2, dtype=float)
    quaternions = Rotation.random(n, random_state=seed).as_quat(scalar_first=True)
    return Bed(
        box=np.array([[-0.05, 0.05], [-0.05, 0.05], [-0.05, 0.08]]),
        positions=grid + rng.uniform(-1e-3, 1e-3, (n, 3)),
        shapes=shapes,
        blockiness=blockiness,
        quaternions=quaternions,
        density=np.full(n, 1150.0),
        types=np.array([1, 2] * 4),
        velocities=rng.uniform(-0.2, 0.2, (n, 3)),
        omega=rng.uniform(-20, 20, (n, 3)),
        angmom=rng.uniform(-1e-8, 1e-8, (n, 3)),
        ids=np.arange(1, n + 1),
    )


def assert_same_bed(a: Bed, b: Bed) -> None:
    np.testing.assert_array_equal(a.ids, b.ids)
    np.testing.assert_array_equal(a.types, b.types)
    for name in ("positions", "shapes", "blockiness", "quaternions", "density", "velocities", "omega", "angmom"):
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name), err_msg=name)


@pytest.mark.parametrize("style", STYLES)
def test_a_bed_of_mixed_shapes_reads_back_from_write_data_unchanged(liggghts, tmp_path, style):
    bed = mixed_bed()
    write_bed(tmp_path / "bed.data", bed)
    liggghts(DECK, style=style, bed="bed.data", out="first")
    first = read_bed(tmp_path / "first.data")
    assert_same_bed(first, bed)  # 17 significant digits: the arrays come back to the last bit
    liggghts(DECK, style=style, bed="first.data", out="second")
    assert_same_bed(read_bed(tmp_path / "second.data"), first)
    assert (tmp_path / "first.data").read_text().split("Atoms", 1)[1] == (tmp_path / "second.data").read_text().split(
        "Atoms", 1
    )[1]


@pytest.mark.parametrize("style", STYLES)
def test_a_run_continued_from_the_data_file_follows_the_restart_digit_for_digit(liggghts, tmp_path, style):
    write_bed(tmp_path / "bed.data", mixed_bed())
    liggghts(DECK, style=style, bed="bed.data", steps=300, out="mid")
    liggghts(DECK, style=style, bed="mid.data", steps=700, out="from_data")
    liggghts(DECK, style=style, start="restart", bed="mid.restart", steps=700, out="from_restart")
    from_data, from_restart = read_bed(tmp_path / "from_data.data"), read_bed(tmp_path / "from_restart.data")
    assert_same_bed(from_data, from_restart)
    assert np.abs(from_data.positions - read_bed(tmp_path / "mid.data").positions).max() > 1e-4, "they moved"


def test_a_data_file_of_the_old_layout_is_refused_with_the_columns_it_needs(liggghts, tmp_path):
    (tmp_path / "old.data").write_text(
        "old layout\n\n1 atoms\n2 atom types\n\n-0.05 0.05 xlo xhi\n-0.05 0.05 ylo yhi\n-0.05 0.05 zlo zhi\n\n"
        "Atoms\n\n1 1 1150 0.002 0.002 0.002 2 2 0 0 0\n"
    )
    proc = liggghts(DECK, check=False, bed="old.data")
    assert proc.returncode != 0
    assert "a line of the Atoms section has 11 words, atom_style superquadric needs 15 (18 with image flags)" in (
        proc.stdout
    )


@pytest.mark.skipif(shutil.which("valgrind") is None, reason="valgrind is not installed")
def test_write_data_corrupts_no_memory_under_valgrind(tmp_path):
    write_bed(tmp_path / "bed.data", mixed_bed())
    suppressions = "/usr/share/openmpi/openmpi-valgrind.supp"
    command = ["valgrind", "--error-exitcode=99", "--leak-check=no", "--track-origins=no"]
    command += [f"--suppressions={suppressions}"] if shutil.os.path.exists(suppressions) else []
    command += [str(LIGGGHTS), "-in", str(DECK), "-var", "bed", "bed.data", "-var", "out", "checked", "-log", "none"]
    proc = subprocess.run(command, cwd=tmp_path, env=mpi_env(), capture_output=True, text=True, timeout=900)
    invalid = [line for line in proc.stderr.splitlines() if "Invalid write" in line or "Invalid read" in line]
    assert not invalid, "\n".join(invalid[:5])
    assert proc.returncode == 0, proc.stderr[-3000:]
    assert (tmp_path / "checked.data").exists()
