"""``key_tolerance``: few Bézier keys, and Blender's own evaluation of them within the tolerance.

The reference is independent of the bake: the curve as Blender stores it, evaluated
densely in Bernstein form, walked at the sine timing's arc length (a polyline of
60 000 samples, good to ~1e-8 here), and the orientation built from its tangent by
hand.  What is compared is what Blender evaluates: ``frame_set(f, subframe=...)`` and
``matrix_world`` at every frame and half frame (and ``fcurve.evaluate`` per channel).
"""

from __future__ import annotations

import json

import bpy
import numpy as np
import pytest

import pathglide
from pathglide.addon.bake.resolve import BakeError
from pathglide.addon.cli import main
from pathglide.core.errors import InvalidParameterError

import reference as ref
import scenes

FRAMES = (1, 250)


class Exact:
    """The exact motion along the stored S-curve with sine timing over FRAMES."""

    def __init__(self, path: bpy.types.Object) -> None:
        pts, der, s = ref.dense_bezier(scenes.stored_segments(path))
        self.pts, self.der, self.s = pts, der, s

    def at(self, frames: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Positions (N, 3) and unit tangents (N, 3) at frame times."""
        t = (frames - FRAMES[0]) / (FRAMES[1] - FRAMES[0])
        dist = self.s[-1] * (1 - np.cos(np.pi * t)) / 2
        i = np.clip(np.searchsorted(self.s, dist) - 1, 0, len(self.s) - 2)
        w = ((dist - self.s[i]) / (self.s[i + 1] - self.s[i]))[:, None]
        pos = (1 - w) * self.pts[i] + w * self.pts[i + 1]
        tan = (1 - w) * self.der[i] + w * self.der[i + 1]
        return pos, tan / np.linalg.norm(tan, axis=1, keepdims=True)


def frame_up(forward: np.ndarray) -> np.ndarray:
    """World +Z made orthogonal to forward (N, 3)."""
    up = np.array([0.0, 0.0, 1.0])
    u = up - np.einsum("ij,j->i", forward, up)[:, None] * forward
    return u / np.linalg.norm(u, axis=1, keepdims=True)


def blender_worlds(obj: bpy.types.Object, times: np.ndarray) -> np.ndarray:
    """``matrix_world`` after ``frame_set`` at each time (sub-frames too), shape (N, 4, 4)."""
    scene = bpy.context.scene
    out = np.empty((len(times), 4, 4))
    for k, t in enumerate(times):
        whole = int(np.floor(t))
        scene.frame_set(whole, subframe=float(t - whole))
        out[k] = np.array(obj.matrix_world)
    return out


def axis_angle_deg(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    cross = np.linalg.norm(np.cross(a, b), axis=1)
    return np.degrees(np.arctan2(cross, np.einsum("ij,ij->i", a, b)))


TIMES = np.arange(FRAMES[0], FRAMES[1] + 0.25, 0.5)  # every frame and half frame


def bake(obj: bpy.types.Object, **options):
    (entry,) = pathglide.bake(obj, "Path", frames=FRAMES, timing="sine", **options)["objects"]
    assert entry["status"] == "baked", entry
    return entry


@pytest.mark.parametrize("tolerance", [1e-2, 1e-3, 1e-4, 1e-5])
def test_tangent_keys_within_the_tolerance_at_frames_and_half_frames(tolerance):
    path = scenes.bezier_curve("Path")
    obj = scenes.empty("Drone")
    entry = bake(obj, orientation="tangent", key_tolerance=tolerance, angle_tolerance=0.05)
    keys = scenes.keys(obj, "location", 0)
    assert entry["keys_written"] == len(keys) < 100
    assert entry["key_tolerance"] == tolerance and entry["angle_tolerance"] == 0.05
    exact = Exact(path)
    pos, tan = exact.at(TIMES)
    world = blender_worlds(obj, TIMES)
    distance = np.linalg.norm(world[:, :3, 3] - pos, axis=1)
    # Blender's float32 transforms add ~1e-6 on a curve 12 units across.
    assert distance.max() <= tolerance + 2e-6
    forward, up = world[:, :3, 1], world[:, :3, 2] / np.linalg.norm(world[:, :3, 2], axis=1, keepdims=True)
    forward = forward / np.linalg.norm(forward, axis=1, keepdims=True)
    assert axis_angle_deg(forward, tan).max() <= 0.05 + 1e-3
    assert axis_angle_deg(up, frame_up(tan)).max() <= 0.05 + 1e-3
    # The report's figures are what Blender evaluates (measured at more samples than here).
    assert entry["max_error_between_keys"] <= tolerance
    assert entry["max_error_between_keys"] >= distance.max() - 2e-6
    assert entry["max_half_frame_error"] <= tolerance
    # And fcurve.evaluate agrees with the matrices.
    fcs = [scenes.fcurve(obj, "location", i) for i in range(3)]
    loc = np.array([[fc.evaluate(float(t)) for fc in fcs] for t in TIMES])
    np.testing.assert_allclose(loc, world[:, :3, 3], atol=2e-6)


def test_fewer_keys_for_a_looser_tolerance_and_keys_between_frames():
    scenes.bezier_curve("Path")
    counts = []
    for k, tolerance in enumerate([1e-2, 1e-3, 1e-4, 1e-5]):
        obj = scenes.empty(f"Drone{k}")
        counts.append(bake(obj, orientation="tangent", key_tolerance=tolerance, angle_tolerance=1.0)["keys_written"])
    assert counts == sorted(counts) and counts[0] < counts[-1]
    frames = scenes.keys(bpy.data.objects["Drone3"], "location", 0)[:, 0]
    assert frames[0] == FRAMES[0] and frames[-1] == FRAMES[1]
    assert np.any(np.mod(frames, 1.0) != 0)  # sub-frame keys


@pytest.mark.parametrize("rotation", ["quaternion", "euler"])
def test_a_camera_looking_at_a_point(rotation):
    path = scenes.bezier_curve("Path")
    cam = scenes.camera("Cam")
    target = np.array([1.0, 6.0, -2.0])
    entry = bake(cam, orientation="look-at", look_at=tuple(target), key_tolerance=1e-4, angle_tolerance=0.02,
                 rotation=rotation)
    pos, _ = Exact(path).at(TIMES)
    world = blender_worlds(cam, TIMES)
    assert np.linalg.norm(world[:, :3, 3] - pos, axis=1).max() <= 1e-4 + 2e-6
    look = target - pos
    look /= np.linalg.norm(look, axis=1, keepdims=True)
    forward = -world[:, :3, 2] / np.linalg.norm(world[:, :3, 2], axis=1, keepdims=True)
    up = world[:, :3, 1] / np.linalg.norm(world[:, :3, 1], axis=1, keepdims=True)
    assert axis_angle_deg(forward, look).max() <= 0.02 + 1e-3
    assert axis_angle_deg(up, frame_up(look)).max() <= 0.02 + 1e-3
    assert entry["keys_written"] < 250 / 3


@pytest.mark.parametrize("orientation", ["rmf", "frenet", "fixed-up"])
def test_other_orientations_stay_within_the_tolerance_of_the_per_frame_bake(orientation):
    """At frames the per-frame bake is exact (checked elsewhere); at half frames its forward axis
    is the tangent for these methods, which the reference gives independently."""
    path = scenes.bezier_curve("Path")
    every, few = scenes.empty("Every"), scenes.empty("Few")
    bake(every, orientation=orientation)
    entry = bake(few, orientation=orientation, key_tolerance=1e-4, angle_tolerance=0.05)
    frames = np.arange(FRAMES[0], FRAMES[1] + 1, dtype=float)
    a, b = blender_worlds(every, frames), blender_worlds(few, frames)
    assert np.linalg.norm(a[:, :3, 3] - b[:, :3, 3], axis=1).max() <= 1e-4 + 2e-6
    rel = np.einsum("fji,fjk->fik", a[:, :3, :3], b[:, :3, :3])
    cos = np.clip((np.trace(rel, axis1=1, axis2=2) - 1) / 2, -1, 1)
    assert np.degrees(np.arccos(cos)).max() <= 0.05 + 2e-3
    pos, tan = Exact(path).at(TIMES)
    world = blender_worlds(few, TIMES)
    assert np.linalg.norm(world[:, :3, 3] - pos, axis=1).max() <= 1e-4 + 2e-6
    if orientation != "fixed-up":
        forward = world[:, :3, 1] / np.linalg.norm(world[:, :3, 1], axis=1, keepdims=True)
        assert axis_angle_deg(forward, tan).max() <= 0.05 + 2e-3
    assert entry["keys_written"] < 100


def test_per_frame_bake_reports_its_half_frame_error_as_blender_evaluates_it():
    path = scenes.bezier_curve("Path")
    obj = scenes.empty("Drone")
    entry = bake(obj, orientation="tangent")
    halves = np.arange(FRAMES[0], FRAMES[1]) + 0.5
    pos, tan = Exact(path).at(halves)
    world = blender_worlds(obj, halves)
    distance = np.linalg.norm(world[:, :3, 3] - pos, axis=1)
    # The automatic handles leave the motion at half frames (the issue measured 4.1e-3).
    assert distance.max() > 1e-3
    assert entry["max_half_frame_error"] == pytest.approx(distance.max(), rel=1e-3, abs=2e-6)
    forward = world[:, :3, 1] / np.linalg.norm(world[:, :3, 1], axis=1, keepdims=True)
    assert entry["max_half_frame_angle_error"] >= axis_angle_deg(forward, tan).max() - 1e-3
    # Where the motion is known only at frames (a moving parent), it is not measured.
    parent = scenes.empty("Parent")
    parent.location = (0.0, 0.0, 0.0)
    parent.keyframe_insert("location", frame=1)
    parent.location = (0.0, 0.0, 5.0)
    parent.keyframe_insert("location", frame=250)
    child = scenes.empty("Child")
    child.parent = parent
    moving = bake(child, orientation="tangent")
    assert moving["max_half_frame_error"] is None and moving["max_half_frame_angle_error"] is None


def test_clear_bake_after_a_tolerance_bake_restores_exactly_and_rebake_works():
    scenes.bezier_curve("Path")
    obj = scenes.empty("Drone")
    obj.location = (1.0, 2.0, 3.0)
    before = scenes.fcurve_snapshot()
    bake(obj, key_tolerance=1e-3)
    first = scenes.keys(obj, "location", 0).copy()
    bake(obj, key_tolerance=1e-3)  # re-bake: same keys, nothing doubled
    np.testing.assert_array_equal(scenes.keys(obj, "location", 0), first)
    pathglide.clear_bake(obj)
    assert scenes.fcurve_snapshot() == before
    assert tuple(obj.location) == (1.0, 2.0, 3.0)


def test_segments_with_tolerance_keep_each_other():
    scenes.bezier_curve("Path")
    obj = scenes.empty("Drone")
    pathglide.bake(obj, "Path", frames=(1, 100), key_tolerance=1e-3)
    pathglide.bake(obj, "Path", frames=(101, 200), key_tolerance=1e-3)
    frames = scenes.keys(obj, "location", 0)[:, 0]
    assert frames[0] == 1 and frames[-1] == 200 and 100 in frames and 101 in frames
    pathglide.clear_bake(obj, frame=150)
    frames = scenes.keys(obj, "location", 0)[:, 0]
    assert frames[-1] == 100


@pytest.mark.parametrize(("options", "message"), [
    ({"key_tolerance": 0.0}, "`key_tolerance` must be a positive distance, got 0.0"),
    ({"key_tolerance": -1.0}, "`key_tolerance` must be a positive distance"),
    ({"key_tolerance": float("nan")}, "`key_tolerance` must be a positive distance, got nan"),
    ({"key_tolerance": 1e-3, "angle_tolerance": 0.0}, "`angle_tolerance` must be a positive angle below 90"),
    ({"key_tolerance": 1e-3, "angle_tolerance": 120.0}, "`angle_tolerance` must be a positive angle below 90"),
    ({"key_tolerance": 1e-3, "step": 4}, "not both"),
])
def test_bad_tolerances_are_refused_by_name_and_change_nothing(options, message):
    scenes.bezier_curve("Path")
    obj = scenes.empty("Drone")
    before = scenes.fcurve_snapshot()
    with pytest.raises(InvalidParameterError, match=message.replace("(", r"\(")):
        pathglide.bake(obj, "Path", frames=FRAMES, **options)
    assert scenes.fcurve_snapshot() == before


def test_a_tolerance_as_large_as_the_motion_is_refused_and_changes_nothing():
    scenes.bezier_curve("Path")
    obj = scenes.empty("Drone")
    before = scenes.fcurve_snapshot()
    with pytest.raises(BakeError, match=r"A `key_tolerance` of 50 is as large as the motion of 'Drone' itself"):
        pathglide.bake(obj, "Path", frames=FRAMES, key_tolerance=50.0)
    assert scenes.fcurve_snapshot() == before


def test_key_tolerance_from_every_front_end(tmp_path):
    scenes.bezier_curve("Path")
    scenes.empty("Drone")
    src = tmp_path / "in.blend"
    bpy.ops.wm.save_as_mainfile(filepath=str(src), copy=True)
    rep = tmp_path / "r.json"
    assert main(["bake", str(src), "-o", str(tmp_path / "o.blend"), "--path", "Path", "--object", "Drone",
                 "--frames", "1", "250", "--key-tolerance", "1e-3", "--angle-tolerance", "1", "--report", str(rep)]) == 0
    entry = json.loads(rep.read_text())["objects"][0]
    assert entry["key_tolerance"] == 1e-3 and entry["angle_tolerance"] == 1.0 and entry["keys_written"] < 40
    spec = tmp_path / "shot.toml"
    spec.write_text('[[bake]]\nobjects = "Drone"\npath = "Path"\nframes = [1, 250]\nkey_tolerance = 1e-4\n')
    assert main(["bake", str(src), "-o", str(tmp_path / "s.blend"), "--spec", str(spec), "--report", str(rep)]) == 0
    assert json.loads(rep.read_text())["objects"][0]["key_tolerance"] == 1e-4
    # The panel shows the tolerance of the last bake and bakes again with it.
    bpy.ops.wm.open_mainfile(filepath=str(tmp_path / "s.blend"))
    obj = bpy.data.objects["Drone"]
    settings = obj.pathglide
    assert settings.use_key_tolerance and settings.key_tolerance == pytest.approx(1e-4)
    bpy.context.view_layer.objects.active = obj
    settings.key_tolerance, settings.angle_tolerance = 1e-2, 1.0
    assert bpy.ops.pathglide.bake() == {"FINISHED"}
    few = len(scenes.keys(obj, "location", 0))
    assert few < 25
    settings.use_key_tolerance = False
    assert bpy.ops.pathglide.bake() == {"FINISHED"}
    assert len(scenes.keys(obj, "location", 0)) == 250
