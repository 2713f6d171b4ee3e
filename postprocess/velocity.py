"""Cross-section velocity field and its three layers (Wang & Ji 2019, Fig. 9).

The plane perpendicular to the drum axis is binned into square cells; the
in-plane particle velocity is averaged per cell over all particles of all
frames given (a time average; the axial component is ignored).

The paper sees three parts of the bed: a layer next to the drum wall that is
lifted with it, a (nearly) static layer in the middle of the bed, and a
surface layer sliding down the free surface.  Each cell is classified from
its mean velocity u, its centre r (relative to the drum axis) and the wall
speed U = |ω| R, with ω = 2π rpm / 60 and the solid-body velocity
u_sb = ω × r (positive rpm: anticlockwise about +axis, right-hand rule):

1. ``core``       |u| < core_fraction · U                     (slow middle)
2. ``wall``       |u - u_sb| <= wall_tolerance · U            (moves with the wall)
3. ``surface``    u · u_sb < 0  or  |u| > |u_sb| + wall_tolerance · U
                  (flows against the rotation / faster than the wall carries it)
4. ``transition`` anything else (between layers)

Rules are applied in this order, so a slow cell near the axis counts as core
even though solid-body rotation there is slow too.  Layer areas are cell
counts times the cell area.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Iterable, Sequence

import numpy as np
import pandas as pd

from .base import FrameAnalysis
from .geometry import plane_axes, require_columns
from .readers import Frame

LAYERS = ("wall", "core", "surface", "transition")


@dataclass
class VelocityFieldResults:
    cells: pd.DataFrame          # p, q (cell centre), u_p, u_q, speed, samples, layer
    layer_areas: dict            # layer -> area in m²
    plane: tuple[str, str]       # the in-plane coordinate names (p, q)
    cell: float


def solid_body_velocity(p: np.ndarray, q: np.ndarray, omega: float) -> tuple[np.ndarray, np.ndarray]:
    """In-plane ω × r for rotation rate ω about +axis; (p, q) relative to the axis."""
    return -omega * q, omega * p


def classify_layers(p, q, u_p, u_q, omega: float, radius: float,
                    wall_tolerance: float, core_fraction: float) -> np.ndarray:
    """Layer name of each cell (see module docstring); p, q relative to the axis."""
    wall_speed = abs(omega) * radius
    sb_p, sb_q = solid_body_velocity(np.asarray(p), np.asarray(q), omega)
    speed = np.hypot(u_p, u_q)
    is_core = speed < core_fraction * wall_speed
    is_wall = np.hypot(u_p - sb_p, u_q - sb_q) <= wall_tolerance * wall_speed
    is_surface = (u_p * sb_p + u_q * sb_q < 0) | (speed > np.hypot(sb_p, sb_q) + wall_tolerance * wall_speed)
    return np.select([is_core, is_wall, is_surface], ["core", "wall", "surface"], default="transition")


class VelocityField(FrameAnalysis):
    """Time-averaged cross-section velocity field with layer classification.

    ``centre`` is the drum axis position in the plane coordinates (for axis z:
    x, y).  Cells with fewer than ``min_samples`` particle samples are dropped.
    """

    def __init__(self, frames: Iterable[Frame], rpm: float, radius: float, cell: float, axis: str = "z",
                 centre: Sequence[float] = (0.0, 0.0), wall_tolerance: float = 0.2,
                 core_fraction: float = 0.1, min_samples: int = 1):
        super().__init__(frames)
        if not (cell > 0 and radius > 0 and rpm != 0):
            raise ValueError("cell and radius must be positive and rpm non-zero")
        self.plane = plane_axes(axis)
        self.velocity_columns = [f"v{name}" for name in self.plane]
        self.omega = 2.0 * np.pi * rpm / 60.0
        self.radius, self.cell = radius, cell
        self.centre = np.asarray(centre, float)
        self.wall_tolerance, self.core_fraction = wall_tolerance, core_fraction
        self.min_samples = min_samples

    def _single_frame(self, frame: Frame) -> pd.DataFrame:
        require_columns(frame, [*self.plane, *self.velocity_columns], "the velocity field")
        relative = frame.array(list(self.plane)) - self.centre
        index = np.floor(relative / self.cell).astype(np.int64)
        velocity = frame.array(self.velocity_columns)
        return pd.DataFrame({"i": index[:, 0], "j": index[:, 1], "sum_p": velocity[:, 0],
                             "sum_q": velocity[:, 1], "samples": 1})

    def _conclude(self, per_frame: list[pd.DataFrame]) -> VelocityFieldResults:
        sums = pd.concat(per_frame).groupby(["i", "j"], as_index=False).sum()
        sums = sums[sums["samples"] >= self.min_samples]
        p = (sums["i"].to_numpy() + 0.5) * self.cell
        q = (sums["j"].to_numpy() + 0.5) * self.cell
        u_p = sums["sum_p"].to_numpy() / sums["samples"].to_numpy()
        u_q = sums["sum_q"].to_numpy() / sums["samples"].to_numpy()
        layers = classify_layers(p, q, u_p, u_q, self.omega, self.radius,
                                 self.wall_tolerance, self.core_fraction)
        cells = pd.DataFrame({
            "p": p + self.centre[0], "q": q + self.centre[1], "u_p": u_p, "u_q": u_q,
            "speed": np.hypot(u_p, u_q), "samples": sums["samples"].to_numpy(), "layer": layers,
        })
        counts = cells["layer"].value_counts()
        areas = {layer: float(counts.get(layer, 0) * self.cell**2) for layer in LAYERS}
        return VelocityFieldResults(cells, areas, self.plane, self.cell)
