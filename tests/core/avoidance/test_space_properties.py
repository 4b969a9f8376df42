"""Properties of routes in 3D on random fields (hypothesis): the clearance holds along
the whole curve (the certificate, and dense samples from the obstacles' own distances),
start and goal are joined with no corner, the same input gives the same route, and an
obstacle away from the route changes nothing."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from strategies import examples

from pathglide.core.avoidance import Box, InsideObstacleError, NoRouteError, Sphere, plan_space


@st.composite
def fields(draw):
    """A start, a goal and up to 10 spheres and boxes (turned at random) between them."""
    n = draw(st.integers(0, 10))
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    obs: list = []
    for _ in range(n):
        c = np.array([rng.uniform(2, 12), 0, 0]) + rng.normal(size=3) * 1.5
        if rng.random() < 0.4:
            q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
            obs.append(Box(c, q, rng.uniform(0.0, 1.5, 3)))
        else:
            obs.append(Sphere(c, rng.uniform(0.0, 2.0)))
    start, goal = rng.normal(size=3) * 0.5, np.array([14.0, 0, 0]) + rng.normal(size=3) * 0.5
    clearance = draw(st.sampled_from([0.0, 0.1, 0.4]))
    radius = draw(st.sampled_from([0.0, 0.2]))
    return start, goal, obs, clearance, radius


def plan(field):
    start, goal, obs, clearance, radius = field
    try:
        return plan_space(start, goal, obs, clearance=clearance, radius=radius)
    except (InsideObstacleError, NoRouteError):
        return None


def dense_min(route, obs, radius, n=300):
    u = np.linspace(0, route.path.n_segments, route.path.n_segments * n + 1)
    p = route.path.evaluate(u)
    return min((float((o.distance(p) - radius).min()) for o in obs), default=math.inf)


@settings(max_examples=examples(40))
@given(fields())
def test_clearance_holds_along_the_whole_curve(field):
    route = plan(field)
    if route is None:
        return
    start, goal, obs, clearance, radius = field
    assert route.margin >= 0
    assert dense_min(route, obs, radius) >= clearance - 1e-9
    c = route.path.control
    assert np.allclose(c[0, 0], start) and np.allclose(c[-1, 3], goal)
    assert route.path.gaps().max(initial=0) < 1e-12
    out, inc = c[1:, 1] - c[1:, 0], c[:-1, 3] - c[:-1, 2]
    cos = np.einsum("ij,ij->i", out, inc) / np.linalg.norm(out, axis=1) / np.linalg.norm(inc, axis=1)
    assert cos.min(initial=1.0) > 1 - 1e-9
    assert route.length >= route.straight * (1 - 1e-12)


@settings(max_examples=examples(15))
@given(fields())
def test_same_input_same_route_and_far_obstacles_change_nothing(field):
    route = plan(field)
    if route is None:
        return
    start, goal, obs, clearance, radius = field
    again = plan_space(start, goal, list(obs), clearance=clearance, radius=radius)
    assert np.array_equal(again.path.control, route.path.control)
    far = [Sphere([7, 80, 0], 3.0), Box([7, -60, 40], np.eye(3), [2, 1, 1])]
    with_far = plan_space(start, goal, [*obs, *far], clearance=clearance, radius=radius)
    assert np.array_equal(with_far.path.control, route.path.control)
    assert with_far.margin == route.margin
