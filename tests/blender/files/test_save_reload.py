"""Baked files save, reload and evaluate the same; settings and bake records survive."""

from __future__ import annotations

import bpy
import numpy as np

import pathglide

import scenes


def test_save_reload_evaluate(tmp_path):
    path = scenes.bezier_curve("Path")
    obj = scenes.empty("Flyer")
    cam = scenes.camera()
    pathglide.bake(obj, path, frames=(1, 48), timing="constant")
    pathglide.bake(cam, path, frames=(1, 48), look_at="Flyer", forward_axis="-Z", up_axis="+Y")
    frames = [1, 13, 30, 48]
    before = {o.name: scenes.world_matrices(o, frames) for o in (obj, cam)}
    out = tmp_path / "baked.blend"
    bpy.ops.wm.save_as_mainfile(filepath=str(out), copy=True)
    bpy.ops.wm.read_factory_settings(use_empty=True)
    bpy.ops.wm.open_mainfile(filepath=str(out))
    obj, cam = bpy.data.objects["Flyer"], bpy.data.objects["Camera"]
    for o in (obj, cam):
        np.testing.assert_allclose(scenes.world_matrices(o, frames), before[o.name], atol=1e-6)
    s = obj.pathglide
    assert s.path.name == "Path" and s.timing == "CONSTANT" and not s.use_scene_range
    assert (s.frame_start, s.frame_end) == (1, 48)
    assert s.record.is_baked and [seg.action_name for seg in s.segments] == [obj.animation_data.action.name]
    assert cam.pathglide.look_at_object == obj and cam.pathglide.forward_axis == "NEG_Z"
    # After reloading, a re-bake is still recognised as replacing Pathglide's own keys.
    report = pathglide.bake(obj, "Path", frames=(1, 48), timing="constant")
    assert report["ok"]
    np.testing.assert_allclose(scenes.world_matrices(obj, frames), before["Flyer"], atol=1e-6)
