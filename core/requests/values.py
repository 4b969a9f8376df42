"""Kinds of option values: how each is checked inside, and read where text and data arrive.

Every option of the schema (:mod:`.schema`) has a value kind.  Inside Pathglide a value
is typed (a frame range is a pair of ints, a timing is a
:class:`~..timing.DistanceFunction`, an orientation an
:class:`~..orientation.Orientation`); a kind knows three ways to get one:

- :meth:`Value.check` -- a typed value given in Python, checked and normalised
  (``BakeOptions.__post_init__`` calls it for every field);
- :meth:`Value.from_cli` -- what argparse parsed from a command-line flag;
- :meth:`Value.from_data` -- a TOML value or a Python API argument: text is parsed
  (``"sine-cruise:k1=0.2"``), lists become tuples, a CSV file name becomes rows;

and one way back, :meth:`Value.to_data`, a TOML-friendly value (presets, reports).
Messages name the option with backticks (```speed```), which each front end turns
into its own spelling (``--speed``, the panel's label, ``speed=``).
"""

from __future__ import annotations

import math
from abc import ABC
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any, Generic, TypeVar

import numpy as np

from ..errors import InvalidParameterError, SpecError
from ..motion.sampling import MAX_FRAME
from ..orientation import Orientation
from ..orientation.up import UpReference, parse_up, up_text
from ..paths.families import FAMILIES, Family
from ..rotations.frames import AXES, parse_axis
from ..rotations.matrices import matrix_from_euler, quaternion_from_matrix
from ..tables import read_orientation_keys, read_table
from ..timing import TIMINGS, DistanceFunction
from ..tracks.reading import track_rows

T = TypeVar("T")
Point = tuple[float, float, float]
Rows = tuple[tuple[float, ...], ...]


def _is_number(value: object) -> bool:
    return isinstance(value, (int, float, np.integer, np.floating)) and not isinstance(value, (bool, np.bool_))


class Value(ABC, Generic[T]):
    """A kind of option value (see the module)."""

    #: The Python type, as the API's docstring writes it.
    python: str = "object"
    #: The command line's placeholder for the value.
    metavar: str = "VALUE"

    def check(self, value: Any, name: str) -> T:
        """A typed value, checked and normalised; raises InvalidParameterError naming ``name``."""
        return value

    def from_text(self, text: str, name: str) -> T:
        """The value from text (a command-line flag)."""
        return self.check(text, name)

    def from_cli(self, value: Any, name: str) -> T:
        """The value from what argparse parsed (text unless :meth:`argparse` says otherwise)."""
        return self.from_text(value, name)

    def from_data(self, value: Any, name: str, base_dir: Path | None = None) -> T:
        """The value from a TOML value or a Python argument (text is parsed)."""
        return self.check(value, name)

    def to_data(self, value: T) -> Any:
        """A TOML-friendly form of a typed value (read back by :meth:`from_data`)."""
        return value

    def argparse(self) -> dict[str, Any]:
        """Keyword arguments of ``add_argument`` beyond the flag, help and metavar."""
        return {}


class Name(Value[str]):
    """An object name (or any non-empty text)."""

    python = "str"
    metavar = "NAME"

    def __init__(self, what: str = "an object name") -> None:
        self.what = what

    def check(self, value: Any, name: str) -> str:
        if not isinstance(value, str) or not value:
            raise InvalidParameterError(f"`{name}` must be {self.what}, got {value!r}.", name)
        return value


class Whole(Value[int]):
    """A whole number, optionally bounded below."""

    python = "int"
    metavar = "N"

    def __init__(self, minimum: int | None = None, what: str | None = None) -> None:
        self.minimum = minimum
        self.what = what or ("a whole number" if minimum is None else f"a whole number of at least {minimum}")

    def check(self, value: Any, name: str) -> int:
        if isinstance(value, np.integer):
            value = int(value)
        if isinstance(value, bool) or not isinstance(value, int) or (self.minimum is not None and value < self.minimum):
            raise InvalidParameterError(f"`{name}` must be {self.what}, got {value!r}.", name)
        return value

    def from_text(self, text: str, name: str) -> int:
        try:
            number = int(text)
        except ValueError:
            raise InvalidParameterError(f"`{name}` must be {self.what}, got {text!r}.", name) from None
        return self.check(number, name)


class Frame(Whole):
    """A frame number (or a number of frames) within Blender's frame range."""

    metavar = "FRAME"

    def __init__(self, minimum: int | None = None) -> None:
        super().__init__(None, "a whole number of frames")
        self.at_least = minimum

    def check(self, value: Any, name: str) -> int:
        value = super().check(value, name)
        if abs(value) > MAX_FRAME:
            raise InvalidParameterError(f"`{name}` ({value}) is outside Blender's frame range.", name)
        if self.at_least is not None and value < self.at_least:
            unit = "frame" if self.at_least == 1 else "frames"
            raise InvalidParameterError(f"`{name}` must be at least {self.at_least} {unit}, got {value}.", name)
        return value


class Number(Value[float]):
    """A finite number; ``positive`` refuses zero and below, ``minimum`` what is below it."""

    python = "float"
    metavar = "X"

    def __init__(self, positive: bool = False, what: str = "a finite number", minimum: float | None = None) -> None:
        self.positive = positive
        self.what = what
        self.minimum = minimum

    def check(self, value: Any, name: str) -> float:
        ok = _is_number(value) and math.isfinite(value) and (not self.positive or value > 0)
        if not ok or (self.minimum is not None and value < self.minimum):
            raise InvalidParameterError(f"`{name}` must be {self.what}, got {value!r}.", name)
        return float(value)

    def from_text(self, text: str, name: str) -> float:
        try:
            number = float(text)
        except ValueError:
            raise InvalidParameterError(f"`{name}` must be {self.what}, got {text!r}.", name) from None
        return self.check(number, name)


class Switch(Value[bool]):
    """On or off; on the command line a flag without a value."""

    python = "bool"

    def check(self, value: Any, name: str) -> bool:
        if isinstance(value, np.bool_):
            value = bool(value)
        if not isinstance(value, bool):
            raise InvalidParameterError(f"`{name}` must be true or false, got {value!r}.", name)
        return value

    def from_cli(self, value: Any, name: str) -> bool:
        return bool(value)

    def argparse(self) -> dict[str, Any]:
        return {"action": "store_true", "default": None}


class Choice(Value[str]):
    """One of a few words."""

    python = "str"

    def __init__(self, choices: Sequence[str]) -> None:
        self.choices = tuple(choices)

    def check(self, value: Any, name: str) -> str:
        if value not in self.choices:
            raise InvalidParameterError(f"`{name}` must be one of {', '.join(self.choices)}, got {value!r}.", name)
        return str(value)

    def argparse(self) -> dict[str, Any]:
        return {"choices": self.choices}


#: ``AUTO`` picks -Z forward / +Y up for cameras and lights, +Y / +Z for other objects.
AXIS_CHOICES = ("AUTO",) + tuple(AXES)


class Axis(Value[str]):
    """A local axis (``"+Y"``, ``"-Z"``) or ``"AUTO"``, in one spelling whatever was written."""

    python = "str"
    metavar = "AXIS"

    def check(self, value: Any, name: str) -> str:
        if not isinstance(value, str):
            raise InvalidParameterError(f"`{name}` must be an axis name such as '+Y', got {value!r}.", name)
        if value.strip().upper() == "AUTO":
            return "AUTO"
        index, sign = parse_axis(value, name)
        return ("+" if sign > 0 else "-") + "XYZ"[index]

    def argparse(self) -> dict[str, Any]:
        return {"choices": AXIS_CHOICES}


class FrameRange(Value[tuple[int, int]]):
    """First and last frame, inclusive."""

    python = "(int, int)"
    metavar = "START END"

    def check(self, value: Any, name: str) -> tuple[int, int]:
        if isinstance(value, (list, np.ndarray)):
            value = tuple(value)
        if isinstance(value, tuple):
            value = tuple(int(v) if isinstance(v, np.integer) else v for v in value)
        if not isinstance(value, tuple) or len(value) != 2 or any(isinstance(f, bool) or not isinstance(f, int) for f in value):
            raise InvalidParameterError(f"`{name}` must be two whole frame numbers, got {value!r}.", name)
        start, end = value
        if end <= start:
            raise InvalidParameterError(f"The end frame ({end}) must be after the start frame ({start}).", name)
        if max(abs(start), abs(end)) > MAX_FRAME:
            raise InvalidParameterError(
                f"`{name}` {value} is outside Blender's frame range (-{MAX_FRAME} to {MAX_FRAME}).", name
            )
        return (start, end)

    def from_cli(self, value: Any, name: str) -> tuple[int, int]:
        return self.check(tuple(value), name)

    def to_data(self, value: tuple[int, int]) -> Any:
        return list(value)

    def argparse(self) -> dict[str, Any]:
        return {"nargs": 2, "type": int, "metavar": ("START", "END")}


def _point(value: Any) -> Point | None:
    """Three finite numbers as a point, or None."""
    if isinstance(value, (tuple, list, np.ndarray)) and len(value) == 3 and all(_is_number(c) for c in value):
        x, y, z = (float(c) for c in value)
        if all(math.isfinite(c) for c in (x, y, z)):
            return (x, y, z)
    return None


def point_from_text(text: str) -> tuple[float, ...] | None:
    """``"1,2,3"`` as three numbers (finite or not: the value's check decides), anything else None."""
    parts = text.split(",")
    if len(parts) == 3:
        try:
            return tuple(float(p) for p in parts)
        except ValueError:
            return None
    return None


class NameOrPoint(Value["str | Point"]):
    """An object name or a world-space point (x, y, z)."""

    python = "str or (float, float, float)"
    metavar = "NAME|X,Y,Z"

    def check(self, value: Any, name: str) -> str | Point:
        if isinstance(value, (list, np.ndarray)):
            value = tuple(float(c) if _is_number(c) else c for c in value)
        if isinstance(value, str):
            if not value:
                raise InvalidParameterError(f"`{name}` must name an object or give a point.", name)
            return value
        point = _point(value)
        if point is None:
            raise InvalidParameterError(f"`{name}` must be an object name or a point (x, y, z), got {value!r}.", name)
        return point

    def from_text(self, text: str, name: str) -> str | Point:
        return self.check(point_from_text(text) or text, name)

    def to_data(self, value: str | Point) -> Any:
        return value if isinstance(value, str) else list(value)


class GeoPoint(Value[tuple[float, float, float]]):
    """A place on the Earth: latitude and longitude in degrees, and an elevation in metres."""

    python = "(float, float[, float])"
    metavar = "LAT,LON[,ELE]"

    def check(self, value: Any, name: str) -> tuple[float, float, float]:
        if isinstance(value, (list, np.ndarray)):
            value = tuple(value)
        if isinstance(value, tuple) and len(value) == 2:
            value = (*value, 0.0)
        if not (isinstance(value, tuple) and len(value) == 3 and all(_is_number(c) and math.isfinite(c) for c in value)):
            raise InvalidParameterError(f"`{name}` must be latitude,longitude[,elevation], got {value!r}.", name)
        lat, lon, ele = (float(c) for c in value)
        if not (-90 <= lat <= 90 and -180 <= lon <= 180):
            raise InvalidParameterError(f"`{name}`: latitude {lat:g} or longitude {lon:g} is out of range.", name)
        return (lat, lon, ele)

    def from_text(self, text: str, name: str) -> tuple[float, float, float]:
        try:
            return self.check(tuple(float(p) for p in text.split(",")), name)
        except ValueError:
            raise InvalidParameterError(f"`{name}` must be latitude,longitude[,elevation], got {text!r}.", name) from None

    def to_data(self, value: tuple[float, float, float]) -> Any:
        return list(value)


class Up(Value[UpReference]):
    """An up reference: an axis, a direction, an object, or an object's axis (:mod:`..orientation.up`)."""

    python = "str or (float, float, float)"
    metavar = "AXIS|X,Y,Z|NAME|NAME:AXIS"

    def check(self, value: Any, name: str) -> UpReference:
        if isinstance(value, UpReference):
            return value
        raise InvalidParameterError(f"`{name}` must be an up reference, got {value!r}.", name)

    def from_text(self, text: str, name: str) -> UpReference:
        return parse_up(text)

    def from_data(self, value: Any, name: str, base_dir: Path | None = None) -> UpReference:
        if isinstance(value, UpReference):
            return value
        if isinstance(value, (list, tuple, np.ndarray)):
            value = tuple(float(v) if _is_number(v) else v for v in value)
        return parse_up(value)

    def to_data(self, value: UpReference) -> Any:
        return list(value.vector) if value.vector is not None else up_text(value)


class Named(Value[T]):
    """A method and its parameters: typed inside, ``NAME[:key=value,...]`` as text.

    Parameters
    ----------
    parse : callable
        Text to a value: a registry's :meth:`~..registry.Registry.parse`.
    kind : type
        The typed values (a typed value given in Python passes as it is).
    example : str
        A text form for messages (``"sine"``).
    fallback : callable, optional
        Looks up a plain name ``parse`` does not know (a timing preset), or returns None.
    to_text : callable, optional
        The text form of a value (for presets and reports).
    """

    metavar = "NAME[:k=v,...]"

    def __init__(
        self,
        parse: Callable[[str], T],
        kind: type,
        example: str,
        fallback: Callable[[str], T | None] | None = None,
        to_text: Callable[[T], str] | None = None,
    ) -> None:
        self.parse = parse
        # ``type`` above: an abstract class (DistanceFunction) cannot be passed as a
        # ``type[T]``; the values it admits are the T's all the same.
        self.kind: type[T] = kind
        self.example = example
        self.fallback = fallback
        self.text_of = to_text
        self.python = f"str or {kind.__name__}"

    def check(self, value: Any, name: str) -> T:
        if not isinstance(value, self.kind):
            raise InvalidParameterError(
                f"`{name}` must be {'an' if self.kind.__name__[0] in 'AEIOU' else 'a'} {self.kind.__name__} (or, where "
                f"text is read, text such as {self.example!r}), "
                f"got {value!r}.",
                name,
            )
        return value

    def from_text(self, text: str, name: str) -> T:
        if not isinstance(text, str):
            raise InvalidParameterError(f"`{name}` must be text, got {type(text).__name__}.", name)
        try:
            return self.parse(text)
        except InvalidParameterError:
            found = self.fallback(text.strip()) if self.fallback is not None and ":" not in text else None
            if found is None:
                raise
            return found

    def from_data(self, value: Any, name: str, base_dir: Path | None = None) -> T:
        return self.check(value, name) if isinstance(value, self.kind) else self.from_text(value, name)

    def to_data(self, value: T) -> Any:
        return self.text_of(value) if self.text_of is not None else value


def _float_rows(rows: Any, name: str) -> Rows:
    try:
        return tuple(tuple(float(x) for x in row) for row in rows)
    except (TypeError, ValueError):
        raise InvalidParameterError(f"`{name}` must be rows of numbers, got {rows!r}.", name) from None


class Table(Value[Rows]):
    """Rows of numbers: given inline, or a CSV file (relative to the file that names it).

    Parameters
    ----------
    columns : sequence of str
        Column names in their default order, ``("t", "s", "v", "a")``.
    required : int
        How many leading columns every row gives.
    """

    python = "array_like of rows"
    metavar = "FILE.csv"

    def __init__(self, columns: Sequence[str], required: int, exact: bool = False) -> None:
        self.columns = tuple(columns)
        self.required = required
        self.exact = exact

    def check(self, value: Any, name: str) -> Rows:
        rows = _float_rows(value, name)
        if self.exact and not all(len(r) == len(self.columns) for r in rows):
            raise InvalidParameterError(f"`{name}` must be rows of ({', '.join(self.columns)}).", name)
        return rows

    def read(self, path: Path, name: str) -> Rows:
        """The rows of a CSV file."""
        table = read_table(path, self.columns, self.required)
        return self.check(table.tolist(), name)

    def from_text(self, text: str, name: str) -> Rows:
        return self.read(Path(text), name)

    def from_data(self, value: Any, name: str, base_dir: Path | None = None) -> Rows:
        if isinstance(value, (str, Path)):
            try:
                return self.read((base_dir or Path(".")) / value, name)
            except SpecError as error:
                if f"`{name}`" in str(error):
                    raise
                raise SpecError(f"`{name}`: {error}", name) from None
        if isinstance(value, np.ndarray):
            value = value.tolist()
        if isinstance(value, (list, tuple)) and not all(isinstance(r, (list, tuple, np.ndarray)) for r in value):
            raise InvalidParameterError(f"`{name}` must be rows of numbers, got {value!r}.", name)
        return self.check(value, name)

    def to_data(self, value: Rows) -> Any:
        return [list(r) for r in value]


class Track(Table):
    """Timed positions (t, x, y, z[, piece]): given inline, a CSV file, or a GPX file (its
    times in seconds from the first, its points in metres east, north and up of the
    first, its segments as pieces).  ``piece`` numbers the pieces that must stay apart
    (a receiver's track segments); without it, the pieces are found from the gaps."""

    metavar = "TRACK.gpx|.csv"

    def __init__(self) -> None:
        super().__init__(("t", "x", "y", "z", "piece"), 4)

    def check(self, value: Any, name: str) -> Rows:
        rows = _float_rows(value, name)
        if len({len(r) for r in rows}) > 1 or not all(len(r) in (4, 5) for r in rows):
            raise InvalidParameterError(f"`{name}` must be rows of (t, x, y, z), or all of (t, x, y, z, piece).", name)
        if any(len(r) == 5 and not (math.isfinite(r[4]) and r[4] == int(r[4])) for r in rows):
            raise InvalidParameterError(f"`{name}`: a piece is a whole number (0, 1, ...).", name)
        return rows

    def read(self, path: Path, name: str) -> Rows:
        if path.suffix.lower() == ".gpx":
            return self.check(track_rows(path).tolist(), name)
        table = read_table(path, self.columns, self.required)
        # A CSV without a piece column reads as NaN there: four columns, then.
        return self.check([r[:4] if math.isnan(r[4]) else r for r in table.tolist()], name)


class OrientationKeys(Table):
    """Orientation keys: rows (at, w, x, y, z), or (at, rx, ry, rz) in XYZ Euler degrees.

    Euler rows are turned into quaternions as they are read, so inside every key is
    (at, w, x, y, z).
    """

    def __init__(self) -> None:
        super().__init__(("at", "w", "x", "y", "z"), 5)

    def check(self, value: Any, name: str) -> Rows:
        rows = _float_rows(value, name)
        out: list[tuple[float, ...]] = []
        for i, row in enumerate(rows):
            if len(row) == 5:
                out.append(row)
            elif len(row) == 4:
                q = quaternion_from_matrix(matrix_from_euler([math.radians(c) for c in row[1:]], "XYZ"))
                out.append((row[0], *(float(c) for c in q)))
            else:
                raise InvalidParameterError(
                    f"Orientation key {i} must be (at, w, x, y, z) or (at, rx, ry, rz) in degrees, got {len(row)} numbers.",
                    name,
                )
        if not out:
            raise InvalidParameterError(f"`{name}` is empty.", name)
        return tuple(out)

    def read(self, path: Path, name: str) -> Rows:
        return self.check(read_orientation_keys(path), name)


class Points(Value[tuple[Point, ...]]):
    """World-space points (x, y, z), at least two."""

    python = "array_like, shape (n, 3)"

    def check(self, value: Any, name: str) -> tuple[Point, ...]:
        if isinstance(value, np.ndarray):
            value = value.tolist()
        maybe = tuple(_point(p) for p in value) if isinstance(value, (list, tuple)) else ()
        points = tuple(p for p in maybe if p is not None)
        if len(points) < 2 or len(points) != len(maybe):
            raise InvalidParameterError(f"`{name}` must be at least two finite points (x, y, z).", name)
        return points

    def to_data(self, value: tuple[Point, ...]) -> Any:
        return [list(p) for p in value]


def timing_value(presets: Callable[[str], DistanceFunction | None]) -> Named[DistanceFunction]:
    """The kind of a timing option: a named function, or (a plain name) a timing preset."""
    return Named(TIMINGS.parse, DistanceFunction, "sine", presets, lambda f: f.text())


def orientation_value() -> Named[Orientation]:
    """The kind of an orientation option (:mod:`..orientation`)."""
    return Named(Orientation.from_text, Orientation, "rmf:bank=1", to_text=lambda o: o.to_text())


def family_value() -> Named[Family]:
    """The kind of an interpolation-family option (:data:`~..paths.families.FAMILIES`)."""
    return Named(FAMILIES.parse, Family, "catmull-rom", to_text=lambda f: f.to_text())

__all__ = [
    "AXIS_CHOICES", "Axis", "Choice", "Frame", "FrameRange", "GeoPoint", "Name", "NameOrPoint", "Named", "Number",
    "OrientationKeys", "Points", "Switch", "Table", "Track", "Up", "Value", "Whole", "family_value", "orientation_value",
    "point_from_text", "timing_value",
]
