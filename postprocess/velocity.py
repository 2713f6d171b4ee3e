"""Cross-section velocity field and its three layers (Wang & Ji 2019, Fig. 9).

The plane perpendicular to the drum axis is binned into square cells; the
in-plane particle velocity is averaged per cell over all particles of all
frames given (a time average; the axial component is ignored).

The paper (Fig. 9) sees three parts of the bed and names them: the *flowing
layer* (流动层) next to the drum wall, lifted with it; the *static layer*
(静态层) in the middle of the bed, nearly at rest; and the *sliding layer*
(滑动层) running down the free surface.  Each cell is classified from its mean
velocity u, its centre r (relative to the drum axis) and the wall speed
U = |ω| R, with ω = 2π rpm / 60 and the solid-body velocity u_sb = ω × r
(positive rpm: anticlockwise about +axis, right-hand rule):

1. ``static``     |u| < static_fraction · U                     (slow middle)
2. ``sliding``    u · u_sb < 0  or  |u| > |u_sb| + wall_tolerance · U
                  (runs against the rotation / faster than the wall carries it)
3. ``flowing``    |u - u_sb| <= wall_tolerance · U            (moves with the wall)
4. ``transition`` anything else (between layers)

With ``wall_tolerance`` = inf the three layers part the bed by direction alone:
sliding against the rotation, flowing with it (a bed that slips on the wall,
wall-slip ratio well below 1, has no cell within a finite tolerance of u_sb).

Rules are applied in this order, so a slow cell near the axis counts as
static even though solid-body rotation there is slow too.  Layer areas are
cell counts times the cell area; :func:`layer_shares` gives each layer's share
of the bed's samples.  The tolerances are conventions, not physics:
:func:`sliding_layer` measures the sliding layer's depth at several of them.

Only steady frames should be averaged: callers pick them with
:func:`energy.steady_window` / :func:`energy.steady_frames` (paper: 3-10 s
of rotation, else the stated fallback), so the start-up is left out.

**Sliding layer at mid-chord** (:func:`sliding_layer`).  The free surface
is a chord of the drum; its perpendicular bisector passes through the drum
axis, so the mid-chord profile is the line through the axis along the
surface normal n = (-sin θ, cos θ), θ the mean dynamic angle of repose of the
frames (:class:`repose.ReposeAngle`) unless given.  Particles within half a
strip width of that line are binned by height along n (bins of one
volume-equivalent diameter, by default).  The bed top is where the number of
samples per bin falls to half its median over the bed (interpolated between
bin centres); depth is measured down from it.  Per bin: the up-slope
velocity u_up = u · s' (s' the surface direction pointing up the slope, so
solid-body rotation gives u_up > 0 and the avalanche u_up < 0) and the
deviation |mean(u - ω × r)| from solid-body rotation.  Reported:

* ``surface_speed``: -u_up of the top bin (down-slope speed of the top layer);
* ``zero_velocity_depth``: depth where u_up changes sign (the classical
  flowing/static interface);
* ``depths[f]``: depth where the deviation first falls to f · |ω| R going
  down, for each threshold f (default 0.05, 0.1, 0.2: the sensitivity).

Depths are interpolated linearly between bin centres; NaN when the profile
never crosses (reported, not guessed).

**Wall slip** (:func:`wall_slip`): particles whose centre lies within one
volume-equivalent diameter of the wall move along it at u_t = v · t̂ (t̂ the
direction of rotation); solid-body motion gives |ω| r.  The ratio is the
median of u_t / (|ω| r) over those particles and frames (1: carried without
slip; below 1: the bed slips on the wall).  The median keeps the few
cascading particles where the surface meets the wall from pulling it down.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd

from .base import FrameAnalysis
from .geometry import equivalent_diameters, plane_axes, require_columns
from .readers import Frame
from .repose import ReposeAngle

LAYERS = ("flowing", "static", "sliding", "transition")  # the paper's three and the cells between them
DEPTH_THRESHOLDS = (0.05, 0.1, 0.2)  # fractions of the wall speed |ω| R


@dataclass
class VelocityFieldResults:
    cells: pd.DataFrame  # p, q (cell centre), u_p, u_q, speed, samples, layer
    layer_areas: dict[str, float]  # layer -> area in m²
    plane: tuple[str, str]  # the in-plane coordinate names (p, q)
    cell: float


def solid_body_velocity(p: np.ndarray, q: np.ndarray, omega: float) -> tuple[np.ndarray, np.ndarray]:
    """In-plane ω × r for rotation rate ω about +axis; (p, q) relative to the axis."""
    return -omega * q, omega * p


def classify_layers(
    p, q, u_p, u_q, omega: float, radius: float, wall_tolerance: float, static_fraction: float
) -> np.ndarray:
    """Layer name of each cell (see module docstring); p, q relative to the axis."""
    wall_speed = abs(omega) * radius
    sb_p, sb_q = solid_body_velocity(np.asarray(p), np.asarray(q), omega)
    speed = np.hypot(u_p, u_q)
    is_static = speed < static_fraction * wall_speed
    is_flowing = np.hypot(u_p - sb_p, u_q - sb_q) <= wall_tolerance * wall_speed
    is_sliding = (u_p * sb_p + u_q * sb_q < 0) | (speed > np.hypot(sb_p, sb_q) + wall_tolerance * wall_speed)
    return np.select([is_static, is_sliding, is_flowing], ["static", "sliding", "flowing"], default="transition")


def layer_shares(cells: pd.DataFrame, layers: Sequence[str] | None = None) -> dict[str, float]:
    """Each layer's share of the particle samples of a velocity field's cells (``samples`` column, as
    VelocityField's results and its CSV hold them): the part of the bed in each layer. The cells'
    ``layer`` column, or `layers` (one name per cell) if given."""
    if cells.empty or cells["samples"].sum() <= 0:
        raise ValueError("layer shares: the velocity field has no samples")
    names = cells["layer"] if layers is None else pd.Series(np.asarray(layers), index=cells.index)
    per_layer = cells["samples"].groupby(names).sum()
    return {layer: float(per_layer.get(layer, 0) / cells["samples"].sum()) for layer in LAYERS}


class VelocityField(FrameAnalysis[VelocityFieldResults]):
    """Time-averaged cross-section velocity field with layer classification.

    ``centre`` is the drum axis position in the plane coordinates (for axis z:
    x, y).  Cells with fewer than ``min_samples`` particle samples are dropped.
    """

    def __init__(
        self,
        frames: Iterable[Frame],
        rpm: float,
        radius: float,
        cell: float,
        axis: str = "z",
        centre: Sequence[float] = (0.0, 0.0),
        wall_tolerance: float = 0.2,
        static_fraction: float = 0.1,
        min_samples: int = 1,
    ):
        super().__init__(frames)
        if not (cell > 0 and radius > 0 and rpm != 0):
            raise ValueError("cell and radius must be positive and rpm non-zero")
        self.plane = plane_axes(axis)
        self.velocity_columns = [f"v{name}" for name in self.plane]
        self.omega = 2.0 * np.pi * rpm / 60.0
        self.radius, self.cell = radius, cell
        self.centre = np.asarray(centre, float)
        self.wall_tolerance, self.static_fraction = wall_tolerance, static_fraction
        self.min_samples = min_samples

    def _single_frame(self, frame: Frame) -> pd.DataFrame:
        require_columns(frame, [*self.plane, *self.velocity_columns], "the velocity field")
        relative = frame.array(list(self.plane)) - self.centre
        index = np.floor(relative / self.cell).astype(np.int64)
        velocity = frame.array(self.velocity_columns)
        return pd.DataFrame(
            {"i": index[:, 0], "j": index[:, 1], "sum_p": velocity[:, 0], "sum_q": velocity[:, 1], "samples": 1}
        )

    def _conclude(self, per_frame: list[pd.DataFrame]) -> VelocityFieldResults:
        sums = pd.concat(per_frame).groupby(["i", "j"], as_index=False).sum()
        sums = sums[sums["samples"] >= self.min_samples]
        p = (sums["i"].to_numpy() + 0.5) * self.cell
        q = (sums["j"].to_numpy() + 0.5) * self.cell
        u_p = sums["sum_p"].to_numpy() / sums["samples"].to_numpy()
        u_q = sums["sum_q"].to_numpy() / sums["samples"].to_numpy()
        layers = classify_layers(p, q, u_p, u_q, self.omega, self.radius, self.wall_tolerance, self.static_fraction)
        cells = pd.DataFrame(
            {
                "p": p + self.centre[0],
                "q": q + self.centre[1],
                "u_p": u_p,
                "u_q": u_q,
                "speed": np.hypot(u_p, u_q),
                "samples": sums["samples"].to_numpy(),
                "layer": layers,
            }
        )
        counts = cells["layer"].value_counts()
        areas = {layer: float(counts.get(layer, 0) * self.cell**2) for layer in LAYERS}
        return VelocityFieldResults(cells, areas, self.plane, self.cell)


def _drum_samples(frames: Sequence[Frame], axis: str, centre: Sequence[float]) -> tuple[np.ndarray, np.ndarray]:
    """In-plane positions (relative to the axis) and velocities of all particles of all frames."""
    plane = plane_axes(axis)
    columns = [*plane, *(f"v{name}" for name in plane)]
    for frame in frames:
        require_columns(frame, columns, "the drum velocity profile")
    samples = np.vstack([frame.array(columns) for frame in frames])
    return samples[:, :2] - np.asarray(centre, float), samples[:, 2:]


def wall_slip(
    frames: Sequence[Frame],
    rpm: float,
    radius: float,
    axis: str = "z",
    centre: Sequence[float] = (0.0, 0.0),
    layer: float | None = None,
) -> dict[str, float]:
    """Wall-slip ratio of the wall layer (see the module docstring); ``layer`` in m, default one
    volume-equivalent diameter of the median particle."""
    if not (radius > 0 and rpm != 0):
        raise ValueError(f"wall slip needs a positive radius and non-zero rpm, got radius {radius}, rpm {rpm}")
    layer = float(np.median(equivalent_diameters(frames[0]))) if layer is None else layer
    omega = 2.0 * np.pi * rpm / 60.0
    position, velocity = _drum_samples(frames, axis, centre)
    distance = np.hypot(position[:, 0], position[:, 1])
    near_wall = (distance >= radius - layer) & (distance > 0)
    if not near_wall.any():
        raise ValueError(f"wall slip: no particle centre within {layer:.3g} m of the wall (radius {radius:g} m)")
    position, velocity, distance = position[near_wall], velocity[near_wall], distance[near_wall]
    along_rotation = np.sign(omega) * np.column_stack([-position[:, 1], position[:, 0]]) / distance[:, None]
    tangential = np.sum(velocity * along_rotation, axis=1)
    return {
        "wall_slip_ratio": float(np.median(tangential / (abs(omega) * distance))),
        "wall_layer_samples": int(near_wall.sum()),
        "wall_layer_m": layer,
        "wall_speed_m_per_s": abs(omega) * radius,
    }


@dataclass
class SlidingLayer:
    profile: pd.DataFrame  # depth (m, bin centre), up_slope_speed, deviation (m/s), samples
    angle_deg: float  # surface angle used
    surface_speed: float  # m/s down the slope, top bin
    zero_velocity_depth: float  # m
    depths: dict[float, float]  # threshold (fraction of |ω| R) -> depth (m)


def _first_crossing(depth: np.ndarray, values: np.ndarray, level: float) -> float:
    """Depth where ``values`` first falls to ``level`` going down, interpolated between bin centres;
    0 if the top bin is already at or below it, NaN if it never gets there."""
    below = np.flatnonzero(values <= level)
    if below.size == 0:
        return float("nan")
    k = below[0]
    if k == 0:
        return 0.0
    share = (values[k - 1] - level) / (values[k - 1] - values[k])
    return float(depth[k - 1] + share * (depth[k] - depth[k - 1]))


def sliding_layer(
    frames: Sequence[Frame],
    rpm: float,
    radius: float,
    axis: str = "z",
    centre: Sequence[float] = (0.0, 0.0),
    angle_deg: float | None = None,
    bin_width: float | None = None,
    strip_width: float | None = None,
    thresholds: Sequence[float] = DEPTH_THRESHOLDS,
) -> SlidingLayer:
    """Mid-chord velocity profile, sliding-layer depths and surface speed (see the module docstring).
    Defaults: bins one volume-equivalent diameter (median particle) high, a strip three wide."""
    if not (radius > 0 and rpm != 0):
        raise ValueError(f"sliding layer needs a positive radius and non-zero rpm, got radius {radius}, rpm {rpm}")
    diameter = float(np.median(equivalent_diameters(frames[0])))
    bin_width = diameter if bin_width is None else bin_width
    strip_width = 3 * diameter if strip_width is None else strip_width
    if angle_deg is None:
        angle_deg = float(ReposeAngle(frames, axis=axis).run().results["angle_deg"].mean())
    omega = 2.0 * np.pi * rpm / 60.0
    theta = np.radians(angle_deg)
    up_slope = np.sign(omega) * np.array([np.cos(theta), np.sin(theta)])
    normal = np.array([-np.sin(theta), np.cos(theta)])
    position, velocity = _drum_samples(frames, axis, centre)
    in_strip = np.abs(position @ up_slope) <= 0.5 * strip_width
    position, velocity = position[in_strip], velocity[in_strip]
    height = position @ normal
    solid_body = omega * np.column_stack([-position[:, 1], position[:, 0]])
    bins = pd.DataFrame(
        {
            "k": np.floor(height / bin_width).astype(np.int64),
            "up": velocity @ up_slope,
            "dp": velocity[:, 0] - solid_body[:, 0],
            "dq": velocity[:, 1] - solid_body[:, 1],
        }
    )
    table = bins.groupby("k").agg(up=("up", "mean"), dp=("dp", "mean"), dq=("dq", "mean"), samples=("up", "size"))
    if len(table) < 3:
        raise ValueError(f"sliding layer: {len(table)} occupied bin(s) along the mid-chord line; need at least 3")
    # every bin from one empty bin above the highest sample down to the lowest, top first
    table = table.reindex(range(table.index.max() + 1, table.index.min() - 1, -1))
    table["samples"] = table["samples"].fillna(0.0)
    centres = (table.index.to_numpy() + 0.5) * bin_width
    # bed top: going down, where the sample count first reaches half its median over the occupied bins
    half = 0.5 * table["samples"][table["samples"] > 0].median()
    top = centres[0] - _first_crossing(centres[0] - centres, -table["samples"].to_numpy(), -half)
    profile = pd.DataFrame(
        {
            "depth": top - centres,
            "up_slope_speed": table["up"].to_numpy(),
            "deviation": np.hypot(table["dp"], table["dq"]).to_numpy(),
            "samples": table["samples"].to_numpy().astype(np.int64),
        }
    )
    profile = profile[(profile["depth"] >= 0) & (profile["samples"] > 0)].reset_index(drop=True)
    if len(profile) < 2:
        raise ValueError("sliding layer: fewer than 2 bins below the bed top")
    depth = profile["depth"].to_numpy()
    wall_speed = abs(omega) * radius
    return SlidingLayer(
        profile=profile,
        angle_deg=angle_deg,
        surface_speed=float(-profile["up_slope_speed"].iloc[0]),
        zero_velocity_depth=_first_crossing(depth, -profile["up_slope_speed"].to_numpy(), 0.0),
        depths={float(f): _first_crossing(depth, profile["deviation"].to_numpy(), f * wall_speed) for f in thresholds},
    )
