"""mk/joblist.py and mk/spec.py: job names, resume points and shared beds, deck variables, selection,
the CPU time of a job over its invocations and the time step (no LIGGGHTS run; fake job folders)."""

import fcntl
import json
import os
import shutil
import signal
import subprocess
import sys
import threading
import time
from dataclasses import replace
from pathlib import Path

import pytest

from mk import joblist, spec

REPO = Path(__file__).resolve().parents[2]

BURN = "import time\nstart = time.process_time()\nwhile time.process_time() - start < {seconds}: pass\n"


def test_a_job_is_named_by_its_deck_its_point_and_its_seed():
    drum = spec.Job("rpm", "in.drum_periodic", dict(sigma=1.0, rpm=30, D=0.1, N=300))
    assert drum.name == "drum_periodic_sigma1_rpm30_D0.1"  # the demo and paper scales' names
    assert (
        spec.Job("rpm", "in.drum_periodic", dict(sigma=0.25, rpm=50, D=0.16), replicate=3).name
        == "drum_periodic_sigma0.25_rpm50_D0.16_seed3"
    )
    assert spec.Job("packing", "in.packing", dict(sigma=1.5)).name == "packing_sigma1.5"
    assert spec.Job("validation", "in.drum_validation", dict(rpm=40), replicate=1).name == "drum_validation_rpm40_seed1"


def test_an_interrupted_drum_job_resumes_from_its_latest_state(tmp_path):
    assert joblist.resume_point(tmp_path) == "fill"
    (tmp_path / "settled.restart").write_text("")
    (tmp_path / "dump.0000000100.txt").write_text("")
    assert joblist.resume_point(tmp_path) == "rotate"
    joblist.clear_stale_frames(tmp_path, "rotate")
    assert not (tmp_path / "dump.0000000100.txt").exists(), "a rotation restarted from step 0 re-dumps its frames"
    (tmp_path / "dump.0000000100.txt").write_text("")
    (tmp_path / "rotating.100.restart").write_text("")
    assert joblist.resume_point(tmp_path) == "continue"
    joblist.clear_stale_frames(tmp_path, "continue")
    assert (tmp_path / "dump.0000000100.txt").exists(), "a continued rotation keeps the frames before the checkpoint"


def test_the_deck_command_resumes_where_the_folder_stands_and_changes_nothing(tmp_path):
    job = spec.Job("fill", "in.drum_periodic", dict(model="addon", sigma=1.5, rpm=30, D=0.12, L=0.02, N=1000))
    (tmp_path / "settled.restart").write_text("")
    (tmp_path / "dump.0000000100.txt").write_text("")
    command = joblist.deck_command(job, tmp_path, 2)
    assert command[:3] == ["mpirun", "-np", "2"]
    values = dict(zip(command[command.index("-var") + 1 :: 3], command[command.index("-var") + 2 :: 3], strict=True))
    assert values["start"] == "rotate" and values["D"] == "0.12" and values["out"] == str(tmp_path)
    assert values["mesh"] == str(tmp_path / "drum_D120_L20_shell.stl")
    assert sorted(path.name for path in tmp_path.iterdir()) == ["dump.0000000100.txt", "settled.restart"]
    cylinder = joblist.deck_command(
        spec.Job("x", "in.drum_periodic", dict(job.variables, drum_wall="primitive")), tmp_path, 1
    )
    assert "mesh" not in cylinder, "the analytic drum needs no mesh"
    packing = joblist.deck_command(spec.Job("packing", "in.packing", dict(sigma=0.5, model="addon")), tmp_path, 1)
    assert "start" not in packing and "mesh" not in packing, "the packing deck has no stages and no mesh"


def test_deck_variables_follow_the_includes_of_the_chosen_model():
    periodic = spec.deck_variables("in.drum_periodic", dict(model="addon"))
    assert periodic["N"] == "10000" and periodic["seed"] == "32452843" and periodic["procs"] == "* 1 1"
    assert periodic["checkpoint_every_s"] == "1.0", "declared in lib/drum.in"
    assert periodic["contact_settings"] == "curvatureCapFactor 10", "declared in lib/model_addon.in"
    assert spec.deck_variables("in.drum_periodic", dict(model="sphere_addon"))["contact_settings"] == ""
    assert spec.deck_variables("in.drum_validation")["dt"] == "1e-6"
    assert "checkpoint_every_s" not in spec.deck_variables("in.packing")


def test_a_variable_the_deck_does_not_declare_is_refused_by_name(tmp_path):
    job = spec.Job("rpm", "in.drum_periodic", dict(model="addon", sigma=3, rpm=20, D=0.1, L=0.02, revolution=3))
    with pytest.raises(ValueError, match="in.drum_periodic declares no index variable revolution"):
        joblist.deck_command(job, tmp_path, 1)
    with pytest.raises(ValueError, match="declares no index variable D"):  # the packing box has W, not D
        joblist.deck_command(spec.Job("packing", "in.packing", dict(sigma=1, model="sphere_addon", D=0.1)), tmp_path, 1)


def jobs_abc():
    return [spec.Job("packing", "in.packing", dict(sigma=s)) for s in (1, 2, 3)]


def parsed(*argv):
    parser, _ = joblist.job_list_parser("test", default_np=1)
    return parser, parser.parse_args(argv)


def test_selection_keeps_list_order_and_names_what_it_cannot_find(capsys):
    jobs = jobs_abc()
    parser, args = parsed("run", "--only", "packing_sigma3", "packing_sigma1")
    assert [job.name for job in joblist.selected_jobs(parser, jobs, args)] == ["packing_sigma1", "packing_sigma3"]
    parser, args = parsed("run-one", "--index", "1")
    assert joblist.selected_jobs(parser, jobs, args) == [jobs[1]]
    for argv, message in (
        (("run", "--only", "packing_sigma9"), "unknown job(s): packing_sigma9; see `list`"),
        (("run-one", "--index", "3"), "--index must be in 0..2, got 3"),
    ):
        parser, args = parsed(*argv)
        with pytest.raises(SystemExit):
            joblist.selected_jobs(parser, jobs, args)
        assert message in capsys.readouterr().err


def test_a_failed_job_does_not_stop_the_list_and_is_named_at_the_end(tmp_path, capsys):
    ran, aggregated = [], []

    def run_one(job):
        ran.append(job.name)
        if job.name == "packing_sigma2":
            raise subprocess.CalledProcessError(1, ["mpirun"])

    with pytest.raises(SystemExit) as stop:
        joblist.run_selected(
            jobs_abc(),
            tmp_path,
            run_one,
            "test",
            after_each=lambda: aggregated.append(len(ran)),
            after_all=lambda: aggregated.append("all"),
        )
    assert ran == ["packing_sigma1", "packing_sigma2", "packing_sigma3"]
    assert aggregated == [1, 3, "all"], "after each finished job, and once at the end"
    assert str(stop.value) == "test: 1 of 3 job(s) failed: packing_sigma2"
    assert "packing_sigma2: FAILED" in capsys.readouterr().out


def test_a_dry_run_prints_the_commands_and_runs_nothing(tmp_path, capsys):
    jobs = jobs_abc()
    (tmp_path / jobs[0].name).mkdir()
    (tmp_path / jobs[0].name / "result.json").write_text("{}")
    parser, args = parsed("run", "--dry-run")
    joblist.run_command(parser, args, jobs, tmp_path, run_one=None, tag="test")
    lines = capsys.readouterr().out.splitlines()
    assert lines[0] == "packing_sigma1: done"
    assert lines[1].startswith("packing_sigma2: mpirun -np 1 ") and "-var sigma 2 " in lines[1]
    assert sorted(path.name for path in tmp_path.iterdir()) == ["packing_sigma1"]


def burn_cpu(seconds):
    subprocess.run([sys.executable, "-c", BURN.format(seconds=seconds)], check=True)


def test_a_job_keeps_the_cpu_time_of_every_invocation(tmp_path, monkeypatch):
    job = jobs_abc()[0]
    job_dir = tmp_path / job.name
    job_dir.mkdir()
    (job_dir / joblist.CPU_SEGMENTS).write_text("1200.5\n")  # an invocation before this test
    calls = []

    def deck(job_, job_dir_, np_ranks, meter, binary):
        calls.append(np_ranks)
        burn_cpu(0.3)
        if len(calls) == 1:  # the first invocation here is stopped, after its bed settled
            (job_dir_ / "settled.restart").write_text("")
            raise KeyboardInterrupt
        return 12.0

    monkeypatch.setattr(joblist, "run_deck", deck)
    with pytest.raises(KeyboardInterrupt):
        joblist.run_job(job, tmp_path, 1, analyse=lambda *args: {})
    segments = [float(x) for x in (job_dir / joblist.CPU_SEGMENTS).read_text().split()]
    assert segments[0] == 1200.5 and 0.25 <= segments[1] <= 2.0, segments
    assert not (job_dir / "result.json").exists()

    joblist.run_job(job, tmp_path, 1, analyse=lambda job_, dir_, wall: dict(name=job_.name, wall_time_s=wall))
    result = json.loads((job_dir / "result.json").read_text())
    assert 0.25 <= result["cpu_time_s"] - sum(segments) <= 2.0, (result, segments)
    assert result["resumed_at_rotate"] is True and result["wall_time_s"] == 12.0
    joblist.run_job(job, tmp_path, 1, analyse=None)  # done: not run again
    assert len(calls) == 2


def test_a_job_runs_on_until_lengthen_says_it_is_long_enough_and_reopens_when_it_asks_for_more(tmp_path, monkeypatch):
    """lengthen sees the folder: here 'frames' holds the seconds simulated so far; the job wants 10 s, then
    more in steps of 5 s until 25 s. A finished job is reopened when lengthen asks for more."""
    base = jobs_abc()[0]
    job_dir = tmp_path / base.name
    ran = []

    def deck(job_, job_dir_, np_ranks, meter, binary):
        ran.append(job_.variables["seconds"])
        (job_dir_ / "frames").write_text(str(job_.variables["seconds"]))
        return 100.0

    target = {"seconds": 20.0}

    def lengthen(job_, job_dir_):
        done_s = float((job_dir_ / "frames").read_text()) if (job_dir_ / "frames").exists() else 0.0
        if done_s >= max(10.0, target["seconds"]):
            return None
        wanted = 10.0 if done_s < 10.0 else min(done_s + 5.0, target["seconds"])
        return replace(job_, variables=dict(job_.variables, seconds=wanted))

    monkeypatch.setattr(joblist, "run_deck", deck)

    def analyse(job_, dir_, wall):
        assert job_ == base, "analyse gets the job as listed"
        return dict(seconds=float((dir_ / "frames").read_text()), wall_time_s=wall)

    joblist.run_job(base, tmp_path, 1, analyse, lengthen=lengthen)
    result = json.loads((job_dir / "result.json").read_text())
    assert ran == [10, 15, 20] and result["seconds"] == 20 and result["wall_time_s"] == 300.0
    joblist.run_job(base, tmp_path, 1, analyse, lengthen=lengthen)  # long enough: skipped
    assert ran == [10, 15, 20]
    target["seconds"] = 25.0
    joblist.run_job(base, tmp_path, 1, analyse, lengthen=lengthen)
    result = json.loads((job_dir / "result.json").read_text())
    assert ran == [10, 15, 20, 25] and result["seconds"] == 25 and result["wall_time_s"] == 400.0
    assert not (job_dir / joblist.PREVIOUS_RESULT).exists()
    finished_cpu = float((job_dir / joblist.CPU_SEGMENTS).read_text())  # the reopened job's total, once
    assert 0.0 <= result["cpu_time_s"] - finished_cpu < 1.0


def test_a_run_that_gets_a_job_no_further_is_an_error_not_a_loop(tmp_path, monkeypatch):
    base = jobs_abc()[0]
    monkeypatch.setattr(joblist, "run_deck", lambda *args: 1.0)
    with pytest.raises(RuntimeError, match="did not get the job further"):
        joblist.run_job(base, tmp_path, 1, lambda *args: {}, lengthen=lambda job_, dir_: job_)


def test_sigterm_stops_a_job_list_as_ctrl_c_does(tmp_path, monkeypatch):
    """A job list stopped by SIGTERM records the running job's CPU time, as for Ctrl-C (above)."""
    job = jobs_abc()[0]

    def deck(job_, job_dir_, np_ranks, meter, binary):
        burn_cpu(0.3)
        os.kill(os.getpid(), signal.SIGTERM)
        return 1.0

    monkeypatch.setattr(joblist, "run_deck", deck)
    previous = signal.getsignal(signal.SIGTERM)
    try:
        joblist.stop_on_sigterm()
        with pytest.raises(SystemExit) as stopped:
            joblist.run_job(job, tmp_path, 1, analyse=lambda *args: {})
    finally:
        signal.signal(signal.SIGTERM, previous)
    assert stopped.value.code == 128 + signal.SIGTERM
    assert 0.25 <= float((tmp_path / job.name / joblist.CPU_SEGMENTS).read_text()) <= 2.0


def own_children(command: str) -> list[int]:
    """Process ids of this process's children whose command is `command` (from /proc)."""
    found = []
    for entry in Path("/proc").iterdir():
        try:
            name, rest = (entry / "stat").read_text().rsplit(")", 1)
        except (OSError, ValueError):
            continue
        if name.split("(", 1)[1] == command and int(rest.split()[1]) == os.getpid():
            found.append(int(entry.name))
    return found


@pytest.mark.skipif(shutil.which("mpirun") is None, reason="needs Open MPI's mpirun")
def test_a_job_stopped_by_a_signal_keeps_the_cpu_time_of_its_ranks(tmp_path):
    """mpirun killed by SIGTERM does not reap its rank, so getrusage never sees the rank's CPU time; the
    process-tree meter sampled while the job runs does (within one sample interval)."""
    busy_rank = ["mpirun", "-np", "1", sys.executable, "-c", "while True: pass"]
    meter = joblist.TreeCpuMeter()

    def stop():
        for pid in own_children("mpirun"):
            os.kill(pid, signal.SIGTERM)

    timer = threading.Timer(4.0, stop)
    start = time.monotonic()
    timer.start()
    with pytest.raises(subprocess.CalledProcessError):
        joblist.run_sampled(busy_rank, tmp_path / "screen.txt", meter)
    elapsed = time.monotonic() - start
    # measured alone: 4.96 s (getrusage: 0.04 s); a busy machine may give the rank less than a core
    assert 1.0 <= meter.seconds <= elapsed + 0.5, (meter.seconds, elapsed)


def test_job_lists_leave_ranks_unbound_so_side_by_side_jobs_get_a_core_each(monkeypatch):
    monkeypatch.delenv("OMPI_MCA_hwloc_base_binding_policy", raising=False)
    assert joblist.mpi_env()["OMPI_MCA_hwloc_base_binding_policy"] == "none"
    monkeypatch.setenv("OMPI_MCA_hwloc_base_binding_policy", "core")
    assert joblist.mpi_env()["OMPI_MCA_hwloc_base_binding_policy"] == "core", "the user's choice stays"


def test_the_time_step_is_the_decks_rayleigh_fraction():
    # dt the drum deck ran with (docs/model_reduction_results.csv): spheroids sigma 1.5, E 5 MPa and 100 MPa;
    # spheres at 5 MPa
    for sigma, modulus, dt in ((1.5, 5e6, 1.45025e-05), (1.5, 1e8, 3.24286e-06), (1.0, 5e6, 1.66012e-05)):
        job = spec.Job("x", "in.drum_periodic", dict(model="addon", sigma=sigma, E=modulus, rpm=40, D=0.1))
        assert spec.time_step(spec.job_values(job)) == pytest.approx(dt, rel=1e-5)
    validation = spec.Job("x", "in.drum_validation", dict(model="addon", rpm=20))
    assert spec.time_step(spec.job_values(validation)) == 1e-6, "the deck's own dt"


def test_a_job_with_a_shared_bed_makes_it_first_then_rotates_it(tmp_path):
    variables = dict(sigma=1.0, rpm=42, D=0.1, drum_wall="primitive")
    job = spec.Job("x", "in.drum_periodic", variables, replicate=1, point="drum_a", bed="bed_a")
    job_dir, bed = tmp_path / job.name, tmp_path / "bed_a"
    assert joblist.bed_dir(job, job_dir) == bed
    making = joblist.deck_command(job, job_dir, 1, bed_only=True)
    assert making[making.index("-log") + 1] == str(bed / "log.liggghts")
    pairs = {making[k + 1]: making[k + 2] for k, word in enumerate(making) if word == "-var"}
    assert pairs["out"] == str(bed) and pairs["start"] == "fill" and pairs["stop_after"] == "settle"
    assert "bed" not in pairs, "the bed run writes its restarts into its own folder"
    bed.mkdir()
    (bed / "filled.restart").write_text("")
    assert joblist.resume_point(job_dir, bed) == "settle", "a filled bed settles on"
    (bed / "settled.restart").write_text("")
    rotation = joblist.deck_command(job, job_dir, 1)
    values = {rotation[k + 1]: rotation[k + 2] for k, word in enumerate(rotation) if word == "-var"}
    assert values["bed"] == str(bed) and values["out"] == str(job_dir) and values["start"] == "rotate"


def test_the_processor_grid_is_that_of_the_logs_last_run(tmp_path):
    log = tmp_path / "log.liggghts"
    log.write_text(
        "  2 by 1 by 1 MPI processor grid\nWARNING: Restart file used different 3d processor grid\n"
        "  1 by 1 by 2 MPI processor grid\nLoop time of 1 on 2 procs for 10 steps with 40 atoms\n"
    )
    assert joblist.processor_grid(log) == "1x1x2"
    log.write_text("no grid line\n")
    assert joblist.processor_grid(log) is None
    assert joblist.processor_grid(tmp_path / "missing.log") is None


def test_two_job_lists_side_by_side_never_run_the_same_job(tmp_path, monkeypatch, capsys):
    job = jobs_abc()[0]
    (tmp_path / job.name).mkdir()
    calls = []
    monkeypatch.setattr(joblist, "run_deck", lambda *args: calls.append(args) or 1.0)
    with open(tmp_path / job.name / joblist.RUNNING, "w") as other:  # another job list holds the job
        fcntl.flock(other, fcntl.LOCK_EX)
        assert joblist.run_job(job, tmp_path, 1, analyse=lambda *args: {}) is False
    assert calls == [] and not (tmp_path / job.name / "result.json").exists()
    assert "another job list is running it, skipped" in capsys.readouterr().out
    assert joblist.run_job(job, tmp_path, 1, analyse=lambda *args: {}) is True  # released: it runs
    assert len(calls) == 1 and (tmp_path / job.name / "result.json").exists()
