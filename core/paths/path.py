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

from ..checks import (
    MAX_COORDINATE,
    all_finite,
    broadcast_shape,
    flag,
    index_text,
    parameters,
    real_array,
    whole_number,
)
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
            Global parameters; values outside ``[0, m]`` (infinities too) are clamped.
            At a joint ``u = i`` the piece starting there is used (the last piece at
            ``u = m``).
        n : int
            Derivative order, a whole number from 0 to :data:`MAX_ORDER`.

        Returns
        -------
        ndarray, shape (..., 3)

        Raises
        ------
        InvalidParameterError
            ``u`` not numbers (strings, booleans, ragged rows) or NaN (its index
            named); ``n`` not a whole number >= 0.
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
        """Split global parameters ``u`` (shape (...), clamped to ``[0, m]``) into piece
        indices and local parameters in [0, 1], both of shape (...).

        Raises
        ------
        InvalidParameterError
            ``u`` not numbers, or NaN.
        """
        uu = np.clip(parameters(u, "u"), 0.0, float(self.n_segments))
        seg = np.minimum(uu.astype(np.intp), self.n_segments - 1)  # uu >= 0: truncation is floor
        return seg, uu - seg

    def pieces(self, segment: ArrayLike, t: ArrayLike) -> tuple[NDArray[np.intp], NDArray[np.float64]]:
        """The arguments of :meth:`evaluate_piece`, checked: piece indices (whole numbers
        in ``0 .. m - 1``) and local parameters (finite, clamped to [0, 1]), broadcast
        together to one shape.

        Raises
        ------
        InvalidParameterError
            ``segment`` not whole numbers or out of range, ``t`` not finite numbers,
            shapes that do not broadcast; the message names the argument.
        """
        m = self.n_segments
        s = real_array(segment, "segment")
        if s.size and not (s.min() >= 0 and s.max() <= m - 1 and np.array_equal(s, np.floor(s))):
            bad = (s < 0) | (s > m - 1) | (s != np.floor(s))
            raise InvalidParameterError(
                f"`segment` must be whole numbers from 0 to {m - 1} (the path has {m} pieces), got "
                f"{float(s[bad].flat[0]):g}{index_text(bad)}.",
                "segment",
            )
        tt = np.clip(real_array(t, "t"), 0.0, 1.0)
        if s.shape != tt.shape:
            shape = broadcast_shape([("segment", s.shape), ("t", tt.shape)])
            s, tt = np.broadcast_to(s, shape), np.broadcast_to(tt, shape)
        return s.astype(np.intp), tt

    def speed(self, u: ArrayLike) -> NDArray[np.float64]:
        """Parametric speed ``|dP/du|``, shape (...) for ``u`` of shape (...)."""
        d = self.evaluate(u, 1)
        return np.sqrt(np.einsum("...i,...i->...", d, d))

    def evaluate_piece(self, segment: ArrayLike, t: ArrayLike, n: int = 0) -> NDArray[np.float64]:
        """Evaluate chosen pieces at local parameters (so a joint can be approached
        from either side).

        Parameters
        ----------
        segment : array_like of int, shape (...)
            Piece indices, ``0 .. m - 1``.
        t : array_like, shape (...)
            Local parameters in [0, 1] (clamped), broadcast against ``segment``.
        n : int
            Derivative order with respect to ``u`` (= ``t``), a whole number >= 0.

        Returns
        -------
        ndarray, shape (..., 3)

        Raises
        ------
        InvalidParameterError
            See :meth:`pieces`; ``n`` not a whole number >= 0.
        """
        seg, tt = self.pieces(segment, t)
        # Nudging into the piece keeps the generic implementation correct at t = 1.
        return self.evaluate(seg + tt * (1.0 - 1e-15), n)


#: Highest derivative order :meth:`Path.evaluate` takes (a rational curve's cost grows
#: with the square of the order; no use of a path needs more than its third).
MAX_ORDER = 32


def derivative_order(n: object) -> int:
    """A derivative order: a whole number from 0 to :data:`MAX_ORDER` (``True`` and 1.5
    are not), as an ``int``."""
    if isinstance(n, (int, np.integer)) and not isinstance(n, (bool, np.bool_)) and 0 <= n <= MAX_ORDER:
        return int(n)
    raise InvalidParameterError(f"`n` must be a non-negative integer (at most {MAX_ORDER}), got {n!r}.", "n")


def _check_finite(coeffs: NDArray[np.float64], what: str) -> None:
    """Every coordinate finite and at most :data:`~..checks.MAX_COORDINATE` in size;
    else the first segment at fault is named."""
    if all_finite(coeffs) and (coeffs.size == 0 or max(coeffs.max(), -coeffs.min()) <= MAX_COORDINATE):
        return
    axes = tuple(range(1, coeffs.ndim))
    bad = ~np.isfinite(coeffs).all(axis=axes)
    if bad.any():
        raise PathError(
            f"Segment {int(np.flatnonzero(bad)[0])} has a non-finite coordinate (NaN or inf) in `{what}`.", what
        )
    big = int(np.flatnonzero((np.abs(coeffs) > MAX_COORDINATE).any(axis=axes))[0])
    raise PathError(
        f"Segment {big} has a coordinate of {float(np.abs(coeffs[big]).max()):.3g}; `{what}` must be at most "
        f"{MAX_COORDINATE:g} in size.",
        what,
    )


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
        c = np.array(real_array(coefficients, "coefficients", finite=False, error=PathError))  # a copy, made read-only
        if c.ndim != 3 or c.shape[1] < 1 or c.shape[2] != 3:
            raise PathError(f"`coefficients` must have shape (m, d + 1, 3), got {c.shape}.", "coefficients")
        if c.shape[0] == 0:
            raise PathError("The path has no segments (it needs at least two points).", "coefficients")
        if c.shape[1] > MAX_DEGREE + 1:
            raise PathError(f"`coefficients` are of degree {c.shape[1] - 1}; at most {MAX_DEGREE} is supported.", "coefficients")
        _check_finite(c, "coefficients")
        c.setflags(write=False)
        self._coeffs = c
        self._cyclic = flag(cyclic, "cyclic")
        self._derivatives: dict[int, NDArray[np.float64]] = {0: c}
        self._widths = _knot_widths(knot_widths, len(c))

    @classmethod
    def from_bezier(cls, control: ArrayLike, cyclic: bool = False, knot_widths: ArrayLike | None = None) -> PolynomialPath:
        """Pieces given as Bézier control points of any degree (1 to
        :data:`MAX_DEGREE`), shape (m, d + 1, 3)."""
        ctrl = real_array(control, "control", finite=False, error=PathError)
        if ctrl.ndim != 3 or ctrl.shape[2] != 3 or not 2 <= ctrl.shape[1] <= MAX_DEGREE + 1:
            raise PathError(
                f"`control` must have shape (m, d + 1, 3) with 1 <= d <= {MAX_DEGREE}, got {ctrl.shape}.", "control"
            )
        _check_finite(ctrl, "control")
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
        n = derivative_order(n)
        seg, t = self.locate(u)
        return self._horner(seg, t, n)

    def evaluate_piece(self, segment: ArrayLike, t: ArrayLike, n: int = 0) -> NDArray[np.float64]:
        n = derivative_order(n)
        seg, tt = self.pieces(segment, t)
        return self._horner(seg, tt, n)

    def _horner(self, seg: NDArray[np.intp], t: NDArray[np.float64], n: int) -> NDArray[np.float64]:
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


#: Highest polynomial degree of a path's pieces (and of :func:`bernstein_to_power`):
#: the power basis of a Bézier piece of degree d has coefficients up to ~2**(2d), so
#: past this its rounding swamps the curve (and the binomials overflow floats past 1029).
MAX_DEGREE = 30


def _knot_widths(knot_widths: ArrayLike | None, count: int) -> NDArray[np.float64]:
    """Piece widths, shape (count,): positive and finite (ones when not given)."""
    if knot_widths is None:
        return np.ones(count)
    w = real_array(knot_widths, "knot_widths", finite=False, error=PathError)
    if w.shape != (count,) or not (all_finite(w) and (w > 0).all()):
        raise PathError(f"`knot_widths` must be {count} positive widths.", "knot_widths")
    return w


def _affine(matrix: ArrayLike) -> NDArray[np.float64]:
    """A (4, 4) affine transform ``M @ [x, y, z, 1]``: finite numbers, bottom row
    ``0, 0, 0, 1`` (a projective matrix would not map a curve to a curve of the same
    kind), entries no larger than :data:`~..checks.MAX_COORDINATE`."""
    m = real_array(matrix, "matrix", (4, 4), "(4, 4)", ndim=2)
    if not np.allclose(m[3], [0.0, 0.0, 0.0, 1.0], rtol=0.0, atol=1e-6):
        raise InvalidParameterError(
            f"`matrix` must be affine (its last row 0, 0, 0, 1), got last row {m[3].tolist()}.", "matrix"
        )
    if np.abs(m).max() > MAX_COORDINATE:
        raise InvalidParameterError(f"`matrix` has an entry beyond {MAX_COORDINATE:g}.", "matrix")
    return m


def bernstein_to_power(degree: int) -> NDArray[np.float64]:
    """Matrix ``B`` with power coefficients ``a = B @ control`` for a Bézier curve.

    Parameters
    ----------
    degree : int
        0 to :data:`MAX_DEGREE`.

    Returns
    -------
    ndarray, shape (degree + 1, degree + 1)
        ``B[k, j] = C(d, k) C(k, j) (-1)**(k - j)`` for ``j <= k``.
    """
    d = whole_number(degree, "degree", 0, MAX_DEGREE)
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
        self._parts = path_list(parts, "parts")
        counts = np.array([p.n_segments for p in self._parts])
        self._offsets = np.concatenate([[0], np.cumsum(counts)])
        self._cyclic = flag(cyclic, "cyclic")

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
        n = derivative_order(n)
        seg, t = self.locate(u)
        return self._dispatch(np.atleast_1d(seg), np.atleast_1d(t), n).reshape(np.shape(seg) + (3,))

    def evaluate_piece(self, segment: ArrayLike, t: ArrayLike, n: int = 0) -> NDArray[np.float64]:
        n = derivative_order(n)
        seg, tt = self.pieces(segment, t)
        return self._dispatch(np.atleast_1d(seg), np.atleast_1d(tt), n).reshape(seg.shape + (3,))

    def transformed(self, matrix: ArrayLike) -> CompositePath:
        return CompositePath([p.transformed(matrix) for p in self._parts], self._cyclic)

    def __repr__(self) -> str:
        return f"CompositePath(parts={len(self._parts)}, n_segments={self.n_segments})"


def path_list(parts: object, name: str) -> list[Path]:
    """``parts`` as a non-empty list of :class:`Path` (a list or tuple of them); anything
    else -- an empty list, a string, a list holding something that is not a path --
    is an error naming ``name`` and the first item at fault."""
    if isinstance(parts, (list, tuple)) and not parts:
        raise PathError(f"A joined path needs at least one part (`{name}` is empty).", name)
    if not isinstance(parts, (list, tuple)):
        raise PathError(f"`{name}` must be a list of paths, got {type(parts).__name__}.", name)
    for i, p in enumerate(parts):
        if not isinstance(p, Path):
            raise PathError(f"`{name}` must hold paths; item {i} is {type(p).__name__}.", name)
    return list(parts)
