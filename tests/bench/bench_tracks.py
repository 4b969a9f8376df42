"""Benchmark: a measured track of 10^5 points -- read (GPX), cleaned (gaps, glitches),
smoothed piece by piece, and fitted piece by piece.

The track is a 28-hour ride logged every second (10^5 points) with receiver noise, ten
pauses, fifty glitches and four segments, written as GPX 1.1 once; each stage is timed
on its own (best of 3), with gpxpy (an independent GPX reader, if installed) read side
by side for scale.

Run with ``make bench``.  Not a test: nothing is asserted.
"""

from __future__ import annotations

import functools
import math
import sys
import tempfile
from pathlib import Path

import numpy as np
import timer

from pathglide.core.smoothing import SmoothingOptions
from pathglide.core.smoothing.pieces import smooth_track
from pathglide.core.tracks.cleaning import clean_track
from pathglide.core.tracks.reading import read_track, track_rows
from pathglide.core.tracks.track_fit import fit_track

best_of = functools.partial(timer.best_of, repeats=3)
N = 100_000


def write_track(path: Path) -> None:
    rng = np.random.default_rng(5)
    dt = np.ones(N - 1)
    dt[rng.choice(N - 1, 10, replace=False)] += 600.0  # ten 10-minute pauses
    t = np.concatenate([[0.0], np.cumsum(dt)])
    a = 2 * np.pi * np.arange(N) / N
    east, north = 20_000 * np.cos(a) + 300 * np.sin(7 * a), 15_000 * np.sin(a)
    east = east + rng.normal(0, 3, N)
    north = north + rng.normal(0, 3, N)
    glitch = rng.choice(np.arange(10, N - 10), 50, replace=False)
    east[glitch] += 500.0
    lat0, lon0 = 46.0, 14.0
    lat = lat0 + north / 111_320.0
    lon = lon0 + east / (111_320.0 * math.cos(math.radians(lat0)))
    ele = 300 + 20 * np.sin(3 * a)
    seg = np.searchsorted([N // 4, N // 2, 3 * N // 4], np.arange(N), side="right")
    out = ['<?xml version="1.0" encoding="UTF-8"?>\n<gpx version="1.1" creator="bench" '
           'xmlns="http://www.topografix.com/GPX/1/1"><trk><name>Long ride</name>\n']
    for k in range(4):
        out.append("<trkseg>\n")
        for i in np.flatnonzero(seg == k):
            s = int(t[i])
            stamp = f"2026-05-{1 + s // 86400:02d}T{s % 86400 // 3600:02d}:{s % 3600 // 60:02d}:{s % 60:02d}Z"
            out.append(f'<trkpt lat="{lat[i]:.8f}" lon="{lon[i]:.8f}"><ele>{ele[i]:.1f}</ele><time>{stamp}</time></trkpt>\n')
        out.append("</trkseg>\n")
    out.append("</trk></gpx>\n")
    path.write_text("".join(out), encoding="utf-8")


def main() -> int:
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "long-ride.gpx"
        write_track(path)
        size = path.stat().st_size
        t_read, track = best_of(lambda: read_track(path))
        t_clean, clean = best_of(lambda: clean_track(track.points, track.times, track.pieces))
        opts = {
            "average (the lecture's rule)": SmoothingOptions("average"),
            "gaussian over time (2 typical steps)": SmoothingOptions("gaussian", over="time"),
            "gaussian by index (width 2)": SmoothingOptions("gaussian", width=2.0),
        }
        smoothed = {name: best_of(lambda o=o: smooth_track(clean.pieces, o)) for name, o in opts.items()}
        rows = track_rows(path)
        t_fit, fit = best_of(lambda: fit_track(rows[:, 0], rows[:, 1:4], pieces=rows[:, 4]))
        reference = None
        try:
            import gpxpy
        except ImportError:
            pass
        else:
            def gpxpy_read() -> int:
                with open(path, encoding="utf-8") as fh:
                    parsed = gpxpy.parse(fh)
                return sum(len(s.points) for trk in parsed.tracks for s in trk.segments)

            reference = best_of(gpxpy_read)

    print(f"\n## A measured track of 10^5 points ({size / 1e6:.1f} MB of GPX 1.1), best of 3\n")
    print("| stage | time | result |")
    print("|---|---:|---|")
    print(f"| read GPX (Python's XML parser), to metres in the tangent plane | {t_read * 1e3:.0f} ms | "
          f"{len(track.points)} points in {len(set(track.pieces.tolist()))} segments |")
    if reference is not None:
        print(f"| gpxpy `parse` (for scale: reading only, no projection) | {reference[0] * 1e3:.0f} ms | "
              f"{reference[1]} points |")
    print(f"| clean: gaps and glitches | {t_clean * 1e3:.0f} ms | {len(clean.pieces)} pieces, "
          f"{len(clean.glitches)} glitches, {len(clean.gaps)} gaps |")
    for name, (seconds, result) in smoothed.items():
        moved = result.combined()
        print(f"| smooth piece by piece: {name} | {seconds * 1e3:.0f} ms | moved at most {moved.max_moved:.3g} m "
              f"(RMS {moved.rms_moved:.3g}) |")
    print(f"| fit piece by piece (cubic, knots placed by the data) | {t_fit * 1e3:.0f} ms | "
          f"{fit.control_points} control points, residual RMS {fit.rms:.3g} m, max {fit.max_residual:.3g} m |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
