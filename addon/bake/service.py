"""The one bake function, used by the operator, the command line and the Python API.

A bake runs in two phases so that bad input changes nothing:

1. **Plan** (reads only): resolve names, read paths, check every object (linked data,
   shared actions, drivers, keys in the way), sample the motion in the core and
   convert it to the object's local channels.
2. **Write**: for each planned object, write all channels in bulk and record what was
   written (``object.pathglide.record``) so that a re-bake replaces exactly those keys
   and Clear Bake removes them.

With ``keep_going=False`` (operator, API) nothing is written unless every object
plans cleanly; with ``keep_going=True`` (command line) the objects that plan cleanly
are written and the others are reported.
"""

from __future__ import annotations

import dataclasses
import fnmatch
import json
from collections.abc import Iterable, Sequence

import bpy
import numpy as np
from numpy.typing import NDArray

from ...core.errors import InvalidParameterError, PathglideError
from ...core.messages import Message
from ...core.motion.local import world_to_local
from ...core.motion.sampling import MAX_FRAME, Motion, MotionSpec, sample
from ...core.orientation import OrientationInputs
from ...core.paths.conversion import to_cubic_bezier
from ...core.registry import did_you_mean
from ...core.requests.options import BakeOptions
from ...core.requests.report import BakeReport, ObjectReport
from ...core.rotations.frames import parse_axis
from ...core.rotations.matrices import (
    EULER_ORDERS,
    euler_continuous,
    euler_from_matrix,
    hemisphere_continuous,
    matrix_from_euler,
    matrix_from_quaternion,
    quaternion_from_matrix,
)
from ...core.version import __version__
from .. import compat
from ..scene.arrays import as_array
from ..scene.keys import keyed_positions, keyed_rotations
from ..scene.paths import PathSource, fitted_path, points_path, read_path
from ..scene.transforms import (
    ancestors,
    has_plain_parent,
    is_animated,
    parent_space,
    world_matrices_over_frames,
)
from ..settings.options import store_options
from ..settings.properties import record_channels, set_record_channels
from ..ui.path_tools import new_bezier_curve
from . import keyframes


class BakeError(PathglideError):
    """A bake that did not happen; ``report`` says what failed for each object."""

    def __init__(self, message: str, report: BakeReport) -> None:
        super().__init__(message, "objects")
        self.report = report


@dataclasses.dataclass
class BakeRequest:
    """Objects to bake with one set of options.

    Attributes
    ----------
    objects : sequence of str or bpy.types.Object
        Objects, names, or glob patterns (``"Drone*"``) matched in the scene.
    options : BakeOptions
    where : str
        Where the request came from (a shot file entry), prefixed to its errors.
    """

    objects: Sequence[str | bpy.types.Object]
    options: BakeOptions
    where: str = ""


@dataclasses.dataclass
class _Plan:
    obj: bpy.types.Object
    options: BakeOptions
    report: ObjectReport
    path_obj: bpy.types.Object | None = None
    source: PathSource | None = None
    spec: MotionSpec | None = None
    target_obj: bpy.types.Object | None = None
    target_point: tuple[float, float, float] | None = None
    target_source: PathSource | None = None  # a curve the centre of interest travels
    up_obj: bpy.types.Object | None = None  # up towards it, or along its axis
    up_axis: str | None = None
    up_vector: tuple[float, float, float] | None = None
    up_source: PathSource | None = None  # a curve U(s)
    parent_space: NDArray[np.float64] | None = None  # (4, 4) or (F, 4, 4)
    target_world: NDArray[np.float64] | None = None  # (F, 4, 4) for an animated target
    up_world: NDArray[np.float64] | None = None  # (F, 4, 4) for an animated up object
    motion: Motion | None = None
    channels: list[keyframes.Channel] = dataclasses.field(default_factory=list)
    rotation_mode: str = "QUATERNION"
    failed: bool = False
    prefix: str = ""  # where the request came from, for messages
    scene_collection: bpy.types.Collection | None = None  # where new curves go

    def fail(self, message: str) -> None:
        self.failed = True
        self.report.status = "failed"
        self.report.error = self.prefix + message


_FLOAT32_MAX = float(np.finfo(np.float32).max)


def _is_camera_like(obj: bpy.types.Object) -> bool:
    # Cameras and (spot, area, sun) lights point along their local -Z.
    return obj.type in {"CAMERA", "LIGHT"}


# ---------------------------------------------------------------------------- names
def find_object(name: str, what: str) -> bpy.types.Object:
    """The object called ``name``; the error suggests the closest name."""
    obj = bpy.data.objects.get(name)
    if obj is None:
        names = [o.name for o in bpy.data.objects]
        raise InvalidParameterError(f"There is no object called {name!r} ({what}){did_you_mean(name, names, 'objects')}.", what)
    return obj


def resolve_objects(patterns: Iterable[str | bpy.types.Object], scene: bpy.types.Scene) -> list[bpy.types.Object]:
    """Objects from objects, names and glob patterns, in order, without repeats.

    A pattern with ``*``, ``?`` or ``[`` matches the names of the scene's objects;
    any other string is an exact name.

    Raises
    ------
    InvalidParameterError
        A name that does not exist or a pattern that matches nothing.
    """
    out: list[bpy.types.Object] = []
    for item in patterns:
        if isinstance(item, bpy.types.Object):
            found = [item]
        elif isinstance(item, str) and any(c in item for c in "*?["):
            found = sorted((o for o in scene.objects if fnmatch.fnmatchcase(o.name, item)), key=lambda o: o.name)
            if not found:
                raise InvalidParameterError(f"No object in the scene matches {item!r}.", "objects")
        elif isinstance(item, str):
            found = [find_object(item, "object")]
        else:
            raise InvalidParameterError(f"Objects must be given as objects or names, got {item!r}.", "objects")
        out.extend(o for o in found if o not in out)
    return out


# ---------------------------------------------------------------------------- plan
def _check_object(obj: bpy.types.Object) -> list[Message]:
    """Refuse objects Pathglide must not write to; return warnings for the rest."""
    name = obj.name
    if obj.library is not None:
        raise InvalidParameterError(
            f"{name!r} is linked from the library {obj.library.filepath!r}; make it local "
            "(Object > Relations > Make Local, or a library override) to bake it.",
            "object",
        )
    ad = obj.animation_data
    messages: list[Message] = []
    if ad is not None:
        if ad.use_tweak_mode:
            raise InvalidParameterError(
                f"{name!r} is in NLA tweak mode; leave tweak mode before baking.", "object"
            )
        action = ad.action
        if action is not None and action.library is not None:
            raise InvalidParameterError(
                f"The action {action.name!r} of {name!r} is linked from a library; make it local to bake.",
                "object",
            )
        others = compat.action_other_users(obj)
        if others:
            raise InvalidParameterError(
                f"{name!r} shares its animation (action {action.name!r}) with {', '.join(map(repr, others))}; "
                "baking would move them too. Make the action single-user first.",
                "object",
            )
        if len(ad.nla_tracks):
            messages.append(Message.warning(
                f"{name!r} has NLA tracks; the bake goes into its active action and the NLA still blends on top."
            ))
        animated = {fc.data_path for fc in compat.object_fcurves(obj)} | {d.data_path for d in ad.drivers}
        deltas = sorted(p for p in animated if p.startswith("delta_"))
        if deltas:
            raise InvalidParameterError(
                f"{name!r} has animated delta transforms ({', '.join(deltas)}); Pathglide compensates static "
                "deltas only. Apply or remove that animation first.",
                "object",
            )
    active = [c for c in obj.constraints if c.enabled and c.influence > 0]
    fighting = [c for c in active if c.type in _OVERRIDING_CONSTRAINTS]
    if fighting:
        names = ", ".join(f"{c.name!r} ({c.type.replace('_', ' ').title()})" for c in fighting)
        messages.append(Message.warning(
            f"{name!r} has constraints that override its location or rotation: {names}. They fight the bake "
            "(the baked keys are world-space motion along the path); mute them or set their influence to 0."
        ))
    others = [c for c in active if c not in fighting]
    if others:
        kinds = ", ".join(sorted({c.type.replace("_", " ").title() for c in others}))
        messages.append(Message.warning(
            f"{name!r} has constraints ({kinds}); they still act on top of the baked keys."
        ))
    return messages


#: Constraints that set an object's location or rotation outright, so they override
#: (fight) baked keys: a Follow Path or Track To left on an object being baked.
_OVERRIDING_CONSTRAINTS = frozenset({
    "FOLLOW_PATH", "TRACK_TO", "DAMPED_TRACK", "LOCKED_TRACK", "COPY_LOCATION", "COPY_ROTATION",
    "COPY_TRANSFORMS", "CHILD_OF", "CLAMP_TO", "PIVOT", "SHRINKWRAP", "ARMATURE", "TRANSFORM", "OBJECT_SOLVER",
    "FOLLOW_TRACK", "CAMERA_SOLVER",
})


def _check_drivers(obj: bpy.types.Object, paths: list[tuple[str, int]]) -> None:
    ad = obj.animation_data
    if ad is None or not len(ad.drivers):
        return
    for data_path, index in paths:
        if ad.drivers.find(data_path, index=index) is not None:
            raise InvalidParameterError(
                f"{data_path}[{index}] of {obj.name!r} is driven by a driver, which would override the baked "
                "keys; remove the driver first.",
                "object",
            )


def _prepare(plan: _Plan, scene: bpy.types.Scene, paths: dict[tuple[object, ...], object]) -> None:
    obj, opts = plan.obj, plan.options
    plan.report.add_messages(_check_object(obj))
    if opts.fit_positions is not None or opts.fit_object is not None:
        key: tuple[object, ...] = ("<fit>", opts.fit_positions, opts.fit_object, opts.fit_control_points, opts.fit_order)
        if key not in paths:
            try:
                if opts.fit_object is not None:
                    source_obj = find_object(opts.fit_object, "fit_object")
                    if source_obj == obj:
                        raise InvalidParameterError(
                            f"{obj.name!r} cannot be fitted to its own animation while it is baked; duplicate it first.",
                            "fit_object",
                        )
                    rows = keyed_positions(scene, source_obj)
                else:
                    rows = np.array(opts.fit_positions)
                paths[key] = fitted_path(rows, opts.fit_control_points, opts.fit_order)
            except PathglideError as exc:
                paths[key] = exc
    elif opts.path_points is not None:
        key = ("<points>", opts.path_points, opts.family)
        if key not in paths:
            try:
                paths[key] = points_path(np.array(opts.path_points), opts.family)
            except PathglideError as exc:
                paths[key] = exc
    else:
        if opts.path is None:
            raise InvalidParameterError(f"No path for {obj.name!r}: choose the curve to follow.", "path")
        path_obj = find_object(opts.path, "path")
        if path_obj == obj:
            raise InvalidParameterError(
                f"{obj.name!r} is the path itself; choose another object to move along it.", "object"
            )
        plan.path_obj = path_obj
        key = (path_obj.name, opts.spline, opts.join_splines, opts.family)
        if key not in paths:
            try:
                paths[key] = read_path(path_obj, opts.spline, opts.join_splines, opts.family)
            except PathglideError as exc:
                paths[key] = exc
    source = paths[key]
    if isinstance(source, Exception):
        raise source
    assert isinstance(source, PathSource)
    plan.source = source
    plan.report.path, plan.report.spline = source.name, source.spline
    plan.report.add_messages(source.messages)
    start, end = _frame_range(plan, scene, source)
    plan.report.frame_start, plan.report.frame_end = int(start), int(end)
    fps = scene.render.fps / scene.render.fps_base
    keys = None
    if opts.orientation_keys_object is not None:
        keys_obj = find_object(opts.orientation_keys_object, "orientation_keys_object")
        if keys_obj == obj:
            raise InvalidParameterError(
                f"{obj.name!r} cannot take orientation keys from its own rotation, which the bake replaces; key "
                "another object (an empty) instead.",
                "orientation_keys_object",
            )
        keys = keyed_rotations(scene, keys_obj)
    plan.spec = opts.motion_spec(start, end, _is_camera_like(obj), fps, keys)
    if keys is not None and plan.spec.orientation.by != "frame":
        raise InvalidParameterError(
            "Keys taken from an object are at frames; drop `by=distance` or give the keys as rows.", "orientation_keys_object"
        )
    if source.timing is not None:
        plan.spec = dataclasses.replace(plan.spec, timing=source.timing)
    if plan.spec.orientation.method == "look-at":
        if isinstance(opts.look_at, str):
            target = find_object(opts.look_at, "look_at")
            if target == obj:
                raise InvalidParameterError(f"{obj.name!r} cannot look at itself; choose another target.", "look_at")
            if plan.spec.orientation.along:
                plan.target_source = _curve_source(target, "look_at", "the centre of interest travels")
            else:
                plan.target_obj = target
        else:
            plan.target_point = opts.look_at  # type: ignore[assignment]
    ref = opts.up_reference
    if ref is not None and ref.vector is not None:
        plan.up_vector = ref.vector
    elif ref is not None:
        up_obj = find_object(str(ref.object), "up")
        if up_obj == obj:
            raise InvalidParameterError(f"{obj.name!r} cannot be its own up reference; choose another object.", "up")
        if ref.axis is None and up_obj.type in ("CURVE", "CURVES"):
            plan.up_source = _curve_source(up_obj, "up", "up points towards")
        else:
            plan.up_obj, plan.up_axis = up_obj, ref.axis


def _curve_source(obj: bpy.types.Object, parameter: str, role: str) -> PathSource:
    """A curve an orientation input travels (centre of interest, up function)."""
    try:
        return read_path(obj)
    except PathglideError as exc:
        raise InvalidParameterError(f"`{parameter}`: {obj.name!r} is the curve {role}, but {exc}", parameter) from None


def _frame_range(plan: _Plan, scene: bpy.types.Scene, source: PathSource) -> tuple[int, int]:
    """First and last frame: given, or from a duration, an arrival, a speed or a fit."""
    opts = plan.options
    if opts.frames is not None:
        return opts.frames
    start = opts.start if opts.start is not None else scene.frame_start
    fps = scene.render.fps / scene.render.fps_base
    if opts.duration is not None:
        return start, start + opts.duration
    if opts.arrive is not None:
        return start, opts.arrive
    if opts.speed is not None:
        seconds = source.arclength.length / opts.speed
        frames = seconds * fps
        if not frames < MAX_FRAME:
            raise InvalidParameterError(
                f"At {opts.speed:.3g} units per second the path ({source.arclength.length:.6g} units) would take more "
                f"than Blender's {MAX_FRAME} frames; give a higher `speed`.",
                "speed",
            )
        end = start + max(1, round(frames))
        plan.report.add_messages([Message.info(
            f"At {opts.speed:g} units per second the path ({source.arclength.length:.6g} units) takes "
            f"{seconds:.4g} s: frames {start}-{end} at {fps:g} fps."
        )])
        return start, end
    if source.duration is not None:
        end = start + max(1, round(source.duration * fps))
        plan.report.add_messages([Message.info(
            f"The recorded positions span {source.duration:.4g} s: frames {start}-{end} at {fps:g} fps."
        )])
        return start, end
    return start, scene.frame_end


def _order_by_targets(plans: list[_Plan]) -> list[_Plan]:
    """Plans ordered so a look-at target baked in the same run is sampled first."""
    by_obj = {p.obj: p for p in plans}
    ordered: list[_Plan] = []
    state: dict[int, int] = {}  # 1 visiting, 2 done

    def visit(p: _Plan, chain: list[str]) -> None:
        s = state.get(id(p))
        if s == 2:
            return
        if s == 1:
            p.fail(f"Look-at targets and up objects form a loop ({' -> '.join(chain + [p.obj.name])}); break it.")
            return
        state[id(p)] = 1
        for other, role in ((p.target_obj, "look-at target"), (p.up_obj, "up object")):
            dep = by_obj.get(other) if other is not None else None
            if dep is not None:
                visit(dep, chain + [p.obj.name])
                if dep.failed and not p.failed:
                    p.fail(f"Its {role} {dep.obj.name!r} could not be baked.")
        state[id(p)] = 2
        ordered.append(p)

    for p in plans:
        visit(p, [])
    return ordered


def _sample_animated(plans: list[_Plan], scene: bpy.types.Scene, in_batch: set[bpy.types.Object]) -> None:
    """Parent spaces and animated look-at targets, with one frame loop per frame range.

    A parent or a target whose motion depends on an object baked in the same run would
    be sampled before that object moves; such plans fail with a message instead.
    """
    groups: dict[tuple[int, int], tuple[list[bpy.types.Object], list[bpy.types.Object]]] = {}
    for p in plans:
        assert p.spec is not None
        obj, target, up_obj = p.obj, p.target_obj, p.up_obj
        try:
            baked_ancestors = [a for a in ancestors(obj) if a in in_batch]
            if baked_ancestors:
                a = baked_ancestors[0].name
                raise InvalidParameterError(
                    f"Its parent {a!r} is baked in the same run; bake {a!r} first, then {obj.name!r}.", "object"
                )
            for other, role, parameter in ((target, "look-at target", "look_at"), (up_obj, "up object", "up")):
                if other is not None and other not in in_batch:
                    moved_by = [a for a in ancestors(other) if a in in_batch]
                    if moved_by:
                        raise InvalidParameterError(
                            f"Its {role} {other.name!r} is a child of {moved_by[0].name!r}, which is baked "
                            f"in the same run; bake {moved_by[0].name!r} first.",
                            parameter,
                        )
            # Validates the parent space now, so one object's problem fails only it.
            p.parent_space = parent_space(obj)
        except PathglideError as exc:
            p.fail(str(exc))
            continue
        key = (p.spec.frame_start, p.spec.frame_end)
        targets, children = groups.setdefault(key, ([], []))
        for other in (target, up_obj):
            if other is not None and other not in in_batch and is_animated(other) and other not in targets:
                targets.append(other)
        if obj.parent is not None and is_animated(obj.parent) or not has_plain_parent(obj):
            children.append(obj)
    for (start, end), (targets, children) in groups.items():
        frames = range(start, end + 1)
        worlds = world_matrices_over_frames(scene, targets, frames, "world")
        parents = world_matrices_over_frames(scene, children, frames, "parent")
        for p in plans:
            if p.failed or (p.spec.frame_start, p.spec.frame_end) != (start, end):  # type: ignore[union-attr]
                continue
            if p.target_obj is not None and p.target_obj.name in worlds:
                p.target_world = worlds[p.target_obj.name]
            if p.up_obj is not None and p.up_obj.name in worlds:
                p.up_world = worlds[p.up_obj.name]
            if p.obj.name in parents:
                p.parent_space = parents[p.obj.name]


def _object_motion(
    p: _Plan, other: bpy.types.Object, world: NDArray[np.float64] | None, batch: dict[bpy.types.Object, _Plan], role: str
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Positions (3,) or (F, 3) and rotations (3, 3) or (F, 3, 3) of an input object."""
    assert p.spec is not None
    dep = batch.get(other)
    if dep is not None and dep.failed:
        raise InvalidParameterError(f"Its {role} {other.name!r} could not be baked.", "up" if role == "up object" else "look_at")
    if dep is not None and dep.motion is not None:
        # Baked in this run: its sampled motion, held at its ends as its keys will be.
        idx = np.clip(p.spec.frames.astype(int) - dep.spec.frame_start, 0, len(dep.motion.frames) - 1)  # type: ignore[union-attr]
        return dep.motion.positions[idx], dep.motion.rotations[idx]
    m = world if world is not None else as_array(other.matrix_world)
    rot = m[..., :3, :3]
    return m[..., :3, 3], rot / np.linalg.norm(rot, axis=-2, keepdims=True)


def _inputs(p: _Plan, batch: dict[bpy.types.Object, _Plan]) -> OrientationInputs:
    """Everything the orientation needs from the scene, as arrays."""
    assert p.spec is not None and p.source is not None
    inputs = OrientationInputs(tilt=p.source.tilt)
    if p.target_point is not None:
        inputs.look_at = np.asarray(p.target_point, dtype=np.float64)
    elif p.target_obj is not None:
        inputs.look_at = _object_motion(p, p.target_obj, p.target_world, batch, "look-at target")[0]
    elif p.target_source is not None:
        inputs.look_at_path = p.target_source.arclength
    if p.up_vector is not None:
        inputs.up = np.asarray(p.up_vector, dtype=np.float64)
    elif p.up_source is not None:
        inputs.up_path = p.up_source.arclength
    elif p.up_obj is not None:
        positions, rotations = _object_motion(p, p.up_obj, p.up_world, batch, "up object")
        if p.up_axis is None:
            inputs.up_points = positions
        else:
            index, sign = parse_axis(p.up_axis, "up")
            inputs.up = sign * rotations[..., :, index]
    return inputs


def _inputs_key(inputs: OrientationInputs) -> tuple[object, ...]:
    """A cache key for inputs: array bytes, and tables by identity."""
    out: list[object] = []
    for field in dataclasses.fields(inputs):
        value = getattr(inputs, field.name)
        out.append(value.tobytes() + bytes(str(value.shape), "ascii") if isinstance(value, np.ndarray) else id(value) if value is not None else None)
    return tuple(out)


def _to_channels(p: _Plan) -> None:
    """World motion to the object's own location and rotation channels."""
    obj, motion = p.obj, p.motion
    assert motion is not None and p.parent_space is not None
    quaternion = p.options.rotation == "quaternion"
    rec = obj.pathglide.record
    # A quaternion bake changed the mode; the user's Euler order is in the record.
    mode = rec.previous_rotation_mode if rec.is_baked and obj.rotation_mode == "QUATERNION" else obj.rotation_mode
    order = "QUATERNION" if quaternion else (mode if mode in EULER_ORDERS else "XYZ")
    if quaternion:
        dq = as_array(obj.delta_rotation_quaternion)
        # Blender normalises quaternions before use; its normalize_qt turns a zero one
        # into (0, 1, 0, 0), a half turn about X (measured on 4.2, 4.5 and 5.0).
        delta = matrix_from_quaternion(dq if np.any(dq) else (0.0, 1.0, 0.0, 0.0))
    else:
        delta = matrix_from_euler(as_array(obj.delta_rotation_euler), order)
    local = world_to_local(
        motion.positions, motion.rotations, p.parent_space, as_array(obj.delta_location), delta
    )
    if local.skewed:
        p.report.add_messages([Message.warning(
            f"The parent of {obj.name!r} is scaled unevenly; its baked orientation is the closest rotation "
            "and may look skewed."
        )])
    p.rotation_mode = order
    if quaternion:
        # Unchanged by parent and deltas: reuse the core's continuous quaternions.
        quat = motion.quaternions if local.rotations is motion.rotations else (
            hemisphere_continuous(quaternion_from_matrix(local.rotations))
        )
        rot_channels = [keyframes.Channel("rotation_quaternion", i, quat[:, i]) for i in range(4)]
    else:
        eul = euler_continuous(euler_from_matrix(local.rotations, order), order)
        rot_channels = [keyframes.Channel("rotation_euler", i, eul[:, i]) for i in range(3)]
    p.channels = [keyframes.Channel("location", i, local.locations[:, i]) for i in range(3)] + rot_channels
    for ch in p.channels:
        # Keys are float32: a finite float64 beyond its range would be stored as inf.
        if not (np.isfinite(ch.values).all() and np.abs(ch.values).max() < _FLOAT32_MAX):
            raise InvalidParameterError(
                f"The bake of {obj.name!r} produced a value on {ch.label} that a key cannot hold "
                "(non-finite or beyond single precision; is a parent scaled to almost zero?). Nothing was written.",
                "object",
            )


def _held(rec: bpy.types.PropertyGroup) -> list[dict]:
    """The user's keys a bake replaced, from its record (see keyframes.hold_keys)."""
    return json.loads(rec.held_keys_json) if rec.held_keys_json else []


def record_matches(obj: bpy.types.Object) -> bool:
    """Whether the object's bake record describes its current action and slot.

    Only then are the keys in the recorded range Pathglide's own: after the user
    assigns another action or slot (or renames the action) they are the user's.
    """
    rec = obj.pathglide.record
    action = compat.assigned_action(obj)
    if not (rec.is_baked and action is not None and rec.action_name == action.name):
        return False
    slot = compat.slot_identifier(obj)
    if rec.slot_identifier == slot:
        return True
    # Baked in Blender 4.2 (no slots), opened in 4.4+: the legacy action became a
    # slotted one with a single slot, which is the one the keys went into.
    return not rec.slot_identifier and compat.is_only_slot(obj)


def _check_keys(p: _Plan) -> None:
    """Refuse (unless ``replace``) when the user's own keys are in the way."""
    obj, spec = p.obj, p.spec
    assert spec is not None
    paths = [(c.data_path, c.index) for c in p.channels]
    _check_drivers(obj, paths)
    for data_path, index in paths:
        fc = compat.find_fcurve(obj, data_path, index)
        if fc is not None and (fc.mute or len(fc.modifiers)):
            why = "is muted" if fc.mute else f"has F-Curve modifiers ({', '.join(m.type.title() for m in fc.modifiers)})"
            raise InvalidParameterError(
                f"{data_path}[{index}] of {obj.name!r} {why}, which would change the baked motion; "
                "remove that first.",
                "object",
            )
    rec = obj.pathglide.record
    owned: tuple[set[tuple[str, int]], float, float] | None = None
    if record_matches(obj):
        owned = (set(record_channels(rec)), rec.frame_start, rec.frame_end)
    found = keyframes.keys_in_range(obj, paths, spec.frame_start, spec.frame_end, exclude=owned)
    # Keys the last bake replaced are held in its record, not in the curves: they were
    # given up once and need no Replace Keys again (the re-bake puts back those outside
    # its new range).
    if found and not p.options.replace:
        detail = ", ".join(f"{label} ({n} key{'s' if n > 1 else ''})" for label, n in found.items())
        raise InvalidParameterError(
            f"{obj.name!r} already has keys in frames {spec.frame_start}-{spec.frame_end} on {detail}. "
            "Nothing was changed. Turn on Replace Keys (--replace, replace=True) to overwrite them, "
            "or bake other frames.",
            "replace",
        )
    if found:
        p.report.add_messages([Message.warning(
            f"Replaced {sum(found.values())} existing key(s) of {obj.name!r} in frames "
            f"{spec.frame_start}-{spec.frame_end}; Clear Bake puts them back exactly."
        )])
    # Keys on the rotation channels not baked stay, but stop acting once the mode changes.
    baked = {c.data_path for c in p.channels}
    for fc in compat.object_fcurves(obj):
        path = fc.data_path
        if path.startswith("rotation_") and path not in baked and len(fc.keyframe_points):
            p.report.add_messages([Message.warning(
                f"{obj.name!r} keeps its keys on {path}, which no longer act once its rotation mode is "
                f"{p.rotation_mode.title()}."
            )])
            break


# ---------------------------------------------------------------------------- write
def _write(p: _Plan) -> None:
    obj, spec, motion = p.obj, p.spec, p.motion
    assert spec is not None and motion is not None and p.source is not None
    rec = obj.pathglide.record
    rebake = record_matches(obj)
    if rebake:
        # Our previous keys go first, wherever they were, and the user's keys the last
        # bake replaced come back: a re-bake is a Clear Bake followed by a bake.
        keyframes.take_back(obj, record_channels(rec), rec.frame_start, rec.frame_end, _held(rec))
        rec.held_keys_json = ""
    elif not rec.is_baked:
        # The first bake: remember what it changes, for Clear Bake.
        rec.previous_rotation_mode = obj.rotation_mode
        rec.previous_location = obj.location
        rec.previous_rotation_quaternion = obj.rotation_quaternion
        rec.previous_rotation_euler = obj.rotation_euler
        rec.previous_rotation_axis_angle = obj.rotation_axis_angle
    if p.source.fit is not None and p.source.curve is None:
        # A fitted path becomes a curve the user can see and edit (exact for cubic fits).
        conv = to_cubic_bezier(p.source.path)
        pts, left, right = conv.path.to_spline()
        p.source.curve = new_bezier_curve(f"{obj.name}FitPath", pts, left, right, False, p.scene_collection)
    if p.source.curve is not None:
        p.path_obj = p.source.curve
    paths = [(c.data_path, c.index) for c in p.channels]
    # The user's keys this bake replaces (only with Replace Keys) are held exactly.
    held = keyframes.hold_keys(obj, paths, spec.frame_start, spec.frame_end)
    action, created = compat.ensure_action(obj, f"{obj.name}Action")
    if not rebake:
        rec.created_action = created
    # Record first: keys of a write that fails half-way are still Pathglide's to clear.
    rec.is_baked = True
    rec.frame_start, rec.frame_end = spec.frame_start, spec.frame_end
    set_record_channels(rec, paths)
    rec.held_keys_json = json.dumps(held) if held else ""
    rec.action_name = action.name
    rec.slot_identifier = compat.slot_identifier(obj)
    obj.rotation_mode = p.rotation_mode
    interpolation = "LINEAR" if p.options.interpolation == "linear" else "BEZIER"
    keyframes.write_channels(obj, motion.frames, p.channels, interpolation)
    store_options(obj.pathglide, p.options, p.path_obj, p.source.spline, p.target_obj)
    p.report.status = "baked"
    p.report.frames_written = len(motion.frames)
    p.report.path_length = motion.path_length
    p.report.max_speed_deviation = motion.max_speed_deviation
    p.report.orientation = spec.orientation.to_text()
    p.report.max_angular_velocity = motion.max_angular_velocity
    p.report.max_angular_velocity_frame = motion.max_angular_velocity_frame
    p.report.add_messages(motion.messages)
    rec.max_angular_velocity = motion.max_angular_velocity
    rec.max_angular_velocity_frame = motion.max_angular_velocity_frame or 0
    rec.warnings_json = json.dumps(p.report.warnings)


# ---------------------------------------------------------------------------- entry
def bake(
    requests: Sequence[BakeRequest],
    *,
    scene: bpy.types.Scene | None = None,
    keep_going: bool = False,
) -> BakeReport:
    """Bake objects along paths; the operator, command line and Python API all call this.

    Parameters
    ----------
    requests : sequence of BakeRequest
    scene : bpy.types.Scene, optional
        Scene whose frame range is the default and whose frames are stepped for
        animated targets and parents; the context scene by default.
    keep_going : bool
        Write the objects that can be baked even when others fail.  Without it, a
        single failure means nothing is written and :class:`BakeError` is raised.

    Returns
    -------
    BakeReport

    Raises
    ------
    BakeError
        Without ``keep_going``, when any object cannot be baked (its report says why).
    """
    scene = scene or bpy.context.scene
    # Scripts often move objects just before baking; matrix_world is only brought up
    # to date by an evaluation, so evaluate before reading anything.
    for view_layer in scene.view_layers:
        view_layer.update()
    report = BakeReport(pathglide=__version__, blender=compat.blender_version_string())
    plans: list[_Plan] = []
    paths: dict[tuple[object, ...], object] = {}
    for req in requests:
        prefix = f"{req.where}: " if req.where else ""
        in_request: set[bpy.types.Object] = set()
        for item in req.objects:
            # Each name is resolved on its own, so one unknown name fails only itself.
            try:
                objects = resolve_objects([item], scene)
            except PathglideError as exc:
                label = item if isinstance(item, str) else getattr(item, "name", repr(item))
                report.objects.append(ObjectReport(object=label, error=prefix + str(exc)))
                continue
            for obj in objects:
                if obj in in_request:
                    continue  # overlapping names or globs within one request
                in_request.add(obj)
                rep = ObjectReport(object=obj.name)
                report.objects.append(rep)
                plan = _Plan(obj, req.options, rep, prefix=prefix, scene_collection=scene.collection)
                if any(q.obj == obj for q in plans):
                    plan.fail(f"{obj.name!r} is already baked by an earlier entry of this bake.")
                    continue
                plans.append(plan)
                try:
                    _prepare(plan, scene, paths)
                except PathglideError as exc:
                    plan.fail(str(exc))

    live = [p for p in plans if not p.failed]
    batch = {p.obj: p for p in live}
    try:
        _sample_animated(live, scene, set(batch))
    except PathglideError as exc:  # a parent space that breaks at some frame
        for p in live:
            if not p.failed:
                p.fail(str(exc))
    motions: dict[tuple[object, ...], Motion] = {}
    for p in _order_by_targets([p for p in live if not p.failed]):
        if p.failed:
            continue
        assert p.source is not None and p.spec is not None
        try:
            inputs = _inputs(p, batch)
            # Sources are shared between plans exactly when they are the same path (see `paths`).
            key = (id(p.source), p.spec, _inputs_key(inputs))
            if key not in motions:
                motions[key] = sample(p.source.path, p.spec, arclength=p.source.arclength, inputs=inputs)
            p.motion = motions[key]
            _to_channels(p)
            _check_keys(p)
        except PathglideError as exc:
            p.fail(str(exc))

    failures = [o for o in report.objects if o.status != "baked" and o.error]
    if failures and not keep_going:
        raise BakeError(
            "Nothing was baked: " + " ".join(o.error or "" for o in failures), report
        )
    for p in plans:
        if not p.failed:
            _write(p)
    return report


def clear_bake(objects: Iterable[bpy.types.Object]) -> list[str]:
    """Remove Pathglide's keys from objects and restore what the first bake changed.

    Keys outside the baked range and channels Pathglide did not bake are untouched;
    the user's keys a bake replaced (Replace Keys) are put back exactly (values,
    handles and their types, interpolation, easing, key type).  The rotation mode and
    the static location and rotation are restored; an action the bake created is
    removed again once it is empty.  Every object is checked
    before any is changed.

    Returns
    -------
    list of str
        Names of the objects that had a bake to clear.

    Raises
    ------
    InvalidParameterError
        An object is linked from a library, shares its action with another object,
        or no longer uses the action and slot its bake went into; nothing is changed.
    """
    baked = [o for o in objects if o.pathglide.record.is_baked]
    for obj in baked:
        rec = obj.pathglide.record
        if obj.library is not None:
            raise InvalidParameterError(f"{obj.name!r} is linked from a library; it cannot be changed.", "object")
        if not record_matches(obj):
            action = compat.assigned_action(obj)
            slot = compat.slot_identifier(obj)
            now = f"the action {action.name!r}" if action is not None else "no action"
            if action is not None and slot:
                now += f" (slot {slot!r})"
            raise InvalidParameterError(
                f"{obj.name!r} was baked into the action {rec.action_name!r}"
                + (f" (slot {rec.slot_identifier!r})" if rec.slot_identifier else "")
                + f" but now uses {now}; assign it again to clear the bake. Nothing was changed.",
                "object",
            )
        others = compat.action_other_users(obj)
        if others:
            raise InvalidParameterError(
                f"{obj.name!r} shares its action with {', '.join(map(repr, others))}; clearing would change them "
                "too. Make the action single-user first. Nothing was changed.",
                "object",
            )
    for obj in baked:
        rec = obj.pathglide.record
        action = compat.assigned_action(obj)
        keyframes.take_back(obj, record_channels(rec), rec.frame_start, rec.frame_end, _held(rec))
        rec.held_keys_json = ""
        if rec.created_action and action is not None and compat.action_is_empty(action):
            compat.unassign_action(obj)
            if action.users == 0:
                bpy.data.actions.remove(action)
        # Static values come back component by component: a user's curve on location X
        # must not keep the baked Y and Z.
        remaining = {(fc.data_path, fc.array_index) for fc in compat.object_fcurves(obj)}
        if rec.previous_rotation_mode:
            obj.rotation_mode = rec.previous_rotation_mode
        for data_path, previous in (
            ("location", rec.previous_location),
            ("rotation_quaternion", rec.previous_rotation_quaternion),
            ("rotation_euler", rec.previous_rotation_euler),
            ("rotation_axis_angle", rec.previous_rotation_axis_angle),
        ):
            prop = getattr(obj, data_path)
            for i in range(len(prop)):
                if (data_path, i) not in remaining:
                    prop[i] = previous[i]
        rec.is_baked = False
        rec.channels = ""
        rec.action_name = ""
        rec.slot_identifier = ""
    return [o.name for o in baked]
