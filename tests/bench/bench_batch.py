"""Benchmark: a show of 24 shots (10 objects x 500 frames each) baked by ``pathglide
batch`` with ``--jobs 1`` and ``--jobs 2``, side by side in one run.

Prints the wall times, what one shot costs inside its process (starting Python and
Blender, opening the file, baking, saving) against the bake itself measured in this
process, and what that predicts for 1 000 shots on a farm of N such machines.

Run with ``make bench``.  Not a test: nothing is asserted.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import bpy

SHOTS, OBJECTS, FRAMES = 24, 10, 500
SPEC = f'[[bake]]\nobjects = ["Drone*"]\npath = "FlightPath"\nframes = [1, {FRAMES}]\ntiming = "sine"\norientation = "rmf"\n'


def make_show(folder: Path) -> Path:
    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "support"))
    import scenes

    bpy.ops.wm.read_factory_settings(use_empty=True)
    scenes.bezier_curve("FlightPath")
    for i in range(OBJECTS):
        scenes.empty(f"Drone.{i:02d}")
    (folder / "shots").mkdir()
    (folder / "baked").mkdir()
    for k in range(SHOTS):
        bpy.ops.wm.save_as_mainfile(filepath=str(folder / "shots" / f"sh{k:03d}.blend"), copy=True)
    (folder / "bake.toml").write_text(SPEC)
    text = '[defaults]\nspec = "bake.toml"\n' + "".join(
        f'\n[[shot]]\ninput = "shots/sh{k:03d}.blend"\noutput = "baked/sh{k:03d}.blend"\n' for k in range(SHOTS))
    (folder / "show.toml").write_text(text)
    return folder / "show.toml"


def batch(show: Path, jobs: int) -> tuple[float, dict]:
    for p in (show.parent / "baked").iterdir():
        p.unlink()
    report = show.parent / f"report-{jobs}.json"
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-m", "pathglide.addon.cli", "batch", str(show), "--jobs", str(jobs), "-q",
                    "--report", str(report)], check=True)
    return time.perf_counter() - t0, json.loads(report.read_text())


def in_process(show: Path) -> tuple[float, float, float]:
    """Opening one shot, baking it, saving it: best of 3, in this (warm) process."""
    import pathglide

    src = show.parent / "shots" / "sh000.blend"
    best = [float("inf")] * 3
    for _ in range(3):
        t0 = time.perf_counter()
        bpy.ops.wm.open_mainfile(filepath=str(src), load_ui=False)
        t1 = time.perf_counter()
        pathglide.bake([f"Drone.{i:02d}" for i in range(OBJECTS)], "FlightPath", frames=(1, FRAMES), timing="sine",
                       orientation="rmf")
        t2 = time.perf_counter()
        bpy.ops.wm.save_as_mainfile(filepath=str(show.parent / "warm.blend"), copy=True)
        t3 = time.perf_counter()
        best = [min(b, t) for b, t in zip(best, (t1 - t0, t2 - t1, t3 - t2))]
    return best[0], best[1], best[2]


def main() -> int:
    with tempfile.TemporaryDirectory() as tmp:
        show = make_show(Path(tmp))
        runs = {jobs: batch(show, jobs) for jobs in (1, 2)}
        load, bake, save = in_process(show)
    per_shot = {jobs: sum(s["seconds"] for s in r["shots"]) / len(r["shots"]) for jobs, (_, r) in runs.items()}
    work = bake + load + save
    print(f"\n## A show of {SHOTS} shots, {OBJECTS} objects x {FRAMES} frames each (`pathglide batch`), "
          f"{os.cpu_count()} cores\n")
    print("| | wall time | per shot (its process, start to exit) | shots per minute |")
    print("|---|---:|---:|---:|")
    for jobs, (wall, _) in runs.items():
        print(f"| `--jobs {jobs}` | {wall:.1f} s | {per_shot[jobs]:.2f} s | {60 * SHOTS / wall:.0f} |")
    print(f"\nOne shot in a warm process: open {load * 1e3:.0f} ms + bake {bake * 1e3:.0f} ms + save "
          f"{save * 1e3:.0f} ms = {work:.2f} s; so a shot's process spends about "
          f"{max(0.0, per_shot[1] - work):.2f} s starting Python and Blender and registering "
          f"({max(0.0, per_shot[1] - work) / per_shot[1]:.0%} of it).")
    rate = SHOTS / runs[2][0]
    print(f"\n1 000 such shots: {1000 / rate / 60:.0f} min on one machine like this (`--jobs 2`); on a farm of "
          f"N such machines, one task per shot, about {1000 / rate / 60:.0f}/N min "
          f"({1000 / rate / 60 / 10:.1f} min on 10, {1000 / rate / 60 / 100:.2f} min on 100), plus the farm's own "
          "scheduling.")
    return 0


if __name__ == "__main__":
    sys.exit(main())
