"""Walks across a mesh that choose their direction as they go: the engine of the greedy
walk (:mod:`.greedy`, towards a goal) and of steepest descent (:mod:`.descent`, downhill).

A walk is inside a face, on an edge or at a vertex.  Inside a face it goes straight in
the direction its :class:`Heading` gives for that face, to where it leaves the face
(:func:`.stepping.leave`); on an edge it crosses into the next face if the heading there
leads on, or else (a crease: both faces turn it back, or a boundary) follows the edge
to the end the heading prefers; at a vertex the heading picks a face to cross or an
edge to follow.  Every point of the walk is a face point, an edge point or a vertex, so
it lies on the surface.

A walk never hangs: it stops when it reaches its goal, when the heading has nowhere to
go, at the boundary if the heading says so, at a length limit, and -- the guard -- when
it passes the same vertex or enters the same face too often (a loop), or after a number
of steps proportional to the mesh.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Protocol

import numpy as np
from numpy.typing import NDArray

from .locate import SurfacePoint
from .mesh import TriangleMesh
from .stepping import ON_EDGE, leave
from .walk import Support

Array = NDArray[np.float64]

#: Visits of one vertex, or entries into one face, that make a loop.
LOOP_VISITS = 3


class Heading(Protocol):
    """Where a walk goes next (see the module)."""

    def in_face(self, face: int, point: Array) -> Array | None:
        """Direction (3,) in the face's plane from ``point``; None: nowhere to go."""

    def at_vertex(self, v: int) -> tuple[str, int] | None:
        """``("face", f)`` to cross face f from vertex v, ``("edge", u)`` to follow the
        edge to vertex u, or None: nowhere to go."""

    def along_edge(self, a: int, b: int, point: Array) -> int | None:
        """Which end of edge (a, b) to follow it to from ``point``, or None."""

    def arrived(self, face: int) -> bool:
        """Whether the goal lies in ``face`` (then the walk ends there, straight)."""

    def stops_at_boundary(self) -> bool:
        """Whether reaching the mesh's boundary ends the walk."""


@dataclasses.dataclass
class WalkResult:
    """The points a walk passed and why it stopped.

    Attributes
    ----------
    support : list of Support
    stop : str
        ``"goal"``, ``"minimum"`` (the heading had nowhere to go), ``"boundary"``,
        ``"length"``, ``"loop"`` or ``"steps"``.
    where : ndarray, shape (3,)
        The last point.
    vertex : int
        The vertex the walk was at when it stopped, or -1.
    """

    support: list[Support]
    stop: str
    where: Array
    vertex: int = -1


class _Walk:
    def __init__(self, mesh: TriangleMesh, heading: Heading, max_length: float) -> None:
        self.mesh = mesh
        self.v = mesh.vertices
        self.heading = heading
        self.max_length = max_length
        self.length = 0.0
        self.support: list[Support] = []
        self.last = np.zeros(3)
        self.vertex_visits: dict[int, int] = {}
        self.face_entries: dict[int, int] = {}

    def corners(self, face: int) -> Array:
        return self.v[self.mesh.faces[face]]

    def add(self, support: Support, point: Array) -> bool:
        """Append a point; False when the length limit is reached (the point is then cut
        back to the limit, on the same straight piece, so on the same face or edge)."""
        step = float(np.linalg.norm(point - self.last)) if self.support else 0.0
        if self.support and self.length + step > self.max_length:
            t = (self.max_length - self.length) / step if step > 0 else 0.0
            prev_ids, prev_w = self.support[-1]
            acc: dict[int, float] = {}
            for ids, ws, k in ((prev_ids, prev_w, 1.0 - t), (support[0], support[1], t)):
                for i, x in zip(ids, ws):
                    acc[i] = acc.get(i, 0.0) + k * x
            self.support.append((tuple(acc), tuple(acc.values())))
            self.length = self.max_length
            return False
        self.length += step
        self.support.append(support)
        self.last = point
        return True

    def face_point(self, face: int, w: Array) -> tuple[Support, Array]:
        ids = tuple(int(i) for i in self.mesh.faces[face])
        return (ids, tuple(float(x) for x in w)), w @ self.corners(face)

    def weights_in(self, face: int, ids: tuple[int, ...], ws: tuple[float, ...]) -> Array:
        """The barycentric weights in ``face`` of a point on its edge or corner."""
        w = np.zeros(3)
        corner = {int(c): k for k, c in enumerate(self.mesh.faces[face])}
        for i, x in zip(ids, ws):
            if i in corner:
                w[corner[i]] += x
        return w / w.sum() if w.sum() > 0 else w

    def loop(self, face: int) -> bool:
        self.face_entries[face] = self.face_entries.get(face, 0) + 1
        return self.face_entries[face] > LOOP_VISITS

    def result(self, stop: str, vertex: int = -1) -> WalkResult:
        return WalkResult(self.support, stop, self.last.copy(), vertex)


def walk(mesh: TriangleMesh, start: SurfacePoint, heading: Heading, max_length: float = math.inf) -> WalkResult:
    """Walk from ``start`` as ``heading`` leads (see the module)."""
    w_ = _Walk(mesh, heading, max_length)
    face, w = start.face, np.asarray(start.barycentric, dtype=np.float64)
    sup, p = w_.face_point(face, w)
    w_.add(sup, p)
    vertex = -1
    limit = 8 * len(mesh.faces) + 64
    for _ in range(limit):
        if vertex >= 0:
            # ---- at a vertex
            w_.vertex_visits[vertex] = w_.vertex_visits.get(vertex, 0) + 1
            if w_.vertex_visits[vertex] > LOOP_VISITS:
                return w_.result("loop", vertex)
            arrived = next((int(f) for f in mesh.vertex_faces(vertex) if heading.arrived(int(f))), -1)
            if arrived >= 0:
                return w_.result("goal", vertex)
            choice = heading.at_vertex(vertex)
            if choice is None:
                return w_.result("minimum", vertex)
            kind, target = choice
            if kind == "edge":
                if not w_.add(((target,), (1.0,)), w_.v[target]):
                    return w_.result("length")
                vertex = target
                continue
            face, vertex = target, -1
            w = np.zeros(3)
            w[_corner(mesh, face, w_.support[-1])] = 1.0
            if w_.loop(face):
                return w_.result("loop")
        if heading.arrived(face):
            return w_.result("goal")
        p = w @ w_.corners(face)
        d = heading.in_face(face, p)
        if d is None:
            return w_.result("minimum")
        ex = leave(w_.corners(face), w, d)
        if ex is None:
            # On an edge or a corner of the face, and the direction leads out of it.
            zero = [k for k in range(3) if w[k] < ON_EDGE]
            ids = mesh.faces[face]
            if len(zero) >= 2:
                vertex = int(ids[3 - zero[0] - zero[1]])
                continue
            if not zero:
                return w_.result("minimum")  # a direction the face cannot take
            a, b = int(ids[(zero[0] + 1) % 3]), int(ids[(zero[0] + 2) % 3])
            nxt = mesh.across(face, a, b)
            if nxt >= 0:
                w2 = w_.weights_in(nxt, *w_.support[-1])
                d2 = heading.in_face(nxt, p)
                if d2 is not None and leave(w_.corners(nxt), w2, d2) is not None:
                    if w_.loop(nxt):
                        return w_.result("loop")
                    face, w = nxt, w2
                    continue
            elif heading.stops_at_boundary():
                return w_.result("boundary")
            end = heading.along_edge(a, b, p)
            if end is None:
                return w_.result("boundary" if nxt < 0 else "minimum")
            if not w_.add(((end,), (1.0,)), w_.v[end]):
                return w_.result("length")
            vertex = end
            continue
        sup, q = w_.face_point(face, ex.weights)
        ids = mesh.faces[face]
        # Keep only the corners the exit point is made of (an edge point: two; a vertex: one).
        keep = [k for k in range(3) if k not in ex.corners]
        sup = (tuple(int(ids[k]) for k in keep), tuple(float(ex.weights[k]) for k in keep))
        if not w_.add(sup, q):
            return w_.result("length")
        if len(keep) == 1:
            vertex = int(ids[keep[0]])
            continue
        a, b = int(ids[keep[0]]), int(ids[keep[1]])
        nxt = mesh.across(face, a, b)
        if nxt < 0:
            if heading.stops_at_boundary():
                return w_.result("boundary")
            end = heading.along_edge(a, b, q)
            if end is None:
                return w_.result("boundary")
            if not w_.add(((end,), (1.0,)), w_.v[end]):
                return w_.result("length")
            vertex = end
            continue
        if w_.loop(nxt):
            return w_.result("loop")
        face, w = nxt, w_.weights_in(nxt, *sup)
    return w_.result("steps")


def _corner(mesh: TriangleMesh, face: int, support: Support) -> int:
    """The local corner of ``face`` at the vertex the walk is at (its last point)."""
    v = support[0][int(np.argmax(support[1]))]
    return list(int(c) for c in mesh.faces[face]).index(v)


__all__ = ["LOOP_VISITS", "Heading", "WalkResult", "walk"]
