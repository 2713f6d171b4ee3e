"""`python -m mk.repro aggregate`: every table and figure of docs/reproduction.md, from the kept runs
(docs/repro/runs/) alone. The page's generated parts sit between `<!-- generated:NAME -->` and
`<!-- /generated:NAME -->`; the prose around them is the page's own.
"""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pandas as pd

from mk import repro_analysis, repro_claims, repro_figures, repro_jobs, repro_plan, repro_window, verdicts


def markdown(table: pd.DataFrame, formats: dict | None = None) -> str:
    """A GitHub table (pandas' to_markdown) with per-column number formats."""
    shown = table.copy()
    for column, form in (formats or {}).items():
        if column in shown:
            shown[column] = [
                form(x) if isinstance(x, float | int) and not isinstance(x, bool) else x for x in shown[column]
            ]
    return shown.to_markdown(index=False)


def g3(x) -> str:
    return "–" if x is None or (isinstance(x, float) and not math.isfinite(x)) else f"{x:.3g}"


def percent(x) -> str:
    return "–" if not math.isfinite(x) else f"{100 * (x - 1):+.0f} %"


def cost_table(table: pd.DataFrame) -> pd.DataFrame:
    """Measured np-2 CPU seconds per particle-step, per model, shape and E (median over its jobs)."""
    if table.empty:
        return pd.DataFrame(columns=["model", "sigma", "E", "jobs", "cpu_per_particle_step_s"])
    grouped = table.groupby(["model", "sigma", "E"])["cpu_per_particle_step_s"]
    return grouped.agg(jobs="size", cpu_per_particle_step_s="median").reset_index()


def interval_text(row, logarithmic: bool) -> str:
    if not math.isfinite(row.get("difference", math.nan)):
        return "–"
    if logarithmic:
        low, mid, high = (math.exp(row[k]) for k in ("ci95_low", "difference", "ci95_high"))
        return f"{mid:.3f} ({low:.3f}–{high:.3f})"
    return f"{row['difference']:+.3g} ({row['ci95_low']:+.3g} to {row['ci95_high']:+.3g})"


SHORT = {
    "initial_packing_fraction": "C0",
    "angle_of_repose_deg": "angle (°)",
    "mean_translational_energy_J": "E_t (J)",
    "mean_rotational_energy_J": "E_r (J)",
}


def stiffness_display(stiffness: pd.DataFrame) -> pd.DataFrame:
    """One row per shape and E: seeds, each metric's mean and its change from 100 MPa (a ratio on the log
    scale, a difference otherwise) with the 95 % interval over seeds, and whether each choice's metrics
    all agree (mixing: rate, C0, angle; energy: E_t, E_r)."""
    rows = []
    for (sigma, E), group in stiffness.groupby(["sigma", "E"], sort=True):
        row = {"σ": f"{sigma:g}", "E (MPa)": f"{E / 1e6:g}", "seeds": int(group["seeds"].max())}
        for _, metric in group.iterrows():
            logarithmic = metric["scale"] == "log"
            name = SHORT.get(metric["metric"], "rate (1/s)")
            row[name] = g3(metric["mean"])
            row[f"{name.split(' ')[0]} {'÷' if logarithmic else '−'} 100 MPa (95 %)"] = interval_text(
                metric, logarithmic
            )
        for kind, rows_of_kind in group.groupby("kind"):
            agrees = rows_of_kind["agrees"] if "agrees" in rows_of_kind else pd.Series(dtype=object)
            shown = "–" if agrees.isna().any() or agrees.empty else ("yes" if agrees.astype(bool).all() else "no")
            row[f"{kind} agrees"] = shown
        rows.append(row)
    return pd.DataFrame(rows)


def stiffness_text(E: dict) -> str:
    if all(value is None for value in E.values()):
        return (
            "- Adopted stiffness: **not decided yet** (the stiffness check has not finished); no claim has a"
            " verdict until it is.\n"
        )
    reference = repro_claims.STIFFNESS_REFERENCE_E

    def shown(value) -> str:
        if value is None:
            return "not decided yet"
        why = (
            "no softer E agrees with it"
            if value == reference
            else f"the softest E that agrees with {reference / 1e6:g} MPa"
        )
        return f"**E = {value / 1e6:g} MPa** ({why})"

    return (
        f"- Adopted stiffness: {shown(E[repro_claims.MIXING])} for the mixing and bed claims, "
        f"{shown(E[repro_claims.ENERGY])} for the energy claims.\n"
    )


def blocks(kept: Path, table: pd.DataFrame, decided, claims_table, costs, figures) -> dict:
    found = {}
    cpu_h = table["cpu_time_s"].sum() / 3600 if len(table) else 0.0
    rate = decided.rate
    found["status"] = (
        f"- Kept runs: **{len(table)}** (`docs/repro/runs/`), {cpu_h:.1f} CPU hours "
        "(the CPU time of all its ranks, as each run recorded it).\n"
        f"- Headline rate statistic: `{rate}` (the least scatter between seeds in the stiffness check's runs, table"
        " below; it stays as chosen once the check has all its seeds).\n"
        + stiffness_text(decided.E)
        + f"- Beds at rest before rotation: {int((table['at_rest'] == 1).sum())} of {len(table)} runs' beds, after "
        f"{table['settle_time_s'].min():.2f}–{table['settle_time_s'].max():.2f} s of settling (`bed_info.json`).\n"
    )
    found["statistic"] = markdown(decided.scatter, {"pooled_log_sd": g3})
    found["stiffness"] = markdown(stiffness_display(decided.stiffness))
    claim_columns = ["claim", "figure", "statement", "contrast", "paper", "effect", "seeds", "ratio", "ratio_ci95_low"]
    claim_columns += ["ratio_ci95_high", "p_agree_holm", "p_small_holm", "power", "verdict"]
    if claims_table is None:
        found["claims"] = "No claim has a verdict yet: the stiffness check has not decided E."
    else:
        claims_table = claims_table.assign(
            paper=np.where(claims_table["paper_sign"] > 0, "rises", "falls"),
            effect=[f"{100 * (math.exp(e) - 1):.0f} %" for e in claims_table["effect_of_interest"]],
        )
        formats = {c: percent for c in ("ratio", "ratio_ci95_low", "ratio_ci95_high")}
        formats.update({c: g3 for c in ("p_agree_holm", "p_small_holm", "power")})
        found["claims"] = markdown(claims_table[claim_columns], formats)
    checks = ["tau_rate_per_s"] if rate != "tau_rate_per_s" else ["mixing_rate_per_s"]  # the other rate, beside it
    runs = table[
        ["name", "rotation_s", "t80_s", "t90_s", rate, *checks, "initial_packing_fraction", "angle_of_repose_deg"]
    ]
    runs = runs.assign(cpu_h=table["cpu_time_s"] / 3600, build=table["build"]) if len(table) else runs
    found["runs"] = markdown(runs, {c: g3 for c in runs.columns if c not in ("name", "build")})
    found["cost"] = markdown(costs, {"cpu_per_particle_step_s": g3, "E": g3})
    if repro_plan.COST_PROBE.exists():
        probes = pd.read_csv(repro_plan.COST_PROBE)
        found["cost"] += (
            "\n\nCost probes (`python -m mk.repro cost-probe`: 0.5 s of rotation of seed 1's bed at 5 MPa, np 2,"
            " the rotation's loop time × ranks over its particle-steps; `docs/repro/cost_probe.csv`):\n\n"
            + markdown(probes, {"cpu_per_particle_step_s": g3, "E": g3, "loop_s": g3})
        )
    found["window"] = window_text(table, kept)
    found["plan"] = plan_text(kept, table, decided)
    found["figures"] = "\n".join(f"![{path.stem}](repro/{path.name})" for path in figures) or "No figure yet."
    return found


def window_text(table: pd.DataFrame, kept: Path) -> str:
    """The steady window's check: the energies of every kept run that reaches both windows' ends, then the
    dump-based quantities of `window-check` (docs/repro/window_check.csv), if measured."""
    energies = repro_window.energies(table, kept)
    formats = {c: g3 for c in energies.columns if c != "runs"}
    text = "No kept run reaches both windows' ends." if energies.empty else markdown(energies, formats) + "\n"
    if repro_window.WINDOW_CHECK.exists():
        columns = ["run", "window", "start_s", "end_s", "frames", *repro_window.ENERGIES, "angle_of_repose_deg"]
        columns += ["wall_slip_ratio", "flowing_layer_share", "static_layer_share", "sliding_layer_share"]
        checked = pd.read_csv(repro_window.WINDOW_CHECK)[columns]
        text += "\nFrom the dumps (`python -m mk.repro window-check`, `docs/repro/window_check.csv`):\n\n" + markdown(
            checked, {c: g3 for c in columns if c not in ("run", "window", "frames")}
        )
    return text


def power_text(seeds: dict, power: float) -> str:
    per_point = ", ".join(f"{point.label()}: {n}" for point, n in seeds.items())
    runs = f"{sum(seeds.values())} runs (seeds per point, sized by `repro_plan.seed_allocation`: {per_point})"
    if power >= repro_plan.POWER:
        return f"{runs} give every headline claim a power of at least {repro_plan.POWER:g} (the least {power:.2f})"
    return (
        f"{runs}: with every seed there is, the weakest headline claim reaches a power of only {power:.2f} "
        f"(target {repro_plan.POWER:g})"
    )


def plan_text(kept: Path, table: pd.DataFrame, decided) -> str:
    """What the job list holds now and what it still needs (mk/repro_plan.py's estimate)."""
    plan = repro_plan.plan_table(repro_plan.job_list(kept), kept)
    left = plan[~plan["done"]]
    grid = repro_plan.plan_table(repro_plan.job_list(kept, grid=True), kept)
    lines = [
        f"- The job list (`python -m mk.repro plan`) holds {len(plan)} jobs: {int(plan['done'].sum())} kept, "
        f"{len(left)} to run, about {left['cpu_h'].sum():.0f} CPU hours (measured costs where kept runs or cost"
        " probes have them).",
    ]
    mixing = decided.E[repro_claims.MIXING]
    points = repro_claims.minimal_points()
    classes = repro_plan.class_scatter(table, decided.rate)
    measured = ", ".join(f"{name} {value:.3g}" for name, value in classes.items() if math.isfinite(value))
    if mixing is None:
        lines.append("- The minimal conclusive set joins the list once the stiffness check has chosen E.")
        if measured:
            costs = []
            for E in repro_jobs.STIFFNESS_E:
                seeds, power = repro_plan.planned_seeds(
                    kept, repro_plan.point_scatters(table, decided.rate, points, E), E
                )
                costs.append(f"{repro_plan.minimal_set_cpu_h(kept, E, seeds):.0f} at {E / 1e6:g} MPa")
            lines.append(
                f"- At the between-seed scatter measured so far (pooled log SD of `{decided.rate}`: {measured}), "
                + power_text(seeds, power)
                + f"; CPU hours still to run: about {', '.join(costs)}."
            )
    else:
        scatters = repro_plan.point_scatters(table, decided.rate, points, mixing)
        seeds, power = repro_plan.planned_seeds(kept, scatters, mixing)
        lines.append(
            f"- The minimal conclusive set runs at E = {mixing / 1e6:g} MPa, at the between-seed scatter of the kept "
            f"runs (pooled log SD of `{decided.rate}`: {measured}; a point's own where larger): "
            f"{power_text(seeds, power)}; about {repro_plan.minimal_set_cpu_h(kept, mixing, seeds):.0f} CPU hours of "
            "it are still to run."
        )
    grid_left = grid[~grid["done"]]
    lines.append(
        f"- With the rest of the paper's grid (`--grid`, 5 seeds per point, the Slurm array): {len(grid)} jobs, "
        f"about {grid_left['cpu_h'].sum():.0f} CPU hours still to run."
    )
    return "\n".join(lines)


def fill_page(page: str, generated: dict) -> str:
    """The page with each generated block replaced; a ValueError names a block the page lacks."""
    for name, text in generated.items():
        pattern = re.compile(rf"(<!-- generated:{name} -->\n).*?(<!-- /generated:{name} -->)", re.S)
        if not pattern.search(page):
            raise ValueError(f"the page has no <!-- generated:{name} --> block")
        page = pattern.sub(lambda m, text=text: m[1] + text.rstrip("\n") + "\n" + m[2], page)
    return page


def aggregate(kept: Path, out: Path, page: Path) -> dict:
    """Writes results.csv, rate_statistics.csv, stiffness.csv, claims.csv, cost.csv and the figures to out,
    and the generated blocks of page; returns what it decided (rate statistic, E)."""
    out.mkdir(parents=True, exist_ok=True)
    table = repro_analysis.results_table(kept)
    if table.empty:
        raise SystemExit(f"repro: no kept runs in {kept}")
    table.to_csv(out / "results.csv", index=False, float_format="%.6g")
    decided = repro_plan.decision(table)
    decided.scatter.to_csv(out / "rate_statistics.csv", index=False, float_format="%.6g")
    decided.stiffness.to_csv(out / "stiffness.csv", index=False, float_format="%.6g")
    claims_table = None
    if any(value is not None for value in decided.E.values()):
        claims_table = verdicts.verdict_table(repro_claims.claims(), table, decided.E, decided.rate)
        claims_table.to_csv(out / "claims.csv", index=False, float_format="%.6g")
    costs = cost_table(table)
    costs.to_csv(out / "cost.csv", index=False, float_format="%.6g")
    figures = repro_figures.write_figures(out, table, decided.rate, decided.E)
    generated = blocks(kept, table, decided, claims_table, costs, figures)
    page.write_text(fill_page(page.read_text(), generated))
    return dict(
        rate=decided.rate,
        E=decided.E,
        runs=len(table),
        figures=[p.name for p in figures],
        cpu_h=float(np.sum(table["cpu_time_s"]) / 3600),
    )
