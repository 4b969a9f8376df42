"""Reading numeric CSV tables (timing keys, timed positions) with errors that give the line.

A table may start with a header row naming its columns (in any order, any case);
without one, columns are taken in the documented order.  Blank lines and lines
starting with ``#`` are skipped; fields may be separated by commas, semicolons or
tabs.  Optional columns may be left empty (read as NaN).
"""

from __future__ import annotations

import csv
import io
from collections.abc import Sequence
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from .errors import SpecError


def _number(field: str) -> float:
    return float(field.strip())


def parse_table(
    text: str,
    columns: Sequence[str],
    required: int,
    source: str = "table",
) -> NDArray[np.float64]:
    """Parse CSV text into an array with one column per name in ``columns``.

    Parameters
    ----------
    text : str
    columns : sequence of str
        Column names in their default order, e.g. ``("t", "s", "v", "a")``.
    required : int
        How many leading columns every row must give; the rest may be empty.
    source : str
        The file name, for messages.

    Returns
    -------
    ndarray, shape (n, len(columns))

    Raises
    ------
    SpecError
        A row with too few or too many fields, a field that is not a number, an
        unknown or repeated header name, or no rows; the message gives the line.
    """
    # The delimiter is the separator the first data line uses most.
    first = next((ln for ln in text.splitlines() if ln.strip() and not ln.lstrip().startswith("#")), "")
    delimiter = max(",;\t", key=first.count) if any(c in first for c in ",;\t") else ","
    order = list(range(len(columns)))
    rows: list[list[float]] = []
    header_seen = False
    for number, fields in enumerate(csv.reader(io.StringIO(text), delimiter=delimiter), start=1):
        fields = [f.strip() for f in fields]
        if not fields or all(not f for f in fields) or fields[0].startswith("#"):
            continue
        if not rows and not header_seen and not _is_number(fields[0]):
            names = [f.lower() for f in fields]
            unknown = [n for n in names if n not in columns]
            if unknown:
                raise SpecError(
                    f"{source}: line {number}: unknown column {unknown[0]!r} (columns: {', '.join(columns)}).", "columns"
                )
            if len(set(names)) != len(names):
                raise SpecError(f"{source}: line {number}: a column is named twice.", "columns")
            missing = [c for c in columns[:required] if c not in names]
            if missing:
                raise SpecError(f"{source}: line {number}: the header has no column {missing[0]!r}.", "columns")
            order = [names.index(c) if c in names else -1 for c in columns]
            header_seen = True
            continue
        width = max(i for i in order if i >= 0) + 1
        if len(fields) > (width if header_seen else len(columns)):
            raise SpecError(
                f"{source}: line {number}: {len(fields)} fields, expected at most {width if header_seen else len(columns)}.",
                "row",
            )
        row: list[float] = []
        for name, i in zip(columns, order):
            field = fields[i] if 0 <= i < len(fields) else ""
            if not field:
                if len(row) < required:
                    raise SpecError(
                        f"{source}: line {number}: no value for {name!r} (need {', '.join(columns[:required])}).", "row"
                    )
                row.append(float("nan"))
                continue
            try:
                value = _number(field)
            except ValueError:
                raise SpecError(f"{source}: line {number}: {name} = {field!r} is not a number.", "row") from None
            if not np.isfinite(value):
                raise SpecError(f"{source}: line {number}: {name} = {field!r} is not finite.", "row")
            row.append(value)
        rows.append(row)
    if not rows:
        raise SpecError(f"{source}: no rows of numbers.", "rows")
    return np.array(rows, dtype=np.float64)


def _is_number(field: str) -> bool:
    try:
        float(field)
    except ValueError:
        return False
    return True


def _read_text(p: Path) -> str:
    """A CSV file's text (a BOM dropped); unreadable files are a SpecError naming it."""
    try:
        return p.read_text(encoding="utf-8-sig")
    except (OSError, UnicodeDecodeError) as exc:
        raise SpecError(f"{p}: cannot read it: {exc}.", str(p)) from None


def read_table(path: str | Path, columns: Sequence[str], required: int) -> NDArray[np.float64]:
    """Read a CSV file with :func:`parse_table`; unreadable files are a SpecError too."""
    p = Path(path)
    text = _read_text(p)
    return parse_table(text, columns, required, p.name)


def parse_points(text: str, source: str = "points") -> tuple[NDArray[np.float64] | None, NDArray[np.float64]]:
    """Points from CSV text: ``x,y,z`` or ``t,x,y,z`` rows, or a header naming the columns.

    Without a header, three fields are ``x,y,z`` and four are ``t,x,y,z`` (decided by
    the first row; every row must have the same count).  Times, when given, must
    not decrease.

    Returns
    -------
    times : ndarray, shape (n,), or None
    points : ndarray, shape (n, 3)

    Raises
    ------
    SpecError
        A bad row or header (the message gives the line), times that go back.
    """
    first = next((ln for ln in text.splitlines() if ln.strip() and not ln.lstrip().startswith("#")), "")
    if not first:
        raise SpecError(f"{source}: no rows of numbers.", "rows")
    delimiter = max(",;\t", key=first.count) if any(c in first for c in ",;\t") else ","
    fields = [f.strip().lower() for f in next(csv.reader([first], delimiter=delimiter), [])]
    has_header = bool(fields) and not _is_number(fields[0])
    timed = "t" in fields if has_header else len(fields) == 4
    if has_header:
        table = parse_table(text, ("t", "x", "y", "z") if timed else ("x", "y", "z"), 4 if timed else 3, source)
    elif len(fields) in (3, 4):
        table = parse_table(text, ("t", "x", "y", "z") if timed else ("x", "y", "z"), len(fields), source)
    else:
        raise SpecError(f"{source}: the first row has {len(fields)} fields; expected x,y,z or t,x,y,z.", "row")
    if not timed:
        return None, table
    if not has_header:
        _same_width(text, delimiter, 4, source)
    back = np.flatnonzero(np.diff(table[:, 0]) < 0)
    if back.size:
        raise SpecError(f"{source}: data row {int(back[0]) + 2}: t = {table[back[0] + 1, 0]:g} comes before the row above it.", "t")
    return table[:, 0], table[:, 1:]


def _same_width(text: str, delimiter: str, width: int, source: str) -> None:
    for number, fields in enumerate(csv.reader(io.StringIO(text), delimiter=delimiter), start=1):
        fields = [f.strip() for f in fields]
        if not fields or all(not f for f in fields) or fields[0].startswith("#"):
            continue
        if len(fields) != width:
            raise SpecError(f"{source}: line {number}: {len(fields)} fields, expected {width} (t,x,y,z).", "row")


def read_points(path: str | Path) -> tuple[NDArray[np.float64] | None, NDArray[np.float64]]:
    """Read a CSV file of points with :func:`parse_points`."""
    p = Path(path)
    text = _read_text(p)
    return parse_points(text, p.name)


#: Column names of an orientation-key file: a quaternion, or XYZ Euler angles in degrees.
QUATERNION_KEY_COLUMNS = ("at", "w", "x", "y", "z")
EULER_KEY_COLUMNS = ("at", "rx", "ry", "rz")


def parse_orientation_keys(text: str, source: str = "keys") -> list[tuple[float, ...]]:
    """Orientation keys from CSV text: rows ``at,w,x,y,z`` or ``at,rx,ry,rz`` (degrees).

    With a header the names decide (``at,rx,ry,rz`` is Euler); without one, five fields
    are a quaternion and four are Euler angles, row by row.

    Raises
    ------
    SpecError
        As :func:`parse_table`, with the line.
    """
    first = next((ln for ln in text.splitlines() if ln.strip() and not ln.lstrip().startswith("#")), "")
    header = first.replace(";", ",").replace("\t", ",").split(",")[0].strip()
    euler = not _is_number(header) and "rx" in first.lower()
    if euler:
        return [tuple(r) for r in parse_table(text, EULER_KEY_COLUMNS, 4, source).tolist()]
    rows = parse_table(text, QUATERNION_KEY_COLUMNS, 4, source).tolist()
    # A headerless row of four fields is (at, rx, ry, rz): its fifth column is empty.
    return [tuple(r[:4]) if r[4] != r[4] else tuple(r) for r in rows]


def read_orientation_keys(path: str | Path) -> list[tuple[float, ...]]:
    """Read an orientation-key CSV file (see :func:`parse_orientation_keys`)."""
    p = Path(path)
    text = _read_text(p)
    return parse_orientation_keys(text, p.name)
