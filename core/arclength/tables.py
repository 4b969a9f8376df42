"""Arc length from chord tables: the lecture's forward differencing and its refinements.

- :class:`ChordTable` samples the path at uniform parameters (per segment, so every
  joint is a sample), sums chord lengths ``G(i) = G(i-1) + |P_i - P_(i-1)|`` and
  interpolates the table, linearly or with a cubic through the table values.  The
  table is doubled until its estimated error -- of the chord sums and of
  interpolating between entries -- meets the tolerance.
- :class:`AdaptiveSubdivision` splits intervals at their midpoint while
  ``| |P(a) - P(b)| - (|P(a) - P(m)| + |P(m) - P(b)|) |`` exceeds the threshold, or
  the halves are too unequal to interpolate linearly across, after a minimum depth.
- :class:`Tabulated` is a table given as numbers, such as the lecture's worked example.

Chords are measured in each piece's own frame (:meth:`.frames.Frames.chords`): for
a polynomial piece as ``(b - a) |Q(a, b)|`` with the divided difference ``Q``, not as
the difference of two absolute positions, so a chord is a few epsilons of itself
wherever the curve lies and however short the chord.  Every joint is a knot, so no
chord spans two pieces.  Rounding bounds the tables too: the chord table stops
doubling once its estimated error is no larger than the rounding of its chords, and
subdivision stops splitting an interval whose discrepancy is no larger than the
rounding of its three chords -- halving would not help -- and both stop at
:data:`~.measure.MAX_INTERVALS` intervals.  Their ``error_estimate`` counts that
rounding, and ``converged`` whether the total met the tolerance.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..checks import parameters, real_array, whole_number
from ..errors import InvalidParameterError, PathError
from ..paths.path import Path
from .frames import EPS, Frames, PolynomialFrames
from .measure import (
    MAX_INTERVALS,
    MAX_TABLE_SIZE,
    SUM_ROUNDING,
    Measure,
    check_table_size,
    check_tolerance,
    cumulative_lengths,
    frames_for,
)


def _pieces(knots: NDArray[np.float64], m: int) -> NDArray[np.intp]:
    """The piece of each table interval ``[knots[j], knots[j + 1]]``, shape (J,)."""
    return np.minimum(knots[:-1].astype(np.intp), m - 1)


def _chord_lengths(frame: Frames, u: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Chords between consecutive knots (every joint among them), each in its piece's
    frame, and their estimated rounding."""
    seg = _pieces(u, frame.n_segments)
    return frame.chords(seg, u[:-1] - seg, u[1:] - seg)


def _alternate(a: NDArray[np.float64], b: NDArray[np.float64]) -> NDArray[np.float64]:
    """``a[0], b[0], a[1], b[1], ...`` for arrays of one length (along the first axis)."""
    return np.stack([a, b], axis=1).reshape((2 * len(a),) + a.shape[1:])


def _norm(v: NDArray[np.float64]) -> NDArray[np.float64]:
    return np.sqrt(np.einsum("...i,...i->...", v, v))


class _Halves:
    """Both halves of stretches ``[ta, tb]`` of pieces ``seg``: their chords, the
    whole stretch's chord, and -- where the frame brackets (pieces of degree <= 3) --
    the halves' control polygons, which bound each half's arc length from above as
    its chord does from below (:meth:`.frames.PolynomialFrames.bracket`).

    ``da``, ``db`` are ``P'`` at the stretches' ends (None without brackets); ``P'`` at
    the midpoints (``dm``) is kept so that the next split needs only the new ones.

    Rounding: on polynomial pieces a chord (or polygon side) of width ``w`` rounds by
    ``w * speed_rounding`` (and an epsilon of itself), so a table's total is
    :meth:`rounding_total` -- the widths of a table's intervals add up to each piece's
    width; elsewhere every chord carries its own (``rounding``).
    """

    def __init__(
        self,
        frame: Frames,
        seg: NDArray[np.intp],
        ta: NDArray[np.float64],
        tb: NDArray[np.float64],
        da: NDArray[np.float64] | None,
        db: NDArray[np.float64] | None,
    ) -> None:
        self.frame = frame
        self.tm = tm = 0.5 * (ta + tb)
        self.first: NDArray[np.float64]
        self.second: NDArray[np.float64]
        self.whole: NDArray[np.float64]
        self.dm: NDArray[np.float64] | None = None
        self.upper: tuple[NDArray[np.float64], NDArray[np.float64]] | None = None
        self.rounding: NDArray[np.float64] | None = None
        if isinstance(frame, PolynomialFrames):
            w1, w2 = tm - ta, tb - tm
            cs = frame.coefficients[seg]  # one gather for both halves and the midpoint
            q1, q2 = frame.divided_differences(seg, ta, tm, cs), frame.divided_differences(seg, tm, tb, cs)
            self.first, self.second = w1 * _norm(q1), w2 * _norm(q2)
            # The whole chord from the halves' (P(b) - P(a) = w1 q1 + w2 q2): no third
            # divided difference, and no subtraction of positions.
            self.whole = _norm(w1[:, None] * q1 + w2[:, None] * q2)
            self._width_rounding = (tb - ta) * frame.speed_rounding[seg]
            if da is not None and db is not None:
                self.dm = dm = frame.first_derivative(cs, tm)
                sa, sm, sb = _norm(da), _norm(dm), _norm(db)
                up1 = w1 / 3 * (sa + sm) + w1 * _norm(q1 - (da + dm) / 3)
                up2 = w2 / 3 * (sm + sb) + w2 * _norm(q2 - (dm + db) / 3)
                self.upper = (up1, up2)
        else:
            self.first, r1 = frame.chords(seg, ta, tm)
            self.second, r2 = frame.chords(seg, tm, tb)
            self.whole, r_whole = frame.chords(seg, ta, tb)
            self.rounding = r1 + r2
            self._whole_rounding = r_whole

    def bound(self) -> NDArray[np.float64] | None:
        """How much longer than their chords the halves' arcs can be, shape (k,) (None
        without brackets)."""
        if self.upper is None:
            return None
        return (self.upper[0] - self.first) + (self.upper[1] - self.second)

    def noise(self) -> NDArray[np.float64]:
        """Rounding of the discrepancy, imbalance and bracket of each stretch."""
        if self.rounding is not None:
            return self.rounding + self._whole_rounding
        return 6 * self._width_rounding + 2 * EPS * (self.whole + self.first + self.second)

    def rounding_total(self, lengths: float, mask: NDArray[np.bool_] | None = None) -> float:
        """Rounding of the halves' chords (and brackets) summed over a table whose
        stretches cover the path (``lengths``: their chords' sum), or over ``mask``."""
        if self.rounding is not None:
            return float(self.rounding.sum() if mask is None else self.rounding[mask].sum())
        assert isinstance(self.frame, PolynomialFrames)
        units = 1.0 if self.upper is None else 4.0  # a chord; with its polygon's three sides
        upper = 0.0
        if self.upper is not None:
            pair = self.upper[0] + self.upper[1]
            upper = float(pair.sum() if mask is None else pair[mask].sum())
        covered = self.frame.length_rounding if mask is None else float(self._width_rounding[mask].sum())
        return units * covered + EPS * (lengths + upper)


def _end_derivatives(
    frame: Frames, seg: NDArray[np.intp], ta: NDArray[np.float64], tb: NDArray[np.float64]
) -> tuple[NDArray[np.float64] | None, NDArray[np.float64] | None]:
    """``P'`` at both ends of every stretch where the frame brackets, else (None, None)."""
    if not frame.brackets:
        return None, None
    return frame.derivative(seg, ta, 1), frame.derivative(seg, tb, 1)


def _cubic_slopes(
    knots: NDArray[np.float64], h: NDArray[np.float64], slope: NDArray[np.float64]
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Slopes ds/du at the start and end of every table interval, each shape (J,).

    From the table itself: the three-point (parabola) estimate, centred inside a
    segment and one-sided at its joints -- the speed may jump at a joint (a G1
    Bézier joint), and a slope averaged across it would err to first order.  Limited
    to ``[0, 3 * secant]`` (Fritsch-Carlson), so the interpolant is monotone like the
    table.
    """
    n = len(h)
    seg = np.floor(knots[:-1])
    same_next = np.zeros(n, dtype=bool)  # interval j + 1 is in interval j's segment
    same_next[:-1] = seg[1:] == seg[:-1]
    centred = np.empty(n + 1)
    centred[1:-1] = (slope[:-1] * h[1:] + slope[1:] * h[:-1]) / (h[:-1] + h[1:])
    # One-sided three-point slopes: at the start of j from j, j + 1; at the end of j from j, j - 1.
    forward, backward = slope.copy(), slope.copy()
    nxt = np.flatnonzero(same_next)
    forward[nxt] = ((2 * h[nxt] + h[nxt + 1]) * slope[nxt] - h[nxt] * slope[nxt + 1]) / (h[nxt] + h[nxt + 1])
    prv = nxt + 1
    backward[prv] = ((2 * h[prv] + h[prv - 1]) * slope[prv] - h[prv] * slope[prv - 1]) / (h[prv] + h[prv - 1])
    starts_segment = np.concatenate([[True], ~same_next[:-1]])
    ends_segment = ~same_next
    d0 = np.where(starts_segment, forward, centred[:-1])
    d1 = np.where(ends_segment, backward, centred[1:])
    return np.clip(d0, 0.0, 3.0 * slope), np.clip(d1, 0.0, 3.0 * slope)


class _InterpolatedTable(Measure):
    """A table of (u, s) with linear or cubic interpolation between entries."""

    def __init__(self, path: Path, knots: NDArray[np.float64], cumulative: NDArray[np.float64], error: float, interpolation: str) -> None:
        if interpolation not in ("linear", "cubic"):
            raise InvalidParameterError(
                f"`interpolation` must be 'linear' or 'cubic', got {interpolation!r}.", "interpolation"
            )
        super().__init__(path, knots, cumulative, error)
        self.interpolation = interpolation
        h = np.diff(knots)
        slope = np.diff(cumulative) / h
        if interpolation == "cubic":
            self._d0, self._d1 = _cubic_slopes(knots, h, slope)
        self._slope = slope

    def s_in_interval(self, j: NDArray[np.intp], u: NDArray[np.float64]) -> NDArray[np.float64]:
        a, h = self.knots[j], self.knots[j + 1] - self.knots[j]
        x = (u - a) / h
        s0, ds = self.cumulative[j], self.cumulative[j + 1] - self.cumulative[j]
        if self.interpolation == "linear":
            return s0 + x * ds
        d0, d1 = self._d0[j] * h, self._d1[j] * h
        h00, h10, h01, h11 = 2 * x**3 - 3 * x**2 + 1, x**3 - 2 * x**2 + x, -2 * x**3 + 3 * x**2, x**3 - x**2
        return s0 * (h00 + h01) + ds * h01 + d0 * h10 + d1 * h11

    def ds_du(self, j: NDArray[np.intp], u: NDArray[np.float64]) -> NDArray[np.float64]:
        if self.interpolation == "linear":
            return self._slope[j]
        a, h = self.knots[j], self.knots[j + 1] - self.knots[j]
        x = (u - a) / h
        ds = (self.cumulative[j + 1] - self.cumulative[j]) / h
        d0, d1 = self._d0[j], self._d1[j]
        return ds * (6 * x - 6 * x**2) + d0 * (3 * x**2 - 4 * x + 1) + d1 * (3 * x**2 - 2 * x)

    def linear_inverse(self, s: NDArray[np.float64]) -> NDArray[np.float64]:
        """The table's own inverse: linear interpolation of u against s."""
        j = self.interval_of_s(s)
        ds = self.cumulative[j + 1] - self.cumulative[j]
        frac = np.divide(s - self.cumulative[j], ds, out=np.zeros_like(s), where=ds > 0)
        return self.knots[j] + frac * (self.knots[j + 1] - self.knots[j])


def _uniform_knots(m: int, n: int) -> NDArray[np.float64]:
    """``n`` samples per segment, shape (m * n + 1,): every joint is exactly a knot."""
    return np.concatenate([(np.arange(m)[:, None] + np.arange(n)[None, :] / n).ravel(), [float(m)]])


def _interleave(a: NDArray[np.float64], b: NDArray[np.float64]) -> NDArray[np.float64]:
    """``a[0], b[0], a[1], b[1], ..., a[-1]`` for ``len(b) == len(a) - 1``."""
    out = np.empty((len(a) + len(b),) + a.shape[1:], dtype=a.dtype)
    out[0::2], out[1::2] = a, b
    return out


def _midpoint_miss(table: _InterpolatedTable, mid: NDArray[np.float64], first_half: NDArray[np.float64], second_half: NDArray[np.float64]) -> NDArray[np.float64]:
    """How far the table's interpolated ``s`` at each interval's midpoint is from the
    length measured by the two half chords, shape (J,).

    Linear interpolation puts the midpoint at half the interval's length; where the
    parametric speed varies, most of the length lies in one half and interpolation
    errs by far more than the chord sums do.
    """
    j = np.arange(len(mid))
    whole = first_half + second_half
    chord = np.diff(table.cumulative)
    frac = np.divide(table.s_in_interval(j, mid) - table.cumulative[:-1], chord, out=np.full_like(chord, 0.5),
                     where=chord > 0)
    return np.abs(first_half - frac * whole)


class ChordTable(_InterpolatedTable):
    """Forward-differencing table: chord lengths at uniform parameter samples.

    Two errors are estimated: the chord sums' and interpolation's between entries,
    measured at every interval's midpoint by the two half chords.  The chord sums
    err by at most ``sum (polygon - chord)`` over the table's intervals, each
    interval's arc lying between its chord and the control polygon of its stretch of
    the curve (pieces of degree <= 3; :meth:`.frames.PolynomialFrames.bracket`) --
    a bound, about twice the error where the curve is smooth, and still a bound where
    Richardson's ``(L_2n - L_n) / 3`` sees nothing (a reversal near a sample, which
    halving does not move closer to).  Other paths use Richardson's estimate.  The
    table doubles until the bound plus twice the interpolation estimate (or twice
    Richardson's and the interpolation estimate: the criterion of the lecture's
    table, half the tolerance) is within the tolerance.

    Parameters
    ----------
    path : Path
    tolerance : float
        Relative tolerance on ``s(u)`` anywhere on the path.
    interpolation : {"linear", "cubic"}
    samples : int, optional
        Samples per segment; fixes the table size instead of doubling.
    max_samples : int
        Cap on samples per segment when doubling.
    frames : Frames, optional
        The path's pieces in their own frames, if already built.

    Attributes
    ----------
    error_estimate : float
        Estimated largest absolute error of the table's ``s(u)``, the rounding of its
        chords included.
    converged : bool
        False when doubling stopped first: at ``max_samples``, at
        :data:`~.measure.MAX_INTERVALS`, or where the estimated error was no larger
        than the chords' rounding (doubling again would not reduce it).
    """

    def __init__(
        self,
        path: Path,
        tolerance: float,
        interpolation: str = "linear",
        samples: int | None = None,
        max_samples: int = 2**16,
        *,
        frames: Frames | None = None,
    ) -> None:
        tol = check_tolerance(tolerance)
        max_samples = whole_number(max_samples, "max_samples", 1, MAX_TABLE_SIZE)
        m = path.n_segments
        self.name = "table-linear" if interpolation == "linear" else "table-cubic"
        self.frame = frame = frames_for(path, frames)
        if samples is not None:
            n = whole_number(samples, "samples", 1, MAX_TABLE_SIZE)
            check_table_size(4 * m * n, "samples")
            self._fixed(path, tol, interpolation, n)
            return
        n = 8
        u = _uniform_knots(m, n)
        seg = _pieces(u, m)
        ta, tb = u[:-1] - seg, u[1:] - seg
        da, db = _end_derivatives(frame, seg, ta, tb)
        cumulative = cumulative_lengths(frame.chords(seg, ta, tb)[0])
        self.converged = True
        while True:
            coarse = _InterpolatedTable(path, u, cumulative, 0.0, interpolation)
            halves = _Halves(frame, seg, ta, tb, da, db)
            first, second, tm = halves.first, halves.second, halves.tm
            mid = seg + tm
            miss = float(_midpoint_miss(coarse, mid, first, second).max())
            # Keep the refined table; its errors are a quarter of the coarse one's (h^2).
            u, n = _interleave(u, mid), 2 * n
            cumulative = cumulative_lengths(_alternate(first, second))
            refined = float(cumulative[-1])
            bound = halves.bound()
            # The chord sums' error: bounded by the brackets, else Richardson's estimate
            # (weighted twice in the criterion, as the lecture's table halves the tolerance).
            chords_error, weight = (float(bound.sum()), 1.0) if bound is not None else (
                abs(refined - coarse.length) / 3.0, 2.0)
            truncation = chords_error + 0.25 * miss
            rounding = halves.rounding_total(refined) + SUM_ROUNDING * refined
            error = truncation + rounding
            if weight * (chords_error + rounding) + 0.5 * miss <= tol * refined:
                break
            if truncation <= rounding or n >= max_samples or 2 * m * n > MAX_INTERVALS:
                # Doubling again cannot help (what is left is rounding), or may not go on.
                self.converged = error <= tol * refined
                break
            seg = np.repeat(seg, 2)
            ta, tb = _alternate(ta, tm), _alternate(tm, tb)
            if halves.dm is not None and da is not None and db is not None:
                da, db = _alternate(da, halves.dm), _alternate(halves.dm, db)
        self.samples = n
        super().__init__(path, u, cumulative, error, interpolation)

    def _fixed(self, path: Path, tol: float, interpolation: str, n: int) -> None:
        """A table of ``n`` samples per segment, its error measured against a finer one.

        With few samples the chord sums are not yet in their ``h^2`` regime (a
        symmetric S between two samples has its midpoint on the chord), so the error
        is measured, not extrapolated: against a table of at least 4 times (and 32)
        the samples, plus that table's own error (its brackets' bound, or else its
        Richardson estimate).
        """
        m = path.n_segments
        u = _uniform_knots(m, n)
        chords, rounding = _chord_lengths(self.frame, u)
        super().__init__(path, u, cumulative_lengths(chords), 0.0, interpolation)
        fine_n = max(4 * n, 32)
        fine_u = _uniform_knots(m, fine_n)
        fine_chords, fine_rounding = _chord_lengths(self.frame, fine_u)
        fine_s = cumulative_lengths(fine_chords)
        own = self._chords_error(fine_u, fine_s)
        rounds = float(rounding.sum() + fine_rounding.sum()) + 2 * SUM_ROUNDING * float(fine_s[-1])
        error = float(np.abs(self.s_of_u(fine_u) - fine_s).max()) + own + rounds
        self.error_estimate = error
        self.samples = n
        self.converged = error <= tol * self.length

    def _chords_error(self, u: NDArray[np.float64], s: NDArray[np.float64]) -> float:
        """How far the chord sums ``s`` at knots ``u`` may fall short of the arc length:
        the brackets' bound, or Richardson's estimate against every other knot."""
        frame = self.frame
        seg = _pieces(u, frame.n_segments)
        ta, tb = u[:-1] - seg, u[1:] - seg
        da, db = _end_derivatives(frame, seg, ta, tb)
        if isinstance(frame, PolynomialFrames) and da is not None and db is not None:
            chord, polygon, _ = frame.bracket(seg, ta, tb, da, db)
            return float((polygon - chord).sum())
        return abs(float(s[-1]) - float(_chord_lengths(frame, u[::2])[0].sum())) / 3.0


class AdaptiveSubdivision(_InterpolatedTable):
    """Midpoint subdivision with the lecture's chord criterion and a minimum depth.

    An interval ``[a, b]`` with midpoint ``c`` is kept (as its two halves) when
    both the lecture's discrepancy ``| |P(a) - P(b)| - (|P(a) - P(c)| + |P(c) - P(b)|) |``
    and the imbalance of its halves ``| |P(a) - P(c)| - |P(c) - P(b)| |`` (which
    bounds the error of interpolating linearly inside it) are small enough;
    otherwise it is split.

    Parameters
    ----------
    path : Path
    tolerance : float
        Relative tolerance: an interval of width ``w`` (in parameter) may keep a
        chord discrepancy of ``tolerance * L * w / (16 m)``, so the discrepancies sum
        to a sixteenth of ``tolerance * L``; interpolation inside a leaf may err by a
        quarter of it.
    min_depth : int
        Every segment is halved at least this many times before the criterion applies
        (the criterion alone can stop on an S-shaped interval whose midpoint happens
        to lie on the chord).
    max_depth : int
    frames : Frames, optional
        The path's pieces in their own frames, if already built.

    Chords are measured in each piece's frame; an interval whose discrepancy (or
    imbalance) is within the rounding of its three chords is kept, as splitting it
    would not make that smaller, and splitting stops at
    :data:`~.measure.MAX_INTERVALS` leaves.  On pieces of degree <= 3 each half's arc
    is also bracketed between its chord and its control polygon
    (:meth:`.frames.PolynomialFrames.bracket`): the bracket must meet the same
    threshold as the discrepancy (it is about two thirds of it where the curve is
    smooth, but not where the curve reverses near a knot, which the discrepancy
    misses), and the leaves' brackets bound their error, in place of Richardson's
    ``discrepancy / 3``.

    Attributes
    ----------
    error_estimate : float
        Estimated largest absolute error of ``s(u)``: the leaves' chord error (their
        brackets' bound where available), the worst interpolation estimate, and the
        chords' rounding.
    converged : bool
        False when some interval reached ``max_depth`` (or the budget of
        :data:`~.measure.MAX_INTERVALS` ran out) before meeting the criterion, or when
        the estimate, rounding included, exceeds ``tolerance * length``.
    """

    name = "adaptive-subdivision"

    def __init__(
        self, path: Path, tolerance: float, min_depth: int = 3, max_depth: int = 24, *, frames: Frames | None = None
    ) -> None:
        tol = check_tolerance(tolerance)
        min_depth = whole_number(min_depth, "min_depth", 0, 30)
        max_depth = whole_number(max_depth, "max_depth", 0, 30)
        if max_depth < min_depth:
            raise InvalidParameterError(
                f"`max_depth` ({max_depth}) must not be less than `min_depth` ({min_depth}).", "max_depth"
            )
        m = path.n_segments
        check_table_size(m * 2**min_depth, "min_depth")
        self.frame = frame = frames_for(path, frames)
        guess = float(_chord_lengths(frame, _uniform_knots(m, 64))[0].sum())
        if not guess > 0.0:
            raise PathError("The path has zero length (all its points coincide).", "path")
        a = _uniform_knots(m, 2**min_depth)[:-1]
        b = a + 1.0 / 2**min_depth
        seg = np.minimum(a.astype(np.intp), m - 1)
        da, db = _end_derivatives(frame, seg, a - seg, b - seg)
        leaves_a, leaves_len = [], []
        length_error, worst_interpolation, rounding = 0.0, 0.0, 0.0
        kept = 0
        self.converged = True
        for depth in range(min_depth, max_depth + 1):
            seg = np.minimum(a.astype(np.intp), m - 1)
            ta, tb = a - seg, b - seg
            halves = _Halves(frame, seg, ta, tb, da, db)
            first, second, tm = halves.first, halves.second, halves.tm
            mid = seg + tm
            whole = halves.whole
            diff = np.abs(whole - (first + second))
            # The parent's linear interpolation misses the midpoint by half the
            # imbalance; each half, at half the width, errs about a quarter of that.
            interpolation = 0.125 * np.abs(first - second)
            # A discrepancy or an imbalance within the chords' rounding is noise:
            # halving would not make it smaller.
            noise = halves.noise()
            allowed = 0.0625 * tol * guess * (b - a) / m
            bound = halves.bound()
            # Where the halves' arcs are bracketed, the bracket must be small too: the
            # discrepancy misses a reversal that halving leaves as far from a knot.
            chords_ok = (diff < allowed) if bound is None else (diff < allowed) & (bound < allowed)
            spread = diff if bound is None else np.maximum(diff, bound)
            done = (chords_ok | (spread <= noise)) & (
                (interpolation < 0.25 * tol * guess) | (interpolation <= 0.125 * noise)
            )
            if depth == max_depth or kept + 2 * len(a) + 2 * int((~done).sum()) > MAX_INTERVALS:
                self.converged = bool(done.all())
                done[:] = True
            leaves_a += [a[done], mid[done]]
            leaves_len += [first[done], second[done]]
            kept += 2 * int(done.sum())
            # The leaves' error: bounded by their brackets, else Richardson's estimate.
            length_error += float(bound[done].sum()) if bound is not None else float(diff[done].sum()) / 3.0
            rounding += halves.rounding_total(float(first[done].sum() + second[done].sum()), done)
            if done.any():
                worst_interpolation = max(worst_interpolation, float(interpolation[done].max()))
            todo = ~done
            a, b = np.concatenate([a[todo], mid[todo]]), np.concatenate([mid[todo], b[todo]])
            if halves.dm is not None and da is not None and db is not None:
                da = np.concatenate([da[todo], halves.dm[todo]])
                db = np.concatenate([halves.dm[todo], db[todo]])
            if not a.size:
                break
        starts = np.concatenate(leaves_a)
        lengths = np.concatenate(leaves_len)
        order = np.argsort(starts, kind="stable")
        knots = np.concatenate([starts[order], [float(m)]])
        cumulative = cumulative_lengths(lengths[order])
        error = length_error + worst_interpolation + rounding + SUM_ROUNDING * float(cumulative[-1])
        self.converged = self.converged and error <= tol * float(cumulative[-1])
        super().__init__(path, knots, cumulative, error, "linear")


class Tabulated(_InterpolatedTable):
    """An arc-length table given as numbers (u_i, s_i), interpolated linearly.

    Parameters
    ----------
    u, s : array_like, shape (n,)
        Parameters and arc lengths, both increasing (s may repeat where the path
        stands still).

    Raises
    ------
    PathError
        Fewer than two rows, non-finite values, or a table that is not monotone; the
        message names the first row at fault.
    """

    name = "table"

    def __init__(self, u: ArrayLike, s: ArrayLike) -> None:
        uu = np.array(real_array(u, "u", ndim=1, expected="(n,)", finite=False, error=PathError))
        ss = np.array(real_array(s, "s", ndim=1, expected="(n,)", finite=False, error=PathError))
        if uu.shape != ss.shape or len(uu) < 2:
            raise PathError(
                "An arc-length table needs two equal-length columns with at least two rows: "
                f"`u` has {len(uu)}, `s` {len(ss)}.",
                "s" if len(uu) >= 2 else "u",
            )
        for name, col in (("u", uu), ("s", ss)):
            bad = np.flatnonzero(~np.isfinite(col))
            if bad.size:
                raise PathError(f"Row {int(bad[0])} of the arc-length table has a non-finite `{name}`.", name)
        for name, col, strict in (("u", uu, True), ("s", ss, False)):
            step = np.diff(col)
            bad = np.flatnonzero(step <= 0 if strict else step < 0)
            if bad.size:
                i = int(bad[0]) + 1
                raise PathError(
                    f"The arc-length table is not monotone at row {i}: `{name}` = {col[i]:g} after {col[i - 1]:g} "
                    f"(u = {uu[i]:g}). Check that row for a misprint.",
                    name,
                )
        self.path = None  # type: ignore[assignment]  # a table read from numbers has no path
        self.knots, self.cumulative = uu, ss
        self.length = float(ss[-1] - ss[0])
        self.error_estimate = 0.0
        self.interpolation = "linear"
        self._slope = np.diff(ss) / np.diff(uu)

    def s_of_u(self, u: ArrayLike) -> NDArray[np.float64]:
        uu = np.clip(parameters(u, "u"), self.knots[0], self.knots[-1])
        return self.s_in_interval(self.interval_of_u(uu), uu)

    def u_of_s(self, s: ArrayLike) -> NDArray[np.float64]:
        ss = np.clip(parameters(s, "s"), self.cumulative[0], self.cumulative[-1])
        return self.linear_inverse(ss)
