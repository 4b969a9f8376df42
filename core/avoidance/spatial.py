"""A uniform grid over footprints, so that a segment is tested only against those near it.

Footprints (rounded convex polygons: padded vertices, counts, radii ``rho``) are binned
by a centre ``c`` with a bounding radius ``R`` (``c`` to the farthest vertex), so that
each footprint lies within ``R + rho`` (its *reach*) of its centre.  The cells are
squares of side ``h >= 1.16 * max reach``: a footprint that meets a segment has its
centre within ``reach`` of some point of it, hence within ``sqrt(reach^2 + (h/2)^2) <= h``
of one of the segment's points spaced ``h`` apart, hence in the 3 x 3 cells around that
point's cell.  Each cell lists every footprint of the 3 x 3 cells around it, so one
look-up a point gives every footprint that can reach it.

:meth:`FootprintGrid.segments_clear` walks each segment from both ends inwards, in
rounds of 1, 2, 4, ... points, every segment at once, and drops a segment as soon as a
footprint blocks it: in a crowded field most candidate segments are blocked a few points
from an end, while the ones that are free cost a number of rounds that grows only with
the logarithm of their length.  The distances are exact (:mod:`.geometry2d`); the grid
only decides which footprints to measure.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from . import geometry2d as g2

Array = NDArray[np.float64]
Mask = NDArray[np.bool_]
Index = NDArray[np.intp]

#: Points of each segment tested in the first round of :meth:`FootprintGrid.segments_clear`,
#: and the growth of the rounds: few rounds (each costs a fixed overhead of array calls),
#: while a segment blocked near an end is dropped early.
FIRST_ROUND, ROUND_GROWTH = 4, 4
#: The cell side over the largest reach: above 2 / sqrt(3) = 1.1547 (see the module's docstring).
CELL_OVER_REACH = 1.16


class FootprintGrid:
    """Footprints binned on a uniform grid.

    Parameters
    ----------
    verts : ndarray, shape (n, K, 2)
        Convex ccw polygons, padded to ``K`` vertices (the last one repeated).
    count : ndarray, shape (n,)
        Their true vertex counts.
    rho : ndarray, shape (n,)
        Their rounding radii (scene units).
    centre : ndarray, shape (n, 2)
        A centre of each polygon, and ``bound`` (n,) the distance from it to its farthest
        vertex.
    """

    def __init__(self, verts: Array, count: Array, rho: Array, centre: Array, bound: Array) -> None:
        self.verts, self.count, self.rho = verts, count, rho
        self.centre, self.bound = centre, bound
        n = len(rho)
        self.n = n
        if not n:
            return
        # the radius of a disc about the centre inside each polygon (0 for a point or a
        # segment): a segment that comes within rho + inner of the centre meets the footprint
        inner = g2.point_segment(centre[:, None], verts, np.roll(verts, -1, axis=1)).min(axis=1)
        self.inner = np.where(count >= 3, inner, 0.0)
        reach = bound + rho
        lo, hi = centre.min(axis=0), centre.max(axis=0)
        # about four cells a footprint in an even field, never fewer than the reach allows
        h = max(CELL_OVER_REACH * float(reach.max()), float((hi - lo).max()) / max(np.sqrt(4.0 * n), 1.0), 1e-300)
        self.h = h
        self.origin = lo - h
        self.dims = np.floor((hi - self.origin) / h).astype(np.intp) + 2
        cell = np.floor((centre - self.origin) / h).astype(np.intp)
        # every footprint listed in the 9 cells around its own
        offsets = np.array([(dx, dy) for dx in (-1, 0, 1) for dy in (-1, 0, 1)], np.intp)
        around = np.clip(cell[:, None, :] + offsets[None], 0, self.dims - 1)  # (n, 9, 2)
        flat = (around[..., 0] * self.dims[1] + around[..., 1]).ravel()
        owner = np.repeat(np.arange(n), 9)
        order = np.lexsort((owner, flat))  # by cell, then footprint: deterministic
        flat, owner = flat[order], owner[order]
        n_cells = int(self.dims[0] * self.dims[1])
        per = np.bincount(flat, minlength=n_cells)
        rank = np.arange(len(flat)) - np.repeat(np.cumsum(per) - per, per)
        self.table = np.full((n_cells, max(int(per.max()), 1)), -1, np.intp)
        self.table[flat, rank] = owner

    def _cells(self, q: Array) -> Index:
        """Flat cell index of points (p, 2), clipped to the grid (a point off the grid gets a
        border cell, whose list holds every footprint that can reach it and maybe more)."""
        c = np.clip(np.floor((q - self.origin) / self.h).astype(np.intp), 0, self.dims - 1)
        return c[:, 0] * self.dims[1] + c[:, 1]

    def near_points(self, q: Array) -> tuple[Index, Index]:
        """Pairs (point index, footprint index) of every footprint that can reach each of the
        points ``q`` (p, 2) within its reach (and some that cannot)."""
        cand = self.table[self._cells(q)]
        pi, k = np.nonzero(cand >= 0)
        return pi, cand[pi, k]

    def segments_clear(self, p0: Array, p1: Array, tol: float, skip: tuple[Index, ...] = ()) -> Mask:
        """Whether each segment ``p0 p1`` (s, 2) stays at least ``rho - tol`` from every
        footprint (exact distances), bool (s,).  ``skip``: arrays (s,) of footprints not to
        test for each segment (-1 for none), those the caller knows the segment keeps
        their distance from."""
        s = len(p0)
        out = np.ones(s, bool)
        if not self.n or not s:
            return out
        d01 = p1 - p0
        samples = np.ceil(np.linalg.norm(d01, axis=-1) / self.h).astype(np.intp) + 1
        active = np.arange(s)
        first, size = 0, FIRST_ROUND
        while len(active):
            m = samples[active]
            active, m = active[m > first], m[m > first]
            if not len(active):
                break
            # the points first .. first + size - 1 of each segment's walk, from both ends inwards
            take = np.minimum(m - first, size)
            seg = np.repeat(active, take)
            k = first + np.arange(len(seg)) - np.repeat(np.cumsum(take) - take, take)
            mk = samples[seg]
            j = np.where(k % 2 == 0, k // 2, mk - 1 - k // 2)
            t = j / np.maximum(mk - 1, 1)
            q = p0[seg] + t[:, None] * d01[seg]
            pi, fi = self.near_points(q)
            si = seg[pi]
            if size > 1 and len(si):  # neighbouring points find the same footprints
                key = np.unique(si * self.n + fi)
                si, fi = key // self.n, key % self.n
            for known in skip:
                keep = fi != known[si]
                si, fi = si[keep], fi[keep]
            # the distance to the centre bounds the one to the polygon both ways: the exact
            # distance only where these bounds do not decide
            dc = g2.point_segment(self.centre[fi], p0[si], p1[si])
            rho = self.rho[fi]
            blocked = np.maximum(dc - self.inner[fi], 0.0) < rho - tol  # the exact distance is no more
            close = np.flatnonzero(~blocked & (dc - self.bound[fi] < rho))
            exact = g2.segment_shape(p0[si[close]], p1[si[close]], self.verts[fi[close]], self.count[fi[close]])
            blocked[close] = exact < rho[close] - tol
            out[si[blocked]] = False
            active = active[out[active]]
            first += size
            size *= ROUND_GROWTH
        return out

    def near_discs(self, c: Array, r: float) -> Index:
        """Indices of the footprints that come within ``r`` of the point ``c`` (2,): those whose
        centre is within ``r + reach`` (exact for the bound, ascending)."""
        if not self.n:
            return np.zeros(0, np.intp)
        d = np.linalg.norm(self.centre - c, axis=-1)
        return np.flatnonzero(d < r + self.bound + self.rho)
