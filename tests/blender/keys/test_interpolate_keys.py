"""Interpolate Keys in Blender: Blender's own F-Curve evaluation equals the family, keys stay
where they were, rotations are interpolated as rotations, Restore Keys gives the original
keys back exactly, and bad input changes nothing."""

from __future__ import annotations

import hashlib
import json
import os
import subprocess
import sys
from pathlib import Path

import bpy
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.interpolate import CubicSpline
from scipy.spatial.transform import Rotation, Slerp

import pathglide
from pathglide.addon.bake.interpolate import RECORD
from pathglide.core.datapaths import escape_identifier
from pathglide.core.errors import PathglideError
from pathglide.core.keys.evaluation import evaluate
from pathglide.core.keys.slopes import bezier_keys

import scenes

PATHGLIDE = Path(sys.executable).with_name("pathglide")
FRAMES = np.array([1.0, 4.0, 11.0, 13.0, 20.0, 31.0])
VALUES = np.array([0.0, 2.5, -1.0, 0.5, 3.0, 1.0])
KEY_PROPS = (("co", 2), ("handle_left", 2), ("handle_right", 2), ("interpolation", 1), ("easing", 1),
             ("handle_left_type", 1), ("handle_right_type", 1), ("type", 1), ("back", 1), ("amplitude", 1),
             ("period", 1))


def keyed(name="Probe", path="location", index=2, frames=FRAMES, values=VALUES, obj=None):
    """An empty with keys inserted the user's way (keyframe_insert)."""
    obj = obj or scenes.empty(name)
    for f, v in zip(frames, values):
        if path.startswith('["'):
            obj[path[2:-2]] = float(v)
            obj.keyframe_insert(path, frame=float(f))
        else:
            getattr(obj, path)[index] = v
            obj.keyframe_insert(path, index=index, frame=float(f))
    return obj


def state(idb, path, index):
    """Every stored property of every key of one F-Curve (exact, as Blender stores them)."""
    fc = scenes.fcurve(idb, path, index)
    kp = fc.keyframe_points
    out = {}
    for name, width in KEY_PROPS:
        dtype = np.float32 if name in ("co", "handle_left", "handle_right", "back", "amplitude", "period") else np.int32
        buf = np.empty(width * len(kp), dtype)
        kp.foreach_get(name, buf)
        out[name] = buf.tolist()
    out["extrapolation"] = fc.extrapolation
    return out


def blender_curve(idb, path, index, at):
    fc = scenes.fcurve(idb, path, index)
    return np.array([fc.evaluate(float(f)) for f in at])


def sub_frames(frames=FRAMES, per=7):
    return np.linspace(frames[0], frames[-1], per * int(frames[-1] - frames[0]) + 1)


def float32_close(actual, expected, scale=None):
    # Keys, handles and Blender's evaluation are float32: a few ulps (6e-8) of the values' size.
    scale = np.abs(expected).max() if scale is None else scale
    np.testing.assert_allclose(actual, expected, rtol=0, atol=2e-6 * max(scale, 1.0))


# ---------------------------------------------------------------------------- the family, exactly
@pytest.mark.parametrize("family, ends", [
    ("catmull-rom", "natural"), ("catmull-rom:tension=0.4", "extrapolate"),
    ("kochanek-bartels:tension=0.5,continuity=-0.3,bias=0.2", "natural"),
    ("natural-cubic", "natural"), ("natural-cubic", "not-a-knot"), ("parabolic", "not-a-knot"),
    ("bspline", "natural"), ("lagrange", "natural"), ("linear", "natural"),
])
def test_blender_evaluates_the_family(family, ends):
    obj = keyed()
    report = pathglide.interpolate_keys(obj, "location[2]", family, ends=ends)
    at = sub_frames()
    reference = evaluate(bezier_keys(FRAMES, VALUES, family, ends=ends), at)[:, 0]
    float32_close(blender_curve(obj, "location", 2, at), reference)
    co = scenes.keys(obj, "location", 2)
    if family.startswith("lagrange"):
        assert report["channels"][0]["keys_after"] >= len(FRAMES)
        assert set(FRAMES) <= set(co[:, 0].tolist())
    elif family != "bspline":  # the keys stay where they were (the B-spline approximates)
        np.testing.assert_array_equal(co[:, 0], FRAMES.astype(np.float32))
        np.testing.assert_array_equal(co[:, 1], VALUES.astype(np.float32))
    fc = scenes.fcurve(obj, "location", 2)
    assert {(k.interpolation, k.handle_left_type, k.handle_right_type) for k in fc.keyframe_points} == {("BEZIER", "FREE", "FREE")}


@pytest.mark.parametrize("ends", ["natural", "not-a-knot"])
def test_natural_cubic_is_scipys_cubic_spline(ends):
    obj = keyed()
    pathglide.interpolate_keys(obj, ["location[2]"], "natural-cubic", ends=ends)
    at = sub_frames()
    expected = CubicSpline(FRAMES, VALUES, bc_type=ends)(at)
    float32_close(blender_curve(obj, "location", 2, at), expected, np.abs(VALUES).max())


def test_catmull_rom_tangents_in_closed_form():
    # Uneven keys: the slope at an inner key is the central difference (y[i+1]-y[i-1])/(t[i+1]-t[i-1]).
    obj = keyed()
    pathglide.interpolate_keys(obj, ["location[2]"], "catmull-rom")
    fc = scenes.fcurve(obj, "location", 2)
    for i in range(1, len(FRAMES) - 1):
        k = fc.keyframe_points[i]
        slope = (VALUES[i + 1] - VALUES[i - 1]) / (FRAMES[i + 1] - FRAMES[i - 1])
        assert (k.handle_right[1] - k.co[1]) / (k.handle_right[0] - k.co[0]) == pytest.approx(slope, abs=1e-5)
        assert k.handle_right[0] - k.co[0] == pytest.approx((FRAMES[i + 1] - FRAMES[i]) / 3, abs=1e-5)


def test_per_key_tcb_from_rows():
    obj = keyed()
    rows = [(4, 0.9, 0, 0), (13, -0.5, 0.5, -0.2)]
    pathglide.interpolate_keys(obj, ["location[2]"], "kochanek-bartels", key_params=rows)
    params = {"tension": np.array([0, 0.9, 0, -0.5, 0, 0.0]), "continuity": np.array([0, 0, 0, 0.5, 0, 0.0]),
              "bias": np.array([0, 0, 0, -0.2, 0, 0.0])}
    at = sub_frames()
    reference = evaluate(bezier_keys(FRAMES, VALUES, "kochanek-bartels", key_params=params), at)[:, 0]
    float32_close(blender_curve(obj, "location", 2, at), reference, 3)


def test_hermite_keeps_the_slopes_of_the_handles():
    obj = keyed()
    fc = scenes.fcurve(obj, "location", 2)
    before = [((k.co[1] - k.handle_left[1]) / (k.co[0] - k.handle_left[0])) for k in fc.keyframe_points]
    pathglide.interpolate_keys(obj, ["location[2]"], "hermite")
    after = [((k.co[1] - k.handle_left[1]) / (k.co[0] - k.handle_left[0])) for k in fc.keyframe_points]
    np.testing.assert_allclose(after, before, atol=1e-5)


# ---------------------------------------------------------------------------- any property
def test_custom_property_pose_bone_light_and_shape_key():
    obj = keyed(path='["joint"]')
    arm_data = bpy.data.armatures.new("Arm")
    arm = scenes.link(bpy.data.objects.new("Arm", arm_data))
    bpy.context.view_layer.objects.active = arm
    bpy.ops.object.mode_set(mode="EDIT")
    bone = arm_data.edit_bones.new("Forearm")
    bone.head, bone.tail = (0, 0, 0), (0, 1, 0)
    bpy.ops.object.mode_set(mode="OBJECT")
    pb = arm.pose.bones["Forearm"]
    for f, v in zip(FRAMES, VALUES):
        pb.location[0] = v
        pb.keyframe_insert("location", index=0, frame=float(f))
    lamp = scenes.link(bpy.data.objects.new("Lamp", bpy.data.lights.new("Lamp", "POINT")))
    for f, v in zip(FRAMES, VALUES):
        lamp.data.energy = 100 + 10 * v
        lamp.data.keyframe_insert("energy", frame=float(f))
    me = bpy.data.meshes.new("Face")
    me.from_pydata([(0, 0, 0), (1, 0, 0), (0, 1, 0)], [], [(0, 1, 2)])
    face = scenes.link(bpy.data.objects.new("Face", me))
    face.shape_key_add(name="Basis")
    smile = face.shape_key_add(name="Smile")
    for f, v in zip(FRAMES, VALUES):
        smile.value = (v + 1) / 4
        smile.keyframe_insert("value", frame=float(f))
    at = sub_frames()
    pathglide.interpolate_keys(obj, '["joint"]', "natural-cubic")
    float32_close(blender_curve(obj, '["joint"]', 0, at), CubicSpline(FRAMES, VALUES, bc_type="natural")(at), 3)
    pathglide.interpolate_keys("Arm", "location[0]", "natural-cubic", bone="Forearm")
    float32_close(blender_curve(arm, 'pose.bones["Forearm"].location', 0, at),
                  CubicSpline(FRAMES, VALUES, bc_type="natural")(at), 3)
    pathglide.interpolate_keys("Lamp", "data.energy", "natural-cubic")
    float32_close(blender_curve(lamp.data, "energy", 0, at), CubicSpline(FRAMES, 100 + 10 * VALUES, bc_type="natural")(at), 130)
    key = me.shape_keys
    pathglide.interpolate_keys("Face", 'data.shape_keys.key_blocks["Smile"].value', "natural-cubic")
    float32_close(blender_curve(key, 'key_blocks["Smile"].value', 0, at),
                  CubicSpline(FRAMES, (VALUES + 1) / 4, bc_type="natural")(at), 1)
    assert pathglide.restore_keys("Lamp") == ["data.energy[0]"]
    assert pathglide.restore_keys("Face") == ['data.shape_keys.key_blocks["Smile"].value[0]']


def test_core_escapes_names_as_blender_does():
    names = [chr(c) for c in range(1, 400)] + ['Hand "L" \\1', "a\tb\nc", "Ünïcode€", ""]
    assert [escape_identifier(n) for n in names] == [bpy.utils.escape_identifier(n) for n in names]


def test_bone_names_with_quotes_and_backslashes():
    # A bone's data path escapes its name: pose.bones["Hand \"L\" \\1"].location.
    name = 'Hand "L" \\1'
    arm_data = bpy.data.armatures.new("Arm")
    arm = scenes.link(bpy.data.objects.new("Arm", arm_data))
    bpy.context.view_layer.objects.active = arm
    bpy.ops.object.mode_set(mode="EDIT")
    bone = arm_data.edit_bones.new(name)
    bone.head, bone.tail = (0, 0, 0), (0, 1, 0)
    bpy.ops.object.mode_set(mode="OBJECT")
    pb = arm.pose.bones[name]
    for f, v in zip(FRAMES, VALUES):
        pb.location[0] = v
        pb.keyframe_insert("location", index=0, frame=float(f))
    escaped = bpy.utils.escape_identifier(name)
    assert escaped != name
    at = sub_frames()
    pathglide.interpolate_keys("Arm", "location[0]", "natural-cubic", bone=name)
    float32_close(blender_curve(arm, f'pose.bones["{escaped}"].location', 0, at),
                  CubicSpline(FRAMES, VALUES, bc_type="natural")(at), 3)
    assert pathglide.restore_keys("Arm") == [f'pose.bones["{escaped}"].location[0]']


# ---------------------------------------------------------------------------- rotations
def quaternion_keys(obj, frames, quats):
    obj.rotation_mode = "QUATERNION"
    for f, q in zip(frames, quats):
        obj.rotation_quaternion = q
        obj.keyframe_insert("rotation_quaternion", frame=float(f))


def test_quaternions_are_slerped_as_rotations():
    obj = scenes.empty("Spinner")
    frames = np.array([1.0, 9.0, 14.0, 30.0])
    rots = Rotation.from_euler("xyz", [[0, 0, 0], [80, 10, 0], [100, 60, 20], [-30, 120, 170]], degrees=True)
    wxyz = rots.as_quat(canonical=False)[:, [3, 0, 1, 2]]
    quaternion_keys(obj, frames, wxyz)
    report = pathglide.interpolate_keys(obj, "rotation_quaternion", rotation="slerp")
    assert {c["written"] for c in report["channels"]} == {"per-frame"}
    at = np.arange(1, 31, dtype=float)
    q = np.column_stack([scenes.keys(obj, "rotation_quaternion", i)[:, 1] for i in range(4)])
    np.testing.assert_array_equal(scenes.keys(obj, "rotation_quaternion", 0)[:, 0], at)
    expected = Slerp(frames, rots)(at)
    got = Rotation.from_quat(q[:, [1, 2, 3, 0]])
    assert (got.inv() * expected).magnitude().max() < 1e-5
    assert (np.sum(q[1:] * q[:-1], axis=1) > 0).all()  # one hemisphere
    pathglide.restore_keys(obj)
    assert len(scenes.keys(obj, "rotation_quaternion", 0)) == 4


def test_euler_keys_stay_continuous():
    obj = scenes.empty("Tumbler")
    obj.rotation_mode = "ZXY"
    frames = [1.0, 10.0, 20.0, 30.0]
    angles = np.radians([[0, 0, 0], [170, 20, 90], [190, -30, 200], [350, 10, 300]])
    for f, e in zip(frames, angles):
        obj.rotation_euler = e
        obj.keyframe_insert("rotation_euler", frame=f)
    pathglide.interpolate_keys(obj, "rotation_euler[1]", rotation="squad")  # one component: the whole rotation
    e = np.column_stack([scenes.keys(obj, "rotation_euler", i)[:, 1] for i in range(3)])
    assert np.abs(np.diff(e, axis=0)).max() < np.radians(40)  # no jumps of 2 pi or the Euler twin
    at = np.array(frames)
    mats = [np.array(_euler_matrix(row, "ZXY")) for row in e[(at - 1).astype(int)]]
    keys = [np.array(_euler_matrix(row, "ZXY")) for row in angles]
    np.testing.assert_allclose(mats, keys, atol=1e-5)  # the rotations at the keys are the keys'


def _euler_matrix(angles, order):
    import mathutils

    return mathutils.Euler(angles, order).to_matrix()


# ---------------------------------------------------------------------------- Restore Keys
_frames = st.lists(st.integers(-40, 200), min_size=2, max_size=12, unique=True).map(sorted)


@settings(max_examples=15)
@given(frames=_frames, data=st.data())
def test_restore_gives_back_the_original_keys_exactly(frames, data):
    bpy.ops.wm.read_factory_settings(use_empty=True)
    values = data.draw(st.lists(st.floats(-1e3, 1e3, width=32), min_size=len(frames), max_size=len(frames)))
    obj = keyed(frames=np.array(frames, float) + 0.25, values=values)
    fc = scenes.fcurve(obj, "location", 2)
    kinds = ["AUTO_CLAMPED", "AUTO", "VECTOR", "ALIGNED", "FREE"]
    for k in fc.keyframe_points:
        k.handle_left_type = k.handle_right_type = data.draw(st.sampled_from(kinds))
        k.interpolation = data.draw(st.sampled_from(["BEZIER", "LINEAR", "CONSTANT", "BACK", "ELASTIC"]))
        k.easing = data.draw(st.sampled_from(["AUTO", "EASE_IN", "EASE_OUT"]))
        k.type = data.draw(st.sampled_from(["KEYFRAME", "BREAKDOWN", "EXTREME"]))
    fc.update()
    before = state(obj, "location", 2)
    pathglide.interpolate_keys(obj, "location[2]", data.draw(st.sampled_from(["catmull-rom", "natural-cubic", "bspline"])))
    pathglide.interpolate_keys(obj, "location[2]", "lagrange" if len(frames) < 8 else "kochanek-bartels:bias=0.5")
    assert pathglide.restore_keys(obj) == ["location[2]"]  # the first original, after two interpolations
    assert state(obj, "location", 2) == before
    assert RECORD not in obj.animation_data.action


def test_restore_survives_save_and_reload(tmp_path):
    obj = keyed()
    before = state(obj, "location", 2)
    pathglide.interpolate_keys(obj, "location[2]", "natural-cubic")
    path = tmp_path / "k.blend"
    bpy.ops.wm.save_as_mainfile(filepath=str(path))
    bpy.ops.wm.open_mainfile(filepath=str(path))
    assert pathglide.restore_keys("Probe", "location") == ["location[2]"]
    assert state(bpy.data.objects["Probe"], "location", 2) == before
    assert pathglide.restore_keys("Probe") == []


# ---------------------------------------------------------------------------- speed control
def test_speed_control_moves_through_the_key_poses():
    from pathglide.core.keys.poses import retime_poses
    from pathglide.core.timing import TIMINGS

    obj = keyed(index=0)
    keyed(obj=obj, index=1, values=VALUES[::-1])
    report = pathglide.interpolate_keys(obj, "location", "catmull-rom", timing="constant", frames=(1, 60))
    assert {c["written"] for c in report["channels"]} == {"per-frame"}
    xy = np.column_stack([scenes.keys(obj, "location", i)[:, 1] for i in (0, 1)])
    np.testing.assert_array_equal(scenes.keys(obj, "location", 0)[:, 0], np.arange(1, 61))
    expected = retime_poses(FRAMES, np.column_stack([VALUES, VALUES[::-1]]), "catmull-rom", TIMINGS.parse("constant"),
                            1, 60, np.arange(1, 61))
    float32_close(xy, expected)
    np.testing.assert_allclose(xy[[0, -1]], [[VALUES[0], VALUES[-1]], [VALUES[-1], VALUES[0]]], atol=1e-5)
    steps = np.linalg.norm(np.diff(xy, axis=0), axis=1)
    # Constant speed in value space: equal chords, but where the curve turns sharply within a frame.
    assert np.mean(np.abs(steps / np.median(steps) - 1) < 0.025) > 0.9
    pathglide.restore_keys(obj)
    np.testing.assert_array_equal(scenes.keys(obj, "location", 0)[:, 0], FRAMES.astype(np.float32))


# ---------------------------------------------------------------------------- the command line
def test_cli_end_to_end(tmp_path):
    keyed()
    src = tmp_path / "in.blend"
    bpy.ops.wm.save_as_mainfile(filepath=str(src), copy=True)
    digest = hashlib.sha256(src.read_bytes()).hexdigest()
    out, rep, back = tmp_path / "out.blend", tmp_path / "r.json", tmp_path / "back.blend"
    env = {**os.environ, "BLENDER_USER_RESOURCES": str(tmp_path / "user")}
    res = subprocess.run([str(PATHGLIDE), "interpolate", str(src), "-o", str(out), "--object", "Probe", "--channel",
                          "location[2]", "--family", "natural-cubic", "--report", str(rep)],
                         capture_output=True, text=True, timeout=300, env=env)
    assert res.returncode == 0, res.stderr
    assert "Interpolated 1 channel(s) of 'Probe' by natural-cubic" in res.stdout
    assert hashlib.sha256(src.read_bytes()).hexdigest() == digest
    report = json.loads(rep.read_text())
    assert report["channels"][0]["channel"] == "location[2]" and report["output"] == str(out)
    bpy.ops.wm.open_mainfile(filepath=str(out))
    at = sub_frames()
    float32_close(blender_curve(bpy.data.objects["Probe"], "location", 2, at),
                  CubicSpline(FRAMES, VALUES, bc_type="natural")(at), 3)
    res = subprocess.run([str(PATHGLIDE), "restore-keys", str(out), "-o", str(back), "--object", "Probe"],
                         capture_output=True, text=True, timeout=300, env=env)
    assert res.returncode == 0, res.stderr
    bpy.ops.wm.open_mainfile(filepath=str(src))
    original = state(bpy.data.objects["Probe"], "location", 2)
    bpy.ops.wm.open_mainfile(filepath=str(back))
    assert state(bpy.data.objects["Probe"], "location", 2) == original
    for flags, code, said in (
        (["--channel", "locaton[2]"], 1, "did you mean 'location[2]'"),
        (["--family", "kochanek-bartels:tension=1.5"], 2, "between -1 and 1"),
        (["--timing", "sine"], 2, "--frames"),
    ):
        res = subprocess.run([str(PATHGLIDE), "interpolate", str(src), "-o", str(tmp_path / "x.blend"), "--object",
                              "Probe", *flags], capture_output=True, text=True, timeout=300, env=env)
        assert res.returncode == code and said in res.stderr, res.stderr
        assert not (tmp_path / "x.blend").exists()


# ---------------------------------------------------------------------------- the Graph Editor
def graph_editor():
    win = bpy.context.window_manager.windows[0]
    area = win.screen.areas[0]
    area.type = "GRAPH_EDITOR"
    region = next(r for r in area.regions if r.type == "WINDOW")
    return bpy.context.temp_override(window=win, area=area, region=region)


def test_operators_in_the_graph_editor():
    obj = keyed()
    keyed(obj=obj, index=0, values=VALUES * 2)
    before = state(obj, "location", 0)
    obj.select_set(True)
    bpy.context.view_layer.objects.active = obj
    with graph_editor():
        for fc in scenes.all_fcurves(obj):
            fc.select = False
        assert not bpy.ops.pathglide.interpolate_keys.poll()
        with pytest.raises(RuntimeError, match="Select F-Curves with at least two keys"):
            bpy.ops.pathglide.interpolate_keys()
        scenes.fcurve(obj, "location", 0).select = True
        assert not bpy.ops.pathglide.restore_keys.poll()
        assert bpy.ops.pathglide.interpolate_keys(family="KOCHANEK_BARTELS", tension=0.3, bias=-0.2) == {"FINISHED"}
        at = sub_frames()
        reference = evaluate(bezier_keys(FRAMES, VALUES * 2, "kochanek-bartels:tension=0.3,bias=-0.2"), at)[:, 0]
        float32_close(blender_curve(obj, "location", 0, at), reference, 6)
        assert len(scenes.keys(obj, "location", 2)) == len(FRAMES) and scenes.fcurve(obj, "location", 2).keyframe_points[1].handle_left_type != "FREE"
        scenes.fcurve(obj, "location", 0).lock = True  # a locked F-Curve is not editable: not offered
        assert not bpy.ops.pathglide.interpolate_keys.poll()
        scenes.fcurve(obj, "location", 0).lock = False
        kp = scenes.fcurve(obj, "location", 0).keyframe_points
        kept_frame = kp[2].co[0]
        kp[2].co[0] = kp[1].co[0]  # an error is reported, and nothing changes
        kept = scenes.fcurve_snapshot()
        with pytest.raises(RuntimeError, match=r"location\[0\] of 'Probe' has two keys on frame 4"):
            bpy.ops.pathglide.interpolate_keys(family="NATURAL_CUBIC")
        assert scenes.fcurve_snapshot() == kept
        kp[2].co[0] = kept_frame
        assert bpy.ops.pathglide.restore_keys.poll()
        assert bpy.ops.pathglide.restore_keys() == {"FINISHED"}
    assert state(obj, "location", 0) == before


def test_menu_and_panel_are_registered():
    from pathglide.addon.ui import keys

    assert keys.GRAPH_PT_pathglide_keys.bl_space_type == "GRAPH_EDITOR"
    assert getattr(bpy.types, "GRAPH_PT_pathglide_keys", None) is not None
    for cls in (keys.PATHGLIDE_OT_interpolate_keys, keys.PATHGLIDE_OT_restore_keys):
        assert cls.bl_options == {"REGISTER", "UNDO"}
    assert keys.draw_key_menu in bpy.types.GRAPH_MT_key._dyn_ui_initialize()


# ---------------------------------------------------------------------------- bad input
def refused(match, *args, **kwargs):
    before = scenes.fcurve_snapshot()
    records = {a.name: a.get(RECORD) for a in bpy.data.actions}
    with pytest.raises(PathglideError, match=match):
        pathglide.interpolate_keys(*args, **kwargs)
    assert scenes.fcurve_snapshot() == before
    assert {a.name: a.get(RECORD) for a in bpy.data.actions} == records


def test_one_key():
    keyed(frames=[5.0], values=[1.0])
    refused(r"location\[2\] of 'Probe' has one key \(at frame 5\); there is nothing to interpolate", "Probe")


def test_keys_on_the_same_frame():
    obj = keyed()
    fc = scenes.fcurve(obj, "location", 2)
    fc.keyframe_points[2].co[0] = fc.keyframe_points[1].co[0]  # no update(): both stay
    refused(r"has two keys on frame 4", obj, "location[2]")


def test_a_channel_that_does_not_exist_suggests_the_closest():
    keyed()
    refused(r"'Probe' has no F-Curve 'location\[1\]' \(did you mean 'location\[2\]'\?\)", "Probe", "location[1]")
    refused(r"has no F-Curve 'rotaton_euler'", "Probe", "rotaton_euler")
    refused(r"There is no object called 'Prob'", "Prob")
    refused(r"'Probe' is not an armature; it has no bone 'Forearm'", "Probe", bone="Forearm")


def test_locked_and_driven_channels():
    obj = keyed()
    keyed(obj=obj, index=0)
    scenes.fcurve(obj, "location", 0).lock = True
    refused(r"location\[0\] of 'Probe' is locked", obj)
    scenes.fcurve(obj, "location", 0).lock = False
    obj.driver_add("location", 2)
    refused(r"location\[2\] of 'Probe' is controlled by a driver", obj, "location")


def test_nla_tweak_mode():
    obj = keyed()
    ad = obj.animation_data
    track = ad.nla_tracks.new()
    track.strips.new("S", 1, ad.action)
    ad.use_tweak_mode = True
    if not ad.use_tweak_mode:
        pytest.skip("tweak mode cannot be entered here")
    refused(r"is in NLA tweak mode", obj, "location[2]")


def test_a_linked_action(tmp_path):
    keyed()
    lib = tmp_path / "lib.blend"
    bpy.ops.wm.save_as_mainfile(filepath=str(lib), copy=True)
    bpy.ops.wm.read_factory_settings(use_empty=True)
    with bpy.data.libraries.load(str(lib), link=True) as (src, dst):
        dst.actions = list(src.actions)
    obj = scenes.empty("User")
    obj.animation_data_create().action = dst.actions[0]
    if hasattr(bpy.types, "ActionSlot") and obj.animation_data.action_slot is None:
        obj.animation_data.action_slot = dst.actions[0].slots[0]
    refused(r"The action 'ProbeAction' of 'User' is linked from a library", obj, "location[2]")


@pytest.mark.parametrize("family", ["kochanek-bartels:tension=1.5", "kochanek-bartels:bias=-2",
                                    "catmull-rom:tension=-1.01"])
def test_tcb_outside_minus_one_to_one(family):
    keyed()
    refused(r"must be between -1 and 1", "Probe", "location[2]", family)


def test_key_params_outside_minus_one_to_one_and_without_a_key():
    keyed()
    refused(r"continuity of the key at frame 4 must lie within \[-1, 1\]", "Probe", "location[2]", "kochanek-bartels",
            key_params=[(4, 0, 1.2, 0)])
    refused(r"`key_params` has a row for frame 5, where no channel has a key", "Probe", "location[2]",
            "kochanek-bartels", key_params=[(5, 0, 0, 0)])


def test_a_rotation_keyed_on_some_components():
    obj = scenes.empty("Half")
    for f in (1, 10):
        obj.rotation_euler = (f / 10, 0, 0)
        obj.keyframe_insert("rotation_euler", index=0, frame=f)
    refused(r"rotation_euler of 'Half' is keyed on 1 of its 3 components", obj)
