"""The repro job list: the paper's claims tested with its own model (docs/reproduction.md).

    python -m mk.repro list                       the jobs in run order
    python -m mk.repro plan [-o plan.csv]         with estimated CPU hours and the running total
    python -m mk.repro run --np 2 [--until TIME] [--build NAME]
                                                  runs what is not finished, in order (niced by the caller)
    python -m mk.repro run-one --index K --np 1   one job, by its index in `list`
    python -m mk.repro slurm -o repro.sbatch      the list as a Slurm array
    python -m mk.repro cost-probe --np 2          each planned shape's cost on one short rotation
    python -m mk.repro window-check               the steady window against the paper's, from the dumps
    python -m mk.repro aggregate                  tables, verdicts and figures from docs/repro/runs alone

Jobs run in results/repro/<job>/ (dumps and restarts, not tracked), their shared beds in
results/repro/bed_*/, from a copy of build/liggghts named by its commit (results/repro/bin/). A finished
job's small outputs go to docs/repro/runs/<job>/, which the repository tracks.
"""

from __future__ import annotations

import datetime
import math
import os
import time
from pathlib import Path

from mk import cost, joblist, repro_cost_probe, repro_jobs, repro_plan, repro_report, repro_window, slurm, spec
from mk.spec import REPO

RESULTS = REPO / "results" / "repro"
KEPT = REPO / "docs" / "repro" / "runs"
COST_PROBE = repro_plan.COST_PROBE
PARALLEL_EFFICIENCY = 0.9  # wall time at np ranks: CPU time / (np x this); np 2 on 1000 particles


def deadline(text: str | None) -> float:
    """--until as seconds since the epoch: an ISO time, or HH:MM, the next time the clock shows it (a job
    list started at 23:50 with --until 02:20 runs overnight); infinity without one."""
    if not text:
        return math.inf
    try:
        return datetime.datetime.fromisoformat(text).timestamp()
    except ValueError:
        pass
    try:
        clock = datetime.time.fromisoformat(text)
    except ValueError:
        raise SystemExit(f"repro: --until {text!r} is neither an ISO time nor HH:MM") from None
    now = datetime.datetime.now()
    when = datetime.datetime.combine(now.date(), clock)
    if when <= now:
        when += datetime.timedelta(days=1)
    return when.timestamp()


def remaining_cpu_s(job, job_dir: Path, costs: dict | None = None) -> float:
    """The job's estimated CPU seconds (costs: measured CPU per particle-step, as the plan's) less the part
    this machine has done: its settled bed, and its rotation up to the last checkpoint (a job paused
    for a benchmark resumes from there)."""
    total_s = spec.simulated_seconds(job)
    done_s = repro_jobs.last_checkpoint_s(job_dir) if job_dir.is_dir() else 0.0
    if ((joblist.bed_dir(job, job_dir) or job_dir) / "settled.restart").exists():
        done_s += total_s - spec.rotation_s(spec.job_values(job))
    return cost.estimated_cpu_s(job, costs) * max(0.0, 1.0 - done_s / total_s)


def fits(job, job_dir: Path, np_ranks: int, until: float, costs: dict | None = None) -> bool:
    """What is left of the job (remaining_cpu_s) ends before `until` at np_ranks (a job list started
    later, on another machine, has none of this one's checkpoints: a job cut off by the stop is lost)."""
    wall = remaining_cpu_s(job, job_dir, costs) / (np_ranks * PARALLEL_EFFICIENCY)
    return not math.isfinite(until) or time.time() + wall <= until


def main(argv=None) -> None:
    parser, subs = joblist.job_list_parser(
        __doc__, default_np=2, extra_commands=("plan", "slurm", "cost-probe", "window-check")
    )
    subs["plan"].add_argument("-o", "--output", help="also write the table as CSV here")
    subs["cost-probe"].add_argument("--np", type=int, default=2, help="MPI ranks (default 2)")
    subs["run"].add_argument("--until", help="start only jobs estimated to finish before this time (ISO or HH:MM)")
    subs["run"].add_argument("--build", help="run the frozen binary of this build (results/repro/bin/liggghts-NAME)")
    subs["slurm"].add_argument("--ntasks", type=int, default=1, help="MPI ranks per array task (default 1)")
    subs["slurm"].add_argument("--time", default="48:00:00")
    subs["slurm"].add_argument("-o", "--output", required=True)
    for name in ("run", "run-one", "plan", "list", "slurm"):
        subs[name].add_argument("--grid", action="store_true", help="add the rest of the paper's grid (a cluster's)")
        subs[name].add_argument("--grid-E", type=float, help="the grid's E (default: the adopted, else 100 MPa)")
    args = parser.parse_args(argv)
    jobs = repro_plan.job_list(KEPT, grid=getattr(args, "grid", False), grid_E=getattr(args, "grid_E", None))
    if args.command == "list":
        for index, job in enumerate(jobs):
            print(f"{index:3d} {job.name}")
    elif args.command == "plan":
        table = repro_plan.plan_table(jobs, KEPT)
        print(table.to_string(index=False, float_format=lambda x: f"{x:.4g}"))
        left = table[~table["done"]]
        print(
            f"repro: {len(table)} jobs, {table['cpu_h'].sum():.1f} CPU hours estimated at np 1; "
            f"{len(left)} not run, {left['cpu_h'].sum():.1f} CPU hours"
        )
        if args.output:
            table.to_csv(args.output, index=False, float_format="%.6g")
    elif args.command in ("run", "run-one"):
        binary, build = repro_jobs.frozen_binary(RESULTS, getattr(args, "build", None))
        print(f"repro: running {binary} (build {build})", flush=True)
        until = deadline(getattr(args, "until", None))
        costs = repro_plan.measured_costs(repro_plan.kept_table(KEPT))

        def run_one(job):
            if (KEPT / job.name / "result.json").exists():
                print(f"repro: {job.name}: kept, skipped")
                return
            if not fits(job, RESULTS / job.name, args.np, until, costs):
                print(f"repro: {job.name}: would not finish before --until, left for later", flush=True)
                return
            finished = joblist.run_job(
                job,
                RESULTS,
                args.np,
                lambda j, d, w: repro_jobs.analyse(j, d, w, build),
                tag="repro",
                lengthen=repro_jobs.run_until_reached,
                binary=binary,
            )
            if not finished:
                return  # another job list runs it, and keeps it
            kept = repro_jobs.keep(job, RESULTS / job.name, KEPT)
            print(f"repro: {job.name}: kept in {os.path.relpath(kept, REPO)}", flush=True)

        joblist.run_command(parser, args, jobs, RESULTS, run_one, "repro")
    elif args.command == "cost-probe":
        binary, _ = repro_jobs.frozen_binary(RESULTS)
        joblist.stop_on_sigterm()
        repro_cost_probe.run(RESULTS, COST_PROBE, repro_plan.kept_table(KEPT), args.np, binary)
    elif args.command == "window-check":
        checked = repro_window.from_dumps(sorted(RESULTS.glob("drum_*")))
        if checked.empty:
            raise SystemExit(f"repro: no run in {RESULTS} has dumps that reach both windows' ends")
        checked.to_csv(repro_window.WINDOW_CHECK, index=False, float_format="%.6g")
        print(checked.to_string(index=False, float_format=lambda x: f"{x:.4g}"))
        print(f"repro: wrote {os.path.relpath(repro_window.WINDOW_CHECK, REPO)}")
    elif args.command == "slurm":
        RESULTS.mkdir(parents=True, exist_ok=True)
        options = "--grid" + (f" --grid-E {args.grid_E:g}" if args.grid_E else "") if args.grid else ""
        script = slurm.array_script(
            "-m mk.repro",
            [job.name for job in jobs],
            args.ntasks,
            args.time,
            str(RESULTS),
            "drum-repro",
            run_options=options,
        )
        Path(args.output).write_text(script)
        print(f"repro: wrote {args.output} ({len(jobs)} array tasks)")
    else:
        decided = repro_report.aggregate(KEPT, REPO / "docs" / "repro", REPO / "docs" / "reproduction.md")
        print(
            f"repro: {decided['runs']} kept runs aggregated; rate statistic {decided['rate']}, E {decided['E']}; "
            f"figures {', '.join(decided['figures']) or 'none'}"
        )


if __name__ == "__main__":
    main()
