"""Every example in README.md and docs/ runs, as written, against a scene that has what
the examples name (FlightPath, Drone.001, Cam, Rail, GPS, ride.gpx, ...).

Fenced blocks marked ``python``, ``sh`` and ``toml`` are run; ``json`` is parsed; blocks
meant to be read only are marked ``py``, ``text`` or nothing (CONTRIBUTING.md says so).
``blender -b -c pathglide ...`` runs as ``pathglide ...``: the same ``main``, without a
Blender binary here; ``make ...`` lines are the README's own commands, which CI runs.
"""

from __future__ import annotations

import json
import math
import re
import shlex
import tomllib
from pathlib import Path

import bpy
import numpy as np
import pytest
from tracks import ride, to_gpx

import pathglide
from pathglide.addon.cli import main

import reference as ref
import scenes

ROOT = Path(__file__).resolve().parents[3]
PAGES = [ROOT / "README.md", ROOT / "CONTRIBUTING.md", *sorted((ROOT / "docs").glob("*.md"))]
RUN = ("python", "sh", "toml", "json")


def examples() -> list[tuple[str, str, str]]:
    """(id, language, code) of every fenced block of a language that is run."""
    out = []
    for page in PAGES:
        text = page.read_text(encoding="utf-8")
        for lang, body in re.findall(r"^```(\w*)\n(.*?)^```", text, flags=re.S | re.M):
            if lang in RUN:
                line = text[: text.find(body)].count("\n") + 1
                out.append((f"{page.relative_to(ROOT)}:{line}", lang, body))
    return out


def build_scene(folder: Path) -> None:
    """Every object the examples name, saved as the files they open."""
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scenes.bezier_curve("FlightPath")
    for name in ("Drone", "Drone.000", "Drone.001", "Drone.002", "Plane", "Probe", "Horizon", "Bike"):
        scenes.empty(name)
    bpy.data.objects["Horizon"].location = (0, 0, 30)
    for name in ("Cam", "ChaseCam"):
        scenes.camera(name)
    scenes.poly_curve("Rail", [(10, -5, 6), (10, 15, 6)])
    scenes.poly_curve("CameraRail", [(-10, -5, 4), (-10, 15, 4)])
    scenes.auto_bezier_curve("Track", [(0, 0, 0), (10, 0, 0), (10, 10, 1), (0, 10, 1)])
    t = np.linspace(0, 2 * math.pi, 120)
    noise = np.random.default_rng(3).normal(0, 0.05, (120, 3))
    scenes.mesh_chain("GPS", np.column_stack([10 * np.cos(t), 10 * np.sin(t), 0 * t]) + noise)
    hand = scenes.camera("HandHeldCam")
    scenes.keyframe_location(hand, range(1, 61), [tuple(p) for p in np.column_stack([t[:60], 0 * t[:60], 2 + noise[:60, 2]])])
    _terrain("Terrain")
    scenes.empty("Car").location = (-4.0, -3.0, 0.0)
    _follow_path_rig("Glider", bpy.data.objects["FlightPath"])
    # docs/python-api.md's keyed values: an arm and a crane camera.
    _keyed_arm()
    _keyed_camera("Crane")
    _rig()  # docs/bones.md's and docs/python-api.md's rig, its bones and the arc
    # README.md's and docs/surfaces.md's ends of a path over the terrain.
    for name, where in (("Start", (-4.0, -4.0, 0.0)), ("Goal", (4.0, 3.0, 0.0)),
                        ("CarStart", (-4.0, 3.5, 0.0)), ("CarGoal", (4.0, -2.5, 0.0))):
        scenes.empty(name).location = where
    bpy.context.scene.frame_start, bpy.context.scene.frame_end = 1, 240
    for name in ("shot.blend", "track.blend", "terrain.blend", "scene.blend", "rig.blend"):
        bpy.ops.wm.save_as_mainfile(filepath=str(folder / name), copy=True)
    _keyed_files(folder)
    bpy.ops.wm.read_factory_settings(use_empty=True)
    bpy.ops.wm.save_as_mainfile(filepath=str(folder / "empty.blend"), copy=True)
    (folder / "drone.csv").write_text("t,x,y,z\n" + "".join(
        f"{i / 4:g},{x:.6g},{y:.6g},{z:.6g}\n" for i, (x, y, z) in enumerate(np.column_stack(
            [3 * np.cos(t[::2]), 3 * np.sin(t[::2]), 0.1 * t[::2]]) + noise[::2])))
    (folder / "ride.gpx").write_text(to_gpx(ride()), encoding="utf-8")
    # docs/farm.md's show: two shots of shot.blend, baked by bake.toml.
    (folder / "shots").mkdir()
    (folder / "baked").mkdir()
    for name in ("sh010", "sh020"):
        (folder / "shots" / f"{name}.blend").write_bytes((folder / "shot.blend").read_bytes())
    (folder / "bake.toml").write_text('[[bake]]\nobjects = ["Drone*"]\npath = "FlightPath"\nframes = [1, 40]\n')
    (folder / "sh020.toml").write_text('[[bake]]\nobjects = ["Drone"]\npath = "FlightPath"\nframes = [1, 40]\n')
    (folder / "show.toml").write_text('[defaults]\nspec = "bake.toml"\n\n[[shot]]\ninput = "shots/sh010.blend"\n'
                                      'output = "baked/sh010.blend"\n\n[[shot]]\ninput = "shots/sh020.blend"\n'
                                      'output = "baked/sh020.blend"\nspec = "sh020.toml"\n')
    (folder / "shot.toml").write_text(
        '[defaults]\npath = "FlightPath"\nframes = [1, 240]\n\n[[bake]]\nobjects = ["Drone*"]\ntiming = "sine"\n'
    )
    bpy.ops.wm.open_mainfile(filepath=str(folder / "shot.blend"))


def _follow_path_rig(name: str, path: bpy.types.Object) -> None:
    """docs/paths.md's Follow Path rig: an empty on ``path``, its evaluation time keyed 0 to 240."""
    con = scenes.empty(name).constraints.new("FOLLOW_PATH")
    con.target, con.use_curve_follow = path, True
    path.data.path_duration = 240
    for frame, value in ((1, 0.0), (240, 240.0)):
        path.data.eval_time = value
        path.data.keyframe_insert("eval_time", frame=frame)


def _keyed_files(folder: Path) -> None:
    """docs/cli.md's keyed scenes: an arm whose forearm is keyed in Euler angles
    (arm.blend) and a camera keyed in location and focal length (cam.blend)."""
    bpy.ops.wm.read_factory_settings(use_empty=True)
    _keyed_arm()
    bpy.ops.wm.save_as_mainfile(filepath=str(folder / "arm.blend"), copy=True)
    bpy.ops.wm.read_factory_settings(use_empty=True)
    _keyed_camera("Cam")
    bpy.ops.wm.save_as_mainfile(filepath=str(folder / "cam.blend"), copy=True)


def _keyed_arm() -> None:
    """An armature "Arm" whose bone "Forearm" is keyed in Euler angles, and a keyed custom
    property "joint" on the object, at frames 1, 10, 20, 40, 60."""
    arm = bpy.data.objects.new("Arm", bpy.data.armatures.new("Arm"))
    scenes.link(arm)
    bpy.context.view_layer.objects.active = arm
    bpy.ops.object.mode_set(mode="EDIT")
    bone = arm.data.edit_bones.new("Forearm")
    bone.head, bone.tail = (0, 0, 0), (0, 0, 1)
    bpy.ops.object.mode_set(mode="OBJECT")
    pose = arm.pose.bones["Forearm"]
    pose.rotation_mode = "XYZ"
    for frame, angles in ((1, (0, 0, 0)), (10, (0.3, 0.0, 0.1)), (20, (0.6, 0.1, 0)), (40, (0.2, 0.5, 0.3)),
                          (60, (0.9, 0.2, -0.4))):
        pose.rotation_euler = angles
        pose.keyframe_insert("rotation_euler", frame=frame)
        arm["joint"] = angles[0] * 2.0
        arm.keyframe_insert('["joint"]', frame=frame)


def _rig() -> None:
    """An armature "Rig" (moved and turned) with Root -> Hand and Root -> Prop, and a curve "Arc"."""
    rig = scenes.link(bpy.data.objects.new("Rig", bpy.data.armatures.new("Rig")))
    rig.location, rig.rotation_euler = (1.0, -2.0, 0.5), (0.0, 0.0, 0.6)
    bpy.context.view_layer.objects.active = rig
    bpy.ops.object.mode_set(mode="EDIT")
    root = rig.data.edit_bones.new("Root")
    root.head, root.tail = (0, 0, 0), (0, 0, 1)
    for name, x in (("Hand", 0.5), ("Prop", -0.5)):
        bone = rig.data.edit_bones.new(name)
        bone.head, bone.tail, bone.parent = (x, 0, 1), (x, 0.6, 1.2), root
    bpy.ops.object.mode_set(mode="OBJECT")
    scenes.auto_bezier_curve("Arc", [(0, 0, 1), (2, 2, 2), (4, 0, 1)])


def _keyed_camera(name: str) -> None:
    """A camera keyed in location and focal length at frames 1, 40, 80, 120."""
    cam = scenes.camera(name)
    for frame, where, lens in ((1, (0, -10, 2), 35), (40, (4, -6, 3), 50), (80, (6, 0, 2), 28), (120, (2, 6, 4), 40)):
        cam.location, cam.data.lens = where, lens
        cam.keyframe_insert("location", frame=frame)
        cam.data.keyframe_insert("lens", frame=frame)


def _terrain(name: str) -> None:
    """docs/cli.md's surface: a 20 x 20 grid with a hill."""
    me = bpy.data.meshes.new(name)
    n = 21
    x, y = np.meshgrid(np.linspace(-5, 5, n), np.linspace(-5, 5, n))
    co = np.column_stack([x.ravel(), y.ravel(), 2 * np.exp(-(x.ravel() ** 2 + y.ravel() ** 2) / 4)])
    quads = [(j * n + i, j * n + i + 1, (j + 1) * n + i + 1, (j + 1) * n + i) for j in range(n - 1) for i in range(n - 1)]
    me.from_pydata(co.tolist(), [], quads)
    scenes.link(bpy.data.objects.new(name, me))


def run_shell(code: str) -> None:
    for line in code.replace("\\\n", " ").splitlines():
        line = line.split("  #")[0].strip()
        if not line or line.startswith("#") or line.startswith("make "):
            continue
        words = shlex.split(line)
        if words[:4] == ["blender", "-b", "-c", "pathglide"]:
            words = ["pathglide", *words[4:]]
        assert words[0] == "pathglide", f"not a Pathglide command: {line}"
        assert main(words[1:]) == 0, line


def python_names() -> dict[str, object]:
    """What the Python examples take as given: arrays their comments describe."""
    p, left, right = ref.S_CURVE_POINTS, ref.S_CURVE_LEFT, ref.S_CURVE_RIGHT
    t = np.linspace(0, 6, 200)
    half = math.sqrt(0.5)
    return {
        "bpy": bpy, "np": np, "pathglide": pathglide,
        "points": p, "handles_left": left, "handles_right": right,
        "track": np.column_stack([t, np.sin(t), 0 * t]) + np.random.default_rng(1).normal(0, 0.05, (200, 3)),
        "q0": np.array([1.0, 0, 0, 0]), "q1": np.array([half, 0, 0, half]), "u": np.linspace(0, 1, 11),
        "keys": np.array([[1.0, 0, 0, 0], [half, 0, 0, half], [0, 0, 0, 1.0]]), "times": np.array([1.0, 10, 20]),
        "at": np.linspace(1, 20, 40),
    }


@pytest.mark.parametrize("where, lang, code", examples(), ids=[e[0] for e in examples()])
def test_the_example_runs(where, lang, code, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    build_scene(tmp_path)
    if lang == "sh":
        run_shell(code)
    elif lang == "python":
        exec(compile(code, where, "exec"), python_names())  # noqa: S102 - the documentation's own code
    elif lang == "toml":
        data = tomllib.loads(code)
        if "bake" in data:  # a shot file: bake it
            spec = tmp_path / "example.toml"
            spec.write_text(code)
            assert main(["bake", "shot.blend", "-o", "out.blend", "--spec", str(spec)]) == 0
    else:
        json.loads(code)


def test_there_are_examples_to_run():
    kinds = {lang for _, lang, _ in examples()}
    assert {"python", "sh", "toml"} <= kinds and len(examples()) >= 10
