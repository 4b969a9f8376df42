"""Exact distances to grown obstacles in 3D (core/avoidance/distance3d.py) against
independent references: dense sampling refined by scipy's bounded scalar minimiser (the
distance along a segment is convex), the obstacles' own point distances, and a
brute-force broad phase."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import minimize_scalar

from pathglide.core.avoidance import Box, Sphere
from pathglide.core.avoidance.distance3d import GrownShapes

GROWTH = 0.3


def field(seed, n=60):
    rng = np.random.default_rng(seed)
    obs = []
    for i in range(n):
        if i % 2:
            obs.append(Sphere(rng.uniform(0, 20, 3), rng.uniform(0.0, 1.0)))
        else:
            q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
            obs.append(Box(rng.uniform(0, 20, 3), q, rng.uniform(0, 1.5, 3)))
    return obs, rng


def true_distance(ob, p):
    return float(ob.distance(np.asarray(p)[None])[0]) - GROWTH


@pytest.mark.parametrize("seed", range(3))
def test_segment_distance_is_exact(seed):
    obs, rng = field(seed)
    centres = np.array([o.centre for o in obs])
    o = rng.integers(0, len(obs), 200)
    a = centres[o] + rng.normal(size=(200, 3)) * 1.5
    b = a + rng.normal(size=(200, 3)) * 3
    b[:10] = a[:10]  # a segment that is a point
    d = GrownShapes(obs, GROWTH).segment_distance(a, b, o)
    for k in range(200):
        f = lambda t, k=k: true_distance(obs[o[k]], a[k] + t * (b[k] - a[k]))  # noqa: E731
        t = np.linspace(0, 1, 201)
        i = int(np.argmin([f(x) for x in t]))
        ref = minimize_scalar(f, bounds=(t[max(i - 1, 0)], t[min(i + 1, 200)]), method="bounded",
                              options={"xatol": 1e-12}).fun
        ref = min(ref, f(t[i]))
        if ref > -GROWTH + 1e-9:  # outside the obstacle's own shape: the exact value
            assert d[k] == pytest.approx(ref, abs=1e-7)
            assert d[k] <= ref + 1e-12
        else:  # through the shape itself: negative (a crossing), not a depth
            assert d[k] < 0


def test_signed_distance_and_push_out():
    obs, rng = field(7)
    shapes = GrownShapes(obs, GROWTH)
    centres = np.array([o.centre for o in obs])
    o = rng.integers(0, len(obs), 500)
    p = centres[o] + rng.normal(size=(500, 3)) * 1.2
    sd = shapes.signed_distance(p, o)
    ref = np.array([true_distance(obs[i], q) for i, q in zip(o, p)])
    outside = ref > -GROWTH
    assert np.allclose(sd[outside], ref[outside], atol=1e-12)
    assert (sd[~outside] <= -GROWTH + 1e-12).all()
    target = np.full(500, 0.05)
    moved = shapes.push_out(p, o, target)
    after = np.array([true_distance(obs[i], q) for i, q in zip(o, moved)])
    assert np.allclose(after[sd < 0.05], 0.05, atol=1e-12)
    assert np.array_equal(moved[sd >= 0.05], p[sd >= 0.05])


@pytest.mark.parametrize("n", [10, 400])  # both the direct and the grid broad phase
def test_broad_phase_finds_every_overlapping_pair(n):
    obs, rng = field(11, n)
    shapes = GrownShapes(obs, GROWTH)
    a = rng.uniform(-2, 22, (300, 3))
    b = a + rng.normal(size=(300, 3)) * rng.choice([0.1, 2.0, 30.0], (300, 1))
    qi, oi = shapes.pairs(a, b, pad=0.2)
    lo, hi = np.minimum(a, b) - 0.2, np.maximum(a, b) + 0.2
    corners = [o.corners() if isinstance(o, Box) else o.centre + np.eye(3) * 0 for o in obs]
    brute = set()
    for k in range(300):
        for j, ob in enumerate(obs):
            if isinstance(ob, Box):
                olo, ohi = corners[j].min(axis=0) - GROWTH, corners[j].max(axis=0) + GROWTH
            else:
                olo, ohi = ob.centre - ob.radius - GROWTH, ob.centre + ob.radius + GROWTH
            if (lo[k] <= ohi + 1e-12).all() and (hi[k] >= olo - 1e-12).all():
                brute.add((k, j))
    found = set(zip(qi.tolist(), oi.tolist()))
    assert brute <= found
    assert len(found - brute) <= 0.001 * len(brute) + 2  # rounding at touching boxes only
    assert np.array_equal(np.lexsort((oi, qi)), np.arange(len(qi)))
