"""Distance-time functions s(t): how far along the path an object is at each moment.

Both ``t`` (time) and ``s`` (distance) are normalised to ``[0, 1]``; the motion layer
maps ``t`` to frames and ``s`` to the path's arc length.  Every function is a small
immutable object with :meth:`DistanceFunction.value` and
:meth:`DistanceFunction.derivative`, vectorised over ``t``.
"""

from __future__ import annotations

import dataclasses
import math
from abc import ABC, abstractmethod
from typing import ClassVar

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .errors import InvalidParameterError
from .options_text import parse_choice


class DistanceFunction(ABC):
    """Base class of distance-time functions ``s(t)``.

    Subclasses are frozen dataclasses whose fields are the function's parameters, so
    two functions with equal parameters compare (and hash) equal.
    """

    #: Name used by the panel, the command line and spec files.
    name: ClassVar[str]
    #: One line for menus and ``pathglide presets``.
    description: ClassVar[str]
    #: True when the function never goes backwards or stalls by design.
    monotone: ClassVar[bool] = True

    @abstractmethod
    def value(self, t: ArrayLike) -> NDArray[np.float64]:
        """Normalised distance ``s(t)``; ``t`` of shape (...) gives shape (...)."""

    @abstractmethod
    def derivative(self, t: ArrayLike) -> NDArray[np.float64]:
        """Normalised speed ``ds/dt``; ``t`` of shape (...) gives shape (...)."""

    def __call__(self, t: ArrayLike) -> NDArray[np.float64]:
        return self.value(t)

    def parameters(self) -> dict[str, float]:
        """The function's parameters by name (empty for parameter-free functions)."""
        return {f.name: getattr(self, f.name) for f in dataclasses.fields(self)}  # type: ignore[arg-type]

    def text(self) -> str:
        """The ``NAME[:key=value,...]`` form accepted by :func:`timing_from_text`."""
        params = self.parameters()
        if not params:
            return self.name
        return self.name + ":" + ",".join(f"{k}={v:g}" for k, v in params.items())


def _as_time(t: ArrayLike) -> NDArray[np.float64]:
    return np.clip(np.asarray(t, dtype=np.float64), 0.0, 1.0)


@dataclasses.dataclass(frozen=True)
class Constant(DistanceFunction):
    """Constant speed: ``s(t) = t``."""

    name: ClassVar[str] = "constant"
    description: ClassVar[str] = "Constant speed from start to end"

    def value(self, t: ArrayLike) -> NDArray[np.float64]:
        return _as_time(t)

    def derivative(self, t: ArrayLike) -> NDArray[np.float64]:
        return np.ones_like(_as_time(t))


@dataclasses.dataclass(frozen=True)
class SineEase(DistanceFunction):
    """Sine ease-in/ease-out: ``s(t) = (sin(pi t - pi/2) + 1) / 2``.

    Starts and stops with zero speed; the top speed, ``pi/2``, is at ``t = 1/2``.
    """

    name: ClassVar[str] = "sine"
    description: ClassVar[str] = "Ease in and out (sine): starts and stops smoothly"

    def value(self, t: ArrayLike) -> NDArray[np.float64]:
        tt = _as_time(t)
        return 0.5 * (np.sin(np.pi * tt - 0.5 * np.pi) + 1.0)

    def derivative(self, t: ArrayLike) -> NDArray[np.float64]:
        return 0.5 * np.pi * np.sin(np.pi * _as_time(t))


#: Every distance-time function by name.
TIMINGS: dict[str, type[DistanceFunction]] = {cls.name: cls for cls in (Constant, SineEase)}


def make_timing(name: str, **params: float) -> DistanceFunction:
    """Build a distance-time function by name.

    Parameters
    ----------
    name : str
        One of :data:`TIMINGS`.
    **params : float
        The function's parameters.

    Raises
    ------
    InvalidParameterError
        Unknown name, unknown parameter, or a parameter that is not a finite number.
    """
    try:
        cls = TIMINGS[name]
    except KeyError:
        known = ", ".join(sorted(TIMINGS))
        raise InvalidParameterError(
            f"Unknown timing {name!r}; choose one of: {known}.", "timing"
        ) from None
    fields = {f.name for f in dataclasses.fields(cls)}  # type: ignore[arg-type]
    values: dict[str, float] = {}
    for key, raw in params.items():
        if key not in fields:
            allowed = ", ".join(sorted(fields)) or "none"
            raise InvalidParameterError(
                f"Timing {name!r} has no parameter {key!r} (its parameters: {allowed}).",
                f"timing.{key}",
            )
        try:
            value = float(raw)
        except (TypeError, ValueError):
            raise InvalidParameterError(
                f"Timing parameter {key!r} must be a number, got {raw!r}.", f"timing.{key}"
            ) from None
        if not math.isfinite(value):
            raise InvalidParameterError(
                f"Timing parameter {key!r} must be finite, got {raw!r}.", f"timing.{key}"
            )
        values[key] = value
    return cls(**values)


def timing_from_text(text: str) -> DistanceFunction:
    """Parse ``NAME[:key=value,...]``, e.g. ``"sine"``.

    Raises
    ------
    InvalidParameterError
        As :func:`make_timing`, or when the text is not of that form.
    """
    name, params = parse_choice(text, "timing")
    return make_timing(name, **params)
