"""Arc length against scipy.integrate.quad on an independent evaluation."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from pathglide.core.arclength import ArcLength
from pathglide.core.errors import InvalidParameterError, PathError
from pathglide.core.paths.bezier import BezierPath

import reference as ref


def s_curve() -> BezierPath:
    return BezierPath.from_spline(ref.S_CURVE_POINTS, ref.S_CURVE_LEFT, ref.S_CURVE_RIGHT)


def test_s_curve_length_matches_the_published_value():
    table = ArcLength(s_curve())
    assert table.length == pytest.approx(ref.S_CURVE_LENGTH, rel=1e-12)
    assert table.error_estimate < 1e-10 * table.length


def test_segment_lengths_match_quadrature():
    segs = ref.s_curve_segments()
    table = ArcLength(BezierPath(segs))
    want = [ref.length(segs[i : i + 1]) for i in range(3)]
    np.testing.assert_allclose(table.segment_lengths(), want, rtol=1e-11)


def test_every_joint_is_a_knot():
    table = ArcLength(s_curve())
    assert set(np.arange(4.0)) <= set(table.knots.tolist())


def test_s_of_u_matches_quadrature():
    segs = ref.s_curve_segments()
    table = ArcLength(BezierPath(segs))
    u = np.array([0.0, 0.013, 0.5, 0.99, 1.0, 1.37, 2.0, 2.5, 2.999, 3.0])
    want = [ref.length(segs, 0.0, x) for x in u]
    np.testing.assert_allclose(table.s_of_u(u), want, rtol=0, atol=1e-10 * ref.S_CURVE_LENGTH)


def test_u_of_s_matches_root_finding_on_quadrature():
    segs = ref.s_curve_segments()
    table = ArcLength(BezierPath(segs))
    s = np.array([0.0, 1.0, 5.5, 9.3, 17.0, ref.S_CURVE_LENGTH])
    want = [ref.u_at_length(segs, x) for x in s]
    np.testing.assert_allclose(table.u_of_s(s), want, atol=1e-9)


def test_straight_line_with_uneven_handles_has_its_chord_length():
    # Handles on the line but bunched: speed varies, length does not.
    ctrl = np.array([[[0, 0, 0], [0.1, 0, 0], [0.2, 0, 0], [5, 0, 0]]], float)
    table = ArcLength(BezierPath(ctrl))
    assert table.length == pytest.approx(5.0, rel=1e-13)
    u = table.u_of_s(np.linspace(0, 5, 11))
    np.testing.assert_allclose(BezierPath(ctrl).evaluate(u)[:, 0], np.linspace(0, 5, 11), atol=1e-9)


coords = st.floats(-50, 50, allow_nan=False, allow_infinity=False)


@given(arrays(np.float64, (2, 4, 3), elements=coords), st.lists(st.floats(0, 1), min_size=1, max_size=10))
def test_u_of_s_inverts_s_of_u(ctrl, fractions):
    path = BezierPath(ctrl)
    try:
        table = ArcLength(path)
    except PathError:
        return  # every control point equal: zero length, tested separately
    s = np.array(fractions) * table.length
    u = table.u_of_s(s)
    assert np.all((u >= 0) & (u <= 2))
    np.testing.assert_allclose(table.s_of_u(u), s, atol=1e-9 * table.length)


@given(arrays(np.float64, (3, 4, 3), elements=coords))
def test_s_of_u_is_monotone(ctrl):
    try:
        table = ArcLength(BezierPath(ctrl))
    except PathError:
        return
    s = table.s_of_u(np.linspace(0, 3, 301))
    assert np.all(np.diff(s) >= -1e-12 * table.length)
    assert s[0] == 0 and s[-1] == pytest.approx(table.length)


def test_coincident_control_points_do_not_divide_by_zero():
    # A zero-length middle segment and a handle on its knot (speed 0 at the joint).
    p = np.array([[0, 0, 0], [1, 0, 0], [1, 0, 0], [2, 1, 0]], float)
    hl = np.array([[0, 0, 0], [1, 0, 0], [1, 0, 0], [1.5, 1, 0]], float)
    hr = np.array([[0.5, 0, 0], [1, 0, 0], [1, 0, 0], [2, 1, 0]], float)
    path = BezierPath.from_spline(p, hl, hr)
    table = ArcLength(path)
    s = np.linspace(0, table.length, 101)
    with np.errstate(all="raise"):
        u = table.u_of_s(s)
    assert np.isfinite(u).all()
    np.testing.assert_allclose(table.s_of_u(u), s, atol=1e-9 * table.length)
    assert table.segment_lengths()[1] == 0.0


def test_cusp_is_measured_correctly():
    # P'(1/2) = 0 for this planar cubic: a cusp.
    ctrl = np.array([[[0, 0, 0], [2, 2, 0], [-1, 2, 0], [1, 0, 0]]], float)
    segs = ctrl
    table = ArcLength(BezierPath(ctrl))
    assert table.length == pytest.approx(ref.length(segs), rel=1e-9)


def test_zero_length_path_is_rejected():
    with pytest.raises(PathError, match="zero length"):
        ArcLength(BezierPath(np.ones((2, 4, 3))))


@pytest.mark.parametrize("tol", [0, -1e-3, float("nan"), float("inf"), "1e-3"])
def test_bad_tolerance_is_rejected(tol):
    with pytest.raises(InvalidParameterError, match="`tolerance` must be a positive number"):
        ArcLength(s_curve(), tolerance=tol)


def test_bad_order_is_rejected():
    with pytest.raises(InvalidParameterError, match="`order` must be a whole number from 2 to 100"):
        ArcLength(s_curve(), order=1)
    with pytest.raises(InvalidParameterError, match="`order` must be a whole number"):
        ArcLength(s_curve(), method="gauss-legendre", order="a")


def test_options_a_method_does_not_take_are_named():
    with pytest.raises(InvalidParameterError, match="'auto' has no option `foo`"):
        ArcLength(s_curve(), foo=1)
    with pytest.raises(InvalidParameterError, match="'closed-form' has no option `samples`; it takes no options"):
        ArcLength(s_curve(), method="closed-form", samples=4)


@pytest.mark.parametrize("method", ["auto", "table-linear", "adaptive-subdivision"])
def test_nan_queries_are_refused_by_name(method):
    table = ArcLength(s_curve(), tolerance=1e-6, method=method)
    with pytest.raises(InvalidParameterError, match=r"`s` is NaN \(at index 1\)"):
        table.u_of_s([1.0, np.nan])
    with pytest.raises(InvalidParameterError, match="`u` is NaN"):
        table.s_of_u(np.nan)
    with pytest.raises(InvalidParameterError, match="`u` is NaN"):
        s_curve().evaluate(np.nan)


def test_queries_outside_the_range_are_clamped():
    table = ArcLength(s_curve())
    assert table.u_of_s(-5.0) == 0.0
    assert table.u_of_s(1e9) == pytest.approx(3.0)
    assert table.s_of_u(7.0) == pytest.approx(table.length)


# ---------------------------------------------------------------------------- methods
from pathglide.core.arclength import METHODS, Tabulated  # noqa: E402
from pathglide.core.paths.path import PolynomialPath  # noqa: E402

NUMERIC = [m for m in METHODS if m not in ("auto", "closed-form")]


@pytest.mark.parametrize("method", NUMERIC)
@pytest.mark.parametrize("tolerance", [1e-4, 1e-8])
def test_every_method_meets_its_tolerance_on_the_s_curve(method, tolerance):
    table = ArcLength(s_curve(), tolerance=tolerance, method=method)
    assert table.method == method
    err = abs(table.length - ref.S_CURVE_LENGTH)
    if method == "gauss-legendre":
        # A fixed rule does not adapt; its own estimate must be honest instead.
        assert err <= max(10 * table.error_estimate, 1e-12)
    else:
        assert err <= tolerance * ref.S_CURVE_LENGTH
    s = np.linspace(0, table.length, 97)
    np.testing.assert_allclose(table.s_of_u(table.u_of_s(s)), s, atol=tolerance * table.length)


TABLES = ["table-linear", "table-cubic", "adaptive-subdivision"]


@pytest.mark.parametrize("method", TABLES)
def test_tables_account_for_interpolating_where_the_speed_varies(method):
    # P(t) = (t^3, 0, 0): every chord is exact, so only interpolating s(u) = u^3
    # between entries can err -- by far more than the tolerance if it is not checked.
    path = BezierPath(np.array([[[0, 0, 0], [0, 0, 0], [0, 0, 0], [1, 0, 0]]], float))
    table = ArcLength(path, tolerance=1e-6, method=method)
    u = np.linspace(0.0, 1.0, 20001)
    err = np.abs(table.s_of_u(u) - u**3).max()
    assert err <= 1e-6
    assert err <= 2.0 * table.error_estimate  # the estimate is honest, not just small
    s = np.linspace(0.0, 1.0, 20001)
    assert np.abs(table.u_of_s(s) ** 3 - s).max() <= 1e-6


@pytest.mark.parametrize("method", TABLES)
def test_tables_meet_the_tolerance_along_a_curve_of_varying_speed(method):
    segs = np.array([[[0, 0, 0], [0.05, 0, 0], [0.1, 0.05, 0], [3, 1, 0]],
                     [[3, 1, 0], [5, 1.6, 0], [5, 4, 1], [4.9, 4, 1]]], float)
    table = ArcLength(BezierPath(segs), tolerance=1e-6, method=method)
    u = np.linspace(0.0, 2.0, 41)
    want = np.array([ref.length(segs, 0.0, x) for x in u])
    np.testing.assert_allclose(table.s_of_u(u), want, rtol=0, atol=1e-6 * want[-1])


@pytest.mark.parametrize("samples", [7, 49, 100])
def test_fixed_size_tables_put_every_joint_on_a_knot(samples):
    # linspace(0, m, m * n + 1) misses joints by rounding for some n (49 of 7 segments).
    pts = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [2, 1, 0], [2, 2, 0], [3, 2, 0], [3, 3, 0], [4, 3, 0]], float)
    table = ArcLength(BezierPath.from_polyline(pts), tolerance=1e-6, method="table-linear", samples=samples)
    assert set(np.arange(8.0)) <= set(table.knots.tolist())
    np.testing.assert_allclose(table.segment_lengths(), np.ones(7), rtol=1e-12)


@pytest.mark.parametrize("inverse", ["hybrid", "newton", "secant", "bisection"])
@pytest.mark.parametrize("method", ["gauss-legendre-adaptive", "table-cubic", "closed-form"])
def test_every_inverse_solves_to_the_tolerance(inverse, method):
    path = s_curve() if method != "closed-form" else PolynomialPath.from_bezier(
        np.array([[[0, 0, 0], [2, 3, 0], [5, 0, 1]], [[5, 0, 1], [8, -3, 2], [9, 2, 2]]], float)
    )
    table = ArcLength(path, tolerance=1e-10, method=method, inverse=inverse)
    s = np.linspace(0, table.length, 201)
    u = table.u_of_s(s)
    np.testing.assert_allclose(table.s_of_u(u), s, atol=1e-9 * table.length)


def test_closed_form_matches_quadrature_on_random_quadratics():
    rng = np.random.default_rng(5)
    for _ in range(20):
        ctrl = rng.normal(size=(3, 3, 3)) * 4
        ctrl[1:, 0] = ctrl[:-1, 2]
        path = PolynomialPath.from_bezier(ctrl)
        table = ArcLength(path, method="closed-form")
        want = sum(ref.length(np.array([[c[0], c[0] + 2 / 3 * (c[1] - c[0]), c[2] + 2 / 3 * (c[1] - c[2]), c[2]]])) for c in ctrl)
        assert table.length == pytest.approx(want, rel=1e-11)
    # A parabola whose speed passes through zero (it stops and turns back).
    back = PolynomialPath(np.array([[[0, 0, 0], [2, 0, 0], [-2, 0, 0]]], float))  # x = 2t - 2t^2
    assert ArcLength(back, method="closed-form").length == pytest.approx(1.0, rel=1e-14)


def test_auto_takes_the_closed_form_or_adaptive_quadrature():
    quad = PolynomialPath(np.array([[[0, 0, 0], [1, 0, 0], [0, 1, 0]]], float))
    assert ArcLength(quad).method == "closed-form"
    assert ArcLength(s_curve(), tolerance=1e-4).method == "gauss-legendre-adaptive"
    assert ArcLength(s_curve(), tolerance=1e-10).method == "gauss-legendre-adaptive"
    # A polyline is quadratic (straight) in every piece: exact.
    poly = BezierPath.from_polyline(np.array([[0, 0, 0], [1, 0.5, 0], [2, 0, 0.3], [3.5, 1, 0]], float))
    table = ArcLength(poly)
    assert table.method == "closed-form"
    want = np.linalg.norm(np.diff(poly.control[:, [0, 3]], axis=1)[:, 0], axis=1).sum()
    assert table.length == pytest.approx(want, rel=1e-15)
    with pytest.raises(InvalidParameterError, match="`method` .closed-form. needs a path of quadratic"):
        ArcLength(s_curve(), method="closed-form")
    with pytest.raises(InvalidParameterError, match="Unknown arc-length `method` 'simpson'"):
        ArcLength(s_curve(), method="simpson")
    with pytest.raises(InvalidParameterError, match="`inverse` must be one of"):
        ArcLength(s_curve(), inverse="regula-falsi")


# The lecture's worked forward-differencing table (Denisiuk, arc length by forward differencing).
LECTURE_U = np.round(np.arange(21) * 0.05, 2)
LECTURE_G = [0.000, 0.080, 0.150, 0.230, 0.320, 0.400, 0.500, 0.600, 0.720, 0.800, 0.860, 0.900, 0.150,
             0.920, 0.932, 0.944, 0.959, 0.972, 0.984, 0.998, 1.000]


def test_the_lecture_table_with_row_12_corrected():
    g = list(LECTURE_G)
    g[12] = 0.910
    table = Tabulated(LECTURE_U, g)
    assert table.u_of_s(0.75) == pytest.approx(0.41875, abs=1e-12)
    assert table.s_of_u(0.73) == pytest.approx(0.9392, abs=1e-12)
    # The lecture's 0.953 interpolates between the rows of u = 0.75 and 0.80: a misprint.
    assert table.s_of_u(0.73) != pytest.approx(0.953, abs=1e-3)


def test_the_lecture_table_as_printed_is_refused():
    with pytest.raises(PathError, match=r"not monotone at row 12: `s` = 0.15 after 0.9 \(u = 0.6\)"):
        Tabulated(LECTURE_U, LECTURE_G)


@pytest.mark.parametrize("method", NUMERIC)
def test_zero_speed_points_work_with_every_method(method):
    p = np.array([[0, 0, 0], [1, 0, 0], [1, 0, 0], [2, 1, 0]], float)
    hl = np.array([[0, 0, 0], [1, 0, 0], [1, 0, 0], [1.5, 1, 0]], float)
    hr = np.array([[0.5, 0, 0], [1, 0, 0], [1, 0, 0], [2, 1, 0]], float)
    table = ArcLength(BezierPath.from_spline(p, hl, hr), tolerance=1e-6, method=method)
    with np.errstate(all="raise"):
        u = table.u_of_s(np.linspace(0, table.length, 50))
    assert np.isfinite(u).all()


# ---------------------------------------------------------------- the two inverse routes
from pathglide.core.arclength import INTERPOLANT_BREAK_EVEN  # noqa: E402


@pytest.mark.parametrize("batches", [[5], [2000], [40, 40, 40]])
def test_few_and_many_queries_both_meet_the_tolerance(batches):
    # Few queries are answered by root finding, many by the certified interpolant
    # (built once the queries pay for it); either way to tolerance * length.
    segs = ref.s_curve_segments()
    table = ArcLength(BezierPath(segs), tolerance=1e-10)
    rng = np.random.default_rng(len(batches))
    for size in batches:
        s = rng.uniform(0.0, table.length, size)
        u = table.u_of_s(s)
        check = rng.choice(size, min(size, 15), replace=False)
        got = np.array([ref.length(segs, 0.0, x) for x in u[check]])
        np.testing.assert_allclose(got, s[check], rtol=0, atol=1e-10 * table.length)
    built = table._interpolant is not None
    assert built == (sum(batches) >= INTERPOLANT_BREAK_EVEN * (len(table.knots) - 1))


@given(
    arrays(np.float64, (3, 4, 3), elements=st.floats(-10, 10, allow_nan=False)),
    st.sampled_from([1e-6, 1e-10]),
)
def test_the_certified_interpolant_meets_the_tolerance_on_random_paths(raw, tolerance):
    segs = raw.copy()
    segs[1:, 0] = segs[:-1, 3]  # a connected chain of cubics, any handles (cusps too)
    path = BezierPath(segs)
    try:
        table = ArcLength(path, tolerance=tolerance)
    except PathError:
        return  # zero length
    s = np.linspace(0.0, table.length, 4 * INTERPOLANT_BREAK_EVEN * len(table.knots))
    u = table.u_of_s(s)
    assert table._interpolant is not None
    # (where the path stands still any of its parameters is right, so only monotone)
    assert np.all(np.diff(u) >= -1e-12)
    pick = np.linspace(0, len(s) - 1, 9).astype(int)
    got = np.array([ref.length(segs, 0.0, x) for x in u[pick]])
    np.testing.assert_allclose(got, s[pick], rtol=0, atol=2 * tolerance * table.length + 1e-12)


@pytest.mark.parametrize("tolerance", [1e-6, 1e-10])
def test_a_reversal_hidden_between_the_last_node_and_the_end_is_found(tolerance):
    # A piece that runs back along a line turns at t = 0.8741, just inside the end of
    # the quarter [0.8125, 0.875]: beyond the last Gauss node of that quarter and of
    # its right half alike, so the two agree while both miss the turn (3.7e-5 short).
    x = np.array([5.40625, 5.40625, -2.1875, 0.0])
    segs = np.full((2, 4, 3), 5.40625)
    segs[0, :, 0] = x
    segs[1, 0, 0] = 0.0
    # Closed form: |x| changes direction where x'(t) = 0; length = total variation.
    bern = np.polynomial.Polynomial([x[0], 3 * (x[1] - x[0]), 3 * (x[0] - 2 * x[1] + x[2]),
                                     x[3] - 3 * x[2] + 3 * x[1] - x[0]])
    turns = [r.real for r in bern.deriv().roots() if abs(r.imag) < 1e-12 and 0 < r.real < 1]
    marks = np.concatenate([[0.0], sorted(turns), [1.0]])
    want = float(np.abs(np.diff(bern(marks))).sum()) + 5.40625
    table = ArcLength(BezierPath(segs), tolerance=tolerance)
    assert abs(table.length - want) <= tolerance * want
    assert table.error_estimate <= tolerance * want


# ------------------------------------------------------------- option limits and honesty
@pytest.mark.parametrize("options, name", [
    ({"method": "adaptive-subdivision", "min_depth": 40, "max_depth": 40}, "min_depth"),
    ({"method": "adaptive-subdivision", "min_depth": 26, "max_depth": 26}, "min_depth"),
    ({"method": "table-linear", "samples": 2**40}, "samples"),
    ({"method": "table-linear", "samples": 1e15}, "samples"),
    ({"method": "gauss-legendre", "intervals": 2**40}, "intervals"),
])
def test_tables_too_big_to_build_are_refused_by_name(options, name):
    # Not numpy's MemoryError ("Unable to allocate 8.00 TiB") after a long wait.
    with pytest.raises(InvalidParameterError) as info:
        ArcLength(s_curve(), **options)
    assert info.value.parameter == name


def test_the_adaptive_rule_starts_from_the_intervals_asked_for():
    few = ArcLength(s_curve(), tolerance=1e-4, intervals=1)
    many = ArcLength(s_curve(), tolerance=1e-4, intervals=64)
    assert len(few.knots) < len(many.knots) and len(many.knots) >= 3 * 64 * 2 + 1


@pytest.mark.parametrize("interpolation", ["table-linear", "table-cubic"])
def test_a_fixed_size_table_measures_its_error_instead_of_assuming_it(interpolation):
    # A symmetric S: the midpoint of a single sample interval lies on its chord, so
    # "chords against half chords" sees no error at all; the table is 0.55 short.
    segs = np.array([[[0, 0, 0], [1, 1, 0], [2, -1, 0], [3, 0, 0]],
                     [[3, 0, 0], [4, 1, 0], [5, -1, 0], [6, 0, 0]]], float)
    table = ArcLength(BezierPath(segs), tolerance=1e-6, method=interpolation, samples=1)
    u = np.linspace(0.0, 2.0, 81)
    true = np.array([ref.length(segs, 0.0, x) for x in u])
    err = np.abs(table.s_of_u(u) - true).max()
    assert err > 0.1  # the premise: one sample per segment is crude here
    assert 0.5 * err <= table.error_estimate <= 2.0 * err
    assert not table.converged


def test_subdivision_refuses_a_zero_length_path_at_once():
    with pytest.raises(PathError, match="zero length"):
        ArcLength(BezierPath(np.ones((3, 4, 3))), method="adaptive-subdivision", max_depth=30)
