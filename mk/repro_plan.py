"""The repro job list in run order: the stiffness check first, then, once it has chosen E, the minimal
conclusive set (the four headline claims' points) with as many seeds as the power analysis asks, claim by
claim, the one with the least CPU left first (claims_first), then
the secondary claims' points (the energy claims' at the E chosen for them), then the stiffness check's
shapes once at the paper's 1 GPa, then (for a cluster) the rest of the paper's grid.

Seeds per point (seed_allocation): each headline point starts at MIN_OWN_SEEDS seeds; then, one
seed at a time, the point (or the two points of a paired claim's pair, one bed) that raises the
power of the claims still short of POWER the most per CPU second gets another, until every headline
claim's "agrees" test reaches POWER at Holm's worst-case level ALPHA / 4, were the true contrast its
effect of interest, or its points have all of repro_jobs.SEEDS. Each point has its own between-seed
scatter (point_scatters): the pooled log SD of the headline statistic over the kept runs of its shape
class, spheres (sigma 1) or spheroids, every point and E of the class its own group (the levels do not
count), or the point's own SD where it has MIN_OWN_SEEDS seeds and that is larger. The verdicts' Welch
contrast weighs each point by its own variance, and the spheres scatter three times as much as the
spheroids, so the classes are kept apart. The scatter is re-estimated as seeds come in; only the scatter,
not the effect, steers the seeds (an internal pilot: the test's level holds). Kept runs cost nothing, so
their seeds count first. Costs: each shape's measured CPU per particle-step where a kept run has it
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
    kept runs, replaced by those measurements (the kept runs' median), and each (model, sigma, E) of the
    kept runs (their median at that E). A probed shape without runs at an E gets its probe scaled by how
    the cost per particle-step of the model's shapes that have runs at both E changed between the probe's
    E and that E (the median ratio; it falls as E rises)."""
    measured = dict(cost.PER_PARTICLE_STEP)
    probed = pd.read_csv(probes) if probes.exists() else pd.DataFrame()
    for _, row in probed.iterrows():
        measured[(row["model"], float(row["sigma"]))] = float(row["cpu_per_particle_step_s"])
    if len(table):
        for (model, sigma), rows in table.groupby(["model", "sigma"]):
            measured[(model, float(sigma))] = float(rows["cpu_per_particle_step_s"].median())
        by_e = table.groupby(["model", "sigma", "E"])["cpu_per_particle_step_s"].median()
        for (model, sigma, E), value in by_e.items():
            measured[(model, float(sigma), float(E))] = float(value)
        for _, row in probed.iterrows():
            model, sigma, probe_E = row["model"], float(row["sigma"]), float(row["E"])
            for E in sorted(set(table["E"])):
                ratios = [
                    by_e[(m, s, E)] / by_e[(m, s, probe_E)]
                    for (m, s, e) in by_e.index
                    if m == model and e == E and (m, s, probe_E) in by_e.index
                ]
                if ratios and (model, sigma, float(E)) not in measured:
                    measured[(model, sigma, float(E))] = float(row["cpu_per_particle_step_s"]) * float(
                        np.median(ratios)
                    )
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


SPHERES, SPHEROIDS = "spheres", "spheroids"
MIN_OWN_SEEDS = 3  # every point gets 3 seeds at least, from which its own SD counts (2 degrees of freedom)


def shape_class(sigma: float) -> str:
    return SPHERES if math.isclose(sigma, 1.0) else SPHEROIDS


def _log_groups(table: pd.DataFrame, rate: str) -> dict:
    """The log values of `rate` per (sigma, paper_rpm, D, E) of the kept runs, each with at least 2."""
    if table.empty or rate not in table:
        return {}
    groups = {}
    for key, rows in table.groupby(["sigma", "paper_rpm", "D", "E"]):
        values = verdicts.log_values(rows, rate)
        if len(values) >= 2:
            groups[key] = values.to_numpy()
    return groups


def class_scatter(table: pd.DataFrame, rate: str) -> dict:
    """Pooled between-seed log SD of `rate` per shape class over every point and E of the kept runs (each
    its own group); NaN for a class without a group of 2 seeds."""
    groups = _log_groups(table, rate)
    return {
        name: repro_analysis.pooled_log_sd([g for (sigma, *_), g in groups.items() if shape_class(sigma) == name])
        for name in (SPHERES, SPHEROIDS)
    }


def point_scatters(table: pd.DataFrame, rate: str, points, E: float) -> dict:
    """Each point's planning scatter at E: its class's pooled SD (class_scatter; a class without one takes the
    other's), or the point's own SD at E where it has MIN_OWN_SEEDS seeds and that is larger."""
    pooled = class_scatter(table, rate)
    known = [v for v in pooled.values() if math.isfinite(v)]
    fallback = max(known) if known else math.nan
    scatters = {}
    for point in points:
        value = pooled[shape_class(point.sigma)]
        value = value if math.isfinite(value) else fallback
        own = verdicts.log_values(verdicts.point_rows(table, point, E), rate)
        scatters[point] = float(np.fmax(value, own.std(ddof=1))) if len(own) >= MIN_OWN_SEEDS else value
    return scatters


def point_job(point, E: float, replicate: int):
    return repro_jobs.drum_job(point.sigma, point.paper_rpm, E, replicate, point.paper_D)


def minimal_set_cpu_h(kept: Path, E: float, seeds: dict) -> float:
    """Estimated CPU hours of the minimal set at E with seeds[point] seeds per point, beyond the kept runs."""
    costs = measured_costs(kept_table(kept))
    jobs = [point_job(p, E, k) for p in repro_claims.minimal_points() for k in range(1, seeds[p] + 1)]
    return (
        sum(cost.estimated_cpu_s(job, costs) for job in jobs if not (kept / job.name / "result.json").exists()) / 3600
    )


def claim_power(claim, scatter, seeds, alpha: float) -> float:
    """Power of a claim's "agrees" test with `seeds` seeds per point (a number, or a mapping from each of
    its points to its seeds) at a between-seed log SD `scatter` (a number, or a mapping from each point
    to its own), with the verdicts' standard error and Welch-Satterthwaite degrees of freedom. A paired
    claim is the mean of its pairs' mean per-bed differences (verdicts.contrast), a pair having as many
    beds as the fewer seeds of its two points and its differences a variance of 2 SD^2 (uncorrelated)."""
    count = seeds.__getitem__ if isinstance(seeds, dict) else (lambda point: seeds)
    sd = scatter.__getitem__ if isinstance(scatter, dict) else (lambda point: scatter)
    if claim.paired:
        weight2 = 1.0 / len(claim.terms) ** 2
        terms = [
            (weight2 * 2.0 * max(sd(high), sd(low)) ** 2, min(count(high), count(low))) for high, low in claim.terms
        ]
    else:
        terms = [(w**2 * sd(point) ** 2, count(point)) for point, w in claim.terms]
    parts = [(wv / n, n) for wv, n in terms]  # each term's share of the contrast's variance
    variance = sum(part for part, _ in parts)
    if variance == 0:
        return Contrast(0.0, 0.0, math.inf).power(claim.effect, alpha)  # no scatter: the test cannot miss
    dof = variance**2 / sum(part**2 / (n - 1) for part, n in parts)
    return Contrast(0.0, math.sqrt(variance), dof).power(claim.effect, alpha)


def headline_claims() -> list:
    return [c for c in repro_claims.claims() if c.family == repro_claims.HEADLINE]


def seed_allocation(scatter, seed_cost) -> tuple[dict, float]:
    """Seeds per headline point (module docstring) and the least power of a headline claim with them
    (below POWER when even all the seeds do not reach it). scatter: a log SD, or one per point
    (point_scatters); seed_cost(point, replicate) is the CPU cost of that run, 0 for a kept one."""
    headline = headline_claims()
    alpha = verdicts.ALPHA / len(headline)
    most = len(repro_jobs.SEEDS)
    seeds = {point: MIN_OWN_SEEDS for point in repro_claims.minimal_points()}

    def shortfall(allocation: dict) -> float:
        return sum(max(POWER - claim_power(c, scatter, allocation, alpha), 0.0) for c in headline)

    def raise_unit(allocation: dict, unit: tuple) -> dict:
        # a pair's two points grow together: its beds are the fewer seeds of the two
        beds = min(allocation[p] for p in unit) + 1
        return {**allocation, **{p: max(allocation[p], beds) for p in unit}}

    moves = [lambda a, u=unit: raise_unit(a, u) for unit in allocation_units(headline)]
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


def allocation_units(headline: list) -> list[tuple]:
    """What gets seeds together: each point of an unpaired claim alone, and each pair of a paired claim."""
    units = dict.fromkeys((p,) for c in headline if not c.paired for p in c.points())
    units.update(dict.fromkeys(tuple(pair) for c in headline if c.paired for pair in c.terms))
    return list(units)


def pruned(seeds: dict, shortfall, seed_cost, headline: list) -> dict:
    """The greedy steps overshoot: takes back, dearest last seed first, every seed of a point (or a bed of
    a pair) that the power can do without, down to MIN_OWN_SEEDS."""
    changed = True
    while changed:
        changed = False
        units = sorted(allocation_units(headline), key=lambda u: sum(seed_cost(p, seeds[p]) for p in u), reverse=True)
        for unit in units:
            beds = min(seeds[p] for p in unit)
            if beds > MIN_OWN_SEEDS:
                trial = {**seeds, **{p: seeds[p] - 1 for p in unit if seeds[p] == beds}}
                if shortfall(trial) == 0:
                    seeds, changed = trial, True
    return seeds


def planned_seeds(kept: Path, scatter, E: float) -> tuple[dict, float]:
    """seed_allocation at E (scatter: a log SD, or one per point), with this list's costs and its kept runs
    free."""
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
        seeds, _ = planned_seeds(
            kept, point_scatters(table, decided.rate, repro_claims.minimal_points(), mixing), mixing
        )
        most = max(seeds.values())
        for family in (repro_claims.HEADLINE, repro_claims.SECONDARY):  # the minimal set first
            for kind, E in decided.E.items():
                if E is None:
                    continue
                points = repro_claims.claim_points(family, kind)
                listed = [(p, point_job(p, E, k)) for p in points for k in range(1, seeds.get(p, most) + 1)]
                if family == repro_claims.HEADLINE:
                    jobs += claims_first(listed, headline_claims(), estimate, kept)
                else:
                    jobs += repro_jobs.cheapest_first([job for _, job in listed], estimate)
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


def claims_first(listed: list, claims: list, estimate, kept: Path) -> list:
    """The headline claims' jobs (listed: (point, job) pairs), the claim with the least CPU left to run first,
    so that a verdict comes as soon as it can; each claim's jobs cheapest first (round-robin over seeds), and
    a job an earlier claim lists is not listed again. Points of no claim come last."""

    def left(claim) -> float:
        points = claim.points()
        return sum(estimate(job) for p, job in listed if p in points and not (kept / job.name / "result.json").exists())

    ordered, seen = [], set()
    for claim in sorted(claims, key=left) + [None]:
        mine = [job for p, job in listed if (claim is None or p in claim.points()) and job.name not in seen]
        ordered += repro_jobs.cheapest_first(mine, estimate)
        seen.update(job.name for job in mine)
    return ordered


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
