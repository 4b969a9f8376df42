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
from ...core.paths.bezier import BezierPath
from ...core.paths.conversion import to_cubic_bezier
from ...core.paths.families import through_points
from ...core.paths.joining import bridged
from ...core.requests.smooth import SmoothOptions
from ...core.smoothing import Smoothed, SmoothingOptions, smooth_points
from ...core.smoothing.kernels import FILTERS
from ...core.smoothing.pieces import SmoothedTrack, smooth_track
from .. import compat
from ..scene.arrays import as_array
from ..scene.context import current_scene
from ..scene.curves import Spline, new_curve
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
    track : SmoothedTrack, optional
        A track: each piece and what smoothing made of it (``smoothed`` then has every
        piece's points one after another).
    """

    curve: bpy.types.Object
    smoothed: Smoothed
    source: SmoothSource
    rebaked: bpy.types.Object | None = None
    messages: list[Message] = dataclasses.field(default_factory=list)
    track: SmoothedTrack | None = None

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
            "pieces": len(self.track.pieces) if self.track is not None else 1,
            "gaps": [{"point": i, "why": why} for i, why in self.source.gaps],
            "glitches": list(self.source.glitches),
            "rebaked": self.rebaked.name if self.rebaked is not None else None,
            "messages": [str(m) for m in self.messages],
        }


def _spline(s: Smoothed, kind: str, tolerance: float) -> tuple[Spline, list[Message], BezierPath | None]:
    """One spline drawing smoothed points: a Poly through them, or a Bézier -- the
    B-spline itself, or centripetal Catmull-Rom through the points (no cusps or loops,
    exact as Bézier)."""
    if kind == "poly":
        return ("poly", s.points, s.closed), [], None
    messages: list[Message] = []
    if s.curve is not None:
        conv = to_cubic_bezier(s.curve, tolerance=tolerance)
        if not conv.exact:
            messages.append(Message.info(f"The degree-{s.options.degree} B-spline was copied as Bézier within {conv.max_error:.3g}."))
    else:
        path, _ = through_points(s.points, "catmull-rom", cyclic=s.closed, parameterisation="centripetal")
        conv = to_cubic_bezier(path)
    pts, left, right = conv.path.to_spline()
    return ("bezier", pts, left, right, conv.path.cyclic), messages, conv.path


def _make_curve(parts: list[Smoothed], kind: str, name: str, collection: bpy.types.Collection,
                tolerance: float, join: bool) -> tuple[bpy.types.Object, list[Message]]:
    """A new curve with one spline per smoothed part, or (``join``) one spline through
    them all with straight bridges over the gaps."""
    splines: list[Spline] = []
    paths: list[BezierPath] = []
    messages: list[Message] = []
    for part in parts:
        spline, said, path = _spline(part, kind, tolerance)
        splines.append(spline)
        if path is not None:
            paths.append(path)
        messages += [m for m in said if m not in messages]
    if join and len(parts) > 1:
        if kind == "poly":
            splines = [("poly", np.concatenate([p.points for p in parts]), False)]
        else:
            pts, left, right = bridged(paths).to_spline()
            splines = [("bezier", pts, left, right, False)]
    return new_curve(name, splines, collection), messages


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
    join_pieces: bool = False,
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
    join_pieces : bool
        A track in pieces (split at its gaps): one spline with straight, unsmoothed
        bridges over the gaps instead of one spline per piece.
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
    track: SmoothedTrack | None = None
    if source.pieces:
        track = _smooth_track(source, options)
        result = track.combined()
        parts = [p.smoothed for p in track.pieces]
    else:
        result = _smooth_one(source, options)
        parts = [result]
    messages = [*source.messages, *result.messages]
    target = collection or scene.collection
    default = f"{source.name}.smoothed" if source.frames is None else f"{source.name}.smoothed_path"
    obj, extra = _make_curve(parts, curve, name or default, target, tolerance, join_pieces)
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
    return SmoothResult(obj, result, source, rebaked, messages, track)


def smooth_as_asked(options: SmoothOptions, source: SmoothSource, scene: bpy.types.Scene | None = None) -> SmoothResult:
    """:func:`smooth` with what :class:`SmoothOptions` ask (the command line and the API)."""
    return smooth(source, options.method, curve=options.curve, name=options.name, rebake=options.rebake,
                  join_pieces=options.join_pieces, scene=scene)


def _named(exc: PathError, source: SmoothSource) -> PathError:
    # Name the source, not the core's parameter: "Point 3 of 'GPS' ..." is what to fix.
    text = str(exc).replace("of `points`", f"of {source.name!r}").replace("`points`", repr(source.name))
    return PathError(text, "source")


def _smooth_one(source: SmoothSource, options: SmoothingOptions) -> Smoothed:
    # The times go to the methods that use them: bspline's parameters, the filters'
    # `over=time` (and their note that uneven samples weigh unevenly by index).
    use_times = options.method == "bspline" or options.method in FILTERS
    try:
        return smooth_points(source.points, options, closed=source.closed, times=source.times if use_times else None)
    except PathError as exc:
        raise _named(exc, source) from None


def _smooth_track(source: SmoothSource, options: SmoothingOptions) -> SmoothedTrack:
    try:
        return smooth_track(source.pieces, options, source.name)
    except PathError as exc:
        raise _named(exc, source) from None


