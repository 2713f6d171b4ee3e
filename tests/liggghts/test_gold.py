"""Gold self-tests (tests/gold/scenes.py): each short scene, run by this build, gives its checked-in
trajectories and forces within the tolerance stated per quantity. `make rebaseline` rewrites them."""

import pandas as pd
import pytest

from gold import scenes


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
