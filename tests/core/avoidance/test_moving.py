"""Timing past moving obstacles (core.avoidance.moving): closed forms for one ball on a
straight route -- it must go ahead of a ball that arrives, wait for one that leaves, and a
speed limit that allows neither is refused naming the ball and the time -- and hypothesis
properties: the timing keeps out of the forbidden region at every time (checked against the
exact motion of linearly moving balls at times between the planner's rows), is monotone and
meets its ends."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from strategies import examples

from pathglide.core.avoidance.moving import MovingObstacle, NoTimingError, plan_timing
from pathglide.core.errors import InvalidParameterError
from pathglide.core.paths.bezier import BezierPath

TIMES = np.arange(0.0, 100.0 + 1e-9, 0.25)


def line(a, b) -> BezierPath:
    a, b = np.asarray(a, float), np.asarray(b, float)
    return BezierPath(np.array([[a, a + (b - a) / 3, a + 2 * (b - a) / 3, b]]))


ROUTE = line((0, 0, 0), (10, 0, 0))


def ball(y_of_t, radius=1.0, name="Car", x=5.0) -> MovingObstacle:
    y = np.asarray([y_of_t(t) for t in TIMES])
    return MovingObstacle(TIMES, np.stack([np.full_like(TIMES, x), y, np.zeros_like(TIMES)], 1), radius, name)


def clearance_at(plan, obstacle: MovingObstacle, times: np.ndarray) -> np.ndarray:
    """Distance from the mover (on the x axis, at arc length s) to the ball's surface: exact,
    from the ball's own piecewise-linear motion."""
    x = plan.distance(times)
    pos = np.stack([x, np.zeros_like(x), np.zeros_like(x)], 1)
    return np.linalg.norm(pos - obstacle.at(times), axis=1) - obstacle.radius


def test_no_obstacle_is_constant_speed():
    plan = plan_timing(ROUTE, [], 0, 100)
    t = np.linspace(0, 100, 41)
    np.testing.assert_allclose(plan.distance(t), t / 10, atol=1e-9)
    assert plan.length == pytest.approx(10.0)


def test_goes_ahead_of_a_ball_that_arrives():
    # The ball comes onto the route at frame 50 and stays: the mover must be past it by then.
    w = 1.0 + 0.5
    ob = ball(lambda t: max(0.0, 50.0 - t) * 1.0)
    plan = plan_timing(ROUTE, [ob], 0, 100, clearance=0.5)
    assert plan.distance([50.0])[0] >= 5 + w - 1e-9
    assert clearance_at(plan, ob, np.linspace(0, 100, 4001)).min() >= 0.5 - 1e-9
    assert plan.certified >= 0


def test_waits_for_a_ball_that_leaves():
    # The ball sits on the route until frame 50, then leaves: the mover must stay behind it.
    w = 1.0 + 0.5
    ob = ball(lambda t: max(0.0, t - 50.0) * 1.0)
    plan = plan_timing(ROUTE, [ob], 0, 100, clearance=0.5)
    t = np.linspace(0, 50, 201)
    assert plan.distance(t).max() <= 5 - w + 1e-9
    assert clearance_at(plan, ob, np.linspace(0, 100, 4001)).min() >= 0.5 - 1e-9
    # It goes at an even pace where it can: the DP's cost pulls it to the average speed.
    assert plan.peak_speed < 0.25


def test_crossing_ball_keeps_the_ellipse():
    # A ball crossing at 0.5 a frame through x = 5 at frame 50: (s-5)^2 + (0.5 (t-50))^2 >= 1.5^2.
    ob = ball(lambda t: (t - 50.0) * 0.5)
    plan = plan_timing(ROUTE, [ob], 0, 100, clearance=0.5)
    t = np.linspace(0, 100, 20001)
    s = plan.distance(t)
    assert ((s - 5) ** 2 + (0.5 * (t - 50)) ** 2).min() >= 1.5**2 - 1e-9
    assert plan.min_clearance >= 0.5
    assert plan.min_clearance_obstacle == 0


def test_speed_limit_that_allows_neither_names_the_ball_and_frame():
    # The ball sits on the route until frame 80: waiting then leaves 18 frames for 6.5 units.
    ob = ball(lambda t: max(0.0, t - 80.0) * 1.0, name="Truck")
    with pytest.raises(NoTimingError, match=r"'Truck' blocks the route at frame (6|7)\d") as info:
        plan_timing(ROUTE, [ob], 0, 100, clearance=0.5, max_speed=0.2)
    assert info.value.obstacle == 0
    assert info.value.parameter == "max_speed"
    # With a higher limit it waits and then hurries.
    plan = plan_timing(ROUTE, [ob], 0, 100, clearance=0.5, max_speed=0.6)
    assert plan.peak_speed <= 0.6 * (1 + 1e-6)
    assert plan.distance([80.0])[0] <= 3.5 + 1e-9


def test_average_over_the_limit_is_refused():
    with pytest.raises(NoTimingError, match=r"average speed of 0\.1 .*over the speed limit 0\.05"):
        plan_timing(ROUTE, [], 0, 100, max_speed=0.05)


def test_ball_on_the_start_is_named():
    ob = ball(lambda t: 0.0 + t, x=0.0, name="Bus")
    with pytest.raises(NoTimingError, match=r"'Bus' is within the clearance of the start at frame 0") as info:
        plan_timing(ROUTE, [ob], 0, 100, clearance=0.5)
    assert info.value.parameter == "start"


@pytest.mark.parametrize(("kwargs", "name"), [
    ({"t0": 5, "t1": 5}, "t1"), ({"clearance": -1}, "clearance"), ({"max_speed": 0}, "max_speed"),
    ({"slack": -0.1}, "slack"),
])
def test_bad_arguments(kwargs, name):
    args = {"t0": 0, "t1": 100, **kwargs}
    with pytest.raises(InvalidParameterError) as info:
        plan_timing(ROUTE, [], **args)
    assert info.value.parameter == name


def test_bad_obstacle():
    from pathglide.core.avoidance.errors import ObstacleError
    with pytest.raises(ObstacleError, match="increase strictly"):
        MovingObstacle([0, 0], [[0, 0, 0], [1, 0, 0]], 1.0, "A")
    with pytest.raises(ObstacleError, match="shape"):
        MovingObstacle([0, 1], [[0, 0, 0]], 1.0, "A")


@st.composite
def crossings(draw):
    """Up to four balls crossing a 20-long route at random times, speeds and angles."""
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    n = draw(st.integers(1, 4))
    obs = []
    times = np.arange(0.0, 120.0 + 1e-9, 0.5)
    for k in range(n):
        x = rng.uniform(4, 16)
        when = rng.uniform(10, 110)
        speed = rng.uniform(0.1, 1.0)
        angle = rng.uniform(0.3, np.pi - 0.3)
        d = np.array([np.cos(angle), np.sin(angle), 0.0])
        centres = np.array([x, 0.0, 0.0]) + (times - when)[:, None] * speed * d
        obs.append(MovingObstacle(times, centres, rng.uniform(0.3, 1.5), f"Car.{k}"))
    clearance = draw(st.sampled_from([0.0, 0.3]))
    return obs, clearance


@settings(max_examples=examples(25), deadline=None)
@given(crossings())
def test_timing_keeps_out_of_the_forbidden_region(case):
    obs, clearance = case
    route = line((0, 0, 0), (20, 0, 0))
    try:
        plan = plan_timing(route, obs, 0, 120, clearance=clearance, radius=0.2)
    except NoTimingError as exc:
        assert 0 <= exc.obstacle < len(obs)
        assert obs[exc.obstacle].name in str(exc)
        return
    # Ends met, monotone.
    assert plan.distance([0.0])[0] == pytest.approx(0.0, abs=1e-9)
    assert plan.distance([120.0])[0] == pytest.approx(20.0, abs=1e-9)
    t = np.sort(np.concatenate([np.linspace(0, 120, 9601), np.random.default_rng(1).uniform(0, 120, 3000)]))
    s = plan.distance(t)
    assert (np.diff(s) >= -1e-12).all()
    assert plan.peak_speed <= plan.max_speed * (1 + 1e-6)
    # The clearance at every sub-sample, from the balls' own (exact, linear) motion.
    pos = np.stack([s, np.zeros_like(s), np.zeros_like(s)], 1)
    for ob in obs:
        gap = np.linalg.norm(pos - ob.at(t), axis=1) - ob.radius - 0.2
        assert gap.min() >= clearance + plan.certified - 1e-7
    assert plan.certified >= 0


def test_detour_round_a_blocking_obstacle():
    # A ball parked on the straight route for the whole time, slowly rocking: no timing
    # exists on the line, the detour goes round it and is timed.
    from pathglide.core.avoidance.moving import plan_moving
    ob = ball(lambda t: 0.2 * np.sin(t / 10), name="Van")
    with pytest.raises(NoTimingError, match="'Van'"):
        plan_timing(ROUTE, [ob], 0, 100, clearance=0.5)
    made = plan_moving((0, 0, 0), (10, 0, 0), [], [ob], 0, 100, clearance=0.5, ground=True)
    assert made.detours == ("Van",)
    assert made.timing.certified >= 0
    t = np.linspace(0, 100, 4001)
    u = made.route.path  # the timed positions, from the route's own evaluation
    from pathglide.core.arclength import ArcLength
    table = ArcLength(u, tolerance=1e-9)
    pos = u.evaluate(table.u_of_s(made.timing.distance(t)))
    gap = np.linalg.norm(pos - ob.at(t), axis=1) - ob.radius
    assert gap.min() >= 0.5 - 1e-7


def test_no_detour_helps_the_first_error_is_kept():
    from pathglide.core.avoidance.moving import plan_moving
    ob = ball(lambda t: max(0.0, t - 80.0) * 1.0, name="Truck", x=9.0)
    with pytest.raises(NoTimingError, match="'Truck'"):
        # The truck sits on the goal until frame 80 and leaves too late at this limit.
        plan_moving((0, 0, 0), (10, 0, 0), [], [ob], 0, 100, clearance=0.5, max_speed=0.11, ground=True)


def test_flying_route_times_past_a_ball_in_3d():
    from pathglide.core.arclength import ArcLength
    from pathglide.core.avoidance import Sphere, plan_space
    from pathglide.core.avoidance.moving import plan_moving

    # A still pillar (the route goes round it in 3D) and a ball dropping through the route.
    first = plan_space((0, 0, 0), (12, 0, 0), [Sphere([4, 0, 0], 1.0, name="Pillar")], clearance=0.3, radius=0.1)
    half = ArcLength(first.path, tolerance=1e-9)
    mid = first.path.evaluate(half.u_of_s(np.array([0.5 * half.length])))[0]
    times = TIMES
    # The rock drops through the route's midpoint at frame 50, where an even pace would be.
    drop = MovingObstacle(times, mid + (times - 50)[:, None] * np.array([0.0, 0.0, -0.6]), 0.8, "Rock")
    made = plan_moving((0, 0, 0), (12, 0, 0), [Sphere([4, 0, 0], 1.0, name="Pillar")], [drop], 0, 100,
                       clearance=0.3, radius=0.1)
    table = ArcLength(made.route.path, tolerance=1e-9)
    t = np.linspace(0, 100, 8001)
    pos = made.route.path.evaluate(table.u_of_s(made.timing.distance(t)))
    gap = np.linalg.norm(pos - drop.at(t), axis=1) - 0.8 - 0.1
    assert gap.min() >= 0.3 - 1e-7
    np.testing.assert_allclose(pos[0], (0, 0, 0), atol=1e-9)
    np.testing.assert_allclose(pos[-1], (12, 0, 0), atol=1e-9)
    # At an even pace it would have been hit: the timing had to wait or hurry.
    even = made.route.path.evaluate(table.u_of_s(table.length * t / 100))
    assert (np.linalg.norm(even - drop.at(t), axis=1) - 0.9).min() < 0.3


def _grid_cost(path, dt, ds, average):
    speeds = np.diff(path) * ds / dt
    return float(((speeds - average) ** 2 * dt).sum())


@st.composite
def grids(draw):
    """A random free/blocked grid (rows of time, cells of length) with round blocked blobs."""
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    rows, cells = int(rng.integers(20, 60)), int(rng.integers(20, 80))
    free = np.ones((rows, cells), bool)
    jj, ii = np.mgrid[0:rows, 0:cells]
    for _ in range(int(rng.integers(0, 5))):
        cj, ci, r = rng.uniform(0, rows), rng.uniform(3, cells - 3), rng.uniform(2, 8)
        free &= (jj - cj) ** 2 + (ii - ci) ** 2 > r * r
    free[0, 0] = free[-1, -1] = True
    return free, int(rng.integers(2, 8))


@settings(max_examples=examples(150), deadline=None)
@given(grids())
def test_search_finds_every_timing_the_greedy_baseline_finds_and_is_more_even(case):
    from pathglide.core.avoidance.moving import _greedy, _search
    free, kmax = case
    rows, cells = free.shape
    dt, ds = np.ones(rows - 1), 1.0
    average = (cells - 1) / (rows - 1)
    found, _ = _search(free, dt, ds, float(kmax), average, kmax)
    greedy, _ = _greedy(free, dt, ds, float(kmax), kmax)
    for path in (p for p in (found, greedy) if p is not None):
        assert path[0] == 0 and path[-1] == cells - 1
        steps = np.diff(path)
        assert ((steps >= 0) & (steps <= kmax)).all()
        for j, (a, b) in enumerate(zip(path[:-1], path[1:])):  # swept cells free in both rows
            assert free[j, a:b + 1].all() and free[j + 1, a:b + 1].all()
    if greedy is not None:
        assert found is not None
        assert _grid_cost(found, dt, ds, average) <= _grid_cost(greedy, dt, ds, average) + 1e-9


def test_search_beats_the_greedy_baseline_on_random_crossings():
    """Measured: on 16 random streets the search times every crossing the greedy baseline
    times, and more."""
    route = line((0, 0, 0), (20, 0, 0))
    counts = {"search": 0, "greedy": 0}
    for seed in range(16):
        rng = np.random.default_rng(seed)
        times = np.arange(0.0, 120.0 + 1e-9, 0.5)
        obs = []
        for k in range(4):
            x, when, speed = rng.uniform(3, 17), rng.uniform(10, 110), rng.uniform(0.1, 0.6)
            angle = rng.uniform(0.3, np.pi - 0.3)
            d = np.array([np.cos(angle), np.sin(angle), 0.0])
            obs.append(MovingObstacle(times, np.array([x, 0.0, 0.0]) + (times - when)[:, None] * speed * d,
                                      rng.uniform(0.5, 1.5), f"Car.{k}"))
        ok = {}
        for method in counts:
            try:
                plan_timing(route, obs, 0, 120, clearance=0.3, max_speed=0.5, method=method)
                ok[method] = True
            except NoTimingError:
                ok[method] = False
            counts[method] += ok[method]
        assert ok["search"] or not ok["greedy"]
    print(f"\nrandom crossings timed: search {counts['search']}/16, greedy {counts['greedy']}/16")
    assert counts["search"] > counts["greedy"]


@pytest.mark.parametrize("ground", [True, False])
def test_a_timed_route_passes_through_its_via_point(ground):
    from pathglide.core.arclength import ArcLength
    from pathglide.core.avoidance.moving import plan_moving

    via = np.array([5.0, 3.0, 0.0])
    ob = ball(lambda t: 4.0 - 0.1 * t, name="Cart", x=2.5)  # crosses the first leg
    made = plan_moving((0, 0, 0), (10, 0, 0), [], [ob], 0, 100, clearance=0.4, ground=ground, via=[via],
                       turn_radius=0.5 if ground else 0.0)
    path = made.route.path
    pts = path.evaluate(np.linspace(0, path.n_segments, 200 * path.n_segments + 1))
    assert np.linalg.norm(pts - via, axis=1).min() < 1e-6
    table = ArcLength(path, tolerance=1e-9)
    t = np.linspace(0, 100, 4001)
    pos = path.evaluate(table.u_of_s(made.timing.distance(t)))
    assert (np.linalg.norm(pos - ob.at(t), axis=1) - ob.radius).min() >= 0.4 - 1e-7


def test_speeds_in_messages_are_per_second_with_a_frame_rate():
    # 10 units over 100 frames at 24 fps: 2.4 units/s average against a limit of 0.05 * 24 = 1.2.
    with pytest.raises(NoTimingError, match=r"average speed of 2\.4 units per second, over the speed limit 1\.2 "
                                            r"units per second"):
        plan_timing(ROUTE, [], 0, 100, max_speed=0.05, per_second=24.0)


def test_the_route_keeps_the_slack_from_the_still_obstacles_too():
    # A still disc of radius 1 at (5, 0.5): the route keeps clearance + slack from it, measured
    # in closed form on the route's own evaluation (the distance to the disc's centre).
    from pathglide.core.avoidance.moving import plan_moving
    from pathglide.core.avoidance.shapes import Sphere
    disc = Sphere((5.0, 0.5, 0.0), 1.0)
    for slack in (0.0, 0.2):
        made = plan_moving((0, 0, 0), (10, 0, 0), [disc], [], 0, 100, clearance=0.5, ground=True, slack=slack)
        pts = made.route.path.evaluate(np.linspace(0, made.route.path.n_segments, 4001))
        gap = float(np.linalg.norm(pts[:, :2] - (5.0, 0.5), axis=1).min()) - 1.0
        assert gap >= 0.5 + slack - 1e-6
        assert gap <= 0.5 + slack + 1e-3  # and no more than asked: the shortest route touches it
