"""Via points, a minimum turning radius and convex hull obstacles, through the command
line, the Python API and the operator, on pillars built from factory settings.

References are independent of the code under test: the saved curve sampled by Bernstein
evaluation of its stored Bézier points; the clearance from each pillar's true geometry
(the exact distance to the right prism over scipy's convex hull of its evaluated
vertices); the curvature from the stored cubics' derivatives; Blender's own convex hull
(``bmesh.ops.convex_hull``) for the hull's vertices.
"""

from __future__ import annotations

import json
import math

import bmesh
import bpy
import numpy as np
import pytest
from blendfiles import cli, digest, save
from scipy.spatial import ConvexHull

import pathglide
from pathglide.addon.scene.obstacles import read_obstacles, world_vertices
from pathglide.core.avoidance import Hull
from pathglide.core.errors import PathglideError

import scenes

CLEARANCE = 0.4
PILLARS = ("Column", "Crate", "Post")


# ---------------------------------------------------------------------------- scenes
def _into(obj: bpy.types.Object, collection: bpy.types.Collection) -> bpy.types.Object:
    for c in list(obj.users_collection):
        c.objects.unlink(obj)
    collection.objects.link(obj)
    return obj


def pillars(name: str = "Pillars") -> bpy.types.Collection:
    """Upright pillars on z = 0, 4 high: a 24-sided cylinder, a turned scaled cube and a
    16-sided cylinder with a Bevel modifier (in a child collection)."""
    col = bpy.data.collections.new(name)
    bpy.context.scene.collection.children.link(col)
    bpy.ops.mesh.primitive_cylinder_add(vertices=24, radius=1.0, depth=4.0, location=(4.0, 0.2, 2.0))
    _into(bpy.context.object, col).name = "Column"
    bpy.ops.mesh.primitive_cube_add(size=2.0, location=(8.0, -0.6, 2.0), rotation=(0.0, 0.0, 0.6),
                                    scale=(1.2, 0.7, 2.0))
    _into(bpy.context.object, col).name = "Crate"
    sub = bpy.data.collections.new(name + ".more")
    col.children.link(sub)
    bpy.ops.mesh.primitive_cylinder_add(vertices=16, radius=0.8, depth=4.0, location=(11.0, 1.2, 2.0))
    post = _into(bpy.context.object, sub)
    post.name = "Post"
    post.modifiers.new("Bevel", "BEVEL").width = 0.1
    return col


def empties(**where: tuple[float, float, float]) -> None:
    for n, loc in where.items():
        scenes.empty(n).location = loc
    bpy.context.view_layer.update()


def state() -> str:
    """What a refused call must leave alone: the data-blocks and every object's transform."""
    blocks = {k: sorted(x.name for x in getattr(bpy.data, k))
              for k in ("objects", "curves", "meshes", "collections", "actions")}
    mats = {o.name: np.array(o.matrix_world).round(9).tolist() for o in bpy.data.objects}
    return repr((blocks, mats))


# ---------------------------------------------------------------------------- references
def bernstein(segments: np.ndarray, n: int = 400) -> np.ndarray:
    t = np.linspace(0.0, 1.0, n)[:, None]
    basis = np.hstack([(1 - t) ** 3, 3 * t * (1 - t) ** 2, 3 * t**2 * (1 - t), t**3])
    return np.einsum("nk,mkd->mnd", basis, segments).reshape(-1, 3)


def prism_distance(points: np.ndarray, vertices: np.ndarray) -> np.ndarray:
    """Exact distance from points (k, 3) to the upright prism over scipy's hull of the
    vertices' (x, y), between their lowest and highest z."""
    hull = vertices[ConvexHull(vertices[:, :2]).vertices, :2]
    a, b = hull, np.roll(hull, -1, axis=0)
    p = points[:, None, :2]
    ab = b - a
    t = np.clip(((p - a) * ab).sum(-1) / (ab * ab).sum(-1), 0.0, 1.0)
    edge = np.linalg.norm(p - (a + t[..., None] * ab), axis=-1).min(axis=1)
    cross = ab[None, :, 0] * (p[..., 1] - a[None, :, 1]) - ab[None, :, 1] * (p[..., 0] - a[None, :, 0])
    inside = (cross >= 0).all(axis=1) | (cross <= 0).all(axis=1)
    d2 = np.where(inside, 0.0, edge)
    z = points[:, 2]
    dz = np.maximum(np.maximum(z - vertices[:, 2].max(), vertices[:, 2].min() - z), 0.0)
    return np.hypot(d2, dz)


def keeps_clear(segments: np.ndarray, clearance: float, radius: float = 0.0) -> float:
    pts = bernstein(segments)
    depsgraph = bpy.context.evaluated_depsgraph_get()
    worst = math.inf
    for name in PILLARS:
        d = prism_distance(pts, world_vertices(bpy.data.objects[name], depsgraph)) - radius
        worst = min(worst, float(d.min()))
        assert d.min() >= clearance - 2e-4, f"{name}: clearance {d.min():.6g} < {clearance}"
    return worst


def passes_through(segments: np.ndarray, point, atol: float = 2e-5) -> None:
    """A segment end (a spline point) at ``point``, with its handles on one line through it (G1)."""
    ends = segments[:, 3]
    k = int(np.argmin(np.linalg.norm(ends - np.asarray(point), axis=1)))
    np.testing.assert_allclose(ends[k], point, atol=atol)
    into = segments[k, 3] - segments[k, 2]
    out = segments[k + 1, 1] - segments[k + 1, 0]
    cos = into @ out / (np.linalg.norm(into) * np.linalg.norm(out))
    assert cos >= 1 - 1e-6, f"a corner at {point}: cos {cos}"


def g1(segments: np.ndarray) -> None:
    """Joined and tangent-continuous at every spline point (float32 storage)."""
    assert np.linalg.norm(segments[1:, 0] - segments[:-1, 3], axis=1).max(initial=0) <= 1e-6
    into = segments[:-1, 3] - segments[:-1, 2]
    out = segments[1:, 1] - segments[1:, 0]
    cos = (into * out).sum(1) / (np.linalg.norm(into, axis=1) * np.linalg.norm(out, axis=1))
    assert cos.min() >= 1 - 1e-6


def keeps_turn_radius(segments: np.ndarray, R: float) -> None:
    """Every stored cubic's radius of curvature >= R: to 1e-4 on segments of 0.2 or more;
    shorter ones (arcs between a hull's close corners) to 1e-2 -- float32 storage moves
    their handles by ~1e-6, a part in a few hundred of a handle 0.005 long."""
    chord = np.linalg.norm(segments[:, 3] - segments[:, 0], axis=1)
    long = chord >= 0.2
    assert min_curvature_radius(segments[long]) >= R * (1 - 1e-4)
    assert min_curvature_radius(segments[~long]) >= R * (1 - 1e-2)


def min_curvature_radius(segments: np.ndarray, n: int = 2001) -> float:
    """The smallest radius of curvature of the cubics in the plane (x, y), sampled densely."""
    t = np.linspace(0, 1, n)[:, None]
    out = math.inf
    for p0, p1, p2, p3 in segments[..., :2]:
        d1 = 3 * ((1 - t) ** 2 * (p1 - p0) + 2 * t * (1 - t) * (p2 - p1) + t**2 * (p3 - p2))
        d2 = 6 * ((1 - t) * (p2 - 2 * p1 + p0) + t * (p3 - 2 * p2 + p1))
        cross = np.abs(d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0])
        speed = np.linalg.norm(d1, axis=1)
        bent = cross > 1e-9 * speed**2
        if bent.any():
            out = min(out, float((speed[bent] ** 3 / cross[bent]).min()))
    return out


# ---------------------------------------------------------------------------- via points
def test_cli_via_points_ground_route_passes_through_each_smoothly(tmp_path):
    pillars()
    empties(Start=(0.0, 0.0, 1.0), Goal=(15.0, 0.3, 1.0), Mid=(6.0, 2.5, 1.0))
    src = save(tmp_path)
    before = digest(src)
    out, rep = tmp_path / "out.blend", tmp_path / "report.json"
    code, text = cli("avoid", str(src), "-o", str(out), "--from", "Start", "--to", "Goal", "--obstacles", "Pillars",
                     "--clearance", str(CLEARANCE), "--ground", "--via", "Mid", "9.5,-2.5,1", "--report", str(rep))
    assert code == 0, text
    assert "(0 sphere(s), 3 box(es)) through 2 via point(s) on the ground" in text, text
    assert digest(src) == before
    report = json.loads(rep.read_text())
    assert report["via"] == [[6.0, 2.5, 1.0], [9.5, -2.5, 1.0]]
    assert report["certified_margin"] >= 0 and report["min_clearance"] >= CLEARANCE - 1e-9
    assert all(r > 0 for r in report["fillet_radii"])
    bpy.ops.wm.open_mainfile(filepath=str(out))
    seg = scenes.stored_segments(bpy.data.objects["Start.route"])
    np.testing.assert_allclose(seg[0, 0], (0, 0, 1), atol=1e-5)
    np.testing.assert_allclose(seg[-1, 3], (15, 0.3, 1), atol=1e-5)
    np.testing.assert_allclose(seg[..., 2], 1.0, atol=1e-5)
    g1(seg)
    for v in report["via"]:
        passes_through(seg, v)
    keeps_clear(seg, CLEARANCE)
    pts = bernstein(seg, 2000)
    assert float(np.linalg.norm(np.diff(pts, axis=0), axis=1).sum()) == pytest.approx(report["length"], rel=1e-4)


def test_cli_via_flag_repeated_is_the_same_route(tmp_path):
    pillars()
    empties(Start=(0.0, 0.0, 1.0), Goal=(15.0, 0.3, 1.0), Mid=(6.0, 2.5, 1.0))
    src = save(tmp_path)
    routes = []
    for via in (["--via", "Mid", "9.5,-2.5,1"], ["--via", "Mid", "--via", "9.5,-2.5,1"]):
        out = tmp_path / f"out{len(routes)}.blend"
        code, text = cli("avoid", str(src), "-o", str(out), "--from", "Start", "--to", "Goal", "--obstacles",
                         "Pillars", "--ground", *via)
        assert code == 0, text
        bpy.ops.wm.open_mainfile(filepath=str(out))
        routes.append(scenes.stored_segments(bpy.data.objects["Start.route"]))
    np.testing.assert_array_equal(routes[0], routes[1])


def test_api_via_points_in_3d_pass_through_and_keep_the_clearance():
    pillars()
    empties(Start=(0.0, 0.0, 2.0), Goal=(15.0, 0.3, 2.5), High=(8.0, -0.6, 6.5))
    curve, report = pathglide.avoid("Start", "Goal", "Pillars", clearance=0.3, via=["High", (12.5, 4.0, 2.0)],
                                    name="Flight")
    assert report["mode"] == "space" and report["certified_margin"] >= 0
    seg = scenes.stored_segments(curve)
    g1(seg)
    passes_through(seg, (8.0, -0.6, 6.5))
    passes_through(seg, (12.5, 4.0, 2.0))
    keeps_clear(seg, 0.3)
    # the via object is not an obstacle, nor moved
    assert "High" not in [o["name"] for o in report["obstacles"]]
    # Objects and arrays are taken as their names and points.
    objects = bpy.data.objects
    again, same = pathglide.avoid(objects["Start"], objects["Goal"], bpy.data.collections["Pillars"], clearance=0.3,
                                  via=[objects["High"], np.array([12.5, 4.0, 2.0])], name="Flight2")
    np.testing.assert_array_equal(scenes.stored_segments(again), seg)
    assert same["length"] == report["length"]


# ---------------------------------------------------------------------------- turning radius
def test_cli_turn_radius_every_turn_is_at_least_r(tmp_path):
    pillars()
    empties(Start=(0.0, 0.0, 1.0), Goal=(15.0, 0.3, 1.0))
    src = save(tmp_path)
    out, rep = tmp_path / "out.blend", tmp_path / "r.json"
    R = 2.5
    code, text = cli("avoid", str(src), "-o", str(out), "--from", "Start", "--to", "Goal", "--obstacles", "Pillars",
                     "--clearance", str(CLEARANCE), "--ground", "--turn-radius", str(R), "--via", "12,-2.5,1",
                     "--report", str(rep))
    assert code == 0, text
    report = json.loads(rep.read_text())
    assert report["turn_radius"] == R and report["certified_margin"] >= 0
    bpy.ops.wm.open_mainfile(filepath=str(out))
    seg = scenes.stored_segments(bpy.data.objects["Start.route"])
    g1(seg)
    passes_through(seg, (12.0, -2.5, 1.0))
    keeps_turn_radius(seg, R)
    keeps_clear(seg, CLEARANCE)
    # without it the route turns more tightly round the pillars
    out2 = tmp_path / "loose.blend"
    code, text = cli("avoid", str(src), "-o", str(out2), "--from", "Start", "--to", "Goal", "--obstacles", "Pillars",
                     "--clearance", str(CLEARANCE), "--ground", "--via", "12,-2.5,1")
    assert code == 0, text
    bpy.ops.wm.open_mainfile(filepath=str(out2))
    assert min_curvature_radius(scenes.stored_segments(bpy.data.objects["Start.route"])) < R


def test_api_turn_radius_on_the_ground():
    pillars()
    empties(Start=(0.0, 0.0, 1.0), Goal=(15.0, 0.3, 1.0))
    curve, report = pathglide.avoid("Start", "Goal", "Pillars", clearance=CLEARANCE, ground=True, turn_radius=2.0)
    assert report["turn_radius"] == 2.0 and report["certified_margin"] >= 0
    seg = scenes.stored_segments(curve)
    g1(seg)
    keeps_turn_radius(seg, 2.0)
    keeps_clear(seg, CLEARANCE)


# ---------------------------------------------------------------------------- hull
def test_cli_hull_on_the_ground(tmp_path):
    pillars()
    empties(Start=(0.0, 0.0, 1.0), Goal=(15.0, 0.3, 1.0))
    src = save(tmp_path)
    out, rep = tmp_path / "out.blend", tmp_path / "r.json"
    code, text = cli("avoid", str(src), "-o", str(out), "--from", "Start", "--to", "Goal", "--obstacles", "Pillars",
                     "--clearance", str(CLEARANCE), "--ground", "--shape", "hull", "--report", str(rep))
    assert code == 0, text
    assert "(0 sphere(s), 0 box(es), 3 hull(s)) on the ground" in text
    report = json.loads(rep.read_text())
    assert [o["shape"] for o in report["obstacles"]] == ["hull"] * 3 and report["certified_margin"] >= 0
    bpy.ops.wm.open_mainfile(filepath=str(out))
    seg = scenes.stored_segments(bpy.data.objects["Start.route"])
    g1(seg)
    assert keeps_clear(seg, CLEARANCE) == pytest.approx(CLEARANCE, abs=1e-3)


def test_hull_vertices_are_blenders_convex_hull():
    pillars()
    depsgraph = bpy.context.evaluated_depsgraph_get()
    for name in PILLARS:
        verts = world_vertices(bpy.data.objects[name], depsgraph)
        shape = read_obstacles(name, "hull", depsgraph)[0][0].shape
        assert isinstance(shape, Hull)
        bm = bmesh.new()
        for v in verts:
            bm.verts.new(v)
        result = bmesh.ops.convex_hull(bm, input=list(bm.verts))
        # the vertices of the hull's faces (what "geom" lists besides them differs by version)
        theirs = {v.index: np.asarray(v.co, dtype=np.float64) for f in result["geom"]
                  if isinstance(f, bmesh.types.BMFace) for v in f.verts}
        bm.free()
        blender = np.array(list(theirs.values()))
        # Blender's hull works in float32: the same vertices, one for one, to 1e-5
        assert len(blender) == len(shape.vertices), name
        gap = np.linalg.norm(shape.vertices[:, None] - blender[None], axis=-1)
        assert gap.min(axis=1).max() <= 1e-5 and gap.min(axis=0).max() <= 1e-5, name
        assert np.all(shape.distance(verts) <= 1e-9)


def test_api_hull_on_the_ground_is_tighter_than_box_and_keeps_the_clearance():
    pillars()
    empties(Start=(0.0, 0.0, 1.0), Goal=(15.0, 0.3, 1.0))
    box_curve, box = pathglide.avoid("Start", "Goal", "Pillars", clearance=CLEARANCE, ground=True, shape="box",
                                     name="Boxes")
    curve, report = pathglide.avoid("Start", "Goal", "Pillars", clearance=CLEARANCE, ground=True, shape="hull",
                                    name="Hulls")
    assert {o["shape"] for o in report["obstacles"]} == {"hull"}
    assert report["certified_margin"] >= 0
    worst = keeps_clear(scenes.stored_segments(curve), CLEARANCE)
    assert worst == pytest.approx(CLEARANCE, abs=1e-3)  # tight: it touches the clearance of a pillar
    assert report["length"] <= box["length"] + 1e-9
    assert any("1 hull" in m or "3 hull" in m for m in report["messages"])


def test_api_hull_with_via_points_is_certified_round_the_many_sided_column():
    """Round the 24-sided Column the route is many short arcs; the joined route is proven."""
    pillars()
    empties(Start=(0.0, 0.0, 1.0), Goal=(15.0, 0.3, 1.0), Mid=(6.0, 2.5, 1.0))
    curve, report = pathglide.avoid("Start", "Goal", "Pillars", clearance=CLEARANCE, ground=True, shape="hull",
                                    via=["Mid", (9.5, -2.5, 1.0)])
    assert report["certified_margin"] >= 0
    seg = scenes.stored_segments(curve)
    g1(seg)
    passes_through(seg, (6.0, 2.5, 1.0))
    keeps_clear(seg, CLEARANCE)


def test_api_hull_in_3d_is_the_tighter_of_sphere_and_box_with_a_note():
    pillars()
    empties(Start=(0.0, 0.0, 2.0), Goal=(15.0, 0.3, 2.5))
    _, report = pathglide.avoid("Start", "Goal", "Pillars", clearance=0.2, shape="hull")
    _, auto = pathglide.avoid("Start", "Goal", "Pillars", clearance=0.2, shape="auto", name="Auto")
    assert [o["shape"] for o in report["obstacles"]] == [o["shape"] for o in auto["obstacles"]]
    assert {o["shape"] for o in report["obstacles"]} <= {"sphere", "box"}
    assert report["length"] == pytest.approx(auto["length"], rel=1e-12)
    assert any("convex hull is taken as the tighter of its enclosing sphere and its box" in m
               for m in report["messages"])


# ---------------------------------------------------------------------------- operator
def test_operator_via_hull_and_turn_radius(tmp_path):
    col = pillars()
    empties(Start=(0.0, 0.0, 1.0), Goal=(15.0, 0.3, 1.0), Mid=(6.0, 2.5, 1.0))
    scene = bpy.context.scene
    s = scene.pathglide_avoid
    s.from_object, s.to_object, s.obstacles = bpy.data.objects["Start"], bpy.data.objects["Goal"], col
    s.clearance, s.shape, s.via, s.turn_radius, s.name = CLEARANCE, "HULL", "Mid", 1.5, "Lane"
    with bpy.context.temp_override(scene=scene):
        assert not bpy.ops.pathglide.avoid_obstacles.poll()  # a turning radius needs On the Ground
        with pytest.raises(RuntimeError, match="A turning radius needs On the Ground"):
            bpy.ops.pathglide.avoid_obstacles()
        s.ground = True
        assert bpy.ops.pathglide.avoid_obstacles() == {"FINISHED"}
    seg = scenes.stored_segments(bpy.data.objects["Lane"])
    g1(seg)
    passes_through(seg, (6.0, 2.5, 1.0))
    keeps_turn_radius(seg, 1.5)
    keeps_clear(seg, CLEARANCE)
    path = save(tmp_path, "op.blend")
    bpy.ops.wm.open_mainfile(filepath=str(path))
    kept = bpy.context.scene.pathglide_avoid
    assert kept.via == "Mid" and kept.shape == "HULL" and kept.turn_radius == 1.5


# ---------------------------------------------------------------------------- bad input
def test_cli_via_inside_an_obstacle_names_it_and_writes_nothing(tmp_path):
    pillars()
    empties(Start=(0.0, 0.0, 1.0), Goal=(15.0, 0.3, 1.0))
    src = save(tmp_path)
    before = digest(src)
    out = tmp_path / "out.blend"
    # the Column's face is at x = 5 (radius 1 about x = 4): 5.2 is 0.2 from it, 0.2 inside the clearance
    code, text = cli("avoid", str(src), "-o", str(out), "--from", "Start", "--to", "Goal", "--obstacles", "Pillars",
                     "--clearance", str(CLEARANCE), "--ground", "--shape", "hull", "--via", "5.2,0.2,1")
    assert code == 1, text
    assert "The --via point 1 is inside obstacle 0 ('Column') grown by 0.4" in text, text
    assert "by 0.2" in text and "Traceback" not in text
    assert not out.exists() and digest(src) == before


def test_api_via_inside_an_obstacle_leaves_the_scene_unchanged():
    pillars()
    empties(Start=(0.0, 0.0, 1.0), Goal=(15.0, 0.3, 1.0), Inside=(8.0, -0.6, 1.0))
    before = state()
    with pytest.raises(PathglideError, match=r"`via` point 1 is inside obstacle 1 \('Crate'\).*by \d"):
        pathglide.avoid("Start", "Goal", "Pillars", ground=True, via=["Inside"])
    assert state() == before


def test_api_via_object_that_is_an_obstacle_is_refused_not_dropped():
    # The via point is the Column's origin: inside it, so refused by name (the Column is
    # not quietly taken out of the obstacles).
    pillars()
    empties(Start=(0.0, 0.0, 1.0), Goal=(15.0, 0.3, 1.0))
    before = state()
    with pytest.raises(PathglideError, match=r"`via` point 1 is inside obstacle 0 \('Column'\)"):
        pathglide.avoid("Start", "Goal", "Pillars", ground=True, via=["Column"])
    assert state() == before


def test_api_via_empty_in_the_obstacles_is_a_marker_with_a_note():
    col = pillars()
    empties(Start=(0.0, 0.0, 1.0), Goal=(15.0, 0.3, 1.0), Mid=(6.0, 2.5, 1.0))
    col.objects.link(bpy.data.objects["Mid"])
    _, report = pathglide.avoid("Start", "Goal", "Pillars", ground=True, via=["Mid"])
    assert "Mid" not in [o["name"] for o in report["obstacles"]]
    assert any("'Mid' is in `obstacles` but is a via point (an empty)" in m for m in report["messages"]), \
        report["messages"]


@pytest.mark.parametrize("bad", ["-1", "nan"])
def test_cli_turn_radius_negative_or_nan_is_refused(tmp_path, bad):
    pillars()
    empties(Start=(0.0, 0.0, 1.0), Goal=(15.0, 0.3, 1.0))
    src = save(tmp_path)
    before = digest(src)
    out = tmp_path / "out.blend"
    code, text = cli("avoid", str(src), "-o", str(out), "--from", "Start", "--to", "Goal", "--obstacles", "Pillars",
                     "--ground", f"--turn-radius={bad}")
    assert code == 2 and "--turn-radius must be a length >= 0" in text, text
    assert not out.exists() and digest(src) == before


def test_api_turn_radius_in_3d_is_refused_by_name():
    pillars()
    empties(Start=(0.0, 0.0, 1.0), Goal=(15.0, 0.3, 1.0))
    before = state()
    with pytest.raises(PathglideError, match=r"`turn_radius` \(2\) works on the ground only: add `ground`"):
        pathglide.avoid("Start", "Goal", "Pillars", turn_radius=2.0)
    with pytest.raises(PathglideError, match=r"`turn_radius` must be a length >= 0, got nan"):
        pathglide.avoid("Start", "Goal", "Pillars", ground=True, turn_radius=float("nan"))
    assert state() == before


def test_api_hull_of_an_object_without_geometry_is_refused():
    col = pillars()
    empties(Start=(0.0, 0.0, 1.0), Goal=(15.0, 0.3, 1.0), Marker=(3.0, 3.0, 0.0))
    marker = bpy.data.objects["Marker"]
    for c in list(marker.users_collection):
        c.objects.unlink(marker)
    col.objects.link(marker)
    before = state()
    with pytest.raises(PathglideError, match=r"The obstacle 'Marker' \(empty\) has no geometry to avoid"):
        pathglide.avoid("Start", "Goal", "Pillars", ground=True, shape="hull")
    assert state() == before


def test_api_unknown_via_object_is_named():
    pillars()
    empties(Start=(0.0, 0.0, 1.0), Goal=(15.0, 0.3, 1.0))
    before = state()
    with pytest.raises(PathglideError, match="Nowhere"):
        pathglide.avoid("Start", "Goal", "Pillars", ground=True, via=["Nowhere"])
    assert state() == before


def test_panel_messages_name_the_panel_s_controls():
    from pathglide.addon.settings.avoid import PATHGLIDE_PG_avoid
    from pathglide.core.requests.avoid import AVOID_OPTIONS

    props = PATHGLIDE_PG_avoid.bl_rna.properties
    for opt in AVOID_OPTIONS:
        if opt.panel is not None:
            assert opt.panel in props, f"{opt.name}: no panel property {opt.panel!r}"
            # `frames` is the Bake the Mover toggle and its range; `name` is drawn as Curve Name.
            assert props[opt.panel].name == opt.title or opt.name in ("frames", "name"), opt.name
    said = AVOID_OPTIONS.translate("The `from_` and `via` point 1 are the same point (`max_speed`).", "panel")
    assert said == ('The "Avoid Obstacles › From" and "Avoid Obstacles › Via" point 1 are the same point '
                    '("Avoid Obstacles › Max Speed").')
