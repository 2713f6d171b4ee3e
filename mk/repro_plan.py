"""The repro job list in run order: the stiffness check first, then, once it has chosen E, the minimal
conclusive set (the four headline claims' points) with as many seeds as the power analysis asks, then
the secondary claims' points (the energy claims' at the E chosen for them), then the stiffness check's
shapes once at the paper's 1 GPa, then (for a cluster) the rest of the paper's grid.

Seeds per point: the fewest (at least verdicts.MIN_SEEDS, at most all of repro_jobs.SEEDS) with which
every headline claim's "agrees" test reaches POWER at Holm's worst-case level ALPHA / 4, were the true
contrast its effect of interest, at the between-seed scatter of the headline statistic that the
stiffness check measured at the chosen E (a paired claim's per-bed differences taken as uncorrelated:
sqrt(2) times that scatter). Costs: each shape's measured CPU per particle-step where a kept run has it
(mk/cost.py otherwise).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from mk import cost, repro_analysis, repro_claims, repro_jobs, spec, verdicts
from postprocess.replicates import Contrast

POWER = 0.8
PAPER_SIGMAS = (0.25, 0.5, 0.75, 1.0, 1.5, 2.0, 2.5, 3.0)
PAPER_RPMS = (20, 30, 40, 50)


def kept_table(kept: Path) -> pd.DataFrame:
    return repro_analysis.results_table(kept) if any(kept.glob("*/result.json")) else pd.DataFrame()


COST_PROBE = spec.REPO / "docs" / "repro" / "cost_probe.csv"


def measured_costs(table: pd.DataFrame, probes: Path = COST_PROBE) -> dict:
    """cost.PER_PARTICLE_STEP with each (model, sigma) that a cost probe measured, then each that has
    kept runs, replaced by those measurements (the kept runs' median)."""
    measured = dict(cost.PER_PARTICLE_STEP)
    if probes.exists():
        for _, row in pd.read_csv(probes).iterrows():
            measured[(row["model"], float(row["sigma"]))] = float(row["cpu_per_particle_step_s"])
    if len(table):
        for (model, sigma), rows in table.groupby(["model", "sigma"]):
            measured[(model, float(sigma))] = float(rows["cpu_per_particle_step_s"].median())
    return measured


@dataclass(frozen=True)
class Decision:
    """What the kept runs decide before any claim: the headline rate statistic (and the scatter table it
    was chosen from), the stiffness check's table, and the adopted E of each choice (None if not yet)."""

    rate: str
    scatter: pd.DataFrame
    stiffness: pd.DataFrame
    E: dict


def decision(table: pd.DataFrame) -> Decision:
    rate, scatter = repro_analysis.headline_statistic(table)
    stiffness = verdicts.stiffness_table(table, rate, (*repro_jobs.STIFFNESS_E, repro_jobs.PAPER_E))
    return Decision(rate, scatter, stiffness, verdicts.adopted(stiffness, repro_jobs.STIFFNESS_SEEDS))


def seed_scatter(table: pd.DataFrame, rate: str, E: float | None = None) -> float:
    """Pooled between-seed standard deviation of log(rate) over the stiffness points at E (every E of
    the check, each its own group, when E is None: the scatter measured so far)."""
    energies = [E] if E is not None else sorted(set(table["E"])) if len(table) else []
    groups = []
    for point in repro_claims.STIFFNESS_POINTS:
        for value in energies:
            values = verdicts.log_values(verdicts.point_rows(table, point, value), rate)
            if len(values) >= 2:
                groups.append(values.to_numpy())
    return repro_analysis.pooled_log_sd(groups)


def minimal_set_cpu_h(kept: Path, E: float, seeds: int) -> float:
    """Estimated CPU hours of the minimal set at E with `seeds` seeds per point, beyond the kept runs."""
    costs = measured_costs(kept_table(kept))
    jobs = [
        repro_jobs.drum_job(p.sigma, p.paper_rpm, E, k, p.paper_D)
        for p in repro_claims.minimal_points()
        for k in range(1, seeds + 1)
    ]
    return (
        sum(cost.estimated_cpu_s(job, costs) for job in jobs if not (kept / job.name / "result.json").exists()) / 3600
    )


def claim_power(claim, scatter: float, seeds: int, alpha: float) -> float:
    """Power of a claim's "agrees" test with `seeds` seeds per point at a between-seed log SD `scatter`
    (a paired claim's per-bed differences taken as uncorrelated), Welch-Satterthwaite degrees of freedom."""
    if claim.paired:
        standard_error = math.sqrt(2) * scatter / math.sqrt(seeds * len(claim.terms))
        dof = seeds * len(claim.terms) - 1
    else:
        weights = [w for _, w in claim.terms]
        standard_error = scatter * math.sqrt(sum(w**2 for w in weights) / seeds)
        dof = sum(w**2 for w in weights) ** 2 * (seeds - 1) / sum(w**4 for w in weights)
    return Contrast(0.0, standard_error, dof).power(claim.effect, alpha)


def seeds_for_power(scatter: float) -> tuple[int, float]:
    """The fewest seeds per point (at most all of SEEDS) with which every headline claim reaches POWER,
    and the least power among them with that many (below POWER when even all the seeds do not reach it)."""
    headline = [c for c in repro_claims.claims() if c.family == repro_claims.HEADLINE]
    alpha = verdicts.ALPHA / len(headline)
    for seeds in range(verdicts.MIN_SEEDS, len(repro_jobs.SEEDS) + 1):
        least = min(claim_power(c, scatter, seeds, alpha) for c in headline)
        if least >= POWER:
            return seeds, least
    return len(repro_jobs.SEEDS), least


def job_list(kept: Path, grid: bool = False, grid_E: float | None = None) -> list:
    """The run order (see the module docstring); grid: the whole paper grid after it, at grid_E, else at
    the adopted E, else at the stiffness check's reference."""
    table = kept_table(kept)
    costs = measured_costs(table)

    def estimate(job):
        return cost.estimated_cpu_s(job, costs)

    jobs = repro_jobs.cheapest_first(repro_jobs.stiffness_jobs(), estimate)
    decided = decision(table)
    mixing = decided.E[repro_claims.MIXING]
    if mixing is not None:
        seeds, _ = seeds_for_power(seed_scatter(table, decided.rate, mixing))
        for family in (repro_claims.HEADLINE, repro_claims.SECONDARY):  # the minimal set first
            for kind, E in decided.E.items():
                if E is None:
                    continue
                points = repro_claims.claim_points(family, kind)
                listed = [
                    repro_jobs.drum_job(p.sigma, p.paper_rpm, E, k, p.paper_D)
                    for p in points
                    for k in range(1, seeds + 1)
                ]
                jobs += repro_jobs.cheapest_first(listed, estimate)
    jobs += repro_jobs.cheapest_first(repro_jobs.paper_stiffness_jobs(), estimate)
    if grid:
        E = grid_E or mixing or repro_claims.STIFFNESS_REFERENCE_E
        points = [(s, rpm, repro_jobs.PAPER_D) for s in PAPER_SIGMAS for rpm in PAPER_RPMS]
        points += [(s, 30, d) for s in (1.0, 1.5) for d in repro_jobs.PAPER_DIAMETERS[1:]]
        jobs += [repro_jobs.drum_job(s, rpm, E, k, d) for s, rpm, d in points for k in range(1, 6)]
    unique = {}
    for job in jobs:
        unique.setdefault(job.name, job)
    return list(unique.values())


def plan_table(jobs: list, kept: Path) -> pd.DataFrame:
    from mk import spec

    costs = measured_costs(kept_table(kept))
    rows = []
    for k, job in enumerate(jobs):
        v = spec.job_values(job)
        rows.append(
            dict(
                index=k,
                name=job.name,
                sigma=v["sigma"],
                paper_rpm=repro_jobs.paper_rpm(job),
                rpm=v["rpm"],
                E=v["E"],
                dt=spec.time_step(v),
                simulated_s=spec.simulated_seconds(job),
                cpu_h=cost.estimated_cpu_s(job, costs) / 3600,
                done=(kept / job.name / "result.json").exists(),
            )
        )
    table = pd.DataFrame(rows)
    table["cumulative_cpu_h"] = np.cumsum(table["cpu_h"])
    return table
