"""Pose bones as followers, against Blender's own pose evaluation.

A rig parented to a moving, rotated, scaled empty; a chain of three bones with rest
rolls (Root -> Mid -> Hand); Root and Mid animated with keys.  Hand's channels are
solved for a random world motion (core.motion.bones through addon.scene.bones), written
as keys in bulk at the bone's data paths, and Blender's evaluation at every frame
(``rig.matrix_world @ pose_bone.matrix`` after ``frame_set``) must put the bone's head on
the desired positions and its axes along the desired orientations to 1e-5.  A second
reference: ``Object.convert_space(pose_bone=..., from_space='WORLD', to_space='LOCAL')``
per frame.  The forward model (``pose_from_basis``) is held to Blender's pose matrices
for every inherit-scale mode, with sheared parents too.
"""

from __future__ import annotations

import bpy
import numpy as np
import pytest
from mathutils import Matrix
from scipy.spatial.transform import Rotation

from pathglide.addon import compat
from pathglide.addon.bake.keyframes import Channel, write_channels
from pathglide.addon.scene import bones
from pathglide.core.errors import InvalidParameterError
from pathglide.core.motion.bones import INHERIT_SCALE_MODES, BoneError, pose_from_basis

import scenes

FRAMES = np.arange(1, 10)
TOL = 1e-5


# ---------------------------------------------------------------------------- the scene
def rig_scene(
    connect=False, inherit_rotation=True, inherit_scale="FULL", local_location=True,
    uneven_root=False, rig_scale=(1.3, 1.3, 1.3), hand="Hand", rotation_mode="QUATERNION",
):
    """Carrier (animated empty) -> Rig (armature object) with Root -> Mid -> Hand."""
    scene = bpy.context.scene
    carrier = scenes.empty("Carrier")
    carrier.rotation_euler = (0.3, -0.2, 0.9)
    carrier.scale = (1.5, 1.5, 1.5)
    scenes.keyframe_location(carrier, [1, 9], [(2.0, -1.0, 0.5), (3.0, 0.5, 1.5)])
    data = bpy.data.armatures.new("Rig")
    rig = scenes.link(bpy.data.objects.new("Rig", data))
    rig.parent = carrier
    rig.location = (1.0, 2.0, -0.5)
    rig.rotation_euler = (0.4, 0.1, -0.6)
    rig.scale = rig_scale
    bpy.context.view_layer.objects.active = rig
    bpy.ops.object.mode_set(mode="EDIT")
    root = data.edit_bones.new("Root")
    root.head, root.tail, root.roll = (0.0, 0.0, 0.0), (0.0, 0.1, 1.0), 0.4
    mid = data.edit_bones.new("Mid")
    mid.head, mid.tail, mid.roll = (0.2, 0.1, 1.3), (0.3, 1.0, 1.8), -0.8
    mid.parent = root
    tip = data.edit_bones.new(hand)
    tip.head, tip.tail, tip.roll = (0.6, 1.2, 2.3), (1.0, 1.9, 2.4), 1.1
    tip.parent = mid
    tip.use_connect = connect
    tip.use_inherit_rotation = inherit_rotation
    tip.inherit_scale = inherit_scale
    tip.use_local_location = local_location
    bpy.ops.object.mode_set(mode="OBJECT")
    pr, pm = rig.pose.bones["Root"], rig.pose.bones["Mid"]
    pr.rotation_mode = "QUATERNION"
    pm.rotation_mode = "XYZ"
    rig.pose.bones[hand].rotation_mode = rotation_mode
    keys = {
        1: dict(rq=(1.0, 0.0, 0.0, 0.0), rl=(0.0, 0.0, 0.0), rs=(1.0, 1.6, 0.7) if uneven_root else (1.0, 1.0, 1.0),
                me=(0.0, 0.0, 0.0), ml=(0.1, -0.2, 0.3), ms=(1.2, 1.2, 1.2)),
        9: dict(rq=(0.8, 0.3, -0.4, 0.2), rl=(0.5, 0.2, -0.3), rs=(1.3, 0.8, 1.1) if uneven_root else (0.8, 0.8, 0.8),
                me=(0.7, -0.4, 1.1), ml=(-0.3, 0.4, 0.0), ms=(0.9, 0.9, 0.9)),
    }
    for f, k in keys.items():
        pr.rotation_quaternion, pr.location, pr.scale = k["rq"], k["rl"], k["rs"]
        pm.rotation_euler, pm.location, pm.scale = k["me"], k["ml"], k["ms"]
        for pb, paths in ((pr, ("rotation_quaternion", "location", "scale")), (pm, ("rotation_euler", "location", "scale"))):
            for p in paths:
                pb.keyframe_insert(p, frame=f)
    scene.frame_set(1)
    return rig


def desired_world(seed, rig, name="Hand"):
    """Random orientations and positions; for a connected bone the positions are its head's."""
    rng = np.random.default_rng(seed)
    n = len(FRAMES)
    world = np.tile(np.eye(4), (n, 1, 1))
    world[:, :3, :3] = Rotation.random(n, random_state=seed).as_matrix()
    world[:, :3, 3] = rng.normal(size=(n, 3)) * 2.0 + (3.0, 1.0, 1.0)
    pb = rig.pose.bones[name]
    if pb.bone.use_connect:
        for i, f in enumerate(FRAMES):
            bpy.context.scene.frame_set(int(f))
            world[i, :3, 3] = np.array(rig.matrix_world @ pb.parent.tail)
    return world


def bake_bone(rig, world, name="Hand"):
    """Solve and write the bone's channels in bulk at its data paths."""
    motion = bones.follow_world(bpy.context.scene, rig, name, world, FRAMES)
    pb = rig.pose.bones[name]
    paths = bones.bone_paths(name)
    data_name, values = motion.rotation_channels(pb.rotation_mode)
    channels = [Channel(paths.location, i, motion.locations[:, i]) for i in range(3)] if motion.uses_location else []
    channels += [Channel(paths.rotation(data_name), i, values[:, i]) for i in range(values.shape[1])]
    compat.ensure_action(rig, "RigAction")
    write_channels(rig, FRAMES.astype(float), channels)
    return motion


def evaluated(rig, name="Hand"):
    """World and pose matrices of the bone and its parent's pose, as Blender evaluates them."""
    scene = bpy.context.scene
    pb = rig.pose.bones[name]
    world, pose, parent, arm = [], [], [], []
    for f in FRAMES:
        scene.frame_set(int(f))
        world.append(np.array(rig.matrix_world @ pb.matrix, dtype=float))
        pose.append(np.array(pb.matrix, dtype=float))
        parent.append(np.array(pb.parent.matrix, dtype=float))
        arm.append(np.array(rig.matrix_world, dtype=float))
    return np.array(world), np.array(pose), np.array(parent), np.array(arm)


def unit_axes(m):
    return m[:, :3, :3] / np.linalg.norm(m[:, :3, :3], axis=1)[:, None, :]


def assert_follows(world, got, orientation=True):
    np.testing.assert_allclose(got[:, :3, 3], world[:, :3, 3], atol=TOL * max(1.0, np.abs(world[:, :3, 3]).max()))
    if orientation:
        np.testing.assert_allclose(unit_axes(got), world[:, :3, :3], atol=TOL)


# ---------------------------------------------------------------------------- the bone follows
FLAG_CASES = [
    (connect, inherit_rotation, scale_mode, local_location)
    for connect in (False, True)
    for inherit_rotation in (True, False)
    for scale_mode in ("FULL", "NONE")
    for local_location in (True, False)
]


@pytest.mark.parametrize(("connect", "inherit_rotation", "inherit_scale", "local_location"), FLAG_CASES)
def test_the_bone_follows_the_world_motion(connect, inherit_rotation, inherit_scale, local_location):
    rig = rig_scene(connect, inherit_rotation, inherit_scale, local_location,
                    rotation_mode="QUATERNION" if local_location else "ZXY")
    seed = FLAG_CASES.index((connect, inherit_rotation, inherit_scale, local_location))
    world = desired_world(seed, rig)
    motion = bake_bone(rig, world)
    assert not motion.skewed
    assert motion.uses_location == (not connect)
    got, pose, parent, arm = evaluated(rig)
    assert_follows(world, got)
    # The core's forward model gives Blender's whole matrix (scale included).
    np.testing.assert_allclose(arm @ pose_from_basis(bones.bone_rest(rig.pose.bones["Hand"]), motion.basis, parent), got,
                               atol=TOL * 10)
    # Blender's own inverse: convert_space from world to the bone's local space.
    pb = rig.pose.bones["Hand"]
    for i, f in enumerate(FRAMES):
        bpy.context.scene.frame_set(int(f))
        local = np.array(rig.convert_space(pose_bone=pb, matrix=Matrix(world[i].tolist()),
                                           from_space="WORLD", to_space="LOCAL"), dtype=float)
        np.testing.assert_allclose(local[:3, :3] / np.linalg.norm(local[:3, :3], axis=0), motion.rotations[i], atol=TOL)
        if not connect:
            np.testing.assert_allclose(local[:3, 3], motion.locations[i], atol=TOL * 10)


@pytest.mark.parametrize("inherit_rotation", [True, False])
@pytest.mark.parametrize("inherit_scale", INHERIT_SCALE_MODES)
def test_every_inherit_scale_mode_under_a_sheared_parent(inherit_scale, inherit_rotation):
    """Root scaled unevenly and Mid turned under it: Mid's pose is sheared.  Positions are
    exact in every mode; the forward model is Blender's to the float32 it computes in."""
    rig = rig_scene(inherit_rotation=inherit_rotation, inherit_scale=inherit_scale, uneven_root=True)
    world = desired_world(INHERIT_SCALE_MODES.index(inherit_scale), rig)
    motion = bake_bone(rig, world)
    got, pose, parent, arm = evaluated(rig)
    rest = bones.bone_rest(rig.pose.bones["Hand"])
    np.testing.assert_allclose(pose_from_basis(rest, motion.basis, parent), pose, atol=TOL * 10)
    # Modes that drop the parent's shear and uneven scale (Aligned applies it along the
    # bone's own axes; a hinge in None (Legacy) takes the rest) leave no skew; the others
    # pass the shear on, and the nearest rotation is used.
    exact_axes = inherit_scale in ("NONE", "AVERAGE", "ALIGNED") or (not inherit_rotation and inherit_scale == "NONE_LEGACY")
    assert motion.skewed == (not exact_axes)
    assert_follows(world, got, orientation=not motion.skewed)
    if motion.skewed:  # still the nearest: each axis within a few degrees
        assert np.abs(unit_axes(got) - world[:, :3, :3]).max() < 0.5


def test_a_parent_moved_by_a_constraint_is_followed_as_evaluated():
    """Mid tracks the moving Carrier: the child inherits the pose after constraints."""
    rig = rig_scene()
    track = rig.pose.bones["Mid"].constraints.new("DAMPED_TRACK")
    track.target = bpy.data.objects["Carrier"]
    world = desired_world(8, rig)
    motion = bake_bone(rig, world)
    got, _, parent, _ = evaluated(rig)
    assert not np.allclose(parent[0], parent[-1])
    assert not motion.skewed
    assert_follows(world, got)


def test_an_unevenly_scaled_armature_keeps_positions_and_says_skewed():
    rig = rig_scene(rig_scale=(1.0, 2.0, 0.5))
    world = desired_world(3, rig)
    motion = bake_bone(rig, world)
    assert motion.skewed
    got, *_ = evaluated(rig)
    assert_follows(world, got, orientation=False)


def test_a_root_bone_follows():
    rig = rig_scene()
    world = desired_world(4, rig, "Root")
    motion = bake_bone(rig, world, "Root")
    assert not motion.skewed
    scene = bpy.context.scene
    pb = rig.pose.bones["Root"]
    got = []
    for f in FRAMES:
        scene.frame_set(int(f))
        got.append(np.array(rig.matrix_world @ pb.matrix, dtype=float))
    assert_follows(world, np.array(got))


def test_escaped_names_and_the_data_paths():
    name = 'Hand "L"\\x'
    rig = rig_scene(hand=name)
    paths = bones.bone_paths(name)
    assert paths.location == 'pose.bones["Hand \\"L\\"\\\\x"].location'
    pb = rig.pose.bones[name]
    pb.location = (0.25, 0.5, 0.75)
    assert tuple(rig.path_resolve(paths.location)) == pytest.approx((0.25, 0.5, 0.75))
    for p in (paths.rotation_quaternion, paths.rotation_euler, paths.scale, paths.rotation_axis_angle):
        rig.path_resolve(p)  # every path resolves
    world = desired_world(5, rig, name)
    bake_bone(rig, world, name)
    assert compat.find_fcurve(rig, paths.location, 0) is not None
    got, *_ = evaluated(rig, name)
    assert_follows(world, got)


# ---------------------------------------------------------------------------- sampling
def test_sampling_in_one_loop_matches_stepping_by_hand_and_restores_the_frame():
    # What the bake reads for a bone, in its one frame loop (sub-frames too).
    rig = rig_scene()
    scene = bpy.context.scene
    scene.frame_set(4)
    frames = [1.0, 2.5, 6.0]
    hand = rig.pose.bones["Hand"]
    space = bones.sample_bone_space(scene, rig, hand, frames)
    assert (scene.frame_current, scene.frame_subframe) == (4, 0.0)
    for i, f in enumerate(frames):
        scene.frame_set(int(f), subframe=f - int(f))
        np.testing.assert_allclose(space.armature_world[i], np.array(rig.matrix_world), atol=1e-6)
        depsgraph = bpy.context.evaluated_depsgraph_get()
        ev = rig.evaluated_get(depsgraph).pose.bones["Mid"]
        np.testing.assert_allclose(space.parent_pose[i], np.array(ev.matrix), atol=1e-6)
    assert not np.allclose(space.parent_pose[0], space.parent_pose[1])  # the parent moves
    np.testing.assert_allclose(space.scale, np.array(hand.scale))  # the bone's own, as it is


def test_bone_rest_reads_the_flags_and_the_parent_chain():
    rig = rig_scene(connect=True, inherit_rotation=False, inherit_scale="ALIGNED", local_location=False)
    pb = rig.pose.bones["Hand"]
    rest = bones.bone_rest(pb)
    assert (rest.use_connect, rest.use_inherit_rotation, rest.inherit_scale, rest.use_local_location) == (
        True, False, "ALIGNED", False)
    np.testing.assert_allclose(rest.parent_matrix_local, np.array(rig.data.bones["Mid"].matrix_local))
    assert [b.name for b in bones.parent_chain(pb)] == ["Mid", "Root"]
    assert bones.bone_rest(rig.pose.bones["Root"]).parent_matrix_local is None


# ---------------------------------------------------------------------------- refusals
def test_a_missing_bone_suggests_the_closest_and_changes_nothing():
    rig = rig_scene()
    before = scenes.fcurve_snapshot()
    with pytest.raises(InvalidParameterError, match=r"'Rig' has no bone called 'Hnad' \(did you mean 'Hand'\?\)") as err:
        bones.follow_world(bpy.context.scene, rig, "Hnad", np.tile(np.eye(4), (len(FRAMES), 1, 1)), FRAMES)
    assert err.value.parameter == "bone"
    with pytest.raises(InvalidParameterError, match="'Carrier' is not an armature; it has no bone 'Hand'"):
        bones.find_pose_bone(bpy.data.objects["Carrier"], "Hand")
    assert scenes.fcurve_snapshot() == before


def test_a_connected_bone_off_the_path_is_refused():
    rig = rig_scene(connect=True)
    world = desired_world(6, rig)
    world[:, :3, 3] += (0.0, 0.0, 0.5)
    before = scenes.fcurve_snapshot()
    with pytest.raises(BoneError, match=r"Bone 'Hand' is connected to its parent \(use_connect\).*Turn off Connected"):
        bones.follow_world(bpy.context.scene, rig, "Hand", world, FRAMES)
    assert scenes.fcurve_snapshot() == before


def test_constraints_ik_and_rest_position_are_refused_by_name():
    rig = rig_scene()
    pb = rig.pose.bones["Hand"]
    world = desired_world(7, rig)
    scene = bpy.context.scene
    c = pb.constraints.new("COPY_LOCATION")
    with pytest.raises(BoneError, match=r"Bone 'Hand' of 'Rig' has constraints \('Copy Location'\).*Mute them") as err:
        bones.follow_world(scene, rig, "Hand", world, FRAMES)
    assert err.value.parameter == "constraints"
    c.mute = True
    bones.follow_world(scene, rig, "Hand", world, FRAMES)  # a muted constraint is fine
    # An IK constraint on Hand with a chain of 2 moves Mid too.
    ik = pb.constraints.new("IK")
    ik.target = bpy.data.objects["Carrier"]
    ik.chain_count = 2
    with pytest.raises(BoneError, match=r"Bone 'Mid' of 'Rig' is in the IK chain of 'Hand' \('IK'\)"):
        bones.check_followable(rig, rig.pose.bones["Mid"])
    bones.check_followable(rig, rig.pose.bones["Root"])  # outside the chain
    ik.mute = True
    rig.data.pose_position = "REST"
    with pytest.raises(BoneError, match=r"'Rig' shows its Rest Position.*Pose Position") as err:
        bones.follow_world(scene, rig, "Hand", world, FRAMES)
    assert err.value.parameter == "pose_position"
