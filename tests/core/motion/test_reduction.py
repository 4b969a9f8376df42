"""Few keys within a tolerance: Blender's Bézier segment, and fits that keep their bound.

References are independent of the module: a Bézier segment in (time, value) evaluated
by its Bernstein form at a dense parameter grid (so the time is whatever the handles
make it) and read off at the wanted times by interpolation; quaternions normalised
and rotations composed here by scipy.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from pathglide.core.errors import InvalidParameterError
from pathglide.core.motion.reduction import (
    SUBFRAMES,
    evaluate_bezier,
    hermite,
    motion_errors,
    reduce_keys,
    slopes,
)


def bernstein_segment(p0, p1, p2, p3, times, n=200_001):
    """A (time, value) cubic Bézier at ``times``: dense Bernstein samples, then interpolation in time."""
    u = np.linspace(0.0, 1.0, n)[:, None]
    b = (1 - u) ** 3 * p0 + 3 * u * (1 - u) ** 2 * p1 + 3 * u**2 * (1 - u) * p2 + u**3 * p3
    return np.interp(times, b[:, 0], b[:, 1])


def test_hermite_is_the_bezier_segment_with_handles_a_third_long():
    t0, t1, v0, v1, m0, m1 = 3.0, 7.5, 1.2, -0.4, 2.0, -3.0
    h = (t1 - t0) / 3
    times = np.linspace(t0, t1, 41)
    want = bernstein_segment(np.array([t0, v0]), np.array([t0 + h, v0 + m0 * h]), np.array([t1 - h, v1 - m1 * h]),
                             np.array([t1, v1]), times)
    np.testing.assert_allclose(hermite(times, t0, t1, v0, v1, m0, m1), want, atol=1e-9)


def test_evaluate_bezier_with_uneven_handles_against_bernstein():
    co = np.array([[1.0, 0.0], [4.0, 2.0], [10.0, -1.0]])
    left = np.array([[0.0, 0.5], [3.5, 1.0], [7.0, 0.0]])
    right = np.array([[1.3, 1.0], [6.0, 3.0], [11.0, -2.0]])
    times = np.linspace(1.0, 10.0, 181)
    got = evaluate_bezier(co, left, right, times)
    first = times <= 4.0
    want = np.where(
        first,
        bernstein_segment(co[0], right[0], left[1], co[1], times),
        bernstein_segment(co[1], right[1], left[2], co[2], times),
    )
    np.testing.assert_allclose(got, want, atol=1e-8)
    # Constant outside the keys.
    np.testing.assert_allclose(evaluate_bezier(co, left, right, np.array([-5.0, 20.0])), [0.0, -1.0])


def test_evaluate_bezier_shortens_handles_that_overlap_in_time():
    co = np.array([[0.0, 0.0], [3.0, 1.0]])
    # Handles reaching 2.5 and 2 frames into a 3-frame segment: both scaled by 3 / 4.5.
    left = np.array([[-1.0, 0.0], [1.0, 0.0]])
    right = np.array([[2.5, 2.0], [4.0, 1.0]])
    k = 3.0 / 4.5
    p1 = np.array([2.5 * k, 2.0 * k])
    p2 = np.array([3.0 - 2.0 * k, 1.0 - 1.0 * k])
    times = np.linspace(0.0, 3.0, 31)
    want = bernstein_segment(co[0], p1, p2, co[1], times)
    np.testing.assert_allclose(evaluate_bezier(co, left, right, times), want, atol=1e-8)


def test_slopes_of_a_polynomial_are_exact_to_fourth_order():
    t = np.linspace(0.0, 2.0, 17)
    v = np.column_stack([t**3 - t, np.sin(t)])
    got = slopes(v, t[1] - t[0])
    np.testing.assert_allclose(got[2:-2, 0], 3 * t[2:-2] ** 2 - 1, atol=1e-12)
    # Fourth order inside (h^4 / 30 |f'''''|), second order at the two samples at each end.
    np.testing.assert_allclose(got[2:-2, 1], np.cos(t[2:-2]), atol=1e-5)
    np.testing.assert_allclose(got[:, 1], np.cos(t), atol=1e-2)


def test_motion_errors_of_euler_channels_against_scipy():
    rng = np.random.default_rng(3)
    a = rng.normal(size=(20, 6))
    b = a + rng.normal(scale=1e-2, size=a.shape)
    distance, angle = motion_errors(a, b, "ZXY")
    np.testing.assert_allclose(distance, np.linalg.norm(a[:, :3] - b[:, :3], axis=1))
    # Blender's ZXY Euler turns about Z first, then X, then Y (world axes): R = Ry @ Rx @ Rz,
    # scipy's extrinsic "zxy" with the angles in that order.
    ra = Rotation.from_euler("zxy", a[:, 3:][:, [2, 0, 1]])
    rb = Rotation.from_euler("zxy", b[:, 3:][:, [2, 0, 1]])
    np.testing.assert_allclose(angle, np.degrees((ra.inv() * rb).magnitude()), atol=1e-9)


def test_motion_errors_normalise_interpolated_quaternions():
    q = Rotation.from_rotvec([[0.0, 0.0, 0.3]]).as_quat(scalar_first=True)
    exact = np.column_stack([np.zeros((1, 3)), q])
    fitted = np.column_stack([np.ones((1, 3)), 2.5 * Rotation.from_rotvec([[0.0, 0.0, 0.31]]).as_quat(scalar_first=True)])
    distance, angle = motion_errors(exact, fitted, "QUATERNION", metric=2 * np.eye(3))
    assert distance[0] == pytest.approx(2 * np.sqrt(3))
    assert angle[0] == pytest.approx(np.degrees(0.01), rel=1e-9)


def _motion(frames: int, seed: int, wobble: float) -> tuple[np.ndarray, np.ndarray]:
    """A smooth random motion: positions from a few sines, rotations from a smooth rotation vector."""
    rng = np.random.default_rng(seed)
    t = np.linspace(1.0, float(frames), (frames - 1) * SUBFRAMES + 1)
    x = (t - 1) / (frames - 1)
    amp, freq, phase = rng.uniform(0.5, 3, (3, 3)), rng.uniform(0.3, 2.5, (3, 3)), rng.uniform(0, 6, (3, 3))
    pos = np.stack([sum(amp[k, j] * np.sin(freq[k, j] * np.pi * x * wobble + phase[k, j]) for j in range(3))
                    for k in range(3)], axis=1)
    rotvec = np.stack([np.sin(np.pi * x * rng.uniform(0.5, 2) + rng.uniform(0, 6)) for _ in range(3)], axis=1)
    q = Rotation.from_rotvec(rotvec).as_quat(scalar_first=True)
    # Hemisphere-continuous, as a bake writes them.
    flips = np.concatenate([[1.0], np.cumprod(np.sign(np.einsum("ij,ij->i", q[:-1], q[1:])))])
    return t, np.column_stack([pos, q * flips[:, None]])


@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 10_000), frames=st.integers(20, 200), wobble=st.floats(0.5, 4.0),
       tolerance=st.sampled_from([1e-2, 1e-3, 1e-4, 1e-5]), angle=st.sampled_from([0.01, 0.05, 0.5]))
def test_a_fit_never_exceeds_its_tolerance_at_frames_half_frames_and_sub_frames(seed, frames, wobble, tolerance, angle):
    t, v = _motion(frames, seed, wobble)
    fit = reduce_keys(t, v, "QUATERNION", tolerance, angle)
    assert fit.times[0] == t[0] and fit.times[-1] == t[-1]
    # Blender's evaluation of the keys and handles the fit writes, as it stores them (float32),
    # not the fit's own Hermite form.
    left, right = (h.astype(np.float32).astype(float) for h in fit.handles())
    co_t, co_v = fit.times.astype(np.float32).astype(float), fit.values.astype(np.float32).astype(float)
    got = np.column_stack([
        evaluate_bezier(np.column_stack([co_t, co_v[:, j]]), left[:, j], right[:, j], t)
        for j in range(v.shape[1])
    ])
    distance = np.linalg.norm(got[:, :3] - v[:, :3], axis=1)
    qa = v[:, 3:] / np.linalg.norm(v[:, 3:], axis=1, keepdims=True)
    qb = got[:, 3:] / np.linalg.norm(got[:, 3:], axis=1, keepdims=True)
    angles = np.degrees((Rotation.from_quat(qa, scalar_first=True).inv() * Rotation.from_quat(qb, scalar_first=True))
                        .magnitude())
    assert distance.max() <= tolerance * (1 + 1e-6)
    assert angles.max() <= angle * (1 + 1e-6)
    assert fit.max_distance == pytest.approx(distance.max(), rel=1e-6, abs=1e-12)


@pytest.mark.parametrize("rotation", ["QUATERNION", "XYZ"])
def test_counts_fall_as_the_tolerance_grows(rotation):
    t, v = _motion(250, 7, 2.0)
    if rotation == "XYZ":
        euler = Rotation.from_quat(v[:, 3:], scalar_first=True).as_euler("xyz")
        v = np.column_stack([v[:, :3], np.unwrap(euler, axis=0)])
    counts = [len(reduce_keys(t, v, rotation, tol, 0.05).times) for tol in (1e-5, 1e-4, 1e-3, 1e-2)]
    assert counts == sorted(counts, reverse=True) and counts[0] > counts[-1]
    assert counts[-1] < 250 / 4


def test_a_straight_constant_motion_needs_two_keys():
    t = np.linspace(1.0, 100.0, 99 * SUBFRAMES + 1)
    v = np.column_stack([t, 2 * t, np.zeros_like(t), np.ones_like(t), np.zeros((len(t), 3))])
    fit = reduce_keys(t, v, "QUATERNION", 1e-6, 1e-3)
    np.testing.assert_array_equal(fit.times, [1.0, 100.0])
    assert fit.max_distance < 1e-9


@pytest.mark.parametrize(("kwargs", "message"), [
    ({"tolerance": 0.0}, "`key_tolerance` must be a positive number, got 0.0"),
    ({"tolerance": float("nan")}, "`key_tolerance` must be a positive number, got nan"),
    ({"angle_tolerance": -1.0}, "`angle_tolerance` must be a positive number, got -1.0"),
    ({"rotation": "XYZ"}, "`values` must have 3 location and 3 rotation channels for XYZ, got 7"),
    ({"rotation": "QXY"}, "`rotation` must be QUATERNION or an Euler order"),
])
def test_bad_arguments_are_named(kwargs, message):
    t, v = _motion(20, 1, 1.0)
    args = {"rotation": "QUATERNION", "tolerance": 1e-3, "angle_tolerance": 0.05, **kwargs}
    with pytest.raises(InvalidParameterError, match=message.replace("(", r"\(")):
        reduce_keys(t, v, args["rotation"], args["tolerance"], args["angle_tolerance"])


def test_a_corner_at_a_joint_gets_one_key_with_a_slope_each_side():
    # Straight at one speed, then straight at another from t = 10.3 (between samples): a
    # corner of the velocity that Hermite segments cannot round within the tolerance.
    grid = np.linspace(1.0, 30.0, 29 * SUBFRAMES + 1)
    t = np.union1d(grid, [10.3])
    x = np.where(t < 10.3, 0.5 * t, 0.5 * 10.3 + 2.0 * (t - 10.3))
    v = np.column_stack([x, np.zeros((len(t), 2)), np.ones(len(t)), np.zeros((len(t), 3))])
    joint = int(np.searchsorted(t, 10.3))
    with_joint = reduce_keys(t, v, "QUATERNION", 1e-6, 0.05, joints=[joint])
    np.testing.assert_allclose(with_joint.times, [1.0, 10.3, 30.0])
    np.testing.assert_array_equal(with_joint.corner, [False, True, False])
    np.testing.assert_allclose(with_joint.left_slopes[1, 0], 0.5, rtol=1e-9)
    np.testing.assert_allclose(with_joint.right_slopes[1, 0], 2.0, rtol=1e-9)
    assert with_joint.max_distance <= 1e-6  # float32 keys: values up to 40
    without = reduce_keys(t, v, "QUATERNION", 1e-6, 0.05)
    assert len(without.times) > len(with_joint.times) and without.max_distance <= 1e-6
    # A joint where nothing turns is no corner: no key is forced there.
    straight = np.column_stack([0.5 * t, np.zeros((len(t), 2)), np.ones(len(t)), np.zeros((len(t), 3))])
    assert len(reduce_keys(t, straight, "QUATERNION", 1e-6, 0.05, joints=[joint]).times) == 2
