"""Avoid Obstacles with ``frames``: the route and its timing planned together, the mover baked.

:func:`plan_mover` splits the obstacles into still and moving ones over the frame range
(:mod:`..scene.moving_obstacles`, sub-frames included) and asks the core for a route among
the still ones with a timing past the moving ones (:func:`...core.avoidance.moving.plan_moving`:
the lecture's wait-or-go-ahead found by a search in the (time, distance) plane, with a
proven clearance, and detours round an obstacle that blocks).  Without ``frames``, obstacles
that move over the scene's frame range are refused by name.  :func:`bake_mover` bakes the
mover along the route curve through the one bake function (:func:`.service.bake`) with the
planned timing as timing keys, so Clear Bake, segments and re-bakes work as for any bake.

Speeds are the bake's: scene units per second (``max_speed``), converted to frames with the
scene's frame rate.
"""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Sequence
from typing import Any, cast

import bpy
import numpy as np

from ...core.arclength import ArcLength
from ...core.avoidance.moving import MovingObstacle, MovingRoute, NoTimingError, plan_moving
from ...core.errors import InvalidParameterError, PathglideError
from ...core.messages import Message
from ...core.requests.avoid import AvoidOptions
from ..scene.arrays import as_array
from ..scene.moving_obstacles import moving_matrices, sample_frames, split_moving
from ..scene.obstacles import SceneObstacle
from ..scene.transforms import is_animated, over_frames
from .resolve import BakeError, BakeRequest
from .service import bake

#: Room the plan keeps beyond the clearance, as a fraction of the mover's largest travel in
#: one frame: Blender's automatic handles between per-frame keys leave the planned motion
#: by a little between frames (measured in tests/blender/avoid/test_avoid_moving.py); the
#: route keeps it from the still obstacles too.
SLACK_PER_FRAME_TRAVEL = 0.05


@dataclasses.dataclass
class MoverPlan:
    """The planned route and timing, the obstacles as the route's planner saw them (the
    still ones, then the detours' spheres) and the moving ones."""

    made: MovingRoute
    obstacles: list[SceneObstacle]
    moving: list[MovingObstacle]
    fps: float
    plan_seconds: float
    slack: float = 0.0
    bake_report: dict[str, Any] | None = None
    bake_seconds: float = 0.0

    def position(self, frame: float) -> np.ndarray:
        """Where the planned motion is at ``frame``, shape (3,) (world)."""
        path = self.made.route.path
        table = ArcLength(path, tolerance=1e-9)
        distance = self.made.timing.distance(np.array([frame]))
        return np.asarray(path.evaluate(table.u_of_s(distance)), dtype=np.float64)[0]

    def to_dict(self) -> dict[str, Any]:
        """The mover's part of the report (speeds in scene units per second, times in frames)."""
        p = self.made.timing
        named = [o.name for o in self.moving]
        return {
            "frames": [p.t0, p.t1],
            "slack": self.slack,  # kept beyond the clearance by the route and the timing
            "moving_obstacles": named,
            "detours": list(self.made.detours),
            "certified_margin": p.certified if math.isfinite(p.certified) else None,  # None: nothing moves
            "certified_frame": p.certified_time,
            "certified_obstacle": named[p.certified_obstacle] if 0 <= p.certified_obstacle < len(named) else None,
            "min_clearance": p.min_clearance if named else None,
            "min_clearance_frame": p.min_clearance_time if named else None,
            "min_clearance_obstacle": named[p.min_clearance_obstacle] if named else None,
            "min_clearance_at": self.position(p.min_clearance_time).tolist() if named else None,
            "max_speed": p.max_speed * self.fps,
            "peak_speed": p.peak_speed * self.fps,
            "timing_keys": len(p.keys),
            "grid": [p.rows, p.cells],
            "plan_seconds": self.plan_seconds,
            "bake_seconds": self.bake_seconds,
            "bake": self.bake_report,
        }


def _fps(scene: bpy.types.Scene) -> float:
    return float(scene.render.fps) / float(scene.render.fps_base)


def reference_frame(options: AvoidOptions, scene: bpy.types.Scene) -> float:
    """The frame the obstacles are read at, and the moving ones told from the still ones
    against: the first of ``frames``, else the scene's first frame (so neither depends on
    the current frame)."""
    return float(options.frames[0] if options.frames is not None else scene.frame_start)


def refuse_moving(obstacles: list[SceneObstacle], scene: bpy.types.Scene) -> None:
    """Without ``frames``: refuse obstacles that move or deform over the scene's frame range
    (named), compared with its first frame."""
    objects = [bpy.data.objects[o.name] for o in obstacles]
    frames = sample_frames(scene.frame_start, max(scene.frame_end, scene.frame_start + 1), 1)
    moving = moving_matrices(scene, objects, frames)
    if moving:
        names = ", ".join(repr(n) for n in moving)
        raise InvalidParameterError(
            f"The obstacle(s) {names} move or change shape (over the scene's frames {scene.frame_start}-{scene.frame_end}): a route "
            "alone cannot keep clear of them. Give the frame range (`frames`) and the mover (`object`) to plan the "
            "route and its timing together, or take them out of `obstacles`. Nothing was changed.", "frames")


def plan_mover(options: AvoidOptions, obstacles: list[SceneObstacle], scene: bpy.types.Scene, start: np.ndarray,
               goal: np.ndarray, radius: float, via: Sequence[np.ndarray] = ()) -> MoverPlan | None:
    """The route and timing for ``frames`` (None without ``frames``, after refusing moving
    obstacles).

    Raises
    ------
    NoTimingError
        No timing on any route tried: the message names the obstacle and the frame.
    """
    if options.frames is None:
        refuse_moving(obstacles, scene)
        return None
    first, last = options.frames
    fps = _fps(scene)
    mover = bpy.data.objects.get(options.object) if isinstance(options.object, str) else None
    if mover is not None and options.from_ == mover.name and is_animated(mover):
        # The mover starts where it is on the first frame (a re-bake: where its bake starts).
        start = over_frames(scene, [float(first)], {"at": lambda: as_array(mover.matrix_world)[:3, 3]})["at"][0]
    frames = sample_frames(first, last, options.substeps)
    still, moving = split_moving(obstacles, scene, frames)
    started = time.perf_counter()
    limit = None if options.max_speed is None else options.max_speed / fps
    travel = float(np.linalg.norm(goal - start)) / (last - first)
    slack = SLACK_PER_FRAME_TRAVEL * travel
    made = plan_moving(start, goal, [o.shape for o in still], moving, first, last, options.clearance, radius,
                       limit, options.ground, slack, via=via, turn_radius=options.turn_radius, per_second=fps)
    # The route's obstacle indices run over the still obstacles, then the detours' spheres.
    planned = still + [SceneObstacle(s.name, np.zeros((0, 3)), s) for s in made.extra]
    return MoverPlan(made, planned, moving, fps, time.perf_counter() - started, slack)


class CurveBackup:
    """An existing route curve as it was before it is refilled, to put back when the mover's
    bake fails (its curve data copied, its parent, local transform, collections and tag)."""

    def __init__(self, curve: bpy.types.Object, tag: str) -> None:
        self.curve = curve
        self.data = curve_data(curve).copy()
        self.name = curve_data(curve).name
        self.parent = curve.parent
        self.basis = curve.matrix_basis.copy()
        self.collections = list(curve.users_collection)
        self.tag, self.value = tag, curve.get(tag)

    def restore(self) -> None:
        """Put the curve back as it was; the backup is used up."""
        curve, refilled = self.curve, curve_data(self.curve)
        curve.data = self.data
        if refilled.users == 0:
            bpy.data.curves.remove(refilled)
            self.data.name = self.name
        curve.parent = self.parent
        curve.matrix_basis = self.basis
        for c in list(curve.users_collection):
            if c not in self.collections:
                c.objects.unlink(curve)
        if self.value is None:
            curve.pop(self.tag, None)
        else:
            curve[self.tag] = self.value

    def discard(self) -> None:
        """The bake went through: the copy is not needed."""
        if self.data.users == 0:
            bpy.data.curves.remove(self.data)


def curve_data(curve: bpy.types.Object) -> bpy.types.Curve:
    return cast(bpy.types.Curve, curve.data)


def bake_mover(options: AvoidOptions, curve: bpy.types.Object, plan: MoverPlan, scene: bpy.types.Scene,
               made_curve: bool, backup: CurveBackup | None = None) -> list[Message]:
    """Bake ``object`` along ``curve`` with the planned timing; on failure a curve made by this
    call is removed again, a refilled one is put back as it was (``backup``), so nothing is
    changed, and the bake's error is raised."""
    assert options.object is not None
    keys = tuple((float(t), float(s)) for t, s in plan.made.timing.keys)
    request = BakeRequest([options.object], options.bake_options(curve.name, keys), where="")
    started = time.perf_counter()
    try:
        report = bake([request], scene=scene)
    except BakeError:
        if backup is not None:
            backup.restore()
        elif made_curve:
            data = curve.data
            bpy.data.objects.remove(curve)
            if isinstance(data, bpy.types.Curve) and data.users == 0:
                bpy.data.curves.remove(data)
        raise
    if backup is not None:
        backup.discard()
    plan.bake_seconds = time.perf_counter() - started
    plan.bake_report = report.to_dict()
    p = plan.made.timing
    messages = [Message.warning(w) for o in report.objects for w in o.warnings]
    if plan.made.detours:
        messages.append(Message.info(
            f"No timing on the shortest route gets past {', '.join(repr(n) for n in plan.made.detours)}: the route "
            "goes round where it blocks."))
    moving = ", ".join(repr(o.name) for o in plan.moving) or "none"
    text = (f"Baked {options.object!r} along {curve.name!r} over frames {p.t0:g}-{p.t1:g} past the moving "
            f"obstacle(s) {moving}")
    if plan.moving:
        text += f": proven margin {p.certified:.4g} beyond the clearance"
    if plan.moving:
        text += (f", smallest clearance {p.min_clearance:.4g} at frame {p.min_clearance_time:.4g} "
                 f"({plan.moving[p.min_clearance_obstacle].name!r})")
    messages.append(Message.info(text + f"; top speed {p.peak_speed * plan.fps:.4g} units/s."))
    return messages


__all__ = ["CurveBackup", "MoverPlan", "NoTimingError", "PathglideError", "bake_mover", "plan_mover", "refuse_moving"]
