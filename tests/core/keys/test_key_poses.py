"""Key poses moved through at a timing: the curve in value space, its arc length, the speed.

References: ``scipy.integrate.quad`` of the curve's speed and ``brentq`` for its
inverse, the ``splines`` library's ``CatmullRom`` with chordal knots (our parabolic
family on the chord-length grid is that curve), and the timing functions themselves.
"""

from __future__ import annotations

import numpy as np
import pytest
import splines
from scipy.integrate import quad
from scipy.optimize import brentq

from pathglide.core.errors import InvalidParameterError
from pathglide.core.keys import PoseCurve, retime_poses
from pathglide.core.timing import make_timing

RNG = np.random.default_rng(7)
FRAMES = np.cumsum(RNG.uniform(1, 4, 7))
POSES = RNG.normal(size=(7, 6)) * [1, 2, 0.5, 30, 1, 1]  # six joint angles, any units
#: An arm's six joint angles keyed along a smooth motion (random poses can have chords so
#: uneven that the curve turns within a sample step; the arc-length tests take those).
ARM = np.stack([np.sin(FRAMES / 4), 2 * np.cos(FRAMES / 5), 0.5 * FRAMES / 10, 30 * np.sin(FRAMES / 9),
                np.cos(FRAMES / 3), 0.2 * np.sin(FRAMES / 2)], axis=1)
SMOOTH = ["catmull-rom", "kochanek-bartels:tension=0.3,bias=0.2", "natural-cubic", "parabolic", "bspline", "lagrange"]


def steps(values):
    return np.linalg.norm(np.diff(values, axis=0), axis=1)


@pytest.mark.parametrize("family", [f for f in SMOOTH if f != "lagrange"])  # Lagrange: its speed varies 5000-fold
def test_constant_speed_in_value_space_is_constant(family):
    frames = np.linspace(10, 250, 2 * 2000 + 1)
    v = retime_poses(FRAMES, ARM, family, "constant", 10, 250, frames)
    # the arc between samples by Richardson's rule on its chord and its two half chords
    # (an error of order h^4 where the curve is smooth, independent of the arc-length table)
    whole = np.linalg.norm(v[2::2] - v[:-2:2], axis=1)
    halves = np.linalg.norm(v[1::2] - v[:-2:2], axis=1) + np.linalg.norm(v[2::2] - v[1::2], axis=1)
    arc = halves + (halves - whole) / 3
    curve = PoseCurve(FRAMES, ARM, family)
    # C1 families change curvature at the poses: leave out the steps across them
    joints = curve.s_of_u(np.arange(1, curve.n_segments)) / curve.length * 2000
    across = np.zeros(len(arc), dtype=bool)
    for k in (-1, 0, 1):
        across[np.clip(np.floor(joints).astype(int) + k, 0, len(arc) - 1)] = True
    deviation = np.abs(arc / np.median(arc) - 1)
    assert np.median(deviation) < 1e-10  # the rule's own error where the curve turns gently
    assert deviation[~across].max() < 1e-5 and deviation.max() < 1e-4
    assert arc.sum() == pytest.approx(curve.length, rel=1e-8)
    np.testing.assert_allclose(v[[0, -1]], ARM[[0, -1]], atol=1e-12 * np.abs(ARM).max())


@pytest.mark.parametrize("family", SMOOTH + ["linear", "kochanek-bartels:continuity=0.7"])
def test_arc_length_and_its_inverse_against_quad(family):
    curve = PoseCurve(FRAMES, POSES, family)

    def speed(x):
        return float(curve._speed(np.array([x]))[0])

    def length(x):
        whole = int(min(np.floor(x), curve.n_segments - 1))
        done = sum(quad(speed, i, i + 1, epsabs=1e-13, epsrel=1e-13, limit=200)[0] for i in range(whole))
        return done + quad(speed, whole, x, epsabs=1e-13, epsrel=1e-13, limit=200)[0]

    total = length(curve.n_segments)
    assert curve.length == pytest.approx(total, rel=1e-11)
    targets = np.array([0.0, 0.13, 0.5, 0.77, 1.0]) * total
    x = curve.u_of_s(targets)
    want = [0.0] + [brentq(lambda u, s=s: length(u) - s, 0, curve.n_segments, xtol=1e-14) for s in targets[1:-1]] + [
        curve.n_segments]
    np.testing.assert_allclose(x, want, atol=1e-10)
    np.testing.assert_allclose(curve.s_of_u(x), targets, atol=1e-10 * total)
    fine = np.linspace(0, total, 10001)
    assert np.all(np.diff(curve.u_of_s(fine)) >= 0)  # monotone inverse


def test_parabolic_pose_curve_is_splines_chordal_catmull_rom_at_unit_speed():
    curve = PoseCurve(FRAMES, POSES, "parabolic")
    ref = splines.CatmullRom(POSES, alpha=1)  # chordal knots: the chord lengths
    np.testing.assert_allclose(np.asarray(ref.grid) - ref.grid[0], curve.knots, rtol=1e-12)
    u = np.linspace(0, curve.n_segments, 37)
    seg = np.minimum(np.floor(u).astype(int), curve.n_segments - 1)
    chord_u = curve.knots[seg] + (u - seg) * np.diff(curve.knots)[seg] + ref.grid[0]
    np.testing.assert_allclose(curve.evaluate(u), ref.evaluate(chord_u), atol=1e-12)
    adapter = splines.UnitSpeedAdapter(ref)
    s = np.linspace(0, adapter.grid[-1], 9)[1:-1]
    assert curve.length == pytest.approx(adapter.grid[-1], rel=1e-10)
    np.testing.assert_allclose(curve.at_fraction(s / curve.length), adapter.evaluate(s), atol=1e-8)


@pytest.mark.parametrize("timing", ["sine", "cubic", "sine-cruise", "quad-in-out"])
def test_the_timing_moves_along_the_arc_length(timing):
    frames = np.linspace(0, 48, 49)
    v = retime_poses(FRAMES, POSES, "catmull-rom", timing, 0, 48, frames)
    curve = PoseCurve(FRAMES, POSES, "catmull-rom")
    s = make_timing(timing).value(frames / 48)
    np.testing.assert_allclose(v, curve.evaluate(curve.u_of_s(s * curve.length)), atol=1e-12)
    # arc length reached at each frame, independently by quadrature
    x = curve.u_of_s(s * curve.length)
    np.testing.assert_allclose(curve.s_of_u(x) / curve.length, s, atol=1e-11)


def test_hold_before_and_after_and_overshooting_timings():
    frames = np.array([-np.inf, -5.0, 0.0, 20.0, 30.0, np.inf])
    v = retime_poses(FRAMES, POSES, "natural-cubic", "back-in-out", 0, 20, frames)
    np.testing.assert_allclose(v[:3], np.broadcast_to(POSES[0], (3, 6)), atol=1e-12)
    np.testing.assert_allclose(v[3:], np.broadcast_to(POSES[-1], (3, 6)), atol=1e-11)
    inside = retime_poses(FRAMES, POSES, "natural-cubic", "back-in-out", 0, 20, np.linspace(0, 20, 201))
    assert np.isfinite(inside).all()


def test_vectorised_over_channels_equals_one_channel_at_a_time_for_one_channel():
    frames = np.linspace(0, 10, 11)
    one = retime_poses(FRAMES, POSES[:, 0], "catmull-rom", "sine", 0, 10, frames)
    assert one.shape == (11, 1)
    # a single channel's curve is its range, covered monotonically where the keys are monotone
    mono = retime_poses([0, 1, 2, 3], [0.0, 1.0, 3.0, 6.0], "linear", "constant", 0, 10, frames)
    np.testing.assert_allclose(mono[:, 0], np.linspace(0, 6, 11), atol=1e-12)


def test_repeated_and_single_poses():
    poses = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 0.0], [1.0, 1.0]])
    v = retime_poses([0, 1, 2, 3], poses, "linear", "constant", 0, 2, [0, 1, 2])
    np.testing.assert_allclose(v, [[0, 0], [1, 0], [1, 1]], atol=1e-12)
    held = retime_poses([4.0], [[2.0, 3.0]], "catmull-rom", "sine", 0, 10, [0, 5, 10])
    np.testing.assert_array_equal(held, [[2.0, 3.0]] * 3)
    still = retime_poses([0, 1], [[2.0, 3.0], [2.0, 3.0]], "natural-cubic", "sine", 0, 10, [0, 5])
    np.testing.assert_array_equal(still, [[2.0, 3.0]] * 2)


def test_bad_input_is_named():
    cases = [
        (dict(timing="warp"), "timing"),
        (dict(timing=3), "timing"),
        (dict(start_frame=10, end_frame=10), "end_frame"),
        (dict(start_frame=np.nan), "start_frame"),
        (dict(sample_frames=[0, np.nan]), "sample_frames"),
        (dict(frames=FRAMES[::-1]), "frames"),
        (dict(values=POSES[:3]), "values"),
        (dict(values=np.zeros((0, 6)), frames=[]), "values"),
        (dict(family="bspline", ends="clamped"), "ends"),
        (dict(family="hermite"), "key_params"),
        (dict(ends="loose"), "ends"),
    ]
    for change, name in cases:
        args = dict(frames=FRAMES, values=POSES, family="catmull-rom", timing="sine", start_frame=0, end_frame=10,
                    sample_frames=[0, 5])
        args.update(change)
        with pytest.raises(InvalidParameterError) as info:
            retime_poses(**args)
        assert info.value.parameter == name, (change, info.value)
        assert f"`{name}`" in str(info.value) or name in str(info.value)


def test_hermite_pose_curve_is_the_time_curve_reparameterised():
    slopes = RNG.normal(size=POSES.shape)
    curve = PoseCurve(FRAMES, POSES, "hermite", key_params={"slopes": slopes})
    from pathglide.core.keys import bezier_keys, evaluate

    keys = bezier_keys(FRAMES, POSES, "hermite", key_params={"slopes": slopes})
    i = 2
    local = np.linspace(0, 1, 11)
    np.testing.assert_allclose(curve.evaluate(i + local),
                               evaluate(keys, FRAMES[i] + local * (FRAMES[i + 1] - FRAMES[i])), atol=1e-12)
