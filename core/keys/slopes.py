"""Key values interpolated by a family, as the Blender Bézier keys that reproduce it.

:func:`bezier_keys` takes keys ``(frames, values)`` -- ``values`` one column per channel,
all keyed at the same frames -- and a :class:`~.families.KeyFamily`, and returns the
:class:`BezierKeys` to write: every key's point and its two handles, as (frame, value).
:func:`evaluate` evaluates such keys as Blender evaluates a Bézier F-Curve.

Why handles at thirds make a segment exactly the family's cubic
---------------------------------------------------------------
Blender evaluates a Bézier segment from key ``(t0, y0)`` with right handle ``(x1, y1)``
to key ``(t1, y3)`` with left handle ``(x2, y2)`` by solving ``x(u) = frame`` for the
Bézier parameter ``u`` on the cubic in ``x``, then taking ``y(u)``.  With
``x1 = t0 + dt/3`` and ``x2 = t1 - dt/3`` (``dt = t1 - t0``) the control abscissae are
evenly spaced, ``x(u) = t0 + u dt`` is linear, and ``y`` is the cubic in time with end
values ``y0, y3`` and end slopes ``3 (y1 - y0) / dt`` and ``3 (y3 - y2) / dt``: the handle
``(t0 + dt/3, y0 + m dt/3)`` gives slope ``m``.  Every cubic family (all but Lagrange)
is a cubic Hermite segment on each interval, so its keys are written exactly: the same
frames (the B-spline's excepted, below) and the values of the keys.

End conditions (``ends``)
-------------------------
The slope at the first and last key of the local families (``catmull-rom``,
``kochanek-bartels``, ``parabolic``) and the end rows of ``natural-cubic``:

* ``"natural"`` (default) -- zero second derivative at the end key: the end slope is
  ``(3 d - m) / 2`` with ``d`` the end interval's chord slope and ``m`` the slope at its
  other key (the ``splines`` library's "natural"); for ``natural-cubic`` the natural
  spline (scipy's ``bc_type="natural"``).
* ``"clamped"`` -- the end slopes given as ``key_params["start_slope"]`` and
  ``key_params["end_slope"]`` (a number, or one per channel; default 0, flat ends:
  the curve eases in and out of its end keys); scipy's ``bc_type="clamped"`` for 0.
* ``"extrapolate"`` -- a phantom key continues the end interval in a straight line
  (``2 y[0] - y[1]`` at ``2 t[0] - t[1]``) and the family's own rule gives the end
  slope: the chord slope ``d`` for Catmull-Rom, parabolic and natural-cubic, ``d``
  times ``(a + b) / 2`` of the end key's tension, continuity and bias for
  Kochanek-Bartels (the end keys' TCB take effect only with these ends).
* ``"not-a-knot"`` -- ``natural-cubic``: scipy's not-a-knot (the first two and the last
  two segments are one cubic each; through 3 keys the parabola); the local families:
  the end slope of the parabola through the three end keys (for ``parabolic``, the
  classic Overhauser ends: the end segments are those parabolas).

``ends`` means nothing to ``linear``, ``hermite`` and ``lagrange`` (ignored, any of the
four names accepted).  The ``bspline`` takes ``"natural"`` or ``"extrapolate"`` (the
same: phantom control points reflected through the end keys, so the curve starts and
ends at the end keys with zero curvature); the others are refused.

The first key's left handle and the last key's right handle continue the curve's end
slope by a third of the end interval, so Blender's linear extrapolation continues it.

Degenerate input
----------------
* fewer than 2 keys: nothing to interpolate -- the keys come back as they are (handles
  on the key), ``changed`` False and a warning naming ``values``; nothing need be
  written;
* 2 keys: every family gives the straight line between them (an info message says so)
  except where the ends or the slopes say otherwise: ``clamped`` ends (the cubic with
  the given end slopes, an ease for 0), ``extrapolate`` with a tension (the line's
  slope times ``1 - T``), and ``hermite`` (its given slopes);
* repeated or decreasing frames, NaN or infinite frames or values, a tension,
  continuity or bias outside [-1, 1]: an :class:`~..errors.InvalidParameterError`
  naming the argument (and the key).

The B-spline
------------
``bspline`` is the approximating uniform cubic B-spline whose control points are the
keys as points (frame, value), with reflected phantom control points at the ends.  It
no longer passes through the interior keys: the keys written are its segment joints
``(P[i-1] + 4 P[i] + P[i+1]) / 6`` -- the values change, and so do the frames where the
keys are unevenly spaced -- with the handles ``(2 P[i] + P[i+1]) / 3`` and
``(P[i] + 2 P[i+1]) / 3`` that make each segment exactly the B-spline's (its ``x(u)`` is
then a monotone cubic, which Blender solves).  A warning says how far the keys moved.

Lagrange
--------
One polynomial through all keys (global control; it oscillates past a few keys, and a
warning says so past :data:`~..paths.families.LAGRANGE_WARN_POINTS`).  It is written as
Hermite segments with the polynomial's exact values and slopes at their ends, with
extra keys where needed.  The error of a segment is its largest difference from the
polynomial on a dense sample (:data:`SAMPLES_PER_SEGMENT` points, every channel; the
largest sample refined by a parabola through it and its neighbours).  Each interval
between given keys is covered greedily, every segment as long as the tolerance allows
(the Hermite error's ``h**4`` law, safeguarded by bisection) -- the fewest segments when
a longer segment is never more accurate than a shorter one -- and evenly spaced
instead when as many equal parts do as well; an interval needing more than
:data:`GREEDY_PIECES` segments is split in rounds of equal parts instead (faster where
the polynomial runs wild).  The keys are shared by the channels: a segment must be
within tolerance on every channel.  More than :data:`MAX_KEYS` keys are refused
(naming ``tolerance``).
Through at most 4 keys the polynomial is a cubic and is written exactly.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..checks import one_of, parameters, real_array, real_number
from ..errors import InvalidParameterError
from ..messages import Message
from ..paths.families import LAGRANGE_MAX_POINTS, LAGRANGE_WARN_POINTS
from ..registry import did_you_mean
from .families import KeyFamily, key_family

Array = NDArray[np.float64]

#: End conditions of :func:`bezier_keys` (see the module).
ENDS = ("natural", "clamped", "extrapolate", "not-a-knot")
#: Frames are at most this far from 0 (Blender's own limit is about 1e6).
FRAME_LIMIT = 1e9
#: Neighbouring keys are at least this many frames apart.
MIN_FRAME_STEP = 1e-6
#: Values are at most this large (slopes and squares stay far from overflow).
VALUE_LIMIT = 1e30
#: Points per segment at which a Lagrange approximation's error is measured.
SAMPLES_PER_SEGMENT = 32
#: Lagrange segments are accepted this fraction inside the tolerance (the sampled error
#: is refined to about 1e-5 of itself; this keeps the error between samples within).
TOLERANCE_MARGIN = 1e-3
#: Steps of the search for the longest segment within tolerance (it stops at 1 %)...
SEARCH_STEPS = 48
#: ... and at most this many keys written for Lagrange (else a warning says what was reached).
MAX_KEYS = 2_000
#: Intervals needing more Lagrange segments than this (by the ``h**4`` law) are split
#: in rounds of equal parts rather than greedily (fast where the polynomial runs wild).
GREEDY_PIECES = 32

#: The ``key_params`` each family takes.
KEY_PARAMS: dict[str, tuple[str, ...]] = {
    "catmull-rom": ("tension", "start_slope", "end_slope"),
    "kochanek-bartels": ("tension", "continuity", "bias", "start_slope", "end_slope"),
    "natural-cubic": ("start_slope", "end_slope"),
    "parabolic": ("start_slope", "end_slope"),
    "hermite": ("slopes", "slopes_in", "slopes_out"),
    "bspline": (),
    "lagrange": (),
    "linear": (),
}
_LOCAL = ("catmull-rom", "kochanek-bartels", "parabolic")


@dataclasses.dataclass(frozen=True, eq=False)
class BezierKeys:
    """Bézier keys to write on ``c`` F-Curves keyed at the same frames.

    Attributes
    ----------
    co : ndarray, shape (k, c, 2)
        Each key's (frame, value), per channel.
    handle_left, handle_right : ndarray, shape (k, c, 2)
        Its handles as (frame, value): a third of the interval before (after) the key
        in time, on the family's slope there.  Write them as free handles where the
        two slopes differ (:attr:`aligned` False), aligned (or free) elsewhere.
    exact : bool
        Whether Blender's curve through these keys is the family's curve exactly (to
        rounding): true for every family but Lagrange through more than 4 keys.
    max_error : float
        The largest difference from the family's curve, in value units, measured on a
        dense sample (0 when exact by construction).
    messages : list of Message
        What the user should know (keys moved, keys added, oscillation...).
    inserted : ndarray of bool, shape (k,)
        Keys added between the given ones (Lagrange); the others are the given keys
        (moved, for the B-spline).
    changed : bool
        False when there was nothing to interpolate (fewer than 2 keys): the keys
        came back as they were and need not be written.
    """

    co: Array
    handle_left: Array
    handle_right: Array
    exact: bool
    max_error: float
    messages: list[Message]
    inserted: NDArray[np.bool_]
    changed: bool = True

    @property
    def frames(self) -> Array:
        """The keys' frames, shape (k,) (the same for every channel)."""
        return self.co[:, 0, 0] if self.co.shape[1] else np.zeros(len(self.co))

    def slopes(self) -> tuple[Array, Array]:
        """The slopes (value per frame) the handles give at each key, incoming and
        outgoing, each shape (k, c)."""
        with np.errstate(divide="ignore", invalid="ignore"):
            left = (self.co[..., 1] - self.handle_left[..., 1]) / (self.co[..., 0] - self.handle_left[..., 0])
            right = (self.handle_right[..., 1] - self.co[..., 1]) / (self.handle_right[..., 0] - self.co[..., 0])
        return np.nan_to_num(left), np.nan_to_num(right)

    @property
    def aligned(self) -> NDArray[np.bool_]:
        """Whether the two slopes at a key agree (to rounding), shape (k, c)."""
        left, right = self.slopes()
        scale = np.maximum(np.abs(left), np.abs(right))
        return np.abs(left - right) <= 1e-9 * scale + 1e-300


# ---------------------------------------------------------------------------- checks
def check_keys(frames: ArrayLike, values: ArrayLike) -> tuple[Array, Array]:
    """Frames (n,) and values (n,) or (n, c) as float64 arrays ``t`` (n,) and ``y`` (n, c).

    Raises
    ------
    InvalidParameterError
        Not finite numbers of those shapes, a value beyond :data:`VALUE_LIMIT` or a
        frame beyond :data:`FRAME_LIMIT`, or frames not strictly increasing (at least
        :data:`MIN_FRAME_STEP` apart); the message names the argument and the key.
    """
    t = real_array(frames, "frames", ndim=1, expected="(n,)")
    y = real_array(values, "values")
    if y.ndim == 1:
        y = y[:, None]
    if y.ndim != 2:
        raise InvalidParameterError(
            f"`values` must have shape (n,) or (n, c) (c channels keyed at the same frames), got {y.shape}.", "values"
        )
    if len(y) != len(t):
        raise InvalidParameterError(
            f"`values` must have one row per frame ({len(t)} in `frames`), got {len(y)}.", "values"
        )
    if t.size and np.abs(t).max() > FRAME_LIMIT:
        i = int(np.argmax(np.abs(t)))
        raise InvalidParameterError(f"`frames` must be at most {FRAME_LIMIT:g} in size, got {t[i]:g} at index {i}.", "frames")
    if y.size and np.abs(y).max() > VALUE_LIMIT:
        ki, kj = (int(k) for k in np.unravel_index(int(np.argmax(np.abs(y))), y.shape))
        raise InvalidParameterError(
            f"`values` must be at most {VALUE_LIMIT:g} in size, got {y[ki, kj]:g} at key {ki} (channel {kj}).",
            "values",
        )
    step = np.diff(t)
    bad = np.flatnonzero(~(step >= MIN_FRAME_STEP))
    if bad.size:
        i = int(bad[0]) + 1
        how = "repeats" if t[i] == t[i - 1] else ("comes before" if t[i] < t[i - 1] else "is too close to")
        raise InvalidParameterError(
            f"`frames` must be strictly increasing (at least {MIN_FRAME_STEP:g} apart): frame {t[i]:g} at index {i} "
            f"{how} frame {t[i - 1]:g} at index {i - 1}.",
            "frames",
        )
    return t, y


def _key_text(t: Array, i: int, j: int, c: int) -> str:
    return f"key {i} (frame {t[i]:g}" + (f", channel {j})" if c > 1 else ")")


def per_key(value: object, name: str, t: Array, c: int, unit_range: bool = False) -> Array:
    """A value given for all keys, per key (n,), or per key and channel (n, c) (or (1, c)
    per channel), as shape (n, c); ``unit_range`` refuses values outside [-1, 1],
    naming the key."""
    n = len(t)
    a = real_array(value, name)
    if a.ndim == 1:
        if a.shape != (n,):
            raise InvalidParameterError(
                f"`{name}` must be one number, one per key ({n}), or one per key and channel ({n}, {c}); "
                f"got shape {a.shape}.",
                name,
            )
        a = a[:, None]
    elif a.ndim > 2 or (a.ndim == 2 and (a.shape[0] not in (1, n) or a.shape[1] not in (1, c))):
        raise InvalidParameterError(
            f"`{name}` must be one number, one per key ({n}), or one per key and channel ({n}, {c}); "
            f"got shape {a.shape}.",
            name,
        )
    out = np.array(np.broadcast_to(a, (n, c)), dtype=np.float64)
    if unit_range:
        outside = np.abs(out) > 1.0
        if outside.any():
            i, j = (int(k) for k in np.argwhere(outside)[0])
            raise InvalidParameterError(
                f"`{name}` of {_key_text(t, i, j, c)} is {out[i, j]:g}; it must be between -1 and 1.", name
            )
    elif out.size and np.abs(out).max() > VALUE_LIMIT:
        raise InvalidParameterError(f"`{name}` must be at most {VALUE_LIMIT:g} in size.", name)
    return out


def per_channel(value: object, name: str, c: int) -> Array:
    """A number, or one per channel (c,), as shape (c,)."""
    a = real_array(value, name)
    if a.ndim > 1 or (a.ndim == 1 and a.shape != (c,)):
        raise InvalidParameterError(f"`{name}` must be a number or one per channel ({c}), got shape {a.shape}.", name)
    if a.size and np.abs(a).max() > VALUE_LIMIT:
        raise InvalidParameterError(f"`{name}` must be at most {VALUE_LIMIT:g} in size.", name)
    return np.array(np.broadcast_to(a, (c,)), dtype=np.float64)


def check_key_params(key_params: object, family: KeyFamily, ends: str) -> dict[str, object]:
    """``key_params`` as a dict, every name one the family takes (the closest suggested)."""
    if key_params is None:
        return {}
    if not isinstance(key_params, Mapping):
        raise InvalidParameterError(
            f"`key_params` must be a mapping of names to values (e.g. {{'tension': [...]}}), got "
            f"{type(key_params).__name__}.",
            "key_params",
        )
    allowed = KEY_PARAMS[family.name]
    out: dict[str, object] = {}
    for key, value in key_params.items():
        if key not in allowed:
            takes = ", ".join(allowed) if allowed else "none"
            hint = did_you_mean(str(key), allowed, "key parameters") if allowed else ""
            raise InvalidParameterError(
                f"`key_params`: key family {family.name!r} takes no {key!r}{hint} (it takes {takes}).", "key_params"
            )
        if key in ("start_slope", "end_slope") and ends != "clamped":
            raise InvalidParameterError(
                f"`key_params`: {key!r} is the slope of clamped ends; it needs ends='clamped', not {ends!r}.",
                "key_params",
            )
        out[str(key)] = value
    return out


# ---------------------------------------------------------------------------- slopes
def _tridiagonal(lower: list[float], diag: list[float], upper: list[float], rhs: Array) -> Array:
    """Thomas algorithm for a diagonally dominant system, ``rhs`` shape (N, c): the
    coefficients are scalars (the frames are shared), the right-hand sides vectors."""
    n = len(diag)
    cp = [0.0] * n
    dp = np.empty_like(rhs)
    cp[0] = upper[0] / diag[0]
    dp[0] = rhs[0] / diag[0]
    for i in range(1, n):
        denom = diag[i] - lower[i] * cp[i - 1]
        cp[i] = upper[i] / denom
        dp[i] = (rhs[i] - lower[i] * dp[i - 1]) / denom
    x = np.empty_like(rhs)
    x[-1] = dp[-1]
    for i in range(n - 2, -1, -1):
        x[i] = dp[i] - cp[i] * x[i + 1]
    return x


def _parabola_end_slopes(dt: Array, d: Array) -> tuple[Array, Array]:
    """Slopes at the first and last key of the parabolas through the three end keys
    (the chord slope through two keys), each shape (c,)."""
    if len(dt) < 2:
        return d[0], d[-1]
    first = d[0] - (d[1] - d[0]) * dt[0] / (dt[0] + dt[1])
    last = d[-1] + (d[-1] - d[-2]) * dt[-1] / (dt[-2] + dt[-1])
    return first, last


def natural_cubic_slopes(t: Array, y: Array, ends: str, start: Array, end: Array) -> Array:
    """Slopes (n, c) of the C2 cubic spline in time through ``(t, y)``.

    Interior rows ``h[i] m[i-1] + 2 (h[i-1] + h[i]) m[i] + h[i-1] m[i+1] = 3 (h[i] d[i-1] + h[i-1] d[i])``
    (``h`` the frame steps, ``d`` the chord slopes); end rows by ``ends``.  Not-a-knot's
    end rows (scipy's) are combined with their neighbours so the system stays
    diagonally dominant for the elimination without pivoting.
    """
    n, c = y.shape
    h = np.diff(t)
    d = np.diff(y, axis=0) / h[:, None]
    if n == 2:
        if ends == "clamped":
            return np.stack([start, end])
        return np.stack([d[0], d[0]])
    if ends == "not-a-knot" and n == 3:
        first, last = _parabola_end_slopes(h, d)
        middle = (d[0] * h[1] + d[1] * h[0]) / (h[0] + h[1])
        return np.stack([first, middle, last])
    if ends == "extrapolate":
        ends, start, end = "clamped", d[0], d[-1]
    hl = h.tolist()
    lower = [0.0] + hl[1:] + [0.0]  # coefficient of m[i-1] in row i
    diag = [0.0] + [2.0 * (a + b) for a, b in zip(hl[:-1], hl[1:])] + [0.0]
    upper = [0.0] + hl[:-1] + [0.0]  # coefficient of m[i+1]
    rhs = np.empty((n, c))
    rhs[1:-1] = 3.0 * (h[1:, None] * d[:-1] + h[:-1, None] * d[1:])
    if ends == "natural":
        diag[0], upper[0], rhs[0] = 2.0, 1.0, 3.0 * d[0]
        diag[-1], lower[-1], rhs[-1] = 2.0, 1.0, 3.0 * d[-1]
        return _tridiagonal(lower, diag, upper, rhs)
    if ends == "clamped":
        diag[0], upper[0], rhs[0] = 1.0, 0.0, start
        diag[-1], lower[-1], rhs[-1] = 1.0, 0.0, end
        return _tridiagonal(lower, diag, upper, rhs)
    # not-a-knot, n >= 4: row 0 is h1 m0 + (h0 + h1) m1 = b0 (scipy's); subtracting it from
    # row 1 leaves (h0 + h1) m1 + h0 m2 = r1 - b0, and likewise at the end.
    h0, h1 = hl[0], hl[1]
    s0 = h0 + h1
    b0 = ((h0 + 2.0 * s0) * h1 * d[0] + h0 * h0 * d[1]) / s0
    ha, hb = hl[-2], hl[-1]
    s1 = ha + hb
    b1 = (hb * hb * d[-2] + (2.0 * s1 + hb) * ha * d[-1]) / s1
    lo, di, up = lower[1:-1], diag[1:-1], upper[1:-1]
    r = rhs[1:-1].copy()
    di[0], r[0] = s0, r[0] - b0
    di[-1], r[-1] = s1, r[-1] - b1
    lo[0], up[-1] = 0.0, 0.0
    inner = _tridiagonal(lo, di, up, r)
    m = np.empty((n, c))
    m[1:-1] = inner
    m[0] = (b0 - s0 * inner[0]) / h1
    m[-1] = (b1 - s1 * inner[-1]) / ha
    return m


def local_slopes(
    t: Array, y: Array, name: str, ends: str, tcb: dict[str, Array], start: Array, end: Array
) -> tuple[Array, Array]:
    """Incoming and outgoing slopes (n, c) of Catmull-Rom, Kochanek-Bartels (uneven
    spacing by Kochanek & Bartels 1984, see :mod:`.families`) or parabolic blending."""
    n, c = y.shape
    dt = np.diff(t)
    dy = np.diff(y, axis=0)
    d = dy / dt[:, None]
    m_in = np.empty((n, c))
    m_out = np.empty((n, c))
    ten, con, bia = tcb["tension"], tcb["continuity"], tcb["bias"]
    a = (1 - ten) * (1 + con) * (1 + bia)
    b = (1 - ten) * (1 - con) * (1 - bia)
    if n > 2:
        span = (dt[:-1] + dt[1:])[:, None]
        if name == "parabolic":
            m = (d[:-1] * dt[1:, None] + d[1:] * dt[:-1, None]) / span
            m_in[1:-1] = m_out[1:-1] = m
        else:
            cc = (1 - ten) * (1 - con) * (1 + bia)
            dd = (1 - ten) * (1 + con) * (1 - bia)
            m_out[1:-1] = (a[1:-1] * dy[:-1] + b[1:-1] * dy[1:]) / span
            m_in[1:-1] = (cc[1:-1] * dy[:-1] + dd[1:-1] * dy[1:]) / span
    if ends == "natural":
        if n == 2:
            first, last = d[0], d[0]
        else:
            first = (3.0 * d[0] - m_in[1]) / 2.0
            last = (3.0 * d[-1] - m_out[-2]) / 2.0
    elif ends == "clamped":
        first, last = start, end
    elif ends == "extrapolate":
        if name == "parabolic":
            first, last = d[0], d[-1]
        else:  # the phantom key's chord equals the end chord: (a + b) / 2 of the end key
            first = (a[0] + b[0]) / 2.0 * d[0]
            cc = (1 - ten[-1]) * (1 - con[-1]) * (1 + bia[-1])
            dd = (1 - ten[-1]) * (1 + con[-1]) * (1 - bia[-1])
            last = (cc + dd) / 2.0 * d[-1]
    else:  # not-a-knot: the end parabolas
        first, last = _parabola_end_slopes(dt, d)
    m_in[0] = m_out[0] = first
    m_in[-1] = m_out[-1] = last
    return m_in, m_out


# ---------------------------------------------------------------------------- Lagrange
class LagrangeKeys:
    """The polynomial through keys ``(t, y)`` (n <= :data:`LAGRANGE_MAX_POINTS`), every
    channel, in barycentric form on the frames mapped to [0, 1]; exact values and
    slopes (per frame) anywhere."""

    def __init__(self, t: Array, y: Array) -> None:
        self.t0, self.span = float(t[0]), float(t[-1] - t[0])
        x = (t - self.t0) / self.span
        diff = x[:, None] - x[None, :]
        np.fill_diagonal(diff, 1.0)
        with np.errstate(all="ignore"):  # judged below
            w = 1.0 / diff.prod(axis=1)
            w = w / np.abs(w).max()
            dmat = (w[None, :] / w[:, None]) / diff
        np.fill_diagonal(dmat, 0.0)
        np.fill_diagonal(dmat, -dmat.sum(axis=1))
        slopes = dmat @ y / self.span
        if not (np.isfinite(w).all() and np.isfinite(slopes).all()):
            raise InvalidParameterError(
                "`frames` are too unevenly spaced for one polynomial: its barycentric weights overflow.", "frames"
            )
        self.x, self.w, self.values, self.node_slopes = x, w, y, slopes

    def _barycentric(self, tq: Array, f: Array) -> Array:
        xq = (tq.ravel() - self.t0) / self.span
        dx = xq[:, None] - self.x[None, :]
        exact = np.abs(dx) < 1e-14
        dx[exact] = 1.0
        k = self.w[None, :] / dx
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):  # rows at a node are replaced below
            out = (k @ f) / k.sum(axis=1)[:, None]
        hit = exact.any(axis=1)
        out[hit] = f[np.argmax(exact[hit], axis=1)]
        return out.reshape(tq.shape + (f.shape[1],))

    def value(self, tq: Array) -> Array:
        """Values at frames ``tq`` (...), shape (..., c)."""
        return self._barycentric(tq, self.values)

    def slope(self, tq: Array) -> Array:
        """Slopes (value per frame) at frames ``tq`` (...), shape (..., c)."""
        return self._barycentric(tq, self.node_slopes)


def _hermite_basis(u: Array) -> Array:
    """The cubic Hermite basis at ``u`` (s,), shape (s, 4): value and step-scaled
    slope at the start, value and step-scaled slope at the end."""
    u2, u3 = u * u, u * u * u
    return np.stack([2 * u3 - 3 * u2 + 1, u3 - 2 * u2 + u, -2 * u3 + 3 * u2, u3 - u2], axis=1)


def _segment_errors(poly: LagrangeKeys, a: Array, b: Array) -> Array:
    """The largest difference (every channel) between the polynomial and the Hermite
    segment with its exact end values and slopes, on each interval [a, b] (p,).

    Measured at :data:`SAMPLES_PER_SEGMENT` points inside each interval; the largest
    sample is refined by the vertex of the parabola through it and its neighbours,
    so a peak between samples is not missed.
    """
    u = np.linspace(0.0, 1.0, SAMPLES_PER_SEGMENT + 2)
    h = b - a
    ends = np.concatenate([a, b])
    yv, mv = poly.value(ends), poly.slope(ends)
    p = len(a)
    coeffs = np.stack([yv[:p], h[:, None] * mv[:p], yv[p:], h[:, None] * mv[p:]], axis=1)  # (p, 4, c)
    approx = np.matmul(_hermite_basis(u)[None], coeffs)  # (p, s, c)
    tq = a[:, None] + u[None, :] * h[:, None]
    diff = poly.value(tq) - approx
    flat = np.abs(diff).reshape(p, -1)
    at = np.argmax(flat, axis=1)
    j, ch = np.divmod(at, diff.shape[2])
    j = np.clip(j, 1, len(u) - 2)
    rows = np.arange(p)
    fm, f0, fp = diff[rows, j - 1, ch], diff[rows, j, ch], diff[rows, j + 1, ch]
    curve = fp - 2 * f0 + fm
    with np.errstate(divide="ignore", invalid="ignore"):
        peak = np.where(curve * f0 < 0, f0 - (fp - fm) ** 2 / (8 * curve), f0)
    err: Array = np.maximum(flat[rows, at], np.minimum(np.abs(np.nan_to_num(peak)), 2 * np.abs(f0)))
    return err


def _longest_pieces(
    poly: LagrangeKeys, a: Array, rest: Array, err: Array, tolerance: float
) -> tuple[Array, Array, NDArray[np.bool_]]:
    """For segments starting at ``a`` whose remaining length ``rest`` is out of
    tolerance (error ``err``), the longest length within tolerance (to 1 %): the
    Hermite error's ``h**4`` law, safeguarded by bisection in the bracket [longest
    within, shortest beyond].  Returns the lengths, their errors, and which reached
    the tolerance at all (not when it is below the values' rounding)."""
    good = np.zeros_like(a)
    good_err = np.zeros_like(a)
    bad = rest.copy()
    h = rest * np.clip((0.98 * tolerance / err) ** 0.25, 0.02, 0.98)
    for _ in range(SEARCH_STEPS):
        e = _segment_errors(poly, a, a + h)
        within = e <= tolerance
        good_err = np.where(within & (h > good), e, good_err)
        good = np.where(within, np.maximum(good, h), good)
        bad = np.where(within, bad, np.minimum(bad, h))
        if np.all((good > 0) & (bad - good <= 0.01 * bad)):
            break
        with np.errstate(divide="ignore", over="ignore"):
            guess = h * (0.99 * tolerance / np.maximum(e, 1e-300)) ** 0.25
        inside = (guess > good) & (guess < bad)
        h = np.where(inside, guess, np.where(good > 0, 0.5 * (good + bad), 0.5 * bad))
    reached = good > 0
    return np.where(reached, good, h), np.where(reached, good_err, e), reached


def _subdivide(poly: LagrangeKeys, a: Array, b: Array, limit: float, room: int) -> tuple[Array, bool, bool]:
    """Frames added inside the intervals [a, b] so that every segment is within
    ``limit``: rounds in which each segment out of it is split into the equal parts the
    ``h**4`` law predicts (at least 2); also whether ``room`` keys ran out first, and
    whether the limit was reached (not when it is below the values' rounding)."""
    added: list[Array] = []
    count = 0
    for _ in range(SEARCH_STEPS):
        err = _segment_errors(poly, a, b)
        out = err > limit
        if not out.any():
            return np.concatenate(added) if added else np.zeros(0), False, True
        a, b, err = a[out], b[out], err[out]
        parts = np.clip(np.ceil((err / limit) ** 0.25), 2, 64).astype(np.int64)
        count += int(parts.sum()) - len(parts)
        if count > room:
            return np.concatenate(added) if added else np.zeros(0), True, False
        owner = np.repeat(np.arange(len(a)), parts)
        j = np.arange(int(parts.sum())) - np.repeat(np.cumsum(parts) - parts, parts)
        width = (b - a)[owner] / parts[owner]
        na = a[owner] + j * width
        b = np.where(j == parts[owner] - 1, b[owner], na + width)
        a = na
        added.append(na[j > 0])
    return np.concatenate(added) if added else np.zeros(0), False, False


def lagrange_breaks(poly: LagrangeKeys, t: Array, tolerance: float) -> tuple[Array, float, list[Message]]:
    """The frames of the keys (given and added) whose Hermite segments stay within
    ``tolerance`` of the polynomial, the largest error measured, and messages.

    Each interval between given keys is covered greedily, every segment as long as the
    tolerance allows (:func:`_longest_pieces`), which needs the fewest segments when a
    longer segment is never more accurate than a shorter one; if the same number of
    equal parts is within tolerance too, those are taken instead (evenly spaced keys).
    Intervals that need more than :data:`GREEDY_PIECES` segments are split in rounds
    of the equal parts the ``h**4`` law predicts instead.  Segments are accepted a
    little inside the tolerance (:data:`TOLERANCE_MARGIN`), so the error between the
    sampled points stays within it too.

    Raises
    ------
    InvalidParameterError
        More than :data:`MAX_KEYS` keys would be needed (naming ``tolerance``).
    """
    limit = tolerance * (1.0 - TOLERANCE_MARGIN)
    p = len(t) - 1
    start, end = t[:-1].copy(), t[1:]
    estimate = np.ceil(np.clip(_segment_errors(poly, t[:-1], t[1:]) / limit, 1.0, 1e300) ** 0.25)
    if len(t) + float(estimate.sum()) > MAX_KEYS:
        raise InvalidParameterError(
            f"`tolerance`: the Lagrange polynomial through these {len(t)} keys oscillates so far between them that "
            f"about {float(estimate.sum()):.3g} keys would be needed to stay within {tolerance:g} of it (at most "
            f"{MAX_KEYS}); use natural-cubic or catmull-rom, fewer keys, or a larger tolerance.",
            "tolerance",
        )
    cuts: list[Array] = []
    pieces = np.zeros(p, dtype=np.int64)
    messages: list[Message] = []
    unreached = stopped = False
    wild = np.flatnonzero(estimate > GREEDY_PIECES)
    if wild.size:
        more, stopped, wild_reached = _subdivide(poly, t[:-1][wild], end[wild], limit, MAX_KEYS - len(t))
        unreached = not wild_reached
        cuts.append(more)
    active = np.flatnonzero(estimate <= GREEDY_PIECES)
    while active.size:
        a = start[active]
        err = _segment_errors(poly, a, end[active])
        pieces[active] += 1
        whole = err <= limit
        active, a, err = active[~whole], a[~whole], err[~whole]
        if not active.size:
            break
        if len(t) + int(pieces.sum()) + sum(len(c) for c in cuts[:1] if wild.size) > MAX_KEYS:
            stopped = True
            break
        h, _, reached = _longest_pieces(poly, a, end[active] - a, err, limit)
        unreached |= not reached.all()
        start[active] = a + h
        cuts.append(a + h)
    frames = np.concatenate([t] + cuts)
    # Equal parts where they do as well: the same number of keys, evenly spaced.
    split = np.flatnonzero(pieces > 1)
    if split.size and not stopped:
        parts = pieces[split]
        owner = np.repeat(split, parts)
        j = np.arange(int(parts.sum())) - np.repeat(np.cumsum(parts) - parts, parts)
        width = (end - t[:-1])[owner] / pieces[owner]
        a = t[:-1][owner] + j * width
        b = np.where(j == pieces[owner] - 1, end[owner], a + width)
        even = np.zeros(p, dtype=bool)
        even[split] = True
        np.logical_and.at(even, owner, _segment_errors(poly, a, b) <= limit)
        interval = np.clip(np.searchsorted(t, frames, side="right") - 1, 0, p - 1)
        keep = np.ones(len(frames), dtype=bool)
        keep[len(t):] = ~even[interval[len(t):]]
        frames = np.concatenate([frames[keep], a[even[owner] & (j > 0)]])
    frames = np.unique(frames)
    worst = float(_segment_errors(poly, frames[:-1], frames[1:]).max())
    if stopped:
        messages.append(Message.warning(
            f"Lagrange: stopped at {MAX_KEYS} keys before reaching the tolerance {tolerance:g}; the largest error is "
            f"{worst:.3g}."
        ))
    elif unreached and worst > tolerance:
        messages.append(Message.warning(
            f"Lagrange: the tolerance {tolerance:g} is below the values' rounding in places; the largest error is "
            f"{worst:.3g}."
        ))
    return frames, worst, messages


# ---------------------------------------------------------------------------- assembling
def hermite_keys(t: Array, y: Array, m_in: Array, m_out: Array) -> tuple[Array, Array, Array]:
    """Keys and handles (k, c, 2) of Hermite segments: handles at thirds of each
    interval, on the slope; the end handles continue the end slopes."""
    n, c = y.shape
    dt = np.diff(t)
    after = np.append(dt, dt[-1])[:, None] / 3.0  # the interval after each key (the last: before it)
    before = np.insert(dt, 0, dt[0])[:, None] / 3.0
    tt = np.broadcast_to(t[:, None], (n, c))
    co = np.stack([tt, y], axis=-1)
    right = np.stack([tt + after, y + m_out * after], axis=-1)
    left = np.stack([tt - before, y - m_in * before], axis=-1)
    return co, left, right


def bspline_keys(t: Array, y: Array) -> tuple[Array, Array, Array]:
    """Joints and handles (n, c, 2) of the uniform cubic B-spline with the keys (frame,
    value) as control points and reflected phantom end points."""
    n, c = y.shape
    p = np.stack([np.broadcast_to(t[:, None], (n, c)), y], axis=-1)  # (n, c, 2)
    q = np.concatenate([2 * p[:1] - p[1:2], p, 2 * p[-1:] - p[-2:-1]])  # (n + 2, c, 2)
    co = (q[:-2] + 4 * q[1:-1] + q[2:]) / 6.0
    co[0], co[-1] = p[0], p[-1]  # exact: (2P0 - P1 + 4P0 + P1) / 6 = P0
    b1 = (2 * p[:-1] + p[1:]) / 3.0  # right handle of joint i (segment i)
    b2 = (p[:-1] + 2 * p[1:]) / 3.0  # left handle of joint i + 1
    right = np.concatenate([b1, 2 * co[-1:] - b2[-1:]])
    left = np.concatenate([2 * co[:1] - b1[:1], b2])
    return co, left, right


def _unchanged(t: Array, y: Array, family: KeyFamily) -> BezierKeys:
    n, c = y.shape
    co = np.stack([np.broadcast_to(t[:, None], (n, c)), y], axis=-1)
    what = "no keys" if n == 0 else f"1 key (frame {t[0]:g})"
    return BezierKeys(
        co, co.copy(), co.copy(), True, 0.0,
        [Message.warning(f"`values` has {what}: nothing to interpolate by {family.name!r}; the keys are unchanged.")],
        np.zeros(n, dtype=bool), changed=False,
    )


def bezier_keys(
    frames: ArrayLike,
    values: ArrayLike,
    family: KeyFamily | str,
    ends: str = "natural",
    tolerance: float = 1e-4,
    key_params: Mapping[str, object] | None = None,
) -> BezierKeys:
    """The Blender Bézier keys that reproduce ``family`` through keys ``(frames, values)``.

    Parameters
    ----------
    frames : array_like, shape (n,)
        Strictly increasing, finite, at least :data:`MIN_FRAME_STEP` apart.
    values : array_like, shape (n,) or (n, c)
        The keys' values, one column per channel (c channels keyed at the same
        frames; (n,) is one channel).
    family : KeyFamily or str
        The interpolation family and its parameters (text is read by
        :data:`~.families.KEY_FAMILIES`: ``"kochanek-bartels:tension=0.5"``).
    ends : {"natural", "clamped", "extrapolate", "not-a-knot"}
        End conditions (see the module).
    tolerance : float
        Largest error allowed (value units) where the family is not a cubic
        (Lagrange); > 0.
    key_params : mapping, optional
        Values per key (shape (n,)), per key and channel ((n, c); (1, c) per channel)
        or for all (a number): ``tension``, ``continuity``, ``bias`` (each in [-1, 1];
        replacing the family's own), Hermite ``slopes`` (value per frame; or
        ``slopes_in`` and ``slopes_out`` for different slopes on each side), and with
        clamped ends ``start_slope`` and ``end_slope`` (a number or one per channel;
        default 0).  :data:`KEY_PARAMS` lists what each family takes.

    Returns
    -------
    BezierKeys
        ``co``, ``handle_left``, ``handle_right`` of shape (k, c, 2) as (frame,
        value): ``k = n`` but for Lagrange (keys added between the given ones).

    Raises
    ------
    InvalidParameterError
        Bad frames or values (see :func:`check_keys`), an unknown family or ``ends``
        (or ``ends`` the family does not take), ``tolerance`` not > 0, a key parameter
        the family does not take, of the wrong shape, or (TCB) outside [-1, 1],
        naming the parameter and the key; Lagrange through more than
        :data:`~..paths.families.LAGRANGE_MAX_POINTS` keys; Hermite without slopes.
    """
    fam = key_family(family)
    ends = one_of(ends, "ends", ENDS)
    tol = real_number(tolerance, "tolerance")
    if tol <= 0:
        raise InvalidParameterError(f"`tolerance` must be greater than 0, got {tol:g}.", "tolerance")
    t, y = check_keys(frames, values)
    params = check_key_params(key_params, fam, ends)
    n, c = y.shape
    if fam.name == "bspline" and ends not in ("natural", "extrapolate"):
        raise InvalidParameterError(
            f"`ends`: the bspline family's ends are its reflected end control points ('natural' or "
            f"'extrapolate'), not {ends!r}.",
            "ends",
        )
    if fam.name == "hermite" and "slopes" not in params and not ("slopes_in" in params and "slopes_out" in params):
        raise InvalidParameterError(
            "`key_params`: the hermite family needs the slope at each key, key_params['slopes'] (value per frame; "
            "or 'slopes_in' and 'slopes_out').",
            "key_params",
        )
    if fam.name == "lagrange" and n > LAGRANGE_MAX_POINTS:
        raise InvalidParameterError(
            f"`values`: Lagrange interpolation through {n} keys is numerically meaningless (limit "
            f"{LAGRANGE_MAX_POINTS}); use natural-cubic or catmull-rom.",
            "values",
        )
    if n < 2:
        return _unchanged(t, y, fam)
    start = per_channel(params.get("start_slope", 0.0), "start_slope", c)
    end = per_channel(params.get("end_slope", 0.0), "end_slope", c)
    messages: list[Message] = []
    inserted = np.zeros(n, dtype=bool)
    exact, max_error = True, 0.0
    if fam.name == "bspline":
        co, left, right = bspline_keys(t, y)
        moved_frames = float(np.abs(co[:, 0, 0] - t).max())
        moved_values = float(np.abs(co[..., 1] - y).max())
        scale = max(float(np.abs(y).max()), 1e-300)
        if moved_values > 1e-12 * scale or moved_frames > 1e-12 * max(float(np.abs(t).max()), 1.0):
            messages.append(Message.warning(
                "bspline approximates the keys: the curve no longer passes through them. The keys written are its "
                f"segment joints: they moved by up to {moved_values:.4g} in value"
                + (f" and {moved_frames:.4g} frames (the keys are unevenly spaced)." if moved_frames > 1e-9 else
                   " (their frames are kept: the keys are evenly spaced).")
            ))
        return BezierKeys(co, left, right, True, 0.0, messages, inserted)
    if fam.name == "lagrange":
        poly = LagrangeKeys(t, y)
        if n > LAGRANGE_WARN_POINTS:
            messages.append(Message.warning(
                f"Lagrange interpolation through {n} keys oscillates between them (one polynomial of degree "
                f"{n - 1}); natural-cubic or catmull-rom follow the keys more faithfully."
            ))
        if n <= 4:
            tk = t
            max_error = float(_segment_errors(poly, t[:-1], t[1:]).max())
        else:
            tk, max_error, more = lagrange_breaks(poly, t, tol)
            messages += more
            exact = False
            inserted = ~np.isin(tk, t)
            if inserted.any():
                messages.append(Message.info(
                    f"Lagrange: {len(tk)} keys written for {n} ({int(inserted.sum())} added) so that the curve stays "
                    f"within {tol:g} of the polynomial (largest error {max_error:.3g})."
                ))
        yk = poly.value(tk)
        yk[~inserted] = y
        mk = poly.slope(tk)
        co, left, right = hermite_keys(tk, yk, mk, mk)
        return BezierKeys(co, left, right, exact, max_error, messages, inserted)
    if fam.name == "linear":
        d = np.diff(y, axis=0) / np.diff(t)[:, None]
        m_in = np.concatenate([d[:1], d])
        m_out = np.concatenate([d, d[-1:]])
    elif fam.name == "hermite":
        both = params.get("slopes")
        m_in = per_key(params.get("slopes_in", both), "slopes_in" if "slopes_in" in params else "slopes", t, c)
        m_out = per_key(params.get("slopes_out", both), "slopes_out" if "slopes_out" in params else "slopes", t, c)
    elif fam.name == "natural-cubic":
        m_in = m_out = natural_cubic_slopes(t, y, ends, start, end)
    else:
        tcb = {
            name: per_key(params.get(name, fam.value(name)), name, t, c, unit_range=True)
            for name in ("tension", "continuity", "bias")
        }
        m_in, m_out = local_slopes(t, y, fam.name, ends, tcb, start, end)
    if n == 2:
        d = (y[1] - y[0]) / (t[1] - t[0])
        if np.allclose(m_in, d, rtol=1e-12, atol=0) and np.allclose(m_out, d, rtol=1e-12, atol=0):
            messages.append(Message.info(
                f"Only 2 keys: {fam.name!r} gives the straight line between them."
            ))
    if fam.name == "kochanek-bartels" and n > 2:
        broken = ~np.isclose(m_in[1:-1], m_out[1:-1], rtol=1e-12, atol=0)
        if broken.any():
            keys = np.flatnonzero(broken.any(axis=1)) + 1
            messages.append(Message.info(
                f"Kochanek-Bartels: continuity makes the incoming and outgoing slopes differ at {len(keys)} key(s) "
                f"(first at frame {t[keys[0]]:g}): they are written with free handles."
            ))
    co, left, right = hermite_keys(t, y, m_in, m_out)
    return BezierKeys(co, left, right, exact, max_error, messages, inserted)


# ---------------------------------------------------------------------------- evaluation
def _correct_bezpart(v1: Array, v2: Array, v3: Array, v4: Array) -> tuple[Array, Array]:
    """Blender's ``BKE_fcurve_correct_bezpart``: handles whose lengths in time add up to
    more than the interval are shortened in proportion."""
    h1 = v1 - v2
    h2 = v4 - v3
    length = v4[..., 0] - v1[..., 0]
    total = np.abs(h1[..., 0]) + np.abs(h2[..., 0])
    over = (total > length) & (total > 0)
    fac = np.where(over, length / np.where(over, total, 1.0), 1.0)[..., None]
    return np.where(over[..., None], v1 - fac * h1, v2), np.where(over[..., None], v4 - fac * h2, v3)


def _solve_x(x1: Array, x2: Array, f: Array) -> Array:
    """``u`` in [0, 1] with ``3 x1 (1-u)^2 u + 3 x2 (1-u) u^2 + u^3 = f`` (the segment's
    time, normalised to [0, 1]): Newton's method safeguarded by bisection."""
    u = f.copy()
    lo = np.zeros_like(f)
    hi = np.ones_like(f)
    for _ in range(80):
        v = 1.0 - u
        g = 3 * x1 * v * v * u + 3 * x2 * v * u * u + u * u * u - f
        dg = 3 * x1 * v * (v - 2 * u) + 3 * x2 * u * (2 * v - u) + 3 * u * u
        lo = np.where(g < 0, u, lo)
        hi = np.where(g > 0, u, hi)
        with np.errstate(divide="ignore", invalid="ignore"):
            new = u - g / dg
        bad = ~(dg > 0) | ~(new >= lo) | ~(new <= hi)
        new = np.where(g == 0, u, np.where(bad, 0.5 * (lo + hi), new))
        if np.all(np.abs(new - u) <= 4e-16):
            return new
        u = new
    return u


def evaluate(keys: BezierKeys, frames: ArrayLike, extrapolation: str = "constant") -> Array:
    """Values of Bézier keys at frames, as Blender evaluates a Bézier F-Curve.

    On each segment Blender corrects handles that overlap in time, solves ``x(u) =
    frame`` on the cubic in time for the Bézier parameter ``u``, and returns ``y(u)``;
    this does the same in double precision (Newton's method safeguarded by bisection;
    for handles at thirds ``x`` is linear and one step is exact).

    Parameters
    ----------
    keys : BezierKeys
        At least one key.
    frames : array_like, shape (...)
        Where to evaluate; NaN refused, infinities held.
    extrapolation : {"constant", "linear"}
        Before the first key and after the last: hold the end value (Blender's
        default), or continue along the end handle.

    Returns
    -------
    ndarray, shape (..., c)
    """
    if not isinstance(keys, BezierKeys):
        raise InvalidParameterError(f"`keys` must be BezierKeys, got {type(keys).__name__}.", "keys")
    extrapolation = one_of(extrapolation, "extrapolation", ("constant", "linear"))
    f_in = parameters(frames, "frames")
    if extrapolation == "linear" and f_in.size and not np.isfinite(f_in).all():
        raise InvalidParameterError("`frames` must be finite for linear extrapolation.", "frames")
    co, hl, hr = keys.co, keys.handle_left, keys.handle_right
    k, c = co.shape[:2]
    if k == 0:
        raise InvalidParameterError("`keys` has no keys to evaluate.", "keys")
    f = f_in.reshape(-1)
    q = len(f)
    ch = np.arange(c)
    if k == 1:
        out = np.broadcast_to(co[0, :, 1], (q, c)).copy()
    else:
        kx = co[:, :, 0]
        if np.all(kx == kx[:, :1]):
            idx = np.broadcast_to((np.searchsorted(kx[:, 0], f, side="right") - 1)[:, None], (q, c))
        else:
            idx = np.stack([np.searchsorted(kx[:, j], f, side="right") - 1 for j in range(c)], axis=1)
        seg = np.clip(idx, 0, k - 2)
        v1, v2, v3, v4 = co[seg, ch], hr[seg, ch], hl[seg + 1, ch], co[seg + 1, ch]
        v2, v3 = _correct_bezpart(v1, v2, v3, v4)
        length = v4[..., 0] - v1[..., 0]
        safe = np.where(length > 0, length, 1.0)
        ff = np.clip((f[:, None] - v1[..., 0]) / safe, 0.0, 1.0)
        u = _solve_x((v2[..., 0] - v1[..., 0]) / safe, (v3[..., 0] - v1[..., 0]) / safe, ff)
        w = 1.0 - u
        out = w * w * w * v1[..., 1] + 3 * w * w * u * v2[..., 1] + 3 * w * u * u * v3[..., 1] + u * u * u * v4[..., 1]
    first, last = co[0, :, 0], co[-1, :, 0]
    before = f[:, None] < first
    after = f[:, None] > last
    if extrapolation == "constant":
        out = np.where(before, co[0, :, 1], out)
        out = np.where(after, co[-1, :, 1], out)
    else:
        def end_slope(handle: Array, key: Array) -> Array:
            dx = key[:, 0] - handle[:, 0]
            safe_dx = np.where(dx != 0, dx, 1.0)
            return np.where(dx != 0, (key[:, 1] - handle[:, 1]) / safe_dx, 0.0)

        with np.errstate(invalid="ignore", over="ignore"):
            lin0 = co[0, :, 1] + end_slope(hl[0], co[0]) * (f[:, None] - first)
            lin1 = co[-1, :, 1] + end_slope(hr[-1], co[-1]) * (f[:, None] - last)
        out = np.where(before, lin0, out)
        out = np.where(after, lin1, out)
    return out.reshape(f_in.shape + (c,))

