"""Bad input to surface paths: each gets a clear message (an error naming what is wrong,
or a warning beside a result that is still right).

No faces, a NaN vertex, a face naming a missing vertex, faces of zero area (left out,
said, the path still right across them), non-manifold edges (said, naming the edge; a
path never crosses them), the ends on separate pieces, start equal to end, an end far
from the surface (a warning with its distance), unknown methods and misplaced ends.
"""

from __future__ import annotations

import meshes
import numpy as np
import pytest

from pathglide.core.errors import InvalidParameterError, PathError
from pathglide.core.surfaces.mesh import TriangleMesh
from pathglide.core.surfaces.route import surface_path


def test_no_faces() -> None:
    v, _ = meshes.grid(3)
    with pytest.raises(PathError, match="Empty has no faces"):
        TriangleMesh.from_arrays(v, np.zeros((0, 3), dtype=int), "Empty")


def test_nan_vertex_is_named() -> None:
    v, f = meshes.grid(4)
    v[5, 1] = np.nan
    with pytest.raises(PathError, match=r"Bad: vertex 5 is not finite"):
        TriangleMesh.from_arrays(v, f, "Bad")


def test_face_naming_a_missing_vertex() -> None:
    v, f = meshes.grid(3)
    f[2, 1] = 99
    with pytest.raises(PathError, match=r"face 2 names a vertex that does not exist"):
        TriangleMesh.from_arrays(v, f, "Bad")


def test_faces_of_zero_area_are_left_out_and_said() -> None:
    v, f = meshes.grid(11)
    # A sliver along an edge (three collinear corners) and a face with a repeated corner.
    extra = np.array([[0, 1, 2], [5, 5, 16]])
    mesh = TriangleMesh.from_arrays(v, np.concatenate([f, extra]), "Grid")
    assert len(mesh.faces) == len(f)
    assert any(m.level == "INFO" and "2 face(s) of zero area" in m.text for m in mesh.messages)
    w = surface_path(mesh, [0.01, 0.02, 0], [0.93, 0.61, 0]).walk
    assert w.length == pytest.approx(np.hypot(0.92, 0.59), rel=1e-12)


def test_every_face_of_zero_area() -> None:
    v = np.array([[0, 0, 0], [1, 0, 0], [2, 0, 0]], dtype=float)
    with pytest.raises(PathError, match="every face has zero area"):
        TriangleMesh.from_arrays(v, [[0, 1, 2]], "Line")


def book() -> tuple[np.ndarray, np.ndarray]:
    """Three unit pages on the spine from (0, 0, 0) to (0, 1, 0): x > 0 flat, and two
    standing up at +-45 degrees (the spine edge has three faces: non-manifold)."""
    spine = np.array([[0, 0, 0], [0, 1, 0]], dtype=float)
    pages = []
    for angle in (0.0, 0.75 * np.pi, 1.25 * np.pi):
        d = np.array([np.cos(angle), 0.0, np.sin(angle)])
        pages.append(spine + d)
    v = np.concatenate([spine, *pages])
    f = []
    for k in range(3):
        a, b = 2 + 2 * k, 3 + 2 * k
        f += [[0, a, b], [0, b, 1]]
    return v, np.array(f)


def test_non_manifold_edge_is_named_and_never_crossed() -> None:
    v, f = book()
    mesh = TriangleMesh.from_arrays(v, f, "Book")
    warning = [m for m in mesh.messages if m.level == "WARNING"]
    assert warning and "more than two faces" in warning[0].text and "vertices 0 and 1" in warning[0].text
    # From the flat page to a standing one: a path on the surface, through an end of the
    # spine (it may run along the spine, never across it), never shorter than across it.
    a = np.array([0.6, 0.5, 0.0])
    d = np.array([np.cos(0.75 * np.pi), 0.0, np.sin(0.75 * np.pi)])
    b = np.array([0, 0.3, 0]) + 0.4 * d
    try:
        w = surface_path(mesh, a, b).walk
    except PathError as e:
        assert "Book" in str(e) or "edge" in str(e)
        return
    assert meshes.path_off_surface(w.points, v, f) <= 1e-12
    across = np.hypot(0.6 + 0.4, 0.2)  # unfolded flat across the spine
    assert w.length >= across * (1 - 1e-12)


def test_a_hole_is_gone_round() -> None:
    v, f = meshes.grid(21, hole=(0.3, 0.7, 0.3, 0.7))
    mesh = TriangleMesh.from_arrays(v, f, "Holed")
    w = surface_path(mesh, [0.51, 0.12, 0], [0.49, 0.88, 0]).walk
    assert meshes.path_off_surface(w.points, v, f) <= 1e-12
    assert w.length > 0.76


@pytest.mark.parametrize("method", ["geodesic", "greedy"])
def test_ends_on_separate_pieces(method: str) -> None:
    v1, f1 = meshes.grid(5)
    v2, f2 = meshes.grid(5)
    v2 = v2 + [3.0, 0, 0]
    mesh = TriangleMesh.from_arrays(np.concatenate([v1, v2]), np.concatenate([f1, f2 + len(v1)]), "Islands")
    with pytest.raises(PathError, match="separate pieces") as err:
        surface_path(mesh, [0.5, 0.5, 0], [3.5, 0.5, 0], method)
    assert err.value.parameter == "to"
    # On one piece it works.
    assert surface_path(mesh, [3.1, 0.2, 0], [3.5, 0.53, 0], method).walk.length == pytest.approx(
        np.hypot(0.4, 0.33), rel=1e-9)


@pytest.mark.parametrize("method", ["geodesic", "plane", "greedy"])
def test_start_equal_to_end(method: str) -> None:
    v, f = meshes.terrain(11)
    mesh = TriangleMesh.from_arrays(v, f, "Terrain")
    p = meshes.on_heightfield(v, f, 0.33, 0.41)
    with pytest.raises(PathError, match="same point"):
        surface_path(mesh, p, p, method)
    # Two points above the same surface point snap to one: the same refusal.
    v, f = meshes.grid(11)
    floor = TriangleMesh.from_arrays(v, f, "Floor")
    with pytest.raises(PathError, match="same point"):
        surface_path(floor, [0.33, 0.41, 0.01], [0.33, 0.41, 0.02], method)


def test_end_far_from_the_surface_is_warned_with_its_distance() -> None:
    v, f = meshes.grid(11)
    mesh = TriangleMesh.from_arrays(v, f, "Floor")
    path = surface_path(mesh, [0.23, 0.21, 0.0], [0.73, 0.61, 3.5])
    assert path.end_distance == pytest.approx(3.5, rel=1e-12)
    assert path.start_distance == pytest.approx(0.0, abs=1e-15)
    far = [m for m in path.messages if m.level == "WARNING"]
    assert len(far) == 1 and "`to` is 3.5 from Floor" in far[0].text
    np.testing.assert_allclose(path.walk.points[-1], [0.73, 0.61, 0.0], atol=1e-12)
    # Beside the mesh: the nearest point is on its border, the distance says how far.
    path = surface_path(mesh, [1.3, 0.53, 0.4], [0.23, 0.47, 0.0])
    assert path.start_distance == pytest.approx(0.5, rel=1e-12)
    assert any("`from` is 0.5 from Floor" in m.text for m in path.messages)
    # Near: no warning.
    assert not surface_path(mesh, [0.23, 0.21, 0.01], [0.73, 0.61, 0.0]).messages


def test_point_that_is_not_finite() -> None:
    v, f = meshes.grid(5)
    mesh = TriangleMesh.from_arrays(v, f, "Floor")
    with pytest.raises((PathError, InvalidParameterError), match="from"):
        surface_path(mesh, [np.nan, 0, 0], [0.5, 0.5, 0])


def test_methods_and_ends() -> None:
    v, f = meshes.grid(5)
    mesh = TriangleMesh.from_arrays(v, f, "Floor")
    with pytest.raises(InvalidParameterError, match="method"):
        surface_path(mesh, [0.1, 0.1, 0], [0.5, 0.5, 0], "shrinkwrap")
    with pytest.raises(InvalidParameterError, match="give `to`"):
        surface_path(mesh, [0.1, 0.1, 0], None, "geodesic")
    with pytest.raises(InvalidParameterError, match="give no `to`"):
        surface_path(mesh, [0.1, 0.1, 0], [0.5, 0.5, 0], "descent")
    with pytest.raises(InvalidParameterError, match="max_length"):
        surface_path(mesh, [0.1, 0.1, 0], method="descent", max_length=-1.0)


def test_pinched_vertex_is_passed_or_named() -> None:
    """Two triangles touching at one vertex (a bow-tie): one piece, so the path passes
    through that vertex -- or, if it cannot, the message names the mesh."""
    v = np.array([[0, 0, 0], [1, -0.5, 0], [1, 0.5, 0], [-1, -0.5, 0], [-1, 0.5, 0]], dtype=float)
    mesh = TriangleMesh.from_arrays(v, [[0, 1, 2], [0, 4, 3]], "Bowtie")
    try:
        w = surface_path(mesh, [0.7, 0.1, 0], [-0.7, -0.1, 0]).walk
    except PathError as e:
        assert "Bowtie" in str(e)
        return
    assert w.length == pytest.approx(2 * np.hypot(0.7, 0.1), rel=1e-12)
