"""The Open Job Description template (farm/openjd/pathglide-batch.yaml), checked and run
for real by the ``openjd`` runtime: the whole list in one task, and one task per shot,
where a failed shot fails its task only."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import bpy

import scenes

ROOT = Path(__file__).resolve().parents[3]
TEMPLATE = ROOT / "farm" / "openjd" / "pathglide-batch.yaml"
OPENJD = Path(sys.executable).with_name("openjd")
PATHGLIDE = Path(sys.executable).with_name("pathglide")


def openjd(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([str(OPENJD), *args], capture_output=True, text=True, timeout=600)


def small_show(tmp_path: Path) -> Path:
    """Two good shots and one whose spec names an object that is not there."""
    scenes.bezier_curve("FlightPath")
    scenes.empty("Drone")
    for name in ("a", "b", "c"):
        bpy.ops.wm.save_as_mainfile(filepath=str(tmp_path / f"{name}.blend"), copy=True)
    bpy.ops.wm.read_factory_settings(use_empty=True)
    (tmp_path / "out").mkdir()
    (tmp_path / "bake.toml").write_text('[[bake]]\nobjects = ["Drone"]\npath = "FlightPath"\nframes = [1, 30]\n')
    (tmp_path / "bad.toml").write_text('[[bake]]\nobjects = ["Ghost"]\npath = "FlightPath"\n')
    (tmp_path / "show.toml").write_text(
        '[defaults]\nspec = "bake.toml"\n\n[[shot]]\ninput = "a.blend"\noutput = "out/a.blend"\n\n'
        '[[shot]]\ninput = "b.blend"\noutput = "out/b.blend"\nspec = "bad.toml"\n\n'
        '[[shot]]\ninput = "c.blend"\noutput = "out/c.blend"\n'
    )
    return tmp_path / "show.toml"


def test_the_template_passes_openjd_check():
    result = openjd("check", str(TEMPLATE))
    assert result.returncode == 0, result.stdout + result.stderr
    assert "passes validation checks" in result.stdout


def test_one_task_bakes_every_shot_and_fails_for_the_failed_one(tmp_path):
    show = small_show(tmp_path)
    result = openjd("run", str(TEMPLATE), "-p", f"ShotList={show}", "-p", f"Pathglide={PATHGLIDE}")
    log = result.stdout + result.stderr
    assert result.returncode != 0  # the task failed: one of its shots did
    assert sorted(p.name for p in (tmp_path / "out").iterdir()) == ["a.blend", "c.blend"]
    finished = [json.loads(line.split("\t", 1)[1]) for line in log.splitlines() if "\t{" in line]
    assert {f["name"]: f["status"] for f in finished} == {"a": "baked", "b": "failed", "c": "baked"}


def test_a_task_per_shot_fails_that_shot_only(tmp_path):
    show = small_show(tmp_path)
    params = ["-p", f"ShotList={show}", "-p", f"Pathglide={PATHGLIDE}", "-p", "Shots=0-2", "-p", "SkipDone=false"]
    codes = [openjd("run", str(TEMPLATE), *params, "-tp", f"Shot={i}").returncode for i in range(3)]
    assert [c == 0 for c in codes] == [True, False, True]
    assert sorted(p.name for p in (tmp_path / "out").iterdir()) == ["a.blend", "c.blend"]
    # The range a farm submits with, as the list gives it.
    out = subprocess.run([str(PATHGLIDE), "batch", str(show), "--range"], capture_output=True, text=True, timeout=120)
    assert out.stdout.strip() == "0-2"
