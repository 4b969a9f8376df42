"""Path Through Points and the panel's path facts."""

from __future__ import annotations

import re

import bpy
import numpy as np
import pytest

from pathglide.addon.ui.path_tools import path_facts
from pathglide.core.paths.bezier import BezierPath
from pathglide.core.paths.families import through_points

import reference as ref
import scenes

POINTS = np.array([(0, 0, 0), (3, 1, 0), (5, 4, 1), (9, 4, 0), (12, 1, 2)], float)


def select(objs, active=None):
    for o in bpy.context.view_layer.objects:
        o.select_set(False)
    for o in objs:
        o.select_set(True)
    bpy.context.view_layer.objects.active = active


@pytest.mark.parametrize("family, params, exact", [
    ("CATMULL_ROM", {"parameterisation": "CHORDAL"}, True),
    ("NATURAL_CUBIC", {"parameterisation": "CHORDAL"}, True),
    ("KOCHANEK_BARTELS", {"tension": 0.5}, True),
    ("BSPLINE", {"degree": 3}, True),
    ("LAGRANGE", {"parameterisation": "UNIFORM"}, False),
])
def test_path_through_empties_in_name_order(family, params, exact):
    empties = [scenes.empty(f"Point.{i}") for i in (3, 0, 10, 2, 1)]
    order = [3, 0, 4, 2, 1]  # natural name order: Point.0, .1, .2, .3, .10 take POINTS[0..4]
    for e, i in zip(empties, order):
        e.location = POINTS[i]
    bpy.context.view_layer.update()
    select(empties)
    assert bpy.ops.pathglide.path_through_points(family=family, **params) == {"FINISHED"}
    made = bpy.context.active_object
    assert made.type == "CURVE" and made.data.splines[0].type == "BEZIER"
    name = family.lower().replace("_", "-")
    core_params = {k: (v.lower() if isinstance(v, str) else v) for k, v in params.items()}
    want, _ = through_points(POINTS, name, **core_params)
    got = BezierPath(scenes.stored_segments(made))
    dist = ref.distance_to_path(got, want.evaluate(np.linspace(0, want.n_segments, 301)))
    assert dist.max() < (1e-5 if exact else 2e-4) * 12


def test_path_through_a_mesh_loop_closes():
    angles = np.linspace(0, 2 * np.pi, 8, endpoint=False)
    verts = np.stack([np.cos(angles), np.sin(angles), np.zeros(8)], axis=1) * 3
    me = bpy.data.meshes.new("Ring")
    me.from_pydata([tuple(v) for v in verts], [(i, (i + 1) % 8) for i in range(8)], [])
    ring = scenes.link(bpy.data.objects.new("Ring", me))
    select([ring], ring)
    assert bpy.ops.pathglide.path_through_points(family="CATMULL_ROM") == {"FINISHED"}
    made = bpy.context.active_object
    assert made.data.splines[0].use_cyclic_u and len(made.data.splines[0].bezier_points) == 8


def test_poll_says_what_to_select():
    with pytest.raises(RuntimeError, match="Select two or more empties"):
        bpy.ops.pathglide.path_through_points()


def test_path_facts_report_length_and_continuity():
    path = scenes.poly_curve("Poly", [(0, 0, 0), (3, 0, 0), (3, 4, 0)])
    facts, continuity = path_facts(path, None, False, None)
    assert facts == "Length 7, 2 segment(s)"
    assert re.fullmatch(r"C0 at joint 1 \(90\.0°\)", continuity)
    smooth = scenes.bezier_curve("S")
    assert path_facts(smooth, None, False, None)[1] == "G1 at all 2 joints"
    empty_curve = scenes.link(bpy.data.objects.new("Nothing", bpy.data.curves.new("Nothing", "CURVE")))
    assert path_facts(empty_curve, None, False, None) == ("", "The curve 'Nothing' is empty (it has no splines).")


def test_path_facts_follow_changes_to_a_curves_object():
    # The cached facts must notice every attribute the path is read from, not only
    # the positions: closing the curve adds a segment, a new type changes the joints.
    hair = scenes.curves_object([(0, 0, 0), (3, 0, 0), (3, 4, 0)])  # Catmull-Rom
    facts, continuity = path_facts(hair, None, False, None)
    assert facts.endswith("2 segment(s)") and continuity == "C1 at all 1 joint"
    hair.data.attributes["cyclic"].data[0].value = True
    facts, continuity = path_facts(hair, None, False, None)
    assert facts.endswith("3 segment(s)") and continuity == "C1 at all 3 joints"
    if "set_types" not in bpy.types.Curves.bl_rna.functions:
        return  # Blender 4.2: the type cannot be changed safely from Python (writing the
        # curve_type attribute directly leaves Blender's type counts stale: it aborts later)
    hair.data.set_types(type="POLY")
    facts, continuity = path_facts(hair, None, False, None)
    assert facts == "Length 12, 3 segment(s)" and continuity.startswith("C0 at joints 1 (90.0°), 2")


def test_the_panel_shows_the_facts_of_a_mesh_path():
    """The panel passes the mesh family it shows (a typed Family) to the facts it draws."""
    from pathglide.addon.ui.path_tools import settings_path_facts

    mesh = scenes.mesh_chain("Chain", np.array([[0, 0, 0], [1, 0, 0], [2, 1, 0], [3, 1, 0]], float))
    obj = scenes.empty("Rider")
    obj.pathglide.path = mesh
    obj.pathglide.family = "CATMULL_ROM"
    facts, continuity = settings_path_facts(obj.pathglide)
    assert facts.startswith("Length ") and "3 segment(s)" in facts, (facts, continuity)
    obj.pathglide.family = "LINEAR"
    assert settings_path_facts(obj.pathglide)[1].startswith("C0")
