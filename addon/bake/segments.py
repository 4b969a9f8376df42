"""Segments: an object's bakes over different frame ranges, side by side.

Each bake of an object is a *segment* (``object.pathglide.segments``): its frame range,
the channels it wrote, the action and slot they went into, the user's keys it replaced
(held exactly) and the options it was baked with.  A bake whose range does not overlap
the object's earlier segments is added beside them; one that overlaps a segment
replaces it (its keys taken back, the keys it held put back first).  Segments of
different bones never meet: overlap is per bone (``""`` for the object itself) and
frame range.

Two segments may *share* a boundary frame (1-80, then 80-160): the later bake owns it,
and the earlier segment gives up that one key and ends a frame sooner (it must keep at
least two frames; otherwise it is replaced).  Only segments in the object's current
action and slot take part: keys in another action are not in the way of this one.

Reading (:func:`segments_of`, :func:`plan_segments`) writes nothing, so the plan and
sample phases can use it; a file saved before segments existed holds its one bake in
the bake record, which reads as one segment and becomes one (:func:`adopt_legacy`)
when the object is next baked or cleared.
"""

from __future__ import annotations

import dataclasses
import json
from collections.abc import Mapping, Sequence
from typing import Any

import bpy

from ...core.errors import InvalidParameterError
from ...core.messages import Message
from ...core.requests.options import BakeOptions, read_options
from .. import compat
from ..settings.properties import (
    PATHGLIDE_PG_bake_segment,
    record_channels,
    segment_channels,
    set_segment_channels,
    settings_of,
)
from . import keyframes
from .show_motion import drop_motion

Channels = tuple[tuple[str, int], ...]

#: Rotation channels end with one of these (an object's, or a pose bone's ``pose.bones["B"].…``).
ROTATION_PATHS = ("rotation_quaternion", "rotation_euler", "rotation_axis_angle")

#: Rows of a table option (a fit's track, points to pass through) a segment keeps for
#: re-baking; a longer table is left out of the file (the segment cannot be re-baked then).
STORED_ROWS = 5000


@dataclasses.dataclass(frozen=True)
class Segment:
    """One segment as read from the file (no Blender data held, so safe to keep).

    Attributes
    ----------
    index : int
        Its place in ``object.pathglide.segments``; -1 for the one bake of a file from
        before segments, not adopted yet.
    bone : str
        The pose bone it moves, ``""`` for the object itself.
    frame_start, frame_end : int
        The frames its keys are on, inclusive.
    channels : tuple of (str, int)
        The channels written, as (data_path, index).
    action_name, slot_identifier : str
        Where the keys went (the slot ``""`` on 4.2).
    path : str
        What it followed, as the report names it.
    options_json, held_json : str
        Its options (a shot file's table, as JSON) and the user's keys it holds.
    """

    index: int
    bone: str
    frame_start: int
    frame_end: int
    channels: Channels
    action_name: str
    slot_identifier: str
    path: str = ""
    options_json: str = ""
    held_json: str = ""
    rank: int = 0
    count: int = 1
    lead: str = ""

    @property
    def frames(self) -> str:
        """``"1-80"``."""
        return f"{self.frame_start}-{self.frame_end}"

    @property
    def key(self) -> tuple[str, int, int, str, str]:
        """What tells it from the object's other segments (ranges of a bone do not
        overlap within an action and slot)."""
        return (self.bone, self.frame_start, self.frame_end, self.action_name, self.slot_identifier)

    @property
    def rotation_paths(self) -> set[str]:
        return {p for p, _ in self.channels if p.endswith(ROTATION_PATHS)}

    def covers(self, frame: int) -> bool:
        return self.frame_start <= frame <= self.frame_end

    def held(self) -> list[dict]:
        """The user's keys it replaced (entries of :func:`.keyframes.hold_keys`)."""
        return json.loads(self.held_json) if self.held_json else []

    def described(self) -> str:
        """``"frames 1-80 (along 'RoadA')"``, and the bone."""
        along = f" (along {self.path!r})" if self.path else ""
        bone = f" of the bone {self.bone!r}" if self.bone else ""
        return f"frames {self.frames}{bone}{along}"


def _view(index: int, item: PATHGLIDE_PG_bake_segment) -> Segment:
    return Segment(
        index, item.bone, item.frame_start, item.frame_end, tuple(segment_channels(item)), item.action_name,
        item.slot_identifier, item.path_name, item.options_json, item.held_keys_json, item.formation_rank,
        item.formation_count, item.formation_lead,
    )


def _legacy(obj: bpy.types.Object) -> Segment | None:
    """The one bake a file from before segments holds in the record, if it does."""
    settings = settings_of(obj)
    rec = settings.record
    if len(settings.segments) or not (rec.is_baked and rec.channels):
        return None
    return Segment(-1, "", rec.frame_start, rec.frame_end, tuple(record_channels(rec)), rec.action_name,
                   rec.slot_identifier, "", "", rec.held_keys_json)


def segments_of(obj: bpy.types.Object) -> list[Segment]:
    """The object's segments, by bone and first frame (reads only)."""
    legacy = _legacy(obj)
    if legacy is not None:
        return [legacy]
    return [_view(i, item) for i, item in enumerate(settings_of(obj).segments)]


def adopt_legacy(obj: bpy.types.Object) -> None:
    """Turn the one bake of a file from before segments into a segment (writes)."""
    legacy = _legacy(obj)
    if legacy is None:
        return
    rec = settings_of(obj).record
    item = settings_of(obj).segments.add()
    item.frame_start, item.frame_end = legacy.frame_start, legacy.frame_end
    set_segment_channels(item, legacy.channels)
    item.action_name, item.slot_identifier = legacy.action_name, legacy.slot_identifier
    item.created_action = rec.created_action
    item.held_keys_json = legacy.held_json
    rec.bakes = max(rec.bakes, 1)
    item.serial = 1
    rec.frame_start = rec.frame_end = 0
    rec.channels = rec.action_name = rec.slot_identifier = rec.held_keys_json = ""
    rec.created_action = False


def segment_matches(obj: bpy.types.Object, seg: Segment) -> bool:
    """Whether the segment's keys are in the object's current action and slot.

    Only then are its keys Pathglide's: after the user assigns another action or slot
    (or renames the action) they are the user's.
    """
    action = compat.assigned_action(obj)
    if action is None or seg.action_name != action.name:
        return False
    if seg.slot_identifier == compat.slot_identifier(obj):
        return True
    # Baked in Blender 4.2 (no slots), opened in 4.4+: the legacy action became a
    # slotted one with a single slot, which is the one the keys went into.
    return not seg.slot_identifier and compat.is_only_slot(obj)


def where_now(obj: bpy.types.Object) -> str:
    """``"the action 'A' (slot 'OBA')"`` or ``"no action"``: what the object animates with."""
    action = compat.assigned_action(obj)
    slot = compat.slot_identifier(obj)
    now = f"the action {action.name!r}" if action is not None else "no action"
    return now + (f" (slot {slot!r})" if action is not None and slot else "")


# ---------------------------------------------------------------------------- a new bake among them
@dataclasses.dataclass(frozen=True)
class SegmentPlan:
    """What a new bake of frames ``frame_start..frame_end`` does to the object's segments.

    Attributes
    ----------
    bone : str
    frame_start, frame_end : int
    replaced : tuple of Segment
        Overlapping segments, taken back whole.
    trimmed : tuple of (Segment, int)
        Segments that share only a boundary frame with the bake, and that frame (the
        bake's key replaces theirs).
    previous : Segment or None
        The segment that ends on the frame before the bake (after trimming): the join
        a blend makes continuous.
    earlier : Segment or None
        The nearest segment before the bake (rotations are made continuous with it).
    others : tuple of Segment
        The segments that stay as they are (trimmed ones excluded).
    """

    bone: str
    frame_start: int
    frame_end: int
    replaced: tuple[Segment, ...] = ()
    trimmed: tuple[tuple[Segment, int], ...] = ()
    previous: Segment | None = None
    earlier: Segment | None = None
    others: tuple[Segment, ...] = ()

    def owned(self) -> list[tuple[set[tuple[str, int]], float, float]]:
        """The keys the bake may replace without Replace Keys: those of the segments it
        replaces, and the shared frames of those it trims."""
        out = [(set(s.channels), float(s.frame_start), float(s.frame_end)) for s in self.replaced]
        return out + [(set(s.channels), float(f), float(f)) for s, f in self.trimmed]

    def kept_ranges(self) -> list[tuple[float, float]]:
        """The frames of the segments that stay once this bake is written (trimmed ones shortened)."""
        out = [(float(s.frame_start), float(s.frame_end)) for s in self.others]
        for seg, frame in self.trimmed:
            first, last = (seg.frame_start, frame - 1) if frame == seg.frame_end else (frame + 1, seg.frame_end)
            out.append((float(first), float(last)))
        return out

    def end_of(self, seg: Segment) -> int:
        """A segment's last frame once this bake is written (a trimmed one's is sooner)."""
        return next((f - 1 for s, f in self.trimmed if s == seg and f == s.frame_end), seg.frame_end)

    def messages(self, name: str) -> list[Message]:
        """What the bake does to the object's other segments, in words."""
        out = []
        span = f"{self.frame_start}-{self.frame_end}"
        for seg in self.replaced:
            if (seg.frame_start, seg.frame_end) == (self.frame_start, self.frame_end):
                continue  # baked again over the same frames: nothing to say
            inside = self.frame_start <= seg.frame_start and seg.frame_end <= self.frame_end
            held = ", and the keys of yours it held are back" if seg.held_json else ""
            text = (
                f"{name!r} was baked on {seg.described()}; this bake of frames {span} overlaps that segment and "
                f"replaces it: its keys on frames {seg.frames} are taken back{held}"
            )
            if inside:
                out.append(Message.info(text + "."))
            else:
                out.append(Message.warning(
                    text + f", so there are no baked keys outside {span} where it was (Clear Bake and Undo still "
                    "restore what was there before Pathglide)."
                ))
        for seg, frame in self.trimmed:
            now = f"{seg.frame_start}-{frame - 1}" if frame == seg.frame_end else f"{frame + 1}-{seg.frame_end}"
            out.append(Message.info(
                f"Frame {frame} is shared with the segment on {seg.described()}: this bake's key replaces that "
                f"segment's there, which now covers frames {now}."
            ))
        if not self.replaced and (self.others or self.trimmed):
            kept = sorted([s for s in self.others] + [s for s, _ in self.trimmed], key=lambda s: s.frame_start)
            out.append(Message.info(
                f"Added as a segment beside {'the one' if len(kept) == 1 else 'the ones'} on frames "
                f"{', '.join(s.frames for s in kept)}; Clear Bake clears one segment or all of them."
            ))
        return out


def plan_segments(obj: bpy.types.Object, bone: str, start: int, end: int, paths: Sequence[tuple[str, int]]) -> SegmentPlan:
    """How a bake of ``paths`` on frames ``start..end`` fits among the object's segments (reads only).

    Raises
    ------
    InvalidParameterError
        A segment that stays writes the other rotation channels (an object, and a
        bone, has one rotation mode): nothing is changed.
    """
    mine = [s for s in segments_of(obj) if s.bone == bone and segment_matches(obj, s)]
    replaced: list[Segment] = []
    trimmed: list[tuple[Segment, int]] = []
    others: list[Segment] = []
    for seg in mine:
        if seg.frame_end < start or seg.frame_start > end:
            others.append(seg)
        elif seg.frame_end == start and seg.frame_start <= start - 2:
            trimmed.append((seg, start))  # shares its last frame, the bake's first
        elif seg.frame_start == end and seg.frame_end >= end + 2:
            trimmed.append((seg, end))  # shares its first frame, the bake's last
        else:
            replaced.append(seg)
    rotation = {p for p, _ in paths if p.endswith(ROTATION_PATHS)}
    for seg in others + [s for s, _ in trimmed]:
        theirs = seg.rotation_paths
        if theirs and rotation and theirs != rotation:
            who = f"the bone {bone!r} of {obj.name!r}" if bone else repr(obj.name)
            raise InvalidParameterError(
                f"{who} has a segment on frames {seg.frames} written as {', '.join(sorted(theirs))}, and this bake "
                f"writes {', '.join(sorted(rotation))}; one rotation mode serves both. Bake with the same `rotation` "
                "as that segment, or clear it first. Nothing was changed.",
                "rotation",
            )
    plan = SegmentPlan(bone, start, end, tuple(replaced), tuple(trimmed), others=tuple(others))
    before = [s for s in others + [t for t, _ in trimmed] if plan.end_of(s) < start]
    earlier = max(before, key=plan.end_of, default=None)
    previous = earlier if earlier is not None and plan.end_of(earlier) == start - 1 else None
    return dataclasses.replace(plan, previous=previous, earlier=earlier)


def baked_below(obj: bpy.types.Object, bone: str | None, start: int, end: int) -> list[Message]:
    """A warning when this bake moves what other bakes on these frames hang from.

    A baked child object, or a baked bone of an armature (or a child bone of a baked
    bone), follows its path in world space through what it inherits at bake time;
    baking the parent afterwards moves it off.  Baking in one run refuses this (the
    parent must come first); over separate runs it is said here.
    """
    below: list[str] = []
    if bone is None:
        for child in obj.children_recursive:
            if any(s.frame_start <= end and s.frame_end >= start for s in segments_of(child)):
                below.append(repr(child.name))
        names = {s.bone for s in segments_of(obj) if s.bone and s.frame_start <= end and s.frame_end >= start}
    else:
        pose_bone = obj.pose.bones.get(bone) if obj.pose is not None else None
        children: set[str] = {b.name for b in pose_bone.children_recursive} if pose_bone is not None else set()
        names = {s.bone for s in segments_of(obj) if s.bone in children and s.frame_start <= end and s.frame_end >= start}
    below += [f"the bone {n!r} of {obj.name!r}" for n in sorted(names)]
    if not below:
        return []
    what = f"the bone {bone!r} of {obj.name!r}" if bone else repr(obj.name)
    return [Message.warning(
        f"Baked on these frames and hanging from {what}: {', '.join(below)}. This bake moves what they hang from, "
        "and so moves them off their paths: bake them again afterwards (Bake Segment Again), or bake the parent "
        "first next time."
    )]


# ---------------------------------------------------------------------------- writing
def _items(obj: bpy.types.Object) -> Any:
    return settings_of(obj).segments


def _find(obj: bpy.types.Object, seg: Segment) -> int:
    for i, item in enumerate(_items(obj)):
        if _view(i, item).key == seg.key:
            return i
    raise KeyError(f"{obj.name!r} has no segment on frames {seg.frames}")


def freed_by(obj: bpy.types.Object, seg: Segment) -> list[tuple[float, float]]:
    """The frames of the other segments whose keys took their automatic handles from
    ``seg``'s (a blended join, see the write); when ``seg`` goes they take them from
    the neighbours left, as they had before it was baked."""
    if not seg.options_json or json.loads(seg.options_json).get("join") != "blend":
        return []
    return [(float(s.frame_start), float(s.frame_end)) for s in segments_of(obj)
            if s.bone == seg.bone and s.key != seg.key and segment_matches(obj, s)]


def give_way(obj: bpy.types.Object, plan: SegmentPlan) -> bool:
    """Take back the segments a new bake replaces, and the shared frames of those it trims.

    Returns
    -------
    bool
        Whether a replaced segment's bake had created the action (the new one takes that over).
    """
    created = False
    for seg in plan.replaced:
        keyframes.take_back(obj, seg.channels, seg.frame_start, seg.frame_end, seg.held(), free=freed_by(obj, seg))
        i = _find(obj, seg)
        created |= bool(_items(obj)[i].created_action)
        drop_motion(_items(obj)[i], obj)
        _items(obj).remove(i)
    for seg, frame in plan.trimmed:
        at, rest = keyframes.split_held(seg.held(), frame, frame)
        keyframes.take_back(obj, seg.channels, frame, frame, at)
        item = _items(obj)[_find(obj, seg)]
        item.held_keys_json = json.dumps(rest) if rest else ""
        if frame == seg.frame_end:
            item.frame_end = frame - 1
        else:
            item.frame_start = frame + 1
    return created


@dataclasses.dataclass(frozen=True)
class NewSegment:
    """What a bake records as its segment (before it writes the keys)."""

    bone: str
    frame_start: int
    frame_end: int
    channels: Channels
    held: list[dict]
    action: bpy.types.Action
    created_action: bool
    options_json: str
    path: str
    rank: int = 0
    count: int = 1
    lead: str = ""


def add_segment(obj: bpy.types.Object, new: NewSegment) -> None:
    """Record a segment, in its place among the object's (by bone, then first frame)."""
    rec = settings_of(obj).record
    items = _items(obj)
    item = items.add()
    item.bone = new.bone
    item.frame_start, item.frame_end = new.frame_start, new.frame_end
    set_segment_channels(item, new.channels)
    item.action_name = new.action.name
    item.slot_identifier = compat.slot_identifier(obj)
    item.created_action = new.created_action
    item.held_keys_json = json.dumps(new.held) if new.held else ""
    item.options_json = new.options_json
    item.path_name = new.path
    item.formation_rank, item.formation_count, item.formation_lead = new.rank, new.count, new.lead
    rec.bakes += 1
    item.serial = rec.bakes
    rec.is_baked = True
    place = sum(1 for other in list(items)[:-1] if (other.bone, other.frame_start) < (new.bone, new.frame_start))
    items.move(len(items) - 1, place)


def remove_segment(obj: bpy.types.Object, seg: Segment) -> bool:
    """Forget a segment whose keys were taken back; returns whether it had created its action
    and no other segment in that action is left to take that over."""
    items = _items(obj)
    i = _find(obj, seg)
    created = bool(items[i].created_action)
    drop_motion(items[i], obj)
    items.remove(i)
    if not created:
        return False
    heir = next((item for item in items if item.action_name == seg.action_name), None)
    if heir is not None:
        heir.created_action = True
        return False
    return True


# ---------------------------------------------------------------------------- options kept for re-baking
def stored_options(options: BakeOptions, frames: tuple[int, int]) -> str:
    """A segment's options as a shot file's table (JSON), with its frame range given.

    The range replaces whatever decided it (a duration, an arrival, a speed, the
    scene's range), so a re-bake covers the same frames; Replace Keys is off.  Tables longer than
    :data:`STORED_ROWS` rows are left out.
    """
    # Replace Keys is not kept: a re-bake must not quietly replace keys added since.
    fixed = options.replaced(frames=frames, start=None, duration=None, arrive=None, speed=None, replace=False)
    data = fixed.to_mapping()
    for key in ("fit_positions", "path_points", "timing_keys", "velocity_keys", "orientation_keys", "roll_keys"):
        rows = data.get(key)
        if isinstance(rows, list) and len(rows) > STORED_ROWS:
            data.pop(key)
            data["pathglide_rows_left_out"] = key
    return json.dumps(data)


def segment_options(obj: bpy.types.Object, seg: Segment) -> BakeOptions:
    """The options a segment was baked with, to bake it again.

    Raises
    ------
    InvalidParameterError
        The segment keeps no options (a file from before segments), or its table of
        rows was too long to keep.
    """
    where = f"the segment of {obj.name!r} on frames {seg.frames}"
    if not seg.options_json:
        raise InvalidParameterError(
            f"{where} was baked before Pathglide kept a segment's options; bake it again from the panel "
            "(its settings are the object's) or the command line.",
            "segment",
        )
    data: Mapping[str, Any] = json.loads(seg.options_json)
    if "pathglide_rows_left_out" in data:
        key = data["pathglide_rows_left_out"]
        raise InvalidParameterError(
            f"{where} was baked with more than {STORED_ROWS} rows of `{key}`, which the file does not keep; bake "
            "it again with them.",
            key,
        )
    return read_options(data, where, error=InvalidParameterError)
