"""mk/cost.py: a job's CPU estimate is particles x steps x the measured cost of its model and shape."""

import math

import pytest

from mk import cost, spec


def drum(model, sigma):
    variables = dict(model=model, sigma=sigma, E=5e6, rpm=30, revolutions=5, fill_time=0.4, settle_time=0.2, N=300)
    return spec.Job("x", "in.drum_periodic", dict(variables, D=0.1))


def test_the_estimate_counts_particles_times_steps():
    job = drum("sphere_addon", 1.0)
    assert spec.simulated_seconds(job) == pytest.approx(10.6)
    steps = -(-10.6 // 1.66012e-05)  # ceil, dt = 0.1 Rayleigh time of r = 2 mm at 5 MPa
    assert cost.estimated_cpu_s(job) == pytest.approx(
        300 * steps * cost.PER_PARTICLE_STEP[("sphere_addon", 1.0)], rel=1e-4
    )


def test_a_shape_without_its_own_cost_takes_the_nearest_elongation_of_its_model():
    table = {("addon", 1.5): 1.0, ("addon", 3.0): 2.0}
    assert cost.per_particle_step("addon", 1.5, table) == 1.0
    assert cost.per_particle_step("addon", 0.75, table) == 1.0, "oblate 0.75 is as elongated as 1/0.75 = 1.33"
    assert cost.per_particle_step("addon", 0.25, table) == 2.0, "1/0.25 = 4 is nearest to 3"
    assert math.isnan(cost.per_particle_step("stock", 1.5, table)), "no cost measured for the model"


def test_measured_costs_replace_the_defaults():
    measured = {("sphere_addon", 1.0): 1e-7}
    assert cost.estimated_cpu_s(drum("sphere_addon", 1.0), measured) < cost.estimated_cpu_s(drum("sphere_addon", 1.0))


def test_a_cost_measured_at_the_jobs_own_stiffness_comes_first():
    table = {("addon", 1.5): 3.0, ("addon", 1.5, 1e8): 2.0}
    assert cost.per_particle_step("addon", 1.5, table, 1e8) == 2.0
    assert cost.per_particle_step("addon", 1.5, table, 5e6) == 3.0, "no run at 5 MPa: every E's"
    assert cost.per_particle_step("addon", 0.75, table, 1e8) == 3.0, "another shape: the nearest one's, any E"


def test_a_run_specification_knows_its_rotation_dt_fill_level_froude_number_and_cost():
    job = drum("addon", 1.5)
    assert job.rotation_s == pytest.approx(10.0) and job.dt == pytest.approx(1.45025e-05, rel=1e-5)
    assert job.fill_level == pytest.approx(300 * 3.351e-8 / (math.pi * 0.05**2 * 0.05), rel=1e-3), "deck's L 0.05"
    assert job.froude == pytest.approx((math.pi) ** 2 * 0.05 / 9.81, rel=1e-9), "30 rpm: w = pi"
    assert job.estimated_cpu_s == cost.estimated_cpu_s(job)
