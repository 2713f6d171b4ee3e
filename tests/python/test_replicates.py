"""postprocess.replicates: intervals and contrasts over replicate runs against textbook values and
scipy's own tests, Holm's correction against its published example, and power against simulation."""

import math

import numpy as np
import pandas as pd
import pytest
from scipy import stats

from postprocess.replicates import Contrast, holm, linear_contrast, mean_interval, pool

T_975 = {2: 4.302653, 4: 2.776445}  # Student-t quantiles (tables)


def test_mean_of_three_replicates_has_the_student_t_interval():
    interval = mean_interval([1.0, 2.0, 3.0])  # sd 1
    assert interval.estimate == 2.0
    assert interval.high - 2.0 == pytest.approx(T_975[2] / math.sqrt(3), rel=1e-6)


def test_a_difference_of_two_points_is_welchs_test():
    a, b = [1.0, 2.0, 3.0, 2.5], [4.0, 5.5, 6.0]
    contrast = linear_contrast([a, b], [1.0, -1.0])
    welch = stats.ttest_ind(a, b, equal_var=False)
    interval = welch.confidence_interval(0.95)
    assert contrast.estimate == pytest.approx(np.mean(a) - np.mean(b))
    assert contrast.interval().low == pytest.approx(interval.low, rel=1e-9)
    assert contrast.interval().high == pytest.approx(interval.high, rel=1e-9)
    assert contrast.dof == pytest.approx(welch.df, rel=1e-9)
    assert contrast.p_less(0.0) == pytest.approx(welch.pvalue / 2, rel=1e-9), "one-sided: a below b"


def test_equal_spread_samples_give_the_pooled_t_interval():
    contrast = linear_contrast([[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]], [1.0, -1.0])  # se sqrt(2/3), 4 dof
    assert contrast.interval().high + 3.0 == pytest.approx(T_975[4] * math.sqrt(2 / 3), rel=1e-6)


def test_a_pooled_contrast_weights_each_point():
    # 0.5 (x + y) - z with sample variances 1, 4, 9 over 3, 3, 3 values: se^2 = 0.25/3 + 1/3 + 9/3
    x, y, z = [0.0, 1.0, 2.0], [0.0, 2.0, 4.0], [0.0, 3.0, 6.0]
    contrast = linear_contrast([x, y, z], [0.5, 0.5, -1.0])
    assert contrast.estimate == pytest.approx(0.5 * (1 + 2) - 3)
    assert contrast.standard_error == pytest.approx(math.sqrt(0.25 / 3 + 1 / 3 + 9 / 3))


def test_the_contrast_of_one_sample_of_per_bed_differences_is_scipys_paired_t_test():
    high, low = np.array([1.2, 1.5, 1.1, 1.4]), np.array([1.0, 1.2, 1.0, 1.1])
    contrast = linear_contrast([high - low], [1.0])
    paired = stats.ttest_rel(high, low)
    assert contrast.p_greater(0.0) == pytest.approx(paired.pvalue / 2, rel=1e-9)
    assert contrast.interval().low == pytest.approx(paired.confidence_interval(0.95).low, rel=1e-9)


def test_too_few_values_give_no_interval_and_no_p_value():
    contrast = linear_contrast([[1.0], [2.0, 3.0]], [1.0, -1.0])
    assert math.isnan(contrast.interval().low) and math.isnan(contrast.p_greater())
    assert math.isnan(linear_contrast([[0.1]], [1.0]).standard_error)
    with pytest.raises(ValueError, match="one weight per sample"):
        linear_contrast([[1.0, 2.0]], [1.0, -1.0])


def test_holm_matches_its_published_example():
    # Holm (1979) step-down: p = 0.01, 0.04, 0.03, 0.005 -> 0.03, 0.06, 0.06, 0.02
    assert holm([0.01, 0.04, 0.03, 0.005]) == pytest.approx([0.03, 0.06, 0.06, 0.02])
    adjusted = holm([0.2, math.nan, 0.01])
    assert adjusted[0] == pytest.approx(0.2) and math.isnan(adjusted[1]) and adjusted[2] == pytest.approx(0.02)
    assert holm([0.6, 0.7]) == pytest.approx([1.0, 1.0]), "capped at 1"


def test_power_is_the_rejection_rate_of_simulated_runs():
    rng = np.random.default_rng(7)
    n, sd, effect, alpha = 4, 0.1, 0.15, 0.025
    design = Contrast(0.0, sd * math.sqrt(2 / n), 2 * (n - 1))  # two points of n seeds, equal spread
    rejected = 0
    for _ in range(4000):
        a, b = rng.normal(effect, sd, n), rng.normal(0.0, sd, n)
        pooled = math.sqrt((a.var(ddof=1) + b.var(ddof=1)) / 2) * math.sqrt(2 / n)
        rejected += Contrast(a.mean() - b.mean(), pooled, 2 * (n - 1)).p_greater() < alpha
    assert rejected / 4000 == pytest.approx(design.power(effect, alpha), abs=0.025)


def test_pool_gives_count_mean_and_interval_per_point():
    table = pd.DataFrame(dict(point=["a", "a", "a", "b"], rate=[1.0, 2.0, 3.0, 5.0]))
    pooled = pool(table, "point", ["rate", "missing"]).set_index("point")
    assert pooled.loc["a", "rate_n"] == 3 and pooled.loc["a", "rate_mean"] == 2.0
    assert pooled.loc["a", "rate_ci95_high"] - 2.0 == pytest.approx(T_975[2] / math.sqrt(3), rel=1e-6)
    assert pooled.loc["b", "rate_n"] == 1 and math.isnan(pooled.loc["b", "rate_ci95_low"])


def test_a_contrast_without_scatter_decides_its_one_sided_tests_for_certain():
    contrast = linear_contrast([[2.0, 2.0, 2.0], [1.0, 1.0]], [1.0, -1.0])
    assert contrast.standard_error == 0.0
    assert contrast.p_greater(0.0) == 0.0 and contrast.p_greater(1.5) == 1.0
    assert contrast.p_less(1.5) == 0.0 and contrast.p_less(0.5) == 1.0
    assert contrast.power(0.2, 0.025) == 1.0
