"""Make a baked file with one Blender version, for opening in another (round trip).

Run with the Python of a bpy venv: ``python round_trip_producer.py OUT.blend OUT.json``.
The JSON records what the file must show when opened anywhere: the panel settings,
the bake records, world matrices at some frames, and the user's keys from before the
bake (which Clear Bake must give back).
"""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

import bpy  # noqa: E402
import numpy as np  # noqa: E402

import pathglide  # noqa: E402

import scenes  # noqa: E402

FRAMES = (1, 12, 24, 36, 48)


def user_keys(obj: bpy.types.Object) -> dict:
    out = {}
    for fc in scenes.all_fcurves(obj):
        kp = fc.keyframe_points
        co = np.empty(2 * len(kp), np.float32)
        kp.foreach_get("co", co)
        hl = np.empty(2 * len(kp), np.float32)
        kp.foreach_get("handle_left", hl)
        out[f"{fc.data_path}[{fc.array_index}]"] = {
            "co": co.tolist(), "left": hl.tolist(), "interpolation": [k.interpolation for k in kp],
        }
    return out


def segments(obj: bpy.types.Object) -> dict:
    """What the file must show of an object's bake segments."""
    return {"is_baked": obj.pathglide.record.is_baked, "segments": [
        [seg.frame_start, seg.frame_end, seg.channels_json, bool(seg.held_keys_json)] for seg in obj.pathglide.segments
    ]}


def main(blend: str, facts: str) -> None:
    bpy.ops.wm.read_factory_settings(use_empty=True)
    path = scenes.bezier_curve("Path")
    cam = scenes.camera("Cam")
    target = scenes.empty("Target")
    scenes.keyframe_location(target, [1, 48], [(0, 0, 0), (6, 4, 2)])
    plane = scenes.empty("Plane")
    scenes.keyframe_location(plane, [20, 100], [(1, 2, 3), (4, 5, 6)])
    scenes.fcurve(plane, "location", 0).keyframe_points[0].interpolation = "ELASTIC"
    before = user_keys(plane)
    pathglide.bake(cam, path, frames=(1, 48), look_at=target, orientation="look-at:near=0.5,roll=10")
    pathglide.bake(plane, path, frames=(1, 48), orientation="rmf:bank=1,bank_limit=30", replace=True)
    worlds = {o.name: scenes.world_matrices(o, list(FRAMES)).tolist() for o in (cam, plane)}
    s = cam.pathglide
    settings = {
        "Cam": {"orientation": s.orientation, "look_at_object": s.look_at_object.name, "near": s.near,
                "roll": s.roll, "path": s.path.name},
        "Plane": {"orientation": plane.pathglide.orientation, "bank": plane.pathglide.bank,
                  "bank_limit": plane.pathglide.bank_limit, "replace": plane.pathglide.replace},
    }
    records = {o.name: segments(o) for o in (cam, plane)}
    bpy.ops.wm.save_as_mainfile(filepath=blend)
    Path(facts).write_text(json.dumps({
        "blender": bpy.app.version_string, "frames": FRAMES, "worlds": worlds, "settings": settings,
        "records": records, "plane_before": before, "bank_limit_deg": math.degrees(settings["Plane"]["bank_limit"]),
    }))
    from pathglide.addon import unregister

    unregister()


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
