"""Interpolate Keys and Restore Keys in the Graph Editor: the Key menu and the sidebar's
Pathglide tab, on the selected F-Curves, the way into :mod:`..bake.interpolate`.

The family and its parameters are the operator's properties, so they show in its redo
panel (Adjust Last Operation) and the curve can be tried with one family after another.
"""

from __future__ import annotations

from typing import Any

import bpy

from ...core.errors import PathglideError
from ...core.keys.families import DESCRIPTIONS, KEY_FAMILIES, KEY_FAMILY_NAMES
from ...core.requests.interpolate import INTERPOLATE_OPTIONS, KEY_ENDS, ROTATION_METHODS
from ..bake.interpolate import Target, fcurve_owner, has_original_keys, interpolate, restore_targets
from .context import OperatorResult, layout_of

#: The families the operator offers; Hermite keeps the slopes of the keys' own handles.
_FAMILY_ITEMS = [
    (name.upper().replace("-", "_"), name.replace("-", " ").title().replace("Bspline", "B-Spline"),
     DESCRIPTIONS[name] if name != "hermite" else "Cubic segments with the slopes of the keys' own handles")
    for name in KEY_FAMILY_NAMES
]
_ENDS_ITEMS = [
    ("NATURAL", "Natural", "No curvature at the end keys"),
    ("CLAMPED", "Clamped", "Flat: zero slope at the end keys (an ease in and out)"),
    ("EXTRAPOLATE", "Extrapolate", "A phantom key continues the end interval in a straight line"),
    ("NOT_A_KNOT", "Not-a-Knot", "The end segments are one cubic with their neighbours (parabolic: the end parabolas)"),
]
_ROTATION_ITEMS = [
    ("BEZIER", "Bézier", "De Casteljau-slerp Bézier through the keys (continuous angular velocity)"),
    ("SQUAD", "Squad", "Shoemake's spherical quadrangle interpolation through the keys"),
    ("SLERP", "Slerp", "Arcs at constant angular velocity between the keys"),
]
assert [i[0].lower().replace("_", "-") for i in _ENDS_ITEMS] == list(KEY_ENDS)
assert [i[0].lower() for i in _ROTATION_ITEMS] == list(ROTATION_METHODS)


def selected_targets(context: bpy.types.Context) -> tuple[list[Target], int]:
    """The selected editable F-Curves of the Graph Editor as targets, and how many could
    not be placed (F-Curves of materials, worlds and other data-blocks than objects,
    their data and their shape keys)."""
    fcurves = list(getattr(context, "selected_editable_fcurves", None) or ())
    scene = context.scene
    objects = list(scene.objects) if scene is not None else []
    targets = [fcurve_owner(fc, objects) for fc in fcurves]
    found = [t for t in targets if t is not None]
    return found, len(targets) - len(found)


def _interpolable(context: bpy.types.Context) -> bool:
    fcurves = getattr(context, "selected_editable_fcurves", None) or ()
    return any(len(fc.keyframe_points) >= 2 for fc in fcurves)


class PATHGLIDE_OT_interpolate_keys(bpy.types.Operator):
    bl_idname = "pathglide.interpolate_keys"
    bl_label = "Interpolate Keys"
    bl_description = (
        "Re-interpolate the selected F-Curves by a family of curves (Catmull-Rom, Kochanek-Bartels TCB, natural "
        "spline...): the keys stay, their handles make each segment the family's curve; rotations are "
        "interpolated as rotations. Restore Keys gives the original keys back"
    )
    bl_options = {"REGISTER", "UNDO"}

    family: bpy.props.EnumProperty(name="Family", items=_FAMILY_ITEMS, default="CATMULL_ROM")
    tension: bpy.props.FloatProperty(
        name="Tension", default=0.0, min=-1.0, max=1.0, description="1 stops at the keys (flat), 0 Catmull-Rom, -1 loosens"
    )
    continuity: bpy.props.FloatProperty(
        name="Continuity", default=0.0, min=-1.0, max=1.0, description="0 smooth; -1 or 1 a corner at each key"
    )
    bias: bpy.props.FloatProperty(
        name="Bias", default=0.0, min=-1.0, max=1.0,
        description="Leans each key's tangent towards the key before (1) or after (-1)",
    )
    ends: bpy.props.EnumProperty(name="Ends", items=_ENDS_ITEMS, default=INTERPOLATE_OPTIONS.defaults["ends"].upper())
    rotation: bpy.props.EnumProperty(
        name="Rotations", items=_ROTATION_ITEMS, default=INTERPOLATE_OPTIONS.defaults["rotation"].upper(),
        description="How rotation channels (quaternion, Euler, axis-angle) are interpolated, as rotations",
    )
    tolerance: bpy.props.FloatProperty(
        name="Tolerance", default=INTERPOLATE_OPTIONS.defaults["tolerance"], min=1e-9, max=0.1, precision=6,
        description="Lagrange: the largest error of the keys written, relative to the channel's range of values",
    )

    @classmethod
    def poll(cls, context: bpy.types.Context) -> bool:
        if _interpolable(context):
            return True
        cls.poll_message_set("Select F-Curves with at least two keys")
        return False

    def family_value(self) -> Any:
        name = self.family.lower().replace("_", "-")
        params: dict[str, float] = {}
        if name == "catmull-rom":
            params["tension"] = self.tension
        elif name == "kochanek-bartels":
            params.update(tension=self.tension, continuity=self.continuity, bias=self.bias)
        return KEY_FAMILIES.build(name, **params)

    def draw(self, context: bpy.types.Context) -> None:
        layout = layout_of(self)
        layout.use_property_split = True
        layout.use_property_decorate = False
        layout.prop(self, "family")
        if self.family in ("CATMULL_ROM", "KOCHANEK_BARTELS"):
            layout.prop(self, "tension")
        if self.family == "KOCHANEK_BARTELS":
            layout.prop(self, "continuity")
            layout.prop(self, "bias")
        if self.family in ("NATURAL_CUBIC", "CATMULL_ROM", "KOCHANEK_BARTELS", "PARABOLIC", "BSPLINE"):
            layout.prop(self, "ends")
        if self.family == "LAGRANGE":
            layout.prop(self, "tolerance")
        layout.prop(self, "rotation")

    def execute(self, context: bpy.types.Context) -> OperatorResult:
        targets, elsewhere = selected_targets(context)
        if elsewhere:
            self.report({"WARNING"}, f"{elsewhere} selected F-Curve(s) are not of an object, its data or its shape keys; "
                        "they were left as they are")
        try:
            result = interpolate(targets, self.family_value(), ends=self.ends.lower().replace("_", "-"),
                                 tolerance=self.tolerance,
                                 rotation=self.rotation.lower())
        except PathglideError as exc:
            self.report({"ERROR"}, INTERPOLATE_OPTIONS.translate(str(exc), "panel"))
            return {"CANCELLED"}
        for m in result.messages:
            self.report({"WARNING" if m.level == "WARNING" else "INFO"}, INTERPOLATE_OPTIONS.translate(m.text, "panel"))
        return {"FINISHED"}


class PATHGLIDE_OT_restore_keys(bpy.types.Operator):
    bl_idname = "pathglide.restore_keys"
    bl_label = "Restore Keys"
    bl_description = "Give the selected F-Curves back the keys they had before Interpolate Keys, exactly"
    bl_options = {"REGISTER", "UNDO"}

    @classmethod
    def poll(cls, context: bpy.types.Context) -> bool:
        if not getattr(context, "selected_editable_fcurves", None):
            cls.poll_message_set("Select the F-Curves whose original keys to restore")
            return False
        targets, _ = selected_targets(context)
        if not any(has_original_keys(t) for t in targets):
            cls.poll_message_set("None of the selected F-Curves was re-interpolated by Interpolate Keys")
            return False
        return True

    def execute(self, context: bpy.types.Context) -> OperatorResult:
        targets, _ = selected_targets(context)
        try:
            restored = restore_targets([t for t in targets if has_original_keys(t)])
        except PathglideError as exc:
            self.report({"ERROR"}, str(exc))
            return {"CANCELLED"}
        self.report({"INFO"}, f"Restored the original keys of {len(restored)} F-Curve(s)")
        return {"FINISHED"}


class GRAPH_PT_pathglide_keys(bpy.types.Panel):
    bl_label = "Interpolate Keys"
    bl_space_type = "GRAPH_EDITOR"
    bl_region_type = "UI"
    bl_category = "Pathglide"

    def draw(self, context: bpy.types.Context) -> None:
        layout = layout_of(self)
        fcurves = getattr(context, "selected_editable_fcurves", None) or ()
        col = layout.column(align=True)
        col.scale_y = 1.2
        col.operator(PATHGLIDE_OT_interpolate_keys.bl_idname, icon="IPO_BEZIER")
        col.operator(PATHGLIDE_OT_restore_keys.bl_idname, icon="LOOP_BACK")
        layout.label(text=f"{len(fcurves)} F-Curve(s) selected", icon="GRAPH")
        layout.label(text="Family and parameters: Adjust Last Operation (F9)", icon="INFO")


def draw_key_menu(menu: bpy.types.Menu, context: bpy.types.Context) -> None:
    """Graph Editor › Key › Interpolate Keys and Restore Keys."""
    layout = layout_of(menu)
    layout.separator()
    layout.operator(PATHGLIDE_OT_interpolate_keys.bl_idname)
    layout.operator(PATHGLIDE_OT_restore_keys.bl_idname)


CLASSES = (PATHGLIDE_OT_interpolate_keys, PATHGLIDE_OT_restore_keys, GRAPH_PT_pathglide_keys)
