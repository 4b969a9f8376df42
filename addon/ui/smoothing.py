"""The Smooth Path operator: the panel's way into :func:`..bake.smooth.smooth`."""

from __future__ import annotations

from typing import Any

import bpy

from ...core.errors import PathglideError
from ...core.requests.smooth import SMOOTH_OPTIONS
from ...core.smoothing import SmoothingOptions
from .. import compat
from ..bake.smooth import smooth
from ..scene.measured import GEOMETRY_TYPES, read_source
from ..scene.transforms import is_animated
from .context import OperatorResult, active_object, layout_of

# ---------------------------------------------------------------------------- operator
_METHOD_ITEMS = [
    ("AVERAGE", "Average ¼ ½ ¼", "Move each point halfway to the midpoint of its neighbours"),
    ("CUBIC", "Cubic Rule", "The lecture's cubic neighbour rule, a parabola near the ends"),
    ("BOX", "Box Filter", "Convolution with a box filter"),
    ("TENT", "Tent Filter", "Convolution with a tent filter"),
    ("GAUSSIAN", "Gaussian Filter", "Convolution with a Gaussian filter"),
    ("BSPLINE", "B-Spline Approximation", "A least-squares B-spline near the points (not through them)"),
]


_FILTER_ENDS_ITEMS = [
    ("EXTRAPOLATE", "Extrapolate", "Continue the data through the end point: ends stay, straight lines stay straight"),
    ("REFLECT", "Reflect", "Mirror the data about the end point"),
    ("CLAMP", "Clamp", "Repeat the end point"),
]


_CUBIC_ENDS_ITEMS = [
    ("KEEP", "Keep", "The first and last points stay where they are"),
    ("EXTRAPOLATE", "Extrapolate", "The end points continue the parabola through the next three points (the lecture's rule)"),
    ("FOLLOW", "Follow", "The end points continue the parabola through the next three smoothed points (less noise)"),
]


_SOURCE_ITEMS = [
    ("AUTO", "Automatic", "Geometry of meshes, curves and grease pencils; the motion of other objects"),
    ("GEOMETRY", "Geometry", "The object's points"),
    ("MOTION", "Motion", "The object's world position at each frame of the scene's range"),
]


def _supported(obj: bpy.types.Object | None) -> bool:
    return obj is not None and (obj.type in GEOMETRY_TYPES or is_animated(obj))


class PATHGLIDE_OT_smooth_path(bpy.types.Operator):
    bl_idname = "pathglide.smooth_path"
    bl_label = "Smooth Path"
    bl_description = (
        "Make a smooth curve from the active object's points (mesh chain, curve, grease pencil stroke) "
        "or its motion; the original stays untouched"
    )
    bl_options = {"REGISTER", "UNDO"}

    # One default for the panel, the command line and Python: the schema's.
    method: bpy.props.EnumProperty(
        name="Method", items=_METHOD_ITEMS, default=SMOOTH_OPTIONS.defaults["method"].method.upper()
    )
    passes: bpy.props.IntProperty(name="Passes", default=1, min=1, soft_max=50, max=10_000)
    width: bpy.props.FloatProperty(
        name="Width", default=2.0, min=0.01, soft_max=50.0, precision=2,
        description="In sample steps: the box's full width, the tent's radius, the Gaussian's standard deviation",
    )
    filter_ends: bpy.props.EnumProperty(name="Ends", items=_FILTER_ENDS_ITEMS, default="EXTRAPOLATE")
    cubic_ends: bpy.props.EnumProperty(name="Ends", items=_CUBIC_ENDS_ITEMS, default="KEEP")
    points: bpy.props.IntProperty(name="Control Points", default=0, min=0, description="0 chooses from the data")
    degree: bpy.props.IntProperty(name="Degree", default=3, min=1, max=9)
    source: bpy.props.EnumProperty(name="Smooth", items=_SOURCE_ITEMS, default="AUTO")
    spline: bpy.props.IntProperty(name="Spline", default=0, min=0, description="Curve objects: which spline")
    stroke: bpy.props.IntProperty(name="Stroke", default=-1, description="Grease pencil: which stroke (-1: the last drawn)")
    curve: bpy.props.EnumProperty(
        name="Curve", default="BEZIER",
        items=[("BEZIER", "Bézier", "A smooth Bézier spline through the smoothed points"),
               ("POLY", "Poly", "A Poly spline through the smoothed points")],
    )
    rebake: bpy.props.BoolProperty(
        name="Re-bake a Copy", default=False,
        description="For a motion: also make a copy of the object that follows the smoothed motion at the same frames",
    )

    @classmethod
    def poll(cls, context: bpy.types.Context) -> bool:
        if _supported(context.active_object):
            return True
        cls.poll_message_set("Make a mesh, curve, grease pencil or animated object active")
        return False

    def draw(self, context: bpy.types.Context) -> None:
        layout = layout_of(self)
        layout.use_property_split = True
        layout.prop(self, "source")
        obj = context.active_object
        if obj is not None and obj.type in ("CURVE", "CURVES"):
            layout.prop(self, "spline")
        if obj is not None and obj.type in compat.GREASE_PENCIL_TYPES:
            layout.prop(self, "stroke")
        layout.prop(self, "method")
        if self.method == "BSPLINE":
            layout.prop(self, "points")
            layout.prop(self, "degree")
        else:
            layout.prop(self, "passes")
        if self.method in ("BOX", "TENT", "GAUSSIAN"):
            layout.prop(self, "width")
            layout.prop(self, "filter_ends")
        if self.method == "CUBIC":
            layout.prop(self, "cubic_ends")
        layout.prop(self, "curve")
        layout.prop(self, "rebake")

    def smoothing_options(self) -> SmoothingOptions:
        method = self.method.lower()
        values: dict[str, Any] = {"method": method}
        if method == "bspline":
            values.update(points=self.points, degree=self.degree)
        else:
            values["passes"] = self.passes
        if method in ("box", "tent", "gaussian"):
            values.update(width=self.width, ends=self.filter_ends.lower())
        if method == "cubic":
            values["ends"] = self.cubic_ends.lower()
        return SmoothingOptions(**values)

    def execute(self, context: bpy.types.Context) -> OperatorResult:
        obj = active_object(context)
        try:
            animation = None if self.source == "AUTO" else self.source == "MOTION"
            src = read_source(obj, spline=self.spline, stroke=self.stroke, animation=animation, scene=context.scene)
            result = smooth(src, self.smoothing_options(), curve=self.curve.lower(), collection=context.collection,
                            rebake=self.rebake, scene=context.scene)
        except PathglideError as exc:
            self.report({"ERROR"}, str(exc))
            return {"CANCELLED"}
        for m in result.messages:
            self.report({"WARNING" if m.level == "WARNING" else "INFO"}, m.text)
        # The source stays selected beside the result: before and after, side by side.
        result.curve.select_set(True)
        return {"FINISHED"}


CLASSES = (PATHGLIDE_OT_smooth_path,)
