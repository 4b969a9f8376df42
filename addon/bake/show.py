"""Show Motion for an object already baked: each of its segments baked again with it.

The keys come out as they were when the scene has not changed since the bake (the
same options give the same motion), and follow the scene when it has, so the picture
and the keys always agree.  Hiding is :func:`.show_motion.hide_motion`.
"""

from __future__ import annotations

import bpy

from ...core.errors import InvalidParameterError
from ...core.requests.report import BakeReport
from ..settings.properties import settings_of
from .resolve import BakeRequest
from .segments import segment_options, segments_of
from .service import bake


def show_baked_motion(obj: bpy.types.Object, every: int, scene: bpy.types.Scene | None = None) -> BakeReport:
    """Bake every segment of ``obj`` again with Show Motion, the axes every ``every`` frames.

    Returns
    -------
    BakeReport
        One entry per segment.

    Raises
    ------
    InvalidParameterError
        The object is not baked, or a segment cannot be baked again (its options say
        why); nothing is changed.
    BakeError
        A segment's bake failed (the segments before it were baked again).
    """
    segments = segments_of(obj)
    if not segments:
        raise InvalidParameterError(
            f"{obj.name!r} is not baked: Show Motion shows a bake's motion. Bake it first (with Show Motion on, "
            "or then Show Motion).", "show_motion",
        )
    # Every segment's options are read before any is baked: one that cannot be baked
    # again (its table was too long to keep) stops them all.
    requests = []
    for seg in segments:
        options = segment_options(obj, seg).replaced(show_motion=True, motion_marks=every)
        if seg.bone:
            options = options.replaced(bone=seg.bone)
        place = (seg.rank, seg.count, seg.lead) if seg.count > 1 else None
        requests.append(BakeRequest([obj], options, place=place))
    report = BakeReport()
    for request in requests:
        one = bake([request], scene=scene)
        report.pathglide, report.blender = one.pathglide, one.blender
        report.objects.extend(one.objects)
    settings = settings_of(obj)
    settings.show_motion, settings.motion_marks = True, every
    return report



