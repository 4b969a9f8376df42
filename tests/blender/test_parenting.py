"""Parented followers: baked local transforms put the object on the world-space path."""

from __future__ import annotations

import math

import mathutils
import numpy as np

import pathglide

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
