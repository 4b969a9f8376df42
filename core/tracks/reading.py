"""A measured track from a file: GPX (latitude, longitude, elevation, time) or CSV (x, y, z
with optional t), as points in scene units with their times and the file's pieces."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from ..errors import SpecError
from ..messages import Message
from ..tables import read_points
from .geodesy import local_metres
from .gpx import GpxFile, Piece, read_gpx

TRACK_SUFFIXES = (".gpx", ".csv", ".txt")


@dataclasses.dataclass(frozen=True)
class RawTrack:
    """A track as the file gives it.

    Attributes
    ----------
    name : str
        The file's stem (the new curve is named after it).
    points : ndarray, shape (n, 3)
        Scene units: for GPX metres, x east, y north, z up (:mod:`.geodesy`).
    times : ndarray, shape (n,) or None
        Seconds from the first recorded time; NaN where a GPX point has none.
    pieces : ndarray of int, shape (n,)
        The file's piece of each point (a GPX track segment, a route); 0 for a CSV.
    description : str
    messages : list of Message
    """

    name: str
    points: NDArray[np.float64]
    times: NDArray[np.float64] | None
    pieces: NDArray[np.intp]
    description: str
    messages: list[Message]


def read_track(path: str | Path, origin: tuple[float, float, float] | None = None) -> RawTrack:
    """Read a ``.gpx`` or ``.csv`` track.

    Parameters
    ----------
    origin : (latitude, longitude, elevation), optional
        GPX only: where the world origin is (default: the first point).

    Raises
    ------
    SpecError
        An unreadable file, not GPX or CSV, or what :func:`.gpx.parse_gpx` and
        :func:`~..tables.read_points` refuse (with the line).
    """
    p = Path(path)
    suffix = p.suffix.lower()
    if suffix not in TRACK_SUFFIXES:
        raise SpecError(f"{p.name}: a track is a .gpx or a .csv file, not {suffix or 'a file without a suffix'}.", "track")
    if suffix != ".gpx":
        times, points = read_points(p)
        return RawTrack(p.stem, points, times, np.zeros(len(points), dtype=np.intp),
                        f"the {len(points)} points of {p.name}", [])
    gpx = read_gpx(p)
    pieces, left_out = _path_pieces(gpx)
    gpx = dataclasses.replace(gpx, pieces=pieces)
    lat = np.concatenate([piece.latitude for piece in gpx.pieces])
    lon = np.concatenate([piece.longitude for piece in gpx.pieces])
    ele = np.concatenate([piece.elevation for piece in gpx.pieces])
    t = np.concatenate([piece.time for piece in gpx.pieces])
    ids = np.concatenate([np.full(len(piece), k, dtype=np.intp) for k, piece in enumerate(gpx.pieces)])
    points = local_metres(lat, lon, ele, origin)
    times = None if not np.isfinite(t).any() else t - np.nanmin(t)
    extent = float(np.linalg.norm(points[:, :2] - points[0, :2], axis=1).max())
    kinds = sorted({piece.kind for piece in gpx.pieces})
    messages = [Message.info(
        f"{p.name}: {gpx.points} points in {len(gpx.pieces)} piece(s) ({', '.join(kinds)}), in metres east, north and "
        f"up of {'the first point' if origin is None else 'the origin given'} ({lat[0]:.6f}°, {lon[0]:.6f}°); over "
        f"its {extent / 1000:.3g} km the tangent-plane projection shortens distances by {_shortening(extent):.1g}."
    )]
    if left_out:
        messages.append(Message.info(f"{p.name}: the path is its {pieces[0].kind.rstrip('s')}s; {left_out} are not "
                                     "part of it."))
    if not np.isfinite(ele).all():
        messages.append(Message.info(f"{p.name}: {int((~np.isfinite(ele)).sum())} point(s) have no elevation; "
                                     "they are at the origin's."))
    if times is None:
        messages.append(Message.info(f"{p.name}: no times; gaps are found from the distances alone."))
    return RawTrack(p.stem, points, times, ids, f"the {gpx.points} points of {p.name}", messages)


def _path_pieces(gpx: GpxFile) -> tuple[tuple[Piece, ...], str]:
    """The pieces that are the path: the tracks (what was recorded); without tracks the
    routes (what was planned); without either the waypoints (surveyed points).  And what
    was left out, for the message ("its 2 waypoints").  A kind with a single point is no
    path: the next is taken."""
    kinds = [k for k in ("track", "route", "waypoints") if any(piece.kind == k for piece in gpx.pieces)]
    kind = next((k for k in kinds if sum(len(piece) for piece in gpx.pieces if piece.kind == k) >= 2), kinds[0])
    chosen = tuple(piece for piece in gpx.pieces if piece.kind == kind)
    others = [piece for piece in gpx.pieces if piece.kind != kind]
    tracks = sum(len(piece) for piece in others if piece.kind == "track")
    routes = sum(1 for piece in others if piece.kind == "route")
    waypoints = sum(len(piece) for piece in others if piece.kind == "waypoints")
    words = ([f"{tracks} track point(s)"] * bool(tracks) + [f"{routes} route(s)"] * bool(routes)
             + [f"{waypoints} waypoint(s)"] * bool(waypoints))
    return chosen, ("its " + " and ".join(words)) if words else ""


def _shortening(distance: float) -> float:
    """Relative shortening of the orthographic tangent-plane projection at ``distance`` m."""
    return float(1.0 - np.cos(distance / 6371000.0))


def track_rows(path: str | Path, origin: tuple[float, float, float] | None = None) -> NDArray[np.float64]:
    """A track as rows (t, x, y, z, piece) -- what a fit takes; ``t`` is NaN where a GPX
    point has no time (the fit interpolates a few, and says so), ``piece`` the file's
    segment.

    Raises
    ------
    SpecError
        The file has no times at all (a fit needs when each position was recorded).
    """
    track = read_track(path, origin)
    if track.times is None:
        raise SpecError(f"{Path(path).name}: the points have no times, which a fit needs (t,x,y,z or GPX <time>).", "times")
    return np.column_stack([track.times, track.points, track.pieces])
