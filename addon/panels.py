"""The sidebar panel: 3D viewport > N panel > tab "Pathglide".

A main panel (path and frames) with sub-panels for timing, orientation and baking.
Everything shown is a property of the active object's ``pathglide`` settings.
"""

from __future__ import annotations

import bpy

from .operators import PATHGLIDE_OT_bake, PATHGLIDE_OT_clear_bake
from .presets import PATHGLIDE_MT_presets, PATHGLIDE_MT_presets_remove, PATHGLIDE_OT_preset_add


class _PathglidePanel:
    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = "Pathglide"

    @classmethod
    def poll(cls, context: bpy.types.Context) -> bool:
        return context.active_object is not None

    @staticmethod
    def _layout(panel: bpy.types.Panel) -> bpy.types.UILayout:
        layout = panel.layout
        layout.use_property_split = True
        layout.use_property_decorate = False
        return layout


class VIEW3D_PT_pathglide(_PathglidePanel, bpy.types.Panel):
    bl_label = "Pathglide"

    @classmethod
    def poll(cls, context: bpy.types.Context) -> bool:
        return True

    def draw(self, context: bpy.types.Context) -> None:
        layout = self._layout(self)
        obj = context.active_object
        if obj is None:
            layout.label(text="Select an object to move along a path", icon="INFO")
            return
        settings = obj.pathglide
        row = layout.row(align=True)
        row.menu(PATHGLIDE_MT_presets.__name__, text="Presets", icon="PRESET")
        row.operator(PATHGLIDE_OT_preset_add.bl_idname, text="", icon="ADD")
        row.menu(PATHGLIDE_MT_presets_remove.__name__, text="", icon="REMOVE")
        layout.prop(settings, "path")
        path = settings.path
        if path is not None and path.type == "CURVE" and len(path.data.splines) > 1:
            layout.prop(settings, "spline", text=f"Spline (of {len(path.data.splines)})")
        if path is not None and path == obj:
            layout.label(text="The path is the object itself", icon="ERROR")
        col = layout.column(heading="Frames")
        col.prop(settings, "use_scene_range")
        sub = col.column(align=True)
        if settings.use_scene_range:
            sub.enabled = False
            sub.prop(context.scene, "frame_start", text="Start")
            sub.prop(context.scene, "frame_end", text="End")
        else:
            sub.prop(settings, "frame_start")
            sub.prop(settings, "frame_end")


class VIEW3D_PT_pathglide_timing(_PathglidePanel, bpy.types.Panel):
    bl_label = "Timing"
    bl_parent_id = "VIEW3D_PT_pathglide"

    def draw(self, context: bpy.types.Context) -> None:
        self._layout(self).prop(context.active_object.pathglide, "timing")


class VIEW3D_PT_pathglide_orientation(_PathglidePanel, bpy.types.Panel):
    bl_label = "Orientation"
    bl_parent_id = "VIEW3D_PT_pathglide"

    def draw(self, context: bpy.types.Context) -> None:
        layout = self._layout(self)
        obj = context.active_object
        settings = obj.pathglide
        layout.prop(settings, "orientation")
        if settings.orientation == "LOOK_AT":
            layout.prop(settings, "look_at_kind")
            if settings.look_at_kind == "OBJECT":
                layout.prop(settings, "look_at_object", text="Object")
                if settings.look_at_object == obj:
                    layout.label(text="An object cannot look at itself", icon="ERROR")
            else:
                layout.prop(settings, "look_at_point", text="Point")
        col = layout.column(align=True)
        col.prop(settings, "forward_axis")
        col.prop(settings, "up_axis")
        if "AUTO" in (settings.forward_axis, settings.up_axis):
            camera_like = obj.type in {"CAMERA", "LIGHT"}
            hint = "-Z forward, +Y up (camera)" if camera_like else "+Y forward, +Z up"
            layout.label(text=f"Auto: {hint}", icon="INFO")


class VIEW3D_PT_pathglide_bake(_PathglidePanel, bpy.types.Panel):
    bl_label = "Bake"
    bl_parent_id = "VIEW3D_PT_pathglide"

    def draw(self, context: bpy.types.Context) -> None:
        layout = self._layout(self)
        settings = context.active_object.pathglide
        layout.prop(settings, "rotation")
        layout.prop(settings, "interpolation")
        layout.prop(settings, "replace")
        row = layout.row(align=True)
        row.scale_y = 1.4
        row.operator(PATHGLIDE_OT_bake.bl_idname, text="Bake", icon="REC")
        row.operator(PATHGLIDE_OT_clear_bake.bl_idname, text="Clear Bake", icon="X")
        rec = settings.record
        if rec.is_baked:
            layout.label(text=f"Baked frames {rec.frame_start}-{rec.frame_end} into {rec.action_name!r}", icon="CHECKMARK")


CLASSES = (
    VIEW3D_PT_pathglide,
    VIEW3D_PT_pathglide_timing,
    VIEW3D_PT_pathglide_orientation,
    VIEW3D_PT_pathglide_bake,
)
