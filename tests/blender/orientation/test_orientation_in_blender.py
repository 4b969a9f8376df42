"""Orientation: Follow Path-like tangent axes, the camera convention, look-at targets."""

from __future__ import annotations

import bpy
import numpy as np
import pytest

import pathglide
from pathglide.addon.bake import BakeRequest, bake
from pathglide.core.requests.options import BakeOptions
from pathglide.core.rotations.matrices import EULER_ORDERS

import reference as ref
import scenes


def unit(v):
    v = np.asarray(v, float)
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def reference_tangents(segs, positions):
    out = []
    for p in positions:
        u, _ = ref.closest(segs, p)
        i = min(int(u), len(segs) - 1)
        out.append(ref.derivative(segs[i], u - i))
    return unit(out)


FRAMES = [1, 6, 11, 16, 21]


def test_tangent_points_local_y_along_the_path_with_z_up():
    path = scenes.bezier_curve("Path")
    obj = scenes.empty()
    pathglide.bake(obj, path, frames=(1, 21), timing="constant")
    mats = scenes.world_matrices(obj, FRAMES)
    tangents = reference_tangents(scenes.stored_segments(path), mats[:, :3, 3])
    np.testing.assert_allclose(unit(mats[:, :3, 1]), tangents, atol=1e-5)
    assert np.all(mats[:, 2, 2] > 0)  # local +Z leans to world +Z
    np.testing.assert_allclose(np.einsum("fi,fi->f", mats[:, :3, 2], tangents), 0, atol=1e-5)


def test_a_camera_looks_along_minus_z_with_y_up():
    path = scenes.bezier_curve("Path")
    cam = scenes.camera()
    pathglide.bake(cam, path, frames=(1, 21), timing="constant")
    mats = scenes.world_matrices(cam, FRAMES)
    tangents = reference_tangents(scenes.stored_segments(path), mats[:, :3, 3])
    np.testing.assert_allclose(unit(-mats[:, :3, 2]), tangents, atol=1e-5)
    assert np.all(mats[:, 2, 1] > 0)  # local +Y leans to world +Z


@pytest.mark.parametrize("forward, up", [("-X", "+Z"), ("+Z", "+X"), ("-Y", "-Z")])
def test_chosen_axes(forward, up):
    path = scenes.bezier_curve("Path")
    obj = scenes.empty()
    pathglide.bake(obj, path, frames=(1, 21), forward_axis=forward, up_axis=up, timing="constant")
    mats = scenes.world_matrices(obj, FRAMES)
    tangents = reference_tangents(scenes.stored_segments(path), mats[:, :3, 3])
    fi, fs = "XYZ".index(forward[1]), 1 if forward[0] == "+" else -1
    ui, us = "XYZ".index(up[1]), 1 if up[0] == "+" else -1
    np.testing.assert_allclose(fs * unit(mats[:, :3, fi]), tangents, atol=1e-5)
    assert np.all(us * mats[:, 2, ui] > 0)


def test_look_at_a_static_object():
    path = scenes.bezier_curve("Path")
    target = scenes.empty("Target")
    target.location = (2.0, 5.0, 8.0)
    cam = scenes.camera()
    # The camera whips round as the path passes the target (over 1000°/s in 21 frames):
    # that warning is not what this test is about.
    report = pathglide.bake(cam, path, frames=(1, 21), look_at=target, turn_warning=0)
    assert report["objects"][0]["warnings"] == []
    mats = scenes.world_matrices(cam, FRAMES)
    np.testing.assert_allclose(unit(-mats[:, :3, 2]), unit(np.array(target.location) - mats[:, :3, 3]), atol=1e-5)
    assert cam.pathglide.orientation == "LOOK_AT" and cam.pathglide.look_at_object == target


def test_look_at_a_point():
    path = scenes.bezier_curve("Path")
    cam = scenes.camera()
    pathglide.bake(cam, path, frames=(1, 21), look_at=(0.0, 0.0, 20.0))
    mats = scenes.world_matrices(cam, FRAMES)
    np.testing.assert_allclose(unit(-mats[:, :3, 2]), unit(np.array([0, 0, 20.0]) - mats[:, :3, 3]), atol=1e-5)


def test_look_at_a_target_animated_by_keyframes():
    path = scenes.bezier_curve("Path")
    target = scenes.empty("Target")
    scenes.keyframe_location(target, [1, 21], [(-10, 0, 0), (10, 20, 5)])
    cam = scenes.camera()
    bpy.context.scene.frame_set(7)
    pathglide.bake(cam, path, frames=(1, 21), look_at="Target")
    assert bpy.context.scene.frame_current == 7  # the bake stepped through frames and came back
    mats = scenes.world_matrices(cam, FRAMES)
    targets = scenes.world_matrices(target, FRAMES)[:, :3, 3]
    np.testing.assert_allclose(unit(-mats[:, :3, 2]), unit(targets - mats[:, :3, 3]), atol=1e-5)


def test_look_at_a_target_baked_in_the_same_run():
    from pathglide.addon.bake import BakeRequest, bake
    from pathglide.core.requests.options import BakeOptions

    scenes.bezier_curve("Path")
    rail = scenes.poly_curve("Rail", [(10, -5, 6), (10, 15, 6)])
    flyer = scenes.empty("Flyer")
    cam = scenes.camera()
    # The camera comes first in the request list: its target must still be sampled first.
    bake([
        BakeRequest([cam], BakeOptions(path="Rail", frames=(1, 21), look_at="Flyer")),
        BakeRequest([flyer], BakeOptions(path="Path", frames=(1, 21))),
    ])
    mats = scenes.world_matrices(cam, FRAMES)
    flyer_pos = scenes.world_matrices(flyer, FRAMES)[:, :3, 3]
    np.testing.assert_allclose(unit(-mats[:, :3, 2]), unit(flyer_pos - mats[:, :3, 3]), atol=1e-5)
    assert rail.animation_data is None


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


def test_euler_output_is_continuous_and_matches_the_quaternion_bake():
    # A helix-like spiral turns the object through several full turns.
    t = np.linspace(0, 6 * np.pi, 25)
    pts = np.stack([np.cos(t) * 4, np.sin(t) * 4, t], axis=1)
    path = scenes.auto_bezier_curve("Spiral", pts)
    a, b = scenes.empty("Quat"), scenes.empty("Euler")
    b.rotation_mode = "ZXY"
    pathglide.bake(a, path, frames=(1, 200))
    pathglide.bake(b, path, frames=(1, 200), rotation="euler")
    assert b.rotation_mode == "ZXY"
    for i in range(3):
        vals = scenes.keys(b, "rotation_euler", i)[:, 1]
        assert np.abs(np.diff(vals)).max() < 0.5  # a smooth turn: no wrap-around jumps
    assert np.ptp(scenes.keys(b, "rotation_euler", 2)[:, 1]) > 4 * np.pi  # it really turns 3 times
    frames = list(range(1, 201, 13))
    np.testing.assert_allclose(scenes.world_matrices(b, frames), scenes.world_matrices(a, frames), atol=2e-5)


def test_quaternion_keys_stay_in_one_hemisphere():
    t = np.linspace(0, 4 * np.pi, 30)
    path = scenes.poly_curve("Spiral", np.stack([np.cos(t) * 3, np.sin(t) * 3, t * 0.2], axis=1))
    obj = scenes.empty()
    pathglide.bake(obj, path, frames=(1, 150))
    q = np.stack([scenes.keys(obj, "rotation_quaternion", i)[:, 1] for i in range(4)], axis=1)
    assert np.all(np.einsum("ij,ij->i", q[1:], q[:-1]) > 0)
    np.testing.assert_allclose(np.linalg.norm(q, axis=1), 1.0, atol=1e-6)


@pytest.mark.parametrize("order", EULER_ORDERS)
def test_euler_orders_match_blender_rotation(order):
    path = scenes.bezier_curve("Path")
    a, b = scenes.empty("Quat"), scenes.empty("Euler")
    b.rotation_mode = order
    pathglide.bake(a, path, frames=(1, 30))
    pathglide.bake(b, path, frames=(1, 30), rotation="euler")
    np.testing.assert_allclose(scenes.world_matrices(b, [1, 15, 30]), scenes.world_matrices(a, [1, 15, 30]), atol=2e-5)
