"""postprocess.replicates: intervals over replicate runs, against textbook values, and the verdicts."""

import math

import numpy as np
import pandas as pd
import pytest

from postprocess.replicates import (
    AGREES,
    DISAGREES,
    INCONCLUSIVE,
    Interval,
    combined_verdict,
    difference_interval,
    mean_interval,
    pool,
    slope_interval,
)

T_975 = {2: 4.302653, 4: 2.776445}  # Student-t quantiles (tables)


def test_mean_of_three_replicates_has_the_student_t_interval():
    interval = mean_interval([1.0, 2.0, 3.0])  # sd 1
    assert interval.estimate == 2.0
    assert interval.high - 2.0 == pytest.approx(T_975[2] / math.sqrt(3), rel=1e-6)


def test_welch_difference_of_equal_spread_samples_has_the_pooled_t_interval():
    interval = difference_interval([1.0, 2.0, 3.0], [4.0, 5.0, 6.0])  # se sqrt(2/3), 4 dof
    assert interval.estimate == -3.0
    assert interval.high + 3.0 == pytest.approx(T_975[4] * math.sqrt(2 / 3), rel=1e-6)


def test_slope_of_an_exact_line_is_exact_and_noise_widens_it():
    x = np.array([20.0, 30.0, 40.0, 50.0] * 3)
    exact = slope_interval(x, 0.01 * x + 0.2)
    assert exact.estimate == pytest.approx(0.01) and exact.high - exact.low < 1e-8  # rounding only
    noisy = slope_interval(x, 0.01 * x + 0.2 + np.tile([0.02, -0.02, 0.01, -0.01], 3))
    assert noisy.low < 0.01 < noisy.high


def test_an_interval_agrees_only_when_it_lies_wholly_on_the_claimed_side():
    assert Interval(1.0, 0.5, 1.5).verdict(+1) == AGREES
    assert Interval(1.0, 0.5, 1.5).verdict(-1) == DISAGREES
    assert Interval(0.2, -0.1, 0.5).verdict(+1) == INCONCLUSIVE
    assert Interval(0.2, math.nan, math.nan).verdict(+1) == INCONCLUSIVE
    with pytest.raises(ValueError, match="sign must be"):
        Interval(0.0, -1.0, 1.0).verdict(0)


def test_a_claim_disagrees_if_any_comparison_does_and_agrees_only_if_all_do():
    assert combined_verdict([AGREES, AGREES]) == AGREES
    assert combined_verdict([AGREES, INCONCLUSIVE]) == INCONCLUSIVE
    assert combined_verdict([AGREES, DISAGREES, INCONCLUSIVE]) == DISAGREES
    with pytest.raises(ValueError, match="no comparisons"):
        combined_verdict([])


def test_single_values_give_estimates_without_intervals():
    assert math.isnan(mean_interval([2.0]).low)
    assert math.isnan(difference_interval([2.0], [1.0, 1.5]).low)
    with pytest.raises(ValueError, match="no finite values"):
        difference_interval([math.nan], [1.0])
    with pytest.raises(ValueError, match="2 distinct x values"):
        slope_interval([1.0, 1.0], [2.0, 3.0])


def test_pool_groups_replicates_and_counts_only_finite_values():
    table = pd.DataFrame(
        dict(point=["a", "a", "a", "b", "b"], rate=[1.0, 2.0, 3.0, 5.0, None], other=["x", "y", "z", "u", "v"])
    )
    pooled = pool(table, "point", ["rate", "missing"]).set_index("point")
    assert pooled.loc["a", "rate_n"] == 3 and pooled.loc["a", "rate_mean"] == 2.0
    assert pooled.loc["a", "rate_ci95_high"] == pytest.approx(2.0 + T_975[2] / math.sqrt(3), rel=1e-6)
    assert pooled.loc["b", "rate_n"] == 1 and math.isnan(pooled.loc["b", "rate_ci95_low"])
    assert "missing_n" not in pooled
