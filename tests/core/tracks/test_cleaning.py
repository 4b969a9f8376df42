"""Gaps and glitches of a real-looking ride, found by robust rules and named."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from tracks import ride

from pathglide.core.errors import InvalidParameterError, PathError
from pathglide.core.tracks.cleaning import CleaningOptions, clean_track, find_glitches, find_offsets


def test_the_ride_s_segments_pauses_and_glitch():
    r = ride()
    clean = clean_track(r.logged, r.times, r.segments, source="lake.gpx")
    assert clean.glitches == (r.glitch,)
    starts = [i for i, _ in clean.gaps]
    segment_starts = [int(np.flatnonzero(r.segments == k)[0]) for k in range(1, 7)]
    assert sorted(starts) == sorted(segment_starts + r.pauses)
    assert len(clean.pieces) == 9 and clean.points == 299  # the glitch left out
    assert all(np.all(np.diff(p.times) > 0) for p in clean.pieces)
    texts = [m.text for m in clean.messages]
    assert any("1 glitch(es) in lake.gpx at point(s) 150" in t and "left out" in t for t in texts)
    assert any("2 gap(s)" in t and "s without a point" in t for t in texts)
    kept = clean_track(r.logged, r.times, r.segments, CleaningOptions(keep_glitches=True))
    assert kept.points == 300 and kept.glitches == (r.glitch,)


def test_without_times_a_jump_splits_and_a_spike_is_a_glitch():
    x = np.linspace(0, 100, 101)
    p = np.column_stack([x, 0 * x, 0 * x])
    p[60:] += [5000.0, 0, 0]  # the receiver lost its fix and came back far away
    p[30] += [0, 80.0, 0]
    clean = clean_track(p)
    assert [i for i, _ in clean.gaps] == [60] and clean.glitches == (30,)


def test_times_that_go_backwards_are_named_and_repeats_merged():
    p = np.column_stack([np.arange(5.0), np.zeros(5), np.zeros(5)])
    with pytest.raises(PathError, match=r"go backwards at point 3 \(2 s after 3 s\)"):
        clean_track(p, [0.0, 1.0, 3.0, 2.0, 4.0])
    clean = clean_track(p, [0.0, 1.0, 1.0, 2.0, 3.0])
    assert clean.points == 4
    # Points 1 and 2 (x = 1 and 2) share a time: one point, halfway.
    np.testing.assert_array_equal(clean.pieces[0].points[:, 0], [0.0, 1.5, 3.0, 4.0])
    assert "share a time with the point before; each such group is one point where they are on average (up to 0.5" \
        in clean.messages[0].text
    with pytest.raises(PathError, match=r"The time of point 2 of the track is inf"):
        clean_track(p, [0.0, 1.0, np.inf, 2.0, 3.0])
    missing = clean_track(p, [0.0, np.nan, 2.0, 3.0, 4.0])
    assert missing.pieces[0].times[1] == 1.0 and "had no time" in missing.messages[0].text


@pytest.mark.parametrize("kwargs, match", [
    (dict(gap_time=0.5), "must be more than 1"), (dict(glitch_speed=-1), "0 \\(off\\) or a positive multiple"),
])
def test_thresholds_are_checked(kwargs, match):
    with pytest.raises(InvalidParameterError, match=match):
        CleaningOptions(**kwargs)


@given(st.integers(10, 200), st.floats(0.1, 50), st.integers(0, 2**31))
def test_an_even_clean_line_has_no_gaps_and_no_glitches(n, step, seed):
    rng = np.random.default_rng(seed)
    t = np.cumsum(rng.uniform(0.8, 1.2, n)) * step
    p = np.column_stack([t, 0.3 * t, np.zeros(n)]) + rng.normal(0, 0.01 * step, (n, 3))
    clean = clean_track(p, t)
    assert clean.gaps == () and clean.glitches == () and clean.points == n
    assert len(find_glitches(p, t, 8.0)) == 0


def test_a_point_off_the_line_of_its_neighbours_is_a_glitch_but_a_hairpin_is_not():
    """A 60 m spike on a walk of 11 m steps every 8 s is 7.5 m/s, within the speed rule's
    reach (8 x 1.4 m/s): the offset from the running median finds it.  The tip of a
    hairpin turn, as far from that median as the path allows, is left alone."""
    rng = np.random.default_rng(3)
    n = 120
    x = 11.0 * np.arange(n)
    p = np.column_stack([x, np.zeros(n), np.zeros(n)]) + rng.normal(0, 1.5, (n, 3))
    p[40] += [0.0, 60.0, 0.0]
    t = 8.0 * np.arange(n)
    assert len(find_glitches(p, t, 8.0)) == 0
    assert 40 in find_offsets(p, 6.0)
    clean = clean_track(p, t)
    assert clean.glitches == (40,) and clean.points == n - 1
    # Out 6 steps and back along a parallel line 8 m away: a hairpin, no glitch.
    out = np.column_stack([11.0 * np.arange(7), np.zeros(7), np.zeros(7)])
    back = np.column_stack([11.0 * np.arange(6, -1, -1), np.full(7, 8.0), np.zeros(7)])
    hairpin = np.concatenate([out, back]) + rng.normal(0, 0.5, (14, 3))
    assert len(find_offsets(hairpin, 6.0)) == 0 and clean_track(hairpin).glitches == ()


@given(st.integers(20, 300), st.floats(0.5, 20.0), st.floats(0.0, 0.3), st.integers(0, 2**31))
def test_no_point_of_a_smooth_noisy_loop_or_a_square_is_a_glitch(n, radius_steps, noise, seed):
    rng = np.random.default_rng(seed)
    a = np.linspace(0, 2 * np.pi, n, endpoint=False)
    step = 2 * np.pi / n
    loop = np.column_stack([np.cos(a), np.sin(a), np.zeros(n)]) * radius_steps + rng.normal(0, noise * step * radius_steps,
                                                                                               (n, 3))
    assert len(find_offsets(loop, 6.0)) == 0
    side = np.linspace(0, 1, 8)[:-1]
    square = np.concatenate([np.column_stack([side, 0 * side, 0 * side]), np.column_stack([1 + 0 * side, side, 0 * side]),
                             np.column_stack([1 - side, 1 + 0 * side, 0 * side]), np.column_stack([0 * side, 1 - side, 0 * side])])
    assert len(find_offsets(square, 6.0)) == 0
