"""LIGGGHTS data files of superquadric beds (``atom_style superquadric`` and ``superquadric/midway``), so that
beds can be built from arrays outside LIGGGHTS and read back: :func:`write_bed` writes what ``read_data``
needs, :func:`read_bed` reads what ``write_data`` writes.

Sections (liggghts_src_patch/patches/0009):
- ``Atoms``: ``id type density shapex shapey shapez blockiness1 blockiness2 x y z quatw quati quatj quatk``,
  optionally followed by the image flags ``ix iy iz``;
- ``Velocities``: ``id vx vy vz omegax omegay omegaz angmomx angmomy angmomz``. LIGGGHTS integrates the
  angular momentum (in the world frame), so it is written beside omega; a data file holds no contact history.
Numbers are written with 17 significant digits, so a double reads back exactly.
"""

from __future__ import annotations

import io
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

ATOM_COLUMNS = "id type density shapex shapey shapez blockiness1 blockiness2 x y z quatw quati quatj quatk".split()
IMAGE_COLUMNS = ("ix", "iy", "iz")
VELOCITY_COLUMNS = "id vx vy vz omegax omegay omegaz angmomx angmomy angmomz".split()
INTEGER_COLUMNS = ("id", "type", *IMAGE_COLUMNS)


class DataFileError(ValueError):
    """A bed that LIGGGHTS would refuse, or a data file this module cannot read."""


@dataclass
class Bed:
    """Per-atom arrays of a superquadric bed, one row per particle, and its box ((3, 2): lo, hi per axis)."""

    box: np.ndarray
    positions: np.ndarray
    shapes: np.ndarray  # semi-axes a, b, c
    blockiness: np.ndarray  # n1, n2
    quaternions: np.ndarray  # w, i, j, k
    density: np.ndarray
    types: np.ndarray | None = None  # default 1
    ids: np.ndarray | None = None  # default 1..N
    velocities: np.ndarray | None = None
    omega: np.ndarray | None = None
    angmom: np.ndarray | None = None  # world frame, as atom->angmom
    images: np.ndarray | None = None
    atom_types: int | None = None  # the box's number of types (default: the largest type)

    def __len__(self) -> int:
        return len(self.positions)


def _array(name: str, values, rows: int, width: int | None) -> np.ndarray:
    array = np.asarray(values, dtype=float)
    if width is None:
        array = np.broadcast_to(array, (rows,)) if array.ndim == 0 else array
        expected = (rows,)
    else:
        expected = (rows, width)
    if array.shape != expected:
        raise DataFileError(f"{name}: shape {array.shape}, expected {expected} (one row per particle)")
    if not np.all(np.isfinite(array)):
        row = int(np.argwhere(~np.isfinite(array))[0][0])
        raise DataFileError(f"{name}: particle {row} has a non-finite value {array[row]!r}")
    return array


def _checked(bed: Bed) -> dict[str, np.ndarray]:
    """The bed's columns, validated as LIGGGHTS's read_data and the add-on would (a message names the bad value)."""
    n = len(bed.positions)
    if n == 0:
        raise DataFileError("the bed has no particles")
    box = _array("box", bed.box, 3, 2)
    if not np.all(box[:, 1] > box[:, 0]):
        raise DataFileError(f"box: each axis needs lo < hi, got {box.tolist()}")
    out = {"x": _array("positions", bed.positions, n, 3)}
    outside = np.any((out["x"] < box[:, 0]) | (out["x"] > box[:, 1]), axis=1)
    if outside.any():
        row = int(np.flatnonzero(outside)[0])
        raise DataFileError(f"positions: particle {row} at {out['x'][row].tolist()} is outside the box")
    shapes = _array("shapes", bed.shapes, n, 3)
    if np.any(shapes <= 0):
        raise DataFileError(f"shapes: particle {int(np.argwhere(shapes <= 0)[0][0])} has a semi-axis <= 0")
    blockiness = _array("blockiness", bed.blockiness, n, 2)
    bad = (blockiness < 2) | (blockiness > 10)
    if bad.any():
        row = int(np.argwhere(bad)[0][0])
        raise DataFileError(f"blockiness: particle {row} has {blockiness[row].tolist()}, each must be in [2, 10]")
    quaternions = _array("quaternions", bed.quaternions, n, 4)
    norms = np.linalg.norm(quaternions, axis=1)
    if np.any(norms == 0):
        raise DataFileError(f"quaternions: particle {int(np.flatnonzero(norms == 0)[0])} has the zero quaternion")
    density = _array("density", bed.density, n, None)
    if np.any(density <= 0):
        raise DataFileError(f"density: particle {int(np.flatnonzero(density <= 0)[0])} has a density <= 0")
    ids = np.arange(1, n + 1) if bed.ids is None else np.asarray(bed.ids)
    types = np.ones(n, dtype=int) if bed.types is None else np.asarray(bed.types)
    for name, values in (("ids", ids), ("types", types)):
        if values.shape != (n,) or not np.issubdtype(values.dtype, np.integer) or np.any(values < 1):
            raise DataFileError(f"{name}: needs {n} integers >= 1")
    if len(np.unique(ids)) != n:
        raise DataFileError("ids: every particle needs its own id")
    if bed.atom_types is not None and bed.atom_types < types.max():
        raise DataFileError(f"atom_types: {bed.atom_types} is fewer than the largest type, {types.max()}")
    out.update(id=ids, type=types, shape=shapes, blockiness=blockiness, density=density)
    # normalised as read_data does (patch 0009): a quaternion already unit to round-off keeps its bits
    unit = np.abs(np.sum(quaternions**2, axis=1) - 1.0) <= 1e-15
    out["quat"] = np.where(unit[:, None], quaternions, quaternions / norms[:, None])
    if bed.images is not None:
        images = np.asarray(bed.images)
        if images.shape != (n, 3) or not np.issubdtype(images.dtype, np.integer):
            raise DataFileError(f"images: needs ({n}, 3) integers")
        out["image"] = images
    motion = {"velocities": bed.velocities, "omega": bed.omega, "angmom": bed.angmom}
    if any(value is not None for value in motion.values()):
        for name, value in motion.items():
            out[name] = np.zeros((n, 3)) if value is None else _array(name, value, n, 3)
        spinning = np.any(out["omega"] != 0, axis=1) & np.all(out["angmom"] == 0, axis=1)
        if spinning.any():
            raise DataFileError(
                f"angmom: particle {int(np.flatnonzero(spinning)[0])} has an omega but no angular momentum; "
                "LIGGGHTS integrates the angular momentum, so give both (as write_data does)"
            )
    return out


def _rows(table: np.ndarray, integer_columns: int) -> str:
    """Rows with the leading integer columns as integers and the rest with 17 significant digits."""
    text = io.StringIO()
    formats = ["%d"] * integer_columns + ["%.16e"] * (table.shape[1] - integer_columns)
    np.savetxt(text, table, fmt=formats)
    return text.getvalue()


def write_bed(path: str | Path, bed: Bed) -> Path:
    """Writes the bed as a data file that ``read_data`` reads with ``atom_style superquadric`` (or
    ``superquadric/midway``); the atom types are 1..max(types)."""
    columns = _checked(bed)
    path = Path(path)
    box = np.asarray(bed.box, dtype=float)
    header = [
        "LIGGGHTS data file of a superquadric bed (postprocess.datafile)",
        "",
        f"{len(bed)} atoms",
        f"{bed.atom_types or int(columns['type'].max())} atom types",
        "",
        *(f"{lo:.16e} {hi:.16e} {axis}lo {axis}hi" for (lo, hi), axis in zip(box, "xyz", strict=True)),
        "",
        "Atoms",
        "",
    ]
    atoms = np.column_stack(
        [
            columns["id"],
            columns["type"],
            columns["density"],
            columns["shape"],
            columns["blockiness"],
            columns["x"],
            columns["quat"],
        ]
    )
    body = _rows(atoms, 2)
    if "image" in columns:  # the image flags go after the quaternion, as integers
        body = "".join(
            f"{line} {' '.join(str(int(v)) for v in image)}\n"
            for line, image in zip(body.splitlines(), columns["image"], strict=True)
        )
    text = "\n".join(header) + "\n" + body
    if "velocities" in columns:
        motion = np.column_stack([columns["id"], columns["velocities"], columns["omega"], columns["angmom"]])
        text += "\nVelocities\n\n" + _rows(motion, 1)
    path.write_text(text)
    return path


def _sections(text: str, source: str) -> tuple[list[str], dict[str, list[str]]]:
    """The header lines and the body lines of each section (``Atoms``, ``Velocities``, ...)."""
    header, sections, current = [], {}, None
    for raw in text.splitlines()[1:]:  # the first line is the title
        line = raw.split("#", 1)[0].strip()
        if not line:
            continue
        if line[0].isalpha():  # a section keyword: Atoms, Velocities, Pair Coeffs, ...
            current = line.split()[0]
            sections[current] = []
        elif current is None:
            header.append(line)
        else:
            sections[current].append(line)
    if "Atoms" not in sections:
        raise DataFileError(f"{source}: no Atoms section")
    return header, sections


def _table(lines: list[str], columns: list[str], section: str, source: str) -> pd.DataFrame:
    table = pd.read_csv(io.StringIO("\n".join(lines)), sep=r"\s+", header=None, dtype=float)
    if table.shape[1] != len(columns):
        raise DataFileError(
            f"{source}: the {section} section has {table.shape[1]} columns, expected {len(columns)} "
            f"({' '.join(columns)})"
        )
    table.columns = columns
    for column in INTEGER_COLUMNS:
        if column in table:
            table[column] = table[column].astype(int)
    return table


def read_bed(path: str | Path) -> Bed:
    """Reads a data file of a superquadric bed (as ``write_data`` or :func:`write_bed` writes it)."""
    path = Path(path)
    header, sections = _sections(path.read_text(), str(path))
    box, atom_types = np.zeros((3, 2)), None
    for line in header:
        words = line.split()
        if words[1:3] == ["atom", "types"]:
            atom_types = int(words[0])
        for k, axis in enumerate("xyz"):
            if words[2:4] == [f"{axis}lo", f"{axis}hi"]:
                box[k] = [float(words[0]), float(words[1])]
    first = sections["Atoms"][0].split() if sections["Atoms"] else []
    columns = ATOM_COLUMNS + list(IMAGE_COLUMNS) * (len(first) == len(ATOM_COLUMNS) + 3)
    atoms = _table(sections["Atoms"], columns, "Atoms", str(path)).sort_values("id").reset_index(drop=True)
    bed = Bed(
        box=box,
        positions=atoms[["x", "y", "z"]].to_numpy(),
        shapes=atoms[["shapex", "shapey", "shapez"]].to_numpy(),
        blockiness=atoms[["blockiness1", "blockiness2"]].to_numpy(),
        quaternions=atoms[["quatw", "quati", "quatj", "quatk"]].to_numpy(),
        density=atoms["density"].to_numpy(),
        types=atoms["type"].to_numpy(),
        ids=atoms["id"].to_numpy(),
        images=atoms[list(IMAGE_COLUMNS)].to_numpy() if "ix" in atoms else None,
        atom_types=atom_types,
    )
    if "Velocities" in sections:
        motion = _table(sections["Velocities"], VELOCITY_COLUMNS, "Velocities", str(path))
        motion = motion.set_index("id").loc[bed.ids]
        bed.velocities = motion[["vx", "vy", "vz"]].to_numpy()
        bed.omega = motion[["omegax", "omegay", "omegaz"]].to_numpy()
        bed.angmom = motion[["angmomx", "angmomy", "angmomz"]].to_numpy()
    return bed
