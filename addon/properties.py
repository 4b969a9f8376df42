"""Per-object Pathglide settings (``object.pathglide``) and the bake record.

Settings live on each object, so a scene with many followers keeps -- and re-bakes --
each one's own path, timing and orientation.  This module is the one place where the
panel's properties are converted to and from :class:`~..core.options.BakeOptions`.
"""

from __future__ import annotations

import bpy
from bpy.props import (
    BoolProperty,
    EnumProperty,
    FloatProperty,
    FloatVectorProperty,
    IntProperty,
    PointerProperty,
    StringProperty,
)

from ..core.interpolation import family_from_text
from ..core.options import BakeOptions
from ..core.timing import TIMINGS
from .compat import pointer_poll


def _ident(name: str) -> str:
    """Core names to Blender enum identifiers: ``"look-at"`` -> ``"LOOK_AT"``."""
    return name.upper().replace("-", "_")


def _axis_ident(axis: str) -> str:
    return ("POS_" if axis[0] == "+" else "NEG_") + axis[1]


TIMING_ITEMS = [
    (_ident(name), name.replace("-", " ").title(), cls.description) for name, cls in TIMINGS.items()
]
ORIENTATION_ITEMS = [
    ("TANGENT", "Tangent", "Face along the path (the forward axis follows the direction of travel)"),
    ("LOOK_AT", "Look At", "Face a target object or point"),
]
_AXES = ("+X", "+Y", "+Z", "-X", "-Y", "-Z")
AXIS_ITEMS = [("AUTO", "Auto", "Cameras and lights: -Z forward, +Y up. Other objects: +Y forward, +Z up")] + [
    (_axis_ident(a), a, f"Local {a} axis") for a in _AXES
]
ROTATION_ITEMS = [
    ("QUATERNION", "Quaternion", "Write rotation_quaternion (no gimbal lock; the default)"),
    ("EULER", "Euler", "Write rotation_euler, kept continuous from frame to frame"),
]
INTERPOLATION_ITEMS = [
    ("BEZIER", "Bézier", "Smooth curves between the per-frame keys (as Blender's own Bake Action)"),
    ("LINEAR", "Linear", "Straight lines between the per-frame keys"),
]
FAMILY_ITEMS = [
    ("LINEAR", "Linear", "Straight lines between the vertices (the mesh's own edges)"),
    ("CATMULL_ROM", "Catmull-Rom", "A smooth curve through the vertices, local control"),
    ("KOCHANEK_BARTELS", "Kochanek-Bartels", "Catmull-Rom with tension, continuity and bias"),
    ("NATURAL_CUBIC", "Natural Cubic", "The C2 spline through the vertices (global control)"),
    ("BSPLINE", "B-Spline", "A smooth curve near the vertices (they are its control points)"),
    ("PARABOLIC", "Parabolic Blending", "Blended parabolas through the vertices"),
    ("LAGRANGE", "Lagrange", "One polynomial through all vertices (oscillates past a few)"),
]
PARAMETERISATION_ITEMS = [
    ("CENTRIPETAL", "Centripetal", "Knots by the square root of the distance: no cusps or loops"),
    ("CHORDAL", "Chordal", "Knots by the distance between points"),
    ("UNIFORM", "Uniform", "Equally spaced knots"),
]
LOOK_AT_KIND_ITEMS = [
    ("OBJECT", "Object", "Look at an object (followed as it moves)"),
    ("POINT", "Point", "Look at a fixed point in world space"),
]

_FROM_IDENT = {
    "timing": {_ident(name): name for name in TIMINGS},
    "orientation": {"TANGENT": "tangent", "LOOK_AT": "look-at"},
    "axis": {"AUTO": "AUTO", **{_axis_ident(a): a for a in _AXES}},
    "rotation": {"QUATERNION": "quaternion", "EULER": "euler"},
    "interpolation": {"LINEAR": "linear", "BEZIER": "bezier"},
    "family": {ident: ident.lower().replace("_", "-") for ident, _, _ in FAMILY_ITEMS},
    "parameterisation": {"CENTRIPETAL": "centripetal", "CHORDAL": "chordal", "UNIFORM": "uniform"},
}
_TO_IDENT = {kind: {v: k for k, v in table.items()} for kind, table in _FROM_IDENT.items()}


def _is_curve(_self: bpy.types.PropertyGroup, obj: bpy.types.Object) -> bool:
    return obj.type == "CURVE"


class PATHGLIDE_PG_bake_record(bpy.types.PropertyGroup):
    """What the last bake wrote, so a re-bake replaces it and Clear Bake removes it.

    No methods here: on Blender 4.2 a property group with Python methods, nested in
    another through a PointerProperty, crashes the process at exit (measured with the
    bpy wheel, even after unregistering); the helpers are module functions below.
    """

    is_baked: BoolProperty(name="Baked", default=False)
    frame_start: IntProperty(name="Baked Start")
    frame_end: IntProperty(name="Baked End")
    channels: StringProperty(
        name="Baked Channels", description='Channels written, e.g. "location:0,1,2;rotation_quaternion:0,1,2,3"'
    )
    action_name: StringProperty(name="Action", description="Action the keys were written into")
    slot_identifier: StringProperty(name="Slot", description="Action slot the keys were written into (4.4+)")
    created_action: BoolProperty(name="Created Action", description="The bake created the action")
    previous_rotation_mode: StringProperty(name="Previous Rotation Mode")
    # Static values from before the first bake, restored by Clear Bake (evaluating the
    # baked animation overwrites them).
    previous_location: FloatVectorProperty(size=3)
    previous_rotation_quaternion: FloatVectorProperty(size=4, default=(1.0, 0.0, 0.0, 0.0))
    previous_rotation_euler: FloatVectorProperty(size=3)


def record_channels(record: PATHGLIDE_PG_bake_record) -> list[tuple[str, int]]:
    """The channels a bake record lists, as (data_path, index) pairs."""
    out = []
    for part in filter(None, record.channels.split(";")):
        path, _, indices = part.partition(":")
        out.extend((path, int(i)) for i in indices.split(",") if i)
    return out


def set_record_channels(record: PATHGLIDE_PG_bake_record, paths: list[tuple[str, int]]) -> None:
    """Store (data_path, index) pairs in a bake record."""
    by_path: dict[str, list[int]] = {}
    for path, index in paths:
        by_path.setdefault(path, []).append(index)
    record.channels = ";".join(f"{p}:{','.join(map(str, ix))}" for p, ix in by_path.items())


class PATHGLIDE_PG_settings(bpy.types.PropertyGroup):
    """How one object travels along its path."""

    path: PointerProperty(
        name="Path", type=bpy.types.Object, description="Curve object to travel along", **pointer_poll(_is_curve)
    )
    spline: IntProperty(
        name="Spline", min=0, default=0, description="Which spline of the curve to follow (0 is the first)"
    )
    join_splines: BoolProperty(
        name="Join Splines",
        default=False,
        description="Follow every spline of the curve, one after another (gaps are bridged and reported)",
    )
    family: EnumProperty(
        name="Through Vertices", items=FAMILY_ITEMS, default="LINEAR",
        description="How a mesh path's vertex chain becomes a curve",
    )
    family_parameterisation: EnumProperty(name="Knots", items=PARAMETERISATION_ITEMS, default="CENTRIPETAL")
    family_tension: FloatProperty(name="Tension", default=0.0, soft_min=-1.0, soft_max=1.0)
    family_continuity: FloatProperty(name="Continuity", default=0.0, soft_min=-1.0, soft_max=1.0)
    family_bias: FloatProperty(name="Bias", default=0.0, soft_min=-1.0, soft_max=1.0)
    family_degree: IntProperty(name="Degree", default=3, min=1, max=9)
    use_scene_range: BoolProperty(
        name="Scene Range", default=True, description="Bake over the scene's frame range"
    )
    frame_start: IntProperty(name="Start", default=1, description="First frame of the bake")
    frame_end: IntProperty(name="End", default=250, description="Last frame of the bake")
    timing: EnumProperty(
        name="Timing", items=TIMING_ITEMS, default="SINE", description="How the speed changes along the path"
    )
    orientation: EnumProperty(name="Orientation", items=ORIENTATION_ITEMS, default="TANGENT")
    look_at_kind: EnumProperty(name="Target", items=LOOK_AT_KIND_ITEMS, default="OBJECT")
    look_at_object: PointerProperty(name="Target Object", type=bpy.types.Object, description="Object to look at")
    look_at_point: FloatVectorProperty(name="Target Point", size=3, subtype="TRANSLATION")
    forward_axis: EnumProperty(name="Forward", items=AXIS_ITEMS, default="AUTO")
    up_axis: EnumProperty(name="Up", items=AXIS_ITEMS, default="AUTO")
    rotation: EnumProperty(name="Rotation", items=ROTATION_ITEMS, default="QUATERNION")
    interpolation: EnumProperty(name="Interpolation", items=INTERPOLATION_ITEMS, default="BEZIER")
    replace: BoolProperty(
        name="Replace Keys",
        default=False,
        description="Overwrite keys you made on the baked channels within the frame range "
        "(otherwise the bake stops and says which keys are in the way)",
    )
    record: PointerProperty(type=PATHGLIDE_PG_bake_record)


def settings_to_options(settings: PATHGLIDE_PG_settings) -> BakeOptions:
    """The panel's settings as bake options (raises InvalidParameterError if invalid)."""
    look_at: str | tuple[float, float, float] | None = None
    orientation = _FROM_IDENT["orientation"][settings.orientation]
    if orientation == "look-at":
        if settings.look_at_kind == "POINT":
            look_at = tuple(float(c) for c in settings.look_at_point)  # type: ignore[assignment]
        elif settings.look_at_object is not None:
            look_at = settings.look_at_object.name
    path = settings.path
    return BakeOptions(
        path=path.name if path is not None else None,
        spline=None if settings.join_splines else int(settings.spline),
        join_splines=bool(settings.join_splines),
        family=family_text(settings) if path is not None and path.type == "MESH" else None,
        frames=None if settings.use_scene_range else (int(settings.frame_start), int(settings.frame_end)),
        timing=_FROM_IDENT["timing"][settings.timing],
        orientation=orientation,
        look_at=look_at,
        forward=_FROM_IDENT["axis"][settings.forward_axis],
        up=_FROM_IDENT["axis"][settings.up_axis],
        rotation=_FROM_IDENT["rotation"][settings.rotation],
        interpolation=_FROM_IDENT["interpolation"][settings.interpolation],
        replace=bool(settings.replace),
    )


def family_text(settings: PATHGLIDE_PG_settings) -> str:
    """The panel's family settings as ``NAME[:key=value,...]``."""
    name = _FROM_IDENT["family"][settings.family]
    params = {
        "catmull-rom": {"parameterisation": _FROM_IDENT["parameterisation"][settings.family_parameterisation]},
        "natural-cubic": {"parameterisation": _FROM_IDENT["parameterisation"][settings.family_parameterisation]},
        "lagrange": {"parameterisation": _FROM_IDENT["parameterisation"][settings.family_parameterisation]},
        "kochanek-bartels": {
            "tension": settings.family_tension, "continuity": settings.family_continuity, "bias": settings.family_bias,
        },
        "bspline": {"degree": settings.family_degree},
    }.get(name, {})
    return name + (":" + ",".join(f"{k}={v}" for k, v in params.items()) if params else "")


def store_options(
    settings: PATHGLIDE_PG_settings,
    options: BakeOptions,
    path: bpy.types.Object | None,
    spline: int,
    target: bpy.types.Object | None,
) -> None:
    """Record the options of a bake on the object, so the panel shows and re-bakes them."""
    if path is not None:
        settings.path = path
    settings.spline = spline
    settings.join_splines = options.join_splines
    if options.family is not None:
        name, params = family_from_text(options.family)
        ident = {v: k for k, v in _FROM_IDENT["family"].items()}.get(name)
        if ident is not None:
            settings.family = ident
        for key, prop in (("tension", "family_tension"), ("continuity", "family_continuity"), ("bias", "family_bias"), ("degree", "family_degree")):
            if key in params:
                setattr(settings, prop, params[key])
        if "parameterisation" in params:
            settings.family_parameterisation = str(params["parameterisation"]).upper()
    if options.frames is not None:
        settings.use_scene_range = False
        settings.frame_start, settings.frame_end = options.frames
    else:
        settings.use_scene_range = True
    name = options.timing_function().name
    if name in _TO_IDENT["timing"]:
        settings.timing = _TO_IDENT["timing"][name]
    settings.orientation = _TO_IDENT["orientation"][options.resolved_orientation]
    if isinstance(options.look_at, tuple):
        settings.look_at_kind = "POINT"
        settings.look_at_point = options.look_at
    elif target is not None:
        settings.look_at_kind = "OBJECT"
        settings.look_at_object = target
    settings.forward_axis = _TO_IDENT["axis"][options.forward]
    settings.up_axis = _TO_IDENT["axis"][options.up]
    settings.rotation = _TO_IDENT["rotation"][options.rotation]
    settings.interpolation = _TO_IDENT["interpolation"][options.interpolation]


def preset_values_to_settings(settings: PATHGLIDE_PG_settings, values: dict[str, object]) -> None:
    """Apply a preset's values (core names) to the panel settings."""
    if "timing" in values:
        name = str(values["timing"]).partition(":")[0]
        settings.timing = _TO_IDENT["timing"][name]
    if "orientation" in values:
        settings.orientation = _TO_IDENT["orientation"][str(values["orientation"])]
    if "forward" in values:
        settings.forward_axis = _TO_IDENT["axis"][str(values["forward"]).upper()]
    if "up" in values:
        settings.up_axis = _TO_IDENT["axis"][str(values["up"]).upper()]
    if "rotation" in values:
        settings.rotation = _TO_IDENT["rotation"][str(values["rotation"])]
    if "interpolation" in values:
        settings.interpolation = _TO_IDENT["interpolation"][str(values["interpolation"])]


def settings_to_preset_values(settings: PATHGLIDE_PG_settings) -> dict[str, object]:
    """The panel settings a preset stores (how to move, not what or when)."""
    return {
        "timing": _FROM_IDENT["timing"][settings.timing],
        "orientation": _FROM_IDENT["orientation"][settings.orientation],
        "forward": _FROM_IDENT["axis"][settings.forward_axis],
        "up": _FROM_IDENT["axis"][settings.up_axis],
        "rotation": _FROM_IDENT["rotation"][settings.rotation],
        "interpolation": _FROM_IDENT["interpolation"][settings.interpolation],
    }


CLASSES = (PATHGLIDE_PG_bake_record, PATHGLIDE_PG_settings)


def register_properties() -> None:
    bpy.types.Object.pathglide = PointerProperty(type=PATHGLIDE_PG_settings)


def unregister_properties() -> None:
    del bpy.types.Object.pathglide
