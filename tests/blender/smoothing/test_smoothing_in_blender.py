"""Smooth Path in real Blender: every source, the new curve, re-baking, the CLI; the
source never changes.  The expected points come from the core run on points read
here independently (world space computed with the object's matrix)."""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

import bpy
import numpy as np
import pytest

import pathglide
from pathglide.addon.cli import main
from pathglide.core.errors import PathglideError
from pathglide.core.smoothing import smooth_points

import scenes


def noisy(n: int = 80, seed: int = 0, scale: float = 0.05) -> np.ndarray:
    rng = np.random.default_rng(seed)
    t = np.linspace(0, 2 * np.pi, n)
    return np.stack([3 * t, 2 * np.sin(t), 0.5 * np.cos(2 * t)], axis=1) + rng.normal(0, scale, (n, 3))


def bezier_points(obj: bpy.types.Object) -> np.ndarray:
    bp = obj.data.splines[0].bezier_points
    co = np.empty(3 * len(bp), np.float32)
    bp.foreach_get("co", co)
    return co.reshape(-1, 3).astype(np.float64)


def poly_points(obj: bpy.types.Object) -> np.ndarray:
    pts = obj.data.splines[0].points
    co = np.empty(4 * len(pts), np.float32)
    pts.foreach_get("co", co)
    return co.reshape(-1, 4)[:, :3].astype(np.float64)


def world(obj: bpy.types.Object, local: np.ndarray) -> np.ndarray:
    m = np.array(obj.matrix_world)
    return local @ m[:3, :3].T + m[:3, 3]


def mesh_coords(obj: bpy.types.Object) -> np.ndarray:
    co = np.empty(3 * len(obj.data.vertices))
    obj.data.vertices.foreach_get("co", co)
    return co.reshape(-1, 3)


# ---------------------------------------------------------------------------- sources
def test_mesh_chain_becomes_a_new_smooth_curve_and_the_mesh_is_untouched():
    pts = noisy()
    order = np.random.default_rng(1).permutation(len(pts))  # vertex order differs from chain order
    inverse = np.argsort(order)
    me = bpy.data.meshes.new("Track")
    me.from_pydata([tuple(pts[i]) for i in order], [(int(inverse[i]), int(inverse[i + 1])) for i in range(len(pts) - 1)], [])
    obj = scenes.link(bpy.data.objects.new("Track", me))
    obj.location = (1, 2, 3)
    obj.rotation_euler = (0.2, 0.1, 0.7)
    obj.scale = (2, 2, 2)
    bpy.context.view_layer.update()
    before = mesh_coords(obj).copy()
    report = pathglide.smooth("Track", "gaussian:width=3,passes=2", curve="poly")
    curve = bpy.data.objects[report["curve"]]
    assert curve.name == "Track.smoothed" and curve.type == "CURVE"
    expected = smooth_points(world(obj, pts), "gaussian:width=3,passes=2")
    np.testing.assert_allclose(poly_points(curve), expected.points, atol=2e-5)
    assert report["max_moved"] == pytest.approx(expected.max_moved, rel=1e-5)
    assert report["rms_moved"] == pytest.approx(expected.rms_moved, rel=1e-5)
    np.testing.assert_array_equal(mesh_coords(obj), before)
    assert "edge chain" in report["description"]


def test_bezier_output_passes_through_the_smoothed_points():
    pts = noisy(60)
    scenes.mesh_chain("Track", pts)
    report = pathglide.smooth("Track", "cubic:ends=extrapolate")
    curve = bpy.data.objects[report["curve"]]
    assert curve.data.splines[0].type == "BEZIER"
    np.testing.assert_allclose(bezier_points(curve), smooth_points(pts, "cubic:ends=extrapolate").points, atol=2e-5)


def test_mesh_loop_gives_a_closed_curve():
    a = np.linspace(0, 2 * np.pi, 40, endpoint=False)
    pts = np.stack([np.cos(a), np.sin(a), 0 * a], axis=1) * 5 + np.random.default_rng(2).normal(0, 0.05, (40, 3))
    scenes.mesh_chain("Loop", pts, closed=True)
    report = pathglide.smooth("Loop", "average:passes=3")
    curve = bpy.data.objects[report["curve"]]
    assert report["closed"] and curve.data.splines[0].use_cyclic_u
    np.testing.assert_allclose(bezier_points(curve), smooth_points(pts, "average:passes=3", closed=True).points, atol=2e-5)


def test_branching_mesh_is_refused_by_vertex_and_nothing_is_added():
    me = bpy.data.meshes.new("Y")
    me.from_pydata([(0, 0, 0), (1, 0, 0), (2, 1, 0), (2, -1, 0), (3, 1, 0)], [(0, 1), (1, 2), (1, 3), (2, 4)], [])
    scenes.link(bpy.data.objects.new("Y", me))
    count = len(bpy.data.objects)
    with pytest.raises(PathglideError, match="Vertex 1 has 3 edges"):
        pathglide.smooth("Y", "average")
    assert len(bpy.data.objects) == count and len(bpy.data.curves) == 0


def test_curve_spline_points():
    pts = noisy(30)
    obj = scenes.poly_curve("Rail", [tuple(p) for p in pts])
    obj.location = (0, 0, 5)
    bpy.context.view_layer.update()
    report = pathglide.smooth("Rail", "box:width=4", curve="poly", name="Clean")
    assert report["curve"] == "Clean"
    np.testing.assert_allclose(poly_points(bpy.data.objects["Clean"]), smooth_points(pts + [0, 0, 5], "box:width=4").points, atol=2e-5)
    with pytest.raises(PathglideError, match="'Rail' has 1 spline"):
        pathglide.smooth("Rail", "average", spline=3)


def test_curves_object_points():
    pts = noisy(25, seed=3)
    scenes.curves_object([tuple(p) for p in pts])
    report = pathglide.smooth("Hair", "tent:width=2", curve="poly")
    np.testing.assert_allclose(poly_points(bpy.data.objects[report["curve"]]), smooth_points(pts, "tent:width=2").points, atol=2e-5)


def test_grease_pencil_stroke():
    a, b = noisy(50, seed=4), noisy(35, seed=5) + [0, 0, 3]
    obj = scenes.grease_pencil("Sketch", [a, b], cyclic=[False, True])
    obj.location = (1, 0, 0)
    bpy.context.view_layer.update()
    last = pathglide.smooth("Sketch", "gaussian:width=2", curve="poly")
    assert "stroke 1" in last["description"] and last["closed"]
    f32 = lambda p: p.astype(np.float32).astype(np.float64)  # noqa: E731 - strokes store float32
    np.testing.assert_allclose(poly_points(bpy.data.objects[last["curve"]]),
                               smooth_points(f32(b) + [1, 0, 0], "gaussian:width=2", closed=True).points, atol=2e-5)
    first = pathglide.smooth("Sketch", "cubic", stroke=0, curve="poly")
    np.testing.assert_allclose(poly_points(bpy.data.objects[first["curve"]]), smooth_points(f32(a) + [1, 0, 0], "cubic").points, atol=2e-5)
    with pytest.raises(PathglideError, match="'Sketch' has 2 stroke"):
        pathglide.smooth("Sketch", "cubic", stroke=5)


def test_grease_pencil_layer_transform_and_empty_drawings():
    pts = noisy(30, seed=7)
    obj = scenes.grease_pencil("Sketch", [pts])
    layer = obj.data.layers.active
    if hasattr(layer, "translation"):
        layer.translation = (0, 0, 100)  # the new Grease Pencil (4.3+)
    else:
        layer.location = (0, 0, 100)  # legacy (4.2)
    bpy.context.view_layer.update()
    report = pathglide.smooth("Sketch", "average", curve="poly")
    got = poly_points(bpy.data.objects[report["curve"]])
    np.testing.assert_allclose(got, smooth_points(pts.astype(np.float32) + [0, 0, 100], "average").points, atol=2e-4)
    scenes.grease_pencil("Blank", [])
    with pytest.raises(PathglideError, match="'Blank' has no strokes to smooth|no drawing"):
        pathglide.smooth("Blank", "average")


def shaky_camera(frames: int = 60, parent: bool = False) -> tuple[bpy.types.Object, np.ndarray]:
    cam = scenes.camera("HandHeld")
    pts = noisy(frames, seed=6, scale=0.08)
    scenes.keyframe_location(cam, range(1, frames + 1), [tuple(p) for p in pts])
    cam.rotation_euler = (1.2, 0, 0.3)
    cam.keyframe_insert("rotation_euler", frame=1)
    cam.rotation_euler = (1.3, 0, 0.9)
    cam.keyframe_insert("rotation_euler", frame=frames)
    if parent:
        rig = scenes.empty("Rig")
        rig.location = (0, 10, 0)
        rig.rotation_euler = (0, 0, 0.5)
        cam.parent = rig
    bpy.context.scene.frame_start, bpy.context.scene.frame_end = 1, frames
    bpy.context.view_layer.update()
    return cam, pts


@pytest.mark.parametrize("parent", [False, True])
def test_shaky_camera_is_smoothed_and_a_copy_re_baked_with_its_timing(parent):
    cam, _ = shaky_camera(parent=parent)
    frames = range(1, 61)
    path = scenes.world_matrices(cam, frames)[:, :3, 3]
    before = scenes.fcurve_snapshot()
    report = pathglide.smooth("HandHeld", "gaussian:width=3", rebake=True)
    expected = smooth_points(path, "gaussian:width=3").points
    copy = bpy.data.objects[report["rebaked"]]
    assert copy.name == "HandHeld.smoothed" and copy.parent == cam.parent
    np.testing.assert_allclose(scenes.world_matrices(copy, frames)[:, :3, 3], expected, atol=1e-4)
    # its own rotation animation is kept, on its own action
    np.testing.assert_allclose(scenes.world_matrices(copy, frames)[:, :3, :3], scenes.world_matrices(cam, frames)[:, :3, :3], atol=1e-6)
    assert copy.animation_data.action != cam.animation_data.action
    # the original camera and its action are exactly as they were
    after = scenes.fcurve_snapshot()
    assert after["objects"]["HandHeld"] == before["objects"]["HandHeld"]
    assert set(after["actions"]) == set(before["actions"]) | {copy.animation_data.action.name}


def test_bspline_of_a_motion_is_parameterised_by_frame():
    cam, _ = shaky_camera()
    path = scenes.world_matrices(cam, range(1, 61))[:, :3, 3]
    report = pathglide.smooth("HandHeld", "bspline:points=8", rebake=True)
    expected = smooth_points(path, "bspline:points=8", times=np.arange(1, 61, dtype=float)).points
    copy = bpy.data.objects[report["rebaked"]]
    np.testing.assert_allclose(scenes.world_matrices(copy, range(1, 61))[:, :3, 3], expected, atol=1e-4)


def test_rebake_drops_the_noise_modifier_of_the_copy():
    walker = scenes.empty("Walker")
    scenes.keyframe_location(walker, [1, 40], [(0, 0, 0), (10, 0, 0)])
    fc = scenes.fcurve(walker, "location", 1)
    noise = fc.modifiers.new("NOISE")
    noise.strength = 2.0
    bpy.context.scene.frame_start, bpy.context.scene.frame_end = 1, 40
    path = scenes.world_matrices(walker, range(1, 41))[:, :3, 3]
    assert np.ptp(path[:, 1]) > 0.2  # the noise is really there
    report = pathglide.smooth("Walker", "gaussian:width=3", rebake=True)
    copy = bpy.data.objects[report["rebaked"]]
    np.testing.assert_allclose(scenes.world_matrices(copy, range(1, 41))[:, :3, 3],
                               smooth_points(path, "gaussian:width=3").points, atol=1e-4)
    assert len(scenes.fcurve(walker, "location", 1).modifiers) == 1  # the original keeps it


def test_rebake_is_refused_when_it_cannot_work_and_nothing_is_added():
    scenes.mesh_chain("Track", noisy(20))
    cam, _ = shaky_camera()
    cam.constraints.new("TRACK_TO")
    count, curves = len(bpy.data.objects), len(bpy.data.curves)
    with pytest.raises(PathglideError, match="Only an object's motion can be re-baked"):
        pathglide.smooth("Track", "average", rebake=True)
    with pytest.raises(PathglideError, match="moved by constraints"):
        pathglide.smooth("HandHeld", "average", rebake=True)
    drift = scenes.empty("Drift")
    for f, v in ((1, (0, 0, 0)), (30, (5, 0, 0))):
        drift.delta_location = v
        drift.keyframe_insert("delta_location", frame=f)
    count = len(bpy.data.objects)
    with pytest.raises(PathglideError, match="keys on its delta location"):
        pathglide.smooth("Drift", "average", rebake=True)
    assert (len(bpy.data.objects), len(bpy.data.curves)) == (count, curves)


def test_bad_input_names_the_thing_at_fault():
    scenes.mesh_chain("Track", noisy(6))
    empty = scenes.empty("Still")
    with pytest.raises(PathglideError, match="no object called 'Trak'.*did you mean 'Track'"):
        pathglide.smooth("Trak", "average")
    with pytest.raises(PathglideError, match="wider than the data"):
        pathglide.smooth("Track", "gaussian:width=9")
    scenes.mesh_chain("Short", noisy(4))
    with pytest.raises(PathglideError, match="needs at least 5 points"):
        pathglide.smooth("Short", "cubic")
    with pytest.raises(PathglideError, match="'Still' does not move"):
        pathglide.smooth(empty, "average")
    with pytest.raises(PathglideError, match="Give either `source`"):
        pathglide.smooth()
    with pytest.raises(PathglideError, match="`frames` are for smoothing a motion"):
        pathglide.smooth("Track", "average", frames=(1, 10))
    cam, _ = shaky_camera()
    for frames in ((1,), (1, 20, 30), (1, "10"), (1.5, 10)):
        with pytest.raises(PathglideError, match="`frames`"):
            pathglide.smooth(cam, "average", frames=frames)
    with pytest.raises(PathglideError, match="`spline` must be a whole number"):
        pathglide.smooth("Track", "average", spline="0")
    with pytest.raises(PathglideError, match="`name` must be a non-empty text"):
        pathglide.smooth("Track", "average", name=5)
    assert len(bpy.data.curves) == 0


def test_csv_points(tmp_path):
    pts = noisy(40)
    csv = tmp_path / "track.csv"
    csv.write_text("t,x,y,z\n" + "".join(f"{i * 0.1},{x!r},{y!r},{z!r}\n" for i, (x, y, z) in enumerate(pts)))
    report = pathglide.smooth(csv=csv, method="bspline:points=10", curve="poly")
    # with a t column the approximation is parameterised by time
    expected = smooth_points(pts, "bspline:points=10", times=np.arange(40) * 0.1).points
    np.testing.assert_allclose(poly_points(bpy.data.objects[report["curve"]]), expected, atol=2e-5)
    plain = tmp_path / "plain.csv"
    plain.write_text("x,y,z\n" + "".join(f"{x!r},{y!r},{z!r}\n" for x, y, z in pts))
    report = pathglide.smooth(csv=plain, method="bspline:points=10", curve="poly")
    np.testing.assert_allclose(poly_points(bpy.data.objects[report["curve"]]), smooth_points(pts, "bspline:points=10").points, atol=2e-5)
    bad = tmp_path / "bad.csv"
    bad.write_text("1,2,3\n4,5,6\n7,oops,9\n")
    with pytest.raises(PathglideError, match="bad.csv: line 3: y = 'oops' is not a number"):
        pathglide.smooth(csv=bad)


# ---------------------------------------------------------------------------- operator
def test_operator_makes_the_curve_beside_the_source():
    obj = scenes.mesh_chain("Track", noisy(50))
    bpy.context.view_layer.objects.active = obj
    assert bpy.ops.pathglide.smooth_path(method="TENT", width=1.5, passes=2, curve="POLY") == {"FINISHED"}
    curve = bpy.data.objects["Track.smoothed"]
    np.testing.assert_allclose(poly_points(curve), smooth_points(noisy(50), "tent:width=1.5,passes=2").points, atol=2e-5)
    assert bpy.data.objects["Track"].type == "MESH"


def test_operator_poll_and_errors():
    bpy.context.view_layer.objects.active = None
    assert not bpy.ops.pathglide.smooth_path.poll()
    obj = scenes.mesh_chain("Tiny", noisy(3))
    bpy.context.view_layer.objects.active = obj
    with pytest.raises(RuntimeError, match="needs at least 5 points"):
        bpy.ops.pathglide.smooth_path(method="CUBIC")
    assert len(bpy.data.curves) == 0


# ---------------------------------------------------------------------------- command line
def digest(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def test_cli_smooths_into_a_new_file_and_leaves_the_input(tmp_path, capsys):
    scenes.mesh_chain("Track", noisy(70))
    shaky_camera()
    src = tmp_path / "in.blend"
    bpy.ops.wm.save_as_mainfile(filepath=str(src), copy=True)
    sha = digest(src)
    out, rep = tmp_path / "out.blend", tmp_path / "report.json"
    assert main(["smooth", str(src), "--source", "Track", "--method", "gaussian:width=4", "-o", str(out), "--report", str(rep)]) == 0
    assert "Smoothed 70 points into 'Track.smoothed'" in capsys.readouterr().out
    report = json.loads(rep.read_text())
    assert report["method"] == "gaussian:passes=1,width=4,ends=extrapolate" and report["max_moved"] > 0
    assert main(["smooth", str(src), "--source", "HandHeld", "--method", "average:passes=4", "--rebake", "-o", str(tmp_path / "cam.blend")]) == 0
    assert digest(src) == sha
    bpy.ops.wm.open_mainfile(filepath=str(out))
    assert bpy.data.objects["Track.smoothed"].type == "CURVE" and bpy.data.objects["Track"].type == "MESH"
    bpy.ops.wm.open_mainfile(filepath=str(tmp_path / "cam.blend"))
    assert "HandHeld.smoothed" in bpy.data.objects


def test_cli_csv_and_bad_usage(tmp_path, capsys):
    src = tmp_path / "in.blend"
    bpy.ops.wm.save_as_mainfile(filepath=str(src), copy=True)
    csv = tmp_path / "gps.csv"
    csv.write_text("".join(f"{x!r},{y!r},{z!r}\n" for x, y, z in noisy(30)))
    out = tmp_path / "out.blend"
    assert main(["smooth", str(src), "--csv", str(csv), "--method", "cubic", "-o", str(out)]) == 0
    capsys.readouterr()
    assert main(["smooth", str(src), "--csv", str(csv), "--method", "gausian", "-o", str(out)]) == 2
    assert "did you mean 'gaussian'" in capsys.readouterr().err
    assert main(["smooth", str(src), "--method", "cubic", "-o", str(out)]) == 2
    assert "Give either --source (an object) or --track (a GPX or CSV file)" in capsys.readouterr().err
    csv.write_text("1,2,3\n4,5\n")
    assert main(["smooth", str(src), "--csv", str(csv), "-o", str(tmp_path / "x.blend")]) == 1
    assert "gps.csv: line 2" in capsys.readouterr().err
    assert not (tmp_path / "x.blend").exists()
    assert main(["smooth", str(src), "--source", "Nope", "-o", str(tmp_path / "y.blend")]) == 1
    assert "There is no object called 'Nope'" in capsys.readouterr().err
    assert not (tmp_path / "y.blend").exists()


def test_a_motion_is_smoothed_over_its_keyed_range_by_default():
    """A camera keyed on 1-60 in a 250-frame scene: 60 points, not 250 (190 of them standing still)."""
    cam, _ = shaky_camera()
    bpy.context.scene.frame_end = 250
    report = pathglide.smooth("HandHeld")
    assert report["points"] == 60 and "frames 1-60 (its keyed range)" in report["description"]
    assert pathglide.smooth("HandHeld", frames=(1, 100), name="Longer")["points"] == 100
    still = scenes.camera("Still")
    still.parent = cam  # moved only by its (keyed) parent
    assert pathglide.smooth("Still", animation=True)["points"] == 60


def test_one_default_method_in_every_front_end():
    import inspect

    from pathglide.core.requests.smooth import SMOOTH_OPTIONS

    panel = bpy.ops.pathglide.smooth_path.get_rna_type().properties["method"].default
    python = inspect.signature(pathglide.smooth).parameters["method"].default
    assert panel.lower() == SMOOTH_OPTIONS.defaults["method"].method == python == "average"
