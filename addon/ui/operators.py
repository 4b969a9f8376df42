"""Operators: Bake and Clear Bake (all segments or one), a segment baked again or shown in
the panel, for the panel and F3 search.

They gather each object's own settings (or a segment's), call the one bake function,
and replay its messages with ``self.report``.  Preconditions are in ``poll`` with
``poll_message_set``, so a disabled button says why.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable

import bpy
from bpy.props import IntProperty

from ...core.errors import PathglideError
from ...core.requests.options import OPTIONS, BakeOptions
from ..bake import BakeError, BakeRequest, bake, clear_bake
from ..bake.records import clear_segment
from ..bake.segments import Segment, segment_options, segments_of
from ..bake.show import show_baked_motion
from ..bake.show_motion import hide_motion, motion_helpers, speed_range
from ..scene.context import current_scene
from ..settings.options import settings_to_options, show_options
from ..settings.properties import has_path, settings_of
from .context import OperatorResult, active_bone, active_object


def panel_words(message: str) -> str:
    """A message with options named by the panel's labels (```replace``` as "Replace Keys")."""
    return OPTIONS.translate(message, "panel")


def _bake_candidates(context: bpy.types.Context) -> list[bpy.types.Object]:
    """The active object and every other selected object that has a path set."""
    active = context.active_object
    objects = [o for o in context.selected_objects if has_path(o) and o != active]
    return ([active] if active is not None else []) + objects


def panel_options(obj: bpy.types.Object, *, active: bool) -> BakeOptions:
    """The options the Bake button bakes ``obj`` with: its panel settings, and for the
    ``active`` object an armature's active bone in Pose Mode (Live Preview bakes with these too).

    Raises
    ------
    PathglideError
        The settings are invalid; the message names the option (see :func:`panel_words`).
    """
    options = settings_to_options(settings_of(obj))
    bone = active_bone(obj) if active else None
    if bone is not None:
        # An armature in Pose Mode: its active bone follows, with the armature's settings.
        options = dataclasses.replace(options, bone=bone)
    return options


def failure_messages(exc: BakeError) -> list[str]:
    """What a refused bake says, one message per object that failed, in the panel's words."""
    return [panel_words(failed.error or f"{failed.label}: not baked") for failed in exc.report.failures]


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
        obj = active_local_poll(cls, context, "Select the object to move along a path")
        if obj is None:
            return False
        if not has_path(obj):
            cls.poll_message_set("Choose a path (a curve object) or a track to fit for the active object")
            return False
        return True

    def execute(self, context: bpy.types.Context) -> OperatorResult:
        requests: list[BakeRequest] = []
        for obj in _bake_candidates(context):
            try:
                options = panel_options(obj, active=obj == context.active_object)
            except PathglideError as exc:
                self.report({"ERROR"}, f"{obj.name}: {panel_words(str(exc))}")
                return {"CANCELLED"}
            # Objects with the same settings are baked together: one formation.
            same = next((r for r in requests if r.options == options), None)
            if same is None:
                requests.append(BakeRequest([obj], options))
            else:
                same.objects = [*same.objects, obj]
        result = bake_and_say(self, context, requests)
        if result == {"FINISHED"} and any(r.options.show_motion for r in requests):
            _set_solid_colours(context)
        return result


def bake_and_say(
    op: bpy.types.Operator, context: bpy.types.Context, requests: list[BakeRequest], *, infos: bool = False,
    done: str = "Baked",
) -> OperatorResult:
    """Bake, and replay the report with ``op.report``: errors, warnings, with ``infos`` the
    info messages too, and a summary that starts with ``done``."""
    try:
        report = bake(requests, scene=context.scene)
    except BakeError as exc:
        for text in failure_messages(exc):
            op.report({"ERROR"}, text)
        return {"CANCELLED"}
    except PathglideError as exc:
        op.report({"ERROR"}, panel_words(str(exc)))
        return {"CANCELLED"}
    for entry in report.objects:
        for text in entry.info if infos else ():
            op.report({"INFO"}, panel_words(text))
        for text in entry.warnings:
            op.report({"WARNING"}, panel_words(text))
    baked = report.objects
    frames = {(o.frame_start, o.frame_end) for o in baked}
    span = f"frames {baked[0].frame_start}-{baked[0].frame_end}" if len(frames) == 1 else "their frame ranges"
    fastest = max(baked, key=lambda o: o.max_angular_velocity or 0.0)
    turn = (
        f" Fastest turn: {fastest.max_angular_velocity:.0f}°/s ({fastest.label}, frame "
        f"{fastest.max_angular_velocity_frame})." if fastest.max_angular_velocity else ""
    )
    replaced = sum(len(o.replaced_segments) for o in baked)
    segments = f" It replaced {replaced} segment(s)." if replaced else ""
    what = f"bone {baked[0].bone!r} of {baked[0].object!r}" if len(baked) == 1 and baked[0].bone else f"{len(baked)} object(s)"
    op.report({"INFO"}, f"{done} {what} over {span}.{segments}{turn}")
    return {"FINISHED"}


def active_local_poll(cls: type[bpy.types.Operator], context: bpy.types.Context, nothing: str) -> bpy.types.Object | None:
    """The active object if there is one and it is not linked; else ``None``, with the poll message set
    (``nothing`` when no object is active)."""
    obj = context.active_object
    if obj is None:
        cls.poll_message_set(nothing)
        return None
    if obj.library is not None:
        cls.poll_message_set("The active object is linked from a library; make it local to bake it")
        return None
    return obj


def _segment_poll(cls: type[bpy.types.Operator], context: bpy.types.Context, what: str) -> bool:
    obj = context.active_object
    if obj is None:
        cls.poll_message_set("Select a baked object")
        return False
    if not segments_of(obj):
        cls.poll_message_set(f"The active object has no Pathglide bake {what}")
        return False
    return True


def _chosen_segment(op: bpy.types.Operator, obj: bpy.types.Object, index: int) -> Segment | None:
    segments = segments_of(obj)
    if 0 <= index < len(segments):
        return segments[index]
    op.report({"ERROR"}, f"{obj.name!r} has {len(segments)} segment(s); there is no segment {index}.")
    return None


def _segment_with_options(op: bpy.types.Operator, obj: bpy.types.Object, index: int) -> tuple[Segment, BakeOptions] | None:
    """The chosen segment and the options it was baked with; ``None`` (reported) when either is not there."""
    seg = _chosen_segment(op, obj, index)
    if seg is None:
        return None
    try:
        return seg, segment_options(obj, seg)
    except PathglideError as exc:
        op.report({"ERROR"}, panel_words(str(exc)))
        return None


class PATHGLIDE_OT_clear_bake(bpy.types.Operator):
    bl_idname = "pathglide.clear_bake"
    bl_label = "Clear Bake"
    bl_description = (
        "Remove the keys Pathglide baked on the active and selected objects and restore their rotation "
        "mode; other keys and channels are kept"
    )
    bl_options = {"REGISTER", "UNDO"}

    segment: IntProperty(
        name="Segment", default=-1, min=-1, options={"SKIP_SAVE"},
        description="Clear only this segment of the active object (as the panel lists them); -1: every segment "
        "of the active and selected objects",
    )

    @classmethod
    def poll(cls, context: bpy.types.Context) -> bool:
        return _segment_poll(cls, context, "to clear")

    def execute(self, context: bpy.types.Context) -> OperatorResult:
        active = active_object(context)
        try:
            if self.segment >= 0:
                seg = _chosen_segment(self, active, self.segment)
                if seg is None:
                    return {"CANCELLED"}
                clear_segment(active, self.segment)
                self.report({"INFO"}, f"Cleared the segment of {active.name!r} on frames {seg.frames}.")
                return {"FINISHED"}
            objects = [active] + [o for o in context.selected_objects if o != active]
            cleared = clear_bake(objects)
        except PathglideError as exc:
            self.report({"ERROR"}, str(exc))
            return {"CANCELLED"}
        self.report({"INFO"}, f"Cleared the bake of {len(cleared)} object(s).")
        return {"FINISHED"}


class PATHGLIDE_OT_rebake_segment(bpy.types.Operator):
    bl_idname = "pathglide.rebake_segment"
    bl_label = "Bake Segment Again"
    bl_description = (
        "Bake one segment of the active object again with the options it was baked with (its path, timing and "
        "orientation as they are in the scene now), over the frames it was baked on; the other segments are kept "
        "(a boundary frame a later segment took from it, it takes back, as any later bake does)"
    )
    bl_options = {"REGISTER", "UNDO"}

    segment: IntProperty(name="Segment", default=0, min=0, description="The segment, as the panel lists them")

    @classmethod
    def poll(cls, context: bpy.types.Context) -> bool:
        return _segment_poll(cls, context, "to bake again")

    def execute(self, context: bpy.types.Context) -> OperatorResult:
        obj = active_object(context)
        chosen = _segment_with_options(self, obj, self.segment)
        if chosen is None:
            return {"CANCELLED"}
        seg, options = chosen
        place = (seg.rank, seg.count, seg.lead) if seg.count > 1 else None
        return bake_and_say(self, context, [BakeRequest([obj], options, place=place)])


class PATHGLIDE_OT_segment_settings(bpy.types.Operator):
    bl_idname = "pathglide.segment_settings"
    bl_label = "Show Segment Settings"
    bl_description = (
        "Show the settings one segment was baked with in the panel (its path, frames, timing and orientation), "
        "to change them and bake it again"
    )
    bl_options = {"REGISTER", "UNDO"}

    segment: IntProperty(name="Segment", default=0, min=0, description="The segment, as the panel lists them")

    @classmethod
    def poll(cls, context: bpy.types.Context) -> bool:
        return _segment_poll(cls, context, "whose settings to show")

    def execute(self, context: bpy.types.Context) -> OperatorResult:
        obj = active_object(context)
        chosen = _segment_with_options(self, obj, self.segment)
        if chosen is None:
            return {"CANCELLED"}
        seg, options = chosen
        try:
            show_options(obj, options)
        except PathglideError as exc:
            self.report({"ERROR"}, panel_words(str(exc)))
            return {"CANCELLED"}
        self.report({"INFO"}, f"The panel shows the settings of the segment on frames {seg.frames}.")
        return {"FINISHED"}


class PATHGLIDE_OT_show_motion(bpy.types.Operator):
    bl_idname = "pathglide.show_motion"
    bl_label = "Show Motion"
    bl_description = (
        "Show the active object's baked motion: beside each segment a helper object with a marker at every baked "
        "frame, where Blender puts the object, coloured by speed (with a legend), its axes every few frames and a "
        "camera's line to its centre of interest. No key changes; the picture follows later re-bakes and goes "
        "with Clear Bake"
    )
    bl_options = {"REGISTER", "UNDO"}

    @classmethod
    def poll(cls, context: bpy.types.Context) -> bool:
        return _active_with(cls, context, lambda obj: bool(segments_of(obj)),
                            "The active object is not baked: bake it first (Show Motion can be on for the bake)")

    def execute(self, context: bpy.types.Context) -> OperatorResult:
        obj = active_object(context)
        try:
            helpers, messages = show_baked_motion([obj], settings_of(obj).motion_marks, current_scene())
        except PathglideError as exc:
            self.report({"ERROR"}, panel_words(str(exc)))
            return {"CANCELLED"}
        for m in messages:
            if m.level == "WARNING":
                self.report({"ERROR" if not helpers else "WARNING"}, panel_words(m.text))
        if not helpers:
            return {"CANCELLED"}
        _set_solid_colours(context)
        self.report({"INFO"}, f"Show Motion: {len(helpers)} segment(s) of {obj.name!r}; {speed_range(helpers)}.")
        return {"FINISHED"}


def _active_with(cls: type[bpy.types.Operator], context: bpy.types.Context,
                 has: Callable[[bpy.types.Object], bool], missing: str) -> bool:
    """A local active object that ``has`` what the operator needs; else the poll message says what is missing."""
    obj = active_local_poll(cls, context, "Select a baked object")
    if obj is None:
        return False
    if not has(obj):
        cls.poll_message_set(missing)
        return False
    return True


def _set_solid_colours(context: bpy.types.Context) -> None:
    """In the 3D View the operator ran from, Solid mode shows colour attributes (the speeds)."""
    space = getattr(context, "space_data", None)
    if space is not None and space.type == "VIEW_3D" and space.shading.type == "SOLID":
        space.shading.color_type = "VERTEX"


class PATHGLIDE_OT_hide_motion(bpy.types.Operator):
    bl_idname = "pathglide.hide_motion"
    bl_label = "Hide Motion"
    bl_description = (
        "Remove the active object's Show Motion helpers; its keys are kept, and its segments no longer make "
        "them when baked again"
    )
    bl_options = {"REGISTER", "UNDO"}

    @classmethod
    def poll(cls, context: bpy.types.Context) -> bool:
        return _active_with(cls, context, lambda obj: bool(motion_helpers(obj)), "The active object's motion is not shown")

    def execute(self, context: bpy.types.Context) -> OperatorResult:
        obj = active_object(context)
        removed = hide_motion(obj)
        self.report({"INFO"}, f"Removed {removed} Show Motion helper(s) of {obj.name!r}; its keys are kept.")
        return {"FINISHED"}


CLASSES = (
    PATHGLIDE_OT_bake, PATHGLIDE_OT_clear_bake, PATHGLIDE_OT_rebake_segment, PATHGLIDE_OT_segment_settings,
    PATHGLIDE_OT_show_motion, PATHGLIDE_OT_hide_motion,
)
