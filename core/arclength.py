"""Arc length of a path: a prepared table with a tolerance, giving s(u) and u(s).

The table is built by adaptive Gauss–Legendre quadrature of the speed ``|P'(u)|``.
Every segment joint is a table knot: the speed of a piecewise curve is only piecewise
smooth, and an interval that straddles a joint loses the spectral accuracy of Gaussian
quadrature.  Inside a segment the speed is the square root of a polynomial, so a
Gauss–Legendre rule of modest order is exact to rounding on short enough intervals;
each segment is halved until the rule on an interval agrees with the rule on its two
halves (the lecture's "compare an interval with its halves").

``s(u)`` integrates from the table knot below ``u`` with the same rule; ``u(s)`` solves
``s(u) = s`` by Newton's method, safeguarded by bisection on the table interval that
brackets the root, so a zero speed (coincident control points, a cusp) never divides
by zero.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .errors import InvalidParameterError, PathError
from .path import Path

#: Default relative tolerance of arc lengths (relative to the path length).
DEFAULT_TOLERANCE = 1e-10


def _gauss_legendre_unit(order: int) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Gauss–Legendre nodes and weights mapped from [-1, 1] to [0, 1]."""
    x, w = np.polynomial.legendre.leggauss(order)
    return 0.5 * (x + 1.0), 0.5 * w


class ArcLength:
    """Arc-length table of a :class:`~.path.Path`.

    Parameters
    ----------
    path : Path
        The path to measure (any path type).
    tolerance : float
        Relative tolerance: the table's lengths are correct to ``tolerance * length``.
    order : int
        Number of Gauss–Legendre nodes per interval.
    max_level : int
        A segment is split into at most ``2**max_level`` intervals.

    Raises
    ------
    InvalidParameterError
        If ``tolerance`` is not a positive finite number or ``order < 2``.
    PathError
        If the path has zero length.

    Attributes
    ----------
    length : float
        Total arc length.
    knots : ndarray, shape (J + 1,)
        Table parameters, increasing; every segment joint ``0, 1, ..., m`` is among them.
    cumulative : ndarray, shape (J + 1,)
        Arc length from the start of the path to each knot.
    error_estimate : float
        Estimated absolute error of ``length`` (sum over segments of the difference
        between the last two refinement levels).
    """

    def __init__(
        self,
        path: Path,
        tolerance: float = DEFAULT_TOLERANCE,
        order: int = 8,
        max_level: int = 12,
    ) -> None:
        if not (isinstance(tolerance, (int, float)) and np.isfinite(tolerance) and tolerance > 0):
            raise InvalidParameterError(
                f"`tolerance` must be a positive number, got {tolerance!r}.", "tolerance"
            )
        if int(order) < 2:
            raise InvalidParameterError(f"`order` must be at least 2, got {order!r}.", "order")
        self.path = path
        self.tolerance = float(tolerance)
        self._nodes, self._weights = _gauss_legendre_unit(int(order))
        knots, lengths, err = self._build(int(max_level))
        self.knots = knots
        self.cumulative = np.concatenate([[0.0], np.cumsum(lengths)])
        self.length = float(self.cumulative[-1])
        self.error_estimate = float(err)
        if not self.length > 0.0:
            raise PathError("The path has zero length (all its points coincide).", "path")
        self.knots.setflags(write=False)
        self.cumulative.setflags(write=False)

    # ------------------------------------------------------------------ building
    def _interval_lengths(self, starts: NDArray[np.float64], width: NDArray[np.float64]) -> NDArray[np.float64]:
        """Gauss–Legendre length of ``[starts, starts + width]``, any shape."""
        pts = starts[..., None] + width[..., None] * self._nodes
        return width * (self.path.speed(pts) @ self._weights)

    def _build(self, max_level: int) -> tuple[NDArray[np.float64], NDArray[np.float64], float]:
        m = self.path.n_segments
        # Each segment is refined independently; keep its accepted intervals.
        accepted: list[tuple[NDArray[np.float64], NDArray[np.float64]] | None] = [None] * m
        seg_err = np.zeros(m)
        active = np.arange(m)
        level = 2
        # A first scale for the absolute tolerance from a coarse estimate of the length.
        total_guess = None
        while active.size:
            n = 2**level
            j = np.arange(n, dtype=np.float64) / n
            starts = active[:, None] + j[None, :]  # (k, n)
            width = np.full(starts.shape, 1.0 / n)
            coarse = self._interval_lengths(starts, width)
            half_starts = np.stack([starts, starts + width / 2], axis=-1).reshape(len(active), 2 * n)
            fine = self._interval_lengths(half_starts, np.full(half_starts.shape, 0.5 / n))
            diff = np.abs(fine.reshape(len(active), n, 2).sum(-1) - coarse).sum(-1)
            if total_guess is None:
                total_guess = float(fine.sum())
            abs_tol = self.tolerance * max(total_guess, np.finfo(float).tiny) / m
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

    # ------------------------------------------------------------------ queries
    def _interval_of_u(self, u: NDArray[np.float64]) -> NDArray[np.intp]:
        j = np.searchsorted(self.knots, u, side="right") - 1
        return np.clip(j, 0, len(self.knots) - 2)

    def _s_in_interval(self, j: NDArray[np.intp], u: NDArray[np.float64]) -> NDArray[np.float64]:
        a = self.knots[j]
        return self.cumulative[j] + self._interval_lengths(a, u - a)

    def s_of_u(self, u: ArrayLike) -> NDArray[np.float64]:
        """Arc length from the start of the path to parameter ``u``.

        Parameters
        ----------
        u : array_like, shape (...)
            Parameters in ``[0, m]`` (clamped).

        Returns
        -------
        ndarray, shape (...)
            Arc length in scene units.
        """
        uu = np.clip(np.asarray(u, dtype=np.float64), 0.0, float(self.path.n_segments))
        return self._s_in_interval(self._interval_of_u(uu), uu)

    def u_of_s(self, s: ArrayLike, max_iterations: int = 60) -> NDArray[np.float64]:
        """Parameter at which the arc length from the start equals ``s``.

        Newton's method on ``s(u) - s`` with ``ds/du = |P'(u)|``, bracketed by the
        table interval that holds the root; a step that leaves the bracket, or a zero
        speed, is replaced by bisection.

        Parameters
        ----------
        s : array_like, shape (...)
            Arc lengths in ``[0, length]`` (clamped).

        Returns
        -------
        ndarray, shape (...)
            Parameters in ``[0, m]``.  Where a stretch of the path has zero length
            (coincident control points) every parameter of the stretch is the same
            point; one of them is returned.
        """
        ss = np.clip(np.asarray(s, dtype=np.float64), 0.0, self.length)
        shape = ss.shape
        ss = ss.ravel()
        S = self.cumulative
        j = np.clip(np.searchsorted(S, ss, side="right") - 1, 0, len(S) - 2)
        # Zero-length intervals (coincident points) never bracket a positive target:
        # 'right' already steps past them except at their own start.
        lo = self.knots[j].copy()
        hi = self.knots[j + 1].copy()
        span = S[j + 1] - S[j]
        frac = np.divide(ss - S[j], span, out=np.zeros_like(ss), where=span > 0)
        u = lo + frac * (hi - lo)
        abs_tol = 0.05 * self.tolerance * self.length
        active = np.arange(ss.size)
        for _ in range(max_iterations):
            ja, ua = j[active], u[active]
            f = self._s_in_interval(ja, ua) - ss[active]
            lo_a = np.where(f < 0, ua, lo[active])
            hi_a = np.where(f > 0, ua, hi[active])
            lo[active], hi[active] = lo_a, hi_a
            converged = (np.abs(f) <= abs_tol) | (hi_a - lo_a <= 1e-15 * (1.0 + np.abs(ua)))
            d = self.path.speed(ua)
            with np.errstate(divide="ignore", invalid="ignore"):
                newton = ua - f / d
            ok = (d > 0) & (newton > lo_a) & (newton < hi_a)
            step = np.where(ok, newton, 0.5 * (lo_a + hi_a))
            u[active] = np.where(converged, ua, step)
            active = active[~converged]
            if active.size == 0:
                break
        return u.reshape(shape)

    def segment_lengths(self) -> NDArray[np.float64]:
        """Length of each segment, shape (m,)."""
        at_joints = np.searchsorted(self.knots, self.path.grid)
        return np.diff(self.cumulative[at_joints])

    def __repr__(self) -> str:
        return (
            f"ArcLength(length={self.length:.12g}, intervals={len(self.knots) - 1}, "
            f"tolerance={self.tolerance:g})"
        )
