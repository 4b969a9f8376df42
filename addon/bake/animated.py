"""Placement: parent spaces, animated input objects and moving paths, sampled in one frame loop.

Part of the sample phase.  An object's keys are local to its parent space, a moving
look-at target or up object must be known at every baked frame, and so must a path
that moves (a rail on a moving ship: it is followed where it is at each frame) or
might change shape (refused when it does); all of them are read by stepping the
scene once per frame for all the plans that share a frame range
(:func:`~..scene.transforms.over_frames`), not once per object.  A still path, the
common case, adds nothing to the loop.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Mapping, Sequence

import bpy
import numpy as np
from numpy.typing import NDArray

from ...core.errors import InvalidParameterError, PathError, PathglideError
from ...core.orientation.space import non_rigid
from ..scene.arrays import as_array
from ..scene.bones import BoneSpace
from ..scene.deforming import ANIMATED_POINTS, shape_change
from ..scene.transforms import ancestors, has_plain_parent, is_animated, over_frames, parent_space
from .bone import bone_space, space_reads
from .plan import ObjectPlan

#: What a bake moves: an object, or one of its pose bones (``(object, "")`` for the object).
Key = tuple[bpy.types.Object, str]

#: A path whose evaluated geometry moves by more than this fraction of its size
#: (in its own space) during the bake changes shape.
SHAPE_TOLERANCE = 1e-6


@dataclasses.dataclass(frozen=True)
class Placement:
    """Where an object sits over its frames.

    Attributes
    ----------
    parent_space : ndarray, shape (4, 4) or (F, 4, 4)
        The matrix mapping its local transform to world space; one per frame when
        the parent moves (or is not a plain object parent).
    worlds : mapping of bpy.types.Object to ndarray, shape (F, 4, 4)
        World matrices of its look-at target and up object at each frame, for
        those that move and are not baked in the same run; the others are read as
        they are (:attr:`bpy.types.Object.matrix_world`) or from their bake.
    path_motion : ndarray, shape (F, 4, 4), or None
        The path's rigid motion at each frame from where it was read
        (``world_f @ source.matrix⁻¹``), for a path that moves; ``None`` for a
        still one.
    bone_space : BoneSpace or None
        For a bone: the armature's world matrices and the parent bone's pose at each
        frame (``parent_space`` is then unused).
    """

    parent_space: NDArray[np.float64]
    worlds: Mapping[bpy.types.Object, NDArray[np.float64]]
    path_motion: NDArray[np.float64] | None = None
    bone_space: BoneSpace | None = None


def place(plans: Sequence[ObjectPlan], scene: bpy.types.Scene) -> dict[Key, Placement]:
    """Placements of the plans that can be placed, by :attr:`.ObjectPlan.key`; the
    others' reports say why not.

    A parent, target, up object or path moved by an object baked in the same run would
    be sampled before that object moves: such plans fail with a message instead, as do
    plans whose path changes shape or moves other than rigidly, and bones whose
    armature or parent bone is baked in the same run.  A parent space that breaks at
    some frame fails every plan still placed.
    """
    in_batch = {p.obj for p in plans if p.bone is None}
    bones = {(p.obj, p.bone.name) for p in plans if p.bone is not None}
    static: dict[Key, NDArray[np.float64]] = {}
    for p in plans:
        try:
            _refuse_moved_by_batch(p, in_batch)
            _refuse_moved_by_bones(p, in_batch, bones)
            # Validates the parent space now, so one object's problem fails only it.
            static[p.key] = parent_space(p.obj) if p.bone is None else np.eye(4)
        except PathglideError as exc:
            p.target.fail(str(exc))
    placed = [p for p in plans if p.key in static]
    try:
        return _over_frames(placed, scene, in_batch, static)
    except PathglideError as exc:
        for p in placed:
            p.target.fail(str(exc))
        return {}


def _refuse_moved_by_bones(p: ObjectPlan, in_batch: set[bpy.types.Object], bones: set[tuple[bpy.types.Object, str]]) -> None:
    """Refuse a bone whose armature or parent bone is baked in the same run, and an
    object parented to a bone that is: it would be sampled before that one moves."""
    obj = p.obj
    if p.bone is not None:
        if obj in in_batch:
            raise InvalidParameterError(
                f"Its armature {obj.name!r} is baked in the same run; bake {obj.name!r} first, then its bone "
                f"{p.bone.name!r}.",
                "bone",
            )
        baked = [b for b in p.bone.parents if (obj, b) in bones]
        if baked:
            raise InvalidParameterError(
                f"Its parent bone {baked[0]!r} is baked in the same run, and the bone {p.bone.name!r} inherits its "
                f"motion; bake {baked[0]!r} first, then {p.bone.name!r}.",
                "bone",
            )
        return
    parent, bone = obj.parent, obj.parent_bone
    if parent is not None and obj.parent_type == "BONE" and parent.pose is not None and bone in parent.pose.bones:
        chain = [bone] + [b.name for b in parent.pose.bones[bone].parent_recursive]
        baked = [b for b in chain if (parent, b) in bones]
        if baked:
            raise InvalidParameterError(
                f"Its parent bone {baked[0]!r} of {parent.name!r} is baked in the same run; bake it first, then "
                f"{obj.name!r}.",
                "object",
            )


def _inputs_of(p: ObjectPlan) -> list[tuple[bpy.types.Object, str, str]]:
    """The plan's input objects, each with its role and parameter, for messages."""
    out = []
    for other, role, parameter in ((p.look_at_object, "look-at target", "look_at"), (p.up_object, "up object", "up")):
        if other is not None:
            out.append((other, role, parameter))
    return out


def _refuse_moved_by_batch(p: ObjectPlan, in_batch: set[bpy.types.Object]) -> None:
    """Refuse a plan whose parent, or an input object's parent, is baked in the same run."""
    obj = p.obj
    baked_ancestors = [a for a in ancestors(obj) if a in in_batch]
    if baked_ancestors:
        a = baked_ancestors[0].name
        raise InvalidParameterError(
            f"Its parent {a!r} is baked in the same run; bake {a!r} first, then {obj.name!r}.", "object"
        )
    path = p.path_obj
    if path is not None:
        movers = [o for o in (path, *ancestors(path)) if o in in_batch]
        if movers and movers[0] == obj:
            raise InvalidParameterError(
                f"Its path {path.name!r} is its own child, so baking {obj.name!r} would move the path it follows. "
                f"Unparent {path.name!r} (or parent {obj.name!r} to the path instead).",
                "path",
            )
        if movers:
            a = movers[0].name
            how = "is baked" if movers[0] == path else f"moves it ({path.name!r} is its child) and is baked"
            raise InvalidParameterError(
                f"Its path {path.name!r} would move under it: {a!r} {how} in the same run. Bake {a!r} first, "
                f"then {obj.name!r} along {path.name!r}.",
                "path",
            )
    for other, role, parameter in _inputs_of(p):
        if other not in in_batch:
            moved_by = [a for a in ancestors(other) if a in in_batch]
            if moved_by:
                raise InvalidParameterError(
                    f"Its {role} {other.name!r} is a child of {moved_by[0].name!r}, which is baked "
                    f"in the same run; bake {moved_by[0].name!r} first.",
                    parameter,
                )


def _over_frames(
    plans: Sequence[ObjectPlan],
    scene: bpy.types.Scene,
    in_batch: set[bpy.types.Object],
    static: Mapping[Key, NDArray[np.float64]],
) -> dict[Key, Placement]:
    """One frame loop per frame range for the moving parents, input objects and paths.

    Plans whose path changes shape, or moves in a way that cannot be followed, fail
    here with a message (their reports say why); the others are placed.
    """
    groups: dict[tuple[int, int], list[ObjectPlan]] = {}
    for p in plans:
        groups.setdefault(_range(p), []).append(p)
    out: dict[Key, Placement] = {}
    for (start, end), group in groups.items():
        reads: dict[tuple[str, str], Callable[[], NDArray[np.float64]]] = {}
        for p in group:
            for other, _, _ in _inputs_of(p):
                if other not in in_batch and is_animated(other):
                    reads[("world", other.name)] = _world_of(other)
            if p.bone is not None:
                reads.update(space_reads(p.obj, p.bone))
            elif p.obj.parent is not None and is_animated(p.obj.parent) or not has_plain_parent(p.obj):
                reads[("parent", p.obj.name)] = _parent_space_of(p.obj)
            path = p.path_obj
            if path is not None and p.source.moves:
                reads[("path", path.name)] = _world_of(path)
            if path is not None and p.source.deformers:
                # Animated points are read as they are now: measure from now, not from the first frame.
                reads.setdefault(("shape", path.name), shape_change(path, ANIMATED_POINTS in p.source.deformers))
        frames = range(start, end + 1)
        now = int(scene.frame_current)  # where the paths were read; the loop comes back to it
        read = over_frames(scene, frames, reads)
        paths: dict[str, NDArray[np.float64] | None | PathglideError] = {}  # one motion per path and range
        for p in group:
            try:
                out[p.key] = _placement(p, read, static[p.key], frames, now, paths)
            except PathglideError as exc:
                p.target.fail(str(exc))
    return out


def _world_of(obj: bpy.types.Object) -> Callable[[], NDArray[np.float64]]:
    return lambda: as_array(obj.matrix_world)


def _parent_space_of(obj: bpy.types.Object) -> Callable[[], NDArray[np.float64]]:
    return lambda: parent_space(obj)


def _placement(
    p: ObjectPlan,
    read: Mapping[tuple[str, str], NDArray[np.float64]],
    static: NDArray[np.float64],
    frames: range,
    now: int,
    paths: dict[str, NDArray[np.float64] | None | PathglideError],
) -> Placement:
    """One plan's placement from what the frame loop read; ``paths`` keeps each path's
    motion (or why it cannot be followed) for the other plans of the range."""
    moving = {o: read[("world", o.name)] for o, _, _ in _inputs_of(p) if ("world", o.name) in read}
    parent = read.get(("parent", p.obj.name), static)
    space = bone_space(p.obj, p.bone, read) if p.bone is not None else None
    path = p.path_obj
    if path is None:
        return Placement(parent, moving, bone_space=space)
    if path.name not in paths:
        try:
            shape = read.get(("shape", path.name))
            if shape is not None:
                _refuse_changing_shape(p, path, shape, frames, now)
            worlds = read.get(("path", path.name))
            paths[path.name] = None if worlds is None else path_motion(path, worlds, p.source.matrix, frames, now)
        except PathglideError as exc:
            paths[path.name] = exc
    motion = paths[path.name]
    if isinstance(motion, PathglideError):
        raise motion
    return Placement(parent, moving, motion, space)


def path_motion(
    path: bpy.types.Object, worlds: NDArray[np.float64], matrix: NDArray[np.float64] | None, frames: range, now: int
) -> NDArray[np.float64] | None:
    """The path's motion ``worlds[f] @ matrix⁻¹`` (F, 4, 4) from where it was read, or
    ``None`` when it stays there.

    Raises
    ------
    PathError
        The motion scales, stretches or mirrors the path (its length would change from
        frame to frame), or the path has a zero scale; the message names the frame.
    """
    if matrix is None or np.array_equal(worlds, np.broadcast_to(matrix, worlds.shape)):
        return None  # still: the path is where it was read at every frame (no change at all)
    try:
        within = worlds @ np.linalg.inv(worlds[0])
        start = worlds[0] @ np.linalg.inv(matrix)
    except np.linalg.LinAlgError:
        raise PathError(
            f"The path {path.name!r} moves during the bake and has a zero scale, so its motion cannot be told; "
            "give it a non-zero scale.",
            "path",
        ) from None
    keep = ("Pathglide follows a path that turns and moves (rotation and translation, as a rail on a moving ship), "
            "whose length stays the same. Keep the scale of the path and of its parents fixed over the bake "
            "(animate location and rotation only), or apply the scale.")
    found = non_rigid(within, "path_motion")
    if found is not None:
        i, what = found
        raise PathError(
            f"The path {path.name!r} moves during the bake, and at frame {frames[i]} its motion {what} compared "
            f"with frame {frames[0]}: {keep}",
            "path",
        )
    found = non_rigid(start[None], "path_motion")
    if found is not None:
        raise PathError(
            f"The path {path.name!r} is not the same size at frame {frames[0]}, where the bake starts, as it stands "
            f"now (frame {now}): from now to there its animation {found[1]}, so the length the bake was planned "
            f"with would be wrong. {keep} Or go to a frame of the bake first.",
            "path",
        )
    return worlds @ np.linalg.inv(matrix)


def _refuse_changing_shape(
    p: ObjectPlan, path: bpy.types.Object, shape: NDArray[np.float64], frames: range, now: int
) -> None:
    """Refuse a path whose evaluated geometry changes during the bake (``shape``: (F, 2) rows
    of distance and size from :func:`~..scene.deforming.shape_change`)."""
    distance, size = shape[:, 0], shape[:, 1]
    changed = ~(distance <= SHAPE_TOLERANCE * np.maximum(size, 1e-300) + 1e-12)
    if not changed.any():
        return
    i = int(np.flatnonzero(changed)[0])
    how = "has a different number of points" if not np.isfinite(distance[i]) else f"is up to {distance[i]:.3g} away"
    since = f"the current frame ({now})" if ANIMATED_POINTS in p.source.deformers else f"frame {frames[0]}"
    raise PathError(
        f"The path {path.name!r} changes shape during the bake: at frame {frames[i]} its evaluated curve {how} "
        f"from where it is at {since}, deformed by {' and '.join(p.source.deformers)}. Pathglide follows one "
        "shape of a path, its points as drawn, so a path that deforms cannot be followed exactly. Keep the shape "
        f"still over frames {frames[0]}-{frames[-1]} (or apply the deformation), or move the whole object "
        "instead (keys, constraints or a parent): a moving path is followed where it is at each frame.",
        "path",
    )


def _range(p: ObjectPlan) -> tuple[int, int]:
    return p.spec.frame_start, p.spec.frame_end
