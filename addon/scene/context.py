"""The scene Blender is showing, for functions given no scene of their own."""

from __future__ import annotations

import bpy


def current_scene() -> bpy.types.Scene:
    """``bpy.context.scene``.

    Raises
    ------
    RuntimeError
        Blender has no current scene (the bpy stubs allow it; a running Blender and
        the bpy module always have one outside restricted contexts).
    """
    scene = bpy.context.scene
    if scene is None:
        raise RuntimeError("Blender has no current scene.")
    return scene
