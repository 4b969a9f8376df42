"""Path on Surface: the panel's way into :func:`..bake.surface.surface_path`.

The operator reads the scene's Path on Surface settings (``scene.pathglide_surface``:
the surface, the objects at the ends, the method and the offset), makes the curve,
selects it and replays the messages.  The sub-panel shows the settings and the button;
the button is greyed out, with the reason, while something is missing.
"""

from __future__ import annotations

import bpy

from ...core.errors import PathglideError
from ...core.requests.surface_path import SURFACE_PATH_OPTIONS
from ...core.surfaces.route import NEEDS_NO_END
from ..bake.surface import surface_path
from ..scene.surfaces import SURFACE_TYPES
from ..settings.surface import PATHGLIDE_PG_surface_path, surface_path_options, surface_settings
from .context import OperatorResult, layout_of, select_only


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
        scene = context.scene
        why = "No scene" if scene is None else missing(surface_settings(scene))
        if why is not None:
            cls.poll_message_set(why)
            return False
        return True

    def draw(self, context: bpy.types.Context) -> None:
        if context.scene is not None:
            draw_settings(layout_of(self), surface_settings(context.scene))

    def execute(self, context: bpy.types.Context) -> OperatorResult:
        scene = context.scene
        assert scene is not None, "poll() asked for a scene"
        try:
            result = surface_path(surface_path_options(surface_settings(scene)), scene=scene,
                                  collection=context.collection)
        except PathglideError as exc:
            self.report({"ERROR"}, SURFACE_PATH_OPTIONS.translate(str(exc), "panel"))
            return {"CANCELLED"}
        for m in result.messages:
            self.report({"WARNING" if m.level == "WARNING" else "INFO"},
                        SURFACE_PATH_OPTIONS.translate(m.text, "panel"))
        select_only(context, result.curve)
        return {"FINISHED"}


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


class VIEW3D_PT_pathglide_surface(bpy.types.Panel):
    bl_label = "Path on Surface"
    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = "Pathglide"
    bl_parent_id = "VIEW3D_PT_pathglide"
    bl_options = {"DEFAULT_CLOSED"}

    def draw(self, context: bpy.types.Context) -> None:
        layout = layout_of(self)
        if context.scene is None:
            return
        settings = surface_settings(context.scene)
        draw_settings(layout, settings)
        why = missing(settings)
        row = layout.row()
        row.scale_y = 1.3
        row.operator(PATHGLIDE_OT_surface_path.bl_idname, icon="MOD_SHRINKWRAP")
        if why is not None:
            layout.label(text=why, icon="INFO")


CLASSES = (PATHGLIDE_OT_surface_path, VIEW3D_PT_pathglide_surface)
