"""Stability map of the add-on midway kernels and stock calc_contact_point, where methods break.

    python tests/bench/stability_map.py [--quick] [--repeats K] [--out DIR]

Runs build/bench/contact_bench stability: every combination of sigma 0.1-10, n 2-10, overlap 0.01-20 % of
the smallest semi-axis and a DEM step of 0.001-1 rad relative rotation (with 0.1 L per rad translation)
before the warm start, K random orientations each; cold and warm starts, default settings. Against the
independent reference (tests/bench/superquadric_reference.py), every result is one of:

  correct  the solver claims success and the overlap is within 0.1 %, the normal within 1e-3 rad;
  wrong    the solver claims success (stock: no fail flag) but misses the contact or is off by more;
  (correct results off by more than 1e-6 are also counted, as "inaccurate");
  failed   the solver says it failed (add-on: FAILED, no force; stock: its fail flag, which stock's
           surface model ignores: it applies the force of the last iterate);
  NaN      a non-finite overlap, normal or contact point.
Fallbacks are the add-on's line-searched or bisection stages and stock's golden-section line searches.

Writes DIR/stability_map.csv (every metric per cell of every map) and DIR/stability_<x>_<y>.png heat
maps, and prints where each method fails. DIR defaults to docs/bench
(with --quick, to the work directory under build/bench).
"""

import argparse

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from bench_common import add_output_arguments, reference_for, resolve_output, run_benchmark, with_errors  # noqa: E402

WRONG_OVERLAP, WRONG_NORMAL = 1e-3, 1e-3
INACCURATE = 1e-6  # a correct result off by more than this, in overlap (relative) or normal (rad)
MAPS = [
    ("sigma", "n"),
    ("sigma", "overlap_target"),
    ("n", "overlap_target"),
    ("sigma", "rotation_jump"),
    ("n", "rotation_jump"),
]
AXIS_LABELS = {
    "sigma": "σ = c/a",
    "n": "blockiness n",
    "overlap_target": "overlap / smallest semi-axis",
    "rotation_jump": "rotation per step [rad]",
}
METRICS = {
    "correct_pct": ("correct %", "RdYlGn", (0, 100)),
    "failed_pct": ("failed %", "Reds", (0, None)),
    "wrong_pct": ("wrong (silent) %", "Reds", (0, None)),
    "inaccurate_pct": (f"correct but error > {INACCURATE:g} %", "Purples", (0, None)),
    "fallback_pct": ("fallbacks %", "Oranges", (0, None)),
    "nan": ("NaN results", "Reds", (0, None)),
    "iterations_max": ("max Newton iterations", "viridis", (0, None)),
}
RUNS = [("addon", "cold"), ("addon", "warm"), ("stock", "cold"), ("stock", "warm")]


def classify(df):
    """Adds failed, wrong and correct flags to the rows (wrong and correct only where the reference is trusted)."""
    df["failed"] = (df["status"] == "FAILED") | (df["fail_flag"] == 1)
    off = (df["overlap_error"] > WRONG_OVERLAP) | (df["normal_error"] > WRONG_NORMAL)
    claimed = ~df["failed"] & (df["nan"] == 0)
    df["wrong"] = df["ref_trusted"] & claimed & off
    df["correct"] = df["ref_trusted"] & claimed & ~off
    df["inaccurate"] = df["correct"] & ((df["overlap_error"] > INACCURATE) | (df["normal_error"] > INACCURATE))
    return df


def cell_metrics(g):
    trusted = g["ref_trusted"]
    judged = max(int(trusted.sum()), 1)
    return pd.Series(
        {
            "pairs": len(g),
            "reference_trusted": int(trusted.sum()),
            "correct_pct": 100.0 * g["correct"].sum() / judged,
            "wrong_pct": 100.0 * g["wrong"].sum() / judged,
            "inaccurate_pct": 100.0 * g["inaccurate"].sum() / judged,
            "failed_pct": 100.0 * g["failed"].mean(),
            "fallback_pct": 100.0 * g["fallback"].mean(),
            "nan": int(g["nan"].sum()),
            "wrong": int(g["wrong"].sum()),
            "failed": int(g["failed"].sum()),
            "fallbacks": int(g["fallback"].sum()),
            "iterations_mean": g["iterations"].mean(),
            "iterations_max": int(g["iterations"].max()),
        }
    )


def map_tables(df):
    tables = []
    for x, y in MAPS:
        t = df.groupby(["method", "start", x, y]).apply(cell_metrics).reset_index()
        t = t.rename(columns={x: "x", y: "y"})
        t.insert(0, "map", f"{x}_{y}")
        t.insert(3, "x_name", x)
        t.insert(4, "y_name", y)
        tables.append(t)
    return pd.concat(tables, ignore_index=True)


def plot_map(table, x, y, path):
    sub = table[table["map"] == f"{x}_{y}"]
    xs, ys = sorted(sub["x"].unique()), sorted(sub["y"].unique())
    fig, axes = plt.subplots(len(RUNS), len(METRICS), figsize=(3.1 * len(METRICS), 2.7 * len(RUNS)), squeeze=False)
    for row, (method, start) in enumerate(RUNS):
        cells = sub[(sub.method == method) & (sub.start == start)]
        for col, (metric, (title, cmap, (vmin, vmax))) in enumerate(METRICS.items()):
            grid = cells.pivot(index="y", columns="x", values=metric).reindex(index=ys, columns=xs).to_numpy(float)
            top = vmax if vmax is not None else max(np.nanmax(sub[metric].to_numpy(float)), 1e-9)
            ax = axes[row, col]
            ax.imshow(grid, origin="lower", cmap=cmap, vmin=vmin, vmax=top, aspect="auto")
            for (i, j), v in np.ndenumerate(grid):
                ax.text(j, i, f"{v:.0f}" if v >= 1 or v == 0 else f"{v:.1f}", ha="center", va="center", fontsize=5.5)
            ax.set_xticks(range(len(xs)), [f"{v:g}" for v in xs], fontsize=6, rotation=90)
            ax.set_yticks(range(len(ys)), [f"{v:g}" for v in ys], fontsize=6)
            ax.set_title(f"{method} {start}: {title}", fontsize=8)
            if row == len(RUNS) - 1:
                ax.set_xlabel(AXIS_LABELS[x], fontsize=7)
            if col == 0:
                ax.set_ylabel(AXIS_LABELS[y], fontsize=7)
    fig.suptitle(
        f"Stability map by {AXIS_LABELS[x]} and {AXIS_LABELS[y]} (other parameters pooled); "
        f"wrong = overlap off by > {WRONG_OVERLAP:g} relative or normal by > {WRONG_NORMAL:g} rad",
        fontsize=10,
    )
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def describe(df):
    """Plain-language account of where each method fails, from the per-row flags."""
    print("\nOverall (default settings):")
    for (method, start), g in df.groupby(["method", "start"]):
        judged = int(g.ref_trusted.sum())
        print(
            f"  {method} {start}: {len(g)} pairs, correct {100 * g.correct.sum() / judged:.1f} %, "
            f"wrong (silent) {int(g.wrong.sum())}, failed {int(g.failed.sum())}, NaN {int(g.nan.sum())}, "
            f"inaccurate (> {INACCURATE:g}) {int(g.inaccurate.sum())}, "
            f"fallbacks {int(g.fallback.sum())}, iterations mean {g.iterations.mean():.1f} max {g.iterations.max()}"
        )
    for (method, start), g in df.groupby(["method", "start"]):
        bad = g[g.wrong | g.failed | (g.nan == 1)]
        print(f"\n{method} {start}: {len(bad)} wrong, failed or NaN results", end="")
        if bad.empty:
            print(".")
        else:
            print("; share of bad results by parameter (bad / pairs at that value):")
            for column in ("sigma", "n", "overlap_target", "rotation_jump"):
                counts = bad.groupby(column).size()
                totals = g.groupby(column).size()
                print(f"    {column:15s} " + ", ".join(f"{v:g}: {counts.get(v, 0)}/{totals[v]}" for v in totals.index))
            worst = bad.groupby(["sigma", "n"]).size().sort_values(ascending=False).head(8)
            print("    worst (sigma, n) cells: " + ", ".join(f"({s:g}, {n:g}): {c}" for (s, n), c in worst.items()))
        fb = g[g.fallback == 1]
        if len(fb):
            where = fb.groupby(["sigma", "n"]).size().sort_values(ascending=False).head(8)
            print(
                f"    {len(fb)} calls used a fallback; most in (sigma, n): "
                + ", ".join(f"({s:g}, {n:g}): {c}" for (s, n), c in where.items())
            )
            print(
                f"    results of those calls: correct {int(fb.correct.sum())}, wrong {int(fb.wrong.sum())}, "
                f"failed {int(fb.failed.sum())}"
            )


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    add_output_arguments(
        parser, "one orientation per grid point", "stability", "raw pairs.csv, results.csv and rows.csv"
    )
    parser.add_argument("--repeats", type=int, default=3, help="random orientations per grid point")
    args = resolve_output(parser.parse_args(argv))
    if args.quick:
        args.repeats = 1

    pairs, results = run_benchmark("stability", args.workdir, "--repeats", args.repeats)
    ref = reference_for(pairs)
    print(
        f"reference trusted for {int(ref.ref_trusted.sum())} of {len(ref)} pairs "
        "(the others are left out of correct / wrong)"
    )
    df = classify(with_errors(results, ref))
    df.to_csv(args.workdir / "rows.csv", index=False)

    table = map_tables(df)
    args.out.mkdir(parents=True, exist_ok=True)
    table.to_csv(args.out / "stability_map.csv", index=False, float_format="%.4g")
    for x, y in MAPS:
        plot_map(table, x, y, args.out / f"stability_{x}_{y}.png")
    describe(df)
    print(f"\nwrote {args.out / 'stability_map.csv'} and {len(MAPS)} heat maps {args.out}/stability_*.png")


if __name__ == "__main__":
    main()
