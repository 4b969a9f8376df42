"""Fitting a path and its timing to timed positions (a GPS or mocap log).

Given positions ``P_i`` at times ``t_i``, find the B-spline ``P(t) = sum_l B_l N_l,k(t)``
of order ``k`` with ``n`` control points that is closest in the least-squares sense:
``B = argmin sum_i |P(t_i) - P_i|^2``.  The basis matrix is banded (each row has ``k``
non-zero entries), so the normal equations ``(N^T N) B = N^T P`` are assembled in
``O(j k^2)`` and solved by Cholesky factorisation -- never by forming an inverse.  The
knots are clamped and uniform over the time range.

The fitted curve is a path whose parameter is time, so it carries its own timing:
the object is at ``P(t)`` at time ``t`` and passes near each recorded position at its
recorded time.
"""

from __future__ import annotations

import dataclasses
from typing import ClassVar

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..arclength import ArcLength
from ..errors import InvalidParameterError
from ..paths.nurbs import BSplinePath
from ..timing.base import DistanceFunction, as_time


def clamped_knots(t0: float, t1: float, n_control: int, order: int) -> NDArray[np.float64]:
    """Clamped uniform knots on ``[t0, t1]``, shape (n_control + order,)."""
    inner = np.linspace(t0, t1, n_control - order + 2)[1:-1]
    return np.concatenate([np.full(order, t0), inner, np.full(order, t1)])


def basis_matrix_rows(knots: NDArray[np.float64], order: int, x: NDArray[np.float64]) -> tuple[NDArray[np.intp], NDArray[np.float64]]:
    """The non-zero B-spline basis values at each ``x``.

    Returns
    -------
    first : ndarray of int, shape (N,)
        Index of the first basis function that is non-zero at each ``x``.
    values : ndarray, shape (N, order)
        ``N_{first + j, order}(x)`` for ``j = 0 .. order - 1`` (Cox–de Boor).
    """
    k = order
    n_ctrl = len(knots) - k
    span = np.clip(np.searchsorted(knots, x, side="right") - 1, k - 1, n_ctrl - 1)
    values = np.zeros((len(x), k))
    values[:, 0] = 1.0
    left = np.empty((len(x), k))
    right = np.empty((len(x), k))
    for j in range(1, k):
        left[:, j] = x - knots[span + 1 - j]
        right[:, j] = knots[span + j] - x
        saved = np.zeros(len(x))
        for r in range(j):
            denom = right[:, r + 1] + left[:, j - r]
            with np.errstate(divide="ignore", invalid="ignore"):
                temp = np.where(denom != 0, values[:, r] / denom, 0.0)
            values[:, r] = saved + right[:, r + 1] * temp
            saved = left[:, j - r] * temp
        values[:, j] = saved
    return span - k + 1, values


@dataclasses.dataclass
class PositionFit:
    """A least-squares B-spline through timed positions.

    Attributes
    ----------
    knots : ndarray, shape (n + order,)
        In the positions' time unit.
    control : ndarray, shape (n, 3)
    order : int
    path : BSplinePath
        The curve; piece ``i`` spans knot interval ``i`` (times ``t0 .. t1``).
    residuals : ndarray, shape (j,)
        Distance of each recorded position from ``P(t_i)``.
    """

    knots: NDArray[np.float64]
    control: NDArray[np.float64]
    order: int
    path: BSplinePath
    residuals: NDArray[np.float64]

    @property
    def time_range(self) -> tuple[float, float]:
        return float(self.knots[0]), float(self.knots[-1])

    @property
    def rms(self) -> float:
        return float(np.sqrt(np.mean(self.residuals**2)))

    @property
    def max_residual(self) -> float:
        return float(self.residuals.max())

    def evaluate_at_times(self, t: ArrayLike) -> NDArray[np.float64]:
        """Positions ``P(t)`` at times ``t`` (the positions' time unit), shape (..., 3)."""
        return self.path.evaluate(self.parameter_of_time(t))

    def parameter_of_time(self, t: ArrayLike) -> NDArray[np.float64]:
        """Path parameter ``u`` of times ``t`` (clamped to the fitted range)."""
        starts = self.knots[self.order - 1 : len(self.knots) - self.order]
        ends = self.knots[self.order : len(self.knots) - self.order + 1]
        keep = ends > starts
        starts, ends = starts[keep], ends[keep]
        tt = np.clip(np.asarray(t, dtype=np.float64), starts[0], ends[-1])
        seg = np.clip(np.searchsorted(starts, tt, side="right") - 1, 0, len(starts) - 1)
        return seg + (tt - starts[seg]) / (ends[seg] - starts[seg])


def fit_positions(times: ArrayLike, points: ArrayLike, control_points: int = 0, order: int = 4) -> PositionFit:
    """Least-squares B-spline of a given order and size through timed positions.

    Parameters
    ----------
    times : array_like, shape (j,)
        Recording times, strictly increasing (any unit: seconds, frames).
    points : array_like, shape (j, 3)
        Recorded positions.
    control_points : int
        Number of control points ``n``; 0 picks ``min(j // 4, 50)`` (at least ``order``).
    order : int
        B-spline order ``k`` (degree + 1), ``2 <= k <= n <= j``.

    Raises
    ------
    InvalidParameterError
        Times not increasing, non-finite values, an order or a control-point count the
        data cannot support (too few positions, or none in some knot interval).
    """
    t = np.asarray(times, dtype=np.float64)
    p = np.asarray(points, dtype=np.float64)
    if t.ndim != 1 or p.shape != (len(t), 3):
        raise InvalidParameterError(f"Need times of shape (j,) and points of shape (j, 3), got {t.shape} and {p.shape}.", "points")
    if not (np.isfinite(t).all() and np.isfinite(p).all()):
        raise InvalidParameterError("The timed positions contain a non-finite value.", "points")
    step = np.diff(t)
    bad = np.flatnonzero(step <= 0)
    if bad.size:
        i = int(bad[0]) + 1
        raise InvalidParameterError(
            f"Position {i} is at time {t[i]:g}, not after position {i - 1} (time {t[i - 1]:g}); times must increase.",
            "times",
        )
    k = int(order)
    j = len(t)
    if k < 2:
        raise InvalidParameterError(f"`order` must be at least 2, got {order!r}.", "order")
    n = int(control_points) or max(k, min(j // 4, 50))
    if n < k:
        raise InvalidParameterError(f"`control_points` ({n}) must be at least the order ({k}).", "control_points")
    if j < n:
        raise InvalidParameterError(
            f"{j} positions cannot fix {n} control points; record more positions or ask for fewer control points.",
            "control_points",
        )
    knots = clamped_knots(float(t[0]), float(t[-1]), n, k)
    first, values = basis_matrix_rows(knots, k, t)
    # Normal equations, banded: accumulate the k x k blocks of N^T N with bincount.
    rows = first[:, None] + np.arange(k)
    pair_r = np.repeat(rows, k, axis=1).ravel()
    pair_c = np.tile(rows, (1, k)).ravel()
    weights = (values[:, :, None] * values[:, None, :]).ravel()
    ntn = np.bincount(pair_r * n + pair_c, weights=weights, minlength=n * n).reshape(n, n)
    ntp = np.stack([np.bincount(rows.ravel(), weights=(values * p[:, d : d + 1]).ravel(), minlength=n) for d in range(3)], axis=1)
    try:
        chol = np.linalg.cholesky(ntn)
    except np.linalg.LinAlgError:
        empty = _empty_interval(knots, k, t)
        raise InvalidParameterError(
            f"No recorded position between t = {empty[0]:g} and {empty[1]:g}: the fit is undetermined there. "
            "Use fewer control points.",
            "control_points",
        ) from None
    y = np.linalg.solve(chol, ntp)
    control = np.linalg.solve(chol.T, y)
    path = BSplinePath(control, knots, k - 1)
    # The fitted positions from the basis values already at hand: P(t_i) = sum_j N_j B_j.
    fitted = np.einsum("ij,ijd->id", values, control[rows])
    return PositionFit(knots, control, k, path, np.linalg.norm(fitted - p, axis=1))


def _empty_interval(knots: NDArray[np.float64], order: int, t: NDArray[np.float64]) -> tuple[float, float]:
    spans = np.unique(knots)
    counts = np.histogram(t, bins=spans)[0]
    i = int(np.argmin(counts))
    return float(spans[i]), float(spans[i + 1])


@dataclasses.dataclass(frozen=True, eq=False)
class FittedTiming(DistanceFunction):
    """The timing that a fitted path carries: at time ``t`` the object is at ``P(t)``.

    Normalised bake time ``t`` maps linearly onto the recording's time range; the
    distance is the arc length of the fitted path up to ``P(t)``.  Compared by
    identity (it belongs to one fitted path).
    """

    fit: PositionFit
    arclength: ArcLength
    name: ClassVar[str] = "fitted"
    description: ClassVar[str] = "The recorded timing of fitted positions"

    def parameters(self) -> dict[str, object]:
        return {}

    def text(self) -> str:
        return "fitted"

    def _u(self, t: ArrayLike) -> NDArray[np.float64]:
        t0, t1 = self.fit.time_range
        return self.fit.parameter_of_time(t0 + as_time(t) * (t1 - t0))

    def value(self, t: ArrayLike) -> NDArray[np.float64]:
        return self.arclength.s_of_u(self._u(t)) / self.arclength.length

    def derivative(self, t: ArrayLike) -> NDArray[np.float64]:
        t0, t1 = self.fit.time_range
        u = self._u(t)
        seg = np.minimum(np.floor(u).astype(np.intp), self.fit.path.n_segments - 1)
        width = self.fit.path.knot_widths[seg]
        return self.fit.path.speed(u) / width * (t1 - t0) / self.arclength.length

    @property
    def may_reverse(self) -> bool:
        return False


def fit_summary(fit: PositionFit, unit: str = "") -> str:
    """One line for reports: size, order, residuals."""
    return (
        f"Fitted {len(fit.control)} control points (order {fit.order}) to {len(fit.residuals)} positions: "
        f"residual RMS {fit.rms:.4g}{unit}, max {fit.max_residual:.4g}{unit}."
    )
