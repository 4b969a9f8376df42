"""Routes around obstacles from the scene: the command line, the Python API, the operator,
the obstacles' shapes -- on pillars (cylinders and turned cubes) built from factory
settings, saved and reopened.

The clearance is checked on the saved curve, sampled densely by Bernstein evaluation of
its stored Bézier points, against each pillar's true geometry: the exact distance to the
right prism over the convex hull (scipy) of its evaluated vertices.
"""

from __future__ import annotations

import json
import math

import bpy
import numpy as np
import pytest
from blendfiles import cli, digest, save
from scipy.optimize import minimize
from scipy.spatial import ConvexHull

import pathglide
from pathglide.addon.bake.avoid import AVOID_CURVE_TAG
from pathglide.addon.scene.obstacles import read_obstacles, world_vertices
from pathglide.core.avoidance import Box, Sphere
from pathglide.core.errors import PathglideError

import scenes

CLEARANCE = 0.5


# ---------------------------------------------------------------------------- scenes
def _into(obj: bpy.types.Object, collection: bpy.types.Collection) -> bpy.types.Object:
    for c in list(obj.users_collection):
        c.objects.unlink(obj)
    collection.objects.link(obj)
    return obj


def pillars(name: str = "Pillars") -> bpy.types.Collection:
    """Upright pillars standing on z = 0, 4 high: two cylinders (one with a Bevel modifier
    and a parent offset) and a turned, scaled cube, between x = 3 and x = 11."""
    col = bpy.data.collections.new(name)
    bpy.context.scene.collection.children.link(col)
    bpy.ops.mesh.primitive_cylinder_add(vertices=24, radius=1.0, depth=4.0, location=(4.0, 0.2, 2.0))
    _into(bpy.context.object, col).name = "Column"
    bpy.ops.mesh.primitive_cube_add(size=2.0, location=(8.0, -0.6, 2.0), rotation=(0.0, 0.0, 0.6),
                                    scale=(1.2, 0.7, 2.0))
    _into(bpy.context.object, col).name = "Crate"
    sub = bpy.data.collections.new(name + ".more")  # a child collection: read too
    col.children.link(sub)
    bpy.ops.mesh.primitive_cylinder_add(vertices=16, radius=0.8, depth=4.0, location=(11.0, 1.2, 2.0))
    post = _into(bpy.context.object, sub)
    post.name = "Post"
    post.modifiers.new("Bevel", "BEVEL").width = 0.1
    return col


def ends(a=(0.0, 0.0, 1.0), b=(15.0, 0.3, 1.0)) -> tuple[bpy.types.Object, bpy.types.Object]:
    out = []
    for n, loc in (("Start", a), ("Goal", b)):
        e = scenes.empty(n)
        e.location = loc
        out.append(e)
    bpy.context.view_layer.update()
    return out[0], out[1]


# ---------------------------------------------------------------------------- references
def bernstein(segments: np.ndarray, n: int = 400) -> np.ndarray:
    """Points of cubic Bézier segments (m, 4, 3), ``n`` per segment, by Bernstein polynomials."""
    t = np.linspace(0.0, 1.0, n)[:, None]
    basis = np.hstack([(1 - t) ** 3, 3 * t * (1 - t) ** 2, 3 * t**2 * (1 - t), t**3])  # (n, 4)
    return np.einsum("nk,mkd->mnd", basis, segments).reshape(-1, 3)


def prism_distance(points: np.ndarray, vertices: np.ndarray) -> np.ndarray:
    """Exact distance from points (k, 3) to the upright right prism over the convex hull of
    the vertices' (x, y), between their lowest and highest z."""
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


def scipy_min_radius(points: np.ndarray) -> float:
    """The smallest enclosing radius by scipy (SLSQP: min t with t >= |p - c|^2 on the hull)."""
    hull = points[ConvexHull(points).vertices]
    x0 = np.append(hull.mean(axis=0), ((hull - hull.mean(axis=0)) ** 2).sum(axis=1).max())
    cons = {"type": "ineq", "fun": lambda x: x[3] - ((hull - x[:3]) ** 2).sum(axis=1)}
    res = minimize(lambda x: x[3], x0, constraints=[cons], method="SLSQP", options={"ftol": 1e-14, "maxiter": 500})
    return float(np.sqrt(((hull - res.x[:3]) ** 2).sum(axis=1).max()))


def assert_route_keeps_clear(curve: bpy.types.Object, start, goal, clearance: float, radius: float = 0.0,
                             on_plane: float | None = None) -> np.ndarray:
    segments = scenes.stored_segments(curve)
    pts = bernstein(segments)
    np.testing.assert_allclose(pts[0], start, atol=1e-5)
    np.testing.assert_allclose(pts[-1], goal, atol=1e-5)
    gaps = np.linalg.norm(segments[1:, 0] - segments[:-1, 3], axis=1)
    assert gaps.max(initial=0.0) <= 1e-6  # joined, segment to segment
    if on_plane is not None:
        np.testing.assert_allclose(pts[:, 2], on_plane, atol=1e-5)
    depsgraph = bpy.context.evaluated_depsgraph_get()
    for name in ("Column", "Crate", "Post"):
        verts = world_vertices(bpy.data.objects[name], depsgraph)
        d = prism_distance(pts, verts) - radius
        # float32 storage of the control points: 1e-5 of the scene's size.
        assert d.min() >= clearance - 2e-4, f"{name}: clearance {d.min():.6g} < {clearance}"
    return pts


# ---------------------------------------------------------------------------- command line
def test_cli_ground_route_keeps_the_clearance_from_the_true_pillars(tmp_path):
    pillars()
    ends()
    src = save(tmp_path)
    before = digest(src)
    out, rep = tmp_path / "out.blend", tmp_path / "report.json"
    code, text = cli("avoid", str(src), "-o", str(out), "--from", "Start", "--to", "Goal", "--obstacles", "Pillars",
                     "--clearance", str(CLEARANCE), "--ground", "--report", str(rep))
    assert code == 0, text
    assert "Made 'Start.route' around 3 obstacle(s)" in text and "Traceback" not in text
    assert digest(src) == before  # the input is never modified
    assert sorted(p.name for p in tmp_path.glob("*.blend*")) == ["out.blend", "scene.blend"]  # no temporaries left
    report = json.loads(rep.read_text())
    assert report["mode"] == "ground" and report["curve"] == "Start.route"
    assert {o["name"]: o["shape"] for o in report["obstacles"]} == {"Column": "box", "Crate": "box", "Post": "box"}
    assert report["certified_margin"] >= 0 and report["min_clearance"] >= CLEARANCE - 1e-9
    assert report["min_clearance_obstacle"] in {"Column", "Crate", "Post"}
    assert report["ratio"] > 1.0 and report["straight"] == pytest.approx(math.hypot(15.0, 0.3))
    assert report["input"] == str(src) and report["output"] == str(out)
    bpy.ops.wm.open_mainfile(filepath=str(out))
    curve = bpy.data.objects["Start.route"]
    assert curve.type == "CURVE" and curve.get(AVOID_CURVE_TAG) == "Pillars"
    np.testing.assert_allclose(np.array(curve.matrix_world), np.eye(4))
    pts = assert_route_keeps_clear(curve, (0, 0, 1), (15, 0.3, 1), CLEARANCE, on_plane=1.0)
    length = float(np.linalg.norm(np.diff(pts, axis=0), axis=1).sum())
    assert length == pytest.approx(report["length"], rel=1e-4)
    # Blender's own length of the saved spline agrees.
    assert curve.data.splines[0].calc_length(resolution=256) == pytest.approx(report["length"], rel=1e-3)


def test_cli_refuses_negative_clearance_and_writes_nothing(tmp_path):
    pillars()
    ends()
    src = save(tmp_path)
    before = digest(src)
    out = tmp_path / "out.blend"
    code, text = cli("avoid", str(src), "-o", str(out), "--from", "Start", "--to", "Goal", "--obstacles", "Pillars",
                     "--clearance", "-1")
    assert code == 2 and "--clearance" in text and "a length >= 0" in text, text
    assert not out.exists() and digest(src) == before


# ---------------------------------------------------------------------------- Python API
def test_api_route_in_3d_keeps_the_clearance_with_the_movers_radius():
    pillars()
    start, goal = ends((0.0, 0.0, 2.0), (15.0, 0.3, 2.5))
    bpy.ops.mesh.primitive_uv_sphere_add(radius=0.3, location=(0.0, -5.0, 0.0))
    bpy.context.object.name = "Drone"
    curve, report = pathglide.avoid("Start", "Goal", "Pillars", object="Drone", clearance=0.2, name="Flight")
    assert report["mode"] == "space" and curve.name == "Flight"
    assert report["radius"] == pytest.approx(0.3, rel=1e-6)  # the UV sphere's vertices lie on radius 0.3
    assert all(o["shape"] == "box" for o in report["obstacles"])  # auto: the smaller volume, in 3D too
    assert report["certified_margin"] >= 0
    assert_route_keeps_clear(curve, (0, 0, 2), (15, 0.3, 2.5), 0.2, radius=0.3)
    # Where it comes closest, and to which pillar: that pillar's box (its mesh's extent along
    # its own axes, the shape `auto` took) is the smallest clearance + radius away there.
    at, nearest = np.array(report["min_clearance_at"]), report["min_clearance_obstacle"]
    obj = bpy.data.objects[nearest]
    verts = world_vertices(obj, bpy.context.evaluated_depsgraph_get())
    rot = np.array(obj.matrix_world)[:3, :3]
    axes = rot / np.linalg.norm(rot, axis=0)
    local, q = verts @ axes, at @ axes
    gap = np.linalg.norm(np.maximum(np.maximum(local.min(axis=0) - q, q - local.max(axis=0)), 0.0))
    assert gap == pytest.approx(report["min_clearance"] + 0.3, abs=1e-6)
    # Again: the curve it made is refilled, not a second one.
    again, report2 = pathglide.avoid("Start", "Goal", ["Column", "Crate", "Post"], radius=0.0, name="Flight")
    assert again == curve and report2["replaced"] and len(bpy.data.curves) == 1


def test_api_routes_made_into_the_obstacles_collection_are_not_obstacles():
    # The panel puts a new curve in the active collection: often the obstacles' own.
    col = pillars()
    ends()
    first, report = pathglide.avoid("Start", "Goal", "Pillars", ground=True)
    for c in list(first.users_collection):
        c.objects.unlink(first)
    col.objects.link(first)
    again, report2 = pathglide.avoid("Start", "Goal", "Pillars", ground=True)  # refilled, not an obstacle
    other, report3 = pathglide.avoid("Start", "Goal", "Pillars", ground=True, name="Second")
    for r in (report2, report3):
        assert "Start.route" not in [o["name"] for o in r["obstacles"]]
    assert any("'Start.route' is in `obstacles` but is a route made by Avoid Obstacles" in m
               for m in report3["messages"])
    assert again == first and report3["length"] == pytest.approx(report["length"], rel=1e-12)


def test_api_refuses_a_name_taken_by_another_object():
    pillars()
    ends()
    with pytest.raises(PathglideError, match="'Start' is taken by an empty object"):
        pathglide.avoid("Start", "Goal", "Pillars", name="Start")


def test_api_unknown_obstacles_suggest_the_closest_name():
    pillars()
    ends()
    with pytest.raises(PathglideError, match=r"no collection or object called 'Pilars'.*'Pillars'"):
        pathglide.avoid("Start", "Goal", "Pilars")


# ---------------------------------------------------------------------------- shapes
def test_enclosing_sphere_and_box_of_scene_meshes_against_brute_force():
    col = pillars()
    bpy.ops.mesh.primitive_ico_sphere_add(subdivisions=3, radius=1.3, location=(3.0, 4.0, 5.0))
    ball = _into(bpy.context.object, col)
    ball.name = "Ball"
    ball.modifiers.new("Sub", "SUBSURF").levels = 1  # evaluated vertices only: shrinks a little
    depsgraph = bpy.context.evaluated_depsgraph_get()
    read, notes = read_obstacles("Pillars", "auto", depsgraph)
    assert not notes
    shapes = {o.name: o for o in read}
    assert shapes["Ball"].kind == "sphere" and shapes["Crate"].kind == "box"
    for o in read:
        verts = world_vertices(bpy.data.objects[o.name], depsgraph)
        for shape in ("sphere", "box"):
            s = read_obstacles(o.name, shape, depsgraph)[0][0].shape
            assert np.all(s.distance(verts) <= 1e-9 * (1 + np.abs(verts).max()))  # every vertex inside
        sphere = read_obstacles(o.name, "sphere", depsgraph)[0][0].shape
        assert isinstance(sphere, Sphere)
        assert sphere.radius == pytest.approx(scipy_min_radius(verts), rel=1e-6)
    crate = read_obstacles("Crate", "box", depsgraph)[0][0].shape
    assert isinstance(crate, Box)
    np.testing.assert_allclose(np.sort(crate.half_sizes), [0.7, 1.2, 2.0], atol=1e-6)  # exact for a box
    np.testing.assert_allclose(crate.centre, (8.0, -0.6, 2.0), atol=1e-6)


# ---------------------------------------------------------------------------- operator
def test_operator_says_what_is_missing_then_makes_the_route(tmp_path):
    col = pillars()
    a, b = ends()
    scene = bpy.context.scene
    settings = scene.pathglide_avoid
    with bpy.context.temp_override(scene=scene):
        assert not bpy.ops.pathglide.avoid_obstacles.poll()
        with pytest.raises(RuntimeError, match="Choose the object the route starts from"):
            bpy.ops.pathglide.avoid_obstacles()
        settings.from_object, settings.to_object = a, b
        with pytest.raises(RuntimeError, match="Choose the collection of obstacles"):
            bpy.ops.pathglide.avoid_obstacles()
        settings.obstacles, settings.ground, settings.clearance, settings.name = col, True, 0.4, "Lane"
        assert bpy.ops.pathglide.avoid_obstacles() == {"FINISHED"}
    lane = bpy.data.objects["Lane"]
    assert bpy.context.view_layer.objects.active == lane and lane.select_get()
    assert_route_keeps_clear(lane, (0, 0, 1), (15, 0.3, 1), 0.4, on_plane=1.0)
    settings.name = "Start"
    n = len(bpy.data.objects)
    with pytest.raises(RuntimeError, match="taken by an empty object"):
        bpy.ops.pathglide.avoid_obstacles()
    assert len(bpy.data.objects) == n
    path = save(tmp_path, "op.blend")
    bpy.ops.wm.open_mainfile(filepath=str(path))
    kept = bpy.context.scene.pathglide_avoid
    assert kept.obstacles.name == "Pillars" and kept.ground and kept.to_object.name == "Goal"
