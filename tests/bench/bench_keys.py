"""Benchmark: re-interpolating 1 000 F-Curves x 100 keys through the API, and Restore Keys.

One object with 1 000 custom properties, each keyed at 100 unevenly spaced frames (the
same frames, so the core interpolates them together), as ``pathglide.interpolate_keys``
is called by a script: reading the keys in bulk, the family's Bézier keys, keeping the
originals in the action, writing the keys back in bulk.  Restore Keys gives them back.
Each step is timed in the same process, best of 3 (the originals are restored between
runs, so every run interpolates the user's keys).

Run with ``make bench``.  Not a test: nothing is asserted.
"""

from __future__ import annotations

import functools
import sys

import bpy
import numpy as np
import timer

import pathglide
from pathglide.addon import compat
from pathglide.core.keys.slopes import bezier_keys

best_of = functools.partial(timer.best_of, repeats=3)
CURVES, KEYS = 1000, 100


def scene() -> bpy.types.Object:
    bpy.ops.wm.read_factory_settings(use_empty=True)
    obj = bpy.data.objects.new("Rig", None)
    bpy.context.scene.collection.objects.link(obj)
    rng = np.random.default_rng(0)
    frames = np.cumsum(rng.integers(1, 6, KEYS)).astype(np.float32)
    for i in range(CURVES):
        obj[f"p{i}"] = 0.0
    compat.ensure_action(obj, "RigAction")
    for i in range(CURVES):
        fc = compat.ensure_fcurve(obj, f'["p{i}"]', 0, "Props")
        kp = fc.keyframe_points
        kp.add(KEYS)
        co = np.empty(2 * KEYS, np.float32)
        co[0::2], co[1::2] = frames, rng.normal(0, 1, KEYS)
        kp.foreach_set("co", co)
        fc.update()
    return obj


def main() -> int:
    pathglide.interpolate_keys  # registers on first use  # noqa: B018
    obj = scene()
    fcs = compat.object_fcurves(obj)
    frames = np.empty(2 * KEYS)
    fcs[0].keyframe_points.foreach_get("co", frames)
    values = np.empty((KEYS, CURVES))
    for j, fc in enumerate(fcs):
        co = np.empty(2 * KEYS)
        fc.keyframe_points.foreach_get("co", co)
        values[:, j] = co[1::2]
    print(f"\n## Re-interpolating {CURVES:,} F-Curves x {KEYS} keys (one object, custom properties), best of 3\n")
    print("| family | interpolate_keys | restore_keys | core bezier_keys alone |")
    print("|---|---:|---:|---:|")
    for family in ("catmull-rom", "kochanek-bartels:tension=0.3,continuity=0.2,bias=-0.1", "natural-cubic"):
        core, _ = best_of(lambda family=family: bezier_keys(frames[0::2], values, family))
        inter = restore = float("inf")
        for _ in range(3):
            t, _ = timer.best_of(lambda family=family: pathglide.interpolate_keys("Rig", family=family), repeats=1)
            inter = min(inter, t)
            t, restored = timer.best_of(lambda: pathglide.restore_keys("Rig"), repeats=1)
            restore = min(restore, t)
            assert len(restored) == CURVES
        print(f"| {family} | {inter * 1e3:.0f} ms | {restore * 1e3:.0f} ms | {core * 1e3:.1f} ms |")
    pathglide.interpolate_keys("Rig")
    kept = len(obj.animation_data.action.get("_pathglide_original_keys", ""))
    pathglide.restore_keys("Rig")
    print(f"\n{CURVES * KEYS:,} keys each way; the originals are kept as JSON in the action "
          f"({kept / 2**20:.1f} MB of text while interpolated: reading and writing it is most of the time).")
    return 0


if __name__ == "__main__":
    sys.exit(main())
