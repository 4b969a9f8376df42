"""Properties of ground routes on random fields (hypothesis): the clearance holds along
the whole curve (dense samples and the certificate), start and goal are joined, the same
input gives the same route, an obstacle away from the route changes nothing, and the
length matches the independent disc reference."""

from __future__ import annotations

import math

import numpy as np
from disc_routes import shortest_route_among_discs
from hypothesis import given, settings
from hypothesis import strategies as st
from strategies import examples

from pathglide.core.avoidance import Box, InsideObstacleError, NoRouteError, Sphere, plan_ground
from pathglide.core.avoidance.ground import MARGIN


@st.composite
def fields(draw, boxes=True):
    """A start, a goal and up to 12 obstacles in a 20 x 20 field, with a clearance."""
    n = draw(st.integers(0, 12))
    seed = draw(st.integers(0, 2**32 - 1))
    rng = np.random.default_rng(seed)
    obs: list = []
    for _ in range(n):
        c = rng.uniform(0, 20, 2)
        if boxes and rng.random() < 0.4:
            q = rng.uniform(0, np.pi)
            axes = np.array([[np.cos(q), np.sin(q), 0], [-np.sin(q), np.cos(q), 0], [0, 0, 1]])
            obs.append(Box([*c, 0.0], axes, [*rng.uniform(0.2, 2, 2), 1.0]))
        else:
            obs.append(Sphere([*c, rng.uniform(-0.5, 0.5)], rng.uniform(0.3, 2.5)))
    start = [-2.0, float(rng.uniform(0, 20)), 0.0]
    goal = [22.0, float(rng.uniform(0, 20)), 0.0]
    clearance = draw(st.sampled_from([0.0, 0.1, 0.5]))
    radius = draw(st.sampled_from([0.0, 0.25]))
    return start, goal, obs, clearance, radius


def plan(field):
    start, goal, obs, clearance, radius = field
    try:
        return plan_ground(start, goal, obs, clearance=clearance, radius=radius)
    except (InsideObstacleError, NoRouteError):
        return None


def dense_min(route, obs, radius, n=300):
    u = np.linspace(0, route.path.n_segments, route.path.n_segments * n + 1)
    p = route.path.evaluate(u)
    return min((float((o.distance(p) - radius).min()) for o in obs), default=math.inf)


@settings(max_examples=examples(60))
@given(fields())
def test_clearance_holds_along_the_whole_curve(field):
    route = plan(field)
    if route is None:
        return
    _, _, obs, clearance, radius = field
    assert route.certificate.margin >= 0  # proven for every point of the curve
    assert dense_min(route, obs, radius) >= clearance - 1e-9  # and measured densely
    ctrl = route.path.control
    assert np.allclose(ctrl[0, 0], field[0]) and np.allclose(ctrl[-1, 3], field[1])
    assert route.path.gaps().max(initial=0) < 1e-9


@settings(max_examples=examples(30))
@given(fields())
def test_same_input_same_route(field):
    a, b = plan(field), plan(field)
    if a is None:
        assert b is None
        return
    assert np.array_equal(a.path.control, b.path.control)


@settings(max_examples=examples(30))
@given(fields())
def test_an_obstacle_far_from_the_route_changes_nothing(field):
    route = plan(field)
    if route is None:
        return
    start, goal, obs, clearance, radius = field
    far = Sphere([10.0, 200.0, 0.0], 5.0)  # far off the field, more than any detour
    again = plan_ground(start, goal, [*obs, far], clearance=clearance, radius=radius)
    assert np.array_equal(again.path.control, route.path.control)
    assert again.length == route.length


@settings(max_examples=examples(40))
@given(fields(boxes=False))
def test_length_matches_the_disc_reference(field):
    start, goal, obs, clearance, radius = field
    route = plan(field)
    discs = []
    for o in obs:
        big = o.radius + clearance + radius
        h = o.centre[2]
        if abs(h) < big:
            discs.append((o.centre[0], o.centre[1], math.sqrt(big * big - h * h)))
    if route is None:
        inside = any(math.hypot(p[0] - x, p[1] - y) < r for x, y, r in discs for p in (start, goal))
        assert inside or math.isinf(shortest_route_among_discs(tuple(start[:2]), tuple(goal[:2]), discs))
        return
    ref = shortest_route_among_discs(tuple(start[:2]), tuple(goal[:2]), discs)
    assert route.length >= ref * (1 - 1e-9)
    assert route.length <= ref * (1 + 2 * MARGIN)
