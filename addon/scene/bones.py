"""Pose bones as followers: finding a bone, its rest data and flags, its channels' data
paths, what it inherits over frames, and what stops it from following.

The mathematics is in :mod:`...core.motion.bones`; this module only reads the scene.

Using this from the bake
------------------------
::

    pose_bone = find_pose_bone(rig, "Hand")          # InvalidParameterError, closest name
    check_followable(rig, pose_bone)                 # BoneError: constraints, IK, Rest Position
    rest = bone_rest(pose_bone)                      # core BoneRest
    space = sample_bone_space(scene, rig, pose_bone, frames)   # or in the bake's own loop:
    #   read = transforms.over_frames(scene, frames, {**space_reads(rig, pose_bone), ...})
    #   space = space_from(rig, pose_bone, read)
    motion = basis_from_world(rest, world, space.armature_world, space.parent_pose, space.scale)
    paths = bone_paths(pose_bone.name)               # paths.location, paths.rotation_quaternion ...

``world`` is the path's motion as world matrices, shape (F, 4, 4).  The armature object
and the parent bones may be animated (keys, constraints, drivers, parents): they are
sampled at every frame.  Baking a bone and its parent (or the armature) in the same run
needs the parent baked first, as for objects.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Mapping, Sequence
from typing import cast

import bpy
import numpy as np
from numpy.typing import ArrayLike, NDArray

from ...core.datapaths import bone_prefix
from ...core.errors import InvalidParameterError
from ...core.motion.bones import BoneError, BoneMotion, BoneRest, basis_from_world
from ...core.registry import did_you_mean
from .arrays import as_array
from .transforms import over_frames


@dataclasses.dataclass(frozen=True)
class BonePaths:
    """RNA paths of a pose bone's transform channels, on the armature object.

    ``pose.bones["NAME"].location`` and so on, with the name escaped as Blender does
    (``bpy.utils.escape_identifier``: quotes and backslashes).
    """

    bone: str
    location: str
    rotation_quaternion: str
    rotation_euler: str
    rotation_axis_angle: str
    scale: str

    def rotation(self, data_name: str) -> str:
        """The path of ``"rotation_quaternion"`` or ``"rotation_euler"`` (as
        :meth:`~...core.motion.bones.BoneMotion.rotation_channels` names them)."""
        if data_name not in ("rotation_quaternion", "rotation_euler", "rotation_axis_angle"):
            raise InvalidParameterError(f"`data_name` must be a rotation channel, got {data_name!r}.", "data_name")
        return str(getattr(self, data_name))


@dataclasses.dataclass(frozen=True)
class BoneSpace:
    """What a bone inherits at each frame.

    Attributes
    ----------
    armature_world : ndarray, shape (F, 4, 4)
        The armature object's ``matrix_world``.
    parent_pose : ndarray, shape (F, 4, 4), or None
        The parent bone's ``pose_bone.matrix`` (armature space, after its constraints);
        ``None`` for a root bone.
    scale : ndarray, shape (F, 3)
        The bone's own ``scale``.
    """

    armature_world: NDArray[np.float64]
    parent_pose: NDArray[np.float64] | None
    scale: NDArray[np.float64]


def bone_paths(name: str) -> BonePaths:
    """The data paths of the bone's location, rotation and scale channels."""
    prefix = bone_prefix(name)
    return BonePaths(
        name,
        f"{prefix}.location",
        f"{prefix}.rotation_quaternion",
        f"{prefix}.rotation_euler",
        f"{prefix}.rotation_axis_angle",
        f"{prefix}.scale",
    )


def find_pose_bone(obj: bpy.types.Object, name: str) -> bpy.types.PoseBone:
    """The pose bone called ``name`` of an armature object.

    Raises
    ------
    InvalidParameterError
        ``obj`` is not an armature, or has no such bone (the closest name suggested);
        the parameter is ``bone``.
    """
    if obj.type != "ARMATURE" or obj.pose is None:
        raise InvalidParameterError(
            f"{obj.name!r} is not an armature; it has no bone {name!r}. Give the armature object with the bone.", "bone"
        )
    pose_bone = obj.pose.bones.get(name)
    if pose_bone is None:
        names = [b.name for b in obj.pose.bones]
        raise InvalidParameterError(f"{obj.name!r} has no bone called {name!r}{did_you_mean(name, names, 'bones')}.", "bone")
    return pose_bone


def parent_chain(pose_bone: bpy.types.PoseBone) -> list[bpy.types.PoseBone]:
    """The bone's parent, grandparent, ... up to its root (nearest first)."""
    out: list[bpy.types.PoseBone] = []
    parent = pose_bone.parent
    while parent is not None:
        out.append(parent)
        parent = parent.parent
    return out


def bone_rest(pose_bone: bpy.types.PoseBone) -> BoneRest:
    """The bone's rest matrix, its parent's and its inheritance flags, for the core."""
    bone = pose_bone.bone
    parent = bone.parent
    return BoneRest(
        name=pose_bone.name,
        matrix_local=as_array(bone.matrix_local),
        parent_matrix_local=as_array(parent.matrix_local) if parent is not None else None,
        use_connect=bool(bone.use_connect),
        use_inherit_rotation=bool(bone.use_inherit_rotation),
        inherit_scale=str(bone.inherit_scale),
        use_local_location=bool(bone.use_local_location),
    )


def _active(constraint: bpy.types.Constraint) -> bool:
    return not constraint.mute and constraint.influence > 0.0


def _ik_chain(owner: bpy.types.PoseBone, constraint: bpy.types.Constraint) -> list[bpy.types.PoseBone]:
    """The bones an IK or Spline IK constraint on ``owner`` moves (as Blender finds its root)."""
    if constraint.type == "IK":
        ik = constraint  # KinematicConstraint
        first = owner if getattr(ik, "use_tail", True) else owner.parent
        count = int(getattr(ik, "chain_count", 0))
    else:  # SPLINE_IK
        first = owner
        count = int(getattr(constraint, "chain_count", 1))
    chain: list[bpy.types.PoseBone] = []
    b = first
    while b is not None and (count == 0 or len(chain) < count):
        chain.append(b)
        b = b.parent
    return chain


def check_followable(obj: bpy.types.Object, pose_bone: bpy.types.PoseBone) -> None:
    """Refuse a bone whose pose its channels do not decide.

    Raises
    ------
    BoneError
        The armature shows its Rest Position (``pose_position``); the bone has active
        constraints (they would move it off the path); an IK or Spline IK chain moves
        it.  The parameter names the setting at fault.
    """
    data = obj.data
    if getattr(data, "pose_position", "POSE") != "POSE":
        raise BoneError(
            f"The armature {obj.name!r} shows its Rest Position, so its bones do not move. Switch it to Pose Position "
            "(Armature properties › Skeleton) before baking the bone.",
            "pose_position",
        )
    own = [c.name for c in pose_bone.constraints if _active(c)]
    if own:
        raise BoneError(
            f"Bone {pose_bone.name!r} of {obj.name!r} has constraints ({', '.join(repr(n) for n in own)}) that would move it off the path. "
            "Mute them (or set their influence to 0) before baking the bone.",
            "constraints",
        )
    for other in cast(bpy.types.Pose, obj.pose).bones:
        for c in other.constraints:
            if c.type in ("IK", "SPLINE_IK") and _active(c) and pose_bone in _ik_chain(other, c):
                raise BoneError(
                    f"Bone {pose_bone.name!r} of {obj.name!r} is in the {c.type.replace('_', ' ')} chain of "
                    f"{other.name!r} ({c.name!r}), which decides its pose. Mute that constraint or shorten its chain "
                    "before baking the bone.",
                    "constraints",
                )


#: What :func:`.transforms.over_frames` is given to read at each frame.
Read = Callable[[], NDArray[np.float64]]


def _pose_key(obj: bpy.types.Object, bone: str) -> tuple[str, str]:
    return ("bone", f"{obj.name}\x00{bone}")


def space_reads(obj: bpy.types.Object, pose_bone: bpy.types.PoseBone) -> dict[tuple[str, str], Read]:
    """What a frame loop reads for a bone: the armature's world matrix and the parent's
    pose (keys shared with other reads of the same bake, so each is read once a frame)."""
    reads: dict[tuple[str, str], Read] = {("world", obj.name): lambda: as_array(obj.matrix_world)}
    parent = pose_bone.parent
    if parent is not None:
        reads[_pose_key(obj, parent.name)] = lambda: as_array(parent.matrix)
    return reads


def space_from(
    obj: bpy.types.Object, pose_bone: bpy.types.PoseBone, read: Mapping[tuple[str, str], NDArray[np.float64]]
) -> BoneSpace:
    """The bone's space over the frames from what the loop read (see :func:`space_reads`).

    The bone's own scale is kept as it is now (a bake does not key it).
    """
    parent = pose_bone.parent
    return BoneSpace(
        read[("world", obj.name)],
        read[_pose_key(obj, parent.name)] if parent is not None else None,
        as_array(pose_bone.scale),
    )


def sample_bone_space(
    scene: bpy.types.Scene, obj: bpy.types.Object, pose_bone: bpy.types.PoseBone, frames: Sequence[float]
) -> BoneSpace:
    """What the bone inherits at each frame, in one loop over the frames (the current
    frame is restored), as the bake reads it."""
    return space_from(obj, pose_bone, over_frames(scene, frames, space_reads(obj, pose_bone)))


def follow_world(
    scene: bpy.types.Scene, obj: bpy.types.Object, bone: str, world: ArrayLike, frames: Sequence[float]
) -> BoneMotion:
    """The channels that make bone ``bone`` of ``obj`` move with world matrices ``world``.

    The whole sequence above in one call: find, check, read the rest, sample, solve.

    Parameters
    ----------
    world : array_like, shape (F, 4, 4)
        Desired world matrices at ``frames`` (translation and the nearest rotation used).
    frames : sequence of float, length F

    Raises
    ------
    InvalidParameterError, BoneError
        As :func:`find_pose_bone`, :func:`check_followable` and
        :func:`~...core.motion.bones.basis_from_world`.
    """
    pose_bone = find_pose_bone(obj, bone)
    check_followable(obj, pose_bone)
    rest = bone_rest(pose_bone)
    space = sample_bone_space(scene, obj, pose_bone, frames)
    return basis_from_world(rest, world, space.armature_world, space.parent_pose, space.scale)
