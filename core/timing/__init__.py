"""Distance-time functions s(t): how far along the path an object is at each moment.

- :mod:`.lecture` -- the lecture's functions: ``constant``, ``sine``, ``sine-cruise``,
  ``cubic``, ``parabolic``;
- :mod:`.easing` -- Blender's Graph Editor easing family (``quad-in`` ... ``elastic-in-out``);
- :mod:`.keyed` -- keys ``(t, s[, v[, a]])`` and velocity sketches ``(t, v)``.

- :mod:`.names` -- the registry of named functions, :data:`TIMINGS`;
- :mod:`.plot` -- the s(t)/v(t) picture the panel shows.

Named functions are built by :func:`make_timing` (typed parameters) or, where text
arrives, :func:`timing_from_text` (``"sine-cruise:k1=0.2,k2=0.8"``).
"""

from __future__ import annotations

from .base import DistanceFunction, as_time
from .easing import Easing, easing_names
from .keyed import KeyedTiming, VelocitySketch, pchip_slopes
from .lecture import Constant, CubicEase, Parabolic, SineCruise, SineEase
from .names import TIMINGS, make_timing, timing_from_text, timing_names

__all__ = [
    "TIMINGS", "Constant", "CubicEase", "DistanceFunction", "Easing", "KeyedTiming", "Parabolic", "SineCruise",
    "SineEase", "VelocitySketch", "as_time", "easing_names", "make_timing", "pchip_slopes", "timing_from_text",
    "timing_names",
]
