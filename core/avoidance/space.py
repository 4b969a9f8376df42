"""Routes in free 3D space (flying) among spheres and boxes, with a certified clearance.

Every obstacle is grown by ``g`` (clearance + mover radius): a sphere into a larger
sphere, a box into a **rounded box** (its exact Minkowski sum with a ball; no enclosing
sphere), all handled as rounded boxes by :mod:`.distance3d` with exact point and segment
distances.  The route is found in four deterministic steps:

1. **A coarse route**: a graph over the start, the goal and points on each grown
   obstacle pushed out by :data:`INFLATE` of its size (a Fibonacci lattice on spheres;
   the 26 face, edge and corner directions on boxes), each joined to its
   :data:`OWN_NEIGHBOURS` nearest on its obstacle and :data:`NEIGHBOURS` nearest on the
   :data:`NEAR_OBSTACLES` obstacles nearest to it (the ends to their
   :data:`END_NEIGHBOURS` nearest) where the segment
   keeps out of every grown obstacle (exact segment distances, a grid broad phase);
   Dijkstra, then shortcuts.  This picks the way round the obstacles.
2. **Tightening** (a taut string): the route is resampled, coarse to fine, and each
   interior vertex is moved in turn to the middle of its neighbours (red-black
   Gauss-Seidel, which shortens the polyline) and pushed back out to the grown
   obstacles' surfaces offset by :data:`SLACK` of their size.  The vertices slide over
   the surfaces to a locally shortest route (measured in the tests: within 0.03 % of
   the closed form round one sphere, 0.1 % round a box).  A move that would make an
   edge cross an obstacle's core (the box itself, the inner half of a sphere) is not
   made: the string never ends up through a thin box, which no pushing out could undo.
3. **Repair and pruning**: a segment that still touches a grown obstacle (between two
   surface vertices) gets its middle pushed out, until every segment keeps
   :data:`SLACK` / 4; vertices whose neighbours see each other are dropped.  If that
   fails (again with more slack, :data:`RETRY_SLACK`) the coarse route of step 1 is
   used, with a note.
4. **Smoothing with a certificate**: each corner becomes a quadratic Bézier (written as
   a cubic) tangent to both edges (G1).  A cubic lies in the convex hull of its control
   points, which is within ``e`` (the larger distance of the inner control points from
   the chord) of its chord, so its distance to an obstacle is at least the chord's exact
   distance minus ``e``; pieces not yet proven are halved and bounded again, and a corner
   that cannot be proven is made smaller.  So the clearance holds for **every point of
   the curve**, not only at samples.
"""

from __future__ import annotations

import heapq
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..checks import nonnegative, real_array
from ..errors import InvalidParameterError
from ..paths.bezier import BezierPath, halves
from .distance3d import GrownShapes
from .errors import InsideObstacleError, NoRouteError, ObstacleError
from .shapes import Box, Obstacle, Sphere

Array = NDArray[np.float64]
Index = NDArray[np.intp]

#: Graph points lie this fraction of an obstacle's size (bounding radius) outside it.
INFLATE = 0.08
#: The tightened route's vertices lie this fraction of an obstacle's size outside it:
#: room for the rounded corners (and what the route gives away in length, roughly).
SLACK = 0.004
#: Multiples of the slack tried in turn when the tightened route cannot be repaired clear.
RETRY_SLACK = (1.0, 4.0)
#: Points on each grown sphere for the coarse graph.
SPHERE_POINTS = 20
#: Each graph point is joined to this many nearest points of its own obstacle, and of
#: the :data:`NEAR_OBSTACLES` obstacles nearest to its own; the ends to more.
NEIGHBOURS = 16
OWN_NEIGHBOURS = 6
NEAR_OBSTACLES = 16
END_NEIGHBOURS = 64
#: Resolutions (segments over the route's length) of the tightening, coarse to fine,
#: and Gauss-Seidel sweeps at each.
LEVELS = (8, 16, 32, 64, 128, 256)
SWEEPS = (60, 40, 25, 15, 10, 8)
#: Halvings of a curve piece before the certificate gives up on it (a corner is then
#: made smaller), and of a corner.
MAX_DEPTH = 18
MAX_SHRINK = 40


@dataclass(frozen=True)
class SpaceRoute:
    """A route in 3D and what is known about it.

    Attributes
    ----------
    path : BezierPath
        Lines and rounded corners as cubic Bézier segments (G1).
    polyline : ndarray, shape (n, 3)
        The tightened polyline the curve rounds.
    length, straight : float
        The curve's length (sampled finely) and the straight distance.
    margin : float
        A proven lower bound, over the whole curve, of the distance to every grown
        obstacle (>= 0: the clearance holds everywhere).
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


def plan_space(
    start: ArrayLike,
    goal: ArrayLike,
    obstacles: Sequence[Obstacle],
    clearance: float = 0.0,
    radius: float = 0.0,
) -> SpaceRoute:
    """A short smooth route in 3D keeping the clearance along the whole curve.

    Parameters
    ----------
    start, goal : array_like, shape (3,)
    obstacles : sequence of Sphere or Box
        Boxes are taken as boxes (grown into rounded boxes).
    clearance, radius : float
        As :func:`~.planner.plan_ground`, >= 0.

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
    c, r = nonnegative(clearance, "clearance"), nonnegative(radius, "radius")
    obstacles = list(obstacles)
    for i, ob in enumerate(obstacles):
        if not isinstance(ob, Sphere | Box):
            raise ObstacleError(f"`obstacles` item {i} is a {type(ob).__name__}, not a Sphere or a Box.",
                                "obstacles")
    straight = float(np.linalg.norm(g - s))
    if straight == 0:
        raise InvalidParameterError("`start` and `goal` are the same point: there is no route to plan.", "goal")
    growth = c + r
    shapes = GrownShapes(obstacles, growth)
    ends = np.stack([s, g])
    depth, which = shapes.nearest_signed(ends)
    for k, name in enumerate(("start", "goal")):
        if depth[k] < 0:
            i = int(which[k])
            label = f"obstacle {i} ({obstacles[i].name!r})" if obstacles[i].name else f"obstacle {i}"
            raise InsideObstacleError(f"The `{name}` is inside {label} grown by {growth:g}, by "
                                      f"{-depth[k]:.6g}.", name, i, float(-depth[k]))
    notes: list[str] = []
    if not obstacles:
        notes.append("No obstacles: the route is straight.")
    # the slack each obstacle keeps the tightened route at; never 0 (a point obstacle)
    tau = SLACK * np.maximum(shapes.size, 1e-3 * straight)
    if _clear(shapes, s[None], g[None], 0.0)[0]:
        poly = ends
    else:
        coarse = _coarse(s, g, shapes)
        taut = None
        for more in RETRY_SLACK:  # more slack: shallower chords, easier to repair
            taut = _tighten(coarse, shapes, tau * more)
            if taut is not None:
                break
        poly = coarse if taut is None else taut
        if taut is None:
            notes.append("The route could not be tightened clear of the obstacles; it follows the coarse "
                         "graph route (certified, a little longer).")
    ctrl, margin = _rounded(poly, shapes)
    path = BezierPath(ctrl)
    u = np.linspace(0, path.n_segments, path.n_segments * 64 + 1)
    p = path.evaluate(u)
    length = float(np.linalg.norm(np.diff(p, axis=0), axis=-1).sum())
    return SpaceRoute(path, poly, length, straight, margin, _min_clearance(p, obstacles, shapes, c, r), tuple(notes))


# -- segment tests ----------------------------------------------------------------------


def _clear(shapes: GrownShapes, a: Array, b: Array, extra: Array | float) -> NDArray[np.bool_]:
    """Whether each segment a-b (n, 3) keeps ``extra`` (per obstacle, or one value) from
    every grown obstacle (exact)."""
    ex = np.broadcast_to(np.asarray(extra, float), (len(shapes),))
    qi, oi = shapes.pairs(a, b, pad=float(ex.max(initial=0.0)))
    ok = np.ones(len(a), bool)
    if len(qi):
        ok[qi[~shapes.segments_clear(a[qi], b[qi], oi, ex[oi])]] = False
    return ok


def _segment_margin(shapes: GrownShapes, a: Array, b: Array, pad: float) -> Array:
    """The exact distance of each segment to the nearest grown obstacle, capped at ``pad``."""
    out = np.full(len(a), pad)
    qi, oi = shapes.pairs(a, b, pad=pad)
    if len(qi):
        np.minimum.at(out, qi, shapes.segment_distance(a[qi], b[qi], oi))
    return out


# -- 1. the coarse route --------------------------------------------------------------


def _fibonacci(n: int) -> Array:
    k = np.arange(n) + 0.5
    z = 1 - 2 * k / n
    phi = np.pi * (1 + 5**0.5) * k
    w = np.sqrt(1 - z * z)
    return np.c_[w * np.cos(phi), w * np.sin(phi), z]


_DIRECTIONS = np.array([[i, j, k] for i in (-1, 0, 1) for j in (-1, 0, 1) for k in (-1, 0, 1)
                        if (i, j, k) != (0, 0, 0)], float)
_SPHERE = _fibonacci(SPHERE_POINTS)


def _template_edges(points: Array, k: int) -> NDArray[np.intp]:
    """Each point of a template (one obstacle's graph points) to its ``k`` nearest, (e, 2)."""
    d = np.linalg.norm(points[:, None] - points[None], axis=-1)
    np.fill_diagonal(d, np.inf)
    nn = np.argsort(d, axis=1, kind="stable")[:, :k]
    return np.stack([np.repeat(np.arange(len(points)), k), nn.ravel()], axis=1)


_SPHERE_EDGES = _template_edges(_SPHERE, OWN_NEIGHBOURS)
# on a box, the 26 directions joined to those differing by one step in one coordinate
_BOX_EDGES = np.argwhere(np.abs(_DIRECTIONS[:, None] - _DIRECTIONS[None]).sum(axis=-1) == 1)


def _graph_points(shapes: GrownShapes) -> tuple[Array, Index, NDArray[np.intp]]:
    """Points just outside each grown obstacle, (n, 3), the obstacle of each (n,), and
    the edges between points of the same obstacle (e, 2)."""
    out, owner, edges = [], [], []
    unit = _DIRECTIONS / np.linalg.norm(_DIRECTIONS, axis=1)[:, None]
    count = 0
    for i in range(len(shapes)):
        off = shapes.rho[i] + INFLATE * shapes.size[i]
        if not shapes.half[i].any():
            out.append(shapes.centre[i] + off * _SPHERE)
            edges.append(_SPHERE_EDGES + count)
        else:
            local = _DIRECTIONS * shapes.half[i] + off * unit
            out.append(shapes.centre[i] + local @ shapes.axes[i])
            edges.append(_BOX_EDGES + count)
        owner.append(np.full(len(out[-1]), i, np.intp))
        count += len(out[-1])
    if not out:
        return np.zeros((0, 3)), np.zeros(0, np.intp), np.zeros((0, 2), np.intp)
    return np.concatenate(out), np.concatenate(owner), np.concatenate(edges)


def _cross_edges(pts: Array, owner: Index, shapes: GrownShapes) -> tuple[Index, Index]:
    """Each point to its :data:`NEIGHBOURS` nearest points on the :data:`NEAR_OBSTACLES`
    obstacles nearest its own (by the gap between bounding spheres)."""
    m = len(shapes)
    if m < 2 or not len(pts):
        return np.zeros(0, np.intp), np.zeros(0, np.intp)
    k_o = min(NEAR_OBSTACLES, m - 1)
    near = np.empty((m, k_o), np.intp)
    for lo in range(0, m, 1024):
        gap = (np.linalg.norm(shapes.centre[lo:lo + 1024, None] - shapes.centre[None], axis=-1)
               - shapes.size[lo:lo + 1024, None] - shapes.size[None])
        gap[np.arange(len(gap)), np.arange(lo, lo + len(gap))] = np.inf
        near[lo:lo + 1024] = np.argsort(gap, axis=1, kind="stable")[:, :k_o]
    # the points of each obstacle, padded with -1
    counts = np.bincount(owner, minlength=m)
    width = int(counts.max())
    table = np.full((m, width), -1, np.intp)
    order = np.argsort(owner, kind="stable")
    slot = np.arange(len(owner)) - np.repeat(np.cumsum(counts) - counts, counts)
    table[owner[order], slot] = order
    qs, ps = [], []
    for lo in range(0, len(pts), 4096):
        q = np.arange(lo, min(lo + 4096, len(pts)))
        cand = table[near[owner[q]]].reshape(len(q), -1)
        diff = pts[q, None] - pts[np.maximum(cand, 0)]
        d = np.einsum("qcj,qcj->qc", diff, diff)
        d[cand < 0] = np.inf
        k = min(NEIGHBOURS, d.shape[1])
        idx = np.argpartition(d, k - 1, axis=1)[:, :k] if k < d.shape[1] else np.argsort(d, axis=1)
        pick = np.take_along_axis(cand, idx, axis=1)
        fine = np.isfinite(np.take_along_axis(d, idx, axis=1))
        qs.append(np.repeat(q, k)[fine.ravel()])
        ps.append(pick[fine])
    return np.concatenate(qs), np.concatenate(ps)


def _coarse(s: Array, g: Array, shapes: GrownShapes) -> Array:
    pts, owner, own = _graph_points(shapes)
    depth, _ = shapes.nearest_signed(pts)
    free = depth > 0
    renumber = np.cumsum(free) - 1
    own = own[free[own[:, 0]] & free[own[:, 1]]]
    own = renumber[own]
    pts, owner = pts[free], owner[free]
    nodes = np.concatenate([s[None], g[None], pts])
    n = len(nodes)
    if n > 2:
        qa, pa = _cross_edges(pts, owner, shapes)
        d = np.linalg.norm(nodes[:2, None] - pts[None], axis=-1)
        k = min(END_NEIGHBOURS, len(pts))
        pe = np.argsort(d, axis=1, kind="stable")[:, :k]
        ia = np.concatenate([own[:, 0] + 2, qa + 2, np.repeat([0, 1], k), [0]])
        ib = np.concatenate([own[:, 1] + 2, pa + 2, pe.ravel() + 2, [1]])
    else:
        ia, ib = np.array([0]), np.array([1])
    order = _search(nodes, ia, ib, shapes)
    if order is None and n <= 1000:
        # the nearest-neighbour graph may miss a way a complete one has (a narrow entry)
        ia, ib = np.triu_indices(n, 1)
        order = _search(nodes, ia, ib, shapes)
    if order is None:
        raise NoRouteError("No route from `start` to `goal` keeps the clearance: the goal or the start is "
                           "enclosed by the obstacles.", "goal")
    return _shortcut(nodes[order], shapes)


def _search(nodes: Array, ia: Index, ib: Index, shapes: GrownShapes) -> list[int] | None:
    lo, hi = np.minimum(ia, ib), np.maximum(ia, ib)
    key = np.unique(lo.astype(np.int64) * len(nodes) + hi)
    key = key[(key // len(nodes)) != (key % len(nodes))]
    a, b = (key // len(nodes)).astype(np.intp), (key % len(nodes)).astype(np.intp)
    ok = np.ones(len(a), bool)
    for c in range(0, len(a), 50000):
        ok[c:c + 50000] = _clear(shapes, nodes[a[c:c + 50000]], nodes[b[c:c + 50000]], 0.0)
    a, b = a[ok], b[ok]
    w = np.linalg.norm(nodes[a] - nodes[b], axis=-1)
    return _dijkstra(len(nodes), a, b, w)


def _dijkstra(n: int, ia: Index, ib: Index, w: Array) -> list[int] | None:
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


def _shortcut(poly: Array, shapes: GrownShapes, extra: Array | float = 0.0, window: int = 96) -> Array:
    """From each kept vertex, straight on to the farthest later vertex it sees (within
    ``window``) keeping ``extra``."""
    keep = [0]
    i = 0
    while i < len(poly) - 1:
        j = np.arange(i + 1, min(len(poly), i + 1 + window))
        ok = _clear(shapes, np.repeat(poly[i:i + 1], len(j), 0), poly[j], extra)
        ok[0] = True  # the route's own edge
        i = int(j[np.flatnonzero(ok)[-1]])
        keep.append(i)
    return poly[keep]


# -- 2. and 3. tightening ---------------------------------------------------------------


def _resample(poly: Array, step: float) -> Array:
    """The polyline with points inserted so no segment is longer than ``step``."""
    seg = np.diff(poly, axis=0)
    n = np.maximum(1, np.ceil(np.linalg.norm(seg, axis=1) / step).astype(int))
    t = np.concatenate([np.arange(k) / k for k in n])
    owner = np.repeat(np.arange(len(seg)), n)
    return np.concatenate([poly[owner] + t[:, None] * seg[owner], poly[-1:]])


def _push(p: Array, qi: Index, oi: Index, shapes: GrownShapes, tau: Array, rounds: int = 2) -> Array:
    """Points (n, 3) pushed out to the offset ``tau`` of the most violated of their
    candidate obstacles (pairs ``qi``, ``oi``, sorted by point)."""
    if not len(qi):
        return p
    for _ in range(rounds):
        sd = shapes.signed_distance(p[qi], oi) - tau[oi]
        order = np.lexsort((oi, sd, qi))  # per point, the most violated first
        first = order[np.r_[True, qi[order][1:] != qi[order][:-1]]]
        bad = first[sd[first] < 0]
        if not len(bad):
            break
        p = p.copy()
        p[qi[bad]] = shapes.push_out(p[qi[bad]], oi[bad], tau[oi[bad]])
    return p


def _kept_out(before: Array, old: Array, new: Array, after: Array, qi: Index, oi: Index,
              shapes: GrownShapes, core: Array) -> Array:
    """``new`` vertices (n, 3) whose two edges (to ``before`` and ``after``) keep out of
    the candidate obstacles' cores, else the ``old`` ones: moved through a thin box, a
    vertex would leave the string crossing it, which no pushing out can repair."""
    if not len(qi):
        return new
    # an edge from a vertex this far from the obstacle cannot reach its core
    reach = np.maximum(np.linalg.norm(before - new, axis=1), np.linalg.norm(after - new, axis=1))
    m = np.flatnonzero(shapes.signed_distance(new[qi], oi) - reach[qi] < core[oi])
    q, o = qi[m], oi[m]
    ok = (shapes.segments_clear(before[q], new[q], o, core[o]) & shapes.segments_clear(new[q], after[q], o, core[o]))
    stay = np.zeros(len(new), bool)
    stay[q[~ok]] = True
    return np.where(stay[:, None], old, new)


def _near(p: Array, shapes: GrownShapes, pad: float) -> tuple[Index, Index]:
    return shapes.pairs(p, p, pad=pad)


def _tighten(poly: Array, shapes: GrownShapes, tau: Array) -> Array | None:
    """The taut string (see the module), or None when it cannot be repaired clear."""
    p = poly.copy()
    # the string may cut into the grown obstacles between vertices (the repair pushes it
    # out) but never through their cores: the box itself, the inner half of a sphere
    core = np.where(shapes.is_box, -shapes.rho + 1e-9 * shapes.size, -0.5 * shapes.rho)
    for level, sweeps in zip(LEVELS, SWEEPS):
        length = float(np.linalg.norm(np.diff(p, axis=0), axis=1).sum())
        step = length / level
        p = _resample(p, step)
        if len(p) < 3:
            continue
        # the obstacles each vertex may meet while this level moves it (a vertex that
        # wanders farther is caught by the repair)
        qi, oi = _near(p, shapes, 2 * step + float(tau.max()))
        inner = np.arange(1, len(p) - 1)
        parities = []
        for h in (inner[inner % 2 == 1], inner[inner % 2 == 0]):
            slot = np.full(len(p), -1)
            slot[h] = np.arange(len(h))
            m = slot[qi] >= 0
            parities.append((h, slot[qi][m], oi[m]))
        for _ in range(sweeps):
            for h, hq, ho in parities:
                if len(h):
                    new = _push((p[h - 1] + p[h + 1]) / 2, hq, ho, shapes, tau)
                    p[h] = _kept_out(p[h - 1], p[h], new, p[h + 1], hq, ho, shapes, core)
    return _repair(p, shapes, tau)


def _repair(p: Array, shapes: GrownShapes, tau: Array) -> Array | None:
    need = tau / 4
    for _ in range(16):
        depth, _w = shapes.nearest_signed(p)
        if (depth[1:-1] < 0).any():
            return None
        ok = _clear(shapes, p[:-1], p[1:], need)
        # the ends may be nearer an obstacle than that: their segments need only keep clear
        ends = np.array([0, len(p) - 2])
        ok[ends] |= _clear(shapes, p[ends], p[ends + 1], 0.0)
        if ok.all():
            return _shortcut(p, shapes, tau / 2)
        bad = np.flatnonzero(~ok)
        mids = (p[bad] + p[bad + 1]) / 2
        qi, oi = _near(mids, shapes, float(tau.max()))
        mids = _push(mids, qi, oi, shapes, tau, rounds=4)
        p = np.insert(p, bad + 1, mids, axis=0)
    return None


# -- 4. corners and the certificate ------------------------------------------------------


def _chord_gap(ctrl: Array) -> Array:
    """The larger distance of the inner control points from the chord, (n,)."""
    a, b = ctrl[:, 0], ctrl[:, 3]
    ab = b - a
    den = np.einsum("ij,ij->i", ab, ab)
    out = np.zeros(len(ctrl))
    for k in (1, 2):
        t = np.einsum("ij,ij->i", ctrl[:, k] - a, ab) / np.where(den > 0, den, 1.0)
        t = np.clip(np.where(den > 0, t, 0.0), 0, 1)
        out = np.maximum(out, np.linalg.norm(ctrl[:, k] - a - t[:, None] * ab, axis=1))
    return out


def certify_pieces(ctrl: Array, shapes: GrownShapes, pad: float) -> Array:
    """A proven lower bound, per cubic (m, 4, 3), of its distance to every grown obstacle
    (capped at ``pad``); negative where it could not be proven within :data:`MAX_DEPTH`
    halvings or a point of the curve is inside."""
    out = np.full(len(ctrl), pad)
    lo, hi = ctrl.min(axis=1), ctrl.max(axis=1)
    owner, oi = shapes.pairs(lo, hi, pad=pad)
    work = ctrl[owner]
    for depth in range(MAX_DEPTH + 1):
        if not len(work):
            break
        d = shapes.segment_distance(work[:, 0], work[:, 3], oi)
        lb = d - _chord_gap(work)
        ends = np.minimum(shapes.signed_distance(work[:, 0], oi), shapes.signed_distance(work[:, 3], oi))
        breach = ends < 0
        lb = np.where(breach, ends, lb)
        settled = (lb >= 0) | breach | (depth == MAX_DEPTH)
        np.minimum.at(out, owner[settled], np.minimum(lb[settled], pad))
        work, owner, oi = work[~settled], owner[~settled], oi[~settled]
        left, right = halves(work)
        work = np.concatenate([left, right])
        owner, oi = np.concatenate([owner, owner]), np.concatenate([oi, oi])
    return out


def _line(a: Array, b: Array) -> Array:
    return np.stack([a, a + (b - a) / 3, a + 2 * (b - a) / 3, b], axis=-2)


def _rounded(poly: Array, shapes: GrownShapes) -> tuple[Array, float]:
    """G1 cubic chain rounding each corner of ``poly`` (n, 3), and its certified margin."""
    pad = float(np.linalg.norm(poly[-1] - poly[0]))
    # vertices that (nearly) repeat the one before, or make no turn, are not corners
    keep = np.r_[True, np.linalg.norm(np.diff(poly, axis=0), axis=1) > 1e-9 * pad]
    keep[-1] = True
    poly = poly[keep]
    if len(poly) > 2 and np.linalg.norm(poly[-1] - poly[-2]) <= 1e-9 * pad:
        poly = np.delete(poly, -2, axis=0)
    n = len(poly)
    if n == 2 or not len(shapes):
        ctrl = _line(poly[:-1], poly[1:])
        return ctrl, float(_segment_margin(shapes, poly[:-1], poly[1:], pad).min())
    v = poly[1:-1]
    lengths = np.linalg.norm(np.diff(poly, axis=0), axis=1)
    ui = (poly[:-2] - v) / lengths[:-1, None]
    uo = (poly[2:] - v) / lengths[1:, None]
    # each corner takes at most half of each of its edges
    t = 0.5 * np.minimum(lengths[:-1], lengths[1:])
    corner_lb = np.full(len(v), -np.inf)
    todo = np.arange(len(v))
    for _ in range(MAX_SHRINK):
        a, b = v[todo] + t[todo, None] * ui[todo], v[todo] + t[todo, None] * uo[todo]
        quad = np.stack([a, a + 2 / 3 * (v[todo] - a), b + 2 / 3 * (v[todo] - b), b], axis=1)
        lb = certify_pieces(quad, shapes, pad)
        corner_lb[todo] = lb
        todo = todo[lb < 0]
        if not len(todo):
            break
        t[todo] /= 2
    else:  # pragma: no cover - every vertex keeps room outside the obstacles
        raise RuntimeError("a corner of the route could not be certified")
    a_pts, b_pts = v + t[:, None] * ui, v + t[:, None] * uo
    # two corners meeting on an edge (each took half of it) meet at one point exactly
    meet = np.linalg.norm(a_pts[1:] - b_pts[:-1], axis=1) <= 1e-12 * pad
    a_pts[1:][meet] = b_pts[:-1][meet]
    starts = np.concatenate([poly[:1], b_pts])
    stops = np.concatenate([a_pts, poly[-1:]])
    lines = _line(starts, stops)
    quads = np.stack([a_pts, a_pts + 2 / 3 * (v - a_pts), b_pts + 2 / 3 * (v - b_pts), b_pts], axis=1)
    if meet.any():  # moved by rounding only; proven again as they are
        corner_lb = certify_pieces(quads, shapes, pad)
    ctrl = np.empty((len(lines) + len(quads), 4, 3))
    ctrl[0::2], ctrl[1::2] = lines, quads
    margin = min(float(corner_lb.min()), float(_segment_margin(shapes, starts, stops, pad).min()))
    # the straight pieces of zero length (where two corners meet) are dropped
    keep = np.linalg.norm(ctrl[:, 3] - ctrl[:, 0], axis=-1) > 0
    return ctrl[keep], margin


def _min_clearance(p: Array, obstacles: Sequence[Obstacle], shapes: GrownShapes, clearance: float,
                   radius: float) -> float:
    """The smallest distance of the sample points (k, 3) to the obstacles' true shapes,
    minus the mover's radius."""
    if not obstacles:
        return float(np.inf)
    d, _ = shapes.nearest_signed(p)
    if np.isfinite(d).any():
        # outside a grown shape, the true shape's distance is the grown one's plus the growth
        return float(d.min()) + clearance
    return min(float(ob.distance(p).min()) for ob in obstacles) - radius
