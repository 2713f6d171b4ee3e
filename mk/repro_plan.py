"""The repro job list in run order: the stiffness check first, then, once it has chosen E, the minimal
conclusive set (the four headline claims' points) with as many seeds as the power analysis asks, then
the secondary claims' points (the energy claims' at the E chosen for them), then the stiffness check's
shapes once at the paper's 1 GPa, then (for a cluster) the rest of the paper's grid.

Seeds per point (seed_allocation): each headline point starts at verdicts.MIN_SEEDS seeds; then, one
seed at a time, the point (or all the points of a paired claim together) that raises the
power of the claims still short of POWER the most per CPU second gets another, until every headline
claim's "agrees" test reaches POWER at Holm's worst-case level ALPHA / 4, were the true contrast its
effect of interest, or its points have all of repro_jobs.SEEDS. The scatter is the between-seed scatter
of the headline statistic in the stiffness check, pooled over its shapes and every E (each its own group:
the levels do not count), since one E gives it only 6 degrees of freedom (a paired claim's per-bed
differences taken as uncorrelated: sqrt(2) times that scatter). Kept runs cost nothing, so the check's
own seeds count first. Costs: each shape's measured CPU per particle-step where a kept run has it
(mk/cost.py otherwise). Points of the secondary claims that no headline claim has get the most seeds
any headline point got.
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


def point_job(point, E: float, replicate: int):
    return repro_jobs.drum_job(point.sigma, point.paper_rpm, E, replicate, point.paper_D)


def minimal_set_cpu_h(kept: Path, E: float, seeds: dict) -> float:
    """Estimated CPU hours of the minimal set at E with seeds[point] seeds per point, beyond the kept runs."""
    costs = measured_costs(kept_table(kept))
    jobs = [point_job(p, E, k) for p in repro_claims.minimal_points() for k in range(1, seeds[p] + 1)]
    return (
        sum(cost.estimated_cpu_s(job, costs) for job in jobs if not (kept / job.name / "result.json").exists()) / 3600
    )


def claim_power(claim, scatter: float, seeds, alpha: float) -> float:
    """Power of a claim's "agrees" test with `seeds` seeds per point (a number, or a mapping from each of
    its points to its seeds) at a between-seed log SD `scatter` (a paired claim's per-bed differences
    taken as uncorrelated; a pair has as many beds as the fewer seeds of its two points),
    Welch-Satterthwaite degrees of freedom."""
    count = seeds.__getitem__ if isinstance(seeds, dict) else (lambda point: seeds)
    if claim.paired:
        beds = sum(min(count(high), count(low)) for high, low in claim.terms)
        standard_error = math.sqrt(2) * scatter / math.sqrt(beds)
        dof = beds - 1
    else:
        shares = [(w**2, count(point)) for point, w in claim.terms]
        variance = sum(w2 / n for w2, n in shares)
        standard_error = scatter * math.sqrt(variance)
        dof = variance**2 / sum(w2**2 / (n**2 * (n - 1)) for w2, n in shares)
    return Contrast(0.0, standard_error, dof).power(claim.effect, alpha)


def headline_claims() -> list:
    return [c for c in repro_claims.claims() if c.family == repro_claims.HEADLINE]


def seed_allocation(scatter: float, seed_cost) -> tuple[dict, float]:
    """Seeds per headline point (module docstring) and the least power of a headline claim with them
    (below POWER when even all the seeds do not reach it). seed_cost(point, replicate) is the CPU cost
    of that run, 0 for a kept one."""
    headline = headline_claims()
    alpha = verdicts.ALPHA / len(headline)
    most = len(repro_jobs.SEEDS)
    seeds = {point: verdicts.MIN_SEEDS for point in repro_claims.minimal_points()}

    def shortfall(allocation: dict) -> float:
        return sum(max(POWER - claim_power(c, scatter, allocation, alpha), 0.0) for c in headline)

    def raise_point(allocation: dict, point) -> dict:
        return {**allocation, point: allocation[point] + 1}

    def raise_beds(allocation: dict, claim) -> dict:
        # a paired claim pools its beds with equal weight per bed, so all its pairs get the same number of
        # beds, or its contrast would lean to the cheap shape's pair
        beds = min(min(allocation[high], allocation[low]) for high, low in claim.terms) + 1
        return {**allocation, **{p: max(allocation[p], beds) for p in claim.points()}}

    unpaired = dict.fromkeys(p for c in headline if not c.paired for p in c.points())
    moves = [lambda a, p=point: raise_point(a, p) for point in unpaired]
    moves += [lambda a, c=claim: raise_beds(a, c) for claim in headline if claim.paired]
    while (short := shortfall(seeds)) > 0:
        best, best_value = None, 0.0
        for move in moves:
            trial = move(seeds)
            if max(trial.values()) > most:
                continue
            gain = short - shortfall(trial)
            if gain <= 1e-12:
                continue
            price = sum(seed_cost(p, k) for p in trial for k in range(seeds[p] + 1, trial[p] + 1))
            value = math.inf if price <= 0 else gain / price
            if value > best_value:
                best, best_value = trial, value
        if best is None:
            break  # every claim short of POWER has all its seeds
        seeds = best
    if shortfall(seeds) == 0:
        seeds = pruned(seeds, shortfall, seed_cost, headline)
    return seeds, min(claim_power(c, scatter, seeds, alpha) for c in headline)


def pruned(seeds: dict, shortfall, seed_cost, headline: list) -> dict:
    """The greedy steps overshoot: takes back, dearest last seed first, every seed of a point of the
    unpaired claims that the power can do without (a paired claim's beds are left as they are)."""
    beds = {}
    for claim in headline:
        if claim.paired:
            count = min(min(seeds[high], seeds[low]) for high, low in claim.terms)
            beds.update({p: max(beds.get(p, 0), count) for p in claim.points()})
    floor = {p: max(verdicts.MIN_SEEDS, beds.get(p, 0)) for p in seeds}
    unpaired = dict.fromkeys(p for c in headline if not c.paired for p in c.points())
    changed = True
    while changed:
        changed = False
        for point in sorted(unpaired, key=lambda p: seed_cost(p, seeds[p]), reverse=True):
            if seeds[point] > floor[point] and shortfall(trial := {**seeds, point: seeds[point] - 1}) == 0:
                seeds, changed = trial, True
    return seeds


def planned_seeds(kept: Path, scatter: float, E: float) -> tuple[dict, float]:
    """seed_allocation at E, with this list's costs and its kept runs free."""
    costs = measured_costs(kept_table(kept))

    def seed_cost(point, replicate: int) -> float:
        job = point_job(point, E, replicate)
        return 0.0 if (kept / job.name / "result.json").exists() else cost.estimated_cpu_s(job, costs)

    return seed_allocation(scatter, seed_cost)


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
        seeds, _ = planned_seeds(kept, seed_scatter(table, decided.rate), mixing)
        most = max(seeds.values())
        for family in (repro_claims.HEADLINE, repro_claims.SECONDARY):  # the minimal set first
            for kind, E in decided.E.items():
                if E is None:
                    continue
                points = repro_claims.claim_points(family, kind)
                listed = [point_job(p, E, k) for p in points for k in range(1, seeds.get(p, most) + 1)]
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
