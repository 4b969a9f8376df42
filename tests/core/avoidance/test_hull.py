"""The convex hull obstacle: its vertices against scipy's Qhull, its exact distance against
dense sampling of Qhull's facets, its footprint exact for upright prisms and
conservative for tilted hulls, and ground routes around it."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.spatial import ConvexHull

from pathglide.core.avoidance import Box, Hull, ObstacleError, plan_ground
from pathglide.core.avoidance.shapes import polygon_distance


def sampled_surface(points: np.ndarray, n: int = 40) -> tuple[np.ndarray, float]:
    """Points on the facets of Qhull's hull of ``points``: a barycentric grid of ``n`` steps
    on every triangle, and the grid's spacing bound (the longest edge / n)."""
    hull = ConvexHull(points)
    i, j = np.meshgrid(np.arange(n + 1), np.arange(n + 1), indexing="ij")
    keep = i + j <= n
    a, b = i[keep] / n, j[keep] / n
    tri = points[hull.simplices]  # (t, 3, 3)
    pts = tri[:, :1] + a[None, :, None] * (tri[:, 1:2] - tri[:, :1]) + b[None, :, None] * (tri[:, 2:3] - tri[:, :1])
    longest = float(np.linalg.norm(tri - np.roll(tri, 1, axis=1), axis=-1).max())
    return pts.reshape(-1, 3), longest / n


@pytest.mark.parametrize("seed", range(5))
def test_vertices_are_qhulls(seed):
    rng = np.random.default_rng(seed)
    p = rng.normal(size=(200 + 100 * seed, 3)) * [1, 2, 0.5]
    hull = Hull(p)
    ref = ConvexHull(p)
    assert sorted(map(tuple, hull.vertices)) == sorted(map(tuple, p[ref.vertices]))
    assert hull.solid
    # the triangles' volume (divergence theorem) is Qhull's
    a, b, c = (hull.vertices[hull.triangles[:, k]] for k in range(3))
    volume = float(np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6)
    assert volume == pytest.approx(ref.volume, rel=1e-12)


@pytest.mark.parametrize("seed", range(4))
def test_distance_is_exact_against_dense_sampling(seed):
    rng = np.random.default_rng(10 + seed)
    p = rng.normal(size=(60, 3))
    hull = Hull(p)
    ref = ConvexHull(p)
    q = rng.normal(size=(300, 3)) * 2.5
    d = hull.distance(q)
    inside = (q @ ref.equations[:, :3].T + ref.equations[:, 3] <= 0).all(axis=1)
    assert ((d == 0) == inside).all()
    surface, h = sampled_surface(p)
    out = ~inside
    sampled = np.linalg.norm(q[out, None] - surface[None], axis=-1).min(axis=1)
    assert (d[out] <= sampled + 1e-12).all()  # never above a point of the hull
    assert (sampled - d[out] <= h).all()  # and within the grid's spacing of the samples
    assert d.shape == (300,) and hull.distance(q.reshape(10, 30, 3)).shape == (10, 30)


def test_cube_distances_in_closed_form():
    c = np.array([[i, j, k] for i in (0, 1) for j in (0, 1) for k in (0, 1)], float)
    hull = Hull(c, name="cube")
    q = np.array([[2, 0.5, 0.5], [2, 2, 2], [0.5, 0.5, 0.5], [0.5, -3, 1.5]])
    np.testing.assert_allclose(hull.distance(q), [1, math.sqrt(3), 0, math.hypot(3, 0.5)], atol=1e-15)
    box = Box.aligned([0, 0, 0], [1, 1, 1])
    q = np.random.default_rng(0).normal(size=(500, 3)) * 3
    np.testing.assert_allclose(hull.distance(q), box.distance(q), atol=1e-12)


def _hexagonal_prism(turn: float, tilt: float = 0.0) -> np.ndarray:
    a = np.linspace(0, 2 * math.pi, 6, endpoint=False) + turn
    ring = np.c_[1.5 * np.cos(a), np.sin(a)]
    pts = np.concatenate([np.c_[ring, np.zeros(6)], np.c_[ring, np.full(6, 4.0)]])
    c, s = math.cos(tilt), math.sin(tilt)
    rot = np.array([[1, 0, 0], [0, c, -s], [0, s, c]])
    return pts @ rot.T + [3, 2, 0]


def test_footprint_of_an_upright_prism_is_exact():
    pts = _hexagonal_prism(0.3)
    hull = Hull(pts)
    f = hull.footprint(1.0, 0.4)
    assert f is not None and f.rho == 0.4
    ring = pts[:6, :2]
    assert sorted(map(tuple, np.round(f.vertices, 12))) == sorted(map(tuple, np.round(ring, 12)))
    # the cross-section of the grown prism with z = 1 is the hexagon rounded by 0.4: on a grid
    # of plane points, inside the footprint exactly where the hull's exact distance is <= 0.4
    g = np.stack(np.meshgrid(np.linspace(0, 6, 121), np.linspace(-1, 5, 121)), -1).reshape(-1, 2)
    d3 = hull.distance(np.c_[g, np.ones(len(g))])
    sd = polygon_distance(g, f.vertices) - f.rho
    np.testing.assert_allclose(np.maximum(sd, 0), np.maximum(d3 - 0.4, 0), atol=1e-12)
    assert hull.footprint(6.0, 0.4) is None  # the plane above the grown prism


def test_footprint_of_a_tilted_hull_contains_the_cross_section():
    hull = Hull(_hexagonal_prism(0.2, tilt=0.5))
    g = np.stack(np.meshgrid(np.linspace(-1, 7, 161), np.linspace(-4, 6, 161)), -1).reshape(-1, 2)
    d3 = hull.distance(np.c_[g, np.full(len(g), 1.5)])
    f = hull.footprint(1.5, 0.3)
    assert f is not None
    near = d3 <= 0.3
    assert near.any()
    assert (f.signed_distance(g[near]) <= 1e-12).all()


def test_flat_and_degenerate_point_sets():
    square = np.array([[0, 0, 1], [2, 0, 1], [2, 2, 1], [0, 2, 1], [1, 1, 1]], float)
    hull = Hull(square)
    assert not hull.solid and len(hull.vertices) == 4
    np.testing.assert_allclose(hull.distance(np.array([[1, 1, 3], [3, 1, 1], [1, 1, 1]])), [2, 1, 0], atol=1e-15)
    seg = Hull(np.array([[0, 0, 0], [1, 0, 0], [3, 0, 0]], float))
    np.testing.assert_allclose(seg.distance(np.array([[1, 2, 0], [5, 0, 0]])), [2, 2], atol=1e-15)
    one = Hull(np.array([[1.0, 2.0, 3.0]] * 3))
    assert one.distance(np.array([1.0, 2.0, 5.0])) == pytest.approx(2.0)


def test_no_points_is_an_obstacle_error():
    with pytest.raises(ObstacleError, match="`points` of a hull must have shape"):
        Hull(np.zeros((0, 3)))


def test_ground_route_around_a_box_shaped_hull_is_the_boxs():
    box = Box([5, 0.3, 1], np.array([[math.cos(0.4), math.sin(0.4), 0], [-math.sin(0.4), math.cos(0.4), 0],
                                      [0, 0, 1]]), [1.5, 0.8, 2])
    hull = Hull(box.corners(), name="crate")
    a = plan_ground([0, 0, 0], [10, 0, 0], [box], clearance=0.3)
    b = plan_ground([0, 0, 0], [10, 0, 0], [hull], clearance=0.3)
    assert b.length == pytest.approx(a.length, rel=1e-12)
    assert b.certificate.margin >= 0 and b.min_clearance >= 0.3 - 1e-9
