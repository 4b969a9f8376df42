"""Walking straight across one triangle: where a ray from a point inside it leaves it.

The greedy walk and steepest descent cross the mesh face by face, each time in a
direction chosen for that face; the ``uv`` method crosses a UV layout the same way in
two dimensions.  Points are kept as barycentric weights of the face's corners, so a
point where the walk leaves a face lies on that face's edge exactly (one weight is
zero), and the walk's every point is on the surface.
"""

from __future__ import annotations

import dataclasses

import numpy as np
from numpy.typing import NDArray

Array = NDArray[np.float64]

#: A barycentric weight this small is zero: the point is on the opposite edge.
ON_EDGE = 1e-12


@dataclasses.dataclass(frozen=True)
class Exit:
    """Where a ray leaves a triangle.

    Attributes
    ----------
    weights : ndarray, shape (3,)
        Barycentric weights of the exit point (the leaving corners' weights are 0).
    distance : float
        Ray parameter s of the exit (the point is ``p + s d``), in units of ``d``.
    corners : tuple of int
        Local corners (0, 1, 2) whose weight becomes 0: one for an edge (the edge is
        opposite that corner), two for a vertex (the remaining corner).
    """

    weights: Array
    distance: float
    corners: tuple[int, ...]


def weight_rate(corners: Array, direction: Array) -> Array | None:
    """How the barycentric weights change per unit of ``direction`` (D,) inside the
    triangle ``corners`` (3, D): shape (3,), summing to 0; None for a degenerate
    triangle or a direction out of its plane by more than rounding."""
    e1, e2 = corners[1] - corners[0], corners[2] - corners[0]
    g = np.array([[e1 @ e1, e1 @ e2], [e1 @ e2, e2 @ e2]])
    det = g[0, 0] * g[1, 1] - g[0, 1] ** 2
    if det <= 1e-300:
        return None
    rhs = np.array([e1 @ direction, e2 @ direction])
    b1 = (g[1, 1] * rhs[0] - g[0, 1] * rhs[1]) / det
    b2 = (g[0, 0] * rhs[1] - g[0, 1] * rhs[0]) / det
    return np.array([-b1 - b2, b1, b2])


def leave(corners: Array, weights: Array, direction: Array) -> Exit | None:
    """Where the ray from the point ``weights`` (3,) of the triangle ``corners`` (3, D)
    in ``direction`` (D,) leaves it; None when the direction does not enter the
    triangle from there (it points out across an edge the point is on)."""
    rate = weight_rate(corners, direction)
    if rate is None:
        return None
    w = np.where(weights < ON_EDGE, 0.0, weights)
    scale = float(np.abs(rate).max())
    if scale == 0.0:
        return None
    # A corner whose weight is already 0 and falls: the ray leaves at once.
    falling = rate < -1e-12 * scale
    if (falling & (w == 0.0)).any():
        return None
    if not falling.any():
        return None
    s = np.full(3, np.inf)
    s[falling] = w[falling] / -rate[falling]
    distance = float(s.min())
    hits = tuple(int(i) for i in np.flatnonzero(s <= distance * (1.0 + 1e-9) + 1e-300))
    out = np.clip(w + distance * rate, 0.0, None)
    out[list(hits)] = 0.0
    total = out.sum()
    return Exit(out / total if total > 0 else out, distance, hits)


__all__ = ["ON_EDGE", "Exit", "leave", "weight_rate"]
