"""Fitting a path and its timing to a measured track, piece by piece.

A real track (a GPS ride, a drone log) pauses, loses the signal and glitches.  It is
split at its gaps and cleared of its glitches (:mod:`.cleaning`); each piece gets its
own least-squares B-spline with knots placed by its data (:mod:`.fitting`), and the
pieces are joined by straight bridges over the gaps, crossed

- ``bridge`` (the default): at a constant speed over the whole gap -- the object keeps
  moving while the receiver is off;
- ``hold``: at the track's typical speed, just before the next piece starts -- the
  object waits where the recording stopped (a pause for lunch) and then catches up.

Time runs through the whole track: at recorded time ``t`` the object is at ``P(t)``, on
a piece's fit or on a bridge.  The result is a :class:`~.fitting.TimedPath`, so the
bake's :class:`~.fitting.FittedTiming` plays it as it plays a single fit.
"""

from __future__ import annotations

import dataclasses

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import InvalidParameterError, PathError
from ..messages import Message
from ..paths.bezier import BezierPath
from ..paths.path import CompositePath, Path
from .cleaning import CleaningOptions, TrackPiece, clean_track
from .fitting import PositionFit, fit_positions

#: How a fit crosses the gaps between pieces.
GAP_MODES = ("bridge", "hold")

#: No cleaning: one piece, every point kept (an animation's keys are not a measurement).
NO_CLEANING = CleaningOptions(gap_time=0.0, gap_jump=0.0, glitch_speed=0.0, glitch_offset=0.0)

# A bridge shorter than this fraction of the track's size is no bridge: the object
# stands still over the gap instead of crossing a segment of zero length.
_NO_BRIDGE = 1e-9


@dataclasses.dataclass(frozen=True)
class _Span:
    """One stretch of recorded time and where on the path it is.

    ``kind`` is ``fit`` (piece ``fit``'s own timing, its path starting at ``u0``),
    ``line`` (``u`` linear from ``u0`` at ``t0`` to ``u1`` at ``t1``) or ``still``
    (``u0`` throughout).
    """

    t0: float
    t1: float
    u0: float
    u1: float
    kind: str
    fit: PositionFit | None = None


@dataclasses.dataclass
class TrackFit:
    """A path fitted to a track piece by piece, with its recorded timing.

    Attributes
    ----------
    path : Path
        The first piece's B-spline when there is one piece; else a
        :class:`~..paths.path.CompositePath` of the pieces' B-splines and the bridges.
    fits : list of PositionFit
        One per piece, in order.
    residuals : ndarray, shape (j,)
        Distance of each kept position from the fit at its time (metres, or scene units).
    gaps : str
        How the gaps were crossed, one of :data:`GAP_MODES`.
    order : int
        The B-spline order asked for (a short piece may have a lower one).
    messages : list of Message
        What cleaning found (gaps, glitches, missing times) and what the fit chose.
    """

    path: Path
    fits: list[PositionFit]
    residuals: NDArray[np.float64]
    gaps: str
    order: int
    messages: list[Message]
    _spans: list[_Span]

    @property
    def time_range(self) -> tuple[float, float]:
        return self._spans[0].t0, self._spans[-1].t1

    @property
    def rms(self) -> float:
        return float(np.sqrt(np.mean(self.residuals**2)))

    @property
    def max_residual(self) -> float:
        return float(self.residuals.max())

    @property
    def control_points(self) -> int:
        return sum(len(f.control) for f in self.fits)

    def _locate(self, t: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.intp]]:
        tt = np.clip(np.asarray(t, dtype=np.float64), *self.time_range)
        starts = np.array([s.t0 for s in self._spans])
        return tt, np.clip(np.searchsorted(starts, tt, side="right") - 1, 0, len(self._spans) - 1)

    def parameter_of_time(self, t: ArrayLike) -> NDArray[np.float64]:
        """Path parameter ``u`` at recorded times ``t`` (clamped to the recording)."""
        tt, span = self._locate(t)
        u = np.empty_like(tt)
        for k in np.unique(span):
            s, mask = self._spans[k], span == k
            if s.kind == "fit":
                assert s.fit is not None
                u[mask] = s.u0 + s.fit.parameter_of_time(tt[mask])
            elif s.kind == "line":
                u[mask] = s.u0 + (s.u1 - s.u0) * (tt[mask] - s.t0) / (s.t1 - s.t0)
            else:
                u[mask] = s.u0
        return u

    def parameter_rate(self, t: ArrayLike) -> NDArray[np.float64]:
        """``du/dt`` at recorded times ``t`` (0 outside the recording, where ``u`` is held)."""
        tt, span = self._locate(t)
        rate = np.zeros_like(tt)
        inside = tt == np.asarray(t, dtype=np.float64)
        for k in np.unique(span):
            s, mask = self._spans[k], span == k
            if s.kind == "fit":
                assert s.fit is not None
                rate[mask] = s.fit.parameter_rate(tt[mask])
            elif s.kind == "line":
                rate[mask] = (s.u1 - s.u0) / (s.t1 - s.t0)
        return np.where(inside, rate, 0.0)

    def evaluate_at_times(self, t: ArrayLike) -> NDArray[np.float64]:
        """Positions at recorded times ``t``, shape (..., 3)."""
        return self.path.evaluate(self.parameter_of_time(t))

    def summary(self, unit: str = "") -> str:
        """One line for reports: size, pieces, residuals."""
        pieces = f" in {len(self.fits)} pieces ({self.gaps} over the gaps)" if len(self.fits) > 1 else ""
        return (
            f"Fitted {self.control_points} control points (order {self.order}) to {len(self.residuals)} "
            f"positions{pieces}: residual RMS {self.rms:.4g}{unit}, max {self.max_residual:.4g}{unit}."
        )


def fit_track(
    times: ArrayLike,
    points: ArrayLike,
    control_points: int = 0,
    order: int = 4,
    gaps: str = "bridge",
    cleaning: CleaningOptions | None = None,
    source: str = "the track",
    pieces: ArrayLike | None = None,
) -> TrackFit:
    """Fit a path and its timing to a timed track, piece by piece.

    Parameters
    ----------
    times : array_like, shape (j,)
        Seconds, non-decreasing within a piece; NaN where a time is missing (it is
        interpolated, and said so).
    points : array_like, shape (j, 3)
    control_points : int
        In all; 0 chooses for each piece from its size (:func:`.fitting.fit_positions`).
        Given, they are shared among the pieces by their numbers of positions.
    order : int
        B-spline order (4: cubic); a piece with fewer positions gets one polynomial of
        as high a degree as they fix.
    gaps : {"bridge", "hold"}
        How the gaps are crossed (see the module).
    cleaning : CleaningOptions, optional
        Default: split at gaps, leave glitches out; :data:`NO_CLEANING` keeps one piece.
    source : str
        What the positions are, for messages.
    pieces : array_like of int, shape (j,), optional
        The piece of each position in the file (GPX segments): never fitted as one.

    Raises
    ------
    InvalidParameterError
        A bad order, count or gap mode.
    PathError
        Times that go back, fewer than two positions, a track that never moves.
    """
    if gaps not in GAP_MODES:
        raise InvalidParameterError(f"`gaps` must be one of {', '.join(GAP_MODES)}, got {gaps!r}.", "gaps")
    if isinstance(order, bool) or not isinstance(order, (int, np.integer)) or order < 2:
        raise InvalidParameterError(f"`order` must be a whole number of at least 2, got {order!r}.", "order")
    t = np.asarray(times, dtype=np.float64)
    if t.ndim != 1 or not np.isfinite(t).any():
        raise PathError(f"{source} has no times, which a fit needs (t,x,y,z, or GPX with <time>).", "times")
    known = t[np.isfinite(t)]
    if len(t) > 1 and np.ptp(known) == 0:
        raise PathError(f"All {len(t)} positions of {source} are at one time ({known[0]:g} s); a fit needs them "
                        "at the times they were recorded.", "times")
    clean = clean_track(points, t, pieces, cleaning or CleaningOptions(), source)
    messages = list(clean.messages)
    untimed = [p for p in clean.pieces if p.times is None]
    if untimed:
        count = sum(len(p.points) for p in untimed)
        messages.append(Message.warning(
            f"{len(untimed)} piece(s) of {source} ({count} positions) have no usable times; a fit cannot place them "
            "in time, so they were left out."
        ))
    kept = [p for p in clean.pieces if len(p.points) >= 2 and p.times is not None]
    single = sum(1 for p in clean.pieces if len(p.points) < 2 and p.times is not None)
    if single:
        messages.append(Message.warning(f"{single} piece(s) of {source} have a single position; they were left out."))
    if not kept:
        if untimed:
            ignored = " ".join(m.text for m in clean.messages if "ignored" in m.text)
            raise PathError(f"{source} has no usable times, which a fit needs. {ignored}".strip(), "times")
        raise PathError(f"{source} has no piece of two positions or more to fit.", "fit_positions")
    counts = _shares(kept, control_points, order, messages)
    fits: list[PositionFit] = []
    for k, (piece, n) in enumerate(zip(kept, counts)):
        assert piece.times is not None  # untimed pieces were left out above
        k_order = min(order, len(piece.points), n) if n else min(order, len(piece.points))
        try:
            fits.append(fit_positions(piece.times, piece.points, n or 0, k_order))
        except InvalidParameterError as exc:
            where = f"Piece {k} of {source} (positions {int(piece.index[0])}-{int(piece.index[-1])})"
            raise InvalidParameterError(f"{where}: {exc}" if len(kept) > 1 else str(exc), exc.parameter) from None
        if k_order < order:
            messages.append(Message.info(
                f"Piece {k} of {source} has {len(piece.points)} positions: fitted by one polynomial of degree "
                f"{k_order - 1}."
            ))
    path, spans = _join(kept, fits, gaps, _typical_speed(kept))
    residuals = np.concatenate([f.residuals for f in fits])
    return TrackFit(path, fits, residuals, gaps, int(order), messages, spans)


def _shares(pieces: list[TrackPiece], total: int, order: int, messages: list[Message]) -> list[int]:
    """Control points per piece: 0 (each chooses) or ``total`` shared by size."""
    if isinstance(total, bool) or not isinstance(total, (int, np.integer)) or total < 0:
        raise InvalidParameterError(f"`control_points` must be 0 or a whole number, got {total!r}.", "control_points")
    if not total or len(pieces) == 1:
        return [int(total)] * len(pieces)
    sizes = np.array([len(p.points) for p in pieces], dtype=np.float64)
    share = np.maximum(np.minimum(order, sizes), np.round(total * sizes / sizes.sum())).astype(int)
    share = np.minimum(share, sizes.astype(int))
    messages.append(Message.info(
        f"The {total} control points were shared among the {len(pieces)} pieces by their sizes "
        f"({', '.join(map(str, share[:8]))}{' ...' if len(share) > 8 else ''})."
    ))
    return [int(n) for n in share]


def _typical_speed(pieces: list[TrackPiece]) -> float:
    """The median speed over every step of every piece (units per second)."""
    speeds = []
    for p in pieces:
        assert p.times is not None
        dt = np.diff(p.times)
        step = np.linalg.norm(np.diff(p.points, axis=0), axis=1)
        speeds.append(step[dt > 0] / dt[dt > 0])
    v = np.concatenate(speeds)
    v = v[v > 0]
    return float(np.median(v)) if v.size else 0.0


def _join(pieces: list[TrackPiece], fits: list[PositionFit], gaps: str, speed: float) -> tuple[Path, list[_Span]]:
    """The pieces' paths and the bridges between them, and the spans of time on each."""
    size = float(np.ptp(np.concatenate([p.points for p in pieces]), axis=0).max()) or 1.0
    parts: list[Path] = []
    spans: list[_Span] = []
    u = 0.0
    for k, fit in enumerate(fits):
        t0, t1 = fit.time_range
        if k:
            prev = fits[k - 1]
            start_t = prev.time_range[1]
            a, b = prev.evaluate_at_times(start_t), fit.evaluate_at_times(t0)
            length = float(np.linalg.norm(b - a))
            if length <= _NO_BRIDGE * size:
                spans.append(_Span(start_t, t0, u, u, "still"))
            else:
                parts.append(BezierPath.from_polyline(np.array([a, b])))
                cross_from = start_t
                if gaps == "hold" and speed > 0:
                    cross_from = max(start_t, t0 - length / speed)
                    if cross_from > start_t:
                        spans.append(_Span(start_t, cross_from, u, u, "still"))
                spans.append(_Span(cross_from, t0, u, u + 1.0, "line"))
                u += 1.0
        parts.append(fit.path)
        spans.append(_Span(t0, t1, u, u + fit.path.n_segments, "fit", fit))
        u += fit.path.n_segments
    # Spans of no time (a piece starting when the previous ended) would never be found.
    spans = [s for s in spans if s.t1 > s.t0] or spans[:1]
    return (parts[0] if len(parts) == 1 else CompositePath(parts)), spans


__all__ = ["GAP_MODES", "NO_CLEANING", "TrackFit", "fit_track"]
