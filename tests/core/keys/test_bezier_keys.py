"""Bézier keys of every key family against independent references.

scipy's ``CubicSpline`` (natural, clamped, not-a-knot) and ``CubicHermiteSpline``, the
``splines`` library's ``KochanekBartels`` and ``CatmullRom`` (their ``grid`` is the
keys' times), Kochanek & Bartels's tangents written out here, the parabolas of
Overhauser's blending built here, the uniform B-spline's basis matrix, and scipy's
``BarycentricInterpolator`` for Lagrange.  ``evaluate`` (Blender's evaluation of Bézier
keys) is compared with each family's curve at sub-frames.
"""

from __future__ import annotations

import numpy as np
import pytest
import splines
from scipy.interpolate import BarycentricInterpolator, CubicHermiteSpline, CubicSpline

from pathglide.core.errors import InvalidParameterError
from pathglide.core.keys import KEY_FAMILIES, BezierKeys, bezier_keys, evaluate

RNG = np.random.default_rng(20261217)
T_UNEVEN = np.cumsum(RNG.uniform(0.5, 6.0, 9)) + 3.0
Y = RNG.normal(size=(9, 3)) * [1.0, 10.0, 0.1]
T_EVEN = 5.0 + 2.5 * np.arange(9)


def sub_frames(t, per=60):
    """Sub-frames covering every interval, the keys included."""
    return np.unique(np.concatenate([np.linspace(a, b, per) for a, b in zip(t[:-1], t[1:])]))


def hermite_curve(t, y, m_in, m_out, at):
    """The piecewise cubic Hermite curve with slopes m_out at each segment's start and
    m_in at its end, written out (the family's own cubic)."""
    i = np.clip(np.searchsorted(t, at, side="right") - 1, 0, len(t) - 2)
    h = (t[i + 1] - t[i])[:, None]
    s = ((at - t[i]) / (t[i + 1] - t[i]))[:, None]
    return ((2 * s**3 - 3 * s**2 + 1) * y[i] + (s**3 - 2 * s**2 + s) * h * m_out[i]
            + (-2 * s**3 + 3 * s**2) * y[i + 1] + (s**3 - s**2) * h * m_in[i + 1])


def kb_1984_slopes(t, y, T, C, B):
    """Kochanek & Bartels 1984, adjusted for uneven spacing, as slopes per frame (interior keys)."""
    dt, dy = np.diff(t), np.diff(y, axis=0)
    m_in, m_out = np.zeros_like(y), np.zeros_like(y)
    for i in range(1, len(t) - 1):
        td = (1 - T) * (1 + C) * (1 + B) / 2 * dy[i - 1] + (1 - T) * (1 - C) * (1 - B) / 2 * dy[i]
        ts = (1 - T) * (1 - C) * (1 + B) / 2 * dy[i - 1] + (1 - T) * (1 + C) * (1 - B) / 2 * dy[i]
        td = td * 2 * dt[i] / (dt[i - 1] + dt[i])  # outgoing, per unit parameter of segment i
        ts = ts * 2 * dt[i - 1] / (dt[i - 1] + dt[i])  # incoming, per unit parameter of segment i - 1
        m_out[i], m_in[i] = td / dt[i], ts / dt[i - 1]
    return m_in, m_out


# ------------------------------------------------------------------ natural cubic
@pytest.mark.parametrize("ends, bc", [("natural", "natural"), ("clamped", "clamped"), ("not-a-knot", "not-a-knot")])
@pytest.mark.parametrize("n", [2, 3, 4, 5, 9])
def test_natural_cubic_is_scipys_cubic_spline(ends, bc, n):
    t, y = T_UNEVEN[:n], Y[:n]
    keys = bezier_keys(t, y, "natural-cubic", ends=ends)
    at = sub_frames(t)
    np.testing.assert_allclose(evaluate(keys, at), CubicSpline(t, y, bc_type=bc)(at), rtol=0, atol=1e-12 * 10)
    assert keys.exact and keys.max_error == 0.0
    np.testing.assert_array_equal(keys.frames, t)


def test_natural_cubic_clamped_with_given_end_slopes():
    start, end = np.array([1.0, -2.0, 0.5]), np.array([0.0, 3.0, -1.0])
    keys = bezier_keys(T_UNEVEN, Y, "natural-cubic", ends="clamped",
                       key_params={"start_slope": start, "end_slope": end})
    ref = CubicSpline(T_UNEVEN, Y, bc_type=((1, start), (1, end)))
    at = sub_frames(T_UNEVEN)
    np.testing.assert_allclose(evaluate(keys, at), ref(at), atol=1e-11)


def test_extrapolate_ends_clamp_the_chord_slopes():
    keys = bezier_keys(T_UNEVEN, Y, "natural-cubic", ends="extrapolate")
    d0 = (Y[1] - Y[0]) / (T_UNEVEN[1] - T_UNEVEN[0])
    d1 = (Y[-1] - Y[-2]) / (T_UNEVEN[-1] - T_UNEVEN[-2])
    ref = CubicSpline(T_UNEVEN, Y, bc_type=((1, d0), (1, d1)))
    at = sub_frames(T_UNEVEN)
    np.testing.assert_allclose(evaluate(keys, at), ref(at), atol=1e-11)


# ------------------------------------------------------------------ Kochanek-Bartels, Catmull-Rom
@pytest.mark.parametrize("tcb", [(0, 0, 0), (0.5, 0, 0), (-0.3, 0.6, -0.4), (0.2, -1.0, 1.0), (1.0, 0.3, 0.2)])
def test_kochanek_bartels_even_keys_is_the_splines_library(tcb):
    text = "kochanek-bartels:tension={},continuity={},bias={}".format(*tcb)
    keys = bezier_keys(T_EVEN, Y, text)
    ref = splines.KochanekBartels(Y, grid=T_EVEN, tcb=tcb)  # natural ends, as ours by default
    at = sub_frames(T_EVEN)
    np.testing.assert_allclose(evaluate(keys, at), ref.evaluate(at), rtol=0, atol=1e-12 * 10)


def test_catmull_rom_even_keys_is_the_splines_library():
    keys = bezier_keys(T_EVEN, Y, "catmull-rom")
    at = sub_frames(T_EVEN)
    np.testing.assert_allclose(evaluate(keys, at), splines.CatmullRom(Y, grid=T_EVEN).evaluate(at), atol=1e-11)


@pytest.mark.parametrize("tcb", [(0, 0, 0), (0.4, 0, 0), (-0.3, 0.6, -0.4), (0.1, -0.8, 0.5)])
def test_kochanek_bartels_uneven_keys_is_the_1984_adjustment(tcb):
    keys = bezier_keys(T_UNEVEN, Y, KEY_FAMILIES.build("kochanek-bartels", **dict(zip(("tension", "continuity", "bias"), tcb))))
    m_in, m_out = kb_1984_slopes(T_UNEVEN, Y, *tcb)
    # natural ends (zero second derivative), written out
    m_out[0] = (3 * (Y[1] - Y[0]) / (T_UNEVEN[1] - T_UNEVEN[0]) - m_in[1]) / 2
    m_in[-1] = (3 * (Y[-1] - Y[-2]) / (T_UNEVEN[-1] - T_UNEVEN[-2]) - m_out[-2]) / 2
    at = sub_frames(T_UNEVEN)
    np.testing.assert_allclose(evaluate(keys, at), hermite_curve(T_UNEVEN, Y, m_in, m_out, at), rtol=0, atol=1e-12 * 10)
    left, right = keys.slopes()
    np.testing.assert_allclose(left[1:-1], m_in[1:-1], rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(right[1:-1], m_out[1:-1], rtol=1e-12, atol=1e-12)
    assert keys.aligned[1:-1].all() == (tcb[1] == 0)


def test_catmull_rom_is_the_central_difference_and_the_cardinal_tension():
    for tension in (0.0, 0.5, -0.5):
        keys = bezier_keys(T_UNEVEN, Y, f"catmull-rom:tension={tension}")
        left, right = keys.slopes()
        want = (1 - tension) * (Y[2:] - Y[:-2]) / (T_UNEVEN[2:] - T_UNEVEN[:-2])[:, None]
        np.testing.assert_allclose(left[1:-1], want, rtol=1e-12)
        np.testing.assert_allclose(right[1:-1], want, rtol=1e-12)
        kb = bezier_keys(T_UNEVEN, Y, f"kochanek-bartels:tension={tension}")
        np.testing.assert_allclose(kb.handle_right, keys.handle_right, rtol=1e-14)


def test_per_key_tcb_and_the_splines_library():
    rng = np.random.default_rng(4)
    tcb = rng.uniform(-1, 1, (len(T_EVEN), 3))
    keys = bezier_keys(T_EVEN, Y, "kochanek-bartels",
                       key_params={"tension": tcb[:, 0], "continuity": tcb[:, 1], "bias": tcb[:, 2]})
    ref = splines.KochanekBartels(Y, grid=T_EVEN, tcb=tcb[1:-1])
    at = sub_frames(T_EVEN)
    np.testing.assert_allclose(evaluate(keys, at), ref.evaluate(at), atol=1e-11)


def test_per_channel_tcb_equals_one_channel_at_a_time():
    tension = np.array([[0.5, -0.5, 0.0]])  # (1, c): per channel
    keys = bezier_keys(T_UNEVEN, Y, "kochanek-bartels", key_params={"tension": tension})
    for j, tj in enumerate(tension[0]):
        one = bezier_keys(T_UNEVEN, Y[:, j], f"kochanek-bartels:tension={tj}")
        np.testing.assert_allclose(keys.handle_right[:, j], one.handle_right[:, 0], rtol=1e-15)


def test_extrapolate_ends_of_kochanek_bartels_use_the_end_keys_tcb():
    t, y = T_UNEVEN[:4], Y[:4, 0]
    tension = np.array([0.5, 0.0, 0.0, -0.5])
    keys = bezier_keys(t, y, "kochanek-bartels", ends="extrapolate", key_params={"tension": tension})
    left, right = keys.slopes()
    d0, d1 = (y[1] - y[0]) / (t[1] - t[0]), (y[-1] - y[-2]) / (t[-1] - t[-2])
    assert right[0, 0] == pytest.approx(0.5 * d0, rel=1e-12)
    assert left[-1, 0] == pytest.approx(1.5 * d1, rel=1e-12)


# ------------------------------------------------------------------ parabolic blending
def parabola(t3, y3):
    return np.polynomial.polynomial.Polynomial.fit(t3, y3, 2)


def test_parabolic_is_the_blend_of_neighbouring_parabolas():
    t, y = T_UNEVEN, Y[:, 1]
    keys = bezier_keys(t, y, "parabolic", ends="not-a-knot")
    for i in range(len(t) - 1):
        at = np.linspace(t[i], t[i + 1], 31)
        left = parabola(t[max(i - 1, 0):max(i - 1, 0) + 3], y[max(i - 1, 0):max(i - 1, 0) + 3])
        j = min(i, len(t) - 3)
        right = parabola(t[j:j + 3], y[j:j + 3])
        w = (at - t[i]) / (t[i + 1] - t[i])  # weight linear in time
        blend = (1 - w) * left(at) + w * right(at)
        np.testing.assert_allclose(evaluate(keys, at)[:, 0], blend, rtol=0, atol=1e-11)


def test_parabolic_uneven_keys_is_splines_barry_goldman_catmull_rom():
    keys = bezier_keys(T_UNEVEN, Y, "parabolic")
    at = sub_frames(T_UNEVEN)
    np.testing.assert_allclose(evaluate(keys, at), splines.CatmullRom(Y, grid=T_UNEVEN).evaluate(at), atol=1e-11)


# ------------------------------------------------------------------ Hermite, linear
def test_hermite_is_scipys_cubic_hermite_spline():
    slopes = RNG.normal(size=Y.shape)
    keys = bezier_keys(T_UNEVEN, Y, "hermite", key_params={"slopes": slopes})
    at = sub_frames(T_UNEVEN)
    np.testing.assert_allclose(evaluate(keys, at), CubicHermiteSpline(T_UNEVEN, Y, slopes)(at), rtol=0, atol=1e-11)


def test_hermite_with_different_slopes_on_each_side():
    m_in, m_out = RNG.normal(size=Y.shape), RNG.normal(size=Y.shape)
    keys = bezier_keys(T_UNEVEN, Y, "hermite", key_params={"slopes_in": m_in, "slopes_out": m_out})
    at = sub_frames(T_UNEVEN)
    np.testing.assert_allclose(evaluate(keys, at), hermite_curve(T_UNEVEN, Y, m_in, m_out, at), atol=1e-11)


def test_linear_is_np_interp():
    keys = bezier_keys(T_UNEVEN, Y, "linear")
    at = sub_frames(T_UNEVEN)
    want = np.stack([np.interp(at, T_UNEVEN, Y[:, j]) for j in range(3)], axis=1)
    np.testing.assert_allclose(evaluate(keys, at), want, rtol=0, atol=1e-12 * 10)


# ------------------------------------------------------------------ B-spline
def test_bspline_keys_are_the_uniform_b_spline_exactly():
    t, y = T_UNEVEN, Y
    keys = bezier_keys(t, y, "bspline")
    p = np.stack([np.broadcast_to(t[:, None], y.shape), y], axis=-1)
    q = np.concatenate([2 * p[:1] - p[1:2], p, 2 * p[-1:] - p[-2:-1]])  # reflected phantoms
    basis = np.array([[-1, 3, -3, 1], [3, -6, 3, 0], [-3, 0, 3, 0], [1, 4, 1, 0]]) / 6.0  # rows: powers u^3..1
    u = np.linspace(0, 1, 41)
    powers = np.stack([u**3, u**2, u, np.ones_like(u)], axis=1)
    for seg in range(len(t) - 1):
        points = np.einsum("sk,kj,jcd->scd", powers, basis, q[seg:seg + 4])  # (s, c, 2)
        for j in range(3):
            got = evaluate(keys, points[:, j, 0])[:, j]
            np.testing.assert_allclose(got, points[:, j, 1], rtol=0, atol=1e-11)
    assert keys.exact
    assert keys.co[0, 0, 0] == t[0] and keys.co[-1, 0, 0] == t[-1]
    assert any("no longer passes through" in m.text and m.level == "WARNING" for m in keys.messages)
    assert not np.allclose(keys.frames[1:-1], t[1:-1])  # uneven keys: the frames move


def test_bspline_even_keys_keep_their_frames():
    keys = bezier_keys(T_EVEN, Y, "bspline")
    np.testing.assert_allclose(keys.frames, T_EVEN, rtol=1e-15)
    assert any("frames are kept" in m.text for m in keys.messages)


# ------------------------------------------------------------------ Lagrange
def reference_bisection_count(t, y, tol):
    """Keys a plain recursive bisection needs (Hermite segments with exact slopes,
    checked at 200 points), from scipy's BarycentricInterpolator."""
    poly = BarycentricInterpolator(t, y)

    def slope(x):
        return poly.derivative(x)

    count = len(t)
    stack = list(zip(t[:-1], t[1:]))
    while stack:
        a, b = stack.pop()
        at = np.linspace(a, b, 200)
        s = (at - a) / (b - a)
        h = b - a
        ya, yb, ma, mb = poly(a), poly(b), slope(a), slope(b)
        approx = ((2 * s**3 - 3 * s**2 + 1)[:, None] * ya + (s**3 - 2 * s**2 + s)[:, None] * h * ma
                  + (-2 * s**3 + 3 * s**2)[:, None] * yb + (s**3 - s**2)[:, None] * h * mb)
        if np.abs(approx - poly(at)).max() > tol:
            m = (a + b) / 2
            count += 1
            stack += [(a, m), (m, b)]
    return count


@pytest.mark.parametrize("n, tol", [(5, 1e-3), (7, 1e-4), (9, 1e-5)])
def test_lagrange_within_tolerance_with_few_keys(n, tol):
    t, y = T_UNEVEN[:n], Y[:n]
    keys = bezier_keys(t, y, "lagrange", tolerance=tol)
    at = sub_frames(keys.frames, 400)
    err = np.abs(evaluate(keys, at) - BarycentricInterpolator(t, y)(at)).max()
    assert err <= tol * (1 + 1e-6)
    assert keys.max_error <= tol and keys.max_error == pytest.approx(err, rel=1e-3)
    assert not keys.exact
    np.testing.assert_array_equal(keys.co[~keys.inserted, 0, 0], t)
    np.testing.assert_array_equal(keys.co[~keys.inserted][..., 1], y)  # the given keys, exactly
    assert len(keys.co) <= reference_bisection_count(t, y, tol)
    assert keys.inserted.sum() == len(keys.co) - n
    assert (n > 6) == any("oscillates" in m.text for m in keys.messages)


def test_lagrange_through_four_keys_is_exact():
    t, y = T_UNEVEN[:4], Y[:4]
    keys = bezier_keys(t, y, "lagrange")
    assert keys.exact and len(keys.co) == 4 and keys.max_error < 1e-12
    at = sub_frames(t)
    np.testing.assert_allclose(evaluate(keys, at), BarycentricInterpolator(t, y)(at), atol=1e-11)


def test_lagrange_refuses_too_many_keys():
    t = np.arange(31.0)
    with pytest.raises(InvalidParameterError, match="`values`.*31 keys") as info:
        bezier_keys(t, np.sin(t), "lagrange")
    assert info.value.parameter == "values"


# ------------------------------------------------------------------ handles, ends, evaluation
@pytest.mark.parametrize("family", ["catmull-rom", "natural-cubic", "parabolic", "linear", "kochanek-bartels:continuity=0.5"])
def test_handles_are_at_thirds_and_the_end_handles_continue_the_end_slope(family):
    keys = bezier_keys(T_UNEVEN, Y, family)
    dt = np.diff(T_UNEVEN)
    np.testing.assert_allclose(keys.handle_right[:-1, :, 0] - keys.co[:-1, :, 0], dt[:, None] / 3 + 0 * Y[1:], rtol=1e-12)
    np.testing.assert_allclose(keys.co[1:, :, 0] - keys.handle_left[1:, :, 0], dt[:, None] / 3 + 0 * Y[1:], rtol=1e-12)
    np.testing.assert_allclose(keys.co[0] - keys.handle_left[0], keys.handle_right[0] - keys.co[0], rtol=1e-12)
    np.testing.assert_allclose(keys.co[-1] - keys.handle_left[-1], keys.handle_right[-1] - keys.co[-1], rtol=1e-12)
    # Blender's linear extrapolation continues the end slopes
    left, right = keys.slopes()
    before = evaluate(keys, [T_UNEVEN[0] - 10.0], extrapolation="linear")[0]
    np.testing.assert_allclose(before, Y[0] - 10.0 * right[0], rtol=1e-12)
    after = evaluate(keys, [T_UNEVEN[-1] + 4.0], extrapolation="linear")[0]
    np.testing.assert_allclose(after, Y[-1] + 4.0 * left[-1], rtol=1e-12)
    held = evaluate(keys, [-np.inf, T_UNEVEN[0] - 1, T_UNEVEN[-1] + 1, np.inf])
    np.testing.assert_array_equal(held, Y[[0, 0, -1, -1]])


def test_natural_ends_have_zero_second_derivative():
    keys = bezier_keys(T_UNEVEN, Y, "catmull-rom")
    h = 1e-3
    for a, sign in ((T_UNEVEN[0], 1), (T_UNEVEN[-1], -1)):
        at = a + sign * np.array([0.0, h, 2 * h])
        v = evaluate(keys, at)
        curvature = (v[0] - 2 * v[1] + v[2]) / h**2  # one-sided: second derivative at a + h
        third = np.abs(curvature).max()
        assert third < 50 * h * np.abs(Y).max() / np.diff(T_UNEVEN).min() ** 3 + 1e-6


def test_evaluate_solves_blenders_cubic_in_time():
    # handles not at thirds: Blender solves x(u) = frame on the cubic in time
    co = np.array([[[0.0, 0.0]], [[10.0, 1.0]]])
    hl = np.array([[[-1.0, 0.0]], [[9.0, 1.0]]])
    hr = np.array([[[1.0, 0.0]], [[11.0, 1.0]]])
    keys = BezierKeys(co, hl, hr, True, 0.0, [], np.zeros(2, dtype=bool))
    u = np.linspace(0, 1, 101)
    x = 3 * (1 - u) ** 2 * u * 1.0 + 3 * (1 - u) * u**2 * 9.0 + u**3 * 10.0
    y = 3 * (1 - u) * u**2 + u**3
    np.testing.assert_allclose(evaluate(keys, x)[:, 0], y, atol=1e-13)
    # overlapping handles are shortened as Blender does (BKE_fcurve_correct_bezpart)
    hr2 = np.array([[[8.0, 2.0]], [[11.0, 1.0]]])
    hl2 = np.array([[[-1.0, 0.0]], [[2.0, -1.0]]])
    crossed = BezierKeys(co, hl2, hr2, True, 0.0, [], np.zeros(2, dtype=bool))
    fac = 10.0 / (8.0 + 8.0)
    x1, y1, x2, y2 = 8.0 * fac, 2.0 * fac, 10.0 - 8.0 * fac, 1.0 - 2.0 * fac
    x = 3 * (1 - u) ** 2 * u * x1 + 3 * (1 - u) * u**2 * x2 + u**3 * 10.0
    y = 3 * (1 - u) ** 2 * u * y1 + 3 * (1 - u) * u**2 * y2 + u**3 * 1.0
    np.testing.assert_allclose(evaluate(crossed, x)[:, 0], y, atol=1e-12)


# ------------------------------------------------------------------ degenerate and bad input
@pytest.mark.parametrize("family", ["catmull-rom", "kochanek-bartels:tension=0.5", "natural-cubic", "parabolic",
                                    "bspline", "lagrange", "linear"])
@pytest.mark.parametrize("ends", ["natural", "not-a-knot"])
def test_two_keys_give_the_straight_line(family, ends):
    if family == "bspline" and ends == "not-a-knot":
        ends = "extrapolate"
    keys = bezier_keys([2.0, 7.0], [[1.0, -3.0]] * 1 + [[4.0, 2.0]], family, ends=ends)
    at = np.linspace(2, 7, 51)
    want = np.stack([1.0 + 3.0 * (at - 2) / 5, -3.0 + 5.0 * (at - 2) / 5], axis=1)
    np.testing.assert_allclose(evaluate(keys, at), want, atol=1e-13)
    if family != "linear":
        assert any("straight line" in m.text for m in keys.messages) or family in ("bspline", "lagrange")


def test_two_keys_clamped_give_the_ease():
    keys = bezier_keys([0.0, 10.0], [0.0, 1.0], "natural-cubic", ends="clamped")
    at = np.linspace(0, 10, 11)
    s = at / 10
    np.testing.assert_allclose(evaluate(keys, at)[:, 0], 3 * s**2 - 2 * s**3, atol=1e-14)


@pytest.mark.parametrize("values", [[], [3.0]])
def test_fewer_than_two_keys_is_nothing_to_interpolate(values):
    frames = list(range(len(values)))
    keys = bezier_keys(frames, values, "catmull-rom")
    assert not keys.changed and keys.co.shape == (len(values), 1, 2)
    assert len(keys.messages) == 1 and "`values`" in keys.messages[0].text
    assert "nothing to interpolate" in keys.messages[0].text


@pytest.mark.parametrize("frames, match", [
    ([0, 1, 1, 2], "frame 1 at index 2 repeats frame 1 at index 1"),
    ([0, 2, 1, 3], "frame 1 at index 2 comes before frame 2 at index 1"),
    ([0, 1, np.nan, 3], "non-finite value at index \\(2,\\)"),
])
def test_bad_frames_are_named(frames, match):
    with pytest.raises(InvalidParameterError, match=match) as info:
        bezier_keys(frames, [0.0, 1.0, 2.0, 3.0], "catmull-rom")
    assert info.value.parameter == "frames" and "`frames`" in str(info.value)


def test_bad_values_are_named():
    for values, match in (([0, 1, np.nan, 3], "`values` has a non-finite"), ([0, 1, 2], "one row per frame"),
                          (np.zeros((4, 2, 2)), "shape \\(n,\\) or \\(n, c\\)")):
        with pytest.raises(InvalidParameterError, match=match) as info:
            bezier_keys([0, 1, 2, 3], values, "natural-cubic")
        assert info.value.parameter == "values"


@pytest.mark.parametrize("name", ["tension", "continuity", "bias"])
def test_tcb_outside_the_unit_range_is_named_with_the_key(name):
    with pytest.raises(InvalidParameterError, match=f"`{name}` must be between -1 and 1") as info:
        bezier_keys(T_EVEN, Y, f"kochanek-bartels:{name}=1.5")
    assert info.value.parameter == name
    per = np.zeros(len(T_EVEN))
    per[3] = -1.25
    with pytest.raises(InvalidParameterError, match=f"`{name}` of key 3 \\(frame 12.5, channel 0\\) is -1.25") as info:
        bezier_keys(T_EVEN, Y, "kochanek-bartels", key_params={name: per})
    assert info.value.parameter == name


def test_bad_options_are_named():
    cases = [
        (dict(family="cubic-spline"), "family", "did you mean"),
        (dict(family="catmull-rom", ends="free"), "ends", "natural, clamped"),
        (dict(family="catmull-rom", tolerance=0.0), "tolerance", "greater than 0"),
        (dict(family="bspline", ends="clamped"), "ends", "bspline"),
        (dict(family="hermite"), "key_params", "slopes"),
        (dict(family="catmull-rom", key_params={"tensoin": 0.1}), "key_params", "did you mean 'tension'"),
        (dict(family="catmull-rom", key_params={"bias": 0.1}), "key_params", "takes no 'bias'"),
        (dict(family="catmull-rom", key_params={"start_slope": 0.1}), "key_params", "clamped"),
        (dict(family="kochanek-bartels", key_params={"tension": np.zeros(3)}), "tension", "one per key"),
        (dict(family=3), "family", "KeyFamily"),
    ]
    for kwargs, name, match in cases:
        with pytest.raises(InvalidParameterError, match=match) as info:
            bezier_keys(T_EVEN, Y, **kwargs)
        assert info.value.parameter == name, (kwargs, info.value)
    with pytest.raises(InvalidParameterError, match="`keys`"):
        evaluate("keys", [1.0])
    with pytest.raises(InvalidParameterError, match="`frames` is NaN"):
        evaluate(bezier_keys(T_EVEN, Y, "linear"), [np.nan])
