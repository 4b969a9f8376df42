"""A bake never silently destroys animation; re-baking is idempotent; Clear Bake undoes it."""

from __future__ import annotations

import bpy
import numpy as np
import pytest

import pathglide
from pathglide.addon.bake.segments import segments_of
from pathglide.core.errors import InvalidParameterError

import scenes

SLOTTED = hasattr(bpy.types, "ActionSlot")


def curve_state(obj):
    """Every key attribute of every channel, for exact comparisons."""
    out = {}
    for fc in scenes.all_fcurves(obj):
        kp = fc.keyframe_points
        n = len(kp)
        vals = {}
        for attr, width, dtype in (("co", 2, np.float32), ("handle_left", 2, np.float32),
                                   ("handle_right", 2, np.float32), ("interpolation", 1, np.int32),
                                   ("easing", 1, np.int32), ("handle_left_type", 1, np.int32)):
            a = np.empty(n * width, dtype)
            kp.foreach_get(attr, a)
            vals[attr] = a.tolist()
        out[(fc.data_path, fc.array_index)] = vals
    return out


def test_other_channels_and_keys_outside_the_range_are_kept():
    path = scenes.bezier_curve("Path")
    obj = scenes.empty()
    for f, s in ((1, 1.0), (50, 2.0), (200, 3.0)):
        obj.scale = (s, s, s)
        obj.keyframe_insert("scale", frame=f)
    scenes.keyframe_location(obj, [1, 300], [(9, 9, 9), (8, 8, 8)])
    fc = scenes.fcurve(obj, "location", 0)
    fc.keyframe_points[1].interpolation = "BOUNCE"
    fc.keyframe_points[1].easing = "EASE_OUT"
    scale_before = {k: v for k, v in curve_state(obj).items() if k[0] == "scale"}
    loc_before = curve_state(obj)[("location", 0)]
    # Frame 1 holds a user key: the range starts after it.
    pathglide.bake(obj, path, frames=(10, 100))
    after = curve_state(obj)
    assert {k: v for k, v in after.items() if k[0] == "scale"} == scale_before
    loc = after[("location", 0)]
    frames = loc["co"][0::2]
    assert frames[0] == 1 and frames[-1] == 300 and frames[1:-1] == list(range(10, 101))
    # The user's keys keep value, handles, interpolation and easing.
    for attr in ("co", "handle_left", "handle_right"):
        assert loc[attr][:2] == loc_before[attr][:2] and loc[attr][-2:] == loc_before[attr][-2:]
    assert loc["interpolation"][-1] == loc_before["interpolation"][-1]
    assert loc["easing"][-1] == loc_before["easing"][-1]


def test_user_keys_in_the_range_make_the_bake_refuse_and_change_nothing():
    path = scenes.bezier_curve("Path")
    obj = scenes.empty()
    scenes.keyframe_location(obj, [20, 40], [(1, 1, 1), (2, 2, 2)])
    before = scenes.fcurve_snapshot()
    with pytest.raises(pathglide.BakeError, match=r"already has keys in frames 1-100 on location\[0\] \(2 keys\)") as info:
        pathglide.bake(obj, path, frames=(1, 100))
    assert "Replace Keys" in str(info.value)
    assert info.value.report.objects[0].status == "failed"
    assert scenes.fcurve_snapshot() == before


def test_replace_overwrites_and_warns():
    path = scenes.bezier_curve("Path")
    obj = scenes.empty()
    scenes.keyframe_location(obj, [20, 40], [(1, 1, 1), (2, 2, 2)])
    report = pathglide.bake(obj, path, frames=(1, 100), replace=True)
    assert any("Replaced 6 existing key(s)" in w for w in report["objects"][0]["warnings"])
    np.testing.assert_array_equal(scenes.keys(obj, "location", 0)[:, 0], np.arange(1, 101))


def test_baking_twice_is_the_same_as_baking_once():
    path = scenes.bezier_curve("Path")
    obj = scenes.empty()
    obj.scale = (2, 2, 2)
    obj.keyframe_insert("scale", frame=5)
    pathglide.bake(obj, path, frames=(1, 60))
    once = curve_state(obj)
    actions_once = sorted(a.name for a in bpy.data.actions)
    pathglide.bake(obj, path, frames=(1, 60))
    assert curve_state(obj) == once
    assert sorted(a.name for a in bpy.data.actions) == actions_once


def test_an_overlapping_bake_replaces_the_segment_it_overlaps():
    path = scenes.bezier_curve("Path")
    obj = scenes.empty()
    pathglide.bake(obj, path, frames=(1, 60))
    report = pathglide.bake(obj, path, frames=(30, 40))
    np.testing.assert_array_equal(scenes.keys(obj, "location", 0)[:, 0], np.arange(30, 41))
    # Said, not silent: the first bake's keys outside the new range are gone.
    assert any("was baked on frames 1-60 (along 'Path'); this bake of frames 30-40 overlaps that segment and "
               "replaces it" in w for w in report["objects"][0]["warnings"])
    assert report["objects"][0]["replaced_segments"] == [[1, 60]]
    same = pathglide.bake(obj, path, frames=(30, 40))
    assert not any("replaces it" in m for m in same["objects"][0]["warnings"] + same["objects"][0]["info"])
    assert [(seg.frame_start, seg.frame_end) for seg in obj.pathglide.segments] == [(30, 40)]


def test_switching_to_euler_removes_the_baked_quaternion_keys():
    path = scenes.bezier_curve("Path")
    obj = scenes.empty()
    pathglide.bake(obj, path, frames=(1, 30))
    pathglide.bake(obj, path, frames=(1, 30), rotation="euler")
    assert scenes.fcurve(obj, "rotation_quaternion", 0) is None
    assert obj.rotation_mode == "XYZ"
    assert len(scenes.keys(obj, "rotation_euler", 2)) == 30


def test_clear_bake_restores_the_object():
    path = scenes.bezier_curve("Path")
    obj = scenes.empty()
    obj.rotation_mode = "YZX"
    obj.location = (1.0, 2.0, 3.0)
    obj.rotation_euler = (0.1, 0.2, 0.3)
    pathglide.bake(obj, path, frames=(1, 30))
    bpy.context.scene.frame_set(15)
    assert obj.rotation_mode == "QUATERNION"
    assert pathglide.clear_bake(obj) == ["Follower"]
    assert obj.animation_data is None  # the bake made it; nothing is left in it
    assert not bpy.data.actions
    assert obj.rotation_mode == "YZX"
    np.testing.assert_allclose(obj.location, (1, 2, 3), atol=1e-6)
    np.testing.assert_allclose(obj.rotation_euler, (0.1, 0.2, 0.3), atol=1e-6)
    assert not obj.pathglide.record.is_baked
    assert pathglide.clear_bake(obj) == []  # nothing left to clear


def test_clear_bake_keeps_the_users_keys_and_action():
    path = scenes.bezier_curve("Path")
    obj = scenes.empty()
    obj.keyframe_insert("scale", frame=3)
    scenes.keyframe_location(obj, [200], [(5, 5, 5)])
    action = obj.animation_data.action
    before = curve_state(obj)
    pathglide.bake(obj, path, frames=(10, 100))
    pathglide.clear_bake(obj)
    assert obj.animation_data.action == action
    assert curve_state(obj) == before


def test_a_shared_action_is_refused():
    path = scenes.bezier_curve("Path")
    a, b = scenes.empty("A"), scenes.empty("B")
    a.keyframe_insert("scale", frame=1)
    b.animation_data_create()
    b.animation_data.action = a.animation_data.action
    if hasattr(a.animation_data, "action_slot"):
        b.animation_data.action_slot = a.animation_data.action_slot
    with pytest.raises(pathglide.BakeError, match="shares its animation"):
        pathglide.bake(a, path, frames=(1, 10))


def test_a_driver_on_a_baked_channel_is_refused():
    path = scenes.bezier_curve("Path")
    obj = scenes.empty()
    obj.driver_add("location", 2)
    with pytest.raises(pathglide.BakeError, match=r"location\[2\] of 'Follower' is driven by a driver"):
        pathglide.bake(obj, path, frames=(1, 10))


def test_constraints_and_other_rotation_keys_are_reported():
    path = scenes.bezier_curve("Path")
    obj = scenes.empty()
    obj.constraints.new("TRACK_TO")
    obj.keyframe_insert("rotation_euler", frame=1)
    warnings = pathglide.bake(obj, path, frames=(2, 10))["objects"][0]["warnings"]
    assert any("constraints that override its location or rotation: 'Track To' (Track To)" in w for w in warnings)
    assert any("keeps its keys on rotation_euler" in w for w in warnings)


def test_keys_in_another_slot_of_the_action_are_the_users():
    if not SLOTTED:
        pytest.skip("slots exist from Blender 4.4")
    path = scenes.bezier_curve("Path")
    a = scenes.empty("A")
    pathglide.bake(a, path, frames=(1, 50))
    alt = a.animation_data.action.slots.new(id_type="OBJECT", name="Alt")
    a.animation_data.action_slot = alt
    scenes.keyframe_location(a, [10, 20], [(1, 0, 0), (2, 0, 0)])
    # Re-baking elsewhere must not touch the user's keys 10 and 20 of slot "Alt".
    pathglide.bake(a, path, frames=(60, 100))
    frames = scenes.keys(a, "location", 0)[:, 0]
    assert {10.0, 20.0} <= set(frames.tolist())
    with pytest.raises(pathglide.BakeError, match="already has keys in frames 1-50"):
        pathglide.bake(a, path, frames=(1, 50))  # keys 10, 20 in the way: refused
    # Back to the first slot: Clear Bake clears the segment baked there and leaves the
    # one in slot "Alt" (keys and record) for when that slot is assigned again.
    a.animation_data.action_slot = a.animation_data.action.slots[0]
    assert pathglide.clear_bake(a) == ["A"]
    assert [s.frames for s in segments_of(a)] == ["60-100"]
    a.animation_data.action_slot = alt
    assert set(scenes.keys(a, "location", 0)[:, 0].tolist()) == {10.0, 20.0, *map(float, range(60, 101))}
    # Nothing chosen is in the slot assigned now: refused, saying where it is.
    a.animation_data.action_slot = a.animation_data.action.slots[0]
    before = scenes.fcurve_snapshot()
    with pytest.raises(InvalidParameterError, match=r"slot 'OBAlt'\) but now uses the action 'AAction' \(slot 'OBA'\)"):
        pathglide.clear_bake(a)
    assert scenes.fcurve_snapshot() == before
    a.animation_data.action_slot = alt
    assert pathglide.clear_bake(a) == ["A"] and not segments_of(a)
    assert set(scenes.keys(a, "location", 0)[:, 0].tolist()) == {10.0, 20.0}


def test_clear_bake_refuses_an_action_shared_after_the_bake():
    path = scenes.bezier_curve("Path")
    a = scenes.empty("A")
    pathglide.bake(a, path, frames=(1, 30))
    b = a.copy()  # Alt+D-like: the copy shares the action and carries the record
    bpy.context.scene.collection.objects.link(b)
    before = scenes.fcurve_snapshot()
    with pytest.raises(InvalidParameterError, match="shares its action with 'A'"):
        pathglide.clear_bake(b)
    assert scenes.fcurve_snapshot() == before


def test_clear_bake_refuses_when_the_action_was_swapped():
    path = scenes.bezier_curve("Path")
    a = scenes.empty("A")
    a.rotation_mode = "XYZ"
    pathglide.bake(a, path, frames=(1, 30))
    a.animation_data.action = bpy.data.actions.new("Mine")
    before = scenes.fcurve_snapshot()
    with pytest.raises(InvalidParameterError, match="was baked into the action 'AAction'.* now uses the action 'Mine'"):
        pathglide.clear_bake(a)
    assert scenes.fcurve_snapshot() == before and a.rotation_mode == "QUATERNION"


def test_an_action_played_by_another_object_in_the_nla_is_shared():
    path = scenes.bezier_curve("Path")
    a, b = scenes.empty("A"), scenes.empty("B")
    a.keyframe_insert("scale", frame=1)
    track = b.animation_data_create().nla_tracks.new()
    track.strips.new("Play", 1, a.animation_data.action)
    with pytest.raises(pathglide.BakeError, match="shares its animation .* with 'B'"):
        pathglide.bake(a, path, frames=(1, 20))


def test_animated_deltas_muted_curves_and_modifiers_are_refused():
    path = scenes.bezier_curve("Path")
    a = scenes.empty("A")
    a.keyframe_insert("delta_location", frame=1)
    with pytest.raises(pathglide.BakeError, match=r"animated delta transforms \(delta_location\)"):
        pathglide.bake(a, path, frames=(10, 20))
    b = scenes.empty("B")
    scenes.keyframe_location(b, [1], [(0, 0, 0)])
    scenes.fcurve(b, "location", 1).modifiers.new("NOISE")
    with pytest.raises(pathglide.BakeError, match=r"location\[1\] of 'B' has F-Curve modifiers \(Noise\)"):
        pathglide.bake(b, path, frames=(10, 20))
    c = scenes.empty("C")
    scenes.keyframe_location(c, [1], [(0, 0, 0)])
    scenes.fcurve(c, "location", 2).mute = True
    with pytest.raises(pathglide.BakeError, match=r"location\[2\] of 'C' is muted"):
        pathglide.bake(c, path, frames=(10, 20))


def test_an_euler_rebake_after_a_quaternion_bake_keeps_the_users_order():
    path = scenes.bezier_curve("Path")
    a = scenes.empty("A")
    a.rotation_mode = "ZXY"
    pathglide.bake(a, path, frames=(1, 20))
    pathglide.bake(a, path, frames=(1, 20), rotation="euler")
    assert a.rotation_mode == "ZXY"
    pathglide.clear_bake(a)
    assert a.rotation_mode == "ZXY"


def test_the_record_survives_a_renamed_action_as_a_refusal_not_a_loss():
    path = scenes.bezier_curve("Path")
    a = scenes.empty("A")
    pathglide.bake(a, path, frames=(1, 30))
    a.animation_data.action.name = "Renamed"
    # The keys are no longer recognised as Pathglide's: the bake refuses instead of guessing.
    with pytest.raises(pathglide.BakeError, match="already has keys in frames 1-30"):
        pathglide.bake(a, path, frames=(1, 30))
    assert len(scenes.keys(a, "location", 0)) == 30


def test_constraints_that_fight_the_bake_are_named():
    path = scenes.bezier_curve("Path")
    obj = scenes.empty("Follower")
    old = obj.constraints.new("FOLLOW_PATH")
    old.name, old.target = "Old Follow Path", path
    obj.constraints.new("LIMIT_SCALE")
    report = pathglide.bake(obj, path, frames=(1, 10))
    warnings = " ".join(report["objects"][0]["warnings"])
    assert "override its location or rotation: 'Old Follow Path' (Follow Path)" in warnings
    assert "To bake what its Follow Path does instead, adopt it" in warnings  # docs/paths.md
    assert "(Limit Scale); they still act on top" in warnings
    old.mute = True  # muted: it no longer fights
    warnings = " ".join(pathglide.bake(obj, path, frames=(1, 10))["objects"][0]["warnings"])
    assert "override" not in warnings
