"""Parented followers: baked local transforms put the object on the world-space path."""

from __future__ import annotations

import math

import bpy
import mathutils
import numpy as np
import pytest

import pathglide
from pathglide.addon.bake import BakeRequest, bake
from pathglide.core.requests.options import BakeOptions
from pathglide.core.timing import Constant

import reference as ref
import scenes


def on_path_distances(segs, positions):
    return np.array([ref.closest(segs, p)[1] for p in positions])


def unit(v):
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def test_static_parent_rotated_scaled_translated():
    path = scenes.bezier_curve("Path")
    parent = scenes.empty("Parent")
    parent.matrix_world = (
        mathutils.Matrix.Translation((3, 1, -2))
        @ mathutils.Matrix.Rotation(math.radians(70), 4, "Z")
        @ mathutils.Matrix.Scale(2.5, 4)
    )
    child = scenes.empty("Child")
    child.parent = parent
    child.matrix_parent_inverse = mathutils.Matrix.Translation((0.5, 0, 0))
    pathglide.bake(child, path, frames=(1, 21), timing="constant")
    mats = scenes.world_matrices(child, range(1, 22, 4))
    segs = scenes.stored_segments(path)
    assert on_path_distances(segs, mats[:, :3, 3]).max() < 1e-5
    # Orientation survives the parent's rotation: local +Y along the path.
    u0, _ = ref.closest(segs, mats[2, :3, 3])
    i = int(u0)
    np.testing.assert_allclose(unit(mats[2, :3, 1]), unit(ref.derivative(segs[i], u0 - i)), atol=1e-5)


def test_animated_parent():
    path = scenes.bezier_curve("Path")
    parent = scenes.empty("Parent")
    parent.rotation_mode = "XYZ"
    for f, loc, rz in ((1, (0, 0, 0), 0.0), (21, (5, -5, 3), 1.5)):
        parent.location, parent.rotation_euler = loc, (0, 0, rz)
        parent.keyframe_insert("location", frame=f)
        parent.keyframe_insert("rotation_euler", frame=f)
    child = scenes.empty("Child")
    child.parent = parent
    pathglide.bake(child, path, frames=(1, 21))
    mats = scenes.world_matrices(child, range(1, 22, 5))
    assert on_path_distances(scenes.stored_segments(path), mats[:, :3, 3]).max() < 1e-5


def test_delta_transforms_are_compensated():
    path = scenes.bezier_curve("Path")
    obj = scenes.empty()
    obj.delta_location = (1.0, 2.0, 3.0)
    obj.delta_rotation_quaternion = mathutils.Quaternion((0, 0, 1), 0.7)
    plain = scenes.empty("Plain")
    pathglide.bake([obj, plain], path, frames=(1, 21))
    frames = [1, 11, 21]
    np.testing.assert_allclose(scenes.world_matrices(obj, frames), scenes.world_matrices(plain, frames), atol=1e-5)


def test_delta_euler_rotation_is_compensated():
    path = scenes.bezier_curve("Path")
    obj = scenes.empty()
    obj.rotation_mode = "YXZ"
    obj.delta_rotation_euler = (0.3, -0.2, 1.1)
    plain = scenes.empty("Plain")
    pathglide.bake(obj, path, frames=(1, 21), rotation="euler")
    pathglide.bake(plain, path, frames=(1, 21))
    frames = [1, 11, 21]
    np.testing.assert_allclose(scenes.world_matrices(obj, frames), scenes.world_matrices(plain, frames), atol=1e-5)


def test_parent_baked_in_the_same_run_is_refused():
    path = scenes.bezier_curve("Path")
    parent, child = scenes.empty("Parent"), scenes.empty("Child")
    child.parent = parent
    try:
        pathglide.bake([parent, child], path, frames=(1, 10))
    except pathglide.BakeError as exc:
        assert "Its parent 'Parent' is baked in the same run" in str(exc)
    else:
        raise AssertionError("expected a BakeError")
    assert parent.animation_data is None and child.animation_data is None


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
