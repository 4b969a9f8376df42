"""Adopting a Follow Path constraint: the same motion as bake options, or a refusal.

Part of the plan phase (:func:`.plan.plan_object`, with ``adopt_follow_path``).  The
constraint is read over the bake's frames (:mod:`..scene.follow_path`) and turned into
ordinary options: the curve as the path (its first spline, as Follow Path), timing keys
through the fraction of the path at every frame, the laps a cyclic path runs, and the
orientation:

- *Follow Curve*, Twist Method *Z-Up*: ``tangent`` (the curve's tilt added), up the
  curve's local +Z -- the frame Blender evaluates on its polyline, here on the true
  curve;
- *Minimum*: ``rmf`` with the tilt, starting from the same frame at the same place (its
  ``seam``: Blender's path of a cyclic Bézier spline starts at the last control point).
  Blender's minimum twist is the discrete rotation-minimising frame of its polyline; on
  a closed curve it spreads the closing twist by polyline point, Pathglide by arc
  length, so they differ a little;
- a 2D curve: ``tangent`` without tilt (Blender ignores twist and tilt there);
- *Tangent*: refused (its up is the Frenet normal with a sign Blender picks point by
  point on its polyline, so where it turns over depends on the polyline, not the curve);
- without *Follow Curve*: the rotation the constraint leaves (the object's own, turned
  by the curve's rotation) as orientation keys.

What Follow Path does and a bake along the path cannot is refused with the setting to
change: an offset of the object's own location or parent (Follow Path adds the path
position to it, in the path's frame), a rotation of its own that is not a quarter turn
(with Follow Curve), curve radius scaling, partial influence, an unevenly scaled or
mirrored curve.  Nothing is changed here; the write mutes the constraint.
"""

from __future__ import annotations

import dataclasses
import math

import bpy
import numpy as np
from numpy.typing import NDArray

from ...core.errors import InvalidParameterError
from ...core.messages import Message, frame_ranges_text
from ...core.motion.sampling import MAX_FRAME
from ...core.orientation import Orientation
from ...core.orientation.up import UpReference
from ...core.requests.options import BakeOptions
from ...core.rotations.frames import parse_axis, runs
from ...core.rotations.matrices import matrix_from_euler, matrix_from_quaternion, quaternion_from_matrix
from ...core.timing.fractions import follow_path_fractions, timing_through_fractions
from ..scene.arrays import as_array
from ..scene.follow_path import FollowPathRig, find_follow_path, read_follow_path
from ..scene.paths import read_path
from ..settings.properties import settings_of
from . import keyframes
from .segments import segment_matches, segments_of

Array = NDArray[np.float64]

#: Channels whose keys Follow Path would add to the path position or rotation.
TRANSFORM_CHANNELS = (
    [("location", i) for i in range(3)] + [("rotation_euler", i) for i in range(3)]
    + [("rotation_quaternion", i) for i in range(4)] + [("rotation_axis_angle", i) for i in range(4)]
)
#: Closest a matrix must be to what a rule asks of it (rotations, scales).
TOLERANCE = 1e-6
TWIST_NAMES = {"Z_UP": "Z-Up", "MINIMUM": "Minimum", "TANGENT": "Tangent"}


@dataclasses.dataclass(frozen=True)
class Adoption:
    """An adopted Follow Path constraint.

    Attributes
    ----------
    options : BakeOptions
        The bake's options with the path, timing, laps, orientation and axes the
        constraint decides (and ``adopt_follow_path`` off): the options a panel or a
        re-bake shows and repeats.
    constraint : str
        The constraint the write mutes.
    messages : list of Message
        What was adopted, and how closely.
    """

    options: BakeOptions
    constraint: str
    messages: list[Message]


def adopt_follow_path(
    obj: bpy.types.Object, opts: BakeOptions, scene: bpy.types.Scene, frames: tuple[int, int]
) -> Adoption:
    """The options that bake what ``obj``'s Follow Path constraint does over ``frames``.

    Raises
    ------
    InvalidParameterError
        No constraint to adopt (or several), or one whose motion a bake along its
        path cannot reproduce; the message names the setting at fault.
    """
    start, end = frames
    if end <= start:
        raise InvalidParameterError(
            f"The end frame ({end}) must be after the start frame ({start}) to adopt a Follow Path.", "frames"
        )
    con = find_follow_path(obj, settings_of(obj).record.muted_constraint)
    rig = read_follow_path(obj, con, range(start, end + 1), scene)
    # The constraint as messages name it: "the Follow Path constraint 'Follow Path' of 'Car'".
    where = f"the Follow Path constraint {rig.constraint!r} of {obj.name!r}"
    _check_constraint(rig, where)
    curve_rotations = _curve_rotations(rig, where)
    own = _own_rotations(obj, rig, where)
    messages: list[Message] = []
    fractions, timing_note = _fractions(rig)
    start_at = _start_on_the_curve(rig)
    fitted = timing_through_fractions(rig.frames, fractions + start_at, rig.cyclic)
    changes: dict[str, object] = {
        "adopt_follow_path": False, "path": rig.curve.name, "spline": 0, "frames": (start, end), "start": None,
        "duration": None, "arrive": None, "timing_keys": fitted.timing.keys, "laps": fitted.laps,
    }
    if rig.follow:
        changes.update(_follow_orientation(obj, rig, curve_rotations, own, where, start_at % 1.0, messages))
    else:
        changes.update(_kept_rotation(rig, curve_rotations, own, messages))
    options = opts.replaced(**changes)
    messages.insert(0, Message.info(
        f"Adopted {where}: the path {rig.curve.name!r} (its first spline, as Follow Path measures it, here on "
        f"the true curve rather than Blender's polyline of {rig.resolution} points a segment); {timing_note}; "
        f"keyed at every frame {start}-{end}" + (f", {fitted.laps} laps round the closed path" if fitted.laps > 1 else "")
        + ". The constraint is muted by the bake (Clear Bake unmutes it)."
    ))
    if fitted.beyond.any():
        spans = [(int(rig.frames[a]), int(rig.frames[b])) for a, b in runs(fitted.beyond)]
        messages.append(Message.warning(
            f"{_capital(where)} carries it past the ends of the open path {rig.curve.name!r} at frames "
            f"{frame_ranges_text(spans)} (the curve's Clamp is off, so Blender runs on in a straight line); the bake "
            "holds it at the end there. Turn on Clamp (Curve > Path Animation) to match, or bake other frames."
        ))
    return Adoption(options, rig.constraint, messages)


# ---------------------------------------------------------------------------- refusals
def _capital(text: str) -> str:
    return text[:1].upper() + text[1:]


def _check_constraint(rig: FollowPathRig, where: str) -> None:
    """Refuse settings whose effect a bake along the path does not have."""
    off = np.abs(rig.influence - 1.0) > TOLERANCE
    if off.any():
        f = int(np.argmax(off))
        raise InvalidParameterError(
            f"{_capital(where)} has an influence of {rig.influence[f]:g} at frame {int(rig.frames[f])}, which blends "
            "the path motion with the object's own place; set it to 1 to adopt the constraint.",
            "adopt_follow_path",
        )
    if rig.follow and parse_axis(rig.forward_axis, "forward_axis")[0] == parse_axis(rig.up_axis, "up_axis")[0]:
        raise InvalidParameterError(
            f"{_capital(where)} has the same forward and up axis ({rig.forward_axis[1]}), which Blender disables it for; "
            "choose two different axes.",
            "adopt_follow_path",
        )
    if rig.radius and np.abs(rig.radii - 1.0).max(initial=0.0) > TOLERANCE:
        raise InvalidParameterError(
            f"{_capital(where)} uses Curve Radius, which scales the object by the radius of {rig.curve.name!r} (from "
            f"{rig.radii.min():g} to {rig.radii.max():g}); a bake writes location and rotation only. Turn off "
            "Curve Radius, or set the radii to 1.",
            "adopt_follow_path",
        )
    if rig.follow and not rig.flat and rig.twist_mode == "TANGENT":
        raise InvalidParameterError(
            f"{_capital(where)} follows {rig.curve.name!r}, whose Twist Method is Tangent: its up is the Frenet normal with a "
            "sign Blender picks point by point on its polyline, so it turns over at places no frame on the true "
            "curve does. Set the curve's Twist Method to Minimum (baked as 'rmf') or Z-Up (baked as 'tangent').",
            "adopt_follow_path",
        )


def _curve_rotations(rig: FollowPathRig, where: str) -> Array:
    """The rotation of the curve object's world matrix at each frame (F, 3, 3).

    Raises
    ------
    InvalidParameterError
        An uneven scale (Follow Path measures the fraction along the curve in its own
        space, the bake in the scene), a mirror, or a radius scaled by the curve.
    """
    a = rig.curve_matrices[:, :3, :3]
    k2 = np.einsum("fij,fij->f", a, a) / 3.0  # the squared scale of a similarity
    gram = np.einsum("fki,fkj->fij", a, a)
    uneven = np.abs(gram - k2[:, None, None] * np.eye(3)).max(axis=(1, 2)) > TOLERANCE * np.maximum(k2, 1e-30)
    name = rig.curve.name
    if uneven.any() or not (k2 > 0).all():
        scale = tuple(round(float(x), 6) for x in np.sqrt(np.diagonal(gram[int(np.argmax(uneven))])))
        raise InvalidParameterError(
            f"{_capital(where)} follows {name!r}, which is scaled unevenly in the scene {scale}: Follow Path measures the "
            "fraction along the curve in its own space, a bake along it in the scene. Apply the scale "
            "(Object > Apply > Scale) to adopt the constraint.",
            "adopt_follow_path",
        )
    if (np.linalg.det(a) < 0).any():
        raise InvalidParameterError(
            f"{_capital(where)} follows {name!r}, which is mirrored in the scene (a negative scale); a baked rotation cannot "
            "mirror the object. Apply the scale (Object > Apply > Scale) to adopt the constraint.",
            "adopt_follow_path",
        )
    k = np.sqrt(k2)
    if rig.radius and np.abs(k - 1.0).max() > TOLERANCE:
        raise InvalidParameterError(
            f"{_capital(where)} uses Curve Radius, so the scale of {name!r} ({float(k.max()):g}) scales the object; turn off "
            "Curve Radius, or apply the curve's scale.",
            "adopt_follow_path",
        )
    return a / k[:, None, None]


def _static_transform(obj: bpy.types.Object) -> tuple[Array, Array]:
    """The object's own location (3,) and rotation (3, 3) before any bake: its static
    values, or after a bake of Pathglide's those the bake record remembers."""
    rec = settings_of(obj).record
    if rec.previous_rotation_mode:  # set while a bake of the object itself is on it
        mode = rec.previous_rotation_mode
        loc, quat = as_array(rec.previous_location), as_array(rec.previous_rotation_quaternion)
        euler, axis_angle = as_array(rec.previous_rotation_euler), as_array(rec.previous_rotation_axis_angle)
    else:
        mode = obj.rotation_mode
        loc, quat = as_array(obj.location), as_array(obj.rotation_quaternion)
        euler, axis_angle = as_array(obj.rotation_euler), as_array(obj.rotation_axis_angle)
    if mode == "AXIS_ANGLE":
        axis, angle = axis_angle[1:], axis_angle[0]
        n = float(np.linalg.norm(axis))
        quat = np.array([math.cos(angle / 2), *(math.sin(angle / 2) * axis / n)]) if n > 0 else np.array([1.0, 0, 0, 0])
        mode = "QUATERNION"
    if mode == "QUATERNION":
        # Blender normalises quaternions; a zero one acts as a half turn about X.
        return loc, matrix_from_quaternion(quat if np.any(quat) else np.array([0.0, 1.0, 0.0, 0.0]))
    return loc, matrix_from_euler(euler, mode)


def _own_rotations(obj: bpy.types.Object, rig: FollowPathRig, where: str) -> Array:
    """The rotation (F, 3, 3) of the object's world matrix before the constraint, which
    Follow Path turns with the path; refused when that matrix moves it off the path."""
    name = obj.name
    # The keys of the object's own bakes (an earlier adoption) are not keys of its own.
    owned = [(set(seg.channels), seg.frame_start, seg.frame_end)
             for seg in segments_of(obj) if not seg.bone and segment_matches(obj, seg)]
    found = keyframes.keys_in_range(obj, TRANSFORM_CHANNELS, -MAX_FRAME, MAX_FRAME, exclude=owned)
    if found:
        detail = ", ".join(found)
        raise InvalidParameterError(
            f"{name!r} has keys of its own on {detail}; {where} adds them to the path's motion (an offset in "
            "the path's frame), which a bake along the path cannot reproduce. Remove those keys to adopt it.",
            "adopt_follow_path",
        )
    deltas = [p for p in ("delta_location", "delta_rotation_euler") if np.abs(as_array(getattr(obj, p))).max() > 0]
    if np.abs(as_array(obj.delta_rotation_quaternion) - (1.0, 0.0, 0.0, 0.0)).max() > 0:
        deltas.append("delta_rotation_quaternion")
    if deltas:
        raise InvalidParameterError(
            f"{name!r} has delta transforms ({', '.join(deltas)}), which {where} adds to the path's motion; "
            "clear them (Object > Apply > All Transforms to Deltas is the opposite) to adopt it.",
            "adopt_follow_path",
        )
    loc, rot = _static_transform(obj)
    basis = np.eye(4)
    basis[:3, :3], basis[:3, 3] = rot, loc
    own = rig.parent_spaces @ basis
    offsets = np.linalg.norm(own[:, :3, 3], axis=1)
    size = max(1.0, float(np.linalg.norm(as_array(rig.curve.dimensions))))
    if offsets.max() > TOLERANCE * size:
        by = "its location" if obj.parent is None else "its location and parent"
        f = int(np.argmax(offsets))
        raise InvalidParameterError(
            f"{name!r} is {offsets[f]:.4g} away from the origin (by {by}) before its Follow Path constraint "
            f"{rig.constraint!r} acts at frame {int(rig.frames[f])}, and Follow Path adds the path's motion to that: "
            f"it moves beside {rig.curve.name!r}, not on it. Clear its location (Alt+G) to adopt the constraint.",
            "adopt_follow_path",
        )
    m = own[:, :3, :3]
    return m / np.linalg.norm(m, axis=1, keepdims=True)


# ---------------------------------------------------------------------------- timing
def _fractions(rig: FollowPathRig) -> tuple[Array, str]:
    """The fraction of the path at each frame (F,) and a sentence saying where it came from."""
    if rig.fixed:
        x = rig.offset_factor
        how = f"{x[0]:g}" if np.ptp(x) == 0 else f"keyed, {x[0]:g} at the first frame and {x[-1]:g} at the last"
        return x, f"Fixed Position at the offset factor ({how})"
    fractions = follow_path_fractions(rig.eval_time, rig.offset, rig.duration, clamp=rig.clamp, cyclic=rig.cyclic)
    e0, e1 = float(rig.eval_time[0]), float(rig.eval_time[-1])
    if np.ptp(rig.offset) > 0:
        offset = f" minus the keyed offset ({rig.offset[0]:g} to {rig.offset[-1]:g})"
    else:
        offset = f" minus the offset {rig.offset[0]:g}" if rig.offset[0] else ""
    return fractions, (
        f"timing from its evaluation time ({e0:g} at the first frame, {e1:g} at the last{offset}) over the path "
        f"duration {rig.duration:g}: {fractions[0]:.4g} to {fractions[-1]:.4g} of the path"
    )


# ---------------------------------------------------------------------------- orientation
def _start_on_the_curve(rig: FollowPathRig) -> float:
    """Where Blender's path starts, as a fraction of the true curve from its first point.

    Blender's polyline of a cyclic Bézier spline begins with the closing segment, from
    the last control point to the first (measured: its fraction 0 is at the last point);
    Poly and NURBS splines, and open ones, start at their start, as Pathglide's path does.
    """
    if not (rig.cyclic and rig.spline_type == "BEZIER"):
        return 0.0
    table = read_path(rig.curve, 0).arclength
    return -float(table.segment_lengths()[-1]) / table.length


def _axis_vector(name: str) -> Array:
    index, sign = parse_axis(name, "axis")
    v = np.zeros(3)
    v[index] = sign
    return v


def _axis_name(v: Array) -> str:
    i = int(np.argmax(np.abs(v)))
    return ("+" if v[i] > 0 else "-") + "XYZ"[i]


def _follow_orientation(
    obj: bpy.types.Object, rig: FollowPathRig, curve_rotations: Array, own: Array, where: str, seam: float,
    messages: list[Message],
) -> dict[str, object]:
    """Orientation, up and axes for Follow Curve: the path's frame turned by the object's own rotation.

    ``seam`` is where Blender's path starts, a fraction of the true curve's length.
    """
    quarter = np.round(own[0])
    if (
        np.abs(own - quarter).max() > TOLERANCE
        or np.abs(np.abs(quarter).sum(axis=0) - 1).max() > 0
        or np.linalg.det(quarter) < 0
    ):
        raise InvalidParameterError(
            f"{obj.name!r} is rotated (by its own rotation or its parent) before {where} turns it along the "
            "path, by other than quarter turns, or differently at different frames; only quarter turns can be "
            "baked (as other axes). Clear its rotation (Alt+R) to adopt the constraint.",
            "adopt_follow_path",
        )
    # Follow Path's frame R sends its forward axis f along the path; the object's own
    # rotation Q comes after it (R Q), so the axis sent forward is Q^T f.
    forward, up = (_axis_name(quarter.T @ _axis_vector(a)) for a in (rig.forward_axis, rig.up_axis))
    turned = (forward, up) != (rig.forward_axis, rig.up_axis)
    curve_z = curve_rotations[:, :, 2]
    static = bool(np.abs(curve_z - curve_z[0]).max() <= TOLERANCE)
    up_ref = None if static and np.abs(curve_z[0] - (0.0, 0.0, 1.0)).max() <= TOLERANCE else (
        UpReference(object=rig.curve.name, axis="+Z")
    )
    up_text = "world +Z (the curve's local +Z)" if up_ref is None else f"the curve's local +Z ({rig.curve.name}:+Z)"
    if rig.flat:
        orientation = Orientation("tangent", tilt=False)
        how = "a 2D curve (no twist, no tilt): orientation 'tangent' without tilt"
    elif rig.twist_mode == "MINIMUM":
        # Blender starts its minimum twist where its path starts (on a closed curve
        # there too it spreads the closing twist from).
        orientation = Orientation("rmf", tilt=True, seam=seam if seam < 1.0 else 0.0)
        how = ("Twist Method Minimum: orientation 'rmf' with the curve's tilt, the rotation-minimising frame of the "
               "true curve (Blender's is that of its polyline)"
               + (f", starting where Blender's path starts (seam {seam:.6g}); on this closed curve Blender spreads the "
                  "closing twist by its points, Pathglide by the arc length, so they differ a little"
                  if rig.cyclic else ""))
    else:
        orientation = Orientation("tangent")
        how = "Twist Method Z-Up: orientation 'tangent' with the curve's tilt"
    axes = f"forward {forward}, up {up}" + (
        f" (the constraint's {rig.forward_axis}/{rig.up_axis}, turned by the object's own rotation)" if turned else ""
    )
    messages.append(Message.info(f"Follow Curve, {how}; {axes}; up {up_text}."))
    if rig.twist_smooth > 0 and not rig.flat:
        messages.append(Message.warning(
            f"{rig.curve.name!r} smooths its twist (Smooth {rig.twist_smooth:g}), which the bake does not: its frame "
            "is the unsmoothed one."
        ))
    return {"orientation": orientation, "up": up_ref, "forward_axis": forward, "up_axis": up}


def _kept_rotation(
    rig: FollowPathRig, curve_rotations: Array, own: Array, messages: list[Message]
) -> dict[str, object]:
    """Without Follow Curve the constraint turns the object only by the curve's rotation:
    that world rotation, keyed (two keys when it is constant)."""
    world = curve_rotations @ own
    quats = quaternion_from_matrix(world)
    quats *= np.where(quats[:, :1] < 0, -1.0, 1.0)  # one hemisphere, so constant rows compare equal
    frames = rig.frames
    rows: tuple[tuple[float, ...], ...]
    if np.abs(quats - quats[0]).max() <= 1e-12:
        rows = ((float(frames[0]), *quats[0].tolist()), (float(frames[-1]), *quats[0].tolist()))
        turned = bool(np.abs(curve_rotations[0] - np.eye(3)).max() > TOLERANCE)
        what = "the object's own rotation" + (", turned by the curve's rotation" if turned else "")
    else:
        rows = tuple((float(f), *q) for f, q in zip(frames.tolist(), quats.tolist()))
        what = "the object's own rotation turned by the curve's, keyed at every frame"
    messages.append(Message.info(f"No Follow Curve: the path moves it without turning it; its rotation stays {what}."))
    return {"orientation": Orientation("keys", interp="slerp"), "orientation_keys": rows}
