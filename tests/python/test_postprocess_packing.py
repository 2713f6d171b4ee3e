"""Solid volume fraction in a box control volume (Wang & Ji 2019, Fig. 8b)."""

import numpy as np
import pandas as pd
import pytest
from scipy.spatial.transform import Rotation

from postprocess.packing import PackingFraction
from postprocess.readers import Frame

BOX = (0.0, 1.0, 0.0, 1.0, 0.0, 1.0)   # unit cube, so packing = solid volume


def particles(centres, semi_axes=(0.05, 0.05, 0.05), blockiness=(2.0, 2.0), quaternions=None):
    centres = np.atleast_2d(centres)
    table = pd.DataFrame(centres, columns=["x", "y", "z"])
    table[["shapex", "shapey", "shapez"]] = semi_axes
    table[["blockiness1", "blockiness2"]] = blockiness
    quaternions = np.tile([1.0, 0, 0, 0], (len(table), 1)) if quaternions is None else quaternions
    table[["quat1", "quat2", "quat3", "quat4"]] = quaternions
    return Frame(0, table)


def packing(frame, box=BOX):
    return PackingFraction([frame], box).run().results.iloc[0]


def test_particles_fully_inside_count_exactly():
    rng = np.random.default_rng(0)
    centres = rng.uniform(0.3, 0.7, (20, 3))
    frame = particles(centres, (0.02, 0.03, 0.06), quaternions=Rotation.random(20, rng=1).as_quat(scalar_first=True))
    result = packing(frame)
    assert result["whole"] == 20 and result["cut"] == 0
    assert result["packing"] == pytest.approx(20 * 4 / 3 * np.pi * 0.02 * 0.03 * 0.06, rel=1e-13)


def test_particles_outside_count_zero():
    result = packing(particles([[1.2, 0.5, 0.5], [0.5, -0.09, 0.5]]))
    assert result["packing"] == 0.0 and result["cut"] == 0


@pytest.mark.parametrize("height", [-0.04, -0.01, 0.0, 0.02, 0.045])
def test_sphere_cut_by_box_face_matches_cap_volume(height):
    """A sphere of radius r centred at x = h from the face x = 0 has
    π k²(3r - k)/3 inside, k = r + h; the stated accuracy is 1e-3 of a particle volume."""
    r = 0.05
    result = packing(particles([[height, 0.5, 0.5]], (r, r, r)))
    k = r + height
    assert result["cut"] == 1
    assert result["packing"] == pytest.approx(np.pi * k * k * (3 * r - k) / 3, abs=1e-3 * 4 / 3 * np.pi * r**3)


def test_rotated_superquadric_centred_on_a_face_is_half_inside():
    # Central symmetry: any plane through the centre halves the body.
    semi_axes, blockiness = (0.02, 0.04, 0.07), (4.0, 3.0)
    quaternion = Rotation.from_euler("xyz", [30, 50, 70], degrees=True).as_quat(scalar_first=True)
    frame = particles([[0.5, 0.5, 1.0]], semi_axes, blockiness, quaternions=[quaternion])
    inside_all = packing(particles([[0.5, 0.5, 0.5]], semi_axes, blockiness, quaternions=[quaternion]))["packing"]
    assert packing(frame)["packing"] == pytest.approx(inside_all / 2, rel=2e-3)


def test_control_box_smaller_than_bed():
    # Simple cubic lattice of spheres touching each other: φ = π/6 in any box of whole lattice cells,
    # even with every boundary cutting particles in half.
    spacing = 0.1
    grid = np.arange(0.0, 1.0001, spacing)
    centres = np.array(np.meshgrid(grid, grid, grid)).reshape(3, -1).T
    frame = particles(centres, (spacing / 2,) * 3)
    result = packing(frame, box=(0.2, 0.6, 0.2, 0.6, 0.2, 0.6))
    assert result["cut"] > 0
    assert result["packing"] == pytest.approx(np.pi / 6, rel=2e-3)


def test_bad_box_raises():
    with pytest.raises(ValueError, match="lo < hi"):
        PackingFraction([particles([[0.5, 0.5, 0.5]])], (1.0, 0.0, 0.0, 1.0, 0.0, 1.0))
