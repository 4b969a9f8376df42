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
  the angular velocity is continuous through them, evenly spaced or not.

Arguments (checked where they enter, every error an
:class:`~..errors.InvalidParameterError` naming the argument):

* quaternions have shape ``(..., 4)``; ints and floats of any width are accepted and
  converted to float64; booleans, complex numbers, strings, ``None``, ragged rows,
  NaN and infinities are refused;
* a quaternion that stands for a **rotation** (every argument except those of
  :func:`multiply`, :func:`conjugate`, :func:`from_xyzw` and :func:`to_xyzw`, which
  are algebra) **need not have unit length: it is normalised without a word**; a
  zero quaternion (length at most 1e-12) is no rotation and is refused, naming its
  index; huge components (up to float64's largest) are fine;
* arrays broadcast against each other (leading shapes, the last axis excluded);
  those that do not are refused by name;
* interpolation parameters are finite; ``slerp`` and ``nlerp`` extrapolate outside
  [0, 1], ``bezier`` and ``squad`` are curves on [0, 1] and refuse values outside.

Shortest arc and the half-turn: slerp takes ``-q1`` instead of ``q1`` when
``q0 · q1 < 0``.  When the keys are exactly a half-turn apart (``q0 · q1 = 0``) the two
ways round are equally short; Pathglide then keeps ``q1`` as given, so the result is
deterministic and the user chooses the direction by the sign of the key.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..checks import broadcast_shape, index_text, real_array
from ..errors import InvalidParameterError

#: Quaternion interpolation methods of :func:`interpolate_keys`.
METHODS = ("nlerp", "slerp", "bezier", "squad")

#: Below this angle between two quaternions (radians on the 4D sphere), slerp's
#: ``sin θ`` denominator loses digits; nlerp agrees with slerp to O(θ³) there.
_SMALL_ANGLE = 1e-6

#: A quaternion no longer than this is the zero quaternion: no rotation.
_ZERO = 1e-12

#: slerp's weights give unit quaternions to rounding for |u| up to this; further out
#: (extrapolation) they are recomputed without the nlerp fallback and renormalised.
_NEAR = 2.0

Array = NDArray[np.float64]

_SHAPE = "(..., 4) (w, x, y, z)"
_KEYS_SHAPE = "(n, 4) (w, x, y, z)"
_VECTOR_SHAPE = "(..., 3)"


# ------------------------------------------------------------------ argument checks
def _quaternions(q: ArrayLike, name: str) -> Array:
    """Finite quaternions of any length, shape (..., 4): the algebra's arguments."""
    return real_array(q, name, (4,), _SHAPE)


def _length(a: Array) -> Array:
    """Euclidean length over the last axis, without overflow for huge components."""
    with np.errstate(over="ignore"):
        norm = np.sqrt(np.einsum("...i,...i->...", a, a))
    over = norm == np.inf  # finite components above ~1e154: their squares overflow
    if np.any(over):
        size = np.where(over, np.abs(a).max(axis=-1), 1.0)
        scaled = a / size[..., None]
        norm = np.where(over, size * np.sqrt(np.einsum("...i,...i->...", scaled, scaled)), norm)
    return np.asarray(norm)


def _unit(a: Array, name: str) -> Array:
    """Finite quaternions (..., 4) divided by their lengths; the zero one refused by name."""
    norm = _length(a)
    zero = ~(norm > _ZERO)
    if zero.any():
        raise InvalidParameterError(
            f"`{name}` has a zero quaternion{index_text(zero)} (length at most {_ZERO:g}); it is no rotation.", name
        )
    return a / norm[..., None]


def _rotations(a: Array, name: str) -> Array:
    """Quaternions already of shape (..., 4) as unit quaternions: non-finite and zero ones refused."""
    if not np.isfinite(a).all():
        bad = ~np.isfinite(a).all(axis=-1)
        raise InvalidParameterError(f"`{name}` has a non-finite quaternion{index_text(bad)}; it is no rotation.", name)
    return _unit(a, name)


def _keys(keys: ArrayLike, name: str, minimum: int) -> Array:
    """Keys, shape (n, 4) with n >= minimum, as unit quaternions."""
    a = real_array(keys, name, (4,), _KEYS_SHAPE, ndim=2, finite=False)
    if len(a) < minimum:
        if len(a) == 0:
            raise InvalidParameterError(f"`{name}` is empty; give at least {minimum} orientation key(s).", name)
        raise InvalidParameterError(f"`{name}` has {len(a)} key(s); give at least {minimum}.", name)
    return _rotations(a, name)


def _key_times(times: ArrayLike, n: int, name: str = "times") -> Array:
    """Finite, strictly increasing key times, shape (n,)."""
    t = real_array(times, name, finite=False)
    if t.shape != (n,):
        raise InvalidParameterError(f"`{name}` must have one entry per key ({n}), got shape {t.shape}.", name)
    if not np.isfinite(t).all():
        raise InvalidParameterError(f"`{name}` has a non-finite value{index_text(~np.isfinite(t))}; key times are numbers.", name)
    if n > 1 and not np.all(np.diff(t) > 0):
        i = int(np.flatnonzero(~(np.diff(t) > 0))[0]) + 1
        raise InvalidParameterError(
            f"Key times must increase; key {i} ({t[i]:g}) is not after key {i - 1} ({t[i - 1]:g}) in `{name}`.", name
        )
    return t


def _unit_interval(u: ArrayLike, name: str) -> Array:
    """A curve parameter in [0, 1] (Bézier, squad)."""
    t = real_array(u, name)
    if t.size and not (t.min() >= 0.0 and t.max() <= 1.0):
        outside = (t < 0.0) | (t > 1.0)
        raise InvalidParameterError(
            f"`{name}` must be in [0, 1] (the curve runs from its first key at 0 to its last at 1), got "
            f"{float(t[outside][0]):g}{index_text(outside)}.",
            name,
        )
    return t


def _not_opposite(theta: Array, name: str, other: str) -> None:
    """Refuse quaternions within _SMALL_ANGLE of each other's opposite: no arc joins them."""
    opposite = theta > math.pi - _SMALL_ANGLE
    if np.any(opposite):
        raise InvalidParameterError(
            f"`{name}` is the opposite of `{other}`{index_text(np.asarray(opposite))} (within {_SMALL_ANGLE:g} "
            "radians on the 4D sphere): every half great circle joins them, so the arc between them is undefined.",
            name,
        )


# ------------------------------------------------------------------ conversion and algebra
def from_xyzw(q: ArrayLike) -> Array:
    """Scalar-last quaternions (x, y, z, w), shape (..., 4), as (w, x, y, z)."""
    return np.roll(_quaternions(q, "q"), 1, axis=-1)


def to_xyzw(q: ArrayLike) -> Array:
    """Quaternions (w, x, y, z), shape (..., 4), as scalar-last (x, y, z, w)."""
    return np.roll(_quaternions(q, "q"), -1, axis=-1)


def normalised(q: ArrayLike, name: str = "q") -> Array:
    """Unit quaternions; a zero or non-finite quaternion is an error naming ``name`` and the index.

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Any finite quaternions but zero (length above 1e-12); huge ones are fine.

    Returns
    -------
    ndarray, shape (..., 4)
    """
    return _rotations(real_array(q, name, (4,), _SHAPE, finite=False), name)


def _mul(p: Array, q: Array) -> Array:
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


def _conj(q: Array) -> Array:
    out = np.array(q, dtype=np.float64)
    out[..., 1:] *= -1.0
    return out


def multiply(a: ArrayLike, b: ArrayLike) -> Array:
    """Hamilton products ``a b`` (rotate by ``b`` first, then by ``a``), shape (..., 4).

    Any finite quaternions (this is algebra: they are not normalised); ``a`` and ``b``
    broadcast.  A product too large for float64 is refused rather than returned as
    infinities.
    """
    p, q = _quaternions(a, "a"), _quaternions(b, "b")
    broadcast_shape([("a", p.shape[:-1]), ("b", q.shape[:-1])])
    with np.errstate(over="ignore", invalid="ignore"):
        out = _mul(p, q)
    if not np.isfinite(out).all():
        raise InvalidParameterError("The product of `a` and `b` overflows float64; scale them down (|a| |b| < 1e308).", "a")
    return out


def conjugate(q: ArrayLike) -> Array:
    """Conjugates (w, -x, -y, -z) of finite quaternions: the inverse rotations of unit quaternions."""
    return _conj(_quaternions(q, "q"))


def _rotate(q: Array, v: Array) -> Array:
    w, xyz = q[..., :1], q[..., 1:]
    # v' = v + 2 w (r x v) + 2 r x (r x v), r the vector part: two cross products.
    t = 2.0 * np.cross(xyz, v)
    return v + w * t + np.cross(xyz, t)


def rotate(q: ArrayLike, v: ArrayLike) -> Array:
    """Vectors ``v`` (..., 3) rotated by the rotations ``q`` (..., 4), normalised first.

    ``q`` and ``v`` broadcast.  Rotation keeps lengths, so any finite ``v`` gives a
    finite result (huge vectors are rotated scaled down by a power of two).
    """
    qa = normalised(q, "q")
    va = real_array(v, "v", (3,), _VECTOR_SHAPE)
    broadcast_shape([("q", qa.shape[:-1]), ("v", va.shape[:-1])])
    with np.errstate(over="ignore", invalid="ignore"):
        out = _rotate(qa, va)
    if not np.isfinite(out).all():
        # Only the intermediate cross products overflowed (|v| above ~1e307).
        scale = 2.0**-64
        with np.errstate(over="ignore"):
            out = _rotate(qa, va * scale) / scale
        if not np.isfinite(out).all():  # pragma: no cover - |v'| = |v| is finite
            raise InvalidParameterError("`v` is too large to rotate in float64.", "v")
    return out


def _log(a: Array) -> Array:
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


def log(q: ArrayLike) -> Array:
    """Logarithms of rotations ``q`` (normalised first) as vectors ``θ/2 · axis``, shape (..., 3).

    ``q = (cos φ, sin φ · n)`` gives ``φ n`` with ``φ`` in [0, π]; the rotation angle is
    ``2 φ``.
    """
    return _log(normalised(q, "q"))


def _exp(a: Array, phi: Array | None = None) -> Array:
    if phi is None:
        phi = np.linalg.norm(a, axis=-1)
    big = phi > 1e-8
    tiny = np.where(big, 0.0, phi)  # the series only where it is used (no overflow elsewhere)
    scale = np.where(big, np.sin(phi) / np.where(big, phi, 1.0), 1.0 - tiny * tiny / 6.0)
    return np.concatenate([np.cos(phi)[..., None], a * scale[..., None]], axis=-1)


def exp(v: ArrayLike) -> Array:
    """Unit quaternions ``(cos |v|, sin |v| · v/|v|)`` of finite vectors ``v`` (..., 3)."""
    a = real_array(v, "v", (3,), _VECTOR_SHAPE)
    return _exp(a, _length(a))


def angle_between(a: ArrayLike, b: ArrayLike) -> Array:
    """Rotation angle (radians, in [0, π]) taking rotation ``a`` to rotation ``b``.

    ``q`` and ``-q`` count as the same rotation; both are normalised first and
    broadcast.  Uses ``atan2`` of the relative quaternion's parts, accurate for tiny
    and for half-turn angles alike.
    """
    p, q = normalised(a, "a"), normalised(b, "b")
    broadcast_shape([("a", p.shape[:-1]), ("b", q.shape[:-1])])
    rel = _mul(_conj(p), q)
    return 2.0 * np.arctan2(np.linalg.norm(rel[..., 1:], axis=-1), np.abs(rel[..., 0]))


def _pair(q0: ArrayLike, q1: ArrayLike, u: ArrayLike) -> tuple[Array, Array, Array, NDArray[np.bool_]]:
    """The keys normalised, the parameter, and where the shorter way is via ``-q1``."""
    r0 = real_array(q0, "q0", (4,), _SHAPE, finite=False)
    r1 = real_array(q1, "q1", (4,), _SHAPE, finite=False)
    a, b = _rotations(r0, "q0"), _rotations(r1, "q1")
    t = real_array(u, "u")
    broadcast_shape([("q0", a.shape[:-1]), ("q1", b.shape[:-1]), ("u", t.shape)])
    return a, b, t, _opposed(r0, r1, a, b)


def _opposed(raw_a: Array, raw_b: Array, a: Array, b: Array) -> NDArray[np.bool_]:
    """Where ``a · b < 0`` for unit ``a``, ``b`` (the shorter way from ``a`` is to ``-b``),
    except where the quaternions as given (``raw_a``, ``raw_b``) are exactly orthogonal:
    keys a half-turn apart (``q0 · q1 = 0``) keep their signs, whatever the rounding of
    their normalisation made of the dot product (a few 1e-17 either way)."""
    d = np.einsum("...i,...i->...", a, b)
    negative = d < 0
    if not np.any(negative & (d > -1e-12)):
        return np.asarray(negative)
    with np.errstate(over="ignore", under="ignore", invalid="ignore"):
        raw = np.einsum("...i,...i->...", raw_a, raw_b)
    return np.asarray(negative & ~((raw == 0) & (d > -1e-12)))


def nlerp(q0: ArrayLike, q1: ArrayLike, u: ArrayLike) -> Array:
    """Normalised linear interpolation along the shorter arc.

    Parameters
    ----------
    q0, q1 : array_like, shape (..., 4)
        Rotations (w, x, y, z), normalised first; they broadcast against ``u``.
    u : array_like, shape (...)
        Interpolation parameter, 0 at ``q0`` and 1 at ``q1``; finite.

    Returns
    -------
    ndarray, shape (..., 4)
    """
    a, b, t, opposed = _pair(q0, q1, u)
    t = t[..., None]
    sign = np.where(opposed[..., None], -1.0, 1.0)
    # |(1 - u) a + u b| >= 1/√2 for unit a, b in one hemisphere: never zero.
    q = (1.0 - t) * a + t * (sign * b)
    return q / _norm(q)[..., None]


def slerp(q0: ArrayLike, q1: ArrayLike, u: ArrayLike, shortest: bool = True) -> Array:
    """Spherical linear interpolation (constant angular velocity).

    Parameters
    ----------
    q0, q1 : array_like, shape (..., 4)
        Rotations (w, x, y, z); **they need not be unit: they are normalised first**
        (a zero or non-finite quaternion is refused).  They broadcast against each
        other and ``u``.
    u : array_like, shape (...)
        0 at ``q0``, 1 at ``q1``; finite values outside [0, 1] extrapolate along the
        arc (any distance: the result stays a unit quaternion).
    shortest : bool
        Take ``-q1`` when ``q0 · q1 < 0`` (the shorter way round).  With ``False`` the
        keys are joined as given, the long way when ``q0 · q1 < 0``; ``q1 = -q0``
        (within 1e-6 radians) is then refused: no single arc joins them.

    Returns
    -------
    ndarray, shape (..., 4)
        Unit quaternions.  Where ``q0`` and ``q1`` are within 1e-6 radians the
        normalised lerp is returned (the same to rounding).

    Raises
    ------
    InvalidParameterError
        Not quaternions of shape (..., 4), a zero or non-finite one, shapes that do
        not broadcast, a non-finite ``u``, opposite keys with ``shortest=False``.
    """
    if not isinstance(shortest, (bool, np.bool_)):
        raise InvalidParameterError(f"`shortest` must be True or False, got {shortest!r}.", "shortest")
    a, b, t, opposed = _pair(q0, q1, u)
    if shortest:
        # Strictly negative: at exactly a half-turn (dot 0) q1 is kept as given.
        b = np.where(opposed[..., None], -b, b)
    # θ from atan2 of |a - b| and |a + b| stays accurate near 0 and near π, where
    # arccos(dot) loses half the digits.
    theta = _arc(a, b)
    if not shortest:
        _not_opposite(theta, "q1", "q0")
    q = _along_arc(a, b, theta, t)
    if not shortest and np.any(theta > 0.5 * math.pi):
        # The long way: the weights grow as 1/sin θ, and with them the rounding.
        q = q / _norm(q)[..., None]
    if t.size and not (t.min() >= -_NEAR and t.max() <= _NEAR):
        q = _extrapolated(a, b, theta, t, q)
    return q


def _norm(a: Array) -> Array:
    """Length over the last axis (einsum: twice as fast as ``np.linalg.norm`` here)."""
    return np.sqrt(np.einsum("...i,...i->...", a, a))


def _arc(a: Array, b: Array) -> Array:
    """Angle on the 4D sphere between unit quaternions, accurate at 0 and π."""
    return 2.0 * np.arctan2(_norm(a - b), _norm(a + b))


def _along_arc(a: Array, b: Array, theta: Array, t: Array) -> Array:
    """``sin((1-t)θ)/sin θ · a + sin(tθ)/sin θ · b``; nlerp where θ is tiny."""
    small = theta < _SMALL_ANGLE
    if not np.any(small):
        sin_theta = np.sin(theta)
        return _combine(np.sin((1.0 - t) * theta) / sin_theta, np.sin(t * theta) / sin_theta, a, b)
    sin_theta = np.where(small, 1.0, np.sin(theta))
    w0 = np.where(small, 1.0 - t, np.sin((1.0 - t) * theta) / sin_theta)
    w1 = np.where(small, t, np.sin(t * theta) / sin_theta)
    q = _combine(w0, w1, a, b)
    return q / _norm(q)[..., None]


def _combine(w0: Array, w1: Array, a: Array, b: Array) -> Array:
    """``w0 a + w1 b`` over the samples; one matrix product when ``a`` and ``b`` are
    single quaternions (broadcasting a length-4 axis is several times slower)."""
    if a.ndim == 1 and b.ndim == 1:
        return np.stack([w0, w1], axis=-1) @ np.stack([a, b])
    return w0[..., None] * a + w1[..., None] * b


def _extrapolated(a: Array, b: Array, theta: Array, t: Array, q: Array) -> Array:
    """``q`` with the samples at ``|t| > _NEAR`` recomputed for far extrapolation.

    nlerp is slerp only while ``|t| θ`` is small, and the weights' rounding grows with
    ``|t|``: far out the sines of the full angles are used even for tiny ``θ`` (only
    ``θ = 0``, one quaternion, is a constant), and the result is renormalised.
    """
    shape = q.shape[:-1]
    far = np.broadcast_to(np.abs(t) > _NEAR, shape)
    af = np.broadcast_to(a, q.shape)[far]
    bf = np.broadcast_to(b, q.shape)[far]
    th = np.broadcast_to(theta, shape)[far]
    tf = np.broadcast_to(t, shape)[far]
    same = th == 0.0
    sin_theta = np.where(same, 1.0, np.sin(th))
    w0 = np.where(same, 1.0, np.sin((1.0 - tf) * th) / sin_theta)
    w1 = np.where(same, 0.0, np.sin(tf * th) / sin_theta)
    qf = w0[:, None] * af + w1[:, None] * bf
    out = np.array(q)
    out[far] = qf / _norm(qf)[..., None]
    return out


def _slerp_as_given(a: Array, b: Array, t: Array) -> Array:
    """slerp of unit quaternions without the shortest-arc flip (control points)."""
    return _along_arc(a, b, _arc(a, b), t)


def bezier(q0: ArrayLike, a: ArrayLike, b: ArrayLike, q1: ArrayLike, u: ArrayLike) -> Array:
    """Cubic Bézier curves of quaternions by de Casteljau's algorithm with slerp.

    The curve starts at ``q0`` heading for ``a`` and ends at ``q1`` coming from ``b``;
    its angular velocity at ``u = 0`` is ``6 log(q0⁻¹ a)`` (three times the control
    arc, in rotation angle), as a Euclidean cubic's derivative is three times its
    first leg.

    Parameters
    ----------
    q0, a, b, q1 : array_like, shape (..., 4)
        Rotations, normalised first; they broadcast.  Consecutive ones should lie in
        one hemisphere (slerp here does not flip them, the control points are used as
        given); consecutive ones that are opposite (within 1e-6 radians) are refused.
    u : array_like, shape (...)
        In [0, 1].

    Returns
    -------
    ndarray, shape (..., 4)
    """
    p0, pa, pb, p1 = (normalised(x, n) for x, n in ((q0, "q0"), (a, "a"), (b, "b"), (q1, "q1")))
    t = _unit_interval(u, "u")
    broadcast_shape([("q0", p0.shape[:-1]), ("a", pa.shape[:-1]), ("b", pb.shape[:-1]), ("q1", p1.shape[:-1]), ("u", t.shape)])
    arcs = (_arc(p0, pa), _arc(pa, pb), _arc(pb, p1))
    for (name, other), theta in zip((("a", "q0"), ("b", "a"), ("q1", "b")), arcs):
        _not_opposite(theta, name, other)
    q = _bezier(p0, pa, pb, p1, t, arcs)
    if any(np.any(theta > 0.5 * math.pi) for theta in arcs):
        # Control legs beyond a hemisphere: intermediate points may be far apart too.
        q = q / _norm(q)[..., None]
    return q


def _bezier(q0: Array, a: Array, b: Array, q1: Array, u: Array, arcs: tuple[Array, Array, Array] | None) -> Array:
    """De Casteljau with slerp; ``arcs`` are the control legs' angles when known."""
    t01, t12, t23 = arcs if arcs is not None else (_arc(q0, a), _arc(a, b), _arc(b, q1))
    p01 = _along_arc(q0, a, t01, u)
    p12 = _along_arc(a, b, t12, u)
    p23 = _along_arc(b, q1, t23, u)
    p012 = _slerp_as_given(p01, p12, u)
    p123 = _slerp_as_given(p12, p23, u)
    return _slerp_as_given(p012, p123, u)


def squad(q0: ArrayLike, s0: ArrayLike, s1: ArrayLike, q1: ArrayLike, u: ArrayLike) -> Array:
    """Shoemake's squad: ``slerp(slerp(q0, q1, u), slerp(s0, s1, u), 2u(1 - u))``.

    Shoemake, "Quaternion calculus and fast animation" (SIGGRAPH 1987 course notes).

    Parameters
    ----------
    q0, q1 : array_like, shape (..., 4)
        The keys at the ends of the segment (one hemisphere), normalised first.
    s0, s1 : array_like, shape (..., 4)
        The segment's inner quadrangle points: the outgoing one at ``q0`` and the
        incoming one at ``q1`` (:func:`squad_controls`; for evenly spaced keys
        Shoemake's :func:`squad_points` ``s[i], s[i + 1]``).
    u : array_like, shape (...)
        In [0, 1].
    """
    p0, a, b, p1 = (normalised(x, n) for x, n in ((q0, "q0"), (s0, "s0"), (s1, "s1"), (q1, "q1")))
    t = _unit_interval(u, "u")
    broadcast_shape([("q0", p0.shape[:-1]), ("s0", a.shape[:-1]), ("s1", b.shape[:-1]), ("q1", p1.shape[:-1]), ("u", t.shape)])
    outer, inner = _arc(p0, p1), _arc(a, b)
    _not_opposite(outer, "q1", "q0")
    _not_opposite(inner, "s1", "s0")
    return _squad(p0, a, b, p1, t, outer, inner, bool(np.any(outer > 0.5 * math.pi) or np.any(inner > 0.5 * math.pi)))


def _squad(q0: Array, s0: Array, s1: Array, q1: Array, u: Array, outer: Array, inner: Array, wide: bool) -> Array:
    """squad of unit quaternions, the outer and inner arcs' angles given; ``wide``: some
    arc is beyond a hemisphere (renormalise the result)."""
    p = _along_arc(q0, q1, outer, u)
    s = _along_arc(s0, s1, inner, u)
    theta = _arc(p, s)
    q = _along_arc(p, s, theta, 2.0 * u * (1.0 - u))
    if wide or np.any(theta > 0.5 * math.pi):
        # Arcs beyond a hemisphere (very uneven key spacing): renormalise the rounding away.
        q = q / _norm(q)[..., None]
    return q


# ------------------------------------------------------------------ keys
def _hemisphere(a: Array, raw: Array | None) -> Array:
    """Unit keys ``a`` with consecutive ones in one hemisphere; with ``raw`` (the keys as
    given) keys exactly a half-turn apart keep their signs, else every dot product of
    the result is >= 0 exactly."""
    if len(a) < 2:
        return a.copy()
    if raw is None:
        flip = np.einsum("ij,ij->i", a[1:], a[:-1]) < 0
    else:
        flip = _opposed(raw[1:], raw[:-1], a[1:], a[:-1])
    step = np.where(flip, -1.0, 1.0)
    return a * np.concatenate([[1.0], np.cumprod(step)])[:, None]


def _hemisphere_keys(keys: ArrayLike, name: str, shape: str = _KEYS_SHAPE, half_turns: bool = True) -> Array:
    raw = real_array(keys, name, (4,), shape, ndim=2, finite=False)
    return _hemisphere(_rotations(raw, name), raw if half_turns else None)


def hemisphere_keys(q: ArrayLike) -> Array:
    """Keys (n, 4), normalised, with signs flipped so consecutive keys satisfy ``q[i] · q[i-1] >= 0``.

    Keys exactly a half-turn apart as given (``q[i] · q[i-1] = 0``) keep their signs
    (the user's choice of direction), their dot product then 0 to rounding.
    """
    return _hemisphere_keys(q, "q")


def _segment_logs(keys: Array) -> Array:
    """``log(q_i⁻¹ q_{i+1})`` per segment, (n-1, 3): the arc of each segment, half its rotation vector."""
    return _log(_mul(_conj(keys[:-1]), keys[1:]))


def _omega(arcs: Array, dt: Array) -> Array:
    """Catmull-Rom angular velocities at the keys (log vectors per unit time), (n, 3)."""
    per_time = arcs / dt[:, None]  # (n-1, 3)
    omega = np.empty((len(arcs) + 1, 3))
    omega[0], omega[-1] = per_time[0], per_time[-1]
    omega[1:-1] = 0.5 * (per_time[:-1] + per_time[1:])
    return omega


def key_angular_velocities(keys: ArrayLike, times: ArrayLike) -> Array:
    """Body-frame angular velocity at each key, as ``log`` vectors per unit time, (n, 3).

    Catmull-Rom in the tangent spaces: the average of the arcs to the neighbours per
    unit time (``log(q_i⁻¹ q_{i+1}) / Δt_i``; a relative rotation has the same axis in
    either key's frame).  The end keys take their one neighbour's arc.

    Parameters
    ----------
    keys : array_like, shape (n, 4)
        Rotations, ``n >= 2``, normalised first (signs as given).
    times : array_like, shape (n,)
        Finite, strictly increasing.
    """
    q = _keys(keys, "keys", 2)
    t = _key_times(times, len(q))
    return _omega(_segment_logs(q), np.diff(t))


def _squad_points(keys: Array) -> Array:
    s = keys.copy()
    if len(keys) > 2:
        inv = _conj(keys[1:-1])
        tangent = _log(_mul(inv, keys[2:])) + _log(_mul(inv, keys[:-2]))
        s[1:-1] = _mul(keys[1:-1], _exp(-0.25 * tangent))
    return s


def squad_points(keys: ArrayLike) -> Array:
    """Shoemake's inner points ``s_i = q_i exp(-(log(q_i⁻¹q_{i+1}) + log(q_i⁻¹q_{i-1})) / 4)``.

    The end keys are their own inner points.  These make squad's angular velocity
    continuous for **evenly spaced** keys only; :func:`squad_controls` with the key
    times is the general case.  ``keys`` : shape (n, 4), ``n >= 1``, one hemisphere,
    normalised first.
    """
    return _squad_points(_keys(keys, "keys", 1))


def _squad_controls(keys: Array, times: Array, arcs: Array) -> tuple[Array, Array]:
    """Outgoing and incoming inner points of each segment, (n-1, 4) each (see squad_controls)."""
    n = len(keys)
    dt = np.diff(times)
    lead = np.zeros((n - 1, 3))   # log(q_i⁻¹ a_i)
    trail = np.zeros((n - 1, 3))  # log(q_{i+1}⁻¹ b_i)
    if n > 2:
        # a_i = q_i exp((Δt_i/Δt_{i-1} · L_{i-1} - L_i) / 4), i = 1 .. n-2;
        # b_i = q_{i+1} exp(-(Δt_i/Δt_{i+1} · L_{i+1} - L_i) / 4), i = 0 .. n-3.
        lead[1:] = 0.25 * ((dt[1:] / dt[:-1])[:, None] * arcs[:-1] - arcs[1:])
        trail[:-1] = -0.25 * ((dt[:-1] / dt[1:])[:, None] * arcs[1:] - arcs[:-1])
    return _mul(keys[:-1], _exp(lead)), _mul(keys[1:], _exp(trail))


def squad_controls(keys: ArrayLike, times: ArrayLike | None = None) -> tuple[Array, Array]:
    """Squad's inner points for keys at any times: segment ``i`` is
    ``squad(keys[i], a[i], b[i], keys[i + 1], u)``.

    Shoemake's points (:func:`squad_points`, Shoemake 1987) give squad the angular
    velocity ``(L_{i-1} + L_i) / 2`` per unit *segment parameter* at key ``i``
    (``L_i = log(q_i⁻¹ q_{i+1})``), which is continuous in time only when the
    intervals are equal.  For unequal intervals the neighbouring arc is scaled by the
    ratio of the intervals, one inner point on each side of a key (the adjustment of
    Michael Boyle's numpy-quaternion, ``quaternion.squad``)::

        a_i = q_i     exp((Δt_i / Δt_{i-1} · L_{i-1} - L_i) / 4)
        b_i = q_{i+1} exp(-(Δt_i / Δt_{i+1} · L_{i+1} - L_i) / 4)

    so the angular velocity at key ``i`` is ``(L_{i-1}/Δt_{i-1} + L_i/Δt_i) / 2`` per
    unit time from both sides: the Catmull-Rom velocity of
    :func:`key_angular_velocities`, the same as ``bezier``'s.  The end keys are their
    own outer points (``a_0 = q_0``, ``b_{n-2} = q_{n-1}``).  With equal intervals
    these are Shoemake's points.

    Parameters
    ----------
    keys : array_like, shape (n, 4)
        Rotations, ``n >= 2``, one hemisphere (:func:`hemisphere_keys`), normalised first.
    times : array_like, shape (n,), optional
        Finite, strictly increasing key times; by default evenly spaced.

    Returns
    -------
    a, b : ndarray, shape (n - 1, 4)
        The outgoing inner point of each segment's first key and the incoming one of
        its last.
    """
    q = _keys(keys, "keys", 2)
    t = np.arange(len(q), dtype=np.float64) if times is None else _key_times(times, len(q))
    return _squad_controls(q, t, _segment_logs(q))


def interpolate_keys(keys: ArrayLike, times: ArrayLike, at: ArrayLike, method: str = "bezier") -> Array:
    """Interpolate orientation keys at increasing times.

    Parameters
    ----------
    keys : array_like, shape (n, 4)
        Rotations (w, x, y, z), ``n >= 1``, normalised first (a zero one is refused);
        signs are then made consecutive (:func:`hemisphere_keys`) so every segment
        takes the shorter arc.
    times : array_like, shape (n,)
        Finite, strictly increasing key times (frames, distances: any unit).
    at : array_like, any shape
        Where to evaluate; before the first key and after the last the end key holds
        (infinities included); NaN is refused.
    method : {"nlerp", "slerp", "bezier", "squad"}
        ``bezier``: control points ``q_i exp(±ω_i Δt/3)`` from Catmull-Rom angular
        velocities ``ω_i`` (:func:`key_angular_velocities`), so the curve passes
        through the keys with continuous angular velocity even for unevenly spaced
        keys.  ``squad``: Shoemake's construction with the inner points adjusted for
        unequal intervals (:func:`squad_controls`), continuous angular velocity too
        (the same velocity at the keys as ``bezier``).  Both reach their inner
        points along principal arcs, so this holds while the arc a key's velocity
        carries into a segment (``|ω_i| Δt / 3`` for ``bezier``, the quarter of the
        time-scaled neighbouring arc for ``squad``) is under π on the 4D sphere, a
        full turn of rotation; keys spaced very unevenly and turning fast (one
        interval some 30 times its neighbour's) can exceed it, and the velocity
        then jumps at that key (the result is still unit and through the keys).

    Returns
    -------
    ndarray, shape ``at.shape + (4,)``

    Raises
    ------
    InvalidParameterError
        Unknown method, shapes that do not match, times not increasing, a zero or
        non-finite key, NaN in ``at``.
    """
    if not isinstance(method, str) or method not in METHODS:
        raise InvalidParameterError(
            f"Unknown quaternion interpolation {method!r}; choose one of {', '.join(METHODS)} for `method`.", "method"
        )
    q = _hemisphere_keys(keys, "keys")
    if len(q) == 0:
        raise InvalidParameterError("`keys` is empty; give at least 1 orientation key(s).", "keys")
    t = _key_times(times, len(q))
    x = real_array(at, "at", finite=False)
    if np.isnan(x).any():
        raise InvalidParameterError(f"`at` is NaN{index_text(np.isnan(x))}; give the times to evaluate at as numbers.", "at")
    if len(q) == 1:
        return np.broadcast_to(q[0], x.shape + (4,)).copy()
    seg = np.clip(np.searchsorted(t, x, side="right") - 1, 0, len(q) - 2)
    with np.errstate(invalid="ignore"):  # ±inf - t: clipped to the end keys below
        start = np.take(t, seg)
        u = np.clip((x - start) / (np.take(t, seg + 1) - start), 0.0, 1.0)
    # np.take gathers rows several times faster than fancy indexing.
    q0, q1 = np.take(q, seg, axis=0), np.take(q, seg + 1, axis=0)
    if method == "nlerp":
        # The keys are one hemisphere already: no flip (and none at a half-turn).
        w = u[..., None]
        r = (1.0 - w) * q0 + w * q1
        return r / _norm(r)[..., None]
    # One angle per segment, not per sample (the keys are already in one hemisphere).
    outer = _arc(q[:-1], q[1:])
    if method == "slerp":
        return _along_arc(q0, q1, np.take(outer, seg), u)
    arcs = _segment_logs(q)
    if method == "squad":
        a, b = _squad_controls(q, t, arcs)
        inner = _arc(a, b)
        wide = bool(np.any(outer > 0.5 * math.pi) or np.any(inner > 0.5 * math.pi))
        return _squad(q0, np.take(a, seg, axis=0), np.take(b, seg, axis=0), q1, u, np.take(outer, seg), np.take(inner, seg), wide)
    omega = _omega(arcs, np.diff(t))
    dt = np.diff(t)
    # The cubic's end derivative is three times its first leg, so a leg of a third
    # of the arc the key's angular velocity covers in the segment: q_i exp(ω Δt / 3).
    ctrl_out = _mul(q[:-1], _exp(omega[:-1] * dt[:, None] / 3.0))
    ctrl_in = _mul(q[1:], _exp(-omega[1:] * dt[:, None] / 3.0))
    legs = (_arc(q[:-1], ctrl_out), _arc(ctrl_out, ctrl_in), _arc(ctrl_in, q[1:]))
    arcs3 = (np.take(legs[0], seg), np.take(legs[1], seg), np.take(legs[2], seg))
    r = _bezier(q0, np.take(ctrl_out, seg, axis=0), np.take(ctrl_in, seg, axis=0), q1, u, arcs3)
    if any(np.any(leg > 0.5 * math.pi) for leg in legs):
        # Very uneven spacing gives control legs beyond a hemisphere: renormalise.
        r = r / _norm(r)[..., None]
    return r
