"""Readers of LIGGGHTS dump custom (text) and dump custom/vtk (legacy VTK) files."""

import shutil
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from postprocess.readers import (
    DumpFileError,
    DumpFormatError,
    read_frames,
    read_text_dump,
    read_vtk_dump,
    step_from_file_name,
)
from postprocess.writers import write_text_dump

FIXTURES = Path(__file__).parent / "fixtures"
# Written by this project's LIGGGHTS build (Tutorials_public/superquadric, angle = 0.5):
# atom 1 has "quat 1 0 0 0.5", atom 2 "quat 1 0 0 -0.5" (axis x, degrees).
LIGGGHTS_START = FIXTURES / "dump10000.superq.vtk"
LIGGGHTS_LATER = FIXTURES / "dump99000.superq.vtk"


def test_text_columns_come_from_the_atoms_line():
    (frame,) = read_text_dump(FIXTURES / "same_frame.txt")
    assert frame.step == 1500
    assert list(frame.atoms.columns[:5]) == ["id", "type", "x", "y", "z"]
    assert {"omegax", "quat4", "blockiness2", "fz"} <= set(frame.atoms.columns)
    np.testing.assert_array_equal(frame.box, [[-0.05, 0.05], [-0.05, 0.05], [0.0, 0.1]])


def test_rows_are_sorted_by_id_with_their_values():
    (frame,) = read_text_dump(FIXTURES / "same_frame.txt")
    assert frame.atoms["id"].tolist() == [1, 2, 3, 4]
    # id 3 is the first row of the file.
    row = frame.atoms.set_index("id").loc[3]
    assert (row["x"], row["vz"], row["omegax"]) == (0.0125, -0.2, 1.5)
    assert frame.atoms["id"].dtype == np.int64 and frame.atoms["fx"].dtype == np.float64


def test_two_frames_in_one_file_are_sorted_by_step():
    frames = read_frames([FIXTURES / "two_frames.txt"])
    assert [frame.step for frame in frames] == [1000, 2000]
    np.testing.assert_array_equal(frames[0].atoms["z"], [0.02, 0.02, 0.03])
    np.testing.assert_array_equal(frames[1].atoms["vz"], [0.0, 0.0, 0.3])


def test_truncated_dump_names_file_and_line():
    with pytest.raises(ValueError, match=r"truncated\.txt: line 12: expected 5 atom rows, file ends after 3"):
        read_text_dump(FIXTURES / "truncated.txt")


def test_malformed_header_names_line():
    with pytest.raises(ValueError, match=r"malformed_header\.txt: line 4: expected the number of atoms .*'two'"):
        read_text_dump(FIXTURES / "malformed_header.txt")


def test_short_atom_row_names_line():
    with pytest.raises(ValueError, match=r"short_row\.txt: line 11: atom row is missing a value"):
        read_text_dump(FIXTURES / "short_row.txt")


def test_missing_file_raises_an_os_error():
    # Callers that catch OSError for unreadable paths keep working.
    with pytest.raises(OSError, match=r"nowhere\.txt: no such dump file") as raised:
        read_frames([FIXTURES / "nowhere.txt"])
    assert isinstance(raised.value, DumpFileError)


def test_unknown_column_requested_raises():
    with pytest.raises(ValueError, match=r"two_frames\.txt: unknown column\(s\) omegax; available: id type"):
        read_text_dump(FIXTURES / "two_frames.txt", columns=["id", "omegax"])
    with pytest.raises(ValueError, match=r"dump10000\.superq\.vtk: unknown column\(s\) vel"):
        read_vtk_dump(LIGGGHTS_START, columns=["vel"])


def test_requested_columns_are_kept_in_order():
    (frame, _) = read_text_dump(FIXTURES / "two_frames.txt", columns=["z", "id"])
    assert list(frame.atoms.columns) == ["z", "id"]


def test_vtk_and_text_dump_of_same_frame_agree():
    text, vtk = read_frames([FIXTURES / "same_frame.txt", FIXTURES / "dump1500.same_frame.vtk"])
    assert text.step == vtk.step == 1500
    assert sorted(text.atoms.columns) == sorted(vtk.atoms.columns)
    # VTK points are single precision, as LIGGGHTS writes them; the rest is printed with 11 digits.
    pd.testing.assert_frame_equal(vtk.atoms[text.atoms.columns], text.atoms, rtol=1e-6, atol=1e-9)


def test_liggghts_tensor_is_row_major_rotation_matrix():
    frame = read_vtk_dump(LIGGGHTS_START)
    half_angle = np.radians(0.5) / 2
    # Row-major reading gives +0.5 degrees for atom 1; column-major would flip the sign.
    expected = [[np.cos(half_angle), np.sin(half_angle), 0, 0], [np.cos(half_angle), -np.sin(half_angle), 0, 0]]
    np.testing.assert_allclose(frame.array(["quat1", "quat2", "quat3", "quat4"]), expected, atol=1e-10)


def test_liggghts_vtk_vectors_become_suffixed_columns():
    frame = read_vtk_dump(LIGGGHTS_START)
    assert frame.step == 10000
    assert list(frame.atoms.columns[:5]) == ["id", "type", "x", "y", "z"]
    assert {"vx", "fz", "omegay", "angmomz", "tqx", "shapez", "blockiness1"} <= set(frame.atoms.columns)
    np.testing.assert_array_equal(frame.atoms["vz"], [0.1, -0.1])
    np.testing.assert_allclose(frame.atoms["z"], [0.02, 0.08], rtol=1e-7)
    np.testing.assert_array_equal(frame.atoms["shapez"], [0.004, 0.004])
    assert frame.atoms["type"].tolist() == [2, 2]


def test_step_comes_from_the_file_name():
    assert step_from_file_name("post/dump10000.superq.vtk") == 10000
    assert read_vtk_dump(LIGGGHTS_START, step=7).step == 7
    with pytest.raises(ValueError, match="no number in the file name"):
        step_from_file_name("particles.vtk")


def test_truncated_vtk_raises():
    with pytest.raises(ValueError, match=r"dump99000\.truncated\.vtk: truncated or malformed VTK file"):
        read_vtk_dump(FIXTURES / "dump99000.truncated.vtk")


def test_glob_skips_liggghts_bounding_box_files(tmp_path):
    for source in (LIGGGHTS_LATER, LIGGGHTS_START, FIXTURES / "dumpboundingBox_10000.superq.vtk"):
        shutil.copy(source, tmp_path)
    frames = read_frames([str(tmp_path / "dump*.superq.vtk")])
    assert [frame.step for frame in frames] == [10000, 99000]
    with pytest.raises(ValueError, match="not a particle dump"):
        read_vtk_dump(tmp_path / "dumpboundingBox_10000.superq.vtk")


def test_text_writer_round_trip(tmp_path):
    frames = read_frames([FIXTURES / "two_frames.txt"])
    again = read_frames([write_text_dump(tmp_path / "dump.txt", frames)])
    for original, copy in zip(frames, again, strict=True):
        assert copy.step == original.step
        pd.testing.assert_frame_equal(copy.atoms, original.atoms)
        np.testing.assert_array_equal(copy.box, original.box)


def test_vtk_compute_vector_gets_indexed_columns(tmp_path):
    # dump custom/vtk names a compute's 3 columns c_stress[1] .. c_stress[3] as one array "c_stress[1-3]".
    path = tmp_path / "dump20.vtk"
    path.write_text(
        "# vtk DataFile Version 5.1\nGenerated by LIGGGHTS\nASCII\nDATASET POLYDATA\nPOINTS 2 float\n0 0 0 1 1 1\n"
        "VERTICES 3 2\nOFFSETS vtktypeint64\n0 1 2\nCONNECTIVITY vtktypeint64\n0 1\nPOINT_DATA 2\n"
        "FIELD FieldData 2\nid 1 2 int\n2 1\nc_stress[1-3] 3 2 double\n1 2 3 4 5 6\n"
    )
    frame = read_vtk_dump(path)
    assert list(frame.atoms.columns) == ["id", "x", "y", "z", "c_stress[1]", "c_stress[2]", "c_stress[3]"]
    np.testing.assert_array_equal(frame.atoms.iloc[0], [1, 1, 1, 1, 4, 5, 6])


@pytest.mark.parametrize(
    "rows, message",
    [
        (["1 2 0 0 0 7"], r"line 10: atom row has too many values: 6 values for the 5 columns id type x y z"),
        (["1.5 2 0 0 0"], r"column id holds 1\.5, not a whole number"),
        (["1 2 0 0 inf"], r"line 10: atom row holds 'inf' in column z, not a finite number"),
    ],
    ids=["long row", "fractional id", "infinite value"],
)
def test_malformed_atom_rows_raise_format_errors(tmp_path, rows, message):
    path = tmp_path / "dump.txt"
    path.write_text(
        "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS ff ff ff\n0 1\n0 1\n0 1\n"
        "ITEM: ATOMS id type x y z\n" + "\n".join(rows) + "\n"
    )
    with pytest.raises(DumpFormatError, match=message):
        read_text_dump(path)


def test_repeated_column_name_raises(tmp_path):
    path = tmp_path / "dump.txt"
    path.write_text(
        "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS ff ff ff\n0 1\n0 1\n0 1\n"
        "ITEM: ATOMS id x x z\n1 0 0 0\n"
    )
    with pytest.raises(DumpFormatError, match=r"line 9: 'ITEM: ATOMS' names column\(s\) x more than once"):
        read_text_dump(path)


def test_triclinic_box_keeps_the_bounds_and_drops_the_tilt(tmp_path):
    path = tmp_path / "dump.txt"
    path.write_text(
        "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS xy xz yz pp pp pp\n"
        "-1 2 0.5\n-3 4 0\n0 5 0\nITEM: ATOMS id x y z\n1 0 0 0\n"
    )
    (frame,) = read_text_dump(path)
    np.testing.assert_array_equal(frame.box, [[-1, 2], [-3, 4], [0, 5]])


@pytest.mark.parametrize(
    "flags, periodic",
    [("pp pp ff", "xy"), ("ff ff pp", "z"), ("fm ss ff", ""), ("xy xz yz pp pp pp", "xyz"), ("", None)],
)
def test_the_box_bounds_flags_say_which_axes_are_periodic(tmp_path, flags, periodic):
    path = tmp_path / "dump.txt"
    path.write_text(
        f"ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS {flags}\n0 1\n0 1\n0 1\n"
        "ITEM: ATOMS id x y z\n1 0 0 0\n"
    )
    (frame,) = read_text_dump(path)
    assert frame.periodic == periodic
    if periodic is not None:  # written back with them
        (again,) = read_text_dump(write_text_dump(tmp_path / "again.txt", [frame]))
        assert again.periodic == periodic


def test_unknown_box_bounds_flags_are_refused_by_line(tmp_path):
    path = tmp_path / "dump.txt"
    path.write_text(
        "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS periodic\n0 1\n0 1\n0 1\n"
        "ITEM: ATOMS id x y z\n1 0 0 0\n"
    )
    with pytest.raises(DumpFormatError, match=r"line 5: box bounds flags must be three of pp, ff, ss, mm"):
        read_text_dump(path)
