"""Obstacle shapes in 3D and their footprints on the ground plane.

A mover of radius ``r`` keeps a clearance ``c`` from an obstacle ``O`` when its centre
stays out of the *grown* obstacle ``O ⊕ ball(c + r)`` (the Minkowski sum with a ball of
radius ``g = c + r``, the growth).  A grown sphere is a sphere of radius ``R + g``; a
grown box is a *rounded box* (its faces pushed out by ``g``, its edges rounded into
quarter cylinders and its corners into eighths of spheres).

On the ground (the horizontal plane ``z = z0`` through the start) each grown obstacle
acts through its cross-section with that plane, a :class:`Footprint`: a convex polygon
``Q`` (one vertex for a sphere) rounded by a radius ``rho`` -- the set of plane points
within ``rho`` of ``Q``.  Its boundary is ``Q``'s edges pushed out by ``rho`` joined by
circular arcs around the corners.

- sphere: exact, a disc of radius ``sqrt((R + g)^2 - h^2)`` at the centre's shadow
  (``h`` the centre's height above the plane), or nothing when ``h >= R + g``;
- box: ``Q`` is the shadow on the plane of the part of the box within ``g`` of it
  (the box cut by the slab ``|z - z0| <= g``), rounded by ``rho = g``.  This contains
  the exact cross-section (every plane point within ``g`` of the box is within ``g`` of
  that shadow), so it is **conservative**; it *is* the exact cross-section when the box
  has a vertical axis and the plane passes through its height (a pillar, a crate on the
  ground), the common case.  A tilted box gets a slightly larger footprint.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from ..checks import real_array
from .errors import ObstacleError

Array = NDArray[np.float64]


def _vector(value: object, name: str, size: int) -> Array:
    a = real_array(value, name, error=ObstacleError)
    if a.shape != (size,):
        raise ObstacleError(f"`{name}` must have shape ({size},), got {a.shape}.", name)
    return a


@dataclass(frozen=True)
class Sphere:
    """A ball obstacle.

    Parameters
    ----------
    centre : array_like, shape (3,)
    radius : float
        Non-negative (0 is a point obstacle).
    name : str
        Shown in messages (an object's name); empty for "obstacle <index>".
    """

    centre: Array
    radius: float
    name: str = ""

    def __post_init__(self) -> None:
        object.__setattr__(self, "centre", _vector(self.centre, "centre", 3))
        r = float(real_array(self.radius, "radius", error=ObstacleError))
        if r < 0:
            raise ObstacleError(f"`radius` of a sphere must be >= 0, got {r}.", "radius")
        object.__setattr__(self, "radius", r)

    def distance(self, points: Array) -> Array:
        """Distance from each point to the ball (0 inside).  ``points`` (..., 3) -> (...)."""
        return np.maximum(np.linalg.norm(points - self.centre, axis=-1) - self.radius, 0.0)

    def footprint(self, z0: float, growth: float) -> Footprint | None:
        """The grown sphere's cut by the plane ``z = z0`` (exact), or None if it misses."""
        h = self.centre[2] - z0
        big = self.radius + growth
        if abs(h) >= big:
            return None
        rho = float(np.sqrt((big - h) * (big + h)))
        return Footprint(self.centre[None, :2].copy(), rho)


@dataclass(frozen=True)
class Box:
    """An oriented box obstacle.

    Parameters
    ----------
    centre : array_like, shape (3,)
    axes : array_like, shape (3, 3)
        The box's unit axes as **rows** (orthonormal; they are re-orthonormalised).
    half_sizes : array_like, shape (3,)
        Half the box's extent along each axis, >= 0.
    name : str
        Shown in messages.
    """

    centre: Array
    axes: Array
    half_sizes: Array
    name: str = ""

    def __post_init__(self) -> None:
        object.__setattr__(self, "centre", _vector(self.centre, "centre", 3))
        axes = real_array(self.axes, "axes", error=ObstacleError)
        if axes.shape != (3, 3):
            raise ObstacleError(f"`axes` must have shape (3, 3), got {axes.shape}.", "axes")
        u, s, vt = np.linalg.svd(axes)
        if s[-1] < 1e-9 * max(s[0], 1e-300):
            raise ObstacleError("`axes` of a box are degenerate (not three independent directions).", "axes")
        object.__setattr__(self, "axes", u @ vt)  # the nearest orthonormal frame
        half = _vector(self.half_sizes, "half_sizes", 3)
        if (half < 0).any():
            raise ObstacleError(f"`half_sizes` of a box must be >= 0, got {half.tolist()}.", "half_sizes")
        object.__setattr__(self, "half_sizes", half)

    @classmethod
    def aligned(cls, lower: object, upper: object, name: str = "") -> Box:
        """An axis-aligned box between two corners, shape (3,) each."""
        lo, hi = _vector(lower, "lower", 3), _vector(upper, "upper", 3)
        return cls((lo + hi) / 2, np.eye(3), np.abs(hi - lo) / 2, name)

    def corners(self) -> Array:
        """The 8 corners, shape (8, 3)."""
        signs = np.array([[i, j, k] for i in (-1, 1) for j in (-1, 1) for k in (-1, 1)], float)
        return self.centre + (signs * self.half_sizes) @ self.axes

    def distance(self, points: Array) -> Array:
        """Distance from each point to the box (0 inside).  ``points`` (..., 3) -> (...)."""
        local = (points - self.centre) @ self.axes.T
        outside = np.maximum(np.abs(local) - self.half_sizes, 0.0)
        return np.linalg.norm(outside, axis=-1)

    def footprint(self, z0: float, growth: float) -> Footprint | None:
        """A conservative (exact for upright boxes) footprint on ``z = z0``, or None."""
        pts = _slab_section(self, z0 - growth, z0 + growth)
        if pts is None:
            return None
        return Footprint(convex_hull(pts[:, :2]), growth)


Obstacle = Sphere | Box


def _slab_section(box: Box, lo: float, hi: float) -> Array | None:
    """Vertices of ``box ∩ {lo <= z <= hi}``, shape (k, 3), or None when empty.

    The vertices of a convex polytope cut by two planes are its own vertices inside the
    slab and the points where its edges cross the slab's planes.
    """
    c = box.corners()
    z = c[:, 2]
    inside = c[(z >= lo) & (z <= hi)]
    edges = [(a, b) for a in range(8) for b in range(a + 1, 8) if bin(a ^ b).count("1") == 1]
    cut = [inside]
    for plane in (lo, hi):
        for a, b in edges:
            za, zb = z[a], z[b]
            if (za - plane) * (zb - plane) < 0:
                t = (plane - za) / (zb - za)
                cut.append((c[a] + t * (c[b] - c[a]))[None])
    pts = np.concatenate(cut)
    return pts if len(pts) else None


def convex_hull(points: Array) -> Array:
    """The convex hull of 2D points, counter-clockwise, shape (k, 2), k >= 1.

    Andrew's monotone chain; duplicate and collinear points are dropped (a set that is a
    point or a segment gives 1 or 2 vertices).
    """
    p = np.unique(np.round(points, 12), axis=0)
    if len(p) <= 2:
        return p.astype(float)
    order = np.lexsort((p[:, 1], p[:, 0]))
    p = p[order]

    def half(seq: Array) -> list[Array]:
        out: list[Array] = []
        for q in seq:
            while len(out) >= 2 and _cross(out[-1] - out[-2], q - out[-2]) <= 0:
                out.pop()
            out.append(q)
        return out

    lower, upper = half(p), half(p[::-1])
    return np.array(lower[:-1] + upper[:-1], float)


def _cross(a: Array, b: Array) -> float:
    return float(a[0] * b[1] - a[1] * b[0])


@dataclass(frozen=True)
class Footprint:
    """A rounded convex polygon on the ground plane.

    Parameters
    ----------
    vertices : ndarray, shape (k, 2)
        A convex polygon counter-clockwise (k = 1: a disc; k = 2: a rounded segment).
    rho : float
        The rounding radius, >= 0.  The footprint is every point within ``rho`` of the
        polygon.
    """

    vertices: Array
    rho: float
    source: int = field(default=-1, compare=False)

    def signed_distance(self, points: Array) -> Array:
        """Distance from each point to the footprint, negative inside.  (..., 2) -> (...).

        Exact outside; inside, the depth below the rounded boundary where the point is
        within ``rho`` of the polygon's boundary, and ``-rho`` deeper in.
        """
        return polygon_distance(points, self.vertices) - self.rho


def polygon_distance(points: Array, vertices: Array) -> Array:
    """Distance from points to a convex polygon (0 inside).  (..., 2), (k, 2) -> (...)."""
    p = np.asarray(points, float)
    v = vertices
    if len(v) == 1:
        return np.linalg.norm(p - v[0], axis=-1)
    a, b = v, np.roll(v, -1, axis=0)
    if len(v) == 2:
        a, b = v[:1], v[1:]
    ab = b - a
    ap = p[..., None, :] - a
    t = np.clip(np.einsum("...kj,kj->...k", ap, ab) / np.einsum("kj,kj->k", ab, ab), 0.0, 1.0)
    d = np.linalg.norm(ap - t[..., None] * ab, axis=-1).min(axis=-1)
    if len(v) >= 3:
        inside = (ab[:, 0] * ap[..., 1] - ab[:, 1] * ap[..., 0] >= 0).all(axis=-1)
        d = np.where(inside, 0.0, d)
    return d
