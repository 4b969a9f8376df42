"""Regressions found in review: every way a bake or Clear Bake could hurt the user's
animation or land off the path, each now handled or refused with a message."""

from __future__ import annotations

import bpy
import numpy as np
import pytest

import pathglide
from pathglide.addon.bake import BakeRequest, bake
from pathglide.core.errors import InvalidParameterError
from pathglide.core.requests.options import BakeOptions, read_options
from pathglide.core.timing import Constant

import scenes

SLOTTED = hasattr(bpy.types, "ActionSlot")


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
    # Back to the first slot: its baked keys are no longer what the record describes.
    a.animation_data.action_slot = a.animation_data.action.slots[0]
    before = scenes.fcurve_snapshot()
    with pytest.raises(InvalidParameterError, match=r"slot 'OBAlt'\) but now uses the action 'AAction' \(slot 'OBA'\)"):
        pathglide.clear_bake(a)
    assert scenes.fcurve_snapshot() == before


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


def test_a_curve_parent_with_path_animation():
    path = scenes.poly_curve("Path", [(0, 0, 0), (10, 0, 0), (10, 10, 0)])
    rig = scenes.poly_curve("Rig", [(0, 0, 5), (0, 4, 5)])
    rig.data.use_path = True
    rig.data.eval_time = 60.0
    child = scenes.empty("Child")
    child.parent = rig
    pathglide.bake(child, path, frames=(1, 20), timing=Constant())
    pos = scenes.world_matrices(child, [1, 10, 20])[:, :3, 3]
    np.testing.assert_allclose(pos[0], (0, 0, 0), atol=1e-5)
    np.testing.assert_allclose(pos[2], (10, 10, 0), atol=1e-5)
    # Frame 10 is 9/19 of the way along the 20-unit L: on its first leg.
    np.testing.assert_allclose(pos[1], (20 * 9 / 19, 0, 0), atol=1e-5)


def test_dependencies_on_objects_baked_in_the_same_run_are_refused():
    scenes.bezier_curve("Path")
    scenes.poly_curve("Rail", [(10, -5, 6), (10, 15, 6)])
    drone, cam, grand, child = scenes.empty("Drone"), scenes.camera("Cam"), scenes.empty("G"), scenes.empty("C")
    tip = scenes.empty("Tip")
    tip.parent = drone
    with pytest.raises(pathglide.BakeError, match="target 'Tip' is a child of 'Drone', which is baked in the same run"):
        bake([BakeRequest([drone], BakeOptions(path="Path", frames=(1, 20))),
              BakeRequest([cam], BakeOptions(path="Rail", frames=(1, 20), look_at="Tip"))])
    mid = scenes.empty("Mid")
    mid.parent, child.parent = grand, mid
    with pytest.raises(pathglide.BakeError, match="Its parent 'G' is baked in the same run"):
        bake([BakeRequest([grand], BakeOptions(path="Path", frames=(1, 20))),
              BakeRequest([child], BakeOptions(path="Rail", frames=(1, 20)))])


def test_a_target_that_fails_late_fails_its_dependents():
    scenes.bezier_curve("Path")
    scenes.poly_curve("Rail", [(10, -5, 6), (10, 15, 6)])
    drone, cam = scenes.empty("Drone"), scenes.camera("Cam")
    scenes.keyframe_location(drone, [10], [(0, 0, 0)])  # in the way: the drone is refused
    report = bake([BakeRequest([drone], BakeOptions(path="Path", frames=(1, 20))),
                   BakeRequest([cam], BakeOptions(path="Rail", frames=(1, 20), look_at="Drone"))], keep_going=True)
    assert [o.status for o in report.objects] == ["failed", "failed"]
    assert "look-at target 'Drone' could not be baked" in report.objects[1].error
    assert cam.animation_data is None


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


def test_one_bad_parent_does_not_fail_the_others():
    scenes.bezier_curve("Path")
    mesh = scenes.link(bpy.data.objects.new("M", bpy.data.meshes.new("M")))
    mesh.data.vertices.add(1)
    bad, good = scenes.empty("Bad"), scenes.empty("Good")
    bad.parent, bad.parent_type = mesh, "VERTEX"
    bad.constraints.new("COPY_SCALE")
    report = bake([BakeRequest([bad, good], BakeOptions(path="Path", frames=(1, 10)))], keep_going=True)
    assert [o.status for o in report.objects] == ["failed", "baked"]
    assert "vertex parent and constraints" in report.objects[0].error


def test_values_a_key_cannot_hold_are_refused_and_a_zero_delta_quaternion_is_compensated():
    path = scenes.bezier_curve("Path")
    parent, child = scenes.empty("P"), scenes.empty("A")
    parent.scale = (1e-38, 1e-38, 1e-38)
    child.parent = parent
    with pytest.raises(pathglide.BakeError, match="a key cannot hold"):
        pathglide.bake(child, path, frames=(1, 10))
    z, plain = scenes.empty("Z"), scenes.empty("Plain")
    z.delta_rotation_quaternion = (0, 0, 0, 0)  # Blender reads this as a half turn about X
    pathglide.bake([z, plain], path, frames=(1, 10))
    np.testing.assert_allclose(scenes.world_matrices(z, [5]), scenes.world_matrices(plain, [5]), atol=1e-6)


def test_an_euler_rebake_after_a_quaternion_bake_keeps_the_users_order():
    path = scenes.bezier_curve("Path")
    a = scenes.empty("A")
    a.rotation_mode = "ZXY"
    pathglide.bake(a, path, frames=(1, 20))
    pathglide.bake(a, path, frames=(1, 20), rotation="euler")
    assert a.rotation_mode == "ZXY"
    pathglide.clear_bake(a)
    assert a.rotation_mode == "ZXY"


def test_frames_outside_blenders_range_are_refused():
    path = scenes.bezier_curve("Path")
    with pytest.raises(InvalidParameterError, match="outside Blender's frame range"):
        pathglide.bake(scenes.empty(), path, frames=(1, 2**25))


def test_the_record_survives_a_renamed_action_as_a_refusal_not_a_loss():
    path = scenes.bezier_curve("Path")
    a = scenes.empty("A")
    pathglide.bake(a, path, frames=(1, 30))
    a.animation_data.action.name = "Renamed"
    # The keys are no longer recognised as Pathglide's: the bake refuses instead of guessing.
    with pytest.raises(pathglide.BakeError, match="already has keys in frames 1-30"):
        pathglide.bake(a, path, frames=(1, 30))
    assert len(scenes.keys(a, "location", 0)) == 30


# ------------------------------------------------------------------ orientation review (2026-12-14)
def test_objects_on_different_sources_of_one_curve_never_share_a_motion():
    """The motion cache once keyed on the curve's name: a joined bake reused spline 0's motion."""
    path = scenes.poly_curve("Two", [(0, 0, 0), (5, 0, 0)])
    scenes.add_bezier_spline(path.data, [(5, 0, 0), (5, 5, 0)], [(5, -1, 0), (5, 4, 0)], [(5, 1, 0), (5, 6, 0)])
    first, joined = scenes.empty("First"), scenes.empty("Joined")
    a, b = scenes.empty("PointsA"), scenes.empty("PointsB")
    bake([
        BakeRequest([first], BakeOptions(path="Two", spline=0, frames=(1, 10), timing=Constant())),
        BakeRequest([joined], BakeOptions(path="Two", join_splines=True, frames=(1, 10), timing=Constant())),
        BakeRequest([a], BakeOptions(path_points=((0, 0, 0), (10, 0, 0)), frames=(1, 10), timing=Constant())),
        BakeRequest([b], BakeOptions(path_points=((0, 0, 0), (0, 10, 0)), frames=(1, 10), timing=Constant())),
    ])
    end = {o.name: scenes.world_matrices(o, [10])[0][:3, 3] for o in (first, joined, a, b)}
    np.testing.assert_allclose(end["First"], (5, 0, 0), atol=1e-5)
    np.testing.assert_allclose(end["Joined"], (5, 5, 0), atol=1e-5)
    np.testing.assert_allclose(end["PointsA"], (10, 0, 0), atol=1e-5)
    np.testing.assert_allclose(end["PointsB"], (0, 10, 0), atol=1e-5)


def test_orientation_keys_given_as_rows_survive_the_panel_round_trip():
    from pathglide.addon.settings.options import settings_to_options

    path = scenes.bezier_curve("Path")
    obj = scenes.empty("Keyed")
    rows = [[1, 0, 0, 0], [40, 0, 0, 90]]
    pathglide.bake(obj, path, frames=(1, 40), orientation="keys:interp=slerp,by=frame", orientation_keys=rows)
    again = settings_to_options(obj.pathglide)
    assert again.orientation_method == "keys" and again.resolved_orientation.interp == "slerp"
    np.testing.assert_allclose(np.array(again.orientation_keys), np.array(read_options(
        {"orientation": "keys", "orientation_keys": rows}, "test").orientation_keys))
    before = scenes.world_matrices(obj, [1, 20, 40])
    bake([BakeRequest([obj], again)])  # re-bake from the panel's settings: the same motion
    np.testing.assert_allclose(scenes.world_matrices(obj, [1, 20, 40]), before, atol=1e-6)


def test_cli_takes_signed_values_and_no_abbreviated_flags(tmp_path):
    from pathglide.addon.cli import main

    scenes.bezier_curve("Path")
    scenes.camera("Cam")
    src = tmp_path / "in.blend"
    bpy.ops.wm.save_as_mainfile(filepath=str(src), copy=True)
    out = tmp_path / "out.blend"
    common = ["bake", str(src), "-o", str(out), "--path", "Path", "--object", "Cam", "--frames", "1", "10"]
    assert main(common + ["--orientation", "look-at", "--look-at", "-1,2,-3", "--up", "-Y", "--forward-axis", "-Z"]) == 0
    # The old flags must not be taken for abbreviations of the new ones.
    assert main(common + ["--forward", "-Z"]) == 2


def test_constraints_that_fight_the_bake_are_named():
    path = scenes.bezier_curve("Path")
    obj = scenes.empty("Follower")
    old = obj.constraints.new("FOLLOW_PATH")
    old.name, old.target = "Old Follow Path", path
    obj.constraints.new("LIMIT_SCALE")
    report = pathglide.bake(obj, path, frames=(1, 10))
    warnings = " ".join(report["objects"][0]["warnings"])
    assert "override its location or rotation: 'Old Follow Path' (Follow Path)" in warnings
    assert "(Limit Scale); they still act on top" in warnings
    old.mute = True  # muted: it no longer fights
    warnings = " ".join(pathglide.bake(obj, path, frames=(1, 10))["objects"][0]["warnings"])
    assert "override" not in warnings
