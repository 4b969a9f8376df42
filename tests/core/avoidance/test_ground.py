"""Routes on the ground: closed forms, the independent disc reference, the certificate,
tangent continuity and bad input."""

from __future__ import annotations

import math

import numpy as np
import pytest
from disc_routes import shortest_route_among_discs

from pathglide.core.avoidance import (
    Box,
    InsideObstacleError,
    NoRouteError,
    ObstacleError,
    Sphere,
    plan_ground,
)
from pathglide.core.avoidance.ground import MARGIN
from pathglide.core.errors import InvalidParameterError, PathglideError

#: The route is planned around footprints grown by MARGIN of their radius: its length
#: may exceed the exact shortest by that fraction (plus rounding).
REL = 2 * MARGIN


def dense_clearance(route, obstacles, radius=0.0, n=400):
    """Smallest clearance on ``n`` samples a Bézier segment, from the obstacles' own 3D
    distances (not the footprints the planner used)."""
    u = np.linspace(0, route.path.n_segments, route.path.n_segments * n + 1)
    pts = route.path.evaluate(u)
    return min(float((ob.distance(pts) - radius).min()) for ob in obstacles)


def test_one_disc_between_start_and_goal_closed_form():
    d, big = 5.0, 1.5  # sphere radius 1 grown by clearance 0.5
    route = plan_ground([0, 0, 0], [10, 0, 0], [Sphere([5, 0, 0], 1.0)], clearance=0.5)
    exact = 2 * math.sqrt(d * d - big * big) + big * (math.pi - 2 * math.acos(big / d))
    assert route.length == pytest.approx(exact, rel=REL)
    assert route.length >= exact * (1 - 1e-12)
    assert route.certificate.margin >= 0
    assert dense_clearance(route, [Sphere([5, 0, 0], 1.0)]) >= 0.5


def test_two_discs_symmetric_closed_form():
    # two equal discs side by side across the line: the route goes round both, along
    # their common outer tangent
    obs = [Sphere([4, 0.5, 0], 1.0), Sphere([6, 0.5, 0], 1.0)]
    route = plan_ground([0, 0, 0], [10, 0, 0], obs)
    cx = 4.0
    d = math.hypot(cx, 0.5)
    tangent = math.sqrt(d * d - 1)
    # direction from start to the tangent point: angle of the centre minus asin(r / d)
    heading = math.atan2(0.5, cx) - math.asin(1 / d)
    turn = -heading + 0  # the arc turns from that heading to horizontal (the outer tangent)
    exact = 2 * (tangent + abs(turn) * 1.0) + 2.0
    assert route.length == pytest.approx(exact, rel=REL)
    ref = shortest_route_among_discs((0, 0), (10, 0), [(4, 0.5, 1), (6, 0.5, 1)])
    assert route.length == pytest.approx(ref, rel=REL)


def test_box_between_start_and_goal_closed_form():
    a, h, rho = 6.0, 1.0, 0.5
    box = Box.aligned([-h, -h - 0.2, -1], [h, h, 1])  # lower half longer: the route goes over the top
    route = plan_ground([-a, 0, 0], [a, 0, 0], [box], clearance=rho)
    d = math.hypot(a - h, h)
    psi = math.atan2(h, a - h)
    exact = 2 * (math.sqrt(d * d - rho * rho) + rho * (psi + math.asin(rho / d))) + 2 * h
    assert route.length == pytest.approx(exact, rel=REL)
    assert route.certificate.margin >= 0
    assert dense_clearance(route, [box]) >= rho


@pytest.mark.parametrize("seed", range(12))
def test_random_discs_match_the_reference(seed):
    rng = np.random.default_rng(seed)
    n = int(rng.integers(1, 16))
    c, r = rng.uniform(0, 20, (n, 2)), rng.uniform(0.3, 2.5, n)
    s, g = np.array([-2.0, rng.uniform(0, 20)]), np.array([22.0, rng.uniform(0, 20)])
    clearance = float(rng.uniform(0, 0.5))
    obs = [Sphere([*c[i], 0.0], r[i]) for i in range(n)]
    ref = shortest_route_among_discs(tuple(s), tuple(g), [(*c[i], r[i] + clearance) for i in range(n)])
    if math.isinf(ref):
        with pytest.raises(NoRouteError):
            plan_ground([*s, 0], [*g, 0], obs, clearance=clearance)
        return
    route = plan_ground([*s, 0], [*g, 0], obs, clearance=clearance)
    assert route.length == pytest.approx(ref, rel=REL)
    assert route.certificate.margin >= 0
    assert dense_clearance(route, obs) >= clearance


def test_route_is_tangent_continuous_and_joins_start_and_goal():
    rng = np.random.default_rng(7)
    obs = [Sphere([*rng.uniform(0, 20, 2), 0.0], rng.uniform(0.5, 2)) for _ in range(15)]
    obs += [Box.aligned([x, y, -1], [x + 2, y + 1, 1]) for x, y in rng.uniform(0, 20, (5, 2))]
    route = plan_ground([-3, -3, 0], [23, 23, 0], obs, clearance=0.3)
    ctrl = route.path.control
    assert np.allclose(ctrl[0, 0], [-3, -3, 0]) and np.allclose(ctrl[-1, 3], [23, 23, 0])
    assert np.abs(route.path.gaps()).max() < 1e-9
    out = ctrl[1:, 1] - ctrl[1:, 0]
    inc = ctrl[:-1, 3] - ctrl[:-1, 2]
    cos = np.einsum("ij,ij->i", out, inc) / np.linalg.norm(out, axis=1) / np.linalg.norm(inc, axis=1)
    assert cos.min() > 1 - 1e-9  # no corner at any joint
    assert np.allclose(ctrl[..., 2], 0)
    assert dense_clearance(route, obs) >= 0.3
    assert route.min_clearance >= 0.3


def test_the_mover_radius_adds_to_the_clearance():
    ob = [Sphere([5, 0, 0], 1.0)]
    a = plan_ground([0, 0, 0], [10, 0, 0], ob, clearance=0.2, radius=0.3)
    b = plan_ground([0, 0, 0], [10, 0, 0], ob, clearance=0.5)
    assert a.length == pytest.approx(b.length, rel=1e-12)
    assert a.min_clearance == pytest.approx(0.2, abs=1e-4)


def test_a_sphere_above_the_plane_acts_through_its_cut():
    ob = [Sphere([5, 0, 1.2], 1.5)]  # cut radius sqrt(1.5^2 - 1.2^2) = 0.9
    route = plan_ground([0, 0, 0], [10, 0, 0], ob)
    d, big = 5.0, 0.9
    exact = 2 * math.sqrt(d * d - big * big) + big * (math.pi - 2 * math.acos(big / d))
    assert route.length == pytest.approx(exact, rel=REL)
    assert route.min_clearance >= 0


def test_empty_obstacles_give_a_straight_route_and_a_note():
    route = plan_ground([0, 0, 1], [3, 4, 1], [])
    assert route.length == 5.0 and route.ratio == 1.0
    assert route.notes == ("No obstacles: the route is straight.",)
    far = plan_ground([0, 0, 0], [3, 4, 0], [Sphere([0, 0, 50], 1)])
    assert "No obstacle reaches the route's plane" in far.notes[0]


def test_start_inside_an_obstacle_names_it_and_the_depth():
    obs = [Sphere([50, 0, 0], 1), Sphere([0.5, 0, 0], 1.0, name="Pillar.003")]
    with pytest.raises(InsideObstacleError, match=r"`start` is inside obstacle 1 \('Pillar.003'\).*by 1\b") as e:
        plan_ground([0, 0, 0], [10, 0, 0], obs, clearance=0.5)
    assert e.value.parameter == "start" and e.value.obstacle == 1
    assert e.value.depth == pytest.approx(1.0)
    with pytest.raises(InsideObstacleError, match=r"`goal` is inside obstacle 0 .*by 0.5"):
        plan_ground([0, 0, 0], [10, 0, 0], [Sphere([10, 0, 0], 0.5)])


def test_an_enclosed_goal_has_no_route():
    ring = [Sphere([10 + 3 * math.cos(t), 3 * math.sin(t), 0], 0.8) for t in np.linspace(0, 2 * np.pi, 16, False)]
    with pytest.raises(NoRouteError, match="enclosed") as e:
        plan_ground([0, 0, 0], [10, 0, 0], ring, clearance=0.1)
    assert e.value.parameter == "goal"
    # with room between the discs there is a route
    plan_ground([0, 0, 0], [10, 0, 0], ring[::2], clearance=0.1)


@pytest.mark.parametrize(
    ("kwargs", "error", "match"),
    [
        ({"clearance": -0.1}, InvalidParameterError, "`clearance` must be >= 0"),
        ({"radius": -1}, InvalidParameterError, "`radius`"),
        ({"clearance": float("nan")}, InvalidParameterError, "clearance"),
        ({"goal": [0, 0, 0]}, InvalidParameterError, "same point"),
        ({"goal": [1, 2]}, InvalidParameterError, r"`goal` must be a point of shape \(3,\)"),
        ({"obstacles": [(0, 0, 1)]}, ObstacleError, "`obstacles` item 0 is a tuple"),
    ],
)
def test_bad_input_is_named(kwargs, error, match):
    args = {"start": [0, 0, 0], "goal": [10, 0, 0], "obstacles": [Sphere([5, 3, 0], 1)]} | kwargs
    with pytest.raises(error, match=match) as e:
        plan_ground(**args)
    assert isinstance(e.value, PathglideError) and e.value.parameter


def test_goal_off_the_plane_is_moved_onto_it_with_a_note():
    route = plan_ground([0, 0, 0], [10, 0, 2], [])
    assert np.allclose(route.path.control[-1, 3], [10, 0, 0])
    assert any("+2 off the start's plane z = 0" in n for n in route.notes)


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"start": "here"}, "start"),
        ({"start": [0, np.inf, 0]}, "start"),
        ({"goal": [1j, 0, 0]}, "goal"),
        ({"clearance": "wide"}, "clearance"),
        ({"clearance": [0.1, 0.2]}, "clearance"),
        ({"radius": None}, "radius"),
    ],
)
def test_wrong_types_are_refused_by_name(kwargs, name):
    args = {"start": [0, 0, 0], "goal": [10, 0, 0], "obstacles": [Sphere([5, 3, 0], 1)]} | kwargs
    with pytest.raises(PathglideError, match=f"`{name}`") as e:
        plan_ground(**args)
    assert e.value.parameter == name


@pytest.mark.parametrize(("scale", "offset"), [(1e-4, 0.0), (1e-4, 10.0), (1.0, 0.0), (1e4, 0.0), (1.0, 1e5),
                                               (1e4, 1e5)])
def test_one_disc_at_any_scale_and_offset(scale, offset):
    # the tolerances are 1e-12 of the coordinates' size: an obstacle 1e-4 across 1e5
    # from the origin is below what they resolve (see docs/avoidance.md)
    d, big = 5.0 * scale, 1.5 * scale
    o = np.array([offset, -offset, 0.0])
    route = plan_ground(o, o + [10 * scale, 0, 0], [Sphere(o + [5 * scale, 0, 0], 1.0 * scale)],
                        clearance=0.5 * scale)
    exact = 2 * math.sqrt(d * d - big * big) + big * (math.pi - 2 * math.acos(big / d))
    assert route.length == pytest.approx(exact, rel=REL)
    assert route.certificate.margin >= 0
    assert route.min_clearance >= 0.5 * scale


@pytest.mark.parametrize("eps", [1e-6, 1e-10, 0.0])
def test_start_or_goal_on_the_grown_boundary(eps):
    # closer than the planning margin: the footprint is planned closer there
    ob = [Sphere([0, 0, 0], 1.0)]
    away = plan_ground([1.5 * (1 + eps), 0, 0], [10, 0, 0], ob, clearance=0.5)
    assert away.length == pytest.approx(10 - 1.5 * (1 + eps), rel=1e-12)
    assert away.certificate.margin >= 0
    past = plan_ground([-5, 0, 0], [0, 1.5 * (1 + eps), 0], ob, clearance=0.5)
    exact = math.sqrt(25 - 1.5**2) + 1.5 * (math.pi / 2 - math.acos(1.5 / 5))
    assert past.length == pytest.approx(exact, rel=REL)
    # a goal exactly on the boundary: the curve touches it there, the bound meets
    # rounding (a few ulps) at the contact
    assert past.certificate.margin >= (0 if eps else -1e-14)
    assert dense_clearance(past, ob) >= 0.5 - 1e-12


@pytest.mark.parametrize("inside, depth", [((4.0, 0.0, 0.0), 1.5), ((4.8, 0.0, 0.0), 0.7), ((5.4, 0.0, 0.0), 0.1)])
def test_an_end_inside_a_grown_box_is_told_how_far_to_move_exactly(inside, depth):
    # A 2 x 2 box at (4, 0) grown by 0.5: its edge at x = 5.5; from the centre 1.5 out.
    box = Box.aligned([3, -1, -1], [5, 1, 1], name="Crate")
    with pytest.raises(InsideObstacleError, match=rf"'Crate'.* by {depth:g}: move it") as info:
        plan_ground(inside, [12, 0, 0], [box], clearance=0.5)
    assert info.value.depth == pytest.approx(depth, abs=1e-12)
