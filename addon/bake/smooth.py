"""Smooth Path: a measured path from the scene (or a CSV) into a new, smooth curve object.

One function, :func:`smooth`, serves the operator, the command line (``pathglide
smooth``) and the Python API (``pathglide.smooth``).  The source is never changed:
the result is a new curve object in world space, and, for an animated source asked
to be re-baked, a new copy of the object that follows the smoothed positions with
its own timing.

The sources it reads are in :mod:`..scene.measured`.
"""

from __future__ import annotations

import dataclasses
from typing import cast

import bpy
import numpy as np

from ...core.errors import InvalidParameterError, PathError, PathglideError
from ...core.messages import Message
from ...core.paths.conversion import to_cubic_bezier
from ...core.paths.families import through_points
from ...core.smoothing import Smoothed, SmoothingOptions, smooth_points
from .. import compat
from ..scene.arrays import as_array
from ..scene.context import current_scene
from ..scene.curves import new_bezier_curve, new_poly_curve
from ..scene.measured import SmoothSource
from ..scene.transforms import world_matrices_over_frames
from . import keyframes

CURVE_KINDS = ("bezier", "poly")


@dataclasses.dataclass
class SmoothResult:
    """What :func:`smooth` made.

    Attributes
    ----------
    curve : bpy.types.Object
        The new curve object.
    smoothed : Smoothed
        The core result (points before and after, how far they moved).
    source : SmoothSource
    rebaked : bpy.types.Object, optional
        The new copy of an animated source that follows the smoothed positions.
    messages : list of Message
    """

    curve: bpy.types.Object
    smoothed: Smoothed
    source: SmoothSource
    rebaked: bpy.types.Object | None = None
    messages: list[Message] = dataclasses.field(default_factory=list)

    def to_dict(self) -> dict[str, object]:
        s = self.smoothed
        return {
            "source": self.source.name,
            "description": self.source.description,
            "method": s.options.to_text(),
            "points": len(s.points),
            "closed": s.closed,
            "curve": self.curve.name,
            "max_moved": s.max_moved,
            "rms_moved": s.rms_moved,
            "rebaked": self.rebaked.name if self.rebaked is not None else None,
            "messages": [str(m) for m in self.messages],
        }


def _make_curve(s: Smoothed, kind: str, name: str, collection: bpy.types.Collection, tolerance: float) -> tuple[bpy.types.Object, list[Message]]:
    if kind == "poly":
        return new_poly_curve(name, s.points, s.closed, collection), []
    messages: list[Message] = []
    if s.curve is not None:
        conv = to_cubic_bezier(s.curve, tolerance=tolerance)
        if not conv.exact:
            messages.append(Message.info(f"The degree-{s.options.degree} B-spline was copied as Bézier within {conv.max_error:.3g}."))
    else:
        # Centripetal Catmull-Rom through the smoothed points: no cusps or loops, exact as Bézier.
        path, _ = through_points(s.points, "catmull-rom", cyclic=s.closed, parameterisation="centripetal")
        conv = to_cubic_bezier(path)
    pts, left, right = conv.path.to_spline()
    return new_bezier_curve(name, pts, left, right, conv.path.cyclic, collection), messages


def _check_rebake(source: SmoothSource) -> bpy.types.Object:
    obj = source.obj
    if obj is None or source.frames is None:
        raise InvalidParameterError("Only an object's motion can be re-baked (smooth its animation).", "rebake")
    active = [c.name for c in obj.constraints if c.enabled and c.influence > 0]
    if active:
        raise InvalidParameterError(
            f"{obj.name!r} is moved by constraints ({', '.join(active)}); location keys on a copy would not move it. "
            "Nothing was changed.",
            "rebake",
        )
    ad = obj.animation_data
    if ad is not None and any(d.data_path in ("location", "delta_location") for d in ad.drivers):
        raise InvalidParameterError(f"{obj.name!r} has drivers on its location; nothing was changed.", "rebake")
    if any(fc.data_path == "delta_location" for fc in compat.object_fcurves(obj)):
        raise InvalidParameterError(
            f"{obj.name!r} has keys on its delta location; key its location instead to re-bake it. Nothing was changed.",
            "rebake",
        )
    if ad is not None and len(ad.nla_tracks):
        raise InvalidParameterError(
            f"{obj.name!r} is animated through NLA strips; bake them into one action first. Nothing was changed.",
            "rebake",
        )
    return obj


def _rebake_copy(source: SmoothSource, s: Smoothed, scene: bpy.types.Scene, collection: bpy.types.Collection) -> bpy.types.Object:
    """A copy of the object (its own copy of the action) whose location keys follow the
    smoothed positions, one key per frame of the range; everything else it keeps."""
    obj = source.obj
    assert obj is not None and source.frames is not None
    parents = world_matrices_over_frames(scene, [obj], source.frames, what="parent")[obj.name]
    local = np.einsum("fij,fj->fi", np.linalg.inv(parents), np.column_stack([s.points, np.ones(len(s.points))]))[:, :3]
    local -= as_array(obj.delta_location)
    if not np.isfinite(local).all():
        raise InvalidParameterError(f"The parent of {obj.name!r} is scaled to zero; its motion cannot be re-baked.", "rebake")
    dup = obj.copy()
    dup.name = f"{obj.name}.smoothed"
    action = compat.assigned_action(obj)
    if action is not None:
        copied = dup.animation_data  # copied with the object, as its action is
        assert copied is not None
        copied.action = action.copy()
    collection.objects.link(dup)
    compat.ensure_action(dup, f"{dup.name}Action")
    for fc in compat.object_fcurves(dup):
        # The smoothed positions already include what modifiers (Noise, Cycles) did; on
        # the copy's location they would add it again.
        if fc.data_path == "location":
            for mod in list(fc.modifiers):
                fc.modifiers.remove(mod)
    channels = [keyframes.Channel("location", i, local[:, i]) for i in range(3)]
    keyframes.write_channels(dup, source.frames.astype(np.float64), channels, "BEZIER")
    return dup


def smooth(
    source: SmoothSource,
    options: SmoothingOptions,
    *,
    curve: str = "bezier",
    name: str | None = None,
    collection: bpy.types.Collection | None = None,
    rebake: bool = False,
    tolerance: float = 1e-5,
    scene: bpy.types.Scene | None = None,
) -> SmoothResult:
    """Smooth a source into a new curve object (and, if asked, re-bake a copy of it).

    Parameters
    ----------
    source : SmoothSource
    options : SmoothingOptions
    curve : {"bezier", "poly"}
        ``bezier``: centripetal Catmull-Rom through the smoothed points as an exact
        Bézier spline (for ``bspline``: the approximating curve itself, exact up to
        cubic); ``poly``: a Poly spline through the smoothed points.
    name : str, optional
        Name of the new curve (default ``"<source>.smoothed"``, for a motion
        ``"<source>.smoothed_path"``, the copy being ``"<source>.smoothed"``;
        Blender adds a number when a name is taken).
    collection : bpy.types.Collection, optional
        Where the new objects go (default the scene's collection).
    rebake : bool
        For a motion source: also make a copy of the object that follows the
        smoothed positions at the same frames (its own timing kept).
    tolerance : float
        Bézier copy of a B-spline above cubic: largest distance, relative to its size.

    Raises
    ------
    PathglideError
        Bad options or source; nothing is changed.
    """
    if curve not in CURVE_KINDS:
        raise InvalidParameterError(f"`curve` must be one of {', '.join(CURVE_KINDS)}, got {curve!r}.", "curve")
    if name is not None and (not isinstance(name, str) or not name.strip()):
        raise InvalidParameterError(f"`name` must be a non-empty text, got {name!r}.", "name")
    scene = scene or current_scene()
    if rebake:
        _check_rebake(source)
    times = source.times if options.method == "bspline" else None
    try:
        result = smooth_points(source.points, options, closed=source.closed, times=times)
    except PathError as exc:
        # Name the source, not the core's parameter: "Point 3 of 'GPS' ..." is what to fix.
        text = str(exc).replace("of `points`", f"of {source.name!r}").replace("`points`", repr(source.name))
        raise PathError(text, "source") from None
    messages = list(result.messages)
    target = collection or scene.collection
    default = f"{source.name}.smoothed" if source.frames is None else f"{source.name}.smoothed_path"
    obj, extra = _make_curve(result, curve, name or default, target, tolerance)
    messages += extra
    rebaked = None
    if rebake:
        try:
            rebaked = _rebake_copy(source, result, scene, target)
        except PathglideError:
            data = cast(bpy.types.Curve, obj.data)
            bpy.data.objects.remove(obj)
            bpy.data.curves.remove(data)
            raise
    messages.append(Message.info(
        f"Smoothed {source.description} into {obj.name!r}: {result.summary()}."
        + (f" {rebaked.name!r} follows the smoothed motion." if rebaked is not None else "")
    ))
    return SmoothResult(obj, result, source, rebaked, messages)


