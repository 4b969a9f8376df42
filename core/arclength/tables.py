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
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..checks import whole_number
from ..errors import InvalidParameterError, PathError
from ..paths.path import Path
from .measure import MAX_TABLE_SIZE, Measure, check_table_size, check_tolerance


def _chord_lengths(path: Path, u: NDArray[np.float64]) -> NDArray[np.float64]:
    return np.linalg.norm(np.diff(path.evaluate(u), axis=0), axis=1)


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

    Two errors are estimated: the chord sums' (they converge as ``h^2``, so the
    Richardson estimate ``(L_2n - L_n) / 3``) and interpolation's between entries,
    measured at every interval's midpoint by the two half chords.  The table doubles
    until their sum is below half the tolerance.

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

    Attributes
    ----------
    error_estimate : float
        Estimated largest absolute error of the table's ``s(u)``.
    converged : bool
        False when doubling stopped at ``max_samples`` first.
    """

    def __init__(
        self,
        path: Path,
        tolerance: float,
        interpolation: str = "linear",
        samples: int | None = None,
        max_samples: int = 2**16,
    ) -> None:
        tol = check_tolerance(tolerance)
        max_samples = whole_number(max_samples, "max_samples", 1, MAX_TABLE_SIZE)
        m = path.n_segments
        self.name = "table-linear" if interpolation == "linear" else "table-cubic"
        if samples is not None:
            n = whole_number(samples, "samples", 1, MAX_TABLE_SIZE)
            check_table_size(4 * m * n, "samples")
            self._fixed(path, tol, interpolation, n)
            return
        n = 8
        u = _uniform_knots(m, n)
        points = path.evaluate(u)
        self.converged = True
        while True:
            chords = np.linalg.norm(np.diff(points, axis=0), axis=1)
            coarse = _InterpolatedTable(path, u, np.concatenate([[0.0], np.cumsum(chords)]), 0.0, interpolation)
            mid = 0.5 * (u[:-1] + u[1:])
            at_mid = path.evaluate(mid)
            first = np.linalg.norm(at_mid - points[:-1], axis=1)
            second = np.linalg.norm(points[1:] - at_mid, axis=1)
            miss = float(_midpoint_miss(coarse, mid, first, second).max())
            refined = float((first + second).sum())
            # Keep the refined table; its errors are a quarter of the coarse one's (h^2).
            u, points, n = _interleave(u, mid), _interleave(points, at_mid), 2 * n
            error = abs(refined - chords.sum()) / 3.0 + 0.25 * miss
            if error <= 0.5 * tol * refined:
                break
            if n >= max_samples or 2 * m * n > MAX_TABLE_SIZE:
                self.converged = False
                break
        chords = np.linalg.norm(np.diff(points, axis=0), axis=1)
        self.samples = n
        super().__init__(path, u, np.concatenate([[0.0], np.cumsum(chords)]), error, interpolation)

    def _fixed(self, path: Path, tol: float, interpolation: str, n: int) -> None:
        """A table of ``n`` samples per segment, its error measured against a finer one.

        With few samples the chord sums are not yet in their ``h^2`` regime (a
        symmetric S between two samples has its midpoint on the chord), so the error
        is measured, not extrapolated: against a table of at least 4 times (and 32)
        the samples, plus that table's own Richardson estimate.
        """
        m = path.n_segments
        u = _uniform_knots(m, n)
        chords = _chord_lengths(path, u)
        super().__init__(path, u, np.concatenate([[0.0], np.cumsum(chords)]), 0.0, interpolation)
        fine_n = max(4 * n, 32)
        fine_u = _uniform_knots(m, fine_n)
        fine_chords = _chord_lengths(path, fine_u)
        fine_s = np.concatenate([[0.0], np.cumsum(fine_chords)])
        own = abs(fine_s[-1] - float(_chord_lengths(path, fine_u[::2]).sum())) / 3.0
        error = float(np.abs(self.s_of_u(fine_u) - fine_s).max()) + own
        self.error_estimate = error
        self.samples = n
        self.converged = error <= tol * self.length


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

    Attributes
    ----------
    error_estimate : float
        Estimated largest absolute error of ``s(u)``.
    converged : bool
        False when some interval reached ``max_depth`` before meeting the criterion.
    """

    name = "adaptive-subdivision"

    def __init__(self, path: Path, tolerance: float, min_depth: int = 3, max_depth: int = 24) -> None:
        tol = check_tolerance(tolerance)
        min_depth = whole_number(min_depth, "min_depth", 0, 30)
        max_depth = whole_number(max_depth, "max_depth", 0, 30)
        if max_depth < min_depth:
            raise InvalidParameterError(
                f"`max_depth` ({max_depth}) must not be less than `min_depth` ({min_depth}).", "max_depth"
            )
        m = path.n_segments
        check_table_size(m * 2**min_depth, "min_depth")
        guess = _chord_lengths(path, np.linspace(0.0, m, 64 * m + 1)).sum()
        if not guess > 0.0:
            raise PathError("The path has zero length (all its points coincide).", "path")
        a = _uniform_knots(m, 2**min_depth)[:-1]
        b = a + 1.0 / 2**min_depth
        leaves_a, leaves_len = [], []
        length_error, worst_interpolation = 0.0, 0.0
        self.converged = True
        for depth in range(min_depth, max_depth + 1):
            mid = 0.5 * (a + b)
            pa, pm, pb = path.evaluate(a), path.evaluate(mid), path.evaluate(b)
            first, second = np.linalg.norm(pm - pa, axis=1), np.linalg.norm(pb - pm, axis=1)
            diff = np.abs(np.linalg.norm(pb - pa, axis=1) - (first + second))
            # The parent's linear interpolation misses the midpoint by half the
            # imbalance; each half, at half the width, errs about a quarter of that.
            interpolation = 0.125 * np.abs(first - second)
            done = (diff < 0.0625 * tol * guess * (b - a) / m) & (interpolation < 0.25 * tol * guess)
            if depth == max_depth:
                self.converged = bool(done.all())
                done[:] = True
            leaves_a += [a[done], mid[done]]
            leaves_len += [first[done], second[done]]
            length_error += float(diff[done].sum()) / 3.0
            if done.any():
                worst_interpolation = max(worst_interpolation, float(interpolation[done].max()))
            a, b = np.concatenate([a[~done], mid[~done]]), np.concatenate([mid[~done], b[~done]])
            if not a.size:
                break
        starts = np.concatenate(leaves_a)
        lengths = np.concatenate(leaves_len)
        order = np.argsort(starts, kind="stable")
        knots = np.concatenate([starts[order], [float(m)]])
        error = length_error + worst_interpolation
        super().__init__(path, knots, np.concatenate([[0.0], np.cumsum(lengths[order])]), error, "linear")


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
        uu = np.array(u, dtype=np.float64)
        ss = np.array(s, dtype=np.float64)
        if uu.ndim != 1 or uu.shape != ss.shape or len(uu) < 2:
            raise PathError("An arc-length table needs two equal-length columns with at least two rows.", "table")
        for name, col in (("u", uu), ("s", ss)):
            bad = np.flatnonzero(~np.isfinite(col))
            if bad.size:
                raise PathError(f"Row {int(bad[0])} of the arc-length table has a non-finite {name}.", "table")
        for name, col, strict in (("u", uu, True), ("s", ss, False)):
            step = np.diff(col)
            bad = np.flatnonzero(step <= 0 if strict else step < 0)
            if bad.size:
                i = int(bad[0]) + 1
                raise PathError(
                    f"The arc-length table is not monotone at row {i}: {name} = {col[i]:g} after {col[i - 1]:g} "
                    f"(u = {uu[i]:g}). Check that row for a misprint.",
                    "table",
                )
        self.path = None  # type: ignore[assignment]  # a table read from numbers has no path
        self.knots, self.cumulative = uu, ss
        self.length = float(ss[-1] - ss[0])
        self.error_estimate = 0.0
        self.interpolation = "linear"
        self._slope = np.diff(ss) / np.diff(uu)

    def s_of_u(self, u: ArrayLike) -> NDArray[np.float64]:
        uu = np.clip(np.asarray(u, dtype=np.float64), self.knots[0], self.knots[-1])
        return self.s_in_interval(self.interval_of_u(uu), uu)

    def u_of_s(self, s: ArrayLike) -> NDArray[np.float64]:
        ss = np.clip(np.asarray(s, dtype=np.float64), self.cumulative[0], self.cumulative[-1])
        return self.linear_inverse(ss)
