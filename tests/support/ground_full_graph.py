"""Test-only reference: the exhaustive tangent visibility graph on the ground.

This is the planner's first search (``core/avoidance/ground.py`` up to commit 85e4705),
kept as a brute-force oracle for the lazy search that replaced it: it builds **every**
candidate tangent (point-circle and circle-circle, for all pairs of corner circles),
tests each against the footprints, adds every arc, and runs A* over the whole graph.
Its cost grows with the square of the corner circles (17-54 s at 1 000 obstacles), so
the tests run it on small random fields and compare route lengths.

Original description:
The exact shortest route on the ground among rounded convex polygons.

Every footprint (:class:`~.shapes.Footprint`) is the convex hull of circles of one radius
around its polygon's corners, so the shortest route among them is made of straight
segments tangent to those *corner circles* and arcs along them (a taut string).  The
tangent visibility graph holds every candidate:

- nodes: the start and the goal, and the tangent points on the corner circles;
- segment edges: start-goal, point-to-circle tangents (2 a circle) and circle-to-circle
  bitangents (4 a pair), kept when the line supports the footprints it touches (it
  does not cut into them) and no footprint comes closer than its radius (exact,
  vectorised: every segment against every nearby polygon at once);
- arc edges: along each corner circle, in each sense, from each tangent point to the
  next, kept when the arc lies on the footprint's boundary (within the corner's angle)
  and meets no other footprint (exact arc-polygon distance).

A* over that graph (the straight distance as the heuristic) gives the shortest route,
tangent-continuous by construction (a segment leaves a circle along the circle's
tangent).  Footprints are planned slightly grown (:data:`MARGIN` of their radius) so
that the Bézier form of the route, whose arcs are approximations, keeps the clearance:
see :mod:`.certify`.
"""

from __future__ import annotations

import heapq
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from pathglide.core.avoidance import geometry2d as g2
from pathglide.core.avoidance.shapes import Footprint

Array = NDArray[np.float64]
Mask = NDArray[np.bool_]
Index = NDArray[np.intp]

#: Relative growth of the footprints for planning: the route's length grows by at most
#: this fraction of the arcs' length; the Bézier arcs' certificate needs room to hold.
MARGIN = 1e-5
#: Tolerance of the tangency tests relative to the scene's size (the start's and goal's
#: coordinates and distance): well above float64 rounding, well below any clearance.
TOLERANCE = 1e-12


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
    owner: Array  # (N,) footprint index
    wedge0: Array  # (N,) ccw start angle of the corner's boundary arc
    wedge: Array  # (N,) its angular extent (2 pi for a disc)


def _padded(footprints: list[Footprint]) -> tuple[Array, Array]:
    k = np.array([len(f.vertices) for f in footprints], int)
    kmax = int(k.max()) if len(k) else 1
    verts = np.zeros((len(footprints), kmax, 2))
    for i, f in enumerate(footprints):
        verts[i, : k[i]] = f.vertices
        verts[i, k[i]:] = f.vertices[-1]
    return verts, k


def _circles(footprints: list[Footprint], radii: Array) -> _Circles:
    cs, rs, owners, w0, ws = [], [], [], [], []
    for j, f in enumerate(footprints):
        v = f.vertices
        rho = float(radii[j])
        k = len(v)
        for i in range(k):
            cs.append(v[i])
            rs.append(rho)
            owners.append(j)
            if k == 1:
                w0.append(0.0)
                ws.append(g2.TAU)
                continue
            e_in = v[i] - v[i - 1]
            e_out = v[(i + 1) % k] - v[i]
            a_in = np.arctan2(-e_in[0], e_in[1])  # outward normal (e_y, -e_x) of a ccw polygon
            a_out = np.arctan2(-e_out[0], e_out[1])
            w0.append(a_in)
            ws.append(float(np.mod(a_out - a_in, g2.TAU)) if k > 2 else np.pi)
    return _Circles(np.array(cs, float).reshape(-1, 2), np.array(rs, float), np.array(owners, int),
                    np.array(w0, float), np.array(ws, float))


def _rot(u: Array, ang: Array) -> Array:
    c, s = np.cos(ang), np.sin(ang)
    return np.stack([c * u[..., 0] - s * u[..., 1], s * u[..., 0] + c * u[..., 1]], -1)


def _candidates(points: Array, circ: _Circles) -> tuple[Array, Array, Index, Index]:
    """Every tangent segment: endpoints (S, 2) x 2 and their circles (-1 - point index)."""
    p0s: list[Array] = []
    p1s: list[Array] = []
    i0s: list[Index] = []
    i1s: list[Index] = []
    n_p = len(points)
    for a in range(n_p):  # point to point
        for b in range(a + 1, n_p):
            p0s.append(points[a:a + 1])
            p1s.append(points[b:b + 1])
            i0s.append(np.array([-1 - a]))
            i1s.append(np.array([-1 - b]))
    n = len(circ.radius)
    if n:
        for a in range(n_p):  # point to circle, both tangents
            v = points[a] - circ.centre
            d = np.linalg.norm(v, axis=-1)
            ok = d >= circ.radius  # a point on a circle is its own tangent point
            beta = np.arccos(np.clip(circ.radius[ok] / d[ok], -1, 1))
            u = v[ok] / d[ok, None]
            for sgn in (1.0, -1.0):
                t = circ.centre[ok] + circ.radius[ok, None] * _rot(u, sgn * beta)
                p0s.append(np.repeat(points[a:a + 1], len(t), 0))
                p1s.append(t)
                i0s.append(np.full(len(t), -1 - a))
                i1s.append(np.flatnonzero(ok))
        ia, ib = np.triu_indices(n, 1)
        c1, c2, r1, r2 = circ.centre[ia], circ.centre[ib], circ.radius[ia], circ.radius[ib]
        dv = c2 - c1
        d = np.linalg.norm(dv, axis=-1)
        u = dv / np.where(d > 0, d, 1.0)[:, None]
        for inner in (False, True):
            cosa = ((r1 + r2) if inner else (r1 - r2)) / np.where(d > 0, d, 1.0)
            ok = (d > 0) & (np.abs(cosa) < 1)
            alpha = np.arccos(np.clip(cosa[ok], -1, 1))
            for sgn in (1.0, -1.0):
                nrm = _rot(u[ok], sgn * alpha)
                t1 = c1[ok] + r1[ok, None] * nrm
                t2 = c2[ok] + (-1 if inner else 1) * r2[ok, None] * nrm
                p0s.append(t1)
                p1s.append(t2)
                i0s.append(ia[ok])
                i1s.append(ib[ok])
    return (np.concatenate(p0s), np.concatenate(p1s), np.concatenate(i0s), np.concatenate(i1s))


def _supports(p: Array, idx: Index, circ: _Circles) -> Mask:
    """Whether the tangent line at ``p`` (on circle ``idx``; points always pass) keeps
    its own footprint on one side: a line supports a convex polygon at a corner exactly
    when its outward normal lies in the corner's normal cone, the wedge of the corner's
    boundary arc."""
    ok = np.ones(len(p), bool)
    on = np.flatnonzero(idx >= 0)
    if not len(on):
        return ok
    ci = idx[on]
    nrm = p[on] - circ.centre[ci]
    ang = np.arctan2(nrm[:, 1], nrm[:, 0])
    ok[on] = (circ.wedge[ci] >= g2.TAU) | (np.mod(ang - circ.wedge0[ci] + 1e-9, g2.TAU) <= circ.wedge[ci] + 2e-9)
    return ok


def _clear(p0: Array, p1: Array, fp_verts: Array, fp_count: Array, fp_rho: Array,
           bound_c: Array, bound_r: Array, tol: float) -> Mask:
    """Whether each segment stays at least ``rho`` from every footprint (within ``tol``).

    The footprints are binned on a grid of cells of side ``h``, at least 1.16 times the
    largest bounding radius ``R`` (centre to farthest point, ``rho`` included): a
    footprint that reaches a segment has its centre within ``R`` of it, hence within
    ``sqrt(R^2 + (h/2)^2) <= h`` of one of the segment's points spaced ``h`` apart, hence
    in the 3 x 3 cells around that point.  Each segment is walked from both ends inwards,
    one point a step, every segment at once, and dropped when a footprint blocks it: in
    a crowded field most are blocked a few steps from an end.  The distances are exact.
    """
    n = len(p0)
    out = np.ones(n, bool)
    if not len(fp_rho) or not n:
        return out
    reach = bound_r + fp_rho
    lo, hi = bound_c.min(axis=0), bound_c.max(axis=0)
    h = max(1.16 * float(reach.max()), float((hi - lo).max()) / max(np.sqrt(4.0 * len(reach)), 1.0), 1e-300)
    origin = lo - h
    dims = np.floor((hi - origin) / h).astype(int) + 2
    cell = np.floor((bound_c - origin) / h).astype(int)
    flat = cell[:, 0] * dims[1] + cell[:, 1]
    order = np.argsort(flat, kind="stable")
    per = np.bincount(flat, minlength=int(dims[0] * dims[1]))
    width = int(per.max())
    table = np.full((int(dims[0] * dims[1]), width), -1)
    rank = np.arange(len(flat)) - np.repeat(np.cumsum(per) - per, per)
    table[flat[order], rank] = order
    offsets = np.array([(dx, dy) for dx in (-1, 0, 1) for dy in (-1, 0, 1)])

    length = np.linalg.norm(p1 - p0, axis=-1)
    samples = np.ceil(length / h).astype(int) + 1
    active = np.arange(n)
    step = 0
    while len(active):
        m = samples[active]
        live = step < m
        active = active[live]
        if not len(active):
            break
        m = m[live]
        j = np.where(step % 2 == 0, step // 2, m - 1 - step // 2)  # from both ends inwards
        t = (j / np.maximum(m - 1, 1))[:, None]
        q = p0[active] + t * (p1[active] - p0[active])
        c = np.clip(np.floor((q - origin) / h).astype(int)[:, None, :] + offsets[None], 0, dims - 1)
        cand = table[c[..., 0] * dims[1] + c[..., 1]].reshape(len(active), -1)  # (a, 9 width)
        si, k = np.nonzero(cand >= 0)
        oi = cand[si, k]
        seg = active[si]
        d = g2.point_segment(bound_c[oi], p0[seg], p1[seg]) - bound_r[oi]  # a lower bound first
        close = d < fp_rho[oi]
        d[close] = g2.segment_shape(p0[seg[close]], p1[seg[close]], fp_verts[oi[close]], fp_count[oi[close]])
        blocked = np.unique(seg[d < fp_rho[oi] - tol])
        out[blocked] = False
        active = active[out[active]]
        step += 1
    return out


def shortest_route_full_graph(points: Array, footprints: list[Footprint]) -> tuple[list[Piece], float] | None:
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
    # the size the tolerances are relative to: the start's and goal's (not the far
    # obstacles', so that an obstacle away from the route changes nothing)
    scale = float(np.abs(pts).max() + np.linalg.norm(pts[1] - pts[0]) + 1.0)
    tol = TOLERANCE * scale
    verts, count = _padded(footprints) if footprints else (np.zeros((0, 1, 2)), np.zeros(0, int))
    rho = np.array([planning_radius(f.rho, scale) for f in footprints], float)
    # a start or goal between a footprint and its planning radius (outside the one, inside
    # the other) keeps half its room: that footprint is planned closer
    for f_i, f in enumerate(footprints):
        room = float(g2.point_segment(pts[:, None], f.vertices, np.roll(f.vertices, -1, axis=0)).min())
        if room < rho[f_i] + tol:
            rho[f_i] = min(rho[f_i], f.rho + (room - f.rho) / 2)
    circ = _circles(footprints, rho)
    bc = np.array([f.vertices.mean(axis=0) for f in footprints]).reshape(-1, 2)
    br = np.array([np.linalg.norm(f.vertices - f.vertices.mean(axis=0), axis=-1).max() for f in footprints])

    p0, p1, i0, i1 = _candidates(pts, circ)
    keep = _supports(p0, i0, circ) & _supports(p1, i1, circ)
    p0, p1, i0, i1 = p0[keep], p1[keep], i0[keep], i1[keep]
    keep = _clear(p0, p1, verts, count, rho, bc, br, 2 * tol) if footprints else np.ones(len(p0), bool)
    p0, p1, i0, i1 = p0[keep], p1[keep], i0[keep], i1[keep]
    seg_len = np.linalg.norm(p1 - p0, axis=-1)

    # nodes: (circle or point, x, y, sense); a segment gives two directed edges
    direction = (p1 - p0) / np.where(seg_len > 0, seg_len, 1.0)[:, None]

    def sense(p: Array, idx: Index, d: Array) -> Index:
        s = np.zeros(len(p), np.intp)
        on = idx >= 0
        s[on] = np.where(g2.cross(p[on] - circ.centre[idx[on]], d[on]) > 0, 1, -1)
        return s

    m = len(p0)
    # forward: p0 (departure, sense s0f) -> p1 (arrival, s1f); backward: p1 (dep, -s1f) -> p0 (arr, -s0f)
    # a point on a circle (a zero-length tangent) joins the circle in both senses
    zero = np.flatnonzero(seg_len == 0)
    p0, p1, i0, i1 = (np.concatenate([a, a[zero]]) for a in (p0, p1, i0, i1))
    seg_len, direction = np.concatenate([seg_len, seg_len[zero]]), np.concatenate([direction, direction[zero]])
    m = len(p0)
    s0f, s1f = sense(p0, i0, direction), sense(p1, i1, direction)
    if len(zero):
        both = np.r_[np.ones(len(zero), np.intp), -np.ones(len(zero), np.intp)]
        at = np.r_[zero, m - len(zero) + np.arange(len(zero))]
        s0f[at] = np.where(i0[at] >= 0, both, 0)
        s1f[at] = np.where(i1[at] >= 0, both, 0)
    node_xy = [p0, p1, p1, p0]
    node_circle = [i0, i1, i1, i0]
    node_sense = [s0f, s1f, -s1f, -s0f]
    xy = np.concatenate(node_xy)
    cid = np.concatenate(node_circle)
    sen = np.concatenate(node_sense)
    ids = np.arange(4 * m)
    edges_from = [ids[:m], ids[2 * m:3 * m]]
    edges_to = [ids[m:2 * m], ids[3 * m:]]
    edges_w = [seg_len, seg_len]

    # arc edges along each circle and sense, between consecutive tangent points
    on = cid >= 0
    if on.any():
        idx_on = np.flatnonzero(on)
        c = circ.centre[cid[idx_on]]
        ang = np.arctan2(xy[idx_on, 1] - c[:, 1], xy[idx_on, 0] - c[:, 0])
        key_ang = np.mod(ang * sen[idx_on], g2.TAU)  # increasing along the sense of travel
        order = np.lexsort((key_ang, sen[idx_on], cid[idx_on]))
        o = idx_on[order]
        ka = key_ang[order]
        grp = cid[o] * 2 + (sen[o] > 0)
        starts = np.flatnonzero(np.r_[True, grp[1:] != grp[:-1]])
        ends = np.r_[starts[1:], len(o)]
        a_from, a_to, a_sweep = [], [], []
        for s, e in zip(starts, ends):
            if e - s < 2:
                continue
            nxt = np.r_[np.arange(s + 1, e), s]
            a_from.append(o[s:e])
            a_to.append(o[nxt])
            a_sweep.append(np.mod(ka[nxt] - ka[s:e], g2.TAU))
        if a_from:
            af, at, sw = np.concatenate(a_from), np.concatenate(a_to), np.concatenate(a_sweep)
            ci = cid[af]
            sgn = sen[af]
            cc = circ.centre[ci]
            a_start = np.arctan2(xy[af, 1] - cc[:, 1], xy[af, 0] - cc[:, 0])
            ccw_start = np.where(sgn > 0, a_start, a_start - sw)  # the arc as a ccw sweep
            ok = np.mod(ccw_start - circ.wedge0[ci] + 1e-9, g2.TAU) + sw <= circ.wedge[ci] + 2e-9
            ok |= circ.wedge[ci] >= g2.TAU
            ok &= _arcs_clear(cc, circ.radius[ci], ccw_start, sw, circ.owner[ci], verts, count, rho, bc, br,
                              2 * tol)
            edges_from.append(af[ok])
            edges_to.append(at[ok])
            edges_w.append(sw[ok] * circ.radius[ci[ok]])

    ef, et, ew = np.concatenate(edges_from), np.concatenate(edges_to), np.concatenate(edges_w)
    path = _astar(xy, ef, et, ew, start_nodes=np.flatnonzero(cid == -1), goal_nodes=np.flatnonzero(cid == -2),
                  goal=pts[1])
    if path is None:
        return None
    pieces: list[Piece] = []
    for a, b, w in path:
        if w <= 0:
            continue
        if cid[a] >= 0 and cid[a] == cid[b] and _is_arc(a, b, m):
            ci = int(cid[a])
            cc = circ.centre[ci]
            a0 = float(np.arctan2(xy[a, 1] - cc[1], xy[a, 0] - cc[0]))
            turn = float(sen[a]) * w / circ.radius[ci]
            pieces.append(Piece(xy[a].copy(), xy[b].copy(), ci, cc.copy(), float(circ.radius[ci]), a0, turn))
        else:
            pieces.append(Piece(xy[a].copy(), xy[b].copy()))
    return pieces, float(sum(p.length for p in pieces))


def _is_arc(a: int, b: int, m: int) -> bool:
    """Segment edges join node k (departure) to k + m; anything else is an arc."""
    return not ((a < m and b == a + m) or (2 * m <= a < 3 * m and b == a + m))


def _arcs_clear(c: Array, r: Array, start: Array, sweep: Array, owner: Array, verts: Array, count: Array,
                rho: Array, bc: Array, br: Array, tol: float) -> Mask:
    """Whether each arc stays ``rho`` from every footprint but its own."""
    out = np.ones(len(r), bool)
    if not len(rho):
        return out
    # the footprints near each circle once (arcs share circles), then expanded per arc
    circles, which = np.unique(np.c_[c, r, owner], axis=0, return_inverse=True)
    which = which.ravel()
    near = np.linalg.norm(circles[:, None, :2] - bc[None], axis=-1) < circles[:, 2:3] + br[None] + rho[None]
    near[np.arange(len(circles)), circles[:, 3].astype(int)] = False
    ci, fi = np.nonzero(near)
    first = np.searchsorted(ci, np.arange(len(circles) + 1))
    per = (first[1:] - first[:-1])[which]
    ai = np.repeat(np.arange(len(r)), per)
    offs = np.arange(len(ai)) - np.repeat(np.cumsum(per) - per, per)
    oi = fi[first[which][ai] + offs]
    if len(ai):
        d = g2.arc_polygon(c[ai], r[ai], start[ai], sweep[ai], verts[oi], count[oi])
        bad = d < rho[oi] - tol
        out[ai[bad]] = False
    return out


def _astar(xy: Array, ef: Array, et: Array, ew: Array, start_nodes: Index, goal_nodes: Index,
           goal: Array) -> list[tuple[int, int, float]] | None:
    """A* from any start node to any goal node; the edges of the best path, in order."""
    order = np.argsort(ef, kind="stable")
    ef, et, ew = ef[order], et[order], ew[order]
    first = np.searchsorted(ef, np.arange(len(xy) + 1))
    h = np.linalg.norm(xy - goal, axis=-1)
    best = np.full(len(xy), np.inf)
    prev = np.full(len(xy), -1)
    prev_w = np.zeros(len(xy))
    heap: list[tuple[float, float, int]] = []
    for s in start_nodes:
        best[s] = 0.0
        heapq.heappush(heap, (float(h[s]), 0.0, int(s)))
    goals = set(int(g) for g in goal_nodes)
    done = np.zeros(len(xy), bool)
    while heap:
        _, g, u = heapq.heappop(heap)
        if done[u]:
            continue
        done[u] = True
        if u in goals:
            out = []
            while prev[u] >= 0:
                out.append((int(prev[u]), u, float(prev_w[u])))
                u = int(prev[u])
            return out[::-1]
        for k in range(first[u], first[u + 1]):
            v = int(et[k])
            ng = g + float(ew[k])
            if ng < best[v] - 1e-15:
                best[v] = ng
                prev[v] = u
                prev_w[v] = float(ew[k])
                heapq.heappush(heap, (ng + float(h[v]), ng, v))
    return None
