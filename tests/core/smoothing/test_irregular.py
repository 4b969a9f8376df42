"""Smoothing over time or distance: a local linear fit, checked against a direct one."""

from __future__ import annotations

import re

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from tracks import ride

from pathglide.core.errors import InvalidParameterError
from pathglide.core.smoothing import SmoothingOptions, smooth_points
from pathglide.core.smoothing.irregular import local_linear
from pathglide.core.tracks.cleaning import clean_track


def direct(points, c, kind, width):
    """Each point's weighted least-squares line through all the points, by numpy.polyfit."""
    out = np.empty_like(points)
    for i, ci in enumerate(c):
        u = np.abs(c - ci) / width
        w = {"box": (u <= 0.5) * 1.0, "tent": np.clip(1 - u, 0, None), "gaussian": np.where(u <= 4, np.exp(-0.5 * u * u), 0)}[kind]
        use = w > 0
        if np.ptp(c[use]) == 0:
            out[i] = (w[use, None] * points[use]).sum(0) / w[use].sum()
            continue
        for axis in range(3):
            # polyfit weights multiply the residuals: the square root of the kernel's weight.
            slope, value = np.polyfit(c[use] - ci, points[use, axis], 1, w=np.sqrt(w[use]))
            out[i, axis] = value
    return out


@settings(max_examples=40)
@given(st.integers(8, 60), st.sampled_from(["box", "tent", "gaussian"]), st.floats(0.5, 5.0), st.integers(0, 2**31))
def test_the_local_line_is_the_weighted_least_squares_line(n, kind, width, seed):
    rng = np.random.default_rng(seed)
    c = np.cumsum(rng.exponential(1.0, n))
    p = rng.normal(0, 1, (n, 3))
    np.testing.assert_allclose(local_linear(p, c, kind, width), direct(p, c, kind, width), atol=1e-9)


@pytest.mark.parametrize("over", ["time", "distance"])
def test_a_straight_line_sampled_unevenly_stays_put(over):
    t = np.cumsum(np.r_[0.0, np.random.default_rng(2).exponential(1.0, 80)])
    p = np.column_stack([2 * t + 1, -t, 0.5 * t])
    out = smooth_points(p, f"gaussian:width=3,over={over}", times=t).points
    np.testing.assert_allclose(out, p, atol=1e-9)


def test_smoothing_by_time_weighs_a_burst_of_samples_as_the_rest():
    """A receiver that logs 20 times faster for ten seconds: by index, the burst is
    hardly smoothed (its neighbours are 0.05 s apart); by time it is smoothed like the rest."""
    rng = np.random.default_rng(4)
    t = np.sort(np.r_[np.linspace(0, 60, 121), np.linspace(20, 30, 200)])
    truth = np.column_stack([np.sin(t / 20), np.cos(t / 25), 0 * t])
    noisy = truth + rng.normal(0, 0.05, truth.shape)
    burst = (t > 21) & (t < 29)
    by_time = smooth_points(noisy, "gaussian:width=1.5,over=time", times=t).points
    by_index = smooth_points(noisy, "gaussian:width=3").points
    error = lambda out: float(np.sqrt(np.mean(np.sum((out[burst] - truth[burst]) ** 2, axis=1))))  # noqa: E731
    assert error(by_time) < 0.6 * error(by_index)  # about 0.4: sqrt of the samples each averages
    assert error(by_time) < 0.02  # the noise is 0.05 per axis


def test_the_ride_smoothed_piece_by_piece_comes_closer_to_the_truth():
    r = ride()
    clean = clean_track(r.logged, r.times, r.segments)
    moved, error_before, error_after = [], [], []
    for piece in clean.pieces:
        if len(piece.points) < 3:
            continue
        out = smooth_points(piece.points, "gaussian:width=12,over=time", times=piece.times).points
        truth = r.truth[piece.index]
        moved.append(np.linalg.norm(out - piece.points, axis=1).max())
        error_before.append(np.linalg.norm(piece.points - truth, axis=1))
        error_after.append(np.linalg.norm(out - truth, axis=1))
    rms = lambda e: float(np.sqrt(np.mean(np.concatenate(e) ** 2)))  # noqa: E731
    assert rms(error_after) < 0.6 * rms(error_before)
    assert max(moved) < 30.0  # metres: smoothing across the gaps moved points by kilometres


def test_uneven_times_are_said_and_wrong_uses_refused():
    t = np.r_[np.arange(20.0), 100 + np.arange(20.0) * 10]
    p = np.column_stack([t, 0 * t, 0 * t])
    result = smooth_points(p, "gaussian:width=2", times=t)
    assert any("unevenly spaced in time" in m.text and "over=time" in m.text for m in result.messages)
    with pytest.raises(InvalidParameterError, match="`over=time` needs the times"):
        smooth_points(p, "gaussian:over=time")
    with pytest.raises(InvalidParameterError, match="`over` is for the filters"):
        SmoothingOptions("average", over="time")
    with pytest.raises(InvalidParameterError, match="Smoothing method 'average' takes no 'over'"):
        SmoothingOptions.from_text("average:over=time")
    with pytest.raises(InvalidParameterError, match="`ends` applies to smoothing by index"):
        SmoothingOptions.from_text("tent:over=distance,ends=clamp")
    assert SmoothingOptions.from_text("gaussian:over=time").to_text() == "gaussian:passes=1,ends=extrapolate,over=time"
    default = smooth_points(p, "gaussian:over=time", times=t)
    assert any(re.search(r"Width 20 seconds: 2 typical steps", m.text) for m in default.messages)
