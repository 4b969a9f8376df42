"""The panel's orientation and camera settings: their choices, and their conversion to
and from bake options."""

from __future__ import annotations

import json
import math
from typing import Any

import bpy

from ...core.orientation import ORIENTATIONS, Orientation
from ...core.orientation.up import UpReference, parse_up
from ...core.requests.options import BakeOptions
from ..scene.surfaces import surface_of_up, surface_up

ORIENTATION_ITEMS = [
    ("TANGENT", "Tangent", "Face along the path with world up and the curve's tilt (Follow Path with Z-Up twist)"),
    ("FIXED_UP", "Fixed Up", "Face along the path, up as close as possible to a fixed direction or object"),
    ("FRENET", "Frenet", "The path's Frenet frame: up points away from the centre of each turn"),
    ("RMF", "Rotation Minimising", "Face along the path with no spin about it (no flips, no twist on straights)"),
    ("LOOK_AT", "Look At", "Face a centre of interest: a point, an object, or a point travelling a curve"),
    ("LOOK_AHEAD", "Look Ahead", "Face a point further along the path (averaged over several points to steady it)"),
    ("KEYS", "Orientation Keys", "Interpolate orientations keyed on another object, optionally on top of a path frame"),
]


UP_KIND_ITEMS = [
    ("WORLD", "World Z", "Up is world +Z"),
    ("VECTOR", "Direction", "Up is a fixed world direction"),
    ("OBJECT", "Towards Object", "Up points towards an object (or, for a curve, towards its point at the same fraction)"),
    ("OBJECT_AXIS", "Object Axis", "Up is an axis of an object, followed as it turns"),
    ("SURFACE", "Surface Normal", "Up is the normal of a mesh or NURBS surface under the object (smooth across "
     "faces): it rides the surface upright"),
]


TILT_ITEMS = [
    ("AUTO", "Method Default", "Tangent follows the curve's tilt, the other methods ignore it"),
    ("FOLLOW", "Follow", "Add the curve's tilt as roll"),
    ("IGNORE", "Ignore", "Do not use the curve's tilt"),
]


QUATERNION_ITEMS = [
    ("BEZIER", "Bézier", "De Casteljau with slerp: smooth through every key, even unevenly spaced ones"),
    ("SQUAD", "Squad", "Shoemake's spherical quadrangle: smooth through the keys"),
    ("SLERP", "Slerp", "Constant angular velocity between keys (turns sharply at them)"),
    ("NLERP", "Nlerp", "Normalised linear interpolation (fast, nearly slerp for close keys)"),
]


BASE_ITEMS = [
    ("TANGENT", "Tangent", "Keys ride on / blend with the tangent frame (Follow Path-like)"),
    ("FIXED_UP", "Fixed Up", "Keys ride on / blend with the fixed-up frame"),
    ("FRENET", "Frenet", "Keys ride on / blend with the Frenet frame"),
    ("RMF", "Rotation Minimising", "Keys ride on / blend with the rotation-minimising frame"),
]


AXIS_NAMES = ("+X", "+Y", "+Z", "-X", "-Y", "-Z")


def axis_ident(axis: str) -> str:
    """Axis names to Blender enum identifiers: ``"+Y"`` -> ``"POS_Y"``."""
    return ("POS_" if axis[0] == "+" else "NEG_") + axis[1]


OBJECT_AXIS_ITEMS = [(axis_ident(a), a, f"The object's local {a} axis") for a in AXIS_NAMES]


def _method(ident: str) -> str:
    return ident.lower().replace("_", "-")


def _ident(name: str) -> str:
    return name.upper().replace("-", "_")


def _float32(value: float) -> float:
    """A panel float as the number it means (float32 holds seven significant digits)."""
    return float(f"{value:.7g}")


def orientation_values(settings: Any) -> dict[str, Any]:
    """The panel's orientation as typed BakeOptions fields.

    ``orientation`` (an :class:`~...core.orientation.Orientation`), ``look_at``,
    ``up``, ``roll_keys``, ``orientation_keys`` and ``orientation_keys_object``;
    parameters are given only where they differ from the method's defaults, and
    values that do not apply to the method are left out, so the options stay valid.
    """
    method = _method(settings.orientation)
    params: dict[str, Any] = {}
    if settings.roll:
        params["roll"] = _float32(math.degrees(settings.roll))
    if settings.roll_keys_json:
        params["roll_by"] = settings.roll_by.lower()
    if settings.bank:
        params["bank"] = _float32(settings.bank)
        params["bank_limit"] = _float32(math.degrees(settings.bank_limit))
        if settings.bank_smooth:
            params["bank_smooth"] = _float32(settings.bank_smooth)
        params["gravity"] = _float32(settings.gravity)
    if settings.tilt_mode != "AUTO":
        params["tilt"] = settings.tilt_mode == "FOLLOW"
    if method == "rmf" and settings.seam:
        params["seam"] = _float32(settings.seam)
    look_at: Any = None
    if method in ("look-at", "look-ahead") and settings.near > 0:
        params["near"] = _float32(settings.near)
    if method == "look-at":
        if settings.look_at_kind == "POINT":
            look_at = tuple(float(c) for c in settings.look_at_point)
        elif settings.look_at_object is not None:
            look_at = settings.look_at_object.name
            if settings.look_along and settings.look_at_object.type in ("CURVE", "CURVES"):
                params["along"] = True
    elif method == "look-ahead":
        if settings.ahead:
            params["ahead"] = _float32(settings.ahead)
        if settings.ahead_points > 1:
            params["points"] = int(settings.ahead_points)
            if settings.ahead_spacing > 0:
                params["spacing"] = _float32(settings.ahead_spacing)
    keys_object = None
    keys_rows = None
    if method == "keys":
        params["interp"] = settings.keys_interp.lower()
        if settings.keys_by != "FRAME":
            params["by"] = settings.keys_by.lower()
        params["base"] = _method(settings.keys_base)
        if settings.keys_relative:
            params["relative"] = True
        if settings.keys_blend:
            params["blend"] = _float32(settings.keys_blend)
        if settings.keys_object is not None:
            keys_object = settings.keys_object.name
        elif settings.keys_json:
            keys_rows = tuple(tuple(float(x) for x in row) for row in json.loads(settings.keys_json))
    up: UpReference | None = None
    if settings.up_kind == "VECTOR":
        up = parse_up(tuple(float(c) for c in settings.up_vector))
    elif settings.up_kind in ("OBJECT", "OBJECT_AXIS") and settings.up_object is not None:
        axis = next(n for i, n, _ in OBJECT_AXIS_ITEMS if i == settings.up_object_axis)
        up = UpReference(object=settings.up_object.name, axis=axis if settings.up_kind == "OBJECT_AXIS" else None)
    elif settings.up_kind == "SURFACE" and settings.up_object is not None:
        up = surface_up(settings.up_object.name)
    roll_keys = None
    if settings.roll_keys_json:
        roll_keys = tuple(tuple(float(x) for x in row) for row in json.loads(settings.roll_keys_json))
    return {
        "orientation": ORIENTATIONS.build(method, **params),
        "look_at": look_at,
        "up": up,
        "roll_keys": roll_keys,
        "orientation_keys": keys_rows,
        "orientation_keys_object": keys_object,
    }


def apply_orientation(settings: Any, options: BakeOptions, target: bpy.types.Object | None) -> None:
    """Show the orientation of finished bake options in the panel."""
    apply_orientation_spec(settings, options.orientation_spec())
    if isinstance(options.look_at, tuple):
        settings.look_at_kind = "POINT"
        settings.look_at_point = options.look_at
    elif target is not None:
        settings.look_at_kind = "OBJECT"
        settings.look_at_object = target
    elif isinstance(options.look_at, str) and options.look_at in bpy.data.objects:
        settings.look_at_kind = "OBJECT"
        settings.look_at_object = bpy.data.objects[options.look_at]
    ref = options.up
    if ref is None:
        settings.up_kind = "WORLD"
    elif ref.vector is not None:
        settings.up_kind, settings.up_vector = "VECTOR", ref.vector
    elif (surface := surface_of_up(ref)) is not None and surface in bpy.data.objects:
        settings.up_kind = "SURFACE"
        settings.up_object = bpy.data.objects[surface]
    elif ref.object is not None and ref.object in bpy.data.objects:
        settings.up_kind = "OBJECT_AXIS" if ref.axis else "OBJECT"
        settings.up_object = bpy.data.objects[ref.object]
        if ref.axis:
            settings.up_object_axis = axis_ident(ref.axis)
    if options.orientation_keys_object is not None and options.orientation_keys_object in bpy.data.objects:
        settings.keys_object = bpy.data.objects[options.orientation_keys_object]
        settings.keys_json = ""
    elif options.orientation_keys is not None:
        settings.keys_object = None
        settings.keys_json = json.dumps([list(r) for r in options.orientation_keys])
    settings.roll_keys_json = json.dumps([list(r) for r in options.roll_keys]) if options.roll_keys else ""


def apply_orientation_spec(settings: Any, spec: Orientation) -> None:
    """Set the panel's method and parameters from a core orientation."""
    settings.orientation = _ident(spec.method)
    settings.roll = math.radians(spec.roll)
    settings.roll_by = spec.roll_by.upper()
    settings.bank = spec.bank
    settings.bank_limit = math.radians(spec.bank_limit)
    settings.bank_smooth = spec.bank_smooth
    settings.gravity = spec.gravity
    settings.tilt_mode = "AUTO" if spec.tilt is None else "FOLLOW" if spec.tilt else "IGNORE"
    settings.seam = spec.seam
    settings.near = spec.near or 0.0
    settings.look_along = spec.along
    settings.ahead = spec.ahead or 0.0
    settings.ahead_points = spec.points
    settings.ahead_spacing = spec.spacing or 0.0
    settings.keys_interp = spec.interp.upper()
    settings.keys_by = spec.by.upper()
    settings.keys_base = _ident(spec.base)
    settings.keys_relative = spec.relative
    settings.keys_blend = spec.blend


def preset_orientation(settings: Any) -> dict[str, Any]:
    """The panel's orientation for a motion preset: the method and its roll keys, no objects."""
    values = orientation_values(settings)
    out: dict[str, Any] = {"orientation": values["orientation"]}
    if values["roll_keys"]:
        out["roll_keys"] = values["roll_keys"]
    return out
