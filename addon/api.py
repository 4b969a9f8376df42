"""The Python API for scripted scene setup: ``pathglide.bake``, ``pathglide.clear_bake``, ``pathglide.smooth``.

Keywords mirror the command line's flags.  Inside Blender the functions are on the
extension's module; in a Python environment with the ``bpy`` wheel, ``import
pathglide`` is enough (the extension registers itself on first use and unregisters
when Python exits).

Example::

    import bpy, pathglide
    report = pathglide.bake(["Drone*"], "FlightPath", frames=(1, 240), timing="sine")
    print(report["objects"][0]["path_length"])
"""

from __future__ import annotations

import os
from collections.abc import Iterable
from typing import Any

import bpy
import numpy as np

from ..core.errors import InvalidParameterError
from ..core.requests.options import BakeOptions
from .bake import BakeRequest, resolve_objects
from .bake import bake as _bake
from .bake import clear_bake as _clear_bake
from .registration import ensure_registered


def _names(objects: Any) -> list[Any]:
    if isinstance(objects, (str, bpy.types.Object)):
        return [objects]
    if isinstance(objects, Iterable):
        return list(objects)
    raise InvalidParameterError(f"`objects` must be objects or names, got {objects!r}.", "objects")


def _name_of(value: Any, parameter: str) -> str | None:
    if value is None:
        return None
    if isinstance(value, bpy.types.Object):
        return value.name
    if isinstance(value, str):
        return value
    raise InvalidParameterError(f"`{parameter}` must be an object or a name, got {value!r}.", parameter)


def _point_or_name(value: Any, parameter: str) -> Any:
    """An object as its name, a sequence of three numbers as a point; others unchanged."""
    if isinstance(value, bpy.types.Object):
        return value.name
    if isinstance(value, (list, tuple, np.ndarray)) and not isinstance(value, str):
        try:
            return tuple(float(c) for c in value)
        except (TypeError, ValueError):
            raise InvalidParameterError(
                f"`{parameter}` must be an object, a name or a point (x, y, z) of numbers, got {value!r}.", parameter
            ) from None
    return value


def _whole(value: Any, parameter: str) -> Any:
    """numpy integers (and pairs of them) as Python ints; anything else unchanged."""
    if isinstance(value, np.integer):
        return int(value)
    if isinstance(value, (tuple, list, np.ndarray)) and not isinstance(value, str):
        return tuple(int(v) if isinstance(v, np.integer) else v for v in value)
    return value


def bake(
    objects: Any,
    path: Any = None,
    *,
    frames: tuple[int, int] | None = None,
    timing: str = "sine",
    timing_keys: Any = None,
    velocity_keys: Any = None,
    start: int | None = None,
    duration: int | None = None,
    arrive: int | None = None,
    speed: float | None = None,
    fit_positions: Any = None,
    fit_object: Any = None,
    fit_control_points: int = 0,
    fit_order: int = 4,
    orientation: str | None = None,
    look_at: Any = None,
    up: Any = None,
    forward_axis: str = "AUTO",
    up_axis: str = "AUTO",
    roll_keys: Any = None,
    orientation_keys: Any = None,
    orientation_keys_object: Any = None,
    spline: int | None = None,
    rotation: str = "quaternion",
    interpolation: str = "bezier",
    replace: bool = False,
    join_splines: bool = False,
    family: str | None = None,
    scene: bpy.types.Scene | None = None,
) -> dict[str, Any]:
    """Bake objects along a curve as keyframes.

    Parameters
    ----------
    objects : Object, str, or iterable of them
        Objects to move; strings are names or glob patterns (``"Drone*"``).
    path : Object, str, or array_like of shape (n, 3)
        What to follow, in world space: a curve object (Bézier, Poly, NURBS), a mesh
        whose edges form a chain, a Curves object -- or points to pass through.
    frames : (int, int), optional
        First and last frame, inclusive; the scene's frame range by default.
    timing : str
        Distance-time function, ``NAME[:key=value,...]``: ``"constant"``, ``"sine"``,
        ``"sine-cruise:k1=0.2,k2=0.8"``, ``"parabolic"``, ``"cubic"``, Blender's easings
        (``"quad-in-out"``, ``"back-out:overshoot=2"``...), or a timing preset name.
    timing_keys : array_like of rows (t, s[, v[, a]]), optional
        Keys of a smooth distance-time curve (normalised); replaces ``timing``.
    velocity_keys : array_like of rows (t, v), optional
        A velocity sketch, scaled to cover the path exactly; replaces ``timing``.
    start, duration, arrive, speed : optional
        Instead of ``frames``: the first frame (default: the scene's), and the length
        in frames, the arrival frame, or an average speed in units per second.
    fit_positions : array_like of rows (t, x, y, z), optional
        Timed positions (seconds, world space): a least-squares B-spline path is fitted
        to them (a new curve object) and the object follows it with its recorded timing;
        ``path`` is then not given.
    fit_object : Object or str, optional
        Fit to an animated object instead (an empty keyed by hand, a tracked marker):
        its world positions at its location keys.
    fit_control_points, fit_order : int
        Size and order of the fitted B-spline (0 control points: chosen from the data).
    orientation : str, optional
        ``NAME[:key=value,...]``: ``"tangent"`` (Follow Path with Z-Up twist, and the curve's tilt),
        ``"fixed-up"``, ``"frenet"``, ``"rmf"`` (rotation-minimising), ``"look-at"``,
        ``"look-ahead:ahead=4,points=5"``, ``"keys:interp=squad"``; every one takes
        ``roll``, ``bank``, ``bank_limit``, ``bank_smooth``, ``gravity``, ``tilt``
        (see docs/orientation.md).  Defaults to ``"look-at"`` when ``look_at`` is
        given, else ``"tangent"``.
    look_at : Object, str or (float, float, float), optional
        Centre of interest: an object (followed as it moves), a world-space point,
        or with ``look-at:along=true`` a curve the centre of interest travels.
    up : Object, str or (float, float, float), optional
        Up reference: an axis (``"+Z"``), a direction, an object (up towards it; a
        curve: towards its point at the same fraction) or ``"Object:+Z"`` (that
        object's axis).  World +Z by default.
    forward_axis, up_axis : str
        Local axes sent forward and up (``"+Y"``, ``"-Z"``, ...), or ``"AUTO"``:
        -Z/+Y for cameras and lights, +Y/+Z for other objects.
    roll_keys : array_like of rows (x, degrees), optional
        Extra roll at normalised time (or distance, ``roll_by=distance``).
    orientation_keys : array_like of rows (at, w, x, y, z) or (at, rx, ry, rz), optional
        Keys of the ``keys`` orientation at frames (or distances, ``by=distance``):
        world rotations as quaternions, or XYZ Euler angles in degrees.
    orientation_keys_object : Object or str, optional
        Take the keys from this object's keyed rotation instead.
    spline : int, optional
        Spline index for curves with several (the first by default).
    rotation : {"quaternion", "euler"}
    interpolation : {"bezier", "linear"}
    replace : bool
        Overwrite keys you made on the baked channels within the frame range.
    join_splines : bool
        Follow every spline of the curve, one after another.
    family : str, optional
        ``NAME[:key=value,...]``: how points (a mesh's vertices, or ``path`` given as
        points) become a path: ``linear``, ``catmull-rom``, ``natural-cubic``, ...
    scene : bpy.types.Scene, optional
        The context scene by default.

    Returns
    -------
    dict
        The report, as ``pathglide bake --report`` writes it: ``{"ok": True,
        "objects": [{"object": ..., "path_length": ..., "frames_written": ...,
        "max_speed_deviation": ..., "warnings": [...]}, ...]}``.

    Raises
    ------
    pathglide.BakeError
        When any object cannot be baked; nothing is changed then.  ``.report``
        holds the per-object reasons.
    InvalidParameterError
        An invalid option (its ``parameter`` attribute names it).
    """
    ensure_registered(at_exit=True)
    if scene is not None and not isinstance(scene, bpy.types.Scene):
        raise InvalidParameterError(f"`scene` must be a scene (bpy.types.Scene), got {type(scene).__name__}.", "scene")
    look_at = _point_or_name(look_at, "look_at")
    up = _point_or_name(up, "up")
    points = None
    if not isinstance(path, (str, bpy.types.Object)) and path is not None:
        try:
            arr = np.asarray(path, dtype=np.float64)
        except (TypeError, ValueError):
            raise InvalidParameterError("`path` given as points must be rows of three numbers (x, y, z).", "path") from None
        if arr.ndim != 2 or arr.shape[1] != 3:
            raise InvalidParameterError(f"`path` given as points must have shape (n, 3), got {arr.shape}.", "path")
        points = tuple(tuple(float(c) for c in p) for p in arr)

    def rows(value: Any, name: str) -> tuple[tuple[float, ...], ...] | None:
        if value is None:
            return None
        try:
            return tuple(tuple(float(x) for x in row) for row in np.asarray(value, dtype=np.float64))
        except (TypeError, ValueError):
            raise InvalidParameterError(f"`{name}` must be rows of numbers.", name) from None

    names = _names(objects)
    if not names:
        raise InvalidParameterError("`objects` is empty: name at least one object to bake.", "objects")
    frames, spline, start, duration, arrive = (
        _whole(frames, "frames"), _whole(spline, "spline"), _whole(start, "start"), _whole(duration, "duration"),
        _whole(arrive, "arrive"),
    )
    if isinstance(speed, np.floating):
        speed = float(speed)
    options = BakeOptions(
        path=_name_of(path, "path") if points is None else None,
        path_points=points,
        timing_keys=rows(timing_keys, "timing_keys"),
        velocity_keys=rows(velocity_keys, "velocity_keys"),
        start=start,
        duration=duration,
        arrive=arrive,
        speed=speed,
        fit_positions=rows(fit_positions, "fit_positions"),
        fit_object=_name_of(fit_object, "fit_object"),
        fit_control_points=fit_control_points,
        fit_order=fit_order,
        join_splines=join_splines,
        family=family,
        spline=spline,
        frames=frames,  # type: ignore[arg-type]
        timing=timing,
        orientation=orientation,
        look_at=look_at,
        up=up,
        forward_axis=forward_axis,
        up_axis=up_axis,
        roll_keys=rows(roll_keys, "roll_keys"),
        orientation_keys=rows(orientation_keys, "orientation_keys"),
        orientation_keys_object=_name_of(orientation_keys_object, "orientation_keys_object"),
        rotation=rotation,
        interpolation=interpolation,
        replace=replace,
    )
    report = _bake([BakeRequest(names, options)], scene=scene)
    return report.to_dict()


def clear_bake(objects: Any, *, scene: bpy.types.Scene | None = None) -> list[str]:
    """Remove Pathglide's keys from objects and restore what the bake changed.

    Parameters
    ----------
    objects : Object, str, or iterable of them
        Names may be glob patterns.

    Returns
    -------
    list of str
        Names of the objects whose bake was cleared.
    """
    ensure_registered(at_exit=True)
    found = resolve_objects(_names(objects), scene or bpy.context.scene)
    return _clear_bake(found)


def smooth(
    source: Any = None,
    method: str = "average",
    *,
    csv: Any = None,
    spline: int | None = None,
    stroke: int | None = None,
    animation: bool | None = None,
    frames: tuple[int, int] | None = None,
    curve: str = "bezier",
    name: str | None = None,
    rebake: bool = False,
    scene: bpy.types.Scene | None = None,
) -> dict[str, Any]:
    """Smooth a measured path into a new curve object; the source is not changed.

    Parameters
    ----------
    source : Object or str, optional
        A mesh (its edge chain), a curve or Curves object (one spline's points), a
        grease pencil (one stroke of the active layer at the current frame), or any
        object's motion.  Give ``csv`` instead to smooth a file of points.
    method : str
        ``NAME[:key=value,...]``: ``average``, ``cubic``, ``box``, ``tent``,
        ``gaussian``, ``bspline``, with parameters ``passes``, ``width`` (sample
        steps), ``ends`` (``clamp``, ``reflect``, ``extrapolate``; ``keep``, ``extrapolate``, ``follow`` for cubic),
        ``points`` and ``degree`` (bspline).  E.g. ``"gaussian:width=8"``.
    csv : str or path-like, optional
        A CSV of points ``x,y,z`` or ``t,x,y,z`` (world space).
    spline, stroke : int, optional
        Which spline of a curve (default the first) or stroke of a grease pencil
        (default the last drawn).
    animation : bool, optional
        Smooth the object's motion (world position per frame) rather than its
        points; the default for objects without points (empties, cameras...).
    frames : (int, int), optional
        Frame range of the motion (default the scene's).
    curve : {"bezier", "poly"}
        Kind of spline the new curve gets.
    name : str, optional
        Name of the new curve (default ``"<source>.smoothed"``).
    rebake : bool
        For a motion: also make a copy of the object that follows the smoothed
        motion at the same frames.

    Returns
    -------
    dict
        ``{"curve": name, "max_moved": ..., "rms_moved": ..., "points": n,
        "method": "gaussian:passes=1,width=8,ends=extrapolate", "rebaked": name or
        None, "messages": [...]}``.

    Raises
    ------
    pathglide.core.PathglideError
        Bad input (the message names it); nothing is changed.
    """
    from ..core.smoothing import SmoothingOptions
    from .bake import find_object
    from .bake.smooth import smooth as _smooth
    from .scene.measured import csv_source, read_source

    ensure_registered(at_exit=True)
    scene = scene or bpy.context.scene
    if (source is None) == (csv is None):
        raise InvalidParameterError("Give either `source` (an object) or `csv` (a file of points).", "source")
    if csv is not None:
        if not isinstance(csv, (str, os.PathLike)):
            raise InvalidParameterError(f"`csv` must be a file name, got {type(csv).__name__}.", "csv")
        src = csv_source(csv)
    else:
        src = read_source(find_object(str(_name_of(source, "source")), "source"), spline=spline, stroke=stroke,
                          animation=animation, frames=frames, scene=scene)
    if not isinstance(method, str):
        raise InvalidParameterError(f"`method` must be text such as 'gaussian:width=8', got {method!r}.", "method")
    result = _smooth(src, SmoothingOptions.from_text(method), curve=curve, name=name, rebake=rebake, scene=scene)
    return result.to_dict()

