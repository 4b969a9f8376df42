"""Interpolate Keys: the keys of chosen F-Curves re-interpolated by a family of the lecture,
and Restore Keys.

One function, :func:`interpolate`, serves the Graph Editor's operator, the command line
(``pathglide interpolate``) and the Python API (``pathglide.interpolate_keys``);
:func:`restore` gives the original keys back (``pathglide restore-keys``,
``pathglide.restore_keys``, the operator Restore Keys).

What is written
---------------
* **Scalar channels** (any property: transforms, custom properties, a light's energy,
  a shape key's value) keep their keys: :func:`...core.keys.slopes.bezier_keys` gives
  the Bézier keys whose handles (a third of the way along each interval, type FREE)
  make each segment exactly the family's cubic in time; the same frames and, for the
  interpolating families, the same values.  A family that is not cubic (Lagrange) is
  written as the fewest extra keys within the tolerance.
* **Rotation channels** (``rotation_quaternion``, ``rotation_euler``,
  ``rotation_axis_angle`` and their deltas, of the object or of a pose bone) are
  interpolated as rotations by :func:`...core.rotations.quaternion.interpolate_keys`
  (slerp, squad, Bézier) through the rotations at the frames any component is keyed,
  and written one key per frame from the first key to the last (and at every key):
  quaternions stay in one hemisphere, Euler angles continuous (each frame the triple
  nearest the previous one), never component by component.
* **Speed control** (a timing and frames): the channels together are one curve in
  value space through their key poses, moved along at the timing between the frames
  by :func:`...core.keys.poses.retime_poses`, one key per frame.

Nothing changes until every channel has been checked and computed.  Before an F-Curve
is first changed, all its keys (values, handles and their types, interpolation,
easing, key type) are kept as JSON in a custom property of its action
(:data:`RECORD`, one entry per slot and channel); interpolating again keeps the first
original, and :func:`restore` puts it back exactly.
"""

from __future__ import annotations

import dataclasses
import functools
import json
import math
from collections.abc import Callable, Iterable, Sequence
from typing import Any, cast

import bpy
import numpy as np
from numpy.typing import NDArray

from ...core.datapaths import bone_prefix
from ...core.errors import InvalidParameterError, PathglideError
from ...core.keys.families import KeyFamily
from ...core.keys.poses import retime_poses
from ...core.keys.slopes import KEY_PARAMS, bezier_keys
from ...core.messages import Message
from ...core.registry import did_you_mean
from ...core.requests.interpolate import TCB, InterpolateOptions
from ...core.rotations.matrices import (
    EULER_ORDERS,
    euler_continuous,
    euler_from_matrix,
    hemisphere_continuous,
    matrix_from_euler,
    matrix_from_quaternion,
    quaternion_from_matrix,
)
from ...core.rotations.quaternion import interpolate_keys as interpolate_rotations
from ...core.timing import DistanceFunction
from .. import compat
from ..scene.objects import find_object
from . import keyframes

#: The custom property of an action that keeps the original keys of its re-interpolated
#: F-Curves (hidden from the Custom Properties panel by its leading underscore).
RECORD = "_pathglide_original_keys"

#: Rotation data paths (the last part of a path) and how many components each has.
ROTATIONS = {
    "rotation_quaternion": 4, "delta_rotation_quaternion": 4,
    "rotation_euler": 3, "delta_rotation_euler": 3,
    "rotation_axis_angle": 4,
}

_ENUM = {
    name: {k: i.value for k, i in cast(bpy.types.EnumProperty, bpy.types.Keyframe.bl_rna.properties[name]).enum_items.items()}
    for name in ("interpolation", "handle_left_type", "type")
}
_BEZIER = _ENUM["interpolation"]["BEZIER"]
_FREE = _ENUM["handle_left_type"]["FREE"]

FloatArray = NDArray[np.float64]


# ---------------------------------------------------------------------------- channels
@dataclasses.dataclass(frozen=True)
class Target:
    """One F-Curve to re-interpolate.

    Attributes
    ----------
    owner : bpy.types.ID
        What the F-Curve animates: the object, its data (a light, a camera) or its shape keys.
    prefix : str
        How a path on the owner is written from the object: ``""``, ``"data."``,
        ``"data.shape_keys."``.
    fcurve : bpy.types.FCurve
    """

    owner: Any
    prefix: str
    fcurve: bpy.types.FCurve

    @property
    def path(self) -> str:
        return self.fcurve.data_path

    @property
    def index(self) -> int:
        return self.fcurve.array_index

    @property
    def label(self) -> str:
        """The channel as the user writes it from the object: ``data.energy[0]``."""
        return f"{self.prefix}{self.path}[{self.index}]"

    @property
    def where(self) -> str:
        return f"{self.label} of {self.owner.name!r}"


def owners_of(obj: bpy.types.Object) -> list[tuple[Any, str]]:
    """The data-blocks whose F-Curves belong to an object: itself, its data, its shape keys."""
    out: list[tuple[Any, str]] = [(obj, "")]
    data: Any = obj.data
    if data is not None and getattr(data, "animation_data", None) is not None:
        out.append((data, "data."))
    keys = getattr(data, "shape_keys", None) if data is not None else None
    if keys is not None and keys.animation_data is not None:
        out.append((keys, "data.shape_keys."))
    return out


def _targets_of(owner: Any, prefix: str) -> list[Target]:
    return [Target(owner, prefix, fc) for fc in compat.object_fcurves(owner)]


def _owner_for(obj: bpy.types.Object, path: str) -> tuple[Any, str, str]:
    """The owner a path written from the object is on, its prefix, and the path on it."""
    data: Any = obj.data
    if path.startswith("data.shape_keys."):
        return getattr(data, "shape_keys", None), "data.shape_keys.", path[len("data.shape_keys."):]
    if path.startswith("data."):
        return data, "data.", path[len("data."):]
    return obj, "", path


def resolve_channels(obj: bpy.types.Object, channels: Sequence[tuple[str, int | None]], bone: str | None = None) -> list[Target]:
    """The F-Curves the channels name (every F-Curve of the object, or of the bone, when none).

    Raises
    ------
    InvalidParameterError
        A bone or channel that does not exist (the closest suggested); nothing animated.
    """
    if bone is not None:
        pose = obj.pose
        if pose is None:
            raise InvalidParameterError(f"{obj.name!r} is not an armature; it has no bone {bone!r}.", "bone")
        if pose.bones.get(bone) is None:
            names = [b.name for b in pose.bones]
            raise InvalidParameterError(
                f"{obj.name!r} has no bone called {bone!r}{did_you_mean(bone, names, 'bones')}.", "bone"
            )
    everything = [t for owner, prefix in owners_of(obj) for t in _targets_of(owner, prefix)]
    if not channels:
        found = [t for t in everything if t.owner == obj]
        if bone is not None:
            found = [t for t in found if t.path.startswith(bone_prefix(bone) + ".")]
        if not found:
            what = f"the bone {bone!r} of {obj.name!r}" if bone is not None else repr(obj.name)
            raise InvalidParameterError(f"{what} has no F-Curves to interpolate (no keys).", "object")
        return found
    out: list[Target] = []
    for path, index in channels:
        owner, prefix, rest = _owner_for(obj, path)
        hits = [t for t in everything if t.owner == owner and t.path == rest and (index is None or t.index == index)]
        if not hits:
            written = path + (f"[{index}]" if index is not None else "")
            if not everything:
                raise InvalidParameterError(f"{obj.name!r} has no animation (no F-Curves); nothing to interpolate.", "channels")
            choices = [t.label for t in everything] + sorted({t.prefix + t.path for t in everything})
            raise InvalidParameterError(
                f"{obj.name!r} has no F-Curve {written!r}{did_you_mean(written, choices, 'its F-Curves')}. "
                "Nothing was changed.", "channels",
            )
        out.extend(t for t in hits if t not in out)
    return out


def fcurve_owner(fcurve: bpy.types.FCurve, objects: Iterable[bpy.types.Object]) -> Target | None:
    """The target of an F-Curve (as the Graph Editor lists it) among objects and their data."""
    action = fcurve.id_data
    for obj in objects:
        for owner, prefix in owners_of(obj):
            if compat.assigned_action(owner) != action:
                continue
            found = compat.find_fcurve(owner, fcurve.data_path, fcurve.array_index)
            if found == fcurve:
                return Target(owner, prefix, fcurve)
    return None


# ---------------------------------------------------------------------------- reading and checking
def _keys(fc: bpy.types.FCurve) -> tuple[FloatArray, FloatArray]:
    kp = fc.keyframe_points
    co = np.empty(2 * len(kp), dtype=np.float64)
    kp.foreach_get("co", co)
    return co[0::2].copy(), co[1::2].copy()


def _check_owner(owner: Any) -> None:
    if owner.library is not None:
        raise InvalidParameterError(f"{owner.name!r} is linked from a library; its keys cannot be changed. Nothing was changed.", "object")
    ad = owner.animation_data
    if ad is not None and ad.use_tweak_mode:
        raise InvalidParameterError(
            f"{owner.name!r} is in NLA tweak mode; leave tweak mode (Tab in the NLA editor) first. Nothing was changed.",
            "object",
        )
    action = compat.assigned_action(owner)
    if action is not None and action.library is not None:
        raise InvalidParameterError(
            f"The action {action.name!r} of {owner.name!r} is linked from a library; make it local to change its "
            "keys. Nothing was changed.", "object",
        )


def check_target(target: Target) -> tuple[FloatArray, FloatArray]:
    """The keys of a target (frames, values), after checking it may be re-interpolated.

    Raises
    ------
    InvalidParameterError
        A linked data-block or action, NLA tweak mode, a locked or driven channel, fewer
        than two keys, two keys on one frame.
    """
    _check_owner(target.owner)
    fc = target.fcurve
    if fc.lock:
        raise InvalidParameterError(f"{target.where} is locked; unlock it to interpolate its keys. Nothing was changed.", "channels")
    ad = target.owner.animation_data
    if ad is not None and ad.drivers.find(target.path, index=target.index) is not None:
        raise InvalidParameterError(
            f"{target.where} is controlled by a driver, which overrides its keys. Nothing was changed.", "channels"
        )
    frames, values = _keys(fc)
    if len(frames) == 0:
        raise InvalidParameterError(f"{target.where} has no keys to interpolate. Nothing was changed.", "channels")
    if len(frames) == 1:
        raise InvalidParameterError(
            f"{target.where} has one key (at frame {frames[0]:g}); there is nothing to interpolate between. "
            "Nothing was changed.", "channels",
        )
    order = np.argsort(frames, kind="stable")
    frames, values = frames[order], values[order]
    same = np.flatnonzero(np.diff(frames) <= 0)
    if same.size:
        raise InvalidParameterError(
            f"{target.where} has two keys on frame {frames[same[0]]:g}; delete one first. Nothing was changed.", "channels"
        )
    if not (np.isfinite(frames).all() and np.isfinite(values).all()):
        raise InvalidParameterError(f"{target.where} has a key that is not a finite number. Nothing was changed.", "channels")
    return frames, values


# ---------------------------------------------------------------------------- the record
def _slot_key(owner: Any) -> str:
    return compat.slot_identifier(owner)


def _record(action: bpy.types.Action) -> dict[str, dict[str, dict]]:
    raw = action.get(RECORD)
    if not raw:
        return {}
    try:
        data = json.loads(str(raw))
    except ValueError:
        return {}
    return data if isinstance(data, dict) else {}


def _save_record(action: bpy.types.Action, data: dict[str, dict[str, dict]]) -> None:
    data = {slot: entries for slot, entries in data.items() if entries}
    if data:
        action[RECORD] = json.dumps(data, separators=(",", ":"))
    elif action.get(RECORD) is not None:
        del action[RECORD]


def _slot_entries(owner: Any, data: dict[str, dict[str, dict]]) -> tuple[str, dict[str, dict]]:
    """The record's entries for the owner's slot (a 4.2 record, without slots, read on 4.4+
    belongs to the action's only slot)."""
    key = _slot_key(owner)
    if key in data or not key:
        return key, data.get(key, {})
    if "" in data and compat.is_only_slot(owner):
        return "", data[""]
    return key, {}


def _channel_key(path: str, index: int) -> str:
    return f"{path}[{index}]"


def recorded_channels(owner: Any) -> list[str]:
    """The channels of an owner (``location[2]``) whose original keys are kept."""
    action = compat.assigned_action(owner)
    if action is None:
        return []
    return sorted(_slot_entries(owner, _record(action))[1])


def _keep_originals(targets: Sequence[Target]) -> None:
    """Keep the keys of every target not kept already, in its action's record."""
    by_action: dict[Any, list[Target]] = {}
    for t in targets:
        action = compat.assigned_action(t.owner)
        assert action is not None
        by_action.setdefault(action, []).append(t)
    for action, group in by_action.items():
        data = _record(action)
        for t in group:
            slot, entries = _slot_entries(t.owner, data)
            key = _channel_key(t.path, t.index)
            if key in entries:
                continue  # interpolated before: the first original stays
            held = keyframes.hold_keys(t.owner, [(t.path, t.index)], -math.inf, math.inf)
            entry = held[0]
            entry["extrapolation"] = t.fcurve.extrapolation
            entries[key] = entry
            data[slot] = entries
        _save_record(action, data)


# ---------------------------------------------------------------------------- writing
def _write_bezier(fc: bpy.types.FCurve, co: FloatArray, left: FloatArray, right: FloatArray, keep_types: NDArray[np.int32] | None) -> None:
    """Replace the keys of ``fc`` by Bézier keys with FREE handles, shapes (k, 2)."""
    kp = fc.keyframe_points
    k = len(co)
    kp.clear()
    kp.add(k)
    kp.foreach_set("co", co.astype(np.float32).ravel())
    kp.foreach_set("handle_left", left.astype(np.float32).ravel())
    kp.foreach_set("handle_right", right.astype(np.float32).ravel())
    free = np.full(k, _FREE, dtype=np.int32)
    kp.foreach_set("handle_left_type", free)
    kp.foreach_set("handle_right_type", free)
    kp.foreach_set("interpolation", np.full(k, _BEZIER, dtype=np.int32))
    if keep_types is not None and len(keep_types) == k:
        kp.foreach_set("type", keep_types)
    fc.update()


def _write_per_frame(fc: bpy.types.FCurve, frames: FloatArray, values: FloatArray) -> None:
    """Replace the keys of ``fc`` by one Bézier key per frame (automatic clamped handles)."""
    kp = fc.keyframe_points
    kp.clear()
    kp.add(len(frames))
    co = np.empty(2 * len(frames), dtype=np.float32)
    co[0::2], co[1::2] = frames, values
    kp.foreach_set("co", co)
    kp.foreach_set("interpolation", np.full(len(frames), _BEZIER, dtype=np.int32))
    fc.update()


def _key_types(fc: bpy.types.FCurve) -> NDArray[np.int32]:
    kp = fc.keyframe_points
    types = np.empty(len(kp), dtype=np.int32)
    kp.foreach_get("type", types)
    co = np.empty(2 * len(kp), dtype=np.float64)
    kp.foreach_get("co", co)
    return types[np.argsort(co[0::2], kind="stable")]


# ---------------------------------------------------------------------------- the result
@dataclasses.dataclass
class ChannelResult:
    """What happened to one channel."""

    channel: str
    owner: str
    keys_before: int
    keys_after: int
    written: str  # "bezier" (the keys kept, handles set), "per-frame" (rotations, speed control)
    exact: bool = True
    max_error: float = 0.0

    def to_dict(self) -> dict[str, Any]:
        return dataclasses.asdict(self)


@dataclasses.dataclass
class InterpolateResult:
    """What :func:`interpolate` did."""

    family: str
    channels: list[ChannelResult]
    messages: list[Message] = dataclasses.field(default_factory=list)

    def to_dict(self) -> dict[str, Any]:
        return {
            "family": self.family,
            "channels": [c.to_dict() for c in self.channels],
            "keys_written": sum(c.keys_after for c in self.channels),
            "messages": [str(m) for m in self.messages],
        }


# ---------------------------------------------------------------------------- planning
@dataclasses.dataclass
class _Plan:
    """Everything to write, computed before anything is written."""

    #: Each F-Curve to change and the function that writes its new keys.
    writes: list[tuple[Target, Callable[[], None]]] = dataclasses.field(default_factory=list)
    results: list[ChannelResult] = dataclasses.field(default_factory=list)
    messages: list[Message] = dataclasses.field(default_factory=list)


def _rotation_groups(targets: Sequence[Target]) -> tuple[list[Target], dict[tuple[Any, str], list[Target]]]:
    """Scalar targets, and rotation targets grouped by (owner, data path) with all their components."""
    scalars: list[Target] = []
    groups: dict[tuple[Any, str], list[Target]] = {}
    for t in targets:
        last = t.path.rsplit(".", 1)[-1]
        if last in ROTATIONS:
            groups.setdefault((t.owner, t.path), [])
        else:
            scalars.append(t)
    for (owner, path), members in groups.items():
        prefix = next(t.prefix for t in targets if t.owner == owner and t.path == path)
        want = ROTATIONS[path.rsplit(".", 1)[-1]]
        for i in range(want):
            fc = compat.find_fcurve(owner, path, i)
            if fc is not None:
                members.append(Target(owner, prefix, fc))
        if len(members) != want:
            have = ", ".join(str(m.index) for m in members)
            raise InvalidParameterError(
                f"{prefix}{path} of {owner.name!r} is keyed on {len(members)} of its {want} components ({have}); a "
                f"rotation is interpolated as a whole: key every component. Nothing was changed.", "channels",
            )
    return scalars, groups


def _values_at(t: Target, frames: FloatArray, own_frames: FloatArray, own_values: FloatArray) -> FloatArray:
    """A channel's values at frames: its own key where it has one, Blender's curve elsewhere."""
    out = np.empty(len(frames))
    pos = np.searchsorted(own_frames, frames)
    evaluate = t.fcurve.evaluate
    for i, (f, p) in enumerate(zip(frames.tolist(), pos.tolist())):
        if p < len(own_frames) and own_frames[p] == f:
            out[i] = own_values[p]
        else:
            out[i] = evaluate(f)
    return out


def _euler_order(owner: Any, path: str) -> str:
    head = path.rsplit(".", 1)[0] if "." in path else ""
    struct = owner.path_resolve(head) if head else owner
    mode = getattr(struct, "rotation_mode", "XYZ")
    return mode if mode in EULER_ORDERS else "XYZ"


def _to_quaternions(kind: str, values: FloatArray, order: str, where: str) -> FloatArray:
    if kind.endswith("quaternion"):
        if (np.linalg.norm(values, axis=1) < 1e-12).any():
            raise InvalidParameterError(f"{where} has a zero quaternion key; it is no rotation. Nothing was changed.", "channels")
        return values
    if kind.endswith("euler"):
        return quaternion_from_matrix(matrix_from_euler(values, order))
    angle, axis = values[:, 0], values[:, 1:]
    norm = np.linalg.norm(axis, axis=1)
    bad = (norm < 1e-12) & (np.abs(angle) > 0)
    if bad.any():
        raise InvalidParameterError(f"{where} has an axis-angle key with a zero axis. Nothing was changed.", "channels")
    unit = np.where(norm[:, None] > 1e-12, axis / np.where(norm > 1e-12, norm, 1.0)[:, None], [0.0, 0.0, 1.0])
    return np.column_stack([np.cos(angle / 2), np.sin(angle / 2)[:, None] * unit])


def _from_quaternions(kind: str, q: FloatArray, first: FloatArray, order: str) -> FloatArray:
    """Rotations as the channel stores them, continuous, starting from the first key's own form."""
    if kind.endswith("quaternion"):
        q = hemisphere_continuous(q)
        return -q if float(np.dot(q[0], first)) < 0 else q
    if kind.endswith("euler"):
        euler = euler_from_matrix(matrix_from_quaternion(q), order)
        return euler_continuous(np.vstack([first, euler]), order)[1:]
    q = hemisphere_continuous(q)
    v = q[:, 1:]
    norm = np.linalg.norm(v, axis=1)
    angle = 2.0 * np.arctan2(norm, q[:, 0])
    axis = np.empty_like(v)
    prev = first[1:] / max(float(np.linalg.norm(first[1:])), 1e-300)
    for i in range(len(q)):  # the axis of a zero rotation is the previous one
        axis[i] = v[i] / norm[i] if norm[i] > 1e-12 else prev
        prev = axis[i]
    return np.column_stack([angle, axis])


def _frames_through(keys: FloatArray) -> FloatArray:
    """Every whole frame from the first key to the last, and the keys' own frames."""
    whole = np.arange(math.ceil(keys[0]), math.floor(keys[-1]) + 1, dtype=np.float64)
    return np.unique(np.concatenate([whole, keys]).astype(np.float32).astype(np.float64))


def _plan_rotation(plan: _Plan, members: list[Target], method: str) -> None:
    owner, path = members[0].owner, members[0].path
    kind = path.rsplit(".", 1)[-1]
    read = [check_target(m) for m in members]
    frames = np.unique(np.concatenate([f for f, _ in read]))
    values = np.column_stack([_values_at(m, frames, f, v) for m, (f, v) in zip(members, read)])
    order = _euler_order(owner, path) if kind.endswith("euler") else "XYZ"
    where = f"{members[0].prefix}{path} of {owner.name!r}"
    keys = _to_quaternions(kind, values, order, where)
    at = _frames_through(frames)
    try:
        q = interpolate_rotations(keys, frames, at, method)
    except PathglideError as exc:
        raise InvalidParameterError(f"{where}: {exc}", "channels") from None
    out = _from_quaternions(kind, q, values[0], order)
    for j, m in enumerate(members):
        plan.writes.append((m, functools.partial(_write_per_frame, m.fcurve, at, out[:, j])))
        plan.results.append(ChannelResult(m.label, owner.name, len(read[j][0]), len(at), "per-frame"))
    plan.messages.append(Message.info(
        f"{where} was interpolated as a rotation ({method}) through {len(frames)} keys, written one key per frame "
        f"({len(at)} frames)."
    ))


def _key_params_for(frames: FloatArray, rows: FloatArray | None, family: KeyFamily, used: NDArray[np.bool_]) -> dict[str, FloatArray]:
    """Per-key tension, continuity and bias of keys at ``frames``, each shape (n,): a row's
    where one gives the key's frame, the family's elsewhere."""
    if rows is None:
        return {}
    out = np.tile([family.value(k) for k in TCB], (len(frames), 1))
    hit = np.abs(rows[:, 0][:, None] - frames[None, :]) < 1e-3  # (r, n)
    for r, n in zip(*np.nonzero(hit)):
        out[n] = rows[r, 1:]
        used[r] = True
    return {k: out[:, i] for i, k in enumerate(TCB) if k in KEY_PARAMS[family.name]}


def _handle_slopes(members: Sequence[Target]) -> dict[str, FloatArray]:
    """The slopes the keys' own handles give, incoming and outgoing, each (n, c): the
    Hermite family's given slopes."""
    ins, outs = [], []
    for t in members:
        kp = t.fcurve.keyframe_points
        n = len(kp)
        bufs = {}
        for name in ("co", "handle_left", "handle_right"):
            buf = np.empty(2 * n, dtype=np.float64)
            kp.foreach_get(name, buf)
            bufs[name] = buf.reshape(n, 2)
        order = np.argsort(bufs["co"][:, 0], kind="stable")
        co, hl, hr = (bufs[k][order] for k in ("co", "handle_left", "handle_right"))
        with np.errstate(divide="ignore", invalid="ignore"):
            ins.append(np.nan_to_num((co[:, 1] - hl[:, 1]) / (co[:, 0] - hl[:, 0]), posinf=0.0, neginf=0.0))
            outs.append(np.nan_to_num((hr[:, 1] - co[:, 1]) / (hr[:, 0] - co[:, 0]), posinf=0.0, neginf=0.0))
    return {"slopes_in": np.column_stack(ins), "slopes_out": np.column_stack(outs)}


def _plan_scalars(plan: _Plan, scalars: list[Target], family: KeyFamily, ends: str, tolerance: float,
                  key_params: FloatArray | None) -> None:
    read = {t: check_target(t) for t in scalars}
    # Channels keyed at the same frames are interpolated together, (n, c) in one call.
    groups: dict[bytes, list[Target]] = {}
    for t in scalars:
        groups.setdefault(read[t][0].tobytes(), []).append(t)
    used = np.zeros(len(key_params) if key_params is not None else 0, dtype=bool)
    said: list[Message] = []
    for members in groups.values():
        frames = read[members[0]][0]
        values = np.column_stack([read[t][1] for t in members])
        params = _key_params_for(frames, key_params, family, used)
        if family.name == "hermite":
            params.update(_handle_slopes(members))
        try:
            keys = bezier_keys(frames, values, family, ends=ends, tolerance=tolerance, key_params=params)
        except PathglideError as exc:
            names = ", ".join(t.label for t in members)
            raise type(exc)(f"{names} of {members[0].owner.name!r}: {exc}", exc.parameter) from None
        said += [m for m in keys.messages if m not in said]
        if not keys.changed:  # nothing to interpolate (refused above; kept as the core's word)
            continue
        co, left, right = (np.asarray(a, dtype=np.float64) for a in (keys.co, keys.handle_left, keys.handle_right))
        for j, t in enumerate(members):
            types = _key_types(t.fcurve)
            plan.writes.append((t, functools.partial(_write_bezier, t.fcurve, co[:, j], left[:, j], right[:, j], types)))
            plan.results.append(ChannelResult(
                t.label, t.owner.name, len(frames), len(co), "bezier", bool(keys.exact), float(keys.max_error),
            ))
    if key_params is not None and not used.all():
        missing = key_params[~used, 0]
        raise InvalidParameterError(
            f"`key_params` has a row for frame {missing[0]:g}, where no channel has a key. Nothing was changed.",
            "key_params",
        )
    plan.messages.extend(said)


def _plan_retimed(plan: _Plan, targets: list[Target], family: KeyFamily, timing: DistanceFunction,
                  frames_range: tuple[int, int], ends: str) -> None:
    for t in targets:
        last = t.path.rsplit(".", 1)[-1]
        if last in ROTATIONS and not last.endswith("euler"):
            raise InvalidParameterError(
                f"{t.where}: speed control moves channels through value space; a {last} is not moved component by "
                "component. Interpolate it without `timing`, or key Euler angles. Nothing was changed.", "timing",
            )
    read = {t: check_target(t) for t in targets}
    poses = np.unique(np.concatenate([f for f, _ in read.values()]))
    values = np.column_stack([_values_at(t, poses, *read[t]) for t in targets])
    start, end = frames_range
    sample = np.arange(start, end + 1, dtype=np.float64)
    try:
        out = np.asarray(retime_poses(poses, values, family, timing, start, end, sample, ends=ends), dtype=np.float64)
    except PathglideError as exc:
        raise type(exc)(f"{', '.join(t.label for t in targets)}: {exc}", exc.parameter) from None
    out = out.reshape(len(sample), len(targets))
    for j, t in enumerate(targets):
        plan.writes.append((t, functools.partial(_write_per_frame, t.fcurve, sample, out[:, j])))
        plan.results.append(ChannelResult(t.label, t.owner.name, len(read[t][0]), len(sample), "per-frame"))
    plan.messages.append(Message.info(
        f"{len(targets)} channel(s) moved through {len(poses)} key poses at the timing {timing.text()} from frame "
        f"{start} to {end}, one key per frame."
    ))


def _check_family_for_key_params(family: KeyFamily, key_params: Any) -> None:
    if key_params is not None and not set(TCB) & set(KEY_PARAMS[family.name]):
        raise InvalidParameterError(
            f"`key_params` are per-key tension, continuity and bias (Kochanek-Bartels; Catmull-Rom takes the "
            f"tension); the family {family.name!r} takes none.", "key_params",
        )


def interpolate(
    targets: Sequence[Target],
    family: KeyFamily,
    *,
    ends: str = "natural",
    key_params: Sequence[Sequence[float]] | None = None,
    tolerance: float = 1e-4,
    rotation: str = "bezier",
    timing: DistanceFunction | None = None,
    frames: tuple[int, int] | None = None,
) -> InterpolateResult:
    """Re-interpolate the keys of F-Curves by a family (see the module).

    Parameters
    ----------
    targets : sequence of Target
        The F-Curves (:func:`resolve_channels`, :func:`fcurve_owner`).
    family : KeyFamily
        ``hermite`` takes its slopes from the keys' own handles (incoming and outgoing).
    ends : {"natural", "clamped", "extrapolate", "not-a-knot"}
    key_params : rows (frame, tension, continuity, bias), optional
        Per-key Kochanek-Bartels parameters; keys without a row take the family's.
    tolerance : float
        Families that are not cubic: the largest error of the keys written.
    rotation : {"bezier", "squad", "slerp"}
        How rotation channels are interpolated.
    timing, frames : optional
        Speed control: the channels move through their key poses at ``timing``
        between the frames, one key per frame.

    Raises
    ------
    PathglideError
        Bad input (the message names the channel); nothing is changed.
    """
    if not targets:
        raise InvalidParameterError("No F-Curves to interpolate.", "channels")
    if (timing is None) != (frames is None):
        raise InvalidParameterError("Speed control needs both `timing` and `frames`.", "timing" if timing is None else "frames")
    _check_family_for_key_params(family, key_params)
    rows = np.asarray(key_params, dtype=np.float64).reshape(-1, 4) if key_params is not None else None
    for owner in dict.fromkeys(t.owner for t in targets):
        _check_owner(owner)
    plan = _Plan()
    if timing is not None and frames is not None:
        if key_params is not None:
            raise InvalidParameterError("`key_params` are not taken with speed control (`timing`).", "key_params")
        _plan_retimed(plan, list(targets), family, timing, frames, ends)
    else:
        scalars, groups = _rotation_groups(targets)
        if scalars:
            _plan_scalars(plan, scalars, family, ends, tolerance, rows)
        for members in groups.values():
            _plan_rotation(plan, members, rotation)
    # Every channel is checked and computed: now the originals are kept, and the keys written.
    _keep_originals([t for t, _ in plan.writes])
    for _, write in plan.writes:
        write()
    inexact = [r for r in plan.results if not r.exact]
    if inexact:
        worst = max(inexact, key=lambda r: r.max_error)
        plan.messages.append(Message.info(
            f"{len(inexact)} channel(s) are reproduced within {worst.max_error:.3g} (at most), not exactly "
            f"({worst.channel} of {worst.owner!r})."
        ))
    plan.messages.append(Message.info(
        f"Interpolated {len(plan.results)} channel(s) by {family.to_text()}; Restore Keys gives the original keys back."
    ))
    return InterpolateResult(family.to_text(), plan.results, plan.messages)


def interpolate_as_asked(options: InterpolateOptions) -> InterpolateResult:
    """:func:`interpolate` with what :class:`InterpolateOptions` ask (the command line and the API)."""
    assert options.object is not None
    obj = find_object(options.object, "object")
    targets = resolve_channels(obj, options.channel_paths, options.bone)
    return interpolate(
        targets, options.family, ends=options.ends, key_params=options.key_params, tolerance=options.tolerance,
        rotation=options.rotation, timing=options.timing, frames=options.frames,
    )


# ---------------------------------------------------------------------------- restore
def restore(obj: bpy.types.Object, channels: Sequence[tuple[str, int | None]] = (), bone: str | None = None) -> list[str]:
    """Give back the original keys of an object's re-interpolated F-Curves, exactly.

    Parameters
    ----------
    channels : sequence of (data path, index or None)
        Only these (written from the object, as for :func:`resolve_channels`); default every
        re-interpolated channel of the object, its data and its shape keys (of the bone, with ``bone``).

    Returns
    -------
    list of str
        The channels restored (``location[2]``, ``data.energy[0]``); empty when none had
        original keys kept.

    Raises
    ------
    InvalidParameterError
        A linked data-block or action, NLA tweak mode, a locked channel; nothing is changed.
    """
    wanted = [(_owner_for(obj, p), i) for p, i in channels]
    records: dict[Any, dict[str, dict[str, dict]]] = {}  # each action's record, read once
    todo: list[tuple[Any, str, str, dict]] = []
    for owner, prefix in owners_of(obj):
        action = compat.assigned_action(owner)
        if action is None:
            continue
        data = records.setdefault(action, _record(action))
        _, entries = _slot_entries(owner, data)
        for key, entry in entries.items():
            path, index = entry["path"], int(entry["index"])
            if wanted and not any(o == owner and p == path and (i is None or i == index) for (o, _, p), i in wanted):
                continue
            if bone is not None and not path.startswith(bone_prefix(bone) + "."):
                continue
            todo.append((owner, prefix, key, entry))
    for owner in dict.fromkeys(o for o, *_ in todo):
        _check_owner(owner)
    for owner, prefix, _, entry in todo:
        fc = compat.find_fcurve(owner, entry["path"], int(entry["index"]))
        if fc is not None and fc.lock:
            raise InvalidParameterError(
                f"{prefix}{entry['path']}[{entry['index']}] of {owner.name!r} is locked; unlock it to restore its keys. "
                "Nothing was changed.", "channels",
            )
    restored: list[str] = []
    for owner, prefix, key, entry in todo:
        fc = compat.find_fcurve(owner, entry["path"], int(entry["index"]))
        if fc is None:
            fc = compat.ensure_fcurve(owner, entry["path"], int(entry["index"]), keyframes.TRANSFORM_GROUP)
        fc.keyframe_points.clear()
        keyframes.put_back_exactly(fc, entry)
        if "extrapolation" in entry:
            fc.extrapolation = entry["extrapolation"]
        restored.append(f"{prefix}{key}")
    for owner in dict.fromkeys(o for o, *_ in todo):
        action = compat.assigned_action(owner)
        assert action is not None
        data = records[action]
        slot, entries = _slot_entries(owner, data)
        for o, _, key, _ in todo:
            if o == owner:
                entries.pop(key, None)
        data[slot] = entries
    for action, data in records.items():
        if any(o for o, *_ in todo if compat.assigned_action(o) == action):
            _save_record(action, data)
    return restored


def restore_targets(targets: Sequence[Target]) -> list[str]:
    """Restore the original keys of these F-Curves (those that have them kept)."""
    restored: list[str] = []
    by_object: dict[Any, list[tuple[str, int | None]]] = {}
    for t in targets:
        obj = t.owner if isinstance(t.owner, bpy.types.Object) else None
        if obj is None:
            obj = next((o for o in bpy.data.objects if any(ow == t.owner for ow, _ in owners_of(o))), None)
        if obj is not None:
            by_object.setdefault(obj, []).append((t.prefix + t.path, t.index))
    for obj, channels in by_object.items():
        restored += restore(obj, channels)
    return restored


def has_original_keys(target: Target) -> bool:
    """Whether the original keys of a target are kept (Restore Keys can give them back)."""
    return _channel_key(target.path, target.index) in recorded_channels(target.owner)
