"""Static values a bake changes besides keys, kept before the first bake and put back after the last.

A bake sets the rotation mode of what it moves (an object or a pose bone), and its
keys overwrite the static location and rotation when they are evaluated.  Both are
kept in a methods-free property group (the object's record, or a bone's entry in it)
and restored by Clear Bake of the last segment, component by component.
"""

from __future__ import annotations

from collections.abc import Callable, Collection
from typing import Any

#: The transform properties kept besides the rotation mode.
STATIC = ("location", "rotation_quaternion", "rotation_euler", "rotation_axis_angle")


def remember_static(owner: Any, store: Any, prefix: str = "") -> None:
    """Copy ``owner``'s rotation mode and :data:`STATIC` values into ``store``'s fields
    named ``prefix + name`` (an Object or a PoseBone into a property group)."""
    setattr(store, prefix + "rotation_mode", owner.rotation_mode)
    for name in STATIC:
        setattr(store, prefix + name, getattr(owner, name))


def restore_static(
    owner: Any, store: Any, prefix: str, data_path: Callable[[str], str], animated: Collection[tuple[str, int]]
) -> None:
    """Put ``store``'s kept values back on ``owner``.

    Components still animated (``(data path, index)`` in ``animated``; ``data_path``
    gives a property's path, e.g. ``pose.bones["Hand"].location``) keep their value:
    a user's curve on location X must not keep the baked Y and Z.
    """
    owner.rotation_mode = getattr(store, prefix + "rotation_mode")
    for name in STATIC:
        prop, previous, path = getattr(owner, name), getattr(store, prefix + name), data_path(name)
        for i in range(len(prop)):
            if (path, i) not in animated:
                prop[i] = previous[i]
