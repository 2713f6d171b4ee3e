"""The repro job list's runs: Froude-matched drum points on shared settled beds, their run order, how long
each rotates, and the small outputs every finished job keeps in the repository.

The drum is the paper's scaled by half (D = 100 mm, L = 20 mm, N = 1000: the same fill level, r_eq and
materials). Each of the paper's speeds runs at the rpm that gives its Froude number w^2 R / g in our
drum, and keeps the paper's rpm as its label. A point's beds (one per insertion seed) are filled and
settled once and rotated at every rpm (`bed`); the first job of a bed makes it. Jobs rotate
MIN_REVOLUTIONS and on, EXTEND_S at a time, until the Lacey index has reached REACHED (the end of the fit
window [0, t90]), at most MAX_ROTATION_S. The energies, the angle of repose and the velocity layers are
averaged over the steady window, from STEADY_START_REVOLUTIONS to the end of the rotation.
"""

from __future__ import annotations

import json
import math
import os
import shutil
import subprocess
from dataclasses import replace
from pathlib import Path

import pandas as pd

from mk import joblist
from mk.spec import REPO, Job, fill_level, froude, revolutions_in, rotation_s, seconds_of
from postprocess.energy import steady_frames
from postprocess.geometry import default_cell_size
from postprocess.lacey import LaceyIndex
from postprocess.readers import read_frames
from postprocess.report import RunDescription, write_demo_report
from postprocess.run_info import RUN_INFO, read_run_info
from postprocess.velocity import VelocityField

SCHEMA_VERSION = 2  # result.json's layout: 2 adds schema_version, build, bed and paper_rpm
PAPER_D = 0.20  # the paper's drum diameter at its 21 % fill level (m)
PAPER_L = 0.05
PAPER_N = 10000
D = 0.10  # ours
L = 0.02
PAPER_DIAMETERS = (0.20, 0.22, 0.24, 0.28, 0.32)  # its fill levels 21 % ... 8 %
# insertion seeds, all prime as LIGGGHTS requires: the decks' default and the ablation's replicates', then primes
# near them, none of them the decks' own distribution and template seeds (lib/fill.in, lib/template_*.in), which
# LIGGGHTS refuses to share; 20, since the spheres' scatter asks for more seeds of them than of any spheroid
SEEDS = (32452843, 15485863, 67867967, 86028121, 49979693, 32452867, 32452883, 67867979, 86028157, 15485917) + (
    32452909,
    15485933,
    67867999,
    86028221,
    49979737,
    32452997,
    15485989,
    67868011,
    86028223,
    49979767,
)
# the paper averages its energies over 3-10 s at 30 rpm: revolutions 1.5 to 5. Ours start there too and last at
# least 2 revolutions (docs/reproduction.md, "The steady window")
STEADY_START_REVOLUTIONS = 1.5
MIN_REVOLUTIONS = 3.5
EXTEND_S = 2.5
MAX_ROTATION_S = 30.0
REACHED = 0.9
KEPT = ("result.json", "lacey.csv", "energy.csv", "sliding_layer.csv", "velocity_field.csv", "summary.json")
KEPT_FROM_RUN = (RUN_INFO,)
KEPT_FROM_BED = ("bed_info.json",)


N = round(fill_level(PAPER_N, PAPER_D, PAPER_L) / fill_level(1, D, L))  # 1000


def matched_rpm(paper_rpm: float, paper_diameter: float, diameter: float) -> float:
    """The rpm at which a drum of `diameter` has the Froude number of the paper's drum at paper_rpm."""
    return paper_rpm * math.sqrt(paper_diameter / diameter)


def drum_job(sigma: float, paper_rpm: float, E: float, replicate: int, paper_diameter: float = PAPER_D) -> Job:
    """One rotation of a settled bed: the paper's point (sigma, rpm, drum diameter) in our half-size drum,
    Froude-matched, at stiffness E, with insertion seed `replicate`."""
    diameter = round(paper_diameter * D / PAPER_D, 6)
    rpm = matched_rpm(paper_rpm, paper_diameter, diameter)
    shape = f"sigma{sigma:g}_D{diameter * 1000:g}mm_E{E / 1e6:g}MPa"
    variables = dict(
        N=N,
        L=L,
        D=diameter,
        E=E,
        sigma=sigma,
        rpm=round(rpm, 6),
        revolutions=MIN_REVOLUTIONS,
        model="sphere_addon" if sigma == 1.0 else "addon",
        drum_wall="primitive",
        fill_time=1.0,
        settle_time=0.3,
        thermo_every=20000,
        checkpoint_every_s=0.5,
        seed=SEEDS[replicate - 1],
    )
    return Job(
        "repro",
        "in.drum_periodic",
        variables,
        replicate=replicate,
        point=f"drum_{shape.replace('_D', f'_rpm{paper_rpm:g}_D')}",
        bed=f"bed_{shape}_seed{replicate}",
    )


STIFFNESS_RPM = 30  # the paper's; 42.4 rpm in our drum
STIFFNESS_E = (5e6, 2e7, 1e8)
PAPER_E = 1e9  # Table 1
STIFFNESS_SEEDS = 4
STIFFNESS_SIGMAS = (1.0, 1.5)


def stiffness_jobs() -> list[Job]:
    """The stiffness check: spheres and sigma 1.5 at the paper's 30 rpm (Froude-matched), STIFFNESS_SEEDS
    seeds at each E of STIFFNESS_E."""
    return [
        drum_job(sigma, STIFFNESS_RPM, E, k)
        for sigma in STIFFNESS_SIGMAS
        for E in STIFFNESS_E
        for k in range(1, STIFFNESS_SEEDS + 1)
    ]


def paper_stiffness_jobs() -> list[Job]:
    """The stiffness check's shapes once each at the paper's 1 GPa, if time allows (last in the list)."""
    return [drum_job(sigma, STIFFNESS_RPM, PAPER_E, 1) for sigma in STIFFNESS_SIGMAS]


def cheapest_first(jobs: list[Job], cost, pair: int = 2) -> list[Job]:
    """Round-robin over seeds, cheap points first: a job's key is its point's cost times its round (seeds
    1-2 are round 1, 3-4 round 2, ...), so every point gets an interval (two seeds) before the dear points
    get their later seeds. Ties keep the list order."""
    return sorted(jobs, key=lambda job: cost(job) * math.ceil(job.replicate / pair))


# ---------------------------------------------------------------- how long a job rotates


def run_info(job_dir: Path) -> dict:
    """The run_info.json the deck wrote at the start of the rotation ({} before it)."""
    return read_run_info(job_dir) if (job_dir / RUN_INFO).exists() else {}


def lacey_curve(job_dir: Path):
    """time (s of rotation) and lacey of a drum job's frames so far; empty before the rotation."""

    paths, info = sorted(job_dir.glob("dump.*.txt")), run_info(job_dir)
    if not paths or not info:
        return pd.DataFrame(columns=["time", "lacey"])
    frames = read_frames(paths)
    curve = LaceyIndex(frames, default_cell_size(frames[0])).run().results
    curve["time"] = curve["step"] * info["dt"]
    return curve[["time", "lacey"]]


def last_checkpoint_s(job_dir: Path) -> float:
    steps = [int(path.name.split(".")[1]) for path in job_dir.glob("rotating.*.restart")]
    info = run_info(job_dir)
    return max(steps) * info["dt"] if steps and info else 0.0


def run_until_reached(job: Job, job_dir: Path) -> Job | None:
    """joblist.run_job's lengthen hook: the job to run next (its own MIN_REVOLUTIONS first, then EXTEND_S
    more at a time) until the Lacey index has reached REACHED or the rotation MAX_ROTATION_S; None once
    it has run long enough."""
    finished = (job_dir / "result.json").exists()
    curve = lacey_curve(job_dir)
    if finished and curve.empty:
        return None
    end = max(float(curve["time"].max()) if len(curve) else 0.0, last_checkpoint_s(job_dir))
    if end < rotation_s(job.variables) - 1e-9:
        return job
    if (len(curve) and float(curve["lacey"].max()) >= REACHED) or end >= MAX_ROTATION_S - 1e-9:
        return None
    seconds = min(end + EXTEND_S, MAX_ROTATION_S)
    return replace(job, variables=dict(job.variables, revolutions=revolutions_in(seconds, job.variables["rpm"])))


# ---------------------------------------------------------------- the build a job list runs


# what build/liggghts is built from (not the patches' and styles' documentation)
ENGINE_SOURCES = (
    "liggghts_src_patch/addon",
    "liggghts_src_patch/patches/*.patch",
    "liggghts_src_patch/apply.sh",
    "liggghts_src_patch/style_contact_model_user.whitelist",
    "mk/liggghts.mk",
    "mk/compile_flags.mk",
    "mk/fetch_liggghts.sh",
)


def build_commit() -> str:
    """The commit that last changed what build/liggghts is built from (the patched LIGGGHTS), with -dirty
    when those files differ from it: jobs of one build name ran the same engine."""
    last = subprocess.run(
        ["git", "log", "-1", "--format=%h", "--abbrev=12", "--", *ENGINE_SOURCES],
        cwd=REPO,
        capture_output=True,
        text=True,
    )
    dirty = subprocess.run(["git", "status", "--porcelain", *ENGINE_SOURCES], cwd=REPO, capture_output=True, text=True)
    return last.stdout.strip() + ("-dirty" if dirty.stdout.strip() else "")


def frozen_binary(folder: Path, build: str | None = None) -> tuple[Path, str]:
    """A copy of build/liggghts that this job list runs (so that rebuilding the engine leaves the jobs in
    flight alone), named by the commit it was built from, and that commit. With `build`, the copy of that
    name, which must exist (jobs started on an earlier engine go on with it after later commits)."""
    if build is not None:
        binary = folder / "bin" / f"liggghts-{build}"
        if not binary.exists():
            have = sorted(path.name.removeprefix("liggghts-") for path in (folder / "bin").glob("liggghts-*"))
            raise SystemExit(f"repro: no frozen binary of build {build} in {folder / 'bin'} (there are: {have})")
        return binary, build
    commit = build_commit()
    binary = folder / "bin" / f"liggghts-{commit}"
    if not binary.exists():
        binary.parent.mkdir(parents=True, exist_ok=True)
        part = binary.with_name(binary.name + ".part")
        shutil.copy2(joblist.LIGGGHTS, part)
        part.replace(binary)
    return binary, commit


# ---------------------------------------------------------------- what a finished job keeps


def keep(job: Job, job_dir: Path, kept_root: Path) -> Path:
    """Copies the job's small outputs (KEPT, its run_info.json and its bed's bed_info.json) to
    kept_root/<job name>/, which the repository tracks, whole or not at all (gathered beside it, then
    renamed), and returns that folder."""
    target = kept_root / job.name
    gathering = kept_root.parent / f".keeping-{job.name}"
    shutil.rmtree(gathering, ignore_errors=True)
    gathering.mkdir(parents=True)
    shared = joblist.bed_dir(job, job_dir) or job_dir
    for source in [job_dir / name for name in (*KEPT, *KEPT_FROM_RUN)] + [shared / n for n in KEPT_FROM_BED]:
        if source.exists():
            shutil.copy2(source, gathering / source.name)
    shutil.rmtree(target, ignore_errors=True)
    kept_root.mkdir(parents=True, exist_ok=True)
    os.replace(gathering, target)
    return target


# ---------------------------------------------------------------- the analysis of a finished job


def steady_window_s(rpm: float, rotation_s: float) -> tuple[float, float]:
    """The steady window in s of a rotation of rotation_s at rpm: STEADY_START_REVOLUTIONS to the end."""
    return seconds_of(STEADY_START_REVOLUTIONS, rpm), rotation_s


def paper_rpm(job: Job) -> float:
    """The paper's rpm a Froude-matched job stands for (its label)."""
    return round(float(job.variables["rpm"]) / math.sqrt(PAPER_D / D), 6)


def analyse(job: Job, job_dir: Path, wall_time: float, build: str = "") -> dict:
    """joblist.run_job's analyse hook: the drum report of the job's frames (lacey.csv, energy.csv,
    sliding_layer.csv, summary.json and its figures), the cross-section velocity field over the steady
    frames (velocity_field.csv), and result.json's record of the run."""

    info = run_info(job_dir)
    v = job.variables
    frames = read_frames(sorted(job_dir.glob("dump.*.txt")))
    radius = 0.5 * float(v["D"])
    run = RunDescription(
        model=str(v["model"]),
        rpm=float(v["rpm"]),
        sigma=float(v["sigma"]),
        wall_time=wall_time,
        dt=info["dt"],
        t0=0.0,
        drum_radius=radius,
    )
    last = frames[-1].step * info["dt"]
    summary = write_demo_report(frames, job_dir, run, steady_window=steady_window_s(run.rpm, last))
    steady = steady_frames(frames, info["dt"], 0.0, summary["energy_window_s"])
    field = VelocityField(steady, float(v["rpm"]), radius, cell=2 * float(info["r_eq"])).run().results
    field.cells.to_csv(job_dir / "velocity_field.csv", index=False, float_format="%.6g")
    bed_info = joblist.bed_dir(job, job_dir) / "bed_info.json" if job.bed else job_dir / "bed_info.json"
    return dict(
        schema_version=SCHEMA_VERSION,
        name=job.name,
        point=job.name.rsplit("_seed", 1)[0],
        study=job.study,
        replicate=job.replicate,
        variables=dict(v),
        paper_rpm=paper_rpm(job),
        froude=froude(float(v["rpm"]), float(v["D"])),
        fill_level=fill_level(int(v["N"]), float(v["D"]), float(v["L"])),
        bed=job.bed,
        settle=json.loads(bed_info.read_text()) if bed_info.exists() else None,
        build=build,
        processor_grid=joblist.processor_grid(job_dir / "log.liggghts"),
        wall_time_s=wall_time,
        rotation_s=seconds_of(summary["revolutions"], v["rpm"]),
        steady_frames=len(steady),
    )
