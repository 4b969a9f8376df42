"""New curve objects: Bézier splines from exact control points and handles, Poly splines
through points, one or several in a curve.  Pathglide never edits a curve of the user's;
it makes new ones."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, cast

import bpy
import numpy as np
from mathutils import Matrix
from numpy.typing import NDArray

from ...core.errors import InvalidParameterError

_HANDLE_TYPE = cast(bpy.types.EnumProperty, bpy.types.BezierSplinePoint.bl_rna.properties["handle_left_type"])
_FREE = _HANDLE_TYPE.enum_items["FREE"].value


#: One spline of a new curve: ("bezier", points, left handles, right handles, cyclic) or
#: ("poly", points, cyclic); arrays of shape (n, 3), world space.
Spline = tuple[Any, ...]


def new_curve(name: str, splines: Sequence[Spline], collection: bpy.types.Collection) -> bpy.types.Object:
    """A new curve object with one spline per entry of ``splines`` (see :data:`Spline`)."""
    cu = bpy.data.curves.new(name, "CURVE")
    cu.dimensions = "3D"
    for spline in splines:
        if spline[0] == "bezier":
            _add_bezier(cu, *spline[1:])
        else:
            _add_poly(cu, *spline[1:])
    obj = bpy.data.objects.new(name, cu)
    collection.objects.link(obj)
    return obj


def refill_curve(obj: bpy.types.Object, splines: Sequence[Spline]) -> bpy.types.Object:
    """Replace the splines of a curve object Pathglide made (a re-bake's fitted path)."""
    cu = cast(bpy.types.Curve, obj.data)
    cu.splines.clear()
    for spline in splines:
        if spline[0] == "bezier":
            _add_bezier(cu, *spline[1:])
        else:
            _add_poly(cu, *spline[1:])
    return obj


def new_bezier_curve(name: str, points: NDArray, left: NDArray, right: NDArray, cyclic: bool, collection: bpy.types.Collection) -> bpy.types.Object:
    """A new curve object with one Bézier spline (free handles), in world space."""
    return new_curve(name, [("bezier", points, left, right, cyclic)], collection)


def new_poly_curve(name: str, points: NDArray[np.float64], cyclic: bool, collection: bpy.types.Collection) -> bpy.types.Object:
    """A new curve object with one Poly spline through points, in world space."""
    return new_curve(name, [("poly", points, cyclic)], collection)


def _add_bezier(cu: bpy.types.Curve, points: NDArray, left: NDArray, right: NDArray, cyclic: bool) -> None:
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


def _add_poly(cu: bpy.types.Curve, points: NDArray[np.float64], cyclic: bool) -> None:
    sp = cu.splines.new("POLY")
    sp.points.add(len(points) - 1)
    co = np.ones((len(points), 4), dtype=np.float32)
    co[:, :3] = points
    sp.points.foreach_set("co", co.ravel())
    sp.use_cyclic_u = cyclic


#: Blender's longest object name, in bytes of UTF-8.
MAX_NAME_BYTES = 63


def _a(word: str) -> str:
    return ("an " if word[:1] in "aeiou" else "a ") + word


def curve_to_refill(name: str, tag: str, tool: str) -> bpy.types.Object | None:
    """The curve a tool made before under ``name`` (to refill), or None when the name is free.

    Parameters
    ----------
    tag : str
        The custom property the tool marks its curves with.
    tool : str
        The tool's name, for the message ("Path on Surface", "Avoid Obstacles").

    Raises
    ------
    InvalidParameterError
        The name is too long, or taken by something the tool did not make.
    """
    if len(name.encode("utf-8")) > MAX_NAME_BYTES:
        raise InvalidParameterError(
            f"`name` {name!r} is longer than Blender's {MAX_NAME_BYTES} bytes; choose a shorter one.", "name"
        )
    obj = bpy.data.objects.get(name)
    if obj is None:
        return None
    if obj.type != "CURVE":
        raise InvalidParameterError(
            f"The name {name!r} is taken by {_a(obj.type.lower())} object; choose another `name`. Nothing was changed.",
            "name",
        )
    if obj.library is not None or not obj.get(tag):
        raise InvalidParameterError(
            f"The curve {name!r} was not made by {tool}, so it is not replaced; choose another `name`. "
            "Nothing was changed.",
            "name",
        )
    return obj


def write_tool_curve(
    name: str, spline: Spline, existing: bpy.types.Object | None, collection: bpy.types.Collection,
    scene: bpy.types.Scene, tag: str, value: str,
) -> bpy.types.Object:
    """A tool's curve (see :func:`curve_to_refill`): made new, or ``existing`` refilled and
    put back in world space, in the scene, 3D; marked ``tag = value``."""
    if existing is None:
        curve = new_curve(name, [spline], collection)
    else:
        curve = refill_curve(existing, [spline])
        cast(bpy.types.Curve, curve.data).dimensions = "3D"
        curve.parent = None
        curve.matrix_world = Matrix.Identity(4)
        if scene.objects.get(curve.name) is None:
            collection.objects.link(curve)
    curve[tag] = value
    return curve
