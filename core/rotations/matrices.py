"""Rotations as matrices, quaternions and Euler angles, vectorised over samples.

Conventions (the same as Blender's ``mathutils``):

* quaternions are stored **w, x, y, z** (scalar first), shape (..., 4);
* rotation matrices act on column vectors, shape (..., 3, 3); the columns are the
  images of the local X, Y, Z axes;
* an Euler order such as ``"XYZ"`` applies X first, then Y, then Z, i.e.
  ``R = Rz @ Ry @ Rx``; angles are stored per axis (x, y, z) in radians, whatever the
  order.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import InvalidParameterError

EULER_ORDERS = ("XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX")


def quaternion_from_matrix(matrix: ArrayLike) -> NDArray[np.float64]:
    """Unit quaternions (w, x, y, z) of rotation matrices.

    Uses the largest of the four diagonal combinations for each sample (Shepperd's
    method), so it is accurate for every rotation including 180-degree turns.

    Parameters
    ----------
    matrix : array_like, shape (..., 3, 3)
        Rotation matrices (orthonormal, determinant +1).

    Returns
    -------
    ndarray, shape (..., 4)
        Quaternions with ``w >= 0`` where that choice is free.
    """
    m = np.asarray(matrix, dtype=np.float64)
    if m.shape[-2:] != (3, 3):
        raise InvalidParameterError(f"`matrix` must have shape (..., 3, 3), got {m.shape}.", "matrix")
    m00, m11, m22 = m[..., 0, 0], m[..., 1, 1], m[..., 2, 2]
    trace = m00 + m11 + m22
    # Four candidates, each well conditioned when its leading term is large.
    cand = np.stack(
        [
            np.stack([1.0 + trace, m[..., 2, 1] - m[..., 1, 2], m[..., 0, 2] - m[..., 2, 0], m[..., 1, 0] - m[..., 0, 1]], -1),
            np.stack([m[..., 2, 1] - m[..., 1, 2], 1.0 + m00 - m11 - m22, m[..., 0, 1] + m[..., 1, 0], m[..., 0, 2] + m[..., 2, 0]], -1),
            np.stack([m[..., 0, 2] - m[..., 2, 0], m[..., 0, 1] + m[..., 1, 0], 1.0 - m00 + m11 - m22, m[..., 1, 2] + m[..., 2, 1]], -1),
            np.stack([m[..., 1, 0] - m[..., 0, 1], m[..., 0, 2] + m[..., 2, 0], m[..., 1, 2] + m[..., 2, 1], 1.0 - m00 - m11 + m22], -1),
        ],
        axis=-2,
    )  # (..., 4 candidates, 4 components)
    lead = np.stack([1.0 + trace, 1.0 + m00 - m11 - m22, 1.0 - m00 + m11 - m22, 1.0 - m00 - m11 + m22], -1)
    best = np.argmax(lead, axis=-1)
    q = np.take_along_axis(cand, best[..., None, None], axis=-2)[..., 0, :]
    q /= np.linalg.norm(q, axis=-1, keepdims=True)
    return np.where(q[..., :1] < 0, -q, q)


def matrix_from_quaternion(quaternion: ArrayLike) -> NDArray[np.float64]:
    """Rotation matrices of quaternions (w, x, y, z); they need not be unit length.

    Parameters
    ----------
    quaternion : array_like, shape (..., 4)

    Returns
    -------
    ndarray, shape (..., 3, 3)
    """
    q = np.asarray(quaternion, dtype=np.float64)
    if q.shape[-1] != 4:
        raise InvalidParameterError(f"`quaternion` must have shape (..., 4), got {q.shape}.", "quaternion")
    q = q / np.linalg.norm(q, axis=-1, keepdims=True)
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

    Returns
    -------
    ndarray, shape (F, 4)
    """
    q = np.array(quaternion, dtype=np.float64)
    if q.ndim != 2 or q.shape[1] != 4:
        raise InvalidParameterError(f"`quaternion` must have shape (F, 4), got {q.shape}.", "quaternion")
    if len(q) < 2:
        return q
    step = np.where(np.einsum("ij,ij->i", q[1:], q[:-1]) < 0, -1.0, 1.0)
    sign = np.concatenate([[1.0], np.cumprod(step)])
    return q * sign[:, None]


def _euler_axes(order: str) -> tuple[int, int, int, float]:
    if order not in EULER_ORDERS:
        raise InvalidParameterError(
            f"Unknown Euler order {order!r}; choose one of {', '.join(EULER_ORDERS)}.", "order"
        )
    i, j, k = ("XYZ".index(c) for c in order)
    parity = 1.0 if (j - i) % 3 == 1 else -1.0
    return i, j, k, parity


def euler_from_matrix(matrix: ArrayLike, order: str = "XYZ") -> NDArray[np.float64]:
    """Euler angles (x, y, z) of rotation matrices for a Blender rotation order.

    Parameters
    ----------
    matrix : array_like, shape (..., 3, 3)
    order : str
        One of :data:`EULER_ORDERS`; ``"XYZ"`` means ``R = Rz @ Ry @ Rx``.

    Returns
    -------
    ndarray, shape (..., 3)
        Angles in radians, the middle rotation within [-pi/2, pi/2].  At gimbal lock
        (middle angle +-pi/2) the last rotation is set to 0.
    """
    m = np.asarray(matrix, dtype=np.float64)
    i, j, k, p = _euler_axes(order)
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
        Angles in radians, stored per axis.
    order : str
        One of :data:`EULER_ORDERS`; ``"XYZ"`` gives ``Rz @ Ry @ Rx``.

    Returns
    -------
    ndarray, shape (..., 3, 3)
    """
    e = np.asarray(euler, dtype=np.float64)
    if e.shape[-1:] != (3,):
        raise InvalidParameterError(f"`euler` must have shape (..., 3), got {e.shape}.", "euler")
    _euler_axes(order)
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
        Angles (x, y, z) in radians.
    order : str

    Returns
    -------
    ndarray, shape (F, 3)
    """
    e = np.array(euler, dtype=np.float64)
    if e.ndim != 2 or e.shape[1] != 3:
        raise InvalidParameterError(f"`euler` must have shape (F, 3), got {e.shape}.", "euler")
    i, j, k, _ = _euler_axes(order)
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
