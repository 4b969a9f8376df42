"""Least-squares fit of timed positions against scipy.interpolate.make_lsq_spline."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.interpolate import make_lsq_spline

from pathglide.core.arclength import ArcLength
from pathglide.core.errors import InvalidParameterError, SpecError
from pathglide.core.tables import parse_table
from pathglide.core.tracks.fitting import FittedTiming, fit_positions


def noisy_track(j: int = 500, seed: int = 0):
    rng = np.random.default_rng(seed)
    t = np.sort(rng.uniform(0, 20, j))
    t[0], t[-1] = 0.0, 20.0
    p = np.stack([10 * np.cos(t / 4), 6 * np.sin(t / 3), 0.2 * t], axis=1) + rng.normal(0, 0.05, (j, 3))
    return t, p


@pytest.mark.parametrize("order, n", [(4, 12), (3, 30), (5, 8), (2, 20)])
def test_same_control_points_as_scipy(order, n):
    t, p = noisy_track()
    fit = fit_positions(t, p, control_points=n, order=order)
    ref = make_lsq_spline(t, p, fit.knots, k=order - 1)
    np.testing.assert_allclose(fit.control, ref.c, atol=1e-9)
    x = np.linspace(0, 20, 57)
    np.testing.assert_allclose(fit.evaluate_at_times(x), ref(x), atol=1e-9)
    np.testing.assert_allclose(fit.residuals, np.linalg.norm(ref(t) - p, axis=1), atol=1e-9)
    assert fit.rms < 0.1


def test_a_hundred_thousand_positions_with_fifty_control_points():
    t, p = noisy_track(100_000, seed=2)
    fit = fit_positions(t, p, control_points=50)
    ref = make_lsq_spline(t, p, fit.knots, k=3)
    np.testing.assert_allclose(fit.control, ref.c, atol=1e-9)


def test_the_fitted_timing_puts_the_object_at_its_recorded_place_and_time():
    t, p = noisy_track(300)
    fit = fit_positions(t, p, control_points=15)
    table = ArcLength(fit.path)
    timing = FittedTiming(fit, table)
    assert timing.value(0.0) == 0.0 and timing.value(1.0) == pytest.approx(1.0)
    for ti in (0.0, 3.7, 11.2, 20.0):
        s = timing.value(ti / 20.0) * table.length
        np.testing.assert_allclose(fit.path.evaluate(table.u_of_s(s)), fit.evaluate_at_times(ti), atol=1e-7)
    h = 1e-6
    for x in (0.2, 0.5, 0.8):
        assert timing.derivative(x) == pytest.approx((timing.value(x + h) - timing.value(x - h)) / (2 * h), rel=1e-5)


@pytest.mark.parametrize("kwargs, match", [
    (dict(control_points=3, order=4), r"`control_points` \(3\) must be at least the order \(4\)"),
    (dict(control_points=400, order=4), "300 positions cannot fix 400 control points"),
    (dict(order=1), "`order` must be at least 2"),
])
def test_bad_fits(kwargs, match):
    t, p = noisy_track(300)
    with pytest.raises(InvalidParameterError, match=match):
        fit_positions(t, p, **kwargs)


def test_times_must_increase():
    t, p = noisy_track(50)
    t2 = t.copy()
    t2[7] = t2[6]
    with pytest.raises(InvalidParameterError, match="Position 7 is at time .* not after position 6"):
        fit_positions(t2, p)


def test_a_recording_that_pauses_has_no_knot_in_the_pause():
    """Uniform knots would leave intervals inside the pause without data (the fit
    undetermined there); knots placed by the data put every interval where data are."""
    gap = np.concatenate([np.linspace(0, 1, 25), np.linspace(9, 10, 25)])
    p = np.column_stack([gap, np.sin(gap), np.zeros_like(gap)])
    fit = fit_positions(gap, p, control_points=20)
    spans = np.unique(fit.knots)
    assert np.histogram(gap, bins=spans)[0].min() >= 1
    ref = make_lsq_spline(gap, p, fit.knots, k=3)
    np.testing.assert_allclose(fit.control, ref.c, atol=1e-9)
    assert fit.max_residual < 1e-3


def _paused_track(seed: int, j: int):
    rng = np.random.default_rng(seed)
    steps = rng.exponential(1.0, j - 1) * np.where(rng.random(j - 1) < 0.05, 100.0, 1.0)  # some long pauses
    t = np.concatenate([[0.0], np.cumsum(steps + 1e-3)])
    return t, np.column_stack([np.cos(t / 10), np.sin(t / 7), t / 50]) + rng.normal(0, 0.01, (j, 3))


@settings(max_examples=60, deadline=None)
@given(st.integers(0, 2**32 - 1), st.integers(8, 200), st.integers(2, 5), st.floats(0.05, 0.5))
def test_every_count_up_to_half_the_positions_is_fitted_as_scipy_fits_it(seed, j, order, share):
    """Any increasing times (clustered, with pauses) and any count up to half the
    positions: the knots meet Schoenberg-Whitney (scipy checks it) and the control points
    are scipy's."""
    t, p = _paused_track(seed, j)
    n = max(order, int(round(share * j)))
    fit = fit_positions(t, p, control_points=n, order=order)
    ref = make_lsq_spline(t, p, fit.knots, k=order - 1)
    np.testing.assert_allclose(fit.control, ref.c, atol=1e-6 * np.abs(ref.c).max() + 1e-9)


@settings(max_examples=60, deadline=None)
@given(st.integers(0, 2**32 - 1), st.integers(8, 60), st.integers(2, 5), st.floats(0.5, 1.0))
def test_more_control_points_are_fitted_or_refused_by_name(seed, j, order, share):
    """Up to one control point per position: a fit scipy agrees with, or (data too
    clustered for that many) an error that names `control_points` -- never a wrong fit."""
    t, p = _paused_track(seed, j)
    n = max(order, min(j, int(round(share * j))))
    try:
        fit = fit_positions(t, p, control_points=n, order=order)
    except InvalidParameterError as exc:
        assert exc.parameter == "control_points" and "fewer control points" in str(exc)
        return
    ref = make_lsq_spline(t, p, fit.knots, k=order - 1)
    fitted, expected = fit.evaluate_at_times(t), ref(t)
    np.testing.assert_allclose(fitted, expected, atol=1e-6 * max(1.0, np.abs(expected).max()))


def test_the_rate_of_the_parameter_is_its_derivative_in_time():
    t, p = noisy_track(200)
    fit = fit_positions(t, p, control_points=12)
    x = np.linspace(0.3, 19.7, 40)
    h = 1e-6
    numeric = (fit.parameter_of_time(x + h) - fit.parameter_of_time(x - h)) / (2 * h)
    np.testing.assert_allclose(fit.parameter_rate(x), numeric, rtol=1e-6)


def test_csv_tables_with_headers_comments_and_errors():
    table = parse_table("# a track\nx,y,z,t\n1,2,3,0\n\n4,5,6,0.5\n", ("t", "x", "y", "z"), 4, "track.csv")
    np.testing.assert_array_equal(table, [[0, 1, 2, 3], [0.5, 4, 5, 6]])
    keys = parse_table("0;0\n0.5;0.4;1.2\n1;1;;\n", ("t", "s", "v", "a"), 2, "keys.csv")
    assert np.isnan(keys[0, 2]) and keys[1, 2] == 1.2 and np.isnan(keys[2, 3])
    with pytest.raises(SpecError, match=r"track.csv: line 3: y = 'abc' is not a number"):
        parse_table("t,x,y,z\n0,1,2,3\n1,2,abc,4\n", ("t", "x", "y", "z"), 4, "track.csv")
    with pytest.raises(SpecError, match="line 2: no value for 'z'"):
        parse_table("0,1,2,3\n1,2,3\n", ("t", "x", "y", "z"), 4, "track.csv")
    with pytest.raises(SpecError, match="line 1: unknown column 'w'"):
        parse_table("t,x,y,w\n", ("t", "x", "y", "z"), 4, "track.csv")
    with pytest.raises(SpecError, match="no rows of numbers"):
        parse_table("# nothing\n", ("t", "s"), 2, "keys.csv")
    with pytest.raises(SpecError, match="line 1: 5 fields, expected at most 4"):
        parse_table("1,2,3,4,5\n", ("t", "s", "v", "a"), 2, "keys.csv")
