"""Pose bones as followers: ``pathglide.bake("Rig", path, bone="Hand")``.

The rig: an armature object parented to a moving, rotated and scaled empty, with a
chain Root -> Mid -> Hand whose Root and Mid are keyed (rotation, location, scale),
and a sibling bone Other under Root.  The bone's world motion is Blender's own
evaluation (``rig.matrix_world @ pose_bone.matrix`` after ``frame_set``); the path is
checked against an independent evaluation of the Bézier curve Blender stores (its
control points in Bernstein form on a dense grid, arc length as the polyline's), and
the orientation against that curve's tangent there.
"""

from __future__ import annotations

import json
import textwrap
import types

import bpy
import numpy as np
import pytest

import pathglide
from pathglide.addon.bake import BakeRequest, bake
from pathglide.addon.bake.records import clear_segment
from pathglide.addon.bake.segments import segments_of
from pathglide.addon.cli import main
from pathglide.addon.settings.properties import settings_of
from pathglide.addon.ui import panels
from pathglide.core.requests.options import OPTIONS, BakeOptions

import scenes
from recorder import Recorder

DENSE = 20000  # samples per Bézier segment

ROAD = np.array([(0, 0, 0), (4, 4, 1), (0, 8, 2), (-4, 12, 0)], float)
ROAD_LEFT = np.array([(0, 0, 0), (3.6, 2, 1), (2, 8, 2), (-4, 10.5, 0)], float)
ROAD_RIGHT = np.array([(3, 0, 0), (4.2, 5, 1), (-1.5, 8, 2), (-4, 12, 0)], float)
FIRST, LAST = 1, 40
CONSTANT = OPTIONS["timing"].value.from_text("constant", "timing")


# ---------------------------------------------------------------------------- the scene
def rig_scene(rotation_mode="QUATERNION"):
    """Carrier (animated, rotated, scaled empty) -> Rig with Root -> Mid -> Hand and Root -> Other."""
    scene = bpy.context.scene
    carrier = scenes.empty("Carrier")
    carrier.rotation_euler = (0.3, -0.2, 0.9)
    carrier.scale = (1.5, 1.5, 1.5)
    scenes.keyframe_location(carrier, [1, 40], [(2.0, -1.0, 0.5), (3.0, 0.5, 1.5)])
    data = bpy.data.armatures.new("Rig")
    rig = scenes.link(bpy.data.objects.new("Rig", data))
    rig.parent = carrier
    rig.location = (1.0, 2.0, -0.5)
    rig.rotation_euler = (0.4, 0.1, -0.6)
    rig.scale = (1.3, 1.3, 1.3)
    bpy.context.view_layer.objects.active = rig
    bpy.ops.object.mode_set(mode="EDIT")
    root = data.edit_bones.new("Root")
    root.head, root.tail, root.roll = (0.0, 0.0, 0.0), (0.0, 0.1, 1.0), 0.4
    mid = data.edit_bones.new("Mid")
    mid.head, mid.tail, mid.roll = (0.2, 0.1, 1.3), (0.3, 1.0, 1.8), -0.8
    mid.parent = root
    hand = data.edit_bones.new("Hand")
    hand.head, hand.tail, hand.roll = (0.6, 1.2, 2.3), (1.0, 1.9, 2.4), 1.1
    hand.parent = mid
    other = data.edit_bones.new("Other")
    other.head, other.tail, other.roll = (-0.5, 0.0, 1.0), (-0.5, 0.8, 1.2), 0.2
    other.parent = root
    bpy.ops.object.mode_set(mode="OBJECT")
    pr, pm = rig.pose.bones["Root"], rig.pose.bones["Mid"]
    pr.rotation_mode, pm.rotation_mode = "QUATERNION", "XYZ"
    for name in ("Hand", "Other"):
        pb = rig.pose.bones[name]
        pb.rotation_mode = rotation_mode
        pb.location = (0.05, -0.1, 0.2)
        pb.rotation_quaternion = (0.9, 0.1, 0.3, -0.2)
        pb.rotation_euler = (0.2, -0.3, 0.5)
    for f, rq, rl, me, ml, ms in (
        (1, (1.0, 0.0, 0.0, 0.0), (0.0, 0.0, 0.0), (0.0, 0.0, 0.0), (0.1, -0.2, 0.3), (1.2, 1.2, 1.2)),
        (40, (0.8, 0.3, -0.4, 0.2), (0.5, 0.2, -0.3), (0.7, -0.4, 1.1), (-0.3, 0.4, 0.0), (0.9, 0.9, 0.9)),
    ):
        pr.rotation_quaternion, pr.location = rq, rl
        pm.rotation_euler, pm.location, pm.scale = me, ml, ms
        for pb, paths in ((pr, ("rotation_quaternion", "location")), (pm, ("rotation_euler", "location", "scale"))):
            for p in paths:
                pb.keyframe_insert(p, frame=f)
    scene.frame_set(1)
    road = scenes.bezier_curve("Road", ROAD, ROAD_LEFT, ROAD_RIGHT)
    return rig, road


def dense(curve_obj):
    """Points (N, 3) of the stored Bézier spline by the Bernstein form (world space), and arc length (N,)."""
    segs = scenes.stored_segments(curve_obj)
    t = np.linspace(0.0, 1.0, DENSE + 1)[:-1, None]
    b = [(1 - t) ** 3, 3 * t * (1 - t) ** 2, 3 * t**2 * (1 - t), t**3]
    pts = np.concatenate([sum(b[i] * seg[i] for i in range(4)) for seg in segs] + [segs[-1][3][None, :]])
    m = np.array(curve_obj.matrix_world)
    pts = pts @ m[:3, :3].T + m[:3, 3]
    s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(pts, axis=0), axis=1))])
    return pts, s


def nearest(positions, pts):
    """Index into ``pts`` of the point nearest each position (F,), and its distance (F,)."""
    idx, dist = [], []
    for p in positions:
        d = np.linalg.norm(pts - p, axis=1)
        j = int(np.argmin(d))
        idx.append(j)
        dist.append(d[j])
    return np.array(idx), np.array(dist)


def bone_worlds(rig, name="Hand", frames=range(FIRST, LAST + 1)):
    """The bone's world matrices as Blender evaluates them, (F, 4, 4)."""
    scene, pb, out = bpy.context.scene, rig.pose.bones[name], []
    for f in frames:
        scene.frame_set(int(f))
        out.append(np.array(rig.matrix_world @ pb.matrix, dtype=float))
    scene.frame_set(1)
    return np.array(out)


def assert_follows(rig, road, name="Hand", first=FIRST, last=LAST):
    """The bone is on the road at constant speed, its +Y along the tangent (its world axes normalised)."""
    pts, s = dense(road)
    frames = np.arange(first, last + 1)
    world = bone_worlds(rig, name, frames)
    idx, dist = nearest(world[:, :3, 3], pts)
    tol = 2 * s[-1] / (len(s) - 1) + 2e-5
    assert dist.max() < tol, dist.max()
    np.testing.assert_allclose(s[idx], (frames - first) / (last - first) * s[-1], atol=tol)
    tangent = pts[np.minimum(idx + 1, len(pts) - 1)] - pts[np.maximum(idx - 1, 0)]
    tangent /= np.linalg.norm(tangent, axis=1)[:, None]
    forward = world[:, :3, 1] / np.linalg.norm(world[:, :3, 1], axis=1)[:, None]
    angle = np.degrees(np.arccos(np.clip((forward * tangent).sum(axis=1), -1, 1)))
    assert angle.max() < 0.05, angle.max()
    return world


def bone_state(rig, name):
    pb = rig.pose.bones[name]
    return (pb.rotation_mode, tuple(pb.location), tuple(pb.rotation_quaternion), tuple(pb.rotation_euler),
            tuple(pb.rotation_axis_angle))


def key_state(obj, prefix=None):
    """Every key (co, handles, interpolation) of every F-Curve, or of those whose path starts with ``prefix``."""
    out = {}
    for fc in scenes.all_fcurves(obj):
        if prefix is not None and not fc.data_path.startswith(prefix):
            continue
        kp = fc.keyframe_points
        vals = []
        for attr, width, dtype in (("co", 2, np.float32), ("handle_left", 2, np.float32),
                                   ("handle_right", 2, np.float32), ("interpolation", 1, np.int32)):
            a = np.empty(len(kp) * width, dtype)
            kp.foreach_get(attr, a)
            vals.append(a.tolist())
        out[(fc.data_path, fc.array_index)] = vals
    return out


HAND = 'pose.bones["Hand"]'
OTHER = 'pose.bones["Other"]'


# ---------------------------------------------------------------------------- following
@pytest.mark.parametrize("orientation", ["tangent", "rmf"])
def test_a_bone_under_a_keyed_parent_of_a_moving_rig_follows_the_path(orientation):
    rig, road = rig_scene()
    report = pathglide.bake(rig, road, bone="Hand", frames=(FIRST, LAST), timing="constant", orientation=orientation)
    (entry,) = report["objects"]
    assert entry["status"] == "baked" and entry["object"] == "Rig" and entry["bone"] == "Hand"
    assert entry["segments"] == [[FIRST, LAST]]
    assert_follows(rig, road)
    # The keys are the bone's own, in a group named after it, written one per frame.
    fcurves = [fc for fc in scenes.all_fcurves(rig) if fc.data_path.startswith(HAND)]
    assert sorted((fc.data_path, fc.array_index) for fc in fcurves) == sorted(
        [(f"{HAND}.location", i) for i in range(3)] + [(f"{HAND}.rotation_quaternion", i) for i in range(4)]
    )
    assert {fc.group.name for fc in fcurves} == {"Hand"}
    assert all(len(fc.keyframe_points) == LAST - FIRST + 1 for fc in fcurves)
    (seg,) = segments_of(rig)
    assert (seg.bone, seg.frame_start, seg.frame_end) == ("Hand", FIRST, LAST)
    # The armature object itself is not keyed or changed.
    assert not [fc for fc in scenes.all_fcurves(rig) if not fc.data_path.startswith("pose.bones")]


@pytest.mark.parametrize("mode, rotation, channel, size", [
    ("QUATERNION", "quaternion", "rotation_quaternion", 4),
    ("XYZ", "euler", "rotation_euler", 3),
    ("ZXY", "euler", "rotation_euler", 3),
    ("XYZ", "quaternion", "rotation_quaternion", 4),
])
def test_quaternion_and_euler_bones(mode, rotation, channel, size):
    rig, road = rig_scene(rotation_mode=mode)
    before = bone_state(rig, "Hand")
    pathglide.bake(rig, road, bone="Hand", frames=(FIRST, LAST), timing="constant", rotation=rotation)
    pb = rig.pose.bones["Hand"]
    assert pb.rotation_mode == ("QUATERNION" if rotation == "quaternion" else mode)
    paths = {(fc.data_path, fc.array_index) for fc in scenes.all_fcurves(rig) if fc.data_path.startswith(HAND)}
    assert {(f"{HAND}.{channel}", i) for i in range(size)} <= paths
    assert_follows(rig, road)
    pathglide.clear_bake(rig)
    assert bone_state(rig, "Hand") == before


def test_the_report_and_the_panel_name_the_bone():
    rig, road = rig_scene()
    report = pathglide.bake(rig, road, bone="Hand", frames=(FIRST, LAST))
    assert report["objects"][0].label == "Rig › Hand"
    log: list = []
    bpy.context.view_layer.objects.active = rig
    bpy.ops.object.mode_set(mode="POSE")
    rig.data.bones.active = rig.data.bones["Hand"]
    cls = panels.VIEW3D_PT_pathglide_bake
    panel = types.SimpleNamespace(layout=Recorder(log), _layout=cls._layout, _draw_segments=cls._draw_segments)
    cls.draw(panel, bpy.context)
    labels = [e.kwargs.get("text", "") for e in log if e.kind == "label"]
    assert "Bone: Hand" in labels
    assert any(label.startswith("Hand: 1-40") for label in labels)
    bpy.ops.object.mode_set(mode="OBJECT")
    log.clear()
    cls.draw(panel, bpy.context)
    assert not any(e.kwargs.get("text", "").startswith("Bone:") for e in log if e.kind == "label")


def test_the_panel_bakes_the_active_bone_in_pose_mode():
    rig, road = rig_scene()
    settings = settings_of(rig)
    settings.path = road
    settings.use_scene_range = False
    settings.frame_start, settings.frame_end = FIRST, LAST
    bpy.context.view_layer.objects.active = rig
    rig.select_set(True)
    bpy.ops.object.mode_set(mode="POSE")
    rig.data.bones.active = rig.data.bones["Other"]
    assert bpy.ops.pathglide.bake() == {"FINISHED"}
    assert [(s.bone, s.frame_start, s.frame_end) for s in segments_of(rig)] == [("Other", FIRST, LAST)]
    keyed = {fc.data_path.split("]")[0] + "]" for fc in scenes.all_fcurves(rig)}
    assert keyed == {OTHER, 'pose.bones["Root"]', 'pose.bones["Mid"]'}  # the armature's own keys are the user's
    bpy.ops.object.mode_set(mode="OBJECT")
    pts, _ = dense(road)
    _, dist = nearest(bone_worlds(rig, "Other")[:, :3, 3], pts)
    assert dist.max() < 1e-3


# ---------------------------------------------------------------------------- segments and Clear Bake
def test_clear_bake_of_a_bone_restores_it_exactly_and_leaves_the_others():
    rig, road = rig_scene(rotation_mode="XYZ")
    other_road = scenes.bezier_curve("Other Road", ROAD[::-1] + (0, 0, 3), ROAD_RIGHT[::-1] + (0, 0, 3),
                                     ROAD_LEFT[::-1] + (0, 0, 3))
    hand_before, other_before = bone_state(rig, "Hand"), bone_state(rig, "Other")
    # The object itself on frames 50-60, and two bones in one run (two requests) on 1-40.
    pathglide.bake(rig, other_road, frames=(50, 60))
    bake([BakeRequest(["Rig"], BakeOptions(path="Road", bone="Hand", frames=(FIRST, LAST), timing=CONSTANT)),
          BakeRequest(["Rig"], BakeOptions(path="Other Road", bone="Other", frames=(FIRST, LAST)))])
    assert sorted((s.bone, s.frame_start) for s in segments_of(rig)) == [("", 50), ("Hand", 1), ("Other", 1)]
    assert rig.pose.bones["Hand"].rotation_mode == "QUATERNION"
    assert_follows(rig, road)
    others, own = key_state(rig, OTHER), key_state(rig, "location") | key_state(rig, "rotation")
    assert others and own
    # Clear the Hand's segment only (as the panel's button for it does).
    index = next(i for i, s in enumerate(segments_of(rig)) if s.bone == "Hand")
    clear_segment(rig, index)
    assert not key_state(rig, HAND)
    assert bone_state(rig, "Hand") == hand_before
    assert key_state(rig, OTHER) == others
    assert key_state(rig, "location") | key_state(rig, "rotation") == own
    assert sorted((s.bone, s.frame_start) for s in segments_of(rig)) == [("", 50), ("Other", 1)]
    # One bone by name, then everything: the user's keys on Root and Mid stay.
    assert pathglide.clear_bake(rig, bone="Other") == ["Rig"]
    assert bone_state(rig, "Other") == other_before and not key_state(rig, OTHER)
    assert key_state(rig, "location") | key_state(rig, "rotation") == own
    pathglide.clear_bake(rig)
    assert not segments_of(rig)
    assert {fc.data_path.split("]")[0] for fc in scenes.all_fcurves(rig)} == {'pose.bones["Root"', 'pose.bones["Mid"'}


def test_a_bone_baked_again_over_the_same_frames_replaces_its_own_segment_only():
    rig, road = rig_scene()
    pathglide.bake(rig, road, bone="Other", frames=(FIRST, LAST))
    others = key_state(rig, OTHER)
    pathglide.bake(rig, road, bone="Hand", frames=(FIRST, LAST), timing="constant")
    pathglide.bake(rig, road, bone="Hand", frames=(FIRST, LAST), timing="constant")
    assert sorted((s.bone, s.frame_start) for s in segments_of(rig)) == [("Hand", 1), ("Other", 1)]
    assert key_state(rig, OTHER) == others
    assert_follows(rig, road)


def test_save_and_reopen(tmp_path):
    rig, road = rig_scene(rotation_mode="YXZ")
    before = bone_state(rig, "Hand")
    pathglide.bake(rig, road, bone="Hand", frames=(FIRST, LAST), timing="constant", rotation="euler")
    world = bone_worlds(rig)
    out = tmp_path / "rig.blend"
    bpy.ops.wm.save_as_mainfile(filepath=str(out), copy=True)
    bpy.ops.wm.open_mainfile(filepath=str(out))
    rig = bpy.data.objects["Rig"]
    np.testing.assert_allclose(bone_worlds(rig), world, atol=1e-5)
    assert [(s.bone, s.frame_start, s.frame_end) for s in segments_of(rig)] == [("Hand", FIRST, LAST)]
    pathglide.clear_bake(rig)
    assert bone_state(rig, "Hand") == before and not key_state(rig, HAND)


# ---------------------------------------------------------------------------- bones in one run
def test_a_bone_and_its_parent_in_one_run_are_refused_and_nothing_changes():
    rig, road = rig_scene()
    before = key_state(rig)
    with pytest.raises(pathglide.BakeError) as info:
        bake([BakeRequest(["Rig"], BakeOptions(path="Road", bone="Mid", frames=(1, 40))),
              BakeRequest(["Rig"], BakeOptions(path="Road", bone="Hand", frames=(1, 40)))])
    assert "Its parent bone 'Mid' is baked in the same run" in str(info.value)
    assert "bake 'Mid' first, then 'Hand'" in str(info.value)
    assert key_state(rig) == before and not segments_of(rig)


# ---------------------------------------------------------------------------- command line and spec file
def test_the_command_line_bakes_a_bone(tmp_path):
    rig_scene()
    src, dst = tmp_path / "in.blend", tmp_path / "out.blend"
    bpy.ops.wm.save_as_mainfile(filepath=str(src), copy=True)
    assert main(["bake", str(src), "-o", str(dst), "--object", "Rig", "--bone", "Hand", "--path", "Road",
                 "--frames", str(FIRST), str(LAST), "--timing", "constant", "--report", str(tmp_path / "r.json")]) == 0
    data = json.loads((tmp_path / "r.json").read_text())
    assert data["objects"][0]["bone"] == "Hand" and data["objects"][0]["status"] == "baked"
    bpy.ops.wm.open_mainfile(filepath=str(dst))
    assert_follows(bpy.data.objects["Rig"], bpy.data.objects["Road"])


def test_a_spec_file_bakes_two_bones(tmp_path, capsys):
    rig_scene()
    src, dst, spec = tmp_path / "in.blend", tmp_path / "out.blend", tmp_path / "shot.toml"
    bpy.ops.wm.save_as_mainfile(filepath=str(src), copy=True)
    spec.write_text(textwrap.dedent(f"""\
        [[bake]]
        objects = ["Rig"]
        bone = "Hand"
        path = "Road"
        frames = [{FIRST}, {LAST}]
        timing = "constant"

        [[bake]]
        objects = ["Rig"]
        bone = "Other"
        path = "Road"
        frames = [{FIRST}, {LAST}]
        timing = "constant"
    """))
    assert main(["bake", str(src), "-o", str(dst), "--spec", str(spec)]) == 0
    bpy.ops.wm.open_mainfile(filepath=str(dst))
    rig, road = bpy.data.objects["Rig"], bpy.data.objects["Road"]
    assert sorted(s.bone for s in segments_of(rig)) == ["Hand", "Other"]
    assert_follows(rig, road, "Hand")
    assert_follows(rig, road, "Other")


def test_the_command_line_names_an_unknown_bone(tmp_path, capsys):
    rig_scene()
    src, dst = tmp_path / "in.blend", tmp_path / "out.blend"
    bpy.ops.wm.save_as_mainfile(filepath=str(src), copy=True)
    assert main(["bake", str(src), "-o", str(dst), "--object", "Rig", "--bone", "Hnad", "--path", "Road"]) != 0
    err = capsys.readouterr().err
    assert "'Rig' has no bone called 'Hnad'" in err and "'Hand'" in err
    assert not dst.exists()


def test_bake_segment_again_rebakes_the_bone_with_its_options():
    rig, road = rig_scene()
    pathglide.bake(rig, road, bone="Other", frames=(FIRST, LAST))
    pathglide.bake(rig, road, bone="Hand", frames=(FIRST, LAST), timing="constant")
    others = key_state(rig, OTHER)
    world = bone_worlds(rig)
    # The parent chain moves differently now: the re-bake follows the path again through it.
    rig.pose.bones["Root"].keyframe_insert("rotation_quaternion", frame=20)
    fc = next(f for f in scenes.all_fcurves(rig) if f.data_path == 'pose.bones["Root"].rotation_quaternion' and f.array_index == 1)
    fc.keyframe_points[-1].co.y += 0.3
    fc.update()
    assert np.abs(bone_worlds(rig)[:, :3, 3] - world[:, :3, 3]).max() > 1e-2
    bpy.context.view_layer.objects.active = rig
    index = next(i for i, s in enumerate(segments_of(rig)) if s.bone == "Hand")
    assert bpy.ops.pathglide.rebake_segment(segment=index) == {"FINISHED"}
    np.testing.assert_allclose(bone_worlds(rig), world, atol=1e-4)
    assert_follows(rig, road)
    assert key_state(rig, OTHER) == others  # Other was not re-baked
    assert sorted((s.bone, s.frame_start) for s in segments_of(rig)) == [("Hand", 1), ("Other", 1)]


def test_the_armature_and_its_bone_in_one_run_are_refused():
    rig, road = rig_scene()
    before = key_state(rig)
    with pytest.raises(pathglide.BakeError) as info:
        bake([BakeRequest(["Rig"], BakeOptions(path="Road", frames=(1, 40))),
              BakeRequest(["Rig"], BakeOptions(path="Road", bone="Hand", frames=(1, 40)))])
    assert "Its armature 'Rig' is baked in the same run; bake 'Rig' first, then its bone 'Hand'" in str(info.value)
    assert key_state(rig) == before and not segments_of(rig)


def test_baking_the_armature_or_a_parent_bone_after_a_bone_says_the_bone_moves_off_its_path():
    rig, road = rig_scene()
    pathglide.bake(rig, road, bone="Hand", frames=(1, 40))
    for options in ({"bone": "Mid", "replace": True}, {"replace": True}):
        (entry,) = pathglide.bake(rig, road, frames=(1, 40), **options)["objects"]
        assert any("hanging from" in w and "the bone 'Hand' of 'Rig'" in w for w in entry["warnings"]), entry["warnings"]


def test_an_object_parented_to_a_bone_baked_in_the_same_run_is_refused():
    rig, road = rig_scene()
    prop = scenes.empty("Prop")
    prop.parent, prop.parent_type, prop.parent_bone = rig, "BONE", "Hand"
    with pytest.raises(pathglide.BakeError) as info:
        bake([BakeRequest(["Rig"], BakeOptions(path="Road", bone="Mid", frames=(1, 40))),
              BakeRequest(["Prop"], BakeOptions(path="Road", frames=(1, 40)))])
    assert "Its parent bone 'Mid' of 'Rig' is baked in the same run; bake it first, then 'Prop'" in str(info.value)
    assert not segments_of(rig) and not segments_of(prop)


def test_chained_segments_of_a_bone_with_a_blended_join():
    rig, road = rig_scene()
    pathglide.bake(rig, road, bone="Hand", frames=(1, 20), timing="constant")
    report = pathglide.bake(rig, road, bone="Hand", frames=(21, 40), timing="constant", join="blend", blend_frames=5)
    (entry,) = report["objects"]
    assert entry["segments"] == [[1, 20], [21, 40]] and entry["blend_frames"] == 5
    assert_follows(rig, road, first=1, last=20)
    pts, s = dense(road)
    world = bone_worlds(rig, "Hand", range(26, 41))
    idx, dist = nearest(world[:, :3, 3], pts)
    assert dist.max() < 1e-3  # exact on the path after the blend
    np.testing.assert_allclose(s[idx], (np.arange(26, 41) - 21) / 19 * s[-1], atol=1e-3)


def test_a_key_every_few_frames_reports_the_error_between_keys():
    rig, road = rig_scene()
    pathglide.bake(rig, road, bone="Hand", frames=(FIRST, LAST), timing="constant")
    exact = np.array([scenes.keys(rig, f"{HAND}.location", i)[:, 1] for i in range(3)]).T  # (F, 3), a key a frame
    pathglide.clear_bake(rig)
    report = pathglide.bake(rig, road, bone="Hand", frames=(FIRST, LAST), timing="constant", step=3)
    (entry,) = report["objects"]
    fcs = [next(f for f in scenes.all_fcurves(rig) if f.data_path == f"{HAND}.location" and f.array_index == i)
           for i in range(3)]
    assert [kp.co.x for kp in fcs[0].keyframe_points] == list(range(1, 40, 3)) + [40]
    # Blender's own evaluation of the sparse keys against the keys of a key-a-frame bake.
    keyed = np.array([[fc.evaluate(float(f)) for fc in fcs] for f in range(FIRST, LAST + 1)])
    off = np.linalg.norm(keyed - exact, axis=1)
    assert off.max() > 1e-3
    assert entry["max_error_between_keys"] == pytest.approx(off.max(), abs=1e-5)


def test_show_motion_of_a_bone_shows_where_blender_puts_it():
    rig, road = rig_scene()
    pathglide.bake(rig, road, bone="Hand", frames=(FIRST, LAST), timing="sine", show_motion=True)
    (segment,) = settings_of(rig).segments
    helper = segment.motion_object
    assert helper.name == "Rig.Hand.motion"
    part = np.empty(len(helper.data.vertices), np.int32)
    helper.data.attributes["part"].data.foreach_get("value", part)
    co = np.empty(3 * len(helper.data.vertices), np.float32)
    helper.data.vertices.foreach_get("co", co)
    markers = co.reshape(-1, 3)[part == 0].reshape(-1, 6, 3).mean(axis=1)
    np.testing.assert_allclose(markers, bone_worlds(rig)[:, :3, 3], atol=5e-5)
    pathglide.clear_bake(rig, bone="Hand")
    assert "Rig.Hand.motion" not in bpy.data.objects
