"""Smoothing options: what ``pathglide smooth``, ``pathglide.smooth`` and the panel ask for.

Each field of :class:`SmoothOptions` is an option of the schema (:mod:`.schema`); the
command line's flags and the Python API's keywords are made from it.
"""

from __future__ import annotations

import dataclasses

from ..errors import InvalidParameterError
from ..smoothing import SMOOTHING_METHODS, SmoothingOptions
from ..tracks.cleaning import CleaningOptions
from .schema import Schema, option, schema_of
from .values import Choice, FrameRange, GeoPoint, Name, Named, Number, Switch, Whole

CURVE_KINDS = ("bezier", "poly")

#: Options that read an object, so a CSV source cannot take them.
_OBJECT_ONLY = ("spline", "stroke", "animation", "frames", "rebake")


@dataclasses.dataclass(frozen=True)
class SmoothOptions:
    """What to smooth, how, and what to make of it (each field is an option)."""

    source: str | None = option(
        None, Name(), "object to smooth: a mesh (its edge chain), a curve or Curves object (one spline), a grease "
        "pencil (one stroke) or an animated object (its motion)", "source",
    )
    track: str | None = option(
        None, Name("a file name"), "a measured track instead of an object: a GPX file (tracks, routes, waypoints; "
        "in metres east, north and up of the first point) or a CSV of x,y,z or t,x,y,z (world space)", "source",
        metavar="TRACK.gpx|.csv",
    )
    csv: str | None = option(
        None, Name("a file name"), "a CSV of points x,y,z or t,x,y,z (the same as --track, kept for scripts)",
        "source", metavar="POINTS.csv",
    )
    origin: tuple[float, float, float] | None = option(
        None, GeoPoint(), "GPX: the world origin as latitude,longitude[,elevation] (default: the first point)",
        "source", metavar="LAT,LON[,ELE]",
    )
    spline: int | None = option(None, Whole(), "spline of a curve object (default: the first; negative counts from the last)", "source")
    stroke: int | None = option(None, Whole(), "stroke of a grease pencil's active layer (default: the last drawn)", "source")
    animation: bool | None = option(
        None, Switch(), "smooth the object's motion (its world position at every frame), not its points; the default "
        "for objects without points", "source",
    )
    frames: tuple[int, int] | None = option(
        None, FrameRange(), "frame range of the motion (default: the scene's)", "source",
    )
    method: SmoothingOptions = option(
        SmoothingOptions(), Named(SMOOTHING_METHODS.parse, SmoothingOptions, "gaussian:width=8", to_text=lambda o: o.to_text()),
        "average, cubic, box, tent, gaussian or bspline, with parameters passes, width (sample steps), ends (clamp, "
        "reflect, extrapolate; keep, extrapolate, follow for cubic), points, degree",
        "smoothing",
    )
    gap_time: float = option(
        10.0, Number(minimum=0.0, what="0 (off) or a multiple of the typical time step"),
        "a track: a time step longer than this many typical steps starts a new piece (a pause); 0: never",
        "smoothing",
    )
    gap_jump: float = option(
        20.0, Number(minimum=0.0, what="0 (off) or a multiple of the typical step"),
        "a track without times: a jump longer than this many typical steps starts a new piece; 0: never",
        "smoothing",
    )
    glitch_speed: float = option(
        8.0, Number(minimum=0.0, what="0 (off) or a multiple of the typical speed"),
        "a track: a point reached and left faster than this many times the typical speed is a glitch, left out; "
        "0: none looked for", "smoothing",
    )
    glitch_offset: float = option(
        6.0, Number(minimum=0.0, what="0 (off) or a multiple of the typical offset"),
        "a track: a point farther from the running median of its neighbours than this many times the typical such "
        "distance (and than three typical steps) is a glitch, left out; 0: none looked for", "smoothing",
    )
    keep_glitches: bool = option(False, Switch(), "keep a track's glitches (they are still reported)", "smoothing")
    join_pieces: bool = option(
        False, Switch(), "a track in pieces: one spline with straight, unsmoothed bridges over the gaps "
        "(default: one spline per piece)", "smoothing",
    )
    curve: str = option("bezier", Choice(CURVE_KINDS), "spline kind of the new curve", "smoothing")
    name: str | None = option(
        None, Name("a non-empty text"), "name of the new curve (default: SOURCE.smoothed; SOURCE.smoothed_path for a motion)", "smoothing",
    )
    rebake: bool = option(
        False, Switch(), "also add a copy of the animated object that follows the smoothed motion", "smoothing",
    )

    def __post_init__(self) -> None:
        SMOOTH_OPTIONS.check_fields(self)
        if self.track is not None and self.csv is not None:
            raise InvalidParameterError("`csv` is the same as `track`: give one.", "csv")
        if (self.source is None) == (self.track_file is None):
            raise InvalidParameterError("Give either `source` (an object) or `track` (a GPX or CSV file).", "source")
        _ = self.cleaning  # its thresholds are checked as it is made
        if self.origin is not None and not str(self.track_file or "").lower().endswith(".gpx"):
            raise InvalidParameterError("`origin` places a GPX track (latitude, longitude); give `track` a .gpx file.", "origin")
        if self.name is not None and not self.name.strip():
            raise InvalidParameterError(f"`name` must be a non-empty text, got {self.name!r}.", "name")
        if self.track_file is not None:
            given = [n for n in _OBJECT_ONLY if getattr(self, n) not in (None, False)]
            if given:
                names = ", ".join(f"`{n}`" for n in given)
                raise InvalidParameterError(f"{names} need `source`, not a track file.", given[0])

    @property
    def track_file(self) -> str | None:
        """The track file, given as ``track`` or as ``csv``."""
        return self.track if self.track is not None else self.csv

    @property
    def cleaning(self) -> CleaningOptions:
        """How a track is split at its gaps and cleared of its glitches."""
        return CleaningOptions(self.gap_time, self.gap_jump, self.glitch_speed, self.keep_glitches, self.glitch_offset)


#: The schema of smoothing options.
SMOOTH_OPTIONS: Schema = schema_of(SmoothOptions)
