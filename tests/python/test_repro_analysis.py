"""mk/repro_analysis.py: the mixing statistics of a Lacey curve against exact erf curves, the choice of the
headline statistic by its scatter between seeds, the paper's three layers, and the kept-run reader."""

import json
import math

import numpy as np
import pandas as pd
import pytest
from scipy.integrate import quad
from scipy.special import erf, erfinv

from mk import repro_analysis, repro_jobs


def erf_curve(rate, end=20.0, dt=0.05):
    time = np.arange(0.0, end + dt / 2, dt)
    return pd.DataFrame(dict(time=time, lacey=erf(rate * time)))


def test_the_integral_time_of_an_erf_curve_gives_its_rate():
    x90 = erfinv(0.9)
    assert repro_analysis.TAU_ERF == pytest.approx(quad(lambda u: 1 - erf(u), 0, x90)[0], rel=1e-12)
    assert repro_analysis.TAU_ERF == pytest.approx(0.5346, abs=1e-4)


@pytest.mark.parametrize("rate", [0.1, 0.3])
def test_an_exact_erf_curve_gives_its_rate_by_every_statistic(rate):
    metrics = repro_analysis.mixing_metrics(erf_curve(rate), rpm=42.43)
    t90, t80 = erfinv(0.9) / rate, erfinv(0.8) / rate
    assert metrics["t90_s"] == pytest.approx(t90, rel=2e-3) and metrics["t80_s"] == pytest.approx(t80, rel=2e-3)
    assert metrics["mixing_rate_per_s"] == pytest.approx(rate, rel=1e-6), "R_m fitted over [0, t90]"
    assert metrics["tau_rate_per_s"] == pytest.approx(rate, rel=2e-3), "trapezoid error only"
    assert metrics["mixing_rate_per_rev"] == pytest.approx(rate / (42.43 / 60), rel=1e-6)


def test_the_fit_window_ends_at_t90_so_the_plateau_does_not_pull_the_rate():
    curve = erf_curve(0.3)
    plateau = curve["time"] > 8.0
    curve.loc[plateau, "lacey"] = 0.93  # the curve stops short of 1 after t90 = 3.9 s
    metrics = repro_analysis.mixing_metrics(curve, rpm=42.43)
    assert metrics["mixing_rate_per_s"] == pytest.approx(0.3, rel=1e-6)


def test_a_curve_that_never_reaches_0_9_has_no_rate():
    metrics = repro_analysis.mixing_metrics(erf_curve(0.02, end=10.0), rpm=42.43)
    assert math.isnan(metrics["t90_s"]) and math.isnan(metrics["mixing_rate_per_s"])
    assert math.isnan(metrics["tau_rate_per_s"]) and math.isfinite(metrics["final_lacey"])


def test_the_headline_statistic_is_the_one_with_the_least_scatter_between_seeds():
    rows = []
    for point, level in (("a", 0.2), ("b", 0.4)):
        for k, (steady, noisy) in enumerate(((1.0, 1.3), (1.02, 0.8), (0.99, 1.1))):
            rows.append(
                dict(
                    point=point,
                    sigma=1.0 if point == "a" else 1.5,
                    replicate=k + 1,
                    paper_rpm=30,
                    D=0.1,
                    mixing_rate_per_s=level * noisy,
                    tau_rate_per_s=level * steady,
                    inverse_t90_per_s=level * noisy**2,
                    inverse_t80_per_s=math.nan if k == 0 else level * noisy,
                )
            )
    table = pd.DataFrame(rows)
    choice, scatter = repro_analysis.headline_statistic(table)
    assert choice == "tau_rate_per_s"
    claim_runs = table.assign(sigma=3.0, tau_rate_per_s=table["mixing_rate_per_s"] * [1, 9, 1, 9, 1, 9])
    assert repro_analysis.headline_statistic(pd.concat([table, claim_runs]))[1].equals(scatter), (
        "chosen from the stiffness check's runs alone"
    )
    sd = scatter.set_index("statistic")["pooled_log_sd"]
    assert sd["tau_rate_per_s"] == pytest.approx(np.log([1.0, 1.02, 0.99]).std(ddof=1), rel=1e-9)
    assert scatter.set_index("statistic").loc["inverse_t80_per_s", "seeds"] == 4, "NaN values are left out"


def solid_body_field(omega, radius=0.05, cell=0.004):
    p, q = np.meshgrid(np.arange(-radius, radius, cell) + cell / 2, np.arange(-radius, 0, cell) + cell / 2)
    p, q = p.ravel(), q.ravel()
    inside = np.hypot(p, q) < radius
    return pd.DataFrame(dict(p=p, q=q, u_p=-omega * q, u_q=omega * p, samples=1))[inside]


def test_the_papers_three_layers_part_the_bed_by_direction_and_speed():
    rpm = 42.0
    omega = 2 * np.pi * rpm / 60
    field = solid_body_field(omega)
    shares = repro_analysis.paper_layer_shares(field, rpm, 0.05)
    near_axis = np.hypot(field["p"], field["q"]) < 0.1 * 0.05  # slower than 0.1 of the wall speed
    assert shares["static"] == pytest.approx(near_axis.mean())
    assert shares["flowing"] == pytest.approx(1 - near_axis.mean()) and shares["sliding"] == 0
    slipping = field.assign(u_p=0.7 * field["u_p"], u_q=0.7 * field["u_q"])  # wall-slip ratio 0.7
    assert repro_analysis.paper_layer_shares(slipping, rpm, 0.05)["flowing"] > 0.9, "slip does not hide the layer"
    against = field.assign(u_p=-field["u_p"], u_q=-field["u_q"])
    assert repro_analysis.paper_layer_shares(against, rpm, 0.05)["sliding"] == pytest.approx(1 - near_axis.mean())


def test_a_kept_run_of_another_schema_is_refused_by_name(tmp_path):
    (tmp_path / "result.json").write_text(json.dumps(dict(schema_version=1)))
    with pytest.raises(ValueError, match=f"schema_version 1, this code reads {repro_jobs.SCHEMA_VERSION}"):
        repro_analysis.job_metrics(tmp_path)
