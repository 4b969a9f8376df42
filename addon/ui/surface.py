"""Path on Surface: the panel's way into :func:`..bake.surface.surface_path`.

The operator reads the scene's Path on Surface settings (``scene.pathglide_surface``:
the surface, the objects at the ends, the method and the offset), makes the curve,
selects it and replays the messages.  The sub-panel shows the settings and the button;
the button is greyed out, with the reason, while something is missing.
"""

from __future__ import annotations

import bpy

from ...core.requests.surface_path import SURFACE_PATH_OPTIONS
from ...core.surfaces.route import NEEDS_NO_END
from ..bake.surface import surface_path
from ..scene.surfaces import SURFACE_TYPES
from ..settings.surface import PATHGLIDE_PG_surface_path, surface_path_options, surface_settings
from .context import OperatorResult
from .curve_tools import CurveTool


def missing(settings: PATHGLIDE_PG_surface_path) -> str | None:
    """What the settings still need before a path can be made, or None."""
    if settings.surface is None:
        return "Choose the surface (a mesh or NURBS surface) to make the path on"
    if settings.surface.type not in SURFACE_TYPES:
        return f"{settings.surface.name!r} is not a mesh or NURBS surface"
    if settings.from_object is None:
        return "Choose the object the path starts from"
    if settings.method.lower() not in NEEDS_NO_END and settings.to_object is None:
        return "Choose the object the path goes to"
    return None


class PATHGLIDE_OT_surface_path(bpy.types.Operator):
    bl_idname = "pathglide.surface_path"
    bl_label = "Path on Surface"
    bl_description = (
        "Make a curve that lies on a mesh or NURBS surface between two objects (or downhill from one), "
        "lifted by the offset; every bake can follow it"
    )
    bl_options = {"REGISTER", "UNDO"}

    @classmethod
    def poll(cls, context: bpy.types.Context) -> bool:
        return SURFACE.poll(cls, context)

    def draw(self, context: bpy.types.Context) -> None:
        SURFACE.draw_operator(self, context)

    def execute(self, context: bpy.types.Context) -> OperatorResult:
        return SURFACE.execute(self, context)


def draw_settings(layout: bpy.types.UILayout, settings: PATHGLIDE_PG_surface_path) -> None:
    layout.use_property_split = True
    layout.use_property_decorate = False
    layout.prop(settings, "surface")
    layout.prop(settings, "method")
    layout.prop(settings, "from_object")
    row = layout.row()
    row.enabled = settings.method.lower() not in NEEDS_NO_END
    row.prop(settings, "to_object")
    layout.prop(settings, "offset")
    layout.prop(settings, "name")


SURFACE = CurveTool(
    surface_settings, missing, draw_settings,
    lambda settings, scene, collection: surface_path(surface_path_options(settings), scene=scene, collection=collection),
    lambda text: SURFACE_PATH_OPTIONS.translate(text, "panel"),
)


class VIEW3D_PT_pathglide_surface(bpy.types.Panel):
    bl_label = "Path on Surface"
    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = "Pathglide"
    bl_parent_id = "VIEW3D_PT_pathglide"
    bl_options = {"DEFAULT_CLOSED"}

    def draw(self, context: bpy.types.Context) -> None:
        SURFACE.draw_panel(self, context, PATHGLIDE_OT_surface_path.bl_idname, "MOD_SHRINKWRAP")


CLASSES = (PATHGLIDE_OT_surface_path, VIEW3D_PT_pathglide_surface)
