"""The paper's parameter studies as a resumable job list (``make study``).

    python mk/study.py list      --scale demo|paper
    python mk/study.py run       --scale demo --np 2 [--only NAME ...] [--dry-run]
    python mk/study.py run-one   --scale paper --index K --np 64     (one job, e.g. a Slurm task)
    python mk/study.py slurm     --scale paper --ntasks 64 --time 48:00:00 -o study.sbatch [--only NAME ...]
    python mk/study.py aggregate --scale demo                     (after an array: its tasks leave it out)

Studies (Wang & Ji 2019, sections 4-5): mixing rate against rpm (spheres,
sigma 0.5 and 3), against fill level (drum diameter at fixed N), against sigma,
and the packing fraction against sigma (periodic box beds, and C0 of every
settled drum bed). Scales demo and paper run each point once with stock's
contact laws (scale smoke: seconds per job, for the real Slurm test); the
claims of the paper are tested with its own model by the repro job list
(python -m mk.repro, docs/reproduction.md). R_m follows the paper
(I0 = 0, If = 1), fitted over the same seconds of rotation in every job
(fit_window_s), with a moving-block bootstrap interval (ci95_low, ci95_high); see
postprocess/README.md. Jobs run through mk/joblist.py (done when result.json
exists; an interrupted job continues from its latest checkpoint and keeps its
CPU time). Results go to results/study/<scale>/<job>/, tables and figures to
results/study/<scale>/.
"""

from __future__ import annotations

from pathlib import Path

from mk import joblist, slurm, study_analysis
from mk.repro_jobs import PAPER_DIAMETERS
from mk.spec import REPO, Job, rotation_s

SIGMAS = [0.25, 0.5, 0.75, 1.0, 1.5, 2.0, 2.5, 3.0]
RPMS = (20, 30, 40, 50)


# Per scale: deck variables common to all drum jobs, and the factor on the paper's drum diameters.
SCALES = {
    "demo": dict(
        drum=dict(N=300, L=0.02, E=5e6, revolutions=3, fill_time=0.4, settle_time=0.2, thermo_every=20000),
        packing=dict(N=300, W=0.02, E=5e6),
        diameter_factor=0.5,
    ),
    # seconds per job on one core: the real Slurm test's job list (tests/slurm, make test-slurm)
    "smoke": dict(
        drum=dict(
            N=40,
            L=0.02,
            E=5e6,
            revolutions=0.5,
            fill_time=0.15,
            settle_time=0.02,
            settle_max_time=0.02,
            checkpoint_every_s=0.1,
            thermo_every=5000,
        ),
        packing=dict(N=40, W=0.01, E=5e6),
        diameter_factor=0.25,
    ),
    "paper": dict(
        drum=dict(N=10000, L=0.05, E=1e9, revolutions=5), packing=dict(N=2000, W=0.04, E=1e9), diameter_factor=1.0
    ),
}
RESULTS = REPO / "results" / "study"


def model_for(sigma: float) -> str:
    return "sphere" if sigma == 1.0 else "stock"


def jobs_for(scale: str) -> list[Job]:
    setup = SCALES[scale]
    base_d = PAPER_DIAMETERS[0] * setup["diameter_factor"]

    def drum(study, sigma, rpm, diameter=base_d):
        return Job(
            study,
            "in.drum_periodic",
            dict(setup["drum"], sigma=sigma, rpm=rpm, D=round(diameter, 4), model=model_for(sigma)),
        )

    wanted = [drum("rpm", sigma, rpm) for sigma in (1.0, 0.5, 3.0) for rpm in RPMS]
    wanted += [drum("fill", sigma, 30, d * setup["diameter_factor"]) for sigma in (1.0, 3.0) for d in PAPER_DIAMETERS]
    wanted += [drum("sigma", sigma, 30) for sigma in SIGMAS]
    wanted += [
        Job("packing", "in.packing", dict(setup["packing"], sigma=sigma, model=model_for(sigma))) for sigma in SIGMAS
    ]
    unique = {}
    for job in wanted:  # the same run can serve several studies
        unique.setdefault(job.name, job)
    return list(unique.values())


def fit_window_s(job: Job) -> float | None:
    """Seconds of rotation every drum job of a scale is fitted over, the same for all (a window in
    revolutions would shrink as 1/rpm and could fake an rpm trend): the shortest rotation among the drum
    jobs of the scale the job belongs to. None (all frames) for a job without a revolutions count."""
    if "revolutions" not in job.variables:
        return None
    for scale in SCALES:
        drums = [other for other in jobs_for(scale) if "revolutions" in other.variables]
        if any(other.name == job.name and other.variables == job.variables for other in drums):
            return min(rotation_s(other.variables) for other in drums)
    return rotation_s(job.variables)


def analyse(job: Job, job_dir: Path, wall_time: float) -> dict:
    """joblist.run_job's analyse hook (mk/study_analysis.py), over the scale's fit window."""
    return study_analysis.analyse(job, job_dir, wall_time, fit_window_s(job))


def aggregate(scale: str) -> None:
    base_d = PAPER_DIAMETERS[0] * SCALES[scale]["diameter_factor"]
    study_analysis.aggregate(RESULTS / scale, base_d)


def main(argv=None) -> None:
    parser, subs = joblist.job_list_parser(__doc__, default_np=2, extra_commands=("slurm",))
    for sub in subs.values():
        sub.add_argument("--scale", choices=SCALES, default="demo")
    subs["slurm"].add_argument("--ntasks", type=int, help="MPI ranks per array task (default 32)")
    subs["slurm"].add_argument("--time", default="48:00:00")
    subs["slurm"].add_argument("-o", "--output", required=True)
    subs["slurm"].add_argument("--only", nargs="+", metavar="NAME", help="an array of only these jobs (see list)")
    subs["run"].add_argument(
        "--no-aggregate", action="store_true", help="leave the tables to `aggregate` (array tasks, which run at once)"
    )
    args = parser.parse_args(argv)
    jobs = jobs_for(args.scale)
    folder = RESULTS / args.scale
    if args.command == "list":
        for index, job in enumerate(jobs):
            print(f"{index:3d} {job.name:40s} {job.study}")
    elif args.command in ("run", "run-one"):
        joblist.run_command(
            parser,
            args,
            jobs,
            folder,
            lambda job: joblist.run_job(job, folder, args.np, analyse, tag="study"),
            "study",
            after_all=(lambda: aggregate(args.scale)) if args.command == "run" and not args.no_aggregate else None,
        )
    elif args.command == "slurm":
        ntasks = args.ntasks or 32
        folder.mkdir(parents=True, exist_ok=True)  # Slurm writes no output into a missing folder
        names = [job.name for job in joblist.selected_jobs(parser, jobs, args)]
        script = slurm.array_script(
            "mk/study.py",
            names,
            ntasks,
            args.time,
            str(folder),
            f"drum-study-{args.scale}",
            run_options=f"--scale {args.scale} --no-aggregate",
        )
        Path(args.output).write_text(script)
        print(f"study: wrote {args.output} ({len(names)} array tasks)")
    else:
        aggregate(args.scale)


if __name__ == "__main__":
    main()
