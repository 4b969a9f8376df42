"""Operators: Bake and Clear Bake, for the panel and F3 search.

They gather each object's own settings, call the one bake function, and replay its
messages with ``self.report``.  Preconditions are in ``poll`` with
``poll_message_set``, so a disabled button says why.
"""

from __future__ import annotations

import bpy

from ...core.errors import PathglideError
from ...core.requests.options import OPTIONS
from ..bake import BakeError, BakeRequest, bake, clear_bake
from ..settings.options import settings_to_options
from ..settings.properties import has_path, settings_of
from .context import OperatorResult, active_object


def _panel_words(message: str) -> str:
    """A message with options named by the panel's labels (```replace``` as "Replace Keys")."""
    return OPTIONS.translate(message, "panel")


def _bake_candidates(context: bpy.types.Context) -> list[bpy.types.Object]:
    """The active object and every other selected object that has a path set."""
    active = context.active_object
    objects = [o for o in context.selected_objects if has_path(o) and o != active]
    return ([active] if active is not None else []) + objects


class PATHGLIDE_OT_bake(bpy.types.Operator):
    bl_idname = "pathglide.bake"
    bl_label = "Bake Path Animation"
    bl_description = (
        "Bake the active object, and every selected object with a path, along its path as keyframes "
        "(each with its own settings)"
    )
    bl_options = {"REGISTER", "UNDO"}

    @classmethod
    def poll(cls, context: bpy.types.Context) -> bool:
        obj = context.active_object
        if obj is None:
            cls.poll_message_set("Select the object to move along a path")
            return False
        if obj.library is not None:
            cls.poll_message_set("The active object is linked from a library; make it local to bake it")
            return False
        if not has_path(obj):
            cls.poll_message_set("Choose a path (a curve object) or a track to fit for the active object")
            return False
        return True

    def execute(self, context: bpy.types.Context) -> OperatorResult:
        requests: list[BakeRequest] = []
        for obj in _bake_candidates(context):
            try:
                options = settings_to_options(settings_of(obj))
            except PathglideError as exc:
                self.report({"ERROR"}, f"{obj.name}: {_panel_words(str(exc))}")
                return {"CANCELLED"}
            # Objects with the same settings are baked together: one formation.
            same = next((r for r in requests if r.options == options), None)
            if same is None:
                requests.append(BakeRequest([obj], options))
            else:
                same.objects = [*same.objects, obj]
        try:
            report = bake(requests, scene=context.scene)
        except BakeError as exc:
            for failed in exc.report.failures:
                self.report({"ERROR"}, _panel_words(failed.error or f"{failed.object}: not baked"))
            return {"CANCELLED"}
        for entry in report.objects:
            for text in entry.warnings:
                self.report({"WARNING"}, _panel_words(text))
        baked = report.objects
        frames = {(o.frame_start, o.frame_end) for o in baked}
        span = f"frames {baked[0].frame_start}-{baked[0].frame_end}" if len(frames) == 1 else "their frame ranges"
        fastest = max(baked, key=lambda o: o.max_angular_velocity or 0.0)
        turn = (
            f" Fastest turn: {fastest.max_angular_velocity:.0f}°/s ({fastest.object}, frame "
            f"{fastest.max_angular_velocity_frame})." if fastest.max_angular_velocity else ""
        )
        self.report({"INFO"}, f"Baked {len(baked)} object(s) over {span}.{turn}")
        return {"FINISHED"}


class PATHGLIDE_OT_clear_bake(bpy.types.Operator):
    bl_idname = "pathglide.clear_bake"
    bl_label = "Clear Bake"
    bl_description = (
        "Remove the keys Pathglide baked on the active and selected objects and restore their rotation "
        "mode; other keys and channels are kept"
    )
    bl_options = {"REGISTER", "UNDO"}

    @classmethod
    def poll(cls, context: bpy.types.Context) -> bool:
        obj = context.active_object
        if obj is None:
            cls.poll_message_set("Select a baked object")
            return False
        if not settings_of(obj).record.is_baked:
            cls.poll_message_set("The active object has no Pathglide bake to clear")
            return False
        return True

    def execute(self, context: bpy.types.Context) -> OperatorResult:
        active = active_object(context)
        objects = [active] + [o for o in context.selected_objects if o != active]
        try:
            cleared = clear_bake(o for o in objects if settings_of(o).record.is_baked)
        except PathglideError as exc:
            self.report({"ERROR"}, str(exc))
            return {"CANCELLED"}
        self.report({"INFO"}, f"Cleared the bake of {len(cleared)} object(s).")
        return {"FINISHED"}


CLASSES = (PATHGLIDE_OT_bake, PATHGLIDE_OT_clear_bake)
