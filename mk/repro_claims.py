"""The paper's claims as primary contrasts, the stiffness check that sets E, and the points each needs.

A point is (sigma, the paper's rpm, the paper's drum diameter) at one stiffness E; it runs once per
insertion seed in our half-size drum (mk/repro_jobs.py). Every claim has one primary contrast: a
weighted sum of the mean log metric over its points (pooled over them), or, where its points share
their beds (the rpm claims), the mean over beds of a per-bed difference. Its minimum effect of
interest `effect` is on the same log scale (log 1.2: 20 %). Verdicts: mk/verdicts.py.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from mk import repro_jobs, spec

LOG_20_PERCENT = math.log(1.2)
HEADLINE, SECONDARY = "headline", "secondary"
PAPER_D = repro_jobs.PAPER_D
FILL_8 = 0.32  # the paper's drum at its lowest fill level (8.3 %)


@dataclass(frozen=True)
class Point:
    sigma: float
    paper_rpm: float = 30
    paper_D: float = PAPER_D

    def label(self) -> str:
        fill = spec.fill_level(repro_jobs.PAPER_N, self.paper_D, repro_jobs.PAPER_L)
        return f"σ {self.sigma:g}, {self.paper_rpm:g} rpm, fill {100 * fill:.0f} %"


@dataclass(frozen=True)
class Claim:
    name: str
    family: str  # HEADLINE or SECONDARY: Holm corrects within each family
    figure: str
    statement: str  # the paper's, in short
    metric: str  # a column of mk/repro_analysis's table; "rate" is the headline rate statistic
    terms: tuple  # unpaired: ((Point, weight), ...); paired: ((Point high, Point low), ...)
    paired: bool = False
    effect: float = LOG_20_PERCENT  # minimum effect of interest, log scale, in the claimed direction
    sign: int = 1  # +1: the paper says the contrast is positive
    contrast_text: str = ""

    @property
    def stiffness(self) -> str:
        """Which choice of E its runs use: ENERGY for the kinetic-energy claims, else MIXING."""
        return ENERGY if self.metric in ENERGY_METRICS else MIXING

    def points(self) -> tuple[Point, ...]:
        found = []
        for term in self.terms:
            for point in term if self.paired else term[:1]:
                if point not in found:
                    found.append(point)
        return tuple(found)


PROLATE_PEAK, OBLATE_PEAK = 1.5, 0.75
SPHEROIDS = (0.5, 3.0)  # Fig. 6c
MIXING_SHAPES = (1.0, 0.5, 0.75, 1.5, 3.0)  # the shapes at 30 rpm


def claims() -> list[Claim]:
    sphere = Point(1.0)
    headline = [
        Claim(
            "spheroids_mix_faster",
            HEADLINE,
            "Fig. 6c",
            "spheroids (σ 0.5, 3) mix faster than spheres",
            "rate",
            ((Point(0.5), 0.5), (Point(3.0), 0.5), (sphere, -1.0)),
            contrast_text="mean log R of σ 0.5 and 3 − log R of spheres, 30 rpm",
        ),
        Claim(
            "rate_peaks_at_1.5_and_0.75",
            HEADLINE,
            "Fig. 8a",
            "R_m peaks at σ 1.5 (prolate) and 0.75 (oblate) and falls beyond",
            "rate",
            ((Point(1.5), 0.5), (Point(3.0), -0.5), (Point(0.75), 0.5), (Point(0.5), -0.5)),
            contrast_text="mean of log R(1.5) − log R(3) and log R(0.75) − log R(0.5), 30 rpm",
        ),
        Claim(
            "rate_rises_with_rpm",
            HEADLINE,
            "Fig. 6c",
            "R_m rises with the drum speed",
            "rate",
            ((Point(1.0, 50), Point(1.0, 30)), (Point(0.5, 50), Point(0.5, 30))),
            paired=True,
            contrast_text="log R(50 rpm) − log R(30 rpm) on the same bed, σ 1 and 0.5",
        ),
        Claim(
            "rate_falls_with_fill",
            HEADLINE,
            "Fig. 7",
            "R_m falls as the fill level rises (8 % to 21 %)",
            "rate",
            (
                (Point(1.0, 30, FILL_8), 0.5),
                (Point(1.5, 30, FILL_8), 0.5),
                (Point(1.0), -0.5),
                (Point(1.5), -0.5),
            ),
            contrast_text="log R at 8 % − log R at 21 %, mean of σ 1 and 1.5, 30 rpm",
        ),
    ]
    spheroids = [Point(s) for s in MIXING_SHAPES if s != 1.0]
    shape_terms = tuple((p, 1 / len(spheroids)) for p in spheroids) + ((sphere, -1.0),)
    rpm_pairs = headline[2].terms
    secondary = [
        Claim(
            "translational_energy_higher_for_spheroids",
            SECONDARY,
            "Fig. 11a",
            "E_t of spheroids is higher than of spheres",
            "mean_translational_energy_J",
            shape_terms,
            contrast_text="mean log E_t of σ 0.5, 0.75, 1.5, 3 − log E_t of spheres, from 1.5 rev, 30 rpm",
        ),
        Claim(
            "rotational_energy_lower_for_spheroids",
            SECONDARY,
            "Fig. 11b",
            "E_r of spheroids is lower than of spheres",
            "mean_rotational_energy_J",
            shape_terms,
            sign=-1,
            contrast_text="mean log E_r of σ 0.5, 0.75, 1.5, 3 − log E_r of spheres, from 1.5 rev, 30 rpm",
        ),
        Claim(
            "translational_energy_rises_with_rpm",
            SECONDARY,
            "Fig. 10a",
            "E_t rises with the drum speed",
            "mean_translational_energy_J",
            rpm_pairs,
            paired=True,
            contrast_text="log E_t(50 rpm) − log E_t(30 rpm) on the same bed",
        ),
        Claim(
            "rotational_energy_rises_with_rpm",
            SECONDARY,
            "Fig. 10b",
            "E_r rises with the drum speed",
            "mean_rotational_energy_J",
            rpm_pairs,
            paired=True,
            contrast_text="log E_r(50 rpm) − log E_r(30 rpm) on the same bed",
        ),
        Claim(
            "shape_matters_more_than_fill",
            SECONDARY,
            "§4.3",
            "the shape changes R_m more than the fill level does",
            "rate",
            (
                (Point(1.5), 1.5),
                (sphere, -0.5),
                (Point(1.0, 30, FILL_8), -0.5),
                (Point(1.5, 30, FILL_8), -0.5),
            ),
            contrast_text="[log R(1.5) − log R(1)] − mean over σ 1, 1.5 of [log R(8 %) − log R(21 %)]",
        ),
        Claim(
            "static_layer_smaller_for_spheroids",
            SECONDARY,
            "Fig. 9",
            "spheroids have a smaller static layer (and larger flowing and sliding layers)",
            "static_layer_share",
            shape_terms,
            sign=-1,
            contrast_text="mean log static-layer share of the spheroids − that of spheres, 30 rpm",
        ),
        Claim(
            "layering_stronger_at_higher_rpm",
            SECONDARY,
            "Fig. 9",
            "the velocity layers are more pronounced at higher speed (smaller static layer)",
            "static_layer_share",
            rpm_pairs,
            paired=True,
            sign=-1,
            contrast_text="log static-layer share at 50 − at 30 rpm on the same bed",
        ),
        Claim(
            "spheroids_lifted_higher",
            SECONDARY,
            "Fig. 5, 9",
            "spheroids are lifted higher by the wall (a steeper, stronger S-shaped surface)",
            "angle_of_repose_deg",
            shape_terms,
            effect=math.log(1.05),
            contrast_text="mean log dynamic angle of repose of the spheroids − of spheres, 30 rpm (effect 5 %)",
        ),
        Claim(
            "packing_peaks_at_1.5_and_0.75",
            SECONDARY,
            "Fig. 8b",
            "C0 peaks at σ 1.5 and 0.75 and spheres pack loosest",
            "initial_packing_fraction",
            ((Point(1.5), 0.5), (Point(0.75), 0.5), (sphere, -1.0)),
            effect=math.log(1.02),
            contrast_text="mean log C0 of σ 1.5 and 0.75 − log C0 of spheres (effect 2 %)",
        ),
    ]
    return headline + secondary


# ---------------------------------------------------------------- the stiffness check

STIFFNESS_POINTS = tuple(Point(sigma, repro_jobs.STIFFNESS_RPM) for sigma in repro_jobs.STIFFNESS_SIGMAS)
STIFFNESS_REFERENCE_E = 1e8  # the decks' stiffness, at which the model-reduction study found E_r unbiased
MIXING, ENERGY = "mixing", "energy"  # the two choices of E: for the mixing and bed claims, for the energy claims
# what each choice of E must keep: the metric, whether it is compared on the log scale, and the choice
STIFFNESS_METRICS = (
    ("rate", True, MIXING),
    ("initial_packing_fraction", False, MIXING),
    ("angle_of_repose_deg", False, MIXING),
    ("mean_translational_energy_J", True, ENERGY),
    ("mean_rotational_energy_J", True, ENERGY),
)
ENERGY_METRICS = {name for name, _, kind in STIFFNESS_METRICS if kind == ENERGY}


def claim_points(family: str, stiffness: str) -> list[Point]:
    """The points of a family's claims that run at one choice of E, the base drum at 30 rpm first."""
    found = []
    for claim in claims():
        if claim.family == family and claim.stiffness == stiffness:
            found += [point for point in claim.points() if point not in found]
    return sorted(found, key=lambda p: (p.paper_rpm != 30 or p.paper_D != PAPER_D, p.paper_D, p.paper_rpm))


def minimal_points() -> list[Point]:
    """The minimal conclusive set: the points of the four headline claims."""
    return claim_points(HEADLINE, MIXING)
