"""The guard every deck includes (inputs/lib/guard.in: fix check/particles) stops a run, whatever the contact
model, when a particle gets a non-finite velocity or leaves the box through a fixed wall, with a message
naming the particle, the value and the step, on 1 and 2 ranks (tests/decks/in.guard)."""

import re

import pytest

from conftest import DECKS, REPO

DECK = DECKS / "in.guard"
# the decks' four models; the sphere models need sigma = 1
MODELS = {"addon": 1.5, "stock": 1.5, "sphere": 1.0, "sphere_addon": 1.0}


def output(proc):
    return proc.stdout + proc.stderr


@pytest.mark.parametrize("np_ranks", [1, 2])
@pytest.mark.parametrize("model", sorted(MODELS))
def test_a_non_finite_velocity_stops_the_run_naming_the_particle_and_the_step(liggghts, model, np_ranks):
    # px, py > 0 puts the particle on rank 1 of two
    proc = liggghts(DECK, np=np_ranks, check=False, root=REPO, model=model, sigma=MODELS[model], vx="1e400")
    assert proc.returncode != 0
    assert re.search(
        r"fix check/particles: particle 1 has a non-finite position or velocity at step 0 \(0.005 0.005 0; inf 0 0\)",
        output(proc),
    ), output(proc)[-1500:]


@pytest.mark.parametrize("np_ranks", [1, 2])
@pytest.mark.parametrize("model", sorted(MODELS))
def test_a_particle_leaving_the_box_stops_the_run_naming_it_the_position_and_the_step(liggghts, model, np_ranks):
    proc = liggghts(DECK, np=np_ranks, check=False, root=REPO, model=model, sigma=MODELS[model], vx=50, steps=400)
    assert proc.returncode != 0
    found = re.search(
        r"fix check/particles: particle 1 left the simulation box at step (\d+) "
        r"\(x = ([0-9.e+-]+), box -0.03 to 0.03\)",
        output(proc),
    )
    assert found, output(proc)[-1500:]
    # from x = 5 mm at 50 m/s with dt = 2 us, x = 0.03 is crossed in step 250 (251 with round-off)
    assert int(found.group(1)) in (250, 251) and float(found.group(2)) > 0.03


def test_a_sparse_guard_still_checks_the_first_step_and_a_bad_interval_is_refused(liggghts):
    proc = liggghts(DECK, check=False, root=REPO, vx="1e400", check_every=1000)
    assert "particle 1 has a non-finite position or velocity at step 0" in output(proc), output(proc)[-1500:]
    proc = liggghts(DECK, check=False, root=REPO, check_every="0")
    assert "fix check/particles: every needs a whole number of steps >= 1 (got '0')" in output(proc)
