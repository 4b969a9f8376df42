"""Joins between chained segments: a bake that starts where an earlier one ends.

An object's bakes over different frame ranges are *segments* (``addon/bake/segments.py``),
each exact on its own path.  Where a segment starts on the frame after the previous
one's last frame ``E``, the two meet at a join, and position and velocity jump there
unless the later segment is blended into the earlier one.

Blending (``join = "blend"``) adds to the later segment's first ``N`` frames a cubic
Hermite correction, per channel::

    c(f) = H0(tau) * dp + H1(tau) * L * dv,    tau = (f - E) / L,   L = N + 1,
    H0(tau) = 1 - 3 tau^2 + 2 tau^3,   H1(tau) = tau - 2 tau^2 + tau^3,

where ``dp`` and ``dv`` are the differences, at ``E``, between the earlier segment's
value and rate (per frame) and the later segment's, extended back to ``E`` by the
quadratic through its first three samples.  ``c`` has value ``dp`` and slope ``dv`` at
``E`` and value and slope 0 at ``E + L``: the keys are then samples of one function
whose value and rate are continuous at the join, and the later segment is unchanged
-- exact on its own path -- from frame ``E + L = start + N`` on.  The correction is at
most ``|dp| + 4/27 * L * |dv|`` (``H0 <= 1``, ``H1 <= 4/27`` on ``[0, 1]``), and it adds
at most ``6 |dp| / L^2 + 4 |dv| / L`` to the acceleration per frame squared.

Rates are one-sided second-order differences of the samples (exact for quadratics);
the earlier segment's are taken from its keys as Blender stores them.  Rotations are
first made the same rotations nearest the earlier segment's end (a quaternion into its
hemisphere, Euler angles by whole turns, :func:`align_to`), and blended quaternions
are normalised again (which keeps value and rate at the join: the rate of a unit
quaternion is orthogonal to it).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..checks import real_array, whole_number
from ..errors import InvalidParameterError

#: The largest value of H1 on [0, 1] (at tau = 1/3): the rate term's share of the bound.
H1_MAX = 4.0 / 27.0

Columns = Sequence[int]


def _columns(columns: Columns | None, width: int, name: str, count: int | None = None) -> tuple[int, ...]:
    if columns is None:
        return ()
    out = tuple(whole_number(c, name, 0, width - 1) for c in columns)
    if count is not None and len(out) != count:
        raise InvalidParameterError(f"`{name}` must name {count} columns (w, x, y, z), got {len(out)}.", name)
    return out


def _values(values: ArrayLike, name: str, least: int = 1) -> NDArray[np.float64]:
    arr = real_array(values, name, (), "(F, C)", ndim=2)
    if arr.shape[0] < least:
        raise InvalidParameterError(f"`{name}` needs at least {least} rows (frames), got {arr.shape[0]}.", name)
    return arr


def align_to(
    end: ArrayLike, values: ArrayLike, quaternion: Columns | None = None, angles: Columns = ()
) -> NDArray[np.float64]:
    """The later segment's values as the same rotations, nearest the earlier segment's end.

    Parameters
    ----------
    end : array_like, shape (C,)
        The earlier segment's values at its last frame.
    values : array_like, shape (F, C)
        The later segment's values, one row per frame.
    quaternion : four column indices (w, x, y, z), optional
        Columns holding a quaternion: negated as a whole (the same rotations) when the
        first row points away from ``end``'s.
    angles : column indices
        Columns holding Euler angles (radians): each shifted by the whole turns that
        bring its first value nearest ``end``'s.

    Returns
    -------
    ndarray, shape (F, C)
        A copy; other columns unchanged.
    """
    arr = _values(values, "values")
    width = arr.shape[1]
    last = real_array(end, "end", (width,), f"({width},)", ndim=1)
    q = _columns(quaternion, width, "quaternion", 4)
    turns = _columns(angles, width, "angles")
    out = arr.copy()
    if q and float(np.dot(last[list(q)], out[0, list(q)])) < 0.0:
        out[:, list(q)] *= -1.0
    for c in turns:
        out[:, c] += 2.0 * math.pi * np.round((last[c] - out[0, c]) / (2.0 * math.pi))
    return out


def end_rate(last: ArrayLike) -> NDArray[np.float64]:
    """Rate per frame at the last of evenly spaced samples: ``(3 x[-1] - 4 x[-2] + x[-3]) / 2``
    (exact for quadratics), or ``x[-1] - x[-2]`` from two.

    Parameters
    ----------
    last : array_like, shape (K, C), K = 2 or 3
        Values at frames ``E - K + 1 ... E``.

    Returns
    -------
    ndarray, shape (C,)
    """
    x = _values(last, "last", 2)
    if x.shape[0] == 2:
        return x[1] - x[0]
    return (3.0 * x[-1] - 4.0 * x[-2] + x[-3]) / 2.0


def start_extension(first: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Value and rate one frame before the first of evenly spaced samples, by the
    quadratic through the first three (the line through two).

    Parameters
    ----------
    first : array_like, shape (K, C), K >= 2
        Values at frames ``S, S + 1, ...`` (only the first three are used).

    Returns
    -------
    value, rate : ndarray, shape (C,)
        At frame ``S - 1``: ``3 x0 - 3 x1 + x2`` and ``(-5 x0 + 8 x1 - 3 x2) / 2``.
    """
    x = _values(first, "first", 2)
    if x.shape[0] == 2:
        return 2.0 * x[0] - x[1], x[1] - x[0]
    x0, x1, x2 = x[0], x[1], x[2]
    return 3.0 * x0 - 3.0 * x1 + x2, (-5.0 * x0 + 8.0 * x1 - 3.0 * x2) / 2.0


def hermite_weights(tau: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """``H0(tau) = 1 - 3 tau^2 + 2 tau^3`` and ``H1(tau) = tau - 2 tau^2 + tau^3``, shape of ``tau``."""
    t = np.asarray(tau, dtype=np.float64)
    return 1.0 - 3.0 * t**2 + 2.0 * t**3, t - 2.0 * t**2 + t**3


@dataclasses.dataclass(frozen=True)
class BlendedJoin:
    """A later segment blended into the one before it.

    Attributes
    ----------
    values : ndarray, shape (F, C)
        The blended values: changed on the first ``frames`` rows only.
    frames : int
        Rows changed (``N``); the values are the segment's own from row ``N`` on.
    jump : ndarray, shape (C,)
        ``dp``: the earlier segment's end value minus the later one's extended to it.
    rate_jump : ndarray, shape (C,)
        ``dv``: the same for the rates, per frame.
    correction : ndarray, shape (F, C)
        What was added to each row (before quaternions were normalised).
    """

    values: NDArray[np.float64]
    frames: int
    jump: NDArray[np.float64]
    rate_jump: NDArray[np.float64]
    correction: NDArray[np.float64]

    def bound(self, columns: Columns) -> float:
        """The stated bound on the correction of these columns (a vector's length):
        ``|dp| + 4/27 * (N + 1) * |dv|``."""
        c = list(columns)
        return float(np.linalg.norm(self.jump[c]) + H1_MAX * (self.frames + 1) * np.linalg.norm(self.rate_jump[c]))

    def largest_shift(self, columns: Columns) -> float:
        """The largest correction of these columns taken together as a vector (a position's)."""
        c = list(columns)
        return float(np.linalg.norm(self.correction[:, c], axis=1).max(initial=0.0))


def blend_join(
    previous: ArrayLike, values: ArrayLike, frames: int, quaternion: Columns | None = None
) -> BlendedJoin:
    """Blend a segment's first ``frames`` frames into the end of the one before it.

    Parameters
    ----------
    previous : array_like, shape (K, C), K = 2 or 3
        The earlier segment's values at its last K frames, ``E - K + 1 ... E``.
    values : array_like, shape (F, C), F >= 2
        The later segment's values at frames ``E + 1 ... E + F``, already aligned
        (:func:`align_to`).
    frames : int
        Frames to blend, ``1 <= frames <= F - 1`` (the last frame stays exact).
    quaternion : four column indices, optional
        Columns of a quaternion, normalised again in the blended rows.

    Returns
    -------
    BlendedJoin
    """
    prev = _values(previous, "previous", 2)
    if prev.shape[0] > 3:
        prev = prev[-3:]
    arr = _values(values, "values", 2)
    if prev.shape[1] != arr.shape[1]:
        raise InvalidParameterError(
            f"`previous` has {prev.shape[1]} channels and `values` {arr.shape[1]}; they must be the same channels.",
            "previous",
        )
    n = whole_number(frames, "frames", 1, arr.shape[0] - 1)
    q = _columns(quaternion, arr.shape[1], "quaternion", 4)
    start_value, start_rate = start_extension(arr)
    dp = prev[-1] - start_value
    dv = end_rate(prev) - start_rate
    length = n + 1
    tau = np.arange(1, arr.shape[0] + 1, dtype=np.float64) / length
    h0, h1 = hermite_weights(np.minimum(tau, 1.0))
    correction = h0[:, None] * dp + h1[:, None] * (length * dv)
    correction[n:] = 0.0  # exactly the segment's own values from row N on
    out = arr + correction
    if q:
        cols = list(q)
        block = out[:n, cols]
        out[:n, cols] = block / np.linalg.norm(block, axis=1, keepdims=True)
    return BlendedJoin(out, n, dp, dv, correction)
