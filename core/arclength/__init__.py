"""Arc length of a path: a prepared object with a tolerance, giving s(u) and u(s).

Every method of the lecture is available by name (``ArcLength(path, method=...)``):

========================== ============================================================
method                     how
========================== ============================================================
``table-linear``           forward-differencing chord table, linear interpolation
``table-cubic``            the same table, monotone cubic interpolation
``adaptive-subdivision``   midpoint subdivision with the lecture's chord criterion
``gauss-legendre``         fixed Gauss–Legendre rule, a set number of intervals
``gauss-legendre-adaptive`` intervals halved until they agree with their halves
``closed-form``            exact, for quadratic (or straight) pieces
``auto``                   closed form for quadratic paths, else adaptive quadrature
========================== ============================================================

and the inverse ``u(s)`` by ``hybrid`` (the default: safeguarded Newton), ``newton``,
``secant`` or ``bisection``.  With the default method and inverse, ``u(s)`` is
answered by a certified interpolant (:class:`~.inverse.InverseInterpolant`) once the
queries outnumber the table's intervals a few times over (before that, by the hybrid
root finder directly), and the root finder takes over where it cannot be certified.  The chord tables
invert their own table by linear interpolation, as the lecture does.

Precision: right, or saying why, in bounded time
--------------------------------------------------
- **Anywhere in space.**  Every method measures each piece in its own frame
  (:mod:`.frames`): speeds from coefficients formed from the differences of a
  piece's control points, chords as divided differences (never as the difference of
  two absolute positions).  A curve a millimetre long a thousand kilometres from the
  origin is measured as well as the same curve at the origin; what is left is the
  rounding of its coordinates themselves (``eps * |offset|`` per coordinate, moving
  the length by at most ``6 sqrt(3)`` times that per cubic piece).  Paths that are
  not polynomial pieces (B-splines, NURBS, Lagrange) are translated as a whole to
  start at the origin, which removes their position but not their extent.
- **A tolerance the arithmetic cannot reach is refused.**  Below
  :data:`~.measure.MIN_TOLERANCE` (1e-15 of the length, about 4.5 float64
  epsilons) ``ArcLength`` raises :class:`InvalidParameterError` naming
  ``tolerance``: a length summed in float64 from rounded speeds or chords cannot be
  promised, or checked, to less.
- **Refinement stops when halving stops helping.**  Above the floor a method may
  still meet the rounding of a particular path before its tolerance (its speeds are
  a few epsilons of ``sum_k k |c_k|``, which a sharply turning piece makes large
  against its length; a chord table of a million chords of a B-spline).  Every
  ``error_estimate`` includes that rounding; an interval whose check differs by no
  more than rounding is not halved again; no adaptive table grows past
  :data:`~.measure.MAX_INTERVALS` intervals.  The result is then the best float64
  gives, ``converged`` is False and ``error_estimate`` says how good it is.  Every
  build is bounded in time and memory (about a second at most, for any tolerance);
  queries cost in proportion to their number.
- **Estimates that bound the error.**  On pieces of degree 3 or less the chord
  tables and subdivision bound each interval's arc between its chord and the control
  polygon of its stretch (:meth:`.frames.PolynomialFrames.bracket`), instead of
  Richardson's extrapolation, which a reversal near a knot fools (on a curve that
  runs back along a line, the cubic table's estimate was half its error).  The adaptive quadrature makes every
  near-cusp of a polynomial piece a knot (:meth:`.frames.PolynomialFrames.sharp_minima`),
  where the speed's kink could otherwise make an interval agree with its halves by
  accident; the fixed rule's error is measured against the adaptive rule.
- **u(s)** is found to ``tolerance * length``, or to the rounding of ``s(u)`` (four
  epsilons of the length) where that is larger.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..checks import parameters, whole_number
from ..errors import InvalidParameterError
from ..paths.path import Path
from .closed_form import ClosedForm, quadratic_coefficients
from .frames import piece_frames
from .inverse import INVERSE_METHODS, InverseInterpolant, solve
from .measure import MAX_INTERVALS, MAX_TABLE_SIZE, MIN_TOLERANCE, Measure, check_tolerance
from .quadrature import GaussLegendre
from .tables import AdaptiveSubdivision, ChordTable, Tabulated

#: Default relative tolerance of arc lengths (relative to the path length).
DEFAULT_TOLERANCE = 1e-10
#: Queries per table interval from which building the inverse interpolant pays
#: (measured: ~9 us per interval to build, ~3 us per root-finding query).
INTERPOLANT_BREAK_EVEN = 3

METHODS = (
    "auto", "table-linear", "table-cubic", "adaptive-subdivision", "gauss-legendre", "gauss-legendre-adaptive",
    "closed-form",
)

__all__ = ["ArcLength", "DEFAULT_TOLERANCE", "INVERSE_METHODS", "MAX_INTERVALS", "METHODS", "MIN_TOLERANCE", "Tabulated"]


#: The options each method takes (``ArcLength(path, method=..., **options)``).
METHOD_OPTIONS = {
    "auto": ("order", "intervals", "max_level"),
    "table-linear": ("samples", "max_samples"),
    "table-cubic": ("samples", "max_samples"),
    "adaptive-subdivision": ("min_depth", "max_depth"),
    "gauss-legendre": ("order", "intervals"),
    "gauss-legendre-adaptive": ("order", "intervals", "max_level"),
    "closed-form": (),
}


def _check_quadrature_options(order: object = 8, intervals: object = 4, max_level: object = 30) -> None:
    """The options ``auto`` passes to the adaptive quadrature, checked as it checks them."""
    whole_number(order, "order", 2, 100)
    whole_number(intervals, "intervals", 1, MAX_TABLE_SIZE)
    whole_number(max_level, "max_level", 0, 60)


def _build(path: Path, tolerance: float, method: str, options: dict[str, Any]) -> Measure:
    if not isinstance(method, str) or method not in METHOD_OPTIONS:
        raise InvalidParameterError(
            f"Unknown arc-length `method` {method!r}; choose one of: {', '.join(METHODS)}.", "method"
        )
    unknown = sorted(set(options) - set(METHOD_OPTIONS[method]))
    if unknown:
        takes = ", ".join(METHOD_OPTIONS[method]) or "no options"
        raise InvalidParameterError(
            f"Arc-length method {method!r} has no option `{unknown[0]}`; it takes {takes}.", unknown[0]
        )
    frames = piece_frames(path)
    if method == "auto":
        if quadratic_coefficients(path, frames) is not None:
            _check_quadrature_options(**options)  # checked even where the closed form answers
            return ClosedForm(path, frames=frames)
        return GaussLegendre(path, tolerance, **options, frames=frames)
    if method == "table-linear":
        return ChordTable(path, tolerance, "linear", **options, frames=frames)
    if method == "table-cubic":
        return ChordTable(path, tolerance, "cubic", **options, frames=frames)
    if method == "adaptive-subdivision":
        return AdaptiveSubdivision(path, tolerance, **options, frames=frames)
    if method == "gauss-legendre":
        return GaussLegendre(path, tolerance, adaptive=False, **options, frames=frames)
    if method == "gauss-legendre-adaptive":
        return GaussLegendre(path, tolerance, **options, frames=frames)
    if method == "closed-form":
        return ClosedForm(path, frames=frames)
    raise InvalidParameterError(f"Unknown arc-length method {method!r}; choose one of: {', '.join(METHODS)}.", "method")


class ArcLength:
    """Arc-length table of a :class:`~..path.Path`.

    Parameters
    ----------
    path : Path
        The path to measure (any path type).
    tolerance : float
        Relative tolerance: lengths and inverses are correct to ``tolerance * length``
        (for the table methods, as estimated by the method itself), at least
        :data:`MIN_TOLERANCE` (1e-15).  Where rounding stops a method first,
        ``converged`` is False and ``error_estimate`` says what was reached.
    method : str
        One of :data:`METHODS`.
    inverse : str
        One of ``hybrid``, ``newton``, ``secant``, ``bisection``.
    **options
        Method options: ``order``, ``intervals``, ``max_level`` (Gauss–Legendre),
        ``samples`` (chord tables), ``min_depth``, ``max_depth`` (subdivision).

    Raises
    ------
    InvalidParameterError
        A tolerance that is not positive or is below :data:`MIN_TOLERANCE`, an unknown
        method or inverse, or a method that does not apply (closed form on a cubic).
    PathError
        A path of zero length.

    Attributes
    ----------
    length : float
    method : str
        The method used (``auto`` resolved).
    knots, cumulative : ndarray, shape (J + 1,)
        The table: parameters (every joint among them) and arc lengths.
    error_estimate : float
        The method's estimate of the absolute error of ``length``, the rounding of
        its arithmetic included.
    converged : bool
        False when an adaptive method stopped -- at its refinement limit, at
        :data:`MAX_INTERVALS`, or where halving no longer helped against rounding --
        before its estimate met the tolerance (the motion reports it).
    """

    def __init__(
        self,
        path: Path,
        tolerance: float = DEFAULT_TOLERANCE,
        method: str = "auto",
        inverse: str = "hybrid",
        **options: object,
    ) -> None:
        if not isinstance(path, Path):
            raise InvalidParameterError(
                f"`path` must be a path (a Path such as BezierPath), got {type(path).__name__}.", "path"
            )
        self.tolerance = check_tolerance(tolerance)
        if not isinstance(inverse, str) or inverse not in INVERSE_METHODS:
            raise InvalidParameterError(
                f"`inverse` must be one of {', '.join(INVERSE_METHODS)}, got {inverse!r}.", "inverse"
            )
        self.path = path
        self._measure = _build(path, self.tolerance, method, dict(options))
        self.method = self._measure.name
        self.inverse = inverse
        self.knots = self._measure.knots
        self.cumulative = self._measure.cumulative
        self.length = self._measure.length
        self.error_estimate = self._measure.error_estimate
        self.converged = bool(getattr(self._measure, "converged", True))
        self._interpolant: InverseInterpolant | None = None
        self._queries = 0  # answered by root finding so far (see u_of_s)
        self._table_inverse = isinstance(self._measure, ChordTable | AdaptiveSubdivision) and (
            self._measure.interpolation == "linear"
        )

    def s_of_u(self, u: ArrayLike) -> NDArray[np.float64]:
        """Arc length from the start of the path to parameter ``u``.

        Parameters
        ----------
        u : array_like, shape (...)
            Parameters in ``[0, m]`` (clamped).

        Returns
        -------
        ndarray, shape (...)
            Arc length in scene units.
        """
        return self._measure.s_of_u(parameters(u, "u"))

    def u_of_s(self, s: ArrayLike) -> NDArray[np.float64]:
        """Parameter at which the arc length from the start equals ``s``.

        Parameters
        ----------
        s : array_like, shape (...)
            Arc lengths in ``[0, length]`` (clamped).

        Returns
        -------
        ndarray, shape (...)
            Parameters in ``[0, m]``.  Where a stretch of the path has zero length
            (coincident control points) every parameter of the stretch is the same
            point; one of them is returned.
        """
        ss = np.clip(parameters(s, "s"), 0.0, self.length)
        shape = ss.shape
        flat = ss.ravel()
        if self._table_inverse and isinstance(self._measure, ChordTable | AdaptiveSubdivision):
            u = self._measure.linear_inverse(flat)
        elif self.inverse == "hybrid" and isinstance(self._measure, GaussLegendre | ClosedForm):
            # The interpolant costs about three root-finding queries per table
            # interval to build and almost nothing per query after; build it only once
            # the queries would pay for it (a few frames on a long track need not).
            if self._interpolant is None and self._queries + flat.size < INTERPOLANT_BREAK_EVEN * (len(self.knots) - 1):
                self._queries += flat.size
                u = solve(self._measure, flat, "hybrid", 0.05 * self.tolerance * self.length)
            else:
                if self._interpolant is None:
                    self._interpolant = InverseInterpolant(self._measure, self.tolerance)
                u = self._interpolant(flat)
        else:
            u = solve(self._measure, flat, self.inverse, 0.05 * self.tolerance * self.length)
        return u.reshape(shape)

    def segment_lengths(self) -> NDArray[np.float64]:
        """Length of each segment, shape (m,)."""
        at_joints = np.searchsorted(self.knots, self.path.grid)
        return np.diff(self.cumulative[at_joints])

    def __repr__(self) -> str:
        return (
            f"ArcLength(length={self.length:.12g}, method={self.method!r}, intervals={len(self.knots) - 1}, "
            f"tolerance={self.tolerance:g})"
        )
