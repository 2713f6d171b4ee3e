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
"""

from __future__ import annotations

from typing import Iterable, Sequence

import numpy as np

from .base import FrameAnalysis
from .geometry import inside_superquadric, orientations, require_columns, semi_axes_and_blockiness, superquadric_volume
from .readers import Frame


class PackingFraction(FrameAnalysis):
    """Solid fraction per frame in ``box`` = (xlo, xhi, ylo, yhi, zlo, zhi).

    ``results``: DataFrame step, packing, whole (particles fully inside), cut
    (particles crossing the boundary).
    """

    def __init__(self, frames: Iterable[Frame], box: Sequence[float], samples_log2: int = 14, seed: int = 0):
        super().__init__(frames)
        self.box = np.asarray(box, float).reshape(3, 2)
        if not np.all(self.box[:, 1] > self.box[:, 0]):
            raise ValueError(f"control box needs lo < hi on every axis, got {list(box)}")
        from scipy.stats import qmc  # imported here: scipy.stats adds ~1 s to every CLI start

        self.unit_points = 2.0 * qmc.Sobol(3, scramble=True, seed=seed).random_base2(samples_log2) - 1.0

    def _share_inside_box(self, centre, semi_axes, blockiness, rotation) -> float:
        body_points = self.unit_points * semi_axes
        body_points = body_points[inside_superquadric(body_points, semi_axes, blockiness)]
        points = rotation.apply(body_points) + centre
        in_box = np.all((points >= self.box[:, 0]) & (points <= self.box[:, 1]), axis=1)
        return float(in_box.mean())

    def _single_frame(self, frame: Frame) -> dict:
        require_columns(frame, ["x", "y", "z"], "the packing fraction")
        centres = frame.array(["x", "y", "z"])
        semi_axes, blockiness = semi_axes_and_blockiness(frame)
        volumes = superquadric_volume(semi_axes, blockiness)
        # Blockiness <= 2 keeps the body inside its ellipsoid, hence inside the sphere of the longest semi-axis.
        bounding_radius = np.where(np.all(blockiness <= 2.0, axis=1), semi_axes.max(axis=1),
                                   np.linalg.norm(semi_axes, axis=1))
        lo, hi = self.box[:, 0], self.box[:, 1]
        whole = np.all((centres - bounding_radius[:, None] >= lo) & (centres + bounding_radius[:, None] <= hi), axis=1)
        distance_to_box = np.linalg.norm(np.maximum(np.maximum(lo - centres, centres - hi), 0.0), axis=1)
        cut = ~whole & (distance_to_box < bounding_radius)
        rotations = orientations(frame)
        solid = volumes[whole].sum() + sum(
            volumes[i] * self._share_inside_box(centres[i], semi_axes[i], blockiness[i], rotations[i])
            for i in np.flatnonzero(cut)
        )
        return {"step": frame.step, "packing": solid / np.prod(hi - lo),
                "whole": int(whole.sum()), "cut": int(cut.sum())}
