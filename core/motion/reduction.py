"""Few keys within a stated tolerance: Bézier keys fitted to the exact motion.

A bake with a key tolerance samples the exact motion densely (``S`` samples a frame)
and writes the fewest keys whose curves, as Blender evaluates them, stay within a
distance of the exact positions and an angle of the exact rotations at every sample
-- frames, half frames and the sub-frames between.

Blender's F-Curve segment between keys ``(t0, v0)`` and ``(t1, v1)``, with the first
key's right handle at ``(t0 + h0, v0 + a)`` and the second's left handle at
``(t1 - h1, v1 - b)``, is a cubic Bézier in the (time, value) plane.  With both
handle times at a third of the interval (``h0 = h1 = (t1 - t0) / 3``) the time is
linear in the Bézier parameter, and the value is the cubic Hermite polynomial with
slopes ``m0 = a / h0`` and ``m1 = b / h1`` at the keys (:func:`hermite`): the fit
works with slopes, and writes handles a third of the way to each neighbour.  The
slopes are the exact motion's derivatives (finite differences of the dense samples);
every channel of an object shares the key times.  Key times are chosen greedily:
each segment is extended as far as the bound holds at every sample in it (doubling,
then bisection on its end).

Rotation errors are measured as Blender forms the rotation from the channels it
evaluates: quaternion channels are interpolated one by one and normalised, Euler
angles are interpolated and composed in the object's order.

:func:`evaluate_bezier` evaluates any F-Curve of Bézier keys as Blender does
(handles that overlap in time shortened first), so the error of what is written --
float32 values and handles, per-frame keys with automatic handles -- can be measured
too.
"""

from __future__ import annotations

import dataclasses

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import InvalidParameterError
from ..rotations.matrices import EULER_ORDERS, matrix_from_euler, quaternion_from_matrix

Array = NDArray[np.float64]

#: Samples a frame at which a tolerance fit checks its bound (frames and half frames among them).
SUBFRAMES = 8

#: A joint is a corner when its change of slope over this many frames would leave the tolerance.
CORNER_FRAMES = 1.0

#: The fit aims this far inside the tolerances, so that float32 keys and handles stay within them.
MARGIN = 0.95


def hermite(t: ArrayLike, t0: ArrayLike, t1: ArrayLike, v0: ArrayLike, v1: ArrayLike,
            m0: ArrayLike, m1: ArrayLike) -> Array:
    """The cubic Hermite polynomial from ``(t0, v0)`` with slope ``m0`` to ``(t1, v1)`` with slope ``m1``.

    This is Blender's Bézier F-Curve segment when both handles are a third of the
    interval long in time.  All arguments broadcast; ``t`` in frames, slopes in value
    units per frame.

    Returns
    -------
    ndarray
        The broadcast shape of the arguments.
    """
    t, t0, t1 = np.asarray(t, np.float64), np.asarray(t0, np.float64), np.asarray(t1, np.float64)
    d = t1 - t0
    u = (t - t0) / d
    u2, u3 = u * u, u * u * u
    return ((2 * u3 - 3 * u2 + 1) * v0 + (u3 - 2 * u2 + u) * d * m0
            + (-2 * u3 + 3 * u2) * v1 + (u3 - u2) * d * m1)


def _cubic_root(x0: Array, x1: Array, x2: Array, x3: Array, t: Array) -> Array:
    """The Bézier parameter in [0, 1] where the time cubic ``x(u)`` equals ``t`` (x increasing).

    Newton's method from the linear guess (exact at once when the handles are a third
    of the interval long, as a fit writes them), vectorised; where it has not settled
    after a few steps, bisection to full precision.  The time cubic of a corrected
    F-Curve segment is monotonic, so the root is unique.
    """
    # Power form x(u) = x0 + c1 u + c2 u^2 + c3 u^3.
    c1, c2, c3 = 3 * (x1 - x0), 3 * (x2 - 2 * x1 + x0), x3 - 3 * x2 + 3 * x1 - x0
    span = x3 - x0
    u = np.clip((t - x0) / np.where(span > 0, span, 1.0), 0.0, 1.0)
    for _ in range(6):
        f = x0 + u * (c1 + u * (c2 + u * c3)) - t
        df = c1 + u * (2 * c2 + 3 * u * c3)
        u = np.clip(u - f / np.where(df > 0, df, np.inf), 0.0, 1.0)
    f = x0 + u * (c1 + u * (c2 + u * c3)) - t
    stuck = np.abs(f) > 1e-12 * np.maximum(np.abs(t), 1.0)
    if stuck.any():
        lo, hi = np.zeros(int(stuck.sum())), np.ones(int(stuck.sum()))
        a0, a1, a2, a3, tt = x0[stuck], c1[stuck], c2[stuck], c3[stuck], t[stuck]
        for _ in range(52):
            mid = 0.5 * (lo + hi)
            below = a0 + mid * (a1 + mid * (a2 + mid * a3)) < tt
            lo, hi = np.where(below, mid, lo), np.where(below, hi, mid)
        u[stuck] = 0.5 * (lo + hi)
    return u


def evaluate_bezier(co: ArrayLike, left: ArrayLike, right: ArrayLike, t: ArrayLike) -> Array:
    """An F-Curve of Bézier keys at times ``t``, as Blender evaluates it.

    Parameters
    ----------
    co, left, right : array_like, shape (K, 2)
        The keys and their left and right handles, (time, value), increasing in time.
    t : array_like, shape (N,)
        Times, frames.  Before the first key and after the last the curve holds its
        value (constant extrapolation).

    Returns
    -------
    ndarray, shape (N,)

    Notes
    -----
    Where the handles of a segment reach past each other in time, Blender shortens both
    by the same factor so the segment stays a function of time; this does the same.
    """
    k = np.asarray(co, np.float64)
    hl, hr = np.asarray(left, np.float64), np.asarray(right, np.float64)
    tt = np.asarray(t, np.float64)
    if k.ndim != 2 or k.shape[1] != 2 or hl.shape != k.shape or hr.shape != k.shape or len(k) < 1:
        raise InvalidParameterError(f"`co`, `left` and `right` must be (K, 2) with K >= 1, got {k.shape}.", "co")
    out = np.empty(tt.shape, np.float64)
    before, after = tt <= k[0, 0], tt >= k[-1, 0]
    out[before] = k[0, 1]
    out[after & ~before] = k[-1, 1]
    inside = ~(before | after)
    if not inside.any():
        return out
    x = tt[inside]
    seg = np.clip(np.searchsorted(k[:, 0], x, side="right") - 1, 0, len(k) - 2)
    x0, y0 = k[seg, 0], k[seg, 1]
    x3, y3 = k[seg + 1, 0], k[seg + 1, 1]
    dx1, dy1 = hr[seg, 0] - x0, hr[seg, 1] - y0
    dx2, dy2 = x3 - hl[seg + 1, 0], y3 - hl[seg + 1, 1]
    # Handles pointing backwards in time count as zero long; too long ones are shortened together.
    dx1, dx2 = np.maximum(dx1, 0.0), np.maximum(dx2, 0.0)
    span = x3 - x0
    total = dx1 + dx2
    scale = np.where(total > span, span / np.where(total > 0, total, 1.0), 1.0)
    x1, x2 = x0 + dx1 * scale, x3 - dx2 * scale
    y1, y2 = y0 + dy1 * scale, y3 - dy2 * scale
    u = _cubic_root(x0, x1, x2, x3, x)
    s = 1 - u
    out[inside] = s * s * s * y0 + 3 * s * s * u * y1 + 3 * s * u * u * y2 + u * u * u * y3
    return out


def slopes(values: ArrayLike, spacing: float) -> Array:
    """Derivatives of evenly spaced samples, per frame: fourth-order central differences.

    Parameters
    ----------
    values : array_like, shape (N, C)
        Samples ``spacing`` frames apart, ``N >= 2``.
    spacing : float
        Frames between samples.

    Returns
    -------
    ndarray, shape (N, C)
        Second-order one-sided differences at the two samples at each end.
    """
    v = np.asarray(values, np.float64)
    n = len(v)
    if n < 2:
        raise InvalidParameterError(f"Slopes need at least 2 samples, got {n}.", "values")
    if n < 5:
        return np.gradient(v, spacing, axis=0, edge_order=1 if n < 3 else 2)
    out = np.gradient(v, spacing, axis=0, edge_order=2)
    out[2:-2] = (v[:-4] - 8 * v[1:-3] + 8 * v[3:-1] - v[4:]) / (12 * spacing)
    return out


def _quaternions(values: Array, rotation: str) -> Array:
    """Unit quaternions (…, 4) of rotation channels as Blender forms them."""
    if rotation == "QUATERNION":
        return values / np.linalg.norm(values, axis=-1, keepdims=True)
    return quaternion_from_matrix(matrix_from_euler(values, rotation))


def _angles(a: Array, b: Array) -> Array:
    """Angles between unit quaternions, degrees (``q`` and ``-q`` alike)."""
    dot = np.abs(np.einsum("...i,...i->...", a, b))
    # atan2 of the relative rotation's parts: accurate for tiny angles.
    w = dot
    x = np.linalg.norm(a[..., :1] * b[..., 1:] - b[..., :1] * a[..., 1:] - np.cross(a[..., 1:], b[..., 1:]), axis=-1)
    return np.degrees(2.0 * np.arctan2(x, w))


def _check_rotation(rotation: str, width: int) -> None:
    expected = 4 if rotation == "QUATERNION" else 3
    if rotation != "QUATERNION" and rotation not in EULER_ORDERS:
        raise InvalidParameterError(f"`rotation` must be QUATERNION or an Euler order, got {rotation!r}.", "rotation")
    if width != 3 + expected:
        raise InvalidParameterError(
            f"`values` must have 3 location and {expected} rotation channels for {rotation}, got {width}.", "values"
        )


def motion_errors(exact: ArrayLike, fitted: ArrayLike, rotation: str,
                  metric: ArrayLike | None = None) -> tuple[Array, Array]:
    """Distance and rotation angle between exact and fitted channel values.

    Parameters
    ----------
    exact, fitted : array_like, shape (N, 7) or (N, 6)
        Location x, y, z then the rotation channels (quaternion w, x, y, z or Euler angles, radians).
    rotation : str
        ``"QUATERNION"`` or an Euler order (``"XYZ"`` ...).
    metric : array_like, shape (3, 3), optional
        Maps a location difference to world space (the parent's linear part); identity by default.

    Returns
    -------
    distance : ndarray, shape (N,)
        Scene units.
    angle : ndarray, shape (N,)
        Degrees.
    """
    a, b = np.asarray(exact, np.float64), np.asarray(fitted, np.float64)
    if a.ndim != 2 or a.shape != b.shape:
        raise InvalidParameterError(f"`exact` and `fitted` must be (N, C) alike, got {a.shape} and {b.shape}.", "fitted")
    _check_rotation(rotation, a.shape[1])
    d = b[:, :3] - a[:, :3]
    if metric is not None:
        d = d @ np.asarray(metric, np.float64).T
    return np.linalg.norm(d, axis=1), _angles(_quaternions(a[:, 3:], rotation), _quaternions(b[:, 3:], rotation))


def _piece_slopes(t: Array, v: Array) -> Array:
    """Slopes (n, C) of samples of one smooth piece: fourth-order central differences where
    the five samples around are evenly spaced, second order (uneven spacing allowed) elsewhere."""
    if len(t) == 2:
        return np.repeat((v[1:] - v[:1]) / (t[1] - t[0]), 2, axis=0)
    out = np.gradient(v, t, axis=0, edge_order=2)
    if len(t) >= 5:
        h = np.diff(t)
        even = np.all(np.abs(np.lib.stride_tricks.sliding_window_view(h, 4) - h[1:-2, None]) <= 1e-9 * h[1:-2, None],
                      axis=1)
        central = (v[:-4] - 8 * v[1:-3] + 8 * v[3:-1] - v[4:]) / (12 * h[1:-2, None])
        inner = out[2:-2]
        inner[even] = central[even]
    return out


def one_sided_slopes(times: ArrayLike, values: ArrayLike, breaks: ArrayLike = ()) -> tuple[Array, Array]:
    """Slopes from the left and from the right of every sample (N, C) each, per frame.

    Parameters
    ----------
    times : array_like, shape (N,)
        Increasing sample times, frames.
    values : array_like, shape (N, C)
    breaks : array_like of int
        Samples where the motion may turn a corner (a path's joints): the pieces
        between them are differentiated apart, so the two slopes there differ.

    Returns
    -------
    left, right : ndarray, shape (N, C)
        Equal except at ``breaks``.
    """
    t, v = np.asarray(times, np.float64), np.asarray(values, np.float64)
    n = len(t)
    bounds = sorted({0, n - 1, *(int(b) for b in np.asarray(breaks, dtype=np.intp) if 0 < b < n - 1)})
    left, right = np.empty_like(v), np.empty_like(v)
    for a, b in zip(bounds[:-1], bounds[1:]):
        d = _piece_slopes(t[a:b + 1], v[a:b + 1])
        right[a:b] = d[:-1]
        left[a + 1:b + 1] = d[1:]
    left[0], right[-1] = right[0], left[-1]
    return left, right


def corners(times: ArrayLike, values: ArrayLike, candidates: ArrayLike, rotation: str, tolerance: float,
            angle_tolerance: float, metric: ArrayLike | None = None) -> NDArray[np.intp]:
    """The candidate samples (a path's joints) where the motion turns a corner a key must sit on.

    A corner is where the slopes from the left and from the right differ by more than a
    thousandth of the channel's typical slope (smooth joints differ only by the finite
    differences' error, far less), and by so much that a segment of one frame across
    it would leave the tolerances: the change of velocity over a frame is more than
    ``tolerance``, or the change of angular velocity more than ``angle_tolerance``.

    Returns
    -------
    ndarray of int
        The corners among ``candidates``, increasing.
    """
    t, v = np.asarray(times, np.float64), np.asarray(values, np.float64)
    cand = np.unique(np.asarray(candidates, dtype=np.intp))
    cand = cand[(cand > 0) & (cand < len(t) - 1)]
    if not cand.size:
        return cand
    left, right = one_sided_slopes(t, v, cand)
    jump = left[cand] - right[cand]
    scale = np.median(np.abs(left), axis=0) + 1e-12
    real = np.max(np.abs(jump) / (np.abs(left[cand]) + np.abs(right[cand]) + scale), axis=1) > 1e-3
    d = jump[:, :3] if metric is None else jump[:, :3] @ np.asarray(metric, np.float64).T
    # A unit quaternion's rate is half the angular velocity; Euler rates add up to at most it.
    turn = np.degrees(np.linalg.norm(jump[:, 3:], axis=1) * (2.0 if rotation == "QUATERNION" else 1.0))
    felt = (np.linalg.norm(d, axis=1) * CORNER_FRAMES > tolerance) | (turn * CORNER_FRAMES > angle_tolerance)
    return cand[real & felt]


@dataclasses.dataclass(frozen=True)
class KeyFit:
    """Keys fitted within a tolerance; every channel shares the key times.

    Attributes
    ----------
    times : ndarray, shape (K,)
        Key times, frames (on the sample grid: sub-frames allowed).
    values : ndarray, shape (K, C)
        Channel values at the keys.
    left_slopes, right_slopes : ndarray, shape (K, C)
        Slopes into and out of each key, value units per frame: equal (aligned handles)
        except at corners.
    corner : ndarray of bool, shape (K,)
        Keys at a corner of the motion (a path's joint), where the slopes differ.
    max_distance, max_angle : float
        The largest errors of the fitted curves at the samples, scene units and degrees.
    """

    times: Array
    values: Array
    left_slopes: Array
    right_slopes: Array
    corner: NDArray[np.bool_]
    max_distance: float
    max_angle: float

    def handles(self) -> tuple[Array, Array]:
        """Left and right handles of every key and channel, shape (K, C, 2) each: (time, value).

        Each handle reaches a third of the way to the neighbouring key in time (the
        Hermite form); the first key's left and the last key's right handle mirror
        the other one.
        """
        gaps = np.diff(self.times) / 3.0
        before = np.concatenate([gaps[:1], gaps]) if gaps.size else np.zeros(1)
        after = np.concatenate([gaps, gaps[-1:]]) if gaps.size else np.zeros(1)
        # Blender stores handle times in float32: the lengths are taken as they will be
        # stored and the values follow the slope over them, so the rounding slides a
        # handle along its own line instead of off it (far less change to the curve).
        before = self.times - (self.times - before).astype(np.float32).astype(np.float64)
        after = (self.times + after).astype(np.float32).astype(np.float64) - self.times
        t = self.times[:, None]
        left = np.stack(np.broadcast_arrays(t - before[:, None], self.values - self.left_slopes * before[:, None]),
                        axis=-1)
        right = np.stack(np.broadcast_arrays(t + after[:, None], self.values + self.right_slopes * after[:, None]),
                         axis=-1)
        return left, right

    def stored(self, t: ArrayLike) -> Array:
        """The curves at times ``t`` (N,) as Blender evaluates them from the keys and handles
        rounded to float32 as it stores them, shape (N, C)."""
        tt = np.asarray(t, np.float64)
        left, right = (np.asarray(h, np.float32).astype(np.float64) for h in self.handles())
        co = np.asarray(self.times, np.float32).astype(np.float64)
        values = np.asarray(self.values, np.float32).astype(np.float64)
        return np.column_stack([
            evaluate_bezier(np.column_stack([co, values[:, j]]), left[:, j], right[:, j], tt)
            for j in range(values.shape[1])
        ])

    def evaluate(self, t: ArrayLike) -> Array:
        """The fitted curves at times ``t`` (N,), shape (N, C): the Hermite segments (constant outside)."""
        tt = np.clip(np.asarray(t, np.float64), self.times[0], self.times[-1])
        if len(self.times) == 1:
            return np.broadcast_to(self.values[0], (len(tt), self.values.shape[1])).copy()
        seg = np.clip(np.searchsorted(self.times, tt, side="right") - 1, 0, len(self.times) - 2)
        return hermite(tt[:, None], self.times[seg, None], self.times[seg + 1, None], self.values[seg],
                       self.values[seg + 1], self.right_slopes[seg], self.left_slopes[seg + 1])


def reduce_keys(
    times: ArrayLike,
    values: ArrayLike,
    rotation: str,
    tolerance: float,
    angle_tolerance: float,
    *,
    metric: ArrayLike | None = None,
    joints: ArrayLike = (),
) -> KeyFit:
    """The fewest shared keys (greedily) whose Hermite curves stay within the tolerances.

    Parameters
    ----------
    times : array_like, shape (N,)
        Increasing sample times, frames (e.g. ``SUBFRAMES`` a frame, and the times of
        the path's joints), ``N >= 2``.
    values : array_like, shape (N, 7) or (N, 6)
        The exact channel values there: location x, y, z, then quaternion w, x, y, z or
        Euler angles (radians).
    rotation : str
        ``"QUATERNION"`` or an Euler order.
    tolerance : float
        Largest distance from the exact positions at every sample, scene units (> 0).
    angle_tolerance : float
        Largest angle from the exact rotations at every sample, degrees (> 0).
    metric : array_like, shape (3, 3), optional
        Maps location differences to world space (a parent's scale); identity by default.
    joints : array_like of int
        Samples at which the motion may turn a corner (where the path's segments
        meet): those that do (:func:`corners`) get a key, with the slopes of each side.

    Returns
    -------
    KeyFit
        Keys at sample times, the first and last samples among them.
    """
    t = np.asarray(times, np.float64)
    v = np.asarray(values, np.float64)
    if t.ndim != 1 or len(t) < 2 or v.ndim != 2 or len(v) != len(t):
        raise InvalidParameterError(f"`times` (N,) and `values` (N, C) must agree with N >= 2, got {t.shape}, {v.shape}.",
                                    "values")
    _check_rotation(rotation, v.shape[1])
    for name, value in (("key_tolerance", tolerance), ("angle_tolerance", angle_tolerance)):
        if not (isinstance(value, (int, float)) and np.isfinite(value) and value > 0):
            raise InvalidParameterError(f"`{name}` must be a positive number, got {value!r}.", name)
    if np.any(np.diff(t) <= 0):
        raise InvalidParameterError("`times` must increase.", "times")
    kinks = corners(t, v, joints, rotation, tolerance, angle_tolerance, metric)
    ml, mr = one_sided_slopes(t, v, kinks)
    exact_q = _quaternions(v[:, 3:], rotation)
    met = None if metric is None else np.asarray(metric, np.float64)
    tol, atol = MARGIN * float(tolerance), MARGIN * float(angle_tolerance)

    def fits(i: int, j: int) -> bool:
        if j - i < 2:
            return True
        inner = slice(i + 1, j)
        f = hermite(t[inner, None], t[i], t[j], v[i], v[j], mr[i], ml[j])
        d = f[:, :3] - v[inner, :3]
        if met is not None:
            d = d @ met.T
        if np.einsum("ij,ij->i", d, d).max() > tol * tol:
            return False
        return bool(_angles(exact_q[inner], _quaternions(f[:, 3:], rotation)).max() <= atol)

    n = len(t)
    keys = [0]
    i = 0
    reach = 2 * SUBFRAMES
    stops = np.append(kinks, n - 1)
    while i < n - 1:
        # Double the segment while it fits (never past a corner), then bisect between the
        # last fit and the first miss.
        last = int(stops[np.searchsorted(stops, i, side="right")])
        good, step = i + 1, max(2, reach // 2)
        bad = None
        while True:
            j = min(i + step, last)
            if fits(i, j):
                good = j
                if j == last:
                    break
                step *= 2
            else:
                bad = j
                break
        if bad is not None:
            while bad - good > 1:
                mid = (good + bad) // 2
                if fits(i, mid):
                    good = mid
                else:
                    bad = mid
        reach = good - i
        keys.append(good)
        i = good
    idx = np.asarray(keys)
    # As Blender stores it (float32 keys and handles), a segment may still miss by a
    # rounding: such a segment is split at its worst sample, until none does.
    for _ in range(20):
        fit = KeyFit(t[idx], v[idx], ml[idx], mr[idx], np.isin(idx, kinks), 0.0, 0.0)
        distance, angle = motion_errors(v, fit.stored(t), rotation, met)
        over = (distance > tolerance) | (angle > angle_tolerance)
        if not over.any():
            break
        seg = np.searchsorted(idx, np.flatnonzero(over), side="right") - 1
        worst: dict[int, tuple[float, int]] = {}
        for i, sgm in zip(np.flatnonzero(over), seg):
            badness = max(distance[i] / tolerance, angle[i] / angle_tolerance)
            if int(sgm) not in worst or badness > worst[int(sgm)][0]:
                worst[int(sgm)] = (badness, int(i))
        idx = np.union1d(idx, [i for _, i in worst.values()])
    return dataclasses.replace(fit, max_distance=float(distance.max()), max_angle=float(angle.max()))
