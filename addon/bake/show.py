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
from ..settings.properties import settings_of
from .resolve import BakeError, BakeRequest
from .segments import Segment, adopt_legacy, segment_options, segments_of
from .service import sample_requests
from .show_motion import Showing, set_stored_show_motion, show_segments, shown_message

#: Orientations with a centre of interest (a line of view is drawn to it).
LOOKING = ("look-at", "look-ahead")


def not_baked_message(obj: bpy.types.Object) -> str:
    return (f"{obj.name!r} is not baked, and Show Motion shows a bake's motion: bake it first (Show Motion can be "
            "on for the bake). Nothing was changed.")


def show_baked_motion(
    objects: Sequence[bpy.types.Object], every: int, scene: bpy.types.Scene
) -> tuple[list[bpy.types.Object], list[Message]]:
    """Make the Show Motion helpers of every segment of these baked objects.

    Parameters
    ----------
    every : int
        The axes (and a camera's line to its centre of interest) every this many frames.

    Returns
    -------
    helpers : list of bpy.types.Object
    messages : list of Message
        One per helper (what it shows), and a warning for each segment whose centre of
        interest could not be found again (its helper has no lines of view).

    Raises
    ------
    InvalidParameterError
        An object is not baked (``objects``); nothing is changed.
    """
    for obj in objects:
        if not segments_of(obj):
            raise InvalidParameterError(not_baked_message(obj), "objects")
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
    helpers = show_segments(showing, scene)
    for obj in objects:
        settings = settings_of(obj)
        for item in settings.segments:
            set_stored_show_motion(item, every)
        settings.show_motion, settings.motion_marks = True, every
    return helpers, [shown_message(h) for h in helpers] + messages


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
    targets = sampled[0].motion.targets
    return (targets if len(targets) else None), ""
