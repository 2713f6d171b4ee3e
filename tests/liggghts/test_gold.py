"""Gold self-tests (tests/gold/scenes.py): each short scene, run by this build, gives its checked-in
trajectories and forces within the tolerance stated per quantity. `make rebaseline` rewrites them."""

import subprocess
from pathlib import Path

import pandas as pd
import pytest

from gold import scenes
from postprocess.readers import read_frames


@pytest.mark.parametrize("name", sorted(scenes.SCENES))
def test_the_scene_gives_its_gold_trajectory(name, tmp_path):
    gold = pd.read_csv(scenes.gold_path(name))
    new = scenes.run_scene(name, tmp_path)
    tolerances = scenes.SCENES[name][3]
    moved = scenes.differences(new, gold, tolerances)
    assert not moved, f"{name} moved (make rebaseline prints and rewrites it):\n" + "\n".join(moved)


def test_every_scene_has_its_gold_file_and_no_file_is_left_over():
    files = {path.stem for path in scenes.GOLD.glob("*.csv")}
    assert files == set(scenes.SCENES)


# the drum's fill inserts on each rank's own sub-domain, so another rank count is another bed
ONE_BODY_OR_PAIR = sorted(name for name in scenes.SCENES if not name.startswith("drum"))


@pytest.mark.parametrize("name", ONE_BODY_OR_PAIR)
def test_two_ranks_give_the_same_digits_as_one(name, tmp_path):
    gold = pd.read_csv(scenes.gold_path(name))
    exact = {quantity: (0.0, 0.0) for quantity in scenes.TOLERANCES}
    assert scenes.differences(scenes.run_scene(name, tmp_path, np_ranks=2), gold, exact) == []


def test_the_drum_rotated_from_one_bed_gives_the_same_digits_on_one_two_and_four_ranks(tmp_path):
    # one settled bed (np 1), then its rotation on 1, 2 and 4 ranks (4 oversubscribed on a 2-core machine):
    # the dumps agree to their last digit
    deck, variables, _, _ = scenes.SCENES["drum_40_particles"]
    base = {**variables, "bed": tmp_path / "bed"}
    (tmp_path / "bed").mkdir()

    def run(np_ranks: int, **more) -> Path:
        out = tmp_path / f"np{np_ranks}"
        command = ["mpirun", "--oversubscribe", "-np", str(np_ranks), str(scenes.LIGGGHTS), "-in", str(deck)]
        for key, value in {**base, "out": out, **more}.items():
            command += ["-var", key, str(value)]
        proc = subprocess.run(command, cwd=tmp_path, env=scenes.mpi_env(), capture_output=True, text=True, timeout=300)
        assert proc.returncode == 0, proc.stdout[-2000:]
        return out

    run(1, stop_after="settle")
    frames = {}
    for np_ranks in (1, 2, 4):
        out = run(np_ranks, start="rotate")
        dumps = sorted(out.glob("dump.*.txt"))
        assert len(dumps) >= 3
        frames[np_ranks] = read_frames(dumps)[-1].atoms.sort_values("id").reset_index(drop=True)
    for np_ranks in (2, 4):
        pd.testing.assert_frame_equal(frames[np_ranks], frames[1], check_exact=True)
