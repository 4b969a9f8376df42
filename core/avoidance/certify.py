"""Bézier form of a line-and-arc route, and a certificate of its clearance.

Arcs become cubic Bézier pieces of at most 90° with the usual handles
``(4/3) tan(phi/4) R``: each such cubic meets its circle at both ends with the circle's
tangent there (so the chain stays G1 where lines and arcs meet) and stays just outside
the circle between (by at most 2.7e-4 R for 90°).

The certificate bounds the clearance along the **whole curve**, not at samples: a cubic
lies in the convex hull of its control points, and every point of that hull is within
``e`` of the chord ``P0P3`` (``e`` the larger distance of ``P1``, ``P2`` from the chord),
so its distance to a footprint is at least the chord's exact distance minus ``e``.
Pieces whose bound is not yet non-negative are halved (de Casteljau) and bounded again;
halving an arc divides ``e`` by about 4, and the route was planned around footprints
grown by a small margin, so the bound settles above zero in a few halvings.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..paths.bezier import halves
from . import geometry2d as g2
from .ground import Piece

Array = NDArray[np.float64]

#: Halvings after which a piece that still has no certificate is reported as failing.
MAX_DEPTH = 24


def bezier_controls(pieces: list[Piece]) -> Array:
    """Cubic Bézier control points of the route, shape (m, 4, 2)."""
    out: list[Array] = []
    for p in pieces:
        if p.circle < 0:
            a, b = p.start, p.end
            out.append(np.stack([a, a + (b - a) / 3, a + 2 * (b - a) / 3, b]))
            continue
        assert p.centre is not None
        n = max(1, int(np.ceil(abs(p.turn) / (np.pi / 2) - 1e-12)))
        phi = p.turn / n
        k = 4.0 / 3.0 * np.tan(phi / 4) * p.radius
        for i in range(n):
            a0, a1 = p.angle0 + i * phi, p.angle0 + (i + 1) * phi
            e0, e1 = np.array([np.cos(a0), np.sin(a0)]), np.array([np.cos(a1), np.sin(a1)])
            t0, t1 = np.array([-e0[1], e0[0]]), np.array([-e1[1], e1[0]])
            q0 = p.start if i == 0 else p.centre + p.radius * e0  # the joints exactly where the lines end
            q3 = p.end if i == n - 1 else p.centre + p.radius * e1
            out.append(np.stack([q0, q0 + k * t0, q3 - k * t1, q3]))
    return np.array(out).reshape(-1, 4, 2)


@dataclass(frozen=True)
class Certificate:
    """A proven lower bound of the margin along the whole curve.

    Attributes
    ----------
    margin : float
        A lower bound of ``distance(curve, polygon) - rho`` over the whole curve and
        every footprint (scene units); the clearance holds where it is >= 0.
    where : ndarray, shape (2,)
        A point of the curve where the bound is reached (the middle of that piece).
    obstacle : int
        The footprint's index, -1 when there are none.
    pieces : int
        The number of sub-pieces the proof needed.
    """

    margin: float
    where: Array
    obstacle: int
    pieces: int


def certify(ctrl: Array, verts: Array, count: Array, rho: Array) -> Certificate:
    """Certify that the cubics ``ctrl`` (m, 4, 2) keep ``rho`` from every polygon.

    verts (o, K, 2) padded polygons, count (o,), rho (o,) the footprints' radii.

    A pair (piece, footprint) whose bounding discs (the piece's control points' and the
    footprint's, radius included) are more than the largest ``rho`` apart is bounded by
    the discs' gap alone, which is a proof too: far from the route (most of a large
    field) nothing is measured.
    """
    if not len(rho):
        return Certificate(np.inf, ctrl[0, 0], -1, len(ctrl))
    pc = ctrl.mean(axis=1)
    pr = np.linalg.norm(ctrl - pc[:, None], axis=-1).max(axis=1)
    n = count.astype(np.intp)
    real = np.arange(verts.shape[1])[None, :] < n[:, None]
    fc = (verts * real[..., None]).sum(axis=1) / n[:, None]
    fr = np.where(real, np.linalg.norm(verts - fc[:, None], axis=-1), 0.0).max(axis=1)
    gap = np.linalg.norm(pc[:, None] - fc[None], axis=-1) - pr[:, None] - fr[None] - rho[None]  # (m, o)
    near = gap < float(rho.max())
    best = (np.inf, ctrl[0, 0], -1)
    n_pieces = int((~near).sum())
    if n_pieces:
        pj, oj = np.unravel_index(int(np.argmin(np.where(near, np.inf, gap))), gap.shape)
        best = (float(gap[pj, oj]), (ctrl[pj, 0] + ctrl[pj, 3]) / 2, int(oj))
    pi, oi = np.nonzero(near)
    work = ctrl[pi]
    for depth in range(MAX_DEPTH + 1):
        if not len(work):
            break
        e = np.maximum(g2.point_segment(work[:, 1], work[:, 0], work[:, 3]),
                       g2.point_segment(work[:, 2], work[:, 0], work[:, 3]))
        d = g2.segment_polygon(work[:, 0], work[:, 3], verts[oi], count[oi])
        lb = d - e - rho[oi]
        # a point of the curve itself (a piece's end) inside a footprint: a real breach,
        # whose depth is known exactly; no halving can prove otherwise
        ends = np.minimum(g2.segment_polygon(work[:, 0], work[:, 0], verts[oi], count[oi]),
                          g2.segment_polygon(work[:, 3], work[:, 3], verts[oi], count[oi])) - rho[oi]
        breach = ends < 0
        lb = np.where(breach, ends, lb)
        ok = lb >= 0
        last = depth == MAX_DEPTH
        settled = ok | breach | last
        if settled.any():
            j = int(np.argmin(np.where(settled, lb, np.inf)))
            if lb[j] < best[0]:
                best = (float(lb[j]), (work[j, 0] + work[j, 3]) / 2, int(oi[j]))
        n_pieces += int(settled.sum())
        work, oi = work[~settled], oi[~settled]
        if not len(work):
            break
        left, right = halves(work)
        work = np.concatenate([left, right])
        oi = np.concatenate([oi, oi])
    return Certificate(best[0], best[1], best[2], n_pieces)
