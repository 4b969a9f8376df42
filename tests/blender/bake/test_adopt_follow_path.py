"""Adopting a Follow Path rig: the bake against Blender's own constraint, frame by frame.

References, none of them Pathglide's: the object's ``matrix_world`` as Blender evaluates
it with its Follow Path constraint acting, recorded at every frame before the bake;
the true curve measured independently (de Casteljau, ``scipy.integrate.quad``:
``exact_distance.ExactCurve``); and the fraction of the path in closed form from linear
evaluation-time keys, ``(eval_time - offset) / path_duration``.

Blender follows a polyline of ``resolution_u`` points a segment and measures the
fraction along it; the bake is exact on the true curve.  So positions agree within a
tolerance relative to the path length that shrinks as ``resolution_u`` grows (shown
below), and rotations within a stated angle.
"""

from __future__ import annotations

import math
import re

import bpy
import numpy as np
import pytest

import pathglide
from pathglide.addon import compat
from pathglide.addon.cli import main
from pathglide.core.errors import InvalidParameterError

import reference as ref
import scenes
from exact_distance import ExactCurve

FRAMES = range(1, 61)


# ---------------------------------------------------------------------------- helpers
def follow_rig(path, obj=None, *, follow=True, resolution=64, **settings):
    """``obj`` (an empty "Car" by default) on a Follow Path constraint targeting ``path``."""
    obj = obj or scenes.empty("Car")
    scene = bpy.context.scene
    scene.frame_start, scene.frame_end = FRAMES[0], FRAMES[-1]
    con = obj.constraints.new("FOLLOW_PATH")
    con.target = path
    con.use_curve_follow = follow
    for key, value in settings.items():
        setattr(con, key, value)
    # Changing the curve re-evaluates it with the path data the constraint needs (a
    # constraint added by script finds none until the curve is evaluated again).
    path.data.resolution_u = resolution
    return obj, con


def key_eval_time(path, keys, duration, interpolation="LINEAR"):
    """Keys (frame, eval_time) on the curve's evaluation time, and its path duration."""
    cu = path.data
    cu.path_duration = duration
    for frame, value in keys:
        cu.eval_time = value
        cu.keyframe_insert("eval_time", frame=frame)
    # The curve data's F-Curve, found as an object's would be (each Blender version's way).
    for kp in compat.find_fcurve(cu, "eval_time", 0).keyframe_points:
        kp.interpolation = interpolation


def linear(keys, frames):
    """Piecewise-linear values through keys (frame, value), held beyond them: the closed form."""
    f, v = np.array(keys, float).T
    return np.interp(np.asarray(frames, float), f, v)


def constrained(obj, frames=FRAMES):
    """Blender's own result: matrix_world at each frame with the constraint acting (F, 4, 4)."""
    return scenes.world_matrices(obj, frames)


def angles(a, b):
    """Rotation angles (degrees) between the rotation parts of matrices a and b (F, 4, 4),
    in float64 from the relative rotation's skew part and trace; scale removed first."""
    ra = a[:, :3, :3] / np.linalg.norm(a[:, :3, :3], axis=1, keepdims=True)
    rb = b[:, :3, :3] / np.linalg.norm(b[:, :3, :3], axis=1, keepdims=True)
    r = rb @ np.transpose(ra, (0, 2, 1))
    skew = np.stack([r[:, 2, 1] - r[:, 1, 2], r[:, 0, 2] - r[:, 2, 0], r[:, 1, 0] - r[:, 0, 1]], axis=1) / 2
    return np.degrees(np.arctan2(np.linalg.norm(skew, axis=1), (np.trace(r, axis1=1, axis2=2) - 1) / 2))


def gaps(a, b):
    """Distances between the positions of matrices a and b (F, 4, 4)."""
    return np.linalg.norm(a[:, :3, 3] - b[:, :3, 3], axis=1)


def adopt(obj, **options):
    report = pathglide.bake(obj, adopt_follow_path=True, **options)
    entry = report["objects"][0]
    assert entry["status"] == "baked", entry
    return entry


def tilted_s_curve(twist="Z_UP"):
    path = scenes.bezier_curve("Path")
    path.data.twist_mode = twist
    for bp, deg in zip(path.data.splines[0].bezier_points, (0.0, 40.0, 15.0, -25.0)):
        bp.tilt = math.radians(deg)
    return path


def ring(name="Ring", cyclic=True):
    """A smooth closed (or open) curve through seven points round an egg, up and down:
    no two segments alike, so a path started at another point would show."""
    t = np.linspace(0, 2 * np.pi, 7, endpoint=False) + 0.3 * np.sin(np.arange(7))
    radius = 5.0 + 1.5 * np.cos(t)
    pts = np.stack([radius * np.cos(t), radius * np.sin(t), 1.5 * np.sin(2 * t)], axis=1)
    return scenes.auto_bezier_curve(name, pts, cyclic=cyclic)


# ---------------------------------------------------------------------------- the motion, exactly
def test_an_adopted_rig_is_on_the_true_curve_at_follow_paths_fraction_and_matches_blender():
    path = tilted_s_curve()
    keys = [(1, 5.0), (25, 45.0), (60, 85.0)]  # a slow start, then faster (linear keys: a closed form)
    key_eval_time(path, keys, duration=80)
    obj, con = follow_rig(path, offset=5.0)  # Offset is in the evaluation time's frames
    bpy.context.scene.frame_end = 60
    blender = constrained(obj)
    entry = adopt(obj)
    info = " ".join(entry["info"])
    for words in ("Adopted the Follow Path constraint 'Follow Path' of 'Car'", "the path 'Path'", "forward +Y, up +Z",
                  "minus the offset 5", "duration 80", "Twist Method Z-Up: orientation 'tangent'",
                  "muted by the bake"):
        assert words in info, f"{words!r} not in {info!r}"
    assert (entry["frame_start"], entry["frame_end"]) == (1, 60)
    assert con.mute and obj.pathglide.record.muted_constraint == "Follow Path"

    baked = scenes.world_matrices(obj, FRAMES)
    exact = ExactCurve(scenes.stored_segments(path))
    # Exact on the true curve (float32 keys: 1e-6 of coordinates about 10) ...
    assert exact.max_distance(baked[:, :3, 3]) < 2e-5
    # ... at Follow Path's fraction of it, in arc length.
    wanted = (linear(keys, FRAMES) - 5.0) / 80.0
    np.testing.assert_allclose(exact.arc_length_at(baked[:, :3, 3]) / exact.length, wanted, atol=2e-6)
    # Blender's polyline of 64 points a segment is this close (relative to the length).
    length = ref.S_CURVE_LENGTH
    assert gaps(baked, blender).max() / length < 5e-5
    assert angles(baked, blender).max() < 2.0  # degrees: at the hook of radius 0.033 a fraction 1e-5 off turns 1°

    assert pathglide.clear_bake(obj) == ["Car"]
    assert not con.mute and obj.pathglide.record.muted_constraint == ""
    assert not [fc for fc in scenes.all_fcurves(obj)]
    np.testing.assert_allclose(constrained(obj), blender, atol=1e-6)  # the constraint acts again


def test_blenders_polyline_converges_to_the_adopted_motion_as_resolution_grows():
    path = tilted_s_curve()
    key_eval_time(path, [(1, 0.0), (60, 100.0)], duration=100, interpolation="BEZIER")  # eases in and out
    obj, con = follow_rig(path, resolution=8)
    references = {}
    for resolution in (8, 32, 128, 512):
        path.data.resolution_u = resolution
        references[resolution] = constrained(obj)
    adopt(obj)
    baked = scenes.world_matrices(obj, FRAMES)
    length = ref.S_CURVE_LENGTH
    position = {r: gaps(baked, m).max() / length for r, m in references.items()}
    rotation = {r: angles(baked, m).max() for r, m in references.items()}
    # Position errors of a chord polyline fall as 1/resolution² (16x per 4x) until
    # Blender's single precision (1e-6 of the coordinates) is reached.
    for coarse, fine in ((8, 32), (32, 128)):
        assert position[fine] < position[coarse] / 10, position
        assert rotation[fine] < rotation[coarse] / 4, rotation
    assert position[512] < 2e-6 and rotation[512] < 0.05, (position, rotation)


def test_a_rig_whose_path_rides_a_moving_ship_matches_blender_at_every_frame():
    # Follow Path reads the curve where it is at each frame; so does the bake of a moving path.
    path = tilted_s_curve()
    key_eval_time(path, [(1, 0.0), (60, 100.0)], duration=100, interpolation="BEZIER")
    ship = scenes.empty("Ship")
    path.parent = ship
    for frame, x, turn in ((1, 0.0, 0.0), (60, 6.0, 70.0)):
        ship.location = (x, 0.5 * x, 0.0)
        ship.rotation_euler = (0.0, 0.0, math.radians(turn))
        ship.keyframe_insert("location", frame=frame)
        ship.keyframe_insert("rotation_euler", frame=frame)
    obj, con = follow_rig(path, resolution=512)
    blender = constrained(obj)
    adopt(obj)
    baked = scenes.world_matrices(obj, FRAMES)
    assert gaps(baked, blender).max() / ref.S_CURVE_LENGTH < 2e-6
    assert angles(baked, blender).max() < 0.05
    # The ship really moves the path: the rig is far from where a still path would put it.
    assert np.linalg.norm(blender[-1, :3, 3] - blender[0, :3, 3]) > 5


def test_a_poly_path_is_followed_exactly_at_any_resolution():
    # Blender's polyline of a Poly spline is the spline itself: the positions agree to
    # float precision, whatever resolution_u says.
    path = scenes.poly_curve("Zigzag", [(0, 0, 0), (4, 0, 0), (4, 3, 1), (9, 3, 1), (9, -2, 0)])
    key_eval_time(path, [(1, 0.0), (20, 30.0), (60, 100.0)], duration=100)
    obj, _ = follow_rig(path, follow=False, resolution=1)
    obj.rotation_euler = (0.3, 0.0, 0.7)
    blender = constrained(obj)
    adopt(obj)
    baked = scenes.world_matrices(obj, FRAMES)
    assert gaps(baked, blender).max() < 1e-5
    assert angles(baked, blender).max() < 1e-3  # without Follow Curve its rotation stays its own


# ---------------------------------------------------------------------------- offsets, fixed position, laps, clamp
def animate_path(obj, con, frame_start=1, length=100):
    """Blender's own Animate Path button: an eval_time generator, eval_time = frame - frame_start."""
    with bpy.context.temp_override(object=obj, active_object=obj, constraint=con):
        assert bpy.ops.constraint.followpath_path_animate(
            constraint=con.name, owner="OBJECT", frame_start=frame_start, length=length
        ) == {"FINISHED"}


def variant_animate_path_with_offset():
    path = tilted_s_curve()
    obj, con = follow_rig(path, offset=-12.0, resolution=256)  # 12 frames ahead of the animation
    path.data.use_path_clamp = True
    animate_path(obj, con)
    return obj, range(1, 121), "minus the offset -12"


def variant_fixed_position_keyed():
    path = tilted_s_curve()
    obj, con = follow_rig(path, use_fixed_location=True)
    for frame, value in ((1, 0.1), (30, 0.9), (60, 0.4)):  # a fixed place, keyed: it goes there and back
        con.offset_factor = value
        con.keyframe_insert("offset_factor", frame=frame)
    path.data.resolution_u = 256
    return obj, FRAMES, "Fixed Position at the offset factor (keyed, 0.1 at the first frame and 0.4 at the last)"


def variant_two_laps_of_a_closed_curve():
    path = ring()
    key_eval_time(path, [(1, -30.0), (60, 170.0)], duration=100)  # from 0.3 before the seam to 1.7
    obj, _ = follow_rig(path, resolution=256)
    # Counted from the lap before: 0.7 to 2.7 of the path, the timing over 3 laps.
    return obj, FRAMES, "-0.3 to 1.7 of the path; keyed at every frame 1-60, 3 laps round the closed path"


@pytest.mark.parametrize("variant", [variant_animate_path_with_offset, variant_fixed_position_keyed,
                                     variant_two_laps_of_a_closed_curve])
def test_offsets_fixed_positions_and_laps_match_blender(variant):
    obj, frames, said = variant()
    scene = bpy.context.scene
    scene.frame_start, scene.frame_end = frames[0], frames[-1]
    blender = constrained(obj, frames)
    entry = adopt(obj)
    assert said in " ".join(entry["info"])
    baked = scenes.world_matrices(obj, frames)
    length = entry["path_length"]
    assert gaps(baked, blender).max() / length < 1e-4
    assert angles(baked, blender).max() < 1.5


def test_an_open_path_without_clamp_is_held_at_its_end_and_says_where():
    path = tilted_s_curve()
    key_eval_time(path, [(1, 0.0), (60, 130.0)], duration=100)  # 1.3 of the path at the end
    obj, _ = follow_rig(path, resolution=256)
    blender = constrained(obj)
    entry = adopt(obj)
    warning = " ".join(entry["warnings"])
    assert "past the ends of the open path 'Path' at frames 47-60" in warning and "Clamp" in warning
    baked = scenes.world_matrices(obj, FRAMES)
    inside = np.arange(1, 61) < 47
    assert gaps(baked[inside], blender[inside]).max() / ref.S_CURVE_LENGTH < 1e-4
    np.testing.assert_allclose(baked[~inside, :3, 3], np.broadcast_to(ref.S_CURVE_POINTS[-1], (14, 3)), atol=2e-5)


# ---------------------------------------------------------------------------- orientation
def variant_minimum_twist():
    path = tilted_s_curve("MINIMUM")
    return path, follow_rig(path, resolution=256)[0], "'rmf' with the curve's tilt"


def variant_axes_of_a_camera():
    path = tilted_s_curve()
    cam = scenes.camera("Car")  # the constraint's axes, not a camera's AUTO ones
    return path, follow_rig(path, cam, forward_axis="TRACK_NEGATIVE_X", up_axis="UP_Y", resolution=128)[0], (
        "forward -X, up +Y"
    )


def variant_a_quarter_turn_of_its_own():
    path = tilted_s_curve()
    obj, _ = follow_rig(path, forward_axis="FORWARD_Z", up_axis="UP_X", resolution=128)
    obj.rotation_euler = (0.0, 0.0, math.pi / 2)  # Follow Path turns it on top of this
    return path, obj, "(the constraint's +Z/+X, turned by the object's own rotation)"


def variant_a_parent_turning_it_a_quarter():
    path = tilted_s_curve()
    obj, _ = follow_rig(path, resolution=128)
    parent = scenes.empty("Rig")
    parent.rotation_euler = (math.pi / 2, 0.0, 0.0)  # at the origin: it turns the object, moves it nowhere
    obj.parent = parent
    return path, obj, "(the constraint's +Y/+Z, turned by the object's own rotation)"


def variant_rotated_and_scaled_curve():
    path = tilted_s_curve()
    path.location, path.rotation_euler, path.scale = (2, -1, 3), (0.5, 0.2, 1.0), (1.5, 1.5, 1.5)
    return path, follow_rig(path, resolution=128)[0], "up the curve's local +Z (Path:+Z)"


def variant_a_2d_curve():
    path = tilted_s_curve()
    path.data.dimensions = "2D"  # no twist and no tilt in 2D
    return path, follow_rig(path, resolution=128)[0], "a 2D curve"


def variant_without_follow_curve():
    path = tilted_s_curve()
    path.rotation_euler = (0.0, 0.4, 0.9)
    obj, _ = follow_rig(path, follow=False)
    obj.rotation_euler = (0.2, -0.5, 1.0)
    return path, obj, "its rotation stays the object's own rotation, turned by the curve's rotation"


@pytest.mark.parametrize("variant", [variant_minimum_twist, variant_axes_of_a_camera, variant_a_quarter_turn_of_its_own,
                                     variant_a_parent_turning_it_a_quarter, variant_rotated_and_scaled_curve,
                                     variant_a_2d_curve, variant_without_follow_curve])
def test_orientations_match_blender(variant):
    path, obj, said = variant()
    key_eval_time(path, [(1, 0.0), (60, 100.0)], duration=100)
    path.data.resolution_u = path.data.resolution_u  # evaluated again with its keys
    blender = constrained(obj)
    entry = adopt(obj)
    assert said in " ".join(entry["info"]), entry["info"]
    baked = scenes.world_matrices(obj, FRAMES)
    assert gaps(baked, blender).max() / entry["path_length"] < 1e-4
    assert angles(baked, blender).max() < 0.5
    # The object's scale is its own, as Follow Path keeps it.
    np.testing.assert_allclose(np.linalg.norm(baked[:, :3, :3], axis=1), np.linalg.norm(blender[:, :3, :3], axis=1),
                               atol=1e-5)


def test_a_closed_curve_with_minimum_twist_is_close_to_blender():
    # Blender spreads the twist that closes the loop over its points, Pathglide over the
    # arc length: close, not equal.
    path = ring()
    path.data.twist_mode = "MINIMUM"
    key_eval_time(path, [(1, 0.0), (60, 100.0)], duration=100)
    obj, _ = follow_rig(path, resolution=128)
    blender = constrained(obj)
    entry = adopt(obj)
    assert "Blender spreads the closing twist by its points, Pathglide by the arc length" in " ".join(entry["info"])
    baked = scenes.world_matrices(obj, FRAMES)
    assert gaps(baked, blender).max() / entry["path_length"] < 1e-4
    assert angles(baked, blender).max() < 1.5  # measured 0.84° (17° if the frame started at the first point)


# ---------------------------------------------------------------------------- re-baking, the panel, the command line
def test_adopting_again_repeats_the_bake_and_clear_bake_restores_once():
    path = tilted_s_curve()
    key_eval_time(path, [(1, 0.0), (60, 100.0)], duration=100)
    obj, con = follow_rig(path)
    blender = constrained(obj)
    adopt(obj)
    first = scenes.world_matrices(obj, FRAMES)
    adopt(obj)  # the constraint it muted is the one adopted again
    np.testing.assert_allclose(scenes.world_matrices(obj, FRAMES), first, atol=1e-6)
    # The panel shows what was adopted: its path, timing keys, orientation and frames.
    settings = obj.pathglide
    assert settings.path == path and settings.timing_source == "KEYS" and settings.orientation == "TANGENT"
    assert (settings.use_scene_range, settings.frame_start, settings.frame_end) == (False, 1, 60)
    assert con.mute
    pathglide.clear_bake(obj)
    assert not con.mute and not scenes.all_fcurves(obj)
    np.testing.assert_allclose(constrained(obj), blender, atol=1e-6)


def test_a_constraint_muted_by_the_user_is_left_muted_by_clear_bake():
    path = tilted_s_curve()
    key_eval_time(path, [(1, 0.0), (60, 100.0)], duration=100)
    obj, con = follow_rig(path)
    adopt(obj)
    # A plain bake afterwards keeps it muted (the keys are Pathglide's either way) ...
    pathglide.bake(obj, path, frames=(1, 60), timing="constant")
    assert con.mute and obj.pathglide.record.muted_constraint == "Follow Path"
    pathglide.clear_bake(obj)
    assert not con.mute
    # ... and a constraint someone else muted is not Pathglide's to unmute.
    other = obj.constraints.new("FOLLOW_PATH")
    other.target, other.mute = path, True
    adopt(obj)
    pathglide.clear_bake(obj)
    assert other.mute and not con.mute


def select(obj):
    for o in bpy.context.view_layer.objects:
        o.select_set(False)
    obj.select_set(True)
    bpy.context.view_layer.objects.active = obj


def test_the_panel_operator_adopts_with_the_panels_frames_and_says_what_it_adopted(capsys):
    path = tilted_s_curve()
    key_eval_time(path, [(1, 0.0), (60, 100.0)], duration=100)
    obj, con = follow_rig(path)
    blender = constrained(obj, range(11, 41))
    settings = obj.pathglide
    settings.use_scene_range, settings.frame_start, settings.frame_end = False, 11, 40
    select(obj)
    assert bpy.ops.pathglide.adopt_follow_path() == {"FINISHED"}
    assert con.mute and [(s.frame_start, s.frame_end) for s in obj.pathglide.segments] == [(11, 40)]
    assert gaps(scenes.world_matrices(obj, range(11, 41)), blender).max() < 1e-3
    printed = capsys.readouterr()
    assert "Adopted the Follow Path constraint 'Follow Path' of 'Car'" in printed.out + printed.err
    cls = bpy.types.PATHGLIDE_OT_adopt_follow_path
    assert cls.bl_options == {"REGISTER", "UNDO"}


def test_the_panel_operator_says_why_it_is_disabled():
    select(scenes.empty("Plain"))
    assert not bpy.ops.pathglide.adopt_follow_path.poll()
    with pytest.raises(RuntimeError, match="The active object has no Follow Path constraint to adopt"):
        bpy.ops.pathglide.adopt_follow_path()


def test_the_command_line_adopts_with_its_flag(tmp_path, capsys):
    path = tilted_s_curve()
    key_eval_time(path, [(1, 0.0), (60, 100.0)], duration=100)
    obj, _ = follow_rig(path)
    bpy.context.scene.frame_end = 60
    blender = constrained(obj)
    src, out = tmp_path / "rig.blend", tmp_path / "adopted.blend"
    bpy.ops.wm.save_as_mainfile(filepath=str(src), copy=True)
    assert main(["bake", str(src), "-o", str(out), "--object", "Car", "--adopt-follow-path"]) == 0, capsys.readouterr()
    bpy.ops.wm.open_mainfile(filepath=str(out))
    car = bpy.data.objects["Car"]
    assert car.constraints["Follow Path"].mute
    assert gaps(scenes.world_matrices(car, FRAMES), blender).max() < 1e-3


# ---------------------------------------------------------------------------- bad input
def no_constraint():
    scenes.empty("Car")


def no_target():
    follow_rig(tilted_s_curve())[1].target = None


def a_mesh_target():
    mesh = scenes.link(bpy.data.objects.new("Box", bpy.data.meshes.new("Box")))
    obj, con = follow_rig(tilted_s_curve())
    con.target = mesh


def two_acting():
    path = tilted_s_curve()
    obj, _ = follow_rig(path)
    obj.constraints.new("FOLLOW_PATH").target = path


def only_muted():
    follow_rig(tilted_s_curve())[1].mute = True


def half_influence():
    follow_rig(tilted_s_curve(), influence=0.5)


def curve_radius():
    path = tilted_s_curve()
    path.data.splines[0].bezier_points[1].radius = 2.0
    follow_rig(path, use_curve_radius=True)


def located_beside():
    follow_rig(tilted_s_curve())[0].location = (1.0, 0.0, 0.0)


def a_parent_moving_it():
    obj, _ = follow_rig(tilted_s_curve())
    parent = scenes.empty("Rig")
    obj.parent = parent
    scenes.keyframe_location(parent, [1, 60], [(0, 0, 0), (0, 2, 0)])


def turned_by_30_degrees():
    follow_rig(tilted_s_curve())[0].rotation_euler = (0.0, 0.0, math.radians(30))


def tangent_twist():
    follow_rig(tilted_s_curve("TANGENT"))


def unevenly_scaled():
    path = tilted_s_curve()
    path.scale = (1.0, 2.0, 1.0)
    follow_rig(path)


def path_animation_off():
    path = tilted_s_curve()
    follow_rig(path)
    path.data.use_path = False  # (choosing the target turns it on)


def own_location_keys():
    obj, _ = follow_rig(tilted_s_curve())
    scenes.keyframe_location(obj, [1, 30], [(0, 0, 0), (0, 0, 1)])


def same_axes():
    follow_rig(tilted_s_curve(), forward_axis="TRACK_NEGATIVE_Z", up_axis="UP_Z")


BAD = [
    (no_constraint, {}, "'Car' has no Follow Path constraint to adopt"),
    (no_target, {}, "The Follow Path constraint 'Follow Path' of 'Car' has no target curve"),
    (a_mesh_target, {}, "targets 'Box', a mesh object; Follow Path follows curve objects only"),
    (two_acting, {}, "'Car' has 2 Follow Path constraints that act ('Follow Path', 'Follow Path.001')"),
    (only_muted, {}, "are muted or have no influence, so they do not move it"),
    (half_influence, {}, "has an influence of 0.5 at frame 1"),
    (curve_radius, {}, "uses Curve Radius, which scales the object by the radius of 'Path' (from 1 to 2)"),
    (located_beside, {}, "'Car' is 1 away from the origin (by its location)"),
    (a_parent_moving_it, {}, "'Car' is 2 away from the origin (by its location and parent) before its Follow Path "
                             "constraint 'Follow Path' acts at frame 60"),
    (turned_by_30_degrees, {}, "by other than quarter turns"),
    (tangent_twist, {}, "whose Twist Method is Tangent"),
    (unevenly_scaled, {}, "'Path', which is scaled unevenly in the scene (1.0, 2.0, 1.0)"),
    (path_animation_off, {}, "whose Path Animation is off"),
    (own_location_keys, {}, "'Car' has keys of its own on location"),
    (same_axes, {}, "has the same forward and up axis (Z)"),
    (follow_rig, {"timing": "constant"}, "`timing` comes from the Follow Path constraint when it is adopted"),
    (follow_rig, {"offset": 2.0}, "`offset` comes from the Follow Path constraint"),
]


@pytest.mark.parametrize("build, options, message", BAD, ids=[b[0].__name__ + "-" + "-".join(b[1]) for b in BAD])
def test_what_cannot_be_adopted_is_refused_by_name_and_nothing_changes(build, options, message):
    if build is follow_rig:
        follow_rig(tilted_s_curve())
    else:
        build()
    car = bpy.data.objects["Car"]
    bpy.context.scene.frame_set(1)  # keys inserted by script act from the next frame change
    before = (scenes.fcurve_snapshot(), [c.mute for c in car.constraints], tuple(car.location), car.rotation_mode)
    with pytest.raises((pathglide.BakeError, InvalidParameterError), match=re.escape(message)):
        pathglide.bake(car, adopt_follow_path=True, **options)
    after = (scenes.fcurve_snapshot(), [c.mute for c in car.constraints], tuple(car.location), car.rotation_mode)
    assert after == before
    assert not car.pathglide.record.is_baked
