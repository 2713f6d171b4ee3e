"""mk/ablation.py: job list, model files against the whitelist, metrics and aggregation (no LIGGGHTS run)."""

import json
import re
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from scipy.special import erf

from mk import ablation
from postprocess.readers import Frame

REPO = Path(__file__).resolve().parents[2]

PREFIX = {"tangential": "TANGENTIAL_", "rolling_friction": "ROLLING_", "surface": "SURFACE_"}


def gran_model(contact_model: str) -> str:
    """GRAN_MODEL(...) line of a literal `model ... tangential ... [rolling_friction ...] [surface ...]` string."""
    words = dict(zip(contact_model.split()[0::2], contact_model.split()[1::2], strict=True))
    part = {key: PREFIX.get(key, "") + words[key].upper().replace("/", "_") for key in words}
    return (
        f"GRAN_MODEL({part['model']}, {part.get('tangential', 'TANGENTIAL_OFF')}, COHESION_OFF, "
        f"{part.get('rolling_friction', 'ROLLING_OFF')}, {part.get('surface', 'SURFACE_DEFAULT')})"
    )


def test_job_names_are_unique_and_the_ablation_set_comes_first():
    jobs = ablation.jobs()
    names = [job.name for job in jobs]
    assert len(set(names)) == len(names)
    assert names[:6] == ["addon", "stock_surface", "stock_normal", "stock_tangential", "stock_rolling", "stock"]
    assert {job.study for job in jobs} == {"ablation", "noise", "reduction"}
    # the run-to-run scatter, and the reference again alone on its core (its cost)
    assert [job.name for job in jobs if job.study == "noise"] == [
        "addon_seed2",
        "addon_repeat",
        "addon_seed3",
        "addon_seed4",
        "addon_seed5",
    ]
    seeds = [job.variables.get("seed") for job in jobs if job.study == "noise" or job.name == "addon"]
    assert len(set(seeds)) == len(seeds) - 1, "one seed per replicate (the repeat reuses the reference's)"
    for job in jobs:  # every job differs from the reference in the stated way only
        changed = {key for key, value in job.variables.items() if ablation.BASE.get(key) != value}
        assert len(changed) <= 2, (job.name, changed)


@pytest.mark.parametrize("model", sorted({job.variables["model"] for job in ablation.jobs()}))
def test_every_model_file_exists_and_its_combination_is_whitelisted(model):
    text = (REPO / "inputs" / "lib" / f"model_{model}.in").read_text()
    contact = re.search(r'^variable contact_model\s+string\s+"([^"]+)"', text, re.M).group(1)
    whitelist = (REPO / "liggghts_src_patch" / "style_contact_model_user.whitelist").read_text()
    assert whitelist.endswith("\n")
    assert gran_model(contact) in set(whitelist.splitlines())


def test_ablation_variants_swap_exactly_one_sub_model():
    def words(model):
        text = (REPO / "inputs" / "lib" / f"model_{model}.in").read_text()
        contact = re.search(r'contact_model\s+string\s+"([^"]+)"', text).group(1).split()
        return dict(zip(contact[0::2], contact[1::2], strict=True))

    addon = words("addon")
    for model, swapped in (
        ("abl_normal", {"model"}),
        ("abl_tangential", {"tangential"}),
        ("abl_rolling", {"rolling_friction"}),
        ("abl_surface", {"surface", "model"}),
    ):
        assert {key for key in addon if words(model)[key] != addon[key]} == swapped


def test_rotate_loop_time_sums_the_checkpoint_chunks_after_the_rotate_line(tmp_path):
    log = tmp_path / "log.liggghts"
    log.write_text(
        "Loop time of 12.5 on 1 procs for 100 steps with 300 atoms\nx\n"
        "rotate: from step 0\n"
        "Loop time of 3.25e+02 on 1 procs for 200 steps with 300 atoms\n"
        "Loop time of 20 on 1 procs for 200 steps with 300 atoms\n"
    )
    assert ablation.rotate_loop_time(log) == 345.0  # the fill run before it is not counted
    log.write_text("Loop time of 12.5 on 1 procs for 100 steps with 300 atoms\n")
    assert np.isnan(ablation.rotate_loop_time(log))
    assert np.isnan(ablation.rotate_loop_time(tmp_path / "missing"))


def bed_frame(step, angle, seed):
    rng = np.random.default_rng(seed)
    d, radius = 0.004, 0.05
    u, v = np.meshgrid(np.arange(-radius, radius, d), np.arange(-radius, radius, d))
    u, v = u.ravel() + 1e-4 * rng.standard_normal(u.size), v.ravel()
    keep = (u**2 + v**2 < (radius - d) ** 2) & (v < -0.03 + np.tan(np.radians(angle)) * u)
    count = int(keep.sum())
    atoms = pd.DataFrame(
        {
            "id": np.arange(1, count + 1),
            "type": 2,
            "x": u[keep],
            "y": v[keep],
            "z": 0.01,
            "vx": 0.1,
            "vy": 0.0,
            "vz": 0.0,
            "omegax": 0.0,
            "omegay": 0.0,
            "omegaz": 2.0,
            "mass": 1e-4,
            "radius": d / 2,
        }
    )
    return Frame(step, atoms)


def test_scene_metrics_skip_the_start_and_give_intervals():
    dt = 1e-3
    frames = [bed_frame(step, 25.0 if step >= 750 else 0.0, step) for step in range(0, 3000, 250)]
    metrics = ablation.scene_metrics(frames, dt, t_steady=0.75)
    assert metrics["steady_frames"] == 9
    assert metrics["repose_deg"] == pytest.approx(25.0, abs=2.0)
    assert metrics["repose_deg_low"] <= metrics["repose_deg"] <= metrics["repose_deg_high"]
    assert metrics["ke_trans_J_per_kg"] == pytest.approx(0.5 * 0.01, rel=0.2)  # per kg of bed: 1/2 v^2


def fake_result(name, family, rate, cpu, repose=30.0):
    return dict(
        ablation.BASE,
        name=name,
        family=family,
        what=name,
        study=family,
        mixing_rate_per_s=rate,
        ci95_low=rate - 0.05,
        ci95_high=rate + 0.05,
        final_lacey=0.95,
        repose_deg=repose,
        repose_deg_low=repose - 1,
        repose_deg_high=repose + 1,
        ke_trans_J_per_kg=1e-3,
        ke_trans_J_per_kg_low=0.9e-3,
        ke_trans_J_per_kg_high=1.1e-3,
        ke_rot_J_per_kg=1e-5,
        ke_rot_J_per_kg_low=0.8e-5,
        ke_rot_J_per_kg_high=1.2e-5,
        cpu_time_s=cpu,
        wall_time_s=cpu,
        rotate_loop_s=cpu * 0.8,
        load_average_1min=1.0,
        resumed_at_rotate=False,
        dt=1e-5,
    )


def test_aggregate_writes_both_tables_and_the_chart(tmp_path, monkeypatch):
    monkeypatch.setattr(ablation, "SHARED_CORE_RUNS", {"addon", "E1e7"})
    results, docs = tmp_path / "results", tmp_path / "docs"
    for row in (
        fake_result("addon", "ablation", 0.6, 600.0),
        fake_result("stock", "ablation", 0.5, 700.0),
        fake_result("E1e7", "reduction", 0.6, 900.0, repose=33.0),
        fake_result("addon_repeat", "noise", 0.6, 400.0),
        fake_result("L0.01", "reduction", 0.6, 200.0),
    ):
        (results / row["name"]).mkdir(parents=True)
        (results / row["name"] / "result.json").write_text(json.dumps(row))
    time = np.linspace(0, 3, 61)
    pd.DataFrame({"time": time, "lacey": 0.1 + 0.9 * erf(0.5 * time)}).to_csv(results / "addon" / "lacey.csv")
    docs.mkdir()
    pd.DataFrame(dict(name=["L0.01"] * 3, speedup=[1.5, 1.9, 1.7])).to_csv(docs / ablation.PAIRED_COST, index=False)
    ablation.aggregate(results, docs)
    abl = pd.read_csv(docs / "ablation_results.csv")
    assert abl.set_index("name").loc["addon", "rate_if1_per_s"] == pytest.approx(0.5, rel=1e-6)
    assert np.isnan(abl.set_index("name").loc["stock", "rate_if1_per_s"])  # no lacey.csv
    red = pd.read_csv(docs / "model_reduction_results.csv")
    assert list(abl["name"]) == ["addon", "stock", "addon_repeat"]  # the noise runs go into both tables
    assert list(red["name"]) == ["addon", "addon_repeat", "E1e7", "L0.01"]
    stock = abl.set_index("name").loc["stock"]
    assert stock["d_R_m"] == pytest.approx(-0.1)
    assert stock["d_R_m_ci95"] == pytest.approx(0.05 * np.sqrt(2))
    assert bool(stock["d_R_m_significant"])
    e7 = red.set_index("name").loc["E1e7"]
    assert e7["d_repose_rel"] == pytest.approx(0.1)
    assert e7["scene_error"] == pytest.approx(np.sqrt(0.1**2 / 4))
    assert e7["cpu_speedup"] == pytest.approx(600 / 900) and e7["core"] == "shared"  # against the reference's 600 s
    assert np.isnan(e7["speedup"])  # not probed
    own = red.set_index("name").loc["L0.01"]
    assert own["cpu_speedup"] == pytest.approx(400 / 200) and own["core"] == "own"  # against addon_repeat's 400 s
    assert (own["speedup"], own["speedup_min"], own["speedup_max"]) == (1.7, 1.5, 1.9)  # paired: median, range
    assert abl.set_index("name").loc["addon", "speedup"] == 1.0  # the reference is the unit
    assert (docs / "model_reduction_accuracy_vs_time.png").stat().st_size > 10000


def test_analyse_adds_scene_metrics_and_the_rotate_loop_time_to_the_study_result(tmp_path, monkeypatch):
    from postprocess.writers import write_text_dump
    from test_postprocess_cli import DT, drum_frames

    job = ablation.jobs()[0]
    job_dir = tmp_path / job.name
    job_dir.mkdir()
    for frame in drum_frames():
        write_text_dump(job_dir / f"dump.{frame.step:010d}.txt", [frame])
    (job_dir / "run_info.json").write_text(json.dumps(dict(schema=1, dt=DT, rpm=30)))
    (job_dir / "log.liggghts").write_text(
        "Loop time of 5 on 1 procs for 1 steps with 800 atoms\n"
        "rotate: from step 0\n"
        "Loop time of 7.5 on 1 procs for 1 steps with 800 atoms\n"
    )
    (job_dir / "cpu_segments.txt").write_text("300\n")  # an interrupted invocation
    monkeypatch.setattr(ablation, "RESULTS", tmp_path)
    monkeypatch.setattr(ablation.joblist, "run_deck", lambda *args: 10.0)  # the frames above are its output
    ablation.run_one(job, 1)
    result = json.loads((job_dir / "result.json").read_text())
    assert result["name"] == "addon" and result["family"] == "ablation"
    # the synthetic rotation starts 0.2 s after step 0 (the deck's starts at step 0): the free fit's I0
    # absorbs that delay, the paper's (I0 = 0 at step 0) cannot
    assert result["mixing_rate_free_per_s"] == pytest.approx(1.5, rel=0.3)
    assert abs(result["repose_deg"]) < 3.0  # the synthetic bed fills the lower half: flat surface
    assert result["steady_frames"] == 8
    assert result["rotate_loop_s"] == 7.5 and result["wall_time_s"] == 10.0
    assert 300.0 <= result["cpu_time_s"] < 310.0 and result["resumed_at_rotate"] is False
    assert set(ablation.COLUMNS) - set(result) == {"drum_wall", "rate_if1_per_s", "rate_if1_low", "rate_if1_high"}, (
        "all of the table's columns but those aggregate adds"
    )


def test_the_cost_probe_starts_from_the_checkpoint_nearest_the_middle_of_the_rotation(tmp_path):
    job = ablation.jobs()[0]  # 2 revolutions at 40 rpm: 3 s of rotation
    (tmp_path / "run_info.json").write_text(json.dumps(dict(schema=1, dt=1e-3)))
    assert ablation.probe_checkpoint(job, tmp_path) is None
    for step in (300, 1000, 2000, 2900):
        (tmp_path / f"rotating.{step}.restart").write_text("")
    assert ablation.probe_checkpoint(job, tmp_path).name == "rotating.1000.restart"  # 1.0 s and 2.0 s tie at 1.5 s
    with pytest.raises(ValueError, match="no rotating.*checkpoint"):
        ablation.probe_cost(job, tmp_path / "empty", tmp_path / "scratch")


def test_rotate_runs_reads_the_loop_times_and_steps_of_the_rotate_stage_only(tmp_path):
    log = tmp_path / "log.liggghts"
    log.write_text(
        "Loop time of 5 on 1 procs for 100 steps with 300 atoms\n"  # settle: not counted
        "rotate: from step 0\n"
        "Loop time of 7.5 on 1 procs for 3000 steps with 300 atoms\n"
        "Loop time of 2.5 on 2 procs for 1000 steps with 300 atoms\n"
    )
    assert ablation.joblist.rotate_runs(log) == [(7.5, 3000), (2.5, 1000)]
    assert ablation.rotate_loop_time(log) == 10.0
    assert ablation.joblist.rotate_runs(tmp_path / "missing.log") == []
    assert np.isnan(ablation.rotate_loop_time(tmp_path / "x"))


def test_paired_costs_time_the_reference_and_the_job_back_to_back_in_alternating_order(monkeypatch, tmp_path):
    timed = []
    costs = {ablation.COST_REFERENCE: 200.0, "L0.01": 100.0}

    def fake_probe(job, job_dir, scratch, steps):
        timed.append(job.name)
        scratch.mkdir()
        return costs[job.name] * (1.1 if len(timed) == 3 else 1.0)  # one noisy probe

    monkeypatch.setattr(ablation, "probe_cost", fake_probe)
    record = tmp_path / "paired.csv"
    pd.DataFrame(dict(name=["L0.01", "N150"], repeat=[0, 0], speedup=[9.0, 2.5])).to_csv(record, index=False)
    table = ablation.paired_costs(["L0.01"], steps=10, repeats=3, results=tmp_path, record=record)
    assert timed == [
        ablation.COST_REFERENCE,
        "L0.01",
        "L0.01",
        ablation.COST_REFERENCE,
        ablation.COST_REFERENCE,
        "L0.01",
    ]
    assert list(table["speedup"]) == pytest.approx([2.0, 2.0 / 1.1, 2.0])
    kept = pd.read_csv(record)  # L0.01's old row replaced, N150's kept
    assert sorted(kept["name"]) == ["L0.01"] * 3 + ["N150"] and 9.0 not in set(kept["speedup"])


def test_cost_names_jobs_it_cannot_probe(monkeypatch, tmp_path, capsys):
    monkeypatch.setattr(ablation, "RESULTS", tmp_path)
    monkeypatch.setattr(ablation, "DOCS", tmp_path / "docs")

    def no_probe(*args, **kwargs):
        raise AssertionError("a refused cost command must not start a probe")

    monkeypatch.setattr(ablation, "probe_cost", no_probe)
    with pytest.raises(SystemExit):
        ablation.main(["cost"])
    assert f"the cost reference {ablation.COST_REFERENCE} has no finished run" in capsys.readouterr().err
    for name in (ablation.COST_REFERENCE, "L0.01"):
        (tmp_path / name).mkdir()
        (tmp_path / name / "rotating.100.restart").write_text("")
    (tmp_path / ablation.COST_REFERENCE / "result.json").write_text("{}")  # L0.01 has not finished
    with pytest.raises(SystemExit):
        ablation.main(["cost", "--only", "L0.01"])
    assert "not finished or without a rotating.*.restart checkpoint: L0.01" in capsys.readouterr().err


def test_cost_refuses_a_probe_of_no_steps(capsys):
    with pytest.raises(SystemExit):
        ablation.main(["cost", "--steps", "0"])
    assert "--steps and --repeats must be >= 1, got 0 and 4" in capsys.readouterr().err


def test_replicate_scatter_gives_a_prediction_interval_for_one_more_reference_run():
    rows = [
        dict(
            name="addon",
            family="ablation",
            mixing_rate_per_s=0.8,
            repose_deg=30.0,
            ke_trans_J_per_kg=6.0,
            ke_rot_J_per_kg=1.7,
        ),
        dict(
            name="addon_seed2",
            family="noise",
            mixing_rate_per_s=0.9,
            repose_deg=31.0,
            ke_trans_J_per_kg=7.0,
            ke_rot_J_per_kg=1.7,
        ),
        dict(
            name="addon_repeat",
            family="noise",
            mixing_rate_per_s=0.7,
            repose_deg=32.0,
            ke_trans_J_per_kg=6.5,
            ke_rot_J_per_kg=1.8,
        ),
        dict(
            name="spheres",
            family="reduction",
            mixing_rate_per_s=0.8,
            repose_deg=21.0,
            ke_trans_J_per_kg=6.5,
            ke_rot_J_per_kg=1.75,
        ),
    ]
    table = ablation.replicate_scatter(pd.DataFrame(rows)).set_index("name")
    # repose: mean 31, s = 1, t(2) = 4.303, sqrt(1 + 1/3): 31 +- 4.969
    assert table.loc["spheres", "repose_pi95_low"] == pytest.approx(31 - 4.303 * np.sqrt(4 / 3), rel=1e-3)
    assert table.loc["spheres", "d_repose_beyond_replicates"]
    assert not table.loc["spheres", "d_R_m_beyond_replicates"] and not table.loc["spheres", "d_E_r_beyond_replicates"]
    assert "repose_pi95_low" not in ablation.replicate_scatter(pd.DataFrame(rows[::3]))  # 2 runs: no interval


@pytest.mark.parametrize(
    "argv, message",
    [
        (["run", "--only", "addon", "no_such_job"], "unknown job.*no_such_job"),
        (["run-one", "--index", "99"], r"--index must be in 0\.\.\d+, got 99"),
    ],
)
def test_bad_job_selection_is_a_usage_error_naming_it(argv, message, capsys):
    with pytest.raises(SystemExit):
        ablation.main(argv)
    assert re.search(message, capsys.readouterr().err)
