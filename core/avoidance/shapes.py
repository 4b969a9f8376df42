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
  ground), the common case.  A tilted box gets a slightly larger footprint;
- hull (:class:`Hull`, the convex hull of a mesh's vertices): the same construction -- the
  2D convex hull of the shadow of the hull's part inside the slab, rounded by ``g`` --
  conservative, and exact for an upright prism (any convex polygon extruded vertically)
  cut within its height.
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


class Hull:
    """A convex polytope obstacle: the convex hull of points (a mesh's vertices).

    Parameters
    ----------
    points : array_like, shape (n, 3), n >= 1
        The points; only the hull's vertices are kept (:func:`convex_hull_3d`).
    name : str
        Shown in messages.

    Attributes
    ----------
    vertices : ndarray, shape (k, 3)
        The hull's vertices.
    triangles : ndarray of int, shape (t, 3)
        Its boundary as triangles (outward, counter-clockwise) into ``vertices``; for a
        flat, straight or single-point set, the fan of its polygon (or degenerate
        triangles) and ``solid`` False.
    """

    def __init__(self, points: object, name: str = "") -> None:
        p = real_array(points, "points", error=ObstacleError)
        if p.ndim != 2 or p.shape[1] != 3 or len(p) == 0:
            raise ObstacleError(f"`points` of a hull must have shape (n, 3), n >= 1, got {p.shape}.", "points")
        self.name = name
        self.vertices, self.triangles, self.solid = convex_hull_3d(p)
        a, b, c = (self.vertices[self.triangles[:, i]] for i in range(3))
        n = np.cross(b - a, c - a)
        norm = np.linalg.norm(n, axis=1)
        self._normals = n / np.where(norm > 0, norm, 1.0)[:, None]
        self._offsets = np.einsum("ij,ij->i", self._normals, a)

    def __repr__(self) -> str:
        return f"Hull({len(self.vertices)} vertices, {len(self.triangles)} triangles, name={self.name!r})"

    @property
    def centre(self) -> Array:
        """The vertices' mean, shape (3,) (inside the hull)."""
        return np.asarray(self.vertices.mean(axis=0))

    def distance(self, points: Array) -> Array:
        """**Exact** distance from each point to the hull (0 inside).  (..., 3) -> (...).

        Inside a solid hull (every face plane's signed distance <= 0) 0.  Outside, the
        smallest exact distance to the boundary triangles that can hold the nearest
        point: those whose plane the point is on the outer side of (the nearest point's
        faces all are), and whose plane is nearer than the nearest vertex (a plane's
        distance is a lower bound of its triangle's).
        """
        from .via import point_triangle_pairs  # one exact point-triangle distance for the package

        p = np.asarray(points, float)
        flat = p.reshape(-1, 3)
        out = np.zeros(len(flat))
        tri = self.triangles
        step = max(1, 400_000 // max(len(tri), len(self.vertices), 1))
        for s0 in range(0, len(flat), step):
            q = flat[s0:s0 + step]
            side = q @ self._normals.T - self._offsets  # (n, t)
            nearest_vertex = np.linalg.norm(q[:, None] - self.vertices[None], axis=-1).min(axis=1)
            if self.solid:
                outside = np.flatnonzero(side.max(axis=1) > 0)
                cand = (side[outside] >= -1e-12 * (1 + np.abs(self._offsets))) \
                    & (side[outside] <= nearest_vertex[outside, None])
            else:
                outside = np.arange(len(q))
                cand = np.ones((len(q), len(tri)), bool)
            d = nearest_vertex[outside].copy()
            i, j = np.nonzero(cand)
            if len(i):
                pair = point_triangle_pairs(q[outside[i]], *(self.vertices[tri[j, k]] for k in range(3)))
                np.minimum.at(d, i, pair)
            out[s0 + outside] = d
        return out.reshape(p.shape[:-1])

    def footprint(self, z0: float, growth: float) -> Footprint | None:
        """A conservative (exact for upright prisms) footprint on ``z = z0``, or None."""
        lo, hi = z0 - growth, z0 + growth
        v = self.vertices
        z = v[:, 2]
        parts = [v[(z >= lo) & (z <= hi)]]
        e = np.concatenate([self.triangles[:, [0, 1]], self.triangles[:, [1, 2]], self.triangles[:, [2, 0]]])
        e = np.unique(np.sort(e, axis=1), axis=0)
        za, zb = z[e[:, 0]], z[e[:, 1]]
        for plane in (lo, hi):
            cross = (za - plane) * (zb - plane) < 0
            if cross.any():
                t = (plane - za[cross]) / (zb[cross] - za[cross])
                parts.append(v[e[cross, 0]] + t[:, None] * (v[e[cross, 1]] - v[e[cross, 0]]))
        pts = np.concatenate(parts)
        if not len(pts):
            return None
        return Footprint(_drop_collinear(convex_hull(pts[:, :2])), growth)


def _drop_collinear(poly: Array) -> Array:
    """A convex polygon (k, 2) without the vertices that are on their neighbours' edge to
    within 1e-12 of its size (cut points of a triangulation's diagonals on a face): each
    is a corner circle fewer for the planner, and moves the boundary by that much at most."""
    if len(poly) <= 3:
        return poly
    size = float(np.ptp(poly, axis=0).max())
    keep = list(range(len(poly)))
    changed = True
    while changed and len(keep) > 3:
        changed = False
        for n, i in enumerate(keep):
            a, b = poly[keep[n - 1]], poly[keep[(n + 1) % len(keep)]]
            ab = b - a
            length = float(np.linalg.norm(ab))
            if length > 0 and abs(_cross(ab, poly[i] - a)) / length <= 1e-12 * size:
                keep.pop(n)
                changed = True
                break
    return poly[keep]


def convex_hull_3d(points: Array) -> tuple[Array, NDArray[np.intp], bool]:
    """The convex hull of 3D points: ``(vertices (k, 3), triangles (t, 3), solid)``.

    Incremental: a first tetrahedron of extreme points, then each point (farthest from
    the centre first) that lies outside some face by more than ``1e-10`` of the set's
    size replaces the faces it sees by a cone over their horizon.  Points within that
    tolerance of the hull are not kept as vertices (the hull is then smaller by at most
    that).  A flat set gives its polygon as a fan of triangles (``solid`` False), a
    straight one its two ends, one point itself.
    """
    p = np.unique(np.asarray(points, float), axis=0)
    scale = float(np.ptp(p, axis=0).max()) if len(p) > 1 else 0.0
    eps = 1e-10 * max(scale, 1e-300)
    i0 = int(np.argmin(p[:, 0] + 1e-3 * p[:, 1] + 1e-6 * p[:, 2]))
    d0 = np.linalg.norm(p - p[i0], axis=1)
    i1 = int(np.argmax(d0))
    if d0[i1] <= eps:
        return p[[i0]], np.zeros((1, 3), np.intp), False
    u = (p[i1] - p[i0]) / d0[i1]
    w = p - p[i0]
    off = w - np.outer(w @ u, u)
    d1 = np.linalg.norm(off, axis=1)
    i2 = int(np.argmax(d1))
    if d1[i2] <= eps:
        t = w @ u
        ends = p[[int(np.argmin(t)), int(np.argmax(t))]]
        return ends, np.array([[0, 1, 1]], np.intp), False
    n = np.cross(p[i1] - p[i0], p[i2] - p[i0])
    n /= np.linalg.norm(n)
    h = w @ n
    i3 = int(np.argmax(np.abs(h)))
    if abs(h[i3]) <= eps:
        e1 = u
        e2 = np.cross(n, e1)
        ring = convex_hull(np.c_[w @ e1, w @ e2])
        verts = p[i0] + np.outer(ring[:, 0], e1) + np.outer(ring[:, 1], e2)
        k = len(verts)
        tris = np.array([[0, i, i + 1] for i in range(1, k - 1)] or [[0, 1, 1]], np.intp)
        return verts, tris, False
    faces = [(i0, i1, i2), (i0, i3, i1), (i1, i3, i2), (i2, i3, i0)]
    inner = p[[i0, i1, i2, i3]].mean(axis=0)

    def plane(f: tuple[int, int, int]) -> tuple[Array, float]:
        a, b, c = p[f[0]], p[f[1]], p[f[2]]
        nv = np.cross(b - a, c - a)
        nv = nv / np.linalg.norm(nv)
        return nv, float(nv @ a)

    faces = [f if (plane(f)[0] @ inner - plane(f)[1]) < 0 else (f[0], f[2], f[1]) for f in faces]
    planes = [plane(f) for f in faces]
    used = {i0, i1, i2, i3}
    rest = np.array([i for i in np.argsort(-np.linalg.norm(p - inner, axis=1)) if i not in used], np.intp)
    normals = np.array([q[0] for q in planes])
    offsets = np.array([q[1] for q in planes])
    pos = 0
    while pos < len(rest):
        if pos and pos % 256 == 0:  # drop, all at once, the points now inside
            left = rest[pos:]
            out = (p[left] @ normals.T - offsets > eps).any(axis=1)
            rest = np.concatenate([rest[:pos], left[out]])
            if pos >= len(rest):
                break
        i = int(rest[pos])
        pos += 1
        seen = p[i] @ normals.T - offsets > eps
        if not seen.any():
            continue
        visible = [faces[j] for j in np.flatnonzero(seen)]
        edges = {(f[a], f[(a + 1) % 3]) for f in visible for a in range(3)}
        horizon = [(a, b) for (a, b) in edges if (b, a) not in edges]
        keep = np.flatnonzero(~seen)
        faces = [faces[j] for j in keep] + [(a, b, i) for (a, b) in horizon]
        new = [plane((a, b, i)) for (a, b) in horizon]
        normals = np.concatenate([normals[keep], np.array([q[0] for q in new]).reshape(-1, 3)])
        offsets = np.concatenate([offsets[keep], np.array([q[1] for q in new])])
    tri = np.array(faces, np.intp)
    idx, inverse = np.unique(tri, return_inverse=True)
    return p[idx], inverse.reshape(-1, 3).astype(np.intp), True


#: What the 3D planner takes; on the ground a :class:`Hull` too.
Obstacle = Sphere | Box
GroundObstacle = Sphere | Box | Hull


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

    def depth(self, points: Array) -> Array:
        """How far each point is inside the footprint (<= 0 outside), exact: the distance
        it must move to reach the rounded boundary.  (..., 2) -> (...)."""
        p = np.asarray(points, float)
        outside = polygon_distance(p, self.vertices)
        depth = self.rho - outside
        if len(self.vertices) >= 3:
            # Inside the polygon: its distance to the polygon's edges, plus the rounding.
            a, b = self.vertices, np.roll(self.vertices, -1, axis=0)
            ab, ap = b - a, p[..., None, :] - a
            t = np.clip(np.einsum("...kj,kj->...k", ap, ab) / np.einsum("kj,kj->k", ab, ab), 0.0, 1.0)
            edge = np.linalg.norm(ap - t[..., None] * ab, axis=-1).min(axis=-1)
            depth = np.where(outside == 0.0, self.rho + edge, depth)
        return depth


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
