"""Measured paths in the scene, as points to smooth (:class:`SmoothSource`).

- a mesh: its edge chain (or loop), else its vertices in index order;
- a curve: the points of one spline (Bézier control points, Poly/NURBS points);
- a Curves object: the points of one curve;
- a grease pencil: one stroke of the active layer at the current frame (legacy on
  4.2, the new Grease Pencil from 4.3; see :mod:`..compat`);
- any object's animation: its world position at every frame of a range;
- a measured track: a GPX file or a CSV of ``x,y,z`` / ``t,x,y,z`` (:func:`track_source`),
  split at its gaps and cleared of its glitches, smoothed piece by piece; with times,
  the B-spline approximation is parameterised by them and the filters can smooth over
  time.
"""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path
from typing import cast

import bpy
import numpy as np
from numpy.typing import NDArray

from ...core.checks import whole_number
from ...core.errors import InvalidParameterError, PathError
from ...core.messages import Message
from ...core.requests.smooth import SmoothOptions
from ...core.tracks.cleaning import CleaningOptions, TrackPiece, clean_track
from ...core.tracks.reading import read_track
from .. import compat
from .arrays import point_array
from .context import current_scene
from .keys import key_frames
from .objects import find_object
from .paths import mesh_chain
from .transforms import ancestors, to_world, world_matrices_over_frames

GEOMETRY_TYPES = ("MESH", "CURVE", "CURVES", *compat.GREASE_PENCIL_TYPES)


@dataclasses.dataclass
class SmoothSource:
    """Points to smooth, in world space, and where they came from.

    Attributes
    ----------
    name : str
        Object or file name (the new curve is named after it).
    points : ndarray, shape (n, 3)
    closed : bool
    description : str
        For messages: ``"the edge chain of 'Track' (120 vertices)"``.
    frames : ndarray of int, shape (n,), optional
        For an animation: the frame of each point.
    obj : bpy.types.Object, optional
    times : ndarray, shape (n,), optional
        When each point was recorded (a motion's frames, a track's times): ``bspline``
        is then parameterised by time, so the smoothed point ``i`` is the curve at the
        time of point ``i``, and the filters can smooth ``over=time``.
    pieces : tuple of TrackPiece
        A track: its pieces, split at its gaps and cleared of its glitches
        (:mod:`...core.tracks.cleaning`); each is smoothed on its own.
    messages : list of Message
        What reading the source found (a track's gaps, glitches, projection).
    gaps : tuple of (int, str)
        A track: where a new piece starts (the input point) and why.
    glitches : tuple of int
        A track: the input points found to be glitches.
    """

    name: str
    points: NDArray[np.float64]
    closed: bool
    description: str
    frames: NDArray[np.int64] | None = None
    obj: bpy.types.Object | None = None
    times: NDArray[np.float64] | None = None
    pieces: tuple[TrackPiece, ...] = ()
    messages: list[Message] = dataclasses.field(default_factory=list)
    gaps: tuple[tuple[int, str], ...] = ()
    glitches: tuple[int, ...] = ()


def _pick(count: int, index: int | None, what: str, name: str) -> int:
    if count == 0:
        raise PathError(f"{name!r} has no {what}s to smooth.", what)
    i = 0 if index is None else index
    if not -count <= i < count:
        raise InvalidParameterError(f"{name!r} has {count} {what}(s); `{what}` {index} is out of range.", what)
    return i % count


def read_source(
    obj: bpy.types.Object,
    *,
    spline: int | None = None,
    stroke: int | None = None,
    animation: bool | None = None,
    frames: tuple[int, int] | None = None,
    scene: bpy.types.Scene | None = None,
) -> SmoothSource:
    """The points of a scene object, in world space (reads only).

    Parameters
    ----------
    spline : int, optional
        Curve and Curves objects: which spline (default the first).
    stroke : int, optional
        Grease pencil: which stroke of the active layer at the current frame
        (default the last one drawn).  Negative indices count from the end.
    animation : bool, optional
        Smooth the object's motion instead of its geometry.  By default objects
        without geometry to smooth (empties, cameras, lights...) use their motion.
    frames : (int, int), optional
        Frame range of the motion (default the scene's).

    Raises
    ------
    PathError, InvalidParameterError
        Nothing to smooth, an index out of range; the message names the object.
    """
    scene = scene or current_scene()
    spline = None if spline is None else whole_number(spline, "spline", -(2**31))
    stroke = None if stroke is None else whole_number(stroke, "stroke", -(2**31))
    use_motion = animation if animation is not None else obj.type not in GEOMETRY_TYPES
    if use_motion:
        return _motion_source(obj, frames, scene)
    if frames is not None:
        raise InvalidParameterError(
            f"`frames` are for smoothing a motion; {obj.name!r} is smoothed by its points (ask for its animation).", "frames"
        )
    if obj.type == "MESH":
        return _mesh_source(obj)
    if obj.type == "CURVE":
        return _curve_source(obj, spline)
    if obj.type == "CURVES":
        return _curves_source(obj, spline)
    return _stroke_source(obj, stroke)


def _motion_source(obj: bpy.types.Object, frames: tuple[int, int] | None, scene: bpy.types.Scene) -> SmoothSource:
    name = obj.name
    if frames is not None:
        if isinstance(frames, (str, bytes)) or not hasattr(frames, "__len__") or len(frames) != 2:
            raise InvalidParameterError(f"`frames` must be (start, end), got {frames!r}.", "frames")
        frames = (whole_number(frames[0], "frames", -(2**20)), whole_number(frames[1], "frames", -(2**20)))
    how = ""
    if frames is not None:
        start, end = frames
    else:
        start, end, how = _motion_range(obj, scene)
    if end <= start:
        raise InvalidParameterError(f"The frame range {start}-{end} is empty; the end must come after the start.", "frames")
    frame_list = np.arange(int(start), int(end) + 1)
    pts = world_matrices_over_frames(scene, [obj], frame_list)[name][:, :3, 3].copy()
    if np.ptp(pts, axis=0).max() == 0.0:
        raise PathError(f"{name!r} does not move in frames {start}-{end}; there is no motion to smooth.", "source")
    return SmoothSource(name, pts, False, f"the motion of {name!r} in frames {start}-{end}{how}", frame_list, obj,
                        frame_list.astype(np.float64))


def _motion_range(obj: bpy.types.Object, scene: bpy.types.Scene) -> tuple[int, int, str]:
    """The frames a motion is smoothed over when none are given: where the object (or a
    parent) is keyed, else the scene's range -- a camera keyed on 1-120 in a 250-frame
    scene has no motion after 120, and smoothing 130 still points would drag the end."""
    frames: set[float] = set()
    for o in [obj, *ancestors(obj)]:
        frames |= key_frames(o, ("",))
    if len(frames) >= 2:
        return int(math.floor(min(frames))), int(math.ceil(max(frames))), " (its keyed range)"
    return scene.frame_start, scene.frame_end, " (the scene's range)"


def _mesh_source(obj: bpy.types.Object) -> SmoothSource:
    # With edges they must form one chain (a branch is an error naming the vertex);
    # without, the vertices are taken in index order (an imported point track).
    local, closed, how = mesh_chain(obj, loose=len(cast(bpy.types.Mesh, obj.data).edges) == 0)
    if how == "vertex order":
        how = "vertices (in index order: it has no edges)"
    return SmoothSource(obj.name, to_world(obj, local), closed,
                        f"the {how} of {obj.name!r} ({len(local)} vertices)", obj=obj)


def _curve_source(obj: bpy.types.Object, spline: int | None) -> SmoothSource:
    splines = cast(bpy.types.Curve, obj.data).splines
    i = _pick(len(splines), spline, "spline", obj.name)
    sp = splines[i]
    co = point_array(sp.bezier_points, "co", 3) if sp.type == "BEZIER" else point_array(sp.points, "co", 4)[:, :3]
    return SmoothSource(obj.name, to_world(obj, co), bool(sp.use_cyclic_u),
                        f"the points of spline {i} of {obj.name!r} ({len(co)} points)", obj=obj)


def _curves_source(obj: bpy.types.Object, spline: int | None) -> SmoothSource:
    curves = cast(bpy.types.Curves, obj.data)
    i = _pick(len(curves.curves), spline, "spline", obj.name)
    c = curves.curves[i]
    co = point_array(curves.points, "position", 3)[c.first_point_index : c.first_point_index + c.points_length]
    cyclic = curves.attributes.get("cyclic")
    closed = bool(cyclic.data[i].value) if cyclic is not None else False
    return SmoothSource(obj.name, to_world(obj, co), closed,
                        f"the points of curve {i} of {obj.name!r} ({len(co)} points)", obj=obj)


def _stroke_source(obj: bpy.types.Object, stroke: int | None) -> SmoothSource:
    try:
        layer, strokes = compat.grease_pencil_strokes(obj)
    except LookupError as exc:
        raise PathError(f"Nothing to smooth: {exc}.", "stroke") from None
    i = _pick(len(strokes), -1 if stroke is None else stroke, "stroke", obj.name)
    co, closed = strokes[i]
    return SmoothSource(obj.name, to_world(obj, co), closed,
                        f"stroke {i} of layer {layer!r} of {obj.name!r} ({len(co)} points)", obj=obj)


def track_source(path: str | Path, cleaning: CleaningOptions | None = None,
                 origin: tuple[float, float, float] | None = None) -> SmoothSource:
    """A measured track from a file (GPX, or CSV of ``x,y,z`` / ``t,x,y,z``), split at its
    gaps and cleared of its glitches (see :mod:`...core.tracks`).

    Raises
    ------
    SpecError, PathError
        An unreadable file, a bad row or point (the message gives its line), times that
        go backwards.
    """
    raw = read_track(path, origin)
    clean = clean_track(raw.points, raw.times, raw.pieces, cleaning, Path(path).name)
    return SmoothSource(
        raw.name, raw.points, False, raw.description, times=raw.times, pieces=clean.pieces,
        messages=[*raw.messages, *clean.messages], gaps=clean.gaps, glitches=clean.glitches,
    )


def source_of(options: SmoothOptions, scene: bpy.types.Scene | None = None) -> SmoothSource:
    """What smoothing options name: their track file (:func:`track_source`, with their
    cleaning and origin) or their scene object (:func:`read_source`)."""
    if options.track_file is not None:
        return track_source(options.track_file, options.cleaning, options.origin)
    assert options.source is not None  # one of the two (SmoothOptions)
    return read_source(
        find_object(options.source, "source"), spline=options.spline, stroke=options.stroke,
        animation=options.animation, frames=options.frames, scene=scene,
    )
