"""GPX in: both dialects, pieces kept apart, local metres, and files stated badly named."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pathglide.core.errors import SpecError
from pathglide.core.tracks.geodesy import A, F, ecef, local_metres
from pathglide.core.tracks.gpx import parse_gpx, parse_time
from pathglide.core.tracks.reading import read_track, track_rows

GPX11 = """<?xml version="1.0" encoding="UTF-8"?>
<gpx version="1.1" creator="test" xmlns="http://www.topografix.com/GPX/1/1">
  <wpt lat="54.35" lon="18.64"><name>start</name></wpt>
  <trk><name>Ride</name>
    <trkseg>
      <trkpt lat="54.3500" lon="18.6400"><ele>10</ele><time>2026-05-01T10:00:00Z</time></trkpt>
      <trkpt lat="54.3501" lon="18.6402"><ele>11</ele><time>2026-05-01T10:00:08Z</time></trkpt>
      <trkpt lat="54.3502" lon="18.6404"><time>2026-05-01T10:00:16.5Z</time></trkpt>
    </trkseg>
    <trkseg></trkseg>
    <trkseg>
      <trkpt lat="54.3600" lon="18.6500"><ele>12</ele><time>2026-05-01T10:15:00+00:00</time></trkpt>
      <trkpt lat="54.3601" lon="18.6502"><ele>12</ele><time>2026-05-01T10:15:08Z</time></trkpt>
    </trkseg>
  </trk>
  <rte><name>Plan</name><rtept lat="54.0" lon="18.0"/><rtept lat="54.1" lon="18.1"/></rte>
</gpx>
"""

GPX10 = """<?xml version="1.0"?>
<gpx version="1.0" creator="old" xmlns="http://www.topografix.com/GPX/1/0">
  <trk><trkseg>
    <trkpt lat="-33.8568" lon="151.2153"><ele>5.5</ele><time>2004-07-12T09:02:03Z</time></trkpt>
    <trkpt lat="-33.8570" lon="151.2155"><ele>5.0</ele><time>2004-07-12T09:02:13Z</time></trkpt>
  </trkseg></trk>
</gpx>
"""


def test_pieces_of_both_dialects():
    gpx = parse_gpx(GPX11, "ride.gpx")
    kinds = [(p.kind, p.name, len(p)) for p in gpx.pieces]
    # Tracks first (the empty segment dropped), then routes, then waypoints.
    assert kinds == [("track", "Ride, segment 1", 3), ("track", "Ride, segment 3", 2), ("route", "Plan", 2),
                     ("waypoints", "waypoints", 1)]
    first = gpx.pieces[0]
    assert np.isnan(first.elevation[2]) and first.time[2] - first.time[0] == pytest.approx(16.5)
    assert gpx.version == "1.1"
    # A bad point is named by its line, found by reading again only then.
    with pytest.raises(SpecError, match=r"ride.gpx, line 8: <time> 'noon' is not an ISO 8601 time"):
        parse_gpx(GPX11.replace("2026-05-01T10:00:16.5Z", "noon"), "ride.gpx")
    old = parse_gpx(GPX10, "old.gpx")
    assert len(old.pieces) == 1 and old.pieces[0].latitude[0] == pytest.approx(-33.8568) and old.version == "1.0"


def test_times_in_iso_8601():
    assert parse_time("2026-05-01T10:00:00Z", "x") == parse_time("2026-05-01T12:00:00+02:00", "x")
    assert parse_time("2026-05-01T10:00:00", "x") == parse_time("2026-05-01T10:00:00Z", "x")  # UTC by default
    with pytest.raises(SpecError, match=r"x: <time> 'noon' is not an ISO 8601 time"):
        parse_time("noon", "x")


@pytest.mark.parametrize("text, match", [
    ("<gpx><trk>", r"not valid XML at line 1, column \d+"),
    ("hello", r"not valid XML at line 1, column 1"),
    ("", r"bad\.gpx: the file is empty"),
    ("\n  \n", r"bad\.gpx: the file is empty"),
    ('<?xml version="1.0"?>\n<kml></kml>', r"not a GPX file \(its root element is <kml>"),
    ("<gpx><trk><trkseg></trkseg></trk></gpx>", "no track points, route points or waypoints"),
    ('<gpx>\n<wpt lat="91" lon="0"/></gpx>', r"line 2: lat=91 is out of range \(-90 to 90 degrees\)"),
    ('<gpx>\n<wpt lat="north" lon="0"/></gpx>', r"line 2: lat='north' is not a number"),
    ('<gpx>\n<wpt lon="0"/></gpx>', r"line 2: the point has no lat="),
    ('<gpx>\n<wpt lat="1" lon="2"><time>soon</time></wpt></gpx>', r"line 2: <time> 'soon' is not an ISO 8601 time"),
    ('<gpx>\n<wpt lat="1" lon="2"><ele>high</ele></wpt></gpx>', r"line 2: <ele> 'high' is not a number"),
])
def test_files_stated_badly_are_named(text, match):
    with pytest.raises(SpecError, match=match):
        parse_gpx(text, "bad.gpx")


def test_ecef_against_the_ellipsoid_s_own_values():
    b = A * (1 - F)
    np.testing.assert_allclose(ecef(0, 0), [A, 0, 0], atol=1e-6)
    np.testing.assert_allclose(ecef(90, 0), [0, 0, b], atol=1e-6)
    np.testing.assert_allclose(ecef(0, 90, 100), [0, A + 100, 0], atol=1e-6)


def test_local_metres_east_north_up():
    from scipy.integrate import quad

    # One arc-minute of latitude from 45°: the meridian arc, the integral of its radius of
    # curvature M(φ) (the tangent plane shortens 1.9 km by 4e-8, below the tolerance).
    e2 = F * (2 - F)
    phi = math.radians(45.0)
    arc, _ = quad(lambda f: A * (1 - e2) / (1 - e2 * math.sin(f) ** 2) ** 1.5, phi, phi + math.radians(1 / 60))
    n = A / math.sqrt(1 - e2 * math.sin(phi) ** 2)
    pts = local_metres([45.0, 45.0 + 1 / 60, 45.0], [7.0, 7.0, 7.0 + 1 / 60], [100.0, 130.0, np.nan])
    assert pts[0].tolist() == [0.0, 0.0, 0.0]
    assert pts[1, 1] == pytest.approx(arc, rel=1e-7) and abs(pts[1, 0]) < 1e-6
    # Along the parallel: its radius N cos φ times the angle (the chord differs by 1e-8).
    assert pts[2, 0] == pytest.approx(n * math.cos(phi) * math.pi / 10800, rel=1e-7)
    assert pts[1, 2] == pytest.approx(30.0) and pts[2, 2] == 0.0  # elevation above the origin; none: the origin's


def test_a_track_file_read_in_metres_with_its_pieces(tmp_path):
    f = tmp_path / "ride.gpx"
    f.write_text(GPX11)
    track = read_track(f)
    # The path is the track (two segments); the route and the waypoint are not part of it.
    assert track.name == "ride" and len(track.points) == 5 and list(track.pieces) == [0, 0, 0, 1, 1]
    assert track.times is not None and track.times[0] == 0.0 and track.times[3] == pytest.approx(900.0)
    assert "tangent-plane projection" in track.messages[0].text
    assert any("the path is its tracks; its 1 route(s) and 1 waypoint(s) are not part of it" in m.text
               for m in track.messages)
    rows = track_rows(f)
    assert rows.shape == (5, 5) and rows[2, 0] == pytest.approx(16.5) and list(rows[:, 4]) == [0, 0, 0, 1, 1]
    # A missing time stays NaN in the rows (a fit interpolates it and says so).
    f.write_text(GPX11.replace("<time>2026-05-01T10:00:08Z</time>", ""))
    assert np.isnan(track_rows(f)[1, 0])
    (tmp_path / "path.kml").write_text("<kml/>")
    with pytest.raises(SpecError, match=r"path.kml: a track is a .gpx or a .csv file, not .kml"):
        read_track(tmp_path / "path.kml")
