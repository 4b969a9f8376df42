"""Routes in 3D: closed forms (one sphere, one box), the certificate along the whole
curve, tangent continuity, boxes taken as boxes, bad input."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pathglide.core.avoidance import Box, InsideObstacleError, NoRouteError, Sphere
from pathglide.core.avoidance.space import plan_space
from pathglide.core.errors import InvalidParameterError


def dense_min(route, obstacles, radius=0.0, n=400):
    u = np.linspace(0, route.path.n_segments, route.path.n_segments * n + 1)
    p = route.path.evaluate(u)
    return min(float((o.distance(p) - radius).min()) for o in obstacles)


def g1_cosines(path):
    c = path.control
    out, inc = c[1:, 1] - c[1:, 0], c[:-1, 3] - c[:-1, 2]
    return np.einsum("ij,ij->i", out, inc) / np.linalg.norm(out, axis=1) / np.linalg.norm(inc, axis=1)


def around_ball(d, big):
    """The shortest route between two points ``d`` from a ball's centre on opposite
    sides, round the ball of radius ``big``: tangent, great-circle arc, tangent."""
    return 2 * math.sqrt(d * d - big * big) + big * (math.pi - 2 * math.acos(big / d))


@pytest.mark.parametrize(("axis", "radius", "clearance", "mover"), [
    (np.array([1.0, 0, 0]), 1.0, 0.5, 0.0),
    (np.array([0, 1.0, 1.0]) / math.sqrt(2), 1.0, 0.3, 0.2),
    (np.array([1.0, -2.0, 0.5]) / math.sqrt(5.25), 2.5, 0.0, 0.0),
])
def test_one_sphere_within_a_tenth_of_a_percent_of_the_closed_form(axis, radius, clearance, mover):
    ob = [Sphere(5 * axis, radius)]
    route = plan_space([0, 0, 0], 10 * axis, ob, clearance=clearance, radius=mover)
    exact = around_ball(5.0, radius + clearance + mover)
    assert exact * (1 - 1e-9) <= route.length <= exact * 1.001
    assert route.margin >= 0
    assert dense_min(route, ob, radius=mover) >= clearance
    assert route.min_clearance == pytest.approx(dense_min(route, ob, radius=mover, n=64), abs=1e-9)
    assert g1_cosines(route.path).min(initial=1.0) > 1 - 1e-9


def test_a_box_is_avoided_as_a_rounded_box_within_a_tenth_of_a_percent():
    # A tall thin box across the way: the shortest route goes round its thin side in the
    # plane z = 0 (by symmetry), tangent to the rounded corner, along the face, tangent.
    a, b, c, g, d = 1.0, 0.5, 3.0, 0.4, 5.0
    ob = [Box([0, 0, 0], np.eye(3), [a, b, c])]
    route = plan_space([-d, 0, 0], [d, 0, 0], ob, clearance=g)
    dist = math.hypot(d - a, b)
    exact = 2 * (math.sqrt(dist * dist - g * g) + g * (math.atan2(b, d - a) + math.asin(g / dist))) + 2 * a
    assert exact * (1 - 1e-9) <= route.length <= exact * 1.001
    assert route.margin >= 0 and dense_min(route, ob) >= g
    # its circumscribed sphere would give a route longer by far
    assert route.length < around_ball(d, math.sqrt(a * a + b * b + c * c) + g) * 0.85
    assert not any("sphere" in n for n in route.notes)


@pytest.mark.parametrize("seed", range(4))
def test_random_fields_keep_the_clearance_along_the_curve(seed):
    rng = np.random.default_rng(seed)
    obs = [Sphere(rng.uniform(0, 12, 3), rng.uniform(0.5, 1.5)) for _ in range(8)]
    q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    obs.append(Box(rng.uniform(0, 12, 3), q, [1.0, 0.5, 0.5]))
    try:
        route = plan_space([-2, -2, -2], [14, 14, 14], obs, clearance=0.2, radius=0.1)
    except InsideObstacleError:
        return
    assert route.margin >= 0
    assert dense_min(route, obs, radius=0.1) >= 0.2
    assert g1_cosines(route.path).min(initial=1.0) > 1 - 1e-9
    assert np.allclose(route.path.control[0, 0], [-2, -2, -2]) and np.allclose(route.path.control[-1, 3], 14)
    assert route.path.gaps().max(initial=0) < 1e-12
    again = plan_space([-2, -2, -2], [14, 14, 14], obs, clearance=0.2, radius=0.1)
    assert np.array_equal(again.path.control, route.path.control)


def test_the_certificate_is_a_lower_bound_and_fails_a_curve_that_cuts_in():
    from pathglide.core.avoidance.distance3d import GrownShapes
    from pathglide.core.avoidance.space import certify_pieces

    shapes = GrownShapes([Sphere([0, 0, 0], 1.0), Box([4, 0, 0], np.eye(3), [0.5, 0.5, 0.5])], 0.25)
    rng = np.random.default_rng(5)
    ctrl = rng.uniform(-3, 6, (40, 4, 3))
    lb = certify_pieces(ctrl, shapes, pad=100.0)
    t = np.linspace(0, 1, 2001)[:, None]
    for piece, bound in zip(ctrl, lb):
        p = ((1 - t) ** 3 * piece[0] + 3 * (1 - t) ** 2 * t * piece[1] + 3 * (1 - t) * t * t * piece[2]
             + t ** 3 * piece[3])
        true = min(float((Sphere([0, 0, 0], 1.0).distance(p)).min()) - 0.25,
                   float((Box([4, 0, 0], np.eye(3), [0.5, 0.5, 0.5]).distance(p)).min()) - 0.25)
        if bound >= 0:
            assert bound <= true + 1e-12  # a proof is never wrong
        if true > 0.05:
            assert bound >= 0  # proven where there is room


def test_bad_input():
    with pytest.raises(InsideObstacleError, match=r"`start` is inside obstacle 0 \('Rock'\) grown by 0, by 0\.5"):
        plan_space([0, 0, 0], [9, 0, 0], [Sphere([0, 0, 0.5], 1, name="Rock")])
    with pytest.raises(InsideObstacleError, match=r"`goal` is inside obstacle 1 \('Crate'\) grown by 0\.5, by 0\.3"):
        plan_space([0, 0, 0], [9, 0, 0], [Sphere([4, 4, 4], 1), Box([9, 0, 0.8], np.eye(3), [1, 1, 0.6], "Crate")],
                   clearance=0.5)
    t = np.linspace(0, 2 * np.pi, 12, False)
    shell = [Sphere([20 + 3 * math.cos(a), 3 * math.sin(a), 0], 1.6) for a in t]
    shell += [Sphere([20, 0, z], 2.4) for z in (-2.5, 2.5)]
    with pytest.raises(NoRouteError, match="enclosed"):
        plan_space([0, 0, 0], [20, 0, 0], shell)
    opened = plan_space([0, 0, 0], [20, 0, 0], shell[:-1])  # without the top cap: in from above
    assert opened.margin >= 0 and dense_min(opened, shell[:-1]) >= 0
    with pytest.raises(InvalidParameterError, match="`clearance` must be >= 0"):
        plan_space([0, 0, 0], [9, 0, 0], [], clearance=-1)
    with pytest.raises(InvalidParameterError, match="same point"):
        plan_space([1, 2, 3], [1, 2, 3], [])
    straight = plan_space([0, 0, 0], [3, 4, 0], [])
    assert straight.length == pytest.approx(5) and straight.notes == ("No obstacles: the route is straight.",)
