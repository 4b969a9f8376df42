"""The panel's orientation and camera settings: their choices, their conversion to and
from bake options, and how the panel draws them.

The settings themselves are declared on ``object.pathglide`` (:mod:`.properties`);
this module turns them into the same ``NAME[:key=value,...]`` text the command line
takes, so the panel, the CLI, TOML specs and the Python API meet in one
:class:`~..core.options.BakeOptions`.
"""

from __future__ import annotations

import json
import math
from typing import Any

import bpy
from bpy_extras.io_utils import ImportHelper

from ..core.csvio import read_table
from ..core.errors import PathglideError
from ..core.options import BakeOptions
from ..core.orientation import PLACEHOLDER_KEYS, Orientation
from ..core.up import up_text

ORIENTATION_ITEMS = [
    ("TANGENT", "Tangent", "Face along the path with world up and the curve's tilt (Follow Path with Z-Up twist)"),
    ("FIXED_UP", "Fixed Up", "Face along the path, up as close as possible to a fixed direction or object"),
    ("FRENET", "Frenet", "The path's Frenet frame: up points away from the centre of each turn"),
    ("RMF", "Rotation Minimising", "Face along the path with no spin about it (no flips, no twist on straights)"),
    ("LOOK_AT", "Look At", "Face a centre of interest: a point, an object, or a point travelling a curve"),
    ("LOOK_AHEAD", "Look Ahead", "Face a point further along the path (averaged over several points to steady it)"),
    ("KEYS", "Orientation Keys", "Interpolate orientations keyed on another object, optionally on top of a path frame"),
]
UP_KIND_ITEMS = [
    ("WORLD", "World Z", "Up is world +Z"),
    ("VECTOR", "Direction", "Up is a fixed world direction"),
    ("OBJECT", "Towards Object", "Up points towards an object (or, for a curve, towards its point at the same fraction)"),
    ("OBJECT_AXIS", "Object Axis", "Up is an axis of an object, followed as it turns"),
]
TILT_ITEMS = [
    ("AUTO", "Method Default", "Tangent follows the curve's tilt, the other methods ignore it"),
    ("FOLLOW", "Follow", "Add the curve's tilt as roll"),
    ("IGNORE", "Ignore", "Do not use the curve's tilt"),
]
QUATERNION_ITEMS = [
    ("BEZIER", "Bézier", "De Casteljau with slerp: smooth through every key, even unevenly spaced ones"),
    ("SQUAD", "Squad", "Shoemake's spherical quadrangle: smooth through the keys"),
    ("SLERP", "Slerp", "Constant angular velocity between keys (turns sharply at them)"),
    ("NLERP", "Nlerp", "Normalised linear interpolation (fast, nearly slerp for close keys)"),
]
BASE_ITEMS = [
    ("TANGENT", "Tangent", "Keys ride on / blend with the tangent frame (Follow Path-like)"),
    ("FIXED_UP", "Fixed Up", "Keys ride on / blend with the fixed-up frame"),
    ("FRENET", "Frenet", "Keys ride on / blend with the Frenet frame"),
    ("RMF", "Rotation Minimising", "Keys ride on / blend with the rotation-minimising frame"),
]
AXIS_NAMES = ("+X", "+Y", "+Z", "-X", "-Y", "-Z")


def axis_ident(axis: str) -> str:
    """Axis names to Blender enum identifiers: ``"+Y"`` -> ``"POS_Y"``."""
    return ("POS_" if axis[0] == "+" else "NEG_") + axis[1]


OBJECT_AXIS_ITEMS = [(axis_ident(a), a, f"The object's local {a} axis") for a in AXIS_NAMES]


def _method(ident: str) -> str:
    return ident.lower().replace("_", "-")


def _ident(name: str) -> str:
    return name.upper().replace("-", "_")


def orientation_values(settings: Any) -> dict[str, Any]:
    """The panel's orientation as BakeOptions fields.

    ``orientation`` (text), ``look_at``, ``up``, ``roll_keys`` and
    ``orientation_keys_object``; values that do not apply to the method are left out
    so the options stay valid.
    """
    method = _method(settings.orientation)
    params: dict[str, str] = {}
    if settings.roll:
        params["roll"] = f"{math.degrees(settings.roll):.7g}"
    if settings.roll_keys_json:
        params["roll_by"] = settings.roll_by.lower()
    if settings.bank:
        params["bank"] = f"{settings.bank:.7g}"
        params["bank_limit"] = f"{math.degrees(settings.bank_limit):.7g}"
        if settings.bank_smooth:
            params["bank_smooth"] = f"{settings.bank_smooth:.7g}"
        params["gravity"] = f"{settings.gravity:.7g}"
    if settings.tilt_mode != "AUTO":
        params["tilt"] = "true" if settings.tilt_mode == "FOLLOW" else "false"
    look_at: Any = None
    if method in ("look-at", "look-ahead") and settings.near > 0:
        params["near"] = f"{settings.near:.7g}"
    if method == "look-at":
        if settings.look_at_kind == "POINT":
            look_at = tuple(float(c) for c in settings.look_at_point)
        elif settings.look_at_object is not None:
            look_at = settings.look_at_object.name
            if settings.look_along and settings.look_at_object.type in ("CURVE", "CURVES"):
                params["along"] = "true"
    elif method == "look-ahead":
        if settings.ahead:
            params["ahead"] = f"{settings.ahead:.7g}"
        if settings.ahead_points > 1:
            params["points"] = str(int(settings.ahead_points))
            if settings.ahead_spacing > 0:
                params["spacing"] = f"{settings.ahead_spacing:.7g}"
    keys_object = None
    keys_rows = None
    if method == "keys":
        params["interp"] = settings.keys_interp.lower()
        if settings.keys_by != "FRAME":
            params["by"] = settings.keys_by.lower()
        params["base"] = _method(settings.keys_base)
        if settings.keys_relative:
            params["relative"] = "true"
        if settings.keys_blend:
            params["blend"] = f"{settings.keys_blend:.7g}"
        if settings.keys_object is not None:
            keys_object = settings.keys_object.name
        elif settings.keys_json:
            keys_rows = tuple(tuple(float(x) for x in row) for row in json.loads(settings.keys_json))
    up: Any = None
    if settings.up_kind == "VECTOR":
        up = tuple(float(c) for c in settings.up_vector)
    elif settings.up_kind in ("OBJECT", "OBJECT_AXIS") and settings.up_object is not None:
        axis = next(n for i, n, _ in OBJECT_AXIS_ITEMS if i == settings.up_object_axis)
        up = settings.up_object.name + (f":{axis}" if settings.up_kind == "OBJECT_AXIS" else "")
    roll_keys = None
    if settings.roll_keys_json:
        roll_keys = tuple(tuple(float(x) for x in row) for row in json.loads(settings.roll_keys_json))
    text = method + (":" + ",".join(f"{k}={v}" for k, v in params.items()) if params else "")
    return {
        "orientation": text,
        "look_at": look_at,
        "up": up,
        "roll_keys": roll_keys,
        "orientation_keys": keys_rows,
        "orientation_keys_object": keys_object,
    }


def apply_orientation(settings: Any, options: BakeOptions, target: bpy.types.Object | None) -> None:
    """Show the orientation of finished bake options (or a preset) in the panel."""
    try:
        spec = options.orientation_spec(PLACEHOLDER_KEYS if options.orientation_method == "keys" else None)
    except PathglideError:
        return
    apply_orientation_spec(settings, spec)
    if isinstance(options.look_at, tuple):
        settings.look_at_kind = "POINT"
        settings.look_at_point = options.look_at
    elif target is not None:
        settings.look_at_kind = "OBJECT"
        settings.look_at_object = target
    elif isinstance(options.look_at, str) and options.look_at in bpy.data.objects:
        settings.look_at_kind = "OBJECT"
        settings.look_at_object = bpy.data.objects[options.look_at]
    ref = options.up_reference
    if ref is None:
        settings.up_kind = "WORLD"
    elif ref.vector is not None:
        settings.up_kind, settings.up_vector = "VECTOR", ref.vector
    elif ref.object in bpy.data.objects:
        settings.up_kind = "OBJECT_AXIS" if ref.axis else "OBJECT"
        settings.up_object = bpy.data.objects[ref.object]
        if ref.axis:
            settings.up_object_axis = axis_ident(ref.axis)
    if options.orientation_keys_object is not None and options.orientation_keys_object in bpy.data.objects:
        settings.keys_object = bpy.data.objects[options.orientation_keys_object]
        settings.keys_json = ""
    elif options.orientation_keys is not None:
        settings.keys_object = None
        settings.keys_json = json.dumps([list(r) for r in options.orientation_key_rows() or ()])
    settings.roll_keys_json = json.dumps([list(r) for r in options.roll_keys]) if options.roll_keys else ""


def apply_orientation_spec(settings: Any, spec: Orientation) -> None:
    """Set the panel's method and parameters from a core orientation."""
    settings.orientation = _ident(spec.method)
    settings.roll = math.radians(spec.roll)
    settings.roll_by = spec.roll_by.upper()
    settings.bank = spec.bank
    settings.bank_limit = math.radians(spec.bank_limit)
    settings.bank_smooth = spec.bank_smooth
    settings.gravity = spec.gravity
    settings.tilt_mode = "AUTO" if spec.tilt is None else "FOLLOW" if spec.tilt else "IGNORE"
    settings.near = spec.near or 0.0
    settings.look_along = spec.along
    settings.ahead = spec.ahead or 0.0
    settings.ahead_points = spec.points
    settings.ahead_spacing = spec.spacing or 0.0
    settings.keys_interp = spec.interp.upper()
    settings.keys_by = spec.by.upper()
    settings.keys_base = _ident(spec.base)
    settings.keys_relative = spec.relative
    settings.keys_blend = spec.blend


def orientation_text_for_preset(settings: Any) -> dict[str, Any]:
    """The panel's orientation for a motion preset: the text and roll keys, no objects."""
    values = orientation_values(settings)
    out: dict[str, Any] = {"orientation": values["orientation"]}
    if values["roll_keys"]:
        out["roll_keys"] = [list(r) for r in values["roll_keys"]]
    return out


def up_label(options: BakeOptions) -> str:
    ref = options.up_reference
    return "world +Z" if ref is None else up_text(ref)


# ---------------------------------------------------------------------------- drawing
def draw_orientation(layout: bpy.types.UILayout, obj: bpy.types.Object) -> None:
    """The Orientation panel: method, up reference, roll and banking."""
    settings = obj.pathglide
    layout.prop(settings, "orientation")
    method = settings.orientation
    if method == "KEYS":
        col = layout.column()
        col.prop(settings, "keys_object", text="Keys From")
        if settings.keys_object is None and settings.keys_json:
            col.label(text=f"{len(json.loads(settings.keys_json))} keys given by a script or the command line", icon="INFO")
            col.prop(settings, "keys_by")
        if settings.keys_object == obj:
            col.label(text="Key another object (an empty): this one's rotation is baked over", icon="ERROR")
        col.prop(settings, "keys_interp", text="Interpolation")
        col.prop(settings, "keys_relative")
        col.prop(settings, "keys_blend", slider=True)
        if settings.keys_relative or settings.keys_blend > 0:
            col.prop(settings, "keys_base", text="Path Frame")
    if method != "FRENET":
        col = layout.column()
        col.prop(settings, "up_kind", text="Up")
        if settings.up_kind == "VECTOR":
            col.prop(settings, "up_vector", text="")
        elif settings.up_kind in ("OBJECT", "OBJECT_AXIS"):
            col.prop(settings, "up_object", text="Object")
            if settings.up_kind == "OBJECT_AXIS":
                col.prop(settings, "up_object_axis", text="Axis")
            if settings.up_object == obj:
                col.label(text="An object cannot be its own up", icon="ERROR")
    col = layout.column(align=True)
    col.prop(settings, "forward_axis")
    col.prop(settings, "up_axis")
    if "AUTO" in (settings.forward_axis, settings.up_axis):
        camera_like = obj.type in {"CAMERA", "LIGHT"}
        hint = "-Z forward, +Y up (camera)" if camera_like else "+Y forward, +Z up"
        layout.label(text=f"Auto: {hint}", icon="INFO")


def draw_camera(layout: bpy.types.UILayout, obj: bpy.types.Object) -> None:
    """The Camera panel: centre of interest, look-ahead and its averaging, the warning distance."""
    settings = obj.pathglide
    method = settings.orientation
    if method == "LOOK_AT":
        layout.prop(settings, "look_at_kind")
        if settings.look_at_kind == "OBJECT":
            layout.prop(settings, "look_at_object", text="Object")
            target = settings.look_at_object
            if target == obj:
                layout.label(text="An object cannot look at itself", icon="ERROR")
            elif target is not None and target.type in ("CURVE", "CURVES"):
                layout.prop(settings, "look_along")
        else:
            layout.prop(settings, "look_at_point", text="Point")
    elif method == "LOOK_AHEAD":
        col = layout.column(align=True)
        col.prop(settings, "ahead")
        col.prop(settings, "ahead_points")
        sub = col.row()
        sub.enabled = settings.ahead_points > 1
        sub.prop(settings, "ahead_spacing")
    else:
        layout.label(text="Choose Look At or Look Ahead to frame a subject", icon="INFO")
        return
    layout.prop(settings, "near")


def draw_roll(layout: bpy.types.UILayout, obj: bpy.types.Object) -> None:
    """The Roll & Banking panel."""
    settings = obj.pathglide
    layout.prop(settings, "roll")
    row = layout.row(align=True)
    count = len(json.loads(settings.roll_keys_json)) if settings.roll_keys_json else 0
    row.operator(PATHGLIDE_OT_roll_keys_import.bl_idname, text=f"Roll Keys ({count})" if count else "Import Roll Keys",
                 icon="IMPORT")
    if count:
        row.prop(settings, "roll_by", text="")
        row.operator(PATHGLIDE_OT_roll_keys_clear.bl_idname, text="", icon="X")
    layout.prop(settings, "tilt_mode", text="Curve Tilt")
    col = layout.column(align=True)
    col.prop(settings, "bank")
    sub = col.column(align=True)
    sub.enabled = settings.bank != 0
    sub.prop(settings, "bank_limit")
    sub.prop(settings, "bank_smooth")
    sub.prop(settings, "gravity")


# ---------------------------------------------------------------------------- operators
class PATHGLIDE_OT_roll_keys_import(bpy.types.Operator, ImportHelper):
    """Import roll keys (x, degrees) from a CSV file; x is normalised time or distance"""

    bl_idname = "pathglide.roll_keys_import"
    bl_label = "Import Roll Keys"
    bl_options = {"REGISTER", "UNDO"}

    filename_ext = ".csv"
    filter_glob: bpy.props.StringProperty(default="*.csv;*.txt", options={"HIDDEN"})

    @classmethod
    def poll(cls, context: bpy.types.Context) -> bool:
        if context.active_object is None:
            cls.poll_message_set("Select the object whose roll to key")
            return False
        return True

    def execute(self, context: bpy.types.Context) -> set[str]:
        settings = context.active_object.pathglide
        try:
            rows = read_table(self.filepath, ("x", "degrees"), 2).tolist()
            Orientation(roll_keys=tuple(tuple(float(x) for x in r) for r in rows))
        except PathglideError as exc:
            self.report({"ERROR"}, str(exc))
            return {"CANCELLED"}
        settings.roll_keys_json = json.dumps([list(map(float, r)) for r in rows])
        self.report({"INFO"}, f"Imported {len(rows)} roll keys.")
        return {"FINISHED"}


class PATHGLIDE_OT_roll_keys_clear(bpy.types.Operator):
    """Remove the roll keys"""

    bl_idname = "pathglide.roll_keys_clear"
    bl_label = "Clear Roll Keys"
    bl_options = {"REGISTER", "UNDO"}

    @classmethod
    def poll(cls, context: bpy.types.Context) -> bool:
        obj = context.active_object
        if obj is None or not obj.pathglide.roll_keys_json:
            cls.poll_message_set("There are no roll keys")
            return False
        return True

    def execute(self, context: bpy.types.Context) -> set[str]:
        context.active_object.pathglide.roll_keys_json = ""
        return {"FINISHED"}


CLASSES = (PATHGLIDE_OT_roll_keys_import, PATHGLIDE_OT_roll_keys_clear)
