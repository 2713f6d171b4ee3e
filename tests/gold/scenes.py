"""Gold self-tests: short scenes whose trajectories and forces are checked in (tests/gold/<scene>.csv)
and compared with a new run of the build on every `make test` (tests/liggghts/test_gold.py), within a
tolerance stated per quantity. `make rebaseline` runs every scene again, rewrites the files and prints
what moved.

Scenes: a spheroid pair head-on and oblique, blocky pairs (n = 4 and 8), a spheroid bouncing on a plane,
one in a turning analytic cylinder and in a turning mesh drum, a 40-particle periodic drum, and the stock
paths that patch 0003 (stock surface model on a primitive cylinder) and patch 0005 (stock hertz on
superquadric particles) touch. The error paths of patches 0006-0008 are pinned by their named tests
(liggghts_src_patch/patches/README.md).

    python tests/gold/scenes.py rebaseline [SCENE ...]     (make rebaseline)
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np
import pandas as pd

from mk.joblist import mpi_env

REPO = Path(__file__).resolve().parents[2]
GOLD = Path(__file__).resolve().parent
DECKS = REPO / "tests" / "decks"
LIGGGHTS = Path(os.environ.get("LIGGGHTS_BIN", REPO / "build" / "liggghts")).resolve()
STOCK = "model hertz tangential history surface superquadric"

# (relative, absolute) tolerance per quantity, by column-name prefix; a run on the same build repeats the
# file to the last digit, so these bound what a change of the code may move (round-off grows over a
# collision and faster in the drum)
TOLERANCES = {
    "step": (0.0, 0.0),
    "mass": (1e-12, 0.0),
    "position": (1e-9, 1e-12),  # m
    "velocity": (1e-7, 1e-9),  # m/s
    "angular": (1e-6, 1e-7),  # rad/s
    "force": (1e-6, 1e-9),  # N
}
# the drum's dumps carry 6 significant digits; its fill is chaotic (E changed by 1e-13 relative moves a
# particle by 1 mm), so the drum guards a build's digits and moves with any change of round-off: such a
# change is judged by the pair and wall scenes, which hold it to their tolerances
DRUM_TOLERANCES = {**TOLERANCES, "position": (2e-5, 1e-9), "velocity": (1e-3, 1e-5), "angular": (1e-2, 1e-3)}
QUANTITY = {
    "x": "position",
    "y": "position",
    "z": "position",
    "v": "velocity",
    "w": "angular",
    "omega": "angular",
    "f": "force",
    "mass": "mass",
    "step": "step",
    "id": "step",
    "type": "step",
}


def quantity(column: str) -> str:
    for prefix in sorted(QUANTITY, key=len, reverse=True):
        if column.startswith(prefix):
            return QUANTITY[prefix]
    raise ValueError(f"gold: no tolerance for column {column!r}")


TINY_DRUM = dict(
    model="addon",
    N=40,
    D=0.1,
    L=0.02,
    drum_wall="primitive",
    E=1e7,
    sigma=1.5,
    fill_time=0.15,  # the bed lands: contacts with each other and the wall
    settle_time=0.02,
    settle_max_time=0.02,
    revolutions=0.02,
    rpm=40,
    dump_every_s=0.01,
)

# name: (deck, a file of tests/decks/ or a path, variables, the file the deck writes, tolerances)
SCENES = {
    "spheroid_pair_head_on": ("in.addon_oblique", dict(angle=0, every=50), "trajectory.txt", TOLERANCES),
    "spheroid_pair_oblique": ("in.addon_oblique", dict(angle=30, every=50), "trajectory.txt", TOLERANCES),
    "blocky_pair_n4": ("in.addon_oblique", dict(n=4, angle=30, every=50), "trajectory.txt", TOLERANCES),
    "blocky_pair_n8": ("in.addon_oblique", dict(n=8, angle=30, every=50), "trajectory.txt", TOLERANCES),
    "stock_pair_0005": (
        "in.addon_oblique",
        dict(angle=30, every=50, contact_model=STOCK),
        "trajectory.txt",
        TOLERANCES,
    ),
    "wall_plane": ("in.addon_wall", dict(steps=6000, every=200, vx=0.05), "wall.txt", TOLERANCES),
    "wall_cylinder": ("in.addon_drum", dict(steps=6000, every=200), "drum.txt", TOLERANCES),
    "wall_mesh_drum": (
        "in.addon_drum",
        dict(steps=6000, every=200, mesh=1, meshfile=REPO / "meshes" / "drum_D100_L20_shell.stl"),
        "drum.txt",
        TOLERANCES,
    ),
    "stock_cylinder_0003": (
        "in.addon_drum",
        dict(steps=6000, every=200, contact_model=STOCK),
        "drum.txt",
        TOLERANCES,
    ),
    "drum_40_particles": (REPO / "inputs" / "in.drum_periodic", dict(TINY_DRUM, root=REPO), "dump", DRUM_TOLERANCES),
}


def run_scene(name: str, workdir: Path, np_ranks: int = 1, overrides: dict | None = None) -> pd.DataFrame:
    """Runs the scene in workdir (np 1 unless told; `overrides` replace or add deck variables) and returns
    its table: the deck's trajectory, or for a drum the last frame of its dumps sorted by id."""
    deck, variables, output, _ = SCENES[name]
    variables = {**variables, **(overrides or {})}
    if output == "dump":
        variables["out"] = workdir / "out"
    else:
        variables["out"] = workdir / output
    log = workdir / "log.liggghts"
    # DECKS / deck is deck itself when deck is an absolute path
    command = ["mpirun", "-np", str(np_ranks), str(LIGGGHTS), "-in", str(DECKS / deck), "-log", str(log)]
    for key, value in variables.items():
        command += ["-var", key, str(value)]
    proc = subprocess.run(command, cwd=workdir, env=mpi_env(), capture_output=True, text=True, timeout=300)
    if proc.returncode:
        raise RuntimeError(f"gold scene {name}: LIGGGHTS exited {proc.returncode}:\n{proc.stdout[-2000:]}")
    if output == "dump":
        from postprocess.readers import read_frames

        frame = read_frames(sorted((workdir / "out").glob("dump.*.txt")))[-1]
        columns = ["id", "x", "y", "z", "vx", "vy", "vz", "omegax", "omegay", "omegaz", "mass"]
        return frame.atoms[columns].sort_values("id").reset_index(drop=True)
    table = pd.read_csv(workdir / output, sep=r"\s+", header=0)  # fix print's title line
    table.columns = [column.lstrip("#") for column in table.columns]
    return table


def differences(new: pd.DataFrame, old: pd.DataFrame, tolerances: dict) -> list[str]:
    """What moved beyond its tolerance, one line per column: the largest deviation and where."""
    if list(new.columns) != list(old.columns) or len(new) != len(old):
        return [f"layout: {len(new)} rows of {list(new.columns)}, gold has {len(old)} rows of {list(old.columns)}"]
    found = []
    for column in new.columns:
        rel, tol_abs = tolerances[quantity(column)]
        a, b = new[column].to_numpy(float), old[column].to_numpy(float)
        excess = np.abs(a - b) - (tol_abs + rel * np.abs(b))
        if np.any(excess > 0) or np.any(np.isnan(a) != np.isnan(b)):
            k = int(np.nanargmax(excess))
            found.append(f"{column}: row {k} is {a[k]:.12g}, gold {b[k]:.12g} (tolerance {rel:g} rel + {tol_abs:g})")
    return found


def gold_path(name: str) -> Path:
    return GOLD / f"{name}.csv"


def rebaseline(names: list[str]) -> None:
    """Runs the scenes, prints what moved against the files, and rewrites them."""
    for name in names or list(SCENES):
        with tempfile.TemporaryDirectory() as folder:
            table = run_scene(name, Path(folder))
        path = gold_path(name)
        if path.exists():
            moved = differences(table, pd.read_csv(path), {k: (0.0, 0.0) for k in TOLERANCES})
            print(f"{name}: " + ("unchanged" if not moved else f"{len(moved)} column(s) moved"))
            for line in moved:
                print(f"  {line}")
        else:
            print(f"{name}: new")
        table.to_csv(path, index=False, float_format="%.17g")


if __name__ == "__main__":
    if len(sys.argv) < 2 or sys.argv[1] != "rebaseline":
        sys.exit(__doc__)
    rebaseline(sys.argv[2:])
