"""Direction of travel and curvature of a path at sampled parameters."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from ..paths.path import Path
from ..rotations.frames import unit_directions

Array = NDArray[np.float64]


def path_tangents(path: Path, u: Array, scale: float) -> tuple[Array, NDArray[np.bool_]]:
    """Unit direction of travel ``P'/|P'|`` at parameters ``u`` (F,), shape (F, 3).

    Where the speed is zero (a handle on its knot, coincident control points)
    ``P'(u) ~ (u - u0) P''(u0)``, so the direction is ``±P''`` (or ``±P'''``): ``+``
    leaving a segment's start, ``-`` arriving at its end.

    Returns
    -------
    tangents : ndarray, shape (F, 3)
        Zero where no direction exists.
    ok : ndarray of bool, shape (F,)
    """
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
    zero where the speed is zero.
    """
    d1 = path.evaluate(u, 1)
    d2 = path.evaluate(u, 2)
    speed2 = np.einsum("ij,ij->i", d1, d1)
    out = np.zeros_like(d1)
    ok = speed2 > 0
    out[ok] = np.cross(np.cross(d1[ok], d2[ok]), d1[ok]) / (speed2[ok] ** 2)[:, None]
    return out
