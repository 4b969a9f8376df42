"""Closed-form arc length of quadratic pieces (every quadratic curve is planar).

On a piece ``P(t) = A t^2 + B t + C`` the squared speed is ``q(t) = a t^2 + b t + c`` with
``a = 4 A.A``, ``b = 4 A.B``, ``c = B.B``.  Written with ``lin = 2 a t + b`` and
``D = 4 a c - b^2 = 16 |A x B|^2`` (computed from the cross product, so it is accurate
even when the curve is almost straight), ``2 sqrt(a q) = r = sqrt(lin^2 + D)`` and

    F(t) = (lin r + D ln(r + lin)) / (8 a^1.5)

is an antiderivative of ``sqrt(q)``.  Where ``lin < 0`` the logarithm's argument is
rewritten as ``D / (r - lin)`` (no cancellation).  On an almost straight piece
(``a <= 1e-4 c``) both terms of F grow like ``1/a`` and cancel; there the speed is
smooth and far from zero, and a 16-point Gauss–Legendre rule integrates it to
rounding error instead.

The coefficients are those of each piece in its own frame (:mod:`.frames`: a Bézier
piece's from its control points' differences), so ``A`` and ``B`` -- and whether a
piece counts as quadratic -- do not depend on where the curve lies.
``error_estimate`` is the rounding of the speeds and of the sum.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from ..errors import InvalidParameterError
from ..paths.path import Path
from .frames import EPS, Frames, PolynomialFrames
from .measure import SUM_ROUNDING, Measure, cumulative_lengths, frames_for

#: Below ``a <= STRAIGHT * c`` a piece counts as almost straight (see the module docstring).
STRAIGHT = 1e-4
_NODES, _WEIGHTS = np.polynomial.legendre.leggauss(16)
_NODES, _WEIGHTS = 0.5 * (_NODES + 1.0), 0.5 * _WEIGHTS


def quadratic_coefficients(path: Path, frames: Frames | None = None) -> NDArray[np.float64] | None:
    """Power coefficients (m, 3, 3) of the pieces in their own frames (the constant
    term zero: each piece relative to its start) if every piece has degree <= 2, else
    None.

    A cubic coefficient counts as zero when it is at rounding level against the
    piece's derivative coefficients (not its position, which may be far from the
    origin).
    """
    frame = frames_for(path, frames)
    if not isinstance(frame, PolynomialFrames):
        return None
    c = frame.coefficients
    if c.shape[1] > 3:
        scale = np.abs(c[:, 1:]).max(axis=(1, 2))
        if (np.abs(c[:, 3:]).max(axis=(1, 2)) > 1e-13 * np.maximum(scale, 1e-300)).any():
            return None
    out = np.zeros((c.shape[0], 3, 3))
    out[:, : min(3, c.shape[1])] = c[:, :3]
    return out


class ClosedForm(Measure):
    """Exact arc length of a path whose pieces are quadratic (or straight).

    ``frames``, optional: the path's pieces in their own frames, if already built.
    """

    name = "closed-form"

    def __init__(self, path: Path, *, frames: Frames | None = None) -> None:
        self.frame = frames_for(path, frames)
        coeffs = quadratic_coefficients(path, self.frame)
        if coeffs is None:
            raise InvalidParameterError(
                "`method` 'closed-form' needs a path of quadratic (or straight) pieces; "
                "use 'auto' or a numerical method for cubics.",
                "method",
            )
        self.path = path
        bb, aa = coeffs[:, 1], coeffs[:, 2]  # P = aa t^2 + bb t + cc
        self._a = 4 * np.einsum("ij,ij->i", aa, aa)
        self._b = 4 * np.einsum("ij,ij->i", aa, bb)
        self._c = np.einsum("ij,ij->i", bb, bb)
        self._d = 16 * np.einsum("ij,ij->i", np.cross(aa, bb), np.cross(aa, bb))
        self._straight = self._a <= STRAIGHT * self._c
        m = path.n_segments
        lengths = self._piece(np.arange(m), np.ones(m))
        cumulative = cumulative_lengths(lengths)
        error = self.frame.length_rounding + SUM_ROUNDING * float(cumulative[-1]) + self._cancellation()
        super().__init__(path, np.arange(m + 1, dtype=np.float64), cumulative, error)

    def _terms(self, seg: NDArray[np.intp], t: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """The two terms of F at ``t``, each divided by ``8 a^1.5``."""
        a, b, d = self._a[seg], self._b[seg], self._d[seg]
        lin = 2 * a * t + b
        r = np.sqrt(lin * lin + d)
        with np.errstate(divide="ignore", invalid="ignore"):
            arg = np.where(lin >= 0, r + lin, d / (r - lin))
            log_term = np.where(d > 0, d * np.log(arg), 0.0)
            return lin * r / (8 * a**1.5), log_term / (8 * a**1.5)

    def _antiderivative(self, seg: NDArray[np.intp], t: NDArray[np.float64]) -> NDArray[np.float64]:
        first, second = self._terms(seg, t)
        return first + second

    def _cancellation(self) -> float:
        """Rounding of ``F(1) - F(0)`` summed over the curved pieces: a few epsilons of
        the terms that cancel (large just above :data:`STRAIGHT`, where they grow like
        ``1/a``)."""
        curved = np.flatnonzero(~self._straight)
        if not curved.size:
            return 0.0
        size = np.zeros(curved.size)
        for t in (0.0, 1.0):
            first, second = self._terms(curved, np.full(curved.size, t))
            size += np.abs(first) + np.abs(second)
        return 8 * EPS * float(size.sum())

    def _piece(self, seg: NDArray[np.intp], t: NDArray[np.float64]) -> NDArray[np.float64]:
        """Arc length from the start of each piece ``seg`` to its local parameter ``t``."""
        out = np.empty(np.shape(t))
        straight = self._straight[seg]
        if (~straight).any():
            s, tt = seg[~straight], t[~straight]
            out[~straight] = self._antiderivative(s, tt) - self._antiderivative(s, np.zeros_like(tt))
        if straight.any():
            s, tt = seg[straight], t[straight]
            x = tt[:, None] * _NODES
            a, b, c = self._a[s, None], self._b[s, None], self._c[s, None]
            out[straight] = tt * (np.sqrt(np.maximum((a * x + b) * x + c, 0.0)) @ _WEIGHTS)
        return out

    def s_in_interval(self, j: NDArray[np.intp], u: NDArray[np.float64]) -> NDArray[np.float64]:
        jj = np.atleast_1d(j)
        uu = np.atleast_1d(u)
        out = self.cumulative[jj] + self._piece(jj, uu - jj)
        return out.reshape(np.shape(u))
