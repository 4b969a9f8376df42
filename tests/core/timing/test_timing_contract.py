"""The argument contract of every public function of ``pathglide.core.timing`` (issue #19).

Every named timing with random parameters (valid, out of their domain, NaN, infinite,
huge, strings, booleans, ``None``), text with random parameters and garbage, keys and
velocity sketches with random rows (and wrong ones), and times of any shape and dtype.

* Valid: finite values of ``t``'s shape; ``s(0) = 0`` and ``s(1) = 1``; the lecture's
  closed forms; the derivative agrees with a central difference; keys are interpolated
  (the curve passes through them); ``pchip_slopes`` equals scipy's PCHIP; the text
  form gives the function back.
* Invalid: a ``PathglideError`` naming the argument.
"""

from __future__ import annotations

import math

import numpy as np
from contract import (
    BAD_SCALARS,
    accepted,
    as_float,
    contract_settings,
    dress,
    judged,
    outcome,
    refused,
    seeds,
    spoil,
)
from hypothesis import given
from hypothesis import strategies as st
from scipy.interpolate import PchipInterpolator

from pathglide.core.timing import (
    Constant,
    CubicEase,
    DistanceFunction,
    Easing,
    KeyedTiming,
    Parabolic,
    SineCruise,
    SineEase,
    VelocitySketch,
    as_time,
    easing_names,
    make_timing,
    pchip_slopes,
    timing_from_text,
    timing_names,
)

NAMES = timing_names()
CLOSED_FORMS = {
    "constant": lambda t: t,
    "sine": lambda t: (1 - np.cos(np.pi * t)) / 2,
    "cubic": lambda t: 3 * t**2 - 2 * t**3,
    "quad-in": lambda t: t**2,
    "cubic-out": lambda t: 1 - (1 - t) ** 3,
    "sine-in": lambda t: 1 - np.cos(np.pi * t / 2),
}


def times(draw):
    """``(t given, t as float64)``: random shape, dtype, some outside [0, 1] or infinite."""
    rng = np.random.default_rng(draw(seeds))
    shape = tuple(draw(st.lists(st.integers(0, 4), max_size=2)))
    t = rng.uniform(-0.3, 1.3, size=shape)
    if t.size and draw(st.booleans()):
        t.flat[0] = draw(st.sampled_from([np.inf, -np.inf, 0.0, 1.0, 1e300, 0.5]))
    given_t = dress(draw, t, allow_int=False) if draw(st.booleans()) else t
    return given_t, as_float(given_t).reshape(shape)


def check_function(draw, f):
    """``f`` evaluated anywhere is finite, of the right shape, and consistent."""
    assert isinstance(f, DistanceFunction)
    given_t, t = times(draw)
    s = accepted(*outcome(f.value, given_t))
    v, error = outcome(f.derivative, given_t)
    if f.name.startswith("circ-"):  # documented: its speed is +inf where the curve is vertical
        v = np.where(np.isposinf(v), 0.0, v)
    v = accepted(v, error)
    assert s.shape == t.shape and v.shape == t.shape
    ends = accepted(*outcome(f.value, [0.0, 1.0]))
    np.testing.assert_allclose(ends, [0.0, 1.0], atol=1e-12)
    if f.name in CLOSED_FORMS:
        np.testing.assert_allclose(s, CLOSED_FORMS[f.name](np.clip(t, 0, 1)), atol=1e-14)
    # the derivative is the slope of the value, away from the ends and joints
    x = np.linspace(0.05, 0.95, 7) + 1e-3
    h = 1e-6
    slope = (f.value(x + h) - f.value(x - h)) / (2 * h)
    scale = max(1.0, float(np.abs(f.derivative(x)).max()))
    close = np.abs(slope - f.derivative(x)) <= 1e-4 * scale
    assert close.mean() >= 0.7, (f.text(), slope, f.derivative(x))  # a joint may fall between x +- h
    if f.name not in ("keys", "velocity"):  # their text describes them (keys come as rows)
        back = accepted(*outcome(timing_from_text, f.text()))
        np.testing.assert_allclose(back.value(x), f.value(x), rtol=0, atol=1e-5)  # :g keeps 6 digits
    for part in (f.parameters(), f.may_reverse):
        judged(part, None)
    refused(outcome(f.value, [0.5, math.nan])[1], "t")
    bad, _ = spoil(draw, np.array([0.2, 0.4]), ("string", "bool", "complex", "none", "ragged", "object-text"))
    refused(outcome(f.derivative, bad)[1], "t")


def parameter_values():
    return st.one_of(st.floats(-0.5, 1.5), st.sampled_from((0.0, 1.0, 0.5, 1e-12, 1e300, -1e300, 3, 10**400) +
                                                         BAD_SCALARS))


@contract_settings(600)
@given(data=st.data(), name=st.sampled_from(NAMES), spoiled=st.booleans())
def test_named_timings(data, name, spoiled):
    draw = data.draw
    params = make_timing(name).parameters()
    chosen = {}
    for key in params:
        if draw(st.booleans()):
            chosen[key] = draw(parameter_values()) if spoiled else draw(st.floats(0.05, 0.95))
    if name == "sine-cruise" and not spoiled and chosen:
        k1, k2 = sorted([chosen.get("k1", 0.2), chosen.get("k2", 0.8)])
        chosen.update(k1=k1, k2=max(k2, k1 + 0.01)) if "k1" in chosen or "k2" in chosen else None
        chosen = {k: chosen[k] for k in chosen if k in params}
    if name == "parabolic" and not spoiled and chosen:
        t1, t2 = sorted([chosen.get("t1", 0.25), chosen.get("t2", 0.75)])
        chosen = {"t1": t1, "t2": max(t2, t1 + 0.01)}
    f, error = outcome(make_timing, name, **chosen)
    bad = [k for k, v in chosen.items() if isinstance(v, (str, bool, type(None), list, complex, np.ndarray))
           or (isinstance(v, float) and not math.isfinite(v))]
    if bad:
        refused(error, set(chosen))
        return
    if error is not None:  # out of the function's domain: said by name
        assert not spoiled or chosen, str(error)
        refused(error, set(chosen) | {"k1", "k2", "t1", "t2"})
        return
    check_function(draw, f)


@contract_settings(300)
@given(data=st.data(), name=st.sampled_from(NAMES + ["", "Sine", "keys", "nope"]),
       tail=st.sampled_from(["", ":", ":k1=0.3", ":k1=0.3,k2=0.6", ":t1=0.1,t2=0.9", ":overshoot=2", ":k1=nan",
                             ":k1=inf", ":k1=x", ":k1", ":=1", ":k1=0.3,k1=0.4", ":amplitude=1,period=0.3",
                             ":foo=1", ",", ":k1=1e400"]),
       junk=st.one_of(st.none(), st.text(max_size=12), st.integers(), st.floats(), st.lists(st.integers(), max_size=2)))
def test_timing_from_text(data, name, tail, junk):
    draw = data.draw
    text = name + tail if junk is None or draw(st.booleans()) else junk
    f, error = outcome(timing_from_text, text)
    if not isinstance(text, str):
        refused(error, {"timing", "text"})
        return
    if error is not None:
        assert error.parameter is None or f"`{error.parameter}`" in str(error) or error.parameter in str(error), str(error)
        return
    check_function(draw, f)


@contract_settings(200)
@given(data=st.data(), which=st.sampled_from(["sine-cruise", "parabolic", "easing"]), spoiled=st.booleans())
def test_timing_classes(data, which, spoiled):
    draw = data.draw
    if which == "easing":
        kind = draw(st.sampled_from(sorted({n.rsplit("-", 1)[0].replace("-in", "") for n in easing_names()})
                                    + ["nope", None, 3]))
        mode = draw(st.sampled_from(["in", "out", "in-out", "out-in", "", None]))
        extra = {k: draw(parameter_values() if spoiled else st.floats(0.0, 3.0))
                 for k in ("overshoot", "amplitude", "period") if draw(st.booleans())}
        f, error = outcome(Easing, kind, mode, **extra)
        judged(f, error)
        if error is None:
            check_function(draw, f)
        return
    cls, keys = (SineCruise, ("k1", "k2")) if which == "sine-cruise" else (Parabolic, ("t1", "t2"))
    values = sorted(draw(st.lists(st.floats(0.01, 0.99), min_size=2, max_size=2, unique=True)))
    args = dict(zip(keys, values))
    if spoiled:
        key = draw(st.sampled_from(keys))
        args[key] = draw(st.sampled_from(BAD_SCALARS + (0.0, 1.0, -0.5, 2.0)))
        refused(outcome(cls, **args)[1], set(keys))
        return
    check_function(draw, accepted(*outcome(cls, **args)))
    for simple in (Constant(), SineEase(), CubicEase()):
        check_function(draw, simple)


@st.composite
def key_rows(draw, width):
    rng = np.random.default_rng(draw(seeds))
    n = draw(st.integers(2, 6))
    t = np.sort(rng.choice(np.linspace(0.0, 1.0, 41), size=n, replace=False))
    s = np.cumsum(rng.uniform(0.0, 1.0, n))
    s = (s - s[0]) / (s[-1] - s[0]) if s[-1] > s[0] else np.linspace(0, 1, n)
    cols = [t, s] if width >= 2 else [t]
    if width >= 3:
        cols.append(rng.uniform(0.0, 2.0, n))
    if width >= 4:
        cols.append(rng.uniform(-2.0, 2.0, n))
    return np.stack(cols, axis=1)


def spoil_rows(draw, rows):
    how = draw(st.sampled_from(["nan-t", "inf", "string", "bool", "complex", "none", "ragged", "shape", "one",
                                "order", "repeat", "huge", "flat"]))
    r = rows.copy()
    if how == "nan-t":
        r[0, 0] = np.nan
        return r
    if how == "inf":
        r[-1, 1] = np.inf
        return r
    if how == "huge":
        r[0, 1] = 1e300
        return r
    if how == "one":
        return r[:1]
    if how == "order":
        return r[::-1]
    if how == "repeat":
        r[1, 0] = r[0, 0]
        return r
    if how == "flat":
        return r.ravel()
    return spoil(draw, r, (how,))[0]


@contract_settings(300)
@given(data=st.data(), width=st.sampled_from([2, 3, 4]), spoiled=st.booleans())
def test_keyed_timing(data, width, spoiled):
    draw = data.draw
    rows = draw(key_rows(width))
    if spoiled:
        bad = spoil_rows(draw, rows)
        f, error = outcome(KeyedTiming, bad.tolist() if isinstance(bad, np.ndarray) and bad.dtype.kind == "f" else bad)
        if error is None:  # a spoiling that left valid keys (NaN in v or a: estimated)
            check_function(draw, f)
            return
        refused(error, {"timing_keys", "keys"})
        return
    given_rows = dress(draw, rows) if draw(st.booleans()) else tuple(map(tuple, rows.tolist()))
    f = accepted(*outcome(KeyedTiming, given_rows))
    rows = as_float(given_rows)
    np.testing.assert_allclose(f.value(rows[:, 0]), rows[:, 1], atol=1e-12)
    if width >= 3:
        np.testing.assert_allclose(f.derivative(rows[:, 0]), rows[:, 2], atol=1e-9)
    judged(f.degree, None)
    given_t, t = times(draw)
    s = accepted(*outcome(f.value, given_t))
    assert s.shape == t.shape
    # from_samples and pchip_slopes: scipy's PCHIP through the same samples
    g = accepted(*outcome(KeyedTiming.from_samples, rows[:, 0], rows[:, 1]))
    accepted(*outcome(g.value, given_t))
    slopes = accepted(*outcome(pchip_slopes, rows[:, 0], rows[:, 1]))
    np.testing.assert_allclose(slopes, PchipInterpolator(rows[:, 0], rows[:, 1])(rows[:, 0], 1), rtol=1e-12, atol=1e-12)
    bad_t, _ = spoil(draw, rows[:, 0], ("nan", "inf", "string", "bool", "complex", "none", "ragged", "empty"))
    refused(outcome(pchip_slopes, bad_t, rows[:, 1])[1], {"t", "s"})
    refused(outcome(KeyedTiming.from_samples, bad_t, rows[:, 1])[1], {"t", "s", "timing_keys"})


@contract_settings(200)
@given(data=st.data(), spoiled=st.booleans())
def test_velocity_sketch(data, spoiled):
    draw = data.draw
    rng = np.random.default_rng(draw(seeds))
    n = draw(st.integers(2, 6))
    t = np.sort(rng.choice(np.linspace(0.0, 1.0, 21), size=n, replace=False))
    v = rng.uniform(0.1, 3.0, n) * draw(st.sampled_from([1.0, 1e-6, 1e6]))
    rows = np.stack([t, v], axis=1)
    if spoiled:
        how = draw(st.sampled_from(["zero", "outside", "wide"]))
        if how == "zero":
            rows[:, 1] = draw(st.sampled_from([0.0, 1e-320, -1.0]))
            bad = rows
        elif how == "outside":
            rows[-1, 0] = 1.5
            bad = rows
        elif how == "wide":
            bad = np.concatenate([rows, rows[:, :1]], axis=1)
        refused(outcome(VelocitySketch, bad)[1], {"velocity_keys", "keys"})
        rows = spoil_rows(draw, np.stack([t, v], axis=1))
        f, error = outcome(VelocitySketch, rows)
        if error is None:  # a huge velocity is only a unit: the sketch is scaled
            check_function(draw, f)
            assert math.isfinite(f.scale) and f.scale > 0
            return
        refused(error, {"velocity_keys", "keys"})
        return
    f = accepted(*outcome(VelocitySketch, dress(draw, rows) if draw(st.booleans()) else tuple(map(tuple, rows))))
    check_function(draw, f)
    # the reference: the integral of the linear, held-at-the-ends velocity, normalised
    x = np.linspace(0, 1, 2001)
    vel = np.interp(x, t, v)
    area = np.concatenate([[0.0], np.cumsum((vel[1:] + vel[:-1]) / 2 * np.diff(x))])
    np.testing.assert_allclose(f.value(x), area / area[-1], atol=1e-12)


@contract_settings(100)
@given(data=st.data())
def test_as_time(data):
    draw = data.draw
    given_t, t = times(draw)
    got = accepted(*outcome(as_time, given_t))
    np.testing.assert_array_equal(got, np.clip(t, 0, 1))
    bad, how = spoil(draw, np.array([0.1, 0.7]), ("nan", "string", "bool", "complex", "none", "ragged", "object-text"))
    refused(outcome(as_time, bad)[1], "t")
    assert all(isinstance(n, str) for n in easing_names() + timing_names())
    refused(outcome(make_timing, draw(st.sampled_from(["", "nope", "Sine"])))[1], {"timing", "name"})
    refused(outcome(make_timing, draw(st.sampled_from([None, 3, ["sine"]])))[1], {"timing", "name"})
