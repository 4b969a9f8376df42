"""A measured track made fit to smooth and fit: split at its gaps, its glitches set aside.

Real tracks (GPS, drones, phones, mocap with dropped markers) are not the evenly sampled
points the lecture's rules assume.  Here, by robust rules whose thresholds are settings:

- **gaps**: the file's own pieces (GPX track segments) stay apart; within a piece a new
  one starts where the time step is much longer than the typical step (a pause with the
  receiver off, ``gap_time`` × the median step) or, without times, where the jump is
  much longer than the typical jump (``gap_jump`` × the median distance);
- **glitches**: a point reached and left much faster than the track's typical speed
  (``glitch_speed`` × the median speed, or the median step without times) while its two
  neighbours are close to each other -- a spike out and back -- is reported and, by
  default, left out;
- **times** must not go backwards (named), and repeated points at one time are merged.

The typical values are medians, so a few bad points do not move them.
"""

from __future__ import annotations

import dataclasses

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import InvalidParameterError, PathError
from ..messages import Message

Array = NDArray[np.float64]


@dataclasses.dataclass(frozen=True)
class CleaningOptions:
    """The thresholds of :func:`clean_track`, each a multiple of the track's typical value.

    Attributes
    ----------
    gap_time : float
        A time step longer than this many typical steps starts a new piece (0: never).
    gap_jump : float
        Without times: a jump longer than this many typical steps starts a new piece (0: never).
    glitch_speed : float
        A point reached and left faster than this many times the typical speed is a
        glitch (0: none are looked for).
    keep_glitches : bool
        Keep glitches in the track (they are still reported).
    """

    gap_time: float = 10.0
    gap_jump: float = 20.0
    glitch_speed: float = 8.0
    keep_glitches: bool = False

    def __post_init__(self) -> None:
        for name in ("gap_time", "gap_jump", "glitch_speed"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not (np.isfinite(value) and value >= 0):
                raise InvalidParameterError(f"`{name}` must be 0 (off) or a positive multiple, got {value!r}.", name)
            if 0 < value <= 1:
                raise InvalidParameterError(
                    f"`{name}` is a multiple of the typical value: it must be more than 1 (or 0: off), got {value!r}.", name
                )


@dataclasses.dataclass(frozen=True)
class TrackPiece:
    """Points recorded without a break.

    Attributes
    ----------
    points : ndarray, shape (n, 3)
    times : ndarray, shape (n,) or None
        Seconds (increasing), when the track has them.
    index : ndarray of int, shape (n,)
        Where each point was in the input (for messages and to map results back).
    """

    points: Array
    times: Array | None
    index: NDArray[np.intp]


@dataclasses.dataclass(frozen=True)
class CleanTrack:
    """A track split into pieces, with what was found on the way.

    Attributes
    ----------
    pieces : tuple of TrackPiece
    gaps : tuple of (int, str)
        ``(i, why)``: a new piece starts at input point ``i``.
    glitches : tuple of int
        Input points found to be glitches (left out unless ``keep_glitches``).
    messages : list of Message
    """

    pieces: tuple[TrackPiece, ...]
    gaps: tuple[tuple[int, str], ...]
    glitches: tuple[int, ...]
    messages: list[Message]

    @property
    def points(self) -> int:
        return sum(len(p.points) for p in self.pieces)


def _steps(points: Array) -> Array:
    return np.linalg.norm(np.diff(points, axis=0), axis=1)


def _typical(values: Array) -> float:
    """The median of the positive values (0 when there are none)."""
    positive = values[values > 0]
    return float(np.median(positive)) if positive.size else 0.0


def find_glitches(points: Array, times: Array | None, factor: float) -> NDArray[np.intp]:
    """Indices of spikes: a point reached and left ``factor`` times faster than typical
    while its neighbours are near each other (a step out and back, not a turn)."""
    if factor <= 0 or len(points) < 3:
        return np.zeros(0, dtype=np.intp)
    step = _steps(points)
    if times is not None:
        dt = np.diff(times)
        rate = np.divide(step, dt, out=np.zeros_like(step), where=dt > 0)
        skip_dt = times[2:] - times[:-2]
        skip = np.linalg.norm(points[2:] - points[:-2], axis=1) / np.where(skip_dt > 0, skip_dt, np.inf)
    else:
        rate = step
        skip = np.linalg.norm(points[2:] - points[:-2], axis=1) / 2.0
    typical = _typical(rate)
    if typical == 0.0:
        return np.zeros(0, dtype=np.intp)
    limit = factor * typical
    inner = (rate[:-1] > limit) & (rate[1:] > limit) & (skip < 0.5 * np.minimum(rate[:-1], rate[1:]))
    return np.flatnonzero(inner) + 1


def clean_track(
    points: ArrayLike,
    times: ArrayLike | None = None,
    pieces: ArrayLike | None = None,
    options: CleaningOptions | None = None,
    source: str = "the track",
) -> CleanTrack:
    """Split a measured track into pieces at its gaps and set its glitches aside.

    Parameters
    ----------
    points : array_like, shape (n, 3)
        Positions in order of recording (metres, or scene units).
    times : array_like, shape (n,), optional
        When each was recorded, seconds.  NaN for a point without a time (a GPX file may
        leave some out): such a point is kept, its time interpolated from neighbours.
    pieces : array_like of int, shape (n,), optional
        The piece each point belongs to in the file (GPX track segments); never joined.
    options : CleaningOptions, optional
    source : str
        What the track is, for messages (``"ride.gpx"``).

    Raises
    ------
    PathError
        Times that go backwards (the first such point named), too few points.
    """
    opts = options or CleaningOptions()
    p = np.asarray(points, dtype=np.float64)
    if p.ndim != 2 or p.shape[1] != 3 or len(p) < 2:
        raise PathError(f"{source} needs at least two points (x, y, z), got shape {p.shape}.", "points")
    if not np.isfinite(p).all():
        bad = int(np.flatnonzero(~np.isfinite(p).all(axis=1))[0])
        raise PathError(f"Point {bad} of {source} is not finite.", "points")
    n = len(p)
    t = None if times is None else np.asarray(times, dtype=np.float64).copy()
    missing = 0
    if t is not None:
        if t.shape != (n,):
            raise PathError(f"{source}: one time per point is needed, got {t.shape} for {n} points.", "times")
        known = ~np.isnan(t)
        if not np.isfinite(t[known]).all():
            bad = int(np.flatnonzero(known & ~np.isfinite(t))[0])
            raise PathError(f"The time of point {bad} of {source} is {t[bad]}; give a time in seconds, or none.", "times")
        if not known.any():
            t = None
        elif not known.all():
            missing = int((~known).sum())
            t[~known] = np.interp(np.flatnonzero(~known), np.flatnonzero(known), t[known])
    part = np.zeros(n, dtype=np.intp) if pieces is None else np.asarray(pieces, dtype=np.intp)
    messages: list[Message] = []
    if missing:
        messages.append(Message.info(f"{missing} point(s) of {source} had no time; interpolated from their neighbours."))

    # Times within a piece must not go back; equal times at one place are one point.
    keep = np.ones(n, dtype=bool)
    if t is not None:
        same_piece = part[1:] == part[:-1]
        back = np.flatnonzero(same_piece & (np.diff(t) < 0))
        if back.size:
            i = int(back[0]) + 1
            raise PathError(
                f"The times of {source} go backwards at point {i} ({t[i]:.6g} s after {t[i - 1]:.6g} s); "
                "sort the points by time, or keep the segments apart.",
                "times",
            )
        repeated = same_piece & (np.diff(t) == 0)
        if repeated.any():
            # Points logged at one time (a receiver that writes whole seconds) are one
            # point: where they are on average.
            group = np.concatenate([[0], np.cumsum(~repeated)])
            size = np.bincount(group)
            mean = np.stack([np.bincount(group, weights=p[:, d]) for d in range(3)], axis=1) / size[:, None]
            first = np.flatnonzero(np.concatenate([[True], ~repeated]))
            spread = np.linalg.norm(p - mean[group], axis=1).max()
            p = p.copy()
            p[first] = mean
            keep[1:] &= ~repeated
            messages.append(Message.info(
                f"{int(repeated.sum())} point(s) of {source} share a time with the point before"
                + (f"; each such group is one point where they are on average (up to {spread:.3g} apart)."
                   if spread > 0 else "; they were one point.")
            ))

    glitches: list[int] = []
    gaps: list[tuple[int, str]] = []
    out: list[TrackPiece] = []
    for k in np.unique(part):
        members = np.flatnonzero((part == k) & keep)
        if len(members) < 1:
            continue
        if out:
            gaps.append((int(members[0]), "a new segment in the file"))
        # Glitches first: a spike out and back is not a gap, and must not split the piece.
        found = members[find_glitches(p[members], None if t is None else t[members], opts.glitch_speed)]
        glitches.extend(int(i) for i in found)
        runs = _split(p, t, np.setdiff1d(members, found), opts, gaps)
        if opts.keep_glitches and len(found):
            starts = np.array([r[0] for r in runs])
            for g in found:
                k = max(int(np.searchsorted(starts, g, side="right")) - 1, 0)
                runs[k] = np.sort(np.append(runs[k], g))
        for run in runs:
            if len(run):
                out.append(TrackPiece(p[run], None if t is None else t[run], run))
    if glitches:
        messages.append(Message.warning(
            f"{len(glitches)} glitch(es) in {source} at point(s) {', '.join(map(str, glitches[:8]))}"
            f"{' ...' if len(glitches) > 8 else ''}: reached and left much faster than the track moves"
            + (" (kept)." if opts.keep_glitches else "; left out.")
        ))
    inner_gaps = [g for g in gaps if g[1] != "a new segment in the file"]
    if inner_gaps:
        messages.append(Message.info(
            f"{source} has {len(inner_gaps)} gap(s), kept apart: "
            + "; ".join(f"at point {i}: {why}" for i, why in inner_gaps[:6]) + ("..." if len(inner_gaps) > 6 else "")
        ))
    return CleanTrack(tuple(out), tuple(gaps), tuple(glitches), messages)


def _split(p: Array, t: Array | None, members: NDArray[np.intp], opts: CleaningOptions,
           gaps: list[tuple[int, str]]) -> list[NDArray[np.intp]]:
    """The runs of one piece of the file, split where a pause or a jump breaks it."""
    if len(members) < 2:
        return [members]
    cut = np.zeros(len(members) - 1, dtype=bool)
    why: dict[int, str] = {}
    if t is not None and opts.gap_time > 0:
        dt = np.diff(t[members])
        typical = _typical(dt)
        long = dt > opts.gap_time * typical if typical > 0 else np.zeros_like(cut)
        for i in np.flatnonzero(long):
            why[int(i)] = f"{dt[i]:.4g} s without a point (typically {typical:.3g} s)"
        cut |= long
    if t is None and opts.gap_jump > 0:
        step = _steps(p[members])
        typical = _typical(step)
        long = step > opts.gap_jump * typical if typical > 0 else np.zeros_like(cut)
        for i in np.flatnonzero(long):
            why[int(i)] = f"a jump of {step[i]:.4g} (typically {typical:.3g})"
        cut |= long
    runs = np.split(members, np.flatnonzero(cut) + 1)
    for i in sorted(why):
        gaps.append((int(members[i + 1]), why[i]))
    return runs
