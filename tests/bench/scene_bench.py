"""Time per particle-step of whole scenes, stock against the add-on, measured side by side.

    .venv/bin/python tests/bench/scene_bench.py [--scene packing|drum] [--np 1 2] [--sigma 0.5 1 1.5 3]
                                                [--N 1000] [--n 2 2.001] [--drum-wall mesh primitive] [--repeats 1]
                                                [--csv docs/bench/scene_bench_<scene>.csv]
    .venv/bin/python tests/bench/scene_bench.py --plot-only --csv docs/bench/scene_bench_<scene>.csv

Scenes (the timed stage is the last `run`; LIGGGHTS's own "Loop time" line and its Pair / Neigh /
Comm / Other breakdown):
- packing: inputs/in.packing, pour N spheroids into a box periodic sideways and settle them on a
  floor, with short fill and settle times; the settle stage is timed. The box width grows as
  sqrt(N / 1000) from 3 cm, so the bed is as deep at any N.
- drum: inputs/in.drum_periodic in the D = 100 mm, L = 20 mm periodic slice (meshes/
  drum_D100_L20_shell.stl), E = 10 MPa so that the preparation stays short. Per model, sigma and
  binary a bed is filled and settled once (untimed, cached under build/bench/scene_drum/); each timed
  run restarts from it and rotates the drum for --rotate seconds at 30 rpm, in one `run`. Add-on
  drum rows also give the exact solves, pre-screen rejections and culled pairs per particle-step from
  the solver summary (np 1: at np > 1 a pair across two ranks may count on both).
Models: `sphere` (stock atom_style sphere, sigma 1 only), `sphere_addon` (the add-on's laws on
atom_style sphere, sigma 1 only: with `addon` at sigma 1.5, the ellipsoid-over-sphere ratio),
`stock` (stock superquadric) and `addon`.
`--baseline PATH` adds add-on runs with another LIGGGHTS build, labelled e.g. `addon baseline`.
`--n 2 2.001` adds runs of the superquadric models with blockiness 2.001, labelled e.g. `addon n2.001`:
a negligible change of shape that takes the add-on off its sphere and ellipsoid paths, so the
ratio to `addon` is what those fast paths save. `--drum-wall mesh primitive` likewise adds drum runs
against the analytic cylinder (`drum_wall primitive`), labelled e.g. `addon primitive`.
`--grids "* 1 1"` adds drum runs at np > 1 on another processor grid of the rotation than the deck's
(`rotate_procs`, default 1 1 *: slabs along the axis), labelled e.g. `addon grid *x1x1`.
The runs of one repeat are interleaved, so that a slow spell on this shared machine hits all
models alike; ratios are taken per repeat and their median printed, with the targets of the
tracker issue. The chart (the CSV's name with .png) shows the cost per particle-step of every run,
split into Pair and the rest. A script that prints numbers, not a test.
"""

from __future__ import annotations

import argparse
import functools
import hashlib
import os
import re
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

import pandas as pd

REPO = Path(__file__).resolve().parents[2]
LIGGGHTS = Path(os.environ.get("LIGGGHTS_BIN", REPO / "build" / "liggghts"))
DRUM_CACHE = REPO / "build" / "bench" / "scene_drum"
LOOP = re.compile(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms")
SECTION = re.compile(r"^(Pair|Neigh|Comm|Outpt|Other|Modify)\s+time \(%\) = ([0-9.eE+-]+)", re.M)
# The add-on's solver summary at exit (superquadric_midway_run_checks.h), over the whole invocation
PAIR_SUMMARY = re.compile(
    r"surface superquadric/midway, pairs \(sum over \d+ ranks\): (\d+) closed-form sphere solves, (\d+) pre-screen "
    r"rejections, (\d+) cold solves .*?, (\d+) warm solves .*?, (\d+) culled pairs"
)
DRUM = dict(D=0.1, L=0.02, mesh=REPO / "meshes" / "drum_D100_L20_shell.stl", E=1e7, rpm=30)
# Targets of the tracker issue "Speed against accuracy, stability where methods fail, add-on against stock".
TARGET_SPHERE_RATIO = 1.2  # add-on sigma 1 / stock atom_style sphere, at most
TARGET_ELLIPSOID_RATIO = 0.5  # add-on / stock superquadric at sigma != 1, at most
TARGET_SPEEDUP = 1.9  # np 1 -> np 2, at least, at 10,000 particles
TARGET_ELLIPSOID_OVER_SPHERE = 3.0  # add-on sigma 1.5 / sphere_addon (the same laws on atom_style sphere), at most
SPHERE_MODELS = ("sphere", "sphere_addon")  # atom_style sphere: sigma 1 and n 2 only
SPEEDUP_TARGET_N = 10000


def run_deck(deck: str, variables: dict, np_: int, cwd: str, binary: Path = LIGGGHTS) -> str:
    """Run inputs/<deck> on np_ ranks; exit with LIGGGHTS's output if it fails, else return stdout."""
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    cmd = [
        "mpirun",
        "-np",
        str(np_),
        str(binary),
        "-in",
        str(REPO / "inputs" / deck),
        "-log",
        str(Path(cwd) / "log.liggghts"),
    ]
    for name, value in dict(root=REPO, thermo_every=100000, **variables).items():
        cmd += ["-var", name, str(value)]
    proc = subprocess.run(cmd, capture_output=True, text=True, errors="replace", env=env, cwd=cwd, timeout=7200)
    if proc.returncode != 0:
        sys.exit(f"{deck} {variables} np {np_} failed:\n{proc.stdout[-2000:]}\n{proc.stderr[-2000:]}")
    return proc.stdout


def prepared_drum(model: str, sigma: float, n: float, wall: str, args, binary: Path = LIGGGHTS) -> Path:
    """The directory holding a settled drum bed for this model, sigma, n, wall and build (filled once, then
    reused; a restart file holds the contact history in its build's layout, so each binary, named by its
    content, has its own)."""
    out = DRUM_CACHE / (
        f"{model}_sigma{sigma:g}_N{args.N}_dt{args.dt_fraction:g}"
        + (f"_n{n:g}" if n != 2 else "")
        + (f"_{wall}" if wall != "mesh" else "")
        + f"_{binary_id(binary)}"
    )
    if not (out / "settled.restart").exists():
        out.mkdir(parents=True, exist_ok=True)
        print(f"  preparing the drum bed {out.name} (untimed)", flush=True)
        # fill, then settle for exactly --settle seconds (not on until at rest), and stop with the bed
        run_deck(
            "in.drum_periodic",
            dict(
                DRUM,
                model=model,
                sigma=sigma,
                n=n,
                drum_wall=wall,
                N=args.N,
                out=out,
                dt_fraction=args.dt_fraction,
                fill_time=args.fill,
                settle_time=args.settle,
                settle_max_time=args.settle,
                stop_after="settle",
            ),
            1,
            str(out),
            binary,
        )
    return out


@functools.cache
def binary_id(binary: Path) -> str:
    """The first 12 hex digits of the binary's SHA-256."""
    return hashlib.sha256(binary.read_bytes()).hexdigest()[:12]


def rotation_variables(
    model: str, sigma: float, n: float, wall: str, bed: Path, out: str, args, grid: str | None = None
) -> dict:
    """The deck variables of the timed stage: --rotate seconds of rotation from the settled bed in `bed`,
    writing to `out`, on processor grid `grid` (None: the deck's); the rotation is one dump interval long,
    so its only dumps are its ends."""
    return dict(
        DRUM,
        **({"rotate_procs": grid} if grid else {}),
        model=model,
        sigma=sigma,
        n=n,
        N=args.N,
        drum_wall=wall,
        start="rotate",
        bed=bed,
        out=out,
        dt_fraction=args.dt_fraction,
        revolutions=args.rotate * DRUM["rpm"] / 60.0,
        dump_every_s=args.rotate,
        checkpoint_every_s=2 * args.rotate,  # one run, so that its Loop line and the summary cover the same steps
    )


def packing_variables(model: str, sigma: float, n: float, out: str, args) -> dict:
    """The deck variables of the packing scene: a pour of --N particles for --fill seconds into a box as
    deep at any N (its width grows as sqrt(N / 1000) from 3 cm), then --settle seconds, the timed stage."""
    return dict(
        model=model,
        sigma=sigma,
        n=n,
        N=args.N,
        W=0.03 * (args.N / 1000) ** 0.5,
        out=out,
        dt_fraction=args.dt_fraction,
        fill_time=args.fill,
        settle_time=args.settle,
    )


def run_scene(
    scene: str,
    model: str,
    sigma: float,
    n: float,
    wall: str,
    np_: int,
    args,
    binary: Path = LIGGGHTS,
    grid: str | None = None,
) -> dict:
    with tempfile.TemporaryDirectory() as scratch:
        if scene == "packing":
            stdout = run_deck("in.packing", packing_variables(model, sigma, n, scratch, args), np_, scratch, binary)
        else:
            bed = prepared_drum(model, sigma, n, wall, args, binary)
            stdout = run_deck(
                "in.drum_periodic",
                rotation_variables(model, sigma, n, wall, bed, scratch, args, grid),
                np_,
                scratch,
                binary,
            )
    loops = LOOP.findall(stdout)
    if not loops:
        sys.exit(f"{scene} {model} sigma {sigma}: no 'Loop time' line in the output")
    seconds, _, steps, atoms = loops[-1]  # the timed stage
    tail = stdout[stdout.rfind("Loop time of") :]
    sections = {name.lower(): float(value) for name, value in SECTION.findall(tail)}
    particle_steps = int(steps) * int(atoms)
    label = (
        model
        + (f" n{n:g}" if n != 2 else "")
        + (f" {wall}" if wall != "mesh" else "")
        + (" baseline" if binary != LIGGGHTS else "")
        + (f" grid {grid.replace(' ', 'x')}" if grid else "")
    )
    row = dict(
        scene=scene,
        model=label,
        sigma=sigma,
        n=n,
        drum_wall=wall,
        np=np_,
        procs=grid or "deck",
        atoms=int(atoms),
        steps=int(steps),
        loop_s=float(seconds),
        us_per_particle_step=1e6 * float(seconds) / particle_steps * np_,
    )
    for name in ("pair", "neigh", "comm", "other"):
        row[f"{name}_fraction"] = sections.get(name, float("nan")) / float(seconds)
    row.update(solve_counts(stdout, particle_steps if scene == "drum" else float("nan")))
    return row


def solve_counts(stdout: str, particle_steps: float) -> dict:
    """The add-on's pair visits per particle-step of the timed stage, from its solver summary: exact solves
    (closed-form, cold and warm), pre-screen rejections and culled pairs. The drum's timed run is its whole
    invocation; a pour's summary also covers its fill, so it gets NaN, as do models without the summary."""
    found = PAIR_SUMMARY.search(stdout)
    closed, prescreened, cold, warm, culled = (int(v) for v in found.groups()) if found else (0,) * 5
    scale = 1.0 / particle_steps if found else float("nan")
    return dict(
        exact_solves_per_particle_step=(closed + cold + warm) * scale,
        prescreened_per_particle_step=prescreened * scale,
        culled_per_particle_step=culled * scale,
    )


def verdict(value: float, target: float, at_most: bool) -> str:
    met = value <= target if at_most else value >= target
    return f"{value:.2f} (target {'<=' if at_most else '>='} {target:g}: {'met' if met else 'NOT met'})"


def report(table: pd.DataFrame, args) -> None:
    # ratios within one wall: the model's label without its wall
    table = table.assign(base=[m.replace(f" {w}", "") for m, w in zip(table.model, table.drum_wall, strict=True)])
    cost = table.pivot_table(
        index=["repeat", "np", "drum_wall", "sigma"], columns="base", values="us_per_particle_step"
    )
    print(f"\nmedian ratios over {args.repeats} repeat(s), {args.scene}, N = {args.N} (CSV: {args.csv}):")
    where = (lambda wall: f" {wall}") if args.scene == "drum" else (lambda wall: "")
    for (np_, wall, sigma), group in cost.groupby(level=["np", "drum_wall", "sigma"]):
        group = group.dropna(axis=1, how="all")  # the models run at this sigma
        parts = []
        if {"addon", "stock"} <= set(group.columns):
            ratio = statistics.median(group["addon"] / group["stock"])
            parts.append(
                f"addon/stock {verdict(ratio, TARGET_ELLIPSOID_RATIO, True) if sigma != 1.0 else f'{ratio:.2f}'}"
            )
        if sigma == 1.0 and "sphere" in group.columns:
            if "addon" in group.columns:
                parts.append(
                    "addon/sphere "
                    f"{verdict(statistics.median(group['addon'] / group['sphere']), TARGET_SPHERE_RATIO, True)}"
                )
            if "stock" in group.columns:
                parts.append(f"stock/sphere {statistics.median(group['stock'] / group['sphere']):.2f}")
        for blocky in (c for c in group.columns if c.startswith("addon n")):
            stock = blocky.replace("addon", "stock", 1)
            if stock in group.columns:
                parts.append(f"{blocky}/{stock} {statistics.median(group[blocky] / group[stock]):.2f}")
        for other in (c for c in group.columns if c.startswith("addon ") and "addon" in group.columns):
            parts.append(f"{other}/addon {statistics.median(group[other] / group['addon']):.2f}")
        if parts:
            print(f"  np {np_}{where(wall)} sigma {sigma:4.2f}: " + ", ".join(parts))
    # ellipsoids against spheres under the same laws: add-on sigma 1.5 over sphere_addon, per repeat
    key = ["repeat", "np", "drum_wall"]
    spheres = table[table.base == "sphere_addon"].set_index(key).us_per_particle_step
    ellipsoids = table[(table.base == "addon") & (table.sigma == 1.5)].set_index(key).us_per_particle_step
    for (np_, wall), ratio in (ellipsoids / spheres).dropna().groupby(level=["np", "drum_wall"]):
        shown = verdict(statistics.median(ratio), TARGET_ELLIPSOID_OVER_SPHERE, True)
        print(f"  np {np_}{where(wall)}: addon sigma 1.5 / sphere_addon {shown}")
    if len(args.np) > 1 and 1 in args.np:
        # per particle-step, since the ranks may insert a different number of particles
        wall = table.assign(wall=table.loop_s / (table.atoms * table.steps)).pivot_table(
            index=["repeat", "model", "sigma"], columns="np", values="wall"
        )
        for other in (p for p in args.np if p != 1):
            speedup = (wall[1] / wall[other]).groupby(level=["model", "sigma"]).median()
            # the target concerns 10,000 particles; smaller scenes only show the trend
            show = (
                (lambda v: verdict(v, TARGET_SPEEDUP, False))
                if other == 2 and args.N >= SPEEDUP_TARGET_N
                else (lambda v: f"{v:.2f}")
            )
            print(
                f"  speed-up np 1 -> np {other}: " + ", ".join(f"{m} {s:g}: {show(v)}" for (m, s), v in speedup.items())
            )


def plot(table: pd.DataFrame, path: Path) -> None:
    """Bars of core-us per particle-step per (model, sigma), one panel per rank count; the hatched part is Pair."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    mean = table.groupby(["np", "model", "sigma"], as_index=False)[["us_per_particle_step", "pair_fraction"]].median()
    ranks = sorted(mean["np"].unique())
    fig, axes = plt.subplots(1, len(ranks), figsize=(5.5 * len(ranks), 4.2), squeeze=False)
    colours = dict(sphere="C2", stock="C1", addon="C0")
    for ax, np_ in zip(axes[0], ranks, strict=True):
        part = mean[mean["np"] == np_].sort_values(["sigma", "model"])
        labels = [f"{m}\nσ {s:g}" for m, s in zip(part["model"], part["sigma"], strict=True)]
        x = range(len(part))
        total = part["us_per_particle_step"].to_numpy()
        pair = total * part["pair_fraction"].to_numpy()
        ax.bar(x, total, color=[colours.get(m, "C7") for m in part["model"]], alpha=0.45)
        ax.bar(x, pair, color=[colours.get(m, "C7") for m in part["model"]], hatch="//", label="Pair")
        ax.set_xticks(list(x))
        ax.set_xticklabels(labels, fontsize=8)
        ax.set_yscale("log")
        ax.set_ylabel("core-µs per particle-step (hatched: Pair)")
        ax.set_title(f"{table['scene'].iloc[0]}, N = {int(table['atoms'].max())}, np {np_}")
        ax.grid(True, axis="y", which="both", alpha=0.3)
    fig.suptitle(f"tests/bench/scene_bench.py: medians over {table['repeat'].nunique()} repeat(s)")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--scene", choices=["packing", "drum"], default="packing")
    parser.add_argument("--np", type=int, nargs="+", default=[1, 2])
    parser.add_argument("--sigma", type=float, nargs="+", default=[0.5, 1.0, 1.5, 3.0])
    parser.add_argument("--models", nargs="+", default=["sphere", "stock", "addon"])
    parser.add_argument("--N", type=int, default=1000)
    parser.add_argument(
        "--drum-wall",
        nargs="+",
        choices=["mesh", "primitive"],
        default=["mesh"],
        help="drum: the STL shell and/or the analytic cylinder",
    )
    parser.add_argument(
        "--n",
        type=float,
        nargs="+",
        default=[2.0],
        help="blockiness of the superquadric models (2: spheroids; 2.001 leaves the fast paths)",
    )
    parser.add_argument(
        "--grids",
        nargs="+",
        default=[],
        help='drum, np > 1: also run on these processor grids (e.g. "* 1 1"), beside the deck\'s',
    )
    parser.add_argument("--dt-fraction", type=float, default=0.1, help="dt / Rayleigh time, every stage")
    parser.add_argument("--fill", type=float, default=0.4, help="fill time (s)")
    parser.add_argument(
        "--settle",
        type=float,
        default=None,
        help="settle time (s): packing 0.05 (the timed stage), drum 0.1 (preparation)",
    )
    parser.add_argument("--rotate", type=float, default=0.02, help="drum: rotation time (s), the timed stage")
    parser.add_argument("--repeats", type=int, default=1)
    parser.add_argument(
        "--baseline",
        type=Path,
        default=None,
        help="another LIGGGHTS build: its add-on runs are interleaved with the others, labelled "
        "e.g. `addon baseline`, and compared with this build's",
    )
    parser.add_argument("--csv", type=Path, default=None, help="default docs/bench/scene_bench_<scene>.csv")
    parser.add_argument("--plot-only", action="store_true", help="redraw the chart of an existing --csv, run nothing")
    args = parser.parse_args()
    if args.plot_only:
        if args.csv is None or not args.csv.exists():
            sys.exit("--plot-only needs an existing --csv")
        plot(pd.read_csv(args.csv), args.csv.with_suffix(".png"))
        return
    packing = args.scene == "packing"
    args.settle = args.settle if args.settle is not None else (0.05 if packing else 0.1)
    args.csv = args.csv or REPO / "docs" / "bench" / f"scene_bench_{args.scene}.csv"
    if not LIGGGHTS.exists():
        sys.exit(f"{LIGGGHTS} is missing: run `make liggghts` first")

    walls = args.drum_wall if args.scene == "drum" else ["mesh"]
    binaries = [LIGGGHTS] + ([args.baseline.resolve()] if args.baseline else [])
    grids = [None] + (args.grids if args.scene == "drum" else [])
    jobs = [
        (m, s, n, w, p, b, g)
        for p in args.np
        for s in args.sigma
        for n in args.n
        for w in walls
        for m in args.models
        for b in binaries
        for g in grids
        if (m not in SPHERE_MODELS or (s == 1.0 and n == 2.0)) and (b == LIGGGHTS or m == "addon") and (p > 1 or not g)
    ]
    rows = []
    for repeat in range(args.repeats):
        for model, sigma, n, wall, np_, binary, grid in jobs:
            row = run_scene(args.scene, model, sigma, n, wall, np_, args, binary, grid)
            row["repeat"] = repeat
            rows.append(row)
            print(
                f"  {row['model']:6s} sigma {sigma:4.2f} np {np_}: "
                f"{row['us_per_particle_step']:.3f} us per particle-step, "
                f"{row['atoms']} atoms, {row['steps']} steps (pair {row['pair_fraction']:.0%}, "
                f"neigh {row['neigh_fraction']:.0%}, comm {row['comm_fraction']:.0%}, "
                f"other {row['other_fraction']:.0%})",
                flush=True,
            )
    table = pd.DataFrame(rows)
    args.csv.parent.mkdir(parents=True, exist_ok=True)
    table.to_csv(args.csv, index=False)
    plot(table, args.csv.with_suffix(".png"))
    report(table, args)


if __name__ == "__main__":
    main()
