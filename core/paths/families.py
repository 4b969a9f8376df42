"""Curves through (or near) points: the interpolation families of the lecture.

Every family returns a :class:`~.path.Path` on the segment grid, one piece per pair of
neighbouring points (B-splines: one piece per knot span).  The cubic families return
an exact :class:`~.bezier.BezierPath`, so the result converts to a Blender Bézier
curve without loss.

=================  ========  =========  ===============================================
family             passes    control    continuity at joints
=================  ========  =========  ===============================================
linear             yes       local      C0
catmull-rom        yes       local      C1 (G1 for centripetal/chordal)
kochanek-bartels   yes       local      C1 when continuity = 0, else C0
hermite            yes       local      C1 with the given tangents
natural-cubic      yes       global     C2
bspline            no        local      C(degree - 1) (uniform knots)
parabolic          yes       local      C1
lagrange           yes       global     C-infinity (one polynomial; oscillates)
=================  ========  =========  ===============================================
"""

from __future__ import annotations

import dataclasses
import inspect
from collections.abc import Callable
from math import comb
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..checks import (
    MAX_COORDINATE,
    all_finite,
    flag,
    float_array,
    index_text,
    one_of,
    real_array,
    whole_number,
)
from ..checks import points as checked_points
from ..errors import InvalidParameterError, PathError
from ..messages import Message
from ..registry import Parameter, Registry, format_parameters
from ..tridiagonal import solve_tridiagonal
from .bezier import BezierPath
from .nurbs import BSplinePath
from .path import Path, PolynomialPath, _affine, derivative_order

#: Family names accepted by :func:`through_points` (:data:`FAMILIES` reads them from text).
FAMILY_NAMES = (
    "linear", "catmull-rom", "kochanek-bartels", "hermite", "natural-cubic", "bspline", "parabolic", "lagrange",
)
#: Knot spacing of the parameterised families: the exponent of the chord length.
PARAMETERISATIONS = {"uniform": 0.0, "centripetal": 0.5, "chordal": 1.0}
#: Lagrange interpolation through more points than this gets a warning.
LAGRANGE_WARN_POINTS = 6
#: ... and through more than this is refused (the polynomial is numerically useless).
LAGRANGE_MAX_POINTS = 30
#: Points closer than this (scene units) coincide, whatever their extent: chords this
#: short have no meaning, and their squares and products would underflow.
TINY_CHORD = 1e-100
#: Largest size of a Kochanek-Bartels tension, continuity or bias (the usual range is
#: -1 to 1; far beyond, the tangents are so long that the curve is all loops).
TCB_LIMIT = 1000.0


def _points(points: ArrayLike, minimum: int = 2) -> NDArray[np.float64]:
    """The points of a family: numbers of shape (n, 3), at least ``minimum`` of them,
    finite and within :data:`~..checks.MAX_COORDINATE` (the first at fault named)."""
    p = checked_points(points, "points")
    if len(p) < minimum:
        raise PathError(f"This curve needs at least {minimum} points, got {len(p)} in `points`.", "points")
    return p


def _parameterisation(value: object) -> float:
    """The exponent of the chord length of a parameterisation name."""
    return PARAMETERISATIONS[one_of(value, "parameterisation", PARAMETERISATIONS)]


def _distinct(p: NDArray[np.float64], cyclic: bool) -> tuple[NDArray[np.float64], list[Message]]:
    """Drop points equal to their predecessor (zero chords break the knot spacing);
    on a closed path, also points at the end equal to the first (the closing chord).

    "Equal" is within 1e-12 of the points' extent, or :data:`TINY_CHORD`: a chord that
    short is below the resolution of the coordinates (and its length may even
    underflow to zero).
    """
    tol = max(1e-12 * float(np.ptp(p, axis=0).max()), TINY_CHORD) if len(p) else 0.0

    def coincide(a: NDArray[np.float64], b: NDArray[np.float64]) -> NDArray[np.bool_]:
        return np.all(a == b, axis=-1) | (np.linalg.norm(a - b, axis=-1) <= tol)

    same = coincide(p[1:], p[:-1])
    keep = np.concatenate([[True], ~same])
    if cyclic:
        last = len(p) - 1
        while last > 0 and (not keep[last] or coincide(p[last], p[0])):
            keep[last] = False
            last -= 1
    messages = []
    if not keep.all():
        dropped = np.flatnonzero(~keep).tolist()
        messages.append(Message.info(
            f"Repeated point(s) {dropped[:10]} dropped (a point equal to the one before it"
            + (", or to the first point of a closed path)." if cyclic else ").")
        ))
    q = p[keep]
    if len(q) < 2:
        raise PathError("All the points coincide; there is no path through them.", "points")
    if cyclic and len(q) < 3:
        raise PathError(
            f"A closed path needs at least 3 distinct points, got {len(q)} once repeats are dropped.", "points"
        )
    return q, messages


def _hermite_to_bezier(
    p0: NDArray[np.float64], p1: NDArray[np.float64], m0: NDArray[np.float64], m1: NDArray[np.float64], cyclic: bool, widths: NDArray[np.float64] | None = None
) -> BezierPath:
    """Cubic Hermite pieces (end points, end tangents per unit parameter) as Bézier."""
    control = np.stack([p0, p0 + m0 / 3.0, p1 - m1 / 3.0, p1], axis=1)
    return BezierPath(control, cyclic, widths)


def _neighbours(p: NDArray[np.float64], cyclic: bool, ends: str) -> NDArray[np.float64]:
    """Points with one neighbour added at each end: P[-1], P[0], ..., P[n-1], P[n]."""
    if cyclic:
        return np.concatenate([p[-1:], p, p[:2]])
    if ends == "repeat":
        first, last = p[:1], p[-1:]
    else:  # "extrapolate" (checked by the caller)
        first, last = 2 * p[:1] - p[1:2], 2 * p[-1:] - p[-2:-1]
    return np.concatenate([first, p, last])


def _knot_steps(q: NDArray[np.float64], alpha: float) -> NDArray[np.float64]:
    """Chord lengths between neighbouring points to the power ``alpha``, shape (n - 1,)."""
    d = np.diff(q, axis=0)
    return np.sqrt(np.einsum("ij,ij->i", d, d)) ** alpha


# ---------------------------------------------------------------------------- families
def linear(points: ArrayLike, cyclic: bool = False) -> BezierPath:
    """The polygon through the points (exact Bézier form, uniform speed per edge).

    Parameters
    ----------
    points : array_like, shape (n, 3)
        At least 2.
    cyclic : bool
        Close the polygon with an edge back to the first point.
    """
    return BezierPath.from_polyline(_points(points), cyclic=flag(cyclic, "cyclic"))


def catmull_rom(points: ArrayLike, parameterisation: str = "centripetal", cyclic: bool = False, ends: str = "extrapolate") -> BezierPath:
    """Catmull-Rom spline: uniform, centripetal or chordal (Barry-Goldman form).

    Parameters
    ----------
    points : array_like, shape (n, 3)
    parameterisation : {"uniform", "centripetal", "chordal"}
        Knot spacing ``|P[i+1] - P[i]| ** alpha`` with alpha 0, 1/2, 1.  Centripetal
        never forms cusps or self-intersections within a segment.
    cyclic : bool
    ends : {"extrapolate", "repeat"}
        Phantom end points of an open curve: reflected (``2 P[0] - P[1]``) or the end
        point repeated (as Blender's Curves objects do).

    Returns
    -------
    BezierPath
        ``n - 1`` segments (``n`` when cyclic).

    Raises
    ------
    PathError
        ``points`` not finite numbers of shape (n, 3), fewer than 2 (distinct, for
        the chord-length parameterisations; 3 when cyclic).
    InvalidParameterError
        An unknown ``parameterisation`` or ``ends``, ``cyclic`` not a bool.
    """
    alpha = _parameterisation(parameterisation)
    ends = one_of(ends, "ends", ("extrapolate", "repeat"))
    cyclic = flag(cyclic, "cyclic")
    p = _points(points)
    if alpha:
        p, _ = _distinct(p, cyclic)
    q = _neighbours(p, cyclic, ends)
    dt = _knot_steps(q, alpha)
    count = len(p) if cyclic else len(p) - 1
    i = np.arange(count)
    p0, p1, p2, p3 = q[i], q[i + 1], q[i + 2], q[i + 3]
    d0, d1, d2 = dt[i, None], dt[i + 1, None], dt[i + 2, None]
    with np.errstate(divide="ignore", invalid="ignore"):
        m1 = (p1 - p0) / d0 - (p2 - p0) / (d0 + d1) + (p2 - p1) / d1
        m2 = (p2 - p1) / d1 - (p3 - p1) / (d1 + d2) + (p3 - p2) / d2
    # A repeated phantom end point (zero chord) has no difference quotient: drop that term.
    m1 = np.where(d0 > 0, m1, (p2 - p1) / d1)
    m2 = np.where(d2 > 0, m2, (p2 - p1) / d1)
    return _hermite_to_bezier(p1, p2, m1 * d1, m2 * d1, cyclic, d1[:, 0])


def kochanek_bartels(
    points: ArrayLike,
    tension: ArrayLike = 0.0,
    continuity: ArrayLike = 0.0,
    bias: ArrayLike = 0.0,
    cyclic: bool = False,
) -> BezierPath:
    """Kochanek-Bartels (TCB) spline, uniform parameter; (0, 0, 0) is Catmull-Rom.

    Parameters
    ----------
    points : array_like, shape (n, 3)
    tension, continuity, bias : float or array_like, shape (n,)
        Per point or for all, each in [-:data:`TCB_LIMIT`, :data:`TCB_LIMIT`]
        (usually [-1, 1]): tension 1 stops at the point, -1 loosens; continuity
        breaks the tangent (a corner at -1/1); bias leans the curve to one side.
    cyclic : bool
    """
    cyclic = flag(cyclic, "cyclic")
    p = _points(points)
    n = len(p)
    params = []
    for name, value in (("tension", tension), ("continuity", continuity), ("bias", bias)):
        v = float_array(value, name, InvalidParameterError)
        if v.ndim == 0:
            v = np.full(n, float(v))
        if v.shape != (n,) or not all_finite(v):
            raise InvalidParameterError(f"`{name}` must be a number or one number per point ({n}).", name)
        if np.abs(v).max() > TCB_LIMIT:
            raise InvalidParameterError(
                f"`{name}` must be between -{TCB_LIMIT:g} and {TCB_LIMIT:g} (usually -1 to 1), got "
                f"{float(v[np.argmax(np.abs(v))]):g}.",
                name,
            )
        params.append(v)
    t, c, b = params
    q = np.concatenate([p[-1:], p, p[:1]]) if cyclic else _neighbours(p, False, "extrapolate")
    before, after = q[1:-1] - q[:-2], q[2:] - q[1:-1]  # P[i] - P[i-1], P[i+1] - P[i]
    k = (1 - t)[:, None] / 2
    outgoing = k * ((1 + c) * (1 + b))[:, None] * before + k * ((1 - c) * (1 - b))[:, None] * after
    incoming = k * ((1 - c) * (1 + b))[:, None] * before + k * ((1 + c) * (1 - b))[:, None] * after
    count = n if cyclic else n - 1
    i = np.arange(count)
    j = (i + 1) % n
    return _hermite_to_bezier(p[i], p[j], outgoing[i], incoming[j], cyclic)


def hermite(points: ArrayLike, tangents: ArrayLike, cyclic: bool = False) -> BezierPath:
    """Cubic Hermite spline with the given tangents (per unit of segment parameter).

    Parameters
    ----------
    points, tangents : array_like, shape (n, 3)
        Tangents no larger than :data:`~..checks.MAX_COORDINATE`.
    cyclic : bool
    """
    cyclic = flag(cyclic, "cyclic")
    p = _points(points)
    m = float_array(tangents, "tangents", InvalidParameterError)
    if m.shape != p.shape or not all_finite(m) or np.abs(m).max() > MAX_COORDINATE:
        raise InvalidParameterError(
            f"`tangents` must be finite, at most {MAX_COORDINATE:g} in size, with the shape of `points` {p.shape}; "
            f"got shape {m.shape}.",
            "tangents",
        )
    count = len(p) if cyclic else len(p) - 1
    i = np.arange(count)
    j = (i + 1) % len(p)
    return _hermite_to_bezier(p[i], p[j], m[i], m[j], cyclic)


def natural_cubic(points: ArrayLike, parameterisation: str = "chordal", cyclic: bool = False) -> BezierPath:
    """The C2 cubic spline through the points, natural (zero curvature) at open ends.

    Parameters
    ----------
    points : array_like, shape (n, 3)
    parameterisation : {"uniform", "centripetal", "chordal"}
        Knot spacing; chordal makes the parameter follow the distance between points.
    cyclic : bool
        A periodic spline through the points (C2 at the closing joint too).

    Notes
    -----
    Solves for the tangents ``D`` with respect to the knot parameter:
    ``h[i] D[i-1] + 2 (h[i-1] + h[i]) D[i] + h[i-1] D[i+1] = 3 (h[i] dP[i-1] / h[i-1] + h[i-1] dP[i] / h[i])``,
    a tridiagonal (cyclic: periodic tridiagonal) system solved in O(n).
    """
    alpha = _parameterisation(parameterisation)
    cyclic = flag(cyclic, "cyclic")
    p, _ = _distinct(_points(points), cyclic)
    q = np.concatenate([p, p[:1]]) if cyclic else p
    h = _knot_steps(q, alpha)
    dp = np.diff(q, axis=0)
    n = len(p)
    if cyclic:
        if n < 3:
            raise PathError("A cyclic spline needs at least 3 distinct points.", "points")
        hp = np.roll(h, 1)  # h[i-1]
        dpp = np.roll(dp, 1, axis=0)
        diag = 2 * (hp + h)
        rhs = 3 * (h[:, None] * dpp / hp[:, None] + hp[:, None] * dp / h[:, None])
        lower, upper = h.copy(), hp.copy()  # coefficients of D[i-1] and D[i+1]
        # Periodic system by Sherman-Morrison: A = T + u v^T with the corner terms.
        gamma = -diag[0]
        diag_mod = diag.copy()
        diag_mod[0] -= gamma
        diag_mod[-1] -= lower[0] * upper[-1] / gamma
        uvec = np.zeros(n)
        uvec[0], uvec[-1] = gamma, upper[-1]
        y = solve_tridiagonal(lower, diag_mod, upper, rhs)
        z = solve_tridiagonal(lower, diag_mod, upper, uvec[:, None])[:, 0]
        vz = z[0] + lower[0] / gamma * z[-1]
        vy = y[0] + lower[0] / gamma * y[-1]
        d = y - np.outer(z, vy / (1.0 + vz))
        i = np.arange(n)
        j = (i + 1) % n
        return _hermite_to_bezier(p[i], p[j], d[i] * h[:, None], d[j] * h[:, None], True, h)
    if n == 2:
        return linear(p)
    diag = np.empty(n)
    lower = np.zeros(n)
    upper = np.zeros(n)
    rhs = np.empty((n, 3))
    diag[0], upper[0], rhs[0] = 2.0, 1.0, 3 * dp[0] / h[0]
    diag[-1], lower[-1], rhs[-1] = 2.0, 1.0, 3 * dp[-1] / h[-1]
    diag[1:-1] = 2 * (h[:-1] + h[1:])
    lower[1:-1] = h[1:]
    upper[1:-1] = h[:-1]
    rhs[1:-1] = 3 * (h[1:, None] * dp[:-1] / h[:-1, None] + h[:-1, None] * dp[1:] / h[1:, None])
    d = solve_tridiagonal(lower, diag, upper, rhs)
    return _hermite_to_bezier(p[:-1], p[1:], d[:-1] * h[:, None], d[1:] * h[:, None], False, h)


def uniform_knots(n_control: int, degree: int, clamped: bool = True) -> NDArray[np.float64]:
    """Uniform knots for a B-spline; clamped (open uniform) ones end at the end points.

    Parameters
    ----------
    n_control : int
        Number of control points, at least ``degree + 1`` (a B-spline of degree ``d``
        needs ``d + 1`` control points).
    degree : int
        At least 1.
    clamped : bool
        Open uniform (``degree + 1`` equal knots at each end) or uniform.

    Returns
    -------
    ndarray, shape (n_control + degree + 1,)
        Non-decreasing.

    Raises
    ------
    InvalidParameterError
        ``degree`` not a whole number >= 1, ``n_control`` not one >= ``degree + 1``,
        ``clamped`` not a bool.
    """
    d = whole_number(degree, "degree", 1)
    try:
        n = whole_number(n_control, "n_control", d + 1)
    except InvalidParameterError:
        raise InvalidParameterError(
            f"`n_control` must be a whole number at least degree + 1 = {d + 1} (a B-spline of degree {d} needs "
            f"{d + 1} control points), got {n_control!r}.",
            "n_control",
        ) from None
    if not isinstance(clamped, (bool, np.bool_)):
        raise InvalidParameterError(f"`clamped` must be True or False, got {clamped!r}.", "clamped")
    if clamped:
        inner = np.arange(1, n - d, dtype=np.float64)
        return np.concatenate([np.zeros(d + 1), inner, np.full(d + 1, float(n - d))])
    return np.arange(n + d + 1, dtype=np.float64)


def bspline(
    points: ArrayLike,
    degree: int = 3,
    knots: ArrayLike | str = "clamped",
    cyclic: bool = False,
) -> BSplinePath:
    """B-spline with the points as control points (approximating: it passes near them).

    Parameters
    ----------
    points : array_like, shape (n, 3)
        Control points, at least ``degree + 1`` (open) or 2 (cyclic).
    degree : int
    knots : {"clamped", "uniform"} or array_like
        ``clamped`` (open uniform: starts and ends on the end points), ``uniform``, or
        an explicit non-decreasing knot vector (a non-uniform B-spline) of length
        ``n + degree + 1`` (cyclic: ``n + 2 degree + 1``).
    """
    d = whole_number(degree, "degree", 1)
    cyclic = flag(cyclic, "cyclic")
    p = _points(points, 2 if cyclic else d + 1)
    if isinstance(knots, str):
        if knots not in ("clamped", "uniform"):
            raise InvalidParameterError(f"`knots` must be 'clamped', 'uniform' or a knot vector, got {knots!r}.", "knots")
        n_used = len(p) + (d if cyclic else 0)
        t = uniform_knots(n_used, d, clamped=(knots == "clamped" and not cyclic))
    else:
        t = float_array(knots, "knots")
    return BSplinePath(p, t, d, cyclic=cyclic)


def parabolic(points: ArrayLike, cyclic: bool = False) -> BezierPath:
    """Piecewise parabolic blending (Overhauser), chord-length parabolas.

    On the segment from ``P[i]`` to ``P[i+1]`` the parabola through ``P[i-1], P[i],
    P[i+1]`` and the one through ``P[i], P[i+1], P[i+2]`` are blended linearly; each
    parabola is parameterised by the chord lengths of its three points.  The end
    segments of an open curve use their single parabola.  The result is a C1 cubic
    through every point; with equal chords it is the uniform Catmull-Rom spline.

    Parameters
    ----------
    points : array_like, shape (n, 3)
        At least 2 distinct (3 when cyclic).
    cyclic : bool
    """
    cyclic = flag(cyclic, "cyclic")
    p, _ = _distinct(_points(points), cyclic)
    n = len(p)
    if n == 2:
        return linear(p, cyclic)
    q = np.concatenate([p, p[:1]]) if cyclic else p
    chord = np.linalg.norm(np.diff(q, axis=0), axis=1)

    def parabola_tangent(a: NDArray[np.float64], b: NDArray[np.float64], c: NDArray[np.float64], ha: NDArray[np.float64], hb: NDArray[np.float64]) -> NDArray[np.float64]:
        """Derivative at ``b`` (parameter 0) of the parabola through a, b, c at -ha, 0, hb."""
        return ((b - a) * hb[:, None] / ha[:, None] + (c - b) * ha[:, None] / hb[:, None]) / (ha + hb)[:, None]

    count = n if cyclic else n - 1
    i = np.arange(count)
    j = (i + 1) % n
    h = chord[i]
    # Tangent of the blend at each end of a segment: blending two parabolas linearly
    # gives a cubic whose end tangents are those parabolas' tangents (per unit length).
    if cyclic:
        prev = (i - 1) % n
        nxt = (i + 2) % n
        t0 = parabola_tangent(p[prev], p[i], p[j], chord[prev], h)
        t1 = parabola_tangent(p[i], p[j], p[nxt], h, chord[j % len(chord)])
    else:
        t0 = np.empty((count, 3))
        t1 = np.empty((count, 3))
        inner = i >= 1
        t0[inner] = parabola_tangent(p[i[inner] - 1], p[i[inner]], p[j[inner]], chord[i[inner] - 1], h[inner])
        last = j <= n - 2
        t1[last] = parabola_tangent(p[i[last]], p[j[last]], p[j[last] + 1], h[last], chord[j[last]])
        # End segments: the one parabola through their three points, at its ends.
        a, b, c = p[0], p[1], p[2]
        t0[0] = _parabola_end_tangent(a, b, c, chord[0], chord[1], at_start=True)
        a, b, c = p[-3], p[-2], p[-1]
        t1[-1] = _parabola_end_tangent(a, b, c, chord[-2], chord[-1], at_start=False)
    return _hermite_to_bezier(p[i], p[j], t0 * h[:, None], t1 * h[:, None], cyclic, h)


def _parabola_end_tangent(a: NDArray[np.float64], b: NDArray[np.float64], c: NDArray[np.float64], hab: float, hbc: float, at_start: bool) -> NDArray[np.float64]:
    """Tangent (per unit length) of the parabola through a, b, c (at 0, hab, hab + hbc)
    at ``a`` or at ``c``."""
    s1, s2 = hab, hab + hbc
    # q(s) = a + beta s + gamma s^2 with q(s1) = b, q(s2) = c.
    m = np.array([[s1, s1 * s1], [s2, s2 * s2]])
    beta, gamma = np.linalg.solve(m, np.stack([b - a, c - a]))
    return beta if at_start else beta + 2 * gamma * s2


class LagrangePath(Path):
    """The single polynomial through all points, evaluated in barycentric form.

    The barycentric formula is numerically stable where a power or Bernstein
    expansion of a high-degree polynomial is not; derivatives come from the
    differentiation matrix at the nodes, interpolated the same way.  Piece ``i`` spans
    the knot interval ``[tau[i], tau[i+1]]``.

    Parameters
    ----------
    points : array_like, shape (n, 3)
        2 to :data:`LAGRANGE_MAX_POINTS` points.
    tau : array_like, shape (n,)
        Increasing finite knots (the parameter at each point).

    Raises
    ------
    PathError
        ``points`` not finite numbers of shape (n, 3), too few or too many.
    InvalidParameterError
        ``tau`` not increasing finite numbers, one per point, or so unevenly spaced
        that the interpolation weights overflow.
    """

    def __init__(self, points: ArrayLike, tau: ArrayLike) -> None:
        p = _points(points)
        if len(p) > LAGRANGE_MAX_POINTS:
            raise PathError(
                f"`points` has {len(p)} points; Lagrange interpolation takes at most {LAGRANGE_MAX_POINTS}.", "points"
            )
        t = real_array(tau, "tau")
        if t.shape != (len(p),) or not (np.diff(t) > 0).all():
            raise InvalidParameterError(
                f"`tau` must be {len(p)} increasing numbers, one per point, got "
                + (f"shape {t.shape}." if t.shape != (len(p),) else
                   f"{t[1:][~(np.diff(t) > 0)][0]:g}{index_text(~(np.diff(t) > 0))} after a larger or equal value."),
                "tau",
            )
        span = t[-1] - t[0]
        x = (t - t[0]) / span  # nodes in [0, 1]: weights neither overflow nor underflow
        diff = x[:, None] - x[None, :]
        np.fill_diagonal(diff, 1.0)
        with np.errstate(all="ignore"):  # judged below
            w = 1.0 / diff.prod(axis=1)
            w /= np.abs(w).max()
            d = (w[None, :] / w[:, None]) / diff
        np.fill_diagonal(d, 0.0)
        if not (all_finite(w) and all_finite(d) and np.isfinite(span)):
            raise InvalidParameterError(
                "`tau` is too unevenly spaced: the barycentric weights of its knots overflow.", "tau"
            )
        np.fill_diagonal(d, -d.sum(axis=1))
        self._x, self._w, self._d = x, w, d
        self._tau, self._span = t, span
        self._values = [p]  # values of the n-th derivative (per unit of tau) at the nodes
        self._widths = np.diff(t)

    @property
    def n_segments(self) -> int:
        return len(self._x) - 1

    @property
    def cyclic(self) -> bool:
        return False

    @property
    def knot_widths(self) -> NDArray[np.float64]:
        return self._widths

    def _node_values(self, n: int) -> NDArray[np.float64]:
        while len(self._values) <= n:
            with np.errstate(all="ignore"):  # judged below
                values = (self._d @ self._values[-1]) / self._span
            if not all_finite(values):
                raise InvalidParameterError(
                    f"The derivative of order {len(self._values)} of this Lagrange polynomial overflows; ask for a "
                    "lower `n`.",
                    "n",
                )
            self._values.append(values)
        return self._values[n]

    def _barycentric(self, xq: NDArray[np.float64], f: NDArray[np.float64]) -> NDArray[np.float64]:
        dx = xq[:, None] - self._x[None, :]
        # Nodes are in [0, 1]: closer than 1e-14 is the node itself (w / dx would
        # overflow for the subnormal distances just past it).
        exact = np.abs(dx) < 1e-14
        dx[exact] = 1.0
        k = self._w[None, :] / dx
        with np.errstate(divide="ignore", invalid="ignore"):  # rows at a node are replaced below
            out = (k @ f) / k.sum(axis=1)[:, None]
        hit = exact.any(axis=1)
        out[hit] = f[np.argmax(exact[hit], axis=1)]
        return out

    def evaluate(self, u: ArrayLike, n: int = 0) -> NDArray[np.float64]:
        n = derivative_order(n)
        seg, t = self.locate(u)
        shape = np.shape(seg)
        seg, t = seg.ravel(), t.ravel()
        if n >= len(self._x):
            return np.zeros(shape + (3,))
        tau = self._tau[seg] + t * self._widths[seg]
        out = self._barycentric((tau - self._tau[0]) / self._span, self._node_values(n))
        return (out * self._widths[seg, None] ** n).reshape(shape + (3,))

    def transformed(self, matrix: ArrayLike) -> LagrangePath:
        m = _affine(matrix)
        return LagrangePath(self._values[0] @ m[:3, :3].T + m[:3, 3], self._tau)


def lagrange(points: ArrayLike, parameterisation: str = "uniform") -> tuple[LagrangePath | PolynomialPath, list[Message]]:
    """The single polynomial of degree ``n - 1`` through all points (global control).

    Offered for comparison: past a few points it oscillates between them (Runge's
    phenomenon); a warning says so past :data:`LAGRANGE_WARN_POINTS` points.

    Returns
    -------
    path : LagrangePath or PolynomialPath
        One piece per interval between points, each a stretch of the one polynomial;
        through at most 4 points (a cubic or lower) the same pieces as a
        :class:`PolynomialPath`.
    messages : list of Message
    """
    alpha = _parameterisation(parameterisation)
    p, messages = _distinct(_points(points), False)
    n = len(p)
    if n > LAGRANGE_MAX_POINTS:
        raise InvalidParameterError(
            f"Lagrange interpolation through {n} points is numerically meaningless (limit {LAGRANGE_MAX_POINTS}); "
            "use natural-cubic or catmull-rom.",
            "points",
        )
    if n > LAGRANGE_WARN_POINTS:
        messages.append(Message.warning(
            f"Lagrange interpolation through {n} points oscillates between them; natural-cubic or catmull-rom "
            "follow the points more faithfully."
        ))
    tau = np.concatenate([[0.0], np.cumsum(_knot_steps(p, alpha))])
    exact = LagrangePath(p, tau)
    if n <= 4:
        # Cubic or lower: the pieces as polynomials (well conditioned at this degree),
        # so conversion to Bézier and the closed-form arc length stay exact.
        return _as_polynomial(exact, n - 1), messages
    return exact, messages


def _as_polynomial(path: Path, degree: int) -> PolynomialPath:
    """The pieces of a path known to be polynomials of ``degree``, in Bézier form,
    from ``degree + 1`` samples of each piece."""
    x = np.linspace(0.0, 1.0, degree + 1)
    bern = np.array([[comb(degree, j) * xi**j * (1 - xi) ** (degree - j) for j in range(degree + 1)] for xi in x])
    m = path.n_segments
    samples = path.evaluate_piece(np.repeat(np.arange(m), degree + 1), np.tile(x, m)).reshape(m, degree + 1, 3)
    control = np.linalg.solve(bern[None, :, :], samples)
    return PolynomialPath.from_bezier(control, knot_widths=path.knot_widths)


def through_points(points: ArrayLike, family: str = "catmull-rom", cyclic: bool = False, **params: object) -> tuple[Path, list[Message]]:
    """A path through (or, for ``bspline``, near) points, by family name.

    Parameters
    ----------
    points : array_like, shape (n, 3)
    family : str
        One of :data:`FAMILIES`.
    cyclic : bool
        Close the path (not for ``lagrange``).
    **params
        The family's own parameters (``parameterisation``, ``tension``, ``degree``...).

    Returns
    -------
    path : Path
    messages : list of Message
    """
    makers: dict[str, Callable[..., Path | tuple[Path, list[Message]]]] = {
        "linear": linear, "catmull-rom": catmull_rom, "kochanek-bartels": kochanek_bartels, "hermite": hermite,
        "natural-cubic": natural_cubic, "bspline": bspline, "parabolic": parabolic, "lagrange": lagrange,
    }
    if not isinstance(family, str) or family not in makers:
        raise InvalidParameterError(f"Unknown family {family!r}; choose one of: {', '.join(FAMILY_NAMES)}.", "family")
    cyclic = flag(cyclic, "cyclic")
    maker = makers[family]
    try:  # the family's own parameters, by name (a name it does not take is refused here)
        inspect.signature(maker).bind(points, **params, **({"cyclic": cyclic} if family != "lagrange" else {}))
    except TypeError as exc:
        raise InvalidParameterError(f"Family {family!r}: {exc} (`family`).", "family") from None
    if family == "lagrange":
        if cyclic:
            raise InvalidParameterError("Lagrange interpolation cannot make a closed path (`cyclic`).", "cyclic")
        return lagrange(points, **params)  # type: ignore[arg-type]
    messages: list[Message] = []
    if cyclic and not (family == "bspline" and not isinstance(params.get("knots", "clamped"), str)):
        points, params, messages = _without_closing_repeats(_points(points), params)
    path = maker(points, cyclic=cyclic, **params)
    assert isinstance(path, Path)
    return path, messages


#: Family parameters given per point, trimmed with the points they belong to.
_PER_POINT = ("tension", "continuity", "bias", "tangents")


def _without_closing_repeats(
    p: NDArray[np.float64], params: dict[str, Any]
) -> tuple[NDArray[np.float64], dict[str, Any], list[Message]]:
    """A closed path listed with its first point again at the end (once or more) is
    the same loop: the repeats would add a zero-length closing piece, or for the
    uniform families a kink and an extra loop."""
    n = len(p)
    keep = n
    while keep > 1 and np.all(p[keep - 1] == p[0]):
        keep -= 1
    if keep == n:
        return p, params, []
    trimmed = dict(params)
    for key in _PER_POINT:
        value = params.get(key)
        if value is not None and np.ndim(value) >= 1 and np.shape(value)[0] == n:
            trimmed[key] = np.asarray(value)[:keep]
    dropped = list(range(keep, n))
    return p[:keep], trimmed, [Message.info(
        f"Point(s) {dropped[:10]} dropped: a closed path's last point(s) equal to its first."
    )]


@dataclasses.dataclass(frozen=True)
class Family:
    """An interpolation family and its parameters: how points become a path.

    Attributes
    ----------
    name : str
        One of :data:`FAMILY_NAMES` (``"catmull-rom"``).
    parameters : tuple of (str, value)
        The family's own parameters (``(("parameterisation", "chordal"),)``), in the
        order the family declares them.
    """

    name: str = "catmull-rom"
    parameters: tuple[tuple[str, Any], ...] = ()

    def through(self, points: ArrayLike, cyclic: bool = False) -> tuple[Path, list[Message]]:
        """The path through (or near) ``points``, shape (n, 3); see :func:`through_points`."""
        return through_points(points, self.name, cyclic=cyclic, **dict(self.parameters))

    def to_text(self) -> str:
        """The text form ``NAME[:key=value,...]`` (:data:`FAMILIES` reads it back)."""
        return format_parameters(self.name, dict(self.parameters))


def _family(name: str, order: tuple[str, ...]) -> Callable[..., Family]:
    def build(**params: Any) -> Family:
        return Family(name, tuple((key, params[key]) for key in order if key in params))

    return build


def _hermite_from_text(**params: Any) -> Family:
    raise InvalidParameterError("The hermite family needs tangents; it is available from Python only.", "family")


_PARAMETERISATION = Parameter("parameterisation", str, "knot spacing: uniform, centripetal or chordal")
#: The families that text can name (the command line's ``--family``, shot files, the API).
FAMILIES: Registry[Family] = Registry("family")
for _name, _params, _what in (
    ("linear", (), "straight lines between the points"),
    ("catmull-rom", (_PARAMETERISATION, Parameter("ends", str, "end tangents: extrapolate")),
     "a smooth curve through the points, local control"),
    ("kochanek-bartels", (Parameter("tension", float), Parameter("continuity", float), Parameter("bias", float)),
     "Catmull-Rom with tension, continuity and bias"),
    ("natural-cubic", (_PARAMETERISATION,), "the C2 spline through the points (global control)"),
    ("bspline", (Parameter("degree", int), Parameter("knots", str, "clamped or uniform")),
     "a smooth curve near the points (they are its control points)"),
    ("parabolic", (), "blended parabolas through the points"),
    ("lagrange", (_PARAMETERISATION,), "one polynomial through all the points (oscillates past a few)"),
):
    FAMILIES.add(_name, _family(_name, tuple(p.name for p in _params)), _params, _what)
FAMILIES.add("hermite", _hermite_from_text, (), "Hermite with given tangents (Python only)")
