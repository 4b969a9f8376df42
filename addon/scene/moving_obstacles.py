"""Moving obstacles: which obstacles move, and their enclosing spheres sampled over frames.

An obstacle may move by its keys, constraints, drivers or parents (its world matrix), or
by deforming: shape keys, an armature or other modifiers, animated points (its evaluated
geometry).  The candidates (:func:`~.transforms.is_animated`, :func:`~.deforming.deformers`)
are sampled in one frame loop (:func:`~.transforms.over_frames`, which restores the current
frame), at whole frames and sub-frames; one whose matrix or evaluated geometry differs at
some sample from the FIRST sample moves (the first sampled frame is the reference, so the
split does not depend on the current frame; still obstacles are read there too).

A rigid mover's shape is the smallest sphere around its mesh (as read on the first sampled
frame), carried along: the centre by each sampled matrix, the radius scaled by the largest
stretch of that matrix against the first one (1 for a rigid motion).  A deforming mover's
sphere is taken from its evaluated mesh at each sample: the centre per sample, the radius
the largest over the samples (conservative: the core's moving ball has one radius).
"""

from __future__ import annotations

from collections.abc import Callable

import bpy
import numpy as np
from numpy.typing import NDArray

from ...core.avoidance.enclosing import enclosing_sphere
from ...core.avoidance.moving import MovingObstacle
from .arrays import as_array
from .deforming import deformers, evaluated_points
from .obstacles import SceneObstacle
from .transforms import is_animated, over_frames

Array = NDArray[np.float64]

#: A matrix (or a point) that differs from the first sample's by less than this (relative to its size) is still.
STILL = 1e-9


def sample_frames(start: int, end: int, substeps: int) -> Array:
    """Frames from ``start`` to ``end`` with ``substeps`` samples a frame, shape ((end - start) * substeps + 1,)."""
    return start + np.arange((end - start) * substeps + 1) / substeps


def _geometry_reader(obj: bpy.types.Object, spheres: bool) -> Callable[[], Array]:
    """Per sample: ``[change, cx, cy, cz, r]`` -- how far the evaluated points (object space)
    are from their first reading (``inf`` when their number changed), relative to the first
    reading's size, and (``spheres``) the enclosing sphere of the evaluated points in world
    space (else zeros), shape (5,)."""
    first: list[Array] = []

    def read() -> Array:
        points = evaluated_points(obj)
        if not first:
            first.append(points)
        ref = first[0]
        size = float(np.abs(ref).max(initial=0.0)) + 1.0
        change = (np.inf if points.shape != ref.shape
                  else float(np.abs(points - ref).max(initial=0.0)) / size)
        sphere = np.zeros(4)
        if spheres and len(points):
            mw = as_array(obj.matrix_world)
            centre, radius = enclosing_sphere(points @ mw[:3, :3].T + mw[:3, 3], obj.name)
            sphere = np.append(centre, radius)
        return np.concatenate([[change], sphere])

    return read


def _matrix_reader(obj: bpy.types.Object) -> Callable[[], Array]:
    return lambda: as_array(obj.matrix_world)


def sample_obstacles(scene: bpy.types.Scene, objects: list[bpy.types.Object], frames: Array,
                     spheres: bool = True) -> dict[str, tuple[Array, Array | None]]:
    """The objects among ``objects`` that move over ``frames`` (by their world matrix or by
    deforming), by name: their world matrices (F, 4, 4) and, for one that deforms, its
    evaluated enclosing sphere per sample (F, 4: centre, radius; zeros unless ``spheres``),
    else None.  Still ones are left out.  One frame loop; the current frame is restored."""
    animated = [o for o in objects if is_animated(o)]
    deforming = [o for o in objects if deformers(o)]
    if not animated and not deforming:
        return {}
    reads: dict[tuple[str, str], Callable[[], Array]] = {}
    for o in {o.name: o for o in animated + deforming}.values():
        reads[("matrix", o.name)] = _matrix_reader(o)
    for o in deforming:
        reads[("geometry", o.name)] = _geometry_reader(o, spheres)
    sampled = over_frames(scene, [float(f) for f in frames], reads)
    moving: dict[str, tuple[Array, Array | None]] = {}
    for (kind, name), values in sampled.items():
        if kind != "matrix":
            continue
        size = float(np.abs(values[0]).max()) + 1.0
        moved = float(np.abs(values - values[0]).max()) > STILL * size
        geometry = sampled.get(("geometry", name))
        deformed = geometry is not None and float(geometry[:, 0].max()) > STILL
        if moved or deformed:
            moving[name] = (values, geometry[:, 1:] if deformed and geometry is not None else None)
    return moving


def moving_matrices(scene: bpy.types.Scene, objects: list[bpy.types.Object],
                    frames: Array) -> dict[str, Array]:
    """World matrices (F, 4, 4) of the objects among ``objects`` that move (or deform) over
    ``frames``, by name (see :func:`sample_obstacles`)."""
    return {name: mats for name, (mats, _) in sample_obstacles(scene, objects, frames, spheres=False).items()}


def as_moving(obstacle: SceneObstacle, first: Array, matrices: Array, frames: Array,
              spheres: Array | None = None) -> MovingObstacle:
    """The obstacle's enclosing sphere over ``frames``.

    Parameters
    ----------
    obstacle : SceneObstacle
        As read on the first sampled frame: its world vertices (n, 3).
    first : ndarray, shape (4, 4)
        Its world matrix then (the one its vertices were read with).
    matrices : ndarray, shape (F, 4, 4)
        Its world matrix at each of ``frames`` (F,).
    spheres : ndarray, shape (F, 4), optional
        For a deforming obstacle, its evaluated enclosing sphere (centre, radius) at each
        sample: the centres are used as they are, the radius is the largest.
    """
    if spheres is not None:
        return MovingObstacle(frames, spheres[:, :3], float(spheres[:, 3].max()), obstacle.name)
    centre, radius = enclosing_sphere(obstacle.vertices, obstacle.name)
    inverse = np.linalg.inv(first)
    local = inverse[:3, :3] @ centre + inverse[:3, 3]
    centres = np.einsum("fij,j->fi", matrices[:, :3, :3], local) + matrices[:, :3, 3]
    # The largest stretch of each sample against the first bounds how the sphere grows.
    stretch = np.linalg.norm(matrices[:, :3, :3] @ inverse[:3, :3], ord=2, axis=(1, 2))
    return MovingObstacle(frames, centres, radius * float(max(1.0, stretch.max())), obstacle.name)


def split_moving(obstacles: list[SceneObstacle], scene: bpy.types.Scene, frames: Array
                 ) -> tuple[list[SceneObstacle], list[MovingObstacle]]:
    """The obstacles that stay still over ``frames`` and the moving ones, sampled there
    (``obstacles`` as read on the first of ``frames``)."""
    objects = [bpy.data.objects[o.name] for o in obstacles]
    sampled = sample_obstacles(scene, objects, frames)
    still = [o for o in obstacles if o.name not in sampled]
    moving = [as_moving(o, sampled[o.name][0][0], sampled[o.name][0], frames, sampled[o.name][1])
              for o in obstacles if o.name in sampled]
    return still, moving


__all__ = ["as_moving", "moving_matrices", "sample_frames", "sample_obstacles", "split_moving"]
