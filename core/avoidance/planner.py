"""Routes around static obstacles on the ground, with a certified clearance.

:func:`plan_ground` is the entry point: it cuts the grown obstacles with the horizontal
plane through the start (:mod:`.shapes`), finds the exact shortest line-and-arc route
among the footprints (:mod:`.ground`), turns it into a G1 cubic Bézier chain and proves
its clearance along the whole curve (:mod:`.certify`).

With via points each leg (start to the first via point, ..., the last to the goal) is
planned exactly on its own and the legs are joined at the via points by fillets that
pass through them (:mod:`.via`); the whole curve is certified again.

A minimum turning radius ``R`` is kept by planning every footprint rounded by
``max(rho, R / ARC_RADIUS_FACTOR)`` instead of ``rho``: a bigger, still convex shape
around each obstacle, so every arc of the route has at least that radius (and the route
keeps *more* than the clearance near obstacles whose footprint is rounded by less than
``R``).  The division by :data:`ARC_RADIUS_FACTOR` covers the cubic form of the arcs,
whose radius of curvature dips below the arc's (by 0.8 % at most, for 90° pieces).

In 3D, :func:`plan_space_via` plans each leg with :func:`~.space.plan_space` and joins
them the same way, the fillets proven against the grown spheres and boxes (the 3D planner's proof).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..checks import nonnegative, real_array
from ..errors import InvalidParameterError
from ..paths.bezier import BezierPath
from .certify import Certificate, bezier_controls, certify
from .distance3d import GrownShapes
from .errors import InsideObstacleError, NoRouteError, ObstacleError
from .ground import MARGIN, TOLERANCE, Piece, _padded, shortest_ground_route
from .shapes import Box, Footprint, GroundObstacle, Hull, Sphere
from .space import SpaceRoute, certify_pieces, plan_space
from .via import ARC_RADIUS_FACTOR, Certifier, fillet_reach, join_legs

Array = NDArray[np.float64]


@dataclass(frozen=True)
class GroundRoute:
    """A route on the ground and what is known about it.

    Attributes
    ----------
    path : BezierPath
        The route as cubic Bézier segments on the plane ``z = z0`` (G1: no corners where
        every obstacle is grown by more than 0).
    pieces : list of Piece
        The route as lines and arcs, in the plane's (x, y); with via points, the legs'
        pieces one after the other, before the fillets replace the corners at the via
        points (``path`` has the fillets).
    length : float
        The length of the line-and-arc route (the Bézier's is within 1e-4 of it), the
        fillets at via points included.
    straight : float
        The straight distance from start to goal.
    clearance : float
        The clearance asked for, and ``growth`` = clearance + mover radius.
    certificate : Certificate
        A proven lower bound of the margin over the required distance along the whole
        curve (>= 0 means the clearance holds everywhere), with where it is reached.
    min_clearance : float
        The smallest clearance found on a dense sampling of the curve (3D distance from
        the mover's centre to the obstacle's surface, minus the mover's radius).
    min_clearance_at : ndarray, shape (3,)
        Where, and ``min_clearance_obstacle`` the obstacle's index (-1 with none).
    footprints : list of Footprint
        The grown obstacles' cross-sections used (``source`` their obstacle index).
    notes : tuple of str
        Things the user should know (an empty obstacle list, a goal moved to the plane).
    via : ndarray, shape (k, 3)
        The via points the route passes through, on the plane.
    fillet_radii : tuple of float
        The radius of each via point's fillet arcs (see :mod:`.via`; 0: no turn there).
    turn_radius : float
        The minimum turning radius kept (0: none).
    """

    path: BezierPath
    pieces: list[Piece]
    length: float
    straight: float
    clearance: float
    growth: float
    certificate: Certificate
    min_clearance: float
    min_clearance_at: Array
    min_clearance_obstacle: int
    footprints: list[Footprint]
    notes: tuple[str, ...]
    via: Array = field(default_factory=lambda: np.zeros((0, 3)))
    fillet_radii: tuple[float, ...] = ()
    turn_radius: float = 0.0

    @property
    def ratio(self) -> float:
        """Length over the straight distance (>= 1)."""
        return self.length / self.straight if self.straight > 0 else 1.0


def _point(value: ArrayLike, name: str) -> Array:
    p = real_array(value, name, error=InvalidParameterError)
    if p.shape != (3,):
        raise InvalidParameterError(f"`{name}` must be a point of shape (3,), got {p.shape}.", name)
    return p


def _label(obstacles: Sequence[GroundObstacle], i: int) -> str:
    name = obstacles[i].name
    return f"obstacle {i} ({name!r})" if name else f"obstacle {i}"


def _via_points(via: Sequence[ArrayLike]) -> list[Array]:
    out = []
    for i, v in enumerate(list(via)):
        p = real_array(v, "via", error=InvalidParameterError)
        if p.shape != (3,):
            raise InvalidParameterError(f"`via` point {i + 1} must be a point of shape (3,), got {p.shape}.", "via")
        out.append(p)
    return out


def _turn_radius(value: float) -> float:
    return nonnegative(value, "turn_radius")


def _via_label(points: list[Array], i: int) -> str:
    """``start``, ``goal`` or ``via point i`` for the i-th of the route's points."""
    if i == 0:
        return "`start`"
    if i == len(points) - 1:
        return "`goal`"
    return f"`via` point {i}"


def _check_distinct(points: list[Array]) -> None:
    """Refuse consecutive route points that are the same point, or so close (1e-12 of the
    scene's size, where the legs' joining drops a leg) that they might as well be."""
    extent = max(float(np.abs(np.stack(points)).max()), 1.0)
    for i in range(len(points) - 1):
        apart = float(np.linalg.norm(points[i + 1] - points[i]))
        if apart <= 1e-12 * extent:
            what = "`start` and `goal` are" if len(points) == 2 else \
                f"{_via_label(points, i)} and {_via_label(points, i + 1)} are"
            how = "the same point" if apart == 0 else f"{apart:.3g} apart, the same point to the planner"
            raise InvalidParameterError(f"{what} {how}: there is no route to plan.",
                                        "goal" if len(points) == 2 else "via")


def _cubic_length(ctrl: Array) -> float:
    """Length of cubics (m, 4, d) by 16-point Gauss-Legendre quadrature per segment."""
    x, w = np.polynomial.legendre.leggauss(16)
    t = (x + 1) / 2
    p0, p1, p2, p3 = (ctrl[:, i, None] for i in range(4))
    tt = t[None, :, None]
    d = 3 * ((1 - tt) ** 2 * (p1 - p0) + 2 * tt * (1 - tt) * (p2 - p1) + tt**2 * (p3 - p2))
    return float((np.linalg.norm(d, axis=-1) @ w).sum() / 2)


def plan_ground(
    start: ArrayLike,
    goal: ArrayLike,
    obstacles: Sequence[GroundObstacle],
    clearance: float = 0.0,
    radius: float = 0.0,
    samples: int = 64,
    via: Sequence[ArrayLike] = (),
    turn_radius: float = 0.0,
) -> GroundRoute:
    """The shortest smooth route on the ground that keeps the clearance.

    Parameters
    ----------
    start, goal : array_like, shape (3,)
        The route lies in the horizontal plane through ``start``; the goal is moved
        onto it (vertically) if it is not there, with a note.
    obstacles : sequence of Sphere, Box or Hull
    clearance : float
        The distance to keep from every obstacle's surface, >= 0 (scene units).
    radius : float
        The mover's own radius, >= 0: its centre keeps ``clearance + radius``.
    samples : int
        Samples per Bézier segment for the measured (not certified) minimum.
    via : sequence of array_like, shape (3,) each
        Points the route passes through, in order (moved onto the plane, with a note).
        The route is G1 there too (see :mod:`.via`).
    turn_radius : float
        The smallest radius of every turn of the route, >= 0 (0: none; see the module).

    Returns
    -------
    GroundRoute

    Raises
    ------
    InvalidParameterError
        ``start``/``goal``/``via`` not points, two consecutive points the same,
        ``clearance``, ``radius`` or ``turn_radius`` negative or not finite, a turn at a
        via point that cannot keep the turning radius.
    ObstacleError
        An item of ``obstacles`` that is not a Sphere or a Box.
    InsideObstacleError
        The start, the goal or a via point inside a grown obstacle (named, with the
        depth; with a turning radius, inside the obstacle rounded by it).
    NoRouteError
        The goal cannot be reached: it (or the start) is enclosed by grown obstacles.
    """
    s3, g3 = _point(start, "start"), _point(goal, "goal")
    vias = _via_points(via)
    c = nonnegative(clearance, "clearance")
    r = nonnegative(radius, "radius", "the mover's")
    turn = _turn_radius(turn_radius)
    obstacles = list(obstacles)
    for i, ob in enumerate(obstacles):
        if not isinstance(ob, Sphere | Box | Hull):
            raise ObstacleError(f"`obstacles` item {i} is a {type(ob).__name__}, not a Sphere, a Box or a Hull.",
                                "obstacles")
    growth = c + r
    z0 = float(s3[2])
    notes: list[str] = []
    if g3[2] != z0:
        notes.append(f"The goal is {g3[2] - z0:+.6g} off the start's plane z = {z0:g}: the route ends on "
                     "that plane, straight below or above it.")
        g3 = np.array([g3[0], g3[1], z0])
    for i, v in enumerate(vias):
        if v[2] != z0:
            notes.append(f"Via point {i + 1} is {v[2] - z0:+.6g} off the start's plane z = {z0:g}: the route "
                         "passes straight below or above it.")
            vias[i] = np.array([v[0], v[1], z0])
    points = [s3, *vias, g3]
    straight = float(np.linalg.norm(g3 - s3))
    _check_distinct(points)

    footprints: list[Footprint] = []
    for i, ob in enumerate(obstacles):
        f = ob.footprint(z0, growth)
        if f is not None:
            footprints.append(Footprint(f.vertices, f.rho, source=i))
    wide = turn / ARC_RADIUS_FACTOR if turn > 0 else 0.0
    planned = [Footprint(f.vertices, max(f.rho, wide), source=f.source) for f in footprints]
    scale = float(max(max(np.abs(p).max() for p in points), 1.0) + 1.0)
    for k, p in enumerate(points):
        name = "start" if k == 0 else "goal" if k == len(points) - 1 else "via"
        what = _via_label(points, k)
        for f, fp in zip(footprints, planned):
            sd = float(f.signed_distance(p[:2]))
            if sd < -TOLERANCE * scale:
                depth = float(f.depth(p[:2]))  # exact (the signed distance stops at -rho)
                raise InsideObstacleError(
                    f"The {what} is inside {_label(obstacles, f.source)} grown by {growth:g} "
                    f"(clearance {c:g} + radius {r:g}), by {depth:.6g}: move it that far out or lower the "
                    "clearance.", name, f.source, depth)
            sd = float(fp.signed_distance(p[:2]))
            if sd < -TOLERANCE * scale:
                sd = -float(fp.depth(p[:2]))
                raise InsideObstacleError(
                    f"With `turn_radius` {turn:g} the route keeps {fp.rho:.6g} from the outline of "
                    f"{_label(obstacles, f.source)} (its footprint's corners rounded by the turning radius), and "
                    f"the {what} is inside that by {-sd:.6g}: lower the turning radius or move it out.",
                    "turn_radius", f.source, -sd)

    leg_pieces: list[list[Piece]] = []
    length = 0.0
    for k in range(len(points) - 1):
        a, b = points[k], points[k + 1]
        if not planned:
            pieces = [Piece(a[:2].copy(), b[:2].copy())]
            leg = float(np.linalg.norm(b - a))
        else:
            found = shortest_ground_route(np.stack([a[:2], b[:2]]), planned)
            if found is None:
                ends = "goal or the start" if len(points) == 2 else \
                    f"{_via_label(points, k + 1)} or {_via_label(points, k)}"
                raise NoRouteError(
                    f"No route from {_via_label(points, k)} to {_via_label(points, k + 1)} keeps {growth:g} "
                    f"(clearance {c:g} + radius {r:g}) from the obstacles: the {ends} is enclosed by them.",
                    "goal" if len(points) == 2 else "via")
            pieces, leg = found
        leg_pieces.append(pieces)
        length += leg
    if not footprints:
        notes.append("No obstacle reaches the route's plane: the route is straight." if obstacles
                     else "No obstacles: the route is straight.")
    pieces = [p for leg in leg_pieces for p in leg]

    if footprints:
        verts, count = _padded(footprints)
        rho = np.array([f.rho for f in footprints])
    else:
        verts, count, rho = np.zeros((0, 1, 2)), np.zeros(0, int), np.zeros(0)

    def proven(ctrl: Array) -> tuple[float, int]:
        cert = certify(ctrl, verts, count, rho)
        return cert.margin, footprints[cert.obstacle].source if cert.obstacle >= 0 else -1

    legs = [bezier_controls(leg) for leg in leg_pieces]
    fillets: tuple[float, ...] = ()
    if len(legs) == 1:
        ctrl2 = legs[0]
    else:
        joined = join_legs(legs, proven, turn, lambda i: _label(obstacles, i))
        ctrl2, fillets = joined.control, joined.fillet_radii
        for made, size, turn_k in zip(joined.fillets, fillets, joined.turns):
            if size > 0:  # the fillet replaces 2 a of the legs' lines
                length += _cubic_length(made) - 2 * size * fillet_reach(turn_k)
    cert = certify(ctrl2, verts, count, rho)
    if footprints:
        cert = Certificate(cert.margin, cert.where, footprints[cert.obstacle].source if cert.obstacle >= 0 else -1,
                           cert.pieces)
    if cert.margin < 0:  # never seen since the fix of short arcs; said, not hidden, if it comes back
        notes.append(f"The clearance is not proven along the whole route: the proof falls {-cert.margin:.3g} short "
                     f"near ({cert.where[0]:.6g}, {cert.where[1]:.6g}), by {_label(obstacles, cert.obstacle)}.")
    ctrl3 = np.concatenate([ctrl2, np.full(ctrl2.shape[:2] + (1,), z0)], axis=-1)
    path = BezierPath(ctrl3)
    best, at, who = _sampled_clearance(path, obstacles, r, samples)
    return GroundRoute(path, pieces, length, straight, c, growth, cert, best, at, who, footprints, tuple(notes),
                       np.array(vias, float).reshape(-1, 3), fillets, turn)


def _sampled_clearance(path: BezierPath, obstacles: Sequence[GroundObstacle], r: float,
                       samples: int) -> tuple[float, Array, int]:
    """The smallest sampled clearance of ``path``, where, and the obstacle's index."""
    u = np.linspace(0.0, path.n_segments, path.n_segments * samples + 1)
    pts = path.evaluate(u)
    best, at, who = np.inf, pts[0], -1
    for i, ob in enumerate(obstacles):
        d = ob.distance(pts) - r
        j = int(np.argmin(d))
        if d[j] < best:
            best, at, who = float(d[j]), pts[j], i
    return best, at, who


@dataclass(frozen=True)
class SpaceViaRoute:
    """A route in 3D through via points: the legs of :func:`~.space.plan_space` joined.

    Attributes
    ----------
    path : BezierPath
        The joined route (G1; through every via point).
    legs : list
        Each leg's route as :func:`~.space.plan_space` made it.
    length, straight : float
        The curve's length (Gauss-Legendre per segment) and the straight start-goal distance.
    margin : float
        A proven lower bound of the distance to every grown obstacle (sphere or rounded box) over the
        whole curve: the smallest of the legs' and the fillets' proofs.
    min_clearance : float
        The smallest clearance on a dense sampling, from the obstacles' shapes.
    via : ndarray, shape (k, 3)
    fillet_radii : tuple of float
    notes : tuple of str
    """

    path: BezierPath
    legs: list[SpaceRoute]
    length: float
    straight: float
    margin: float
    min_clearance: float
    via: Array
    fillet_radii: tuple[float, ...]
    notes: tuple[str, ...]

    @property
    def ratio(self) -> float:
        return self.length / self.straight if self.straight > 0 else 1.0


def space_certifier(shapes: GrownShapes, pad: float) -> Certifier:
    """A certifier of cubics in 3D against the grown spheres and boxes ``shapes``: the
    3D planner's own proof (:func:`~.space.certify_pieces`: exact chord distances less
    the handles' stray, halved until proven), and the obstacle nearest the weakest piece."""

    def certify(ctrl: Array) -> tuple[float, int]:
        ctrl = np.asarray(ctrl, float)
        if not len(shapes) or not len(ctrl):
            return np.inf, -1
        bounds = certify_pieces(ctrl, shapes, pad)
        j = int(np.argmin(bounds))
        t = np.linspace(0.0, 1.0, 33)[:, None]
        c = ctrl[j]
        pts = ((1 - t) ** 3 * c[0] + 3 * t * (1 - t) ** 2 * c[1] + 3 * t**2 * (1 - t) * c[2] + t**3 * c[3])
        _, who = shapes.nearest_signed(pts)
        near = who[who >= 0]
        return float(bounds[j]), int(near[0]) if len(near) else -1

    return certify


def plan_space_via(
    start: ArrayLike,
    goal: ArrayLike,
    obstacles: Sequence[Sphere | Box],
    clearance: float = 0.0,
    radius: float = 0.0,
    via: Sequence[ArrayLike] = (),
) -> SpaceViaRoute:
    """A smooth route in 3D through via points (each leg by :func:`~.space.plan_space`).

    Parameters
    ----------
    start, goal : array_like, shape (3,)
    obstacles : sequence of Sphere or Box
    clearance, radius : float
        As :func:`plan_ground`.
    via : sequence of array_like, shape (3,) each
        Points the route passes through, in order (at least one).

    Raises
    ------
    InvalidParameterError, ObstacleError, InsideObstacleError, NoRouteError
        As :func:`plan_ground`; a via point inside an obstacle's grown ball is named.
    """
    s3, g3 = _point(start, "start"), _point(goal, "goal")
    vias = _via_points(via)
    c, r = nonnegative(clearance, "clearance"), nonnegative(radius, "radius")
    obstacles = list(obstacles)
    points = [s3, *vias, g3]
    _check_distinct(points)
    growth = c + r
    for i, ob in enumerate(obstacles):
        if not isinstance(ob, Sphere | Box):
            raise ObstacleError(f"`obstacles` item {i} is a {type(ob).__name__}, not a Sphere or a Box (in 3D).",
                                "obstacles")
    shapes = GrownShapes(obstacles, growth)
    if len(shapes):
        depth, who = shapes.nearest_signed(np.array(vias, float).reshape(-1, 3))
        for k in range(len(vias)):
            if who[k] >= 0 and depth[k] < 0:
                i = int(who[k])
                raise InsideObstacleError(f"The `via` point {k + 1} is inside {_label(obstacles, i)} grown by "
                                          f"{growth:g}, by {-depth[k]:.6g}: move it that far out or lower the "
                                          "clearance.", "via", i, float(-depth[k]))
    legs = []
    for k in range(len(points) - 1):
        try:
            legs.append(plan_space(points[k], points[k + 1], obstacles, clearance=c, radius=r))
        except NoRouteError as exc:
            raise NoRouteError(f"No route from {_via_label(points, k)} to {_via_label(points, k + 1)}: {exc}",
                               "via") from None
    pad = float(shapes.size.max()) if len(shapes) else 1.0
    certifier = space_certifier(shapes, pad)
    joined = join_legs([np.asarray(leg.path.control, float) for leg in legs], certifier, 0.0,
                       lambda i: _label(obstacles, i))
    path = BezierPath(joined.control)
    length = _cubic_length(joined.control)
    margin = min([float(leg.margin) for leg in legs] + [joined.margin])
    best, _, _ = _sampled_clearance(path, obstacles, r, 64)
    notes = tuple(dict.fromkeys(n for leg in legs for n in leg.notes))
    return SpaceViaRoute(path, legs, length, float(np.linalg.norm(g3 - s3)), margin, best,
                         np.array(vias, float).reshape(-1, 3), joined.fillet_radii, notes)


__all__ = ["ARC_RADIUS_FACTOR", "GroundRoute", "SpaceViaRoute", "plan_ground", "plan_space_via", "space_certifier", "MARGIN"]
