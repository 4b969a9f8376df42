"""``step``: a key every N frames (and on the last), with the error between keys reported.

The reference for the error is an independent per-frame bake of the same motion (one key
on every frame, exact there): the stepped object's F-Curves, evaluated by Blender at
every frame, are compared with it.
"""

from __future__ import annotations

import json

import bpy
import numpy as np
import pytest

import pathglide
from pathglide.addon.cli import main
from pathglide.core.errors import InvalidParameterError
from pathglide.core.rotations.matrices import matrix_from_quaternion

import scenes


def evaluated(obj: bpy.types.Object, data_path: str, width: int, frames: np.ndarray) -> np.ndarray:
    """The object's F-Curves of ``data_path`` evaluated at frames, shape (F, width)."""
    curves = [scenes.fcurve(obj, data_path, i) for i in range(width)]
    return np.array([[fc.evaluate(float(f)) for fc in curves] for f in frames], dtype=np.float64)


def test_keys_every_n_frames_and_on_the_last_with_the_error_between_them():
    scenes.bezier_curve("Path")
    every, stepped = scenes.empty("Every"), scenes.empty("Stepped")
    pathglide.bake(every, "Path", frames=(1, 50), timing="sine", orientation="rmf")
    report = pathglide.bake(stepped, "Path", frames=(1, 50), timing="sine", orientation="rmf", step=4)
    (entry,) = report["objects"]
    key_frames = scenes.keys(stepped, "location", 0)[:, 0]
    np.testing.assert_array_equal(key_frames, [*range(1, 50, 4), 50])
    assert entry["step"] == 4 and entry["keys_written"] == len(key_frames) and entry["frames_written"] == 50

    frames = np.arange(1, 51)
    exact_loc = evaluated(every, "location", 3, frames)
    got_loc = evaluated(stepped, "location", 3, frames)
    # Exact at the keys, within the reported bound between them, and the bound is attained.
    np.testing.assert_allclose(got_loc[key_frames.astype(int) - 1], exact_loc[key_frames.astype(int) - 1], atol=1e-5)
    distance = np.linalg.norm(got_loc - exact_loc, axis=1)
    assert entry["max_error_between_keys"] == pytest.approx(distance.max(), rel=1e-3, abs=1e-6)
    # Between keys, a small fraction of the way the object travels from one key to the next.
    keyed = exact_loc[key_frames.astype(int) - 1]
    assert 0 < entry["max_error_between_keys"] < 0.25 * np.linalg.norm(np.diff(keyed, axis=0), axis=1).max()

    qa = evaluated(every, "rotation_quaternion", 4, frames)
    qb = evaluated(stepped, "rotation_quaternion", 4, frames)
    ra = matrix_from_quaternion(qa / np.linalg.norm(qa, axis=1, keepdims=True))
    rb = matrix_from_quaternion(qb / np.linalg.norm(qb, axis=1, keepdims=True))
    cos = np.clip((np.einsum("fij,fij->f", ra, rb) - 1.0) / 2.0, -1.0, 1.0)
    assert entry["max_angle_error_between_keys"] == pytest.approx(np.degrees(np.arccos(cos)).max(), rel=1e-2, abs=1e-3)


def test_a_step_of_one_is_a_key_per_frame_with_nothing_between():
    scenes.bezier_curve("Path")
    obj = scenes.empty("Drone")
    (entry,) = pathglide.bake(obj, "Path", frames=(1, 20))["objects"]
    assert entry["step"] == 1 and entry["keys_written"] == 20
    assert entry["max_error_between_keys"] == 0.0 and entry["max_angle_error_between_keys"] == 0.0


def test_step_from_every_front_end(tmp_path):
    scenes.bezier_curve("Path")
    scenes.empty("Drone")
    src = tmp_path / "in.blend"
    bpy.ops.wm.save_as_mainfile(filepath=str(src), copy=True)
    rep = tmp_path / "r.json"
    assert main(["bake", str(src), "-o", str(tmp_path / "o.blend"), "--path", "Path", "--object", "Drone",
                 "--frames", "1", "30", "--step", "10", "--report", str(rep)]) == 0
    assert json.loads(rep.read_text())["objects"][0]["keys_written"] == 4  # 1, 11, 21, 30
    spec = tmp_path / "shot.toml"
    spec.write_text('[[bake]]\nobjects = "Drone"\npath = "Path"\nframes = [1, 30]\nstep = 3\n')
    assert main(["bake", str(src), "-o", str(tmp_path / "s.blend"), "--spec", str(spec), "--report", str(rep)]) == 0
    assert json.loads(rep.read_text())["objects"][0]["step"] == 3
    # The panel keeps the step of the last bake and re-bakes with it.
    bpy.ops.wm.open_mainfile(filepath=str(tmp_path / "s.blend"))
    obj = bpy.data.objects["Drone"]
    assert obj.pathglide.step == 3
    bpy.context.view_layer.objects.active = obj
    obj.pathglide.step = 7
    assert bpy.ops.pathglide.bake() == {"FINISHED"}
    np.testing.assert_array_equal(scenes.keys(obj, "location", 0)[:, 0], [1, 8, 15, 22, 29, 30])


def test_a_bad_step_is_refused_by_name(tmp_path, capsys):
    scenes.bezier_curve("Path")
    obj = scenes.empty("Drone")
    with pytest.raises(InvalidParameterError, match="`step` must be a whole number of at least 1, got 0"):
        pathglide.bake(obj, "Path", frames=(1, 10), step=0)
    src = tmp_path / "in.blend"
    bpy.ops.wm.save_as_mainfile(filepath=str(src), copy=True)
    assert main(["bake", str(src), "-o", str(tmp_path / "o.blend"), "--path", "Path", "--object", "Drone",
                 "--step", "0"]) == 2
    assert "--step must be a whole number of at least 1, got 0" in capsys.readouterr().err
