"""Lagrange interpolation of keys, written as the fewest Hermite keys within a tolerance.

One polynomial through all keys (global control; it oscillates past a few keys, and a
warning says so past :data:`~..paths.families.LAGRANGE_WARN_POINTS`).  It is written as
Hermite segments with the polynomial's exact values and slopes at their ends, with
extra keys where needed.  The error of a segment is its largest difference from the
polynomial on a dense sample (:data:`SAMPLES_PER_SEGMENT` points, every channel; the
largest sample refined by a parabola through it and its neighbours).  Each interval
between given keys is covered greedily, every segment as long as the tolerance allows
(the Hermite error's ``h**4`` law, safeguarded by bisection) -- the fewest segments when
a longer segment is never more accurate than a shorter one -- and evenly spaced
instead when as many equal parts do as well; an interval needing more than
:data:`GREEDY_PIECES` segments is split in rounds of equal parts instead (faster where
the polynomial runs wild).  The keys are shared by the channels: a segment must be
within tolerance on every channel.  More than :data:`MAX_KEYS` keys are refused
(naming ``tolerance``).
Through at most 4 keys the polynomial is a cubic and is written exactly (by :mod:`.slopes`).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from ..errors import InvalidParameterError
from ..messages import Message

Array = NDArray[np.float64]

#: Points per segment at which a Lagrange approximation's error is measured.
SAMPLES_PER_SEGMENT = 32
#: Lagrange segments are accepted this fraction inside the tolerance (the sampled error
#: is refined to about 1e-5 of itself; this keeps the error between samples within).
TOLERANCE_MARGIN = 1e-3
#: Steps of the search for the longest segment within tolerance (it stops at 1 %)...
SEARCH_STEPS = 48
#: ... and at most this many keys written for Lagrange (else a warning says what was reached).
MAX_KEYS = 2_000
#: Intervals needing more Lagrange segments than this (by the ``h**4`` law) are split
#: in rounds of equal parts rather than greedily (fast where the polynomial runs wild).
GREEDY_PIECES = 32


class LagrangeKeys:
    """The polynomial through keys ``(t, y)`` (n <= :data:`LAGRANGE_MAX_POINTS`), every
    channel, in barycentric form on the frames mapped to [0, 1]; exact values and
    slopes (per frame) anywhere."""

    def __init__(self, t: Array, y: Array) -> None:
        self.t0, self.span = float(t[0]), float(t[-1] - t[0])
        x = (t - self.t0) / self.span
        diff = x[:, None] - x[None, :]
        np.fill_diagonal(diff, 1.0)
        with np.errstate(all="ignore"):  # judged below
            w = 1.0 / diff.prod(axis=1)
            w = w / np.abs(w).max()
            dmat = (w[None, :] / w[:, None]) / diff
        np.fill_diagonal(dmat, 0.0)
        np.fill_diagonal(dmat, -dmat.sum(axis=1))
        slopes = dmat @ y / self.span
        if not (np.isfinite(w).all() and np.isfinite(slopes).all()):
            raise InvalidParameterError(
                "`frames` are too unevenly spaced for one polynomial: its barycentric weights overflow.", "frames"
            )
        self.x, self.w, self.values, self.node_slopes = x, w, y, slopes

    def _barycentric(self, tq: Array, f: Array) -> Array:
        xq = (tq.ravel() - self.t0) / self.span
        dx = xq[:, None] - self.x[None, :]
        exact = np.abs(dx) < 1e-14
        dx[exact] = 1.0
        k = self.w[None, :] / dx
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):  # rows at a node are replaced below
            out = (k @ f) / k.sum(axis=1)[:, None]
        hit = exact.any(axis=1)
        out[hit] = f[np.argmax(exact[hit], axis=1)]
        return out.reshape(tq.shape + (f.shape[1],))

    def value(self, tq: Array) -> Array:
        """Values at frames ``tq`` (...), shape (..., c)."""
        return self._barycentric(tq, self.values)

    def slope(self, tq: Array) -> Array:
        """Slopes (value per frame) at frames ``tq`` (...), shape (..., c)."""
        return self._barycentric(tq, self.node_slopes)


def _hermite_basis(u: Array) -> Array:
    """The cubic Hermite basis at ``u`` (s,), shape (s, 4): value and step-scaled
    slope at the start, value and step-scaled slope at the end."""
    u2, u3 = u * u, u * u * u
    return np.stack([2 * u3 - 3 * u2 + 1, u3 - 2 * u2 + u, -2 * u3 + 3 * u2, u3 - u2], axis=1)


def segment_errors(poly: LagrangeKeys, a: Array, b: Array) -> Array:
    """The largest difference (every channel) between the polynomial and the Hermite
    segment with its exact end values and slopes, on each interval [a, b] (p,).

    Measured at :data:`SAMPLES_PER_SEGMENT` points inside each interval; the largest
    sample is refined by the vertex of the parabola through it and its neighbours,
    so a peak between samples is not missed.
    """
    u = np.linspace(0.0, 1.0, SAMPLES_PER_SEGMENT + 2)
    h = b - a
    ends = np.concatenate([a, b])
    yv, mv = poly.value(ends), poly.slope(ends)
    p = len(a)
    coeffs = np.stack([yv[:p], h[:, None] * mv[:p], yv[p:], h[:, None] * mv[p:]], axis=1)  # (p, 4, c)
    approx = np.matmul(_hermite_basis(u)[None], coeffs)  # (p, s, c)
    tq = a[:, None] + u[None, :] * h[:, None]
    diff = poly.value(tq) - approx
    flat = np.abs(diff).reshape(p, -1)
    at = np.argmax(flat, axis=1)
    j, ch = np.divmod(at, diff.shape[2])
    j = np.clip(j, 1, len(u) - 2)
    rows = np.arange(p)
    fm, f0, fp = diff[rows, j - 1, ch], diff[rows, j, ch], diff[rows, j + 1, ch]
    curve = fp - 2 * f0 + fm
    with np.errstate(divide="ignore", invalid="ignore"):
        peak = np.where(curve * f0 < 0, f0 - (fp - fm) ** 2 / (8 * curve), f0)
    err: Array = np.maximum(flat[rows, at], np.minimum(np.abs(np.nan_to_num(peak)), 2 * np.abs(f0)))
    return err


def _longest_pieces(
    poly: LagrangeKeys, a: Array, rest: Array, err: Array, tolerance: float
) -> tuple[Array, Array, NDArray[np.bool_]]:
    """For segments starting at ``a`` whose remaining length ``rest`` is out of
    tolerance (error ``err``), the longest length within tolerance (to 1 %): the
    Hermite error's ``h**4`` law, safeguarded by bisection in the bracket [longest
    within, shortest beyond].  Returns the lengths, their errors, and which reached
    the tolerance at all (not when it is below the values' rounding)."""
    good = np.zeros_like(a)
    good_err = np.zeros_like(a)
    bad = rest.copy()
    h = rest * np.clip((0.98 * tolerance / err) ** 0.25, 0.02, 0.98)
    for _ in range(SEARCH_STEPS):
        e = segment_errors(poly, a, a + h)
        within = e <= tolerance
        good_err = np.where(within & (h > good), e, good_err)
        good = np.where(within, np.maximum(good, h), good)
        bad = np.where(within, bad, np.minimum(bad, h))
        if np.all((good > 0) & (bad - good <= 0.01 * bad)):
            break
        with np.errstate(divide="ignore", over="ignore"):
            guess = h * (0.99 * tolerance / np.maximum(e, 1e-300)) ** 0.25
        inside = (guess > good) & (guess < bad)
        h = np.where(inside, guess, np.where(good > 0, 0.5 * (good + bad), 0.5 * bad))
    reached = good > 0
    return np.where(reached, good, h), np.where(reached, good_err, e), reached


def _subdivide(poly: LagrangeKeys, a: Array, b: Array, limit: float, room: int) -> tuple[Array, bool, bool]:
    """Frames added inside the intervals [a, b] so that every segment is within
    ``limit``: rounds in which each segment out of it is split into the equal parts the
    ``h**4`` law predicts (at least 2); also whether ``room`` keys ran out first, and
    whether the limit was reached (not when it is below the values' rounding)."""
    added: list[Array] = []
    count = 0
    for _ in range(SEARCH_STEPS):
        err = segment_errors(poly, a, b)
        out = err > limit
        if not out.any():
            return np.concatenate(added) if added else np.zeros(0), False, True
        a, b, err = a[out], b[out], err[out]
        parts = np.clip(np.ceil((err / limit) ** 0.25), 2, 64).astype(np.int64)
        count += int(parts.sum()) - len(parts)
        if count > room:
            return np.concatenate(added) if added else np.zeros(0), True, False
        owner = np.repeat(np.arange(len(a)), parts)
        j = np.arange(int(parts.sum())) - np.repeat(np.cumsum(parts) - parts, parts)
        width = (b - a)[owner] / parts[owner]
        na = a[owner] + j * width
        b = np.where(j == parts[owner] - 1, b[owner], na + width)
        a = na
        added.append(na[j > 0])
    return np.concatenate(added) if added else np.zeros(0), False, False


def lagrange_breaks(poly: LagrangeKeys, t: Array, tolerance: float) -> tuple[Array, float, list[Message]]:
    """The frames of the keys (given and added) whose Hermite segments stay within
    ``tolerance`` of the polynomial, the largest error measured, and messages.

    Each interval between given keys is covered greedily, every segment as long as the
    tolerance allows (:func:`_longest_pieces`), which needs the fewest segments when a
    longer segment is never more accurate than a shorter one; if the same number of
    equal parts is within tolerance too, those are taken instead (evenly spaced keys).
    Intervals that need more than :data:`GREEDY_PIECES` segments are split in rounds
    of the equal parts the ``h**4`` law predicts instead.  Segments are accepted a
    little inside the tolerance (:data:`TOLERANCE_MARGIN`), so the error between the
    sampled points stays within it too.

    Raises
    ------
    InvalidParameterError
        More than :data:`MAX_KEYS` keys would be needed (naming ``tolerance``).
    """
    limit = tolerance * (1.0 - TOLERANCE_MARGIN)
    p = len(t) - 1
    start, end = t[:-1].copy(), t[1:]
    estimate = np.ceil(np.clip(segment_errors(poly, t[:-1], t[1:]) / limit, 1.0, 1e300) ** 0.25)
    if len(t) + float(estimate.sum()) > MAX_KEYS:
        raise InvalidParameterError(
            f"`tolerance`: the Lagrange polynomial through these {len(t)} keys oscillates so far between them that "
            f"about {float(estimate.sum()):.3g} keys would be needed to stay within {tolerance:g} of it (at most "
            f"{MAX_KEYS}); use natural-cubic or catmull-rom, fewer keys, or a larger tolerance.",
            "tolerance",
        )
    cuts: list[Array] = []
    pieces = np.zeros(p, dtype=np.int64)
    messages: list[Message] = []
    unreached = stopped = False
    wild = np.flatnonzero(estimate > GREEDY_PIECES)
    if wild.size:
        more, stopped, wild_reached = _subdivide(poly, t[:-1][wild], end[wild], limit, MAX_KEYS - len(t))
        unreached = not wild_reached
        cuts.append(more)
    active = np.flatnonzero(estimate <= GREEDY_PIECES)
    while active.size:
        a = start[active]
        err = segment_errors(poly, a, end[active])
        pieces[active] += 1
        whole = err <= limit
        active, a, err = active[~whole], a[~whole], err[~whole]
        if not active.size:
            break
        if len(t) + int(pieces.sum()) + sum(len(c) for c in cuts[:1] if wild.size) > MAX_KEYS:
            stopped = True
            break
        h, _, reached = _longest_pieces(poly, a, end[active] - a, err, limit)
        unreached |= not reached.all()
        start[active] = a + h
        cuts.append(a + h)
    frames = np.concatenate([t] + cuts)
    # Equal parts where they do as well: the same number of keys, evenly spaced.
    split = np.flatnonzero(pieces > 1)
    if split.size and not stopped:
        parts = pieces[split]
        owner = np.repeat(split, parts)
        j = np.arange(int(parts.sum())) - np.repeat(np.cumsum(parts) - parts, parts)
        width = (end - t[:-1])[owner] / pieces[owner]
        a = t[:-1][owner] + j * width
        b = np.where(j == pieces[owner] - 1, end[owner], a + width)
        even = np.zeros(p, dtype=bool)
        even[split] = True
        np.logical_and.at(even, owner, segment_errors(poly, a, b) <= limit)
        interval = np.clip(np.searchsorted(t, frames, side="right") - 1, 0, p - 1)
        keep = np.ones(len(frames), dtype=bool)
        keep[len(t):] = ~even[interval[len(t):]]
        frames = np.concatenate([frames[keep], a[even[owner] & (j > 0)]])
    frames = np.unique(frames)
    worst = float(segment_errors(poly, frames[:-1], frames[1:]).max())
    if stopped:
        messages.append(Message.warning(
            f"Lagrange: stopped at {MAX_KEYS} keys before reaching the tolerance {tolerance:g}; the largest error is "
            f"{worst:.3g}."
        ))
    elif unreached and worst > tolerance:
        messages.append(Message.warning(
            f"Lagrange: the tolerance {tolerance:g} is below the values' rounding in places; the largest error is "
            f"{worst:.3g}."
        ))
    return frames, worst, messages


# ---------------------------------------------------------------------------- assembling


__all__ = ["GREEDY_PIECES", "MAX_KEYS", "SAMPLES_PER_SEGMENT", "LagrangeKeys", "lagrange_breaks", "segment_errors"]
