"""Every named distance-time function, in one registry: the lecture's and Blender's easings.

``TIMINGS.build("sine-cruise", k1=0.2)`` makes one from typed parameters,
``TIMINGS.parse("sine-cruise:k1=0.2")`` from text (front ends only).  Keyed timing and
velocity sketches are made from rows, not names (:mod:`.keyed`).
"""

from __future__ import annotations

from collections.abc import Callable

from ..registry import Parameter, Registry
from .base import DistanceFunction
from .easing import KINDS, MODES, Easing
from .lecture import Constant, CubicEase, Parabolic, SineCruise, SineEase

TIMINGS: Registry[DistanceFunction] = Registry("timing")

TIMINGS.add("constant", Constant, (), Constant.description)
TIMINGS.add("sine", SineEase, (), SineEase.description)
TIMINGS.add(
    "sine-cruise", SineCruise,
    (Parameter("k1", float, "end of the ease in, as a fraction of the time"),
     Parameter("k2", float, "start of the ease out, as a fraction of the time")),
    SineCruise.description,
)
TIMINGS.add("cubic", CubicEase, (), CubicEase.description)
TIMINGS.add(
    "parabolic", Parabolic,
    (Parameter("t1", float, "end of the constant acceleration, as a fraction of the time"),
     Parameter("t2", float, "start of the constant deceleration, as a fraction of the time")),
    Parabolic.description,
)

#: Parameters of Blender's easings, by kind (the others take none).
EASING_PARAMETERS = {
    "back": (Parameter("overshoot", float, "how far past the end it goes (Blender's Back)"),),
    "elastic": (
        Parameter("amplitude", float, "amplitude as a fraction of the distance (0: Blender's default)"),
        Parameter("period", float, "period as a fraction of the duration (0: Blender's default)"),
    ),
}


def _easing(kind: str, mode: str) -> Callable[..., Easing]:
    def build(**params: float) -> Easing:
        return Easing(kind, mode, **params)

    return build


for _kind in KINDS:
    for _mode in MODES:
        TIMINGS.add(
            f"{_kind}-{_mode}", _easing(_kind, _mode), EASING_PARAMETERS.get(_kind, ()),
            f"Blender's {_kind.title()} {_mode.title()} easing",
        )


def timing_names() -> list[str]:
    """Every named function: the lecture's, then Blender's easings."""
    return TIMINGS.names()


def make_timing(name: str, **params: float) -> DistanceFunction:
    """A named distance-time function with typed parameters (see :data:`TIMINGS`)."""
    return TIMINGS.build(name, **params)


def timing_from_text(text: str) -> DistanceFunction:
    """``NAME[:key=value,...]``, e.g. ``"sine"`` or ``"back-out:overshoot=2"`` (for front ends)."""
    return TIMINGS.parse(text)
