"""Readers for LIGGGHTS particle dumps.

A :class:`Frame` is one dump time step: the step number plus a pandas
DataFrame with one row per atom, rows sorted by ``id``.  Both readers
produce the same column names for the same data:

* ``dump custom`` text files: columns are named by the ``ITEM: ATOMS`` line.
* ``dump custom/vtk`` legacy files (VTK 5.1 POLYDATA): points become
  ``x y z``; a 3-component array ``v`` becomes ``vx vy vz`` (LIGGGHTS builds
  the array name by cutting the text column name at its first ``x``, so
  ``omega``, ``f``, ``tq``, ``angmom`` map back the same way); the 9-component
  ``TENSOR`` array, which LIGGGHTS writes instead of ``quat1..quat4``,
  becomes ``quat1..quat4`` again.

TENSOR layout (checked against LIGGGHTS ``DumpParticle::pack_tensor`` and
the superquadric tutorial, where ``quat 1 0 0 0.5`` — a +0.5 degree turn about
x — is written as ``1 0 0  0 c -s  0 s c``): the nine values are the
rotation matrix R of the quaternion in row-major order, ``T[3*i + j] =
R[i][j]``, with R mapping body-frame vectors to the global frame.  The
quaternion recovered from R is scalar-first (``quat1`` = w, as in LIGGGHTS)
with the sign chosen so that w >= 0 (q and -q are the same orientation).
"""

from __future__ import annotations

import bisect
import glob
import io
import re
import stat
import warnings
from collections.abc import Iterable, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd
from scipy.spatial.transform import Rotation
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkCommonCore import vtkLogger, vtkOutputWindow, vtkStringOutputWindow
from vtkmodules.vtkCommonDataModel import vtkPolyData
from vtkmodules.vtkIOLegacy import vtkGenericDataObjectReader

QUATERNION_COLUMNS = ["quat1", "quat2", "quat3", "quat4"]
INTEGER_COLUMNS = ("id", "type")
LEADING_COLUMNS = ("id", "type", "x", "y", "z")
# A 3-component array written by a compute/fix, e.g. "c_foo[1-3]".
_COMPONENT_RANGE = re.compile(r"^(.*)\[(\d+)-(\d+)\]$")
_FIRST_NUMBER = re.compile(r"\d+")
# dump custom/vtk picks the format by the file name; only the legacy one is read.
VTK_XML_SUFFIXES = (".vtp", ".vtu", ".pvtp", ".pvtu")


class DumpError(ValueError):
    """A dump that cannot be read; the message names the file (and line)."""


class DumpFileError(DumpError, OSError):
    """The path cannot be read as a dump: missing, a directory, no permission,
    a pattern matching nothing, or no paths at all."""


class DumpFormatError(DumpError):
    """The file's contents are not a well-formed dump."""


@dataclass
class Frame:
    """One dump time step."""

    step: int
    atoms: pd.DataFrame
    source: str = ""
    # Text dumps carry the box as [[lo, hi], ...]; VTK particle dumps do not.
    box: np.ndarray | None = None
    # The axes the dump's box bounds mark periodic ("pp"), e.g. "xy"; None when the format carries no
    # boundary flags (legacy VTK).
    periodic: str | None = None

    def __len__(self) -> int:
        return len(self.atoms)

    def array(self, columns: str | Sequence[str]) -> np.ndarray:
        """Writable float copy of atom columns (pandas hands out read-only
        views, which scipy's compiled routines refuse)."""
        return np.array(self.atoms[columns], dtype=float)


def _canonical(atoms: pd.DataFrame, columns: Sequence[str] | None, source: str) -> pd.DataFrame:
    """Same table whichever format it came from: rows sorted by id (LIGGGHTS
    writes processor order), id/type as int64 and all else float64 (a text
    column of whole numbers would otherwise come out int), id type x y z first
    and the other columns in file order."""
    for name in INTEGER_COLUMNS:
        if name in atoms.columns:
            fractional = atoms[name][atoms[name] % 1 != 0]
            if len(fractional):
                raise DumpFormatError(f"{source}: column {name} holds {fractional.iloc[0]}, not a whole number")
    if "id" in atoms.columns:
        atoms = atoms.sort_values("id", kind="stable")
    atoms = atoms.reset_index(drop=True).astype(
        {name: np.int64 if name in INTEGER_COLUMNS else np.float64 for name in atoms.columns}
    )
    leading = [name for name in LEADING_COLUMNS if name in atoms.columns]
    atoms = atoms[leading + [name for name in atoms.columns if name not in leading]]
    if columns is None:
        return atoms
    unknown = [name for name in columns if name not in atoms.columns]
    if unknown:
        raise DumpFormatError(f"{source}: unknown column(s) {', '.join(unknown)}; available: {' '.join(atoms.columns)}")
    return atoms[list(columns)]


def _check_dump_path(path: Path) -> None:
    """Say why a path cannot be read before a reader tries (a FIFO would block it)."""
    try:
        status = path.stat()
        if stat.S_ISREG(status.st_mode):
            path.open("rb").close()
    except FileNotFoundError:
        raise DumpFileError(f"{path}: no such dump file") from None
    except OSError as err:
        raise DumpFileError(f"{path}: cannot read the dump file: {err.strerror}") from None
    if stat.S_ISDIR(status.st_mode):
        raise DumpFileError(f"{path}: is a directory, not a dump file")
    if not stat.S_ISREG(status.st_mode):
        raise DumpFileError(f"{path}: not a regular file")
    if status.st_size == 0:
        raise DumpFormatError(f"{path}: empty file, no frames")


def _first_non_finite(atoms: pd.DataFrame) -> tuple[int, str] | None:
    """(row, column) of the first NaN, inf or non-number, None if all are finite."""
    bad = np.argwhere(~np.isfinite(atoms.to_numpy(dtype=float)))
    return (int(bad[0][0]), atoms.columns[bad[0][1]]) if len(bad) else None


def _shorten(text: str, limit: int = 60) -> str:
    return text if len(text) <= limit else text[:limit] + "..."


# --------------------------------------------------------------------------
# dump custom (text)


class _Lines:
    """Line cursor that reports positions as 1-based file line numbers."""

    def __init__(self, path: Path):
        self.path = path
        try:
            text = path.read_bytes().decode("utf-8")
        except UnicodeDecodeError as err:
            raise DumpFormatError(
                f"{path}: binary data, not a dump custom text file (byte 0x{err.object[err.start]:02x} "
                f"at offset {err.start}; VTK dumps need a .vtk name)"
            ) from None
        self.lines = text.splitlines()
        # An ITEM line opens a section; the section's data runs to the next one.
        self.item_lines = [number for number, line in enumerate(self.lines) if line.startswith("ITEM:")]
        self.index = 0

    def error(self, message: str, line_number: int | None = None) -> DumpFormatError:
        number = self.index + 1 if line_number is None else line_number
        return DumpFormatError(f"{self.path}: line {number}: {message}")

    def at_end(self) -> bool:
        # Trailing blank lines are not a frame.
        return all(not line.strip() for line in self.lines[self.index :])

    def at_file_end(self) -> bool:
        return self.index >= len(self.lines)

    def next(self, what: str) -> str:
        if self.at_file_end():
            raise self.error(f"expected {what}, file ends")
        line = self.lines[self.index]
        self.index += 1
        return line

    def take_section(self) -> list[str]:
        """The lines from here to the next ITEM line (blank lines ending the file dropped)."""
        following = bisect.bisect_left(self.item_lines, self.index)
        end = self.item_lines[following] if following < len(self.item_lines) else len(self.lines)
        section = self.lines[self.index : end]
        self.index = end
        while self.at_file_end() and section and not section[-1].strip():
            section.pop()
        return section

    def expect_item(self, item: str) -> str:
        """Consume an 'ITEM: <item> ...' line and return the text after the item name."""
        line = self.next(f"'ITEM: {item}'").strip()
        if not line.startswith(f"ITEM: {item}"):
            raise self.error(f"expected 'ITEM: {item}', got {_shorten(line)!r}", self.index)
        return line[len(f"ITEM: {item}") :].strip()

    def expect_int(self, what: str) -> int:
        line = self.next(what).strip()
        try:
            return int(line)
        except ValueError:
            raise self.error(f"expected {what} (an integer), got {_shorten(line)!r}", self.index) from None


BOUNDARY_FLAG = re.compile(r"[pfsm]{2}")


def _periodic_axes(cursor: _Lines, flags: str, line: int) -> str | None:
    """The axes that 'ITEM: BOX BOUNDS [xy xz yz] xx yy zz' marks periodic ('pp'), e.g. "xy"; None when
    the line carries no flags (old dumps)."""
    words = flags.split()
    if not words:
        return None
    boundary = words[-3:]
    if len(boundary) != 3 or not all(BOUNDARY_FLAG.fullmatch(word) for word in boundary):
        raise cursor.error(f"box bounds flags must be three of pp, ff, ss, mm, ..., got {_shorten(flags)!r}", line)
    return "".join(axis for axis, word in zip("xyz", boundary, strict=True) if word == "pp")


def _read_box(cursor: _Lines) -> np.ndarray:
    """[[xlo, xhi], [ylo, yhi], [zlo, zhi]] after 'ITEM: BOX BOUNDS'; a triclinic
    box's third value (the tilt) is dropped."""
    item_line = cursor.index
    lines = cursor.take_section()
    if len(lines) != 3:
        ending = "; file ends" if cursor.at_file_end() else ""
        raise cursor.error(
            f"'ITEM: BOX BOUNDS' is followed by {len(lines)} line(s), expected 3 (x, y, z)" + ending, item_line
        )
    bounds = []
    for number, line in enumerate(lines, start=item_line + 1):
        values = pd.to_numeric(pd.Series(line.split(), dtype=object), errors="coerce").to_numpy(dtype=float)
        if len(values) not in (2, 3) or not np.isfinite(values).all():
            raise cursor.error(
                f"box bounds line needs 'lo hi' numbers (and a tilt if triclinic), got {_shorten(line.strip())!r}",
                number,
            )
        bounds.append(values[:2])
    return np.array(bounds)


def _row_width_error(cursor: _Lines, row: str, columns: list[str], line: int) -> DumpFormatError:
    count = len(row.split())
    problem = "is missing a value" if count < len(columns) else "has too many values"
    return cursor.error(f"atom row {problem}: {count} values for the {len(columns)} columns {' '.join(columns)}", line)


def _read_atom_table(cursor: _Lines, columns: list[str], count: int, count_line: int, step: int) -> pd.DataFrame:
    first_line = cursor.index + 1
    rows = cursor.take_section()
    if len(rows) < count and cursor.at_file_end():
        raise cursor.error(f"expected {count} atom rows, file ends after {len(rows)}", len(cursor.lines))
    if len(rows) != count:
        raise cursor.error(
            f"'ITEM: NUMBER OF ATOMS' says {count}, but {len(rows)} atom rows follow (step {step})", count_line
        )
    if count == 0:
        return pd.DataFrame({name: pd.Series(dtype=float) for name in columns})
    try:
        with warnings.catch_warnings():
            # A first row that is too long only gets a warning (and loses its extra values).
            warnings.simplefilter("error", pd.errors.ParserWarning)
            atoms = pd.read_csv(
                io.StringIO("\n".join(rows)),
                sep=r"\s+",
                header=None,
                names=columns,
                index_col=False,
                skip_blank_lines=False,
            )
    except (pd.errors.ParserError, pd.errors.ParserWarning) as err:
        # pandas reports "Expected N fields in line K, saw M" relative to the block.
        match = re.search(r"line (\d+)", str(err))
        row = int(match.group(1)) - 1 if match else 0
        raise _row_width_error(cursor, rows[row], columns, first_line + row) from None
    numeric = atoms.apply(pd.to_numeric, errors="coerce")
    bad = _first_non_finite(numeric)
    if bad is not None:
        row, column = bad
        values = rows[row].split()
        if len(values) < len(columns):
            raise _row_width_error(cursor, rows[row], columns, first_line + row)
        raise cursor.error(
            f"atom row holds {values[columns.index(column)]!r} in column {column}, not a finite number",
            first_line + row,
        )
    return numeric


def read_text_dump(path: str | Path, columns: Sequence[str] | None = None) -> list[Frame]:
    """Read every frame of a LIGGGHTS/LAMMPS ``dump custom`` text file.

    ``columns`` optionally restricts the atom columns kept; naming a column the
    dump does not have raises DumpFormatError, as does any malformed content;
    a path that cannot be read raises DumpFileError.
    """
    path = Path(path)
    _check_dump_path(path)
    if path.suffix.lower() in VTK_XML_SUFFIXES:
        raise DumpFormatError(
            f"{path}: VTK XML dumps are not read; give dump custom/vtk a .vtk file name for the legacy format"
        )
    cursor = _Lines(path)
    frames = []
    while not cursor.at_end():
        cursor.expect_item("TIMESTEP")
        step = cursor.expect_int("the timestep")
        cursor.expect_item("NUMBER OF ATOMS")
        count_line = cursor.index + 1
        count = cursor.expect_int("the number of atoms")
        flags_line = cursor.index + 1
        periodic = _periodic_axes(cursor, cursor.expect_item("BOX BOUNDS"), flags_line)
        box = _read_box(cursor)
        names = cursor.expect_item("ATOMS").split()
        if not names:
            raise cursor.error("'ITEM: ATOMS' line names no columns", cursor.index)
        repeated = sorted({name for name in names if names.count(name) > 1})
        if repeated:
            raise cursor.error(f"'ITEM: ATOMS' names column(s) {' '.join(repeated)} more than once", cursor.index)
        atoms = _read_atom_table(cursor, names, count, count_line, step)
        frames.append(Frame(step, _canonical(atoms, columns, str(path)), str(path), box, periodic))
    if not frames:
        raise DumpFormatError(f"{path}: only blank lines, no frames")
    return frames


# --------------------------------------------------------------------------
# dump custom/vtk (legacy VTK)


@contextmanager
def _captured_vtk_messages():
    """Collect VTK error text instead of letting VTK print it to the terminal."""
    window = vtkStringOutputWindow()
    previous_window = vtkOutputWindow.GetInstance()
    # vtkLogger has no getter for the stderr level; with only the stderr sink
    # (the default) the global cutoff is that level.
    previous_verbosity = vtkLogger.GetCurrentVerbosityCutoff()
    vtkOutputWindow.SetInstance(window)
    vtkLogger.SetStderrVerbosity(vtkLogger.VERBOSITY_OFF)
    try:
        yield window
    finally:
        vtkOutputWindow.SetInstance(previous_window)
        vtkLogger.SetStderrVerbosity(previous_verbosity)


def _vtk_error_summary(text: str) -> str:
    """First error message of VTK's output, on one line: without VTK's source-file
    banner and its repeat of the file name, non-ASCII and control characters
    escaped (VTK quotes a binary file's first line)."""
    messages = [
        line.split("): ", 1)[1]
        for line in text.splitlines()
        if "): " in line and not line.startswith(("ERROR:", "Warning:"))
    ]
    summary = (messages[0] if messages else text.strip()).split(" for file: ")[0]
    return _shorten(summary.encode("unicode_escape").decode("ascii"), 100)


def step_from_file_name(path: str | Path) -> int:
    """LIGGGHTS replaces the '*' of the dump file pattern by the step,
    e.g. ``dump10000.superq.vtk``; the first number in the name is taken."""
    match = _FIRST_NUMBER.search(Path(path).name)
    if match is None:
        raise DumpFormatError(f"{path}: cannot tell the step: no number in the file name")
    return int(match.group())


def _point_data_columns(name: str, values: np.ndarray) -> dict[str, np.ndarray]:
    if values.ndim == 1:
        return {name: values}
    if name == "TENSOR":
        quaternions = Rotation.from_matrix(values.reshape(-1, 3, 3)).as_quat(scalar_first=True)
        quaternions *= np.where(quaternions[:, :1] < 0, -1.0, 1.0)
        return dict(zip(QUATERNION_COLUMNS, quaternions.T, strict=True))
    component_range = _COMPONENT_RANGE.match(name)
    if component_range:
        prefix, first, last = component_range.groups()
        names = [f"{prefix}[{i}]" for i in range(int(first), int(last) + 1)]
    else:
        names = [name + axis for axis in "xyz"]
    if len(names) != values.shape[1]:
        raise ValueError(f"array {name!r} has {values.shape[1]} components, expected {len(names)}")
    return dict(zip(names, values.T, strict=True))


def read_vtk_dump(path: str | Path, columns: Sequence[str] | None = None, step: int | None = None) -> Frame:
    """Read one LIGGGHTS ``dump custom/vtk`` legacy file (POLYDATA, ASCII or binary).

    The legacy file does not store the step, so it is taken from the file name
    unless ``step`` is given.  Positions come from the points, which LIGGGHTS
    writes in single precision.
    """
    path = Path(path)
    _check_dump_path(path)
    step = step_from_file_name(path) if step is None else step
    reader = vtkGenericDataObjectReader()
    reader.SetFileName(str(path))
    with _captured_vtk_messages() as messages:
        reader.Update()
    vtk_errors = messages.GetOutput()
    if isinstance(vtk_errors, bytes):  # VTK quoted bytes that are not UTF-8
        vtk_errors = vtk_errors.decode("latin-1")
    data = reader.GetOutput()
    if not isinstance(data, vtkPolyData):
        kind = type(data).__name__ if data is not None else "nothing"
        detail = _vtk_error_summary(vtk_errors) if vtk_errors else f"dataset is {kind}"
        raise DumpFormatError(f"{path}: not a particle dump (POLYDATA): {detail}")
    if "ERROR" in vtk_errors:
        raise DumpFormatError(f"{path}: truncated or malformed VTK file: {_vtk_error_summary(vtk_errors)}")

    count = data.GetNumberOfPoints()
    points = data.GetPoints()
    positions = vtk_to_numpy(points.GetData()) if points else np.empty((0, 3))
    point_data = data.GetPointData()
    if count and not point_data.GetNumberOfArrays():
        # VTK accepts a file cut right after POINT_DATA without complaint.
        raise DumpFormatError(f"{path}: positions but no per-atom arrays (truncated after the points?)")
    table: dict[str, np.ndarray] = {}
    for index in range(point_data.GetNumberOfArrays()):
        array = point_data.GetArray(index)
        values = vtk_to_numpy(array)
        if len(values) != count:
            raise DumpFormatError(f"{path}: array {array.GetName()!r} has {len(values)} values for {count} points")
        try:
            table.update(_point_data_columns(array.GetName(), values))
        except ValueError as err:
            raise DumpFormatError(f"{path}: {err}") from None
    atoms = pd.DataFrame({**dict(zip("xyz", positions.T, strict=True)), **table})
    bad = _first_non_finite(atoms)
    if bad is not None:
        point, column = bad
        atom = f" (atom id {atoms['id'][point]})" if "id" in atoms.columns else ""
        raise DumpFormatError(
            f"{path}: point {point}{atom} holds {atoms[column][point]} in column {column}, not a finite number"
        )
    return Frame(step, _canonical(atoms, columns, str(path)), str(path))


# --------------------------------------------------------------------------


def expand_paths(patterns: Iterable[str | Path]) -> list[Path]:
    """Expand glob patterns (kept as given when they hold no wildcard)."""
    paths = []
    for pattern in patterns:
        text = str(pattern)
        if glob.has_magic(text):
            matches = sorted(glob.glob(text))
            if not matches:
                raise DumpFileError(f"{text}: pattern matches no file")
            paths.extend(Path(match) for match in matches)
        else:
            paths.append(Path(text))
    return paths


def is_bounding_box_file(path: Path) -> bool:
    # dump custom/vtk writes dumpboundingBox_<step>.* next to the particle files,
    # so the usual pattern dump*.vtk matches them too; they hold no particles.
    return path.name.startswith("dumpboundingBox")


def read_frames(paths: Iterable[str | Path], columns: Sequence[str] | None = None) -> list[Frame]:
    """Read dump files (paths or glob patterns) into frames sorted by step.

    Files ending in ``.vtk`` go to :func:`read_vtk_dump`, all others to
    :func:`read_text_dump`.  LIGGGHTS bounding-box companion files are skipped.
    Raises DumpFileError for paths that cannot be read, DumpFormatError for
    malformed files (docs/bad-inputs.md lists the messages).
    """
    given = expand_paths(paths)
    files = [path for path in given if not is_bounding_box_file(path)]
    if not files:
        raise DumpFileError(
            f"{given[0]}: LIGGGHTS bounding-box files only, no particle dump given" if given else "no dump files given"
        )
    frames: list[Frame] = []
    for path in files:
        if path.suffix.lower() == ".vtk":
            frames.append(read_vtk_dump(path, columns))
        else:
            frames.extend(read_text_dump(path, columns))
    return sorted(frames, key=lambda frame: frame.step)
