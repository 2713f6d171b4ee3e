"""Bad deck inputs are refused before the run: a non-zero exit and an ERROR line naming the bad value, on the
screen and in the log file (inputs/lib/check_inputs.sh, check_inputs.in, drum.in, fill.in, wall_mesh.in).
Each run stops at setup, in a few seconds."""

import pytest

from conftest import REPO

INPUTS = REPO / "inputs"
MESH = REPO / "meshes" / "drum_D100_L20_shell.stl"
# the drums of tests/liggghts/test_decks.py; a run that passes every check would go on to fill
DRUM = dict(
    N=40,
    D=0.1,
    L=0.02,
    mesh=MESH,
    E=1e7,
    fill_time=0.02,
    settle_time=0.005,
    settle_max_time=0.005,
    revolutions=0.01,
    rpm=40,
)
VALIDATION = dict(N=40, fill_time=0.0015, settle_time=0.0005, settle_max_time=0.0005, revolutions=0.0005, rpm=40)
PACKING = dict(N=40, W=0.02, H=0.16, fill_time=0.02, settle_time=0.01)
MODELS = "abl_normal abl_rolling abl_surface abl_tangential addon sphere sphere_addon stock"

BAD_INPUTS = [
    ("in.drum_periodic", dict(model="hooke"), f"ERROR: model hooke is not one of: {MODELS}"),
    ("in.drum_periodic", dict(sigma="abc"), "ERROR: sigma must be a number (got abc)"),
    ("in.drum_periodic", dict(sigma=0), "ERROR: sigma (aspect ratio c/a) must be > 0 (got 0)"),
    ("in.drum_periodic", dict(n=1.5), "ERROR: n (blockiness) must be >= 2 (got 1.5)"),
    ("in.drum_periodic", dict(rpm=0), "ERROR: rpm must be > 0 (got 0)"),
    ("in.drum_periodic", dict(rpm="fast"), "ERROR: rpm must be a number (got fast)"),
    ("in.drum_periodic", dict(N=0), "ERROR: N must be >= 1 particle (got 0)"),
    ("in.drum_periodic", dict(N=2.5), "ERROR: N must be a whole number (got 2.5)"),
    # 1e5 spheres of 2 mm: 5.585e-3 m^3 as a bed at packing 0.6; the drum holds pi 0.05^2 0.02 = 1.571e-4 m^3
    (
        "in.drum_periodic",
        dict(N=100000),
        "ERROR: N = 100000 particles of r_eq = 0.002 m need 0.00558505360638185 "
        "m^3 as a bed (packing fraction 0.6), more than the drum holds "
        "(0.00015707963267949 m^3)",
    ),
    # fits by volume (0.87 of the drum) but not in one insertion batch of 2 ms: the fill is an error now
    ("in.drum_periodic", dict(model="stock", N=2500, fill_time=0.002), "ERROR: fill: only "),
    ("in.drum_periodic", dict(mesh="no_such_drum.stl"), "ERROR: mesh: no such file no_such_drum.stl"),
    ("in.drum_periodic", dict(drum_wall="tube"), "ERROR: drum_wall tube is not one of: mesh primitive"),
    ("in.drum_periodic", dict(colour="diagonal"), "ERROR: colour diagonal is not one of: horizontal vertical"),
    ("in.drum_periodic", dict(start="resume"), "ERROR: start resume is not one of: fill settle rotate continue"),
    ("in.drum_validation", dict(model="hooke"), f"ERROR: model hooke is not one of: {MODELS}"),
    ("in.drum_validation", dict(sigma=-2), "ERROR: sigma (aspect ratio c/a) must be > 0 (got -2)"),
    ("in.drum_validation", dict(mesh="no_such_drum.stl"), "ERROR: mesh: no such file no_such_drum.stl"),
    ("in.packing", dict(model="hooke"), f"ERROR: model hooke is not one of: {MODELS}"),
    ("in.packing", dict(n=1), "ERROR: n (blockiness) must be >= 2 (got 1)"),
    ("in.packing", dict(N="many"), "ERROR: N must be a whole number (got many)"),
    # 0.02^2 x 0.16 = 6.4e-5 m^3 of box; 5000 spheres of 2 mm need 2.793e-4 m^3
    (
        "in.packing",
        dict(N=5000),
        "ERROR: N = 5000 particles of r_eq = 0.002 m need 0.000279252680319093 m^3 as a "
        "bed (packing fraction 0.6), more than the box holds (6.4e-05 m^3)",
    ),
    ("in.packing", dict(W=0), "ERROR: W must be > 0 m (got 0)"),
]
DEFAULTS = {"in.drum_periodic": DRUM, "in.drum_validation": VALIDATION, "in.packing": PACKING}


@pytest.mark.parametrize(
    "deck, bad, message",
    BAD_INPUTS,
    ids=[f"{deck[3:]}-{'-'.join(f'{k}={v}' for k, v in bad.items())}" for deck, bad, _ in BAD_INPUTS],
)
def test_bad_input_stops_the_deck_with_a_message_naming_it(liggghts, tmp_path, deck, bad, message):
    proc = liggghts(INPUTS / deck, check=False, root=REPO, out=tmp_path / "out", **{**DEFAULTS[deck], **bad})
    assert proc.returncode != 0, proc.stdout[-2000:]
    assert message in proc.stdout, proc.stdout[-2000:]
    assert message in (tmp_path / "log.liggghts").read_text()
    assert "Loop time" not in proc.stdout or "fill: only" in message, "refused before any run"


def test_bad_input_stops_every_rank(liggghts, tmp_path):
    proc = liggghts(
        INPUTS / "in.drum_periodic", np=2, check=False, root=REPO, out=tmp_path / "out", **{**DRUM, "sigma": 0}
    )
    assert proc.returncode != 0
    assert proc.stdout.count("ERROR: sigma (aspect ratio c/a) must be > 0 (got 0)") == 1


ADDON_PAIR_STYLE = (
    "pair_style gran model hertz/curvature tangential mindlin/nonlinear rolling_friction cdt/curvature "
    "surface superquadric/midway curvatureCapFactor 10"
)


@pytest.mark.parametrize(
    "deck, stop_early",
    [
        ("in.drum_periodic", dict(mesh="no_such_drum.stl")),  # stops after the contact model is set
        ("in.drum_validation", dict(mesh="no_such_drum.stl")),
        ("in.packing", dict(N=1000, fill_time=0.002)),  # stops after the fill
    ],
)
def test_decks_default_to_the_addon_model(liggghts, tmp_path, deck, stop_early):
    """The paper's model unless told otherwise (`-var model stock` is the stock one): the log echoes the
    deck's pair_style."""
    proc = liggghts(INPUTS / deck, check=False, root=REPO, out=tmp_path / "out", **{**DEFAULTS[deck], **stop_early})
    assert proc.returncode != 0
    assert ADDON_PAIR_STYLE in (tmp_path / "log.liggghts").read_text()
