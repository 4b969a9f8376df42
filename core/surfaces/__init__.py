"""Paths on surfaces: a car on a terrain, a beetle on a sphere, a skier down a slope.

A surface is a :class:`~.mesh.TriangleMesh` (prepared once: edges, faces of each edge,
pieces, normals) and, for a NURBS surface, the exact :class:`~.nurbs_surface.NurbsSurface`
as well.  :func:`~.route.surface_path` makes a path on it by one of five methods --
``geodesic`` (the shortest path), ``plane`` (the lecture's plane cut), ``greedy`` (the
lecture's walk towards the goal), ``uv`` (a straight segment in (u, v)) and ``descent``
(steepest descent) -- and returns its points, each on the surface, with the surface
normal under each (for offsets and for keeping a rider upright).

Modules, lowest first: :mod:`.mesh` (the prepared mesh), :mod:`.locate` (nearest surface
point), :mod:`.walk` (the result), :mod:`.stepping` and :mod:`.walking` (walking across
faces), one module per method, :mod:`.route` (the one entry).
"""

from __future__ import annotations

from .locate import SurfacePoint, locate
from .mesh import TriangleMesh
from .nurbs_surface import NurbsSurface
from .route import SURFACE_METHODS, SurfacePath, surface_path
from .walk import SurfaceWalk

__all__ = [
    "SURFACE_METHODS", "NurbsSurface", "SurfacePath", "SurfacePoint", "SurfaceWalk", "TriangleMesh", "locate",
    "surface_path",
]
