"""Reading the scene: paths from curve objects, world matrices over frames.

Everything here reads Blender data and hands numpy arrays to the core; nothing here
changes the scene except the current frame, which is always restored.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Iterable, Sequence

import bpy
import numpy as np
from numpy.typing import NDArray

from ..core.arclength import ArcLength
from ..core.bezier import BezierPath
from ..core.chains import walk_chain
from ..core.errors import PathError
from ..core.fitting import FittedTiming, PositionFit, fit_positions, fit_summary
from ..core.interpolation import catmull_rom, family_from_text, through_points
from ..core.messages import Message
from ..core.nurbs import blender_nurbs
from ..core.path import CompositePath, Path
from ..core.rotation import quaternion_from_matrix
from ..core.timing import DistanceFunction
from . import compat


@dataclasses.dataclass
class PathSource:
    """A path read from a curve object, in world space, with its arc-length table.

    Attributes
    ----------
    name : str
        The curve object's name.
    spline : int
        Index of the spline followed.
    path : Path
    arclength : ArcLength
    messages : list of Message
        Choices made on the user's behalf (which spline), things ignored.
    fit : PositionFit or None
        For a path fitted to timed positions: the fit, whose timing the bake uses.
    curve : bpy.types.Object or None
        The curve object made for a fitted path, once the bake has made it.
    tilt : ndarray, shape (m + 1,), or None
        The curve's tilt (radians) at the path's joints ``u = 0 .. m``; ``None`` when
        the path has none (a mesh, points, a fit).
    """

    name: str
    spline: int
    path: Path
    arclength: ArcLength
    messages: list[Message]
    fit: PositionFit | None = None
    curve: bpy.types.Object | None = None
    tilt: NDArray[np.float64] | None = None

    @property
    def timing(self) -> DistanceFunction | None:
        """The timing the path carries (a fit's recorded timing), if any."""
        return FittedTiming(self.fit, self.arclength) if self.fit is not None else None

    @property
    def duration(self) -> float | None:
        """Seconds the path's own timing lasts (a fit's recorded time range), if any."""
        if self.fit is None:
            return None
        t0, t1 = self.fit.time_range
        return t1 - t0


def as_array(value: object) -> NDArray[np.float64]:
    """A mathutils Matrix or Vector as a float64 array.

    Blender stores single precision; on 5.0 ``np.array(matrix)`` is float32, and
    products of float32 arrays would lose the precision the core computes in.
    """
    return np.array(value, dtype=np.float64)


def point_array(collection: bpy.types.bpy_prop_collection, attr: str, width: int) -> NDArray[np.float64]:
    """``attr`` of every item of a collection in one ``foreach_get``, shape (n, width)."""
    out = np.empty(len(collection) * width, dtype=np.float64)
    collection.foreach_get(attr, out)
    return out.reshape(-1, width)


def _article(word: str) -> str:
    return "an" if word[:1] in "aeiou" else "a"


def read_path(
    obj: bpy.types.Object,
    spline: int | None = None,
    join_splines: bool = False,
    family: str | None = None,
) -> PathSource:
    """The path of a curve, mesh or Curves object, in world space.

    Parameters
    ----------
    obj : bpy.types.Object
        A curve object (Bézier, Poly or NURBS splines; NURBS exactly as Blender draws
        them), a mesh whose edges form one chain or loop, or a Curves object.
    spline : int, optional
        Which spline (curve of a Curves object) to follow; by default the first, and
        a message says so when there are more.
    join_splines : bool
        Follow all splines one after another; a gap between the end of one and the
        start of the next is bridged by a straight segment and reported.
    family : str, optional
        ``NAME[:key=value,...]``: how a mesh's vertex chain becomes a path (default
        ``linear``, the mesh's own edges; see :mod:`...core.interpolation`).

    Raises
    ------
    PathError
        The object cannot be followed; the message names it and says why.
    """
    name = obj.name
    messages: list[Message] = []
    tilts: list[NDArray[np.float64] | None] = []
    if obj.type == "CURVE":
        parts, index, tilts = _curve_splines(obj, spline, join_splines, messages)
    elif obj.type == "CURVES":
        parts, index, tilts = _curves_curves(obj, spline, join_splines, messages)
    elif obj.type == "MESH":
        parts, index = [_mesh_chain(obj, family, messages)], 0
    else:
        raise PathError(
            f"The path {name!r} is {_article(obj.type.lower())} {obj.type.lower()} object; choose a curve, a mesh "
            "whose edges form a chain, or a Curves object.",
            "path",
        )
    if family is not None and obj.type != "MESH":
        messages.append(Message.info(f"`family` applies to mesh paths; the curve {name!r} is followed as drawn."))
    gaps: list[tuple[int, float]] = []
    if len(parts) > 1:
        path, gaps = CompositePath.join(parts)
        for k, gap in gaps:
            messages.append(Message.warning(
                f"Spline {k} of {name!r} ends {gap:.4g} away from where spline {k + 1} starts; the gap is bridged "
                "by a straight segment."
            ))
    else:
        path = parts[0]
    tilt = _joined_tilt(parts, tilts, {k for k, _ in gaps}) if tilts else None
    try:
        path = path.transformed(as_array(obj.matrix_world))
        table = ArcLength(path)
    except PathError as exc:
        where = f"Spline {index} of the curve {name!r}" if obj.type != "MESH" else f"The mesh {name!r}"
        raise PathError(f"{where}: {exc}", exc.parameter) from None
    if obj.type == "CURVE" and (obj.data.shape_keys is not None or len(obj.modifiers)):
        messages.append(Message.warning(
            f"The curve {name!r} has shape keys or modifiers; Pathglide follows its control points as drawn "
            "in Edit Mode."
        ))
    if is_animated(obj):
        messages.append(Message.warning(
            f"The path {name!r} moves during the animation; Pathglide follows it where it is on the "
            f"current frame ({bpy.context.scene.frame_current})."
        ))
    return PathSource(name, index, path, table, messages, tilt=tilt)


def points_path(points: NDArray[np.float64], family: str | None = None) -> PathSource:
    """A path through world-space points (a spec file's ``path_points``).

    ``family`` defaults to centripetal Catmull-Rom: it passes through every point
    without cusps or overshooting loops.
    """
    name, params = family_from_text(family) if family is not None else ("catmull-rom", {})
    path, messages = through_points(points, name, **params)
    return PathSource("path_points", 0, path, ArcLength(path), list(messages))


def _key_frames(obj: bpy.types.Object, prefixes: tuple[str, ...]) -> set[float]:
    """Frames of the object's keys on channels whose data path starts with a prefix."""
    ad = obj.animation_data
    frames: set[float] = set()
    if ad is not None and ad.action is not None:
        for fc in compat.object_fcurves(obj):
            if fc.data_path.startswith(prefixes):
                co = np.empty(2 * len(fc.keyframe_points))
                fc.keyframe_points.foreach_get("co", co)
                frames.update(co[0::2].tolist())
    return frames


def keyed_positions(scene: bpy.types.Scene, obj: bpy.types.Object) -> NDArray[np.float64]:
    """World positions of an animated object at its location keys, rows (t, x, y, z).

    Times are in seconds (frames divided by the scene's frame rate), ready for
    :func:`fitted_path`.

    Raises
    ------
    PathError
        The object has no location keys.
    """
    frames = _key_frames(obj, ("location", "delta_location"))
    if len(frames) < 2:
        raise PathError(f"{obj.name!r} has no location keys to fit to (it needs at least two).", "fit_object")
    ordered = sorted(frames)
    whole = [int(round(f)) for f in ordered]
    worlds = world_matrices_over_frames(scene, [obj], whole)[obj.name]
    fps = scene.render.fps / scene.render.fps_base
    return np.column_stack([np.array(whole, dtype=np.float64) / fps, worlds[:, :3, 3]])


def keyed_rotations(scene: bpy.types.Scene, obj: bpy.types.Object) -> tuple[tuple[float, ...], ...]:
    """World rotations of an object at its rotation keys, rows (frame, w, x, y, z).

    Every frame with a key on any rotation channel (quaternion, Euler, axis-angle,
    or their deltas) counts; the rotation is the object's evaluated world rotation
    there, so parents and constraints are included.  Scale is divided out.

    Raises
    ------
    PathError
        The object has no rotation keys.
    """
    frames = {int(round(f)) for f in _key_frames(obj, ("rotation_", "delta_rotation_"))}
    if not frames:
        raise PathError(
            f"{obj.name!r} has no rotation keys to take orientation keys from; key its rotation at a few frames.",
            "orientation_keys_object",
        )
    whole = sorted(frames)
    worlds = world_matrices_over_frames(scene, [obj], whole)[obj.name][:, :3, :3]
    norms = np.linalg.norm(worlds, axis=1)
    if not (norms > 1e-12).all():
        raise PathError(f"{obj.name!r} is scaled to zero at a rotation key; it has no orientation.", "orientation_keys_object")
    rot = worlds / norms[:, None, :]
    # Closest rotation (a sheared or mirrored parent leaves a non-orthogonal matrix).
    u, _, vt = np.linalg.svd(rot)
    d = np.sign(np.linalg.det(u @ vt))
    u[:, :, 2] *= d[:, None]
    q = quaternion_from_matrix(u @ vt)
    return tuple((float(f), *map(float, row)) for f, row in zip(whole, q))


def fitted_path(rows: NDArray[np.float64], control_points: int = 0, order: int = 4) -> PathSource:
    """A path and its timing fitted to timed positions (t, x, y, z) in world space."""
    points = rows[:, 1:4]
    if len(points) and np.isfinite(points).all() and np.ptp(points, axis=0).max() <= 1e-12 * max(1.0, float(np.abs(points).max())):
        raise PathError(
            f"The {len(points)} positions to fit never move (all at {tuple(round(float(c), 6) for c in points[0])}); "
            "there is no path to follow.",
            "fit_positions",
        )
    fit = fit_positions(rows[:, 0], points, control_points, order)
    messages = [Message.info(fit_summary(fit))]
    return PathSource("fitted positions", 0, fit.path, ArcLength(fit.path), messages, fit)


def _pick(count: int, spline: int | None, join: bool, name: str, what: str, messages: list[Message]) -> list[int]:
    if count == 0:
        raise PathError(f"The curve {name!r} is empty (it has no {what}s).", "path")
    if join:
        if spline is not None:
            raise PathError("Choose a spline or join them all, not both.", "spline")
        return list(range(count))
    if spline is None:
        if count > 1:
            messages.append(Message.info(
                f"The curve {name!r} has {count} {what}s; following {what} 0 (set the spline index to follow "
                "another, or join them)."
            ))
        return [0]
    index = int(spline)
    if not 0 <= index < count:
        raise PathError(
            f"The curve {name!r} has {count} {what}(s), numbered 0 to {count - 1}; there is no {what} {index}.", "spline"
        )
    return [index]


def _knot_tilt(tilt: NDArray[np.float64], cyclic: bool, part: Path) -> NDArray[np.float64] | None:
    """Point tilts as values at a part's joints (a closed spline returns to the first)."""
    knots = np.append(tilt, tilt[0]) if cyclic else tilt
    return knots if len(knots) == part.n_segments + 1 else None


def _joined_tilt(
    parts: list[Path], tilts: list[NDArray[np.float64] | None], bridged: set[int]
) -> NDArray[np.float64] | None:
    """Joint tilts of joined parts; a bridge blends from one part's end to the next's start."""
    if all(t is None or not np.any(t) for t in tilts):
        return None
    out: list[float] = []
    for k, (part, t) in enumerate(zip(parts, tilts)):
        knots = t if t is not None else np.zeros(part.n_segments + 1)
        if k == 0 or (k - 1) in bridged:
            out.extend(knots)
        else:
            out[-1] = float(knots[0])
            out.extend(knots[1:])
    return np.array(out)


def _curve_splines(
    obj: bpy.types.Object, spline: int | None, join: bool, messages: list[Message]
) -> tuple[list[Path], int, list[NDArray[np.float64] | None]]:
    splines = obj.data.splines
    picked = _pick(len(splines), spline, join, obj.name, "spline", messages)
    parts, tilts = [], []
    for i in picked:
        sp = splines[i]
        part = _legacy_spline(obj.name, i, sp)
        parts.append(part)
        if sp.type in ("BEZIER", "POLY"):
            tilt = point_array(sp.bezier_points if sp.type == "BEZIER" else sp.points, "tilt", 1)[:, 0]
            tilts.append(_knot_tilt(tilt, sp.use_cyclic_u, part))
            if np.any(tilt) and sp.tilt_interpolation != "LINEAR":
                messages.append(Message.info(
                    f"Spline {i} of {obj.name!r} has {sp.tilt_interpolation.title()} tilt interpolation; Pathglide "
                    "interpolates the tilt linearly between points (set Tilt Interpolation to Linear to match)."
                ))
        else:
            if np.any(point_array(sp.points, "tilt", 1)):
                messages.append(Message.info(f"Spline {i} of {obj.name!r} is a NURBS spline; its tilt is not followed."))
            tilts.append(None)
    return parts, picked[0], tilts


def _legacy_spline(name: str, index: int, sp: bpy.types.Spline) -> Path:
    try:
        return _legacy_spline_path(name, index, sp)
    except PathError as exc:
        where = f"Spline {index} of the curve {name!r}"
        if str(exc).startswith(where):
            raise
        raise PathError(f"{where}: {exc}", exc.parameter) from None


def _legacy_spline_path(name: str, index: int, sp: bpy.types.Spline) -> Path:
    where = f"Spline {index} of the curve {name!r}"
    if sp.type == "BEZIER":
        pts = sp.bezier_points
        if len(pts) < 2:
            raise PathError(f"{where} has {len(pts)} point(s); a path needs at least two.", "path")
        return BezierPath.from_spline(
            point_array(pts, "co", 3), point_array(pts, "handle_left", 3), point_array(pts, "handle_right", 3),
            cyclic=sp.use_cyclic_u,
        )
    if sp.type == "POLY":
        pts = sp.points
        if len(pts) < 2:
            raise PathError(f"{where} has {len(pts)} point(s); a path needs at least two.", "path")
        return BezierPath.from_polyline(point_array(pts, "co", 4)[:, :3], cyclic=sp.use_cyclic_u)
    if sp.type == "NURBS":
        co = point_array(sp.points, "co", 4)
        bad = np.flatnonzero(~(co[:, 3] > 0))
        if bad.size:
            raise PathError(
                f"{where}: point {int(bad[0])} has NURBS weight {co[bad[0], 3]:g}; weights must be positive.", "path"
            )
        try:
            return blender_nurbs(co[:, :3], co[:, 3], sp.order_u, sp.use_cyclic_u, sp.use_endpoint_u, sp.use_bezier_u)
        except PathError as exc:
            raise PathError(f"{where}: {exc}", exc.parameter) from None
    raise PathError(f"{where} is a {sp.type.title()} spline, which Pathglide cannot follow.", "path")


#: The attributes of a Curves object that shape its path: (name, field, width, domain, default).
CURVES_ATTRIBUTES = (
    ("position", "vector", 3, "point", 0.0),
    ("handle_left", "vector", 3, "point", 0.0),
    ("handle_right", "vector", 3, "point", 0.0),
    ("nurbs_weight", "value", 1, "point", 1.0),
    ("curve_type", "value", 1, "curve", 0.0),
    ("cyclic", "value", 1, "curve", 0.0),
    ("nurbs_order", "value", 1, "curve", 4.0),
    ("knots_mode", "value", 1, "curve", 0.0),
)


def curves_fingerprint(curves: bpy.types.Curves) -> bytes:
    """Everything :func:`read_path` reads from a Curves object, as bytes (so a cached
    result can tell when any of it changed)."""
    n_curves, n_points = len(curves.curves), len(curves.points)
    offsets = np.empty(len(curves.curve_offset_data), dtype=np.int32)
    curves.curve_offset_data.foreach_get("value", offsets)
    parts = [offsets.tobytes()]
    for name, field, width, domain, default in CURVES_ATTRIBUTES:
        count = n_points if domain == "point" else n_curves
        parts.append(name.encode() + _attribute(curves, name, field, width, count, default).tobytes())
    return b"|".join(parts)


def _attribute(curves: bpy.types.Curves, name: str, field: str, width: int, count: int, default: float) -> NDArray[np.float64]:
    attr = curves.attributes.get(name)
    if attr is None:
        return np.full((count, width) if width > 1 else count, default, dtype=np.float64)
    out = np.empty(count * width, dtype=np.float64)
    attr.data.foreach_get(field, out)
    return out.reshape(count, width) if width > 1 else out


def _curves_curves(
    obj: bpy.types.Object, spline: int | None, join: bool, messages: list[Message]
) -> tuple[list[Path], int, list[NDArray[np.float64] | None]]:
    """Curves of a Curves object: Catmull-Rom, Poly, Bézier and NURBS."""
    cv = obj.data
    n_curves, n_points = len(cv.curves), len(cv.points)
    picked = _pick(n_curves, spline, join, obj.name, "curve", messages)
    pos = _attribute(cv, "position", "vector", 3, n_points, 0.0)
    types = _attribute(cv, "curve_type", "value", 1, n_curves, 0.0).astype(int)  # absent: Catmull-Rom
    cyclic = _attribute(cv, "cyclic", "value", 1, n_curves, 0.0).astype(bool)
    point_tilt = _attribute(cv, "tilt", "value", 1, n_points, 0.0)
    parts: list[Path] = []
    tilts: list[NDArray[np.float64] | None] = []
    for i in picked:
        c = cv.curves[i]
        first, count = c.first_point_index, c.points_length
        p = pos[first : first + count]
        where = f"Curve {i} of {obj.name!r}"
        if count < 2:
            raise PathError(f"{where} has {count} point(s); a path needs at least two.", "path")
        kind = int(types[i])
        if kind == 0:  # Catmull-Rom, uniform, end points repeated (as Blender evaluates it)
            parts.append(catmull_rom(p, "uniform", cyclic=bool(cyclic[i]), ends="repeat"))
        elif kind == 1:
            parts.append(BezierPath.from_polyline(p, cyclic=bool(cyclic[i])))
        elif kind == 2:
            hl = _attribute(cv, "handle_left", "vector", 3, n_points, 0.0)[first : first + count]
            hr = _attribute(cv, "handle_right", "vector", 3, n_points, 0.0)[first : first + count]
            parts.append(BezierPath.from_spline(p, hl, hr, cyclic=bool(cyclic[i])))
        elif kind == 3:
            order = int(_attribute(cv, "nurbs_order", "value", 1, n_curves, 4.0)[i])
            mode = int(_attribute(cv, "knots_mode", "value", 1, n_curves, 0.0)[i])
            w = _attribute(cv, "nurbs_weight", "value", 1, n_points, 1.0)[first : first + count]
            try:
                parts.append(blender_nurbs(p, w, order, bool(cyclic[i]), mode in (1, 3), mode in (2, 3)))
            except PathError as exc:
                raise PathError(f"{where}: {exc}", exc.parameter) from None
        else:
            raise PathError(f"{where} has a curve type ({kind}) Pathglide does not know.", "path")
        tilt = point_tilt[first : first + count]
        if kind == 3 and np.any(tilt):
            messages.append(Message.info(f"Curve {i} of {obj.name!r} is a NURBS curve; its tilt is not followed."))
        elif kind == 0 and np.any(tilt):
            messages.append(Message.info(
                f"Curve {i} of {obj.name!r} is a Catmull-Rom curve; Pathglide interpolates its tilt linearly "
                "between points."
            ))
        tilts.append(None if kind == 3 else _knot_tilt(tilt, bool(cyclic[i]), parts[-1]))
    return parts, picked[0], tilts


def to_world(obj: bpy.types.Object, local: NDArray[np.float64]) -> NDArray[np.float64]:
    """Points in the object's space to world space, shape (n, 3) -> (n, 3)."""
    mw = as_array(obj.matrix_world)
    return local @ mw[:3, :3].T + mw[:3, 3]


def mesh_chain(obj: bpy.types.Object, loose: bool = False) -> tuple[NDArray[np.float64], bool, str]:
    """A mesh's vertices along its edge chain (walked from an end, or around a loop).

    Parameters
    ----------
    loose : bool
        When the edges do not form one chain (none, a branch, several parts), give
        the vertices in index order instead of an error.

    Returns
    -------
    points : ndarray, shape (n, 3)
        In the object's space, in path order.
    closed : bool
        The edges form a loop.
    how : str
        ``"edge chain"``, ``"edge loop"`` or ``"vertex order"``.

    Raises
    ------
    PathError
        Unless ``loose``: no vertices or edges, a branch, several parts; the message
        names the mesh and the vertex.
    """
    mesh = obj.data
    co = point_array(mesh.vertices, "co", 3) if len(mesh.vertices) else np.zeros((0, 3))
    edges = np.empty(2 * len(mesh.edges), dtype=np.int64)
    mesh.edges.foreach_get("vertices", edges)
    try:
        order, closed = walk_chain(len(co), edges.reshape(-1, 2))
    except PathError as exc:
        if loose:
            return co, False, "vertex order"
        raise PathError(f"The mesh {obj.name!r}: {exc}", exc.parameter) from None
    return co[order], closed, "edge loop" if closed else "edge chain"


def _mesh_chain(obj: bpy.types.Object, family: str | None, messages: list[Message]) -> Path:
    """A mesh's vertex chain, walked from an end (or around a loop), as a path."""
    points, closed, _ = mesh_chain(obj)
    name, params = family_from_text(family) if family is not None else ("linear", {})
    try:
        path, msgs = through_points(points, name, cyclic=closed, **params)
    except PathError as exc:
        raise PathError(f"The mesh {obj.name!r}: {exc}", exc.parameter) from None
    messages.extend(msgs)
    return path


def ancestors(obj: bpy.types.Object) -> list[bpy.types.Object]:
    """The object's parent, grandparent, ... (nearest first)."""
    out: list[bpy.types.Object] = []
    o = obj.parent
    while o is not None and o not in out:
        out.append(o)
        o = o.parent
    return out


def has_plain_parent(obj: bpy.types.Object) -> bool:
    """True when ``matrix_world = parent.matrix_world @ matrix_parent_inverse @ basis``.

    That holds for an object parent, except a curve with Path Animation, which
    offsets its children along itself.
    """
    parent = obj.parent
    if parent is None:
        return True
    if obj.parent_type != "OBJECT":
        return False
    return not (parent.type == "CURVE" and parent.data.use_path)


def is_animated(obj: bpy.types.Object) -> bool:
    """Whether the object's world transform may change over time.

    Conservative: any animation data (action, drivers, NLA), constraint, or a parent
    that is animated or is not a plain object parent counts.
    """
    for o in [obj, *ancestors(obj)]:
        ad = o.animation_data
        if ad is not None and (ad.action is not None or len(ad.drivers) or len(ad.nla_tracks)):
            return True
        if len(o.constraints) or not has_plain_parent(o):
            return True
    return False


def world_matrices_over_frames(
    scene: bpy.types.Scene,
    objects: Sequence[bpy.types.Object],
    frames: Iterable[int],
    what: str = "world",
) -> dict[str, NDArray[np.float64]]:
    """World matrices of objects at each frame, shape (F, 4, 4) per object name.

    Steps the scene through the frames (one depsgraph evaluation per frame for all
    objects together) and restores the current frame afterwards.

    Parameters
    ----------
    what : {"world", "parent"}
        ``world``: each object's ``matrix_world``; ``parent``: the matrix of the
        object's parent space (:func:`parent_space`).
    """
    frames = list(frames)
    out = {o.name: np.empty((len(frames), 4, 4)) for o in objects}
    if not objects:
        return out
    original = (scene.frame_current, scene.frame_subframe)
    try:
        for i, f in enumerate(frames):
            scene.frame_set(int(f))
            for o in objects:
                out[o.name][i] = parent_space(o) if what == "parent" else as_array(o.matrix_world)
    finally:
        scene.frame_set(original[0], subframe=original[1])
    return out


def parent_space(obj: bpy.types.Object) -> NDArray[np.float64]:
    """The matrix that maps the object's local transform to world space, shape (4, 4).

    ``matrix_world = parent_space @ matrix_basis`` (before the object's own
    constraints).  For an object parent it is ``parent.matrix_world @
    matrix_parent_inverse``; for bone, vertex and other parent types, and a curve
    parent with Path Animation, it is recovered from the evaluated world matrix, which
    needs the object to have no constraints.

    Raises
    ------
    PathError
        Such a parent together with constraints on the object, or a zero scale.
    """
    if obj.parent is None:
        return np.eye(4)
    if has_plain_parent(obj):
        return as_array(obj.parent.matrix_world) @ as_array(obj.matrix_parent_inverse)
    if len(obj.constraints):
        kind = "curve (with Path Animation)" if obj.parent_type == "OBJECT" else obj.parent_type.lower()
        raise PathError(
            f"{obj.name!r} has a {kind} parent and constraints; Pathglide cannot tell its parent space "
            "apart from its constraints. Mute the constraints or parent it to a plain object.",
            "object",
        )
    basis = as_array(obj.matrix_basis)
    try:
        return as_array(obj.matrix_world) @ np.linalg.inv(basis)
    except np.linalg.LinAlgError:
        raise PathError(f"{obj.name!r} has a zero scale; its parent space is undefined.", "object") from None
