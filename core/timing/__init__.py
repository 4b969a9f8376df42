"""Distance-time functions s(t): how far along the path an object is at each moment.

- :mod:`.lecture` -- the lecture's functions: ``constant``, ``sine``, ``sine-cruise``,
  ``cubic``, ``parabolic``;
- :mod:`.easing` -- Blender's Graph Editor easing family (``quad-in`` ... ``elastic-in-out``);
- :mod:`.keyed` -- keys ``(t, s[, v[, a]])`` and velocity sketches ``(t, v)``.

Named functions are made from text ``NAME[:key=value,...]`` by
:func:`timing_from_text`, e.g. ``"sine-cruise:k1=0.2,k2=0.8"``.
"""

from __future__ import annotations

import dataclasses
import math

from ..errors import InvalidParameterError
from ..registry import did_you_mean, parse_choice
from .base import DistanceFunction, as_time
from .easing import Easing, easing_names, make_easing
from .keyed import KeyedTiming, VelocitySketch, pchip_slopes
from .lecture import Constant, CubicEase, Parabolic, SineCruise, SineEase

#: The lecture's functions by name.
TIMINGS: dict[str, type[DistanceFunction]] = {
    cls.name: cls for cls in (Constant, SineEase, SineCruise, CubicEase, Parabolic)
}

__all__ = [
    "TIMINGS", "Constant", "CubicEase", "DistanceFunction", "Easing", "KeyedTiming", "Parabolic", "SineCruise",
    "SineEase", "VelocitySketch", "as_time", "make_timing", "pchip_slopes", "timing_from_text", "timing_names",
]


def timing_names() -> list[str]:
    """Every named function: the lecture's, then Blender's easings."""
    return list(TIMINGS) + easing_names()


def _number(name: str, key: str, raw: object) -> float:
    try:
        value = float(raw)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        raise InvalidParameterError(f"Timing parameter {key!r} must be a number, got {raw!r}.", f"timing.{key}") from None
    if not math.isfinite(value):
        raise InvalidParameterError(f"Timing parameter {key!r} must be finite, got {raw!r}.", f"timing.{key}")
    return value


def make_timing(name: str, **params: object) -> DistanceFunction:
    """Build a named distance-time function.

    Parameters
    ----------
    name : str
        One of :func:`timing_names`.
    **params
        The function's parameters (numbers).

    Raises
    ------
    InvalidParameterError
        Unknown name, unknown parameter, a value that is not a finite number, or
        values outside the function's domain (the message names the parameter).
    """
    values = {key: _number(name, key, raw) for key, raw in params.items()}
    if name in TIMINGS:
        cls = TIMINGS[name]
        fields = {f.name for f in dataclasses.fields(cls)}  # type: ignore[arg-type]
        for key in values:
            if key not in fields:
                allowed = ", ".join(sorted(fields)) or "none"
                raise InvalidParameterError(
                    f"Timing {name!r} has no parameter {key!r} (its parameters: {allowed}).", f"timing.{key}"
                )
        return cls(**values)
    if name in easing_names():
        return make_easing(name, **values)
    raise InvalidParameterError(
        f"Unknown timing {name!r}{did_you_mean(name, timing_names(), 'timings')}.", "timing"
    )


def timing_from_text(text: str) -> DistanceFunction:
    """Parse ``NAME[:key=value,...]``, e.g. ``"sine"`` or ``"back-out:overshoot=2"``."""
    name, params = parse_choice(text, "timing")
    return make_timing(name, **params)
