"""Bad input gets a clear message that names the thing at fault, and changes nothing."""

from __future__ import annotations

import bpy
import pytest

import pathglide
from pathglide.core.errors import InvalidParameterError

import scenes


def assert_refused(match, *args, **kwargs):
    before = scenes.fcurve_snapshot()
    with pytest.raises((pathglide.BakeError, InvalidParameterError), match=match):
        pathglide.bake(*args, **kwargs)
    assert scenes.fcurve_snapshot() == before


def test_path_is_not_a_curve():
    cam = scenes.camera("Cam")
    assert_refused(r"The path 'Cam' is a camera object; choose a curve, a mesh whose edges form a chain",
                   scenes.empty(), cam, frames=(1, 10))


def test_path_is_an_empty_mesh():
    mesh = scenes.link(bpy.data.objects.new("Ground", bpy.data.meshes.new("Ground")))
    assert_refused(r"The mesh 'Ground': The mesh has no vertices", scenes.empty(), mesh, frames=(1, 10))


def test_empty_curve():
    cu = scenes.link(bpy.data.objects.new("Nothing", bpy.data.curves.new("Nothing", "CURVE")))
    assert_refused(r"The curve 'Nothing' is empty \(it has no splines\)", scenes.empty(), cu, frames=(1, 10))


def test_zero_length_path():
    pts = [(1, 1, 1)] * 3
    path = scenes.bezier_curve("Dot", pts, pts, pts)
    assert_refused(r"Spline 0 of the curve 'Dot': The path has zero length", scenes.empty(), path, frames=(1, 10))


def test_single_point():
    path = scenes.bezier_curve("One", [(0, 0, 0)], [(0, 0, 0)], [(1, 0, 0)])
    assert_refused(r"Spline 0 of the curve 'One' has 1 point\(s\); a path needs at least two", scenes.empty(), path, frames=(1, 10))


def test_end_frame_before_start_frame():
    path = scenes.bezier_curve("Path")
    assert_refused(r"The end frame \(5\) must be after the start frame \(20\)", scenes.empty(), path, frames=(20, 5))


def test_one_frame_long_range():
    path = scenes.bezier_curve("Path")
    assert_refused(r"The end frame \(5\) must be after the start frame \(5\)", scenes.empty(), path, frames=(5, 5))


def test_the_object_is_the_path_itself():
    path = scenes.bezier_curve("Path")
    assert_refused(r"'Path' is the path itself; choose another object", path, path, frames=(1, 10))


def test_look_at_target_equal_to_the_object():
    path = scenes.bezier_curve("Path")
    cam = scenes.camera()
    assert_refused(r"'Camera' cannot look at itself", cam, path, frames=(1, 10), look_at=cam)


def test_names_that_do_not_exist_suggest_the_closest():
    scenes.bezier_curve("FlightPath")
    scenes.empty("Drone")
    assert_refused(r"There is no object called 'FlightPat' \(path\) \(did you mean 'FlightPath'\?\)", "Drone", "FlightPat", frames=(1, 10))
    assert_refused(r"There is no object called 'Dron' \(object\) \(did you mean 'Drone'\?\)", "Dron", "FlightPath", frames=(1, 10))
    assert_refused(r"No object in the scene matches 'Bird\*'", "Bird*", "FlightPath", frames=(1, 10))


def test_nurbs_with_order_above_its_point_count():
    # points.add() does not clamp the default order 4 down to the 2 points.
    path = scenes.nurbs_curve("Nurbs", [(0, 0, 0, 1), (1, 0, 0, 1)])
    assert path.data.splines[0].order_u == 4
    assert_refused(r"Spline 0 of the curve 'Nurbs': .*order \(4\) is above its number of points \(2\)",
                   scenes.empty(), path, frames=(1, 10))


def test_nurbs_with_a_zero_weight():
    # Points made from Python start with weight 0, which Blender draws at the origin.
    path = scenes.nurbs_curve("Nurbs", [(0, 0, 0, 1), (1, 0, 0, 0), (2, 1, 0, 1), (3, 1, 0, 1)])
    assert_refused(r"point 1 has NURBS weight 0; weights must be positive", scenes.empty(), path, frames=(1, 10))


def test_linked_library_object(tmp_path):
    # A library file with an object in it, linked into a fresh file.
    scenes.empty("LibThing")
    lib = tmp_path / "library.blend"
    bpy.ops.wm.save_as_mainfile(filepath=str(lib), copy=True)
    bpy.ops.wm.read_factory_settings(use_empty=True)
    with bpy.data.libraries.load(str(lib), link=True) as (src, dst):
        dst.objects = ["LibThing"]
    linked = dst.objects[0]
    bpy.context.scene.collection.objects.link(linked)
    path = scenes.bezier_curve("Path")
    assert_refused(r"'LibThing' is linked from the library .*library.blend'; make it local", linked, path, frames=(1, 10))


def test_one_bad_object_means_nothing_is_baked():
    path = scenes.bezier_curve("Path")
    good, bad = scenes.empty("Good"), scenes.camera("Bad")
    assert_refused(r"'Bad' cannot look at itself", [good, bad], path, frames=(1, 10), look_at="Bad")
    assert good.animation_data is None


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(timing="warp"), "Unknown timing 'warp'"),
        (dict(orientation="spin"), "Unknown orientation 'spin'"),
        (dict(forward_axis="+Q"), "`forward_axis` must be one of"),
        (dict(rotation="matrix"), "`rotation` must be one of"),
        (dict(spline=-2), "spline index"),
        (dict(spline=5), r"has 1 spline\(s\), numbered 0 to 0; there is no spline 5"),
    ],
)
def test_invalid_options(kwargs, match):
    path = scenes.bezier_curve("Path")
    assert_refused(match, scenes.empty(), path, frames=(1, 10), **kwargs)


def test_frames_outside_blenders_range_are_refused():
    path = scenes.bezier_curve("Path")
    with pytest.raises(InvalidParameterError, match="outside Blender's frame range"):
        pathglide.bake(scenes.empty(), path, frames=(1, 2**25))
