"""The sidebar panel: 3D viewport > N panel > tab "Pathglide".

A main panel (path and frames) with sub-panels for timing, orientation (with its
centre of interest, and roll and banking) and baking.
Everything shown is a property of the active object's ``pathglide`` settings.
"""

from __future__ import annotations

import json
import textwrap
from typing import cast

import bpy

from ..bake.segments import Segment, segments_of
from ..bake.show_motion import motion_helpers, speed_range
from ..scene.follow_path import follow_path_constraints
from ..settings.options import drawn_curve_node, timing_parameter_props
from ..settings.properties import PATHGLIDE_PG_settings, settings_of
from .adopt import PATHGLIDE_OT_adopt_follow_path
from .context import active_bone, active_object, layout_of
from .operators import (
    PATHGLIDE_OT_bake,
    PATHGLIDE_OT_clear_bake,
    PATHGLIDE_OT_hide_motion,
    PATHGLIDE_OT_rebake_segment,
    PATHGLIDE_OT_segment_settings,
    PATHGLIDE_OT_show_motion,
)
from .orientation import draw_camera, draw_orientation, draw_roll
from .path_tools import PATHGLIDE_OT_path_through_points, settings_path_facts
from .presets import (
    PATHGLIDE_MT_presets,
    PATHGLIDE_MT_presets_remove,
    PATHGLIDE_MT_timing_presets,
    PATHGLIDE_MT_timing_presets_remove,
    PATHGLIDE_OT_preset_add,
)
from .preview import status_for
from .smoothing import PATHGLIDE_OT_smooth_path
from .timing import PATHGLIDE_OT_timing_curve_new, PATHGLIDE_OT_timing_keys_import, preview_icon


class _PathglidePanel(bpy.types.Panel):
    """What every Pathglide panel shares (not registered itself)."""

    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = "Pathglide"

    @classmethod
    def poll(cls, context: bpy.types.Context) -> bool:
        return context.active_object is not None

    @staticmethod
    def _layout(panel: bpy.types.Panel) -> bpy.types.UILayout:
        layout = layout_of(panel)
        layout.use_property_split = True
        layout.use_property_decorate = False
        return layout


class VIEW3D_PT_pathglide(_PathglidePanel):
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
        settings = settings_of(obj)
        row = layout.row(align=True)
        row.menu(PATHGLIDE_MT_presets.__name__, text="Presets", icon="PRESET")
        row.operator(PATHGLIDE_OT_preset_add.bl_idname, text="", icon="ADD")
        row.menu(PATHGLIDE_MT_presets_remove.__name__, text="", icon="REMOVE")
        row = layout.row(align=True)
        row.prop(settings, "path")
        row.operator(PATHGLIDE_OT_path_through_points.bl_idname, text="", icon="CURVE_BEZCURVE")
        row.operator(PATHGLIDE_OT_smooth_path.bl_idname, text="", icon="MOD_SMOOTH")
        path = settings.path
        if path is not None:
            self._draw_path(layout, obj, settings, path)
        else:
            layout.prop(settings, "fit_file")
            if settings.fit_file.strip():
                col = layout.column(align=True)
                col.prop(settings, "fit_gaps")
                col.prop(settings, "fit_keep_glitches")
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


    @staticmethod
    def _draw_path(
        layout: bpy.types.UILayout, obj: bpy.types.Object, settings: PATHGLIDE_PG_settings, path: bpy.types.Object
    ) -> None:
        if path == obj:
            layout.label(text="The path is the object itself", icon="ERROR")
            return
        data = path.data
        count = (
            len(cast(bpy.types.Curve, data).splines) if path.type == "CURVE"
            else len(cast(bpy.types.Curves, data).curves) if path.type == "CURVES" else 1
        )
        if count > 1:
            layout.prop(settings, "join_splines")
            if not settings.join_splines:
                layout.prop(settings, "spline", text=f"Spline (of {count})")
        if path.type == "MESH":
            layout.prop(settings, "family")
            if settings.family in ("CATMULL_ROM", "NATURAL_CUBIC", "LAGRANGE"):
                layout.prop(settings, "family_parameterisation")
            elif settings.family == "KOCHANEK_BARTELS":
                col = layout.column(align=True)
                for name in ("family_tension", "family_continuity", "family_bias"):
                    col.prop(settings, name)
            elif settings.family == "BSPLINE":
                layout.prop(settings, "family_degree")
        facts, continuity = settings_path_facts(settings)
        box = layout.box().column(align=True)
        if facts:
            box.label(text=facts, icon="CURVE_PATH")
            box.label(text=f"Continuity: {continuity}")
        else:
            box.label(text=continuity, icon="ERROR")


class VIEW3D_PT_pathglide_timing(_PathglidePanel):
    bl_label = "Timing"
    bl_parent_id = "VIEW3D_PT_pathglide"

    def draw(self, context: bpy.types.Context) -> None:
        layout = self._layout(self)
        obj = active_object(context)
        settings = settings_of(obj)
        row = layout.row(align=True)
        row.menu(PATHGLIDE_MT_timing_presets.__name__, text="Timing Presets", icon="PRESET")
        add = row.operator(PATHGLIDE_OT_preset_add.bl_idname, text="", icon="ADD")
        add.kind = "timing"
        row.menu(PATHGLIDE_MT_timing_presets_remove.__name__, text="", icon="REMOVE")
        layout.prop(settings, "timing_source")
        if settings.timing_source == "FUNCTION":
            layout.prop(settings, "timing")
            for prop in timing_parameter_props(settings):
                layout.prop(settings, prop)
        elif settings.timing_source == "KEYS":
            layout.prop(settings, "timing_keys_kind")
            count = settings.timing_keys_json.count("[") - 1 if settings.timing_keys_json else 0
            layout.label(text=f"{max(count, 0)} key(s)", icon="KEYINGSET")
            op = layout.operator(PATHGLIDE_OT_timing_keys_import.bl_idname, icon="IMPORT")
            op.kind = settings.timing_keys_kind
        else:
            node = drawn_curve_node(settings)
            if node is None:
                layout.operator(PATHGLIDE_OT_timing_curve_new.bl_idname, icon="FCURVE")
            else:
                layout.template_curve_mapping(node, "mapping")
        layout.label(text="Distance (white) and speed (orange) over time:")
        icon = preview_icon(obj)
        if icon:
            layout.template_icon(icon_value=icon, scale=6.0)


class VIEW3D_PT_pathglide_formation(_PathglidePanel):
    bl_label = "Formation and Laps"
    bl_parent_id = "VIEW3D_PT_pathglide_timing"
    bl_options = {"DEFAULT_CLOSED"}

    def draw(self, context: bpy.types.Context) -> None:
        layout = self._layout(self)
        settings = settings_of(active_object(context))
        for prop in ("spacing", "stagger", "offset", "laps", "cycle"):
            layout.prop(settings, prop)


class VIEW3D_PT_pathglide_orientation(_PathglidePanel):
    bl_label = "Orientation"
    bl_parent_id = "VIEW3D_PT_pathglide"

    def draw(self, context: bpy.types.Context) -> None:
        draw_orientation(self._layout(self), active_object(context))


class VIEW3D_PT_pathglide_camera(_PathglidePanel):
    bl_label = "Centre of Interest"
    bl_parent_id = "VIEW3D_PT_pathglide_orientation"

    def draw(self, context: bpy.types.Context) -> None:
        draw_camera(self._layout(self), active_object(context))


class VIEW3D_PT_pathglide_roll(_PathglidePanel):
    bl_label = "Roll and Banking"
    bl_parent_id = "VIEW3D_PT_pathglide_orientation"
    bl_options = {"DEFAULT_CLOSED"}

    def draw(self, context: bpy.types.Context) -> None:
        draw_roll(self._layout(self), active_object(context))


def draw_live_preview(layout: bpy.types.UILayout, context: bpy.types.Context) -> None:
    """The Live Preview switch, the object it watches and its last error (see :mod:`.preview`)."""
    if context.window_manager is None or context.scene is None or context.view_layer is None:
        return
    layout.prop(context.window_manager, "pathglide_live_preview", icon="PLAY")
    if not context.window_manager.pathglide_live_preview:  # type: ignore[attr-defined]
        return
    watched, status = status_for(context.scene, context.view_layer)
    active = context.active_object
    if watched and (active is None or watched != active.name):
        layout.label(text=f"Previewing {watched!r}", icon="HIDE_OFF")
    if status:
        box = layout.box()
        for k, line in enumerate(textwrap.wrap(status, 48)[:6]):
            box.label(text=line, icon="ERROR" if k == 0 else "BLANK1")


class VIEW3D_PT_pathglide_bake(_PathglidePanel):
    bl_label = "Bake"
    bl_parent_id = "VIEW3D_PT_pathglide"

    def draw(self, context: bpy.types.Context) -> None:
        layout = self._layout(self)
        obj = active_object(context)
        settings = settings_of(obj)
        layout.prop(settings, "rotation")
        layout.prop(settings, "interpolation")
        layout.prop(settings, "step")
        layout.prop(settings, "use_key_tolerance")
        if settings.use_key_tolerance:
            layout.prop(settings, "key_tolerance")
            layout.prop(settings, "angle_tolerance")
        layout.prop(settings, "turn_warning")
        layout.prop(settings, "replace")
        layout.prop(settings, "join")
        if settings.join == "BLEND":
            layout.prop(settings, "blend_frames")
        row = layout.row(align=True)
        row.prop(settings, "show_motion")
        sub = row.row(align=True)
        sub.active = settings.show_motion
        sub.prop(settings, "motion_marks")
        bone = active_bone(obj)
        if bone is not None:
            # Pose Mode: the Bake button bakes the active bone, with the armature's settings.
            layout.label(text=f"Bone: {bone}", icon="BONE_DATA")
        row = layout.row(align=True)
        row.scale_y = 1.4
        row.operator(PATHGLIDE_OT_bake.bl_idname, text="Bake", icon="REC")
        row.operator(PATHGLIDE_OT_clear_bake.bl_idname, text="Clear Bake", icon="X")
        draw_live_preview(layout, context)
        if follow_path_constraints(obj):
            layout.operator(PATHGLIDE_OT_adopt_follow_path.bl_idname, icon="CON_FOLLOWPATH")
        segments = segments_of(obj)
        if not segments:
            return
        self._draw_segments(layout, segments)
        helpers = motion_helpers(obj)
        row = layout.row(align=True)
        if helpers:
            row.label(text=f"Shown: {speed_range(helpers)}", icon="COLOR")
        # Show Motion (re)makes every segment's helper, from the keys as they are now.
        if helpers:
            row.operator(PATHGLIDE_OT_show_motion.bl_idname, text="", icon="FILE_REFRESH")
            row.operator(PATHGLIDE_OT_hide_motion.bl_idname, text="", icon="HIDE_ON")
        else:
            row.operator(PATHGLIDE_OT_show_motion.bl_idname, icon="IPO_EASE_IN_OUT")
        rec = settings.record
        layout.label(
            text=f"Last bake: fastest turn {rec.max_angular_velocity:.0f}°/s at frame {rec.max_angular_velocity_frame}",
            icon="ORIENTATION_GIMBAL",
        )
        for text in json.loads(rec.warnings_json or "[]")[:4]:
            box = layout.box()
            for k, line in enumerate(textwrap.wrap(text, 48)[:4]):
                box.label(text=line, icon="ERROR" if k == 0 else "BLANK1")

    @staticmethod
    def _draw_segments(layout: bpy.types.UILayout, segments: list[Segment]) -> None:
        """One row per segment: its frames and path, and buttons to show, re-bake or clear it."""
        col = layout.column(align=True)
        col.label(text=f"Baked: {len(segments)} segment(s), into {segments[0].action_name!r}", icon="CHECKMARK")
        for i, seg in enumerate(segments):
            row = col.row(align=True)
            bone = f"{seg.bone}: " if seg.bone else ""
            row.label(text=f"{bone}{seg.frames}  {seg.path or '(before segments)'}")
            row.operator(PATHGLIDE_OT_segment_settings.bl_idname, text="", icon="PREFERENCES").segment = i
            row.operator(PATHGLIDE_OT_rebake_segment.bl_idname, text="", icon="FILE_REFRESH").segment = i
            row.operator(PATHGLIDE_OT_clear_bake.bl_idname, text="", icon="X").segment = i


CLASSES = (
    VIEW3D_PT_pathglide,
    VIEW3D_PT_pathglide_timing,
    VIEW3D_PT_pathglide_formation,
    VIEW3D_PT_pathglide_orientation,
    VIEW3D_PT_pathglide_camera,
    VIEW3D_PT_pathglide_roll,
    VIEW3D_PT_pathglide_bake,
)
