"""Quaternion algebra and interpolation: products, rotations, log/exp, slerp, Bézier, squad.

References are independent of the code under test: ``scipy.spatial.transform``
(``Rotation`` for products, rotated vectors and relative angles; ``Slerp``), slerp
evaluated in 50-digit arithmetic with ``mpmath``, and closed forms for keys that all
turn about one axis (where slerp is linear in the angle, so a quaternion Bézier curve
is the scalar Bézier curve of the angles and the key interpolation is a cubic Hermite
curve, ``scipy.interpolate.CubicHermiteSpline``).  Angular velocities are measured
by finite differences of the results.
"""

from __future__ import annotations

import mpmath
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.interpolate import CubicHermiteSpline
from scipy.spatial.transform import Rotation, Slerp

from pathglide.core.errors import InvalidParameterError
from pathglide.core.rotations import quaternion as Q

METHODS = ("nlerp", "slerp", "bezier", "squad")
seeds = st.integers(0, 2**32 - 1)


# ------------------------------------------------------------------ helpers (scipy-based)
def rot(q) -> Rotation:
    """scipy Rotation of (w, x, y, z) quaternions (scipy is scalar-last)."""
    q = np.asarray(q, float)
    return Rotation.from_quat(q[..., [1, 2, 3, 0]])


def wxyz(r: Rotation) -> np.ndarray:
    return r.as_quat()[..., [3, 0, 1, 2]]


def random_unit(rng, n=None) -> np.ndarray:
    q = rng.normal(size=(4,) if n is None else (n, 4))
    return q / np.linalg.norm(q, axis=-1, keepdims=True)


def same_rotation(a, b, atol) -> None:
    """a and b are equal up to the sign of each quaternion."""
    a, b = np.atleast_2d(a), np.atleast_2d(b)
    err = np.minimum(np.abs(a - b).max(axis=-1), np.abs(a + b).max(axis=-1))
    assert err.max() <= atol, f"largest difference {err.max():.3g} (sign-free)"


def relative_rotvec(a, b) -> np.ndarray:
    """Body-frame rotation vector taking rotation a to rotation b (scipy)."""
    return (rot(a).inv() * rot(b)).as_rotvec()


def about_axis(angles, axis) -> np.ndarray:
    """Quaternions of rotations by ``angles`` about one unit ``axis``, written out."""
    a = np.asarray(angles, float)[..., None]
    return np.concatenate([np.cos(a / 2), np.sin(a / 2) * np.asarray(axis, float)], axis=-1)


def random_walk_keys(rng, n, step=0.6) -> np.ndarray:
    """Keys whose consecutive rotations are well under a half-turn apart."""
    rv = np.cumsum(rng.normal(size=(n, 3)) * step, axis=0)
    return wxyz(Rotation.from_rotvec(rv))


# ------------------------------------------------------------------ conversion and algebra
def test_scalar_last_conversion_moves_w():
    np.testing.assert_array_equal(Q.from_xyzw([1.0, 2.0, 3.0, 4.0]), [4.0, 1.0, 2.0, 3.0])
    np.testing.assert_array_equal(Q.to_xyzw([[4.0, 1.0, 2.0, 3.0]]), [[1.0, 2.0, 3.0, 4.0]])
    with pytest.raises(InvalidParameterError, match=r"shape \(\.\.\., 4\)"):
        Q.from_xyzw([1.0, 2.0, 3.0])


@settings(max_examples=50, deadline=None)
@given(seed=seeds)
def test_multiply_and_rotate_match_scipy_composition_and_apply(seed):
    rng = np.random.default_rng(seed)
    a, b = random_unit(rng, 8), random_unit(rng, 8)
    v = rng.normal(size=(8, 3)) * 5
    # multiply(a, b): b first, then a — scipy's a * b.
    same_rotation(Q.multiply(a, b), wxyz(rot(a) * rot(b)), 1e-14)
    np.testing.assert_allclose(Q.rotate(a, v), rot(a).apply(v), atol=1e-13)
    np.testing.assert_allclose(Q.rotate(Q.conjugate(a), v), rot(a).inv().apply(v), atol=1e-13)
    # the scalar-last conversion agrees with scipy's own reading of the components
    np.testing.assert_allclose(Rotation.from_quat(Q.to_xyzw(a)).apply(v), Q.rotate(a, v), atol=1e-13)
    same_rotation(Q.from_xyzw(rot(a).as_quat()), a, 1e-15)


def test_hamilton_units():
    one, i, j, k = np.eye(4)
    np.testing.assert_array_equal(Q.multiply(i, j), k)
    np.testing.assert_array_equal(Q.multiply(j, i), -k)
    np.testing.assert_array_equal(Q.multiply(i, i), -one)
    np.testing.assert_array_equal(Q.multiply(Q.multiply(i, j), k), -one)


def test_normalised_and_its_errors():
    np.testing.assert_allclose(Q.normalised([[0.0, 3.0, 0.0, 4.0]]), [[0.0, 0.6, 0.0, 0.8]], atol=1e-16)
    with pytest.raises(InvalidParameterError, match=r"`keys` has a zero .* at index \(1,\)"):
        Q.normalised([[1.0, 0, 0, 0], [0.0, 0, 0, 0]], "keys")
    with pytest.raises(InvalidParameterError, match="non-finite"):
        Q.normalised([np.nan, 0, 0, 1.0])


@settings(max_examples=50, deadline=None)
@given(seed=seeds)
def test_log_exp_match_scipy_rotation_vectors(seed):
    rng = np.random.default_rng(seed)
    q = random_unit(rng, 16)
    q[q[:, 0] < 0] *= -1  # scipy's rotation vectors have angle <= pi: the w >= 0 half
    np.testing.assert_allclose(Q.log(q), rot(q).as_rotvec() / 2, atol=1e-13)
    v = rng.normal(size=(16, 3))
    same_rotation(Q.exp(v), wxyz(Rotation.from_rotvec(2 * v)), 1e-13)
    np.testing.assert_allclose(np.linalg.norm(Q.exp(v), axis=-1), 1.0, atol=1e-15)


@settings(max_examples=50, deadline=None)
@given(seed=seeds, tiny=st.floats(1e-150, 1e-7), sign=st.sampled_from([-1.0, 1.0]))
def test_exp_of_log_is_the_identity_on_unit_quaternions(seed, tiny, sign):
    rng = np.random.default_rng(seed)
    q = random_unit(rng, 16)
    np.testing.assert_allclose(Q.exp(Q.log(q)), q, atol=1e-14)
    # and within `tiny` of ±1 (w near -1 is a rotation near a full turn; -1 itself
    # has no axis, see below)
    n = rng.normal(size=3)
    n /= np.linalg.norm(n)
    near = np.array([np.concatenate([[sign * np.cos(tiny)], np.sin(tiny) * n])])
    np.testing.assert_allclose(Q.exp(Q.log(near)), near, atol=1e-15)


def test_log_near_minus_one_is_near_pi():
    # Found while writing these tests (w < 0 with a vector part below 1e-8 took the
    # small-angle series); fixed in 79e8d20.  φ = π - ε about +x:
    eps = 1e-9
    q = np.array([-np.cos(eps), np.sin(eps), 0.0, 0.0])
    np.testing.assert_allclose(Q.log(q), [np.pi - eps, 0.0, 0.0], rtol=1e-12)
    np.testing.assert_allclose(Q.exp(Q.log(q)), q, atol=1e-15)
    # q = -1 has no axis: zero, whose exp +1 is the same rotation
    np.testing.assert_array_equal(Q.log([-1.0, 0.0, 0.0, 0.0]), [0.0, 0.0, 0.0])


@settings(max_examples=50, deadline=None)
@given(seed=seeds)
def test_angle_between_matches_scipy_and_ignores_sign(seed):
    rng = np.random.default_rng(seed)
    a, b = random_unit(rng, 10), random_unit(rng, 10)
    want = (rot(a).inv() * rot(b)).magnitude()
    np.testing.assert_allclose(Q.angle_between(a, b), want, atol=1e-13)
    np.testing.assert_allclose(Q.angle_between(a, -b), want, atol=1e-13)


def test_angle_between_tiny_and_half_turn_angles():
    axis = np.array([0.0, 0.6, 0.8])
    for angle in (1e-12, 1e-9, 1e-5, np.pi - 1e-7, np.pi):
        q = about_axis(angle, axis)
        assert Q.angle_between(np.array([1.0, 0, 0, 0]), q) == pytest.approx(angle, rel=1e-12)


# ------------------------------------------------------------------ slerp
@settings(max_examples=50, deadline=None)
@given(seed=seeds)
def test_slerp_matches_scipy_slerp(seed):
    rng = np.random.default_rng(seed)
    q0, q1 = random_unit(rng), random_unit(rng)
    u = np.linspace(0.0, 1.0, 11)
    want = wxyz(Slerp([0.0, 1.0], rot(np.stack([q0, q1])))(u))
    same_rotation(Q.slerp(q0, q1, u), want, 1e-12)


@settings(max_examples=50, deadline=None)
@given(seed=seeds)
def test_slerp_turns_at_constant_angular_velocity(seed):
    rng = np.random.default_rng(seed)
    q0, q1 = random_unit(rng), random_unit(rng)
    total = (rot(q0).inv() * rot(q1)).magnitude()  # the shorter way round, <= pi
    u = np.linspace(0.0, 1.0, 21)
    got = Q.slerp(q0, q1, u)
    turned = (rot(np.broadcast_to(q0, got.shape)).inv() * rot(got)).magnitude()
    np.testing.assert_allclose(turned, u * total, atol=1e-12)
    # and about one fixed axis: every step is the same rotation
    steps = relative_rotvec(got[:-1], got[1:])
    np.testing.assert_allclose(steps, np.broadcast_to(steps[0], steps.shape), atol=1e-12)


@settings(max_examples=50, deadline=None)
@given(seed=seeds)
def test_slerp_takes_the_shortest_arc_whatever_the_sign_of_q1(seed):
    rng = np.random.default_rng(seed)
    q0, q1 = random_unit(rng), random_unit(rng)
    u = np.linspace(0.0, 1.0, 9)
    same_rotation(Q.slerp(q0, q1, u), Q.slerp(q0, -q1, u), 1e-14)
    # without shortest, -q1 goes the long way: 2 pi minus the angle at u = 1/2, halved.
    short = (rot(q0).inv() * rot(q1)).magnitude()
    far = q1 if q0 @ q1 < 0 else -q1
    mid = Q.slerp(q0, far, 0.5, shortest=False)
    assert (rot(q0).inv() * rot(mid)).magnitude() == pytest.approx(np.pi - short / 2, abs=1e-9)


def test_half_turn_keeps_q1_as_given():
    # q0 · q1 = 0 exactly: both ways round are a half-turn.  Pathglide keeps q1's sign,
    # so slerp is sin((1-u)π/2) q0 + sin(uπ/2) q1, and -q1 turns the other way.
    u = np.linspace(0.0, 1.0, 9)
    w0, w1 = np.sin((1 - u) * np.pi / 2)[:, None], np.sin(u * np.pi / 2)[:, None]
    for q0, q1 in (
        ([1.0, 0, 0, 0], [0.0, 0, 0, 1]),
        ([0.5, 0.5, 0.5, 0.5], [0.5, -0.5, 0.5, -0.5]),
        ([0.5, 0.5, 0.5, 0.5], [-0.5, 0.5, -0.5, 0.5]),
    ):
        q0, q1 = np.array(q0), np.array(q1)
        assert q0 @ q1 == 0.0
        np.testing.assert_allclose(Q.slerp(q0, q1, u), w0 * q0 + w1 * q1, atol=1e-15)
    # The two signs of a half-turn key give opposite quarter-turns at u = 1/2.
    a = Q.slerp([1.0, 0, 0, 0], [0.0, 0, 0, 1], 0.5)
    b = Q.slerp([1.0, 0, 0, 0], [0.0, 0, 0, -1], 0.5)
    np.testing.assert_allclose(rot(a).as_rotvec(), [0, 0, np.pi / 2], atol=1e-15)
    np.testing.assert_allclose(rot(b).as_rotvec(), [0, 0, -np.pi / 2], atol=1e-15)
    # Keys a half-turn apart keep their signs too (no hemisphere flip at dot 0).
    for sign in (1.0, -1.0):
        keys = np.array([[1.0, 0, 0, 0], [0.0, 0, 0, sign]])
        for method in ("slerp", "bezier", "squad"):
            mid = Q.interpolate_keys(keys, [0.0, 1.0], [0.5], method)[0]
            np.testing.assert_allclose(rot(mid).as_rotvec(), [0, 0, sign * np.pi / 2], atol=1e-12)


def _mp_slerp(q0, q1, u):
    """slerp in 50-digit arithmetic from the float inputs (shortest arc)."""
    with mpmath.workdps(50):
        a = [mpmath.mpf(float(x)) for x in q0]
        b = [mpmath.mpf(float(x)) for x in q1]
        na, nb = mpmath.sqrt(sum(x * x for x in a)), mpmath.sqrt(sum(x * x for x in b))
        a, b = [x / na for x in a], [x / nb for x in b]
        if sum(x * y for x, y in zip(a, b)) < 0:
            b = [-x for x in b]
        dm = mpmath.sqrt(sum((x - y) ** 2 for x, y in zip(a, b)))
        dp = mpmath.sqrt(sum((x + y) ** 2 for x, y in zip(a, b)))
        th = 2 * mpmath.atan2(dm, dp)
        t = mpmath.mpf(float(u))
        w0, w1 = mpmath.sin((1 - t) * th) / mpmath.sin(th), mpmath.sin(t * th) / mpmath.sin(th)
        return np.array([float(w0 * x + w1 * y) for x, y in zip(a, b)])


@pytest.mark.parametrize("angle", [1e-9, 5e-7, 2e-6, 1e-3])
def test_slerp_of_tiny_angles_is_finite_unit_and_accurate(angle):
    # Rotation angles on both sides of the nlerp fallback (1e-6 on the 4-sphere).
    rng = np.random.default_rng(3)
    q0 = random_unit(rng)
    axis = np.array([0.36, 0.48, 0.8])
    q1 = Q.multiply(q0, about_axis(angle, axis))
    u = np.array([0.0, 0.1, 0.25, 0.5, 0.9, 1.0, 1.5])
    got = Q.slerp(q0, q1, u)
    assert np.all(np.isfinite(got))
    np.testing.assert_allclose(np.linalg.norm(got, axis=-1), 1.0, atol=2e-16)
    want = np.array([_mp_slerp(q0, q1, x) for x in u])
    np.testing.assert_allclose(got, want, atol=4e-16)


def test_slerp_of_equal_quaternions_is_that_quaternion():
    q = np.array([0.5, -0.5, 0.5, 0.5])
    np.testing.assert_allclose(Q.slerp(q, q, [0.0, 0.3, 1.0]), np.tile(q, (3, 1)), atol=2e-16)
    np.testing.assert_allclose(Q.slerp(q, -q, [0.0, 0.3, 1.0]), np.tile(q, (3, 1)), atol=2e-16)


@settings(max_examples=50, deadline=None)
@given(seed=seeds, log_angle=st.floats(-12.0, np.log10(np.pi)), u=st.floats(0.0, 1.0))
def test_slerp_is_unit_and_hits_its_ends(seed, log_angle, u):
    rng = np.random.default_rng(seed)
    q0 = random_unit(rng)
    axis = random_unit(rng)[:3]
    axis /= np.linalg.norm(axis)
    q1 = Q.multiply(q0, about_axis(10.0**log_angle, axis)) * rng.choice([-1.0, 1.0])
    assert np.linalg.norm(Q.slerp(q0, q1, u)) == pytest.approx(1.0, abs=1e-15)
    np.testing.assert_allclose(Q.slerp(q0, q1, 0.0), q0, atol=1e-15)
    same_rotation(Q.slerp(q0, q1, 1.0), q1, 1e-15)
    assert np.linalg.norm(Q.nlerp(q0, q1, u)) == pytest.approx(1.0, abs=1e-15)


@settings(max_examples=50, deadline=None)
@given(seed=seeds)
def test_nlerp_stays_on_the_arc_with_the_tangent_reparameterisation(seed):
    # (1-u) q0 + u q1 normalised lies at angle atan2(u sin θ, 1 - u + u cos θ) from q0.
    rng = np.random.default_rng(seed)
    q0, q1 = random_unit(rng), random_unit(rng)
    theta = (rot(q0).inv() * rot(q1)).magnitude() / 2
    u = np.linspace(0.0, 1.0, 11)
    alpha = np.arctan2(u * np.sin(theta), 1 - u + u * np.cos(theta))
    got = Q.nlerp(q0, q1, u)
    turned = (rot(np.broadcast_to(q0, got.shape)).inv() * rot(got)).magnitude()
    np.testing.assert_allclose(turned, 2 * alpha, atol=1e-12)
    same_rotation(got, Q.slerp(q0, q1, alpha / np.where(theta > 0, theta, 1.0)), 1e-12)


# ------------------------------------------------------------------ Bézier and squad, one axis
AXIS = np.array([2.0, -1.0, 2.0]) / 3.0


def bernstein(u, c):
    u = np.asarray(u, float)
    return (1 - u) ** 3 * c[0] + 3 * u * (1 - u) ** 2 * c[1] + 3 * u**2 * (1 - u) * c[2] + u**3 * c[3]


@settings(max_examples=50, deadline=None)
@given(angles=st.lists(st.floats(-3.0, 3.0), min_size=4, max_size=4))
def test_bezier_about_one_axis_is_the_bezier_of_the_angles(angles):
    # On one great circle slerp is linear in the angle, so de Casteljau with slerp is
    # the scalar cubic Bézier of the angles (consecutive angles < 2π apart).
    a = np.array(angles)
    q = about_axis(a, AXIS)
    u = np.linspace(0.0, 1.0, 13)
    got = Q.bezier(q[0], q[1], q[2], q[3], u)
    np.testing.assert_allclose(np.linalg.norm(got, axis=-1), 1.0, atol=1e-15)
    same_rotation(got, about_axis(bernstein(u, a), AXIS), 1e-13)


@settings(max_examples=50, deadline=None)
@given(seed=seeds)
def test_bezier_starts_with_six_times_the_control_log(seed):
    # Angular velocity at u = 0 (rotation vector per unit u) is 6 log(q0⁻¹ a).
    rng = np.random.default_rng(seed)
    q0, a, b, q1 = random_walk_keys(rng, 4, step=0.5)
    h = 1e-6
    fd = relative_rotvec(q0, Q.bezier(q0, a, b, q1, h)) / h
    np.testing.assert_allclose(fd, 6 * Q.log(Q.multiply(Q.conjugate(q0), a)), atol=5e-5)
    np.testing.assert_allclose(fd, 3 * relative_rotvec(q0, a), atol=5e-5)


def test_squad_and_its_points_about_one_axis():
    # s_i = α_i - ((α_{i+1} - α_i) + (α_{i-1} - α_i)) / 4 in angle; squad is
    # lerp(lerp(α0, α1, u), lerp(σ0, σ1, u), 2u(1-u)).
    alpha = np.array([0.0, 0.7, 0.9, 2.4, 2.0])
    keys = about_axis(alpha, AXIS)
    sigma = alpha.copy()
    sigma[1:-1] = alpha[1:-1] - ((alpha[2:] - alpha[1:-1]) + (alpha[:-2] - alpha[1:-1])) / 4
    s = Q.squad_points(keys)
    same_rotation(s, about_axis(sigma, AXIS), 1e-15)
    u = np.linspace(0.0, 1.0, 11)
    lerp = lambda x, y, t: (1 - t) * x + t * y  # noqa: E731
    for i in range(4):
        want = lerp(lerp(alpha[i], alpha[i + 1], u), lerp(sigma[i], sigma[i + 1], u), 2 * u * (1 - u))
        same_rotation(Q.squad(keys[i], s[i], s[i + 1], keys[i + 1], u), about_axis(want, AXIS), 1e-14)


# ------------------------------------------------------------------ interpolate_keys
def test_slerp_keys_match_scipy_slerp_with_uneven_times():
    rng = np.random.default_rng(11)
    keys = random_unit(rng, 6)
    times = np.array([0.0, 0.5, 2.0, 2.2, 5.0, 9.0])
    at = np.linspace(0.0, 9.0, 97)
    want = wxyz(Slerp(times, rot(keys))(at))
    same_rotation(Q.interpolate_keys(keys, times, at, "slerp"), want, 1e-12)


def test_bezier_keys_about_one_axis_are_a_cubic_hermite_curve_of_the_angles():
    # Slopes: the mean of the neighbouring secants, one-sided at the ends.
    alpha = np.array([0.0, 1.0, 1.2, -0.5, 0.3, 2.0])
    times = np.array([0.0, 0.4, 2.0, 2.5, 6.0, 7.0])
    secant = np.diff(alpha) / np.diff(times)
    slopes = np.concatenate([[secant[0]], (secant[:-1] + secant[1:]) / 2, [secant[-1]]])
    at = np.linspace(0.0, 7.0, 141)
    want = CubicHermiteSpline(times, alpha, slopes)(at)
    got = Q.interpolate_keys(about_axis(alpha, AXIS), times, at, "bezier")
    same_rotation(got, about_axis(want, AXIS), 1e-13)
    # slerp about one axis is linear interpolation of the angle
    got = Q.interpolate_keys(about_axis(alpha, AXIS), times, at, "slerp")
    same_rotation(got, about_axis(np.interp(at, times, alpha), AXIS), 1e-13)


@pytest.mark.parametrize("method", METHODS)
def test_interpolation_passes_through_its_keys(method):
    rng = np.random.default_rng(2)
    keys = random_unit(rng, 7)  # random signs and large steps: hemispheres get fixed
    times = np.array([-3.0, 0.0, 0.5, 4.0, 4.1, 8.0, 20.0])
    same_rotation(Q.interpolate_keys(keys, times, times, method), keys, 1e-13)


@pytest.mark.parametrize("method", METHODS)
def test_keys_hold_outside_their_range(method):
    rng = np.random.default_rng(4)
    keys = random_unit(rng, 4)
    times = np.array([10.0, 12.0, 15.0, 16.0])
    got = Q.interpolate_keys(keys, times, [-100.0, 9.99, 16.01, 1e6], method)
    same_rotation(got[:2], np.tile(keys[0], (2, 1)), 1e-14)
    same_rotation(got[2:], np.tile(keys[-1], (2, 1)), 1e-14)


def test_one_key_holds_everywhere():
    q = np.array([[0.0, 0.0, 2.0, 0.0]])
    np.testing.assert_allclose(Q.interpolate_keys(q, [5.0], [0.0, 5.0, 9.0], "squad"), np.tile([0.0, 0, 1, 0], (3, 1)))


def _one_sided_velocities(keys, times, method, h):
    """Left and right angular velocities (body frame, rad per time unit) at each interior key."""
    out = []
    for t in times[1:-1]:
        qm, q, qp = Q.interpolate_keys(keys, times, [t - h, t, t + h], method)
        out.append((relative_rotvec(qm, q) / h, relative_rotvec(q, qp) / h))
    return np.array(out)  # (n - 2, 2, 3)


KEY_TIMES = np.array([0.0, 1.0, 3.5, 4.0, 7.0])  # uneven on purpose


def test_bezier_keys_have_continuous_angular_velocity_with_uneven_times():
    keys = random_walk_keys(np.random.default_rng(5), 5)
    for h in (1e-4, 1e-5):
        w = _one_sided_velocities(keys, KEY_TIMES, "bezier", h)
        left, right = w[:, 0], w[:, 1]
        assert np.linalg.norm(left, axis=1).min() > 0.2  # really turning there
        # one-sided differences are O(h) apart for a C1 curve
        assert np.abs(left - right).max() < 100 * h


def test_squad_keys_have_continuous_angular_velocity_with_uneven_times():
    # Until issue #19 squad used Shoemake's inner points for any spacing: the direction
    # was continuous at the keys but the speed was scaled by the spacing,
    # |ω_left| Δt_left = |ω_right| Δt_right.  The inner points now carry the time ratios.
    keys = random_walk_keys(np.random.default_rng(5), 5)
    w = _one_sided_velocities(keys, KEY_TIMES, "squad", 1e-6)
    left, right = w[:, 0], w[:, 1]
    cos = np.einsum("ij,ij->i", left, right) / np.linalg.norm(left, axis=1) / np.linalg.norm(right, axis=1)
    np.testing.assert_allclose(cos, 1.0, atol=1e-8)
    speed_left, speed_right = np.linalg.norm(left, axis=1), np.linalg.norm(right, axis=1)
    np.testing.assert_allclose(speed_left, speed_right, rtol=1e-4)


def _central_velocity(keys, times, t, method=None, h=1e-8, segment=None):
    """Body-frame angular velocity (rad per time unit) at times ``t``, by central
    differences of scipy rotations: rotvec(R(t - h)⁻¹ R(t + h)) / 2h."""
    t = np.asarray(t, float)
    if segment is None:
        a = Q.interpolate_keys(keys, times, t - h, method)
        b = Q.interpolate_keys(keys, times, t + h, method)
    else:
        a, b = segment(t - h), segment(t + h)
    return (rot(a).inv() * rot(b)).as_rotvec() / (2 * h)


def _uneven_times(rng, n, ratio):
    """Increasing times whose neighbouring intervals differ by factors up to ``ratio``."""
    return np.concatenate([[0.0], np.cumsum(np.exp(rng.uniform(0.0, np.log(ratio), n - 1)))])


@settings(max_examples=30, deadline=None)
@given(seed=seeds, n=st.integers(3, 7), ratio=st.floats(1.5, 8.0))
def test_squad_angular_velocity_is_continuous_at_uneven_keys(seed, n, ratio):
    """Central differences (scipy's Rotation) just before and just after every interior key
    agree to 1e-4 relative, and equal the Catmull-Rom velocity at the key (the mean of the
    neighbouring arcs per unit time, from scipy's rotation vectors) -- bezier's too."""
    rng = np.random.default_rng(seed)
    keys = random_walk_keys(rng, n, step=0.4)
    times = _uneven_times(rng, n, ratio)
    delta = 1e-6
    inner = times[1:-1]
    before = _central_velocity(keys, times, inner - delta, "squad")
    after = _central_velocity(keys, times, inner + delta, "squad")
    scale = np.maximum(np.linalg.norm(before, axis=1), np.linalg.norm(after, axis=1))
    assert np.all(np.linalg.norm(after - before, axis=1) <= 1e-4 * scale)
    # The velocity at the keys, from scipy alone: mean of rotvec(q_{i-1}⁻¹ q_i) / Δt_{i-1}
    # and rotvec(q_i⁻¹ q_{i+1}) / Δt_i (keys one hemisphere apart: rotvecs are the arcs).
    arcs = relative_rotvec(keys[:-1], keys[1:]) / np.diff(times)[:, None]
    want = 0.5 * (arcs[:-1] + arcs[1:])
    np.testing.assert_allclose(0.5 * (before + after), want, rtol=0, atol=1e-4 * np.abs(want).max())
    bez = _central_velocity(keys, times, inner, "bezier")
    np.testing.assert_allclose(bez, want, rtol=0, atol=1e-4 * np.abs(want).max())


def test_shoemakes_points_jump_at_uneven_keys_and_the_adjusted_ones_do_not():
    """The measurement above sees the old behaviour: Shoemake's points (even spacing assumed)
    through keys at uneven times change speed at the keys by the ratio of the intervals."""
    keys = random_walk_keys(np.random.default_rng(7), 4, step=0.5)
    times = np.array([0.0, 0.3, 2.0, 2.4])
    s = Q.squad_points(keys)
    a, b = Q.squad_controls(keys, times)

    def piecewise(points):
        def at(t):
            i = np.clip(np.searchsorted(times, t, side="right") - 1, 0, len(times) - 2)
            u = (t - times[i]) / (times[i + 1] - times[i])
            lead, trail = points(i)
            return Q.squad(keys[i], lead, trail, keys[i + 1], u)
        return at

    for points, continuous in ((lambda i: (s[i], s[i + 1]), False), (lambda i: (a[i], b[i]), True)):
        for key in times[1:-1]:
            lo = _central_velocity(keys, times, [key - 1e-6], segment=piecewise(points))[0]
            hi = _central_velocity(keys, times, [key + 1e-6], segment=piecewise(points))[0]
            jump = np.linalg.norm(hi - lo) / max(np.linalg.norm(lo), np.linalg.norm(hi))
            assert (jump < 1e-4) if continuous else (jump > 0.3), jump


@settings(max_examples=30, deadline=None)
@given(seed=seeds, n=st.integers(2, 7), ratio=st.floats(1.0, 10.0))
def test_squad_controls_are_the_time_scaled_quadrangle_points(seed, n, ratio):
    """a_i = q_i exp((Δt_i/Δt_{i-1} L_{i-1} - L_i)/4), b_i = q_{i+1} exp(-(Δt_i/Δt_{i+1} L_{i+1} - L_i)/4),
    L_i = log(q_i⁻¹ q_{i+1}) -- built here from scipy rotation vectors (log = rotvec / 2);
    with equal intervals they are Shoemake's points."""
    rng = np.random.default_rng(seed)
    keys = random_walk_keys(rng, n, step=0.5)
    for i in range(1, n):  # one hemisphere, so the logs are the shorter arcs scipy gives
        keys[i] *= np.sign(keys[i] @ keys[i - 1]) or 1.0
    times = _uneven_times(rng, n, ratio)
    dt = np.diff(times)
    arcs = relative_rotvec(keys[:-1], keys[1:]) / 2
    lead, trail = np.zeros((n - 1, 3)), np.zeros((n - 1, 3))
    for i in range(1, n - 1):
        lead[i] = 0.25 * (dt[i] / dt[i - 1] * arcs[i - 1] - arcs[i])
    for i in range(n - 2):
        trail[i] = -0.25 * (dt[i] / dt[i + 1] * arcs[i + 1] - arcs[i])
    want_a = wxyz(rot(keys[:-1]) * Rotation.from_rotvec(2 * lead))
    want_b = wxyz(rot(keys[1:]) * Rotation.from_rotvec(2 * trail))
    a, b = Q.squad_controls(keys, times)
    same_rotation(a, want_a, 1e-12)
    same_rotation(b, want_b, 1e-12)
    s = Q.squad_points(keys)
    a, b = Q.squad_controls(keys)
    same_rotation(a, s[:-1], 1e-14)
    same_rotation(b, s[1:], 1e-14)


def test_slerp_keys_turn_a_corner_at_each_key():
    # The measurement above can fail: piecewise slerp changes direction at its keys.
    keys = random_walk_keys(np.random.default_rng(5), 5)
    w = _one_sided_velocities(keys, KEY_TIMES, "slerp", 1e-6)
    assert np.abs(w[:, 0] - w[:, 1]).max() > 0.1


@pytest.mark.parametrize("method", METHODS)
@settings(max_examples=50, deadline=None)
@given(seed=seeds, n=st.integers(2, 6))
def test_interpolated_keys_are_unit_and_finite(method, seed, n):
    rng = np.random.default_rng(seed)
    keys = random_unit(rng, n) * rng.uniform(0.1, 10.0, size=(n, 1))  # not unit: normalised first
    times = np.cumsum(rng.uniform(0.01, 3.0, size=n))
    at = np.linspace(times[0] - 1, times[-1] + 1, 50)
    got = Q.interpolate_keys(keys, times, at, method)
    assert np.all(np.isfinite(got))
    np.testing.assert_allclose(np.linalg.norm(got, axis=-1), 1.0, atol=1e-13)


def test_interpolate_keys_errors():
    good = np.array([[1.0, 0, 0, 0], [0.0, 1, 0, 0]])
    with pytest.raises(InvalidParameterError, match=r"`keys` has a zero .* at index \(1,\)"):
        Q.interpolate_keys([[1.0, 0, 0, 0], [0.0, 0, 0, 0]], [0, 1], [0.5])
    with pytest.raises(InvalidParameterError, match=r"Key times must increase; key 1 \(0\) is not after key 0 \(0\)"):
        Q.interpolate_keys(good, [0.0, 0.0], [0.5])
    with pytest.raises(InvalidParameterError, match="Key times must increase; key 1"):
        Q.interpolate_keys(good, [2.0, 1.0], [0.5])
    with pytest.raises(InvalidParameterError, match="Unknown quaternion interpolation 'cubic'; choose one of nlerp"):
        Q.interpolate_keys(good, [0.0, 1.0], [0.5], "cubic")
    with pytest.raises(InvalidParameterError, match="one entry per key"):
        Q.interpolate_keys(good, [0.0, 1.0, 2.0], [0.5])
    with pytest.raises(InvalidParameterError, match="empty"):
        Q.interpolate_keys(np.zeros((0, 4)), [], [0.5])
