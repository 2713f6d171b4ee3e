"""The superquadric glyph recipe of docs/paraview.md as a ParaView Python state: run it with ParaView's own
Python, not the project's venv.

    xvfb-run -a pvpython mk/paraview_scene.py [RUN.pvd] [--png FRAME.png] [--time T] [--state SCENE.pvsm]
                                              [--times TIMES.json]
    paraview --script=mk/paraview_scene.py        (the GUI, on the demo's series)
(Debian's ParaView renders through X: xvfb-run gives it one on a machine without a display.)

It opens the collection that `python -m postprocess paraview` writes, draws every particle as its superquadric
(Tensor Glyph on `superquadric_axes`, one glyph filter per blockiness pair, each with its roundness), colours
them by `type`, and then: renders the frame at time T (default: the last) to a PNG, saves the scene as a
ParaView state file (File > Load State opens it in the GUI), and writes the reader's time steps as JSON.
"""

from __future__ import annotations

import argparse
import json

from paraview import simple

DEMO = "results/demo/paraview/demo.pvd"


def blockiness_pairs(source) -> list[tuple[float, float]]:
    """The distinct (blockiness1, blockiness2) of the particles at the current time (spheres: (2, 2))."""
    from vtkmodules.util.numpy_support import vtk_to_numpy

    from paraview import servermanager

    data = servermanager.Fetch(source)
    block = data.GetBlock(0) if data.IsA("vtkMultiBlockDataSet") else data
    points = block.GetPointData()
    if points.GetArray("blockiness1") is None:
        return [(2.0, 2.0)]
    n1 = vtk_to_numpy(points.GetArray("blockiness1"))
    n2 = vtk_to_numpy(points.GetArray("blockiness2"))
    return sorted({(float(a), float(b)) for a, b in zip(n1, n2, strict=True)})


def glyph_part(source, n1: float, n2: float, several: bool):
    """Tensor Glyph of the particles of blockiness (n1, n2): Theta Roundness 2/n2, Phi Roundness 2/n1."""
    part = source
    if several:  # one roundness per glyph filter: keep only this blockiness
        part = simple.Threshold(Input=source, Scalars=["POINTS", "blockiness1"], LowerThreshold=n1, UpperThreshold=n1)
        part = simple.Threshold(Input=part, Scalars=["POINTS", "blockiness2"], LowerThreshold=n2, UpperThreshold=n2)
    glyphs = simple.TensorGlyph(Input=part, GlyphType="Superquadric")
    glyphs.Tensors = ["POINTS", "superquadric_axes"]
    glyphs.Scalars = ["POINTS", "type"]
    glyphs.ExtractEigenvalues = 0
    glyphs.ColorGlyphs = 1
    glyphs.ScaleFactor = 1.0
    glyphs.GlyphType.Toroidal = 0  # ParaView's superquadric glyph is a torus unless told
    glyphs.GlyphType.ThetaRoundness = 2.0 / n2
    glyphs.GlyphType.PhiRoundness = 2.0 / n1
    glyphs.GlyphType.ThetaResolution = 24
    glyphs.GlyphType.PhiResolution = 24
    return glyphs


def build_scene(pvd: str, time: float | None):
    reader = simple.PVDReader(FileName=pvd)
    times = list(reader.TimestepValues) if reader.TimestepValues else [0.0]
    view = simple.GetActiveViewOrCreate("RenderView")
    view.ViewTime = times[-1] if time is None else time
    reader.UpdatePipeline(view.ViewTime)
    pairs = blockiness_pairs(reader)
    for n1, n2 in pairs:
        display = simple.Show(glyph_part(reader, n1, n2, len(pairs) > 1), view)
        simple.ColorBy(display, ("POINTS", "type"))
    view.ViewSize = [800, 800]
    if hasattr(view, "UseColorPaletteForBackground"):
        view.UseColorPaletteForBackground = 0
    view.Background = [1.0, 1.0, 1.0]
    view.OrientationAxesVisibility = 0
    view.CameraPosition = [0.0, 0.0, 1.0]  # looking down the drum axis (z)
    view.CameraFocalPoint = [0.0, 0.0, 0.0]
    view.CameraViewUp = [0.0, 1.0, 0.0]
    view.ResetCamera()
    return view, times


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("pvd", nargs="?", default=DEMO, help=f"the collection (default {DEMO}, what make demo leaves)")
    parser.add_argument("--png")
    parser.add_argument("--time", type=float)
    parser.add_argument("--state")
    parser.add_argument("--times")
    args = parser.parse_args(argv)
    view, times = build_scene(args.pvd, args.time)
    if args.png:
        simple.SaveScreenshot(args.png, view, ImageResolution=[800, 800])
    if args.state:
        simple.SaveState(args.state)
    if args.times:
        with open(args.times, "w") as out:
            json.dump(times, out)
    print(
        f"paraview_scene: {len(times)} time step(s), t = {times[0]:g} to {times[-1]:g} s, shown at {view.ViewTime:g} s"
    )


if __name__ == "__main__":
    main()
