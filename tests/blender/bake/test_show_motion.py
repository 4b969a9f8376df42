"""Show Motion in Blender: the helper object against Blender's own evaluation of the bake.

The references are independent of the picture's code: positions and axes from
``frame_set`` and ``matrix_world`` of the baked object, speeds from the sine timing's
closed form on the curve's arc length (the stored curve sampled densely in Bernstein
form), the look-at target's world position, and the viridis stops as published (hex),
undone from Blender's linear colour attribute by the sRGB transfer function written
out here.
"""

from __future__ import annotations

import bpy
import numpy as np
import pytest
from blendfiles import cli, digest, save

import pathglide
from pathglide.core.errors import InvalidParameterError

import reference as ref
import scenes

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


def test_a_marker_at_every_baked_frame_where_blender_puts_the_object_coloured_by_its_speed():
    cam, _, entry = camera_shot()
    helper = helper_of(cam)
    mesh = helper.data
    part = attribute(mesh, "part")
    co = np.empty(3 * len(mesh.vertices), np.float32)
    mesh.vertices.foreach_get("co", co)
    co = co.reshape(-1, 3)
    frames = np.arange(FRAMES[0], FRAMES[1] + 1)
    worlds = scenes.world_matrices(cam, frames)
    markers = co[part == 0].reshape(-1, 6, 3)
    assert len(markers) == len(frames)
    np.testing.assert_allclose(markers.mean(axis=1), worlds[:, :3, 3], atol=2e-5)
    # Speeds from each frame to the next: the sine timing over the curve's arc length.
    length = ref.dense_bezier(scenes.stored_segments(bpy.data.objects["Path"]))[2][-1]
    t = (frames - FRAMES[0]) / (FRAMES[1] - FRAMES[0])
    steps = np.diff(length * (1 - np.cos(np.pi * t)) / 2) * bpy.context.scene.render.fps
    speeds = np.append(steps, steps[-1])
    assert entry["max_speed"] == pytest.approx(steps.max(), rel=1e-6)
    assert helper["speed_high"] == pytest.approx(entry["max_speed"], rel=1e-12)
    assert helper["speed_low"] == pytest.approx(steps.min(), rel=1e-6)
    np.testing.assert_allclose(attribute(mesh, "speed")[part == 0][::6], speeds, rtol=1e-6)
    colours = to_srgb(attribute(mesh, "Speed", "color")[part == 0][::6, :3])
    expected = viridis((speeds - speeds.min()) / (speeds.max() - speeds.min()))
    np.testing.assert_allclose(colours, expected, atol=2e-3)
    # Sine timing: slowest at the ends (dark), fastest in the middle (light).
    assert colours[0].sum() < 0.7 and colours[len(frames) // 2].sum() > 1.8
    assert mesh.color_attributes.active_color.name == "Speed"
    assert mesh.materials[0].name == "Pathglide Motion"


def test_axes_every_n_frames_and_a_line_to_the_centre_of_interest():
    cam, target, _ = camera_shot(motion_marks=15)
    mesh = helper_of(cam).data
    part = attribute(mesh, "part")
    frame = attribute(mesh, "frame")
    co = np.empty(3 * len(mesh.vertices), np.float32)
    mesh.vertices.foreach_get("co", co)
    co = co.reshape(-1, 3)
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


def test_the_helper_is_not_rendered_and_has_a_legend_with_the_range():
    bpy.context.scene.unit_settings.system = "METRIC"
    cam, _, entry = camera_shot()
    helper = helper_of(cam)
    collection = bpy.data.collections["Pathglide Motion"]
    assert helper.users_collection == (collection,) and collection.hide_render
    labels = sorted(helper.children, key=lambda o: o.name)
    assert [o.type for o in labels] == ["FONT", "FONT"]
    fast, slow = labels
    assert fast.data.body == f"{entry['max_speed']:.3g} m/s"
    assert slow.data.body == f"{helper['speed_low']:.3g}"
    assert any(f"{entry['max_speed']:.3g} m/s" in text for text in entry["info"])


def test_it_follows_a_rebake_and_goes_with_clear_bake():
    cam, _, first = camera_shot()
    before = helper_of(cam)["speed_high"]
    (again,) = pathglide.bake(cam, "Path", frames=FRAMES, timing="constant", orientation="look-at",
                              look_at="Target", show_motion=True)["objects"]
    helper = helper_of(cam)
    assert helper_names() == {"Cam.motion", "Cam.motion fast", "Cam.motion slow"}
    assert helper["speed_high"] == pytest.approx(again["max_speed"]) and helper["speed_high"] < before
    assert len(bpy.data.meshes) == 1
    # Baked again without it: the helper goes.
    pathglide.bake(cam, "Path", frames=FRAMES, timing="constant")
    assert helper_names() == set() and not bpy.data.meshes
    pathglide.bake(cam, "Path", frames=FRAMES, show_motion=True)
    pathglide.clear_bake(cam)
    assert helper_names() == set() and not bpy.data.meshes and list(bpy.data.curves) == [bpy.data.curves["Path"]]


def test_each_segment_has_its_own_and_clearing_one_keeps_the_other():
    scenes.bezier_curve("Path")
    drone = scenes.empty("Drone")
    pathglide.bake(drone, "Path", frames=(1, 40), show_motion=True)
    pathglide.bake(drone, "Path", frames=(41, 90), show_motion=True, motion_marks=5)
    first, second = helper_of(drone, 0), helper_of(drone, 1)
    assert list(first["frames"]) == [1, 40] and list(second["frames"]) == [41, 90]
    first_name, second_name = first.name, second.name
    pathglide.clear_bake(drone, frame=10)
    assert helper_of(drone, 0).name == second_name
    assert helper_names() == {second_name, f"{second_name} fast", f"{second_name} slow"}
    assert first_name not in bpy.data.objects


def test_show_motion_on_an_unbaked_object_is_refused_and_changes_nothing():
    scenes.bezier_curve("Path")
    drone = scenes.empty("Drone")
    before = (scenes.fcurve_snapshot(), len(bpy.data.objects), len(bpy.data.collections))
    with pytest.raises(InvalidParameterError, match="'Drone' is not baked"):
        pathglide.show_motion(drone)
    bpy.context.view_layer.objects.active = drone
    assert not bpy.ops.pathglide.show_motion.poll()
    assert (scenes.fcurve_snapshot(), len(bpy.data.objects), len(bpy.data.collections)) == before
    with pytest.raises(InvalidParameterError, match="`every`"):
        pathglide.show_motion(drone, every=0)


def test_show_motion_after_a_bake_keeps_the_keys_and_hide_motion_keeps_them_too():
    scenes.bezier_curve("Path")
    drone = scenes.empty("Drone")
    pathglide.bake(drone, "Path", frames=(1, 60), timing="sine", key_tolerance=1e-3)
    keys = all_keys()
    report = pathglide.show_motion(drone, every=7)
    assert report.ok and all_keys() == keys
    assert drone.pathglide.show_motion and drone.pathglide.motion_marks == 7
    assert len(attribute(helper_of(drone).data, "part")[attribute(helper_of(drone).data, "part") == 1]) == 3 * 6 * 9
    assert pathglide.hide_motion(drone) == 1
    assert helper_names() == set() and all_keys() == keys and not drone.pathglide.show_motion
    # Baked again from its record, the segment does not bring it back.
    bpy.context.view_layer.objects.active = drone
    assert bpy.ops.pathglide.rebake_segment(segment=0) == {"FINISHED"}
    assert helper_names() == set()


def test_the_operators_from_the_panel():
    scenes.bezier_curve("Path")
    drone = scenes.empty("Drone")
    drone.pathglide.path = bpy.data.objects["Path"]
    bpy.context.view_layer.objects.active = drone
    drone.select_set(True)
    assert bpy.ops.pathglide.bake() == {"FINISHED"}
    assert not bpy.ops.pathglide.hide_motion.poll()
    assert bpy.ops.pathglide.show_motion() == {"FINISHED"}
    assert helper_names() == {"Drone.motion", "Drone.motion fast", "Drone.motion slow"}
    assert bpy.ops.pathglide.hide_motion() == {"FINISHED"} and helper_names() == set()
    drone.pathglide.show_motion = True
    assert bpy.ops.pathglide.bake() == {"FINISHED"} and "Drone.motion" in bpy.data.objects


def test_helpers_are_never_matched_by_a_pattern_nor_avoided():
    scenes.bezier_curve("Path")
    scenes.empty("Drone")
    pathglide.bake("Drone", "Path", frames=(1, 30), show_motion=True)
    report = pathglide.bake("Drone*", "Path", frames=(1, 30), show_motion=True)
    assert [o["object"] for o in report["objects"]] == ["Drone"]


def test_a_copy_of_the_object_lets_go_of_the_helper_without_removing_it():
    scenes.bezier_curve("Path")
    drone = scenes.empty("Drone")
    pathglide.bake(drone, "Path", frames=(1, 30), show_motion=True)
    copy = drone.copy()  # as Shift D copies it: its segments hold the same helper
    bpy.context.scene.collection.objects.link(copy)
    assert copy.pathglide.segments[0].motion_object == helper_of(drone)
    assert pathglide.hide_motion(copy) == 1
    assert copy.pathglide.segments[0].motion_object is None and helper_of(drone).name == "Drone.motion"
    assert pathglide.hide_motion(drone) == 1 and helper_names() == set()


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
