"""Show Motion in Blender: the helper object against Blender's own evaluation of the bake.

The references are independent of the picture's code: positions and axes from
``frame_set`` and ``matrix_world`` of the baked object, speeds from those positions
(|p(f+1) - p(f)| times the frame rate) and, for the report's figure, the sine timing's
closed form on the curve's arc length (the stored curve sampled densely in Bernstein
form), the look-at target's world position, and the viridis stops as published (hex),
undone from Blender's linear colour attribute by the sRGB transfer function written
out here.
"""

from __future__ import annotations

import json
import types

import bpy
import numpy as np
import pytest
from blendfiles import cli, digest, save

import pathglide
from pathglide.addon.ui import operators, panels
from pathglide.core.errors import InvalidParameterError

import reference as ref
import scenes
from recorder import Recorder

FRAMES = (1, 120)
VIRIDIS = np.array([[0x44, 0x01, 0x54], [0x3B, 0x52, 0x8B], [0x21, 0x91, 0x8C], [0x5E, 0xC9, 0x62],
                    [0xFD, 0xE7, 0x25]]) / 255.0


def to_srgb(linear: np.ndarray) -> np.ndarray:
    return np.where(linear <= 0.0031308, 12.92 * linear, 1.055 * np.power(np.maximum(linear, 0), 1 / 2.4) - 0.055)


def viridis(t: np.ndarray) -> np.ndarray:
    return np.stack([np.interp(t, [0, 0.25, 0.5, 0.75, 1], VIRIDIS[:, c]) for c in range(3)], axis=-1)


def attribute(mesh: bpy.types.Mesh, name: str, kind: str = "value") -> np.ndarray:
    data = mesh.attributes[name].data
    width = 4 if kind == "color" else 1
    out = np.empty(len(data) * width, np.float32)
    data.foreach_get(kind, out)
    return out.reshape(-1, width) if width > 1 else out


def camera_shot(**options):
    """A camera along the S-curve looking at a target empty, baked with Show Motion."""
    scenes.bezier_curve("Path")
    target = scenes.empty("Target")
    target.location = (4.0, 6.0, 1.0)
    cam = scenes.camera("Cam")
    (entry,) = pathglide.bake(cam, "Path", frames=FRAMES, timing="sine", orientation="look-at", look_at="Target",
                              show_motion=True, **options)["objects"]
    assert entry["status"] == "baked", entry
    return cam, target, entry


def helper_of(obj: bpy.types.Object, index: int = 0) -> bpy.types.Object:
    helper = obj.pathglide.segments[index].motion_object
    assert helper is not None
    return helper


def all_keys() -> dict:
    """Every key in the file (values, handles, interpolation) and the actions."""
    snap = scenes.fcurve_snapshot()
    return {"actions": snap["actions"], **{name: o["curves"] for name, o in snap["objects"].items()
                                           if "pathglide_motion_of" not in bpy.data.objects[name].keys()}}


def helper_names() -> set[str]:
    return {o.name for o in bpy.data.objects if "pathglide_motion_of" in o.keys()}


def vertices(mesh: bpy.types.Mesh) -> np.ndarray:
    co = np.empty(3 * len(mesh.vertices), np.float32)
    mesh.vertices.foreach_get("co", co)
    return co.reshape(-1, 3).astype(float)


def markers_of(helper: bpy.types.Object) -> np.ndarray:
    """The centres of the frame markers, (F, 3)."""
    part = attribute(helper.data, "part")
    return vertices(helper.data)[part == 0].reshape(-1, 6, 3).mean(axis=1)


def blender_speeds(obj: bpy.types.Object, frames) -> tuple[np.ndarray, np.ndarray]:
    """World positions (F, 3) at the frames and the speed from each to the next (F,), the last repeated."""
    p = scenes.world_matrices(obj, frames)[:, :3, 3]
    steps = np.linalg.norm(np.diff(p, axis=0), axis=1) * bpy.context.scene.render.fps
    return p, np.append(steps, steps[-1])


def test_a_marker_at_every_baked_frame_where_blender_puts_the_object_coloured_by_its_speed():
    cam, _, entry = camera_shot()
    helper = helper_of(cam)
    mesh = helper.data
    part = attribute(mesh, "part")
    frames = np.arange(FRAMES[0], FRAMES[1] + 1)
    positions, speeds = blender_speeds(cam, frames)
    np.testing.assert_allclose(markers_of(helper), positions, atol=2e-5)
    np.testing.assert_allclose(attribute(mesh, "speed")[part == 0][::6], speeds, rtol=1e-4, atol=1e-5)
    colours = to_srgb(attribute(mesh, "Speed", "color")[part == 0][::6, :3])
    expected = viridis((speeds - speeds.min()) / (speeds.max() - speeds.min()))
    np.testing.assert_allclose(colours, expected, atol=2e-3)
    # Sine timing: slowest at the ends (dark), fastest in the middle (light).
    assert colours[0].sum() < 0.7 and colours[len(frames) // 2].sum() > 1.8
    # The report's speeds are along the path: the sine timing's closed form on the curve's
    # arc length.  The markers' chords are a little shorter round the tight hook.
    length = ref.dense_bezier(scenes.stored_segments(bpy.data.objects["Path"]))[2][-1]
    t = (frames - FRAMES[0]) / (FRAMES[1] - FRAMES[0])
    along = np.diff(length * (1 - np.cos(np.pi * t)) / 2) * bpy.context.scene.render.fps
    assert entry["max_speed"] == pytest.approx(along.max(), rel=1e-6)
    assert helper["speed_high"] == pytest.approx(entry["max_speed"], rel=1e-2)
    assert helper["speed_high"] == pytest.approx(speeds.max(), rel=1e-4)
    assert helper["speed_low"] == pytest.approx(speeds.min(), rel=1e-3, abs=1e-5)
    assert mesh.color_attributes.active_color.name == "Speed"
    assert mesh.materials[0].name == "Pathglide Motion"


@pytest.mark.parametrize("options", [{"step": 3}, {"key_tolerance": 1e-2, "angle_tolerance": 1.0}])
def test_markers_are_where_blender_plays_keys_that_are_not_one_a_frame(options):
    scenes.bezier_curve("Path")
    drone = scenes.empty("Drone")
    pathglide.bake(drone, "Path", frames=FRAMES, timing="sine", show_motion=True, **options)
    positions, speeds = blender_speeds(drone, range(FRAMES[0], FRAMES[1] + 1))
    np.testing.assert_allclose(markers_of(helper_of(drone)), positions, atol=2e-5)
    assert helper_of(drone)["speed_high"] == pytest.approx(speeds.max(), rel=1e-4)


def test_a_blended_join_is_shown_as_blender_plays_it():
    scenes.bezier_curve("Path")
    scenes.auto_bezier_curve("Other", [(0, -3, 0), (3, 4, 2), (8, 9, 0)])
    drone = scenes.empty("Drone")
    pathglide.bake(drone, "Path", frames=(1, 40), show_motion=True)
    pathglide.bake(drone, "Other", frames=(41, 90), join="blend", blend_frames=12, show_motion=True)
    second = helper_of(drone, 1)
    positions, speeds = blender_speeds(drone, range(41, 91))
    np.testing.assert_allclose(markers_of(second), positions, atol=2e-5)
    assert second["speed_high"] == pytest.approx(speeds.max(), rel=1e-4)


def test_axes_every_n_frames_and_a_line_to_the_centre_of_interest():
    cam, target, _ = camera_shot(motion_marks=15)
    mesh = helper_of(cam).data
    part = attribute(mesh, "part")
    frame = attribute(mesh, "frame")
    co = vertices(mesh)
    marked = np.arange(FRAMES[0], FRAMES[1] + 1, 15)
    worlds = scenes.world_matrices(cam, marked)
    bars = co[part == 1].reshape(3, len(marked), 6, 3)
    np.testing.assert_array_equal(frame[part == 1].reshape(3, len(marked), 6)[0, :, 0], marked)
    for axis in range(3):
        direction = bars[axis, :, 3:].mean(axis=1) - bars[axis, :, :3].mean(axis=1)
        direction /= np.linalg.norm(direction, axis=1, keepdims=True)
        np.testing.assert_allclose(direction, worlds[:, :3, axis], atol=1e-4)
    lines = co[part == 2].reshape(-1, 6, 3)
    assert len(lines) == len(marked)
    np.testing.assert_allclose(lines[:, 3:].mean(axis=1), np.tile(target.location, (len(marked), 1)), atol=1e-5)
    # The camera looks along its -Z: the line of view is -Z of Blender's matrix.
    view = lines[:, 3:].mean(axis=1) - lines[:, :3].mean(axis=1)
    view /= np.linalg.norm(view, axis=1, keepdims=True)
    np.testing.assert_allclose(view, -worlds[:, :3, 2], atol=1e-4)


def test_the_helper_is_one_object_not_rendered_with_its_legend_in_it():
    bpy.context.scene.unit_settings.system = "METRIC"
    cam, _, entry = camera_shot()
    helper = helper_of(cam)
    collection = helper.users_collection[0]
    assert helper.users_collection == (collection,) and collection.name == "Pathglide Motion"
    assert collection.hide_render and not helper.children
    part, speed = attribute(helper.data, "part"), attribute(helper.data, "speed")
    co = vertices(helper.data)
    bar, text = co[(part == 3) & ~np.isnan(speed)], co[(part == 3) & np.isnan(speed)]
    assert len(bar) == 8 * 32 and len(text) > 100  # the colour bar, and the two labels' outlines
    assert text[:, 1].max() < bar[:, 1].min()  # the labels are under the bar
    assert helper["speed_unit"] == "m/s"
    assert any(f"{helper['speed_high']:.3g} m/s" in m for m in entry["info"])


def test_it_follows_a_rebake_and_goes_with_clear_bake():
    cam, _, first = camera_shot()
    before = helper_of(cam)["speed_high"]
    pathglide.bake(cam, "Path", frames=FRAMES, timing="constant", orientation="look-at", look_at="Target",
                   show_motion=True)
    helper = helper_of(cam)
    assert helper_names() == {"Cam.motion"} and len(bpy.data.meshes) == 1
    assert helper["speed_high"] < before
    # Baked again without it: the helper goes.
    pathglide.bake(cam, "Path", frames=FRAMES, timing="constant")
    assert helper_names() == set() and not bpy.data.meshes
    pathglide.bake(cam, "Path", frames=FRAMES, show_motion=True)
    pathglide.clear_bake(cam)
    assert helper_names() == set() and not bpy.data.meshes
    assert "Pathglide Motion" not in bpy.data.collections and "Pathglide Motion" not in bpy.data.materials


def test_a_rebake_keeps_the_collection_and_its_render_switch():
    cam, _, _ = camera_shot()
    collection = helper_of(cam).users_collection[0]
    collection.hide_render = False  # the user wants it rendered
    pathglide.bake(cam, "Path", frames=FRAMES, timing="constant", orientation="look-at", look_at="Target",
                   show_motion=True)
    assert helper_of(cam).users_collection == (collection,) and not collection.hide_render


def test_each_segment_has_its_own_and_clearing_one_keeps_the_other():
    scenes.bezier_curve("Path")
    drone = scenes.empty("Drone")
    pathglide.bake(drone, "Path", frames=(1, 40), show_motion=True)
    pathglide.bake(drone, "Path", frames=(41, 90), show_motion=True, motion_marks=5)
    first, second = helper_of(drone, 0), helper_of(drone, 1)
    assert list(first["frames"]) == [1, 40] and list(second["frames"]) == [41, 90]
    first_name, second_name = first.name, second.name
    pathglide.clear_bake(drone, frame=10)
    assert helper_of(drone, 0).name == second_name and helper_names() == {second_name}
    assert first_name not in bpy.data.objects


def test_show_motion_on_an_unbaked_object_is_refused_and_changes_nothing():
    scenes.bezier_curve("Path")
    drone = scenes.empty("Drone")
    before = (scenes.fcurve_snapshot(), len(bpy.data.objects), len(bpy.data.collections))
    with pytest.raises(InvalidParameterError, match="'Drone' is not baked") as caught:
        pathglide.show_motion(drone)
    assert caught.value.parameter == "objects"
    bpy.context.view_layer.objects.active = drone
    assert not bpy.ops.pathglide.show_motion.poll()
    assert (scenes.fcurve_snapshot(), len(bpy.data.objects), len(bpy.data.collections)) == before
    with pytest.raises(InvalidParameterError, match="`every`"):
        pathglide.show_motion(drone, every=0)


def test_show_motion_changes_no_key_and_no_setting_and_shows_the_users_edits():
    scenes.bezier_curve("Path")
    drone = scenes.empty("Drone")
    pathglide.bake(drone, "Path", frames=(1, 60), timing="sine", key_tolerance=1e-3)
    # The animator moves a key by hand after the bake.
    fc = scenes.fcurve(drone, "location", 2)
    fc.keyframe_points[3].co.y += 2.0
    fc.keyframe_points[3].handle_left.y += 2.0
    fc.keyframe_points[3].handle_right.y += 2.0
    fc.update()
    names = ("timing", "frame_start", "frame_end", "show_motion", "motion_marks")
    keys, settings = all_keys(), {k: getattr(drone.pathglide, k) for k in names}
    result = pathglide.show_motion(drone, every=7)
    assert all_keys() == keys
    assert {k: getattr(drone.pathglide, k) for k in names} == settings  # not even Show Motion's own
    (shown,) = result["helpers"]
    assert shown["name"] == "Drone.motion" and shown["object"] == "Drone" and shown["frames"] == [1, 60]
    positions, _ = blender_speeds(drone, range(1, 61))
    np.testing.assert_allclose(markers_of(helper_of(drone)), positions, atol=2e-5)  # the edit shows
    part = attribute(helper_of(drone).data, "part")
    assert (part == 1).sum() == 3 * 6 * 9
    assert pathglide.hide_motion(drone) == 1
    assert helper_names() == set() and all_keys() == keys
    assert {k: getattr(drone.pathglide, k) for k in names} == settings
    # Baked again from its record, the segment does not bring it back.
    bpy.context.view_layer.objects.active = drone
    assert bpy.ops.pathglide.rebake_segment(segment=0) == {"FINISHED"}
    assert helper_names() == set()


def test_the_centre_of_interest_is_found_again_for_a_camera_baked_before():
    cam, target, _ = camera_shot()
    pathglide.hide_motion(cam)
    target.location = (-2.0, 5.0, 0.0)  # moved since: the line goes where it is now
    pathglide.show_motion(cam, every=30)
    co, part = vertices(helper_of(cam).data), attribute(helper_of(cam).data, "part")
    ends = co[part == 2].reshape(-1, 6, 3)[:, 3:].mean(axis=1)
    np.testing.assert_allclose(ends, np.tile((-2.0, 5.0, 0.0), (4, 1)), atol=1e-5)
    # A target that is gone: the helper is made without lines, and a warning says why.
    bpy.data.objects.remove(target)
    result = pathglide.show_motion(cam, every=30)
    assert not (attribute(helper_of(cam).data, "part") == 2).any()
    assert any("no lines of view" in m and "Target" in m for m in result["messages"])


def test_the_operators_from_the_panel():
    scenes.bezier_curve("Path")
    drone = scenes.empty("Drone")
    drone.pathglide.path = bpy.data.objects["Path"]
    bpy.context.view_layer.objects.active = drone
    drone.select_set(True)
    assert bpy.ops.pathglide.bake() == {"FINISHED"}
    assert not bpy.ops.pathglide.hide_motion.poll()
    assert bpy.ops.pathglide.show_motion() == {"FINISHED"}
    assert helper_names() == {"Drone.motion"}
    assert bpy.ops.pathglide.hide_motion() == {"FINISHED"} and helper_names() == set()
    drone.pathglide.show_motion = True
    assert bpy.ops.pathglide.bake() == {"FINISHED"} and "Drone.motion" in bpy.data.objects


def test_helpers_are_never_matched_by_a_pattern_nor_avoided():
    scenes.bezier_curve("Path")
    scenes.empty("Drone")
    pathglide.bake("Drone", "Path", frames=(1, 30), show_motion=True)
    report = pathglide.bake("Drone*", "Path", frames=(1, 30), show_motion=True)
    assert [o["object"] for o in report["objects"]] == ["Drone"]
    # Named as an obstacle, it is left out with a note.
    start, goal = scenes.empty("Start"), scenes.empty("Goal")
    start.location, goal.location = (-20, 0, 0), (-20, 10, 0)
    _, route = pathglide.avoid("Start", "Goal", "Drone.motion", ground=True)
    assert route["obstacles"] == [] and any("Drone.motion" in m and "Show Motion" in m for m in route["messages"])


def test_helpers_left_by_a_deleted_object_or_unlinked_are_swept_away():
    scenes.bezier_curve("Path")
    a, b = scenes.empty("A"), scenes.empty("B")
    pathglide.bake([a], "Path", frames=(1, 30), show_motion=True)
    pathglide.bake([b], "Path", frames=(1, 30), show_motion=True)
    bpy.data.objects.remove(a)  # the baked object deleted: its helper is nobody's
    helper_b = helper_of(b)
    helper_b.users_collection[0].objects.unlink(helper_b)  # the viewport's Delete in a file with other users
    assert pathglide.show_motion(b)["helpers"][0]["name"] == "B.motion"
    assert helper_names() == {"B.motion"} and helper_of(b).users_collection


def test_each_scene_keeps_its_own_helpers():
    scenes.bezier_curve("Path")
    first = bpy.context.scene
    pathglide.bake(scenes.empty("A"), "Path", frames=(1, 30), show_motion=True)
    second = bpy.data.scenes.new("Second")
    b = bpy.data.objects.new("B", None)
    second.collection.objects.link(b)
    second.collection.objects.link(bpy.data.objects["Path"])
    pathglide.bake(b, "Path", frames=(1, 30), show_motion=True, scene=second)
    in_first = {o.name for o in first.objects if "pathglide_motion_of" in o.keys()}
    in_second = {o.name for o in second.objects if "pathglide_motion_of" in o.keys()}
    assert in_first == {"A.motion"} and in_second == {"B.motion"}


def test_a_copy_of_the_object_lets_go_of_the_helper_and_the_owner_takes_it_away():
    scenes.bezier_curve("Path")
    drone = scenes.empty("Drone")
    pathglide.bake(drone, "Path", frames=(1, 30), show_motion=True)
    copy = drone.copy()  # as Shift D copies it: its segments hold the same helper
    bpy.context.scene.collection.objects.link(copy)
    assert copy.pathglide.segments[0].motion_object == helper_of(drone)
    assert pathglide.hide_motion(copy) == 1
    assert copy.pathglide.segments[0].motion_object is None and helper_of(drone).name == "Drone.motion"
    other = drone.copy()
    bpy.context.scene.collection.objects.link(other)
    pathglide.hide_motion(drone)  # the owner lets go: the helper goes, whoever else still points at it
    assert helper_names() == set() and other.pathglide.segments[0].motion_object is None


def test_saved_reopened_and_from_the_command_line(tmp_path):
    scenes.bezier_curve("Path")
    scenes.empty("Drone")
    src = save(tmp_path, "in.blend")
    before = digest(src)
    out = tmp_path / "out.blend"
    code, text = cli("bake", str(src), "-o", str(out), "--path", "Path", "--object", "Drone", "--frames", "1", "48",
                     "--show-motion", "--motion-marks", "6")
    assert code == 0, text
    assert digest(src) == before
    bpy.ops.wm.open_mainfile(filepath=str(out))
    drone = bpy.data.objects["Drone"]
    helper = helper_of(drone)
    assert helper.name == "Drone.motion" and drone.pathglide.show_motion and drone.pathglide.motion_marks == 6
    part = attribute(helper.data, "part")
    assert (part == 0).sum() == 6 * 48 and (part == 1).sum() == 3 * 6 * 8
    pathglide.clear_bake(drone)
    assert helper_names() == set()


def test_the_show_motion_command_on_a_baked_file(tmp_path):
    scenes.bezier_curve("Path")
    scenes.empty("Drone")
    scenes.empty("Idle")
    pathglide.bake("Drone", "Path", frames=(1, 40))
    src = save(tmp_path, "baked.blend")
    before = digest(src)
    shown, report = tmp_path / "shown.blend", tmp_path / "r.json"
    code, text = cli("show-motion", str(src), "-o", str(shown), "--every", "8", "--report", str(report))
    assert code == 0, text
    assert digest(src) == before
    (entry,) = json.loads(report.read_text())["helpers"]
    assert entry["name"] == "Drone.motion" and entry["object"] == "Drone" and entry["frames"] == [1, 40]
    code, text = cli("show-motion", str(src), "-o", str(tmp_path / "x.blend"), "--object", "Idle")
    assert code == 1 and "'Idle' is not baked" in text and not (tmp_path / "x.blend").exists()
    hidden = tmp_path / "hidden.blend"
    code, text = cli("show-motion", str(shown), "-o", str(hidden), "--hide")
    assert code == 0, text
    bpy.ops.wm.open_mainfile(filepath=str(hidden))
    assert helper_names() == set() and len(scenes.keys(bpy.data.objects["Drone"], "location", 0)) == 40


def test_objects_moved_by_more_than_their_keys_are_read_as_blender_evaluates_them():
    """A constraint, an animated parent (the scene's frame loop) and a still parent with a
    parent inverse, Euler angles and keyed scale (the object's own F-Curves)."""
    scenes.bezier_curve("Path")
    carrier = scenes.empty("Carrier")
    scenes.keyframe_location(carrier, [1, 60], [(0, 0, 0), (4, 2, 1)])
    rider = scenes.empty("Rider")
    rider.parent = carrier
    stand = scenes.empty("Stand")
    stand.location, stand.rotation_euler, stand.scale = (1, -2, 0.5), (0.3, 0.2, 1.1), (1.5, 1.5, 1.5)
    bpy.context.view_layer.update()
    sitter = scenes.empty("Sitter")
    sitter.parent = stand
    sitter.matrix_parent_inverse = stand.matrix_world.inverted()
    tracked = scenes.empty("Tracked")
    pathglide.bake([rider], "Path", frames=(1, 60), show_motion=True)
    pathglide.bake([sitter], "Path", frames=(1, 60), rotation="euler", show_motion=True)
    pathglide.bake([tracked], "Path", frames=(1, 60), show_motion=True)
    sitter.scale = (1, 1, 1)
    sitter.keyframe_insert("scale", frame=1)
    sitter.scale = (2, 1, 0.5)
    sitter.keyframe_insert("scale", frame=60)
    tracked.constraints.new("LIMIT_LOCATION").use_max_x, tracked.constraints[0].max_x = True, 2.0
    pathglide.show_motion([rider, sitter, tracked], every=20)
    for obj in (rider, sitter, tracked):
        positions, speeds = blender_speeds(obj, range(1, 61))
        np.testing.assert_allclose(markers_of(helper_of(obj)), positions, atol=5e-5, err_msg=obj.name)
        axes = vertices(helper_of(obj).data)[attribute(helper_of(obj).data, "part") == 1].reshape(3, 3, 6, 3)
        worlds = scenes.world_matrices(obj, [1, 21, 41])
        for k in range(3):
            d = axes[k, :, 3:].mean(axis=1) - axes[k, :, :3].mean(axis=1)
            w = worlds[:, :3, k] / np.linalg.norm(worlds[:, :3, k], axis=1, keepdims=True)
            np.testing.assert_allclose(d / np.linalg.norm(d, axis=1, keepdims=True), w, atol=1e-4, err_msg=obj.name)
    assert markers_of(helper_of(tracked))[:, 0].max() <= 2.0 + 1e-6  # the constraint's limit, as Blender plays it


def test_an_object_blender_does_not_evaluate_is_not_shown_and_says_why():
    scenes.bezier_curve("Path")
    drone = scenes.empty("Drone")
    pathglide.bake(drone, "Path", frames=(1, 40))
    drone.constraints.new("COPY_ROTATION")  # only the scene's evaluation would tell where it is
    drone.hide_viewport = True
    result = pathglide.show_motion(drone)
    assert result["helpers"] == [] and helper_names() == set()
    assert any("'Drone' is not evaluated" in m and "hidden in the viewport" in m for m in result["messages"])
    bpy.context.view_layer.objects.active = drone
    with pytest.raises(RuntimeError, match="not evaluated"):
        bpy.ops.pathglide.show_motion()


def test_a_renamed_bone_or_owner():
    scenes.bezier_curve("Path")
    car = scenes.empty("Car")
    pathglide.bake(car, "Path", frames=(1, 30), show_motion=True)
    copy = car.copy()
    bpy.context.scene.collection.objects.link(copy)
    car.name = "Truck"  # the owner renamed: still the owner
    assert pathglide.hide_motion(copy) == 1
    assert helper_of(car).name == "Car.motion" and helper_of(car)["pathglide_motion_of"] == car
    data = bpy.data.armatures.new("Rig")
    rig = scenes.link(bpy.data.objects.new("Rig", data))
    bpy.context.view_layer.objects.active = rig
    bpy.ops.object.mode_set(mode="EDIT")
    bone = data.edit_bones.new("Hand")
    bone.head, bone.tail = (0, 0, 0), (0, 0.5, 0)
    bpy.ops.object.mode_set(mode="OBJECT")
    pathglide.bake(rig, "Path", bone="Hand", frames=(1, 30))
    rig.pose.bones["Hand"].name = "Paw"
    result = pathglide.show_motion(rig)
    assert result["helpers"] == [] and any("no bone 'Hand'" in m for m in result["messages"])


def test_a_chained_camera_shows_each_segment_with_its_lines_of_view():
    cam, target, _ = camera_shot()
    pathglide.hide_motion(cam)
    pathglide.bake(cam, "Path", frames=(FRAMES[1], FRAMES[1] + 30), orientation="look-at", look_at="Target")
    result = pathglide.show_motion(cam, every=10)  # the first segment gave its last frame to the second
    assert [h["frames"] for h in result["helpers"]] == [[1, 119], [120, 150]]
    assert not [m for m in result["messages"] if "no lines of view" in m]
    part = attribute(helper_of(cam, 0).data, "part")
    assert (part == 0).sum() == 6 * 119 and (part == 2).sum() == 6 * 12


def test_linked_objects_are_refused_and_their_helpers_left_to_their_library(tmp_path):
    scenes.bezier_curve("Path")
    pathglide.bake(scenes.empty("LibDrone"), "Path", frames=(1, 30), show_motion=True)
    library = save(tmp_path, "library.blend")
    bpy.ops.wm.read_factory_settings(use_empty=True)
    with bpy.data.libraries.load(str(library), link=True) as (source, target):
        target.objects = ["LibDrone", "LibDrone.motion"]
    for obj in target.objects:
        bpy.context.scene.collection.objects.link(obj)
    linked = bpy.data.objects["LibDrone"]
    with pytest.raises(InvalidParameterError, match="linked from a library"):
        pathglide.show_motion(linked)
    scenes.bezier_curve("Path")
    pathglide.bake(scenes.empty("Local"), "Path", frames=(1, 30), show_motion=True)  # sweeps: not the library's
    assert bpy.data.objects["LibDrone.motion"].library is not None
    assert linked.pathglide.segments[0].motion_object == bpy.data.objects["LibDrone.motion"]


def test_the_command_line_picks_baked_objects_with_a_pattern(tmp_path):
    scenes.bezier_curve("Path")
    scenes.empty("Drone")
    scenes.empty("DroneSpare")
    pathglide.bake("Drone", "Path", frames=(1, 20))
    src = save(tmp_path, "in.blend")
    code, text = cli("show-motion", str(src), "-o", str(tmp_path / "o.blend"), "--object", "Drone*")
    assert code == 0, text
    code, text = cli("show-motion", str(src), "-o", str(tmp_path / "h.blend"), "--object", "DroneSpare", "--hide")
    assert code == 1 and "'DroneSpare' is not baked" in text and not (tmp_path / "h.blend").exists()


def test_the_bake_panel_shows_the_speed_range_and_the_buttons():
    def draw() -> list:
        log: list = []
        cls = panels.VIEW3D_PT_pathglide_bake
        panel = types.SimpleNamespace(layout=Recorder(log), _layout=cls._layout, _draw_segments=cls._draw_segments)
        cls.draw(panel, bpy.context)
        return log

    scenes.bezier_curve("Path")
    drone = scenes.empty("Drone")
    pathglide.bake(drone, "Path", frames=(1, 40))
    bpy.context.view_layer.objects.active = drone
    log = draw()
    ops = [e.args[0] for e in log if e.kind == "operator"]
    assert operators.PATHGLIDE_OT_show_motion.bl_idname in ops and operators.PATHGLIDE_OT_hide_motion.bl_idname not in ops
    assert {"show_motion", "motion_marks"} <= {e.args[1] for e in log if e.kind == "prop"}
    pathglide.show_motion(drone)
    log = draw()
    labels = [e.kwargs.get("text", "") for e in log if e.kind == "label"]
    helper = helper_of(drone)
    assert f"Shown: speeds {helper['speed_low']:.3g} to {helper['speed_high']:.3g} m/s" in labels
    assert operators.PATHGLIDE_OT_hide_motion.bl_idname in [e.args[0] for e in log if e.kind == "operator"]
