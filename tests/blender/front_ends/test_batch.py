"""``pathglide batch``: a shot list baked in processes of their own; a garbage file, a
missing file, a missing object and a hang each cost their shot only, the rest are
exactly what ``pathglide bake`` makes; a rerun with --skip-done does only what is left;
a batch stopped half way leaves no partial output and resumes."""

from __future__ import annotations

import json
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import bpy
import numpy as np
import pytest

from pathglide.addon.cli import main
from pathglide.core.requests.shot_list import read_shot_list

import scenes

GOOD = ("sh010", "sh020", "sh030")


def fcurves_of(path: Path) -> dict[tuple[str, str, int], np.ndarray]:
    """Every F-Curve's keys in a saved file: (object, data path, index) -> (n, 2)."""
    bpy.ops.wm.open_mainfile(filepath=str(path), load_ui=False)
    out = {}
    for obj in bpy.data.objects:
        for fc in scenes.all_fcurves(obj):
            co = np.empty(2 * len(fc.keyframe_points), np.float32)
            fc.keyframe_points.foreach_get("co", co)
            out[(obj.name, fc.data_path, fc.array_index)] = co.reshape(-1, 2)
    return out


@pytest.fixture
def show(tmp_path: Path) -> Path:
    """A show: three good shots, a garbage file, a missing file, a spec naming an object
    that is not there, and a shot whose spec reads from a pipe nobody writes (a stalled
    network share: it hangs)."""
    (tmp_path / "shots").mkdir()
    (tmp_path / "baked").mkdir()
    scenes.bezier_curve("FlightPath")
    for i in range(3):
        scenes.empty(f"Drone.{i}")
    for name in GOOD + ("sh040", "sh050"):
        bpy.ops.wm.save_as_mainfile(filepath=str(tmp_path / "shots" / f"{name}.blend"), copy=True)
    bpy.ops.wm.read_factory_settings(use_empty=True)
    (tmp_path / "shots" / "garbage.blend").write_bytes(b"this is no blend file " * 50)
    (tmp_path / "bake.toml").write_text('[defaults]\npath = "FlightPath"\nframes = [1, 60]\n\n'
                                        '[[bake]]\nobjects = ["Drone*"]\ntiming = "sine"\n')
    (tmp_path / "nope.toml").write_text('[[bake]]\nobjects = ["Nope"]\npath = "FlightPath"\n')
    os.mkfifo(tmp_path / "stalled.csv")
    (tmp_path / "hang.toml").write_text('[[bake]]\nobjects = ["Drone*"]\npath = "FlightPath"\nframes = [1, 60]\n'
                                        'timing_keys = "stalled.csv"\n')
    entries = [(f"shots/{n}.blend", f"baked/{n}.blend", None) for n in GOOD]
    entries += [("shots/garbage.blend", "baked/garbage.blend", None), ("shots/missing.blend", "baked/missing.blend", None),
                ("shots/sh040.blend", "baked/sh040.blend", "nope.toml"), ("shots/sh050.blend", "baked/sh050.blend", "hang.toml")]
    text = '[defaults]\nspec = "bake.toml"\n'
    for src, dst, spec in entries:
        text += f'\n[[shot]]\ninput = "{src}"\noutput = "{dst}"\n' + (f'spec = "{spec}"\n' if spec else "")
    (tmp_path / "show.toml").write_text(text)
    return tmp_path


def run_batch(show: Path, *flags: str) -> tuple[int, dict]:
    report = show / "report.json"
    code = main(["batch", str(show / "show.toml"), "--report", str(report), *flags])
    return code, json.loads(report.read_text())


def test_every_failure_costs_its_shot_only_and_the_rest_are_exact(show, capsys):
    code, report = run_batch(show, "--jobs", "2", "--timeout", "6")
    assert code == 1 and not report["ok"]
    status = {s["name"]: s["status"] for s in report["shots"]}
    assert status == {"sh010": "baked", "sh020": "baked", "sh030": "baked", "garbage": "failed", "missing": "failed",
                      "sh040": "failed", "sh050": "timed-out"}
    messages = {s["name"]: s["message"] for s in report["shots"]}
    assert "File format is not supported" in messages["garbage"]
    assert "does not exist" in messages["missing"]
    assert "There is no object called 'Nope'" in messages["sh040"]
    assert "did not finish in 6 s" in messages["sh050"]
    assert report["counts"] == {"baked": 3, "skipped": 0, "failed": 3, "crashed": 0, "timed-out": 1, "not-run": 0}
    # One JSON line per finished shot on standard output (not a terminal here), errors on stderr.
    lines = [json.loads(line) for line in capsys.readouterr().out.splitlines() if line.startswith("{")]
    assert sorted(line["name"] for line in lines) == sorted(status)
    # Nothing but the baked outputs, no temporary file left; the inputs unchanged.
    assert sorted(p.name for p in (show / "baked").iterdir()) == [f"{n}.blend" for n in GOOD]
    # Each is what `pathglide bake` makes of it, key for key.
    reference = show / "reference.blend"
    assert main(["bake", str(show / "shots" / "sh020.blend"), "-o", str(reference), "--spec", str(show / "bake.toml"),
                 "-q"]) == 0
    want, got = fcurves_of(reference), fcurves_of(show / "baked" / "sh020.blend")
    assert want.keys() == got.keys() and len(want) >= 3 * 7
    for key in want:
        np.testing.assert_array_equal(got[key], want[key])


def test_skip_done_reruns_only_what_is_left(show):
    run_batch(show, "--jobs", "2", "--timeout", "4")
    made = {n: (show / "baked" / f"{n}.blend").stat().st_mtime_ns for n in GOOD}
    time.sleep(0.05)
    code, report = run_batch(show, "--jobs", "2", "--timeout", "4", "--skip-done")
    status = {s["name"]: s["status"] for s in report["shots"]}
    assert all(status[n] == "skipped" for n in GOOD) and status["garbage"] == "failed" and code == 1
    assert {n: (show / "baked" / f"{n}.blend").stat().st_mtime_ns for n in GOOD} == made
    # A changed spec makes its shots stale again.
    spec = show / "bake.toml"
    spec.write_text(spec.read_text().replace('"sine"', '"cubic"'))
    os.utime(spec, None)
    _, report = run_batch(show, "--shot", "1", "--skip-done")
    assert [(s["name"], s["status"]) for s in report["shots"]] == [("sh020", "baked")]


@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGINT], ids=["SIGTERM", "Ctrl-C"])
def test_a_batch_stopped_half_way_leaves_no_partial_output_and_resumes(show, sig):
    """Stopped (as a farm cancels a task: SIGTERM; or Ctrl-C) while its second shot hangs: the first
    stays baked, the hung one leaves nothing behind, the third never started; a rerun
    with --skip-done does only what is left."""
    shots = [("sh010", "bake.toml"), ("sh050", "hang.toml"), ("sh020", "bake.toml")]
    listed = show / "half.toml"
    listed.write_text("".join(f'[[shot]]\ninput = "shots/{n}.blend"\noutput = "baked/{n}.blend"\nspec = "{spec}"\n\n'
                              for n, spec in shots))
    proc = subprocess.Popen([sys.executable, "-m", "pathglide.addon.cli", "batch", str(listed), "--jobs", "1",
                             "--report", str(show / "half.json")], stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    first = json.loads(proc.stdout.readline())  # the first shot is done: the second now hangs
    assert first["name"] == "sh010" and first["status"] == "baked"
    time.sleep(1.0)
    proc.send_signal(sig)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130 and b"resumed with --skip-done" in err
    report = json.loads((show / "half.json").read_text())
    assert [s["status"] for s in report["shots"]] == ["baked", "not-run", "not-run"]
    assert sorted(p.name for p in (show / "baked").iterdir()) == ["sh010.blend"]  # no partial output, no temporary
    listed.write_text(listed.read_text().replace("hang.toml", "bake.toml"))  # the stall is over
    assert main(["batch", str(listed), "--skip-done", "--report", str(show / "half.json")]) == 0
    report = json.loads((show / "half.json").read_text())
    assert [s["status"] for s in report["shots"]] == ["skipped", "baked", "baked"]


def test_a_stop_that_comes_while_a_shot_is_starting_stops_it_too(show, monkeypatch):
    """The window between starting a shot's process and listing it as running: a stop
    (SIGTERM) arriving there must still reach the process, or the batch waits on it for
    ever (a hung shot here)."""
    from pathglide.addon.cli import batch

    listed = read_shot_list(show / "show.toml")
    hung = next(s for s in listed.shots if s.name == "sh050")
    runner = batch._Runner(jobs=1, timeout=None, verbose=False)
    started = []
    real_popen = subprocess.Popen

    def popen_then_stop(*args, **kwargs):
        proc = real_popen(*args, **kwargs)
        started.append(proc)
        runner.stop_all()  # the stop arrives now: the process is not listed as running yet
        return proc

    monkeypatch.setattr(batch.subprocess, "Popen", popen_then_stop)
    t0 = time.monotonic()
    result = runner.run(hung, batch.ShotResult(hung))
    assert time.monotonic() - t0 < batch.GRACE_SECONDS + 30
    assert result.status == "not-run" and started and started[0].poll() is not None
    assert not (show / "baked" / "sh050.blend").exists()


@pytest.mark.parametrize("change, flags, match", [
    (lambda t: "[[shot]\n" + t, (), r"show.toml: not TOML"),
    (lambda t: t.replace('output = "baked/sh020.blend"\n', "", 1), (), r"no `output`"),
    (lambda t: t.replace('output = "baked/sh020.blend"', 'output = "baked/sh010.blend"', 1), (), r"both write"),
    (lambda t: t.replace('output = "baked/sh020.blend"', 'output = "nowhere/sh020.blend"', 1), (),
     r"output of shot 1 \(line \d+\) folder '.*nowhere' does not exist"),
    (lambda t: t, ("--jobs", "0"), r"--jobs must be 1 or more, got 0"),
    (lambda t: t, ("--shot", "9"), r"--shot 9: the list has 7 shot\(s\), numbered 0 to 6"),
    (lambda t: t, ("--timeout", "0"), r"--timeout must be a positive number of seconds"),
])
def test_a_bad_list_or_flag_is_said_before_any_shot_starts(show, capsys, change, flags, match):
    listed = show / "show.toml"
    listed.write_text(change(listed.read_text()))
    assert main(["batch", str(listed), *flags]) == 2
    assert re.search(match, capsys.readouterr().err)
    assert list((show / "baked").iterdir()) == []


def test_an_output_folder_that_cannot_be_written_is_said_first(show, capsys):
    if os.geteuid() == 0:
        # root writes everywhere; a folder of a read-only file system is the same case
        (show / "baked").rmdir()
        (show / "baked").write_text("a file where the folder should be")
    else:
        os.chmod(show / "baked", 0o500)
    try:
        assert main(["batch", str(show / "show.toml")]) == 2
        assert "output of shot 0" in capsys.readouterr().err
    finally:
        if (show / "baked").is_dir():
            os.chmod(show / "baked", 0o700)


def test_range_prints_the_shots_for_a_farm(show, capsys):
    assert main(["batch", str(show / "show.toml"), "--range"]) == 0
    assert capsys.readouterr().out.strip() == "0-6"
