"""Test meshes for paths on surfaces, and measures of them independent of Pathglide.

Builders (plain numpy, each returns ``vertices (n, 3), faces (m, 3)``, corners
counter-clockwise seen from outside / above):

- :func:`icosphere` -- an icosahedron subdivided ``k`` times, every vertex projected to
  the unit sphere: ``20 * 4**k`` faces (k = 5: 20 480; k = 6: 81 920);
- :func:`terrain` -- an ``n`` x ``n`` heightfield over [0, 1]^2 with a mountain between
  the ends (``TERRAIN_ENDS``) and sine ripples;
- :func:`uv_sphere` -- a latitude-longitude sphere with its UV map (per face corner,
  u along the longitude, one seam at u = 0 = 1, vertices welded across it);
- :func:`grid` -- a flat ``n`` x ``m`` grid in z = 0 (optionally with a square hole).

Measures (the references the tests compare with):

- :func:`distance_to_mesh` -- each point's distance to the nearest triangle, by the
  plane projection and the three edge segments (not Ericson's regions, which the code
  under test uses);
- :func:`split_at` -- the mesh with given surface points inserted as vertices (their
  faces split in three: the same surface), so that vertex-to-vertex references
  (pygeodesic, potpourri3d) measure paths between any surface points;
- :func:`edge_dijkstra` -- the shortest path over the edges (scipy.sparse.csgraph),
  with the ends joined to the corners of their faces.
"""

from __future__ import annotations

import numpy as np

# ---------------------------------------------------------------------------- builders


def icosphere(k: int) -> tuple[np.ndarray, np.ndarray]:
    """The unit icosphere subdivided ``k`` times: 10 * 4**k + 2 vertices, 20 * 4**k faces."""
    t = (1.0 + 5.0**0.5) / 2.0
    v = np.array([[-1, t, 0], [1, t, 0], [-1, -t, 0], [1, -t, 0], [0, -1, t], [0, 1, t],
                  [0, -1, -t], [0, 1, -t], [t, 0, -1], [t, 0, 1], [-t, 0, -1], [-t, 0, 1]], dtype=float)
    f = np.array([[0, 11, 5], [0, 5, 1], [0, 1, 7], [0, 7, 10], [0, 10, 11], [1, 5, 9], [5, 11, 4],
                  [11, 10, 2], [10, 7, 6], [7, 1, 8], [3, 9, 4], [3, 4, 2], [3, 2, 6], [3, 6, 8],
                  [3, 8, 9], [4, 9, 5], [2, 4, 11], [6, 2, 10], [8, 6, 7], [9, 8, 1]])
    v /= np.linalg.norm(v, axis=1, keepdims=True)
    for _ in range(k):
        # One new vertex per edge (its midpoint, pushed to the sphere), each face in four.
        e = np.concatenate([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]])
        e.sort(axis=1)
        unique, inverse = np.unique(e, axis=0, return_inverse=True)
        inverse = inverse.ravel()
        mid = v[unique[:, 0]] + v[unique[:, 1]]
        mid /= np.linalg.norm(mid, axis=1, keepdims=True)
        m = len(f)
        ab, bc, ca = (len(v) + inverse[i * m:(i + 1) * m] for i in range(3))
        a, b, c = f[:, 0], f[:, 1], f[:, 2]
        f = np.concatenate([np.column_stack(x) for x in
                            ((a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca))])
        v = np.concatenate([v, mid])
    return v, f


#: The ends of a terrain path in (x, y): either side of the mountain.
TERRAIN_ENDS = ((0.1, 0.5), (0.9, 0.5))


def terrain_height(x: np.ndarray, y: np.ndarray, mountain: float = 0.35, ripple: float = 0.02) -> np.ndarray:
    """Height of :func:`terrain` at (x, y): a Gaussian mountain at (0.5, 0.5) and ripples."""
    r2 = (x - 0.5) ** 2 + (y - 0.5) ** 2
    return mountain * np.exp(-r2 / 0.03) + ripple * np.sin(9 * np.pi * x) * np.sin(7 * np.pi * y)


def terrain(n: int, mountain: float = 0.35, ripple: float = 0.02) -> tuple[np.ndarray, np.ndarray]:
    """An ``n`` x ``n`` vertex heightfield over [0, 1]^2: 2 (n - 1)^2 faces."""
    g = np.linspace(0.0, 1.0, n)
    x, y = np.meshgrid(g, g)
    v = np.column_stack([x.ravel(), y.ravel(), terrain_height(x.ravel(), y.ravel(), mountain, ripple)])
    return v, _grid_faces(n, n)


def bowl(n: int) -> tuple[np.ndarray, np.ndarray]:
    """A paraboloid z = (x - 0.5)^2 + (y - 0.4)^2 over [0, 1]^2 (its minimum at (0.5, 0.4))."""
    g = np.linspace(0.0, 1.0, n)
    x, y = np.meshgrid(g, g)
    x, y = x.ravel(), y.ravel()
    return np.column_stack([x, y, (x - 0.5) ** 2 + (y - 0.4) ** 2]), _grid_faces(n, n)


def _grid_faces(nx: int, ny: int) -> np.ndarray:
    """Two triangles per cell of an nx x ny vertex grid (x fastest), counter-clockwise in xy."""
    i, j = np.meshgrid(np.arange(nx - 1), np.arange(ny - 1))
    a = (j * nx + i).ravel()
    b, c, d = a + 1, a + nx, a + nx + 1
    return np.concatenate([np.column_stack([a, b, d]), np.column_stack([a, d, c])])


def grid(nx: int, ny: int | None = None, size: tuple[float, float] = (1.0, 1.0),
         hole: tuple[float, float, float, float] | None = None) -> tuple[np.ndarray, np.ndarray]:
    """A flat grid of nx x ny vertices over [0, size[0]] x [0, size[1]] in z = 0.

    ``hole`` = (x0, x1, y0, y1): faces whose centroid lies inside are left out (a hole
    with a boundary).
    """
    ny = nx if ny is None else ny
    x, y = np.meshgrid(np.linspace(0, size[0], nx), np.linspace(0, size[1], ny))
    v = np.column_stack([x.ravel(), y.ravel(), np.zeros(nx * ny)])
    f = _grid_faces(nx, ny)
    if hole is not None:
        c = v[f].mean(axis=1)
        inside = (c[:, 0] > hole[0]) & (c[:, 0] < hole[1]) & (c[:, 1] > hole[2]) & (c[:, 1] < hole[3])
        f = f[~inside]
        used, f = np.unique(f, return_inverse=True)  # drop the vertices inside the hole
        v, f = v[used], f.reshape(-1, 3)
    return v, f


def uv_sphere(segments: int = 32, rings: int = 16) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A unit UV sphere: vertices (n, 3), faces (m, 3), corner UVs (m, 3, 2).

    Longitude ``2 pi u``, latitude from the south pole (v = 0) to the north (v = 1); one
    vertex per pole.  The seam column u = 1 uses the vertices of u = 0 (welded: a path
    crosses it), while its face corners keep u = 1 in the UV map.
    """
    lat = np.linspace(-np.pi / 2, np.pi / 2, rings + 1)[1:-1]
    lon = np.linspace(0, 2 * np.pi, segments + 1)[:-1]
    la, lo = np.meshgrid(lat, lon, indexing="ij")  # (rings - 1, segments)
    ring_pts = np.column_stack([(np.cos(la) * np.cos(lo)).ravel(), (np.cos(la) * np.sin(lo)).ravel(),
                                np.sin(la).ravel()])
    south, north = len(ring_pts), len(ring_pts) + 1
    v = np.concatenate([ring_pts, [[0, 0, -1.0], [0, 0, 1.0]]])

    def vid(r: int, s: int) -> int:
        return r * segments + s % segments

    faces, uvs = [], []
    vr = np.linspace(0, 1, rings + 1)  # v of the rings, poles included
    for s in range(segments):
        u0, u1 = s / segments, (s + 1) / segments
        faces.append([south, vid(0, s + 1), vid(0, s)])
        uvs.append([[(u0 + u1) / 2, 0.0], [u1, vr[1]], [u0, vr[1]]])
        top = rings - 2
        faces.append([north, vid(top, s), vid(top, s + 1)])
        uvs.append([[(u0 + u1) / 2, 1.0], [u0, vr[rings - 1]], [u1, vr[rings - 1]]])
        for r in range(rings - 2):
            a, b, c, d = vid(r, s), vid(r, s + 1), vid(r + 1, s), vid(r + 1, s + 1)
            ua, va, vb = u0, vr[r + 1], vr[r + 2]
            faces.append([a, b, d])
            uvs.append([[ua, va], [u1, va], [u1, vb]])
            faces.append([a, d, c])
            uvs.append([[ua, va], [u1, vb], [ua, vb]])
    return v, np.array(faces), np.array(uvs, dtype=float)


def two_islands_grid(n: int = 11) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A flat 2 x 1 grid whose UV map is cut down the middle (x = 1) into two islands,
    u in [0, 0.4] and [0.6, 1]: a UV segment from one to the other crosses the seam."""
    v, f = grid(2 * n - 1, n, size=(2.0, 1.0))
    corners = v[f]  # (m, 3, 3)
    left = corners[:, :, 0].mean(axis=1) < 1.0
    x, y = corners[..., 0], corners[..., 1]
    u = np.where(left[:, None], 0.4 * x, 0.6 + 0.4 * (x - 1.0))
    return v, f, np.stack([u, y], axis=-1)


# ---------------------------------------------------------------------------- measures


def _segment_distance(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Distance from p (3,) to each segment a -> b, (m, 3) each: shape (m,)."""
    d = b - a
    dd = np.einsum("ij,ij->i", d, d)
    t = np.clip(np.einsum("ij,ij->i", p - a, d) / np.where(dd > 0, dd, 1.0), 0.0, 1.0)
    return np.linalg.norm(a + t[:, None] * d - p, axis=1)


def _point_faces(p: np.ndarray, a: np.ndarray, b: np.ndarray, c: np.ndarray) -> float:
    """Distance from p (3,) to the nearest of the triangles (a, b, c), (m, 3) each."""
    n = np.cross(b - a, c - a)
    nn = np.einsum("ij,ij->i", n, n)
    ok = nn > 0
    best = np.minimum(np.minimum(_segment_distance(p, a, b), _segment_distance(p, b, c)),
                      _segment_distance(p, c, a))
    h = np.einsum("ij,ij->i", p - a, n) / np.where(ok, nn, 1.0)
    foot = p - h[:, None] * n
    # Barycentric coordinates of the foot by signed sub-areas.
    wa = np.einsum("ij,ij->i", np.cross(c - b, foot - b), n)
    wb = np.einsum("ij,ij->i", np.cross(a - c, foot - c), n)
    wc = np.einsum("ij,ij->i", np.cross(b - a, foot - a), n)
    inside = ok & (wa >= 0) & (wb >= 0) & (wc >= 0)
    plane = np.abs(h) * np.sqrt(nn)
    return float(np.where(inside, np.minimum(best, plane), best).min())


def distance_to_mesh(points: np.ndarray, vertices: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """Distance of each of ``points`` (k, 3) to the triangles: shape (k,).

    Per point and face: the foot on the face's plane when its barycentric coordinates
    are all >= 0, else the nearest of the three edge segments.  (Faces of zero area
    count by their edges only.)  Only faces whose centroid is within their largest
    radius (plus a margin) of the point are measured -- a k-d tree finds them; a point
    farther from every face than that is measured against all of them.
    """
    from scipy.spatial import cKDTree

    v = np.asarray(vertices, dtype=float)
    f = np.asarray(faces)
    tri = v[f]
    centroid = tri.mean(axis=1)
    radius = float(np.linalg.norm(tri - centroid[:, None], axis=2).max())
    margin = 1e-6 * float(np.ptp(v, axis=0).max() or 1.0)
    tree = cKDTree(centroid)
    pts = np.asarray(points, dtype=float)
    out = np.empty(len(pts))
    for i, (p, near) in enumerate(zip(pts, tree.query_ball_point(pts, radius + margin))):
        idx = np.asarray(near, dtype=np.intp) if len(near) else np.arange(len(f))
        out[i] = _point_faces(p, tri[idx, 0], tri[idx, 1], tri[idx, 2])
    return out


def path_off_surface(points: np.ndarray, vertices: np.ndarray, faces: np.ndarray) -> float:
    """The largest distance to the mesh of the path's points and of the midpoints of its
    pieces (a piece of a path on a triangle mesh lies in one face, so its midpoint is on
    the surface too)."""
    pts = np.asarray(points, dtype=float)
    mids = 0.5 * (pts[1:] + pts[:-1])
    return float(distance_to_mesh(np.concatenate([pts, mids]), vertices, faces).max())


def random_surface_points(rng: np.random.Generator, vertices: np.ndarray, faces: np.ndarray,
                          count: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``count`` points inside distinct random faces (uniform barycentric coordinates kept
    away from the edges): face ids (count,), barycentric (count, 3), positions (count, 3)."""
    face = rng.choice(len(faces), count, replace=False)
    w = rng.dirichlet([2.0, 2.0, 2.0], count)
    w = 0.1 / 3 + 0.9 * w  # at least 1/30 from each edge
    pos = np.einsum("ki,kij->kj", w, vertices[faces[face]])
    return face, w, pos


def split_at(vertices: np.ndarray, faces: np.ndarray, face_ids: np.ndarray,
             positions: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The mesh with each of ``positions`` (k, 3) inserted as a vertex in its face
    ``face_ids`` (k,), distinct faces, each split in three: vertices, faces and the new
    vertices' ids (k,)."""
    face_ids = np.asarray(face_ids)
    assert len(np.unique(face_ids)) == len(face_ids), "one point per face"
    n = len(vertices)
    ids = n + np.arange(len(face_ids))
    keep = np.ones(len(faces), dtype=bool)
    keep[face_ids] = False
    a, b, c = faces[face_ids].T
    new = np.concatenate([np.column_stack([a, b, ids]), np.column_stack([b, c, ids]),
                          np.column_stack([c, a, ids])])
    return np.concatenate([vertices, positions]), np.concatenate([faces[keep], new]), ids


def edge_dijkstra(vertices: np.ndarray, faces: np.ndarray, start: tuple[int, np.ndarray],
                  end: tuple[int, np.ndarray]) -> float:
    """The shortest path over the mesh's edges from a point in face ``start[0]`` at
    ``start[1]`` (3,) to one in face ``end[0]``, each joined straight to its face's corners."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import dijkstra

    e = np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]])
    e = np.unique(np.sort(e, axis=1), axis=0)
    w = np.linalg.norm(vertices[e[:, 0]] - vertices[e[:, 1]], axis=1)
    n = len(vertices)
    graph = coo_matrix((np.concatenate([w, w]), (np.concatenate([e[:, 0], e[:, 1]]),
                                                  np.concatenate([e[:, 1], e[:, 0]]))), shape=(n, n)).tocsr()
    sc, ec = faces[start[0]], faces[end[0]]
    d = dijkstra(graph, indices=sc)  # (3, n)
    to_start = np.linalg.norm(vertices[sc] - start[1], axis=1)
    to_end = np.linalg.norm(vertices[ec] - end[1], axis=1)
    return float((to_start[:, None] + d[:, ec] + to_end[None, :]).min())


def great_circle(p: np.ndarray, q: np.ndarray) -> float:
    """The great-circle distance on the unit sphere between the directions of p and q."""
    p = p / np.linalg.norm(p)
    q = q / np.linalg.norm(q)
    return float(np.arctan2(np.linalg.norm(np.cross(p, q)), p @ q))


def polyline_length(points: np.ndarray) -> float:
    return float(np.linalg.norm(np.diff(points, axis=0), axis=1).sum())


def on_heightfield(vertices: np.ndarray, faces: np.ndarray, x: float, y: float) -> np.ndarray:
    """The point of a heightfield mesh (faces not vertical) above (x, y): shape (3,)."""
    tri = vertices[faces]  # (m, 3, 3)
    a, b, c = tri[:, 0, :2], tri[:, 1, :2], tri[:, 2, :2]
    p = np.array([x, y])

    def cross(u: np.ndarray, w: np.ndarray) -> np.ndarray:
        return u[:, 0] * w[:, 1] - u[:, 1] * w[:, 0]

    area = cross(b - a, c - a)
    wb, wc = cross(p - a, c - a) / area, cross(b - a, p - a) / area
    w = np.column_stack([1 - wb - wc, wb, wc])
    i = int(np.argmax(w.min(axis=1)))
    assert w[i].min() >= -1e-12, "outside the heightfield"
    return w[i] @ tri[i]
