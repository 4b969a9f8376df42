"""World motion to local channels: composing back with Blender's rule gives the world."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from pathglide.core.errors import InvalidParameterError
from pathglide.core.motion.local import nearest_rotation, world_to_local


def random_parent(rng, uniform=True):
    m = np.eye(4)
    scale = rng.uniform(0.2, 3.0) if uniform else np.diag(rng.uniform(0.2, 3.0, 3))
    m[:3, :3] = Rotation.random(random_state=rng.integers(1 << 31)).as_matrix() @ (scale * np.eye(3) if uniform else scale)
    m[:3, 3] = rng.normal(size=3) * 5
    return m


@given(st.integers(0, 2**31))
def test_composing_the_local_channels_gives_back_the_world(seed):
    rng = np.random.default_rng(seed)
    f = 7
    pos = rng.normal(size=(f, 3)) * 10
    rot = Rotation.random(f, random_state=seed).as_matrix()
    parent = np.stack([random_parent(rng) for _ in range(f)])
    dloc = rng.normal(size=3)
    drot = Rotation.random(random_state=seed + 1).as_matrix()
    local = world_to_local(pos, rot, parent, dloc, drot)
    assert not local.skewed
    # Blender: world = parent @ T(location + delta_location) @ (delta_rotation @ rotation) (@ scale).
    world_pos = np.einsum("fij,fj->fi", parent[:, :3, :3], local.locations + dloc) + parent[:, :3, 3]
    np.testing.assert_allclose(world_pos, pos, atol=1e-9)
    world_rot = parent[:, :3, :3] @ (drot @ local.rotations)
    world_rot /= np.linalg.norm(world_rot[:, :, 0], axis=1)[:, None, None]  # the parent's uniform scale
    np.testing.assert_allclose(world_rot, rot, atol=1e-9)
    np.testing.assert_allclose(np.linalg.det(local.rotations), 1.0, atol=1e-12)


def test_no_parent_and_no_deltas_is_the_identity():
    pos, rot = np.ones((3, 3)), np.broadcast_to(np.eye(3), (3, 3, 3))
    local = world_to_local(pos, rot)
    assert local.locations is pos and local.rotations is rot and not local.skewed


def test_non_uniform_parent_scale_is_flagged():
    rng = np.random.default_rng(3)
    parent = random_parent(rng, uniform=False)
    local = world_to_local(np.zeros((2, 3)), Rotation.random(2, random_state=4).as_matrix(), parent)
    assert local.skewed
    np.testing.assert_allclose(np.linalg.det(local.rotations), 1.0)


def test_singular_parent_is_rejected():
    parent = np.eye(4)
    parent[0, 0] = 0.0
    with pytest.raises(InvalidParameterError, match="parent space is singular"):
        world_to_local(np.zeros((1, 3)), np.eye(3)[None], parent)


def test_nearest_rotation_of_a_rotation_is_itself_and_fixes_reflections():
    r = Rotation.random(5, random_state=1).as_matrix()
    np.testing.assert_allclose(nearest_rotation(r), r, atol=1e-12)
    np.testing.assert_allclose(np.linalg.det(nearest_rotation(-r)), 1.0)
