"""A timing through given fractions of the path, one per frame (an adopted Follow Path).

Blender's Follow Path constraint puts its owner at a fraction of the length of the
path's first spline (measured along the polyline Blender evaluates it as):

- with *Fixed Position*, the constraint's ``offset_factor``;
- otherwise ``(eval_time - offset) / path_duration``, where ``eval_time`` is the curve's
  *Evaluation Time* as its animation sets it at that frame (it does not follow the
  frame by itself) and ``offset`` is the constraint's *Offset*, in the same units
  (frames of the path's duration).  With the curve's *Clamp* an open path holds the
  fraction to [0, 1]; a cyclic path always wraps it round; an open path without
  Clamp runs on past its ends in a straight line.

:func:`follow_path_fractions` is that rule; :func:`timing_through_fractions` turns the
fractions of every frame of a bake into a keyed timing (:class:`~.keyed.KeyedTiming`)
with a key at each frame, so the baked object is at exactly that fraction of the true
curve's arc length at every frame -- on a closed path with as many laps as the
fractions run through.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..checks import flag, real_array, real_number
from ..errors import InvalidParameterError
from .keyed import KeyedTiming

Array = NDArray[np.float64]


def follow_path_fractions(
    eval_time: ArrayLike, offset: ArrayLike, duration: float, *, clamp: bool, cyclic: bool
) -> Array:
    """The fraction of the path a Follow Path constraint's owner is at, per frame.

    Parameters
    ----------
    eval_time : array_like, shape (F,)
        The curve's evaluation time at each frame (``Curve.eval_time``).
    offset : float or array_like, shape (F,)
        The constraint's offset (at each frame: it may be animated), in the evaluation
        time's units.
    duration : float
        The curve's path duration (``Curve.path_duration``), > 0.
    clamp : bool
        The curve's Clamp (``use_path_clamp``): an open path holds the fraction to [0, 1].
    cyclic : bool
        The path's first spline is cyclic (Clamp does not act on it).

    Returns
    -------
    ndarray, shape (F,)
        The fractions, unwrapped (a cyclic path's laps are counted on).

    Raises
    ------
    InvalidParameterError
        Arguments that are not finite numbers of those shapes, or a duration ≤ 0.
    """
    times = real_array(eval_time, "eval_time", ndim=1, expected="(F,)")
    off = real_array(offset, "offset", finite=True)
    if off.ndim > 1 or (off.ndim == 1 and off.shape != times.shape):
        raise InvalidParameterError(f"`offset` must be a number or one per frame, shape {times.shape}, got {off.shape}.",
                                    "offset")
    dur = real_number(duration, "duration")
    if not dur > 0:
        raise InvalidParameterError(f"`duration` must be a positive number of frames, got {dur:g}.", "duration")
    clamped, wraps = flag(clamp, "clamp"), flag(cyclic, "cyclic")
    held = clamped and not wraps
    fractions = (times - off) / dur
    if held:
        fractions = np.clip(fractions, 0.0, 1.0)
    return fractions


@dataclasses.dataclass(frozen=True)
class FractionTiming:
    """A keyed timing through one fraction per frame.

    Attributes
    ----------
    timing : KeyedTiming
        Normalised distance over the whole run (``laps`` times the path), a key at
        every frame.
    laps : int
        Times round a closed path the timing's distance 1 stands for (1 on an open path).
    beyond : ndarray of bool, shape (F,)
        On an open path, the frames whose fraction is outside [0, 1]: the timing holds
        them at the nearer end.
    """

    timing: KeyedTiming
    laps: int
    beyond: NDArray[np.bool_]


def timing_through_fractions(frames: ArrayLike, fractions: ArrayLike, closed: bool) -> FractionTiming:
    """A timing that is at ``fractions[i]`` of the path at ``frames[i]``.

    The keys are at normalised times ``(frame - frames[0]) / (frames[-1] - frames[0])``,
    the sampler's own times (:func:`~..motion.sampling.sample`), so each frame's
    distance is its key's.  On a closed path the fractions are shifted by whole laps to
    start in the first lap, and the timing runs over as many laps as they reach.

    Parameters
    ----------
    frames : array_like, shape (F,)
        Increasing frame numbers, ``F >= 2``.
    fractions : array_like, shape (F,)
        Fraction of the path's length at each frame (1 is the whole path); beyond
        [0, 1] on a closed path it goes round again.
    closed : bool
        Whether the path is closed.

    Raises
    ------
    InvalidParameterError
        Arrays that are not finite numbers of one shape (F,), fewer than two frames,
        frames not increasing, or fractions beyond a million laps.
    """
    f = real_array(frames, "frames", ndim=1, expected="(F,)")
    x = real_array(fractions, "fractions", ndim=1, expected="(F,)")
    if x.shape != f.shape:
        raise InvalidParameterError(f"`fractions` must have one value per frame, shape {f.shape}, got {x.shape}.",
                                    "fractions")
    if len(f) < 2 or not np.all(np.diff(f) > 0):
        raise InvalidParameterError("`frames` must be two or more increasing frame numbers.", "frames")
    if np.abs(x).max() > 1e6:
        raise InvalidParameterError(
            f"`fractions` reach {np.abs(x).max():g} times the path; at most a million laps can be keyed.", "fractions"
        )
    times = (f - f[0]) / (f[-1] - f[0])
    if flag(closed, "closed"):
        shifted = x - math.floor(float(x.min()))
        laps = max(1, math.ceil(float(shifted.max())))
        beyond = np.zeros(len(x), dtype=bool)
        s = shifted / laps
    else:
        laps = 1
        beyond = (x < 0) | (x > 1)
        s = np.clip(x, 0.0, 1.0)
    return FractionTiming(KeyedTiming(tuple(zip(times.tolist(), s.tolist()))), laps, beyond)
