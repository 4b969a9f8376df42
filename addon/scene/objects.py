"""Objects by name: exact names and glob patterns, with the closest name suggested; and
which objects are Pathglide's own helpers (Show Motion's), never baked or avoided."""

from __future__ import annotations

import fnmatch
from collections.abc import Iterable

import bpy

from ...core.errors import InvalidParameterError
from ...core.registry import did_you_mean

#: The custom property of Show Motion's helpers (and their legend's text): the object
#: whose motion they show.
MOTION_OWNER = "pathglide_motion_of"


def is_motion_helper(obj: bpy.types.ID) -> bool:
    """Whether an object is one of Show Motion's helpers or their legend's text."""
    return MOTION_OWNER in obj.keys()


def find_object(name: str, what: str) -> bpy.types.Object:
    """The object called ``name``; the error names ``what`` it was for and suggests the closest name."""
    obj = bpy.data.objects.get(name)
    if obj is None:
        names = [o.name for o in bpy.data.objects if not is_motion_helper(o)]
        raise InvalidParameterError(f"There is no object called {name!r} ({what}){did_you_mean(name, names, 'objects')}.", what)
    return obj


def resolve_objects(patterns: Iterable[str | bpy.types.Object], scene: bpy.types.Scene) -> list[bpy.types.Object]:
    """Objects from objects, names and glob patterns, in order, without repeats.

    A pattern with ``*``, ``?`` or ``[`` matches the names of the scene's objects;
    any other string is an exact name.

    Raises
    ------
    InvalidParameterError
        A name that does not exist or a pattern that matches nothing.
    """
    out: list[bpy.types.Object] = []
    for item in patterns:
        if isinstance(item, bpy.types.Object):
            found = [item]
        elif isinstance(item, str) and any(c in item for c in "*?["):
            # Show Motion's helpers share their object's name ("Car.motion"): never matched.
            found = sorted((o for o in scene.objects if fnmatch.fnmatchcase(o.name, item) and not is_motion_helper(o)),
                           key=lambda o: o.name)
            if not found:
                raise InvalidParameterError(f"No object in the scene matches {item!r}.", "objects")
        elif isinstance(item, str):
            found = [find_object(item, "object")]
        else:
            raise InvalidParameterError(f"Objects must be given as objects or names, got {item!r}.", "objects")
        out.extend(o for o in found if o not in out)
    return out
