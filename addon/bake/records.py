"""Clear Bake: take an object's segments back, one or all, and restore what the bakes changed.

Each bake is a segment of the object (:mod:`.segments`) holding the channels, frames,
action and slot it wrote and the user's keys it replaced.  The object's record
(``object.pathglide.record``) holds what the first bake changed besides keys: the
rotation mode and static transform, restored when the last segment goes; for each
baked pose bone its own (``record.bones``), restored when the bone's last segment goes.  Clear Bake
trusts a segment only while it describes the object's current action and slot
(:func:`~.segments.segment_matches`).
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

import bpy

from ...core.errors import InvalidParameterError
from .. import compat
from ..settings.properties import settings_of
from . import keyframes
from .bone import restore_bone
from .segments import Segment, adopt_legacy, freed_by, remove_segment, segment_matches, segments_of, where_now
from .show_motion import tidy_helpers
from .statics import restore_static


def clear_bake(objects: Iterable[bpy.types.Object], frame: int | None = None, bone: str | None = None) -> list[str]:
    """Remove Pathglide's keys from objects and restore what the bakes changed.

    Keys outside the baked segments and channels Pathglide did not bake are untouched;
    the user's keys a bake replaced (Replace Keys) are put back exactly (values,
    handles and their types, interpolation, easing, key type).  When an object's last
    segment goes, its rotation mode and static location and rotation are restored, a
    Follow Path constraint a bake adopted is unmuted, and an action its bakes created is
    removed again once it is empty.  Every object is checked before any is changed.

    Parameters
    ----------
    frame : int, optional
        Clear only the segment(s) whose frames include this one (one per bone); the
        object's other segments keep their keys exactly.  Objects without a segment
        there are left alone.
    bone : str, optional
        Clear only the segments of this pose bone (``""``: of the object itself); the
        object's other bones and its own segments keep their keys exactly.

    Returns
    -------
    list of str
        Names of the objects whose bake (or segment) was cleared.

    Raises
    ------
    InvalidParameterError
        An object is linked from a library, shares its action with another object,
        or none of the segments asked for is in the action and slot it uses now;
        nothing is changed.  (Segments in another action are left while some are in
        the current one.)
    """
    work = []
    for obj in objects:
        chosen = [s for s in segments_of(obj) if (frame is None or s.covers(frame)) and (bone is None or s.bone == bone)]
        # Segments baked into another action (or slot) than the one assigned now keep
        # their keys there: they are cleared once that action is assigned again.  Only
        # when every chosen one is elsewhere is that an error (it says where).
        here = [s for s in chosen if segment_matches(obj, s)]
        if chosen:
            work.append((obj, here or chosen))
    return clear_segments(work)


def clear_segment(obj: bpy.types.Object, index: int) -> list[str]:
    """Clear the object's segment at ``index`` of ``object.pathglide.segments`` (as the panel lists them).

    Raises
    ------
    InvalidParameterError
        No such segment, or it cannot be cleared (see :func:`clear_bake`).
    """
    segments = segments_of(obj)
    if not segments:
        raise InvalidParameterError(f"{obj.name!r} has no Pathglide bake to clear.", "segment")
    if not 0 <= index < len(segments):
        raise InvalidParameterError(
            f"{obj.name!r} has {len(segments)} segment(s) (0 to {len(segments) - 1}); there is no `segment` {index}.",
            "segment",
        )
    return clear_segments([(obj, [segments[index]])])


def clear_segments(work: Sequence[tuple[bpy.types.Object, Sequence[Segment]]]) -> list[str]:
    """Clear these segments of these objects, after checking them all."""
    for obj, chosen in work:
        for seg in chosen:
            _check_clearable(obj, seg)
    for obj, chosen in work:
        adopt_legacy(obj)
        for seg in chosen:
            _clear(obj, seg)
    tidy_helpers()  # Show Motion's collections left empty, and helpers of deleted objects
    return [o.name for o, _ in work]


def _check_clearable(obj: bpy.types.Object, seg: Segment) -> None:
    """Refuse to clear a segment whose keys may no longer be Pathglide's alone."""
    if obj.library is not None:
        raise InvalidParameterError(f"{obj.name!r} is linked from a library; it cannot be changed.", "object")
    if not segment_matches(obj, seg):
        raise InvalidParameterError(
            f"{obj.name!r} was baked into the action {seg.action_name!r}"
            + (f" (slot {seg.slot_identifier!r})" if seg.slot_identifier else "")
            + f" but now uses {where_now(obj)}; assign it again to clear the bake. Nothing was changed.",
            "object",
        )
    others = compat.action_other_users(obj)
    if others:
        raise InvalidParameterError(
            f"{obj.name!r} shares its action with {', '.join(map(repr, others))}; clearing would change them "
            "too. Make the action single-user first. Nothing was changed.",
            "object",
        )


def _clear(obj: bpy.types.Object, seg: Segment) -> None:
    """Take a segment's keys back; after the last, drop what the bakes made and restore the static values."""
    settings = settings_of(obj)
    rec = settings.record
    action = compat.assigned_action(obj)
    group = seg.bone or keyframes.TRANSFORM_GROUP
    keyframes.take_back(obj, seg.channels, seg.frame_start, seg.frame_end, seg.held(), group, freed_by(obj, seg))
    drop_action = remove_segment(obj, seg)
    if drop_action and action is not None and compat.action_is_empty(action):
        compat.unassign_action(obj)
        if action.users == 0:
            bpy.data.actions.remove(action)
    if seg.bone and not any(s.bone == seg.bone for s in settings.segments):
        restore_bone(obj, seg.bone)  # the bone's last segment: its static values come back
    if len(settings.segments):
        if not any(s.bone == "" for s in settings.segments):
            _restore_static(obj)
        return
    ad = obj.animation_data
    if rec.created_animation_data and ad is not None and ad.action is None and not len(ad.drivers) and not len(ad.nla_tracks):
        # The first bake added the animation data; nothing else uses it now.
        obj.animation_data_clear()
    _restore_static(obj)
    rec.is_baked = False


def _restore_static(obj: bpy.types.Object) -> None:
    """The rotation mode and static transform from before the first bake of the object itself."""
    rec = settings_of(obj).record
    if rec.muted_constraint:
        # A Follow Path constraint a bake adopted acted before it: it acts again.
        muted = obj.constraints.get(rec.muted_constraint)
        if muted is not None:
            muted.mute = False
        rec.muted_constraint = ""
    if not rec.previous_rotation_mode:
        return  # no bake of the object itself changed them
    animated = {(fc.data_path, fc.array_index) for fc in compat.object_fcurves(obj)}
    restore_static(obj, rec, "previous_", lambda prop: prop, animated)
    rec.previous_rotation_mode = ""
