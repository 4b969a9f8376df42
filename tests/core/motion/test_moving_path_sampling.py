"""A moving path (``sample(..., path_motion=M)``): followed where it is at each frame.

References are closed forms: a straight path ``a + s (b - a)`` carried by a known
rigid motion ``M_f = [R_f | t_f]`` (rotation about a tilted axis, translation), so
the world position is ``R_f (a + s(t) (b - a)) + t_f`` and the world tangent
``R_f (b - a) / |b - a|``; with world up, the up axis is world +Z made orthogonal to
that tangent.  Where no closed form is at hand (Frenet, rmf, look-ahead), the moving
bake is compared with the still one under a motion that keeps world up (a turn about
Z): it must be the still motion, turned and moved.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from pathglide.core.arclength import ArcLength
from pathglide.core.errors import InvalidParameterError
from pathglide.core.motion.sampling import MotionSpec, sample
from pathglide.core.orientation import Orientation, OrientationInputs
from pathglide.core.orientation.space import RIGID_TOLERANCE, inputs_in_space, non_rigid, rigid_motion
from pathglide.core.paths.bezier import BezierPath
from pathglide.core.timing import Constant, SineEase

import reference as ref

F = 31
A, B = np.array([1.0, -2.0, 0.5]), np.array([7.0, 1.0, 2.5])


def axis_angle(axis, angle):
    """Rotation matrices (F, 3, 3) about a unit axis by angles (F,), Rodrigues' formula."""
    k = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    kx = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    a = np.asarray(angle, dtype=float)[:, None, None]
    return np.eye(3) + np.sin(a) * kx + (1 - np.cos(a)) * (kx @ kx)


def motion_of(axis=(0.3, -0.5, 1.0), turn=2.0, shift=(4.0, -1.0, 2.0)):
    """F rigid transforms: a turn growing to ``turn`` radians about ``axis``, and a shift."""
    m = np.zeros((F, 4, 4))
    m[:, 3, 3] = 1.0
    m[:, :3, :3] = axis_angle(axis, np.linspace(0.0, turn, F))
    m[:, :3, 3] = np.linspace(0.0, 1.0, F)[:, None] ** 2 * np.array(shift)
    return m


def spec(**kw):
    return MotionSpec(1, F, **{"timing": SineEase(), **kw})


def unit(v):
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def line():
    return BezierPath.from_polyline(np.stack([A, B]))


def test_straight_path_on_a_turning_platform_in_closed_form():
    m = motion_of()
    motion = sample(line(), spec(), path_motion=m)
    t = np.arange(F) / (F - 1)
    local = A + SineEase().value(t)[:, None] * (B - A)
    want = np.einsum("fij,fj->fi", m[:, :3, :3], local) + m[:, :3, 3]
    np.testing.assert_allclose(motion.positions, want, atol=1e-12)
    forward = unit(np.einsum("fij,j->fi", m[:, :3, :3], B - A))
    np.testing.assert_allclose(motion.rotations[:, :, 1], forward, atol=1e-12)  # +Y forward
    z = np.array([0.0, 0.0, 1.0])
    np.testing.assert_allclose(motion.rotations[:, :, 2], unit(z - (forward @ z)[:, None] * forward), atol=1e-12)
    # Distances and speeds are along the path; the world speed is said in a message.
    np.testing.assert_allclose(motion.distances, SineEase().value(t) * np.linalg.norm(B - A), atol=1e-12)
    world = np.linalg.norm(np.diff(want, axis=0), axis=1) * 24.0
    note = next(m.text for m in motion.messages if m.text.startswith("The path moves"))
    assert f"up to {world.max():.4g} units per second" in note and "along the path" in note


def test_an_up_direction_and_a_look_at_point_stay_in_world_space():
    m = motion_of()
    target = np.array([3.0, 9.0, -4.0])
    up = np.array([1.0, 0.0, 0.2])
    motion = sample(line(), spec(orientation=Orientation("look-at")), look_at=target,
                    inputs=OrientationInputs(up=up), path_motion=m)
    view = unit(target - motion.positions)
    np.testing.assert_allclose(motion.rotations[:, :, 1], view, atol=1e-12)
    w = unit(up)
    np.testing.assert_allclose(motion.rotations[:, :, 2], unit(w - (view @ w)[:, None] * view), atol=1e-12)


def test_a_moving_look_at_target_and_up_object_positions_per_frame():
    m = motion_of()
    targets = np.linspace([0.0, 10.0, 0.0], [10.0, 10.0, 5.0], F)
    up_points = np.linspace([0.0, 0.0, 50.0], [5.0, 5.0, 50.0], F)
    motion = sample(line(), spec(orientation=Orientation("look-at")),
                    inputs=OrientationInputs(look_at=targets, up_points=up_points), path_motion=m)
    view = unit(targets - motion.positions)
    np.testing.assert_allclose(motion.rotations[:, :, 1], view, atol=1e-12)
    # The centre of interest (Show Motion's line of view) comes back in world space.
    np.testing.assert_allclose(motion.targets, targets, atol=1e-12)
    w = up_points - motion.positions
    np.testing.assert_allclose(motion.rotations[:, :, 2], unit(w - np.sum(view * w, axis=1)[:, None] * view),
                               atol=1e-12)


def test_curves_travelled_by_inputs_stay_world_curves():
    """``C(s)`` and ``U(s)`` are world curves read at the object's fraction of its path."""
    m = motion_of()
    coi = BezierPath.from_polyline(np.array([[0.0, 20.0, 0.0], [10.0, 20.0, 3.0]]))
    motion = sample(line(), spec(orientation=Orientation("look-at", along=True)),
                    inputs=OrientationInputs(look_at_path=ArcLength(coi)), path_motion=m)
    fraction = SineEase().value(np.arange(F) / (F - 1))
    c = np.array([0.0, 20.0, 0.0]) + fraction[:, None] * np.array([10.0, 0.0, 3.0])
    np.testing.assert_allclose(motion.rotations[:, :, 1], unit(c - motion.positions), atol=1e-12)
    np.testing.assert_allclose(motion.targets, c, atol=1e-12)


@pytest.mark.parametrize("orientation", ["tangent", "frenet", "rmf", "look-ahead", "rmf:bank=1", "tangent:roll=20"])
def test_path_frames_turn_with_the_path(orientation):
    """A turn about Z keeps world up the path's up: the moving motion is the still one,
    turned and moved."""
    path = BezierPath.from_spline(ref.S_CURVE_POINTS, ref.S_CURVE_LEFT, ref.S_CURVE_RIGHT)
    m = motion_of(axis=(0, 0, 1), turn=2.5)
    s = spec(orientation=Orientation.from_text(orientation))
    still = sample(path, s)
    moving = sample(path, s, path_motion=m)
    np.testing.assert_allclose(moving.positions,
                               np.einsum("fij,fj->fi", m[:, :3, :3], still.positions) + m[:, :3, 3], atol=1e-12)
    np.testing.assert_allclose(moving.rotations, m[:, :3, :3] @ still.rotations, atol=1e-10)
    np.testing.assert_allclose(moving.distances, still.distances, atol=0)
    np.testing.assert_allclose(moving.bank, still.bank, atol=1e-12)  # banking on turns along the path


def test_orientation_keys_are_world_rotations_and_relative_keys_ride_on_the_path():
    m = motion_of()
    q = np.array([math.cos(0.3), math.sin(0.3), 0.0, 0.0])  # 0.6 rad about +X
    keys = ((1.0, *q), (float(F), *q))
    rot_x = np.array([[1, 0, 0], [0, math.cos(0.6), -math.sin(0.6)], [0, math.sin(0.6), math.cos(0.6)]])
    absolute = sample(line(), spec(orientation=Orientation("keys", keys=keys, interp="slerp")), path_motion=m)
    np.testing.assert_allclose(absolute.rotations, np.broadcast_to(rot_x, (F, 3, 3)), atol=1e-12)
    relative = sample(line(), spec(orientation=Orientation("keys", keys=keys, interp="slerp", relative=True)),
                      path_motion=m)
    base = sample(line(), spec(orientation=Orientation("tangent")), path_motion=m)
    np.testing.assert_allclose(relative.rotations, base.rotations @ rot_x, atol=1e-12)


def test_single_precision_motion_is_rigid_enough():
    m = motion_of().astype(np.float32)
    motion = sample(line(), spec(), path_motion=m)
    r = motion.rotations
    np.testing.assert_allclose(np.swapaxes(r, 1, 2) @ r, np.broadcast_to(np.eye(3), r.shape), atol=1e-12)


@pytest.mark.parametrize("change, said", [
    (lambda m: m[5, :3, :3].__imul__(1.5), r"`path_motion` at sample 5 scales it by 1\.5"),
    (lambda m: m[7, :3, 0].__imul__(2.0), r"`path_motion` at sample 7 stretches it unevenly \(by 1 to 2\)"),
    (lambda m: m[3, :3, 2].__imul__(-1.0), r"`path_motion` at sample 3 mirrors it"),
    (lambda m: m[2, :3, :3].__imul__(0.0), r"`path_motion` at sample 2 flattens it to nothing"),
    (lambda m: m[4, 3].__setitem__(0, 0.5), r"`path_motion` at sample 4 is not an affine transform"),
])
def test_a_motion_that_is_not_rigid_is_refused_naming_the_sample(change, said):
    m = motion_of()
    change(m)
    with pytest.raises(InvalidParameterError, match=said) as info:
        sample(line(), spec(), path_motion=m)
    assert info.value.parameter == "path_motion"


@pytest.mark.parametrize("bad, said", [
    (np.zeros((F, 3, 3)), r"`path_motion`"),
    (np.full((F, 4, 4), np.nan), r"`path_motion`"),
    ("moving", r"`path_motion`"),
    (np.broadcast_to(np.eye(4), (F - 1, 4, 4)), r"`path_motion` has 30 transforms; the spec has 31 frames"),
])
def test_malformed_motions_are_refused(bad, said):
    with pytest.raises(InvalidParameterError, match=said) as info:
        sample(line(), spec(), path_motion=bad)
    assert info.value.parameter == "path_motion"


def test_rigid_tolerance_and_helpers():
    m = motion_of()
    assert non_rigid(m) is None
    m[9, :3, :3] *= 1 + 2 * RIGID_TOLERANCE
    assert non_rigid(m)[0] == 9
    m[9, :3, :3] /= 1 + 2 * RIGID_TOLERANCE
    m[9, :3, :3] *= 1 + 0.5 * RIGID_TOLERANCE
    matrices, rotations = rigid_motion(m)
    np.testing.assert_allclose(np.linalg.det(rotations), 1.0, atol=1e-12)
    with pytest.raises(InvalidParameterError, match="`space` must have one transform per sample"):
        rigid_motion(np.zeros((0, 4, 4)))
    with pytest.raises(InvalidParameterError, match="with a `space`"):
        inputs_in_space(OrientationInputs(), np.zeros(F), (0, 0, 1))
    with pytest.raises(InvalidParameterError, match="`fraction` has 2 samples"):
        inputs_in_space(OrientationInputs(space=motion_of()), np.zeros(2), (0, 0, 1))


def test_without_motion_nothing_changes():
    path = BezierPath.from_spline(ref.S_CURVE_POINTS, ref.S_CURVE_LEFT, ref.S_CURVE_RIGHT)
    a = sample(path, spec(timing=Constant(), orientation=Orientation("rmf")))
    b = sample(path, spec(timing=Constant(), orientation=Orientation("rmf")), path_motion=None)
    np.testing.assert_array_equal(a.positions, b.positions)
    np.testing.assert_array_equal(a.rotations, b.rotations)
    assert not any(m.text.startswith("The path moves") for m in a.messages)
