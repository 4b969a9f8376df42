"""The smallest enclosing sphere against closed forms and scipy, and the oriented box."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import minimize
from scipy.spatial import ConvexHull

from pathglide.core.avoidance import ObstacleError
from pathglide.core.avoidance.enclosing import enclosing_sphere, oriented_box


def _scipy_radius(points: np.ndarray) -> float:
    """The minimal radius by scipy: min over c of max |p - c| (on the hull's vertices),
    as a smooth problem min t s.t. t >= |p - c|^2, by SLSQP from the centroid."""
    hull = points[ConvexHull(points).vertices]
    x0 = np.append(hull.mean(axis=0), ((hull - hull.mean(axis=0)) ** 2).sum(axis=1).max())
    cons = {"type": "ineq", "fun": lambda x: x[3] - ((hull - x[:3]) ** 2).sum(axis=1)}
    res = minimize(lambda x: x[3], x0, constraints=[cons], method="SLSQP", options={"ftol": 1e-14, "maxiter": 500})
    return float(np.sqrt(((hull - res.x[:3]) ** 2).sum(axis=1).max()))


def test_cube_corners_closed_form():
    corners = np.array([[i, j, k] for i in (-1, 1) for j in (-1, 1) for k in (-1, 1)], float) * [1, 2, 3] + 5
    c, r = enclosing_sphere(corners)
    np.testing.assert_allclose(c, [5, 5, 5], atol=1e-12)
    assert r == pytest.approx(np.sqrt(14), rel=1e-12)


def test_two_points_and_one():
    c, r = enclosing_sphere([[0, 0, 0], [2, 0, 0]])
    np.testing.assert_allclose(c, [1, 0, 0])
    assert r == pytest.approx(1.0)
    assert enclosing_sphere([[1, 2, 3]])[1] == 0.0


@pytest.mark.parametrize("seed", range(8))
def test_random_clouds_against_scipy(seed):
    rng = np.random.default_rng(seed)
    pts = rng.normal(size=(2000, 3)) * rng.uniform(0.1, 5, 3) + rng.uniform(-50, 50, 3)
    c, r = enclosing_sphere(pts)
    assert (np.linalg.norm(pts - c, axis=1) <= r).all()
    assert r == pytest.approx(_scipy_radius(pts), rel=1e-6)


def test_cylinder_mesh_vertices():
    a = np.linspace(0, 2 * np.pi, 32, endpoint=False)
    ring = np.c_[np.cos(a), np.sin(a)]
    pts = np.vstack([np.c_[ring, np.full(32, -1.5)], np.c_[ring, np.full(32, 1.5)]])
    c, r = enclosing_sphere(pts)
    assert r == pytest.approx(np.hypot(1, 1.5), rel=1e-9)
    np.testing.assert_allclose(c, 0, atol=1e-9)


def test_bad_points():
    with pytest.raises(ObstacleError, match="at least one point"):
        enclosing_sphere(np.zeros((0, 3)))
    with pytest.raises(ObstacleError):
        enclosing_sphere([[0, 0, np.nan]])


def test_oriented_box_of_a_turned_box():
    t = 0.4
    frame = np.array([[np.cos(t), np.sin(t), 0], [-np.sin(t), np.cos(t), 0], [0, 0, 1]])
    signs = np.array([[i, j, k] for i in (-1, 1) for j in (-1, 1) for k in (-1, 1)], float)
    pts = (signs * [1, 2, 3]) @ frame + [4, 5, 6]
    centre, axes, half = oriented_box(pts, frame * [[2], [3], [4]])  # scaled rows: the axes are normalised
    np.testing.assert_allclose(centre, [4, 5, 6], atol=1e-12)
    np.testing.assert_allclose(axes, frame, atol=1e-12)
    np.testing.assert_allclose(half, [1, 2, 3], atol=1e-12)
