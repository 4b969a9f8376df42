"""Plan: what each object follows, over which frames, and what it looks at.

The second phase of :func:`..bake`, and the only code that reads
:class:`~...core.requests.options.BakeOptions`: it turns a target's options into
an :class:`ObjectPlan` of scene objects, a path and a core
:class:`~...core.motion.sampling.MotionSpec`, so that later phases never look at
the options again (they only carry them to
:func:`~..settings.options.store_options`).  Planning reads the scene and writes
nothing.
"""

from __future__ import annotations

import dataclasses
import re
from collections.abc import Callable, Hashable, Sequence

import bpy
import numpy as np

from ...core.errors import InvalidParameterError, PathglideError
from ...core.messages import Message
from ...core.motion.sampling import MAX_FRAME, MotionSpec
from ...core.orientation.up import UpReference
from ...core.requests.options import BakeOptions
from ...core.requests.report import ObjectReport
from ...core.tracks.cleaning import CleaningOptions
from ...core.tracks.track_fit import NO_CLEANING
from ..scene.context import current_scene
from ..scene.keys import keyed_positions, keyed_rotations
from ..scene.objects import find_object
from ..scene.paths import PathSource, fitted_path, points_path, read_path
from ..scene.surfaces import Surface, read_surface, surface_object, surface_of_up
from .adopt import adopt_follow_path
from .bone import BonePlan, plan_bone
from .checks import check_object
from .resolve import Target
from .segments import baked_below

Point = tuple[float, float, float]


@dataclasses.dataclass(frozen=True)
class Fixed:
    """A fixed world value: the look-at point, or the up direction, ``(3,)``."""

    value: Point


@dataclasses.dataclass(frozen=True)
class FromObject:
    """An object's world position at each frame, or with ``axis`` its local axis there.

    Attributes
    ----------
    obj : bpy.types.Object
    axis : str or None
        ``"+Z"``, ``"-X"`` ... for an up object's axis; ``None`` for its position.
    """

    obj: bpy.types.Object
    axis: str | None = None


@dataclasses.dataclass(frozen=True)
class AlongCurve:
    """A curve travelled at the object's fraction of its own path: ``C(s)`` or ``U(s)``."""

    source: PathSource


@dataclasses.dataclass(frozen=True)
class OnSurface:
    """Up is the normal of a surface under the object at each frame (``--up surface:NAME``).

    Attributes
    ----------
    obj : bpy.types.Object
        The mesh or NURBS surface object.
    surface : Surface
        It, read as evaluated and prepared (:mod:`..scene.surfaces`).
    """

    obj: bpy.types.Object
    surface: Surface


#: What an orientation input (look-at target, up reference) is made of.
Input = Fixed | FromObject | AlongCurve | OnSurface


@dataclasses.dataclass(frozen=True)
class Place:
    """An object's place among the objects of its request (a formation).

    Attributes
    ----------
    rank : int
        0 for the lead, ``k`` for the ``k``-th follower, in natural name order.
    count : int
        How many objects the request bakes.
    lead : str
        The lead's name.
    """

    rank: int = 0
    count: int = 1
    lead: str = ""


@dataclasses.dataclass(frozen=True)
class ObjectPlan:
    """Everything decided about one object before its motion is sampled.

    Attributes
    ----------
    target : Target
        The object, its options (for the record only) and its report.
    source : PathSource
        The path followed.  Shared by the plans that follow the same path.
    path_obj : bpy.types.Object or None
        The curve followed; ``None`` for points or a fit (the write makes a curve).
    spec : MotionSpec
        The core's spec: frame range, timing, orientation, axes, frame rate.
    look_at : Fixed, FromObject, AlongCurve or None
        The centre of interest of a look-at orientation; ``None`` otherwise.
    up : Fixed, FromObject, AlongCurve or None
        The up reference; ``None`` is world +Z.
    quaternion : bool
        Write rotation as quaternions (else Euler angles in the object's order).
    interpolation : {"BEZIER", "LINEAR"}
        Blender's interpolation of the keys written.
    step : int
        A key every ``step`` frames (and on the last).
    key_tolerance : float or None
        Write the fewest keys within this distance of the exact motion (scene units);
        ``None``: a key per frame (or per ``step``).
    angle_tolerance : float
        With ``key_tolerance``: the angle the keys' rotation stays within, degrees.
    replace : bool
        Replace the user's keys in the baked channels and range.
    adopted : str or None
        The Follow Path constraint the bake adopted, which the write mutes.
    join : {"keep", "blend"}
        How the bake meets a segment of the object that ends on the frame before it.
    blend_frames : int
        Frames blended with ``join="blend"``.
    place : Place
        Its place in the formation of its request.
    frames : (int, int)
        The request's frame range (before a formation shifts a follower's).
    show_motion : int or None
        Show Motion with the axes every this many frames; ``None``: not shown.
    bone : BonePlan or None
        The pose bone baked (``obj`` is its armature); ``None`` for the object itself.
    """

    target: Target
    source: PathSource
    path_obj: bpy.types.Object | None
    spec: MotionSpec
    look_at: Input | None
    up: Input | None
    quaternion: bool
    interpolation: str
    step: int
    replace: bool
    adopted: str | None = None
    key_tolerance: float | None = None
    angle_tolerance: float = 0.05
    join: str = "keep"
    blend_frames: int = 12
    place: Place = Place()
    frames: tuple[int, int] = (0, 0)
    show_motion: int | None = None
    bone: BonePlan | None = None

    @property
    def obj(self) -> bpy.types.Object:
        return self.target.obj

    @property
    def key(self) -> tuple[bpy.types.Object, str]:
        """The object, or the object and the bone, that the plan moves (see :attr:`.Target.key`)."""
        return self.target.key

    @property
    def label(self) -> str:
        """``'Rig'`` or ``bone 'Hand' of 'Rig'``, for messages."""
        return f"bone {self.target.bone!r} of {self.obj.name!r}" if self.bone is not None else repr(self.obj.name)

    @property
    def report(self) -> ObjectReport:
        return self.target.report

    @property
    def look_at_object(self) -> bpy.types.Object | None:
        """The object looked at, when the centre of interest is one (not a curve travelled)."""
        return self.look_at.obj if isinstance(self.look_at, FromObject) else None

    @property
    def up_object(self) -> bpy.types.Object | None:
        """The object up is taken from, when it is one (its position or an axis)."""
        return self.up.obj if isinstance(self.up, FromObject) else None


class PathCache:
    """Paths read once per bake, by what they are read from; failures are kept too.

    Plans with the same key share one :class:`PathSource` (and so one sampled motion
    when the rest of their specs agree).
    """

    def __init__(self) -> None:
        self._sources: dict[Hashable, PathSource | PathglideError] = {}

    def get(self, key: Hashable, read: Callable[[], PathSource]) -> PathSource:
        """The path for ``key``, read now if it was not yet; raises what reading raised."""
        if key not in self._sources:
            try:
                self._sources[key] = read()
            except PathglideError as exc:
                self._sources[key] = exc
        source = self._sources[key]
        if isinstance(source, PathglideError):
            raise source
        return source


def natural_key(name: str) -> tuple[tuple[int, str, int], ...]:
    """Sort key of natural name order: ``Wagon.2`` before ``Wagon.10``."""
    return tuple((0, part.casefold(), 0) if i % 2 == 0 else (1, "", int(part))
                 for i, part in enumerate(re.split(r"(\d+)", name)))


def places(targets: Sequence[Target]) -> dict[int, Place]:
    """Each target's place in its request's formation, by ``id`` of the target."""
    groups: dict[int, list[Target]] = {}
    for target in targets:
        groups.setdefault(target.request, []).append(target)
    out: dict[int, Place] = {}
    for group in groups.values():
        ordered = sorted(group, key=lambda t: (natural_key(t.obj.name), t.obj.name))
        for rank, target in enumerate(ordered):
            # A segment baked again keeps the place it had in its formation.
            out[id(target)] = Place(*target.place) if target.place is not None else Place(
                rank, len(ordered), ordered[0].obj.name
            )
    return out


def plan_all(targets: Sequence[Target], scene: bpy.types.Scene) -> list[ObjectPlan]:
    """Plans for the targets that can be planned; the others' reports say why not."""
    paths = PathCache()
    plans = []
    where = places(targets)
    for target in targets:
        try:
            plans.append(plan_object(target, scene, paths, where.get(id(target), Place())))
        except PathglideError as exc:
            target.fail(str(exc))
    return plans


def plan_object(target: Target, scene: bpy.types.Scene, paths: PathCache, place: Place | None = None) -> ObjectPlan:
    """The plan of one object; its report gets the path, frames and planning messages.

    ``place`` is its place in a formation (the objects baked with it); alone by default.

    Raises
    ------
    PathglideError
        The object cannot be baked, or its options name something that cannot be used.
    """
    obj, opts, report = target.obj, target.options, target.report
    adopted = None
    if opts.adopt_follow_path:
        # The constraint's path, timing and axes become ordinary options, which the
        # rest of the plan (and the panel, after the bake) sees instead.
        adoption = adopt_follow_path(obj, opts, scene, _given_range(opts, scene) or (_start(opts, scene), scene.frame_end))
        target = dataclasses.replace(target, options=adoption.options)
        opts, adopted = adoption.options, adoption.constraint
        report.add_messages(adoption.messages)
    bone = plan_bone(obj, target.bone) if target.bone else None
    # A bone inherits the armature's constraints (they are sampled): they do not fight it.
    report.add_messages(check_object(obj, adopted, constraints=bone is None))
    source, path_obj = _path_source(target, scene, paths)
    report.path, report.spline = source.name, source.spline
    report.add_messages(source.messages)
    start, end = _frame_range(opts, scene, source, report)
    report.frame_start, report.frame_end = int(start), int(end)
    if source.fit is not None and source.duration is not None:
        report.fit_residual_max, report.fit_residual_rms = source.fit.max_residual, source.fit.rms
        if end > start:
            report.time_lapse = source.duration / ((end - start) / _fps(scene))
    spec = _formation(_motion_spec(obj, opts, scene, source, start, end), opts, source, place or Place(), report)
    report.frame_start, report.frame_end = spec.frame_start, spec.frame_end
    report.add_messages(baked_below(obj, bone.name if bone is not None else None, spec.frame_start, spec.frame_end))
    look_at = _look_at(obj, opts.look_at, spec.orientation.along) if spec.orientation.method == "look-at" else None
    up = _up(obj, opts.up_reference)
    report.add_messages(_still_curve_notes(look_at, up))
    return ObjectPlan(
        target=target,
        source=source,
        path_obj=path_obj,
        spec=spec,
        look_at=look_at,
        up=up,
        quaternion=opts.rotation == "quaternion",
        interpolation="LINEAR" if opts.interpolation == "linear" else "BEZIER",
        step=opts.step,
        key_tolerance=opts.key_tolerance,
        angle_tolerance=opts.angle_tolerance,
        replace=bool(opts.replace),
        adopted=adopted,
        join=opts.join,
        blend_frames=opts.blend_frames,
        place=place or Place(),
        frames=(int(start), int(end)),
        show_motion=opts.motion_marks if opts.show_motion else None,
        bone=bone,
    )


def _path_source(
    target: Target, scene: bpy.types.Scene, paths: PathCache
) -> tuple[PathSource, bpy.types.Object | None]:
    """The path to follow (a fit, points or a curve) and the curve object, if any."""
    obj, opts = target.obj, target.options
    if opts.fit_positions is not None or opts.fit_object is not None:
        key: tuple[object, ...] = ("<fit>", opts.fit_positions, opts.fit_object, opts.fit_control_points, opts.fit_order,
                                   opts.fit_gaps, opts.fit_keep_glitches)
        return paths.get(key, lambda: _fitted(obj, opts, scene)), None
    if opts.path_points is not None:
        key = ("<points>", opts.path_points, opts.family)
        return paths.get(key, lambda: points_path(np.array(opts.path_points), opts.family)), None
    if opts.path is None:
        raise InvalidParameterError(f"No path for {obj.name!r}: choose the curve to follow.", "path")
    path_obj = find_object(opts.path, "path")
    if path_obj == obj:
        raise InvalidParameterError(
            f"{obj.name!r} is the path itself; choose another object to move along it.", "object"
        )
    key = (path_obj.name, opts.spline, opts.join_splines, opts.family)
    return paths.get(key, lambda: read_path(path_obj, opts.spline, opts.join_splines, opts.family)), path_obj


def _fitted(obj: bpy.types.Object, opts: BakeOptions, scene: bpy.types.Scene) -> PathSource:
    """A path fitted to timed positions: given, or where another object is keyed."""
    if opts.fit_object is not None:
        source_obj = find_object(opts.fit_object, "fit_object")
        if source_obj == obj:
            raise InvalidParameterError(
                f"{obj.name!r} cannot be fitted to its own animation while it is baked; duplicate it first.",
                "fit_object",
            )
        # Keys are placed, not measured: one piece, nothing left out.
        return fitted_path(keyed_positions(scene, source_obj), opts.fit_control_points, opts.fit_order,
                           opts.fit_gaps, NO_CLEANING, f"the keyed motion of {source_obj.name!r}")
    return fitted_path(np.array(opts.fit_positions), opts.fit_control_points, opts.fit_order, opts.fit_gaps,
                       CleaningOptions(keep_glitches=opts.fit_keep_glitches))


def _frame_range(
    opts: BakeOptions, scene: bpy.types.Scene, source: PathSource, report: ObjectReport
) -> tuple[int, int]:
    """First and last frame: given, or from a duration, an arrival, a speed or a fit.

    A range worked out from a speed or a fit's recorded time is explained in ``report``.
    """
    fps = _fps(scene)
    start = _start(opts, scene)
    given = _given_range(opts, scene)
    if given is not None:
        if source.duration is not None:
            report.add_messages([_time_lapse(source.duration, given, fps)])
        return given
    if opts.speed is not None:
        return _range_at_speed(opts.speed, start, fps, source.arclength.length * opts.laps, report)
    if source.duration is not None:
        end = start + max(1, round(source.duration * fps))
        report.add_messages([Message.info(
            f"The recorded positions span {source.duration:.4g} s: frames {start}-{end} at {fps:g} fps."
        )])
        return start, end
    return start, scene.frame_end


def _start(opts: BakeOptions, scene: bpy.types.Scene) -> int:
    """The first frame: given, or the scene's."""
    return opts.start if opts.start is not None else scene.frame_start


def _given_range(opts: BakeOptions, scene: bpy.types.Scene) -> tuple[int, int] | None:
    """The frame range the options give (frames, or a start with a duration or an arrival), if any."""
    if opts.frames is not None:
        return opts.frames
    if opts.duration is not None:
        return _start(opts, scene), _start(opts, scene) + opts.duration
    if opts.arrive is not None:
        return _start(opts, scene), opts.arrive
    return None


def _formation(spec: MotionSpec, opts: BakeOptions, source: PathSource, place: Place, report: ObjectReport) -> MotionSpec:
    """The spec of one object of a formation: its start distance and its timing's shift.

    Follower ``k`` is ``k * spacing`` behind the lead at every frame (``offset - k *
    spacing`` along the path) and ``k * stagger`` frames later: the frame range is
    shifted, or with ``cycle`` the timing within the loop.
    """
    closed, length = source.path.cyclic, source.arclength.length
    for name, asked in (("laps", opts.laps != 1), ("cycle", opts.cycle)):
        if asked and not closed:
            raise InvalidParameterError(
                f"`{name}` needs a closed path, and {source.name!r} is open (its ends are apart, so the motion "
                "cannot go round again): close the curve (Toggle Cyclic) or drop it.",
                name,
            )
    if not closed and opts.offset > length:
        raise InvalidParameterError(
            f"`offset` ({opts.offset:g}) is longer than the open path {source.name!r} ({length:.6g}): the object "
            "would never be on it.",
            "offset",
        )
    together = opts.spacing > 0 or opts.stagger > 0
    if place.count == 1:
        if together:
            report.add_messages([Message.info(
                "`spacing` and `stagger` place objects baked together one behind another; with one object "
                "they change nothing."
            )])
        return dataclasses.replace(spec, offset=float(opts.offset))
    if not closed and opts.spacing * (place.count - 1) >= length:
        raise InvalidParameterError(
            f"`spacing` ({opts.spacing:g}) for {place.count} objects makes a formation "
            f"{opts.spacing * (place.count - 1):.6g} long, not shorter than the open path {source.name!r} "
            f"({length:.6g}): the last would never leave the start. Give a smaller spacing or a longer path.",
            "spacing",
        )
    k = place.rank
    behind, later = k * opts.spacing, k * opts.stagger
    changes: dict[str, object] = {"offset": float(opts.offset - behind)}
    if later and spec.cycle:
        changes["delay"] = float(later)
    elif later:
        if spec.frame_end + later > MAX_FRAME:
            raise InvalidParameterError(
                f"`stagger` ({opts.stagger}) starts {report.object!r} at frame {spec.frame_start + later}, and its "
                f"end ({spec.frame_end + later}) is beyond Blender's last frame ({MAX_FRAME}).",
                "stagger",
            )
        changes["frame_start"], changes["frame_end"] = spec.frame_start + later, spec.frame_end + later
    if closed and opts.spacing * (place.count - 1) >= length:
        report.add_messages([Message.info(
            f"The formation ({place.count} objects, {opts.spacing:g} apart) is longer than the closed path "
            f"({length:.6g}): it wraps round onto itself."
        )])
    if k and together:
        report.add_messages([Message.info(
            f"Follower {k} of {place.count - 1} behind {place.lead!r}: {behind:g} behind along the path, "
            f"{later} frame(s) later."
        )])
    return dataclasses.replace(spec, **changes)  # type: ignore[arg-type]


def _time_lapse(recorded: float, frames: tuple[int, int], fps: float) -> Message:
    """What a frame range does to a recording's time: the factor it plays faster by."""
    played = (frames[1] - frames[0]) / fps
    if played <= 0:
        return Message.info(f"The recorded {recorded:.4g} s are played in no time (frames {frames[0]}-{frames[1]}).")
    factor = recorded / played
    how = "a time-lapse" if factor > 1 else "slow motion" if factor < 1 else "real time"
    return Message.info(
        f"The recorded {recorded:.4g} s play in frames {frames[0]}-{frames[1]} ({played:.4g} s at {fps:g} fps): "
        f"{how}, {factor:.4g}x."
    )


def _range_at_speed(speed: float, start: int, fps: float, length: float, report: ObjectReport) -> tuple[int, int]:
    """Frames to travel ``length`` scene units at ``speed`` units per second."""
    seconds = length / speed
    frames = seconds * fps
    if not frames < MAX_FRAME:
        raise InvalidParameterError(
            f"At {speed:.3g} units per second the path ({length:.6g} units) would take more "
            f"than Blender's {MAX_FRAME} frames; give a higher `speed`.",
            "speed",
        )
    end = start + max(1, round(frames))
    report.add_messages([Message.info(
        f"At {speed:g} units per second the path ({length:.6g} units) takes "
        f"{seconds:.4g} s: frames {start}-{end} at {fps:g} fps."
    )])
    return start, end


def _fps(scene: bpy.types.Scene) -> float:
    """The scene's frame rate, frames per second."""
    return scene.render.fps / scene.render.fps_base


def _is_camera_like(obj: bpy.types.Object) -> bool:
    # Cameras and (spot, area, sun) lights point along their local -Z.
    return obj.type in {"CAMERA", "LIGHT"}


def _motion_spec(
    obj: bpy.types.Object, opts: BakeOptions, scene: bpy.types.Scene, source: PathSource, start: int, end: int
) -> MotionSpec:
    """The core spec; a fitted path's recorded timing replaces the options' timing."""
    keys = _orientation_keys(obj, opts.orientation_keys_object, scene)
    spec = opts.motion_spec(start, end, _is_camera_like(obj), _fps(scene), keys)
    if keys is not None and spec.orientation.by != "frame":
        raise InvalidParameterError(
            "Keys taken from an object are at frames; drop `by=distance` or give the keys as rows.", "orientation_keys_object"
        )
    if source.timing is not None:
        spec = dataclasses.replace(spec, timing=source.timing)
    return spec


def _orientation_keys(
    obj: bpy.types.Object, name: str | None, scene: bpy.types.Scene
) -> tuple[tuple[float, ...], ...] | None:
    """Rows (frame, w, x, y, z) where the object called ``name`` has rotation keys."""
    if name is None:
        return None
    keys_obj = find_object(name, "orientation_keys_object")
    if keys_obj == obj:
        raise InvalidParameterError(
            f"{obj.name!r} cannot take orientation keys from its own rotation, which the bake replaces; key "
            "another object (an empty) instead.",
            "orientation_keys_object",
        )
    return keyed_rotations(scene, keys_obj)


def _look_at(obj: bpy.types.Object, look_at: str | Point | None, along: bool) -> Input | None:
    """The centre of interest: a point, an object, or (``along``) a curve it travels.

    ``None`` when none is given: the core's look-at says what is missing.
    """
    if look_at is None:
        return None
    if not isinstance(look_at, str):
        return Fixed(look_at)
    target = find_object(look_at, "look_at")
    if target == obj:
        raise InvalidParameterError(f"{obj.name!r} cannot look at itself; choose another target.", "look_at")
    if along:
        return AlongCurve(_curve_source(target, "look_at", "the centre of interest travels"))
    return FromObject(target)


def _up(obj: bpy.types.Object, ref: UpReference | None) -> Input | None:
    """The up reference: a direction, a curve ``U(s)``, an object's position or axis, a surface's normal."""
    if ref is None:
        return None
    if ref.vector is not None:
        return Fixed(ref.vector)
    surface = surface_of_up(ref)
    if surface is not None:
        surface_obj = surface_object(surface, "up")
        if surface_obj == obj:
            raise InvalidParameterError(f"{obj.name!r} cannot ride on itself; choose another surface for `up`.", "up")
        try:
            return OnSurface(surface_obj, read_surface(surface_obj))
        except PathglideError as exc:
            raise InvalidParameterError(f"`up`: {surface_obj.name!r} is the surface up comes from, but {exc}",
                                        "up") from None
    up_obj = find_object(str(ref.object), "up")
    if up_obj == obj:
        raise InvalidParameterError(f"{obj.name!r} cannot be its own up reference; choose another object.", "up")
    if ref.axis is None and up_obj.type in ("CURVE", "CURVES"):
        return AlongCurve(_curve_source(up_obj, "up", "up points towards"))
    return FromObject(up_obj, ref.axis)


def _curve_source(obj: bpy.types.Object, parameter: str, role: str) -> PathSource:
    """A curve an orientation input travels (centre of interest, up function)."""
    try:
        return read_path(obj)
    except PathglideError as exc:
        raise InvalidParameterError(f"`{parameter}`: {obj.name!r} is the curve {role}, but {exc}", parameter) from None


def _still_curve_notes(*given: Input | None) -> list[Message]:
    """Warnings for curves travelled by an input (``C(s)``, ``U(s)``) that may move: they
    are read as they are now (only the path followed is followed at each frame)."""
    out = []
    for g in given:
        if isinstance(g, AlongCurve) and g.source.moves:
            out.append(Message.warning(
                f"The curve {g.source.name!r} that an orientation input travels is animated; it is read where it "
                f"is on the current frame ({current_scene().frame_current}), not followed as it moves (the path "
                "itself is)."
            ))
    return out
