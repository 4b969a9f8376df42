"""The argument contract of every public function of ``core/rotations`` (issue #19).

For each function, hypothesis draws either valid arguments -- random leading shapes
that broadcast, ints, float32, float64 or nested lists, magnitudes from 1e-6 to 1e300
(non-unit quaternions are normalised, that is the contract) -- or valid arguments with
one of them corrupted: a wrong shape, NaN, an infinity, a zero quaternion or matrix, a
singular or reflecting matrix, strings, booleans, complex numbers, ``None``, ragged rows,
shapes that do not broadcast, keys out of order, parameters out of their domain.

* Valid: the call returns finite, correct values -- unit quaternions, orthonormal
  matrices with determinant +1, round trips -- checked against scipy's
  ``Rotation`` (scalar first) or mpmath, never the code under test.
* Corrupted: the call raises a ``PathglideError`` whose ``parameter`` is the argument at
  fault and whose message names it in backticks.
* Never: a numpy ``ValueError``/``IndexError``/``TypeError``, a ``RuntimeWarning``
  (warnings are errors here), NaN or infinities in a result.
"""

from __future__ import annotations

import math
import warnings

import mpmath
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation
from strategies import examples, seeds

from pathglide.core import checks as C
from pathglide.core.errors import PathglideError
from pathglide.core.rotations import frames as F
from pathglide.core.rotations import matrices as M
from pathglide.core.rotations import quaternion as Q

AXIS_NAMES = ("+X", "+Y", "+Z", "-X", "-Y", "-Z")
ORDERS = ("XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX")
TOL = 1e-12


# ------------------------------------------------------------------ harness
def outcome(fn, *args, **kwargs):
    """``(result, None)`` or ``(None, error)`` for a PathglideError.  Anything else raised
    -- numpy's errors, a RuntimeWarning (made an error here) -- fails the test."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        try:
            return fn(*args, **kwargs), None
        except PathglideError as error:
            return None, error


def refused(error, names):
    """The error exists, names one of ``names`` as its parameter and in its message."""
    assert error is not None, f"a corrupted {names} was accepted"
    assert error.parameter in names, (error.parameter, names, str(error))
    assert f"`{error.parameter}`" in str(error), str(error)


def accepted(result, error):
    assert error is None, f"valid arguments refused: {error}"
    for part in result if isinstance(result, tuple) else (result,):
        a = np.asarray(part)
        if a.dtype.kind == "f":
            assert np.isfinite(a).all(), "a non-finite value in the result"
    return result


def rot(q) -> Rotation:
    """scipy Rotation of (w, x, y, z) quaternions, normalised after scaling by their
    largest component (so 1e300 does not overflow scipy's norm)."""
    q = np.asarray(q, float)
    q = q / np.abs(q).max(axis=-1, keepdims=True)
    return Rotation.from_quat(q, scalar_first=True)


def wxyz(r: Rotation) -> np.ndarray:
    return r.as_quat(scalar_first=True)


def same_rotation(a, b, atol=TOL):
    a, b = np.asarray(a, float).reshape(-1, 4), np.asarray(b, float).reshape(-1, 4)
    err = np.minimum(np.abs(a - b).max(axis=-1), np.abs(a + b).max(axis=-1))
    assert err.max(initial=0.0) <= atol, f"largest difference {err.max():.3g} (sign-free)"


def is_unit(q, atol=TOL):
    np.testing.assert_allclose(np.linalg.norm(np.asarray(q).reshape(-1, 4), axis=-1), 1.0, atol=atol)


def is_rotation(m, atol=TOL):
    m = np.asarray(m).reshape(-1, 3, 3)
    np.testing.assert_allclose(np.swapaxes(m, -1, -2) @ m, np.broadcast_to(np.eye(3), m.shape), atol=atol)
    np.testing.assert_allclose(np.linalg.det(m), 1.0, atol=atol)


# ------------------------------------------------------------------ values
@st.composite
def shapes(draw, count=1, min_dims=0, max_dims=2):
    """``count`` leading shapes that broadcast together (sides 1 .. 3, some set to 1 or dropped)."""
    base = tuple(draw(st.lists(st.integers(1, 3), min_size=min_dims, max_size=max_dims)))
    out = []
    for _ in range(count):
        drop = draw(st.integers(0, len(base) - min_dims))
        s = list(base[drop:])
        for i in range(len(s)):
            if draw(st.booleans()) and draw(st.booleans()):
                s[i] = 1
        out.append(tuple(s))
    return base, out


def dress(draw, a, allow_int=True):
    """The float64 array ``a`` as float64, float32, ints or nested lists (when exact enough)."""
    kinds = ["float64", "list"]
    nonzero = np.abs(a[a != 0])
    if nonzero.max(initial=0.0) < 1e30 and nonzero.min(initial=1.0) > 1e-30:
        kinds.append("float32")
    if allow_int and np.abs(a).max(initial=0.0) < 1e15:
        kinds.append("int")
    kind = draw(st.sampled_from(kinds))
    if kind == "float32":
        return a.astype(np.float32)
    if kind == "int":
        return np.rint(a).astype(np.int64)
    if kind == "list":
        return a.tolist()
    return a


def as_float(x):
    return np.asarray(x, dtype=np.float64)


def magnitudes():
    return st.sampled_from([1.0, 1.0, 1e-6, 3.0, 1e6, 1e150, 1e300])


@st.composite
def rotation_quaternions(draw, shape):
    """Nonzero quaternions of a random magnitude (rotations: normalised by the code)."""
    rng = np.random.default_rng(draw(seeds))
    q = rng.normal(size=shape + (4,))
    kind = draw(st.sampled_from(["random", "int", "half-turn", "tiny-turn"]))
    if kind == "int":
        q = rng.integers(-3, 4, size=shape + (4,)).astype(float)
        q[..., 0] += (np.abs(q).sum(axis=-1) == 0)  # no zero quaternion
        return dress(draw, q)
    if kind == "half-turn":
        q[..., 0] = 0.0
    if kind == "tiny-turn":
        q[..., 1:] *= 1e-9
    return dress(draw, q * draw(magnitudes()), allow_int=False)


CORRUPTIONS = ("nan", "inf", "string", "bool", "complex", "none", "ragged")


def corrupt(draw, value, options):
    """``value`` (any valid array) spoiled one way among ``options``."""
    a = as_float(value).copy()
    how = draw(st.sampled_from(options))
    if a.size == 0 and how in ("nan", "inf", "none", "zero"):
        how = "string"
    index = tuple(int(draw(st.integers(0, n - 1))) for n in a.shape) if a.size else ()
    if how in ("nan", "inf"):
        a[index] = np.nan if how == "nan" else draw(st.sampled_from([np.inf, -np.inf]))
        return a
    if how == "string":
        return a.astype(str)
    if how == "bool":
        return a != 0
    if how == "complex":
        return a + 0j
    if how == "none":
        o = a.astype(object)
        o[index] = None
        return o
    if how == "ragged":
        rows = np.atleast_2d(a).reshape(-1, a.shape[-1] if a.ndim else 1).tolist()
        return rows + [rows[0] + [1.0]]  # one row longer than the others
    raise AssertionError(how)  # pragma: no cover


def spoil_quaternion(draw, q, zero=True):
    """A quaternion argument spoiled: the common corruptions, a wrong last axis, a zero one."""
    how = draw(st.sampled_from(CORRUPTIONS + ("shape",) + (("zero",) if zero else ())))
    a = as_float(q).copy()
    if how == "shape":
        return a[..., :3] if draw(st.booleans()) else np.concatenate([a, a[..., :1]], axis=-1)
    if how == "zero":
        index = tuple(int(draw(st.integers(0, n - 1))) for n in a.shape[:-1])
        a[index] = 0.0
        return a
    return corrupt(draw, a, (how,))


def spoil_vector(draw, v):
    how = draw(st.sampled_from(CORRUPTIONS + ("shape",)))
    a = as_float(v).copy()
    if how == "shape":
        return a[..., :2] if draw(st.booleans()) else np.concatenate([a, a[..., :1]], axis=-1)
    return corrupt(draw, a, (how,))


#: Leading shapes that do not broadcast together.
CLASH = ((2,), (3,))


# ------------------------------------------------------------------ mpmath references
def mp_unit(q):
    q = [mpmath.mpf(float(x)) for x in q]
    n = mpmath.sqrt(sum(x * x for x in q))
    return [x / n for x in q]


def mp_dot(x, y):
    """The dot product of the quaternions as given (float rows), exactly (50 digits)."""
    return sum(mpmath.mpf(float(p)) * mpmath.mpf(float(r)) for p, r in zip(x, y))


def mp_slerp(a, b, u, shortest=True, dot=None):
    """slerp in 50 digits of unit mp vectors (lists), any u; the shorter way when asked,
    judged on ``dot`` (the keys' dot product as given) when known."""
    if shortest and (sum(x * y for x, y in zip(a, b)) if dot is None else dot) < 0:
        b = [-x for x in b]
    dm = mpmath.sqrt(sum((x - y) ** 2 for x, y in zip(a, b)))
    dp = mpmath.sqrt(sum((x + y) ** 2 for x, y in zip(a, b)))
    th = 2 * mpmath.atan2(dm, dp)
    t = mpmath.mpf(float(u))
    if th == 0:
        return a
    w0, w1 = mpmath.sin((1 - t) * th) / mpmath.sin(th), mpmath.sin(t * th) / mpmath.sin(th)
    return [w0 * x + w1 * y for x, y in zip(a, b)]


def each(*arrays_and_last):
    """Rows of arrays broadcast together: quaternion-like arrays keep their last axis."""
    arrays = [as_float(x) for x in arrays_and_last]
    lead = np.broadcast_shapes(*(a.shape[:-1] if a.ndim and a.shape[-1] == 4 else a.shape for a in arrays))
    out = []
    for a in arrays:
        if a.ndim and a.shape[-1] == 4:
            out.append(np.broadcast_to(a, lead + (4,)).reshape(-1, 4))
        else:
            out.append(np.broadcast_to(a, lead).reshape(-1))
    return lead, out


# ------------------------------------------------------------------ quaternion algebra
@settings(max_examples=examples(60))
@given(data=st.data(), which=st.sampled_from(["from_xyzw", "to_xyzw", "conjugate"]), spoil=st.booleans())
def test_reordering_and_conjugate(data, which, spoil):
    draw = data.draw
    _, (shape,) = draw(shapes(1))
    rng = np.random.default_rng(draw(seeds))
    q = dress(draw, rng.normal(size=shape + (4,)) * draw(magnitudes()))
    fn = getattr(Q, which)
    if spoil:
        refused(outcome(fn, spoil_quaternion(draw, q, zero=False))[1], {"q"})
        return
    got = accepted(*outcome(fn, q))
    a = as_float(q)
    want = {"from_xyzw": a[..., [3, 0, 1, 2]], "to_xyzw": a[..., [1, 2, 3, 0]], "conjugate": a * [1, -1, -1, -1]}[which]
    np.testing.assert_array_equal(got, want)
    if which == "conjugate" and np.all(np.abs(a).max(axis=-1) > 0):
        same_rotation(got / np.abs(a).max(axis=-1, keepdims=True), wxyz(rot(a).inv()) * np.linalg.norm(
            a / np.abs(a).max(axis=-1, keepdims=True), axis=-1, keepdims=True), 1e-12)


@settings(max_examples=examples(60))
@given(data=st.data(), spoil=st.sampled_from([None, "a", "b", "broadcast"]))
def test_multiply(data, spoil):
    draw = data.draw
    _, (sa, sb) = draw(shapes(2, min_dims=1))
    rng = np.random.default_rng(draw(seeds))
    ma, mb = draw(st.sampled_from([1.0, 1e-3, 1e3, 1e100])), draw(st.sampled_from([1.0, 1e-3, 1e3, 1e100]))
    a = dress(draw, rng.normal(size=sa + (4,)) * ma)
    b = dress(draw, rng.normal(size=sb + (4,)) * mb)
    if spoil == "a":
        refused(outcome(Q.multiply, spoil_quaternion(draw, a, zero=False), b)[1], {"a"})
    elif spoil == "b":
        refused(outcome(Q.multiply, a, spoil_quaternion(draw, b, zero=False))[1], {"b"})
    elif spoil == "broadcast":
        refused(outcome(Q.multiply, rng.normal(size=CLASH[0] + (4,)), rng.normal(size=CLASH[1] + (4,)))[1], {"a", "b"})
    else:
        got = accepted(*outcome(Q.multiply, a, b))
        fa, fb = as_float(a), as_float(b)
        na, nb = np.linalg.norm(fa, axis=-1, keepdims=True), np.linalg.norm(fb, axis=-1, keepdims=True)
        zero = (na == 0) | (nb == 0)
        want = wxyz(rot(np.where(na == 0, 1.0, fa)) * rot(np.where(nb == 0, 1.0, fb))) * na * nb
        scale = (na * nb).max(initial=1e-300)
        assert np.abs(np.where(zero, got, 0.0)).max(initial=0.0) == 0.0
        # Hamilton's product is scipy's composition times the lengths (up to a common sign)
        diff = np.minimum(np.abs(got - want).max(axis=-1), np.abs(got + want).max(axis=-1))
        assert diff.max(initial=0.0) <= 1e-13 * scale


def test_multiply_refuses_a_product_that_overflows():
    _, error = outcome(Q.multiply, [1e200, 0, 0, 0], [1e200, 0, 0, 0])
    refused(error, {"a"})


@settings(max_examples=examples(60))
@given(data=st.data(), spoil=st.sampled_from([None, "q", "v", "broadcast"]))
def test_rotate(data, spoil):
    draw = data.draw
    _, (sq, sv) = draw(shapes(2, min_dims=1))
    rng = np.random.default_rng(draw(seeds))
    q = draw(rotation_quaternions(sq))
    v = dress(draw, rng.normal(size=sv + (3,)) * draw(st.sampled_from([1.0, 1e-200, 1e6, 1e300, 1e307])))
    if spoil == "q":
        refused(outcome(Q.rotate, spoil_quaternion(draw, q), v)[1], {"q"})
    elif spoil == "v":
        refused(outcome(Q.rotate, q, spoil_vector(draw, v))[1], {"v"})
    elif spoil == "broadcast":
        refused(outcome(Q.rotate, rng.normal(size=CLASH[0] + (4,)), rng.normal(size=CLASH[1] + (3,)))[1], {"q", "v"})
    else:
        got = accepted(*outcome(Q.rotate, q, v))
        fq, fv = as_float(q), as_float(v)
        lead = np.broadcast_shapes(fq.shape[:-1], fv.shape[:-1])
        scale = np.abs(fv).max(initial=0.0) or 1.0
        r = rot(np.broadcast_to(fq, lead + (4,)).reshape(-1, 4))
        want = r.apply(np.broadcast_to(fv, lead + (3,)).reshape(-1, 3) / scale).reshape(lead + (3,)) * scale
        np.testing.assert_allclose(got, want, rtol=0, atol=1e-13 * scale)


@settings(max_examples=examples(60))
@given(data=st.data(), spoil=st.booleans())
def test_normalised_log_and_angle_between(data, spoil):
    draw = data.draw
    _, (sa, sb) = draw(shapes(2, min_dims=1))
    a = draw(rotation_quaternions(sa))
    b = draw(rotation_quaternions(sb))
    if spoil:
        which = draw(st.sampled_from(["normalised", "log", "angle_a", "angle_b", "angle_broadcast"]))
        if which == "normalised":
            refused(outcome(Q.normalised, spoil_quaternion(draw, a), "keys")[1], {"keys"})
        elif which == "log":
            refused(outcome(Q.log, spoil_quaternion(draw, a))[1], {"q"})
        elif which == "angle_a":
            refused(outcome(Q.angle_between, spoil_quaternion(draw, a), b)[1], {"a"})
        elif which == "angle_b":
            refused(outcome(Q.angle_between, a, spoil_quaternion(draw, b))[1], {"b"})
        else:
            rng = np.random.default_rng(0)
            refused(outcome(Q.angle_between, rng.normal(size=CLASH[0] + (4,)), rng.normal(size=CLASH[1] + (4,)))[1], {"a", "b"})
        return
    fa, fb = as_float(a), as_float(b)
    unit = accepted(*outcome(Q.normalised, a))
    is_unit(unit, 1e-15)
    np.testing.assert_allclose(unit, wxyz(rot(fa)).reshape(unit.shape) * np.sign(
        np.sum(unit * wxyz(rot(fa)).reshape(unit.shape), axis=-1, keepdims=True)), atol=1e-15)
    assert np.all(np.sign(unit) == np.sign(fa))  # the same direction, not just the same rotation
    # log: φ n with φ = atan2(|v|, w) in [0, π], n = v / |v| (50 digits); its rotation is scipy's
    got = accepted(*outcome(Q.log, a))
    with mpmath.workdps(50):
        want = []
        for row in fa.reshape(-1, 4):
            w, *v = mp_unit(row)
            s = mpmath.sqrt(sum(x * x for x in v))
            phi = mpmath.atan2(s, w)
            want.append([float(phi * x / s) if s else 0.0 for x in v])
    np.testing.assert_allclose(got.reshape(-1, 3), want, atol=1e-13)
    same_rotation(wxyz(Rotation.from_rotvec(2 * got.reshape(-1, 3))), wxyz(rot(fa.reshape(-1, 4))), 1e-12)
    # angle between: scipy's relative rotation angle
    got = accepted(*outcome(Q.angle_between, a, b))
    lead, (ra, rb) = each(fa, fb)
    want = (rot(ra).inv() * rot(rb)).magnitude().reshape(lead)
    np.testing.assert_allclose(got, want, atol=1e-11)


@settings(max_examples=examples(60))
@given(data=st.data(), spoil=st.booleans(), size=st.sampled_from([1.0, 1e-9, 0.5, 3.0, 1e3, 1e8, 1e300]))
def test_exp(data, spoil, size):
    draw = data.draw
    _, (shape,) = draw(shapes(1))
    rng = np.random.default_rng(draw(seeds))
    v = dress(draw, rng.normal(size=shape + (3,)) * size, allow_int=False)
    if spoil:
        refused(outcome(Q.exp, spoil_vector(draw, v))[1], {"v"})
        return
    got = accepted(*outcome(Q.exp, v))
    is_unit(got, 1e-15)
    fv = as_float(v)
    if size <= 1e3:
        same_rotation(got, wxyz(Rotation.from_rotvec((2 * fv).reshape(-1, 3))), 1e-12)
        # the sign too: w = cos |v|
        np.testing.assert_allclose(got[..., 0], np.cos(np.linalg.norm(fv, axis=-1)), atol=1e-12)


# ------------------------------------------------------------------ interpolation
@settings(max_examples=examples(80))
@given(data=st.data(), which=st.sampled_from(["nlerp", "slerp", "slerp-long"]),
       spoil=st.sampled_from([None, "q0", "q1", "u", "broadcast", "shortest"]),
       far=st.sampled_from([1.0, 1.0, 3.0, 1e6]))
def test_nlerp_and_slerp(data, which, spoil, far):
    draw = data.draw
    _, (s0, s1, su) = draw(shapes(3, min_dims=1))
    rng = np.random.default_rng(draw(seeds))
    q0, q1 = draw(rotation_quaternions(s0)), draw(rotation_quaternions(s1))
    u = dress(draw, rng.uniform(-0.2, 1.2, size=su) * far, allow_int=False)
    fn = Q.nlerp if which == "nlerp" else Q.slerp
    kw = {"shortest": False} if which == "slerp-long" else {}
    if spoil == "q0":
        refused(outcome(fn, spoil_quaternion(draw, q0), q1, u, **kw)[1], {"q0"})
    elif spoil == "q1":
        refused(outcome(fn, q0, spoil_quaternion(draw, q1), u, **kw)[1], {"q1"})
    elif spoil == "u":
        refused(outcome(fn, q0, q1, corrupt(draw, np.atleast_1d(as_float(u)), CORRUPTIONS), **kw)[1], {"u"})
    elif spoil == "broadcast":
        refused(outcome(fn, rng.normal(size=CLASH[0] + (4,)), q1, rng.uniform(size=CLASH[1]), **kw)[1], {"q0", "q1", "u"})
    elif spoil == "shortest" and which != "nlerp":
        refused(outcome(Q.slerp, q0, q1, u, shortest=draw(st.sampled_from(["yes", 1, None, 0.0])))[1], {"shortest"})
    else:
        lead, (a, b, t) = each(as_float(q0), as_float(q1), as_float(u))
        if which == "slerp-long":
            # opposite keys (within 1e-6 radians on the 4D sphere) have no arc the long way
            with mpmath.workdps(50):
                gap = min((float(mpmath.pi - 2 * mpmath.atan2(
                    mpmath.sqrt(sum((p - r) ** 2 for p, r in zip(mp_unit(x), mp_unit(y)))),
                    mpmath.sqrt(sum((p + r) ** 2 for p, r in zip(mp_unit(x), mp_unit(y)))))) for x, y in zip(a, b)),
                    default=1.0)
            if gap < 0.9e-6:
                refused(outcome(fn, q0, q1, u, **kw)[1], {"q1"})
                return
            if gap < 1.1e-6:
                return
        got = accepted(*outcome(fn, q0, q1, u, **kw))
        assert got.shape == lead + (4,)
        is_unit(got, 1e-13)
        with mpmath.workdps(50):
            for g, x, y, s in zip(got.reshape(-1, 4), a, b, t):
                dot = mp_dot(x, y)  # exactly 0 for keys a half-turn apart: q1 kept as given
                x, y = mp_unit(x), mp_unit(y)
                if which == "nlerp":
                    if dot < 0:
                        y = [-p for p in y]
                    w = [(1 - mpmath.mpf(float(s))) * p + mpmath.mpf(float(s)) * r for p, r in zip(x, y)]
                    want = mp_unit(w)
                else:
                    want = mp_slerp(x, y, s, shortest=(which == "slerp"), dot=dot)
                want = np.array([float(c) for c in want])
                # |u| up to 1e6: the angle u θ is known to |u| times rounding
                np.testing.assert_allclose(g, want / np.linalg.norm(want), atol=2e-14 * max(1.0, abs(float(s))))


def test_slerp_the_long_way_between_opposite_keys_is_refused():
    q = np.array([0.5, 0.5, 0.5, 0.5])
    refused(outcome(Q.slerp, q, -q, [0.3], shortest=False)[1], {"q1"})
    # the short way it is the key itself
    got = accepted(*outcome(Q.slerp, q, -q, [0.3]))
    same_rotation(got, q, 1e-15)


@settings(max_examples=examples(60))
@given(data=st.data(), which=st.sampled_from(["bezier", "squad"]),
       spoil=st.sampled_from([None, 0, 1, 2, 3, "u", "outside", "broadcast"]))
def test_bezier_and_squad(data, which, spoil):
    draw = data.draw
    _, sh = draw(shapes(5, min_dims=1))
    rng = np.random.default_rng(draw(seeds))
    # keys a random walk of small steps from one random quaternion: consecutive ones near
    keys = []
    start = rng.normal(size=4)
    for s in sh[:4]:
        step = rng.normal(size=s + (4,)) * 0.3
        keys.append(dress(draw, (start + step) * draw(magnitudes()), allow_int=False))
    u = rng.uniform(0, 1, size=sh[4])
    names = ("q0", "a", "b", "q1") if which == "bezier" else ("q0", "s0", "s1", "q1")
    fn = getattr(Q, which)
    if isinstance(spoil, int):
        args = list(keys)
        args[spoil] = spoil_quaternion(draw, keys[spoil])
        refused(outcome(fn, *args, u)[1], {names[spoil]})
    elif spoil == "u":
        refused(outcome(fn, *keys, corrupt(draw, np.atleast_1d(u), CORRUPTIONS))[1], {"u"})
    elif spoil == "outside":
        refused(outcome(fn, *keys, np.append(u, draw(st.sampled_from([-1e-9, 1.5, -3.0]))).reshape(-1))[1], {"u"})
    elif spoil == "broadcast":
        clash = [rng.normal(size=CLASH[0] + (4,)) for _ in range(3)] + [rng.normal(size=CLASH[1] + (4,))]
        refused(outcome(fn, *clash, rng.uniform(size=CLASH[0]))[1], set(names) | {"u"})
    else:
        got = accepted(*outcome(fn, *keys, u))
        lead, (p0, pa, pb, p1, t) = each(*(as_float(k) for k in keys), u)
        assert got.shape == lead + (4,)
        is_unit(got, 1e-13)
        with mpmath.workdps(50):
            for g, x0, xa, xb, x1, s in zip(got.reshape(-1, 4), p0, pa, pb, p1, t):
                x0, xa, xb, x1 = (mp_unit(x) for x in (x0, xa, xb, x1))
                if which == "bezier":  # de Casteljau with slerp, control points as given
                    l1 = [mp_slerp(x0, xa, s, False), mp_slerp(xa, xb, s, False), mp_slerp(xb, x1, s, False)]
                    l2 = [mp_slerp(l1[0], l1[1], s, False), mp_slerp(l1[1], l1[2], s, False)]
                    want = mp_slerp(l2[0], l2[1], s, False)
                else:
                    h = 2 * s * (1 - s)
                    want = mp_slerp(mp_slerp(x0, x1, s, False), mp_slerp(xa, xb, s, False), h, False)
                np.testing.assert_allclose(g, [float(c) for c in want], atol=1e-13)


@st.composite
def key_sequences(draw, minimum=2, hemisphere=True):
    """Keys (n, 4) of a random magnitude each, a random walk (steps up to ~70 degrees), and uneven times."""
    rng = np.random.default_rng(draw(seeds))
    n = draw(st.integers(minimum, 7))
    rv = np.cumsum(rng.normal(size=(n, 3)) * 0.4, axis=0)
    keys = wxyz(Rotation.from_rotvec(rv))
    if hemisphere:
        for i in range(1, n):
            keys[i] *= np.sign(keys[i] @ keys[i - 1]) or 1.0
    else:
        keys *= rng.choice([-1.0, 1.0], size=(n, 1))
    keys = keys * np.array([draw(magnitudes()) for _ in range(n)])[:, None]
    times = np.concatenate([[draw(st.floats(-10, 10))], np.cumsum(rng.uniform(0.2, 3.0, n - 1))])
    times[1:] += times[0]
    return dress(draw, keys, allow_int=False), dress(draw, times, allow_int=False)


def spoil_keys(draw, keys, minimum):
    how = draw(st.sampled_from(CORRUPTIONS + ("shape", "ndim", "zero", "few")))
    a = as_float(keys).copy()
    if how == "shape":
        return a[:, :3]
    if how == "ndim":
        return a[None] if draw(st.booleans()) else a[0]
    if how == "zero":
        a[draw(st.integers(0, len(a) - 1))] = 0.0
        return a
    if how == "few":
        return a[: minimum - 1]
    return corrupt(draw, a, (how,))


def spoil_times(draw, times):
    how = draw(st.sampled_from(("nan", "inf", "string", "bool", "complex", "none", "length", "order")))
    t = as_float(times).copy()
    if how == "length":
        return np.append(t, t[-1] + 1.0) if draw(st.booleans()) else t[:-1]
    if how == "order":
        if len(t) < 2:
            return t[:0]
        i = draw(st.integers(1, len(t) - 1))
        t[i] = t[i - 1] - draw(st.sampled_from([0.0, 1.0]))
        return t
    return corrupt(draw, t, (how,))


@settings(max_examples=examples(60))
@given(data=st.data(), which=st.sampled_from(["hemisphere_keys", "squad_points", "key_angular_velocities", "squad_controls"]),
       spoil=st.sampled_from([None, "keys", "times"]))
def test_key_helpers(data, which, spoil):
    draw = data.draw
    minimum = 2 if which in ("key_angular_velocities", "squad_controls") else 1
    keys, times = draw(key_sequences(minimum, hemisphere=(which != "hemisphere_keys")))
    fn = getattr(Q, which)
    name = "q" if which == "hemisphere_keys" else "keys"
    with_times = which in ("key_angular_velocities", "squad_controls")
    args = (keys, times) if with_times else (keys,)
    if spoil == "keys":
        spoiled = spoil_keys(draw, keys, max(minimum, 1))
        if which == "hemisphere_keys" and isinstance(spoiled, np.ndarray) and spoiled.shape[:1] == (0,):
            return  # no keys is fine for a sign flip
        refused(outcome(fn, spoiled, *args[1:])[1], {name, "times"} if with_times else {name})
        return
    if spoil == "times":
        if not with_times:
            return
        refused(outcome(fn, keys, spoil_times(draw, times))[1], {"times"})
        return
    got = accepted(*outcome(fn, *args))
    k, t = as_float(keys), as_float(times)
    r = rot(k)
    if which == "hemisphere_keys":
        is_unit(got, 1e-15)
        same_rotation(got, wxyz(r), 1e-15)
        assert np.all(np.sum(got[1:] * got[:-1], axis=-1) >= -1e-15)  # half-turns: either sign
    elif which == "key_angular_velocities":
        arcs = (r[:-1].inv() * r[1:]).as_rotvec() / 2 / np.diff(t)[:, None]
        want = np.concatenate([arcs[:1], 0.5 * (arcs[:-1] + arcs[1:]), arcs[-1:]])
        np.testing.assert_allclose(got, want, atol=1e-12 * max(1.0, np.abs(want).max()))
    else:
        arcs = (r[:-1].inv() * r[1:]).as_rotvec() / 2  # L_i, the keys being one hemisphere
        n = len(k)
        if which == "squad_points":
            s = wxyz(r)
            for i in range(1, n - 1):
                tangent = arcs[i] - arcs[i - 1]  # log(q_i⁻¹ q_{i+1}) + log(q_i⁻¹ q_{i-1})
                s[i] = wxyz(r[i] * Rotation.from_rotvec(-0.5 * tangent))
            is_unit(got, 1e-15)
            same_rotation(got, s, 1e-12)
        else:
            dt = np.diff(t)
            lead, trail = np.zeros((n - 1, 3)), np.zeros((n - 1, 3))
            for i in range(1, n - 1):
                lead[i] = 0.25 * (dt[i] / dt[i - 1] * arcs[i - 1] - arcs[i])
            for i in range(n - 2):
                trail[i] = -0.25 * (dt[i] / dt[i + 1] * arcs[i + 1] - arcs[i])
            a, b = got
            same_rotation(a, wxyz(r[:-1] * Rotation.from_rotvec(2 * lead)), 1e-12)
            same_rotation(b, wxyz(r[1:] * Rotation.from_rotvec(2 * trail)), 1e-12)


@settings(max_examples=examples(80))
@given(data=st.data(), method=st.sampled_from(Q.METHODS), spoil=st.sampled_from([None, "keys", "times", "at", "method"]))
def test_interpolate_keys(data, method, spoil):
    draw = data.draw
    keys, times = draw(key_sequences(1, hemisphere=False))
    t = as_float(times)
    rng = np.random.default_rng(draw(seeds))
    _, (shape,) = draw(shapes(1))
    at = rng.uniform(t[0] - 1, t[-1] + 1, size=shape)
    if at.size:
        at.reshape(-1)[0] = draw(st.sampled_from([np.inf, -np.inf, t[0], t[-1], 1e300]))
    if spoil == "keys":
        refused(outcome(Q.interpolate_keys, spoil_keys(draw, keys, 1), times, at, method)[1], {"keys", "times"})
        return
    if spoil == "times":
        refused(outcome(Q.interpolate_keys, keys, spoil_times(draw, times), at, method)[1], {"times"})
        return
    if spoil == "at":
        how = draw(st.sampled_from(("nan", "string", "bool", "complex", "none", "ragged")))
        refused(outcome(Q.interpolate_keys, keys, times, corrupt(draw, np.atleast_1d(at), (how,)), method)[1], {"at"})
        return
    if spoil == "method":
        refused(outcome(Q.interpolate_keys, keys, times, at, draw(st.sampled_from(["cubic", None, 3, "SLERP"])))[1],
                {"method"})
        return
    got = accepted(*outcome(Q.interpolate_keys, keys, times, at, method))
    assert got.shape == np.shape(at) + (4,)
    is_unit(got, 1e-13)
    k = wxyz(rot(as_float(keys)))
    # through the keys at their times, and the end keys held outside
    same_rotation(accepted(*outcome(Q.interpolate_keys, keys, times, t, method)), k, 1e-12)
    ends = accepted(*outcome(Q.interpolate_keys, keys, times, [-np.inf, t[0] - 5, t[-1] + 5, np.inf], method))
    same_rotation(ends, k[[0, 0, -1, -1]], 1e-13)


# ------------------------------------------------------------------ matrices
@st.composite
def rotation_matrices(draw, shape):
    """Rotations, scaled (per axis, positive), sheared or drifted, and of any magnitude."""
    seed = draw(seeds)
    n = int(np.prod(shape))
    r = Rotation.random(max(n, 1), random_state=seed).as_matrix()[:n].reshape(shape + (3, 3))
    rng = np.random.default_rng(seed)
    kind = draw(st.sampled_from(["exact", "exact", "scaled", "sheared", "drifted", "half-turn", "int"]))
    if kind == "scaled":
        r = r * rng.uniform(0.2, 5.0, size=shape + (1, 3))
    elif kind == "sheared":
        r = r @ (np.eye(3) + np.triu(rng.normal(size=shape + (3, 3)) * 0.2, 1))
    elif kind == "drifted":
        r = r + rng.normal(size=r.shape) * 1e-7
    elif kind == "half-turn":
        r = np.broadcast_to(np.diag([1.0, -1.0, -1.0]), shape + (3, 3)).copy()
    elif kind == "int":
        perms = np.array([[[1, 0, 0], [0, 1, 0], [0, 0, 1]], [[0, -1, 0], [1, 0, 0], [0, 0, 1]], [[0, 0, 1], [0, -1, 0], [1, 0, 0]]])
        return dress(draw, perms[rng.integers(0, 3, size=shape)].astype(float) * 2.0)
    return dress(draw, r * draw(magnitudes()), allow_int=False)


def spoil_matrix(draw, m):
    how = draw(st.sampled_from(CORRUPTIONS + ("shape", "zero", "singular", "reflection")))
    a = as_float(m).copy()
    if how == "shape":
        return draw(st.sampled_from([a[..., :2], a[..., :2, :2], np.eye(4), np.eye(2), a[..., 0, :]]))
    if how in ("zero", "singular", "reflection"):
        flat = a.reshape(-1, 3, 3)
        i = draw(st.integers(0, len(flat) - 1))
        if how == "zero":
            flat[i] = 0.0
        elif how == "singular":
            flat[i][:, 2] = flat[i][:, 0] * draw(st.sampled_from([1.0, -2.0, 0.0]))
        else:
            flat[i][:, 1] *= -1.0
        return flat.reshape(a.shape)
    return corrupt(draw, a, (how,))


def nearest(m) -> Rotation:
    """scipy's nearest rotation (orthogonal Procrustes) of matrices scaled to moderate size."""
    m = as_float(m)
    m = m / np.abs(m).max(axis=(-2, -1), keepdims=True)
    return Rotation.from_matrix(m.reshape(-1, 3, 3))


@settings(max_examples=examples(80))
@given(data=st.data(), which=st.sampled_from(["nearest_rotations", "quaternion_from_matrix", "euler_from_matrix"]),
       order=st.sampled_from(ORDERS), spoil=st.sampled_from([None, "matrix", "order"]))
def test_matrix_readers(data, which, order, spoil):
    draw = data.draw
    _, (shape,) = draw(shapes(1))
    m = draw(rotation_matrices(shape))
    fn = getattr(M, which)
    kw = {"order": order} if which == "euler_from_matrix" else {}
    if spoil == "matrix":
        refused(outcome(fn, spoil_matrix(draw, m), **kw)[1], {"matrix"})
        return
    if spoil == "order":
        if which != "euler_from_matrix":
            return
        refused(outcome(fn, m, order=draw(st.sampled_from(["XXY", "xyz", 3, None, ("X", "Y", "Z")])))[1], {"order"})
        return
    got = accepted(*outcome(fn, m, **kw))
    want = nearest(m)
    if which == "nearest_rotations":
        assert got.shape == shape + (3, 3)
        is_rotation(got, 1e-12)
        np.testing.assert_allclose(got.reshape(-1, 3, 3), want.as_matrix(), atol=1e-11)
    elif which == "quaternion_from_matrix":
        assert got.shape == shape + (4,)
        is_unit(got, 1e-15)
        assert np.all(got[..., 0] >= 0)
        same_rotation(got, wxyz(want), 1e-11)
    else:
        assert got.shape == shape + (3,)
        seq = order.lower()
        angles = np.stack([got.reshape(-1, 3)[:, "xyz".index(c)] for c in seq], axis=1)
        np.testing.assert_allclose(Rotation.from_euler(seq, angles).as_matrix(), want.as_matrix(), atol=1e-10)


@settings(max_examples=examples(60))
@given(data=st.data(), spoil=st.booleans())
def test_matrix_from_quaternion_and_hemisphere_continuous(data, spoil):
    draw = data.draw
    _, (shape,) = draw(shapes(1))
    q = draw(rotation_quaternions(shape))
    rng = np.random.default_rng(draw(seeds))
    frames = draw(rotation_quaternions((int(rng.integers(1, 6)),)))
    if spoil:
        if draw(st.booleans()):
            refused(outcome(M.matrix_from_quaternion, spoil_quaternion(draw, q))[1], {"quaternion"})
        else:
            spoiled = spoil_keys(draw, frames, 1)
            if isinstance(spoiled, np.ndarray) and spoiled.shape[:1] == (0,):
                return
            refused(outcome(M.hemisphere_continuous, spoiled)[1], {"quaternion"})
        return
    got = accepted(*outcome(M.matrix_from_quaternion, q))
    assert got.shape == shape + (3, 3)
    is_rotation(got, 1e-14)
    np.testing.assert_allclose(got.reshape(-1, 3, 3), rot(as_float(q).reshape(-1, 4)).as_matrix(), atol=1e-14)
    out = accepted(*outcome(M.hemisphere_continuous, frames))
    is_unit(out, 1e-15)
    same_rotation(out, wxyz(rot(as_float(frames))), 1e-15)
    assert np.all(np.sum(out[1:] * out[:-1], axis=-1) >= 0)


@settings(max_examples=examples(60))
@given(data=st.data(), order=st.sampled_from(ORDERS), spoil=st.sampled_from([None, "euler", "order", "huge"]),
       size=st.sampled_from([1.0, 10.0, 1e3, 1e6]))
def test_euler_writers(data, order, spoil, size):
    draw = data.draw
    _, (shape,) = draw(shapes(1))
    rng = np.random.default_rng(draw(seeds))
    e = dress(draw, rng.uniform(-np.pi, np.pi, size=shape + (3,)) * size)
    seq = (int(rng.integers(1, 8)),)
    walk = dress(draw, np.cumsum(rng.normal(size=seq + (3,)), axis=0) * size, allow_int=False)
    if spoil == "euler":
        refused(outcome(M.matrix_from_euler, spoil_vector(draw, e), order)[1], {"euler"})
        how = draw(st.sampled_from(CORRUPTIONS + ("shape", "ndim")))
        spoiled = as_float(walk)[:, :2] if how == "shape" else as_float(walk)[0] if how == "ndim" else corrupt(draw, walk, (how,))
        refused(outcome(M.euler_continuous, spoiled, order)[1], {"euler"})
        return
    if spoil == "order":
        bad = draw(st.sampled_from(["XXY", "xyz", 3, None]))
        refused(outcome(M.matrix_from_euler, e, bad)[1], {"order"})
        refused(outcome(M.euler_continuous, walk, bad)[1], {"order"})
        return
    if spoil == "huge":
        w = as_float(walk).copy()
        w[-1, 0] = draw(st.sampled_from([1e7, -1e12, 1e300]))
        refused(outcome(M.euler_continuous, w, order)[1], {"euler"})
        # a rotation matrix of a huge angle is fine: sin and cos are exact for the float
        is_rotation(accepted(*outcome(M.matrix_from_euler, w, order)), 1e-14)
        return
    got = accepted(*outcome(M.matrix_from_euler, e, order))
    assert got.shape == shape + (3, 3)
    is_rotation(got, 1e-14)
    lower = order.lower()
    fe = as_float(e).reshape(-1, 3)
    want = Rotation.from_euler(lower, np.stack([fe[:, "xyz".index(c)] for c in lower], 1)).as_matrix()
    np.testing.assert_allclose(got.reshape(-1, 3, 3), want, atol=1e-12)
    out = accepted(*outcome(M.euler_continuous, walk, order))
    fw = as_float(walk)
    np.testing.assert_array_equal(out[0], fw[0])
    assert np.all(np.abs(np.diff(out, axis=0)) <= np.pi + 1e-9)
    back = Rotation.from_euler(lower, np.stack([out[:, "xyz".index(c)] for c in lower], 1)).as_matrix()
    given_ = Rotation.from_euler(lower, np.stack([fw[:, "xyz".index(c)] for c in lower], 1)).as_matrix()
    # whole turns added to angles of size ~|angle| move the rotation by ~|angle| eps
    np.testing.assert_allclose(back, given_, atol=1e-12 * max(1.0, np.abs(fw).max()))


# ------------------------------------------------------------------ frames
@st.composite
def directions(draw, n, zero_ok=False):
    rng = np.random.default_rng(draw(seeds))
    v = rng.normal(size=(n, 3))
    kind = draw(st.sampled_from(["random", "axis", "int"]))
    if kind == "axis":
        v = np.eye(3)[rng.integers(0, 3, n)] * rng.choice([-1.0, 1.0], size=(n, 1))
    if kind == "int":
        v = rng.integers(-2, 3, size=(n, 3)).astype(float)
        if not zero_ok:
            v[np.abs(v).sum(axis=1) == 0, 2] = 1.0
        return dress(draw, v)
    v = v * np.array([draw(st.sampled_from([1.0, 1e-200, 1e-6, 1e6, 1e300])) for _ in range(n)])[:, None]
    return dress(draw, v, allow_int=False)


@settings(max_examples=examples(80))
@given(data=st.data(), axes=st.sampled_from([(f, u) for f in AXIS_NAMES for u in AXIS_NAMES if f[1] != u[1]]),
       spoil=st.sampled_from([None, "forward", "up", "forward_axis", "up_axis", "same"]))
def test_rotation_from_forward_up(data, axes, spoil):
    draw = data.draw
    n = draw(st.integers(1, 6))
    forward = draw(directions(n))
    up = draw(st.one_of(directions(n, zero_ok=True), directions(1, zero_ok=True).map(lambda v: as_float(v)[0])))
    fa, ua = axes
    if spoil == "forward":
        how = draw(st.sampled_from(CORRUPTIONS + ("shape", "zero", "ndim")))
        f = as_float(forward).copy()
        spoiled = f[:, :2] if how == "shape" else f[0] if how == "ndim" else (
            np.where(np.arange(n)[:, None] == n - 1, 0.0, f) if how == "zero" else corrupt(draw, f, (how,)))
        refused(outcome(F.rotation_from_forward_up, spoiled, up, fa, ua)[1], {"forward"})
        return
    if spoil == "up":
        how = draw(st.sampled_from(CORRUPTIONS + ("shape", "rows")))
        u = np.atleast_2d(as_float(up)).copy()
        spoiled = u[:, :2] if how == "shape" else np.tile(u[:1], (n + 2, 1)) if how == "rows" else corrupt(draw, u, (how,))
        refused(outcome(F.rotation_from_forward_up, forward, spoiled, fa, ua)[1], {"up"})
        return
    if spoil in ("forward_axis", "up_axis"):
        bad = draw(st.sampled_from(["+W", "", "XY", None, 3, "++X"]))
        args = (bad, ua) if spoil == "forward_axis" else (fa, bad)
        refused(outcome(F.rotation_from_forward_up, forward, up, *args)[1], {spoil})
        return
    if spoil == "same":
        refused(outcome(F.rotation_from_forward_up, forward, up, fa, fa.replace("+", "-") if "+" in fa else fa.replace("-", "+"))[1],
                {"up_axis"})
        return
    rotation, filled = accepted(*outcome(F.rotation_from_forward_up, forward, up, fa, ua))
    assert rotation.shape == (n, 3, 3) and filled.shape == (n,) and filled.dtype == bool
    is_rotation(rotation, 1e-12)
    f = as_float(forward)
    unit_f = f / np.array([math.hypot(*row) for row in f / np.abs(f).max(axis=1, keepdims=True)])[:, None] / np.abs(f).max(
        axis=1, keepdims=True)
    fi, fs = F.AXES[fa]
    ui, us = F.AXES[ua]
    np.testing.assert_allclose(rotation[:, :, fi] * fs, unit_f, atol=1e-12)
    # where up was usable, the up column leans towards it, orthogonal to forward
    u = np.broadcast_to(as_float(up), f.shape)
    u = u / np.where(np.abs(u).max(axis=1, keepdims=True) > 0, np.abs(u).max(axis=1, keepdims=True), 1.0)
    perp = u - np.sum(u * unit_f, axis=1, keepdims=True) * unit_f
    clear = np.linalg.norm(perp, axis=1) > 1e-6 * np.maximum(np.linalg.norm(u, axis=1), 1e-300)
    assert not filled[clear].any()
    want = perp[clear] / np.linalg.norm(perp[clear], axis=1, keepdims=True)
    np.testing.assert_allclose(rotation[clear][:, :, ui] * us, want, atol=1e-9)


@settings(max_examples=examples(60))
@given(data=st.data(), spoil=st.sampled_from([None, "direction", "hint"]))
def test_perpendicular_to(data, spoil):
    draw = data.draw
    n = draw(st.integers(1, 6))
    d = draw(directions(n))
    hint = draw(st.one_of(directions(n, zero_ok=True), directions(1, zero_ok=True).map(lambda v: as_float(v)[0])))
    if spoil == "direction":
        how = draw(st.sampled_from(CORRUPTIONS + ("shape", "ndim")))
        f = as_float(d).copy()
        spoiled = f[:, :2] if how == "shape" else (f[0] if how == "ndim" else corrupt(draw, f, (how,)))
        refused(outcome(F.perpendicular_to, spoiled, hint)[1], {"direction"})
        return
    if spoil == "hint":
        how = draw(st.sampled_from(CORRUPTIONS + ("shape", "rows")))
        h = np.atleast_2d(as_float(hint)).copy()
        spoiled = h[:, :2] if how == "shape" else np.tile(h[:1], (n + 1, 1)) if how == "rows" else corrupt(draw, h, (how,))
        refused(outcome(F.perpendicular_to, d, spoiled)[1], {"hint"})
        return
    if draw(st.booleans()):  # a zero direction (no tangent there) is orthogonal to everything
        d = as_float(d).copy()
        d[draw(st.integers(0, n - 1))] = 0.0
    got = accepted(*outcome(F.perpendicular_to, d, hint))
    assert got.shape == (n, 3)
    fd = as_float(d)
    size = np.abs(fd).max(axis=1, keepdims=True)
    fd = fd / np.where(size > 0, size, 1.0)
    fd = fd / np.maximum(np.linalg.norm(fd, axis=1, keepdims=True), 1e-300)
    np.testing.assert_allclose(np.linalg.norm(got, axis=1), 1.0, atol=1e-14)
    np.testing.assert_allclose(np.sum(got * fd, axis=1), 0.0, atol=1e-12)
    # and as close to the hint as can be: the hint's part orthogonal to the direction
    h = np.broadcast_to(as_float(hint), fd.shape)
    h = h / np.where(np.abs(h).max(axis=1, keepdims=True) > 0, np.abs(h).max(axis=1, keepdims=True), 1.0)
    perp = h - np.sum(h * fd, axis=1, keepdims=True) * fd
    clear = np.linalg.norm(perp, axis=1) > 1e-6
    want = perp[clear] / np.linalg.norm(perp[clear], axis=1, keepdims=True)
    np.testing.assert_allclose(got[clear], want, atol=1e-9)


@settings(max_examples=examples(60))
@given(data=st.data(), spoil=st.sampled_from([None, "vectors", "scale"]),
       scale=st.sampled_from([1.0, 1e-300, 1e-6, 3, 1e6, 1e300]))
def test_unit_directions(data, spoil, scale):
    draw = data.draw
    n = draw(st.integers(1, 6))
    v = draw(directions(n, zero_ok=True))
    if spoil == "vectors":
        refused(outcome(F.unit_directions, spoil_vector(draw, v), scale)[1], {"vectors"})
        return
    if spoil == "scale":
        refused(outcome(F.unit_directions, v, draw(st.sampled_from([0.0, -1.0, np.nan, np.inf, "1", True, None])))[1], {"scale"})
        return
    unit, ok = accepted(*outcome(F.unit_directions, v, scale))
    fv = as_float(v)
    length = np.array([float(mpmath.sqrt(sum(mpmath.mpf(float(x)) ** 2 for x in row))) for row in fv])
    clear = np.abs(length - 1e-9 * scale) > 1e-6 * 1e-9 * scale  # not at the threshold itself
    np.testing.assert_array_equal(ok[clear], (length > 1e-9 * scale)[clear])
    np.testing.assert_allclose(np.linalg.norm(unit[ok], axis=1), 1.0, atol=1e-14)
    np.testing.assert_allclose(unit[ok], fv[ok] / length[ok, None], atol=1e-14)
    assert np.all(unit[~ok] == 0.0)


@settings(max_examples=examples(60))
@given(data=st.data(), spoil=st.sampled_from([None, "vectors", "valid", "none-valid"]))
def test_fill_from_neighbours_and_runs(data, spoil):
    draw = data.draw
    n = draw(st.integers(1, 8))
    rng = np.random.default_rng(draw(seeds))
    vectors = rng.normal(size=(n, 3))
    valid = rng.random(n) < 0.6
    valid[int(rng.integers(0, n))] = True
    vectors[~valid] = draw(st.sampled_from([0.0, np.nan, np.inf]))  # invalid rows may hold anything
    as_ints = draw(st.booleans())
    mask = valid.astype(np.int64) if as_ints else valid
    if spoil == "vectors":
        how = draw(st.sampled_from(("string", "complex", "ragged", "shape", "nan-valid")))
        if how == "shape":
            spoiled = vectors[:, :2]
        elif how == "nan-valid":
            spoiled = vectors.copy()
            spoiled[np.flatnonzero(valid)[0]] = np.nan
        else:
            spoiled = corrupt(draw, np.where(np.isfinite(vectors), vectors, 0.0), (how,))
        refused(outcome(F.fill_from_neighbours, spoiled, mask)[1], {"vectors", "valid"})
        return
    if spoil == "valid":
        bad = draw(st.sampled_from([valid[:-1], np.append(valid, True), valid.astype(float), valid.astype(str),
                                    valid.astype(np.int64) * 2, valid[None]]))
        if bad.dtype.kind == "i" and not bad.any():
            return
        refused(outcome(F.fill_from_neighbours, vectors, bad)[1], {"valid"})
        bad_runs = draw(st.sampled_from([valid[None], valid.astype(float), valid.astype(str), np.append(valid, 1) * 2 + 1,
                                         [True, None], np.array(True), [[True], [True, False]]]))
        refused(outcome(F.runs, bad_runs)[1], {"mask"})
        return
    if spoil == "none-valid":
        refused(outcome(F.fill_from_neighbours, vectors, np.zeros(n, bool))[1], {"valid"})
        return
    got = accepted(*outcome(F.fill_from_neighbours, vectors, mask))
    first = int(np.flatnonzero(valid)[0])
    last = first
    for i in range(n):  # the nearest valid sample before, or the first valid one
        if valid[i]:
            last = i
        np.testing.assert_array_equal(got[i], vectors[last if i >= first else first])
    spans = accepted(*outcome(F.runs, mask))
    want, start = [], None
    for i, flag in enumerate(list(valid) + [False]):
        if flag and start is None:
            start = i
        if not flag and start is not None:
            want.append((start, i - 1))
            start = None
    assert spans == want


@settings(max_examples=examples(60))
@given(name=st.one_of(st.sampled_from(AXIS_NAMES + ("x", "y", "z", "-z", " +Y ")), st.text(max_size=4),
                      st.integers(), st.none(), st.floats()))
def test_parse_axis(name, ):
    got, error = outcome(F.parse_axis, name, "forward_axis")
    key = str(name).strip().upper()
    key = "+" + key if key in ("X", "Y", "Z") else key
    if key in F.AXES:
        assert error is None and got == F.AXES[key]
    else:
        refused(error, {"forward_axis"})


# ------------------------------------------------------------------ the shared checks
@pytest.mark.parametrize(
    "value, message",
    [
        ([[1.0, 2.0], [3.0]], "regular array"),
        (["1", "2"], "strings"),
        ([True, False], "booleans"),
        ([1j, 2.0], "complex"),
        ([1.0, None], "real numbers"),
        ([1.0, 10**400], "real numbers"),
        (np.array([1.0, np.nan]), r"non-finite value at index \(1,\)"),
        ({"a": 1}, "real numbers"),
    ],
)
def test_real_array_refuses_what_is_not_numbers(value, message):
    with pytest.raises(PathglideError, match=message) as info:
        C.real_array(value, "x")
    assert info.value.parameter == "x" and "`x`" in str(info.value)


def test_real_array_converts_ints_and_big_python_ints():
    np.testing.assert_array_equal(C.real_array([1, 2], "x"), [1.0, 2.0])
    assert C.real_array(np.array([1, 2], np.uint8), "x").dtype == np.float64
    np.testing.assert_array_equal(C.real_array([2**70, 1], "x"), [2.0**70, 1.0])
    assert C.real_array(np.float32(1.5), "x").shape == ()


def test_empty_batches_are_fine():
    assert Q.slerp(np.zeros((0, 4)), [1.0, 0, 0, 0], 0.5).shape == (0, 4)
    assert M.quaternion_from_matrix(np.zeros((0, 3, 3))).shape == (0, 4)
    assert M.matrix_from_quaternion(np.zeros((0, 4))).shape == (0, 3, 3)
    assert Q.interpolate_keys([[1.0, 0, 0, 0], [0, 1, 0, 0]], [0, 1], np.zeros(0)).shape == (0, 4)
