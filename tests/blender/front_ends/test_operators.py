"""Operators and panel registration: Blender conventions, poll messages, undo-friendly."""

from __future__ import annotations

import re

import bpy
import numpy as np
import pytest

import pathglide
from pathglide.addon.bake import BakeRequest, bake
from pathglide.addon.ui import operators, panels, presets
from pathglide.addon.ui import orientation as orientation_ui
from pathglide.core.requests.options import read_options

import scenes


def select(*objs, active=None):
    for o in bpy.context.view_layer.objects:
        o.select_set(False)
    for o in objs:
        o.select_set(True)
    bpy.context.view_layer.objects.active = active or (objs[0] if objs else None)


def setup_follower(name="Follower", path=None, start=1, end=20):
    obj = scenes.empty(name)
    s = obj.pathglide
    s.path = path
    s.use_scene_range = False
    s.frame_start, s.frame_end = start, end
    return obj


def test_naming_and_options_follow_blender_conventions():
    for cls in operators.CLASSES + presets.CLASSES + orientation_ui.CLASSES:
        if issubclass(cls, bpy.types.Operator):
            assert cls.__name__.startswith("PATHGLIDE_OT_") and cls.bl_idname.startswith("pathglide.")
            assert "REGISTER" in cls.bl_options
    for cls in (operators.PATHGLIDE_OT_bake, operators.PATHGLIDE_OT_clear_bake):
        assert cls.bl_options == {"REGISTER", "UNDO"}
    for cls in panels.CLASSES:
        assert cls.__name__.startswith("VIEW3D_PT_pathglide")
        assert (cls.bl_space_type, cls.bl_region_type, cls.bl_category) == ("VIEW_3D", "UI", "Pathglide")
        assert getattr(bpy.types, cls.__name__, None) is not None
    # Every sub-panel hangs under a panel registered before it.
    names = [c.__name__ for c in panels.CLASSES]
    for k, cls in enumerate(panels.CLASSES[1:], start=1):
        assert cls.bl_parent_id in names[:k]
    for cls in panels.CLASSES[1:]:
        if cls.bl_parent_id != "VIEW3D_PT_pathglide":  # a sub-sub-panel: at most two levels deep
            assert getattr(panels, cls.bl_parent_id).bl_parent_id == "VIEW3D_PT_pathglide"


@pytest.mark.parametrize(
    "situation, message",
    [
        ("nothing", "Select the object to move along a path"),
        ("no path", "Choose a path (a curve object) or a track to fit for the active object"),
    ],
)
def test_bake_poll_says_why_it_is_disabled(situation, message):
    if situation == "no path":
        select(scenes.empty())
    assert not bpy.ops.pathglide.bake.poll()
    with pytest.raises(RuntimeError, match=re.escape(message)):
        bpy.ops.pathglide.bake()


def test_clear_poll_says_why():
    select(scenes.empty())
    with pytest.raises(RuntimeError, match="has no Pathglide bake to clear"):
        bpy.ops.pathglide.clear_bake()


def test_bake_operator_bakes_active_and_selected_with_their_own_settings():
    path = scenes.bezier_curve("Path")
    a = setup_follower("A", path, 1, 20)
    b = setup_follower("B", path, 5, 30)
    b.pathglide.timing = "CONSTANT"
    plain = scenes.empty("NoPath")
    select(a, b, plain, active=a)
    assert bpy.ops.pathglide.bake() == {"FINISHED"}
    np.testing.assert_array_equal(scenes.keys(a, "location", 0)[:, 0], np.arange(1, 21))
    np.testing.assert_array_equal(scenes.keys(b, "location", 0)[:, 0], np.arange(5, 31))
    assert plain.animation_data is None
    assert bpy.ops.pathglide.clear_bake() == {"FINISHED"}
    assert not a.pathglide.record.is_baked and not b.pathglide.record.is_baked


def test_a_failing_bake_raises_through_report_and_changes_nothing():
    path = scenes.bezier_curve("Path")
    a = setup_follower("A", path)
    a.pathglide.orientation = "LOOK_AT"
    a.pathglide.look_at_object = a
    before = scenes.fcurve_snapshot()
    select(a)
    with pytest.raises(RuntimeError, match="'A' cannot look at itself"):
        bpy.ops.pathglide.bake()
    assert scenes.fcurve_snapshot() == before


def test_look_at_without_a_target_is_reported():
    path = scenes.bezier_curve("Path")
    a = setup_follower("A", path)
    a.pathglide.orientation = "LOOK_AT"
    select(a)
    with pytest.raises(RuntimeError, match="needs a target"):
        bpy.ops.pathglide.bake()


def test_presets_apply_save_and_remove():
    obj = scenes.empty()
    select(obj)
    bpy.ops.pathglide.preset_apply(name="constant-speed")
    assert obj.pathglide.timing == "CONSTANT"
    bpy.ops.pathglide.preset_apply(name="camera-look-at")
    assert (obj.pathglide.orientation, obj.pathglide.forward_axis) == ("LOOK_AT", "NEG_Z")
    obj.pathglide.forward_axis = "POS_X"
    bpy.ops.pathglide.preset_add(label="My Sideways", description_text="x forward")
    mine = presets.all_presets()["my-sideways"]
    assert mine.is_user and mine.values["forward_axis"] == "+X" and mine.description == "x forward"
    obj.pathglide.forward_axis = "AUTO"
    bpy.ops.pathglide.preset_apply(name="my-sideways")
    assert obj.pathglide.forward_axis == "POS_X"
    bpy.ops.pathglide.preset_remove(name="my-sideways")
    assert "my-sideways" not in presets.all_presets()
    with pytest.raises(RuntimeError, match="factory preset"):
        bpy.ops.pathglide.preset_remove(name="ease-in-out")
    with pytest.raises(RuntimeError, match="no motion preset called 'nope'"):
        bpy.ops.pathglide.preset_apply(name="nope")


def test_every_property_the_panels_draw_exists_on_the_settings():
    """Panels cannot be drawn headless; at least every `prop(settings, "name")` they make
    must name a real property (a typo would leave an empty row or raise in the UI)."""
    import ast
    import inspect

    from pathglide.addon.settings import properties
    from pathglide.addon.ui import orientation as orientation_ui
    from pathglide.addon.ui import panels

    names = set(properties.PATHGLIDE_PG_settings.bl_rna.properties.keys())
    used = set()
    for module in (panels, orientation_ui):
        for node in ast.walk(ast.parse(inspect.getsource(module))):
            if (
                isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute) and node.func.attr == "prop"
                and len(node.args) >= 2 and isinstance(node.args[0], ast.Name) and node.args[0].id == "settings"
                and isinstance(node.args[1], ast.Constant)
            ):
                used.add(node.args[1].value)
    assert len(used) > 30
    assert used <= names, sorted(used - names)


def test_the_panels_orientation_settings_reach_the_bake(tmp_path):
    """Set the Orientation, Centre of Interest and Roll and Banking settings as a user
    would, bake with the operator, and check the result against the world matrices."""
    import json
    import math

    path = scenes.bezier_curve("Path")
    cam = scenes.camera("Cam")  # camera-like: -Z forward, +Y up
    s = cam.pathglide
    s.path, s.use_scene_range, s.frame_start, s.frame_end = path, False, 1, 30
    target = scenes.empty("Target")
    target.location = (0.0, 0.0, 8.0)
    s.orientation = "LOOK_AT"
    s.look_at_object = target
    s.roll = math.radians(15.0)
    select(cam)
    assert bpy.ops.pathglide.bake() == {"FINISHED"}
    m = scenes.world_matrices(cam, [1, 15, 30])
    for mat in m:
        view = -mat[:3, 2]
        to_target = np.array(target.location) - mat[:3, 3]
        np.testing.assert_allclose(view, to_target / np.linalg.norm(to_target), atol=1e-5)
    assert cam.pathglide.record.max_angular_velocity > 0

    # Look ahead with averaging, an object's axis as up, banking, roll keys from a CSV.
    s.orientation = "LOOK_AHEAD"
    s.ahead, s.ahead_points, s.ahead_spacing = 2.0, 3, 0.5
    s.up_kind, s.up_object, s.up_object_axis = "OBJECT_AXIS", target, "POS_Y"
    s.bank, s.bank_limit, s.bank_smooth = 1.0, math.radians(20.0), 2.0
    csv = tmp_path / "roll.csv"
    csv.write_text("x,degrees\n0,0\n1,10\n")
    assert bpy.ops.pathglide.roll_keys_import(filepath=str(csv)) == {"FINISHED"}
    assert json.loads(s.roll_keys_json) == [[0.0, 0.0], [1.0, 10.0]]
    from pathglide.addon.settings.options import settings_to_options
    from pathglide.core.orientation.up import UpReference

    options = settings_to_options(s)
    assert options.up == UpReference(object="Target", axis="+Y") and options.roll_keys == ((0.0, 0.0), (1.0, 10.0))
    spec = options.orientation_spec()
    assert (spec.method, spec.ahead, spec.points, spec.spacing, spec.bank) == ("look-ahead", 2.0, 3, 0.5, 1.0)
    assert math.isclose(spec.bank_limit, 20.0, rel_tol=1e-6) and math.isclose(spec.roll, 15.0, rel_tol=1e-6)
    assert bpy.ops.pathglide.bake() == {"FINISHED"}
    assert all(np.isfinite(scenes.keys(cam, "rotation_quaternion", i)).all() for i in range(4))

    bad = tmp_path / "bad.csv"
    bad.write_text("x,degrees\n0,0\n0,5\n")  # not increasing
    with pytest.raises(RuntimeError, match="increasing order"):
        bpy.ops.pathglide.roll_keys_import(filepath=str(bad))
    assert json.loads(s.roll_keys_json) == [[0.0, 0.0], [1.0, 10.0]]  # unchanged
    assert bpy.ops.pathglide.roll_keys_clear() == {"FINISHED"} and s.roll_keys_json == ""


def test_orientation_keys_given_as_rows_survive_the_panel_round_trip():
    from pathglide.addon.settings.options import settings_to_options

    path = scenes.bezier_curve("Path")
    obj = scenes.empty("Keyed")
    rows = [[1, 0, 0, 0], [40, 0, 0, 90]]
    pathglide.bake(obj, path, frames=(1, 40), orientation="keys:interp=slerp,by=frame", orientation_keys=rows)
    again = settings_to_options(obj.pathglide)
    assert again.orientation_method == "keys" and again.resolved_orientation.interp == "slerp"
    np.testing.assert_allclose(np.array(again.orientation_keys), np.array(read_options(
        {"orientation": "keys", "orientation_keys": rows}, "test").orientation_keys))
    before = scenes.world_matrices(obj, [1, 20, 40])
    bake([BakeRequest([obj], again)])  # re-bake from the panel's settings: the same motion
    np.testing.assert_allclose(scenes.world_matrices(obj, [1, 20, 40]), before, atol=1e-6)


def test_the_path_picker_offers_every_kind_of_path():
    from pathglide.addon.settings.properties import is_path_object

    settings = scenes.empty("Rider").pathglide
    mesh = scenes.mesh_chain("Chain", np.array([[0, 0, 0], [1, 0, 0], [2, 1, 0]], float))
    curves = scenes.curves_object([[0, 0, 0], [1, 1, 0], [2, 0, 1], [3, 1, 1]])
    assert all(is_path_object(settings, o) for o in (scenes.bezier_curve("Path"), mesh, curves))
    assert not is_path_object(settings, scenes.camera("Cam"))
