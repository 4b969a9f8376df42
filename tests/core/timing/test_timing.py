"""Distance-time functions against the lecture's formulas (Denisiuk, speed control) and scipy."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy.interpolate import CubicHermiteSpline, PchipInterpolator

from pathglide.core.errors import InvalidParameterError
from pathglide.core.timing import (
    KeyedTiming,
    SineEase,
    VelocitySketch,
    make_timing,
    pchip_slopes,
    timing_from_text,
    timing_names,
)

PI = math.pi


# ---------------------------------------------------------------------------- the lecture's formulas
def sine_cruise_ref(t, k1, k2):
    """The lecture's formula, written out independently."""
    f = 2 * k1 / PI + k2 - k1 + 2 * (1 - k2) / PI
    if t < k1:
        return (2 * k1 / PI) * (math.sin(PI * t / (2 * k1) - PI / 2) + 1) / f
    if t < k2:
        return (2 * k1 / PI + t - k1) / f
    return (2 * k1 / PI + k2 - k1 + (2 * (1 - k2) / PI) * math.sin(PI * (t - k2) / (2 * (1 - k2)))) / f


def parabolic_ref(t, t1, t2):
    v0 = 2 / (1 - t1 + t2)
    if t < t1:
        return v0 * t * t / (2 * t1)
    if t < t2:
        return v0 * t1 / 2 + v0 * (t - t1)
    return v0 * t1 / 2 + v0 * (t2 - t1) + (v0 - 0.5 * v0 * (t - t2) / (1 - t2)) * (t - t2)


TIMES = [0.0, 0.05, 0.1, 0.2, 0.33, 0.5, 0.7, 0.8, 0.9, 0.99, 1.0]


@pytest.mark.parametrize("t", TIMES)
def test_values_are_the_lecture_formulas(t):
    assert make_timing("sine").value(t) == pytest.approx((math.sin(PI * t - PI / 2) + 1) / 2, abs=1e-15)
    assert make_timing("cubic").value(t) == pytest.approx(-2 * t**3 + 3 * t**2, abs=1e-15)
    assert make_timing("sine-cruise", k1=0.2, k2=0.7).value(t) == pytest.approx(sine_cruise_ref(t, 0.2, 0.7), abs=1e-14)
    assert make_timing("parabolic", t1=0.3, t2=0.6).value(t) == pytest.approx(parabolic_ref(t, 0.3, 0.6), abs=1e-14)


@pytest.mark.parametrize("name", timing_names())
def test_every_named_function_runs_from_0_to_1(name):
    f = make_timing(name)
    assert f.value(0.0) == pytest.approx(0.0, abs=1e-12)
    assert f.value(1.0) == pytest.approx(1.0, abs=1e-12)
    assert np.isfinite(f.value(np.linspace(0, 1, 1001))).all()


@pytest.mark.parametrize("name", [n for n in timing_names() if not n.startswith(("elastic", "bounce"))])
@given(t=st.floats(0.002, 0.998))
def test_derivatives_match_central_differences(name, t):
    f = make_timing(name)
    h = 1e-6
    if name.startswith("circ") and abs(t - 0.5) < 1e-3:
        return  # circ-in-out has a vertical tangent at t = 1/2
    fd = (f.value(t + h) - f.value(t - h)) / (2 * h)
    assert f.derivative(t) == pytest.approx(fd, rel=1e-5, abs=1e-5)


@pytest.mark.parametrize("name, params, joints", [
    ("sine-cruise", {"k1": 0.25, "k2": 0.6}, [0.25, 0.6]),
    ("parabolic", {"t1": 0.2, "t2": 0.9}, [0.2, 0.9]),
    ("sine-cruise", {"k1": 0.4, "k2": 0.4}, [0.4]),
])
def test_distance_and_speed_are_continuous_at_every_joint(name, params, joints):
    f = make_timing(name, **params)
    h = 1e-7
    for j in joints:
        assert f.value(j - h) == pytest.approx(f.value(j + h), abs=1e-6)
        left = (f.value(j - h) - f.value(j - 2 * h)) / h
        right = (f.value(j + 2 * h) - f.value(j + h)) / h
        assert left == pytest.approx(right, abs=1e-4)
        assert f.derivative(j - 1e-12) == pytest.approx(f.derivative(j + 1e-12), abs=1e-9)


@pytest.mark.parametrize("name", timing_names())
def test_functions_that_do_not_reverse_are_monotone(name):
    f = make_timing(name)
    s = f.value(np.linspace(0, 1, 20001))
    if f.may_reverse:
        assert name.startswith(("back", "bounce", "elastic"))
    else:
        assert np.all(np.diff(s) >= -1e-15), name


def test_text_form_round_trips():
    assert timing_from_text("sine") == SineEase()
    f = timing_from_text("sine-cruise:k1=0.2,k2=0.8")
    assert f.text() == "sine-cruise:k1=0.2,k2=0.8"
    assert timing_from_text(f.text()) == f and hash(timing_from_text(f.text())) == hash(f)
    back = timing_from_text("back-out:overshoot=2.5")
    assert back.name == "back-out" and back.overshoot == 2.5


@pytest.mark.parametrize("text, match", [
    ("bogus", "Unknown timing 'bogus'"),
    ("sine-crusie", r"did you mean 'sine-cruise'\?"),
    ("sine:k1=0.2", r"Timing 'sine' takes no 'k1' \(it takes no parameters\)"),
    ("sine-cruise:k1=0.8,k2=0.2", r"`k1` \(0.8\) must not be after `k2` \(0.2\)"),
    ("sine-cruise:k1=0", "`k1` must be between 0 and 1"),
    ("parabolic:t1=0", "`t1` must be between 0 and 1"),
    ("parabolic:t2=1", "`t2` must be between 0 and 1"),
    ("parabolic:t1=0.9,t2=0.5", r"`t1` \(0.9\) must not be after `t2`"),
    ("quad-in:overshoot=2", "Timing 'quad-in' takes no 'overshoot'"),
    ("back-out:overshoot=x", "must be a number"),
    ("elastic-out:period=inf", "must be finite"),
    ("sine:k1", "key=value"),
])
def test_bad_timing_text(text, match):
    with pytest.raises(InvalidParameterError, match=match):
        timing_from_text(text)


# ---------------------------------------------------------------------------- keys
def test_pchip_slopes_match_scipy():
    rng = np.random.default_rng(3)
    t = np.sort(rng.uniform(0, 1, 9))
    s = np.cumsum(rng.uniform(-0.2, 1, 9))
    np.testing.assert_allclose(pchip_slopes(t, s), PchipInterpolator(t, s).derivative()(t), atol=1e-12)


def test_cubic_keys_with_velocities_match_scipy_hermite():
    keys = ((0.0, 0.0, 0.0), (0.3, 0.2, 1.5), (0.7, 0.8, 1.0), (1.0, 1.0, 0.0))
    f = KeyedTiming(keys)
    arr = np.array(keys)
    ref = CubicHermiteSpline(arr[:, 0], arr[:, 1], arr[:, 2])
    t = np.linspace(0, 1, 101)
    np.testing.assert_allclose(f.value(t), ref(t), atol=1e-13)
    np.testing.assert_allclose(f.derivative(t), ref(t, 1), atol=1e-12)
    assert f.degree == 3


def test_quintic_keys_pass_through_distance_speed_and_acceleration():
    keys = ((0.0, 0.0, 0.0, 0.0), (0.5, 0.4, 1.2, 0.5), (1.0, 1.0, 0.0, -2.0))
    f = KeyedTiming(keys)
    assert f.degree == 5
    for t, s, v, a in keys:
        assert f.value(t) == pytest.approx(s, abs=1e-13)
        assert f.derivative(t) == pytest.approx(v, abs=1e-9)
        h = 1e-5
        acc = (f.derivative(min(t + h, 1)) - f.derivative(max(t - h, 0))) / (min(t + h, 1) - max(t - h, 0))
        assert acc == pytest.approx(a, abs=1e-3)


@given(st.lists(st.floats(0.0, 1.0), min_size=3, max_size=10))
def test_monotone_keys_without_velocities_give_a_monotone_curve(values):
    s = np.sort(np.array(values))
    t = np.linspace(0, 1, len(s))
    f = KeyedTiming(tuple(zip(t, s)))
    assert not f.may_reverse
    assert np.all(np.diff(f.value(np.linspace(0, 1, 2001))) >= -1e-12)
    np.testing.assert_allclose(f.value(t), s, atol=1e-12)


def test_keys_that_go_back_may_reverse_and_hold_outside_their_range():
    f = KeyedTiming(((0.2, 0.1), (0.5, 0.6), (0.7, 0.4), (0.9, 0.95)))
    assert f.may_reverse
    assert f.value(0.0) == pytest.approx(0.1) and f.value(1.0) == pytest.approx(0.95)
    assert f.derivative(0.05) == 0.0


@pytest.mark.parametrize("keys, match", [
    (((0.0, 0.0), (0.5, 0.5), (0.4, 1.0)), "out of time order: key 2 .* before key 1"),
    (((0.0, 0.0), (0.5, 0.5), (0.5, 1.0)), r"Keys 1 and 2 of the timing keys have the same time \(0.5\)"),
    (((0.0, 0.0),), "need at least two keys"),
    (((0.0, 0.0), (1.0, float("nan"))), "Key 1 of the timing keys has no distance"),
    (((0.0,), (1.0, 1.0)), r"\(t, s\), \(t, s, v\) or \(t, s, v, a\)"),
])
def test_bad_keys(keys, match):
    with pytest.raises(InvalidParameterError, match=match):
        KeyedTiming(keys)


# ---------------------------------------------------------------------------- velocity sketch
def test_a_velocity_sketch_covers_exactly_the_whole_path():
    sketch = VelocitySketch(((0.0, 0.0), (0.2, 3.0), (0.6, 3.0), (1.0, 0.0)))
    area = 0.2 * 3 / 2 + 0.4 * 3 + 0.4 * 3 / 2  # the trapezoids, by hand: 2.4
    assert sketch.scale == pytest.approx(1 / area)
    assert sketch.value(1.0) == pytest.approx(1.0, abs=1e-15)
    assert sketch.value(0.0) == 0.0
    t = np.linspace(0, 1, 1001)
    s = sketch.value(t)
    # The derivative of the distance is the scaled sketch.
    np.testing.assert_allclose(np.gradient(s, t)[1:-1], sketch.derivative(t)[1:-1], atol=2e-3)
    assert sketch.derivative(0.4) == pytest.approx(3.0 / area)


def test_sketch_keys_inside_the_range_hold_their_end_velocities():
    sketch = VelocitySketch(((0.25, 1.0), (0.75, 1.0)))
    np.testing.assert_allclose(sketch.value([0.25, 0.5]), [0.25, 0.5], atol=1e-15)


@pytest.mark.parametrize("keys, match", [
    (((0.0, 0.0), (1.0, 0.0)), "covers no distance"),
    (((0.0, 1.0), (0.5, -3.0), (1.0, 1.0)), "covers no distance"),
    (((0.0, 1.0), (1.5, 1.0)), "normalised to 0 ... 1"),
    (((0.0, 1.0), (0.0, 2.0)), "have the same time"),
])
def test_bad_sketches(keys, match):
    with pytest.raises(InvalidParameterError, match=match):
        VelocitySketch(keys)
