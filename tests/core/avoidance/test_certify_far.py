"""The certificate's shortcut for footprints far from a piece: bounded by the gap between
bounding discs, never measured; it must not change what is proven near the route."""

from __future__ import annotations

import numpy as np

from pathglide.core.avoidance import Sphere, plan_ground
from pathglide.core.avoidance.certify import bezier_controls, certify
from pathglide.core.avoidance.ground import Piece, _padded
from pathglide.core.avoidance.shapes import Footprint


def test_far_footprints_change_nothing_that_is_proven():
    rng = np.random.default_rng(5)
    obs = [Sphere([*rng.uniform(0, 20, 2), 0.0], rng.uniform(0.5, 2)) for _ in range(15)]
    route = plan_ground([-3, -3, 0], [23, 23, 0], obs, clearance=0.3)
    ctrl = route.path.control[..., :2]
    near = route.footprints
    far = [Footprint(rng.uniform(0, 20, (1, 2)) + [200.0, 0.0], 0.3) for _ in range(300)]
    fps = near + far
    a = certify(ctrl, *_padded(near), np.array([f.rho for f in near]))
    b = certify(ctrl, *_padded(fps), np.array([f.rho for f in fps]))
    assert b.margin == a.margin and b.obstacle == a.obstacle and np.array_equal(b.where, a.where)
    assert 0 <= b.margin < 1e-5


def test_a_route_far_from_everything_is_bounded_by_the_gap():
    ctrl = bezier_controls([Piece(np.array([0.0, 0.0]), np.array([10.0, 0.0]))])
    verts, count = _padded([Footprint(np.array([[5.0, 30.0]]), 1.0)])
    cert = certify(ctrl, verts, count, np.array([1.0]))
    exact = 30.0 - 1.0
    assert 0 < cert.margin <= exact  # a proof: no more than the true margin
    assert cert.margin >= exact - 5.0 - 1e-12  # the gap of the discs (the line's half-length)
    # and a footprint the line crosses is still caught, whatever else is far
    verts, count = _padded([Footprint(np.array([[5.0, 30.0]]), 1.0), Footprint(np.array([[5.0, 0.5]]), 1.0)])
    assert certify(ctrl, verts, count, np.array([1.0, 1.0])).margin <= -0.5 + 1e-12
