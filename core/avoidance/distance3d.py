"""Grown obstacles in 3D as arrays, and exact vectorised distances to them.

Every grown obstacle is a **rounded box**: the points within ``rho`` of an oriented box
``B`` (centre ``c``, unit axes as rows ``A``, half sizes ``h``).  A sphere of radius
``R`` grown by ``g`` is the rounded box with ``h = 0`` and ``rho = R + g``; a box grown
by ``g`` is itself with ``rho = g``.  One representation, so one set of exact formulas:

- the signed distance of a point: ``|max(|q| - h, 0)| + min(max(|q| - h), 0) - rho``
  with ``q = A (p - c)`` the point in the box's frame;
- the distance of a segment: the squared distance to ``B`` along the segment is convex
  and piecewise quadratic in the segment's parameter, with pieces split where a
  coordinate crosses ``+-h``; each piece's quadratic is minimised in closed form and the
  smallest of those minima is the exact distance (minus ``rho``);
- a broad phase that pairs queries (boxes around points, segments or curve pieces) with
  the obstacles whose bounding boxes they overlap, through a uniform grid, so large
  fields cost in proportion to what is near.

Every function works on pairs ``(query, obstacle)`` given as index arrays, shape (P,).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from .shapes import Box, Obstacle, Sphere

Array = NDArray[np.float64]
Index = NDArray[np.intp]

#: Below this many obstacles the broad phase tests every pair directly.
DIRECT_UP_TO = 48
#: A query box spanning more grid cells than this is tested against every obstacle.
MAX_CELLS = 216


class GrownShapes:
    """The obstacles grown by ``growth`` as rounded boxes (see the module).

    Attributes
    ----------
    centre : ndarray, shape (M, 3)
    axes : ndarray, shape (M, 3, 3)
        Unit axes as rows.
    half : ndarray, shape (M, 3)
        Half sizes of the inner box (zeros for spheres).
    rho : ndarray, shape (M,)
        The rounding radius: ``R + growth`` for spheres, ``growth`` for boxes.
    extent : ndarray, shape (M, 3)
        Half widths of each grown obstacle's axis-aligned bounding box.
    size : ndarray, shape (M,)
        A length scale of each grown obstacle (its bounding sphere's radius).
    is_box : ndarray of bool, shape (M,)
        Whether the inner box has a size (False: a sphere).
    """

    def __init__(self, obstacles: Sequence[Obstacle], growth: float) -> None:
        m = len(obstacles)
        self.centre = np.zeros((m, 3))
        self.axes = np.tile(np.eye(3), (m, 1, 1))
        self.half = np.zeros((m, 3))
        self.rho = np.zeros(m)
        for i, ob in enumerate(obstacles):
            self.centre[i] = ob.centre
            if isinstance(ob, Sphere):
                self.rho[i] = ob.radius + growth
            else:
                assert isinstance(ob, Box)
                self.axes[i] = ob.axes
                self.half[i] = ob.half_sizes
                self.rho[i] = growth
        self.extent = np.einsum("mij,mi->mj", np.abs(self.axes), self.half) + self.rho[:, None]
        self.size = np.linalg.norm(self.half, axis=1) + self.rho
        self.is_box = self.half.any(axis=1)
        self._grid: tuple[float, NDArray[np.int64], Index, Array, NDArray[np.int64]] | None = None

    def __len__(self) -> int:
        return len(self.rho)

    # -- exact distances ------------------------------------------------------------

    def _local(self, p: Array, o: Index) -> Array:
        return np.einsum("pij,pj->pi", self.axes[o], p - self.centre[o])

    def signed_distance(self, p: Array, o: Index) -> Array:
        """Signed distance of points ``p`` (P, 3) to obstacles ``o`` (P,), negative inside."""
        box = self.is_box[o]
        if not box.any():  # spheres only: the distance to the centre
            return np.linalg.norm(p - self.centre[o], axis=1) - self.rho[o]
        q = np.abs(self._local(p, o)) - self.half[o]
        out = np.linalg.norm(np.maximum(q, 0.0), axis=1)
        return out + np.minimum(q.max(axis=1), 0.0) - self.rho[o]

    def segments_clear(self, a: Array, b: Array, o: Index, extra: Array) -> NDArray[np.bool_]:
        """Whether each segment ``a``-``b`` (P, 3) keeps ``extra`` (P,) from obstacle ``o``
        (P,): exact, through the bounding sphere first (which is the sphere itself for
        spheres), the exact box distance only where that sphere is reached."""
        ab = b - a
        den = np.einsum("ij,ij->i", ab, ab)
        t = np.einsum("ij,ij->i", self.centre[o] - a, ab) / np.where(den > 0, den, 1.0)
        t = np.clip(np.where(den > 0, t, 0.0), 0.0, 1.0)
        bound = np.linalg.norm(a + t[:, None] * ab - self.centre[o], axis=1) - self.size[o]
        ok = bound >= extra
        near = np.flatnonzero(~ok & self.is_box[o])
        if len(near):
            ok[near] = self.segment_distance(a[near], b[near], o[near]) >= extra[near]
        return ok

    def nearest_signed(self, p: Array) -> tuple[Array, Index]:
        """The smallest signed distance of each point (n, 3) to any obstacle, and which
        (-1 and +inf when no obstacle's box is near: within the broad phase's reach)."""
        best = np.full(len(p), np.inf)
        which = np.full(len(p), -1, np.intp)
        if not len(self):
            return best, which
        qi, oi = self.pairs(p, p, pad=float(self.size.max()))
        if len(qi):
            d = self.signed_distance(p[qi], oi)
            order = np.lexsort((oi, d, qi))  # per query, the smallest (ties: lowest index)
            first = np.r_[True, qi[order][1:] != qi[order][:-1]]
            pick = order[first]
            best[qi[pick]], which[qi[pick]] = d[pick], oi[pick]
        return best, which

    def segment_distance(self, a: Array, b: Array, o: Index) -> Array:
        """Exact distance of segments ``a``-``b`` (P, 3) to obstacles ``o`` (P,), minus
        rho (negative when the segment enters the grown obstacle; not a depth)."""
        h = self.half[o]
        la = self._local(a, o)
        d = np.einsum("pij,pj->pi", self.axes[o], b - a)
        with np.errstate(divide="ignore", invalid="ignore"):
            t1 = (h - la) / d
            t2 = (-h - la) / d
        brk = np.concatenate([np.zeros((len(o), 1)), np.ones((len(o), 1)), t1, t2], axis=1)
        brk = np.sort(np.clip(np.nan_to_num(brk, nan=0.0, posinf=1.0, neginf=0.0), 0.0, 1.0), axis=1)
        lo, hi = brk[:, :-1], brk[:, 1:]
        tm = (lo + hi) / 2
        x = la[:, None, :] + tm[..., None] * d[:, None, :]
        s = np.where(x >= 0, 1.0, -1.0)
        act = np.abs(x) > h[:, None, :]
        alpha = s * la[:, None, :] - h[:, None, :]
        beta = s * d[:, None, :]
        num = -(act * alpha * beta).sum(axis=2)
        den = (act * beta * beta).sum(axis=2)
        t = np.clip(np.where(den > 0, num / np.where(den > 0, den, 1.0), tm), lo, hi)
        y = la[:, None, :] + t[..., None] * d[:, None, :]
        dist = np.linalg.norm(np.maximum(np.abs(y) - h[:, None, :], 0.0), axis=2).min(axis=1)
        return dist - self.rho[o]

    def push_out(self, p: Array, o: Index, target: Array) -> Array:
        """Points ``p`` (P, 3) moved along the gradient of the signed distance to obstacle
        ``o`` until it equals ``target`` (P,), where it is smaller; others unchanged."""
        ax = self.axes[o]
        loc = self._local(p, o)
        h = self.half[o]
        q = np.abs(loc) - h
        sd = np.linalg.norm(np.maximum(q, 0.0), axis=1) + np.minimum(q.max(axis=1), 0.0) - self.rho[o]
        lift = target - sd
        move = lift > 0
        if not move.any():
            return p
        closest = np.clip(loc, -h, h)
        v = loc - closest
        nv = np.linalg.norm(v, axis=1)
        k = np.argmax(q, axis=1)
        face = np.zeros_like(loc)
        face[np.arange(len(o)), k] = np.where(loc[np.arange(len(o)), k] >= 0, 1.0, -1.0)
        n_local = np.where((nv > 1e-12)[:, None], v / np.where(nv > 1e-12, nv, 1.0)[:, None], face)
        n = np.einsum("pij,pi->pj", ax, n_local)
        return np.where(move[:, None], p + np.maximum(lift, 0.0)[:, None] * n, p)

    # -- broad phase ----------------------------------------------------------------

    def pairs(self, lo_pts: Array, hi_pts: Array, pad: float = 0.0) -> tuple[Index, Index]:
        """Pairs (query, obstacle) whose boxes overlap.

        A query is the axis-aligned box spanned by ``lo_pts[i]`` and ``hi_pts[i]``
        (any two opposite corners, (n, 3) each; a segment's ends) widened by ``pad``.
        Sorted by query then obstacle; every overlapping pair is there (none is missed).
        """
        lo = np.minimum(lo_pts, hi_pts) - pad
        hi = np.maximum(lo_pts, hi_pts) + pad
        n, m = len(lo), len(self)
        if not n or not m:
            return np.zeros(0, np.intp), np.zeros(0, np.intp)
        olo, ohi = self.centre - self.extent, self.centre + self.extent
        if m <= DIRECT_UP_TO:
            qi, oi = np.repeat(np.arange(n), m), np.tile(np.arange(m), n)
        else:
            cell, okey, oidx, origin, top = self._cells()
            clo = np.clip(np.floor((lo - origin) / cell), -1, top + 1).astype(np.int64)
            chi = np.clip(np.floor((hi - origin) / cell), -1, top + 1).astype(np.int64)
            span = chi - clo + 1
            wide = span.prod(axis=1) > MAX_CELLS
            qs, cs = _expand(clo[~wide], span[~wide])
            qs = np.flatnonzero(~wide)[qs]
            keys = _key(cs)
            a = np.searchsorted(okey, keys, "left")
            k = np.searchsorted(okey, keys, "right") - a
            qi = np.repeat(qs, k)
            oi = oidx[np.repeat(a, k) + np.arange(int(k.sum())) - np.repeat(np.cumsum(k) - k, k)]
            wq = np.flatnonzero(wide)
            qi = np.concatenate([qi, np.repeat(wq, m)])
            oi = np.concatenate([oi, np.tile(np.arange(m), len(wq))])
            u = np.unique(qi.astype(np.int64) * m + oi)
            qi, oi = (u // m).astype(np.intp), (u % m).astype(np.intp)
        keep = ((lo[qi] <= ohi[oi]) & (hi[qi] >= olo[oi])).all(axis=1)
        return qi[keep], oi[keep]

    def _cells(self) -> tuple[float, NDArray[np.int64], Index, Array, NDArray[np.int64]]:
        if self._grid is None:
            cell = float(max(2 * np.median(self.extent.max(axis=1)), 1e-9))
            origin = np.floor((self.centre - self.extent).min(axis=0) / cell) * cell
            clo = np.floor((self.centre - self.extent - origin) / cell).astype(np.int64)
            chi = np.floor((self.centre + self.extent - origin) / cell).astype(np.int64)
            os_, cs = _expand(clo, chi - clo + 1)
            keys = _key(cs)
            order = np.argsort(keys, kind="stable")
            self._grid = (cell, keys[order], os_[order], origin, chi.max(axis=0))
        return self._grid


def _expand(lo: NDArray[np.int64], span: NDArray[np.int64]) -> tuple[Index, NDArray[np.int64]]:
    """Every cell of each box of cells: (owner index, cell (k, 3))."""
    count = span.prod(axis=1)
    owner = np.repeat(np.arange(len(lo)), count)
    k = np.arange(int(count.sum())) - np.repeat(np.cumsum(count) - count, count)
    sp = span[owner]
    iz = k % sp[:, 2]
    iy = (k // sp[:, 2]) % sp[:, 1]
    ix = k // (sp[:, 2] * sp[:, 1])
    return owner, lo[owner] + np.stack([ix, iy, iz], axis=1)


def _key(cells: NDArray[np.int64]) -> NDArray[np.int64]:
    # cells are >= -1 from the origin; 2**20 cells a side is far beyond any scene here
    c = cells + 1
    return (c[:, 0] << 42) | (c[:, 1] << 21) | c[:, 2]
