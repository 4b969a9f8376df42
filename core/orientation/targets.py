"""Centres of interest for cameras: points ahead on the path, points on other curves.

Lecture 3.2: the centre of interest (COI) may be a point on the path ahead,
``P(s + Δs)``, continuing along the end tangent past the end; averaging several such
points steadies a shaking camera (too few or too close keeps the shake, too many
makes the camera static); or the COI may travel a curve of its own, ``C(s)``.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from ..arclength import ArcLength
from .tangents import path_tangents

Array = NDArray[np.float64]


def points_along(table: ArcLength, s: Array) -> Array:
    """Points at arc lengths ``s`` (..., any real) on a path, shape (..., 3).

    On a closed path ``s`` wraps around.  On an open one, beyond the ends the path is
    continued along its end tangents: ``P(L) + (s - L) T(L)`` and ``P(0) + s T(0)``.
    """
    length = table.length
    path = table.path
    flat = np.asarray(s, dtype=np.float64).ravel()
    if path.cyclic:
        inside = np.mod(flat, length)
        return path.evaluate(table.u_of_s(inside)).reshape(np.shape(s) + (3,))
    inside = np.clip(flat, 0.0, length)
    out = path.evaluate(table.u_of_s(inside))
    over, under = flat > length, flat < 0
    if over.any() or under.any():
        ends_u = np.array([0.0, float(path.n_segments)])
        ends_t, _ = path_tangents(path, ends_u, length)
        out[over] += (flat[over] - length)[:, None] * ends_t[1]
        out[under] += flat[under][:, None] * ends_t[0]
    return out.reshape(np.shape(s) + (3,))


def look_ahead_points(table: ArcLength, s: Array, ahead: float, points: int, spacing: float) -> Array:
    """The average of ``points`` path points ``ahead + k·spacing`` beyond each ``s``, (F, 3)."""
    offsets = ahead + spacing * np.arange(points)
    return points_along(table, s[:, None] + offsets[None, :]).mean(axis=1)


def points_at_fraction(table: ArcLength, fraction: Array) -> Array:
    """Points at fractions (F,) in [0, 1] of a path's length, shape (F, 3): ``C(s)``."""
    return table.path.evaluate(table.u_of_s(np.clip(fraction, 0.0, 1.0) * table.length))
