"""Exact and reference geodesics for the surface-path tests and benchmark, computed
once per mesh (independent of Pathglide).

- ``pygeodesic`` -- the exact polyhedral geodesic (Mitchell--Mount--Papadimitriou
  window propagation, Kirsanov's implementation);
- ``potpourri3d`` -- ``EdgeFlipGeodesicSolver`` (FlipOut, Sharp and Crane 2020): a
  locally shortest path from the edge-graph shortest path.

Both take vertex ids only: the random surface points are inserted into the mesh as
vertices first (:func:`meshes.split_at`, the same surface), so one solver set-up per
mesh serves every pair.  Both declare numpy >= 2 and are installed with ``--no-deps``
(see the Makefile); their wheels run on the numpy 1.26 that bpy needs.
"""

from __future__ import annotations

import dataclasses

import meshes
import numpy as np


@dataclasses.dataclass
class Pairs:
    """Random pairs of surface points on a mesh, with their exact geodesic distances.

    Attributes
    ----------
    vertices, faces : the mesh as given to the code under test.
    face, barycentric, position : shapes (2 k,), (2 k, 3), (2 k, 3): pair i is rows 2 i, 2 i + 1.
    exact : shape (k,), pygeodesic's distance of each pair.
    split_vertices, split_faces, split_ids : the mesh with the points as vertices.
    """

    vertices: np.ndarray
    faces: np.ndarray
    face: np.ndarray
    barycentric: np.ndarray
    position: np.ndarray
    exact: np.ndarray
    split_vertices: np.ndarray
    split_faces: np.ndarray
    split_ids: np.ndarray

    def __len__(self) -> int:
        return len(self.exact)

    def ends(self, i: int) -> tuple[tuple[int, np.ndarray, np.ndarray], tuple[int, np.ndarray, np.ndarray]]:
        """(face, barycentric, position) of each end of pair ``i``."""
        a, b = 2 * i, 2 * i + 1
        return ((int(self.face[a]), self.barycentric[a], self.position[a]),
                (int(self.face[b]), self.barycentric[b], self.position[b]))

    def edge_flip(self) -> tuple[np.ndarray, list[np.ndarray]]:
        """potpourri3d's EdgeFlip length of each pair, shape (k,), and its paths."""
        import potpourri3d as pp3d

        solver = pp3d.EdgeFlipGeodesicSolver(self.split_vertices, self.split_faces)
        paths = [solver.find_geodesic_path(int(self.split_ids[2 * i]), int(self.split_ids[2 * i + 1]))
                 for i in range(len(self))]
        return np.array([meshes.polyline_length(p) for p in paths]), paths


def exact_pairs(vertices: np.ndarray, faces: np.ndarray, count: int, seed: int = 0) -> Pairs:
    """``count`` random pairs of points inside faces of the mesh, and pygeodesic's exact
    distance between each."""
    import pygeodesic.geodesic as pg

    rng = np.random.default_rng(seed)
    face, w, pos = meshes.random_surface_points(rng, vertices, faces, 2 * count)
    sv, sf, ids = meshes.split_at(vertices, faces, face, pos)
    solver = pg.PyGeodesicAlgorithmExact(sv, sf)
    exact = np.array([solver.geodesicDistance(int(ids[2 * i]), int(ids[2 * i + 1]))[0] for i in range(count)])
    return Pairs(vertices, faces, face, w, pos, exact, sv, sf, ids)
