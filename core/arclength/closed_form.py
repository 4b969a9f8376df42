"""Closed-form arc length of quadratic pieces (every quadratic curve is planar).

On a piece ``P(t) = A t^2 + B t + C`` the squared speed is the quadratic
``q(t) = a t^2 + b t + c`` with ``a = 4 A.A``, ``b = 4 A.B``, ``c = B.B``, and

    F(t) = (2 a t + b) sqrt(q) / (4 a) + D / (8 a^1.5) * ln(2 sqrt(a) sqrt(q) + 2 a t + b),

``D = 4 a c - b^2 >= 0``, is an antiderivative of ``sqrt(q)``.  The logarithm's
argument loses all precision where ``2 a t + b`` is negative and large; there it is
rewritten with ``(2 sqrt(a q))^2 - (2 a t + b)^2 = D`` as ``D / (2 sqrt(a q) - (2 a t + b))``.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from ..errors import InvalidParameterError
from ..path import Path, PolynomialPath
from .measure import Measure


def quadratic_coefficients(path: Path) -> NDArray[np.float64] | None:
    """Power coefficients (m, 3, 3) if every piece has degree <= 2, else None."""
    if not isinstance(path, PolynomialPath):
        return None
    c = path.coefficients
    if c.shape[1] > 3:
        scale = np.abs(c).max() or 1.0
        if np.abs(c[:, 3:]).max() > 1e-14 * scale:
            return None
    out = np.zeros((c.shape[0], 3, 3))
    out[:, : min(3, c.shape[1])] = c[:, :3]
    return out


def _antiderivative(a: NDArray, b: NDArray, c: NDArray, t: NDArray) -> NDArray[np.float64]:
    q = np.maximum((a * t + b) * t + c, 0.0)
    root_q = np.sqrt(q)
    out = np.empty(np.broadcast(a, t).shape)
    line = a <= 1e-300  # no acceleration: constant speed sqrt(c)
    out[line] = (np.sqrt(c) * t + 0 * a)[line]
    sa = np.sqrt(np.where(line, 1.0, a))
    lin = 2 * a * t + b
    disc = np.maximum(4 * a * c - b * b, 0.0)
    first = lin * root_q / (4 * np.where(line, 1.0, a))
    pos = lin >= 0
    arg = np.where(pos, 2 * sa * root_q + lin, disc / np.maximum(2 * sa * root_q - lin, 1e-300))
    with np.errstate(divide="ignore", invalid="ignore"):
        log_term = np.where(disc > 0, disc / (8 * sa**3) * np.log(arg), 0.0)
    # D = 0: the speed is sqrt(a) |t + b / 2a|; its antiderivative has no logarithm.
    curved = ~line
    out[curved] = (first + log_term)[curved]
    return out


class ClosedForm(Measure):
    """Exact arc length of a path whose pieces are quadratic (or straight)."""

    name = "closed-form"

    def __init__(self, path: Path) -> None:
        coeffs = quadratic_coefficients(path)
        if coeffs is None:
            raise InvalidParameterError(
                "The closed-form arc length needs a path of quadratic (or straight) pieces; "
                "use 'auto' or a numerical method for cubics.",
                "method",
            )
        self.path = path
        bb, aa = coeffs[:, 1], coeffs[:, 2]  # P = aa t^2 + bb t + cc
        self._a = 4 * np.einsum("ij,ij->i", aa, aa)
        self._b = 4 * np.einsum("ij,ij->i", aa, bb)
        self._c = np.einsum("ij,ij->i", bb, bb)
        m = path.n_segments
        seg = np.arange(m)
        lengths = self._piece(seg, np.ones(m))
        super().__init__(path, np.arange(m + 1, dtype=np.float64), np.concatenate([[0.0], np.cumsum(lengths)]), 0.0)

    def _piece(self, seg: NDArray[np.intp], t: NDArray[np.float64]) -> NDArray[np.float64]:
        a, b, c = self._a[seg], self._b[seg], self._c[seg]
        return _antiderivative(a, b, c, t) - _antiderivative(a, b, c, np.zeros_like(t))

    def s_in_interval(self, j: NDArray[np.intp], u: NDArray[np.float64]) -> NDArray[np.float64]:
        return self.cumulative[j] + self._piece(j, u - j)
