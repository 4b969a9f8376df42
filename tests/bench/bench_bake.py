"""Benchmark: bake 200 objects x 1000 frames along one Bézier path.

Pathglide against Blender's own way -- Follow Path constraints plus
``bpy.ops.nla.bake(visual_keying=True)`` -- in the same process, on the same machine,
each measured several times on fresh objects (the best time counts).  Also prints the
lower bound of writing the same number of keys with raw ``foreach_set``, and how far
each method's baked positions are from the exact curve.

Run with ``make bench`` (prints a Markdown table).  Not a test: nothing is asserted.
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from pathlib import Path

os.environ.setdefault("BLENDER_USER_RESOURCES", tempfile.mkdtemp(prefix="pathglide-bench-"))
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "support"))

import bpy  # noqa: E402
import numpy as np  # noqa: E402

import pathglide  # noqa: E402
from pathglide import addon  # noqa: E402

import reference as ref  # noqa: E402
import scenes  # noqa: E402
from exact_distance import ExactCurve  # noqa: E402


def new_objects(prefix: str, n: int) -> list[bpy.types.Object]:
    objs = [bpy.data.objects.new(f"{prefix}.{i:03d}", None) for i in range(n)]
    for o in objs:
        bpy.context.scene.collection.objects.link(o)
    return objs


def remove(objs: list[bpy.types.Object]) -> None:
    actions = [o.animation_data.action for o in objs if o.animation_data and o.animation_data.action]
    for o in objs:
        bpy.data.objects.remove(o)
    for a in actions:
        bpy.data.actions.remove(a)
    bpy.context.view_layer.update()


def positions(obj: bpy.types.Object, frames: range) -> np.ndarray:
    """World positions of one object over frames, as Blender evaluates them."""
    return scenes.world_matrices(obj, frames)[:, :3, 3]


def time_pathglide(path, n: int, frames: tuple[int, int], timing: str, **formation):
    objs = new_objects("Glide", n)
    t0 = time.perf_counter()
    pathglide.bake(objs, path, frames=frames, timing=timing, orientation="tangent", **formation)
    return time.perf_counter() - t0, objs


def time_follow_path(path, n: int, frames: tuple[int, int], easing: str):
    """Follow Path + nla.bake, the way Blender users bake path animation today."""
    start, end = frames
    curve = path.data
    curve.use_path = True
    curve.path_duration = end - start
    curve.animation_data_clear()
    curve.eval_time = 0.0
    curve.keyframe_insert("eval_time", frame=start)
    curve.eval_time = float(end - start)
    curve.keyframe_insert("eval_time", frame=end)
    for kp in scenes.all_fcurves(curve)[0].keyframe_points:
        kp.interpolation = "SINE" if easing == "sine" else "LINEAR"
        kp.easing = "EASE_IN_OUT"
    objs = new_objects("Follow", n)
    for o in objs:
        c = o.constraints.new("FOLLOW_PATH")
        c.target = path
        c.use_curve_follow = True
        c.forward_axis = "FORWARD_Y"
        c.up_axis = "UP_Z"
    view_layer = bpy.context.view_layer
    view_layer.update()  # newly linked objects join view_layer.objects only on update
    for o in view_layer.objects:
        o.select_set(o in objs)
    view_layer.objects.active = objs[0]
    t0 = time.perf_counter()
    bpy.ops.nla.bake(
        frame_start=start, frame_end=end, only_selected=True, visual_keying=True,
        clear_constraints=True, bake_types={"OBJECT"},
    )
    elapsed = time.perf_counter() - t0
    curve.animation_data_clear()
    return elapsed, objs


def time_raw_foreach_set(n: int, frames: tuple[int, int]) -> float:
    """Lower bound: the same number of keys (7 channels) written with foreach_set."""
    from pathglide.addon import compat

    objs = new_objects("Raw", n)
    f = np.arange(frames[0], frames[1] + 1, dtype=np.float32)
    co = np.empty(2 * len(f), np.float32)
    co[0::2] = f
    co[1::2] = np.linspace(0, 1, len(f))
    t0 = time.perf_counter()
    for o in objs:
        o.rotation_mode = "QUATERNION"
        compat.ensure_action(o, o.name + "Action")
        for data_path, count in (("location", 3), ("rotation_quaternion", 4)):
            for i in range(count):
                fc = compat.ensure_fcurve(o, data_path, i, "Object Transforms")
                fc.keyframe_points.add(len(f))
                fc.keyframe_points.foreach_set("co", co)
    elapsed = time.perf_counter() - t0
    remove(objs)
    return elapsed


def speed_variation(curve: ExactCurve, pos: np.ndarray) -> tuple[float, float]:
    """Largest deviation of per-frame arc-length steps from their mean, relative to
    the mean step and relative to the path length."""
    steps = np.diff(curve.arc_length_at(pos))
    worst = float(np.max(np.abs(steps - steps.mean())))
    return worst / float(steps.mean()), worst / curve.length


TOLERANCES = (1e-2, 1e-3, 1e-4, 1e-5)


def catmull_rom_points(n: int = 200) -> np.ndarray:
    """A winding 3D path through ``n`` points (a wandering spiral), world space, (n, 3)."""
    rng = np.random.default_rng(17)
    a = np.linspace(0, 6 * np.pi, n)
    r = 8 + 2 * np.sin(3.1 * a) + rng.uniform(-0.3, 0.3, n)
    return np.column_stack([r * np.cos(a), r * np.sin(a), 2 * np.sin(0.7 * a) + rng.uniform(-0.2, 0.2, n)])


def key_counts(label: str, frames: tuple[int, int], **options) -> None:
    """Keys and errors of tolerance bakes beside the per-frame bake, one object."""
    (every,) = new_objects("Every", 1)
    entry = pathglide.bake(every, frames=frames, timing="sine", orientation="tangent", **options)["objects"][0]
    print(f"\n### {label}, {frames[1] - frames[0] + 1} frames, timing sine, orientation tangent\n")
    print("| keys | per channel | worst error (frames, half frames, eighths) | worst angle | at half frames | "
          "half-frame angle | fit time (s) |")
    print("|---|---:|---:|---:|---:|---:|---:|")
    print(f"| a key per frame | {entry['keys_written']} | 0 at frames | 0 at frames | {entry['max_half_frame_error']:.2e} | "
          f"{entry['max_half_frame_angle_error']:.3g}° | - |")
    remove([every])
    for angle in (0.05, 1.0):
        for tol in TOLERANCES:
            (obj,) = new_objects("Few", 1)
            t0 = time.perf_counter()
            e = pathglide.bake(obj, frames=frames, timing="sine", orientation="tangent", key_tolerance=tol,
                               angle_tolerance=angle, **options)["objects"][0]
            took = time.perf_counter() - t0
            print(f"| tolerance {tol:g}, {angle:g}° | {e['keys_written']} | {e['max_error_between_keys']:.2e} | "
                  f"{e['max_angle_error_between_keys']:.3g}° | {e['max_half_frame_error']:.2e} | "
                  f"{e['max_half_frame_angle_error']:.3g}° | {took:.3f} |")
            remove([obj])


def bench_key_tolerance(path, n: int, frames: tuple[int, int], repeats: int, per_frame: float, exact) -> None:
    """``key_tolerance``: the bake's time and keys beside the per-frame bake, and key counts."""
    shared, own, counts = [], [], {}
    for _ in range(repeats):
        objs = new_objects("Few", n)
        t0 = time.perf_counter()
        report = pathglide.bake(objs, path, frames=frames, timing="sine", orientation="tangent", key_tolerance=1e-3)
        shared.append(time.perf_counter() - t0)
        counts["shared"] = report["objects"][0]["keys_written"]
        remove(objs)
        objs = new_objects("Few", n)
        t0 = time.perf_counter()
        report = pathglide.bake(objs, path, frames=frames, timing="sine", orientation="tangent", key_tolerance=1e-3,
                                spacing=exact.length / (2 * n))
        own.append(time.perf_counter() - t0)
        counts["own"] = sum(o["keys_written"] for o in report["objects"]) / n
        remove(objs)
    print(f"\n## Keys within a tolerance (`key_tolerance` 1e-3, angle 0.05°): {n} objects x {frames[1]} frames\n")
    print("| bake | time (s) | keys per channel | vs a key per frame |")
    print("|---|---:|---:|---:|")
    print(f"| a key per frame (above) | {per_frame:.3f} | {frames[1] - frames[0] + 1} | 1.0x |")
    print(f"| one shared motion (one fit, shared) | {min(shared):.3f} | {counts['shared']} | {min(shared) / per_frame:.1f}x |")
    print(f"| in formation (`spacing`: each its own motion and fit) | {min(own):.3f} | {counts['own']:.1f} | "
          f"{min(own) / per_frame:.1f}x |")
    key_counts("The anchor S-curve", (1, 250), path=path.name)
    key_counts("A 200-point Catmull-Rom path", (1, 1000), path_points=[tuple(p) for p in catmull_rom_points()],
               family="catmull-rom")


def bench_show_motion(path, n: int, frames: tuple[int, int], repeats: int) -> None:
    """Show Motion's cost: the same bakes with and without the helper objects, side by side."""
    rows = []
    for count, span in ((1, (1, 250)), (n, frames)):
        plain, shown, size = [], [], 0
        for _ in range(repeats):
            for show, times in ((False, plain), (True, shown)):
                objs = new_objects("Shown", count)
                t0 = time.perf_counter()
                pathglide.bake(objs, path, frames=span, timing="sine", orientation="tangent", show_motion=show)
                times.append(time.perf_counter() - t0)
                if show:
                    size = len(objs[0].pathglide.segments[0].motion_object.data.polygons)
                pathglide.clear_bake(objs)
                remove(objs)
        rows.append((count, span[1] - span[0] + 1, min(plain), min(shown), size))
    print("\n## Show Motion: the bake with and without its helper objects\n")
    print("| objects x frames | bake (s) | with Show Motion (s) | extra per object (ms) | triangles a helper |")
    print("|---|---:|---:|---:|---:|")
    for count, length, plain_t, shown_t, size in rows:
        print(f"| {count} x {length} | {plain_t:.3f} | {shown_t:.3f} | {(shown_t - plain_t) / count * 1e3:.2f} | {size} |")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--objects", type=int, default=200)
    parser.add_argument("--frames", type=int, default=1000)
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args(argv)
    addon.register()
    try:
        bpy.ops.wm.read_factory_settings(use_empty=True)
        path = scenes.bezier_curve("SCurve")
        exact = ExactCurve(scenes.stored_segments(path))
        frames = (1, args.frames)
        keys = args.objects * args.frames * 7

        glide, follow, raw, formation = [], [], [], []
        for _ in range(args.repeats):
            t, objs = time_pathglide(path, args.objects, frames, "sine")
            glide.append(t)
            glide_pos = positions(objs[0], range(1, args.frames + 1))
            remove(objs)
            # The same objects in formation: each its own offset, so each its own motion.
            t, objs = time_pathglide(path, args.objects, frames, "sine", spacing=exact.length / (2 * args.objects))
            formation.append(t)
            remove(objs)
            t, objs = time_follow_path(path, args.objects, frames, "sine")
            follow.append(t)
            follow_pos = positions(objs[0], range(1, args.frames + 1))
            remove(objs)
            raw.append(time_raw_foreach_set(args.objects, frames))

        # Constant speed, one object each: how constant is "constant"?
        _, (g,) = time_pathglide(path, 1, frames, "constant")
        _, (fp,) = time_follow_path(path, 1, frames, "constant")
        g_const, f_const = positions(g, range(1, args.frames + 1)), positions(fp, range(1, args.frames + 1))

        tg, tf, tr = min(glide), min(follow), min(raw)
        print(f"\n## Bake {args.objects} objects x {args.frames} frames ({keys:,} keys), S-curve, timing sine, "
              f"orientation tangent")
        print(f"Blender {'.'.join(map(str, bpy.app.version))}, best of {args.repeats}; exact length "
              f"{exact.length:.10f} (issue value {ref.S_CURVE_LENGTH})\n")
        print("| method | time (s) | vs nla.bake | max distance from the exact curve |")
        print("|---|---:|---:|---:|")
        print(f"| Follow Path + `nla.bake(visual_keying=True)` | {tf:.3f} | 1.0x | {exact.max_distance(follow_pos):.2e} |")
        print(f"| **Pathglide** `pathglide.bake` | {tg:.3f} | **{tf / tg:.1f}x faster** | {exact.max_distance(glide_pos):.2e} |")
        print(f"| raw `foreach_set` of the same keys (lower bound) | {tr:.3f} | {tf / tr:.1f}x | - |")
        tn = min(formation)
        print(f"\n{args.objects} followers in formation (`spacing`, each its own motion): {tn:.3f} s, beside "
              f"{tg:.3f} s for {args.objects} single bakes of one shared motion ({tn / tg:.2f}x).")
        print("\nConstant timing, one object: per-frame arc-length steps against their mean, and distance "
              "from the curve (keys are stored in float32, about 1e-7 relative):\n")
        print("| method | max step deviation / mean step | ... / path length | max distance / path length |")
        print("|---|---:|---:|---:|")
        for name, pos in (("Follow Path (linear eval_time)", f_const), ("Pathglide (constant)", g_const)):
            per_step, per_length = speed_variation(exact, pos)
            print(f"| {name} | {per_step:.2e} | {per_length:.2e} | {exact.max_distance(pos) / exact.length:.2e} |")
        print(f"\nAll times: Pathglide {[round(t, 3) for t in glide]}, nla.bake {[round(t, 3) for t in follow]}, "
              f"raw {[round(t, 3) for t in raw]}")
        bench_key_tolerance(path, args.objects, frames, args.repeats, tg, exact)
        bench_show_motion(path, args.objects, frames, args.repeats)
    finally:
        addon.unregister()
    return 0


if __name__ == "__main__":
    sys.exit(main())
