"""Surface path options: what ``pathglide surface-path``, ``pathglide.surface_path`` and the
panel's Path on Surface ask for.

Each field of :class:`SurfacePathOptions` is an option of the schema (:mod:`.schema`);
the command line's flags and the Python API's keywords are made from it.  The start is
the field ``from_`` (``from`` is a Python keyword): ``--from`` on the command line,
``from_=`` in Python.
"""

from __future__ import annotations

import dataclasses

from ..errors import InvalidParameterError
from ..orientation.up import UpReference
from ..surfaces.route import NEEDS_NO_END, SURFACE_METHODS
from .schema import Schema, option, schema_of
from .values import Choice, Name, NameOrPoint, Number, Point, Up


@dataclasses.dataclass(frozen=True)
class SurfacePathOptions:
    """A path on a surface and the curve made of it (each field is an option)."""

    surface: str | None = option(
        None, Name(), "the surface: a mesh object (as evaluated: modifiers applied, in world space, n-gons "
        "triangulated) or a NURBS surface object", "surface",
    )
    from_: str | Point | None = option(
        None, NameOrPoint(), "where the path starts: an object (its world position), a vertex of the surface "
        "vertex:N (of its evaluated mesh) or a point x,y,z; snapped to the surface, the snap distance reported", "surface", flag="--from",
    )
    to: str | Point | None = option(
        None, NameOrPoint(), "where the path ends (as `from_`); not taken by descent, which finds where to stop",
        "surface",
    )
    method: str = option(
        "geodesic", Choice(SURFACE_METHODS),
        "geodesic (the shortest path), plane (the cut by the plane through the ends most perpendicular to the "
        "surface), greedy (the walk along the edge most towards the goal), uv (a straight segment in the "
        "surface's (u, v) domain or UV map) or descent (steepest descent from the start)", "surface",
    )
    up: UpReference | None = option(
        None, Up(), "descent: the world's up, as an axis or a direction x,y,z (downhill is against it; default +Z)",
        "surface", metavar="AXIS|X,Y,Z",
    )
    max_length: float | None = option(
        None, Number(positive=True, what="a positive length"),
        "descent: stop after this length (default: 10 times the surface's size)", "surface", unit="scene units",
    )
    offset: float = option(
        0.0, Number(), "lift the path this far along the surface normal (for objects that sit on the surface)",
        "surface_result", unit="scene units",
    )
    name: str | None = option(
        None, Name("a non-empty text"), "name of the new curve (default: SURFACE.path); a curve of that name "
        "made by Pathglide is replaced", "surface_result",
    )

    def __post_init__(self) -> None:
        SURFACE_PATH_OPTIONS.check_fields(self)
        if self.surface is None or not self.surface.strip():
            raise InvalidParameterError("Name the surface to make the path on (`surface`).", "surface")
        if self.from_ is None:
            raise InvalidParameterError("Give where the path starts (`from_`): an object or a point x,y,z.", "from_")
        if self.method in NEEDS_NO_END:
            if self.to is not None:
                raise InvalidParameterError(f"Method {self.method!r} finds where to stop; give no `to`.", "to")
        else:
            if self.to is None:
                raise InvalidParameterError(f"Method {self.method!r} joins two points: give `to`.", "to")
            for key in ("up", "max_length"):
                if getattr(self, key) is not None:
                    raise InvalidParameterError(f"`{key}` is for the descent method only.", key)
        if self.up is not None and self.up.vector is None:
            raise InvalidParameterError("`up` must be an axis or a direction x,y,z here, not an object.", "up")
        if self.name is not None and not self.name.strip():
            raise InvalidParameterError(f"`name` must be a non-empty text, got {self.name!r}.", "name")

    @property
    def curve_name(self) -> str:
        """The name of the curve to make: ``name``, or ``"<surface>.path"``."""
        return self.name if self.name is not None else f"{self.surface}.path"

    @property
    def world_up(self) -> Point:
        """Descent's up direction (world +Z unless given)."""
        return self.up.vector if self.up is not None and self.up.vector is not None else (0.0, 0.0, 1.0)


#: The schema of surface path options.
SURFACE_PATH_OPTIONS: Schema = schema_of(SurfacePathOptions)
