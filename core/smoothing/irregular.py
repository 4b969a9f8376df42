"""Smoothing unevenly sampled points: a kernel over time or over distance, not over the index.

The lecture's rules and the convolutions of :mod:`.kernels` weigh neighbours by how many
samples away they are, which is right for even samples.  A track sampled every second
while moving and every minute while paused is not: there, the width of the filter is
stated in seconds (``over=time``) or in scene units along the path (``over=distance``)
and each point is smoothed from its neighbours within that width, however many there are.

Each smoothed point is a local linear fit (Cleveland 1979's locally weighted regression
of degree one, with the box, tent or Gaussian as the weight): the weighted least-squares
line through the neighbours, taken at the point.  A straight line sampled unevenly stays
where it is, and the ends are not pulled inwards (the ``extrapolate`` end rule of the
even case).  Vectorised: one pass over the neighbour offsets, ``O(n K)`` for ``K``
neighbours at most within the width.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..checks import all_finite, one_of, real_array, real_number, whole_number
from ..checks import points as checked_points
from ..errors import InvalidParameterError
from .kernels import FILTERS, GAUSSIAN_CUT

Array = NDArray[np.float64]
OVER = ("index", "time", "distance")
#: Most neighbour visits (points times neighbours within the width, times passes) one
#: smoothing may take: about a minute of work; a wider filter is refused by name.
MAX_WORK = 2**30


def _support(kind: str, width: float) -> float:
    """How far from a point its neighbours have any weight, in the coordinate's units."""
    return {"box": width / 2.0, "tent": width, "gaussian": GAUSSIAN_CUT * width}[kind]


def _weights(kind: str, u: Array) -> Array:
    """The kernel's weight at offsets ``u`` measured in widths."""
    u = np.abs(u)
    if kind == "box":
        return (u <= 0.5).astype(np.float64)
    if kind == "tent":
        return np.clip(1.0 - u, 0.0, None)
    return np.where(u <= GAUSSIAN_CUT, np.exp(-0.5 * u * u), 0.0)


def local_linear(points: Array, coordinate: Array, kind: str, width: float, passes: int = 1) -> Array:
    """Points (n, 3) smoothed over an increasing ``coordinate`` (n,) by a kernel of ``width``.

    Parameters
    ----------
    points : ndarray, shape (n, 3)
    coordinate : ndarray, shape (n,)
        Non-decreasing: times in seconds, or distance along the path.
    kind : {"box", "tent", "gaussian"}
        The weight: a box of full ``width``, a tent of radius ``width``, a Gaussian of
        standard deviation ``width`` (cut at 4 σ).
    width : float
        In the coordinate's units, positive.
    passes : int
        Times the smoothing is applied, at least 1.

    Returns
    -------
    ndarray, shape (n, 3)

    Raises
    ------
    PathError
        ``points`` not finite numbers of shape (n, 3), or none.
    InvalidParameterError
        A ``coordinate`` not finite, non-decreasing, one per point; an unknown
        ``kind``; a ``width`` not positive, or so wide that the work (points times
        neighbours times passes) passes :data:`MAX_WORK`; ``passes`` not a whole
        number >= 1.
    """
    p = checked_points(points, "points", 1)
    kind = one_of(kind, "kind", FILTERS)
    passes = whole_number(passes, "passes", 1)
    c = real_array(coordinate, "coordinate", finite=False)
    if c.shape != (len(p),) or not all_finite(c) or (np.diff(c) < 0).any():
        raise InvalidParameterError(
            "The coordinate to smooth over (`coordinate`, times or distances) must be finite and non-decreasing, one "
            "per point.",
            "coordinate",
        )
    if isinstance(width, (int, float, np.integer, np.floating)) and not isinstance(width, bool) and not width > 0:
        raise InvalidParameterError(f"`width` must be positive, got {width!r}.", "width")
    width = real_number(width, "width")
    reach = _support(kind, width)
    lo = np.searchsorted(c, c - reach, side="left")
    hi = np.searchsorted(c, c + reach, side="right")
    most = int((hi - lo).max())
    if most * len(c) * passes > MAX_WORK:
        raise InvalidParameterError(
            f"`width` {width:g} takes in up to {most} neighbours of each of {len(c)} points ({passes} pass(es)): more "
            f"than {MAX_WORK:g} visits; give a narrower width or smooth fewer points at a time.",
            "width",
        )
    return _local_linear(p, c, kind, width, passes, lo, hi, most)


def _local_linear(
    points: Array, c: Array, kind: str, width: float, passes: int, lo: NDArray[np.intp], hi: NDArray[np.intp], most: int
) -> Array:
    """:func:`local_linear` of checked arguments, with the neighbour ranges ``lo:hi``.

    Offsets are measured in widths (``d / width``): the fit is the same, and nothing
    overflows or underflows whatever the coordinate's units.
    """
    out = points
    for _ in range(passes):
        s0 = np.zeros(len(c))
        s1 = np.zeros(len(c))
        s2 = np.zeros(len(c))
        t0 = np.zeros_like(out)
        t1 = np.zeros_like(out)
        for j in range(most):
            idx = lo + j
            valid = idx < hi
            k = np.where(valid, idx, 0)
            d = np.where(valid, (c[k] - c) / width, 0.0)
            w = np.where(valid, _weights(kind, d), 0.0)
            s0 += w
            s1 += w * d
            s2 += w * d * d
            t0 += w[:, None] * out[k]
            t1 += (w * d)[:, None] * out[k]
        det = s0 * s2 - s1 * s1
        # The line's value at the point itself; where the neighbours do not span a line
        # (one point, or all at one coordinate) the weighted mean.
        line = det > 1e-12 * np.maximum(s0 * s2, 1e-300)
        safe = np.where(line, det, 1.0)
        fitted = (s2[:, None] * t0 - s1[:, None] * t1) / safe[:, None]
        out = np.where(line[:, None], fitted, t0 / s0[:, None])
    return out


def chord_coordinate(points: ArrayLike) -> Array:
    """Distance along the polyline through the points (n, 3), from the first: shape (n,).

    Raises
    ------
    PathError
        ``points`` not finite numbers of shape (n, 3), or none.
    """
    p = checked_points(points, "points", 1)
    d = np.diff(p, axis=0)
    return np.concatenate([[0.0], np.cumsum(np.sqrt(np.einsum("ij,ij->i", d, d)))])


def spacing_varies(coordinate: ArrayLike) -> tuple[float, float] | None:
    """(smallest, largest) typical step when the steps of ``coordinate`` (n,) vary enough
    that smoothing by index would weigh neighbours unevenly (the middle 90 % of steps
    differing by more than 3 times), else None.

    Raises
    ------
    InvalidParameterError
        ``coordinate`` not finite numbers of shape (n,).
    """
    steps = np.diff(real_array(coordinate, "coordinate", ndim=1, expected="(n,)"))
    steps = steps[steps > 0]
    if steps.size < 3:
        return None
    low, high = np.quantile(steps, [0.05, 0.95])
    return (float(low), float(high)) if high > 3.0 * low else None
