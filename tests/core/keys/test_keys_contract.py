"""The "no raw exception, no silent NaN" contract of ``pathglide.core.keys`` (issue #19):
any argument spoiled any way gives a finite result of the right shape or a
PathglideError naming it (``tests/support/contract.py``)."""

from __future__ import annotations

import math

import numpy as np
from contract import BAD_SCALARS, accepted, contract_settings, dress, judged, outcome, refused, seeds, spoil
from hypothesis import given
from hypothesis import strategies as st

from pathglide.core.keys import (
    KEY_FAMILIES,
    KEY_FAMILY_NAMES,
    KEY_PARAMS,
    BezierKeys,
    KeyFamily,
    PoseCurve,
    bezier_keys,
    evaluate,
    retime_poses,
)

ARRAY_SPOILS = ("nan", "inf", "string", "bool", "complex", "none", "ragged", "shape", "object-text", "huge")


def keys_for(draw, n=None):
    rng = np.random.default_rng(draw(seeds))
    n = n if n is not None else draw(st.integers(2, 8))
    c = draw(st.integers(1, 3))
    frames = draw(st.sampled_from([0.0, 1e5, -20.0])) + np.cumsum(rng.uniform(0.5, 5.0, n))
    values = rng.normal(size=(n, c)) * draw(st.sampled_from([1.0, 1e-6, 1e6])) + draw(st.sampled_from([0.0, 1e7]))
    return frames, values


def params_for(draw, family, n, c):
    params = {}
    if family == "hermite":
        params["slopes"] = np.zeros((n, c))
    if family == "kochanek-bartels" and draw(st.booleans()):
        params["tension"] = np.linspace(-1, 1, n)
    return params


@contract_settings(200)
@given(data=st.data(), family=st.sampled_from(KEY_FAMILY_NAMES),
       spoiled=st.sampled_from([None, None, "frames", "values", "ends", "tolerance", "key_params", "family"]))
def test_bezier_keys_contract(data, family, spoiled):
    draw = data.draw
    frames, values = keys_for(draw)
    n, c = values.shape
    params = params_for(draw, family, n, c)
    ends = "natural"
    args = dict(frames=dress(draw, frames), values=dress(draw, values), family=family, ends=ends, tolerance=1e-3,
                key_params=params)
    if spoiled is None:
        keys = accepted(*outcome(bezier_keys, **args))
        assert keys.co.shape[1:] == (c, 2) and keys.handle_left.shape == keys.co.shape
        at = np.linspace(frames[0] - 1, frames[-1] + 1, 17)
        out = accepted(*outcome(evaluate, keys, at, draw(st.sampled_from(["constant", "linear"]))))
        assert out.shape == (17, c)
        accepted(keys.slopes(), None)
        accepted(keys.aligned, None)
        accepted(keys.frames, None)
        return
    if spoiled in ("frames", "values"):
        bad, how = spoil(draw, args[spoiled] if isinstance(args[spoiled], np.ndarray) else np.asarray(args[spoiled]),
                         ARRAY_SPOILS)
        if how == "huge" and spoiled == "values" and family in ("bspline", "linear"):
            return judged(*outcome(bezier_keys, **{**args, spoiled: bad}))
        refused(outcome(bezier_keys, **{**args, spoiled: bad})[1], {spoiled, "frames", "values"})
        if spoiled == "frames" and n > 2:
            same = np.asarray(frames).copy()
            same[1] = same[0]
            refused(outcome(bezier_keys, **{**args, "frames": same})[1], "frames")
    elif spoiled == "ends":
        refused(outcome(bezier_keys, **{**args, "ends": draw(st.sampled_from(["", "Natural", None, 3, ["natural"]]))})[1],
                "ends")
    elif spoiled == "tolerance":
        bad = draw(st.sampled_from(BAD_SCALARS + (0.0, -1.0)))
        refused(outcome(bezier_keys, **{**args, "tolerance": bad})[1], "tolerance")
    elif spoiled == "key_params":
        names = KEY_PARAMS[family]
        name = draw(st.sampled_from(names)) if names and draw(st.booleans()) else "nope"
        value = draw(st.sampled_from([math.nan, "x", np.zeros(n + 1), np.full(n, 2.0), None, np.zeros((n, c + 1))]))
        if name in ("start_slope", "end_slope"):
            name = "nope"
        bad_params = {**params, name: value}
        result, error = outcome(bezier_keys, **{**args, "key_params": bad_params})
        if name in ("slopes", "slopes_in", "slopes_out") and isinstance(value, np.ndarray) and value.shape == (n,):
            judged(result, error)  # 2.0 is a fine slope
        else:
            refused(error, {name, "key_params"})
        refused(outcome(bezier_keys, **{**args, "key_params": ["tension"]})[1], "key_params")
    else:
        refused(outcome(bezier_keys, **{**args, "family": draw(st.sampled_from(["cubic", "", None, 3]))})[1], "family")


@contract_settings(120)
@given(data=st.data())
def test_evaluate_contract(data):
    draw = data.draw
    frames, values = keys_for(draw)
    keys = bezier_keys(frames, values, "catmull-rom")
    bad, _ = spoil(draw, np.linspace(frames[0], frames[-1], 5), ("nan", "string", "bool", "complex", "none", "ragged"))
    refused(outcome(evaluate, keys, bad)[1], "frames")
    refused(outcome(evaluate, "keys", [1.0])[1], "keys")
    refused(outcome(evaluate, keys, [1.0], "cubic")[1], "extrapolation")
    held = accepted(*outcome(evaluate, keys, [-math.inf, math.inf]))
    np.testing.assert_array_equal(held, values[[0, -1]])
    empty = BezierKeys(np.zeros((0, 1, 2)), np.zeros((0, 1, 2)), np.zeros((0, 1, 2)), True, 0.0, [],
                       np.zeros(0, dtype=bool))
    refused(outcome(evaluate, empty, [1.0])[1], "keys")


@contract_settings(120)
@given(data=st.data(), family=st.sampled_from(KEY_FAMILY_NAMES),
       spoiled=st.sampled_from([None, None, "timing", "start_frame", "end_frame", "sample_frames", "values"]))
def test_retime_poses_contract(data, family, spoiled):
    draw = data.draw
    frames, values = keys_for(draw, draw(st.integers(1, 6)))
    n, c = values.shape
    params = params_for(draw, family, n, c)
    args = dict(frames=frames, values=values, family=family, timing=draw(st.sampled_from(["sine", "constant", "back-in"])),
                start_frame=1.0, end_frame=25.0, sample_frames=np.arange(-2.0, 30.0), key_params=params)
    if spoiled is None:
        out = accepted(*outcome(retime_poses, **args))
        assert out.shape == (32, c)
        curve = accepted(*outcome(PoseCurve, frames, values, family, key_params=params))
        s = np.linspace(0, curve.length, 5)
        x = accepted(*outcome(curve.u_of_s, s))
        accepted(*outcome(curve.s_of_u, x))
        accepted(*outcome(curve.evaluate, x))
        accepted(*outcome(curve.at_fraction, [0.0, 0.5, 2.0]))
        refused(outcome(curve.u_of_s, [math.nan])[1], "s")
        return
    if spoiled == "timing":
        refused(outcome(retime_poses, **{**args, "timing": draw(st.sampled_from(["warp", None, 3, "sine:k1=0.2"]))})[1],
                {"timing", "k1"})
    elif spoiled in ("start_frame", "end_frame"):
        bad = draw(st.sampled_from(BAD_SCALARS + ((1.0,) if spoiled == "end_frame" else (30.0,))))
        refused(outcome(retime_poses, **{**args, spoiled: bad})[1], {spoiled, "end_frame"})
    elif spoiled == "sample_frames":
        bad, _ = spoil(draw, args["sample_frames"], ("nan", "string", "bool", "complex", "none", "ragged"))
        refused(outcome(retime_poses, **{**args, "sample_frames": bad})[1], "sample_frames")
    else:
        bad, _ = spoil(draw, values, ("nan", "inf", "string", "bool", "complex", "none", "ragged", "huge"))
        refused(outcome(retime_poses, **{**args, "values": bad})[1], "values")


def test_key_family_contract():
    for name in KEY_FAMILY_NAMES:
        family = accepted(*outcome(KEY_FAMILIES.build, name))
        assert accepted(*outcome(family.to_text)) == name
        assert accepted(*outcome(family.value, "tension")) == 0.0
    for bad in ("", None, 3, "Catmull-Rom"):
        refused(outcome(KeyFamily, bad)[1], "family")
    for bad in (math.nan, "1", None, 2.0, [0.5], True):
        refused(outcome(KeyFamily, "kochanek-bartels", (("tension", bad),))[1], "tension")
