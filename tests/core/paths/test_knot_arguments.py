"""Knot vectors give the right answer or an error naming the argument (issue #19)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy.interpolate import BSpline

from pathglide.core.errors import InvalidParameterError
from pathglide.core.paths.families import uniform_knots
from pathglide.core.paths.nurbs import blender_knots


def refuses(call, parameter, match):
    with pytest.raises(InvalidParameterError, match=match) as info:
        call()
    assert info.value.parameter == parameter
    assert f"`{parameter}`" in str(info.value)


def test_uniform_knots_with_too_few_control_points_are_refused():
    # was: uniform_knots(2, 3) = [0, 0, 0, 0, -1, -1, -1, -1], decreasing
    refuses(lambda: uniform_knots(2, 3), "n_control", r"at least degree \+ 1 = 4 .* got 2")
    refuses(lambda: uniform_knots(3, 3, clamped=False), "n_control", "at least degree")
    refuses(lambda: uniform_knots(4, 0), "degree", "`degree` must be a whole number at least 1")
    refuses(lambda: uniform_knots(4.5, 2), "n_control", "whole number")
    refuses(lambda: uniform_knots("5", 2), "n_control", "whole number")
    refuses(lambda: uniform_knots(5, 2, clamped="yes"), "clamped", "True or False")


@given(degree=st.integers(1, 6), extra=st.integers(0, 8), clamped=st.booleans())
def test_uniform_knots_are_a_valid_b_spline_basis(degree, extra, clamped):
    """n + d + 1 non-decreasing knots on which scipy's B-spline basis sums to 1 over the drawn range."""
    n = degree + 1 + extra
    t = uniform_knots(n, degree, clamped)
    assert t.shape == (n + degree + 1,)
    assert np.all(np.diff(t) >= 0)
    x = np.linspace(t[degree], t[n], 17)
    basis = BSpline(t, np.eye(n), degree)(x)
    np.testing.assert_allclose(basis.sum(axis=1), 1.0, atol=1e-12)
    if clamped:
        assert np.all(t[: degree + 1] == 0) and np.all(t[-degree - 1:] == n - degree)


def test_blender_knots_refuse_orders_and_counts_blender_cannot_draw():
    # was: blender_knots(5, order=0) returned an array
    refuses(lambda: blender_knots(5, order=0), "order", "`order` must be a whole number at least 2")
    refuses(lambda: blender_knots(5, order=1), "order", "at least 2")
    refuses(lambda: blender_knots(5, order=2.5), "order", "whole number")
    refuses(lambda: blender_knots(1, order=2), "n_points", "`n_points` must be a whole number at least 2")
    refuses(lambda: blender_knots(5, 3, cyclic="no"), "cyclic", "True or False")
    np.testing.assert_array_equal(blender_knots(5.0, np.int64(4), endpoint=np.True_), [0, 0, 0, 0, 1, 2, 2, 2, 2])


@given(n=st.integers(2, 12), order=st.integers(2, 6), cyclic=st.booleans(), endpoint=st.booleans(), bezier=st.booleans())
def test_blender_knots_never_decrease(n, order, cyclic, endpoint, bezier):
    t = blender_knots(n, order, cyclic, endpoint, bezier)
    assert t.shape == (n + order + (order - 1 if cyclic else 0),)
    assert np.all(np.diff(t) >= 0)
