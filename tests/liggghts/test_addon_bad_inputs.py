"""Bad inputs to the add-on styles stop the run at setup with a message naming the bad value.

Each row is one variant of tests/decks/in.addon_bad_input.template (two atom types, two particles, a
primitive wall, `run 0`): the run must exit with LIGGGHTS's error status 1, without a signal, and print the
row's message. The material properties differ between the types and pairs (type 2, pair 1-2, ...) so that
a message that names the wrong type or pair fails. The single-type bad values of tests/liggghts/
test_addon_pair_contact.py and test_addon_friction.py are not repeated here.
"""

import string
import subprocess

import pytest

from conftest import DECKS, LIGGGHTS, mpi_env

TEMPLATE = string.Template((DECKS / "in.addon_bad_input.template").read_text())
ADDON = "model hertz/curvature tangential mindlin/nonlinear rolling_friction cdt/curvature surface superquadric/midway"
VALID = dict(
    youngsModulus="fix m1 all property/global youngsModulus peratomtype 1e7 2e7",
    poissonsRatio="fix m2 all property/global poissonsRatio peratomtype 0.3 0.25",
    coefficientNormalDamping="fix m3 all property/global coefficientNormalDamping peratomtypepair 2 0.1 0.2 0.2 0.3",
    coefficientFriction="fix m4 all property/global coefficientFriction peratomtypepair 2 0.5 0.4 0.4 0.3",
    coefficientTangentialDamping=(
        "fix m5 all property/global coefficientTangentialDamping peratomtypepair 2 0.1 0.2 0.2 0.3"
    ),
    coefficientRollingFriction=(
        "fix m6 all property/global coefficientRollingFriction peratomtypepair 2 0.05 0.04 0.04 0.03"
    ),
    contact_model=ADDON,
    pair_settings="",
    wall_settings="",
    shape1="0.002 0.002 0.004",
    blockiness1="2 2",
)


def per_type(name, type1, type2):
    return f"fix m all property/global {name} peratomtype {type1} {type2}"


def per_pair(name, p11, p12, p22):
    return f"fix m all property/global {name} peratomtypepair 2 {p11} {p12} {p12} {p22}"


HERTZ = "model hertz/curvature: "
MINDLIN = "tangential mindlin/nonlinear: "
SURFACE = "surface superquadric/midway: "
PARTICLE = "atom_style superquadric/midway: particle 1 (type 1): "
MISSING = "Could not locate a fix/property storing value(s) for {} as requested by {}"

# (row id, template values that differ from VALID, message)
ROWS = [
    # material properties, read and checked once when the run is set up
    (
        "E zero, type 2",
        dict(youngsModulus=per_type("youngsModulus", 1e7, 0)),
        HERTZ + "atom type 2: Young's modulus E (youngsModulus) must be finite and > 0 (got 0)",
    ),
    (
        "E overflows to inf, type 1",
        dict(youngsModulus=per_type("youngsModulus", "1e999", 1e7)),
        HERTZ + "atom type 1: Young's modulus E (youngsModulus) must be finite and > 0 (got inf)",
    ),
    (
        "nu = -1, type 2",
        dict(poissonsRatio=per_type("poissonsRatio", 0.3, -1)),
        HERTZ + "atom type 2: Poisson ratio nu (poissonsRatio) must be in (-1, 0.5] (got -1)",
    ),
    (
        "nu just above 0.5, type 1",
        dict(poissonsRatio=per_type("poissonsRatio", 0.51, 0.3)),
        HERTZ + "atom type 1: Poisson ratio nu (poissonsRatio) must be in (-1, 0.5] (got 0.51)",
    ),
    (
        "C_n negative, pair 1-2",
        dict(coefficientNormalDamping=per_pair("coefficientNormalDamping", 0.1, -0.1, 0.1)),
        HERTZ
        + "atom types 1-2: normal damping coefficient C_n (coefficientNormalDamping) must be in [0, 1] (got -0.1)",
    ),
    (
        "C_n above 1, pair 2-2",
        dict(coefficientNormalDamping=per_pair("coefficientNormalDamping", 0.1, 0.1, 1.01)),
        HERTZ
        + "atom types 2-2: normal damping coefficient C_n (coefficientNormalDamping) must be in [0, 1] (got 1.01)",
    ),
    (
        "mu_s negative, pair 2-2",
        dict(coefficientFriction=per_pair("coefficientFriction", 0.5, 0.5, -0.5)),
        MINDLIN
        + "atom types 2-2: sliding friction coefficient mu_s (coefficientFriction) must be finite and >= 0 (got -0.5)",
    ),
    (
        "C_t above 1, pair 1-2",
        dict(coefficientTangentialDamping=per_pair("coefficientTangentialDamping", 0.1, 1.2, 0.1)),
        MINDLIN + "atom types 1-2: tangential damping coefficient C_t (coefficientTangentialDamping) must be in [0, 1] "
        "(got 1.2)",
    ),
    (
        "mu_r negative, pair 1-2",
        dict(coefficientRollingFriction=per_pair("coefficientRollingFriction", 0.05, -0.2, 0.05)),
        "rolling_friction cdt/curvature: atom types 1-2: rolling friction coefficient mu_r "
        "(coefficientRollingFriction) "
        "must be finite and >= 0 (got -0.2)",
    ),
    ("poissonsRatio missing", dict(poissonsRatio=""), MISSING.format("poissonsRatio", "model hertz/curvature")),
    (
        "coefficientFriction missing",
        dict(coefficientFriction=""),
        MISSING.format("coefficientFriction", "tangential mindlin/nonlinear"),
    ),
    (
        "coefficientTangentialDamping missing",
        dict(coefficientTangentialDamping=""),
        MISSING.format("coefficientTangentialDamping", "tangential mindlin/nonlinear"),
    ),
    (
        "coefficientRollingFriction missing",
        dict(coefficientRollingFriction=""),
        MISSING.format("coefficientRollingFriction", "rolling_friction cdt/curvature"),
    ),
    (
        "coefficientFriction for one type of two",
        dict(coefficientFriction="fix m4 all property/global coefficientFriction peratomtypepair 1 0.5"),
        "Length not sufficient for variable coefficientFriction for usage with tangential mindlin/nonlinear",
    ),
    # keywords of the pair style and of fix wall/gran, checked when the command is read
    (
        "curvatureCapFactor 0",
        dict(pair_settings="curvatureCapFactor 0"),
        SURFACE + "curvatureCapFactor: curvature cap factor must be finite and > 0 (got 0)",
    ),
    (
        "curvatureCapFactor negative on the wall",
        dict(wall_settings="curvatureCapFactor -3"),
        SURFACE + "curvatureCapFactor: curvature cap factor must be finite and > 0 (got -3)",
    ),
    (
        "curvatureCapFactor not a number",
        dict(pair_settings="curvatureCapFactor abc"),
        SURFACE + "curvatureCapFactor: needs a number (got 'abc')",
    ),
    (
        "curvatureCapFactor with trailing letters on the wall",
        dict(wall_settings="curvatureCapFactor 2x"),
        SURFACE + "curvatureCapFactor: needs a number (got '2x')",
    ),
    (
        "curvatureCapFactor without its value",
        dict(pair_settings="energyConsistent on curvatureCapFactor"),
        SURFACE + "curvatureCapFactor: needs a number (got nothing: the command ends there)",
    ),
    (
        "energyConsistent not on/off",
        dict(pair_settings="energyConsistent maybe"),
        SURFACE + "energyConsistent: needs on or off (got 'maybe')",
    ),
    (
        "rollingEffectiveRadius yes",
        dict(pair_settings="rollingEffectiveRadius yes"),
        "rolling_friction cdt/curvature: rollingEffectiveRadius: needs on or off (got 'yes')",
    ),
    (
        "limitForce without its value",
        dict(pair_settings="limitForce"),
        HERTZ + "limitForce: needs on or off (got nothing: the command ends there)",
    ),
    (
        "unknown keyword",
        dict(pair_settings="curvatureCap 5"),
        "Unknown argument or wrong keyword order: 'curvatureCap'",
    ),
    # particle shapes, checked before the run by the atom style
    (
        "blockiness n2 above 10",
        dict(blockiness1="2 12"),
        PARTICLE + "blockiness n2 (blockiness[1]) must be in [2, 10] (got 12)",
    ),
    (
        "blockiness n1 far above 10",
        dict(blockiness1="1000 2"),
        PARTICLE + "blockiness n1 (blockiness[0]) must be in [2, 10] (got 1000)",
    ),
    ("zero semi-axes", dict(shape1="0 0 0"), PARTICLE + "superquadric semi-axes must be > 0 (got a=0, b=0, c=0)"),
    (
        "semi-axis whose square overflows",
        dict(shape1="1e160 0.002 0.004"),
        PARTICLE + "superquadric semi-axes must be in [1e-150, 1e150] (got a=1e+160, b=0.002, c=0.004)",
    ),
    (
        "semi-axis whose square underflows",
        dict(shape1="0.002 1e-160 0.004"),
        PARTICLE + "superquadric semi-axes must be in [1e-150, 1e150] (got a=0.002, b=1e-160, c=0.004)",
    ),
    (
        "semi-axes whose moments of inertia overflow",
        dict(shape1="1e100 1e100 1e100"),
        PARTICLE + "bounding radius 1.0001e+100, mass 1.0472e+304 and moments of inertia (inf, inf, inf) must be "
        "finite and > 0",
    ),
]
# the model string: a sub-model that needs the contact's curvature, with a surface model that does not
# declare that it supplies it (ContactCapabilities, patches/0010), refused when the pair style is set up
ROWS += [
    (
        "hertz/curvature on stock surface superquadric",
        dict(contact_model=ADDON.replace("superquadric/midway", "superquadric")),
        "model hertz/curvature needs surface superquadric/midway (it supplies the curvature radius R*)",
    ),
    (
        "cdt/curvature local radii on stock surface superquadric",
        dict(contact_model="model hertz tangential history rolling_friction cdt/curvature surface superquadric"),
        "rolling_friction cdt/curvature: the local radius R_i of superquadric particles needs surface "
        "superquadric/midway; use it, or rollingEffectiveRadius on",
    ),
]
# Stock LIGGGHTS `set` rejects these before the add-on sees them, with error->one (screen only) and
# messages that do not name the value.
STOCK_SET_ROWS = [
    ("blockiness below 2", dict(blockiness1="1.5 2"), "Invalid blockiness (<2) in set command"),
    ("negative semi-axis", dict(shape1="-0.002 0.002 0.004"), "Invalid shape in set command"),
]


def write_deck(tmp_path, **values):
    deck = tmp_path / "in.deck"
    deck.write_text(TEMPLATE.substitute(dict(VALID, **values)))
    return deck


def run_deck(tmp_path, launcher=(), **values):
    # One rank without mpirun: an error exit then takes 0.5 s instead of mpirun's 2.5 s.
    return subprocess.run(
        [*launcher, str(LIGGGHTS), "-in", write_deck(tmp_path, **values).name, "-log", "log.liggghts"],
        cwd=tmp_path,
        env=mpi_env(),
        stdin=subprocess.DEVNULL,
        capture_output=True,
        text=True,
        errors="replace",
        timeout=30,
    )


def assert_stopped_with(proc, message):
    text = proc.stdout + proc.stderr
    assert proc.returncode == 1, f"exit {proc.returncode} (negative: a signal)\n{text[-2000:]}"
    assert "Segmentation fault" not in text and "signal" not in text, text[-2000:]
    assert "ERROR" in proc.stdout and message in proc.stdout, proc.stdout[-2000:]


def test_the_template_with_its_defaults_is_a_valid_input(tmp_path):
    proc = run_deck(tmp_path)
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    assert "ERROR" not in proc.stdout


@pytest.mark.parametrize("values, message", [row[1:] for row in ROWS], ids=[row[0] for row in ROWS])
def test_bad_input_stops_the_run_with_a_message_naming_it(tmp_path, values, message):
    proc = run_deck(tmp_path, **values)
    assert_stopped_with(proc, message)
    assert message in (tmp_path / "log.liggghts").read_text(errors="replace")


@pytest.mark.parametrize("values, message", [row[1:] for row in STOCK_SET_ROWS], ids=[row[0] for row in STOCK_SET_ROWS])
def test_stock_set_rejects_shapes_before_the_addon(tmp_path, values, message):
    # error->one writes to the screen only, and MPI_Abort drops what stdio still buffers: line-buffer it.
    assert_stopped_with(run_deck(tmp_path, launcher=("stdbuf", "-oL"), **values), message)
