"""The inverse u(s): root finders, and a certified interpolant that makes it fast.

Root finders solve ``s(u) - s = 0`` inside the table interval that brackets the
root, vectorised over all queries:

- ``newton``: ``u <- u - (s(u) - s) / s'(u)``, kept inside the bracket;
- ``secant``: the secant through the last two iterates, kept inside the bracket;
- ``bisection``: halve the bracket;
- ``hybrid``: Newton, with a bisection step whenever Newton would leave the bracket
  or the speed is zero (a handle on its knot, a cusp) -- it never divides by zero.

:class:`InverseInterpolant` tabulates ``u(s)`` on cells of equal arc length (split at
segment joints, where ``u(s)`` has kinks) with quintic Hermite pieces built from
``u``, ``du/ds = 1/|P'|`` and ``d2u/ds2 = -(P'.P'')/|P'|^4``, and certifies every
cell by checking its midpoints against the accurate ``s(u)``.  A query in a certified
cell costs a dozen array operations and no search; a query in an uncertified cell
(near a zero speed) goes to the hybrid root finder.

Derivatives come from the pieces in their own frames (:mod:`.frames`).  Neither the
root finders nor the certificate ask for less than the rounding of ``s(u)`` itself
(:data:`S_ROUNDING` of the length): a residual that small is noise, and asking for
less would only spend iterations (or halve cells) on it.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from ..errors import InvalidParameterError
from .frames import EPS
from .measure import Measure

INVERSE_METHODS = ("hybrid", "newton", "secant", "bisection")
#: Rounding of a computed ``s(u) - s`` relative to the length: the table entry, the
#: integral from its knot and the query ``s`` are each rounded to about an epsilon.
S_ROUNDING = 4 * EPS


def solve(measure: Measure, s: NDArray[np.float64], method: str, abs_tol: float, max_iterations: int = 100) -> NDArray[np.float64]:
    """``u`` with ``measure.s_of_u(u) = s`` to ``abs_tol``, by the named root finder.

    Parameters
    ----------
    s : ndarray, shape (N,)
        Arc lengths, already clamped to ``[0, length]``.
    abs_tol : float
        Residual ``|s(u) - s|`` accepted; never less than :data:`S_ROUNDING` of the
        length (the residual's own rounding).
    """
    if method not in INVERSE_METHODS:
        raise InvalidParameterError(f"`inverse` must be one of {', '.join(INVERSE_METHODS)}, got {method!r}.", "inverse")
    abs_tol = max(abs_tol, S_ROUNDING * measure.length)
    S, K = measure.cumulative, measure.knots
    j = measure.interval_of_s(s)
    lo, hi = K[j].copy(), K[j + 1].copy()
    span = S[j + 1] - S[j]
    frac = np.divide(s - S[j], span, out=np.zeros_like(s), where=span > 0)
    u = lo + frac * (hi - lo)
    prev_u, prev_f = lo.copy(), S[j] - s  # the secant's second point: the bracket's start
    active = np.arange(s.size)
    for _ in range(max_iterations):
        ja, ua = j[active], u[active]
        f = measure.s_in_interval(ja, ua) - s[active]
        lo_a = np.where(f < 0, ua, lo[active])
        hi_a = np.where(f > 0, ua, hi[active])
        lo[active], hi[active] = lo_a, hi_a
        converged = (np.abs(f) <= abs_tol) | (hi_a - lo_a <= 4e-16 * (1.0 + np.abs(ua)))
        mid = 0.5 * (lo_a + hi_a)
        if method == "bisection":
            step = mid
        else:
            if method == "secant":
                denom = f - prev_f[active]
                with np.errstate(divide="ignore", invalid="ignore"):
                    cand = ua - f * (ua - prev_u[active]) / denom
                usable = denom != 0
            else:
                d = measure.ds_du(ja, ua)
                with np.errstate(divide="ignore", invalid="ignore"):
                    cand = ua - f / d
                usable = d > 0
            inside = usable & (cand > lo_a) & (cand < hi_a)
            if method == "hybrid":
                step = np.where(inside, cand, mid)
            else:
                # Plain Newton / secant: clamp to the bracket, but never stall on it.
                step = np.where(inside, cand, np.where(usable, np.clip(cand, lo_a, hi_a), mid))
                step = np.where((step == lo_a) | (step == hi_a), mid, step)
        prev_u[active], prev_f[active] = ua, f
        u[active] = np.where(converged, ua, step)
        active = active[~converged]
        if active.size == 0:
            break
    return u


class InverseInterpolant:
    """Certified quintic interpolant of u(s).

    Cells start as equal arc lengths (and every segment joint, where ``u(s)`` has a
    kink); a cell whose quintic misses ``s`` by more than the tolerance at its check
    points is halved, up to ``max_depth`` times.  A cell that touches a zero speed
    (``du/ds`` infinite) is never certified: its queries go to the hybrid root finder,
    which is exact there, only slower.

    Parameters
    ----------
    measure : Measure
        An accurate measure (its ``s_of_u`` is the reference cells are checked against).
    tolerance : float
        Relative: every certified cell reproduces ``s`` to ``tolerance * length`` (or
        to the rounding of ``s(u)``, :data:`S_ROUNDING` of the length, if that is
        larger).
    max_depth : int
        A starting cell is halved at most this many times.
    """

    def __init__(self, measure: Measure, tolerance: float, max_depth: int = 12) -> None:
        self.measure = measure
        path = measure.path
        length = measure.length
        self.abs_tol = abs_tol = tolerance * length
        # What a check may miss by: half the tolerance, or the check's own rounding.
        self._accept = max(0.5 * abs_tol, S_ROUNDING * length)
        m = path.n_segments
        joint_s = measure.s_of_u(np.arange(m + 1, dtype=np.float64))
        # Two cells per segment to start with (and every joint a break); cells that
        # fail their check are halved, and only the new halves are fitted and checked.
        grid = np.linspace(0.0, length, 2 * m + 17)
        breaks = np.unique(np.concatenate([grid, joint_s]))
        u = solve(measure, breaks, "hybrid", 0.02 * abs_tol)
        at_joint = np.isin(breaks, joint_s)
        u[at_joint] = np.round(u[at_joint])  # joints exactly: each cell lies in one piece
        s0, s1, u0, u1 = breaks[:-1], breaks[1:], u[:-1], u[1:]
        keep = s1 > s0
        s0, s1, u0, u1 = s0[keep], s1[keep], u0[keep], u1[keep]
        coeffs, smooth = self._fit(s0, s1, u0, u1)
        ok = smooth & (self._check(coeffs, s0, s1) <= self._accept)
        for _ in range(max_depth):
            split = np.flatnonzero(~ok & smooth)
            if not split.size:
                break
            mid = 0.5 * (s0[split] + s1[split])
            um = solve(measure, mid, "hybrid", 0.02 * abs_tol)
            n0, n1 = np.concatenate([s0[split], mid]), np.concatenate([mid, s1[split]])
            v0, v1 = np.concatenate([u0[split], um]), np.concatenate([um, u1[split]])
            c_new, sm_new = self._fit(n0, n1, v0, v1)
            ok_new = sm_new & (self._check(c_new, n0, n1) <= self._accept)
            stay = np.ones(len(s0), dtype=bool)
            stay[split] = False
            s0, s1 = np.concatenate([s0[stay], n0]), np.concatenate([s1[stay], n1])
            u0, u1 = np.concatenate([u0[stay], v0]), np.concatenate([u1[stay], v1])
            coeffs = np.concatenate([coeffs[:, stay], c_new], axis=1)
            smooth, ok = np.concatenate([smooth[stay], sm_new]), np.concatenate([ok[stay], ok_new])
            order = np.argsort(s0, kind="stable")
            s0, s1, u0, u1 = s0[order], s1[order], u0[order], u1[order]
            coeffs, smooth, ok = coeffs[:, order], smooth[order], ok[order]
        self.breaks = np.concatenate([s0, s1[-1:]])
        self.coeffs = coeffs
        self.certified = ok
        self._all_certified = bool(ok.all())
        self._inv_width = 1.0 / (s1 - s0)
        # Lookup without a search: equal-width buckets, each knowing its first cell.
        self._buckets = len(s0)
        self._bucket_scale = self._buckets / length
        starts = np.arange(self._buckets) / self._bucket_scale
        self._first = np.clip(np.searchsorted(self.breaks, starts, side="right") - 1, 0, len(s0) - 1)

    def _check(self, coeffs: NDArray[np.float64], s0: NDArray[np.float64], s1: NDArray[np.float64]) -> NDArray[np.float64]:
        """Largest |s(u_quintic(s)) - s| over three points of every cell."""
        m = self.measure.path.n_segments
        idx = np.arange(len(s0))
        err = np.zeros(len(idx))
        for x in (0.25, 0.5, 0.75):
            sx = s0 + x * (s1 - s0)
            ux = self._horner(coeffs, idx, np.full(len(idx), x))
            err = np.maximum(err, np.abs(self.measure.s_of_u(np.clip(ux, 0, m)) - sx))
        return np.where(np.isfinite(err), err, np.inf)

    def _fit(
        self, s0: NDArray[np.float64], s1: NDArray[np.float64], u0: NDArray[np.float64], u1: NDArray[np.float64]
    ) -> tuple[NDArray[np.float64], NDArray[np.bool_]]:
        """Quintic Hermite coefficients of u(s) on cells [s0, s1], and which are smooth."""
        frame = self.measure.frame
        m = frame.n_segments
        # Right-hand derivatives at cell starts, left-hand ones at cell ends.
        seg0 = np.minimum(np.floor(u0).astype(np.intp), m - 1)
        seg1 = np.clip(np.ceil(u1).astype(np.intp) - 1, 0, m - 1)

        def derivatives(seg: NDArray[np.intp], t: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
            d1 = frame.derivative(seg, t, 1)
            d2 = frame.derivative(seg, t, 2)
            speed = np.linalg.norm(d1, axis=1)
            with np.errstate(divide="ignore", invalid="ignore"):
                return 1.0 / speed, -np.einsum("ij,ij->i", d1, d2) / speed**4, speed

        up0, upp0, sp0 = derivatives(seg0, u0 - seg0)
        up1, upp1, sp1 = derivatives(seg1, u1 - seg1)
        w = s1 - s0
        with np.errstate(invalid="ignore", over="ignore"):
            a0, a1, a2 = u0, up0 * w, upp0 * w * w / 2
            r0 = u1 - (a0 + a1 + a2)
            r1 = up1 * w - (a1 + 2 * a2)
            r2 = upp1 * w * w - 2 * a2
            coeffs = np.stack([a0, a1, a2, 10 * r0 - 4 * r1 + r2 / 2, -15 * r0 + 7 * r1 - r2, 6 * r0 - 3 * r1 + r2 / 2])
        # A (near) zero speed at either end makes u(s) singular there: not certifiable.
        scale = self.measure.length
        smooth = (sp0 > 1e-9 * scale) & (sp1 > 1e-9 * scale) & np.isfinite(coeffs).all(axis=0)
        coeffs[:, ~smooth] = 0.0
        return coeffs, smooth

    @staticmethod
    def _horner(coeffs: NDArray[np.float64], cell: NDArray[np.intp], x: NDArray[np.float64]) -> NDArray[np.float64]:
        out = coeffs[5].take(cell)
        for k in (4, 3, 2, 1, 0):
            out *= x
            out += coeffs[k].take(cell)
        return out

    def __call__(self, s: NDArray[np.float64]) -> NDArray[np.float64]:
        """u at arc lengths ``s`` (clamped, shape (N,))."""
        b = self.breaks
        c = (s * self._bucket_scale).astype(np.intp)
        np.minimum(c, self._buckets - 1, out=c)
        k = self._first.take(c)
        # Step right to the cell that holds s: one step for most queries; more only in
        # buckets where cells were refined, and only those queries keep stepping.
        last = len(b) - 2
        move = (s >= b.take(np.minimum(k + 1, last + 1))) & (k < last)
        idx = np.flatnonzero(move)
        while idx.size:
            k[idx] += 1
            ki = k[idx]
            more = (s[idx] >= b.take(np.minimum(ki + 1, last + 1))) & (ki < last)
            idx = idx[more]
        x = (s - b.take(k)) * self._inv_width.take(k)
        u = self._horner(self.coeffs, k, x)
        np.clip(u, 0.0, float(self.measure.path.n_segments), out=u)
        if not self._all_certified:
            bad = ~self.certified.take(k)
            if bad.any():
                u[bad] = solve(self.measure, s[bad], "hybrid", 0.05 * self.abs_tol)
        return u
