"""A path on a surface as points on it, with the surface's normal under each point.

Every method of :mod:`.route` returns a :class:`SurfaceWalk`: the points (the ends, and
every point where the path meets an edge or a vertex of the mesh, or samples of a
parametric surface), how each point is made of mesh vertices (its *support*), and the
surface normal there -- interpolated from the vertex normals across faces, so that an
object riding the path (or lifted above it by an offset) turns smoothly from face to
face instead of snapping at each edge.
"""

from __future__ import annotations

import dataclasses

import numpy as np
from numpy.typing import NDArray

from ..checks import real_number
from ..messages import Message
from .mesh import TriangleMesh

Array = NDArray[np.float64]

#: One point as a weighted sum of mesh vertices: (vertex ids, weights summing to 1).
Support = tuple[tuple[int, ...], tuple[float, ...]]


@dataclasses.dataclass
class SurfaceWalk:
    """A path on a surface.

    Attributes
    ----------
    points : ndarray, shape (k, 3)
        World space, scene units; consecutive points distinct.
    normals : ndarray, shape (k, 3)
        Unit surface normal at each point (interpolated across faces).
    length : float
        Length of the polyline through ``points``, scene units.
    messages : list of Message
        What the method noticed (a walk that stopped early, a path that did not settle).
    support : list of Support
        Each point as a weighted sum of mesh vertices (a vertex, the two ends of an edge,
        a face's corners); empty for a path on a parametric surface.
    stop : str or None
        Why a walk that has no set end stopped (``descent``): ``"minimum"``,
        ``"boundary"`` or ``"length"``; None for a path between two ends.
    """

    points: Array
    normals: Array
    length: float
    messages: list[Message]
    support: list[Support] = dataclasses.field(default_factory=list)
    stop: str | None = None

    def lifted(self, height: float) -> Array:
        """The points moved ``height`` (scene units) along the surface normal: shape (k, 3)."""
        h = real_number(height, "offset")
        return self.points + h * self.normals


def normals_of(mesh: TriangleMesh, support: list[Support]) -> Array:
    """Unit normals, shape (k, 3), at points given by their support on ``mesh``.

    The vertex normals weighted as the point is; where they cancel (a knife edge), the
    normal of the face with the largest weight's vertex is used instead.
    """
    vn = mesh.vertex_normals
    out = np.zeros((len(support), 3))
    for i, (ids, weights) in enumerate(support):
        out[i] = np.asarray(weights) @ vn[list(ids)]
    length = np.linalg.norm(out, axis=1)
    weak = length < 1e-9
    if weak.any():
        fallback = np.asarray([vn[s[0][int(np.argmax(s[1]))]] for s, w in zip(support, weak) if w])
        out[weak] = fallback
        length[weak] = np.linalg.norm(fallback, axis=1)
    return out / np.where(length > 0, length, 1.0)[:, None]


def polyline_length(points: Array) -> float:
    """Length of the polyline through ``points`` (k, 3), scene units."""
    return float(np.linalg.norm(np.diff(points, axis=0), axis=1).sum()) if len(points) > 1 else 0.0


def walk_from_support(mesh: TriangleMesh, support: list[Support], messages: list[Message],
                      stop: str | None = None) -> SurfaceWalk:
    """A walk through points given by their support, repeated points dropped."""
    v = mesh.vertices
    pts = np.array([np.asarray(w) @ v[list(ids)] for ids, w in support]) if support else np.zeros((0, 3))
    keep = np.ones(len(pts), dtype=bool)
    if len(pts) > 1:
        keep[1:] = np.linalg.norm(np.diff(pts, axis=0), axis=1) > 1e-12 * mesh.size
    pts = pts[keep]
    kept = [s for s, k in zip(support, keep) if k]
    return SurfaceWalk(pts, normals_of(mesh, kept), polyline_length(pts), messages, kept, stop)


__all__ = ["Support", "SurfaceWalk", "normals_of", "polyline_length", "walk_from_support"]
