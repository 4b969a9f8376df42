"""Properties of Bézier keys for any keys: through the keys, exact, within tolerance,
the same per channel as all at once, linear in the values, blind to a shift in time.

Checked against references independent of the code: the Hermite cubic written out
from the handles' slopes, scipy's ``BarycentricInterpolator`` and ``CubicSpline``.
"""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.interpolate import BarycentricInterpolator, CubicSpline
from strategies import examples

from pathglide.core.keys import bezier_keys, evaluate

CUBIC = ["catmull-rom", "kochanek-bartels", "natural-cubic", "parabolic", "linear", "hermite", "bspline"]
INTERPOLATING = ["catmull-rom", "kochanek-bartels", "natural-cubic", "parabolic", "linear", "hermite", "lagrange"]
ENDS = ["natural", "clamped", "extrapolate", "not-a-knot"]


@st.composite
def keyed(draw, max_keys=12, max_channels=4):
    n = draw(st.integers(2, max_keys))
    c = draw(st.integers(1, max_channels))
    seed = draw(st.integers(0, 2**32 - 1))
    rng = np.random.default_rng(seed)
    start = draw(st.sampled_from([0.0, 1.0, -40.0, 1000.0]))
    frames = start + np.cumsum(rng.uniform(0.5, 10.0, n))
    scale = draw(st.sampled_from([1.0, 1e-3, 100.0]))
    values = rng.normal(size=(n, c)) * scale + draw(st.sampled_from([0.0, 5.0, -300.0]))
    return frames, values, rng


def family_args(draw, family, frames, values, rng):
    n, c = values.shape
    text = family
    params = {}
    ends = "natural" if family in ("bspline",) else draw(st.sampled_from(ENDS))
    if family == "kochanek-bartels":
        if draw(st.booleans()):
            text += ":tension={:.3f},continuity={:.3f},bias={:.3f}".format(*rng.uniform(-1, 1, 3))
        else:
            params = {k: rng.uniform(-1, 1, n) for k in ("tension", "continuity", "bias")}
    elif family == "catmull-rom" and draw(st.booleans()):
        text += f":tension={rng.uniform(-1, 1):.3f}"
    elif family == "hermite":
        params = {"slopes": rng.normal(size=(n, c))}
    if ends == "clamped" and family in ("catmull-rom", "kochanek-bartels", "natural-cubic", "parabolic"):
        params.update(start_slope=rng.normal(size=c), end_slope=float(rng.normal()))
    return text, ends, params


def hermite_from_handles(keys, at):
    """The cubic Hermite curve with each key's value and its handles' slopes, written out."""
    t, y = keys.frames, keys.co[..., 1]
    m_in, m_out = keys.slopes()
    i = np.clip(np.searchsorted(t, at, side="right") - 1, 0, len(t) - 2)
    h = (t[i + 1] - t[i])[:, None]
    s = ((at - t[i]) / (t[i + 1] - t[i]))[:, None]
    return ((2 * s**3 - 3 * s**2 + 1) * y[i] + (s**3 - 2 * s**2 + s) * h * m_out[i]
            + (-2 * s**3 + 3 * s**2) * y[i + 1] + (s**3 - s**2) * h * m_in[i + 1])


@settings(max_examples=examples(80), deadline=None)
@given(data=st.data(), family=st.sampled_from(INTERPOLATING))
def test_interpolating_families_pass_through_the_keys(data, family):
    frames, values, rng = data.draw(keyed())
    text, ends, params = family_args(data.draw, family, frames, values, rng)
    keys = bezier_keys(frames, values, text, ends=ends, key_params=params, tolerance=1e-3 * np.abs(values).max())
    size = np.abs(values).max()
    np.testing.assert_allclose(evaluate(keys, frames), values, rtol=0, atol=1e-12 * size)
    assert keys.changed and keys.exact == (family != "lagrange" or len(frames) <= 4)


@settings(max_examples=examples(80), deadline=None)
@given(data=st.data(), family=st.sampled_from(CUBIC))
def test_cubic_families_are_exact_and_blenders_curve_is_their_cubic(data, family):
    frames, values, rng = data.draw(keyed())
    text, ends, params = family_args(data.draw, family, frames, values, rng)
    keys = bezier_keys(frames, values, text, ends=ends, key_params=params)
    assert keys.exact and keys.max_error == 0.0 and not keys.inserted.any()
    if family == "bspline":
        return  # its x(u) is not linear: tested against the B-spline basis in test_bezier_keys.py
    np.testing.assert_array_equal(keys.frames, frames)
    at = np.sort(rng.uniform(frames[0], frames[-1], 200))
    size = np.abs(values).max() + np.abs(np.diff(values, axis=0)).max()
    np.testing.assert_allclose(evaluate(keys, at), hermite_from_handles(keys, at), rtol=0, atol=1e-12 * size)


@settings(max_examples=examples(40), deadline=None)
@given(data=st.data(), tol=st.sampled_from([1e-2, 1e-4, 1e-6]))
def test_lagrange_stays_within_tolerance(data, tol):
    frames, values, rng = data.draw(keyed(max_keys=9, max_channels=3))
    tolerance = tol * np.abs(values).max()
    keys = bezier_keys(frames, values, "lagrange", tolerance=tolerance)
    at = np.unique(np.concatenate([np.linspace(a, b, 150) for a, b in zip(keys.frames[:-1], keys.frames[1:])]))
    ref = BarycentricInterpolator(frames, values)(at)
    err = np.abs(evaluate(keys, at) - ref).max()
    # the polynomial itself is only known to its rounding (large where it oscillates far from the keys)
    assert err <= tolerance * (1 + 1e-6) + 1e-12 * np.abs(ref).max()
    assert keys.max_error <= tolerance or any(m.level == "WARNING" and "tolerance" in m.text for m in keys.messages)
    np.testing.assert_array_equal(keys.co[~keys.inserted][..., 1], values)


@settings(max_examples=examples(60), deadline=None)
@given(data=st.data(), family=st.sampled_from(CUBIC + ["lagrange"]))
def test_all_channels_at_once_equal_one_at_a_time(data, family):
    frames, values, rng = data.draw(keyed(max_keys=8))
    text, ends, params = family_args(data.draw, family, frames, values, rng)
    if family == "lagrange":
        return  # its added keys are shared by the channels: the union of each one's
    keys = bezier_keys(frames, values, text, ends=ends, key_params=params)
    for j in range(values.shape[1]):
        own = {k: (v[:, j] if np.ndim(v) == 2 else (v[j] if np.ndim(v) == 1 and k.endswith("_slope") else v))
               for k, v in params.items()}
        one = bezier_keys(frames, values[:, j], text, ends=ends, key_params=own)
        for name in ("co", "handle_left", "handle_right"):
            np.testing.assert_allclose(getattr(keys, name)[:, j], getattr(one, name)[:, 0], rtol=1e-13, atol=1e-13)


@settings(max_examples=examples(60), deadline=None)
@given(data=st.data(), family=st.sampled_from(CUBIC))
def test_linear_in_the_values_and_blind_to_a_shift_in_time(data, family):
    frames, values, rng = data.draw(keyed(max_keys=8))
    text, ends, params = family_args(data.draw, family, frames, values, rng)
    if "start_slope" in params or family == "hermite":
        return  # given slopes do not scale with the values
    keys = bezier_keys(frames, values, text, ends=ends, key_params=params)
    a, b = 2.5, -7.0
    scaled = bezier_keys(frames + 100.0, a * values + b, text, ends=ends, key_params=params)
    size = np.abs(values).max() * 10 + 10
    np.testing.assert_allclose(scaled.co[..., 1], a * keys.co[..., 1] + b, rtol=0, atol=1e-12 * size)
    np.testing.assert_allclose(scaled.handle_right[..., 1], a * keys.handle_right[..., 1] + b, rtol=0, atol=1e-12 * size)
    np.testing.assert_allclose(scaled.handle_left[..., 0], keys.handle_left[..., 0] + 100.0, rtol=0, atol=1e-9)


@settings(max_examples=examples(40), deadline=None)
@given(data=st.data())
def test_natural_cubic_is_c2_and_scipys(data):
    frames, values, _ = data.draw(keyed())
    ends = data.draw(st.sampled_from(["natural", "not-a-knot", "clamped"]))
    keys = bezier_keys(frames, values, "natural-cubic", ends=ends)
    at = np.linspace(frames[0], frames[-1], 301)
    size = np.abs(values).max()
    np.testing.assert_allclose(evaluate(keys, at), CubicSpline(frames, values, bc_type=ends)(at), rtol=0,
                               atol=1e-10 * size)
