"""A pose bone's channels from its world motion, against a forward composition written here.

The reference composes one frame at a time from Blender's rules (``BKE_pose_where_is_bone``):
``chan = T(loc) R S``; ``pose = rotscale @ chan`` with its translation ``loc_mat @ loc``;
``world = armature_world @ pose``.  It handles the Full and None scale modes for parent
poses whose axes are orthogonal (where Blender's stable orthogonalisation is plain
normalisation of the axes); every mode and sheared parents are checked against Blender
itself in tests/blender/bake/test_bones_in_blender.py.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from pathglide.core.errors import InvalidParameterError, PathglideError
from pathglide.core.motion.bones import (
    INHERIT_SCALE_MODES,
    BoneError,
    BoneRest,
    _orthogonalize_y,
    basis_from_world,
    parent_transform,
    pose_from_basis,
    world_matrices,
)


# ---------------------------------------------------------------------------- the reference
def rigid(rng, spread=3.0):
    m = np.eye(4)
    m[:3, :3] = Rotation.random(random_state=rng.integers(1 << 31)).as_matrix()
    m[:3, 3] = rng.normal(size=3) * spread
    return m


def scaled(rng, uniform):
    """A rigid transform times a positive scale (axes stay orthogonal)."""
    m = rigid(rng)
    s = np.full(3, rng.uniform(0.3, 2.5)) if uniform else rng.uniform(0.3, 2.5, 3)
    m[:3, :3] = m[:3, :3] * s
    return m


def reference_world(armature, rest, parent_rest, parent_pose, flags, loc, rot, scale):
    """World matrix of a bone, one frame, composed step by step as Blender does."""
    connected, inherit_rotation, inherit_scale, local_location = flags
    chan = np.eye(4)
    chan[:3, :3] = rot @ np.diag(scale)
    if not connected:
        chan[:3, 3] = loc
    if parent_rest is None:
        rotscale = rest
        loc_mat = rest if local_location else np.block([[np.eye(3), rest[:3, 3:]], [np.zeros((1, 3)), np.ones((1, 1))]])
    else:
        offs = np.linalg.inv(parent_rest) @ rest
        axis_lengths = np.linalg.norm(parent_pose[:3, :3], axis=0)
        if inherit_rotation and inherit_scale == "FULL":
            rotscale = parent_pose @ offs
        elif inherit_rotation:  # NONE: the parent pose's axes made unit
            unit = parent_pose.copy()
            unit[:3, :3] = parent_pose[:3, :3] / axis_lengths
            rotscale = unit @ offs
        elif inherit_scale == "FULL":  # the parent's rest, scaled by the pose's axis lengths
            r = parent_rest.copy()
            r[:3, :3] = parent_rest[:3, :3] * axis_lengths
            rotscale = r @ offs
        else:
            rotscale = parent_rest @ offs
        if not local_location:
            loc_mat = parent_pose.copy()
            loc_mat[:3, 3] = (parent_pose @ offs)[:3, 3]
        else:
            loc_mat = parent_pose @ offs
    pose = rotscale @ chan
    pose[:3, 3] = loc_mat[:3, :3] @ chan[:3, 3] + loc_mat[:3, 3]
    return armature @ pose


def make_bone(rng, flags, root=False):
    connected, inherit_rotation, inherit_scale, local_location = flags
    connected = connected and not root  # Blender connects a bone only to a parent
    parent_rest = None if root else rigid(rng)
    if root:
        rest = rigid(rng)
    elif connected:
        # The head on the parent's tail: along the parent's Y, its length away.
        rest = rigid(rng)
        rest[:3, 3] = parent_rest[:3, 3] + parent_rest[:3, 1] * rng.uniform(0.5, 2.0)
    else:
        rest = rigid(rng)
    return BoneRest("Hand", rest, parent_rest, connected, inherit_rotation, inherit_scale, local_location)


FLAGS = st.tuples(st.booleans(), st.booleans(), st.sampled_from(["FULL", "NONE"]), st.booleans())


# ---------------------------------------------------------------------------- round trips
@given(st.integers(0, 2**31), FLAGS, st.booleans(), st.booleans())
def test_the_channels_give_the_desired_world_motion(seed, flags, root, uneven_parent):
    rng = np.random.default_rng(seed)
    bone = make_bone(rng, flags, root)
    flags = (bone.use_connect, *flags[1:])
    f = 6
    armature = scaled(rng, uniform=True)
    parent = None if root else np.stack([scaled(rng, uniform=not uneven_parent) for _ in range(f)])
    scale = rng.uniform(0.5, 2.0, 3)
    q = Rotation.random(f, random_state=seed % 1000).as_matrix()
    world = np.tile(np.eye(4), (f, 1, 1))
    world[:, :3, :3] = q * rng.uniform(0.1, 5.0)  # a scale in the request is ignored
    world[:, :3, 3] = rng.normal(size=(f, 3)) * 4
    if bone.use_connect and not root:
        # A connected bone can only turn: ask for the head where it is.
        for i in range(f):
            world[i, :3, 3] = reference_world(armature, bone.matrix_local, bone.parent_matrix_local, parent[i],
                                              flags, np.zeros(3), np.eye(3), scale)[:3, 3]
    motion = basis_from_world(bone, world, armature, parent, scale)
    assert motion.uses_location == (not bone.use_connect)
    # The parent space is a similarity unless an unevenly scaled parent passes its scale on.
    expect_skew = uneven_parent and not root and bone.inherit_scale == "FULL"
    if not expect_skew:
        assert not motion.skewed
    for i in range(f):
        got = reference_world(armature, bone.matrix_local, bone.parent_matrix_local, None if root else parent[i],
                              flags, motion.locations[i], motion.rotations[i], scale)
        np.testing.assert_allclose(got[:3, 3], world[i, :3, 3], atol=1e-9)
        if not expect_skew:
            axes = got[:3, :3] / np.linalg.norm(got[:3, :3], axis=0)
            np.testing.assert_allclose(axes, q[i], atol=1e-9)
        # The basis is T R S, the bone's own scale kept.
        np.testing.assert_allclose(motion.basis[i, :3, :3], motion.rotations[i] * scale, atol=1e-12)
        np.testing.assert_allclose(motion.basis[i, :3, 3], motion.locations[i], atol=0)
    np.testing.assert_allclose(np.linalg.det(motion.rotations), 1.0, atol=1e-12)


@given(st.integers(0, 2**31), FLAGS, st.booleans())
def test_pose_from_basis_is_blenders_composition(seed, flags, root):
    rng = np.random.default_rng(seed)
    bone = make_bone(rng, flags, root)
    flags = (bone.use_connect, *flags[1:])
    f = 4
    parent = None if root else np.stack([scaled(rng, uniform=False) for _ in range(f)])
    rots = Rotation.random(f, random_state=seed % 997).as_matrix()
    locs = rng.normal(size=(f, 3))
    scale = rng.uniform(0.5, 2.0, 3)
    basis = np.tile(np.eye(4), (f, 1, 1))
    basis[:, :3, :3] = rots * scale
    basis[:, :3, 3] = locs
    pose = pose_from_basis(bone, basis, parent)
    for i in range(f):
        ref = reference_world(np.eye(4), bone.matrix_local, bone.parent_matrix_local, None if root else parent[i],
                              flags, locs[i], rots[i], scale)
        np.testing.assert_allclose(pose[i], ref, atol=1e-9)


def test_the_rest_pose_gives_the_rest_matrix():
    """With no channels and a parent at rest, the pose is the rest matrix (any flags)."""
    rng = np.random.default_rng(5)
    for mode in INHERIT_SCALE_MODES:
        for inherit_rotation in (True, False):
            for local_location in (True, False):
                bone = BoneRest("B", rigid(rng), rigid(rng), False, inherit_rotation, mode, local_location)
                pose = pose_from_basis(bone, np.eye(4)[None], bone.parent_matrix_local)
                np.testing.assert_allclose(pose[0], bone.matrix_local, atol=1e-12)


def test_a_static_parent_pose_broadcasts_over_frames():
    rng = np.random.default_rng(8)
    bone = make_bone(rng, (False, True, "FULL", True))
    parent = scaled(rng, uniform=True)
    world = np.tile(rigid(rng), (3, 1, 1))
    one = basis_from_world(bone, world, np.eye(4), parent)
    many = basis_from_world(bone, world, np.eye(4), np.stack([parent] * 3))
    np.testing.assert_allclose(one.basis, many.basis)
    assert parent_transform(bone, parent, 3).rotscale.shape == (3, 4, 4)


def test_world_matrices_from_a_sampled_motion():
    rng = np.random.default_rng(9)
    p, r = rng.normal(size=(3, 3)), Rotation.random(3, random_state=9).as_matrix()
    m = world_matrices(p, r)
    np.testing.assert_array_equal(m[:, :3, :3], r)
    np.testing.assert_array_equal(m[:, :3, 3], p)
    np.testing.assert_array_equal(m[:, 3], np.tile([0.0, 0.0, 0.0, 1.0], (3, 1)))
    with pytest.raises(InvalidParameterError, match="one row per frame each, got 3 and 2"):
        world_matrices(p, r[:2])


# ---------------------------------------------------------------------------- channels
def test_rotation_channels_are_continuous_and_match_scipy():
    rng = np.random.default_rng(2)
    bone = BoneRest("Hand", rigid(rng))
    angles = np.linspace(0.0, 6.0 * np.pi, 50)
    q = Rotation.from_rotvec(np.outer(angles, [0.3, 0.9, 0.2]) / np.linalg.norm([0.3, 0.9, 0.2])).as_matrix()
    world = np.tile(np.eye(4), (50, 1, 1))
    world[:, :3, :3] = bone.matrix_local[:3, :3] @ q  # rotations about the rest pose
    world[:, :3, 3] = bone.matrix_local[:3, 3]
    motion = basis_from_world(bone, world, np.eye(4))
    path, quat = motion.rotation_channels("QUATERNION")
    assert path == "rotation_quaternion" and quat.shape == (50, 4)
    assert (np.einsum("fi,fi->f", quat[1:], quat[:-1]) > 0).all()
    np.testing.assert_allclose(Rotation.from_quat(quat, scalar_first=True).as_matrix(), q, atol=1e-9)
    for order in ("XYZ", "ZXY"):
        path, eul = motion.rotation_channels(order)
        assert path == "rotation_euler" and eul.shape == (50, 3)
        assert np.abs(np.diff(eul, axis=0)).max() < 2.0  # no wrap-around jumps (2π)
        ref = Rotation.from_euler(order.lower(), eul[:, ["XYZ".index(c) for c in order]]).as_matrix()
        np.testing.assert_allclose(ref, q, atol=1e-9)


def test_axis_angle_is_refused_with_what_to_do():
    motion = basis_from_world(BoneRest("Hand", np.eye(4)), np.eye(4)[None], np.eye(4))
    with pytest.raises(BoneError, match=r"Bone 'Hand' uses Axis Angle.*Set the bone's rotation mode") as err:
        motion.rotation_channels("AXIS_ANGLE")
    assert err.value.parameter == "rotation_mode"
    with pytest.raises(BoneError, match="must be one of QUATERNION, XYZ"):
        motion.rotation_channels("xyz")


# ---------------------------------------------------------------------------- connected bones
def test_a_connected_bone_turns_but_cannot_move_its_head():
    rng = np.random.default_rng(11)
    flags = (True, True, "FULL", True)
    bone = make_bone(rng, flags)
    parent = scaled(rng, uniform=True)[None]
    head = reference_world(np.eye(4), bone.matrix_local, bone.parent_matrix_local, parent[0], flags,
                           np.zeros(3), np.eye(3), np.ones(3))[:3, 3]
    world = rigid(rng)[None]
    world[0, :3, 3] = head
    motion = basis_from_world(bone, world, np.eye(4), parent)
    assert not motion.uses_location
    np.testing.assert_array_equal(motion.locations, 0.0)
    world[0, :3, 3] += (0.0, 0.01, 0.0)
    with pytest.raises(BoneError, match=r"Bone 'Hand' is connected to its parent \(use_connect\).*0\.01 units.*"
                                        r"frame index 0.*Turn off Connected") as err:
        basis_from_world(bone, world, np.eye(4), parent)
    assert err.value.parameter == "use_connect"


# ---------------------------------------------------------------------------- Blender's orthogonalisation
@given(st.integers(0, 2**31), st.booleans())
def test_stable_orthogonalisation_keeps_y_and_the_volume(seed, normalize):
    rng = np.random.default_rng(seed)
    m = np.tile(np.eye(4), (5, 1, 1))
    m[:, :3, :3] = rng.normal(size=(5, 3, 3))
    m[:, :3, 3] = rng.normal(size=(5, 3))
    m = m[np.abs(np.linalg.det(m[:, :3, :3])) > 1e-2]
    out = _orthogonalize_y(m, normalize)
    y0, y1 = m[:, :3, 1], out[:, :3, 1]
    np.testing.assert_allclose(np.cross(y0, y1), 0.0, atol=1e-9)  # Y keeps its direction
    np.testing.assert_allclose(out[:, :3, 3], m[:, :3, 3])  # translation untouched
    unit = out[:, :3, :3] / np.linalg.norm(out[:, :3, :3], axis=1)[:, None, :]
    cosines = np.swapaxes(unit, 1, 2) @ unit - np.eye(3)
    # Orthogonal axes, except a shear of cosine <= 1e-4 that Blender leaves alone.
    np.testing.assert_allclose(cosines[:, 1, [0, 2]], 0.0, atol=1e-9)
    assert np.abs(cosines[:, 0, 2]).max(initial=0.0) <= 1e-4 + 1e-12
    gram = np.swapaxes(out[:, :3, :3], 1, 2) @ out[:, :3, :3]
    if normalize:
        np.testing.assert_allclose(np.diagonal(gram, axis1=1, axis2=2), 1.0, atol=1e-12)
    else:
        np.testing.assert_allclose(np.linalg.det(out[:, :3, :3]), np.linalg.det(m[:, :3, :3]), rtol=1e-9)


def test_orthogonal_axes_are_only_normalised():
    rng = np.random.default_rng(4)
    m = np.stack([scaled(rng, uniform=False) for _ in range(4)])
    out = _orthogonalize_y(m, normalize=True)
    np.testing.assert_allclose(out[:, :3, :3], m[:, :3, :3] / np.linalg.norm(m[:, :3, :3], axis=1)[:, None, :], atol=1e-12)
    np.testing.assert_allclose(_orthogonalize_y(m, normalize=False), m, atol=1e-12)


# ---------------------------------------------------------------------------- bad input
def test_bad_input_is_refused_by_name():
    rest = np.eye(4)
    with pytest.raises(BoneError, match=r"inherit_scale 'HALF'.*FULL, FIX_SHEAR") as err:
        BoneRest("Hand", rest, inherit_scale="HALF")
    assert err.value.parameter == "inherit_scale"
    with pytest.raises(InvalidParameterError, match="`matrix_local` must have shape"):
        BoneRest("Hand", np.eye(3))
    with pytest.raises(InvalidParameterError, match="`use_connect` must be True or False"):
        BoneRest("Hand", rest, use_connect=1)  # type: ignore[arg-type]
    child = BoneRest("Hand", rest, np.eye(4))
    with pytest.raises(InvalidParameterError, match="`parent_pose` .*is required"):
        basis_from_world(child, np.eye(4)[None], np.eye(4))
    with pytest.raises(InvalidParameterError, match="no parent.*`parent_pose` was given"):
        basis_from_world(BoneRest("Root", rest), np.eye(4)[None], np.eye(4), np.eye(4))
    with pytest.raises(InvalidParameterError, match=r"`armature_world` must have shape \(2, 4, 4\)"):
        basis_from_world(child, np.tile(np.eye(4), (2, 1, 1)), np.tile(np.eye(4), (3, 1, 1)), np.eye(4))
    with pytest.raises(InvalidParameterError, match="`world` has a non-finite value"):
        basis_from_world(child, np.full((1, 4, 4), np.nan), np.eye(4), np.eye(4))
    flat = np.diag([1.0, 0.0, 1.0, 1.0])
    with pytest.raises(BoneError, match="parent of bone 'Hand' is scaled to zero at frame index 0") as err:
        basis_from_world(child, np.eye(4)[None], np.eye(4), flat[None])
    assert err.value.parameter == "parent_pose"
    with pytest.raises(BoneError, match="armature object is scaled to zero"):
        basis_from_world(child, np.eye(4)[None], flat, np.eye(4))
    mirror = np.diag([-1.0, 1.0, 1.0, 1.0])
    with pytest.raises(BoneError, match=r"bone 'Hand' is mirrored.*negative scale") as err:
        basis_from_world(child, np.eye(4)[None], mirror, np.eye(4))
    assert err.value.parameter == "armature_world"
    with pytest.raises(InvalidParameterError, match="`tolerance` must be a positive distance"):
        basis_from_world(child, np.eye(4)[None], np.eye(4), np.eye(4), tolerance=0.0)
    with pytest.raises(InvalidParameterError, match=r"`scale` must have shape \(3,\) or \(1, 3\)"):
        basis_from_world(child, np.eye(4)[None], np.eye(4), np.eye(4), scale=np.ones((2, 3)))
    assert issubclass(BoneError, PathglideError)
