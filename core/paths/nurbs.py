"""B-splines and NURBS of any degree, with Blender's knot vectors.

:class:`BSplinePath` evaluates a (rational) B-spline by de Boor's algorithm,
vectorised over parameters, with exact derivatives: the derivative of a B-spline is
a B-spline of one degree less, and a NURBS is the projection of a B-spline in
homogeneous coordinates, differentiated by the quotient (Leibniz) rule.

As every :class:`~.path.Path`, it is parameterised on the segment grid: piece ``i``
is the ``i``-th non-empty knot span of the drawn range, mapped linearly onto
``[i, i + 1]``.
"""

from __future__ import annotations

from math import comb

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..checks import float_array, whole_number
from ..errors import InvalidParameterError, PathError
from .path import Path, _affine, derivative_order


def blender_knots(n_points: int, order: int, cyclic: bool = False, endpoint: bool = False, bezier: bool = False) -> NDArray[np.float64]:
    """The knot vector Blender builds for a legacy NURBS spline.

    The same algorithm in Blender 4.2, 4.5 and 5.0 (``calcknots`` in ``curve.cc``,
    ``calculate_knots`` in ``curve_nurbs.cc``), reimplemented from its description:
    inner knots step by one (by ``order - 1`` repeated knots with the Bézier option),
    the endpoint option repeats the end knots ``order`` times, and a cyclic spline
    continues the knot widths of its start.

    Parameters
    ----------
    n_points : int
        Number of control points ``n`` (before the cyclic wrap).
    order : int
        Blender's ``order_u`` ``k`` (degree + 1).
    cyclic, endpoint, bezier : bool
        ``use_cyclic_u``, ``use_endpoint_u``, ``use_bezier_u``.

    Returns
    -------
    ndarray, shape (n + k + (k - 1 if cyclic else 0),)
        Non-decreasing.

    Raises
    ------
    InvalidParameterError
        ``n_points`` not a whole number >= 2 or ``order`` not one >= 2 (Blender's
        smallest NURBS order: degree 1), or a flag that is not a bool.
    """
    n = whole_number(n_points, "n_points", 2)
    k = whole_number(order, "order", 2)
    for flag, value in (("cyclic", cyclic), ("endpoint", endpoint), ("bezier", bezier)):
        if not isinstance(value, (bool, np.bool_)):
            raise InvalidParameterError(f"`{flag}` must be True or False, got {value!r}.", flag)
    repeat_inner = k - 1 if bezier else 1
    head = (k - (1 if cyclic else 0)) if endpoint else (min(2, k - 1) if bezier else 1)
    tail = 2 * k - 1 if cyclic else (k if endpoint else 0)
    total = n + k + (k - 1 if cyclic else 0)
    knots = np.zeros(total)
    r, current, start = head, 0.0, 0
    if endpoint and cyclic:
        knots[0] = 0.0
        current, start = 1.0, 1
    for i in range(start, total - tail):
        knots[i] = current
        r -= 1
        if r == 0:
            current += 1.0
            r = repeat_inner
    for i in range(tail):
        knots[total - tail + i] = current + (knots[i] - knots[0])
    return knots


def check_blender_nurbs(n_points: int, order: int, cyclic: bool, endpoint: bool, bezier: bool) -> str | None:
    """Why Blender would not draw this NURBS spline, or None when it is valid."""
    if n_points < 2:
        return f"it has {n_points} point(s); a NURBS spline needs at least two"
    if order > n_points:
        return f"its order ({order}) is above its number of points ({n_points}); lower the order to {n_points} or add points"
    if order < 2:
        return f"its order ({order}) is below 2"
    if bezier:
        if cyclic and n_points % (order - 1):
            return f"with Bézier knots and cyclic, the number of points ({n_points}) must be a multiple of order - 1 ({order - 1})"
        if not cyclic and not endpoint and n_points <= order:
            return f"with Bézier knots, the number of points ({n_points}) must be greater than the order ({order})"
    return None


class BSplinePath(Path):
    """A B-spline or NURBS curve of any degree.

    Parameters
    ----------
    control : array_like, shape (n, 3)
        Control points (for a cyclic spline, the points before wrapping).
    knots : array_like, shape (n_used + degree + 1,)
        Non-decreasing knot vector, where ``n_used`` is ``n`` or, when cyclic,
        ``n + degree`` (the first ``degree`` points repeated at the end).
    degree : int
        Polynomial degree (Blender's order minus one), at least 1.
    weights : array_like, shape (n,), optional
        Rational weights (positive); ``None`` for a non-rational B-spline.
    cyclic : bool
        Wrap the first ``degree`` control points (and weights) after the last.
    drawn : (float, float), optional
        Parameter range drawn; by default ``knots[degree] .. knots[n_used]``.

    Raises
    ------
    PathError
        Wrong shapes, non-finite or non-positive values, decreasing knots, too few
        points for the degree, or an empty drawn range.
    """

    def __init__(
        self,
        control: ArrayLike,
        knots: ArrayLike,
        degree: int,
        weights: ArrayLike | None = None,
        cyclic: bool = False,
        drawn: tuple[float, float] | None = None,
    ) -> None:
        p = float_array(control, "control")
        t = float_array(knots, "knots")
        d = whole_number(degree, "degree", 1)
        if p.ndim != 2 or p.shape[1] != 3:
            raise PathError(f"`control` must have shape (n, 3), got {p.shape}.", "control")
        if not np.isfinite(p).all():
            raise PathError(f"Control point {int(np.flatnonzero(~np.isfinite(p).all(1))[0])} is not finite.", "control")
        if len(p) < (2 if cyclic else d + 1):
            raise PathError(
                f"A B-spline of degree {d} needs at least {d + 1} control points, got {len(p)}.", "control"
            )
        w = None if weights is None else float_array(weights, "weights")
        if w is not None and (w.shape != (len(p),) or not np.isfinite(w).all() or (w <= 0).any()):
            raise PathError("`weights` must be one positive finite weight per control point.", "weights")
        if cyclic:
            wrap = np.arange(len(p) + d) % len(p)
            p = p[wrap]
            w = None if w is None else w[wrap]
        n_used = len(p)
        if t.shape != (n_used + d + 1,) or not np.isfinite(t).all() or (np.diff(t) < 0).any():
            raise PathError(
                f"`knots` must be {n_used + d + 1} non-decreasing finite values for {n_used} points of degree {d}.",
                "knots",
            )
        lo, hi = drawn if drawn is not None else (t[d], t[n_used])
        # The pieces: non-empty knot spans inside the drawn range.
        spans = [i for i in range(d, n_used) if t[i + 1] > t[i] and t[i] >= lo and t[i + 1] <= hi]
        if not spans:
            raise PathError("The B-spline's drawn parameter range is empty.", "knots")
        self._degree = d
        self._knots = t
        self._cyclic = bool(cyclic)
        self._rational = w is not None
        # Homogeneous control points (w x, w y, w z, w) when rational.
        self._ctrl = np.column_stack([p * w[:, None], w]) if w is not None else p
        self._points = p
        self._weights = w
        self._spans = np.array(spans, dtype=np.intp)
        self._span_start = t[self._spans]
        self._span_width = t[self._spans + 1] - t[self._spans]
        self._deriv: dict[int, tuple[NDArray[np.float64], NDArray[np.float64], int]] = {0: (self._ctrl, t, d)}

    # ------------------------------------------------------------------ properties
    @property
    def n_segments(self) -> int:
        return len(self._spans)

    @property
    def cyclic(self) -> bool:
        return self._cyclic

    @property
    def degree(self) -> int:
        return self._degree

    @property
    def knots(self) -> NDArray[np.float64]:
        return self._knots

    @property
    def knot_widths(self) -> NDArray[np.float64]:
        return self._span_width

    @property
    def rational(self) -> bool:
        return self._rational

    def knot_parameter(self, u: ArrayLike) -> NDArray[np.float64]:
        """Knot-vector parameter of global parameters ``u``, shape (...)."""
        seg, t = self.locate(u)
        return self._span_start[seg] + t * self._span_width[seg]

    # ------------------------------------------------------------------ evaluation
    def _derivative_spline(self, n: int) -> tuple[NDArray[np.float64], NDArray[np.float64], int]:
        """Control points, knots and degree of the n-th derivative B-spline."""
        if n not in self._deriv:
            c, t, d = self._derivative_spline(n - 1)
            if d == 0:
                self._deriv[n] = (np.zeros_like(c[:1]), t[1:-1], 0)
            else:
                denom = t[d + 1 : len(c) + d] - t[1 : len(c)]
                with np.errstate(divide="ignore", invalid="ignore"):
                    q = d * (c[1:] - c[:-1]) / denom[:, None]
                q[denom == 0] = 0.0
                self._deriv[n] = (q, t[1:-1], d - 1)
        return self._deriv[n]

    def _de_boor(self, n: int, x: NDArray[np.float64], span: NDArray[np.intp]) -> NDArray[np.float64]:
        """Value of the n-th derivative spline at knot parameters ``x`` in spans ``span``."""
        c, t, d = self._derivative_spline(n)
        if d < 0 or not len(c):
            return np.zeros(x.shape + (self._ctrl.shape[1],))
        # The n-th derivative's knot vector is the original without n knots at each end.
        k = span - n
        idx = k[..., None] + np.arange(-d, 1)
        pts = c[np.clip(idx, 0, len(c) - 1)].copy()  # (..., d + 1, D)
        for r in range(1, d + 1):
            for j in range(d, r - 1, -1):
                i = k - d + j
                left, right = t[i], t[i + d - r + 1]
                with np.errstate(divide="ignore", invalid="ignore"):
                    alpha = np.where(right > left, (x - left) / (right - left), 0.0)[..., None]
                pts[..., j, :] = (1.0 - alpha) * pts[..., j - 1, :] + alpha * pts[..., j, :]
        return pts[..., d, :]

    def evaluate(self, u: ArrayLike, n: int = 0) -> NDArray[np.float64]:
        n = derivative_order(n)
        seg, t = self.locate(u)
        return self._evaluate(seg, t, n)

    def evaluate_piece(self, segment: ArrayLike, t: ArrayLike, n: int = 0) -> NDArray[np.float64]:
        n = derivative_order(n)
        seg, tt = self.pieces(segment, t)
        return self._evaluate(seg, tt, n)

    def _evaluate(self, seg: NDArray[np.intp], t: NDArray[np.float64], n: int) -> NDArray[np.float64]:
        span = self._spans[seg]
        width = self._span_width[seg]
        x = self._span_start[seg] + t * width
        scale = width[..., None]
        if not self._rational:
            return self._de_boor(n, x, span) * scale**n
        # Homogeneous derivatives A^(i) (3D part) and W^(i), then Leibniz for C = A / W.
        hom = [self._de_boor(i, x, span) for i in range(n + 1)]
        w0 = hom[0][..., 3:4]
        c = [hom[0][..., :3] / w0]
        for m in range(1, n + 1):
            acc = hom[m][..., :3].copy()
            for i in range(1, m + 1):
                acc -= comb(m, i) * hom[i][..., 3:4] * c[m - i]
            c.append(acc / w0)
        return c[n] * scale**n

    def transformed(self, matrix: ArrayLike) -> BSplinePath:
        """The curve under an affine map (exact: NURBS are affine invariant)."""
        m = _affine(matrix)
        n_orig = len(self._points) - (self._degree if self._cyclic else 0)
        pts = self._points[:n_orig] @ m[:3, :3].T + m[:3, 3]
        w = None if self._weights is None else self._weights[:n_orig]
        drawn = (self._span_start[0], self._span_start[-1] + self._span_width[-1])
        return BSplinePath(pts, self._knots, self._degree, w, self._cyclic, drawn)

    def __repr__(self) -> str:
        kind = "NURBS" if self._rational else "B-spline"
        return f"BSplinePath({kind}, degree={self._degree}, n_segments={self.n_segments}, cyclic={self._cyclic})"


def blender_nurbs(
    points: ArrayLike,
    weights: ArrayLike,
    order: int,
    cyclic: bool = False,
    endpoint: bool = False,
    bezier: bool = False,
) -> BSplinePath:
    """A NURBS spline exactly as Blender draws it (legacy Curve objects).

    Parameters
    ----------
    points : array_like, shape (n, 3)
    weights : array_like, shape (n,)
        ``SplinePoint.weight`` (the same value as ``co[3]``).
    order : int
        ``order_u``.
    cyclic, endpoint, bezier : bool
        ``use_cyclic_u``, ``use_endpoint_u``, ``use_bezier_u``.

    Raises
    ------
    PathError
        When Blender would not draw the spline (the message says why).
    """
    p = float_array(points, "points")
    k = whole_number(order, "order", 2)
    why = check_blender_nurbs(len(p), k, cyclic, endpoint, bezier)
    if why is not None:
        raise PathError(f"The NURBS spline cannot be drawn: {why}.", "order")
    knots = blender_knots(len(p), k, cyclic, endpoint, bezier)
    w = float_array(weights, "weights")
    if w.shape != (len(p),) or not np.isfinite(w).all() or (w <= 0).any():
        raise PathError(f"`weights` must be one positive finite weight per control point ({len(p)}).", "weights")
    rational = not np.allclose(w, w[0])
    return BSplinePath(p, knots, k - 1, w if rational else None, cyclic)
