"""Handlers of the command-line commands (:mod:`postprocess.cli` parses the arguments): each reads
its inputs, runs the analysis and prints or writes its output in the format the README states."""

from __future__ import annotations

import math
import sys

import pandas as pd

from .energy import KineticEnergy, mean_over_window, steady_energy_means, steady_frames, steady_window
from .geometry import default_cell_size
from .lacey import LaceyIndex, SpeciesSelection, lacey_versus_cell_size
from .mixing_rate import LACEY_LEVELS, PAPER_I0, PAPER_IF, MixingRateFit, time_to_level
from .packing import PackingFraction, c0_periodic_axes, settled_bed_box
from .paraview import write_collection
from .plots import plot_energy, plot_parameter_study, plot_velocity_field
from .readers import expand_paths, read_frames
from .report import RunDescription, write_demo_report
from .repose import ReposeAngle, mean_ci95
from .run_info import beside, positive, read_run_info
from .velocity import LAYERS, VelocityField, sliding_layer, wall_slip


def _note(message: str) -> None:
    print(message, file=sys.stderr)


def _species_selection(args) -> SpeciesSelection:
    colour_map = None
    if args.colour_map:
        table = pd.read_csv(args.colour_map)
        if not {"id", "species"} <= set(table.columns):
            raise ValueError(f"{args.colour_map}: colour map needs columns id,species")
        colour_map = dict(zip(table["id"], table["species"], strict=True))
    labels = tuple(args.species) if args.species else None
    return SpeciesSelection(args.species_column, labels, colour_map)


def _cell_size(args, frames) -> float:
    if args.cell is not None:
        return args.cell
    cell = default_cell_size(frames[0])
    _note(f"cell size {cell:.6g} m (3 volume-equivalent diameters; set with --cell)")
    return cell


def _lacey_keywords(args) -> dict:
    return {
        "axis": args.axis,
        "grid": args.grid,
        "min_per_cell": args.min_per_cell,
        "species": _species_selection(args),
    }


def _recorded_dt(args) -> float | None:
    """--dt, else the dt the run_info.json beside the dumps records (all dumps from one run's folder),
    with a note saying so; None when neither gives one."""
    if args.dt is not None:
        return args.dt
    records = beside(expand_paths(args.dumps))
    if len(records) != 1:
        return None
    path, info = next(iter(records.items()))
    if info is None:
        return None
    dt = positive(info, "dt", path)
    _note(f"dt {dt:g} s from {path} (give --dt to override)")
    return dt


# ------------------------------------------------------------------ commands


def run_lacey(args) -> None:
    args.dt = _recorded_dt(args)
    frames = read_frames(args.dumps)
    table = LaceyIndex(frames, _cell_size(args, frames), **_lacey_keywords(args)).run().results
    for step, lacey in zip(table["step"], table["lacey"], strict=True):
        print(f"{step:d} {lacey:.6f}")
    if args.csv:
        columns = ["step", "lacey"]
        if args.dt is not None:
            table["time"] = table["step"] * args.dt
            columns.insert(1, "time")
        table[columns].to_csv(args.csv, index=False)


def run_sensitivity(args) -> None:
    frames = read_frames(args.dumps)
    table = lacey_versus_cell_size(frames, args.cells, **_lacey_keywords(args))
    print(table[["step", "cell", "lacey", "cells", "mean_per_cell"]].to_string(index=False))


def run_mixing_rate(args) -> None:
    table = pd.read_csv(args.csv)
    if "lacey" not in table.columns:
        raise ValueError(f"{args.csv}: no 'lacey' column")
    if "time" in table.columns:
        time = table["time"]
    elif args.dt is not None and "step" in table.columns:
        time = table["step"] * args.dt
    else:
        raise ValueError(f"{args.csv}: no 'time' column; give --dt to convert 'step' to time")
    if args.free and (args.fix_i0 is not None or args.fix_if is not None):
        raise ValueError("--free fits I0 and If; it cannot be combined with --fix-i0 / --fix-if")
    fixed = (
        {"fix_i0": args.fix_i0, "fix_if": args.fix_if}
        if args.free or args.fix_i0 is not None or args.fix_if is not None
        else {"fix_i0": PAPER_I0, "fix_if": PAPER_IF}
    )
    fit = (
        MixingRateFit(
            time,
            table["lacey"],
            t0=args.t0,
            window=args.window,
            bootstrap_samples=args.bootstrap,
            block_frames=args.block_frames,
            **fixed,
        )
        .run()
        .results
    )
    interval, method = fit.ci95, "student-t (independent residuals)"
    if fit.ci95_bootstrap is not None:
        interval, method = (
            fit.ci95_bootstrap,
            f"moving-block bootstrap, {args.bootstrap} samples, blocks of {fit.block_frames} frames",
        )
    print(f"mixing_rate_per_s {fit.rate:.6g}")
    print(f"ci95_per_s {interval[0]:.6g} {interval[1]:.6g}")
    print(f"ci95_method {method}")
    print(f"ci95_iid_per_s {fit.ci95[0]:.6g} {fit.ci95[1]:.6g}")
    print(f"i0 {fit.i0:.6g} {'fixed' if fixed['fix_i0'] is not None else 'fitted'}")
    print(f"i_final {fit.i_final:.6g} {'fixed' if fixed['fix_if'] is not None else 'fitted'}")
    print(f"dof {fit.dof}")
    print(f"residual_std {fit.residual_std:.3g}")
    print(f"residual_lag1 {fit.residual_lag1:.3g}")
    print(f"fit_window_s {fit.window[0]:.6g} {fit.window[1]:.6g}")
    rotating = time >= args.t0
    for level in LACEY_LEVELS:
        reached = time_to_level(time[rotating] - args.t0, table["lacey"][rotating], level)
        print(f"time_to_M{round(100 * level)}_s {'never' if math.isnan(reached) else f'{reached:.6g}'}")


def run_energy(args) -> None:
    args.dt = _recorded_dt(args)
    if args.window and args.dt is None:
        raise ValueError("--window needs --dt")
    if args.steady_window and (args.dt is None or args.window):
        raise ValueError("--steady-window needs --dt and replaces --window")
    energies = KineticEnergy(read_frames(args.dumps), dt=args.dt, t0=args.t0).run().results
    print(energies.to_string(index=False))
    if args.window:
        means = mean_over_window(energies, *args.window)
        print(
            f"mean over {args.window[0]:g}-{args.window[1]:g} s: "
            + " ".join(f"{name}={value:.6g}" for name, value in means.items())
        )
    if args.steady_window:
        steady = steady_energy_means(energies[energies["time"] >= 0.0])
        start, end = steady["energy_window_s"]
        print(
            f"mean over {start:g}-{end:g} s ({steady['energy_window_rule']}): "
            f"translational={steady['mean_translational_energy_J']:.6g} "
            f"rotational={steady['mean_rotational_energy_J']:.6g}"
        )
    if args.csv:
        energies.to_csv(args.csv, index=False)
    if args.plot:
        plot_energy(energies, args.plot)


def run_repose(args) -> None:
    args.dt = _recorded_dt(args)
    angles = (
        ReposeAngle(
            read_frames(args.dumps),
            axis=args.axis,
            bin_width=args.bin_width,
            chord_fraction=args.chord_fraction,
            dt=args.dt,
            t0=args.t0,
        )
        .run()
        .results
    )
    print(angles.to_string(index=False))
    if args.after is not None:
        if args.dt is None:
            raise ValueError("--after needs --dt")
        angles = angles[angles["time"] >= args.after]
    mean, low, high = mean_ci95(angles["angle_deg"])
    print(f"mean angle_deg {mean:.4g} (95 % interval {low:.4g}-{high:.4g}, {len(angles)} frames)")
    if args.csv:
        angles.to_csv(args.csv, index=False)


def _velocity_frames(args, frames) -> list:
    """The steady frames (energy.steady_window, or from --steady-after) with --dt; all frames without."""
    if args.dt is None:
        if args.steady_after is not None:
            raise ValueError("--steady-after needs --dt")
        _note(f"averaging all {len(frames)} frames (no --dt: the start-up is included)")
        return frames
    last = max(frame.step for frame in frames) * args.dt - args.t0
    start, end, rule = steady_window(last)
    if args.steady_after is not None:
        start, end, rule = args.steady_after, last, "--steady-after"
    steady = steady_frames(frames, args.dt, args.t0, (start, end))
    _note(f"averaging {len(steady)} frames at {start:g}-{end:g} s of rotation ({rule})")
    return steady


def run_velocity(args) -> None:
    args.dt = _recorded_dt(args)
    frames = _velocity_frames(args, read_frames(args.dumps))
    field = (
        VelocityField(
            frames,
            rpm=args.rpm,
            radius=args.radius,
            cell=_cell_size(args, frames),
            axis=args.axis,
            centre=args.centre,
            wall_tolerance=args.wall_tolerance,
            static_fraction=args.static_fraction,
        )
        .run()
        .results
    )
    total = sum(field.layer_areas.values())
    print("layer area_m2 fraction")
    for layer in LAYERS:
        area = field.layer_areas[layer]
        print(f"{layer} {area:.6g} {area / total:.4f}")
    drum = {"rpm": args.rpm, "radius": args.radius, "axis": args.axis, "centre": args.centre}
    try:
        layer = sliding_layer(frames, thresholds=args.depth_thresholds, **drum)
        print(f"surface_speed_m_per_s {layer.surface_speed:.6g}")
        print(f"zero_velocity_depth_m {layer.zero_velocity_depth:.6g}")
        for threshold, depth in layer.depths.items():
            print(f"sliding_layer_depth_m {threshold:g} {depth:.6g}")
        print(f"sliding_layer_angle_deg {layer.angle_deg:.4g}")
    except ValueError as err:
        _note(f"no sliding-layer profile: {err}")
    try:
        print(f"wall_slip_ratio {wall_slip(frames, **drum)['wall_slip_ratio']:.4g}")
    except ValueError as err:
        _note(f"no wall-slip ratio: {err}")
    if args.csv:
        field.cells.to_csv(args.csv, index=False)
    if args.plot:
        plot_velocity_field(field, args.plot)


def run_packing(args) -> None:
    frames = read_frames(args.dumps)
    periods = {axis: (lo, hi) for axis, lo, hi in args.period or []}
    options = {"samples_log2": args.samples_log2, "seed": args.seed, "periodic_bounds": periods}
    if args.drum_radius is None:
        table = PackingFraction(frames, args.box, periodic=args.periodic, **options).run().results
    else:  # C0: each frame in the control box inside its settled bed, the drum axis periodic
        rows = []
        for frame in frames:
            axial = periods.get(args.axis)
            box = settled_bed_box(frame, args.drum_radius, args.axis, args.centre, args.margin, axial)
            _note(f"step {frame.step}: control box " + " ".join(f"{value:.6g}" for value in box))
            periodic = args.periodic if args.periodic is not None else c0_periodic_axes(frame, args.axis)
            rows.append(PackingFraction([frame], box, periodic=periodic, **options).run().results)
        table = pd.concat(rows, ignore_index=True)
    for step, packing in zip(table["step"], table["packing"], strict=True):
        print(f"{step:d} {packing:.6f}")
    if args.csv:
        table.to_csv(args.csv, index=False)


def run_plot_parameter(args) -> None:
    table = pd.read_csv(args.table)
    wanted = [name for name in (args.x, args.y, args.lower, args.upper, args.group) if name]
    missing = [name for name in wanted if name not in table.columns]
    if missing:
        raise ValueError(f"{args.table}: no column(s) {', '.join(missing)}")
    plot_parameter_study(table, args.x, args.y, args.out, args.lower, args.upper, args.group)


def _recorded_run(args) -> tuple[dict, str]:
    """The run_info.json that demo-report takes its defaults from: --run-info, else the one beside the
    dumps (all dumps in one folder); ({}, "") without one."""
    if args.run_info:
        return read_run_info(args.run_info), args.run_info
    found = {path: info for path, info in beside(expand_paths(args.dumps)).items() if info is not None}
    if len(found) == 1:
        path, info = next(iter(found.items()))
        return info, str(path)
    return {}, ""


def run_description(args) -> RunDescription:
    """demo-report's run: each value from its option, else from the run's run_info.json; a ValueError
    names what neither gives."""
    info, source = _recorded_run(args)
    given = dict(model=args.model, rpm=args.rpm, sigma=args.sigma, dt=args.dt, drum_radius=args.drum_radius)
    recorded = dict(model=info.get("model"), rpm=info.get("rpm"), sigma=info.get("sigma"), dt=info.get("dt"))
    recorded["drum_radius"] = 0.5 * info["D"] if isinstance(info.get("D"), int | float) else None
    values = {key: given[key] if given[key] is not None else recorded[key] for key in given}
    missing = [key for key in ("model", "rpm", "sigma", "dt") if values[key] is None]
    if missing:
        where = f"nor {source} has them" if source else "and no run_info.json is beside the dumps"
        raise ValueError(f"demo-report: give --{' --'.join(m.replace('_', '-') for m in missing)} ({where})")
    if args.dt is None:  # the recorded one, checked
        values["dt"] = positive(info, "dt", source)
    return RunDescription(wall_time=args.wall_time, t0=args.t0, **values)


def run_demo_report(args) -> None:
    frames = read_frames(args.dumps)
    run = run_description(args)
    summary = write_demo_report(
        frames,
        args.out,
        run,
        cell=_cell_size(args, frames),
        axis=args.axis,
        species=_species_selection(args),
        min_per_cell=args.min_per_cell,
        fit_window=args.fit_window,
        bootstrap_samples=args.bootstrap,
    )
    for note in summary["notes"]:
        _note(f"note: {note}")
    print(
        f"wrote {args.out}: mixing rate {summary['mixing_rate_per_s']:.4g} 1/s (I0 = 0, If = 1), "
        f"final Lacey {summary['final_lacey']:.4f}"
    )


def run_paraview(args) -> None:
    collection = write_collection(args.dumps, args.out, args.dt)
    for note in collection["notes"]:
        _note(f"note: {note}")
    times = collection["times"]
    print(
        f"wrote {collection['pvd']}: {len(times)} frame(s), t = {times[0]:.6g} to {times[-1]:.6g} s "
        f"(dt {collection['dt']:.6g} s, {collection['dt_source']})"
    )
