"""Verdicts on the paper's claims from the kept repro runs, and the stiffness decision.

Each claim's primary contrast (mk/repro_claims.py), with the sign the paper gives it, is tested three
ways at one-sided level ALPHA, with Holm's correction across the claims of its family:
  disagrees     the contrast is on the other side of zero from the paper's (p of ">= 0", Holm-adjusted,
                < ALPHA);
  contradicted  else it is shown below the minimum effect of interest (p of ">= effect" < ALPHA): the
                paper's effect, if any, is too small to matter (the verdict says when it is still shown
                on the paper's side of zero);
  agrees        else it is above zero on the paper's side (p of "<= 0" < ALPHA);
  inconclusive  none of these.
The 95 % interval shown is over the insertion seeds (the scatter between beds), not a run's bootstrap.
Power: of the "agrees" test at the Holm-corrected worst-case level ALPHA / m, were the true contrast
the effect of interest, with the standard error and degrees of freedom the finished runs give.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from mk import repro_analysis
from mk.repro_claims import (
    ENERGY,
    MIXING,
    STIFFNESS_METRICS,
    STIFFNESS_POINTS,
    STIFFNESS_REFERENCE_E,
    Claim,
    Point,
)
from postprocess.replicates import Contrast, holm, linear_contrast

ALPHA = 0.025  # one-sided; a two-sided 95 % interval
MIN_SEEDS = 2
SMALL_BUT_ON_THE_PAPERS_SIDE = "contradicted (on the paper's side of zero, but below the effect of interest)"


def point_rows(table: pd.DataFrame, point: Point, E: float) -> pd.DataFrame:
    if table.empty:
        return table
    match = (
        np.isclose(table["sigma"], point.sigma)
        & np.isclose(table["paper_rpm"], point.paper_rpm)
        & np.isclose(2 * table["D"], point.paper_D)
        & np.isclose(table["E"], E)
    )
    return table[match]


def log_values(rows: pd.DataFrame, metric: str) -> pd.Series:
    values = pd.to_numeric(rows[metric], errors="coerce") if metric in rows else pd.Series(dtype=float)
    values = values[np.isfinite(values) & (values > 0)]
    return np.log(values)


def contrast(claim: Claim, table: pd.DataFrame, E: float, rate: str) -> tuple[Contrast | None, list[int]]:
    """The claim's primary contrast over the finished seeds, and the seeds (or beds) per term; None when
    a term has fewer than MIN_SEEDS."""
    metric = rate if claim.metric == "rate" else claim.metric
    if claim.paired:
        # per pair the bed's own differences; the claim is the mean of the pairs' mean differences, each pair
        # with its own scatter (Welch), so a pair of quiet, dear beds needs fewer of them than a noisy one
        differences, counts = [], []
        for high, low in claim.terms:
            a = point_rows(table, high, E).set_index("bed")
            b = point_rows(table, low, E).set_index("bed")
            shared = a.index.intersection(b.index)
            d = (log_values(a.loc[shared], metric) - log_values(b.loc[shared], metric)).dropna()
            differences.append(d.to_numpy())
            counts.append(len(d))
        if min(counts) < MIN_SEEDS:
            return None, counts
        return linear_contrast(differences, [1.0 / len(differences)] * len(differences)), counts
    samples = [log_values(point_rows(table, point, E), metric) for point, _ in claim.terms]
    counts = [len(s) for s in samples]
    if min(counts) < MIN_SEEDS:
        return None, counts
    return linear_contrast(samples, [w for _, w in claim.terms]), counts


def verdict_table(claims: list[Claim], table: pd.DataFrame, stiffness: dict, rate: str) -> pd.DataFrame:
    """One row per claim: contrast (log), its 95 % interval over seeds, as a ratio, the three p-values
    Holm-adjusted within the family, the verdict and the power reached. stiffness: the adopted E of each
    choice (MIXING, ENERGY), None where not decided; a claim runs at its choice's E."""
    rows = []
    for claim in claims:
        E = stiffness.get(claim.stiffness)
        found, counts = contrast(claim, table, E, rate) if E is not None else (None, [])
        row = dict(
            claim=claim.name,
            family=claim.family,
            figure=claim.figure,
            statement=claim.statement,
            contrast=claim.contrast_text,
            metric=rate if claim.metric == "rate" else claim.metric,
            paper_sign=claim.sign,
            effect_of_interest=claim.effect,
            seeds=" ".join(str(n) for n in counts),
            E=E,
        )
        if found is None:
            row.update(estimate=math.nan, ci95_low=math.nan, ci95_high=math.nan, p_agree=math.nan)
            row.update(p_disagree=math.nan, p_small=math.nan, power=math.nan)
        else:
            interval = found.interval()
            oriented = Contrast(claim.sign * found.estimate, found.standard_error, found.dof)
            row.update(estimate=found.estimate, ci95_low=interval.low, ci95_high=interval.high)
            row.update(
                p_agree=oriented.p_greater(0.0),
                p_disagree=oriented.p_less(0.0),
                p_small=oriented.p_less(claim.effect),
                power=math.nan,
                _oriented=oriented,
            )
        rows.append(row)
    result = pd.DataFrame(rows)
    for members in result.groupby("family").groups.values():
        members = list(members)
        # the whole family is corrected for from the start: a claim without runs yet counts as p = 1, so a
        # verdict cannot be lost when the family's other claims get theirs
        for column in ("p_agree", "p_disagree", "p_small"):
            values = result.loc[members, column]
            adjusted = holm(values.fillna(1.0).tolist())
            result.loc[members, f"{column}_holm"] = np.where(values.notna(), adjusted, np.nan)
        for index in members:
            oriented = result.at[index, "_oriented"] if "_oriented" in result else None
            if isinstance(oriented, Contrast):
                effect = result.at[index, "effect_of_interest"]
                result.at[index, "power"] = oriented.power(effect, ALPHA / len(members))
    result["verdict"] = [verdict(row) for _, row in result.iterrows()]
    result["ratio"] = np.exp(result["estimate"])
    result["ratio_ci95_low"], result["ratio_ci95_high"] = np.exp(result["ci95_low"]), np.exp(result["ci95_high"])
    return result.drop(columns=[c for c in ("_oriented",) if c in result])


def verdict(row) -> str:
    if row["E"] is None or not math.isfinite(row["E"]):
        return "none yet: its E is not decided"
    if not math.isfinite(row["p_agree"]):
        return f"none yet: seeds per term {row['seeds']} (at least {MIN_SEEDS} each)"
    if row["p_disagree_holm"] < ALPHA:
        return "disagrees"
    if row["p_small_holm"] < ALPHA:
        return SMALL_BUT_ON_THE_PAPERS_SIDE if row["p_agree_holm"] < ALPHA else "contradicted"
    if row["p_agree_holm"] < ALPHA:
        return "agrees"
    return "inconclusive"


# ---------------------------------------------------------------- the stiffness decision


def stiffness_table(table: pd.DataFrame, rate: str, energies: tuple[float, ...]) -> pd.DataFrame:
    """Per shape, E and metric: mean and 95 % interval of the difference from STIFFNESS_REFERENCE_E over
    seeds (log ratio for rates), the between-seed standard deviation, and whether it agrees: the interval
    holds zero and the difference is within one between-seed standard deviation. Only the check's own
    runs count (repro_analysis.stiffness_check_runs)."""
    table = repro_analysis.stiffness_check_runs(table)
    rows = []
    for point in STIFFNESS_POINTS:
        reference = point_rows(table, point, STIFFNESS_REFERENCE_E)
        for E in energies:
            rows_E = point_rows(table, point, E)
            for name, logarithmic, kind in STIFFNESS_METRICS:
                metric = rate if name == "rate" else name
                pick = log_values if logarithmic else _plain
                a, b = pick(rows_E, metric), pick(reference, metric)
                row = dict(sigma=point.sigma, E=E, kind=kind, metric=metric, scale="log" if logarithmic else "plain")
                # seeds: the runs; a run whose metric is missing (t90 never reached, say) counts, so that one such
                # run does not hold the decision back for ever; the contrast uses the values there are
                row.update(seeds=len(rows_E), reference_seeds=len(reference), values=len(a), reference_values=len(b))
                row.update(mean=_mean(rows_E, metric))
                if len(a) >= MIN_SEEDS and len(b) >= MIN_SEEDS and E != STIFFNESS_REFERENCE_E:
                    found = linear_contrast([a, b], [1.0, -1.0])
                    interval = found.interval()
                    scatter = math.sqrt((a.var(ddof=1) + b.var(ddof=1)) / 2)
                    agrees = interval.low <= 0 <= interval.high and abs(found.estimate) <= scatter
                    row.update(difference=found.estimate, ci95_low=interval.low, ci95_high=interval.high)
                    row.update(seed_sd=scatter, agrees=agrees)
                rows.append(row)
    return pd.DataFrame(rows)


def _plain(rows: pd.DataFrame, metric: str) -> pd.Series:
    values = pd.to_numeric(rows[metric], errors="coerce") if metric in rows else pd.Series(dtype=float)
    return values[np.isfinite(values)]


def _mean(rows: pd.DataFrame, metric: str) -> float:
    values = _plain(rows, metric)
    return float(values.mean()) if len(values) else math.nan


def adopted_stiffness(stiffness: pd.DataFrame, required_seeds: int, kind: str = MIXING) -> float | None:
    """The softest E whose every metric of `kind` agrees with the reference for every shape, each compared
    with at least required_seeds seeds on both sides; None until the check has them."""
    stiffness = stiffness[stiffness["kind"] == kind] if len(stiffness) else stiffness
    candidates = sorted(e for e in stiffness["E"].unique() if e < STIFFNESS_REFERENCE_E) if len(stiffness) else []
    for E in candidates:
        rows = stiffness[stiffness["E"] == E]
        runs = pd.concat([rows["seeds"], rows["reference_seeds"]])
        values = pd.concat([rows["values"], rows["reference_values"]])
        if len(rows) == 0 or (runs < required_seeds).any() or (values < MIN_SEEDS).any():
            return None  # not all its runs yet, or a metric with too few values to compare
        if rows["agrees"].fillna(False).astype(bool).all():
            return float(E)
    return STIFFNESS_REFERENCE_E if candidates else None  # no softer E agrees: the reference's own


def adopted(stiffness: pd.DataFrame, required_seeds: int) -> dict:
    """The adopted E of each choice (MIXING, ENERGY), None where not decided yet."""
    return {kind: adopted_stiffness(stiffness, required_seeds, kind) for kind in (MIXING, ENERGY)}
