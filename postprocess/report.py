"""One-shot report of a drum run: Lacey curve, mixing rate, snapshots, energies."""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Sequence

from .energy import KineticEnergy
from .geometry import default_cell_size
from .lacey import LaceyIndex, SpeciesSelection
from .mixing_rate import MixingRateFit
from .plots import plot_cross_sections, plot_energy, plot_lacey
from .readers import Frame


@dataclass(frozen=True)
class RunDescription:
    model: str
    rpm: float
    sigma: float
    wall_time: float   # s of wall-clock time the simulation took
    dt: float          # s per step
    t0: float          # s, start of rotation


def write_demo_report(frames: Sequence[Frame], out: str | Path, run: RunDescription,
                      cell: float | None = None, axis: str = "z",
                      species: SpeciesSelection = SpeciesSelection(), min_per_cell: int = 1) -> dict:
    """Write lacey.csv, snapshots.png, energy.png, lacey.png and summary.json to ``out``.

    The files are written in that order; if the mixing-rate fit fails, the
    ValueError comes after the first three exist (for inspection).
    """
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    cell = default_cell_size(frames[0]) if cell is None else cell

    lacey = LaceyIndex(frames, cell, axis=axis, min_per_cell=min_per_cell, species=species).run().results
    lacey["time"] = lacey["step"] * run.dt
    lacey["revolutions"] = abs(run.rpm) / 60.0 * (lacey["time"] - run.t0)
    lacey[["step", "time", "revolutions", "lacey"]].to_csv(out / "lacey.csv", index=False, float_format="%.10g")

    middle = frames[len(frames) // 2]
    plot_cross_sections([frames[0], middle, frames[-1]], out / "snapshots.png",
                        ["before", "during", "after"], axis=axis, species=species)
    energies = KineticEnergy(frames, dt=run.dt, t0=run.t0).run().results
    plot_energy(energies, out / "energy.png")

    fit = MixingRateFit(lacey["time"], lacey["lacey"], t0=run.t0).run().results
    rotating = lacey["time"] >= run.t0
    plot_lacey(lacey["time"][rotating] - run.t0, lacey["lacey"][rotating], out / "lacey.png", fit=fit, rpm=run.rpm)

    rotating_energies = energies[energies["time"] >= 0.0]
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
        "mixing_rate_per_s": fit.rate,
        "mixing_rate_ci95": list(fit.ci95),
        "i0": fit.i0,
        "i_final": fit.i_final,
        "final_lacey": float(lacey["lacey"].iloc[-1]),
        "mean_translational_energy_J": float(rotating_energies["translational"].mean()),
        "mean_rotational_energy_J": float(rotating_energies["rotational"].mean()),
        "wall_time_s": run.wall_time,
    }
    flat = [x for key, value in summary.items() if key != "model"
            for x in (value if isinstance(value, list) else [value])]
    if not all(math.isfinite(x) for x in flat):
        raise ValueError(f"summary has non-finite values: {summary}")
    (out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    return summary
