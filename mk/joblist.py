"""Resumable job lists of LIGGGHTS deck runs: the machinery mk/study.py and mk/ablation.py share.

A job is one deck run with its -var values, in its own folder <results>/<job name>/. It is done when its
result.json exists. An interrupted drum job (lib/drum.in's stages) continues from its latest state: the
latest rotating.<step>.restart checkpoint, else the settled bed, else a new fill. The CPU time of every
invocation of a job is kept: an interrupted one's goes to cpu_segments.txt, and result.json's
cpu_time_s is their sum with the finishing one's.

Command line of a job list: list, run [--only NAME ...] [--dry-run], run-one --index K, aggregate, each
with --np where it runs jobs (job_list_parser, selected_jobs, run_selected); mk/slurm.py writes a Slurm
array with one task per job.
"""

from __future__ import annotations

import argparse
import fcntl
import json
import os
import re
import resource
import shlex
import signal
import subprocess
import sys
import time
from pathlib import Path

from mk.spec import DECKS, DRUM_DECKS, REPO, Job, check_variables
from postprocess.run_info import RUN_INFO, run_info_dt

CPU_SEGMENTS = "cpu_segments.txt"  # per job: CPU seconds of each earlier, interrupted invocation
RUNNING = ".running"  # per job: locked by the job list that runs it


# ---------------------------------------------------------------- one deck run


def mpi_env() -> dict:
    env = dict(os.environ)
    if os.geteuid() == 0:
        env.update(OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    # Open MPI binds the ranks of every mpirun to cores from core 0 on; two jobs of a job list run side by
    # side then share core 0 (measured: 50 % each, the second core idle). Unbound, they get a core each.
    env.setdefault("OMPI_MCA_hwloc_base_binding_policy", "none")
    return env


def resume_point(job_dir: Path, bed_dir: Path | None = None) -> str:
    """The drum deck's `start` for a job folder: ``continue`` from the latest rotating.*.restart checkpoint,
    else ``rotate`` from the bed's settled.restart, else ``settle`` from its filled.restart, else ``fill``.
    The bed is in bed_dir if given, else in the job folder."""
    bed_dir = bed_dir or job_dir
    if any(job_dir.glob("rotating.*.restart")):
        return "continue"
    if (bed_dir / "settled.restart").exists():
        return "rotate"
    return "settle" if (bed_dir / "filled.restart").exists() else "fill"


def bed_dir(job: Job, job_dir: Path) -> Path | None:
    """The folder of the job's shared bed (beside its own), or None when the job makes its own."""
    return job_dir.parent / job.bed if job.bed else None


def clear_stale_frames(job_dir: Path, start: str) -> None:
    """A rotation restarted from the settled bed (no checkpoint) dumps its frames again from step 0: the
    frames of the interrupted one go. A continued rotation keeps the frames before its checkpoint."""
    if start == "rotate":
        for stale in job_dir.glob("dump.*.txt"):
            stale.unlink()


def needs_mesh(job: Job) -> bool:
    """A periodic drum job with the STL shell as its wall (not the analytic cylinder)."""
    return job.deck == "in.drum_periodic" and job.variables.get("drum_wall", "mesh") == "mesh"


def mesh_path(job: Job, job_dir: Path) -> Path:
    """Each periodic drum's diameter and slice get their own shell mesh, next to the job."""
    v = job.variables
    return job_dir / f"drum_D{v['D'] * 1000:g}_L{v['L'] * 1000:g}_shell.stl"


def make_mesh(job: Job, mesh: Path) -> None:
    v = job.variables
    if not mesh.exists():
        subprocess.run(
            [
                sys.executable,
                str(REPO / "meshes" / "make_drum.py"),
                "--format",
                "ascii",
                "-D",
                str(v["D"]),
                "-L",
                str(v["L"]),
                "--segments",
                "96",
                "-o",
                str(mesh),
            ],
            check=True,
            stdout=subprocess.DEVNULL,
        )


LIGGGHTS = REPO / "build" / "liggghts"


def deck_command(job: Job, job_dir: Path, np_ranks: int, binary: Path = LIGGGHTS, bed_only: bool = False) -> list[str]:
    """The mpirun command of a job in job_dir, resuming where the folder stands; a ValueError for a
    variable the deck does not declare. Changes nothing on disk. bed_only: the run that fills and
    settles the job's shared bed (in its bed folder) and stops."""
    variables = dict(job.variables, root=REPO, out=job_dir)
    if needs_mesh(job):
        variables["mesh"] = mesh_path(job, job_dir)
    shared = bed_dir(job, job_dir)
    if shared is not None:
        variables["bed"] = shared
    if bed_only:
        variables.update(out=shared, start=resume_point(shared), stop_after="settle")
        variables.pop("bed")
    elif job.deck in DRUM_DECKS:
        variables["start"] = resume_point(job_dir, shared)
    check_variables(job, variables)
    log = (shared if bed_only else job_dir) / "log.liggghts"
    command = [
        "mpirun",
        "-np",
        str(np_ranks),
        str(binary),
        "-in",
        str(DECKS / job.deck),
        "-log",
        str(log),
    ]
    for key, value in variables.items():
        command += ["-var", key, str(value)]
    return command


def run_deck(
    job: Job, job_dir: Path, np_ranks: int, cpu_meter: TreeCpuMeter | None = None, binary: Path = LIGGGHTS
) -> float:
    """Runs the job's deck in job_dir (which must exist) from where the folder stands; its wall seconds.
    A job with a shared bed that is not settled yet first fills and settles it in the bed's folder (under
    a lock, so that two job lists never make the same bed at once)."""
    start = time.monotonic()
    shared = bed_dir(job, job_dir)
    if shared is not None:
        shared.mkdir(parents=True, exist_ok=True)
        with open(shared / ".lock", "w") as lock:
            fcntl.flock(lock, fcntl.LOCK_EX)
            if not (shared / "settled.restart").exists():
                run_sampled(
                    deck_command(job, job_dir, np_ranks, binary, bed_only=True), shared / "screen.txt", cpu_meter
                )
    command = deck_command(job, job_dir, np_ranks, binary)
    if needs_mesh(job):
        make_mesh(job, mesh_path(job, job_dir))
    if job.deck in DRUM_DECKS:
        clear_stale_frames(job_dir, resume_point(job_dir, shared))
    run_sampled(command, job_dir / "screen.txt", cpu_meter)
    return time.monotonic() - start


def run_dt(job_dir: Path) -> float:
    """The time step a drum job ran with (the deck records it in run_info.json)."""
    return run_info_dt(job_dir / RUN_INFO)


def rotate_runs(log: Path) -> list[tuple[float, int]]:
    """(loop wall seconds, steps) of each `run` (checkpoint chunk) of the rotate stage in a LIGGGHTS log,
    after the deck's last "rotate: from step" line; empty without a log or a rotate stage."""
    text = log.read_text() if log.exists() else ""
    start = text.rfind("\nrotate: from step")
    if start < 0:
        return []
    return [
        (float(seconds), int(steps))
        for seconds, steps in re.findall(
            r"^Loop time of ([0-9.eE+-]+) on \d+ procs for (\d+) steps", text[start:], re.M
        )
    ]


def processor_grid(log: Path) -> str | None:
    """The MPI processor grid of the last LIGGGHTS run in a log, as "PxQxR" (a drum's `procs`); None
    without a log or a grid line."""
    text = log.read_text() if log.exists() else ""
    grids = re.findall(r"^\s*(\d+) by (\d+) by (\d+) MPI processor grid", text, re.M)
    return "x".join(grids[-1]) if grids else None


# ---------------------------------------------------------------- CPU time


def process_tree_cpu(pid: int) -> float:
    """CPU seconds (user + system) of a live process and its live descendants, each with those of the
    children it has reaped (Linux /proc); 0 once the process is gone."""
    stats = {}  # pid -> (parent pid, CPU clock ticks)
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:  # bytes: a command name cut to 15 bytes need not be valid text
                fields = (entry / "stat").read_bytes().rsplit(b")", 1)[1].split()
            except OSError:  # exited while scanned
                continue
            # after the command name: state, ppid, ..., utime stime cutime cstime (stat fields 14-17)
            stats[int(entry.name)] = (int(fields[1]), sum(int(x) for x in fields[11:15]))
    children = {}
    for child, (parent, _) in stats.items():
        children.setdefault(parent, []).append(child)
    ticks, todo = 0, [pid] if pid in stats else []
    while todo:
        current = todo.pop()
        ticks += stats[current][1]
        todo += children.get(current, [])
    return ticks / os.sysconf("SC_CLK_TCK")


class TreeCpuMeter:
    """The largest CPU time seen in a running process tree. When mpirun dies of a signal before it reaps its
    ranks, getrusage(RUSAGE_CHILDREN) never sees their CPU time (measured: 0.4 s recorded for 1.8 h)."""

    SAMPLE_S = 1.0  # a stopped job's CPU time is low by at most this much

    def __init__(self):
        self.seconds = 0.0

    def sample(self, pid: int) -> None:
        try:
            self.seconds = max(self.seconds, process_tree_cpu(pid))
        except (OSError, ValueError, IndexError) as err:  # a missed sample must not stop the job
            print(f"joblist: CPU sample of process {pid} failed ({err}); keeping {self.seconds:.1f} s", flush=True)


def run_sampled(command: list, screen_path: Path, cpu_meter: TreeCpuMeter | None = None) -> None:
    """subprocess.run(command, check=True) with the output in screen_path, sampling the process tree's CPU
    time into cpu_meter while it runs."""
    with (
        open(screen_path, "w") as screen,
        subprocess.Popen(command, stdout=screen, stderr=subprocess.STDOUT, env=mpi_env()) as process,
    ):
        try:
            while True:
                try:
                    process.wait(timeout=TreeCpuMeter.SAMPLE_S)
                    break
                except subprocess.TimeoutExpired:
                    if cpu_meter is not None:
                        cpu_meter.sample(process.pid)
        except BaseException:  # e.g. Ctrl-C: stop the job; SIGTERM first, so that mpirun stops its ranks
            process.terminate()
            try:
                process.wait(timeout=10)
            except subprocess.TimeoutExpired:
                process.kill()
            raise
    if process.returncode:
        raise subprocess.CalledProcessError(process.returncode, command)


def children_cpu() -> float:
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def earlier_cpu(job_dir: Path) -> float:
    """CPU seconds of a job's earlier, interrupted invocations."""
    path = job_dir / CPU_SEGMENTS
    return sum(float(line) for line in path.read_text().split()) if path.exists() else 0.0


class CpuAccount:
    """The CPU time of one invocation of a job: the reaped children's (getrusage), or more where a signal
    left the ranks unreaped (the process-tree meter saw them run)."""

    def __init__(self):
        self.start = children_cpu()
        self.meter = TreeCpuMeter()

    def spent(self) -> float:
        return max(children_cpu() - self.start, self.meter.seconds)


PREVIOUS_RESULT = "result.previous.json"  # a reopened job's finished result, until its longer run finishes


def write_json(path: Path, data: dict) -> None:
    """Written whole or not at all: a job list stopped mid-write leaves no result cut short."""
    part = path.with_name(path.name + ".part")
    part.write_text(json.dumps(data, indent=2))
    os.replace(part, path)


def run_job(
    job: Job, folder: Path, np_ranks: int, analyse, tag: str = "joblist", lengthen=None, binary: Path = LIGGGHTS
) -> bool:
    """Runs one job in folder/<job name> unless its result.json exists or another job list is running it
    (a lock on its RUNNING file, so that job lists side by side share one list), then writes result.json:
    ``analyse(job, job_dir, wall_time) -> dict`` plus cpu_time_s (all invocations of the job) and
    resumed_at_rotate (it started from a settled bed of an earlier invocation). A stopped or failed
    invocation adds its CPU time to the job's CPU_SEGMENTS and raises.

    ``lengthen(job, job_dir) -> Job | None``, if given, decides how long the job runs from what its folder
    holds: the job to run next (the same one with more to simulate, continued from its latest
    checkpoint), or None once it has run long enough. It is asked before each run and after it, so a
    finished job that should run longer is reopened: its result moves to PREVIOUS_RESULT until the longer
    run finishes, and its CPU and wall time carry over. ``analyse`` gets the job as listed, not the
    lengthened one (a study fits every job over the same window). True when the job has its result."""
    job_dir = folder / job.name
    job_dir.mkdir(parents=True, exist_ok=True)
    with open(job_dir / RUNNING, "w") as running:
        try:
            fcntl.flock(running, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            print(f"{tag}: {job.name}: another job list is running it, skipped", flush=True)
            return False
        _run_job(job, job_dir, np_ranks, analyse, tag, lengthen, binary)
    return True


def _run_job(job: Job, job_dir: Path, np_ranks: int, analyse, tag: str, lengthen, binary: Path) -> None:
    """run_job's work, under its lock."""
    done, previous = job_dir / "result.json", job_dir / PREVIOUS_RESULT
    longer = lengthen(job, job_dir) if lengthen and done.exists() else None
    if done.exists() and longer is None:
        print(f"{tag}: {job.name}: done, skipped")
        return
    if done.exists():  # reopened: its CPU time so far is the finished total
        (job_dir / CPU_SEGMENTS).write_text(f"{json.loads(done.read_text())['cpu_time_s']:.3f}\n")
        os.replace(done, previous)
    finished = json.loads(previous.read_text()) if previous.exists() else {}
    wall_time = float(finished.get("wall_time_s", 0.0))
    # started from a settled bed an earlier invocation, or another job sharing the bed, had made
    resumed = finished.get("resumed_at_rotate", ((bed_dir(job, job_dir) or job_dir) / "settled.restart").exists())
    cpu = CpuAccount()
    print(f"{tag}: {job.name}: running ({job.study}, np {np_ranks})", flush=True)
    try:
        current = lengthen(job, job_dir) if lengthen else job
        while current is not None:
            wall_time += run_deck(current, job_dir, np_ranks, cpu.meter, binary)
            following = lengthen(job, job_dir) if lengthen else None
            if following is not None and following == current:
                raise RuntimeError(f"{job.name}: the run did not get the job further ({describe_length(job, current)})")
            if following is not None:
                print(f"{tag}: {job.name}: runs on ({describe_length(current, following)})", flush=True)
            current = following
        result = analyse(job, job_dir, wall_time)
    except BaseException:
        with open(job_dir / CPU_SEGMENTS, "a") as segments:
            segments.write(f"{cpu.spent():.3f}\n")
        raise
    result.update(cpu_time_s=earlier_cpu(job_dir) + cpu.spent(), resumed_at_rotate=resumed)
    write_json(done, result)
    previous.unlink(missing_ok=True)
    print(f"{tag}: {job.name}: finished in {wall_time:.0f} s", flush=True)


def describe_length(job: Job, longer: Job) -> str:
    """The variables that differ between a job and its longer run, as ``name old -> new``."""
    changed = [key for key in longer.variables if job.variables.get(key) != longer.variables[key]]

    def shown(value):
        return f"{value:.6g}" if isinstance(value, float) else str(value)

    return ", ".join(f"{key} {shown(job.variables.get(key))} -> {shown(longer.variables[key])}" for key in changed)


# ---------------------------------------------------------------- command line


def job_list_parser(description: str, default_np: int, extra_commands=()):
    """The command line of a resumable job list: list, run [--only NAME ...] [--dry-run], run-one --index K,
    aggregate, each with --np where it runs jobs, plus `extra_commands`. Returns the parser and its
    subparsers by name."""
    parser = argparse.ArgumentParser(description=description, formatter_class=argparse.RawDescriptionHelpFormatter)
    commands = parser.add_subparsers(dest="command", required=True)
    subs = {name: commands.add_parser(name) for name in ("list", "run", "run-one", *extra_commands, "aggregate")}
    for name in ("run", "run-one"):
        subs[name].add_argument("--np", type=int, default=default_np, help=f"MPI ranks per job (default {default_np})")
    subs["run"].add_argument("--only", nargs="+", metavar="NAME", help="run only these jobs (see list)")
    subs["run"].add_argument(
        "--dry-run",
        action="store_true",
        help="print each job's command (where its folder stands) instead of running it",
    )
    subs["run-one"].add_argument("--index", type=int, required=True)
    return parser, subs


def selected_jobs(parser, jobs: list, args) -> list:
    """The jobs `run` (in list order, those of --only if given) or `run-one` (--index) stands for; a name or
    an index the list does not have is a usage error."""
    if args.command == "run-one":
        if not 0 <= args.index < len(jobs):
            parser.error(f"--index must be in 0..{len(jobs) - 1}, got {args.index}")
        return [jobs[args.index]]
    unknown = set(args.only or []) - {job.name for job in jobs}
    if unknown:
        parser.error(f"unknown job(s): {', '.join(sorted(unknown))}; see `list`")
    return [job for job in jobs if not args.only or job.name in args.only]


def run_selected(jobs: list, folder: Path, run_one, tag: str, after_each=None, after_all=None) -> None:
    """run_one(job) for each job; a failed job does not stop the others (its folder keeps the logs).
    after_each() follows each finished job, after_all() the last one. Exits with status 1 naming the failed
    jobs, if any."""
    failed = []
    for job in jobs:
        try:
            run_one(job)
        except Exception as err:
            print(f"{tag}: {job.name}: FAILED ({err}); see {folder / job.name}/screen.txt", flush=True)
            failed.append(job.name)
            continue
        if after_each is not None:
            after_each()
    if after_all is not None:
        after_all()
    if failed:
        sys.exit(f"{tag}: {len(failed)} of {len(jobs)} job(s) failed: {', '.join(failed)}")


def dry_run(jobs: list, folder: Path, np_ranks: int) -> None:
    """Prints the command each job would run now (checking its variables against its deck)."""
    for job in jobs:
        job_dir = folder / job.name
        state = "done" if (job_dir / "result.json").exists() else shlex.join(deck_command(job, job_dir, np_ranks))
        print(f"{job.name}: {state}")


def stop_on_sigterm() -> None:
    """SIGTERM (a batch system's time limit, `kill`) raises SystemExit like Ctrl-C raises
    KeyboardInterrupt, so that the running job stops its mpirun and keeps its CPU time; by default
    Python would die on the spot and leave the ranks running."""

    def stop(signum, frame):
        raise SystemExit(128 + signum)

    signal.signal(signal.SIGTERM, stop)


def run_command(parser, args, jobs: list, folder: Path, run_one, tag: str, after_each=None, after_all=None) -> None:
    """The `run` (or its --dry-run) and `run-one` subcommands of a job list whose jobs go to folder."""
    chosen = selected_jobs(parser, jobs, args)
    if args.command == "run" and args.dry_run:
        dry_run(chosen, folder, args.np)
    else:
        stop_on_sigterm()
        run_selected(chosen, folder, run_one, tag, after_each, after_all)
