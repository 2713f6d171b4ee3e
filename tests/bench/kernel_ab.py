"""Two builds of the contact kernels side by side: `contact_bench pareto` of each (tests/bench/bench.mk), run
alternately on the same pairs, and the add-on's mean cost per call of each, by start (cold, warm) and shape
(ellipsoid pairs, n = 2; blocky pairs, n > 2), with the ratio after / before per round and its median.
A script that prints numbers, not a test.

    make bench-build                                   # after: build/bench/contact_bench
    make -f tests/bench/bench.mk OUT_DIR=build/bench-before ADDON=<an earlier addon/kernels/ or flat addon/>
    .venv/bin/python tests/bench/kernel_ab.py build/bench-before/contact_bench build/bench/contact_bench \\
        [--rounds 3] [--pairs 2000] [--reps 5] [--whole-blockiness]
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
from pathlib import Path

from bench_common import run_benchmark


def mean_costs(results) -> dict:
    addon = results[(results.method == "addon") & (results.default_setting == 1)]
    costs = {}
    for shape, part in (("ellipsoid", addon[addon.n == 2.0]), ("blocky", addon[addon.n > 2.0])):
        for start, rows in part.groupby("start"):
            costs[f"{start} {shape}"] = rows.ns_per_call.mean()
    return costs


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("before", type=Path)
    parser.add_argument("after", type=Path)
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--pairs", type=int, default=2000)
    parser.add_argument("--reps", type=int, default=5)
    parser.add_argument("--whole-blockiness", action="store_true", help="blocky pairs of whole n 3-8")
    args = parser.parse_args()
    extra = ["--whole-blockiness"] if args.whole_blockiness else []
    ratios: dict[str, list[float]] = {}
    with tempfile.TemporaryDirectory() as scratch:
        for k in range(args.rounds):
            costs = {}
            for label, binary in (("before", args.before), ("after", args.after)):
                _, results = run_benchmark(
                    "pareto",
                    Path(scratch) / f"{label}{k}",
                    "--pairs",
                    args.pairs,
                    "--reps",
                    args.reps,
                    *extra,
                    binary=binary,
                )
                costs[label] = mean_costs(results)
            for key in costs["after"]:
                ratio = costs["after"][key] / costs["before"][key]
                ratios.setdefault(key, []).append(ratio)
                print(f"round {k}: {key}: {costs['before'][key]:.0f} -> {costs['after'][key]:.0f} ns ({ratio:.3f})")
    for key, values in ratios.items():
        print(f"{key}: after / before, median of {len(values)} rounds: {statistics.median(values):.3f}")


if __name__ == "__main__":
    main()
