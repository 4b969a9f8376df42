"""Distance-time functions against the formulas of the specification (mission.md 2.2)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from pathglide.core.errors import InvalidParameterError
from pathglide.core.timing import TIMINGS, Constant, SineEase, make_timing, timing_from_text


@pytest.mark.parametrize("t", [0.0, 0.1, 0.25, 0.5, 0.8, 1.0])
def test_sine_ease_is_the_lecture_formula(t):
    assert SineEase().value(t) == pytest.approx((math.sin(math.pi * t - math.pi / 2) + 1) / 2, abs=1e-15)


def test_sine_ease_known_values():
    s = SineEase()
    np.testing.assert_allclose(s.value([0, 0.5, 1]), [0, 0.5, 1], atol=1e-15)
    np.testing.assert_allclose(s.derivative([0, 0.5, 1]), [0, math.pi / 2, 0], atol=1e-15)


@pytest.mark.parametrize("name", sorted(TIMINGS))
def test_every_timing_starts_at_0_ends_at_1_and_is_continuous(name):
    f = make_timing(name)
    assert f.value(0.0) == pytest.approx(0.0, abs=1e-15)
    assert f.value(1.0) == pytest.approx(1.0, abs=1e-15)
    t = np.linspace(0, 1, 2001)
    assert np.max(np.abs(np.diff(f.value(t)))) < 0.01


@pytest.mark.parametrize("name", sorted(TIMINGS))
@given(t=st.floats(0.001, 0.999))
def test_derivative_matches_central_differences(name, t):
    f = make_timing(name)
    h = 1e-6
    fd = (f.value(t + h) - f.value(t - h)) / (2 * h)
    assert f.derivative(t) == pytest.approx(fd, abs=1e-6)


@pytest.mark.parametrize("name", sorted(TIMINGS))
def test_monotone_timings_never_go_backwards(name):
    f = make_timing(name)
    if f.monotone:
        assert np.all(np.diff(f.value(np.linspace(0, 1, 10001))) >= 0)


def test_values_are_clamped_to_the_unit_interval():
    np.testing.assert_array_equal(Constant().value([-1, 2]), [0, 1])


def test_text_round_trip_and_equality():
    assert timing_from_text("sine") == SineEase()
    assert timing_from_text(" constant ") == Constant()
    assert hash(timing_from_text("sine")) == hash(SineEase())
    assert SineEase().text() == "sine"


@pytest.mark.parametrize(
    "text, match",
    [
        ("bogus", "Unknown timing 'bogus'; choose one of: constant, sine"),
        ("sine:k1=0.2", "Timing 'sine' has no parameter 'k1'"),
        ("sine:k1", "key=value"),
        ("", "needs a name"),
        (":x=1", "needs a name"),
    ],
)
def test_bad_timing_text(text, match):
    with pytest.raises(InvalidParameterError, match=match):
        timing_from_text(text)
