"""Command line: ``sqdrum-post <command> --help`` or ``python -m postprocess <command> --help``."""

from __future__ import annotations

import argparse
import sys
import warnings
from collections.abc import Sequence

from . import __version__, commands
from .lacey import GRIDS
from .mixing_rate import BOOTSTRAP_SAMPLES
from .velocity import DEPTH_THRESHOLDS


def positive_float(text: str) -> float:
    value = float(text)
    if not value > 0:
        raise argparse.ArgumentTypeError(f"must be positive, got {text}")
    return value


def positive_int(text: str) -> int:
    value = int(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be at least 1, got {text}")
    return value


def periodic_axes(text: str) -> str:
    """--periodic: distinct letters of xyz, or none."""
    if text == "none":
        return ""
    if not text or not set(text) <= set("xyz") or len(set(text)) != len(text):
        raise argparse.ArgumentTypeError(f"must be distinct letters of x, y, z, or none; got {text!r}")
    return text


def _period_bounds(text: str):
    """--period AXIS LO HI: the axis letter stays text, the bounds become numbers."""
    return text if text in ("x", "y", "z") else float(text)


def species_label(text: str):
    """Species values compare equal to the dump's numbers (types 2 3) or strings."""
    for convert in (int, float):
        try:
            return convert(text)
        except ValueError:
            pass
    return text


# -------------------------------------------------------------- option groups


def _species_options() -> argparse.ArgumentParser:
    parent = argparse.ArgumentParser(add_help=False)
    group = parent.add_argument_group("species")
    group.add_argument(
        "--species-column", default="type", help="per-atom column telling the species apart (default: type)"
    )
    group.add_argument(
        "--species",
        nargs=2,
        type=species_label,
        metavar=("A", "B"),
        help="the two species values, first species first (default: the two values present)",
    )
    group.add_argument(
        "--colour-map",
        metavar="CSV",
        help="CSV with columns id,species giving each atom's species (overrides the column)",
    )
    return parent


def _lacey_options() -> argparse.ArgumentParser:
    parent = argparse.ArgumentParser(add_help=False)
    group = parent.add_argument_group("Lacey grid")
    group.add_argument(
        "--cell",
        type=positive_float,
        metavar="SIZE",
        help="cell edge in m (default: 3 volume-equivalent particle diameters)",
    )
    group.add_argument("--axis", choices="xyz", default="z", help="drum axis (default: z)")
    group.add_argument(
        "--grid",
        choices=GRIDS,
        default="cross-section",
        help="cross-section: square cells in the plane perpendicular to the axis (default); 3d: cubic cells",
    )
    group.add_argument(
        "--min-per-cell",
        type=positive_int,
        default=1,
        metavar="N",
        help="cells with fewer particles are not counted (default: 1)",
    )
    return parent


# -------------------------------------------------------------------- parser


def build_parser(prog: str = "sqdrum-post") -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog=prog, description="Postprocessing of LIGGGHTS rotating-drum dumps.")
    parser.add_argument("--version", action="version", version=f"%(prog)s {__version__}")
    subparsers = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    species, lacey = _species_options(), _lacey_options()

    def command(name, handler, help_text, parents=()):
        sub = subparsers.add_parser(name, help=help_text, description=help_text, parents=list(parents))
        sub.set_defaults(handler=handler)
        return sub

    def dumps_argument(sub):
        sub.add_argument(
            "dumps",
            nargs="+",
            metavar="DUMP",
            help="dump files or quoted glob patterns (.vtk: dump custom/vtk; else dump custom text)",
        )

    sub = command(
        "lacey", commands.run_lacey, "Lacey mixing index per frame; prints '<step> <lacey>' lines.", (lacey, species)
    )
    dumps_argument(sub)
    sub.add_argument("--csv", metavar="OUT", help="also write columns step,lacey (and time with --dt)")
    sub.add_argument("--dt", type=positive_float, help="timestep size in s, adds a time column to --csv")

    sub = command("sensitivity", commands.run_sensitivity, "Lacey index against cell size.", (lacey, species))
    dumps_argument(sub)
    sub.add_argument("--cells", nargs="+", type=positive_float, required=True, metavar="SIZE", help="cell edges in m")

    sub = command(
        "mixing-rate",
        commands.run_mixing_rate,
        "Fit I(t) = I0 + (If - I0) erf(R_m t) to a Lacey CSV (the paper's I0 = 0, If = 1 unless "
        "told otherwise); prints R_m and its 95 percent confidence interval.",
    )
    sub.add_argument("csv", metavar="CSV", help="table with lacey and time (or step with --dt)")
    sub.add_argument("--dt", type=positive_float, help="timestep size in s (if the CSV has no time column)")
    sub.add_argument("--t0", type=float, default=0.0, help="time rotation starts, s (default: 0)")
    sub.add_argument(
        "--fix-i0",
        type=float,
        metavar="VALUE",
        help="hold I0 at VALUE (default: 0 as in the paper; with --fix-if alone, I0 is fitted)",
    )
    sub.add_argument(
        "--fix-if",
        type=float,
        metavar="VALUE",
        help="hold If at VALUE (default: 1 as in the paper; with --fix-i0 alone, If is fitted)",
    )
    sub.add_argument("--free", action="store_true", help="fit I0 and If too")
    sub.add_argument(
        "--window",
        type=positive_float,
        metavar="S",
        help="fit only 0 <= t - t0 <= S seconds (default: all frames after t0)",
    )
    sub.add_argument(
        "--bootstrap",
        type=int,
        default=BOOTSTRAP_SAMPLES,
        metavar="N",
        help=f"moving-block bootstrap samples for ci95_per_s (default: {BOOTSTRAP_SAMPLES}; "
        "0: Student-t interval of independent residuals)",
    )
    sub.add_argument(
        "--block-frames",
        type=positive_int,
        metavar="B",
        help="bootstrap block length in frames (default: Carlstein's AR(1) rule)",
    )

    sub = command(
        "repose",
        commands.run_repose,
        "Dynamic angle of repose per frame (free-surface slope of the bed) "
        "and its mean with a Student-t 95 percent interval.",
    )
    dumps_argument(sub)
    sub.add_argument(
        "--axis",
        choices="xyz",
        default="z",
        help="drum axis; gravity along minus the second in-plane axis (default: z, gravity -y)",
    )
    sub.add_argument(
        "--bin-width",
        type=positive_float,
        metavar="W",
        help="surface bin width in m (default: one volume-equivalent diameter)",
    )
    sub.add_argument(
        "--chord-fraction",
        type=positive_float,
        default=0.6,
        help="central fraction of the bed's width that is fitted (default: 0.6)",
    )
    sub.add_argument("--dt", type=positive_float, help="timestep size in s (adds time = step*dt - t0)")
    sub.add_argument("--t0", type=float, default=0.0, help="time rotation starts, s (default: 0)")
    sub.add_argument("--after", type=float, metavar="T", help="average only frames with time >= T (needs --dt)")
    sub.add_argument("--csv", metavar="OUT", help="also write the per-frame table")

    sub = command("energy", commands.run_energy, "Translational and rotational kinetic energy per frame.")
    dumps_argument(sub)
    sub.add_argument("--dt", type=positive_float, help="timestep size in s (adds time = step*dt - t0)")
    sub.add_argument("--t0", type=float, default=0.0, help="time rotation starts, s (default: 0)")
    sub.add_argument(
        "--window",
        nargs=2,
        type=float,
        metavar=("START", "END"),
        help="also print the mean over START <= time <= END (the paper uses 3 10)",
    )
    sub.add_argument(
        "--steady-window",
        action="store_true",
        help="also print the mean over the paper's 3-10 s, or min(3 s, T/2) to T for a run of T < 10 s (needs --dt)",
    )
    sub.add_argument("--csv", metavar="OUT")
    sub.add_argument("--plot", metavar="PNG")

    sub = command("velocity", commands.run_velocity, "Time-averaged cross-section velocity field and layer areas.")
    dumps_argument(sub)
    sub.add_argument(
        "--rpm", type=float, required=True, help="drum speed, rev/min; sign = direction (right-hand rule about +axis)"
    )
    sub.add_argument("--radius", type=positive_float, required=True, help="drum inner radius, m")
    sub.add_argument("--axis", choices="xyz", default="z", help="drum axis (default: z)")
    sub.add_argument(
        "--centre",
        nargs=2,
        type=float,
        default=(0.0, 0.0),
        metavar=("P", "Q"),
        help="axis position in the plane coordinates (default: 0 0)",
    )
    sub.add_argument("--cell", type=positive_float, help="cell edge in m (default: 3 particle diameters)")
    sub.add_argument(
        "--wall-tolerance",
        type=positive_float,
        default=0.2,
        help="|u - u_solid_body| <= this x wall speed counts as the flowing layer, carried by the wall (default: 0.2)",
    )
    sub.add_argument(
        "--static-fraction",
        type=positive_float,
        default=0.1,
        help="|u| < this x wall speed counts as the static layer (default: 0.1)",
    )
    sub.add_argument(
        "--dt",
        type=positive_float,
        help="timestep size in s: average only the steady frames, 3-10 s of rotation or "
        "min(3 s, T/2) to T for a shorter run (default: all frames)",
    )
    sub.add_argument("--t0", type=float, default=0.0, help="time rotation starts, s (default: 0)")
    sub.add_argument(
        "--steady-after",
        type=float,
        metavar="T",
        help="average the frames from T s of rotation to the end instead (needs --dt)",
    )
    sub.add_argument(
        "--depth-thresholds",
        nargs="+",
        type=positive_float,
        default=DEPTH_THRESHOLDS,
        metavar="F",
        help="sliding-layer depth where the deviation from solid-body rotation "
        "falls to F x wall speed (default: 0.05 0.1 0.2)",
    )
    sub.add_argument("--csv", metavar="OUT", help="per-cell table")
    sub.add_argument("--plot", metavar="PNG", help="quiver plot with layers")

    sub = command(
        "packing",
        commands.run_packing,
        "Solid volume fraction in a box control volume, or C0 of a settled drum bed (--drum-radius).",
    )
    dumps_argument(sub)
    where = sub.add_mutually_exclusive_group(required=True)
    where.add_argument("--box", nargs=6, type=float, metavar=("XLO", "XHI", "YLO", "YHI", "ZLO", "ZHI"))
    where.add_argument(
        "--drum-radius",
        type=positive_float,
        metavar="R",
        help="C0: a box inside the settled bed of a drum of radius R, periodic along --axis",
    )
    sub.add_argument(
        "--periodic",
        type=periodic_axes,
        metavar="AXES",
        help="periodic axes of the box, e.g. xy, or none (default: those the dump's box bounds mark pp; for a "
        "dump without boundary flags none, or the drum axis for --drum-radius); periods from the dump's box "
        "bounds or --period",
    )
    sub.add_argument(
        "--period",
        nargs=3,
        action="append",
        type=_period_bounds,
        metavar=("AXIS", "LO", "HI"),
        help="bounds of a periodic axis (for dumps without box bounds); repeatable",
    )
    sub.add_argument("--axis", choices="xyz", default="z", help="drum axis for --drum-radius (default: z)")
    sub.add_argument(
        "--centre",
        nargs=2,
        type=float,
        default=(0.0, 0.0),
        metavar=("P", "Q"),
        help="drum axis position in the plane coordinates (default: 0 0)",
    )
    sub.add_argument(
        "--margin",
        type=positive_float,
        metavar="M",
        help="distance of the C0 box from the wall and the bed top, m (default: one volume-equivalent diameter)",
    )
    sub.add_argument(
        "--samples-log2",
        type=positive_int,
        default=14,
        help="2**N quasi-random points per particle cut by the box (default: 14)",
    )
    sub.add_argument("--seed", type=int, default=0)
    sub.add_argument("--csv", metavar="OUT")

    sub = command(
        "plot-parameter",
        commands.run_plot_parameter,
        "Plot a column against a parameter from a table (e.g. mixing rate vs rpm, packing vs sigma).",
    )
    sub.add_argument("table", metavar="CSV")
    sub.add_argument("--x", required=True, help="parameter column, e.g. rpm, fill, sigma")
    sub.add_argument("--y", required=True, help="value column, e.g. mixing_rate_per_s, packing")
    sub.add_argument("--lower", help="column with the lower error bound")
    sub.add_argument("--upper", help="column with the upper error bound")
    sub.add_argument("--group", help="one line per value of this column (e.g. model)")
    sub.add_argument("--out", required=True, metavar="PNG")

    sub = command(
        "paraview",
        commands.run_paraview,
        "ParaView collection: every frame as VTK XML PolyData (.vtp, with a superquadric_axes tensor for "
        "ParaView's Tensor Glyph, docs/paraview.md) and a .pvd listing them at time = step * dt.",
    )
    dumps_argument(sub)
    sub.add_argument("-o", "--out", required=True, metavar="PVD", help="the collection, e.g. run.pvd (frames in run/)")
    sub.add_argument(
        "--dt", type=positive_float, help="timestep size in s (default: the dt of run_info.json beside the dumps)"
    )

    sub = command(
        "demo-report",
        commands.run_demo_report,
        "Write lacey.csv, lacey.png, snapshots.png, energy.png, summary.json for one run. "
        "Dumps need id, the species column, x y z, vx vy vz, omegax omegay omegaz, mass and "
        "shapex/y/z + quat1..4 (or radius for spheres).",
        (lacey, species),
    )
    sub.add_argument("--dumps", nargs="+", required=True, metavar="GLOB", help="dump files or quoted glob")
    sub.add_argument("--out", required=True, help="output directory")
    sub.add_argument(
        "--run-info",
        metavar="JSON",
        help="the run's run_info.json (default: the one beside the dumps); it gives what the options below "
        "leave out: rpm, sigma, model, dt and the drum radius (D / 2)",
    )
    sub.add_argument("--rpm", type=float, help="drum speed, rev/min (default: the run's)")
    sub.add_argument("--sigma", type=float, help="particle aspect ratio c/a (default: the run's)")
    sub.add_argument("--model", help="label of the particle model (default: the run's)")
    sub.add_argument("--wall-time", type=float, required=True, metavar="T", help="wall-clock time of the simulation, s")
    sub.add_argument("--t0", type=float, required=True, help="time rotation starts, s")
    sub.add_argument("--dt", type=positive_float, help="timestep size, s (default: the run's)")
    sub.add_argument(
        "--drum-radius",
        type=positive_float,
        metavar="R",
        help="drum inner radius, m: adds C0 of the first frame, the wall-slip ratio and the "
        "sliding layer to summary.json (default: D / 2 of the run's)",
    )
    sub.add_argument(
        "--fit-window",
        type=positive_float,
        metavar="S",
        help="fit the mixing rate over 0-S s of rotation (default: all frames)",
    )
    sub.add_argument(
        "--bootstrap",
        type=int,
        default=BOOTSTRAP_SAMPLES,
        metavar="N",
        help=f"moving-block bootstrap samples of the R_m interval (default: {BOOTSTRAP_SAMPLES})",
    )
    return parser


def main(argv: Sequence[str] | None = None, prog: str = "sqdrum-post") -> int:
    """Run one command (``argv``, default the process's arguments); 0 on success, 2 after a usage error."""
    parser = build_parser(prog)
    args = parser.parse_args(argv)
    try:
        with warnings.catch_warnings():  # an analysis's warning: one line on stderr, without a source line
            warnings.simplefilter("always")
            warnings.showwarning = lambda message, *_: print(f"warning: {message}", file=sys.stderr)
            args.handler(args)
    except (ValueError, OSError) as err:
        # Bad input files or values (readers.DumpError and the analyses' ValueError):
        # one line naming them and the usage-error status, no traceback.
        parser.exit(2, f"error: {err}\n")
    return 0
