"""Properties of the geodesic between random points of small meshes (hypothesis).

For any two points of a connected mesh, the path found is no shorter than the straight
distance between them, no longer than the shortest path over the edges (scipy's
Dijkstra, the ends joined to the corners of their faces), the same length both ways
(to 1e-9 relative), straight within one face, and on the surface everywhere.

Points are drawn inside faces (each barycentric weight at least 1e-3); ends on edges
and vertices have their own tests in ``test_surface_geodesic.py``.
"""

from __future__ import annotations

import functools

import meshes
import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from pathglide.core.surfaces.geodesic import geodesic
from pathglide.core.surfaces.locate import SurfacePoint
from pathglide.core.surfaces.mesh import TriangleMesh

BUILDERS = {
    "terrain-21": lambda: meshes.terrain(21),
    "icosphere-2": lambda: meshes.icosphere(2),
    "steep-terrain-17": lambda: meshes.terrain(17, mountain=0.8, ripple=0.05),
    "grid-with-hole": lambda: meshes.grid(17, hole=(0.25, 0.75, 0.3, 0.6)),
}


@functools.cache
def prepared(name: str) -> tuple[np.ndarray, np.ndarray, TriangleMesh]:
    v, f = BUILDERS[name]()
    return v, f, TriangleMesh.from_arrays(v, f, name)


@st.composite
def surface_points(draw: st.DrawFn, name: str) -> SurfacePoint:
    v, f, _ = prepared(name)
    face = draw(st.integers(0, len(f) - 1))
    w = np.array(draw(st.lists(st.floats(1e-3, 1.0), min_size=3, max_size=3)))
    w /= w.sum()
    return SurfacePoint(face, w, w @ v[f[face]], 0.0)


@st.composite
def pairs(draw: st.DrawFn) -> tuple[str, SurfacePoint, SurfacePoint]:
    name = draw(st.sampled_from(sorted(BUILDERS)))
    a = draw(surface_points(name))
    b = draw(surface_points(name))
    size = prepared(name)[2].size
    if np.linalg.norm(a.position - b.position) < 1e-6 * size:
        b = draw(surface_points(name).filter(lambda p: np.linalg.norm(p.position - a.position) >= 1e-6 * size))
    return name, a, b


@given(pairs())
def test_between_straight_distance_and_edge_path(case) -> None:
    name, a, b = case
    v, f, mesh = prepared(name)
    length = geodesic(mesh, a, b).length
    straight = float(np.linalg.norm(b.position - a.position))
    over_edges = meshes.edge_dijkstra(v, f, (a.face, a.position), (b.face, b.position))
    assert straight * (1 - 1e-12) <= length <= over_edges * (1 + 1e-12), name


@given(pairs())
def test_reversed_ends_same_length(case) -> None:
    name, a, b = case
    mesh = prepared(name)[2]
    there, back = geodesic(mesh, a, b), geodesic(mesh, b, a)
    assert back.length == pytest.approx(there.length, rel=1e-9), name


@given(pairs())
def test_path_on_the_surface(case) -> None:
    name, a, b = case
    v, f, mesh = prepared(name)
    w = geodesic(mesh, a, b)
    assert meshes.path_off_surface(w.points, v, f) <= 1e-9 * mesh.size
    np.testing.assert_allclose(w.points[[0, -1]], [a.position, b.position], atol=1e-12 * mesh.size)


@given(st.sampled_from(sorted(BUILDERS)), st.data())
def test_within_one_face_straight(name: str, data: st.DataObject) -> None:
    v, f, mesh = prepared(name)
    a = data.draw(surface_points(name))
    w = np.array(data.draw(st.lists(st.floats(1e-3, 1.0), min_size=3, max_size=3)))
    w /= w.sum()
    b = SurfacePoint(a.face, w, w @ v[f[a.face]], 0.0)
    straight = float(np.linalg.norm(b.position - a.position))
    if straight < 1e-6 * mesh.size:
        return
    assert geodesic(mesh, a, b).length == pytest.approx(straight, rel=1e-12)
