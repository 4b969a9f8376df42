"""The panel's orientation, camera and roll sections, and the roll-keys operators.

Their settings are declared on ``object.pathglide`` (:mod:`..settings.properties`) and
converted to bake options in :mod:`..settings.orientation`.
"""

from __future__ import annotations

import json
from typing import TYPE_CHECKING

import bpy
from bpy_extras.io_utils import ImportHelper

from ...core.errors import PathglideError
from ...core.orientation import Orientation
from ...core.tables import read_table
from ..settings.properties import settings_of
from .context import OperatorResult, active_object


# ---------------------------------------------------------------------------- drawing
def draw_orientation(layout: bpy.types.UILayout, obj: bpy.types.Object) -> None:
    """The Orientation panel: method, up reference, roll and banking."""
    settings = settings_of(obj)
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
    if method == "RMF":
        layout.prop(settings, "seam")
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
        elif settings.up_kind == "SURFACE":
            col.prop(settings, "up_object", text="Surface")
            if settings.up_object is not None and settings.up_object.type not in ("MESH", "SURFACE"):
                col.label(text="Choose a mesh or NURBS surface", icon="ERROR")
    col = layout.column(align=True)
    col.prop(settings, "forward_axis")
    col.prop(settings, "up_axis")
    if "AUTO" in (settings.forward_axis, settings.up_axis):
        camera_like = obj.type in {"CAMERA", "LIGHT"}
        hint = "-Z forward, +Y up (camera)" if camera_like else "+Y forward, +Z up"
        layout.label(text=f"Auto: {hint}", icon="INFO")


def draw_camera(layout: bpy.types.UILayout, obj: bpy.types.Object) -> None:
    """The Camera panel: centre of interest, look-ahead and its averaging, the warning distance."""
    settings = settings_of(obj)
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
    settings = settings_of(obj)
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
# The ignore: ImportHelper's stub has check() return None (it returns a bool, as Operator's).
class PATHGLIDE_OT_roll_keys_import(bpy.types.Operator, ImportHelper):  # type: ignore[misc]
    """Import roll keys (x, degrees) from a CSV file; x is normalised time or distance"""

    bl_idname = "pathglide.roll_keys_import"
    bl_label = "Import Roll Keys"
    bl_options = {"REGISTER", "UNDO"}

    filename_ext = ".csv"
    filter_glob: bpy.props.StringProperty(default="*.csv;*.txt", options={"HIDDEN"})
    if TYPE_CHECKING:
        filepath: str  # ImportHelper's property, which its stub leaves out

    @classmethod
    def poll(cls, context: bpy.types.Context) -> bool:
        if context.active_object is None:
            cls.poll_message_set("Select the object whose roll to key")
            return False
        return True

    def execute(self, context: bpy.types.Context) -> OperatorResult:
        settings = settings_of(active_object(context))
        try:
            rows = read_table(self.filepath, ("x", "degrees"), 2).tolist()
            Orientation(roll_keys=tuple((float(x), float(degrees)) for x, degrees in rows))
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
        if obj is None or not settings_of(obj).roll_keys_json:
            cls.poll_message_set("There are no roll keys")
            return False
        return True

    def execute(self, context: bpy.types.Context) -> OperatorResult:
        settings_of(active_object(context)).roll_keys_json = ""
        return {"FINISHED"}


CLASSES = (PATHGLIDE_OT_roll_keys_import, PATHGLIDE_OT_roll_keys_clear)
