"""Benchmark: Live Preview on one object, 250 frames along the S-curve.

What a tick of the preview costs: one that bakes (a setting changed: the timing,
alternately sine and constant, so every tick bakes the same 250 frames), one that finds
nothing changed (the fingerprint only: what the preview costs at every poll and every
depsgraph update), the fingerprint alone, and the Bake button on the same object for
comparison.  Each is the best of several runs in the same process (``preview_tick`` is
called directly: timers never run in the ``bpy`` module).

Run with ``make bench``.  Not a test: nothing is asserted.
"""

from __future__ import annotations

import os
import sys
import tempfile
from pathlib import Path

os.environ.setdefault("BLENDER_USER_RESOURCES", tempfile.mkdtemp(prefix="pathglide-bench-"))
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "support"))

import bpy  # noqa: E402
import timer  # noqa: E402

from pathglide import addon  # noqa: E402
from pathglide.addon.settings.options import settings_to_options  # noqa: E402
from pathglide.addon.ui import preview  # noqa: E402

import scenes  # noqa: E402

FRAMES = 250


def setup() -> bpy.types.Object:
    bpy.ops.wm.read_factory_settings(use_empty=True)
    path = scenes.bezier_curve("Path")
    obj = scenes.empty("Glider")
    s = obj.pathglide
    s.path, s.use_scene_range, s.frame_start, s.frame_end = path, False, 1, FRAMES
    s.orientation = "TANGENT"
    s.turn_warning = 0.0
    for o in bpy.context.view_layer.objects:
        o.select_set(o == obj)
    bpy.context.view_layer.objects.active = obj
    assert bpy.ops.pathglide.bake() == {"FINISHED"}
    return obj


def fitted(runs: int) -> float:
    """Seconds of an idle tick of an object fitted to a GPX file (the file is not parsed again)."""
    import tracks

    bpy.ops.wm.read_factory_settings(use_empty=True)
    track = Path(tempfile.mkdtemp(prefix="pathglide-bench-")) / "lake.gpx"
    track.write_text(tracks.to_gpx(tracks.ride()), encoding="utf-8")
    rider = scenes.empty("Rider")
    s = rider.pathglide
    s.fit_file, s.fit_gaps, s.step, s.use_scene_range, s.frame_start, s.frame_end = str(track), "HOLD", 50, False, 1, 120
    bpy.context.view_layer.objects.active = rider
    assert bpy.ops.pathglide.bake() == {"FINISHED"}
    scene, view_layer = bpy.context.scene, bpy.context.view_layer
    preview.set_live_preview(False)
    preview.set_live_preview(True)
    assert preview.preview_tick(scene, view_layer) == "watching"
    idle, done = timer.best_of(lambda: [preview.preview_tick(scene, view_layer) for _ in range(runs)][-1], repeats=3)
    assert done == "unchanged", done
    return idle / runs


def main() -> int:
    addon.register()
    try:
        obj = setup()
        scene, view_layer = bpy.context.scene, bpy.context.view_layer
        button, _ = timer.best_of(lambda: bpy.ops.pathglide.bake(), repeats=5)
        preview.set_live_preview(True)
        assert preview.preview_tick(scene, view_layer) == "watching"
        timings = iter(["CONSTANT", "SINE"] * 20)

        def rebake() -> str:
            obj.pathglide.timing = next(timings)
            return preview.preview_tick(scene, view_layer)

        baking, done = timer.best_of(rebake, repeats=10)
        assert done == "baked", done
        runs = 2000
        idle, done = timer.best_of(lambda: [preview.preview_tick(scene, view_layer) for _ in range(runs)][-1], repeats=3)
        assert done == "unchanged", done
        options = settings_to_options(obj.pathglide)
        fingerprint, _ = timer.best_of(
            lambda: [preview.fingerprint(obj, options, scene) for _ in range(runs)], repeats=3
        )
        convert, _ = timer.best_of(lambda: [settings_to_options(obj.pathglide) for _ in range(runs)], repeats=3)
        fitted_idle = fitted(runs=200)
        preview.set_live_preview(False)
        print(f"\n## Live Preview: one object, {FRAMES} frames on the S-curve (Blender {bpy.app.version_string})\n")
        print("| what | time |")
        print("|---|---:|")
        print(f"| a tick that bakes (timing changed), best of 10 | {baking * 1e3:.1f} ms |")
        print(f"| the Bake button on the same object, best of 5 | {button * 1e3:.1f} ms |")
        print(f"| a tick that finds nothing changed | {idle / runs * 1e6:.0f} µs |")
        print(f"| of which: the panel's settings as bake options | {convert / runs * 1e6:.0f} µs |")
        print(f"| of which: the fingerprint (options, path, transforms) | {fingerprint / runs * 1e6:.0f} µs |")
        print(f"| an idle tick of an object fitted to a GPX track (300 points) | {fitted_idle * 1e6:.0f} µs |")
        print(f"\nPolling every {preview.POLL} s, an idle preview takes {idle / runs / preview.POLL * 100:.2f} % of one core.")
    finally:
        addon.unregister()
    return 0


if __name__ == "__main__":
    sys.exit(main())
