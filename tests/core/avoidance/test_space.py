"""Routes in 3D: the closed form for one sphere, the certificate, tangent continuity,
bad input."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pathglide.core.avoidance import Box, InsideObstacleError, NoRouteError, Sphere
from pathglide.core.avoidance.space import plan_space, point_triangle
from pathglide.core.errors import InvalidParameterError


def dense_min(route, obstacles, radius=0.0, n=400):
    u = np.linspace(0, route.path.n_segments, route.path.n_segments * n + 1)
    p = route.path.evaluate(u)
    return min(float((o.distance(p) - radius).min()) for o in obstacles)


def g1_cosines(path):
    c = path.control
    out, inc = c[1:, 1] - c[1:, 0], c[:-1, 3] - c[:-1, 2]
    return np.einsum("ij,ij->i", out, inc) / np.linalg.norm(out, axis=1) / np.linalg.norm(inc, axis=1)


@pytest.mark.parametrize("axis", [np.array([1.0, 0, 0]), np.array([0, 1.0, 1.0]) / math.sqrt(2)])
def test_one_sphere_within_one_percent_of_the_closed_form(axis):
    # the shortest route round a ball is the 2D one in a plane through the centre
    ob = [Sphere(5 * axis, 1.0)]
    route = plan_space([0, 0, 0], 10 * axis, ob, clearance=0.5)
    big, d = 1.5, 5.0
    exact = 2 * math.sqrt(d * d - big * big) + big * (math.pi - 2 * math.acos(big / d))
    assert exact <= route.length <= exact * 1.01
    assert route.margin >= 0
    assert dense_min(route, ob) >= 0.5
    assert g1_cosines(route.path).min(initial=1.0) > 1 - 1e-9


@pytest.mark.parametrize("seed", range(4))
def test_random_fields_keep_the_clearance_along_the_curve(seed):
    rng = np.random.default_rng(seed)
    obs = [Sphere(rng.uniform(0, 12, 3), rng.uniform(0.5, 1.5)) for _ in range(8)]
    obs.append(Box(rng.uniform(0, 12, 3), np.eye(3), [1.0, 0.5, 0.5]))
    try:
        route = plan_space([-2, -2, -2], [14, 14, 14], obs, clearance=0.2, radius=0.1)
    except InsideObstacleError:
        return
    assert route.margin >= 0
    assert dense_min(route, obs, radius=0.1) >= 0.2
    assert g1_cosines(route.path).min(initial=1.0) > 1 - 1e-9
    assert np.allclose(route.path.control[0, 0], [-2, -2, -2]) and np.allclose(route.path.control[-1, 3], 14)
    assert route.path.gaps().max(initial=0) < 1e-12
    assert "enclosing spheres" in route.notes[-1]
    again = plan_space([-2, -2, -2], [14, 14, 14], obs, clearance=0.2, radius=0.1)
    assert np.array_equal(again.path.control, route.path.control)


def test_point_triangle_distance_against_sampling():
    rng = np.random.default_rng(3)
    a, b, c = rng.normal(size=(3, 3))
    p = rng.normal(size=(50, 3)) * 2
    u, v = np.meshgrid(np.linspace(0, 1, 301), np.linspace(0, 1, 301))
    m = (u + v) <= 1
    tri = a + u[m, None] * (b - a) + v[m, None] * (c - a)
    brute = np.linalg.norm(p[:, None] - tri[None], axis=-1).min(axis=1)
    d = point_triangle(p, a, b, c)
    assert (d <= brute + 1e-12).all() and np.allclose(d, brute, atol=2e-2)


def test_bad_input():
    with pytest.raises(InsideObstacleError, match=r"`start` is inside obstacle 0 \('Rock'\)"):
        plan_space([0, 0, 0], [9, 0, 0], [Sphere([0, 0, 0.5], 1, name="Rock")])
    t = np.linspace(0, 2 * np.pi, 12, False)
    shell = [Sphere([20 + 3 * math.cos(a), 3 * math.sin(a), 0], 1.6) for a in t]
    shell += [Sphere([20, 0, z], 2.4) for z in (-2.5, 2.5)]
    with pytest.raises(NoRouteError, match="enclosed"):
        plan_space([0, 0, 0], [20, 0, 0], shell)
    opened = plan_space([0, 0, 0], [20, 0, 0], shell[:-1])  # without the top cap: in from above
    assert opened.margin >= 0 and dense_min(opened, shell[:-1]) >= 0
    with pytest.raises(InvalidParameterError, match="`clearance` must be >= 0"):
        plan_space([0, 0, 0], [9, 0, 0], [], clearance=-1)
    straight = plan_space([0, 0, 0], [3, 4, 0], [])
    assert straight.length == pytest.approx(5) and straight.notes == ("No obstacles: the route is straight.",)
