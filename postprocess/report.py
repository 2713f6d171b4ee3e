"""One-shot report of a drum run: Lacey curve, mixing rate, snapshots, energies."""

from __future__ import annotations

import json
import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from .energy import KineticEnergy, steady_energy_means, steady_frames
from .geometry import default_cell_size
from .lacey import LaceyIndex, SpeciesSelection
from .mixing_rate import BOOTSTRAP_SAMPLES, mixing_rate_summary
from .packing import initial_packing_fraction
from .plots import plot_cross_sections, plot_energy, plot_lacey
from .readers import Frame
from .velocity import sliding_layer, wall_slip


@dataclass(frozen=True)
class RunDescription:
    model: str
    rpm: float
    sigma: float
    wall_time: float  # s of wall-clock time the simulation took
    dt: float  # s per step
    t0: float  # s, start of rotation
    drum_radius: float | None = None  # m; enables C0, the wall-slip check and the sliding layer


def _drum_analyses(
    frames: Sequence[Frame], run: RunDescription, axis: str, energy_window, notes: list, out: Path
) -> dict:
    """C0 of the first frame (the settled bed, if taken at or before t0) and, over the steady frames
    (the energy window), the wall-slip ratio and the mid-chord sliding layer (its profile to
    out/sliding_layer.csv); a part that cannot be computed gives None and a note."""
    keys = {"initial_packing_fraction": None, "initial_packing_box_m": None}
    first_time = frames[0].step * run.dt - run.t0
    if first_time > 1e-9 * max(run.dt, 1.0):
        notes.append(f"C0: the first frame is {first_time:g} s after the start of rotation, not the settled bed")
    else:
        try:
            value, box = initial_packing_fraction(frames[0], run.drum_radius, axis)
            keys.update(initial_packing_fraction=value, initial_packing_box_m=box.tolist())
        except ValueError as err:
            notes.append(f"C0: {err}")
    steady = steady_frames(frames, run.dt, run.t0, energy_window)
    keys["steady_frames"] = len(steady)
    try:
        slip = wall_slip(steady, run.rpm, run.drum_radius, axis)
        keys.update(wall_slip_ratio=slip["wall_slip_ratio"], wall_layer_m=slip["wall_layer_m"])
    except ValueError as err:
        notes.append(f"wall slip: {err}")
        keys.update(wall_slip_ratio=None, wall_layer_m=None)
    keys.update(
        surface_speed_m_per_s=None, zero_velocity_depth_m=None, sliding_layer_depth_m=None, sliding_layer_angle_deg=None
    )
    try:
        layer = sliding_layer(steady, run.rpm, run.drum_radius, axis)
    except ValueError as err:
        notes.append(f"sliding layer: {err}")
        return keys
    layer.profile.to_csv(out / "sliding_layer.csv", index=False, float_format="%.8g")
    depths = {f"{threshold:g}": depth for threshold, depth in layer.depths.items()}
    for name, depth in [("zero velocity", layer.zero_velocity_depth), *depths.items()]:
        if math.isnan(depth):
            notes.append(f"sliding layer: the mid-chord profile never reaches the {name} level")
    keys.update(
        surface_speed_m_per_s=layer.surface_speed,
        sliding_layer_angle_deg=layer.angle_deg,
        zero_velocity_depth_m=None if math.isnan(layer.zero_velocity_depth) else layer.zero_velocity_depth,
        sliding_layer_depth_m={f: None if math.isnan(d) else d for f, d in depths.items()},
    )
    return keys


def _finite_or_none(value) -> bool:
    if isinstance(value, dict):
        return all(_finite_or_none(x) for x in value.values())
    if isinstance(value, list):
        return all(_finite_or_none(x) for x in value)
    return value is None or isinstance(value, str) or math.isfinite(value)


def write_demo_report(
    frames: Sequence[Frame],
    out: str | Path,
    run: RunDescription,
    cell: float | None = None,
    axis: str = "z",
    species: SpeciesSelection = SpeciesSelection(),
    min_per_cell: int = 1,
    fit_window: float | None = None,
    bootstrap_samples: int = BOOTSTRAP_SAMPLES,
    steady_window: Sequence[float] | None = None,
) -> dict:
    """Write lacey.csv, snapshots.png, energy.csv, energy.png, lacey.png, sliding_layer.csv (with a drum
    radius) and summary.json to ``out``.

    The files are written in that order; if the mixing-rate fit fails, the
    ValueError comes after the first three exist (for inspection).
    ``fit_window``: s of rotation fitted (default: all). ``steady_window``: (start, end) in s of rotation
    over which the energies, the wall slip and the sliding layer are averaged (default: the paper's
    3-10 s, or its fallback; energy.steady_window).
    """
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    cell = default_cell_size(frames[0]) if cell is None else cell

    lacey = LaceyIndex(frames, cell, axis=axis, min_per_cell=min_per_cell, species=species).run().results
    lacey["time"] = lacey["step"] * run.dt
    lacey["revolutions"] = abs(run.rpm) / 60.0 * (lacey["time"] - run.t0)
    lacey[["step", "time", "revolutions", "lacey"]].to_csv(out / "lacey.csv", index=False, float_format="%.10g")

    middle = frames[len(frames) // 2]
    plot_cross_sections(
        [frames[0], middle, frames[-1]],
        out / "snapshots.png",
        ["before", "during", "after"],
        axis=axis,
        species=species,
        drum_radius=run.drum_radius,
    )
    energies = KineticEnergy(frames, dt=run.dt, t0=run.t0).run().results
    energies.to_csv(out / "energy.csv", index=False, float_format="%.10g")
    plot_energy(energies, out / "energy.png")

    mixing, fit, free_fit = mixing_rate_summary(
        lacey["time"], lacey["lacey"], run.t0, run.rpm, window=fit_window, bootstrap_samples=bootstrap_samples
    )
    notes = mixing.pop("mixing_notes")
    rotating = lacey["time"] >= run.t0
    plot_lacey(
        lacey["time"][rotating] - run.t0,
        lacey["lacey"][rotating],
        out / "lacey.png",
        fit=fit,
        rpm=run.rpm,
        free_fit=free_fit,
    )

    energy_means = steady_energy_means(energies[energies["time"] >= 0.0], steady_window)
    summary = {
        "model": run.model,
        "particles": len(frames[-1]),
        "frames": len(frames),
        "revolutions": float(lacey["revolutions"].iloc[-1]),
        "rpm": run.rpm,
        "sigma": run.sigma,
        "dt": run.dt,
        "t0": run.t0,
        "cell_size_m": cell,
        **mixing,
        "final_lacey": float(lacey["lacey"].iloc[-1]),
        **energy_means,
    }
    if run.drum_radius is not None:
        summary["drum_radius_m"] = run.drum_radius
        summary.update(_drum_analyses(frames, run, axis, energy_means["energy_window_s"], notes, out))
    summary.update(wall_time_s=run.wall_time, notes=notes)
    if not _finite_or_none(summary):
        raise ValueError(f"summary has non-finite values: {summary}")
    (out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    return summary
