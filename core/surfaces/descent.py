"""Steepest descent on a mesh: the way water runs, from a start until it stops.

The lecture's downhill direction on a surface of normal n, with the world's up u, is
the projection of -u onto the tangent plane, ``-(u - (u . n) n)``.  On a triangle mesh n
is constant on a face, so the walk is straight inside each face; where it meets an edge
it crosses into the next face, unless that face's downhill leads back (a valley along
the edge), and then it runs down the edge.  At a vertex it takes the steepest of the
faces whose corner the downhill enters, or else the steepest edge down.

It stops at whichever comes first, and says which (``SurfaceWalk.stop``):

* ``"minimum"`` -- nothing leads down (a pit, a flat, a valley's lowest vertex);
* ``"boundary"`` -- the walk reaches the edge of the mesh;
* ``"length"`` -- it has run ``max_length``.

Height (``up . p``) never increases along the walk.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from ..errors import InvalidParameterError, PathError
from ..messages import Message
from .locate import SurfacePoint
from .mesh import TriangleMesh
from .stepping import leave
from .walk import SurfaceWalk, walk_from_support
from .walking import walk

Array = NDArray[np.float64]

#: A face whose downhill slope (sine of its tilt) is below this is flat.
FLAT = 1e-9

_STOPS = {
    "minimum": "it reached a local minimum (nothing leads down from there)",
    "boundary": "it reached the boundary of the mesh",
    "length": "it ran the length limit",
}


class _Downhill:
    def __init__(self, mesh: TriangleMesh, up: Array) -> None:
        self.mesh = mesh
        self.up = up
        n = mesh.face_normals
        down = -(up - (n @ up)[:, None] * n)
        self.down = down
        self.slope = np.linalg.norm(down, axis=1)
        self.height = mesh.vertices @ up

    def in_face(self, face: int, point: Array) -> Array | None:
        return self.down[face] if self.slope[face] > FLAT else None

    def at_vertex(self, v: int) -> tuple[str, int] | None:
        mesh = self.mesh
        best: tuple[str, int] | None = None
        steepest = 0.0
        for f in mesh.vertex_faces(v):
            f = int(f)
            if self.slope[f] <= max(FLAT, steepest):
                continue
            w = (mesh.faces[f] == v).astype(np.float64)
            if leave(mesh.vertices[mesh.faces[f]], w, self.down[f]) is not None:
                best, steepest = ("face", f), float(self.slope[f])
        if best is not None:
            return best
        for f in mesh.vertex_faces(v):
            for u in mesh.faces[int(f)]:
                u = int(u)
                drop = self.height[v] - self.height[u]
                if u == v or drop <= 0.0:
                    continue
                rate = drop / float(np.linalg.norm(mesh.vertices[u] - mesh.vertices[v]))
                if rate > steepest:
                    best, steepest = ("edge", u), rate
        return best

    def along_edge(self, a: int, b: int, point: Array) -> int | None:
        h = float(point @ self.up)
        low = a if self.height[a] < self.height[b] else b
        return low if self.height[low] < h else None

    def arrived(self, face: int) -> bool:
        return False

    def stops_at_boundary(self) -> bool:
        return True


def steepest_descent(mesh: TriangleMesh, start: SurfacePoint, up: Array, max_length: float) -> SurfaceWalk:
    """Steepest descent from ``start`` (see the module).

    Parameters
    ----------
    up : ndarray, shape (3,)
        The world's up (any length but zero).
    max_length : float
        Scene units.

    Raises
    ------
    InvalidParameterError
        ``up`` of zero length.
    PathError
        Nothing leads down from the start.
    """
    size = float(np.linalg.norm(up))
    if not size > 0.0:
        raise InvalidParameterError("`up` must not be zero: downhill is against it.", "up")
    u = up / size
    out = walk(mesh, start, _Downhill(mesh, u), max_length)
    stop = out.stop if out.stop in _STOPS else "minimum"
    messages = [Message.info(f"The descent stopped after {_length(mesh, out.support):.4g}: {_STOPS[stop]}.")]
    walked = walk_from_support(mesh, out.support, messages, stop)
    if len(walked.points) < 2:
        raise PathError(
            f"Nothing leads down from `from` on {mesh.name}: it is at a local minimum (or on a flat).", "from"
        )
    return walked


def _length(mesh: TriangleMesh, support: list[tuple[tuple[int, ...], tuple[float, ...]]]) -> float:
    v = mesh.vertices
    pts = np.array([np.asarray(w) @ v[list(ids)] for ids, w in support])
    return float(np.linalg.norm(np.diff(pts, axis=0), axis=1).sum()) if len(pts) > 1 else 0.0


__all__ = ["FLAT", "steepest_descent"]
