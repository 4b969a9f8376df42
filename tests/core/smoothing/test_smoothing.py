"""Smoothing measured paths: kernels, end rules, convolution and B-spline approximation.

References are independent of the code under test: the lecture's weights written out
by hand, ``scipy.integrate.quad`` for the convolution integral, ``scipy.ndimage`` for
filtering with given ends, ``scipy.interpolate`` for the least-squares B-splines.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy import integrate, ndimage
from scipy.interpolate import BSpline, make_lsq_spline

from pathglide.core.errors import InvalidParameterError, PathError
from pathglide.core.smoothing import METHODS, SmoothingOptions, smooth_points
from pathglide.core.smoothing.approximation import chord_parameters
from pathglide.core.smoothing.kernels import kernel_weights


def impulse(n: int = 21, at: int = 10) -> np.ndarray:
    p = np.zeros((n, 3))
    p[at] = (1.0, -2.0, 0.5)
    return p


def response(method: str, n: int = 21, at: int = 10, closed: bool = False) -> np.ndarray:
    """Weights that each output point gives the impulse (x column, scaled to 1)."""
    return smooth_points(impulse(n, at), method, closed=closed).points[:, 0]


# ------------------------------------------------------------------ impulse responses
def test_average_impulse_response_is_quarter_half_quarter():
    r = response("average")
    np.testing.assert_allclose(r[9:12], [0.25, 0.5, 0.25], atol=1e-15)
    assert np.count_nonzero(r) == 3


def test_cubic_rule_impulse_response():
    # p'_i = ½(P(½) + p_i), P(½) = (-p_{i-2} + 4p_{i-1} + 4p_{i+1} - p_{i+2})/6
    r = response("cubic")
    np.testing.assert_allclose(r[8:13], np.array([-1, 4, 6, 4, -1]) / 12, atol=1e-15)
    assert np.count_nonzero(r) == 5


def test_cubic_end_rule_weights():
    # p'_1 = ½(P(⅓) + p_1), P(⅓) = p_0/3 + p_2 - p_3/3: weights of p_0..p_3 on p'_1.
    expected = [1 / 6, 1 / 2, 1 / 2, -1 / 6]
    for j, w in enumerate(expected):
        assert smooth_points(impulse(9, j), "cubic").points[1, 0] == pytest.approx(w, abs=1e-15)
        # and mirrored at the other end
        assert smooth_points(impulse(9, 8 - j), "cubic").points[-2, 0] == pytest.approx(w, abs=1e-15)


def test_two_passes_are_the_kernel_convolved_with_itself():
    r = smooth_points(impulse(), "average:passes=2").points[:, 0]
    np.testing.assert_allclose(r[8:13], np.convolve([0.25, 0.5, 0.25], [0.25, 0.5, 0.25]), atol=1e-15)


def test_lecture_tent_weights_one_eighth_three_quarters_one_eighth():
    """The lecture's v = ⅛v1 + ¾v2 + ⅛v3.  Over the linear interpolation of the samples
    it is a tent of radius ¾ (or a box of width 1); a tent of radius 1 gives ⅙ ⅔ ⅙."""
    np.testing.assert_allclose(response("tent:width=0.75")[9:12], [1 / 8, 3 / 4, 1 / 8], atol=1e-15)
    np.testing.assert_allclose(response("box:width=1")[9:12], [1 / 8, 3 / 4, 1 / 8], atol=1e-15)
    np.testing.assert_allclose(response("tent:width=1")[9:12], [1 / 6, 2 / 3, 1 / 6], atol=1e-15)


def _filter(kind: str, width: float):
    if kind == "box":
        return lambda u: (abs(u) <= width / 2) / width, width / 2
    if kind == "tent":
        return lambda u: max(0.0, 1 - abs(u) / width) / width, width
    return lambda u: np.exp(-0.5 * (u / width) ** 2) / (width * np.sqrt(2 * np.pi)), 4 * width


@pytest.mark.parametrize("kind, width", [("box", 1.0), ("box", 3.0), ("box", 4.4), ("tent", 0.5), ("tent", 2.7),
                                         ("gaussian", 0.6), ("gaussian", 2.5)])
def test_weights_are_the_convolution_integral(kind, width):
    """w_k = ∫ g(u) Λ(u - k) du, by adaptive quadrature over the filter's pieces."""
    g, support = _filter(kind, width)
    if kind == "gaussian":
        support = np.inf  # integrate the whole Gaussian; the weights drop only its far tail
    w = kernel_weights(kind, width)
    radius = len(w) // 2
    for k in range(-radius, radius + 1):
        lo, hi = max(k - 1, -support), min(k + 1, support)
        if lo >= hi:
            ref = 0.0
        else:
            pts = [x for x in (k, -width / 2, width / 2, -width, width, 0.0) if lo < x < hi]
            ref = integrate.quad(lambda u, k=k: g(u) * (1 - abs(u - k)), lo, hi, points=pts or None, epsabs=1e-15)[0]
        # the Gaussian's tail past the last weight (beyond 4σ + 1) is cut and renormalised away
        assert w[k + radius] == pytest.approx(ref, abs=1e-12 if kind != "gaussian" else 1e-5 * w.max())
    assert w.sum() == pytest.approx(1.0, abs=1e-14)
    np.testing.assert_allclose(w, w[::-1], atol=1e-16)


# ------------------------------------------------------------- convolution against scipy
def noisy_curve(n: int = 300, seed: int = 0) -> np.ndarray:
    rng = np.random.default_rng(seed)
    t = np.linspace(0, 4 * np.pi, n)
    return np.stack([t, np.sin(t), 0.3 * np.cos(2 * t)], axis=1) + rng.normal(0, 0.05, (n, 3))


@pytest.mark.parametrize("kind, width", [("box", 5.0), ("tent", 3.0), ("gaussian", 8.0), ("gaussian", 70.0)])
@pytest.mark.parametrize("ends, mode", [("clamp", "nearest"), ("reflect", "mirror"), ("extrapolate", None)])
def test_convolution_matches_scipy_ndimage(kind, width, ends, mode):
    p = noisy_curve()
    w = kernel_weights(kind, width)  # the weights are checked above against quad
    got = smooth_points(p, SmoothingOptions(kind, width=width, ends=ends, passes=2)).points
    ref = p
    for _ in range(2):
        if mode is None:
            # point reflection through the end point: numpy's odd reflection
            r = len(w) // 2
            padded = np.pad(ref, ((r, r), (0, 0)), mode="reflect", reflect_type="odd")
            ref = ndimage.convolve1d(padded, w, axis=0, mode="constant")[r:-r]
        else:
            ref = ndimage.convolve1d(ref, w, axis=0, mode=mode)
    np.testing.assert_allclose(got, ref, atol=1e-12)


def test_closed_paths_wrap_like_scipy():
    p = noisy_curve(120)
    for method, w in (("gaussian:width=3", kernel_weights("gaussian", 3.0)), ("average", [0.25, 0.5, 0.25])):
        got = smooth_points(p, method, closed=True).points
        np.testing.assert_allclose(got, ndimage.convolve1d(p, w, axis=0, mode="wrap"), atol=1e-12)
    got = smooth_points(p, "cubic", closed=True).points
    np.testing.assert_allclose(got, ndimage.convolve1d(p, np.array([-1, 4, 6, 4, -1]) / 12, axis=0, mode="wrap"), atol=1e-12)


def test_gaussian_of_large_sigma_agrees_with_gaussian_filter1d_for_smooth_data():
    """For data that varies slowly against the sample step, filtering the linear
    interpolation and sampling the Gaussian (scipy) agree to O(1/σ²)."""
    t = np.linspace(0, 1, 4000)
    p = np.stack([np.sin(3 * t), t**2, np.cos(t)], axis=1)
    got = smooth_points(p, "gaussian:width=40,ends=reflect").points
    ref = ndimage.gaussian_filter1d(p, 40, axis=0, mode="mirror", truncate=4.0)
    np.testing.assert_allclose(got, ref, atol=1e-5)


# ------------------------------------------------------------------ shape-keeping rules
@pytest.mark.parametrize("method", ["average", "cubic", "box:width=4", "tent:width=3", "gaussian:width=3", "cubic:ends=extrapolate"])
def test_evenly_spaced_straight_lines_do_not_move(method):
    t = np.linspace(-3, 5, 40)[:, None]
    p = np.array([1.0, 2.0, -0.5]) + t * np.array([0.3, -1.0, 2.0])
    r = smooth_points(p, method)
    np.testing.assert_allclose(r.points, p, atol=1e-12)
    assert r.max_moved < 1e-12


def test_cubic_rule_leaves_cubic_data_unchanged_inside_and_quadratic_data_everywhere():
    i = np.arange(30, dtype=float)
    cubic = np.stack([0.01 * i**3 - i, 0.2 * i**2, -0.003 * i**3 + 0.1 * i**2 + 1], axis=1)
    r = smooth_points(cubic, "cubic:passes=3")
    np.testing.assert_allclose(r.points[6:-6], cubic[6:-6], atol=1e-9)
    quadratic = np.stack([i**2, 3 * i - 0.5 * i**2, np.ones_like(i)], axis=1)
    for ends in ("keep", "extrapolate", "follow"):
        np.testing.assert_allclose(smooth_points(quadratic, f"cubic:ends={ends}").points, quadratic, atol=1e-9)


def test_cubic_end_rules():
    p = noisy_curve(40)
    keep = smooth_points(p, "cubic").points
    ext = smooth_points(p, "cubic:ends=extrapolate").points
    follow = smooth_points(p, "cubic:ends=follow").points
    np.testing.assert_allclose(ext[1:-1], keep[1:-1], atol=0)
    np.testing.assert_allclose(follow[1:-1], keep[1:-1], atol=0)
    # the lecture's p'_0 = p_3 + 3(p_1 - p_2), from the points as given
    np.testing.assert_allclose(ext[0], p[3] + 3 * (p[1] - p[2]), atol=1e-12)
    np.testing.assert_allclose(ext[-1], p[-4] + 3 * (p[-2] - p[-3]), atol=1e-12)
    # the same parabola through the smoothed points
    np.testing.assert_allclose(follow[0], keep[3] + 3 * (keep[1] - keep[2]), atol=1e-12)
    np.testing.assert_allclose(follow[-1], keep[-4] + 3 * (keep[-2] - keep[-3]), atol=1e-12)
    np.testing.assert_array_equal(keep[[0, -1]], p[[0, -1]])


finite = st.floats(-100, 100, allow_nan=False, allow_infinity=False)


@given(st.lists(st.floats(-50, 50), min_size=6, max_size=40), st.tuples(finite, finite, finite),
       st.sampled_from(["average:passes=2", "cubic", "box:width=2.5", "tent", "gaussian:width=1.5,ends=clamp",
                        "gaussian:ends=reflect", "bspline:points=4,degree=2"]))
def test_points_on_a_line_stay_on_it(offsets, direction, method):
    """Any spacing: every rule is an affine combination, so collinear stays collinear."""
    d = np.array(direction)
    if np.linalg.norm(d) < 1e-3 or np.ptp(offsets) < 1e-3:
        return
    d = d / np.linalg.norm(d)
    p = np.array([1.0, -2.0, 3.0]) + np.array(offsets)[:, None] * d
    out = smooth_points(p, method).points - np.array([1.0, -2.0, 3.0])
    off_line = out - (out @ d)[:, None] * d
    assert np.abs(off_line).max() < 1e-9 * max(1.0, np.abs(offsets).max())


@given(st.integers(3, 60), st.integers(0, 2**31))
def test_averaging_a_loop_never_roughens_it(n, seed):
    """Its frequency response (1 + cos ω)/2 lies in [0, 1]: second differences shrink."""
    p = np.random.default_rng(seed).normal(size=(n, 3))
    out = smooth_points(p, "average", closed=True).points

    def rough(q):
        return float(np.sum((np.roll(q, 1, 0) - 2 * q + np.roll(q, -1, 0)) ** 2))

    assert rough(out) <= rough(p) * (1 + 1e-12) + 1e-24
    np.testing.assert_allclose(out.mean(axis=0), p.mean(axis=0), atol=1e-12)


@given(st.sampled_from(METHODS), st.integers(0, 2**31))
def test_smoothing_commutes_with_rigid_motions(method, seed):
    rng = np.random.default_rng(seed)
    p = np.cumsum(rng.normal(size=(50, 3)), axis=0)
    q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    shift = rng.normal(size=3) * 10
    a = smooth_points(p, method).points @ q.T + shift
    b = smooth_points(p @ q.T + shift, method).points
    np.testing.assert_allclose(a, b, atol=1e-8 * (1 + np.abs(p).max()))


def test_moved_distances_are_reported():
    p = noisy_curve(80)
    r = smooth_points(p, "gaussian:width=3")
    d = np.sqrt(((r.points - p) ** 2).sum(axis=1))
    assert r.max_moved == pytest.approx(d.max(), rel=1e-14)
    assert r.rms_moved == pytest.approx(np.sqrt((d**2).mean()), rel=1e-14)
    assert f"{r.max_moved:.4g}" in r.summary()


# ---------------------------------------------------------------- B-spline approximation
@pytest.mark.parametrize("m, degree", [(12, 3), (30, 2), (8, 5), (20, 1)])
def test_bspline_matches_make_lsq_spline(m, degree):
    p = noisy_curve(400, seed=3)
    r = smooth_points(p, SmoothingOptions("bspline", points=m, degree=degree))
    x = chord_parameters(p, closed=False)
    k = degree + 1
    knots = np.concatenate([np.full(k, x[0]), np.linspace(x[0], x[-1], m - k + 2)[1:-1], np.full(k, x[-1])])
    ref = make_lsq_spline(x, p, knots, k=degree)
    np.testing.assert_allclose(r.curve.knots, knots, atol=1e-12)
    np.testing.assert_allclose(r.points, ref(x), atol=1e-9)
    # the curve itself, sampled on each of its pieces
    grid = np.linspace(0, r.curve.n_segments, 97)
    inner = np.unique(knots)
    xs = inner[np.minimum(grid.astype(int), len(inner) - 2)] + (grid % 1) * np.diff(inner)[np.minimum(grid.astype(int), len(inner) - 2)]
    xs[-1] = x[-1]
    np.testing.assert_allclose(r.curve.evaluate(grid), ref(xs), atol=1e-9)


def test_bspline_with_times_is_parameterised_by_them():
    p = noisy_curve(200, seed=4)
    times = np.sort(np.random.default_rng(5).uniform(0, 10, 200))
    r = smooth_points(p, "bspline:points=15", times=times)
    knots = np.concatenate([np.full(4, times[0]), np.linspace(times[0], times[-1], 13)[1:-1], np.full(4, times[-1])])
    np.testing.assert_allclose(r.points, make_lsq_spline(times, p, knots, k=3)(times), atol=1e-9)


def test_closed_bspline_is_the_periodic_least_squares_fit():
    n, m, d = 150, 11, 3
    a = np.linspace(0, 2 * np.pi, n, endpoint=False)
    rng = np.random.default_rng(6)
    p = np.stack([3 * np.cos(a), 2 * np.sin(a), 0.2 * np.sin(3 * a)], axis=1) + rng.normal(0, 0.03, (n, 3))
    r = smooth_points(p, SmoothingOptions("bspline", points=m, degree=d), closed=True)
    # Reference: scipy's design matrix on uniform knots, columns of wrapped points summed.
    x = chord_parameters(p, closed=True)
    xs = d + x[:-1] / x[-1] * m
    knots = np.arange(m + 2 * d + 1, dtype=float)
    full = BSpline.design_matrix(xs, knots, d).toarray()
    design = np.zeros((n, m))
    for j in range(full.shape[1]):
        design[:, j % m] += full[:, j]
    control = np.linalg.lstsq(design, p, rcond=None)[0]
    np.testing.assert_allclose(r.points, design @ control, atol=1e-9)
    # it closes smoothly: position and two derivatives agree across the seam
    for order in range(3):
        np.testing.assert_allclose(r.curve.evaluate(0.0, order), r.curve.evaluate(float(r.curve.n_segments), order), atol=1e-9)


def test_repeated_points_are_handled():
    p = np.repeat(noisy_curve(60), 2, axis=0)  # every point twice (a paused GPS logger)
    for method in METHODS:
        r = smooth_points(p, method)
        assert np.isfinite(r.points).all()
    with pytest.raises(InvalidParameterError, match=r"`points` \(100\) is more than the 60 distinct points"):
        smooth_points(p, "bspline:points=100")


# --------------------------------------------------------------------------- bad input
@pytest.mark.parametrize("method, n, message", [
    ("average", 2, "'average' smoothing needs at least 3 points, got 2"),
    ("cubic", 4, "'cubic' smoothing needs at least 5 points, got 4"),
    ("bspline:degree=4", 4, "needs at least 5 points"),
    ("gaussian", 1, "needs at least 2 points"),
])
def test_too_few_points(method, n, message):
    with pytest.raises(PathError, match=message):
        smooth_points(noisy_curve(10)[:n], method)


def test_nan_rows_are_named():
    p = noisy_curve(20)
    p[7, 1] = np.nan
    with pytest.raises(PathError, match="Point 7 of `points` is not finite"):
        smooth_points(p, "average")


@pytest.mark.parametrize("text, message", [
    ("box:width=0", "`width` must be positive"),
    ("tent:width=-1", "`width` must be positive"),
    ("gaussian:width=nan", "`width` must be finite"),
    ("gaussian:width=20", r"`width` 20 is wider than the data \(10 points span 9 sample steps\)"),
    ("gaussian:width=wide", "`width` must be a number"),
    ("gausian", "did you mean 'gaussian'"),
    ("average:width=3", "'average' takes no 'width'"),
    ("cubic:ends=clamp", "`ends` of 'cubic' must be one of keep, extrapolate, follow"),
    ("box:ends=mirror", "`ends` of 'box' must be one of clamp, reflect, extrapolate"),
    ("average:passes=0", "`passes` must be a whole number"),
    ("average:passes=1.5", "`passes` must be a whole number"),
    ("bspline:points=2", r"`points` \(2\) must be at least degree \+ 1 \(4\)"),
    ("bspline:degree=12", "`degree` must be a whole number from 1 to 9"),
    ("tent:sigma=2", "unknown parameter 'sigma'"),
])
def test_bad_parameters_are_named(text, message):
    with pytest.raises(InvalidParameterError, match=message):
        smooth_points(noisy_curve(10), text)


def test_all_points_equal_cannot_be_approximated():
    with pytest.raises(InvalidParameterError, match="at the same place"):
        smooth_points(np.ones((10, 3)), "bspline:points=4")
    # the averaging rules leave them where they are
    np.testing.assert_allclose(smooth_points(np.ones((10, 3)), "gaussian:width=2").points, 1.0, atol=1e-15)


def test_a_gap_in_the_data_is_reported():
    p = np.concatenate([noisy_curve(50), noisy_curve(50) + [1000.0, 0, 0]])
    with pytest.raises(InvalidParameterError, match="a gap in the data"):
        smooth_points(p, "bspline:points=40")


def test_text_round_trip():
    for text in ("average:passes=3", "cubic:passes=1,ends=extrapolate", "gaussian:passes=2,width=8,ends=reflect",
                 "bspline:points=12,degree=2", "tent:passes=1,width=1.5,ends=clamp"):
        opts = SmoothingOptions.from_text(text)
        assert opts.to_text() == text
        assert SmoothingOptions.from_text(opts.to_text()) == opts


def test_loops_span_one_more_step_and_repeated_times_are_named():
    a = np.linspace(0, 2 * np.pi, 3, endpoint=False)
    loop = np.stack([np.cos(a), np.sin(a), 0 * a], axis=1)
    np.testing.assert_allclose(smooth_points(loop, "box:width=3", closed=True).points.mean(axis=0), 0, atol=1e-12)
    with pytest.raises(InvalidParameterError, match="wider than the data"):
        smooth_points(loop, "box:width=3")
    with pytest.raises(InvalidParameterError, match="The times do not advance"):
        smooth_points(noisy_curve(10), "bspline:points=4", times=np.ones(10))


def test_closing_repeat_is_dropped():
    a = np.linspace(0, 2 * np.pi, 30)
    p = np.stack([np.cos(a), np.sin(a), 0 * a], axis=1)
    p[-1] = p[0]
    r = smooth_points(p, "average", closed=True)
    assert len(r.points) == 29
    assert "dropped" in r.messages[0].text


# ------------------------------------------------------------------------- CSV of points
def test_csv_points_with_and_without_times_and_headers():
    from pathglide.core.tables import parse_points

    t, p = parse_points("1,2,3\n4,5,6\n")
    assert t is None and p.tolist() == [[1, 2, 3], [4, 5, 6]]
    t, p = parse_points("# drone log\n0;1;2;3\n0.5;4;5;6\n")
    assert t.tolist() == [0, 0.5] and p.tolist() == [[1, 2, 3], [4, 5, 6]]
    t, p = parse_points("Z,X,T,Y\n3,1,0,2\n6,4,1,5\n")
    assert t.tolist() == [0, 1] and p.tolist() == [[1, 2, 3], [4, 5, 6]]


@pytest.mark.parametrize("text, message", [
    ("1,2,3\n4,x,6\n", "track.csv: line 2: y = 'x' is not a number"),
    ("1,2,3\n4,nan,6\n", "track.csv: line 2: y = 'nan' is not finite"),
    ("0,1,2,3\n1,4,5\n", "track.csv: line 2: no value for 'z'"),
    ("1,2,3\n4,5,6,7\n", "track.csv: line 2: 4 fields, expected at most 3"),
    ("1,2\n", "the first row has 2 fields; expected x,y,z or t,x,y,z"),
    ("", "no rows of numbers"),
    ("t,x,y,z\n1,0,0,0\n0,1,1,1\n", "t = 0 comes before the row above it"),
    ("x,y,w\n1,2,3\n", "unknown column 'w'"),
])
def test_bad_csv_points_give_the_line(text, message):
    from pathglide.core.errors import SpecError
    from pathglide.core.tables import parse_points

    with pytest.raises(SpecError, match=message):
        parse_points(text, "track.csv")
