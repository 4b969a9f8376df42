"""Vectorised 2D distances: segments, circular arcs and convex polygons.

Polygons are given padded to a common vertex count ``K`` (the last vertex repeated) with
their true counts ``k``; a repeated vertex adds a zero-length edge, which changes no
distance.  Every function is exact (no sampling).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

Array = NDArray[np.float64]
Mask = NDArray[np.bool_]
TAU = 2.0 * np.pi


def cross(a: Array, b: Array) -> Array:
    """z of the cross product of 2D vectors, (..., 2) x (..., 2) -> (...)."""
    return a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]


def point_segment(p: Array, a: Array, b: Array) -> Array:
    """Distance from points to segments, all (..., 2) broadcast -> (...)."""
    # by components: these run on many small arrays, where einsum's and norm's set-up
    # costs more than the arithmetic
    abx, aby = b[..., 0] - a[..., 0], b[..., 1] - a[..., 1]
    apx, apy = p[..., 0] - a[..., 0], p[..., 1] - a[..., 1]
    den = abx * abx + aby * aby
    t = (apx * abx + apy * aby) / np.where(den > 0, den, 1.0)  # 0 for a point (ab = 0)
    t = np.minimum(np.maximum(t, 0.0), 1.0)
    dx, dy = apx - t * abx, apy - t * aby
    return np.sqrt(dx * dx + dy * dy)


def segment_segment(p0: Array, p1: Array, a: Array, b: Array) -> Array:
    """Distance between segments ``p0p1`` and ``ab`` (..., 2) -> (...), 0 where they cross."""
    d = np.minimum(
        np.minimum(point_segment(p0, a, b), point_segment(p1, a, b)),
        np.minimum(point_segment(a, p0, p1), point_segment(b, p0, p1)),
    )
    o1, o2 = cross(p1 - p0, a - p0), cross(p1 - p0, b - p0)
    o3, o4 = cross(b - a, p0 - a), cross(b - a, p1 - a)
    crossing = (o1 * o2 < 0) & (o3 * o4 < 0)  # touching cases are 0 by the point distances
    return np.where(crossing, 0.0, d)


def inside_polygon(p: Array, verts: Array, count: Array) -> Mask:
    """Whether points lie in convex ccw polygons (boundary included).

    p (..., 2); verts (..., K, 2) padded; count (...) true vertex counts -> bool (...).
    A polygon of one vertex contains nothing (its distance is the vertex's).
    """
    a, b = verts, np.roll(verts, -1, axis=-2)
    # the closing edge of a padded polygon runs from its last real vertex to the first
    inside = (cross(b - a, p[..., None, :] - a) >= 0).all(axis=-1)
    return inside & (count >= 2)


def segment_polygon(p0: Array, p1: Array, verts: Array, count: Array) -> Array:
    """Distance from segments to convex polygons (0 if they meet).

    p0, p1 (..., 2); verts (..., K, 2); count (...) -> (...).
    """
    a, b = verts, np.roll(verts, -1, axis=-2)
    d = segment_segment(p0[..., None, :], p1[..., None, :], a, b).min(axis=-1)
    return np.where(inside_polygon(p0, verts, count), 0.0, d)


def segment_shape(p0: Array, p1: Array, verts: Array, count: Array) -> Array:
    """:func:`segment_polygon` with the one-vertex polygons (discs' centres) done as the
    cheaper point-segment distance.  p0, p1 (s, 2); verts (s, K, 2); count (s,) -> (s,)."""
    d = point_segment(verts[:, 0], p0, p1)
    poly = count > 1
    if poly.any():
        d[poly] = segment_polygon(p0[poly], p1[poly], verts[poly], count[poly])
    return d


def _in_sweep(angle: Array, start: Array, sweep: Array) -> Mask:
    return np.mod(angle - start, TAU) <= sweep


def point_arc(w: Array, c: Array, r: Array, start: Array, sweep: Array) -> Array:
    """Distance from points to ccw arcs ``(c, r, start, sweep)`` (broadcast) -> (...)."""
    v = w - c
    dist_c = np.linalg.norm(v, axis=-1)
    on = _in_sweep(np.arctan2(v[..., 1], v[..., 0]), start, sweep)
    e0 = c + r[..., None] * np.stack([np.cos(start), np.sin(start)], -1)
    end = start + sweep
    e1 = c + r[..., None] * np.stack([np.cos(end), np.sin(end)], -1)
    ends = np.minimum(np.linalg.norm(w - e0, axis=-1), np.linalg.norm(w - e1, axis=-1))
    return np.where(on, np.abs(dist_c - r), ends)


def arc_segment(c: Array, r: Array, start: Array, sweep: Array, a: Array, b: Array) -> Array:
    """Distance between ccw arcs and segments ``ab`` (broadcast) -> (...), 0 where they meet.

    The minimum is at an end of either, or on the line from the centre perpendicular to
    the segment (the only common normal), or 0 where the circle crosses the segment on
    the arc.
    """
    e0 = c + r[..., None] * np.stack([np.cos(start), np.sin(start)], -1)
    end = start + sweep
    e1 = c + r[..., None] * np.stack([np.cos(end), np.sin(end)], -1)
    d = np.minimum(point_segment(e0, a, b), point_segment(e1, a, b))
    d = np.minimum(d, np.minimum(point_arc(a, c, r, start, sweep), point_arc(b, c, r, start, sweep)))
    ab = b - a
    den = np.einsum("...j,...j->...", ab, ab)
    safe = np.where(den > 0, den, 1.0)
    tf = np.einsum("...j,...j->...", c - a, ab) / safe
    foot = a + tf[..., None] * ab
    foot_ok = (den > 0) & (tf >= 0) & (tf <= 1)
    d = np.where(foot_ok, np.minimum(d, point_arc(foot, c, r, start, sweep)), d)
    # crossings of the circle with the segment: |a + t ab - c|^2 = r^2
    h2 = np.einsum("...j,...j->...", foot - c, foot - c)
    disc = r * r - h2
    half = np.sqrt(np.maximum(disc, 0.0) / safe)
    for t in (tf - half, tf + half):
        q = a + t[..., None] * ab
        ang = np.arctan2(q[..., 1] - c[..., 1], q[..., 0] - c[..., 0])
        hit = (den > 0) & (disc >= 0) & (t >= 0) & (t <= 1) & _in_sweep(ang, start, sweep)
        d = np.where(hit, 0.0, d)
    return d


def arc_polygon(c: Array, r: Array, start: Array, sweep: Array, verts: Array, count: Array) -> Array:
    """Distance from ccw arcs to convex polygons (0 if they meet).

    c (..., 2); r, start, sweep (...); verts (..., K, 2); count (...) -> (...).
    """
    a, b = verts, np.roll(verts, -1, axis=-2)
    d = arc_segment(c[..., None, :], r[..., None], start[..., None], sweep[..., None], a, b).min(axis=-1)
    e0 = c + r[..., None] * np.stack([np.cos(start), np.sin(start)], -1)
    return np.where(inside_polygon(e0, verts, count), 0.0, d)
