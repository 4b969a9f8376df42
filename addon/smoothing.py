"""Smooth Path: a measured path from the scene (or a CSV) into a new, smooth curve object.

One function, :func:`smooth`, serves the operator, the command line (``pathglide
smooth``) and the Python API (``pathglide.smooth``).  The source is never changed:
the result is a new curve object in world space, and, for an animated source asked
to be re-baked, a new copy of the object that follows the smoothed positions with
its own timing.

Sources (:func:`read_source`):

- a mesh: its edge chain (or loop), else its vertices in index order;
- a curve: the points of one spline (Bézier control points, Poly/NURBS points);
- a Curves object: the points of one curve;
- a grease pencil: one stroke of the active layer at the current frame (legacy on
  4.2, the new Grease Pencil from 4.3; see :mod:`.compat`);
- any object's animation: its world position at every frame of a range;
- a CSV file of points ``x,y,z`` or ``t,x,y,z`` (:func:`csv_source`); with times,
  the B-spline approximation is parameterised by them.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import bpy
import numpy as np
from numpy.typing import NDArray

from ..core.checks import whole_number
from ..core.conversion import to_cubic_bezier
from ..core.csvio import read_points
from ..core.errors import InvalidParameterError, PathError, PathglideError
from ..core.interpolation import through_points
from ..core.messages import Message
from ..core.smoothing import Smoothed, SmoothingOptions, smooth_points
from . import compat, keyframes, scene_io
from .path_tools import new_bezier_curve

CURVE_KINDS = ("bezier", "poly")
GEOMETRY_TYPES = ("MESH", "CURVE", "CURVES", *compat.GREASE_PENCIL_TYPES)


@dataclasses.dataclass
class SmoothSource:
    """Points to smooth, in world space, and where they came from.

    Attributes
    ----------
    name : str
        Object or file name (the new curve is named after it).
    points : ndarray, shape (n, 3)
    closed : bool
    description : str
        For messages: ``"the edge chain of 'Track' (120 vertices)"``.
    frames : ndarray of int, shape (n,), optional
        For an animation: the frame of each point.
    obj : bpy.types.Object, optional
    times : ndarray, shape (n,), optional
        When each point was recorded (a motion's frames, a CSV's ``t`` column):
        ``bspline`` is then parameterised by time, so the smoothed point ``i`` is
        the curve at the time of point ``i``.
    """

    name: str
    points: NDArray[np.float64]
    closed: bool
    description: str
    frames: NDArray[np.int64] | None = None
    obj: bpy.types.Object | None = None
    times: NDArray[np.float64] | None = None


@dataclasses.dataclass
class SmoothResult:
    """What :func:`smooth` made.

    Attributes
    ----------
    curve : bpy.types.Object
        The new curve object.
    smoothed : Smoothed
        The core result (points before and after, how far they moved).
    source : SmoothSource
    rebaked : bpy.types.Object, optional
        The new copy of an animated source that follows the smoothed positions.
    messages : list of Message
    """

    curve: bpy.types.Object
    smoothed: Smoothed
    source: SmoothSource
    rebaked: bpy.types.Object | None = None
    messages: list[Message] = dataclasses.field(default_factory=list)

    def to_dict(self) -> dict[str, object]:
        s = self.smoothed
        return {
            "source": self.source.name,
            "description": self.source.description,
            "method": s.options.to_text(),
            "points": len(s.points),
            "closed": s.closed,
            "curve": self.curve.name,
            "max_moved": s.max_moved,
            "rms_moved": s.rms_moved,
            "rebaked": self.rebaked.name if self.rebaked is not None else None,
            "messages": [str(m) for m in self.messages],
        }


def _pick(count: int, index: int | None, what: str, name: str) -> int:
    if count == 0:
        raise PathError(f"{name!r} has no {what}s to smooth.", what)
    i = 0 if index is None else index
    if not -count <= i < count:
        raise InvalidParameterError(f"{name!r} has {count} {what}(s); `{what}` {index} is out of range.", what)
    return i % count


def read_source(
    obj: bpy.types.Object,
    *,
    spline: int | None = None,
    stroke: int | None = None,
    animation: bool | None = None,
    frames: tuple[int, int] | None = None,
    scene: bpy.types.Scene | None = None,
) -> SmoothSource:
    """The points of a scene object, in world space (reads only).

    Parameters
    ----------
    spline : int, optional
        Curve and Curves objects: which spline (default the first).
    stroke : int, optional
        Grease pencil: which stroke of the active layer at the current frame
        (default the last one drawn).  Negative indices count from the end.
    animation : bool, optional
        Smooth the object's motion instead of its geometry.  By default objects
        without geometry to smooth (empties, cameras, lights...) use their motion.
    frames : (int, int), optional
        Frame range of the motion (default the scene's).

    Raises
    ------
    PathError, InvalidParameterError
        Nothing to smooth, an index out of range; the message names the object.
    """
    scene = scene or bpy.context.scene
    spline = None if spline is None else whole_number(spline, "spline", -(2**31))
    stroke = None if stroke is None else whole_number(stroke, "stroke", -(2**31))
    use_motion = animation if animation is not None else obj.type not in GEOMETRY_TYPES
    if use_motion:
        return _motion_source(obj, frames, scene)
    if frames is not None:
        raise InvalidParameterError(
            f"`frames` are for smoothing a motion; {obj.name!r} is smoothed by its points (ask for its animation).", "frames"
        )
    if obj.type == "MESH":
        return _mesh_source(obj)
    if obj.type == "CURVE":
        return _curve_source(obj, spline)
    if obj.type == "CURVES":
        return _curves_source(obj, spline)
    return _stroke_source(obj, stroke)


def _motion_source(obj: bpy.types.Object, frames: tuple[int, int] | None, scene: bpy.types.Scene) -> SmoothSource:
    name = obj.name
    if frames is not None:
        if isinstance(frames, (str, bytes)) or not hasattr(frames, "__len__") or len(frames) != 2:
            raise InvalidParameterError(f"`frames` must be (start, end), got {frames!r}.", "frames")
        frames = (whole_number(frames[0], "frames", -(2**20)), whole_number(frames[1], "frames", -(2**20)))
    start, end = frames if frames is not None else (scene.frame_start, scene.frame_end)
    if end <= start:
        raise InvalidParameterError(f"The frame range {start}-{end} is empty; the end must come after the start.", "frames")
    frame_list = np.arange(int(start), int(end) + 1)
    pts = scene_io.world_matrices_over_frames(scene, [obj], frame_list)[name][:, :3, 3].copy()
    if np.ptp(pts, axis=0).max() == 0.0:
        raise PathError(f"{name!r} does not move in frames {start}-{end}; there is no motion to smooth.", "source")
    return SmoothSource(name, pts, False, f"the motion of {name!r} in frames {start}-{end}", frame_list, obj,
                        frame_list.astype(np.float64))


def _mesh_source(obj: bpy.types.Object) -> SmoothSource:
    # With edges they must form one chain (a branch is an error naming the vertex);
    # without, the vertices are taken in index order (an imported point track).
    local, closed, how = scene_io.mesh_chain(obj, loose=len(obj.data.edges) == 0)
    if how == "vertex order":
        how = "vertices (in index order: it has no edges)"
    return SmoothSource(obj.name, scene_io.to_world(obj, local), closed,
                        f"the {how} of {obj.name!r} ({len(local)} vertices)", obj=obj)


def _curve_source(obj: bpy.types.Object, spline: int | None) -> SmoothSource:
    i = _pick(len(obj.data.splines), spline, "spline", obj.name)
    sp = obj.data.splines[i]
    co = scene_io.point_array(sp.bezier_points, "co", 3) if sp.type == "BEZIER" else scene_io.point_array(sp.points, "co", 4)[:, :3]
    return SmoothSource(obj.name, scene_io.to_world(obj, co), bool(sp.use_cyclic_u),
                        f"the points of spline {i} of {obj.name!r} ({len(co)} points)", obj=obj)


def _curves_source(obj: bpy.types.Object, spline: int | None) -> SmoothSource:
    curves = obj.data
    i = _pick(len(curves.curves), spline, "spline", obj.name)
    c = curves.curves[i]
    co = scene_io.point_array(curves.points, "position", 3)[c.first_point_index : c.first_point_index + c.points_length]
    cyclic = curves.attributes.get("cyclic")
    closed = bool(cyclic.data[i].value) if cyclic is not None else False
    return SmoothSource(obj.name, scene_io.to_world(obj, co), closed,
                        f"the points of curve {i} of {obj.name!r} ({len(co)} points)", obj=obj)


def _stroke_source(obj: bpy.types.Object, stroke: int | None) -> SmoothSource:
    try:
        layer, strokes = compat.grease_pencil_strokes(obj)
    except LookupError as exc:
        raise PathError(f"Nothing to smooth: {exc}.", "stroke") from None
    i = _pick(len(strokes), -1 if stroke is None else stroke, "stroke", obj.name)
    co, closed = strokes[i]
    return SmoothSource(obj.name, scene_io.to_world(obj, co), closed,
                        f"stroke {i} of layer {layer!r} of {obj.name!r} ({len(co)} points)", obj=obj)


def csv_source(path: str | Path) -> SmoothSource:
    """Points from a CSV file: columns ``x,y,z`` or ``t,x,y,z`` (a header may name them).

    Raises
    ------
    SpecError
        An unreadable file, a bad row (the message gives its line).
    """
    p = Path(path)
    times, points = read_points(p)
    return SmoothSource(p.stem, points, False, f"the {len(points)} points of {p.name}", times=times)


def _new_poly_curve(name: str, points: NDArray[np.float64], cyclic: bool, collection: bpy.types.Collection) -> bpy.types.Object:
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


def _make_curve(s: Smoothed, kind: str, name: str, collection: bpy.types.Collection, tolerance: float) -> tuple[bpy.types.Object, list[Message]]:
    if kind == "poly":
        return _new_poly_curve(name, s.points, s.closed, collection), []
    messages: list[Message] = []
    if s.curve is not None:
        conv = to_cubic_bezier(s.curve, tolerance=tolerance)
        if not conv.exact:
            messages.append(Message.info(f"The degree-{s.options.degree} B-spline was copied as Bézier within {conv.max_error:.3g}."))
    else:
        # Centripetal Catmull-Rom through the smoothed points: no cusps or loops, exact as Bézier.
        path, _ = through_points(s.points, "catmull-rom", cyclic=s.closed, parameterisation="centripetal")
        conv = to_cubic_bezier(path)
    pts, left, right = conv.path.to_spline()
    return new_bezier_curve(name, pts, left, right, conv.path.cyclic, collection), messages


def _check_rebake(source: SmoothSource) -> bpy.types.Object:
    obj = source.obj
    if obj is None or source.frames is None:
        raise InvalidParameterError("Only an object's motion can be re-baked (smooth its animation).", "rebake")
    active = [c.name for c in obj.constraints if c.enabled and c.influence > 0]
    if active:
        raise InvalidParameterError(
            f"{obj.name!r} is moved by constraints ({', '.join(active)}); location keys on a copy would not move it. "
            "Nothing was changed.",
            "rebake",
        )
    ad = obj.animation_data
    if ad is not None and any(d.data_path in ("location", "delta_location") for d in ad.drivers):
        raise InvalidParameterError(f"{obj.name!r} has drivers on its location; nothing was changed.", "rebake")
    if any(fc.data_path == "delta_location" for fc in compat.object_fcurves(obj)):
        raise InvalidParameterError(
            f"{obj.name!r} has keys on its delta location; key its location instead to re-bake it. Nothing was changed.",
            "rebake",
        )
    if ad is not None and len(ad.nla_tracks):
        raise InvalidParameterError(
            f"{obj.name!r} is animated through NLA strips; bake them into one action first. Nothing was changed.",
            "rebake",
        )
    return obj


def _rebake_copy(source: SmoothSource, s: Smoothed, scene: bpy.types.Scene, collection: bpy.types.Collection) -> bpy.types.Object:
    """A copy of the object (its own copy of the action) whose location keys follow the
    smoothed positions, one key per frame of the range; everything else it keeps."""
    obj = source.obj
    assert obj is not None and source.frames is not None
    parents = scene_io.world_matrices_over_frames(scene, [obj], source.frames, what="parent")[obj.name]
    local = np.einsum("fij,fj->fi", np.linalg.inv(parents), np.column_stack([s.points, np.ones(len(s.points))]))[:, :3]
    local -= scene_io.as_array(obj.delta_location)
    if not np.isfinite(local).all():
        raise InvalidParameterError(f"The parent of {obj.name!r} is scaled to zero; its motion cannot be re-baked.", "rebake")
    dup = obj.copy()
    dup.name = f"{obj.name}.smoothed"
    action = compat.assigned_action(obj)
    if action is not None:
        dup.animation_data.action = action.copy()
    collection.objects.link(dup)
    compat.ensure_action(dup, f"{dup.name}Action")
    for fc in compat.object_fcurves(dup):
        # The smoothed positions already include what modifiers (Noise, Cycles) did; on
        # the copy's location they would add it again.
        if fc.data_path == "location":
            for mod in list(fc.modifiers):
                fc.modifiers.remove(mod)
    channels = [keyframes.Channel("location", i, local[:, i]) for i in range(3)]
    keyframes.write_channels(dup, source.frames.astype(np.float64), channels, "BEZIER")
    return dup


def smooth(
    source: SmoothSource,
    options: SmoothingOptions,
    *,
    curve: str = "bezier",
    name: str | None = None,
    collection: bpy.types.Collection | None = None,
    rebake: bool = False,
    tolerance: float = 1e-5,
    scene: bpy.types.Scene | None = None,
) -> SmoothResult:
    """Smooth a source into a new curve object (and, if asked, re-bake a copy of it).

    Parameters
    ----------
    source : SmoothSource
    options : SmoothingOptions
    curve : {"bezier", "poly"}
        ``bezier``: centripetal Catmull-Rom through the smoothed points as an exact
        Bézier spline (for ``bspline``: the approximating curve itself, exact up to
        cubic); ``poly``: a Poly spline through the smoothed points.
    name : str, optional
        Name of the new curve (default ``"<source>.smoothed"``, for a motion
        ``"<source>.smoothed_path"``, the copy being ``"<source>.smoothed"``;
        Blender adds a number when a name is taken).
    collection : bpy.types.Collection, optional
        Where the new objects go (default the scene's collection).
    rebake : bool
        For a motion source: also make a copy of the object that follows the
        smoothed positions at the same frames (its own timing kept).
    tolerance : float
        Bézier copy of a B-spline above cubic: largest distance, relative to its size.

    Raises
    ------
    PathglideError
        Bad options or source; nothing is changed.
    """
    if curve not in CURVE_KINDS:
        raise InvalidParameterError(f"`curve` must be one of {', '.join(CURVE_KINDS)}, got {curve!r}.", "curve")
    if name is not None and (not isinstance(name, str) or not name.strip()):
        raise InvalidParameterError(f"`name` must be a non-empty text, got {name!r}.", "name")
    scene = scene or bpy.context.scene
    if rebake:
        _check_rebake(source)
    times = source.times if options.method == "bspline" else None
    try:
        result = smooth_points(source.points, options, closed=source.closed, times=times)
    except PathError as exc:
        # Name the source, not the core's parameter: "Point 3 of 'GPS' ..." is what to fix.
        text = str(exc).replace("of `points`", f"of {source.name!r}").replace("`points`", repr(source.name))
        raise PathError(text, "source") from None
    messages = list(result.messages)
    target = collection or scene.collection
    default = f"{source.name}.smoothed" if source.frames is None else f"{source.name}.smoothed_path"
    obj, extra = _make_curve(result, curve, name or default, target, tolerance)
    messages += extra
    rebaked = None
    if rebake:
        try:
            rebaked = _rebake_copy(source, result, scene, target)
        except PathglideError:
            data = obj.data
            bpy.data.objects.remove(obj)
            bpy.data.curves.remove(data)
            raise
    messages.append(Message.info(
        f"Smoothed {source.description} into {obj.name!r}: {result.summary()}."
        + (f" {rebaked.name!r} follows the smoothed motion." if rebaked is not None else "")
    ))
    return SmoothResult(obj, result, source, rebaked, messages)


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
    return obj is not None and (obj.type in GEOMETRY_TYPES or scene_io.is_animated(obj))


class PATHGLIDE_OT_smooth_path(bpy.types.Operator):
    bl_idname = "pathglide.smooth_path"
    bl_label = "Smooth Path"
    bl_description = (
        "Make a smooth curve from the active object's points (mesh chain, curve, grease pencil stroke) "
        "or its motion; the original stays untouched"
    )
    bl_options = {"REGISTER", "UNDO"}

    method: bpy.props.EnumProperty(name="Method", items=_METHOD_ITEMS, default="GAUSSIAN")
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
        layout = self.layout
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
        values: dict[str, object] = {"method": method}
        if method == "bspline":
            values.update(points=self.points, degree=self.degree)
        else:
            values["passes"] = self.passes
        if method in ("box", "tent", "gaussian"):
            values.update(width=self.width, ends=self.filter_ends.lower())
        if method == "cubic":
            values["ends"] = self.cubic_ends.lower()
        return SmoothingOptions(**values)  # type: ignore[arg-type]

    def execute(self, context: bpy.types.Context) -> set[str]:
        obj = context.active_object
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
