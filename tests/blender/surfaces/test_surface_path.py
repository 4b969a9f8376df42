"""Paths on surfaces from the scene: the command line, the Python API, the operator, the
cache, up from a surface, and bad input -- on real meshes (a subdivided terrain, a UV
sphere, a NURBS surface), saved and reopened.

Only ``geodesic`` is checked end to end on meshes here (and ``uv`` on a NURBS surface);
the other methods' geometry is the core's tests' subject.
"""

from __future__ import annotations

import hashlib
import json
import math

import bmesh
import bpy
import numpy as np
import pytest
from blendfiles import cli, digest, save

import pathglide
from pathglide.addon.bake.surface import SURFACE_CURVE_TAG
from pathglide.addon.scene import surfaces
from pathglide.addon.settings.options import settings_to_options
from pathglide.addon.settings.properties import settings_of
from pathglide.core.errors import PathglideError
from pathglide.core.surfaces.locate import locate
from pathglide.core.surfaces.mesh import TriangleMesh

import scenes


# ---------------------------------------------------------------------------- scenes
def bump(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """The terrain's height: a mountain between the ends, and ripples (a displacement)."""
    return 2.0 * np.exp(-(x**2 + y**2) / 4.0) + 0.15 * np.sin(1.3 * x) * np.cos(0.9 * y)


def terrain(name: str = "Terrain", segments: int = 40, subdivide: bool = True) -> bpy.types.Object:
    """A grid displaced by :func:`bump` (bmesh and numpy), moved and turned, with a simple
    Subdivision modifier: the path must run on the evaluated mesh in world space."""
    me = bpy.data.meshes.new(name)
    bm = bmesh.new()
    bmesh.ops.create_grid(bm, x_segments=segments, y_segments=segments, size=5.0)
    bm.to_mesh(me)
    bm.free()
    co = np.empty(3 * len(me.vertices))
    me.vertices.foreach_get("co", co)
    co = co.reshape(-1, 3)
    co[:, 2] = bump(co[:, 0], co[:, 1])
    me.vertices.foreach_set("co", co.ravel())
    me.update()
    obj = scenes.link(bpy.data.objects.new(name, me))
    obj.location = (1.0, -2.0, 0.5)
    obj.rotation_euler = (0.0, 0.0, 0.3)
    if subdivide:
        mod = obj.modifiers.new("Subdivide", "SUBSURF")
        mod.subdivision_type = "SIMPLE"
        mod.levels = 1
    return obj


def sphere(name: str = "Ball", radius: float = 2.0) -> bpy.types.Object:
    me = bpy.data.meshes.new(name)
    bm = bmesh.new()
    bmesh.ops.create_uvsphere(bm, u_segments=48, v_segments=24, radius=radius)
    bm.to_mesh(me)
    bm.free()
    return scenes.link(bpy.data.objects.new(name, me))


def empty_at(name: str, location) -> bpy.types.Object:
    obj = scenes.empty(name)
    obj.location = location
    return obj


def world_mesh(obj: bpy.types.Object) -> TriangleMesh:
    """The evaluated mesh in world space, read independently of the code under test."""
    dg = bpy.context.evaluated_depsgraph_get()
    ev = obj.evaluated_get(dg)
    me = ev.to_mesh()
    me.calc_loop_triangles()
    v = np.array([ev.matrix_world @ vert.co for vert in me.vertices], dtype=np.float64)
    f = np.array([tuple(t.vertices) for t in me.loop_triangles])
    ev.to_mesh_clear()
    return TriangleMesh.from_arrays(v, f, obj.name)


def curve_points(obj: bpy.types.Object) -> np.ndarray:
    cu = obj.data
    assert len(cu.splines) == 1 and cu.splines[0].type == "POLY"
    co = np.empty(4 * len(cu.splines[0].points))
    cu.splines[0].points.foreach_get("co", co)
    return co.reshape(-1, 4)[:, :3]


def distances(mesh: TriangleMesh, points: np.ndarray) -> np.ndarray:
    return np.array([locate(mesh, p).distance for p in points])


def state() -> str:
    """What a refused call must leave alone: data-blocks, transforms, curve and mesh geometry."""
    bpy.context.view_layer.update()  # world matrices as evaluated, before and after
    blocks = {kind: sorted(i.name for i in getattr(bpy.data, kind))
              for kind in ("objects", "meshes", "curves", "collections", "materials")}
    objects = {o.name: (np.array(o.matrix_world).round(9).tolist(), o.parent.name if o.parent else None,
                        sorted(o.keys()), [c.name for c in o.users_collection]) for o in bpy.data.objects}
    geometry = {}
    for cu in bpy.data.curves:
        geometry[cu.name] = [[tuple(p.co) for p in sp.points] for sp in cu.splines]
    for me in bpy.data.meshes:
        co = np.empty(3 * len(me.vertices))
        me.vertices.foreach_get("co", co)
        geometry[me.name] = (hashlib.sha256(co.tobytes()).hexdigest(), len(me.polygons))
    return repr((blocks, objects, geometry))


@pytest.fixture(autouse=True)
def fresh_cache():
    surfaces.clear_cache()
    yield
    surfaces.clear_cache()


# ---------------------------------------------------------------------------- command line
def test_cli_on_a_subdivided_terrain_writes_a_curve_on_the_evaluated_surface(tmp_path):
    obj = terrain()
    empty_at("Car", (-3.0, -4.5, 0.0))
    src = save(tmp_path)
    before = digest(src)
    out, rep = tmp_path / "out.blend", tmp_path / "report.json"
    code, text = cli("surface-path", str(src), "-o", str(out), "--surface", "Terrain", "--from", "Car",
                     "--to", "4.5,1.5,0", "--report", str(rep))
    assert code == 0, text
    assert "Made 'Terrain.path' on 'Terrain' by geodesic" in text and "Traceback" not in text
    assert digest(src) == before  # the input is never modified
    report = json.loads(rep.read_text())
    assert report["method"] == "geodesic" and report["curve"] == "Terrain.path" and report["surface"] == "Terrain"
    assert report["triangles"] == 2 * 4 * 40 * 40  # quads subdivided once, split in two
    for key in ("read_seconds", "prepare_seconds", "path_seconds"):
        assert report[key] >= 0
    assert report["prepared"] is True and report["input"] == str(src) and report["output"] == str(out)
    assert set(report["snap_distances"]) == {"from", "to"} and report["snap_distances"]["from"] > 0
    assert any("Made 'Terrain.path'" in m for m in report["messages"])
    bpy.ops.wm.open_mainfile(filepath=str(out))
    curve = bpy.data.objects["Terrain.path"]
    assert curve.type == "CURVE" and curve.get(SURFACE_CURVE_TAG) == "Terrain"
    np.testing.assert_allclose(np.array(curve.matrix_world), np.eye(4))
    assert curve.name in bpy.context.scene.collection.objects
    pts = curve_points(curve)
    assert len(pts) == report["points"]
    mesh = world_mesh(bpy.data.objects["Terrain"])
    assert distances(mesh, pts).max() <= 1e-5 * mesh.size
    length = float(np.linalg.norm(np.diff(pts, axis=0), axis=1).sum())
    assert length == pytest.approx(report["length"], rel=1e-6)
    assert length >= np.linalg.norm(pts[-1] - pts[0])
    # The ends are the snapped points of the objects asked for.
    car = np.array(bpy.data.objects["Car"].matrix_world.translation)
    assert np.linalg.norm(pts[0] - car) == pytest.approx(report["snap_distances"]["from"], rel=1e-5)
    # It climbs over the mountain's flank, not through it: the path is longer in 3D than in plan.
    plan = float(np.linalg.norm(np.diff(pts[:, :2], axis=0), axis=1).sum())
    assert length > plan
    del obj


def test_cli_on_a_uv_sphere_is_near_the_great_circle(tmp_path):
    sphere(radius=2.0)
    src = save(tmp_path)
    out, rep = tmp_path / "ball.blend", tmp_path / "ball.json"
    a, b = np.array([2.5, 0.2, 0.3]), np.array([-0.4, 2.4, -0.5])
    code, text = cli("surface-path", str(src), "-o", str(out), "--surface", "Ball", "--from", "2.5,0.2,0.3",
                     "--to", "-0.4,2.4,-0.5", "--name", "Meridian", "--report", str(rep), "--offset", "0")
    assert code == 0, text
    report = json.loads(rep.read_text())
    bpy.ops.wm.open_mainfile(filepath=str(out))
    pts = curve_points(bpy.data.objects["Meridian"])
    mesh = world_mesh(bpy.data.objects["Ball"])
    assert distances(mesh, pts).max() <= 1e-5 * mesh.size
    angle = math.acos(np.dot(a, b) / np.linalg.norm(a) / np.linalg.norm(b))
    assert np.linalg.norm(pts[-1] - pts[0]) <= report["length"] <= 2.0 * angle * 1.001
    assert report["length"] == pytest.approx(2.0 * angle, rel=0.02)


@pytest.mark.parametrize("where", ["edge", "vertex"])
def test_an_end_snapped_onto_an_edge_or_a_vertex(where):
    if where == "edge":
        sphere(radius=2.0)
        curve, report = pathglide.surface_path("Ball", (2.5, 0.0, 0.3), (-0.4, 2.4, -0.5))
    else:
        terrain("Hill", segments=8, subdivide=False)
        curve, report = pathglide.surface_path("Hill", (1.0, -2.0, 40.0), (3.0, 3.0, 0.0))
    assert report["length"] > 0


def test_ends_may_be_vertices_of_the_evaluated_surface():
    obj = terrain("Hill", segments=8, subdivide=False)
    mesh = world_mesh(obj)
    last = len(obj.data.vertices) - 1
    curve, report = pathglide.surface_path("Hill", "vertex:0", f"vertex:{last}")
    pts = curve_points(curve)
    world = np.array([obj.matrix_world @ obj.data.vertices[i].co for i in (0, last)])
    assert np.allclose(pts[[0, -1]], world, atol=1e-5)
    assert report["snap_distances"]["from"] == pytest.approx(0.0, abs=1e-6)
    assert distances(mesh, pts).max() <= 1e-5 * mesh.size
    with pytest.raises(PathglideError, match=r"`to` 'vertex:99999' names no vertex of the surface \(it has"):
        pathglide.surface_path("Hill", "vertex:0", "vertex:99999")


def test_cli_refuses_with_a_message_and_writes_nothing(tmp_path):
    terrain(subdivide=False)
    src = save(tmp_path)
    before = digest(src)
    out = tmp_path / "out.blend"
    code, text = cli("surface-path", str(src), "-o", str(out), "--surface", "Terrain", "--from", "1,1,0",
                     "--to", "1,1,0")
    assert code == 1 and "same point" in text and "--to" in text and "Traceback" not in text
    code, text = cli("surface-path", str(src), "-o", str(out), "--surface", "Terrain", "--from", "1,1,0")
    assert code == 2 and "give --to" in text
    code, text = cli("surface-path", str(src), "-o", str(out), "--surface", "Terrain", "--from", "Nowhere",
                     "--to", "1,1,0")
    assert code == 1 and "There is no object called 'Nowhere' for --from" in text
    code, text = cli("surface-path", str(src), "-o", str(out), "--surface", "Terrain", "--from", "-1,-1,0",
                     "--to", "1,1,0", "--name", "Terrain")
    assert code == 1 and "is taken by a mesh object; choose another --name" in text
    assert digest(src) == before and not out.exists()


# ---------------------------------------------------------------------------- Python API
def test_api_offset_lifts_along_the_normal_and_a_second_path_replaces_its_own_curve():
    obj = terrain(subdivide=False)
    a, b = empty_at("A", (-3.0, -3.0, 0.0)), empty_at("B", (3.5, 2.0, 1.0))
    curve, report = pathglide.surface_path(obj, a, b, offset=0.25)
    assert curve.name == "Terrain.path" and report["offset"] == 0.25 and report["replaced"] is False
    assert report["curve_length"] > 0
    mesh = world_mesh(obj)
    d = distances(mesh, curve_points(curve))
    assert np.allclose(d, 0.25, atol=0.02)  # lifted a quarter along the (smooth) normal
    again, second = pathglide.surface_path("Terrain", from_="A", to=np.array([0.0, 3.0, 0.0]))
    assert again == curve and second["replaced"] is True
    assert [o.name for o in bpy.data.objects if o.type == "CURVE"] == ["Terrain.path"]
    assert distances(mesh, curve_points(curve)).max() <= 1e-5 * mesh.size
    with pytest.raises(PathglideError, match="unknown keyword 'ofset'"):
        pathglide.surface_path(obj, a, b, ofset=1.0)


def test_api_on_a_nurbs_surface_uses_the_exact_surface_for_uv():
    bpy.ops.surface.primitive_nurbs_surface_surface_add(radius=2.0, location=(1.0, 0.0, 0.0))
    patch = bpy.context.active_object
    for method in ("geodesic", "uv"):
        curve, report = pathglide.surface_path(patch, (0.0, -1.0, 0.5), (2.0, 1.0, 0.5), method=method,
                                               name=f"On{method}")
        assert report["points"] >= 2 and report["length"] > 2.8
        assert report["snap_distances"]["from"] == pytest.approx(report["snap_distances"]["to"], rel=1e-6)


def test_the_cache_prepares_a_mesh_once_until_it_changes():
    obj = terrain(subdivide=False)
    first = pathglide.surface_path(obj, (-3, -3, 0), (3, 3, 0)).report
    second = pathglide.surface_path(obj, (-3, 3, 0), (3, -3, 0), name="Other").report
    assert first["prepared"] is True and first["prepare_seconds"] > 0
    assert second["prepared"] is False and second["prepare_seconds"] == 0.0
    obj.location.z += 1.0  # the world transform is part of what is prepared
    third = pathglide.surface_path(obj, (-3, 3, 0), (3, -3, 0), name="Other").report
    assert third["prepared"] is True
    obj.modifiers.new("Subdivide", "SUBSURF")  # so is the evaluated geometry
    assert pathglide.surface_path(obj, (-3, 3, 0), (3, -3, 0), name="Other").report["prepared"] is True


def test_ngons_are_split_into_triangles():
    me = bpy.data.meshes.new("Disc")
    bm = bmesh.new()
    bmesh.ops.create_circle(bm, cap_ends=True, radius=3.0, segments=24)  # one 24-gon
    bm.to_mesh(me)
    bm.free()
    disc = scenes.link(bpy.data.objects.new("Disc", me))
    curve, report = pathglide.surface_path(disc, (-2.0, 0.0, 0.0), (2.0, 0.5, 0.0))
    assert report["triangles"] == 22
    assert report["length"] == pytest.approx(math.hypot(4.0, 0.5), rel=1e-9)  # flat: straight
    del curve


# ---------------------------------------------------------------------------- operator
def test_operator_makes_the_curve_from_the_scene_settings_and_says_what_is_missing(tmp_path):
    obj = terrain(subdivide=False)
    a, b = empty_at("A", (-3.0, -3.0, 0.0)), empty_at("B", (3.0, 3.0, 0.0))
    scene = bpy.context.scene
    settings = scene.pathglide_surface
    with bpy.context.temp_override(scene=scene):
        assert not bpy.ops.pathglide.surface_path.poll()
        with pytest.raises(RuntimeError, match="Choose the surface"):
            bpy.ops.pathglide.surface_path()
        settings.surface, settings.from_object = obj, a
        with pytest.raises(RuntimeError, match="Choose the object the path goes to"):
            bpy.ops.pathglide.surface_path()
        settings.to_object, settings.offset, settings.name = b, 0.1, "Road"
        assert bpy.ops.pathglide.surface_path() == {"FINISHED"}
    road = bpy.data.objects["Road"]
    assert bpy.context.view_layer.objects.active == road and road.select_get()
    assert road.get(SURFACE_CURVE_TAG) == "Terrain"
    # A name taken by something else: an error, nothing changed.
    settings.name = "A"
    before = state()
    with pytest.raises(RuntimeError, match="taken by an empty object"):
        bpy.ops.pathglide.surface_path()
    assert state() == before
    # Saved and reopened: the settings and the curve are in the file.
    path = save(tmp_path, "op.blend")
    bpy.ops.wm.open_mainfile(filepath=str(path))
    kept = bpy.context.scene.pathglide_surface
    assert kept.surface.name == "Terrain" and kept.to_object.name == "B" and kept.method == "GEODESIC"
    assert "Road" in bpy.data.objects and len(curve_points(bpy.data.objects["Road"])) >= 2


# ---------------------------------------------------------------------------- riding the surface
def test_up_surface_keeps_a_baked_object_upright_on_the_surface(tmp_path):
    obj = terrain(subdivide=False)
    obj.rotation_euler = (0.0, 0.0, 0.0)
    obj.location = (0.0, 0.0, 0.0)
    pathglide.surface_path(obj, (-4.0, -1.0, 0.0), (4.5, -0.4, 0.0), name="Road")
    car = scenes.empty("Car")
    report = pathglide.bake(car, "Road", frames=(1, 60), up="surface:Terrain")
    assert report.objects[0].status == "baked"
    mesh = world_mesh(obj)
    scene = bpy.context.scene
    worst = 0.0
    for frame in range(1, 61, 7):
        scene.frame_set(frame)
        m = np.array(car.matrix_world)
        p, up, forward = m[:3, 3], m[:3, 2], m[:3, 1]
        at = locate(mesh, p)
        normal = mesh.vertex_normals[mesh.faces[at.face]].T @ at.barycentric
        normal /= np.linalg.norm(normal)
        # Forward is the path's tangent; up the smooth normal made square to it.
        square = normal - np.dot(normal, forward) * forward
        square /= np.linalg.norm(square)
        worst = max(worst, math.degrees(math.acos(min(1.0, float(np.dot(up, square))))))
        assert math.degrees(math.acos(min(1.0, float(np.dot(up, normal))))) < 5.0
        assert abs(np.dot(forward, up)) < 1e-5
    assert worst < 0.05
    # The panel shows it as its Surface Normal up, and gives it back as the same option.
    settings = settings_of(car)
    assert settings.up_kind == "SURFACE" and settings.up_object == obj
    assert settings_to_options(settings).up.surface == "Terrain"


def test_up_surface_names_a_missing_or_wrong_surface():
    scenes.poly_curve("Road", [(0, 0, 0), (5, 0, 0)])
    car = scenes.empty("Car")
    with pytest.raises(pathglide.BakeError) as err:
        pathglide.bake(car, "Road", frames=(1, 10), up="surface:Nope")
    assert "There is no object called 'Nope'" in str(err.value.report.objects[0].error)
    with pytest.raises(pathglide.BakeError) as err:
        pathglide.bake(car, "Road", frames=(1, 10), up="surface:Road")
    assert "is a curve object" in str(err.value.report.objects[0].error)


# ---------------------------------------------------------------------------- bad input
def _no_faces():
    me = bpy.data.meshes.new("Wire")
    me.from_pydata([(0, 0, 0), (1, 0, 0), (1, 1, 0)], [(0, 1), (1, 2)], [])
    scenes.link(bpy.data.objects.new("Wire", me))
    return {"surface": "Wire", "from_": (0, 0, 0), "to": (1, 1, 0)}


def _separate_pieces():
    me = bpy.data.meshes.new("Islands")
    v = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (5, 0, 0), (6, 0, 0), (6, 1, 0), (5, 1, 0)]
    me.from_pydata(v, [], [(0, 1, 2, 3), (4, 5, 6, 7)])
    scenes.link(bpy.data.objects.new("Islands", me))
    return {"surface": "Islands", "from_": (0.5, 0.5, 0), "to": (5.5, 0.5, 0)}


def _start_is_end():
    terrain("Hill", segments=8, subdivide=False)
    return {"surface": "Hill", "from_": (1.0, 1.0, 3.0), "to": (1.0, 1.0, 3.0)}


def _nan_vertex():
    me = bpy.data.meshes.new("Broken")
    me.from_pydata([(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0)], [], [(0, 1, 2, 3)])
    me.vertices[2].co = (float("nan"), 1.0, 0.0)
    scenes.link(bpy.data.objects.new("Broken", me))
    return {"surface": "Broken", "from_": (0.1, 0.1, 0), "to": (0.9, 0.2, 0)}


def _taken_by_a_mesh():
    terrain("Hill", segments=8, subdivide=False)
    return {"surface": "Hill", "from_": (-3, -3, 0), "to": (3, 3, 0), "name": "Hill"}


def _taken_by_a_users_curve():
    terrain("Hill", segments=8, subdivide=False)
    scenes.poly_curve("Mine", [(0, 0, 0), (1, 0, 0)])
    return {"surface": "Hill", "from_": (-3, -3, 0), "to": (3, 3, 0), "name": "Mine"}


def _not_a_surface():
    scenes.poly_curve("Rail", [(0, 0, 0), (1, 0, 0)])
    return {"surface": "Rail", "from_": (0, 0, 0), "to": (1, 0, 0)}


BAD = [
    (_no_faces, r"the mesh 'Wire' has no faces"),
    (_separate_pieces, r"separate pieces"),
    (_start_is_end, r"`from_` and `to` snap to the same point"),
    (_nan_vertex, r"the mesh 'Broken': vertex 2 is not finite"),
    (_taken_by_a_mesh, r"The name 'Hill' is taken by a mesh object"),
    (_taken_by_a_users_curve, r"The curve 'Mine' was not made by Path on Surface"),
    (_not_a_surface, r"'Rail' is a curve object; a path on a surface needs a mesh or a NURBS surface"),
]


@pytest.mark.parametrize("build, match", BAD, ids=[b.__name__.strip("_") for b, _ in BAD])
def test_bad_input_is_refused_by_name_and_changes_nothing(build, match, tmp_path):
    kwargs = build()
    before = state()
    with pytest.raises(PathglideError, match=match):
        pathglide.surface_path(**kwargs)
    assert state() == before
    # The same through the command line: exit 1, the message, the input as it was, no output.
    src = save(tmp_path, "bad.blend")
    digest_before, out = digest(src), tmp_path / "bad-out.blend"
    argv = ["surface-path", str(src), "-o", str(out), "--surface", kwargs["surface"]]
    for key, flag in (("from_", "--from"), ("to", "--to"), ("name", "--name")):
        if key in kwargs:
            value = kwargs[key]
            argv += [flag, value if isinstance(value, str) else ",".join(str(c) for c in value)]
    code, text = cli(*argv)
    assert code == 1 and "Traceback" not in text, text
    assert digest(src) == digest_before and not out.exists()


def test_an_end_far_from_the_surface_is_warned_of_with_its_distance():
    me = bpy.data.meshes.new("Floor")
    bm = bmesh.new()
    bmesh.ops.create_grid(bm, x_segments=8, y_segments=8, size=5.0)
    bm.to_mesh(me)
    bm.free()
    scenes.link(bpy.data.objects.new("Floor", me))
    curve, report = pathglide.surface_path("Floor", (0.3, 0.2, 40.0), (3.1, 2.9, 0.0))
    far = [m for m in report["messages"] if m.startswith("warning:") and "`from_` is" in m]
    assert far and f"{report['snap_distances']['from']:.4g}" in far[0]
    assert report["snap_distances"]["from"] == pytest.approx(40.0)
    assert report["length"] == pytest.approx(math.hypot(2.8, 2.7), rel=1e-9)


@pytest.mark.parametrize("method", ["plane", "greedy", "descent"])
def test_every_method_makes_a_curve_on_the_surface(method):
    obj = terrain(subdivide=False)
    ends = {"to": (4.0, 2.5, 0.0)} if method != "descent" else {}
    curve, report = pathglide.surface_path(obj, (-3.0, -3.5, 0.0), method=method, **ends)
    assert report["method"] == method and report["points"] >= 2
    mesh = world_mesh(obj)
    pts = curve_points(curve)
    assert distances(mesh, pts).max() <= 1e-5 * mesh.size
    if method == "descent":
        assert report["stop"] in ("minimum", "boundary", "length") and report["snap_distances"]["to"] is None
        assert np.all(np.diff(pts[:, 2]) <= 1e-6)  # downhill all the way (world up is +Z)
    else:
        assert report["length"] >= np.linalg.norm(pts[-1] - pts[0])
