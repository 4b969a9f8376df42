"""Arc length by Gauss–Legendre quadrature of the speed, fixed or adaptive.

Every segment joint is a table knot: the speed of a piecewise curve is only piecewise
smooth, and an interval that straddles a joint loses the spectral accuracy of Gaussian
quadrature.  Inside a segment the speed of a polynomial piece is the square root of a
polynomial, so a Gauss–Legendre rule of modest order is exact to rounding on short
enough intervals.  The adaptive method halves each segment's intervals until the rule
on an interval agrees with the rule on its two halves (the lecture's "compare an
interval with its halves"); the fixed method uses a given number of intervals.

``s(u)`` integrates from the table knot below ``u`` with the same rule.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from ..errors import InvalidParameterError
from ..path import Path
from .measure import Measure, check_tolerance


def gauss_legendre_unit(order: int) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Gauss–Legendre nodes and weights mapped from [-1, 1] to [0, 1]."""
    x, w = np.polynomial.legendre.leggauss(order)
    return 0.5 * (x + 1.0), 0.5 * w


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
        The adaptive rule splits a segment into at most ``2**max_level`` intervals.
    """

    name = "gauss-legendre-adaptive"

    def __init__(
        self,
        path: Path,
        tolerance: float,
        order: int = 8,
        adaptive: bool = True,
        intervals: int = 4,
        max_level: int = 12,
    ) -> None:
        tol = check_tolerance(tolerance)
        if int(order) < 2:
            raise InvalidParameterError(f"`order` must be at least 2, got {order!r}.", "order")
        if int(intervals) < 1:
            raise InvalidParameterError(f"`intervals` must be at least 1, got {intervals!r}.", "intervals")
        self.path = path
        self.order = int(order)
        self._nodes, self._weights = gauss_legendre_unit(self.order)
        if adaptive:
            knots, lengths, err = self._adaptive(tol, int(max_level))
        else:
            self.name = "gauss-legendre"
            knots, lengths, err = self._fixed(int(intervals))
        super().__init__(path, knots, np.concatenate([[0.0], np.cumsum(lengths)]), err)

    def interval_lengths(self, starts: NDArray[np.float64], width: NDArray[np.float64]) -> NDArray[np.float64]:
        """Gauss–Legendre length of ``[starts, starts + width]``, any shape."""
        pts = starts[..., None] + width[..., None] * self._nodes
        return width * (self.path.speed(pts) @ self._weights)

    def _rule_pair(self, segs: NDArray[np.intp], n: int) -> tuple[NDArray, NDArray, NDArray]:
        """Intervals of ``n`` per segment: their starts, their lengths, and the lengths
        of their halves (shape (k, 2n))."""
        j = np.arange(n, dtype=np.float64) / n
        starts = segs[:, None] + j[None, :]
        width = np.full(starts.shape, 1.0 / n)
        coarse = self.interval_lengths(starts, width)
        half_starts = np.stack([starts, starts + width / 2], axis=-1).reshape(len(segs), 2 * n)
        fine = self.interval_lengths(half_starts, np.full(half_starts.shape, 0.5 / n))
        return half_starts, coarse, fine

    def _fixed(self, n: int) -> tuple[NDArray[np.float64], NDArray[np.float64], float]:
        m = self.path.n_segments
        segs = np.arange(m)
        j = np.arange(n, dtype=np.float64) / n
        starts = (segs[:, None] + j[None, :]).ravel()
        lengths = self.interval_lengths(starts, np.full(starts.shape, 1.0 / n))
        _, coarse, fine = self._rule_pair(segs, n)
        err = float(np.abs(fine.reshape(m, n, 2).sum(-1) - coarse).sum())
        return np.concatenate([starts, [float(m)]]), lengths, err

    def _adaptive(self, tolerance: float, max_level: int) -> tuple[NDArray[np.float64], NDArray[np.float64], float]:
        m = self.path.n_segments
        accepted: list[tuple[NDArray[np.float64], NDArray[np.float64]] | None] = [None] * m
        seg_err = np.zeros(m)
        active = np.arange(m)
        level = 2
        total_guess = None
        while active.size:
            n = 2**level
            half_starts, coarse, fine = self._rule_pair(active, n)
            diff = np.abs(fine.reshape(len(active), n, 2).sum(-1) - coarse).sum(-1)
            if total_guess is None:
                total_guess = float(fine.sum())
            abs_tol = tolerance * max(total_guess, np.finfo(float).tiny) / m
            done = (diff <= abs_tol) | (level >= max_level)
            for k in np.flatnonzero(done):
                seg = active[k]
                accepted[seg] = (half_starts[k], fine[k])
                seg_err[seg] = diff[k]
            active = active[~done]
            level += 1
        knots = np.concatenate([a[0] for a in accepted] + [[float(m)]])  # type: ignore[index]
        lengths = np.concatenate([a[1] for a in accepted])  # type: ignore[index]
        return knots, lengths, float(seg_err.sum())

    def s_in_interval(self, j: NDArray[np.intp], u: NDArray[np.float64]) -> NDArray[np.float64]:
        a = self.knots[j]
        return self.cumulative[j] + self.interval_lengths(a, u - a)
