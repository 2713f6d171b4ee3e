"""The ParaView series of `python -m postprocess paraview`, opened by a real ParaView (Debian's pvpython, under
xvfb-run): mk/paraview_scene.py applies the superquadric glyph recipe of docs/paraview.md, renders a frame and
saves the state. Needs the paraview, python3-paraview and xvfb packages: `make paraview-check` installs them
and runs this (not part of `make test`)."""

import json
import os
import re
import shutil
import subprocess
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest
from matplotlib.image import imread

from gold import scenes

REPO = Path(__file__).resolve().parents[2]
SCENE = REPO / "mk" / "paraview_scene.py"
FIXTURES = REPO / "tests" / "python" / "fixtures"

pytestmark = pytest.mark.skipif(
    os.environ.get("SQDRUM_PARAVIEW_TEST") != "1" or shutil.which("pvpython") is None,
    reason="a real ParaView: run `make paraview-check`",
)


def series(dumps: str, out: Path, *options: str) -> str:
    done = subprocess.run(
        [str(REPO / ".venv" / "bin" / "python"), "-m", "postprocess", "paraview", dumps, "-o", str(out), *options],
        capture_output=True,
        text=True,
        check=True,
    )
    return done.stdout


def paraview(pvd: Path, folder: Path) -> dict:
    command = ["xvfb-run", "-a", "-s", "-screen 0 1024x1024x24", "pvpython", str(SCENE), str(pvd)]
    command += ["--png", str(folder / "frame.png"), "--state", str(folder / "scene.pvsm")]
    command += ["--times", str(folder / "times.json")]
    done = subprocess.run(command, capture_output=True, text=True, timeout=300)
    if done.returncode in (134, 139):  # pvpython aborted at start-up once in three tries: one retry
        done = subprocess.run(command, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stdout[-2000:] + done.stderr[-2000:]
    return dict(
        stdout=done.stdout,
        times=json.loads((folder / "times.json").read_text()),
        image=imread(folder / "frame.png"),
        state=ET.parse(folder / "scene.pvsm").getroot(),
    )


def glyph_proxies(state) -> list:
    return [proxy for proxy in state.iter("Proxy") if proxy.get("type") == "TensorGlyph"]


def coloured_pixels(image: np.ndarray) -> int:
    rgb = image[..., :3]
    return int(np.sum(np.ptp(rgb, axis=-1) > 0.3))  # far from grey or white


def test_the_drum_series_opens_with_the_simulation_times_and_renders_its_superquadrics(tmp_path):
    scenes.run_scene("drum_40_particles", tmp_path)  # a 40-particle drum: dumps beside its run_info.json
    series(str(tmp_path / "out" / "dump.*.txt"), tmp_path / "drum.pvd")
    shown = paraview(tmp_path / "drum.pvd", tmp_path)
    dt = json.loads((tmp_path / "out" / "run_info.json").read_text())["dt"]
    steps = sorted(int(re.search(r"dump\.(\d+)\.txt", p.name).group(1)) for p in (tmp_path / "out").glob("dump.*.txt"))
    # the .pvd carries 12 significant digits
    np.testing.assert_allclose(shown["times"], [step * dt for step in steps], rtol=1e-11)
    assert len(glyph_proxies(shown["state"])) == 1, "one blockiness, one glyph filter"
    assert coloured_pixels(shown["image"]) > 2000, "the particles are drawn in the colours of their types"
    assert np.all(shown["image"][0, 0, :3] == 1.0), "white background"


def test_a_frame_with_two_blockiness_values_gets_one_glyph_filter_each(tmp_path):
    series(str(FIXTURES / "same_frame.txt"), tmp_path / "frame.pvd", "--dt", "1e-5")
    shown = paraview(tmp_path / "frame.pvd", tmp_path)
    assert len(glyph_proxies(shown["state"])) == 2
    assert coloured_pixels(shown["image"]) > 500
