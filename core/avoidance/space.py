"""Routes in free 3D space (flying) among spheres and boxes, with a certified clearance.

A first, simple and deterministic planner -- not yet the shortest route:

1. every obstacle is a ball: a sphere grown by the growth ``g`` (clearance + mover
   radius), a box by its circumscribed sphere grown by ``g`` (**conservative**: a box is
   avoided by more than asked);
2. a visibility graph over the start, the goal and points spread evenly (a Fibonacci
   lattice) on each ball inflated by :data:`INFLATE`, joined where the segment keeps out of
   every ball (segment-ball distance, exact); Dijkstra over it, then shortcuts (from
   each point, straight to the farthest point of the route it sees);
3. each corner is rounded by a quadratic Bézier (written as a cubic) inside the triangle
   of the corner and two points on its edges, which is tangent to both edges (G1); the
   triangle -- the curve's convex hull -- is shrunk towards the corner until its exact
   distance to every ball proves the clearance, so the certificate covers the whole
   curve.

Its length is that of a graph path over sampled points: a few per cent above the
shortest route (measured in the tests against the closed form for one sphere).
"""

from __future__ import annotations

import heapq
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..checks import real_array, real_number
from ..errors import InvalidParameterError
from ..paths.bezier import BezierPath
from .errors import InsideObstacleError, NoRouteError, ObstacleError
from .shapes import Box, Obstacle, Sphere

Array = NDArray[np.float64]

#: The balls the graph's points lie on are the grown obstacles inflated by this fraction:
#: room for the rounded corners.
INFLATE = 0.08


@dataclass(frozen=True)
class SpaceRoute:
    """A route in 3D and what is known about it.

    Attributes
    ----------
    path : BezierPath
        Lines and rounded corners as cubic Bézier segments (G1).
    polyline : ndarray, shape (n, 3)
        The shortcut graph path the curve rounds.
    length, straight : float
        The curve's length (sampled finely) and the straight distance.
    margin : float
        A proven lower bound, over the whole curve, of the distance to every grown
        obstacle ball (>= 0: the clearance holds everywhere).
    min_clearance : float
        The smallest clearance on a dense sampling, from the obstacles' true shapes.
    notes : tuple of str
    """

    path: BezierPath
    polyline: Array
    length: float
    straight: float
    margin: float
    min_clearance: float
    notes: tuple[str, ...]

    @property
    def ratio(self) -> float:
        return self.length / self.straight


def _balls(obstacles: Sequence[Obstacle], growth: float) -> tuple[Array, Array]:
    c, r = [], []
    for ob in obstacles:
        if isinstance(ob, Sphere):
            c.append(ob.centre)
            r.append(ob.radius + growth)
        else:
            c.append(ob.centre)
            r.append(float(np.linalg.norm(ob.half_sizes)) + growth)
    return np.array(c, float).reshape(-1, 3), np.array(r, float)


def _fibonacci(n: int) -> Array:
    k = np.arange(n) + 0.5
    z = 1 - 2 * k / n
    phi = np.pi * (1 + 5**0.5) * k
    s = np.sqrt(1 - z * z)
    return np.c_[s * np.cos(phi), s * np.sin(phi), z]


def _point_segment(p: Array, a: Array, b: Array) -> Array:
    ab = b - a
    den = np.einsum("...j,...j->...", ab, ab)
    t = np.einsum("...j,...j->...", p - a, ab) / np.where(den > 0, den, 1.0)
    t = np.clip(np.where(den > 0, t, 0.0), 0, 1)
    return np.linalg.norm(p - a - t[..., None] * ab, axis=-1)


def _segments_clear(a: Array, b: Array, centres: Array, radii: Array) -> NDArray[np.bool_]:
    """Whether each segment a-b (s, 3) keeps out of every ball (exact)."""
    out = np.ones(len(a), bool)
    for s in range(0, len(a), 2048):
        d = _point_segment(centres[None], a[s:s + 2048, None], b[s:s + 2048, None])
        out[s:s + 2048] = (d >= radii[None]).all(axis=1)
    return out


def point_triangle(p: Array, a: Array, b: Array, c: Array) -> Array:
    """Distance from points p (n, 3) to the triangle abc (each (3,)), exact."""
    n = np.cross(b - a, c - a)
    nn = float(n @ n)
    d = np.minimum(np.minimum(_point_segment(p, a, b), _point_segment(p, b, c)), _point_segment(p, c, a))
    if nn == 0:
        return d
    # the projection inside the triangle: barycentric signs
    q = p - ((p - a) @ n / nn)[:, None] * n
    inside = ((np.cross(b - a, q - a) @ n >= 0) & (np.cross(c - b, q - b) @ n >= 0)
              & (np.cross(a - c, q - c) @ n >= 0))
    plane = np.abs((p - a) @ n) / np.sqrt(nn)
    return np.where(inside, plane, d)


def plan_space(
    start: ArrayLike,
    goal: ArrayLike,
    obstacles: Sequence[Obstacle],
    clearance: float = 0.0,
    radius: float = 0.0,
    points_per_obstacle: int = 48,
) -> SpaceRoute:
    """A smooth route in 3D keeping the clearance (not yet the shortest; see the module).

    Parameters
    ----------
    start, goal : array_like, shape (3,)
    obstacles : sequence of Sphere or Box
    clearance, radius : float
        As :func:`~.planner.plan_ground`, >= 0.
    points_per_obstacle : int
        Graph points on each grown obstacle; more gives a shorter route, slower.

    Raises
    ------
    InvalidParameterError, ObstacleError, InsideObstacleError, NoRouteError
        As :func:`~.planner.plan_ground`.
    """
    s = real_array(start, "start", error=InvalidParameterError)
    g = real_array(goal, "goal", error=InvalidParameterError)
    for name, p in (("start", s), ("goal", g)):
        if p.shape != (3,):
            raise InvalidParameterError(f"`{name}` must be a point of shape (3,), got {p.shape}.", name)
    c = real_number(clearance, "clearance")
    r = real_number(radius, "radius")
    for name, v in (("clearance", c), ("radius", r)):
        if v < 0:
            raise InvalidParameterError(f"`{name}` must be >= 0, got {v}.", name)
    obstacles = list(obstacles)
    for i, ob in enumerate(obstacles):
        if not isinstance(ob, Sphere | Box):
            raise ObstacleError(f"`obstacles` item {i} is a {type(ob).__name__}, not a Sphere or a Box.",
                                "obstacles")
    straight = float(np.linalg.norm(g - s))
    if straight == 0:
        raise InvalidParameterError("`start` and `goal` are the same point: there is no route to plan.", "goal")
    growth = c + r
    centres, radii = _balls(obstacles, growth)
    notes: list[str] = []
    for name, p in (("start", s), ("goal", g)):
        d = np.linalg.norm(centres - p, axis=-1) - radii
        if len(d) and d.min() < 0:
            i = int(np.argmin(d))
            label = f"obstacle {i} ({obstacles[i].name!r})" if obstacles[i].name else f"obstacle {i}"
            shape = "" if isinstance(obstacles[i], Sphere) else " (a box is taken as its enclosing sphere in 3D)"
            raise InsideObstacleError(f"The `{name}` is inside {label} grown by {growth:g}{shape}, by "
                                      f"{-d[i]:.6g}.", name, i, float(-d[i]))
    if not obstacles:
        notes.append("No obstacles: the route is straight.")
    if any(isinstance(ob, Box) for ob in obstacles):
        notes.append("Boxes are avoided as their enclosing spheres in 3D (conservative).")

    lattice = _fibonacci(int(points_per_obstacle))
    pts = [s[None], g[None]]
    for cc, rr in zip(centres, radii):
        pts.append(cc + rr * (1 + INFLATE) * lattice)
    nodes = np.concatenate(pts)
    if len(radii):
        free = (np.linalg.norm(nodes[:, None] - centres[None], axis=-1) >= radii[None]).all(axis=1)
        free[:2] = True
        nodes = nodes[free]
    ia, ib = np.triu_indices(len(nodes), 1)
    ok = _segments_clear(nodes[ia], nodes[ib], centres, radii) if len(radii) else np.ones(len(ia), bool)
    ia, ib = ia[ok], ib[ok]
    w = np.linalg.norm(nodes[ia] - nodes[ib], axis=-1)
    order = _dijkstra(len(nodes), ia, ib, w)
    if order is None:
        raise NoRouteError("No route from `start` to `goal` keeps the clearance: the goal or the start is "
                           "enclosed by the obstacles.", "goal")
    poly = nodes[order]
    poly = _shortcut(poly, centres, radii)
    ctrl, margin = _rounded(poly, centres, radii)
    path = BezierPath(ctrl)
    u = np.linspace(0, path.n_segments, path.n_segments * 200 + 1)
    p = path.evaluate(u)
    length = float(np.linalg.norm(np.diff(p, axis=0), axis=-1).sum())
    minc = min((float((ob.distance(p) - r).min()) for ob in obstacles), default=np.inf)
    return SpaceRoute(path, poly, length, straight, margin, minc, tuple(notes))


def _dijkstra(n: int, ia: NDArray[np.intp], ib: NDArray[np.intp], w: Array) -> list[int] | None:
    adj: list[list[tuple[int, float]]] = [[] for _ in range(n)]
    for a, b, x in zip(ia.tolist(), ib.tolist(), w.tolist()):
        adj[a].append((b, x))
        adj[b].append((a, x))
    best = [np.inf] * n
    prev = [-1] * n
    best[0] = 0.0
    heap = [(0.0, 0)]
    while heap:
        d, u = heapq.heappop(heap)
        if u == 1:
            out = [1]
            while prev[out[-1]] >= 0:
                out.append(prev[out[-1]])
            return out[::-1]
        if d > best[u]:
            continue
        for v, x in adj[u]:
            if d + x < best[v]:
                best[v] = d + x
                prev[v] = u
                heapq.heappush(heap, (d + x, v))
    return None


def _shortcut(poly: Array, centres: Array, radii: Array) -> Array:
    keep = [0]
    i = 0
    while i < len(poly) - 1:
        j = len(poly) - 1
        while j > i + 1 and len(radii) and not _segments_clear(poly[i:i + 1], poly[j:j + 1], centres, radii)[0]:
            j -= 1
        keep.append(j)
        i = j
    return poly[keep]


def _rounded(poly: Array, centres: Array, radii: Array) -> tuple[Array, float]:
    """G1 cubic chain rounding each corner of ``poly``, and its certified margin."""
    n = len(poly)
    margin = np.inf

    def seg_margin(a: Array, b: Array) -> float:
        return float((_point_segment(centres, a, b) - radii).min()) if len(radii) else np.inf

    if n == 2:
        a, b = poly
        return np.stack([a, a + (b - a) / 3, a + 2 * (b - a) / 3, b])[None], seg_margin(a, b)
    # each corner takes at most half of each of its edges
    lengths = np.linalg.norm(np.diff(poly, axis=0), axis=-1)
    corners = []
    for k in range(1, n - 1):
        v = poly[k]
        ui = (poly[k - 1] - v) / lengths[k - 1]
        uo = (poly[k + 1] - v) / lengths[k]
        t = 0.5 * min(lengths[k - 1], lengths[k])
        for _ in range(60):
            a, b = v + t * ui, v + t * uo
            m = float((point_triangle(centres, a, v, b) - radii).min()) if len(radii) else np.inf
            if m >= 0:
                break
            t /= 2
        else:  # pragma: no cover - the corner itself keeps INFLATE of room
            raise RuntimeError("a corner of the route could not be certified")
        margin = min(margin, m)
        corners.append((a, v, b))
    ctrl = []
    prev_end = poly[0]
    for a, v, b in corners:
        ctrl.append(np.stack([prev_end, prev_end + (a - prev_end) / 3, prev_end + 2 * (a - prev_end) / 3, a]))
        margin = min(margin, seg_margin(prev_end, a))
        ctrl.append(np.stack([a, a + 2 / 3 * (v - a), b + 2 / 3 * (v - b), b]))
        prev_end = b
    end = poly[-1]
    ctrl.append(np.stack([prev_end, prev_end + (end - prev_end) / 3, prev_end + 2 * (end - prev_end) / 3, end]))
    margin = min(margin, seg_margin(prev_end, end))
    c = np.array(ctrl)
    # a zero-length straight piece (two corners meeting at an edge's middle) is dropped
    keep = np.linalg.norm(c[:, 3] - c[:, 0], axis=-1) > 0
    return c[keep], margin
