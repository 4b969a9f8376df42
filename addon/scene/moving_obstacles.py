"""Moving obstacles: which obstacles move, and their enclosing spheres sampled over frames.

An obstacle may move by its keys, constraints, drivers or parents; only its world matrix
is read (it is taken as rigid: its mesh as read now, carried by the matrix).  The
candidates (:func:`~.transforms.is_animated`) are sampled in one frame loop
(:func:`~.transforms.over_frames`, which restores the current frame), at whole frames and
sub-frames; one whose matrix differs from its current one at some sample moves.  Its
shape is the smallest sphere around its evaluated mesh, carried along: the centre by each
sampled matrix, the radius scaled by the largest stretch of that matrix against the
current one (1 for a rigid motion).
"""

from __future__ import annotations

import bpy
import numpy as np
from numpy.typing import NDArray

from ...core.avoidance.enclosing import enclosing_sphere
from ...core.avoidance.moving import MovingObstacle
from .arrays import as_array
from .obstacles import SceneObstacle
from .transforms import is_animated, over_frames

Array = NDArray[np.float64]

#: A matrix that differs from the current one by less than this (relative to its size) is still.
STILL = 1e-9


def sample_frames(start: int, end: int, substeps: int) -> Array:
    """Frames from ``start`` to ``end`` with ``substeps`` samples a frame, shape ((end - start) * substeps + 1,)."""
    return start + np.arange((end - start) * substeps + 1) / substeps


def moving_matrices(scene: bpy.types.Scene, objects: list[bpy.types.Object],
                    frames: Array) -> dict[str, Array]:
    """World matrices (F, 4, 4) of the objects among ``objects`` that move over ``frames``,
    by name; still ones (not animated, or animated but never away from where they are now)
    are left out.  One frame loop; the current frame is restored."""
    candidates = [o for o in objects if is_animated(o)]
    if not candidates:
        return {}
    now = {o.name: as_array(o.matrix_world) for o in candidates}
    reads = {o.name: (lambda o=o: as_array(o.matrix_world)) for o in candidates}
    sampled = over_frames(scene, [float(f) for f in frames], reads)
    moving: dict[str, Array] = {}
    for name, mats in sampled.items():
        size = float(np.abs(now[name]).max()) + 1.0
        if float(np.abs(mats - now[name]).max()) > STILL * size:
            moving[name] = mats
    return moving


def as_moving(obstacle: SceneObstacle, now: Array, matrices: Array, frames: Array) -> MovingObstacle:
    """The obstacle's enclosing sphere carried by its sampled world matrices.

    Parameters
    ----------
    obstacle : SceneObstacle
        As read now: its world vertices (n, 3).
    now : ndarray, shape (4, 4)
        Its world matrix now (the one its vertices were read with).
    matrices : ndarray, shape (F, 4, 4)
        Its world matrix at each of ``frames`` (F,).
    """
    centre, radius = enclosing_sphere(obstacle.vertices, obstacle.name)
    inverse = np.linalg.inv(now)
    local = inverse[:3, :3] @ centre + inverse[:3, 3]
    centres = np.einsum("fij,j->fi", matrices[:, :3, :3], local) + matrices[:, :3, 3]
    # The largest stretch of each sample against now bounds how the sphere grows.
    stretch = np.linalg.norm(matrices[:, :3, :3] @ inverse[:3, :3], ord=2, axis=(1, 2))
    return MovingObstacle(frames, centres, radius * float(max(1.0, stretch.max())), obstacle.name)


def split_moving(obstacles: list[SceneObstacle], scene: bpy.types.Scene, frames: Array
                 ) -> tuple[list[SceneObstacle], list[MovingObstacle]]:
    """The obstacles that stay still over ``frames`` and the moving ones, sampled there."""
    objects = [bpy.data.objects[o.name] for o in obstacles]
    now = {o.name: as_array(o.matrix_world) for o in objects}
    mats = moving_matrices(scene, objects, frames)
    still = [o for o in obstacles if o.name not in mats]
    moving = [as_moving(o, now[o.name], mats[o.name], frames) for o in obstacles if o.name in mats]
    return still, moving


__all__ = ["as_moving", "moving_matrices", "sample_frames", "split_moving"]
