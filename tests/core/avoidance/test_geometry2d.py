"""The exact 2D distances against dense sampling (a brute-force reference)."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial import ConvexHull, Delaunay

from pathglide.core.avoidance import geometry2d as g2


def _sample_arc(c, r, t0, sweep, n=20001):
    t = t0 + np.linspace(0, sweep, n)
    return c + r * np.c_[np.cos(t), np.sin(t)]


def _sample_segment(a, b, n=20001):
    t = np.linspace(0, 1, n)[:, None]
    return a + t * (b - a)


@pytest.mark.parametrize("seed", range(20))
def test_arc_segment_distance_matches_sampling(seed):
    rng = np.random.default_rng(seed)
    c, r = rng.normal(size=2), rng.uniform(0.2, 2)
    t0, sweep = rng.uniform(-np.pi, np.pi), rng.uniform(0, 2 * np.pi)
    a, b = rng.normal(size=2) * 2, rng.normal(size=2) * 2
    d = float(g2.arc_segment(c, np.float64(r), np.float64(t0), np.float64(sweep), a, b))
    arc, seg = _sample_arc(c, r, t0, sweep, 2001), _sample_segment(a, b, 2001)
    brute = np.min(np.linalg.norm(arc[:, None] - seg[None], axis=-1))
    assert d == pytest.approx(brute, abs=5e-3 * (r + 1))
    assert d <= brute + 1e-12  # exact: never above a sampled value


@pytest.mark.parametrize("seed", range(20))
def test_segment_polygon_distance_matches_sampling(seed):
    rng = np.random.default_rng(seed)
    poly = rng.normal(size=(6, 2))
    hull = ConvexHull(poly)
    h = poly[hull.vertices]  # counter-clockwise in 2D
    p0, p1 = rng.normal(size=2) * 3, rng.normal(size=2) * 3
    d = float(g2.segment_polygon(p0, p1, h, np.int64(len(h))))
    seg = _sample_segment(p0, p1, 4001)
    if (Delaunay(h).find_simplex(seg) >= 0).any():
        brute = 0.0
    else:
        edges = np.concatenate([_sample_segment(h[i], h[(i + 1) % len(h)], 801) for i in range(len(h))])
        brute = float(np.min(np.linalg.norm(seg[:, None] - edges[None], axis=-1)))
    assert d == pytest.approx(brute, abs=1e-3)
    assert d <= brute + 1e-12
