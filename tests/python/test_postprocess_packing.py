"""Solid volume fraction in a box control volume (Wang & Ji 2019, Fig. 8b)."""

import warnings

import numpy as np
import pandas as pd
import pytest
from scipy.spatial.transform import Rotation

from postprocess.packing import PackingFraction, initial_packing_fraction, settled_bed_box
from postprocess.readers import Frame

BOX = (0.0, 1.0, 0.0, 1.0, 0.0, 1.0)  # unit cube, so packing = solid volume


def particles(centres, semi_axes=(0.05, 0.05, 0.05), blockiness=(2.0, 2.0), quaternions=None):
    centres = np.atleast_2d(centres)
    table = pd.DataFrame(centres, columns=["x", "y", "z"])
    table[["shapex", "shapey", "shapez"]] = semi_axes
    table[["blockiness1", "blockiness2"]] = blockiness
    quaternions = np.tile([1.0, 0, 0, 0], (len(table), 1)) if quaternions is None else quaternions
    table[["quat1", "quat2", "quat3", "quat4"]] = quaternions
    return Frame(0, table)


def packing(frame, box=BOX):
    return PackingFraction([frame], box, periodic="").run().results.iloc[0]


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


def spheroid_semi_axes(sigma, r_eq=0.002):
    """Equal-volume spheroids of the decks (inputs/lib/shape.in): a = b = r_eq sigma^(-1/3), c = sigma a."""
    a = r_eq * sigma ** (-1 / 3)
    return np.array([a, a, sigma * a])


def periodic_lattice_bed(sigma, cells=6, layers=4, seed=0):
    """Touching spheroids (phi = pi/6) on a lattice of spacing 2 x semi-axis along each body axis, their
    symmetry axis along x, in a box periodic in x and y; shifted at random sideways and wrapped into
    [0, W) as LIGGGHTS keeps them, so that one lattice plane per periodic axis crosses its face."""
    semi_axes = spheroid_semi_axes(sigma)
    spacing = 2 * semi_axes[[2, 1, 0]]  # global x, y, z spacing of the turned body
    width = cells * spacing[:2]
    x, y, z = np.meshgrid(
        *(np.arange(n) * d for n, d in zip((cells, cells, layers), spacing, strict=True)), indexing="ij"
    )
    centres = np.column_stack([x.ravel(), y.ravel(), z.ravel() + semi_axes[0]])
    centres[:, :2] = (centres[:, :2] + np.random.default_rng(seed).uniform(0, spacing[:2])) % width
    turn = Rotation.from_euler("y", 90, degrees=True).as_quat(scalar_first=True)  # body z -> global x
    frame = particles(centres, semi_axes, quaternions=np.tile(turn, (len(centres), 1)))
    frame.box = np.array([[0.0, width[0]], [0.0, width[1]], [0.0, 10 * spacing[2]]])
    box = (0.0, width[0], 0.0, width[1], 0.0, layers * spacing[2])
    return frame, box, 4 / 3 * np.pi * semi_axes.prod() * len(centres)


@pytest.mark.parametrize("sigma", [0.5, 1.0, 3.0])
def test_periodic_bed_counts_the_parts_beyond_the_periodic_faces(sigma):
    """Control box = the whole periodic width x the bed's height: it holds all the solid, N V, exactly
    (= pi/6 here). Stated accuracy 0.5 %; without the periodic images the fraction comes out low."""
    frame, box, solid = periodic_lattice_bed(sigma)
    expected = solid / np.prod(np.diff(np.reshape(box, (3, 2))))
    assert expected == pytest.approx(np.pi / 6, rel=1e-12)
    result = PackingFraction([frame], box, periodic="xy").run().results.iloc[0]
    assert result["packing"] == pytest.approx(expected, rel=5e-3)
    assert result["images"] > 0.2 * len(frame)
    lost = PackingFraction([frame], box, periodic="").run().results.iloc[0]["packing"]
    assert lost < 0.985 * expected  # 3.1 % low: one lattice plane per periodic axis is cut


def test_the_periodic_axes_follow_the_dumps_boundary_flags_by_default():
    frame, box, solid = periodic_lattice_bed(1.0)
    given = PackingFraction([frame], box, periodic="xy").run().results.iloc[0]["packing"]
    frame.periodic = "xy"  # a text dump's 'ITEM: BOX BOUNDS pp pp ff'
    assert PackingFraction([frame], box).run().results.iloc[0]["packing"] == given
    frame.periodic = ""  # 'ff ff ff': a closed box, no images, no warning
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        closed = PackingFraction([frame], box).run().results.iloc[0]["packing"]
    assert closed < 0.985 * given
    assert PackingFraction([frame], box, periodic="xy").run().results.iloc[0]["packing"] == given, "given wins"


def test_a_dump_without_boundary_flags_warns_where_a_periodic_box_would_need_images():
    frame, box, _ = periodic_lattice_bed(1.0)
    frame.periodic = None  # legacy VTK
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        PackingFraction([frame], box).run()
    messages = [str(w.message) for w in caught]
    assert any("does not say which axes are periodic" in m and "control box's x faces" in m for m in messages)
    assert any("control box's y faces" in m for m in messages), "one warning per axis it concerns"
    inner = np.reshape(box, (3, 2)).copy()
    inner[:2] = np.mean(inner[:2], axis=1)[:, None] + [[-0.002, 0.002]]  # well inside the bed sideways
    inner[2] = [0.006, 0.010]
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        PackingFraction([frame], inner.ravel()).run()


def test_periodic_bounds_can_be_given_and_are_checked():
    frame, box, solid = periodic_lattice_bed(1.0, cells=4, layers=2)
    bounds = {"x": tuple(frame.box[0]), "y": tuple(frame.box[1])}
    frame.box = None  # VTK dumps carry no box
    with pytest.raises(ValueError, match="periodic axis x needs the box bounds"):
        PackingFraction([frame], box, periodic="xy").run()
    result = PackingFraction([frame], box, periodic="xy", periodic_bounds=bounds).run().results.iloc[0]
    assert result["packing"] == pytest.approx(solid / np.prod(np.diff(np.reshape(box, (3, 2)))), rel=5e-3)
    with pytest.raises(ValueError, match="distinct letters"):
        PackingFraction([frame], box, periodic="xw")


def drum_lattice_bed(radius=0.05, r=0.001, length=0.01, surface=-0.01):
    """Spheres of radius r on a simple cubic lattice (spacing 2r, phi = pi/6 in the bulk) filling a drum
    about z below the height `surface`, periodic along z over [0, length)."""
    spacing = 2 * r
    grid = np.arange(-radius, radius, spacing) + r
    x, y, z = np.meshgrid(grid, grid, np.arange(0, length, spacing) + r / 2, indexing="ij")
    inside = (np.hypot(x, y) < radius - r) & (y < surface)
    frame = particles(np.column_stack([x[inside], y[inside], z[inside]]), (r, r, r))
    frame.box = np.array([[-radius, radius], [-radius, radius], [0.0, length]])
    return frame, grid


def test_initial_packing_fraction_of_a_settled_drum_bed():
    """C0 of a lattice bed against an independent count: the share of 2e6 random points of the control box
    that lie within r of their nearest lattice site (binomial sd 3.5e-4, i.e. 0.07 %); tolerance 0.5 %."""
    radius, r, length = 0.05, 0.001, 0.01
    frame, grid = drum_lattice_bed(radius, r, length)
    value, box = initial_packing_fraction(frame, radius)
    lo, hi = np.reshape(box, (3, 2)).T
    top = np.quantile(frame.atoms["y"], 0.98) - 2 * r
    assert hi[1] == pytest.approx(top) and (lo[2], hi[2]) == (0.0, length)
    assert np.hypot(lo[0], lo[1]) == pytest.approx(radius - 2 * r)  # lower corners one diameter off the wall
    points = np.random.default_rng(5).uniform(lo, hi, (2_000_000, 3))
    spacing = 2 * r
    nearest = np.round((points - [grid[0], grid[0], r / 2]) / spacing) * spacing + [grid[0], grid[0], r / 2]
    nearest[:, 2] %= length  # periodic along the axis
    offset = points - nearest
    offset[:, 2] = (offset[:, 2] + length / 2) % length - length / 2
    reference = np.mean(np.linalg.norm(offset, axis=1) < r)
    assert value == pytest.approx(reference, rel=5e-3)
    assert value == pytest.approx(np.pi / 6, rel=0.03)


def test_too_shallow_bed_has_no_control_box():
    frame, _ = drum_lattice_bed(surface=-0.046)
    with pytest.raises(ValueError, match="settled bed too shallow"):
        settled_bed_box(frame, 0.05)
