"""Presets in the panel: menus of factory and user presets, and save/remove operators.

Two kinds, each with its own menu: *motion* presets (timing, orientation, axes) and
*timing* presets (a distance-time function or keys).  Presets are TOML data read by
:mod:`..core.presets` (the command line and the tests read the same files); user
presets are saved in the extension's user folder.
"""

from __future__ import annotations

import bpy
from bpy.props import EnumProperty, StringProperty

from ...core.errors import PathglideError
from ...core.requests.presets import remove_preset, save_preset
from ..settings.options import preset_values_to_settings, settings_to_preset_values, timing_preset_values
from ..settings.presets import all_presets, user_preset_dir
from ..settings.properties import settings_of
from .context import OperatorResult, active_object, layout_of, present

KIND_ITEMS = [
    ("motion", "Motion", "Timing, orientation and axes together"),
    ("timing", "Timing", "Only the distance-time function"),
]


def _draw_preset_menu(layout: bpy.types.UILayout, kind: str) -> None:
    try:
        presets = all_presets(kind)
    except PathglideError as exc:
        layout.label(text=str(exc), icon="ERROR")
        return
    for user in (False, True):
        group = [p for p in presets.values() if p.is_user == user]
        if user and group:
            layout.separator()
        for preset in sorted(group, key=lambda p: p.label.lower()):
            op = layout.operator(PATHGLIDE_OT_preset_apply.bl_idname, text=preset.label)
            op.name, op.kind = preset.name, kind


def _draw_remove_menu(layout: bpy.types.UILayout, kind: str) -> None:
    users = [p for p in all_presets(kind).values() if p.is_user]
    if not users:
        layout.label(text="No user presets yet")
    for preset in sorted(users, key=lambda p: p.label.lower()):
        op = layout.operator(PATHGLIDE_OT_preset_remove.bl_idname, text=preset.label, icon="X")
        op.name, op.kind = preset.name, kind


class PATHGLIDE_MT_presets(bpy.types.Menu):
    bl_label = "Motion Presets"
    bl_description = "Apply a saved combination of timing and orientation settings"

    def draw(self, context: bpy.types.Context) -> None:
        _draw_preset_menu(layout_of(self), "motion")


class PATHGLIDE_MT_timing_presets(bpy.types.Menu):
    bl_label = "Timing Presets"
    bl_description = "Apply a saved distance-time curve: the lecture's examples and your own"

    def draw(self, context: bpy.types.Context) -> None:
        _draw_preset_menu(layout_of(self), "timing")


class PATHGLIDE_OT_preset_apply(bpy.types.Operator):
    bl_idname = "pathglide.preset_apply"
    bl_label = "Apply Motion Preset"
    bl_description = "Set the active object's timing and orientation from a preset"
    bl_options = {"REGISTER", "UNDO"}

    name: StringProperty(name="Preset", options={"HIDDEN"})
    kind: EnumProperty(name="Kind", items=KIND_ITEMS, default="motion", options={"HIDDEN"})

    @classmethod
    def poll(cls, context: bpy.types.Context) -> bool:
        if context.active_object is None:
            cls.poll_message_set("Select an object to apply the preset to")
            return False
        return True

    @classmethod
    def description(cls, context: bpy.types.Context, properties: bpy.types.OperatorProperties) -> str:
        preset = all_presets(properties.kind).get(properties.name)
        return preset.description if preset is not None and preset.description else cls.bl_description

    def execute(self, context: bpy.types.Context) -> OperatorResult:
        preset = all_presets(self.kind).get(self.name)
        if preset is None:
            self.report({"ERROR"}, f"There is no {self.kind} preset called {self.name!r}.")
            return {"CANCELLED"}
        try:
            preset_values_to_settings(settings_of(active_object(context)), preset.values, f"preset {preset.name!r}")
        except PathglideError as exc:
            self.report({"ERROR"}, str(exc))
            return {"CANCELLED"}
        self.report({"INFO"}, f"Applied the preset {preset.label!r}.")
        return {"FINISHED"}


class PATHGLIDE_OT_preset_add(bpy.types.Operator):
    bl_idname = "pathglide.preset_add"
    bl_label = "Save Motion Preset"
    bl_description = "Save the active object's timing and orientation settings as a user preset"
    bl_options = {"REGISTER"}

    label: StringProperty(name="Name", default="My Preset")
    description_text: StringProperty(name="Description", default="")
    kind: EnumProperty(name="Kind", items=KIND_ITEMS, default="motion", options={"HIDDEN"})

    @classmethod
    def poll(cls, context: bpy.types.Context) -> bool:
        if context.active_object is None:
            cls.poll_message_set("Select an object whose settings to save")
            return False
        return True

    def invoke(self, context: bpy.types.Context, event: bpy.types.Event) -> OperatorResult:
        return present(context.window_manager, "a window manager").invoke_props_dialog(self)

    def execute(self, context: bpy.types.Context) -> OperatorResult:
        settings = settings_of(active_object(context))
        try:
            values = timing_preset_values(settings) if self.kind == "timing" else settings_to_preset_values(settings)
            path = save_preset(
                user_preset_dir(self.kind, create=True), self.label, values, self.description_text, self.kind
            )
        except (PathglideError, OSError) as exc:
            self.report({"ERROR"}, f"Could not save the preset: {exc}")
            return {"CANCELLED"}
        self.report({"INFO"}, f"Saved the preset {self.label!r} to {path}.")
        return {"FINISHED"}


class PATHGLIDE_OT_preset_remove(bpy.types.Operator):
    bl_idname = "pathglide.preset_remove"
    bl_label = "Remove Motion Preset"
    bl_description = "Delete a user preset (factory presets cannot be removed)"
    bl_options = {"REGISTER"}

    name: StringProperty(name="Preset")
    kind: EnumProperty(name="Kind", items=KIND_ITEMS, default="motion", options={"HIDDEN"})

    def execute(self, context: bpy.types.Context) -> OperatorResult:
        preset = all_presets(self.kind).get(self.name)
        if preset is None:
            self.report({"ERROR"}, f"There is no {self.kind} preset called {self.name!r}.")
            return {"CANCELLED"}
        try:
            remove_preset(preset)
        except (PathglideError, OSError) as exc:
            self.report({"ERROR"}, str(exc))
            return {"CANCELLED"}
        self.report({"INFO"}, f"Removed the preset {preset.label!r}.")
        return {"FINISHED"}


class PATHGLIDE_MT_presets_remove(bpy.types.Menu):
    bl_label = "Remove User Preset"

    def draw(self, context: bpy.types.Context) -> None:
        _draw_remove_menu(layout_of(self), "motion")


class PATHGLIDE_MT_timing_presets_remove(bpy.types.Menu):
    bl_label = "Remove User Timing Preset"

    def draw(self, context: bpy.types.Context) -> None:
        _draw_remove_menu(layout_of(self), "timing")


CLASSES = (
    PATHGLIDE_OT_preset_apply,
    PATHGLIDE_OT_preset_add,
    PATHGLIDE_OT_preset_remove,
    PATHGLIDE_MT_presets,
    PATHGLIDE_MT_presets_remove,
    PATHGLIDE_MT_timing_presets,
    PATHGLIDE_MT_timing_presets_remove,
)
