"""Bake options: validation with messages that name the parameter."""

from __future__ import annotations

import pytest

from pathglide.core.errors import InvalidParameterError, SpecError
from pathglide.core.orientation import Orientation
from pathglide.core.requests.options import BakeOptions, check_partial, read_options
from pathglide.core.timing import Constant, SineEase


def test_defaults():
    o = BakeOptions(path="Path")
    assert o.timing_function() == SineEase()
    assert o.resolved_orientation == Orientation("tangent")
    assert o.axes_for(False) == ("+Y", "+Z")
    assert o.axes_for(True) == ("-Z", "+Y")


def test_look_at_implies_the_look_at_orientation():
    assert BakeOptions(look_at="Target").orientation_method == "look-at"
    assert BakeOptions(look_at=(1.0, 2.0, 3.0)).orientation_method == "look-at"


def test_auto_axis_avoids_an_explicit_partner():
    assert BakeOptions(forward_axis="+Z").axes_for(False) == ("+Z", "+Y")
    assert BakeOptions(up_axis="+Y").axes_for(False) == ("-Z", "+Y")
    assert BakeOptions(up_axis="-Z").axes_for(True) == ("+Y", "-Z")


def test_motion_spec_for_an_object():
    spec = BakeOptions(timing=Constant(), look_at="T").motion_spec(1, 50, is_camera_like=True)
    assert (spec.frame_start, spec.frame_end, spec.orientation.method) == (1, 50, "look-at")
    assert (spec.forward_axis, spec.up_axis) == ("-Z", "+Y")


@pytest.mark.parametrize(
    "kwargs, parameter, match",
    [
        (dict(frames=(10, 5)), "frames", r"end frame \(5\) must be after the start frame \(10\)"),
        (dict(frames=(1, 1)), "frames", "must be after"),
        (dict(frames=(1.0, 5)), "frames", "two whole frame numbers"),
        (dict(timing="warp"), "timing", "Unknown timing 'warp'"),
        (dict(orientation="spin"), "orientation", "Unknown orientation 'spin'"),
        (dict(orientation="look-at"), "look_at", "needs a target"),
        (dict(orientation="tangent", look_at="T"), "look_at", "only used by the 'look-at'"),
        (dict(look_at=(1.0, 2.0)), "look_at", "an object name or a point"),
        (dict(look_at=(1.0, float("nan"), 2.0)), "look_at", "an object name or a point"),
        (dict(forward_axis="+W"), "forward_axis", "`forward_axis` must be one of"),
        (dict(forward_axis="+Y", up_axis="-Y"), "up_axis", "must be different axes"),
        (dict(rotation="matrix"), "rotation", "`rotation` must be one of quaternion, euler"),
        (dict(interpolation="cubic"), "interpolation", "`interpolation` must be one of"),
        (dict(spline=-1), "spline", "spline index"),
        (dict(path=""), "path", "object name"),
        (dict(replace="yes"), "replace", "true or false"),
    ],
)
def test_invalid_options_name_the_parameter(kwargs, parameter, match):
    # As the Python API and TOML state them: text is read at this edge.
    with pytest.raises(InvalidParameterError, match=match) as info:
        read_options(kwargs, "test", error=InvalidParameterError)
    assert info.value.parameter == parameter


def test_typed_values_inside_refuse_text():
    with pytest.raises(InvalidParameterError, match="`timing` must be a DistanceFunction") as info:
        BakeOptions(timing="sine")  # type: ignore[arg-type]
    assert info.value.parameter == "timing"
    assert read_options({"timing": "sine-cruise:k1=0.3"}, "x").timing.k1 == 0.3


def test_from_mapping_converts_lists_and_rejects_unknown_keys():
    o = BakeOptions.from_mapping({"path": "P", "frames": [1, 9], "look_at": [1, 2, 3]}, "shot.toml")
    assert o.frames == (1, 9) and o.look_at == (1.0, 2.0, 3.0)
    with pytest.raises(SpecError, match="shot.toml: unknown key 'timming' \\(did you mean 'timing'\\?\\)"):
        BakeOptions.from_mapping({"timming": "sine"}, "shot.toml")
    with pytest.raises(SpecError, match="shot.toml: The end frame"):
        BakeOptions.from_mapping({"frames": [5, 1]}, "shot.toml")


def test_partial_tables_may_name_look_at_without_a_target():
    assert check_partial({"orientation": "look-at", "timing": "constant"}, "preset x")["timing"] == Constant()
    with pytest.raises(SpecError, match="preset x: Unknown timing"):
        check_partial({"timing": "nope"}, "preset x")


def test_to_mapping_round_trip():
    o = BakeOptions(path="P", frames=(2, 8), look_at=(0.0, 1.0, 2.0), replace=True)
    assert BakeOptions.from_mapping(o.to_mapping(), "x") == o
