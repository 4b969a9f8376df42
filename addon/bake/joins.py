"""Joins: how a bake meets the segment of the object before it.

Part of the sample phase (reads only).  The earlier segment's last keys are read with
Blender's own F-Curve evaluation; the numbers are the core's
(:mod:`...core.motion.joins`).  With either join the bake's rotations are made the
same rotations nearest the earlier segment's end (no spin between the two); with
``join="blend"`` and a segment ending on the frame before, the bake's first frames are
blended into it so position and velocity are continuous at the join.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence

import bpy
import numpy as np

from ...core.messages import Message
from ...core.motion.joins import align_to, blend_join
from .. import compat
from .keyframes import Channel
from .segments import SegmentPlan


@dataclasses.dataclass(frozen=True)
class Joined:
    """A bake's channels after its join.

    Attributes
    ----------
    channels : tuple of Channel
    messages : list of Message
    blended : int
        Frames blended (0: none).
    largest_shift : float or None
        With a blend, how far the location channels moved from the bake's own path
        (in the object's own space, scene units without a scaled parent).
    """

    channels: tuple[Channel, ...]
    messages: list[Message]
    blended: int = 0
    largest_shift: float | None = None


def join(
    obj: bpy.types.Object, plan: SegmentPlan, channels: Sequence[Channel], how: str, frames: int
) -> Joined:
    """The channels of a bake joined to the segment before it (see the module)."""
    channels = tuple(channels)
    earlier = plan.earlier
    messages: list[Message] = []
    if earlier is None or (how == "blend" and plan.previous is None):
        if how == "blend":
            messages.append(Message.info(
                f"`join` is blend, but no segment of {obj.name!r} ends on frame {plan.frame_start - 1}, the frame "
                "before this bake: there is nothing to blend into, and the bake is its own motion throughout."
            ))
        if earlier is None:
            return Joined(channels, messages)
    end = plan.end_of(earlier)
    fcurves = [compat.find_fcurve(obj, c.data_path, c.index) for c in channels]
    missing = [c.label for c, fc in zip(channels, fcurves) if fc is None]
    if missing:
        if how == "blend" and plan.previous is not None:
            messages.append(Message.warning(
                f"The segment of {obj.name!r} on frames {earlier.frames} has no keys on {', '.join(missing)} any "
                "more; the bake is not blended into it."
            ))
        return Joined(channels, messages)
    previous = _last_frames(fcurves, earlier.frame_start, end)
    values = np.column_stack([c.values for c in channels])
    paths = [c.data_path for c in channels]
    quaternion = [i for i, p in enumerate(paths) if p.endswith("rotation_quaternion")] or None
    angles = [i for i, p in enumerate(paths) if p.endswith("rotation_euler")]
    aligned = align_to(previous[-1], values, quaternion, angles)
    if how != "blend" or plan.previous is None:
        return Joined(_as_channels(channels, aligned), messages)
    n = min(frames, len(values) - 1)
    if n < frames:
        messages.append(Message.info(
            f"`blend_frames` is {frames}, but the bake has {len(values)} frames; {n} are blended (its last frame "
            "stays exact)."
        ))
    blended = blend_join(previous, aligned, n, quaternion)
    location = [i for i, p in enumerate(paths) if p.endswith("location")]
    shift = blended.largest_shift(location)
    messages.append(Message.info(
        f"Blended into the segment on {earlier.described()}: frames {plan.frame_start}-{plan.frame_start + n - 1} "
        f"moved at most {shift:.4g} from this bake's own path so that position and velocity are continuous at "
        f"frame {end}; exact on its own path from frame {plan.frame_start + n}."
    ))
    return Joined(_as_channels(channels, blended.values), messages, n, shift)


def _last_frames(fcurves: Sequence[bpy.types.FCurve | None], first: int, end: int) -> np.ndarray:
    """The earlier segment's values at its last frames ``E-2, E-1, E`` (fewer when it is
    shorter), shape (K, C), from its keys.

    Its keys are exact samples of its motion; with a key every frame they are these
    values.  With fewer (``step``), Blender's curve between the last keys is not the
    motion (the last key's handles are an end's), so the values come from the
    quadratic through the last three keys instead.
    """
    count = min(3, end - first + 1)
    at = np.arange(end - count + 1, end + 1, dtype=np.float64)
    out = np.empty((count, len(fcurves)), dtype=np.float64)
    for j, fc in enumerate(fcurves):
        assert fc is not None
        co = np.empty(2 * len(fc.keyframe_points), dtype=np.float64)
        fc.keyframe_points.foreach_get("co", co)
        x, y = co[0::2], co[1::2]
        mine = (x >= first - 1e-3) & (x <= end + 1e-3)
        x, y = x[mine][-3:], y[mine][-3:]
        if len(x) < 2 or np.allclose(x, at[-len(x):]):
            out[:, j] = [fc.evaluate(float(f)) for f in at]
            continue
        # Lagrange form of the polynomial through the keys, at the last frames.
        total = np.zeros(count)
        for i in range(len(x)):
            weight = np.ones(count)
            for k in range(len(x)):
                if k != i:
                    weight *= (at - x[k]) / (x[i] - x[k])
            total += weight * y[i]
        out[:, j] = total
    return out


def _as_channels(channels: Sequence[Channel], values: np.ndarray) -> tuple[Channel, ...]:
    return tuple(Channel(c.data_path, c.index, values[:, j]) for j, c in enumerate(channels))
