"""What an object's keys say: world positions at its location keys (for a fit),
world rotations at its rotation keys (for orientation keys)."""

from __future__ import annotations

import bpy
import numpy as np
from numpy.typing import NDArray

from ...core.errors import PathError
from ...core.rotations.matrices import quaternion_from_matrix
from .. import compat
from .transforms import world_matrices_over_frames


def key_frames(obj: bpy.types.Object, prefixes: tuple[str, ...]) -> set[float]:
    """Frames of the object's keys on channels whose data path starts with a prefix."""
    ad = obj.animation_data
    frames: set[float] = set()
    if ad is not None and ad.action is not None:
        for fc in compat.object_fcurves(obj):
            if fc.data_path.startswith(prefixes):
                co = np.empty(2 * len(fc.keyframe_points))
                fc.keyframe_points.foreach_get("co", co)
                frames.update(co[0::2].tolist())
    return frames


def keyed_positions(scene: bpy.types.Scene, obj: bpy.types.Object) -> NDArray[np.float64]:
    """World positions of an animated object at its location keys, rows (t, x, y, z).

    Times are in seconds (frames divided by the scene's frame rate), ready for
    :func:`fitted_path`.

    Raises
    ------
    PathError
        The object has no location keys.
    """
    frames = key_frames(obj, ("location", "delta_location"))
    if len(frames) < 2:
        raise PathError(f"{obj.name!r} has no location keys to fit to (it needs at least two).", "fit_object")
    ordered = sorted(frames)
    whole = [int(round(f)) for f in ordered]
    worlds = world_matrices_over_frames(scene, [obj], whole)[obj.name]
    fps = scene.render.fps / scene.render.fps_base
    return np.column_stack([np.array(whole, dtype=np.float64) / fps, worlds[:, :3, 3]])


def keyed_rotations(scene: bpy.types.Scene, obj: bpy.types.Object) -> tuple[tuple[float, ...], ...]:
    """World rotations of an object at its rotation keys, rows (frame, w, x, y, z).

    Every frame with a key on any rotation channel (quaternion, Euler, axis-angle,
    or their deltas) counts; the rotation is the object's evaluated world rotation
    there, so parents and constraints are included.  Scale is divided out.

    Raises
    ------
    PathError
        The object has no rotation keys.
    """
    frames = {int(round(f)) for f in key_frames(obj, ("rotation_", "delta_rotation_"))}
    if not frames:
        raise PathError(
            f"{obj.name!r} has no rotation keys to take orientation keys from; key its rotation at a few frames.",
            "orientation_keys_object",
        )
    whole = sorted(frames)
    worlds = world_matrices_over_frames(scene, [obj], whole)[obj.name][:, :3, :3]
    norms = np.linalg.norm(worlds, axis=1)
    if not (norms > 1e-12).all():
        raise PathError(f"{obj.name!r} is scaled to zero at a rotation key; it has no orientation.", "orientation_keys_object")
    rot = worlds / norms[:, None, :]
    # Closest rotation (a sheared or mirrored parent leaves a non-orthogonal matrix).
    u, _, vt = np.linalg.svd(rot)
    d = np.sign(np.linalg.det(u @ vt))
    u[:, :, 2] *= d[:, None]
    q = quaternion_from_matrix(u @ vt)
    return tuple((float(f), *map(float, row)) for f, row in zip(whole, q))
