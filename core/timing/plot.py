"""A small picture of a timing: distance s(t) and speed v(t), drawn with numpy.

The panel shows it as an image preview that updates as the timing's parameters
change; no drawing library is needed (Blender does not ship one).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from ..checks import whole_number
from ..errors import InvalidParameterError
from .base import DistanceFunction

#: Largest side of the picture, pixels.
MAX_SIDE = 4096

BACKGROUND = (0.09, 0.09, 0.10, 1.0)
GRID = (0.22, 0.22, 0.24, 1.0)
DISTANCE = (0.92, 0.92, 0.95, 1.0)
SPEED = (1.0, 0.55, 0.12, 1.0)


def _draw_curve(img: NDArray[np.float64], y: NDArray[np.float64], colour: tuple[float, ...], thick: int = 1) -> None:
    """Draw y values (one per sub-column, in [0, 1] up) as a connected line."""
    h, w, _ = img.shape
    per = len(y) // w
    rows = np.clip(np.round((1.0 - y) * (h - 1)), 0, h - 1).astype(int)
    # Column x spans samples x*per .. (x+1)*per, so neighbouring columns connect.
    span = rows[np.minimum(np.arange(w)[:, None] * per + np.arange(per + 1)[None, :], len(rows) - 1)]
    lo, hi = span.min(axis=1) - thick + 1, span.max(axis=1) + thick
    r = np.arange(h)[:, None]
    img[(r >= lo[None, :]) & (r < hi[None, :])] = colour


def plot_pixels(timing: DistanceFunction, width: int = 160, height: int = 80) -> NDArray[np.float64]:
    """RGBA pixels of s(t) (light) and v(t) (orange, scaled to its largest value).

    Parameters
    ----------
    timing : DistanceFunction
    width, height : int
        1 to :data:`MAX_SIDE` pixels.

    Returns
    -------
    ndarray, shape (height, width, 4)
        Row 0 is the top; values in [0, 1].

    Raises
    ------
    InvalidParameterError
        ``timing`` not a :class:`~.base.DistanceFunction`, a side not a whole number
        in range.
    """
    if not isinstance(timing, DistanceFunction):
        raise InvalidParameterError(f"`timing` must be a DistanceFunction, got {type(timing).__name__}.", "timing")
    width = whole_number(width, "width", 1, MAX_SIDE)
    height = whole_number(height, "height", 1, MAX_SIDE)
    img = np.empty((height, width, 4))
    img[:] = BACKGROUND
    for frac in (0.0, 0.25, 0.5, 0.75, 1.0):
        img[int(round((1 - frac) * (height - 1))), :] = GRID
        img[:, int(round(frac * (width - 1)))] = GRID
    t = np.linspace(0.0, 1.0, 4 * width + 1)
    s = np.asarray(timing.value(t), dtype=np.float64)
    v = np.asarray(timing.derivative(t), dtype=np.float64)
    v = np.where(np.isfinite(v), v, 0.0)
    top = float(np.max(np.abs(v))) or 1.0
    # Speeds below zero (a timing that backs up) are drawn below the middle line.
    lowest = min(0.0, float(v.min()) / top)
    _draw_curve(img, (v / top - lowest) / (1 - lowest) * 0.95, SPEED)
    span_lo, span_hi = min(0.0, float(s.min())), max(1.0, float(s.max()))
    _draw_curve(img, (s - span_lo) / (span_hi - span_lo), DISTANCE, thick=2)
    return img


def preview_pixels(timing: DistanceFunction, width: int = 160, height: int = 80) -> NDArray[np.float32]:
    """The same picture flattened for ``ImagePreview.image_pixels_float`` (bottom row first)."""
    return plot_pixels(timing, width, height)[::-1].astype(np.float32).ravel()
