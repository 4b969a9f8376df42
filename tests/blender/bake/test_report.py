"""What a bake reports beyond the keys: the timing, speeds, the largest bank, fast turns.

Every figure is checked against an independent computation from the baked object itself
(its world matrices, frame by frame) or a closed form.
"""

from __future__ import annotations

import json
import math

import bpy
import numpy as np
import pytest

import pathglide
from pathglide.addon.cli import main

import scenes


def circle(name: str = "Circle", radius: float = 10.0, n: int = 8) -> bpy.types.Object:
    """A closed Bézier circle of n arcs in z = 0, counter-clockwise."""
    k = 4.0 / 3.0 * math.tan(math.pi / (2 * n)) * radius
    th = np.arange(n) * 2 * math.pi / n
    p = np.stack([radius * np.cos(th), radius * np.sin(th), np.zeros(n)], axis=1)
    t = np.stack([-np.sin(th), np.cos(th), np.zeros(n)], axis=1)
    return scenes.bezier_curve(name, p, p - k * t, p + k * t, cyclic=True)


def test_speeds_timing_and_the_largest_bank():
    path = circle()
    obj = scenes.empty("Plane")
    report = pathglide.bake(obj, path, frames=(1, 217), timing="constant", orientation="tangent:bank=1")
    entry = report.objects[0]
    assert entry.timing == "constant" and entry.orientation == "tangent:bank=1"
    frames = np.arange(1, 218)
    mats = scenes.world_matrices(obj, list(frames))
    fps = bpy.context.scene.render.fps / bpy.context.scene.render.fps_base
    # Constant speed: the mean is the length over the time, and the fastest equals it.
    assert entry.mean_speed == pytest.approx(entry.path_length / (216 / fps), rel=1e-9)
    assert entry.max_speed == pytest.approx(entry.mean_speed, rel=1e-6)
    # The bank angle is the tilt of the object's up axis from world +Z (a flat circle).
    tilt = np.degrees(np.arccos(np.clip(mats[:, 2, 2], -1, 1)))
    assert entry.max_bank_angle == pytest.approx(tilt.max(), abs=1e-3)
    assert tilt[entry.max_bank_angle_frame - 1] == pytest.approx(tilt.max(), abs=1e-3)
    v, g = entry.mean_speed, 9.81
    assert entry.max_bank_angle == pytest.approx(math.degrees(math.atan(v * v / (10.0 * g))), abs=0.1)
    unbanked = pathglide.bake(scenes.empty("Car"), path, frames=(1, 217), timing="sine").objects[0]
    assert unbanked.max_bank_angle == 0.0 and unbanked.max_bank_angle_frame is None
    assert unbanked.max_speed == pytest.approx(unbanked.mean_speed * math.pi / 2, rel=1e-3)  # sine peaks at π/2


def test_snaps_are_warned_with_their_frames_in_every_front_end(tmp_path, capsys):
    chain = scenes.mesh_chain("Track", np.array([[0, 0, 0], [5, 0, 0], [5, 5, 0], [10, 5, 0]], float))
    obj = scenes.empty("Runner")
    report = pathglide.bake(obj, chain, frames=(1, 60), timing="constant")
    (warning,) = [w for w in report.objects[0].warnings if "turns faster than 360°/s" in w]
    turns = report.objects[0].max_angular_velocity
    assert f"up to {turns:.4g}°/s at frame {report.objects[0].max_angular_velocity_frame}" in warning
    assert turns > 1000  # a 90° corner in one frame
    assert warning in json.loads(obj.pathglide.record.warnings_json)  # what the panel shows
    quiet = pathglide.bake(obj, chain, frames=(1, 60), timing="constant", turn_warning=0)
    assert not any("turns faster" in w for w in quiet.objects[0].warnings)
    smooth = pathglide.bake(obj, chain, frames=(1, 60), timing="constant", family="catmull-rom", turn_warning=2000)
    assert not any("turns faster" in w for w in smooth.objects[0].warnings)
    src = tmp_path / "in.blend"
    bpy.ops.wm.save_as_mainfile(filepath=str(src), copy=True)
    assert main(["bake", str(src), "-o", str(tmp_path / "o.blend"), "--path", "Track", "--object", "Runner",
                 "--frames", "1", "60", "--timing", "constant", "--replace"]) == 0
    err = capsys.readouterr().err
    assert "warning: Runner: The object turns faster than 360°/s" in err and "--turn-warning sets this threshold" in err


def test_banking_at_a_bezier_joint_rolls_no_faster_than_the_default_rate():
    """The docs' own example, rmf:bank=1, on the S-curve: its curvature jumps at the joints."""
    scenes.bezier_curve("Path")
    plain, banked, free = scenes.empty("Plain"), scenes.empty("Banked"), scenes.empty("Free")
    frames = list(range(1, 121))
    pathglide.bake(plain, "Path", frames=(1, 120), orientation="rmf")
    report = pathglide.bake(banked, "Path", frames=(1, 120), orientation="rmf:bank=1")
    pathglide.bake(free, "Path", frames=(1, 120), orientation="rmf:bank=1,bank_rate=0")
    fps = bpy.context.scene.render.fps / bpy.context.scene.render.fps_base

    def bank(obj):  # signed roll of obj's up from the unbanked up, about their shared forward
        a, b = scenes.world_matrices(plain, frames), scenes.world_matrices(obj, frames)
        fwd, up0, up1 = a[:, :3, 1], a[:, :3, 2], b[:, :3, 2]
        return np.arctan2(np.einsum("ij,ij->i", np.cross(up0, up1), fwd), np.einsum("ij,ij->i", up0, up1))

    rate = np.degrees(np.abs(np.diff(bank(banked)))) * fps
    assert rate.max() <= 90.0 * (1 + 1e-3)
    assert np.degrees(np.abs(np.diff(bank(free)))).max() * fps > 180.0  # what the default prevents
    assert any("Banking rolls at most 90°/s (`bank_rate`)" in m for m in report.objects[0].info)
