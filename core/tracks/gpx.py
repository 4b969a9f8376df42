"""Reading GPX, the GPS exchange format (versions 1.0 and 1.1), with Python's own XML parser.

A GPX file holds tracks (``<trk>``) made of track segments (``<trkseg>``) of points
(``<trkpt lat= lon=>`` with optional ``<ele>`` metres and ``<time>`` ISO 8601), routes
(``<rte>`` of ``<rtept>``) and waypoints (``<wpt>``).  Each track segment, each route
and the waypoints together become one :class:`Piece`: a GPS receiver starts a new
segment when it loses its fix, so the pieces are kept apart.

Everything the file states badly is refused with the file, line and what to fix: text
that is not XML (line and column), no points at all, a latitude or longitude out of
range, a time that is not a time.  Times that go backwards are left to
:mod:`.cleaning`, which names them.
"""

from __future__ import annotations

import dataclasses
import datetime as _dt
import math
import xml.etree.ElementTree as ET
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..errors import SpecError

Array = NDArray[np.float64]


@dataclasses.dataclass(frozen=True)
class Piece:
    """One run of points: a track segment, a route, or the waypoints.

    Attributes
    ----------
    kind : {"track", "route", "waypoints"}
    name : str
        The track's or route's ``<name>`` (with the segment's number), for messages.
    latitude, longitude : ndarray, shape (n,)
        Degrees (WGS 84).
    elevation : ndarray, shape (n,)
        Metres above the ellipsoid or geoid as the receiver wrote it; NaN where absent.
    time : ndarray, shape (n,)
        Seconds since 1970-01-01 UTC; NaN where absent.
    """

    kind: str
    name: str
    latitude: Array
    longitude: Array
    elevation: Array
    time: Array

    def __len__(self) -> int:
        return len(self.latitude)


@dataclasses.dataclass(frozen=True)
class GpxFile:
    """The pieces of one GPX file, tracks first, then routes, then waypoints, and the
    version it declares (``"1.0"``, ``"1.1"``; from its namespace when it says none)."""

    source: str
    pieces: tuple[Piece, ...]
    version: str = ""

    @property
    def points(self) -> int:
        return sum(len(p) for p in self.pieces)


def _local(tag: str) -> str:
    """``{http://www.topografix.com/GPX/1/1}trkpt`` -> ``trkpt`` (both versions' namespaces)."""
    return tag.rpartition("}")[2]


def _child_text(element: ET.Element, name: str) -> str | None:
    for child in element:
        if _local(child.tag) == name:
            return (child.text or "").strip()
    return None


def parse_time(text: str, where: str) -> float:
    """An ISO 8601 time (``2026-05-01T10:22:03Z``, offsets and fractions too) as UTC seconds."""
    value = text.strip()
    if value.endswith(("Z", "z")):
        value = value[:-1] + "+00:00"
    try:
        moment = _dt.datetime.fromisoformat(value)
    except ValueError:
        raise SpecError(f"{where}: <time> {text!r} is not an ISO 8601 time (such as 2026-05-01T10:22:03Z).", "time") from None
    if moment.tzinfo is None:  # GPX times are UTC; a receiver that omits the zone means UTC
        moment = moment.replace(tzinfo=_dt.UTC)
    return moment.timestamp()


def _number(element: ET.Element, key: str, low: float, high: float, where: str) -> float:
    raw = element.get(key)
    if raw is None:
        raise SpecError(f"{where}: the point has no {key}=.", key)
    try:
        value = float(raw)
    except ValueError:
        raise SpecError(f"{where}: {key}={raw!r} is not a number.", key) from None
    if not (math.isfinite(value) and low <= value <= high):
        raise SpecError(f"{where}: {key}={raw} is out of range ({low:g} to {high:g} degrees).", key)
    return value


def _piece(kind: str, name: str, points: list[ET.Element], lines: dict[int, int] | None, source: str) -> Piece:
    """The numbers of a run of points, converted all at once; ``lines`` (where each
    element starts) only when a point is known to be wrong, to say where."""
    if lines is None:
        raw = [_raw(pt) for pt in points]
        try:
            lat, lon = (np.array([r[k] for r in raw], dtype=np.float64) for k in (0, 1))
            ele = np.array([np.nan if r[2] is None else r[2] for r in raw], dtype=np.float64)
            ok = bool((np.abs(lat) <= 90).all() and (np.abs(lon) <= 180).all() and np.isfinite(lat).all()
                      and np.isfinite(lon).all())
        except (TypeError, ValueError):
            ok = False
        if ok:
            try:
                t = np.array([np.nan if r[3] is None else parse_time(r[3], source) for r in raw], dtype=np.float64)
            except SpecError:
                raise _NeedsLines() from None
            return Piece(kind, name, lat, lon, ele, t)
        raise _NeedsLines()
    n = len(points)
    lat, lon, ele, t = (np.full(n, np.nan) for _ in range(4))
    for i, pt in enumerate(points):
        line = lines.get(id(pt), 0)
        where = f"{source}, line {line}" if line else f"{source}, {name} point {i}"
        lat[i] = _number(pt, "lat", -90.0, 90.0, where)
        lon[i] = _number(pt, "lon", -180.0, 180.0, where)
        text = _child_text(pt, "ele")
        if text:
            try:
                ele[i] = float(text)
            except ValueError:
                raise SpecError(f"{where}: <ele> {text!r} is not a number of metres.", "ele") from None
        text = _child_text(pt, "time")
        if text:
            t[i] = parse_time(text, where)
    return Piece(kind, name, lat, lon, ele, t)


class _NeedsLines(Exception):
    """A point is wrong: read the file again, noting lines, to say which."""


def _raw(pt: ET.Element) -> tuple[str | None, str | None, str | None, str | None]:
    """A point's lat, lon, ele and time as the file writes them (None where absent)."""
    ele = time = None
    for child in pt:
        tag = _local(child.tag)
        if tag == "ele":
            ele = (child.text or "").strip() or None
        elif tag == "time":
            time = (child.text or "").strip() or None
    return pt.get("lat"), pt.get("lon"), ele, time


def _parse_with_lines(data: str | bytes, source: str) -> tuple[ET.Element, dict[int, int]]:
    """The document's root, and the line each element starts on (for messages).

    Bytes are decoded by the parser, as the XML declaration says (UTF-8 by default).
    """
    parser: ET.XMLPullParser[ET.Element] = ET.XMLPullParser(events=("start",))
    lines: dict[int, int] = {}
    root: ET.Element | None = None
    chunks: list[Any] = list(data.splitlines(keepends=True))
    if not any(c.strip() for c in chunks):
        raise SpecError(f"{source}: the file is empty.", "file")
    if not any(c.strip() for c in chunks):
        raise SpecError(f"{source}: the file is empty.", "file")
    # Feed line by line so each element's start line is known.
    for number, line in enumerate(chunks, start=1):
        try:
            parser.feed(line)
            events: list[Any] = list(parser.read_events())
            for _, element in events:
                if isinstance(element, ET.Element):  # "start" events carry the element
                    lines[id(element)] = number
                    if root is None:
                        root = element
        except ET.ParseError as exc:
            row, column = exc.position
            raise SpecError(f"{source}: not valid XML at line {row}, column {column + 1}: {exc.msg}.", "file") from None
    try:
        parser.close()
    except ET.ParseError as exc:
        row, column = exc.position
        raise SpecError(f"{source}: not valid XML at line {row}, column {column + 1}: {exc.msg}.", "file") from None
    assert root is not None  # XML with no element does not parse
    return root, lines


def parse_gpx(text: str | bytes, source: str = "track.gpx") -> GpxFile:
    """Read the text (or the bytes) of a GPX file.

    Raises
    ------
    SpecError
        Not XML (with line and column), not GPX, no points, a coordinate out of range
        or a time that is not one (with the line).
    """
    try:
        # Fast: the whole text at once, no lines noted.  A wrong point is then read again
        # noting lines, so that its message says where it is.
        return _read(_parse_fast(text, source), None, source)
    except _NeedsLines:
        root, lines = _parse_with_lines(text, source)
        return _read(root, lines, source)


def _parse_fast(data: str | bytes, source: str) -> ET.Element:
    if not (data.strip() if isinstance(data, bytes) else data.lstrip("\ufeff").strip()):
        raise SpecError(f"{source}: the file is empty.", "file")
    parser = ET.XMLParser()
    try:
        parser.feed(data)
        return parser.close()
    except ET.ParseError as exc:
        row, column = exc.position
        raise SpecError(f"{source}: not valid XML at line {row}, column {column + 1}: {exc.msg}.", "file") from None


def _read(root: ET.Element, lines: dict[int, int] | None, source: str) -> GpxFile:
    if _local(root.tag) != "gpx":
        raise SpecError(f"{source}: not a GPX file (its root element is <{_local(root.tag)}>, not <gpx>).", "file")
    pieces: list[Piece] = []
    waypoints: list[ET.Element] = []
    routes: list[Piece] = []
    for number, child in enumerate(root, start=1):
        kind = _local(child.tag)
        if kind == "trk":
            name = _child_text(child, "name") or f"track {number}"
            segments = [s for s in child if _local(s.tag) == "trkseg"]
            for k, seg in enumerate(segments, start=1):
                pts = [p for p in seg if _local(p.tag) == "trkpt"]
                if pts:  # an empty segment holds nothing to keep apart
                    label = f"{name}, segment {k}" if len(segments) > 1 else name
                    pieces.append(_piece("track", label, pts, lines, source))
        elif kind == "rte":
            name = _child_text(child, "name") or f"route {number}"
            pts = [p for p in child if _local(p.tag) == "rtept"]
            if pts:
                routes.append(_piece("route", name, pts, lines, source))
        elif kind == "wpt":
            waypoints.append(child)
    pieces += routes
    if waypoints:
        pieces.append(_piece("waypoints", "waypoints", waypoints, lines, source))
    if not pieces:
        raise SpecError(f"{source}: the file has no track points, route points or waypoints.", "file")
    version = root.get("version") or ("1.0" if "GPX/1/0" in root.tag else "1.1" if "GPX/1/1" in root.tag else "")
    return GpxFile(source, tuple(pieces), version)


def read_gpx(path: str | Path) -> GpxFile:
    """Read a GPX file (see :func:`parse_gpx`)."""
    p = Path(path)
    try:
        data = p.read_bytes()
    except OSError as exc:
        raise SpecError(f"{p.name}: cannot read it: {exc}.", str(p)) from None
    return parse_gpx(data, p.name)
