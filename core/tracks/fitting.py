"""Fitting a path and its timing to timed positions (a GPS or mocap log).

Given positions ``P_i`` at times ``t_i``, find the B-spline ``P(t) = sum_l B_l N_l,k(t)``
of order ``k`` with ``n`` control points that is closest in the least-squares sense:
``B = argmin sum_i |P(t_i) - P_i|^2``.  The basis matrix is banded (each row has ``k``
non-zero entries), so the normal equations ``(N^T N) B = N^T P`` are assembled in
``O(j k^2)`` and solved by Cholesky factorisation -- never by forming an inverse.  The
knots are clamped and placed by the data (:func:`data_knots`): a track that logs faster
when it moves, or pauses, still has recorded positions in every knot interval, so no
control point is left undetermined.

The fitted curve is a path whose parameter is time, so it carries its own timing:
the object is at ``P(t)`` at time ``t`` and passes near each recorded position at its
recorded time.
"""

from __future__ import annotations

import dataclasses
from typing import Any, ClassVar, Protocol

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..arclength import ArcLength
from ..errors import InvalidParameterError
from ..paths.nurbs import BSplinePath
from ..paths.path import Path
from ..timing.base import DistanceFunction, as_time


def clamped_knots(t0: float, t1: float, n_control: int, order: int) -> NDArray[np.float64]:
    """Clamped uniform knots on ``[t0, t1]``, shape (n_control + order,)."""
    inner = np.linspace(t0, t1, n_control - order + 2)[1:-1]
    return np.concatenate([np.full(order, t0), inner, np.full(order, t1)])


def data_knots(t: NDArray[np.float64], n_control: int, order: int) -> NDArray[np.float64]:
    """Clamped knots whose inner knots follow the data, shape (n_control + order,).

    Fewer control points than positions: each inner knot is interpolated between
    recorded times at an even share of the positions (Piegl and Tiller, *The NURBS Book*,
    eq. 9.69), so every knot interval holds about ``j / (n_control - order + 1)`` of
    them.  As many: the averages of ``order - 1`` consecutive times (de Boor's choice
    for interpolation, eq. 9.8).  Either way the Schoenberg-Whitney condition holds and
    no control point is left undetermined: evenly sampled data get evenly spaced knots,
    a recording that pauses gets none in the pause.

    Parameters
    ----------
    t : ndarray, shape (j,)
        Recording times, increasing, ``j >= n_control``.
    """
    j = len(t)
    inner = n_control - order
    if inner <= 0:
        knots = np.zeros(0)
    elif n_control >= j:
        window = np.lib.stride_tricks.sliding_window_view(t[1:-1], order - 1) if order > 1 else t[1:-1, None]
        knots = window.mean(axis=1)[:inner]
    else:
        d = j / (inner + 1)
        at = d * np.arange(1, inner + 1)
        i = np.minimum(at.astype(np.intp), j - 1)
        alpha = at - i
        knots = (1.0 - alpha) * t[i - 1] + alpha * t[i]
    return np.concatenate([np.full(order, t[0]), knots, np.full(order, t[-1])])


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

    def _spans(self) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Start and end time of each segment of the path (the non-empty knot intervals)."""
        starts = self.knots[self.order - 1 : len(self.knots) - self.order]
        ends = self.knots[self.order : len(self.knots) - self.order + 1]
        keep = ends > starts
        return starts[keep], ends[keep]

    def _segment(self, t: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.intp], NDArray[np.float64], NDArray[np.float64]]:
        starts, ends = self._spans()
        tt = np.clip(np.asarray(t, dtype=np.float64), starts[0], ends[-1])
        seg = np.clip(np.searchsorted(starts, tt, side="right") - 1, 0, len(starts) - 1)
        return tt, seg, starts, ends

    def parameter_of_time(self, t: ArrayLike) -> NDArray[np.float64]:
        """Path parameter ``u`` of times ``t`` (clamped to the fitted range)."""
        tt, seg, starts, ends = self._segment(t)
        return seg + (tt - starts[seg]) / (ends[seg] - starts[seg])

    def parameter_rate(self, t: ArrayLike) -> NDArray[np.float64]:
        """``du/dt`` at times ``t``: one segment per knot interval, so its inverse width
        (0 outside the fitted range, where ``u`` is held)."""
        tt, seg, starts, ends = self._segment(t)
        return np.where(tt == np.asarray(t, dtype=np.float64), 1.0 / (ends[seg] - starts[seg]), 0.0)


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
    knots = data_knots(t, n, k)
    first, values = basis_matrix_rows(knots, k, t)
    # Normal equations, banded: accumulate the k x k blocks of N^T N with bincount.
    rows = first[:, None] + np.arange(k)
    pair_r = np.repeat(rows, k, axis=1).ravel()
    pair_c = np.tile(rows, (1, k)).ravel()
    weights = (values[:, :, None] * values[:, None, :]).ravel()
    ntn = np.bincount(pair_r * n + pair_c, weights=weights, minlength=n * n).reshape(n, n)
    ntp = np.stack([np.bincount(rows.ravel(), weights=(values * p[:, d : d + 1]).ravel(), minlength=n) for d in range(3)], axis=1)
    control = _solve_normal(ntn, ntp)
    if control is None:
        control = _solve_dense(t, p, rows, values, n)
    path = BSplinePath(control, knots, k - 1)
    # The fitted positions from the basis values already at hand: P(t_i) = sum_j N_j B_j.
    fitted = np.einsum("ij,ijd->id", values, control[rows])
    return PositionFit(knots, control, k, path, np.linalg.norm(fitted - p, axis=1))


# The normal equations square the condition number of the basis matrix; beyond this
# ratio of Cholesky pivots (a condition number of about 1e12) they lose more digits
# than a least-squares solve of the basis matrix itself would.
_PIVOT_RATIO = 1e-6
# The dense fallback holds j x n numbers; beyond this many it would be slow and large.
_DENSE_LIMIT = 20_000_000


def _solve_normal(ntn: NDArray[Any], ntp: NDArray[Any]) -> NDArray[np.float64] | None:
    """``(N^T N) B = N^T P`` by Cholesky, or None when it is too ill-conditioned."""
    try:
        chol = np.linalg.cholesky(ntn)
    except np.linalg.LinAlgError:
        return None
    pivots = np.diag(chol)
    if not pivots.min() > _PIVOT_RATIO * pivots.max():
        return None
    return np.linalg.solve(chol.T, np.linalg.solve(chol, ntp))


def _solve_dense(t: NDArray[np.float64], p: NDArray[np.float64], rows: NDArray[np.intp], values: NDArray[np.float64],
                 n: int) -> NDArray[np.float64]:
    """The least-squares control points from the basis matrix itself (an SVD): for data
    so clustered that the normal equations would lose the answer."""
    j = len(t)
    if j * n > _DENSE_LIMIT:
        raise InvalidParameterError(
            f"The {j} positions are too unevenly spread in time to fix {n} control points reliably; "
            "ask for fewer control points (0 chooses from the data).",
            "control_points",
        )
    basis = np.zeros((j, n))
    basis[np.arange(j)[:, None], rows] = values
    control, _, rank, _ = np.linalg.lstsq(basis, p, rcond=None)
    if rank < n:
        raise InvalidParameterError(
            f"The positions determine only {rank} of the {n} control points; ask for fewer control points "
            "(0 chooses from the data).",
            "control_points",
        )
    return np.asarray(control, dtype=np.float64)


class TimedPath(Protocol):
    """A path that carries its own timing: where the object is at each recorded time."""

    @property
    def path(self) -> Path: ...

    @property
    def time_range(self) -> tuple[float, float]: ...

    def parameter_of_time(self, t: ArrayLike) -> NDArray[np.float64]: ...

    def parameter_rate(self, t: ArrayLike) -> NDArray[np.float64]: ...


@dataclasses.dataclass(frozen=True, eq=False)
class FittedTiming(DistanceFunction):
    """The timing that a fitted path carries: at time ``t`` the object is at ``P(t)``.

    Normalised bake time ``t`` maps linearly onto the recording's time range; the
    distance is the arc length of the fitted path up to ``P(t)``.  Compared by
    identity (it belongs to one fitted path).
    """

    fit: TimedPath
    arclength: ArcLength
    name: ClassVar[str] = "fitted"
    description: ClassVar[str] = "The recorded timing of fitted positions"

    def parameters(self) -> dict[str, object]:
        return {}

    def text(self) -> str:
        return "fitted"

    def _time(self, t: ArrayLike) -> NDArray[np.float64]:
        t0, t1 = self.fit.time_range
        return t0 + as_time(t) * (t1 - t0)

    def value(self, t: ArrayLike) -> NDArray[np.float64]:
        return self.arclength.s_of_u(self.fit.parameter_of_time(self._time(t))) / self.arclength.length

    def derivative(self, t: ArrayLike) -> NDArray[np.float64]:
        t0, t1 = self.fit.time_range
        recorded = self._time(t)
        u = self.fit.parameter_of_time(recorded)
        return self.fit.path.speed(u) * self.fit.parameter_rate(recorded) * (t1 - t0) / self.arclength.length

    @property
    def may_reverse(self) -> bool:
        return False


def fit_summary(fit: PositionFit, unit: str = "") -> str:
    """One line for reports: size, order, residuals."""
    return (
        f"Fitted {len(fit.control)} control points (order {fit.order}) to {len(fit.residuals)} positions: "
        f"residual RMS {fit.rms:.4g}{unit}, max {fit.max_residual:.4g}{unit}."
    )
