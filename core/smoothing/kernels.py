"""Convolution of a path with a box, tent or Gaussian filter, computed exactly.

The lecture smooths by ``f⋆g(x) = ∫ f(x + u) g(u) du`` with a filter ``g`` of unit
integral.  The data ``f`` is the polyline through the samples (linear interpolation
in the index), so the integral is a weighted sum of samples with weights
``w_k = ∫ g(u) Λ(u - k) du``, where ``Λ`` is the hat function of linear
interpolation.  Writing ``Λ`` as a second difference of ramps gives the weights in
closed form from one function per filter,

    F(c) = ∫ (u - c)₊ g(u) du,      w_k = F(k - 1) - 2 F(k) + F(k + 1),

so no quadrature error enters.  Widths are in sample steps:

- ``box``: full width ``W`` (the filter is ``1/W`` on ``[-W/2, W/2]``);
- ``tent``: radius ``r`` (``(1 - |u|/r) / r`` on ``[-r, r]``); ``r = 1`` gives the
  weights ``⅙ ⅔ ⅙`` and ``r = ¾`` the lecture's ``⅛ ¾ ⅛``;
- ``gaussian``: standard deviation ``σ``, cut at ``4σ`` and renormalised.

Ends are extended before filtering: ``clamp`` repeats the end point, ``reflect``
mirrors the data about it (``p_{-k} = p_k``), ``extrapolate`` continues its trend by
a point reflection (``p_{-k} = 2 p_0 - p_k``), which keeps the end points in place and
straight lines straight.  A closed path wraps around.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..checks import MAX_COORDINATE, flag, one_of, real_array, real_number, whole_number
from ..errors import InvalidParameterError

FILTERS = ("box", "tent", "gaussian")
FILTER_ENDS = ("clamp", "reflect", "extrapolate")
GAUSSIAN_CUT = 4.0
"""The Gaussian filter is cut at this many standard deviations (as scipy.ndimage does)."""
_DIRECT_TAPS = 255
"""Up to this many weights, direct convolution beats the FFT here (measured, 10^6 points)."""
MAX_WIDTH = 1e6
"""Widest filter :func:`kernel_weights` makes, in sample steps (a Gaussian of this width
has 8 million weights)."""


def _ramp_moment(kind: str, width: float, c: NDArray[np.float64]) -> NDArray[np.float64]:
    """``F(c) = ∫ (u - c)₊ g(u) du`` for ``c >= 0`` and the filter ``kind`` of ``width``."""
    # In units of the filter's own size, so that no width underflows or overflows.
    if kind == "box":
        a = width / 2.0
        return a * np.clip(1.0 - c / a, 0.0, None) ** 2 / 4.0
    if kind == "tent":
        return width * np.clip(1.0 - c / width, 0.0, None) ** 3 / 6.0
    z = np.minimum(c / width, 40.0)  # exp(-800) is 0: beyond, z * z would only overflow
    pdf = np.exp(-0.5 * z * z) / math.sqrt(2.0 * math.pi)
    tail = 0.5 * np.array([math.erfc(v / math.sqrt(2.0)) for v in z])
    return width * pdf - c * tail


def kernel_weights(kind: str, width: float) -> NDArray[np.float64]:
    """Weights of ``p_{i-R} .. p_{i+R}`` for a filter over linearly interpolated data.

    Parameters
    ----------
    kind : {"box", "tent", "gaussian"}
    width : float
        In sample steps (see the module), positive, at most :data:`MAX_WIDTH`.

    Returns
    -------
    ndarray, shape (2R + 1,)
        Symmetric, summing to 1.

    Raises
    ------
    InvalidParameterError
        An unknown ``kind``, a ``width`` that is not a positive number up to
        :data:`MAX_WIDTH`.
    """
    kind = one_of(kind, "kind", FILTERS)
    width = real_number(width, "width")
    if not 0 < width <= MAX_WIDTH:
        raise InvalidParameterError(f"`width` must be positive and at most {MAX_WIDTH:g} sample steps, got {width:g}.", "width")
    support = {"box": width / 2.0, "tent": width, "gaussian": GAUSSIAN_CUT * width}[kind]
    radius = int(math.ceil(support)) + 1
    # Weights for k = 0 .. radius from F at c = 0 .. radius + 1, and F(-1) = F(1) + 1 by
    # the filter's symmetry (F(c) - F(-c) = -c); the rest mirror them.  Working with
    # c >= 0 only keeps the second differences free of cancellation.
    f = _ramp_moment(kind, width, np.arange(radius + 2, dtype=np.float64))
    f_minus_one = f[1] + 1.0
    half = np.empty(radius + 1)
    half[0] = f_minus_one - 2.0 * f[0] + f[1]
    half[1:] = f[:-2] - 2.0 * f[1:-1] + f[2:]
    half[np.abs(half) < 1e-300] = 0.0
    last = int(np.flatnonzero(half)[-1])
    half = half[: last + 1]
    w = np.concatenate([half[:0:-1], half])
    return w / w.sum()


def extend(points: ArrayLike, pad: int, ends: str, closed: bool) -> NDArray[np.float64]:
    """Points (n, k), n >= 1, with ``pad`` extra samples before and after, shape (n + 2 pad, k).

    Raises
    ------
    InvalidParameterError
        ``points`` not finite numbers of shape (n, k), ``pad`` not a whole number
        >= 0, ``ends`` not one of :data:`FILTER_ENDS`, ``closed`` not a bool.
    """
    p = _rows(points)
    return _extend(p, whole_number(pad, "pad", 0), one_of(ends, "ends", FILTER_ENDS), flag(closed, "closed"))


def _rows(points: ArrayLike) -> NDArray[np.float64]:
    """Samples (n, k), n >= 1: finite, at most :data:`~..checks.MAX_COORDINATE` in size."""
    p = real_array(points, "points", ndim=2, expected="(n, k)")
    if len(p) == 0:
        raise InvalidParameterError("`points` is empty.", "points")
    if p.size and max(p.max(), -p.min()) > MAX_COORDINATE:
        raise InvalidParameterError(f"`points` must be at most {MAX_COORDINATE:g} in size.", "points")
    return p


def _extend(points: NDArray[np.float64], pad: int, ends: str, closed: bool) -> NDArray[np.float64]:
    """:func:`extend` of checked arguments."""
    if closed:
        return np.pad(points, ((pad, pad), (0, 0)), mode="wrap")
    if ends == "clamp":
        return np.pad(points, ((pad, pad), (0, 0)), mode="edge")
    if ends == "reflect":
        return np.pad(points, ((pad, pad), (0, 0)), mode="reflect")
    return np.pad(points, ((pad, pad), (0, 0)), mode="reflect", reflect_type="odd")


def convolve(points: ArrayLike, weights: ArrayLike, ends: str, closed: bool) -> NDArray[np.float64]:
    """Filter points with symmetric weights, one pass.

    Parameters
    ----------
    points : array_like, shape (n, k)
        Finite, ``n >= 1`` (any number of coordinates per sample).
    weights : array_like, shape (2R + 1,)
        Finite.
    ends : {"clamp", "reflect", "extrapolate"}
    closed : bool

    Returns
    -------
    ndarray, shape (n, k)

    Raises
    ------
    InvalidParameterError
        Arguments not as above; the message names the argument.
    """
    p = _rows(points)
    w = real_array(weights, "weights", ndim=1, expected="(2R + 1,)")
    if len(w) % 2 == 0:
        raise InvalidParameterError(f"`weights` must have an odd length (2R + 1), got {len(w)}.", "weights")
    if np.abs(w).max() > 1e6:
        raise InvalidParameterError("`weights` must be at most 1e6 in size (they usually sum to 1).", "weights")
    return _convolve(p, w, one_of(ends, "ends", FILTER_ENDS), flag(closed, "closed"))


def _convolve(points: NDArray[np.float64], weights: NDArray[np.float64], ends: str, closed: bool) -> NDArray[np.float64]:
    """:func:`convolve` of checked arguments."""
    pad = len(weights) // 2
    ext = _extend(points, pad, ends, closed)
    if len(weights) <= _DIRECT_TAPS:
        cols = np.ascontiguousarray(ext.T)
        return np.stack([np.convolve(cols[d], weights, mode="valid") for d in range(cols.shape[0])], axis=1)
    size = len(ext) + len(weights) - 1
    fft_len = 1 << (size - 1).bit_length()
    spectrum = np.fft.rfft(ext, fft_len, axis=0) * np.fft.rfft(weights, fft_len)[:, None]
    return np.fft.irfft(spectrum, fft_len, axis=0)[len(weights) - 1 : len(ext)]
