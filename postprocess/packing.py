"""Solid volume fraction in a box control volume (Wang & Ji 2019, Fig. 8b).

Particles whose bounding sphere (radius max(a, b, c) for blockiness <= 2,
else sqrt(a²+b²+c²), which encloses any superquadric) lies inside the box count with their full closed-form volume,
those whose bounding sphere misses the box count zero.  For a particle cut by
the box boundary the inside share is estimated with a scrambled Sobol point
set (fixed seed, so results are reproducible) over the body-frame bounding
box [-a, a]×[-b, b]×[-c, c]: of the points that satisfy the particle's
inside-outside function, the fraction that falls in the control box, times
the exact volume.  With the default 2**14 points the share of a cut particle
is within about 1e-3 of its particle volume (tests compare spherical caps
with the exact cap volume); errors of different particles are independent,
so the error of the packing fraction shrinks further with many cut particles.

Periodic boundaries (``periodic="xy"``, the sideways-periodic packing box;
``"z"``, the periodic drum slice): LIGGGHTS keeps every centre inside the
periodic box, so the part of a particle that sticks out through a periodic
face lies, physically, at the opposite face.  Each particle then also counts
with its images shifted by whole periods along those axes wherever their
bounding spheres reach the control box; without them a control box spanning
the period misses that part (3 % of the solid in the tests' lattice beds).  The
periods come from the dump's box bounds (text dumps) or ``periodic_bounds``.
By default the periodic axes are those the dump's box bounds mark ``pp``; a
format without boundary flags (legacy VTK) has none, with a warning where
particles cross a face of the control box at the edge of the bed along an axis
not declared periodic (there a periodic box would need its images).

:func:`settled_bed_box` picks the control box for C0, the packing fraction of
the settled drum bed before rotation (Fig. 8b): see its docstring.
"""

from __future__ import annotations

import warnings
from collections.abc import Iterable, Mapping, Sequence
from typing import Any

import numpy as np
import pandas as pd

from .base import FrameAnalysis
from .geometry import (
    equivalent_diameters,
    inside_superquadric,
    orientations,
    plane_axes,
    require_columns,
    semi_axes_and_blockiness,
    superquadric_volume,
)
from .readers import Frame

AXES = "xyz"


def bounding_radii(semi_axes: np.ndarray, blockiness: np.ndarray) -> np.ndarray:
    """Radius of a sphere about the centre that encloses each particle."""
    # Blockiness <= 2 keeps the body inside its ellipsoid, hence inside the sphere of the longest semi-axis.
    return np.where(np.all(blockiness <= 2.0, axis=1), semi_axes.max(axis=1), np.linalg.norm(semi_axes, axis=1))


class PackingFraction(FrameAnalysis[pd.DataFrame]):
    """Solid fraction per frame in ``box`` = (xlo, xhi, ylo, yhi, zlo, zhi).

    ``periodic``: the periodic axes, e.g. ``"xy"`` (``""``: none); by default
    (None) each frame's own, from its dump's boundary flags.  Their (lo, hi)
    from ``periodic_bounds`` or else from each frame's box.  ``results``: DataFrame
    step, packing, whole (particle images fully inside), cut (images crossing
    the boundary), images (images other than the particles themselves that
    reach the box).
    """

    def __init__(
        self,
        frames: Iterable[Frame],
        box: Sequence[float],
        samples_log2: int = 14,
        seed: int = 0,
        periodic: str | None = None,
        periodic_bounds: Mapping[str, Sequence[float]] | None = None,
    ):
        super().__init__(frames)
        self.box = np.asarray(box, float).reshape(3, 2)
        if not np.all(self.box[:, 1] > self.box[:, 0]):
            raise ValueError(f"control box needs lo < hi on every axis, got {list(box)}")
        if periodic is not None and (not set(periodic) <= set(AXES) or len(set(periodic)) != len(periodic)):
            raise ValueError(f"periodic axes must be distinct letters of x, y, z, got {periodic!r}")
        self.periodic = periodic
        self.periodic_bounds = dict(periodic_bounds or {})
        for axis, (lo, hi) in self.periodic_bounds.items():
            if axis not in (AXES if periodic is None else periodic) or not hi > lo:
                raise ValueError(f"periodic bounds {axis} {lo} {hi}: need a periodic axis and lo < hi")
        from scipy.stats import qmc  # imported here: scipy.stats adds ~1 s to every CLI start

        self.unit_points = 2.0 * qmc.Sobol(3, scramble=True, seed=seed).random_base2(samples_log2) - 1.0

    def _share_inside_box(self, centre, semi_axes, blockiness, rotation) -> float:
        body_points = self.unit_points * semi_axes
        body_points = body_points[inside_superquadric(body_points, semi_axes, blockiness)]
        points = rotation.apply(body_points) + centre
        in_box = np.all((points >= self.box[:, 0]) & (points <= self.box[:, 1]), axis=1)
        return float(in_box.mean())

    def _period(self, frame: Frame, axis: str) -> float:
        if axis in self.periodic_bounds:
            lo, hi = self.periodic_bounds[axis]
        elif frame.box is not None:
            lo, hi = frame.box[AXES.index(axis)]
        else:
            raise ValueError(
                f"{frame.source or 'frame'} (step {frame.step}): periodic axis {axis} needs the "
                "box bounds, which this dump does not carry (VTK): give them (--period)"
            )
        return float(hi - lo)

    def periodic_axes(self, frame: Frame, centres: np.ndarray, reach: np.ndarray) -> str:
        """The frame's periodic axes: the given ones, else its dump's flags; a frame without flags has
        none, with a warning where particles cross a face of the control box at the bed's edge."""
        if self.periodic is not None:
            return self.periodic
        if frame.periodic is not None:
            return frame.periodic
        for k, axis in enumerate(AXES):
            lo, hi = self.box[k]
            low, high = centres[:, k] - reach, centres[:, k] + reach
            at_edge = lo <= centres[:, k].min() + reach.max() or hi >= centres[:, k].max() - reach.max()
            crossing = np.any((low < lo) & (high > lo)) or np.any((low < hi) & (high > hi))
            if at_edge and crossing:
                warnings.warn(
                    f"{frame.source or 'frame'} (step {frame.step}): the dump does not say which axes are "
                    f"periodic, and particles cross the control box's {axis} faces at the bed's edge; if the "
                    f"box is periodic along {axis}, give it (--periodic), else its images are missed",
                    stacklevel=2,
                )
        return ""

    def _images(self, frame: Frame, centres: np.ndarray, reach: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Particle index and centre of every image (shift by whole periods, the particle itself
        included) whose bounding sphere reaches the control box along the periodic axes."""
        index, centres = np.arange(len(centres)), centres.copy()
        for axis in self.periodic_axes(frame, centres, reach):
            k, period = AXES.index(axis), self._period(frame, axis)
            first = np.ceil((self.box[k, 0] - reach[index] - centres[:, k]) / period)
            last = np.floor((self.box[k, 1] + reach[index] - centres[:, k]) / period)
            counts = np.maximum(last - first + 1, 0).astype(np.int64)
            offsets = np.arange(counts.sum()) - np.repeat(np.cumsum(counts) - counts, counts)
            shifts = (np.repeat(first, counts) + offsets) * period
            index, centres = np.repeat(index, counts), np.repeat(centres, counts, axis=0)
            centres[:, k] += shifts
        return index, centres

    def _single_frame(self, frame: Frame) -> dict:
        require_columns(frame, ["x", "y", "z"], "the packing fraction")
        semi_axes, blockiness = semi_axes_and_blockiness(frame)
        particle, centres = self._images(frame, frame.array(["x", "y", "z"]), bounding_radii(semi_axes, blockiness))
        semi_axes, blockiness = semi_axes[particle], blockiness[particle]
        volumes = superquadric_volume(semi_axes, blockiness)
        bounding_radius = bounding_radii(semi_axes, blockiness)
        lo, hi = self.box[:, 0], self.box[:, 1]
        whole = np.all((centres - bounding_radius[:, None] >= lo) & (centres + bounding_radius[:, None] <= hi), axis=1)
        distance_to_box = np.linalg.norm(np.maximum(np.maximum(lo - centres, centres - hi), 0.0), axis=1)
        cut = ~whole & (distance_to_box < bounding_radius)
        rotations = orientations(frame)[particle]
        solid = volumes[whole].sum() + sum(
            volumes[i] * self._share_inside_box(centres[i], semi_axes[i], blockiness[i], rotations[i])
            for i in np.flatnonzero(cut)
        )
        reaching = whole | cut
        return {
            "step": frame.step,
            "packing": solid / np.prod(hi - lo),
            "whole": int(whole.sum()),
            "cut": int(cut.sum()),
            "images": int(reaching.sum() - np.unique(particle[reaching]).size),
        }


def settled_bed_box(
    frame: Frame,
    radius: float,
    axis: str = "z",
    centre: Sequence[float] = (0.0, 0.0),
    margin: float | None = None,
    axial_bounds: Sequence[float] | None = None,
) -> np.ndarray:
    """Control box (xlo, xhi, ylo, yhi, zlo, zhi) inside the settled bed of a drum, for C0.

    In the cross-section (gravity along minus the second in-plane axis): the
    bed's top is the 98th percentile of the particle centres' heights; the
    box's top lies ``margin`` (default: one volume-equivalent diameter of the
    median particle) below it, its lower corners on the circle of radius
    ``radius - margin`` about the drum axis, and of all such rectangles it
    is the one of largest area (bottom at q = (t - sqrt(t² + 8ρ²))/4 for top t
    and ρ = radius - margin, relative to the axis).  Along the axis it spans
    ``axial_bounds`` (default: the frame's box, i.e. the periodic slice).
    """
    p_name, q_name = plane_axes(axis)
    margin = float(np.median(equivalent_diameters(frame))) if margin is None else margin
    heights = frame.array(q_name) - centre[1]
    inner = radius - margin
    top = float(np.quantile(heights, 0.98)) - margin
    bottom = (top - np.sqrt(top * top + 8 * inner * inner)) / 4
    if not (inner > 0 and -inner < bottom < top):
        raise ValueError(
            f"settled bed too shallow for a control box: bed top {top + margin:.4g} m from the axis "
            f"of a drum of radius {radius:g} m leaves nothing {margin:.3g} m inside it"
        )
    if axial_bounds is None:
        if frame.box is None:
            raise ValueError(f"{frame.source or 'frame'}: no box bounds in the dump for the drum's axial extent")
        axial_bounds = frame.box[AXES.index(axis)]
    half_width = float(np.sqrt(inner * inner - bottom * bottom))
    box = np.empty((3, 2))
    box[AXES.index(p_name)] = centre[0] - half_width, centre[0] + half_width
    box[AXES.index(q_name)] = centre[1] + bottom, centre[1] + top
    box[AXES.index(axis)] = axial_bounds
    return box.ravel()


def c0_periodic_axes(frame: Frame, axis: str) -> str:
    """The periodic axes of a drum bed's C0: the dump's, else (no flags) the drum axis."""
    return frame.periodic if frame.periodic is not None else axis


def initial_packing_fraction(
    frame: Frame,
    radius: float,
    axis: str = "z",
    centre: Sequence[float] = (0.0, 0.0),
    margin: float | None = None,
    **options: Any,
) -> tuple[float, np.ndarray]:
    """C0 of the settled bed in ``frame`` and its control box (:func:`settled_bed_box`), periodic along
    the axes the dump marks periodic (a closed drum: none), or along the drum axis over the frame's box
    when the dump carries no boundary flags; ``options`` go to :class:`PackingFraction`."""
    box = settled_bed_box(frame, radius, axis, centre, margin)
    periodic = c0_periodic_axes(frame, axis)
    table = PackingFraction([frame], box, periodic=periodic, **options).run().results
    return float(table["packing"].iloc[0]), box
