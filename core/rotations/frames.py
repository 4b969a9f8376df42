"""Orientation frames along a path, and their mapping onto an object's local axes.

A frame is given by a *forward* direction (where the object looks or travels) and a
reference *up* direction.  :func:`rotation_from_forward_up` turns them into a
right-handed rotation matrix by sending the object's chosen forward axis (for example
``+Y``, Blender's Follow Path default, or ``-Z`` for cameras) to the forward direction
and its chosen up axis to the component of up orthogonal to forward.

The lecture's frame (u, v, w) with w forward and v = u x w is left-handed; here the
third axis is always chosen so the matrix has determinant +1.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import InvalidParameterError

#: Axis names accepted everywhere (panel, command line, specs), as (index, sign).
AXES: dict[str, tuple[int, float]] = {
    "+X": (0, 1.0), "+Y": (1, 1.0), "+Z": (2, 1.0),
    "-X": (0, -1.0), "-Y": (1, -1.0), "-Z": (2, -1.0),
}

#: Relative size below which a direction is treated as undefined.
_DEGENERATE = 1e-9


def parse_axis(name: str, parameter: str) -> tuple[int, float]:
    """Index and sign of an axis name such as ``"+Y"`` or ``"-Z"``.

    Raises
    ------
    InvalidParameterError
        If ``name`` is not one of :data:`AXES`; the message names ``parameter``.
    """
    key = str(name).strip().upper()
    if key in ("X", "Y", "Z"):
        key = "+" + key
    try:
        return AXES[key]
    except KeyError:
        raise InvalidParameterError(
            f"`{parameter}` must be one of {', '.join(AXES)}, got {name!r}.", parameter
        ) from None


def _normalise(v: NDArray[np.float64], scale: float) -> tuple[NDArray[np.float64], NDArray[np.bool_]]:
    norm = np.linalg.norm(v, axis=-1)
    ok = norm > _DEGENERATE * scale
    out = np.zeros_like(v)
    out[ok] = v[ok] / norm[ok, None]
    return out, ok


def fill_from_neighbours(vectors: NDArray[np.float64], valid: NDArray[np.bool_]) -> NDArray[np.float64]:
    """Replace invalid samples by the nearest valid sample before them.

    Samples before the first valid one take the first valid one.  Used where a
    direction is undefined for a few samples (the object passes its look-at target,
    the path's tangent is vertical for a fixed-up frame).

    Parameters
    ----------
    vectors : ndarray, shape (F, 3)
    valid : ndarray of bool, shape (F,)
        At least one sample must be valid.

    Returns
    -------
    ndarray, shape (F, 3)
    """
    idx = np.where(valid, np.arange(len(valid)), -1)
    np.maximum.accumulate(idx, out=idx)
    idx[idx < 0] = int(np.argmax(valid))
    return vectors[idx]


def runs(mask: NDArray[np.bool_]) -> list[tuple[int, int]]:
    """Inclusive (first, last) index pairs of the runs of True in ``mask``, shape (F,)."""
    m = np.concatenate([[False], np.asarray(mask, dtype=bool), [False]])
    edges = np.flatnonzero(np.diff(m.astype(np.int8)))
    return [(int(a), int(b) - 1) for a, b in zip(edges[::2], edges[1::2])]


def rotation_from_forward_up(
    forward: ArrayLike,
    up: ArrayLike,
    forward_axis: str = "+Y",
    up_axis: str = "+Z",
) -> tuple[NDArray[np.float64], NDArray[np.bool_]]:
    """Rotation matrices that point a local axis forward and another one up.

    Parameters
    ----------
    forward : array_like, shape (F, 3)
        Unit forward directions.
    up : array_like, shape (F, 3) or (3,)
        Reference up directions; only their component orthogonal to ``forward`` is
        used.  Where that component vanishes (forward parallel to up) the up of the
        nearest earlier well-defined sample is used instead.
    forward_axis, up_axis : str
        Local axes (see :data:`AXES`) sent to ``forward`` and to up; they must differ.

    Returns
    -------
    rotation : ndarray, shape (F, 3, 3)
        Right-handed orthonormal matrices.
    filled : ndarray of bool, shape (F,)
        Samples whose up was taken from a neighbour.
    """
    fi, fs = parse_axis(forward_axis, "forward_axis")
    ui, us = parse_axis(up_axis, "up_axis")
    if fi == ui:
        raise InvalidParameterError(
            f"`forward_axis` ({forward_axis}) and `up_axis` ({up_axis}) must be different axes.",
            "up_axis",
        )
    fwd = np.asarray(forward, dtype=np.float64)
    ref = np.broadcast_to(np.asarray(up, dtype=np.float64), fwd.shape)
    perp = ref - np.einsum("ij,ij->i", ref, fwd)[:, None] * fwd
    # A second projection: when up is within ~1e-6 rad of forward one pass leaves an
    # error of eps/angle in the orthogonality (classical Gram-Schmidt twice).
    perp -= np.einsum("ij,ij->i", perp, fwd)[:, None] * fwd
    upn, ok = _normalise(perp, 1.0)
    upn -= np.einsum("ij,ij->i", upn, fwd)[:, None] * fwd
    upn, _ = _normalise(upn, 1.0)
    filled = ~ok
    if filled.any():
        if not ok.any():
            # Forward is parallel to up everywhere (a vertical straight path): any up
            # orthogonal to forward will do; take the world axis least aligned with it.
            alt = np.eye(3)[np.argmin(np.abs(fwd[0]))]
            perp = alt - np.einsum("j,ij->i", alt, fwd)[:, None] * fwd
            upn, ok = _normalise(perp, 1.0)
        if filled.any() and ok.any():
            upn = fill_from_neighbours(upn, ok)
            # Re-orthogonalise the borrowed up against this sample's forward.
            perp = upn - np.einsum("ij,ij->i", upn, fwd)[:, None] * fwd
            upn, _ = _normalise(perp, 1.0)
    k = 3 - fi - ui
    rot = np.empty(fwd.shape[:-1] + (3, 3))
    col_f, col_u = fs * fwd, us * upn
    rot[..., :, fi] = col_f
    rot[..., :, ui] = col_u
    # Columns of a rotation satisfy c[k] = c[a] x c[b] for (a, b, k) cyclic.
    rot[..., :, k] = np.cross(col_f, col_u) if (ui - fi) % 3 == 1 else np.cross(col_u, col_f)
    return rot, filled


def perpendicular_to(direction: NDArray[np.float64], hint: NDArray[np.float64]) -> NDArray[np.float64]:
    """Unit vectors orthogonal to unit ``direction`` (F, 3), as close to ``hint`` as possible.

    Where ``hint`` (shape (F, 3)) is parallel to the direction, the world axis least
    aligned with the direction is used instead, so the result is always defined.
    """
    r = hint - np.einsum("ij,ij->i", hint, direction)[:, None] * direction
    n = np.linalg.norm(r, axis=-1)
    r = r / np.where(n > 0, n, 1.0)[:, None]
    bad = n < 1e-9
    if bad.any():
        alt = np.eye(3)[np.argmin(np.abs(direction[bad]), axis=1)]
        r[bad] = perpendicular_to(direction[bad], alt)
    return r


def unit_directions(vectors: ArrayLike, scale: float = 1.0) -> tuple[NDArray[np.float64], NDArray[np.bool_]]:
    """Normalise directions; report which ones are too short to define a direction.

    Parameters
    ----------
    vectors : array_like, shape (F, 3)
    scale : float
        Typical size of the vectors (a path length); shorter than ``1e-9 * scale``
        counts as zero.

    Returns
    -------
    unit : ndarray, shape (F, 3)
        Zero where undefined.
    ok : ndarray of bool, shape (F,)
    """
    return _normalise(np.asarray(vectors, dtype=np.float64), scale)
