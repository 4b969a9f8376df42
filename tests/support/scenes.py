"""Building test scenes from factory settings with plain bpy calls, and reading them back.

Reading is done here independently of Pathglide's own scene reader, so tests compare
Pathglide's results with what Blender itself stores and evaluates.
"""

from __future__ import annotations

from collections.abc import Sequence

import bpy
import numpy as np

import reference as ref


def link(obj: bpy.types.Object) -> bpy.types.Object:
    bpy.context.scene.collection.objects.link(obj)
    return obj


def bezier_curve(
    name: str,
    points: Sequence[Sequence[float]] = ref.S_CURVE_POINTS,
    left: Sequence[Sequence[float]] = ref.S_CURVE_LEFT,
    right: Sequence[Sequence[float]] = ref.S_CURVE_RIGHT,
    cyclic: bool = False,
) -> bpy.types.Object:
    """A curve object with one Bézier spline (free handles)."""
    cu = bpy.data.curves.new(name, "CURVE")
    cu.dimensions = "3D"
    add_bezier_spline(cu, points, left, right, cyclic)
    return link(bpy.data.objects.new(name, cu))


def add_bezier_spline(cu, points, left, right, cyclic=False):
    sp = cu.splines.new("BEZIER")
    sp.bezier_points.add(len(points) - 1)
    for bp, p, hl, hr in zip(sp.bezier_points, points, left, right):
        bp.handle_left_type = bp.handle_right_type = "FREE"
        bp.co, bp.handle_left, bp.handle_right = p, hl, hr
    sp.use_cyclic_u = cyclic
    return sp


def auto_bezier_curve(name: str, points: Sequence[Sequence[float]], cyclic: bool = False) -> bpy.types.Object:
    """A smooth Bézier curve through points, handles computed by Blender (AUTO)."""
    cu = bpy.data.curves.new(name, "CURVE")
    cu.dimensions = "3D"
    sp = cu.splines.new("BEZIER")
    sp.bezier_points.add(len(points) - 1)
    for bp, p in zip(sp.bezier_points, points):
        bp.co = p
        bp.handle_left_type = bp.handle_right_type = "AUTO"
    sp.use_cyclic_u = cyclic
    return link(bpy.data.objects.new(name, cu))


def poly_curve(name: str, points: Sequence[Sequence[float]], cyclic: bool = False) -> bpy.types.Object:
    cu = bpy.data.curves.new(name, "CURVE")
    cu.dimensions = "3D"
    sp = cu.splines.new("POLY")
    sp.points.add(len(points) - 1)
    for pt, p in zip(sp.points, points):
        pt.co = (*p, 1.0)
    sp.use_cyclic_u = cyclic
    return link(bpy.data.objects.new(name, cu))


def nurbs_curve(name: str, coords: Sequence[Sequence[float]], order: int | None = None) -> bpy.types.Object:
    """A curve object with one NURBS spline through control points (x, y, z, w)."""
    cu = bpy.data.curves.new(name, "CURVE")
    sp = cu.splines.new("NURBS")
    sp.points.add(len(coords) - 1)
    for p, c in zip(sp.points, coords):
        p.co = c
    if order is not None:
        sp.order_u = order
    return link(bpy.data.objects.new(name, cu))


def empty(name: str = "Follower") -> bpy.types.Object:
    return link(bpy.data.objects.new(name, None))


def camera(name: str = "Camera") -> bpy.types.Object:
    return link(bpy.data.objects.new(name, bpy.data.cameras.new(name)))


def stored_segments(curve_obj: bpy.types.Object, spline: int = 0) -> np.ndarray:
    """World-space control points of a Bézier spline as Blender stores them, (m, 4, 3)."""
    sp = curve_obj.data.splines[spline]
    mw = np.array(curve_obj.matrix_world, dtype=float)
    pts = [tuple(np.array(v, dtype=float) for v in (bp.co, bp.handle_left, bp.handle_right)) for bp in sp.bezier_points]
    n = len(pts)
    count = n if sp.use_cyclic_u else n - 1
    segs = []
    for i in range(count):
        j = (i + 1) % n
        segs.append([pts[i][0], pts[i][2], pts[j][1], pts[j][0]])
    segs = np.array(segs)
    return segs @ mw[:3, :3].T + mw[:3, 3]


def world_matrices(obj: bpy.types.Object, frames: Sequence[int]) -> np.ndarray:
    """obj.matrix_world at each frame, as Blender evaluates it, shape (F, 4, 4)."""
    scene = bpy.context.scene
    out = []
    for f in frames:
        scene.frame_set(int(f))
        out.append(np.array(obj.matrix_world, dtype=float))
    return np.array(out)


def fcurve_snapshot() -> dict:
    """Everything animation-related in the file, for 'nothing changed' assertions."""
    snap = {"actions": sorted(a.name for a in bpy.data.actions), "objects": {}}
    for obj in bpy.data.objects:
        entry = {
            "rotation_mode": obj.rotation_mode,
            "basis": np.array(obj.matrix_basis, dtype=float).round(12).tolist(),
            "action": obj.animation_data.action.name if obj.animation_data and obj.animation_data.action else None,
            "curves": {},
        }
        for fc in all_fcurves(obj):
            kp = fc.keyframe_points
            co = np.empty(2 * len(kp), np.float32)
            kp.foreach_get("co", co)
            hl = np.empty(2 * len(kp), np.float32)
            kp.foreach_get("handle_left", hl)
            interp = np.empty(len(kp), np.int32)
            kp.foreach_get("interpolation", interp)
            entry["curves"][(fc.data_path, fc.array_index)] = (co.tolist(), hl.tolist(), interp.tolist())
        snap["objects"][obj.name] = entry
    return snap


def all_fcurves(obj: bpy.types.Object) -> list:
    """The F-Curves animating obj, read the way each Blender version exposes them."""
    ad = obj.animation_data
    if ad is None or ad.action is None:
        return []
    from bpy_extras import anim_utils

    if hasattr(bpy.types, "ActionSlot"):
        if ad.action_slot is None:
            return []
        bag = anim_utils.action_get_channelbag_for_slot(ad.action, ad.action_slot)
        return list(bag.fcurves) if bag is not None else []
    return list(ad.action.fcurves)


def fcurve(obj: bpy.types.Object, data_path: str, index: int):
    for fc in all_fcurves(obj):
        if fc.data_path == data_path and fc.array_index == index:
            return fc
    return None


def keys(obj: bpy.types.Object, data_path: str, index: int) -> np.ndarray:
    """Key (frame, value) pairs of one channel, shape (n, 2); empty if no curve."""
    fc = fcurve(obj, data_path, index)
    if fc is None:
        return np.zeros((0, 2), np.float32)
    co = np.empty(2 * len(fc.keyframe_points), np.float32)
    fc.keyframe_points.foreach_get("co", co)
    return co.reshape(-1, 2)


def keyframe_location(obj: bpy.types.Object, frames: Sequence[float], values: Sequence[Sequence[float]]) -> None:
    """Give obj location keys with keyframe_insert (the user's way)."""
    for f, v in zip(frames, values):
        obj.location = v
        obj.keyframe_insert("location", frame=f)


def curves_object(points, kind="CATMULL_ROM", cyclic=False, **attrs) -> bpy.types.Object:
    """A Curves object with one curve through ``points``; ``attrs`` maps attribute
    names to ``(data type, domain, values)``."""
    cv = bpy.data.hair_curves.new("Hair")
    cv.add_curves([len(points)])
    for p, co in zip(cv.points, points):
        p.position = co
    a = cv.attributes
    (a.get("cyclic") or a.new("cyclic", "BOOLEAN", "CURVE")).data[0].value = cyclic
    (a.get("resolution") or a.new("resolution", "INT", "CURVE")).data[0].value = 24
    for name, (dtype, domain, values) in attrs.items():
        att = a.get(name) or a.new(name, dtype, domain)
        for d, v in zip(att.data, values):
            if dtype == "FLOAT_VECTOR":
                d.vector = v
            else:
                d.value = v
    if kind != "CATMULL_ROM":
        cv.set_types(type=kind)  # last, so no evaluation cache goes stale (4.5+)
    return link(bpy.data.objects.new("Hair", cv))


def grease_pencil(name: str, strokes: Sequence[np.ndarray], cyclic: Sequence[bool] = ()) -> bpy.types.Object:
    """A grease pencil with one layer and one drawing at frame 1 holding ``strokes``.

    Legacy Grease Pencil where Blender still has it (4.2), the new one from 4.3
    (detected by feature: the new one's layers make frames with a ``drawing``).
    """
    cyclic = list(cyclic) + [False] * (len(strokes) - len(cyclic))
    new_kind = hasattr(bpy.types, "GreasePencilDrawing")
    coll = getattr(bpy.data, "grease_pencils_v3", None) if new_kind else None
    coll = coll if coll is not None else bpy.data.grease_pencils
    gp = coll.new(name)
    layer = gp.layers.new("Stroke Layer")
    frame = layer.frames.new(1)
    if new_kind:
        drawing = frame.drawing
        if not strokes:  # add_strokes([]) crashes Blender
            return link(bpy.data.objects.new(name, gp))
        drawing.add_strokes([len(s) for s in strokes])
        drawing.attributes["position"].data.foreach_set("vector", np.concatenate(strokes).astype(np.float32).ravel())
        for st, c in zip(drawing.strokes, cyclic):
            st.cyclic = c
    else:
        for pts, c in zip(strokes, cyclic):
            st = frame.strokes.new()
            st.points.add(len(pts))
            st.points.foreach_set("co", np.asarray(pts, dtype=np.float32).ravel())
            st.use_cyclic = c
    obj = link(bpy.data.objects.new(name, gp))
    bpy.context.scene.frame_set(1)
    return obj


def mesh_chain(name: str, points: np.ndarray, closed: bool = False) -> bpy.types.Object:
    """A mesh whose edges join ``points`` in order (a loop when ``closed``)."""
    n = len(points)
    edges = [(i, i + 1) for i in range(n - 1)] + ([(n - 1, 0)] if closed else [])
    me = bpy.data.meshes.new(name)
    me.from_pydata([tuple(p) for p in points], edges, [])
    return link(bpy.data.objects.new(name, me))
