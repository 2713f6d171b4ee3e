"""A verdict per claim of the paper (mk/repro.py) from the finished replicate runs of its points.

Each Difference or Trend of a claim gives an estimate with its 95 % interval over the replicates
(postprocess.replicates); the claim agrees if all of them agree, disagrees if any disagrees, and is
inconclusive otherwise. A claim whose points have fewer than two finished replicates each has no
verdict yet.
"""

from __future__ import annotations

import math

import pandas as pd

from mk.repro_claims import PAPER_DIAMETERS, REPRO_SCALE, SEEDS, Claim, Difference, Trend
from postprocess.replicates import combined_verdict, difference_interval, slope_interval

BASE_D = PAPER_DIAMETERS[0] * REPRO_SCALE["diameter_factor"]
METRIC_LABELS = {
    "mixing_rate_per_s": "R_m (1/s)",
    "mean_translational_energy_J": "E_t (J)",
    "mean_rotational_energy_J": "E_r (J)",
    "packing": "packing fraction",
    "initial_packing_fraction": "C0",
    "surface_speed_m_per_s": "surface speed (m/s)",
    "zero_velocity_depth_m": "flowing-layer depth (m)",
    "flowing_layer_angle_deg": "angle of repose (deg)",
}
MIN_REPLICATES = 2  # an interval needs two


def point_label(point) -> str:
    v = point.variables
    parts = [f"σ {v['sigma']:g}"] if "sigma" in v else []
    parts += [f"{v['rpm']:g} rpm"] if "rpm" in v else []
    parts += [f"D {v['D'] * 1000:g} mm"] if "D" in v and v["D"] != BASE_D else []
    parts += [f"μ_r {v['mu_r']:g}"] if "mu_r" in v else []
    return ", ".join(parts) or point.name


def _values(table: pd.DataFrame, point, metric: str) -> pd.Series:
    rows = table[table["point"] == point.name]
    return pd.to_numeric(rows[metric], errors="coerce").dropna() if metric in rows else pd.Series(dtype=float)


def _number(x: float) -> str:
    return "–" if not math.isfinite(x) else f"{x:.3g}"


def evaluate_test(test, table: pd.DataFrame) -> dict:
    """One Difference or Trend: its text, estimate, interval and verdict (None without enough runs)."""
    label = METRIC_LABELS.get(test.metric, test.metric)
    if isinstance(test, Difference):
        a, b = _values(table, test.a, test.metric), _values(table, test.b, test.metric)
        text = f"{label}: [{point_label(test.a)}] − [{point_label(test.b)}]"
        counts = [len(a), len(b)]
        interval = difference_interval(a, b) if min(counts) >= 1 else None
    elif isinstance(test, Trend):
        rows = table[table["point"].isin([point.name for point in test.points])]
        text = f"slope of {label} against {test.x} over {len(test.points)} points from [{point_label(test.points[0])}]"
        counts = [len(_values(table, point, test.metric)) for point in test.points]
        usable = rows.dropna(subset=[test.metric, test.x]) if {test.metric, test.x} <= set(rows) else rows.iloc[:0]
        distinct = usable[test.x].nunique() if test.x in usable else 0
        interval = slope_interval(usable[test.x], usable[test.metric]) if distinct >= 2 else None
    else:
        raise TypeError(f"not a claim test: {test!r}")
    enough = min(counts) >= MIN_REPLICATES and interval is not None
    return dict(
        text=text,
        expected="> 0" if test.sign > 0 else "< 0",
        replicates=counts,
        estimate=interval.estimate if interval else math.nan,
        ci95_low=interval.low if interval else math.nan,
        ci95_high=interval.high if interval else math.nan,
        verdict=interval.verdict(test.sign) if enough else None,
    )


def evaluate_claim(claim: Claim, table: pd.DataFrame) -> dict:
    """The claim's row: its tests and their verdicts, the runs done, and the claim's verdict."""
    if "point" not in table:  # no finished job
        table = pd.DataFrame({"point": pd.Series(dtype=str)})
    tests = [evaluate_test(test, table) for test in claim.tests]
    needed = len(claim.points) * len(SEEDS)
    done = sum(min(len(table[table["point"] == point.name]), len(SEEDS)) for point in claim.points)
    if claim.no_verdict:
        verdict = f"no verdict: {claim.no_verdict}"
    elif not tests or any(test["verdict"] is None for test in tests):
        missing = [test["text"] for test in tests if test["verdict"] is None]
        verdict = (
            f"none yet: {done} of {needed} runs finished"
            if done < needed
            else f"no verdict: fewer than {MIN_REPLICATES} runs with a value for {'; '.join(missing)}"
        )
    else:
        verdict = combined_verdict([test["verdict"] for test in tests])
    return dict(
        claim=claim.name, statement=claim.statement, runs_done=done, runs_needed=needed, tests=tests, verdict=verdict
    )


def measured_text(row: dict) -> str:
    """The tests of a claim row as one table cell: estimate (95 % interval) [replicates], expected sign."""
    parts = []
    for test in row["tests"]:
        if not math.isfinite(test["estimate"]):
            parts.append(f"{test['text']}: not run")
            continue
        replicates = "/".join(str(n) for n in test["replicates"])
        parts.append(
            f"{test['text']} = {_number(test['estimate'])} ({_number(test['ci95_low'])} to "
            f"{_number(test['ci95_high'])}; n {replicates}; paper {test['expected']})"
        )
    return "<br>".join(parts) or "–"


def claims_table(claims: list[Claim], table: pd.DataFrame) -> pd.DataFrame:
    rows = [evaluate_claim(claim, table) for claim in claims]
    return pd.DataFrame(
        [
            dict(
                claim=row["claim"],
                paper=row["statement"],
                measured=measured_text(row),
                verdict=row["verdict"],
                runs=f"{row['runs_done']}/{row['runs_needed']}",
            )
            for row in rows
        ]
    )
