"""Command line of ``python -m postprocess`` on a synthetic drum run."""

import json
import math
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from scipy.spatial.transform import Rotation
from scipy.special import erf

from postprocess.__main__ import main
from postprocess.geometry import default_cell_size
from postprocess.lacey import LaceyIndex
from postprocess.readers import Frame, read_frames
from postprocess.writers import write_text_dump, write_vtk_dump

REPO = Path(__file__).resolve().parents[2]
FIXTURES = Path(__file__).parent / "fixtures"
DT, STEPS_PER_FRAME, FRAMES, T0 = 1e-5, 10_000, 16, 0.2   # frames every 0.1 s, rotation from 0.2 s
RPM, DRUM_RADIUS, PARTICLES, MIXING_RATE = 30.0, 0.05, 800, 1.5
LACEY_LINE = re.compile(r"^\d+ -?\d+\.\d+$")


def drum_frames():
    """Ellipsoids (1 x 1 x 2 mm semi-axes) in the lower half of a drum about z; types 2 | 3
    segregated at x = 0, then relabelled at random as erf(R (t - t0)) of them mix."""
    rng = np.random.default_rng(42)
    angle = rng.uniform(np.pi, 2 * np.pi, PARTICLES)
    radius = (DRUM_RADIUS - 0.003) * np.sqrt(rng.uniform(size=PARTICLES))
    x, y, z = radius * np.cos(angle), radius * np.sin(angle), rng.uniform(0.002, 0.018, PARTICLES)
    segregated_type = np.where(x < 0, 2, 3)
    random_type = rng.choice([2, 3], PARTICLES)
    mixing_order = rng.uniform(size=PARTICLES)
    omega = 2 * np.pi * RPM / 60
    quaternions = Rotation.random(PARTICLES, rng=7).as_quat(scalar_first=True)
    quaternions *= np.sign(quaternions[:, :1])
    frames = []
    for index in range(FRAMES):
        step = index * STEPS_PER_FRAME
        mixed = erf(MIXING_RATE * max(step * DT - T0, 0.0))
        spin = omega if step * DT >= T0 else 0.0
        atoms = pd.DataFrame({
            "id": np.arange(1, PARTICLES + 1), "type": np.where(mixing_order < mixed, random_type, segregated_type),
            "x": x, "y": y, "z": z, "vx": -spin * y, "vy": spin * x, "vz": 0.0,
            "omegax": 0.0, "omegay": 0.0, "omegaz": spin, "mass": 2500 * 4 / 3 * np.pi * 2e-9,
            "shapex": 0.001, "shapey": 0.001, "shapez": 0.002,
            "quat1": quaternions[:, 0], "quat2": quaternions[:, 1], "quat3": quaternions[:, 2],
            "quat4": quaternions[:, 3], "blockiness1": 2.0, "blockiness2": 2.0,
        })
        frames.append(Frame(step, atoms))
    return frames


@pytest.fixture(scope="module")
def drum_run(tmp_path_factory):
    """The run as LIGGGHTS would leave it: one file per frame, text and VTK alternating."""
    directory = tmp_path_factory.mktemp("drum")
    for frame in drum_frames():
        if frame.step % (2 * STEPS_PER_FRAME):
            write_vtk_dump(directory / f"dump{frame.step}.drum.vtk", frame)
        else:
            write_text_dump(directory / f"dump{frame.step}.drum.txt", [frame])
    return directory


def run_cli(*arguments):
    return subprocess.run([sys.executable, "-m", "postprocess", *map(str, arguments)], cwd=REPO,
                          capture_output=True, text=True, timeout=60)


def test_lacey_prints_one_step_lacey_line_per_frame(drum_run):
    result = run_cli("lacey", drum_run / "dump*")
    assert result.returncode == 0, result.stderr
    lines = result.stdout.splitlines()
    assert len(lines) == FRAMES and all(LACEY_LINE.match(line) for line in lines)
    assert "cell size" in result.stderr   # the default-cell note goes to stderr only
    frames = read_frames([drum_run / "dump*"])
    expected = LaceyIndex(frames, default_cell_size(frames[0])).run().results
    assert [int(line.split()[0]) for line in lines] == expected["step"].tolist()
    np.testing.assert_allclose([float(line.split()[1]) for line in lines], expected["lacey"], atol=5e-7)


def test_lacey_of_segregated_start_is_zero_and_csv_has_time(drum_run, tmp_path, capsys):
    out = tmp_path / "lacey.csv"
    main(["lacey", str(drum_run / "dump*"), "--cell", "0.01", "--csv", str(out), "--dt", str(DT)])
    first = capsys.readouterr().out.splitlines()[0]
    assert first == "0 0.000000"   # x = 0 is a grid line, every cell holds one species
    table = pd.read_csv(out)
    assert list(table.columns) == ["step", "time", "lacey"]
    np.testing.assert_allclose(table["time"], np.arange(FRAMES) * STEPS_PER_FRAME * DT)


@pytest.mark.parametrize("arguments, message", [
    (["lacey", FIXTURES / "two_frames.txt", "--cell", "0"], "--cell: must be positive"),
    (["lacey", FIXTURES / "missing.txt"], "missing.txt: no such dump file"),
    (["lacey", FIXTURES / "two_frames.txt", "--cell", "0.01", "--min-per-cell", "0"], "must be at least 1"),
    (["lacey"], "the following arguments are required: DUMP"),
    (["lacey", FIXTURES / "two_frames.txt", "--species", "2", "9", "--cell", "0.01"], "only one species"),
    (["energy", FIXTURES / "two_frames.txt"], "needs column(s) mass"),
    (["packing", FIXTURES / "two_frames.txt", "--box", "0", "1", "0", "1", "1", "0"], "lo < hi"),
])
def test_bad_input_gives_usage_error(arguments, message, capsys):
    with pytest.raises(SystemExit) as exit_info:
        main([str(argument) for argument in arguments])
    assert exit_info.value.code == 2
    captured = capsys.readouterr()
    assert message in captured.err and "error:" in captured.err and captured.out == ""


def test_malformed_dump_error_has_no_traceback():
    result = run_cli("lacey", FIXTURES / "truncated.txt")
    assert result.returncode == 2 and result.stdout == ""
    assert "truncated.txt: line 12: expected 5 atom rows, file ends after 3" in result.stderr
    assert "Traceback" not in result.stderr


def test_mixing_rate_command_prints_rate_and_interval(tmp_path, capsys):
    time = np.arange(0.0, 12.0, 0.2)
    lacey = 0.02 + 0.9 * erf(0.4 * np.maximum(time - 1.0, 0.0))
    lacey += np.random.default_rng(3).normal(0.0, 0.004, time.size)
    pd.DataFrame({"step": np.round(time / DT).astype(int), "lacey": lacey}).to_csv(tmp_path / "l.csv", index=False)
    main(["mixing-rate", str(tmp_path / "l.csv"), "--dt", str(DT), "--t0", "1.0"])
    output = dict(line.split(" ", 1) for line in capsys.readouterr().out.splitlines())
    assert float(output["mixing_rate_per_s"]) == pytest.approx(0.4, rel=0.02)
    low, high = map(float, output["ci95_per_s"].split())
    assert low < float(output["mixing_rate_per_s"]) < high
    assert output["i0"].endswith("fitted")
    main(["mixing-rate", str(tmp_path / "l.csv"), "--dt", str(DT), "--t0", "1.0", "--fix-i0", "0.02"])
    assert "i0 0.02 fixed" in capsys.readouterr().out


def test_demo_report_writes_finite_summary(drum_run, tmp_path, capsys):
    out = tmp_path / "demo"
    main(["demo-report", "--dumps", str(drum_run / "dump*"), "--out", str(out), "--rpm", str(RPM), "--sigma", "2",
          "--model", "superquadric", "--wall-time", "12.5", "--t0", str(T0), "--dt", str(DT)])
    assert "mixing rate" in capsys.readouterr().out
    for name in ("lacey.csv", "lacey.png", "snapshots.png", "energy.png"):
        assert (out / name).stat().st_size > 0
    assert (out / "lacey.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    summary = json.loads((out / "summary.json").read_text())
    assert summary["model"] == "superquadric"
    for key in ("particles", "revolutions", "rpm", "sigma", "mixing_rate_per_s", "final_lacey", "wall_time_s"):
        assert math.isfinite(summary[key]), key
    low, high = summary["mixing_rate_ci95"]
    assert low < summary["mixing_rate_per_s"] < high
    assert summary["particles"] == PARTICLES and summary["wall_time_s"] == 12.5
    last_time = (FRAMES - 1) * STEPS_PER_FRAME * DT
    assert summary["revolutions"] == pytest.approx(RPM / 60 * (last_time - T0), rel=1e-12)
    lacey = pd.read_csv(out / "lacey.csv")
    assert summary["final_lacey"] == pytest.approx(lacey["lacey"].iloc[-1], rel=1e-9)
    # Segregated at x = 0, a grid line of the origin-anchored grid; relabelled at random by the end
    # (about 70 cells of 11 particles: sd(M) ~ sqrt(2/70)/10 ~ 0.02).
    assert lacey["lacey"].iloc[0] == pytest.approx(0.0, abs=1e-12)
    assert summary["final_lacey"] == pytest.approx(1.0, abs=0.06)
    # Solid-body spin of every ellipsoid about z after t0: E_t = Σ m ω² r² / 2 exactly.
    omega = 2 * np.pi * RPM / 60
    frame = read_frames([drum_run / "dump150000.drum.vtk"])[0]
    expected = 0.5 * np.sum(frame.atoms["mass"] * omega**2 * (frame.atoms["x"] ** 2 + frame.atoms["y"] ** 2))
    assert summary["mean_translational_energy_J"] == pytest.approx(expected, rel=1e-6)


def test_demo_report_fit_failure_is_a_clear_error(drum_run, tmp_path, capsys):
    # Rotation "starts" after all but two frames: too few points to fit.
    with pytest.raises(SystemExit):
        main(["demo-report", "--dumps", str(drum_run / "dump*"), "--out", str(tmp_path / "demo"), "--rpm", "30",
              "--sigma", "2", "--model", "m", "--wall-time", "1", "--t0", "1.4", "--dt", str(DT)])
    assert "needs at least 4" in capsys.readouterr().err
    assert (tmp_path / "demo" / "lacey.csv").exists() and not (tmp_path / "demo" / "summary.json").exists()


def test_analysis_commands_print_tables(drum_run, tmp_path, capsys):
    last = drum_run / "dump150000.drum.vtk"
    main(["energy", str(last), "--dt", str(DT), "--t0", str(T0), "--csv", str(tmp_path / "e.csv"),
          "--plot", str(tmp_path / "e.png")])
    assert capsys.readouterr().out.split()[:5] == ["step", "time", "translational", "rotational", "total"]
    main(["velocity", str(last), "--rpm", str(RPM), "--radius", str(DRUM_RADIUS), "--cell", "0.01",
          "--plot", str(tmp_path / "v.png")])
    areas = {line.split()[0]: float(line.split()[1]) for line in capsys.readouterr().out.splitlines()[1:]}
    assert areas["surface"] == 0.0 and areas["wall"] > 0   # pure solid-body rotation
    main(["packing", str(last), "--box", "-0.02", "0.02", "-0.03", "-0.01", "0", "0.02"])
    step, value = capsys.readouterr().out.split()
    assert step == "150000" and 0.0 < float(value) < 0.74
    main(["sensitivity", str(last), "--cells", "0.005", "0.01"])
    assert len(capsys.readouterr().out.splitlines()) == 3
    assert (tmp_path / "e.png").exists() and (tmp_path / "v.png").exists()


def test_plot_parameter_writes_png(tmp_path):
    table = pd.DataFrame({"rpm": [20, 30, 40, 20, 30, 40], "model": ["sphere"] * 3 + ["ellipsoid"] * 3,
                          "mixing_rate_per_s": [0.1, 0.15, 0.2, 0.12, 0.18, 0.25]})
    table["lo"], table["hi"] = table["mixing_rate_per_s"] - 0.01, table["mixing_rate_per_s"] + 0.01
    table.to_csv(tmp_path / "rates.csv", index=False)
    main(["plot-parameter", str(tmp_path / "rates.csv"), "--x", "rpm", "--y", "mixing_rate_per_s",
          "--lower", "lo", "--upper", "hi", "--group", "model", "--out", str(tmp_path / "rates.png")])
    assert (tmp_path / "rates.png").read_bytes()[:4] == b"\x89PNG"
    with pytest.raises(SystemExit):
        main(["plot-parameter", str(tmp_path / "rates.csv"), "--x", "fill", "--y", "packing",
              "--out", str(tmp_path / "x.png")])
