"""Obstacle avoidance options: what ``pathglide avoid``, ``pathglide.avoid`` and the
panel's Avoid Obstacles ask for.

Each field of :class:`AvoidOptions` is an option of the schema (:mod:`.schema`); the
command line's flags and the Python API's keywords are made from it.  The start is the
field ``from_`` (``from`` is a Python keyword): ``--from`` on the command line, ``from_=``
in Python.  Via points (``via``) are objects or points in order: ``--via A 1,2,3`` (the
flag may also be repeated), ``via=["A", (1, 2, 3)]``.

With ``frames`` (and ``object``) the route and its timing are planned together past
moving obstacles and the mover is baked along the route; the bake's options it takes
(:data:`BAKE_FIELDS`) are declared once, by the bake's schema.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Any

from ..errors import InvalidParameterError
from ..orientation import Orientation
from ..orientation.up import UpReference
from .options import OPTIONS, BakeOptions
from .schema import Schema, option, schema_of
from .values import Choice, FrameRange, Name, NameOrPoint, Number, Point, Switch, Value, Whole


def _bake_option(name: str) -> Any:
    """A field declared as the bake's option ``name`` (its value, help, section, flag), for the
    mover's bake: the declaration stays in :class:`~.options.BakeOptions`."""
    o = OPTIONS[name]
    return option(OPTIONS.defaults[name], o.value, o.help + " (the mover's bake)", o.section, unit=o.unit,
                  flag=o.flag, metavar=o.metavar)


#: How each obstacle is modelled: ``auto`` takes the tighter of its enclosing sphere and
#: its box (the smaller volume); ``hull`` its convex hull (on the ground; in 3D the tighter
#: of its enclosing sphere and its box).
OBSTACLE_SHAPES = ("auto", "sphere", "box", "hull")


class ViaPoints(Value["tuple[str | Point, ...]"]):
    """Objects or points (x, y, z) in order; on the command line one flag taking several
    values, which may also be repeated (``--via A --via 1,2,3``)."""

    python = "sequence of (str or (float, float, float))"
    metavar = "NAME|X,Y,Z"

    def check(self, value: Any, name: str) -> tuple[str | Point, ...]:
        one = NameOrPoint()
        if hasattr(value, "tolist"):
            value = value.tolist()
        if isinstance(value, str) or (isinstance(value, (tuple, list)) and len(value) == 3
                                      and all(isinstance(c, (int, float)) and not isinstance(c, bool) for c in value)):
            value = [value]  # one object or one point
        if not isinstance(value, (list, tuple)):
            raise InvalidParameterError(f"`{name}` must be objects or points (x, y, z) in order, got {value!r}.", name)
        out = []
        for i, item in enumerate(value, start=1):
            try:
                out.append(one.check(item, name))
            except InvalidParameterError:
                raise InvalidParameterError(
                    f"`{name}` item {i} must be an object name or a point (x, y, z), got {item!r}.", name) from None
        return tuple(out)

    def from_cli(self, value: Any, name: str) -> tuple[str | Point, ...]:
        one = NameOrPoint()
        return self.check([one.from_text(v, name) for v in value], name)

    def from_data(self, value: Any, name: str, base_dir: Path | None = None) -> tuple[str | Point, ...]:
        return self.check(value, name)

    def to_data(self, value: tuple[str | Point, ...]) -> Any:
        return [v if isinstance(v, str) else list(v) for v in value]

    def argparse(self) -> dict[str, Any]:
        return {"nargs": "+", "action": "extend"}


@dataclasses.dataclass(frozen=True)
class AvoidOptions:
    """A route around obstacles and the curve made of it, and the mover baked along it (each field is an option)."""

    from_: str | Point | None = option(
        None, NameOrPoint(), "where the route starts: an object (its world position) or a point x,y,z",
        "avoid", flag="--from",
        panel="from_object", label="From", place="Avoid Obstacles",
    )
    to: str | Point | None = option(
        None, NameOrPoint(), "where the route ends: an object (its world position) or a point x,y,z", "avoid",
        panel="to_object", label="To", place="Avoid Obstacles",
    )
    obstacles: str | None = option(
        None, Name("a collection or object names"),
        "the obstacles: a collection (its objects and its child collections', as evaluated, in world space) or "
        "object names separated by commas", "avoid", metavar="COLLECTION|A,B,...",
        panel="obstacles", label="Obstacles", place="Avoid Obstacles",
    )
    clearance: float = option(
        0.5, Number(what="a length >= 0", minimum=0.0),
        "the distance to keep from every obstacle's shape (beyond the mover's radius)", "avoid", unit="scene units",
        panel="clearance", label="Clearance", place="Avoid Obstacles",
    )
    radius: float | None = option(
        None, Number(what="a length >= 0", minimum=0.0),
        "the mover's radius (default: the smallest sphere around `object`'s mesh, 0 without `object`)", "avoid",
        unit="scene units",
        panel="radius", label="Radius", place="Avoid Obstacles",
    )
    object: str | None = option(  # noqa: A003 - the option's name on every front end
        None, Name(),
        "the object that moves: its mesh sets the default `radius`; never an obstacle, baked along the route with `frames`",
        "avoid",
        panel="mover", label="Mover", place="Avoid Obstacles",
    )
    shape: str = option(
        "auto", Choice(OBSTACLE_SHAPES),
        "how each obstacle is modelled: its smallest enclosing sphere, its box (the object's own axes around its "
        "evaluated mesh), its convex hull (the tightest, on the ground; in 3D as auto), or auto: the "
        "smaller of sphere and box", "avoid", metavar="auto|sphere|box|hull",
        panel="shape", label="Shape", place="Avoid Obstacles",
    )
    via: tuple[str | Point, ...] = option(
        (), ViaPoints(),
        "points the route passes through, in order: objects (their world positions) or points x,y,z; the route "
        "stays smooth through each", "avoid",
        panel="via", label="Via", place="Avoid Obstacles",
    )
    turn_radius: float = option(
        0.0, Number(what="a length >= 0", minimum=0.0),
        "the smallest radius of every turn of the route, for vehicles (on the ground only; 0: none); near "
        "obstacles the route then keeps more than the clearance", "avoid", unit="scene units",
        panel="turn_radius", label="Turn Radius", place="Avoid Obstacles",
    )
    ground: bool = option(
        False, Switch(),
        "route on the ground: the shortest route in the horizontal plane through the start (default: in free 3D, "
        "a locally shortest route that keeps the clearance)", "avoid",
        panel="ground", label="On the Ground", place="Avoid Obstacles",
    )
    name: str | None = option(
        None, Name("a non-empty text"), "name of the new curve (default: OBJECT.route with a mover, else FROM.route); a curve of that name made "
        "by Pathglide's Avoid Obstacles is replaced", "avoid_result",
        panel="name", label="Curve Name", place="Avoid Obstacles",
    )
    # ------------------------------------------------------------------ moving obstacles: plan and bake the mover
    frames: tuple[int, int] | None = option(
        None, FrameRange(), "plan the route and its timing together for these frames and bake `object` along it: at "
        "`from_` on the first frame, at `to` on the last, keeping the clearance from every obstacle where it is at "
        "each frame and sub-frame (needed when obstacles move)", "avoid",
        panel="frame_start", label="Bake the Mover", place="Avoid Obstacles",
    )
    max_speed: float | None = option(
        None, Number(True, "a positive number of units per second"),
        "the mover's largest speed along the route (default: four times its average speed)", "avoid",
        unit="scene units per second", metavar="UNITS/S",
        panel="max_speed", label="Max Speed", place="Avoid Obstacles",
    )
    substeps: int = option(
        4, Whole(1), "samples a frame of the moving obstacles' motion (the planner moves each in a straight line "
        "between samples)", "avoid", metavar="N",
    )
    orientation: Orientation | None = _bake_option("orientation")
    look_at: str | Point | None = _bake_option("look_at")
    up: UpReference | None = _bake_option("up")
    forward_axis: str = _bake_option("forward_axis")
    up_axis: str = _bake_option("up_axis")
    rotation: str = _bake_option("rotation")
    interpolation: str = _bake_option("interpolation")
    replace: bool = _bake_option("replace")
    show_motion: bool = _bake_option("show_motion")
    motion_marks: int = _bake_option("motion_marks")

    def __post_init__(self) -> None:
        AVOID_OPTIONS.check_fields(self)
        if self.from_ is None:
            raise InvalidParameterError("Give where the route starts (`from_`): an object or a point x,y,z.", "from_")
        if self.to is None:
            raise InvalidParameterError("Give where the route ends (`to`): an object or a point x,y,z.", "to")
        if self.obstacles is None or not self.obstacles.strip():
            raise InvalidParameterError("Name the obstacles (`obstacles`): a collection or object names.", "obstacles")
        if self.turn_radius > 0 and not self.ground:
            raise InvalidParameterError(
                f"`turn_radius` ({self.turn_radius:g}) works on the ground only: add `ground`, or leave it at 0 (the "
                "3D planner has no turning radius).", "turn_radius")
        if self.name is not None and not self.name.strip():
            raise InvalidParameterError(f"`name` must be a non-empty text, got {self.name!r}.", "name")
        self._check_mover()

    def _check_mover(self) -> None:
        if self.frames is not None and self.object is None:
            raise InvalidParameterError(
                "`frames` plans the timing of the mover and bakes it: name it (`object`).", "object")
        if self.frames is None:
            for name in ("max_speed", *BAKE_FIELDS):
                if getattr(self, name) != AVOID_OPTIONS.defaults[name]:
                    raise InvalidParameterError(
                        f"`{name}` is for baking the mover (`object`) over a frame range: give `frames` too.", name)
        else:
            self.bake_options("route")  # the bake's own rules (look-at needs look_at, ...)

    def bake_options(self, path: str, timing_keys: tuple[tuple[float, ...], ...] | None = None) -> BakeOptions:
        """The options of the mover's bake along the route curve ``path`` with the planned
        timing (``timing_keys``, normalised t, s)."""
        values = {name: getattr(self, name) for name in BAKE_FIELDS}
        return BakeOptions(path=path, frames=self.frames, timing_keys=timing_keys, **values)

    @property
    def curve_name(self) -> str:
        """The name of the curve to make: ``name``, or ``"<object>.route"`` with a mover, else
        ``"<from>.route"`` (``"route"`` from a point)."""
        if self.name is not None:
            return self.name
        if self.object is not None:
            return f"{self.object}.route"
        return f"{self.from_}.route" if isinstance(self.from_, str) else "route"


#: The schema of obstacle avoidance options.
AVOID_OPTIONS: Schema = schema_of(AvoidOptions)
#: The bake options Avoid Obstacles passes on to the mover's bake (declared by the bake's schema).
BAKE_FIELDS = ("orientation", "look_at", "up", "forward_axis", "up_axis", "rotation", "interpolation", "replace",
               "show_motion", "motion_marks")
