"""Paths from the scene: curve objects (Bézier, Poly, NURBS), Curves objects, mesh edge
chains, points and fits, as core paths in world space.

Everything here reads Blender data and hands numpy arrays to the core; nothing here
changes the scene except the current frame, which is always restored.
"""

from __future__ import annotations

import dataclasses
from typing import cast

import bpy
import numpy as np
from numpy.typing import NDArray

from ...core.arclength import ArcLength
from ...core.errors import PathError
from ...core.messages import Message
from ...core.paths.bezier import BezierPath
from ...core.paths.chains import walk_chain
from ...core.paths.families import Family, catmull_rom
from ...core.paths.joining import join_paths
from ...core.paths.nurbs import blender_nurbs
from ...core.paths.path import Path
from ...core.timing import DistanceFunction
from ...core.tracks.cleaning import CleaningOptions
from ...core.tracks.fitting import FittedTiming
from ...core.tracks.track_fit import TrackFit, fit_track
from .arrays import as_array, point_array
from .deforming import deformers
from .transforms import is_animated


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
    fit : TrackFit or None
        For a path fitted to timed positions: the fit, whose timing the bake uses.
    curve : bpy.types.Object or None
        The curve object made for a fitted path, once the bake has made it.
    tilt : ndarray, shape (m + 1,), or None
        The curve's tilt (radians) at the path's joints ``u = 0 .. m``; ``None`` when
        the path has none (a mesh, points, a fit).
    matrix : ndarray, shape (4, 4), or None
        The object's world matrix the path was read with (at the current frame);
        ``None`` for points and fits, which are in world space.
    moves : bool
        The object's world transform may change over time (its own animation,
        constraints or drivers, or a parent's): the bake samples it at each frame
        and follows the path where it is there (:mod:`..bake.animated`).
    deformers : tuple of str
        What could change the path's shape over time (shape keys, modifiers,
        animated points; :func:`.deforming.deformers`), checked by the bake.
    """

    name: str
    spline: int
    path: Path
    arclength: ArcLength
    messages: list[Message]
    fit: TrackFit | None = None
    curve: bpy.types.Object | None = None
    tilt: NDArray[np.float64] | None = None
    matrix: NDArray[np.float64] | None = None
    moves: bool = False
    deformers: tuple[str, ...] = ()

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


def _article(word: str) -> str:
    return "an" if word[:1] in "aeiou" else "a"


#: Object types :func:`read_path` follows: curves, Curves objects and mesh edge chains.
PATH_OBJECT_TYPES = ("CURVE", "CURVES", "MESH")


def read_path(
    obj: bpy.types.Object,
    spline: int | None = None,
    join_splines: bool = False,
    family: Family | None = None,
) -> PathSource:
    """The path of a curve, mesh or Curves object, in world space at the current frame.

    A path that moves over time (``moves``) is still read here as it is now; the
    bake then follows it where it is at each frame (:mod:`..bake.animated`).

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
    family : Family, optional
        How a mesh's vertex chain becomes a path (default ``linear``, the mesh's own
        edges; see :mod:`...core.paths.families`).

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
        path, gaps = join_paths(parts)
        for k, gap in gaps:
            messages.append(Message.warning(
                f"Spline {k} of {name!r} ends {gap:.4g} away from where spline {k + 1} starts; the gap is bridged "
                "by a straight segment."
            ))
    else:
        path = parts[0]
    tilt = _joined_tilt(parts, tilts, {k for k, _ in gaps}) if tilts else None
    world = as_array(obj.matrix_world)
    if not np.isfinite(world).all():
        raise PathError(
            f"The path {name!r} has a non-finite location, rotation or scale (NaN or inf in its world "
            "matrix, or in a parent's); give it a finite transform.",
            "path",
        )
    try:
        path = path.transformed(world)
        table = ArcLength(path)
    except PathError as exc:
        where = f"Spline {index} of the curve {name!r}" if obj.type != "MESH" else f"The mesh {name!r}"
        raise PathError(f"{where}: {exc}", exc.parameter) from None
    if obj.type == "CURVE" and (cast(bpy.types.Curve, obj.data).shape_keys is not None or len(obj.modifiers)):
        messages.append(Message.warning(
            f"The curve {name!r} has shape keys or modifiers; Pathglide follows its control points as drawn "
            "in Edit Mode."
        ))
    return PathSource(name, index, path, table, messages, tilt=tilt, matrix=world, moves=is_animated(obj),
                      deformers=tuple(deformers(obj)))


def points_path(points: NDArray[np.float64], family: Family | None = None) -> PathSource:
    """A path through world-space points (a spec file's ``path_points``).

    ``family`` defaults to centripetal Catmull-Rom: it passes through every point
    without cusps or overshooting loops.
    """
    path, messages = (family or Family("catmull-rom")).through(points)
    return PathSource("path_points", 0, path, ArcLength(path), list(messages))


def fitted_path(rows: NDArray[np.float64], control_points: int = 0, order: int = 4, gaps: str = "bridge",
                cleaning: CleaningOptions | None = None, name: str = "the track") -> PathSource:
    """A path and its timing fitted to timed positions (t, x, y, z[, piece]) in world
    space, piece by piece (:func:`~...core.tracks.track_fit.fit_track`; ``cleaning`` as there)."""
    points = rows[:, 1:4]
    if len(points) and np.isfinite(points).all() and np.ptp(points, axis=0).max() <= 1e-12 * max(1.0, float(np.abs(points).max())):
        raise PathError(
            f"The {len(points)} positions to fit never move (all at {tuple(round(float(c), 6) for c in points[0])}); "
            "there is no path to follow.",
            "fit_positions",
        )
    pieces = rows[:, 4] if rows.shape[1] > 4 else None
    fit = fit_track(rows[:, 0], points, control_points, order, gaps, cleaning, name, pieces)
    messages = [*fit.messages, Message.info(fit.summary())]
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
    splines = cast(bpy.types.Curve, obj.data).splines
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
        poly = sp.points
        if len(poly) < 2:
            raise PathError(f"{where} has {len(poly)} point(s); a path needs at least two.", "path")
        return BezierPath.from_polyline(point_array(poly, "co", 4)[:, :3], cyclic=sp.use_cyclic_u)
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
    cv = cast(bpy.types.Curves, obj.data)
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
    mesh = cast(bpy.types.Mesh, obj.data)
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


def _mesh_chain(obj: bpy.types.Object, family: Family | None, messages: list[Message]) -> Path:
    """A mesh's vertex chain, walked from an end (or around a loop), as a path."""
    points, closed, _ = mesh_chain(obj)
    try:
        path, msgs = (family or Family("linear")).through(points, cyclic=closed)
    except PathError as exc:
        raise PathError(f"The mesh {obj.name!r}: {exc}", exc.parameter) from None
    messages.extend(msgs)
    return path


