"""Shared by contact_pareto.py and stability_map.py: run build/bench/contact_bench, attach the
independent reference (tests/bench/superquadric_reference.py) and each row's errors against it."""

import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd

from superquadric_reference import REFERENCE_COLUMNS, compute_reference, particles

REPO = Path(__file__).resolve().parents[2]

BINARY = REPO / "build" / "bench" / "contact_bench"
DOCS = REPO / "docs" / "bench"
# The 24 numbers of a pair in superquadric_reference's row format.
PAIR_COLUMNS = [
    f"{col}_{who}" for who in "ij" for col in ("a", "b", "c", "n1", "n2", "x", "y", "z", "qw", "qx", "qy", "qz")
]
# A reference whose stationarity residual is above this is not trusted; its pair is left out.
REFERENCE_RESIDUAL_LIMIT = 1e-10
# Errors charged to a result that is missing (no contact or FAILED where the reference has one) or NaN.
MISSING_ERRORS = {"overlap_error": 1.0, "normal_error": np.pi, "contact_point_error": 1.0}


def run_benchmark(mode, workdir, *args, binary=BINARY):
    """Run contact_bench MODE ARGS... WORKDIR; return (pairs, results) as DataFrames."""
    if not binary.exists():
        sys.exit(f"{binary} is missing: build it with `make bench-build`")
    workdir = Path(workdir)
    workdir.mkdir(parents=True, exist_ok=True)
    start = time.time()
    subprocess.run([str(binary), mode, *map(str, args), str(workdir)], check=True)
    print(f"contact_bench {mode}: {time.time() - start:.1f} s", flush=True)
    return pd.read_csv(workdir / "pairs.csv"), pd.read_csv(workdir / "results.csv")


def reference_for(pairs, processes=2):
    """The reference geometry of every pair (REFERENCE_COLUMNS prefixed ref_, plus the length scale L)."""
    rows = pairs[PAIR_COLUMNS].to_numpy()
    start = time.time()
    ref = pd.DataFrame(compute_reference(rows, processes), columns=[f"ref_{c}" for c in REFERENCE_COLUMNS])
    print(f"reference for {len(rows)} pairs: {time.time() - start:.1f} s on {processes} processes", flush=True)
    ref["pair_id"] = pairs["pair_id"].to_numpy()
    ref["length"] = [0.5 * (pi.volume_radius + pj.volume_radius) for pi, pj in map(particles, rows)]
    ref["smallest_semi_axis"] = pairs[["a_i", "b_i", "c_i"]].min(axis=1).to_numpy()
    ref["ref_trusted"] = (ref["ref_residual"] <= REFERENCE_RESIDUAL_LIMIT) & (ref["ref_overlap"] > 0)
    ref["ref_overlap_fraction"] = ref["ref_overlap"] / ref["smallest_semi_axis"]
    return ref


def with_errors(results, ref):
    """results joined with the reference, with overlap_error (relative), normal_error (rad) and
    contact_point_error (relative to L); rows missing a contact or with NaN get MISSING_ERRORS."""
    df = results.merge(ref, on="pair_id")
    n = df[["nx", "ny", "nz"]].to_numpy()
    n_ref = df[["ref_nx", "ref_ny", "ref_nz"]].to_numpy()
    cp = df[["cpx", "cpy", "cpz"]].to_numpy()
    cp_ref = df[["ref_cpx", "ref_cpy", "ref_cpz"]].to_numpy()
    with np.errstate(invalid="ignore"):
        df["overlap_error"] = np.abs(df["overlap"] - df["ref_overlap"]) / df["ref_overlap"]
        df["normal_error"] = np.arctan2(np.linalg.norm(np.cross(n, n_ref), axis=1), np.sum(n * n_ref, axis=1))
        df["contact_point_error"] = np.linalg.norm(cp - cp_ref, axis=1) / df["length"]
    df["missing"] = (df["status"] != "CONTACT") | (df["nan"] == 1)
    for column, value in MISSING_ERRORS.items():
        df.loc[df["missing"], column] = value
    return df


def add_output_arguments(parser, quick_help: str, name: str, raw_files: str):
    """--quick, --out and --workdir, shared by the pair benchmarks. After parsing, resolve_output()."""
    parser.add_argument("--quick", action="store_true", help=f"smoke test: {quick_help}")
    parser.add_argument(
        "--out", type=Path, help="where the CSV and PNGs go (default docs/bench; with --quick the workdir)"
    )
    parser.add_argument("--workdir", type=Path, default=REPO / "build" / "bench" / name, help=raw_files)


def resolve_output(args):
    """A smoke test leaves docs/bench alone: with --quick, --out defaults to the workdir."""
    args.out = args.out or (args.workdir if args.quick else DOCS)
    return args
