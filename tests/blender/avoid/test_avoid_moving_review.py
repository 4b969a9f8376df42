"""Avoid Obstacles with ``frames``: obstacles that move by deforming, the clearance from
still obstacles between frames, the current frame, a failed bake onto an existing route,
speeds in messages, and the report's clearance over every obstacle.

The independent checks are Blender's own evaluation (the baked mover stepped through frames
and sub-frames, each obstacle's evaluated mesh read there) measured with closed forms: the
distance to a box's extent, to a convex polygon (scipy's hull of the world vertices).
"""

from __future__ import annotations

import math

import bpy
import numpy as np
import pytest
from scipy.spatial import ConvexHull

import pathglide
from pathglide.core.errors import PathglideError

import scenes

WALKER = 0.3
CLEARANCE = 0.5


def _into(obj: bpy.types.Object, col: bpy.types.Collection) -> bpy.types.Object:
    for c in list(obj.users_collection):
        c.objects.unlink(obj)
    col.objects.link(obj)
    return obj


def _ends_and_walker(a=(0.0, 0.0, 0.5), b=(10.0, 0.0, 0.5)) -> bpy.types.Object:
    for name, loc in (("Start", a), ("Goal", b)):
        scenes.empty(name).location = loc
    bpy.ops.mesh.primitive_uv_sphere_add(radius=WALKER, location=a)
    bpy.context.object.name = "Walker"
    bpy.context.view_layer.update()
    return bpy.context.object


def _positions(obj: bpy.types.Object, f0: float, f1: float, step: float, also=None):
    """The object's world position at frames f0..f1 (step), and ``also()`` read there."""
    scene = bpy.context.scene
    out, extra = [], []
    for f in np.arange(f0, f1 + 1e-9, step):
        whole = math.floor(f)
        scene.frame_set(int(whole), subframe=float(f - whole))
        out.append(np.array(obj.matrix_world.translation))
        if also is not None:
            extra.append(also())
    scene.frame_set(1)
    return np.array(out), extra


def sliding_block() -> bpy.types.Object:
    """A unit cube at x = 5 on the walker's straight line, moved by a shape key only: 30
    units aside (+y) on frame 1, through the line near frame 30, 30 units the other way on 60."""
    scene = bpy.context.scene
    scene.frame_start, scene.frame_end = 1, 60
    col = bpy.data.collections.new("Obs")
    scene.collection.children.link(col)
    bpy.ops.mesh.primitive_cube_add(size=1.0, location=(5.0, 0.0, 0.5))
    block = _into(bpy.context.object, col)
    block.name = "Slider"
    block.shape_key_add(name="Basis")
    key = block.shape_key_add(name="Away")
    for v in key.data:
        v.co.y += 30.0
    key.slider_min = -1.0
    key.value = 1.0
    key.keyframe_insert("value", frame=1)
    key.value = -1.0
    key.keyframe_insert("value", frame=60)
    scene.frame_set(1)
    return block


def test_an_obstacle_moving_by_its_shape_keys_is_a_moving_obstacle():
    block = sliding_block()
    walker = _ends_and_walker()
    snapshot, count = scenes.fcurve_snapshot(), len(bpy.data.objects)
    # Without frames: refused like a keyed mover, nothing changed.
    with pytest.raises(PathglideError, match=r"'Slider' move or change shape") as info:
        pathglide.avoid("Start", "Goal", "Obs", ground=True, clearance=CLEARANCE)
    assert info.value.parameter == "frames"
    assert scenes.fcurve_snapshot() == snapshot and len(bpy.data.objects) == count
    # With frames: planned past it; Blender's evaluated mesh, read at every quarter frame.
    _, report = pathglide.avoid("Start", "Goal", "Obs", ground=True, clearance=CLEARANCE, object="Walker",
                                frames=(1, 60))
    assert report["mover"]["moving_obstacles"] == ["Slider"]
    dg = bpy.context.evaluated_depsgraph_get

    def extent():
        ev = block.evaluated_get(dg())
        v = np.array([ev.matrix_world @ p.co for p in ev.data.vertices])
        return v.min(0), v.max(0)

    path, boxes = _positions(walker, 1, 60, 0.25, extent)
    gaps = [np.linalg.norm(np.maximum(np.maximum(lo - p, p - hi), 0.0)) - WALKER for p, (lo, hi) in zip(path, boxes)]
    assert min(gaps) >= CLEARANCE, min(gaps)
    # The straight walk at an even pace meets the block: the timing had to dodge it.
    even = np.linspace(0, 10, len(path))
    naive = [np.linalg.norm(np.maximum(np.maximum(lo - (x, 0, 0.5), np.array((x, 0, 0.5)) - hi), 0.0)) - WALKER
             for x, (lo, hi) in zip(even, boxes)]
    assert min(naive) < CLEARANCE


def _polygon_distance(points: np.ndarray, obj: bpy.types.Object) -> float:
    """Smallest distance of ``points`` (n, 3) from the obstacle's footprint (the convex hull of
    its world vertices, 2D), closed form per edge."""
    v = np.array([obj.matrix_world @ p.co for p in obj.data.vertices])[:, :2]
    hull = ConvexHull(v)
    p = points[:, :2]
    inside = (p @ hull.equations[:, :2].T + hull.equations[:, 2] <= 0).all(axis=1)
    assert not inside.any()
    best = np.inf
    for i, j in hull.simplices:
        a, ab = v[i], v[j] - v[i]
        t = np.clip((p - a) @ ab / (ab @ ab), 0.0, 1.0)
        best = min(best, float(np.linalg.norm(p - a - t[:, None] * ab, axis=1).min()))
    return best


@pytest.mark.parametrize("last", [15, 30])
def test_the_baked_mover_keeps_the_clearance_from_still_obstacles_between_frames(last):
    scene = bpy.context.scene
    col = bpy.data.collections.new("Pillars")
    scene.collection.children.link(col)
    bpy.ops.mesh.primitive_cylinder_add(vertices=24, radius=1.0, depth=4.0, location=(4.0, 0.2, 2.0))
    _into(bpy.context.object, col).name = "Column"
    bpy.ops.mesh.primitive_cube_add(size=2.0, location=(8.0, -0.6, 2.0), rotation=(0.0, 0.0, 0.6),
                                    scale=(1.2, 0.7, 2.0))
    _into(bpy.context.object, col).name = "Crate"
    walker = _ends_and_walker((0.0, 0.0, 1.0), (15.0, 0.3, 1.0))
    _, report = pathglide.avoid("Start", "Goal", "Pillars", ground=True, shape="hull", object="Walker",
                                frames=(1, last), clearance=CLEARANCE)
    assert report["mover"]["slack"] > 0
    path, _ = _positions(walker, 1, last, 0.05)
    gap = min(_polygon_distance(path, bpy.data.objects[n]) for n in ("Column", "Crate")) - WALKER
    # Before the route kept the slack, frames 1-30 gave 0.4804 here.
    assert gap >= CLEARANCE, gap


def cart_scene() -> bpy.types.Object:
    """A cart on the walker's line, still over frames 1-100, driven away over 100-200."""
    scene = bpy.context.scene
    scene.frame_start, scene.frame_end = 1, 200
    col = bpy.data.collections.new("Obs")
    scene.collection.children.link(col)
    bpy.ops.mesh.primitive_cube_add(size=2.0, location=(5.0, 0.0, 0.5))
    cart = _into(bpy.context.object, col)
    cart.name = "Cart"
    scenes.keyframe_location(cart, [100, 200], [(5.0, 0.0, 0.5), (5.0, 40.0, 0.5)])
    scene.frame_set(1)
    return cart


@pytest.mark.parametrize("current", [1, 150])
def test_the_split_and_the_still_obstacles_are_read_on_the_first_frame_whatever_the_current_one(current):
    cart = cart_scene()
    walker = _ends_and_walker()
    bpy.context.scene.frame_set(current)
    _, report = pathglide.avoid("Start", "Goal", "Obs", ground=True, object="Walker", frames=(1, 60),
                                clearance=CLEARANCE)
    assert bpy.context.scene.frame_current == current
    assert report["mover"]["moving_obstacles"] == []  # still over frames 1-60
    assert report["length"] > 10.5  # round the cart where it stands then
    path, carts = _positions(walker, 1, 60, 0.25, lambda: np.array(cart.matrix_world.translation))
    gaps = [np.linalg.norm(np.maximum(np.abs(p - c) - 1.0, 0.0)) - WALKER for p, c in zip(path, carts)]
    assert min(gaps) >= CLEARANCE, min(gaps)


def test_a_failed_mover_bake_leaves_an_existing_route_as_it_was():
    scene = bpy.context.scene
    scene.frame_start, scene.frame_end = 1, 60
    col = bpy.data.collections.new("Obs")
    scene.collection.children.link(col)
    bpy.ops.mesh.primitive_cube_add(size=2.0, location=(5.0, 0.2, 0.5))
    _into(bpy.context.object, col).name = "Box"
    walker = _ends_and_walker()
    curve, _ = pathglide.avoid("Start", "Goal", "Obs", ground=True, name="R")
    before = scenes.stored_segments(curve)
    data_name, curves = curve.data.name, len(bpy.data.curves)
    scenes.keyframe_location(walker, [1, 60], [(0.0, 0.0, 0.5), (0.0, 0.0, 0.5)])  # keys of its own
    snapshot = scenes.fcurve_snapshot()
    with pytest.raises(PathglideError, match=r"already has keys.*Nothing was changed"):
        pathglide.avoid("Start", "Goal", "Obs", ground=True, name="R", object="Walker", frames=(1, 60),
                        clearance=1.5)
    curve = bpy.data.objects["R"]
    np.testing.assert_array_equal(scenes.stored_segments(curve), before)
    assert curve.data.name == data_name and len(bpy.data.curves) == curves
    assert scenes.fcurve_snapshot() == snapshot


def test_the_speed_limit_message_is_in_units_per_second():
    cart_scene()
    _ends_and_walker()
    fps = bpy.context.scene.render.fps / bpy.context.scene.render.fps_base
    with pytest.raises(PathglideError) as info:
        pathglide.avoid("Start", "Goal", "Obs", ground=True, object="Walker", frames=(1, 60), max_speed=0.1,
                        clearance=CLEARANCE)
    text = str(info.value)
    assert "over the speed limit 0.1 units per second" in text, text
    # The average speed said is the route's length over the seconds of frames 1-60.
    average = float(text.split("average speed of ")[1].split(" units per second")[0])
    assert 10.5 / (59 / fps) < average < 12.0 / (59 / fps)


def test_an_obstacle_moved_by_an_animated_modifier_is_sampled_as_blender_evaluates_it():
    # A Displace modifier along Y with keyed strength carries the block across the line
    # (no texture: every vertex moves by (1 - mid level) * strength); its world matrix never moves.
    block = sliding_block()
    block.shape_key_clear()
    mod = block.modifiers.new("Push", "DISPLACE")
    mod.direction, mod.mid_level = "Y", 0.0
    mod.strength = 30.0
    mod.keyframe_insert("strength", frame=1)
    mod.strength = -30.0
    mod.keyframe_insert("strength", frame=60)
    bpy.context.scene.frame_set(1)
    walker = _ends_and_walker()
    _, report = pathglide.avoid("Start", "Goal", "Obs", ground=True, clearance=CLEARANCE, object="Walker",
                                frames=(1, 60))
    assert report["mover"]["moving_obstacles"] == ["Slider"]
    sphere = next(o for o in report["obstacles"] if o["name"] == "Slider")
    assert sphere == {"name": "Slider", "shape": "sphere", "moving": True}

    def extent():
        ev = block.evaluated_get(bpy.context.evaluated_depsgraph_get())
        v = np.array([ev.matrix_world @ p.co for p in ev.data.vertices])
        return v.min(0), v.max(0)

    path, boxes = _positions(walker, 1, 60, 0.25, extent)
    assert max(hi[1] for _, hi in boxes) > 29 and min(lo[1] for lo, _ in boxes) < -29  # it does cross
    gaps = [np.linalg.norm(np.maximum(np.maximum(lo - p, p - hi), 0.0)) - WALKER for p, (lo, hi) in zip(path, boxes)]
    assert min(gaps) >= CLEARANCE, min(gaps)


def test_a_still_obstacle_with_a_modifier_is_still():
    # A bevelled box whose modifier is not animated: not refused without frames, still with them.
    scene = bpy.context.scene
    col = bpy.data.collections.new("Obs")
    scene.collection.children.link(col)
    bpy.ops.mesh.primitive_cube_add(size=2.0, location=(5.0, 0.2, 0.5))
    box = _into(bpy.context.object, col)
    box.name = "Box"
    box.modifiers.new("Bevel", "BEVEL")
    _ends_and_walker()
    _, report = pathglide.avoid("Start", "Goal", "Obs", ground=True, clearance=CLEARANCE)
    assert report["obstacles"] == [{"name": "Box", "shape": "box"}]
    _, report = pathglide.avoid("Start", "Goal", "Obs", ground=True, clearance=CLEARANCE, object="Walker",
                                frames=(1, 40))
    assert report["mover"]["moving_obstacles"] == [] and report["obstacles"] == [{"name": "Box", "shape": "box"}]
