"""Writing and removing keyframes in bulk.

Keys are written with ``keyframe_points.add(n)`` and ``foreach_set`` -- never
``keyframe_insert`` per frame -- through :mod:`.compat`, so the same code runs on
legacy (4.2) and slotted (4.4+) actions.  Keys outside the range being written are
left exactly as they are (their values, handles, interpolation and easing).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from typing import cast

import bpy
import numpy as np
from numpy.typing import NDArray

from .. import compat

#: Group Blender itself files object transform channels under.
TRANSFORM_GROUP = "Object Transforms"

_INTERPOLATION = cast(bpy.types.EnumProperty, bpy.types.Keyframe.bl_rna.properties["interpolation"])
_INTERPOLATION_VALUES = {key: item.value for key, item in _INTERPOLATION.enum_items.items()}
_HANDLE = cast(bpy.types.EnumProperty, bpy.types.Keyframe.bl_rna.properties["handle_left_type"])
_HANDLE_VALUES = {key: item.value for key, item in _HANDLE.enum_items.items()}


@dataclasses.dataclass(frozen=True)
class Channel:
    """One animated property component and its value at every baked frame.

    Attributes
    ----------
    data_path : str
        RNA path on the object, e.g. ``"location"``.
    index : int
        Array index, e.g. 2 for Z.
    values : ndarray, shape (F,)
    """

    data_path: str
    index: int
    values: NDArray[np.float64]

    @property
    def label(self) -> str:
        return f"{self.data_path}[{self.index}]"


def _frames_of(fcurve: bpy.types.FCurve) -> NDArray[np.float32]:
    kp = fcurve.keyframe_points
    co = np.empty(2 * len(kp), dtype=np.float32)
    kp.foreach_get("co", co)
    return co[0::2]


def _in_range(x: NDArray[np.floating], start: float, end: float) -> NDArray[np.bool_]:
    # Keys are stored in float32; allow for sub-frame keys right at the ends.
    return (x >= start - 1e-4) & (x <= end + 1e-4)


def keys_in_range(
    obj: bpy.types.Object,
    paths: Sequence[tuple[str, int]],
    start: float,
    end: float,
    exclude: Sequence[tuple[set[tuple[str, int]], float, float]] = (),
) -> dict[str, int]:
    """Count existing keys within ``[start, end]`` on each channel, by channel label.

    Parameters
    ----------
    exclude : sequence of (channels, start, end)
        Keys not to count: those of these channels within these ranges (the keys of
        segments a bake replaces).

    Returns
    -------
    dict of str to int
        Channels without such keys are left out: an empty result means the range is free.
    """
    found: dict[str, int] = {}
    for data_path, index in paths:
        fc = compat.find_fcurve(obj, data_path, index)
        if fc is None or not len(fc.keyframe_points):
            continue
        x = _frames_of(fc)
        hit = _in_range(x, start, end)
        for channels, first, last in exclude:
            if (data_path, index) in channels:
                hit &= ~_in_range(x, first, last)
        n = int(hit.sum())
        if n:
            found[f"{data_path}[{index}]"] = n
    return found


def _handles(kp: bpy.types.FCurveKeyframePoints) -> tuple[NDArray[np.float32], NDArray[np.float32]]:
    left = np.empty(2 * len(kp), dtype=np.float32)
    right = np.empty(2 * len(kp), dtype=np.float32)
    kp.foreach_get("handle_left", left)
    kp.foreach_get("handle_right", right)
    return left.reshape(-1, 2), right.reshape(-1, 2)


def _kept(x: NDArray[np.floating], start: float, end: float, free: Sequence[tuple[float, float]]) -> NDArray[np.bool_]:
    kept = ~_in_range(x, start, end)
    for first, last in free:
        kept &= ~_in_range(x, first, last)
    return kept


def update_keeping_handles(
    fcurve: bpy.types.FCurve, start: float, end: float, free: Sequence[tuple[float, float]] = ()
) -> None:
    """``fcurve.update()`` -- sort keys, compute handles -- without touching kept keys.

    ``update`` recomputes the automatic handles of every key, including the user's
    keys outside ``[start, end]``; those get their handles back afterwards, so a bake
    (and a Clear Bake) leaves them exactly as they were.  Kept keys have distinct
    frames outside the range, so their order among themselves survives the sort.
    Keys within the ranges ``free`` (the object's other bake segments) are
    Pathglide's too: their automatic handles follow their new neighbours.
    """
    kp = fcurve.keyframe_points
    outside = _kept(_frames_of(fcurve), start, end, free)
    if not outside.any():
        fcurve.update()
        return
    left, right = _handles(kp)
    saved_left, saved_right = left[outside], right[outside]
    fcurve.update()
    outside = _kept(_frames_of(fcurve), start, end, free)
    left, right = _handles(kp)
    left[outside], right[outside] = saved_left, saved_right
    kp.foreach_set("handle_left", left.ravel())
    kp.foreach_set("handle_right", right.ravel())


def remove_keys_in_range(fcurve: bpy.types.FCurve, start: float, end: float) -> int:
    """Delete the keys of ``fcurve`` within ``[start, end]``; returns how many.

    Keys outside the range are not touched: when every key goes the curve is
    cleared, otherwise the doomed keys are removed one by one (from the last, so
    indices stay valid) without recomputing the curve between removals.
    """
    kp = fcurve.keyframe_points
    if not len(kp):
        return 0
    doomed = np.flatnonzero(_in_range(_frames_of(fcurve), start, end))
    if doomed.size == len(kp):
        kp.clear()
    else:
        for i in doomed[::-1]:
            kp.remove(kp[int(i)], fast=True)
    return int(doomed.size)


def evaluate_channels(obj: bpy.types.Object, channels: Sequence[Channel], frames: NDArray[np.float64]) -> NDArray[np.float64]:
    """What the object's F-Curves of ``channels`` give at ``frames``, shape (F, len(channels)).

    Blender's own evaluation (handles, interpolation, easing), one call per frame and
    channel: there is no bulk evaluation in the API.
    """
    out = np.empty((len(frames), len(channels)), dtype=np.float64)
    for j, ch in enumerate(channels):
        fc = compat.find_fcurve(obj, ch.data_path, ch.index)
        if fc is None:
            raise KeyError(f"{obj.name!r} has no F-Curve {ch.label}")
        evaluate = fc.evaluate
        out[:, j] = [evaluate(float(f)) for f in frames]
    return out


def write_channels(
    obj: bpy.types.Object,
    frames: NDArray[np.float64],
    channels: Sequence[Channel],
    interpolation: str = "LINEAR",
    free: Sequence[tuple[float, float]] = (),
    group: str = TRANSFORM_GROUP,
) -> None:
    """Write one key per frame on each channel, replacing keys within the frame range.

    The object must have an action (``compat.ensure_action``).  Callers decide
    beforehand whether replacing keys in the range is allowed (see
    :func:`keys_in_range`); this function does not ask.  Keys outside the range keep
    their handles, except those within ``free`` (the object's other segments, whose
    automatic handles then follow their new neighbours at a join).

    Parameters
    ----------
    frames : ndarray, shape (F,)
        Frame numbers, increasing.
    channels : sequence of Channel
        Values of shape (F,) each.
    interpolation : str
        Blender interpolation identifier of the new keys (``"LINEAR"``, ``"BEZIER"``).
    group : str
        The F-Curve group of curves made here (``"Object Transforms"``, or a bone's name).
    """
    n = len(frames)
    start, end = float(frames[0]), float(frames[-1])
    interp_value = _INTERPOLATION_VALUES[interpolation]
    # keyframe_points.add() makes Bézier keys with auto-clamped handles; only other
    # interpolations need setting (an enum foreach_set costs as much as the values).
    set_interp = interpolation != "BEZIER"
    fresh_co = np.empty(2 * n, dtype=np.float32)
    fresh_co[0::2] = frames
    fresh_interp = np.full(n, interp_value, dtype=np.int32)
    for ch in channels:
        fc = compat.ensure_fcurve(obj, ch.data_path, ch.index, group)
        remove_keys_in_range(fc, start, end)
        kp = fc.keyframe_points
        old = len(kp)
        kp.add(n)
        if old:
            co = np.empty(2 * (old + n), dtype=np.float32)
            interp = np.empty(old + n, dtype=np.int32)
            kp.foreach_get("co", co)
            kp.foreach_get("interpolation", interp)
            co[2 * old :: 2] = frames
            co[2 * old + 1 :: 2] = ch.values
            interp[old:] = interp_value
            kp.foreach_set("co", co)
            kp.foreach_set("interpolation", interp)
            # Sorts the new keys in among the kept ones and computes handles.
            update_keeping_handles(fc, start, end, free)
        else:
            fresh_co[1::2] = ch.values
            kp.foreach_set("co", fresh_co)
            if set_interp:
                kp.foreach_set("interpolation", fresh_interp)
            fc.update()  # handles of the new keys


@dataclasses.dataclass(frozen=True)
class FittedChannel:
    """One channel's fitted Bézier keys: values and both handles at the shared key times.

    Attributes
    ----------
    data_path : str
    index : int
    values : ndarray, shape (K,)
    left, right : ndarray, shape (K, 2)
        Handles as (frame, value).
    corner : ndarray of bool, shape (K,)
        Keys whose two handles have slopes of their own (Free handles; the others are Aligned).
    """

    data_path: str
    index: int
    values: NDArray[np.float64]
    left: NDArray[np.float64]
    right: NDArray[np.float64]
    corner: NDArray[np.bool_]


def write_fitted_channels(
    obj: bpy.types.Object,
    times: NDArray[np.float64],
    channels: Sequence[FittedChannel],
    start: float,
    end: float,
    free: Sequence[tuple[float, float]] = (),
    group: str = TRANSFORM_GROUP,
) -> None:
    """Write fitted Bézier keys (sub-frame times allowed) with their handles, in bulk,
    replacing keys within ``[start, end]``.

    The handles are Aligned (one slope through each key, as an animator edits it), Free
    at corners of the motion; keys outside the range keep theirs (see :func:`write_channels`).

    Parameters
    ----------
    times : ndarray, shape (K,)
        Key times, frames, increasing, from ``start`` to ``end``.
    """
    n = len(times)
    bezier = _INTERPOLATION_VALUES["BEZIER"]
    aligned, free_type = _HANDLE_VALUES["ALIGNED"], _HANDLE_VALUES["FREE"]
    for ch in channels:
        fc = compat.ensure_fcurve(obj, ch.data_path, ch.index, group)
        remove_keys_in_range(fc, start, end)
        kp = fc.keyframe_points
        old = len(kp)
        kp.add(n)
        total = old + n
        for name, new in (("co", np.column_stack([times, ch.values])), ("handle_left", ch.left),
                          ("handle_right", ch.right)):
            buf = np.empty(2 * total, dtype=np.float64)
            if old:
                kp.foreach_get(name, buf)
            buf[2 * old:] = new.ravel()
            kp.foreach_set(name, buf)
        types = np.where(ch.corner, free_type, aligned)
        for name, value in (("interpolation", bezier), ("handle_left_type", types), ("handle_right_type", types)):
            ints = np.empty(total, dtype=np.int32)
            if old:
                kp.foreach_get(name, ints)
            ints[old:] = value
            kp.foreach_set(name, ints)
        update_keeping_handles(fc, start, end, free)
        # ``update`` aligns each key's handles anew, one to the other's direction: from a
        # handle a few hundredths of a frame long (a sub-frame key), stored in float32,
        # that direction is off enough to move a long handle by more than a fine
        # tolerance.  The fitted handles are aligned already; they are put back as fitted.
        hit = np.flatnonzero(_in_range(_frames_of(fc), start, end))
        for name, new in (("handle_left", ch.left), ("handle_right", ch.right)):
            buf = np.empty(2 * total, dtype=np.float64)
            kp.foreach_get(name, buf)
            buf.reshape(total, 2)[hit] = new
            kp.foreach_set(name, buf)


def key_count(obj: bpy.types.Object, data_path: str, index: int) -> int:
    """Keys on a channel (0 without an F-Curve)."""
    fc = compat.find_fcurve(obj, data_path, index)
    return 0 if fc is None else len(fc.keyframe_points)


def fcurve_arrays(obj: bpy.types.Object, data_path: str, index: int) -> tuple[NDArray[np.float64], ...]:
    """A channel's keys as Blender holds them: ``co``, ``handle_left``, ``handle_right``
    (each (K, 2)) and ``interpolation`` (K,) as identifiers' values."""
    fc = compat.find_fcurve(obj, data_path, index)
    if fc is None:
        raise KeyError(f"{obj.name!r} has no F-Curve {data_path}[{index}]")
    kp = fc.keyframe_points
    n = len(kp)
    out = []
    for name in ("co", "handle_left", "handle_right"):
        buf = np.empty(2 * n, dtype=np.float64)
        kp.foreach_get(name, buf)
        out.append(buf.reshape(n, 2))
    interp = np.empty(n, dtype=np.int32)
    kp.foreach_get("interpolation", interp)
    out.append(interp.astype(np.float64))
    return tuple(out)


#: The value of each interpolation identifier in :func:`fcurve_arrays`.
INTERPOLATION_VALUES = _INTERPOLATION_VALUES


def remove_channels_in_range(obj: bpy.types.Object, paths: Sequence[tuple[str, int]], start: float, end: float) -> int:
    """Remove keys within ``[start, end]`` from channels; drop curves left empty.

    Returns
    -------
    int
        Number of keys removed.
    """
    removed = 0
    for data_path, index in paths:
        fc = compat.find_fcurve(obj, data_path, index)
        if fc is None:
            continue
        removed += remove_keys_in_range(fc, start, end)
        if len(fc.keyframe_points) == 0:
            compat.remove_fcurve(obj, fc)
        else:
            update_keeping_handles(fc, start, end)
    return removed


# ---------------------------------------------------------------------------- held keys
#: Per-key properties a held key keeps (with ``co`` and both handles): everything
#: that shapes the curve between keys.
KEY_ENUMS = ("interpolation", "easing", "handle_left_type", "handle_right_type", "type")
KEY_FLOATS = ("back", "amplitude", "period")


def hold_keys(obj: bpy.types.Object, paths: Sequence[tuple[str, int]], start: float, end: float) -> list[dict]:
    """Everything about the keys within ``[start, end]`` on these channels, as JSON-able
    entries, so they can be put back exactly by :func:`put_back` (a bake that replaces
    the user's keys holds them in its record until Clear Bake).

    Returns
    -------
    list of dict
        ``{"path", "index", "co", "left", "right", <enums>, <floats>}`` per channel with
        such keys; arrays as lists, one entry per key.
    """
    held = []
    for data_path, index in paths:
        fc = compat.find_fcurve(obj, data_path, index)
        if fc is None or not len(fc.keyframe_points):
            continue
        hit = np.flatnonzero(_in_range(_frames_of(fc), start, end))
        if not hit.size:
            continue
        kp = fc.keyframe_points
        n = len(kp)
        entry: dict = {"path": data_path, "index": index}
        for name, width in (("co", 2), ("handle_left", 2), ("handle_right", 2)):
            buf = np.empty(width * n, dtype=np.float64)
            kp.foreach_get(name, buf)
            entry[name] = buf.reshape(n, width)[hit].tolist()
        for name in KEY_ENUMS:
            buf = np.empty(n, dtype=np.int32)
            kp.foreach_get(name, buf)
            entry[name] = buf[hit].tolist()
        for name in KEY_FLOATS:
            buf = np.empty(n, dtype=np.float64)
            kp.foreach_get(name, buf)
            entry[name] = buf[hit].tolist()
        held.append(entry)
    return held


def split_held(held: Sequence[dict], start: float, end: float) -> tuple[list[dict], list[dict]]:
    """Held keys (entries of :func:`hold_keys`) within ``[start, end]``, and the others."""
    inside: list[dict] = []
    outside: list[dict] = []
    for entry in held:
        frames = np.array([co[0] for co in entry["co"]], dtype=np.float64)
        hit = _in_range(frames, start, end)
        for keep, out in ((hit, inside), (~hit, outside)):
            if keep.any():
                picked = np.flatnonzero(keep)
                out.append({k: ([v[i] for i in picked] if isinstance(v, list) else v) for k, v in entry.items()})
    return inside, outside


def _update_keeping_all_handles(fcurve: bpy.types.FCurve) -> None:
    """Sort keys and refresh the curve, then give every key its handles back."""
    kp = fcurve.keyframe_points
    order = np.argsort(_frames_of(fcurve), kind="stable")
    left, right = _handles(kp)
    left, right = left[order], right[order]
    fcurve.update()
    kp.foreach_set("handle_left", left.ravel())
    kp.foreach_set("handle_right", right.ravel())


def take_back(
    obj: bpy.types.Object,
    paths: Sequence[tuple[str, int]],
    start: float,
    end: float,
    held: Sequence[dict],
    group: str = TRANSFORM_GROUP,
    free: Sequence[tuple[float, float]] = (),
) -> int:
    """Undo a bake's keys: remove keys within ``[start, end]`` on ``paths``, put the
    held keys back exactly, and drop curves left empty.

    Keys within ``free`` (segments whose handles the bake let follow its keys: a
    blended join) take their automatic handles again from the neighbours left.

    Returns
    -------
    int
        Keys removed.
    """
    by_channel = {(h["path"], int(h["index"])): h for h in held}
    baked = set(paths)
    removed = 0
    for data_path, index in list(paths) + [c for c in by_channel if c not in baked]:
        fc = compat.find_fcurve(obj, data_path, index)
        entry = by_channel.get((data_path, index))
        if fc is None and entry is None:
            continue
        if fc is None:
            fc = compat.ensure_fcurve(obj, data_path, index, group)
        if (data_path, index) in baked:
            removed += remove_keys_in_range(fc, start, end)
        if entry is not None:
            _put_back(fc, entry)
        if len(fc.keyframe_points) == 0:
            compat.remove_fcurve(obj, fc)
        elif entry is not None:
            _update_keeping_all_handles(fc)
        else:
            update_keeping_handles(fc, start, end, free)
    return removed


def _put_back(fcurve: bpy.types.FCurve, entry: dict) -> None:
    kp = fcurve.keyframe_points
    old, n = len(kp), len(entry["co"])
    kp.add(n)
    total = old + n
    for name, width in (("co", 2), ("handle_left", 2), ("handle_right", 2)):
        buf = np.empty(width * total, dtype=np.float64)
        kp.foreach_get(name, buf)
        buf[width * old :] = np.asarray(entry[name], dtype=np.float64).ravel()
        kp.foreach_set(name, buf)
    for name, dtype in [(e, np.int32) for e in KEY_ENUMS] + [(f, np.float64) for f in KEY_FLOATS]:
        buf = np.empty(total, dtype=dtype)
        kp.foreach_get(name, buf)
        buf[old:] = np.asarray(entry[name], dtype=dtype)
        kp.foreach_set(name, buf)


def put_back_exactly(fcurve: bpy.types.FCurve, entry: dict) -> None:
    """Add held keys (an entry of :func:`hold_keys`) to ``fcurve`` exactly as they were:
    values, handles and their types, interpolation, easing, key type; the curve is
    refreshed and every key keeps its handles (Restore Keys)."""
    _put_back(fcurve, entry)
    _update_keeping_all_handles(fcurve)
