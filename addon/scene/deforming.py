"""Paths whose shape may change over time, and how much it changes from frame to frame.

Pathglide follows a path's own points (a curve's control points as drawn, a mesh's
vertices, a Curves object's points).  Shape keys, modifiers (hooks, geometry nodes,
a lattice) and animated points can make the curve Blender shows change from frame to
frame; such a path has no one shape to follow.  :func:`deformers` says what could
change it, :func:`shape_change` measures, frame by frame, how far its evaluated
geometry (in the object's own space, so that moving the whole object is not a
change of shape) is from where it was, for the bake's one frame loop
(:func:`~.transforms.over_frames`).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import cast

import bpy
import numpy as np
from numpy.typing import NDArray

#: How :func:`deformers` names keyed or driven point data (read as it is on the current frame).
ANIMATED_POINTS = "the animation of its points"


def deformers(obj: bpy.types.Object) -> list[str]:
    """What could change the shape of an object's path over time, as message text.

    Empty for a path that keeps its shape whatever the frame (no shape keys, no
    modifiers, no animation of its points); the common case costs three look-ups.
    """
    out: list[str] = []
    data = obj.data
    if getattr(data, "shape_keys", None) is not None:
        out.append("its shape keys")
    if len(obj.modifiers):
        out.append("its modifier" + ("s " if len(obj.modifiers) > 1 else " ")
                   + ", ".join(repr(m.name) for m in obj.modifiers))
    ad = getattr(data, "animation_data", None)
    if ad is not None and (ad.action is not None or len(ad.drivers) or len(ad.nla_tracks)):
        out.append(ANIMATED_POINTS)
    return out


def evaluated_points(obj: bpy.types.Object) -> NDArray[np.float64]:
    """The object's evaluated geometry in its own space, shape (n, 3).

    A curve or mesh is read through :meth:`bpy.types.Object.to_mesh` (the curve as
    Blender tessellates it, modifiers and shape keys applied); a Curves object by
    its evaluated points.
    """
    depsgraph = bpy.context.evaluated_depsgraph_get()
    evaluated = obj.evaluated_get(depsgraph)
    if obj.type == "CURVES":
        curves = cast(bpy.types.Curves, evaluated.data)
        attr = curves.attributes.get("position")
        out = np.empty(3 * (len(attr.data) if attr is not None else 0), dtype=np.float64)
        if attr is not None:
            attr.data.foreach_get("vector", out)
        return out.reshape(-1, 3)
    mesh = evaluated.to_mesh()
    try:
        out = np.empty(3 * len(mesh.vertices), dtype=np.float64)
        mesh.vertices.foreach_get("co", out)
    finally:
        evaluated.to_mesh_clear()
    return out.reshape(-1, 3)


def shape_change(obj: bpy.types.Object, from_now: bool = False) -> Callable[[], NDArray[np.float64]]:
    """A per-frame reader: how far the object's evaluated geometry is from its first reading.

    Parameters
    ----------
    from_now : bool
        Measure from the geometry at the current frame (read now); otherwise from the
        first frame the reader is called at.

    Returns
    -------
    callable
        Returns ``[distance, size]``: the largest distance of a point from where it
        was (scene units of the object's space; ``inf`` when the number of points
        changed) and the size of the first reading (its largest extent), shape (2,).
    """
    first: list[NDArray[np.float64]] = [evaluated_points(obj)] if from_now else []

    def read() -> NDArray[np.float64]:
        points = evaluated_points(obj)
        if not first:
            first.append(points)
        ref = first[0]
        size = float(np.ptp(ref, axis=0).max()) if len(ref) else 0.0
        if points.shape != ref.shape:
            return np.array([np.inf, size])
        return np.array([float(np.abs(points - ref).max(initial=0.0)), size])

    return read
