"""Routes in 3D against OMPL (test-only reference, tests/support/ompl_reference.py): on
small random fields that block the straight line, our route is at most 5 % longer than
the better of RRT* and PRM* given 2 s each (the issue asks 5 % of their best in 10 s; a
shorter budget only makes OMPL's routes longer, so the 10 s figures are in
``make bench``, tests/bench/bench_avoid_space.py)."""

from __future__ import annotations

import numpy as np
import pytest
from ompl_reference import available, best_length

from pathglide.core.avoidance import Box, Sphere, plan_space

pytestmark = [pytest.mark.slow, pytest.mark.skipif(not available(), reason="ompl is not installed")]

CLEARANCE = 0.25


def blocked_field(seed, n):
    """``n`` spheres and boxes crowded round the segment from the start to the goal."""
    rng = np.random.default_rng(seed)
    s, g = np.zeros(3), np.array([14.0, 0, 0])
    obs = []
    while len(obs) < n:
        c = np.array([rng.uniform(3, 11), 0, 0]) + rng.normal(size=3) * 1.2
        if len(obs) % 2:
            q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
            ob = Box(c, q, rng.uniform(0.4, 1.2, 3))
        else:
            ob = Sphere(c, rng.uniform(0.7, 1.5))
        if (ob.distance(np.stack([s, g])) > CLEARANCE + 0.5).all():
            obs.append(ob)
    return s, g, obs


@pytest.mark.parametrize("seed", range(3))
def test_within_five_percent_of_ompl_best(seed):
    s, g, obs = blocked_field(seed, 8)
    route = plan_space(s, g, obs, clearance=CLEARANCE)
    ref = best_length(s, g, obs, CLEARANCE, seconds=2.0)
    assert np.isfinite(ref["best"]), ref
    # the field blocks the straight line, so the route has to turn
    line = s + np.linspace(0, 1, 2001)[:, None] * (g - s)
    assert min(float(o.distance(line).min()) for o in obs) < CLEARANCE
    assert route.ratio > 1.005
    assert route.margin >= 0
    assert route.length <= 1.05 * ref["best"], (route.length, ref)
