"""Avoid Obstacles: the panel's way into :func:`..bake.avoid.avoid`.

The operator reads the scene's Avoid Obstacles settings (``scene.pathglide_avoid``: the
objects at the ends, the via objects (names, in order), the obstacles' collection, the
clearance, the mover, the shape, the turning radius on the ground), makes the
route's curve, selects it and replays the messages.  The sub-panel shows the settings
and the button; the button is greyed out, with the reason, while something is missing.
"""

from __future__ import annotations

import bpy

from ...core.requests.avoid import AVOID_OPTIONS
from ..bake.avoid import avoid
from ..settings.avoid import PATHGLIDE_PG_avoid, avoid_options, avoid_settings
from .context import OperatorResult
from .curve_tools import CurveTool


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
    if settings.turn_radius > 0 and not settings.ground:
        return "A turning radius needs On the Ground (or set Turn Radius to 0)"
    if settings.bake_mover and settings.mover is None:
        return "Choose the mover to bake along the route"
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
        return AVOID.poll(cls, context)

    def draw(self, context: bpy.types.Context) -> None:
        AVOID.draw_operator(self, context)

    def execute(self, context: bpy.types.Context) -> OperatorResult:
        return AVOID.execute(self, context)


def draw_settings(layout: bpy.types.UILayout, settings: PATHGLIDE_PG_avoid) -> None:
    layout.use_property_split = True
    layout.use_property_decorate = False
    layout.prop(settings, "from_object")
    layout.prop(settings, "to_object")
    layout.prop(settings, "obstacles")
    layout.prop(settings, "clearance")
    layout.prop(settings, "mover")
    if settings.mover is not None:
        layout.prop(settings, "movers_radius")
    row = layout.row()
    row.active = settings.mover is None or not settings.movers_radius
    row.prop(settings, "radius")
    layout.prop(settings, "shape")
    layout.prop(settings, "via")
    layout.prop(settings, "ground")
    row = layout.row()
    row.active = settings.ground  # a turning radius is for routes on the ground
    row.prop(settings, "turn_radius")
    layout.prop(settings, "name", text="Curve Name")  # PropertyGroup's own `name` is labelled Name
    layout.prop(settings, "bake_mover")
    if settings.bake_mover:
        col = layout.column(align=True)
        col.prop(settings, "frame_start", text="Frames Start")
        col.prop(settings, "frame_end", text="End")
        layout.prop(settings, "max_speed")


AVOID = CurveTool(
    avoid_settings, missing, draw_settings,
    lambda settings, scene, collection: avoid(avoid_options(settings), scene=scene, collection=collection),
    lambda text: AVOID_OPTIONS.translate(text, "panel"),
)


class VIEW3D_PT_pathglide_avoid(bpy.types.Panel):
    bl_label = "Avoid Obstacles"
    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = "Pathglide"
    bl_parent_id = "VIEW3D_PT_pathglide"
    bl_options = {"DEFAULT_CLOSED"}

    def draw(self, context: bpy.types.Context) -> None:
        AVOID.draw_panel(self, context, PATHGLIDE_OT_avoid_obstacles.bl_idname, "CON_OBJECTSOLVER")


CLASSES = (PATHGLIDE_OT_avoid_obstacles, VIEW3D_PT_pathglide_avoid)
