"""Replicate runs: pooled means and the contrasts between points, with their intervals over the
replicates, one-sided tests, Holm's multiplicity correction and power.

Runs of one point (the same deck and variables, different insertion seeds) are independent samples, so
the interval of a mean is Student-t over the replicates; a linear contrast of point means (a difference,
or a pooled sum over several points) has the unequal-variance standard error with Welch-Satterthwaite
degrees of freedom; points that share their beds give one sample of per-bed differences (paired), which
enters a linear contrast as a sample of its own. Verdicts built on these: mk/verdicts.py.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd
from scipy import stats

from .repose import mean_ci95


@dataclass(frozen=True)
class Interval:
    estimate: float
    low: float  # 95 % interval; NaN when the samples cannot give one
    high: float


def _finite(values: Sequence[float], what: str) -> np.ndarray:
    values = np.asarray(values, dtype=float)
    values = values[np.isfinite(values)]
    if values.size == 0:
        raise ValueError(f"{what}: no finite values")
    return values


def mean_interval(values: Sequence[float]) -> Interval:
    return Interval(*mean_ci95(values))


def pool(table: pd.DataFrame, by: str, metrics: Sequence[str]) -> pd.DataFrame:
    """Per value of ``by``: for each metric present, the number of finite replicate values (``<m>_n``),
    their mean and Student-t 95 % interval (``<m>_mean``, ``<m>_ci95_low``, ``<m>_ci95_high``)."""
    rows = []
    for key, group in table.groupby(by, sort=True):
        row = {by: key}
        for metric in metrics:
            if metric not in group:
                continue
            values = pd.to_numeric(group[metric], errors="coerce").dropna()
            row[f"{metric}_n"] = len(values)
            if len(values):
                interval = mean_interval(values)
                row.update(
                    {
                        f"{metric}_mean": interval.estimate,
                        f"{metric}_ci95_low": interval.low,
                        f"{metric}_ci95_high": interval.high,
                    }
                )
        rows.append(row)
    return pd.DataFrame(rows)


# ---------------------------------------------------------------- contrasts, multiplicity and power


@dataclass(frozen=True)
class Contrast:
    """An estimate with its standard error and degrees of freedom (Student-t)."""

    estimate: float
    standard_error: float
    dof: float

    def interval(self, level: float = 0.95) -> Interval:
        if not (self.dof > 0 and np.isfinite(self.standard_error)):
            return Interval(self.estimate, float("nan"), float("nan"))
        half = float(stats.t.ppf(0.5 + level / 2, self.dof) * self.standard_error)
        return Interval(self.estimate, self.estimate - half, self.estimate + half)

    def _known(self) -> bool:
        """Whether the test statistic is defined: some degrees of freedom and a finite standard error."""
        return self.dof > 0 and np.isfinite(self.standard_error) and self.standard_error >= 0

    def p_greater(self, threshold: float = 0.0) -> float:
        """One-sided p of H0: true value <= threshold (small: the value exceeds it). Samples without
        scatter (standard error 0) decide it for certain."""
        if not self._known():
            return float("nan")
        if self.standard_error == 0:
            return 0.0 if self.estimate > threshold else 1.0
        return float(stats.t.sf((self.estimate - threshold) / self.standard_error, self.dof))

    def p_less(self, threshold: float = 0.0) -> float:
        """One-sided p of H0: true value >= threshold (small: the value is below it)."""
        if not self._known():
            return float("nan")
        if self.standard_error == 0:
            return 0.0 if self.estimate < threshold else 1.0
        return float(stats.t.cdf((self.estimate - threshold) / self.standard_error, self.dof))

    def power(self, effect: float, alpha: float) -> float:
        """Power of the one-sided test p_greater(0) < alpha when the true value is `effect`, with this
        standard error and these degrees of freedom (noncentral t)."""
        if not self._known():
            return float("nan")
        if self.standard_error == 0:
            return 1.0 if effect > 0 else 0.0
        critical = stats.t.ppf(1 - alpha, self.dof)
        return float(stats.nct.sf(critical, self.dof, effect / self.standard_error))


def linear_contrast(samples: Sequence[Sequence[float]], weights: Sequence[float]) -> Contrast:
    """sum_j w_j mean(sample_j) over independent samples, with the standard error of unequal variances
    and Welch-Satterthwaite degrees of freedom (dof NaN if a sample has fewer than 2 values)."""
    if len(samples) != len(weights) or not samples:
        raise ValueError("linear_contrast: one weight per sample")
    samples = [_finite(s, f"contrast sample {k}") for k, s in enumerate(samples)]
    estimate = float(sum(w * s.mean() for w, s in zip(weights, samples, strict=True)))
    if min(s.size for s in samples) < 2:
        return Contrast(estimate, float("nan"), float("nan"))
    parts = [w**2 * s.var(ddof=1) / s.size for w, s in zip(weights, samples, strict=True)]
    variance = float(sum(parts))
    if variance == 0:
        return Contrast(estimate, 0.0, float("inf"))
    dof = variance**2 / sum(p**2 / (s.size - 1) for p, s in zip(parts, samples, strict=True))
    return Contrast(estimate, float(np.sqrt(variance)), float(dof))


def holm(p_values: Sequence[float]) -> list[float]:
    """Holm's step-down adjusted p-values (NaN stays NaN and does not count as a test): the k-th smallest
    of m is multiplied by m - k + 1, made non-decreasing and capped at 1."""
    p = np.asarray(p_values, dtype=float)
    tested = np.flatnonzero(np.isfinite(p))
    adjusted = np.full(p.shape, np.nan)
    order = tested[np.argsort(p[tested], kind="stable")]
    running = 0.0
    for rank, index in enumerate(order):
        running = max(running, min(1.0, (len(order) - rank) * p[index]))
        adjusted[index] = running
    return adjusted.tolist()
