"""The lecture's plane cut: the path where a plane through both ends meets the surface.

Of the planes through the two ends, the lecture takes the one most perpendicular to
the surface: the one that contains the average of the surface normals at the ends.
Its normal is ``N = (b - a) x (n_a + n_b)``.  The plane cuts every face whose corners
lie on both sides of it along a segment between two of its edges; those segments link
up, face to face across shared edges, into the cut curves.  The path is the shorter of
the two arcs of the cut curve through ``a`` that reach ``b`` (an open cut, ending at
the boundary, may reach it one way only; a cut through ``a`` that never meets ``b`` --
the plane passes ``b`` on another piece of the cut -- is an error saying so).

Every point of the path is on the surface (on an edge, by its parameter) and in the
plane to rounding.  A vertex exactly on the plane is counted on its positive side, so
each crossed face has exactly two crossed edges and the curves never branch.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from ..errors import PathError
from ..messages import Message
from .locate import SurfacePoint
from .mesh import TriangleMesh
from .walk import Support, SurfaceWalk, normals_of, walk_from_support

Array = NDArray[np.float64]


def cut_normal(mesh: TriangleMesh, start: SurfacePoint, end: SurfacePoint) -> Array:
    """The unit normal (3,) of the cutting plane through both ends (see the module)."""
    normals = normals_of(mesh, [_face_support(mesh, start), _face_support(mesh, end)])
    chord = end.position - start.position
    n = np.cross(chord, normals.sum(axis=0))
    size = float(np.linalg.norm(n))
    if size <= 1e-12 * float(np.linalg.norm(chord)) * 2.0:
        raise PathError(
            "The surface normals at the ends are parallel to the segment between them: no plane through both is "
            "perpendicular to the surface there; try the geodesic method.", "method",
        )
    return n / size


def plane_cut(mesh: TriangleMesh, start: SurfacePoint, end: SurfacePoint) -> SurfaceWalk:
    """The shorter arc between the ends of the plane cut through them (see the module).

    Raises
    ------
    PathError
        A cut through ``start`` that does not reach ``end`` (the message says whether it
        closed on itself or ended at the boundary), or a plane that cannot be chosen.
    """
    normal = cut_normal(mesh, start, end)
    d = (mesh.vertices - start.position) @ normal
    positive = d >= 0.0
    fe = mesh.face_edges
    e = mesh.edges
    crossed = positive[e[:, 0]] != positive[e[:, 1]]
    fa, fb = start.face, end.face
    if fa == fb:
        return walk_from_support(mesh, [_face_support(mesh, start), _face_support(mesh, end)], [])
    if crossed[fe[fa]].sum() != 2:
        raise PathError(f"The cutting plane does not pass through the face of `from` on {mesh.name}.", "from")
    arcs: list[list[int]] = []
    closed = False
    for first in (int(x) for x in fe[fa][crossed[fe[fa]]]):
        arc, face, edge = [first], fa, first
        while True:
            f0, f1 = mesh.edge_faces[edge]
            face = int(f1 if f0 == face else f0)
            if face < 0:
                break  # the boundary (or a non-manifold edge)
            if face == fb:
                arcs.append(arc)
                break
            if face == fa:
                closed = True
                break
            nxt = [int(x) for x in fe[face] if crossed[x] and x != edge]
            if len(nxt) != 1:
                break
            edge = nxt[0]
            arc.append(edge)
            if len(arc) > len(e):
                break
    if not arcs:
        how = "closes on itself" if closed else "ends at the boundary"
        raise PathError(
            f"The plane cut through `from` on {mesh.name} {how} without meeting `to`: the plane through the ends "
            "does not join them on the surface; try the geodesic method.", "to",
        )

    def points(arc: list[int]) -> list[Support]:
        out = [_face_support(mesh, start)]
        for k in arc:
            a, b = int(e[k, 0]), int(e[k, 1])
            t = d[a] / (d[a] - d[b])
            out.append(((a, b), (float(1.0 - t), float(t))))
        out.append(_face_support(mesh, end))
        return out

    walks = [walk_from_support(mesh, points(arc), []) for arc in arcs]
    best = min(walks, key=lambda w: w.length)
    if len(walks) == 2:
        other = max(w.length for w in walks)
        best.messages.append(Message.info(
            f"The plane cut is a closed curve; its shorter arc ({best.length:.4g} of {best.length + other:.4g}) is taken."
        ))
    return best


def _face_support(mesh: TriangleMesh, at: SurfacePoint) -> Support:
    return tuple(int(c) for c in mesh.faces[at.face]), tuple(float(x) for x in at.barycentric)


__all__ = ["cut_normal", "plane_cut"]
