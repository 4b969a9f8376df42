"""Reference: the exact shortest route in the plane among discs, written for the tests.

Independent of ``pathglide.core.avoidance`` (plain Python floats and ``math``, its own
formulas): the tangent points of every disc from the start, the goal and the other
discs, joined by straight segments that no disc's interior crosses and by arcs of a disc
between any two of its tangent points (both ways round) that no other disc's interior
crosses; Dijkstra over that graph.  The graph holds every path that is a candidate for
the shortest (a taut string wraps discs along arcs and leaves them tangentially) and
only feasible ones, so its shortest path is the shortest route.  It does not track the
sense of travel on a disc (the graph may join an arrival and a departure in opposite
senses), which only adds feasible paths that are never shorter.
"""

from __future__ import annotations

import heapq
import math

TAU = 2 * math.pi
EPS = 1e-9


def _seg_point_dist(ax, ay, bx, by, px, py):
    dx, dy = bx - ax, by - ay
    L2 = dx * dx + dy * dy
    t = 0.0 if L2 == 0 else max(0.0, min(1.0, ((px - ax) * dx + (py - ay) * dy) / L2))
    return math.hypot(ax + t * dx - px, ay + t * dy - py)


def _segment_free(a, b, discs, tol):
    return all(_seg_point_dist(a[0], a[1], b[0], b[1], cx, cy) >= r - tol for cx, cy, r in discs)


def _arc_free(centre, r, t0, sweep, discs, skip, tol):
    """Whether the ccw arc from angle t0 by sweep stays out of every other disc."""
    cx, cy = centre
    for j, (dx, dy, dr) in enumerate(discs):
        if j == skip:
            continue
        ang = math.atan2(dy - cy, dx - cx)
        d = math.hypot(dx - cx, dy - cy)
        if (ang - t0) % TAU <= sweep:
            closest = abs(d - r)
        else:
            closest = min(math.hypot(cx + r * math.cos(a) - dx, cy + r * math.sin(a) - dy)
                          for a in (t0, t0 + sweep))
        if closest < dr - tol:
            return False
    return True


def _tangents_from_point(p, c, r):
    d = math.hypot(p[0] - c[0], p[1] - c[1])
    if d <= r:
        return []
    base = math.atan2(p[1] - c[1], p[0] - c[0])
    off = math.acos(r / d)
    return [(c[0] + r * math.cos(base + s * off), c[1] + r * math.sin(base + s * off)) for s in (1, -1)]


def _tangents_between(c1, r1, c2, r2):
    """Pairs of tangent points of the (up to) 4 common tangents of two circles."""
    d = math.hypot(c2[0] - c1[0], c2[1] - c1[1])
    out = []
    base = math.atan2(c2[1] - c1[1], c2[0] - c1[0])
    for inner in (False, True):
        k = (r1 + r2) if inner else (r1 - r2)
        if d <= abs(k) or d == 0:
            continue
        off = math.acos(k / d)
        for s in (1, -1):
            a = base + s * off
            nx, ny = math.cos(a), math.sin(a)
            p1 = (c1[0] + r1 * nx, c1[1] + r1 * ny)
            sign = -1 if inner else 1
            p2 = (c2[0] + sign * r2 * nx, c2[1] + sign * r2 * ny)
            out.append((p1, p2))
    return out


def shortest_route_among_discs(start, goal, discs):
    """Length of the shortest route from ``start`` to ``goal`` avoiding open discs.

    ``discs`` is a list of ``(x, y, r)``; ``start``, ``goal`` are ``(x, y)`` outside
    them.  Returns ``math.inf`` when the goal cannot be reached.
    """
    discs = [(float(x), float(y), float(r)) for x, y, r in discs]
    scale = 1.0 + max([abs(v) for d in discs for v in d] + [abs(v) for v in (*start, *goal)])
    tol = EPS * scale
    nodes = [tuple(start), tuple(goal)]
    on_disc = [None, None]
    edges = {}

    def add(p, disc):
        nodes.append(p)
        on_disc.append(disc)
        return len(nodes) - 1

    def link(a, b, w):
        edges.setdefault(a, []).append((b, w))
        edges.setdefault(b, []).append((a, w))

    if _segment_free(start, goal, discs, tol):
        link(0, 1, math.dist(start, goal))
    for i, (cx, cy, r) in enumerate(discs):
        for k, p in ((0, start), (1, goal)):
            for t in _tangents_from_point(p, (cx, cy), r):
                if _segment_free(p, t, discs, tol):
                    link(k, add(t, i), math.dist(p, t))
    for i in range(len(discs)):
        for j in range(i + 1, len(discs)):
            ci, cj = discs[i], discs[j]
            for p1, p2 in _tangents_between(ci[:2], ci[2], cj[:2], cj[2]):
                if _segment_free(p1, p2, discs, tol):
                    link(add(p1, i), add(p2, j), math.dist(p1, p2))
    for i, (cx, cy, r) in enumerate(discs):
        members = [n for n, d in enumerate(on_disc) if d == i]
        for a in members:
            for b in members:
                if a >= b:
                    continue
                ta = math.atan2(nodes[a][1] - cy, nodes[a][0] - cx)
                tb = math.atan2(nodes[b][1] - cy, nodes[b][0] - cx)
                sweep = (tb - ta) % TAU
                if _arc_free((cx, cy), r, ta, sweep, discs, i, tol):
                    link(a, b, r * sweep)
                if _arc_free((cx, cy), r, tb, TAU - sweep, discs, i, tol):
                    link(a, b, r * (TAU - sweep))
    dist = {0: 0.0}
    heap = [(0.0, 0)]
    while heap:
        d, u = heapq.heappop(heap)
        if u == 1:
            return d
        if d > dist.get(u, math.inf):
            continue
        for v, w in edges.get(u, []):
            if d + w < dist.get(v, math.inf):
                dist[v] = d + w
                heapq.heappush(heap, (d + w, v))
    return math.inf
