"""Run every benchmark and print its tables (``make bench``)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
BENCHES = ["bench_arclength.py", "bench_timing.py", "bench_smoothing.py", "bench_tracks.py", "bench_orientation.py", "bench_surfaces.py", "bench_bake.py", "bench_batch.py", "bench_keys.py", "bench_preview.py", "bench_avoid.py", "bench_avoid_space.py"]


def main() -> int:
    status = 0
    for name in BENCHES:
        # One process per benchmark: bpy is one per process, and timings stay independent.
        status |= subprocess.run([sys.executable, str(HERE / name), *sys.argv[1:]]).returncode
    return status


if __name__ == "__main__":
    sys.exit(main())
