"""LIGGGHTS's own example decks, run on a build and compared with the thermo output of a stock build.

The decks come from the unpacked LIGGGHTS tree (`examples/LIGGGHTS/Tutorials_public/`, never committed).
Each is run as written except for the edits below, which change what is printed and how long it runs,
never the physics:
- `dump` and `shell` lines are dropped (no VTK files, no `post/` folder);
- thermo floats are printed with 15 significant digits (`thermo_modify format float %.15g`), so a
  comparison sees every digit a change could move;
- the deck's run lengths are shortened where the EXAMPLES table says so, to keep `make test` short.

The checked-in references (`tests/stock_examples/<name>.csv`) are the thermo tables of a stock build:
LIGGGHTS 3.8.0 with only the two toolchain patches without which it does not compile (0001, 0002) and
without the add-on (`make stock-reference` builds it in build/stock/ and rewrites them).

    python tests/stock_examples/examples.py reference LIGGGHTS_BIN    (make stock-reference)
"""

from __future__ import annotations

import re
import subprocess
import sys
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

import pandas as pd

from mk.joblist import mpi_env

REPO = Path(__file__).resolve().parents[2]
HERE = Path(__file__).resolve().parent
TUTORIALS = REPO / "build" / "LIGGGHTS-PUBLIC-3.8.0" / "examples" / "LIGGGHTS" / "Tutorials_public"
# wall-clock columns: they differ from run to run on any build
UNTIMED = ("CPU", "cpu")


@dataclass(frozen=True)
class Example:
    deck: str  # relative to Tutorials_public
    variables: dict[str, str] = field(default_factory=dict)
    # (pattern, replacement) applied to the deck's text, each required to match once
    shorten: tuple[tuple[str, str], ...] = ()


EXAMPLES = {
    # stock superquadric contact (hertz, history, epsd2 rolling friction) and six primitive planes
    "superquadric_particle_particle": Example(
        "superquadric/in.particle_particle",
        {"blockiness1": "6", "blockiness2": "3", "angle": "0.4"},
    ),
    # spheres grown by fix adapt in a box of primitive planes
    "packing": Example("packing/in.packing"),
    # a pour into a primitive zcylinder: the stock wall path that patch 0003 edits
    "contact_models_new": Example(
        "contactModels/in.newModels",
        shorten=((r"run\s+50000 upto", "run 25000 upto"),),
    ),
}


def edited_deck(example: Example) -> str:
    """The example's deck with the edits of this module's docstring."""
    text = (TUTORIALS / example.deck).read_text()
    for pattern, replacement in example.shorten:
        text, count = re.subn(pattern, replacement, text)
        if count != 1:
            raise ValueError(f"{example.deck}: {pattern!r} matched {count} times, not once")
    lines = []
    for line in text.splitlines():
        command = line.split()[0] if line.split() else ""
        if command in ("dump", "shell"):
            continue
        lines.append(line)
        if command == "thermo_style":
            lines.append("thermo_modify format float %.15g")
    return "\n".join(lines) + "\n"


def thermo_tables(log: str) -> pd.DataFrame:
    """Every thermo block of a LIGGGHTS log, one table of strings as printed, with a `run` column counting
    the blocks. Lines inside a block that are not thermo rows (insertion INFO lines, say) are left out."""
    blocks = re.findall(r"^\s*(Step\s.*?)^Loop time", log, flags=re.MULTILINE | re.DOTALL)
    if not blocks:
        raise ValueError("the log holds no thermo block")
    tables = []
    for index, block in enumerate(blocks):
        header, *lines = block.splitlines()
        columns = header.split()
        rows = [line.split() for line in lines]
        rows = [row for row in rows if len(row) == len(columns) and row[0].isdigit()]
        table = pd.DataFrame(rows, columns=columns)
        tables.append(table.drop(columns=[c for c in UNTIMED if c in table]).assign(run=str(index)))
    return pd.concat(tables, ignore_index=True)


def run_example(name: str, liggghts: Path, workdir: Path, timeout: float = 600) -> pd.DataFrame:
    """Run one example on `liggghts` (np 1) in `workdir`; its thermo table as printed (strings)."""
    example = EXAMPLES[name]
    deck = workdir / f"in.{name}"
    deck.write_text(edited_deck(example))
    command = ["mpirun", "-np", "1", str(liggghts), "-in", deck.name, "-log", "log.liggghts", "-echo", "none"]
    for key, value in example.variables.items():
        command += ["-var", key, value]
    proc = subprocess.run(command, cwd=workdir, env=mpi_env(), capture_output=True, text=True, timeout=timeout)
    if proc.returncode != 0:
        raise RuntimeError(f"{name} exited {proc.returncode}:\n{proc.stdout[-2000:]}\n{proc.stderr[-1000:]}")
    return thermo_tables((workdir / "log.liggghts").read_text())


def reference_path(name: str) -> Path:
    return HERE / f"{name}.csv"


def read_reference(name: str) -> pd.DataFrame:
    return pd.read_csv(reference_path(name), dtype=str)


def write_references(liggghts: Path, names: list[str]) -> None:
    for name in names:
        with tempfile.TemporaryDirectory() as tmp:
            table = run_example(name, liggghts, Path(tmp))
        table.to_csv(reference_path(name), index=False)
        print(f"{name}: {len(table)} thermo rows from {liggghts}")


if __name__ == "__main__":
    if len(sys.argv) < 3 or sys.argv[1] != "reference":
        sys.exit("usage: examples.py reference LIGGGHTS_BIN [EXAMPLE ...]")
    write_references(Path(sys.argv[2]).resolve(), sys.argv[3:] or sorted(EXAMPLES))
