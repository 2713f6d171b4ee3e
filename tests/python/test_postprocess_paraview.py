"""`paraview` command: a .pvd collection of the dumps with each frame's simulated time, and superquadric
glyphs that VTK's tensor glyph (ParaView's Tensor Glyph filter) draws from the written arrays."""

import json
import shutil
import xml.etree.ElementTree as ElementTree
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from scipy.spatial.transform import Rotation
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkFiltersCore import vtkTensorGlyph
from vtkmodules.vtkFiltersSources import vtkSuperquadricSource
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader

from postprocess.__main__ import main
from postprocess.readers import Frame, read_frames
from postprocess.writers import write_text_dump

FIXTURES = Path(__file__).parent / "fixtures"
VTK_DUMPS = ["dump10000.superq.vtk", "dump99000.superq.vtk"]


def copy_dumps(folder: Path, names=VTK_DUMPS, dt: float | None = None) -> list[Path]:
    folder.mkdir(parents=True, exist_ok=True)
    for name in names:
        shutil.copy(FIXTURES / name, folder / name)
    if dt is not None:  # as inputs/lib/run_info.in writes it
        (folder / "run_info.json").write_text(json.dumps(dict(schema=1, dt=dt, rpm=40, sigma=1.5, model="addon")))
    return [folder / name for name in names]


def read_pvd(path: Path) -> list[tuple[float, Path]]:
    root = ElementTree.parse(path).getroot()
    assert root.tag == "VTKFile" and root.get("type") == "Collection"
    return [(float(entry.get("timestep")), path.parent / entry.get("file")) for entry in root.iter("DataSet")]


def read_vtp(path: Path):
    reader = vtkXMLPolyDataReader()
    reader.SetFileName(str(path))
    reader.Update()
    return reader.GetOutput()


def point_arrays(poly) -> dict[str, np.ndarray]:
    data = poly.GetPointData()
    return {data.GetArrayName(k): vtk_to_numpy(data.GetArray(k)) for k in range(data.GetNumberOfArrays())}


def test_collection_lists_every_vtk_dump_at_step_times_dt_from_run_info(tmp_path, capsys):
    dumps = copy_dumps(tmp_path / "run", dt=2e-5)
    out = tmp_path / "view" / "drum.pvd"
    assert main(["paraview", str(tmp_path / "run" / "dump*.vtk"), "-o", str(out)]) == 0
    entries = read_pvd(out)
    # steps 10000 and 99000 from the file names, dt 2e-5 s
    assert [time for time, _ in entries] == pytest.approx([0.2, 1.98], rel=1e-12)
    for (_, path), dump in zip(entries, dumps, strict=True):
        assert path.parent == tmp_path / "view" / "drum" and path.suffix == ".vtp"
        poly, frame = read_vtp(path), read_frames([dump])[0]
        assert poly.GetNumberOfPoints() == len(frame) == 2
        np.testing.assert_allclose(vtk_to_numpy(poly.GetPoints().GetData()), frame.array(["x", "y", "z"]))
        arrays = point_arrays(poly)
        np.testing.assert_array_equal(arrays["id"], frame.atoms["id"])
        np.testing.assert_allclose(arrays["v"], frame.array(["vx", "vy", "vz"]))
        np.testing.assert_allclose(arrays["quaternion"], frame.array(["quat1", "quat2", "quat3", "quat4"]))
        np.testing.assert_allclose(arrays["shapez"], [0.004, 0.004])
    assert "wrote" in capsys.readouterr().out


def test_dt_option_wins_over_run_info(tmp_path, capsys):
    copy_dumps(tmp_path, dt=2e-5)
    out = tmp_path / "drum.pvd"
    assert main(["paraview", *map(str, tmp_path.glob("dump*.vtk")), "-o", str(out), "--dt", "1e-5"]) == 0
    assert [time for time, _ in read_pvd(out)] == pytest.approx([0.1, 0.99], rel=1e-12)
    assert "(dt 1e-05 s, given)" in capsys.readouterr().out


def test_text_dumps_with_several_frames_become_one_file_per_frame(tmp_path, capsys):
    shutil.copy(FIXTURES / "two_frames.txt", tmp_path / "dump.txt")
    out = tmp_path / "text.pvd"
    assert main(["paraview", str(tmp_path / "dump.txt"), "-o", str(out), "--dt", "0.001"]) == 0
    # points without shape columns: no glyph tensor, and a note saying why
    assert "no superquadric_axes (" in capsys.readouterr().err
    frames = read_frames([tmp_path / "dump.txt"])
    entries = read_pvd(out)
    assert [time for time, _ in entries] == pytest.approx([frame.step * 0.001 for frame in frames])
    assert len({path for _, path in entries}) == len(frames) == 2
    for (_, path), frame in zip(entries, frames, strict=True):
        assert read_vtp(path).GetNumberOfPoints() == len(frame)


@pytest.mark.parametrize(
    "run_info, message",
    [
        (None, "time step of the frames is unknown: give --dt"),
        ('{"schema": 1, "rpm": 40}', "run_info.json: no 'dt'"),
        ('{"schema": 1, "dt": "fast"}', "run_info.json: dt must be a positive number, got 'fast'"),
        ('{"schema": 1, "dt": -1e-5}', "dt must be a positive number, got -1e-05"),
        ("dt 1e-5", "run_info.json: not JSON"),
        ('{"dt": 1e-5}', "run_info.json: schema None, this reader knows 1"),
    ],
)
def test_unknown_time_step_is_refused_by_name(tmp_path, capsys, run_info, message):
    copy_dumps(tmp_path)
    if run_info is not None:
        (tmp_path / "run_info.json").write_text(run_info)
    with pytest.raises(SystemExit) as stop:
        main(["paraview", str(tmp_path / "dump10000.superq.vtk"), "-o", str(tmp_path / "out.pvd")])
    assert stop.value.code == 2
    assert message in capsys.readouterr().err
    assert not (tmp_path / "out.pvd").exists()


@pytest.mark.parametrize(
    "arguments, message",
    [
        (["-o", "view.vtp"], "view.vtp: the collection's name must end in .pvd"),
        (["-o", "view.pvd", "--dt", "0"], "argument --dt: must be positive, got 0"),
    ],
)
def test_bad_options_are_usage_errors(tmp_path, capsys, arguments, message):
    dumps = copy_dumps(tmp_path, dt=1e-5)
    with pytest.raises(SystemExit) as stop:
        main(["paraview", str(dumps[0]), *arguments])
    assert stop.value.code == 2
    assert message in capsys.readouterr().err


def test_runs_with_different_time_steps_or_the_same_step_twice_are_refused(tmp_path, capsys):
    first = copy_dumps(tmp_path / "a", VTK_DUMPS[:1], dt=1e-5)
    second = copy_dumps(tmp_path / "b", VTK_DUMPS[1:], dt=2e-5)
    with pytest.raises(SystemExit):
        main(["paraview", str(first[0]), str(second[0]), "-o", str(tmp_path / "out.pvd")])
    assert "do not record one time step" in capsys.readouterr().err
    again = copy_dumps(tmp_path / "c", VTK_DUMPS[:1], dt=1e-5)
    with pytest.raises(SystemExit):
        main(["paraview", str(first[0]), str(again[0]), "-o", str(tmp_path / "out.pvd")])
    assert "step 10000 is in both" in capsys.readouterr().err


def liggghts_inside(body_points: np.ndarray, semi_axes, n1: float, n2: float) -> np.ndarray:
    """LIGGGHTS' superquadric function (|x/a|^n2 + |y/b|^n2)^(n1/n2) + |z/c|^n1, 1 on the surface."""
    x, y, z = np.abs(body_points / semi_axes).T
    return (x**n2 + y**n2) ** (n1 / n2) + z**n1


@pytest.mark.parametrize("n1, n2", [(2.0, 2.0), (8.0, 4.0), (3.0, 6.0)])
def test_tensor_glyph_of_the_axes_array_is_the_particle_surface(tmp_path, n1, n2):
    """docs/paraview.md's recipe, with VTK's vtkTensorGlyph and vtkSuperquadricSource (ParaView's Tensor
    Glyph filter): Extract Eigenvalues off, scale factor 1, theta roundness 2/n2, phi roundness 2/n1.
    Every glyph vertex must lie on its particle's surface (body frame), for semi-axes that differ on all
    three axes and orientations far from the identity."""
    semi_axes = np.array([[0.001, 0.002, 0.003], [0.0025, 0.0012, 0.0018]])
    rotation = Rotation.from_euler("zyx", [[30.0, -50.0, 70.0], [-120.0, 20.0, 45.0]], degrees=True)
    centres = np.array([[0.01, -0.02, 0.005], [-0.03, 0.0, 0.02]])
    atoms = pd.DataFrame({"id": [1, 2], "type": [1, 1], "x": centres[:, 0], "y": centres[:, 1], "z": centres[:, 2]})
    atoms[["shapex", "shapey", "shapez"]] = semi_axes
    atoms[["quat1", "quat2", "quat3", "quat4"]] = rotation.as_quat(scalar_first=True)
    atoms[["blockiness1", "blockiness2"]] = [n1, n2]
    write_text_dump(tmp_path / "dump.txt", [Frame(500, atoms)])
    assert main(["paraview", str(tmp_path / "dump.txt"), "-o", str(tmp_path / "sq.pvd"), "--dt", "1e-5"]) == 0
    (_, vtp), *_ = read_pvd(tmp_path / "sq.pvd")

    source = vtkSuperquadricSource()
    source.SetThetaRoundness(2.0 / n2)
    source.SetPhiRoundness(2.0 / n1)
    source.SetThetaResolution(24)
    source.SetPhiResolution(24)
    source.Update()
    glyph = vtkTensorGlyph()
    glyph.SetInputData(read_vtp(vtp))
    glyph.SetInputArrayToProcess(0, 0, 0, 0, "superquadric_axes")
    glyph.SetSourceConnection(source.GetOutputPort())
    glyph.ExtractEigenvaluesOff()
    glyph.SetScaleFactor(1.0)
    glyph.Update()
    points = vtk_to_numpy(glyph.GetOutput().GetPoints().GetData()).astype(float)
    per_particle = source.GetOutput().GetNumberOfPoints()
    assert len(points) == 2 * per_particle
    for k in range(2):
        body = rotation[k].inv().apply(points[k * per_particle : (k + 1) * per_particle] - centres[k])
        # float32 glyph points: 1e-4 of the size
        np.testing.assert_allclose(liggghts_inside(body, semi_axes[k], n1, n2), 1.0, atol=1e-3)
        # and it spans the particle: the extreme vertices reach each semi-axis
        np.testing.assert_allclose(np.abs(body).max(axis=0), semi_axes[k], rtol=2e-3)
