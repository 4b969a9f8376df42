"""The lecture's distance-time functions, exactly as it gives them (Denisiuk, *Animacja komputerowa: interpolacja*, speed control; Parent, *Computer
Animation: Algorithms and Techniques*, ch. 3, ease-in/ease-out).

The parabolic function's third piece is misprinted in the lecture (``v0 t1^2 / 2`` and
``(t - t1)`` twice); the form here is the corrected one, continuous in distance and
speed and reaching ``s(1) = 1``.
"""

from __future__ import annotations

import dataclasses
from typing import ClassVar

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..checks import real_number
from ..errors import InvalidParameterError
from .base import DistanceFunction, as_time


@dataclasses.dataclass(frozen=True)
class Constant(DistanceFunction):
    """Constant speed: ``s(t) = t``."""

    name: ClassVar[str] = "constant"
    description: ClassVar[str] = "Constant speed from start to end"

    def value(self, t: ArrayLike) -> NDArray[np.float64]:
        return as_time(t)

    def derivative(self, t: ArrayLike) -> NDArray[np.float64]:
        return np.ones_like(as_time(t))


@dataclasses.dataclass(frozen=True)
class SineEase(DistanceFunction):
    """Sine ease-in/ease-out: ``s(t) = (sin(pi t - pi/2) + 1) / 2``.

    Starts and stops with zero speed; the top speed, ``pi/2``, is at ``t = 1/2``.
    """

    name: ClassVar[str] = "sine"
    description: ClassVar[str] = "Ease in and out (sine): starts and stops smoothly"

    def value(self, t: ArrayLike) -> NDArray[np.float64]:
        tt = as_time(t)
        return 0.5 * (np.sin(np.pi * tt - 0.5 * np.pi) + 1.0)

    def derivative(self, t: ArrayLike) -> NDArray[np.float64]:
        return 0.5 * np.pi * np.sin(np.pi * as_time(t))


def _in_open_unit(name: str, value: object) -> float:
    """A fraction of the time strictly between 0 and 1, as a float."""
    number = real_number(value, name)
    if not 0.0 < number < 1.0:
        raise InvalidParameterError(f"`{name}` must be between 0 and 1 (exclusive), got {number:g}.", name)
    return number


@dataclasses.dataclass(frozen=True)
class SineCruise(DistanceFunction):
    """Sine ease-in until ``k1``, constant speed until ``k2``, sine ease-out.

    With ``f = 2 k1/pi + k2 - k1 + 2 (1 - k2)/pi``:
    ``t < k1``: ``(2 k1/pi) (sin(pi t/(2 k1) - pi/2) + 1) / f``;
    ``k1 <= t < k2``: ``(2 k1/pi + t - k1) / f``;
    ``k2 <= t``: ``(2 k1/pi + k2 - k1 + (2 (1 - k2)/pi) sin(pi (t - k2)/(2 (1 - k2)))) / f``.
    """

    k1: float = 0.2
    k2: float = 0.8
    name: ClassVar[str] = "sine-cruise"
    description: ClassVar[str] = "Sine ease in, cruise at constant speed, sine ease out"

    def __post_init__(self) -> None:
        object.__setattr__(self, "k1", _in_open_unit("k1", self.k1))
        object.__setattr__(self, "k2", _in_open_unit("k2", self.k2))
        if self.k1 > self.k2:
            raise InvalidParameterError(
                f"`k1` ({self.k1:g}) must not be after `k2` ({self.k2:g}): the cruise runs from k1 to k2.", "k1"
            )

    @property
    def _f(self) -> float:
        k1, k2 = self.k1, self.k2
        return 2 * k1 / np.pi + k2 - k1 + 2 * (1 - k2) / np.pi

    def value(self, t: ArrayLike) -> NDArray[np.float64]:
        tt = as_time(t)
        k1, k2, f = self.k1, self.k2, self._f
        ease_in = (2 * k1 / np.pi) * (np.sin(np.pi * tt / (2 * k1) - np.pi / 2) + 1)
        cruise = 2 * k1 / np.pi + tt - k1
        ease_out = 2 * k1 / np.pi + k2 - k1 + (2 * (1 - k2) / np.pi) * np.sin(np.pi * (tt - k2) / (2 * (1 - k2)))
        return np.select([tt < k1, tt < k2], [ease_in, cruise], ease_out) / f

    def derivative(self, t: ArrayLike) -> NDArray[np.float64]:
        tt = as_time(t)
        k1, k2, f = self.k1, self.k2, self._f
        return np.select(
            [tt < k1, tt < k2],
            [np.sin(np.pi * tt / (2 * k1)), np.ones_like(tt)],
            np.cos(np.pi * (tt - k2) / (2 * (1 - k2))),
        ) / f


@dataclasses.dataclass(frozen=True)
class CubicEase(DistanceFunction):
    """Cubic ease: ``s(t) = -2 t^3 + 3 t^2`` (flat at both ends, no cruise)."""

    name: ClassVar[str] = "cubic"
    description: ClassVar[str] = "Cubic ease in and out (smoothstep)"

    def value(self, t: ArrayLike) -> NDArray[np.float64]:
        tt = as_time(t)
        return (-2 * tt + 3) * tt * tt

    def derivative(self, t: ArrayLike) -> NDArray[np.float64]:
        tt = as_time(t)
        return 6 * tt * (1 - tt)


@dataclasses.dataclass(frozen=True)
class Parabolic(DistanceFunction):
    """Constant acceleration until ``t1``, cruise at ``v0``, constant deceleration after ``t2``.

    ``v0 = 2 / (1 - t1 + t2)``;
    ``t < t1``: ``v0 t^2 / (2 t1)``;
    ``t1 <= t < t2``: ``v0 t1 / 2 + v0 (t - t1)``;
    ``t2 <= t``: ``v0 t1 / 2 + v0 (t2 - t1) + (v0 - v0 (t - t2) / (2 (1 - t2))) (t - t2)``.
    """

    t1: float = 0.25
    t2: float = 0.75
    name: ClassVar[str] = "parabolic"
    description: ClassVar[str] = "Constant acceleration, cruise, constant deceleration"

    def __post_init__(self) -> None:
        object.__setattr__(self, "t1", _in_open_unit("t1", self.t1))
        object.__setattr__(self, "t2", _in_open_unit("t2", self.t2))
        if self.t1 > self.t2:
            raise InvalidParameterError(
                f"`t1` ({self.t1:g}) must not be after `t2` ({self.t2:g}): the cruise runs from t1 to t2.", "t1"
            )

    def value(self, t: ArrayLike) -> NDArray[np.float64]:
        tt = as_time(t)
        t1, t2 = self.t1, self.t2
        v0 = 2.0 / (1.0 - t1 + t2)
        # Pieces are evaluated everywhere and selected: outside its own range a piece
        # may overflow for a t1 near 0 (tt**2 / t1), which is discarded.
        with np.errstate(over="ignore", invalid="ignore"):
            accel = v0 * tt * (tt / (2 * t1))
            cruise = v0 * t1 / 2 + v0 * (tt - t1)
            decel = v0 * t1 / 2 + v0 * (t2 - t1) + (v0 - 0.5 * v0 * (tt - t2) / (1 - t2)) * (tt - t2)
            return np.select([tt < t1, tt < t2], [accel, cruise], decel)

    def derivative(self, t: ArrayLike) -> NDArray[np.float64]:
        tt = as_time(t)
        t1, t2 = self.t1, self.t2
        v0 = 2.0 / (1.0 - t1 + t2)
        with np.errstate(over="ignore", invalid="ignore"):  # as in value
            return np.select([tt < t1, tt < t2], [v0 * (tt / t1), np.full_like(tt, v0)], v0 - v0 * (tt - t2) / (1 - t2))
