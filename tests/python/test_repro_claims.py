"""mk/repro_claims.py: every claim is a contrast over points of the paper's grid, the minimal set is the
four headline claims' points, and each claim runs at the stiffness its metric needs."""

import pytest

from mk import repro_claims, repro_plan
from mk.repro_claims import ENERGY, HEADLINE, MIXING, SECONDARY, Point

CLAIMS = repro_claims.claims()


@pytest.mark.parametrize("claim", CLAIMS, ids=lambda c: c.name)
def test_every_claim_is_a_contrast_over_the_papers_grid(claim):
    for point in claim.points():
        assert point.sigma in repro_plan.PAPER_SIGMAS and point.paper_rpm in repro_plan.PAPER_RPMS
        assert point.paper_D in (0.20, 0.32)
    if claim.paired:
        for high, low in claim.terms:
            assert (high.sigma, high.paper_D) == (low.sigma, low.paper_D), "a pair shares its beds"
            assert high.paper_rpm > low.paper_rpm
    else:
        assert sum(weight for _, weight in claim.terms) == pytest.approx(0.0), "weights of a contrast sum to 0"
    assert claim.sign in (1, -1) and claim.effect > 0 and claim.contrast_text


def test_four_headline_claims_and_the_minimal_set_is_their_points():
    headline = [c.name for c in CLAIMS if c.family == HEADLINE]
    assert headline == [
        "spheroids_mix_faster",
        "rate_peaks_at_1.5_and_0.75",
        "rate_rises_with_rpm",
        "rate_falls_with_fill",
    ]
    assert set(repro_claims.minimal_points()) == {
        *(Point(s) for s in (1.0, 0.5, 0.75, 1.5, 3.0)),
        Point(1.0, 50),
        Point(0.5, 50),
        Point(1.0, 30, 0.32),
        Point(1.5, 30, 0.32),
    }
    assert len({c.name for c in CLAIMS}) == len(CLAIMS)


def test_the_energy_claims_run_at_the_stiffness_chosen_for_energies():
    energy = {c.name for c in CLAIMS if c.stiffness == ENERGY}
    assert energy == {
        "translational_energy_higher_for_spheroids",
        "rotational_energy_lower_for_spheroids",
        "translational_energy_rises_with_rpm",
        "rotational_energy_rises_with_rpm",
    }
    assert all(c.family == SECONDARY for c in CLAIMS if c.stiffness == ENERGY)
    assert {c.stiffness for c in CLAIMS if c.family == HEADLINE} == {MIXING}
