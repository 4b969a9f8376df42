"""Points onto a mesh: the nearest point of its surface, its face and barycentric place.

The nearest point of a triangle is found by the region test of Ericson (*Real-Time
Collision Detection*, 5.1.5), for every face at once; the nearest face wins.  An end of
a surface path given off the surface (an object standing on a terrain) is snapped this
way, and the distance is reported.
"""

from __future__ import annotations

import dataclasses

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..checks import float_array
from ..errors import PathError
from .mesh import TriangleMesh

Array = NDArray[np.float64]


@dataclasses.dataclass(frozen=True)
class SurfacePoint:
    """A point on a mesh.

    Attributes
    ----------
    face : int
    barycentric : ndarray, shape (3,)
        Weights of the face's corners (non-negative, summing to 1).
    position : ndarray, shape (3,)
    distance : float
        How far the point asked for was from the surface (0 for a point on it).
    """

    face: int
    barycentric: Array
    position: Array
    distance: float


def closest_on_triangles(p: Array, a: Array, b: Array, c: Array) -> tuple[Array, Array]:
    """The nearest point to ``p`` (3,) of each triangle ``(a, b, c)`` (m, 3) each, and
    its barycentric coordinates: shapes (m, 3) and (m, 3)."""
    ab, ac, ap = b - a, c - a, p - a
    d1, d2 = np.einsum("ij,ij->i", ab, ap), np.einsum("ij,ij->i", ac, ap)
    bp = p - b
    d3, d4 = np.einsum("ij,ij->i", ab, bp), np.einsum("ij,ij->i", ac, bp)
    cp = p - c
    d5, d6 = np.einsum("ij,ij->i", ab, cp), np.einsum("ij,ij->i", ac, cp)
    va, vb, vc = d3 * d6 - d5 * d4, d5 * d2 - d1 * d6, d1 * d4 - d3 * d2
    m = len(a)
    bary = np.zeros((m, 3))
    done = np.zeros(m, dtype=bool)

    def take(mask: NDArray[np.bool_], w: Array) -> None:
        nonlocal done
        mask = mask & ~done
        bary[mask] = w[mask]
        done |= mask

    one, zero = np.ones(m), np.zeros(m)
    take((d1 <= 0) & (d2 <= 0), np.column_stack([one, zero, zero]))  # corner a
    take((d3 >= 0) & (d4 <= d3), np.column_stack([zero, one, zero]))  # corner b
    take((d6 >= 0) & (d5 <= d6), np.column_stack([zero, zero, one]))  # corner c
    with np.errstate(divide="ignore", invalid="ignore"):
        v = d1 / (d1 - d3)
        take((vc <= 0) & (d1 >= 0) & (d3 <= 0), np.column_stack([1 - v, v, zero]))  # edge ab
        w = d2 / (d2 - d6)
        take((vb <= 0) & (d2 >= 0) & (d6 <= 0), np.column_stack([1 - w, zero, w]))  # edge ac
        u = (d4 - d3) / ((d4 - d3) + (d5 - d6))
        take((va <= 0) & (d4 - d3 >= 0) & (d5 - d6 >= 0), np.column_stack([zero, 1 - u, u]))  # edge bc
        denom = va + vb + vc
        vv, ww = vb / denom, vc / denom
    inside = np.column_stack([1 - vv - ww, vv, ww])
    take(np.ones(m, dtype=bool), inside)
    point = bary[:, :1] * a + bary[:, 1:2] * b + bary[:, 2:] * c
    return point, bary


def locate(mesh: TriangleMesh, point: ArrayLike, name: str = "point") -> SurfacePoint:
    """The nearest point of the mesh's surface to ``point`` (3,).

    Raises
    ------
    PathError
        A point that is not three finite numbers.
    """
    p = float_array(point, name)
    if p.shape != (3,) or not np.isfinite(p).all():
        raise PathError(f"`{name}` must be three finite numbers (x, y, z), got {np.asarray(point).tolist()}.", name)
    v, f = mesh.vertices, mesh.faces
    # The nearest corner bounds the distance to the surface; only faces whose boxes come
    # that close can hold a nearer point (a few, where the full test over every face would
    # cost tens of milliseconds on a large mesh).
    used = mesh.used_vertices
    bound = float(np.sqrt(((v[used] - p) ** 2).sum(axis=1).min())) * (1.0 + 1e-9) + 1e-300
    lo, hi = mesh.face_boxes
    candidates = np.flatnonzero(((lo - bound) <= p).all(axis=1) & (p <= (hi + bound)).all(axis=1))
    if candidates.size == 0:
        candidates = np.arange(len(f))
    fc = f[candidates]
    near, bary = closest_on_triangles(p, v[fc[:, 0]], v[fc[:, 1]], v[fc[:, 2]])
    d = np.linalg.norm(near - p, axis=1)
    k = int(np.argmin(d))
    w = np.clip(bary[k], 0.0, 1.0)
    return SurfacePoint(int(candidates[k]), w / w.sum(), near[k], float(d[k]))


#: How far an end on an edge or a vertex is moved into its face, as a fraction of the
#: face's size: the methods then start strictly inside a face (no zero-length edges when
#: the geodesic inserts the end as a vertex; the plane cut crosses the face for sure).
INSIDE = 1e-9


def inside(mesh: TriangleMesh, at: SurfacePoint) -> SurfacePoint:
    """``at`` moved into the interior of its face by :data:`INSIDE` if it lies on an edge
    or a corner (a point already inside is returned as it is)."""
    w = at.barycentric
    if w.min() > INSIDE:
        return at
    w = (1.0 - 3.0 * INSIDE) * w + INSIDE
    w = w / w.sum()
    position = w @ mesh.vertices[mesh.faces[at.face]]
    return SurfacePoint(at.face, w, position, at.distance)


__all__ = ["INSIDE", "SurfacePoint", "closest_on_triangles", "inside", "locate"]
