"""erf fit of the Lacey curve for the mixing rate (Wang & Ji 2019, eq. 11)."""

import numpy as np
import pytest

from postprocess.mixing_rate import MixingRateFit, erf_mixing_curve

TIME = np.arange(0.0, 20.0, 0.25)   # s, Lacey sampled every quarter second


@pytest.mark.parametrize("rate", [0.1, 0.3, 0.8])
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_recovers_rate_from_noisy_curve_within_two_percent(rate, seed):
    noise = np.random.default_rng(seed).normal(0.0, 0.005, TIME.size)
    fit = MixingRateFit(TIME, erf_mixing_curve(TIME, 0.03, 0.95, rate) + noise).run().results
    assert fit.rate == pytest.approx(rate, rel=0.02)
    assert fit.i0 == pytest.approx(0.03, abs=0.01) and fit.i_final == pytest.approx(0.95, abs=0.01)
    assert fit.dof == TIME.size - 3


def test_fixed_end_values_are_held():
    noise = np.random.default_rng(4).normal(0.0, 0.005, TIME.size)
    fit = MixingRateFit(TIME, erf_mixing_curve(TIME, 0.0, 1.0, 0.25) + noise, fix_i0=0.0, fix_if=1.0).run().results
    assert (fit.i0, fit.i_final) == (0.0, 1.0)
    assert fit.dof == TIME.size - 1
    assert fit.rate == pytest.approx(0.25, rel=0.02)


def test_confidence_interval_covers_true_rate_95_percent_of_the_time():
    """With 4 points and one free parameter (dof = 3) a t-based 95 % interval
    covers the truth in 95 % of noisy repeats; a normal-quantile interval
    would cover only P(|t_3| < 1.96) = 86 %.  With 400 repeats the binomial
    sd of the coverage is 1.1 %, so [0.92, 0.98] separates the two."""
    time = np.array([0.5, 1.5, 3.0, 6.0])
    rng = np.random.default_rng(11)
    covered = 0
    for _ in range(400):
        lacey = erf_mixing_curve(time, 0.0, 1.0, 0.3) + rng.normal(0.0, 0.01, time.size)
        low, high = MixingRateFit(time, lacey, fix_i0=0.0, fix_if=1.0).run().results.ci95
        covered += low < 0.3 < high
    assert 0.92 <= covered / 400 <= 0.98


def test_time_is_counted_from_start_of_rotation():
    t0 = 2.0
    time = np.concatenate([np.arange(0.0, t0, 0.25), t0 + TIME])
    lacey = np.where(time < t0, 0.02, erf_mixing_curve(time - t0, 0.02, 0.9, 0.3))
    fit = MixingRateFit(time, lacey, t0=t0).run().results
    assert fit.rate == pytest.approx(0.3, rel=1e-6)


def test_too_few_points_raise():
    with pytest.raises(ValueError, match="needs at least 4"):
        MixingRateFit([0.0, 1.0, 2.0], [0.0, 0.5, 0.8])
    with pytest.raises(ValueError, match="needs at least 2"):
        MixingRateFit([0.0, 1.0, 2.0], [0.0, 0.5, 0.8], t0=1.5, fix_i0=0.0, fix_if=1.0)


def test_non_finite_values_raise():
    with pytest.raises(ValueError, match="must be finite"):
        MixingRateFit(TIME, np.where(TIME > 5, np.nan, 0.5))


def test_flat_curve_fails_clearly():
    with pytest.raises(ValueError, match="mixing-rate fit failed: .*flat"):
        MixingRateFit(TIME, np.full(TIME.size, 0.5)).run()
