"""Piecewise cubic Bézier paths: the curve type Blender draws for Bézier splines.

A path of ``m`` segments is parameterised by ``u`` in ``[0, m]``: segment ``i`` covers
``[i, i + 1]`` and its local parameter is ``t = u - i`` (the segment grid of
:class:`~.path.Path`).  Re-timing by arc length is a separate object
(:mod:`.arclength`).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .. import checks
from ..checks import all_finite, flag, real_array
from ..errors import PathError
from .path import PolynomialPath, _affine, _check_finite, bernstein_to_power

_CUBIC = bernstein_to_power(3)


def halves(control: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Each cubic split at ``t = 1/2`` (de Casteljau): ``control`` (n, 4, d) -> the left
    and right halves, (n, 4, d) each.  Each half's control polygon lies closer to its part
    of the curve, which is what subdividing proofs (clearance certificates) rely on."""
    p0, p1, p2, p3 = control[:, 0], control[:, 1], control[:, 2], control[:, 3]
    a, b, c = (p0 + p1) / 2, (p1 + p2) / 2, (p2 + p3) / 2
    d, e = (a + b) / 2, (b + c) / 2
    f = (d + e) / 2
    return np.stack([p0, a, d, f], 1), np.stack([f, e, c, p3], 1)


class BezierPath(PolynomialPath):
    """A chain of cubic Bézier segments in 3D.

    Parameters
    ----------
    control : array_like, shape (m, 4, 3)
        Control points of each segment: start point, its outgoing handle, the next
        point's incoming handle, end point.  Consecutive segments normally share an end
        point, but this is not required (the path is then discontinuous; see
        :meth:`gaps`).
    cyclic : bool
        Whether the last segment closes the path back to the first point.  Only
        recorded here; the closing segment must be part of ``control``.
    knot_widths : array_like, shape (m,), optional
        Widths of the segments in the curve's own parameter, when it was built on
        knots (see :attr:`~.path.Path.knot_widths`); ones by default.

    Raises
    ------
    PathError
        If ``control`` is not numbers, has the wrong shape, no segments, or
        coordinates that are not finite or beyond :data:`~..checks.MAX_COORDINATE`;
        ``knot_widths`` not positive widths, ``cyclic`` not a bool.
    """

    def __init__(self, control: ArrayLike, cyclic: bool = False, knot_widths: ArrayLike | None = None) -> None:
        ctrl = np.array(real_array(control, "control", finite=False, error=PathError))  # a copy, made read-only
        if ctrl.ndim != 3 or ctrl.shape[1:] != (4, 3):
            raise PathError(
                f"`control` must have shape (m, 4, 3), got {ctrl.shape}.", "control"
            )
        if ctrl.shape[0] == 0:
            raise PathError("The path has no segments (it needs at least two points).", "control")
        _check_finite(ctrl, "control")
        ctrl.setflags(write=False)
        self._control = ctrl
        super().__init__(np.einsum("kj,mjd->mkd", _CUBIC, ctrl), cyclic, knot_widths)

    @classmethod
    def from_spline(
        cls,
        points: ArrayLike,
        handles_left: ArrayLike,
        handles_right: ArrayLike,
        cyclic: bool = False,
    ) -> BezierPath:
        """Build a path from a Blender-style list of Bézier points.

        Parameters
        ----------
        points, handles_left, handles_right : array_like, shape (n, 3)
            Each knot, its incoming handle and its outgoing handle.
        cyclic : bool
            Add the closing segment from the last point back to the first.

        Returns
        -------
        BezierPath
            ``n - 1`` segments, or ``n`` when ``cyclic``.

        Raises
        ------
        PathError
            Arrays that are not numbers, not all of shape (n, 3), fewer than two
            points, coordinates not finite or too large (the segment named).
        """
        cyclic = flag(cyclic, "cyclic")
        arrays = [real_array(a, name, finite=False, error=PathError) for a, name in
                  ((points, "points"), (handles_left, "handles_left"), (handles_right, "handles_right"))]
        if arrays[0].ndim != 2 or arrays[0].shape[1:] != (3,) or any(a.shape != arrays[0].shape for a in arrays):
            raise PathError(
                "`points`, `handles_left` and `handles_right` must all have shape (n, 3), got "
                f"{', '.join(str(a.shape) for a in arrays)}.",
                "points",
            )
        if len(arrays[0]) < 2:
            raise PathError(
                f"A path needs at least two points, got {len(arrays[0])} in `points`.", "points"
            )
        for a, name in zip(arrays, ("points", "handles_left", "handles_right")):  # the first bad point named
            if not all_finite(a):
                i = int(np.flatnonzero(~np.isfinite(a).all(axis=1))[0])
                raise PathError(f"Point {i} of `{name}` has a non-finite coordinate (NaN or inf).", name)
            checks.points(a, name)  # and none beyond MAX_COORDINATE
        p, hl, hr = arrays
        nxt = np.roll(np.arange(len(p)), -1)
        count = len(p) if cyclic else len(p) - 1
        idx, idx_next = np.arange(count), nxt[:count]
        control = np.stack([p[idx], hr[idx], hl[idx_next], p[idx_next]], axis=1)
        return cls(control, cyclic=cyclic)

    @classmethod
    def from_polyline(cls, points: ArrayLike, cyclic: bool = False) -> BezierPath:
        """Exact Bézier form of a polyline (handles at thirds: uniform speed per edge).

        Parameters
        ----------
        points : array_like, shape (n, 3)
        cyclic : bool
            Close the polyline with an edge from the last point to the first.

        Raises
        ------
        PathError
            ``points`` not numbers of shape (n, 3), fewer than two, not finite (the
            point named) or too large.
        """
        cyclic = flag(cyclic, "cyclic")
        p = real_array(points, "points", finite=False, error=PathError)
        if p.ndim != 2 or p.shape[1:] != (3,):
            raise PathError(f"`points` must have shape (n, 3), got {p.shape}.", "points")
        if len(p) < 2:
            raise PathError(f"A path needs at least two points, got {len(p)} in `points`.", "points")
        if not all_finite(p):
            i = int(np.flatnonzero(~np.isfinite(p).all(axis=1))[0])
            raise PathError(f"Point {i} of `points` has a non-finite coordinate (NaN or inf).", "points")
        checks.points(p, "points")  # and none beyond MAX_COORDINATE (the point named)
        q = np.concatenate([p, p[:1]]) if cyclic else p
        a, b = q[:-1], q[1:]
        control = np.stack([a, a + (b - a) / 3.0, a + 2.0 * (b - a) / 3.0, b], axis=1)
        return cls(control, cyclic=cyclic)

    # ------------------------------------------------------------------ properties
    @property
    def control(self) -> NDArray[np.float64]:
        """Control points, shape (m, 4, 3) (read-only)."""
        return self._control

    def transformed(self, matrix: ArrayLike) -> BezierPath:
        """The path under an affine map (exact: Bézier curves are affine invariant).

        Parameters
        ----------
        matrix : array_like, shape (4, 4)
            Homogeneous transform, applied as ``M @ [x, y, z, 1]``.
        """
        m = _affine(matrix)
        return BezierPath(self._control @ m[:3, :3].T + m[:3, 3], self._cyclic, self._widths)

    def to_spline(self) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
        """Points and handles of a Blender Bézier spline drawing this path.

        The inverse of :meth:`from_spline` for a continuous path.  Open ends get the
        handle mirrored through their point (Blender needs one on both sides).

        Returns
        -------
        points, handles_left, handles_right : ndarray, shape (n, 3)
            ``n = m + 1`` points, or ``m`` when cyclic.
        """
        c = self._control
        if self._cyclic:
            points = c[:, 0]
            right = c[:, 1]
            left = np.roll(c[:, 2], 1, axis=0)
            return points.copy(), left.copy(), right.copy()
        points = np.concatenate([c[:, 0], c[-1:, 3]])
        right = np.concatenate([c[:, 1], 2 * c[-1:, 3] - c[-1:, 2]])
        left = np.concatenate([2 * c[:1, 0] - c[:1, 1], c[:, 2]])
        return points, left, right

    def gaps(self) -> NDArray[np.float64]:
        """Distance between the end of each segment and the start of the next.

        Returns
        -------
        ndarray, shape (m - 1,)
            Zero for a continuous path.
        """
        c = self._control
        return np.linalg.norm(c[1:, 0] - c[:-1, 3], axis=-1)

    def __repr__(self) -> str:
        return f"BezierPath(n_segments={self.n_segments}, cyclic={self._cyclic})"
