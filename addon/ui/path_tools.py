"""Path tools: "Path Through Points", and path facts for the panel.

Path Through Points makes a new curve object through selected empties (in name
order) or the active mesh's vertices (along its edge chain when it has one), by any
interpolation family.  The curve is an exact Bézier copy of the family's curve when
the family converts exactly (every cubic family, B-splines up to degree three);
otherwise a Bézier approximation within a tolerance, and the report says how close.
"""

from __future__ import annotations

import re
from typing import cast

import bpy
import numpy as np
from bpy.props import BoolProperty, EnumProperty, FloatProperty, IntProperty
from numpy.typing import NDArray

from ...core.errors import PathglideError
from ...core.paths.continuity import joint_continuity, summary
from ...core.paths.conversion import to_cubic_bezier
from ...core.paths.families import Family, through_points
from ..scene.curves import new_bezier_curve
from ..scene.paths import curves_fingerprint, mesh_chain, read_path
from ..scene.transforms import to_world
from ..settings.options import panel_family
from ..settings.properties import FAMILY_ITEMS, PARAMETERISATION_ITEMS, PATHGLIDE_PG_settings
from .context import OperatorResult, layout_of, present


def _natural_key(name: str) -> list[object]:
    return [int(t) if t.isdigit() else t.lower() for t in re.split(r"(\d+)", name)]


def gather_points(context: bpy.types.Context) -> tuple[NDArray[np.float64], bool, str]:
    """World-space points for Path Through Points, whether they close a loop, and where they came from.

    Selected empties win (ordered by name, ``Point.2`` before ``Point.10``); otherwise
    the active mesh's vertices, along its edge chain when its edges form one, else in
    index order.
    """
    empties = sorted((o for o in context.selected_objects if o.type == "EMPTY"), key=lambda o: _natural_key(o.name))
    if len(empties) >= 2:
        pts = np.array([np.array(o.matrix_world.translation, dtype=np.float64) for o in empties])
        return pts, False, f"{len(empties)} selected empties"
    obj = context.active_object
    if obj is not None and obj.type == "MESH" and len(cast(bpy.types.Mesh, obj.data).vertices) >= 2:
        local, closed, how = mesh_chain(obj, loose=True)
        where = how if how == "vertex order" else f"its {how}"
        return to_world(obj, local), closed, f"the vertices of {obj.name!r} ({where})"
    raise PathglideError("Select two or more empties, or make a mesh with two or more vertices active.", "points")


class PATHGLIDE_OT_path_through_points(bpy.types.Operator):
    bl_idname = "pathglide.path_through_points"
    bl_label = "Path Through Points"
    bl_description = (
        "Create a curve through the selected empties (in name order) or the active mesh's vertices, "
        "with the interpolation family you choose"
    )
    bl_options = {"REGISTER", "UNDO"}

    family: EnumProperty(name="Family", items=FAMILY_ITEMS, default="CATMULL_ROM")
    parameterisation: EnumProperty(name="Knots", items=PARAMETERISATION_ITEMS, default="CENTRIPETAL")
    tension: FloatProperty(name="Tension", default=0.0, soft_min=-1.0, soft_max=1.0)
    continuity: FloatProperty(name="Continuity", default=0.0, soft_min=-1.0, soft_max=1.0)
    bias: FloatProperty(name="Bias", default=0.0, soft_min=-1.0, soft_max=1.0)
    degree: IntProperty(name="Degree", default=3, min=1, max=9)
    cyclic: BoolProperty(name="Closed", default=False, description="Close the path (a mesh loop closes by itself)")
    tolerance: FloatProperty(
        name="Tolerance", default=1e-5, min=1e-9, max=0.1, precision=6,
        description="For families that are not cubic: largest distance of the Bézier copy, relative to the size",
    )

    @classmethod
    def poll(cls, context: bpy.types.Context) -> bool:
        empties = [o for o in context.selected_objects if o.type == "EMPTY"]
        obj = context.active_object
        if len(empties) >= 2 or (obj is not None and obj.type == "MESH" and len(cast(bpy.types.Mesh, obj.data).vertices) >= 2):
            return True
        cls.poll_message_set("Select two or more empties, or make a mesh with two or more vertices active")
        return False

    def draw(self, context: bpy.types.Context) -> None:
        layout = layout_of(self)
        layout.use_property_split = True
        layout.prop(self, "family")
        if self.family in ("CATMULL_ROM", "NATURAL_CUBIC", "LAGRANGE"):
            layout.prop(self, "parameterisation")
        if self.family == "KOCHANEK_BARTELS":
            for name in ("tension", "continuity", "bias"):
                layout.prop(self, name)
        if self.family == "BSPLINE":
            layout.prop(self, "degree")
        if self.family != "LAGRANGE":
            layout.prop(self, "cyclic")
        layout.prop(self, "tolerance")

    def _params(self) -> tuple[str, dict[str, object]]:
        name = self.family.lower().replace("_", "-")
        params: dict[str, object] = {}
        if name in ("catmull-rom", "natural-cubic", "lagrange"):
            params["parameterisation"] = self.parameterisation.lower()
        if name == "kochanek-bartels":
            params.update(tension=self.tension, continuity=self.continuity, bias=self.bias)
        if name == "bspline":
            params["degree"] = self.degree
        return name, params

    def execute(self, context: bpy.types.Context) -> OperatorResult:
        try:
            points, closed, source = gather_points(context)
            name, params = self._params()
            cyclic = (self.cyclic or closed) and name != "lagrange"
            path, messages = through_points(points, name, cyclic=cyclic, **params)
            conv = to_cubic_bezier(path, tolerance=self.tolerance)
        except PathglideError as exc:
            self.report({"ERROR"}, str(exc))
            return {"CANCELLED"}
        pts, left, right = conv.path.to_spline()
        obj = new_bezier_curve("Path", pts, left, right, conv.path.cyclic, present(context.collection, "a collection"))
        for o in context.selected_objects:
            o.select_set(False)
        obj.select_set(True)
        present(context.view_layer, "a view layer").objects.active = obj
        for m in messages:
            self.report({"WARNING" if m.level == "WARNING" else "INFO"}, m.text)
        how = "exactly" if conv.exact else f"within {conv.max_error:.3g} (a Bézier copy of a higher-degree curve)"
        self.report(
            {"INFO"},
            f"Created {obj.name!r} through {source}, {name} {how}; continuity: {summary(joint_continuity(path))}.",
        )
        return {"FINISHED"}


_INFO_CACHE: dict[tuple[object, ...], tuple[str, str]] = {}


def path_facts(obj: bpy.types.Object, spline: int | None, join: bool, family: Family | None) -> tuple[str, str]:
    """(``"18.61 m, 3 segments"``, continuity summary), or ("", error) -- for the panel.

    Cached on the path's geometry, so redrawing the panel costs a few array reads.
    """
    key = (obj.name, obj.type, spline, join, family, _fingerprint(obj))
    if key not in _INFO_CACHE:
        if len(_INFO_CACHE) > 64:
            _INFO_CACHE.clear()
        try:
            src = read_path(obj, spline, join, family)
            facts = f"Length {src.arclength.length:.6g}, {src.path.n_segments} segment(s)"
            _INFO_CACHE[key] = (facts, summary(joint_continuity(src.path)))
        except PathglideError as exc:
            _INFO_CACHE[key] = ("", str(exc))
    return _INFO_CACHE[key]


def settings_path_facts(settings: PATHGLIDE_PG_settings) -> tuple[str, str]:
    """:func:`path_facts` of the path an object's settings name, as the panel shows it."""
    path = settings.path
    if path is None:
        return "", "No path chosen"
    family = panel_family(settings) if path.type == "MESH" else None
    spline = None if settings.join_splines else int(settings.spline)
    return path_facts(path, spline, bool(settings.join_splines), family)


def _fingerprint(obj: bpy.types.Object) -> tuple[object, ...]:
    parts: list[object] = [tuple(np.array(obj.matrix_world, dtype=np.float64).ravel().round(12))]
    data = obj.data
    if obj.type == "CURVE":
        for sp in cast(bpy.types.Curve, data).splines:
            coll = sp.bezier_points if sp.type == "BEZIER" else sp.points
            width = 3 if sp.type == "BEZIER" else 4
            arr = np.empty(width * len(coll))
            if len(coll):
                coll.foreach_get("co", arr)
            extra = np.empty(6 * len(coll)) if sp.type == "BEZIER" else np.empty(0)
            if sp.type == "BEZIER" and len(coll):
                h = np.empty(3 * len(coll))
                coll.foreach_get("handle_left", h)
                extra[: 3 * len(coll)] = h
                coll.foreach_get("handle_right", h)
                extra[3 * len(coll) :] = h
            parts.append((sp.type, sp.use_cyclic_u, sp.order_u, sp.use_endpoint_u, sp.use_bezier_u, arr.tobytes(), extra.tobytes()))
    elif obj.type == "MESH":
        mesh = cast(bpy.types.Mesh, data)
        co = np.empty(3 * len(mesh.vertices))
        mesh.vertices.foreach_get("co", co)
        ed = np.empty(2 * len(mesh.edges), dtype=np.int64)
        mesh.edges.foreach_get("vertices", ed)
        parts.append((co.tobytes(), ed.tobytes()))
    elif obj.type == "CURVES":
        parts.append(curves_fingerprint(cast(bpy.types.Curves, data)))
    return tuple(parts)


CLASSES = (PATHGLIDE_OT_path_through_points,)
