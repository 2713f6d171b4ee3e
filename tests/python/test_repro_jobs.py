"""mk/repro_jobs.py: Froude-matched points on shared beds, how long a job rotates, the frozen build and
what a finished job keeps (no LIGGGHTS run)."""

import json
import math
import re

import pandas as pd
import pytest

from mk import repro_jobs, spec

GRAVITY = 9.81


def test_our_half_size_drum_has_the_papers_fill_level_and_froude_number():
    assert repro_jobs.N == 1000
    assert (
        spec.fill_level(1000, 0.10, 0.02)
        == pytest.approx(spec.fill_level(10000, 0.20, 0.05))
        == pytest.approx(0.21333, rel=1e-4)
    )
    assert spec.fill_level(1000, 0.16, 0.02) == pytest.approx(0.08333, rel=1e-4), "the paper's 8 % at D = 320 mm"
    # the paper's 30 and 50 rpm in D = 200 mm: w^2 R / g = 0.1006 and 0.2795
    for paper_rpm, paper_froude, ours in ((30, 0.1006, 42.43), (50, 0.2795, 70.71)):
        assert (2 * math.pi * paper_rpm / 60) ** 2 * 0.1 / GRAVITY == pytest.approx(paper_froude, rel=1e-3)
        job = repro_jobs.drum_job(1.5, paper_rpm, 5e6, 1)
        assert job.variables["rpm"] == pytest.approx(ours, abs=0.005)
        assert job.froude == pytest.approx(paper_froude, rel=1e-3)
        assert repro_jobs.paper_rpm(job) == paper_rpm


def test_a_point_runs_once_per_seed_and_its_beds_serve_every_rpm():
    slow, fast = repro_jobs.drum_job(1.5, 30, 5e6, 2), repro_jobs.drum_job(1.5, 50, 5e6, 2)
    assert (
        slow.name == "drum_sigma1.5_rpm30_D100mm_E5MPa_seed2" and fast.name == "drum_sigma1.5_rpm50_D100mm_E5MPa_seed2"
    )
    assert slow.bed == fast.bed == "bed_sigma1.5_D100mm_E5MPa_seed2", "rpm acts only at rotation"
    assert slow.variables["seed"] == fast.variables["seed"] == repro_jobs.SEEDS[1]
    others = [
        repro_jobs.drum_job(1.0, 30, 5e6, 2),
        repro_jobs.drum_job(1.5, 30, 2e7, 2),
        repro_jobs.drum_job(1.5, 30, 5e6, 3),
    ]
    assert len({slow.bed, *(job.bed for job in others)}) == 4, "shape, E and seed each make their own bed"
    wide = repro_jobs.drum_job(1.0, 30, 5e6, 1, paper_diameter=0.32)
    assert wide.variables["D"] == 0.16 and wide.name == "drum_sigma1_rpm30_D160mm_E5MPa_seed1"
    assert wide.variables["model"] == "sphere_addon" and slow.variables["model"] == "addon"
    assert len(set(repro_jobs.SEEDS)) == len(repro_jobs.SEEDS) and 49979687 not in repro_jobs.SEEDS
    assert all(all(seed % d for d in range(2, math.isqrt(seed) + 1)) for seed in repro_jobs.SEEDS), "primes"


def test_every_repro_variable_is_declared_by_the_drum_deck(tmp_path):
    from mk import joblist

    for job in repro_jobs.stiffness_jobs() + repro_jobs.paper_stiffness_jobs():
        joblist.deck_command(job, tmp_path / job.name, 1)
        joblist.deck_command(job, tmp_path / job.name, 1, bed_only=True)


def test_the_stiffness_check_has_four_seeds_at_each_e_and_the_paper_stiffness_once():
    jobs = repro_jobs.stiffness_jobs() + repro_jobs.paper_stiffness_jobs()
    counts = pd.Series([(job.variables["sigma"], job.variables["E"]) for job in jobs]).value_counts()
    assert {key: n for key, n in counts.items()} == {
        **{(s, e): 4 for s in (1.0, 1.5) for e in (5e6, 2e7, 1e8)},
        (1.0, 1e9): 1,
        (1.5, 1e9): 1,
    }
    assert {repro_jobs.paper_rpm(job) for job in jobs} == {30}


def test_cheap_points_get_two_seeds_before_dear_points_get_more():
    jobs = [repro_jobs.drum_job(s, 30, 5e6, k) for s in (1.0, 1.5) for k in (1, 2, 3, 4)]
    price = {1.0: 1.0, 1.5: 3.0}
    order = [job.name for job in repro_jobs.cheapest_first(jobs, lambda job: price[job.variables["sigma"]])]
    # keys: sphere seeds 1-2: 1, 3-4: 2; spheroid 1-2: 3, 3-4: 6
    assert [re.sub(r"drum_sigma([\d.]+)_.*_seed(\d)", r"\1/\2", name) for name in order] == [
        "1/1",
        "1/2",
        "1/3",
        "1/4",
        "1.5/1",
        "1.5/2",
        "1.5/3",
        "1.5/4",
    ]


@pytest.fixture
def curve(monkeypatch):
    """run_until_reached sees the Lacey curve and checkpoints this dict describes."""
    state = dict(curve=pd.DataFrame(columns=["time", "lacey"]), checkpoint=0.0)
    monkeypatch.setattr(repro_jobs, "lacey_curve", lambda job_dir: state["curve"])
    monkeypatch.setattr(repro_jobs, "last_checkpoint_s", lambda job_dir: state["checkpoint"])
    return state


def rising(end, rate):
    time = pd.Series([0.05 * k for k in range(int(end / 0.05) + 1)])
    return pd.DataFrame(dict(time=time, lacey=1 - (1 - time * rate).clip(lower=0)))


def test_a_job_rotates_its_minimum_then_on_until_the_lacey_index_reaches_0_9(curve, tmp_path):
    job = repro_jobs.drum_job(1.0, 30, 5e6, 1)
    assert repro_jobs.run_until_reached(job, tmp_path) == job, "nothing run yet: its own rotation first"
    curve["curve"] = rising(10.05, 0.05)  # M = 0.5 at 10 s; the deck ends on a whole frame, past 10 s
    longer = repro_jobs.run_until_reached(job, tmp_path)
    assert spec.rotation_s(longer.variables) == pytest.approx(10.05 + repro_jobs.EXTEND_S)
    curve["curve"] = rising(12.5, 0.08)  # M reaches 0.9 at 11.25 s
    assert repro_jobs.run_until_reached(job, tmp_path) is None
    curve["curve"] = rising(repro_jobs.MAX_ROTATION_S, 0.01)
    assert repro_jobs.run_until_reached(job, tmp_path) is None, "at most MAX_ROTATION_S"


def test_a_job_rotates_three_and_a_half_revolutions_and_its_steady_window_runs_from_one_and_a_half_to_the_end(
    curve, tmp_path
):
    job = repro_jobs.drum_job(1.5, 30, 2e7, 1)
    rpm = job.variables["rpm"]
    assert spec.rotation_s(job.variables) == pytest.approx(3.5 * 60 / rpm) == pytest.approx(4.95, abs=0.005)
    curve["curve"] = rising(4.95, 0.3)  # M = 0.9 at 3 s: the 3.5 revolutions are enough
    assert repro_jobs.run_until_reached(job, tmp_path) is None
    assert repro_jobs.steady_window_s(rpm, 7.45) == pytest.approx((1.5 * 60 / rpm, 7.45))


def test_a_finished_job_keeps_its_small_outputs_and_its_beds_record(tmp_path):
    job = repro_jobs.drum_job(1.0, 30, 5e6, 1)
    job_dir, bed = tmp_path / "run" / job.name, tmp_path / "run" / job.bed
    job_dir.mkdir(parents=True)
    bed.mkdir()
    for name in (*repro_jobs.KEPT, "run_info.json", "dump.0000000000.txt", "rotating.10.restart"):
        (job_dir / name).write_text("x")
    (bed / "bed_info.json").write_text(json.dumps(dict(at_rest=1)))
    (bed / "settled.restart").write_text("x")
    kept = repro_jobs.keep(job, job_dir, tmp_path / "kept")
    assert sorted(p.name for p in kept.iterdir()) == sorted([*repro_jobs.KEPT, "run_info.json", "bed_info.json"])


def test_the_build_is_named_by_the_commit_of_the_engine_sources():
    assert re.fullmatch(r"[0-9a-f]{12}(-dirty)?", repro_jobs.build_commit())


def test_the_cost_probe_measures_each_planned_shape_once(tmp_path):
    from mk import repro_cost_probe, repro_plan

    measured = pd.DataFrame(dict(sigma=[1.0, 1.5]))
    assert sorted(repro_cost_probe.unmeasured_shapes(measured)) == [0.5, 0.75, 3.0]
    probes = tmp_path / "probe.csv"
    pd.DataFrame(
        [dict(model="addon", sigma=3.0, E=5e6, np=2, steps=10, loop_s=1.0, cpu_per_particle_step_s=2e-5)]
    ).to_csv(probes, index=False)
    costs = repro_plan.measured_costs(pd.DataFrame(), probes)
    assert (
        costs[("addon", 3.0)] == 2e-5
        and costs[("sphere_addon", 1.0)] == repro_plan.cost.PER_PARTICLE_STEP[("sphere_addon", 1.0)]
    )
    # sigma 1.5's runs cost 0.4 as much per particle-step at 100 MPa as at the probe's 5 MPa: so does the probe
    kept = pd.DataFrame(
        [dict(model="addon", sigma=1.5, E=E, cpu_per_particle_step_s=c) for E, c in ((5e6, 5e-6), (1e8, 2e-6))]
    )
    costs = repro_plan.measured_costs(kept, probes)
    assert costs[("addon", 3.0, 1e8)] == pytest.approx(0.4 * 2e-5) and costs[("addon", 1.5, 1e8)] == 2e-6
    assert costs[("addon", 3.0, 5e6)] == pytest.approx(2e-5), "at the probe's own E: the probe"


def test_the_list_runs_the_stiffness_check_first_and_the_paper_stiffness_last(tmp_path):
    from mk import repro_plan

    jobs = repro_plan.job_list(tmp_path)  # nothing kept: E is not decided
    names = [job.name for job in jobs]
    assert names[:2] == ["drum_sigma1_rpm30_D100mm_E5MPa_seed1", "drum_sigma1_rpm30_D100mm_E5MPa_seed2"]
    assert [name.split("_E")[1] for name in names[-2:]] == ["1000MPa_seed1", "1000MPa_seed1"]
    assert len(names) == len(set(names)) == 26, "no minimal set before E is decided"


def test_once_e_is_chosen_the_minimal_set_follows_with_power_sized_seeds(tmp_path, monkeypatch):
    from mk import repro_claims, repro_plan

    decided = repro_plan.Decision("mixing_rate_per_s", pd.DataFrame(), pd.DataFrame(), {"mixing": 5e6, "energy": 1e8})
    monkeypatch.setattr(repro_plan, "decision", lambda table: decided)
    monkeypatch.setattr(repro_plan, "point_scatters", lambda table, rate, points, E: dict.fromkeys(points, 0.05))
    seeds, power = repro_plan.planned_seeds(tmp_path, 0.05, 5e6)
    assert all(2 <= n <= 10 for n in seeds.values()) and power >= repro_plan.POWER
    names = [job.name for job in repro_plan.job_list(tmp_path)]
    minimal = {
        f"drum_sigma{p.sigma:g}_rpm{p.paper_rpm:g}_D{p.paper_D * 500:g}mm_E5MPa_seed{k}"
        for p in repro_claims.minimal_points()
        for k in range(1, seeds[p] + 1)
    }
    assert minimal <= set(names)
    first_energy = min(k for k, name in enumerate(names) if "E100MPa" in name and "rpm50" in name)
    assert max(names.index(name) for name in minimal) < first_energy, "the headline claims' runs come first"
    last = seeds[repro_claims.Point(0.75)]
    assert f"drum_sigma0.75_rpm30_D100mm_E100MPa_seed{last}" in names, "the energy claims at their own E"


def unit_cost(point, replicate):
    return 1.0


def test_every_headline_claim_reaches_the_power_with_its_seeds_or_all_seeds_are_used():
    from mk import repro_plan, verdicts

    alpha = verdicts.ALPHA / len(repro_plan.headline_claims())
    for scatter in (0.05, 0.08, 0.105):
        seeds, least = repro_plan.seed_allocation(scatter, unit_cost)
        powers = [repro_plan.claim_power(c, scatter, seeds, alpha) for c in repro_plan.headline_claims()]
        assert least == pytest.approx(min(powers)) and least >= repro_plan.POWER, scatter
    capped, short = repro_plan.seed_allocation(0.5, unit_cost)
    assert max(capped.values()) == len(repro_jobs.SEEDS) and short < repro_plan.POWER, "capped at the seeds there are"


def test_cheap_points_get_more_seeds_and_kept_runs_count_first():
    from mk import repro_claims, repro_plan

    sphere, spheroids = repro_claims.Point(1.0), (repro_claims.Point(0.5), repro_claims.Point(3.0))

    def spheres_cheap(point, replicate):
        return 1.0 if point.sigma == 1.0 else 7.0

    seeds, _ = repro_plan.seed_allocation(0.105, spheres_cheap)
    assert all(seeds[sphere] > seeds[p] for p in spheroids), seeds
    even, _ = repro_plan.seed_allocation(0.105, unit_cost)
    cost = sum(spheres_cheap(p, k) for p, n in seeds.items() for k in range(1, n + 1))
    assert cost <= sum(spheres_cheap(p, k) for p, n in even.items() for k in range(1, n + 1))

    def kept_fifteen(point, replicate):  # sigma 1.5 has four kept runs: free
        return 0.0 if point.sigma == 1.5 and point.paper_D == repro_claims.PAPER_D and replicate <= 4 else 1.0

    assert repro_plan.seed_allocation(0.105, kept_fifteen)[0][repro_claims.Point(1.5)] >= 4


def scatter_by_class(spheres: float, spheroids: float) -> dict:
    from mk import repro_claims

    return {p: spheres if p.sigma == 1.0 else spheroids for p in repro_claims.minimal_points()}


def test_a_pairs_two_points_grow_together_and_a_quiet_dear_pair_gets_fewer_beds():
    from mk import repro_plan

    rpm = next(c for c in repro_plan.headline_claims() if c.paired)

    def dear_spheroids(point, replicate):
        return 1.0 if point.sigma == 1.0 else 7.0

    seeds, _ = repro_plan.seed_allocation(scatter_by_class(0.15, 0.05), dear_spheroids)
    (sphere_high, sphere_low), (spheroid_high, spheroid_low) = rpm.terms
    assert seeds[spheroid_high] <= seeds[spheroid_low] and seeds[sphere_high] <= seeds[sphere_low]
    assert min(seeds[spheroid_high], seeds[spheroid_low]) < min(seeds[sphere_high], seeds[sphere_low]), seeds
    even, _ = repro_plan.seed_allocation(scatter_by_class(0.1, 0.1), dear_spheroids)
    assert min(even[spheroid_high], even[spheroid_low]) >= min(seeds[spheroid_high], seeds[spheroid_low])


def test_every_point_gets_three_seeds_and_noisy_cheap_points_get_more():
    from mk import repro_claims, repro_plan

    def spheres_cheap(point, replicate):
        return 1.0 if point.sigma == 1.0 else 7.0

    seeds, least = repro_plan.seed_allocation(scatter_by_class(0.15, 0.05), spheres_cheap)
    assert min(seeds.values()) == repro_plan.MIN_OWN_SEEDS and least >= repro_plan.POWER
    assert seeds[repro_claims.Point(1.0)] > seeds[repro_claims.Point(3.0)]
    one_scatter, _ = repro_plan.seed_allocation(0.1, spheres_cheap)  # the spheroids' seeds follow their own scatter
    assert sum(seeds[p] for p in seeds if p.sigma != 1.0) < sum(one_scatter[p] for p in one_scatter if p.sigma != 1.0)


def test_the_scatter_is_pooled_per_shape_class_and_a_point_takes_its_own_where_larger():
    from mk import repro_claims, repro_plan

    def rows(sigma, E, level, factors, rpm=30):
        return [dict(sigma=sigma, paper_rpm=rpm, D=0.1, E=E, mixing_rate_per_s=level * f) for f in factors]

    quiet, noisy = (0.95, 1.0, 1.05), (0.7, 1.0, 1.3)
    table = pd.DataFrame(
        rows(1.0, 5e6, 0.2, noisy)
        + rows(1.0, 1e8, 0.1, noisy)
        + rows(1.0, 1e8, 0.3, noisy, rpm=50)
        + rows(1.5, 5e6, 0.3, quiet)
        + rows(1.5, 1e8, 0.35, quiet)
        + rows(3.0, 1e8, 0.25, noisy)
    )
    sd = {
        name: float(pd.Series([math.log(f) for f in factors]).std()) for name, factors in (("q", quiet), ("n", noisy))
    }
    spheroids = math.sqrt((2 * sd["q"] ** 2 + sd["n"] ** 2) / 3)  # pooled over three groups of 2 dof each
    classes = repro_plan.class_scatter(table, "mixing_rate_per_s")
    assert classes == pytest.approx({"spheres": sd["n"], "spheroids": spheroids}), "levels do not count"
    points = [repro_claims.Point(1.0), repro_claims.Point(1.5), repro_claims.Point(3.0), repro_claims.Point(0.5)]
    scatters = repro_plan.point_scatters(table, "mixing_rate_per_s", points, 1e8)
    assert scatters[points[0]] == pytest.approx(sd["n"])
    assert scatters[points[1]] == pytest.approx(spheroids), "a quiet point keeps its class's scatter"
    assert scatters[points[2]] == pytest.approx(sd["n"]), "a noisy point with 3 seeds takes its own"
    assert scatters[points[3]] == pytest.approx(spheroids), "a point without seeds takes its class's"
    only_spheres = table[table["sigma"] == 1.0]
    without_class = repro_plan.point_scatters(only_spheres, "mixing_rate_per_s", points, 1e8)
    assert without_class[points[3]] == pytest.approx(sd["n"]), "a class without runs takes the other's"


@pytest.mark.parametrize("seeds", [(5, 5, 5), (3, 5, 9)])
def test_the_planned_power_is_the_power_of_simulated_runs(seeds):
    """claim_power against the verdict test itself on simulated seeds: the rate of "agrees" when the true
    contrast is the effect of interest (spheroids 0.5 and 3 against spheres, weights 1/2, 1/2, -1), with
    as many seeds at every point and with different ones."""
    import numpy as np

    from mk import repro_claims, repro_plan, verdicts
    from postprocess.replicates import linear_contrast

    claim = next(c for c in repro_claims.claims() if c.name == "spheroids_mix_faster")
    scatter, alpha = 0.1, 0.025
    rng = np.random.default_rng(3)
    means = [0.5 * claim.effect, 0.5 * claim.effect, -0.5 * claim.effect]  # the contrast equals the effect
    hits = 0
    for _ in range(3000):
        samples = [rng.normal(mean, scatter, n) for mean, n in zip(means, seeds, strict=True)]
        hits += linear_contrast(samples, [w for _, w in claim.terms]).p_greater() < alpha
    per_point = {p: n for (p, _), n in zip(claim.terms, seeds, strict=True)}
    planned = repro_plan.claim_power(claim, scatter, per_point, alpha)
    assert hits / 3000 == pytest.approx(planned, abs=0.03)
    if len(set(seeds)) == 1:
        assert planned == pytest.approx(repro_plan.claim_power(claim, scatter, seeds[0], alpha))
    assert verdicts.ALPHA == alpha


def test_a_named_frozen_binary_is_used_as_it_is_and_a_missing_one_is_refused_by_name(tmp_path):
    (tmp_path / "bin").mkdir()
    kept = tmp_path / "bin" / "liggghts-abc123"
    kept.write_text("engine")
    assert repro_jobs.frozen_binary(tmp_path, "abc123") == (kept, "abc123")
    with pytest.raises(SystemExit, match=r"no frozen binary of build def456 .* \['abc123'\]"):
        repro_jobs.frozen_binary(tmp_path, "def456")


def test_no_insertion_seed_is_one_of_the_decks_own_seeds():
    """LIGGGHTS refuses an insertion whose seed equals its particle template's or distribution's."""
    lib = spec.REPO / "inputs" / "lib"
    fixed = set()
    for deck in [lib / "fill.in", *lib.glob("template_*.in")]:
        fixed |= {
            int(s) for s in re.findall(r"(?:particletemplate/\S+|particledistribution/\S+)\s+(\d+)", deck.read_text())
        }
    assert fixed, "the decks' own seeds were not found"
    assert not fixed & set(repro_jobs.SEEDS), fixed & set(repro_jobs.SEEDS)
    assert len(set(repro_jobs.SEEDS)) == len(repro_jobs.SEEDS)


def test_the_planned_power_is_the_power_of_simulated_runs_with_each_points_own_scatter():
    """claim_power with a scatter per point against the verdict test on simulated seeds: the spheroid contrast
    (noisy spheres, quiet spheroids, more sphere seeds) and the rpm claim through verdicts.contrast itself
    (per-bed differences of a noisy sphere pair with many beds and a quiet spheroid pair with few)."""
    import numpy as np

    from mk import repro_claims, repro_plan, verdicts
    from postprocess.replicates import linear_contrast

    rng = np.random.default_rng(4)
    alpha, draws = 0.025, 2000
    claim = next(c for c in repro_claims.claims() if c.name == "spheroids_mix_faster")
    sd = {p: (0.2 if p.sigma == 1.0 else 0.05) for p, _ in claim.terms}
    seeds = {p: (6 if p.sigma == 1.0 else 3) for p, _ in claim.terms}  # a power of about 0.44
    means = [0.5 * claim.effect, 0.5 * claim.effect, -0.5 * claim.effect]
    hits = 0
    for _ in range(draws):
        samples = [rng.normal(m, sd[p], seeds[p]) for m, (p, _) in zip(means, claim.terms, strict=True)]
        hits += linear_contrast(samples, [w for _, w in claim.terms]).p_greater() < alpha
    assert hits / draws == pytest.approx(repro_plan.claim_power(claim, sd, seeds, alpha), abs=0.03)

    rpm = next(c for c in repro_claims.claims() if c.name == "rate_rises_with_rpm")
    sd = {p: (0.2 if p.sigma == 1.0 else 0.04) for pair in rpm.terms for p in pair}
    seeds = {p: (5 if p.sigma == 1.0 else 3) for pair in rpm.terms for p in pair}  # about 0.59
    hits = 0
    for _ in range(draws):
        records = []
        for high, low in rpm.terms:
            for k in range(seeds[high]):
                bed = rng.normal(-1.5, 0.3)  # beds differ far more than the speeds do
                for point, shift in ((low, 0.0), (high, rpm.effect)):
                    rate = math.exp(bed + shift + rng.normal(0.0, sd[point]))
                    records.append(
                        dict(
                            sigma=point.sigma,
                            paper_rpm=point.paper_rpm,
                            D=point.paper_D / 2,
                            E=1e8,
                            bed=f"{k}",
                            mixing_rate_per_s=rate,
                        )
                    )
        found, counts = verdicts.contrast(rpm, pd.DataFrame(records), 1e8, "mixing_rate_per_s")
        hits += found.p_greater() < alpha
    assert counts == [5, 3]
    assert hits / draws == pytest.approx(repro_plan.claim_power(rpm, sd, seeds, alpha), abs=0.03)


def test_a_claim_without_scatter_between_seeds_is_planned_with_full_power():
    from mk import repro_plan

    claim = next(c for c in repro_plan.headline_claims() if c.name == "spheroids_mix_faster")
    assert repro_plan.claim_power(claim, 0.0, 3, 0.025 / 4) == 1.0


def test_the_headline_claim_with_the_least_left_to_run_comes_first(tmp_path):
    from mk import repro_claims, repro_plan

    claims = repro_plan.headline_claims()
    fill = next(c for c in claims if c.name == "rate_falls_with_fill")
    listed = [(p, repro_plan.point_job(p, 1e8, k)) for p in repro_claims.minimal_points() for k in (1, 2, 3)]
    # every job costs 1 and none is kept: the fill claim (4 points) is the cheapest to finish, but the
    # spheroid claim (3 points) is cheaper still
    ordered = repro_plan.claims_first(listed, claims, lambda job: 1.0, tmp_path)
    assert sorted(job.name for job in ordered) == sorted(job.name for _, job in listed), "each job once"
    spheroids = next(c for c in claims if c.name == "spheroids_mix_faster")
    first = {repro_plan.point_job(p, 1e8, k).name for p in spheroids.points() for k in (1, 2, 3)}
    assert {job.name for job in ordered[: len(first)]} == first
    # with the spheres' runs kept, the fill claim has the least left: only its two points at 8 % and σ 1.5
    for p, job in listed:
        if p in (repro_claims.Point(1.0), repro_claims.Point(1.5), repro_claims.Point(1.0, 30, repro_claims.FILL_8)):
            (tmp_path / job.name).mkdir()
            (tmp_path / job.name / "result.json").write_text("{}")
    ordered = repro_plan.claims_first(listed, claims, lambda job: 1.0, tmp_path)
    names = [job.name for job in ordered if not (tmp_path / job.name / "result.json").exists()]
    fill_left = {
        job.name for p, job in listed if p in fill.points() and not (tmp_path / job.name / "result.json").exists()
    }
    assert (
        set(names[: len(fill_left)]) == fill_left == {f"drum_sigma1.5_rpm30_D160mm_E100MPa_seed{k}" for k in (1, 2, 3)}
    )
