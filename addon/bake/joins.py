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
    count = min(3, end - earlier.frame_start + 1)
    at = [float(end - count + 1 + k) for k in range(count)]
    previous = np.array([[fc.evaluate(f) for fc in fcurves if fc is not None] for f in at], dtype=np.float64)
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


def _as_channels(channels: Sequence[Channel], values: np.ndarray) -> tuple[Channel, ...]:
    return tuple(Channel(c.data_path, c.index, values[:, j]) for j, c in enumerate(channels))
