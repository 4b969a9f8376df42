"""Per-object Pathglide settings (``object.pathglide``) and the bake record.

Settings live on each object, so a scene with many followers keeps -- and re-bakes --
each one's own path, timing and orientation.  This module is the one place where the
panel's properties are converted to and from :class:`~..core.options.BakeOptions`.
"""

from __future__ import annotations

import json
import math

import bpy
import numpy as np
from bpy.props import (
    BoolProperty,
    EnumProperty,
    FloatProperty,
    FloatVectorProperty,
    IntProperty,
    PointerProperty,
    StringProperty,
)

from ..core.errors import InvalidParameterError
from ..core.interpolation import family_from_text
from ..core.options import BakeOptions
from ..core.options_text import parse_choice
from ..core.orientation import PLACEHOLDER_KEYS, Orientation
from ..core.timing import TIMINGS, timing_names
from .compat import pointer_poll
from .orientation_ui import (
    BASE_ITEMS,
    OBJECT_AXIS_ITEMS,
    ORIENTATION_ITEMS,
    QUATERNION_ITEMS,
    TILT_ITEMS,
    UP_KIND_ITEMS,
    apply_orientation,
    apply_orientation_spec,
    axis_ident,
    orientation_text_for_preset,
    orientation_values,
)


def _ident(name: str) -> str:
    """Core names to Blender enum identifiers: ``"look-at"`` -> ``"LOOK_AT"``."""
    return name.upper().replace("-", "_")


def _timing_label(name: str) -> str:
    return name.replace("-in-out", " In-Out").replace("-", " ").title().replace("In-Out", "In-Out")


TIMING_ITEMS = [
    (_ident(name), _timing_label(name), TIMINGS[name].description if name in TIMINGS else f"Blender's {_timing_label(name)} easing")
    for name in timing_names()
]
TIMING_SOURCE_ITEMS = [
    ("FUNCTION", "Function", "A distance-time function with parameters"),
    ("KEYS", "Keys", "Keys (t, s[, v[, a]]) or a velocity sketch (t, v), from a preset or a CSV file"),
    ("DRAWN", "Drawn Curve", "A distance-time curve you draw"),
]
KEYS_KIND_ITEMS = [
    ("DISTANCE", "Distance Keys", "Keys of distance (t, s[, v[, a]])"),
    ("VELOCITY", "Velocity Sketch", "Velocity keys (t, v), scaled to cover the whole path"),
]
_AXES = ("+X", "+Y", "+Z", "-X", "-Y", "-Z")
AXIS_ITEMS = [("AUTO", "Auto", "Cameras and lights: -Z forward, +Y up. Other objects: +Y forward, +Z up")] + [
    (axis_ident(a), a, f"Local {a} axis") for a in _AXES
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
    "timing": {_ident(name): name for name in timing_names()},
    "axis": {"AUTO": "AUTO", **{axis_ident(a): a for a in _AXES}},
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
    previous_rotation_axis_angle: FloatVectorProperty(size=4, default=(0.0, 0.0, 1.0, 0.0))
    held_keys_json: StringProperty(
        name="Held Keys", options={"HIDDEN"},
        description="The user's keys a bake replaced (Replace Keys), held exactly so Clear Bake puts them back",
    )
    # What the panel shows about the last bake (the report's figures and warnings).
    max_angular_velocity: FloatProperty(name="Fastest Turn", description="Degrees per second")
    max_angular_velocity_frame: IntProperty(name="Fastest Turn Frame")
    warnings_json: StringProperty(name="Warnings", description="The last bake's warnings, as JSON")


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
    timing_source: EnumProperty(
        name="Timing", items=TIMING_SOURCE_ITEMS, default="FUNCTION",
        description="Where the distance-time curve comes from",
    )
    timing: EnumProperty(
        name="Function", items=TIMING_ITEMS, default="SINE",
        description="How the speed changes along the path",
    )
    timing_k1: FloatProperty(name="Ease In Until", default=0.2, min=0.001, max=0.999,
                             description="Sine cruise: end of the ease in (k1), as a fraction of the time")
    timing_k2: FloatProperty(name="Ease Out From", default=0.8, min=0.001, max=0.999,
                             description="Sine cruise: start of the ease out (k2)")
    timing_t1: FloatProperty(name="Accelerate Until", default=0.25, min=0.001, max=0.999,
                             description="Parabolic: end of the constant acceleration (t1)")
    timing_t2: FloatProperty(name="Decelerate From", default=0.75, min=0.001, max=0.999,
                             description="Parabolic: start of the constant deceleration (t2)")
    timing_overshoot: FloatProperty(name="Overshoot", default=1.70158, min=0.0, soft_max=5.0,
                                    description="Back easing: how far past the end it goes (Blender's Back)")
    timing_amplitude: FloatProperty(name="Amplitude", default=0.0, min=0.0, soft_max=2.0,
                                    description="Elastic easing: amplitude as a fraction of the distance (0: Blender's default)")
    timing_period: FloatProperty(name="Period", default=0.0, min=0.0, soft_max=1.0,
                                 description="Elastic easing: period as a fraction of the duration (0: Blender's default)")
    timing_keys_kind: EnumProperty(name="Keys", items=KEYS_KIND_ITEMS, default="DISTANCE")
    timing_keys_json: StringProperty(
        name="Keys Data", default="", options={"HIDDEN"},
        description="The keys, as JSON rows (set by presets, CSV import and fits)",
    )
    timing_curve: PointerProperty(
        name="Timing Curve", type=bpy.types.NodeTree,
        description="Hidden node group whose float curve is the drawn distance-time curve",
    )
    orientation: EnumProperty(name="Orientation", items=ORIENTATION_ITEMS, default="TANGENT")
    look_at_kind: EnumProperty(name="Target", items=LOOK_AT_KIND_ITEMS, default="OBJECT")
    look_at_object: PointerProperty(name="Target Object", type=bpy.types.Object, description="Object to look at")
    look_at_point: FloatVectorProperty(name="Target Point", size=3, subtype="TRANSLATION")
    look_along: BoolProperty(
        name="Travel the Curve", default=False,
        description="The centre of interest travels the target curve, at the same fraction of its length as the "
        "object along its path",
    )
    near: FloatProperty(
        name="Warn Closer Than", default=0.0, min=0.0, subtype="DISTANCE",
        description="Warn when the centre of interest comes closer than this (0: 2% of the path length)",
    )
    ahead: FloatProperty(
        name="Look Ahead", default=0.0, min=0.0, subtype="DISTANCE",
        description="Distance along the path to the look-ahead point (0: 10% of the path length; past the end the "
        "path continues along its end tangent)",
    )
    ahead_points: IntProperty(
        name="Points Averaged", default=1, min=1, max=1000, soft_max=32,
        description="Average this many look-ahead points to steady a shaking camera (too many makes it static)",
    )
    ahead_spacing: FloatProperty(
        name="Spacing", default=0.0, min=0.0, subtype="DISTANCE",
        description="Distance between the averaged points (0: spread over the look-ahead distance)",
    )
    up_kind: EnumProperty(name="Up", items=UP_KIND_ITEMS, default="WORLD")
    up_vector: FloatVectorProperty(name="Up Direction", size=3, default=(0.0, 0.0, 1.0), subtype="DIRECTION")
    up_object: PointerProperty(name="Up Object", type=bpy.types.Object, description="Object that gives up")
    up_object_axis: EnumProperty(name="Up Object Axis", items=OBJECT_AXIS_ITEMS, default="POS_Z")
    roll: FloatProperty(
        name="Roll", default=0.0, subtype="ANGLE",
        description="Constant roll about the forward direction (positive: clockwise seen from behind, as curve tilt)",
    )
    roll_keys_json: StringProperty(name="Roll Keys", default="", options={"HIDDEN"},
                                   description="Roll keys (x, degrees) as JSON rows")
    roll_by: EnumProperty(
        name="Roll Keys By",
        items=[("TIME", "Time", "Roll keys at normalised time"), ("DISTANCE", "Distance", "Roll keys at normalised distance")],
        default="TIME",
    )
    tilt_mode: EnumProperty(name="Curve Tilt", items=TILT_ITEMS, default="AUTO")
    bank: FloatProperty(
        name="Bank", default=0.0, soft_min=-2.0, soft_max=2.0,
        description="Bank into turns from curvature and actual speed (1: a coordinated turn, atan(v²κ/g)); "
        "negative banks away from the turn",
    )
    bank_limit: FloatProperty(name="Bank Limit", default=math.radians(60.0), min=math.radians(0.1),
                              max=math.radians(90.0), subtype="ANGLE", description="Largest bank angle")
    bank_smooth: FloatProperty(name="Bank Smoothing", default=0.0, min=0.0, soft_max=24.0,
                               description="Smooth the bank over this many frames (Gaussian standard deviation)")
    gravity: FloatProperty(name="Gravity", default=9.81, min=0.001, description="g in scene units per second²")
    keys_object: PointerProperty(
        name="Keys From", type=bpy.types.Object,
        description="Object whose keyed rotations are the orientation keys (key an empty at a few frames)",
    )
    keys_json: StringProperty(
        name="Orientation Keys", default="", options={"HIDDEN"},
        description="Orientation keys given as rows (at, w, x, y, z) by a script, the command line or a spec, as JSON",
    )
    keys_by: EnumProperty(
        name="Keys At",
        items=[("FRAME", "Frames", "Keys at frame numbers"), ("DISTANCE", "Distances", "Keys at distances along the path")],
        default="FRAME",
    )
    keys_interp: EnumProperty(name="Interpolation", items=QUATERNION_ITEMS, default="BEZIER")
    keys_base: EnumProperty(name="Path Frame", items=BASE_ITEMS, default="TANGENT")
    keys_relative: BoolProperty(name="Relative to Path", default=False,
                                description="The keys are rotations relative to the path frame and ride along with it")
    keys_blend: FloatProperty(name="Blend with Path", default=0.0, min=0.0, max=1.0,
                              description="0: the keys alone, 1: the path frame alone")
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
    path = settings.path
    return BakeOptions(
        path=path.name if path is not None else None,
        spline=None if settings.join_splines else int(settings.spline),
        join_splines=bool(settings.join_splines),
        family=family_text(settings) if path is not None and path.type == "MESH" else None,
        frames=None if settings.use_scene_range else (int(settings.frame_start), int(settings.frame_end)),
        **timing_values(settings),
        **orientation_values(settings),
        forward_axis=_FROM_IDENT["axis"][settings.forward_axis],
        up_axis=_FROM_IDENT["axis"][settings.up_axis],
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
    apply_timing_values(settings, {
        "timing": options.timing, "timing_keys": options.timing_keys, "velocity_keys": options.velocity_keys,
    })
    apply_orientation(settings, options, target)
    settings.forward_axis = _TO_IDENT["axis"][options.forward_axis]
    settings.up_axis = _TO_IDENT["axis"][options.up_axis]
    settings.rotation = _TO_IDENT["rotation"][options.rotation]
    settings.interpolation = _TO_IDENT["interpolation"][options.interpolation]


def preset_values_to_settings(settings: PATHGLIDE_PG_settings, values: dict[str, object]) -> None:
    """Apply a preset's values (core names) to the panel settings."""
    if any(k in values for k in ("timing", "timing_keys", "velocity_keys")):
        apply_timing_values(settings, values)
    if "orientation" in values or "roll_keys" in values:
        keys = values.get("roll_keys")
        rows = tuple(tuple(float(x) for x in r) for r in keys) if keys else None  # type: ignore[union-attr]
        text = str(values.get("orientation", "tangent"))
        dummy = PLACEHOLDER_KEYS if text.split(":")[0].strip() == "keys" else None
        apply_orientation_spec(settings, Orientation.from_text(text, roll_keys=rows, keys=dummy))
        settings.roll_keys_json = json.dumps([list(r) for r in rows]) if rows else ""
    if "forward_axis" in values:
        settings.forward_axis = _TO_IDENT["axis"][str(values["forward_axis"]).upper()]
    if "up_axis" in values:
        settings.up_axis = _TO_IDENT["axis"][str(values["up_axis"]).upper()]
    if "rotation" in values:
        settings.rotation = _TO_IDENT["rotation"][str(values["rotation"])]
    if "interpolation" in values:
        settings.interpolation = _TO_IDENT["interpolation"][str(values["interpolation"])]


def settings_to_preset_values(settings: PATHGLIDE_PG_settings) -> dict[str, object]:
    """The panel settings a preset stores (how to move, not what or when)."""
    return {
        **{k: v for k, v in timing_values(settings).items() if v is not None},
        **orientation_text_for_preset(settings),
        "forward_axis": _FROM_IDENT["axis"][settings.forward_axis],
        "up_axis": _FROM_IDENT["axis"][settings.up_axis],
        "rotation": _FROM_IDENT["rotation"][settings.rotation],
        "interpolation": _FROM_IDENT["interpolation"][settings.interpolation],
    }


# ---------------------------------------------------------------------------- timing
_TIMING_PARAMS = {
    "sine-cruise": (("k1", "timing_k1"), ("k2", "timing_k2")),
    "parabolic": (("t1", "timing_t1"), ("t2", "timing_t2")),
}


def _param_props(name: str) -> tuple[tuple[str, str], ...]:
    if name in _TIMING_PARAMS:
        return _TIMING_PARAMS[name]
    if name.startswith("back-"):
        return (("overshoot", "timing_overshoot"),)
    if name.startswith("elastic-"):
        return (("amplitude", "timing_amplitude"), ("period", "timing_period"))
    return ()


def timing_parameter_props(settings: PATHGLIDE_PG_settings) -> list[str]:
    """Property names of the chosen function's parameters (for the panel)."""
    return [prop for _, prop in _param_props(_FROM_IDENT["timing"][settings.timing])]


#: Samples taken of a drawn timing curve (a shape-preserving cubic runs through them).
DRAWN_SAMPLES = 65


def drawn_curve_node(settings: PATHGLIDE_PG_settings) -> bpy.types.Node | None:
    tree = settings.timing_curve
    if tree is None:
        return None
    return next((n for n in tree.nodes if n.bl_idname == "ShaderNodeFloatCurve"), None)


def timing_values(settings: PATHGLIDE_PG_settings) -> dict[str, object]:
    """The panel's timing as BakeOptions fields: ``timing``, ``timing_keys``, ``velocity_keys``.

    Raises
    ------
    InvalidParameterError
        Keys that are not valid JSON rows, or a drawn curve that was never made.
    """
    source = settings.timing_source
    if source == "FUNCTION":
        name = _FROM_IDENT["timing"][settings.timing]
        params = {key: getattr(settings, prop) for key, prop in _param_props(name)}
        # Blender stores these as float32: seven digits say all they hold.
        text = name + (":" + ",".join(f"{k}={v:.7g}" for k, v in params.items()) if params else "")
        return {"timing": text, "timing_keys": None, "velocity_keys": None}
    if source == "KEYS":
        try:
            rows = tuple(tuple(float(x) for x in row) for row in json.loads(settings.timing_keys_json or "[]"))
        except (ValueError, TypeError):
            raise InvalidParameterError("The timing keys are not readable; import them again.", "timing_keys") from None
        if not rows:
            raise InvalidParameterError("There are no timing keys: apply a timing preset or import a CSV file.", "timing_keys")
        kind = "velocity_keys" if settings.timing_keys_kind == "VELOCITY" else "timing_keys"
        return {"timing": "sine", "timing_keys": None, "velocity_keys": None, kind: rows}
    node = drawn_curve_node(settings)
    if node is None:
        raise InvalidParameterError("There is no drawn timing curve yet: press Draw Timing Curve.", "timing")
    mapping = node.mapping
    mapping.initialize()
    curve = mapping.curves[0]
    t = np.linspace(0.0, 1.0, DRAWN_SAMPLES)
    s = [mapping.evaluate(curve, float(x)) for x in t]
    return {"timing": "sine", "timing_keys": tuple(zip(t.tolist(), s)), "velocity_keys": None}


def apply_timing_values(settings: PATHGLIDE_PG_settings, values: dict[str, object]) -> None:
    """Set the panel's timing from BakeOptions fields (a preset, a finished bake)."""
    keys = values.get("timing_keys")
    velocity = values.get("velocity_keys")
    if keys is not None or velocity is not None:
        settings.timing_keys_kind = "VELOCITY" if velocity is not None else "DISTANCE"
        settings.timing_keys_json = json.dumps([list(map(float, row)) for row in (velocity if velocity is not None else keys)])
        settings.timing_source = "KEYS"
        return
    text = values.get("timing")
    if text is None:
        return
    name, params = parse_choice(str(text), "timing")
    if name not in _TO_IDENT["timing"]:
        return  # a factory timing preset named as a timing: keep the panel as it is
    settings.timing = _TO_IDENT["timing"][name]
    for key, prop in _param_props(name):
        if key in params:
            setattr(settings, prop, float(params[key]))
    settings.timing_source = "FUNCTION"


CLASSES = (PATHGLIDE_PG_bake_record, PATHGLIDE_PG_settings)


def register_properties() -> None:
    bpy.types.Object.pathglide = PointerProperty(type=PATHGLIDE_PG_settings)


def unregister_properties() -> None:
    del bpy.types.Object.pathglide
