"""Reading the scene: paths from curve objects, world matrices over frames.

Everything here reads Blender data and hands numpy arrays to the core; nothing here
changes the scene except the current frame, which is always restored.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Iterable, Sequence

import bpy
import numpy as np
from numpy.typing import NDArray

from ..core.arclength import ArcLength
from ..core.bezier import BezierPath
from ..core.errors import PathError
from ..core.messages import Message
from ..core.nurbs import blender_nurbs
from ..core.path import Path


@dataclasses.dataclass
class PathSource:
    """A path read from a curve object, in world space, with its arc-length table.

    Attributes
    ----------
    name : str
        The curve object's name.
    spline : int
        Index of the spline followed.
    path : Path
    arclength : ArcLength
    messages : list of Message
        Choices made on the user's behalf (which spline), things ignored.
    """

    name: str
    spline: int
    path: Path
    arclength: ArcLength
    messages: list[Message]


def as_array(value: object) -> NDArray[np.float64]:
    """A mathutils Matrix or Vector as a float64 array.

    Blender stores single precision; on 5.0 ``np.array(matrix)`` is float32, and
    products of float32 arrays would lose the precision the core computes in.
    """
    return np.array(value, dtype=np.float64)


def _points(collection: bpy.types.bpy_prop_collection, attr: str, width: int) -> NDArray[np.float64]:
    out = np.empty(len(collection) * width, dtype=np.float64)
    collection.foreach_get(attr, out)
    return out.reshape(-1, width)


def _article(word: str) -> str:
    return "an" if word[:1] in "aeiou" else "a"


def read_path(obj: bpy.types.Object, spline: int | None = None) -> PathSource:
    """The path of a curve object, in world space (the object's transform applied).

    Parameters
    ----------
    obj : bpy.types.Object
        A curve object with Bézier, Poly or NURBS splines (NURBS exactly as Blender
        draws them: its knot vector, weights, order, cyclic/endpoint/Bézier options).
    spline : int, optional
        Which spline to follow; by default the first (a message says so when the
        curve has more than one).

    Raises
    ------
    PathError
        Not a curve; no splines; no such spline; a spline of fewer than two points,
        of zero length, or a NURBS spline Blender would not draw.
    """
    name = obj.name
    if obj.type != "CURVE":
        raise PathError(
            f"The path {name!r} is {_article(obj.type.lower())} {obj.type.lower()} object, not a curve; "
            "choose a curve object.",
            "path",
        )
    splines = obj.data.splines
    if len(splines) == 0:
        raise PathError(f"The curve {name!r} is empty (it has no splines).", "path")
    messages: list[Message] = []
    if spline is None:
        index = 0
        if len(splines) > 1:
            messages.append(Message.info(
                f"The curve {name!r} has {len(splines)} splines; following spline 0 "
                "(set the spline index to follow another)."
            ))
    else:
        index = int(spline)
        if not 0 <= index < len(splines):
            raise PathError(
                f"The curve {name!r} has {len(splines)} spline(s), numbered 0 to {len(splines) - 1}; "
                f"there is no spline {index}.",
                "spline",
            )
    sp = splines[index]
    where = f"Spline {index} of the curve {name!r}"
    if sp.type == "BEZIER":
        pts = sp.bezier_points
        if len(pts) < 2:
            raise PathError(f"{where} has {len(pts)} point(s); a path needs at least two.", "path")
        path = BezierPath.from_spline(
            _points(pts, "co", 3), _points(pts, "handle_left", 3), _points(pts, "handle_right", 3),
            cyclic=sp.use_cyclic_u,
        )
    elif sp.type == "POLY":
        pts = sp.points
        if len(pts) < 2:
            raise PathError(f"{where} has {len(pts)} point(s); a path needs at least two.", "path")
        path = BezierPath.from_polyline(_points(pts, "co", 4)[:, :3], cyclic=sp.use_cyclic_u)
    elif sp.type == "NURBS":
        co = _points(sp.points, "co", 4)
        bad = np.flatnonzero(~(co[:, 3] > 0))
        if bad.size:
            raise PathError(
                f"{where}: point {int(bad[0])} has NURBS weight {co[bad[0], 3]:g}; weights must be positive.", "path"
            )
        try:
            path = blender_nurbs(co[:, :3], co[:, 3], sp.order_u, sp.use_cyclic_u, sp.use_endpoint_u, sp.use_bezier_u)
        except PathError as exc:
            raise PathError(f"{where}: {exc}", exc.parameter) from None
    else:
        raise PathError(f"{where} is a {sp.type.title()} spline, which Pathglide cannot follow.", "path")
    try:
        path = path.transformed(as_array(obj.matrix_world))
        table = ArcLength(path)
    except PathError as exc:
        raise PathError(f"{where}: {exc}", exc.parameter) from None
    if obj.data.shape_keys is not None or len(obj.modifiers):
        messages.append(Message.warning(
            f"The curve {name!r} has shape keys or modifiers; Pathglide follows its control points as drawn "
            "in Edit Mode."
        ))
    if is_animated(obj):
        messages.append(Message.warning(
            f"The curve {name!r} moves during the animation; Pathglide follows it where it is on the "
            f"current frame ({bpy.context.scene.frame_current})."
        ))
    return PathSource(name, index, path, table, messages)


def ancestors(obj: bpy.types.Object) -> list[bpy.types.Object]:
    """The object's parent, grandparent, ... (nearest first)."""
    out: list[bpy.types.Object] = []
    o = obj.parent
    while o is not None and o not in out:
        out.append(o)
        o = o.parent
    return out


def has_plain_parent(obj: bpy.types.Object) -> bool:
    """True when ``matrix_world = parent.matrix_world @ matrix_parent_inverse @ basis``.

    That holds for an object parent, except a curve with Path Animation, which
    offsets its children along itself.
    """
    parent = obj.parent
    if parent is None:
        return True
    if obj.parent_type != "OBJECT":
        return False
    return not (parent.type == "CURVE" and parent.data.use_path)


def is_animated(obj: bpy.types.Object) -> bool:
    """Whether the object's world transform may change over time.

    Conservative: any animation data (action, drivers, NLA), constraint, or a parent
    that is animated or is not a plain object parent counts.
    """
    for o in [obj, *ancestors(obj)]:
        ad = o.animation_data
        if ad is not None and (ad.action is not None or len(ad.drivers) or len(ad.nla_tracks)):
            return True
        if len(o.constraints) or not has_plain_parent(o):
            return True
    return False


def world_matrices_over_frames(
    scene: bpy.types.Scene,
    objects: Sequence[bpy.types.Object],
    frames: Iterable[int],
    what: str = "world",
) -> dict[str, NDArray[np.float64]]:
    """World matrices of objects at each frame, shape (F, 4, 4) per object name.

    Steps the scene through the frames (one depsgraph evaluation per frame for all
    objects together) and restores the current frame afterwards.

    Parameters
    ----------
    what : {"world", "parent"}
        ``world``: each object's ``matrix_world``; ``parent``: the matrix of the
        object's parent space (:func:`parent_space`).
    """
    frames = list(frames)
    out = {o.name: np.empty((len(frames), 4, 4)) for o in objects}
    if not objects:
        return out
    original = (scene.frame_current, scene.frame_subframe)
    try:
        for i, f in enumerate(frames):
            scene.frame_set(int(f))
            for o in objects:
                out[o.name][i] = parent_space(o) if what == "parent" else as_array(o.matrix_world)
    finally:
        scene.frame_set(original[0], subframe=original[1])
    return out


def parent_space(obj: bpy.types.Object) -> NDArray[np.float64]:
    """The matrix that maps the object's local transform to world space, shape (4, 4).

    ``matrix_world = parent_space @ matrix_basis`` (before the object's own
    constraints).  For an object parent it is ``parent.matrix_world @
    matrix_parent_inverse``; for bone, vertex and other parent types, and a curve
    parent with Path Animation, it is recovered from the evaluated world matrix, which
    needs the object to have no constraints.

    Raises
    ------
    PathError
        Such a parent together with constraints on the object, or a zero scale.
    """
    if obj.parent is None:
        return np.eye(4)
    if has_plain_parent(obj):
        return as_array(obj.parent.matrix_world) @ as_array(obj.matrix_parent_inverse)
    if len(obj.constraints):
        kind = "curve (with Path Animation)" if obj.parent_type == "OBJECT" else obj.parent_type.lower()
        raise PathError(
            f"{obj.name!r} has a {kind} parent and constraints; Pathglide cannot tell its parent space "
            "apart from its constraints. Mute the constraints or parent it to a plain object.",
            "object",
        )
    basis = as_array(obj.matrix_basis)
    try:
        return as_array(obj.matrix_world) @ np.linalg.inv(basis)
    except np.linalg.LinAlgError:
        raise PathError(f"{obj.name!r} has a zero scale; its parent space is undefined.", "object") from None
