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
import math
from typing import TYPE_CHECKING, ClassVar

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..checks import real_array
from ..errors import InvalidParameterError
from .base import DistanceFunction, as_time

Key = tuple[float, ...]

#: Largest size of a key's time or distance (normalised units: 1 is the whole path
#: or the whole time).
KEY_LIMIT = 1e6
#: Largest size of a key's velocity or acceleration (normalised units).
RATE_LIMIT = 1e12
#: Closest two keys may be in (normalised) time.
MIN_KEY_STEP = 1e-9


def _rows(keys: object, width: tuple[int, int], what: str, name: str, shape: str) -> NDArray[np.float64]:
    """Keys as a table (n, width[1]): each row ``width[0]`` to ``width[1]`` numbers (ints
    or floats; NaN kept, missing trailing values NaN); strings, booleans, ``None`` and
    infinities refused with the key's index."""
    try:
        rows = [tuple(k) for k in keys]  # type: ignore[attr-defined]
    except TypeError:
        raise InvalidParameterError(f"`{name}` must be rows {shape}, got {keys!r:.60}.", name) from None
    table = np.full((len(rows), width[1]), np.nan)
    for i, row in enumerate(rows):
        if not width[0] <= len(row) <= width[1]:
            raise InvalidParameterError(f"Each {what[:-1]} must be {shape} (`{name}`); key {i} is {row!r:.60}.", name)
        for j, x in enumerate(row):
            if isinstance(x, (bool, np.bool_)) or not isinstance(x, (int, float, np.integer, np.floating)):
                raise InvalidParameterError(f"Key {i} of the {what} holds {x!r:.40}, not a number (`{name}`).", name)
            number = float(x)
            if number in (np.inf, -np.inf):
                raise InvalidParameterError(f"Key {i} of the {what} holds an infinity (`{name}`).", name)
            table[i, j] = number
    return table


def _check_times(t: NDArray[np.float64], what: str, name: str) -> None:
    if len(t) < 2:
        raise InvalidParameterError(f"{what} need at least two keys, got {len(t)} (`{name}`).", name)
    bad = np.flatnonzero(~np.isfinite(t))
    if bad.size:
        raise InvalidParameterError(f"Key {int(bad[0])} of the {what} has a non-finite time (`{name}`).", name)
    big = np.flatnonzero(np.abs(t) > KEY_LIMIT)
    if big.size:
        i = int(big[0])
        raise InvalidParameterError(
            f"Key {i} of the {what} is at t = {t[i]:g}; key times are normalised, at most {KEY_LIMIT:g} in size "
            f"(`{name}`).",
            name,
        )
    step = np.diff(t)
    same = np.flatnonzero(step == 0)
    if same.size:
        i = int(same[0]) + 1
        raise InvalidParameterError(f"Keys {i - 1} and {i} of the {what} have the same time ({t[i]:g}) in `{name}`.", name)
    back = np.flatnonzero(step < 0)
    if back.size:
        i = int(back[0]) + 1
        raise InvalidParameterError(
            f"The {what} are out of time order: key {i} (t = {t[i]:g}) comes before key {i - 1} (t = {t[i - 1]:g}) "
            f"in `{name}`.",
            name,
        )
    close = np.flatnonzero(step < MIN_KEY_STEP)
    if close.size:
        i = int(close[0]) + 1
        raise InvalidParameterError(
            f"Keys {i - 1} and {i} of the {what} are {step[i - 1]:.3g} apart in time; keys must be at least "
            f"{MIN_KEY_STEP:g} apart (`{name}`).",
            name,
        )


def pchip_slopes(t: ArrayLike, s: ArrayLike) -> NDArray[np.float64]:
    """Shape-preserving slopes (Fritsch–Carlson, with scipy's three-point ends).

    Where neighbouring secants differ in sign or one is zero the slope is zero, so
    the interpolant never overshoots monotone data.

    Parameters
    ----------
    t : array_like, shape (n,)
        Strictly increasing finite times, ``n >= 2``, at least :data:`MIN_KEY_STEP`
        apart and at most :data:`KEY_LIMIT` in size.
    s : array_like, shape (n,)
        Finite values, at most :data:`KEY_LIMIT` in size.

    Returns
    -------
    ndarray, shape (n,)
        ``ds/dt`` at each ``t``.

    Raises
    ------
    InvalidParameterError
        Arguments of other shapes, not finite numbers, or times not as above.
    """
    tt = real_array(t, "t", ndim=1, expected="(n,)")
    ss = real_array(s, "s", ndim=1, expected="(n,)")
    if ss.shape != tt.shape:
        raise InvalidParameterError(f"`s` must have one value per time, shape {tt.shape}, got {ss.shape}.", "s")
    _check_times(tt, "times", "t")
    if np.abs(ss).max() > KEY_LIMIT:
        raise InvalidParameterError(f"`s` must be at most {KEY_LIMIT:g} in size.", "s")
    return _pchip(tt, ss)


def _pchip(t: NDArray[np.float64], s: NDArray[np.float64]) -> NDArray[np.float64]:
    """:func:`pchip_slopes` of checked arguments."""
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
        ``(t, s)``, ``(t, s, v)`` or ``(t, s, v, a)`` per key (kept as a tuple of
        float tuples); NaN marks a value the curve should estimate.  Times strictly
        increasing, at least :data:`MIN_KEY_STEP` apart; times and distances at most
        :data:`KEY_LIMIT` in size, velocities and accelerations :data:`RATE_LIMIT`.

    Raises
    ------
    InvalidParameterError
        Fewer than two keys, rows of another length, values that are not numbers
        (strings, booleans) or infinite, times out of order, repeated or too close, a
        key without a distance, values too large; the message names the key and
        ``timing_keys``.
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
        name = "timing_keys"
        table = _rows(self.keys, (2, 4), "timing keys", name, "(t, s), (t, s, v) or (t, s, v, a)")
        object.__setattr__(self, "keys", tuple(
            tuple(float(x) for x in row) for row in (tuple(k) for k in self.keys)
        ))
        t, s = table[:, 0], table[:, 1]
        _check_times(t, "timing keys", name)
        bad = np.flatnonzero(~np.isfinite(s))
        if bad.size:
            raise InvalidParameterError(f"Key {int(bad[0])} of the timing keys has no distance s (`{name}`).", name)
        for column, limit, what in ((1, KEY_LIMIT, "distance"), (2, RATE_LIMIT, "velocity"), (3, RATE_LIMIT, "acceleration")):
            big = np.flatnonzero(np.abs(np.nan_to_num(table[:, column])) > limit)
            if big.size:
                raise InvalidParameterError(
                    f"Key {int(big[0])} of the timing keys has a {what} of {table[big[0], column]:g}; it must be at most "
                    f"{limit:g} in size (normalised units; `{name}`).",
                    name,
                )
        v = table[:, 2]
        est = _pchip(t, s)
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
        """A curve through sampled points (a drawn curve): shape-preserving cubic.

        Parameters
        ----------
        t, s : array_like, shape (n,)
            Times and distances, as for the keys.
        """
        tt = real_array(t, "t", ndim=1, expected="(n,)", finite=False)
        ss = real_array(s, "s", ndim=1, expected="(n,)", finite=False)
        if ss.shape != tt.shape:
            raise InvalidParameterError(f"`s` must have one value per time, shape {tt.shape}, got {ss.shape}.", "s")
        return cls(tuple(zip(tt.tolist(), ss.tolist())))


@dataclasses.dataclass(frozen=True)
class VelocitySketch(DistanceFunction):
    """Distance from sketched velocity keys ``(t, v)``, scaled to cover the whole path.

    ``v`` is linear between keys and held beyond them; the distance is its integral,
    multiplied by :attr:`scale` so that ``s(1) = 1``.

    Raises
    ------
    InvalidParameterError
        Fewer than two keys, rows that are not two numbers, times out of order,
        repeated, closer than :data:`MIN_KEY_STEP` or outside [0, 1], or a sketch
        whose net distance is zero or negative; the message names ``velocity_keys``.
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
        name = "velocity_keys"
        rows = _rows(self.keys, (2, 2), "velocity keys", name, "(t, v)")
        object.__setattr__(self, "keys", tuple(
            tuple(float(x) for x in row) for row in (tuple(k) for k in self.keys)
        ))
        t, v = rows[:, 0], rows[:, 1]
        outside = np.flatnonzero(~((t >= 0) & (t <= 1)) & np.isfinite(t))
        if outside.size:
            i = int(outside[0])
            raise InvalidParameterError(
                f"Velocity key {i} is at t = {t[i]:g}; sketch times are normalised to 0 ... 1 (`{name}`).", name
            )
        _check_times(t, "velocity keys", name)
        if not np.isfinite(v).all():
            raise InvalidParameterError(f"A velocity key has a non-finite velocity (`{name}`).", name)
        # Extend to [0, 1] by holding the end velocities, then integrate the trapezoids.
        if t[0] > 0:
            t, v = np.concatenate([[0.0], t]), np.concatenate([[v[0]], v])
        if t[-1] < 1:
            t, v = np.concatenate([t, [1.0]]), np.concatenate([v, [v[-1]]])
        # The distance depends on the sketch's shape only: work with it scaled to a peak
        # of 1 (nothing overflows or underflows, whatever its units), and report the
        # scale in the sketch's own units.
        peak = float(np.max(np.abs(v)))
        shape = v / peak if peak > 0 else v
        area = np.concatenate([[0.0], np.cumsum(0.5 * (shape[1:] + shape[:-1]) * np.diff(t))])
        net = float(area[-1])
        if not net > 1e-12:
            raise InvalidParameterError(
                "The velocity sketch covers no distance (its area is zero or negative); it cannot be scaled "
                f"to the path (`{name}`).",
                name,
            )
        scale = 1.0 / net / peak
        if not math.isfinite(scale):  # velocities so small (subnormal) that the scale overflows
            raise InvalidParameterError(
                f"The velocity sketch's velocities are too small to be scaled to the path (the largest is {peak:g}); "
                f"give them in larger units (`{name}`).",
                name,
            )
        object.__setattr__(self, "_t", t)
        object.__setattr__(self, "_v", shape / net)  # the scaled sketch: the speed ds/dt itself
        object.__setattr__(self, "_area", area / net)
        object.__setattr__(self, "_scale", scale)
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
        return area[j] + vk[j] * dt + 0.5 * slope * dt * dt

    def derivative(self, t: ArrayLike) -> NDArray[np.float64]:
        return np.interp(as_time(t), self._t, self._v)
