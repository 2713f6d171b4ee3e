"""Postprocessing of LIGGGHTS rotating-drum dumps (Wang & Ji 2019 analyses).

Readers turn dump files into :class:`Frame` objects; analyses take frames,
``run()``, and leave their output in ``results``::

    from postprocess import read_frames, LaceyIndex
    frames = read_frames(["post/dump*.superq.vtk"])
    table = LaceyIndex(frames, cell=0.01).run().results

The command line is ``sqdrum-post`` (installed by ``make deps``) or ``python -m postprocess``.
"""

# the package version (pyproject.toml reads it from here)
__version__ = "0.1.0"

from .energy import KineticEnergy, mean_over_window, steady_energy_means, steady_window
from .lacey import LaceyIndex, SpeciesSelection, lacey_index, lacey_versus_cell_size
from .mixing_rate import MixingRate, MixingRateFit, mixing_rate_summary, time_to_level
from .packing import PackingFraction, initial_packing_fraction, settled_bed_box
from .paraview import write_collection
from .readers import Frame, read_frames, read_text_dump, read_vtk_dump
from .repose import ReposeAngle, mean_ci95
from .velocity import VelocityField, sliding_layer, wall_slip

__all__ = [
    "__version__",
    "Frame",
    "read_frames",
    "read_text_dump",
    "read_vtk_dump",
    "LaceyIndex",
    "SpeciesSelection",
    "lacey_index",
    "lacey_versus_cell_size",
    "MixingRate",
    "MixingRateFit",
    "mixing_rate_summary",
    "time_to_level",
    "KineticEnergy",
    "mean_over_window",
    "steady_energy_means",
    "steady_window",
    "VelocityField",
    "sliding_layer",
    "wall_slip",
    "PackingFraction",
    "initial_packing_fraction",
    "settled_bed_box",
    "ReposeAngle",
    "mean_ci95",
    "write_collection",
]
