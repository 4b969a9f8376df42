"""Vectorised distances to an exact Bézier chain, for benchmarks (independent of Pathglide).

Points are evaluated by de Casteljau (Pathglide uses the power basis), nearest points
are found with a k-d tree on a dense sample and refined by Newton's method on
``(P(u) - x) . P'(u) = 0``, and arc lengths come from ``scipy.integrate.quad``.
"""

from __future__ import annotations

import numpy as np
from scipy import integrate
from scipy.spatial import cKDTree


def _casteljau(ctrl: np.ndarray, t: np.ndarray) -> np.ndarray:
    """ctrl (n, k, 3), t (n,) -> points (n, 3) of each segment's curve at its t."""
    pts = ctrl.copy()
    tt = t[:, None, None]
    while pts.shape[1] > 1:
        pts = (1 - tt) * pts[:, :-1] + tt * pts[:, 1:]
    return pts[:, 0]


class ExactCurve:
    """A chain of cubic Bézier segments, shape (m, 4, 3), measured independently."""

    def __init__(self, segments: np.ndarray, samples_per_segment: int = 4000) -> None:
        self.seg = np.asarray(segments, dtype=float)
        self.m = len(self.seg)
        self.d1 = 3 * (self.seg[:, 1:] - self.seg[:, :-1])
        self.d2 = 2 * (self.d1[:, 1:] - self.d1[:, :-1])
        self.grid = np.linspace(0, self.m, self.m * samples_per_segment + 1)
        self.tree = cKDTree(self.point(self.grid))
        self.knots = np.linspace(0, self.m, self.m * 16 + 1)
        pieces = [self._quad(a, b) for a, b in zip(self.knots[:-1], self.knots[1:])]
        self.cumulative = np.concatenate([[0.0], np.cumsum(pieces)])
        self.length = float(self.cumulative[-1])

    def _split(self, u: np.ndarray):
        u = np.clip(np.asarray(u, float), 0, self.m)
        i = np.minimum(np.floor(u).astype(int), self.m - 1)
        return i, u - i

    def point(self, u):
        i, t = self._split(u)
        return _casteljau(self.seg[i], t)

    def deriv(self, u, order=1):
        i, t = self._split(u)
        return _casteljau((self.d1 if order == 1 else self.d2)[i], t)

    def _quad(self, a: float, b: float) -> float:
        i = min(int(np.floor(a + 1e-12)), self.m - 1)
        f = lambda u: float(np.linalg.norm(_casteljau(self.d1[i : i + 1], np.array([u - i]))[0]))  # noqa: E731
        return integrate.quad(f, a, b, epsabs=1e-14, epsrel=1e-13, limit=200)[0]

    def project(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Nearest parameters and distances for points x (n, 3)."""
        x = np.asarray(x, float)
        _, k = self.tree.query(x)
        u = self.grid[k]
        lo, hi = self.grid[np.maximum(k - 1, 0)], self.grid[np.minimum(k + 1, len(self.grid) - 1)]
        for _ in range(30):
            p, d1, d2 = self.point(u), self.deriv(u), self.deriv(u, 2)
            r = p - x
            g = np.einsum("ij,ij->i", r, d1)
            dg = np.einsum("ij,ij->i", d1, d1) + np.einsum("ij,ij->i", r, d2)
            step = np.divide(g, dg, out=np.zeros_like(g), where=dg > 0)
            u = np.clip(u - step, lo, hi)
        return u, np.linalg.norm(self.point(u) - x, axis=1)

    def max_distance(self, x: np.ndarray) -> float:
        return float(self.project(x)[1].max())

    def arc_length_at(self, x: np.ndarray) -> np.ndarray:
        """Arc length from the start to the nearest point of each x."""
        u, _ = self.project(x)
        j = np.clip(np.searchsorted(self.knots, u, side="right") - 1, 0, len(self.knots) - 2)
        return np.array([self.cumulative[jj] + self._quad(self.knots[jj], uu) for jj, uu in zip(j, u)])
