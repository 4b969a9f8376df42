"""A triangle mesh prepared for paths on it: edges, their faces, components, normals.

:class:`TriangleMesh` checks what it is given (finite vertices, faces that index them)
and prepares, once, what every surface path needs: the unique edges with their
lengths, the faces on each side of an edge, the connected pieces, face and vertex
normals.  Faces of zero area are left out (said), and an edge shared by more than two
faces (non-manifold) is treated as a boundary: a path may run along it, never across.
Preparing an 80 000-triangle mesh takes some tens of milliseconds; a mesh is prepared
once and kept by whoever asks for paths on it (the scene side caches it per mesh).
"""

from __future__ import annotations

import dataclasses
import functools

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..checks import float_array
from ..errors import PathError
from ..messages import Message

Array = NDArray[np.float64]
Index = NDArray[np.intp]

#: A face whose area is below this fraction of the mesh's typical (median) face area
#: is degenerate: it has no direction of its own and is left out.
DEGENERATE_AREA = 1e-12


@dataclasses.dataclass(frozen=True, eq=False)
class TriangleMesh:
    """Vertices and triangles, checked and prepared.

    Attributes
    ----------
    vertices : ndarray, shape (n, 3)
        World space (scene units).
    faces : ndarray of int, shape (m, 3)
        Vertex indices of each triangle (degenerate ones removed).
    name : str
        For messages ("the mesh 'Terrain'").
    messages : list of Message
        What preparing found (faces left out, non-manifold edges).
    corner_uv : ndarray, shape (m, 3, 2), or None
        The (u, v) of each face corner from a UV map (for the ``uv`` method), if given.
    """

    vertices: Array
    faces: Index
    name: str
    messages: list[Message]
    corner_uv: Array | None = None

    @classmethod
    def from_arrays(cls, vertices: ArrayLike, faces: ArrayLike, name: str = "the mesh",
                    corner_uv: ArrayLike | None = None) -> TriangleMesh:
        """Check and prepare a mesh.

        Parameters
        ----------
        vertices : array_like, shape (n, 3)
        faces : array_like of int, shape (m, 3)
            Triangles (split n-gons before: the scene side triangulates).
        name : str
        corner_uv : array_like, shape (m, 3, 2), optional
            A UV map: the (u, v) of each corner of each face, in the order of ``faces``.

        Raises
        ------
        PathError
            No faces, a vertex that is not finite (named by index), a face naming a
            vertex that does not exist, no face of any area.
        """
        v = float_array(vertices, "vertices")
        if v.ndim != 2 or v.shape[1] != 3:
            raise PathError(f"{name}: `vertices` must have shape (n, 3), got {v.shape}.", "vertices")
        bad = np.flatnonzero(~np.isfinite(v).all(axis=1))
        if bad.size:
            raise PathError(f"{name}: vertex {int(bad[0])} is not finite ({v[bad[0]].tolist()}).", "vertices")
        f = np.asarray(faces)
        if f.size == 0:
            raise PathError(f"{name} has no faces: a path on a surface needs triangles.", "faces")
        if f.ndim != 2 or f.shape[1] != 3 or f.dtype.kind not in "iu":
            raise PathError(f"{name}: `faces` must be (m, 3) vertex indices, got {f.shape} of {f.dtype}.", "faces")
        f = f.astype(np.intp)
        if f.min() < 0 or f.max() >= len(v):
            i = int(np.flatnonzero((f < 0).any(axis=1) | (f >= len(v)).any(axis=1))[0])
            raise PathError(f"{name}: face {i} names a vertex that does not exist ({f[i].tolist()}).", "faces")
        uv = None
        if corner_uv is not None:
            uv = float_array(corner_uv, "corner_uv")
            if uv.shape != (len(f), 3, 2) or not np.isfinite(uv).all():
                raise PathError(f"{name}: `corner_uv` must be finite (u, v) per face corner, shape ({len(f)}, 3, 2), "
                                f"got {uv.shape}.", "corner_uv")
        messages: list[Message] = []
        area = 0.5 * np.linalg.norm(np.cross(v[f[:, 1]] - v[f[:, 0]], v[f[:, 2]] - v[f[:, 0]]), axis=1)
        repeated = (f[:, 0] == f[:, 1]) | (f[:, 1] == f[:, 2]) | (f[:, 2] == f[:, 0])
        typical = float(np.median(area[~repeated])) if (~repeated).any() else 0.0
        degenerate = repeated | (area <= DEGENERATE_AREA * typical)
        if degenerate.all():
            raise PathError(f"{name}: every face has zero area; there is no surface.", "faces")
        if degenerate.any():
            messages.append(Message.info(
                f"{name}: {int(degenerate.sum())} face(s) of zero area (face {int(np.flatnonzero(degenerate)[0])} ...) "
                "were left out."
            ))
            f = f[~degenerate]
            uv = None if uv is None else uv[~degenerate]
        mesh = cls(v, f, name, messages, uv)
        nonmanifold = mesh.edge_face_count > 2
        if nonmanifold.any():
            a, b = mesh.edges[np.flatnonzero(nonmanifold)[0]]
            messages.append(Message.warning(
                f"{name}: {int(nonmanifold.sum())} edge(s) have more than two faces (the first between vertices {a} and "
                f"{b}); a path runs along them, never across."
            ))
        return mesh

    # ------------------------------------------------------------------ edges
    @functools.cached_property
    def _edge_table(self) -> tuple[Index, NDArray[np.int64], Index, Index]:
        f = self.faces
        # Edge k of a face joins its corners k and k + 1.
        a = f.ravel()
        b = np.roll(f, -1, axis=1).ravel()
        lo, hi = np.minimum(a, b), np.maximum(a, b)
        n = np.int64(len(self.vertices))
        keys = lo.astype(np.int64) * n + hi
        unique, inverse, counts = np.unique(keys, return_inverse=True, return_counts=True)
        edges = np.column_stack([unique // n, unique % n]).astype(np.intp)
        return edges, unique, inverse.reshape(-1, 3), counts

    @property
    def edges(self) -> Index:
        """Unique edges, shape (e, 2), smaller vertex first."""
        return self._edge_table[0]

    @property
    def face_edges(self) -> Index:
        """Edge index of each face's edges, shape (m, 3): edge k joins corners k, k + 1."""
        return self._edge_table[2]

    @property
    def edge_face_count(self) -> Index:
        """How many faces share each edge, shape (e,): 1 on a boundary, 2 inside."""
        return self._edge_table[3]

    @functools.cached_property
    def edge_faces(self) -> Index:
        """The two faces of each edge, shape (e, 2); -1 where there is none (a boundary)
        -- and for a non-manifold edge, which no path crosses."""
        fe = self.face_edges.ravel()
        face = np.repeat(np.arange(len(self.faces)), 3)
        order = np.argsort(fe, kind="stable")
        fe, face = fe[order], face[order]
        out = np.full((len(self.edges), 2), -1, dtype=np.intp)
        first = np.ones(len(fe), dtype=bool)
        first[1:] = fe[1:] != fe[:-1]
        out[fe[first], 0] = face[first]
        second = ~first
        out[fe[second], 1] = face[second]
        out[self.edge_face_count > 2] = -1
        return out

    @functools.cached_property
    def edge_lengths(self) -> Array:
        v = self.vertices
        return np.linalg.norm(v[self.edges[:, 1]] - v[self.edges[:, 0]], axis=1)

    def edge_index(self, a: int, b: int) -> int:
        """The index of the edge joining vertices ``a`` and ``b``, or -1."""
        lo, hi = (a, b) if a < b else (b, a)
        key = np.int64(lo) * len(self.vertices) + hi
        keys = self._edge_table[1]
        i = int(np.searchsorted(keys, key))
        return i if i < len(keys) and keys[i] == key else -1

    @functools.cached_property
    def face_boxes(self) -> tuple[Array, Array]:
        """Each face's bounding box: lower and upper corners, shapes (m, 3) and (m, 3)."""
        corners = self.vertices[self.faces]
        return corners.min(axis=1), corners.max(axis=1)

    @functools.cached_property
    def used_vertices(self) -> Index:
        """The vertices that are a corner of some face, shape (k,)."""
        return np.unique(self.faces)

    @functools.cached_property
    def _vertex_face_table(self) -> tuple[Index, Index]:
        corner_vertex = self.faces.ravel()
        order = np.argsort(corner_vertex, kind="stable")
        indptr = np.zeros(len(self.vertices) + 1, dtype=np.intp)
        np.add.at(indptr, corner_vertex + 1, 1)
        return np.cumsum(indptr), (order // 3).astype(np.intp)

    def vertex_faces(self, v: int) -> Index:
        """The faces that have vertex ``v`` as a corner, shape (k,)."""
        indptr, faces = self._vertex_face_table
        return faces[indptr[v]:indptr[v + 1]]

    def across(self, face: int, a: int, b: int) -> int:
        """The face on the other side of edge (a, b) of ``face``, or -1 (a boundary, or a
        non-manifold edge, which no path crosses)."""
        e = self.edge_index(a, b)
        if e < 0:
            return -1
        f0, f1 = self.edge_faces[e]
        return int(f1 if f0 == face else f0) if face in (f0, f1) else -1

    # ------------------------------------------------------------------ pieces and normals
    @functools.cached_property
    def components(self) -> Index:
        """The connected piece of each vertex, shape (n,) (vertices in no face: -1)."""
        n = len(self.vertices)
        parent = np.arange(n)
        e = self.edges
        # Union-find by repeated pointer jumping: vectorised, a few passes for any mesh.
        while True:
            a, b = parent[e[:, 0]], parent[e[:, 1]]
            low = np.minimum(a, b)
            changed = (a != b)
            if not changed.any():
                break
            np.minimum.at(parent, a, low)
            np.minimum.at(parent, b, low)
            parent = parent[parent]
        label = np.full(n, -1, dtype=np.intp)
        used = np.zeros(n, dtype=bool)
        used[self.faces.ravel()] = True
        _, label[used] = np.unique(parent[used], return_inverse=True)
        return label

    @functools.cached_property
    def face_normals(self) -> Array:
        """Unit normal of each face, shape (m, 3) (by the order of its corners)."""
        v, f = self.vertices, self.faces
        n = np.cross(v[f[:, 1]] - v[f[:, 0]], v[f[:, 2]] - v[f[:, 0]])
        return n / np.linalg.norm(n, axis=1, keepdims=True)

    @functools.cached_property
    def face_areas(self) -> Array:
        v, f = self.vertices, self.faces
        return 0.5 * np.linalg.norm(np.cross(v[f[:, 1]] - v[f[:, 0]], v[f[:, 2]] - v[f[:, 0]]), axis=1)

    @functools.cached_property
    def vertex_normals(self) -> Array:
        """Area-weighted unit normal at each vertex, shape (n, 3) (zero for a vertex in no face)."""
        acc = np.zeros_like(self.vertices)
        weighted = self.face_normals * self.face_areas[:, None]
        for k in range(3):
            np.add.at(acc, self.faces[:, k], weighted)
        length = np.linalg.norm(acc, axis=1, keepdims=True)
        return np.divide(acc, length, out=np.zeros_like(acc), where=length > 0)

    @functools.cached_property
    def size(self) -> float:
        """The largest extent of the mesh's bounding box (scene units; 1 for a point)."""
        return float(np.ptp(self.vertices[np.unique(self.faces)], axis=0).max()) or 1.0

    def __repr__(self) -> str:
        return f"TriangleMesh({self.name!r}, {len(self.vertices)} vertices, {len(self.faces)} faces)"


__all__ = ["DEGENERATE_AREA", "TriangleMesh"]
