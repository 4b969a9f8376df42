"""The shortest path between two points of a triangle mesh, along its surface.

Three steps, each exact where the one before is not:

1. **Seed** -- the shortest path over the mesh's edges (A* from the start, the straight
   distance to the end as its estimate), with the two ends joined to the corners of the
   faces they lie in.  It is some percent too long: it zigzags along edges.
2. **Straighten in the strip** -- the triangles around the seed, unfolded into the plane
   (each across its shared edge, with its true edge lengths: an isometry), form a strip;
   the shortest path inside it is found by the funnel algorithm (Lee and Preparata; the
   "simple stupid funnel" of Mononen).  It is straight inside the strip, bending only
   around the strip's corners, at mesh vertices.
3. **Flip** -- at such a vertex the path may be shortened by passing it on the other side.
   On a surface the angles around a vertex sum to Θ (2π where the surface is flat; more at
   a saddle, less at a peak).  A path bending by τ at a vertex keeps π + τ on the strip's
   side, leaving Θ - π - τ on the other; when that is less than π the path is not locally
   shortest (it could cut through there), and the strip is rerouted round the other side
   of the vertex.  This is the condition FlipOut (Sharp and Crane 2020) tests at its
   wedges.  Steps 2 and 3 repeat until no vertex wants a flip: every bend then has at
   least π on both sides, and the path is a geodesic -- locally shortest, exact to
   rounding; starting from the shortest edge path, it is the shortest path as well in
   every case the tests compare with an exact method.

Every point of the result lies on the mesh: the ends, the mesh vertices it bends at, and
the points where it crosses edges (each on its edge, by its parameter).
"""

from __future__ import annotations

import functools
import heapq
import math

import numpy as np
from numpy.typing import NDArray

from ..errors import PathError
from ..messages import Message
from .locate import SurfacePoint
from .mesh import TriangleMesh
from .walk import SurfaceWalk, walk_from_support

Array = NDArray[np.float64]
Index = NDArray[np.intp]

#: A flip needs the other side's angle this much below π (radians): rounding never flips.
FLIP_MARGIN = 1e-9
#: Rounds of straightening and flipping before giving up (a guard; paths need a few).
MAX_ROUNDS = 2000


@functools.lru_cache(maxsize=8)
def _angle_sums(mesh: TriangleMesh) -> Array:
    """Θ at each vertex: the sum of its corner angles (inf on a boundary: no other side)."""
    v, f = mesh.vertices, mesh.faces
    theta = np.zeros(len(v))
    for k in range(3):
        a, b, c = v[f[:, k]], v[f[:, (k + 1) % 3]], v[f[:, (k + 2) % 3]]
        u, w = b - a, c - a
        cos = np.einsum("ij,ij->i", u, w) / (np.linalg.norm(u, axis=1) * np.linalg.norm(w, axis=1))
        np.add.at(theta, f[:, k], np.arccos(np.clip(cos, -1.0, 1.0)))
    boundary = mesh.edges[mesh.edge_face_count != 2].ravel()
    theta[boundary] = np.inf
    return theta


@functools.lru_cache(maxsize=8)
def _graph(mesh: TriangleMesh) -> tuple[list[int], list[int], list[float], list[int]]:
    """The search graph in compressed rows, as Python lists (the search loops over them):
    the mesh's edges, and across each inner edge the straight way between the two
    opposite corners where the two faces unfold into a convex quad (its true length on
    the surface).  The second kind makes the edge path a few times closer to the
    geodesic, so that the path straightened from it is the shortest one, not a longer
    geodesic round the other side of a hill.  The fourth list is the edge's corner to
    pass (the shorter way round the quad), -1 for a mesh edge.
    """
    e, length = mesh.edges, mesh.edge_lengths
    inner = np.flatnonzero((mesh.edge_faces >= 0).all(axis=1))
    f0, f1 = mesh.edge_faces[inner, 0], mesh.edge_faces[inner, 1]
    a, b = e[inner, 0], e[inner, 1]

    def opposite(faces: Index) -> Index:
        tri = mesh.faces[faces]
        return tri[np.arange(len(faces)), np.argmax((tri != a[:, None]) & (tri != b[:, None]), axis=1)]

    c, d = opposite(f0), opposite(f1)
    v = mesh.vertices
    lab = length[inner]
    lac, lbc = np.linalg.norm(v[c] - v[a], axis=1), np.linalg.norm(v[c] - v[b], axis=1)
    lad, lbd = np.linalg.norm(v[d] - v[a], axis=1), np.linalg.norm(v[d] - v[b], axis=1)
    xc = (lac**2 - lbc**2 + lab**2) / (2.0 * lab)
    xd = (lad**2 - lbd**2 + lab**2) / (2.0 * lab)
    yc = np.sqrt(np.maximum(lac**2 - xc**2, 0.0))
    yd = np.sqrt(np.maximum(lad**2 - xd**2, 0.0))
    with np.errstate(divide="ignore", invalid="ignore"):
        cross_at = xc + (xd - xc) * yc / (yc + yd)
    convex = (yc + yd > 0) & (cross_at > 1e-9 * lab) & (cross_at < (1 - 1e-9) * lab)
    diag = np.hypot(xd - xc, yc + yd)[convex]
    via = np.where((lac + lad) <= (lbc + lbd), a, b)[convex]
    c, d = c[convex], d[convex]
    src = np.concatenate([e[:, 0], e[:, 1], c, d])
    dst = np.concatenate([e[:, 1], e[:, 0], d, c])
    w = np.concatenate([length, length, diag, diag])
    through = np.concatenate([np.full(2 * len(e), -1), via, via])
    order = np.argsort(src, kind="stable")
    indptr = np.searchsorted(src[order], np.arange(len(mesh.vertices) + 1))
    return indptr.tolist(), dst[order].tolist(), w[order].tolist(), through[order].tolist()


@functools.lru_cache(maxsize=8)
def _positions(mesh: TriangleMesh) -> list[list[float]]:
    return mesh.vertices.tolist()


@functools.lru_cache(maxsize=8)
def _face_list(mesh: TriangleMesh) -> list[tuple[int, int, int]]:
    return [tuple(t) for t in mesh.faces.tolist()]


def prepare(mesh: TriangleMesh) -> None:
    """Build, once per mesh, what every geodesic on it uses: the search graph, the angle
    sums round the vertices, the positions and faces as Python lists (they are cached
    with the mesh, so a second path on it costs only the path)."""
    _graph(mesh)
    _angle_sums(mesh)
    _positions(mesh)
    _face_list(mesh)


class _Topology:
    """The mesh with the two ends inserted as vertices (their faces split in three), so
    that the seed, the strip and the funnel treat them as any other vertex."""

    def __init__(self, mesh: TriangleMesh) -> None:
        self.mesh = mesh
        self.n = len(mesh.vertices)
        self.P = _positions(mesh)
        self.extra: list[list[float]] = []
        self.tris: dict[int, tuple[int, int, int]] = {}  # faces added by the splits
        self.removed: set[int] = set()
        self.edge_over: dict[tuple[int, int], list[int]] = {}  # edges whose faces changed
        self.extra_adj: dict[int, list[tuple[int, float]]] = {}
        self.support: dict[int, tuple[tuple[int, ...], tuple[float, ...]]] = {}
        self.next_tri = len(mesh.faces)
        self._faces = _face_list(mesh)
        self._round: dict[int, set[int]] = {}  # faces round a vertex, asked after the inserts

    def pos(self, vid: int) -> list[float]:
        return self.P[vid] if vid < self.n else self.extra[vid - self.n]

    def tri(self, t: int) -> tuple[int, int, int]:
        got = self.tris.get(t)
        return got if got is not None else self._faces[t]

    def faces_round(self, v: int) -> set[int]:
        """The faces of this topology that have ``v`` as a corner."""
        found = self._round.get(v)
        if found is None:
            found = {t for t, tri in self.tris.items() if v in tri}
            if v < self.n:
                found |= {int(t) for t in self.mesh.vertex_faces(v)} - self.removed
            self._round[v] = found
        return found

    def faces_of_edge(self, a: int, b: int) -> list[int]:
        key = (a, b) if a < b else (b, a)
        over = self.edge_over.get(key)
        if over is not None:
            return over
        if a >= self.n or b >= self.n:
            return []
        i = self.mesh.edge_index(a, b)
        if i < 0:
            return []
        return [int(t) for t in self.mesh.edge_faces[i] if t >= 0]

    def across(self, t: int, a: int, b: int) -> int:
        """The other face of edge (a, b) of face ``t``, or -1 (a boundary)."""
        for other in self.faces_of_edge(a, b):
            if other != t:
                return other
        return -1

    def insert(self, at: SurfacePoint, face: int) -> int:
        """A new vertex at ``at`` inside ``face`` (a face of this topology); returns its id."""
        self._round.clear()
        a, b, c = self.tri(face)
        w = _barycentric(at.position, np.array(self.pos(a)), np.array(self.pos(b)), np.array(self.pos(c)))
        if w.max() >= 1.0 - 1e-12:
            return (a, b, c)[int(np.argmax(w))]  # at a corner: that vertex is the end
        vid = self.n + len(self.extra)
        self.extra.append([float(c) for c in at.position])
        self.support[vid] = self._support_of((a, b, c), w)
        if w.min() <= 1e-12:
            k = int(np.argmin(w))
            self._split_edge(face, (a, b, c)[(k + 1) % 3], (a, b, c)[(k + 2) % 3], vid)
            return vid
        self.removed.add(face)
        self.tris.pop(face, None)
        new = []
        for p, q in ((a, b), (b, c), (c, a)):
            t = self.next_tri
            self.next_tri += 1
            self.tris[t] = (p, q, vid)
            new.append(t)
            key = (p, q) if p < q else (q, p)
            self.edge_over[key] = [x for x in self.faces_of_edge(p, q) if x != face] + [t]
        # The spokes from the new vertex to the corners, each between two new faces.
        for corner, pair in ((a, [new[2], new[0]]), (b, [new[0], new[1]]), (c, [new[1], new[2]])):
            self.edge_over[(corner, vid) if corner < vid else (vid, corner)] = pair
            d = math.dist(self.pos(corner), self.pos(vid))
            self.extra_adj.setdefault(vid, []).append((corner, d))
            self.extra_adj.setdefault(corner, []).append((vid, d))
        return vid

    def _split_edge(self, face: int, p: int, q: int, vid: int) -> None:
        """Split edge (p, q), on which the new vertex ``vid`` lies, and its faces in two."""
        for t in [face] + [x for x in self.faces_of_edge(p, q) if x != face]:
            tri = self.tri(t)
            z = next(x for x in tri if x != p and x != q)
            i = tri.index(z)
            u, w = tri[(i + 1) % 3], tri[(i + 2) % 3]  # (z, u, w) in the face's order
            self.removed.add(t)
            self.tris.pop(t, None)
            halves = []
            for tri_new in ((z, u, vid), (z, vid, w)):
                self.tris[self.next_tri] = tri_new
                halves.append(self.next_tri)
                self.next_tri += 1
            for (x, y), half in (((z, u), halves[0]), ((w, z), halves[1])):
                key = (x, y) if x < y else (y, x)
                self.edge_over[key] = [f for f in self.faces_of_edge(x, y) if f != t] + [half]
            for (x, half) in ((u, halves[0]), (w, halves[1])):
                key = (x, vid) if x < vid else (vid, x)
                self.edge_over.setdefault(key, []).append(half)
            self.edge_over[(z, vid) if z < vid else (vid, z)] = halves
            for x in (u, w, z):
                if all(y != x for y, _ in self.extra_adj.get(vid, [])):
                    d = math.dist(self.pos(x), self.pos(vid))
                    self.extra_adj.setdefault(vid, []).append((x, d))
                    self.extra_adj.setdefault(x, []).append((vid, d))
        self.edge_over[(p, q) if p < q else (q, p)] = []

    def _support_of(self, corners: tuple[int, int, int], w: Array) -> tuple[tuple[int, ...], tuple[float, ...]]:
        """Mesh vertices and weights a point is made of (an inserted corner unfolds into its own)."""
        acc: dict[int, float] = {}
        for corner, weight in zip(corners, w):
            ids, ws = self.support.get(corner, ((corner,), (1.0,)))
            for i, x in zip(ids, ws):
                acc[i] = acc.get(i, 0.0) + float(weight) * x
        return tuple(acc), tuple(acc.values())

    def face_containing(self, point: SurfacePoint) -> int:
        """The face of this topology the point lies in (its original face, or a part of it)."""
        if point.face not in self.removed:
            return point.face
        best, where = -1, -math.inf
        for t, (a, b, c) in self.tris.items():
            w = _barycentric(point.position, np.array(self.pos(a)), np.array(self.pos(b)), np.array(self.pos(c)))
            if w.min() > where:
                best, where = t, float(w.min())
        return best


def _barycentric(p: Array, a: Array, b: Array, c: Array) -> Array:
    v0, v1, v2 = b - a, c - a, np.asarray(p) - a
    d00, d01, d11 = v0 @ v0, v0 @ v1, v1 @ v1
    d20, d21 = v2 @ v0, v2 @ v1
    den = float(d00 * d11 - d01 * d01)
    v = float(d11 * d20 - d01 * d21) / den
    w = float(d00 * d21 - d01 * d20) / den
    return np.array([1.0 - v - w, v, w])


# ---------------------------------------------------------------------------- the seed
def _seed(top: _Topology, s: int, e: int) -> list[int]:
    """The shortest vertex path from ``s`` to ``e`` over edges (A*), as vertex ids."""
    indptr, nbr, wt, through = _graph(top.mesh)
    n = top.n
    goal = top.pos(e)
    # Straight distances to the goal for every mesh vertex, at once (A*'s estimate).
    est = np.linalg.norm(top.mesh.vertices - np.array(goal), axis=1).tolist()
    dist: dict[int, float] = {s: 0.0}
    prev: dict[int, int] = {}
    passing: dict[int, int] = {}
    heap = [(math.dist(top.pos(s), goal), 0.0, s)]
    done: set[int] = set()
    extra = top.extra_adj
    while heap:
        _, d, u = heapq.heappop(heap)
        if u in done:
            continue
        if u == e:
            break
        done.add(u)
        if u < n:
            lo, hi = indptr[u], indptr[u + 1]
            edges = list(zip(nbr[lo:hi], wt[lo:hi], through[lo:hi]))
            if u in extra:
                edges += [(x, length, -1) for x, length in extra[u]]
        else:
            edges = [(x, length, -1) for x, length in extra.get(u, [])]
        for w, length, via in edges:
            nd = d + length
            if nd < dist.get(w, math.inf):
                dist[w] = nd
                prev[w] = u
                passing[w] = via
                heapq.heappush(heap, (nd + (est[w] if w < n else math.dist(top.pos(w), goal)), nd, w))
    if e not in dist:
        raise PathError("The two ends are on separate pieces of the mesh: no path on the surface joins them.", "to")
    path = [e]
    while path[-1] != s:
        via = passing[path[-1]]
        if via >= 0:
            path.append(via)  # a diagonal: round the quad's corner, by its edges
        path.append(prev[path[-1] if via < 0 else path[-2]])
    return path[::-1]


# ---------------------------------------------------------------------------- the strip
class _Pinched(Exception):
    """The seed passes a vertex whose faces do not join round it on either side (a
    pinch: two pieces touching at a point, or the end of a non-manifold edge)."""

    def __init__(self, vertex: int) -> None:
        super().__init__(vertex)
        self.vertex = vertex



def _corner_angle(top: _Topology, t: int, v: int) -> float:
    p = top.pos(v)
    u, w = (top.pos(x) for x in top.tri(t) if x != v)
    ux, uy, uz = u[0] - p[0], u[1] - p[1], u[2] - p[2]
    wx, wy, wz = w[0] - p[0], w[1] - p[1], w[2] - p[2]
    cos = (ux * wx + uy * wy + uz * wz) / math.sqrt((ux * ux + uy * uy + uz * uz) * (wx * wx + wy * wy + wz * wz))
    return math.acos(max(-1.0, min(1.0, cos)))


def _fan(top: _Topology, v: int, start: int, away_from: int, until: int) -> list[int] | None:
    """Faces around ``v`` from ``start`` (which holds edge (v, away_from)), walking away
    from that edge, to the first face holding edge (v, until); None at a boundary."""
    out = [start]
    t, came = start, away_from
    for _ in range(100_000):
        tri = top.tri(t)
        if until in tri:
            return out
        nxt = next(x for x in tri if x != v and x != came)
        t2 = top.across(t, v, nxt)
        if t2 < 0 or t2 == start:
            return None
        out.append(t2)
        t, came = t2, nxt
    return None


def _strip_from_vertices(top: _Topology, path: list[int]) -> list[int]:
    """Faces along a vertex path, passing each inner vertex on its narrower side."""
    first = top.faces_of_edge(path[0], path[1])
    if not first:
        raise PathError("The seed path left the surface (an edge without a face).", "mesh")
    strip = [first[0]]
    for i in range(1, len(path) - 1):
        prev, v, nxt = path[i - 1], path[i], path[i + 1]
        t = strip[-1]
        options = []
        for begin in (t, top.across(t, prev, v)):
            if begin < 0:
                continue
            fan = _fan(top, v, begin, prev, nxt)
            if fan is not None:
                options.append((sum(_corner_angle(top, x, v) for x in fan), begin, fan))
        if not options:
            raise _Pinched(v)
        _, begin, fan = min(options, key=lambda o: o[0])
        strip.extend(fan if begin != t else fan[1:])
    return strip


Point2 = tuple[float, float]


def _third(p: Point2, q: Point2, dp: float, dq: float, away: Point2 | None) -> Point2:
    """The point at distances ``dp``, ``dq`` from p and q, on the side away from ``away``."""
    dx, dy = q[0] - p[0], q[1] - p[1]
    length = math.hypot(dx, dy)
    u = (dp * dp - dq * dq + length * length) / (2.0 * length)
    h = math.sqrt(max(dp * dp - u * u, 0.0))
    ex, ey = dx / length, dy / length
    nx, ny = -ey, ex
    if away is not None and nx * (away[0] - p[0]) + ny * (away[1] - p[1]) > 0:
        nx, ny = -nx, -ny
    return (p[0] + u * ex + h * nx, p[1] + u * ey + h * ny)


_Unfolded = tuple[list[int], list[tuple[int, int]], list[tuple["Point2", "Point2"]], list["Point2"]]


def _unfold(top: _Topology, strip: list[int], s: int, e: int, before: _Unfolded | None = None
            ) -> tuple[list[tuple[int, int]], list[tuple[Point2, Point2]], Point2, Point2, _Unfolded]:
    """The strip laid flat: for each shared edge (portal) its vertices (left, right) as
    seen going along the strip and their 2D places; the 2D places of the ends; and what
    a later call needs to lay out a strip that begins the same way from where it
    differs (``before``: only its new part is laid out)."""
    tri = top.tri
    pos = top.pos
    dist = math.dist
    a, b, c = tri(strip[0])
    first: dict[int, Point2] = {a: (0.0, 0.0), b: (dist(pos(a), pos(b)), 0.0)}
    first[c] = _third(first[a], first[b], dist(pos(c), pos(a)), dist(pos(c), pos(b)), None)
    start = first[s]
    pv: list[tuple[int, int]] = []
    pp: list[tuple[Point2, Point2]] = []
    ahead_at: list[Point2] = []
    here = first
    begin = 0
    if before is not None:
        old, opv, opp, oahead = before
        same = 0
        limit = min(len(old), len(strip)) - 1
        while same < limit and old[same] == strip[same]:
            same += 1
        # Faces 0 .. same - 1 are as before; portals 0 .. same - 2 join them.
        k = same - 1
        if k >= 1:
            pv, pp, ahead_at = opv[:k], opp[:k], oahead[:k]
            (left, right), (h_left, h_right) = pv[-1], pp[-1]
            third = next(x for x in tri(strip[k]) if x != left and x != right)
            here = {left: h_left, right: h_right, third: ahead_at[-1]}
            begin = k
    tri_t = tri(strip[begin])
    for i in range(begin, len(strip) - 1):
        tri_u = tri(strip[i + 1])
        shared = [x for x in tri_t if x in tri_u]
        if len(shared) != 2:
            raise PathError("The strip of faces is not connected (a mesh error).", "mesh")
        p, q = shared
        behind = next(x for x in tri_t if x not in shared)
        ahead = next(x for x in tri_u if x not in shared)
        hp, hq, hr = here[p], here[q], here[behind]
        # Going from t into u, away from the face behind: when that face is on the left of
        # p -> q, q is on the left.
        if (hq[0] - hp[0]) * (hr[1] - hp[1]) - (hq[1] - hp[1]) * (hr[0] - hp[0]) > 0:
            pv.append((q, p))
            pp.append((hq, hp))
        else:
            pv.append((p, q))
            pp.append((hp, hq))
        pa, pb, pc = pos(ahead), pos(p), pos(q)
        x = _third(hp, hq, dist(pa, pb), dist(pa, pc), hr)
        ahead_at.append(x)
        here = {p: hp, q: hq, ahead: x}
        tri_t = tri_u
    return pv, pp, start, here[e], (list(strip), pv, pp, ahead_at)


def _cross(a: Point2, b: Point2, c: Point2) -> float:
    return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])


def _funnel(start: Point2, end: Point2, pv: list[tuple[int, int]], pp: list[tuple[Point2, Point2]],
            s: int, e: int) -> list[tuple[int, int, Point2]]:
    """The shortest path through the portals: (vertex, portal, 2D place) of each bend, the
    ends included (portal -1 for the start, len(portals) for the end)."""
    portals = [(start, start, s, s)]
    portals += [(pl, pr, vl, vr) for (pl, pr), (vl, vr) in zip(pp, pv)]
    portals.append((end, end, e, e))
    out = [(s, -1, start)]
    apex, left, right = start, start, start
    apex_i = left_i = right_i = 0
    apex_v = left_v = right_v = s
    i = 1
    count = len(portals)
    while i < count:
        pl, pr, vl, vr = portals[i]
        if _cross(apex, right, pr) >= 0.0:  # the right side narrows (or stays)
            if right_v == apex_v or _cross(apex, left, pr) < 0.0:
                right, right_i, right_v = pr, i, vr
            else:  # it crossed the left: the left corner is the next bend
                apex, apex_i, apex_v = left, left_i, left_v
                out.append((apex_v, apex_i - 1, apex))
                right, right_i, right_v = apex, apex_i, apex_v
                i = apex_i + 1
                continue
        if _cross(apex, left, pl) <= 0.0:  # the left side narrows
            if left_v == apex_v or _cross(apex, right, pl) > 0.0:
                left, left_i, left_v = pl, i, vl
            else:
                apex, apex_i, apex_v = right, right_i, right_v
                out.append((apex_v, apex_i - 1, apex))
                left, left_i, left_v = apex, apex_i, apex_v
                i = apex_i + 1
                continue
        i += 1
    out.append((e, count - 2, end))
    return out


def _turn(a: Point2, b: Point2, c: Point2) -> float:
    """The angle the path a -> b -> c turns at b (radians, left positive)."""
    ux, uy, wx, wy = b[0] - a[0], b[1] - a[1], c[0] - b[0], c[1] - b[1]
    return math.atan2(ux * wy - uy * wx, ux * wx + uy * wy)


def _run(top: _Topology, strip: list[int], b: int, j: int) -> tuple[int, int]:
    """The strip's faces round vertex ``b`` at portal ``j``: first and last index."""
    j0 = j
    while j0 > 0 and b in top.tri(strip[j0 - 1]):
        j0 -= 1
    j1 = j + 1
    while j1 + 1 < len(strip) and b in top.tri(strip[j1 + 1]):
        j1 += 1
    return j0, j1


def _reroute(top: _Topology, strip: list[int], b: int, j0: int, j1: int) -> list[int] | None:
    """The strip with its faces j0..j1 round ``b`` replaced by those round its other side."""
    arrive, leave = strip[j0], strip[j1]
    if j1 <= j0:
        return None
    nxt_face = top.tri(strip[j0 + 1])
    used = next(x for x in top.tri(arrive) if x != b and x in nxt_face)
    other = next(x for x in top.tri(arrive) if x != b and x != used)
    out: list[int] = []
    t, edge = arrive, other
    for _ in range(100_000):
        t2 = top.across(t, b, edge)
        if t2 < 0 or t2 == arrive:
            return None
        if t2 == leave:
            return strip[: j0 + 1] + out + strip[j1:]
        out.append(t2)
        edge = next(x for x in top.tri(t2) if x != b and x != edge)
        t = t2
    return None


def geodesic(mesh: TriangleMesh, start: SurfacePoint, end: SurfacePoint, depth: int = 0) -> SurfaceWalk:
    """The shortest path on the mesh between two of its points (see the module).

    Raises
    ------
    PathError
        The ends on separate pieces of the mesh, or the same point.
    """
    if float(np.linalg.norm(start.position - end.position)) <= 1e-12 * mesh.size:
        raise PathError("The start and the end are the same point: there is no path between them.", "to")
    if start.face == end.face:
        # Straight across the face: no curve between the two points is shorter.
        ids = tuple(int(c) for c in mesh.faces[start.face])
        return walk_from_support(mesh, [(ids, tuple(float(x) for x in start.barycentric)),
                                        (ids, tuple(float(x) for x in end.barycentric))], [])
    # Where two geodesics are nearly as short (ends nearly opposite on a sphere), the
    # seed decides which is found; solving always from the same end makes the path
    # between two points one path, whichever way it is asked for.
    if (end.face, tuple(end.position)) < (start.face, tuple(start.position)):
        back = geodesic(mesh, end, start, depth)
        return SurfaceWalk(back.points[::-1].copy(), back.normals[::-1].copy(), back.length, back.messages,
                           back.support[::-1], back.stop)
    comp = mesh.components
    if comp[mesh.faces[start.face, 0]] != comp[mesh.faces[end.face, 0]]:
        raise PathError("The two ends are on separate pieces of the mesh: no path on the surface joins them.", "to")
    top = _Topology(mesh)
    s = top.insert(start, start.face)
    e = top.insert(end, top.face_containing(end))
    theta = _angle_sums(mesh)
    messages: list[Message] = []
    try:
        strip = _strip_from_vertices(top, _seed(top, s, e))
    except _Pinched as pinch:
        return _through(mesh, start, end, pinch.vertex, depth)
    best = _settle(top, strip, s, e, theta, messages)
    # A path that settles bending round saddle vertices (more than 2 pi round them) is
    # locally shortest, yet may not be the shortest: try passing each of them on its other
    # side, settle again, keep what is shorter.  Each try is a settle; a few suffice.
    tries = 0
    improved = True
    while improved and tries < MAX_TRIES:
        improved = False
        strip, bends = best[0], best[1]
        for k in range(1, len(bends) - 1):
            v, j, _ = bends[k]
            if v >= top.n or v in (s, e) or not math.isfinite(theta[v]):
                continue
            tries += 1
            other = _reroute(top, strip, v, *_run(top, strip, v, j))
            if other is not None:
                found = _settle(top, other, s, e, theta, [])
                if found[4] < best[4] * (1.0 - 1e-12):
                    best, improved = found, True
                    break
            if tries >= MAX_TRIES:
                break
    _, bends, pv, pp, _ = best
    return _walk(top, pv, pp, bends, messages)


def _through(mesh: TriangleMesh, start: SurfacePoint, end: SurfacePoint, v: int, depth: int) -> SurfaceWalk:
    """The geodesic that must pass the pinched vertex ``v``: from the start to it, and
    from it to the end (each of which may pass further pinches)."""
    if depth >= MAX_PINCHES:
        raise PathError(f"The path on {mesh.name} passes more than {MAX_PINCHES} pinched vertices.", "mesh")
    face = int(mesh.vertex_faces(v)[0])
    w = (mesh.faces[face] == v).astype(np.float64)
    at = SurfacePoint(face, w, mesh.vertices[v].copy(), 0.0)
    first = geodesic(mesh, start, at, depth + 1)
    second = geodesic(mesh, at, end, depth + 1)
    support = first.support + second.support[1:]
    messages = first.messages + second.messages
    if depth == 0:
        messages.append(Message.info(
            f"The path on {mesh.name} passes vertex {v}, where the surface is pinched (its faces meet only there)."
        ))
    return walk_from_support(mesh, support, messages)


#: Pinched vertices one path may pass (a guard on the recursion).
MAX_PINCHES = 64

#: Saddle vertices tried on their other side after a path settles (a guard on the cost).
MAX_TRIES = 64

_Settled = tuple[list[int], list[tuple[int, int, "Point2"]], list[tuple[int, int]], list[tuple["Point2", "Point2"]], float]


def _settle(top: _Topology, strip: list[int], s: int, e: int, theta: Array, messages: list[Message]) -> _Settled:
    """Straighten in the strip and flip until no bend wants a flip: the strip, the bends,
    the portals and the length of the path."""
    laid: _Unfolded | None = None
    for _round in range(MAX_ROUNDS):
        strip = _trimmed(top, strip, s, e)
        pv, pp, p_start, p_end, laid = _unfold(top, strip, s, e, laid)
        bends = _funnel(p_start, p_end, pv, pp, s, e)
        wants = []
        for k in range(1, len(bends) - 1):
            v, j, here = bends[k]
            if v >= top.n or v in (s, e):
                continue
            tau = _turn(bends[k - 1][2], here, bends[k + 1][2])
            # The strip keeps pi + |tau| at the bend; the other side has what is left.
            if theta[v] - math.pi - abs(tau) < math.pi - FLIP_MARGIN:
                wants.append((v, *_run(top, strip, v, j)))
        changed = False
        limit = len(strip)
        # Reroute every wanted bend whose faces do not overlap another's, from the end
        # back, so the indices of those before stay true.
        for v, j0, j1 in sorted(wants, key=lambda w: -w[1]):
            if j1 >= limit:
                continue
            new = _reroute(top, strip, v, j0, j1)
            if new is not None:
                strip, changed, limit = new, True, j0
        if not changed:
            length = sum(math.dist(bends[k][2], bends[k + 1][2]) for k in range(len(bends) - 1))
            return strip, bends, pv, pp, length
    messages.append(Message.warning(f"The geodesic did not settle in {MAX_ROUNDS} rounds; it is the best found."))
    pv, pp, p_start, p_end, _ = _unfold(top, strip, s, e)
    bends = _funnel(p_start, p_end, pv, pp, s, e)
    return strip, bends, pv, pp, sum(math.dist(bends[k][2], bends[k + 1][2]) for k in range(len(bends) - 1))


def _trimmed(top: _Topology, strip: list[int], s: int, e: int) -> list[int]:
    """The strip from its last face round the start to its first face round the end: a
    strip that passes an end and comes back to it (a seed or a reroute can make one)
    would lead the path past the end and back."""
    round_s, round_e = top.faces_round(s), top.faces_round(e)
    first = next(i for i, t in enumerate(strip) if t in round_e)
    last = max(i for i, t in enumerate(strip[: first + 1]) if t in round_s)
    return strip if (last == 0 and first == len(strip) - 1) else strip[last: first + 1]


def _walk(top: _Topology, pv: list[tuple[int, int]], pp: list[tuple[Point2, Point2]],
          bends: list[tuple[int, int, Point2]], messages: list[Message]) -> SurfaceWalk:
    """The path in 3D: the bends, and where each straight piece crosses the portals."""
    support: list[tuple[tuple[int, ...], tuple[float, ...]]] = []
    for k in range(len(bends) - 1):
        v0, j0, p0 = bends[k]
        v1, j1, p1 = bends[k + 1]
        support.append(top.support.get(v0, ((v0,), (1.0,))))
        for j in range(j0 + 1, min(j1, len(pv))):
            lv, rv = pv[j]
            if v0 in (lv, rv) or v1 in (lv, rv):
                continue  # the piece starts or ends at this portal's vertex
            pl, pr = pp[j]
            t = _segment_parameter(p0, p1, pl, pr)
            support.append(_edge_support(top, lv, rv, t))
    support.append(top.support.get(bends[-1][0], ((bends[-1][0],), (1.0,))))
    return walk_from_support(top.mesh, support, messages)


def _edge_support(top: _Topology, a: int, b: int, t: float) -> tuple[tuple[int, ...], tuple[float, ...]]:
    acc: dict[int, float] = {}
    for vid, w in ((a, 1.0 - t), (b, t)):
        ids, ws = top.support.get(vid, ((vid,), (1.0,)))
        for i, x in zip(ids, ws):
            acc[i] = acc.get(i, 0.0) + w * x
    return tuple(acc), tuple(acc.values())


def _segment_parameter(a: Point2, b: Point2, p: Point2, q: Point2) -> float:
    """Where the line a -> b crosses the segment p -> q, as a parameter of p -> q in [0, 1]."""
    dx, dy, ex, ey = b[0] - a[0], b[1] - a[1], q[0] - p[0], q[1] - p[1]
    den = dx * ey - dy * ex
    if den == 0.0:
        return 0.5
    t = ((p[0] - a[0]) * dy - (p[1] - a[1]) * dx) / den
    return min(1.0, max(0.0, t))


__all__ = ["FLIP_MARGIN", "MAX_ROUNDS", "geodesic", "prepare"]
