"""Bézier paths against de Casteljau (an independent evaluation)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from pathglide.core.errors import InvalidParameterError, PathError
from pathglide.core.paths.bezier import BezierPath

import reference as ref

coords = st.floats(-100, 100, allow_nan=False, allow_infinity=False)
controls = st.integers(1, 5).flatmap(lambda m: arrays(np.float64, (m, 4, 3), elements=coords))


def s_curve() -> BezierPath:
    return BezierPath.from_spline(ref.S_CURVE_POINTS, ref.S_CURVE_LEFT, ref.S_CURVE_RIGHT)


def test_from_spline_builds_segments_from_points_and_handles():
    path = s_curve()
    np.testing.assert_array_equal(path.control, ref.s_curve_segments())
    assert path.n_segments == 3
    np.testing.assert_array_equal(path.grid, [0, 1, 2, 3])


def test_cyclic_spline_adds_the_closing_segment():
    p = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0]], float)
    path = BezierPath.from_spline(p, p - 0.1, p + 0.1, cyclic=True)
    assert path.n_segments == 3
    np.testing.assert_array_equal(path.control[2], [p[2], p[2] + 0.1, p[0] - 0.1, p[0]])
    assert path.cyclic


@given(controls, st.lists(st.floats(0, 1), min_size=1, max_size=8))
def test_positions_match_de_casteljau(ctrl, fractions):
    path = BezierPath(ctrl)
    u = np.array(fractions) * path.n_segments
    got = path.evaluate(u)
    want = np.array([ref.point(ctrl, x) for x in u])
    np.testing.assert_allclose(got, want, atol=1e-9 * (1 + np.abs(ctrl).max()))


@given(controls, st.floats(0, 1))
def test_first_derivative_matches_the_hodograph(ctrl, fraction):
    path = BezierPath(ctrl)
    u = fraction * path.n_segments
    i = min(int(u), path.n_segments - 1)
    want = ref.derivative(ctrl[i], u - i)
    np.testing.assert_allclose(path.evaluate(u, 1), want, atol=1e-8 * (1 + np.abs(ctrl).max()))


def test_second_and_third_derivatives_by_central_differences():
    path = s_curve()
    h = 1e-4
    for u in (0.3, 1.5, 2.7):
        d1 = (path.evaluate(u + h, 1) - path.evaluate(u - h, 1)) / (2 * h)
        np.testing.assert_allclose(path.evaluate(u, 2), d1, atol=1e-6)
        d2 = (path.evaluate(u + h, 2) - path.evaluate(u - h, 2)) / (2 * h)
        np.testing.assert_allclose(path.evaluate(u, 3), d2, atol=1e-6)
    assert np.all(path.evaluate(1.5, 4) == 0)


def test_evaluate_keeps_the_shape_of_u_and_clamps():
    path = s_curve()
    assert path.evaluate(0.5).shape == (3,)
    assert path.evaluate(np.zeros((2, 5))).shape == (2, 5, 3)
    np.testing.assert_array_equal(path.evaluate(-1.0), ref.S_CURVE_POINTS[0])
    np.testing.assert_allclose(path.evaluate(99.0), ref.S_CURVE_POINTS[-1])
    np.testing.assert_allclose(path.evaluate(3.0), ref.S_CURVE_POINTS[-1])


def test_polyline_is_exact_with_uniform_speed_per_edge():
    pts = np.array([[0, 0, 0], [3, 0, 0], [3, 4, 0]], float)
    path = BezierPath.from_polyline(pts)
    np.testing.assert_allclose(path.evaluate([0.5, 1.25]), [[1.5, 0, 0], [3, 1, 0]])
    np.testing.assert_allclose(path.speed([0.1, 0.9, 1.3]), [3, 3, 4])


def test_transformed_equals_transforming_points():
    rng = np.random.default_rng(1)
    m = np.eye(4)
    m[:3, :3] = rng.normal(size=(3, 3))
    m[:3, 3] = [1, -2, 3]
    path = s_curve()
    moved = path.transformed(m)
    u = np.linspace(0, 3, 17)
    np.testing.assert_allclose(moved.evaluate(u), path.evaluate(u) @ m[:3, :3].T + m[:3, 3], atol=1e-12)


def test_gaps_between_segments():
    path = s_curve()
    np.testing.assert_array_equal(path.gaps(), [0, 0])


@pytest.mark.parametrize(
    "control, match",
    [
        (np.zeros((0, 4, 3)), "no segments"),
        (np.zeros((2, 3, 3)), r"shape \(m, 4, 3\)"),
        (np.full((1, 4, 3), np.nan), "non-finite"),
        (np.array([[[0, 0, 0], [1, 0, 0], [np.inf, 0, 0], [3, 0, 0]]]), "Segment 0 has a non-finite"),
    ],
)
def test_bad_control_points_are_rejected(control, match):
    with pytest.raises(PathError, match=match):
        BezierPath(control)


def test_single_point_is_rejected():
    with pytest.raises(PathError, match="at least two points, got 1"):
        BezierPath.from_spline(np.zeros((1, 3)), np.zeros((1, 3)), np.zeros((1, 3)))
    with pytest.raises(PathError, match="at least two points"):
        BezierPath.from_polyline(np.zeros((1, 3)))


def test_bad_derivative_order():
    with pytest.raises(InvalidParameterError, match="`n` must be a non-negative integer"):
        s_curve().evaluate(0.5, -1)
