"""mk/verdicts.py on synthetic results: the four verdicts of a primary contrast, Holm within a family,
paired contrasts over shared beds, the power reached, and the stiffness decision."""

import math

import numpy as np
import pandas as pd
import pytest

from mk import repro_claims, verdicts
from mk.repro_claims import Claim, Point

E = 5e6
BOTH = {repro_claims.MIXING: E, repro_claims.ENERGY: E}
RATE = "mixing_rate_per_s"


def rows(point: Point, values, E=E, metric=RATE, beds=None):
    return [
        dict(
            sigma=point.sigma,
            paper_rpm=point.paper_rpm,
            D=point.paper_D / 2,
            E=E,
            bed=beds[k] if beds else f"bed_{point.sigma:g}_{point.paper_D:g}_{k}",
            **{metric: value},
        )
        for k, value in enumerate(values)
    ]


def faster(ratio, scatter=0.02, seeds=4):
    """Spheroids 0.5 and 3 at `ratio` times the spheres' rate, with a small between-seed scatter."""
    noise = np.linspace(1 - scatter, 1 + scatter, seeds)
    return pd.DataFrame(
        rows(Point(1.0), 0.2 * noise)
        + rows(Point(0.5), 0.2 * ratio * noise[::-1])
        + rows(Point(3.0), 0.2 * ratio * noise)
    )


SPHEROIDS = next(claim for claim in repro_claims.claims() if claim.name == "spheroids_mix_faster")


@pytest.mark.parametrize(
    "ratio, verdict",
    [(1.5, "agrees"), (0.7, "disagrees"), (1.01, "contradicted")],
)
def test_a_clear_contrast_agrees_disagrees_or_is_shown_too_small(ratio, verdict):
    table = verdicts.verdict_table([SPHEROIDS], faster(ratio), BOTH, RATE)
    row = table.iloc[0]
    assert row["verdict"] == verdict
    assert row["ratio"] == pytest.approx(ratio, rel=1e-3)
    assert row["ratio_ci95_low"] < ratio < row["ratio_ci95_high"]


def test_a_contrast_shown_on_the_papers_side_but_below_the_effect_of_interest_is_contradicted():
    # 5 % faster at a 0.5 % scatter: the direction is sure, the 20 % effect is excluded by the interval
    row = verdicts.verdict_table([SPHEROIDS], faster(1.05, scatter=0.005, seeds=6), BOTH, RATE).iloc[0]
    assert row["ratio_ci95_low"] > 1.0 and row["ratio_ci95_high"] < 1.2
    assert row["verdict"] == verdicts.SMALL_BUT_ON_THE_PAPERS_SIDE
    assert row["verdict"].startswith("contradicted")


def test_seeds_without_scatter_still_give_a_verdict():
    row = verdicts.verdict_table([SPHEROIDS], faster(1.5, scatter=0.0), BOTH, RATE).iloc[0]
    assert row["verdict"] == "agrees"
    assert row["ratio_ci95_low"] == pytest.approx(1.5) and row["power"] == 1.0


def test_a_contrast_with_wide_scatter_is_inconclusive_and_says_how_little_power_it_had():
    row = verdicts.verdict_table([SPHEROIDS], faster(1.1, scatter=0.4, seeds=3), BOTH, RATE).iloc[0]
    assert row["verdict"] == "inconclusive"
    assert row["power"] < 0.5


def test_no_verdict_while_the_claims_stiffness_is_not_decided():
    undecided = {repro_claims.MIXING: None, repro_claims.ENERGY: E}
    row = verdicts.verdict_table([SPHEROIDS], faster(1.5), undecided, RATE).iloc[0]
    assert row["verdict"] == "none yet: its E is not decided"


def test_no_verdict_until_each_term_has_two_seeds():
    row = verdicts.verdict_table([SPHEROIDS], faster(1.5, seeds=1), BOTH, RATE).iloc[0]
    assert row["verdict"].startswith("none yet: seeds per term 1 1 1")


def test_holm_corrects_within_a_family_not_across_families():
    twin = Claim("twin", repro_claims.HEADLINE, "", "", "rate", SPHEROIDS.terms)
    other = Claim("other", repro_claims.SECONDARY, "", "", "rate", SPHEROIDS.terms)
    table = verdicts.verdict_table([SPHEROIDS, twin, other], faster(1.3, scatter=0.1), BOTH, RATE).set_index("claim")
    p = table.loc["other", "p_agree"]
    assert table.loc["other", "p_agree_holm"] == pytest.approx(p), "alone in its family"
    assert table.loc["twin", "p_agree_holm"] == pytest.approx(2 * p), "two equal p of one family: 2 p each"


def test_a_claim_without_runs_yet_still_counts_in_its_familys_correction():
    waiting = Claim("waiting", repro_claims.HEADLINE, "", "", "rate", ((Point(2.5), 1.0), (Point(1.0), -1.0)))
    table = verdicts.verdict_table([SPHEROIDS, waiting], faster(1.3, scatter=0.1), BOTH, RATE).set_index("claim")
    assert table.loc["spheroids_mix_faster", "p_agree_holm"] == pytest.approx(
        2 * table.loc["spheroids_mix_faster", "p_agree"]
    )
    assert np.isnan(table.loc["waiting", "p_agree_holm"]) and table.loc["waiting", "verdict"].startswith("none yet")


def test_a_paired_claim_compares_each_bed_with_itself():
    claim = next(c for c in repro_claims.claims() if c.name == "rate_rises_with_rpm")
    beds = [f"bed_{k}" for k in range(4)]
    spread = np.array([0.1, 0.2, 0.3, 0.4])  # beds differ far more than the rpm effect ...
    records = []
    for sigma in (1.0, 0.5):
        records += rows(Point(sigma, 30), spread, beds=beds)
        records += rows(Point(sigma, 50), spread * 1.3, beds=beds)  # ... but each bed mixes 30 % faster
    row = verdicts.verdict_table([claim], pd.DataFrame(records), BOTH, RATE).iloc[0]
    assert row["ratio"] == pytest.approx(1.3) and row["verdict"] == "agrees"
    assert row["seeds"] == "4 4"


def test_a_claim_the_paper_states_as_a_fall_agrees_when_the_contrast_falls():
    claim = next(c for c in repro_claims.claims() if c.name == "rotational_energy_lower_for_spheroids")
    metric = "mean_rotational_energy_J"
    records = rows(Point(1.0), [1.0, 1.02, 0.98], metric=metric)
    for sigma in (0.5, 0.75, 1.5, 3.0):
        records += rows(Point(sigma), [0.6, 0.61, 0.59], metric=metric)
    assert verdicts.verdict_table([claim], pd.DataFrame(records), BOTH, RATE).iloc[0]["verdict"] == "agrees"


def stiffness_rows(E, sigma, rates, c0, angle):
    return [
        dict(
            sigma=sigma,
            paper_rpm=30,
            D=0.1,
            E=E,
            bed=f"b{E}{sigma}{k}",
            replicate=k + 1,
            mixing_rate_per_s=r,
            initial_packing_fraction=c,
            angle_of_repose_deg=a,
        )
        for k, (r, c, a) in enumerate(zip(rates, c0, angle, strict=True))
    ]


def stiffness_table(soft_rate_factor):
    records = []
    for sigma in (1.0, 1.5):
        base = dict(rates=[0.2, 0.21, 0.19, 0.2], c0=[0.6, 0.61, 0.59, 0.6], angle=[30.0, 31.0, 29.0, 30.0])
        records += stiffness_rows(1e8, sigma, **base)
        records += stiffness_rows(2e7, sigma, **base)
        records += stiffness_rows(5e6, sigma, **dict(base, rates=[soft_rate_factor * r for r in base["rates"]]))
    return verdicts.stiffness_table(pd.DataFrame(records), RATE, (5e6, 2e7, 1e8, 1e9))


def test_the_energy_claims_get_their_own_stiffness():
    table = stiffness_table(1.0)
    assert set(table["kind"]) == {repro_claims.MIXING, repro_claims.ENERGY}
    assert verdicts.adopted(table, 4) == {repro_claims.MIXING: 5e6, repro_claims.ENERGY: None}, "no energies measured"


def test_a_claims_later_seeds_of_a_stiffness_point_do_not_move_the_check():
    records = []
    for sigma in (1.0, 1.5):
        base = dict(rates=[0.2, 0.21, 0.19, 0.2], c0=[0.6, 0.61, 0.59, 0.6], angle=[30.0, 31.0, 29.0, 30.0])
        records += stiffness_rows(1e8, sigma, **base) + stiffness_rows(5e6, sigma, **base)
    table = pd.DataFrame(records)
    later = table[table["E"] == 5e6].assign(replicate=table["replicate"] + 4, mixing_rate_per_s=0.5)
    before = verdicts.stiffness_table(table, RATE, (5e6, 1e8))
    pd.testing.assert_frame_equal(verdicts.stiffness_table(pd.concat([table, later]), RATE, (5e6, 1e8)), before)


def test_the_softest_stiffness_that_keeps_the_results_is_adopted():
    assert verdicts.adopted_stiffness(stiffness_table(1.0), required_seeds=4) == 5e6
    assert verdicts.adopted_stiffness(stiffness_table(1.5), required_seeds=4) == 2e7, "5 MPa moves R_m by 50 %"
    assert verdicts.adopted_stiffness(stiffness_table(1.0), required_seeds=5) is None, "not enough seeds yet"
    table = stiffness_table(1.0)
    soft = table[(table["E"] == 5e6) & (table["metric"] == RATE)]
    assert (soft["agrees"]).all() and soft["difference"].abs().max() < 1e-12
    assert table[table["E"] == 1e9]["seeds"].eq(0).all() and math.isnan(table[table["E"] == 1e9]["mean"].iloc[0])


def test_a_run_that_never_reached_t90_does_not_hold_the_decision_back():
    records = []
    for sigma in (1.0, 1.5):
        base = dict(rates=[0.2, 0.21, 0.19, 0.2], c0=[0.6, 0.61, 0.59, 0.6], angle=[30.0, 31.0, 29.0, 30.0])
        records += stiffness_rows(1e8, sigma, **base)
        records += stiffness_rows(5e6, sigma, **dict(base, rates=[0.2, 0.21, 0.19, math.nan]))
    table = verdicts.stiffness_table(pd.DataFrame(records), RATE, (5e6, 1e8))
    soft = table[(table["E"] == 5e6) & (table["metric"] == RATE)]
    assert soft["seeds"].eq(4).all() and soft["values"].eq(3).all()
    assert verdicts.adopted_stiffness(table, required_seeds=4) == 5e6
