"""The path interface shared by every curve type, and piecewise polynomial paths.

A path is made of ``m`` pieces; piece ``i`` covers the global parameter ``u`` in
``[i, i + 1]`` with local parameter ``t = u - i`` (the segment grid).  Every path
type -- Bézier chains, B-splines, NURBS, interpolating splines, polylines -- offers
the same :meth:`Path.evaluate` ``(u, n)``, so arc length, timing and frames work on
any of them.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from math import comb

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..checks import parameters
from ..errors import InvalidParameterError, PathError


class Path(ABC):
    """A piecewise parametric curve in 3D on the segment grid ``u in [0, m]``."""

    @property
    @abstractmethod
    def n_segments(self) -> int:
        """Number of pieces ``m``."""

    @property
    @abstractmethod
    def cyclic(self) -> bool:
        """Whether the last piece ends where the first begins (a closed path)."""

    @abstractmethod
    def evaluate(self, u: ArrayLike, n: int = 0) -> NDArray[np.float64]:
        """Position (``n = 0``) or ``n``-th derivative with respect to ``u``.

        Parameters
        ----------
        u : array_like, shape (...)
            Global parameters; values outside ``[0, m]`` are clamped.  At a joint
            ``u = i`` the piece starting there is used (the last piece at ``u = m``).
        n : int
            Derivative order.

        Returns
        -------
        ndarray, shape (..., 3)
        """

    @abstractmethod
    def transformed(self, matrix: ArrayLike) -> Path:
        """The path under an affine map ``M @ [x, y, z, 1]``, shape (4, 4)."""

    @property
    def grid(self) -> NDArray[np.float64]:
        """Parameter values of the joints, shape (m + 1,): ``0, 1, ..., m``."""
        return np.arange(self.n_segments + 1, dtype=np.float64)

    @property
    def knot_widths(self) -> NDArray[np.float64]:
        """Width of each piece in the curve's own parameter, shape (m,).

        A spline built on knots ``tau`` (chord lengths, a B-spline's knot vector) has
        piece ``i`` covering ``[tau[i], tau[i+1]]``; derivatives with respect to that
        parameter are ``evaluate(u, n) / width**n``.  Continuity (C1, C2) is judged in
        it.  Ones when the pieces are the curve's own parameter units (Bézier).
        """
        return np.ones(self.n_segments)

    def locate(self, u: ArrayLike) -> tuple[NDArray[np.intp], NDArray[np.float64]]:
        """Split global parameters into piece index and local parameter in [0, 1]."""
        uu = np.clip(parameters(u, "u"), 0.0, float(self.n_segments))
        seg = np.minimum(np.floor(uu).astype(np.intp), self.n_segments - 1)
        return seg, uu - seg

    def speed(self, u: ArrayLike) -> NDArray[np.float64]:
        """Parametric speed ``|dP/du|``, shape (...) for ``u`` of shape (...)."""
        return np.linalg.norm(self.evaluate(u, 1), axis=-1)

    def evaluate_piece(self, segment: ArrayLike, t: ArrayLike, n: int = 0) -> NDArray[np.float64]:
        """Evaluate chosen pieces at local parameters (so a joint can be approached
        from either side).

        Parameters
        ----------
        segment : array_like of int, shape (...)
        t : array_like, shape (...)
            Local parameters in [0, 1].
        """
        seg = np.asarray(segment, dtype=np.intp)
        tt = np.asarray(t, dtype=np.float64)
        # Nudging into the piece keeps the generic implementation correct at t = 1.
        u = seg + np.clip(tt, 0.0, 1.0) * (1.0 - 1e-15)
        return self.evaluate(u, n)


def _check_finite(coeffs: NDArray[np.float64], what: str) -> None:
    bad = ~np.isfinite(coeffs).all(axis=tuple(range(1, coeffs.ndim)))
    if bad.any():
        raise PathError(f"Segment {int(np.flatnonzero(bad)[0])} has a non-finite coordinate (NaN or inf).", what)


class PolynomialPath(Path):
    """Pieces that are polynomials of one degree, stored in the power basis.

    Parameters
    ----------
    coefficients : array_like, shape (m, d + 1, 3)
        ``P_i(t) = sum_k coefficients[i, k] * t**k`` on piece ``i``.
    cyclic : bool
        Recorded only; a closing piece must be among the pieces.
    knot_widths : array_like, shape (m,), optional
        The pieces' widths in the curve's own parameter (see :attr:`Path.knot_widths`).
    """

    def __init__(self, coefficients: ArrayLike, cyclic: bool = False, knot_widths: ArrayLike | None = None) -> None:
        c = np.array(coefficients, dtype=np.float64)
        if c.ndim != 3 or c.shape[1] < 1 or c.shape[2] != 3:
            raise PathError(f"`coefficients` must have shape (m, d + 1, 3), got {c.shape}.", "coefficients")
        if c.shape[0] == 0:
            raise PathError("The path has no segments (it needs at least two points).", "coefficients")
        _check_finite(c, "coefficients")
        c.setflags(write=False)
        self._coeffs = c
        self._cyclic = bool(cyclic)
        self._derivatives: dict[int, NDArray[np.float64]] = {0: c}
        if knot_widths is None:
            self._widths = np.ones(len(c))
        else:
            w = np.array(knot_widths, dtype=np.float64)
            if w.shape != (len(c),) or not (np.isfinite(w).all() and (w > 0).all()):
                raise PathError(f"`knot_widths` must be {len(c)} positive widths.", "knot_widths")
            self._widths = w

    @classmethod
    def from_bezier(cls, control: ArrayLike, cyclic: bool = False, knot_widths: ArrayLike | None = None) -> PolynomialPath:
        """Pieces given as Bézier control points of any degree, shape (m, d + 1, 3)."""
        ctrl = np.asarray(control, dtype=np.float64)
        if ctrl.ndim != 3 or ctrl.shape[2] != 3 or ctrl.shape[1] < 2:
            raise PathError(f"`control` must have shape (m, d + 1, 3) with d >= 1, got {ctrl.shape}.", "control")
        return PolynomialPath(np.einsum("kj,mjd->mkd", bernstein_to_power(ctrl.shape[1] - 1), ctrl), cyclic, knot_widths)

    @property
    def coefficients(self) -> NDArray[np.float64]:
        """Power-basis coefficients, shape (m, d + 1, 3) (read-only)."""
        return self._coeffs

    @property
    def degree(self) -> int:
        return self._coeffs.shape[1] - 1

    @property
    def knot_widths(self) -> NDArray[np.float64]:
        return self._widths

    @property
    def n_segments(self) -> int:
        return self._coeffs.shape[0]

    @property
    def cyclic(self) -> bool:
        return self._cyclic

    def _derivative_coefficients(self, n: int) -> NDArray[np.float64]:
        if n not in self._derivatives:
            prev = self._derivative_coefficients(n - 1)
            k = np.arange(1, prev.shape[1], dtype=np.float64)
            self._derivatives[n] = prev[:, 1:] * k[None, :, None] if prev.shape[1] > 1 else np.zeros_like(prev)
        return self._derivatives[n]

    def evaluate(self, u: ArrayLike, n: int = 0) -> NDArray[np.float64]:
        seg, t = self.locate(u)
        return self._horner(seg, t, n)

    def evaluate_piece(self, segment: ArrayLike, t: ArrayLike, n: int = 0) -> NDArray[np.float64]:
        seg = np.asarray(segment, dtype=np.intp)
        return self._horner(seg, np.clip(np.asarray(t, dtype=np.float64), 0.0, 1.0), n)

    def _horner(self, seg: NDArray[np.intp], t: NDArray[np.float64], n: int) -> NDArray[np.float64]:
        if not isinstance(n, (int, np.integer)) or n < 0:
            raise InvalidParameterError(f"`n` must be a non-negative integer, got {n!r}.", "n")
        if n > self.degree:
            return np.zeros(np.shape(t) + (3,))
        c = self._derivative_coefficients(n)
        tt = t[..., None]
        out = c[seg, -1].copy()
        for k in range(c.shape[1] - 2, -1, -1):
            out *= tt
            out += c[seg, k]
        return out

    def transformed(self, matrix: ArrayLike) -> PolynomialPath:
        m = _affine(matrix)
        c = self._coeffs @ m[:3, :3].T
        c[:, 0] += m[:3, 3]  # only the constant term moves
        return PolynomialPath(c, self._cyclic, self._widths)

    def __repr__(self) -> str:
        return f"PolynomialPath(n_segments={self.n_segments}, degree={self.degree}, cyclic={self._cyclic})"


def _affine(matrix: ArrayLike) -> NDArray[np.float64]:
    m = np.asarray(matrix, dtype=np.float64)
    if m.shape != (4, 4):
        raise InvalidParameterError(f"`matrix` must have shape (4, 4), got {m.shape}.", "matrix")
    return m


def bernstein_to_power(degree: int) -> NDArray[np.float64]:
    """Matrix ``B`` with power coefficients ``a = B @ control`` for a Bézier curve.

    Returns
    -------
    ndarray, shape (degree + 1, degree + 1)
        ``B[k, j] = C(d, k) C(k, j) (-1)**(k - j)`` for ``j <= k``.
    """
    d = int(degree)
    b = np.zeros((d + 1, d + 1))
    for k in range(d + 1):
        for j in range(k + 1):
            b[k, j] = comb(d, k) * comb(k, j) * (-1) ** (k - j)
    return b


class CompositePath(Path):
    """Several paths one after another: joined splines, or spline-and-bridge chains.

    Parameters
    ----------
    parts : sequence of Path
        The pieces of part ``k`` follow those of part ``k - 1`` on the segment grid.
    cyclic : bool
        Recorded only (the parts must close the loop themselves).
    """

    def __init__(self, parts: list[Path], cyclic: bool = False) -> None:
        if not parts:
            raise PathError("A joined path needs at least one part.", "parts")
        self._parts = list(parts)
        counts = np.array([p.n_segments for p in self._parts])
        self._offsets = np.concatenate([[0], np.cumsum(counts)])
        self._cyclic = bool(cyclic)

    @property
    def parts(self) -> list[Path]:
        return list(self._parts)

    @property
    def n_segments(self) -> int:
        return int(self._offsets[-1])

    @property
    def cyclic(self) -> bool:
        return self._cyclic

    @property
    def knot_widths(self) -> NDArray[np.float64]:
        return np.concatenate([p.knot_widths for p in self._parts])

    def _dispatch(self, seg: NDArray[np.intp], t: NDArray[np.float64], n: int) -> NDArray[np.float64]:
        part = np.searchsorted(self._offsets, seg, side="right") - 1
        out = np.empty(np.shape(seg) + (3,))
        for k in np.unique(part):
            mask = part == k
            out[mask] = self._parts[k].evaluate_piece(seg[mask] - self._offsets[k], t[mask], n)
        return out

    def evaluate(self, u: ArrayLike, n: int = 0) -> NDArray[np.float64]:
        seg, t = self.locate(u)
        return self._dispatch(np.atleast_1d(seg), np.atleast_1d(t), n).reshape(np.shape(seg) + (3,))

    def evaluate_piece(self, segment: ArrayLike, t: ArrayLike, n: int = 0) -> NDArray[np.float64]:
        seg = np.asarray(segment, dtype=np.intp)
        tt = np.broadcast_to(np.asarray(t, dtype=np.float64), seg.shape)
        return self._dispatch(np.atleast_1d(seg), np.atleast_1d(tt), n).reshape(seg.shape + (3,))

    def transformed(self, matrix: ArrayLike) -> CompositePath:
        return CompositePath([p.transformed(matrix) for p in self._parts], self._cyclic)

    def __repr__(self) -> str:
        return f"CompositePath(parts={len(self._parts)}, n_segments={self.n_segments})"
