"""Translational and rotational kinetic energy of the particle system
(Wang & Ji 2019, Figs. 10-11).

    E_t = Σ ½ m |v|²
    E_r = Σ ½ ωᵀ I ω = Σ ½ Σ_k I_k (Rᵀω)_k²

ω in LIGGGHTS dumps is in the global frame; Rᵀ (R from the quaternion,
body -> global) takes it to the body frame where the inertia tensor is
diagonal with the superquadric principal moments I_k
(:func:`geometry.principal_inertia`, valid for any blockiness, scaled to the
dumped mass).

Steady window (:func:`steady_window`): the paper averages the energies over
3-10 s of rotation (Fig. 11: "after 3 s the ellipsoid beds flow steadily").
A run that reaches 10 s uses exactly that; a shorter one (last frame at T s
of rotation) uses the fallback min(3 s, T/2) to T, which skips at least the
first half of the run.  The same window selects the steady frames of the
velocity field and of the wall-slip check.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from typing import Any

import numpy as np
import pandas as pd

from .base import FrameAnalysis
from .geometry import orientations, principal_inertia, require_columns
from .readers import Frame

VELOCITY = ["vx", "vy", "vz"]
PAPER_WINDOW_S = (3.0, 10.0)
ANGULAR_VELOCITY = ["omegax", "omegay", "omegaz"]


def translational_energy(frame: Frame) -> float:
    require_columns(frame, ["mass", *VELOCITY], "the translational kinetic energy")
    return float(0.5 * np.sum(frame.array("mass") * np.sum(frame.array(VELOCITY) ** 2, axis=1)))


def rotational_energy(frame: Frame) -> float:
    require_columns(frame, ANGULAR_VELOCITY, "the rotational kinetic energy")
    body_omega = orientations(frame).inv().apply(frame.array(ANGULAR_VELOCITY))
    return float(0.5 * np.sum(principal_inertia(frame) * body_omega**2))


class KineticEnergy(FrameAnalysis[pd.DataFrame]):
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
    tolerance = 1e-9 * max(abs(end), 1.0)  # step * dt is not exact in binary
    inside = energies[(energies["time"] >= start - tolerance) & (energies["time"] <= end + tolerance)]
    if inside.empty:
        raise ValueError(f"no frame between t = {start} s and t = {end} s")
    return inside[["translational", "rotational", "total"]].mean()


def steady_window(last_time: float, paper: Sequence[float] = PAPER_WINDOW_S) -> tuple[float, float, str]:
    """(start, end, rule) in s of rotation for a run whose last frame is at ``last_time``; rule is
    ``"paper"`` (3-10 s) or ``"fallback"`` (min(3 s, T/2) to T); see the module docstring."""
    if not last_time > 0:
        raise ValueError(f"no frame after the start of rotation (last frame at t = {last_time:g} s)")
    start, end = paper
    if last_time >= end:
        return float(start), float(end), "paper"
    return min(float(start), 0.5 * last_time), float(last_time), "fallback"


def steady_frames(frames: Sequence[Frame], dt: float, t0: float, window: Sequence[float]) -> list[Frame]:
    """Frames with window[0] <= step * dt - t0 <= window[1]."""
    tolerance = 1e-9 * max(abs(window[1]), 1.0)
    chosen = [frame for frame in frames if window[0] - tolerance <= frame.step * dt - t0 <= window[1] + tolerance]
    if not chosen:
        raise ValueError(f"no frame between t = {window[0]:g} s and t = {window[1]:g} s of rotation")
    return chosen


def steady_energy_means(energies: pd.DataFrame, window: Sequence[float] | None = None) -> dict[str, Any]:
    """Mean energies over :func:`steady_window`, or over ``window`` (start, end in s of rotation; rule
    ``"given"``), which the run must reach, with the window and its rule (summary keys)."""
    if "time" not in energies.columns:
        raise ValueError("energies have no time column (give dt)")
    last = float(energies["time"].max())
    if window is None:
        start, end, rule = steady_window(last)
    else:
        start, end, rule = float(window[0]), float(window[1]), "given"
        if not 0 <= start < end or last < end - 1e-9 * max(end, 1.0):
            raise ValueError(f"steady window {start:g}-{end:g} s: the run's last frame is at {last:g} s of rotation")
    means = mean_over_window(energies, start, end)
    return {
        "mean_translational_energy_J": float(means["translational"]),
        "mean_rotational_energy_J": float(means["rotational"]),
        "energy_window_s": [start, end],
        "energy_window_rule": rule,
    }
