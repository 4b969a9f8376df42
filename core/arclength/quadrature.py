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

from ..checks import whole_number
from ..paths.path import Path
from .measure import MAX_TABLE_SIZE, Measure, check_table_size, check_tolerance


def gauss_legendre_unit(order: int) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Gauss–Legendre nodes and weights mapped from [-1, 1] to [0, 1]."""
    x, w = np.polynomial.legendre.leggauss(order)
    return 0.5 * (x + 1.0), 0.5 * w


def _extrapolation_weights(nodes: NDArray[np.float64]) -> NDArray[np.float64]:
    """Weights giving the interpolating polynomial through the nodes at 0 and at 1,
    shape (2, order): ``values @ w[0]`` is its value at the start of the interval."""
    out = np.ones((2, len(nodes)))
    for e, end in enumerate((0.0, 1.0)):
        for j, xj in enumerate(nodes):
            others = np.delete(nodes, j)
            out[e, j] = np.prod((end - others) / (xj - others))
    return out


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

    Attributes
    ----------
    converged : bool
        Whether the error estimate met the tolerance (always True for the fixed rule,
        whose estimate is only reported).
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
    ) -> None:
        tol = check_tolerance(tolerance)
        order = whole_number(order, "order", 2, 100)
        intervals = whole_number(intervals, "intervals", 1, MAX_TABLE_SIZE)
        max_level = whole_number(max_level, "max_level", 0, 60)
        check_table_size(path.n_segments * intervals, "intervals")
        self.path = path
        self.order = int(order)
        self._nodes, self._weights = gauss_legendre_unit(self.order)
        self._at_ends = _extrapolation_weights(self._nodes)
        self.converged = True
        if adaptive:
            knots, lengths, err = self._adaptive(tol, int(max_level), int(intervals))
        else:
            self.name = "gauss-legendre"
            knots, lengths, err = self._fixed(int(intervals))
        super().__init__(path, knots, np.concatenate([[0.0], np.cumsum(lengths)]), err)

    def interval_lengths(self, starts: NDArray[np.float64], width: NDArray[np.float64]) -> NDArray[np.float64]:
        """Gauss–Legendre length of ``[starts, starts + width]``, any shape."""
        pts = starts[..., None] + width[..., None] * self._nodes
        return width * (self.path.speed(pts) @ self._weights)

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
        f = np.linalg.norm(self.path.evaluate_piece(pieces, np.minimum(ends, 1.0), 1), axis=-1)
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
        return self.path.speed(starts[..., None] + width[..., None] * self._nodes)

    def _rule_pair(self, segs: NDArray[np.intp], n: int) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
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

    def _adaptive(
        self, tolerance: float, max_level: int, n0: int
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], float]:
        """Bisect only the intervals whose rule disagrees with its halves.

        Each interval may keep an error proportional to its width (in parameter), so
        the total stays within ``tolerance * length``; a kink (a cusp, a weight far
        from 1) is refined locally instead of refining its whole segment.
        """
        m = self.path.n_segments
        starts = (np.arange(m)[:, None] + np.arange(n0)[None, :] / n0).ravel()
        width = np.full(starts.shape, 1.0 / n0)
        coarse = self.interval_lengths(starts, width)
        total_guess = max(float(coarse.sum()), float(np.finfo(float).tiny))
        done_a: list[NDArray[np.float64]] = []
        done_len: list[NDArray[np.float64]] = []
        err = 0.0
        for level in range(max_level + 1):
            half = width / 2
            left_speeds, right_speeds = self._speeds(starts, half), self._speeds(starts + half, half)
            left, right = half * (left_speeds @ self._weights), half * (right_speeds @ self._weights)
            diff = np.abs(left + right - coarse) + self._blind_spots(starts, width, left_speeds, right_speeds)
            ok = (diff <= tolerance * total_guess * width / m) | (level == max_level)
            # Accepted intervals keep their (more accurate) halves as table entries.
            done_a += [starts[ok], starts[ok] + half[ok]]
            done_len += [left[ok], right[ok]]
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
        self.converged = err <= tolerance * max(float(lengths.sum()), float(np.finfo(float).tiny))
        return np.concatenate([a[order], [float(m)]]), lengths[order], err

    def s_in_interval(self, j: NDArray[np.intp], u: NDArray[np.float64]) -> NDArray[np.float64]:
        a = self.knots[j]
        return self.cumulative[j] + self.interval_lengths(a, u - a)
