"""Several channels as one curve in value space, moved through at a chosen timing.

The key poses -- the values of ``c`` channels at each key (an arm's six joint angles, a
camera's position and focal length) -- are points in c-dimensional value space.  A
:class:`PoseCurve` is the family's curve through them with the chord length between
neighbouring poses as its parameter (the keys' own frames only order the poses, and
scale Hermite slopes); :func:`retime_poses` moves along it at a
:class:`~..timing.DistanceFunction` between two frames: at normalised time
``tau = (frame - start_frame) / (end_frame - start_frame)`` the pose is the point at
the fraction ``s(tau)`` of the curve's arc length in value space.  Before
``start_frame`` and after ``end_frame`` the end poses hold, and a timing that overshoots
(back, elastic) is held at the curve's ends.

The curve, per family: the cubic families are Hermite segments on the chord-length
grid, with the slopes of :mod:`.slopes` computed on that grid instead of the frames
(``hermite``: each given slope, value per frame, times the segment's frames per unit
of chord length, so each segment is the Hermite segment in time re-parameterised);
``bspline`` is the uniform cubic B-spline with the poses as control points (reflected
phantom ends); ``lagrange`` the one polynomial in chord length.  Poses equal to the one
before them are dropped (a zero chord has no direction).

Arc length: every segment is cut into equal sub-intervals, each integrated by
Gauss-Legendre quadrature (:data:`GAUSS_NODES` nodes); the number of sub-intervals is
doubled until the segments' lengths agree to :data:`LENGTH_TOLERANCE` (relative), so the
table has every segment joint among its rows.  The inverse ``u(s)`` finds the row and
solves ``length(u) = s`` in it by Newton's method safeguarded by bisection on the
row's bracket, with the same quadrature on the partial row: monotone, and exact to the
quadrature's accuracy.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..checks import parameters, real_number
from ..errors import InvalidParameterError
from ..timing import DistanceFunction, timing_from_text
from .families import KeyFamily, key_family
from .lagrange import LagrangeKeys
from .slopes import (
    ENDS,
    KEY_PARAMS,
    check_key_params,
    check_keys,
    local_slopes,
    natural_cubic_slopes,
    per_channel,
    per_key,
)

Array = NDArray[np.float64]

#: Gauss-Legendre nodes per sub-interval of the arc-length table.
GAUSS_NODES = 8
#: The table is refined until every segment's length changes by less than this (relative).
LENGTH_TOLERANCE = 1e-12
#: Sub-intervals per segment: first, and at most.
FIRST_SUBDIVISIONS, MAX_SUBDIVISIONS = 4, 512

_NODES, _WEIGHTS = np.polynomial.legendre.leggauss(GAUSS_NODES)
_NODES01, _WEIGHTS01 = (_NODES + 1.0) / 2.0, _WEIGHTS / 2.0  # on [0, 1]


class PoseCurve:
    """The family's curve through key poses in value space (see the module).

    Parameters
    ----------
    frames : array_like, shape (n,)
        Strictly increasing: the order of the poses (and the time scale of Hermite
        slopes).
    values : array_like, shape (n, c) or (n,)
        The poses, one row per key.
    family : KeyFamily or str
    ends : str
        As for :func:`~.slopes.bezier_keys` (the slopes of clamped ends are per unit of
        chord length here).
    key_params : mapping, optional
        As for :func:`~.slopes.bezier_keys`.

    Attributes
    ----------
    knots : ndarray, shape (p,)
        The chord-length parameter of the poses kept (0 first).
    length : float
        Arc length in value space.

    Raises
    ------
    InvalidParameterError
        As :func:`~.slopes.bezier_keys`; no poses at all.
    """

    def __init__(
        self,
        frames: ArrayLike,
        values: ArrayLike,
        family: KeyFamily | str,
        ends: str = "natural",
        key_params: Mapping[str, object] | None = None,
    ) -> None:
        fam = key_family(family)
        if not isinstance(ends, str) or ends not in ENDS:
            raise InvalidParameterError(f"`ends` must be one of {', '.join(ENDS)}, got {ends!r}.", "ends")
        t, y = check_keys(frames, values)
        if len(t) == 0:
            raise InvalidParameterError("`values` has no poses: nothing to move through.", "values")
        params = check_key_params(key_params, fam, ends)
        if fam.name == "hermite" and "slopes" not in params and not ("slopes_in" in params and "slopes_out" in params):
            raise InvalidParameterError(
                "`key_params`: the hermite family needs the slope at each key, key_params['slopes'].", "key_params"
            )
        if fam.name == "bspline" and ends not in ("natural", "extrapolate"):
            raise InvalidParameterError(
                f"`ends`: the bspline family's ends are 'natural' or 'extrapolate', not {ends!r}.", "ends"
            )
        n, c = y.shape
        per: dict[str, Array] = {}
        for name in KEY_PARAMS[fam.name]:
            if name in ("start_slope", "end_slope"):
                continue
            if name in params or name in ("tension", "continuity", "bias"):
                default = fam.value(name) if name in ("tension", "continuity", "bias") else 0.0
                per[name] = per_key(params.get(name, default), name, t, c, unit_range=name in ("tension", "continuity", "bias"))
        start = per_channel(params.get("start_slope", 0.0), "start_slope", c)
        end = per_channel(params.get("end_slope", 0.0), "end_slope", c)
        extent = float(np.ptp(y, axis=0).max()) if n else 0.0
        chord = np.linalg.norm(np.diff(y, axis=0), axis=1)
        keep = np.concatenate([[True], chord > max(1e-12 * extent, 1e-300)])
        t, y = t[keep], y[keep]
        per = {name: a[keep] for name, a in per.items()}
        self.family, self.channels = fam, c
        self.knots: Array = np.concatenate([[0.0], np.cumsum(chord[keep[1:]])])
        self._first = y[0].copy()
        self._lagrange: LagrangeKeys | None = None
        self._bezier = np.zeros((0, 4, c))
        if len(y) >= 2:
            if fam.name == "lagrange":
                self._lagrange = LagrangeKeys(self.knots, y)
            else:
                self._bezier = self._segments(fam, t, y, ends, per, start, end)
        self._prepare_speed()
        self._build_table()

    # ------------------------------------------------------------------ the curve
    def _segments(
        self, fam: KeyFamily, t: Array, y: Array, ends: str, per: dict[str, Array], start: Array, end: Array
    ) -> Array:
        """Cubic Bézier control points (p - 1, 4, c) of the segments between poses."""
        u = self.knots
        du = np.diff(u)[:, None]
        if fam.name == "bspline":
            q = np.concatenate([2 * y[:1] - y[1:2], y, 2 * y[-1:] - y[-2:-1]])
            joints = (q[:-2] + 4 * q[1:-1] + q[2:]) / 6.0
            joints[0], joints[-1] = y[0], y[-1]
            return np.stack([joints[:-1], (2 * y[:-1] + y[1:]) / 3, (y[:-1] + 2 * y[1:]) / 3, joints[1:]], axis=1)
        if fam.name == "linear":
            d = np.diff(y, axis=0) / du
            m_in, m_out = np.concatenate([d[:1], d]), np.concatenate([d, d[-1:]])
        elif fam.name == "hermite":
            both = per.get("slopes")
            m_in = per.get("slopes_in", both)
            m_out = per.get("slopes_out", both)
            assert m_in is not None and m_out is not None
            scale = (np.diff(t)[:, None] / du)  # frames per unit chord length, per segment
            return np.stack([y[:-1], y[:-1] + m_out[:-1] * scale * du / 3,
                             y[1:] - m_in[1:] * scale * du / 3, y[1:]], axis=1)
        elif fam.name == "natural-cubic":
            m_in = m_out = natural_cubic_slopes(u, y, ends, start, end)
        else:
            zeros = np.zeros_like(y)
            tcb = {name: per.get(name, zeros) for name in ("tension", "continuity", "bias")}
            m_in, m_out = local_slopes(u, y, fam.name, ends, tcb, start, end)
        return np.stack([y[:-1], y[:-1] + m_out[:-1] * du / 3, y[1:] - m_in[1:] * du / 3, y[1:]], axis=1)

    @property
    def n_segments(self) -> int:
        return max(len(self.knots) - 1, 0)

    def _local(self, x: Array) -> tuple[NDArray[np.intp], Array]:
        """Global parameter ``x`` (segment index + local parameter in [0, 1]) as the
        segment and local parameter."""
        seg = np.clip(np.floor(x).astype(np.intp), 0, max(self.n_segments - 1, 0))
        return seg, np.clip(x - seg, 0.0, 1.0)

    def _point(self, x: Array) -> Array:
        """The curve at global parameters ``x`` (q,), shape (q, c)."""
        if self.n_segments == 0:
            return np.broadcast_to(self._first, (len(x), self.channels)).copy()
        seg, s = self._local(x)
        if self._lagrange is not None:
            u = self.knots[seg] + s * (self.knots[seg + 1] - self.knots[seg])
            return self._lagrange.value(u)
        b = self._bezier[seg]
        w = (1 - s)[:, None]
        sv = s[:, None]
        out: Array = w * w * w * b[:, 0] + 3 * w * w * sv * b[:, 1] + 3 * w * sv * sv * b[:, 2] + sv * sv * sv * b[:, 3]
        return out

    def _speed(self, x: Array) -> Array:
        """``|dV/dx|`` at global parameters ``x`` (any shape), same shape.

        For the cubic segments ``|V'|**2`` is a quartic in the local parameter whose
        five coefficients per segment are prepared once, so a speed costs a Horner
        step whatever the number of channels.
        """
        shape = x.shape
        flat = x.reshape(-1)
        seg, s = self._local(flat)
        if self._lagrange is not None:  # d/dx = d/du * du/dx, du/dx the segment's chord length
            width = self.knots[seg + 1] - self.knots[seg]
            u = self.knots[seg] + s * width
            d = self._lagrange.slope(u) * width[:, None]
            lagrange_speed: Array = np.sqrt(np.einsum("ij,ij->i", d, d)).reshape(shape)
            return lagrange_speed
        q = self._quartic[seg]  # (len, 5), highest power first
        square = (((q[:, 0] * s + q[:, 1]) * s + q[:, 2]) * s + q[:, 3]) * s + q[:, 4]
        speed: Array = np.sqrt(np.maximum(square, 0.0)).reshape(shape)
        return speed

    def _prepare_speed(self) -> None:
        """The quartic ``|V'(s)|**2`` of each cubic segment, shape (segments, 5)."""
        b: Array = self._bezier
        d0: Array = b[:, 1] - b[:, 0]
        d1: Array = b[:, 2] - b[:, 1]
        d2: Array = b[:, 3] - b[:, 2]
        a: Array = 3.0 * d0  # V'(s) = a + bb s + cc s^2
        bb: Array = 6.0 * (d1 - d0)
        cc: Array = 3.0 * (d0 - 2.0 * d1 + d2)

        def dot(p: Array, r: Array) -> Array:
            out: Array = np.einsum("ij,ij->i", p, r)
            return out

        self._quartic = np.stack(
            [dot(cc, cc), 2 * dot(bb, cc), dot(bb, bb) + 2 * dot(a, cc), 2 * dot(a, bb), dot(a, a)], axis=1
        )

    # ------------------------------------------------------------------ arc length
    def _row_lengths(self, per_segment: int) -> Array:
        """Lengths of the table rows, shape (segments, per_segment)."""
        m = self.n_segments
        a = np.arange(m)[:, None, None] + (np.arange(per_segment)[None, :, None] + _NODES01) / per_segment
        lengths: Array = (self._speed(a) * _WEIGHTS01).sum(axis=2) / per_segment
        return lengths

    def _build_table(self) -> None:
        m = self.n_segments
        if m == 0:
            self._rows, self._cumulative, self.length = 1, np.zeros(1), 0.0
            return
        k = FIRST_SUBDIVISIONS
        rows = self._row_lengths(k)
        while k < MAX_SUBDIVISIONS:
            finer = self._row_lengths(2 * k)
            before, after = rows.sum(axis=1), finer.sum(axis=1)
            rows, k = finer, 2 * k
            if np.all(np.abs(after - before) <= LENGTH_TOLERANCE * np.maximum(after, 1e-300)):
                break
        self._rows = k
        self._cumulative = np.concatenate([[0.0], np.cumsum(rows.reshape(-1))])
        self.length = float(self._cumulative[-1])

    def _partial(self, a: Array, x: Array) -> Array:
        """Arc length from ``a`` to ``x`` (inside one table row), by the same quadrature."""
        h = x - a
        nodes = a[:, None] + h[:, None] * _NODES01
        partial: Array = (self._speed(nodes) * _WEIGHTS01).sum(axis=1) * h
        return partial

    def u_of_s(self, s: ArrayLike) -> Array:
        """The global parameter (segment + local) at arc lengths ``s`` (...), clamped
        to [0, length]; same shape."""
        target = np.clip(parameters(s, "s"), 0.0, self.length)
        shape = target.shape
        sv = target.reshape(-1)
        if self.n_segments == 0 or self.length == 0:
            return np.zeros(shape)
        step = 1.0 / self._rows
        cum = self._cumulative
        row = np.clip(np.searchsorted(cum, sv, side="right") - 1, 0, len(cum) - 2)
        lo = row * step
        hi = lo + step
        base = cum[row]
        width = cum[row + 1] - base
        with np.errstate(divide="ignore", invalid="ignore"):
            x = lo + step * np.where(width > 0, (sv - base) / width, 0.0)
        start = lo.copy()
        active = np.arange(len(sv))
        tol = 16 * float(np.spacing(max(1.0, float(self.n_segments))))  # a few ulps of x
        for _ in range(60):  # Newton, safeguarded: each step stays in the bracket [lo, hi]
            xa, la, ha = x[active], lo[active], hi[active]
            g = base[active] + self._partial(start[active], xa) - sv[active]
            la = np.where(g < 0, xa, la)
            ha = np.where(g > 0, xa, ha)
            dg = self._speed(xa)
            with np.errstate(divide="ignore", invalid="ignore"):
                new = xa - g / dg
            bad = ~(dg > 0) | ~(new >= la) | ~(new <= ha)
            new = np.where(g == 0, xa, np.where(bad, 0.5 * (la + ha), new))
            done = (np.abs(new - xa) <= tol) | (ha - la <= tol)
            x[active], lo[active], hi[active] = new, la, ha
            active = active[~done]
            if active.size == 0:
                break
        out: Array = x.reshape(shape)
        return out

    def s_of_u(self, x: ArrayLike) -> Array:
        """Arc length at global parameters ``x`` (...) in [0, segments]; same shape."""
        xv = np.clip(parameters(x, "x"), 0.0, float(self.n_segments))
        shape = xv.shape
        flat = xv.reshape(-1)
        if self.n_segments == 0:
            return np.zeros(shape)
        row = np.clip(np.floor(flat * self._rows).astype(np.intp), 0, len(self._cumulative) - 2)
        out: Array = (self._cumulative[row] + self._partial(row / self._rows, flat)).reshape(shape)
        return out

    def evaluate(self, x: ArrayLike) -> Array:
        """The poses at global parameters ``x`` (...) (segment index + local parameter
        in [0, 1]; clamped to the curve), shape (..., c)."""
        xv = np.clip(parameters(x, "x"), 0.0, float(self.n_segments))
        out: Array = self._point(xv.reshape(-1)).reshape(xv.shape + (self.channels,))
        return out

    def at_fraction(self, fraction: ArrayLike) -> Array:
        """The poses at fractions (...) of the arc length (clamped to [0, 1]), shape (..., c)."""
        f = np.clip(parameters(fraction, "fraction"), 0.0, 1.0)
        return self.evaluate(self.u_of_s(f * self.length))


def retime_poses(
    frames: ArrayLike,
    values: ArrayLike,
    family: KeyFamily | str,
    timing: DistanceFunction | str,
    start_frame: float,
    end_frame: float,
    sample_frames: ArrayLike,
    ends: str = "natural",
    key_params: Mapping[str, object] | None = None,
) -> Array:
    """Key poses moved through at ``timing`` between ``start_frame`` and ``end_frame``.

    Parameters
    ----------
    frames : array_like, shape (n,)
        The keys' frames, strictly increasing (they order the poses).
    values : array_like, shape (n, c)
        The key poses, one row per key ((n,) is one channel).
    family : KeyFamily or str
        The curve through the poses (:class:`PoseCurve`).
    timing : DistanceFunction or str
        Fraction of the arc length (in value space) as a function of normalised time;
        text is read by :func:`~..timing.timing_from_text` (``"sine"``).
    start_frame, end_frame : float
        The first pose at ``start_frame``, the last at ``end_frame`` (later).
    sample_frames : array_like, shape (m,)
        Where to sample (NaN refused; before/after the range the end poses hold).
    ends, key_params
        As for :func:`~.slopes.bezier_keys`.

    Returns
    -------
    ndarray, shape (m, c)
        The poses at ``sample_frames``.

    Raises
    ------
    InvalidParameterError
        Bad keys (as :func:`~.slopes.bezier_keys`), an unknown timing, frames not
        finite or ``end_frame`` not after ``start_frame``.
    """
    if isinstance(timing, str):
        timing = timing_from_text(timing)
    if not isinstance(timing, DistanceFunction):
        raise InvalidParameterError(
            f"`timing` must be a DistanceFunction or its name (e.g. 'sine'), got {type(timing).__name__}.", "timing"
        )
    start = real_number(start_frame, "start_frame")
    end = real_number(end_frame, "end_frame")
    if not end > start:
        raise InvalidParameterError(
            f"`end_frame` ({end:g}) must be after `start_frame` ({start:g}).", "end_frame"
        )
    f = parameters(sample_frames, "sample_frames")
    curve = PoseCurve(frames, values, family, ends, key_params)
    with np.errstate(over="ignore", invalid="ignore"):
        tau = np.clip((f - start) / (end - start), 0.0, 1.0)
    s = np.clip(np.asarray(timing.value(tau), dtype=np.float64), 0.0, 1.0)
    return curve.at_fraction(s)
