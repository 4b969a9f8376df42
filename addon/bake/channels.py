"""Channels: a sampled world motion as the object's own location and rotation keys.

Part of the sample phase.  Keys are local: the world motion is taken into the
object's parent space and its static delta transforms are compensated
(:func:`~...core.motion.local.world_to_local`), then written as location and
quaternion or continuous Euler channels.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Literal, cast

import bpy
import numpy as np
from numpy.typing import NDArray

from ...core.errors import InvalidParameterError
from ...core.messages import Message
from ...core.motion.local import world_to_local
from ...core.motion.sampling import Motion
from ...core.rotations.matrices import (
    EULER_ORDERS,
    euler_continuous,
    euler_from_matrix,
    hemisphere_continuous,
    matrix_from_euler,
    matrix_from_quaternion,
    quaternion_from_matrix,
)
from ..scene.arrays import as_array
from ..settings.properties import settings_of
from .keyframes import Channel

_FLOAT32_MAX = float(np.finfo(np.float32).max)

#: The rotation modes a bake sets (``Object.rotation_mode``).
RotationMode = Literal["QUATERNION", "XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX"]


def rotation_mode(obj: bpy.types.Object, quaternion: bool) -> RotationMode:
    """The rotation mode the bake sets: ``"QUATERNION"`` or the user's Euler order."""
    if quaternion:
        return "QUATERNION"
    rec = settings_of(obj).record
    # A quaternion bake changed the mode; the user's Euler order is in the record.
    mode = rec.previous_rotation_mode if rec.previous_rotation_mode and obj.rotation_mode == "QUATERNION" else obj.rotation_mode
    return cast(RotationMode, mode) if mode in EULER_ORDERS else "XYZ"


def to_channels(
    obj: bpy.types.Object, motion: Motion, parent_space: NDArray[np.float64], mode: str
) -> tuple[tuple[Channel, ...], list[Message]]:
    """World motion to the object's location and rotation channels.

    Parameters
    ----------
    motion : Motion
        World positions ``(F, 3)`` and rotations ``(F, 3, 3)``.
    parent_space : ndarray, shape (4, 4) or (F, 4, 4)
    mode : str
        ``"QUATERNION"`` or an Euler order (``"XYZ"`` ...), see :func:`rotation_mode`.

    Returns
    -------
    channels : tuple of Channel
        ``location[0..2]`` then ``rotation_quaternion[0..3]`` or ``rotation_euler[0..2]``,
        each with F values (scene units, radians).
    messages : list of Message
        A warning when an unevenly scaled parent skews the rotation.

    The values are not checked yet: see :func:`check_storable`.
    """
    quaternion = mode == "QUATERNION"
    local = world_to_local(
        motion.positions, motion.rotations, parent_space, as_array(obj.delta_location), _delta_rotation(obj, mode)
    )
    messages = []
    if local.skewed:
        messages.append(Message.warning(
            f"The parent of {obj.name!r} is scaled unevenly; its baked orientation is the closest rotation "
            "and may look skewed."
        ))
    if quaternion:
        # Unchanged by parent and deltas: reuse the core's continuous quaternions.
        quat = motion.quaternions if local.rotations is motion.rotations else (
            hemisphere_continuous(quaternion_from_matrix(local.rotations))
        )
        rot_channels = [Channel("rotation_quaternion", i, quat[:, i]) for i in range(4)]
    else:
        eul = euler_continuous(euler_from_matrix(local.rotations, mode), mode)
        rot_channels = [Channel("rotation_euler", i, eul[:, i]) for i in range(3)]
    return tuple([Channel("location", i, local.locations[:, i]) for i in range(3)] + rot_channels), messages


def _delta_rotation(obj: bpy.types.Object, mode: str) -> NDArray[np.float64]:
    """The object's static delta rotation, ``(3, 3)``, as Blender applies it in ``mode``."""
    if mode == "QUATERNION":
        dq = as_array(obj.delta_rotation_quaternion)
        # Blender normalises quaternions before use; its normalize_qt turns a zero one
        # into (0, 1, 0, 0), a half turn about X (measured on 4.2, 4.5 and 5.0).
        return matrix_from_quaternion(dq if np.any(dq) else (0.0, 1.0, 0.0, 0.0))
    return matrix_from_euler(as_array(obj.delta_rotation_euler), mode)


def check_storable(obj: bpy.types.Object, channels: Sequence[Channel]) -> None:
    """Refuse values a key cannot hold.

    Raises
    ------
    InvalidParameterError
        A value that is not finite or beyond single precision, naming its channel.
    """
    for ch in channels:
        # Keys are float32: a finite float64 beyond its range would be stored as inf.
        if np.isfinite(ch.values).all() and np.abs(ch.values).max() < _FLOAT32_MAX:
            continue
        raise InvalidParameterError(
            f"The bake of {obj.name!r} produced a value on {ch.label} that a key cannot hold "
            "(non-finite or beyond single precision; is a parent scaled to almost zero?). Nothing was written.",
            "object",
        )
