"""Piecewise polynomial paths of any degree against de Casteljau."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from pathglide.core.errors import InvalidParameterError, PathError
from pathglide.core.paths.path import PolynomialPath, bernstein_to_power

import reference as ref

coords = st.floats(-20, 20, allow_nan=False, allow_infinity=False)


@given(st.integers(1, 7).flatmap(lambda d: arrays(np.float64, (2, d + 1, 3), elements=coords)), st.floats(0, 1))
def test_any_degree_matches_de_casteljau(ctrl, fraction):
    path = PolynomialPath.from_bezier(ctrl)
    u = fraction * 2
    np.testing.assert_allclose(path.evaluate(u), ref.point(ctrl, u), atol=1e-8 * (1 + np.abs(ctrl).max()))
    i = min(int(u), 1)
    np.testing.assert_allclose(path.evaluate(u, 1), ref.derivative(ctrl[i], u - i), atol=1e-7 * (1 + np.abs(ctrl).max()))


def test_derivatives_beyond_the_degree_vanish_and_pieces_can_be_approached_from_the_left():
    ctrl = np.array([[[0, 0, 0], [1, 2, 0], [2, 0, 0]], [[2, 0, 0], [3, -2, 0], [4, 0, 1]]], float)
    path = PolynomialPath.from_bezier(ctrl)
    assert path.degree == 2
    np.testing.assert_array_equal(path.evaluate(0.3, 3), 0)
    # At the joint u = 1 evaluate() takes the right piece; evaluate_piece reaches the left one.
    np.testing.assert_allclose(path.evaluate(1.0, 1), 2 * (ctrl[1, 1] - ctrl[1, 0]))
    np.testing.assert_allclose(path.evaluate_piece(0, 1.0, 1), 2 * (ctrl[0, 2] - ctrl[0, 1]))


def test_transformed_moves_only_the_constant_term():
    ctrl = np.random.default_rng(0).normal(size=(3, 5, 3))
    path = PolynomialPath.from_bezier(ctrl)
    m = np.eye(4)
    m[:3, :3] = [[0, -1, 0], [1, 0, 0], [0, 0, 2]]
    m[:3, 3] = [5, 6, 7]
    u = np.linspace(0, 3, 13)
    np.testing.assert_allclose(path.transformed(m).evaluate(u), path.evaluate(u) @ m[:3, :3].T + m[:3, 3], atol=1e-12)


def test_bernstein_to_power_of_degree_one():
    np.testing.assert_array_equal(bernstein_to_power(1), [[1, 0], [-1, 1]])


def test_invalid_input():
    with pytest.raises(PathError, match="shape"):
        PolynomialPath(np.zeros((2, 3)))
    with pytest.raises(PathError, match="no segments"):
        PolynomialPath(np.zeros((0, 4, 3)))
    with pytest.raises(PathError, match="non-finite"):
        PolynomialPath(np.full((1, 2, 3), np.inf))
    with pytest.raises(InvalidParameterError, match="non-negative"):
        PolynomialPath(np.zeros((1, 2, 3))).evaluate(0.0, -2)


def test_joined_paths_evaluate_piece_by_piece_and_bridges_are_reported():
    from pathglide.core.paths.bezier import BezierPath
    from pathglide.core.paths.joining import join_paths
    from pathglide.core.paths.nurbs import blender_nurbs

    a = BezierPath.from_polyline(np.array([[0, 0, 0], [1, 0, 0], [2, 0, 0]], float))
    b = blender_nurbs(np.array([[2, 0, 0], [3, 1, 0], [4, 0, 0], [5, 1, 0]], float), np.ones(4), 3, endpoint=True)
    c = BezierPath.from_polyline(np.array([[9, 9, 0], [10, 9, 0]], float))
    joined, gaps = join_paths([a, b, c])
    assert len(gaps) == 1 and gaps[0][0] == 1 and gaps[0][1] == pytest.approx(np.hypot(4, 8))
    assert joined.n_segments == a.n_segments + b.n_segments + 1 + c.n_segments
    np.testing.assert_allclose(joined.evaluate(1.5), a.evaluate(1.5))
    np.testing.assert_allclose(joined.evaluate(2.25), b.evaluate(0.25))
    np.testing.assert_allclose(joined.evaluate(2.25, 1), b.evaluate(0.25, 1))
    np.testing.assert_allclose(joined.evaluate(joined.n_segments - 0.5), [9.5, 9, 0])
    np.testing.assert_allclose(joined.evaluate(np.array([[0.5, 3.0]])).shape, (1, 2, 3))
    single, none = join_paths([a])
    assert single is a and none == []
