"""Add-on `model hertz/curvature ... surface superquadric/midway`: restart, MPI across a periodic boundary,
and the energy balance of an oblique undamped frictionless collision.

Decks: tests/decks/in.addon_restart, in.addon_periodic, in.addon_oblique. Every deck writes the final state with
write_dump at 17 significant digits; a "relative" difference is, per column (x, v, omega, quaternion, force),
max |a - b| over both bodies divided by max |a| over both bodies, and the maximum of that over the columns.
"""

import math

import numpy as np
import pandas as pd
import pytest

from conftest import DECKS

RESTART_DECK = DECKS / "in.addon_restart"
PERIODIC_DECK = DECKS / "in.addon_periodic"
OBLIQUE_DECK = DECKS / "in.addon_oblique"
ADDON = "model hertz/curvature tangential history surface superquadric/midway"
STOCK = "model hertz tangential history surface superquadric"
STOCK_HERTZ_ON_MIDWAY = "model hertz tangential history surface superquadric/midway"
DUMP_COLUMNS = ["id", "x", "y", "z", "vx", "vy", "vz", "wx", "wy", "wz", "q1", "q2", "q3", "q4", "fx", "fy", "fz"]


def read_dump(path):
    """write_dump custom output (9 header lines) as a DataFrame indexed by atom id."""
    frame = pd.read_csv(path, sep=r"\s+", skiprows=9, header=None, usecols=range(len(DUMP_COLUMNS)))
    frame.columns = DUMP_COLUMNS
    return frame.set_index("id").sort_index()


def relative_difference(a, b, columns=None):
    columns = columns or [c for c in a.columns]
    scale = a[columns].abs().max().replace(0.0, 1.0)
    return float(((a[columns] - b[columns]).abs().max() / scale).max())


def solver_summary(proc):
    return next(
        (line for line in proc.stdout.splitlines() if line.startswith("surface superquadric/midway, pairs")),
        "(no solver summary printed)",
    )


def read_trajectory(path):
    return pd.read_csv(path, sep=r"\s+", header=0)


# ---------------------------------------------------------------------------------------------------------------
# 1. Restart in mid-contact
# ---------------------------------------------------------------------------------------------------------------

STEPS, HALF = 400, 200  # the contact lasts from about step 10 to step 340: the restart is in mid-contact


def restart_runs(liggghts, tmp_path, tag, np_second=1, **variables):
    """A: `STEPS` steps without a break; B: HALF steps + write_restart, then read_restart + the rest in a second
    invocation; S: HALF steps, then the rest in the same invocation. Returns the final states (A, B, S) and
    the state at the restart step."""
    common = dict(steps=STEPS, half=HALF, **variables)
    liggghts(RESTART_DECK, stage=0, final=tmp_path / f"{tag}_A.dump", **common)
    liggghts(RESTART_DECK, stage=1, restart=tmp_path / f"{tag}.restart", final=tmp_path / f"{tag}_B1.dump", **common)
    second = liggghts(
        RESTART_DECK,
        np=np_second,
        stage=2,
        restart=tmp_path / f"{tag}.restart",
        final=tmp_path / f"{tag}_B.dump",
        **common,
    )
    assert "Resetting per-atom state of Fix contacthistory" in second.stdout, "the contact history is read back"
    if "superquadric/midway" in variables.get("contact_model", ADDON):
        # the midway warm start came back too: the second invocation never solves the pair cold
        assert " rejections, 0 cold solves" in second.stdout, solver_summary(second)
    liggghts(RESTART_DECK, stage=3, final=tmp_path / f"{tag}_S.dump", **common)
    return tuple(read_dump(tmp_path / f"{tag}_{k}.dump") for k in ("A", "B", "S", "B1"))


def assert_mid_contact(at_restart):
    force = np.hypot(at_restart.fx, at_restart.fy)
    assert (force > 1e-2).all(), f"the bodies touch at the restart step: |F| = {force.values}"


def test_restart_midway_undamped_frictional_contact_reproduces_uninterrupted_run(liggghts, tmp_path):
    # C_n = 0 (so no velocity-dependent force), mu = 0.5: the tangential spring (shear history) and the
    # midway warm start both have to come back from the restart file.
    a, b, s, at_restart = restart_runs(liggghts, tmp_path, "addon_cn0", Cn=0, mu=0.5)
    assert_mid_contact(at_restart)
    err = relative_difference(a, b)
    print(
        f"\nadd-on, C_n = 0, mu = 0.5: restart vs uninterrupted: max relative difference {err:.3e}; "
        f"split run vs uninterrupted {relative_difference(a, s):.3e}"
    )
    assert err < 1e-10  # measured: 0 (bit-identical)


def test_restart_of_an_older_history_layout_is_refused(liggghts, tmp_path):
    # tests/decks/pair_history_layout_v1.restart: stage 1 of in.addon_restart (the pair in contact at step 200)
    # written by the build whose pair history also carried the per-step curvature (R*, R_i, R_j and the
    # gradient, 35 surface values); the history now holds the warm start and the certificate only (22)
    proc = liggghts(RESTART_DECK, check=False, stage=2, restart=DECKS / "pair_history_layout_v1.restart")
    assert proc.returncode != 0
    assert "saved simulation state used different contact history model - can not restart" in proc.stdout


def test_restart_of_a_history_layout_with_as_many_values_is_refused_by_its_layout(liggghts, tmp_path):
    # tests/decks/pair_history_layout_v2.restart: the same stage 1, written by the build whose history had
    # today's 22 surface values but unversioned states (1 apart, 2 touching); stock's check, which compares
    # the number of values only, lets it through, and the surface model's layout check refuses it
    proc = liggghts(RESTART_DECK, check=False, stage=2, restart=DECKS / "pair_history_layout_v2.restart")
    assert proc.returncode != 0
    assert "different contact history model" not in proc.stdout
    assert "the contact history holds state 2, which is not of layout 3" in proc.stdout
    assert "written by another build of the add-on (one whose history had no layout number)" in proc.stdout


def test_restart_midway_second_half_on_two_ranks_reproduces_uninterrupted_run(liggghts, tmp_path):
    # The same, the second invocation on np 2 (processors * 1 1: the contact straddles the rank boundary
    # x = 0), which needs `communicate single vel yes` re-issued after read_restart.
    a, b, _, _ = restart_runs(liggghts, tmp_path, "addon_np2", np_second=2, Cn=0, mu=0.5)
    err = relative_difference(a, b)
    print(f"\nadd-on, restart read on np 2 vs uninterrupted np 1: max relative difference {err:.3e}")
    assert err < 1e-10  # measured: 0


def test_restart_midway_damped_contact_equals_a_split_run(liggghts, tmp_path):
    # With damping (C_n = 0.2) the restart reproduces exactly what `run N/2; run N/2` in one invocation gives:
    # everything the contact needs is in the restart file.
    a, b, s, at_restart = restart_runs(liggghts, tmp_path, "addon_cn02", Cn=0.2, mu=0.5)
    assert_mid_contact(at_restart)
    err = relative_difference(s, b)
    print(
        f"\nadd-on, C_n = 0.2: restart vs split run in one invocation: {err:.3e}; "
        f"restart vs uninterrupted: {relative_difference(a, b):.3e}"
    )
    assert err < 1e-10  # measured: 0 (bit-identical)


def test_restart_of_a_damped_contact_differs_without_restart_forces(liggghts, tmp_path):
    # LIGGGHTS's Verlet::setup re-evaluates the forces of the restart step with the full-step velocity v(n);
    # inside a run the force of step n used the half-step velocity v(n-1/2). The velocity-dependent damping
    # therefore differs on that one step (measured 7.8e-6 relative; a split run in one invocation is
    # bit-identical to the restart, stock surface superquadric gives 9.6e-6).
    a, b, s, _ = restart_runs(liggghts, tmp_path, "addon_cn02_plain", Cn=0.2, mu=0.5)
    err = relative_difference(a, b)
    print(f"\nadd-on, C_n = 0.2, no fix restart/forces: restart vs uninterrupted: {err:.3e}")
    assert 1e-7 < err < 1e-4
    assert relative_difference(s, b) == 0.0


def test_restart_midway_damped_contact_reproduces_uninterrupted_run(liggghts, tmp_path):
    # fix restart/forces stores the forces of every step (also in the restart file) and puts them back in
    # the setup of a run that starts at that step.
    a, b, s, at_restart = restart_runs(liggghts, tmp_path, "addon_cn02_exact", Cn=0.2, mu=0.5, exact_restart=1)
    assert_mid_contact(at_restart)
    err, split = relative_difference(a, b), relative_difference(a, s)
    print(f"\nadd-on, C_n = 0.2, fix restart/forces: restart vs uninterrupted {err:.3e}, split run {split:.3e}")
    assert err < 1e-10
    assert split < 1e-10


@pytest.mark.parametrize("model", [ADDON, STOCK])
def test_restart_midway_frictional_contact_across_a_periodic_boundary_reproduces_uninterrupted_run(
    liggghts, tmp_path, model
):
    # The same pair centred on the periodic boundary x = 0.05, so each body meets the other's periodic image:
    # its tangential spring has to come back from the restart file across the boundary as well.
    a, b, _, at_restart = restart_runs(
        liggghts,
        tmp_path,
        "periodic",
        contact_model=model,
        restitution_fix=1,
        Cn=0,
        mu=0.5,
        boundary_x="p",
        centre_x=0.05,
    )
    assert_mid_contact(at_restart)
    assert (at_restart.x.abs() > 0.045).all(), f"the bodies sit at the boundary: x = {at_restart.x.values}"
    err = relative_difference(a, b)
    print(f"\n{model}: restart across a periodic boundary vs uninterrupted: {err:.3e}")
    assert err < 1e-10


def test_restart_stock_superquadric_undamped_frictional_contact_for_comparison(liggghts, tmp_path):
    # Stock `surface superquadric` keeps its previous contact point (absolute coordinates) in the history and
    # re-solves it in the setup of the second run from there; its iteration is not converged to round-off,
    # so the restart agrees only to ~2e-11 (measured 2.08e-11, and the same for a split run).
    a, b, s, at_restart = restart_runs(
        liggghts, tmp_path, "stock_cn0", contact_model=STOCK, restitution_fix=1, Cn=0, mu=0.5
    )
    assert_mid_contact(at_restart)
    err = relative_difference(a, b)
    print(
        f"\nstock, e = 1, mu = 0.5: restart vs uninterrupted: {err:.3e}; restart vs split run "
        f"{relative_difference(s, b):.3e}"
    )
    assert relative_difference(s, b) < 1e-10
    assert err < 1e-10


# ---------------------------------------------------------------------------------------------------------------
# 2. MPI and a periodic x boundary
# ---------------------------------------------------------------------------------------------------------------

BOX = 0.1
PERIODIC_XC, INTERIOR_XC = 0.0518, 0.0018  # the same collision, shifted by half a box


def periodic_run(liggghts, tmp_path, xc, np_ranks, **variables):
    tag = f"xc{xc}_np{np_ranks}"
    proc = liggghts(
        PERIODIC_DECK, np=np_ranks, xc=xc, out=tmp_path / f"{tag}.txt", final=tmp_path / f"{tag}.dump", **variables
    )
    assert "0 failures" in proc.stdout
    return read_trajectory(tmp_path / f"{tag}.txt"), read_dump(tmp_path / f"{tag}.dump")


@pytest.mark.parametrize("where, xc", [("periodic", PERIODIC_XC), ("interior", INTERIOR_XC)])
def test_collision_on_one_and_two_ranks_is_identical(liggghts, tmp_path, where, xc):
    traj1, final1 = periodic_run(liggghts, tmp_path, xc, 1)
    traj2, final2 = periodic_run(liggghts, tmp_path, xc, 2)
    in_contact = (traj1.fx1 != 0).sum()
    assert in_contact > 200, "a long contact"
    assert len(traj1) == len(traj2)
    err_traj = relative_difference(traj1, traj2, [c for c in traj1.columns if c != "step"])
    err_final = relative_difference(final1, final2)
    print(
        f"\n{where} (xc = {xc}): np 1 vs np 2: trajectory {err_traj:.3e}, final state {err_final:.3e} "
        f"({in_contact} steps in contact)"
    )
    assert err_traj < 1e-10 and err_final < 1e-10  # measured: 0 and 0


@pytest.mark.parametrize("np_ranks", [1, 2])
def test_collision_across_periodic_boundary_equals_interior_collision(liggghts, tmp_path, np_ranks):
    traj_p, final_p = periodic_run(liggghts, tmp_path, PERIODIC_XC, np_ranks)
    traj_i, final_i = periodic_run(liggghts, tmp_path, INTERIOR_XC, np_ranks)
    # body 1 starts 0.2 mm inside x = +0.05 and crosses it during the contact (xu keeps the image)
    assert final_p.x[1] > BOX / 2 and final_i.x[1] > 0
    # positions: the periodic run sits half a box further in x, modulo the box
    shift = final_p.x - final_i.x - BOX / 2
    x_err = float(np.abs(shift - BOX * np.round(shift / BOX)).max() / final_i.x.abs().max())
    columns = [c for c in final_p.columns if c != "x"]
    err_final = max(relative_difference(final_i, final_p, columns), x_err)
    err_traj = relative_difference(traj_i, traj_p, [c for c in traj_i.columns if c != "step"])
    print(
        f"\nnp {np_ranks}: periodic-boundary vs interior collision: trajectory {err_traj:.3e}, "
        f"final state {err_final:.3e} (x: {x_err:.3e})"
    )
    assert err_traj < 1e-10 and err_final < 1e-10  # measured: 1.2e-12 (trajectory), round-off of the shift


# ---------------------------------------------------------------------------------------------------------------
# 3. Energy balance of LIGGGHTS's oblique tutorial pair, undamped and frictionless
# ---------------------------------------------------------------------------------------------------------------

A, C, ANGLE, V = 0.002, 0.004, 30.0, 0.5
PLAIN = ADDON + " energyConsistent off"
MODELS = {"stock": STOCK, "stock hertz + midway": STOCK_HERTZ_ON_MIDWAY, "add-on, plain force": PLAIN, "add-on": ADDON}
# Measured dE/E (translational + rotational) with this deck, each body at 0.5 m/s, 1 ms simulated:
#                    n = 2, dt 1e-5 / 1e-6 / 1e-7              n = 4
#   stock            -1.5415e-2 / -1.5401e-2 / -1.5401e-2      -8.171e-3 / -8.225e-3 / -8.224e-3
#   hertz + midway   -1.5415e-2 / -1.5401e-2 / -1.5401e-2      -8.171e-3 / -8.225e-3 / -8.225e-3
#   add-on, plain    -1.0903e-2 / -1.0965e-2 / -1.0965e-2      -1.1490e-2 / -1.1543e-2 / -1.1543e-2
#   add-on           +6.5e-5 / +1.4e-7                         +5.3e-5 / +1.3e-7
# The plain force (F_n along the midway normal at the contact point, energyConsistent off) loses energy
# whatever dt: it is not the gradient of a potential. The add-on's default applies minus the gradient of
# the Hertz potential U(delta, R*) (surface superquadric/midway energyConsistent on): the error is then
# time integration error, which falls with dt^2.
PLAIN_MEASURED = {(2, 1e-5): -1.0903e-2, (2, 1e-6): -1.0965e-2, (4, 1e-5): -1.1490e-2, (4, 1e-6): -1.1543e-2}


def support_half_height(n, angle_deg=ANGLE):
    """z extent of a body (a, a, c, blockiness n n) turned by angle about x: support function of the superellipse
    |y/a|^n + |z/c|^n = 1 in the direction (sin, cos)."""
    q = n / (n - 1.0)
    s, co = math.sin(math.radians(angle_deg)), math.cos(math.radians(angle_deg))
    return ((A * s) ** q + (C * co) ** q) ** (1.0 / q)


def energy_change(liggghts, tmp_path, model, n, dt):
    steps = int(round(1e-3 / dt))
    out = tmp_path / ("_".join(w.replace("/", "-") for w in model.split()[1::2]) + f"_n{n}_dt{dt:g}.txt")
    proc = liggghts(
        OBLIQUE_DECK,
        contact_model=model,
        n=n,
        dt=dt,
        steps=steps,
        every=steps,
        out=out,
        z0=support_half_height(n) + 1e-5,
        v=V,
    )
    lines = proc.stdout.splitlines()
    head = next(k for k, line in enumerate(lines) if line.split()[:3] == ["Step", "ke", "rke"])
    (s0, ke0, er0), (s1, ke1, er1) = [tuple(map(float, lines[head + k].split()[:3])) for k in (1, 2)]
    assert (s0, s1) == (0, steps) and er0 == 0
    last = read_trajectory(out).iloc[-1]
    assert last.fz1 == 0 and last.vz1 < 0 < last.vz2, "the bodies have separated"
    return (ke1 + er1) / (ke0 + er0) - 1.0, er1 / ke0


@pytest.mark.parametrize("n", [2, 4])
def test_oblique_undamped_frictionless_collision_energy_change_is_recorded(liggghts, tmp_path, n):
    table = {
        (name, dt): energy_change(liggghts, tmp_path, model, n, dt)
        for name, model in MODELS.items()
        for dt in (1e-5, 1e-6)
    }
    print(f"\nsigma = 2 spheroids, blockiness {n}, turned +-{ANGLE:g} deg, each at {V} m/s, e = 1, mu = 0:")
    print("  model                  dE/E (dt 1e-5)   dE/E (dt 1e-6)   E_rot/E_0 after")
    for name in MODELS:
        print(
            f"  {name:<22} {table[name, 1e-5][0]:+.5e}     {table[name, 1e-6][0]:+.5e}     {table[name, 1e-6][1]:.4f}"
        )
    for dt in (1e-5, 1e-6):
        plain, measured = table["add-on, plain force", dt][0], PLAIN_MEASURED[n, dt]
        assert plain == pytest.approx(measured, abs=2e-4), f"dE/E = {plain:.4e}, recorded {measured:.4e}"
        # stock hertz on the midway surface gives stock's number: the loss is the plain force's geometry
        assert table["stock hertz + midway", dt][0] == pytest.approx(table["stock", dt][0], abs=1e-5)
    # energy-consistent: below the 1e-3 target, and integration error only (falls with dt)
    assert abs(table["add-on", 1e-5][0]) < 2e-4
    assert abs(table["add-on", 1e-6][0]) < 1e-6
    assert abs(table["add-on", 1e-5][0] - table["add-on", 1e-6][0]) < 2e-4
