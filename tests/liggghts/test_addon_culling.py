"""Time-coherent culling (surface superquadric/midway separationCulling) against the path it replaces,
in the engine: the gold scenes with and without it give the same trajectories within the gold
tolerances, and the solver summary counts the culled pairs."""

import re

import pytest

from gold import scenes

PAIR_MODEL = "model hertz/curvature tangential history surface superquadric/midway"
SUMMARY = re.compile(r"(\d+) pre-screen rejections, (\d+) cold solves .*?, (\d+) warm solves .*?, (\d+) culled pairs")


def pair_counts(log_text: str) -> dict:
    found = SUMMARY.findall(log_text)
    assert found, "the solver summary is missing from the log"
    rejected, cold, warm, culled = (int(v) for v in found[-1])
    return dict(rejected=rejected, culled=culled, solves=cold + warm)


@pytest.mark.parametrize("name", ["drum_40_particles", "blocky_pair_n4"])
def test_culled_and_unculled_runs_agree_within_the_gold_tolerances(name, tmp_path):
    runs = {}
    for culling in ("on", "off"):
        folder = tmp_path / culling
        folder.mkdir()
        if name.startswith("drum"):  # the drum deck's settings string, used by pair and wall
            overrides = {"contact_settings": f"curvatureCapFactor 10 separationCulling {culling}"}
        else:
            overrides = {"contact_model": f"{PAIR_MODEL} separationCulling {culling}"}
        table = scenes.run_scene(name, folder, overrides=overrides)
        runs[culling] = (table, pair_counts((folder / "log.liggghts").read_text()))
    (culled, on), (plain, off) = runs["on"], runs["off"]
    assert scenes.differences(culled, plain, scenes.SCENES[name][3]) == []
    assert off["culled"] == 0
    assert on["culled"] > 0
    # a culled pair is one the pre-screens would otherwise have visited or the solver found apart
    assert on["rejected"] + on["culled"] + on["solves"] == off["rejected"] + off["solves"]
