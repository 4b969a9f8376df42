"""Avoid Obstacles: a route around static obstacles into a new curve object.

One function, :func:`avoid`, serves the operator, the command line (``pathglide avoid``)
and the Python API (``pathglide.avoid``).  The obstacles are read as evaluated
(:mod:`..scene.obstacles`), the route is planned by the core -- on the ground the exact
shortest route with a certified clearance (:func:`...core.avoidance.plan_ground`), else in
free 3D (:func:`...core.avoidance.plan_space`: certified, near the shortest; through via
points :func:`...core.avoidance.plan_space_via`, leg by leg) -- and written as one Bézier
spline in world space (the curve object at the identity transform).  In 3D a convex hull
obstacle is taken as the tighter of its enclosing sphere and its box (the 3D planner
avoids spheres and boxes), with a note.

Nothing in the scene changes until the route is planned and the name is known to be
free: a name taken by anything but a curve Avoid Obstacles made is refused, and such a
curve has its splines replaced rather than a second one made.
"""

from __future__ import annotations

import dataclasses
import time
from typing import Any

import bpy
import numpy as np

from ...core.avoidance import (
    GroundRoute,
    Hull,
    InsideObstacleError,
    SpaceRoute,
    SpaceViaRoute,
    plan_ground,
    plan_space,
    plan_space_via,
)
from ...core.errors import PathglideError
from ...core.messages import Message
from ...core.requests.avoid import AvoidOptions
from ..scene.context import current_scene
from ..scene.curves import curve_to_refill, write_tool_curve
from ..scene.objects import find_object
from ..scene.obstacles import SceneObstacle, read_obstacles, world_vertices
from ..scene.transforms import at_frame
from .avoid_moving import CurveBackup, MoverPlan, NoTimingError, bake_mover, plan_mover, reference_frame

#: The custom property that marks a curve made by Avoid Obstacles (its value: the
#: obstacles option); only such a curve is replaced by a route of the same name.
AVOID_CURVE_TAG = "pathglide_avoid_route"


@dataclasses.dataclass
class AvoidResult:
    """What :func:`avoid` made: the curve, the core's route, the obstacles as modelled,
    the mover's radius used, the seconds taken (reading, planning), messages."""

    curve: bpy.types.Object
    route: GroundRoute | SpaceRoute | SpaceViaRoute
    obstacles: list[SceneObstacle]
    options: AvoidOptions
    radius: float
    read_seconds: float
    plan_seconds: float
    replaced: bool
    messages: list[Message]
    mover: MoverPlan | None = None

    def to_dict(self) -> dict[str, Any]:
        """The report (``--report`` writes it; ``pathglide.avoid`` returns it)."""
        r = self.route
        ground = isinstance(r, GroundRoute)
        where, nearest, margin = None, None, 0.0 if isinstance(r, GroundRoute) else r.margin
        if isinstance(r, GroundRoute):
            where, margin = r.min_clearance_at.tolist(), r.certificate.margin
            if r.min_clearance_obstacle >= 0:
                nearest = self.obstacles[r.min_clearance_obstacle].name
        elif self.obstacles:
            where, nearest = _nearest_point(r.path, self.obstacles, self.radius)
        listed: list[dict[str, Any]] = [{"name": o.name, "shape": o.kind} for o in self.obstacles]
        report = {
            "curve": self.curve.name,
            "mode": "ground" if ground else "space",
            "length": r.length,
            "straight": r.straight,
            "ratio": r.ratio,
            "clearance": self.options.clearance,
            "radius": self.radius,
            "min_clearance": r.min_clearance,
            "min_clearance_at": where,
            "min_clearance_obstacle": nearest,
            "certified_margin": margin,
            "obstacles": listed,
            "via": [list(map(float, v)) for v in getattr(r, "via", ())],
            "fillet_radii": list(getattr(r, "fillet_radii", ())),
            "turn_radius": self.options.turn_radius,
            "read_seconds": self.read_seconds,
            "plan_seconds": self.plan_seconds,
            "replaced": self.replaced,
            "messages": [str(m) for m in self.messages],
        }
        if self.mover is not None:
            mover = report["mover"] = self.mover.to_dict()
            for key in ("min_clearance", "certified_margin"):  # every obstacle moves: the route meets none
                value = report[key]
                if isinstance(value, float) and not np.isfinite(value):
                    report[key] = None
            report["obstacles"] = [*listed, *({"name": o.name, "shape": "sphere", "moving": True}
                                              for o in self.mover.moving)]
            # The smallest clearance over every obstacle: the still ones' (on the route) or the moving ones'.
            report["min_clearance_frame"] = None
            if mover["min_clearance"] is not None and (report["min_clearance"] is None
                                                       or mover["min_clearance"] < report["min_clearance"]):
                for key in ("min_clearance", "min_clearance_at", "min_clearance_obstacle"):
                    report[key] = mover[key]
                report["min_clearance_frame"] = mover["min_clearance_frame"]
        return report


def _nearest_point(path: Any, obstacles: list[SceneObstacle], radius: float) -> tuple[list[float], str]:
    """Where a 3D route comes closest to an obstacle's own shape, and which (a dense
    sampling, 64 points a segment, as the core's ``min_clearance``)."""
    u = np.linspace(0.0, path.n_segments, path.n_segments * 64 + 1)
    pts = path.evaluate(u)
    best, at, who = np.inf, pts[0], obstacles[0].name
    for ob in obstacles:
        d = ob.shape.distance(pts) - radius
        j = int(np.argmin(d))
        if d[j] < best:
            best, at, who = float(d[j]), pts[j], ob.name
    return [float(c) for c in at], who


def _end(value: str | tuple[float, ...], what: str, depsgraph: bpy.types.Depsgraph) -> np.ndarray:
    if isinstance(value, str):
        obj = find_object(value, what)
        return np.array(obj.evaluated_get(depsgraph).matrix_world.translation, dtype=np.float64)
    return np.asarray(value, dtype=np.float64)


def _mover_radius(options: AvoidOptions, depsgraph: bpy.types.Depsgraph) -> float:
    if options.radius is not None:
        return float(options.radius)
    if options.object is None:
        return 0.0
    obj = find_object(options.object, "object")
    verts = world_vertices(obj, depsgraph)
    if len(verts) == 0:
        return 0.0
    origin = np.array(obj.evaluated_get(depsgraph).matrix_world.translation, dtype=np.float64)
    # The mover's centre follows the route, so its radius is measured from its origin.
    return float(np.linalg.norm(verts - origin, axis=1).max())


#: Object types without geometry: as via points they are markers, never obstacles.
_MARKERS = ("EMPTY", "CAMERA", "LIGHT", "SPEAKER", "LIGHT_PROBE", "LIGHTPROBE")


def _not_obstacles(options: AvoidOptions, curve_name: str) -> dict[str, str]:
    """Objects never taken as obstacles, by name, with what each is: the ends, the mover,
    via markers without geometry (an empty; a via *mesh* stays an obstacle, so a via point
    inside it is refused by name), this route's curve and every other route Avoid
    Obstacles made (a route left in the obstacles' collection is not an obstacle)."""
    skip: dict[str, str] = {}
    for route in bpy.data.objects:
        if route.get(AVOID_CURVE_TAG) is not None or route.name == curve_name:
            skip[route.name] = "a route made by Avoid Obstacles"
    for point in options.via:
        marker = bpy.data.objects.get(point) if isinstance(point, str) else None
        if marker is not None and marker.type in _MARKERS:
            kind = marker.type.lower().replace("_", " ")
            skip[marker.name] = f"a via point ({'an' if kind[0] in 'aeiou' else 'a'} {kind})"
    ends: tuple[tuple[str, object], ...] = (("an end (`from_`)", options.from_), ("an end (`to`)", options.to),
                                            ("the mover", options.object))
    for role, end in ends:
        if isinstance(end, str):
            skip[end] = role
    return skip


def _renamed(exc: PathglideError) -> PathglideError:
    """The core's error in the options' words: `start`/`goal` are `from_`/`to`."""
    words = {"start": "from_", "goal": "to"}
    text = str(exc).replace("`start`", "`from_`").replace("`goal`", "`to`")
    parameter = words.get(exc.parameter or "", exc.parameter)
    if isinstance(exc, InsideObstacleError):
        return InsideObstacleError(text, parameter or "from_", exc.obstacle, exc.depth)
    if isinstance(exc, NoTimingError):
        return NoTimingError(text, parameter or "max_speed", exc.obstacle, exc.time, exc.distance)
    return type(exc)(text, parameter)


def avoid(options: AvoidOptions, *, scene: bpy.types.Scene | None = None,
          collection: bpy.types.Collection | None = None) -> AvoidResult:
    """Plan the route the options ask for and make it a curve object (see the module).

    Raises
    ------
    PathglideError
        Bad options, an obstacle without geometry, an end inside a grown obstacle
        (named, with the depth), an enclosed goal, a name that is taken; nothing is changed.
    """
    scene = scene or current_scene()
    obstacles: list[SceneObstacle] = []
    try:
        depsgraph = bpy.context.evaluated_depsgraph_get()
        name = options.curve_name
        existing = curve_to_refill(name, AVOID_CURVE_TAG, "Avoid Obstacles")
        assert options.from_ is not None and options.to is not None and options.obstacles is not None
        start, goal = _end(options.from_, "from_", depsgraph), _end(options.to, "to", depsgraph)
        via = [_end(v, "via", depsgraph) for v in options.via]
        radius = _mover_radius(options, depsgraph)
        skip = _not_obstacles(options, name)
        started = time.perf_counter()
        # In 3D the planner takes spheres and boxes: a hull becomes the tighter of the two.
        shape = "auto" if options.shape == "hull" and not options.ground else options.shape
        with at_frame(scene, reference_frame(options, scene)):  # where the still ones are told apart
            obstacles, notes = read_obstacles(options.obstacles, shape, depsgraph, skip)
        if options.shape == "hull" and not options.ground and obstacles:
            notes.append("In 3D each obstacle's convex hull is taken as the tighter of its enclosing sphere "
                         "and its box (the 3D planner avoids spheres and boxes); `shape` hull is the tightest "
                         "on the ground.")
        read_seconds = time.perf_counter() - started
        shapes = [o.shape for o in obstacles]
        started = time.perf_counter()
        mover = plan_mover(options, obstacles, scene, start, goal, radius, via)  # None without `frames`
        route: GroundRoute | SpaceRoute | SpaceViaRoute
        if mover is not None:
            route, obstacles = mover.made.route, mover.obstacles
        elif options.ground:
            route = plan_ground(start, goal, shapes, clearance=options.clearance, radius=radius, via=via,
                                turn_radius=options.turn_radius)
        else:
            balls = [s for s in shapes if not isinstance(s, Hull)]  # hulls were read as spheres or boxes
            assert len(balls) == len(shapes)
            if via:
                route = plan_space_via(start, goal, balls, clearance=options.clearance, radius=radius, via=via)
            else:
                route = plan_space(start, goal, balls, clearance=options.clearance, radius=radius)
        plan_seconds = time.perf_counter() - started
    except PathglideError as exc:
        raise _renamed(exc) from None
    # With no obstacles read, the note naming what was empty replaces the core's own.
    core_notes = [n for n in route.notes if obstacles or not n.startswith("No obstacles")]
    messages = [Message.info(n) for n in notes]
    messages += [Message.info(n.replace("`goal`", "`to`").replace("`start`", "`from_`")) for n in core_notes]
    # A refilled curve is put back as it was if the mover's bake fails.
    backup = CurveBackup(existing, AVOID_CURVE_TAG) if mover is not None and existing is not None else None
    curve = _write_curve(name, np.asarray(route.path.control, dtype=np.float64), existing,
                         collection or scene.collection, scene, options.obstacles)
    kinds = [sum(o.kind == k for o in obstacles) for k in ("sphere", "box", "hull")]
    shown = f"{kinds[0]} sphere(s), {kinds[1]} box(es)" + (f", {kinds[2]} hull(s)" if kinds[2] else "")
    through = f" through {len(via)} via point(s)" if via else ""
    around = (f"around {len(obstacles)} {'still ' if mover is not None else ''}obstacle(s) ({shown})" if obstacles
              else "with no still obstacle")
    smallest = (f", smallest clearance {route.min_clearance:.4g}" if np.isfinite(route.min_clearance) else "")
    messages.append(Message.info(
        f"{'Replaced' if existing is not None else 'Made'} {curve.name!r} {around}{through}"
        f"{' on the ground' if options.ground else ''}: "
        f"length {route.length:.6g} ({route.ratio:.4f} of the straight distance){smallest}."
    ))
    if mover is not None:
        messages += bake_mover(options, curve, mover, scene, existing is None, backup)
    return AvoidResult(curve, route, obstacles, options, radius, read_seconds, plan_seconds,
                       existing is not None, messages, mover)


def _write_curve(name: str, control: np.ndarray, existing: bpy.types.Object | None,
                 collection: bpy.types.Collection, scene: bpy.types.Scene, obstacles: str) -> bpy.types.Object:
    """One Bézier spline through the segments ``control`` (m, 4, 3): free handles, the
    ends' outer handles on their points."""
    points = np.vstack([control[:, 0], control[-1:, 3]])
    left = np.vstack([control[:1, 0], control[:, 2]])
    right = np.vstack([control[:, 1], control[-1:, 3]])
    spline = ("bezier", points, left, right, False)
    return write_tool_curve(name, spline, existing, collection, scene, AVOID_CURVE_TAG, obstacles)


__all__ = ["AVOID_CURVE_TAG", "AvoidResult", "avoid"]
