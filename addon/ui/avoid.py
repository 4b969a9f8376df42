"""Avoid Obstacles: the panel's way into :func:`..bake.avoid.avoid`.

The operator reads the scene's Avoid Obstacles settings (``scene.pathglide_avoid``: the
objects at the ends, the obstacles' collection, the clearance, the mover), makes the
route's curve, selects it and replays the messages.  The sub-panel shows the settings
and the button; the button is greyed out, with the reason, while something is missing.
"""

from __future__ import annotations

import bpy

from ...core.errors import PathglideError
from ...core.requests.avoid import AVOID_OPTIONS
from ..bake.avoid import avoid
from ..settings.avoid import PATHGLIDE_PG_avoid, avoid_options, avoid_settings
from .context import OperatorResult, layout_of, select_only


def missing(settings: PATHGLIDE_PG_avoid) -> str | None:
    """What the settings still need before a route can be made, or None."""
    if settings.from_object is None:
        return "Choose the object the route starts from"
    if settings.to_object is None:
        return "Choose the object the route goes to"
    if settings.from_object == settings.to_object:
        return "The route needs two different objects at its ends"
    if settings.obstacles is None:
        return "Choose the collection of obstacles to avoid"
    return None


class PATHGLIDE_OT_avoid_obstacles(bpy.types.Operator):
    bl_idname = "pathglide.avoid_obstacles"
    bl_label = "Avoid Obstacles"
    bl_description = (
        "Make a curve from one object to another that keeps the clearance from every object of a collection "
        "(on the ground: the shortest such route); every bake can follow it"
    )
    bl_options = {"REGISTER", "UNDO"}

    @classmethod
    def poll(cls, context: bpy.types.Context) -> bool:
        scene = context.scene
        why = "No scene" if scene is None else missing(avoid_settings(scene))
        if why is not None:
            cls.poll_message_set(why)
            return False
        return True

    def draw(self, context: bpy.types.Context) -> None:
        if context.scene is not None:
            draw_settings(layout_of(self), avoid_settings(context.scene))

    def execute(self, context: bpy.types.Context) -> OperatorResult:
        scene = context.scene
        assert scene is not None, "poll() asked for a scene"
        try:
            result = avoid(avoid_options(avoid_settings(scene)), scene=scene, collection=context.collection)
        except PathglideError as exc:
            self.report({"ERROR"}, AVOID_OPTIONS.translate(str(exc), "panel"))
            return {"CANCELLED"}
        for m in result.messages:
            self.report({"WARNING" if m.level == "WARNING" else "INFO"}, AVOID_OPTIONS.translate(m.text, "panel"))
        select_only(context, result.curve)
        return {"FINISHED"}


def draw_settings(layout: bpy.types.UILayout, settings: PATHGLIDE_PG_avoid) -> None:
    layout.use_property_split = True
    layout.use_property_decorate = False
    layout.prop(settings, "from_object")
    layout.prop(settings, "to_object")
    layout.prop(settings, "obstacles")
    layout.prop(settings, "clearance")
    layout.prop(settings, "mover")
    layout.prop(settings, "radius")
    layout.prop(settings, "shape")
    layout.prop(settings, "ground")
    layout.prop(settings, "name")


class VIEW3D_PT_pathglide_avoid(bpy.types.Panel):
    bl_label = "Avoid Obstacles"
    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = "Pathglide"
    bl_parent_id = "VIEW3D_PT_pathglide"
    bl_options = {"DEFAULT_CLOSED"}

    def draw(self, context: bpy.types.Context) -> None:
        layout = layout_of(self)
        if context.scene is None:
            return
        settings = avoid_settings(context.scene)
        draw_settings(layout, settings)
        why = missing(settings)
        row = layout.row()
        row.scale_y = 1.3
        row.operator(PATHGLIDE_OT_avoid_obstacles.bl_idname, icon="CON_OBJECTSOLVER")
        if why is not None:
            layout.label(text=why, icon="INFO")


CLASSES = (PATHGLIDE_OT_avoid_obstacles, VIEW3D_PT_pathglide_avoid)
