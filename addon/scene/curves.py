"""New curve objects: a Bézier spline from exact control points and handles, a Poly spline
through points.  Pathglide never edits a curve of the user's; it makes new ones."""

from __future__ import annotations

from typing import cast

import bpy
import numpy as np
from numpy.typing import NDArray

_HANDLE_TYPE = cast(bpy.types.EnumProperty, bpy.types.BezierSplinePoint.bl_rna.properties["handle_left_type"])
_FREE = _HANDLE_TYPE.enum_items["FREE"].value


def new_bezier_curve(name: str, points: NDArray, left: NDArray, right: NDArray, cyclic: bool, collection: bpy.types.Collection) -> bpy.types.Object:
    """A new curve object with one Bézier spline (free handles), in world space."""
    cu = bpy.data.curves.new(name, "CURVE")
    cu.dimensions = "3D"
    sp = cu.splines.new("BEZIER")
    sp.bezier_points.add(len(points) - 1)
    bp = sp.bezier_points
    kinds = np.full(len(points), _FREE, dtype=np.int32)
    bp.foreach_set("handle_left_type", kinds)
    bp.foreach_set("handle_right_type", kinds)
    bp.foreach_set("co", np.asarray(points, dtype=np.float32).ravel())
    bp.foreach_set("handle_left", np.asarray(left, dtype=np.float32).ravel())
    bp.foreach_set("handle_right", np.asarray(right, dtype=np.float32).ravel())
    sp.use_cyclic_u = cyclic
    obj = bpy.data.objects.new(name, cu)
    collection.objects.link(obj)
    return obj


def new_poly_curve(name: str, points: NDArray[np.float64], cyclic: bool, collection: bpy.types.Collection) -> bpy.types.Object:
    cu = bpy.data.curves.new(name, "CURVE")
    cu.dimensions = "3D"
    sp = cu.splines.new("POLY")
    sp.points.add(len(points) - 1)
    co = np.ones((len(points), 4), dtype=np.float32)
    co[:, :3] = points
    sp.points.foreach_set("co", co.ravel())
    sp.use_cyclic_u = cyclic
    obj = bpy.data.objects.new(name, cu)
    collection.objects.link(obj)
    return obj
