"""run_info.json: what a drum run resolved, written by the decks (inputs/lib/run_info.in) next to their
dumps at the start of each rotation: dt, rpm, sigma, model, D, particles and every other -var value.
The one reader of it; an analysis that needs a run's value takes it from here."""

from __future__ import annotations

import json
import math
from collections.abc import Iterable
from pathlib import Path

RUN_INFO = "run_info.json"
SCHEMA = 1  # the layout lib/run_info.in writes


def read_run_info(path: str | Path) -> dict:
    """The record in `path` (a run_info.json, or the folder that holds one); a ValueError names the
    file when it is missing, not JSON, not an object or of another schema."""
    path = Path(path)
    path = path / RUN_INFO if path.is_dir() else path
    try:
        info = json.loads(path.read_text())
    except FileNotFoundError:
        raise ValueError(f"{path}: no such file") from None
    except json.JSONDecodeError as err:
        raise ValueError(f"{path}: not JSON ({err})") from None
    if not isinstance(info, dict):
        raise ValueError(f"{path}: expected a JSON object")
    if info.get("schema") != SCHEMA:
        raise ValueError(f"{path}: schema {info.get('schema')!r}, this reader knows {SCHEMA}")
    return info


def positive(info: dict, key: str, path: str | Path) -> float:
    """info[key] as a positive finite number; a ValueError names the file and the key."""
    if key not in info:
        raise ValueError(f"{path}: no '{key}'")
    value = info[key]
    if isinstance(value, bool) or not isinstance(value, int | float) or not (math.isfinite(value) and value > 0):
        raise ValueError(f"{path}: {key} must be a positive number, got {value!r}")
    return float(value)


def run_info_dt(path: str | Path) -> float:
    """The time step a run recorded, s."""
    return positive(read_run_info(path), "dt", path)


def beside(dump_paths: Iterable[str | Path]) -> dict[Path, dict | None]:
    """The run_info.json of each folder of the dumps (None where there is none)."""
    folders = sorted({Path(path).parent for path in dump_paths})
    return {
        folder / RUN_INFO: read_run_info(folder / RUN_INFO) if (folder / RUN_INFO).exists() else None
        for folder in folders
    }
