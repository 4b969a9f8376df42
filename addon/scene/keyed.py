"""World matrices of an object moved by its own keys alone, without evaluating the scene.

Stepping the scene through frames evaluates everything in it: with hundreds of animated
objects that costs milliseconds a frame for the one object asked about.  When nothing
but the object's own F-Curves moves it -- no constraints, drivers, NLA strips or delta
transforms, and a parent (if any) that stands still -- its world matrix at a frame is
the parent's matrix, the parent inverse and the channels the curves give there, which
Blender's ``FCurve.evaluate`` computes exactly as a frame change would.
"""

from __future__ import annotations

import bpy
import numpy as np
from numpy.typing import NDArray

from ...core.rotations.matrices import matrix_from_euler, matrix_from_quaternion
from .. import compat
from .arrays import as_array
from .transforms import has_plain_parent, is_animated

#: The rotation channel of each rotation mode, and its width.
_ROTATION = {"QUATERNION": ("rotation_quaternion", 4), "AXIS_ANGLE": ("rotation_axis_angle", 4)}


def keyed_world_matrices(obj: bpy.types.Object, frames: NDArray[np.float64]) -> NDArray[np.float64] | None:
    """The object's world matrices at ``frames`` from its F-Curves, shape (F, 4, 4).

    Returns
    -------
    ndarray or None
        ``None`` when anything else may move the object (a constraint, a driver, NLA
        strips, delta transforms, a muted transform curve, a parent that is animated or
        not a plain object parent): then only stepping the scene tells.
    """
    ad = obj.animation_data
    if len(obj.constraints) or (ad is not None and (len(ad.drivers) or len(ad.nla_tracks))):
        return None
    if obj.parent is not None and (not has_plain_parent(obj) or is_animated(obj.parent)):
        return None
    deltas = np.concatenate([as_array(obj.delta_location), as_array(obj.delta_scale) - 1.0,
                             as_array(obj.delta_rotation_euler), as_array(obj.delta_rotation_quaternion) - (1, 0, 0, 0)])
    if np.any(deltas):
        return None
    curves = {(fc.data_path, fc.array_index): fc for fc in compat.object_fcurves(obj)}
    mode = obj.rotation_mode
    rotation_path, width = _ROTATION.get(mode, ("rotation_euler", 3))
    wanted = [("location", 3), (rotation_path, width), ("scale", 3)]
    if any(curves[(p, i)].mute for p, n in wanted for i in range(n) if (p, i) in curves):
        return None
    t = np.asarray(frames, dtype=np.float64)

    def channel(path: str, count: int) -> NDArray[np.float64]:
        static = getattr(obj, path)
        out = np.empty((len(t), count))
        for i in range(count):
            fc = curves.get((path, i))
            out[:, i] = [fc.evaluate(float(f)) for f in t] if fc is not None else float(static[i])
        return out

    location, rotation, scale = (channel(p, n) for p, n in wanted)
    if mode == "QUATERNION":
        if not np.all(np.abs(rotation).sum(axis=1) > 0):
            return None  # a zero quaternion: what Blender makes of it, only it knows
        turn = matrix_from_quaternion(rotation)
    elif mode == "AXIS_ANGLE":
        turn = _axis_angle(rotation)
    else:
        turn = matrix_from_euler(rotation, mode)
    basis = np.tile(np.eye(4), (len(t), 1, 1))
    basis[:, :3, :3] = turn * scale[:, None, :]
    basis[:, :3, 3] = location
    if obj.parent is None:
        return basis
    return as_array(obj.parent.matrix_world) @ as_array(obj.matrix_parent_inverse) @ basis


def _axis_angle(rotation: NDArray[np.float64]) -> NDArray[np.float64]:
    """Rotation matrices of (angle, x, y, z) rows, Blender's axis-angle order (F, 3, 3)."""
    angle, axis = rotation[:, 0], rotation[:, 1:]
    length = np.linalg.norm(axis, axis=1)
    unit = np.divide(axis, length[:, None], out=np.zeros_like(axis), where=length[:, None] > 0)
    unit[length == 0] = (0.0, 1.0, 0.0)  # Blender's default axis: a zero axis turns about nothing
    angle = np.where(length > 0, angle, 0.0)
    half = angle / 2
    return matrix_from_quaternion(np.column_stack([np.cos(half), unit * np.sin(half)[:, None]]))
