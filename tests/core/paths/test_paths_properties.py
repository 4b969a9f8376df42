"""Properties of every path type (hypothesis): B-splines and NURBS in their convex hulls,
affine maps of paths, finite and continuous just inside every piece.  Strategies:
``tests/support/strategies.py``."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from scipy.optimize import nnls
from strategies import PATH_KINDS, any_paths, clamped_knots, examples, seeds

from pathglide.core.arclength import ArcLength
from pathglide.core.paths.nurbs import BSplinePath, blender_nurbs, check_blender_nurbs


def in_convex_hull(points, x, tol=1e-9):
    """Whether x is a convex combination of ``points`` (k, 3), to ``tol`` of their size:
    non-negative least squares on ``[P^T; 1] lam = [x; 1]``."""
    centre = points.mean(axis=0)
    size = max(float(np.abs(points - centre).max()), 1e-300)
    a = np.vstack([((points - centre) / size).T, np.full(len(points), 1e3)])
    b = np.concatenate([(x - centre) / size, [1e3]])
    _, residual = nnls(a, b)
    return residual <= tol



@settings(max_examples=examples(60))
@given(st.integers(1, 5), st.integers(0, 5), seeds, st.booleans(), st.booleans(), st.booleans())
def test_bspline_and_nurbs_pieces_stay_in_their_local_convex_hull(degree, extra, seed, rational, repeated, uniform):
    """Any degree, knots and positive weights: the curve over knot span j lies in the hull of control points j-d .. j."""
    rng = np.random.default_rng(seed)
    n = degree + 1 + extra
    ctrl = rng.normal(size=(n, 3)) * 5
    knots = np.arange(n + degree + 1, dtype=float) if uniform else clamped_knots(rng, n, degree, repeated)
    weights = rng.uniform(0.1, 10.0, n) if rational else None
    path = BSplinePath(ctrl, knots, degree, weights)
    spans = [j for j in range(degree, n) if knots[j + 1] > knots[j]]
    assert path.n_segments == len(spans)
    for i, j in enumerate(spans):
        for frac in np.linspace(0.0, 1.0, 9):
            x = path.evaluate(i + frac * (1 - 1e-15))
            assert in_convex_hull(ctrl[j - degree : j + 1], x), (i, j, frac)


@settings(max_examples=examples(60))
@given(st.integers(2, 8), st.integers(2, 6), seeds, st.booleans(), st.booleans(), st.booleans(), st.booleans())
def test_blender_nurbs_stay_in_the_convex_hull_of_their_points(n, order, seed, cyclic, endpoint, bezier, rational):
    """Every Blender knot option (cyclic, endpoint, Bézier) and weights: every point of the curve is in the control points' hull."""
    assume(check_blender_nurbs(n, order, cyclic, endpoint, bezier) is None)
    rng = np.random.default_rng(seed)
    pts = rng.normal(size=(n, 3)) * 5
    w = rng.uniform(0.1, 10.0, n) if rational else np.ones(n)
    path = blender_nurbs(pts, w, order, cyclic, endpoint, bezier)
    for u in np.linspace(0.0, path.n_segments, 6 * path.n_segments + 1):
        assert in_convex_hull(pts, path.evaluate(u)), u


@pytest.mark.parametrize("kind", PATH_KINDS)
@settings(max_examples=examples(12))
@given(data=st.data(), seed=seeds,
       fractions=st.lists(st.one_of(st.just(0.0), st.floats(1e-9, 1.0)), min_size=1, max_size=8))  # tiny u: see below
def test_transformed_paths_are_the_transformed_curves(kind, data, seed, fractions):
    """Any path type and any invertible affine map M: M(P)(u) = M P(u), and its derivatives are the linear part times P^(n)(u)."""
    path, _ = data.draw(any_paths(kind))
    rng = np.random.default_rng(seed)
    a = rng.normal(size=(3, 3)) * 2
    assume(abs(np.linalg.det(a)) > 0.1)
    matrix = np.eye(4)
    matrix[:3, :3] = a
    matrix[:3, 3] = rng.normal(size=3) * 10
    moved = path.transformed(matrix)
    assert type(moved) is type(path)
    assert moved.n_segments == path.n_segments
    u = np.array(fractions) * path.n_segments
    scale = 1 + np.abs(path.evaluate(u)).max()
    np.testing.assert_allclose(moved.evaluate(u), path.evaluate(u) @ a.T + matrix[:3, 3], rtol=0, atol=1e-9 * scale * 10)
    for order in (1, 2):
        d = path.evaluate(u, order)
        np.testing.assert_allclose(moved.evaluate(u, order), d @ a.T, rtol=0, atol=1e-8 * (1 + np.abs(d).max()) * 10)
    assert ArcLength(moved).length > 0


def check_finite_and_continuous_near_joints(path, offset, n):
    m = path.n_segments
    joints = np.arange(m, dtype=float)  # each piece's start, approached from inside the piece
    # the drawn offset and a ladder through the whole range of doubles, subnormals included
    offsets = np.concatenate([[offset], 10.0 ** -np.arange(1.0, 324.0), [5e-324]])
    grid = (joints[:, None] + np.linspace(0.0, 1.0, 65)[None, :]).ravel()
    bound = 10.0 * np.linalg.norm(path.evaluate(np.minimum(grid, m), n + 1), axis=-1).max()
    at = path.evaluate(joints, n)
    near = path.evaluate(joints[None, :] + offsets[:, None], n)  # (offsets, joints, 3)
    bad = ~np.isfinite(near).all(axis=(1, 2))
    assert not bad.any(), f"P^({n}) not finite at u = j + {offsets[bad][0]!r}"
    # |P^(n)(j + d) - P^(n)(j)| <= d max |P^(n+1)| on the piece (sampled, with a safety factor)
    gap = np.linalg.norm(near - at[None], axis=-1).max(axis=1)
    assert np.all(gap <= bound * offsets + 1e-9 * (1 + np.abs(at).max()))


@pytest.mark.parametrize("kind", [k for k in PATH_KINDS if k != "lagrange-barycentric"])
@settings(max_examples=examples(15))
@given(data=st.data(), n=st.sampled_from([0, 1, 2]), offset=st.floats(0.0, 1e-3))
def test_paths_are_finite_and_continuous_just_inside_every_piece(kind, data, offset, n):
    """Any path type: P^(n)(j + d) is finite and within Lipschitz reach of P^(n)(j) for every joint j and tiny d >= 0."""
    path, _ = data.draw(any_paths(kind))
    check_finite_and_continuous_near_joints(path, offset, n)


@pytest.mark.filterwarnings("ignore:overflow:RuntimeWarning")
@settings(max_examples=examples(15))
@given(data=st.data(), n=st.sampled_from([0, 1, 2]), offset=st.floats(0.0, 1e-3))
def test_lagrange_paths_are_finite_and_continuous_just_inside_every_piece(data, offset, n):
    """The same for Lagrange paths through 5 to 8 points (the barycentric form): P^(n)(j + d) finite and close to P^(n)(j)."""
    path, _ = data.draw(any_paths("lagrange-barycentric"))
    check_finite_and_continuous_near_joints(path, offset, n)
