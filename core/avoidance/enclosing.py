"""The smallest sphere enclosing points, and the tighter of sphere and box.

:func:`enclosing_sphere` follows Gärtner's pivoting idea: keep a support set of at most
four points whose smallest ball is exact (solved by trying their subsets), and add the
point farthest from the current centre until every point is inside.  Each step is one
vectorised distance pass, so a mesh of 10^5 vertices takes a few passes of numpy, not a
Python loop over its vertices.  The returned radius is the largest distance from the
returned centre, so the sphere encloses every point whatever the rounding.
"""

from __future__ import annotations

from itertools import combinations

import numpy as np
from numpy.typing import NDArray

from ..checks import real_array
from .errors import ObstacleError

Array = NDArray[np.float64]

#: Pivot steps at most (the radius grows at every step; in practice a few dozen).
MAX_STEPS = 500


def _ball_through(points: Array) -> tuple[Array, float] | None:
    """The ball with ``points`` (k, 3), k <= 4, on its boundary and its centre in their
    affine hull; None when they are degenerate (collinear triples and the like)."""
    p0 = points[0]
    if len(points) == 1:
        return p0.copy(), 0.0
    a = points[1:] - p0
    gram = 2.0 * a @ a.T
    rhs = np.einsum("ij,ij->i", a, a)
    try:
        lam = np.linalg.solve(gram, rhs)
    except np.linalg.LinAlgError:
        return None
    if not np.isfinite(lam).all():
        return None
    centre = p0 + lam @ a
    return centre, float(np.linalg.norm(points - centre, axis=1).max())


def _small_ball(points: Array) -> tuple[Array, Array, float]:
    """The smallest ball of at most 5 points: (support, centre, radius), by trying the
    subsets (smallest radius among the balls through a subset that hold all points)."""
    best: tuple[Array, Array, float] | None = None
    scale = float(np.abs(points).max()) + 1.0
    for k in range(1, min(len(points), 4) + 1):
        for idx in combinations(range(len(points)), k):
            ball = _ball_through(points[list(idx)])
            if ball is None:
                continue
            centre, r = ball
            if best is not None and r >= best[2]:
                continue
            if (np.linalg.norm(points - centre, axis=1) <= r * (1 + 1e-12) + 1e-12 * scale).all():
                best = (points[list(idx)], centre, r)
    assert best is not None, "a single point is always a ball"
    return best


def enclosing_sphere(points: object, name: str = "points") -> tuple[Array, float]:
    """The smallest sphere around ``points`` (n, 3): ``(centre (3,), radius)``.

    Raises
    ------
    ObstacleError
        No points, or points that are not finite numbers of shape (n, 3).
    """
    pts = real_array(points, name, error=ObstacleError)
    if pts.ndim != 2 or pts.shape[1] != 3 or len(pts) == 0:
        raise ObstacleError(f"`{name}` must be at least one point (n, 3), got shape {pts.shape}.", name)
    support = pts[:1]
    centre, radius = pts[0].copy(), 0.0
    for _ in range(MAX_STEPS):
        d = np.linalg.norm(pts - centre, axis=1)
        far = int(np.argmax(d))
        if d[far] <= radius * (1 + 1e-10) + 1e-12:
            break
        support, centre, radius = _small_ball(np.vstack([support, pts[far]]))
    return centre, float(np.linalg.norm(pts - centre, axis=1).max())


def oriented_box(points: object, frame: object, name: str = "points") -> tuple[Array, Array, Array]:
    """The box around ``points`` (n, 3) along the rows of ``frame`` (3, 3), made
    orthonormal (the nearest rotation): ``(centre (3,), axes (3, 3) rows, half_sizes (3,))``."""
    pts = real_array(points, name, error=ObstacleError)
    if pts.ndim != 2 or pts.shape[1] != 3 or len(pts) == 0:
        raise ObstacleError(f"`{name}` must be at least one point (n, 3), got shape {pts.shape}.", name)
    u, _, vt = np.linalg.svd(real_array(frame, "frame", error=ObstacleError))
    axes = u @ vt
    local = pts @ axes.T
    lo, hi = local.min(axis=0), local.max(axis=0)
    return ((lo + hi) / 2) @ axes, axes, (hi - lo) / 2


__all__ = ["enclosing_sphere", "oriented_box"]
