"""Path on Surface: a path on a mesh or NURBS surface into a new curve object.

One function, :func:`surface_path`, serves the operator, the command line (``pathglide
surface-path``) and the Python API (``pathglide.surface_path``).  The surface is read
as evaluated and prepared once (:mod:`..scene.surfaces`), the path is made by the core
(:func:`...core.surfaces.route.surface_path`), and the result is one Poly spline
through the path's points in world space (the curve object at the identity
transform), lifted by the offset along the surface normal.

Nothing in the scene changes until the path is made and the name is known to be free:
a name taken by anything but a curve Pathglide made on a surface is refused, and such
a curve has its splines replaced rather than a second one made.
"""

from __future__ import annotations

import dataclasses
import time
from typing import Any

import bpy
import numpy as np

from ...core.errors import InvalidParameterError, PathError, PathglideError
from ...core.messages import Message
from ...core.requests.surface_path import SurfacePathOptions
from ...core.surfaces.route import SurfacePath
from ...core.surfaces.route import surface_path as core_surface_path
from ...core.surfaces.walk import polyline_length
from ..scene.context import current_scene
from ..scene.curves import curve_to_refill, write_tool_curve
from ..scene.surfaces import Surface, end_point, read_surface, surface_object

#: The custom property that marks a curve made by Path on Surface (its value: the
#: surface's name); only such a curve is replaced by a path of the same name.
SURFACE_CURVE_TAG = "pathglide_surface_path"


@dataclasses.dataclass
class SurfacePathResult:
    """What :func:`surface_path` made.

    Attributes
    ----------
    curve : bpy.types.Object
        The curve object (new, or a curve Pathglide made before, refilled).
    path : SurfacePath
        The core's result (points, normals, length, snap distances, messages).
    surface : Surface
        The surface as read and prepared, with the time each took.
    options : SurfacePathOptions
    path_seconds : float
        Making the path (the surface already prepared).
    replaced : bool
        A curve of that name made by Pathglide was refilled.
    messages : list of Message
    """

    curve: bpy.types.Object
    path: SurfacePath
    surface: Surface
    options: SurfacePathOptions
    path_seconds: float
    replaced: bool
    messages: list[Message]

    def to_dict(self) -> dict[str, Any]:
        """The report (``--report`` writes it; ``pathglide.surface_path`` returns it)."""
        p, s = self.path, self.surface
        pts = p.points(self.options.offset)
        return {
            "surface": s.name,
            "curve": self.curve.name,
            "method": p.method,
            "length": p.walk.length,
            "curve_length": polyline_length(pts),
            "points": len(pts),
            "offset": self.options.offset,
            "snap_distances": {"from": p.start_distance, "to": p.end_distance},
            "stop": p.walk.stop,
            "triangles": len(s.mesh.faces),
            "prepared": s.prepared,
            "read_seconds": s.read_seconds,
            "prepare_seconds": s.prepare_seconds,
            "path_seconds": self.path_seconds,
            "replaced": self.replaced,
            "messages": [str(m) for m in self.messages],
        }


def _option_names(text: str) -> str:
    # The core calls the ends `from` and `to`; the option is `from_` (a Python keyword),
    # so that the front ends spell it as theirs (--from, from_=).
    return text.replace("`from`", "`from_`")


def _renamed(exc: PathglideError) -> PathglideError:
    parameter = "from_" if exc.parameter == "from" else exc.parameter
    return type(exc)(_option_names(str(exc)), parameter)


def surface_path(
    options: SurfacePathOptions,
    *,
    scene: bpy.types.Scene | None = None,
    collection: bpy.types.Collection | None = None,
) -> SurfacePathResult:
    """Make the path the options ask for, as a curve object (see the module).

    Parameters
    ----------
    options : SurfacePathOptions
    scene : bpy.types.Scene, optional
        The context scene by default.
    collection : bpy.types.Collection, optional
        Where a new curve goes (default the scene's collection).

    Raises
    ------
    PathglideError
        Bad options, a surface that cannot be used, ends the method cannot join, a
        name that is taken; nothing is changed.
    """
    scene = scene or current_scene()
    try:
        # Evaluated first: an object moved by a script has its world matrix only then.
        depsgraph = bpy.context.evaluated_depsgraph_get()
        obj = surface_object(str(options.surface))
        name = options.curve_name
        existing = curve_to_refill(name, SURFACE_CURVE_TAG, "Path on Surface")
        if options.from_ is None:  # SurfacePathOptions refuses it; for the type checker
            raise InvalidParameterError("Give where the path starts (`from_`).", "from_")
        surface = read_surface(obj, depsgraph)
        start = end_point(options.from_, "from_", surface.mesh)[0]
        end = end_point(options.to, "to", surface.mesh)[0] if options.to is not None else None
        started = time.perf_counter()
        path = core_surface_path(surface.mesh, start, end, options.method, up=options.world_up,
                                 max_length=options.max_length, parametric=surface.parametric)
        points = path.points(options.offset)
        path_seconds = time.perf_counter() - started
    except PathglideError as exc:
        raise _renamed(exc) from None
    if len(points) < 2 or not np.isfinite(points).all():
        raise PathError(f"The {options.method} path on {obj.name!r} has no length; nothing was made.", "from_")
    messages = [*surface.messages, *(Message(m.level, _option_names(m.text)) for m in path.messages)]
    curve = _write_curve(name, points, existing, collection or scene.collection, scene, obj.name)
    snaps = f"ends snapped {path.start_distance:.3g}" + (
        f" and {path.end_distance:.3g}" if path.end_distance is not None else ""
    )
    stop = f", stopped at a {path.walk.stop}" if path.walk.stop else ""
    messages.append(Message.info(
        f"{'Replaced' if existing is not None else 'Made'} {curve.name!r} on {obj.name!r} by {path.method}: "
        f"length {path.walk.length:.6g}, {len(points)} points, {snaps}{stop}."
    ))
    return SurfacePathResult(curve, path, surface, options, path_seconds, existing is not None, messages)


def _write_curve(
    name: str, points: np.ndarray, existing: bpy.types.Object | None, collection: bpy.types.Collection,
    scene: bpy.types.Scene, surface: str,
) -> bpy.types.Object:
    spline = ("poly", points, False)
    return write_tool_curve(name, spline, existing, collection, scene, SURFACE_CURVE_TAG, surface)


__all__ = ["SURFACE_CURVE_TAG", "SurfacePathResult", "surface_path"]
