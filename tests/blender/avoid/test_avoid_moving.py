"""Avoid Obstacles past moving obstacles (``frames``): a character crossing a street with
keyed cars, built from factory settings.

The independent check is Blender's own evaluation: after the bake the scene is stepped
through every frame and sub-frame (``frame_set(f, subframe=x)``), the walker's world
position read from its baked F-curves and each car's from its own keys, parent or
constraint, and the distance measured to the car's enclosing sphere -- its radius from the
car's dimensions in closed form (half the box's diagonal), not from the code under test.
"""

from __future__ import annotations

import json
import math

import bpy
import numpy as np
import pytest
from blendfiles import cli, digest

import pathglide
from pathglide.addon.settings.avoid import avoid_options
from pathglide.core.errors import InvalidParameterError, PathglideError

import scenes

CLEARANCE = 0.5
FRAMES = (1, 121)
CAR = (4.0, 1.8, 1.0)  # the cars' box: length, width, height
CAR_RADIUS = 0.5 * math.sqrt(sum(c * c for c in CAR))
WALKER = 0.3


def street() -> bpy.types.Collection:
    """Two cars in two lanes: CarA keyed along +x (through x = 0 at frame 61), CarB carried by
    a keyed parent empty (a convoy) along -x, and a parked van far away that does not move;
    Start and Goal on either side, the walker (a ball of radius 0.3) at the start."""
    scene = bpy.context.scene
    scene.frame_start, scene.frame_end = FRAMES
    col = bpy.data.collections.new("Traffic")
    scene.collection.children.link(col)

    def box(name: str, location) -> bpy.types.Object:
        bpy.ops.mesh.primitive_cube_add(size=1.0, location=location, scale=CAR)
        obj = bpy.context.object
        obj.name = name
        for c in list(obj.users_collection):
            c.objects.unlink(obj)
        col.objects.link(obj)
        return obj

    a = box("CarA", (-40.0, -2.0, 0.5))
    scenes.keyframe_location(a, [1, 121], [(-40.0, -2.0, 0.5), (40.0, -2.0, 0.5)])
    convoy = scenes.empty("Convoy")
    scenes.keyframe_location(convoy, [1, 121], [(45.0, 2.0, 0.5), (-35.0, 2.0, 0.5)])
    b = box("CarB", (0.0, 0.0, 0.0))
    b.parent = convoy
    box("Van", (30.0, 8.0, 0.5))
    for name, loc in (("Start", (0.0, -6.0, 0.5)), ("Goal", (0.0, 6.0, 0.5))):
        scenes.empty(name).location = loc
    bpy.ops.mesh.primitive_uv_sphere_add(radius=WALKER, location=(0.0, -6.0, 0.5))
    bpy.context.object.name = "Walker"
    scene.frame_set(1)
    return col


def blender_clearance(step: float = 0.1) -> tuple[float, float, str, np.ndarray]:
    """The walker's smallest clearance from the cars' spheres over every frame and sub-frame,
    as Blender evaluates both: (clearance, frame, car, walker positions (n, 3))."""
    scene = bpy.context.scene
    walker = bpy.data.objects["Walker"]
    cars = [bpy.data.objects[n] for n in ("CarA", "CarB")]
    original = scene.frame_current
    worst, at, who, path = math.inf, 0.0, "", []
    try:
        for f in np.arange(FRAMES[0], FRAMES[1] + 1e-9, step):
            whole = math.floor(f)
            scene.frame_set(int(whole), subframe=float(f - whole))
            p = np.array(walker.matrix_world.translation)
            path.append(p)
            for car in cars:
                d = float(np.linalg.norm(p - np.array(car.matrix_world.translation))) - CAR_RADIUS - WALKER
                if d < worst:
                    worst, at, who = d, float(f), car.name
    finally:
        scene.frame_set(original)
    return worst, at, who, np.array(path)


def test_api_walker_crosses_the_street_between_the_cars():
    street()
    curve, report = pathglide.avoid("Start", "Goal", "Traffic", object="Walker", frames=FRAMES,
                                    clearance=CLEARANCE, ground=True)
    mover = report["mover"]
    assert mover["moving_obstacles"] == ["CarA", "CarB"]  # the van stands still: a still obstacle
    assert report["obstacles"] == [{"name": "Van", "shape": "box"}, {"name": "CarA", "shape": "sphere", "moving": True},
                                   {"name": "CarB", "shape": "sphere", "moving": True}]
    # The top-level clearance is over every obstacle: here a car's (the van is far away).
    assert report["min_clearance"] == mover["min_clearance"] < 5
    assert report["min_clearance_obstacle"] == mover["min_clearance_obstacle"] in ("CarA", "CarB")
    assert report["min_clearance_frame"] == mover["min_clearance_frame"]
    assert mover["certified_margin"] >= 0
    assert mover["bake"]["ok"]
    worst, at, who, path = blender_clearance()
    # Blender's own evaluation at frames and sub-frames keeps the clearance.
    assert worst >= CLEARANCE, f"clearance {worst:.4g} at frame {at:g} from {who}"
    # The report's figure is the plan's; Blender's keys, interpolated between frames, agree closely.
    assert worst == pytest.approx(mover["min_clearance"], abs=0.02)
    np.testing.assert_allclose(path[0], (0, -6, 0.5), atol=1e-5)
    np.testing.assert_allclose(path[-1], (0, 6, 0.5), atol=1e-5)
    assert (np.diff(path[:, 1]) >= -1e-5).all()  # it never walks back
    # It has to wait or hurry: the constant-speed crossing is hit by a car.
    t = np.arange(FRAMES[0], FRAMES[1] + 1e-9, 0.1)
    y = -6 + 12 * (t - FRAMES[0]) / (FRAMES[1] - FRAMES[0])
    xa, xb = -40 + 80 * (t - 1) / 120, 45 - 80 * (t - 1) / 120
    naive = np.minimum(np.hypot(xa, y + 2), np.hypot(xb, y - 2)) - CAR_RADIUS - WALKER
    assert naive.min() < 0
    print(f"\nstreet: Blender's clearance {worst:.4f} at frame {at:.2f} ({who}); planned "
          f"{mover['min_clearance']:.4f}; proven margin {mover['certified_margin']:.4g}; plan "
          f"{mover['plan_seconds']:.3f} s ({mover['grid']} rows, cells), bake {mover['bake_seconds']:.3f} s")


def test_max_speed_is_kept_in_units_per_second():
    street()
    _, report = pathglide.avoid("Start", "Goal", "Traffic", object="Walker", frames=FRAMES, clearance=CLEARANCE,
                                ground=True, max_speed=6.0)
    assert report["mover"]["peak_speed"] <= 6.0 * (1 + 1e-6)
    _, _, _, path = blender_clearance(step=0.25)
    fps = bpy.context.scene.render.fps / bpy.context.scene.render.fps_base
    speed = np.linalg.norm(np.diff(path, axis=0), axis=1) / 0.25 * fps
    assert speed.max() <= 6.0 * 1.02  # Blender's interpolation between keys, within 2 %


def test_cli_input_unchanged_and_clear_bake_restores(tmp_path):
    street()
    src = tmp_path / "street.blend"
    bpy.ops.wm.save_as_mainfile(filepath=str(src), copy=True)
    before = digest(src)
    out, rep = tmp_path / "out.blend", tmp_path / "report.json"
    code, text = cli("avoid", str(src), "-o", str(out), "--from", "Start", "--to", "Goal", "--obstacles", "Traffic",
                     "--object", "Walker", "--frames", "1", "121", "--clearance", str(CLEARANCE), "--ground",
                     "--orientation", "tangent", "--report", str(rep))
    assert code == 0, text
    assert digest(src) == before
    report = json.loads(rep.read_text())
    assert report["mover"]["bake"]["objects"][0]["status"] == "baked"
    bpy.ops.wm.open_mainfile(filepath=str(out))
    walker = bpy.data.objects["Walker"]
    assert walker.animation_data is not None and walker.animation_data.action is not None
    worst, at, who, _ = blender_clearance()
    assert worst >= CLEARANCE, f"clearance {worst:.4g} at frame {at:g} from {who}"
    # Tangent orientation: the walker's +Y looks along the route (+Y, the street's crossing).
    bpy.context.scene.frame_set(30)
    np.testing.assert_allclose(np.array(walker.matrix_world)[:3, 1], (0, 1, 0), atol=1e-4)
    pathglide.clear_bake(["Walker"])
    assert not scenes.all_fcurves(walker)
    np.testing.assert_allclose(np.array(walker.location), (0.0, -6.0, 0.5), atol=1e-6)
    # Only moving obstacles: the report is strict JSON (no Infinity for the route's own clearance).
    bpy.data.objects.remove(bpy.data.objects["Van"])
    bpy.data.objects.remove(bpy.data.objects["Walker.route"])
    src2 = tmp_path / "cars.blend"
    bpy.ops.wm.save_as_mainfile(filepath=str(src2), copy=True)
    code, text = cli("avoid", str(src2), "-o", str(tmp_path / "out2.blend"), "--from", "Start", "--to", "Goal",
                     "--obstacles", "Traffic", "--object", "Walker", "--frames", "1", "121", "--ground",
                     "--report", str(rep))
    assert code == 0, text
    strict = json.loads(rep.read_text(), parse_constant=lambda c: pytest.fail(f"not JSON: {c}"))
    # Only the cars: the top-level clearance is theirs (no still obstacle's infinity).
    assert strict["min_clearance"] == strict["mover"]["min_clearance"] >= CLEARANCE
    assert "baked 'Walker' along it over frames 1-121" in text and "past 2 moving obstacle(s)" in text, text


def _unchanged(snapshot, count):
    assert scenes.fcurve_snapshot() == snapshot
    assert len(bpy.data.objects) == count and "Walker.route" not in bpy.data.objects


def test_moving_obstacles_without_frames_are_refused_by_name():
    street()
    snapshot, count = scenes.fcurve_snapshot(), len(bpy.data.objects)
    with pytest.raises(PathglideError, match=r"'CarA', 'CarB' move .*Give the frame range \(`frames`\)"):
        pathglide.avoid("Start", "Goal", "Traffic", clearance=CLEARANCE, ground=True)
    _unchanged(snapshot, count)
    assert bpy.context.scene.frame_current == 1


def test_too_fast_to_dodge_names_the_car_and_the_frame(tmp_path):
    street()
    # A third car parked on the crossing until frame 100, then leaving: at 1.5 units/s the
    # walker cannot cross the rest of the street in the 21 frames left.
    col = bpy.data.collections["Traffic"]
    bpy.ops.mesh.primitive_cube_add(size=1.0, location=(0.0, 0.0, 0.5), scale=CAR)
    bus = bpy.context.object
    bus.name = "Bus"
    for c in list(bus.users_collection):
        c.objects.unlink(bus)
    col.objects.link(bus)
    scenes.keyframe_location(bus, [1, 100, 121], [(0.0, 0.0, 0.5), (0.0, 0.0, 0.5), (30.0, 0.0, 0.5)])
    bpy.context.scene.frame_set(1)
    snapshot, count = scenes.fcurve_snapshot(), len(bpy.data.objects)
    with pytest.raises(PathglideError, match=r"'Bus' blocks the route at frame \d+(\.\d+)?.*`max_speed`") as info:
        pathglide.avoid("Start", "Goal", "Traffic", object="Walker", frames=FRAMES, clearance=CLEARANCE,
                        ground=True, max_speed=3.0)
    assert info.value.parameter == "max_speed"
    assert 1 <= info.value.time <= 100  # while the bus is parked on the crossing
    _unchanged(snapshot, count)
    # The command line says the same, in its words, and writes nothing.
    src = tmp_path / "bus.blend"
    bpy.ops.wm.save_as_mainfile(filepath=str(src), copy=True)
    out = tmp_path / "out.blend"
    code, text = cli("avoid", str(src), "-o", str(out), "--from", "Start", "--to", "Goal", "--obstacles", "Traffic",
                     "--object", "Walker", "--frames", "1", "121", "--ground", "--max-speed", "3")
    assert code != 0 and "'Bus' blocks the route at frame" in text and "--max-speed" in text, text
    assert not out.exists()


def test_frames_without_a_mover_and_speed_without_frames_are_refused():
    street()
    snapshot, count = scenes.fcurve_snapshot(), len(bpy.data.objects)
    with pytest.raises(PathglideError, match=r"`frames` plans the timing of the mover.*`object`"):
        pathglide.avoid("Start", "Goal", "Traffic", frames=FRAMES)
    with pytest.raises(PathglideError, match=r"`max_speed` is for baking the mover"):
        pathglide.avoid("Start", "Goal", "Van", max_speed=2.0)
    _unchanged(snapshot, count)


def test_panel_bakes_the_mover():
    col = street()
    scene = bpy.context.scene
    settings = scene.pathglide_avoid
    settings.from_object, settings.to_object = bpy.data.objects["Start"], bpy.data.objects["Goal"]
    settings.obstacles, settings.ground, settings.clearance = col, True, CLEARANCE
    settings.bake_mover, settings.frame_start, settings.frame_end = True, *FRAMES
    with bpy.context.temp_override(scene=scene):
        with pytest.raises(RuntimeError, match="Choose the mover to bake"):
            bpy.ops.pathglide.avoid_obstacles()
        settings.mover = bpy.data.objects["Walker"]
        assert bpy.ops.pathglide.avoid_obstacles() == {"FINISHED"}
    worst, at, who, _ = blender_clearance(step=0.25)
    assert worst >= CLEARANCE, f"clearance {worst:.4g} at frame {at:g} from {who}"


def test_rebake_replaces_the_segment_and_user_keys_stop_it_cleanly():
    street()
    args = dict(object="Walker", frames=FRAMES, clearance=CLEARANCE, ground=True)
    pathglide.avoid("Start", "Goal", "Traffic", **args)
    curve, report = pathglide.avoid("Start", "Goal", "Traffic", **args)  # again: curve refilled, bake replaced
    assert report["replaced"] and report["mover"]["bake"]["ok"]
    walker = bpy.data.objects["Walker"]
    assert len(walker.pathglide.segments) == 1
    assert sum(o.name.startswith("Walker.route") for o in bpy.data.objects) == 1
    # A walker with a key of the user's in the way: the bake stops, the new curve goes again.
    pathglide.clear_bake(["Walker"])
    bpy.data.objects.remove(curve)
    walker.location = (0.0, -6.0, 0.5)
    walker.keyframe_insert("location", frame=50)
    snapshot, count = scenes.fcurve_snapshot(), len(bpy.data.objects)
    with pytest.raises(PathglideError, match="Walker"):
        pathglide.avoid("Start", "Goal", "Traffic", **args)
    _unchanged(snapshot, count)


def test_constraints_and_drivers_move_obstacles_sampled_as_blender_evaluates_them():
    from pathglide.addon.scene.moving_obstacles import sample_frames, split_moving
    from pathglide.addon.scene.obstacles import read_obstacles

    col = street()
    scene = bpy.context.scene
    # A cube that follows the keyed convoy by a Copy Location constraint, one moved by a
    # driver on its x (x = frame / 4), and one with a constraint that keeps it where it is.
    def cube(name, location):
        bpy.ops.mesh.primitive_cube_add(size=1.0, location=location)
        obj = bpy.context.object
        obj.name = name
        for c in list(obj.users_collection):
            c.objects.unlink(obj)
        col.objects.link(obj)
        return obj

    follower = cube("Follower", (0.0, 20.0, 0.5))
    con = follower.constraints.new("COPY_LOCATION")
    con.target, con.use_offset = bpy.data.objects["Convoy"], True
    driven = cube("Driven", (0.0, 30.0, 0.5))
    fc = driven.driver_add("location", 0)
    fc.driver.expression = "frame / 4"
    kept = cube("Kept", (10.0, 30.0, 0.5))
    kept.constraints.new("LIMIT_ROTATION")
    scene.frame_set(1)
    depsgraph = bpy.context.evaluated_depsgraph_get()
    obstacles, _ = read_obstacles("Traffic", "sphere", depsgraph)
    frames = sample_frames(1, 9, 4)
    still, moving = split_moving(obstacles, scene, frames)
    assert scene.frame_current == 1 and scene.frame_subframe == 0.0  # the frame is restored
    assert sorted(o.name for o in still) == ["Kept", "Van"]
    by_name = {m.name: m for m in moving}
    assert sorted(by_name) == ["CarA", "CarB", "Driven", "Follower"]
    # Against Blender's own evaluation at each sub-frame (a cube's sphere is centred on its origin).
    for f in frames[::3]:
        whole = math.floor(f)
        scene.frame_set(int(whole), subframe=float(f - whole))
        for name, m in by_name.items():
            np.testing.assert_allclose(m.at([f])[0], np.array(bpy.data.objects[name].matrix_world.translation),
                                       atol=1e-5)
    scene.frame_set(1)
    assert by_name["Driven"].radius == pytest.approx(math.sqrt(3) / 2, rel=1e-6)
    assert by_name["CarA"].radius == pytest.approx(CAR_RADIUS, rel=1e-6)


def test_the_mover_as_its_own_start_starts_where_it_is_on_the_first_frame():
    street()
    args = dict(object="Walker", frames=FRAMES, clearance=CLEARANCE, ground=True, name="Crossing")
    pathglide.avoid("Walker", "Goal", "Traffic", **args)
    bpy.context.scene.frame_set(60)  # the walker is half-way across now
    curve, report = pathglide.avoid("Walker", "Goal", "Traffic", **args)
    assert report["replaced"]
    np.testing.assert_allclose(scenes.stored_segments(curve)[0, 0], (0.0, -6.0, 0.5), atol=1e-5)
    worst, at, who, path = blender_clearance()
    np.testing.assert_allclose(path[0], (0.0, -6.0, 0.5), atol=1e-5)
    assert worst >= CLEARANCE, f"clearance {worst:.4g} at frame {at:g} from {who}"


def test_frames_with_nothing_moving_bake_an_even_pace():
    street()
    curve, report = pathglide.avoid("Start", "Goal", "Van", object="Walker", frames=FRAMES, ground=True)
    mover = report["mover"]
    assert mover["moving_obstacles"] == [] and mover["certified_margin"] is None
    json.dumps(report, allow_nan=False)  # strict JSON
    _, _, _, path = blender_clearance(step=1.0)
    # An even pace: Blender's positions at every frame on the straight crossing.
    np.testing.assert_allclose(path[:, 1], np.linspace(-6, 6, len(path)), atol=1e-4)


def test_every_obstacle_moving_says_so_without_an_infinite_clearance():
    street()
    _, report = pathglide.avoid("Start", "Goal", "CarA,CarB", object="Walker", frames=FRAMES,
                                clearance=CLEARANCE, ground=True)
    assert [o["name"] for o in report["obstacles"] if not o.get("moving")] == []
    assert report["mover"]["moving_obstacles"] == ["CarA", "CarB"]
    made = [m for m in report["messages"] if "Made " in m]
    assert made and "with no still obstacle" in made[0] and "clearance inf" not in made[0], report["messages"]
    json.dumps(report, allow_nan=False)


def test_show_motion_shows_the_planned_timing_of_the_mover():
    street()
    _, report = pathglide.avoid("Start", "Goal", "Traffic", object="Walker", frames=FRAMES, clearance=CLEARANCE,
                                ground=True, show_motion=True, motion_marks=20)
    (entry,) = report["mover"]["bake"]["objects"]
    helper = bpy.data.objects["Walker"].pathglide.segments[0].motion_object
    assert helper.name == "Walker.motion"
    assert helper["speed_high"] == pytest.approx(entry["max_speed"])
    # The legend's range is the walker's, as Blender plays it (speeds between frames).
    _, _, _, path = blender_clearance(step=1.0)
    fps = bpy.context.scene.render.fps / bpy.context.scene.render.fps_base
    speeds = np.linalg.norm(np.diff(path, axis=0), axis=1) * fps
    assert helper["speed_high"] == pytest.approx(speeds.max(), rel=1e-3)
    assert helper["speed_low"] == pytest.approx(speeds.min(), abs=1e-3 * speeds.max())
    with pytest.raises(InvalidParameterError, match="`show_motion`"):
        pathglide.avoid("Start", "Goal", "Traffic", clearance=CLEARANCE, ground=True, show_motion=True)


def test_the_panel_takes_the_movers_radius_or_the_one_given_even_zero():
    street()
    settings = bpy.context.scene.pathglide_avoid
    settings.from_object, settings.to_object = bpy.data.objects["Start"], bpy.data.objects["Goal"]
    settings.obstacles, settings.mover = bpy.data.collections["Traffic"], bpy.data.objects["Walker"]
    settings.radius = 0.0
    assert avoid_options(settings).radius is None  # Mover's Radius (on by default): the mesh decides
    settings.movers_radius = False
    assert avoid_options(settings).radius == 0.0  # an explicit 0: the mover's origin keeps the clearance
    settings.radius = 0.25
    assert avoid_options(settings).radius == 0.25
    settings.mover = None
    assert avoid_options(settings).radius == 0.25
