"""Surfaces from the scene: a mesh object as evaluated, or a NURBS surface, prepared once.

:func:`read_surface` turns a mesh object -- as the depsgraph evaluates it: modifiers
applied, in world space, n-gons split into Blender's own loop triangles, the active UV
map per triangle corner -- or a NURBS surface object (its first spline, exactly, and a
tessellation of it for the methods that need a mesh) into a core
:class:`~...core.surfaces.mesh.TriangleMesh`.  Reading is bulk (``foreach_get``) and
happens on every call, since it is what tells whether the surface changed; preparing
the mesh (its checks, edges, pieces and normals) is done once per object and
evaluated-data fingerprint and kept in a small cache, so a second path on the same
surface does not prepare it again.

:func:`normals_under` gives the surface normal under points near the surface -- the
up of an object riding it (``--up surface:NAME``).
"""

from __future__ import annotations

import dataclasses
import hashlib
import time
from collections import OrderedDict
from typing import cast

import bpy
import numpy as np
from numpy.typing import NDArray

from ...core.errors import InvalidParameterError, PathError
from ...core.messages import Message
from ...core.orientation.up import UpReference
from ...core.registry import did_you_mean
from ...core.requests.values import point_from_text
from ...core.surfaces.locate import closest_on_triangles
from ...core.surfaces.mesh import TriangleMesh
from ...core.surfaces.nurbs_surface import NurbsSurface
from ...core.surfaces.route import prepare as prepare_paths
from .arrays import as_array
from .objects import find_object

Array = NDArray[np.float64]

#: Object types a surface path runs on.
SURFACE_TYPES = ("MESH", "SURFACE")
#: Prepared surfaces kept (the most recently used).
CACHE_SIZE = 4
#: Tessellation of a NURBS surface for the mesh methods: points per direction, at most.
MAX_NURBS_RESOLUTION = 256


@dataclasses.dataclass(eq=False)
class Surface:
    """A surface read from the scene and prepared.

    Attributes
    ----------
    name : str
        The object's name.
    mesh : TriangleMesh
        World space; for a NURBS surface its tessellation.
    parametric : NurbsSurface or None
        A NURBS surface object's exact surface (world space), for the ``uv`` method.
    fingerprint : str
        A digest of the evaluated data and the world transform.
    read_seconds : float
        Reading the evaluated data and its fingerprint (every call).
    prepare_seconds : float
        Preparing the mesh (checks, edges, pieces, normals); 0 when it came from the cache.
    prepared : bool
        Whether this call prepared the mesh (False: it was in the cache).
    messages : list of Message
        What reading and preparing found (a UV map left out, faces of no area left out).
    """

    name: str
    mesh: TriangleMesh
    parametric: NurbsSurface | None
    fingerprint: str
    read_seconds: float = 0.0
    prepare_seconds: float = 0.0
    prepared: bool = True
    messages: list[Message] = dataclasses.field(default_factory=list)


_CACHE: OrderedDict[tuple[str, str], Surface] = OrderedDict()


def clear_cache() -> None:
    """Forget every prepared surface."""
    _CACHE.clear()


def is_surface_object(obj: bpy.types.Object | None) -> bool:
    """A mesh or NURBS surface object (what a surface path runs on)."""
    return obj is not None and obj.type in SURFACE_TYPES


def surface_object(name: str, what: str = "surface") -> bpy.types.Object:
    """The surface object called ``name``.

    Raises
    ------
    InvalidParameterError, PathError
        No such object, or one that is not a mesh or a NURBS surface.
    """
    obj = find_object(name, what)
    if obj.type not in SURFACE_TYPES:
        raise PathError(
            f"{obj.name!r} is a {obj.type.lower()} object; a path on a surface needs a mesh or a NURBS surface.", what
        )
    return obj


def read_surface(obj: bpy.types.Object, depsgraph: bpy.types.Depsgraph | None = None) -> Surface:
    """The prepared surface of a mesh or NURBS surface object (see the module).

    Raises
    ------
    PathError
        Not a mesh or surface, no faces, a vertex that is not finite, a NURBS surface
        Blender cannot draw; the message names the object.
    """
    if obj.type not in SURFACE_TYPES:
        raise PathError(
            f"{obj.name!r} is a {obj.type.lower()} object; a path on a surface needs a mesh or a NURBS surface.",
            "surface",
        )
    started = time.perf_counter()
    if obj.type == "SURFACE":
        nurbs_args, key = _read_nurbs(obj)
    else:
        arrays, key, messages = _read_mesh(obj, depsgraph or bpy.context.evaluated_depsgraph_get())
    read = time.perf_counter() - started
    cached = _CACHE.get((obj.name, key))
    if cached is not None:
        _CACHE.move_to_end((obj.name, key))
        return dataclasses.replace(cached, read_seconds=read, prepare_seconds=0.0, prepared=False)
    started = time.perf_counter()
    label = f"the {'surface' if obj.type == 'SURFACE' else 'mesh'} {obj.name!r}"
    parametric = None
    if obj.type == "SURFACE":
        parametric, mesh = _nurbs_mesh(nurbs_args, label)
        messages = []
    else:
        vertices, faces, corner_uv = arrays
        mesh = TriangleMesh.from_arrays(vertices, faces, label, corner_uv)
    prepare(mesh)
    surface = Surface(obj.name, mesh, parametric, key, read, time.perf_counter() - started, True,
                      [*messages, *mesh.messages])
    _CACHE[(obj.name, key)] = surface
    while len(_CACHE) > CACHE_SIZE:
        _CACHE.popitem(last=False)
    return surface


def prepare(mesh: TriangleMesh) -> None:
    """Work out, now, what every path on the mesh needs (the mesh keeps it)."""
    prepare_paths(mesh)


def _digest(*parts: object) -> str:
    h = hashlib.blake2b(digest_size=16)
    for part in parts:
        h.update(part.tobytes() if isinstance(part, np.ndarray) else repr(part).encode())
    return h.hexdigest()


def _read_mesh(
    obj: bpy.types.Object, depsgraph: bpy.types.Depsgraph
) -> tuple[tuple[Array, NDArray[np.int64], Array | None], str, list[Message]]:
    """World-space vertices, loop triangles and per-corner UVs of the evaluated mesh."""
    evaluated = obj.evaluated_get(depsgraph)
    me = evaluated.to_mesh()
    messages: list[Message] = []
    try:
        if hasattr(me, "calc_loop_triangles"):
            me.calc_loop_triangles()
        n, m = len(me.vertices), len(me.loop_triangles)
        co = np.empty(3 * n, dtype=np.float32)
        me.vertices.foreach_get("co", co)
        tris = np.empty(3 * m, dtype=np.int32)
        me.loop_triangles.foreach_get("vertices", tris)
        corner_uv = None
        layer = me.uv_layers.active
        if layer is not None and m:
            loops = np.empty(3 * m, dtype=np.int32)
            me.loop_triangles.foreach_get("loops", loops)
            uv = np.empty(2 * len(me.loops), dtype=np.float32)
            layer.data.foreach_get("uv", uv)
            corner_uv = uv.reshape(-1, 2)[loops].reshape(m, 3, 2).astype(np.float64)
            if not np.isfinite(corner_uv).all():
                messages.append(Message.warning(
                    f"The UV map {layer.name!r} of {obj.name!r} has values that are not finite; it was left out."
                ))
                corner_uv = None
    finally:
        evaluated.to_mesh_clear()
    matrix = as_array(evaluated.matrix_world)
    key = _digest(co, tris, matrix.astype(np.float32), corner_uv if corner_uv is not None else "no uv")
    local = co.astype(np.float64).reshape(-1, 3)
    vertices = local @ matrix[:3, :3].T + matrix[:3, 3]
    return (vertices, tris.astype(np.int64).reshape(-1, 3), corner_uv), key, messages


_NurbsArgs = tuple[Array, int, int, int, int, bool, bool, bool, bool, bool, bool, int, int]


def _read_nurbs(obj: bpy.types.Object) -> tuple[_NurbsArgs, str]:
    """The first spline of a NURBS surface object: world-space points and its options."""
    cu = cast(bpy.types.Curve, obj.data)
    if not len(cu.splines):
        raise PathError(f"The surface {obj.name!r} has no spline: there is no surface.", "surface")
    sp = cu.splines[0]
    count = len(sp.points)
    co = np.empty(4 * count, dtype=np.float32)
    sp.points.foreach_get("co", co)
    pts = co.astype(np.float64).reshape(-1, 4)
    matrix = as_array(obj.matrix_world)
    # Affine maps commute with rational evaluation: transform the points, keep the weights.
    pts[:, :3] = pts[:, :3] @ matrix[:3, :3].T + matrix[:3, 3]
    nu, nv = int(sp.point_count_u), int(sp.point_count_v)
    res_u = int(np.clip(sp.resolution_u * nu, 16, MAX_NURBS_RESOLUTION))
    res_v = int(np.clip(sp.resolution_v * nv, 16, MAX_NURBS_RESOLUTION))
    args: _NurbsArgs = (pts, nu, nv, int(sp.order_u), int(sp.order_v), bool(sp.use_cyclic_u), bool(sp.use_cyclic_v),
                        bool(sp.use_endpoint_u), bool(sp.use_endpoint_v), bool(sp.use_bezier_u), bool(sp.use_bezier_v),
                        res_u, res_v)
    return args, _digest(co, matrix.astype(np.float32), args[1:])


def _nurbs_mesh(args: _NurbsArgs, label: str) -> tuple[NurbsSurface, TriangleMesh]:
    pts, nu, nv, ou, ov, cu, cv, eu, ev, bu, bv, res_u, res_v = args
    if not np.isfinite(pts).all():
        bad = int(np.flatnonzero(~np.isfinite(pts).all(axis=1))[0])
        raise PathError(f"{label}: control point {bad} is not finite.", "surface")
    surface = NurbsSurface(pts, nu, nv, ou, ov, cu, cv, eu, ev, bu, bv, name=label)
    mesh, _ = surface.tessellate(res_u, res_v)
    return surface, mesh


# ---------------------------------------------------------------------------- up from a surface
def surface_up(name: str) -> UpReference:
    """The up reference "the normal of the surface ``name`` under the object"."""
    return UpReference(surface=name)


def surface_of_up(ref: UpReference | None) -> str | None:
    """The surface an up reference names (``--up surface:Terrain``), or None."""
    return None if ref is None else ref.surface


# ---------------------------------------------------------------------------- end points
#: An end given as a vertex of the surface's evaluated mesh: ``"vertex:120"``.
VERTEX_PREFIX = "vertex:"


def end_point(value: str | tuple[float, float, float], what: str, mesh: TriangleMesh | None = None
              ) -> tuple[Array, str]:
    """An end of a surface path in world space, and how to name it.

    ``value`` is an object (its world position), a vertex of the surface ``"vertex:N"``
    (of its evaluated mesh, so after modifiers; a NURBS surface's tessellation), or a
    point -- as numbers or as text ``"x,y,z"`` (an object of that name wins).

    Raises
    ------
    InvalidParameterError, PathError
        No object of that name, no such vertex, or a point that is not finite.
    """
    if isinstance(value, str) and value.strip().lower().startswith(VERTEX_PREFIX) and value not in bpy.data.objects:
        index_text = value.strip()[len(VERTEX_PREFIX):].strip()
        count = 0 if mesh is None else len(mesh.vertices)
        if not index_text.isdigit() or int(index_text) >= count:
            raise InvalidParameterError(
                f"`{what}` {value!r} names no vertex of the surface (it has {count}; give vertex:0 to "
                f"vertex:{max(count - 1, 0)}).", what,
            )
        assert mesh is not None
        return mesh.vertices[int(index_text)].copy(), f"vertex {int(index_text)}"
    if isinstance(value, str):
        obj = bpy.data.objects.get(value)
        if obj is None:
            numbers = point_from_text(value)
            if numbers is not None:
                value = (numbers[0], numbers[1], numbers[2])
            else:
                names = [o.name for o in bpy.data.objects]
                raise InvalidParameterError(
                    f"There is no object called {value!r} for `{what}`, and it is not a point x,y,z"
                    f"{did_you_mean(value, names, 'objects')}.", what,
                )
        if obj is not None:
            return as_array(obj.matrix_world)[:3, 3], repr(obj.name)
    p = np.asarray(value, dtype=np.float64)
    if p.shape != (3,) or not np.isfinite(p).all():
        raise PathError(f"`{what}` must be three finite numbers (x, y, z), got {value!r}.", what)
    return p, "(" + ", ".join(f"{c:g}" for c in p) + ")"


# ---------------------------------------------------------------------------- normals under points
#: Point-face pairs tested at once by :func:`normals_under` (memory: about 100 bytes each).
_CHUNK_PAIRS = 1_000_000


def nearest_points(mesh: TriangleMesh, points: Array) -> tuple[NDArray[np.intp], Array, Array]:
    """The nearest surface point of the mesh to each of ``points`` (k, 3).

    Exact and vectorised: a point's nearest vertex bounds its distance to the surface
    (every vertex is on it), so only the faces whose bounding boxes come that close
    are tested, by the region test of :func:`...core.surfaces.locate.closest_on_triangles`.

    Returns
    -------
    faces : ndarray of int, shape (k,)
    barycentric : ndarray, shape (k, 3)
    distance : ndarray, shape (k,)
    """
    p = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    v, f = mesh.vertices, mesh.faces
    on_surface = v[np.unique(f)]
    corners = v[f]  # (m, 3, 3)
    lo, hi = corners.min(axis=1), corners.max(axis=1)
    k = len(p)
    face_out = np.zeros(k, dtype=np.intp)
    bary_out = np.zeros((k, 3))
    dist_out = np.full(k, np.inf)
    step = max(1, _CHUNK_PAIRS // max(len(f), len(on_surface)))
    for start in range(0, k, step):
        q = p[start:start + step]
        # An upper bound of the distance to the surface: the nearest vertex.
        d2 = ((q[:, None, :] - on_surface[None, :, :]) ** 2).sum(axis=2)
        bound = np.sqrt(d2.min(axis=1)) * (1 + 1e-12) + 1e-300
        gap = np.maximum(lo[None] - q[:, None], 0.0) + np.maximum(q[:, None] - hi[None], 0.0)  # (c, m, 3)
        qi, fi = np.nonzero((gap ** 2).sum(axis=2) <= (bound ** 2)[:, None])
        near, bary = closest_on_triangles(q[qi], corners[fi, 0], corners[fi, 1], corners[fi, 2])
        d = np.linalg.norm(near - q[qi], axis=1)
        # The best face of each point: sort by (point, distance), take each point's first.
        order = np.lexsort((d, qi))
        first = order[np.r_[True, qi[order][1:] != qi[order][:-1]]]
        rows = start + qi[first]
        face_out[rows], bary_out[rows], dist_out[rows] = fi[first], bary[first], d[first]
    bary_out = np.clip(bary_out, 0.0, 1.0)
    bary_out /= bary_out.sum(axis=1, keepdims=True)
    return face_out, bary_out, dist_out


def normals_under(mesh: TriangleMesh, points: Array) -> tuple[Array, Array]:
    """The surface normal under each of ``points`` (k, 3): the vertex normals of the
    nearest point's face weighted as that point is (smooth across faces), and the
    distance to the surface; shapes (k, 3), (k,).  Where the weighted normals cancel,
    the face's own normal is used."""
    faces, bary, dist = nearest_points(mesh, points)
    vn = mesh.vertex_normals[mesh.faces[faces]]  # (k, 3, 3)
    n = np.einsum("kc,kcj->kj", bary, vn)
    length = np.linalg.norm(n, axis=1)
    weak = length < 1e-9
    n[weak] = mesh.face_normals[faces[weak]]
    length[weak] = 1.0
    return n / length[:, None], dist


__all__ = [
    "SURFACE_TYPES", "Surface", "clear_cache", "end_point", "is_surface_object", "nearest_points", "normals_under",
    "prepare", "read_surface", "surface_object", "surface_of_up", "surface_up",
]
