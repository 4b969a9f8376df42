"""Joins between chained segments: the blend's continuity, exactness and bound, and rotations aligned."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation
from strategies import examples

from pathglide.core.errors import InvalidParameterError
from pathglide.core.motion.joins import (
    H1_MAX,
    align_to,
    blend_join,
    end_rate,
    hermite_weights,
    start_extension,
)


def motion(f, p0, v, a):
    """A quadratic motion p0 + v f + a f^2 / 2 at frames f, (F, C)."""
    f = np.asarray(f, float)[:, None]
    return p0 + v * f + 0.5 * a * f**2


def test_rates_and_extension_are_exact_for_quadratics():
    x = motion(np.arange(-2, 1), np.array([1.0, -2.0]), np.array([0.3, 0.1]), np.array([0.02, -0.05]))
    np.testing.assert_allclose(end_rate(x), [0.3, 0.1], atol=1e-14)  # the derivative at f = 0
    y = motion(np.arange(1, 6), np.array([1.0, -2.0]), np.array([0.3, 0.1]), np.array([0.02, -0.05]))
    value, rate = start_extension(y)
    np.testing.assert_allclose(value, [1.0, -2.0], atol=1e-14)  # at f = 0, one before the first
    np.testing.assert_allclose(rate, [0.3, 0.1], atol=1e-14)


def test_hermite_weights_have_the_stated_ends_and_maximum():
    h0, h1 = hermite_weights(np.array([0.0, 1.0]))
    np.testing.assert_allclose(h0, [1, 0])
    np.testing.assert_allclose(h1, [0, 0])
    tau = np.linspace(0, 1, 100001)
    assert hermite_weights(tau)[1].max() == pytest.approx(H1_MAX, rel=1e-9)
    assert np.all((0 <= hermite_weights(tau)[0]) & (hermite_weights(tau)[0] <= 1))


def joined(prev, new):
    """The whole sequence of values: the earlier segment's, then the later one's."""
    return np.concatenate([prev, new])


@settings(max_examples=examples(200), deadline=None)
@given(
    jump=st.tuples(*[st.floats(-5, 5)] * 3),
    rate_jump=st.tuples(*[st.floats(-0.5, 0.5)] * 3),
    n=st.integers(1, 30),
)
def test_a_blend_is_continuous_in_value_and_rate_exact_after_its_window_and_within_its_bound(jump, rate_jump, n):
    """With both segments quadratics, the join's value and rate match the earlier one's,
    measured by a cubic spline through the keys (scipy), and the bound holds."""
    earlier = motion(np.arange(-10, 1), np.array([0.0, 1.0, 2.0]), np.array([0.2, 0.0, -0.1]), np.array([0.01, 0.0, 0.0]))
    # The later segment, extended back to frame 0, is off by `jump` in value and `rate_jump` in rate.
    later_p0 = earlier[-1] - np.array(jump)
    later_v = np.array([0.2, 0.0, -0.1]) - np.array(rate_jump)
    later = motion(np.arange(1, 41), later_p0, later_v, np.array([0.0, 0.02, 0.0]))
    out = blend_join(earlier[-3:], later, n)
    np.testing.assert_allclose(out.jump, jump, atol=1e-9)
    np.testing.assert_allclose(out.rate_jump, rate_jump, atol=1e-9)
    np.testing.assert_array_equal(out.values[n:], later[n:])  # exact on its own path after the window
    shift = np.linalg.norm(out.values - later, axis=1)
    assert shift.max() <= out.bound([0, 1, 2]) + 1e-12
    assert out.largest_shift([0, 1, 2]) == pytest.approx(shift.max())
    # The blended keys continue the earlier segment: the cubic through the corrections at
    # frames 1 .. n + 1 has, at the earlier segment's last frame 0, the jumps as value and slope.
    if n >= 3:
        frames = np.arange(1, n + 2)
        c = out.values[: n + 1] - later[: n + 1]
        for k in range(3):
            cubic = np.polynomial.Polynomial.fit(frames, c[:, k], 3).convert()
            assert cubic(0.0) == pytest.approx(jump[k], abs=1e-8)
            assert cubic.deriv()(0.0) == pytest.approx(rate_jump[k], abs=1e-8)
    # Discrete acceleration at the join is bounded by the stated one.
    seq = joined(earlier, out.values)
    accel = np.linalg.norm(np.diff(seq, 2, axis=0), axis=1)
    bound = 6 * np.linalg.norm(jump) / (n + 1) ** 2 + 4 * np.linalg.norm(rate_jump) / (n + 1) + 0.03
    assert accel.max() <= bound


def test_keep_would_jump_and_blend_does_not():
    """The measure of the test above fails without a blend (it can fail)."""
    earlier = motion(np.arange(-10, 1), np.zeros(3), np.array([0.2, 0, 0]), np.zeros(3))
    later = motion(np.arange(1, 41), np.array([0.0, 3.0, 0.0]), np.array([0.0, 0.2, 0.0]), np.zeros(3))
    kept = np.linalg.norm(np.diff(joined(earlier, later), 2, axis=0), axis=1).max()
    out = blend_join(earlier[-3:], later, 12)
    blended = np.linalg.norm(np.diff(joined(earlier, out.values), 2, axis=0), axis=1).max()
    stated = 6 * 3 / 13**2 + 4 * math.hypot(0.2, 0.2) / 13  # 6 |dp| / L^2 + 4 |dv| / L
    assert kept > 2.9 and blended <= stated < 0.2


def test_blended_quaternions_stay_unit_and_meet_the_earlier_rotation():
    axis = np.array([0.0, 0.0, 1.0])
    earlier = Rotation.from_rotvec(np.outer(np.linspace(0, 0.5, 11), axis)).as_quat(scalar_first=True)
    later = Rotation.from_rotvec(np.outer(np.linspace(1.6, 3.0, 30), axis)).as_quat(scalar_first=True)
    values = np.c_[np.zeros((30, 3)), later]
    prev = np.c_[np.zeros((11, 3)), earlier]
    aligned = align_to(prev[-1], values, (3, 4, 5, 6))
    out = blend_join(prev[-3:], aligned, 10, (3, 4, 5, 6))
    np.testing.assert_allclose(np.linalg.norm(out.values[:, 3:], axis=1), 1.0, atol=1e-12)
    angles = Rotation.from_quat(out.values[:, 3:], scalar_first=True).magnitude()
    step = 0.05  # the earlier segment's turn a frame
    assert abs(angles[0] - (0.5 + step)) < 0.05  # continues the earlier turn at the join
    np.testing.assert_array_equal(out.values[10:], aligned[10:])


def test_align_flips_a_quaternion_into_the_hemisphere_and_shifts_euler_by_whole_turns():
    q = np.array([[0.0, 0.0, 0.0, -1.0], [0.0, 0.0, 0.1, -0.995]])
    out = align_to(np.array([0.0, 0.0, 0.0, 1.0]), q, quaternion=(0, 1, 2, 3))
    np.testing.assert_array_equal(out, -q)
    e = np.array([[2 * math.pi + 0.1, -3 * math.pi, 1.0], [2 * math.pi + 0.2, -3 * math.pi + 0.1, 1.1]])
    out = align_to(np.array([0.0, math.pi, 1.0]), e, angles=(0, 1, 2))
    np.testing.assert_allclose(out[0], [0.1, math.pi, 1.0], atol=1e-12)
    np.testing.assert_allclose(out[1] - out[0], e[1] - e[0], atol=1e-12)  # the same rotations, shifted


@pytest.mark.parametrize("call, parameter", [
    (lambda: blend_join(np.zeros((3, 2)), np.zeros((5, 3)), 2), "previous"),
    (lambda: blend_join(np.zeros((3, 2)), np.zeros((5, 2)), 5), "frames"),
    (lambda: blend_join(np.zeros((3, 2)), np.zeros((5, 2)), 0), "frames"),
    (lambda: blend_join(np.zeros((1, 2)), np.zeros((5, 2)), 2), "previous"),
    (lambda: blend_join(np.zeros((3, 2)), np.full((5, 2), np.nan), 2), "values"),
    (lambda: blend_join(np.zeros((3, 4)), np.zeros((5, 4)), 2, (0, 1, 2)), "quaternion"),
    (lambda: align_to(np.zeros(3), np.zeros((4, 2))), "end"),
    (lambda: align_to(np.zeros(2), np.zeros((4, 2)), angles=(5,)), "angles"),
])
def test_bad_arguments_name_themselves(call, parameter):
    with pytest.raises(InvalidParameterError) as info:
        call()
    assert info.value.parameter == parameter and f"`{parameter}`" in str(info.value)
