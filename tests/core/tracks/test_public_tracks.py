"""Public GPS tracks (gpxpy's sample files: real rides and walks, GPX 1.0 and 1.1, with
and without times or elevations, routes, waypoints, empty segments, a byte-order mark)
read by Pathglide and by gpxpy, an independent reader: the same pieces, points, times."""

from __future__ import annotations

import gpxpy
import numpy as np
import pytest
from sample_tracks import sample_track, sample_tracks

from pathglide.core.errors import PathglideError, SpecError
from pathglide.core.tracks.cleaning import clean_track
from pathglide.core.tracks.gpx import read_gpx
from pathglide.core.tracks.reading import read_track

FILES = [p.name for p in sample_tracks()]


def reference_pieces(path):
    """gpxpy's reading as (kind, points): non-empty track segments, routes, the waypoints."""
    with open(path, encoding="utf-8-sig") as fh:
        ref = gpxpy.parse(fh)
    pieces = [("track", seg.points) for trk in ref.tracks for seg in trk.segments if seg.points]
    pieces += [("route", r.points) for r in ref.routes if r.points]
    if ref.waypoints:
        pieces.append(("waypoints", ref.waypoints))
    return pieces


def test_there_are_public_tracks_of_both_dialects():
    versions = {read_gpx(sample_track(n)).version for n in ("gpx1.0_with_all_fields.gpx", "gpx1.1_with_all_fields.gpx")}
    assert len(FILES) >= 25 and versions == {"1.0", "1.1"}


@pytest.mark.parametrize("name", FILES)
def test_every_public_track_reads_as_gpxpy_reads_it(name):
    path = sample_track(name)
    ref = reference_pieces(path)
    if not ref:
        # Metadata only (schema locations, a name): there is nothing to follow.
        with pytest.raises(SpecError, match="no track points, route points or waypoints"):
            read_gpx(path)
        return
    ours = read_gpx(path)
    assert [p.kind for p in ours.pieces] == [kind for kind, _ in ref]
    for piece, (_, points) in zip(ours.pieces, ref):
        assert len(piece) == len(points)
        np.testing.assert_allclose(piece.latitude, [p.latitude for p in points], rtol=0, atol=1e-12)
        np.testing.assert_allclose(piece.longitude, [p.longitude for p in points], rtol=0, atol=1e-12)
        np.testing.assert_allclose(piece.elevation, [np.nan if p.elevation is None else p.elevation for p in points],
                                   rtol=0, atol=1e-9)
        times = [np.nan if p.time is None else p.time.timestamp() for p in points]
        np.testing.assert_allclose(piece.time, times, rtol=0, atol=1e-6)


@pytest.mark.parametrize("name", ["cerknicko-jezero.gpx", "korita-zbevnica.gpx", "Mojstrovka.gpx",
                                  "around-visnjan-with-car.gpx", "cerknicko-without-times.gpx"])
def test_real_rides_clean_into_pieces_that_keep_almost_every_point(name):
    track = read_track(sample_track(name))
    clean = clean_track(track.points, track.times, track.pieces, source=name)
    assert clean.points >= 0.98 * len(track.points)
    # Every piece is in the file's order and no piece spans two of the file's segments.
    for piece in clean.pieces:
        assert np.all(np.diff(piece.index) > 0)
        assert len(set(track.pieces[piece.index])) == 1
        assert piece.times is None or np.all(np.diff(piece.times) > 0)


def test_what_real_files_hold_is_said():
    """The waypoints beside a track are not its path; a receiver without a clock; a track
    saved without times beside timed ones: each said, and the points still used."""
    korita = read_track(sample_track("korita-zbevnica.gpx"))
    assert any("the path is its tracks; its 2 waypoint(s) are not part of it" in m.text for m in korita.messages)
    clean = clean_track(korita.points, korita.times, korita.pieces)
    assert clean.pieces[0].times is None and all(p.times is not None for p in clean.pieces[1:])
    moj = read_track(sample_track("Mojstrovka.gpx"))
    clean = clean_track(moj.points, moj.times, moj.pieces, source="Mojstrovka.gpx")
    assert any("times of Mojstrovka.gpx take only 2 values (a receiver without a clock?)" in m.text for m in clean.messages)
    routes = read_track(sample_track("gpx1.1_with_all_fields.gpx"))
    assert any("the path is its routes; its 1 track point(s) and 2 waypoint(s)" in m.text for m in routes.messages)


@pytest.mark.parametrize("name", FILES)
def test_every_public_file_is_a_track_or_says_why_not(name):
    try:
        track = read_track(sample_track(name))
        clean_track(track.points, track.times, track.pieces, source=name)
    except PathglideError as exc:
        assert name in str(exc)
