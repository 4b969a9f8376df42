"""Properties of arc length (hypothesis): s(u) monotone, u(s(u)) = u, the length between
the chord and the control polygon, similarity and reversal.  Strategies: ``tests/support/strategies.py``."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy import integrate
from strategies import BEZIER_FAMILIES, any_paths, bezier_paths, examples, seeds

from pathglide.core.arclength import ArcLength
from pathglide.core.paths.bezier import BezierPath

import reference as ref


def control_polygon_length(path: BezierPath) -> float:
    return float(np.linalg.norm(np.diff(path.control, axis=1), axis=-1).sum())


def reference_length(path, u0=0.0, u1=None) -> float:
    """Independent length: de Casteljau + quad for Bézier chains, quad of |P'| otherwise."""
    if isinstance(path, BezierPath):
        return ref.length(path.control, u0, u1)
    m = path.n_segments
    u1 = float(m) if u1 is None else u1
    total = 0.0
    for i in range(m):
        a, b = max(u0, i), min(u1, i + 1)
        if b > a:
            total += integrate.quad(lambda u: float(path.speed(u)), a, b, epsabs=1e-13, epsrel=1e-12, limit=200)[0]
    return total



ARC_METHODS = ("auto", "gauss-legendre", "gauss-legendre-adaptive", "table-linear", "table-cubic", "adaptive-subdivision")


@pytest.mark.parametrize("method", ARC_METHODS)
@settings(max_examples=examples(12))
@given(drawn=any_paths())
def test_arc_length_is_monotone_ends_at_the_length_and_inverts(method, drawn):
    """s(0) = 0, s(m) = length (= quad of |P'|), s is non-decreasing, and u(s(u)) = u where |P'(u)| > 0."""
    path, _ = drawn
    tolerance = 1e-10 if method.startswith(("auto", "gauss")) else 1e-6
    table = ArcLength(path, tolerance=tolerance, method=method)
    length = table.length
    want = reference_length(path)
    if method != "gauss-legendre":  # the fixed rule promises no accuracy (its estimate is only reported)
        assert abs(length - want) <= 20 * tolerance * want + 1e-12
    m = path.n_segments
    u = np.linspace(0.0, m, 40 * m + 1)
    s = table.s_of_u(u)
    assert s[0] == 0.0
    assert s[-1] == pytest.approx(length, rel=1e-14, abs=1e-14)
    assert np.all(np.diff(s) >= -1e-12 * length)
    back = table.u_of_s(s)
    speed = path.speed(u)
    moving = speed > 1e-2 * length
    # an error ds in s is an error ds / |P'| in u
    du = np.abs(back - u)[moving] * speed[moving]
    assert du.max(initial=0.0) <= 20 * tolerance * length + 1e-12
    np.testing.assert_allclose(table.s_of_u(back), s, rtol=0, atol=20 * tolerance * length)


@pytest.mark.parametrize("family", BEZIER_FAMILIES)
@settings(max_examples=examples(8))
@given(data=st.data())
def test_bezier_length_lies_between_the_chord_and_the_control_polygon(family, data):
    """|P(m) - P(0)| <= length <= control polygon length; for a polyline, length = polygon length."""
    path, _ = data.draw(bezier_paths(family))
    length = ArcLength(path).length
    chord = float(np.linalg.norm(path.evaluate(float(path.n_segments)) - path.evaluate(0.0)))
    polygon = control_polygon_length(path)
    slack = 1e-10 * polygon
    assert chord - slack <= length <= polygon + slack
    # each segment separately too (the bound is per Bézier segment)
    segs = ArcLength(path).segment_lengths()
    seg_chord = np.linalg.norm(path.control[:, 3] - path.control[:, 0], axis=1)
    seg_polygon = np.linalg.norm(np.diff(path.control, axis=1), axis=-1).sum(axis=1)
    assert np.all(seg_chord - slack <= segs) and np.all(segs <= seg_polygon + slack)
    if family == "polyline":
        assert length == pytest.approx(polygon, rel=1e-12)
        np.testing.assert_allclose(segs, seg_chord, rtol=1e-12)


@settings(max_examples=examples(40))
@given(bezier_paths(), st.floats(0.1, 10.0), seeds, st.lists(st.floats(0, 1), min_size=1, max_size=6))
def test_similarity_scales_the_length_and_reversal_keeps_it(drawn, scale, seed, fractions):
    """L(k R P + c) = k L(P) for a rotation/reflection R; the reversed curve has s_rev(m - u) = L - s(u)."""
    path, _ = drawn
    rng = np.random.default_rng(seed)
    q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    matrix = np.eye(4)
    matrix[:3, :3] = scale * q
    matrix[:3, 3] = rng.normal(size=3) * 20
    table = ArcLength(path)
    moved = ArcLength(BezierPath(path.control @ matrix[:3, :3].T + matrix[:3, 3]))
    assert moved.length == pytest.approx(scale * table.length, rel=1e-9)
    m = path.n_segments
    reverse = ArcLength(BezierPath(path.control[::-1, ::-1]))
    assert reverse.length == pytest.approx(table.length, rel=1e-9)
    u = np.array(fractions) * m
    np.testing.assert_allclose(reverse.s_of_u(m - u), table.length - table.s_of_u(u), atol=1e-9 * table.length)
