"""Any path as a cubic Bézier chain: exactly where the curve allows it, else within a tolerance.

Blender's Bézier splines are cubic.  Paths of degree three or less convert exactly (a
piece of lower degree is elevated); non-rational B-splines of degree three or less
are split at their knots into their polynomial pieces.  Anything else (NURBS with
weights, higher degrees, Lagrange) is approximated by cubic Hermite pieces on
intervals halved until the curve is within the tolerance.
"""

from __future__ import annotations

import dataclasses

import numpy as np
from numpy.typing import NDArray

from ..checks import real_number, whole_number
from ..errors import InvalidParameterError
from .bezier import BezierPath
from .nurbs import BSplinePath
from .path import CompositePath, Path, PolynomialPath, bernstein_to_power

_CUBIC_FROM_POWER = np.linalg.inv(bernstein_to_power(3))

#: Smallest relative tolerance of an approximation: past this, halving a piece no
#: longer helps against the rounding of the coordinates.
MIN_TOLERANCE = 1e-12
#: Most pieces an approximation is split into (the pieces that still miss the
#: tolerance then stay as they are, and ``max_error`` says how far they are).
MAX_PIECES = 2**16


@dataclasses.dataclass
class BezierConversion:
    """A cubic Bézier chain standing for a path.

    Attributes
    ----------
    path : BezierPath
    exact : bool
        True when it is the same curve (to rounding).
    max_error : float
        Largest distance found between the two, scene units (0 when exact).
    """

    path: BezierPath
    exact: bool
    max_error: float


def _size(path: Path) -> float:
    m = path.n_segments
    return float(np.ptp(path.evaluate(np.linspace(0, m, 16 * m + 1)), axis=0).max()) or 1.0


def to_cubic_bezier(path: Path, tolerance: float = 1e-5, max_depth: int = 14) -> BezierConversion:
    """Convert a path to a cubic Bézier chain.

    Parameters
    ----------
    path : Path
    tolerance : float
        Largest distance allowed for an approximation, relative to the path's size;
        at least :data:`MIN_TOLERANCE`.
    max_depth : int
        Each piece is halved at most this many times (0 to 30); the approximation has
        at most :data:`MAX_PIECES` pieces.

    Returns
    -------
    BezierConversion

    Raises
    ------
    InvalidParameterError
        ``path`` not a :class:`~.path.Path`, ``tolerance`` not a number of at least
        :data:`MIN_TOLERANCE`, ``max_depth`` not a whole number from 0 to 30.
    """
    if not isinstance(path, Path):
        raise InvalidParameterError(f"`path` must be a Path, got {type(path).__name__}.", "path")
    if isinstance(tolerance, (int, float, np.integer, np.floating)) and not isinstance(tolerance, bool) and not (tolerance > 0):
        raise InvalidParameterError(f"`tolerance` must be positive, got {tolerance!r}.", "tolerance")
    tolerance = real_number(tolerance, "tolerance")
    if tolerance < MIN_TOLERANCE:
        raise InvalidParameterError(
            f"`tolerance` must be at least {MIN_TOLERANCE:g} (relative to the path's size; smaller is below the "
            f"rounding of its coordinates), got {tolerance:g}.",
            "tolerance",
        )
    max_depth = whole_number(max_depth, "max_depth", 0, 30)
    widths = path.knot_widths
    if isinstance(path, CompositePath):
        # Part by part: exact where each part is (joined splines, a fit's pieces and bridges).
        parts = [to_cubic_bezier(part, tolerance, max_depth) for part in path.parts]
        control = np.concatenate([c.path.control for c in parts])
        exact = all(c.exact for c in parts)
        return BezierConversion(BezierPath(control, path.cyclic, widths if exact else None), exact,
                                max(c.max_error for c in parts))
    if isinstance(path, BezierPath):
        return BezierConversion(path, True, 0.0)
    if isinstance(path, PolynomialPath) and path.degree <= 3:
        a = np.zeros((path.n_segments, 4, 3))
        a[:, : path.degree + 1] = path.coefficients
        return BezierConversion(BezierPath(np.einsum("kj,mjd->mkd", _CUBIC_FROM_POWER, a), path.cyclic, widths), True, 0.0)
    if isinstance(path, BSplinePath) and not path.rational and path.degree <= 3:
        # Each knot span is a polynomial of degree <= 3: four samples determine it.
        t = np.array([0.0, 1 / 3, 2 / 3, 1.0])
        seg = np.repeat(np.arange(path.n_segments), 4)
        samples = path.evaluate_piece(seg, np.tile(t, path.n_segments)).reshape(-1, 4, 3)
        bern = np.array([[1, 0, 0, 0], [8, 12, 6, 1], [1, 6, 12, 8], [0, 0, 0, 27]], float) / [[1], [27], [27], [27]]
        control = np.einsum("kj,mjd->mkd", np.linalg.inv(bern), samples)
        return BezierConversion(BezierPath(control, path.cyclic, widths), True, 0.0)
    return _approximate(path, tolerance * _size(path), max_depth)


def _hermite_control(path: Path, seg: NDArray[np.intp], a: NDArray[np.float64], b: NDArray[np.float64]) -> NDArray[np.float64]:
    p0, p1 = path.evaluate_piece(seg, a), path.evaluate_piece(seg, b)
    h = (b - a)[:, None]
    d0, d1 = path.evaluate_piece(seg, a, 1) * h, path.evaluate_piece(seg, b, 1) * h
    return np.stack([p0, p0 + d0 / 3, p1 - d1 / 3, p1], axis=1)


def _approximate(path: Path, tol: float, max_depth: int) -> BezierConversion:
    probe = np.linspace(0, 1, 11)[1:-1]
    seg = np.arange(path.n_segments)
    lo, hi = np.zeros(len(seg)), np.ones(len(seg))
    done: list[tuple[int, float, float, NDArray[np.float64], float]] = []
    for depth in range(max_depth + 1):
        ctrl = _hermite_control(path, seg, lo, hi)
        bez = BezierPath(ctrl)
        k = len(seg)
        t = np.broadcast_to(probe, (k, len(probe)))
        ours = bez.evaluate(np.arange(k)[:, None] + t)
        true = path.evaluate_piece(np.repeat(seg, len(probe)).reshape(k, -1), lo[:, None] + t * (hi - lo)[:, None])
        err = np.linalg.norm(ours - true, axis=-1).max(axis=1)
        ok = (err <= tol) | (depth == max_depth)
        if len(done) + int(ok.sum()) + 2 * int((~ok).sum()) > MAX_PIECES:
            ok[:] = True  # as many pieces as allowed: the rest stay, their error reported
        done.extend((int(s), float(a), float(b), c, float(e)) for s, a, b, c, e in zip(seg[ok], lo[ok], hi[ok], ctrl[ok], err[ok]))
        if ok.all():
            break
        s, a, b = seg[~ok], lo[~ok], hi[~ok]
        mid = 0.5 * (a + b)
        seg = np.concatenate([s, s])
        lo, hi = np.concatenate([a, mid]), np.concatenate([mid, b])
    done.sort(key=lambda x: (x[0], x[1]))
    control = np.array([d[3] for d in done])
    return BezierConversion(BezierPath(control, path.cyclic), False, max(d[4] for d in done))
