"""The other methods of ``surface_path``: ``plane``, ``descent``, ``greedy`` and ``uv``.

- plane: every point within 1e-9 of the plane through both ends that contains the
  average of the surface normals at them; on the surface; no shorter than the exact
  geodesic (pygeodesic); a cut that does not join the ends is refused;
- descent: height never increases, the stop is one of "minimum", "boundary", "length"
  and is the right one on a bowl, a tilted plane and with a short limit;
- greedy: reaches the goal over a terrain's mountain, and stops with a message saying
  where in a pocket it cannot leave (a C-shaped mesh) -- never hangs;
- uv: a segment in a NURBS surface's (u, v) domain is on the surface evaluated
  independently (scipy B-splines on the clamped knots, rational by homogeneous
  coordinates); on a UV sphere a segment of constant v keeps its height; a segment
  across a UV seam is refused with a message.
"""

from __future__ import annotations

import meshes
import numpy as np
import pytest
import surface_reference

from pathglide.core.errors import PathError
from pathglide.core.surfaces.mesh import TriangleMesh
from pathglide.core.surfaces.nurbs_surface import NurbsSurface
from pathglide.core.surfaces.route import surface_path


def on_terrain(x: float, y: float, **kw: float) -> np.ndarray:
    return np.array([x, y, float(meshes.terrain_height(np.array(x), np.array(y), **kw))])


@pytest.fixture(scope="module")
def ico3() -> tuple[TriangleMesh, surface_reference.Pairs]:
    v, f = meshes.icosphere(3)
    return TriangleMesh.from_arrays(v, f, "ico"), surface_reference.exact_pairs(v, f, 12, seed=7)


@pytest.fixture(scope="module")
def terrain41() -> tuple[TriangleMesh, surface_reference.Pairs]:
    v, f = meshes.terrain(41)
    return TriangleMesh.from_arrays(v, f, "Terrain"), surface_reference.exact_pairs(v, f, 12, seed=8)


# ---------------------------------------------------------------------------- plane
def assert_plane_path(path, mesh: TriangleMesh, vertices: np.ndarray, faces: np.ndarray) -> None:
    w = path.walk
    a, b = w.points[0], w.points[-1]
    n_avg = w.normals[0] + w.normals[-1]
    normal = np.cross(b - a, n_avg)
    normal /= np.linalg.norm(normal)
    assert np.abs((w.points - a) @ normal).max() <= 1e-9 * mesh.size
    assert meshes.path_off_surface(w.points, vertices, faces) <= 1e-9 * mesh.size


@pytest.mark.parametrize("which", ["ico3", "terrain41"])
def test_plane_path_is_coplanar_and_on_the_surface(which: str, request: pytest.FixtureRequest) -> None:
    mesh, pairs = request.getfixturevalue(which)
    for i in range(len(pairs)):
        (_, _, a), (_, _, b) = pairs.ends(i)
        try:
            path = surface_path(mesh, a, b, "plane")
        except PathError as e:  # a cut that does not join them is allowed, said clearly
            assert "plane" in str(e) and "try the geodesic method" in str(e)
            continue
        assert path.method == "plane"
        np.testing.assert_allclose(path.walk.points[[0, -1]], [a, b], atol=1e-12)
        assert_plane_path(path, mesh, pairs.vertices, pairs.faces)
        assert path.walk.length >= pairs.exact[i] * (1 - 1e-9)


def test_plane_on_sphere_is_a_great_circle_arc(ico3) -> None:
    """On a sphere the normals point from the centre: the cut is (nearly) a great circle,
    within 1 % of the exact geodesic, and a closed curve whose shorter arc is taken."""
    mesh, pairs = ico3
    for i in range(len(pairs)):
        (_, _, a), (_, _, b) = pairs.ends(i)
        path = surface_path(mesh, a, b, "plane")
        assert path.walk.length == pytest.approx(pairs.exact[i], rel=1e-2)
        assert any("shorter arc" in m.text for m in path.messages)


def test_plane_cut_blocked_by_a_hole() -> None:
    """On a flat grid the cut is the vertical plane through the ends: a hole on the line
    between them cuts it, and the other way round ends at the grid's border."""
    v, f = meshes.grid(21, hole=(0.4, 0.6, 0.3, 0.7))
    mesh = TriangleMesh.from_arrays(v, f, "Holed")
    with pytest.raises(PathError, match="does not join them") as err:
        surface_path(mesh, [0.52, 0.11, 0.0], [0.47, 0.93, 0.0], "plane")
    assert "Holed" in str(err.value)
    path = surface_path(mesh, [0.21, 0.11, 0.0], [0.27, 0.93, 0.0], "plane")  # beside the hole
    assert path.walk.length == pytest.approx(np.hypot(0.06, 0.82), rel=1e-12)


# ---------------------------------------------------------------------------- descent
def assert_descends(path, mesh: TriangleMesh, vertices: np.ndarray, faces: np.ndarray,
                    up: tuple[float, float, float] = (0.0, 0.0, 1.0)) -> None:
    w = path.walk
    height = w.points @ np.asarray(up)
    assert np.diff(height).max() <= 1e-12 * mesh.size, "the descent climbed"
    assert w.stop in ("minimum", "boundary", "length")
    assert path.end_distance is None and path.method == "descent"
    assert meshes.path_off_surface(w.points, vertices, faces) <= 1e-9 * mesh.size
    assert any(m.level == "INFO" and "descent stopped" in m.text for m in w.messages)


def test_descent_monotone_from_random_starts_on_terrain() -> None:
    v, f = meshes.terrain(41)
    mesh = TriangleMesh.from_arrays(v, f, "Terrain")
    rng = np.random.default_rng(11)
    stops = set()
    for x, y in rng.uniform(0.05, 0.95, (15, 2)):
        try:
            path = surface_path(mesh, on_terrain(x, y), method="descent")
        except PathError as e:  # started in a pit
            assert "Nothing leads down" in str(e)
            continue
        assert_descends(path, mesh, v, f)
        stops.add(path.walk.stop)
    assert stops <= {"minimum", "boundary", "length"} and stops


def test_descent_to_the_bottom_of_a_bowl() -> None:
    v, f = meshes.bowl(41)
    mesh = TriangleMesh.from_arrays(v, f, "Bowl")
    path = surface_path(mesh, [0.9, 0.85, 0.4], method="descent")
    assert_descends(path, mesh, v, f)
    assert path.walk.stop == "minimum"
    assert np.hypot(*(path.walk.points[-1, :2] - [0.5, 0.4])) <= 2 / 40  # within two cells


def test_descent_down_a_tilted_plane_is_straight_to_the_boundary() -> None:
    v, f = meshes.grid(21)
    v[:, 2] = 0.3 * v[:, 0] + 0.1 * v[:, 1]
    mesh = TriangleMesh.from_arrays(v, f, "Slope")
    start = np.array([0.83, 0.77, 0.3 * 0.83 + 0.1 * 0.77])
    path = surface_path(mesh, start, method="descent")
    assert_descends(path, mesh, v, f)
    assert path.walk.stop == "boundary"
    # Downhill in xy is against the gradient (0.3, 0.1): the walk is that straight line.
    d = (path.walk.points - start)[:, :2]
    assert np.abs(d[:, 0] * 0.1 - d[:, 1] * 0.3).max() <= 1e-12
    assert min(path.walk.points[-1, :2]) == pytest.approx(0.0, abs=1e-12)


def test_descent_stops_at_the_length_limit() -> None:
    v, f = meshes.grid(21)
    v[:, 2] = 0.3 * v[:, 0] + 0.1 * v[:, 1]
    mesh = TriangleMesh.from_arrays(v, f, "Slope")
    path = surface_path(mesh, [0.83, 0.77, 0.3 * 0.83 + 0.1 * 0.77], method="descent", max_length=0.2)
    assert path.walk.stop == "length"
    assert path.walk.length == pytest.approx(0.2, rel=1e-9)


def test_descent_with_another_up() -> None:
    """``up`` along +y on a terrain standing on its side: y never increases."""
    v, f = meshes.terrain(31)
    v = v[:, [0, 2, 1]]  # the heightfield now rises along y
    mesh = TriangleMesh.from_arrays(v, f, "Wall")
    path = surface_path(mesh, v[31 * 15 + 12] + [0.001, 0, 0.001], method="descent", up=(0, 1, 0))
    assert_descends(path, mesh, v, f, up=(0.0, 1.0, 0.0))


def test_descent_from_a_pit_is_refused() -> None:
    v, f = meshes.bowl(21)
    mesh = TriangleMesh.from_arrays(v, f, "Bowl")
    with pytest.raises(PathError, match="Nothing leads down"):
        surface_path(mesh, [0.5, 0.4, 0.0], method="descent")


# ---------------------------------------------------------------------------- greedy
def test_greedy_reaches_the_goal_over_the_mountain(terrain41) -> None:
    mesh, pairs = terrain41
    # Beside the grid vertices of TERRAIN_ENDS (ends on vertices: test_surface_geodesic.py).
    a, b = (meshes.on_heightfield(pairs.vertices, pairs.faces, x + 0.003, y + 0.002) for x, y in meshes.TERRAIN_ENDS)
    path = surface_path(mesh, a, b, "greedy")
    w = path.walk
    np.testing.assert_allclose(w.points[[0, -1]], [a, b], atol=1e-12)
    assert meshes.path_off_surface(w.points, pairs.vertices, pairs.faces) <= 1e-9 * mesh.size
    assert w.length >= surface_path(mesh, a, b).walk.length * (1 - 1e-9)
    for i in range(len(pairs)):  # random pairs: it gets there, never shorter than exact
        (_, _, p), (_, _, q) = pairs.ends(i)
        try:
            w = surface_path(mesh, p, q, "greedy").walk
        except PathError as e:
            assert "greedy walk" in str(e)
            continue
        assert w.length >= pairs.exact[i] * (1 - 1e-9)
        np.testing.assert_allclose(w.points[-1], q, atol=1e-12)


def c_shape() -> tuple[np.ndarray, np.ndarray]:
    """A flat C: a 1 x 1 grid with the cells x > 0.3, 0.35 < y < 0.65 cut out."""
    return meshes.grid(21, hole=(0.3, 1.01, 0.35, 0.65))


@pytest.mark.timeout(30)
def test_greedy_stops_with_a_message_in_a_pocket() -> None:
    v, f = c_shape()
    mesh = TriangleMesh.from_arrays(v, f, "C")
    with pytest.raises(PathError, match=r"greedy walk on C (dead-ends|goes round in a loop|takes too many steps)") as e:
        surface_path(mesh, [0.91, 0.11, 0.0], [0.91, 0.89, 0.0], "greedy")
    assert "from `to`" in str(e.value) and any(c.isdigit() for c in str(e.value))
    # The geodesic finds the way round the inner corners (0.3, 0.35) and (0.3, 0.65).
    w = surface_path(mesh, [0.91, 0.11, 0.0], [0.91, 0.89, 0.0]).walk
    expected = 2 * np.hypot(0.61, 0.24) + 0.3
    assert w.length == pytest.approx(expected, rel=1e-12)


def test_greedy_on_a_sphere(ico3) -> None:
    mesh, pairs = ico3
    for i in range(4):
        (_, _, a), (_, _, b) = pairs.ends(i)
        w = surface_path(mesh, a, b, "greedy").walk
        assert w.length >= pairs.exact[i] * (1 - 1e-9)
        assert meshes.path_off_surface(w.points, pairs.vertices, pairs.faces) <= 1e-9


# ---------------------------------------------------------------------------- uv
class ReferenceNurbs:
    """A clamped (endpoint) NURBS surface evaluated with scipy, by homogeneous coordinates."""

    def __init__(self, points: np.ndarray, nu: int, nv: int, ku: int, kv: int) -> None:
        from scipy.interpolate import BSpline

        def clamped(n: int, k: int) -> np.ndarray:
            return np.concatenate([np.zeros(k - 1), np.arange(n - k + 2), np.full(k - 1, n - k + 1)]).astype(float)

        self.tu, self.tv = clamped(nu, ku), clamped(nv, kv)
        self.ku, self.kv, self.nu, self.nv = ku, kv, nu, nv
        grid = points.reshape(nv, nu, 4)
        self.hom = np.concatenate([grid[..., :3] * grid[..., 3:], grid[..., 3:]], axis=-1)
        self.BSpline = BSpline

    def __call__(self, u: np.ndarray, v: np.ndarray) -> np.ndarray:
        bu = self.BSpline.design_matrix(np.asarray(u) * (self.nu - self.ku + 1), self.tu, self.ku - 1).toarray()
        bv = self.BSpline.design_matrix(np.asarray(v) * (self.nv - self.kv + 1), self.tv, self.kv - 1).toarray()
        h = np.einsum("mj,mi,jik->mk", bv, bu, self.hom)
        return h[:, :3] / h[:, 3:]


def nurbs_patch() -> tuple[NurbsSurface, ReferenceNurbs]:
    nu, nv, ku, kv = 5, 4, 4, 3
    x, y = np.meshgrid(np.linspace(0, 2, nu), np.linspace(0, 1.5, nv))
    z = 0.4 * np.sin(2 * x) * np.cos(2 * y)
    w = 1.0 + 0.5 * np.cos(3 * x + y)
    pts = np.column_stack([x.ravel(), y.ravel(), z.ravel(), w.ravel()])
    surface = NurbsSurface(pts, nu, nv, ku, kv, endpoint_u=True, endpoint_v=True, name="Patch")
    return surface, ReferenceNurbs(pts, nu, nv, ku, kv)


def test_nurbs_surface_matches_reference() -> None:
    surface, ref = nurbs_patch()
    rng = np.random.default_rng(2)
    u, v = rng.uniform(0, 1, (2, 200))
    u[:4], v[:4] = [0, 1, 0, 1], [0, 0, 1, 1]
    np.testing.assert_allclose(surface.evaluate(u, v), ref(u, v), atol=1e-13)


def uv_of(ref: ReferenceNurbs, p: np.ndarray, guess: np.ndarray) -> np.ndarray:
    """The (u, v) of a point of the reference surface (least squares from ``guess``)."""
    from scipy.optimize import least_squares

    fit = least_squares(lambda x: ref(x[:1], x[1:])[0] - p, guess, bounds=(0, 1), xtol=1e-15, ftol=1e-15, gtol=1e-15)
    return fit.x


def test_uv_segment_on_nurbs_surface() -> None:
    """Every point of the walk is P(ua + t (ub - ua)) for increasing t in [0, 1], where
    (ua, ub) are the (u, v) of its own ends."""
    surface, ref = nurbs_patch()
    mesh, _ = surface.tessellate(48, 48)
    ga, gb = np.array([0.1, 0.2]), np.array([0.85, 0.9])
    a, b = ref(ga[:1], ga[1:])[0], ref(gb[:1], gb[1:])[0]
    w = surface_path(mesh, a, b, "uv", parametric=surface).walk
    size = mesh.size
    ua, ub = uv_of(ref, w.points[0], ga), uv_of(ref, w.points[-1], gb)
    assert np.linalg.norm(ref(ua[:1], ua[1:])[0] - w.points[0]) <= 1e-9 * size  # its ends are on the surface
    s = np.linspace(0, 1, 20001)
    line = ref(ua[0] + s * (ub[0] - ua[0]), ua[1] + s * (ub[1] - ua[1]))
    near = np.array([int(np.argmin(np.linalg.norm(line - p, axis=1))) for p in w.points])
    assert np.all(np.diff(near) >= 0)
    t = refine_on_segment(ref, ua, ub, w.points, s[near], 1 / 20000)
    pts = ref(ua[0] + t * (ub[0] - ua[0]), ua[1] + t * (ub[1] - ua[1]))
    assert np.linalg.norm(pts - w.points, axis=1).max() <= 1e-9 * size
    # The polyline's length approaches the curve's (its chords stay close to it).
    assert w.length == pytest.approx(meshes.polyline_length(line), rel=1e-4)
    assert w.length <= meshes.polyline_length(line) * (1 + 1e-12)
    np.testing.assert_allclose(np.linalg.norm(w.normals, axis=1), 1.0, atol=1e-12)


def test_uv_segment_on_nurbs_surface_starts_where_asked() -> None:
    """Ends given on the exact surface are the walk's ends (not their snaps onto the
    tessellation, which are off by its sag)."""
    surface, ref = nurbs_patch()
    mesh, _ = surface.tessellate(48, 48)
    ua, ub = np.array([0.1, 0.2]), np.array([0.85, 0.9])
    a, b = ref(ua[:1], ua[1:])[0], ref(ub[:1], ub[1:])[0]
    w = surface_path(mesh, a, b, "uv", parametric=surface).walk
    np.testing.assert_allclose(w.points[[0, -1]], [a, b], atol=1e-9 * mesh.size)


def refine_on_segment(ref: ReferenceNurbs, ua: np.ndarray, ub: np.ndarray, points: np.ndarray,
                      t0: np.ndarray, width: float) -> np.ndarray:
    """The t nearest each point, by golden-section search within ``width`` of ``t0``."""
    lo, hi = np.clip(t0 - width, 0, 1), np.clip(t0 + width, 0, 1)
    g = (5**0.5 - 1) / 2

    def dist(t: np.ndarray) -> np.ndarray:
        return np.linalg.norm(ref(ua[0] + t * (ub[0] - ua[0]), ua[1] + t * (ub[1] - ua[1])) - points, axis=1)

    for _ in range(80):
        c, d = hi - g * (hi - lo), lo + g * (hi - lo)
        left = dist(c) < dist(d)
        hi, lo = np.where(left, d, hi), np.where(left, lo, c)
    return 0.5 * (lo + hi)


def test_uv_segment_of_constant_v_on_uv_sphere() -> None:
    """Along a ring of the UV sphere the (u, v) segment keeps v, so its height: every
    face maps (u, v) affinely and the ring's vertices share one height."""
    v, f, uv = meshes.uv_sphere(32, 16)
    mesh = TriangleMesh.from_arrays(v, f, "Sphere", corner_uv=uv)
    # Points at v = 0.55 between rings: at longitudes 0.3 and 2.1 radians.
    ring = np.flatnonzero(np.isclose(uv[..., 1], 0.5).any(axis=1) & np.isclose(uv[..., 1], 0.5625).any(axis=1))
    assert len(ring)
    ends = []
    for lon in (0.3, 2.1):
        face = next(i for i in ring if uv[i, :, 0].min() <= lon / (2 * np.pi) <= uv[i, :, 0].max()
                    and _inside(uv[i], np.array([lon / (2 * np.pi), 0.53])))
        w = np.linalg.solve(np.vstack([uv[face].T, np.ones(3)]), [lon / (2 * np.pi), 0.53, 1.0])
        ends.append(w @ v[f[face]])
    path = surface_path(mesh, ends[0], ends[1], "uv")
    pts = path.walk.points
    assert np.ptp(pts[:, 2]) <= 1e-12
    assert meshes.path_off_surface(pts, v, f) <= 1e-12
    assert len(pts) > 2


def _inside(tri: np.ndarray, p: np.ndarray) -> bool:
    w = np.linalg.solve(np.vstack([tri.T, np.ones(3)]), [p[0], p[1], 1.0])
    return bool((w >= -1e-12).all())


def test_uv_segment_across_a_seam_is_refused() -> None:
    v, f, uv = meshes.two_islands_grid()
    mesh = TriangleMesh.from_arrays(v, f, "Cut", corner_uv=uv)
    with pytest.raises(PathError, match=r"(UV seam|leaves the UV map) of Cut at the edge between vertices \d+ and \d+"):
        surface_path(mesh, [0.5, 0.51, 0.0], [1.5, 0.52, 0.0], "uv")
    w = surface_path(mesh, [0.2, 0.51, 0.0], [0.7, 0.43, 0.0], "uv").walk  # within one island: straight
    assert w.length == pytest.approx(np.hypot(0.5, 0.08), rel=1e-12)


def test_uv_needs_a_parameterisation() -> None:
    v, f = meshes.grid(5)
    mesh = TriangleMesh.from_arrays(v, f, "Plain")
    with pytest.raises(PathError, match="needs a \\(u, v\\) parameterisation: Plain has no UV map"):
        surface_path(mesh, [0.1, 0.1, 0], [0.8, 0.7, 0], "uv")
