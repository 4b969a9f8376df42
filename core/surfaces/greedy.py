"""The lecture's greedy walk towards a goal, cutting across triangles.

From a vertex the lecture takes the incident edge with the smallest angle to the
segment towards the goal.  Its improvement, used here, cuts across triangles: inside a
face the walk goes straight towards the goal as seen in that face's plane (the goal
direction projected onto it), crossing edges wherever it meets them; at a vertex it
crosses the face whose corner holds that direction, and only where none does (a ridge
or a boundary corner) follows the edge of the smallest angle.  The walk is short on
gentle surfaces and always on the surface, but it is not a shortest path: it heads for
the goal without looking ahead, so a mountain in the way is climbed, not passed.

A walk that loops or dead-ends (every way from a vertex leads away from the goal, as in
a boundary's pocket) stops with an error that says where.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from ..errors import PathError
from ..messages import Message
from .locate import SurfacePoint
from .mesh import TriangleMesh
from .stepping import leave
from .walk import SurfaceWalk, walk_from_support
from .walking import walk

Array = NDArray[np.float64]


class _TowardsGoal:
    """A heading towards a point of the mesh."""

    def __init__(self, mesh: TriangleMesh, goal: SurfacePoint) -> None:
        self.mesh = mesh
        self.goal = goal
        self.goal_faces = {goal.face}
        # A goal on an edge or a corner lies in every face around it.
        w = goal.barycentric
        corners = [int(c) for c, x in zip(mesh.faces[goal.face], w) if x > 1e-12]
        if len(corners) == 1:
            self.goal_faces |= {int(f) for f in mesh.vertex_faces(corners[0])}
        elif len(corners) == 2:
            other = mesh.across(goal.face, corners[0], corners[1])
            if other >= 0:
                self.goal_faces.add(other)

    def _towards(self, face: int, point: Array) -> Array:
        n = self.mesh.face_normals[face]
        d = self.goal.position - point
        return d - (d @ n) * n

    def in_face(self, face: int, point: Array) -> Array | None:
        d = self._towards(face, point)
        return d if float(d @ d) > 0.0 else None

    def at_vertex(self, v: int) -> tuple[str, int] | None:
        mesh, p = self.mesh, self.mesh.vertices[v]
        g = self.goal.position - p
        g = g / np.linalg.norm(g)
        best, best_cos = None, -np.inf
        for f in mesh.vertex_faces(v):
            f = int(f)
            d = self._towards(f, p)
            size = float(np.linalg.norm(d))
            if size == 0.0:
                continue
            w = (mesh.faces[f] == v).astype(np.float64)
            if leave(mesh.vertices[mesh.faces[f]], w, d) is not None and d @ g / size > best_cos:
                best, best_cos = ("face", f), float(d @ g / size)
        if best is not None:
            return best
        for f in mesh.vertex_faces(v):
            for u in mesh.faces[int(f)]:
                u = int(u)
                if u == v:
                    continue
                e = mesh.vertices[u] - p
                c = float(e @ g / np.linalg.norm(e))
                if c > best_cos:
                    best, best_cos = ("edge", u), c
        return best

    def along_edge(self, a: int, b: int, point: Array) -> int | None:
        v = self.mesh.vertices
        g = self.goal.position - point
        ca, cb = (float((v[x] - point) @ g) for x in (a, b))
        return a if ca > cb else b

    def arrived(self, face: int) -> bool:
        return face in self.goal_faces

    def stops_at_boundary(self) -> bool:
        return False


def greedy_walk(mesh: TriangleMesh, start: SurfacePoint, end: SurfacePoint) -> SurfaceWalk:
    """The greedy walk from ``start`` to ``end`` (see the module).

    Raises
    ------
    PathError
        The ends on separate pieces of the mesh, or a walk that loops or dead-ends
        (the message gives where).
    """
    comp = mesh.components
    if comp[mesh.faces[start.face, 0]] != comp[mesh.faces[end.face, 0]]:
        raise PathError(f"The two ends are on separate pieces of {mesh.name}: no walk on the surface joins them.", "to")
    out = walk(mesh, start, _TowardsGoal(mesh, end))
    if out.stop != "goal":
        where = ", ".join(f"{x:.4g}" for x in out.where)
        at = f" at vertex {out.vertex}" if out.vertex >= 0 else ""
        why = {"loop": "goes round in a loop", "steps": "takes too many steps"}.get(out.stop, "dead-ends")
        raise PathError(
            f"The greedy walk on {mesh.name} {why}{at} ({where}), "
            f"{np.linalg.norm(out.where - end.position):.4g} from `to`; the geodesic method finds a way.",
            "method",
        )
    ids = tuple(int(c) for c in mesh.faces[end.face])
    support = out.support + [(ids, tuple(float(x) for x in end.barycentric))]
    messages: list[Message] = []
    return walk_from_support(mesh, support, messages)


__all__ = ["greedy_walk"]
