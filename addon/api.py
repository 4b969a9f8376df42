"""The Python API for scripted scene setup: ``pathglide.bake``, ``pathglide.clear_bake``,
``pathglide.show_motion``, ``pathglide.hide_motion``, ``pathglide.smooth``,
``pathglide.surface_path``, ``pathglide.interpolate_keys``, ``pathglide.restore_keys``,
``pathglide.live_preview``.

The keywords are the options of the schema (:mod:`...core.requests.options` for a
bake, :mod:`...core.requests.smooth` for smoothing, :mod:`...core.requests.surface_path`
for surface paths), the same names as the shot files'
keys and the command line's flags; the signatures and the parameter lists of the
docstrings below are made from it.  A keyword takes its typed value
(``orientation=Orientation("rmf", bank=1)``) or its text (``orientation="rmf:bank=1"``);
objects may be given as objects or names, rows as arrays.

Inside Blender the functions are on the extension's module; in a Python environment
with the ``bpy`` wheel, ``import pathglide`` is enough (the extension registers itself
on first use and unregisters when Python exits).

Example::

    import bpy, pathglide
    report = pathglide.bake(["Drone*"], "FlightPath", frames=(1, 240), timing="sine")
    print(report["objects"][0]["path_length"])
"""

from __future__ import annotations

import inspect
import os
from collections.abc import Iterable, Mapping
from typing import Any, NamedTuple

import bpy
import numpy as np

from ..core.checks import whole_number
from ..core.errors import InvalidParameterError
from ..core.motion.sampling import MAX_FRAME
from ..core.requests.avoid import AVOID_OPTIONS, AvoidOptions
from ..core.requests.interpolate import INTERPOLATE_OPTIONS, InterpolateOptions, parse_channel
from ..core.requests.options import OPTIONS, read_options
from ..core.requests.presets import find_preset
from ..core.requests.report import BakeReport
from ..core.requests.smooth import SMOOTH_OPTIONS, SmoothOptions
from ..core.requests.surface_path import SURFACE_PATH_OPTIONS, SurfacePathOptions
from .bake import BakeRequest, resolve_objects
from .bake import bake as _bake
from .bake import clear_bake as _clear_bake
from .bake.avoid import avoid as _avoid
from .bake.interpolate import interpolate_as_asked
from .bake.interpolate import restore as _restore
from .bake.show import baked_objects, show_baked_motion
from .bake.show_motion import helper_summary
from .bake.show_motion import hide_motion as _hide_motion
from .bake.smooth import smooth_as_asked
from .bake.surface import surface_path as _surface_path
from .registration import ensure_registered
from .scene.context import current_scene
from .scene.measured import source_of
from .scene.objects import find_object
from .settings.presets import all_presets
from .ui.preview import live_preview_on, set_live_preview


def _names(objects: Any) -> list[Any]:
    if isinstance(objects, (str, bpy.types.Object)):
        return [objects]
    if isinstance(objects, Iterable):
        return list(objects)
    raise InvalidParameterError(f"`objects` must be objects or names, got {objects!r}.", "objects")


def _plain(value: Any) -> Any:
    """Blender objects as their names; numpy scalars as Python numbers (the schema reads the rest)."""
    if isinstance(value, bpy.types.Object):
        return value.name
    if isinstance(value, np.generic):
        return value.item()
    return value


def _scene(scene: Any) -> bpy.types.Scene:
    if scene is not None and not isinstance(scene, bpy.types.Scene):
        raise InvalidParameterError(f"`scene` must be a scene (bpy.types.Scene), got {type(scene).__name__}.", "scene")
    return scene or current_scene()


def _keywords(values: Mapping[str, Any]) -> dict[str, Any]:
    return {k: _plain(v) for k, v in values.items()}


def bake(
    objects: Any, path: Any = None, *, preset: str | None = None, scene: bpy.types.Scene | None = None, **options: Any
) -> BakeReport:
    """Bake objects along a curve as keyframes."""
    ensure_registered(at_exit=True)
    scene = _scene(scene)
    names = _names(objects)
    if not names:
        raise InvalidParameterError("`objects` is empty: name at least one object to bake.", "objects")
    values = _keywords(options)
    if path is not None and not isinstance(path, (str, bpy.types.Object)):
        # Points to pass through, shape (n, 3).
        try:
            arr = np.asarray(path, dtype=np.float64)
        except (TypeError, ValueError):
            raise InvalidParameterError("`path` given as points must be rows of three numbers (x, y, z).", "path") from None
        if arr.ndim != 2 or arr.shape[1] != 3:
            raise InvalidParameterError(f"`path` given as points must have shape (n, 3), got {arr.shape}.", "path")
        values["path_points"] = arr
    elif path is not None:
        values["path"] = _plain(path)
    if preset is not None:
        # The preset's values first, the keywords over them (as a shot file's [[bake]]).
        values = {**find_preset(all_presets(), preset).values, **values}
    opts = read_options(values, "", unknown="keyword", error=InvalidParameterError)
    return _bake([BakeRequest(names, opts)], scene=scene)


# What inspect.signature and help() show; mypy does not know that functions have __signature__.
bake.__signature__ = OPTIONS.signature(  # type: ignore[attr-defined]
    leading=[
        inspect.Parameter("objects", inspect.Parameter.POSITIONAL_OR_KEYWORD),
        inspect.Parameter("path", inspect.Parameter.POSITIONAL_OR_KEYWORD, default=None),
        inspect.Parameter("preset", inspect.Parameter.KEYWORD_ONLY, default=None),
    ],
    trailing=[inspect.Parameter("scene", inspect.Parameter.KEYWORD_ONLY, default=None)],
)
bake.__doc__ = f"""Bake objects along a curve as keyframes.

Every option can be given as its typed value or as text (as in a shot file); objects
as objects or names; rows as arrays.

Parameters
----------
objects : Object, str, or iterable of them
    Objects to move; strings are names or glob patterns (``"Drone*"``).
path : Object, str, or array_like of shape (n, 3)
    What to follow, in world space: a curve object (Bézier, Poly, NURBS), a mesh
    whose edges form a chain, a Curves object -- or points to pass through.
preset : str, optional
    A motion preset, by name or label (``pathglide presets`` lists them); the keywords
    given override its values.
{OPTIONS.docstring(skip=("path", "path_points"))}
scene : bpy.types.Scene, optional
    The context scene by default.

Returns
-------
BakeReport
    What happened to each object (the same type as ``BakeError.report``), read by
    attribute (``report.objects[0].path_length``) or by key as the JSON that
    ``pathglide bake --report`` writes (``report["objects"][0]["path_length"]``);
    ``report.to_dict()`` is that JSON.

Raises
------
pathglide.BakeError
    When any object cannot be baked; nothing is changed then.  ``.report``
    holds the per-object reasons.
InvalidParameterError
    An invalid option (its ``parameter`` attribute names it).
"""


def clear_bake(
    objects: Any, *, frame: int | None = None, bone: str | None = None, scene: bpy.types.Scene | None = None
) -> list[str]:
    """Remove Pathglide's keys from objects and restore what the bake changed.

    Parameters
    ----------
    objects : Object, str, or iterable of them
        Names may be glob patterns.
    frame : int, optional
        Clear only the segment whose frames include this one; the object's other
        segments keep their keys exactly (the static values come back with the last
        segment).  Objects without a segment there are left alone.
    bone : str, optional
        Clear only the bake of this pose bone of an armature (with ``frame``: its
        segment there); the object's own segments and its other bones' are kept.
        ``""`` clears only the object's own.

    Returns
    -------
    list of str
        Names of the objects whose bake (or segment) was cleared.

    Raises
    ------
    InvalidParameterError
        A ``frame`` that is not a whole number; an object that cannot be changed
        (linked, sharing its action, baked into an action it no longer uses).
    """
    ensure_registered(at_exit=True)
    if frame is not None:
        frame = whole_number(_plain(frame), "frame", -MAX_FRAME, MAX_FRAME)
    if bone is not None and not isinstance(bone, str):
        raise InvalidParameterError(f"`bone` must be a pose bone's name, got {bone!r}.", "bone")
    found = resolve_objects(_names(objects), _scene(scene))
    return _clear_bake(found, frame, bone)


def show_motion(objects: Any, *, every: int = 10, scene: bpy.types.Scene | None = None) -> dict[str, Any]:
    """Show baked objects' motion: a helper object per segment, from the keys they have.

    No key changes.  Each segment's helper shows where Blender puts the object at each
    of its frames, coloured by speed; baking the segment again keeps it.

    Parameters
    ----------
    objects : Object, str, or iterable of them
        Baked objects; names may be glob patterns.
    every : int
        The axes (and a camera's line to its centre of interest) every this many frames.

    Returns
    -------
    dict
        ``{"helpers": [{"name": "Cam.motion", "object": "Cam", "frames": [1, 120],
        "speed_low": ..., "speed_high": ..., "speed_unit": "m/s"}, ...], "messages": [...]}``

    Raises
    ------
    InvalidParameterError
        An object that is not baked, or ``every`` not a whole number >= 1; nothing is changed.
    """
    ensure_registered(at_exit=True)
    every = whole_number(_plain(every), "every", 1)
    scene = _scene(scene)
    helpers, messages = show_baked_motion(baked_objects(_names(objects), scene), every, scene)
    return {"helpers": [helper_summary(h) for h in helpers], "messages": [m.text for m in messages]}


def hide_motion(objects: Any, *, scene: bpy.types.Scene | None = None) -> int:
    """Remove the Show Motion helpers of objects; their keys are kept.

    Their segments no longer make helpers when baked again.  Returns how many helpers
    were removed.  Named objects must be baked; a glob pattern picks the baked ones.
    """
    ensure_registered(at_exit=True)
    scene = _scene(scene)
    return sum(_hide_motion(obj) for obj in baked_objects(_names(objects), scene))


def smooth(source: Any = None, method: Any = "average", *, scene: bpy.types.Scene | None = None, **options: Any) -> dict[str, Any]:
    """Smooth a measured path into a new curve object; the source is not changed."""
    ensure_registered(at_exit=True)
    scene = _scene(scene)
    for key in ("track", "csv"):
        given = options.get(key)
        if given is not None and not isinstance(given, (str, os.PathLike)):
            raise InvalidParameterError(f"`{key}` must be a file name, got {type(given).__name__}.", key)
    values = _keywords({"source": source, "method": method, **options})
    for key in ("track", "csv"):
        if isinstance(values.get(key), os.PathLike):
            values[key] = os.fspath(values[key])
    opts = SmoothOptions(**SMOOTH_OPTIONS.read(values, "", unknown="keyword", error=InvalidParameterError))
    result = smooth_as_asked(opts, source_of(opts, scene), scene)
    return result.to_dict()


# As for bake.
smooth.__signature__ = SMOOTH_OPTIONS.signature(  # type: ignore[attr-defined]
    leading=[
        inspect.Parameter("source", inspect.Parameter.POSITIONAL_OR_KEYWORD, default=None),
        inspect.Parameter("method", inspect.Parameter.POSITIONAL_OR_KEYWORD, default="average"),
    ],
    trailing=[inspect.Parameter("scene", inspect.Parameter.KEYWORD_ONLY, default=None)],
)
smooth.__doc__ = f"""Smooth a measured path into a new curve object; the source is not changed.

Parameters
----------
{SMOOTH_OPTIONS.docstring()}
scene : bpy.types.Scene, optional
    The context scene by default.

Returns
-------
dict
    ``{{"curve": name, "max_moved": ..., "rms_moved": ..., "points": n,
    "method": "gaussian:passes=1,width=8,ends=extrapolate", "rebaked": name or
    None, "pieces": k, "gaps": [{{"point": i, "why": "607.5 s without a point ..."}}],
    "glitches": [i, ...], "messages": [...]}}`` -- ``pieces``, ``gaps`` and
    ``glitches`` for a track file (one piece, none otherwise).

Raises
------
pathglide.core.PathglideError
    Bad input (the message names it); nothing is changed.
"""


class SurfacePathMade(NamedTuple):
    """What :func:`surface_path` returns: the curve object and the report (a dict)."""

    curve: bpy.types.Object
    report: dict[str, Any]


def surface_path(surface: Any = None, from_: Any = None, to: Any = None, *, scene: bpy.types.Scene | None = None,
                 **options: Any) -> SurfacePathMade:
    """Make a path on a surface into a new curve object; the surface is not changed."""
    ensure_registered(at_exit=True)
    scene = _scene(scene)
    values = _keywords({"surface": surface, "from_": from_, "to": to, **options})
    for key in ("from_", "to"):
        # A point as an array: numbers, which the schema reads as a point.
        if isinstance(values.get(key), (np.ndarray, list)):
            values[key] = tuple(_plain(c) for c in values[key])
    opts = SurfacePathOptions(**SURFACE_PATH_OPTIONS.read(values, "", unknown="keyword", error=InvalidParameterError))
    result = _surface_path(opts, scene=scene)
    return SurfacePathMade(result.curve, result.to_dict())


# As for bake.
surface_path.__signature__ = SURFACE_PATH_OPTIONS.signature(  # type: ignore[attr-defined]
    leading=[
        inspect.Parameter("surface", inspect.Parameter.POSITIONAL_OR_KEYWORD, default=None),
        inspect.Parameter("from_", inspect.Parameter.POSITIONAL_OR_KEYWORD, default=None),
        inspect.Parameter("to", inspect.Parameter.POSITIONAL_OR_KEYWORD, default=None),
    ],
    trailing=[inspect.Parameter("scene", inspect.Parameter.KEYWORD_ONLY, default=None)],
)
surface_path.__doc__ = f"""Make a path on a surface into a new curve object; the surface is not changed.

The curve holds one Poly spline through the path's points in world space (the object
at the identity transform), lifted by ``offset`` along the surface normal.  A curve of
the same name made by this function before is refilled; any other object of that name
is left alone and the call refused.

Parameters
----------
{SURFACE_PATH_OPTIONS.docstring()}
scene : bpy.types.Scene, optional
    The context scene by default.

Returns
-------
SurfacePathMade
    ``(curve, report)``: the curve object, and ``{{"surface": ..., "curve": ..., "method":
    "geodesic", "length": ..., "curve_length": ..., "points": k, "offset": ...,
    "snap_distances": {{"from": ..., "to": ...}}, "stop": None, "triangles": m,
    "prepared": True, "read_seconds": ..., "prepare_seconds": ..., "path_seconds": ...,
    "replaced": False, "messages": [...]}}`` -- the JSON ``pathglide surface-path
    --report`` writes.  ``prepared`` is False when the surface was prepared by an
    earlier call (its ``prepare_seconds`` is then 0).

Raises
------
pathglide.core.PathglideError
    Bad input (the message names it); nothing is changed.
"""


class RouteMade(NamedTuple):
    """What :func:`avoid` returns: the curve object and the report (a dict)."""

    curve: bpy.types.Object
    report: dict[str, Any]


def avoid(from_: Any = None, to: Any = None, obstacles: Any = None, *, scene: bpy.types.Scene | None = None,
          **options: Any) -> RouteMade:
    """Make a route around obstacles into a new curve object (and with ``frames``, bake ``object`` along it)."""
    ensure_registered(at_exit=True)
    scene = _scene(scene)
    if isinstance(obstacles, (list, tuple)):
        # A list of objects or names: the option's comma-separated names.
        obstacles = ",".join(o if isinstance(o, str) else getattr(o, "name", repr(o)) for o in obstacles)
    elif isinstance(obstacles, bpy.types.Collection):
        obstacles = obstacles.name
    values = _keywords({"from_": from_, "to": to, "obstacles": obstacles, **options})
    for key in ("from_", "to"):
        if isinstance(values.get(key), (np.ndarray, list)):
            values[key] = tuple(_plain(c) for c in values[key])
        elif isinstance(values.get(key), bpy.types.Object):
            values[key] = values[key].name
    if isinstance(values.get("via"), (list, tuple)):
        # Via points: objects (by name), names, or points (x, y, z).
        values["via"] = [v.name if isinstance(v, bpy.types.Object) else
                         tuple(_plain(c) for c in v) if isinstance(v, (np.ndarray, list, tuple)) else v
                         for v in values["via"]]
    if isinstance(values.get("object"), bpy.types.Object):
        values["object"] = values["object"].name
    opts = AvoidOptions(**AVOID_OPTIONS.read(values, "", unknown="keyword", error=InvalidParameterError))
    result = _avoid(opts, scene=scene)
    return RouteMade(result.curve, result.to_dict())


avoid.__signature__ = AVOID_OPTIONS.signature(  # type: ignore[attr-defined]
    leading=[
        inspect.Parameter("from_", inspect.Parameter.POSITIONAL_OR_KEYWORD, default=None),
        inspect.Parameter("to", inspect.Parameter.POSITIONAL_OR_KEYWORD, default=None),
        inspect.Parameter("obstacles", inspect.Parameter.POSITIONAL_OR_KEYWORD, default=None),
    ],
    trailing=[inspect.Parameter("scene", inspect.Parameter.KEYWORD_ONLY, default=None)],
)
avoid.__doc__ = f"""Make a route around obstacles into a new curve object; with ``frames``, bake ``object`` along it.

The curve holds one Bézier spline in world space (the object at the identity transform).
``from_``, ``to``, ``object`` and each of ``via`` may be objects or names (``from_``,
``to`` and ``via`` also points x, y, z).  With ``frames`` (and ``object``) obstacles that
move are sampled over the frames and sub-frames, the route's timing keeps the clearance
from each at every time, and ``object`` is baked along the route (a bake like any other:
Clear Bake removes it); without ``frames`` nothing else changes.
``obstacles`` is a collection (or its name), a list of objects or names, or names
separated by commas.  A curve of the same name made by this function before is refilled;
any other object of that name is left alone and the call refused.

Parameters
----------
{AVOID_OPTIONS.docstring()}
scene : bpy.types.Scene, optional
    The context scene by default.

Returns
-------
RouteMade
    ``(curve, report)``: the curve object, and ``{{"curve": ..., "mode": "ground" or "space",
    "length": ..., "straight": ..., "ratio": ..., "clearance": ..., "radius": ...,
    "min_clearance": ..., "min_clearance_at": [x, y, z] or None, "min_clearance_obstacle":
    name or None, "certified_margin": ..., "obstacles": [{{"name": ..., "shape": "sphere"}}],
    "via": [[x, y, z], ...], "fillet_radii": [...], "turn_radius": ..., "read_seconds": ...,
    "plan_seconds": ..., "replaced": False, "messages": [...]}}`` and, with ``frames``,
    ``"mover": {{"frames", "moving_obstacles", "detours", "certified_margin",
    "certified_frame", "min_clearance", "min_clearance_frame", "min_clearance_obstacle",
    "max_speed", "peak_speed", "timing_keys", "plan_seconds", "bake_seconds", "bake"}}``
    -- the JSON ``pathglide avoid --report`` writes.

Raises
------
pathglide.core.PathglideError
    Bad input (the message names it; an end inside an obstacle names the obstacle and
    by how much); nothing is changed.
"""


def interpolate_keys(object: Any = None, channels: Any = None, family: Any = "catmull-rom", *,  # noqa: A002
                     scene: bpy.types.Scene | None = None, **options: Any) -> dict[str, Any]:
    """Re-interpolate an object's keys by a family; Restore Keys gives the originals back."""
    ensure_registered(at_exit=True)
    _scene(scene)
    values = _keywords({"object": object, "channels": channels, "family": family, **options})
    if values.get("channels") is None:
        values.pop("channels")
    rows = values.get("key_params")
    if isinstance(rows, os.PathLike):
        values["key_params"] = os.fspath(rows)
    opts = InterpolateOptions(**INTERPOLATE_OPTIONS.read(values, "", unknown="keyword", error=InvalidParameterError))
    return {"object": opts.object, **interpolate_as_asked(opts).to_dict()}


# As for bake.
interpolate_keys.__signature__ = INTERPOLATE_OPTIONS.signature(  # type: ignore[attr-defined]
    leading=[
        inspect.Parameter("object", inspect.Parameter.POSITIONAL_OR_KEYWORD, default=None),
        inspect.Parameter("channels", inspect.Parameter.POSITIONAL_OR_KEYWORD, default=None),
        inspect.Parameter("family", inspect.Parameter.POSITIONAL_OR_KEYWORD, default="catmull-rom"),
    ],
    trailing=[inspect.Parameter("scene", inspect.Parameter.KEYWORD_ONLY, default=None)],
)
interpolate_keys.__doc__ = f"""Re-interpolate an object's keys by a family; Restore Keys gives the originals back.

Scalar channels keep their keys, with Bézier handles that make every segment the
family's cubic exactly (a family that is not cubic gets the fewest extra keys within
``tolerance``); rotation channels are interpolated as rotations, one key per frame;
with ``timing`` and ``frames`` the channels move through their key poses at that timing,
one key per frame.  The original keys are kept in the action (interpolating again keeps
the first original): :func:`restore_keys` gives them back exactly.

Parameters
----------
{INTERPOLATE_OPTIONS.docstring()}
scene : bpy.types.Scene, optional
    Unused (the object is found by name in the file); accepted as the other functions do.

Returns
-------
dict
    ``{{"object": name, "family": "kochanek-bartels:tension=0.5", "channels": [{{"channel":
    "location[2]", "owner": name, "keys_before": n, "keys_after": k, "written": "bezier" or
    "per-frame", "exact": True, "max_error": 0.0}}, ...], "keys_written": ..., "messages":
    [...]}}`` -- the JSON ``pathglide interpolate --report`` writes.

Raises
------
pathglide.core.PathglideError
    Bad input (one key, keys on one frame, a channel that does not exist, a locked or
    driven channel, NLA tweak mode, a linked action, tension, continuity or bias outside
    [-1, 1]); the message names it, and nothing is changed.
"""


def restore_keys(object: Any, channels: Any = None, *, bone: str | None = None) -> list[str]:  # noqa: A002
    """Give back the keys :func:`interpolate_keys` (or the Graph Editor's Interpolate Keys) replaced.

    Parameters
    ----------
    object : Object or str
    channels : str or sequence of str, optional
        Only these channels (``"location[2]"``, ``"rotation_quaternion"``); default every
        re-interpolated channel of the object (its data's and shape keys' too).
    bone : str, optional
        Only the channels of this pose bone.

    Returns
    -------
    list of str
        The channels restored; empty when the object had none to restore.

    Raises
    ------
    pathglide.core.PathglideError
        A linked data-block or action, NLA tweak mode, a locked channel; nothing is changed.
    """
    ensure_registered(at_exit=True)
    obj = object if isinstance(object, bpy.types.Object) else find_object(str(_plain(object)), "object")
    given = [channels] if isinstance(channels, str) else list(channels or ())
    return _restore(obj, [parse_channel(c) for c in given], bone)


def live_preview(on: bool | None = None) -> bool:
    """Turn Live Preview on or off (as the Bake panel's switch does), or ask whether it is on.

    While it is on, a change of the active object's Pathglide settings, of its path or
    of its look-at and up objects bakes that object again (as the Bake button would, for
    it alone) when Blender's event loop next runs its timers: in a Blender with a window,
    not in the ``bpy`` module, where timers never run.  The switch is not saved in the
    file, and opening a file turns it off.  See ``docs/keys.md``, "Live Preview".

    Parameters
    ----------
    on : bool, optional
        ``True`` to turn it on, ``False`` to turn it off; ``None`` leaves it as it is.

    Returns
    -------
    bool
        Whether Live Preview is on now.
    """
    ensure_registered(at_exit=True)
    if on is not None:
        if not isinstance(on, bool):
            raise InvalidParameterError(f"`on` must be True or False, got {on!r}.", "on")
        set_live_preview(on)
    return live_preview_on()
