"""Converting paths to cubic Bézier chains (what a Blender Bézier spline can hold)."""

from __future__ import annotations

import numpy as np
import pytest

from pathglide.core.errors import InvalidParameterError
from pathglide.core.paths.bezier import BezierPath
from pathglide.core.paths.conversion import to_cubic_bezier
from pathglide.core.paths.families import bspline, lagrange, natural_cubic
from pathglide.core.paths.nurbs import blender_nurbs
from pathglide.core.paths.path import PolynomialPath

import reference as ref

P = np.array([[0, 0, 0], [2, 1, 0], [4, 0, 1], [5, 3, 0], [7, 2, 2], [9, 0, 0]], float)


def same_curve(a, b, n=41):
    u = np.linspace(0, a.n_segments, n)
    np.testing.assert_allclose(a.evaluate(u), b.evaluate(u), atol=1e-9)


@pytest.mark.parametrize("degree", [1, 2, 3])
def test_low_degree_b_splines_and_polynomials_convert_exactly(degree):
    spline = bspline(P, degree=degree)
    conv = to_cubic_bezier(spline)
    assert conv.exact and conv.max_error == 0
    same_curve(spline, conv.path)
    quad = PolynomialPath.from_bezier(np.random.default_rng(degree).normal(size=(3, degree + 1, 3)))
    same_curve(quad, to_cubic_bezier(quad).path)


def test_bezier_round_trips_through_blender_points():
    path = natural_cubic(P)
    pts, left, right = path.to_spline()
    np.testing.assert_allclose(BezierPath.from_spline(pts, left, right).control, path.control)
    cyc = natural_cubic(P, cyclic=True)
    pts, left, right = cyc.to_spline()
    np.testing.assert_allclose(BezierPath.from_spline(pts, left, right, cyclic=True).control, cyc.control)


@pytest.mark.parametrize("tolerance", [1e-3, 1e-6])
def test_curves_beyond_cubic_are_approximated_within_the_tolerance(tolerance):
    nurbs = blender_nurbs(P, [1, 3, 0.5, 2, 1, 1], order=5, endpoint=True)
    quintic, _ = lagrange(P)
    for path in (nurbs, quintic):
        conv = to_cubic_bezier(path, tolerance=tolerance)
        assert not conv.exact
        size = np.ptp(path.evaluate(np.linspace(0, path.n_segments, 400)), axis=0).max()
        # Check densely, independently of the probes the conversion used.
        dist = ref.distance_to_path(conv.path, path.evaluate(np.linspace(0, path.n_segments, 4001)))
        assert dist.max() < 1.5 * tolerance * size
        assert conv.max_error <= tolerance * size


def test_bad_tolerance():
    with pytest.raises(InvalidParameterError, match="`tolerance` must be positive"):
        to_cubic_bezier(bspline(P), tolerance=0)
