"""Independent reference implementations for tests (never the code under test).

Bézier curves are evaluated by de Casteljau's algorithm (the product uses the power
basis), arc length by ``scipy.integrate.quad`` (the product uses Gauss–Legendre
tables), closest points by bounded scalar minimisation.  Slow and straightforward on
purpose.
"""

from __future__ import annotations

import numpy as np
from scipy import integrate, optimize

#: The S-curve of the arc-length issue: points, then right handle, next left handle.
S_CURVE_POINTS = np.array([(0, 0, 0), (4, 4, 1), (0, 8, 2), (-4, 12, 0)], dtype=float)
S_CURVE_LEFT = np.array([(0, 0, 0), (3.6, 2, 1), (2, 8, 2), (-4, 11.5, 0)], dtype=float)
S_CURVE_RIGHT = np.array([(3, 0, 0), (4.2, 5, 1), (-0.3, 8, 2), (0, 0, 0)], dtype=float)
#: Its length, as given in the issue (computed independently of Pathglide).
S_CURVE_LENGTH = 18.6124822632160


def s_curve_segments() -> np.ndarray:
    """Control points of the S-curve, shape (3, 4, 3)."""
    p, left, r = S_CURVE_POINTS, S_CURVE_LEFT, S_CURVE_RIGHT
    return np.array([[p[i], r[i], left[i + 1], p[i + 1]] for i in range(3)])


def de_casteljau(ctrl: np.ndarray, t: float) -> np.ndarray:
    """Point of one Bézier segment (any degree), ctrl shape (k, 3)."""
    pts = np.array(ctrl, dtype=float)
    while len(pts) > 1:
        pts = (1.0 - t) * pts[:-1] + t * pts[1:]
    return pts[0]


def derivative(ctrl: np.ndarray, t: float) -> np.ndarray:
    """First derivative of one segment via its hodograph."""
    ctrl = np.asarray(ctrl, dtype=float)
    deg = len(ctrl) - 1
    return de_casteljau(deg * (ctrl[1:] - ctrl[:-1]), t)


def point(segments: np.ndarray, u: float) -> np.ndarray:
    """Point at global parameter u in [0, m] of a chain of segments, shape (m, 4, 3)."""
    m = len(segments)
    i = min(int(np.floor(u)), m - 1)
    return de_casteljau(segments[i], u - i)


def speed(segments: np.ndarray, u: float) -> float:
    m = len(segments)
    i = min(int(np.floor(u)), m - 1)
    return float(np.linalg.norm(derivative(segments[i], u - i)))


def length(segments: np.ndarray, u0: float = 0.0, u1: float | None = None) -> float:
    """Arc length between two global parameters, by adaptive quadrature per segment."""
    m = len(segments)
    u1 = float(m) if u1 is None else u1
    total = 0.0
    for i in range(m):
        a, b = max(u0, i), min(u1, i + 1)
        if b <= a:
            continue
        kinks = [t for t in _stationary(segments[i]) if a - i < t < b - i]
        val, _ = integrate.quad(
            lambda t, seg=segments[i]: float(np.linalg.norm(derivative(seg, t))), a - i, b - i,
            epsabs=1e-14, epsrel=1e-13, limit=200, points=kinks or None,
        )
        total += val
    return total


def _stationary(ctrl: np.ndarray) -> list[float]:
    """Parameters in (0, 1) where the squared speed ``|P'|^2`` (a polynomial) has a
    turning point.  A cusp or a reversal along a line is a kink of the speed there,
    and a near-cusp a spike too narrow for quadrature to find unaided; both must be
    given to ``quad`` as break points."""
    ctrl = np.asarray(ctrl, dtype=float)
    deg = len(ctrl) - 1
    if deg < 2:
        return []
    power = 2 * (deg - 1)
    ts = np.linspace(0.0, 1.0, 2 * power + 1)
    sq = [float(np.dot(d, d)) for d in (derivative(ctrl, t) for t in ts)]
    poly = np.polynomial.Polynomial.fit(ts, sq, power, domain=[0.0, 1.0], window=[0.0, 1.0])
    roots = poly.deriv().roots()
    return sorted({float(r.real) for r in roots if abs(r.imag) < 1e-9 and 0.0 < r.real < 1.0})


def closest(segments: np.ndarray, x: np.ndarray, samples_per_segment: int = 400) -> tuple[float, float]:
    """Closest point of the curve to x: (global parameter, distance).

    A dense grid brackets the nearest point; the root of ``(P(u) - x) . P'(u)`` in the
    bracket (Brent) then pins it to rounding error.
    """
    m = len(segments)
    x = np.asarray(x, dtype=float)
    grid = np.linspace(0.0, m, m * samples_per_segment + 1)
    pts = np.array([point(segments, u) for u in grid])
    k = int(np.argmin(np.linalg.norm(pts - x, axis=1)))
    lo, hi = grid[max(k - 1, 0)], grid[min(k + 1, len(grid) - 1)]

    def g(u: float) -> float:
        i = min(int(np.floor(u)), m - 1)
        return float(np.dot(point(segments, u) - x, derivative(segments[i], u - i)))

    candidates = [lo, hi, grid[k]]
    for a, b in ((lo, grid[k]), (grid[k], hi)):
        if b > a and g(a) * g(b) < 0:
            candidates.append(optimize.brentq(g, a, b, xtol=1e-15, rtol=4 * np.finfo(float).eps))
    dists = [float(np.linalg.norm(point(segments, u) - x)) for u in candidates]
    best = int(np.argmin(dists))
    return float(candidates[best]), dists[best]


def u_at_length(segments: np.ndarray, s: float) -> float:
    """Parameter at arc length s from the start, by root finding on the quadrature."""
    total = length(segments)
    if s <= 0:
        return 0.0
    if s >= total:
        return float(len(segments))
    return float(optimize.brentq(lambda u: length(segments, 0.0, u) - s, 0.0, float(len(segments)), xtol=1e-14))


def distance_to_path(path, x: np.ndarray, samples: int = 100_000) -> np.ndarray:
    """Distance from each point x (n, 3) to a path object with ``evaluate(u, n)``.

    The nearest of a dense sample starts Newton's method on ``(P(u) - x) . P'(u) = 0``,
    kept between the neighbouring samples.  Used to compare a path with points from
    elsewhere (Blender's drawing, another curve).
    """
    from scipy.spatial import cKDTree

    grid = np.linspace(0, path.n_segments, samples + 1)
    _, k = cKDTree(path.evaluate(grid)).query(np.asarray(x, dtype=float))
    u = grid[k]
    lo, hi = grid[np.maximum(k - 1, 0)], grid[np.minimum(k + 1, len(grid) - 1)]
    for _ in range(10):
        r = path.evaluate(u) - x
        d1, d2 = path.evaluate(u, 1), path.evaluate(u, 2)
        g = np.einsum("ij,ij->i", r, d1)
        dg = np.einsum("ij,ij->i", d1, d1) + np.einsum("ij,ij->i", r, d2)
        u = np.clip(u - np.divide(g, dg, out=np.zeros_like(g), where=dg > 0), lo, hi)
    return np.linalg.norm(path.evaluate(u) - x, axis=1)


def dense_bezier(segments: np.ndarray, per_segment: int = 20000) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A cubic Bézier spline sampled densely by the Bernstein form.

    Parameters
    ----------
    segments : ndarray, shape (m, 4, 3)
        Control points of each segment (``scenes.stored_segments``).
    per_segment : int
        Samples per segment: the polyline's arc length is then good to about
        ``1/per_segment**2`` relative, and a nearest sample to ``L / (2 m per_segment)``.

    Returns
    -------
    points : ndarray, shape (N, 3)
    derivatives : ndarray, shape (N, 3)
        ``dB/du`` of each sample's segment.
    arc_length : ndarray, shape (N,)
        Along the polyline through the samples, from 0.
    """
    t = np.linspace(0.0, 1.0, per_segment + 1)[:-1, None]
    b = [(1 - t) ** 3, 3 * t * (1 - t) ** 2, 3 * t**2 * (1 - t), t**3]
    db = [-3 * (1 - t) ** 2, 3 * (1 - t) ** 2 - 6 * t * (1 - t), 6 * t * (1 - t) - 3 * t**2, 3 * t**2]
    last = segments[-1]
    pts = np.concatenate([sum(b[i] * seg[i] for i in range(4)) for seg in segments] + [last[3][None, :]])
    d = np.concatenate([sum(db[i] * seg[i] for i in range(4)) for seg in segments] + [3 * (last[3] - last[2])[None, :]])
    s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(pts, axis=0), axis=1))])
    return pts, d, s
