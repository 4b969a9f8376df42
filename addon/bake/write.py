"""Write: the keys of one sampled object, its segment and its report.

The last phase of :func:`..bake`, and the only one that changes the scene.  The
segments the bake replaces are taken back first (their keys removed, the user's keys
they held put back), and those it shares a boundary frame with give that frame up
(:mod:`.segments`); the new segment is recorded before the keys are written, so that
the keys of a write that fails half-way are still Pathglide's to clear.
"""

from __future__ import annotations

import json

import bpy
import numpy as np

from ...core.messages import Message
from ...core.motion.keying import errors_between_keys, key_indices
from ...core.motion.reduction import SUBFRAMES, KeyFit, evaluate_bezier, motion_errors
from ...core.paths.conversion import to_cubic_bezier
from ...core.rotations.matrices import matrix_from_euler, quaternion_from_matrix
from .. import compat
from ..scene.curves import new_curve, refill_curve
from ..settings.options import store_options
from ..settings.properties import settings_of
from . import keyframes
from .bone import remember_bone
from .sample import Sampled
from .segments import NewSegment, add_segment, adopt_legacy, give_way, segments_of, stored_options
from .show_motion import Showing
from .statics import remember_static


def write(s: Sampled, scene: bpy.types.Scene,
          measured: dict[tuple[object, ...], tuple[float, float]] | None = None) -> Showing | None:
    """Write the object's channels in bulk, record them as a segment, and fill in its report.

    Returns the segment to show (Show Motion), once every object is written, or ``None``.

    Parameters
    ----------
    scene : bpy.types.Scene
        Its collection takes the curve made for a fitted path.
    measured : dict, optional
        Half-frame errors measured so far in this bake, by what decides them (the
        values written, the keys around, the exact motion): objects that share a motion
        share one measurement.
    """
    p, obj = s.plan, s.plan.obj
    collection = scene.collection
    adopt_legacy(obj)
    rec = settings_of(obj).record
    if not rec.is_baked:
        rec.created_animation_data = obj.animation_data is None
    bone = p.bone
    if bone is not None:
        remember_bone(obj, bone)
    elif not rec.previous_rotation_mode:
        _remember_static(obj)
    # The segments this bake replaces go first, wherever they were, and the user's keys
    # they held come back (to be held again below where this bake covers them).
    took_over = give_way(obj, s.segments)
    path_obj = _path_object(s, collection)
    # The user's keys this bake replaces (only with Replace Keys) are held exactly.
    held = keyframes.hold_keys(obj, s.paths, p.spec.frame_start, p.spec.frame_end)
    action, created = compat.ensure_action(obj, f"{obj.name}Action")
    place = p.place
    add_segment(obj, NewSegment(
        p.target.bone, p.spec.frame_start, p.spec.frame_end, tuple(s.paths), held, action, created or took_over,
        stored_options(p.target.options, p.frames), p.report.path or "", place.rank, place.count, place.lead,
    ))
    _mute_adopted(s)
    if bone is not None:
        bone.pose_bone.rotation_mode = s.rotation_mode
    else:
        obj.rotation_mode = s.rotation_mode
    # A blended join is smooth through the earlier segment's last key too: it takes the
    # automatic handles its new neighbour gives it.  Otherwise every key outside the
    # range keeps its handles (the segments meet as they were baked).
    free = s.segments.kept_ranges() if s.joined.blended else []
    # Bone keys go into a group named after the bone, as Blender groups them.
    group = bone.name if bone is not None else keyframes.TRANSFORM_GROUP
    fit = s.fit
    if fit is not None:
        keyframes.write_fitted_channels(
            obj, fit.times, _fitted_channels(s, fit), float(p.spec.frame_start), float(p.spec.frame_end), free, group
        )
        count = len(fit.times)
    else:
        keyed = key_indices(len(s.motion.frames), p.step)
        channels = [keyframes.Channel(c.data_path, c.index, c.values[keyed]) for c in s.channels]
        keyframes.write_channels(obj, s.motion.frames[keyed], channels, p.interpolation, free, group)
        count = len(keyed)
    store_options(settings_of(obj), p.target.options, path_obj, p.source.spline, p.look_at_object)
    _report(s, count)
    if fit is not None:
        _report_tolerance(s, count, {} if measured is None else measured)
    elif count < len(s.motion.frames):
        _report_error_between_keys(s)
    _report_half_frames(s, {} if measured is None else measured)
    if p.show_motion is None:
        return None
    targets = s.motion.targets if len(s.motion.targets) else None
    return Showing(obj, p.target.bone, p.spec.frame_start, p.spec.frame_end, p.show_motion, targets)


def _fitted_channels(s: Sampled, fit: KeyFit) -> list[keyframes.FittedChannel]:
    left, right = fit.handles()
    return [
        keyframes.FittedChannel(c.data_path, c.index, fit.values[:, j], left[:, j], right[:, j], fit.corner)
        for j, c in enumerate(s.channels)
    ]


def _evaluated(s: Sampled, times: np.ndarray) -> np.ndarray:
    """What Blender's F-Curves of the channels give at ``times`` (N,), shape (N, C): its
    keys and handles as it holds them (float32, automatic handles computed), evaluated
    as it evaluates them."""
    out = np.empty((len(times), len(s.channels)), dtype=np.float64)
    for j, c in enumerate(s.channels):
        co, left, right, interp = keyframes.fcurve_arrays(s.plan.obj, c.data_path, c.index)
        if s.plan.interpolation == "LINEAR" and s.plan.key_tolerance is None:
            out[:, j] = np.interp(times, co[:, 0], co[:, 1])
        else:
            out[:, j] = evaluate_bezier(co, left, right, times)
    return out


def _errors(s: Sampled, times: np.ndarray, exact: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    between = s.between
    metric = between.metric if between is not None else None
    return motion_errors(exact, _evaluated(s, times), s.rotation_mode, metric)


def _report_half_frames(s: Sampled, measured: dict[tuple[object, ...], tuple[float, float]]) -> None:
    """The worst error of Blender's curves at the half frames (where motion blur samples),
    in the report's figures; left ``None`` where the motion is known only at frames."""
    report, between, p = s.plan.report, s.between, s.plan
    if between is None:
        return
    counts = tuple(keyframes.key_count(p.obj, c.data_path, c.index) for c in s.channels)
    key = (
        hash(np.column_stack([c.values for c in s.channels]).tobytes()), hash(between.values.tobytes()),
        hash(between.times.tobytes()), between.metric.tobytes(), s.rotation_mode, p.step, p.interpolation,
        id(s.fit), counts, s.motion.frames[0],
    )
    if key not in measured:
        half = np.abs(np.mod(between.times, 1.0) - 0.5) < 1e-9
        distance, angle = _errors(s, between.times[half], between.values[half])
        measured[key] = float(distance.max(initial=0.0)), float(angle.max(initial=0.0))
    report.max_half_frame_error, report.max_half_frame_angle_error = measured[key]


def _report_tolerance(s: Sampled, count: int, measured: dict[tuple[object, ...], tuple[float, float]]) -> None:
    """The errors the fitted keys achieve, as Blender evaluates them, at every sample."""
    p, between, tolerance = s.plan, s.between, s.plan.key_tolerance
    assert between is not None and tolerance is not None
    frames = s.motion.frames
    counts = tuple(keyframes.key_count(p.obj, c.data_path, c.index) for c in s.channels)
    key = ("tolerance", id(s.fit), hash(between.values.tobytes()), between.metric.tobytes(), counts, frames[0])
    if key not in measured:
        exact_frames = np.column_stack([c.values for c in s.channels])
        d_frames, a_frames = _errors(s, frames, exact_frames)
        d_all, a_all = _errors(s, between.times, between.values)
        measured[key] = max(float(d_all.max()), float(d_frames.max())), max(float(a_all.max()), float(a_frames.max()))
    report = p.report
    report.key_tolerance, report.angle_tolerance = p.key_tolerance, p.angle_tolerance
    report.max_error_between_keys, report.max_angle_error_between_keys = measured[key]
    report.add_messages([Message.info(
        f"{count} keys a channel instead of {len(frames)}: Blender's curves stay within "
        f"{report.max_error_between_keys:.3g} of the exact motion (tolerance {tolerance:g}) and "
        f"{report.max_angle_error_between_keys:.3g}° of its rotation (tolerance {p.angle_tolerance:g}°) at every frame, "
        f"half frame and {SUBFRAMES}th of a frame."
    )])
    if report.max_error_between_keys > tolerance or report.max_angle_error_between_keys > p.angle_tolerance:
        report.add_messages([Message.warning(
            "The keys as Blender stores them (float32) go past the tolerance; the exact motion is too fine for it: "
            "choose a larger `key_tolerance` or `angle_tolerance`."
        )])


def _remember_static(obj: bpy.types.Object) -> None:
    """On the first bake of the object itself, what it changes besides keys, for Clear Bake to restore."""
    remember_static(obj, settings_of(obj).record, "previous_")


#: The custom property that marks a curve a fit made (and a re-bake may refill).
FIT_CURVE_TAG = "pathglide_fitted"


def _path_object(s: Sampled, collection: bpy.types.Collection) -> bpy.types.Object | None:
    """The curve followed; a fitted path becomes one the first time it is written.

    The curve is kept on the shared :class:`~..scene.paths.PathSource`, so objects
    fitted to the same positions in one bake share one curve.
    """
    source = s.plan.source
    if source.fit is not None and source.curve is None:
        # A curve the user can see and edit (exact for cubic fits); a re-bake refills the
        # one it made before instead of adding another.
        conv = to_cubic_bezier(source.path)
        pts, left, right = conv.path.to_spline()
        name = f"{s.plan.obj.name}FitPath"
        spline = ("bezier", pts, left, right, False)
        made = bpy.data.objects.get(name)
        if made is not None and made.type == "CURVE" and made.get(FIT_CURVE_TAG) and made.library is None:
            source.curve = refill_curve(made, [spline])
        else:
            source.curve = new_curve(name, [spline], collection)
            source.curve[FIT_CURVE_TAG] = True
    return source.curve if source.curve is not None else s.plan.path_obj


def _mute_adopted(s: Sampled) -> None:
    """Mute the Follow Path constraint the bake adopted (it would override the keys),
    recorded first so that Clear Bake unmutes it."""
    name = s.plan.adopted
    if name is None:
        return
    settings_of(s.plan.obj).record.muted_constraint = name
    s.plan.obj.constraints[name].mute = True


def _report(s: Sampled, keys: int) -> None:
    """The object's report, and the facts the panel shows from its record."""
    report, motion, rec = s.plan.report, s.motion, settings_of(s.plan.obj).record
    report.status = "baked"
    report.frames_written = len(motion.frames)
    report.step, report.keys_written = s.plan.step, keys
    report.max_error_between_keys = report.max_angle_error_between_keys = 0.0
    report.path_length = motion.path_length
    report.max_speed_deviation = motion.max_speed_deviation
    report.timing = s.plan.spec.timing.text()
    report.orientation = s.plan.spec.orientation.to_text()
    report.max_speed, report.mean_speed = motion.max_speed, motion.mean_speed
    report.max_bank_angle, report.max_bank_angle_frame = motion.max_bank_angle, motion.max_bank_angle_frame
    report.max_angular_velocity = motion.max_angular_velocity
    report.max_angular_velocity_frame = motion.max_angular_velocity_frame
    report.add_messages(motion.messages)
    bone = s.plan.target.bone
    report.segments = [[seg.frame_start, seg.frame_end] for seg in segments_of(s.plan.obj) if seg.bone == bone]
    report.replaced_segments = [[seg.frame_start, seg.frame_end] for seg in s.segments.replaced]
    report.blend_frames = s.joined.blended
    report.blend_max_shift = s.joined.largest_shift
    rec.max_angular_velocity = motion.max_angular_velocity
    rec.max_angular_velocity_frame = motion.max_angular_velocity_frame or 0
    rec.warnings_json = json.dumps(report.warnings)


def _report_error_between_keys(s: Sampled) -> None:
    """How far the keyed motion strays from the exact one at the frames without keys."""
    obj, frames = s.plan.obj, s.motion.frames
    exact = np.column_stack([c.values for c in s.channels])
    keyed = keyframes.evaluate_channels(obj, s.channels, frames)
    if s.rotation_mode == "QUATERNION":
        exact_q, keyed_q = exact[:, 3:7], keyed[:, 3:7]
    else:
        exact_q = quaternion_from_matrix(matrix_from_euler(exact[:, 3:6], s.rotation_mode))
        keyed_q = quaternion_from_matrix(matrix_from_euler(keyed[:, 3:6], s.rotation_mode))
    distance, angle = errors_between_keys(exact[:, :3], keyed[:, :3], exact_q, keyed_q)
    report = s.plan.report
    report.max_error_between_keys, report.max_angle_error_between_keys = distance, angle
    report.add_messages([Message.info(
        f"A key every {s.plan.step} frames: the motion between keys is within {distance:.3g} of the exact one "
        f"and {angle:.3g}° of its rotation."
    )])
