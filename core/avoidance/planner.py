"""Routes around static obstacles on the ground, with a certified clearance.

:func:`plan_ground` is the entry point: it cuts the grown obstacles with the horizontal
plane through the start (:mod:`.shapes`), finds the exact shortest line-and-arc route
among the footprints (:mod:`.ground`), turns it into a G1 cubic Bézier chain and proves
its clearance along the whole curve (:mod:`.certify`).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..checks import real_array, real_number
from ..errors import InvalidParameterError
from ..paths.bezier import BezierPath
from .certify import Certificate, bezier_controls, certify
from .errors import InsideObstacleError, NoRouteError, ObstacleError
from .ground import MARGIN, TOLERANCE, Piece, _padded, shortest_ground_route
from .shapes import Box, Footprint, Obstacle, Sphere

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
        The route as lines and arcs, in the plane's (x, y).
    length : float
        The length of the line-and-arc route (the Bézier's is within 1e-4 of it).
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

    @property
    def ratio(self) -> float:
        """Length over the straight distance (>= 1)."""
        return self.length / self.straight if self.straight > 0 else 1.0


def _point(value: ArrayLike, name: str) -> Array:
    p = real_array(value, name, error=InvalidParameterError)
    if p.shape != (3,):
        raise InvalidParameterError(f"`{name}` must be a point of shape (3,), got {p.shape}.", name)
    return p


def _label(obstacles: Sequence[Obstacle], i: int) -> str:
    name = obstacles[i].name
    return f"obstacle {i} ({name!r})" if name else f"obstacle {i}"


def plan_ground(
    start: ArrayLike,
    goal: ArrayLike,
    obstacles: Sequence[Obstacle],
    clearance: float = 0.0,
    radius: float = 0.0,
    samples: int = 64,
) -> GroundRoute:
    """The shortest smooth route on the ground that keeps the clearance.

    Parameters
    ----------
    start, goal : array_like, shape (3,)
        The route lies in the horizontal plane through ``start``; the goal is moved
        onto it (vertically) if it is not there, with a note.
    obstacles : sequence of Sphere or Box
    clearance : float
        The distance to keep from every obstacle's surface, >= 0 (scene units).
    radius : float
        The mover's own radius, >= 0: its centre keeps ``clearance + radius``.
    samples : int
        Samples per Bézier segment for the measured (not certified) minimum.

    Returns
    -------
    GroundRoute

    Raises
    ------
    InvalidParameterError
        ``start``/``goal`` not points, start on the goal, ``clearance`` or ``radius``
        negative or not finite.
    ObstacleError
        An item of ``obstacles`` that is not a Sphere or a Box.
    InsideObstacleError
        The start or the goal inside a grown obstacle (named, with the depth).
    NoRouteError
        The goal cannot be reached: it (or the start) is enclosed by grown obstacles.
    """
    s3, g3 = _point(start, "start"), _point(goal, "goal")
    c = real_number(clearance, "clearance")
    if c < 0:
        raise InvalidParameterError(f"`clearance` must be >= 0, got {c}.", "clearance")
    r = real_number(radius, "radius")
    if r < 0:
        raise InvalidParameterError(f"`radius` (the mover's) must be >= 0, got {r}.", "radius")
    obstacles = list(obstacles)
    for i, ob in enumerate(obstacles):
        if not isinstance(ob, Sphere | Box):
            raise ObstacleError(f"`obstacles` item {i} is a {type(ob).__name__}, not a Sphere or a Box.",
                                "obstacles")
    growth = c + r
    z0 = float(s3[2])
    notes: list[str] = []
    if g3[2] != z0:
        notes.append(f"The goal is {g3[2] - z0:+.6g} off the start's plane z = {z0:g}: the route ends on "
                     "that plane, straight below or above it.")
        g3 = np.array([g3[0], g3[1], z0])
    straight = float(np.linalg.norm(g3 - s3))
    if straight == 0:
        raise InvalidParameterError("`start` and `goal` are the same point: there is no route to plan.", "goal")

    footprints: list[Footprint] = []
    for i, ob in enumerate(obstacles):
        f = ob.footprint(z0, growth)
        if f is not None:
            footprints.append(Footprint(f.vertices, f.rho, source=i))
    scale = float(max(np.abs(s3).max(), np.abs(g3).max()) + 1.0)
    for name, p in (("start", s3), ("goal", g3)):
        for f in footprints:
            sd = float(f.signed_distance(p[:2]))
            if sd < -TOLERANCE * scale:
                depth = -sd
                raise InsideObstacleError(
                    f"The `{name}` is inside {_label(obstacles, f.source)} grown by {growth:g} "
                    f"(clearance {c:g} + radius {r:g}), by {depth:.6g}: move it that far out or lower the "
                    "clearance.", name, f.source, depth)

    if not footprints:
        notes.append("No obstacle reaches the route's plane: the route is straight." if obstacles
                     else "No obstacles: the route is straight.")
        pieces = [Piece(s3[:2].copy(), g3[:2].copy())]
        length = straight
    else:
        found = shortest_ground_route(np.stack([s3[:2], g3[:2]]), footprints)
        if found is None:
            raise NoRouteError(
                f"No route from `start` to `goal` keeps {growth:g} (clearance {c:g} + radius {r:g}) from the "
                "obstacles: the goal or the start is enclosed by them.", "goal")
        pieces, length = found

    ctrl2 = bezier_controls(pieces)
    if footprints:
        verts, count = _padded(footprints)
        rho = np.array([f.rho for f in footprints])
        cert = certify(ctrl2, verts, count, rho)
        cert = Certificate(cert.margin, cert.where, footprints[cert.obstacle].source if cert.obstacle >= 0 else -1,
                           cert.pieces)
    else:
        cert = certify(ctrl2, np.zeros((0, 1, 2)), np.zeros(0, int), np.zeros(0))
    ctrl3 = np.concatenate([ctrl2, np.full(ctrl2.shape[:2] + (1,), z0)], axis=-1)
    path = BezierPath(ctrl3)
    u = np.linspace(0.0, path.n_segments, path.n_segments * samples + 1)
    pts = path.evaluate(u)
    best, at, who = np.inf, pts[0], -1
    for i, ob in enumerate(obstacles):
        d = ob.distance(pts) - r
        j = int(np.argmin(d))
        if d[j] < best:
            best, at, who = float(d[j]), pts[j], i
    return GroundRoute(path, pieces, length, straight, c, growth, cert, best, at, who, footprints, tuple(notes))


__all__ = ["GroundRoute", "plan_ground", "MARGIN"]
