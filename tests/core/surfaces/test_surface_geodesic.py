"""The ``geodesic`` method against exact polyhedral geodesics and closed forms.

References (none of them Pathglide): pygeodesic's exact MMP geodesic and potpourri3d's
EdgeFlip solver on icospheres, heightfield terrains with a mountain between the ends and
a flat grid with a hole; the great circle on the unit sphere (the icosphere is inscribed
in it, so its geodesics between vertices are no longer than the great circle, and no
shorter than the great circle times the icosphere's inradius); the straight segment on a
flat grid.  Every path point -- and the midpoint of every piece -- is on the surface, by
a point-triangle distance written for the tests (``meshes.distance_to_mesh``).
"""

from __future__ import annotations

import math

import meshes
import numpy as np
import pytest
import surface_reference

from pathglide.core.surfaces.geodesic import geodesic
from pathglide.core.surfaces.locate import SurfacePoint
from pathglide.core.surfaces.mesh import TriangleMesh
from pathglide.core.surfaces.route import surface_path

#: The issue's requirement: within 1 % of the exact polyhedral geodesic.
REQUIRED = 1e-2
PAIRS = 20

MESHES = {
    "icosphere-3": lambda: meshes.icosphere(3),
    "icosphere-4": lambda: meshes.icosphere(4),
    "terrain-41": lambda: meshes.terrain(41),
    "terrain-61-steep": lambda: meshes.terrain(61, mountain=0.6, ripple=0.04),
    "grid-with-hole": lambda: meshes.grid(31, hole=(0.3, 0.7, 0.2, 0.8)),
}


@pytest.fixture(scope="module", params=list(MESHES))
def case(request: pytest.FixtureRequest) -> tuple[str, TriangleMesh, surface_reference.Pairs, list]:
    """A mesh, 20 random pairs with their exact distances, and Pathglide's path of each."""
    v, f = MESHES[request.param]()
    mesh = TriangleMesh.from_arrays(v, f, request.param)
    pairs = surface_reference.exact_pairs(v, f, PAIRS, seed=len(request.param))
    paths = []
    for i in range(PAIRS):
        (_, _, a), (_, _, b) = pairs.ends(i)
        paths.append(surface_path(mesh, a, b))
    return request.param, mesh, pairs, paths


def test_geodesic_is_within_one_percent_of_exact(case) -> None:
    name, _, pairs, paths = case
    length = np.array([p.walk.length for p in paths])
    err = length / pairs.exact - 1.0
    # No path on the surface is shorter than the shortest one.
    assert err.min() >= -1e-9, f"{name}: a path {err.min():.2e} shorter than the exact geodesic"
    assert err.max() <= REQUIRED, f"{name}: worst {err.max():.3%} over exact (pair {int(err.argmax())})"


def test_geodesic_path_lies_on_the_surface(case) -> None:
    name, mesh, pairs, paths = case
    for i, path in enumerate(paths):
        w = path.walk
        (_, _, a), (_, _, b) = pairs.ends(i)
        assert meshes.path_off_surface(w.points, pairs.vertices, pairs.faces) <= 1e-9 * mesh.size, f"{name}, pair {i}"
        np.testing.assert_allclose(w.points[[0, -1]], [a, b], atol=1e-12 * mesh.size)
        assert w.length == pytest.approx(meshes.polyline_length(w.points), rel=1e-12)
        np.testing.assert_allclose(np.linalg.norm(w.normals, axis=1), 1.0, atol=1e-12)
        assert path.method == "geodesic" and w.stop is None
        assert path.start_distance <= 1e-12 and path.end_distance <= 1e-12


def test_geodesic_support_rebuilds_its_points(case) -> None:
    """Each point is the weighted sum of the mesh vertices its support names."""
    _, mesh, pairs, paths = case
    for path in paths:
        w = path.walk
        assert len(w.support) == len(w.points)
        rebuilt = np.array([np.asarray(wt) @ pairs.vertices[list(ids)] for ids, wt in w.support])
        np.testing.assert_allclose(rebuilt, w.points, atol=1e-12 * mesh.size)
        assert all(min(wt) >= -1e-12 and abs(sum(wt) - 1.0) < 1e-12 for _, wt in w.support)


def test_geodesic_agrees_with_edge_flip(case) -> None:
    name, _, pairs, paths = case
    flip, _ = pairs.edge_flip()
    ours = np.array([p.walk.length for p in paths])
    assert np.all(flip >= pairs.exact * (1 - 1e-9))  # the reference is sound
    assert np.abs(ours - flip).max() <= REQUIRED * pairs.exact.max(), name


def test_geodesic_from_surface_points_directly() -> None:
    """``geodesic`` takes SurfacePoints (face, barycentric) as well as the router does."""
    v, f = meshes.icosphere(2)
    mesh = TriangleMesh.from_arrays(v, f, "ico")
    pairs = surface_reference.exact_pairs(v, f, 5, seed=3)
    for i in range(5):
        (fa, wa, pa), (fb, wb, pb) = pairs.ends(i)
        walk = geodesic(mesh, SurfacePoint(fa, wa, pa, 0.0), SurfacePoint(fb, wb, pb, 0.0))
        assert walk.length == pytest.approx(pairs.exact[i], rel=REQUIRED)
        assert walk.length >= pairs.exact[i] * (1 - 1e-9)


@pytest.mark.parametrize("k", [3, 4])
def test_icosphere_between_great_circle_bounds(k: int) -> None:
    """Vertex to vertex on the inscribed icosphere: r_in * great circle <= exact <= ours,
    and exact <= great circle (the nearest-point map onto a convex body shortens paths)."""
    import pygeodesic.geodesic as pg

    v, f = meshes.icosphere(k)
    mesh = TriangleMesh.from_arrays(v, f, "ico")
    a, b, c = v[f[:, 0]], v[f[:, 1]], v[f[:, 2]]
    n = np.cross(b - a, c - a)
    r_in = float((np.abs(np.einsum("ij,ij->i", a, n)) / np.linalg.norm(n, axis=1)).min())
    rng = np.random.default_rng(k)
    solver = pg.PyGeodesicAlgorithmExact(v, f)
    for _ in range(10):
        i, j = rng.choice(len(v), 2, replace=False)
        gc = meshes.great_circle(v[i], v[j])
        exact = solver.geodesicDistance(int(i), int(j))[0]
        ours = surface_path(mesh, v[i], v[j]).walk.length
        assert r_in * gc <= exact <= gc * (1 + 1e-12)
        assert exact * (1 - 1e-9) <= ours <= exact * (1 + REQUIRED)
        # Shorter than the great circle by about the sagitta of the faces (k = 3: < 0.5 %).
        assert gc - ours <= (1 - r_in) * gc + 1e-12


def test_antipodal_vertices_on_icosphere() -> None:
    """Opposite vertices (the icosahedron's own): many shortest paths, all of one length."""
    import pygeodesic.geodesic as pg

    v, f = meshes.icosphere(3)
    mesh = TriangleMesh.from_arrays(v, f, "ico")
    exact = pg.PyGeodesicAlgorithmExact(v, f).geodesicDistance(0, 3)[0]
    np.testing.assert_allclose(v[0], -v[3], atol=1e-15)
    ours = surface_path(mesh, v[0], v[3]).walk.length
    assert exact <= math.pi
    assert ours == pytest.approx(exact, rel=REQUIRED) and ours >= exact * (1 - 1e-9)


def test_flat_grid_is_the_straight_segment() -> None:
    v, f = meshes.grid(21, 11, size=(2.0, 1.0))
    mesh = TriangleMesh.from_arrays(v, f, "grid")
    rng = np.random.default_rng(4)
    for _ in range(10):
        a, b = np.column_stack([rng.uniform(0, 2, 2), rng.uniform(0, 1, 2), np.zeros(2)])
        w = surface_path(mesh, a, b).walk
        assert w.length == pytest.approx(float(np.linalg.norm(b - a)), rel=1e-12)
        d = b - a
        off_line = np.abs(np.cross(w.points - a, d)[:, 2]) / np.linalg.norm(d)
        assert off_line.max() <= 1e-12
        np.testing.assert_allclose(w.normals, np.tile([0, 0, 1.0], (len(w.points), 1)), atol=1e-12)


def test_grid_with_hole_goes_round_its_corners() -> None:
    """Around a square hole the shortest path is straight to a corner of it, along its
    side and on, round whichever side is shorter."""
    v, f = meshes.grid(21, size=(1.0, 1.0), hole=(0.3, 0.7, 0.3, 0.7))
    mesh = TriangleMesh.from_arrays(v, f, "holed")
    a, b = np.array([0.52, 0.11, 0.0]), np.array([0.46, 0.93, 0.0])
    expected = min(
        np.linalg.norm(np.array([x, 0.3, 0]) - a) + 0.4 + np.linalg.norm(b - np.array([x, 0.7, 0]))
        for x in (0.3, 0.7))
    w = surface_path(mesh, a, b).walk
    assert w.length == pytest.approx(expected, rel=1e-12)
    assert meshes.path_off_surface(w.points, v, f) <= 1e-12


SQUARE = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], dtype=float)


@pytest.mark.parametrize("a, b", [
    (SQUARE[0], [0.8, 0.3, 0.0]),  # from a vertex
    ([0.8, 0.3, 0.0], SQUARE[0]),  # to a vertex
    (SQUARE[0], SQUARE[2]),  # vertex to vertex along the diagonal edge
    ([0.5, 0.5, 0.0], [0.8, 0.3, 0.0]),  # from a point on an edge
    ([0.8, 0.3, 0.0], [0.5, 0.5, 0.0]),  # to a point on an edge
    ([0.5, 0.0, 0.0], [0.0, 0.5, 0.0]),  # boundary edge to boundary edge
])
def test_ends_on_vertices_and_edges(a, b) -> None:
    """Ends snapped onto a vertex or an edge (an object standing on a vertex, a path from
    a mesh vertex) are as good as ends inside a face: on a flat square, the segment."""
    mesh = TriangleMesh.from_arrays(SQUARE, [[0, 1, 2], [0, 2, 3]], "square")
    w = surface_path(mesh, a, b).walk
    assert w.length == pytest.approx(float(np.linalg.norm(np.subtract(b, a))), rel=1e-12)
