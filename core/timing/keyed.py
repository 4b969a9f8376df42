"""Distance functions from numbers: keys (t, s, v, a), velocity sketches, drawn curves.

- :class:`KeyedTiming` passes through keys ``(t_i, s_i)`` with optional velocities
  ``v_i`` and accelerations ``a_i``: piecewise cubic Hermite, or quintic Hermite when
  any acceleration is given.  Missing velocities are estimated so that monotone keys
  give a monotone curve (Fritsch–Carlson, as in scipy's PCHIP); missing
  accelerations are estimated from the velocities.
- :class:`VelocitySketch` takes velocity keys ``(t_i, v_i)`` (linear between keys)
  and scales them so the distance covered -- the signed area under ``v`` -- is exactly
  the whole path; the scale it applied is reported.

Both are normalised: ``t`` and ``s`` in [0, 1].  Outside the keys' time range the
distance holds its first or last value.
"""

from __future__ import annotations

import dataclasses
from typing import TYPE_CHECKING, ClassVar

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import InvalidParameterError
from .base import DistanceFunction, as_time

Key = tuple[float, ...]


def _check_times(t: NDArray[np.float64], what: str) -> None:
    if len(t) < 2:
        raise InvalidParameterError(f"{what} need at least two keys, got {len(t)}.", what)
    bad = np.flatnonzero(~np.isfinite(t))
    if bad.size:
        raise InvalidParameterError(f"Key {int(bad[0])} of the {what} has a non-finite time.", what)
    step = np.diff(t)
    same = np.flatnonzero(step == 0)
    if same.size:
        i = int(same[0]) + 1
        raise InvalidParameterError(f"Keys {i - 1} and {i} of the {what} have the same time ({t[i]:g}).", what)
    back = np.flatnonzero(step < 0)
    if back.size:
        i = int(back[0]) + 1
        raise InvalidParameterError(
            f"The {what} are out of time order: key {i} (t = {t[i]:g}) comes before key {i - 1} (t = {t[i - 1]:g}).",
            what,
        )


def pchip_slopes(t: NDArray[np.float64], s: NDArray[np.float64]) -> NDArray[np.float64]:
    """Shape-preserving slopes (Fritsch–Carlson, with scipy's three-point ends).

    Where neighbouring secants differ in sign or one is zero the slope is zero, so
    the interpolant never overshoots monotone data.
    """
    h = np.diff(t)
    delta = np.diff(s) / h
    n = len(t)
    d = np.zeros(n)
    if n == 2:
        d[:] = delta[0]
        return d
    w1, w2 = 2 * h[1:] + h[:-1], h[1:] + 2 * h[:-1]
    same = (np.sign(delta[:-1]) * np.sign(delta[1:])) > 0
    with np.errstate(divide="ignore", invalid="ignore"):
        harmonic = (w1 + w2) / (w1 / delta[:-1] + w2 / delta[1:])
    d[1:-1] = np.where(same, harmonic, 0.0)

    def end(h0: float, h1: float, m0: float, m1: float) -> float:
        slope = ((2 * h0 + h1) * m0 - h0 * m1) / (h0 + h1)
        if np.sign(slope) != np.sign(m0):
            return 0.0
        if np.sign(m0) != np.sign(m1) and abs(slope) > abs(3 * m0):
            return 3 * m0
        return slope

    d[0] = end(h[0], h[1], delta[0], delta[1])
    d[-1] = end(h[-1], h[-2], delta[-1], delta[-2])
    return d


@dataclasses.dataclass(frozen=True)
class KeyedTiming(DistanceFunction):
    """A smooth ``s(t)`` through keys.

    Parameters
    ----------
    keys : tuple of tuples
        ``(t, s)``, ``(t, s, v)`` or ``(t, s, v, a)`` per key; NaN marks a value the
        curve should estimate.  Times strictly increasing.
    """

    keys: tuple[Key, ...]
    name: ClassVar[str] = "keys"
    description: ClassVar[str] = "A smooth curve through keys (t, s[, v[, a]])"
    if TYPE_CHECKING:
        # Made by __post_init__ (the class is frozen); declared for the type checker
        # only, so that at run time they are not dataclass fields.
        _t: NDArray[np.float64] = dataclasses.field(init=False, repr=False, compare=False)
        _h: NDArray[np.float64] = dataclasses.field(init=False, repr=False, compare=False)
        _coeffs: NDArray[np.float64] = dataclasses.field(init=False, repr=False, compare=False)
        _reverse: bool = dataclasses.field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        rows = [tuple(float(x) for x in k) for k in self.keys]
        if any(not 2 <= len(r) <= 4 for r in rows):
            raise InvalidParameterError("Each timing key must be (t, s), (t, s, v) or (t, s, v, a).", "timing_keys")
        width = 4
        table = np.full((len(rows), width), np.nan)
        for i, r in enumerate(rows):
            table[i, : len(r)] = r
        t, s = table[:, 0], table[:, 1]
        _check_times(t, "timing keys")
        bad = np.flatnonzero(~np.isfinite(s))
        if bad.size:
            raise InvalidParameterError(f"Key {int(bad[0])} of the timing keys has no distance s.", "timing_keys")
        v = table[:, 2]
        est = pchip_slopes(t, s)
        v = np.where(np.isfinite(v), v, est)
        a = table[:, 3]
        quintic = bool(np.isfinite(a).any())
        if quintic:
            # Missing accelerations: the slope of the velocities (three-point differences).
            a = np.where(np.isfinite(a), a, np.gradient(v, t))
        h = np.diff(t)
        s0, s1, v0, v1 = s[:-1], s[1:], v[:-1] * h, v[1:] * h
        if quintic:
            a0, a1 = a[:-1] * h * h / 2, a[1:] * h * h / 2
            r0 = s1 - (s0 + v0 + a0)
            r1 = v1 - (v0 + 2 * a0)
            r2 = 2 * a1 - 2 * a0
            coeffs = np.stack([s0, v0, a0, 10 * r0 - 4 * r1 + r2 / 2, -15 * r0 + 7 * r1 - r2, 6 * r0 - 3 * r1 + r2 / 2])
        else:
            ds = s1 - s0
            coeffs = np.stack([s0, v0, 3 * ds - 2 * v0 - v1, -2 * ds + v0 + v1])
        object.__setattr__(self, "_t", t)
        object.__setattr__(self, "_h", h)
        object.__setattr__(self, "_coeffs", coeffs)
        object.__setattr__(self, "_reverse", bool((np.diff(s) < 0).any()))

    @property
    def may_reverse(self) -> bool:
        return self._reverse

    @property
    def degree(self) -> int:
        return len(self._coeffs) - 1

    def parameters(self) -> dict[str, object]:
        return {"keys": len(self.keys)}

    def text(self) -> str:
        return f"keys ({len(self.keys)})"

    def _locate(self, t: ArrayLike) -> tuple[NDArray[np.intp], NDArray[np.float64]]:
        tk = self._t
        tt = np.clip(np.asarray(t, dtype=np.float64), tk[0], tk[-1])
        j = np.clip(np.searchsorted(tk, tt, side="right") - 1, 0, len(tk) - 2)
        return j, (tt - tk[j]) / self._h[j]

    def value(self, t: ArrayLike) -> NDArray[np.float64]:
        j, x = self._locate(as_time(t))
        c = self._coeffs
        out = c[-1][j].copy()
        for k in range(len(c) - 2, -1, -1):
            out = out * x + c[k][j]
        return out

    def derivative(self, t: ArrayLike) -> NDArray[np.float64]:
        tt = as_time(t)
        j, x = self._locate(tt)
        c = self._coeffs
        out = (len(c) - 1) * c[-1][j]
        for k in range(len(c) - 2, 0, -1):
            out = out * x + k * c[k][j]
        tk = self._t
        outside = (tt < tk[0]) | (tt > tk[-1])
        return np.where(outside, 0.0, out / self._h[j])

    @classmethod
    def from_samples(cls, t: ArrayLike, s: ArrayLike) -> KeyedTiming:
        """A curve through sampled points (a drawn curve): shape-preserving cubic."""
        return cls(tuple(zip(np.asarray(t, float).tolist(), np.asarray(s, float).tolist())))


@dataclasses.dataclass(frozen=True)
class VelocitySketch(DistanceFunction):
    """Distance from sketched velocity keys ``(t, v)``, scaled to cover the whole path.

    ``v`` is linear between keys and held beyond them; the distance is its integral,
    multiplied by :attr:`scale` so that ``s(1) = 1``.

    Raises
    ------
    InvalidParameterError
        Fewer than two keys, times out of order or repeated, or a sketch whose net
        distance is zero or negative.
    """

    keys: tuple[Key, ...]
    name: ClassVar[str] = "velocity"
    description: ClassVar[str] = "A sketched velocity, scaled to cover the path exactly"
    if TYPE_CHECKING:
        # Made by __post_init__, as in KeyedTiming.
        _t: NDArray[np.float64] = dataclasses.field(init=False, repr=False, compare=False)
        _v: NDArray[np.float64] = dataclasses.field(init=False, repr=False, compare=False)
        _area: NDArray[np.float64] = dataclasses.field(init=False, repr=False, compare=False)
        _scale: float = dataclasses.field(init=False, repr=False, compare=False)
        _reverse: bool = dataclasses.field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        rows = np.array([tuple(float(x) for x in k) for k in self.keys], dtype=np.float64)
        if rows.ndim != 2 or rows.shape[1] != 2:
            raise InvalidParameterError("Each velocity key must be (t, v).", "velocity_keys")
        t, v = rows[:, 0], rows[:, 1]
        _check_times(t, "velocity keys")
        if not np.isfinite(v).all():
            raise InvalidParameterError("A velocity key has a non-finite velocity.", "velocity_keys")
        outside = np.flatnonzero((t < 0) | (t > 1))
        if outside.size:
            i = int(outside[0])
            raise InvalidParameterError(
                f"Velocity key {i} is at t = {t[i]:g}; sketch times are normalised to 0 ... 1.", "velocity_keys"
            )
        # Extend to [0, 1] by holding the end velocities, then integrate the trapezoids.
        if t[0] > 0:
            t, v = np.concatenate([[0.0], t]), np.concatenate([[v[0]], v])
        if t[-1] < 1:
            t, v = np.concatenate([t, [1.0]]), np.concatenate([v, [v[-1]]])
        area = np.concatenate([[0.0], np.cumsum(0.5 * (v[1:] + v[:-1]) * np.diff(t))])
        net = float(area[-1])
        peak = float(np.max(np.abs(v)))
        if not net > 1e-12 * max(peak, 1e-300):
            raise InvalidParameterError(
                "The velocity sketch covers no distance (its area is zero or negative); it cannot be scaled "
                "to the path.",
                "velocity_keys",
            )
        object.__setattr__(self, "_t", t)
        object.__setattr__(self, "_v", v)
        object.__setattr__(self, "_area", area)
        object.__setattr__(self, "_scale", 1.0 / net)
        object.__setattr__(self, "_reverse", bool((v < 0).any()))

    @property
    def scale(self) -> float:
        """Factor applied to the sketched velocities so the distance is the whole path."""
        return self._scale

    @property
    def may_reverse(self) -> bool:
        return self._reverse

    def parameters(self) -> dict[str, object]:
        return {"keys": len(self.keys)}

    def text(self) -> str:
        return f"velocity ({len(self.keys)} keys)"

    def value(self, t: ArrayLike) -> NDArray[np.float64]:
        tt = as_time(t)
        tk, vk, area = self._t, self._v, self._area
        j = np.clip(np.searchsorted(tk, tt, side="right") - 1, 0, len(tk) - 2)
        dt = tt - tk[j]
        slope = (vk[j + 1] - vk[j]) / (tk[j + 1] - tk[j])
        return (area[j] + vk[j] * dt + 0.5 * slope * dt * dt) * self.scale

    def derivative(self, t: ArrayLike) -> NDArray[np.float64]:
        return np.interp(as_time(t), self._t, self._v) * self.scale
