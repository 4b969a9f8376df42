"""A straight segment in a surface's (u, v) domain, mapped onto the surface.

Two kinds of (u, v):

* a **NURBS surface** (:class:`.nurbs_surface.NurbsSurface`): the ends are mapped to
  their nearest (u, v), and the segment between them is evaluated on the exact surface,
  at points placed closer together where it bends (the chord between neighbours stays
  within :data:`SAG` of the mesh's size of the surface);
* a **mesh with a UV map** (``TriangleMesh.corner_uv``): the segment is walked across the
  UV layout face by face (:func:`.stepping.leave` in two dimensions) and each crossing
  is placed on its 3D edge by the same barycentric weights -- straight in the UV map,
  piecewise straight on the mesh.  Where the UV layout is cut (a seam: the neighbour
  across an edge has other (u, v) there) or ends (an island's border), the segment
  cannot go on: that is an error naming the edge.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from ..errors import PathError
from ..messages import Message
from .locate import SurfacePoint
from .mesh import TriangleMesh
from .nurbs_surface import NurbsSurface
from .stepping import ON_EDGE, leave
from .walk import Support, SurfaceWalk, polyline_length, walk_from_support

Array = NDArray[np.float64]

#: Largest gap between the chord and the surface, as a fraction of the surface's size.
SAG = 1e-5
#: Most points of a segment on a NURBS surface.
MAX_POINTS = 1 << 14


def uv_segment(mesh: TriangleMesh, start: SurfacePoint, end: SurfacePoint, parametric: object = None) -> SurfaceWalk:
    """The (u, v) segment between the ends (see the module).

    Parameters
    ----------
    parametric : NurbsSurface, optional
        The exact surface ``mesh`` tessellates; without it, the mesh's UV map is used.

    Raises
    ------
    PathError
        Neither a NURBS surface nor a UV map, or a segment across a seam or off an island.
    """
    if parametric is not None:
        if not isinstance(parametric, NurbsSurface):
            raise PathError(f"`parametric` must be a NurbsSurface, got {type(parametric).__name__}.", "parametric")
        return nurbs_segment(parametric, start.position, end.position, mesh.size)
    if mesh.corner_uv is None:
        raise PathError(
            f"The uv method needs a (u, v) parameterisation: {mesh.name} has no UV map and is not a NURBS surface.",
            "method",
        )
    return _mesh_uv_segment(mesh, start, end)


def nurbs_segment(surface: NurbsSurface, a: Array, b: Array, size: float) -> SurfaceWalk:
    """The segment between the (u, v) nearest ``a`` and ``b`` (3,) on ``surface``."""
    ua = np.array(surface.closest(a))
    ub = np.array(surface.closest(b))
    if np.abs(ua - ub).max() <= 1e-12:
        raise PathError("`from` and `to` map to the same (u, v) on the surface: there is no segment between them.", "to")
    s = np.linspace(0.0, 1.0, 65)
    while True:
        uv = ua + s[:, None] * (ub - ua)
        p = surface.evaluate(uv[:, 0], uv[:, 1])
        mid = 0.5 * (s[1:] + s[:-1])
        muv = ua + mid[:, None] * (ub - ua)
        sag = np.linalg.norm(surface.evaluate(muv[:, 0], muv[:, 1]) - 0.5 * (p[1:] + p[:-1]), axis=1)
        bad = sag > SAG * size
        if not bad.any() or len(s) >= MAX_POINTS:
            break
        s = np.sort(np.concatenate([s, mid[bad]]))
    normals = surface.normals(uv[:, 0], uv[:, 1])
    messages: list[Message] = []
    if bad.any():
        messages.append(Message.warning(
            f"The segment bends sharply: {MAX_POINTS} points leave it {float(sag.max()):.3g} from the surface."
        ))
    return SurfaceWalk(p, normals, polyline_length(p), messages)


def _uv_of(mesh: TriangleMesh, at: SurfacePoint) -> Array:
    assert mesh.corner_uv is not None
    return np.asarray(at.barycentric @ mesh.corner_uv[at.face], dtype=np.float64)


def _mesh_uv_segment(mesh: TriangleMesh, start: SurfacePoint, end: SurfacePoint) -> SurfaceWalk:
    uv = mesh.corner_uv
    assert uv is not None
    goal = _uv_of(mesh, end)
    here = _uv_of(mesh, start)
    direction = goal - here
    face, w = start.face, np.asarray(start.barycentric, dtype=np.float64)
    support: list[Support] = [(tuple(int(c) for c in mesh.faces[face]), tuple(float(x) for x in w))]
    tol = 1e-9 * max(1.0, float(np.abs(uv).max()))
    for _ in range(4 * len(mesh.faces) + 16):
        # The goal in this face's UV triangle: go straight to it.
        g = _barycentric_2d(uv[face], goal)
        if g is not None and g.min() >= -1e-9:
            support.append((tuple(int(c) for c in mesh.faces[face]), tuple(float(x) for x in np.clip(g, 0, None) / np.clip(g, 0, None).sum())))
            return walk_from_support(mesh, support, [])
        ex = leave(uv[face], w, direction)
        ids = mesh.faces[face]
        if ex is None:
            zero = [k for k in range(3) if w[k] < ON_EDGE]
            if len(zero) != 1:
                raise PathError(f"The (u, v) segment passes a UV corner of {mesh.name} it cannot cross (vertex "
                                f"{int(ids[3 - sum(zero)]) if len(zero) == 2 else -1}).", "method")
            keep = [(zero[0] + 1) % 3, (zero[0] + 2) % 3]
        else:
            keep = [k for k in range(3) if k not in ex.corners]
            w = ex.weights
            support.append((tuple(int(ids[k]) for k in keep), tuple(float(w[k]) for k in keep)))
            if len(keep) != 2:
                raise PathError(f"The (u, v) segment on {mesh.name} runs through vertex {int(ids[keep[0]])} of the "
                                "UV map; move an end slightly.", "method")
        a, b = int(ids[keep[0]]), int(ids[keep[1]])
        nxt = mesh.across(face, a, b)
        if nxt < 0:
            raise PathError(f"The (u, v) segment leaves the UV map of {mesh.name} at the edge between vertices {a} and "
                            f"{b} (the mesh's boundary) before it reaches `to`.", "to")
        # Across the edge the UV map must continue: the same (u, v) at both ends of it.
        corner = {int(c): k for k, c in enumerate(mesh.faces[nxt])}
        here_a, here_b = uv[face, keep[0]], uv[face, keep[1]]
        there_a, there_b = uv[nxt, corner[a]], uv[nxt, corner[b]]
        if np.abs(here_a - there_a).max() > tol or np.abs(here_b - there_b).max() > tol:
            raise PathError(f"The (u, v) segment crosses a UV seam of {mesh.name} at the edge between vertices {a} and "
                            f"{b}: the UV map is cut there, so a straight (u, v) segment has no continuation.", "to")
        w2 = np.zeros(3)
        w2[corner[a]], w2[corner[b]] = w[keep[0]], w[keep[1]]
        face, w = nxt, w2 / w2.sum()
    raise PathError(f"The (u, v) segment on {mesh.name} did not reach `to`.", "to")


def _barycentric_2d(tri: Array, p: Array) -> Array | None:
    """Barycentric weights (3,) of ``p`` (2,) in the 2D triangle ``tri`` (3, 2); None if flat."""
    e1, e2, q = tri[1] - tri[0], tri[2] - tri[0], p - tri[0]
    det = e1[0] * e2[1] - e1[1] * e2[0]
    if abs(det) <= 1e-300:
        return None
    b1 = (q[0] * e2[1] - q[1] * e2[0]) / det
    b2 = (e1[0] * q[1] - e1[1] * q[0]) / det
    return np.array([1.0 - b1 - b2, b1, b2])


__all__ = ["MAX_POINTS", "SAG", "nurbs_segment", "uv_segment"]
