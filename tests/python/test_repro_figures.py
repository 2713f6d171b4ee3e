"""mk/repro_figures.py: with the runs of every claim at the adopted E, each figure of the paper's that the
claims need is drawn, labelled with its seeds; with E not decided only the stiffness figure is."""

import numpy as np
import pandas as pd

from mk import repro_claims, repro_figures

METRICS = [
    "mixing_rate_per_s",
    "mixing_rate_per_rev",
    "initial_packing_fraction",
    "angle_of_repose_deg",
    "mean_translational_energy_J",
    "mean_rotational_energy_J",
    "static_layer_share",
    "sliding_layer_share",
]


def claim_runs(E=5e6, seeds=3):
    rng = np.random.default_rng(0)
    points = {point for claim in repro_claims.claims() for point in claim.points()}
    rows = []
    for point in points:
        for k in range(1, seeds + 1):
            row = dict(sigma=point.sigma, paper_rpm=point.paper_rpm, D=point.paper_D / 2, E=E, replicate=k)
            row["fill_level"] = 0.213 if point.paper_D == 0.2 else 0.083
            row.update({metric: rng.uniform(0.5, 1.5) for metric in METRICS})
            rows.append(row)
    return pd.DataFrame(rows)


def test_every_claims_figure_is_drawn_once_e_is_decided(tmp_path):
    written = repro_figures.write_figures(tmp_path, claim_runs(), "mixing_rate_per_s", {"mixing": 5e6, "energy": 5e6})
    assert sorted(path.name for path in written) == [
        "fig10_energy_vs_rpm.png",
        "fig11_energy_vs_sigma.png",
        "fig6c_rate_vs_rpm.png",
        "fig7_rate_vs_fill.png",
        "fig8_rate_and_C0_vs_sigma.png",
        "fig9_layers_vs_sigma.png",
        "stiffness.png",  # the claims' sigma 1 and 1.5 at 30 rpm are the check's points
    ]
    assert all(path.stat().st_size > 10_000 for path in written)


def test_before_e_is_decided_no_claims_figure_is_drawn(tmp_path):
    written = repro_figures.write_figures(tmp_path, claim_runs(), "mixing_rate_per_s", {"mixing": None, "energy": None})
    assert [path.name for path in written] == ["stiffness.png"]


def test_the_pooled_points_count_their_seeds():
    pooled = repro_figures.pooled(claim_runs(seeds=4), "sigma", "mixing_rate_per_s", "paper_rpm")
    assert set(pooled["n"]) == {4, 8}, "4 seeds a point; 8 where two fill levels share sigma and rpm"
