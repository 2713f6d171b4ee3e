"""Time per particle-step of whole scenes, stock against the add-on, measured side by side.

    .venv/bin/python tests/bench/scene_bench.py [--np 1 2] [--sigma 0.5 1 1.5 3] [--N 1000] [--repeats 1]
                                                [--csv docs/bench/scene_bench.csv]

Scene: inputs/in.packing (pour N spheroids into a box periodic sideways, settle them on a floor),
with short fill and settle times. The settle stage (the last `run`, all N particles in a bed) is
timed from LIGGGHTS's own "Loop time" line and its Pair / Neigh / Comm / Other breakdown. Models:
`sphere` (stock atom_style sphere, sigma 1 only), `stock` (stock superquadric) and `addon`. The runs
of one repeat are interleaved, so that a slow spell on this shared machine hits all models alike;
ratios are taken per repeat and their median printed. A script that prints numbers, not a test.
"""
from __future__ import annotations

import argparse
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
LOOP = re.compile(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms")
SECTION = re.compile(r"^(Pair|Neigh|Comm|Outpt|Other|Modify)\s+time \(%\) = ([0-9.eE+-]+)", re.M)


def run_scene(model: str, sigma: float, n_particles: int, np_: int, fill: float, settle: float) -> dict:
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    with tempfile.TemporaryDirectory() as out:
        variables = dict(model=model, sigma=sigma, N=n_particles, root=REPO, out=out,
                         fill_time=fill, settle_time=settle, thermo_every=100000)
        cmd = ["mpirun", "-np", str(np_), str(LIGGGHTS), "-in", str(REPO / "inputs" / "in.packing"),
               "-log", str(Path(out) / "log.liggghts")]
        for name, value in variables.items():
            cmd += ["-var", name, str(value)]
        proc = subprocess.run(cmd, capture_output=True, text=True, env=env, cwd=out, timeout=7200)
    if proc.returncode != 0:
        sys.exit(f"{model} sigma {sigma} np {np_} failed:\n{proc.stdout[-2000:]}\n{proc.stderr[-2000:]}")
    loops = LOOP.findall(proc.stdout)
    if not loops:
        sys.exit(f"{model} sigma {sigma}: no 'Loop time' line in the output")
    seconds, _, steps, atoms = loops[-1]  # the settle stage
    tail = proc.stdout[proc.stdout.rfind("Loop time of"):]
    sections = {name.lower(): float(value) for name, value in SECTION.findall(tail)}
    particle_steps = int(steps) * int(atoms)
    row = dict(model=model, sigma=sigma, np=np_, atoms=int(atoms), steps=int(steps), loop_s=float(seconds),
               us_per_particle_step=1e6 * float(seconds) / particle_steps * np_)
    for name in ("pair", "neigh", "comm", "other"):
        row[f"{name}_fraction"] = sections.get(name, float("nan")) / float(seconds)
    return row


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--np", type=int, nargs="+", default=[1, 2])
    parser.add_argument("--sigma", type=float, nargs="+", default=[0.5, 1.0, 1.5, 3.0])
    parser.add_argument("--models", nargs="+", default=["sphere", "stock", "addon"])
    parser.add_argument("--N", type=int, default=1000)
    parser.add_argument("--fill", type=float, default=0.15, help="fill time (s)")
    parser.add_argument("--settle", type=float, default=0.05, help="settle time (s), the timed stage")
    parser.add_argument("--repeats", type=int, default=1)
    parser.add_argument("--csv", type=Path, default=REPO / "docs" / "bench" / "scene_bench.csv")
    args = parser.parse_args()
    if not LIGGGHTS.exists():
        sys.exit(f"{LIGGGHTS} is missing: run `make liggghts` first")

    jobs = [(m, s, p) for p in args.np for s in args.sigma for m in args.models if m != "sphere" or s == 1.0]
    rows = []
    for repeat in range(args.repeats):
        for model, sigma, np_ in jobs:
            row = run_scene(model, sigma, args.N, np_, args.fill, args.settle)
            row["repeat"] = repeat
            rows.append(row)
            print(f"  {model:6s} sigma {sigma:4.2f} np {np_}: {row['us_per_particle_step']:.3f} us per particle-step "
                  f"(pair {row['pair_fraction']:.0%}, neigh {row['neigh_fraction']:.0%}, "
                  f"comm {row['comm_fraction']:.0%}, other {row['other_fraction']:.0%})", flush=True)
    table = pd.DataFrame(rows)
    args.csv.parent.mkdir(parents=True, exist_ok=True)
    table.to_csv(args.csv, index=False)

    cost = table.pivot_table(index=["repeat", "np", "sigma"], columns="model", values="us_per_particle_step")
    print(f"\nmedian ratios over {args.repeats} repeat(s), N = {args.N} (CSV: {args.csv}):")
    for (np_, sigma), group in cost.groupby(level=["np", "sigma"]):
        parts = []
        if {"addon", "stock"} <= set(group.columns):
            parts.append(f"addon/stock {statistics.median(group['addon'] / group['stock']):.2f}")
        if sigma == 1.0 and "sphere" in group.columns:
            for model in ("addon", "stock"):
                if model in group.columns:
                    parts.append(f"{model}/sphere {statistics.median(group[model] / group['sphere']):.2f}")
        print(f"  np {np_} sigma {sigma:4.2f}: " + ", ".join(parts))
    if len(args.np) > 1 and 1 in args.np:
        wall = table.assign(wall=table.loop_s).pivot_table(index=["repeat", "model", "sigma"], columns="np", values="wall")
        for other in (p for p in args.np if p != 1):
            speedup = (wall[1] / wall[other]).groupby(level=["model", "sigma"]).median()
            print(f"  speed-up np 1 -> np {other}: " + ", ".join(f"{m} {s:g}: {v:.2f}" for (m, s), v in speedup.items()))


if __name__ == "__main__":
    main()
