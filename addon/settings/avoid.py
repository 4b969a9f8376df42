"""The panel's Avoid Obstacles settings (``scene.pathglide_avoid``) and their options.

A property group on the scene, as Path on Surface's (an operator cannot hold pointers to
objects and collections).  Tooltips and defaults come from the option schema
(:mod:`...core.requests.avoid`); :func:`avoid_options` turns the settings into
:class:`~...core.requests.avoid.AvoidOptions`.
"""

from __future__ import annotations

from typing import Any

import bpy
from bpy.props import BoolProperty, EnumProperty, FloatProperty, IntProperty, PointerProperty, StringProperty

from ...core.requests.avoid import AVOID_OPTIONS, AvoidOptions

SHAPE_ITEMS = [
    ("AUTO", "Tighter", "Per obstacle, its enclosing sphere or its box, whichever has the smaller volume"),
    ("SPHERE", "Sphere", "Each obstacle as the smallest sphere around its evaluated mesh"),
    ("BOX", "Box", "Each obstacle as a box along its own axes around its evaluated mesh"),
    ("HULL", "Hull", "Each obstacle as the convex hull of its evaluated mesh (the tightest, on the ground; in 3D the "
     "tighter of its sphere and box)"),
]


def _tooltip(name: str) -> str:
    option = AVOID_OPTIONS[name]
    return option.help[:1].upper() + option.help[1:] + (f" ({option.unit})" if option.unit else "")


class PATHGLIDE_PG_avoid(bpy.types.PropertyGroup):
    """What Avoid Obstacles makes: between which objects, around which collection, how."""

    from_object: PointerProperty(name="From", type=bpy.types.Object, description=_tooltip("from_"))
    to_object: PointerProperty(name="To", type=bpy.types.Object, description=_tooltip("to"))
    obstacles: PointerProperty(name="Obstacles", type=bpy.types.Collection, description=_tooltip("obstacles"))
    mover: PointerProperty(name="Mover", type=bpy.types.Object, description=_tooltip("object"))
    clearance: FloatProperty(
        name="Clearance", default=AVOID_OPTIONS.defaults["clearance"], min=0.0, soft_max=10.0, subtype="DISTANCE",
        description=_tooltip("clearance"),
    )
    radius: FloatProperty(
        name="Radius", default=0.0, min=0.0, soft_max=10.0, subtype="DISTANCE",
        description=_tooltip("radius") + " (with a mover: when Mover's Radius is off)",
    )
    movers_radius: BoolProperty(
        name="Mover's Radius", default=True,
        description="Keep the clearance from the smallest sphere round the mover's mesh about its origin; off: "
        "from a sphere of the Radius given (0: from the mover's origin)",
    )
    shape: EnumProperty(name="Shape", items=SHAPE_ITEMS, default="AUTO", description=_tooltip("shape"))
    via: StringProperty(
        name="Via", default="", description=_tooltip("via").replace("objects (their world positions) or points x,y,z",
                                                                    "objects (their world positions)")
        + ": object names separated by commas, in order",
    )
    turn_radius: FloatProperty(
        name="Turn Radius", default=AVOID_OPTIONS.defaults["turn_radius"], min=0.0, soft_max=50.0,
        subtype="DISTANCE", description=_tooltip("turn_radius"),
    )
    ground: BoolProperty(name="On the Ground", default=False, description=_tooltip("ground"))
    name: StringProperty(name="Curve Name", default="", description=_tooltip("name"))
    bake_mover: BoolProperty(
        name="Bake the Mover", default=False,
        description="Plan the route and its timing together over the frame range, past moving obstacles, and bake "
        "the mover along the route",
    )
    frame_start: IntProperty(name="Start", default=1, description=_tooltip("frames") + " (first frame)")
    frame_end: IntProperty(name="End", default=250, description=_tooltip("frames") + " (last frame)")
    max_speed: FloatProperty(
        name="Max Speed", default=0.0, min=0.0, soft_max=100.0, description=_tooltip("max_speed") + " (0: the default)",
    )


CLASSES = (PATHGLIDE_PG_avoid,)


def avoid_settings(scene: bpy.types.Scene) -> PATHGLIDE_PG_avoid:
    """``scene.pathglide_avoid``, typed."""
    return scene.pathglide_avoid  # type: ignore[attr-defined]  # added by register_properties()


def avoid_options(settings: PATHGLIDE_PG_avoid) -> AvoidOptions:
    """The settings as options (the checks of :class:`AvoidOptions` apply)."""
    values: dict[str, Any] = {"clearance": float(settings.clearance), "shape": settings.shape.lower(),
                              "ground": bool(settings.ground)}
    if settings.from_object is not None:
        values["from_"] = settings.from_object.name
    if settings.to_object is not None:
        values["to"] = settings.to_object.name
    if settings.obstacles is not None:
        values["obstacles"] = settings.obstacles.name
    if settings.mover is not None:
        values["object"] = settings.mover.name
    if settings.mover is None or not settings.movers_radius:
        values["radius"] = float(settings.radius)
    if settings.name.strip():
        values["name"] = settings.name
    via = tuple(n.strip() for n in settings.via.split(",") if n.strip())
    if via:
        values["via"] = via
    if settings.turn_radius > 0:
        values["turn_radius"] = float(settings.turn_radius)
    if settings.bake_mover:
        values["frames"] = (int(settings.frame_start), int(settings.frame_end))
        if settings.max_speed > 0:
            values["max_speed"] = float(settings.max_speed)
    return AvoidOptions(**values)


def register_properties() -> None:
    bpy.types.Scene.pathglide_avoid = PointerProperty(type=PATHGLIDE_PG_avoid)  # type: ignore[attr-defined,func-returns-value]


def unregister_properties() -> None:
    del bpy.types.Scene.pathglide_avoid  # type: ignore[attr-defined]
