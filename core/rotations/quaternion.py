"""Quaternion algebra and interpolation, vectorised over samples.

Component order is **w, x, y, z** (scalar first), Blender's and ``mathutils``' order,
everywhere in this module; :func:`from_xyzw` and :func:`to_xyzw` convert from and to
the scalar-last order of scipy and most game engines.  Unit quaternions ``q`` and
``-q`` are the same rotation.

Interpolation (lecture section 2.3):

* :func:`nlerp` — ``(1 - u) q0 + u q1``, normalised;
* :func:`slerp` — ``sin((1 - u) θ)/sin θ · q0 + sin(u θ)/sin θ · q1`` along the
  shorter arc, falling back to :func:`nlerp` when ``θ`` is tiny;
* :func:`bezier` — a cubic Bézier curve of quaternions evaluated by de Casteljau's
  algorithm with slerp in place of linear interpolation;
* :func:`squad` — Shoemake's spherical quadrangle interpolation;
* :func:`interpolate_keys` — any of them through a sequence of keys at increasing
  times, with the control points of ``bezier`` and ``squad`` built from the keys so
  the result is smooth through them.

Shortest arc and the half-turn: slerp takes ``-q1`` instead of ``q1`` when
``q0 · q1 < 0``.  When the keys are exactly a half-turn apart (``q0 · q1 = 0``) the two
ways round are equally short; Pathglide then keeps ``q1`` as given, so the result is
deterministic and the user chooses the direction by the sign of the key.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import InvalidParameterError

#: Quaternion interpolation methods of :func:`interpolate_keys`.
METHODS = ("nlerp", "slerp", "bezier", "squad")

#: Below this angle between two quaternions (radians on the 4D sphere), slerp's
#: ``sin θ`` denominator loses digits; nlerp agrees with slerp to O(θ³) there.
_SMALL_ANGLE = 1e-6

Array = NDArray[np.float64]


def _as_quaternions(q: ArrayLike, name: str) -> Array:
    a = np.asarray(q, dtype=np.float64)
    if a.shape[-1:] != (4,):
        raise InvalidParameterError(f"`{name}` must have shape (..., 4) (w, x, y, z), got {a.shape}.", name)
    return a


def from_xyzw(q: ArrayLike) -> Array:
    """Scalar-last quaternions (x, y, z, w), shape (..., 4), as (w, x, y, z)."""
    return np.roll(_as_quaternions(q, "q"), 1, axis=-1)


def to_xyzw(q: ArrayLike) -> Array:
    """Quaternions (w, x, y, z), shape (..., 4), as scalar-last (x, y, z, w)."""
    return np.roll(_as_quaternions(q, "q"), -1, axis=-1)


def normalised(q: ArrayLike, name: str = "q") -> Array:
    """Unit quaternions; a zero quaternion is an error naming ``name`` and the index.

    Parameters
    ----------
    q : array_like, shape (..., 4)

    Returns
    -------
    ndarray, shape (..., 4)
    """
    a = _as_quaternions(q, name)
    norm = np.linalg.norm(a, axis=-1, keepdims=True)
    bad = ~(norm[..., 0] > 1e-12) | ~np.isfinite(a).all(axis=-1)
    if bad.any():
        where = np.argwhere(bad)[0]
        index = f" at index {tuple(int(i) for i in where)}" if where.size else ""
        raise InvalidParameterError(f"`{name}` has a zero or non-finite quaternion{index}; it is no rotation.", name)
    return a / norm


def multiply(a: ArrayLike, b: ArrayLike) -> Array:
    """Hamilton products ``a b`` (rotate by ``b`` first, then by ``a``), shape (..., 4)."""
    p, q = np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64)
    w1, x1, y1, z1 = np.moveaxis(p, -1, 0)
    w2, x2, y2, z2 = np.moveaxis(q, -1, 0)
    return np.stack(
        [
            w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2,
            w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
            w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
            w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2,
        ],
        axis=-1,
    )


def conjugate(q: ArrayLike) -> Array:
    """Conjugates (w, -x, -y, -z): the inverse rotations of unit quaternions."""
    out = np.array(q, dtype=np.float64)
    out[..., 1:] *= -1.0
    return out


def rotate(q: ArrayLike, v: ArrayLike) -> Array:
    """Vectors ``v`` (..., 3) rotated by unit quaternions ``q`` (..., 4)."""
    qa = np.asarray(q, dtype=np.float64)
    va = np.asarray(v, dtype=np.float64)
    w, xyz = qa[..., :1], qa[..., 1:]
    # v' = v + 2 w (r x v) + 2 r x (r x v), r the vector part: two cross products.
    t = 2.0 * np.cross(xyz, va)
    return va + w * t + np.cross(xyz, t)


def log(q: ArrayLike) -> Array:
    """Logarithms of unit quaternions as vectors ``θ/2 · axis``, shape (..., 3).

    ``q = (cos φ, sin φ · n)`` gives ``φ n`` with ``φ`` in [0, π]; the rotation angle is
    ``2 φ``.
    """
    a = np.asarray(q, dtype=np.float64)
    vec = a[..., 1:]
    s = np.linalg.norm(vec, axis=-1)
    phi = np.arctan2(s, a[..., 0])
    # phi / sin(phi) -> 1 as phi -> 0, where the series keeps full precision.  Near
    # phi = pi (w close to -1) sin(phi) = s is small too but phi / s is exact; only
    # q = -1 itself (the identity, a full turn) has no axis and gives zero.
    series = (s <= 1e-8) & (a[..., 0] > 0)
    safe = np.where(s > 0, s, 1.0)
    scale = np.where(series, 1.0 + phi * phi / 6.0, np.where(s > 0, phi / safe, 0.0))
    return vec * scale[..., None]


def exp(v: ArrayLike) -> Array:
    """Unit quaternions ``(cos |v|, sin |v| · v/|v|)`` of vectors ``v`` (..., 3)."""
    a = np.asarray(v, dtype=np.float64)
    phi = np.linalg.norm(a, axis=-1)
    scale = np.where(phi > 1e-8, np.sin(phi) / np.where(phi > 1e-8, phi, 1.0), 1.0 - phi * phi / 6.0)
    return np.concatenate([np.cos(phi)[..., None], a * scale[..., None]], axis=-1)


def angle_between(a: ArrayLike, b: ArrayLike) -> Array:
    """Rotation angle (radians, in [0, π]) taking rotation ``a`` to rotation ``b``.

    ``q`` and ``-q`` count as the same rotation.  Uses ``atan2`` of the relative
    quaternion's parts, accurate for tiny and for half-turn angles alike.
    """
    rel = multiply(conjugate(a), b)
    return 2.0 * np.arctan2(np.linalg.norm(rel[..., 1:], axis=-1), np.abs(rel[..., 0]))


def nlerp(q0: ArrayLike, q1: ArrayLike, u: ArrayLike) -> Array:
    """Normalised linear interpolation along the shorter arc.

    Parameters
    ----------
    q0, q1 : array_like, shape (..., 4)
        Unit quaternions (w, x, y, z).
    u : array_like, shape (...)
        Interpolation parameter, 0 at ``q0`` and 1 at ``q1``.

    Returns
    -------
    ndarray, shape (..., 4)
    """
    a, b = np.asarray(q0, dtype=np.float64), np.asarray(q1, dtype=np.float64)
    t = np.asarray(u, dtype=np.float64)[..., None]
    sign = np.where(np.sum(a * b, axis=-1, keepdims=True) < 0, -1.0, 1.0)
    q = (1.0 - t) * a + t * (sign * b)
    return q / np.linalg.norm(q, axis=-1, keepdims=True)


def slerp(q0: ArrayLike, q1: ArrayLike, u: ArrayLike, shortest: bool = True) -> Array:
    """Spherical linear interpolation (constant angular velocity).

    Parameters
    ----------
    q0, q1 : array_like, shape (..., 4)
        Unit quaternions (w, x, y, z); they broadcast against each other and ``u``.
    u : array_like, shape (...)
        0 at ``q0``, 1 at ``q1``; values outside [0, 1] extrapolate along the arc.
    shortest : bool
        Take ``-q1`` when ``q0 · q1 < 0`` (the shorter way round).  The Bézier and
        squad constructions turn it off: their control points are placed on purpose.

    Returns
    -------
    ndarray, shape (..., 4)
        Unit quaternions.  Where ``q0`` and ``q1`` are within 1e-6 radians the
        normalised lerp is returned (the same to rounding).
    """
    a, b = np.asarray(q0, dtype=np.float64), np.asarray(q1, dtype=np.float64)
    t = np.asarray(u, dtype=np.float64)
    if shortest:
        # Strictly negative: at exactly a half-turn (dot 0) q1 is kept as given.
        b = np.where((np.sum(a * b, axis=-1) < 0)[..., None], -b, b)
    # θ from atan2 of |a - b| and |a + b| stays accurate near 0 and near π, where
    # arccos(dot) loses half the digits.
    return _along_arc(a, b, _arc(a, b), t)


def _arc(a: Array, b: Array) -> Array:
    """Angle on the 4D sphere between unit quaternions, accurate at 0 and π."""
    return 2.0 * np.arctan2(np.linalg.norm(a - b, axis=-1), np.linalg.norm(a + b, axis=-1))


def _along_arc(a: Array, b: Array, theta: Array, t: Array) -> Array:
    """``sin((1-t)θ)/sin θ · a + sin(tθ)/sin θ · b``; nlerp where θ is tiny."""
    small = theta < _SMALL_ANGLE
    sin_theta = np.where(small, 1.0, np.sin(theta))
    w0 = np.where(small, 1.0 - t, np.sin((1.0 - t) * theta) / sin_theta)
    w1 = np.where(small, t, np.sin(t * theta) / sin_theta)
    q = w0[..., None] * a + w1[..., None] * b
    if np.any(small):
        q = q / np.linalg.norm(q, axis=-1, keepdims=True)
    return q


def bezier(q0: ArrayLike, a: ArrayLike, b: ArrayLike, q1: ArrayLike, u: ArrayLike) -> Array:
    """Cubic Bézier curves of quaternions by de Casteljau's algorithm with slerp.

    The curve starts at ``q0`` heading for ``a`` and ends at ``q1`` coming from ``b``;
    its angular velocity at ``u = 0`` is ``6 log(q0⁻¹ a)`` (three times the control
    arc, in rotation angle), as a Euclidean cubic's derivative is three times its
    first leg.

    Parameters
    ----------
    q0, a, b, q1 : array_like, shape (..., 4)
        Unit quaternions; consecutive ones should lie in one hemisphere (slerp here
        does not flip them, the control points are used as given).
    u : array_like, shape (...)

    Returns
    -------
    ndarray, shape (..., 4)
    """
    t = np.asarray(u, dtype=np.float64)
    return _bezier(np.asarray(q0, dtype=np.float64), np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64),
                   np.asarray(q1, dtype=np.float64), t, None)


def _bezier(q0: Array, a: Array, b: Array, q1: Array, u: Array, arcs: tuple[Array, Array, Array] | None) -> Array:
    """De Casteljau with slerp; ``arcs`` are the control legs' angles when known."""
    t01, t12, t23 = arcs if arcs is not None else (_arc(q0, a), _arc(a, b), _arc(b, q1))
    p01 = _along_arc(q0, a, t01, u)
    p12 = _along_arc(a, b, t12, u)
    p23 = _along_arc(b, q1, t23, u)
    p012 = slerp(p01, p12, u, shortest=False)
    p123 = slerp(p12, p23, u, shortest=False)
    return slerp(p012, p123, u, shortest=False)


def squad(q0: ArrayLike, s0: ArrayLike, s1: ArrayLike, q1: ArrayLike, u: ArrayLike) -> Array:
    """Shoemake's squad: ``slerp(slerp(q0, q1, u), slerp(s0, s1, u), 2u(1 - u))``.

    Parameters
    ----------
    q0, q1 : array_like, shape (..., 4)
        The keys at the ends of the segment (one hemisphere).
    s0, s1 : array_like, shape (..., 4)
        Their inner quadrangle points (see :func:`squad_points`).
    u : array_like, shape (...)
    """
    t = np.asarray(u, dtype=np.float64)
    return slerp(slerp(q0, q1, t, shortest=False), slerp(s0, s1, t, shortest=False), 2.0 * t * (1.0 - t), shortest=False)


def hemisphere_keys(q: ArrayLike) -> Array:
    """Keys with signs flipped so consecutive keys satisfy ``q[i] · q[i-1] >= 0``."""
    a = np.array(q, dtype=np.float64)
    if len(a) < 2:
        return a
    step = np.where(np.sum(a[1:] * a[:-1], axis=-1) < 0, -1.0, 1.0)
    return a * np.concatenate([[1.0], np.cumprod(step)])[:, None]


def key_angular_velocities(keys: Array, times: Array) -> Array:
    """Body-frame angular velocity at each key, as ``log`` vectors per unit time, (n, 3).

    Catmull-Rom in the tangent spaces: the average of the arcs to the neighbours per
    unit time (``log(q_i⁻¹ q_{i+1}) / Δt_i``; a relative rotation has the same axis in
    either key's frame).  The end keys take their one neighbour's arc.
    """
    arcs = log(multiply(conjugate(keys[:-1]), keys[1:])) / np.diff(times)[:, None]  # (n-1, 3)
    omega = np.empty((len(keys), 3))
    omega[0], omega[-1] = arcs[0], arcs[-1]
    omega[1:-1] = 0.5 * (arcs[:-1] + arcs[1:])
    return omega


def squad_points(keys: Array) -> Array:
    """Shoemake's inner points ``s_i = q_i exp(-(log(q_i⁻¹q_{i+1}) + log(q_i⁻¹q_{i-1})) / 4)``.

    The end keys are their own inner points.  ``keys`` : shape (n, 4), one hemisphere.
    """
    s = keys.copy()
    if len(keys) > 2:
        inv = conjugate(keys[1:-1])
        tangent = log(multiply(inv, keys[2:])) + log(multiply(inv, keys[:-2]))
        s[1:-1] = multiply(keys[1:-1], exp(-0.25 * tangent))
    return s


def interpolate_keys(keys: ArrayLike, times: ArrayLike, at: ArrayLike, method: str = "bezier") -> Array:
    """Interpolate orientation keys at increasing times.

    Parameters
    ----------
    keys : array_like, shape (n, 4)
        Unit quaternions (w, x, y, z), ``n >= 1``; signs are first made consecutive
        (:func:`hemisphere_keys`) so every segment takes the shorter arc.
    times : array_like, shape (n,)
        Strictly increasing key times (frames, distances: any unit).
    at : array_like, shape (F,)
        Where to evaluate; before the first key and after the last the end key holds.
    method : {"nlerp", "slerp", "bezier", "squad"}
        ``bezier``: control points ``q_i exp(±ω_i Δt/3)`` from Catmull-Rom angular
        velocities ``ω_i`` (:func:`key_angular_velocities`), so the curve passes
        through the keys with continuous angular velocity even for unevenly spaced
        keys.  ``squad``: Shoemake's construction (smooth for evenly spaced keys).

    Returns
    -------
    ndarray, shape (F, 4)

    Raises
    ------
    InvalidParameterError
        Unknown method, shapes that do not match, times not increasing.
    """
    if method not in METHODS:
        raise InvalidParameterError(f"Unknown quaternion interpolation {method!r}; choose one of {', '.join(METHODS)}.", "method")
    q = hemisphere_keys(normalised(keys, "keys"))
    t = np.asarray(times, dtype=np.float64)
    x = np.asarray(at, dtype=np.float64)
    if q.ndim != 2 or t.shape != (len(q),):
        raise InvalidParameterError(f"`times` must have one entry per key ({len(q)}), got shape {t.shape}.", "times")
    if len(q) == 0:
        raise InvalidParameterError("`keys` is empty; give at least one orientation key.", "keys")
    if len(q) > 1 and not np.all(np.diff(t) > 0):
        i = int(np.flatnonzero(~(np.diff(t) > 0))[0]) + 1
        raise InvalidParameterError(f"Key times must increase; key {i} ({t[i]:g}) is not after key {i - 1} ({t[i - 1]:g}).", "times")
    if len(q) == 1:
        return np.broadcast_to(q[0], x.shape + (4,)).copy()
    seg = np.clip(np.searchsorted(t, x, side="right") - 1, 0, len(q) - 2)
    u = np.clip((x - t[seg]) / (t[seg + 1] - t[seg]), 0.0, 1.0)
    q0, q1 = q[seg], q[seg + 1]
    if method == "nlerp":
        return nlerp(q0, q1, u)
    if method == "slerp":
        # One angle per segment, not per sample (the keys are already in one hemisphere).
        return _along_arc(q0, q1, _arc(q[:-1], q[1:])[seg], u)
    if method == "squad":
        s = squad_points(q)
        outer = _along_arc(q0, q1, _arc(q[:-1], q[1:])[seg], u)
        inner = _along_arc(s[seg], s[seg + 1], _arc(s[:-1], s[1:])[seg], u)
        return slerp(outer, inner, 2.0 * u * (1.0 - u), shortest=False)
    omega = key_angular_velocities(q, t)
    dt = np.diff(t)
    # The cubic's end derivative is three times its first leg, so a leg of a third
    # of the arc the key's angular velocity covers in the segment: q_i exp(ω Δt / 3).
    ctrl_out = multiply(q[:-1], exp(omega[:-1] * dt[:, None] / 3.0))
    ctrl_in = multiply(q[1:], exp(-omega[1:] * dt[:, None] / 3.0))
    arcs = (_arc(q[:-1], ctrl_out)[seg], _arc(ctrl_out, ctrl_in)[seg], _arc(ctrl_in, q[1:])[seg])
    return _bezier(q0, ctrl_out[seg], ctrl_in[seg], q1, u, arcs)
