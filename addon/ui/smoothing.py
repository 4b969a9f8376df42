"""The smoothing operators, the panel's way into :func:`..bake.smooth.smooth`: Smooth Path
(the active object's points or motion) and Smooth Track File (a GPX or CSV track, also in
File › Import)."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, cast

import bpy
from bpy_extras.io_utils import ImportHelper

from ...core.errors import PathglideError
from ...core.requests.smooth import SMOOTH_OPTIONS
from ...core.smoothing import SmoothingOptions
from ...core.smoothing.kernels import FILTERS
from ...core.tracks.cleaning import CleaningOptions
from .. import compat
from ..bake.smooth import SmoothResult, smooth
from ..scene.measured import GEOMETRY_TYPES, read_source, track_source
from ..scene.transforms import is_animated
from .context import OperatorResult, active_object, layout_of, select_only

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


_OVER_ITEMS = [
    ("INDEX", "Samples", "Width in sample steps: for evenly sampled points (the lecture's rule)"),
    ("TIME", "Time", "Width in seconds (frames for a motion): for samples uneven in time, such as a GPS track"),
    ("DISTANCE", "Distance", "Width in scene units along the path: for samples uneven in space"),
]


class _SmoothingSettings:
    """The smoothing method and its parameters, shared by the two smoothing operators."""

    # One default for the panel, the command line and Python: the schema's.
    method: bpy.props.EnumProperty(
        name="Method", items=_METHOD_ITEMS, default=SMOOTH_OPTIONS.defaults["method"].method.upper()
    )
    passes: bpy.props.IntProperty(name="Passes", default=1, min=1, soft_max=50, max=10_000)
    over: bpy.props.EnumProperty(name="Over", items=_OVER_ITEMS, default="INDEX", description="What the width measures")
    width: bpy.props.FloatProperty(
        name="Width", default=0.0, min=0.0, soft_max=50.0, precision=2,
        description="The box's full width, the tent's radius, the Gaussian's standard deviation, in what Over says; "
        "0: the filter's own (3 steps for the box, 2 for the others; typical steps over time or distance)",
    )
    filter_ends: bpy.props.EnumProperty(name="Ends", items=_FILTER_ENDS_ITEMS, default="EXTRAPOLATE")
    cubic_ends: bpy.props.EnumProperty(name="Ends", items=_CUBIC_ENDS_ITEMS, default="KEEP")
    points: bpy.props.IntProperty(name="Control Points", default=0, min=0, description="0 chooses from the data")
    degree: bpy.props.IntProperty(name="Degree", default=3, min=1, max=9)
    curve: bpy.props.EnumProperty(
        name="Curve", default="BEZIER",
        items=[("BEZIER", "Bézier", "A smooth Bézier spline through the smoothed points"),
               ("POLY", "Poly", "A Poly spline through the smoothed points")],
    )

    def draw_method(self, layout: bpy.types.UILayout) -> None:
        layout.prop(self, "method")
        if self.method == "BSPLINE":
            layout.prop(self, "points")
            layout.prop(self, "degree")
        else:
            layout.prop(self, "passes")
        if self.method in ("BOX", "TENT", "GAUSSIAN"):
            layout.prop(self, "over")
            layout.prop(self, "width")
            if self.over == "INDEX":
                layout.prop(self, "filter_ends")
        if self.method == "CUBIC":
            layout.prop(self, "cubic_ends")
        layout.prop(self, "curve")

    def smoothing_options(self) -> SmoothingOptions:
        method = self.method.lower()
        values: dict[str, Any] = {"method": method}
        if method == "bspline":
            values.update(points=self.points, degree=self.degree)
        else:
            values["passes"] = self.passes
        if method in FILTERS:
            values.update(width=self.width or None, over=self.over.lower())
            if self.over == "INDEX":
                values["ends"] = self.filter_ends.lower()
        if method == "cubic":
            values["ends"] = self.cubic_ends.lower()
        return SmoothingOptions(**values)

    def report_result(self, result: SmoothResult) -> None:
        for m in result.messages:
            cast(bpy.types.Operator, self).report({"WARNING" if m.level == "WARNING" else "INFO"}, m.text)


class PATHGLIDE_OT_smooth_path(_SmoothingSettings, bpy.types.Operator):
    bl_idname = "pathglide.smooth_path"
    bl_label = "Smooth Path"
    bl_description = (
        "Make a smooth curve from the active object's points (mesh chain, curve, grease pencil stroke) "
        "or its motion; the original stays untouched"
    )
    bl_options = {"REGISTER", "UNDO"}

    source: bpy.props.EnumProperty(name="Smooth", items=_SOURCE_ITEMS, default="AUTO")
    spline: bpy.props.IntProperty(name="Spline", default=0, min=0, description="Curve objects: which spline")
    stroke: bpy.props.IntProperty(name="Stroke", default=-1, description="Grease pencil: which stroke (-1: the last drawn)")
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
        self.draw_method(layout)
        layout.prop(self, "rebake")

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
        self.report_result(result)
        # The source stays selected beside the result: before and after, side by side.
        result.curve.select_set(True)
        return {"FINISHED"}


_CLEANING = CleaningOptions()


# The ignore: ImportHelper's stub has check() return None (it returns a bool, as Operator's).
class PATHGLIDE_OT_smooth_track(_SmoothingSettings, bpy.types.Operator, ImportHelper):  # type: ignore[misc]
    """Read a measured track (GPX, or CSV of x,y,z / t,x,y,z) into a new smooth curve: split at its gaps, its glitches left out"""

    bl_idname = "pathglide.smooth_track"
    bl_label = "Smooth Track File"
    bl_options = {"REGISTER", "UNDO"}

    filename_ext = ".gpx"
    filter_glob: bpy.props.StringProperty(default="*.gpx;*.csv;*.txt", options={"HIDDEN"})
    gap_time: bpy.props.FloatProperty(
        name="Gap Time", default=_CLEANING.gap_time, min=0.0, soft_max=100.0,
        description="A time step longer than this many typical steps starts a new piece (0: never)",
    )
    gap_jump: bpy.props.FloatProperty(
        name="Gap Jump", default=_CLEANING.gap_jump, min=0.0, soft_max=200.0,
        description="Without times: a jump longer than this many typical steps starts a new piece (0: never)",
    )
    glitch_speed: bpy.props.FloatProperty(
        name="Glitch Speed", default=_CLEANING.glitch_speed, min=0.0, soft_max=100.0,
        description="A point reached and left faster than this many times the typical speed is a glitch (0: none)",
    )
    glitch_offset: bpy.props.FloatProperty(
        name="Glitch Offset", default=_CLEANING.glitch_offset, min=0.0, soft_max=50.0,
        description="A point farther off the running median of its neighbours than this many typical such distances "
        "(and three typical steps) is a glitch (0: none)",
    )
    keep_glitches: bpy.props.BoolProperty(name="Keep Glitches", default=False, description="Keep glitches (still reported)")
    join_pieces: bpy.props.BoolProperty(
        name="Join Pieces", default=False,
        description="One spline with straight, unsmoothed bridges over the gaps (default: one spline per piece)",
    )
    if TYPE_CHECKING:
        filepath: str  # ImportHelper's property, which its stub leaves out

    def draw(self, context: bpy.types.Context) -> None:
        layout = layout_of(self)
        layout.use_property_split = True
        self.draw_method(layout)
        col = layout.column(heading="Track")
        col.prop(self, "gap_time")
        col.prop(self, "gap_jump")
        col.prop(self, "glitch_speed")
        col.prop(self, "glitch_offset")
        col.prop(self, "keep_glitches")
        col.prop(self, "join_pieces")

    def execute(self, context: bpy.types.Context) -> OperatorResult:
        try:
            cleaning = CleaningOptions(self.gap_time, self.gap_jump, self.glitch_speed, self.keep_glitches,
                                       self.glitch_offset)
            src = track_source(self.filepath, cleaning)
            result = smooth(src, self.smoothing_options(), curve=self.curve.lower(), collection=context.collection,
                            join_pieces=self.join_pieces, scene=context.scene)
        except PathglideError as exc:
            self.report({"ERROR"}, str(exc))
            return {"CANCELLED"}
        self.report_result(result)
        select_only(context, result.curve)
        return {"FINISHED"}


def draw_import_menu(menu: bpy.types.Menu, context: bpy.types.Context) -> None:
    """File > Import > Track (.gpx, .csv) as Smooth Curve."""
    layout_of(menu).operator(PATHGLIDE_OT_smooth_track.bl_idname, text="Track (.gpx, .csv) as Smooth Curve")


CLASSES = (PATHGLIDE_OT_smooth_path, PATHGLIDE_OT_smooth_track)
