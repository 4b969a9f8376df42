"""Realistic measured tracks for tests: a ride round a lake with pauses, segments and a
glitch, as arrays and as GPX text (written here, so tests need no downloads)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass
class Ride:
    """The true path (metres east/north), what the receiver logged, and where it went wrong."""

    truth: np.ndarray          # (n, 3) where the rider really was at each logged time
    logged: np.ndarray         # (n, 3) with receiver noise and the glitch
    times: np.ndarray          # (n,) seconds
    segments: np.ndarray       # (n,) the receiver's track segment of each point
    glitch: int                # the index of the glitch point
    pauses: list[int]          # indices where a pause (no points) ends, inside a segment


def ride(seed: int = 7, step: float = 8.0, speed: float = 1.4) -> Ride:
    """About 300 points round a 700 m-radius lake: steps of ``step`` s at ``speed`` m/s,
    two pauses of 10 and 15 minutes inside segments, seven segments, noise σ = 3 m and
    one glitch point 700 m off (reached at about 90 m/s)."""
    rng = np.random.default_rng(seed)
    n = 300
    dt = np.full(n - 1, step) + rng.uniform(-1.0, 1.0, n - 1)
    pauses = [90, 200]
    dt[pauses[0] - 1] += 600.0
    dt[pauses[1] - 1] += 900.0
    times = np.concatenate([[0.0], np.cumsum(dt)])
    moving = np.concatenate([[0.0], np.cumsum(np.where(np.isin(np.arange(1, n), pauses), step, dt))])
    angle = speed * moving / 700.0
    truth = np.column_stack([700 * np.cos(angle), 700 * np.sin(angle), 2 * np.sin(3 * angle)])
    logged = truth + rng.normal(0.0, 3.0, truth.shape)
    glitch = 150
    logged[glitch] += np.array([600.0, -350.0, 0.0])
    segments = np.searchsorted(np.array([40, 80, 130, 170, 230, 260]), np.arange(n), side="right")
    return Ride(truth, logged, times, segments, glitch, pauses)


def to_gpx(r: Ride, lat0: float = 54.35, lon0: float = 18.64, version: str = "1.1") -> str:
    """The ride as GPX (small-angle conversion of metres to degrees around the origin)."""
    m_per_deg_lat = 111_320.0
    m_per_deg_lon = 111_320.0 * math.cos(math.radians(lat0))
    ns = "http://www.topografix.com/GPX/1/1" if version == "1.1" else "http://www.topografix.com/GPX/1/0"
    out = [f'<?xml version="1.0" encoding="UTF-8"?>\n<gpx version="{version}" creator="tests" xmlns="{ns}">\n<trk><name>Lake</name>\n']
    for k in np.unique(r.segments):
        out.append("<trkseg>\n")
        for i in np.flatnonzero(r.segments == k):
            lat = lat0 + r.logged[i, 1] / m_per_deg_lat
            lon = lon0 + r.logged[i, 0] / m_per_deg_lon
            seconds = r.times[i]
            stamp = f"2026-05-01T{10 + int(seconds // 3600):02d}:{int(seconds % 3600 // 60):02d}:{seconds % 60:06.3f}Z"
            out.append(f'<trkpt lat="{lat:.8f}" lon="{lon:.8f}"><ele>{100 + r.logged[i, 2]:.2f}</ele>'
                       f"<time>{stamp}</time></trkpt>\n")
        out.append("</trkseg>\n")
    out.append("</trk>\n</gpx>\n")
    return "".join(out)
