"""Properties of the distance-time functions (hypothesis): every named function, keyed timing
and velocity sketch runs from 0 to 1 without jumps; the ones that may not reverse are
monotone.  Strategies: ``tests/support/strategies.py``."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from scipy import integrate
from scipy.interpolate import CubicHermiteSpline, PchipInterpolator
from strategies import NON_REVERSING, examples

from pathglide.core.timing import KeyedTiming, VelocitySketch, timing_from_text, timing_names


def _easing_parameters(draw, name):
    kind = name.rsplit("-in", 1)[0].rsplit("-out", 1)[0]
    if kind == "back":
        return f"{name}:overshoot={draw(st.floats(0.0, 4.0)):.6g}"
    if kind == "elastic":
        # (period 0 is Blender's default; below 1e-4 it is refused, and near 1e-4 the wave is too fast for the check)
        period = draw(st.one_of(st.just(0.0), st.floats(0.01, 1.0)))
        return f"{name}:amplitude={draw(st.sampled_from([0.0, 0.0, 0.5, 1.0, 2.5])):g},period={period:.6g}"
    if name == "sine-cruise":
        k1 = draw(st.floats(0.01, 0.98))
        return f"sine-cruise:k1={k1:.6g},k2={draw(st.floats(k1, 0.99)):.6g}"
    if name == "parabolic":
        t1 = draw(st.floats(0.01, 0.98))
        return f"parabolic:t1={t1:.6g},t2={draw(st.floats(t1, 0.99)):.6g}"
    return name


@st.composite
def named_timings(draw, name):
    """The named distance function with random parameters, as its text."""
    return _easing_parameters(draw, name)


def breakpoints(f):
    """Where the formulas of a named function change (their seams)."""
    pts = [0.0, 0.5, 1.0]
    p = f.parameters()
    pts += [float(v) for k, v in p.items() if k in ("k1", "k2", "t1", "t2")]
    bands = [1 / 2.75, 2 / 2.75, 2.5 / 2.75]
    for b in bands:  # the bounce bands, in every mode's own time
        pts += [b, 1 - b, b / 2, 1 - b / 2, 0.5 - b / 2, 0.5 + b / 2]
    if "period" in p:
        period = p["period"] or (0.45 if f.name.endswith("in-out") else 0.3)
        pts += [period / 4, 1 - period / 4, 0.5 - period / 8, 0.5 + period / 8]
    return np.clip(np.array(pts), 0.0, 1.0)


def assert_continuous(f, where, h=1e-12, lipschitz=1e3, holder=4.0):
    """|s(t + h) - s(t)| <= L h + C sqrt(h) on both sides of every point (a jump breaks any such bound)."""
    bound = lipschitz * h + holder * math.sqrt(h)
    t = np.asarray(where, dtype=float)
    s = f.value(t)
    for side in (-h, h):
        near = np.clip(t + side, 0.0, 1.0)
        step = np.abs(f.value(near) - s)
        bad = np.flatnonzero(step > bound)
        assert not bad.size, f"{f.text()}: jump of {step[bad[0]]:.3g} at t = {t[bad[0]]!r} (side {side:+g})"


def elastic_with_amplitude(f):
    return f.name.startswith("elastic") and f.parameters().get("amplitude", 0.0) > 0


@pytest.mark.parametrize("name", timing_names())
@settings(max_examples=examples(6))
@given(data=st.data(), ts=st.lists(st.floats(0.0, 1.0), min_size=1, max_size=30))
def test_every_named_distance_function_is_continuous_and_runs_from_0_to_1(name, data, ts):
    """s(0) = 0, s(1) = 1, finite, and no jump between close t (seams included) for every named function and parameters."""
    f = timing_from_text(data.draw(named_timings(name)))
    assert f.value(0.0) == pytest.approx(0.0, abs=1e-12)
    assert f.value(1.0) == pytest.approx(1.0, abs=1e-12)
    where = np.concatenate([np.array(ts), breakpoints(f)])
    assert np.isfinite(f.value(np.linspace(0, 1, 2001))).all()
    if elastic_with_amplitude(f):
        # its one-sided limits at t = 0 / 1 are tested by the (xfail) property below
        where = where[(where > 1e-9) & (where < 1 - 1e-9)]
    assert_continuous(f, where)
    if not f.may_reverse:  # the ones that may not go back also stay within [0, 1]
        s = f.value(np.linspace(0, 1, 2001))
        assert s.min() >= -1e-12 and s.max() <= 1 + 1e-12


@pytest.mark.parametrize("name", ["elastic-in", "elastic-out", "elastic-in-out"])
@settings(max_examples=examples(10))
@given(amplitude=st.sampled_from([0.5, 1.0, 2.5]), period=st.floats(0.05, 1.0))
def test_elastic_easings_with_an_amplitude_jump_at_most_as_blender_does(name, amplitude, period):
    """With amplitude >= 1 Blender's elastic (BLI_easing_elastic_*, no fade-in) leaves its tail of
    amplitude * 2^-10 at the pinned ends; Pathglide matches Blender, so the step at an end is
    bounded by exactly that, and s(0) = 0, s(1) = 1 hold exactly."""
    f = timing_from_text(f"{name}:amplitude={amplitude:g},period={period:.6g}")
    assert f.value(np.array([0.0, 1.0])).tolist() == [0.0, 1.0]
    bound = max(amplitude, 1.0) * 2.0**-10 * (0.5 if name.endswith("in-out") else 1.0) * 1.001 + 1e-9
    inside = f.value(np.array([1e-12, 1.0 - 1e-12]))
    assert abs(inside[0]) <= bound and abs(inside[1] - 1.0) <= bound


@st.composite
def timing_keys(draw):
    """Keys (t, s[, v[, a]]) from (0, 0) to (1, 1), strictly increasing times, s anywhere in [-0.5, 1.5]."""
    n = draw(st.integers(2, 7))
    inner = sorted(draw(st.lists(st.floats(0.02, 0.98), min_size=n - 2, max_size=n - 2, unique=True)))
    t = [0.0, *inner, 1.0]
    assume(np.diff(t).min() > 1e-3)
    s = [0.0, *draw(st.lists(st.floats(-0.5, 1.5), min_size=n - 2, max_size=n - 2)), 1.0]
    columns = draw(st.sampled_from([2, 3, 4]))
    rows = []
    for ti, si in zip(t, s):
        row = [ti, si]
        if columns >= 3:
            row.append(draw(st.one_of(st.just(math.nan), st.floats(-3, 3))))
        if columns == 4:
            row.append(draw(st.one_of(st.just(math.nan), st.floats(-20, 20))))
        rows.append(tuple(row))
    return tuple(rows)


@settings(max_examples=examples(80))
@given(timing_keys(), st.lists(st.floats(0.0, 1.0), min_size=1, max_size=20))
def test_keyed_timing_is_continuous_runs_from_0_to_1_and_hits_its_keys(keys, ts):
    """KeyedTiming: s(0) = 0, s(1) = 1, s(t_i) = s_i from both sides, s'(t_i) = v_i where given, no jumps; cubic = scipy Hermite."""
    f = KeyedTiming(keys)
    table = np.full((len(keys), 4), np.nan)
    for i, k in enumerate(keys):
        table[i, : len(k)] = k
    t, s, v, a = table.T
    assert f.value(0.0) == pytest.approx(0.0, abs=1e-12) and f.value(1.0) == pytest.approx(1.0, abs=1e-12)
    for side in (-1e-13, 0.0, 1e-13):
        np.testing.assert_allclose(f.value(np.clip(t + side, 0, 1)), s, atol=1e-9)
    given_v = np.isfinite(v)
    np.testing.assert_allclose(f.derivative(t)[given_v], v[given_v], atol=1e-9)
    h = np.diff(t).min()
    slopes = np.abs(np.concatenate([np.nan_to_num(v), np.diff(s) / np.diff(t), np.nan_to_num(a) * h]))
    lipschitz = 10.0 * (slopes.max() + 1.0)  # a Hermite piece's slope is a few times its data's slopes
    assert_continuous(f, np.concatenate([t, ts]), h=1e-12, lipschitz=lipschitz)
    if not np.isfinite(a).any():
        x = np.linspace(0, 1, 301)
        if given_v.all():
            want = CubicHermiteSpline(t, s, v)(x)
        elif not given_v.any():
            want = PchipInterpolator(t, s)(x)
        else:
            return
        np.testing.assert_allclose(f.value(x), want, atol=1e-10)


@st.composite
def velocity_keys(draw, non_negative=False):
    n = draw(st.integers(2, 8))
    t = sorted(draw(st.lists(st.floats(0.0, 1.0), min_size=n, max_size=n, unique=True)))
    assume(np.diff(t).min() > 1e-3)
    low = 0.0 if non_negative else -2.0
    v = draw(st.lists(st.floats(low, 3.0), min_size=n, max_size=n))
    return tuple(zip(t, v))


def sketch_distance(keys, x):
    """Independent: quad of the held-and-linear velocity, normalised by its total."""
    t, v = np.array(keys).T

    def vel(y):
        return float(np.interp(y, t, v))

    brk = list(t)
    total = integrate.quad(vel, 0.0, 1.0, points=brk, limit=200, epsabs=1e-14)[0]
    if x is None:
        return None, total
    return np.array([integrate.quad(vel, 0.0, xi, points=[b for b in brk if b < xi] or None, limit=200, epsabs=1e-14)[0]
                     for xi in x]) / total, total


@settings(max_examples=examples(60))
@given(st.booleans().flatmap(lambda forward_only: velocity_keys(forward_only)), st.lists(st.floats(0.0, 1.0), min_size=1, max_size=10))
def test_velocity_sketch_is_continuous_runs_from_0_to_1_and_integrates_its_keys(keys, ts):
    """VelocitySketch: s(0) = 0, s(1) = 1, s(t) = integral of v / its total (quad), no jumps; monotone when v >= 0."""
    t, v = np.array(keys).T
    _, net = sketch_distance(keys, None)
    assume(net > 1e-3 * max(1.0, np.abs(v).max()))
    f = VelocitySketch(keys)
    assert f.value(0.0) == pytest.approx(0.0, abs=1e-14) and f.value(1.0) == pytest.approx(1.0, rel=1e-12)
    x = np.concatenate([np.array(ts), t])
    want, _ = sketch_distance(keys, x)
    np.testing.assert_allclose(f.value(x), want, atol=1e-9 * max(1.0, np.abs(want).max()))
    assert f.scale == pytest.approx(1.0 / net, rel=1e-9)
    assert_continuous(f, np.concatenate([x, [0.0, 1.0]]), lipschitz=10 * np.abs(v).max() / net + 1)
    if (v >= 0).all():
        assert not f.may_reverse
        assert np.all(np.diff(f.value(np.linspace(0, 1, 2001))) >= -1e-15)


@pytest.mark.parametrize("name", NON_REVERSING)
@settings(max_examples=examples(4))
@given(data=st.data(), ts=st.lists(st.floats(0.0, 1.0), min_size=2, max_size=50))
def test_timings_that_may_not_reverse_are_monotone(name, data, ts):
    """For every function with may_reverse False (any parameters): t <= t' implies s(t) <= s(t'), and s' >= 0."""
    text = data.draw(named_timings(name))
    f = timing_from_text(text)
    assert not f.may_reverse
    x = np.sort(np.concatenate([np.array(ts), np.linspace(0.0, 1.0, 4001), breakpoints(f)]))
    s = f.value(x)
    assert np.all(np.diff(s) >= -1e-15), f"{text} goes back at t = {x[np.argmin(np.diff(s))]}"
    assert np.all(f.derivative(x[(x > 0) & (x < 1)]) >= -1e-12)
