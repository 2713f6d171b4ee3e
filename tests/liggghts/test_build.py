"""The build: version, MPI consistency, VTK output, and error handling of stock superquadrics."""

import re
import subprocess

import numpy as np
import pytest
import vtk
from scipy.spatial.transform import Rotation
from vtk.util.numpy_support import vtk_to_numpy

from conftest import DECKS, LIGGGHTS, REPO, mpi_env

COLLISION = DECKS / "in.two_particle_collision"


def test_binary_reports_version_3_8_0(tmp_path):
    proc = subprocess.run(
        [str(LIGGGHTS), "-log", "none"], input="", capture_output=True, text=True, cwd=tmp_path, timeout=60
    )
    assert proc.returncode == 0, proc.stderr
    assert re.search(r"LIGGGHTS \(Version LIGGGHTS-PUBLIC 3\.8\.0\b", proc.stdout), proc.stdout


def trajectory(liggghts, tmp_path, np_ranks, **variables):
    out = tmp_path / f"trajectory_np{np_ranks}.txt"
    proc = liggghts(COLLISION, np=np_ranks, out=out, **variables)
    assert f"{np_ranks} by 1 by 1 MPI processor grid" in proc.stdout
    data = np.loadtxt(out, skiprows=1)
    assert data.shape == (40, 11)
    return data


def test_collision_across_ranks_matches_serial(liggghts, tmp_path):
    """Point-symmetric oblique collision of tilted ellipsoids: the contact happens
    across the x = 0 rank boundary with np 2; the trajectory equals serial."""
    serial = trajectory(liggghts, tmp_path, 1)
    parallel = trajectory(liggghts, tmp_path, 2)
    vx1 = serial[-1, 5]
    assert abs(vx1 - 0.5) > 0.1, "the particles must actually collide"
    assert np.any(np.abs(serial[:, 9]) > 1.0), "an oblique contact must spin the particles"
    scale = np.maximum(np.abs(serial), 1e-12)
    assert np.max(np.abs(parallel - serial) / scale) <= 1e-10


def test_asymmetric_collision_across_ranks_agrees_to_solver_tolerance(liggghts, tmp_path):
    """Stock solves a cross-rank contact twice (i-j on one rank, j-i on the other,
    newton off) and its contact-point Newton is not symmetric in i and j, so an
    asymmetric pair agrees with serial only to the solver tolerance (~1e-7 here)."""
    variables = dict(axis2=1, angle2=-40)
    serial = trajectory(liggghts, tmp_path, 1, **variables)
    parallel = trajectory(liggghts, tmp_path, 2, **variables)
    velocities = slice(5, 9)
    scale = np.max(np.abs(serial[:, velocities]))
    assert np.max(np.abs(parallel[:, velocities] - serial[:, velocities])) / scale < 1e-5


def test_vtk_dump_reads_back_shape_and_orientation(liggghts, tmp_path):
    liggghts(DECKS / "in.vtk_dump")
    reader = vtk.vtkGenericDataObjectReader()
    reader.SetFileName(str(tmp_path / "dump0.superq.vtk"))
    reader.Update()
    poly = reader.GetOutput()
    assert poly.GetNumberOfPoints() == 3
    data = poly.GetPointData()
    field = {data.GetArrayName(k): vtk_to_numpy(data.GetArray(k)) for k in range(data.GetNumberOfArrays())}
    order = np.argsort(field["id"])

    def col(name):
        return field[name][order]

    np.testing.assert_allclose(vtk_to_numpy(poly.GetPoints().GetData())[order, 0], [-0.02, 0.0, 0.02], atol=1e-9)
    np.testing.assert_allclose(col("shapex"), [0.001, 0.002, 0.003])
    np.testing.assert_allclose(col("shapey"), [0.002, 0.002, 0.001])
    np.testing.assert_allclose(col("shapez"), [0.003, 0.002, 0.002])
    np.testing.assert_allclose(col("blockiness1"), [2, 4, 2.5])
    np.testing.assert_allclose(col("blockiness2"), [2, 3, 6])
    np.testing.assert_allclose(col("v")[:, 0], [0, 0, 0.25])
    np.testing.assert_allclose(col("omega")[:, 2], [0, 0, 3])
    # mass = density * superquadric volume; for the ellipsoid it is 4/3 pi abc rho
    assert col("mass")[0] == pytest.approx(1000 * 4 / 3 * np.pi * 0.001 * 0.002 * 0.003, rel=1e-9)
    # the quaternion arrives as its 3x3 rotation matrix, row-major, in an array named TENSOR
    rotations = Rotation.from_rotvec([[0, 0, np.pi / 2], [0, 0, 0], 2 * np.pi / 3 * np.ones(3) / np.sqrt(3)])
    np.testing.assert_allclose(col("TENSOR").reshape(3, 3, 3), rotations.as_matrix(), atol=1e-6)


@pytest.mark.parametrize("np_ranks", [1, 2])
def test_blockiness_below_two_is_a_clear_error(tmp_path, np_ranks):
    proc = subprocess.run(
        [
            "mpirun",
            "-np",
            str(np_ranks),
            str(LIGGGHTS),
            "-in",
            str(COLLISION),
            "-log",
            "none",
            "-var",
            "blockiness1",
            "1.5",
        ],
        cwd=tmp_path,
        env=mpi_env(),
        capture_output=True,
        text=True,
        errors="replace",
        timeout=120,
    )
    assert proc.returncode != 0
    assert "Invalid blockiness (<2) in set command" in proc.stdout + proc.stderr


TARBALL = REPO / "build" / "download" / "liggghts_3.8.0+repack1.orig.tar.xz"


def test_apply_sh_applies_the_series_once_and_refuses_a_patch_changed_since(tmp_path):
    # A later patch of the series (0010) changes lines an earlier one (0003) added, so that the earlier one
    # no longer reverse-applies: the second run must still find every patch in place, by its record.
    if not TARBALL.exists():
        pytest.fail(f"{TARBALL} is missing: run `make liggghts` first")
    subprocess.run(["tar", "xJf", str(TARBALL), "-C", str(tmp_path)], check=True)
    root = tmp_path / "LIGGGHTS-PUBLIC-3.8.0"
    series = sorted(path.name for path in (REPO / "liggghts_src_patch" / "patches").glob("*.patch"))

    def apply(script=REPO / "liggghts_src_patch" / "apply.sh"):
        return subprocess.run(["sh", str(script), str(root)], capture_output=True, text=True, timeout=300)

    first, second = apply(), apply()
    assert first.returncode == 0 and second.returncode == 0, first.stderr + second.stderr
    assert [line.split()[1].rstrip(":") for line in first.stdout.splitlines() if line.endswith(": applied")] == series
    assert second.stdout.count(": already applied") == len(series)

    copy = tmp_path / "liggghts_src_patch"
    subprocess.run(["cp", "-r", str(REPO / "liggghts_src_patch"), str(copy)], check=True)
    changed = copy / "patches" / series[-1]
    changed.write_text("Reason: a changed text.\n" + changed.read_text())
    refused = apply(copy / "apply.sh")
    assert refused.returncode == 1
    assert f"apply.sh: ERROR: patch {series[-1]} changed since it was applied to {root}" in refused.stderr
