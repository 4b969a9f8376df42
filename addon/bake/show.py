"""Show Motion for objects already baked: their segments' helpers, made from the keys they have.

Nothing is baked again and no key changes: the helpers show what Blender plays (see
:mod:`.show_motion`).  Only a camera's centre of interest is not in the keys; it is
found again by sampling the segment's options (the bake's first phases, which read
only).  Each segment's stored options are switched to Show Motion, so that baking it
again keeps its helper.
"""

from __future__ import annotations

from collections.abc import Sequence

import bpy
import numpy as np
from numpy.typing import NDArray

from ...core.errors import InvalidParameterError, PathglideError
from ...core.messages import Message
from ..scene.objects import resolve_objects
from .resolve import BakeError, BakeRequest
from .segments import Segment, adopt_legacy, segment_options, segments_of
from .service import sample_requests
from .show_motion import Showing, segment_of, set_stored_show_motion, show_segments, shown_message

#: Orientations with a centre of interest (a line of view is drawn to it).
LOOKING = ("look-at", "look-ahead")


def not_baked_message(obj: bpy.types.Object) -> str:
    return (f"{obj.name!r} is not baked, and Show Motion shows a bake's motion: bake it first (Show Motion can be "
            "on for the bake). Nothing was changed.")


def baked_objects(patterns: Sequence[str | bpy.types.Object], scene: bpy.types.Scene) -> list[bpy.types.Object]:
    """The objects Show Motion (or Hide Motion) is asked for: named ones must be baked and
    local; a glob pattern picks the baked local objects it matches.

    Raises
    ------
    InvalidParameterError
        A named object is not baked or is linked, a pattern matches no baked object, or a
        name matches nothing (``objects``).
    """
    found: list[bpy.types.Object] = []
    for item in patterns:
        glob = isinstance(item, str) and any(c in item for c in "*?[")
        matched = [o for o in resolve_objects([item], scene) if not glob or (segments_of(o) and o.library is None)]
        if glob and not matched:
            raise InvalidParameterError(f"No baked object in the scene matches {item!r}.", "objects")
        for obj in matched:
            _check_showable(obj)
            if obj not in found:
                found.append(obj)
    return found


def _check_showable(obj: bpy.types.Object) -> None:
    """Refuse (naming it) an object whose motion cannot be shown here: linked, or not baked."""
    if obj.library is not None:
        raise InvalidParameterError(
            f"{obj.name!r} is linked from a library; its motion is shown in the library's file.", "objects")
    if not segments_of(obj):
        raise InvalidParameterError(not_baked_message(obj), "objects")


def show_baked_motion(
    objects: Sequence[bpy.types.Object], every: int, scene: bpy.types.Scene
) -> tuple[list[bpy.types.Object], list[Message]]:
    """Make the Show Motion helpers of every segment of these baked objects.

    No key and no setting of the objects changes: only each segment's stored options
    (so that baking it again keeps its helper).

    Parameters
    ----------
    objects : sequence of bpy.types.Object
        Baked local objects (:func:`baked_objects`).
    every : int
        The axes (and a camera's line to its centre of interest) every this many frames.

    Returns
    -------
    helpers : list of bpy.types.Object
    messages : list of Message
        One per helper (what it shows), and a warning for each segment not shown or
        whose centre of interest could not be found again (its helper has no lines of view).

    Raises
    ------
    InvalidParameterError
        An object is not baked or is linked (``objects``); nothing is changed.
    """
    for obj in objects:
        _check_showable(obj)
    showing: list[Showing] = []
    messages: list[Message] = []
    for obj in objects:
        adopt_legacy(obj)
        for seg in segments_of(obj):
            targets, why = _targets(obj, seg, scene)
            if why:
                messages.append(Message.warning(
                    f"Show Motion of {obj.name!r} on frames {seg.frames}: no lines of view, as its centre of interest "
                    f"cannot be found again ({why})."
                ))
            showing.append(Showing(obj, seg.bone, seg.frame_start, seg.frame_end, every, targets))
    made, why_not = show_segments(showing, scene)
    for shown, helper in zip(showing, made):
        if helper is not None:
            set_stored_show_motion(segment_of(shown), every)
    helpers = [h for h in made if h is not None]
    return helpers, [shown_message(h) for h in helpers] + list(why_not.values()) + messages


def _targets(obj: bpy.types.Object, seg: Segment, scene: bpy.types.Scene) -> tuple[NDArray[np.float64] | None, str]:
    """A segment's centre of interest at its frames (or None), and why it could not be found."""
    try:
        options = segment_options(obj, seg)
    except PathglideError as exc:
        return None, str(exc)
    if options.orientation is None or options.orientation.method not in LOOKING:
        return None, ""
    try:
        report, sampled = sample_requests([BakeRequest([obj], options)], scene)
    except (BakeError, PathglideError) as exc:
        return None, str(exc)
    if not sampled:
        failed = report.failures
        return None, (failed[0].error or "it did not sample") if failed else "it did not sample"
    motion = sampled[0].motion
    if not len(motion.targets):
        return None, ""
    # The segment may have given a boundary frame to a later bake since: its frames only.
    keep = (motion.frames >= seg.frame_start) & (motion.frames <= seg.frame_end)
    if int(keep.sum()) != seg.frame_end - seg.frame_start + 1:
        return None, f"its options cover frames {int(motion.frames[0])}-{int(motion.frames[-1])}"
    return motion.targets[keep], ""
