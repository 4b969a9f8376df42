"""Arc length by Gauss–Legendre quadrature of the speed, fixed or adaptive.

Every segment joint is a table knot: the speed of a piecewise curve is only piecewise
smooth, and an interval that straddles a joint loses the spectral accuracy of Gaussian
quadrature.  Inside a segment the speed of a polynomial piece is the square root of a
polynomial, so a Gauss–Legendre rule of modest order is exact to rounding on short
enough intervals.  The adaptive method halves each segment's intervals until the rule
on an interval agrees with the rule on its two halves (the lecture's "compare an
interval with its halves"); the fixed method uses a given number of intervals.

``s(u)`` integrates from the table knot below ``u`` with the same rule.

Speeds come from the pieces in their own frames (:mod:`.frames`), so a curve far
from the origin is measured as well as the same curve at it.  An interval is also
accepted when its disagreement with its halves is no larger than the rounding of
the three rules (``2 * width * speed_rounding``): the difference is then noise, and
halving would only repeat it.  The table grows to at most
:data:`~.measure.MAX_INTERVALS` intervals.  ``error_estimate`` is the sum of the
accepted differences plus the rounding of the speeds and of the sum; ``converged``
says whether that met ``tolerance * length``.  The fixed rule's error (of the
length, and of ``s`` at its knots) is measured, not extrapolated: interval by
interval against the adaptive rule at :data:`FIXED_REFERENCE_TOLERANCE`, as comparing
a few intervals with their halves can find agreement where both are wrong (across a
cusp).
"""

from __future__ import annotations

import functools

import numpy as np
from numpy.typing import NDArray

from ..checks import whole_number
from ..paths.path import Path
from .frames import Frames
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

#: The adaptive rule's tolerance when it measures the fixed rule's error.
FIXED_REFERENCE_TOLERANCE = 1e-13


@functools.cache
def gauss_legendre_unit(order: int) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Gauss–Legendre nodes and weights mapped from [-1, 1] to [0, 1] (read-only,
    computed once per order)."""
    x, w = np.polynomial.legendre.leggauss(order)
    nodes, weights = 0.5 * (x + 1.0), 0.5 * w
    nodes.setflags(write=False)
    weights.setflags(write=False)
    return nodes, weights


@functools.cache
def _end_weights(order: int) -> NDArray[np.float64]:
    """:func:`_extrapolation_weights` of the rule of ``order`` (read-only, once per order)."""
    out = _extrapolation_weights(gauss_legendre_unit(order)[0])
    out.setflags(write=False)
    return out


def _extrapolation_weights(nodes: NDArray[np.float64]) -> NDArray[np.float64]:
    """Weights giving the interpolating polynomial through the nodes at 0 and at 1,
    shape (2, order): ``values @ w[0]`` is its value at the start of the interval."""
    out = np.ones((2, len(nodes)))
    for e, end in enumerate((0.0, 1.0)):
        for j, xj in enumerate(nodes):
            others = np.delete(nodes, j)
            out[e, j] = np.prod((end - others) / (xj - others))
    return out


#: Near-cusps closer than this (in parameter) to a knot are not made knots: the kink
#: is then at the knot for the rule (and :meth:`GaussLegendre._blind_spots` sees it).
CUSP_SEPARATION = 1e-6


def _with_cusps(uniform: NDArray[np.float64], frame: Frames, n0: int) -> NDArray[np.float64]:
    """The uniform breaks of ``n0`` per segment, and the path's near-cusps
    (:meth:`.frames.Frames.sharp_minima`) that are not within
    :data:`CUSP_SEPARATION` of one of them or of each other."""
    seg, t = frame.sharp_minima()
    if not seg.size:
        return uniform
    position = t * n0
    far = np.minimum(position % 1.0, 1.0 - position % 1.0) / n0 > CUSP_SEPARATION
    cusps = np.unique(seg[far] + t[far])
    if cusps.size > 1:
        cusps = cusps[np.concatenate([[True], np.diff(cusps) > CUSP_SEPARATION])]
    return np.unique(np.concatenate([uniform, cusps]))


class GaussLegendre(Measure):
    """Gauss–Legendre table of a path.

    Parameters
    ----------
    path : Path
    tolerance : float
        Relative tolerance of lengths (adaptive), or the target the fixed rule's
        estimate is reported against.
    order : int
        Nodes per interval.
    adaptive : bool
        Halve intervals until they agree with their halves; otherwise use
        ``intervals`` per segment.
    intervals : int
        Intervals per segment of the fixed rule.
    max_level : int
        The adaptive rule halves an interval at most this many times.
    frames : Frames, optional
        The path's pieces in their own frames, if already built.

    Attributes
    ----------
    converged : bool
        Whether the error estimate met the tolerance (always True for the fixed rule,
        whose estimate -- measured against the adaptive rule -- is only reported).
    """

    name = "gauss-legendre-adaptive"

    def __init__(
        self,
        path: Path,
        tolerance: float,
        order: int = 8,
        adaptive: bool = True,
        intervals: int = 4,
        max_level: int = 30,
        *,
        frames: Frames | None = None,
    ) -> None:
        tol = check_tolerance(tolerance)
        order = whole_number(order, "order", 2, 100)
        intervals = whole_number(intervals, "intervals", 1, MAX_TABLE_SIZE)
        max_level = whole_number(max_level, "max_level", 0, 60)
        check_table_size(path.n_segments * intervals, "intervals")
        self.path = path
        self.frame = frames_for(path, frames)
        self.order = int(order)
        self._nodes, self._weights = gauss_legendre_unit(self.order)
        self._at_ends = _end_weights(self.order)
        self.converged = True
        if adaptive:
            knots, lengths, err = self._adaptive(tol, int(max_level), int(intervals))
            cumulative = cumulative_lengths(lengths)
            err += self.frame.length_rounding + SUM_ROUNDING * float(cumulative[-1])
            self.converged = err <= tol * max(float(cumulative[-1]), float(np.finfo(float).tiny))
            super().__init__(path, knots, cumulative, err)
        else:
            self.name = "gauss-legendre"
            knots, lengths = self._fixed(int(intervals))
            cumulative = cumulative_lengths(lengths)
            super().__init__(path, knots, cumulative, 0.0)
            self.error_estimate = self._measured_error()

    def _measured_error(self) -> float:
        """The fixed rule's error of the length, and of ``s`` at every knot: measured,
        not extrapolated, as a few intervals and their halves can agree and all be
        wrong (across a cusp).  Each interval is compared with the adaptive rule at
        :data:`FIXED_REFERENCE_TOLERANCE` and the differences are added without their
        signs (which would cancel in the length but not part way along it), plus that
        rule's own estimate and the rounding."""
        reference = GaussLegendre(self.path, FIXED_REFERENCE_TOLERANCE, frames=self.frame)
        miss = np.abs(np.diff(self.cumulative) - np.diff(reference.s_of_u(self.knots)))
        return float(miss.sum()) + reference.error_estimate + self.frame.length_rounding + SUM_ROUNDING * self.length

    def interval_lengths(self, starts: NDArray[np.float64], width: NDArray[np.float64]) -> NDArray[np.float64]:
        """Gauss–Legendre length of ``[starts, starts + width]``, any shape."""
        pts = starts[..., None] + width[..., None] * self._nodes
        return width * (self.frame.speed(pts) @ self._weights)

    def _blind_spots(
        self, starts: NDArray[np.float64], width: NDArray[np.float64], left: NDArray[np.float64], right: NDArray[np.float64]
    ) -> NDArray[np.float64]:
        """Bound on what the halves ``[a, a + w/2]``, ``[a + w/2, a + w]`` cannot see
        between their outermost nodes and their ends, shape (k,).

        Where the path stops and turns (a cusp, or a reversal along a line) the speed
        has a kink.  A kink that falls between an interval's last node and its end is
        invisible to the interval and to its half at that end alike -- their nodes
        agree and the comparison passes while the length is wrong.  The speed actually
        measured at the ends exposes it: the polynomial through the nodes,
        extrapolated to an end, misses it by about the kink's jump.
        """
        seg = np.minimum(np.floor(starts).astype(np.intp), self.path.n_segments - 1)
        t0 = starts - seg  # intervals never straddle a joint: the piece's own ends are exact
        ends = np.stack([t0, t0 + width / 2, t0 + width], axis=-1)
        pieces = np.broadcast_to(seg[:, None], ends.shape)
        f = np.linalg.norm(self.frame.derivative(pieces, np.minimum(ends, 1.0), 1), axis=-1)
        left_speeds, right_speeds = left, right
        miss = np.maximum.reduce([
            np.abs(left_speeds @ self._at_ends[0] - f[:, 0]),
            np.abs(left_speeds @ self._at_ends[1] - f[:, 1]),
            np.abs(right_speeds @ self._at_ends[0] - f[:, 1]),
            np.abs(right_speeds @ self._at_ends[1] - f[:, 2]),
        ])
        return self._nodes[0] * (width / 2) * miss

    def _speeds(self, starts: NDArray[np.float64], width: NDArray[np.float64]) -> NDArray[np.float64]:
        """Speed at the rule's nodes of each interval, shape (k, order)."""
        return self.frame.speed(starts[..., None] + width[..., None] * self._nodes)

    def _fixed(self, n: int) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """``n`` intervals per segment: the knots and the rule's lengths."""
        m = self.path.n_segments
        starts = (np.arange(m)[:, None] + np.arange(n, dtype=np.float64)[None, :] / n).ravel()
        lengths = self.interval_lengths(starts, np.full(starts.shape, 1.0 / n))
        return np.concatenate([starts, [float(m)]]), lengths

    def _adaptive(
        self, tolerance: float, max_level: int, n0: int
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], float]:
        """Bisect only the intervals whose rule disagrees with its halves.

        Each interval may keep an error proportional to its width (in parameter), so
        the total stays within ``tolerance * length``; a kink (a cusp, a weight far
        from 1) is refined locally instead of refining its whole segment, and a
        near-cusp of a polynomial piece starts as a knot.  An interval
        whose difference is within the rounding of its three rules is accepted too
        (halving cannot improve on noise), and past :data:`MAX_INTERVALS` every
        interval left is accepted as it is (``converged`` then says so).
        """
        m = self.path.n_segments
        uniform = np.concatenate([(np.arange(m)[:, None] + np.arange(n0)[None, :] / n0).ravel(), [float(m)]])
        breaks = _with_cusps(uniform, self.frame, n0)
        starts, width = breaks[:-1], np.diff(breaks)
        coarse = self.interval_lengths(starts, width)
        total_guess = max(float(coarse.sum()), float(np.finfo(float).tiny))
        rounding = self.frame.speed_rounding
        done_a: list[NDArray[np.float64]] = []
        done_len: list[NDArray[np.float64]] = []
        err = 0.0
        kept = 0
        for level in range(max_level + 1):
            half = width / 2
            left_speeds, right_speeds = self._speeds(starts, half), self._speeds(starts + half, half)
            left, right = half * (left_speeds @ self._weights), half * (right_speeds @ self._weights)
            diff = np.abs(left + right - coarse) + self._blind_spots(starts, width, left_speeds, right_speeds)
            seg = np.minimum(starts.astype(np.intp), m - 1)
            noise = 2.0 * width * rounding[seg]
            # Never split where the halves' common end would not lie strictly inside.
            splittable = (starts + half > starts) & (starts + half < starts + width)
            ok = (diff <= tolerance * total_guess * width / m) | (diff <= noise) | (level == max_level) | ~splittable
            if kept + 2 * len(starts) + 2 * int((~ok).sum()) > MAX_INTERVALS:
                ok[:] = True  # the budget: keep what there is
            # Accepted intervals keep their (more accurate) halves as table entries.
            done_a += [starts[ok], starts[ok] + half[ok]]
            done_len += [left[ok], right[ok]]
            kept += 2 * int(ok.sum())
            err += float(diff[ok].sum())
            todo = ~ok
            if not todo.any():
                break
            starts = np.concatenate([starts[todo], starts[todo] + half[todo]])
            coarse = np.concatenate([left[todo], right[todo]])
            width = np.concatenate([half[todo], half[todo]])
        a = np.concatenate(done_a)
        lengths = np.concatenate(done_len)
        order = np.argsort(a, kind="stable")
        return np.concatenate([a[order], [float(m)]]), lengths[order], err

    def s_in_interval(self, j: NDArray[np.intp], u: NDArray[np.float64]) -> NDArray[np.float64]:
        a = self.knots[j]
        return self.cumulative[j] + self.interval_lengths(a, u - a)
