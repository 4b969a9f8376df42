"""Arc length from chord tables: the lecture's forward differencing and its refinements.

- :class:`ChordTable` samples the path at uniform parameters (per segment, so every
  joint is a sample), sums chord lengths ``G(i) = G(i-1) + |P_i - P_(i-1)|`` and
  interpolates the table, linearly or with a cubic through the table values.  The
  table is doubled until two successive sizes agree (a Richardson estimate of its
  error meets the tolerance).
- :class:`AdaptiveSubdivision` splits intervals at their midpoint while
  ``| |P(a) - P(b)| - (|P(a) - P(m)| + |P(m) - P(b)|) |`` exceeds the threshold,
  after a minimum depth (the criterion alone can stop on an S-shaped interval whose
  midpoint happens to lie on the chord).
- :class:`Tabulated` is a table given as numbers, such as the lecture's worked example.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import InvalidParameterError, PathError
from ..path import Path
from .measure import Measure, check_tolerance


def _chord_lengths(path: Path, u: NDArray[np.float64]) -> NDArray[np.float64]:
    return np.linalg.norm(np.diff(path.evaluate(u), axis=0), axis=1)


class _InterpolatedTable(Measure):
    """A table of (u, s) with linear or cubic interpolation between entries."""

    def __init__(self, path: Path, knots: NDArray, cumulative: NDArray, error: float, interpolation: str) -> None:
        if interpolation not in ("linear", "cubic"):
            raise InvalidParameterError(
                f"`interpolation` must be 'linear' or 'cubic', got {interpolation!r}.", "interpolation"
            )
        super().__init__(path, knots, cumulative, error)
        self.interpolation = interpolation
        h = np.diff(knots)
        slope = np.diff(cumulative) / h
        if interpolation == "cubic":
            # Slopes at the entries from the table itself (Fritsch-Carlson limited, so
            # the interpolant stays monotone like the table).
            d = np.empty(len(knots))
            d[1:-1] = (slope[:-1] * h[1:] + slope[1:] * h[:-1]) / (h[:-1] + h[1:])
            d[0], d[-1] = slope[0], slope[-1]
            d = np.clip(d, 0.0, 3.0 * np.minimum(np.concatenate([slope, slope[-1:]]), np.concatenate([slope[:1], slope])))
            self._d = d
        self._slope = slope

    def s_in_interval(self, j: NDArray[np.intp], u: NDArray[np.float64]) -> NDArray[np.float64]:
        a, h = self.knots[j], self.knots[j + 1] - self.knots[j]
        x = (u - a) / h
        s0, ds = self.cumulative[j], self.cumulative[j + 1] - self.cumulative[j]
        if self.interpolation == "linear":
            return s0 + x * ds
        d0, d1 = self._d[j] * h, self._d[j + 1] * h
        h00, h10, h01, h11 = 2 * x**3 - 3 * x**2 + 1, x**3 - 2 * x**2 + x, -2 * x**3 + 3 * x**2, x**3 - x**2
        return s0 * (h00 + h01) + ds * h01 + d0 * h10 + d1 * h11

    def ds_du(self, j: NDArray[np.intp], u: NDArray[np.float64]) -> NDArray[np.float64]:
        if self.interpolation == "linear":
            return self._slope[j]
        a, h = self.knots[j], self.knots[j + 1] - self.knots[j]
        x = (u - a) / h
        ds = (self.cumulative[j + 1] - self.cumulative[j]) / h
        d0, d1 = self._d[j], self._d[j + 1]
        return ds * (6 * x - 6 * x**2) + d0 * (3 * x**2 - 4 * x + 1) + d1 * (3 * x**2 - 2 * x)

    def linear_inverse(self, s: NDArray[np.float64]) -> NDArray[np.float64]:
        """The table's own inverse: linear interpolation of u against s."""
        j = self.interval_of_s(s)
        ds = self.cumulative[j + 1] - self.cumulative[j]
        frac = np.divide(s - self.cumulative[j], ds, out=np.zeros_like(s), where=ds > 0)
        return self.knots[j] + frac * (self.knots[j + 1] - self.knots[j])


class ChordTable(_InterpolatedTable):
    """Forward-differencing table: chord lengths at uniform parameter samples.

    Parameters
    ----------
    path : Path
    tolerance : float
        Relative tolerance; the table doubles until the Richardson estimate
        ``(L_2n - L_n) / 3`` of its error is below an eighth of it (interpolating
        between entries errs by about as much again).
    interpolation : {"linear", "cubic"}
    samples : int, optional
        Samples per segment; fixes the table size instead of doubling.
    max_samples : int
        Cap on samples per segment when doubling.
    """

    def __init__(
        self,
        path: Path,
        tolerance: float,
        interpolation: str = "linear",
        samples: int | None = None,
        max_samples: int = 2**16,
    ) -> None:
        tol = check_tolerance(tolerance)
        m = path.n_segments
        if samples is not None:
            if int(samples) < 1:
                raise InvalidParameterError(f"`samples` must be at least 1, got {samples!r}.", "samples")
            n = int(samples)
            u = np.linspace(0.0, m, m * n + 1)
            chords = _chord_lengths(path, u)
            coarse = _chord_lengths(path, u[::2]).sum() if n % 2 == 0 else chords.sum()
            error = abs(chords.sum() - coarse) / 3.0
        else:
            n = 8
            u = np.linspace(0.0, m, m * n + 1)
            chords = _chord_lengths(path, u)
            while True:
                u2 = np.linspace(0.0, m, 2 * m * n + 1)
                chords2 = _chord_lengths(path, u2)
                # Chord sums converge as h^2: the error of the finer one is ~ diff / 3.
                # Interpolating between entries errs by about as much again, so the
                # table must do better than the tolerance by a margin.
                error = abs(chords2.sum() - chords.sum()) / 3.0
                u, chords, n = u2, chords2, 2 * n
                if error <= 0.125 * tol * chords.sum() or n >= max_samples:
                    break
        self.samples = n
        name = "table-linear" if interpolation == "linear" else "table-cubic"
        self.name = name
        super().__init__(path, u, np.concatenate([[0.0], np.cumsum(chords)]), error, interpolation)


class AdaptiveSubdivision(_InterpolatedTable):
    """Midpoint subdivision with the lecture's chord criterion and a minimum depth.

    Parameters
    ----------
    path : Path
    tolerance : float
        Relative tolerance: an interval of width ``w`` (in parameter) may keep a
        chord discrepancy of ``tolerance * L * w / (16 m)``, so the total, and the
        error of interpolating inside the leaves, stay below ``tolerance * L``.
    min_depth : int
        Every segment is halved at least this many times before the criterion applies.
    max_depth : int
    """

    name = "adaptive-subdivision"

    def __init__(self, path: Path, tolerance: float, min_depth: int = 3, max_depth: int = 24) -> None:
        tol = check_tolerance(tolerance)
        m = path.n_segments
        guess = _chord_lengths(path, np.linspace(0.0, m, 64 * m + 1)).sum()
        a = np.repeat(np.arange(m, dtype=np.float64), 2**min_depth) + np.tile(np.arange(2**min_depth) / 2**min_depth, m)
        b = a + 1.0 / 2**min_depth
        leaves_a, leaves_len = [], []
        err = 0.0
        for _ in range(min_depth, max_depth + 1):
            mid = 0.5 * (a + b)
            pa, pm, pb = path.evaluate(a), path.evaluate(mid), path.evaluate(b)
            whole = np.linalg.norm(pb - pa, axis=1)
            halves = np.linalg.norm(pm - pa, axis=1) + np.linalg.norm(pb - pm, axis=1)
            diff = np.abs(whole - halves)
            # diff / 3 is the halves' own error; interpolating inside a leaf adds
            # about as much, hence the margin.
            done = diff < 0.0625 * tol * guess * (b - a) / m
            if _ == max_depth:
                done[:] = True
            leaves_a += [a[done], mid[done]]
            leaves_len += [np.linalg.norm(pm - pa, axis=1)[done], np.linalg.norm(pb - pm, axis=1)[done]]
            err += float(diff[done].sum()) / 3.0
            a, b = np.concatenate([a[~done], mid[~done]]), np.concatenate([mid[~done], b[~done]])
            if not a.size:
                break
        starts = np.concatenate(leaves_a)
        lengths = np.concatenate(leaves_len)
        order = np.argsort(starts, kind="stable")
        knots = np.concatenate([starts[order], [float(m)]])
        super().__init__(path, knots, np.concatenate([[0.0], np.cumsum(lengths[order])]), err, "linear")


class Tabulated(_InterpolatedTable):
    """An arc-length table given as numbers (u_i, s_i), interpolated linearly.

    Parameters
    ----------
    u, s : array_like, shape (n,)
        Parameters and arc lengths, both increasing (s may repeat where the path
        stands still).

    Raises
    ------
    PathError
        Fewer than two rows, non-finite values, or a table that is not monotone; the
        message names the first row at fault.
    """

    name = "table"

    def __init__(self, u: ArrayLike, s: ArrayLike) -> None:
        uu = np.array(u, dtype=np.float64)
        ss = np.array(s, dtype=np.float64)
        if uu.ndim != 1 or uu.shape != ss.shape or len(uu) < 2:
            raise PathError("An arc-length table needs two equal-length columns with at least two rows.", "table")
        for name, col in (("u", uu), ("s", ss)):
            bad = np.flatnonzero(~np.isfinite(col))
            if bad.size:
                raise PathError(f"Row {int(bad[0])} of the arc-length table has a non-finite {name}.", "table")
        for name, col, strict in (("u", uu, True), ("s", ss, False)):
            step = np.diff(col)
            bad = np.flatnonzero(step <= 0 if strict else step < 0)
            if bad.size:
                i = int(bad[0]) + 1
                raise PathError(
                    f"The arc-length table is not monotone at row {i}: {name} = {col[i]:g} after {col[i - 1]:g} "
                    f"(u = {uu[i]:g}). Check that row for a misprint.",
                    "table",
                )
        self.path = None  # type: ignore[assignment]
        self.knots, self.cumulative = uu, ss
        self.length = float(ss[-1] - ss[0])
        self.error_estimate = 0.0
        self.interpolation = "linear"
        self._slope = np.diff(ss) / np.diff(uu)

    def s_of_u(self, u: ArrayLike) -> NDArray[np.float64]:
        uu = np.clip(np.asarray(u, dtype=np.float64), self.knots[0], self.knots[-1])
        return self.s_in_interval(self.interval_of_u(uu), uu)

    def u_of_s(self, s: ArrayLike) -> NDArray[np.float64]:
        ss = np.clip(np.asarray(s, dtype=np.float64), self.cumulative[0], self.cumulative[-1])
        return self.linear_inverse(ss)
