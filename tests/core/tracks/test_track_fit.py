"""Fitting a measured track piece by piece (core.tracks.track_fit): no knot interval
without data, gaps bridged or held, the residual bounded on real and simulated rides."""

from __future__ import annotations

import numpy as np
import pytest
from sample_tracks import sample_track
from scipy.interpolate import make_lsq_spline
from tracks import ride

from pathglide.core.arclength import ArcLength
from pathglide.core.errors import InvalidParameterError, PathError
from pathglide.core.tracks.fitting import FittedTiming
from pathglide.core.tracks.reading import track_rows
from pathglide.core.tracks.track_fit import NO_CLEANING, fit_track


def two_pieces(pause: float = 100.0):
    """A walk east at 1 m/s for 30 s, a pause of ``pause`` s with the receiver off (the
    walker went on 20 m north meanwhile), then 30 s more east."""
    t1 = np.arange(0.0, 31.0)
    t2 = t1[-1] + pause + np.arange(0.0, 31.0)
    p1 = np.column_stack([t1, np.zeros_like(t1), np.zeros_like(t1)])
    p2 = np.column_stack([30.0 + (t2 - t2[0]), np.full_like(t2, 20.0), np.zeros_like(t2)])
    return np.concatenate([t1, t2]), np.concatenate([p1, p2])


def test_each_piece_is_the_least_squares_fit_scipy_makes_of_it():
    r = ride()
    fit = fit_track(r.times, r.logged, pieces=r.segments, cleaning=NO_CLEANING)
    assert len(fit.fits) == 7  # the receiver's segments, never fitted as one
    for k, piece_fit in enumerate(fit.fits):
        members = r.segments == k
        ref = make_lsq_spline(r.times[members], r.logged[members], piece_fit.knots, k=3)
        np.testing.assert_allclose(piece_fit.control, ref.c, atol=1e-7)


def test_the_ride_fitted_is_nearer_the_truth_than_the_receiver():
    r = ride()
    fit = fit_track(r.times, r.logged, pieces=r.segments)
    keep = np.setdiff1d(np.arange(len(r.times)), [r.glitch])
    error_fit = np.linalg.norm(fit.evaluate_at_times(r.times[keep]) - r.truth[keep], axis=1)
    error_logged = np.linalg.norm(r.logged[keep] - r.truth[keep], axis=1)
    assert np.sqrt(np.mean(error_fit**2)) < 0.6 * np.sqrt(np.mean(error_logged**2))
    # The residual is about the receiver's noise (3 m in each of three axes: 5.2 m RMS),
    # and the glitch (700 m out) is no part of it.
    assert 3.0 < fit.rms < 6.0 and fit.max_residual < 20.0
    assert "glitch" in " ".join(m.text for m in fit.messages)


def test_bridge_crosses_a_gap_straight_at_a_constant_speed():
    t, p = two_pieces()
    fit = fit_track(t, p)
    assert len(fit.fits) == 2 and fit.gaps == "bridge"
    a, b = fit.evaluate_at_times(30.0), fit.evaluate_at_times(130.0)
    during = np.linspace(30.0, 130.0, 11)
    np.testing.assert_allclose(fit.evaluate_at_times(during), a + np.outer((during - 30.0) / 100.0, b - a), atol=1e-9)


def test_hold_waits_where_the_recording_stopped_then_crosses_at_the_walk_s_speed():
    t, p = two_pieces()
    fit = fit_track(t, p, gaps="hold")
    a, b = fit.evaluate_at_times(30.0), fit.evaluate_at_times(130.0)
    length = float(np.linalg.norm(b - a))  # about 20 m: 20 s at 1 m/s
    leave = 130.0 - length / 1.0
    np.testing.assert_allclose(fit.evaluate_at_times(np.linspace(30.0, leave, 7)), np.tile(a, (7, 1)), atol=1e-9)
    crossing = np.linspace(leave, 130.0, 5)
    np.testing.assert_allclose(fit.evaluate_at_times(crossing), a + np.outer((crossing - leave) / (130.0 - leave), b - a),
                               atol=1e-9)


@pytest.mark.parametrize("gaps", ["bridge", "hold"])
def test_the_timing_it_carries_is_continuous_and_its_rate_is_its_derivative(gaps):
    t, p = two_pieces()
    fit = fit_track(t, p, gaps=gaps)
    x = np.linspace(0.5, 160.5, 321) + 0.1234567  # off the knots (half-seconds here): u(t) has kinks there
    h = 1e-5
    numeric = (fit.parameter_of_time(x + h) - fit.parameter_of_time(x - h)) / (2 * h)
    np.testing.assert_allclose(fit.parameter_rate(x), numeric, rtol=1e-5, atol=1e-8)
    timing = FittedTiming(fit, ArcLength(fit.path))
    s = timing.value(np.linspace(0, 1, 2001))
    assert s[0] == 0.0 and s[-1] == pytest.approx(1.0) and np.all(np.diff(s) >= -1e-12)
    u = np.linspace(0.01, 0.99, 97) + 0.0012345
    numeric = (timing.value(u + 1e-6) - timing.value(u - 1e-6)) / 2e-6
    np.testing.assert_allclose(timing.derivative(u), numeric, rtol=1e-4, atol=1e-6)


def test_control_points_given_are_shared_and_a_short_piece_gets_a_low_degree():
    t, p = two_pieces()
    fit = fit_track(t, p, control_points=20)
    assert [len(f.control) for f in fit.fits] == [10, 10]
    assert any("shared among the 2 pieces by their sizes (10, 10)" in m.text for m in fit.messages)
    short = fit_track(t[:3], p[:3])
    assert short.fits[0].order == 3 and short.max_residual < 1e-9
    assert any("has 3 positions: fitted by one polynomial of degree 2" in m.text for m in short.messages)


def test_times_a_fit_cannot_use_are_named():
    t, p = two_pieces()
    with pytest.raises(PathError, match=r"All 62 positions of the track are at one time \(0 s\)"):
        fit_track(np.zeros_like(t), p)
    with pytest.raises(PathError, match="has no times, which a fit needs"):
        fit_track(np.full_like(t, np.nan), p)
    stuck = np.where(np.arange(len(t)) % 30 == 0, 1.0, 2.0)  # a receiver without a clock: two values
    with pytest.raises(PathError, match="no usable times.*take only 2 values"):
        fit_track(stuck, p)
    with pytest.raises(InvalidParameterError, match="`gaps` must be one of bridge, hold"):
        fit_track(t, p, gaps="jump")


@pytest.mark.parametrize("name, rms, worst", [
    # Real rides and drives: the residual is the receiver's noise plus what a cubic with
    # a control point per four positions cannot follow (bounds measured 2026-12-17).
    ("cerknicko-jezero.gpx", 12.0, 80.0),
    ("korita-zbevnica.gpx", 8.0, 25.0),
    ("around-visnjan-with-car.gpx", 10.0, 30.0),
])
def test_public_tracks_fit_within_a_stated_residual(name, rms, worst):
    rows = track_rows(sample_track(name))
    fit = fit_track(rows[:, 0], rows[:, 1:4], pieces=rows[:, 4], source=name)
    assert fit.rms < rms and fit.max_residual < worst
    # Every kept position is within the residual of the fit at its time; none of a
    # piece without times (korita's saved track) is among them.
    assert len(fit.residuals) == sum(len(f.residuals) for f in fit.fits) <= len(rows)


def test_the_fitted_path_in_pieces_becomes_an_exact_bezier_curve():
    """What the bake draws in the scene: every piece's cubic and every bridge, exactly,
    segment for segment (so a point on the curve is where the fit puts the object)."""
    from pathglide.core.paths.conversion import to_cubic_bezier

    r = ride()
    fit = fit_track(r.times, r.logged, pieces=r.segments)
    conv = to_cubic_bezier(fit.path)
    assert conv.exact and conv.path.n_segments == fit.path.n_segments
    u = np.linspace(0, fit.path.n_segments, 4001)
    np.testing.assert_allclose(conv.path.evaluate(u), fit.path.evaluate(u), atol=1e-8)
