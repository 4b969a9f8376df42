"""Moving paths: a path that is animated, or parented to something animated, is followed
where it is at each frame; a path that changes shape is refused.

The reference is independent of Pathglide: the follower's world matrix is Blender's
own evaluation after ``frame_set``, and the place it must be at is the path's world
matrix at that frame (also Blender's) applied to the point of the *local* Bézier
spline (its stored control points, evaluated here by the Bernstein form on a dense
grid) at the arc length the timing gives, measured along the path itself.
"""

from __future__ import annotations

import math
import re

import bpy
import numpy as np
import pytest

import pathglide
from pathglide.addon.bake.resolve import BakeRequest
from pathglide.addon.bake.service import bake
from pathglide.core.errors import PathglideError
from pathglide.core.requests.options import BakeOptions

import reference as ref
import scenes

DENSE = 20000  # samples per segment: arc length and points by the polyline to ~1e-8
FRAMES = (1, 40)
TOL = 2e-5  # float32 keys and matrices at coordinates up to ~20


def local_segments(curve_obj, spline=0):
    """Control points of a Bézier spline in the curve's own space, (m, 4, 3), as stored."""
    sp = curve_obj.data.splines[spline]
    pts = [tuple(np.array(v, dtype=float) for v in (bp.co, bp.handle_left, bp.handle_right)) for bp in sp.bezier_points]
    n = len(pts)
    count = n if sp.use_cyclic_u else n - 1
    return np.array([[pts[i][0], pts[i][2], pts[(i + 1) % n][1], pts[(i + 1) % n][0]] for i in range(count)])


def dense(segs):
    """Points (N, 3), derivatives (N, 3) and arc length (N,) along the segments."""
    return ref.dense_bezier(segs, DENSE)


def at_arc_length(pts, d, s, where):
    """Points (F, 3) and unit tangents (F, 3) at arc lengths ``where`` (F,), by interpolation."""
    p = np.stack([np.interp(where, s, pts[:, k]) for k in range(3)], axis=1)
    t = np.stack([np.interp(where, s, d[:, k]) for k in range(3)], axis=1)
    return p, t / np.linalg.norm(t, axis=1, keepdims=True)


def unit(v):
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def expected_fraction(timing, count):
    t = np.arange(count) / (count - 1)
    return t if timing == "constant" else 0.5 * (np.sin(np.pi * t - 0.5 * np.pi) + 1.0)


def key_transform(obj, frames_values, rotation_mode="XYZ"):
    """Key location and Euler rotation of ``obj`` at (frame, location, rotation) rows."""
    obj.rotation_mode = rotation_mode
    for f, loc, rot in frames_values:
        obj.location, obj.rotation_euler = loc, rot
        obj.keyframe_insert("location", frame=f)
        obj.keyframe_insert("rotation_euler", frame=f)


def turning_platform(name="Ship", tilt=True):
    """An empty that travels, turns about Z (and, with ``tilt``, pitches and rolls) over FRAMES."""
    ship = scenes.empty(name)
    end = (0.5, -0.3, 2.0) if tilt else (0.0, 0.0, 2.0)
    key_transform(ship, [(FRAMES[0], (0, 0, 0), (0, 0, 0)), (20, (3, 1, 0.5), (end[0] / 2, end[1], 0.7)),
                         (FRAMES[1], (8, -4, 2), end)])
    return ship


def rail(name="Rail"):
    path = scenes.bezier_curve(name)
    path.location, path.rotation_euler = (1.0, 0.5, -0.25), (0.0, 0.0, 0.3)  # its own still offset on the ship
    return path


def frames_list():
    return list(range(FRAMES[0], FRAMES[1] + 1))


def check_follows(follower, path, timing, offset=0.0):
    """The follower is at the path's world transform applied to the local point at the
    expected arc length, and faces along the world tangent, at every frame."""
    frames = frames_list()
    pts, d, s = dense(local_segments(path))
    where = offset + s[-1] * expected_fraction(timing, len(frames))
    local_p, local_t = at_arc_length(pts, d, s, where)
    mp = scenes.world_matrices(path, frames)
    mf = scenes.world_matrices(follower, frames)
    want = np.einsum("fij,fj->fi", mp[:, :3, :3], local_p) + mp[:, :3, 3]
    np.testing.assert_allclose(mf[:, :3, 3], want, rtol=0, atol=TOL)
    tangent = unit(np.einsum("fij,fj->fi", mp[:, :3, :3], local_t))
    np.testing.assert_allclose(unit(mf[:, :3, 1]), tangent, rtol=0, atol=1e-4)  # +Y forward
    return mf, mp, tangent


def world_up_check(mf, tangent):
    """Tangent with world up: the up axis is world +Z made orthogonal to forward."""
    z = np.array([0.0, 0.0, 1.0])
    up = unit(z - (tangent @ z)[:, None] * tangent)
    np.testing.assert_allclose(unit(mf[:, :3, 2]), up, rtol=0, atol=1e-4)


@pytest.mark.parametrize("timing", ["constant", "sine"])
def test_path_on_a_turning_translating_platform(timing):
    ship = turning_platform()
    path = rail()
    path.parent = ship
    car = scenes.empty("Car")
    bpy.context.scene.frame_set(17)  # wherever the file stands: the result must not depend on it
    report = pathglide.bake(car, path, frames=FRAMES, timing=timing)
    assert bpy.context.scene.frame_current == 17
    entry = report.objects[0]
    assert not any("current frame" in w for w in entry.warnings), entry.warnings
    assert any("The path moves" in m and "along the path" in m for m in entry.info), entry.info
    mf, mp, tangent = check_follows(car, path, timing)
    world_up_check(mf, tangent)
    # The speeds are along the path (its length does not change); the world speed is said too.
    pts, d, s = dense(local_segments(path))
    fps = bpy.context.scene.render.fps
    if timing == "constant":
        assert entry.mean_speed == pytest.approx(s[-1] / (FRAMES[1] - FRAMES[0]) * fps, rel=1e-6)
    assert entry.path_length == pytest.approx(s[-1], rel=1e-7)
    world = np.linalg.norm(np.diff(mf[:, :3, 3], axis=0), axis=1) * fps
    said = next(m for m in entry.info if "The path moves" in m)
    told = re.search(r"in the world, with the path's own motion, the object moves at up to ([\d.]+) units", said)
    assert told and float(told.group(1)) == pytest.approx(world.max(), rel=1e-3), said


def test_path_with_its_own_keys():
    path = scenes.bezier_curve("Rail")
    key_transform(path, [(1, (0, 0, 0), (0, 0, 0)), (40, (-5, 3, 1), (0.3, -0.4, 2.5))])
    car = scenes.empty("Car")
    pathglide.bake(car, path, frames=FRAMES, timing="sine")
    mf, _, tangent = check_follows(car, path, "sine")
    world_up_check(mf, tangent)


def test_the_result_does_not_depend_on_the_current_frame():
    ship = turning_platform()
    path = rail()
    path.parent = ship
    results = []
    for now in (1, 25, 300):
        car = scenes.empty(f"Car{now}")
        bpy.context.scene.frame_set(now)
        pathglide.bake(car, path, frames=FRAMES, timing="sine")
        results.append(scenes.world_matrices(car, frames_list()))
    np.testing.assert_allclose(results[1], results[0], atol=1e-5)
    np.testing.assert_allclose(results[2], results[0], atol=1e-5)


@pytest.mark.parametrize("orientation", ["tangent", "frenet", "rmf", "look-ahead", "rmf:bank=1"])
def test_path_frames_turn_with_the_path(orientation):
    """On a platform turning about Z (world up is the path's up), every orientation is the
    still path's, turned and moved with the platform."""
    ship = turning_platform(tilt=False)
    path = rail()
    path.parent = ship
    still = scenes.bezier_curve("Still")  # the same curve, still, where the rail is in its parent's space
    still.location, still.rotation_euler = path.location, path.rotation_euler
    moving_car, still_car = scenes.empty("Moving"), scenes.empty("StillCar")
    pathglide.bake(moving_car, path, frames=FRAMES, timing="sine", orientation=orientation)
    pathglide.bake(still_car, still, frames=FRAMES, timing="sine", orientation=orientation)
    frames = frames_list()
    ms, mm = scenes.world_matrices(ship, frames), scenes.world_matrices(moving_car, frames)
    want = ms @ scenes.world_matrices(still_car, frames)
    np.testing.assert_allclose(mm, want, rtol=0, atol=TOL)


def test_look_at_a_world_target_from_a_moving_path():
    ship = turning_platform()
    path = rail()
    path.parent = ship
    target = scenes.empty("Target")
    target.location = (2.0, 9.0, 4.0)
    cam = scenes.camera("Cam")
    pathglide.bake(cam, path, frames=FRAMES, timing="constant", look_at="Target")
    frames = frames_list()
    mc = scenes.world_matrices(cam, frames)
    pts, d, s = dense(local_segments(path))
    local_p, _ = at_arc_length(pts, d, s, s[-1] * expected_fraction("constant", len(frames)))
    mp = scenes.world_matrices(path, frames)
    np.testing.assert_allclose(mc[:, :3, 3], np.einsum("fij,fj->fi", mp[:, :3, :3], local_p) + mp[:, :3, 3],
                               atol=TOL)
    view = unit(np.array(target.location) - mc[:, :3, 3])
    np.testing.assert_allclose(unit(-mc[:, :3, 2]), view, atol=1e-4)  # cameras look along -Z
    z = np.array([0.0, 0.0, 1.0])
    np.testing.assert_allclose(unit(mc[:, :3, 1]), unit(z - (view @ z)[:, None] * view), atol=1e-4)  # +Y up


def test_orientation_keys_stay_world_rotations():
    ship = turning_platform()
    path = rail()
    path.parent = ship
    car = scenes.empty("Car")
    q = np.array([math.cos(0.4), 0.0, math.sin(0.4), 0.0])  # 0.8 rad about +Y
    rows = [(1, *q), (40, *q)]
    pathglide.bake(car, path, frames=FRAMES, orientation="keys:interp=slerp", orientation_keys=rows)
    mf = scenes.world_matrices(car, frames_list())
    want = np.array([[math.cos(0.8), 0, math.sin(0.8)], [0, 1, 0], [-math.sin(0.8), 0, math.cos(0.8)]])
    np.testing.assert_allclose(mf[:, :3, :3], np.broadcast_to(want, mf[:, :3, :3].shape), atol=1e-5)


@pytest.mark.parametrize("parent", ["path", "ship"])
def test_follower_parented_to_the_moving_rig(parent):
    """An object parented to the moving path, or to the ship that carries it (common: the
    car is a child of the ship), still lands on the path where it is at each frame."""
    ship = turning_platform()
    path = rail()
    path.parent = ship
    car = scenes.empty("Car")
    car.parent = path if parent == "path" else ship
    pathglide.bake(car, path, frames=FRAMES, timing="sine")
    mf, _, tangent = check_follows(car, path, "sine")
    world_up_check(mf, tangent)


def test_still_uneven_scale_on_a_moving_path_is_followed():
    """The rail's own scale is uneven but still; only the ship above it moves: the motion
    from frame to frame is rigid, and the path is followed exactly (its world shape)."""
    ship = turning_platform()
    path = rail()
    path.scale = (2.0, 0.5, 1.0)
    path.parent = ship
    car = scenes.empty("Car")
    pathglide.bake(car, path, frames=FRAMES, timing="constant")
    frames = frames_list()
    bpy.context.scene.frame_set(1)
    mp1 = np.array(path.matrix_world)
    segs = local_segments(path) @ mp1[:3, :3].T + mp1[:3, 3]  # the world shape at frame 1
    pts, d, s = dense(segs)
    p1, t1 = at_arc_length(pts, d, s, s[-1] * expected_fraction("constant", len(frames)))
    motion = scenes.world_matrices(path, frames) @ np.linalg.inv(mp1)
    mf = scenes.world_matrices(car, frames)
    np.testing.assert_allclose(mf[:, :3, 3], np.einsum("fij,fj->fi", motion[:, :3, :3], p1) + motion[:, :3, 3],
                               atol=TOL)
    np.testing.assert_allclose(unit(mf[:, :3, 1]), unit(np.einsum("fij,fj->fi", motion[:, :3, :3], t1)), atol=1e-4)


class FrameSteps:
    """Counts the scene's frame changes (``frame_change_post``) while it is on."""

    def __init__(self):
        self.count = 0

    def __call__(self, scene, *args):
        self.count += 1

    def __enter__(self):
        bpy.app.handlers.frame_change_post.append(self)
        return self

    def __exit__(self, *exc):
        bpy.app.handlers.frame_change_post.remove(self)


def test_a_still_path_bakes_as_before_without_stepping_frames():
    path = scenes.bezier_curve("Rail")
    path.location = (1.0, 2.0, 3.0)
    car = scenes.empty("Car")
    with FrameSteps() as steps:
        report = pathglide.bake(car, path, frames=FRAMES, timing="sine")
    assert steps.count == 0  # no frame loop for a still path
    entry = report.objects[0]
    assert not any("moves" in m for m in entry.info + entry.warnings)
    check_follows(car, path, "sine")
    # Animated but not moving (keys that hold it still): the same keys, bit for bit.
    twin = scenes.empty("Twin")
    path.keyframe_insert("location", frame=1)
    path.keyframe_insert("location", frame=40)
    with FrameSteps() as steps:
        report = pathglide.bake(twin, path, frames=FRAMES, timing="sine")
    assert steps.count == FRAMES[1] - FRAMES[0] + 2  # one loop over the frames, and back
    assert not any("moves" in m for m in report.objects[0].info)
    for data_path, n in (("location", 3), ("rotation_quaternion", 4)):
        for i in range(n):
            np.testing.assert_array_equal(scenes.keys(twin, data_path, i), scenes.keys(car, data_path, i))


def test_moving_paths_share_one_frame_loop():
    ship = turning_platform()
    path = rail()
    path.parent = ship
    other = scenes.bezier_curve("Other")
    key_transform(other, [(1, (0, 0, 0), (0, 0, 0)), (40, (2, 2, 2), (0, 0, 1))])
    target = scenes.empty("Target")
    key_transform(target, [(1, (0, 9, 0), (0, 0, 0)), (40, (9, 9, 0), (0, 0, 0))])
    cars = [scenes.empty(f"Car{i}") for i in range(3)]
    with FrameSteps() as steps:
        pathglide.bake(cars[0], path, frames=FRAMES)
        assert steps.count == FRAMES[1] - FRAMES[0] + 2
        steps.count = 0
        pathglide.bake([cars[1], cars[2]], other, frames=FRAMES, orientation="look-at", look_at="Target")
        assert steps.count == FRAMES[1] - FRAMES[0] + 2


def test_animated_scale_of_the_path_is_refused():
    path = scenes.bezier_curve("Rail")
    path.scale = (1, 1, 1)
    path.keyframe_insert("scale", frame=1)
    path.scale = (1.5, 1.5, 1.5)
    path.keyframe_insert("scale", frame=40)
    car = scenes.empty("Car")
    bpy.context.scene.frame_set(1)
    before = scenes.fcurve_snapshot()
    with pytest.raises(PathglideError, match=r"The path 'Rail' moves during the bake, and at frame 2 its motion "
                                             r"scales it by 1\.0\d* compared with frame 1: .*turns and moves"):
        pathglide.bake(car, path, frames=FRAMES)
    assert scenes.fcurve_snapshot() == before


def test_uneven_scale_above_a_turning_path_is_refused():
    stretch = scenes.empty("Stretch")
    stretch.scale = (3.0, 1.0, 1.0)
    path = scenes.bezier_curve("Rail")
    path.parent = stretch
    key_transform(path, [(1, (0, 0, 0), (0, 0, 0)), (40, (0, 0, 0), (0, 0, 1.5))])
    car = scenes.empty("Car")
    bpy.context.scene.frame_set(1)
    before = scenes.fcurve_snapshot()
    with pytest.raises(PathglideError, match=r"The path 'Rail' moves during the bake, and at frame 2 its motion "
                                             r"stretches it unevenly"):
        pathglide.bake(car, path, frames=FRAMES)
    assert scenes.fcurve_snapshot() == before


def test_a_scale_set_since_the_last_frame_change_is_refused():
    """The path's scale is keyed at 1 but set to 1.5 by hand (not keyed): the path stands
    at 1.5 now, at 1 during the bake, so the length planned with would be wrong."""
    path = scenes.bezier_curve("Rail")
    key_transform(path, [(1, (0, 0, 0), (0, 0, 0)), (40, (2, 0, 0), (0, 0, 1))])
    path.keyframe_insert("scale", frame=1)
    bpy.context.scene.frame_set(1)
    path.scale = (1.5, 1.5, 1.5)
    car = scenes.empty("Car")
    with pytest.raises(PathglideError, match=r"The path 'Rail' is not the same size at frame 1, where the bake "
                                             r"starts, as it stands now \(frame 1\): from now to there its "
                                             r"animation scales it by 0\.666667"):
        pathglide.bake(car, path, frames=FRAMES)
    assert car.animation_data is None


def animated_shape_key(path):
    path.shape_key_add(name="Basis")
    key = path.shape_key_add(name="Bend")
    for p in key.data:
        p.co = (p.co[0], p.co[1], p.co[2] + 2.0)
    key.value = 0.0
    key.keyframe_insert("value", frame=1)
    key.value = 1.0
    key.keyframe_insert("value", frame=40)


def hooked(path):
    hook_obj = scenes.empty("Handle")
    mod = path.modifiers.new("Hook", "HOOK")
    mod.object = hook_obj
    mod.vertex_indices_set([1, 2, 3])  # the first point's right handle, and the second point
    key_transform(hook_obj, [(1, (0, 0, 0), (0, 0, 0)), (40, (0, 0, 3), (0, 0, 0))])


def keyed_point(path):
    bp = path.data.splines[0].bezier_points[1]
    bp.keyframe_insert("co", frame=1)
    bp.co = (bp.co[0], bp.co[1], bp.co[2] + 2.0)
    bp.keyframe_insert("co", frame=40)


@pytest.mark.parametrize("deform, cause", [
    (animated_shape_key, "its shape keys"),
    (hooked, "its modifier 'Hook'"),
    (keyed_point, "the animation of its points"),
])
def test_a_deforming_path_is_refused(deform, cause):
    path = scenes.bezier_curve("Rail")
    deform(path)
    car = scenes.empty("Car")
    bpy.context.scene.frame_set(1)
    before = scenes.fcurve_snapshot()
    with pytest.raises(PathglideError) as info:
        pathglide.bake(car, path, frames=FRAMES)
    text = str(info.value)
    assert "The path 'Rail' changes shape during the bake: at frame " in text, text
    assert cause in text and "cannot be followed exactly" in text and "move the whole object" in text, text
    assert "Keep the shape still over frames 1-40" in text
    assert scenes.fcurve_snapshot() == before
    assert car.animation_data is None and bpy.context.scene.frame_current == 1


def test_a_deforming_mesh_path_is_refused():
    mesh_path = scenes.mesh_chain("Wire", np.array([[0, 0, 0], [1, 0, 0], [2, 1, 0], [3, 1, 1.0]]))
    animated_shape_key(mesh_path)
    car = scenes.empty("Car")
    with pytest.raises(PathglideError, match=r"The path 'Wire' changes shape during the bake.*its shape keys"):
        pathglide.bake(car, mesh_path, frames=FRAMES)
    assert car.animation_data is None


def test_a_still_deformation_is_not_refused():
    """Shape keys and a modifier that do not change over the frames: baked, with the
    warning that the control points are followed as drawn."""
    path = scenes.bezier_curve("Rail")
    path.shape_key_add(name="Basis")
    path.modifiers.new("Hook", "HOOK").object = scenes.empty("Handle")
    car = scenes.empty("Car")
    report = pathglide.bake(car, path, frames=FRAMES, timing="sine")
    assert any("shape keys or modifiers" in w for w in report.objects[0].warnings)
    check_follows(car, path, "sine")


def test_shape_changes_outside_the_bake_are_not_refused():
    path = scenes.bezier_curve("Rail")
    path.shape_key_add(name="Basis")
    key = path.shape_key_add(name="Bend")
    key.value = 0.0
    key.keyframe_insert("value", frame=100)
    key.value = 1.0
    key.keyframe_insert("value", frame=140)
    car = scenes.empty("Car")
    pathglide.bake(car, path, frames=FRAMES, timing="sine")
    check_follows(car, path, "sine")


def bake_in_one_run(*pairs):
    """One bake of several (object, path) requests, as a shot file with several bakes makes."""
    requests = [BakeRequest([obj.name], BakeOptions(path=path.name, frames=FRAMES)) for obj, path in pairs]
    return bake(requests)


@pytest.mark.parametrize("mover", ["path", "ship", "follower"])
def test_a_path_moved_by_the_same_bake_is_refused(mover):
    ship = scenes.empty("Ship")
    path = scenes.bezier_curve("Rail")
    track = scenes.bezier_curve("Track")
    car = scenes.empty("Car")
    path.parent = car if mover == "follower" else ship
    before = scenes.fcurve_snapshot()
    with pytest.raises(PathglideError) as info:
        if mover == "follower":
            pathglide.bake(car, path, frames=FRAMES)
        else:
            bake_in_one_run((car, path), (path if mover == "path" else ship, track))
    text = str(info.value)
    if mover == "follower":
        assert "Its path 'Rail' is its own child, so baking 'Car' would move the path it follows" in text, text
    else:
        moved_by = "Rail" if mover == "path" else "Ship"
        assert f"Its path 'Rail' would move under it: '{moved_by}'" in text, text
        assert f"Bake '{moved_by}' first, then 'Car' along 'Rail'" in text, text
    assert scenes.fcurve_snapshot() == before


def test_a_moving_mesh_path():
    """A mesh edge chain on a moving parent: followed along its own edges, where it is."""
    points = np.array([[0, 0, 0], [2, 0, 0], [3, 2, 0], [3, 4, 1.0]])
    wire = scenes.mesh_chain("Wire", points)
    wire.parent = turning_platform()
    car = scenes.empty("Car")
    pathglide.bake(car, wire, frames=FRAMES, timing="constant")
    frames = frames_list()
    edges = np.linalg.norm(np.diff(points, axis=0), axis=1)
    s = np.concatenate([[0.0], np.cumsum(edges)])
    where = s[-1] * expected_fraction("constant", len(frames))
    local = np.stack([np.interp(where, s, points[:, k]) for k in range(3)], axis=1)  # exact on a polyline
    mw = scenes.world_matrices(wire, frames)
    mf = scenes.world_matrices(car, frames)
    np.testing.assert_allclose(mf[:, :3, 3], np.einsum("fij,fj->fi", mw[:, :3, :3], local) + mw[:, :3, 3], atol=TOL)
