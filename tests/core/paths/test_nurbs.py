"""B-splines and NURBS against scipy.interpolate.BSpline, and Blender's knot vectors."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy.interpolate import BSpline

from pathglide.core.errors import InvalidParameterError, PathError
from pathglide.core.paths.nurbs import BSplinePath, blender_knots, blender_nurbs, check_blender_nurbs

# Worked examples of Blender's knot vectors (n points, order k; cyclic, endpoint, bezier).
KNOTS = [
    (4, 3, (0, 0, 0), [0, 1, 2, 3, 4, 5, 6]),
    (4, 3, (0, 0, 1), [0, 0, 1, 1, 2, 2, 3]),
    (4, 3, (0, 1, 0), [0, 0, 0, 1, 2, 2, 2]),
    (4, 3, (0, 1, 1), [0, 0, 0, 1, 1, 1, 1]),
    (4, 3, (1, 0, 0), [0, 1, 2, 3, 4, 5, 6, 7, 8]),
    (4, 3, (1, 0, 1), [0, 0, 1, 1, 2, 2, 3, 3, 4]),
    (4, 3, (1, 1, 0), [0, 1, 1, 2, 3, 4, 4, 5, 6]),
    (4, 3, (1, 1, 1), [0, 1, 1, 2, 2, 3, 3, 4, 4]),
    (5, 4, (0, 0, 0), [0, 1, 2, 3, 4, 5, 6, 7, 8]),
    (5, 4, (0, 0, 1), [0, 0, 1, 1, 1, 2, 2, 2, 3]),
    (5, 4, (0, 1, 0), [0, 0, 0, 0, 1, 2, 2, 2, 2]),
    (5, 4, (1, 0, 0), [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11]),
    (5, 4, (1, 1, 0), [0, 1, 1, 1, 2, 3, 4, 4, 4, 5, 6, 7]),
]


@pytest.mark.parametrize("n, k, flags, want", KNOTS)
def test_blender_knot_vectors(n, k, flags, want):
    np.testing.assert_array_equal(blender_knots(n, k, *map(bool, flags)), want)


def reference_nurbs(ctrl, knots, degree, weights, x):
    """Independent: numerator and denominator as scipy B-splines."""
    w = np.ones(len(ctrl)) if weights is None else np.asarray(weights)
    num = BSpline(knots, ctrl * w[:, None], degree)(x)
    den = BSpline(knots, w, degree)(x)
    return num / den[:, None]


@given(st.integers(1, 5), st.integers(0, 2**31), st.booleans())
def test_values_and_derivatives_match_scipy(degree, seed, rational):
    rng = np.random.default_rng(seed)
    n = degree + 1 + int(rng.integers(0, 5))
    ctrl = rng.normal(size=(n, 3)) * 5
    inner = np.sort(rng.uniform(0, 1, n - degree - 1))
    knots = np.concatenate([np.zeros(degree + 1), inner, np.ones(degree + 1)])
    weights = rng.uniform(0.3, 3.0, n) if rational else None
    path = BSplinePath(ctrl, knots, degree, weights)
    u = rng.uniform(0, path.n_segments, 20)
    x = path.knot_parameter(u)
    np.testing.assert_allclose(path.evaluate(u), reference_nurbs(ctrl, knots, degree, weights, x), atol=1e-9)
    if not rational:
        seg, _ = path.locate(u)
        width = (path.knot_parameter(seg + 1.0 - 1e-12) - path.knot_parameter(seg.astype(float)))[:, None]
        for order in range(1, degree + 2):
            want = BSpline(knots, ctrl, degree)(x, nu=order) * width**order
            np.testing.assert_allclose(path.evaluate(u, order), want, atol=1e-6 * (1 + np.abs(want).max()))


def test_rational_derivative_by_central_differences():
    rng = np.random.default_rng(7)
    ctrl = rng.normal(size=(6, 3))
    path = blender_nurbs(ctrl, rng.uniform(0.5, 2.0, 6), order=4, endpoint=True)
    assert path.rational
    h = 1e-5
    for u in (0.2, 1.3, 2.7):
        for order in (1, 2):
            fd = (path.evaluate(u + h, order - 1) - path.evaluate(u - h, order - 1)) / (2 * h)
            np.testing.assert_allclose(path.evaluate(u, order), fd, atol=2e-4 * (1 + np.abs(fd).max()))


def test_a_circle_of_rational_quadratics():
    # Nine-point NURBS circle: weights sqrt(2)/2 on the corners, every point at radius 1.
    s = np.sqrt(0.5)
    ctrl = np.array([[1, 0, 0], [1, 1, 0], [0, 1, 0], [-1, 1, 0], [-1, 0, 0], [-1, -1, 0], [0, -1, 0], [1, -1, 0], [1, 0, 0]], float)
    w = np.array([1, s, 1, s, 1, s, 1, s, 1])
    knots = [0, 0, 0, 0.25, 0.25, 0.5, 0.5, 0.75, 0.75, 1, 1, 1]
    path = BSplinePath(ctrl, knots, 2, w)
    pts = path.evaluate(np.linspace(0, path.n_segments, 101))
    np.testing.assert_allclose(np.linalg.norm(pts, axis=1), 1.0, atol=1e-12)


def test_cyclic_spline_closes_smoothly():
    ctrl = np.array([[0, 0, 0], [2, 0, 0], [2, 2, 1], [0, 2, 0], [-1, 1, 0]], float)
    path = blender_nurbs(ctrl, np.ones(5), order=4, cyclic=True)
    assert path.cyclic and path.n_segments == 5
    for order in (0, 1, 2):
        np.testing.assert_allclose(path.evaluate(0.0, order), path.evaluate_piece(4, 1.0, order), atol=1e-9)


def test_transformed_is_exact():
    rng = np.random.default_rng(2)
    path = blender_nurbs(rng.normal(size=(5, 3)), rng.uniform(0.5, 2, 5), order=3)
    m = np.eye(4)
    m[:3, :3] = rng.normal(size=(3, 3))
    m[:3, 3] = [1, 2, 3]
    u = np.linspace(0, path.n_segments, 9)
    np.testing.assert_allclose(path.transformed(m).evaluate(u), path.evaluate(u) @ m[:3, :3].T + m[:3, 3], atol=1e-10)


@pytest.mark.parametrize(
    "n, k, flags, match",
    [
        (3, 4, (0, 0, 0), r"order \(4\) is above its number of points \(3\)"),
        (5, 4, (1, 0, 1), "must be a multiple of order - 1"),
        (4, 4, (0, 0, 1), "must be greater than the order"),
        (1, 2, (0, 0, 0), "at least two"),
    ],
)
def test_splines_blender_would_not_draw_are_refused(n, k, flags, match):
    assert check_blender_nurbs(n, k, *map(bool, flags)) is not None
    with pytest.raises(PathError, match=match):
        blender_nurbs(np.zeros((n, 3)), np.ones(n), k, *map(bool, flags))


def test_bad_input():
    with pytest.raises(PathError, match=r"one positive finite weight per control point \(4\)"):
        blender_nurbs(np.random.default_rng(0).normal(size=(4, 3)), [1, 1], 3)
    with pytest.raises(InvalidParameterError, match="`degree` must be a whole number"):
        BSplinePath(np.zeros((4, 3)), np.arange(8), "a")
    with pytest.raises(PathError, match="non-decreasing"):
        BSplinePath(np.zeros((4, 3)), [0, 0, 1, 0.5, 1, 1, 1], 2)
    with pytest.raises(PathError, match="positive"):
        BSplinePath(np.zeros((3, 3)), [0, 0, 0, 1, 1, 1], 2, weights=[1, 0, 1])
    with pytest.raises(PathError, match="not finite"):
        BSplinePath(np.full((3, 3), np.nan), [0, 0, 0, 1, 1, 1], 2)
    with pytest.raises(PathError, match="at least 3 control points"):
        BSplinePath(np.zeros((2, 3)), [0, 0, 0, 1, 1], 2)
