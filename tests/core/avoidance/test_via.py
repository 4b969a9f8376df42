"""Via points and the minimum turning radius: the fillet's closed form, routes through via
points on the ground and in 3D, the turning radius kept by every piece.

References are independent of the code under test: Bernstein evaluation of the stored
control points, curvature from the cubic's derivatives sampled densely and minimised by
scipy, the closed form of the fillet's reach, exact distances by dense sampling.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.optimize import minimize_scalar
from strategies import examples

from pathglide.core.avoidance import (
    Box,
    Hull,
    InsideObstacleError,
    NoRouteError,
    Sphere,
    plan_ground,
    plan_space_via,
)
from pathglide.core.avoidance.via import ARC_RADIUS_FACTOR, ball_certifier, fillet, fillet_reach, join_legs
from pathglide.core.errors import InvalidParameterError


# ---------------------------------------------------------------------------- references
def bernstein(ctrl: np.ndarray, n: int = 200) -> np.ndarray:
    """Points of cubics (m, 4, d), ``n`` per segment."""
    t = np.linspace(0.0, 1.0, n)[:, None]
    basis = np.hstack([(1 - t) ** 3, 3 * t * (1 - t) ** 2, 3 * t**2 * (1 - t), t**3])
    return np.einsum("nk,mkd->mnd", basis, ctrl).reshape(-1, ctrl.shape[-1])


def derivatives(seg: np.ndarray, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    t = np.asarray(t, float)[..., None]
    p0, p1, p2, p3 = seg
    d1 = 3 * ((1 - t) ** 2 * (p1 - p0) + 2 * t * (1 - t) * (p2 - p1) + t**2 * (p3 - p2))
    d2 = 6 * ((1 - t) * (p2 - 2 * p1 + p0) + t * (p3 - 2 * p2 + p1))
    return d1, d2


def curvature_radius(seg: np.ndarray, t: np.ndarray) -> np.ndarray:
    """Radius of curvature of a planar cubic (4, 2) at ``t`` (inf where straight)."""
    d1, d2 = derivatives(seg, t)
    cross = np.abs(d1[..., 0] * d2[..., 1] - d1[..., 1] * d2[..., 0])
    speed = np.linalg.norm(d1, axis=-1)
    return np.where(cross > 1e-300, speed**3 / np.maximum(cross, 1e-300), np.inf)


def min_curvature_radius(seg: np.ndarray) -> float:
    """Dense sampling, then scipy's bounded minimiser around the smallest sample."""
    t = np.linspace(0, 1, 2001)
    r = curvature_radius(seg, t)
    i = int(np.argmin(r))
    if not np.isfinite(r[i]):
        return math.inf
    lo, hi = t[max(i - 1, 0)], t[min(i + 1, len(t) - 1)]
    res = minimize_scalar(lambda x: float(curvature_radius(seg, np.array(x))), bounds=(lo, hi), method="bounded",
                          options={"xatol": 1e-12})
    return float(min(res.fun, r[i]))


def is_straight(seg: np.ndarray) -> bool:
    a, b = seg[0], seg[3]
    u = (b - a) / np.linalg.norm(b - a)
    return all(np.linalg.norm((q - a) - ((q - a) @ u) * u) < 1e-9 for q in seg[1:3])


def assert_g1(ctrl: np.ndarray, atol: float = 1e-9) -> None:
    """Joined segment to segment, and the tangent direction continuous at every joint."""
    np.testing.assert_allclose(ctrl[1:, 0], ctrl[:-1, 3], atol=atol)
    out = ctrl[1:, 1] - ctrl[1:, 0]
    into = ctrl[:-1, 3] - ctrl[:-1, 2]
    out /= np.linalg.norm(out, axis=1, keepdims=True)
    into /= np.linalg.norm(into, axis=1, keepdims=True)
    np.testing.assert_allclose(out, into, atol=1e-7)


def passes_through(ctrl: np.ndarray, v: np.ndarray, atol: float = 1e-9) -> bool:
    """Whether a segment end is ``v`` (the fillets pass through their via point at a joint)."""
    return bool((np.linalg.norm(ctrl[:, 3] - v, axis=1) <= atol).any())


# ---------------------------------------------------------------------------- the fillet
@pytest.mark.parametrize("deg", [5.0, 30.0, 90.0, 135.0, 179.0, 180.0])
def test_fillet_passes_through_v_along_the_bisector_and_meets_both_lines(deg):
    th = math.radians(deg)
    d1, d2 = np.array([1.0, 0.0]), np.array([math.cos(th), math.sin(th)])
    v, rho = np.array([2.0, -1.0]), 0.7
    f = fillet(v, d1, d2, rho)
    assert_g1(f)
    a = rho * fillet_reach(th)
    np.testing.assert_allclose(f[0, 0], v - a * d1, atol=1e-12)
    np.testing.assert_allclose(f[-1, 3], v + a * d2, atol=1e-12)
    # leaves the incoming line along it, joins the outgoing one along it
    np.testing.assert_allclose((f[0, 1] - f[0, 0]) / np.linalg.norm(f[0, 1] - f[0, 0]), d1, atol=1e-12)
    np.testing.assert_allclose((f[-1, 3] - f[-1, 2]) / np.linalg.norm(f[-1, 3] - f[-1, 2]), d2, atol=1e-12)
    # through V: a joint there, its tangent along d1 + d2 (or the loop's normal for a reversal)
    k = int(np.argmin(np.linalg.norm(f[:, 3] - v, axis=1)))
    np.testing.assert_allclose(f[k, 3], v, atol=1e-12)
    tangent = (f[k + 1, 1] - f[k + 1, 0]) / np.linalg.norm(f[k + 1, 1] - f[k + 1, 0])
    bis = d1 + d2 if deg < 180 else np.array([0.0, 1.0])
    np.testing.assert_allclose(tangent, bis / np.linalg.norm(bis), atol=1e-9)
    # every piece's radius of curvature is at least 0.992 rho (scipy), and near rho
    radii = [min_curvature_radius(s) for s in f]
    assert min(radii) >= ARC_RADIUS_FACTOR * rho
    assert min(radii) <= 1.01 * rho


def test_fillet_reach_closed_form_at_a_right_angle():
    # cos alpha = (1 + cos 45°) / 2; a = 2 sin alpha + sin 45°
    ca = (1 + math.sqrt(0.5)) / 2
    assert fillet_reach(math.pi / 2) == pytest.approx(2 * math.sqrt(1 - ca * ca) + math.sqrt(0.5), rel=1e-14)
    assert fillet_reach(math.pi) == pytest.approx(math.sqrt(3) + 1, rel=1e-14)


@pytest.mark.parametrize("deg", [1.0, 15.0, 45.0, 60.0, 89.0, 90.0])
def test_arc_cubics_keep_at_least_arc_radius_factor(deg):
    """ARC_RADIUS_FACTOR bounds the radius of curvature of the cubic form of an arc of at
    most 90° (the handles (4/3) tan(phi/4))."""
    phi = math.radians(deg)
    k = 4 / 3 * math.tan(phi / 4)
    p0, p3 = np.array([1.0, 0.0]), np.array([math.cos(phi), math.sin(phi)])
    seg = np.stack([p0, p0 + k * np.array([0.0, 1.0]), p3 - k * np.array([-math.sin(phi), math.cos(phi)]), p3])
    r = min_curvature_radius(seg)
    assert r >= ARC_RADIUS_FACTOR
    if deg == 90.0:
        assert r == pytest.approx(0.99205860, abs=1e-7)


# ---------------------------------------------------------------------------- ground routes
def test_no_obstacles_two_straight_legs_joined_by_the_fillet_through_v():
    route = plan_ground([0, 0, 0], [10, 0, 0], [], via=[[4, 3, 0]])
    ctrl = np.asarray(route.path.control)
    v = np.array([4.0, 3.0, 0.0])
    assert_g1(ctrl)
    assert passes_through(ctrl, v)
    np.testing.assert_allclose(ctrl[0, 0], [0, 0, 0], atol=1e-12)
    np.testing.assert_allclose(ctrl[-1, 3], [10, 0, 0], atol=1e-12)
    # the legs are straight lines 0 -> V -> goal; the fillet takes the shorter one (5) whole
    d1, d2 = v / 5, (np.array([10, 0, 0]) - v) / np.linalg.norm([6, -3])
    turn = math.acos(d1 @ d2)
    rho = 5 / fillet_reach(turn)
    assert route.fillet_radii == pytest.approx((rho,), rel=1e-12)
    lines = [s for s in ctrl if is_straight(s)]
    assert len(lines) == 1  # what is left of the longer leg, on its line
    s = lines[0]
    np.testing.assert_allclose(s[0], v + 5 * d2, atol=1e-9)
    np.testing.assert_allclose(s[3], [10, 0, 0], atol=1e-12)
    # the length: the samples' polyline (Bernstein) against the route's own figure
    pts = bernstein(ctrl, 2000)
    assert float(np.linalg.norm(np.diff(pts, axis=0), axis=1).sum()) == pytest.approx(route.length, rel=1e-6)
    assert route.length > 5 + math.hypot(6, 3)  # a smooth turn through V is longer than the corner


def test_via_point_on_the_straight_line_changes_nothing_but_a_joint():
    route = plan_ground([0, 0, 0], [10, 0, 0], [], via=[[4, 0, 0]])
    ctrl = np.asarray(route.path.control)
    assert route.fillet_radii == (0.0,)
    assert route.length == pytest.approx(10.0, rel=1e-12)
    assert np.abs(ctrl[..., 1]).max() == 0.0


def test_route_around_a_pillar_through_two_via_points_keeps_the_clearance():
    obs = [Sphere([5, 0, 0], 1.5, "pillar"), Box.aligned([9, 1, -1], [11, 4, 1], "crate")]
    via = [[5, 3, 0], [12, -1, 0]]
    route = plan_ground([0, 0, 0], [16, 0, 0], obs, clearance=0.4, via=via)
    ctrl = np.asarray(route.path.control)
    assert_g1(ctrl)
    for v in via:
        assert passes_through(ctrl, np.array(v, float))
    assert route.certificate.margin >= 0
    pts = bernstein(ctrl, 400)
    for o in obs:
        assert float(o.distance(pts).min()) >= 0.4 - 1e-9


def test_short_arc_pieces_round_a_many_sided_hull_stay_arcs():
    """Round a 24-sided column the route is many short arcs (0.005 long, turning 0.7°):
    joining legs must not take them for lines (flattened, they cut 4e-6 into the
    footprint, and the certificate failed)."""
    a = np.linspace(0, 2 * np.pi, 24, endpoint=False)
    ring = np.c_[4 + np.cos(a), 0.2 + np.sin(a)]
    column = Hull(np.concatenate([np.c_[ring, np.zeros(24)], np.c_[ring, np.full(24, 4.0)]]), name="column")
    route = plan_ground([0, 0, 1], [15, 0.3, 1], [column], clearance=0.4, via=[[6, 2.5, 1], [9.5, -2.5, 1]])
    short = [p for p in route.pieces if p.circle >= 0 and p.length < 0.01]
    assert short  # the case this is about
    assert route.certificate.margin >= 0
    pts = bernstein(np.asarray(route.path.control), 2000)
    assert float(column.distance(pts).min()) >= 0.4 - 1e-9


def test_via_inside_a_grown_obstacle_names_the_via_point_the_obstacle_and_the_depth():
    obs = [Sphere([5, 0, 0], 1.0, "pillar")]
    with pytest.raises(InsideObstacleError, match=r"`via` point 2 is inside obstacle 0 \('pillar'\) grown by 0.5.*"
                                                  r"by 0\.7") as info:
        plan_ground([0, 3, 0], [10, 3, 0], obs, clearance=0.5, via=[[2, 3, 0], [5.8, 0, 0]])
    assert info.value.parameter == "via" and info.value.obstacle == 0
    assert info.value.depth == pytest.approx(0.7, abs=1e-9)


def test_via_the_same_as_the_start_is_refused():
    with pytest.raises(InvalidParameterError, match="`start` and `via` point 1 are the same point"):
        plan_ground([0, 0, 0], [10, 0, 0], [], via=[[0, 0, 0]])


@pytest.mark.parametrize("plan", [plan_ground, plan_space_via])
def test_a_via_point_within_rounding_of_its_neighbour_is_named(plan):
    with pytest.raises(InvalidParameterError, match=r"`via` point 1 and `goal` are 1e-13 apart") as info:
        plan([0, 0, 0], [10, 0, 0], [], via=[[10, 1e-13, 0]])
    assert info.value.parameter == "via"


def test_enclosed_via_point_is_no_route():
    ring = [Sphere([5 + 3 * math.cos(a), 3 * math.sin(a), 0], 1.2) for a in np.linspace(0, 2 * math.pi, 12, False)]
    with pytest.raises(NoRouteError, match="from `start` to `via` point 1"):
        plan_ground([-5, 0, 0], [15, 0, 0], ring, via=[[5, 0, 0]])


def test_via_off_the_plane_is_moved_onto_it_with_a_note():
    route = plan_ground([0, 0, 1], [10, 0, 1], [], via=[[5, 2, 3]])
    assert any("Via point 1 is +2 off" in n for n in route.notes)
    assert passes_through(np.asarray(route.path.control), np.array([5.0, 2.0, 1.0]))


# ---------------------------------------------------------------------------- turning radius
def test_turn_radius_every_arc_and_every_cubic_keeps_it():
    obs = [Sphere([5, 0.3, 0], 0.5, "cone"), Sphere([9, -0.4, 0], 0.3, "cone2"), Box.aligned([13, -2, -1], [14, 0.5, 1])]
    R = 2.0
    route = plan_ground([0, 0, 0], [20, 0, 0], obs, clearance=0.2, turn_radius=R, via=[[17, 3, 0]])
    arcs = [p for p in route.pieces if p.circle >= 0]
    assert arcs and min(p.radius for p in arcs) >= R
    ctrl = np.asarray(route.path.control)[..., :2]
    assert min(min_curvature_radius(s) for s in ctrl) >= R * (1 - 1e-9)
    assert route.certificate.margin >= 0 and route.turn_radius == R
    assert_g1(np.asarray(route.path.control))
    # without the turning radius the cones' arcs are tighter than R
    loose = plan_ground([0, 0, 0], [20, 0, 0], obs, clearance=0.2, via=[[17, 3, 0]])
    assert min(p.radius for p in loose.pieces if p.circle >= 0) < R


@pytest.mark.parametrize("bad", [-1.0, math.nan, math.inf])
def test_turn_radius_negative_or_not_finite_is_refused(bad):
    with pytest.raises(InvalidParameterError, match="`turn_radius` must be"):
        plan_ground([0, 0, 0], [10, 0, 0], [], turn_radius=bad)


def test_turn_radius_too_wide_for_the_via_point_says_so():
    with pytest.raises(InvalidParameterError, match=r"via point 1 the route turns by 90°.*`turn_radius` 5 needs"):
        plan_ground([0, 0, 0], [3, 3, 0], [], via=[[3, 0, 0]], turn_radius=5.0)


def test_turn_radius_start_inside_the_widened_footprint_names_the_option():
    obs = [Sphere([0, 2, 0], 0.5, "cone")]
    with pytest.raises(InsideObstacleError, match="With `turn_radius` 3 .*'cone'.*the `start` is inside") as info:
        plan_ground([0, 0, 0], [10, 0, 0], obs, clearance=0.2, turn_radius=3.0)
    assert info.value.parameter == "turn_radius"


# ---------------------------------------------------------------------------- 3D
def _box_distance(pts, lo, hi):
    """Exact distance to an axis-aligned box, written out here."""
    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    return np.linalg.norm(np.maximum(np.maximum(lo - pts, pts - hi), 0.0), axis=1)


def test_space_route_through_via_points_is_g1_and_keeps_the_clearance():
    obs = [Sphere([5, 0, 0], 1.5, "a"), Box.aligned([9, -1, -1], [10, 1, 1], "b")]
    via = [[5, 0, 2.6], [9.5, 2.5, 0]]
    route = plan_space_via([0, 0, 0], [14, 0, 0], obs, clearance=0.3, via=via)
    ctrl = np.asarray(route.path.control)
    assert_g1(ctrl, atol=1e-9)
    for v in via:
        assert passes_through(ctrl, np.array(v, float))
    assert route.margin >= 0
    pts = bernstein(ctrl, 400)
    assert float(obs[0].distance(pts).min()) >= 0.3 - 1e-9
    assert float(_box_distance(pts, [9, -1, -1], [10, 1, 1]).min()) >= 0.3 - 1e-9


def test_space_via_point_by_a_box_corner_is_kept_when_outside_the_box():
    # Inside the box's enclosing ball (1.768 < sqrt(3) + 0.1) but 0.354 from the box itself.
    box = Box.aligned([-1, -1, -1], [1, 1, 1], "crate")
    via = [1.25, 1.25, 0.0]
    route = plan_space_via([-6, 0, 0], [6, 0, 0], [box], clearance=0.1, via=[via])
    ctrl = np.asarray(route.path.control)
    assert passes_through(ctrl, np.array(via))
    assert route.margin >= 0
    assert float(_box_distance(bernstein(ctrl, 400), [-1, -1, -1], [1, 1, 1]).min()) >= 0.1 - 1e-9
    with pytest.raises(InsideObstacleError, match=r"`via` point 1 is inside obstacle 0 \('crate'\) grown by 0.5"):
        plan_space_via([-6, 0, 0], [6, 0, 0], [box], clearance=0.5, via=[via])


def test_space_via_inside_a_ball_names_it():
    with pytest.raises(InsideObstacleError, match=r"`via` point 1 is inside obstacle 0 \('a'\)"):
        plan_space_via([0, 0, 0], [10, 0, 0], [Sphere([5, 0, 0], 1.0, "a")], clearance=0.5, via=[[5, 1.2, 0]])


def test_ball_certifier_bounds_below_the_true_distance():
    rng = np.random.default_rng(3)
    for _ in range(50):
        ctrl = rng.normal(size=(1, 4, 3)) * 2
        c = rng.normal(size=(5, 3)) * 3
        r = rng.uniform(0.1, 1.0, 5)
        bound, _ = ball_certifier(c, r, depth=0)(ctrl)
        pts = bernstein(ctrl, 4000)
        true = float((np.linalg.norm(pts[:, None] - c[None], axis=-1) - r).min())
        assert bound <= true + 1e-12


# ---------------------------------------------------------------------------- properties
@st.composite
def fields(draw):
    seed = draw(st.integers(0, 2**32 - 1))
    rng = np.random.default_rng(seed)
    obs: list = [Sphere([*rng.uniform(0, 20, 2), 0.0], rng.uniform(0.3, 1.5)) for _ in range(draw(st.integers(0, 8)))]
    for _ in range(draw(st.integers(0, 2))):  # many-sided hulls: short arcs round their corners
        a = np.linspace(0, 2 * np.pi, 16, endpoint=False)
        c, r = rng.uniform(0, 20, 2), rng.uniform(0.5, 1.5)
        ring = np.c_[c[0] + r * np.cos(a), c[1] + r * np.sin(a)]
        obs.append(Hull(np.concatenate([np.c_[ring, np.full(16, -1.0)], np.c_[ring, np.full(16, 1.0)]])))
    via = [[*rng.uniform(0, 20, 2), 0.0] for _ in range(draw(st.integers(1, 3)))]
    # a clearance > 0: a polygon grown by 0 has corners, and so has a route round it
    return obs, via, draw(st.sampled_from([0.05, 0.2])), draw(st.sampled_from([0.0, 0.5]))


@settings(max_examples=examples(40), deadline=None)
@given(fields())
def test_routes_through_via_points_are_g1_clear_and_pass_through_each(field):
    obs, via, clearance, turn = field
    try:
        route = plan_ground([-2, 10, 0], [22, 10, 0], obs, clearance=clearance, via=via, turn_radius=turn)
    except (InsideObstacleError, NoRouteError, InvalidParameterError):
        return
    ctrl = np.asarray(route.path.control)
    assert_g1(ctrl, atol=1e-8)
    for v in via:
        assert passes_through(ctrl, np.array(v, float), atol=1e-8)
    assert route.certificate.margin >= 0
    pts = bernstein(ctrl, 200)
    for o in obs:
        assert float(o.distance(pts).min()) >= clearance - 1e-9
    if turn:
        assert min(min_curvature_radius(s) for s in ctrl[..., :2]) >= turn * (1 - 1e-9)


def _curved_legs():
    """Two legs in 3D meeting at V = (4, 1, 0.5): the first ends on an S-shaped cubic, the
    second leaves along a curve too."""
    v = np.array([4.0, 1.0, 0.5])
    leg1 = np.array([[[0, 0, 0], [1, 0, 0], [2, 0, 0], [3, 0, 0]],
                     [[3, 0, 0], [4, 0, 0], [3.5, 1.5, 0.5], v]], float)
    leg2 = np.array([[v, v + [0.2, 1.0, 0.0], [6, 3, 1], [7, 2, 1]]], float)
    return v, leg1, leg2


def test_join_legs_with_curved_ends_passes_through_v_g1_and_proven():
    v, leg1, leg2 = _curved_legs()
    # a ball on the joint the legs' halves would make (found by hand): the joint must shrink
    ball = (np.array([[3.73801142, 0.81386659, 0.33125453]]), np.array([0.1]))
    joined = join_legs([leg1, leg2], ball_certifier(*ball))
    ctrl = joined.control
    assert_g1(ctrl)
    assert passes_through(ctrl, v, atol=1e-12)
    np.testing.assert_allclose(ctrl[0, 0], leg1[0, 0], atol=1e-15)
    np.testing.assert_allclose(ctrl[-1, 3], leg2[-1, 3], atol=1e-15)
    # the kept parts lie on the legs: every joint of ctrl outside the joint is a point of a leg
    legs = np.concatenate([bernstein(leg1, 20001), bernstein(leg2, 20001)])
    far = np.linalg.norm(ctrl[:, 0] - v, axis=1) > 0.5
    assert np.linalg.norm(ctrl[far, 0][:, None] - legs[None], axis=-1).min(axis=1).max() < 1e-3
    # the joint (two cubics) keeps out of the ball (sampled), as its certificate says
    assert len(joined.fillets[0]) == 2 and joined.margin >= 0
    half = bernstein(leg1[-1:], 3)[1]  # the last segment's point at t = 1/2
    assert np.linalg.norm(joined.fillets[0][0, 0] - v) < 0.9 * np.linalg.norm(half - v)
    joint = bernstein(joined.fillets[0], 4000)
    assert float((np.linalg.norm(joint - ball[0][0], axis=1) - ball[1][0]).min()) >= 0


def test_join_legs_with_curved_ends_refuses_a_turning_radius():
    v, leg1, leg2 = _curved_legs()
    with pytest.raises(InvalidParameterError, match="reaches or leaves via point 1 along a curve.*`turn_radius` 1"):
        join_legs([leg1, leg2], lambda c: (np.inf, -1), turn_radius=1.0)


@settings(max_examples=examples(8), deadline=None)
@given(st.integers(0, 2**32 - 1), st.integers(1, 2))
def test_space_routes_through_via_points_are_g1_clear_and_pass_through_each(seed, n_via):
    rng = np.random.default_rng(seed)
    obs = [Sphere(rng.uniform(0, 10, 3), rng.uniform(0.3, 1.2)) for _ in range(5)]
    via = [rng.uniform(0, 10, 3) for _ in range(n_via)]
    try:
        route = plan_space_via([-2, 5, 5], [12, 5, 5], obs, clearance=0.2, via=via)
    except (InsideObstacleError, NoRouteError):
        return
    ctrl = np.asarray(route.path.control)
    assert_g1(ctrl, atol=1e-8)
    for v in via:
        assert passes_through(ctrl, v, atol=1e-8)
    assert route.margin >= 0
    pts = bernstein(ctrl, 200)
    for o in obs:
        assert float(o.distance(pts).min()) >= 0.2 - 1e-9
