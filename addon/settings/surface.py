"""The panel's Path on Surface settings (``scene.pathglide_surface``) and their options.

A property group on the scene, not the operator: an operator cannot hold pointers to
objects, and a scene keeps the surface and ends it was last given.  The labels, tooltips
and defaults of the simple ones come from the option schema
(:mod:`...core.requests.surface_path`); :func:`surface_path_options` turns the settings
into :class:`~...core.requests.surface_path.SurfacePathOptions`.
"""

from __future__ import annotations

from typing import Any

import bpy
from bpy.props import EnumProperty, FloatProperty, PointerProperty, StringProperty

from ...core.requests.surface_path import SURFACE_PATH_OPTIONS, SurfacePathOptions
from ...core.surfaces.route import SURFACE_METHODS
from ..compat import pointer_poll
from ..scene.surfaces import SURFACE_TYPES

_METHOD_LABELS = {
    "geodesic": ("Geodesic", "The shortest path on the surface between the two ends"),
    "plane": ("Plane Cut", "The cut by the plane through the ends most perpendicular to the surface"),
    "greedy": ("Greedy Walk", "Along the edge most towards the goal, cut across triangles"),
    "uv": ("UV Segment", "A straight segment in the surface's (u, v) domain, or its UV map"),
    "descent": ("Steepest Descent", "Downhill from the start until a minimum, the boundary or a length limit"),
}
METHOD_ITEMS = [(m.upper(), *_METHOD_LABELS[m]) for m in SURFACE_METHODS]


def is_surface(_self: bpy.types.PropertyGroup, obj: bpy.types.Object) -> bool:
    """The surface picker offers meshes and NURBS surfaces."""
    return obj.type in SURFACE_TYPES


def _tooltip(name: str) -> str:
    option = SURFACE_PATH_OPTIONS[name]
    return option.help[:1].upper() + option.help[1:] + (f" ({option.unit})" if option.unit else "")


class PATHGLIDE_PG_surface_path(bpy.types.PropertyGroup):
    """What Path on Surface makes: on which surface, between which objects, how."""

    surface: PointerProperty(
        name="Surface", type=bpy.types.Object, description=_tooltip("surface"), **pointer_poll(is_surface),
    )
    from_object: PointerProperty(name="From", type=bpy.types.Object, description=_tooltip("from_"))
    to_object: PointerProperty(name="To", type=bpy.types.Object, description=_tooltip("to"))
    method: EnumProperty(
        name="Method", items=METHOD_ITEMS, default=SURFACE_PATH_OPTIONS.defaults["method"].upper(),
        description="How the path is made",
    )
    offset: FloatProperty(
        name="Offset", default=SURFACE_PATH_OPTIONS.defaults["offset"], soft_min=-10.0, soft_max=10.0,
        subtype="DISTANCE", description=_tooltip("offset"),
    )
    name: StringProperty(name="Curve Name", default="", description=_tooltip("name") + " (empty: SURFACE.path)")


CLASSES = (PATHGLIDE_PG_surface_path,)


def surface_settings(scene: bpy.types.Scene) -> PATHGLIDE_PG_surface_path:
    """``scene.pathglide_surface``, typed."""
    return scene.pathglide_surface  # type: ignore[attr-defined]  # added by register_properties()


def surface_path_options(settings: PATHGLIDE_PG_surface_path) -> SurfacePathOptions:
    """The settings as options (the checks of :class:`SurfacePathOptions` apply)."""
    method = settings.method.lower()
    values: dict[str, Any] = {"method": method, "offset": float(settings.offset)}
    if settings.surface is not None:
        values["surface"] = settings.surface.name
    if settings.from_object is not None:
        values["from_"] = settings.from_object.name
    if settings.to_object is not None and method != "descent":
        values["to"] = settings.to_object.name
    if settings.name.strip():
        values["name"] = settings.name
    return SurfacePathOptions(**values)


# As properties.register_properties: the bpy stubs do not declare what is added to a type.
def register_properties() -> None:
    bpy.types.Scene.pathglide_surface = PointerProperty(type=PATHGLIDE_PG_surface_path)  # type: ignore[attr-defined,func-returns-value]


def unregister_properties() -> None:
    del bpy.types.Scene.pathglide_surface  # type: ignore[attr-defined]
