"""Obstacle shapes and their ground footprints, against closed forms and 3D distances."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial import ConvexHull

from pathglide.core.avoidance import Box, ObstacleError, Sphere
from pathglide.core.avoidance.shapes import convex_hull, polygon_distance


def test_sphere_footprint_is_the_exact_circle_of_the_grown_sphere():
    s = Sphere([1.0, 2.0, 0.6], 1.0)
    f = s.footprint(0.0, 0.5)
    assert np.allclose(f.vertices, [[1.0, 2.0]])
    assert f.rho == pytest.approx(np.sqrt(1.5**2 - 0.6**2), rel=1e-15)
    high = Sphere([0, 0, 0.6], 0.3)
    assert high.footprint(0.0, 0.29) is None  # the grown sphere stays above the plane
    assert high.footprint(0.0, 0.31).rho == pytest.approx(np.sqrt(0.61**2 - 0.6**2), rel=1e-12)
    assert Sphere([0, 0, 3.0], 1.0).footprint(0.0, 1.0) is None


def test_upright_box_footprint_is_its_rectangle_rounded_by_the_growth():
    b = Box.aligned([0, 0, -1], [4, 2, 3])
    f = b.footprint(0.0, 0.5)
    assert f.rho == 0.5
    assert sorted(map(tuple, f.vertices)) == [(0, 0), (0, 2), (4, 0), (4, 2)]
    # a corner circle's point is on the boundary, the middle of a side's offset too
    assert f.signed_distance(np.array([4 + 0.5 / np.sqrt(2), 2 + 0.5 / np.sqrt(2)])) == pytest.approx(0, abs=1e-15)
    assert f.signed_distance(np.array([2.0, -0.5])) == pytest.approx(0, abs=1e-15)


@pytest.mark.parametrize("seed", range(5))
def test_tilted_box_footprint_contains_the_exact_cross_section(seed):
    rng = np.random.default_rng(seed)
    q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    b = Box(rng.normal(size=3) * 0.5, q, rng.uniform(0.3, 2, 3))
    g = 0.4
    f = b.footprint(0.0, g)
    pts = rng.uniform(-4, 4, (20000, 2))
    inside_3d = b.distance(np.c_[pts, np.zeros(len(pts))]) < g
    if f is None:
        assert not inside_3d.any()
        return
    assert (f.signed_distance(pts[inside_3d]) <= 1e-12).all()


def test_box_distance_against_a_closed_form():
    b = Box.aligned([0, 0, 0], [1, 1, 1])
    assert b.distance(np.array([2.0, 2.0, 0.5])) == pytest.approx(np.sqrt(2))
    assert b.distance(np.array([0.5, 0.5, 0.5])) == 0


def test_convex_hull_and_polygon_distance():
    pts = np.array([[0, 0], [2, 0], [1, 1], [2, 2], [0, 2], [1, 0]], float)
    h = convex_hull(pts)
    assert len(h) == 4
    area = 0.5 * np.sum(h[:, 0] * np.roll(h[:, 1], -1) - np.roll(h[:, 0], -1) * h[:, 1])
    assert area == pytest.approx(4.0)  # counter-clockwise
    assert sorted(map(tuple, h)) == sorted(map(tuple, pts[ConvexHull(pts).vertices]))
    assert polygon_distance(np.array([3.0, 3.0]), h) == pytest.approx(np.sqrt(2))
    assert polygon_distance(np.array([1.0, 1.5]), h) == 0


@pytest.mark.parametrize(
    ("make", "match"),
    [
        (lambda: Sphere([0, 0, 0], -1), "`radius` of a sphere must be >= 0"),
        (lambda: Sphere([0, 0], 1), r"`centre` must have shape \(3,\)"),
        (lambda: Box([0, 0, 0], np.zeros((3, 3)), [1, 1, 1]), "`axes` of a box are degenerate"),
        (lambda: Box([0, 0, 0], np.eye(3), [1, -1, 1]), "`half_sizes` of a box must be >= 0"),
        (lambda: Sphere([0, np.nan, 0], 1), "centre"),
    ],
)
def test_bad_shapes_are_refused_by_name(make, match):
    with pytest.raises(ObstacleError, match=match):
        make()
