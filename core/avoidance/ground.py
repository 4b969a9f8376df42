"""The exact shortest route on the ground among rounded convex polygons.

Every footprint (:class:`~.shapes.Footprint`) is the convex hull of circles of one radius
around its polygon's corners, so the shortest route among them is made of straight
segments tangent to those *corner circles* and arcs along them (a taut string).  The
tangent visibility graph holds every candidate:

- segments: start-goal, point-to-circle tangents (2 a circle) and circle-to-circle
  bitangents (4 a pair), kept when the line supports the footprints it touches (it does
  not cut into them) and no footprint comes closer than its radius;
- arcs: along a corner circle, in the sense the route arrived in, from where it arrived
  to where it leaves, kept when the arc lies on the footprint's boundary (within the
  corner's angle) and meets no other footprint.

The graph is searched with A* (the straight distance to the goal as the heuristic) and
built only where the search goes (*lazily*): a corner circle's tangents are made, and
tested, when the search first reaches the circle, and only those that can still lie on
a route of length at most a bound ``U``.  Leaving the circle at ``P`` for ``T`` costs at
least ``f0 - |P - goal| + |P T| + |T - goal|`` (``f0`` the A* key the circle was reached
with: every later arrival has a key >= ``f0``, and the heuristic is consistent), so the
others cannot be on such a route.  When the search finds the goal within ``U`` the route
is the exact shortest (any shorter one would have all its tangents kept); when it does
not, ``U`` grows and the search starts again.  ``U`` starts just above the straight
distance (routes in a forest are a fraction of a percent longer), so the search makes a
few hundred circles' tangents instead of all pairs of thousands.  Circles the search is
about to reach are expanded together, to share the array calls.  A goal enclosed by
obstacles would make the search explore everything outside the enclosure with ever
larger bounds; after one failed search that reached many circles, a search from the goal
with no bound, limited to a few circles, proves it enclosed (or finds the route, exact).
Every distance test is exact (:mod:`.geometry2d`); a grid (:mod:`.spatial`) only chooses
which footprints to measure.  The result is the same route length as building the whole
graph (kept as the tests' oracle, ``tests/support/ground_full_graph.py``).

A segment leaves a circle along the circle's tangent, so the route is tangent-continuous
by construction.  Footprints are planned slightly grown (:data:`MARGIN` of their radius)
so that the Bézier form of the route, whose arcs are approximations, keeps the
clearance: see :mod:`.certify`.
"""

from __future__ import annotations

import heapq
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from . import geometry2d as g2
from .shapes import Footprint
from .spatial import FootprintGrid

Array = NDArray[np.float64]
Mask = NDArray[np.bool_]
Index = NDArray[np.intp]

#: Relative growth of the footprints for planning: the route's length grows by at most
#: this fraction of the arcs' length; the Bézier arcs' certificate needs room to hold.
MARGIN = 1e-5
#: Tolerance of the tangency tests relative to the scene's size (the start's and goal's
#: coordinates and distance): well above float64 rounding, well below any clearance.
TOLERANCE = 1e-12
#: The first bound on the route's length, over the straight distance, minus 1: routes
#: through random forests measured 1.001-1.009 times the straight distance.
FIRST_EXCESS = 0.002
#: How much the excess over the straight distance grows when the bound was too small.
EXCESS_GROWTH = 4.0
#: A failed search that reached this many circles is followed by one search from the goal
#: with no bound on the length and at most :data:`CHECK_CIRCLES` circles: it proves at
#: little cost that a goal enclosed by obstacles has no route (the search from the start
#: would otherwise explore everything outside the enclosure, with ever larger bounds).
CHECK_AFTER, CHECK_CIRCLES = 100, 32
#: At most this many circles are expanded together, those whose smallest A* key is within
#: ``BATCH_REACH`` times the bound's excess over the straight distance of the first one's.
BATCH, BATCH_REACH = 32, 0.25
#: Slack of the length bound relative to the scene's size (float64 rounding of the sums).
BOUND_SLACK = 1e-9
#: How far (radians) inside its corner's wedge a tangent's normal must be for the segment
#: not to be measured against the footprint it touches (it cannot come closer than the
#: footprint's radius): well above the wedge tests' slack, 1e-9.
STRICT = 1e-7
#: Start and goal node ids.
_START, _GOAL = -1, -2


def planning_radius(rho: float, scale: float) -> float:
    """The radius footprints are planned with: ``rho`` grown by :data:`MARGIN` and by
    :data:`TOLERANCE` of the scene's scale, twice the tolerance of the tangency tests (so that a
    segment accepted as touching still keeps ``rho``)."""
    return rho * (1 + MARGIN) + 4 * TOLERANCE * scale


@dataclass(frozen=True)
class Piece:
    """One piece of a line-and-arc route on the ground.

    A line from ``start`` to ``end`` (``circle`` is -1), or an arc of the circle
    ``(centre, radius)`` from angle ``angle0`` turning by ``turn`` radians (positive
    counter-clockwise) from ``start`` to ``end``.
    """

    start: Array
    end: Array
    circle: int = -1
    centre: Array | None = None
    radius: float = 0.0
    angle0: float = 0.0
    turn: float = 0.0

    @property
    def length(self) -> float:
        if self.circle < 0:
            return float(np.linalg.norm(self.end - self.start))
        return abs(self.turn) * self.radius


@dataclass
class _Circles:
    centre: Array  # (N, 2)
    radius: Array  # (N,) planning radius
    owner: Index  # (N,) footprint index
    wedge0: Array  # (N,) ccw start angle of the corner's boundary arc
    wedge: Array  # (N,) its angular extent (2 pi for a disc)


def _padded(footprints: list[Footprint]) -> tuple[Array, Array]:
    """The footprints' polygons padded to one vertex count: (n, K, 2) and counts (n,)."""
    k = np.array([len(f.vertices) for f in footprints], int)
    kmax = int(k.max()) if len(k) else 1
    verts = np.zeros((len(footprints), kmax, 2))
    for i, f in enumerate(footprints):
        verts[i, : k[i]] = f.vertices
        verts[i, k[i]:] = f.vertices[-1]
    return verts, k


def _circles(verts: Array, count: Array, radii: Array) -> _Circles:
    """The corner circles of padded polygons, in footprint then vertex order, with the
    arc of each that lies on its footprint's boundary (between the outward normals of
    the corner's two edges)."""
    n = count.astype(np.intp)
    owner = np.repeat(np.arange(len(n)), n)
    k = n[owner]
    local = np.arange(len(owner)) - np.repeat(np.cumsum(n) - n, n)
    v = verts[owner, local]
    e_in = v - verts[owner, (local - 1) % k]
    e_out = verts[owner, (local + 1) % k] - v
    a_in = np.arctan2(-e_in[:, 0], e_in[:, 1])  # outward normal (e_y, -e_x) of a ccw polygon
    a_out = np.arctan2(-e_out[:, 0], e_out[:, 1])
    disc = k == 1
    wedge0 = np.where(disc, 0.0, a_in)
    wedge = np.where(disc, g2.TAU, np.where(k > 2, np.mod(a_out - a_in, g2.TAU), np.pi))
    return _Circles(v.reshape(-1, 2), radii[owner], owner, wedge0, wedge)


def _rot(u: Array, ang: Array) -> Array:
    c, s = np.cos(ang), np.sin(ang)
    return np.stack([c * u[..., 0] - s * u[..., 1], s * u[..., 0] + c * u[..., 1]], -1)


def _in_wedge(p: Array, ci: Index, circ: _Circles) -> Mask:
    """Whether the tangent line at ``p`` (n, 2) on circle ``ci`` (n,) keeps the circle's
    footprint on one side: a line supports a convex polygon at a corner exactly when its
    outward normal lies in the corner's normal cone, the wedge of the corner's boundary
    arc."""
    nrm = p - circ.centre[ci]
    ang = np.arctan2(nrm[:, 1], nrm[:, 0])
    return (circ.wedge[ci] >= g2.TAU) | (np.mod(ang - circ.wedge0[ci] + 1e-9, g2.TAU) <= circ.wedge[ci] + 2e-9)


def _strictly_in_wedge(p: Array, ci: Index, circ: _Circles) -> Mask:
    """Whether the tangent line at ``p`` (n, 2) on circle ``ci`` (n,) supports its footprint
    with its normal :data:`STRICT` radians inside the corner's wedge: the footprint is
    then on one side of the line (touching it at ``p`` only), and a segment along it keeps
    the footprint's radius from its polygon without measuring it."""
    nrm = p - circ.centre[ci]
    ang = np.arctan2(nrm[:, 1], nrm[:, 0])
    w = circ.wedge[ci]
    return (w >= g2.TAU) | (np.mod(ang - circ.wedge0[ci] - STRICT, g2.TAU) <= w - 2 * STRICT)


def _sense(p: Array, centre: Array, direction: Array) -> Index:
    """+1 where travel along ``direction`` at ``p`` on a circle about ``centre`` is
    counter-clockwise, else -1 (all (n, 2))."""
    return np.where(g2.cross(p - centre, direction) > 0, 1, -1).astype(np.intp)


def _point_tangents(q: Array, ci: Index, circ: _Circles) -> tuple[Array, Index, Index]:
    """The tangent points from the point ``q`` (2,) to circles ``ci``, both tangents:
    points (t, 2), their circles (t,) and which tangent (+1 / -1, the rotation's sign)."""
    v = q - circ.centre[ci]
    d = np.linalg.norm(v, axis=-1)
    ok = d >= circ.radius[ci]  # a point on a circle is its own tangent point
    ci, v, d = ci[ok], v[ok], d[ok]
    r = circ.radius[ci]
    beta = np.arccos(np.clip(r / d, -1, 1))
    u = v / d[:, None]
    pts = [circ.centre[ci] + r[:, None] * _rot(u, sgn * beta) for sgn in (1.0, -1.0)]
    return (np.concatenate(pts), np.concatenate([ci, ci]),
            np.r_[np.ones(len(ci), np.intp), -np.ones(len(ci), np.intp)])


def _bitangents(src: Index, ci: Index, circ: _Circles) -> tuple[Array, Array, Index, Index]:
    """The four tangents from each circle ``src`` to the circle ``ci`` of the same place
    (pairs, (p,) each; outer and inner, both sides): points on the first circle (t, 2), on
    the second (t, 2), and the two circles (t,) each."""
    c1, r1 = circ.centre[src], circ.radius[src]
    c2, r2 = circ.centre[ci], circ.radius[ci]
    dv = c2 - c1
    d = np.linalg.norm(dv, axis=-1)
    safe = np.where(d > 0, d, 1.0)
    u = dv / safe[:, None]
    t1s, t2s, i1, i2 = [], [], [], []
    for inner in (False, True):
        cosa = ((r1 + r2) if inner else (r1 - r2)) / safe
        ok = (d > 0) & (np.abs(cosa) < 1)
        alpha = np.arccos(np.clip(cosa[ok], -1, 1))
        for sgn in (1.0, -1.0):
            nrm = _rot(u[ok], sgn * alpha)
            t1s.append(c1[ok] + r1[ok, None] * nrm)
            t2s.append(c2[ok] + (-1 if inner else 1) * r2[ok, None] * nrm)
            i1.append(src[ok])
            i2.append(ci[ok])
    return np.concatenate(t1s), np.concatenate(t2s), np.concatenate(i1), np.concatenate(i2)


class _Nodes:
    """The search's nodes, grown as circles are reached: arrivals at a tangent point.

    Node ``i`` is reached by the segment from ``dep[i]`` to ``xy[i]``; it lies on circle
    ``circle[i]`` (-2 for the goal) at angle ``theta[i]``, travelling in ``sense[i]``.
    """

    def __init__(self) -> None:
        self.size = 0
        cap = 1024
        self.xy = np.zeros((cap, 2))
        self.dep = np.zeros((cap, 2))
        self.circle = np.zeros(cap, np.intp)
        self.theta = np.zeros(cap)
        self.sense = np.zeros(cap, np.intp)
        self.h = np.zeros(cap)
        self.best = np.full(cap, np.inf)
        self.prev = np.full(cap, _START, np.intp)
        self.sweep = np.zeros(cap)

    def add(self, xy: Array, dep: Array, circle: Index, theta: Array, sense: Index, h: Array) -> int:
        """Append len(xy) nodes; returns the first one's id."""
        base, n = self.size, len(xy)
        if base + n > len(self.best):
            cap = max(2 * len(self.best), base + n)
            for name, fill in (("xy", 0.0), ("dep", 0.0), ("circle", 0), ("theta", 0.0), ("sense", 0), ("h", 0.0),
                               ("best", np.inf), ("prev", _START), ("sweep", 0.0)):
                old = getattr(self, name)
                new = np.full((cap,) + old.shape[1:], fill, old.dtype)
                new[:base] = old[:base]
                setattr(self, name, new)
        sl = slice(base, base + n)
        self.xy[sl], self.dep[sl], self.circle[sl] = xy, dep, circle
        self.theta[sl], self.sense[sl], self.h[sl] = theta, sense, h
        self.size = base + n
        return base


@dataclass
class _Departures:
    """The tangents leaving one circle (or the start) in one sense: the angle of their
    departure point on the circle (n,), their length (n,) and the node each reaches
    (``base`` .. ``base + n - 1``)."""

    theta: Array
    length: Array
    base: int


class _Search:
    """Lazy A* over the tangent visibility graph, for one bound ``U`` on the length."""

    def __init__(self, pts: Array, circ: _Circles, grid: FootprintGrid, tol: float, scale: float,
                 bound: float, max_circles: int | None = None) -> None:
        self.start, self.goal = pts[0], pts[1]
        self.circ, self.grid, self.tol = circ, grid, tol
        self.bound = bound + BOUND_SLACK * scale
        self.h_circle = np.linalg.norm(circ.centre - self.goal, axis=-1)
        self.nodes = _Nodes()
        self.done: dict[int, tuple[_Departures | None, _Departures | None, Index]] = {}
        #: the smallest lower bound of a route that was left out (inf: none was)
        self.pruned = np.inf
        #: at most this many circles are reached; beyond, the search gives up
        self.max_circles = max_circles
        self.gave_up = False
        #: the smallest A* key pushed on each circle not yet expanded
        self.pending: dict[int, float] = {}
        #: circles whose smallest key is within this of the one being expanded are expanded with it
        self.batch_reach = BATCH_REACH * (bound - float(np.linalg.norm(pts[1] - pts[0])))

    def _keep(self, lower: Array) -> Mask:
        """Which candidates' lower bounds are within the bound; records the others'."""
        keep = lower <= self.bound
        if not keep.all():
            self.pruned = min(self.pruned, float(lower[~keep].min()))
        return keep

    def _targets(self, f0: float, cs: Index) -> tuple[Index, Index]:
        """Pairs (source circle, target circle) for which a tangent leaving a circle of ``cs``
        can reach the target within the bound (a cheap bound from the centres)."""
        c = self.circ
        r = c.radius
        q, reach = c.centre[cs], r[cs]
        lower = (f0 - self.h_circle[cs] - 2 * reach)[:, None] + np.maximum(
            np.linalg.norm(c.centre[None] - q[:, None], axis=-1) - r[None], reach[:, None]) + (self.h_circle - r)[None]
        own = (np.arange(len(cs)), cs)
        lower[own] = -np.inf  # not a target (and not a route left out)
        keep = self._keep(lower)
        keep[own] = False
        bi, ti = np.nonzero(keep)
        return cs[bi], ti

    def _arrivals(self, p: Array, t: Array, ci: Index, direction: Array, sgn: Index | None) -> tuple[Index, Array]:
        """Senses and angles at the arrival points ``t`` on circles ``ci`` (-2: the goal)."""
        on = ci >= 0
        sense = np.zeros(len(t), np.intp)
        theta = np.zeros(len(t))
        cc = self.circ.centre[ci[on]]
        sense[on] = _sense(t[on], cc, direction[on])
        theta[on] = np.arctan2(t[on, 1] - cc[:, 1], t[on, 0] - cc[:, 0])
        if sgn is not None:  # a zero-length tangent joins its circle in both senses
            zero = on & (np.linalg.norm(t - p, axis=-1) <= self.tol)
            sense[zero] = sgn[zero]
        return sense, theta

    def _touched(self, p: Array, ci: Index) -> Index:
        """The footprint each tangent point ``p`` (n, 2) on circle ``ci`` (n,; < 0 for the start
        or goal) touches, where its line strictly supports it (else -1: to be measured)."""
        out = np.full(len(p), -1, np.intp)
        on = np.flatnonzero(ci >= 0)
        strict = _strictly_in_wedge(p[on], ci[on], self.circ)
        out[on[strict]] = self.circ.owner[ci[on[strict]]]
        return out

    def _store(self, p: Array, t: Array, ci: Index, sense: Index, theta: Array) -> int:
        h = np.linalg.norm(t - self.goal, axis=-1)
        return self.nodes.add(t, p, ci, theta, sense, h)

    def _expand_start(self) -> _Departures:
        """The tangents from the start: to the goal and to every circle within the bound."""
        s = self.start
        c = self.circ
        lower = np.maximum(np.linalg.norm(c.centre - s, axis=-1) - c.radius, 0.0) + self.h_circle - c.radius
        ci = np.flatnonzero(self._keep(lower))
        t, ci, sgn = _point_tangents(s, ci, c)
        zero = np.linalg.norm(t - s, axis=-1) <= self.tol
        t[zero] = s  # the start on a circle: its own tangent point
        lower = np.linalg.norm(t - s, axis=-1) + np.linalg.norm(t - self.goal, axis=-1)
        keep = self._keep(lower) & _in_wedge(t, ci, self.circ)
        t, ci, sgn = t[keep], ci[keep], sgn[keep]
        t = np.concatenate([self.goal[None], t])
        ci = np.r_[_GOAL, ci]
        sgn = np.r_[0, sgn]
        p = np.repeat(s[None], len(t), 0)
        free = self.grid.segments_clear(p, t, 2 * self.tol, (self._touched(t, ci),))
        p, t, ci, sgn = p[free], t[free], ci[free], sgn[free]
        sense, theta = self._arrivals(p, t, ci, t - p, sgn)
        base = self._store(p, t, ci, sense, theta)
        return _Departures(np.zeros(len(t)), np.linalg.norm(t - p, axis=-1), base)

    def _expand_circles(self, cs: Index, f0: float) -> None:
        """Make the tangents leaving each circle of ``cs`` that can lie on a route within the
        bound, given that every arrival on these circles has an A* key >= ``f0``: stored by
        circle and sense (+1, -1) in :attr:`done`, with the footprints near the circle (for
        its arcs).  Several circles at once: the array calls cost the same for one."""
        circ = self.circ
        src, ci = self._targets(f0, cs)
        p_goal, src_goal, sgn_goal = _point_tangents(self.goal, cs, circ)
        zero = np.linalg.norm(p_goal - self.goal, axis=-1) <= self.tol
        p_goal[zero] = self.goal  # the goal on the circle
        p_pair, t_pair, src_pair, ci_pair = _bitangents(src, ci, circ)
        p = np.concatenate([p_goal, p_pair])
        t = np.concatenate([np.repeat(self.goal[None], len(p_goal), 0), t_pair])
        src = np.r_[src_goal, src_pair]
        ci = np.r_[np.full(len(p_goal), _GOAL, np.intp), ci_pair]
        seg = np.linalg.norm(t - p, axis=-1)
        lower = f0 - np.linalg.norm(p - self.goal, axis=-1) + seg + np.linalg.norm(t - self.goal, axis=-1)
        keep = self._keep(lower) & _in_wedge(p, src, circ)
        on = keep & (ci >= 0)
        keep[on] = _in_wedge(t[on], ci[on], circ)
        p, t, src, ci, seg = p[keep], t[keep], src[keep], ci[keep], seg[keep]
        goal_sgn = np.r_[sgn_goal, np.zeros(len(p_pair), np.intp)][keep]
        free = self.grid.segments_clear(p, t, 2 * self.tol, (self._touched(p, src), self._touched(t, ci)))
        p, t, src, ci, seg, goal_sgn = p[free], t[free], src[free], ci[free], seg[free], goal_sgn[free]
        direction = t - p
        cc = circ.centre[src]
        leave = _sense(p, cc, direction)
        zero = (ci == _GOAL) & (seg <= self.tol)
        leave[zero] = goal_sgn[zero]  # a zero-length tangent leaves in both senses
        sense, theta = self._arrivals(p, t, ci, direction, None)
        ang = np.arctan2(p[:, 1] - cc[:, 1], p[:, 0] - cc[:, 0])
        order = np.lexsort((-leave, src))  # by circle, then ccw before cw
        bounds = np.searchsorted(src[order] * 2 + (leave[order] < 0), np.arange(2 * circ.owner.size + 1))
        for c in cs.tolist():
            groups: list[_Departures | None] = []
            for j in (2 * c, 2 * c + 1):
                k = order[bounds[j]:bounds[j + 1]]
                if not len(k):
                    groups.append(None)
                    continue
                base = self._store(p[k], t[k], ci[k], sense[k], theta[k])
                groups.append(_Departures(ang[k], seg[k], base))
            near = self.grid.near_discs(circ.centre[c], float(circ.radius[c]))
            self.done[c] = (groups[0], groups[1], near[near != circ.owner[c]])

    def _batch(self, c: int, f: float, room: int) -> Index:
        """Circle ``c``, reached with key ``f``, and up to ``room - 1`` circles the search will
        soon reach (their smallest key within :attr:`batch_reach` of ``f``): every later
        arrival on them has a key >= ``f`` too."""
        out = [c]
        reach = f + self.batch_reach
        for k, fk in sorted(self.pending.items(), key=lambda item: (item[1], item[0])):
            if len(out) >= room or fk > reach:
                break
            if k != c and k not in self.done:
                out.append(k)
        for k in out:
            self.pending.pop(k, None)
        return np.array(out, np.intp)

    def _relax(self, u: int, g: float, dep: _Departures, sweep: Array, ok: Mask,
               heap: list[tuple[float, float, int]]) -> None:
        nodes = self.nodes
        n = len(dep.length)
        sl = slice(dep.base, dep.base + n)
        r = 0.0 if u == _START else float(self.circ.radius[nodes.circle[u]])
        cost = g + sweep * r + dep.length
        f = cost + nodes.h[sl]
        ok &= self._keep(f) & (cost < nodes.best[sl] - 1e-15)
        pending = self.pending
        for k in np.flatnonzero(ok):
            v = dep.base + int(k)
            nodes.best[v] = cost[k]
            nodes.prev[v] = u
            nodes.sweep[v] = sweep[k]
            fv = float(f[k])
            heapq.heappush(heap, (fv, float(cost[k]), v))
            c = int(nodes.circle[v])
            if c >= 0 and fv < pending.get(c, np.inf) and c not in self.done:
                pending[c] = fv

    def _arcs(self, u: int, dep: _Departures, near: Index) -> tuple[Array, Mask]:
        """Sweeps from node ``u`` along its circle, in its sense, to each departure, and
        whether each such arc lies on the footprint's boundary and meets no other footprint."""
        nodes, circ = self.nodes, self.circ
        c, s, a = int(nodes.circle[u]), int(nodes.sense[u]), float(nodes.theta[u])
        sweep = np.mod(s * (dep.theta - a), g2.TAU)
        ccw_start = np.where(s > 0, a, a - sweep)  # the arc as a ccw sweep
        ok = np.ones(len(sweep), bool)
        if circ.wedge[c] < g2.TAU:
            ok = np.mod(ccw_start - circ.wedge0[c] + 1e-9, g2.TAU) + sweep <= circ.wedge[c] + 2e-9
        test = np.flatnonzero(ok & (sweep > 0))
        if len(near) and len(test):
            grid = self.grid
            ai = np.repeat(test, len(near))
            oi = np.tile(near, len(test))
            d = g2.arc_polygon(np.broadcast_to(circ.centre[c], (len(ai), 2)), np.full(len(ai), circ.radius[c]),
                               ccw_start[ai], sweep[ai], grid.verts[oi], grid.count[oi])
            ok[ai[d < grid.rho[oi] - 2 * self.tol]] = False
        return sweep, ok

    def run(self) -> list[Piece] | None:
        nodes = self.nodes
        heap: list[tuple[float, float, int]] = []
        start = self._expand_start()
        self._relax(_START, 0.0, start, np.zeros(len(start.length)), np.ones(len(start.length), bool), heap)
        closed: set[int] = set()
        while heap:
            f, g, u = heapq.heappop(heap)
            if u in closed or g > nodes.best[u]:
                continue
            closed.add(u)
            c = int(nodes.circle[u])
            if c == _GOAL:
                return self._pieces(u)
            if c not in self.done:
                room = BATCH if self.max_circles is None else self.max_circles - len(self.done)
                if room <= 0:
                    self.gave_up = True
                    return None
                self._expand_circles(self._batch(c, f, room), f)
            ccw, cw, near = self.done[c]
            dep = ccw if nodes.sense[u] > 0 else cw
            if dep is None:
                continue
            sweep, ok = self._arcs(u, dep, near)
            self._relax(u, g, dep, sweep, ok, heap)
        return None

    def _pieces(self, v: int) -> list[Piece]:
        nodes, circ = self.nodes, self.circ
        chain = []
        while v != _START:
            chain.append(v)
            v = int(nodes.prev[v])
        pieces: list[Piece] = []
        for w in reversed(chain):
            u = int(nodes.prev[w])
            sweep = float(nodes.sweep[w])
            dep, end = nodes.dep[w].copy(), nodes.xy[w].copy()
            if u != _START and sweep > 0:
                ci = int(nodes.circle[u])
                cc = circ.centre[ci]
                a0 = float(nodes.theta[u])
                pieces.append(Piece(nodes.xy[u].copy(), dep, ci, cc.copy(), float(circ.radius[ci]), a0,
                                    float(nodes.sense[u]) * sweep))
            if np.linalg.norm(end - dep) > 0:
                pieces.append(Piece(dep, end))
        return pieces


def shortest_ground_route(points: Array, footprints: list[Footprint]) -> tuple[list[Piece], float] | None:
    """The shortest route from ``points[0]`` to ``points[1]`` avoiding the footprints.

    Parameters
    ----------
    points : ndarray, shape (2, 2)
        Start and goal, outside every footprint.
    footprints : list of Footprint

    Returns
    -------
    (pieces, length) or None
        The route as lines and arcs (planned around footprints grown by
        :data:`MARGIN`), and its length; None when the goal cannot be reached.
    """
    pts = np.asarray(points, float)
    straight = float(np.linalg.norm(pts[1] - pts[0]))
    # the size the tolerances are relative to: the start's and goal's (not the far
    # obstacles', so that an obstacle away from the route changes nothing)
    scale = float(np.abs(pts).max() + straight + 1.0)
    tol = TOLERANCE * scale
    if not footprints:
        return [Piece(pts[0].copy(), pts[1].copy())], straight
    verts, count = _padded(footprints)
    f_rho = np.array([f.rho for f in footprints], float)
    rho = f_rho * (1 + MARGIN) + 4 * TOLERANCE * scale  # planning_radius, for every footprint
    # a start or goal between a footprint and its planning radius (outside the one, inside
    # the other) keeps half its room: that footprint is planned closer
    room = g2.point_segment(pts[:, None, None], verts[None], np.roll(verts, -1, axis=1)[None]).min(axis=(0, 2))
    close = room < rho + tol
    rho[close] = np.minimum(rho[close], f_rho[close] + (room[close] - f_rho[close]) / 2)
    circ = _circles(verts, count, rho)
    real = np.arange(verts.shape[1])[None, :] < count[:, None]
    centre = (verts * real[..., None]).sum(axis=1) / count[:, None]
    bound = np.where(real, np.linalg.norm(verts - centre[:, None], axis=-1), 0.0).max(axis=1)
    grid = FootprintGrid(verts, count, rho, centre, bound)

    excess = FIRST_EXCESS * straight
    checked = False
    while True:
        search = _Search(pts, circ, grid, tol, scale, straight + excess)
        pieces = search.run()
        if pieces is None and not checked and len(search.done) >= CHECK_AFTER:
            # many circles reached and no route within the bound: is the goal enclosed?
            checked = True
            back = _Search(pts[::-1], circ, grid, tol, scale, np.inf, CHECK_CIRCLES)
            found = back.run()
            if found is not None:  # the exact shortest route (no bound), from the goal
                pieces = _reversed(found)
            elif not back.gave_up:
                return None
        if pieces is not None:
            return pieces, float(sum(p.length for p in pieces))
        if np.isinf(search.pruned):  # nothing was left out: there is no route
            return None
        # the next bound takes in at least the smallest route left out
        excess = max(EXCESS_GROWTH * excess, search.pruned - straight)


def _reversed(pieces: list[Piece]) -> list[Piece]:
    """The same route travelled from its end to its start."""
    out = []
    for p in reversed(pieces):
        if p.circle < 0:
            out.append(Piece(p.end, p.start))
        else:
            out.append(Piece(p.end, p.start, p.circle, p.centre, p.radius, p.angle0 + p.turn, -p.turn))
    return out
