"""The cases reported in issue #19, one test each: silent wrong results and raw numpy
errors that are now right answers or errors naming the argument.  References: scipy's
``Rotation`` (scalar first)."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from pathglide.core.errors import InvalidParameterError
from pathglide.core.rotations import frames as F
from pathglide.core.rotations import matrices as M
from pathglide.core.rotations import quaternion as Q


@pytest.fixture(autouse=True)
def _warnings_are_errors():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        yield


def refuses(call, parameter, match):
    with pytest.raises(InvalidParameterError, match=match) as info:
        call()
    assert info.value.parameter == parameter
    assert f"`{parameter}`" in str(info.value)


def test_slerp_of_three_vectors_is_refused():
    # was: a 3-vector came back
    refuses(lambda: Q.slerp([1.0, 0, 0], [0.0, 1, 0], 0.5), "q0", r"`q0` must have shape \(\.\.\., 4\) \(w, x, y, z\), got \(3,\)")
    refuses(lambda: Q.slerp([1.0, 0, 0, 0], [0.0, 1, 0], 0.5), "q1", r"shape \(\.\.\., 4\)")


def test_slerp_normalises_non_unit_keys_and_refuses_the_zero_one():
    # was: |result| = sqrt(2) for keys of length 2; a zero key gave a non-unit result
    got = Q.slerp([2.0, 0, 0, 0], [0.0, 2, 0, 0], 0.5)
    np.testing.assert_allclose(got, [np.sqrt(0.5), np.sqrt(0.5), 0, 0], atol=1e-16)
    np.testing.assert_allclose(Q.slerp([1e300, 0, 0, 0], [0.0, 1e-10, 0, 0], 0.5), got, atol=1e-16)
    # "zero" is a length of at most 1e-12 (no rotation to speak of)
    refuses(lambda: Q.slerp([1.0, 0, 0, 0], [0.0, 1e-13, 0, 0], 0.5), "q1", "`q1` has a zero quaternion")
    refuses(lambda: Q.slerp([0.0, 0, 0, 0], [1.0, 0, 0, 0], 0.5), "q0", "`q0` has a zero quaternion")
    refuses(lambda: Q.slerp([[1.0, 0, 0, 0], [0, 0, 0, 0]], [1.0, 0, 0, 0], 0.5), "q0", r"at index \(1,\)")


def test_slerp_of_batches_that_do_not_broadcast_is_refused():
    # was: numpy's "operands could not be broadcast together"
    refuses(lambda: Q.slerp(np.ones((3, 4)), np.ones((2, 4)), 0.5), "q1", r"`q1` does not broadcast against `q0`")
    refuses(lambda: Q.slerp(np.ones((3, 4)), np.ones((3, 4)), np.ones(2)), "u", "`u` does not broadcast")


def test_half_turn_keys_keep_their_signs_when_normalised():
    # q0 · q1 = 0 exactly as given; after normalisation the rounding could make it -1e-17
    q0, q1 = np.array([3.0, -3.0, -2.0, -1.0]), np.array([-1.0, 1.0, -3.0, 0.0])
    assert q0 @ q1 == 0.0
    u = np.linspace(0, 1, 5)
    a, b = q0 / np.linalg.norm(q0), q1 / np.linalg.norm(q1)
    want = np.sin((1 - u) * np.pi / 2)[:, None] * a + np.sin(u * np.pi / 2)[:, None] * b
    np.testing.assert_allclose(Q.slerp(q0, q1, u), want, atol=1e-15)
    keys = Q.hemisphere_keys([q0, q1])
    np.testing.assert_allclose(keys, [a, b], atol=1e-16)


def test_matrix_of_the_zero_quaternion_is_refused():
    # was: NaN with a RuntimeWarning
    refuses(lambda: M.matrix_from_quaternion([0.0, 0, 0, 0]), "quaternion", "zero quaternion")
    refuses(lambda: M.matrix_from_quaternion([[1.0, 0, 0, 0], [np.nan, 0, 0, 1]]), "quaternion", r"non-finite .* at index \(1,\)")


def test_quaternion_of_the_zero_matrix_is_refused():
    # was: the identity
    refuses(lambda: M.quaternion_from_matrix(np.zeros((3, 3))), "matrix", "`matrix` is singular")
    refuses(lambda: M.quaternion_from_matrix(np.stack([np.eye(3), np.zeros((3, 3))])), "matrix", r"singular at index \(1,\)")


def test_quaternion_of_a_non_orthonormal_matrix_is_its_nearest_rotations():
    # was: an error 4.5 times larger than scipy's projection (Shepperd on the raw matrix)
    rng = np.random.default_rng(1)
    m = Rotation.random(200, random_state=2).as_matrix() + rng.normal(size=(200, 3, 3)) * 0.1
    m = m[np.linalg.det(m) > 0.1]
    want = Rotation.from_matrix(m)  # scipy: orthogonal Procrustes (the nearest rotation)
    got = M.quaternion_from_matrix(m)
    sign = np.sign(np.sum(got * want.as_quat(scalar_first=True), axis=-1))[:, None]
    np.testing.assert_allclose(got, sign * want.as_quat(scalar_first=True), atol=1e-12)
    ours = np.linalg.norm(M.matrix_from_quaternion(got) - m, axis=(1, 2))
    theirs = np.linalg.norm(want.as_matrix() - m, axis=(1, 2))
    assert np.all(ours <= theirs + 1e-12)
    # a scaled rotation (an object's scale, per axis) is that rotation
    r = Rotation.random(5, random_state=3)
    scaled = r.as_matrix() * [2.0, 0.5, 7.0]
    np.testing.assert_allclose(M.matrix_from_quaternion(M.quaternion_from_matrix(scaled)), r.as_matrix(), atol=1e-14)
    np.testing.assert_allclose(M.euler_from_matrix(scaled), M.euler_from_matrix(r.as_matrix()), atol=1e-13)


def test_singular_and_reflecting_matrices_are_refused_by_index():
    flat = np.diag([1.0, 1.0, 0.0])
    mirror = np.diag([1.0, 1.0, -1.0])
    for fn in (M.quaternion_from_matrix, M.euler_from_matrix, M.nearest_rotations):
        refuses(lambda fn=fn: fn(np.stack([np.eye(3), flat])), "matrix", r"singular at index \(1,\)")
        refuses(lambda fn=fn: fn(np.stack([[np.eye(3), np.eye(3)], [np.eye(3), mirror]])), "matrix",
                r"reflection at index \(1, 1\)")


def test_euler_of_a_matrix_that_is_not_3x3_is_refused():
    # was: a 4x4 accepted (its top-left corner read), a 2x2 an IndexError
    refuses(lambda: M.euler_from_matrix(np.eye(4)), "matrix", r"`matrix` must have shape \(\.\.\., 3, 3\), got \(4, 4\)")
    refuses(lambda: M.euler_from_matrix(np.eye(2)), "matrix", r"got \(2, 2\)")


def test_a_borrowed_up_parallel_to_the_forward_is_replaced():
    # Every sample's up is parallel to its forward, and the one borrowed by the last
    # sample (after the fallback) is parallel to that sample's forward: it had a zero column.
    forward = np.array([[-2.0, -2.0, 0.0], [-1.0, 2.0, 0.0], [0.0, 0.0, 1.0]])
    rot, filled = F.rotation_from_forward_up(forward, forward, "+X", "+Y")
    assert filled.all()
    np.testing.assert_allclose(np.swapaxes(rot, 1, 2) @ rot, np.broadcast_to(np.eye(3), rot.shape), atol=1e-15)
    np.testing.assert_allclose(np.linalg.det(rot), 1.0, atol=1e-15)


def test_perpendicular_to_a_hint_within_rounding_of_the_direction_is_orthogonal():
    d = np.array([[0.12573022, -0.13210486, 0.64042265]])
    hint = d.astype(np.float32).astype(np.float64)  # within 1e-8 of d
    r = F.perpendicular_to(d, hint)
    unit = d / np.linalg.norm(d)
    assert abs(float(r[0] @ unit[0])) < 1e-15
