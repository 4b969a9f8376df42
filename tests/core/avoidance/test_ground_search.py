"""The lazy ground search against the exhaustive one, and the footprint grid against
testing every footprint.

The oracle (``tests/support/ground_full_graph.py``) builds every tangent of every pair of
corner circles and searches the whole graph; the lazy search must find a route of the
same length (both are exact) on any field, including those where its first bound on the
length is too small, and say "no route" exactly when the oracle does.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from ground_full_graph import shortest_route_full_graph
from hypothesis import given, settings
from hypothesis import strategies as st
from strategies import examples, seeds

from pathglide.core.avoidance import Box, Sphere, ground
from pathglide.core.avoidance import geometry2d as g2
from pathglide.core.avoidance.ground import shortest_ground_route
from pathglide.core.avoidance.spatial import FootprintGrid


def footprints(obstacles, growth):
    return [f for f in (o.footprint(0.0, growth) for o in obstacles) if f is not None]


def random_field(rng, n, side, box_share):
    obs = []
    for _ in range(n):
        c = rng.uniform(0, side, 2)
        if rng.random() < box_share:
            q = rng.uniform(0, np.pi)
            axes = [[math.cos(q), math.sin(q), 0], [-math.sin(q), math.cos(q), 0], [0, 0, 1]]
            obs.append(Box([*c, 0.0], axes, [*rng.uniform(0.2, 2.0, 2), 1.0]))
        else:
            obs.append(Sphere([*c, 0.0], rng.uniform(0.3, 2.5)))
    return obs


def outside(pts, fps):
    return all(float(f.signed_distance(p).min()) > 1e-9 for f in fps for p in pts)


def same_length(points, fps):
    lazy = shortest_ground_route(points, fps)
    full = shortest_route_full_graph(points, fps)
    assert (lazy is None) == (full is None)
    if lazy is not None:
        assert lazy[1] == pytest.approx(full[1], rel=1e-11, abs=1e-11)
        # the pieces join up from the start to the goal
        pieces = lazy[0]
        assert np.allclose(pieces[0].start, points[0], atol=1e-12) and np.allclose(pieces[-1].end, points[1])
        for a, b in zip(pieces, pieces[1:]):
            assert np.allclose(a.end, b.start, atol=1e-9)
    return lazy


@settings(max_examples=examples(60), deadline=None)
@given(seeds, st.integers(0, 30), st.sampled_from([0.0, 0.5, 1.0]), st.sampled_from([0.0, 0.1, 0.4]))
def test_lazy_search_finds_the_exhaustive_search_length(seed, n, box_share, growth):
    rng = np.random.default_rng(seed)
    fps = footprints(random_field(rng, n, 20.0, box_share), growth)
    points = np.array([[-2.0, rng.uniform(0, 20)], [22.0, rng.uniform(0, 20)]])
    if not outside(points, fps):
        return
    same_length(points, fps)


@pytest.mark.parametrize("seed", range(4))
def test_dense_fields_with_long_detours(seed):
    # crowded (most tangents blocked) and long routes round walls: the first bound on the
    # length (FIRST_EXCESS over the straight distance) is far too small and grows
    route = same_length(*walled_field(seed))
    assert route[1] > 16.0 * (1 + ground.FIRST_EXCESS)


def walled_field(seed):
    rng = np.random.default_rng(100 + seed)
    points = np.array([[0.0, 8.0], [16.0, 8.0]])
    obs = [o for o in random_field(rng, 70, 16.0, 0.5) if outside(points, footprints([o], 0.2))]
    obs += [Box.aligned([7.5, -6.0 + 3 * seed, -1], [8.5, 22.0 - 2 * seed, 1])]  # a wall across the field
    return points, footprints(obs, 0.2)


@pytest.mark.parametrize(("after", "circles"), [(0, 10**6), (0, 1), (0, 40)])
@pytest.mark.parametrize("seed", range(2))
def test_the_search_from_the_goal_gives_the_same_route(monkeypatch, seed, after, circles):
    # after a failed search, one from the goal with no bound: when it finds the route
    # (it is then exact) the route is turned round; when it gives up, the search from
    # the start goes on
    monkeypatch.setattr(ground, "CHECK_AFTER", after)
    monkeypatch.setattr(ground, "CHECK_CIRCLES", circles)
    route = same_length(*walled_field(seed))
    arcs = [p for p in route[0] if p.circle >= 0]
    assert arcs and all(np.allclose(p.centre + p.radius * np.array([math.cos(p.angle0), math.sin(p.angle0)]),
                                    p.start) for p in arcs)
    for p in arcs:
        a1 = p.angle0 + p.turn
        assert np.allclose(p.centre + p.radius * np.array([math.cos(a1), math.sin(a1)]), p.end)


def test_an_enclosed_goal_in_a_large_field_is_proven_so_quickly():
    # the search from the start would explore the whole field outside the ring with ever
    # larger bounds; the one from the goal finds the ring closed
    rng = np.random.default_rng(8)
    side = 8.0 * math.sqrt(200)
    centre = np.array([side / 2, side / 2])
    obs = [o for o in random_field(rng, 200, side, 0.5) if np.linalg.norm(o.centre[:2] - centre) > 12]
    ring = [Sphere([*(centre + 5 * np.array([math.cos(t), math.sin(t)])), 0], 1.2)
            for t in np.linspace(0, 2 * np.pi, 16, False)]
    fps = footprints(obs + ring, 0.3)
    points = np.array([[-3.0, -3.0], centre])
    searches = []
    init = ground._Search.__init__

    def counting(self, *args, **kwargs):
        init(self, *args, **kwargs)
        searches.append(self)

    ground._Search.__init__ = counting
    try:
        assert same_length(points, fps) is None
    finally:
        ground._Search.__init__ = init
    assert searches[-1].max_circles == ground.CHECK_CIRCLES and not searches[-1].gave_up
    assert sum(len(s.done) for s in searches) < 500


def test_an_enclosed_goal_is_found_enclosed_by_both():
    ring = [Sphere([10 + 3 * math.cos(t), 3 * math.sin(t), 0], 0.8) for t in np.linspace(0, 2 * np.pi, 16, False)]
    fps = footprints(ring + random_field(np.random.default_rng(3), 20, 25.0, 0.5), 0.1)
    fps = [f for f in fps if float(f.signed_distance(np.array([10.0, 0.0]))) > 0.1
           and float(f.signed_distance(np.array([-5.0, 0.0]))) > 0.1]
    assert same_length(np.array([[-5.0, 0.0], [10.0, 0.0]]), fps) is None


def test_a_segment_along_a_polygon_edge_and_a_start_on_a_corner_circle():
    # the bitangent of two corners of one box runs along its edge, at exactly rho: it
    # must be kept (the route hugs the edge); and a start on a corner's circle, between
    # the footprint and its planning radius
    box = Box.aligned([4, -1, -1], [8, 1, 1])
    fps = footprints([box], 0.5)
    corner = np.array([4.0, 1.0]) + 0.5 * (1 + 1e-7) * np.array([-math.sqrt(0.5), math.sqrt(0.5)])
    for points in (np.array([[0.0, 0.9], [12.0, 0.9]]), np.array([corner, [12.0, 0.9]])):
        route = same_length(points, fps)
        assert route is not None
        along = [p for p in route[0] if p.circle < 0 and abs(p.start[1] - 1.5) < 1e-4 and abs(p.end[1] - 1.5) < 1e-4]
        assert along and along[0].length == pytest.approx(4.0, abs=1e-6)


def test_the_search_builds_the_tangents_of_few_circles_in_a_large_field():
    # 600 obstacles: the exhaustive graph would hold every pair of ~1 500 corner
    # circles; the lazy search reaches a small share of them
    rng = np.random.default_rng(11)
    side = 8.0 * math.sqrt(600)
    fps = footprints(random_field(rng, 600, side, 0.5), 0.3)
    points = np.array([[-3.0, -3.0], [side + 3, side + 3]])
    reached = []
    run = ground._Search.run

    def counting(self):
        out = run(self)
        reached.append(len(self.done))
        return out

    ground._Search.run = counting
    try:
        route = shortest_ground_route(points, fps)
    finally:
        ground._Search.run = run
    n_circles = sum(len(f.vertices) for f in fps)
    assert route is not None
    assert sum(reached) < 0.2 * n_circles
    assert route[1] < math.dist(*points) * 1.01


@settings(max_examples=examples(40), deadline=None)
@given(seeds, st.integers(1, 80))
def test_grid_segment_test_matches_every_footprint(seed, n):
    rng = np.random.default_rng(seed)
    fps = footprints(random_field(rng, n, 30.0, 0.5), float(rng.choice([0.0, 0.2, 1.0])))
    if not fps:
        return
    verts, count = ground._padded(fps)
    rho = np.array([f.rho for f in fps])
    centre = np.array([f.vertices.mean(axis=0) for f in fps])
    bound = np.array([np.linalg.norm(f.vertices - f.vertices.mean(axis=0), axis=-1).max() for f in fps])
    grid = FootprintGrid(verts, count, rho, centre, bound)
    p0 = rng.uniform(-5, 35, (300, 2))
    p1 = p0 + rng.normal(size=(300, 2)) * rng.choice([0.5, 5.0, 40.0], (300, 1))
    p1[:10] = p0[:10]  # points
    tol = 1e-9
    got = grid.segments_clear(p0, p1, tol)
    d = g2.segment_polygon(p0[:, None], p1[:, None], verts[None], count[None])  # (300, n) every pair
    want = (d >= rho[None] - tol).all(axis=1)
    assert np.array_equal(got, want)
    # skipping a footprint a segment is known to keep its distance from changes nothing else
    skip = np.where(want, -1, np.argmin(d - rho[None], axis=1))
    blocked_twice = ((d < rho[None] - tol).sum(axis=1) > 1)
    assert np.array_equal(grid.segments_clear(p0, p1, tol, (skip,)), want | ~blocked_twice)
