"""Build the Pathglide demo from nothing, bake it with the CLI, render it, plot it.

``make demo`` runs this.  A paper dart flies a Bézier path, banking into its turns, a
camera rides a rail looking at it, a car drives over a hilly terrain on the
shortest path across it (``pathglide surface-path``), upright on the slopes, and a
train of four wagons runs two laps of a monorail loop, each wagon a fixed distance
behind the one in front (a formation), and a drone flies through a row of pillars past a
drifting balloon: ``pathglide avoid`` plans its route and its timing together (it slows
to let the balloon pass) and bakes it.  It writes, in this folder:

- ``pathglide-demo-scene.blend``  the scene before baking (built here with bpy);
- ``pathglide-demo-route.blend``  the scene with the car's route on the terrain
                                  (written by ``pathglide surface-path``);
- ``pathglide-demo-drone.blend``  with the drone's route and bake (written by ``pathglide avoid``);
- ``pathglide-demo.blend``        the baked scene (written by ``pathglide bake --spec shot.toml``);
- ``report.json``                 the bake report;
- ``contact-sheet.png``           frames rendered with Cycles on the CPU;
- ``speed.png``                   speed over time of the dart and the camera.
"""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
os.environ.setdefault("BLENDER_USER_RESOURCES", tempfile.mkdtemp(prefix="pathglide-demo-"))

import bpy  # noqa: E402
import numpy as np  # noqa: E402

from pathglide.addon.cli.output import Output  # noqa: E402

SCENE = HERE / "pathglide-demo-scene.blend"
ROUTED = HERE / "pathglide-demo-route.blend"
ROUTE_REPORT = HERE / "route-report.json"
DRONE = HERE / "pathglide-demo-drone.blend"
DRONE_REPORT = HERE / "drone-report.json"
BAKED = HERE / "pathglide-demo.blend"
REPORT = HERE / "report.json"
SHEET = HERE / "contact-sheet.png"
SPEED = HERE / "speed.png"
SHEET_FRAMES = [1, 20, 40, 60, 80, 100, 110, 120]


def material(name: str, rgb: tuple[float, float, float], emission: float = 0.0) -> bpy.types.Material:
    mat = bpy.data.materials.new(name)
    mat.use_nodes = True
    bsdf = mat.node_tree.nodes["Principled BSDF"]
    bsdf.inputs["Base Color"].default_value = (*rgb, 1.0)
    if emission:
        key = "Emission Color" if "Emission Color" in bsdf.inputs else "Emission"
        bsdf.inputs[key].default_value = (*rgb, 1.0)
        bsdf.inputs["Emission Strength"].default_value = emission
    return mat


def bezier_path(name: str, points: list[tuple[float, float, float]], bevel: float = 0.0,
                cyclic: bool = False) -> bpy.types.Object:
    cu = bpy.data.curves.new(name, "CURVE")
    cu.dimensions = "3D"
    cu.bevel_depth = bevel
    sp = cu.splines.new("BEZIER")
    sp.use_cyclic_u = cyclic
    sp.bezier_points.add(len(points) - 1)
    for bp, p in zip(sp.bezier_points, points):
        bp.co = p
        bp.handle_left_type = bp.handle_right_type = "AUTO"
    obj = bpy.data.objects.new(name, cu)
    bpy.context.scene.collection.objects.link(obj)
    return obj


def dart() -> bpy.types.Object:
    """A paper dart pointing along +Y with its fin up +Z (Pathglide's default axes)."""
    verts = [(0, 1.4, 0), (-0.85, -0.7, 0), (0.85, -0.7, 0), (0, -0.7, 0.55), (0, -0.45, -0.12)]
    faces = [(0, 1, 4), (0, 4, 2), (0, 3, 1), (0, 2, 3), (1, 3, 4), (2, 4, 3)]
    mesh = bpy.data.meshes.new("Dart")
    mesh.from_pydata(verts, [], faces)
    mesh.materials.append(material("DartOrange", (1.0, 0.35, 0.05), emission=2.0))
    obj = bpy.data.objects.new("Dart", mesh)
    bpy.context.scene.collection.objects.link(obj)
    return obj


def terrain(size: float = 40.0, n: int = 120) -> bpy.types.Object:
    """Rolling hills, one of them between the car's start and its goal."""
    x, y = np.meshgrid(np.linspace(-size / 2, size / 2, n), np.linspace(-size / 2, size / 2, n))
    z = (2.2 * np.exp(-((x - 1.0) ** 2 + (y + 1.5) ** 2) / 14.0) + 0.35 * np.sin(0.45 * x) * np.cos(0.38 * y)
         - 1.0)
    verts = np.column_stack([x.ravel(), y.ravel(), z.ravel()])
    i, j = np.meshgrid(np.arange(n - 1), np.arange(n - 1))
    a = (j * n + i).ravel()
    quads = np.column_stack([a, a + 1, a + n + 1, a + n])
    mesh = bpy.data.meshes.new("Terrain")
    mesh.vertices.add(len(verts))
    mesh.vertices.foreach_set("co", verts.astype(np.float32).ravel())
    mesh.loops.add(quads.size)
    mesh.loops.foreach_set("vertex_index", quads.astype(np.int32).ravel())
    mesh.polygons.add(len(quads))
    mesh.polygons.foreach_set("loop_start", np.arange(0, quads.size, 4, dtype=np.int32))
    mesh.update()
    mesh.shade_smooth()
    mesh.materials.append(material("Ground", (0.12, 0.16, 0.1)))
    obj = bpy.data.objects.new("Terrain", mesh)
    bpy.context.scene.collection.objects.link(obj)
    return obj


def car() -> bpy.types.Object:
    """A small car: a body 1.6 long along +Y, its roof up +Z (Pathglide's default axes)."""
    bpy.ops.mesh.primitive_cube_add(size=1.0, location=(0, 0, 0))
    body = bpy.context.active_object
    body.name = "Car"
    body.data.name = "Car"
    body.scale = (0.8, 1.6, 0.5)
    bpy.ops.object.transform_apply(scale=True)
    body.data.materials.append(material("CarRed", (0.9, 0.08, 0.05), emission=1.0))
    return body


def train(cars: int = 4) -> None:
    """Monorail wagons ``Wagon.1`` … ``Wagon.4``, each 1.5 long along +Y: one formation."""
    mat = material("WagonGreen", (0.1, 0.85, 0.35), emission=1.2)
    for k in range(1, cars + 1):
        bpy.ops.mesh.primitive_cube_add(size=1.0, location=(0, 0, 0))
        wagon = bpy.context.active_object
        wagon.name = wagon.data.name = f"Wagon.{k}"
        wagon.scale = (0.6, 1.5, 0.5)
        bpy.ops.object.transform_apply(scale=True)
        wagon.data.materials.append(mat)


def pillars_and_balloon() -> None:
    """A row of pillars on the far side of the hills, a balloon that drifts across the row
    (keyed), both in the collection ``Pillars``; the drone and the ends of its flight."""
    col = bpy.data.collections.new("Pillars")
    bpy.context.scene.collection.children.link(col)
    stone = material("PillarStone", (0.55, 0.5, 0.45))
    spots = [(-11, 13), (-8, 15.5), (-5, 12.5), (-2, 15), (1, 13.2), (4, 15.8), (7, 12.8), (10, 14.6), (13, 13)]
    for k, (x, y) in enumerate(spots):
        bpy.ops.mesh.primitive_cube_add(size=1.0, location=(x, y, 4.0), rotation=(0.0, 0.0, 0.35 * k))
        pillar = bpy.context.active_object
        pillar.name = f"Pillar.{k + 1}"
        pillar.scale = (1.0, 1.0, 8.0)
        pillar.data.materials.append(stone)
        for c in pillar.users_collection:
            c.objects.unlink(pillar)
        col.objects.link(pillar)
    bpy.ops.mesh.primitive_uv_sphere_add(radius=0.9, location=(2.5, 24.0, 5.0))
    balloon = bpy.context.active_object
    balloon.name = "Balloon"
    balloon.data.materials.append(material("BalloonRed", (0.95, 0.15, 0.1), emission=0.8))
    # It drifts south across the drone's way, where an even pace would meet it.
    for frame, y in ((1, 24.0), (120, 10.0)):
        balloon.location.y = y
        balloon.keyframe_insert("location", index=1, frame=frame)  # two keys set up the scene
    for c in balloon.users_collection:
        c.objects.unlink(balloon)
    col.objects.link(balloon)
    bpy.ops.mesh.primitive_cone_add(radius1=0.35, depth=0.5, location=(0, 0, 0), rotation=(0.0, math.pi / 2, 0.0))
    drone = bpy.context.active_object
    drone.name = "Drone"
    bpy.ops.object.transform_apply(rotation=True)
    drone.data.materials.append(material("DroneYellow", (1.0, 0.8, 0.1), emission=1.5))
    for name, where in (("DroneStart", (-15.0, 14.0, 5.0)), ("DroneGoal", (16.0, 14.5, 5.5))):
        marker = bpy.data.objects.new(name, None)
        marker.location = where
        bpy.context.scene.collection.objects.link(marker)


def build_scene() -> None:
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    scene.frame_start, scene.frame_end = 1, 120
    scene.render.fps = 24
    flight = bezier_path(
        "FlightPath",
        [(-9, -6, 1), (-4, 2, 4), (2, 5, 1.5), (7, 0, 3.5), (4, -6, 6), (-3, -3, 2.5)],
        bevel=0.03,
    )
    flight.data.materials.append(material("PathCyan", (0.1, 0.7, 1.0), emission=1.5))
    # The camera's rail runs beside the flight path, wider and higher.
    bezier_path("CameraRail", [(-14, -12, 6), (-9, 5, 8), (3, 11, 6), (13, 1, 8), (8, -13, 10), (-6, -9, 7)])
    dart()
    cam = bpy.data.objects.new("ChaseCam", bpy.data.cameras.new("ChaseCam"))
    cam.data.lens = 28
    scene.collection.objects.link(cam)
    scene.camera = cam
    terrain()
    car()
    # A closed monorail loop over the hills, round which a train of wagons runs two laps.
    rail = bezier_path("Monorail", [(-9, -3, 2.6), (-4, -9, 3.2), (5, -8, 2.8), (10, 0, 3.4), (6, 8, 3.0),
                                    (-3, 9, 3.4), (-10, 5, 2.8)], bevel=0.04, cyclic=True)
    rail.data.materials.append(material("RailGrey", (0.6, 0.6, 0.65)))
    train()
    pillars_and_balloon()
    for name, where in (("CarStart", (-9.0, -9.0, 0.0)), ("CarGoal", (9.0, 6.0, 0.0))):
        marker = bpy.data.objects.new(name, None)
        marker.location = where
        scene.collection.objects.link(marker)
    sun = bpy.data.objects.new("Sun", bpy.data.lights.new("Sun", "SUN"))
    sun.data.energy = 3.0
    sun.rotation_euler = (math.radians(40), math.radians(15), math.radians(30))
    scene.collection.objects.link(sun)
    world = bpy.data.worlds.new("Sky")
    world.use_nodes = True
    world.node_tree.nodes["Background"].inputs["Color"].default_value = (0.05, 0.09, 0.16, 1.0)
    world.node_tree.nodes["Background"].inputs["Strength"].default_value = 1.0
    scene.world = world
    render = scene.render
    render.engine = "CYCLES"
    scene.cycles.device = "CPU"
    scene.cycles.samples = 16
    scene.cycles.use_denoising = False
    render.resolution_x, render.resolution_y, render.resolution_percentage = 320, 180, 100
    render.image_settings.file_format = "PNG"
    scene.view_settings.view_transform = "Standard"  # keep the colours saturated
    bpy.ops.wm.save_as_mainfile(filepath=str(SCENE))


def route_with_the_cli() -> None:
    """The car's route: the shortest path over the terrain, lifted by half the car's height."""
    cli = Path(sys.executable).with_name("pathglide")
    cmd = [str(cli), "surface-path", str(SCENE), "-o", str(ROUTED), "--surface", "Terrain", "--from", "CarStart",
           "--to", "CarGoal", "--offset", "0.25", "--name", "CarRoute", "--report", str(ROUTE_REPORT)]
    print("$", " ".join(os.path.relpath(c) if os.path.isabs(c) else c for c in cmd))
    subprocess.run(cmd, check=True, timeout=600)


def fly_the_drone_with_the_cli() -> None:
    """The drone's route through the pillars in 3D and its timing past the balloon, baked."""
    cli = Path(sys.executable).with_name("pathglide")
    cmd = [str(cli), "avoid", str(ROUTED), "-o", str(DRONE), "--from", "DroneStart", "--to", "DroneGoal",
           "--obstacles", "Pillars", "--clearance", "0.6", "--object", "Drone", "--frames", "1", "120",
           "--orientation", "tangent", "--name", "DroneRoute", "--report", str(DRONE_REPORT)]
    print("$", " ".join(os.path.relpath(c) if os.path.isabs(c) else c for c in cmd))
    subprocess.run(cmd, check=True, timeout=600)


def bake_with_the_cli() -> None:
    cli = Path(sys.executable).with_name("pathglide")
    cmd = [str(cli), "bake", str(DRONE), "-o", str(BAKED), "--spec", str(HERE / "shot.toml"), "--report", str(REPORT)]
    print("$", " ".join(os.path.relpath(c) if os.path.isabs(c) else c for c in cmd))
    subprocess.run(cmd, check=True, timeout=600)


def render_contact_sheet(frames_dir: Path) -> list[Path]:
    # Cycles logs every tile and sample; the demo says what it made instead.
    with Output().blender_speaking():
        bpy.ops.wm.open_mainfile(filepath=str(BAKED))
        scene = bpy.context.scene
        out = []
        for f in SHEET_FRAMES:
            scene.frame_set(f)
            scene.render.filepath = str(frames_dir / f"frame-{f:04d}.png")
            bpy.ops.render.render(write_still=True)
            out.append(Path(scene.render.filepath))
    print(f"Rendered {len(out)} frames with Cycles for the contact sheet.")
    return out


def keyed_positions(name: str) -> tuple[np.ndarray, np.ndarray]:
    """Frames and world positions of a baked object, read back from the file."""
    scene = bpy.context.scene
    obj = bpy.data.objects[name]
    frames = np.arange(scene.frame_start, scene.frame_end + 1)
    pos = []
    for f in frames:
        scene.frame_set(int(f))
        pos.append(np.array(obj.matrix_world.translation, dtype=float))
    return frames, np.array(pos)


def plots(images: list[Path]) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, 4, figsize=(12.8, 4.1), dpi=100)
    for ax, img, f in zip(axes.ravel(), images, SHEET_FRAMES):
        ax.imshow(plt.imread(img))
        ax.set_title(f"frame {f}", fontsize=9)
        ax.axis("off")
    fig.suptitle("Pathglide demo: the dart eases along its path, banking into the turns; the camera rides a rail "
                 "looking at it;\nthe car takes the shortest way over the hills, upright on the slopes; a train of four wagons "
                 "laps a monorail, 1.9 apart along it;\na drone threads a row of pillars, slowing to let a red balloon pass", fontsize=9)
    fig.tight_layout()
    fig.savefig(SHEET)
    plt.close(fig)

    fps = bpy.context.scene.render.fps / bpy.context.scene.render.fps_base
    fig, ax = plt.subplots(figsize=(7, 3.2), dpi=100)
    for name, style in (("Dart", "-"), ("ChaseCam", "--")):
        frames, pos = keyed_positions(name)
        speed = np.linalg.norm(np.diff(pos, axis=0), axis=1) * fps
        ax.plot(frames[:-1] + 0.5, speed, style, label=f"{name} (sine ease in/out)")
    ax.set_xlabel("frame")
    ax.set_ylabel("speed (units / s)")
    ax.set_title("Speed over time, measured from the baked keys")
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(SPEED)
    plt.close(fig)


def main() -> int:
    t0 = time.perf_counter()
    build_scene()
    route_with_the_cli()
    fly_the_drone_with_the_cli()
    bake_with_the_cli()
    with tempfile.TemporaryDirectory() as tmp:
        images = render_contact_sheet(Path(tmp))
        plots(images)
    report = json.loads(REPORT.read_text())
    route = json.loads(ROUTE_REPORT.read_text())
    print()
    print(f"  CarRoute: {route['method']} over 'Terrain' ({route['triangles']} triangles), length "
          f"{route['length']:.3f}, {route['points']} points, made in {route['path_seconds'] * 1e3:.0f} ms")
    drone = json.loads(DRONE_REPORT.read_text())
    mover = drone["mover"]
    pillars = [o for o in drone["obstacles"] if not o.get("moving")]
    print(f"  DroneRoute: through {len(pillars)} pillars in 3D, length {drone['length']:.3f} "
          f"({drone['ratio']:.4f} of the straight distance), smallest clearance {drone['min_clearance']:.3f} "
          f"(asked {drone['clearance']:g}); past the Balloon at least {mover['min_clearance']:.3f} away "
          f"(frame {mover['min_clearance_frame']:.2f}), planned in {drone['plan_seconds'] * 1e3:.0f} ms")
    for entry in report["objects"]:
        print(f"  {entry['object']}: {entry['frames_written']} frames along {entry['path']!r} "
              f"({entry['path_length']:.3f} units), speed deviation {entry['max_speed_deviation']:.1e}")
        for text in entry["info"]:
            if text.startswith("Show Motion:"):
                print(f"    {text}")
    print(f"\nDemo ready in {time.perf_counter() - t0:.0f} s:")
    for p in (ROUTED, DRONE, BAKED, SHEET, SPEED, REPORT, ROUTE_REPORT, DRONE_REPORT):
        print(f"  {os.path.relpath(p)}")
    print("Open the .blend in Blender 4.2 or later and press Play; the Pathglide tab is in the N panel.")
    return 0


if __name__ == "__main__":
    sys.exit(main())
