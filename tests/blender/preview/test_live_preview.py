"""Live Preview (addon/ui/preview.py): a change of the active object's settings or path
bakes it again; nothing else does.

Timers never run in the ``bpy`` module, so the tests call the tick the timer would
call (``preview_tick``) and check separately that Blender's depsgraph handler schedules
it.  References: the motion's closed form on the S-curve (``reference.u_at_length`` by
quad and Brent, constant timing: distance proportional to time) and a fresh bake with
the Bake button of a twin object.  Undo cannot be exercised headless (``ed.undo`` does
not poll); the argument for it is in the module's docstring.
"""

from __future__ import annotations

import bpy
import numpy as np
import pytest

import pathglide
from pathglide.addon.ui import panels, preview

import reference as ref
import scenes
from recorder import Recorder

START, END = 1, 40


def select(obj):
    for o in bpy.context.view_layer.objects:
        o.select_set(False)
    obj.select_set(True)
    bpy.context.view_layer.objects.active = obj


def follower(name: str, path: bpy.types.Object) -> bpy.types.Object:
    obj = scenes.empty(name)
    s = obj.pathglide
    s.path, s.use_scene_range, s.frame_start, s.frame_end = path, False, START, END
    s.timing = "CONSTANT"
    return obj


def location_keys(obj) -> np.ndarray:
    """Keys of location x, y, z: (frame, value) pairs, shape (3, n, 2)."""
    return np.array([scenes.keys(obj, "location", i) for i in range(3)])


def closed_form(path: bpy.types.Object, frames, start: int, end: int) -> np.ndarray:
    """Positions at frames with constant timing on the path as Blender stores it, (F, 3)."""
    segments = scenes.stored_segments(path)
    total = ref.length(segments)
    return np.array([
        ref.point(segments, ref.u_at_length(segments, total * (f - start) / (end - start))) for f in frames
    ])


def tick() -> str:
    return preview.preview_tick(bpy.context.scene, bpy.context.view_layer)


@pytest.fixture
def baked():
    """A follower on the S-curve, baked with the Bake button, active, preview on."""
    path = scenes.bezier_curve("Path")
    obj = follower("Glider", path)
    select(obj)
    assert bpy.ops.pathglide.bake() == {"FINISHED"}
    assert pathglide.live_preview(True) is True
    assert tick() == "watching"  # first sight: fingerprinted, not baked
    yield obj, path
    pathglide.live_preview(False)


def test_a_timing_change_bakes_what_the_bake_button_bakes(baked):
    obj, path = baked
    obj.pathglide.frame_end = 60
    assert tick() == "baked" and preview.STATE.bakes == 1
    keys = location_keys(obj)
    assert keys[0, -1, 0] == 60  # the new end frame
    frames = [1, 13, 30, 47, 60]
    got = np.array([[np.interp(f, keys[i, :, 0], keys[i, :, 1]) for i in range(3)] for f in frames])
    np.testing.assert_allclose(got, closed_form(path, frames, 1, 60), atol=2e-5)
    # A twin with the same settings, baked with the Bake button: the same keys.
    twin = follower("Twin", path)
    twin.pathglide.frame_end = 60
    select(twin)
    assert bpy.ops.pathglide.bake() == {"FINISHED"}
    np.testing.assert_array_equal(location_keys(twin), keys)
    # The preview made one segment, as a re-bake with the button does: no stack of bakes.
    assert len(obj.pathglide.segments) == 1


def test_moving_a_control_point_bakes_and_the_keys_follow(baked):
    obj, path = baked
    bp = path.data.splines[0].bezier_points[3]
    bp.co = (-5.0, 13.0, 1.0)
    bp.handle_left = (-5.0, 12.0, 1.0)
    # The path is active now, as when the user edits it; the follower stays watched.
    select(path)
    assert tick() == "baked"
    keys = location_keys(obj)
    np.testing.assert_allclose(keys[:, -1, 1], [-5.0, 13.0, 1.0], atol=1e-5)
    frames = [1, 20, 33, 40]
    got = np.array([[np.interp(f, keys[i, :, 0], keys[i, :, 1]) for i in range(3)] for f in frames])
    np.testing.assert_allclose(got, closed_form(path, frames, START, END), atol=2e-5)
    assert preview.status_for(bpy.context.scene, bpy.context.view_layer) == ("Glider", "")


def test_moving_the_path_object_bakes(baked):
    obj, path = baked
    path.location = (2.0, 0.0, 0.0)
    bpy.context.view_layer.update()
    assert tick() == "baked"
    np.testing.assert_allclose(location_keys(obj)[:, 0, 1], [2.0, 0.0, 0.0], atol=1e-6)


def test_no_change_bakes_nothing_not_even_after_its_own_bake(baked):
    obj, _ = baked
    before = scenes.fcurve_snapshot()
    assert tick() == "unchanged"
    assert scenes.fcurve_snapshot() == before and preview.STATE.bakes == 0
    obj.pathglide.timing = "SINE"
    assert tick() == "baked"
    after = scenes.fcurve_snapshot()
    assert after != before
    # The preview's own bake is not a change: the next ticks leave everything alone.
    bpy.context.view_layer.update()
    assert tick() == "unchanged" and tick() == "unchanged"
    assert scenes.fcurve_snapshot() == after and preview.STATE.bakes == 1
    # Scrubbing the timeline is not a change either.
    bpy.context.scene.frame_set(17)
    assert tick() == "unchanged"


def test_invalid_settings_change_nothing_and_say_so_in_the_panels_words(baked):
    obj, _ = baked
    before = scenes.fcurve_snapshot()
    s = obj.pathglide
    s.step, s.use_key_tolerance = 2, True
    assert tick() == "failed"
    watched, status = preview.status_for(bpy.context.scene, bpy.context.view_layer)
    assert watched == "Glider"
    assert "Key Every" in status and "Key Tolerance" in status and "`" not in status
    assert scenes.fcurve_snapshot() == before
    # Putting it back as it was is no change: nothing to bake, and the message goes.
    s.step, s.use_key_tolerance = 1, False
    assert tick() == "unchanged" and scenes.fcurve_snapshot() == before
    assert preview.status_for(bpy.context.scene, bpy.context.view_layer) == ("Glider", "")


def test_a_refused_bake_is_reported_and_changes_nothing(baked):
    obj, _ = baked
    scenes.keyframe_location(obj, [70.0], [(9.0, 9.0, 9.0)])  # the user's own key in the way
    before = scenes.fcurve_snapshot()
    obj.pathglide.frame_end = 80
    assert tick() == "failed"
    status = preview.status_for(bpy.context.scene, bpy.context.view_layer)[1]
    assert "already has keys" in status and "Replace Keys" in status
    assert scenes.fcurve_snapshot() == before
    assert tick() == "unchanged"  # not retried at every update, and still said
    assert "already has keys" in preview.status_for(bpy.context.scene, bpy.context.view_layer)[1]


def test_other_objects_changes_are_ignored(baked):
    obj, path = baked
    other = follower("Other", path)
    bpy.context.view_layer.update()
    before = scenes.fcurve_snapshot()
    other.pathglide.frame_end = 70
    other.location = (1.0, 2.0, 3.0)
    assert tick() == "unchanged"
    after = scenes.fcurve_snapshot()
    assert after["actions"] == before["actions"] and after["objects"]["Glider"] == before["objects"]["Glider"]
    assert after["objects"]["Other"]["action"] is None and preview.STATE.bakes == 0


def test_a_newly_active_object_is_watched_not_baked(baked):
    _, path = baked
    other = follower("Other", path)
    select(other)
    assert tick() == "watching" and scenes.keys(other, "location", 0).size == 0
    other.pathglide.frame_end = 30
    assert tick() == "baked" and scenes.keys(other, "location", 0)[-1, 0] == 30


def test_linked_objects_are_not_baked(baked, tmp_path):
    library = tmp_path / "library.blend"
    bpy.data.libraries.write(str(library), {baked[0], baked[1]})
    with bpy.data.libraries.load(str(library), link=True) as (src, dst):
        dst.objects = ["Glider"]
    linked = next(o for o in dst.objects if o is not None)
    bpy.context.scene.collection.objects.link(linked)
    select(linked)
    before = scenes.fcurve_snapshot()
    assert tick() == "failed"
    assert "linked from a library" in preview.status_for(bpy.context.scene, bpy.context.view_layer)[1]
    assert scenes.fcurve_snapshot() == before


def test_preview_off_does_nothing(baked):
    obj, _ = baked
    pathglide.live_preview(False)
    assert preview.handlers_installed() == ["load_post"]
    before = scenes.fcurve_snapshot()
    obj.pathglide.frame_end = 55
    bpy.context.view_layer.update()
    assert tick() == "off" and scenes.fcurve_snapshot() == before
    assert not bpy.app.timers.is_registered(preview._on_timer)


def test_the_depsgraph_handler_schedules_a_tick_and_writes_nothing(baked):
    obj, path = baked
    assert set(preview.handlers_installed()) == {
        "depsgraph_update_post", "undo_post", "redo_post", "load_post", "poll"
    }
    before = scenes.fcurve_snapshot()["objects"]["Glider"]
    path.location = (0.0, 0.0, 3.0)
    bpy.context.view_layer.update()  # Blender runs depsgraph_update_post here
    where = (bpy.context.scene.session_uid, bpy.context.view_layer.name)
    assert where in preview.STATE.pending and bpy.app.timers.is_registered(preview._on_timer)
    assert scenes.fcurve_snapshot()["objects"]["Glider"] == before  # the handler only scheduled
    # What the timer would do (it never runs in the bpy module).
    assert preview._on_timer() is None
    assert not preview.STATE.pending and preview.STATE.bakes == 1
    np.testing.assert_allclose(location_keys(obj)[:, 0, 1], [0.0, 0.0, 3.0], atol=1e-6)
    bpy.app.timers.unregister(preview._on_timer)


def test_a_settings_change_is_found_by_the_poll(baked):
    # Blender evaluates nothing after a change of object.pathglide: no handler hears of
    # it (the test would fail if it did and the poll were redundant), the poll does.
    obj, _ = baked
    obj.pathglide.frame_end = 50
    bpy.context.view_layer.update()
    assert not preview.STATE.pending
    assert preview._on_poll() >= preview.POLL
    assert preview.STATE.bakes == 1 and scenes.keys(obj, "location", 0)[-1, 0] == 50
    assert preview._on_poll() >= preview.POLL and preview.STATE.bakes == 1


def test_undo_and_redo_handlers_bake_the_restored_settings_once(baked):
    # Undo itself cannot run headless; this checks what its handler asks for: the next
    # tick bakes even though the fingerprint is unchanged, and only once.
    obj, _ = baked
    preview._on_undo_redo(bpy.context.scene)
    assert tick() == "baked" and tick() == "unchanged"
    assert len(obj.pathglide.segments) == 1
    # An object without a bake in the restored state (an undone first bake) stays unbaked.
    assert bpy.ops.pathglide.clear_bake() == {"FINISHED"}
    preview._on_undo_redo(bpy.context.scene)
    assert tick() == "unchanged" and scenes.keys(obj, "location", 0).size == 0


def test_the_switch_is_not_saved_and_a_reloaded_file_is_quiet(baked, tmp_path):
    obj, _ = baked
    wm = bpy.context.window_manager
    assert wm.pathglide_live_preview is True
    wm.pathglide_live_preview = False
    assert not preview.live_preview_on()
    wm.pathglide_live_preview = True
    assert preview.live_preview_on()
    path = tmp_path / "preview.blend"
    bpy.ops.wm.save_as_mainfile(filepath=str(path))
    bpy.ops.wm.open_mainfile(filepath=str(path))
    assert bpy.context.window_manager.pathglide_live_preview is False
    assert not preview.live_preview_on() and preview.handlers_installed() == ["load_post"]
    assert not preview.STATE.watches
    glider = bpy.data.objects["Glider"]
    before = scenes.fcurve_snapshot()
    glider.pathglide.frame_end = 77
    bpy.context.view_layer.update()
    assert tick() == "off" and scenes.fcurve_snapshot() == before
    # The file holds no trace of the preview.
    assert "pathglide_live_preview" not in bpy.context.window_manager.keys()


def test_unregister_removes_every_handler_and_the_timer(baked):
    _, path = baked
    path.location.x = 1.0
    bpy.context.view_layer.update()
    assert {"timer", "poll"} <= set(preview.handlers_installed())
    pathglide.unregister()
    try:
        assert preview.handlers_installed() == []
        assert not preview.live_preview_on()
        assert not hasattr(bpy.types.WindowManager, "pathglide_live_preview")
    finally:
        pathglide.register()
    assert preview.handlers_installed() == ["load_post"]


def test_the_api_checks_its_argument():
    with pytest.raises(pathglide.core.InvalidParameterError, match="`on` must be True or False"):
        pathglide.live_preview(1)  # type: ignore[arg-type]
    assert pathglide.live_preview() is False


def test_a_point_moved_in_edit_mode_of_the_path_bakes(baked):
    obj, path = baked
    select(path)
    bpy.ops.object.mode_set(mode="EDIT")
    try:
        bp = path.data.splines[0].bezier_points[0]
        bp.co = (0.5, -1.0, 0.0)
        bp.handle_right = (3.0, -1.0, 0.0)
        assert tick() == "baked"
        np.testing.assert_allclose(location_keys(obj)[:, 0, 1], [0.5, -1.0, 0.0], atol=1e-6)
    finally:
        bpy.ops.object.mode_set(mode="OBJECT")
    assert tick() == "unchanged"  # leaving Edit Mode keeps the points moved: nothing new


def test_an_animated_path_counts_by_its_keys_not_where_it_is_now(baked):
    obj, path = baked
    scenes.keyframe_location(path, [1.0, 40.0], [(0.0, 0.0, 0.0), (0.0, 0.0, 4.0)])
    assert tick() == "baked"  # the path moves now: the bake follows it
    np.testing.assert_allclose(location_keys(obj)[2, -1, 1], 4.0, atol=1e-5)  # its end lifted by 4
    for frame in (10, 25, 40):
        bpy.context.scene.frame_set(frame)  # the path is elsewhere at each frame
        assert tick() == "unchanged"
    # The keys are the input: change one.
    scenes.keyframe_location(path, [40.0], [(0.0, 0.0, 6.0)])
    assert tick() == "baked"
    np.testing.assert_allclose(location_keys(obj)[2, -1, 1], 6.0, atol=1e-5)


def test_a_deleted_watched_object_is_forgotten(baked):
    obj, path = baked
    select(path)
    assert tick() == "unchanged"  # still watching the follower while the path is active
    bpy.data.objects.remove(obj)
    assert tick() == "idle" and not preview.STATE.watches


def test_an_unexpected_error_in_the_bake_is_said_and_not_retried(baked, monkeypatch):
    obj, _ = baked

    def broken(*args, **kwargs):
        raise RuntimeError("boom")

    monkeypatch.setattr(preview, "bake", broken)
    obj.pathglide.frame_end = 66
    assert tick() == "failed"
    assert "RuntimeError: boom" in preview.status_for(bpy.context.scene, bpy.context.view_layer)[1]
    assert tick() == "unchanged" and not preview.STATE.baking


def test_the_panel_shows_the_switch_the_object_watched_and_the_error(baked):
    obj, path = baked
    log: list = []
    panels.draw_live_preview(Recorder(log), bpy.context)
    assert [(e.args[1], e.kwargs.get("icon")) for e in log if e.kind == "prop"] == [("pathglide_live_preview", "PLAY")]
    assert not [e for e in log if e.kind == "label"]  # the active object is the one watched; no error
    obj.pathglide.step, obj.pathglide.use_key_tolerance = 3, True
    select(path)
    assert tick() == "failed"
    log.clear()
    panels.draw_live_preview(Recorder(log), bpy.context)
    labels = [e.kwargs.get("text", "") for e in log if e.kind == "label"]
    assert labels[0] == "Previewing 'Glider'"
    assert "Key Every" in " ".join(labels[1:])
    pathglide.live_preview(False)
    log.clear()
    panels.draw_live_preview(Recorder(log), bpy.context)
    assert [e.kind for e in log] == ["prop"]  # off: the switch only


# ---------------------------------------------------------------------------- after the review of issue #17


def status() -> str:
    return preview.status_for(bpy.context.scene, bpy.context.view_layer)[1]


def channels(obj) -> list[str]:
    return sorted({fc.data_path for fc in scenes.all_fcurves(obj)})


def test_leaving_pose_mode_or_another_bone_is_a_new_watch_not_a_bake():
    path = scenes.bezier_curve("Path")
    arm = bpy.data.armatures.new("Rig")
    rig = bpy.data.objects.new("Rig", arm)
    bpy.context.scene.collection.objects.link(rig)
    select(rig)
    bpy.ops.object.mode_set(mode="EDIT")
    for name, x in (("Hand", 0.0), ("Foot", 2.0)):
        bone = arm.edit_bones.new(name)
        bone.head, bone.tail = (x, 0, 0), (x, 0, 1)
    bpy.ops.object.mode_set(mode="POSE")
    arm.bones.active = arm.bones["Hand"]
    s = rig.pathglide
    s.path, s.use_scene_range, s.frame_start, s.frame_end, s.timing = path, False, START, END, "CONSTANT"
    assert bpy.ops.pathglide.bake() == {"FINISHED"}
    baked_channels = channels(rig)
    assert baked_channels == ['pose.bones["Hand"].location', 'pose.bones["Hand"].rotation_quaternion']
    pathglide.live_preview(True)
    assert tick() == "watching"
    bpy.ops.object.mode_set(mode="OBJECT")  # the armature itself is now what the panel bakes
    assert tick() == "watching" and preview.STATE.bakes == 0 and channels(rig) == baked_channels
    bpy.ops.object.mode_set(mode="POSE")
    arm.bones.active = arm.bones["Foot"]
    assert tick() == "watching" and channels(rig) == baked_channels
    arm.bones.active = arm.bones["Hand"]
    assert tick() == "watching"
    s.frame_end = 50  # an edit: the bone watched is baked again, and only it
    assert tick() == "baked" and channels(rig) == baked_channels
    assert scenes.keys(rig, 'pose.bones["Hand"].location', 0)[-1][0] == 50
    # While the path is active (being edited), the bone watched before stays watched.
    select(path)
    path.location.x += 1.0
    bpy.context.view_layer.update()
    assert tick() == "baked" and channels(rig) == baked_channels


def test_undo_does_not_bake_over_hand_edited_baked_keys(baked):
    obj, _ = baked
    fc = scenes.fcurve(obj, "location", 0)
    edited = fc.keyframe_points[20].co.y + 5.0
    fc.keyframe_points[20].co.y = edited
    fc.update()
    assert tick() == "unchanged"  # the object's own keys are not an input
    preview._on_undo_redo(bpy.context.scene)  # an undo of some other step
    assert tick() == "unchanged" and preview.STATE.bakes == 0
    assert scenes.fcurve(obj, "location", 0).keyframe_points[20].co.y == pytest.approx(edited)
    assert "not baked again" in status() and "Press Bake" in status()
    obj.pathglide.frame_end = 50  # an edit of the settings still bakes (as the Bake button would)
    assert tick() == "baked" and status() == ""


def test_undo_to_a_step_with_another_active_object_bakes_that_one(baked):
    obj, path = baked
    other = follower("Other", path)
    obj.pathglide.frame_end = 50
    assert tick() == "baked"
    select(other)
    assert tick() == "watching"  # Other is watched now
    # What Ctrl-Z to the step before the selection restores: the Glider active, its
    # settings (end 50) with the keys of the bake before them (end 40).
    obj.pathglide.frame_end = END
    select(obj)
    assert bpy.ops.pathglide.bake() == {"FINISHED"}
    obj.pathglide.frame_end = 50
    preview._on_undo_redo(bpy.context.scene)
    assert tick() == "baked"
    assert scenes.keys(obj, "location", 0)[-1][0] == 50  # the keys follow the settings shown
    assert tick() == "unchanged"


def test_the_preview_never_replaces_keys_even_with_replace_keys_on():
    path = scenes.bezier_curve("Path")
    obj = follower("Glider", path)
    obj.pathglide.replace = True
    select(obj)
    assert bpy.ops.pathglide.bake() == {"FINISHED"}
    pathglide.live_preview(True)
    assert tick() == "watching"
    scenes.keyframe_location(obj, [70.0], [(9.0, 9.0, 9.0)])  # added by the user after the bake
    before = scenes.fcurve_snapshot()
    obj.pathglide.frame_end = 80
    assert tick() == "failed" and scenes.fcurve_snapshot() == before
    assert "already has keys" in status() and "never replaces keys" in status()
    assert [9.0, 9.0, 9.0] == [scenes.keys(obj, "location", i)[-1][1] for i in range(3)]


def test_a_refused_bake_is_tried_again_once_the_key_in_the_way_is_gone(baked):
    obj, _ = baked
    scenes.keyframe_location(obj, [70.0], [(9.0, 9.0, 9.0)])
    obj.pathglide.frame_end = 80
    assert tick() == "failed" and tick() == "unchanged" and "already has keys" in status()
    for i in range(3):
        fc = scenes.fcurve(obj, "location", i)
        fc.keyframe_points.remove(next(k for k in fc.keyframe_points if k.co.x == 70.0))
    assert tick() == "baked" and status() == ""
    assert scenes.keys(obj, "location", 0)[-1][0] == 80
    assert tick() == "unchanged"


def assert_bakes_what_the_bake_button_bakes():
    assert tick() == "baked"
    after = scenes.fcurve_snapshot()
    assert bpy.ops.pathglide.bake() == {"FINISHED"}
    assert scenes.fcurve_snapshot() == after


def test_the_orientation_keys_objects_keys_are_watched(baked):
    obj, _ = baked
    source = scenes.empty("KeysSource")
    for frame, z in ((1, 0.0), (40, 1.5)):
        source.rotation_euler = (0.0, 0.0, z)
        source.keyframe_insert("rotation_euler", frame=frame)
    obj.pathglide.orientation, obj.pathglide.keys_object = "KEYS", source
    assert tick() == "baked"
    before = scenes.fcurve_snapshot()
    fc = scenes.fcurve(source, "rotation_euler", 2)
    fc.keyframe_points[1].co.y = -2.0
    fc.update()
    assert_bakes_what_the_bake_button_bakes()
    assert scenes.fcurve_snapshot() != before


def test_an_up_surfaces_mesh_is_watched(baked):
    obj, _ = baked
    bpy.ops.mesh.primitive_plane_add(size=30)
    ground = bpy.context.active_object
    ground.name = "Ground"
    select(obj)
    s = obj.pathglide
    s.orientation, s.up_kind, s.up_object = "TANGENT", "SURFACE", ground
    assert tick() == "baked"
    before = scenes.fcurve_snapshot()
    ground.data.vertices[0].co.z = 8.0
    ground.data.update()
    assert_bakes_what_the_bake_button_bakes()
    assert scenes.fcurve_snapshot() != before


def test_a_curves_paths_attributes_are_watched_not_only_its_points():
    obj = follower("Glider", scenes.curves_object([(0, 0, 0), (2, 1, 0), (4, -1, 0), (6, 0, 0), (8, 2, 0)]))
    select(obj)
    assert bpy.ops.pathglide.bake() == {"FINISHED"}
    pathglide.live_preview(True)
    assert tick() == "watching"
    before = scenes.fcurve_snapshot()
    bpy.data.objects["Hair"].data.attributes["cyclic"].data[0].value = True
    assert_bakes_what_the_bake_button_bakes()
    assert scenes.fcurve_snapshot() != before


def test_a_track_file_is_read_again_only_when_it_changes(tmp_path, monkeypatch):
    import tracks

    from pathglide.core.requests.options import OPTIONS

    table = OPTIONS["fit_positions"].value
    reads = []
    real = table.from_text
    monkeypatch.setattr(table, "from_text", lambda text, name: reads.append(text) or real(text, name))
    track = tmp_path / "lake.gpx"
    track.write_text(tracks.to_gpx(tracks.ride()), encoding="utf-8")
    rider = scenes.empty("Rider")
    s = rider.pathglide
    s.fit_file, s.fit_gaps, s.step, s.use_scene_range, s.frame_start, s.frame_end = str(track), "HOLD", 50, False, 1, 120
    select(rider)
    assert bpy.ops.pathglide.bake() == {"FINISHED"}
    pathglide.live_preview(True)
    assert tick() == "watching"
    reads.clear()
    assert [tick() for _ in range(5)] == ["unchanged"] * 5 and reads == []
    track.write_text(tracks.to_gpx(tracks.ride(seed=8)), encoding="utf-8")  # re-recorded
    assert tick() == "baked" and len(reads) == 1


def test_a_removed_scene_is_forgotten_and_never_raises(baked):
    other = bpy.data.scenes.new("Other")
    layer = other.view_layers[0]
    obj, _ = baked
    other.collection.objects.link(obj)
    layer.objects.active = obj
    assert preview.preview_tick(other, layer) == "watching"
    assert len(preview.STATE.watches) == 2
    bpy.data.scenes.remove(other)
    assert preview.preview_tick(other, layer) == "idle"
    assert preview.status_for(other, layer) == ("", "")
    assert list(preview.STATE.watches) == [(bpy.context.scene.session_uid, bpy.context.view_layer.name)]
