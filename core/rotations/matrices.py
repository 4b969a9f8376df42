"""Rotations as matrices, quaternions and Euler angles, vectorised over samples.

Conventions (the same as Blender's ``mathutils``):

* quaternions are stored **w, x, y, z** (scalar first), shape (..., 4);
* rotation matrices act on column vectors, shape (..., 3, 3); the columns are the
  images of the local X, Y, Z axes;
* an Euler order such as ``"XYZ"`` applies X first, then Y, then Z, i.e.
  ``R = Rz @ Ry @ Rx``; angles are stored per axis (x, y, z) in radians, whatever the
  order.

Arguments are checked where they enter (an :class:`~..errors.InvalidParameterError`
naming the argument and the shape expected): ints and floats are converted to
float64, anything else, NaN and infinities are refused.  A matrix that stands for a
rotation but is not orthonormal to rounding (scaled, sheared, drifted) is replaced by
the **nearest rotation** (the orthogonal factor of its polar decomposition, by SVD:
the same as scipy's ``Rotation.from_matrix``); a singular or a reflecting matrix
(determinant <= 0) has no nearest rotation and is refused.  Quaternions need not be
unit: they are normalised (the zero quaternion is refused).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..checks import index_text, real_array
from ..errors import InvalidParameterError
from .quaternion import _hemisphere_keys, normalised

EULER_ORDERS = ("XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX")

#: A matrix whose columns are orthonormal to this (|MᵀM - I| entrywise) with a positive
#: determinant is a rotation as given; others are replaced by the nearest rotation.
_ORTHONORMAL = 1e-12

#: Smallest singular value at most this fraction of the largest: singular, no rotation.
_SINGULAR = 1e-12

#: Euler angles beyond this (a million turns) cannot be shifted by whole turns in
#: float64 without losing the rotation (the shift's rounding reaches 1e-9 radians).
_EULER_LIMIT = 2.0 * math.pi * 1e6

_MATRIX_SHAPE = "(..., 3, 3)"


def _matrices(matrix: ArrayLike, name: str) -> NDArray[np.float64]:
    return real_array(matrix, name, (3, 3), _MATRIX_SHAPE)


def _at(flat_index: int, shape: tuple[int, ...]) -> str:
    """" at index (i, j)" of a flat index into ``shape`` ("" for a single matrix)."""
    if not shape:
        return ""
    return f" at index {tuple(int(i) for i in np.unravel_index(flat_index, shape))}"


def nearest_rotations(matrix: ArrayLike, name: str = "matrix") -> NDArray[np.float64]:
    """Rotation matrices nearest to ``matrix`` (Frobenius norm), shape (..., 3, 3).

    A matrix orthonormal to rounding (``|MᵀM - I| <= 1e-12``) with a positive
    determinant is returned as it is; any other is replaced by the orthogonal factor
    ``U Vᵀ`` of its polar decomposition (from the SVD ``M = U Σ Vᵀ``), the nearest
    rotation -- for ``M = R S`` with ``S`` a positive scale, ``R`` itself.

    Raises
    ------
    InvalidParameterError
        Naming ``name`` and the index: not (..., 3, 3) finite numbers, a singular
        matrix (smallest singular value at most 1e-12 of the largest: a zero scale,
        the zero matrix) or a reflection (determinant < 0: a mirroring scale).
    """
    m = _matrices(matrix, name)
    flat = m.reshape(-1, 3, 3)
    # The nine entries as contiguous (F,) rows: the Gram matrix of the columns and the
    # determinant written out on them are several times faster than einsum or matmul
    # on (F, 3, 3) stacks.
    m00, m01, m02, m10, m11, m12, m20, m21, m22 = np.ascontiguousarray(flat.reshape(-1, 9).T)
    with np.errstate(over="ignore", invalid="ignore"):
        dev = np.abs(m00 * m00 + m10 * m10 + m20 * m20 - 1.0)
        dev = np.maximum(dev, np.abs(m01 * m01 + m11 * m11 + m21 * m21 - 1.0))
        dev = np.maximum(dev, np.abs(m02 * m02 + m12 * m12 + m22 * m22 - 1.0))
        dev = np.maximum(dev, np.abs(m00 * m01 + m10 * m11 + m20 * m21))
        dev = np.maximum(dev, np.abs(m00 * m02 + m10 * m12 + m20 * m22))
        dev = np.maximum(dev, np.abs(m01 * m02 + m11 * m12 + m21 * m22))
        det = m00 * (m11 * m22 - m12 * m21) - m01 * (m10 * m22 - m12 * m20) + m02 * (m10 * m21 - m11 * m20)
    fine = (dev <= _ORTHONORMAL) & (det > 0)
    if fine.all():
        return m
    bad = np.flatnonzero(~fine)
    sub = flat[bad]
    size = np.abs(sub).max(axis=(-2, -1))
    scaled = sub / np.where(size > 0, size, 1.0)[:, None, None]  # huge or tiny entries: SVD in range
    u, sigma, vt = np.linalg.svd(scaled)
    singular = ~(sigma[:, -1] > _SINGULAR * sigma[:, 0])
    if singular.any():
        k = int(np.flatnonzero(singular)[0])
        ratio = float(sigma[k, -1] / sigma[k, 0]) if sigma[k, 0] > 0 else 0.0
        raise InvalidParameterError(
            f"`{name}` is singular{_at(int(bad[k]), m.shape[:-2])} (its smallest singular value is {ratio:.3g} of "
            "its largest: a zero scale); a singular matrix has no rotation.",
            name,
        )
    # det(U Vᵀ) = ±1 is the sign of det(M) (Σ > 0): -1 is a reflection.
    rot = u @ vt
    sign = np.linalg.det(rot)
    mirrored = sign < 0
    if mirrored.any():
        k = int(np.flatnonzero(mirrored)[0])
        raise InvalidParameterError(
            f"`{name}` is a reflection{_at(int(bad[k]), m.shape[:-2])} (determinant < 0: a negative scale mirrors "
            "it); a rotation matrix has determinant +1.",
            name,
        )
    out = flat.copy()
    out[bad] = rot
    return out.reshape(m.shape)


def quaternion_from_matrix(matrix: ArrayLike) -> NDArray[np.float64]:
    """Unit quaternions (w, x, y, z) of rotation matrices.

    Uses the largest of the four diagonal combinations for each sample (Shepperd's
    method), so it is accurate for every rotation including 180-degree turns.

    Parameters
    ----------
    matrix : array_like, shape (..., 3, 3)
        Rotation matrices.  One that is not orthonormal (scaled, sheared, drifted by
        rounding) stands for its nearest rotation (:func:`nearest_rotations`, as
        scipy's ``Rotation.from_matrix``); singular and reflecting ones are refused.

    Returns
    -------
    ndarray, shape (..., 4)
        Quaternions with ``w >= 0`` where that choice is free.

    Raises
    ------
    InvalidParameterError
        Not (..., 3, 3) finite numbers; a singular or reflecting matrix (named by index).
    """
    m = nearest_rotations(matrix, "matrix")
    # The nine entries as contiguous (F,) rows (several times faster than strided views).
    m00, m01, m02, m10, m11, m12, m20, m21, m22 = np.ascontiguousarray(m.reshape(-1, 9).T)
    trace = m00 + m11 + m22
    # Four candidates, each well conditioned when its leading term is large.
    cand = np.array(
        [
            [1.0 + trace, m21 - m12, m02 - m20, m10 - m01],
            [m21 - m12, 1.0 + m00 - m11 - m22, m01 + m10, m02 + m20],
            [m02 - m20, m01 + m10, 1.0 - m00 + m11 - m22, m12 + m21],
            [m10 - m01, m02 + m20, m12 + m21, 1.0 - m00 - m11 + m22],
        ]
    )  # (4 candidates, 4 components, F)
    lead = np.array([1.0 + trace, 1.0 + m00 - m11 - m22, 1.0 - m00 + m11 - m22, 1.0 - m00 - m11 + m22])
    best = np.argmax(lead, axis=0)
    q = np.take_along_axis(cand, best[None, None, :], axis=0)[0]  # (4, F)
    q = q / np.sqrt(np.einsum("cf,cf->f", q, q))
    q = np.where(q[0] < 0, -q, q).T
    return np.ascontiguousarray(q).reshape(m.shape[:-2] + (4,))


def matrix_from_quaternion(quaternion: ArrayLike) -> NDArray[np.float64]:
    """Rotation matrices of quaternions (w, x, y, z); they need not be unit length.

    Parameters
    ----------
    quaternion : array_like, shape (..., 4)
        Finite; normalised first (the zero quaternion is refused, naming its index).

    Returns
    -------
    ndarray, shape (..., 3, 3)
        Orthonormal, determinant +1.
    """
    q = normalised(quaternion, "quaternion")
    w, x, y, z = np.moveaxis(q, -1, 0)
    return np.stack(
        [
            np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], -1),
            np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], -1),
            np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], -1),
        ],
        axis=-2,
    )


def hemisphere_continuous(quaternion: ArrayLike) -> NDArray[np.float64]:
    """Flip signs so consecutive quaternions lie in the same hemisphere.

    ``q`` and ``-q`` are the same rotation, but interpolating keyframes between them
    takes the long way round; after this every ``q[i] . q[i-1] >= 0``.

    Parameters
    ----------
    quaternion : array_like, shape (F, 4)
        Rotations; normalised first (a zero or non-finite one is refused).

    Returns
    -------
    ndarray, shape (F, 4)
        Unit quaternions, every ``q[i] . q[i-1] >= 0`` exactly (unlike
        :func:`.quaternion.hemisphere_keys`, which keeps the signs of keys exactly a
        half-turn apart: there the sign is the user's choice of direction).
    """
    return _hemisphere_keys(quaternion, "quaternion", "(F, 4)", half_turns=False)


def _euler_axes(order: str) -> tuple[int, int, int, float]:
    if not isinstance(order, str) or order not in EULER_ORDERS:
        raise InvalidParameterError(
            f"Unknown Euler order {order!r}; choose one of {', '.join(EULER_ORDERS)} for `order`.", "order"
        )
    i, j, k = ("XYZ".index(c) for c in order)
    parity = 1.0 if (j - i) % 3 == 1 else -1.0
    return i, j, k, parity


def euler_from_matrix(matrix: ArrayLike, order: str = "XYZ") -> NDArray[np.float64]:
    """Euler angles (x, y, z) of rotation matrices for a Blender rotation order.

    Parameters
    ----------
    matrix : array_like, shape (..., 3, 3)
        Rotation matrices; one that is not orthonormal stands for its nearest
        rotation (:func:`nearest_rotations`); singular and reflecting ones are refused.
    order : str
        One of :data:`EULER_ORDERS`; ``"XYZ"`` means ``R = Rz @ Ry @ Rx``.

    Returns
    -------
    ndarray, shape (..., 3)
        Angles in radians, the middle rotation within [-pi/2, pi/2].  At gimbal lock
        (middle angle +-pi/2) the last rotation is set to 0.
    """
    i, j, k, p = _euler_axes(order)
    m = nearest_rotations(matrix, "matrix")
    # R = R_k(c) R_j(b) R_i(a): a on the first axis, b the middle, c the last.
    cb = np.hypot(m[..., i, i], m[..., j, i])
    b = np.arctan2(-p * m[..., k, i], cb)
    locked = cb < 1e-12
    a = np.where(locked, np.arctan2(-p * m[..., j, k], m[..., j, j]), np.arctan2(p * m[..., k, j], m[..., k, k]))
    c = np.where(locked, 0.0, np.arctan2(p * m[..., j, i], m[..., i, i]))
    out = np.empty(m.shape[:-2] + (3,))
    out[..., i], out[..., j], out[..., k] = a, b, c
    return out


def matrix_from_euler(euler: ArrayLike, order: str = "XYZ") -> NDArray[np.float64]:
    """Rotation matrices of Euler angles (x, y, z) for a Blender rotation order.

    Parameters
    ----------
    euler : array_like, shape (..., 3)
        Finite angles in radians, stored per axis (any size: the sines and cosines of
        huge angles are exact for the float given).
    order : str
        One of :data:`EULER_ORDERS`; ``"XYZ"`` gives ``Rz @ Ry @ Rx``.

    Returns
    -------
    ndarray, shape (..., 3, 3)
    """
    _euler_axes(order)
    e = real_array(euler, "euler", (3,), "(..., 3)")
    c, s = np.cos(e), np.sin(e)
    one, zero = np.ones_like(e[..., 0]), np.zeros_like(e[..., 0])

    def axis_matrix(k: int) -> NDArray[np.float64]:
        ck, sk = c[..., k], s[..., k]
        rows = {
            0: [[one, zero, zero], [zero, ck, -sk], [zero, sk, ck]],
            1: [[ck, zero, sk], [zero, one, zero], [-sk, zero, ck]],
            2: [[ck, -sk, zero], [sk, ck, zero], [zero, zero, one]],
        }[k]
        return np.stack([np.stack(r, -1) for r in rows], -2)

    first, middle, last = ("XYZ".index(a) for a in order)
    return axis_matrix(last) @ axis_matrix(middle) @ axis_matrix(first)


def euler_continuous(euler: ArrayLike, order: str = "XYZ") -> NDArray[np.float64]:
    """Make a sequence of Euler angles continuous from sample to sample.

    Each sample is replaced by the equivalent triple closest to the previous one: the
    principal triple or its twin ``(a + pi, pi - b, c + pi)`` (first, middle and last
    axis of ``order``), each angle shifted by a multiple of 2 pi.

    Parameters
    ----------
    euler : array_like, shape (F, 3)
        Angles (x, y, z) in radians, finite and within a million turns
        (``|angle| <= 2π·10⁶``: beyond, shifting by whole turns in float64 would move
        the rotation by more than 1e-9 radians).
    order : str

    Returns
    -------
    ndarray, shape (F, 3)
    """
    i, j, k, _ = _euler_axes(order)
    e = np.array(real_array(euler, "euler", (3,), "(F, 3)", ndim=2))
    huge = np.abs(e) > _EULER_LIMIT
    if huge.any():
        raise InvalidParameterError(
            f"`euler` has an angle of {float(e[huge][0]):g} radians{index_text(huge)}; continuous Euler angles must "
            "stay within a million turns (2π·10⁶ radians), where whole turns can be added exactly enough.",
            "euler",
        )
    twin = e.copy()
    twin[:, i] += math.pi
    twin[:, j] = math.pi - twin[:, j]
    twin[:, k] += math.pi
    tau = 2.0 * math.pi
    out = np.empty_like(e)
    if len(e) == 0:
        return out
    out[0] = e[0]
    prev = e[0]
    # Sequential by nature (each choice depends on the previous result); plain floats
    # keep this at about a microsecond per sample.
    e_list, t_list = e.tolist(), twin.tolist()
    for f in range(1, len(e)):
        best, best_d = None, math.inf
        for cand in (e_list[f], t_list[f]):
            shifted = [c + tau * round((p - c) / tau) for c, p in zip(cand, prev)]
            d = sum((s - p) ** 2 for s, p in zip(shifted, prev))
            if d < best_d:
                best, best_d = shifted, d
        out[f] = best
        prev = best
    return out
