"""One entry for every way of making a path on a surface: :func:`surface_path`.

=============  ==============================================================  ========
method         what it makes                                                   needs
=============  ==============================================================  ========
``geodesic``   the shortest path on the mesh between the ends (:mod:`.geodesic`) two ends
``plane``      the cut by the plane through the ends most perpendicular to the  two ends
               surface, its shorter arc between them (:mod:`.plane`)
``greedy``     the lecture's walk along the edge most towards the goal, cut     two ends
               across triangles (:mod:`.greedy`)
``uv``         a straight segment in the surface's (u, v) domain mapped onto it  two ends,
               (:mod:`.uv`): a NURBS surface exactly, or a mesh's UV map        (u, v)
``descent``    steepest descent from the start until a minimum, the boundary   a start
               or a length limit (:mod:`.descent`)
=============  ==============================================================  ========

The ends are points in world space; each is snapped to the nearest point of the surface
and the snap distance is reported (an end farther than a tenth of the mesh's size gets
a warning: it was probably meant for another object).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..checks import one_of, real_array, real_number
from ..errors import InvalidParameterError, PathError
from ..messages import Message
from .descent import steepest_descent
from .geodesic import geodesic
from .geodesic import prepare as prepare_geodesic
from .greedy import greedy_walk
from .locate import SurfacePoint, locate
from .mesh import TriangleMesh
from .nurbs_surface import NurbsSurface
from .plane import plane_cut
from .uv import nurbs_segment, uv_segment
from .walk import SurfaceWalk

Array = NDArray[np.float64]

#: The methods, in the order the front ends list them (the first is the default).
SURFACE_METHODS = ("geodesic", "plane", "greedy", "uv", "descent")

#: Methods that need no end (they find where to stop).
NEEDS_NO_END = ("descent",)

#: An end farther from the surface than this fraction of the mesh's size is warned of.
FAR_SNAP = 0.1


@dataclasses.dataclass
class SurfacePath:
    """A path made on a surface, and how it was made.

    Attributes
    ----------
    walk : SurfaceWalk
        The points, the normals under them, the length, the messages.
    method : str
        One of :data:`SURFACE_METHODS`.
    start_distance, end_distance : float
        How far each end given was from the surface (scene units); ``end_distance`` is
        None for a walk with no end given (``descent``).
    """

    walk: SurfaceWalk
    method: str
    start_distance: float
    end_distance: float | None

    @property
    def messages(self) -> list[Message]:
        return self.walk.messages

    def points(self, offset: float = 0.0) -> Array:
        """The path's points (k, 3), lifted ``offset`` along the surface normal."""
        return self.walk.lifted(offset)


def prepare(mesh: TriangleMesh) -> None:
    """Work out, now, what paths on ``mesh`` need -- its edges, pieces, normals, face
    boxes and the geodesic's search graph -- so that each path then costs only itself.
    Everything is kept with the mesh (keep the mesh to keep it)."""
    _ = (mesh.edges, mesh.edge_faces, mesh.edge_lengths, mesh.components, mesh.vertex_normals, mesh.size,
         mesh.face_boxes, mesh.used_vertices)
    prepare_geodesic(mesh)


def snap(mesh: TriangleMesh, point: ArrayLike, name: str, messages: list[Message]) -> SurfacePoint:
    """``point`` (3,) snapped to the mesh, with a warning when it was far from it."""
    p = real_array(point, name, (3,), "(3,) x, y, z", ndim=1)
    at = locate(mesh, p, name)
    if at.distance > FAR_SNAP * mesh.size:
        messages.append(Message.warning(
            f"`{name}` is {at.distance:.4g} from {mesh.name} (its size is {mesh.size:.4g}); it was snapped to the "
            "nearest point of the surface."
        ))
    return at


def surface_path(
    mesh: TriangleMesh,
    start: ArrayLike,
    end: ArrayLike | None = None,
    method: str = "geodesic",
    *,
    up: ArrayLike = (0.0, 0.0, 1.0),
    max_length: float | None = None,
    parametric: object | None = None,
) -> SurfacePath:
    """A path on ``mesh`` from ``start`` to ``end`` by ``method``.

    Parameters
    ----------
    mesh : TriangleMesh
        The surface (a NURBS surface: its tessellation, for every method but ``uv``).
    start, end : array_like, shape (3,)
        World space; snapped to the surface.  ``end`` is not taken by ``descent``.
    method : str
        One of :data:`SURFACE_METHODS`.
    up : array_like, shape (3,)
        ``descent``: the world's up (downhill is against it).
    max_length : float, optional
        ``descent``: stop after this length (scene units); default 10 × the mesh's size.
    parametric : NurbsSurface, optional
        ``uv`` on a NURBS surface: the exact surface (:class:`.nurbs_surface.NurbsSurface`).

    Raises
    ------
    InvalidParameterError
        An unknown method, an end where none is taken or none where one is needed.
    PathError
        The method cannot join the ends (separate pieces, a cut that does not connect
        them, a walk that dead-ends, a segment across a UV seam); the message says which.
    """
    name = one_of(method, "method", SURFACE_METHODS)
    messages: list[Message] = []
    a = snap(mesh, start, "from", messages)
    if name in NEEDS_NO_END:
        if end is not None:
            raise InvalidParameterError(f"Method {name!r} finds where to stop; give no `to`.", "to")
        limit = 10.0 * mesh.size if max_length is None else real_number(max_length, "max_length")
        if limit <= 0.0:
            raise InvalidParameterError(f"`max_length` must be positive, got {limit:g}.", "max_length")
        walk = steepest_descent(mesh, a, real_array(up, "up", (3,), ndim=1), limit)
        walk.messages[:0] = messages
        return SurfacePath(walk, name, a.distance, None)
    if end is None:
        raise InvalidParameterError(f"Method {name!r} joins two points: give `to`.", "to")
    b = snap(mesh, end, "to", messages)
    if float(np.linalg.norm(a.position - b.position)) <= 1e-9 * mesh.size:
        raise PathError("`from` and `to` snap to the same point of the surface: there is no path between them.", "to")
    if name == "uv" and parametric is not None:
        # On the exact surface: the ends are mapped to (u, v) from where they were given,
        # not from their snap to the tessellation.
        if not isinstance(parametric, NurbsSurface):
            raise InvalidParameterError(
                f"`parametric` must be a NurbsSurface, got {type(parametric).__name__}.", "parametric"
            )
        pa, pb = real_array(start, "from", (3,), ndim=1), real_array(end, "to", (3,), ndim=1)
        walk = nurbs_segment(parametric, pa, pb, mesh.size)
        walk.messages[:0] = messages
        da, db = (float(np.linalg.norm(q - p)) for q, p in ((walk.points[0], pa), (walk.points[-1], pb)))
        return SurfacePath(walk, name, da, db)
    walk = _METHODS[name](mesh, a, b, parametric)
    walk.messages[:0] = messages
    return SurfacePath(walk, name, a.distance, b.distance)


def _ends(method: Callable[[TriangleMesh, SurfacePoint, SurfacePoint], SurfaceWalk]) -> Callable[
        [TriangleMesh, SurfacePoint, SurfacePoint, object], SurfaceWalk]:
    return lambda mesh, a, b, _: method(mesh, a, b)


_METHODS: dict[str, Callable[[TriangleMesh, SurfacePoint, SurfacePoint, object], SurfaceWalk]] = {
    "geodesic": _ends(geodesic), "plane": _ends(plane_cut), "greedy": _ends(greedy_walk), "uv": uv_segment,
}

__all__ = ["FAR_SNAP", "NEEDS_NO_END", "SURFACE_METHODS", "SurfacePath", "prepare", "snap", "surface_path"]
