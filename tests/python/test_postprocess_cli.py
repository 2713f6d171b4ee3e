"""Command line of ``python -m postprocess`` on a synthetic drum run."""

import json
import math
import re
import shutil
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
from postprocess.velocity import LAYERS
from postprocess.writers import write_text_dump, write_vtk_dump

REPO = Path(__file__).resolve().parents[2]
FIXTURES = Path(__file__).parent / "fixtures"
DT, STEPS_PER_FRAME, FRAMES, T0 = 1e-5, 10_000, 16, 0.2  # frames every 0.1 s, rotation from 0.2 s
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
        atoms = pd.DataFrame(
            {
                "id": np.arange(1, PARTICLES + 1),
                "type": np.where(mixing_order < mixed, random_type, segregated_type),
                "x": x,
                "y": y,
                "z": z,
                "vx": -spin * y,
                "vy": spin * x,
                "vz": 0.0,
                "omegax": 0.0,
                "omegay": 0.0,
                "omegaz": spin,
                "mass": 2500 * 4 / 3 * np.pi * 2e-9,
                "shapex": 0.001,
                "shapey": 0.001,
                "shapez": 0.002,
                "quat1": quaternions[:, 0],
                "quat2": quaternions[:, 1],
                "quat3": quaternions[:, 2],
                "quat4": quaternions[:, 3],
                "blockiness1": 2.0,
                "blockiness2": 2.0,
            }
        )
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
    return subprocess.run(
        [sys.executable, "-m", "postprocess", *map(str, arguments)],
        cwd=REPO,
        capture_output=True,
        text=True,
        timeout=60,
    )


def test_lacey_prints_one_step_lacey_line_per_frame(drum_run):
    result = run_cli("lacey", drum_run / "dump*")
    assert result.returncode == 0, result.stderr
    lines = result.stdout.splitlines()
    assert len(lines) == FRAMES and all(LACEY_LINE.match(line) for line in lines)
    assert "cell size" in result.stderr  # the default-cell note goes to stderr only
    frames = read_frames([drum_run / "dump*"])
    expected = LaceyIndex(frames, default_cell_size(frames[0])).run().results
    assert [int(line.split()[0]) for line in lines] == expected["step"].tolist()
    np.testing.assert_allclose([float(line.split()[1]) for line in lines], expected["lacey"], atol=5e-7)


def test_lacey_of_segregated_start_is_zero_and_csv_has_time(drum_run, tmp_path, capsys):
    out = tmp_path / "lacey.csv"
    main(["lacey", str(drum_run / "dump*"), "--cell", "0.01", "--csv", str(out), "--dt", str(DT)])
    first = capsys.readouterr().out.splitlines()[0]
    assert first == "0 0.000000"  # x = 0 is a grid line, every cell holds one species
    table = pd.read_csv(out)
    assert list(table.columns) == ["step", "time", "lacey"]
    np.testing.assert_allclose(table["time"], np.arange(FRAMES) * STEPS_PER_FRAME * DT)


@pytest.mark.parametrize(
    "arguments, message",
    [
        (["lacey", FIXTURES / "two_frames.txt", "--cell", "0"], "--cell: must be positive"),
        (["lacey", FIXTURES / "missing.txt"], "missing.txt: no such dump file"),
        (["lacey", FIXTURES / "two_frames.txt", "--cell", "0.01", "--min-per-cell", "0"], "must be at least 1"),
        (["lacey"], "the following arguments are required: DUMP"),
        (["lacey", FIXTURES / "two_frames.txt", "--species", "2", "9", "--cell", "0.01"], "only one species"),
        (["energy", FIXTURES / "two_frames.txt"], "needs column(s) mass"),
        (["packing", FIXTURES / "two_frames.txt", "--box", "0", "1", "0", "1", "1", "0"], "lo < hi"),
    ],
)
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


def lacey_csv(path, i0, i_final, rate=0.4, start=1.0):
    time = np.arange(0.0, 12.0, 0.2)
    lacey = i0 + (i_final - i0) * erf(rate * np.maximum(time - start, 0.0))
    lacey += np.random.default_rng(3).normal(0.0, 0.004, time.size)
    pd.DataFrame({"step": np.round(time / DT).astype(int), "lacey": lacey}).to_csv(path, index=False)
    return path


def mixing_rate_output(capsys, *arguments):
    main(["mixing-rate", *map(str, arguments)])
    return dict(line.split(" ", 1) for line in capsys.readouterr().out.splitlines())


def test_mixing_rate_command_follows_the_paper_by_default(tmp_path, capsys):
    """I0 = 0, If = 1 held; M = erf(0.4 t) reaches 0.8 at erfinv(0.8)/0.4 = 2.2619 s and 0.9 at 2.9117 s
    (linear interpolation between frames 0.2 s apart: within 0.02 s for this curve and noise)."""
    output = mixing_rate_output(capsys, lacey_csv(tmp_path / "l.csv", 0.0, 1.0), "--dt", DT, "--t0", 1.0)
    assert float(output["mixing_rate_per_s"]) == pytest.approx(0.4, rel=0.01)
    low, high = map(float, output["ci95_per_s"].split())
    assert low < 0.4 < high and output["ci95_method"].startswith("moving-block bootstrap, 1000 samples")
    assert output["i0"] == "0 fixed" and output["i_final"] == "1 fixed"
    assert list(map(float, output["fit_window_s"].split())) == pytest.approx([0.0, 10.8])
    assert float(output["time_to_M80_s"]) == pytest.approx(2.2619, abs=0.02)
    assert float(output["time_to_M90_s"]) == pytest.approx(2.9117, abs=0.02)
    windowed = mixing_rate_output(capsys, tmp_path / "l.csv", "--dt", DT, "--t0", 1.0, "--window", 5, "--bootstrap", 0)
    assert list(map(float, windowed["fit_window_s"].split())) == pytest.approx([0.0, 5.0])
    assert windowed["ci95_method"].startswith("student-t") and windowed["ci95_per_s"] == windowed["ci95_iid_per_s"]


def test_mixing_rate_command_fits_i0_and_if_on_request(tmp_path, capsys):
    csv = lacey_csv(tmp_path / "l.csv", 0.02, 0.88)
    free = mixing_rate_output(capsys, csv, "--dt", DT, "--t0", 1.0, "--free")
    assert float(free["mixing_rate_per_s"]) == pytest.approx(0.4, rel=0.02)
    assert free["i0"].endswith("fitted") and free["i_final"].endswith("fitted")
    assert free["time_to_M90_s"] == "never"  # the curve levels off at 0.88 (noise sd 0.004)
    assert "i0 0.02 fixed" in "\n".join(
        f"{k} {v}" for k, v in mixing_rate_output(capsys, csv, "--dt", DT, "--t0", 1.0, "--fix-i0", 0.02).items()
    )
    with pytest.raises(SystemExit):
        main(["mixing-rate", str(csv), "--dt", str(DT), "--free", "--fix-if", "1"])
    assert "cannot be combined" in capsys.readouterr().err


def test_demo_report_writes_finite_summary(drum_run, tmp_path, capsys):
    out = tmp_path / "demo"
    main(
        [
            "demo-report",
            "--dumps",
            str(drum_run / "dump*"),
            "--out",
            str(out),
            "--rpm",
            str(RPM),
            "--sigma",
            "2",
            "--model",
            "superquadric",
            "--wall-time",
            "12.5",
            "--t0",
            str(T0),
            "--dt",
            str(DT),
            "--drum-radius",
            str(DRUM_RADIUS - 0.001),
        ]
    )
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
    # 1.3 s of rotation: the fit spans all of it, the energies the fallback window (T/2 to T)
    assert (summary["i0"], summary["i_final"]) == (0.0, 1.0) and summary["fit_window_s"] == pytest.approx([0, 1.3])
    assert summary["energy_window_rule"] == "fallback" and summary["energy_window_s"] == pytest.approx([0.65, 1.3])
    assert summary["steady_frames"] == 7 and summary["mixing_rate_ci95_method"].startswith("moving-block")
    assert summary["mixing_rate_free_per_s"] > 0 and summary["time_to_M80_s"] < 1.3
    assert summary["revolutions_to_M80"] == pytest.approx(RPM / 60 * summary["time_to_M80_s"], rel=1e-12)
    # solid-body spin: no slip at the wall, no sliding layer, the surface carried up the slope
    assert summary["wall_slip_ratio"] == pytest.approx(1.0, rel=1e-9)
    assert summary["sliding_layer_depth_m"] == {"0.05": 0.0, "0.1": 0.0, "0.2": 0.0}
    assert summary["surface_speed_m_per_s"] < 0
    # C0 of the first frame (before rotation): overlapping ellipsoids, uniform over the half disc of
    # radius R - 3 mm and periodic in z, so N V / (area * length) on average (about 450 particles in the
    # control box: 15 %)
    length = np.ptp(frame.atoms["z"])
    volume = 4 / 3 * np.pi * 0.001 * 0.001 * 0.002
    expected_c0 = PARTICLES * volume / (0.5 * np.pi * (DRUM_RADIUS - 0.003) ** 2 * length)
    assert summary["initial_packing_fraction"] == pytest.approx(expected_c0, rel=0.15)
    assert summary["notes"] == []


def test_demo_report_fit_failure_is_a_clear_error(drum_run, tmp_path, capsys):
    # Rotation "starts" after all but two frames: too few points to fit.
    with pytest.raises(SystemExit):
        main(
            [
                "demo-report",
                "--dumps",
                str(drum_run / "dump*"),
                "--out",
                str(tmp_path / "demo"),
                "--rpm",
                "30",
                "--sigma",
                "2",
                "--model",
                "m",
                "--wall-time",
                "1",
                "--t0",
                "1.4",
                "--dt",
                str(DT),
            ]
        )
    assert "the bootstrap interval needs at least 10" in capsys.readouterr().err
    assert (tmp_path / "demo" / "lacey.csv").exists() and not (tmp_path / "demo" / "summary.json").exists()


def test_analysis_commands_print_tables(drum_run, tmp_path, capsys):
    last = drum_run / "dump150000.drum.vtk"
    main(
        [
            "energy",
            str(last),
            "--dt",
            str(DT),
            "--t0",
            str(T0),
            "--csv",
            str(tmp_path / "e.csv"),
            "--plot",
            str(tmp_path / "e.png"),
        ]
    )
    assert capsys.readouterr().out.split()[:5] == ["step", "time", "translational", "rotational", "total"]
    main(
        [
            "velocity",
            str(last),
            "--rpm",
            str(RPM),
            "--radius",
            str(DRUM_RADIUS),
            "--cell",
            "0.01",
            "--plot",
            str(tmp_path / "v.png"),
        ]
    )
    captured = capsys.readouterr()
    lines = captured.out.splitlines()
    areas = {line.split()[0]: float(line.split()[1]) for line in lines[1 : len(LAYERS) + 1]}
    assert areas["sliding"] == 0.0 and areas["flowing"] > 0  # pure solid-body rotation
    assert "averaging all 1 frames" in captured.err
    main(
        [
            "velocity",
            str(drum_run / "dump*"),
            "--rpm",
            str(RPM),
            "--radius",
            str(DRUM_RADIUS - 0.001),
            "--cell",
            "0.01",
            "--dt",
            str(DT),
            "--t0",
            str(T0),
        ]
    )
    captured = capsys.readouterr()
    assert "averaging 7 frames at 0.65-1.3 s of rotation (fallback)" in captured.err
    values = {" ".join(line.split()[:-1]): float(line.split()[-1]) for line in captured.out.splitlines()[5:]}
    assert values["wall_slip_ratio"] == pytest.approx(1.0, rel=1e-3)  # printed with 4 digits
    assert values["sliding_layer_depth_m 0.1"] == 0.0 and values["surface_speed_m_per_s"] < 0
    main(["packing", str(last), "--box", "-0.02", "0.02", "-0.03", "-0.01", "0", "0.02"])
    step, value = capsys.readouterr().out.split()
    assert step == "150000" and 0.0 < float(value) < 0.74
    # the same box, periodic along z over the bed's extent: the parts beyond z = 0 / 0.02 come back
    frame = read_frames([last])[0]
    bounds = [str(v) for v in (frame.atoms["z"].min(), frame.atoms["z"].max())]
    main(["packing", str(last), "--box", "-0.02", "0.02", "-0.03", "-0.01", *bounds])
    closed = float(capsys.readouterr().out.split()[1])
    main(
        [
            "packing",
            str(last),
            "--box",
            "-0.02",
            "0.02",
            "-0.03",
            "-0.01",
            *bounds,
            "--periodic",
            "z",
            "--period",
            "z",
            *bounds,
        ]
    )
    assert float(capsys.readouterr().out.split()[1]) > 1.02 * closed  # measured 4 % more
    main(["packing", str(drum_run / "dump0.drum.txt"), "--drum-radius", str(DRUM_RADIUS - 0.001)])
    captured = capsys.readouterr()
    assert captured.out.split()[0] == "0" and 0.05 < float(captured.out.split()[1]) < 0.2
    assert "control box" in captured.err
    main(["sensitivity", str(last), "--cells", "0.005", "0.01"])
    assert len(capsys.readouterr().out.splitlines()) == 3
    assert (tmp_path / "e.png").exists() and (tmp_path / "v.png").exists()


def test_plot_parameter_writes_png(tmp_path):
    table = pd.DataFrame(
        {
            "rpm": [20, 30, 40, 20, 30, 40],
            "model": ["sphere"] * 3 + ["ellipsoid"] * 3,
            "mixing_rate_per_s": [0.1, 0.15, 0.2, 0.12, 0.18, 0.25],
        }
    )
    table["lo"], table["hi"] = table["mixing_rate_per_s"] - 0.01, table["mixing_rate_per_s"] + 0.01
    table.to_csv(tmp_path / "rates.csv", index=False)
    main(
        [
            "plot-parameter",
            str(tmp_path / "rates.csv"),
            "--x",
            "rpm",
            "--y",
            "mixing_rate_per_s",
            "--lower",
            "lo",
            "--upper",
            "hi",
            "--group",
            "model",
            "--out",
            str(tmp_path / "rates.png"),
        ]
    )
    assert (tmp_path / "rates.png").read_bytes()[:4] == b"\x89PNG"
    with pytest.raises(SystemExit):
        main(
            [
                "plot-parameter",
                str(tmp_path / "rates.csv"),
                "--x",
                "fill",
                "--y",
                "packing",
                "--out",
                str(tmp_path / "x.png"),
            ]
        )


def test_demo_report_takes_what_it_is_not_given_from_the_runs_run_info(drum_run, tmp_path, capsys):
    run = tmp_path / "run"
    shutil.copytree(drum_run, run)
    record = dict(schema=1, model="addon", rpm=RPM, sigma=2, dt=DT, D=2 * (DRUM_RADIUS - 0.001))
    (run / "run_info.json").write_text(json.dumps(record))
    main(
        [
            "demo-report",
            "--dumps",
            str(run / "dump*"),
            "--out",
            str(tmp_path / "a"),
            "--wall-time",
            "1",
            "--t0",
            str(T0),
        ]
    )
    recorded = json.loads((tmp_path / "a" / "summary.json").read_text())
    assert recorded["model"] == "addon" and recorded["rpm"] == RPM and recorded["sigma"] == 2
    assert recorded["dt"] == DT and recorded["drum_radius_m"] == pytest.approx(DRUM_RADIUS - 0.001)
    main(
        [
            "demo-report",
            "--dumps",
            str(run / "dump*"),
            "--out",
            str(tmp_path / "b"),
            "--wall-time",
            "1",
            "--t0",
            str(T0),
            "--model",
            "label",
        ]
    )
    assert json.loads((tmp_path / "b" / "summary.json").read_text())["model"] == "label", "an option wins"


def test_demo_report_without_a_run_info_names_what_it_needs(drum_run, tmp_path, capsys):
    with pytest.raises(SystemExit):
        main(
            [
                "demo-report",
                "--dumps",
                str(drum_run / "dump*"),
                "--out",
                str(tmp_path),
                "--wall-time",
                "1",
                "--t0",
                "0",
                "--rpm",
                "30",
            ]
        )
    assert "give --model --sigma --dt (and no run_info.json is beside the dumps)" in capsys.readouterr().err


def test_packing_takes_the_periodic_axes_from_the_dump_unless_told(tmp_path, capsys):
    """A sideways-periodic bed dumped with 'pp pp ff': the default counts the images, as --periodic xy
    does; --periodic none leaves them out and comes out low."""
    spacing, cells = 0.002, 6
    grid = np.arange(cells) * spacing  # wrapped into [0, W): a plane of spheres is centred on a periodic face
    x, y, z = np.meshgrid(grid, grid, np.arange(3) * spacing + 0.001, indexing="ij")
    atoms = pd.DataFrame(dict(id=np.arange(x.size) + 1, type=1, x=x.ravel(), y=y.ravel(), z=z.ravel(), radius=0.001))
    width = cells * spacing
    frame = Frame(0, atoms, "bed", np.array([[0, width], [0, width], [0, 0.01]]), periodic="xy")
    dump = write_text_dump(tmp_path / "bed.txt", [frame])
    assert "ITEM: BOX BOUNDS pp pp ff" in dump.read_text()
    box = ["0", str(width), "0", str(width), "0.002", "0.004"]
    values = {}
    for option in ([], ["--periodic", "xy"], ["--periodic", "none"]):
        main(["packing", str(dump), "--box", *box, *option])
        values[" ".join(option)] = float(capsys.readouterr().out.split()[1])
    assert values[""] == values["--periodic xy"] == pytest.approx(np.pi / 6, rel=5e-3)
    assert values["--periodic none"] < 0.95 * values[""]  # the half spheres beyond x = 0 and y = 0 are lost
    with pytest.raises(SystemExit):
        main(["packing", str(dump), "--box", *box, "--periodic", "xw"])
    assert "must be distinct letters of x, y, z, or none; got 'xw'" in capsys.readouterr().err


def test_the_analyses_take_the_time_step_the_run_recorded(drum_run, tmp_path, capsys):
    run = tmp_path / "run"
    shutil.copytree(drum_run, run)
    (run / "run_info.json").write_text(json.dumps(dict(schema=1, dt=DT, rpm=RPM)))
    main(["lacey", str(run / "dump*"), "--csv", str(tmp_path / "lacey.csv")])
    assert f"dt {DT:g} s from {run / 'run_info.json'} (give --dt to override)" in capsys.readouterr().err
    table = pd.read_csv(tmp_path / "lacey.csv")
    assert list(table.columns) == ["step", "time", "lacey"] and np.allclose(table["time"], table["step"] * DT)
    main(["velocity", str(run / "dump*"), "--rpm", str(RPM), "--radius", str(DRUM_RADIUS), "--t0", str(T0)])
    assert "averaging 7 frames at 0.65-1.3 s of rotation (fallback)" in capsys.readouterr().err, "steady frames only"
    main(["lacey", str(run / "dump*"), "--dt", "1", "--csv", str(tmp_path / "given.csv")])
    assert "from" not in capsys.readouterr().err and pd.read_csv(tmp_path / "given.csv")["time"].iloc[1] > 1
