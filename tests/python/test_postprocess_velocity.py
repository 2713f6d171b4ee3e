"""Cross-section velocity field and its wall / core / surface layers (Wang & Ji 2019, Fig. 9)."""

import numpy as np
import pandas as pd
import pytest

from postprocess.readers import Frame
from postprocess.velocity import VelocityField, classify_layers, sliding_layer, wall_slip

RADIUS, RPM, CELL = 0.1, 30.0, 0.01
OMEGA = 2 * np.pi * RPM / 60
WALL_SPEED = OMEGA * RADIUS


def cell_centres(inside):
    """Centres of the grid cells (edge CELL, grid lines on multiples of CELL) where inside(p, q) holds."""
    edges = np.arange(-RADIUS, RADIUS, CELL) + CELL / 2
    p, q = np.meshgrid(edges, edges, indexing="ij")
    keep = inside(p, q)
    return p[keep], q[keep]


def frames_with_velocity(p, q, u_p, u_q, repeats=3, frames=2, seed=0):
    """`repeats` particles per cell, jittered inside it, in each of `frames` frames, axis z."""
    rng = np.random.default_rng(seed)
    result = []
    for step in range(frames):
        jitter = rng.uniform(-0.45, 0.45, (2, repeats, p.size)) * CELL
        result.append(
            Frame(
                step,
                pd.DataFrame(
                    {
                        "x": (p + jitter[0]).ravel(),
                        "y": (q + jitter[1]).ravel(),
                        "z": 0.0,
                        "vx": np.tile(u_p, repeats),
                        "vy": np.tile(u_q, repeats),
                        "vz": 0.3,
                    }
                ),
            )
        )
    return result


def test_three_layers_of_a_synthetic_bed_are_found():
    p, q = cell_centres(lambda p, q: (np.hypot(p, q) < RADIUS) & (q < 0))
    r = np.hypot(p, q)
    surface = q > -0.03
    wall = ~surface & (r > 0.07) & (p >= -0.06)
    transition = ~surface & (r > 0.07) & (p < -0.06)  # carried at half the wall's speed
    core = ~surface & (r <= 0.07)
    solid_p, solid_q = -OMEGA * q, OMEGA * p
    u_p = np.select([surface, core, transition], [-1.5 * WALL_SPEED, 0.02 * WALL_SPEED, 0.5 * solid_p], solid_p)
    u_q = np.select([surface, core, transition], [0.0, 0.0, 0.5 * solid_q], solid_q)
    field = VelocityField(frames_with_velocity(p, q, u_p, u_q), rpm=RPM, radius=RADIUS, cell=CELL).run().results

    regions = {"sliding": surface, "static": core, "transition": transition, "flowing": wall}
    expected = pd.Series(
        np.select(list(regions.values()), list(regions), "none"),
        index=pd.MultiIndex.from_arrays([np.round(p, 6), np.round(q, 6)]),
    )
    found = field.cells.set_index([np.round(field.cells["p"], 6), np.round(field.cells["q"], 6)])["layer"]
    assert len(found) == len(expected)
    assert (found.loc[expected.index].to_numpy() == expected.to_numpy()).all()
    for layer, mask in regions.items():
        assert field.layer_areas[layer] == pytest.approx(mask.sum() * CELL**2, rel=1e-12)
    assert (field.cells["samples"] == 6).all()


def test_solid_body_rotation_is_wall_carried_except_slow_centre():
    p, q = cell_centres(lambda p, q: np.hypot(p, q) < RADIUS)
    layers = classify_layers(p, q, -OMEGA * q, OMEGA * p, OMEGA, RADIUS, wall_tolerance=0.2, static_fraction=0.1)
    slow = np.hypot(p, q) < 0.1 * RADIUS
    assert (layers[slow] == "static").all() and (layers[~slow] == "flowing").all()
    # Reversed drum: the same motion now opposes the rotation wherever it is not slow.
    reversed_layers = classify_layers(p, q, -OMEGA * q, OMEGA * p, -OMEGA, RADIUS, 0.2, 0.1)
    assert (reversed_layers[slow] == "static").all() and (reversed_layers[~slow] == "sliding").all()


def test_velocities_are_averaged_over_particles_and_frames():
    frames = [
        Frame(
            step,
            pd.DataFrame(
                {"x": [0.055, 0.052], "y": [-0.005, -0.002], "z": 0.0, "vx": [speed, speed + 2.0], "vy": 0.0, "vz": 0.0}
            ),
        )
        for step, speed in enumerate([1.0, 3.0])
    ]
    cells = VelocityField(frames, rpm=RPM, radius=RADIUS, cell=CELL).run().results.cells
    assert len(cells) == 1
    assert (cells["p"].iloc[0], cells["q"].iloc[0]) == pytest.approx((0.055, -0.005))
    assert cells["u_p"].iloc[0] == pytest.approx(3.0) and cells["samples"].iloc[0] == 4


def test_drum_axis_selects_the_plane():
    frame = Frame(0, pd.DataFrame({"x": [0.3], "y": [0.055], "z": [-0.005], "vx": [9.0], "vy": [1.0], "vz": [2.0]}))
    cells = VelocityField([frame], rpm=RPM, radius=RADIUS, cell=CELL, axis="x").run().results.cells
    assert (cells["p"].iloc[0], cells["q"].iloc[0], cells["u_p"].iloc[0], cells["u_q"].iloc[0]) == pytest.approx(
        (0.055, -0.005, 1.0, 2.0)
    )


def test_invalid_drum_is_rejected():
    frame = Frame(0, pd.DataFrame({"x": [0.0], "y": [0.0], "z": [0.0], "vx": [0.0], "vy": [0.0], "vz": [0.0]}))
    with pytest.raises(ValueError, match="rpm non-zero"):
        VelocityField([frame], rpm=0.0, radius=RADIUS, cell=CELL)
    with pytest.raises(ValueError, match="drum axis must be one of"):
        VelocityField([frame], rpm=RPM, radius=RADIUS, cell=CELL, axis="r")


def drum_bed(count, surface_distance, angle_deg, seed=0):
    """Uniformly random centres in the drum below a free surface at `surface_distance` below the axis,
    tilted by angle_deg; positions in the surface frame: s up the slope, n its upward normal."""
    rng = np.random.default_rng(seed)
    points = rng.uniform(-RADIUS, RADIUS, (4 * count, 2))
    theta = np.radians(angle_deg)
    s, n = np.array([np.cos(theta), np.sin(theta)]), np.array([-np.sin(theta), np.cos(theta)])
    keep = (np.hypot(points[:, 0], points[:, 1]) < RADIUS - 0.001) & (points @ n < -surface_distance)
    return points[keep][:count], s, n


def bed_frame(points, velocity, step=0):
    return Frame(
        step,
        pd.DataFrame(
            {
                "x": points[:, 0],
                "y": points[:, 1],
                "z": 0.001,
                "vx": velocity[:, 0],
                "vy": velocity[:, 1],
                "vz": 0.0,
                "radius": 0.001,
            }
        ),
    )


@pytest.mark.parametrize("slip", [1.0, 0.6])
def test_wall_slip_ratio_of_solid_body_and_slipping_beds(slip):
    points, _, _ = drum_bed(20000, 0.02, 25.0)
    solid_body = OMEGA * np.column_stack([-points[:, 1], points[:, 0]])
    result = wall_slip([bed_frame(points, slip * solid_body)], RPM, RADIUS)
    assert result["wall_slip_ratio"] == pytest.approx(slip, rel=1e-12)
    assert result["wall_layer_samples"] > 100 and result["wall_layer_m"] == pytest.approx(0.002)
    reversed_drum = wall_slip([bed_frame(points, slip * solid_body)], -RPM, RADIUS)["wall_slip_ratio"]
    assert reversed_drum == pytest.approx(-slip, rel=1e-12)  # moving against the wall


def shear_layer_bed(angle_deg, depth, jump, surface_distance=0.02, count=200000):
    """Solid-body rotation below `depth` under the bed top; above it the velocity deviates from solid
    body by `jump` (1 - y/depth) down the slope at depth y: a linear shear layer over a rigid core."""
    points, s, n = drum_bed(count, surface_distance, angle_deg)
    y = -surface_distance - points @ n
    solid_body = OMEGA * np.column_stack([-points[:, 1], points[:, 0]])
    return solid_body - (jump * np.clip(1 - y / depth, 0, None))[:, None] * s, points


def test_sliding_layer_of_a_linear_shear_layer_over_a_rigid_core():
    """Deviation jump (1 - y/δ) falls to f U at y = δ (1 - f U / jump); the up-slope speed on the mid line,
    ω (h + y) - jump (1 - y/δ), vanishes at y0 = (jump - ω h) / (ω + jump/δ); the top bin's mean down-slope
    speed is jump (1 - w/2δ) - ω (h + w/2). Tolerance: a quarter bin (0.5 mm) for depths, 2 % for speed."""
    angle, depth, jump, h, w = 25.0, 0.02, WALL_SPEED, 0.02, 0.002
    velocity, points = shear_layer_bed(angle, depth, jump, h)
    layer = sliding_layer([bed_frame(points, velocity)], RPM, RADIUS)
    assert layer.angle_deg == pytest.approx(angle, abs=1.0)
    for threshold, found in layer.depths.items():
        assert found == pytest.approx(depth * (1 - threshold * WALL_SPEED / jump), abs=w / 4), threshold
    assert layer.zero_velocity_depth == pytest.approx((jump - OMEGA * h) / (OMEGA + jump / depth), abs=w / 4)
    assert layer.surface_speed == pytest.approx(jump * (1 - w / (2 * depth)) - OMEGA * (h + w / 2), rel=0.02)
    # the same bed turned the other way round (negative rpm, mirrored): same depths
    mirrored = sliding_layer([bed_frame(points * [-1, 1], velocity * [-1, 1])], -RPM, RADIUS)
    assert mirrored.angle_deg == pytest.approx(-angle, abs=1.0)
    assert mirrored.depths == pytest.approx(layer.depths, abs=w / 4)


def test_solid_body_bed_has_no_sliding_layer():
    points, _, _ = drum_bed(100000, 0.02, 0.0)
    solid_body = OMEGA * np.column_stack([-points[:, 1], points[:, 0]])
    layer = sliding_layer([bed_frame(points, solid_body)], RPM, RADIUS, angle_deg=0.0)
    assert all(value == 0.0 for value in layer.depths.values()) and layer.zero_velocity_depth == 0.0
    assert layer.surface_speed < 0  # the top layer moves up the slope with the wall
