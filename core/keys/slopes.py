"""Key values interpolated by a family, as the Blender Bézier keys that reproduce it.

:func:`bezier_keys` takes keys ``(frames, values)`` -- ``values`` one column per channel,
all keyed at the same frames -- and a :class:`~.families.KeyFamily`, and returns the
:class:`BezierKeys` to write: every key's point and its two handles, as (frame, value).
:func:`.evaluation.evaluate` evaluates such keys as Blender evaluates a Bézier F-Curve.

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
warning says so past :data:`~..paths.families.LAGRANGE_WARN_POINTS`), written as the
fewest extra Hermite keys within the tolerance (:mod:`.lagrange`).
Through at most 4 keys the polynomial is a cubic and is written exactly.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..checks import one_of, real_array, real_number
from ..errors import InvalidParameterError
from ..messages import Message
from ..paths.families import LAGRANGE_MAX_POINTS, LAGRANGE_WARN_POINTS
from ..registry import did_you_mean
from ..tridiagonal import solve_tridiagonal
from .families import KeyFamily, key_family
from .lagrange import LagrangeKeys, lagrange_breaks, segment_errors

Array = NDArray[np.float64]

#: End conditions of :func:`bezier_keys` (see the module).
ENDS = ("natural", "clamped", "extrapolate", "not-a-knot")
#: Frames are at most this far from 0 (Blender's own limit is about 1e6).
FRAME_LIMIT = 1e9
#: Neighbouring keys are at least this many frames apart.
MIN_FRAME_STEP = 1e-6
#: Values are at most this large (slopes and squares stay far from overflow).
VALUE_LIMIT = 1e30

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
        return solve_tridiagonal(lower, diag, upper, rhs)
    if ends == "clamped":
        diag[0], upper[0], rhs[0] = 1.0, 0.0, start
        diag[-1], lower[-1], rhs[-1] = 1.0, 0.0, end
        return solve_tridiagonal(lower, diag, upper, rhs)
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
    inner = solve_tridiagonal(lo, di, up, r)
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
            max_error = float(segment_errors(poly, t[:-1], t[1:]).max())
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
