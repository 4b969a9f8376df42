"""Routes through via points: legs planned one by one, joined without corners.

A route through via points ``V1 ... Vk`` is planned as legs (start to V1, V1 to V2, ...,
Vk to goal), each by an exact planner.  Legs meet at a via point with a corner (they
arrive along a line of direction ``d1`` and leave along one of direction ``d2``, turning
by ``theta``), so each join is replaced by a **fillet** through the via point made of
four circular arcs of one radius ``rho``, symmetric about the corner's bisector:

- from ``A = V - a d1`` on the incoming line, turn *away* from the corner by ``alpha``,
  then towards it by ``alpha + theta/2``: the route arrives **exactly at V** heading
  along the bisector (half the turn done);
- then the mirror image: towards the corner by ``alpha + theta/2``, away by ``alpha``,
  leaving at ``B = V + a d2`` along the outgoing line.

The first half ends on the incoming line (at V) when its sideways steps cancel,
``-(1 - cos alpha) + (cos alpha - cos(theta/2)) = 0``, so ``cos alpha = (1 +
cos(theta/2)) / 2``, and it takes ``a = rho (2 sin alpha + sin(theta/2))`` of each line
(:func:`fillet_reach`).  Each arc is written as cubic Béziers of at most 90° (the
``(4/3) tan(phi/4) rho`` handles, as :mod:`.certify` does): G1 everywhere, through V,
and every radius of curvature at least ``0.992 rho``.  A single cubic through V (handles
``4L/3``, ``B(1/2) = V``) would do too, but its radius of curvature falls to ``0.088 L``
at a right angle; the arcs need ``a = 1.75 rho`` there -- the fillet that suits a
minimum turning radius.  A route that turns straight back at a via point makes a loop
through it, turning to the left of the incoming direction.

``rho`` starts at the most the straight ends allow (half of a straight leg when a
fillet sits at both its ends) and is halved until the fillet's clearance is *proven* by
the caller's certifier (a callable: control points (n, 4, d) -> a lower bound of the
margin, >= 0 when clear, and the obstacle).  The via point itself keeps the clearance
(checked before planning), so a small enough fillet always passes; with a turning
radius ``R`` it may not shrink below ``R / 0.992``.

A leg that reaches (or leaves) a via point along a curve rather than a line is joined
there by two G1 cubics from a point of its last segment, through V along the bisector,
to a point of the next leg's first segment, brought closer to V until proven clear (no
turning radius then).

Also here: a small certifier of cubics against balls (3D routes): every cubic lies in
the convex hull of its control points, which is the union of the four triangles of
those points, so the exact point-triangle distance from each ball's centre gives a
lower bound of the curve's distance; pieces that do not prove are halved.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..errors import InvalidParameterError
from ..paths.bezier import halves

Array = NDArray[np.float64]

#: A certifier: cubics (n, 4, d) -> (proven lower bound of the margin, index of the
#: obstacle where it is reached or -1).
Certifier = Callable[[Array], tuple[float, int]]

#: Halvings of a fillet before giving up (the via point is clear, so this is never reached
#: unless the via point sits on a grown obstacle's boundary).
MAX_HALVINGS = 48

#: How far (relative to the scene's size) a segment's handles may be off its chord for it
#: to count as a line: rounding only -- a short arc piece is off its chord by little more
#: than its sagitta, and flattening it would cut into the footprint it goes round.
STRAIGHT = 1e-12

#: The smallest radius of curvature of the cubic form of an arc of radius 1 turning by at
#: most 90°, rounded down (0.99205860 at 90°; less deviation for smaller turns).
ARC_RADIUS_FACTOR = 0.992


def _alpha(turn: float) -> float:
    return float(np.arccos((1 + np.cos(turn / 2)) / 2))


def fillet_reach(turn: float) -> float:
    """How much of each straight end a fillet of radius 1 turning by ``turn`` takes."""
    return float(2 * np.sin(_alpha(turn)) + np.sin(turn / 2))


def _arc(p: Array, heading: float, turn: float, rho: float) -> tuple[list[Array], Array, float]:
    """Cubics (2D) of the arc leaving ``p`` along ``heading`` and turning by ``turn``
    (signed, counter-clockwise positive) on radius ``rho``; its end point and heading."""
    n = max(1, int(np.ceil(abs(turn) / (np.pi / 2) - 1e-12)))
    phi = turn / n
    side = 1.0 if turn > 0 else -1.0
    centre = p + side * rho * np.array([-np.sin(heading), np.cos(heading)])
    k = 4.0 / 3.0 * np.tan(abs(phi) / 4) * rho
    out = []
    for _ in range(n):
        t0 = np.array([np.cos(heading), np.sin(heading)])
        c, s = np.cos(phi), np.sin(phi)
        q = p - centre
        end = centre + np.array([c * q[0] - s * q[1], s * q[0] + c * q[1]])
        heading += phi
        t1 = np.array([np.cos(heading), np.sin(heading)])
        out.append(np.stack([p, p + k * t0, end - k * t1, end]))
        p = end
    return out, p, heading


def fillet(v: Array, d1: Array, d2: Array, rho: float) -> Array:
    """The fillet through ``v`` of radius ``rho`` (see the module), cubics (n, 4, d).

    ``d1``, ``d2`` unit directions (shape (d,), d = 2 or 3) in and out of ``v``.
    """
    d1, d2 = np.asarray(d1, float), np.asarray(d2, float)
    turn = float(np.arccos(np.clip(d1 @ d2, -1.0, 1.0)))
    side = d2 - (d2 @ d1) * d1
    if np.linalg.norm(side) < 1e-9:  # straight back: a loop to the left
        if len(d1) == 2:
            side = np.array([-d1[1], d1[0]])
        else:
            side = np.cross(d1, np.eye(3)[int(np.argmin(np.abs(d1)))])
    e2 = side / np.linalg.norm(side)
    alpha = _alpha(turn)
    a = rho * fillet_reach(turn)
    pieces: list[Array] = []
    p, h = np.array([-a, 0.0]), 0.0
    for t in (-alpha, alpha + turn / 2):
        arc, p, h = _arc(p, h, t, rho)
        pieces += arc
    pieces[-1][3] = 0.0  # exactly through V (it is there to rounding)
    p = np.zeros(2)
    for t in (alpha + turn / 2, -alpha):
        arc, p, h = _arc(p, h, t, rho)
        pieces += arc
    pieces[-1][3] = a * np.array([np.cos(turn), np.sin(turn)])
    local = np.array(pieces)  # (n, 4, 2)
    return v + local[..., :1] * d1 + local[..., 1:] * e2


def _line(a: Array, b: Array) -> Array:
    return np.stack([a, a + (b - a) / 3, a + 2 * (b - a) / 3, b])


def _straight(seg: Array, tol: float) -> bool:
    a, b = seg[0], seg[3]
    ab = b - a
    n = float(np.linalg.norm(ab))
    if n == 0:
        return False
    u = ab / n
    for q in (seg[1], seg[2]):
        w = q - a
        if np.linalg.norm(w - (w @ u) * u) > tol or not -tol <= w @ u <= n + tol:
            return False
    return True


@dataclass(frozen=True)
class Joined:
    """Legs joined at their via points.

    Attributes
    ----------
    control : ndarray, shape (m, 4, d)
        The route's cubic segments, G1 everywhere (lines of the legs trimmed, fillets).
    fillet_radii : tuple of float
        ``rho`` of each via point's fillet (0 where the legs already met without a corner).
    turns : tuple of float
        The turn at each via point, radians.
    margin : float
        The smallest proven margin of the fillets (inf without fillets).
    fillets : tuple of ndarray, shape (n_k, 4, d)
        Each via point's fillet (empty without one).
    """

    control: Array
    fillet_radii: tuple[float, ...]
    turns: tuple[float, ...]
    margin: float
    fillets: tuple[Array, ...]


def join_legs(legs: Sequence[Array], certify: Certifier, turn_radius: float = 0.0,
              label: Callable[[int], str] = lambda i: f"obstacle {i}") -> Joined:
    """Join legs (each (m_i, 4, d), leg ``i`` ending where leg ``i + 1`` starts) with fillets.

    Parameters
    ----------
    legs : sequence of ndarray, shape (m_i, 4, d)
        Each leg's cubic segments; at a via point both legs must be straight (the exact
        planners reach and leave a point along a line).
    certify : callable
        Cubics (n, 4, d) -> (a proven lower bound of the margin, the obstacle's index).
    turn_radius : float
        The smallest radius of curvature a fillet may have (0: none): its arcs are at
        least ``turn_radius / ARC_RADIUS_FACTOR``.
    label : callable
        Index -> the obstacle's name in messages.

    Raises
    ------
    InvalidParameterError
        (``via``) a leg that does not reach a via point along a line, or a via point on
        an obstacle's grown boundary; (``turn_radius``) a fillet that cannot turn that widely in
        the straight ends or without coming too close to an obstacle.
    """
    clean: list[list[Array]] = []
    for given in legs:
        leg = np.asarray(given, float)
        extent = np.abs(leg).max() + 1.0
        keep = np.linalg.norm(leg - leg[:, :1], axis=-1).max(axis=1) > 1e-12 * extent
        if not keep.any():
            raise InvalidParameterError("A leg of the route has no length (two consecutive points are the same).",
                                        "via")
        clean.append(list(leg[keep]))
    n_via = len(clean) - 1
    size0 = float(max(np.abs(np.concatenate([np.stack(c) for c in clean])).max(), 1.0))
    # straight segments as lines with their handles at thirds: the parameter is then
    # proportional to length, and a cut by length is a cut by parameter
    for pieces in clean:
        for i, seg in enumerate(pieces):
            if _straight(seg, STRAIGHT * size0):
                pieces[i] = _line(seg[0], seg[3])
    cut_end = [1.0] * len(clean)  # the parameter where each leg's last segment is cut
    cut_start = [0.0] * len(clean)  # and its first
    lengths, turns, margin = [], [], np.inf
    made: dict[int, Array] = {}
    for k in range(n_via):
        seg_in, seg_out = clean[k][-1], clean[k + 1][0]
        v = seg_in[3]
        shared_in = len(clean[k]) == 1 and k > 0  # its first segment is also cut by the previous joint
        shared_out = len(clean[k + 1]) == 1 and k + 1 < n_via
        d1, d2 = _unit(seg_in[3] - seg_in[2], seg_in[3] - seg_in[0]), _unit(seg_out[1] - seg_out[0],
                                                                             seg_out[3] - seg_out[0])
        turn = float(np.arccos(float(np.clip(d1 @ d2, -1.0, 1.0))))
        turns.append(turn)
        lines = _straight(seg_in, STRAIGHT * size0) and _straight(seg_out, STRAIGHT * size0)
        if turn < 1e-9 and lines:
            lengths.append(0.0)
            continue
        if not lines:
            if turn_radius > 0:
                raise InvalidParameterError(
                    f"The route reaches or leaves via point {k + 1} along a curve: the turn there cannot keep "
                    f"`turn_radius` {turn_radius:g}.", "turn_radius")
            tau, m, who = _hermite_joint(seg_in, seg_out, d1, d2, 0.5 if shared_in else 1.0,
                                         0.5 if shared_out else 1.0, certify)
            if m < 0:
                raise InvalidParameterError(
                    f"Via point {k + 1} is on the edge of {label(who)} grown by the clearance: no smooth turn there "
                    "keeps the clearance. Move it out a little.", "via")
            margin = min(margin, m)
            lengths.append(0.0)
            made[k] = _hermite(seg_in, seg_out, d1, d2, tau)
            cut_end[k], cut_start[k + 1] = 1.0 - tau, tau
            continue
        l_in = float(np.linalg.norm(seg_in[3] - seg_in[0]))
        l_out = float(np.linalg.norm(seg_out[3] - seg_out[0]))
        # a straight leg between two via points lends half of itself to each fillet
        room_in = l_in / 2 if shared_in else l_in
        room_out = l_out / 2 if shared_out else l_out
        reach = fillet_reach(turn)
        most = min(room_in, room_out) / reach
        least = turn_radius / ARC_RADIUS_FACTOR
        if least > most:
            raise InvalidParameterError(
                f"At via point {k + 1} the route turns by {np.degrees(turn):.4g}°: a turn through it with "
                f"`turn_radius` {turn_radius:g} needs {least * reach:.6g} of straight approach on each side, and "
                f"there is only {most * reach:.6g}. Lower the turning radius or move the via point.", "turn_radius")
        size = most
        for _ in range(MAX_HALVINGS):
            m, who = certify(fillet(v, d1, d2, size))
            if m >= 0:
                break
            if size / 2 < least:
                raise InvalidParameterError(
                    f"At via point {k + 1} a turn with `turn_radius` {turn_radius:g} would come closer than the "
                    f"clearance to {label(who)} (by {-m:.4g}). Lower the turning radius or move the via point.",
                    "turn_radius")
            size /= 2
        else:
            raise InvalidParameterError(
                f"Via point {k + 1} is on the edge of {label(who)} grown by the clearance: no smooth turn there "
                "keeps the clearance. Move it out a little.", "via")
        margin = min(margin, m)
        lengths.append(size)
        made[k] = fillet(v, d1, d2, size)
        cut_end[k] = 1.0 - min(size * reach / l_in, 1.0)
        cut_start[k + 1] = min(size * reach / l_out, 1.0)
    out: list[Array] = []
    for k, pieces in enumerate(clean):
        segs = list(pieces)
        if len(segs) == 1:
            segs[0] = _piece(segs[0], cut_start[k], cut_end[k]) if cut_start[k] < cut_end[k] else segs[0][:0]
        else:
            segs[0] = _piece(segs[0], cut_start[k], 1.0)
            segs[-1] = _piece(segs[-1], 0.0, cut_end[k])
        for seg in segs:
            if len(seg) and np.linalg.norm(seg - seg[:1], axis=-1).max() > 1e-12 * (np.abs(seg).max() + 1.0):
                out.append(seg)
        if k in made:
            out.extend(made[k])
    return Joined(np.array(out), tuple(lengths), tuple(turns), float(margin),
                  tuple(made.get(k, np.zeros((0, 4, out[0].shape[-1]))) for k in range(n_via)))


def _unit(u: Array, fallback: Array) -> Array:
    n = float(np.linalg.norm(u))
    if n == 0:
        u, n = fallback, float(np.linalg.norm(fallback))
    return u / n


def _piece(seg: Array, t0: float, t1: float) -> Array:
    """The part of a cubic (4, d) between parameters ``t0 < t1`` (de Casteljau)."""
    if t0 == 0.0 and t1 == 1.0:
        return seg
    left = _split_at(seg, t1)[0] if t1 < 1.0 else seg
    if t0 == 0.0:
        return left
    return _split_at(left, t0 / t1)[1]


def _split_at(seg: Array, t: float) -> tuple[Array, Array]:
    p0, p1, p2, p3 = seg
    a, b, c = p0 + t * (p1 - p0), p1 + t * (p2 - p1), p2 + t * (p3 - p2)
    d, e = a + t * (b - a), b + t * (c - b)
    f = d + t * (e - d)
    return np.stack([p0, a, d, f]), np.stack([f, e, c, p3])


def _through(d1: Array, d2: Array) -> Array:
    """The tangent at a via point: the bisector of the directions in and out (for a
    reversal, a perpendicular)."""
    t = d1 + d2
    if np.linalg.norm(t) < 1e-9:
        t = np.array([-d1[1], d1[0]]) if len(d1) == 2 else np.cross(d1, np.eye(3)[int(np.argmin(np.abs(d1)))])
    return t / np.linalg.norm(t)


def _hermite(seg_in: Array, seg_out: Array, d1: Array, d2: Array, tau: float) -> Array:
    """Two G1 cubics from the incoming segment at ``1 - tau`` through V (along the
    bisector) to the outgoing one at ``tau``: for legs that meet a via point on a curve."""
    head, _ = _split_at(seg_in, 1.0 - tau)
    _, tail = _split_at(seg_out, tau)
    a, da = head[3], _unit(head[3] - head[2], seg_in[3] - seg_in[2])
    b, db = tail[0], _unit(tail[1] - tail[0], seg_out[1] - seg_out[0])
    v, t = seg_in[3], _through(d1, d2)
    la, lb = np.linalg.norm(v - a) / 3, np.linalg.norm(b - v) / 3
    return np.stack([np.stack([a, a + la * da, v - la * t, v]), np.stack([v, v + lb * t, b - lb * db, b])])


def _hermite_joint(seg_in: Array, seg_out: Array, d1: Array, d2: Array, room_in: float, room_out: float,
                   certify: Certifier) -> tuple[float, float, int]:
    """The largest ``tau`` (halving from half the room) whose Hermite joint is proven clear."""
    tau = min(room_in, room_out) / 2
    m, who = -np.inf, -1
    for _ in range(MAX_HALVINGS):
        m, who = certify(_hermite(seg_in, seg_out, d1, d2, tau))
        if m >= 0:
            break
        tau /= 2
    return tau, m, who


# ---------------------------------------------------------------------------- 3D balls
def _point_segment(p: Array, a: Array, b: Array) -> Array:
    """Distance from points p (n, 1, 3) to segments a-b (1, t, 3) -> (n, t)."""
    ab = b - a
    den = np.einsum("...j,...j->...", ab, ab)
    t = np.einsum("...j,...j->...", p - a, ab) / np.where(den > 0, den, 1.0)
    t = np.clip(np.where(den > 0, t, 0.0), 0.0, 1.0)
    return np.linalg.norm(p - a - t[..., None] * ab, axis=-1)


def point_triangles(p: Array, a: Array, b: Array, c: Array) -> Array:
    """Exact distance from points ``p`` (n, 3) to triangles ``abc`` (t, 3) each -> (n, t).

    Degenerate triangles (segments, points) are measured by their edges.
    """
    P = p[:, None, :]
    A, B, C = a[None], b[None], c[None]
    edges = np.minimum(np.minimum(_point_segment(P, A, B), _point_segment(P, B, C)), _point_segment(P, C, A))
    n = np.cross(b - a, c - a)[None]  # (1, t, 3)
    nn = np.einsum("...j,...j->...", n, n)
    ok = nn > 0
    safe = np.where(ok, nn, 1.0)
    h = np.einsum("ntj,ntj->nt", P - A, np.broadcast_to(n, (len(p),) + n.shape[1:])) / safe
    q = P - h[..., None] * n
    inside = ok & (np.einsum("ntj,ntj->nt", np.cross(B - A, q - A), np.broadcast_to(n, q.shape)) >= 0) \
        & (np.einsum("ntj,ntj->nt", np.cross(C - B, q - B), np.broadcast_to(n, q.shape)) >= 0) \
        & (np.einsum("ntj,ntj->nt", np.cross(A - C, q - C), np.broadcast_to(n, q.shape)) >= 0)
    plane = np.abs(h) * np.sqrt(safe)
    return np.where(inside, plane, edges)


def point_triangle_pairs(p: Array, a: Array, b: Array, c: Array) -> Array:
    """Exact distance from each point ``p[i]`` to its triangle ``a[i] b[i] c[i]``, all (k, 3) -> (k,).

    The projection on the plane where it falls inside the triangle, else the nearest
    edge; degenerate triangles are measured by their edges.
    """
    def seg(q: Array, u: Array, v: Array) -> Array:
        uv = v - u
        den = np.einsum("ij,ij->i", uv, uv)
        t = np.einsum("ij,ij->i", q - u, uv) / np.where(den > 0, den, 1.0)
        t = np.clip(np.where(den > 0, t, 0.0), 0.0, 1.0)
        return np.linalg.norm(q - u - t[:, None] * uv, axis=1)

    edges = np.minimum(np.minimum(seg(p, a, b), seg(p, b, c)), seg(p, c, a))
    n = np.cross(b - a, c - a)
    nn = np.einsum("ij,ij->i", n, n)
    ok = nn > 0
    safe = np.where(ok, nn, 1.0)
    h = np.einsum("ij,ij->i", p - a, n) / safe
    q = p - h[:, None] * n
    inside = ok.copy()
    for u, v in ((a, b), (b, c), (c, a)):
        inside &= np.einsum("ij,ij->i", np.cross(v - u, q - u), n) >= 0
    return np.where(inside, np.abs(h) * np.sqrt(safe), edges)


def ball_certifier(centres: Array, radii: Array, depth: int = 6) -> Certifier:
    """A certifier of cubics in 3D against balls ``(centres (o, 3), radii (o,))``.

    The bound of a cubic is the smallest exact distance from a ball's centre to the four
    triangles of its control points (their union is the convex hull, which holds the
    curve), minus the radius; pieces that do not prove are halved up to ``depth`` times.
    """
    centres = np.asarray(centres, float).reshape(-1, 3)
    radii = np.asarray(radii, float).reshape(-1)

    def certify(ctrl: Array) -> tuple[float, int]:
        if not len(radii):
            return np.inf, -1
        work = np.asarray(ctrl, float)
        best, who = np.inf, -1
        for level in range(depth + 1):
            tri = [(0, 1, 2), (0, 2, 3), (0, 1, 3), (1, 2, 3)]
            d = np.full((len(radii), len(work)), np.inf)
            for i, j, k in tri:
                d = np.minimum(d, point_triangles(centres, work[:, i], work[:, j], work[:, k]))
            lb = d - radii[:, None]  # (o, n)
            piece = lb.min(axis=0)
            ok = piece >= 0
            if level == depth or ok.all():
                j = int(np.argmin(piece))
                if piece[j] < best:
                    best, who = float(piece[j]), int(np.argmin(lb[:, j]))
                break
            if ok.any():
                j = int(np.argmin(np.where(ok, piece, np.inf)))
                if piece[j] < best:
                    best, who = float(piece[j]), int(np.argmin(lb[:, j]))
            left, right = halves(work[~ok])
            work = np.concatenate([left, right])
        return best, who

    return certify


__all__ = ["ARC_RADIUS_FACTOR", "Certifier", "Joined", "ball_certifier", "fillet", "fillet_reach", "join_legs",
           "point_triangle_pairs", "point_triangles"]
