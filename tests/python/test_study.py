"""mk/study.py's job lists, above all the repro scale that tests the paper's claims (no LIGGGHTS run)."""

import math
from collections import Counter
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
from mk import ablation, joblist, repro_claims as repro, study

REPRO = study.jobs_for("repro")


def test_the_paper_fills_its_drum_to_8_to_21_percent_and_the_repro_drum_to_21():
    # 10000 spheres of r 2 mm: 3.351e-4 m^3; the drum D 200 mm, L 50 mm: 1.5708e-3 m^3
    assert repro.fill_level(10000, 0.20, 0.05) == pytest.approx(0.21333, rel=1e-4)
    assert repro.fill_level(10000, 0.32, 0.05) == pytest.approx(0.08333, rel=1e-4)
    assert repro.REPRO_N == 1000  # a tenth of the drum's volume: D 100 mm, L 20 mm
    sweep = [job for claim in repro.claims() if claim.study == "fill" for job in repro.claim_jobs(claim)]
    assert {job.variables["N"] for job in sweep} == {1000} and {job.variables["rpm"] for job in sweep} == {30}
    fills = sorted({repro.fill_level(job.variables["N"], job.variables["D"], job.variables["L"]) for job in sweep})
    assert fills == pytest.approx([0.08333, 0.10884, 0.14815, 0.17631, 0.21333], rel=1e-3), "the paper's 5 levels"


def test_the_demo_and_paper_lists_keep_their_jobs():
    for scale in ("demo", "paper"):
        jobs = study.jobs_for(scale)
        assert len(jobs) == len({job.name for job in jobs}) == 33
        assert jobs[0].name == (
            "drum_periodic_sigma1_rpm20_D0.1" if scale == "demo" else "drum_periodic_sigma1_rpm20_D0.2"
        )
        assert {job.variables["model"] for job in jobs} == {"sphere", "stock"}


def test_every_repro_job_runs_the_papers_model_stiff_for_at_least_10_s():
    assert len(REPRO) == len({job.name for job in REPRO})
    for job in REPRO:
        v = job.variables
        sphere = joblist.job_values(job)["sigma"] == 1.0
        assert v["model"] == ("sphere_addon" if sphere else "addon"), job.name
        assert v["E"] == 1e8, job.name  # E_r needs >= 100 MPa
        assert v.get("drum_wall") == ("primitive" if job.deck == "in.drum_periodic" else None), job.name
        if job.deck != "in.packing":
            assert v["revolutions"] * 60 / v["rpm"] >= 10.0 - 1e-9, job.name


def test_every_repro_point_has_three_insertion_seeds():
    points = Counter(job.name.rsplit("_seed", 1)[0] for job in REPRO)
    assert set(points.values()) == {3}
    for point in points:
        seeds = {job.variables["seed"] for job in REPRO if job.name.startswith(point + "_seed")}
        assert len(seeds) == 3, point
    assert len(points) == 38  # 2 validation + 28 drum points + 7 packing + spheres without rolling friction


def test_each_claim_has_its_points_and_shares_runs_with_the_others():
    claims = {claim.name: claim for claim in repro.claims()}
    names = {job.name for job in REPRO}
    for claim in claims.values():
        assert {job.name for job in repro.claim_jobs(claim)} <= names, claim.name

    def points(name):
        return {(p.deck, tuple(sorted(p.variables.items()))) for p in claims[name].points}

    assert points("rate_vs_sigma_prolate_rpm30") == points("energy_prolate_rpm30")
    assert points("velocity_layers") <= points("spheroids_mix_faster")
    rpm_sweeps = set().union(*(points(f"rate_vs_rpm_sigma{sigma}") for sigma in ("1", "0.5", "3")))
    assert points("spheroids_mix_faster") == rpm_sweeps, "spheroids against spheres at every rpm of the sweeps"
    assert points("initial_packing_prolate") <= points("rate_vs_sigma_prolate_rpm30"), "C0 from the drum jobs"
    rpm = {job.variables["rpm"] for job in repro.claim_jobs(claims["rate_vs_rpm_sigma3"])}
    assert rpm == {20, 30, 40, 50}
    sigmas = {
        p.variables["sigma"] for side in ("prolate", "oblate") for p in claims[f"rate_vs_sigma_{side}_rpm50"].points
    }
    assert sigmas == {0.25, 0.5, 0.75, 1.0, 1.5, 2.0, 3.0}
    validation = repro.claim_jobs(claims["validation"])
    assert {job.variables["rpm"] for job in validation} == {20, 40} and validation[0].deck == "in.drum_validation"


def test_the_cheapest_remaining_claim_comes_first(monkeypatch):
    def packing(sigma):
        return joblist.Job("", "in.packing", dict(sigma=sigma))

    cost = {1.0: 1.0, 2.0: 4.0, 3.0: 2.0, 4.0: 2.5}  # per run (3 seeds each)
    monkeypatch.setattr(joblist, "estimated_cpu_s", lambda job: cost[job.variables["sigma"]])
    dear = repro.Claim("dear", "packing", "", (packing(2.0), packing(1.0)))  # 15, then 12 once "cheap" ran
    cheap = repro.Claim("cheap", "packing", "", (packing(1.0),))  # 3
    middle = repro.Claim("middle", "packing", "", (packing(3.0), packing(4.0)))  # 13.5
    order = repro.priority_order([dear, middle, cheap])
    assert [claim.name for claim, _ in order] == ["cheap", "dear", "middle"]
    assert [job.name for job in order[1][1]] == [f"packing_sigma2_seed{k}" for k in (1, 2, 3)], "shared runs once"
    assert [job.name for job in order[2][1]] == [f"packing_sigma{s}_seed{k}" for k in (1, 2, 3) for s in (3, 4)], (
        "seed by seed"
    )


def test_the_repro_list_completes_cheap_claims_first_and_costs_are_finite():
    table = repro.plan_table(REPRO, repro.claims())
    assert table["cpu_h"].notna().all() and (table["cpu_h"] > 0).all()
    assert table["cumulative_cpu_h"].iloc[-1] == pytest.approx(table["cpu_h"].sum())
    done = [name for names in table["complete"] for name in names.split()]
    assert sorted(done) == sorted(claim.name for claim in repro.claims()), "each claim completes once"
    assert done[0] == "rolling_friction", "its two sphere points are the cheapest claim"
    drums = table[table["name"].str.startswith("drum_periodic")]
    sphere, spheroid = (drums[drums["model"] == model]["cpu_h"] for model in ("sphere_addon", "addon"))
    assert sphere.max() < spheroid.min(), "a drum of spheres costs less than any drum of spheroids"


@pytest.mark.parametrize("scale", ["demo", "paper", "repro"])
def test_every_variable_a_study_job_passes_is_declared_by_its_deck(scale, tmp_path):
    for job in study.jobs_for(scale):
        joblist.deck_command(job, tmp_path / job.name, 1)  # raises on an undeclared variable


def test_every_variable_an_ablation_job_passes_is_declared_by_its_deck(tmp_path):
    for job in ablation.jobs():
        joblist.deck_command(job, tmp_path / job.name, 1)


def test_the_repro_slurm_array_runs_one_rank_per_job(tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(study, "RESULTS", tmp_path / "results")
    script = tmp_path / "repro.sbatch"
    study.main(["slurm", "--scale", "repro", "-o", str(script)])
    text = script.read_text()
    assert f"#SBATCH --array=0-{len(REPRO) - 1}" in text and "#SBATCH --ntasks=1" in text
    assert "mk/study.py run-one --scale repro --index $SLURM_ARRAY_TASK_ID" in text
    assert (tmp_path / "results" / "repro").is_dir(), "Slurm writes no output into a missing folder"
    study.main(["slurm", "--scale", "paper", "-o", str(script)])
    assert "#SBATCH --ntasks=32" in script.read_text()
    assert f"({len(REPRO)} array tasks)" in capsys.readouterr().out


def test_plan_prints_the_order_and_the_total(tmp_path, capsys):
    study.main(["plan", "--scale", "repro", "-o", str(tmp_path / "plan.csv")])
    out = capsys.readouterr().out
    total = repro.plan_table(REPRO, repro.claims())["cpu_h"].sum()
    assert f"study: {len(REPRO)} jobs, {total:.0f} CPU hours estimated at np 1" in out
    assert (tmp_path / "plan.csv").read_text().startswith("index,name,study,model,N,D,rpm,sigma,E,seed,")
    assert math.isfinite(total)


@pytest.mark.parametrize("scale", sorted(study.SCALES))
def test_every_drum_job_of_a_scale_is_fitted_over_the_same_seconds(scale):
    windows = {study.fit_window_s(job) for job in study.jobs_for(scale) if "revolutions" in job.variables}
    assert len(windows) == 1
    assert next(iter(windows)) > 0
