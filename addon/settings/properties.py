"""Per-object Pathglide settings (``object.pathglide``) and the bake record.

Settings live on each object, so a scene with many followers keeps -- and re-bakes --
each one's own path, timing and orientation.  The properties that show one bake option
as it is (a switch, a choice) are made from the option schema by :func:`panel_property`;
the others are declared here, and ``tests/blender/front_ends/test_schema_front_ends.py`` holds them to
the schema.  Their conversion to and from bake options is :mod:`.options`.
"""

from __future__ import annotations

import json
import math
from collections.abc import Sequence
from typing import Any

import bpy
from bpy.props import (
    BoolProperty,
    CollectionProperty,
    EnumProperty,
    FloatProperty,
    FloatVectorProperty,
    IntProperty,
    PointerProperty,
    StringProperty,
)

from ...core.requests.options import OPTIONS
from ...core.requests.schema import Option
from ...core.requests.values import Choice, Number, Switch, Whole
from ...core.timing import TIMINGS, timing_names
from ..compat import pointer_poll
from ..scene.paths import PATH_OBJECT_TYPES
from .orientation import (
    BASE_ITEMS,
    OBJECT_AXIS_ITEMS,
    ORIENTATION_ITEMS,
    QUATERNION_ITEMS,
    TILT_ITEMS,
    UP_KIND_ITEMS,
    axis_ident,
)


def _ident(name: str) -> str:
    """Core names to Blender enum identifiers: ``"look-at"`` -> ``"LOOK_AT"``."""
    return name.upper().replace("-", "_")


def _timing_label(name: str) -> str:
    return name.replace("-in-out", " In-Out").replace("-", " ").title().replace("In-Out", "In-Out")


TIMING_ITEMS = [
    (_ident(name), _timing_label(name), TIMINGS.entry(name).description)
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
JOIN_ITEMS = [
    ("KEEP", "Keep", "Each segment exact on its own path; position and speed may jump where one meets the next"),
    ("BLEND", "Blend", "Blend this bake's first frames into the segment that ends on the frame before it: position "
     "and velocity continuous at the join"),
]
LOOK_AT_KIND_ITEMS = [
    ("OBJECT", "Object", "Look at an object (followed as it moves)"),
    ("POINT", "Point", "Look at a fixed point in world space"),
]

FROM_IDENT = {
    "timing": {_ident(name): name for name in timing_names()},
    "axis": {"AUTO": "AUTO", **{axis_ident(a): a for a in _AXES}},
    "family": {ident: ident.lower().replace("_", "-") for ident, _, _ in FAMILY_ITEMS},
    "parameterisation": {"CENTRIPETAL": "centripetal", "CHORDAL": "chordal", "UNIFORM": "uniform"},
}
TO_IDENT = {kind: {v: k for k, v in table.items()} for kind, table in FROM_IDENT.items()}


def tooltip(option: Option) -> str:
    """An option's help as a tooltip sentence."""
    text = option.help[:1].upper() + option.help[1:]
    return text + (f" ({option.unit})" if option.unit else "")


def panel_property(name: str, items: list[tuple[str, str, str]] | None = None) -> Any:
    """The panel property of a bake option, made from its schema entry (label, tooltip,
    default); ``items`` gives an enum's labels and tooltips, in the choices' order."""
    option = OPTIONS[name]
    default = OPTIONS.defaults[name]
    common: dict[str, Any] = {"name": option.title, "description": tooltip(option)}
    if isinstance(option.value, Switch):
        return BoolProperty(default=bool(default), **common)
    if isinstance(option.value, Whole) and option.value.minimum is not None:
        return IntProperty(default=int(default), min=option.value.minimum, **common)
    if isinstance(option.value, Number) and option.value.minimum is not None:
        return FloatProperty(default=float(default), min=option.value.minimum, **common)
    if isinstance(option.value, Choice):
        choices = option.value.choices
        entries = items or [(c.upper(), c.title(), c) for c in choices]
        if [e[0] for e in entries] != [c.upper() for c in choices]:
            raise ValueError(f"the panel's items for {name!r} must be the choices {choices}")
        return EnumProperty(items=entries, default=str(default).upper(), **common)
    raise TypeError(f"{name!r} ({type(option.value).__name__}) is declared in the panel by hand")


def generated_values(settings: Any) -> dict[str, Any]:
    """The bake options whose panel properties :func:`panel_property` made, read from the panel."""
    out: dict[str, Any] = {}
    for option in OPTIONS:
        if option.generated:
            value = getattr(settings, str(option.panel))
            if isinstance(option.value, Choice):
                value = option.value.choices[[c.upper() for c in option.value.choices].index(value)]
            out[option.name] = value
    return out


def set_generated_values(settings: Any, values: dict[str, Any]) -> None:
    """Show bake options in the panel properties :func:`panel_property` made."""
    for name, value in values.items():
        option = OPTIONS[name]
        assert option.generated, f"{name!r} has a panel property written by hand"
        setattr(settings, str(option.panel), str(value).upper() if isinstance(option.value, Choice) else value)


def is_path_object(_self: bpy.types.PropertyGroup, obj: bpy.types.Object) -> bool:
    """The panel's path picker offers what the bake can follow: curves, Curves, mesh chains."""
    return obj.type in PATH_OBJECT_TYPES


class PATHGLIDE_PG_bake_segment(bpy.types.PropertyGroup):
    """One bake of an object (or of one of its bones) over one frame range: a segment.

    An object's bakes over frame ranges that do not overlap are kept side by side, each
    with the keys it wrote, the user's keys it replaced and the options it was baked
    with (so it can be re-baked and cleared on its own); see ``addon/bake/segments.py``.
    No methods here (see :class:`PATHGLIDE_PG_bake_record`); the helpers are module functions.
    """

    bone: StringProperty(
        name="Bone", description="The pose bone the segment moves; empty for the object itself"
    )
    frame_start: IntProperty(name="Start", description="First frame the segment's keys are on")
    frame_end: IntProperty(name="End", description="Last frame the segment's keys are on")
    channels_json: StringProperty(
        name="Channels", options={"HIDDEN"}, description='Channels written, as JSON rows ["location", 0]'
    )
    action_name: StringProperty(name="Action", description="Action the keys were written into")
    slot_identifier: StringProperty(name="Slot", description="Action slot the keys were written into (4.4+)")
    created_action: BoolProperty(name="Created Action", description="A bake of this object created the action")
    held_keys_json: StringProperty(
        name="Held Keys", options={"HIDDEN"},
        description="The user's keys the segment replaced (Replace Keys), held exactly so Clear Bake puts them back",
    )
    options_json: StringProperty(
        name="Options", options={"HIDDEN"},
        description="The options the segment was baked with, as a shot file's [[bake]] table holds them (JSON)",
    )
    path_name: StringProperty(name="Path", description="What the segment followed, as the report names it")
    formation_rank: IntProperty(name="Place in Formation", description="0 for the lead, k for the k-th follower")
    formation_count: IntProperty(name="Formation", default=1, description="Objects baked together with it")
    formation_lead: StringProperty(name="Lead", description="The lead of its formation")
    serial: IntProperty(name="Bake Number", description="Which bake of the object wrote it (the latest is the largest)")
    motion_object: PointerProperty(
        name="Show Motion", type=bpy.types.Object,
        description="The helper object showing the segment's motion (Show Motion); it goes with the segment",
    )


class PATHGLIDE_PG_bone_static(bpy.types.PropertyGroup):
    """A baked pose bone's rotation mode and static transform from before its first bake.

    Kept in ``object.pathglide.record.bones`` while the bone has segments and put back
    by Clear Bake of its last one (``addon/bake/bone.py``).  Pose channels are float32,
    as these properties are: they come back exactly.  No methods (see
    :class:`PATHGLIDE_PG_bake_record`).
    """

    bone: StringProperty(name="Bone", description="The pose bone")
    rotation_mode: StringProperty(name="Rotation Mode")
    location: FloatVectorProperty(size=3)
    rotation_quaternion: FloatVectorProperty(size=4, default=(1.0, 0.0, 0.0, 0.0))
    rotation_euler: FloatVectorProperty(size=3)
    rotation_axis_angle: FloatVectorProperty(size=4, default=(0.0, 0.0, 1.0, 0.0))


class PATHGLIDE_PG_bake_record(bpy.types.PropertyGroup):
    """What an object's bakes changed besides their segments' keys, and the last bake's figures.

    ``is_baked`` is true while the object has segments (``object.pathglide.segments``).
    The static values are those from before the first bake, restored when the last
    segment is cleared.  The fields marked *before segments* are how a file saved
    before segments existed holds its one bake; :func:`~..bake.segments.adopt_legacy`
    turns them into a segment when the object is next baked or cleared.

    No methods here: on Blender 4.2 a property group with Python methods, nested in
    another through a PointerProperty, crashes the process at exit (measured with the
    bpy wheel, even after unregistering); the helpers are module functions below.
    """

    is_baked: BoolProperty(name="Baked", default=False)
    created_animation_data: BoolProperty(
        name="Created Animation Data", description="The object had no animation data before the first bake"
    )
    previous_rotation_mode: StringProperty(name="Previous Rotation Mode")
    # Static values from before the first bake, restored by Clear Bake (evaluating the
    # baked animation overwrites them).
    previous_location: FloatVectorProperty(size=3)
    previous_rotation_quaternion: FloatVectorProperty(size=4, default=(1.0, 0.0, 0.0, 0.0))
    previous_rotation_euler: FloatVectorProperty(size=3)
    previous_rotation_axis_angle: FloatVectorProperty(size=4, default=(0.0, 0.0, 1.0, 0.0))
    bones: CollectionProperty(
        type=PATHGLIDE_PG_bone_static,
        description="Baked pose bones' rotation modes and static transforms from before their first bakes",
    )
    muted_constraint: StringProperty(
        name="Muted Constraint",
        description="The Follow Path constraint a bake adopted and muted; Clear Bake of the object's last segment unmutes it",
    )
    # What the panel shows about the last bake (the report's figures and warnings).
    max_angular_velocity: FloatProperty(name="Fastest Turn", description="Degrees per second")
    max_angular_velocity_frame: IntProperty(name="Fastest Turn Frame")
    warnings_json: StringProperty(name="Warnings", description="The last bake's warnings, as JSON")
    bakes: IntProperty(name="Bakes", description="Bakes of the object so far (numbers its segments)")
    # Before segments: the one bake a file saved by Pathglide 0.1 holds.
    frame_start: IntProperty(name="Baked Start")
    frame_end: IntProperty(name="Baked End")
    channels: StringProperty(
        name="Baked Channels", description='Channels written, e.g. "location:0,1,2;rotation_quaternion:0,1,2,3"'
    )
    action_name: StringProperty(name="Action", description="Action the keys were written into")
    slot_identifier: StringProperty(name="Slot", description="Action slot the keys were written into (4.4+)")
    created_action: BoolProperty(name="Created Action", description="The bake created the action")
    held_keys_json: StringProperty(
        name="Held Keys", options={"HIDDEN"},
        description="The user's keys a bake replaced (Replace Keys), held exactly so Clear Bake puts them back",
    )


def record_channels(record: PATHGLIDE_PG_bake_record) -> list[tuple[str, int]]:
    """The channels a bake record from before segments lists, as (data_path, index) pairs."""
    out: list[tuple[str, int]] = []
    for part in filter(None, record.channels.split(";")):
        path, _, indices = part.rpartition(":")
        out.extend((path, int(i)) for i in indices.split(",") if i)
    return out


def segment_channels(segment: PATHGLIDE_PG_bake_segment) -> list[tuple[str, int]]:
    """The channels a segment wrote, as (data_path, index) pairs."""
    return [(str(path), int(index)) for path, index in json.loads(segment.channels_json or "[]")]


def set_segment_channels(segment: PATHGLIDE_PG_bake_segment, paths: Sequence[tuple[str, int]]) -> None:
    """Store (data_path, index) pairs in a segment (JSON: a bone's name may hold any character)."""
    segment.channels_json = json.dumps([[path, int(index)] for path, index in paths])


class PATHGLIDE_PG_settings(bpy.types.PropertyGroup):
    """How one object travels along its path."""

    path: PointerProperty(
        name="Path", type=bpy.types.Object, description="The curve, Curves object or mesh edge chain to travel along",
        **pointer_poll(is_path_object),
    )
    spline: IntProperty(
        name="Spline", min=0, default=0, description="Which spline of the curve to follow (0 is the first)"
    )
    join_splines: panel_property("join_splines")
    fit_file: StringProperty(
        name="Fit to Track", subtype="FILE_PATH",
        description="No path: fit a path and its timing to a measured track instead (a GPX file, or a CSV of "
        "t,x,y,z in seconds and world space), split at its gaps, its glitches left out",
    )
    fit_gaps: panel_property("fit_gaps", items=[
        ("BRIDGE", "Bridge", "Keep moving over a gap, at a constant speed"),
        ("HOLD", "Hold", "Wait where the recording stopped, then cross the gap at the track's speed"),
    ])
    fit_keep_glitches: panel_property("fit_keep_glitches")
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
    seam: FloatProperty(
        name="Seam", default=0.0, min=0.0, max=0.999999, subtype="FACTOR",
        description="Rotation-minimising frame on a closed path: where it starts from the up reference and its "
        "closing twist is spread from, as a fraction of the length from the path's start",
    )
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
    rotation: panel_property("rotation", items=ROTATION_ITEMS)
    interpolation: panel_property("interpolation", items=INTERPOLATION_ITEMS)
    step: panel_property("step")
    use_key_tolerance: BoolProperty(
        name="Keys Within Tolerance", default=False,
        description="Instead of a key per frame, the fewest Bézier keys within Key Tolerance of the exact motion "
        "(and Angle Tolerance of its rotation) at every frame and sub-frame",
    )
    key_tolerance: FloatProperty(
        name="Key Tolerance", default=1e-3, min=1e-9, precision=6, unit="LENGTH",
        description=tooltip(OPTIONS["key_tolerance"]),
    )
    angle_tolerance: FloatProperty(
        name="Angle Tolerance", default=0.05, min=1e-6, max=89.9, precision=4,
        description=tooltip(OPTIONS["angle_tolerance"]),
    )
    spacing: panel_property("spacing")
    stagger: panel_property("stagger")
    offset: panel_property("offset")
    laps: panel_property("laps")
    cycle: panel_property("cycle")
    turn_warning: panel_property("turn_warning")
    replace: panel_property("replace")
    join: panel_property("join", items=JOIN_ITEMS)
    blend_frames: panel_property("blend_frames")
    show_motion: panel_property("show_motion")
    motion_marks: panel_property("motion_marks")
    record: PointerProperty(type=PATHGLIDE_PG_bake_record)
    segments: CollectionProperty(type=PATHGLIDE_PG_bake_segment)


CLASSES = (PATHGLIDE_PG_bake_segment, PATHGLIDE_PG_bone_static, PATHGLIDE_PG_bake_record, PATHGLIDE_PG_settings)


def settings_of(obj: bpy.types.Object) -> PATHGLIDE_PG_settings:
    """``obj.pathglide``: the object's Pathglide settings, typed."""
    return obj.pathglide  # type: ignore[attr-defined]  # added by register_properties(), unknown to the bpy stubs


def has_path(obj: bpy.types.Object) -> bool:
    """Whether the panel says what the object travels: a path, or a track to fit."""
    settings = settings_of(obj)
    return settings.path is not None or bool(settings.fit_file.strip())


# Blender adds a property to one of its own types by assigning to the type, which the
# bpy stubs do not declare.
def register_properties() -> None:
    # (The stubs also say PointerProperty returns None; it returns the property's definition.)
    bpy.types.Object.pathglide = PointerProperty(type=PATHGLIDE_PG_settings)  # type: ignore[attr-defined,func-returns-value]


def unregister_properties() -> None:
    del bpy.types.Object.pathglide  # type: ignore[attr-defined]
