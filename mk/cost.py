"""CPU cost of a job: measured CPU seconds per particle and time step, per model and shape, and the
estimate of a job from its particles and steps.

The measured values are np-1 CPU seconds per particle-step of a 1000-particle drum, each from one run:
  sphere_addon, sigma 1   9.0e-7  the repro job drum_periodic_sigma1_rpm20_D0.1_seed1 (100 MPa)
  addon, sigma 1.5        4.3e-6  4.99e-6 at 5 MPa, times the ablation's 0.86 for 100 MPa
  addon, sigma 3          1.8 x sigma 1.5 (the drum bench, docs/bench/scene_bench_drum.csv)
A shape without its own measurement takes the nearest measured sigma on its side of the sphere (an
oblate sigma s costs as the prolate 1/s). `measured_costs` replaces them with the finished jobs' own, and
adds an entry (model, sigma, E) per stiffness: the cost per particle-step depends on E too (the sigma 1.5
runs took 6.4e-6 s at 5 MPa and 2.1e-6 s at 100 MPa).
"""

from __future__ import annotations

import math

from mk import spec

PER_PARTICLE_STEP = {
    ("sphere_addon", 1.0): 9.0e-7,
    ("addon", 1.5): 4.99e-6 * 0.86,
    ("addon", 3.0): 1.8 * 4.99e-6 * 0.86,
}


def per_particle_step(model: str, sigma: float, table: dict | None = None, E: float | None = None) -> float:
    """CPU s per particle-step of (model, sigma) at E: the table's (model, sigma, E) entry, else its
    (model, sigma) one, else that of the same model whose elongation max(sigma, 1/sigma) is nearest; NaN for
    a model without any."""
    table = PER_PARTICLE_STEP if table is None else table
    if E is not None and (model, sigma, E) in table:
        return table[(model, sigma, E)]
    if (model, sigma) in table:
        return table[(model, sigma)]
    elongation = max(sigma, 1 / sigma)
    same = [(abs(max(k[1], 1 / k[1]) - elongation), c) for k, c in table.items() if len(k) == 2 and k[0] == model]
    return min(same)[1] if same else math.nan


def estimated_cpu_s(job, table: dict | None = None) -> float:
    """np-1 CPU seconds of a job: particles x steps (fill, settle at its minimum, rotation) x the cost per
    particle-step of its model and shape."""
    v = spec.job_values(job)
    steps = math.ceil(spec.simulated_seconds(job) / spec.time_step(v))
    return v["N"] * steps * per_particle_step(str(v["model"]), float(v["sigma"]), table, float(v["E"]))
