"""Superquadric geometry and kinetic energies (Wang & Ji 2019, Figs. 10-11)."""

from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from scipy.spatial.transform import Rotation
from scipy.special import gamma
from scipy.stats import qmc

from postprocess.energy import (
    KineticEnergy,
    mean_over_window,
    rotational_energy,
    steady_energy_means,
    steady_frames,
    steady_window,
    translational_energy,
)
from postprocess.geometry import (
    inside_superquadric,
    orientations,
    principal_inertia,
    principal_inertia_per_density,
    superquadric_volume,
)
from postprocess.readers import Frame, read_vtk_dump

FIXTURES = Path(__file__).parent / "fixtures"
SEMI_AXES = np.array([[1.0, 1.3, 0.7]])


def test_superquadric_volume_reduces_to_ellipsoid():
    assert superquadric_volume(SEMI_AXES, np.array([[2.0, 2.0]]))[0] == pytest.approx(4 / 3 * np.pi * 0.91, rel=1e-14)


@pytest.mark.parametrize("n", [3.0, 4.0, 8.0])
def test_superquadric_volume_and_inertia_match_p_ball_integrals(n):
    """For n1 = n2 = n the body is |x/a|^n + |y/b|^n + |z/c|^n <= 1; Dirichlet's
    integral gives V = 8abc Γ(1+1/n)³/Γ(1+3/n) and ∫x² dV = a³bc 8Γ(3/n)Γ(1/n)²/(n³Γ(1+5/n))."""
    a, b, c = SEMI_AXES[0]
    blockiness = np.array([[n, n]])
    assert superquadric_volume(SEMI_AXES, blockiness)[0] == pytest.approx(
        8 * a * b * c * gamma(1 + 1 / n) ** 3 / gamma(1 + 3 / n), rel=1e-12
    )
    second_moment = 8 * gamma(3 / n) * gamma(1 / n) ** 2 / (n**3 * gamma(1 + 5 / n)) * a * b * c
    expected = second_moment * np.array([b * b + c * c, a * a + c * c, a * a + b * b])
    np.testing.assert_allclose(principal_inertia_per_density(SEMI_AXES, blockiness)[0], expected, rtol=1e-12)


@pytest.mark.parametrize("blockiness", [(2.0, 6.0), (6.0, 2.0), (3.0, 8.0)])
def test_superquadric_inertia_with_unequal_blockiness_matches_quadrature(blockiness):
    a, b, c = SEMI_AXES[0]
    points = (2 * qmc.Sobol(3, scramble=True, seed=2).random_base2(18) - 1) * SEMI_AXES[0]
    inside = inside_superquadric(points, SEMI_AXES[0], np.array(blockiness))
    box_volume = 8 * a * b * c
    x2, y2, z2 = (points**2 * inside[:, None]).mean(axis=0) * box_volume
    np.testing.assert_allclose(
        superquadric_volume(SEMI_AXES, np.array([blockiness]))[0], inside.mean() * box_volume, rtol=2e-3
    )
    np.testing.assert_allclose(
        principal_inertia_per_density(SEMI_AXES, np.array([blockiness]))[0], [y2 + z2, x2 + z2, x2 + y2], rtol=2e-3
    )


def test_energies_match_liggghts_thermo_output():
    # log.liggghts of the superquadric tutorial, step 99000: c_rke 1.9467874e-10, c_kin_e 4.1706584e-07.
    frame = read_vtk_dump(FIXTURES / "dump99000.superq.vtk")
    assert translational_energy(frame) == pytest.approx(4.1706584e-07, rel=1e-7)
    assert rotational_energy(frame) == pytest.approx(1.9467874e-10, rel=1e-7)


def test_angular_momentum_matches_liggghts_dump():
    frame = read_vtk_dump(FIXTURES / "dump99000.superq.vtk")
    rotation = orientations(frame)
    body_omega = rotation.inv().apply(frame.array(["omegax", "omegay", "omegaz"]))
    angular_momentum = rotation.apply(principal_inertia(frame) * body_omega)
    np.testing.assert_allclose(angular_momentum, frame.array(["angmomx", "angmomy", "angmomz"]), rtol=1e-8)


def ellipsoid_frame(quaternion, omega, mass=2.0, semi_axes=(0.1, 0.2, 0.4)):
    return Frame(
        0,
        pd.DataFrame(
            [
                {
                    "id": 1,
                    "mass": mass,
                    "vx": 3.0,
                    "vy": 0.0,
                    "vz": 4.0,
                    "omegax": omega[0],
                    "omegay": omega[1],
                    "omegaz": omega[2],
                    "shapex": semi_axes[0],
                    "shapey": semi_axes[1],
                    "shapez": semi_axes[2],
                    "quat1": quaternion[0],
                    "quat2": quaternion[1],
                    "quat3": quaternion[2],
                    "quat4": quaternion[3],
                }
            ]
        ),
    )


def test_rotational_energy_uses_body_frame_inertia():
    a, b, c, m, w = 0.1, 0.2, 0.4, 2.0, 5.0
    # 90 degrees about y: body z -> global x, body x -> global -z.
    quaternion = Rotation.from_euler("y", 90, degrees=True).as_quat(scalar_first=True)
    about_global_x = ellipsoid_frame(quaternion, (w, 0.0, 0.0))
    assert rotational_energy(about_global_x) == pytest.approx(0.5 * m * (a * a + b * b) / 5 * w * w, rel=1e-12)
    about_global_z = ellipsoid_frame(quaternion, (0.0, 0.0, w))
    assert rotational_energy(about_global_z) == pytest.approx(0.5 * m * (b * b + c * c) / 5 * w * w, rel=1e-12)
    assert translational_energy(about_global_x) == pytest.approx(0.5 * m * 25.0, rel=1e-15)


def test_spheres_need_no_orientation():
    sphere = Frame(
        0,
        pd.DataFrame(
            {
                "mass": [2.0],
                "radius": [0.5],
                "vx": [0.0],
                "vy": [0.0],
                "vz": [0.0],
                "omegax": [1.0],
                "omegay": [2.0],
                "omegaz": [2.0],
            }
        ),
    )
    assert rotational_energy(sphere) == pytest.approx(0.5 * 0.4 * 2.0 * 0.25 * 9.0, rel=1e-14)


def test_non_spherical_particles_need_quaternions():
    frame = ellipsoid_frame((1, 0, 0, 0), (1.0, 0.0, 0.0))
    frame.atoms = frame.atoms.drop(columns=["quat1", "quat2", "quat3", "quat4"])
    with pytest.raises(ValueError, match="orientation of non-spherical particles needs column"):
        rotational_energy(frame)


def test_time_series_and_window_mean():
    # Speed grows with time (v = t): E_t = m t² / 2 for m = 2 -> t².
    frames = []
    for step in range(0, 1001, 100):
        frame = ellipsoid_frame((1, 0, 0, 0), (0.0, 0.0, 0.0))
        frame.step = step
        frame.atoms[["vx", "vz"]] = [step * 0.01, 0.0]
        frames.append(frame)
    energies = KineticEnergy(frames, dt=0.01, t0=0.0).run().results
    np.testing.assert_allclose(energies["translational"], energies["time"] ** 2, rtol=1e-12)
    np.testing.assert_array_equal(energies["rotational"], 0.0)
    mean = mean_over_window(energies, 3.0, 10.0)
    assert mean["translational"] == pytest.approx(np.mean(np.arange(3, 11) ** 2), rel=1e-12)
    with pytest.raises(ValueError, match="no frame between"):
        mean_over_window(energies, 20.0, 30.0)


@pytest.mark.parametrize(
    "last, expected",
    [
        (12.0, (3.0, 10.0, "paper")),
        (10.0, (3.0, 10.0, "paper")),
        (8.0, (3.0, 8.0, "fallback")),
        (4.5, (2.25, 4.5, "fallback")),
    ],
)
def test_steady_window_is_the_papers_where_the_run_is_long_enough(last, expected):
    assert steady_window(last) == expected


def ramp_frames():
    """v = t (m = 2): E_t = t², frames every 0.5 s up to 6 s at dt 0.01."""
    frames = []
    for step in range(0, 601, 50):
        frame = ellipsoid_frame((1, 0, 0, 0), (0.0, 0.0, 0.0))
        frame.step = step
        frame.atoms[["vx", "vz"]] = [step * 0.01, 0.0]
        frames.append(frame)
    return frames


def test_steady_means_and_frames_use_the_stated_window():
    # the fallback 3-6 s: the mean of t² over 3, 3.5, ..., 6
    frames = ramp_frames()
    energies = KineticEnergy(frames, dt=0.01).run().results
    means = steady_energy_means(energies)
    assert means["energy_window_s"] == [3.0, 6.0] and means["energy_window_rule"] == "fallback"
    assert means["mean_translational_energy_J"] == pytest.approx(np.mean(np.arange(3.0, 6.01, 0.5) ** 2), rel=1e-12)
    assert [frame.step for frame in steady_frames(frames, 0.01, 0.0, (3.0, 6.0))] == list(range(300, 601, 50))
    with pytest.raises(ValueError, match="no frame after the start of rotation"):
        steady_window(0.0)


def test_a_given_steady_window_is_used_as_given_and_must_be_reached():
    # a given 2-5 s window averages t² over 2, 2.5, ..., 5
    energies = KineticEnergy(ramp_frames(), dt=0.01).run().results
    means = steady_energy_means(energies, (2.0, 5.0))
    assert means["energy_window_s"] == [2.0, 5.0] and means["energy_window_rule"] == "given"
    assert means["mean_translational_energy_J"] == pytest.approx(np.mean(np.arange(2.0, 5.01, 0.5) ** 2), rel=1e-12)
    with pytest.raises(ValueError, match="steady window 2-7 s: the run's last frame is at 6 s"):
        steady_energy_means(energies, (2.0, 7.0))
    with pytest.raises(ValueError, match="steady window 5-2 s"):
        steady_energy_means(energies, (5.0, 2.0))
