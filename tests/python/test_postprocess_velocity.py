"""Cross-section velocity field and its wall / core / surface layers (Wang & Ji 2019, Fig. 9)."""

import numpy as np
import pandas as pd
import pytest

from postprocess.readers import Frame
from postprocess.velocity import VelocityField, classify_layers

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
        result.append(Frame(step, pd.DataFrame({
            "x": (p + jitter[0]).ravel(), "y": (q + jitter[1]).ravel(), "z": 0.0,
            "vx": np.tile(u_p, repeats), "vy": np.tile(u_q, repeats), "vz": 0.3,
        })))
    return result


def test_three_layers_of_a_synthetic_bed_are_found():
    p, q = cell_centres(lambda p, q: (np.hypot(p, q) < RADIUS) & (q < 0))
    r = np.hypot(p, q)
    surface = q > -0.03
    wall = ~surface & (r > 0.07) & (p >= -0.06)
    transition = ~surface & (r > 0.07) & (p < -0.06)   # carried at half the wall's speed
    core = ~surface & (r <= 0.07)
    solid_p, solid_q = -OMEGA * q, OMEGA * p
    u_p = np.select([surface, core, transition], [-1.5 * WALL_SPEED, 0.02 * WALL_SPEED, 0.5 * solid_p], solid_p)
    u_q = np.select([surface, core, transition], [0.0, 0.0, 0.5 * solid_q], solid_q)
    field = VelocityField(frames_with_velocity(p, q, u_p, u_q), rpm=RPM, radius=RADIUS, cell=CELL).run().results

    regions = {"surface": surface, "core": core, "transition": transition, "wall": wall}
    expected = pd.Series(np.select(list(regions.values()), list(regions), "none"),
                         index=pd.MultiIndex.from_arrays([np.round(p, 6), np.round(q, 6)]))
    found = field.cells.set_index([np.round(field.cells["p"], 6), np.round(field.cells["q"], 6)])["layer"]
    assert len(found) == len(expected)
    assert (found.loc[expected.index].to_numpy() == expected.to_numpy()).all()
    for layer, mask in regions.items():
        assert field.layer_areas[layer] == pytest.approx(mask.sum() * CELL**2, rel=1e-12)
    assert (field.cells["samples"] == 6).all()


def test_solid_body_rotation_is_wall_carried_except_slow_centre():
    p, q = cell_centres(lambda p, q: np.hypot(p, q) < RADIUS)
    layers = classify_layers(p, q, -OMEGA * q, OMEGA * p, OMEGA, RADIUS, wall_tolerance=0.2, core_fraction=0.1)
    slow = np.hypot(p, q) < 0.1 * RADIUS
    assert (layers[slow] == "core").all() and (layers[~slow] == "wall").all()
    # Reversed drum: the same motion now opposes the rotation wherever it is not slow.
    reversed_layers = classify_layers(p, q, -OMEGA * q, OMEGA * p, -OMEGA, RADIUS, 0.2, 0.1)
    assert (reversed_layers[slow] == "core").all() and (reversed_layers[~slow] == "surface").all()


def test_velocities_are_averaged_over_particles_and_frames():
    frames = [Frame(step, pd.DataFrame({"x": [0.055, 0.052], "y": [-0.005, -0.002], "z": 0.0,
                                        "vx": [speed, speed + 2.0], "vy": 0.0, "vz": 0.0}))
              for step, speed in enumerate([1.0, 3.0])]
    cells = VelocityField(frames, rpm=RPM, radius=RADIUS, cell=CELL).run().results.cells
    assert len(cells) == 1
    assert (cells["p"].iloc[0], cells["q"].iloc[0]) == pytest.approx((0.055, -0.005))
    assert cells["u_p"].iloc[0] == pytest.approx(3.0) and cells["samples"].iloc[0] == 4


def test_drum_axis_selects_the_plane():
    frame = Frame(0, pd.DataFrame({"x": [0.3], "y": [0.055], "z": [-0.005], "vx": [9.0], "vy": [1.0], "vz": [2.0]}))
    cells = VelocityField([frame], rpm=RPM, radius=RADIUS, cell=CELL, axis="x").run().results.cells
    assert (cells["p"].iloc[0], cells["q"].iloc[0], cells["u_p"].iloc[0], cells["u_q"].iloc[0]) == pytest.approx(
        (0.055, -0.005, 1.0, 2.0))


def test_invalid_drum_is_rejected():
    frame = Frame(0, pd.DataFrame({"x": [0.0], "y": [0.0], "z": [0.0], "vx": [0.0], "vy": [0.0], "vz": [0.0]}))
    with pytest.raises(ValueError, match="rpm non-zero"):
        VelocityField([frame], rpm=0.0, radius=RADIUS, cell=CELL)
    with pytest.raises(ValueError, match="drum axis must be one of"):
        VelocityField([frame], rpm=RPM, radius=RADIUS, cell=CELL, axis="r")
