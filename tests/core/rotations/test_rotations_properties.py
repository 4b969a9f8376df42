"""Properties of rotations (hypothesis): matrix/quaternion and Euler round trips against scipy,
continuous Euler angles, slerp on the great arc, orthonormal frames when forward is nearly up.
Strategies: ``tests/support/strategies.py``."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation
from strategies import AXES, AXIS_PAIRS, examples, seeds, unit

from pathglide.core.rotations.frames import rotation_from_forward_up
from pathglide.core.rotations.matrices import (
    EULER_ORDERS,
    euler_continuous,
    euler_from_matrix,
    matrix_from_quaternion,
    quaternion_from_matrix,
)
from pathglide.core.rotations.quaternion import slerp


@st.composite
def unit_quaternions(draw):
    """Random unit quaternions, with half turns (w = 0) and near-identity ones over-represented."""
    rng = np.random.default_rng(draw(seeds))
    kind = draw(st.sampled_from(["random", "half-turn", "tiny", "near-half-turn"]))
    axis = unit(rng.normal(size=3))
    if kind == "random":
        return unit(rng.normal(size=4))
    angle = {"half-turn": math.pi, "tiny": 10 ** rng.uniform(-12, -3), "near-half-turn": math.pi - 10 ** rng.uniform(-12, -3)}[kind]
    q = np.concatenate([[math.cos(angle / 2)], math.sin(angle / 2) * axis])
    return q * rng.choice([-1.0, 1.0])


@settings(max_examples=examples(100))
@given(unit_quaternions())
def test_rotation_matrix_and_quaternion_round_trips(q):
    """Half turns and tiny turns included: M -> q -> M gives M back, q -> M is scipy's matrix, and M -> q gives +-q (w >= 0)."""
    want = Rotation.from_quat(q[[1, 2, 3, 0]]).as_matrix()
    np.testing.assert_allclose(matrix_from_quaternion(quaternion_from_matrix(want)), want, atol=1e-14)
    m = matrix_from_quaternion(q)
    np.testing.assert_allclose(m, want, atol=1e-14)
    back = quaternion_from_matrix(m)
    sign = 1.0 if float(np.dot(back, q)) >= 0 else -1.0
    np.testing.assert_allclose(back, sign * q, atol=1e-13)
    assert back[0] >= 0.0
    np.testing.assert_allclose(np.linalg.norm(back), 1.0, atol=1e-15)


@pytest.mark.parametrize("order", EULER_ORDERS)
@settings(max_examples=examples(15))
@given(first=st.floats(-math.pi + 1e-6, math.pi - 1e-6), middle=st.floats(-math.pi / 2 + 1e-4, math.pi / 2 - 1e-4),
       last=st.floats(-math.pi + 1e-6, math.pi - 1e-6))
def test_euler_angles_in_the_principal_range_round_trip(order, first, middle, last):
    """For every order: angles with |middle| < pi/2 and the others in (-pi, pi) come back from scipy's matrix unchanged."""
    seq = order.lower()
    by_role = {seq[0]: first, seq[1]: middle, seq[2]: last}
    e = np.array([by_role["x"], by_role["y"], by_role["z"]])
    m = Rotation.from_euler(seq, [first, middle, last]).as_matrix()
    got = euler_from_matrix(m, order)
    # 1/cos(middle) amplifies rounding of the outer angles near gimbal lock
    np.testing.assert_allclose(got, e, atol=1e-12 / math.cos(middle) + 1e-13)


@pytest.mark.parametrize("order", EULER_ORDERS)
@settings(max_examples=examples(10))
@given(seed=seeds, n=st.integers(2, 40), step=st.floats(0.01, 3.0))
def test_euler_continuous_never_steps_more_than_pi_and_keeps_the_rotations(order, seed, n, step):
    """euler_continuous: every angle moves at most pi per frame, the first frame is kept, the rotations are unchanged."""
    rng = np.random.default_rng(seed)
    rv = np.cumsum(rng.normal(size=(n, 3)) * step, axis=0)  # a random walk of rotations, small or large steps
    m = Rotation.from_rotvec(rv).as_matrix()
    raw = euler_from_matrix(m, order) + 2 * math.pi * rng.integers(-2, 3, size=(n, 3))
    e = euler_continuous(raw, order)
    assert np.all(np.abs(np.diff(e, axis=0)) <= math.pi + 1e-9)
    np.testing.assert_array_equal(e[0], raw[0])
    seq = order.lower()
    back = Rotation.from_euler(seq, np.stack([e[:, "xyz".index(c)] for c in seq], axis=1)).as_matrix()
    np.testing.assert_allclose(back, m, atol=1e-9)


@settings(max_examples=examples(100))
@given(unit_quaternions(), unit_quaternions(), st.floats(0.0, 1.0))
def test_slerp_lies_on_the_great_arc(q0, q1, u):
    """angle(q0, q) + angle(q, q1) = angle(q0, q1) (scipy's rotation angles), q unit and in the plane of q0, q1."""
    q = slerp(q0, q1, u)
    r0, r1, r = (Rotation.from_quat(x[[1, 2, 3, 0]]) for x in (q0, q1, q))
    total = (r0.inv() * r1).magnitude()
    parts = (r0.inv() * r).magnitude() + (r.inv() * r1).magnitude()
    assert parts == pytest.approx(total, abs=1e-9)
    assert (r0.inv() * r).magnitude() == pytest.approx(u * total, abs=1e-9)
    np.testing.assert_allclose(np.linalg.norm(q), 1.0, atol=1e-14)
    basis = np.stack([q0, q1], axis=1)
    coef, *_ = np.linalg.lstsq(basis, q, rcond=None)
    if abs(abs(float(np.dot(q0, q1))) - 1.0) > 1e-6:  # the plane is defined
        np.testing.assert_allclose(basis @ coef, q, atol=1e-9)


@settings(max_examples=examples(20))
@given(seed=seeds, log_angle=st.floats(-8.9, 0.0), axes=st.sampled_from(AXIS_PAIRS))
def test_frames_stay_orthonormal_when_forward_is_nearly_up(seed, log_angle, axes):
    """rotation_from_forward_up: R^T R = I, det R = 1 and the forward column is forward, at any angle to up above the parallel threshold."""
    rng = np.random.default_rng(seed)
    up = unit(rng.normal(size=3))
    side = unit(np.cross(up, rng.normal(size=3)))
    # the drawn angle and a ladder down to just above the 1e-9 threshold, so every example covers the range
    angles = np.concatenate([[10.0**log_angle], 10.0 ** -np.arange(1.0, 9.0, 0.5)])
    forward = unit(np.cos(angles)[:, None] * up + np.sin(angles)[:, None] * side)
    rot, filled = rotation_from_forward_up(forward, up, *axes)
    assert not filled.any()
    (fi, fs), _ = AXES[axes[0]], AXES[axes[1]]
    np.testing.assert_allclose(rot[:, :, fi] * fs, forward, atol=1e-15)
    np.testing.assert_allclose(np.linalg.det(rot), 1.0, atol=1e-12)
    np.testing.assert_allclose(np.einsum("fji,fjk->fik", rot, rot), np.broadcast_to(np.eye(3), rot.shape), atol=1e-12)
