"""Quaternions and Euler angles against scipy.spatial.transform (scalar-first named)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from pathglide.core.errors import InvalidParameterError
from pathglide.core.rotations.matrices import (
    EULER_ORDERS,
    euler_continuous,
    euler_from_matrix,
    hemisphere_continuous,
    matrix_from_quaternion,
    quaternion_from_matrix,
)

seeds = st.integers(0, 2**32 - 1)


def random_rotations(seed: int, n: int = 50) -> Rotation:
    return Rotation.random(n, random_state=seed)


@given(seeds)
def test_quaternion_from_matrix_matches_scipy(seed):
    r = random_rotations(seed)
    got = quaternion_from_matrix(r.as_matrix())
    want = r.as_quat(scalar_first=True)
    # q and -q are the same rotation; compare up to sign.
    sign = np.sign(np.einsum("ij,ij->i", got, want))
    np.testing.assert_allclose(got, want * sign[:, None], atol=1e-12)
    assert np.all(got[:, 0] >= 0)


def test_quaternion_of_half_turns_is_accurate():
    # Trace -1: the w-first formula alone is ill-conditioned here.
    mats = np.array([np.diag([1, -1, -1]), np.diag([-1, 1, -1]), np.diag([-1, -1, 1])], float)
    q = quaternion_from_matrix(mats)
    np.testing.assert_allclose(np.abs(q), np.eye(4)[1:], atol=1e-15)
    np.testing.assert_allclose(matrix_from_quaternion(q), mats, atol=1e-15)


@given(seeds)
def test_matrix_quaternion_round_trip(seed):
    m = random_rotations(seed).as_matrix()
    np.testing.assert_allclose(matrix_from_quaternion(quaternion_from_matrix(m)), m, atol=1e-12)


@given(seeds)
def test_hemisphere_continuity(seed):
    rng = np.random.default_rng(seed)
    q = random_rotations(seed, 40).as_quat(scalar_first=True)
    flips = rng.choice([-1.0, 1.0], size=40)
    out = hemisphere_continuous(q * flips[:, None])
    assert np.all(np.einsum("ij,ij->i", out[1:], out[:-1]) >= 0)
    np.testing.assert_allclose(np.abs(np.einsum("ij,ij->i", out, q)), 1.0, atol=1e-12)  # same rotations


def _blender_to_scipy(order: str) -> str:
    # Blender "XYZ": X applied first, R = Rz Ry Rx; scipy extrinsic "xyz" is the same.
    return order.lower()


@pytest.mark.parametrize("order", EULER_ORDERS)
@given(seed=seeds)
def test_euler_from_matrix_matches_scipy(order, seed):
    r = random_rotations(seed, 30)
    got = euler_from_matrix(r.as_matrix(), order)
    # Back to a matrix through scipy, with the angles taken in the order's sequence.
    seq = _blender_to_scipy(order)
    angles = np.stack([got[:, "xyz".index(c)] for c in seq], axis=1)
    back = Rotation.from_euler(seq, angles).as_matrix()
    np.testing.assert_allclose(back, r.as_matrix(), atol=1e-10)
    middle = "xyz".index(seq[1])
    assert np.all(np.abs(got[:, middle]) <= np.pi / 2 + 1e-12)


@pytest.mark.parametrize("order", EULER_ORDERS)
def test_euler_at_gimbal_lock(order):
    seq = order.lower()
    angles = np.array([[0.3, np.pi / 2, -0.4], [0.2, -np.pi / 2, 0.1]])
    m = Rotation.from_euler(seq, angles).as_matrix()
    got = euler_from_matrix(m, order)
    back = Rotation.from_euler(seq, np.stack([got[:, "xyz".index(c)] for c in seq], 1)).as_matrix()
    np.testing.assert_allclose(back, m, atol=1e-9)


@pytest.mark.parametrize("order", EULER_ORDERS)
def test_euler_continuous_removes_jumps_and_keeps_rotations(order):
    # A steady spin about every axis: principal angles wrap, continuous ones must not.
    t = np.linspace(0, 1, 400)
    seq = order.lower()
    angles = np.stack([4 * np.pi * t, 1.2 * np.sin(6 * t), -3 * np.pi * t], axis=1)
    m = Rotation.from_euler(seq, angles).as_matrix()
    e = euler_continuous(euler_from_matrix(m, order), order)
    assert np.max(np.abs(np.diff(e, axis=0))) < 0.2
    back = Rotation.from_euler(seq, np.stack([e[:, "xyz".index(c)] for c in seq], 1)).as_matrix()
    np.testing.assert_allclose(back, m, atol=1e-9)


def test_bad_shapes_and_orders():
    with pytest.raises(InvalidParameterError, match="shape"):
        quaternion_from_matrix(np.eye(4))
    with pytest.raises(InvalidParameterError, match="Unknown Euler order 'XXY'"):
        euler_from_matrix(np.eye(3), "XXY")
    with pytest.raises(InvalidParameterError, match=r"shape \(F, 4\)"):
        hemisphere_continuous(np.zeros(4))


@pytest.mark.parametrize("order", EULER_ORDERS)
@given(seed=seeds)
def test_matrix_from_euler_matches_scipy_and_inverts(order, seed):
    from pathglide.core.rotations.matrices import matrix_from_euler

    rng = np.random.default_rng(seed)
    e = rng.uniform(-np.pi, np.pi, size=(20, 3))
    seq = order.lower()
    want = Rotation.from_euler(seq, np.stack([e[:, "xyz".index(c)] for c in seq], 1)).as_matrix()
    np.testing.assert_allclose(matrix_from_euler(e, order), want, atol=1e-12)
    np.testing.assert_allclose(matrix_from_euler(euler_from_matrix(want, order), order), want, atol=1e-10)
