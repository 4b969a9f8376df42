"""Blender's easing family, as in the Graph Editor, so a bake can match an animation.

Robert Penner's equations as Blender evaluates them between two keys (its
``BLI_easing`` functions, normalised here to ``begin = 0``, ``change = 1``,
``duration = 1``), including Blender's own variations: the exponential is rescaled so
it starts at exactly 0 and ends at exactly 1, and an elastic whose amplitude is
below the change fades its oscillation in (Blender's ``elastic_blend``).

Names are ``KIND-in``, ``KIND-out`` and ``KIND-in-out`` for the kinds sine, quad,
cubic, quart, quint, expo, circ, back, bounce and elastic.  Parameters, in the
normalised units (divide Blender's values by the key's value change and frame
duration):

- back: ``overshoot`` (Blender's *Back*, default 1.70158);
- elastic: ``amplitude`` (fraction of the distance; 0 gives Blender's default
  behaviour) and ``period`` (fraction of the duration; 0 gives 0.3, or 0.45 for
  in-out).

The speed of ``circ`` is infinite where its curve is vertical (the end of ``in``, the
start of ``out``, the middle of ``in-out``): :meth:`Easing.derivative` returns ``inf``
there, the exact one-sided value, and finite values everywhere else.

``back`` and ``elastic`` go beyond their end points and ``bounce`` bounces back, by
design; their :attr:`may_reverse` is true.
"""

from __future__ import annotations

import dataclasses
from typing import ClassVar

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..checks import real_number
from ..errors import InvalidParameterError
from .base import DistanceFunction, as_time

KINDS = ("sine", "quad", "cubic", "quart", "quint", "expo", "circ", "back", "bounce", "elastic")
MODES = ("in", "out", "in-out")
_POWERS = {"quad": 2, "cubic": 3, "quart": 4, "quint": 5}
_POW_MIN = 2.0**-10
_POW_SCALE = 1.0 / (1.0 - _POW_MIN)


def _bounce_out(t: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Value and derivative of Blender's bounce ease-out."""
    k = 7.5625
    bands = [(1 / 2.75, 0.0, 0.0), (2 / 2.75, 1.5 / 2.75, 0.75), (2.5 / 2.75, 2.25 / 2.75, 0.9375)]
    value = np.empty_like(t)
    slope = np.empty_like(t)
    done = np.zeros(t.shape, dtype=bool)
    for limit, shift, lift in bands:
        m = ~done & (t < limit)
        x = t[m] - shift
        value[m], slope[m] = k * x * x + lift, 2 * k * x
        done |= m
    x = t[~done] - 2.625 / 2.75
    value[~done], slope[~done] = k * x * x + 0.984375, 2 * k * x
    return value, slope


@dataclasses.dataclass(frozen=True)
class Easing(DistanceFunction):
    """One of Blender's easing equations.

    Attributes
    ----------
    kind : str
        One of :data:`KINDS`.
    mode : str
        ``in``, ``out`` or ``in-out``.
    overshoot : float
        ``back`` only.
    amplitude, period : float
        ``elastic`` only (0 means Blender's defaults).
    """

    kind: str = "sine"
    mode: str = "in-out"
    overshoot: float = 1.70158
    amplitude: float = 0.0
    period: float = 0.0
    description: ClassVar[str] = "Blender's easing (Graph Editor interpolation modes)"

    def __post_init__(self) -> None:
        if not isinstance(self.kind, str) or self.kind not in KINDS:
            raise InvalidParameterError(f"Unknown easing {self.kind!r} (`kind`); choose one of {', '.join(KINDS)}.", "kind")
        if not isinstance(self.mode, str) or self.mode not in MODES:
            raise InvalidParameterError(f"`mode` must be one of {', '.join(MODES)}, got {self.mode!r}.", "mode")
        for name in ("overshoot", "amplitude", "period"):
            value = getattr(self, name)
            if isinstance(value, (float, np.floating)) and not np.isfinite(value):
                raise InvalidParameterError(f"`{name}` must be finite.", name)
            object.__setattr__(self, name, real_number(value, name))
        if self.amplitude < 0 or self.period < 0:
            raise InvalidParameterError(
                "`amplitude` and `period` must not be negative.", "amplitude" if self.amplitude < 0 else "period"
            )
        # Past these the curves are numerically meaningless (2^(10x) sin(x/period)
        # overflows; a huge overshoot cancels every digit of the distance).
        if 0 < self.period < 1e-4:
            raise InvalidParameterError(
                f"`period` of {self.kind}-{self.mode} must be 0 (Blender's default) or at least 1e-4 of the duration, "
                f"got {self.period:g}.",
                "period",
            )
        if abs(self.overshoot) > 1000 or self.amplitude > 1000:
            name = "overshoot" if abs(self.overshoot) > 1000 else "amplitude"
            raise InvalidParameterError(
                f"`{name}` of {self.kind}-{self.mode} must be at most 1000 (it is a multiple of the distance), "
                f"got {getattr(self, name):g}.",
                name,
            )

    @property
    def name(self) -> str:  # type: ignore[override]  # a class attribute elsewhere; per instance here
        return f"{self.kind}-{self.mode}"

    @property
    def may_reverse(self) -> bool:
        return self.kind in ("back", "bounce", "elastic")

    def parameters(self) -> dict[str, object]:
        if self.kind == "back":
            return {"overshoot": self.overshoot}
        if self.kind == "elastic":
            return {"amplitude": self.amplitude, "period": self.period}
        return {}

    # ------------------------------------------------------------------ ease-in pieces
    def _in(self, t: NDArray[np.float64], overshoot: float) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Value and derivative of the ease-in curve on [0, 1]."""
        k = self.kind
        if k in _POWERS:
            n = _POWERS[k]
            return t**n, n * t ** (n - 1)
        if k == "sine":
            return 1 - np.cos(t * np.pi / 2), np.pi / 2 * np.sin(t * np.pi / 2)
        if k == "circ":
            root = np.sqrt(np.maximum(1 - t * t, 0.0))
            with np.errstate(divide="ignore"):
                return 1 - root, np.where(root > 0, t / np.where(root > 0, root, 1.0), np.inf)
        if k == "expo":
            p = 2.0 ** (10 * (t - 1))
            return np.where(t > 0, (p - _POW_MIN) * _POW_SCALE, 0.0), _POW_SCALE * 10 * np.log(2) * p
        if k == "back":
            o = overshoot
            return t * t * ((o + 1) * t - o), 3 * (o + 1) * t * t - 2 * o * t
        if k == "bounce":
            v, d = _bounce_out(1 - t)
            return 1 - v, d
        raise AssertionError(k)  # elastic has its own formulas

    # ------------------------------------------------------------------ elastic
    def _elastic(self, t: NDArray[np.float64]) -> NDArray[np.float64]:
        """Blender's elastic ease, value only (normalised, change = 1)."""
        period = self.period or (0.45 if self.mode == "in-out" else 0.3)
        amp = self.amplitude
        if self.mode == "in":
            time = t - 1.0
        elif self.mode == "out":
            time = -t
        else:
            time = 2.0 * t - 1.0
        if not amp or amp < 1.0:
            s = period / 4
            # Blender fades the oscillation in when the amplitude is below the change.
            f = np.full_like(t, amp if amp else 0.0)
            near = np.abs(time) < abs(s)
            blend = np.abs(time) / abs(s)
            f = np.where(near, f * blend + (1.0 - blend), f)
            a = 1.0
        else:
            s = period / (2 * np.pi) * np.arcsin(1.0 / amp)
            f = np.ones_like(t)
            a = amp
        wave = lambda x: a * 2.0 ** (10 * x) * np.sin((x - s) * 2 * np.pi / period)  # noqa: E731
        if self.mode == "in":
            v = -f * wave(time)
        elif self.mode == "out":
            v = f * wave(time) + 1.0
        else:
            v = np.where(time < 0, -0.5 * f * wave(time), 0.5 * f * wave(-time) + 1.0)
        return np.where(t <= 0.0, 0.0, np.where(t >= 1.0, 1.0, v))

    # ------------------------------------------------------------------ public
    def value(self, t: ArrayLike) -> NDArray[np.float64]:
        return self._evaluate(as_time(t))[0]

    def derivative(self, t: ArrayLike) -> NDArray[np.float64]:
        tt = as_time(t)
        if self.kind == "elastic":
            # Central differences (one-sided at the ends): the fade-in blend is not smooth.
            h = 1e-6
            lo, hi = np.clip(tt - h, 0, 1), np.clip(tt + h, 0, 1)
            return (self._elastic(hi) - self._elastic(lo)) / (hi - lo)
        return self._evaluate(tt)[1]

    def _evaluate(self, t: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        if self.kind == "elastic":
            return self._elastic(t), np.full_like(t, np.nan)
        if self.mode == "in":
            return self._in(t, self.overshoot)
        if self.mode == "out":
            v, d = self._in(1 - t, self.overshoot)
            return 1 - v, d
        # in-out: the ease-in on the first half, mirrored on the second (Blender's back
        # in-out scales its overshoot by 1.525).
        o = self.overshoot * 1.525 if self.kind == "back" else self.overshoot
        first = t < 0.5
        v1, d1 = self._in(np.where(first, 2 * t, 0.0), o)
        v2, d2 = self._in(np.where(first, 0.0, 2 - 2 * t), o)
        return np.where(first, v1 / 2, 1 - v2 / 2), np.where(first, d1, d2)


def easing_names() -> list[str]:
    """Every easing name, ``sine-in`` ... ``elastic-in-out``."""
    return [f"{k}-{m}" for k in KINDS for m in MODES]
