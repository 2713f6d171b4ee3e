"""postprocess.datafile: superquadric beds written and read as LIGGGHTS data files."""

from pathlib import Path

import numpy as np
import pytest

from postprocess.datafile import Bed, DataFileError, read_bed, write_bed

FIXTURES = Path(__file__).resolve().parent / "fixtures"


def two_particles(**changes) -> Bed:
    fields = dict(
        box=np.array([[-0.01, 0.01], [-0.01, 0.01], [0.0, 0.02]]),
        positions=np.array([[0.001, 0.0, 0.005], [-0.004, 0.002, 0.011]]),
        shapes=np.array([[0.001, 0.001, 0.002], [0.0015, 0.001, 0.001]]),
        blockiness=np.array([[2.0, 2.0], [4.0, 6.0]]),
        quaternions=np.array([[1.0, 0.0, 0.0, 0.0], [0.5, 0.5, -0.5, 0.5]]),
        density=1150.0,
    )
    fields.update(changes)
    return Bed(**fields)


def test_a_written_bed_reads_back_to_the_last_bit(tmp_path):
    bed = two_particles(
        velocities=np.array([[0.1, -0.2, 1 / 3], [0.0, 0.0, -0.5]]),
        omega=np.array([[1.0, 2.0, 3.0], [0.0, 0.0, 0.0]]),
        angmom=np.array([[1e-9, 2e-9, np.pi * 1e-9], [0.0, 0.0, 0.0]]),
        types=np.array([2, 1]),
        images=np.array([[0, 1, -1], [0, 0, 0]]),
    )
    back = read_bed(write_bed(tmp_path / "bed.data", bed))
    for name in ("box", "positions", "shapes", "blockiness", "quaternions", "velocities", "omega", "angmom"):
        np.testing.assert_array_equal(getattr(back, name), getattr(bed, name), err_msg=name)
    np.testing.assert_array_equal(back.density, [1150.0, 1150.0])
    np.testing.assert_array_equal(back.types, [2, 1])
    np.testing.assert_array_equal(back.images, [[0, 1, -1], [0, 0, 0]])
    text = (tmp_path / "bed.data").read_text()
    assert "2 atoms\n2 atom types\n" in text
    assert read_bed(write_bed(tmp_path / "three.data", two_particles(atom_types=3))).atom_types == 3
    assert "\nAtoms\n\n1 2 1.1500000000000000e+03 " in text


def test_a_bed_without_motion_has_no_velocities_section_and_quaternions_are_normalised(tmp_path):
    bed = two_particles(quaternions=np.array([[2.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 3.0]]))
    path = write_bed(tmp_path / "bed.data", bed)
    assert "Velocities" not in path.read_text()
    back = read_bed(path)
    np.testing.assert_array_equal(back.quaternions, [[1, 0, 0, 0], [0, 0, 0, 1]])
    assert back.velocities is None


def test_the_write_data_file_of_liggghts_is_read(tmp_path):
    # the file LIGGGHTS's write_data (patch 0009) wrote on 2 ranks for a two-type bed of eight particles
    # after 10 steps (tests/decks/in.data_file): its title line, image flags, ids in rank order
    bed = read_bed(FIXTURES / "write_data_superquadric.data")
    assert len(bed) == 8
    np.testing.assert_array_equal(bed.ids, np.arange(1, 9))
    assert bed.images.shape == (8, 3)
    np.testing.assert_allclose(np.linalg.norm(bed.quaternions, axis=1), 1.0, rtol=1e-15)
    assert bed.angmom is not None and np.any(bed.angmom != 0)
    np.testing.assert_array_equal(bed.box[2], [-0.05, 0.08])


@pytest.mark.parametrize(
    "changes, message",
    [
        (
            dict(shapes=np.array([[0.001, 0.0, 0.002], [0.001, 0.001, 0.001]])),
            r"shapes: particle 0 has a semi-axis <= 0",
        ),
        (dict(blockiness=np.array([[2.0, 2.0], [1.5, 2.0]])), r"blockiness: particle 1 has \[1.5, 2.0\]"),
        (dict(quaternions=np.zeros((2, 4))), r"quaternions: particle 0 has the zero quaternion"),
        (dict(positions=np.array([[0.0, 0.0, 0.005], [0.0, 0.0, 0.5]])), r"positions: particle 1 .* outside the box"),
        (dict(positions=np.array([[0.0, np.nan, 0.005], [0.0, 0.0, 0.01]])), r"positions: particle 0 has a non-finite"),
        (dict(density=np.array([1150.0, -1.0])), r"density: particle 1 has a density <= 0"),
        (dict(shapes=np.ones((3, 3))), r"shapes: shape \(3, 3\), expected \(2, 3\)"),
        (dict(ids=np.array([4, 4])), r"ids: every particle needs its own id"),
        (dict(types=np.array([1, 3]), atom_types=2), r"atom_types: 2 is fewer than the largest type, 3"),
        (dict(omega=np.ones((2, 3))), r"angmom: particle 0 has an omega but no angular momentum"),
        (dict(box=np.array([[0.01, -0.01], [-0.01, 0.01], [0.0, 0.02]])), r"box: each axis needs lo < hi"),
    ],
)
def test_a_bed_liggghts_would_refuse_is_refused_by_name(tmp_path, changes, message):
    with pytest.raises(DataFileError, match=message):
        write_bed(tmp_path / "bed.data", two_particles(**changes))
    assert not (tmp_path / "bed.data").exists()


def test_a_file_of_the_old_column_layout_is_refused_with_the_columns_it_needs(tmp_path):
    path = tmp_path / "old.data"
    path.write_text(
        "title\n\n1 atoms\n\n0 1 xlo xhi\n0 1 ylo yhi\n0 1 zlo zhi\n\nAtoms\n\n1 1 1150 1 1 1 2 2 0.5 0.5 0.5\n"
    )
    with pytest.raises(DataFileError, match=r"Atoms section has 11 columns, expected 15 \(id type density"):
        read_bed(path)
