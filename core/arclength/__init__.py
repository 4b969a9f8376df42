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
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..checks import parameters
from ..errors import InvalidParameterError
from ..paths.path import Path
from .closed_form import ClosedForm, quadratic_coefficients
from .inverse import INVERSE_METHODS, InverseInterpolant, solve
from .measure import Measure, check_tolerance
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

__all__ = ["ArcLength", "DEFAULT_TOLERANCE", "INVERSE_METHODS", "METHODS", "Tabulated"]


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


def _build(path: Path, tolerance: float, method: str, options: dict[str, Any]) -> Measure:
    if method not in METHOD_OPTIONS:
        raise InvalidParameterError(f"Unknown arc-length method {method!r}; choose one of: {', '.join(METHODS)}.", "method")
    unknown = sorted(set(options) - set(METHOD_OPTIONS[method]))
    if unknown:
        takes = ", ".join(METHOD_OPTIONS[method]) or "no options"
        raise InvalidParameterError(
            f"Arc-length method {method!r} has no option {unknown[0]!r}; it takes {takes}.", unknown[0]
        )
    if method == "auto":
        if quadratic_coefficients(path) is not None:
            return ClosedForm(path)
        return GaussLegendre(path, tolerance, **options)
    if method == "table-linear":
        return ChordTable(path, tolerance, "linear", **options)
    if method == "table-cubic":
        return ChordTable(path, tolerance, "cubic", **options)
    if method == "adaptive-subdivision":
        return AdaptiveSubdivision(path, tolerance, **options)
    if method == "gauss-legendre":
        return GaussLegendre(path, tolerance, adaptive=False, **options)
    if method == "gauss-legendre-adaptive":
        return GaussLegendre(path, tolerance, **options)
    if method == "closed-form":
        return ClosedForm(path)
    raise InvalidParameterError(f"Unknown arc-length method {method!r}; choose one of: {', '.join(METHODS)}.", "method")


class ArcLength:
    """Arc-length table of a :class:`~..path.Path`.

    Parameters
    ----------
    path : Path
        The path to measure (any path type).
    tolerance : float
        Relative tolerance: lengths and inverses are correct to ``tolerance * length``
        (for the table methods, as estimated by the method itself).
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
        A tolerance that is not positive, an unknown method or inverse, or a method
        that does not apply (closed form on a cubic).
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
        The method's estimate of the absolute error of ``length``.
    converged : bool
        False when an adaptive method stopped at its refinement limit before its
        estimate met the tolerance (the motion reports it).
    """

    def __init__(
        self,
        path: Path,
        tolerance: float = DEFAULT_TOLERANCE,
        method: str = "auto",
        inverse: str = "hybrid",
        **options: object,
    ) -> None:
        self.tolerance = check_tolerance(tolerance)
        if inverse not in INVERSE_METHODS:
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
