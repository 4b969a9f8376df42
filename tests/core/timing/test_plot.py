"""The panel's picture of s(t) and v(t), drawn by the core into RGBA pixels."""

from __future__ import annotations

import numpy as np
import pytest

from pathglide.core.timing import make_timing, timing_from_text
from pathglide.core.timing.plot import BACKGROUND, DISTANCE, SPEED, plot_pixels, preview_pixels


def painted(img: np.ndarray, colour: tuple[float, ...]) -> np.ndarray:
    return np.all(img == np.asarray(colour), axis=-1)


def test_constant_speed_is_a_diagonal_and_a_flat_line():
    img = plot_pixels(make_timing("constant"), 160, 80)
    assert img.shape == (80, 160, 4)
    dist = painted(img, DISTANCE)
    # Each column's distance pixels straddle the diagonal from bottom left to top right.
    for x in (0, 40, 80, 120, 159):
        rows = np.flatnonzero(dist[:, x])
        want = (1 - x / 159) * 79
        assert rows.min() - 2 <= want <= rows.max() + 2
    # v is constant and largest: drawn at 95 % of the height, across the whole width.
    speed_rows = {int(np.flatnonzero(col)[0]) for col in painted(img, SPEED).T if col.any()}
    assert speed_rows <= {int(round(0.05 * 79)) - 1, int(round(0.05 * 79)), int(round(0.05 * 79)) + 1}


@pytest.mark.parametrize("name", ["sine", "parabolic:t1=0.3,t2=0.6", "bounce-out", "back-in-out"])
def test_every_column_is_one_connected_run_per_curve(name):
    # A line, not dots: in every column the painted rows of s(t) form one run
    # (possibly hidden behind nothing else), so a steep stretch stays visible.
    img = plot_pixels(timing_from_text(name), 120, 60)
    dist = painted(img, DISTANCE)
    for x in range(120):
        rows = np.flatnonzero(dist[:, x])
        assert rows.size and np.all(np.diff(rows) == 1)
    assert painted(img, BACKGROUND).any()


def test_preview_pixels_are_the_picture_bottom_row_first():
    timing = make_timing("quad-in-out")
    img = plot_pixels(timing, 32, 16)
    flat = preview_pixels(timing, 32, 16)
    assert flat.dtype == np.float32 and flat.shape == (32 * 16 * 4,)
    np.testing.assert_array_equal(flat.reshape(16, 32, 4)[0], img[-1].astype(np.float32))
