"""Baked positions lie on the true Bézier curve, and constant timing is constant speed."""

from __future__ import annotations

import math

import bpy
import mathutils
import numpy as np
import pytest

import pathglide

import reference as ref
import scenes


def baked_positions(obj, frames):
    return scenes.world_matrices(obj, frames)[:, :3, 3]


def arc_lengths_to(segments, positions):
    """Independent: distance along the reference curve to each position, and its offset."""
    out, dist = [], []
    for p in positions:
        u, d = ref.closest(segments, p)
        out.append(ref.length(segments, 0.0, u))
        dist.append(d)
    return np.array(out), np.array(dist)


def test_constant_timing_on_the_s_curve_is_exact():
    path = scenes.bezier_curve("Path")
    obj = scenes.empty()
    report = pathglide.bake(obj, path, frames=(1, 61), timing="constant")
    segs = scenes.stored_segments(path)
    length = ref.length(segs)
    (entry,) = report["objects"]
    assert entry["path_length"] == pytest.approx(length, rel=1e-10)
    frames = list(range(1, 62, 4))
    s, dist = arc_lengths_to(segs, baked_positions(obj, frames))
    assert dist.max() < 1e-6 * length  # on the curve
    np.testing.assert_allclose(s, (np.array(frames) - 1) / 60 * length, atol=1e-6 * length)  # constant speed
    assert entry["max_speed_deviation"] < 1e-6


def test_sine_timing_follows_the_ease_formula():
    path = scenes.bezier_curve("Path")
    obj = scenes.empty()
    pathglide.bake(obj, path, frames=(1, 21), timing="sine")
    segs = scenes.stored_segments(path)
    length = ref.length(segs)
    frames = [1, 4, 9, 11, 17, 21]
    s, dist = arc_lengths_to(segs, baked_positions(obj, frames))
    t = (np.array(frames) - 1) / 20
    np.testing.assert_allclose(s, (np.sin(np.pi * t - np.pi / 2) + 1) / 2 * length, atol=1e-6 * length)
    assert dist.max() < 1e-6 * length


def test_rotated_and_scaled_curve_object():
    path = scenes.bezier_curve("Path")
    path.matrix_world = (
        mathutils.Matrix.Translation((5, -3, 2))
        @ mathutils.Matrix.Rotation(math.radians(40), 4, mathutils.Vector((1, 2, 3)).normalized())
        @ mathutils.Matrix.Diagonal((2.0, 0.5, 1.5, 1.0))
    )
    obj = scenes.empty()
    report = pathglide.bake(obj, path, frames=(1, 31), timing="constant")
    segs = scenes.stored_segments(path)  # world space, transformed by Blender's matrix
    length = ref.length(segs)
    assert report["objects"][0]["path_length"] == pytest.approx(length, rel=1e-9)
    frames = list(range(1, 32, 5))
    s, dist = arc_lengths_to(segs, baked_positions(obj, frames))
    assert dist.max() < 1e-6 * length
    np.testing.assert_allclose(s, (np.array(frames) - 1) / 30 * length, atol=1e-6 * length)


def test_poly_spline_is_followed_exactly():
    pts = [(0, 0, 0), (3, 0, 0), (3, 4, 0), (3, 4, 12)]
    path = scenes.poly_curve("Poly", pts)
    obj = scenes.empty()
    report = pathglide.bake(obj, path, frames=(1, 20), timing="constant")
    assert report["objects"][0]["path_length"] == pytest.approx(19.0, rel=1e-12)
    pos = baked_positions(obj, [1, 4, 5, 20])
    # 19 units in 19 frame steps: one unit per frame.
    np.testing.assert_allclose(pos, [(0, 0, 0), (3, 0, 0), (3, 1, 0), (3, 4, 12)], atol=1e-5)


def test_cyclic_spline_includes_the_closing_segment():
    pts = np.array([(0, 0, 0), (4, 0, 0), (4, 4, 1), (0, 4, 0)], float)
    path = scenes.bezier_curve("Loop", pts, pts - (1, 0.5, 0), pts + (1, 0.5, 0), cyclic=True)
    obj = scenes.empty()
    report = pathglide.bake(obj, path, frames=(1, 41), timing="constant")
    segs = scenes.stored_segments(path)
    assert len(segs) == 4
    assert report["objects"][0]["path_length"] == pytest.approx(ref.length(segs), rel=1e-10)
    first, last = baked_positions(obj, [1, 41])
    np.testing.assert_allclose(first, last, atol=1e-5)


def test_several_splines_default_to_the_first_and_say_so():
    path = scenes.bezier_curve("Multi")
    far = ref.S_CURVE_POINTS + (50, 0, 0)
    scenes.add_bezier_spline(path.data, far, ref.S_CURVE_LEFT + (50, 0, 0), ref.S_CURVE_RIGHT + (50, 0, 0))
    obj = scenes.empty()
    report = pathglide.bake(obj, path, frames=(1, 10))
    entry = report["objects"][0]
    assert entry["spline"] == 0
    assert any("has 2 splines; following spline 0" in m for m in entry["info"])
    assert baked_positions(obj, [10])[0][0] < 10
    report = pathglide.bake(obj, path, frames=(1, 10), spline=1)
    assert report["objects"][0]["spline"] == 1 and not report["objects"][0]["info"]
    np.testing.assert_allclose(baked_positions(obj, [10])[0], far[-1], atol=1e-5)


def test_keys_are_one_per_frame_bezier_by_default_or_linear():
    path = scenes.bezier_curve("Path")
    obj = scenes.empty()
    pathglide.bake(obj, path, frames=(5, 24))
    for data_path, n in (("location", 3), ("rotation_quaternion", 4)):
        for i in range(n):
            k = scenes.keys(obj, data_path, i)
            np.testing.assert_array_equal(k[:, 0], np.arange(5, 25))
            assert all(kp.interpolation == "BEZIER" for kp in scenes.fcurve(obj, data_path, i).keyframe_points)
    assert obj.rotation_mode == "QUATERNION"
    # Handles are computed: a smooth curve through the keys, not through the origin.
    kp = scenes.fcurve(obj, "location", 0).keyframe_points[5]
    assert 9 < kp.handle_left[0] < 10 and 10 < kp.handle_right[0] < 11
    pathglide.bake(obj, path, frames=(5, 24), interpolation="linear")
    assert all(kp.interpolation == "LINEAR" for kp in scenes.fcurve(obj, "location", 0).keyframe_points)


def test_non_ascii_names_work():
    path = scenes.bezier_curve("Трасса ✈")
    obj = scenes.empty("Дрон №1")
    report = pathglide.bake(["Дрон №1"], "Трасса ✈", frames=(1, 10))
    assert report["ok"] and report["objects"][0]["object"] == "Дрон №1"
    assert obj.animation_data.action is not None and path.name == "Трасса ✈"


def test_scene_frame_range_is_the_default():
    scene = bpy.context.scene
    scene.frame_start, scene.frame_end = 3, 12
    path = scenes.bezier_curve("Path")
    obj = scenes.empty()
    entry = pathglide.bake(obj, path)["objects"][0]
    assert (entry["frame_start"], entry["frame_end"], entry["frames_written"]) == (3, 12, 10)
    assert obj.pathglide.use_scene_range


def test_glob_patterns_bake_many_objects():
    path = scenes.bezier_curve("Path")
    for i in range(5):
        scenes.empty(f"Drone.{i:03d}")
    scenes.empty("Other")
    report = pathglide.bake(["Drone*"], path, frames=(1, 10))
    assert [o["object"] for o in report["objects"]] == [f"Drone.{i:03d}" for i in range(5)]
    assert bpy.data.objects["Other"].animation_data is None


def test_a_curve_moved_by_a_script_just_before_the_bake_is_read_where_it_now_is():
    path = scenes.bezier_curve("Path")
    obj = scenes.empty()
    path.location = (10.0, 0.0, 0.0)  # no depsgraph update in between
    pathglide.bake(obj, path, frames=(1, 10))
    np.testing.assert_allclose(baked_positions(obj, [1])[0], (10.0, 0.0, 0.0), atol=1e-6)


def test_overlapping_names_in_one_request_bake_each_object_once():
    path = scenes.bezier_curve("Path")
    for i in range(3):
        scenes.empty(f"Drone.{i:03d}")
    report = pathglide.bake(["Drone*", "Drone.001", bpy.data.objects["Drone.002"]], path, frames=(1, 5))
    assert [o["object"] for o in report["objects"]] == ["Drone.000", "Drone.001", "Drone.002"]
