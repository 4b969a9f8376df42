"""A timing through a fraction of the path per frame (an adopted Follow Path), in closed forms.

The references are written out here: Follow Path's fraction ``(eval_time - offset) /
path_duration`` (held to [0, 1] on an open path with Clamp), and positions on a straight
line and round a square, whose arc lengths are their coordinates.
"""

from __future__ import annotations

import numpy as np
import pytest

from pathglide.core.errors import InvalidParameterError
from pathglide.core.motion.sampling import MotionSpec, sample
from pathglide.core.paths.bezier import BezierPath
from pathglide.core.timing.fractions import follow_path_fractions, timing_through_fractions


def test_follow_paths_fraction_is_eval_time_less_the_offset_over_the_duration():
    eval_time = np.array([-20.0, 0.0, 35.0, 80.0, 130.0])
    np.testing.assert_allclose(
        follow_path_fractions(eval_time, 10.0, 80.0, clamp=False, cyclic=False), [-0.375, -0.125, 0.3125, 0.875, 1.5]
    )
    # Clamp holds an open path's fraction to its ends; a cyclic one is never clamped.
    np.testing.assert_allclose(
        follow_path_fractions(eval_time, 10.0, 80.0, clamp=True, cyclic=False), [0.0, 0.0, 0.3125, 0.875, 1.0]
    )
    np.testing.assert_allclose(
        follow_path_fractions(eval_time, 10.0, 80.0, clamp=True, cyclic=True), [-0.375, -0.125, 0.3125, 0.875, 1.5]
    )
    # An offset keyed per frame.
    np.testing.assert_allclose(
        follow_path_fractions([0.0, 50.0], [0.0, 25.0], 100.0, clamp=False, cyclic=False), [0.0, 0.25]
    )


@pytest.mark.parametrize("args, name", [
    (([0.0, 1.0], 0.0, 0.0), "duration"),
    (([0.0, 1.0], 0.0, -5.0), "duration"),
    (([0.0, np.nan], 0.0, 10.0), "eval_time"),
    (([[0.0, 1.0]], 0.0, 10.0), "eval_time"),
    (([0.0, 1.0], [1.0, 2.0, 3.0], 10.0), "offset"),
    (([0.0, 1.0], "2", 10.0), "offset"),
])
def test_bad_fraction_arguments_are_named(args, name):
    with pytest.raises(InvalidParameterError, match=f"`{name}`"):
        follow_path_fractions(*args, clamp=False, cyclic=False)


def test_the_timing_is_at_each_frames_fraction_on_an_open_path_and_holds_beyond_its_ends():
    frames = np.arange(10.0, 31.0)
    fractions = np.linspace(-0.2, 1.3, len(frames)) ** 2 * np.sign(np.linspace(-0.2, 1.3, len(frames)))
    fitted = timing_through_fractions(frames, fractions, closed=False)
    assert fitted.laps == 1
    np.testing.assert_array_equal(fitted.beyond, (fractions < 0) | (fractions > 1))
    t = (frames - 10.0) / 20.0
    np.testing.assert_allclose(fitted.timing.value(t), np.clip(fractions, 0, 1), atol=1e-15)
    # Through the sampler, on a straight line of length 10 along x: x = 10 * fraction.
    line = BezierPath.from_polyline([[0, 0, 0], [10, 0, 0]])
    motion = sample(line, MotionSpec(10, 30, timing=fitted.timing, orientation="tangent"))
    np.testing.assert_allclose(motion.positions[:, 0], 10 * np.clip(fractions, 0, 1), atol=1e-9)


def test_a_closed_path_takes_as_many_laps_as_the_fractions_run_through():
    frames = np.arange(1.0, 42.0)
    fractions = np.linspace(-0.3, 1.7, len(frames))  # from before the seam, round twice
    fitted = timing_through_fractions(frames, fractions, closed=True)
    assert fitted.laps == 3 and not fitted.beyond.any()  # counted from the lap before: 0.7 .. 2.7
    s = fitted.timing.value((frames - 1.0) / 40.0)
    np.testing.assert_allclose(np.mod(fitted.laps * s - fractions + 0.5, 1.0) - 0.5, 0.0, atol=1e-12)
    # Round a square of side 2 (perimeter 8) from (0, 0) anticlockwise: the point at
    # arc length d is known edge by edge.
    square = BezierPath.from_polyline([[0, 0, 0], [2, 0, 0], [2, 2, 0], [0, 2, 0]], cyclic=True)
    motion = sample(square, MotionSpec(1, 41, timing=fitted.timing, orientation="tangent", laps=fitted.laps))
    d = np.mod(fractions * 8.0, 8.0)
    edge, x = np.floor(d / 2).astype(int) % 4, d % 2
    corners = np.array([[0, 0], [2, 0], [2, 2], [0, 2]], float)
    ways = np.array([[1, 0], [0, 1], [-1, 0], [0, -1]], float)
    np.testing.assert_allclose(motion.positions[:, :2], corners[edge] + ways[edge] * x[:, None], atol=1e-9)


@pytest.mark.parametrize("frames, fractions, name", [
    ([1.0], [0.5], "frames"),
    ([1.0, 1.0], [0.0, 1.0], "frames"),
    ([2.0, 1.0], [0.0, 1.0], "frames"),
    ([1.0, 2.0, 3.0], [0.0, 1.0], "fractions"),
    ([1.0, 2.0], [0.0, np.inf], "fractions"),
    ([1.0, 2.0], [0.0, 2e6], "fractions"),
])
def test_bad_timing_arguments_are_named(frames, fractions, name):
    with pytest.raises(InvalidParameterError, match=f"`{name}`"):
        timing_through_fractions(frames, fractions, closed=True)
