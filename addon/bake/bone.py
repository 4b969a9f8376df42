"""Bones: a pose bone baked as a follower, from its plan to its channels and static values.

A bake with ``bone`` set moves one pose bone of an armature object instead of the
object.  The phases stay the same; this module holds what differs for a bone:

* plan: :func:`plan_bone` finds the bone (the closest name suggested), refuses what
  its channels do not decide (:func:`~..scene.bones.check_followable`) and reads its
  rest data;
* sample: the armature's world matrix and the parent bone's pose are read in the one
  frame loop of :mod:`.animated` (:func:`space_reads`, :func:`bone_space`); the core
  turns the world motion into the bone's own channels (:func:`bone_channels`);
* write and Clear Bake: the bone's rotation mode and static location and rotation
  before its first bake are kept in ``object.pathglide.record.bones``
  (:func:`remember_bone`) and put back with its last segment (:func:`restore_bone`).

A bone's keys go into the armature's action, in an F-Curve group named after the bone
(as Blender groups bone keys), and its segments carry its name, so segments of
different bones, and of the armature object itself, never touch each other.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping

import bpy
import numpy as np
from numpy.typing import NDArray

from ...core.messages import Message
from ...core.motion.bones import BoneError, BoneRest, basis_from_world, world_matrices
from ...core.motion.sampling import Motion
from ...core.rotations.matrices import EULER_ORDERS
from .. import compat
from ..scene import bones
from ..scene.bones import (
    BoneSpace,
    Read,
    bone_paths,
    bone_rest,
    check_followable,
    find_pose_bone,
    parent_chain,
)
from ..settings.properties import PATHGLIDE_PG_bone_static, settings_of
from .keyframes import Channel
from .statics import remember_static, restore_static


@dataclasses.dataclass(frozen=True)
class BonePlan:
    """The bone a plan moves.

    Attributes
    ----------
    name : str
        The pose bone's name.
    pose_bone : bpy.types.PoseBone
    rest : BoneRest
        Its rest matrix, its parent's and its inheritance flags (for the core).
    parents : tuple of str
        Its parent, grandparent, ... (nearest first): bones whose motion it inherits.
    """

    name: str
    pose_bone: bpy.types.PoseBone
    rest: BoneRest
    parents: tuple[str, ...]


def plan_bone(obj: bpy.types.Object, name: str) -> BonePlan:
    """Find and check the bone ``name`` of the armature ``obj``.

    Raises
    ------
    InvalidParameterError
        ``obj`` is not an armature, or has no such bone (the closest name suggested).
    BoneError
        The bone cannot follow: constraints or IK move it, the armature shows its rest
        position, or it uses Axis Angle rotation.
    """
    pose_bone = find_pose_bone(obj, name)
    check_followable(obj, pose_bone)
    if pose_bone.rotation_mode == "AXIS_ANGLE":
        raise BoneError(
            f"Bone {name!r} of {obj.name!r} uses Axis Angle rotation; Pathglide bakes quaternion or Euler rotation "
            "channels. Set the bone's rotation mode to Quaternion or an Euler order first.",
            "rotation_mode",
        )
    if pose_bone.bone.use_connect:
        raise BoneError(
            f"Bone {name!r} of {obj.name!r} is connected to its parent (use_connect): its head stays on the parent's "
            "tail, so it cannot follow a path. Turn off Connected in the bone's Relations, or bake its parent instead.",
            "use_connect",
        )
    return BonePlan(name, pose_bone, bone_rest(pose_bone), tuple(b.name for b in parent_chain(pose_bone)))


def space_reads(obj: bpy.types.Object, bone: BonePlan) -> dict[tuple[str, str], Read]:
    """What the frame loop reads for a bone (:func:`~..scene.bones.space_reads`)."""
    return bones.space_reads(obj, bone.pose_bone)


def bone_space(obj: bpy.types.Object, bone: BonePlan, read: Mapping[tuple[str, str], NDArray[np.float64]]) -> BoneSpace:
    """The bone's space over the frames from what the loop read (see :func:`space_reads`)."""
    return bones.space_from(obj, bone.pose_bone, read)


def rotation_mode(obj: bpy.types.Object, bone: BonePlan, quaternion: bool) -> str:
    """The rotation mode the bake sets on the bone: ``"QUATERNION"`` or its Euler order.

    A quaternion bake changed the mode before: the bone's Euler order is in the record.
    """
    if quaternion:
        return "QUATERNION"
    mode = bone.pose_bone.rotation_mode
    if mode == "QUATERNION":
        kept = _record(obj, bone.name)
        mode = kept.rotation_mode if kept is not None else "XYZ"
    return mode if mode in EULER_ORDERS else "XYZ"


def bone_channels(
    obj: bpy.types.Object, bone: BonePlan, motion: Motion, space: BoneSpace, mode: str
) -> tuple[tuple[Channel, ...], list[Message]]:
    """The bone's location and rotation channels that give it the world motion.

    Parameters
    ----------
    motion : Motion
        World positions ``(F, 3)`` and rotations ``(F, 3, 3)``.
    space : BoneSpace
        The armature's world matrices and the parent's pose, ``(F, 4, 4)`` each.
    mode : str
        ``"QUATERNION"`` or an Euler order.

    Returns
    -------
    channels : tuple of Channel
        ``pose.bones["NAME"].location[0..2]``, then ``rotation_quaternion[0..3]`` or
        ``rotation_euler[0..2]``, F values each (armature units, radians).
    messages : list of Message
        A warning when a sheared or unevenly scaled parent space skews the rotation.
    """
    result = basis_from_world(
        bone.rest, world_matrices(motion.positions, motion.rotations), space.armature_world, space.parent_pose,
        space.scale,
    )
    data_name, values = result.rotation_channels(mode)
    paths = bone_paths(bone.name)
    channels = [Channel(paths.location, i, result.locations[:, i]) for i in range(3)]
    channels += [Channel(paths.rotation(data_name), i, values[:, i]) for i in range(values.shape[1])]
    messages = []
    if result.skewed:
        messages.append(Message.warning(
            f"The space of bone {bone.name!r} of {obj.name!r} (the armature or a parent bone) is scaled unevenly; "
            "its baked orientation is the closest rotation and may look skewed."
        ))
    return tuple(channels), messages


def _record(obj: bpy.types.Object, name: str) -> PATHGLIDE_PG_bone_static | None:
    return next((b for b in settings_of(obj).record.bones if b.bone == name), None)


def remember_bone(obj: bpy.types.Object, bone: BonePlan) -> None:
    """Before the bone's first bake, keep what the bake changes besides keys (once)."""
    if _record(obj, bone.name) is not None:
        return
    kept = settings_of(obj).record.bones.add()
    kept.bone = bone.name
    remember_static(bone.pose_bone, kept)


def restore_bone(obj: bpy.types.Object, name: str) -> None:
    """After the bone's last segment went: its rotation mode and static location and
    rotation as before its first bake (components with curves left keep theirs)."""
    bones = settings_of(obj).record.bones
    index = next((i for i, b in enumerate(bones) if b.bone == name), None)
    pb = obj.pose.bones.get(name) if obj.pose is not None else None
    if index is None:
        return
    kept = bones[index]
    if pb is not None:
        paths = bone_paths(name)
        animated = {(fc.data_path, fc.array_index) for fc in compat.object_fcurves(obj)}
        restore_static(pb, kept, "", lambda prop: str(getattr(paths, prop)), animated)
    bones.remove(index)
