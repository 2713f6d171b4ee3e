"""Largest stable timestep against the Rayleigh time, the add-on against stock.

    .venv/bin/python tests/bench/timestep_stability.py            # or: make bench-timestep
        [--fractions 0.02 0.05 ...] [--bed-fractions 0.2 0.3 ...] [--skip-bed] [--out docs/bench] [--quick]

1. Collisions (tests/decks/in.addon_oblique): two equal-volume bodies (r_eq = 2 mm, E = 10 MPa,
   2500 kg/m3), undamped and frictionless, meet at 0.5 m/s each, head-on (axes along the line of
   centres) or oblique (turned by +-30 deg and offset sideways by r_eq). The relative change of the
   total kinetic energy after the collision is measured at dt = f x t_Rayleigh.
2. Settling bed (inputs/in.packing): N particles poured onto a floor from up to `--bed-height`,
   with the decks' damping and friction, at dt_fraction = f. A run has blown up when LIGGGHTS
   stops with an error, a thermo value is NaN, atoms are lost, or the kinetic energy exceeds what
   falling the whole box height could give.

Writes timestep_stability.csv and timestep_stability.png to --out and prints the largest f
that meets each criterion. A script that prints numbers, not a test.
"""

from __future__ import annotations

import argparse
import math
import os
import re
import subprocess
import sys
import tempfile
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

REPO = Path(__file__).resolve().parents[2]
LIGGGHTS = Path(os.environ.get("LIGGGHTS_BIN", REPO / "build" / "liggghts"))
from mk import spec  # noqa: E402
from postprocess.progress import read_progress  # noqa: E402

COLLISION_DECK = REPO / "tests" / "decks" / "in.addon_oblique"
BED_DECK = REPO / "inputs" / "in.packing"

# The collision deck's own settings are the `contact_model` string; these match inputs/lib/model_*.in
# (friction is off in the deck, so the tangential and rolling laws do not matter there).
COLLISION_MODELS = {
    "addon": "model hertz/curvature tangential history surface superquadric/midway curvatureCapFactor 10",
    "stock": "model hertz tangential history surface superquadric curvatureLimitFactor 10 meanCurvature yes",
}
SHAPES = {  # name: (sigma = c/a, blockiness n)
    "sphere-like": (1.0, 2.0),
    "spheroid": (2.0, 2.0),
    "blocky": (1.0, 4.0),
}
R_EQ = 0.002
SPEED = 0.5  # each body, m/s
COLLISION_MATERIAL = dict(E=1e7, nu=0.3, density=2500.0)  # hard-coded in in.addon_oblique
BED_MATERIAL = dict(E=1e7, nu=0.3, density=1150.0)  # in.packing's defaults
OBLIQUE_ANGLE = 30.0  # deg, each body turned the opposite way about x
ENERGY_TOLERANCES = (1e-3, 1e-2)
THERMO_LINES = 100  # thermo lines per bed run

ENERGY_ROW = re.compile(r"^\s*(\d+)\s+(\S+)\s+(\S+)\s*$", re.M)
SOLVER_SUMMARY = re.compile(
    r"surface superquadric/midway.*?(\d+) line-searched and (\d+) bisection fallbacks, (\d+) failures"
)
INSERTED = re.compile(r"fill: inserted (\d+) of (\d+)")


def semi_axes(sigma: float) -> tuple[float, float]:
    """Equal-volume spheroid semi-axes a = b, c, as inputs/lib/shape.in."""
    a = R_EQ * sigma ** (-1.0 / 3.0)
    return a, sigma * a


def rayleigh_time(sigma: float, E: float, nu: float, density: float) -> float:
    """The decks' Rayleigh time (mk.spec, the formula of inputs/lib/shape.in) at this bench's r_eq."""
    return spec.rayleigh_time(R_EQ, sigma, E, nu, density)


def bounding_radius(sigma: float, n: float) -> float:
    """Largest centre-to-surface distance; for n > 2 it lies on the diagonal (x = y = z scaled)."""
    a, c = semi_axes(sigma)
    if n <= 2.0:
        return max(a, c)
    # the point (t a, t a, t c) with 2 t^n + t^n = 1 (n1 = n2 = n)
    t = 3.0 ** (-1.0 / n)
    return t * math.sqrt(2 * a * a + c * c)


def run_liggghts(deck: Path, variables: dict, workdir: str) -> subprocess.CompletedProcess:
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    cmd = ["mpirun", "-np", "1", str(LIGGGHTS), "-in", str(deck), "-log", str(Path(workdir) / "log.liggghts")]
    for name, value in variables.items():
        cmd += ["-var", name, str(value)]
    return subprocess.run(cmd, capture_output=True, text=True, errors="replace", env=env, cwd=workdir, timeout=900)


def add_solver_counts(row: dict, stdout: str) -> None:
    """The add-on reports its fallbacks and failed solves at exit; stock has no such counts."""
    match = SOLVER_SUMMARY.search(stdout)
    if match:
        row["fallbacks"] = int(match.group(1)) + int(match.group(2))
        row["failures"] = int(match.group(3))


def collision(method: str, shape: str, kind: str, fraction: float) -> dict:
    sigma, n = SHAPES[shape]
    a, c = semi_axes(sigma)
    t_rayleigh = rayleigh_time(sigma, **COLLISION_MATERIAL)
    dt = fraction * t_rayleigh
    z0 = bounding_radius(sigma, n) + 0.25 * a  # a gap of at least a/2
    steps = math.ceil(2.0 * z0 / SPEED / dt)  # each body travels 2 z0: long past the contact
    oblique = kind == "oblique"
    row = dict(
        test="collision",
        method=method,
        shape=shape,
        sigma=sigma,
        n=n,
        kind=kind,
        dt_fraction=fraction,
        dt=dt,
        t_rayleigh=t_rayleigh,
        steps=steps,
    )
    with tempfile.TemporaryDirectory() as work:
        proc = run_liggghts(
            COLLISION_DECK,
            dict(
                contact_model=COLLISION_MODELS[method],
                a=a,
                c=c,
                n=n,
                z0=z0,
                v=SPEED,
                dt=dt,
                steps=steps,
                angle=OBLIQUE_ANGLE if oblique else 0.0,
                offset=R_EQ if oblique else 0.0,
                every=steps,
                out="trajectory.txt",
            ),
            work,
        )
        trajectory = Path(work, "trajectory.txt").read_text().split("\n") if proc.returncode == 0 else []
    energies = ENERGY_ROW.findall(proc.stdout[proc.stdout.find("Step") :])
    if proc.returncode != 0 or len(energies) < 2:
        row.update(status="error", energy_error=np.nan)
        return row
    ke0 = float(energies[0][1]) + float(energies[0][2])
    ke1 = float(energies[-1][1]) + float(energies[-1][2])
    final_force = float(trajectory[-2].split()[-1]) if len(trajectory) > 2 else np.nan
    row.update(energy_error=ke1 / ke0 - 1.0, status="ok" if final_force == 0.0 else "still in contact at the end")
    add_solver_counts(row, proc.stdout)
    return row


def settling_bed(
    method: str, shape: str, fraction: float, n_particles: int, height: float, fill_time: float, settle_time: float
) -> dict:
    sigma, n = SHAPES[shape]
    t_rayleigh = rayleigh_time(sigma, **BED_MATERIAL)
    steps = (fill_time + settle_time) / (fraction * t_rayleigh)
    row = dict(
        test="bed",
        method=method,
        shape=shape,
        sigma=sigma,
        n=n,
        kind="settling",
        dt_fraction=fraction,
        dt=fraction * t_rayleigh,
        t_rayleigh=t_rayleigh,
        steps=math.ceil(steps),
    )
    with tempfile.TemporaryDirectory() as work:
        proc = run_liggghts(
            BED_DECK,
            dict(
                model=method,
                sigma=sigma,
                n=n,
                N=n_particles,
                H=height,
                root=REPO,
                out=work,
                fill_time=fill_time,
                settle_time=settle_time,
                dt_fraction=fraction,
                thermo_every=max(1, int(steps / THERMO_LINES)),
            ),
            work,
        )
    values = read_progress(proc.stdout)[["atoms", "ke_trans", "ke_rot"]].to_numpy(dtype=float)
    inserted = INSERTED.search(proc.stdout)
    row["inserted"] = int(inserted.group(1)) if inserted else np.nan
    particle_mass = BED_MATERIAL["density"] * 4.0 / 3.0 * math.pi * R_EQ**3
    # n > 2 bodies are heavier than the equal-volume spheroid: 2x covers n = 4 (a cube is 1.9x)
    energy_bound = 2.0 * n_particles * particle_mass * 9.81 * height
    kinetic = values[:, 1] + values[:, 2] if len(values) else np.array([np.nan])
    row["max_ke_over_bound"] = float(np.max(kinetic)) / energy_bound if len(values) else np.nan
    row["final_ke_per_particle"] = float(kinetic[-1]) / max(values[-1, 0], 1) if len(values) else np.nan
    if proc.returncode != 0 or not len(values):
        reason = next((line for line in proc.stdout.splitlines() if "ERROR" in line), f"exit {proc.returncode}")
        row["status"] = f"crashed: {reason.strip()[:120]}"
    elif np.isnan(values).any():
        row["status"] = "NaN"
    elif values[-1, 0] < values[:, 0].max():
        row["status"] = f"lost {int(values[:, 0].max() - values[-1, 0])} atoms"
    elif row["max_ke_over_bound"] > 1.0:
        row["status"] = "kinetic energy above the free-fall bound"
    else:
        row["status"] = "ok"
    add_solver_counts(row, proc.stdout)
    return row


def largest_passing(fractions: pd.Series, passes: pd.Series) -> float:
    """The largest fraction up to which every smaller one passes too (NaN if the smallest fails)."""
    largest = np.nan
    for fraction, ok in sorted(zip(fractions, passes, strict=True)):
        if not ok:
            break
        largest = fraction
    return largest


def summarise(table: pd.DataFrame) -> pd.DataFrame:
    rows = []
    for (test, method, shape, kind), group in table.groupby(["test", "method", "shape", "kind"], sort=False):
        group = group.sort_values("dt_fraction")
        row = dict(test=test, method=method, shape=shape, kind=kind)
        if test == "collision":
            error = group["energy_error"]
            # the error at the smallest dt is the model's own (geometry), the rest is time integration
            converged = error.iloc[0]
            row["error_at_smallest_dt"] = converged
            for tolerance in ENERGY_TOLERANCES:
                row[f"largest_f_error_le_{tolerance:g}"] = largest_passing(
                    group["dt_fraction"], error.abs() <= tolerance
                )
            row["largest_f_drift_le_1e-3"] = largest_passing(group["dt_fraction"], (error - converged).abs() <= 1e-3)
        else:
            row["largest_f_stable"] = largest_passing(group["dt_fraction"], group["status"] == "ok")
            failed = group[group["status"] != "ok"]
            row["first_failure"] = (
                f"f = {failed['dt_fraction'].iloc[0]:g}: {failed['status'].iloc[0]}" if len(failed) else "none"
            )
        rows.append(row)
    return pd.DataFrame(rows)


def plot(table: pd.DataFrame, path: Path) -> None:
    fig, (left, right) = plt.subplots(1, 2, figsize=(12, 4.8))
    collisions = table[table.test == "collision"]
    colours = dict(zip(SHAPES, ("tab:blue", "tab:orange", "tab:green"), strict=True))
    for (method, shape, kind), group in collisions.groupby(["method", "shape", "kind"]):
        left.loglog(
            group.dt_fraction,
            group.energy_error.abs().clip(lower=1e-12),
            color=colours[shape],
            ls="-" if method == "addon" else "--",
            marker="o" if kind == "head-on" else "s",
            ms=3,
            label=f"{method}, {shape}, {kind}",
        )
    for tolerance in ENERGY_TOLERANCES:
        left.axhline(tolerance, color="grey", lw=0.7, ls=":")
    left.set(
        xlabel="dt / t_Rayleigh",
        ylabel="|Δ kinetic energy| / E (undamped, frictionless)",
        title="Two-body collision: energy error",
    )
    left.legend(fontsize=6, ncol=2)
    beds = table[table.test == "bed"]
    labels = []
    for row_index, ((method, shape), group) in enumerate(beds.groupby(["method", "shape"])):
        ok = group.status == "ok"
        right.scatter(group.dt_fraction[ok], [row_index] * ok.sum(), marker="o", color="tab:green")
        right.scatter(group.dt_fraction[~ok], [row_index] * (~ok).sum(), marker="x", color="tab:red")
        labels.append(f"{method}, {shape}")
    right.set_xscale("log")
    right.set_yticks(range(len(labels)), labels)
    right.set(xlabel="dt / t_Rayleigh", title="Settling bed: o stable, x blown up")
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument(
        "--fractions",
        type=float,
        nargs="+",
        default=[0.02, 0.03, 0.05, 0.07, 0.1, 0.15, 0.2, 0.3, 0.5, 0.7, 1.0, 1.4, 2.0],
        help="collision dt / t_R",
    )
    parser.add_argument("--bed-fractions", type=float, nargs="+", default=[0.2, 0.35, 0.5, 0.7, 1.0, 1.4, 2.0])
    parser.add_argument("--methods", nargs="+", default=["addon", "stock"])
    parser.add_argument("--shapes", nargs="+", default=list(SHAPES), choices=list(SHAPES))
    parser.add_argument("--bed-N", type=int, default=200)
    parser.add_argument("--bed-height", type=float, default=0.1, help="box height (m); particles enter its upper half")
    parser.add_argument("--bed-fill", type=float, default=0.3, help="fill time (s)")
    parser.add_argument("--bed-settle", type=float, default=0.05, help="settle time (s)")
    parser.add_argument("--skip-bed", action="store_true")
    parser.add_argument("--out", type=Path, default=REPO / "docs" / "bench")
    parser.add_argument(
        "--quick",
        action="store_true",
        help="smoke size: sphere-like collisions at two steps, no bed, output under build/bench/",
    )
    args = parser.parse_args()
    if args.quick:
        args.fractions, args.shapes, args.skip_bed = [0.05, 0.5], ["sphere-like"], True
        args.out = REPO / "build" / "bench" / "timestep_quick"
    if not LIGGGHTS.exists():
        sys.exit(f"{LIGGGHTS} is missing: run `make liggghts` first")

    rows = []
    for method in args.methods:
        for shape in args.shapes:
            for kind in ("head-on", "oblique"):
                for fraction in args.fractions:
                    rows.append(collision(method, shape, kind, fraction))
                print(
                    f"collision {method:5s} {shape:11s} {kind:8s}: energy error "
                    + " ".join(f"{r['energy_error']:+.1e}" for r in rows[-len(args.fractions) :]),
                    flush=True,
                )
    if not args.skip_bed:
        # stock atom_style sphere as the reference where it applies (sigma 1, n 2)
        bed_methods = args.methods + (["sphere"] if "sphere-like" in args.shapes else [])
        for method in bed_methods:
            for shape in ["sphere-like"] if method == "sphere" else args.shapes:
                for fraction in sorted(args.bed_fractions):
                    row = settling_bed(
                        method, shape, fraction, args.bed_N, args.bed_height, args.bed_fill, args.bed_settle
                    )
                    rows.append(row)
                    print(
                        f"bed {method:6s} {shape:11s} f {fraction:4.2f}: {row['status']} "
                        f"(max KE / bound {row['max_ke_over_bound']:.2g})",
                        flush=True,
                    )
                    if row["status"] != "ok":
                        break  # larger steps only blow up sooner; the scan stops here

    table = pd.DataFrame(rows)
    args.out.mkdir(parents=True, exist_ok=True)
    table.to_csv(args.out / "timestep_stability.csv", index=False)
    plot(table, args.out / "timestep_stability.png")
    summary = summarise(table)
    print(f"\nlargest dt / t_Rayleigh (CSV and PNG in {args.out}):")
    with pd.option_context("display.width", 220, "display.max_columns", 20, "display.max_colwidth", 90):
        for _, part in summary.groupby("test", sort=False):
            print(part.dropna(axis=1, how="all").to_string(index=False, float_format=lambda x: f"{x:.3g}"), "\n")


if __name__ == "__main__":
    main()
