"""Direction of travel and curvature of a path at sampled parameters."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from ..checks import parameters, real_number
from ..errors import InvalidParameterError
from ..paths.path import Path
from ..rotations.frames import unit_directions

Array = NDArray[np.float64]


def path_tangents(path: Path, u: Array, scale: float) -> tuple[Array, NDArray[np.bool_]]:
    """Unit direction of travel ``P'/|P'|`` at parameters ``u`` (F,), shape (F, 3).

    Where the speed is zero (a handle on its knot, coincident control points)
    ``P'(u) ~ (u - u0) P''(u0)``, so the direction is ``±P''`` (or ``±P'''``): ``+``
    leaving a segment's start, ``-`` arriving at its end.

    Parameters
    ----------
    path : Path
    u : array_like, shape (F,)
        Path parameters (clamped to the path; NaN refused).
    scale : float
        Typical size of the path (its length): a derivative shorter than ``1e-9``
        of it has no direction.

    Returns
    -------
    tangents : ndarray, shape (F, 3)
        Zero where no direction exists.
    ok : ndarray of bool, shape (F,)

    Raises
    ------
    InvalidParameterError
        ``path`` not a :class:`~..paths.path.Path`, ``u`` not numbers of shape (F,),
        ``scale`` not a positive number.
    """
    _path(path)
    uu = parameters(u, "u")
    if uu.ndim != 1:
        raise InvalidParameterError(f"`u` must have shape (F,), got {uu.shape}.", "u")
    size = real_number(scale, "scale")
    if not size > 0:
        raise InvalidParameterError(f"`scale` must be positive, got {size:g}.", "scale")
    return _path_tangents(path, uu, size)


def _path(path: object) -> None:
    if not isinstance(path, Path):
        raise InvalidParameterError(f"`path` must be a Path, got {type(path).__name__}.", "path")


def _path_tangents(path: Path, u: Array, scale: float) -> tuple[Array, NDArray[np.bool_]]:
    """:func:`path_tangents` of checked arguments."""
    fwd, ok = unit_directions(path.evaluate(u, 1), scale)
    if not ok.all():
        bad = np.flatnonzero(~ok)
        _, t = path.locate(u[bad])
        sign = np.where(t < 0.5, 1.0, -1.0)[:, None]
        for order in (2, 3):
            d, d_ok = unit_directions(sign * path.evaluate(u[bad], order), scale)
            fwd[bad[d_ok]] = d[d_ok]
            ok[bad[d_ok]] = True
            bad, sign = bad[~d_ok], sign[~d_ok]
            if not bad.size:
                break
    return fwd, ok


def curvature_vectors(path: Path, u: Array) -> Array:
    """Curvature vectors ``dT/ds = (P' × P'') × P' / |P'|⁴``, shape (F, 3).

    They point towards the centre of curvature with length ``κ`` (1/scene units);
    zero where the speed is zero (see the code for "zero").  ``u`` has shape (F,).

    Raises
    ------
    InvalidParameterError
        ``path`` not a :class:`~..paths.path.Path`, ``u`` not numbers of shape (F,).
    """
    _path(path)
    uu = parameters(u, "u")
    if uu.ndim != 1:
        raise InvalidParameterError(f"`u` must have shape (F,), got {uu.shape}.", "u")
    d1 = path.evaluate(uu, 1)
    d2 = path.evaluate(uu, 2)
    speed2 = np.einsum("ij,ij->i", d1, d1)
    # Divided twice, not by |P'|**4 (that underflows for speeds below 1e-77).  A speed
    # counts as zero below 1e-140, or below 1e-100 of |P''|: the curvature, about
    # |P''| / |P'|**2, then stays below 1e240.
    ok = (speed2 > 1e-280) & (speed2 > 1e-200 * np.einsum("ij,ij->i", d2, d2))
    if ok.all():
        return np.cross(np.cross(d1, d2), d1) / speed2[:, None] / speed2[:, None]
    out = np.zeros_like(d1)
    out[ok] = np.cross(np.cross(d1[ok], d2[ok]), d1[ok]) / speed2[ok][:, None] / speed2[ok][:, None]
    return out
