"""Sampled motion: on the curve, at the requested distance, facing the right way."""

from __future__ import annotations

import numpy as np
import pytest

from pathglide.core.arclength import ArcLength
from pathglide.core.errors import InvalidParameterError
from pathglide.core.motion.sampling import MotionSpec, sample
from pathglide.core.paths.bezier import BezierPath
from pathglide.core.timing import Constant, SineEase

import reference as ref


def s_curve() -> BezierPath:
    return BezierPath.from_spline(ref.S_CURVE_POINTS, ref.S_CURVE_LEFT, ref.S_CURVE_RIGHT)


def test_constant_timing_gives_equal_arc_length_steps():
    segs = ref.s_curve_segments()
    motion = sample(BezierPath(segs), MotionSpec(1, 41, timing=Constant()))
    # Independent: the distance along the reference curve to each sampled point.
    u_ref = [ref.closest(segs, p)[0] for p in motion.positions[::8]]
    s_ref = np.array([ref.length(segs, 0.0, u) for u in u_ref])
    want = np.linspace(0, ref.S_CURVE_LENGTH, 41)[::8]
    np.testing.assert_allclose(s_ref, want, atol=1e-6 * ref.S_CURVE_LENGTH)
    assert motion.max_speed_deviation < 1e-6
    assert motion.path_length == pytest.approx(ref.S_CURVE_LENGTH, rel=1e-12)


def test_positions_lie_on_the_curve():
    segs = ref.s_curve_segments()
    motion = sample(BezierPath(segs), MotionSpec(1, 30, timing=SineEase()))
    for p in motion.positions[::3]:
        assert ref.closest(segs, p)[1] < 1e-9 * ref.S_CURVE_LENGTH


def test_sine_timing_distances():
    path = s_curve()
    motion = sample(path, MotionSpec(10, 20, timing=SineEase()))
    t = np.linspace(0, 1, 11)
    np.testing.assert_allclose(motion.distances, (np.sin(np.pi * t - np.pi / 2) + 1) / 2 * motion.path_length)
    np.testing.assert_array_equal(motion.frames, np.arange(10, 21))
    np.testing.assert_allclose(motion.times, t)


def test_tangent_orientation_points_the_forward_axis_along_the_path():
    path = s_curve()
    motion = sample(path, MotionSpec(1, 25, forward_axis="+Y", up_axis="+Z"))
    tangent = path.evaluate(motion.parameters, 1)
    tangent /= np.linalg.norm(tangent, axis=1, keepdims=True)
    np.testing.assert_allclose(motion.rotations[:, :, 1], tangent, atol=1e-12)
    assert np.all(motion.rotations[:, 2, 2] > 0)  # local +Z leans towards world up
    np.testing.assert_allclose(np.linalg.det(motion.rotations), 1.0, atol=1e-12)
    q = motion.quaternions
    np.testing.assert_allclose(np.linalg.norm(q, axis=1), 1.0, atol=1e-12)
    assert np.all(np.einsum("ij,ij->i", q[1:], q[:-1]) >= 0)


def test_zero_speed_at_the_start_still_has_a_direction():
    # The first handle sits on its knot: P'(0) = 0, the direction is that of P''(0).
    ctrl = np.array([[[0, 0, 0], [0, 0, 0], [1, 1, 0], [2, 0, 0]]], float)
    motion = sample(BezierPath(ctrl), MotionSpec(1, 5, timing=Constant(), turn_warning=0))  # a fast 5-frame turn
    d = np.array([1.0, 1.0, 0.0]) / np.sqrt(2)
    np.testing.assert_allclose(motion.rotations[0][:, 1], d, atol=1e-12)
    assert not motion.messages


def test_look_at_a_point_and_a_moving_target():
    path = s_curve()
    spec = MotionSpec(1, 20, orientation="look-at", forward_axis="-Z", up_axis="+Y")
    target = np.array([10.0, 0.0, 5.0])
    motion = sample(path, spec, look_at=target)
    view = -motion.rotations[:, :, 2]
    want = target - motion.positions
    want /= np.linalg.norm(want, axis=1, keepdims=True)
    np.testing.assert_allclose(view, want, atol=1e-12)
    moving = np.linspace([0, 0, 10], [0, 20, 10], 20)
    motion = sample(path, spec, look_at=moving)
    want = moving - motion.positions
    np.testing.assert_allclose(-motion.rotations[:, :, 2], want / np.linalg.norm(want, axis=1, keepdims=True), atol=1e-12)


def test_target_on_the_object_is_held_and_reported():
    path = s_curve()
    spec = MotionSpec(1, 11, timing=Constant(), orientation="look-at")
    target = path.evaluate(0.0)  # the object starts on the target
    motion = sample(path, spec, look_at=target)
    assert np.all(np.isfinite(motion.rotations))
    np.testing.assert_allclose(motion.rotations[0], motion.rotations[1])
    assert any("frames 1" in m.text and m.level == "WARNING" for m in motion.messages)


def test_shared_table_must_belong_to_the_path():
    with pytest.raises(InvalidParameterError, match="different path"):
        sample(s_curve(), MotionSpec(1, 5), arclength=ArcLength(s_curve()))


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(frame_start=10, frame_end=10), r"end frame \(10\) must be after the start frame \(10\)"),
        (dict(frame_start=10, frame_end=3), "must be after"),
        (dict(frame_start=1.5, frame_end=3), "whole frame number"),
        (dict(frame_start=1, frame_end=3, orientation="spin"), "Unknown orientation 'spin'"),
        (dict(frame_start=1, frame_end=3, forward_axis="+Z", up_axis="-Z"), "must differ"),
        (dict(frame_start=1, frame_end=3, world_up=(0, 0, 0)), "non-zero"),
        (dict(frame_start=1, frame_end=3, timing="sine"), "DistanceFunction"),
    ],
)
def test_bad_specs(kwargs, match):
    with pytest.raises(InvalidParameterError, match=match):
        MotionSpec(**kwargs)


def test_look_at_needs_a_valid_target():
    spec = MotionSpec(1, 5, orientation="look-at")
    with pytest.raises(InvalidParameterError, match="needs a target"):
        sample(s_curve(), spec)
    with pytest.raises(InvalidParameterError, match="finite point"):
        sample(s_curve(), spec, look_at=[np.nan, 0, 0])
    with pytest.raises(InvalidParameterError, match="shape"):
        sample(s_curve(), spec, look_at=np.zeros((3, 3)))


def test_a_timing_that_goes_backwards_by_accident_is_refused():
    from pathglide.core.timing import KeyedTiming

    # Monotone keys, but the given velocities make the curve dip between them.
    dip = KeyedTiming(((0.0, 0.0, 0.0), (0.5, 0.5, -8.0), (1.0, 1.0, 0.0)))
    assert not dip.may_reverse
    with pytest.raises(InvalidParameterError, match=r"goes backwards at t = 0\.\d+ \(frame \d+\)"):
        sample(s_curve(), MotionSpec(1, 41, timing=dip))
    # Keys that go back on purpose are allowed.
    back = KeyedTiming(((0.0, 0.0), (0.4, 0.6), (0.6, 0.3), (1.0, 1.0)))
    motion = sample(s_curve(), MotionSpec(1, 41, timing=back))
    assert np.diff(motion.distances).min() < 0


def test_overshooting_easings_wait_at_the_end_and_sketches_report_their_scale():
    from pathglide.core.timing import VelocitySketch, make_timing

    motion = sample(s_curve(), MotionSpec(1, 30, timing=make_timing("back-out")))
    assert motion.distances.max() == pytest.approx(motion.path_length)
    assert any("goes past the ends of the path" in m.text for m in motion.messages)
    sketch = VelocitySketch(((0.0, 1.0), (1.0, 3.0)))
    motion = sample(s_curve(), MotionSpec(1, 30, timing=sketch))
    assert any("scaled by 0.5 so that it covers exactly the whole path" in m.text for m in motion.messages)
