"""Writers for the two dump formats the readers understand, laid out as
LIGGGHTS writes them (used to make test data and synthetic runs)."""

from __future__ import annotations

from collections.abc import Iterable
from pathlib import Path
from typing import Literal

import numpy as np
from scipy.spatial.transform import Rotation
from vtkmodules.util.numpy_support import numpy_to_vtk
from vtkmodules.vtkCommonCore import vtkPoints
from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData
from vtkmodules.vtkIOLegacy import vtkPolyDataWriter

from .readers import INTEGER_COLUMNS, QUATERNION_COLUMNS, Frame

# Per-atom vectors that dump custom/vtk writes as one 3-component array
# (DumpParticle::identify_vectors); e.g. shapex/y/z stay separate.
VECTOR_ARRAYS = ("v", "f", "omega", "angmom", "tq", "mu")


def write_text_dump(path: str | Path, frames: Iterable[Frame]) -> Path:
    """All frames into one ``dump custom`` text file (box: the frame's, else the atoms' extent; boundary
    flags: pp on the frame's periodic axes, ff elsewhere)."""
    path = Path(path)
    with path.open("w") as out:
        for frame in frames:
            atoms = frame.atoms
            box = (
                frame.box
                if frame.box is not None
                else np.column_stack([atoms[["x", "y", "z"]].min(), atoms[["x", "y", "z"]].max()])
            )
            out.write(f"ITEM: TIMESTEP\n{frame.step}\nITEM: NUMBER OF ATOMS\n{len(atoms)}\n")
            flags = " ".join("pp" if axis in (frame.periodic or "") else "ff" for axis in "xyz")
            out.write(f"ITEM: BOX BOUNDS {flags}\n")
            out.writelines(f"{lo:.16g} {hi:.16g}\n" for lo, hi in box)
            out.write(f"ITEM: ATOMS {' '.join(atoms.columns)}\n")
            atoms.to_csv(out, sep=" ", header=False, index=False, float_format="%.16g", lineterminator="\n")
    return path


def _vtk_array(name: str, values: np.ndarray):
    array = numpy_to_vtk(np.ascontiguousarray(values), deep=True)
    array.SetName(name)
    return array


def frame_polydata(frame: Frame, orientation: Literal["TENSOR", "quaternion"] = "TENSOR") -> vtkPolyData:
    """One frame as VTK points in the ``dump custom/vtk`` layout: float points, vertex cells,
    x/y/z-suffixed columns grouped into 3-component arrays (vx vy vz -> v), quat1..4 as the
    row-major rotation matrix ``TENSOR`` (as LIGGGHTS writes it) or as one 4-component array
    ``quaternion`` (w, x, y, z)."""
    atoms = frame.atoms
    poly = vtkPolyData()
    points = vtkPoints()
    points.SetData(_vtk_array("points", atoms[["x", "y", "z"]].to_numpy(np.float32)))
    poly.SetPoints(points)
    vertices = vtkCellArray()
    for index in range(len(atoms)):
        vertices.InsertNextCell(1)
        vertices.InsertCellPoint(index)
    poly.SetVerts(vertices)

    written = {"x", "y", "z"}
    for name in atoms.columns:
        if name in written:
            continue
        vector = [name[:-1] + axis for axis in "xyz"]
        if name in QUATERNION_COLUMNS:
            quaternions = atoms[QUATERNION_COLUMNS].to_numpy(float)
            if orientation == "quaternion":
                array = _vtk_array("quaternion", quaternions)
            else:
                matrices = Rotation.from_quat(quaternions, scalar_first=True).as_matrix()
                array = _vtk_array("TENSOR", matrices.reshape(-1, 9))
            written_now = QUATERNION_COLUMNS
        elif name[:-1] in VECTOR_ARRAYS and name.endswith("x") and set(vector) <= set(atoms.columns):
            array, written_now = _vtk_array(name[:-1], atoms[vector].to_numpy()), vector
        else:
            values = atoms[name].to_numpy()
            array = _vtk_array(name, values.astype(np.int32) if name in INTEGER_COLUMNS else values.astype(float))
            written_now = [name]
        poly.GetPointData().AddArray(array)
        written.update(written_now)
    return poly


def write_vtk_dump(path: str | Path, frame: Frame) -> Path:
    """One frame as a legacy VTK 5.1 ASCII POLYDATA file in the ``dump custom/vtk`` layout
    (:func:`frame_polydata`, orientation as ``TENSOR``)."""
    writer = vtkPolyDataWriter()
    writer.SetFileName(str(path))
    writer.SetInputData(frame_polydata(frame))
    writer.SetFileTypeToASCII()
    writer.SetHeader("written by postprocess.writers")
    writer.Write()
    return Path(path)
