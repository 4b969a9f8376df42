"""The lecture's neighbour rules: ¼·½·¼ averaging and the cubic rule with its end rules.

Both act on a sequence of points in index order, one pass at a time (a pass reads
the old points only, so the result does not depend on the order of the loop).

Linear rule (each inner point moves halfway to the midpoint of its neighbours)::

    p'_i = ½ (p_i + (p_{i-1} + p_{i+1}) / 2) = ¼ p_{i-1} + ½ p_i + ¼ p_{i+1}

Cubic rule: the cubic ``P`` with ``P(0) = p_{i-2}``, ``P(¼) = p_{i-1}``,
``P(¾) = p_{i+1}``, ``P(1) = p_{i+2}`` (the lecture misprints the first index), then
``p'_i = ½ (P(½) + p_i)``.  Lagrange's formula at ``½`` gives
``P(½) = (-p_{i-2} + 4 p_{i-1} + 4 p_{i+1} - p_{i+2}) / 6``, so the weights of
``p_{i-2} .. p_{i+2}`` are ``(-1, 4, 6, 4, -1) / 12``.  The five points sit at equal
steps of ¼, so data that is a cubic in the index is left exactly where it is.

Near the ends the parabola ``P(0) = p_0``, ``P(⅔) = p_2``, ``P(1) = p_3`` gives
``p'_1 = ½ (P(⅓) + p_1)`` with ``P(⅓) = p_0/3 + p_2 - p_3/3`` (exact for quadratic
data).  The first point stays (``keep``), or is extrapolated by the parabola through
the next three points, ``p'_0 = p_3 + 3 (p_1 - p_2)`` (``extrapolate``, as the lecture
writes it), or through the next three *smoothed* points,
``p'_0 = p'_3 + 3 (p'_1 - p'_2)`` (``follow``): the formula triples the noise of the
points it uses, so following the smoothed ones keeps it out of the end.  The last
points mirror the first.
A closed path has no ends: every point uses its wrapped neighbours.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..checks import flag, one_of
from ..checks import points as checked_points
from ..errors import PathError

AVERAGE_WEIGHTS = np.array([1.0, 2.0, 1.0]) / 4.0
"""Weights of ``p_{i-1}, p_i, p_{i+1}`` in the linear rule."""

CUBIC_WEIGHTS = np.array([-1.0, 4.0, 6.0, 4.0, -1.0]) / 12.0
"""Weights of ``p_{i-2} .. p_{i+2}`` in the cubic rule."""

END_WEIGHTS = np.array([1.0 / 6.0, 0.5, 0.5, -1.0 / 6.0])
"""Weights of ``p_0 .. p_3`` in the cubic rule's end rule for ``p'_1``."""

CUBIC_ENDS = ("keep", "extrapolate", "follow")


def _enough(points: ArrayLike, minimum: int, rule: str) -> NDArray[np.float64]:
    p = checked_points(points, "points")
    if len(p) < minimum:
        raise PathError(f"The {rule} rule needs at least {minimum} points, got {len(p)} in `points`.", "points")
    return p


def average_pass(points: ArrayLike, closed: bool) -> NDArray[np.float64]:
    """One pass of the ¼·½·¼ rule.

    Parameters
    ----------
    points : array_like, shape (n, 3)
        ``n >= 3``, finite.
    closed : bool
        Wrap around (a loop); otherwise the two end points stay.

    Returns
    -------
    ndarray, shape (n, 3)

    Raises
    ------
    PathError
        ``points`` not finite numbers of shape (n, 3), or fewer than 3.
    InvalidParameterError
        ``closed`` not a bool.
    """
    return _average_pass(_enough(points, 3, "averaging"), flag(closed, "closed"))


def _average_pass(points: NDArray[np.float64], closed: bool) -> NDArray[np.float64]:
    """:func:`average_pass` of checked points."""
    if closed:
        return 0.5 * points + 0.25 * (np.roll(points, 1, axis=0) + np.roll(points, -1, axis=0))
    out = np.empty_like(points)
    inner = out[1:-1]
    # In place, a pass over memory per step: this rule is limited by memory, not arithmetic.
    np.add(points[:-2], points[2:], out=inner)
    inner += points[1:-1]
    inner += points[1:-1]
    inner *= 0.25
    out[0], out[-1] = points[0], points[-1]
    return out


def cubic_pass(points: ArrayLike, closed: bool, ends: str = "keep") -> NDArray[np.float64]:
    """One pass of the cubic neighbour rule with the lecture's end rules.

    Parameters
    ----------
    points : array_like, shape (n, 3)
        ``n >= 5``, finite.
    closed : bool
        Wrap around; ``ends`` is then unused.
    ends : {"keep", "extrapolate", "follow"}
        The first and last points stay, are extrapolated from the raw points, or from
        the smoothed ones (see the module).

    Returns
    -------
    ndarray, shape (n, 3)

    Raises
    ------
    PathError
        ``points`` not finite numbers of shape (n, 3), or fewer than 5.
    InvalidParameterError
        ``closed`` not a bool, ``ends`` not one of the three.
    """
    ends = one_of(ends, "ends", CUBIC_ENDS)
    return _cubic_pass(_enough(points, 5, "cubic"), flag(closed, "closed"), ends)


def _cubic_pass(points: NDArray[np.float64], closed: bool, ends: str) -> NDArray[np.float64]:
    """:func:`cubic_pass` of checked arguments."""
    w = CUBIC_WEIGHTS
    if closed:
        return sum(w[k] * np.roll(points, 2 - k, axis=0) for k in range(5))
    p = points
    out = np.empty_like(p)
    inner = out[2:-2]
    # (4 (p_{i-1} + p_{i+1}) + 6 p_i - p_{i-2} - p_{i+2}) / 12, in place.
    np.add(p[1:-3], p[3:-1], out=inner)
    inner *= 4.0 / 6.0
    inner += p[2:-2]
    inner *= 6.0
    inner -= p[:-4]
    inner -= p[4:]
    inner /= 12.0
    out[[0, -1]] = p[[0, -1]]
    e = END_WEIGHTS
    out[1] = e[0] * p[0] + e[1] * p[1] + e[2] * p[2] + e[3] * p[3]
    out[-2] = e[0] * p[-1] + e[1] * p[-2] + e[2] * p[-3] + e[3] * p[-4]
    if ends == "extrapolate":
        out[0] = p[3] + 3.0 * (p[1] - p[2])
        out[-1] = p[-4] + 3.0 * (p[-2] - p[-3])
    elif ends == "follow":
        out[0] = out[3] + 3.0 * (out[1] - out[2])
        out[-1] = out[-4] + 3.0 * (out[-2] - out[-3])
    return out
