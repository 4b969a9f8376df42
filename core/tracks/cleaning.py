"""A measured track made fit to smooth and fit: split at its gaps, its glitches set aside.

Real tracks (GPS, drones, phones, mocap with dropped markers) are not the evenly sampled
points the lecture's rules assume.  Here, by robust rules whose thresholds are settings:

- **gaps**: the file's own pieces (GPX track segments) stay apart; within a piece a new
  one starts where the time step is much longer than the typical step (a pause with the
  receiver off, ``gap_time`` × the median step) or, without times, where the jump is
  much longer than the typical jump (``gap_jump`` × the median distance);
- **glitches**, reported and by default left out: a point reached and left much faster
  than the track's typical speed (``glitch_speed`` × the median speed, or the median step
  without times) while its two neighbours are close to each other -- a spike out and
  back (or an end point left that fast, the receiver still finding its fix); or a
  point far off the line of its neighbours: farther from the running median
  of the five around it than ``glitch_offset`` × the median such distance (a Hampel
  filter) and than three typical steps, so that no corner or hairpin is taken for one;
- **times**, piece by piece: they must not go backwards (named); points at one time are
  one point (where they are on average); a few missing are interpolated; a piece where
  most are missing, or whose times barely change (a receiver without a clock writes one
  time for every point), is a piece without times, said so.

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
    glitch_offset : float
        A point farther from the running median of its neighbours than this many times
        the track's typical such distance (and than three typical steps) is a glitch (0:
        none are looked for).
    """

    gap_time: float = 10.0
    gap_jump: float = 20.0
    glitch_speed: float = 8.0
    keep_glitches: bool = False
    glitch_offset: float = 6.0

    def __post_init__(self) -> None:
        for name in ("gap_time", "gap_jump", "glitch_speed", "glitch_offset"):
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
        Seconds (increasing), when the piece has usable times.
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


def find_offsets(points: Array, factor: float) -> NDArray[np.intp]:
    """Indices of points far off the line of their neighbours: farther from the running
    median of the five points around them (each coordinate's median, robust to two bad
    points) than ``factor`` times the median such distance, and than three typical steps
    (the tip of a hairpin turn is up to two steps off that median; it is no glitch)."""
    n = len(points)
    if factor <= 0 or n < 5:
        return np.zeros(0, dtype=np.intp)
    window = np.lib.stride_tricks.sliding_window_view(points, 5, axis=0)  # (n - 4, 3, 5)
    median = np.median(window, axis=2)
    offset = np.linalg.norm(points[2:-2] - median, axis=1)
    typical = float(np.median(offset))
    step = _typical(_steps(points))
    far = offset > max(factor * typical, 3.0 * step)
    return np.flatnonzero(far) + 2


def find_glitches(points: Array, times: Array | None, factor: float) -> NDArray[np.intp]:
    """Indices of spikes: a point reached and left ``factor`` times faster than typical
    while its neighbours are near each other (a step out and back, not a turn)."""
    if factor <= 0 or len(points) < 3:
        return np.zeros(0, dtype=np.intp)
    rate = _rates(points, times)
    gone = np.linalg.norm(points[2:] - points[:-2], axis=1)
    if times is not None:
        skip_dt = times[2:] - times[:-2]
        skip = gone / np.where(skip_dt > 0, skip_dt, np.inf)
    else:
        skip = gone / 2.0
    typical = _typical(rate)
    if typical == 0.0:
        return np.zeros(0, dtype=np.intp)
    limit = factor * typical
    inner = (rate[:-1] > limit) & (rate[1:] > limit) & (skip < 0.5 * np.minimum(rate[:-1], rate[1:]))
    return np.flatnonzero(inner) + 1


def _rates(points: Array, times: Array | None) -> Array:
    """Speed of each step (or its length, without times), shape (n - 1,)."""
    step = _steps(points)
    if times is None:
        return step
    dt = np.diff(times)
    return np.divide(step, dt, out=np.zeros_like(step), where=dt > 0)


def _end_glitches(points: Array, times: Array | None, factor: float) -> NDArray[np.intp]:
    """An end point left ``factor`` times faster than typical while the next step is at
    the track's own speed: a receiver still finding its fix as a segment starts (or
    losing it as it ends)."""
    if factor <= 0 or len(points) < 3:
        return np.zeros(0, dtype=np.intp)
    rate = _rates(points, times)
    limit = factor * _typical(rate)
    if limit == 0.0:
        return np.zeros(0, dtype=np.intp)
    first = [0] if rate[0] > limit and rate[1] <= limit else []
    last = [len(points) - 1] if rate[-1] > limit and rate[-2] <= limit else []
    return np.array(first + last, dtype=np.intp)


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
        leave some out): a few such points in a piece get times interpolated from their
        neighbours; a piece where most are missing has no times.
    pieces : array_like of int, shape (n,), optional
        The piece each point belongs to in the file (GPX track segments); never joined.
    options : CleaningOptions, optional
    source : str
        What the track is, for messages (``"ride.gpx"``).

    Raises
    ------
    PathError
        Times that go backwards or are infinite (the first such point named), too few
        points.
    """
    opts = options or CleaningOptions()
    p = np.array(points, dtype=np.float64)  # a copy: points at one time are merged in it
    if p.ndim != 2 or p.shape[1] != 3:
        raise PathError(f"{source}: points must be (x, y, z) rows, got shape {p.shape}.", "points")
    if len(p) < 2:
        raise PathError(f"{source} has {len(p)} point(s); a path needs at least two.", "points")
    if not np.isfinite(p).all():
        bad = int(np.flatnonzero(~np.isfinite(p).all(axis=1))[0])
        raise PathError(f"Point {bad} of {source} is not finite.", "points")
    n = len(p)
    t = None if times is None else np.array(times, dtype=np.float64)
    if t is not None:
        if t.shape != (n,):
            raise PathError(f"{source}: one time per point is needed, got {t.shape} for {n} points.", "times")
        infinite = np.flatnonzero(np.isinf(t))
        if infinite.size:
            bad = int(infinite[0])
            raise PathError(f"The time of point {bad} of {source} is {t[bad]}; give a time in seconds, or none.", "times")
        if np.isnan(t).all():
            t = None
    part = np.zeros(n, dtype=np.intp) if pieces is None else np.asarray(pieces, dtype=np.intp)
    several = len(np.unique(part)) > 1
    notes = _Notes()
    glitches: list[int] = []
    gaps: list[tuple[int, str]] = []
    out: list[TrackPiece] = []
    for k in np.unique(part):
        members = np.flatnonzero(part == k)
        where = f"piece {int(k)} of {source}" if several else source
        tk = None if t is None else _piece_times(t[members], members, where, notes)
        if tk is not None:
            members, tk = _merge_equal_times(p, members, tk, notes)
        if out:
            gaps.append((int(members[0]), "a new segment in the file"))
        # Glitches first: a spike out and back is not a gap, and must not split the piece.
        found = np.union1d(find_glitches(p[members], tk, opts.glitch_speed), find_offsets(p[members], opts.glitch_offset))
        glitches.extend(int(i) for i in members[found])
        runs = _split(p, tk, members, ~np.isin(np.arange(len(members)), found), opts, gaps)
        # A gap makes new ends: the first point after a pause may be a fix still settling.
        for r, run in enumerate(runs):
            t_run = None if tk is None else tk[np.searchsorted(members, run)]
            ends = _end_glitches(p[run], t_run, opts.glitch_speed)
            if len(ends):
                found = np.union1d(found, np.searchsorted(members, run[ends]))
                glitches.extend(int(i) for i in run[ends])
                runs[r] = np.delete(run, ends)
        if opts.keep_glitches and len(found):
            # Back into the run they fall in (a kept spike must not split a piece either).
            starts = np.array([r[0] if len(r) else -1 for r in runs])
            for g in members[found]:
                r = max(int(np.searchsorted(starts, g, side="right")) - 1, 0)
                runs[r] = np.sort(np.append(runs[r], g))
        for run in runs:
            if len(run):
                local = np.searchsorted(members, run)
                out.append(TrackPiece(p[run], None if tk is None else tk[local], run))
    messages = notes.messages(source)
    if glitches:
        messages.append(Message.warning(
            f"{len(set(glitches))} glitch(es) in {source} at point(s) {', '.join(map(str, sorted(set(glitches))[:8]))}"
            f"{' ...' if len(glitches) > 8 else ''}: reached and left much faster than the track moves, or far off "
            "the line of their neighbours" + (" (kept)." if opts.keep_glitches else "; left out.")
        ))
    inner_gaps = [g for g in gaps if g[1] != "a new segment in the file"]
    if inner_gaps:
        messages.append(Message.info(
            f"{source} has {len(inner_gaps)} gap(s), kept apart: "
            + "; ".join(f"at point {i}: {why}" for i, why in inner_gaps[:6]) + ("..." if len(inner_gaps) > 6 else "")
        ))
    return CleanTrack(tuple(out), tuple(gaps), tuple(sorted(set(glitches))), messages)


class _Notes:
    """What cleaning found about times, gathered over the pieces and said once each."""

    def __init__(self) -> None:
        self.interpolated = 0
        self.merged = 0
        self.spread = 0.0
        self.ignored: list[str] = []

    def messages(self, source: str) -> list[Message]:
        out = [Message.warning(text) for text in self.ignored]
        if self.interpolated:
            out.append(Message.info(f"{self.interpolated} point(s) of {source} had no time; interpolated from their "
                                    "neighbours."))
        if self.merged:
            out.append(Message.info(
                f"{self.merged} point(s) of {source} share a time with the point before"
                + (f"; each such group is one point where they are on average (up to {self.spread:.3g} apart)."
                   if self.spread > 0 else "; they were one point.")
            ))
        return out


def _piece_times(tk: Array, members: NDArray[np.intp], where: str, notes: _Notes) -> Array | None:
    """The times of one piece, complete, or None when it has none worth using."""
    known = ~np.isnan(tk)
    count = len(tk)
    if not known.any():
        return None
    if known.sum() < max(2, int(np.ceil(0.5 * count))):
        notes.ignored.append(f"Only {int(known.sum())} of the {count} points of {where} have times; its times are "
                             "ignored (gaps are found from the distances).")
        return None
    if len(np.unique(tk[known])) < 0.5 * known.sum():
        notes.ignored.append(
            f"The {int(known.sum())} times of {where} take only {len(np.unique(tk[known]))} values (a receiver without "
            "a clock?); they are ignored (gaps are found from the distances)."
        )
        return None
    out = tk.copy()
    if not known.all():
        have = np.flatnonzero(known)
        steps = np.diff(out[have]) / np.diff(have)
        step = float(np.median(steps[steps > 0])) if (steps > 0).any() else 0.0
        missing = np.flatnonzero(~known)
        # Inside: between the neighbours' times; before the first or after the last
        # time: a typical step per point.
        inside = np.interp(missing, have, out[have])
        before, after = missing < have[0], missing > have[-1]
        inside[before] = out[have[0]] - step * (have[0] - missing[before])
        inside[after] = out[have[-1]] + step * (missing[after] - have[-1])
        out[missing] = inside
        notes.interpolated += len(missing)
    back = np.flatnonzero(np.diff(out) < 0)
    if back.size:
        i = int(back[0]) + 1
        raise PathError(
            f"The times of {where} go backwards at point {int(members[i])} ({out[i]:.6g} s after {out[i - 1]:.6g} s); "
            "sort the points by time, or keep the segments apart.",
            "times",
        )
    return out


def _merge_equal_times(p: Array, members: NDArray[np.intp], tk: Array, notes: _Notes) -> tuple[NDArray[np.intp], Array]:
    """Points logged at one time (a receiver that writes whole seconds) as one point,
    where they are on average (written into ``p``); the members and times kept."""
    repeated = np.diff(tk) == 0
    if not repeated.any():
        return members, tk
    group = np.concatenate([[0], np.cumsum(~repeated)])
    size = np.bincount(group)
    mean = np.stack([np.bincount(group, weights=p[members, d]) for d in range(3)], axis=1) / size[:, None]
    first = np.flatnonzero(np.concatenate([[True], ~repeated]))
    notes.spread = max(notes.spread, float(np.linalg.norm(p[members] - mean[group], axis=1).max()))
    notes.merged += int(repeated.sum())
    p[members[first]] = mean
    return members[first], tk[first]


def _split(p: Array, tk: Array | None, all_members: NDArray[np.intp], keep: NDArray[np.bool_], opts: CleaningOptions,
           gaps: list[tuple[int, str]]) -> list[NDArray[np.intp]]:
    """The runs of one piece of the file (its kept points), split where a pause or a
    jump breaks it; ``tk`` are the times of ``all_members``."""
    members = all_members[keep]
    t_members = None if tk is None else tk[keep]
    if len(members) < 2:
        return [members]
    cut = np.zeros(len(members) - 1, dtype=bool)
    why: dict[int, str] = {}
    if t_members is not None and opts.gap_time > 0:
        dt = np.diff(t_members)
        typical = _typical(dt)
        long = dt > opts.gap_time * typical if typical > 0 else np.zeros_like(cut)
        for i in np.flatnonzero(long):
            why[int(i)] = f"{dt[i]:.4g} s without a point (typically {typical:.3g} s)"
        cut |= long
    if t_members is None and opts.gap_jump > 0:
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
