"""PNG figures of the analyses.

Figures are built with matplotlib's object-oriented API (``Figure``, no
pyplot), so they render through the Agg canvas without a display and without
switching any global backend.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np
import pandas as pd
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.collections import EllipseCollection, PatchCollection
from matplotlib.figure import Figure
from matplotlib.patches import Circle, Patch, Rectangle

from .geometry import ellipsoid_sections, plane_axes
from .lacey import SpeciesSelection
from .mixing_rate import MixingRate, erf_mixing_curve
from .readers import Frame
from .velocity import LAYERS, VelocityFieldResults

SPECIES_COLOURS = ("tab:red", "tab:blue")
OTHER_COLOUR = "0.6"  # particles outside the two species
LAYER_COLOURS = {"flowing": "tab:orange", "static": "tab:gray", "sliding": "tab:cyan", "transition": "white"}


def _figure(panels: int = 1, size: tuple[float, float] = (5.5, 4)):
    fig = Figure(figsize=(size[0] * panels, size[1]), layout="constrained")
    FigureCanvasAgg(fig)
    return fig, fig.subplots(1, panels, squeeze=False)[0]


def _save(fig: Figure, path: str | Path) -> Path:
    path = Path(path)
    fig.savefig(path, dpi=120)
    return path


def plot_lacey(
    time: np.ndarray,
    lacey: np.ndarray,
    path: str | Path,
    fit: MixingRate | None = None,
    rpm: float | None = None,
    free_fit: MixingRate | None = None,
) -> Path:
    """Lacey index against time since the start of rotation and, with ``rpm``, against revolutions;
    ``fit`` (the paper's I0 = 0, If = 1) solid, ``free_fit`` (I0, If fitted) dashed."""
    panels = 2 if rpm else 1
    fig, axes = _figure(panels)
    smooth_time = np.linspace(0.0, max(float(np.max(time)), 0.0), 200)
    scales = [(1.0, "time since start of rotation (s)")]
    if rpm:
        scales.append((abs(rpm) / 60.0, "revolutions"))
    for ax, (scale, label) in zip(axes, scales, strict=True):
        ax.plot(np.asarray(time) * scale, lacey, "o", ms=4, label="DEM")
        for curve, style, name in ((fit, "-", "erf fit"), (free_fit, "--", "free $I_0$, $I_f$")):
            if curve is not None:
                ax.plot(
                    smooth_time * scale,
                    erf_mixing_curve(smooth_time, curve.i0, curve.i_final, curve.rate),
                    style,
                    label=f"{name}, $R_m$ = {curve.rate:.3g} 1/s",
                )
        ax.set_xlabel(label)
        ax.set_ylabel("Lacey index M")
        ax.set_ylim(bottom=min(0.0, float(np.min(lacey))))
        ax.legend(loc="lower right")
    return _save(fig, path)


def plot_parameter_study(
    table: pd.DataFrame,
    x: str,
    y: str,
    path: str | Path,
    lower: str | None = None,
    upper: str | None = None,
    group: str | None = None,
) -> Path:
    """``y`` against ``x`` (e.g. mixing rate vs rpm, fill level or sigma; packing vs sigma),
    with error bars from the ``lower``/``upper`` columns, one line per ``group`` value."""
    fig, (ax,) = _figure()
    groups = table.groupby(group) if group else [(None, table)]
    for name, rows in groups:
        rows = rows.sort_values(x)
        errors = None
        if lower and upper:
            errors = np.vstack([rows[y] - rows[lower], rows[upper] - rows[y]])
        ax.errorbar(
            rows[x], rows[y], yerr=errors, marker="o", capsize=3, label=None if name is None else f"{group} = {name}"
        )
    ax.set_xlabel(x)
    ax.set_ylabel(y)
    if group:
        ax.legend()
    return _save(fig, path)


def cross_section_figure(
    frames: Sequence[Frame],
    titles: Sequence[str],
    axis: str = "z",
    species: SpeciesSelection = SpeciesSelection(),
    drum_radius: float | None = None,
    centre: Sequence[float] = (0.0, 0.0),
) -> Figure:
    """One panel per frame: the particles cut by the plane through the middle of the first frame's bed
    along the drum ``axis``, each drawn as its section (:func:`ellipsoid_sections`) and coloured by
    species (grey: not in the mixture), and with ``drum_radius`` the drum wall as a circle."""
    p_name, q_name = plane_axes(axis)
    along = frames[0].array(axis)
    position = 0.5 * float(along.min() + along.max())
    sections = [ellipsoid_sections(frame, axis, position) for frame in frames]
    if not any(cut.cut.any() for cut in sections):
        raise ValueError(f"snapshots: no particle is cut by the plane {axis} = {position:.6g} m")
    if drum_radius is not None:  # the drum, with a margin for the wall's line
        low, high = np.asarray(centre, float) - 1.05 * drum_radius, np.asarray(centre, float) + 1.05 * drum_radius
    else:  # one view for all panels, so the bed's motion between snapshots shows
        centres = np.vstack([cut.centres for cut in sections])
        reach = max(float(cut.widths.max(initial=0.0)) for cut in sections) / 2
        low, high = centres.min(axis=0) - reach, centres.max(axis=0) + reach
    fig, axes = _figure(len(frames), (4, 4))
    for ax, frame, cut, title in zip(axes, frames, sections, titles, strict=True):
        in_mixture, is_first = species.split(frame)
        colours = np.where(is_first, SPECIES_COLOURS[0], SPECIES_COLOURS[1])
        colours = np.where(in_mixture, colours, OTHER_COLOUR)[cut.cut]
        ax.add_collection(
            EllipseCollection(
                cut.widths,
                cut.heights,
                cut.angles_deg,
                units="xy",
                offsets=cut.centres,
                offset_transform=ax.transData,
                facecolors=colours,
                edgecolors="none",
            )
        )
        if drum_radius is not None:
            ax.add_patch(Circle(tuple(centre), drum_radius, fill=False, edgecolor="black", linewidth=1.2))
        ax.set_title(f"{title} (step {frame.step})")
        ax.set_xlabel(f"{p_name} (m)")
        ax.set_ylabel(f"{q_name} (m)")
        ax.set_xlim(low[0], high[0])
        ax.set_ylim(low[1], high[1])
        ax.set_aspect("equal")
    fig.suptitle(f"particles cut by the plane {axis} = {position:.4g} m (sections of their ellipsoids)", fontsize=9)
    return fig


def plot_cross_sections(
    frames: Sequence[Frame],
    path: str | Path,
    titles: Sequence[str],
    axis: str = "z",
    species: SpeciesSelection = SpeciesSelection(),
    drum_radius: float | None = None,
    centre: Sequence[float] = (0.0, 0.0),
) -> Path:
    """:func:`cross_section_figure` as a PNG."""
    return _save(cross_section_figure(frames, titles, axis, species, drum_radius, centre), path)


def plot_energy(energies: pd.DataFrame, path: str | Path) -> Path:
    """Translational and rotational kinetic energy against time (or step)."""
    x = "time" if "time" in energies.columns else "step"
    fig, axes = _figure(2, (5, 4))
    for ax, column, label in zip(axes, ("translational", "rotational"), ("$E_t$", "$E_r$"), strict=True):
        ax.plot(energies[x], energies[column], "-o", ms=3)
        ax.set_xlabel("time since start of rotation (s)" if x == "time" else "step")
        ax.set_ylabel(f"{label} (J)")
    return _save(fig, path)


def plot_velocity_field(field: VelocityFieldResults, path: str | Path) -> Path:
    """Cells coloured by layer with the mean velocity as arrows."""
    cells = field.cells
    fig, (ax,) = _figure(1, (6, 5))
    squares = [
        Rectangle((p - field.cell / 2, q - field.cell / 2), field.cell, field.cell)
        for p, q in zip(cells["p"], cells["q"], strict=True)
    ]
    ax.add_collection(
        PatchCollection(
            squares, facecolor=[LAYER_COLOURS[layer] for layer in cells["layer"]], edgecolor="none", alpha=0.6
        )
    )
    ax.quiver(cells["p"], cells["q"], cells["u_p"], cells["u_q"])
    fig.legend(
        handles=[Patch(facecolor=LAYER_COLOURS[layer], edgecolor="black", label=layer) for layer in LAYERS],
        loc="outside lower center",
        ncol=len(LAYERS),
    )
    ax.set_xlabel(f"{field.plane[0]} (m)")
    ax.set_ylabel(f"{field.plane[1]} (m)")
    ax.set_aspect("equal")
    ax.autoscale_view()
    return _save(fig, path)
