"""The command line as a good citizen: quiet and verbose, a report on stdout, Ctrl-C,
`pathglide clear`, a warning before a huge output, and outputs that are .blend files."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import bpy
import pytest

import pathglide
from pathglide.addon.cli import main
from pathglide.addon.cli.files import estimated_size, say_if_large
from pathglide.addon.cli.output import Output

import scenes

PATHGLIDE = Path(sys.executable).with_name("pathglide")


def scene_file(tmp_path: Path, objects: int = 2) -> Path:
    scenes.bezier_curve("Path")
    for i in range(objects):
        scenes.empty(f"Drone.{i:03d}")
    path = tmp_path / "in.blend"
    bpy.ops.wm.save_as_mainfile(filepath=str(path), copy=True)
    return path


def run(*args: str, tmp_path: Path, **kw) -> subprocess.CompletedProcess:
    env = {**os.environ, "BLENDER_USER_RESOURCES": str(tmp_path / "user")}
    return subprocess.run([str(PATHGLIDE), *args], capture_output=True, text=True, timeout=300, env=env, **kw)


def test_quiet_default_and_verbose(tmp_path):
    src = scene_file(tmp_path)
    flags = ("--path", "Path", "--object", "Drone*", "--frames", "1", "5")  # 5 frames: a fast turn is warned
    default = run("bake", str(src), "-o", str(tmp_path / "a.blend"), *flags, tmp_path=tmp_path)
    assert default.returncode == 0 and "Baked 2 object(s)" in default.stdout
    assert "warning: Drone.000: The object turns faster" in default.stderr
    assert "Read blend" not in default.stdout + default.stderr  # Blender's own lines only with -v
    quiet = run("bake", str(src), "-o", str(tmp_path / "b.blend"), *flags, "-q", tmp_path=tmp_path)
    assert quiet.returncode == 0 and quiet.stdout == "" and quiet.stderr == ""
    loud = run("bake", str(src), "-o", str(tmp_path / "c.blend"), *flags, "--verbose", tmp_path=tmp_path)
    assert loud.returncode == 0 and "Read blend" in loud.stderr and "Read blend" not in loud.stdout
    failed = run("bake", str(src), "-o", str(tmp_path / "d.blend"), "--path", "Nope", "--object", "Drone*", "-q",
                 tmp_path=tmp_path)
    assert failed.returncode == 1 and "error: Drone.000: There is no object called 'Nope'" in failed.stderr


def test_the_report_on_stdout_is_json_alone(tmp_path):
    src = scene_file(tmp_path)
    res = run("bake", str(src), "-o", str(tmp_path / "o.blend"), "--path", "Path", "--object", "Drone*",
              "--report", "-", tmp_path=tmp_path)
    assert res.returncode == 0, res.stderr
    report = json.loads(res.stdout)  # nothing else on stdout
    assert report["ok"] and len(report["objects"]) == 2 and "Baked 2 object(s)" in res.stderr


def test_outputs_are_blend_files_in_folders_that_exist(tmp_path, capsys):
    src = scene_file(tmp_path)
    assert main(["bake", str(src), "-o", str(tmp_path / "o.txt"), "--path", "Path", "--object", "Drone.000"]) == 2
    assert "the output must be a .blend file, got" in capsys.readouterr().err
    assert main(["bake", str(src), "-o", str(tmp_path / "no" / "o.blend"), "--path", "Path", "--object", "Drone.000"]) == 2
    assert "does not exist (make it first)" in capsys.readouterr().err and not (tmp_path / "no").exists()
    assert main(["bake", str(src), "-o", str(tmp_path / "o.blend"), "--path", "Path", "--object", "Drone.000",
                 "--report", str(tmp_path / "nodir" / "r.json")]) == 2
    assert "the report folder" in capsys.readouterr().err


def test_clear_from_the_shell(tmp_path, capsys):
    src = scene_file(tmp_path, objects=3)
    baked, cleared = tmp_path / "baked.blend", tmp_path / "cleared.blend"
    assert main(["bake", str(src), "-o", str(baked), "--path", "Path", "--object", "Drone*", "--frames", "1", "20"]) == 0
    rep = tmp_path / "r.json"
    assert main(["clear", str(baked), "-o", str(cleared), "--object", "Drone.00[01]", "--report", str(rep)]) == 0
    assert json.loads(rep.read_text())["cleared"] == ["Drone.000", "Drone.001"]
    bpy.ops.wm.open_mainfile(filepath=str(cleared))
    assert [o.name for o in bpy.data.objects if o.pathglide.record.is_baked] == ["Drone.002"]
    assert bpy.data.objects["Drone.000"].animation_data is None
    capsys.readouterr()
    assert main(["clear", str(cleared), "-o", str(tmp_path / "again.blend"), "-q"]) == 0  # every baked object
    bpy.ops.wm.open_mainfile(filepath=str(tmp_path / "again.blend"))
    assert not any(o.pathglide.record.is_baked for o in bpy.data.objects)
    assert main(["clear", str(src), "-o", str(tmp_path / "none.blend")]) == 0
    assert "nothing was written" in capsys.readouterr().err and not (tmp_path / "none.blend").exists()


def test_a_huge_output_is_announced_with_its_size(tmp_path, capsys):
    src = scene_file(tmp_path, objects=10)
    before = src.stat().st_size
    out = tmp_path / "o.blend"
    rep = tmp_path / "r.json"
    assert main(["bake", str(src), "-o", str(out), "--path", "Path", "--object", "Drone*", "--frames", "1", "2000",
                 "--report", str(rep)]) == 0
    keys = sum(o["keys_written"] for o in json.loads(rep.read_text())["objects"]) * 7
    grown = out.stat().st_size - before
    assert estimated_size(keys) == pytest.approx(grown, rel=0.25)  # the estimate, against a real save
    say_if_large(3 * 10**7, out, Output())  # large compressed (5.0 compresses by default) or not
    assert "o.blend will be about" in capsys.readouterr().err
    say_if_large(10**3, out, Output())
    assert capsys.readouterr().err == ""


def test_ctrl_c_ends_with_one_line_and_writes_nothing(tmp_path):
    src = scene_file(tmp_path, objects=20)
    out = tmp_path / "o.blend"
    env = {**os.environ, "BLENDER_USER_RESOURCES": str(tmp_path / "user")}
    # A shell's background job ignores SIGINT; a real terminal's Ctrl-C is the default handler.
    proc = subprocess.Popen(
        [str(PATHGLIDE), "bake", str(src), "-o", str(out), "--path", "Path", "--object", "Drone*",
         "--frames", "1", "20000"],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env,
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )
    # Interrupt while the output is being saved: the worst moment for a half-written file.
    deadline = time.monotonic() + 120
    while not list(tmp_path.glob(".o.*")) and proc.poll() is None and time.monotonic() < deadline:
        time.sleep(0.02)
    assert proc.poll() is None, "the bake ended before it could be interrupted"
    proc.send_signal(signal.SIGINT)
    stdout, stderr = proc.communicate(timeout=120)
    assert proc.returncode == 130, (proc.returncode, stderr)
    assert stderr.strip().splitlines()[-1] == "pathglide: interrupted; no file was left half-written"
    assert "Traceback" not in stderr and not out.exists()
    assert not list(tmp_path.glob(".o.*")), "a temporary file was left"
    assert pathglide  # the package imports in this process too


def test_a_terminal_sees_one_updating_progress_line(tmp_path):
    import pty

    src = scene_file(tmp_path, objects=3)
    env = {**os.environ, "BLENDER_USER_RESOURCES": str(tmp_path / "user")}
    leader, follower = pty.openpty()  # stderr is a terminal, stdout a pipe
    proc = subprocess.Popen(
        [str(PATHGLIDE), "bake", str(src), "-o", str(tmp_path / "o.blend"), "--path", "Path", "--object", "Drone*",
         "--frames", "1", "50"], stdout=subprocess.PIPE, stderr=follower, env=env,
    )
    os.close(follower)
    chunks = []
    while True:
        try:
            data = os.read(leader, 4096)
        except OSError:  # the terminal closed with the process
            break
        if not data:
            break
        chunks.append(data)
    proc.wait(timeout=120)
    os.close(leader)
    terminal = b"".join(chunks).decode()
    assert proc.returncode == 0
    assert "\rpathglide: writing 3/3 object(s)" in terminal and "\r\x1b[K" in terminal  # updated, then cleared
    assert b"writing" not in proc.stdout.read()  # nothing extra where output is not a terminal
