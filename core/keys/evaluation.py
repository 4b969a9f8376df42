"""Bézier keys evaluated as Blender evaluates a Bézier F-Curve.

For each frame, the segment's time ``x(u) = frame`` is solved for the Bézier parameter
``u`` (Newton safeguarded by bisection; Blender solves the cubic in closed form -- the
same root to rounding), after Blender's correction of handles that overlap in time
(``BKE_fcurve_correct_bezpart``), and ``y(u)`` is the value.  Before the first key and
after the last: held (``"constant"``) or continued along the end handle (``"linear"``),
as an F-Curve's extrapolation.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..checks import one_of, parameters
from ..errors import InvalidParameterError
from .slopes import BezierKeys

Array = NDArray[np.float64]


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


__all__ = ["evaluate"]
