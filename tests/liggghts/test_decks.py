"""Every deck in inputs/ runs at tiny scale with np 1 and np 2 and each model value."""

import json
import re
import shutil

import numpy as np
import pandas as pd
import pytest

from conftest import REPO
from mk import spec
from postprocess.run_info import read_run_info

INPUTS = REPO / "inputs"
MESHES = REPO / "meshes"

# a few hundred to a few thousand steps of each stage
TINY_DRUM = dict(
    N=40,
    D=0.1,
    L=0.02,
    mesh=MESHES / "drum_D100_L20_shell.stl",
    E=1e7,
    fill_time=0.02,
    settle_time=0.005,
    settle_max_time=0.005,  # the settle stage as given: a tiny bed is not at rest yet
    revolutions=0.01,
    rpm=40,
    dump_every_s=0.001,
)
TINY_VALIDATION = dict(
    N=40, fill_time=0.0015, settle_time=0.0005, settle_max_time=0.0005, revolutions=0.0005, rpm=40, dump_every_s=0.0001
)
TINY_PACKING = dict(N=40, W=0.02, H=0.16, fill_time=0.02, settle_time=0.01)


def sigma_for(model):
    return dict(sigma=1, n=2) if model == "sphere" else dict(sigma=1.5)


def read_last_frame(path):
    header = path.read_text().splitlines()[8].split()[2:]
    return pd.read_csv(path, sep=r"\s+", skiprows=9, header=None, names=header, usecols=range(len(header)))


@pytest.mark.parametrize("np_ranks", [1, 2])
@pytest.mark.parametrize("model", ["stock", "sphere", "addon"])
def test_drum_periodic_stages_run(liggghts, tmp_path, model, np_ranks):
    out = tmp_path / "out"
    proc = liggghts(
        INPUTS / "in.drum_periodic", np=np_ranks, root=REPO, out=out, model=model, **TINY_DRUM, **sigma_for(model)
    )
    assert "fill: inserted 40 of 40 particles" in proc.stdout
    assert (out / "settled.restart").exists()
    dumps = sorted(out.glob("dump.*.txt"))
    assert len(dumps) >= 2
    frame = read_last_frame(dumps[-1])
    assert len(frame) == 40
    assert set(frame["type"]) == {2, 3}, "the colour stage splits the bed into types 2 and 3"
    radius = np.hypot(frame["x"], frame["y"])
    assert radius.max() < 0.05, "particles stay inside the drum"
    info = read_run_info(out)
    assert info["model"] == model and info["particles"] == 40 and info["N"] == 40 and info["deck"] == "drum_periodic"
    assert info["rpm"] == 40 and info["dt"] > 0 and info["out"] == str(out)

    resumed = liggghts(
        INPUTS / "in.drum_periodic",
        np=np_ranks,
        root=REPO,
        out=out,
        model=model,
        start="rotate",
        **TINY_DRUM,
        **sigma_for(model),
    )
    assert "fill:" not in resumed.stdout, "start=rotate resumes from settled.restart"
    assert "rotate: 0.01 revolutions" in resumed.stdout


def test_drum_resumes_from_the_filled_bed(liggghts, tmp_path):
    out = tmp_path / "out"
    liggghts(INPUTS / "in.drum_periodic", root=REPO, out=out, model="stock", **TINY_DRUM, **sigma_for("stock"))
    (out / "settled.restart").unlink()
    resumed = liggghts(
        INPUTS / "in.drum_periodic",
        root=REPO,
        out=out,
        model="stock",
        start="settle",
        **TINY_DRUM,
        **sigma_for("stock"),
    )
    assert "fill:" not in resumed.stdout and "settle" in resumed.stdout
    assert (out / "settled.restart").exists()
    assert len(read_last_frame(sorted(out.glob("dump.*.txt"))[-1])) == 40


def test_resumed_drum_splits_the_bed_along_the_axis(liggghts, tmp_path):
    """A bed settled on 1 rank and rotated on 2 takes the deck's rotation grid (rotate_procs = 1 1 *, slabs
    along the drum's axis), not LIGGGHTS's own choice, a horizontal plane that put a settled bed on one rank."""
    out = tmp_path / "out"
    liggghts(INPUTS / "in.drum_periodic", root=REPO, out=out, model="stock", **TINY_DRUM, **sigma_for("stock"))
    resumed = liggghts(
        INPUTS / "in.drum_periodic",
        np=2,
        root=REPO,
        out=out,
        model="stock",
        start="rotate",
        **TINY_DRUM,
        **sigma_for("stock"),
    )
    assert re.findall(r"(\d+) by (\d+) by (\d+) MPI processor grid", resumed.stdout) == [("1", "1", "2")]


def checkpoint_step(path):
    return int(path.name.split(".")[1])


def sorted_frame(path):
    return read_last_frame(path).sort_values("id").reset_index(drop=True)


def largest_relative_difference(a, b):
    """max over x, v, omega of max |a - b| / max |a| (dump custom prints 6 significant digits)."""
    assert (a["id"] == b["id"]).all()
    columns = ("x", "y", "z", "vx", "vy", "vz", "omegax", "omegay", "omegaz")
    return max(float((a[c] - b[c]).abs().max() / a[c].abs().max()) for c in columns)


@pytest.mark.parametrize("model, drum_wall", [("addon", "mesh"), ("addon", "primitive"), ("stock", "mesh")])
def test_drum_continues_from_its_latest_checkpoint_as_if_never_stopped(liggghts, tmp_path, model, drum_wall):
    """A rotation stopped after its first checkpoint and continued with `-var start continue` goes on as the
    uninterrupted one: the drum's angle, the contact histories (as of the checkpoint step, which a restart
    file written inside a run does not hold: it has those of the last neighbour-list build), the midway
    warm starts and the forces of the checkpoint step come back from rotating.<step>.restart. Landed
    particles (fill 0.12 s), two checkpoints, continued from the first."""
    deck = dict(
        TINY_DRUM, fill_time=0.12, revolutions=0.02, checkpoint_every_s=0.01, drum_wall=drum_wall, **sigma_for(model)
    )
    whole, stopped = tmp_path / "whole", tmp_path / "stopped"
    liggghts(INPUTS / "in.drum_periodic", root=REPO, out=whole, model=model, **deck)
    checkpoints = sorted(whole.glob("rotating.*.restart"), key=checkpoint_step)
    assert len(checkpoints) >= 3  # at least two inside the rotation, and one at its end
    shutil.copytree(whole, stopped)
    first = checkpoint_step(checkpoints[0])
    for later in [p for p in stopped.glob("rotating.*.restart") if checkpoint_step(p) > first] + [
        p for p in stopped.glob("dump.*.txt") if checkpoint_step(p) > first
    ]:
        later.unlink()  # what a run killed between the two checkpoints leaves behind
    continued = liggghts(INPUTS / "in.drum_periodic", root=REPO, out=stopped, model=model, start="continue", **deck)
    assert f"rotate: from step {first}" in continued.stdout and "fill:" not in continued.stdout
    frames = sorted(p for p in whole.glob("dump.*.txt") if checkpoint_step(p) > first)
    assert len(frames) >= 10
    # the first frame after the checkpoint (4 steps on) and the last (about 1900 steps on), to the dump's
    # rounding (6 significant digits). Measured: identical. With the `restart` command inside the run
    # instead, the add-on on the analytic drum was 6.9e-3 off 4 steps on.
    for frame in (frames[0], frames[-1]):
        assert largest_relative_difference(sorted_frame(frame), sorted_frame(stopped / frame.name)) <= 2e-6, frame.name


def test_a_finished_rotation_run_longer_continues_from_its_end_as_one_long_run(liggghts, tmp_path):
    """More revolutions for a finished job (what the study does until M stays above 0.9): `continue` with
    the larger count goes on from the checkpoint at the end of the first rotation, and its last frame is
    the one a single run of the larger count gives."""
    deck = dict(TINY_DRUM, fill_time=0.12, checkpoint_every_s=0.01, drum_wall="primitive", **sigma_for("addon"))
    short, extended, whole = tmp_path / "short", tmp_path / "extended", tmp_path / "whole"
    liggghts(INPUTS / "in.drum_periodic", root=REPO, out=short, model="addon", **dict(deck, revolutions=0.01))
    shutil.copytree(short, extended)
    end = max(checkpoint_step(p) for p in short.glob("rotating.*.restart"))
    assert end == max(checkpoint_step(p) for p in short.glob("dump.*.txt")), "the rotation ends on a frame"
    more = dict(deck, revolutions=0.02)
    continued = liggghts(INPUTS / "in.drum_periodic", root=REPO, out=extended, model="addon", start="continue", **more)
    assert f"rotate: from step {end}" in continued.stdout
    liggghts(INPUTS / "in.drum_periodic", root=REPO, out=whole, model="addon", **more)
    last = max(whole.glob("dump.*.txt"), key=checkpoint_step)
    assert checkpoint_step(last) > end
    assert largest_relative_difference(sorted_frame(last), sorted_frame(extended / last.name)) <= 2e-6


def test_drum_rejects_a_non_positive_checkpoint_interval(liggghts, tmp_path):
    proc = liggghts(
        INPUTS / "in.drum_periodic",
        check=False,
        root=REPO,
        out=tmp_path / "out",
        checkpoint_every_s=0,
        **TINY_DRUM,
        **sigma_for("stock"),
    )
    assert proc.returncode != 0
    assert "ERROR: checkpoint_every_s must be > 0 s (got 0)" in proc.stdout


def test_drum_continue_without_a_checkpoint_names_the_pattern(liggghts, tmp_path):
    out = tmp_path / "out"
    proc = liggghts(
        INPUTS / "in.drum_periodic",
        check=False,
        root=REPO,
        out=out,
        start="continue",
        **TINY_DRUM,
        **sigma_for("stock"),
    )
    assert proc.returncode != 0
    assert f"ERROR: continue: no complete checkpoint {out}/rotating.<step>.restart to continue from" in proc.stdout


@pytest.mark.parametrize("np_ranks", [1, 2])
@pytest.mark.parametrize("model", ["stock", "addon"])  # sigma = 2: model sphere does not apply
def test_drum_validation_runs_closed_drum(liggghts, tmp_path, model, np_ranks):
    out = tmp_path / "out"
    proc = liggghts(INPUTS / "in.drum_validation", np=np_ranks, root=REPO, out=out, model=model, **TINY_VALIDATION)
    assert "fill: inserted 40 of 40 particles" in proc.stdout
    a, c = map(float, re.search(r"shape: a = b = (\S+) m, c = (\S+) m", proc.stdout).groups())
    assert (a, c) == (pytest.approx(0.0025, rel=1e-12), pytest.approx(0.005, rel=1e-12)), (
        "Table 1: 2a = 5 mm, 2c = 10 mm"
    )
    frame = read_last_frame(sorted(out.glob("dump.*.txt"))[-1])
    assert len(frame) == 40
    assert frame["z"].between(0.0, 0.02).all(), "the end caps keep particles in the drum"


@pytest.mark.parametrize("np_ranks", [1, 2])
@pytest.mark.parametrize("model", ["stock", "sphere", "addon"])
def test_packing_writes_bed(liggghts, tmp_path, model, np_ranks):
    out = tmp_path / "out"
    proc = liggghts(
        INPUTS / "in.packing", np=np_ranks, root=REPO, out=out, model=model, **TINY_PACKING, **sigma_for(model)
    )
    assert "fill: inserted 40 of 40 particles" in proc.stdout
    bed = read_last_frame(out / "bed.txt")
    assert len(bed) == 40
    assert (bed["z"] > 0).all()
    info = read_run_info(out)
    assert info["deck"] == "packing" and info["particles"] == 40 and info["W"] == TINY_PACKING["W"]
    assert info["model"] == model and info["dt"] > 0


def test_dt_above_rayleigh_fraction_warns(liggghts, tmp_path):
    proc = liggghts(INPUTS / "in.packing", root=REPO, out=tmp_path / "out", model="stock", dt=5e-5, **TINY_PACKING)
    assert "WARNING: dt = 5e-05 s exceeds 0.1 x the Rayleigh time" in proc.stdout


@pytest.mark.parametrize(
    "variables, message",
    [
        (dict(model="sphere", sigma=1.5), "ERROR: model sphere needs sigma = 1 and n = 2 (got sigma = 1.5, n = 2)"),
        (
            dict(model="hooke"),
            "ERROR: model hooke is not one of: abl_normal abl_rolling abl_surface abl_tangential addon "
            "sphere sphere_addon stock",
        ),
    ],
)
def test_bad_model_choice_is_a_clear_error(liggghts, tmp_path, variables, message):
    proc = liggghts(
        INPUTS / "in.drum_periodic", check=False, root=REPO, out=tmp_path / "out", **{**TINY_DRUM, **variables}
    )
    assert proc.returncode != 0
    assert message in proc.stdout


SETTLING_DRUM = dict(TINY_DRUM, mesh=None, drum_wall="primitive", N=60, fill_time=0.15, revolutions=0.02)
SETTLING_DRUM.pop("mesh")


def test_a_bed_settles_until_at_rest_and_serves_rotations_at_every_rpm(liggghts, tmp_path):
    """stop_after settle writes the settled bed and its record and stops; the bed settles past settle_time
    in steps of settle_check_s until the kinetic energy per particle is below rest_ke_ratio x m g r_eq;
    two rotations at different rpm start from that one bed (-var bed) with the same particles."""
    bed, slow, fast = tmp_path / "bed", tmp_path / "slow", tmp_path / "fast"
    settling = dict(SETTLING_DRUM, settle_time=0.005, settle_max_time=0.6, settle_check_s=0.02, rest_ke_ratio=1e-3)
    proc = liggghts(INPUTS / "in.drum_periodic", root=REPO, out=bed, stop_after="settle", **settling)
    assert (bed / "settled.restart").exists() and not list(bed.glob("dump.*.txt")), "the bed only"
    record = json.loads((bed / "bed_info.json").read_text())
    assert record["particles"] == 60 and record["rest_ke_ratio"] == pytest.approx(1e-3)
    assert record["at_rest"] == 1 and record["ke_ratio"] < 1e-3, record
    assert 0.005 < record["settle_time_s"] <= 0.6 + 0.02, "settled on past settle_time, at most its maximum"
    assert "settle: " in proc.stdout and "WARNING: settle" not in proc.stdout
    frames = {}
    for out, rpm in ((slow, 20), (fast, 60)):
        liggghts(
            INPUTS / "in.drum_periodic", root=REPO, out=out, bed=bed, start="rotate", **dict(SETTLING_DRUM, rpm=rpm)
        )
        info = read_run_info(out)
        assert info["bed"] == str(bed) and info["rpm"] == rpm
        job = spec.Job("x", "in.drum_periodic", dict(SETTLING_DRUM))
        assert info["dt"] == pytest.approx(spec.time_step(spec.job_values(job)), rel=1e-9), (
            "the plan's dt is the deck's"
        )
        frames[rpm] = sorted_frame(sorted(out.glob("dump.*.txt"))[0])
    assert np.array_equal(frames[20][["x", "y", "z"]].to_numpy(), frames[60][["x", "y", "z"]].to_numpy()), (
        "both rotations start from the same settled bed"
    )


def test_a_bed_not_at_rest_by_settle_max_time_is_rotated_with_a_warning(liggghts, tmp_path):
    out = tmp_path / "out"
    hurried = dict(SETTLING_DRUM, fill_time=0.02, settle_time=0.005, settle_max_time=0.01, rest_ke_ratio=1e-12)
    proc = liggghts(INPUTS / "in.drum_periodic", root=REPO, out=out, **hurried)
    assert "WARNING: settle: the bed is not at rest after settle_max_time = 0.01 s" in proc.stdout
    assert json.loads((out / "bed_info.json").read_text())["at_rest"] == 0
    assert list(out.glob("dump.*.txt")), "it rotates all the same"


@pytest.mark.parametrize(
    "variables, message",
    [
        (dict(settle_max_time=0.001), "settle_max_time must be >= settle_time (got 0.001 < 0.005 s)"),
        (dict(settle_check_s=0), "settle_check_s must be > 0 s (got 0)"),
        (dict(rest_ke_ratio="x"), "rest_ke_ratio must be a number (got x)"),
        (dict(stop_after="mix"), "stop_after mix is not one of: settle rotate"),
    ],
)
def test_bad_settle_inputs_are_named(liggghts, tmp_path, variables, message):
    proc = liggghts(
        INPUTS / "in.drum_periodic", check=False, root=REPO, out=tmp_path / "out", **dict(SETTLING_DRUM, **variables)
    )
    assert proc.returncode != 0 and message in proc.stdout, proc.stdout[-2000:]
