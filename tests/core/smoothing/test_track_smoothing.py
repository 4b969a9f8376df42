"""Smoothing a track piece by piece (core.smoothing.pieces): a gap is never smoothed over,
short pieces are kept and said so, one width serves the whole track."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from tracks import ride

from pathglide.core.errors import InvalidParameterError, PathError
from pathglide.core.paths.bezier import BezierPath
from pathglide.core.paths.joining import bridged
from pathglide.core.smoothing import SmoothingOptions
from pathglide.core.smoothing.pieces import smooth_track
from pathglide.core.tracks.cleaning import TrackPiece, clean_track


def piece(points, times=None, start=0) -> TrackPiece:
    p = np.asarray(points, dtype=float)
    return TrackPiece(p, None if times is None else np.asarray(times, dtype=float), np.arange(start, start + len(p)))


def wiggle(n: int, x0: float = 0.0, seed: int = 0) -> np.ndarray:
    rng = np.random.default_rng(seed)
    t = np.linspace(0, 1, n)
    return np.column_stack([x0 + 10 * t, np.sin(5 * t), np.zeros(n)]) + rng.normal(0, 0.05, (n, 3))


def test_a_piece_is_smoothed_as_if_the_others_were_not_there():
    """The 1/4-1/2-1/4 rule by hand on each piece: the ends stay, inner points average
    their neighbours -- and the last point of one piece never sees the first of the next."""
    a, b = wiggle(12), wiggle(9, x0=50, seed=1)
    track = smooth_track([piece(a), piece(b, start=12)], SmoothingOptions("average"))
    for p, raw in zip(track.pieces, (a, b)):
        expected = raw.copy()
        expected[1:-1] = 0.25 * raw[:-2] + 0.5 * raw[1:-1] + 0.25 * raw[2:]
        np.testing.assert_allclose(p.smoothed.points, expected, rtol=0, atol=1e-12)
    combined = track.combined()
    assert combined.points.shape == (21, 3) and combined.curve is None
    np.testing.assert_array_equal(combined.original, np.concatenate([a, b]))


@settings(max_examples=40, deadline=None)
@given(st.integers(5, 30), st.integers(5, 30), st.floats(-1e3, 1e3), st.sampled_from(["average", "cubic", "tent", "bspline"]))
def test_changing_one_piece_never_moves_another(n1, n2, shift, method):
    a, b = wiggle(n1), wiggle(n2, x0=40, seed=2)
    moved = b + np.array([shift, 0.0, 0.0])
    opts = SmoothingOptions.from_text(method)
    one = smooth_track([piece(a), piece(b, start=n1)], opts).pieces[0].smoothed.points
    two = smooth_track([piece(a), piece(moved, start=n1)], opts).pieces[0].smoothed.points
    np.testing.assert_array_equal(one, two)


def test_short_pieces_are_kept_and_single_points_left_out_with_a_message():
    long, short, single = wiggle(20), wiggle(3, x0=30), wiggle(1, x0=60)
    track = smooth_track([piece(long), piece(short, start=20), piece(single, start=23)], SmoothingOptions("cubic"), "ride.gpx")
    assert len(track.pieces) == 2
    kept = track.pieces[1]
    assert kept.kept is not None and "at least 5 points" in kept.kept
    np.testing.assert_array_equal(kept.smoothed.points, short)
    texts = [m.text for m in track.messages]
    assert any("Piece 1 of ride.gpx (points 20-22, 3 points) was kept as recorded" in t for t in texts)
    assert any("1 piece(s) of ride.gpx have a single point (point 23); they were left out" in t for t in texts)


def test_options_that_fail_on_the_longest_piece_are_an_error_naming_it():
    with pytest.raises(InvalidParameterError, match=r"Piece 1 of ride.gpx \(points 4-15, the longest\): `width` 30"):
        smooth_track([piece(wiggle(4)), piece(wiggle(12), start=4)], SmoothingOptions("box", width=30), "ride.gpx")
    with pytest.raises(PathError, match="no piece of two points or more"):
        smooth_track([piece(wiggle(1))], SmoothingOptions())


def test_one_width_over_time_for_the_whole_track():
    """Two pieces sampled every 1 s and every 3 s: the default width is two typical steps
    of the whole track (the median step, 1 s, as the first piece is longer), said once."""
    a, b = wiggle(30), wiggle(10, x0=40)
    ta, tb = np.arange(30.0), 100.0 + 3.0 * np.arange(10)
    track = smooth_track([piece(a, ta), piece(b, tb, start=30)], SmoothingOptions("gaussian", over="time"))
    widths = {p.smoothed.options.width for p in track.pieces}
    assert widths == {2.0}
    assert sum("Width 2 seconds" in m.text for m in track.messages) == 1


def test_the_same_note_from_every_piece_is_said_once():
    pieces = [piece(wiggle(40, x0=50 * k, seed=k), start=40 * k) for k in range(5)]
    track = smooth_track(pieces, SmoothingOptions("bspline"))
    notes = [m.text for m in track.messages if "control points" in m.text]
    assert notes == ["Every piece: B-spline approximation with 4 control points (set `points` to choose)."]


def test_the_ride_smoothed_in_pieces_is_nearer_the_truth_than_the_receiver():
    r = ride()
    clean = clean_track(r.logged, r.times, r.segments)
    track = smooth_track(clean.pieces, SmoothingOptions("gaussian", over="time"))
    index = np.concatenate([p.piece.index for p in track.pieces])
    smoothed = np.concatenate([p.smoothed.points for p in track.pieces])
    error_before = np.linalg.norm(r.logged[index] - r.truth[index], axis=1)
    error_after = np.linalg.norm(smoothed - r.truth[index], axis=1)
    assert np.sqrt(np.mean(error_after**2)) < 0.7 * np.sqrt(np.mean(error_before**2))


def test_bridged_joins_pieces_with_straight_segments():
    a = BezierPath.from_polyline([[0, 0, 0], [1, 1, 0], [2, 0, 0]])
    b = BezierPath.from_polyline([[5, 0, 0], [6, 2, 0]])
    c = BezierPath.from_polyline([[6, 2, 0], [7, 2, 1]])  # starts where b ends: no bridge
    joined = bridged([a, b, c])
    assert joined.n_segments == 2 + 1 + 1 + 1
    np.testing.assert_allclose(joined.evaluate(np.arange(6.0)),
                               [[0, 0, 0], [1, 1, 0], [2, 0, 0], [5, 0, 0], [6, 2, 0], [7, 2, 1]])
    # The bridge is the straight line between the two ends.
    mid = joined.evaluate(np.linspace(2, 3, 7))
    np.testing.assert_allclose(mid, np.linspace([2, 0, 0], [5, 0, 0], 7), atol=1e-12)
