"""Scale and memory of the add-on: lattice beds of sigma = 1.5 spheroids (postprocess.datafile writes them, so no
pouring is timed) run for a few hundred steps (tests/bench/in.scale); memory per rank, per particle and per
contact, time per particle-step, particles kept. A script that prints numbers, not a test.

    .venv/bin/python tests/bench/scale_memory.py [--runs 10000:1 30000:1 100000:2] [--steps 300]
                                                 [--csv docs/bench/scale_memory.csv] [--plot-only]

Each N runs twice: packed (neighbours overlap by 1 % of their width, about six contacts each) and loose (1.2 x
the width apart, no contact), so that the memory of the extra neighbour pairs (each keeps its contact history)
is the difference. Memory is the peak resident set of the largest rank; LIGGGHTS's own "Memory usage per
processor" is taken at setup, before any history exists, and is printed beside it. The chart (the CSV's name
with .png) shows time per particle-step and memory per rank against N.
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

import numpy as np
import pandas as pd

from postprocess.datafile import Bed, write_bed

REPO = Path(__file__).resolve().parents[2]
LIGGGHTS = Path(os.environ.get("LIGGGHTS_BIN", REPO / "build" / "liggghts"))
DECK = REPO / "tests" / "bench" / "in.scale"
R_EQ, SIGMA = 0.002, 1.5
A = R_EQ * SIGMA ** (-1 / 3)
C = SIGMA * A
MEMORY = re.compile(r"Memory usage per processor = ([0-9.]+) Mbytes")
LOOP = re.compile(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms")


def lattice(n: int, spacing: float) -> Bed:
    """n spheroids (axis z) on a square lattice, columns of equal height, `spacing` x their width apart."""
    side = math.ceil((n / 8) ** 0.5)  # eight layers deep at most
    layers = math.ceil(n / side**2)
    dx, dz = 2 * A * spacing, 2 * C * spacing
    k = np.arange(n)
    positions = np.column_stack(
        [(k % side + 0.5) * dx, (k // side % side + 0.5) * dx, (k // side**2 + 0.5) * dz + 1e-4]
    )
    box = np.array([[0.0, side * dx], [0.0, side * dx], [0.0, (layers + 2) * dz]])
    return Bed(
        box=box,
        positions=positions,
        shapes=np.tile([A, A, C], (n, 1)),
        blockiness=np.full((n, 2), 2.0),
        quaternions=np.tile([1.0, 0.0, 0.0, 0.0], (n, 1)),
        density=np.full(n, 1150.0),
        atom_types=3,  # inputs/lib/materials.in sets three
    )


# runs a command and prints the largest peak resident set of its descendants (the largest rank), in kB
PEAK_RSS = (
    "import resource, subprocess, sys; done = subprocess.run(sys.argv[1:]); "
    "print('peak_rss_kb', resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss); sys.exit(done.returncode)"
)
SOLVES = re.compile(r"(\d+) cold solves .*?, (\d+) warm solves")


def run(n: int, ranks: int, spacing: float, steps: int) -> dict:
    with tempfile.TemporaryDirectory() as scratch:
        write_bed(Path(scratch) / "bed.data", lattice(n, spacing))
        env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
        command = [sys.executable, "-c", PEAK_RSS, "mpirun", "-np", str(ranks), str(LIGGGHTS), "-in", str(DECK)]
        command += ["-log", "log.liggghts", "-var", "root", str(REPO), "-var", "steps", str(steps)]
        done = subprocess.run(command, cwd=scratch, env=env, capture_output=True, text=True)
    if done.returncode:
        sys.exit(f"N = {n}, np {ranks}: LIGGGHTS exited {done.returncode}:\n{done.stdout[-2000:]}")
    loop, ranks_used, steps_run, atoms = LOOP.findall(done.stdout)[-1]
    cold, warm = (int(v) for v in SOLVES.findall(done.stdout)[-1])
    return dict(
        N=n,
        np=int(ranks_used),
        spacing=spacing,
        steps=int(steps_run),
        atoms_end=int(atoms),
        neighbour_pairs=int(re.findall(r"Total # of neighbors = (\d+)", done.stdout)[-1]),
        solves_per_step=(cold + warm) / int(steps_run),
        liggghts_memory_mb_per_rank=float(MEMORY.findall(done.stdout)[-1]),
        peak_rss_mb_largest_rank=int(re.findall(r"peak_rss_kb (\d+)", done.stdout)[-1]) / 1024,
        loop_s=float(loop),
        us_per_particle_step=float(loop) * int(ranks_used) / (n * int(steps_run)) * 1e6,
    )


def plot(table: pd.DataFrame, path: Path) -> None:
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    packed = table[table.spacing < 1]
    fig = Figure(figsize=(9, 3.8))
    FigureCanvasAgg(fig)
    left, right = fig.subplots(1, 2)
    for ranks, part in packed.groupby("np"):
        left.plot(part.N, part.us_per_particle_step, "o-", label=f"np {ranks}")
        right.plot(part.N, part.peak_rss_mb_largest_rank, "o-", label=f"np {ranks}")
    for axis, label in ((left, "core-µs per particle-step"), (right, "peak memory of the largest rank (MB)")):
        axis.set_xscale("log")
        axis.set_ylim(bottom=0)
        axis.set_xlabel("particles N")
        axis.set_ylabel(label)
        axis.legend()
    fig.suptitle(f"tests/bench/scale_memory.py: packed lattice beds, sigma {SIGMA}, {packed.steps.iloc[0]} steps")
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--runs", nargs="+", default=["10000:1", "30000:1", "100000:2"], help="N:ranks")
    parser.add_argument("--steps", type=int, default=300)
    parser.add_argument("--csv", type=Path, default=REPO / "docs" / "bench" / "scale_memory.csv")
    parser.add_argument("--plot-only", action="store_true", help="redraw the chart of an existing --csv, run nothing")
    args = parser.parse_args()
    if args.plot_only:
        plot(pd.read_csv(args.csv), args.csv.with_suffix(".png"))
        return
    rows = []
    for spec in args.runs:
        n, ranks = (int(v) for v in spec.split(":"))
        for spacing in (0.99, 1.2):
            row = run(n, ranks, spacing, args.steps)
            rows.append(row)
            print(
                f"N {n:7d} np {ranks} spacing {spacing}: peak {row['peak_rss_mb_largest_rank']:.1f} MB on the largest "
                f"rank (LIGGGHTS: {row['liggghts_memory_mb_per_rank']:.1f}), {row['neighbour_pairs']} neighbour pairs, "
                f"{row['solves_per_step']:.0f} pair solves per step, {row['us_per_particle_step']:.3f} core-us per "
                f"particle-step, {row['atoms_end']} of {n} particles at the end",
                flush=True,
            )
    table = pd.DataFrame(rows)
    table.to_csv(args.csv, index=False, float_format="%.6g")
    loose = table[table.spacing > 1].set_index(["N", "np"])
    packed = table[table.spacing < 1].set_index(["N", "np"])
    ranks = packed.index.get_level_values("np").to_numpy()
    extra_pairs = packed.neighbour_pairs - loose.neighbour_pairs
    per_pair = (packed.peak_rss_mb_largest_rank - loose.peak_rss_mb_largest_rank) * ranks * 2**20 / extra_pairs
    print("peak memory per extra neighbour pair (bytes, packed - loose):", per_pair.round(0).to_dict())
    one_rank = loose.xs(1, level="np").peak_rss_mb_largest_rank
    if len(one_rank) >= 2:
        slope = np.polyfit(one_rank.index.to_numpy(float), one_rank.to_numpy(), 1)[0] * 2**20
        print(f"peak memory per particle (bytes, loose beds on 1 rank, slope over N): {slope:.0f}")
    plot(table, args.csv.with_suffix(".png"))
    print(f"wrote {args.csv} and {args.csv.with_suffix('.png')}")


if __name__ == "__main__":
    main()
