"""What every arc-length method provides: a table of lengths at knots, and s(u) between them.

Also the limits every method keeps, so that it answers in bounded time and memory:

- :data:`MIN_TOLERANCE`: a tolerance below it is refused by name.  A length is a sum
  of float64 numbers; each is rounded to half an epsilon (1.1e-16) of itself, and
  the speeds or chords summed are themselves a few epsilons off, so no method can
  promise (or check) a length to better than a few epsilons of itself.
- :data:`MAX_INTERVALS`: the most table intervals an adaptive method grows to on its
  own; past it the method stops and reports ``converged = False``.
- Rounding is part of every ``error_estimate``: each method adds the rounding of its
  speeds or chords (:attr:`.frames.Frames.length_rounding`) and of summing them
  (:func:`cumulative_lengths`), and stops refining an interval once the difference
  that would tell it to halve is no larger than that rounding (halving would not
  help).  Between :data:`MIN_TOLERANCE` and the rounding of a given path, a method
  returns the best float64 gives and ``converged = False`` with an honest estimate.
"""

from __future__ import annotations

from abc import ABC, abstractmethod

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import InvalidParameterError, PathError
from ..paths.path import Path
from .frames import EPS, Frames, piece_frames

#: Largest table a method may be asked to start from (entries): beyond it a request
#: (``samples=2**40``) is refused by name instead of failing to allocate terabytes.
MAX_TABLE_SIZE = 2**24
#: Most table intervals an adaptive method builds by itself (subdivision to a million
#: leaves takes about half a second and a few hundred MB of temporaries): past it, it
#: stops refining and reports ``converged = False``.
MAX_INTERVALS = 2**20
#: Smallest relative tolerance accepted (about 4.5 float64 epsilons): a length summed
#: in float64 from rounded speeds or chords is a few epsilons off at best.
MIN_TOLERANCE = 1e-15


def check_table_size(entries: int, parameter: str) -> None:
    """Refuse a table of more than :data:`MAX_TABLE_SIZE` entries, naming the option."""
    if entries > MAX_TABLE_SIZE:
        raise InvalidParameterError(
            f"`{parameter}` asks for a table of {entries:,} entries; at most {MAX_TABLE_SIZE:,} are allowed "
            "(lower it, or loosen the tolerance).",
            parameter,
        )


def check_tolerance(tolerance: float) -> float:
    """``tolerance`` as a float, or an error naming the parameter: not a positive
    number, or below :data:`MIN_TOLERANCE` (what float64 arithmetic can reach)."""
    ok = isinstance(tolerance, (int, float, np.floating)) and not isinstance(tolerance, bool)
    if not (ok and np.isfinite(tolerance) and tolerance > 0):
        raise InvalidParameterError(f"`tolerance` must be a positive number, got {tolerance!r}.", "tolerance")
    if tolerance < MIN_TOLERANCE:
        raise InvalidParameterError(
            f"`tolerance` {float(tolerance):g} is finer than float64 arithmetic can reach: the smallest is "
            f"{MIN_TOLERANCE:g} relative to the length (about {MIN_TOLERANCE / EPS:.1f} float64 epsilons of "
            f"{EPS:.2g}; a length is a sum of rounded numbers).",
            "tolerance",
        )
    return float(tolerance)


def cumulative_lengths(lengths: NDArray[np.float64]) -> NDArray[np.float64]:
    """``[0, l_0, l_0 + l_1, ...]``, shape (J + 1,), each within about one epsilon of
    the exact prefix sum however many terms (``np.cumsum`` alone errs up to ``J``
    epsilons of the total).

    The rounding of every step of the running sum is recovered exactly (Knuth's
    TwoSum: ``s_k + e_k = s_(k-1) + l_k`` in exact arithmetic) and the errors, all
    tiny, are summed in turn.  Non-decreasing for non-negative lengths.
    """
    x = np.asarray(lengths, dtype=np.float64)
    out = np.empty(len(x) + 1)
    out[0] = 0.0
    s = np.cumsum(x, out=out[1:])
    prev = out[:-1]
    back = s - prev
    e = prev - (s - back)  # TwoSum: s_k + e_k = s_(k-1) + x_k exactly
    e += x - back
    np.cumsum(e, out=e)
    s += e
    return np.maximum.accumulate(out, out=out)


#: Summing a table (:func:`cumulative_lengths`) rounds by about an epsilon of the
#: total, and the length is itself a rounded float (half an epsilon): every
#: ``error_estimate`` counts two epsilons of the length for them.
SUM_ROUNDING = 2 * EPS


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
        The method's own estimate of the absolute error of ``length``, rounding
        included.
    frame : Frames
        The path's pieces in their own frames (:mod:`.frames`): every speed and chord
        a method uses comes from it.
    """

    #: Name used by ``ArcLength(method=...)``.
    name: str = ""
    frame: Frames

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
        return self.frame.speed(u)


def frames_for(path: Path, frames: Frames | None) -> Frames:
    """``frames`` if given (built once for a path by the caller), else the path's own."""
    return frames if frames is not None else piece_frames(path)
