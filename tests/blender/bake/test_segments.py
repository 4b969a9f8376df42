"""Chained segments: bakes of one object over different frame ranges, side by side.

A car drives road A on frames 1-80, then road B on 81-160.  Positions are checked
against an independent evaluation of the curves Blender stores (their Bézier control
points evaluated here in Bernstein form on a dense grid, arc length as the polyline's
length); continuity across a blended join by finite differences of Blender's own
F-Curve evaluation.
"""

from __future__ import annotations

import json
import math
import types

import bpy
import numpy as np
import pytest

import pathglide
from pathglide.addon.bake.segments import segments_of
from pathglide.addon.cli import main
from pathglide.addon.ui import operators, panels
from pathglide.core.errors import InvalidParameterError

import reference as ref
import scenes
from recorder import Recorder

DENSE = 20000  # samples per Bézier segment: places to ~L/(2·m·DENSE)

ROAD_A = np.array([(0, 0, 0), (4, 4, 1), (0, 8, 2), (-4, 12, 0)], float)
ROAD_A_LEFT = np.array([(0, 0, 0), (3.6, 2, 1), (2, 8, 2), (-4, 10.5, 0)], float)
ROAD_A_RIGHT = np.array([(3, 0, 0), (4.2, 5, 1), (-1.5, 8, 2), (-4, 12, 0)], float)
ROAD_B = np.array([(-4, 13.5, 0), (2, 16, 1), (6, 20, 0)], float)
ROAD_B_LEFT = np.array([(-4, 13.5, 0), (0, 15.5, 1), (5, 18, 0)], float)
ROAD_B_RIGHT = np.array([(-2, 14.5, 0), (4, 16.5, 1), (6, 20, 0)], float)


def roads():
    """Road A (an S-curve ending at (-4, 12, 0) heading +Y), road B starting 1.5 further on and
    heading off at 63°, and the car."""
    a = scenes.bezier_curve("RoadA", ROAD_A, ROAD_A_LEFT, ROAD_A_RIGHT)
    b = scenes.bezier_curve("RoadB", ROAD_B, ROAD_B_LEFT, ROAD_B_RIGHT)
    return a, b, scenes.empty("Car")


def dense(curve_obj):
    """Points (N, 3) of the stored Bézier spline by the Bernstein form, and arc length (N,)."""
    pts, _, s = ref.dense_bezier(scenes.stored_segments(curve_obj), DENSE)
    return pts, s


def on_curve(positions, pts, s):
    """Distance (F,) of each position from the dense curve, and the arc length (F,) of its nearest point."""
    d2 = ((positions[:, None, :] - pts[None, ::4, :]) ** 2).sum(axis=2)  # coarse, then refined
    out_d, out_s = [], []
    for p, i in zip(positions, np.argmin(d2, axis=1) * 4):
        lo, hi = max(i - 8, 0), min(i + 9, len(pts))
        local = ((pts[lo:hi] - p) ** 2).sum(axis=1)
        j = lo + int(np.argmin(local))
        out_d.append(math.sqrt(local[j - lo]))
        out_s.append(s[j])
    return np.array(out_d), np.array(out_s)


def positions(obj, frames):
    return scenes.world_matrices(obj, frames)[:, :3, 3]


def assert_exact(obj, curve, first, last, frames=None, tol=None):
    """The object is on ``curve`` at constant speed over ``first..last`` (at ``frames``)."""
    pts, s = dense(curve)
    frames = list(range(first, last + 1)) if frames is None else list(frames)
    tol = tol or 2 * s[-1] / (len(s) - 1) + 2e-5
    d, arc = on_curve(positions(obj, frames), pts, s)
    assert d.max() < tol, d.max()
    np.testing.assert_allclose(arc, (np.array(frames) - first) / (last - first) * s[-1], atol=tol)


def key_state(obj, channels=None):
    """Every key attribute of every channel (or of ``channels``), for exact comparisons."""
    out = {}
    for fc in scenes.all_fcurves(obj):
        if channels is not None and (fc.data_path, fc.array_index) not in channels:
            continue
        kp = fc.keyframe_points
        vals = {}
        for attr, width, dtype in (("co", 2, np.float32), ("handle_left", 2, np.float32),
                                   ("handle_right", 2, np.float32), ("interpolation", 1, np.int32),
                                   ("easing", 1, np.int32), ("handle_left_type", 1, np.int32), ("type", 1, np.int32)):
            a = np.empty(len(kp) * width, dtype)
            kp.foreach_get(attr, a)
            vals[attr] = a.tolist()
        out[(fc.data_path, fc.array_index)] = vals
    return out


def within(state, first, last):
    """The keys of a key state on frames first..last."""
    out = {}
    for channel, vals in state.items():
        frames = vals["co"][0::2]
        keep = [i for i, f in enumerate(frames) if first - 1e-4 <= f <= last + 1e-4]
        out[channel] = {k: ([v[2 * i + j] for i in keep for j in (0, 1)] if k in ("co", "handle_left", "handle_right")
                            else [v[i] for i in keep]) for k, v in vals.items()}
    return out


def ranges(obj):
    return [(s.frame_start, s.frame_end) for s in segments_of(obj)]


def bake_two_roads(**b_options):
    a, b, car = roads()
    pathglide.bake(car, a, frames=(1, 80), timing="constant")
    report = pathglide.bake(car, b, frames=(81, 160), timing="constant", **b_options)
    return a, b, car, report


# ---------------------------------------------------------------------------- two roads
def test_two_roads_are_two_segments_each_exact_on_its_curve():
    a, b, car, report = bake_two_roads()
    (entry,) = report["objects"]
    assert entry["segments"] == [[1, 80], [81, 160]] and entry["replaced_segments"] == []
    assert any("Added as a segment beside the one on frames 1-80" in m for m in entry["info"])
    assert not any("replaces" in w for w in entry["warnings"])
    for channel in (("location", i) for i in range(3)):
        np.testing.assert_array_equal(scenes.keys(car, *channel)[:, 0], np.arange(1, 161))
    assert_exact(car, a, 1, 80)
    assert_exact(car, b, 81, 160)
    segs = segments_of(car)
    assert [(s.path, s.frames) for s in segs] == [("RoadA", "1-80"), ("RoadB", "81-160")]
    assert json.loads(segs[0].options_json)["frames"] == [1, 80]
    assert json.loads(segs[1].options_json)["path"] == "RoadB"


def test_clearing_one_segment_leaves_the_other_exactly():
    a, b, car, _ = bake_two_roads()
    car_a = within(key_state(car), 1, 80)
    assert pathglide.clear_bake(car, frame=120) == ["Car"]
    assert ranges(car) == [(1, 80)]
    assert key_state(car) == car_a  # road A's keys, handles and all, exactly; none of road B's
    assert car.rotation_mode == "QUATERNION"  # the static values wait for the last segment
    assert_exact(car, a, 1, 80)
    # Clearing the segment that covers frame 120 again finds none: nothing changes.
    assert pathglide.clear_bake(car, frame=120) == [] and key_state(car) == car_a
    assert pathglide.clear_bake(car, frame=1) == ["Car"]
    assert car.animation_data is None and not bpy.data.actions and car.rotation_mode == "XYZ"
    assert not car.pathglide.record.is_baked and tuple(car.location) == (0.0, 0.0, 0.0)


@pytest.mark.parametrize("then", ["clear", "replace with keep"])
def test_a_blended_segment_gone_gives_the_earlier_one_back_exactly(then):
    # A blend lets road A's last key take its handles from road B's first; when the
    # blended segment goes (cleared, or replaced by a bake that does not blend), road A
    # is as it was baked, handles and all.
    a, b, car = roads()
    pathglide.bake(car, a, frames=(1, 80), timing="constant")
    car_a = key_state(car)
    pathglide.bake(car, b, frames=(81, 160), timing="constant", join="blend")
    assert within(key_state(car), 1, 80) != car_a  # the blend did free road A's last key
    if then == "clear":
        pathglide.clear_bake(car, frame=120)
        assert key_state(car) == car_a
    else:
        pathglide.bake(car, b, frames=(81, 160), timing="constant")
        assert within(key_state(car), 1, 80) == within(car_a, 1, 80)


def test_clear_bake_clears_the_segments_of_the_action_in_use_and_leaves_those_of_another():
    a, _, car = roads()
    pathglide.bake(car, a, frames=(1, 80), timing="constant")
    first = car.animation_data.action
    first.use_fake_user = True
    first_keys = key_state(car)
    car.animation_data.action = bpy.data.actions.new("Take2")
    pathglide.bake(car, a, frames=(1, 80), timing="sine")
    assert sorted(s.action_name for s in segments_of(car)) == sorted([first.name, "Take2"])
    assert pathglide.clear_bake(car) == ["Car"]  # Take2's segment; the first action's stays
    assert [s.action_name for s in segments_of(car)] == [first.name]
    assert not [fc for fc in scenes.all_fcurves(car)]
    car.animation_data.action = first
    assert key_state(car) == first_keys
    assert pathglide.clear_bake(car) == ["Car"] and not segments_of(car)
    # With nothing of the chosen in the action assigned now, the error says where they are.
    pathglide.bake(car, a, frames=(1, 80), timing="constant")
    car.animation_data.action = bpy.data.actions.new("Take3")
    with pytest.raises(InvalidParameterError, match=r"was baked into the action .* but now uses the action 'Take3'"):
        pathglide.clear_bake(car)


def test_clearing_the_first_segment_leaves_the_second_exactly_and_all_clears_both():
    a, b, car, _ = bake_two_roads()
    car_b = within(key_state(car), 81, 160)
    pathglide.clear_bake(car, frame=1)
    assert ranges(car) == [(81, 160)] and key_state(car) == car_b
    assert_exact(car, b, 81, 160)
    pathglide.bake(car, a, frames=(1, 80), timing="constant")
    assert ranges(car) == [(1, 80), (81, 160)]
    assert pathglide.clear_bake(car) == ["Car"]
    assert car.animation_data is None and not segments_of(car)


def test_an_overlapping_bake_replaces_every_segment_it_overlaps_and_says_so():
    a, b, car, _ = bake_two_roads()
    report = pathglide.bake(car, a, frames=(70, 120), timing="constant")
    (entry,) = report["objects"]
    assert entry["replaced_segments"] == [[1, 80], [81, 160]] and entry["segments"] == [[70, 120]]
    warned = " ".join(entry["warnings"])
    assert "'Car' was baked on frames 1-80 (along 'RoadA'); this bake of frames 70-120 overlaps" in warned
    assert "was baked on frames 81-160 (along 'RoadB')" in warned
    np.testing.assert_array_equal(scenes.keys(car, "location", 0)[:, 0], np.arange(70, 121))
    assert_exact(car, a, 70, 120)


def test_a_shared_boundary_frame_belongs_to_the_later_bake():
    a, b, car = roads()
    pathglide.bake(car, a, frames=(1, 80), timing="constant")
    report = pathglide.bake(car, b, frames=(80, 160), timing="constant")
    assert any("Frame 80 is shared with the segment on frames 1-80 (along 'RoadA')" in m for m in report["objects"][0]["info"])
    assert ranges(car) == [(1, 79), (80, 160)]
    np.testing.assert_array_equal(scenes.keys(car, "location", 1)[:, 0], np.arange(1, 161))
    assert_exact(car, b, 80, 160)
    assert_exact(car, a, 1, 80, frames=range(1, 80))  # road A's keys up to 79 are its own
    # Its own re-bake takes frame 80 back from road B.
    pathglide.bake(car, a, frames=(1, 80), timing="constant")
    assert ranges(car) == [(1, 80), (81, 160)]
    assert_exact(car, a, 1, 80)


# ---------------------------------------------------------------------------- the join
def velocity_profile(car, first, last, step=0.25, h=1e-3):
    """Central differences of Blender's own evaluation of the location F-Curves, (n, 3) per frame."""
    curves = [scenes.fcurve(car, "location", i) for i in range(3)]
    at = np.arange(first, last + step / 2, step)
    return at, np.array([[(fc.evaluate(f + h) - fc.evaluate(f - h)) / (2 * h) for fc in curves] for f in at])


def frame_velocities(car, first, last):
    """Per-frame steps of the keyed positions, x(k + 1) - x(k), (n, 3)."""
    x = np.array([[scenes.fcurve(car, "location", i).evaluate(float(f)) for i in range(3)]
                  for f in range(first, last + 2)])
    return np.diff(x, axis=0)


def test_a_blended_join_has_continuous_position_and_velocity():
    a, b, car, report = bake_two_roads(join="blend", blend_frames=12)
    (entry,) = report["objects"]
    assert entry["blend_frames"] == 12
    pts_a, s_a = dense(a)
    pts_b, s_b = dense(b)
    speed_a, speed_b = s_a[-1] / 79, s_b[-1] / 79  # constant timing: units per frame
    end_a = pts_a[-1]
    tangent_a = (pts_a[-1] - pts_a[-50]) / np.linalg.norm(pts_a[-1] - pts_a[-50])
    tangent_b = (pts_b[50] - pts_b[0]) / np.linalg.norm(pts_b[50] - pts_b[0])
    # Independently of the code: the jump the blend removes (road B extended back a frame).
    dp = end_a - (pts_b[0] - speed_b * tangent_b)
    dv = speed_a * tangent_a - speed_b * tangent_b
    n = 13  # the Hermite window, blend_frames + 1
    bound = np.linalg.norm(dp) + 4 / 27 * n * np.linalg.norm(dv)
    accel = 6 * np.linalg.norm(dp) / n**2 + 4 * np.linalg.norm(dv) / n
    # What the report says it moved is what it moved: the distance from road B's own place.
    window = np.arange(81, 93)
    own = np.array([pts_b[np.searchsorted(s_b, (f - 81) / 79 * s_b[-1])] for f in window])
    moved = np.linalg.norm(positions(car, window) - own, axis=1)
    assert entry["blend_max_shift"] == pytest.approx(moved.max(), abs=1e-3)
    assert np.linalg.norm(dp) / 2 < moved.max() <= bound
    # Position: one frame's travel across the join, not the 1.5-unit gap between the roads.
    steps = frame_velocities(car, 70, 100)
    assert np.linalg.norm(steps[80 - 70]) == pytest.approx(speed_a, rel=0.05)
    # Velocity: the per-frame steps change by no more than each road's own motion does
    # (by the reference) plus the blend's stated acceleration.
    own = max(step_changes(pts_a, s_a, range(70, 81), 1), step_changes(pts_b, s_b, range(81, 101), 81))
    jumps = np.linalg.norm(np.diff(steps, axis=0), axis=1)
    assert jumps.max() <= own + accel
    # The same by Blender's evaluation between frames: the velocity turns smoothly through
    # the join, a quarter frame at a time.
    at, v = velocity_profile(car, 76, 86)
    assert np.linalg.norm(np.diff(v, axis=0), axis=1).max() <= (own + accel) / 2
    # Road A untouched; road B exact from frame 93 on, and within the bound before.
    assert_exact(car, a, 1, 80)
    assert_exact(car, b, 81, 160, frames=range(93, 161))
    d, _ = on_curve(positions(car, range(81, 93)), pts_b, s_b)
    assert d.max() <= bound
    # Rotations turn through the window instead of snapping at the join.
    turns = turns_per_frame(car, 60, 100)
    snap = math.degrees(math.acos(tangent_a @ tangent_b))
    own_turn = max(turns[:19])  # road A's own, frames 60-79
    # The snap spread over the window: at most 1.5 snap / 13 a frame from the position term
    # of the Hermite blend on top of the roads' own turning, with room for the rate term.
    assert snap > 60 and max(turns) < own_turn + 2 * 1.5 * snap / n and max(turns) < snap / 3, (turns, own_turn)


def test_a_blend_into_a_segment_with_a_key_every_few_frames_matches_its_motion():
    # The earlier segment's rate at the join comes from its keys (exact samples), not
    # from Blender's curve between them, whose last key has an end's flat handles.
    steps = {}
    for step in (1, 3):
        bpy.ops.wm.read_factory_settings(use_empty=True)
        a, b, car = roads()
        pathglide.bake(car, a, frames=(1, 80), timing="constant", step=step)
        pathglide.bake(car, b, frames=(81, 160), timing="constant", join="blend")
        pts = positions(car, range(74, 95))
        steps[step] = np.linalg.norm(np.diff(pts, axis=0), axis=1)
    np.testing.assert_allclose(steps[3], steps[1], atol=0.01 * steps[1].max())


def test_baking_a_parent_after_its_baked_child_says_the_child_moves_off_its_path():
    a, b, car = roads()
    trailer = scenes.empty("Trailer")
    trailer.parent = car
    pathglide.bake(trailer, a, frames=(1, 40), timing="constant")
    (entry,) = pathglide.bake(car, b, frames=(1, 40), timing="constant")["objects"]
    assert any("Baked on these frames and hanging from 'Car': 'Trailer'" in w and "Bake Segment Again" in w
               for w in entry["warnings"]), entry["warnings"]
    (entry,) = pathglide.bake(car, b, frames=(50, 90), timing="constant")["objects"]  # other frames: nothing said
    assert not any("hanging from" in w for w in entry["warnings"])


def test_keep_leaves_the_jump_which_the_same_measures_see():
    """The continuity measures of the blend test fail on an unblended join (they can fail)."""
    a, b, car, report = bake_two_roads(join="keep")
    assert report["objects"][0]["blend_frames"] == 0
    steps = frame_velocities(car, 70, 100)
    assert np.linalg.norm(steps[80 - 70]) > 1.0  # the car jumps the 1.5-unit gap in one frame
    assert np.linalg.norm(np.diff(steps, axis=0), axis=1).max() > 1.0
    at, v = velocity_profile(car, 76, 86)
    assert np.linalg.norm(np.diff(v, axis=0), axis=1).max() > 1.0
    assert max(turns_per_frame(car, 60, 100)) > 60  # the heading snaps at the join
    assert_exact(car, b, 81, 160)


def turns_per_frame(obj, first, last):
    """The angle (degrees) the object turns from each frame to the next, as Blender evaluates it."""
    rot = scenes.world_matrices(obj, range(first, last + 1))[:, :3, :3]
    return [math.degrees(math.acos(np.clip((np.trace(r1.T @ r0) - 1) / 2, -1, 1))) for r0, r1 in zip(rot, rot[1:])]


def step_changes(pts, s, frames, first):
    """The largest change of the per-frame step of the reference motion at constant speed
    (79 steps over the curve's length, starting at frame ``first``)."""
    at = np.array([pts[np.searchsorted(s, (f - first) / 79 * s[-1])] for f in frames])
    return float(np.linalg.norm(np.diff(at, 2, axis=0), axis=1).max())


def test_blend_frames_longer_than_the_bake_keep_its_last_frame_exact():
    a, b, car = roads()
    pathglide.bake(car, a, frames=(1, 80), timing="constant")
    report = pathglide.bake(car, b, frames=(81, 90), timing="constant", join="blend", blend_frames=40)
    (entry,) = report["objects"]
    assert entry["blend_frames"] == 9
    assert any("`blend_frames` is 40, but the bake has 10 frames; 9 are blended" in m for m in entry["info"])
    np.testing.assert_allclose(positions(car, [90])[0], ROAD_B[-1], atol=1e-5)


def test_an_euler_join_turns_the_short_way():
    """Euler channels of the later segment are shifted by whole turns to meet the earlier one's end."""
    a = scenes.poly_curve("Out", [(0, 0, 0), (10, 0, 0)])
    back = scenes.poly_curve("Back", [(10, 0, 0), (10, -5, 0), (0, -5, 0)])
    car = scenes.empty("Car")
    car.rotation_mode = "ZXY"
    pathglide.bake(car, a, frames=(1, 20), rotation="euler", orientation="fixed-up")
    pathglide.bake(car, back, frames=(21, 60), rotation="euler", orientation="fixed-up")
    z = scenes.keys(car, "rotation_euler", 2)[:, 1]
    assert np.abs(np.diff(z)).max() < math.radians(95)  # a quarter turn at the corner, never a full one
    assert car.rotation_mode == "ZXY"


# ---------------------------------------------------------------------------- the user's keys
def test_the_users_keys_a_segment_held_come_back_when_it_is_cleared():
    a, b, car = roads()
    scenes.keyframe_location(car, [100, 110, 200], [(1, 2, 3), (2, 3, 4), (5, 5, 5)])
    fc = scenes.fcurve(car, "location", 0)
    fc.keyframe_points[1].interpolation = "ELASTIC"
    fc.keyframe_points[0].handle_left_type = "VECTOR"
    fc.update()
    before = key_state(car)
    action = car.animation_data.action
    pathglide.bake(car, a, frames=(1, 80), timing="constant")
    with pytest.raises(pathglide.BakeError, match=r"already has keys in frames 81-160 on location\[0\] \(2 keys\)"):
        pathglide.bake(car, b, frames=(81, 160), timing="constant")
    pathglide.bake(car, b, frames=(81, 160), timing="constant", replace=True)
    held = json.loads(car.pathglide.segments[1].held_keys_json)
    assert {(h["path"], h["index"]) for h in held} == {("location", i) for i in range(3)}
    car_a = within(key_state(car), 1, 80)
    pathglide.clear_bake(car, frame=100)
    now = key_state(car)
    assert within(now, 1, 80) == car_a
    assert {c: v for c, v in within(now, 81, 1000).items() if c in before} == within(before, 81, 1000)  # exactly
    pathglide.clear_bake(car)
    assert key_state(car) == before and car.animation_data.action == action


# ---------------------------------------------------------------------------- the file
def test_segments_survive_save_and_reopen(tmp_path):
    a, b, car = roads()
    pathglide.bake(car, a, frames=(1, 80), timing="constant")
    car_a = key_state(car)  # as road A was baked, before the blend freed its last key
    pathglide.bake(car, b, frames=(81, 160), timing="constant", join="blend")
    before = [(s.frames, s.path, s.channels, s.options_json) for s in segments_of(car)]
    keys = key_state(car)
    out = tmp_path / "segments.blend"
    bpy.ops.wm.save_as_mainfile(filepath=str(out), copy=True)
    bpy.ops.wm.read_factory_settings(use_empty=True)
    bpy.ops.wm.open_mainfile(filepath=str(out))
    car = bpy.data.objects["Car"]
    assert [(s.frames, s.path, s.channels, s.options_json) for s in segments_of(car)] == before
    assert key_state(car) == keys
    pathglide.clear_bake(car, frame=81)
    assert key_state(car) == car_a
    pathglide.clear_bake(car)
    assert car.animation_data is None


def legacy_layout(obj):
    """Rewrite an object's one segment as a file saved before segments holds its bake:
    the record's own fields, and no segments."""
    settings = obj.pathglide
    (seg,) = settings.segments
    rec = settings.record
    by_path: dict = {}
    for path, index in json.loads(seg.channels_json):
        by_path.setdefault(path, []).append(index)
    rec.channels = ";".join(f"{p}:{','.join(map(str, ix))}" for p, ix in by_path.items())
    rec.frame_start, rec.frame_end = seg.frame_start, seg.frame_end
    rec.action_name, rec.slot_identifier = seg.action_name, seg.slot_identifier
    rec.created_action, rec.held_keys_json = seg.created_action, seg.held_keys_json
    rec.bakes = 0
    settings.segments.clear()


def test_a_file_from_before_segments_clears_and_bakes_again(tmp_path):
    a, b, car = roads()
    car.rotation_mode = "YXZ"
    car.location = (1, 2, 3)
    scenes.keyframe_location(car, [40, 300], [(9, 9, 9), (8, 8, 8)])
    before = key_state(car)
    pathglide.bake(car, a, frames=(1, 80), timing="constant", replace=True)
    baked = key_state(car)
    legacy_layout(car)
    out = tmp_path / "old.blend"
    bpy.ops.wm.save_as_mainfile(filepath=str(out), copy=True)
    bpy.ops.wm.open_mainfile(filepath=str(out))
    car, b = bpy.data.objects["Car"], bpy.data.objects["RoadB"]
    assert not len(car.pathglide.segments) and car.pathglide.record.channels  # the old layout
    (old,) = segments_of(car)  # read as one segment, without writing
    assert (old.index, old.frames, old.path) == (-1, "1-80", "")
    assert not len(car.pathglide.segments)
    # A bake beside it adopts it, and keeps its keys exactly.
    pathglide.bake(car, b, frames=(81, 160), timing="constant")
    assert ranges(car) == [(1, 80), (81, 160)] and not car.pathglide.record.channels
    assert within(key_state(car), 1, 80) == within(baked, 1, 80)
    with pytest.raises(pathglide.core.PathglideError, match="baked before Pathglide kept a segment's options"):
        from pathglide.addon.bake.segments import segment_options
        segment_options(car, segments_of(car)[0])
    # Clear Bake gives back everything from before the old bake, the held key at 40 too.
    pathglide.clear_bake(car)
    assert key_state(car) == before
    assert car.rotation_mode == "YXZ"


def test_a_file_from_before_segments_clears_directly(tmp_path):
    a, b, car = roads()
    pathglide.bake(car, a, frames=(1, 80), timing="constant")
    legacy_layout(car)
    out = tmp_path / "old.blend"
    bpy.ops.wm.save_as_mainfile(filepath=str(out), copy=True)
    bpy.ops.wm.open_mainfile(filepath=str(out))
    car = bpy.data.objects["Car"]
    assert pathglide.clear_bake(car, frame=10) == ["Car"]
    assert car.animation_data is None and not bpy.data.actions and not car.pathglide.record.is_baked
    assert not car.pathglide.record.channels and not len(car.pathglide.segments)


# ---------------------------------------------------------------------------- operators and panel
def select(obj):
    for o in bpy.context.view_layer.objects:
        o.select_set(False)
    obj.select_set(True)
    bpy.context.view_layer.objects.active = obj


def test_segment_operators_are_undoable_and_keep_their_state_in_the_file(tmp_path):
    """Undo restores the file as it was (it cannot run headless): every operator keeps all
    its state in the file, so a file saved before it (an undo step) brings everything back."""
    for cls in (operators.PATHGLIDE_OT_clear_bake, operators.PATHGLIDE_OT_rebake_segment,
                operators.PATHGLIDE_OT_segment_settings):
        assert cls.bl_options == {"REGISTER", "UNDO"}
    a, b, car, _ = bake_two_roads()
    select(car)
    step = tmp_path / "undo-step.blend"
    bpy.ops.wm.save_as_mainfile(filepath=str(step), copy=True)
    keys = key_state(car)
    assert bpy.ops.pathglide.clear_bake(segment=1) == {"FINISHED"}
    assert ranges(car) == [(1, 80)]
    bpy.ops.wm.open_mainfile(filepath=str(step))  # what Undo gives back
    car = bpy.data.objects["Car"]
    select(car)
    assert ranges(car) == [(1, 80), (81, 160)] and key_state(car) == keys
    assert bpy.ops.pathglide.clear_bake(segment=0) == {"FINISHED"}
    assert ranges(car) == [(81, 160)]
    with pytest.raises(RuntimeError, match="'Car' has 1 segment\\(s\\); there is no segment 4"):
        bpy.ops.pathglide.clear_bake(segment=4)
    assert ranges(car) == [(81, 160)]


def test_rebaking_a_segment_follows_its_path_as_it_is_now_and_leaves_the_other():
    a, b, car, _ = bake_two_roads()
    select(car)
    car_b = within(key_state(car), 81, 160)
    assert car.pathglide.path == b  # the panel shows the last bake
    a.data.splines[0].bezier_points[1].co.z += 2.0  # the user edits road A
    assert bpy.ops.pathglide.rebake_segment(segment=0) == {"FINISHED"}
    assert ranges(car) == [(1, 80), (81, 160)]
    assert within(key_state(car), 81, 160) == car_b
    assert_exact(car, a, 1, 80)  # on road A as it is now
    # The panel shows a segment's settings, to change them and bake it again over its range.
    assert bpy.ops.pathglide.segment_settings(segment=1) == {"FINISHED"}
    s = car.pathglide
    assert s.path == b and not s.use_scene_range and (s.frame_start, s.frame_end) == (81, 160)
    assert s.timing == "CONSTANT"
    s.timing = "SINE"
    assert bpy.ops.pathglide.bake() == {"FINISHED"}  # replaces just that one
    assert ranges(car) == [(1, 80), (81, 160)]
    assert_exact(car, a, 1, 80)


def test_a_follower_baked_again_keeps_its_place_in_the_formation():
    path = scenes.bezier_curve("Track")
    wagons = [scenes.empty(f"Wagon.{n}") for n in (1, 2, 3)]
    pathglide.bake("Wagon*", path, frames=(1, 40), timing="sine", spacing=0.5, stagger=3)
    third = wagons[2]
    frames = list(range(1, 50))
    before = scenes.world_matrices(third, frames)
    (seg,) = segments_of(third)
    assert (seg.rank, seg.count, seg.lead, seg.frames) == (2, 3, "Wagon.1", "7-46")
    select(third)
    assert bpy.ops.pathglide.rebake_segment(segment=0) == {"FINISHED"}
    assert ranges(third) == [(7, 46)]
    np.testing.assert_allclose(scenes.world_matrices(third, frames), before, atol=1e-6)


def test_the_bake_panel_lists_the_segments_with_their_buttons():
    a, b, car, _ = bake_two_roads()
    select(car)
    log: list = []
    cls = panels.VIEW3D_PT_pathglide_bake
    panel = types.SimpleNamespace(layout=Recorder(log), _layout=cls._layout, _draw_segments=cls._draw_segments)
    cls.draw(panel, bpy.context)
    labels = [e.kwargs.get("text", "") for e in log if e.kind == "label"]
    assert "Baked: 2 segment(s), into 'CarAction'" in labels
    assert "1-80  RoadA" in labels and "81-160  RoadB" in labels
    buttons = [(e.args[0], e.segment) for e in log if e.kind == "operator" and hasattr(e, "segment")]
    assert buttons == [(op.bl_idname, i) for i in (0, 1) for op in (
        operators.PATHGLIDE_OT_segment_settings, operators.PATHGLIDE_OT_rebake_segment, operators.PATHGLIDE_OT_clear_bake)]
    assert {"join", "replace"} <= {e.args[1] for e in log if e.kind == "prop"}


# ---------------------------------------------------------------------------- command line
def test_the_command_line_clears_one_segment(tmp_path, capsys):
    a, b, car, _ = bake_two_roads()
    car_a = within(key_state(car), 1, 80)
    src, dst = tmp_path / "in.blend", tmp_path / "out.blend"
    bpy.ops.wm.save_as_mainfile(filepath=str(src), copy=True)
    assert main(["clear", str(src), "-o", str(dst), "--object", "Car", "--frame", "100"]) == 0
    assert "Cleared the segment on frame 100 of 1 object(s)" in capsys.readouterr().out
    bpy.ops.wm.open_mainfile(filepath=str(dst))
    car = bpy.data.objects["Car"]
    assert ranges(car) == [(1, 80)] and key_state(car) == car_a
    assert main(["clear", str(dst), "-o", str(tmp_path / "none.blend"), "--frame", "500"]) == 0
    assert "no object had a Pathglide bake on frame 500 to clear" in capsys.readouterr().err
    assert not (tmp_path / "none.blend").exists()



def test_a_blended_loop_says_it_is_no_longer_seamless():
    pts = np.array([(0, 0, 0), (4, 0, 0), (4, 4, 1), (0, 4, 0)], float)
    loop = scenes.bezier_curve("Loop", pts, pts - (1, 0.5, 0), pts + (1, 0.5, 0), cyclic=True)
    car = scenes.empty("Car")
    pathglide.bake(car, loop, frames=(1, 40), timing="constant", cycle=True)
    report = pathglide.bake(car, loop, frames=(41, 80), timing="constant", cycle=True, join="blend", blend_frames=6)
    assert any("`cycle` makes the loop seamless, but the blend changes its first 6 frame(s)" in w
               for w in report["objects"][0]["warnings"])
    plain = pathglide.bake(car, loop, frames=(41, 80), timing="constant", cycle=True)
    assert not any("`cycle`" in w for w in plain["objects"][0]["warnings"])
