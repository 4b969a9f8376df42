"""The command line: exit codes, messages, reports, specs; the input is never modified."""

from __future__ import annotations

import hashlib
import json
import os
import subprocess
import sys
from pathlib import Path

import bpy
import numpy as np
import pytest

import pathglide
from pathglide.addon.cli import main

import scenes

PATHGLIDE = Path(sys.executable).with_name("pathglide")


def make_input(tmp_path: Path, name: str = "scene.blend") -> Path:
    scenes.bezier_curve("FlightPath")
    for i in range(3):
        scenes.empty(f"Drone.{i:03d}")
    scenes.camera("Cam")
    scenes.poly_curve("Rail", [(10, -5, 6), (10, 15, 6)])
    bpy.context.scene.frame_end = 40
    path = tmp_path / name
    bpy.ops.wm.save_as_mainfile(filepath=str(path), copy=True)
    bpy.ops.wm.read_factory_settings(use_empty=True)
    return path


def digest(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def run(*args: str, tmp_path: Path) -> subprocess.CompletedProcess:
    env = {**os.environ, "BLENDER_USER_RESOURCES": str(tmp_path / "user")}
    return subprocess.run([str(PATHGLIDE), *args], capture_output=True, text=True, timeout=300, env=env)


def test_bake_from_the_shell(tmp_path):
    src = make_input(tmp_path)
    before = digest(src)
    out, rep = tmp_path / "out" / "baked.blend", tmp_path / "report.json"
    flags = ("--path", "FlightPath", "--object", "Drone*", "--frames", "1", "40", "--timing", "constant")
    res = run("bake", str(src), "-o", str(out), *flags, tmp_path=tmp_path)
    assert res.returncode == 2 and "the output folder" in res.stderr and "does not exist" in res.stderr
    assert not out.parent.exists()  # a typing mistake is not a folder made
    out.parent.mkdir()
    res = run("bake", str(src), "-o", str(out), *flags, "--report", str(rep), tmp_path=tmp_path)
    assert res.returncode == 0, res.stderr
    assert "Baked 3 object(s) (40 frames)" in res.stdout
    assert "Read blend" not in res.stdout + res.stderr and "Saved" not in res.stdout + res.stderr
    assert "Traceback" not in res.stderr
    assert digest(src) == before  # the input is never modified
    report = json.loads(rep.read_text())
    assert report["ok"] and report["output"] == str(out) and report["pathglide"] == pathglide.__version__
    assert [o["object"] for o in report["objects"]] == ["Drone.000", "Drone.001", "Drone.002"]
    for entry in report["objects"]:
        assert entry["frames_written"] == 40 and entry["max_speed_deviation"] < 1e-6
        assert entry["path_length"] > 18
    bpy.ops.wm.open_mainfile(filepath=str(out))
    obj = bpy.data.objects["Drone.001"]
    np.testing.assert_array_equal(scenes.keys(obj, "location", 0)[:, 0], np.arange(1, 41))
    assert sorted(p.name for p in out.parent.iterdir()) == ["baked.blend"]  # no temporary left over


def test_spec_file_bakes_several_objects(tmp_path):
    src = make_input(tmp_path)
    spec = tmp_path / "shot.toml"
    spec.write_text(
        '[defaults]\nframes = [1, 30]\n\n'
        '[[bake]]\nobjects = ["Drone.000"]\npath = "FlightPath"\ntiming = "sine"\n\n'
        '[[bake]]\nobjects = ["Cam"]\npath = "Rail"\npreset = "camera-look-at"\nlook_at = "Drone.000"\n',
        encoding="utf-8",
    )
    out = tmp_path / "shot.blend"
    assert main(["bake", str(src), "-o", str(out), "--spec", str(spec)]) == 0
    bpy.ops.wm.open_mainfile(filepath=str(out))
    cam, drone = bpy.data.objects["Cam"], bpy.data.objects["Drone.000"]
    assert cam.pathglide.look_at_object == drone
    m = scenes.world_matrices(cam, [15])[0]
    d = scenes.world_matrices(drone, [15])[0][:3, 3] - m[:3, 3]
    np.testing.assert_allclose(-m[:3, 2], d / np.linalg.norm(d), atol=1e-5)


def test_a_failed_object_exits_1_and_names_it(tmp_path, capsys):
    src = make_input(tmp_path)
    out, rep = tmp_path / "o.blend", tmp_path / "r.json"
    code = main(["bake", str(src), "-o", str(out), "--path", "FlightPath", "--object", "Drone.000",
                 "--object", "Ghost", "--report", str(rep)])
    err = capsys.readouterr().err
    assert code == 1
    assert "error: Ghost: There is no object called 'Ghost'" in err
    report = json.loads(rep.read_text())
    assert not report["ok"]
    assert [o["status"] for o in report["objects"]] == ["baked", "failed"]
    assert out.exists()  # the object that could be baked was written


def test_nothing_baked_writes_no_output(tmp_path, capsys):
    src = make_input(tmp_path)
    out = tmp_path / "o.blend"
    assert main(["bake", str(src), "-o", str(out), "--path", "Drone.000", "--object", "Cam"]) == 1
    assert "The path 'Drone.000' is an empty object; choose a curve" in capsys.readouterr().err
    assert not out.exists()


@pytest.mark.parametrize(
    "args, message",
    [
        (["bake", "{src}", "--path", "FlightPath", "--object", "Cam"], "one of the arguments -o/--output --in-place is required"),
        (["bake", "{src}", "-o", "{out}", "--in-place", "--path", "FlightPath", "--object", "Cam"], "not allowed with argument"),
        (["bake", "{src}", "-o", "{out}", "--object", "Cam"], "name the curve to follow with --path"),
        (["bake", "{src}", "-o", "{out}", "--path", "FlightPath"], "name the objects to bake with --object"),
        (["bake", "{src}", "-o", "{out}", "--path", "FlightPath", "--object", "Cam", "--timing", "warp"], "Unknown timing 'warp'"),
        (["bake", "{src}", "-o", "{out}", "--path", "FlightPath", "--object", "Cam", "--frames", "9", "2"], "The end frame (2) must be after"),
        (["bake", "{src}", "-o", "{src}", "--path", "FlightPath", "--object", "Cam"], "the output must be a different file"),
        (["bake", "{missing}", "-o", "{out}", "--path", "FlightPath", "--object", "Cam"], "does not exist"),
        (["bake", "{src}", "-o", "{out}", "--spec", "{missing}"], "does not exist"),
        (["bake", "{src}", "-o", "{out}", "--spec", "{src}", "--object", "Cam"], "--spec describes the whole bake; drop --object"),
        (["bake", "{src}", "-o", "{out}", "--path", "FlightPath", "--object", "Cam", "--preset", "nope"], "unknown preset 'nope'"),
        (["bake", "{src}", "-o", "{out}", "--bogus"], "unrecognized arguments: --bogus"),
        (["bake", "{src}", "-o", "{out}", "--path", "FlightPath", "--object", "Cam", "--report", "{src}"], "the report must be a different file from the input"),
        (["bake", "{src}", "-o", "{out}", "--path", "FlightPath", "--object", "Cam", "--report", "{out}"], "the report must be a different file from the output"),
        (["bake", "{src}", "-o", "{dir}", "--path", "FlightPath", "--object", "Cam"], "is a folder; give a file name"),
        (["bake", "{src}", "-o", "{out}", "--path", "FlightPath", "--object", "Cam", "--frames", "1", "99999999"], "outside Blender's frame range"),
        (["frobnicate"], "invalid choice: 'frobnicate'"),
        ([], "usage:"),
    ],
)
def test_bad_usage_exits_2(tmp_path, capsys, args, message):
    src = make_input(tmp_path)
    fill = {"src": str(src), "out": str(tmp_path / "o.blend"), "missing": str(tmp_path / "missing.blend"),
            "dir": str(tmp_path)}
    before = digest(src)
    code = main([a.format(**fill) for a in args])
    err = capsys.readouterr().err
    assert code == 2
    assert message in err
    assert "Traceback" not in err
    assert digest(src) == before and not (tmp_path / "o.blend").exists()


def test_bad_spec_exits_2_with_the_key_named(tmp_path, capsys):
    src = make_input(tmp_path)
    spec = tmp_path / "bad.toml"
    spec.write_text('[[bake]]\nobjects = ["Cam"]\npath = "FlightPath"\nlook_att = "X"\n', encoding="utf-8")
    assert main(["bake", str(src), "-o", str(tmp_path / "o.blend"), "--spec", str(spec)]) == 2
    assert "bad.toml, [[bake]] 1: unknown key 'look_att' (did you mean 'look_at'?)" in capsys.readouterr().err


def test_version_and_presets(tmp_path):
    res = run("--version", tmp_path=tmp_path)
    assert res.returncode == 0 and res.stdout.strip() == f"pathglide {pathglide.__version__}"
    res = run("presets", tmp_path=tmp_path)
    assert res.returncode == 0, res.stderr
    assert "ease-in-out" in res.stdout and "camera-look-at" in res.stdout and "factory" in res.stdout


def test_subprocess_exit_codes(tmp_path):
    src = make_input(tmp_path)
    res = run("bake", str(src), "-o", str(tmp_path / "x.blend"), "--path", "Nope", "--object", "Cam", tmp_path=tmp_path)
    assert res.returncode == 1 and "There is no object called 'Nope'" in res.stderr
    res = run("bake", str(src), tmp_path=tmp_path)
    assert res.returncode == 2 and "required" in res.stderr


def test_path_source_flags_and_spec_points(tmp_path):
    path = scenes.poly_curve("Two", [(0, 0, 0), (4, 0, 0)])
    sp = path.data.splines.new("POLY")
    sp.points.add(1)
    sp.points[0].co, sp.points[1].co = (4, 0, 0, 1), (4, 5, 0, 1)
    me = bpy.data.meshes.new("Track")
    me.from_pydata([(0, 0, 0), (2, 0, 0), (2, 2, 0)], [(0, 1), (1, 2)], [])
    scenes.link(bpy.data.objects.new("Track", me))
    for name in ("A", "B", "C"):
        scenes.empty(name)
    src = tmp_path / "in.blend"
    bpy.ops.wm.save_as_mainfile(filepath=str(src), copy=True)
    out, rep = tmp_path / "out.blend", tmp_path / "r.json"
    assert main(["bake", str(src), "-o", str(out), "--path", "Two", "--object", "A", "--join-splines",
                 "--frames", "1", "10", "--report", str(rep)]) == 0
    assert json.loads(rep.read_text())["objects"][0]["path_length"] == pytest.approx(9.0)
    assert main(["bake", str(src), "-o", str(out), "--path", "Track", "--object", "B", "--family", "catmull-rom",
                 "--frames", "1", "10", "--report", str(rep)]) == 0
    assert json.loads(rep.read_text())["objects"][0]["path_length"] > 4.0  # smoother than the 4-unit polyline
    spec = tmp_path / "points.toml"
    spec.write_text('[[bake]]\nobjects = ["C"]\npath_points = [[0, 0, 0], [1, 1, 0], [2, 0, 0]]\nfamily = "linear"\nframes = [1, 5]\n')
    assert main(["bake", str(src), "-o", str(out), "--spec", str(spec), "--report", str(rep)]) == 0
    assert json.loads(rep.read_text())["objects"][0]["path_length"] == pytest.approx(2 * np.sqrt(2))


def test_in_place_writes_over_the_input_atomically_and_keeps_the_previous_version(tmp_path, capsys):
    src = make_input(tmp_path)
    original = src.read_bytes()
    assert main(["bake", str(src), "--in-place", "--path", "FlightPath", "--object", "Drone.000", "--frames", "1", "20"]) == 0
    backup = src.with_name(src.name + "1")
    assert backup.read_bytes() == original  # the previous version, as Blender names it
    assert src.read_bytes() != original
    assert not [p for p in tmp_path.iterdir() if ".tmp" in p.name]  # no temporary left behind
    bpy.ops.wm.open_mainfile(filepath=str(src), load_ui=False)
    assert bpy.data.objects["Drone.000"].pathglide.record.is_baked
    # A failed bake in place changes nothing at all.
    before = src.read_bytes()
    assert main(["bake", str(src), "--in-place", "--path", "FlightPath", "--object", "Ghost"]) == 1
    assert src.read_bytes() == before and backup.read_bytes() == original


def test_fail_fast_stops_at_the_first_failure_and_writes_nothing(tmp_path, capsys):
    src = make_input(tmp_path)
    spec = tmp_path / "shot.toml"
    spec.write_text(
        '[defaults]\npath = "FlightPath"\nframes = [1, 20]\n'
        '[[bake]]\nobjects = ["Drone.000"]\n[[bake]]\nobjects = ["Ghost"]\n[[bake]]\nobjects = ["Drone.001"]\n'
    )
    out, rep = tmp_path / "o.blend", tmp_path / "r.json"
    assert main(["bake", str(src), "-o", str(out), "--spec", str(spec), "--fail-fast", "--report", str(rep)]) == 1
    assert not out.exists()
    report = json.loads(rep.read_text())
    assert [o["status"] for o in report["objects"]] == ["failed", "failed", "failed"]
    assert "There is no object called 'Ghost'" in report["objects"][1]["error"]
    assert "--fail-fast" in report["objects"][0]["error"]
    # Without it the batch carries on past the failure, reports it and exits 1.
    assert main(["bake", str(src), "-o", str(out), "--spec", str(spec), "--report", str(rep)]) == 1
    report = json.loads(rep.read_text())
    assert [o["status"] for o in report["objects"]] == ["baked", "failed", "baked"] and out.exists()


def test_relative_paths_are_where_the_caller_is(tmp_path, monkeypatch):
    """Blender resolves relative paths against the folder it started in; a script that
    changed folder must still get its output there, and no temporary file anywhere."""
    src = make_input(tmp_path)
    here = tmp_path / "here"
    here.mkdir()
    monkeypatch.chdir(here)
    assert main(["bake", str(src), "-o", "out.blend", "--path", "FlightPath", "--object", "Cam",
                 "--frames", "1", "5", "--report", "r.json"]) == 0
    assert sorted(p.name for p in here.iterdir()) == ["out.blend", "r.json"]
    assert not [p for p in Path(__file__).resolve().parents[3].iterdir() if p.name.endswith(".tmp.blend")]


def test_cli_takes_signed_values_and_no_abbreviated_flags(tmp_path):
    from pathglide.addon.cli import main

    scenes.bezier_curve("Path")
    scenes.camera("Cam")
    src = tmp_path / "in.blend"
    bpy.ops.wm.save_as_mainfile(filepath=str(src), copy=True)
    out = tmp_path / "out.blend"
    common = ["bake", str(src), "-o", str(out), "--path", "Path", "--object", "Cam", "--frames", "1", "10"]
    assert main(common + ["--orientation", "look-at", "--look-at", "-1,2,-3", "--up", "-Y", "--forward-axis", "-Z"]) == 0
    # The old flags must not be taken for abbreviations of the new ones.
    assert main(common + ["--forward", "-Z"]) == 2


def test_a_shot_file_fits_to_a_track(tmp_path):
    """fit_positions in a shot file (a CSV next to it): a new curve, and the object follows the recorded timing."""
    src = make_input(tmp_path)
    t = np.linspace(0.0, 2.0, 25)
    rows = np.column_stack([t, 3 * t, np.sin(t), 0.5 * t])
    (tmp_path / "track.csv").write_text("t,x,y,z\n" + "".join(",".join(f"{v:.9g}" for v in r) + "\n" for r in rows))
    spec = tmp_path / "shot.toml"
    spec.write_text('[[bake]]\nobjects = ["Drone.000"]\nfit_positions = "track.csv"\nstart = 1\n')
    out, rep = tmp_path / "o.blend", tmp_path / "r.json"
    assert main(["bake", str(src), "-o", str(out), "--spec", str(spec), "--report", str(rep)]) == 0
    (entry,) = json.loads(rep.read_text())["objects"]
    assert entry["status"] == "baked" and entry["frame_end"] == 49  # 2 s at 24 frames per second
    bpy.ops.wm.open_mainfile(filepath=str(out))
    assert "Drone.000FitPath" in bpy.data.objects
    drone = bpy.data.objects["Drone.000"]
    bpy.context.scene.frame_set(49)
    np.testing.assert_allclose(drone.matrix_world.translation, rows[-1, 1:], atol=0.05)


def test_presets_by_name_or_label_in_every_front_end(tmp_path, capsys):
    from pathglide.addon.settings.presets import user_preset_dir
    from pathglide.core.requests.presets import save_preset

    src = make_input(tmp_path)
    # A preset the panel would save (the same folder for every front end).
    save_preset(user_preset_dir("motion", create=True), "Slow Orbit", {"timing": "constant", "orientation": "rmf"})
    assert main(["presets"]) == 0
    listing = capsys.readouterr().out
    assert "Motion presets" in listing and "Timing presets" in listing and "backs-up" in listing
    assert "slow-orbit" in listing and "user" in listing
    rep = tmp_path / "r.json"
    for wanted in ("Slow Orbit", "slow-orbit", "slow orbit"):
        assert main(["bake", str(src), "-o", str(tmp_path / "o.blend"), "--path", "FlightPath", "--object", "Cam",
                     "--preset", wanted, "--report", str(rep)]) == 0
        assert json.loads(rep.read_text())["objects"][0]["orientation"] == "rmf"
    bpy.ops.wm.open_mainfile(filepath=str(src))
    report = pathglide.bake("Cam", "FlightPath", preset="Camera: Chase (Look Ahead)", frames=(1, 20))
    assert report.objects[0].orientation == "look-ahead:points=4"
    with pytest.raises(pathglide.core.errors.SpecError, match=r"unknown preset 'camera-chace' \(did you mean 'camera-chase'\?\)"):
        pathglide.bake("Cam", "FlightPath", preset="camera-chace")
