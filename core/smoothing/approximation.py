"""B-spline approximation: a smooth curve near the points, not through them.

The points ``p_i`` get parameters ``x_i`` -- their cumulative chord length, or
given times -- and the B-spline ``P(x) = Σ B_l N_l(x)`` with ``m`` control points
that minimises ``Σ |P(x_i) - p_i|²`` is found from the banded normal equations by
Cholesky factorisation (never an explicit inverse).  An open path gets clamped
uniform knots over the parameter range, so the curve starts and ends near the first
and last points; a closed path gets a periodic spline (uniform knots, the basis
wrapped around), so the curve closes smoothly.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..checks import flag, real_array, whole_number
from ..checks import points as checked_points
from ..errors import InvalidParameterError
from ..paths.nurbs import BSplinePath
from ..tracks.fitting import basis_matrix_rows, clamped_knots


def chord_parameters(points: ArrayLike, closed: bool) -> NDArray[np.float64]:
    """Cumulative chord length at each point of ``points`` (n, 3), shape (n,) (``n + 1``
    when closed: the last entry is the whole loop, back at the first point).

    Raises
    ------
    PathError
        ``points`` not finite numbers of shape (n, 3), or none.
    InvalidParameterError
        ``closed`` not a bool.
    """
    return _chords(checked_points(points, "points", 1), flag(closed, "closed"))


def _chords(points: NDArray[np.float64], closed: bool) -> NDArray[np.float64]:
    q = np.concatenate([points, points[:1]]) if closed else points
    d = np.diff(q, axis=0)
    return np.concatenate([[0.0], np.cumsum(np.sqrt(np.einsum("ij,ij->i", d, d)))])


def _solve(n: int, rows: NDArray[np.intp], values: NDArray[np.float64], points: NDArray[np.float64], where: str) -> NDArray[np.float64]:
    """Least-squares control points from the basis rows (indices ``rows``, shape (j, k))."""
    k = rows.shape[1]
    pair = (np.repeat(rows, k, axis=1) * n + np.tile(rows, (1, k))).ravel()
    ntn = np.bincount(pair, weights=(values[:, :, None] * values[:, None, :]).ravel(), minlength=n * n).reshape(n, n)
    ntp = np.stack(
        [np.bincount(rows.ravel(), weights=(values * points[:, d : d + 1]).ravel(), minlength=n) for d in range(3)],
        axis=1,
    )
    try:
        chol = np.linalg.cholesky(ntn)
    except np.linalg.LinAlgError:
        raise InvalidParameterError(
            f"Too few points {where} to fix {n} control points there (a gap in the data); ask for fewer `points`.",
            "points",
        ) from None
    return np.linalg.solve(chol.T, np.linalg.solve(chol, ntp))


def approximate(
    points: ArrayLike, control_points: int, degree: int, closed: bool, params: ArrayLike | None = None
) -> tuple[BSplinePath, NDArray[np.float64]]:
    """The least-squares B-spline of a degree and size near the points.

    Parameters
    ----------
    points : array_like, shape (n, 3)
    control_points : int
        ``m``; ``degree + 1 <= m <= n``.
    degree : int
        At least 1.
    closed : bool
    params : array_like, shape (n,), optional
        Finite, non-decreasing parameters (times), for an open path; by default the
        chord lengths.

    Returns
    -------
    path : BSplinePath
        Open: clamped, drawn over the parameter range.  Closed: periodic.
    fitted : ndarray, shape (n, 3)
        ``P(x_i)``, the smoothed position of each point.

    Raises
    ------
    PathError
        ``points`` not finite numbers of shape (n, 3).
    InvalidParameterError
        ``control_points`` or ``degree`` out of range, ``params`` not as above, the
        points all at one place (or times all equal), too few points in part of the
        path to fix its control points.
    """
    points = checked_points(points, "points", 1)
    closed = flag(closed, "closed")
    degree = whole_number(degree, "degree", 1)
    control_points = whole_number(control_points, "control_points", degree + 1)
    if control_points > len(points):
        raise InvalidParameterError(
            f"`control_points` ({control_points}) must be at most the number of points ({len(points)}).", "control_points"
        )
    if params is not None:
        params = real_array(params, "params")
        if params.shape != (len(points),) or (np.diff(params) < 0).any() or closed:
            raise InvalidParameterError(
                f"`params` must be {len(points)} non-decreasing numbers, one per point, for an open path.", "params"
            )
    k = degree + 1
    m = control_points
    if params is None:
        x = _chords(points, closed)
        span = float(x[-1])
        x = x[:-1] if closed else x
    else:
        x = params
        span = float(x[-1] - x[0])
    if not span > 0.0:
        if params is not None:
            raise InvalidParameterError("The times do not advance: every point has the same time (`times`).", "times")
        raise InvalidParameterError(
            "All the points are at the same place: there is no path to approximate (`points`).", "points"
        )
    if closed:
        # Uniform knots 0 .. m + 2 degree; the loop's parameter maps onto [degree, degree + m).
        knots = np.arange(m + 2 * degree + 1, dtype=np.float64)
        xs = degree + (x - x[0]) / span * m
        first, values = basis_matrix_rows(knots, k, xs)
        rows = (first[:, None] + np.arange(k)) % m
        control = _solve(m, rows, values, points, "along the loop")
        path = BSplinePath(control, knots, degree, cyclic=True)
    else:
        knots = clamped_knots(float(x[0]), float(x[-1]), m, k)
        first, values = basis_matrix_rows(knots, k, x)
        rows = first[:, None] + np.arange(k)
        control = _solve(m, rows, values, points, "in part of the path")
        path = BSplinePath(control, knots, degree)
    fitted = np.einsum("ij,ijd->id", values, control[rows])
    return path, fitted
