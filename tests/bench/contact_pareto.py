"""Contact-level error against cost: the add-on midway kernels and stock calc_contact_point on the same pairs.

    python tests/bench/contact_pareto.py [--quick] [--pairs N] [--reps R] [--out DIR]

Runs build/bench/contact_bench pareto (sigma 0.25-4, n 2-8, random orientations, overlaps 0.01-10 % of
the smallest semi-axis, cold and warm starts, every tolerance / iteration-cap setting), computes the
independent reference (tests/bench/superquadric_reference.py) for every pair, and writes
DIR/contact_pareto.csv (one row per pair subset, method, start and setting) and DIR/contact_pareto.png (error
against ns per contact). Prints the summary of the default settings. DIR defaults to docs/bench
(with --quick, to the work directory under build/bench).
"""

import argparse

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from bench_common import add_output_arguments, reference_for, resolve_output, run_benchmark, with_errors  # noqa: E402

# Stock evaluates a blockiness within 1e-2 of an integer as that integer (Superquadric::set: isInteger,
# isEllipsoid), i.e. a slightly different shape. Pairs with such an n are reported apart, so that the
# solvers are compared on the same shapes.
STOCK_ROUNDING_BAND = 1e-2
ERRORS = {
    "overlap_error": "overlap, relative",
    "normal_error": "normal angle [rad]",
    "contact_point_error": "contact point / L",
}
GROUP = ["subset", "method", "start", "setting"]
CAPPED_BELOW = 25  # settings with a smaller iteration cap are the cap sweep, not the tolerance sweep
SOLVER_SUBSET = "n_not_rounded_by_stock"


def with_subsets(df):
    """df twice: subset "all", and subset SOLVER_SUBSET without the pairs whose n stock rounds."""
    distance = np.abs(df["n"] - np.round(df["n"]))
    rounded = (distance > 0) & (distance < STOCK_ROUNDING_BAND)
    return pd.concat([df.assign(subset="all"), df[~rounded].assign(subset=SOLVER_SUBSET)], ignore_index=True)


def aggregate(df):
    """One row per method, start and setting: cost, iterations, error statistics, failure counts."""

    def stats(g):
        row = {
            "default_setting": int(g["default_setting"].iloc[0]),
            "tolerance": g["tolerance"].iloc[0],
            "iteration_cap": g["iteration_cap"].iloc[0],
            "stagnation": g["stagnation"].iloc[0],
            "pairs": len(g),
            "ns_mean": g["ns_per_call"].mean(),
            "ns_median": g["ns_per_call"].median(),
            "iterations_mean": g["iterations"].mean(),
            "iterations_max": g["iterations"].max(),
            "missing": int(g["missing"].sum()),
            "fail_flags": int(g["fail_flag"].sum()),
            "fallbacks": int(g["fallback"].sum()),
            "nan": int(g["nan"].sum()),
        }
        for column in ERRORS:
            row[f"{column}_median"] = g[column].median()
            row[f"{column}_p99"] = g[column].quantile(0.99)
            row[f"{column}_max"] = g[column].max()
        return pd.Series(row)

    return df.groupby(GROUP).apply(stats).reset_index()


def plot(summary, path):
    summary = summary[summary.subset == SOLVER_SUBSET]
    fig, axes = plt.subplots(2, 3, figsize=(15, 8.5), sharex=True)
    styles = {
        ("addon", "cold"): ("tab:blue", "o", "add-on, new contact (cold)"),
        ("addon", "warm"): ("tab:blue", "s", "add-on, persistent (warm)"),
        ("stock", "cold"): ("tab:red", "o", "stock, new contact (continuation)"),
        ("stock", "warm"): ("tab:red", "s", "stock, persistent (previous point)"),
    }
    floor = 1e-17  # exact zeros on a log axis
    for (method, start), (colour, marker, label) in styles.items():
        sub = summary[(summary.method == method) & (summary.start == start)]
        # The tolerance sweep is drawn as a line (loose to tight); capped iteration counts as crosses.
        capped = sub["iteration_cap"] < CAPPED_BELOW
        sweep = sub[~capped].sort_values(["tolerance", "stagnation"], ascending=False)
        fill = "full" if start == "cold" else "none"
        for row, stat in enumerate(("median", "max")):
            for col, column in enumerate(ERRORS):
                ax = axes[row, col]
                ax.plot(
                    sweep["ns_mean"],
                    np.maximum(sweep[f"{column}_{stat}"], floor),
                    marker=marker,
                    color=colour,
                    fillstyle=fill,
                    ls="-" if start == "cold" else "--",
                    lw=0.8,
                    label=label if row == 0 and col == 0 else None,
                )
                ax.plot(
                    sub[capped]["ns_mean"],
                    np.maximum(sub[capped][f"{column}_{stat}"], floor),
                    marker="x",
                    color=colour,
                    ls="none",
                    label=f"{label}, iteration cap" if row == 0 and col == 0 and capped.any() else None,
                )
                default = sub[sub.default_setting == 1]
                ax.plot(
                    default["ns_mean"],
                    np.maximum(default[f"{column}_{stat}"], floor),
                    marker="*",
                    ms=14,
                    color=colour,
                    ls="none",
                    mec="k",
                )
                if row == 0 and col == 0:
                    for _, r in sub.iterrows():
                        ax.annotate(
                            r["setting"].replace(" stag=1e-03", "").replace(" cap=100000", ""),
                            (r["ns_mean"], max(r[f"{column}_{stat}"], floor)),
                            fontsize=5.5,
                            alpha=0.7,
                            xytext=(3, 2),
                            textcoords="offset points",
                        )
    for row, stat in enumerate(("median", "max")):
        for col, title in enumerate(ERRORS.values()):
            ax = axes[row, col]
            ax.set_xscale("log")
            ax.set_yscale("log")
            ax.grid(True, which="both", alpha=0.3)
            ax.set_title(f"{stat} error: {title}", fontsize=10)
            if row == 1:
                ax.set_xlabel("mean cost per contact [ns]")
    fig.legend(loc="lower center", ncol=3, fontsize=8)
    fig.suptitle(
        f"Contact geometry error against cost, {int(summary['pairs'].max())} pairs (σ 0.25–4, n 2–8, "
        "overlaps 0.01–10 % of the smallest semi-axis; without n within 0.01 of an integer, which stock "
        "rounds)\n★ default setting; missing contacts count as error 1 (π for the normal); "
        "filled: new contact (cold), open: persistent (warm)",
        fontsize=10,
    )
    fig.tight_layout(rect=(0, 0.07, 1, 1))
    fig.savefig(path, dpi=130)
    plt.close(fig)


def print_summary(df, summary):
    for subset, title in (("all", "all pairs"), (SOLVER_SUBSET, "pairs whose n stock does not round")):
        print_default_table(df[df.subset == subset], title)
    print(
        f"\nEvery setting, {SOLVER_SUBSET} (mean ns, median / max relative overlap error, median / max normal error):"
    )
    for _, r in summary[summary.subset == SOLVER_SUBSET].sort_values(["method", "start", "ns_mean"]).iterrows():
        print(
            f"  {r.method} {r.start} {r.setting:34s} {r.ns_mean:8.0f} ns  iters {r.iterations_mean:6.2f}  "
            f"overlap {r.overlap_error_median:.1e} / {r.overlap_error_max:.1e}  "
            f"normal {r.normal_error_median:.1e} / {r.normal_error_max:.1e}  missing {int(r.missing)}"
        )


def print_default_table(df, title):
    default = df[df.default_setting == 1]
    addon_tolerance = default[default.method == "addon"].tolerance.iloc[0]
    print(
        f"\nDefault settings (add-on tol={addon_tolerance:g}; stock tol1=1e-10, Niter=100000, stagnation 1e-3), "
        f"{title}:"
    )
    print(
        f"{'':14s}{'ns/contact':>11s}{'iters mean':>11s}{'iters max':>10s}"
        f"{'overlap err med/max':>24s}{'normal err med/max':>22s}{'cp err med/max':>22s}{'missing':>8s}"
    )
    for (method, start), g in default.groupby(["method", "start"]):
        print(
            f"{method + ' ' + start:14s}{g.ns_per_call.mean():11.0f}{g.iterations.mean():11.2f}{g.iterations.max():10d}"
            f"{g.overlap_error.median():12.1e}{g.overlap_error.max():12.1e}"
            f"{g.normal_error.median():11.1e}{g.normal_error.max():11.1e}"
            f"{g.contact_point_error.median():11.1e}{g.contact_point_error.max():11.1e}{int(g.missing.sum()):8d}"
        )
    for start in ("cold", "warm"):
        ns = default[default.start == start].pivot(index="pair_id", columns="method", values="ns_per_call")
        print(
            f"{start}: stock / add-on cost = {ns.stock.mean() / ns.addon.mean():.2f} (ratio of means over the same "
            f"{len(ns)} pairs; median of per-pair ratios {np.median(ns.stock / ns.addon):.2f})"
        )


def cost_ratios(results):
    """stock / add-on ratio of the mean ns per contact of the default settings, per start: over all pairs
    (columns cold, warm) and over the ellipsoid pairs, n = 2 (cold_ellipsoids, warm_ellipsoids)."""
    default = results[results.default_setting == 1]
    ratios = {}
    for suffix, part in (("", default), ("_ellipsoids", default[default.n == 2.0])):
        means = part.groupby(["start", "method"])["ns_per_call"].mean()
        for start in ("cold", "warm"):
            ratios[start + suffix] = (
                means[start, "stock"] / means[start, "addon"] if (start, "addon") in means.index else float("nan")
            )
    return ratios


def timed_runs(args):
    """Runs the benchmark args.runs times (the machine's load changes between runs). Results are
    deterministic except the timings: those of run 0 are kept, with ns_per_call the median over runs."""
    runs = [
        run_benchmark("pareto", args.workdir / f"run{k}", "--pairs", args.pairs, "--reps", args.reps)
        for k in range(args.runs)
    ]
    pairs, results = runs[0]
    ratios = pd.DataFrame([cost_ratios(r) for _, r in runs])
    results["ns_per_call"] = np.median(np.stack([r["ns_per_call"].to_numpy() for _, r in runs]), axis=0)
    results.to_csv(args.workdir / "results.csv", index=False)
    pairs.to_csv(args.workdir / "pairs.csv", index=False)
    return pairs, results, ratios


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    add_output_arguments(parser, "20 pairs, 2 repetitions", "pareto", "raw pairs.csv, results.csv and errors.csv")
    parser.add_argument("--pairs", type=int, default=2000)
    parser.add_argument("--reps", type=int, default=5, help="timing repetitions per run (median taken)")
    parser.add_argument(
        "--runs",
        type=int,
        default=3,
        help="benchmark processes; each gives its own cost ratios, ns_per_call is the median over runs",
    )
    args = resolve_output(parser.parse_args(argv))
    if args.quick:
        args.pairs, args.reps, args.runs = 20, 2, 1

    pairs, results, ratios = timed_runs(args)
    ref = reference_for(pairs)
    untrusted = ref.loc[~ref.ref_trusted, "pair_id"]
    if len(untrusted):
        print(f"left out {len(untrusted)} pairs whose reference did not converge (residual > limit or no contact)")
    df = with_errors(results[~results.pair_id.isin(untrusted)], ref)
    df.to_csv(args.workdir / "errors.csv", index=False)
    print(
        f"reference overlaps: {ref.ref_overlap_fraction.min():.1e} .. {ref.ref_overlap_fraction.max():.1e} "
        "of the smallest semi-axis"
    )

    df = with_subsets(df)
    summary = aggregate(df)
    args.out.mkdir(parents=True, exist_ok=True)
    summary.to_csv(args.out / "contact_pareto.csv", index=False, float_format="%.4g")
    plot(summary, args.out / "contact_pareto.png")
    print_summary(df, summary)
    print(
        "\nstock / add-on cost of the default settings, each run on its own (interleaved on the same pairs), "
        "and its inverse add-on / stock:"
    )
    for column in ratios.columns:
        print(
            f"  {column}: " + ", ".join(f"{v:.2f}" for v in ratios[column]) + f"; median {ratios[column].median():.2f}"
            f" (add-on / stock {1.0 / ratios[column].median():.2f})"
        )
    ratios.to_csv(args.out / "contact_pareto_cost_ratios.csv", index_label="run", float_format="%.4g")
    print(f"\nwrote {args.out / 'contact_pareto.csv'} and {args.out / 'contact_pareto.png'}")


if __name__ == "__main__":
    main()
