"""Ablation and model reduction on the demo drum, as a resumable job list (``make ablation``).

    python mk/ablation.py list
    python mk/ablation.py run       [--np 1] [--only NAME ...]     (runs what is not finished, then aggregates)
    python mk/ablation.py run-one   --index K [--np 1]
    python mk/ablation.py cost      [--steps 3000] [--repeats 4] [--only NAME ...]   (paired cost probes)
    python mk/ablation.py aggregate

The demo drum (mk/demo.sh: 300 spheroids sigma = 1.5, D = 100 mm periodic slice L = 20 mm, E = 5 MPa,
40 rpm), shortened to 2 revolutions (3 s; the erf fit of eq. 11 still sees the curve rise to its
plateau). Three families:

* ``ablation``: the add-on model with one sub-model swapped to stock (surface, normal, tangential,
  rolling; inputs/lib/model_abl_*.in), plus all add-on and all stock. hertz/curvature needs
  surface superquadric/midway, so the stock-surface variant also has stock hertz (and
  rollingEffectiveRadius on, which cdt/curvature needs with the stock surface).
* ``noise``: the all add-on run with another insertion seed. Its change against the reference is the
  run-to-run scatter that the per-run intervals (fit and frame scatter) leave out: the noise floor
  against which every swap and reduction is read. And the reference run again, alone on its core: the
  jobs in SHARED_CORE_RUNS ran two to a core (Open MPI bound both to core 0), so their CPU times carry that
  load, and the repeat measures how much.
* ``reduction``: the all add-on run (the reference) with one reduction each: E 10 MPa / 100 MPa / 1 GPa
  at their own Rayleigh dt, slice length (L = 10 mm with 150 particles, and L = 40 mm with 600), particle
  count (150 particles of 2^(1/3) x the size: same fill), the analytic drum (primitive zcylinder)
  instead of the STL mesh, the sphere paths (sigma = 1: add-on atom style superquadric/midway, whose
  spheres are solved in closed form; stock atom_style sphere with the add-on's friction laws) and the
  ellipsoid path (n = 2.001 forces the add-on's general superquadric path, a negligible change of shape),
  and the plain Hertz force instead of the energy-consistent one (energyConsistent off).

Each job runs through mk/joblist.py (a job is done when its result.json exists; an interrupted job
continues from its latest checkpoint and keeps the CPU time of every invocation); R_m comes from
mk/study.py's analyse. Results go to
results/ablation/<job>/; ``aggregate`` writes docs/ablation_results.csv,
docs/model_reduction_results.csv and docs/model_reduction_accuracy_vs_time.png.
Metrics per job: R_m with its 95 % interval (erf fit, I0 and If free), the dynamic angle of repose
(postprocess.repose) and the translational / rotational kinetic-energy means over t >= T_STEADY
(Student-t 95 % intervals over the frames), the job's CPU time (LIGGGHTS and mpirun, user + sys) and
wall times. Whole-job CPU times taken hours apart on this shared machine differ by up to 1.5x for the
same work, so ``cost`` measures the speed-ups side by side: from a checkpoint in the middle of each
job's rotation it times PROBE_STEPS steps of the job and of COST_REFERENCE back to back, alternating
which goes first, and writes docs/ablation_paired_cost.csv, which ``aggregate`` then uses.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import tempfile
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from mk import joblist, spec, study
from postprocess.energy import KineticEnergy
from postprocess.mixing_rate import MixingRateFit
from postprocess.readers import read_frames
from postprocess.repose import ReposeAngle, mean_ci95
from postprocess.run_info import RUN_INFO

REPO = spec.REPO
RESULTS = REPO / "results" / "ablation"
DOCS = REPO / "docs"
T_STEADY = 0.75  # s after the start of rotation (half a revolution at 40 rpm) before the means start

# mk/demo.sh's drum, 2 revolutions instead of 3; a checkpoint every 0.1 s of rotation (1/30 of it), so that
# an interrupted job (E = 1 GPa takes about 4 h of CPU) loses little when it continues
BASE = dict(
    model="addon",
    N=300,
    r_eq=0.002,
    sigma=1.5,
    n=2,
    D=0.1,
    L=0.02,
    E=5e6,
    rpm=40,
    revolutions=2,
    fill_time=0.4,
    settle_time=0.2,
    settle_max_time=0.2,  # settled for a fixed 0.2 s, as when its results were measured
    dump_every_s=0.05,
    thermo_every=20000,
    checkpoint_every_s=0.1,
)
REFERENCE = "addon"  # the all add-on run: the ablation's base and the reduction's reference
# the reference run again (same deck and seed, with checkpoints), alone on its core: the base of the
# speed-ups, whole-job and paired
COST_REFERENCE = "addon_repeat"
PROBE_STEPS = 3000  # rotation steps per cost probe: about 4 s of the reference
# Two jobs whose recorded CPU time was taken two at a time with both LIGGGHTS processes
# bound to core 0 (Open MPI's default for every mpirun), which raised their CPU time: the reference took
# 1031 s that way and 728 s alone on a core (addon_repeat). Their whole-job speed-ups are taken against
# the reference under the same load; all others against COST_REFERENCE.
SHARED_CORE_RUNS = {"addon", "addon_seed2"}


@dataclass(frozen=True)
class AblationJob(spec.Job):
    label: str = ""
    what: str = ""

    @property
    def name(self) -> str:
        return self.label


def job(family: str, label: str, what: str, **changes) -> AblationJob:
    return AblationJob(family, "in.drum_periodic", dict(BASE, **changes), label=label, what=what)


def jobs() -> list[AblationJob]:
    """In run order: the ablation set first, the cheap reductions next, the dear ones last."""
    coarse = round(0.002 * 2 ** (1 / 3), 6)
    return [
        job("ablation", REFERENCE, "all add-on (reference)"),
        job("ablation", "stock_surface", "surface stock (needs stock hertz too)", model="abl_surface"),
        job("ablation", "stock_normal", "normal stock (hertz)", model="abl_normal"),
        job("ablation", "stock_tangential", "tangential stock (history)", model="abl_tangential"),
        job("ablation", "stock_rolling", "rolling stock (cdt)", model="abl_rolling"),
        job("ablation", "stock", "all stock", model="stock"),
        job("noise", "addon_seed2", "all add-on, another insertion seed", seed=15485863),
        job("noise", "addon_repeat", "all add-on again, own core (cost of the reference)"),
        *(
            job("noise", f"addon_seed{k}", f"all add-on, insertion seed {k}", seed=seed)
            for k, seed in ((3, 67867967), (4, 86028121), (5, 104395301))
        ),
        job("reduction", "E1e7", "E = 10 MPa", E=1e7),
        job("reduction", "L0.01", "slice L = 10 mm (150 particles)", L=0.01, N=150),
        job("reduction", "N150", "150 particles of 1.26 x size", N=150, r_eq=coarse),
        job("reduction", "primitive", "analytic drum (zcylinder)", drum_wall="primitive"),
        job("reduction", "sphere_midway", "spheres, add-on sphere path", sigma=1.0),
        job("reduction", "sphere_granular", "spheres, atom_style sphere", sigma=1.0, model="sphere_addon"),
        job("reduction", "general_path", "n = 2.001 (no ellipsoid path)", n=2.001),
        job(
            "reduction",
            "plain_force",
            "plain force (energyConsistent off)",
            contact_settings="curvatureCapFactor 10 energyConsistent off",
        ),
        job("reduction", "L0.04", "slice L = 40 mm (600 particles)", L=0.04, N=600),
        job("reduction", "E1e8", "E = 100 MPa", E=1e8),
        job("reduction", "E1e9", "E = 1 GPa (the paper's)", E=1e9),
    ]


def rotate_loop_time(log: Path) -> float:
    """Wall seconds of the rotate stage in a LIGGGHTS log (NaN without one)."""
    runs = joblist.rotate_runs(log)
    return sum(seconds for seconds, _ in runs) if runs else float("nan")


def scene_metrics(frames, dt: float, t_steady: float = T_STEADY) -> dict:
    """Dynamic angle of repose and the means of the kinetic energies per unit mass of the bed (J/kg, so that
    slices and particle counts compare), with 95 % intervals, over t >= t_steady."""
    steady = [frame for frame in frames if frame.step * dt >= t_steady - 1e-12]
    if len(steady) < 2:
        raise ValueError(f"fewer than 2 frames after t = {t_steady} s")
    result = {"steady_frames": len(steady)}
    angles = ReposeAngle(steady, axis="z", dt=dt).run().results
    for key, values in (("repose_deg", angles["angle_deg"]),):
        result[key], result[f"{key}_low"], result[f"{key}_high"] = mean_ci95(values)
    energies = KineticEnergy(steady, dt=dt).run().results
    bed_mass = np.array([frame.atoms["mass"].sum() for frame in steady])
    for key, column in (("ke_trans_J_per_kg", "translational"), ("ke_rot_J_per_kg", "rotational")):
        result[key], result[f"{key}_low"], result[f"{key}_high"] = mean_ci95(energies[column].to_numpy() / bed_mass)
    return result


def job_scene_metrics(job_dir: Path) -> dict:
    """scene_metrics of a job folder's dumps, with its dt (run_info.json)."""
    frames = read_frames(sorted(job_dir.glob("dump.*.txt")))
    dt = joblist.run_dt(job_dir)
    return dict(scene_metrics(frames, dt), dt=dt)


def analyse(job: AblationJob, job_dir: Path, wall_time: float) -> dict:
    """joblist.run_job's analyse hook: study.analyse (R_m) plus the scene metrics and the rotate stage's loop
    time (joblist adds the CPU time of all the job's invocations)."""
    result = study.analyse(job, job_dir, wall_time)
    result.update(
        job_scene_metrics(job_dir),
        family=job.study,
        what=job.what,
        rotate_loop_s=rotate_loop_time(job_dir / "log.liggghts"),
        load_average_1min=os.getloadavg()[0],
    )
    return result


def run_one(item: AblationJob, np_ranks: int) -> None:
    joblist.run_job(item, RESULTS, np_ranks, analyse, tag="ablation")


# ---------------------------------------------------------------- paired cost

PAIRED_COST = "ablation_paired_cost.csv"


def checkpoint_step(path: Path) -> int | None:
    """The step of a rotating.<step>.restart checkpoint, None for any other name."""
    match = re.fullmatch(r"rotating\.(\d+)\.restart", path.name)
    return int(match[1]) if match else None


def probe_checkpoint(job: AblationJob, job_dir: Path) -> Path | None:
    """The job's rotation checkpoint nearest the middle of its rotation (steady flow; the earlier one of
    a tie), None without any."""
    checkpoints = {
        checkpoint_step(path): path for path in job_dir.glob("rotating.*.restart") if checkpoint_step(path) is not None
    }
    if not checkpoints:
        return None
    middle = 0.5 * spec.seconds_of(job.variables["revolutions"], job.variables["rpm"]) / joblist.run_dt(job_dir)
    return checkpoints[min(checkpoints, key=lambda step: (abs(step - middle), step))]


def probe_cost(job: AblationJob, job_dir: Path, scratch: Path, steps: int = PROBE_STEPS) -> float:
    """Loop wall seconds per simulated second of rotation (so that dt counts), timed over the np-1 steps
    continued from the job's probe checkpoint in the empty folder `scratch`: `steps`, and up to one
    frame interval more (the deck ends a rotation on a dumped step)."""
    checkpoint = probe_checkpoint(job, job_dir)
    if checkpoint is None:
        raise ValueError(f"{job.name}: no rotating.*.restart checkpoint in {job_dir} to probe")
    scratch.mkdir(parents=True)
    shutil.copy2(checkpoint, scratch)
    dt = joblist.run_dt(job_dir)
    end_s = (checkpoint_step(checkpoint) + steps - 0.5) * dt  # the deck rounds the rotation's steps up
    revolutions = spec.revolutions_in(end_s, job.variables["rpm"])
    variables = dict(job.variables, revolutions=revolutions, checkpoint_every_s=2 * end_s)
    joblist.run_deck(replace(job, variables=variables), scratch, 1)
    runs = joblist.rotate_runs(scratch / "log.liggghts")
    if not runs:
        raise RuntimeError(f"{job.name}: the cost probe ran no rotation; see {scratch}/screen.txt")
    return sum(seconds for seconds, _ in runs) / (sum(count for _, count in runs) * dt)


def merge_paired(rows, path: Path) -> None:
    """Writes the probe rows of some jobs into the CSV at path, replacing only those jobs' earlier rows."""
    import pandas as pd

    new = pd.DataFrame(rows)
    if path.exists():
        old = pd.read_csv(path)
        new = pd.concat([old[~old["name"].isin(new["name"])], new], ignore_index=True)
    path.parent.mkdir(parents=True, exist_ok=True)
    new.to_csv(path, index=False, float_format="%.6g")


def paired_costs(
    names: list[str],
    steps: int = PROBE_STEPS,
    repeats: int = 4,
    results: Path | None = None,
    record: Path | None = None,
):
    """Per job and repeat, the probe costs of COST_REFERENCE and of the job, timed back to back (the
    reference first in even repeats), and speedup = reference cost / job cost; each job's rows go into
    the CSV `record` (merge_paired) as soon as they are measured. The reference against itself measures
    the method's scatter."""
    import pandas as pd

    results = results or RESULTS
    by_name = {item.name: item for item in jobs()}
    reference = by_name[COST_REFERENCE]
    rows = []
    with tempfile.TemporaryDirectory(prefix="ablation_cost_") as tmp:
        for name in names:
            for repeat in range(repeats):
                pair = [("reference", reference), ("job", by_name[name])]
                costs = {}
                for role, item in pair if repeat % 2 == 0 else pair[::-1]:
                    scratch = Path(tmp) / f"{name}.{repeat}.{role}"
                    costs[role] = probe_cost(item, results / item.name, scratch, steps)
                    shutil.rmtree(scratch)
                rows.append(
                    dict(
                        name=name,
                        repeat=repeat,
                        steps=steps,
                        reference_cost=costs["reference"],
                        job_cost=costs["job"],
                        speedup=costs["reference"] / costs["job"],
                    )
                )
                print(
                    f"ablation cost: {name} repeat {repeat}: speed-up {rows[-1]['speedup']:.3f} "
                    f"(loop s per simulated s: reference {costs['reference']:.1f}, job {costs['job']:.1f})",
                    flush=True,
                )
            if record is not None:
                merge_paired(rows[-repeats:], record)
    return pd.DataFrame(rows)


def probeable(results: Path | None = None) -> list[str]:
    """Finished jobs with a checkpoint to probe (in results, default RESULTS), in list order."""
    results = results or RESULTS
    return [
        item.name
        for item in jobs()
        if (results / item.name / "result.json").exists() and any((results / item.name).glob("rotating.*.restart"))
    ]


def cost_jobs(parser, items: list, args) -> list[str]:
    """The jobs `cost` probes: those of --only, else every probeable one but the REFERENCE (the unit); a
    usage error when COST_REFERENCE or a job asked for cannot be probed."""
    available = probeable()
    if COST_REFERENCE not in available:
        parser.error(
            f"the cost reference {COST_REFERENCE} has no finished run with a rotating.*.restart "
            f"checkpoint in {RESULTS}; run it first (run --only {COST_REFERENCE})"
        )
    names = (
        [item.name for item in joblist.selected_jobs(parser, items, args)]
        if args.only
        else [name for name in available if name != REFERENCE]
    )
    missing = [name for name in names if name not in available]
    if missing:
        parser.error(f"not finished or without a rotating.*.restart checkpoint: {', '.join(missing)}")
    return names


# ---------------------------------------------------------------- aggregate

METRICS = [
    ("mixing_rate_per_s", "ci95_low", "ci95_high", "R_m"),
    ("repose_deg", "repose_deg_low", "repose_deg_high", "repose"),
    ("ke_trans_J_per_kg", "ke_trans_J_per_kg_low", "ke_trans_J_per_kg_high", "E_t"),
    ("ke_rot_J_per_kg", "ke_rot_J_per_kg_low", "ke_rot_J_per_kg_high", "E_r"),
]


def compare(table, reference: dict):
    """Adds, per metric, the change against the reference row, its relative value, the 95 % half-width
    of the change (half-widths added in quadrature) and whether it exceeds it; and the whole-scene error:
    the RMS of the relative changes, with its propagated 95 % half-width."""
    table = table.copy()
    squares, variances = 0.0, 0.0
    for value, low, high, short in METRICS:
        half = (table[high] - table[low]) / 2
        ref_half = (reference[high] - reference[low]) / 2
        delta = table[value] - reference[value]
        table[f"d_{short}"] = delta
        table[f"d_{short}_rel"] = delta / abs(reference[value])
        table[f"d_{short}_ci95"] = np.sqrt(half**2 + ref_half**2)
        table[f"d_{short}_significant"] = delta.abs() > table[f"d_{short}_ci95"]
        squares = squares + table[f"d_{short}_rel"] ** 2
        variances = variances + (table[f"d_{short}_rel"] * table[f"d_{short}_ci95"] / abs(reference[value])) ** 2
    count = len(METRICS)
    table["scene_error"] = np.sqrt(squares / count)
    rms = table["scene_error"].where(table["scene_error"] > 0, np.nan)
    table["scene_error_ci95"] = (np.sqrt(variances) / (count * rms)).fillna(
        np.sqrt(sum((table[f"d_{s}_ci95"] / abs(reference[v])) ** 2 for v, _, _, s in METRICS) / count)
    )
    return table


def replicate_scatter(table):
    """Per metric, the 95 % prediction interval of one more run of the reference, from the reference and
    its replicates (family noise): mean +- t(n-1) s sqrt(1 + 1/n). Adds {short}_pi95_low/high and
    d_{short}_beyond_replicates (the value lies outside it); unchanged with fewer than 3 such runs."""
    from scipy import stats

    runs = table[(table["name"] == REFERENCE) | (table["family"] == "noise")]
    if len(runs) < 3:
        return table
    table = table.copy()
    n = len(runs)
    for value, _, _, short in METRICS:
        mean, spread = runs[value].mean(), runs[value].std(ddof=1)
        half = stats.t.ppf(0.975, n - 1) * spread * np.sqrt(1 + 1 / n)
        table[f"{short}_pi95_low"], table[f"{short}_pi95_high"] = mean - half, mean + half
        table[f"d_{short}_beyond_replicates"] = (table[value] - mean).abs() > half
    return table


def speedups(table, paired=None):
    """cpu_speedup: the whole-job CPU time of the reference run under the same load (SHARED_CORE_RUNS: the
    reference; else COST_REFERENCE) over the job's, NaN where that reference has not run. speedup (and
    speedup_min / _max over the repeats): the median paired speed-up of `paired` (paired_costs' rows);
    1 for the REFERENCE, whose deck COST_REFERENCE repeats; NaN for a job not probed."""
    cpu = table.set_index("name")["cpu_time_s"]
    shared = table["name"].isin(SHARED_CORE_RUNS)
    table = table.assign(core=np.where(shared, "shared", "own"))
    base = np.where(shared, cpu.get(REFERENCE, np.nan), cpu.get(COST_REFERENCE, np.nan))
    table = table.assign(cpu_speedup=base / table["cpu_time_s"])
    summary = (
        {}
        if paired is None or not len(paired)
        else paired.groupby("name")["speedup"].agg(["median", "min", "max"]).to_dict("index")
    )
    summary[REFERENCE] = dict(median=1.0, min=1.0, max=1.0)
    for column, statistic in (("speedup", "median"), ("speedup_min", "min"), ("speedup_max", "max")):
        table[column] = table["name"].map(lambda name: summary.get(name, {}).get(statistic, np.nan))  # noqa: B023 (used at once)
    return table


def plot(table, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (left, right) = plt.subplots(1, 2, figsize=(13, 5.2))
    noise = table.loc[table["family"] == "noise", "scene_error"]
    if len(noise):
        left.axhspan(0, 100 * noise.max(), color="0.9", zorder=0, label="scatter of the replicates (grey)")
    for _, row in table.iterrows():
        colour = (
            {"reduction": "C0", "ablation": "C1", "noise": "0.5"}[row["family"]] if row["name"] != REFERENCE else "k"
        )
        error, half = 100 * row["scene_error"], 100 * row["scene_error_ci95"]
        paired = np.isfinite(row["speedup"])
        cost = 1.0 / (row["speedup"] if paired else row["cpu_speedup"])
        xerr = [[cost - 1.0 / row["speedup_max"]], [1.0 / row["speedup_min"] - cost]] if paired else None
        left.errorbar(
            cost,
            error,
            xerr=xerr,
            yerr=[[min(half, error)], [half]],
            fmt="o",
            color=colour,
            capsize=3,
            markerfacecolor=colour if paired else "white",
        )
        label = row["name"] + (" (bar: its own interval)" if row["name"] == REFERENCE else "")
        left.annotate(label, (cost, error), textcoords="offset points", xytext=(4, 4), fontsize=8)
    left.set_xscale("log")
    left.set_xlabel(
        "cost against the reference, np 1: paired probes, loop time per simulated second, "
        "range of the repeats\n(hollow: not probed, whole-job CPU time against the reference's)"
    )
    left.set_ylabel(
        "whole-scene error against the all add-on run (%)\nRMS of the relative changes of R_m, repose angle, E_t, E_r"
    )
    left.set_title("blue: reductions, orange: ablation, grey: replicates", fontsize=10)
    left.grid(True, which="both", alpha=0.3)
    left.legend(fontsize=8, loc="upper right")
    markers = dict(R_m="o", repose="s", E_t="^", E_r="v")
    order = list(table["name"])
    for k, (_, _, _, short) in enumerate(METRICS):
        x = np.arange(len(order)) + (k - 1.5) * 0.18
        right.errorbar(
            x,
            100 * table[f"d_{short}_rel"],
            yerr=100 * table[f"d_{short}_ci95"] / abs(table.loc[table["name"] == REFERENCE, METRICS[k][0]].iloc[0]),
            fmt=markers[short],
            capsize=2,
            label=short,
            linestyle="none",
        )
    right.axhline(0, color="k", lw=0.8)
    right.set_xticks(np.arange(len(order)))
    right.set_xticklabels(order, rotation=60, ha="right", fontsize=8)
    right.set_ylabel("change against the all add-on run (%), 95 % interval")
    right.legend(fontsize=8)
    right.grid(True, axis="y", alpha=0.3)
    fig.suptitle(
        f"Demo drum (300 spheroids sigma 1.5, D 100 mm, L 20 mm, 40 rpm, {BASE['revolutions']} rev.)\n"
        f"one realisation per job and {len(noise)} replicates of the reference; error bars: fit / "
        "frame-scatter intervals",
        fontsize=10,
    )
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


COLUMNS = [
    "family",
    "name",
    "what",
    "model",
    "E",
    "dt",
    "L",
    "N",
    "r_eq",
    "sigma",
    "n",
    "drum_wall",
    "mixing_rate_per_s",
    "ci95_low",
    "ci95_high",
    "final_lacey",
    "rate_if1_per_s",
    "rate_if1_low",
    "rate_if1_high",
    "repose_deg",
    "repose_deg_low",
    "repose_deg_high",
    "ke_trans_J_per_kg",
    "ke_trans_J_per_kg_low",
    "ke_trans_J_per_kg_high",
    "ke_rot_J_per_kg",
    "ke_rot_J_per_kg_low",
    "ke_rot_J_per_kg_high",
    "cpu_time_s",
    "wall_time_s",
    "rotate_loop_s",
    "load_average_1min",
    "resumed_at_rotate",
]  # then compare's, speedups' and replicate_scatter's


def fit_fixed_if(lacey) -> dict:
    """R_m of eq. 11 with If held at 1 and I0 free, with its 95 % interval (NaN if the fit fails)."""
    try:
        fit = MixingRateFit(lacey["time"], lacey["lacey"], fix_if=1.0).run().results
    except ValueError:
        return dict(rate_if1_per_s=float("nan"), rate_if1_low=float("nan"), rate_if1_high=float("nan"))
    return dict(rate_if1_per_s=fit.rate, rate_if1_low=fit.ci95[0], rate_if1_high=fit.ci95[1])


def aggregate(results: Path | None = None, docs: Path | None = None) -> None:
    """The tables and the chart of the finished jobs in results (default RESULTS) into docs (DOCS)."""
    import pandas as pd

    results, docs = results or RESULTS, docs or DOCS
    rows = [json.loads(path.read_text()) for path in sorted(results.glob("*/result.json"))]
    if not rows:
        print(f"ablation: no finished jobs in {results}")
        return
    listed = jobs()
    order = {item.name: k for k, item in enumerate(listed)}
    labels = {item.name: item.what for item in listed}
    for row in rows:
        row["what"] = labels.get(row["name"], row.get("what"))  # the job list's words, not those of its run
        job_dir = results / row["name"]
        if (job_dir / RUN_INFO).exists():  # the scene metrics as defined now, from the job's frames
            row.update(job_scene_metrics(job_dir))
        lacey_csv = job_dir / "lacey.csv"
        if lacey_csv.exists():  # second fit with If = 1 (fully mixed): less sensitive to a plateau not yet reached
            row.update(fit_fixed_if(pd.read_csv(lacey_csv)))
    table = pd.DataFrame(rows)
    table["drum_wall"] = table.get("drum_wall", pd.Series(index=table.index, dtype=object)).fillna("mesh")
    table = table.sort_values("name", key=lambda names: names.map(lambda n: order.get(n, len(order))))
    table = table[[c for c in COLUMNS if c in table.columns]]
    docs.mkdir(parents=True, exist_ok=True)
    if REFERENCE in set(table["name"]):
        table = compare(table, table[table["name"] == REFERENCE].iloc[0].to_dict())
    paired = docs / PAIRED_COST
    table = replicate_scatter(speedups(table, pd.read_csv(paired) if paired.exists() else None))
    for family, filename in (("ablation", "ablation_results.csv"), ("reduction", "model_reduction_results.csv")):
        part = table[(table["family"] == family) | (table["name"] == REFERENCE) | (table["family"] == "noise")]
        part.to_csv(docs / filename, index=False, float_format="%.6g")
    if REFERENCE in set(table["name"]) and len(table) > 1:
        plot(table, docs / "model_reduction_accuracy_vs_time.png")
    print(f"ablation: {len(table)} finished job(s) of {len(order)} aggregated into {docs}")


def main(argv=None) -> None:
    parser, subs = joblist.job_list_parser(__doc__, default_np=1, extra_commands=("cost",))
    subs["cost"].add_argument("--steps", type=int, default=PROBE_STEPS, help=f"steps per probe (default {PROBE_STEPS})")
    subs["cost"].add_argument(
        "--repeats", type=int, default=4, help="probe pairs per job, each order equally often when even (default 4)"
    )
    subs["cost"].add_argument(
        "--only", nargs="+", metavar="NAME", help="probe only these jobs (default: all with a checkpoint)"
    )
    args = parser.parse_args(argv)
    items = jobs()
    if args.command == "list":
        for index, item in enumerate(items):
            done = "done" if (RESULTS / item.name / "result.json").exists() else "-"
            print(f"{index:3d} {item.name:18s} {item.study:9s} {done:5s} {item.what}")
    elif args.command in ("run", "run-one"):
        joblist.run_command(
            parser,
            args,
            items,
            RESULTS,
            lambda item: run_one(item, args.np),
            "ablation",
            after_each=aggregate if args.command == "run" else None,
        )
    elif args.command == "cost":
        if args.steps < 1 or args.repeats < 1:
            parser.error(f"--steps and --repeats must be >= 1, got {args.steps} and {args.repeats}")
        names = cost_jobs(parser, items, args)
        paired_costs(names, args.steps, args.repeats, record=DOCS / PAIRED_COST)
        print(f"ablation cost: {len(names)} job(s), {args.repeats} repeat(s) each, in {DOCS / PAIRED_COST}")
        aggregate()
    else:
        aggregate()


if __name__ == "__main__":
    main()
