"""What every arc-length method provides: a table of lengths at knots, and s(u) between them."""

from __future__ import annotations

from abc import ABC, abstractmethod

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import InvalidParameterError, PathError
from ..paths.path import Path

#: Largest table a method may be asked to start from (entries): beyond it a request
#: (``samples=2**40``) is refused by name instead of failing to allocate terabytes.
MAX_TABLE_SIZE = 2**24


def check_table_size(entries: int, parameter: str) -> None:
    """Refuse a table of more than :data:`MAX_TABLE_SIZE` entries, naming the option."""
    if entries > MAX_TABLE_SIZE:
        raise InvalidParameterError(
            f"`{parameter}` asks for a table of {entries:,} entries; at most {MAX_TABLE_SIZE:,} are allowed "
            "(lower it, or loosen the tolerance).",
            parameter,
        )


def check_tolerance(tolerance: float) -> float:
    """``tolerance`` as a float, or an error naming the parameter."""
    ok = isinstance(tolerance, (int, float, np.floating)) and not isinstance(tolerance, bool)
    if not (ok and np.isfinite(tolerance) and tolerance > 0):
        raise InvalidParameterError(f"`tolerance` must be a positive number, got {tolerance!r}.", "tolerance")
    return float(tolerance)


class Measure(ABC):
    """Arc length of one path by one method.

    Attributes
    ----------
    path : Path
    knots : ndarray, shape (J + 1,)
        Increasing parameters; every segment joint is among them.
    cumulative : ndarray, shape (J + 1,)
        The method's arc length from the start to each knot.
    length : float
    error_estimate : float
        The method's own estimate of the absolute error of ``length``.
    """

    #: Name used by ``ArcLength(method=...)``.
    name: str = ""

    def __init__(self, path: Path, knots: NDArray[np.float64], cumulative: NDArray[np.float64], error: float) -> None:
        self.path = path
        self.knots = knots
        self.cumulative = cumulative
        self.length = float(cumulative[-1])
        self.error_estimate = float(error)
        if not self.length > 0.0:
            raise PathError("The path has zero length (all its points coincide).", "path")
        knots.setflags(write=False)
        cumulative.setflags(write=False)

    def interval_of_u(self, u: NDArray[np.float64]) -> NDArray[np.intp]:
        j = np.searchsorted(self.knots, u, side="right") - 1
        return np.clip(j, 0, len(self.knots) - 2)

    def interval_of_s(self, s: NDArray[np.float64]) -> NDArray[np.intp]:
        # 'right' steps past zero-length intervals (coincident points) to the next one.
        j = np.searchsorted(self.cumulative, s, side="right") - 1
        return np.clip(j, 0, len(self.cumulative) - 2)

    @abstractmethod
    def s_in_interval(self, j: NDArray[np.intp], u: NDArray[np.float64]) -> NDArray[np.float64]:
        """Arc length to ``u``, given the table interval ``j`` that holds it."""

    def s_of_u(self, u: ArrayLike) -> NDArray[np.float64]:
        uu = np.clip(np.asarray(u, dtype=np.float64), 0.0, float(self.path.n_segments))
        return self.s_in_interval(self.interval_of_u(uu), uu)

    def ds_du(self, j: NDArray[np.intp], u: NDArray[np.float64]) -> NDArray[np.float64]:
        """Derivative of this method's ``s(u)``; the true speed unless overridden."""
        return self.path.speed(u)
