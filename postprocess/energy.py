"""Translational and rotational kinetic energy of the particle system
(Wang & Ji 2019, Figs. 10-11).

    E_t = Σ ½ m |v|²
    E_r = Σ ½ ωᵀ I ω = Σ ½ Σ_k I_k (Rᵀω)_k²

ω in LIGGGHTS dumps is in the global frame; Rᵀ (R from the quaternion,
body -> global) takes it to the body frame where the inertia tensor is
diagonal with the superquadric principal moments I_k
(:func:`geometry.principal_inertia`, valid for any blockiness, scaled to the
dumped mass).
"""

from __future__ import annotations

from typing import Iterable

import numpy as np
import pandas as pd

from .base import FrameAnalysis
from .geometry import orientations, principal_inertia, require_columns
from .readers import Frame

VELOCITY = ["vx", "vy", "vz"]
ANGULAR_VELOCITY = ["omegax", "omegay", "omegaz"]


def translational_energy(frame: Frame) -> float:
    require_columns(frame, ["mass", *VELOCITY], "the translational kinetic energy")
    return float(0.5 * np.sum(frame.array("mass") * np.sum(frame.array(VELOCITY) ** 2, axis=1)))


def rotational_energy(frame: Frame) -> float:
    require_columns(frame, ANGULAR_VELOCITY, "the rotational kinetic energy")
    body_omega = orientations(frame).inv().apply(frame.array(ANGULAR_VELOCITY))
    return float(0.5 * np.sum(principal_inertia(frame) * body_omega**2))


class KineticEnergy(FrameAnalysis):
    """Energies per frame; ``results``: DataFrame step, [time,] translational, rotational, total.

    ``time = step * dt - t0`` (seconds since the start of rotation) when ``dt`` is given.
    """

    def __init__(self, frames: Iterable[Frame], dt: float | None = None, t0: float = 0.0):
        super().__init__(frames)
        self.dt, self.t0 = dt, t0

    def _single_frame(self, frame: Frame) -> dict:
        row = {"step": frame.step}
        if self.dt is not None:
            row["time"] = frame.step * self.dt - self.t0
        row["translational"] = translational_energy(frame)
        row["rotational"] = rotational_energy(frame)
        row["total"] = row["translational"] + row["rotational"]
        return row


def mean_over_window(energies: pd.DataFrame, start: float, end: float) -> pd.Series:
    """Time-averaged energies for start <= time <= end (the paper averages 3-10 s)."""
    if "time" not in energies.columns:
        raise ValueError("energies have no time column (give dt)")
    inside = energies[(energies["time"] >= start) & (energies["time"] <= end)]
    if inside.empty:
        raise ValueError(f"no frame between t = {start} s and t = {end} s")
    return inside[["translational", "rotational", "total"]].mean()
