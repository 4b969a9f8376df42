"""Smoothing options: what ``pathglide smooth``, ``pathglide.smooth`` and the panel ask for.

Each field of :class:`SmoothOptions` is an option of the schema (:mod:`.schema`); the
command line's flags and the Python API's keywords are made from it.
"""

from __future__ import annotations

import dataclasses

from ..errors import InvalidParameterError
from ..smoothing import SMOOTHING_METHODS, SmoothingOptions
from .schema import Schema, option, schema_of
from .values import Choice, FrameRange, Name, Named, Switch, Whole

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
    csv: str | None = option(
        None, Name("a file name"), "points x,y,z or t,x,y,z (world space) instead of an object", "source",
        metavar="POINTS.csv",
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
    curve: str = option("bezier", Choice(CURVE_KINDS), "spline kind of the new curve", "smoothing")
    name: str | None = option(
        None, Name("a non-empty text"), "name of the new curve (default: SOURCE.smoothed; SOURCE.smoothed_path for a motion)", "smoothing",
    )
    rebake: bool = option(
        False, Switch(), "also add a copy of the animated object that follows the smoothed motion", "smoothing",
    )

    def __post_init__(self) -> None:
        SMOOTH_OPTIONS.check_fields(self)
        if (self.source is None) == (self.csv is None):
            raise InvalidParameterError("Give either `source` (an object) or `csv` (a file of points).", "source")
        if self.name is not None and not self.name.strip():
            raise InvalidParameterError(f"`name` must be a non-empty text, got {self.name!r}.", "name")
        if self.csv is not None:
            given = [n for n in _OBJECT_ONLY if getattr(self, n) not in (None, False)]
            if given:
                names = ", ".join(f"`{n}`" for n in given)
                raise InvalidParameterError(f"{names} need `source`, not `csv`.", given[0])


#: The schema of smoothing options.
SMOOTH_OPTIONS: Schema = schema_of(SmoothOptions)
