"""Frames: local axes sent to forward and up, right-handed and orthonormal."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from pathglide.core.errors import InvalidParameterError
from pathglide.core.rotations.frames import (
    AXES,
    fill_from_neighbours,
    parse_axis,
    rotation_from_forward_up,
    runs,
)

axis_pairs = [(f, u) for f in AXES for u in AXES if AXES[f][0] != AXES[u][0]]


def unit(v):
    v = np.asarray(v, float)
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


@pytest.mark.parametrize("forward_axis, up_axis", axis_pairs)
@given(seed=st.integers(0, 2**32 - 1))
def test_axes_point_forward_and_up(forward_axis, up_axis, seed):
    rng = np.random.default_rng(seed)
    fwd = unit(rng.normal(size=(20, 3)))
    up = np.array([0.0, 0.0, 1.0])
    rot, filled = rotation_from_forward_up(fwd, up, forward_axis, up_axis)
    fi, fs = AXES[forward_axis]
    ui, us = AXES[up_axis]
    np.testing.assert_allclose(rot[:, :, fi] * fs, fwd, atol=1e-12)
    # The up axis is world up made orthogonal to forward.
    want_up = unit(up - (fwd @ up)[:, None] * fwd)
    np.testing.assert_allclose(rot[:, :, ui] * us, want_up, atol=1e-9)
    np.testing.assert_allclose(np.swapaxes(rot, 1, 2) @ rot, np.broadcast_to(np.eye(3), rot.shape), atol=1e-12)
    np.testing.assert_allclose(np.linalg.det(rot), 1.0, atol=1e-12)
    assert not filled.any()


def test_camera_convention_looks_down_minus_z_with_y_up():
    rot, _ = rotation_from_forward_up(np.array([[1.0, 0, 0]]), [0, 0, 1], "-Z", "+Y")
    np.testing.assert_allclose(rot[0] @ [0, 0, -1], [1, 0, 0], atol=1e-15)
    np.testing.assert_allclose(rot[0] @ [0, 1, 0], [0, 0, 1], atol=1e-15)


def test_forward_parallel_to_up_borrows_up_from_a_neighbour():
    fwd = unit([[1, 0, 0.1], [0, 0, 1], [0, 1, 0.1]])
    rot, filled = rotation_from_forward_up(fwd, [0, 0, 1])
    assert filled.tolist() == [False, True, False]
    assert np.all(np.isfinite(rot))
    np.testing.assert_allclose(np.linalg.det(rot), 1.0)
    np.testing.assert_allclose(rot[1][:, 1], fwd[1], atol=1e-12)


def test_all_vertical_path_still_gives_rotations():
    fwd = np.tile([0.0, 0.0, 1.0], (4, 1))
    rot, filled = rotation_from_forward_up(fwd, [0, 0, 1])
    assert filled.all() and np.all(np.isfinite(rot))
    np.testing.assert_allclose(np.linalg.det(rot), 1.0)


def test_fill_from_neighbours_and_runs():
    v = np.arange(12.0).reshape(4, 3)
    ok = np.array([False, True, False, True])
    np.testing.assert_array_equal(fill_from_neighbours(v, ok), v[[1, 1, 1, 3]])
    assert runs(np.array([1, 1, 0, 1, 0, 0, 1], bool)) == [(0, 1), (3, 3), (6, 6)]
    assert runs(np.zeros(3, bool)) == []


def test_axis_names():
    assert parse_axis("y", "forward") == (1, 1.0)
    assert parse_axis("-Z", "up") == (2, -1.0)
    with pytest.raises(InvalidParameterError, match="`up` must be one of"):
        parse_axis("W", "up")
    with pytest.raises(InvalidParameterError, match="must be different axes"):
        rotation_from_forward_up(np.array([[1.0, 0, 0]]), [0, 0, 1], "+Y", "-Y")
