"""Orientation frames along a path, and their mapping onto an object's local axes.

A frame is given by a *forward* direction (where the object looks or travels) and a
reference *up* direction.  :func:`rotation_from_forward_up` turns them into a
right-handed rotation matrix by sending the object's chosen forward axis (for example
``+Y``, Blender's Follow Path default, or ``-Z`` for cameras) to the forward direction
and its chosen up axis to the component of up orthogonal to forward.

The lecture's frame (u, v, w) with w forward and v = u x w is left-handed; here the
third axis is always chosen so the matrix has determinant +1.

Arguments are checked where they enter (an :class:`~..errors.InvalidParameterError`
naming the argument and the shape expected): vectors are finite numbers (ints are
converted), masks are booleans (or 0/1), directions need not be unit (they are
normalised; a zero forward or direction is refused), and huge or tiny vectors are
scaled before their lengths are taken, so nothing overflows to a silent zero.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..checks import index_text, real_array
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


def _lengths(v: NDArray[np.float64]) -> NDArray[np.float64]:
    """Row lengths of (..., 3) vectors; rows whose squares overflow or underflow are
    measured scaled by their largest component."""
    with np.errstate(over="ignore", under="ignore"):
        norm = np.asarray(np.sqrt(np.einsum("...i,...i->...", v, v)))
    if norm.size == 0 or (norm.min() >= 1e-150 and norm.max() < np.inf):
        return norm  # the common case: two reductions over F, no mask over (F, 3)
    small = norm < 1e-150
    odd = (norm == np.inf) | small
    if small.any():
        odd &= np.any(v != 0, axis=-1) | ~small
    if np.any(odd):
        size = np.where(odd, np.abs(v).max(axis=-1), 1.0)
        scaled = v / size[..., None]
        norm = np.where(odd, size * np.sqrt(np.einsum("...i,...i->...", scaled, scaled)), norm)
    return np.asarray(norm)


def _normalise(v: NDArray[np.float64], scale: float) -> tuple[NDArray[np.float64], NDArray[np.bool_]]:
    norm = _lengths(v)
    ok = norm > _DEGENERATE * scale
    if ok.all():
        return v / norm[..., None], ok  # no boolean indexing over (F, 3): several times faster
    return np.where(ok[..., None], v / np.where(ok, norm, 1.0)[..., None], 0.0), ok


def _vectors(value: ArrayLike, name: str, shape: str = "(F, 3)", ndim: int | None = 2) -> NDArray[np.float64]:
    return real_array(value, name, (3,), shape, ndim=ndim)


def _directions(value: ArrayLike, name: str, zero_ok: bool = False) -> NDArray[np.float64]:
    """(F, 3) directions as unit vectors (unit ones kept bit for bit); a zero one refused
    unless ``zero_ok`` (then it stays zero)."""
    v = _vectors(value, name)
    norm = _lengths(v)
    if not (norm > 0).all() and not zero_ok:
        raise InvalidParameterError(f"`{name}` has a zero vector{index_text(~(norm > 0))}; a direction needs a length.", name)
    if np.all(np.abs(norm - 1.0) <= 1e-15):
        return v
    return v / np.where(norm > 0, norm, 1.0)[:, None]


def _tame(v: NDArray[np.float64]) -> NDArray[np.float64]:
    """Reference vectors (..., 3) scaled to unit length where they are far from it (zero rows
    stay zero), so "parallel to forward" is judged by angle, not by length."""
    norm = _lengths(v)
    far = ((norm < 0.5) | (norm > 2.0)) & (norm > 0)
    if not far.any():
        return v
    return np.where(far[..., None], v / np.where(far, norm, 1.0)[..., None], v)


def _mask(value: ArrayLike, name: str, length: int | None) -> NDArray[np.bool_]:
    """A 1-D boolean mask (0/1 integers accepted), of ``length`` entries when given."""
    try:
        a = np.asarray(value)
    except (TypeError, ValueError):
        raise InvalidParameterError(f"`{name}` must be booleans in a regular array.", name) from None
    if a.dtype.kind in "iu" and a.size and not np.isin(a, (0, 1)).all():
        raise InvalidParameterError(f"`{name}` must be booleans (or 0 and 1), got other integers.", name)
    if a.dtype.kind not in "biu":
        raise InvalidParameterError(f"`{name}` must be booleans, got {a.dtype} values.", name)
    want = "(F,)" if length is None else f"({length},)"
    if a.ndim != 1 or (length is not None and len(a) != length):
        raise InvalidParameterError(f"`{name}` must have shape {want}, got {a.shape}.", name)
    return a.astype(bool, copy=False)


def fill_from_neighbours(vectors: ArrayLike, valid: ArrayLike) -> NDArray[np.float64]:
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

    Raises
    ------
    InvalidParameterError
        Shapes that do not match, no valid sample, a non-finite valid sample (the
        invalid ones may hold anything: they are replaced).
    """
    v = real_array(vectors, "vectors", (3,), "(F, 3)", ndim=2, finite=False)
    ok = _mask(valid, "valid", len(v))
    if not ok.any():
        raise InvalidParameterError("`valid` has no True entry; at least one sample must be valid to fill the others.", "valid")
    good = np.isfinite(v).all(axis=1) | ~ok
    if not good.all():
        raise InvalidParameterError(f"`vectors` has a non-finite valid sample{index_text(~good)}.", "vectors")
    return _fill(v, ok)


def _fill(vectors: NDArray[np.float64], valid: NDArray[np.bool_]) -> NDArray[np.float64]:
    idx = np.where(valid, np.arange(len(valid)), -1)
    np.maximum.accumulate(idx, out=idx)
    idx[idx < 0] = int(np.argmax(valid))
    return vectors[idx]


def runs(mask: ArrayLike) -> list[tuple[int, int]]:
    """Inclusive (first, last) index pairs of the runs of True in ``mask``, shape (F,)."""
    m = np.concatenate([[False], _mask(mask, "mask", None), [False]])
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
        Forward directions (normalised first; a zero one is refused).
    up : array_like, shape (F, 3) or (3,)
        Reference up directions, any length; only their component orthogonal to
        ``forward`` is used.  Where that component vanishes (forward parallel to up
        within 1e-9 radians, or a zero up) the up of the nearest earlier well-defined
        sample is used instead.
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
    fwd = _directions(forward, "forward")
    ref_given = _vectors(up, "up", "(F, 3) or (3,)", ndim=None)
    if ref_given.shape not in ((3,), (1, 3), fwd.shape):
        raise InvalidParameterError(f"`up` must have shape {fwd.shape} (one per forward) or (3,), got {ref_given.shape}.", "up")
    ref = np.broadcast_to(_tame(ref_given), fwd.shape)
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
        if ok.any():
            upn = _fill(upn, ok)
            # Re-orthogonalise the borrowed up against this sample's forward.
            perp = upn - np.einsum("ij,ij->i", upn, fwd)[:, None] * fwd
            upn, ok = _normalise(perp, 1.0)
        if not ok.all():
            # The borrowed up is parallel to this sample's forward too (or there was no
            # up anywhere): the world axis least aligned with this forward.
            lost = ~ok
            upn[lost] = _perpendicular(fwd[lost], np.zeros((int(lost.sum()), 3)))
    k = 3 - fi - ui
    rot = np.empty(fwd.shape[:-1] + (3, 3))
    col_f, col_u = fs * fwd, us * upn
    rot[..., :, fi] = col_f
    rot[..., :, ui] = col_u
    # Columns of a rotation satisfy c[k] = c[a] x c[b] for (a, b, k) cyclic.
    rot[..., :, k] = np.cross(col_f, col_u) if (ui - fi) % 3 == 1 else np.cross(col_u, col_f)
    return rot, filled


def perpendicular_to(direction: ArrayLike, hint: ArrayLike) -> NDArray[np.float64]:
    """Unit vectors orthogonal to ``direction`` (F, 3), as close to ``hint`` as possible.

    ``direction`` is normalised first; a zero one (a path's tangent where it has
    none) is orthogonal to everything and gives the unit ``hint``.  ``hint`` has shape
    (F, 3) or (3,) and any length.  Where ``hint`` is parallel to the direction (or
    zero), the world axis least aligned with the direction is used instead, so the
    result is always defined.
    """
    d = _directions(direction, "direction", zero_ok=True)
    h = _vectors(hint, "hint", "(F, 3) or (3,)", ndim=None)
    if h.shape not in ((3,), (1, 3), d.shape):
        raise InvalidParameterError(f"`hint` must have shape {d.shape} (one per direction) or (3,), got {h.shape}.", "hint")
    return _perpendicular(d, np.broadcast_to(_tame(h), d.shape))


def _perpendicular(direction: NDArray[np.float64], hint: NDArray[np.float64]) -> NDArray[np.float64]:
    r = hint - np.einsum("ij,ij->i", hint, direction)[:, None] * direction
    n = np.linalg.norm(r, axis=-1)
    r = r / np.where(n > 0, n, 1.0)[:, None]
    close = (n < 1e-3) & (n >= 1e-9)
    if close.any():
        # A hint within a milliradian of the direction leaves a component of size n
        # with rounding eps / n along the direction: project a second time.
        rc = r[close] - np.einsum("ij,ij->i", r[close], direction[close])[:, None] * direction[close]
        r[close] = rc / np.linalg.norm(rc, axis=-1)[:, None]
    bad = n < 1e-9
    if bad.any():
        alt = np.eye(3)[np.argmin(np.abs(direction[bad]), axis=1)]
        r[bad] = _perpendicular(direction[bad], alt)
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

    Raises
    ------
    InvalidParameterError
        ``vectors`` not finite numbers of shape (..., 3); ``scale`` not a positive
        finite number.
    """
    v = _vectors(vectors, "vectors", "(..., 3)", ndim=None)
    ok = isinstance(scale, (int, float, np.integer, np.floating)) and not isinstance(scale, (bool, np.bool_))
    if not (ok and np.isfinite(scale) and scale > 0):
        raise InvalidParameterError(f"`scale` must be a positive finite number, got {scale!r}.", "scale")
    return _normalise(v, float(scale))
