"""The progress lines of the project's decks (inputs/lib/progress.in) as a table.

A line reads ``rotate:    134694  41.2 % t   4.0000 s ETA     3.1 min atoms   1000 E_t 1.2e-04 J E_r
1.8e-05 J``: stage, step, percent of the stage, simulated seconds into it, minutes left (-1: not yet
known), particles, translational and rotational kinetic energy.
"""

from __future__ import annotations

import re

import pandas as pd

NUMBER = r"[-+0-9.eE]+|-?nan|-?inf"
PROGRESS_LINE = re.compile(
    rf"^(?P<stage>[a-z]+):\s+(?P<step>\d+)\s+(?P<percent>{NUMBER}) % t\s+(?P<t>{NUMBER}) s"
    rf" ETA\s+(?P<eta_min>{NUMBER}) min atoms\s+(?P<atoms>\d+)"
    rf" E_t (?P<ke_trans>{NUMBER}) J E_r (?P<ke_rot>{NUMBER}) J\s*$",
    re.MULTILINE,
)
COLUMNS = ["stage", "step", "percent", "t", "eta_min", "atoms", "ke_trans", "ke_rot"]


def read_progress(text: str) -> pd.DataFrame:
    """Every progress line of a LIGGGHTS screen or log text, in order (a run's first line repeats the last
    line of the run before it), with numeric columns; an empty table if there is none."""
    rows = [match.groupdict() for match in PROGRESS_LINE.finditer(text)]
    table = pd.DataFrame(rows, columns=COLUMNS)
    return table.astype({column: "int64" if column in ("step", "atoms") else "float64" for column in COLUMNS[1:]})
