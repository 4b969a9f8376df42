"""Bake options: one request as every front end states it, declared once.

Each field of :class:`BakeOptions` is an option of the schema (:mod:`.schema`): its
type, default, unit, help and its name in each front end are written here and nowhere
else.  The command line's flags, the shot files' and presets' keys, the Python API's
keywords and the panel's simple properties are made from these declarations.

Values inside are typed: ``timing`` is a :class:`~..timing.DistanceFunction`,
``orientation`` an :class:`~..orientation.Orientation`, ``family`` a
:class:`~..paths.families.Family`, ``up`` an :class:`~..orientation.up.UpReference`.
Text (``"sine-cruise:k1=0.2"``) is read only at the edges, by :func:`read_options`
(TOML tables, API keywords) and the command line (:meth:`.schema.Schema.from_cli`).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from ..errors import InvalidParameterError, PathglideError, SpecError
from ..motion.sampling import MotionSpec
from ..orientation import Orientation
from ..orientation.up import UpReference
from ..paths.families import Family
from ..registry import did_you_mean
from ..rotations.frames import parse_axis
from ..timing import DistanceFunction, SineEase
from ..tracks.track_fit import GAP_MODES
from .schema import Schema, option, schema_of
from .timing_presets import FACTORY_TIMINGS, TIMING_KEYS, VELOCITY_KEYS, effective_timing
from .values import (
    Axis,
    Choice,
    Frame,
    FrameRange,
    Name,
    NameOrPoint,
    Number,
    OrientationKeys,
    Points,
    Switch,
    Table,
    Track,
    Up,
    Whole,
    family_value,
    orientation_value,
    timing_value,
)

ROTATION_FORMATS = ("quaternion", "euler")
INTERPOLATIONS = ("bezier", "linear")
JOINS = ("keep", "blend")

Point = tuple[float, float, float]
Rows = tuple[tuple[float, ...], ...]


@dataclasses.dataclass(frozen=True)
class BakeOptions:
    """Settings of one bake, shared by every object it names (each field is an option)."""

    # ------------------------------------------------------------------ what to follow
    bone: str | None = option(
        None, Name("a pose bone's name"), "pose bone of the armature object to bake instead of the object itself: "
        "its own channels are keyed so that its world motion follows the path (parents and rest pose respected)",
        "path",
    )
    path: str | None = option(
        None, Name(), "curve object to follow (a Bézier, Poly or NURBS curve, a mesh edge chain, a Curves object)",
        "path", panel="path", label="Path", place="Pathglide",
    )
    spline: int | None = option(
        None, Whole(0, "a spline index (0, 1, ...)"),
        "which spline of a curve with several to follow (default: the first, and a note when there are more)",
        "path", panel="spline", label="Spline", place="Pathglide",
    )
    join_splines: bool = option(
        False, Switch(), "follow every spline of the path one after another (gaps are bridged and reported)",
        "path", panel="join_splines", label="Join Splines", place="Pathglide", generated=True,
    )
    family: Family | None = option(
        None, family_value(),
        "how points become a path (a mesh's vertices, path_points): linear, catmull-rom, kochanek-bartels, "
        "natural-cubic, bspline, parabolic, lagrange (default: linear for meshes, centripetal catmull-rom for points)",
        "path", panel="family", label="Through Vertices", place="Pathglide",
    )
    path_points: tuple[Point, ...] | None = option(
        None, Points(), "world-space points to pass through, instead of a path object", "path", flag=None,
    )
    fit_positions: Rows | None = option(
        None, Track(),
        "fit a path and its timing to a measured track instead of a path: a GPX file, or timed positions t,x,y,z "
        "(seconds, world space; a CSV file or rows); split at its gaps, its glitches left out",
        "path",
    )
    fit_object: str | None = option(
        None, Name(), "fit to an animated object's world positions at its location keys", "path",
    )
    fit_control_points: int = option(
        0, Whole(0), "control points of the fitted B-spline (0: chosen from the data)", "path",
    )
    fit_order: int = option(4, Whole(2), "B-spline order of the fit (4: cubic)", "path", metavar="K")
    fit_gaps: str = option(
        "bridge", Choice(GAP_MODES), "how a fit crosses the gaps of a track: bridge (keep moving, at a constant "
        "speed over the gap) or hold (wait where the recording stopped, then cross at the track's speed)", "path",
        panel="fit_gaps", label="Gaps", place="Pathglide › Fit", generated=True,
    )
    fit_keep_glitches: bool = option(
        False, Switch(), "keep the glitches a fit finds in a track (they are still reported)", "path",
        panel="fit_keep_glitches", label="Keep Glitches", place="Pathglide › Fit", generated=True,
    )
    adopt_follow_path: bool = option(
        False, Switch(), "take the path, timing, offset and axes from the object's Follow Path constraint, bake that "
        "motion exactly on the true curve and mute the constraint (Clear Bake unmutes it)", "path",
    )

    # ------------------------------------------------------------------ when
    frames: tuple[int, int] | None = option(
        None, FrameRange(), "first and last frame, inclusive (default: the scene's frame range)", "frames",
        panel="frame_start", label="Frame Range", place="Pathglide",
    )
    start: int | None = option(
        None, Frame(), "first frame, with duration, arrive or speed (default: the scene's start)", "frames",
    )
    duration: int | None = option(
        None, Frame(1), "time from the start frame to the end frame (the end is start + duration: 50 bakes 51 keys)",
        "frames", unit="frames", metavar="FRAMES",
    )
    arrive: int | None = option(None, Frame(), "the frame the object arrives at the end of its timing", "frames")
    speed: float | None = option(
        None, Number(True, "a positive number of units per second"),
        "average speed; the end frame follows from the path length and the frame rate", "frames",
        unit="scene units per second", metavar="UNITS/S",
    )

    # ------------------------------------------------------------------ timing
    timing: DistanceFunction = option(
        SineEase(), timing_value(FACTORY_TIMINGS.lookup),
        "distance-time function or timing preset: constant, sine, sine-cruise:k1=0.2,k2=0.8, parabolic, cubic, "
        "Blender's easings (quad-in-out, back-out:overshoot=2, ...), backs-up, ...",
        "timing", panel="timing", label="Function", place="Timing", preset="timing",
    )
    timing_keys: Rows | None = option(
        None, TIMING_KEYS, "timing keys t,s[,v[,a]] (normalised); replace the timing function", "timing",
        metavar="KEYS.csv", preset="timing",
    )
    velocity_keys: Rows | None = option(
        None, VELOCITY_KEYS, "a velocity sketch t,v, scaled to cover the path exactly; replaces the timing function",
        "timing", metavar="KEYS.csv", preset="timing",
    )

    # ------------------------------------------------------------------ formations and laps
    spacing: float = option(
        0.0, Number(minimum=0.0, what="0 (none) or a distance"),
        "objects baked together follow one another on the path, each this far (arc length) behind the previous one "
        "at every frame; objects in natural name order (Wagon.2 before Wagon.10), the first leads", "timing",
        unit="scene units", metavar="D", panel="spacing", label="Spacing", place="Timing › Formation and Laps", generated=True,
    )
    stagger: int = option(
        0, Whole(0), "objects baked together start one after another, each this many frames after the previous one "
        "(with cycle: that much later in the loop)", "timing", unit="frames", metavar="F", panel="stagger",
        label="Stagger", place="Timing › Formation and Laps", generated=True,
    )
    offset: float = option(
        0.0, Number(minimum=0.0, what="0 or a distance"),
        "start this far along the path (arc length); on an open path an object waits at the end once there",
        "timing", unit="scene units", metavar="S", panel="offset", label="Start Offset", place="Timing › Formation and Laps",
        generated=True,
    )
    laps: int = option(
        1, Whole(1), "times round a closed path in the frame range, continuous through the seam", "timing",
        metavar="N", panel="laps", label="Laps", place="Timing › Formation and Laps", generated=True,
    )
    cycle: bool = option(
        False, Switch(), "a seamless loop on a closed path: the frame after the last would be the first again",
        "timing", panel="cycle", label="Cycle", place="Timing › Formation and Laps", generated=True,
    )

    # ------------------------------------------------------------------ orientation
    orientation: Orientation | None = option(
        None, orientation_value(),
        "tangent, fixed-up, frenet, rmf, look-at, look-ahead or keys, with parameters roll, bank, bank_limit, "
        "bank_smooth, tilt, ahead, points, ... (see docs/orientation.md; default: look-at with look_at, else tangent)",
        "orientation", panel="orientation", label="Orientation", preset="motion",
    )
    look_at: str | Point | None = option(
        None, NameOrPoint(), "centre of interest: an object, a point, or a curve travelled (with along=true)",
        "orientation", panel="look_at_object", label="Target", place="Centre of Interest",
    )
    up: UpReference | None = option(
        None, Up(), "up reference: a world axis, a direction, an object (up towards it; a curve: U(s)), or an "
        "object's axis NAME:AXIS (default: world +Z)", "orientation", panel="up_kind", label="Up", place="Orientation",
    )
    forward_axis: str = option(
        "AUTO", Axis(), "local axis sent forward: +X ... -Z, or AUTO (-Z for cameras and lights, else +Y)",
        "orientation", panel="forward_axis", label="Forward", place="Orientation", preset="motion",
    )
    up_axis: str = option(
        "AUTO", Axis(), "local axis sent up: +X ... -Z, or AUTO (+Y for cameras and lights, else +Z)",
        "orientation", panel="up_axis", label="Up Axis", place="Orientation", preset="motion",
    )
    roll_keys: Rows | None = option(
        None, Table(("x", "degrees"), 2), "roll keys x,degrees on top of the orientation (x: normalised time, or "
        "distance with roll_by=distance)", "orientation", metavar="KEYS.csv", preset="motion",
    )
    orientation_keys: Rows | None = option(
        None, OrientationKeys(), "keys of the keys orientation: at,w,x,y,z or at,rx,ry,rz (XYZ Euler, degrees), at "
        "frames (or distances with by=distance)", "orientation", metavar="KEYS.csv",
    )
    turn_warning: float = option(
        360.0, Number(minimum=0.0, what="0 (never) or more degrees per second"),
        "warn where the object turns faster than this (a snap at a corner, a spin at a fit's end); 0: never",
        "orientation", unit="degrees per second", metavar="DEG/S", panel="turn_warning", label="Warn Turns Above",
        place="Bake", generated=True,
    )
    orientation_keys_object: str | None = option(
        None, Name(), "take the keys orientation's keys from this object's keyed rotation", "orientation",
        flag="--orientation-keys-from", panel="keys_object", label="Keys From", place="Orientation",
    )

    # ------------------------------------------------------------------ the keys written
    rotation: str = option(
        "quaternion", Choice(ROTATION_FORMATS), "rotation channels written (Euler angles are kept continuous)",
        "keys", panel="rotation", label="Rotation", place="Bake", generated=True, preset="motion",
    )
    interpolation: str = option(
        "bezier", Choice(INTERPOLATIONS),
        "interpolation of the keys between frames: bezier (automatic handles, as Bake Action) or linear",
        "keys", panel="interpolation", label="Interpolation", place="Bake", generated=True, preset="motion",
    )
    step: int = option(
        1, Whole(1), "write a key every N frames (and on the last frame); the report gives the largest "
        "error of the motion between keys", "keys", unit="frames", metavar="N", panel="step", label="Key Every", place="Bake",
        generated=True,
    )
    key_tolerance: float | None = option(
        None, Number(True, "a positive distance"), "instead of a key per frame, the fewest Bézier keys (handles "
        "fitted, keys between frames allowed) whose curves stay within this distance of the exact motion at every "
        "frame, half frame and eighth of a frame; the report gives the keys and the errors achieved (default: a key "
        "per frame)", "keys", unit="scene units", metavar="D", panel="key_tolerance", label="Key Tolerance", place="Bake",
    )
    angle_tolerance: float = option(
        0.05, Number(True, "a positive angle below 90 degrees", minimum=0.0), "with key_tolerance: the keys' "
        "rotation stays within this angle of the exact one", "keys", unit="degrees", metavar="A",
        panel="angle_tolerance", label="Angle Tolerance", place="Bake",
    )
    replace: bool = option(
        False, Switch(), "overwrite keys you made on the baked channels within the frame range (otherwise the bake "
        "stops and says which keys are in the way)", "keys", panel="replace", label="Replace Keys", place="Bake", generated=True,
    )

    join: str = option(
        "keep", Choice(JOINS), "how this bake meets an earlier segment of the object that ends on the frame before "
        "it: keep (each exact on its own path; position and speed may jump) or blend (its first blend_frames frames "
        "blended so position and velocity are continuous at the join)", "keys", panel="join", label="Join",
        place="Bake", generated=True,
    )
    blend_frames: int = option(
        12, Whole(1), "frames of this bake blended into the segment before it (join=blend); it is exact on its own "
        "path from the frame after them", "keys", unit="frames", metavar="N", panel="blend_frames",
        label="Blend Frames", place="Bake", generated=True,
    )
    show_motion: bool = option(
        False, Switch(), "Show Motion: a helper object beside the bake (not rendered unless you enable it) with a "
        "marker at every baked frame coloured by the speed from it to the next (a legend gives the range), the "
        "object's axes every motion_marks frames and a camera's line to its centre of interest; it follows a "
        "re-bake and goes with Clear Bake", "display", panel="show_motion", label="Show Motion", place="Bake",
        generated=True,
    )
    motion_marks: int = option(
        10, Whole(1), "with show_motion: the object's axes (and a camera's line to its centre of interest) on the "
        "first frame and every N frames after", "display", unit="frames", metavar="N", panel="motion_marks",
        label="Axes Every", place="Bake", generated=True,
    )

    def __post_init__(self) -> None:
        OPTIONS.check_fields(self)
        self._check_adopt()
        self._check_path()
        self._check_frames()
        effective_timing(self.timing, self.timing_keys, self.velocity_keys)  # keys checked here
        self._check_orientation()
        self._check_keys()

    def _check_keys(self) -> None:
        if self.angle_tolerance >= 90:
            raise InvalidParameterError(
                f"`angle_tolerance` must be a positive angle below 90 degrees, got {self.angle_tolerance!r}.",
                "angle_tolerance",
            )
        if self.key_tolerance is None:
            return
        if self.step != 1:
            raise InvalidParameterError(
                "Give a key every `step` frames or keys within `key_tolerance`, not both.", "key_tolerance"
            )
        if self.interpolation != "bezier":
            raise InvalidParameterError(
                "`key_tolerance` writes Bézier keys with fitted handles: drop `interpolation` linear.", "key_tolerance"
            )
        if self.join == "blend":
            raise InvalidParameterError(
                "`join` blend changes the first frames after the keys are fitted; bake with `join` keep, or without "
                "`key_tolerance`.", "key_tolerance"
            )

    # ------------------------------------------------------------------ rules between options
    def _check_adopt(self) -> None:
        if not self.adopt_follow_path:
            return
        if self.bone is not None:
            raise InvalidParameterError(
                "`adopt_follow_path` reads the object's own Follow Path constraint; a bone (`bone`) cannot adopt it. "
                "Drop `bone`, or give the bone's path and timing instead.",
                "bone",
            )
        for name in ADOPTED_OPTIONS:
            if getattr(self, name) != OPTIONS.defaults[name]:
                raise InvalidParameterError(
                    f"`{name}` comes from the Follow Path constraint when it is adopted (`adopt_follow_path`); "
                    f"drop `{name}`, or bake without adopting.",
                    name,
                )

    def _check_path(self) -> None:
        if self.join_splines and self.spline is not None:
            raise InvalidParameterError("Choose one spline (`spline`) or join them all (`join_splines`), not both.", "spline")
        if self.path_points is not None and self.path is not None:
            raise InvalidParameterError("Give a path object (`path`) or points (`path_points`), not both.", "path_points")
        if self.fit_object is not None:
            if self.fit_positions is not None:
                raise InvalidParameterError("Fit to positions or to an object, not both.", "fit_object")
            if self.path is not None or self.path_points is not None:
                raise InvalidParameterError("A fit makes its own path: drop `path` or `fit_object`.", "fit_object")
        if self.fit_positions is not None and (self.path is not None or self.path_points is not None):
            raise InvalidParameterError("A fit makes its own path: drop `path` or `fit_positions`.", "fit_positions")

    def _check_frames(self) -> None:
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

    def _check_orientation(self) -> None:
        method = self.orientation_method
        if method == "look-at" and self.look_at is None:
            raise InvalidParameterError("Orientation 'look-at' needs a target (a centre of interest): set `look_at`.", "look_at")
        if method != "look-at" and self.look_at is not None:
            raise InvalidParameterError(
                f"`look_at` is only used by the 'look-at' orientation, but orientation is {method!r}.", "look_at"
            )
        if self.up is not None and method == "frenet":
            raise InvalidParameterError(
                "The Frenet frame takes its up from the curve (v = -N); `up` applies to the other orientations.", "up"
            )
        if self.orientation_keys_object is not None and self.orientation_keys is not None:
            raise InvalidParameterError(
                "Give orientation keys or an object to take them from, not both.", "orientation_keys_object"
            )
        keyed = self.orientation_keys is not None or self.orientation_keys_object is not None
        if keyed and method != "keys":
            raise InvalidParameterError(
                f"Orientation keys are used by the 'keys' orientation, but orientation is {method!r} (`orientation_keys`).",
                "orientation_keys"
            )
        if method == "keys" and not keyed:
            raise InvalidParameterError(
                "Orientation 'keys' needs orientation keys (`orientation_keys`, or an object whose rotation is keyed).",
                "orientation_keys",
            )
        spec = self.orientation_spec()  # roll keys and keys checked with the method
        if spec.along and not isinstance(self.look_at, str):
            raise InvalidParameterError(
                "`along=true` makes the centre of interest travel a curve: `look_at` must name a curve object.", "look_at"
            )
        if (
            self.forward_axis != "AUTO"
            and self.up_axis != "AUTO"
            and parse_axis(self.forward_axis, "forward_axis")[0] == parse_axis(self.up_axis, "up_axis")[0]
        ):
            raise InvalidParameterError(
                f"`forward_axis` ({self.forward_axis}) and `up_axis` ({self.up_axis}) must be different axes.", "up_axis"
            )

    # ------------------------------------------------------------------ derived
    @property
    def resolved_orientation(self) -> Orientation:
        """The orientation, with ``None`` resolved: look-at when ``look_at`` is given, else tangent."""
        if self.orientation is not None:
            return self.orientation
        return Orientation("look-at" if self.look_at is not None else "tangent")

    @property
    def orientation_method(self) -> str:
        """The orientation's method name (``"rmf"`` for ``"rmf:bank=1"``)."""
        return self.resolved_orientation.method

    @property
    def names_a_path(self) -> bool:
        """Whether the options say what to follow: a path, points, or positions to fit."""
        return self.adopt_follow_path or any(
            v is not None for v in (self.path, self.path_points, self.fit_positions, self.fit_object)
        )

    @property
    def up_reference(self) -> UpReference | None:
        """The up reference, or ``None`` for world +Z."""
        return self.up

    def orientation_spec(self, keys: Rows | None = None) -> Orientation:
        """The core :class:`~..orientation.Orientation` with the roll keys and orientation keys.

        Parameters
        ----------
        keys : rows (at, w, x, y, z), optional
            Keys read from ``orientation_keys_object`` by the caller.
        """
        extra: dict[str, Any] = {}
        if self.roll_keys is not None:
            extra["roll_keys"] = self.roll_keys
        rows = keys if keys is not None else self.orientation_keys
        if rows is not None:
            extra["keys"] = rows
        return dataclasses.replace(self.resolved_orientation, **extra) if extra else self.resolved_orientation

    def timing_function(self) -> DistanceFunction:
        """The distance-time function: keys or a sketch when given, else :attr:`timing`."""
        return effective_timing(self.timing, self.timing_keys, self.velocity_keys)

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
        keys: Rows | None = None,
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
            turn_warning=self.turn_warning,
            offset=float(self.offset),
            laps=int(self.laps),
            cycle=bool(self.cycle),
        )

    def replaced(self, **changes: Any) -> BakeOptions:
        """A copy with some fields changed (checked again); an unknown field is an error
        naming it (and the closest field)."""
        fields = {f.name for f in dataclasses.fields(self)}
        for name in changes:
            if name not in fields:
                raise InvalidParameterError(
                    f"BakeOptions has no option `{name}`{did_you_mean(name, sorted(fields), 'options')}.", name
                )
        return dataclasses.replace(self, **changes)

    # ------------------------------------------------------------------ mappings
    @classmethod
    def field_names(cls) -> tuple[str, ...]:
        return OPTIONS.names()

    @classmethod
    def from_mapping(
        cls, data: Mapping[str, Any], where: str, base: BakeOptions | None = None, base_dir: Path | None = None
    ) -> BakeOptions:
        """Options from a TOML table (a shot file entry or a preset), see :func:`read_options`."""
        return read_options(data, where, base=base, base_dir=base_dir)

    def to_mapping(self, keys: tuple[str, ...] | None = None) -> dict[str, Any]:
        """Fields as TOML-friendly values (typed values as their text, ``None`` left out)."""
        return OPTIONS.to_data(self, keys)


#: Options an adopted Follow Path constraint decides (`adopt_follow_path`): they must
#: be left at their defaults.  The frame range and the keys written are the bake's.
ADOPTED_OPTIONS = (
    "path", "path_points", "fit_positions", "fit_object", "spline", "join_splines", "family", "speed", "timing",
    "timing_keys", "velocity_keys", "spacing", "stagger", "offset", "laps", "cycle", "orientation", "look_at", "up",
    "forward_axis", "up_axis", "roll_keys", "orientation_keys", "orientation_keys_object",
)

#: The schema of bake options: every front end is built from it.
OPTIONS: Schema = schema_of(BakeOptions)


def read_options(
    data: Mapping[str, Any],
    where: str,
    base: BakeOptions | None = None,
    base_dir: Path | None = None,
    unknown: str = "key",
    error: type[PathglideError] = SpecError,
) -> BakeOptions:
    """Bake options from a mapping of TOML values or Python arguments (text read here).

    Parameters
    ----------
    data : mapping
        Option names to values.  ``frames`` may be a list of two integers, a point a
        list of three numbers, rows a CSV file name (relative to ``base_dir``).
    where : str
        Where the table came from (``"shot.toml, [[bake]] 2"``), for messages.
    base : BakeOptions, optional
        Values for keys the mapping does not give.

    Raises
    ------
    SpecError (or ``error``)
        An unknown key (the closest one suggested), a wrong type or an invalid value;
        the message starts with ``where`` and names the key.
    """
    return OPTIONS.build(OPTIONS.read(data, where, base_dir, unknown, error), where, base, error)


def check_partial(data: Mapping[str, Any], where: str, base_dir: Path | None = None) -> dict[str, Any]:
    """Check a table that holds only some settings (``[defaults]``, a preset): every value
    is read and checked, rules between options wait for the whole entry.  Returns the
    typed values.

    Raises
    ------
    SpecError
        As :func:`read_options`.
    """
    return OPTIONS.read(data, where, base_dir)
