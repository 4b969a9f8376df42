"""Bake options: one request as every front end states it.

The panel, the command line, a TOML shot file, a preset and the Python API each
convert their own input into :class:`BakeOptions` in one place; the Blender layer
resolves the names in it to objects and, per object, to a core
:class:`~.motion.MotionSpec`.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from typing import Any

from ..errors import InvalidParameterError, SpecError
from ..motion.sampling import MAX_FRAME, MotionSpec
from ..orientation import PLACEHOLDER_KEYS, Orientation
from ..orientation.up import UpReference, parse_up
from ..paths.families import family_from_text
from ..registry import did_you_mean, parse_choice
from ..rotations.frames import AXES, parse_axis
from ..rotations.matrices import matrix_from_euler, quaternion_from_matrix
from ..timing import DistanceFunction, KeyedTiming, VelocitySketch, timing_from_text

#: ``AUTO`` picks -Z forward / +Y up for cameras and lights, +Y / +Z for other objects.
AXIS_CHOICES = ("AUTO",) + tuple(AXES)
ROTATION_FORMATS = ("quaternion", "euler")
INTERPOLATIONS = ("bezier", "linear")

Point = tuple[float, float, float]


@dataclasses.dataclass(frozen=True)
class BakeOptions:
    """Settings of one bake, shared by every object it names.

    Attributes
    ----------
    path : str or None
        Name of the curve object to follow.
    spline : int or None
        Index of the spline to follow in a curve with several; ``None`` takes the
        first and says so when there are more.
    frames : (int, int) or None
        First and last frame, inclusive; ``None`` uses the scene's frame range.
    timing : str
        Distance-time function, ``NAME[:key=value,...]`` (see :mod:`.timing`).
    orientation : str or None
        ``NAME[:key=value,...]``, a method of :mod:`.orientation` (``"tangent"``,
        ``"rmf:bank=1"``, ``"look-ahead:ahead=5,points=4"`` ...); ``None`` means
        look-at when ``look_at`` is given and tangent otherwise.
    look_at : str, (float, float, float) or None
        Centre of interest of the look-at orientation: an object name or a
        world-space point (a curve travelled with ``look-at:along=true``).
    up : str, (float, float, float) or None
        Up reference (see :mod:`.up`): an axis (``"+Z"``), a vector, an object
        (``U(s)`` is its position, or a curve's point), or an object's axis
        (``"Empty:+Z"``).  ``None`` is world +Z.
    forward_axis, up_axis : str
        Local axes sent forward and up (``"+Y"``, ``"-Z"``...) or ``"AUTO"``.
    roll_keys : tuple of (x, degrees) or None
        A roll function on top of the orientation, at normalised time (or distance,
        ``roll_by=distance`` in the orientation text).
    orientation_keys : tuple of (at, w, x, y, z) or (at, rx, ry, rz) or None
        Keys of the ``keys`` orientation: at a frame (or a distance) a world rotation
        as a quaternion, or as XYZ Euler angles in degrees.
    orientation_keys_object : str or None
        The ``keys`` orientation takes its keys from this object instead: its world
        rotation at each frame where its rotation is keyed.
    rotation : {"quaternion", "euler"}
        Rotation channels written; Euler angles are kept continuous.
    interpolation : {"bezier", "linear"}
        Interpolation of the baked keys between frames: Bézier with automatic
        handles (smooth sub-frames, as Blender's own Bake Action) or straight lines.
    replace : bool
        Replace keys the user made in the baked channels and range (otherwise the
        bake refuses and says which keys are in the way).
    join_splines : bool
        Follow all the splines of the path one after another (gaps are bridged by a
        straight segment and reported).
    family : str or None
        ``NAME[:key=value,...]``: the interpolation family that turns points (a mesh
        path's vertices, ``path_points``) into a path; ``None`` is ``linear`` for
        meshes and centripetal ``catmull-rom`` for points.
    path_points : tuple of (x, y, z) or None
        World-space points to pass through, instead of a path object.
    timing_keys : tuple of (t, s[, v[, a]]) or None
        Keys of a smooth distance-time curve (normalised); replaces ``timing``.
    velocity_keys : tuple of (t, v) or None
        A velocity sketch, scaled to cover the path exactly; replaces ``timing``.
    start : int or None
        First frame when ``frames`` is not given (default: the scene's start).
    duration : int or None
        Length of the bake in frames (the end is ``start + duration``).
    arrive : int or None
        The frame the object arrives at the end of its timing (the end frame).
    speed : float or None
        Average speed in scene units per second; the end frame follows from the path
        length and the scene's frame rate.
    fit_positions : tuple of (t, x, y, z) or None
        Timed positions (seconds) to fit a path and its timing to, instead of a path.
    fit_object : str or None
        Fit to an animated object instead: its world positions at its location keys.
    fit_control_points, fit_order : int
        Size and order of the fitted B-spline (0 control points: chosen from the data).
    """

    path: str | None = None
    spline: int | None = None
    frames: tuple[int, int] | None = None
    timing: str = "sine"
    orientation: str | None = None
    look_at: str | Point | None = None
    up: str | Point | None = None
    forward_axis: str = "AUTO"
    up_axis: str = "AUTO"
    roll_keys: tuple[tuple[float, ...], ...] | None = None
    orientation_keys: tuple[tuple[float, ...], ...] | None = None
    orientation_keys_object: str | None = None
    rotation: str = "quaternion"
    interpolation: str = "bezier"
    replace: bool = False
    join_splines: bool = False
    family: str | None = None
    path_points: tuple[Point, ...] | None = None
    timing_keys: tuple[tuple[float, ...], ...] | None = None
    velocity_keys: tuple[tuple[float, ...], ...] | None = None
    start: int | None = None
    duration: int | None = None
    arrive: int | None = None
    speed: float | None = None
    fit_positions: tuple[tuple[float, ...], ...] | None = None
    fit_object: str | None = None
    fit_control_points: int = 0
    fit_order: int = 4

    def __post_init__(self) -> None:
        if self.path is not None and (not isinstance(self.path, str) or not self.path):
            raise InvalidParameterError(f"`path` must be an object name, got {self.path!r}.", "path")
        if self.spline is not None and (
            isinstance(self.spline, bool) or not isinstance(self.spline, int) or self.spline < 0
        ):
            raise InvalidParameterError(f"`spline` must be a spline index (0, 1, ...), got {self.spline!r}.", "spline")
        if self.frames is not None:
            fr = self.frames
            if (
                not isinstance(fr, tuple)
                or len(fr) != 2
                or any(isinstance(f, bool) or not isinstance(f, int) for f in fr)
            ):
                raise InvalidParameterError(f"`frames` must be two whole frame numbers, got {fr!r}.", "frames")
            if fr[1] <= fr[0]:
                raise InvalidParameterError(
                    f"The end frame ({fr[1]}) must be after the start frame ({fr[0]}).", "frames"
                )
            if max(abs(fr[0]), abs(fr[1])) > MAX_FRAME:
                raise InvalidParameterError(
                    f"`frames` {fr} is outside Blender's frame range (-{MAX_FRAME} to {MAX_FRAME}).", "frames"
                )
        self._check_units()
        self._check_fit()
        if self.timing_keys is not None and self.velocity_keys is not None:
            raise InvalidParameterError("Give timing keys or velocity keys, not both.", "velocity_keys")
        self.timing_function()  # validates the timing text or keys
        self._check_orientation()
        if self.rotation not in ROTATION_FORMATS:
            raise InvalidParameterError(
                f"`rotation` must be one of {', '.join(ROTATION_FORMATS)}, got {self.rotation!r}.", "rotation"
            )
        if self.interpolation not in INTERPOLATIONS:
            raise InvalidParameterError(
                f"`interpolation` must be one of {', '.join(INTERPOLATIONS)}, got {self.interpolation!r}.",
                "interpolation",
            )
        if not isinstance(self.replace, bool):
            raise InvalidParameterError(f"`replace` must be true or false, got {self.replace!r}.", "replace")
        if not isinstance(self.join_splines, bool):
            raise InvalidParameterError(f"`join_splines` must be true or false, got {self.join_splines!r}.", "join_splines")
        if self.join_splines and self.spline is not None:
            raise InvalidParameterError("Choose one spline (`spline`) or join them all (`join_splines`), not both.", "spline")
        if self.family is not None:
            family_from_text(self.family)
        if self.path_points is not None:
            pts = self.path_points
            if (
                not isinstance(pts, tuple)
                or len(pts) < 2
                or not all(
                    isinstance(p, tuple) and len(p) == 3 and all(isinstance(c, (int, float)) and math.isfinite(c) for c in p)
                    for p in pts
                )
            ):
                raise InvalidParameterError(
                    "`path_points` must be at least two finite points (x, y, z).", "path_points"
                )
            if self.path is not None:
                raise InvalidParameterError("Give a path object (`path`) or points (`path_points`), not both.", "path_points")

    def _check_orientation(self) -> None:
        if self.orientation is not None and not isinstance(self.orientation, str):
            raise InvalidParameterError(f"`orientation` must be text, got {self.orientation!r}.", "orientation")
        method = self.orientation_method
        if self.look_at is not None:
            if isinstance(self.look_at, str):
                if not self.look_at:
                    raise InvalidParameterError("`look_at` must name an object or give a point.", "look_at")
            elif not (
                isinstance(self.look_at, tuple)
                and len(self.look_at) == 3
                and all(isinstance(c, (int, float)) and not isinstance(c, bool) and math.isfinite(c) for c in self.look_at)
            ):
                raise InvalidParameterError(
                    f"`look_at` must be an object name or a point (x, y, z), got {self.look_at!r}.", "look_at"
                )
        if method == "look-at" and self.look_at is None:
            raise InvalidParameterError("Orientation 'look-at' needs a target (a centre of interest): set `look_at`.", "look_at")
        if method != "look-at" and self.look_at is not None:
            raise InvalidParameterError(
                f"`look_at` is only used by the 'look-at' orientation, but orientation is {method!r}.", "look_at"
            )
        if self.up is not None:
            parse_up(self.up)
            if method == "frenet":
                raise InvalidParameterError(
                    "The Frenet frame takes its up from the curve (v = -N); `up` applies to the other orientations.",
                    "up",
                )
        if self.orientation_keys_object is not None:
            if not isinstance(self.orientation_keys_object, str) or not self.orientation_keys_object:
                raise InvalidParameterError(
                    f"`orientation_keys_object` must be an object name, got {self.orientation_keys_object!r}.",
                    "orientation_keys_object",
                )
            if self.orientation_keys is not None:
                raise InvalidParameterError(
                    "Give orientation keys or an object to take them from, not both.", "orientation_keys_object"
                )
        if (self.orientation_keys is not None or self.orientation_keys_object is not None) and method != "keys":
            raise InvalidParameterError(
                f"Orientation keys are used by the 'keys' orientation, but orientation is {method!r}.", "orientation_keys"
            )
        stand_in = PLACEHOLDER_KEYS if self.orientation_keys_object is not None else None
        spec = self.orientation_spec(stand_in)
        if spec.along and not isinstance(self.look_at, str):
            raise InvalidParameterError(
                "`along=true` makes the centre of interest travel a curve: `look_at` must name a curve object.", "look_at"
            )
        for name in ("forward_axis", "up_axis"):
            value = getattr(self, name)
            if not isinstance(value, str):
                raise InvalidParameterError(f"`{name}` must be an axis name such as '+Y', got {value!r}.", name)
            if value.strip().upper() == "AUTO":
                object.__setattr__(self, name, "AUTO")
            else:
                # One spelling everywhere ("y", " +Y " -> "+Y"): the panel and records use it.
                index, sign = parse_axis(value, name)
                object.__setattr__(self, name, ("+" if sign > 0 else "-") + "XYZ"[index])
        if (
            self.forward_axis != "AUTO"
            and self.up_axis != "AUTO"
            and parse_axis(self.forward_axis, "forward_axis")[0] == parse_axis(self.up_axis, "up_axis")[0]
        ):
            raise InvalidParameterError(
                f"`forward_axis` ({self.forward_axis}) and `up_axis` ({self.up_axis}) must be different axes.", "up_axis"
            )

    def _check_units(self) -> None:
        for name in ("start", "duration", "arrive"):
            value = getattr(self, name)
            if value is not None and (isinstance(value, bool) or not isinstance(value, int)):
                raise InvalidParameterError(f"`{name}` must be a whole number of frames, got {value!r}.", name)
            if value is not None and abs(value) > MAX_FRAME:
                raise InvalidParameterError(f"`{name}` ({value}) is outside Blender's frame range.", name)
        if self.duration is not None and self.duration < 1:
            raise InvalidParameterError(f"`duration` must be at least 1 frame, got {self.duration}.", "duration")
        if self.speed is not None and not (
            isinstance(self.speed, (int, float)) and not isinstance(self.speed, bool) and math.isfinite(self.speed) and self.speed > 0
        ):
            raise InvalidParameterError(f"`speed` must be a positive number of units per second, got {self.speed!r}.", "speed")
        ends = [n for n in ("duration", "arrive", "speed") if getattr(self, n) is not None]
        if len(ends) > 1:
            raise InvalidParameterError(f"Give one of `duration`, `arrive` and `speed`, not {' and '.join(ends)}.", ends[1])
        if self.frames is not None and (ends or self.start is not None):
            clash = ends[0] if ends else "start"
            raise InvalidParameterError(f"`frames` gives the whole range; drop `{clash}` or `frames`.", clash)
        if self.arrive is not None and self.start is not None and self.arrive <= self.start:
            raise InvalidParameterError(
                f"The arrival frame ({self.arrive}) must be after the start frame ({self.start}).", "arrive"
            )

    def _check_fit(self) -> None:
        for name, low in (("fit_control_points", 0), ("fit_order", 2)):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int) or value < low:
                raise InvalidParameterError(f"`{name}` must be a whole number of at least {low}, got {value!r}.", name)
        if self.fit_object is not None:
            if not isinstance(self.fit_object, str) or not self.fit_object:
                raise InvalidParameterError(f"`fit_object` must be an object name, got {self.fit_object!r}.", "fit_object")
            if self.fit_positions is not None:
                raise InvalidParameterError("Fit to positions or to an object, not both.", "fit_object")
            if self.path is not None or self.path_points is not None:
                raise InvalidParameterError("A fit makes its own path: drop `path` or `fit_object`.", "fit_object")
        if self.fit_positions is None:
            return
        rows = self.fit_positions
        if not isinstance(rows, tuple) or not all(isinstance(r, tuple) and len(r) == 4 for r in rows):
            raise InvalidParameterError("`fit_positions` must be rows of (t, x, y, z).", "fit_positions")
        if self.path is not None or self.path_points is not None:
            raise InvalidParameterError("A fit makes its own path: drop `path` or `fit_positions`.", "fit_positions")

    # ------------------------------------------------------------------ derived
    @property
    def resolved_orientation(self) -> str:
        """The orientation text, with ``None`` resolved from ``look_at``."""
        if self.orientation is not None:
            return self.orientation
        return "look-at" if self.look_at is not None else "tangent"

    @property
    def orientation_method(self) -> str:
        """The orientation's method name (``"rmf"`` for ``"rmf:bank=1"``)."""
        return parse_choice(self.resolved_orientation, "orientation")[0]

    @property
    def up_reference(self) -> UpReference | None:
        """The parsed ``up``, or ``None`` for world +Z."""
        return None if self.up is None else parse_up(self.up)

    def orientation_key_rows(self) -> tuple[tuple[float, ...], ...] | None:
        """``orientation_keys`` as rows (at, w, x, y, z); Euler rows converted."""
        if self.orientation_keys is None:
            return None
        rows = _float_rows(self.orientation_keys, "orientation_keys")
        out = []
        for i, row in enumerate(rows):
            if len(row) == 5:
                out.append(row)
            elif len(row) == 4:
                q = quaternion_from_matrix(matrix_from_euler([math.radians(c) for c in row[1:]], "XYZ"))
                out.append((row[0], *(float(c) for c in q)))
            else:
                raise InvalidParameterError(
                    f"Orientation key {i} must be (at, w, x, y, z) or (at, rx, ry, rz) in degrees, got {len(row)} numbers.",
                    "orientation_keys",
                )
        if not out:
            raise InvalidParameterError("`orientation_keys` is empty.", "orientation_keys")
        return tuple(out)

    def orientation_spec(self, keys: tuple[tuple[float, ...], ...] | None = None) -> Orientation:
        """The core :class:`~.orientation.Orientation`, with roll keys and orientation keys.

        Parameters
        ----------
        keys : rows (at, w, x, y, z), optional
            Keys read from ``orientation_keys_object`` by the caller.
        """
        extra: dict[str, Any] = {}
        if self.roll_keys is not None:
            extra["roll_keys"] = _float_rows(self.roll_keys, "roll_keys")
        rows = keys if keys is not None else self.orientation_key_rows()
        if rows is not None:
            extra["keys"] = rows
        return Orientation.from_text(self.resolved_orientation, **extra)

    def timing_function(self) -> DistanceFunction:
        """The distance-time function: keys or a sketch when given, else :attr:`timing`.

        A name that is not a function may be a factory timing preset
        (``"backs-up"``).
        """
        if self.timing_keys is not None:
            return KeyedTiming(_float_rows(self.timing_keys, "timing_keys"))
        if self.velocity_keys is not None:
            return VelocitySketch(_float_rows(self.velocity_keys, "velocity_keys"))
        try:
            return timing_from_text(self.timing)
        except InvalidParameterError as exc:
            from .presets import factory_timing

            preset = factory_timing(self.timing)
            if preset is None:
                raise exc from None
            return preset

    def axes_for(self, is_camera_like: bool) -> tuple[str, str]:
        """Forward and up axes with ``AUTO`` resolved for an object kind.

        Cameras and lights look along their local -Z with +Y up; other objects follow
        Blender's Follow Path defaults, forward +Y and up +Z.  An explicit axis is
        kept; an ``AUTO`` partner that would collide with it is moved to the next
        free axis.
        """
        default_f, default_u = ("-Z", "+Y") if is_camera_like else ("+Y", "+Z")
        fwd = default_f if self.forward_axis == "AUTO" else self.forward_axis
        up = default_u if self.up_axis == "AUTO" else self.up_axis
        if parse_axis(fwd, "forward_axis")[0] == parse_axis(up, "up_axis")[0]:
            if self.up_axis == "AUTO":
                up = next(a for a in ("+Z", "+Y", "+X") if a[1] != fwd[1])
            else:
                fwd = next(a for a in ("+Y", "-Z", "+X") if a[1] != up[1])
        return fwd, up

    def motion_spec(
        self,
        frame_start: int,
        frame_end: int,
        is_camera_like: bool,
        fps: float = 24.0,
        keys: tuple[tuple[float, ...], ...] | None = None,
    ) -> MotionSpec:
        """The core spec for one object, with the frame range and rate decided by the caller.

        ``keys`` are orientation keys read from ``orientation_keys_object``.
        """
        fwd, up = self.axes_for(is_camera_like)
        return MotionSpec(
            frame_start=int(frame_start),
            frame_end=int(frame_end),
            timing=self.timing_function(),
            orientation=self.orientation_spec(keys),
            forward_axis=fwd,
            up_axis=up,
            fps=float(fps),
        )

    def replaced(self, **changes: Any) -> BakeOptions:
        """A copy with some fields changed (validated again)."""
        return dataclasses.replace(self, **changes)

    # ------------------------------------------------------------------ mappings
    @classmethod
    def field_names(cls) -> tuple[str, ...]:
        return tuple(f.name for f in dataclasses.fields(cls))

    @classmethod
    def from_mapping(cls, data: Mapping[str, Any], where: str, base: BakeOptions | None = None) -> BakeOptions:
        """Options from a TOML table (a shot file entry or a preset).

        Parameters
        ----------
        data : mapping
            Keys are field names; ``frames`` is a list of two integers and a
            ``look_at`` point a list of three numbers.
        where : str
            Where the table came from (``"shot.toml, [[bake]] 2"``), for messages.
        base : BakeOptions, optional
            Values for keys the table does not give.

        Raises
        ------
        SpecError
            Unknown key (with the closest known key suggested), wrong type, or an
            invalid value; the message starts with ``where`` and names the key.
        """
        names = cls.field_names()
        values: dict[str, Any] = {}
        for key, value in data.items():
            if key not in names:
                raise SpecError(f"{where}: unknown key {key!r}{did_you_mean(key, names, 'known keys')}.", key)
            if key == "frames" and isinstance(value, list):
                value = tuple(value)
            if key in ("look_at", "up") and isinstance(value, list):
                value = tuple(float(v) if isinstance(v, (int, float)) and not isinstance(v, bool) else v for v in value)
            if key in ("path_points", "timing_keys", "velocity_keys", "roll_keys", "orientation_keys") and isinstance(value, list):
                value = tuple(
                    tuple(float(c) if isinstance(c, (int, float)) and not isinstance(c, bool) else c for c in p)
                    if isinstance(p, list) else p
                    for p in value
                )
            values[key] = value
        try:
            return dataclasses.replace(base, **values) if base is not None else cls(**values)
        except InvalidParameterError as exc:
            raise SpecError(f"{where}: {exc}", exc.parameter) from None

    @classmethod
    def check_partial(cls, data: Mapping[str, Any], where: str) -> None:
        """Validate a table that holds only some of the settings (defaults, a preset).

        Such a table may ask for the look-at orientation without naming the target,
        which the scene or a later table supplies; every value is still checked.

        Raises
        ------
        SpecError
            As :meth:`from_mapping`.
        """
        text = data.get("orientation")
        method = parse_choice(text, "orientation")[0] if isinstance(text, str) else None
        stand_in = None
        if method == "look-at" and "look_at" not in data:
            try:
                along = Orientation.from_text(str(text)).along
            except InvalidParameterError as exc:
                raise SpecError(f"{where}: {exc}", exc.parameter) from None
            stand_in = cls(orientation=text, look_at="target" if along else (0.0, 0.0, 0.0))
        elif method == "keys" and "orientation_keys" not in data and "orientation_keys_object" not in data:
            stand_in = cls(orientation=text, orientation_keys_object="keys")
        cls.from_mapping(data, where, base=stand_in)

    def to_mapping(self, keys: tuple[str, ...] | None = None) -> dict[str, Any]:
        """Fields as TOML-friendly values (tuples become lists, ``None`` is left out)."""
        out: dict[str, Any] = {}
        for name in keys or self.field_names():
            value = getattr(self, name)
            if value is None:
                continue
            if isinstance(value, tuple):
                value = [list(v) if isinstance(v, tuple) else v for v in value]
            out[name] = value
        return out


def _float_rows(rows: object, name: str) -> tuple[tuple[float, ...], ...]:
    """Rows of numbers as tuples of floats, or an error naming the option."""
    try:
        return tuple(tuple(float(x) for x in row) for row in rows)  # type: ignore[union-attr]
    except (TypeError, ValueError):
        raise InvalidParameterError(f"`{name}` must be rows of numbers, got {rows!r}.", name) from None
