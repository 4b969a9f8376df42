"""Reading a Follow Path constraint: its target, settings and inputs over a bake's frames.

What Blender's Follow Path does (its constraint evaluation and ``BKE_where_on_path``):
the owner's world matrix before the constraint, ``M``, becomes ``C @ [R | p] @ M``,
where ``C`` is the curve object's world matrix and ``p`` the point of the curve's
*first* spline (in its own space) at a fraction of the length of the polyline Blender
evaluates it as (``resolution_u`` points per segment), ``R`` that point's frame
(with *Follow Curve*; the identity otherwise), and the result's axes keep the owner's
scale.  So the owner's own location, its parent and the curve's transform all act:
the location is an offset in the path's frame.  The fraction itself is
:func:`~...core.timing.fractions.follow_path_fractions`.

This module only reads: :func:`find_follow_path` picks the constraint,
:func:`read_follow_path` reads it with the curve's evaluation time, the curve's world
matrix and the owner's parent space at every frame (stepping frames only when one of
them is animated, and restoring the current frame).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from typing import cast

import bpy
import numpy as np
from numpy.typing import NDArray

from ...core.errors import InvalidParameterError
from .arrays import as_array
from .transforms import is_animated, parent_space

Array = NDArray[np.float64]

#: Follow Path's axis identifiers as Pathglide's axis names.
FORWARD_AXES = {
    "FORWARD_X": "+X", "FORWARD_Y": "+Y", "FORWARD_Z": "+Z",
    "TRACK_NEGATIVE_X": "-X", "TRACK_NEGATIVE_Y": "-Y", "TRACK_NEGATIVE_Z": "-Z",
}
UP_AXES = {"UP_X": "+X", "UP_Y": "+Y", "UP_Z": "+Z"}


@dataclasses.dataclass(frozen=True)
class FollowPathRig:
    """A Follow Path constraint and what it reads at each frame of a bake.

    Attributes
    ----------
    constraint : str
        The constraint's name.
    curve : bpy.types.Object
        Its target, a curve object.
    forward_axis, up_axis : str
        Its axes as Pathglide names them (``"+Y"``, ``"-X"``; up is always positive).
    follow, fixed, radius : bool
        *Follow Curve*, *Fixed Position*, *Curve Radius*.
    offset : ndarray, shape (F,)
        *Offset* at each frame (it may be animated), in the curve's evaluation time
        (frames of its path duration).
    offset_factor : ndarray, shape (F,)
        *Offset Factor* at each frame, the fraction used with *Fixed Position*.
    influence : ndarray, shape (F,)
    twist_mode : str
        The curve's Twist Method (``"MINIMUM"``, ``"Z_UP"``, ``"TANGENT"``).
    twist_smooth : float
        The curve's Smooth (of the twist).
    flat : bool
        A 2D curve (no twist, no tilt: its frame has the curve's local +Z up).
    spline_type : str
        The first spline's type (``"BEZIER"``, ``"POLY"``, ``"NURBS"``).
    cyclic, clamp : bool
        The first spline is cyclic; the curve's *Clamp*.
    duration : float
        The curve's path duration (*Frames*).
    resolution : int
        The curve's ``resolution_u``: Blender follows a polyline of that many points a segment.
    radii : ndarray, shape (n,)
        The radius of each control point of the first spline.
    frames : ndarray, shape (F,)
    eval_time : ndarray, shape (F,)
        The curve's evaluation time at each frame, as its animation (keys, modifiers,
        drivers) sets it.
    curve_matrices : ndarray, shape (F, 4, 4)
        The curve object's world matrix at each frame.
    parent_spaces : ndarray, shape (F, 4, 4)
        The owner's parent space at each frame (the identity without a parent).
    """

    constraint: str
    curve: bpy.types.Object
    forward_axis: str
    up_axis: str
    follow: bool
    fixed: bool
    radius: bool
    offset: Array
    offset_factor: Array
    influence: Array
    twist_mode: str
    twist_smooth: float
    flat: bool
    spline_type: str
    cyclic: bool
    clamp: bool
    duration: float
    resolution: int
    radii: Array
    frames: Array
    eval_time: Array
    curve_matrices: Array
    parent_spaces: Array


def follow_path_constraints(obj: bpy.types.Object) -> list[bpy.types.Constraint]:
    """The object's Follow Path constraints, muted or not, in stack order."""
    return [c for c in obj.constraints if c.type == "FOLLOW_PATH"]


def find_follow_path(obj: bpy.types.Object, muted_by_bake: str = "") -> bpy.types.Constraint:
    """The Follow Path constraint to adopt: the one that acts, or the one an earlier
    adopting bake muted (``muted_by_bake``, still muted).

    Raises
    ------
    InvalidParameterError
        None at all, none that acts, or several that act (the later ones would
        follow their paths from where the earlier ones put the object).
    """
    every = follow_path_constraints(obj)
    if not every:
        raise InvalidParameterError(
            f"{obj.name!r} has no Follow Path constraint to adopt (`adopt_follow_path`); add one, or bake it along "
            "a path with `path`.",
            "adopt_follow_path",
        )
    acting = [c for c in every if (not c.mute and c.influence > 0) or (c.name == muted_by_bake and c.mute)]
    if not acting:
        names = ", ".join(repr(c.name) for c in every)
        raise InvalidParameterError(
            f"The Follow Path constraint(s) of {obj.name!r} ({names}) are muted or have no influence, so they do not "
            "move it; unmute the one to adopt (`adopt_follow_path`).",
            "adopt_follow_path",
        )
    if len(acting) > 1:
        names = ", ".join(repr(c.name) for c in acting)
        raise InvalidParameterError(
            f"{obj.name!r} has {len(acting)} Follow Path constraints that act ({names}); each later one follows its "
            "path from where the earlier ones put the object, which is no single path. Mute all but the one to "
            "adopt (`adopt_follow_path`).",
            "adopt_follow_path",
        )
    return acting[0]


def read_follow_path(
    obj: bpy.types.Object, con: bpy.types.Constraint, frames: Sequence[int], scene: bpy.types.Scene
) -> FollowPathRig:
    """The constraint, its curve's timing and the transforms it combines, at ``frames``.

    Raises
    ------
    InvalidParameterError
        No target, a target that is not a curve object, a curve without Path
        Animation (``use_path``: the constraint then does nothing), or a curve
        without splines; the message names the constraint.
    """
    fp = cast(bpy.types.FollowPathConstraint, con)
    where = f"The Follow Path constraint {con.name!r} of {obj.name!r}"
    curve_obj = fp.target
    if curve_obj is None:
        raise InvalidParameterError(f"{where} has no target curve; choose one, or remove the constraint.",
                                    "adopt_follow_path")
    if curve_obj.type != "CURVE":
        raise InvalidParameterError(
            f"{where} targets {curve_obj.name!r}, a {curve_obj.type.lower()} object; Follow Path follows curve "
            "objects only, so it does not move the object.",
            "adopt_follow_path",
        )
    cu = cast(bpy.types.Curve, curve_obj.data)
    if not cu.use_path:
        raise InvalidParameterError(
            f"{where} follows {curve_obj.name!r}, whose Path Animation is off (Curve > Path Animation), so the "
            "constraint does not move the object; turn it on to adopt the constraint.",
            "adopt_follow_path",
        )
    if not len(cu.splines):
        raise InvalidParameterError(f"{where} follows {curve_obj.name!r}, which has no splines.", "adopt_follow_path")
    spline = cu.splines[0]
    points = spline.bezier_points if spline.type == "BEZIER" else spline.points
    radii = np.empty(len(points), dtype=np.float64)
    points.foreach_get("radius", radii)
    per_frame = _over_frames(obj, con.name, curve_obj, list(frames), scene)
    return FollowPathRig(
        constraint=con.name,
        curve=curve_obj,
        forward_axis=FORWARD_AXES[fp.forward_axis],
        up_axis=UP_AXES[fp.up_axis],
        follow=bool(fp.use_curve_follow),
        fixed=bool(fp.use_fixed_location),
        radius=bool(fp.use_curve_radius),
        offset=per_frame["offset"],
        offset_factor=per_frame["offset_factor"],
        influence=per_frame["influence"],
        twist_mode=str(cu.twist_mode),
        twist_smooth=float(cu.twist_smooth),
        flat=cu.dimensions == "2D",
        spline_type=str(spline.type),
        cyclic=bool(spline.use_cyclic_u),
        clamp=bool(cu.use_path_clamp),
        duration=float(cu.path_duration),
        resolution=int(cu.resolution_u),
        radii=radii,
        frames=np.asarray(frames, dtype=np.float64),
        eval_time=per_frame["eval_time"],
        curve_matrices=per_frame["curve"],
        parent_spaces=per_frame["parent"],
    )


def _animated(ad: bpy.types.AnimData | None) -> bool:
    return ad is not None and (ad.action is not None or bool(len(ad.drivers)) or bool(len(ad.nla_tracks)))


#: What is read at each frame, and its shape there.
_PER_FRAME = {"eval_time": (), "offset": (), "offset_factor": (), "influence": (), "curve": (4, 4), "parent": (4, 4)}


def _over_frames(
    obj: bpy.types.Object, name: str, curve_obj: bpy.types.Object, frames: list[int], scene: bpy.types.Scene
) -> dict[str, Array]:
    """What the constraint reads, as Blender evaluates it at each frame: the curve's
    evaluation time, the constraint's offset, offset factor and influence (F,), the
    curve's world matrix and the owner's parent space (F, 4, 4).

    The frames are stepped only when something of it is animated (the curve's data or
    object, the owner's animation, which may key the constraint, its parent)."""
    parent = obj.parent
    moving = (
        _animated(cast(bpy.types.Curve, curve_obj.data).animation_data) or _animated(obj.animation_data)
        or is_animated(curve_obj) or (parent is not None and is_animated(parent))
    )

    def read() -> dict[str, object]:
        depsgraph = bpy.context.evaluated_depsgraph_get()
        con = cast(bpy.types.FollowPathConstraint, obj.evaluated_get(depsgraph).constraints[name])
        evaluated = cast(bpy.types.Curve, curve_obj.evaluated_get(depsgraph).data)
        return {
            "eval_time": evaluated.eval_time, "offset": con.offset, "offset_factor": con.offset_factor,
            "influence": con.influence, "curve": as_array(curve_obj.matrix_world), "parent": parent_space(obj),
        }

    n = len(frames)
    out = {key: np.empty((n, *shape)) for key, shape in _PER_FRAME.items()}
    if not moving:
        now = read()
        for key in out:
            out[key][:] = now[key]
        return out
    original = (scene.frame_current, scene.frame_subframe)
    try:
        for i, f in enumerate(frames):
            scene.frame_set(int(f))
            for key, value in read().items():
                out[key][i] = value
    finally:
        scene.frame_set(original[0], subframe=original[1])
    return out
