"""The up reference of an orientation, as every front end writes it.

- an axis, ``"+Z"``, ``"-Y"`` or ``"Z"`` (world axes), or a vector ``(x, y, z)`` —
  also as text ``"0,0.2,1"``: a fixed up;
- an object name, ``"Target"``: the up function ``U(s)`` is the object's position
  (followed as it moves), so up is ``U(s) - P(s)``; for a curve object ``U(s)`` is
  the point at the object's fraction of that curve's length;
- an object's axis, ``"Empty:+Z"``: up is that local axis of the object in world
  space, followed as the object turns;
- a surface, ``"surface:Terrain"``: up is the surface's normal under the object
  (interpolated across faces), so that it rides the surface upright.

Axis names take precedence: an object called ``Z`` is written ``"Z:+Z"`` for its
axis.
"""

from __future__ import annotations

import dataclasses
import math

from ..errors import InvalidParameterError
from ..rotations.frames import AXES, parse_axis

Point = tuple[float, float, float]

#: The prefix of a surface up reference, ``"surface:Terrain"``.
SURFACE_PREFIX = "surface:"


@dataclasses.dataclass(frozen=True)
class UpReference:
    """A parsed up reference.

    Attributes
    ----------
    vector : (float, float, float) or None
        A fixed world direction.
    object : str or None
        An object whose position (or axis) gives up.
    axis : str or None
        With ``object``: the object's local axis to use (``"+Z"``).
    surface : str or None
        A surface object (mesh or NURBS surface) whose normal under the object is up.
    """

    vector: Point | None = None
    object: str | None = None
    axis: str | None = None
    surface: str | None = None


def _axis_vector(name: str) -> Point:
    index, sign = parse_axis(name, "up")
    v = [0.0, 0.0, 0.0]
    v[index] = sign
    return (v[0], v[1], v[2])


def parse_up(value: object) -> UpReference:
    """Parse an up reference (see the module).

    Raises
    ------
    InvalidParameterError
        A zero or non-finite vector, an empty name, a bad axis after ``:``.
    """
    if isinstance(value, tuple):
        if len(value) != 3 or not all(isinstance(c, (int, float)) and not isinstance(c, bool) for c in value):
            raise InvalidParameterError(f"`up` must be a direction (x, y, z), got {value!r}.", "up")
        x, y, z = (float(c) for c in value)
        vec = (x, y, z)
        if not all(math.isfinite(c) for c in vec) or not any(vec):
            raise InvalidParameterError(f"`up` must be a finite, non-zero direction, got {value!r}.", "up")
        return UpReference(vector=vec)
    if not isinstance(value, str) or not value.strip():
        raise InvalidParameterError(f"`up` must be an axis, a direction, an object or OBJECT:AXIS, got {value!r}.", "up")
    text = value.strip()
    key = text.upper()
    if key in AXES or key in ("X", "Y", "Z"):
        return UpReference(vector=_axis_vector(key))
    parts = text.split(",")
    if len(parts) == 3:
        try:
            return parse_up(tuple(float(p) for p in parts))
        except ValueError:
            pass
    if text.lower().startswith(SURFACE_PREFIX):
        surface = text[len(SURFACE_PREFIX):].strip()
        if not surface:
            raise InvalidParameterError(f"`up` {text!r} names no surface after 'surface:'.", "up")
        return UpReference(surface=surface)
    name, sep, axis = text.rpartition(":")
    if sep and axis.strip().upper() in tuple(AXES) + ("X", "Y", "Z"):
        if not name:
            raise InvalidParameterError(f"`up` {text!r} names no object before ':'.", "up")
        return UpReference(object=name, axis=("+" + axis.strip().upper()) if len(axis.strip()) == 1 else axis.strip().upper())
    return UpReference(object=text)


def up_text(ref: UpReference) -> str:
    """The text form of a parsed up reference (round-trips :func:`parse_up`)."""
    if ref.vector is not None:
        return ",".join(f"{c:.17g}" for c in ref.vector)
    if ref.surface is not None:
        return SURFACE_PREFIX + ref.surface
    return f"{ref.object}:{ref.axis}" if ref.axis else str(ref.object)
