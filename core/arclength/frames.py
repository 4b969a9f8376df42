"""Every piece in its own frame: chords and speeds whose rounding does not grow with
the distance from the origin.

A path far from the origin (a curve a millimetre long at a kilometre) holds absolute
coordinates whose last bits are ``eps * |P|`` -- a large fraction of a small piece.
Two things lose those digits if they are computed naively:

- the difference of two absolute positions, ``P(b) - P(a)`` (a chord): its rounding
  is ``eps * |P|``, not ``eps * |P(b) - P(a)|``;
- the power coefficients of a Bézier piece, ``3 (P1 - P0)`` and so on, formed from
  absolute control points (``BezierPath.coefficients``): the speed evaluated from
  them carries the same absolute rounding.

:func:`piece_frames` gives each piece in a frame that moves with it:

- a Bézier piece from the differences of its control points to its first one
  (differences of nearby floats are exact), so its coefficients are as accurate as
  the curve's own size allows;
- a polynomial piece from its coefficients without the constant term;
- a chord of a polynomial piece as ``(b - a) |Q(a, b)|`` with the divided difference
  ``Q(a, b) = sum_k c_k (a^(k-1) + a^(k-2) b + ... + b^(k-1))`` -- no subtraction of
  positions at all, so a chord is accurate to a few ``eps`` of itself however short;
- any other path (B-spline, NURBS, Lagrange) translated as a whole so that its start
  is the origin (its own ``transformed``): its rounding is then that of its extent,
  whatever its position.

Each frame also estimates its rounding: :attr:`Frames.speed_rounding` is the error of
a computed speed on each piece (see :data:`ROUNDING`), so
``sum(speed_rounding)`` is what rounding can add to a length measured from these
speeds or chords (:attr:`Frames.length_rounding`), however many intervals it is
summed from.
"""

from __future__ import annotations

from abc import ABC, abstractmethod

import numpy as np
from numpy.typing import NDArray

from ..paths.bezier import BezierPath
from ..paths.path import CompositePath, Path, PolynomialPath, bernstein_to_power

EPS = float(np.finfo(np.float64).eps)

#: Rounding of a speed on a polynomial piece, in units of ``eps * |sum_k k |c_k||``
#: (``c_k`` the piece's coefficients in its own frame).  A strict bound counts every
#: operation (forming the coefficients, two per Horner step, the norm, the
#: quadrature's products): about ``2 degree + 7`` units.  Measured on 150 random
#: chains of one to three cubics (1e-3 to 1e3 in size, offsets up to 1e7; lengths by
#: adaptive Gauss-Legendre at tolerance 1e-15 against mpmath on the floats the path
#: holds) and 300 single cubics, the rounding of a whole length never exceeded 0.19
#: unit, nor 1.4 epsilons of the length: the errors are not all of one sign.  Half a
#: unit keeps a margin of more than two over the worst seen (and with the sum's two
#: epsilons, never less than 2.5 epsilons of the length in all), without refusing
#: tolerances the arithmetic meets.
ROUNDING = 0.5

#: A minimum of a polynomial piece's speed counts as a near-cusp (and is made a knot
#: by the adaptive quadrature) where the speed there is below this fraction of the
#: piece's ``|sum_k k |c_k||``.  Ordinary turns stay above it (0.14 and more on the
#: S-curve of the issue); a knot at a turn that is not sharp costs a few intervals.
SHARP_MINIMUM = 0.05


class Frames(ABC):
    """Pieces of a path in their own frames (see the module docstring).

    Attributes
    ----------
    n_segments : int
    speed_rounding : ndarray, shape (m,)
        Estimated absolute rounding error of a speed computed on each piece (and, per
        unit of parameter, of a chord's length).
    """

    n_segments: int
    speed_rounding: NDArray[np.float64]

    @property
    def length_rounding(self) -> float:
        """Estimated rounding of a length summed from this path's speeds or chords."""
        return float(self.speed_rounding.sum())

    @abstractmethod
    def derivative(self, seg: NDArray[np.intp], t: NDArray[np.float64], n: int) -> NDArray[np.float64]:
        """``n``-th derivative (``n >= 1``) of pieces ``seg`` at local ``t``, shape ``t.shape + (3,)``."""

    @abstractmethod
    def chords(
        self, seg: NDArray[np.intp], ta: NDArray[np.float64], tb: NDArray[np.float64]
    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """``|P(tb) - P(ta)|`` on pieces ``seg`` (local parameters, ``ta <= tb``), and the
        estimated rounding of each, both of shape ``seg.shape``."""

    @property
    def brackets(self) -> bool:
        """Whether :meth:`PolynomialFrames.bracket` (the arc length between chord and
        control polygon) is available; if not, tables fall back to Richardson's estimate."""
        return False

    def sharp_minima(self, ratio: float = SHARP_MINIMUM) -> tuple[NDArray[np.intp], NDArray[np.float64]]:
        """Near-cusps inside pieces (see :meth:`PolynomialFrames.sharp_minima`); none
        are known for paths that are not polynomial pieces."""
        return np.zeros(0, dtype=np.intp), np.zeros(0)

    def locate(self, u: NDArray[np.float64]) -> tuple[NDArray[np.intp], NDArray[np.float64]]:
        """Piece and local parameter of global ``u`` (clamped; a joint belongs to the
        piece that starts there, the end to the last piece) -- as :meth:`Path.locate`,
        without its NaN check (the callers' parameters are their own)."""
        uu = np.clip(u, 0.0, float(self.n_segments))
        seg = np.minimum(uu.astype(np.intp), self.n_segments - 1)
        return seg, uu - seg

    def speed(self, u: NDArray[np.float64]) -> NDArray[np.float64]:
        """``|dP/du|`` at global parameters ``u``, any shape."""
        seg, t = self.locate(np.asarray(u, dtype=np.float64))
        return np.linalg.norm(self.derivative(seg, t, 1), axis=-1)


class PolynomialFrames(Frames):
    """Polynomial pieces with the constant term removed: ``P_i(t) - P_i(0)``.

    Parameters
    ----------
    coefficients : ndarray, shape (m, d + 1, 3)
        Power coefficients of the pieces in their own frames (``coefficients[:, 0]`` is
        ignored: it is the frame's origin).
    """

    def __init__(self, coefficients: NDArray[np.float64]) -> None:
        c = np.array(coefficients, dtype=np.float64)
        c[:, 0] = 0.0
        self.coefficients = c
        self.degree = c.shape[1] - 1
        self.n_segments = c.shape[0]
        self._derivatives: dict[int, NDArray[np.float64]] = {0: c}
        k = np.arange(c.shape[1], dtype=np.float64)
        # Componentwise sum_k k |c_k| bounds sum_k k |c_k| t^(k-1) on [0, 1]: the scale of
        # the speed's Horner evaluation error, and of the divided difference's (h_(k-1) <= k).
        scale = np.linalg.norm(np.einsum("k,mkd->md", k, np.abs(c)), axis=-1)
        self.scale = scale
        self.speed_rounding = ROUNDING * EPS * scale

    def sharp_minima(self, ratio: float = SHARP_MINIMUM) -> tuple[NDArray[np.intp], NDArray[np.float64]]:
        """Interior minima of the speed sharper than ``ratio`` (see
        :data:`SHARP_MINIMUM`): their pieces and local parameters.

        A cusp (the speed zero inside a piece) or a near-cusp is a kink, or nearly,
        of the speed: quadrature across it converges slowly, and an interval and its
        halves can agree by accident of where the kink falls among their nodes.  As a
        knot it is an end of two intervals instead, on each of which the speed is
        smooth.  The minima are roots of ``P' . P''``, a polynomial of degree
        ``2 d - 3``, found for all pieces at once as eigenvalues of companion matrices.
        """
        d = self.degree
        none = (np.zeros(0, dtype=np.intp), np.zeros(0))
        if d < 2:
            return none
        m, n = self.n_segments, 2 * d - 3
        d1, d2 = self._derivative_coefficients(1), self._derivative_coefficients(2)
        # P' . P'' in ascending powers: the products of coefficients, summed along
        # anti-diagonals (power i + j).
        products = np.einsum("mid,mjd->mij", d1, d2).reshape(m, -1)
        coef = products @ _anti_diagonals(d)
        size = np.abs(coef).max(axis=1)
        # A vanishing leading coefficient only sends a root far beyond [0, 1].
        floor = np.where(size > 0, 1e-30 * size, 1.0)
        lead = np.where(np.abs(coef[:, n]) > floor, coef[:, n], floor)
        if n == 1:
            roots = (-coef[:, 0] / lead)[:, None].astype(complex)
        else:
            companion = np.zeros((m, n, n))
            companion[:, _SUBDIAGONAL[n][0], _SUBDIAGONAL[n][1]] = 1.0
            companion[:, :, -1] = -coef[:, :n] / lead[:, None]
            roots = np.linalg.eigvals(companion)
        t = roots.real
        keep = (size[:, None] > 0) & (np.abs(roots.imag) <= 1e-9) & (t > 1e-9) & (t < 1 - 1e-9)
        seg, t = np.nonzero(keep)[0], t[keep]
        if not seg.size:
            return none
        # Minima only (the dot product rises through zero), and sharp ones.
        slope = np.einsum("kj,kj->k", coef[seg, 1:] * np.arange(1, n + 1), t[:, None] ** np.arange(n))
        velocity = self.first_derivative(self.coefficients[seg], t)
        speed = np.sqrt(np.einsum("ki,ki->k", velocity, velocity))
        sharp = (slope > 0) & (speed < ratio * self.scale[seg])
        seg, t = seg[sharp], t[sharp]
        order = np.lexsort((t, seg))
        return seg[order], t[order]

    def _derivative_coefficients(self, n: int) -> NDArray[np.float64]:
        if n not in self._derivatives:
            prev = self._derivative_coefficients(n - 1)
            k = np.arange(1, prev.shape[1], dtype=np.float64)
            self._derivatives[n] = prev[:, 1:] * k[None, :, None] if prev.shape[1] > 1 else np.zeros_like(prev[:, :1])
        return self._derivatives[n]

    def derivative(self, seg: NDArray[np.intp], t: NDArray[np.float64], n: int) -> NDArray[np.float64]:
        return self._horner(self._derivative_coefficients(n), seg, np.clip(t, 0.0, 1.0))

    @staticmethod
    def _horner(c: NDArray[np.float64], seg: NDArray[np.intp], t: NDArray[np.float64]) -> NDArray[np.float64]:
        cs = c[seg]  # one gather, shape t.shape + (d + 1, 3)
        tt = t[..., None]
        out = cs[..., -1, :].copy()
        for k in range(c.shape[1] - 2, -1, -1):
            out *= tt
            out += cs[..., k, :]
        return out

    def speed(self, u: NDArray[np.float64]) -> NDArray[np.float64]:
        seg, t = self.locate(np.asarray(u, dtype=np.float64))
        d = self._horner(self._derivative_coefficients(1), seg, t)
        return np.sqrt(np.einsum("...i,...i->...", d, d))

    def divided_differences(
        self,
        seg: NDArray[np.intp],
        ta: NDArray[np.float64],
        tb: NDArray[np.float64],
        gathered: NDArray[np.float64] | None = None,
    ) -> NDArray[np.float64]:
        """``(P(tb) - P(ta)) / (tb - ta)`` without subtracting positions, shape
        ``ta.shape + (3,)``; ``gathered``: ``coefficients[seg]``, if already taken."""
        cs = self.coefficients[seg] if gathered is None else gathered
        a, b = ta[..., None], tb[..., None]
        # Q(a, b) = sum_k c_k h_(k-1)(a, b), h_0 = 1, h_k = b h_(k-1) + a^k: every term
        # of h is non-negative, so Q is as accurate as the speed it tends to.
        q = cs[..., 1, :].copy()
        power, h = np.ones_like(a), np.ones_like(a)
        for k in range(2, cs.shape[-2]):
            power = power * a
            h = b * h + power
            q += cs[..., k, :] * h
        return q

    def first_derivative(self, gathered: NDArray[np.float64], t: NDArray[np.float64]) -> NDArray[np.float64]:
        """``P'(t)`` from ``coefficients[seg]`` already taken (``gathered``)."""
        d = gathered.shape[-2] - 1
        tt = t[..., None]
        out = d * gathered[..., d, :]
        for k in range(d - 1, 0, -1):
            out = out * tt + k * gathered[..., k, :]
        return out

    def chords(
        self, seg: NDArray[np.intp], ta: NDArray[np.float64], tb: NDArray[np.float64]
    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        width = tb - ta
        length = width * np.linalg.norm(self.divided_differences(seg, ta, tb), axis=-1)
        return length, width * self.speed_rounding[seg] + EPS * length

    @property
    def brackets(self) -> bool:
        """Whether :meth:`bracket` applies: pieces of degree 3 or less."""
        return self.degree <= 3

    def bracket(
        self,
        seg: NDArray[np.intp],
        ta: NDArray[np.float64],
        tb: NDArray[np.float64],
        da: NDArray[np.float64],
        db: NDArray[np.float64],
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
        """Chord and control polygon of each stretch ``[ta, tb]`` of a piece of degree
        <= 3, between which its arc length lies, and the rounding of the pair.

        The stretch is itself a cubic Bézier curve, with control points ``P(ta)``,
        ``P(ta) + w/3 P'(ta)``, ``P(tb) - w/3 P'(tb)``, ``P(tb)`` (``w = tb - ta``); a
        Bézier curve is no longer than its control polygon and no shorter than its
        chord.  ``da``, ``db``: ``P'`` at ``ta`` and ``tb`` (shared with the
        neighbouring stretches by the callers).
        """
        width = tb - ta
        w = width[..., None]
        q = self.divided_differences(seg, ta, tb)
        chord = width * np.linalg.norm(q, axis=-1)
        ends = np.linalg.norm(da, axis=-1) + np.linalg.norm(db, axis=-1)
        polygon = width / 3 * ends + np.linalg.norm(w * q - w / 3 * (da + db), axis=-1)
        return chord, polygon, 4 * width * self.speed_rounding[seg] + EPS * (chord + polygon)


_ANTI_DIAGONALS: dict[int, NDArray[np.float64]] = {}
#: Sub-diagonal indices of companion matrices, by size.
_SUBDIAGONAL = {n: (np.arange(1, n), np.arange(n - 1)) for n in range(2, 64)}


def _anti_diagonals(d: int) -> NDArray[np.float64]:
    """Matrix summing the products ``a_i b_j`` of coefficients of ``P'`` (degree
    ``d - 1``) and ``P''`` (``d - 2``), flattened, into the powers ``i + j``."""
    if d not in _ANTI_DIAGONALS:
        power = (np.arange(d)[:, None] + np.arange(d - 1)[None, :]).ravel()
        _ANTI_DIAGONALS[d] = (power[:, None] == np.arange(2 * d - 2)[None, :]).astype(float)
    return _ANTI_DIAGONALS[d]


class TranslatedFrames(Frames):
    """Any other path, translated as a whole so that its start is the origin.

    Its pieces cannot be re-expressed one by one, but translating the whole path
    (``path.transformed``) makes its rounding that of its extent, not of its
    position.  Its rounding is estimated from samples of each piece: a few ``eps`` of
    the largest coordinate (for chords: each chord carries it, so a table of many
    chords accumulates it) and of the largest speed and coordinate (for speeds, which
    a rational curve forms from positions) met on it.
    """

    #: Samples per piece for the magnitude estimates.
    SAMPLES = 9

    def __init__(self, path: Path) -> None:
        self.n_segments = path.n_segments
        origin = path.evaluate(0.0)
        shift = np.eye(4)
        shift[:3, 3] = -origin
        try:
            self.path = path.transformed(shift)
        except NotImplementedError:  # a path type that cannot move: measured where it is
            self.path = path
        m = self.n_segments
        seg = np.repeat(np.arange(m), self.SAMPLES)
        t = np.tile(np.linspace(0.0, 1.0, self.SAMPLES), m)
        where = np.linalg.norm(self.path.evaluate_piece(seg, t), axis=-1).reshape(m, -1).max(axis=1)
        fast = np.linalg.norm(self.path.evaluate_piece(seg, t, 1), axis=-1).reshape(m, -1).max(axis=1)
        self.position_rounding = 4 * EPS * where
        self.speed_rounding = 4 * EPS * (fast + where)

    def derivative(self, seg: NDArray[np.intp], t: NDArray[np.float64], n: int) -> NDArray[np.float64]:
        return self.path.evaluate_piece(seg, t, n)

    def speed(self, u: NDArray[np.float64]) -> NDArray[np.float64]:
        return np.linalg.norm(self.path.evaluate(np.asarray(u, dtype=np.float64), 1), axis=-1)

    def chords(
        self, seg: NDArray[np.intp], ta: NDArray[np.float64], tb: NDArray[np.float64]
    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        pa, pb = self.path.evaluate_piece(seg, ta), self.path.evaluate_piece(seg, tb)
        length = np.linalg.norm(pb - pa, axis=-1)
        return length, 2 * self.position_rounding[seg] + EPS * length


class CompositeFrames(Frames):
    """The frames of a joined path's parts, one after another."""

    def __init__(self, parts: list[Frames]) -> None:
        self.parts = parts
        counts = np.array([p.n_segments for p in parts])
        self._offsets = np.concatenate([[0], np.cumsum(counts)])
        self.n_segments = int(self._offsets[-1])
        self.speed_rounding = np.concatenate([p.speed_rounding for p in parts])

    def _part(self, seg: NDArray[np.intp]) -> NDArray[np.intp]:
        return np.searchsorted(self._offsets, seg, side="right") - 1

    def derivative(self, seg: NDArray[np.intp], t: NDArray[np.float64], n: int) -> NDArray[np.float64]:
        seg, t = np.broadcast_arrays(np.asarray(seg), np.asarray(t, dtype=np.float64))
        part = self._part(seg)
        out = np.empty(seg.shape + (3,))
        for k in np.unique(part):
            mask = part == k
            out[mask] = self.parts[k].derivative(seg[mask] - self._offsets[k], t[mask], n)
        return out

    def chords(
        self, seg: NDArray[np.intp], ta: NDArray[np.float64], tb: NDArray[np.float64]
    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        part = self._part(seg)
        length, rounding = np.empty(seg.shape), np.empty(seg.shape)
        for k in np.unique(part):
            mask = part == k
            length[mask], rounding[mask] = self.parts[k].chords(seg[mask] - self._offsets[k], ta[mask], tb[mask])
        return length, rounding


_CUBIC = bernstein_to_power(3)


def _bezier_frames(control: NDArray[np.float64]) -> PolynomialFrames:
    """Cubic Bézier pieces from their control points' differences to the first one."""
    local = control - control[:, :1]  # exact wherever the piece is small beside its position
    return PolynomialFrames(np.einsum("kj,mjd->mkd", _CUBIC, local))


def _polynomial_parts(frames: list[Frames]) -> PolynomialFrames | None:
    """One :class:`PolynomialFrames` for several (degrees padded), or None."""
    if not all(isinstance(f, PolynomialFrames) for f in frames):
        return None
    polys = [f for f in frames if isinstance(f, PolynomialFrames)]
    d = max(f.degree for f in polys)
    return PolynomialFrames(np.concatenate([np.pad(f.coefficients, ((0, 0), (0, d - f.degree), (0, 0))) for f in polys]))


def piece_frames(path: Path) -> Frames:
    """The pieces of ``path`` in their own frames (see the module docstring)."""
    if isinstance(path, BezierPath):
        return _bezier_frames(np.asarray(path.control))
    if isinstance(path, PolynomialPath):
        return PolynomialFrames(path.coefficients)
    if isinstance(path, CompositePath):
        parts = [piece_frames(p) for p in path.parts]
        merged = _polynomial_parts(parts)
        return merged if merged is not None else CompositeFrames(parts)
    return TranslatedFrames(path)
