"""Timing in Blender: easings match Blender's own, panel settings, keys, drawn curves, fits."""

from __future__ import annotations

import json

import bpy
import numpy as np
import pytest

import pathglide
from pathglide.addon.cli import main
from pathglide.addon.settings.options import settings_to_options
from pathglide.addon.ui import timing as timing_ui
from pathglide.core.timing import Parabolic
from pathglide.core.timing.easing import KINDS, MODES, Easing
from pathglide.core.timing.plot import preview_pixels

import reference as ref
import scenes

BLENDER_MODE = {"in": "EASE_IN", "out": "EASE_OUT", "in-out": "EASE_IN_OUT"}


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("mode", MODES)
def test_easings_match_blenders_graph_editor(kind, mode):
    # Blender evaluates an F-Curve between two keys; change 1 over 40 frames makes
    # its values our normalised ones.
    obj = scenes.empty()
    obj.location = (0, 0, 0)
    obj.keyframe_insert("location", index=0, frame=1)
    obj.location = (1, 0, 0)
    obj.keyframe_insert("location", index=0, frame=41)
    fc = scenes.fcurve(obj, "location", 0)
    first = fc.keyframe_points[0]
    first.interpolation = kind.upper()
    first.easing = BLENDER_MODE[mode]
    first.back, first.amplitude, first.period = 2.2, 0.6, 8.0
    fc.update()
    frames = np.linspace(1, 41, 161)
    blender = np.array([fc.evaluate(f) for f in frames])
    ours = Easing(kind, mode, overshoot=2.2, amplitude=0.6, period=8.0 / 40).value((frames - 1) / 40)
    np.testing.assert_allclose(ours, blender, atol=2e-5)


def test_sine_cruise_bake_follows_the_formula():
    path = scenes.bezier_curve("Path")
    obj = scenes.empty()
    pathglide.bake(obj, path, frames=(1, 41), timing="sine-cruise:k1=0.25,k2=0.6")
    segs = scenes.stored_segments(path)
    length = ref.length(segs)
    t = np.array([0.1, 0.25, 0.4, 0.6, 0.9])
    pos = scenes.world_matrices(obj, (1 + 40 * t).astype(int))[:, :3, 3]
    s = np.array([ref.length(segs, 0.0, ref.closest(segs, p)[0]) for p in pos])
    f = 2 * 0.25 / np.pi + 0.35 + 2 * 0.4 / np.pi
    want = np.where(t < 0.25, (0.5 / np.pi) * (np.sin(np.pi * t / 0.5 - np.pi / 2) + 1),
                    np.where(t < 0.6, 0.5 / np.pi + t - 0.25,
                             0.5 / np.pi + 0.35 + (0.8 / np.pi) * np.sin(np.pi * (t - 0.6) / 0.8))) / f
    np.testing.assert_allclose(s / length, want, atol=1e-6)


def test_panel_settings_become_options_and_the_picture_follows():
    obj = scenes.empty()
    st = obj.pathglide
    st.timing = "PARABOLIC"
    st.timing_t1, st.timing_t2 = 0.3, 0.6
    opts = settings_to_options(st)
    assert opts.timing == Parabolic(t1=0.3, t2=0.6)
    timing_ui.preview_icon(obj)  # as the panel does when it draws
    preview = timing_ui.preview_of(obj)
    before = np.array(preview.image_pixels_float[:])
    st.timing = "BOUNCE_OUT"
    timing_ui.preview_icon(obj)
    after = np.array(preview.image_pixels_float[:])
    # Previews store 8 bits per channel.
    np.testing.assert_allclose(after, preview_pixels(timing_ui.current_timing(obj), 160, 80), atol=0.5 / 255)
    assert after.shape == (160 * 80 * 4,) and np.abs(after - before).max() > 0.1


def test_timing_presets_and_csv_keys(tmp_path):
    obj = scenes.empty()
    bpy.context.view_layer.objects.active = obj
    bpy.ops.pathglide.preset_apply(name="backs-up", kind="timing")
    assert obj.pathglide.timing_source == "KEYS"
    opts = settings_to_options(obj.pathglide)
    assert opts.timing_function().may_reverse
    csv = tmp_path / "keys.csv"
    csv.write_text("t,s,v\n0,0,0\n0.5,0.7\n1,1,0\n")
    assert bpy.ops.pathglide.timing_keys_import(filepath=str(csv), kind="DISTANCE") == {"FINISHED"}
    assert json.loads(obj.pathglide.timing_keys_json)[1][:2] == [0.5, 0.7]
    assert settings_to_options(obj.pathglide).timing_function().value(0.5) == pytest.approx(0.7)
    bad = tmp_path / "bad.csv"
    bad.write_text("t,s\n0,0\n0.5,oops\n")
    with pytest.raises(RuntimeError, match=r"bad.csv: line 3: s = 'oops' is not a number"):
        bpy.ops.pathglide.timing_keys_import(filepath=str(bad), kind="DISTANCE")
    obj.pathglide.timing_source = "FUNCTION"
    obj.pathglide.timing = "QUAD_IN"
    bpy.ops.pathglide.preset_add(label="My Quad", kind="timing")
    from pathglide.addon.settings.presets import all_presets

    assert all_presets("timing")["my-quad"].values == {"timing": "quad-in"}
    bpy.ops.pathglide.preset_remove(name="my-quad", kind="timing")
    assert "my-quad" not in all_presets("timing")


def test_a_drawn_timing_curve_drives_the_bake():
    path = scenes.poly_curve("Line", [(0, 0, 0), (10, 0, 0)])
    obj = scenes.empty()
    bpy.context.view_layer.objects.active = obj
    bpy.ops.pathglide.timing_curve_new()
    node = obj.pathglide.timing_curve.nodes[0]
    node.mapping.curves[0].points.new(0.5, 0.8)  # fast first half, slow second
    node.mapping.update()
    obj.pathglide.path = path
    obj.pathglide.use_scene_range = False
    obj.pathglide.frame_start, obj.pathglide.frame_end = 1, 21
    assert bpy.ops.pathglide.bake() == {"FINISHED"}
    x = scenes.world_matrices(obj, [11])[0, 0, 3]
    node.mapping.initialize()
    assert x == pytest.approx(10 * node.mapping.evaluate(node.mapping.curves[0], 0.5), abs=1e-3)
    assert x == pytest.approx(8.0, abs=0.05)


def test_real_units_decide_the_frame_range():
    path = scenes.poly_curve("Line", [(0, 0, 0), (12, 0, 0)])
    bpy.context.scene.render.fps = 24
    a, b, c = scenes.empty("A"), scenes.empty("B"), scenes.empty("C")
    entry = pathglide.bake(a, path, start=10, speed=2.0)["objects"][0]
    assert (entry["frame_start"], entry["frame_end"]) == (10, 10 + 144)  # 12 units at 2/s = 6 s
    assert any("At 2 units per second" in m for m in entry["info"])
    assert pathglide.bake(b, path, duration=30)["objects"][0]["frame_end"] == bpy.context.scene.frame_start + 30
    assert pathglide.bake(c, path, start=5, arrive=50)["objects"][0]["frame_end"] == 50
    with pytest.raises(pathglide.core.errors.InvalidParameterError, match="not duration and speed"):
        pathglide.bake(c, path, duration=3, speed=1.0)


def test_fit_positions_from_the_command_line(tmp_path):
    scenes.empty("Drone")
    bpy.context.scene.render.fps = 10
    src = tmp_path / "in.blend"
    bpy.ops.wm.save_as_mainfile(filepath=str(src), copy=True)
    rng = np.random.default_rng(4)
    t = np.linspace(0, 8, 400)
    track = np.stack([t, 5 * np.cos(t / 2), 5 * np.sin(t / 2), 0.5 * t], axis=1)
    track[:, 1:] += rng.normal(0, 0.02, (400, 3))
    csv = tmp_path / "track.csv"
    csv.write_text("t,x,y,z\n" + "\n".join(",".join(f"{v:.6f}" for v in row) for row in track))
    out, rep = tmp_path / "out.blend", tmp_path / "r.json"
    assert main(["bake", str(src), "-o", str(out), "--object", "Drone", "--fit-positions", str(csv),
                 "--fit-control-points", "12", "--start", "1", "--report", str(rep)]) == 0
    entry = json.loads(rep.read_text())["objects"][0]
    assert (entry["frame_start"], entry["frame_end"]) == (1, 81)  # 8 s at 10 fps
    assert any("Fitted 12 control points (order 4) to 400 positions" in m for m in entry["info"])
    bpy.ops.wm.open_mainfile(filepath=str(out))
    drone = bpy.data.objects["Drone"]
    assert "DroneFitPath" in bpy.data.objects and drone.pathglide.path.name == "DroneFitPath"
    # At each recorded time the drone is near the recorded position.
    for row in track[::50]:
        frame = 1 + row[0] * 10
        if abs(frame - round(frame)) < 1e-9:
            pos = scenes.world_matrices(drone, [int(round(frame))])[0, :3, 3]
            assert np.linalg.norm(pos - row[1:]) < 0.1


def test_fit_to_a_keyframed_empty():
    marker = scenes.empty("Marker")
    for f, loc in ((1, (0, 0, 0)), (11, (4, 1, 0)), (21, (6, 5, 1)), (31, (3, 9, 2)), (41, (0, 10, 0))):
        marker.location = loc
        marker.keyframe_insert("location", frame=f)
    bpy.context.scene.render.fps = 24
    follower = scenes.empty("Follower")
    report = pathglide.bake(follower, fit_object=marker, fit_control_points=5, start=1)
    entry = report["objects"][0]
    assert (entry["frame_start"], entry["frame_end"]) == (1, 41)
    # Five keys, five control points of a cubic: the fit passes through every key.
    for f in (1, 11, 21, 31, 41):
        np.testing.assert_allclose(scenes.world_matrices(follower, [f])[0, :3, 3],
                                   scenes.world_matrices(marker, [f])[0, :3, 3], atol=1e-4)
    with pytest.raises(pathglide.BakeError, match="has no location keys to fit to"):
        pathglide.bake(scenes.empty("Other"), fit_object=scenes.empty("Still"))


def test_three_positions_are_fitted_by_a_parabola_and_more_control_points_refused():
    rows = [[0, 0, 0, 0], [1, 1, 0, 0], [2, 2, 1, 0]]
    bpy.context.scene.render.fps = 10
    obj = scenes.empty("Few")
    entry = pathglide.bake(obj, fit_positions=rows, start=1)["objects"][0]
    assert any("has 3 positions: fitted by one polynomial of degree 2" in m for m in entry["info"])
    assert (entry["frame_start"], entry["frame_end"]) == (1, 21) and entry["fit_residual_max"] < 1e-9
    for t, x, y, z in rows:  # a parabola through three points passes through them
        np.testing.assert_allclose(scenes.world_matrices(obj, [1 + 10 * t])[0, :3, 3], (x, y, z), atol=1e-5)
    with pytest.raises(pathglide.BakeError, match="3 positions cannot fix 5 control points"):
        pathglide.bake(scenes.empty(), fit_positions=rows, fit_control_points=5)


def test_a_bake_leaves_timing_pictures_to_be_drawn_when_shown():
    # Drawing a picture per baked object cost 20 ms each (10x the bake itself).
    curve = scenes.bezier_curve("Track")
    objs = [scenes.empty(f"Many.{i}") for i in range(3)]
    pathglide.bake(objs, curve, frames=(1, 10), timing="parabolic:t1=0.2,t2=0.7")
    assert all(timing_ui.preview_of(o) is None for o in objs)
    timing_ui.preview_icon(objs[0])  # (icon ids are 0 without a window; the pixels are real)
    drawn = np.array(timing_ui.preview_of(objs[0]).image_pixels_float[:])
    want = preview_pixels(timing_ui.current_timing(objs[0]), 160, 80)
    np.testing.assert_allclose(drawn, want, atol=0.5 / 255)


def test_pictures_follow_renames_and_edits_of_the_drawn_curve():
    # Keyed by session id and compared by fingerprint: swapping two objects' names
    # must not swap their pictures, and editing the drawn curve (no property update
    # fires) must redraw it.
    a, b = scenes.empty("A"), scenes.empty("B")
    a.pathglide.timing, b.pathglide.timing = "BOUNCE_OUT", "CONSTANT"
    for o in (a, b):
        timing_ui.preview_icon(o)
    a.name, b.name = "tmp", "A"
    a.name = "B"

    def shown(o):
        timing_ui.preview_icon(o)
        return np.array(timing_ui.preview_of(o).image_pixels_float[:])

    for o in (a, b):
        np.testing.assert_allclose(shown(o), preview_pixels(timing_ui.current_timing(o), 160, 80), atol=0.5 / 255)

    bpy.context.view_layer.objects.active = a
    assert bpy.ops.pathglide.timing_curve_new() == {"FINISHED"}
    before = shown(a)
    node = a.pathglide.timing_curve.nodes[0]
    node.mapping.curves[0].points.new(0.5, 0.9)
    node.mapping.update()
    after = shown(a)
    assert np.abs(after - before).max() > 0.1
    np.testing.assert_allclose(after, preview_pixels(timing_ui.current_timing(a), 160, 80), atol=0.5 / 255)
