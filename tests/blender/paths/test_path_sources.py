"""Every path source: mesh edge chains, Curves objects, joined splines, points."""

from __future__ import annotations

import bpy
import numpy as np
import pytest

import pathglide
from pathglide.addon.bake import BakeRequest, bake
from pathglide.addon.scene.paths import read_path
from pathglide.core.paths.families import FAMILIES, catmull_rom
from pathglide.core.requests.options import BakeOptions
from pathglide.core.timing import Constant

import reference as ref
import scenes


def mesh_object(name, verts, edges):
    me = bpy.data.meshes.new(name)
    me.from_pydata([tuple(v) for v in verts], [tuple(e) for e in edges], [])
    return scenes.link(bpy.data.objects.new(name, me))


def positions(obj, frames):
    return scenes.world_matrices(obj, frames)[:, :3, 3]


def test_a_mesh_chain_is_walked_from_its_lower_end():
    # The chain 3 - 0 - 2 - 1 with shuffled edges: vertex 1 is the lower-index end.
    verts = np.array([[0, 0, 0], [9, 0, 0], [6, 0, 0], [-3, 0, 0]], float)
    mesh = mesh_object("Track", verts, [(0, 2), (3, 0), (1, 2)])
    mesh.location = (0, 0, 5)
    obj = scenes.empty()
    report = pathglide.bake(obj, mesh, frames=(1, 13), timing="constant")
    assert report["objects"][0]["path_length"] == pytest.approx(12.0)
    np.testing.assert_allclose(positions(obj, [1, 4, 7, 13]), [(9, 0, 5), (6, 0, 5), (3, 0, 5), (-3, 0, 5)], atol=1e-5)


def test_a_mesh_loop_closes_and_families_smooth_it():
    angles = np.linspace(0, 2 * np.pi, 12, endpoint=False)
    verts = np.stack([np.cos(angles), np.sin(angles), np.zeros(12)], axis=1) * 4
    mesh = mesh_object("Loop", verts, [(i, (i + 1) % 12) for i in range(12)])
    src = read_path(mesh)
    assert src.path.cyclic and src.path.n_segments == 12
    smooth = read_path(mesh, family=FAMILIES.parse("natural-cubic:parameterisation=chordal"))
    # The closed natural spline through 12 points of a circle is close to the circle.
    r = np.linalg.norm(smooth.path.evaluate(np.linspace(0, 12, 200))[:, :2], axis=1)
    assert np.abs(r - 4).max() < 2e-3
    assert smooth.arclength.length == pytest.approx(2 * np.pi * 4, rel=3e-4)


def test_mesh_problems_name_the_vertex():
    branch = mesh_object("Y", [(0, 0, 0), (1, 0, 0), (2, 1, 0), (2, -1, 0)], [(0, 1), (1, 2), (1, 3)])
    with pytest.raises(pathglide.BakeError, match="The mesh 'Y': Vertex 1 has 3 edges: the mesh branches there"):
        pathglide.bake(scenes.empty("A"), branch, frames=(1, 10))
    parts = mesh_object("Two", [(0, 0, 0), (1, 0, 0), (5, 0, 0), (6, 0, 0)], [(0, 1), (2, 3)])
    with pytest.raises(pathglide.BakeError, match="Vertex 2 is not connected to vertex 0"):
        pathglide.bake(scenes.empty("B"), parts, frames=(1, 10))
    with pytest.raises(pathglide.core.errors.InvalidParameterError, match="Unknown family 'smooth'"):
        pathglide.bake(scenes.empty("C"), parts, frames=(1, 10), family="smooth")


def test_joined_splines_report_the_bridged_gap():
    path = scenes.poly_curve("Two", [(0, 0, 0), (4, 0, 0)])
    sp = path.data.splines.new("POLY")
    sp.points.add(1)
    sp.points[0].co, sp.points[1].co = (4, 3, 0, 1), (8, 3, 0, 1)
    obj = scenes.empty()
    report = pathglide.bake(obj, path, frames=(1, 12), timing="constant", join_splines=True)
    entry = report["objects"][0]
    assert entry["path_length"] == pytest.approx(11.0)
    assert any("Spline 0 of 'Two' ends 3 away from where spline 1 starts; the gap is bridged" in w for w in entry["warnings"])
    np.testing.assert_allclose(positions(obj, [12]), [(8, 3, 0)], atol=1e-5)
    with pytest.raises(pathglide.core.errors.InvalidParameterError, match="not both"):
        pathglide.bake(obj, path, frames=(1, 12), join_splines=True, spline=1)


def test_points_as_a_path():
    pts = np.array([(0, 0, 0), (3, 1, 0), (5, 4, 1), (9, 4, 0)], float)
    obj = scenes.empty()
    report = pathglide.bake(obj, pts, frames=(1, 20), timing="constant")
    want = catmull_rom(pts, "centripetal")
    assert report["objects"][0]["path"] == "path_points"
    got = positions(obj, [1, 20])
    np.testing.assert_allclose(got, [pts[0], pts[-1]], atol=1e-5)
    assert ref.distance_to_path(want, positions(obj, range(1, 21))).max() < 1e-5


# ---------------------------------------------------------------------------- Curves objects
def drawn_points(curves_obj) -> np.ndarray:
    """Blender's evaluated points of a Curves object, via Object Info -> Curve to Mesh."""
    ng = bpy.data.node_groups.new("Probe", "GeometryNodeTree")
    ng.interface.new_socket("Geometry", in_out="OUTPUT", socket_type="NodeSocketGeometry")
    info = ng.nodes.new("GeometryNodeObjectInfo")
    info.inputs["Object"].default_value = curves_obj
    info.transform_space = "RELATIVE"
    to_mesh = ng.nodes.new("GeometryNodeCurveToMesh")
    out = ng.nodes.new("NodeGroupOutput")
    ng.links.new(info.outputs["Geometry"], to_mesh.inputs["Curve"])
    ng.links.new(to_mesh.outputs["Mesh"], out.inputs[0])
    host = scenes.link(bpy.data.objects.new("Host", bpy.data.meshes.new("Host")))
    host.modifiers.new("probe", "NODES").node_group = ng
    ev = host.evaluated_get(bpy.context.evaluated_depsgraph_get())
    me = ev.to_mesh()
    co = np.empty(3 * len(me.vertices))
    me.vertices.foreach_get("co", co)
    ev.to_mesh_clear()
    return co.reshape(-1, 3)


POINTS = np.array([(0, 0, 0), (2, 1, 0), (3, 3, 1), (1, 4, 2), (-1, 2, 1)], float)


@pytest.mark.parametrize("cyclic", [False, True])
def test_curves_catmull_rom_matches_blender(cyclic):
    obj = scenes.curves_object(POINTS, cyclic=cyclic)
    src = read_path(obj)
    drawn = drawn_points(obj)
    assert len(drawn) > 40
    assert ref.distance_to_path(src.path, drawn).max() < 1e-5


HAS_SET_TYPES = "set_types" in bpy.types.Curves.bl_rna.functions


@pytest.mark.skipif(not HAS_SET_TYPES, reason="Curves.set_types exists from Blender 4.5")
@pytest.mark.parametrize("kind", ["POLY", "BEZIER", "NURBS"])
def test_curves_poly_bezier_and_nurbs_match_blender(kind):
    attrs = {}
    if kind == "BEZIER":
        attrs = {
            "handle_left": ("FLOAT_VECTOR", "POINT", [tuple(p - (0.5, 0.2, 0)) for p in POINTS]),
            "handle_right": ("FLOAT_VECTOR", "POINT", [tuple(p + (0.5, 0.2, 0)) for p in POINTS]),
        }
    if kind == "NURBS":
        attrs = {
            "nurbs_order": ("INT8", "CURVE", [3]),
            "knots_mode": ("INT8", "CURVE", [1]),
            "nurbs_weight": ("FLOAT", "POINT", [1.0, 2.0, 0.5, 1.0, 1.5]),
        }
    obj = scenes.curves_object(POINTS, kind, **attrs)
    src = read_path(obj)
    drawn = drawn_points(obj)
    assert ref.distance_to_path(src.path, drawn).max() < 1e-5
    # And the path covers what Blender draws, end to end.
    np.testing.assert_allclose(src.path.evaluate(0.0), drawn[0], atol=1e-5)


def test_objects_on_different_sources_of_one_curve_never_share_a_motion():
    """The motion cache once keyed on the curve's name: a joined bake reused spline 0's motion."""
    path = scenes.poly_curve("Two", [(0, 0, 0), (5, 0, 0)])
    scenes.add_bezier_spline(path.data, [(5, 0, 0), (5, 5, 0)], [(5, -1, 0), (5, 4, 0)], [(5, 1, 0), (5, 6, 0)])
    first, joined = scenes.empty("First"), scenes.empty("Joined")
    a, b = scenes.empty("PointsA"), scenes.empty("PointsB")
    bake([
        BakeRequest([first], BakeOptions(path="Two", spline=0, frames=(1, 10), timing=Constant())),
        BakeRequest([joined], BakeOptions(path="Two", join_splines=True, frames=(1, 10), timing=Constant())),
        BakeRequest([a], BakeOptions(path_points=((0, 0, 0), (10, 0, 0)), frames=(1, 10), timing=Constant())),
        BakeRequest([b], BakeOptions(path_points=((0, 0, 0), (0, 10, 0)), frames=(1, 10), timing=Constant())),
    ])
    end = {o.name: scenes.world_matrices(o, [10])[0][:3, 3] for o in (first, joined, a, b)}
    np.testing.assert_allclose(end["First"], (5, 0, 0), atol=1e-5)
    np.testing.assert_allclose(end["Joined"], (5, 5, 0), atol=1e-5)
    np.testing.assert_allclose(end["PointsA"], (10, 0, 0), atol=1e-5)
    np.testing.assert_allclose(end["PointsB"], (0, 10, 0), atol=1e-5)
