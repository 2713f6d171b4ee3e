"""ParaView collections of particle dumps (docs/paraview.md).

:func:`write_collection` writes every frame as a VTK XML PolyData file (``.vtp``) and a ``.pvd`` file
listing them with the simulated time of each frame, time = step x dt, so that ParaView's time
controls step through the run in seconds. ParaView's PVD reader opens only VTK XML files, not the
legacy ``.vtk`` files of ``dump custom/vtk``, so every frame, text or VTK dump, is written anew.

Each ``.vtp`` keeps the dump's per-atom columns (:func:`postprocess.writers.frame_polydata`: x/y/z
triples such as ``v`` and ``omega`` as 3-component arrays, the orientation as ``quaternion``
w, x, y, z) and adds ``superquadric_axes``, a 9-component tensor for ParaView's Tensor Glyph filter
(Extract Eigenvalues off, glyph type Superquadric): its columns, as VTK reads them, are the
particle's body x, z and -y axes in the global frame, scaled by the full widths 2a, 2c and 2b. VTK's
superquadric glyph has radius 0.5 and its axis of symmetry along its y axis, so that axis carries
the particle's z (the n1 axis of LIGGGHTS' (|x/a|^n2 + |y/b|^n2)^(n1/n2) + |z/c|^n1 = 1), and the
glyph is the particle when its roundness is theta = 2/n2, phi = 2/n1.
"""

from __future__ import annotations

import itertools
import xml.etree.ElementTree as ElementTree
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from vtkmodules.util.numpy_support import numpy_to_vtk
from vtkmodules.vtkIOXML import vtkXMLPolyDataWriter

from .geometry import orientations, semi_axes_and_blockiness
from .readers import Frame, expand_paths, read_frames
from .run_info import RUN_INFO, beside, positive
from .writers import frame_polydata

AXES_ARRAY = "superquadric_axes"


def recorded_time_steps(dump_paths: Iterable[Path]) -> dict[Path, float | None]:
    """The dt of the run_info.json in each folder of the dumps (None where there is none)."""
    return {path: None if info is None else positive(info, "dt", path) for path, info in beside(dump_paths).items()}


def _recorded_time_step(recorded: dict[Path, float | None]) -> tuple[float, str]:
    """The one dt all the dumps' folders record, and the file it came from."""
    known = {path: value for path, value in recorded.items() if value is not None}
    if not known:
        looked = ", ".join(str(path) for path in recorded)
        raise ValueError(f"the time step of the frames is unknown: give --dt, or keep the run's {RUN_INFO} ({looked})")
    if len(known) < len(recorded) or len(set(known.values())) > 1:
        found = ", ".join(f"{path}: {'none' if value is None else f'{value:g} s'}" for path, value in recorded.items())
        raise ValueError(f"the dumps' runs do not record one time step ({found}); give --dt or one run's dumps")
    path, value = next(iter(known.items()))
    return value, str(path)


def superquadric_axes(frame: Frame) -> np.ndarray:
    """(n, 9) tensors for VTK's tensor glyph: columns 2a x_body, 2c z_body, -2b y_body (module docstring),
    flattened in VTK's order, component i + 3 j = row i of column j."""
    semi_axes, _ = semi_axes_and_blockiness(frame)
    body_axes = orientations(frame).as_matrix()  # columns: the body axes in the global frame
    columns = np.stack(
        [
            2.0 * semi_axes[:, 0, None] * body_axes[:, :, 0],
            2.0 * semi_axes[:, 2, None] * body_axes[:, :, 2],
            -2.0 * semi_axes[:, 1, None] * body_axes[:, :, 1],
        ],
        axis=1,
    )  # (n, column j, row i)
    return columns.reshape(-1, 9)


def write_frame(frame: Frame, path: Path) -> list[str]:
    """One frame as .vtp; returns notes on what could not be written."""
    poly = frame_polydata(frame, orientation="quaternion")
    notes = []
    try:
        axes = numpy_to_vtk(np.ascontiguousarray(superquadric_axes(frame)), deep=True)
        axes.SetName(AXES_ARRAY)
        poly.GetPointData().AddArray(axes)
    except ValueError as err:  # no shape or orientation columns
        notes.append(f"{path.name}: no {AXES_ARRAY} ({err})")
    writer = vtkXMLPolyDataWriter()
    writer.SetFileName(str(path))
    writer.SetInputData(poly)
    if not writer.Write():
        raise OSError(f"{path}: cannot write the VTK file")
    return notes


def _check_distinct_steps(frames: Sequence[Frame]) -> None:
    for earlier, later in itertools.pairwise(frames):
        if earlier.step == later.step:
            raise ValueError(f"step {later.step} is in both {earlier.source} and {later.source}; give one run's dumps")


def write_collection(dumps: Iterable[str | Path], out: str | Path, dt: float | None = None) -> dict[str, Any]:
    """Write ``out`` (a .pvd) and, in the folder named like it without the suffix, one ``.vtp`` per frame
    of ``dumps`` (paths or glob patterns, text or VTK). ``dt``: s per step, by default the one that the
    run_info.json beside the dumps records. Returns pvd, frames, dt, dt_source (the run_info.json or
    "given"), times (s) and notes (arrays that could not be written)."""
    out = Path(out)
    if out.suffix != ".pvd":
        raise ValueError(f"{out}: the collection's name must end in .pvd")
    paths = expand_paths(dumps)
    frames = read_frames(paths)
    _check_distinct_steps(frames)
    dt, dt_source = _recorded_time_step(recorded_time_steps(paths)) if dt is None else (dt, "given")

    folder = out.with_suffix("")
    folder.mkdir(parents=True, exist_ok=True)
    root = ElementTree.Element("VTKFile", type="Collection", version="0.1", byte_order="LittleEndian")
    collection = ElementTree.SubElement(root, "Collection")
    notes, times = [], []
    for frame in frames:
        path = folder / f"{folder.name}_{frame.step:010d}.vtp"
        notes += write_frame(frame, path)
        times.append(frame.step * dt)
        ElementTree.SubElement(
            collection,
            "DataSet",
            timestep=f"{times[-1]:.12g}",
            group="",
            part="0",
            file=path.relative_to(out.parent).as_posix(),
        )
    ElementTree.indent(root)
    ElementTree.ElementTree(root).write(out, encoding="utf-8", xml_declaration=True)
    return {"pvd": out, "frames": len(frames), "dt": dt, "dt_source": dt_source, "times": times, "notes": notes}
