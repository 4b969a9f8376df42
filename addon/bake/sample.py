"""Sample: each planned object's motion, in the core, as the channels to write.

The third phase of :func:`..bake`; it reads the scene and writes nothing.  Objects
are sampled so that a look-at target or up object baked in the same run comes
first: the objects depending on it then see its baked motion, not its current one.
Plans with the same path, spec and inputs share one sampled motion.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping, Sequence
from typing import cast

import bpy
import numpy as np
from numpy.typing import NDArray

from ...core.errors import InvalidParameterError, PathglideError
from ...core.messages import Message
from ...core.motion.reduction import SUBFRAMES, KeyFit, reduce_keys
from ...core.motion.sampling import Motion, sample
from ...core.orientation import OrientationInputs
from ...core.rotations.frames import parse_axis
from ..scene.arrays import as_array
from ..scene.surfaces import normals_under
from .animated import Key, Placement, place
from .bone import bone_channels
from .bone import rotation_mode as bone_rotation_mode
from .channels import RotationMode, check_storable, rotation_mode, to_channels
from .checks import check_channels, check_keys_in_the_way, rotation_keys_left
from .joins import Joined, join
from .keyframes import Channel
from .plan import AlongCurve, Fixed, FromObject, Input, ObjectPlan, OnSurface
from .segments import SegmentPlan, plan_segments


@dataclasses.dataclass(frozen=True)
class Between:
    """The exact channel values between frames, where they can be sampled there.

    Attributes
    ----------
    times : ndarray, shape (N,)
        Sample times, frames: every ``1 / SUBFRAMES`` of a frame for a bake with a key
        tolerance, else every half frame (frames included).
    values : ndarray, shape (N, C)
        The channels' exact values there (the channels of :class:`Sampled`, in order).
    metric : ndarray, shape (3, 3)
        Takes a location difference to world space (the parent's linear part).
    joints : ndarray of int
        The samples at the path's joints (where the motion may turn a corner).
    """

    times: NDArray[np.float64]
    values: NDArray[np.float64]
    metric: NDArray[np.float64]
    joints: NDArray[np.intp]


@dataclasses.dataclass(frozen=True)
class Sampled:
    """One object's motion, ready to write.

    Attributes
    ----------
    plan : ObjectPlan
    motion : Motion
        The world motion, one row per frame (F frames).
    channels : tuple of Channel
        Local location and rotation channels, F values each.
    rotation_mode : str
        The rotation mode for these channels (``"QUATERNION"``, ``"XYZ"`` ...), of the
        object or of the bone baked.
    segments : SegmentPlan
        What the bake does to the object's other segments (replaces, trims, joins).
    joined : Joined
        How it meets the segment before it (a blend's frames and largest shift).
    between : Between or None
        The exact motion between frames; ``None`` where it is known only at frames
        (``not_between`` says why).
    fit : KeyFit or None
        With a key tolerance: the keys fitted to ``between``.
    """

    plan: ObjectPlan
    motion: Motion
    channels: tuple[Channel, ...]
    rotation_mode: RotationMode
    segments: SegmentPlan
    joined: Joined
    between: Between | None = None
    not_between: str = ""
    fit: KeyFit | None = None

    @property
    def paths(self) -> list[tuple[str, int]]:
        """The channels as (data_path, index)."""
        return [(c.data_path, c.index) for c in self.channels]


#: Sampled motions by (path source identity, spec, inputs key).
_MotionCache = dict[tuple[object, ...], Motion]


def sample_all(plans: Sequence[ObjectPlan], scene: bpy.types.Scene) -> list[Sampled]:
    """The sampled motions of the plans that can be sampled, in the plans' order.

    The others' reports say why not; an object depending on one of them fails too.
    """
    placements = place(plans, scene)
    in_batch = {p.obj for p in plans if p.bone is None}
    done: dict[Key, Sampled] = {}
    baked = _Baked(in_batch, done)
    motions: _MotionCache = {}
    fits: _FitCache = {}
    for p in order_by_targets([p for p in plans if p.key in placements]):
        try:
            done[p.key] = _sample_one(p, placements[p.key], baked, motions, fits)
        except PathglideError as exc:
            p.target.fail(str(exc))
    return [done[p.key] for p in plans if p.key in done]


def order_by_targets(plans: Sequence[ObjectPlan]) -> list[ObjectPlan]:
    """Plans ordered so a look-at target or up object baked in the same run comes first.

    Plans in a loop of targets, and plans whose target is in one, fail and are left out.
    (Targets are objects: a bone baked in the run is never one.)
    """
    by_key = {p.key: p for p in plans}
    ordered: list[ObjectPlan] = []
    state: dict[Key, int] = {}  # 1 visiting, 2 done
    failed: set[Key] = set()

    def fail(p: ObjectPlan, message: str) -> None:
        failed.add(p.key)
        p.target.fail(message)

    def visit(p: ObjectPlan, chain: list[str]) -> None:
        s = state.get(p.key)
        if s == 2:
            return
        if s == 1:
            fail(p, f"Look-at targets and up objects form a loop ({' -> '.join(chain + [p.obj.name])}); break it.")
            return
        state[p.key] = 1
        for other, role in ((p.look_at_object, "look-at target"), (p.up_object, "up object")):
            dep = by_key.get((other, "")) if other is not None else None
            if dep is not None:
                visit(dep, chain + [p.obj.name])
                if dep.key in failed and p.key not in failed:
                    fail(p, f"Its {role} {dep.obj.name!r} could not be baked.")
        state[p.key] = 2
        ordered.append(p)

    for p in plans:
        visit(p, [])
    return [p for p in ordered if p.key not in failed]


@dataclasses.dataclass(frozen=True)
class _Baked:
    """The objects of this bake, and those sampled so far (``done`` grows as they are)."""

    in_batch: set[bpy.types.Object]
    done: Mapping[Key, Sampled]


def _sample_one(p: ObjectPlan, placement: Placement, baked: _Baked, motions: _MotionCache, fits: _FitCache) -> Sampled:
    """Sample one plan, convert it to channels and check the keys it would write."""
    inputs = _inputs(p, placement, baked)
    if isinstance(p.up, OnSurface):
        # Up is the surface normal where the object is: its positions come first (they do
        # not depend on the orientation), then the normals under them are its up.
        inputs.up = _normals_under(p, p.up, _motion(p, placement, inputs, motions).positions)
    motion = _motion(p, placement, inputs, motions)
    obj = p.obj
    mode: RotationMode
    if p.bone is not None and placement.bone_space is not None:
        mode = cast(RotationMode, bone_rotation_mode(obj, p.bone, p.quaternion))
        channels, messages = bone_channels(obj, p.bone, motion, placement.bone_space, mode)
    else:
        mode = rotation_mode(obj, p.quaternion)
        channels, messages = to_channels(obj, motion, placement.parent_space, mode)
    p.report.add_messages(messages)
    check_storable(obj, channels)
    paths = [(c.data_path, c.index) for c in channels]
    check_channels(obj, paths)
    segments = plan_segments(obj, p.target.bone, p.spec.frame_start, p.spec.frame_end, paths)
    p.report.add_messages(
        check_keys_in_the_way(obj, paths, p.spec.frame_start, p.spec.frame_end, p.replace, segments.owned())
    )
    p.report.add_messages(segments.messages(obj.name))
    joined = join(obj, segments, channels, p.join, p.blend_frames)
    p.report.add_messages(joined.messages)
    if joined.blended and p.spec.cycle:
        p.report.add_messages([Message.warning(
            f"`cycle` makes the loop seamless, but the blend changes its first {joined.blended} frame(s): the frame "
            "after the last no longer meets the first exactly."
        )])
    between, why_not = _between(p, placement, inputs, motions, mode, joined)
    if p.key_tolerance is not None:
        if between is None:
            raise InvalidParameterError(
                f"`key_tolerance` fits keys to the exact motion between frames, and {p.label}'s is known only at "
                f"frames: {why_not}. Bake it with a key per frame (no `key_tolerance`), or with `step`.",
                "key_tolerance",
            )
        _check_tolerance(p, motion)
        fit = _fit(p, between, mode, fits)
    else:
        fit = None
    s = Sampled(p, motion, joined.channels, mode, segments, joined, between, why_not, fit)
    if p.bone is None:
        # Keys on the rotation channels not baked stay, but stop acting once the mode changes.
        p.report.add_messages(rotation_keys_left(obj, {c.data_path for c in channels}, mode))
    return s


def _motion(p: ObjectPlan, placement: Placement, inputs: OrientationInputs, motions: _MotionCache) -> Motion:
    """The sampled motion of a plan with these inputs (shared with plans that have the same).

    A moving path is followed where it is at each frame (``placement.path_motion``).
    """
    # Sources are shared between plans exactly when they are the same path (see PathCache);
    # the path's motion then follows from the frames, which are in the spec.
    key = (id(p.source), p.spec, _inputs_key(inputs))
    if key not in motions:
        motions[key] = sample(p.source.path, p.spec, arclength=p.source.arclength, inputs=inputs,
                              path_motion=placement.path_motion)
    return motions[key]


def _between(
    p: ObjectPlan, placement: Placement, inputs: OrientationInputs, motions: _MotionCache, mode: RotationMode,
    joined: Joined,
) -> tuple[Between | None, str]:
    """The exact channels between frames (sub-frames with a key tolerance, else half frames), or why not.

    The motion is sampled again at those times; that needs every input at those
    times, which a still parent, path and inputs give (moving ones are read at frames).
    """
    if p.bone is not None:
        return None, "a bone's parents are read at frames"
    if placement.path_motion is not None:
        return None, "its path moves, and is read at frames"
    if placement.parent_space.ndim != 2:
        return None, "its parent moves, and is read at frames"
    if joined.blended:
        return None, "a blended join is worked out at frames"
    if isinstance(p.up, OnSurface) or any(
        isinstance(v, np.ndarray) and v.ndim >= 2 for v in (inputs.look_at, inputs.up, inputs.up_points)
    ):
        return None, "its target or up reference moves, and is read at frames"
    frames = p.spec.frames
    # The frames are among the samples: a method that works along its samples (a
    # rotation-minimising frame) starts where the per-frame bake starts.
    per_frame = SUBFRAMES if p.key_tolerance is not None else 2
    at = np.linspace(frames[0], frames[-1], (len(frames) - 1) * per_frame + 1)
    key = (id(p.source), p.spec, _inputs_key(inputs), at.size)
    if key not in motions:
        try:
            motion = sample(p.source.path, p.spec, arclength=p.source.arclength, inputs=inputs, at=at)
        except PathglideError as exc:
            if p.key_tolerance is not None:
                raise
            return None, f"sampling it between frames failed ({exc})"
        if p.key_tolerance is not None:
            # The motion may turn a corner where the path's segments meet: sampled there
            # too, so that a key can sit on it.
            joints = _joint_times(p, inputs, at, motion.parameters)
            # Joints closer together than a fiftieth of a frame (tiny path segments): the first.
            joints = joints[np.concatenate([[True], np.diff(joints) > 0.02])] if joints.size else joints
            if joints.size:
                # A joint within a fiftieth of a frame of a sample takes its place: Blender
                # takes keys closer than a hundredth of a frame for one and merges them ...
                near = np.clip(np.searchsorted(at, joints), 1, len(at) - 1)
                near = np.where(joints - at[near - 1] < at[near] - joints, near - 1, near)
                close = np.abs(at[near] - joints) < 0.02
                # ... unless the sample is a frame or a half frame, which must be checked: the
                # joint goes (the fit then rounds it with keys close by).
                kept = np.abs(np.mod(2 * at[near], 1.0)) > 1e-9
                at = at.copy()
                at[near[close & kept]] = joints[close & kept]
                at = np.union1d(at, joints[~close])
                motion = sample(p.source.path, p.spec, arclength=p.source.arclength, inputs=inputs, at=at)
        motions[key] = motion
    motion = motions[key]
    dense, _ = to_channels(p.obj, motion, placement.parent_space, mode)
    values = np.column_stack([c.values for c in dense])
    # The joints' samples: those at a whole path parameter (the times above are found to ~1e-8).
    # (Not the path's ends, where a follower may wait for many samples: no corner there.)
    u = motion.parameters
    whole = np.round(u)
    joints_at = np.flatnonzero((np.abs(u - whole) < 1e-6) & (whole > 0) & (whole < p.source.path.n_segments))
    return Between(motion.frames, values, placement.parent_space[:3, :3], joints_at), ""


def _joint_times(p: ObjectPlan, inputs: OrientationInputs, times: NDArray[np.float64],
                 u: NDArray[np.float64]) -> NDArray[np.float64]:
    """Times (frames) at which the path parameter ``u`` crosses a whole number (a joint of
    the path) between samples, shape (J,), to ~1e-9 of the parameter.

    Regula falsi within each bracket of samples (the Illinois variant), every joint at
    once: each step samples the motion at the joints' current estimates.
    """
    a, b = np.floor(u[:-1]), np.floor(u[1:])
    cross = np.flatnonzero((a != b) & (np.abs(np.diff(u)) < 1.0))
    joint = np.maximum(a[cross], b[cross])
    t0, t1 = times[cross].copy(), times[cross + 1].copy()
    f0, f1 = u[cross] - joint, u[cross + 1] - joint
    inside = (f0 != 0) & (f1 != 0)
    t0, t1, f0, f1, joint = t0[inside], t1[inside], f0[inside], f1[inside], joint[inside]
    t = t0
    for _ in range(12):
        if not t0.size:
            break
        t = (t0 * f1 - t1 * f0) / (f1 - f0)
        f = sample(p.source.path, p.spec, arclength=p.source.arclength, inputs=inputs, at=t).parameters - joint
        if np.abs(f).max() < 1e-9:
            break
        left = np.sign(f) == np.sign(f0)
        # Illinois: halve the value kept on the side that did not move.
        f1 = np.where(left, f1 * 0.5, f)
        t1 = np.where(left, t1, t)
        f0 = np.where(left, f, f0 * 0.5)
        t0 = np.where(left, t, t0)
    return t[(t > times[cross][inside] + 1e-6) & (t < times[cross + 1][inside] - 1e-6)] if t0.size else t0


#: Key fits by (channel values, rotation mode, tolerances): objects with the same motion share one.
_FitCache = dict[tuple[object, ...], KeyFit]


def _fit(p: ObjectPlan, between: Between, mode: RotationMode, fits: _FitCache) -> KeyFit:
    """The fewest keys within the plan's tolerances of the exact motion between frames."""
    assert p.key_tolerance is not None
    key = (between.values.tobytes(), between.times.tobytes(), between.metric.tobytes(), mode, p.key_tolerance,
           p.angle_tolerance)
    if key not in fits:
        fits[key] = reduce_keys(between.times, between.values, mode, p.key_tolerance, p.angle_tolerance,
                                metric=between.metric, joints=between.joints)
    return fits[key]


def _check_tolerance(p: ObjectPlan, motion: Motion) -> None:
    """Refuse a key tolerance as large as the motion itself (a handful of keys, nothing left of it)."""
    tol = p.key_tolerance
    assert tol is not None
    extent = float(np.linalg.norm(motion.positions - motion.positions.mean(axis=0), axis=1).max())
    if tol >= 0.5 * extent:
        raise InvalidParameterError(
            f"A `key_tolerance` of {tol:g} is as large as the motion of {p.label} itself (it stays within {extent:.4g} "
            f"of one point): the keys would not follow it. Choose a tolerance well below {0.5 * extent:.4g}.",
            "key_tolerance",
        )


#: An object farther from the surface it rides than this fraction of the surface's size is warned of.
FAR_FROM_SURFACE = 0.1


def _normals_under(p: ObjectPlan, up: OnSurface, positions: NDArray[np.float64]) -> NDArray[np.float64]:
    normals, distance = normals_under(up.surface.mesh, positions)
    size = up.surface.mesh.size
    far = distance > FAR_FROM_SURFACE * size
    if far.any():
        i = int(np.argmax(distance))
        p.report.add_messages([Message.warning(
            f"The path leaves the surface {up.obj.name!r} that gives up: {int(far.sum())} frame(s) farther than "
            f"{FAR_FROM_SURFACE * size:.3g} from it (at most {distance[i]:.3g}, frame {int(p.spec.frames[i])}); "
            "up there is the normal of the nearest surface point."
        )])
    return normals


def _inputs(p: ObjectPlan, placement: Placement, baked: _Baked) -> OrientationInputs:
    """Everything the orientation needs from the scene, as arrays."""
    inputs = OrientationInputs(tilt=p.source.tilt)
    if p.look_at is not None:
        _set_look_at(inputs, p.look_at, p, placement, baked)
    if p.up is not None:
        _set_up(inputs, p.up, p, placement, baked)
    return inputs


def _set_look_at(inputs: OrientationInputs, look_at: Input, p: ObjectPlan, placement: Placement, baked: _Baked) -> None:
    if isinstance(look_at, Fixed):
        inputs.look_at = np.asarray(look_at.value, dtype=np.float64)
    elif isinstance(look_at, FromObject):
        inputs.look_at = _object_motion(p, look_at.obj, placement, baked, "look-at target")[0]
    elif isinstance(look_at, AlongCurve):
        inputs.look_at_path = look_at.source.arclength


def _set_up(inputs: OrientationInputs, up: Input, p: ObjectPlan, placement: Placement, baked: _Baked) -> None:
    if isinstance(up, Fixed):
        inputs.up = np.asarray(up.value, dtype=np.float64)
    elif isinstance(up, AlongCurve):
        inputs.up_path = up.source.arclength
    elif isinstance(up, FromObject):
        positions, rotations = _object_motion(p, up.obj, placement, baked, "up object")
        if up.axis is None:
            inputs.up_points = positions
        else:
            index, sign = parse_axis(up.axis, "up")
            inputs.up = sign * rotations[..., :, index]


def _object_motion(
    p: ObjectPlan, other: bpy.types.Object, placement: Placement, baked: _Baked, role: str
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Positions ``(3,)`` or ``(F, 3)`` and rotations ``(3, 3)`` or ``(F, 3, 3)`` of an input object.

    An object baked in this run gives its sampled motion, held at its ends as its
    keys will be; a moving one its sampled world matrices; any other its current one.
    """
    if other in baked.in_batch:
        dep = baked.done.get((other, ""))
        if dep is None:  # ordered before this plan, so it failed
            raise InvalidParameterError(
                f"Its {role} {other.name!r} could not be baked.", "up" if role == "up object" else "look_at"
            )
        motion = dep.motion
        idx = np.clip(p.spec.frames.astype(int) - dep.plan.spec.frame_start, 0, len(motion.frames) - 1)
        return motion.positions[idx], motion.rotations[idx]
    world = placement.worlds.get(other)
    m = world if world is not None else as_array(other.matrix_world)
    rot = m[..., :3, :3]
    return m[..., :3, 3], rot / np.linalg.norm(rot, axis=-2, keepdims=True)


def _inputs_key(inputs: OrientationInputs) -> tuple[object, ...]:
    """A cache key for inputs: array bytes, and tables by identity."""
    out: list[object] = []
    for field in dataclasses.fields(inputs):
        value = getattr(inputs, field.name)
        if isinstance(value, np.ndarray):
            out.append(value.tobytes() + bytes(str(value.shape), "ascii"))
        else:
            out.append(id(value) if value is not None else None)
    return tuple(out)
